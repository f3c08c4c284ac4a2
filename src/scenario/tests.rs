//! Tests of scenario parsing and building.

use super::*;

fn err_of(src: &str) -> String {
    Scenario::from_toml_str(src, "s.toml").unwrap_err().to_string()
}

const HEAD: &str = "[simulation]\ndt = 0.1\nduration = 10.0\n";

#[test]
fn demo_parses() {
    let s = Scenario::demo().unwrap();
    assert_eq!(s.vessels(), 100);
    assert_eq!(s.steps(), 6000);
    assert_eq!(s.record.as_ref().unwrap().every, 10);
}

#[test]
fn unknown_key_names_key_and_line() {
    let e = err_of("[simulation]\ndt = 0.1\nduration = 10.0\nbogus = 3\n[[fleet]]\nvessel = \"mariner\"\n");
    assert!(e.starts_with("s.toml:4:"), "{e}");
    assert!(e.contains("bogus"), "{e}");
}

#[test]
fn wrong_type_names_line() {
    let e = err_of("[simulation]\ndt = \"fast\"\nduration = 10.0\n[[fleet]]\nvessel = \"mariner\"\n");
    assert!(e.starts_with("s.toml:2:"), "{e}");
}

#[test]
fn out_of_range_values() {
    let e = err_of("[simulation]\ndt = -0.1\nduration = 10.0\n[[fleet]]\nvessel = \"mariner\"\n");
    assert!(e.contains("s.toml:2: simulation.dt") && e.contains("out of range"), "{e}");
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\ncount = 0\n"));
    assert!(e.contains("s.toml:6: fleet[0].count"), "{e}");
    let e = err_of(&format!(
        "{HEAD}[[fleet]]\nvessel = \"mariner\"\ncontroller = {{ type = \"heading_pid\", omega_n = 50.0 }}\n"
    ));
    assert!(e.contains("s.toml:6: fleet[0].controller.omega_n") && e.contains("out of range"), "{e}");
    let e = err_of(&format!(
        "{HEAD}[[fleet]]\nvessel = \"mariner\"\n\n[[fleet.disturbances]]\ntype = \"current\"\nspeed = -2\n"
    ));
    assert!(e.contains("s.toml:9: fleet[0].disturbances[0].speed"), "{e}");
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"submarine\"\n"));
    assert!(e.contains("s.toml:5: fleet[0].vessel") && e.contains("allowed: mariner, "), "{e}");
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\ninitial = {{ speed = 3 }}\n"));
    assert!(e.contains("fleet[0].initial.speed") && e.contains("allowed: u, v"), "{e}");
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\n[simulation.x]\n"));
    assert!(e.starts_with("s.toml:"), "{e}");
    let e = err_of("[simulation]\ndt = 0.1\nduration = 10.05\n[[fleet]]\nvessel = \"mariner\"\n");
    assert!(e.contains("not a whole number of steps"), "{e}");
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\nparams = {{ u0 = 99 }}\n"));
    assert!(e.contains("s.toml:6: fleet[0].params.u0"), "{e}");
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\ninitial = {{ u = 0.0 }}\n"));
    assert!(e.contains("U = 0"), "{e}");
}

#[test]
fn a_user_defined_rigid_body_from_a_scenario() {
    let src = format!(
        "{HEAD}[[fleet]]\nvessel = \"rigid_body\"\ncount = 2\n\
         controller = {{ type = \"constant\", u = [20.0, 0, 0, 0, 0, 0] }}\n\
         [fleet.params]\nmass = 50.0\ninertia = [2.0, 5.0, 5.0]\nr_g = [0.0, 0.0, 0.05]\n\
         added_mass = [2, 30, 30, 0.2, 3, 3]\ndamping_linear = [5, 20, 20, 1, 5, 5]\n\
         damping_quadratic = [1, 10, 10, 0.1, 1, 1]\n"
    );
    let s = Scenario::from_toml_str(&src, "s.toml").unwrap();
    let mut f = s.build().unwrap();
    f[0].step(100);
    let mut x = vec![0.0; 24];
    f[0].states_into(&mut x).unwrap();
    assert!(x[0] > 0.1 && x[6] > 0.1, "the body moves forward: {x:?}");
    let bad = src.replace("inertia = [2.0, 5.0, 5.0]", "inertia = [2.0, 5.0]");
    let e = Scenario::from_toml_str(&bad, "s.toml").unwrap_err().to_string();
    assert!(e.contains("s.toml:10: fleet[0].params.inertia") && e.contains("expected 3 (diagonal) or 9"), "{e}");
}

#[test]
fn initial_and_dispersion_are_applied_deterministically() {
    let src = format!("{HEAD}seed = 7\n[[fleet]]\nvessel = \"mariner\"\ncount = 5\ninitial = {{ psi_deg = 10.0, u = 5.0 }}\ndisperse = {{ psi_deg = 5.0 }}\n");
    let s = Scenario::from_toml_str(&src, "s.toml").unwrap();
    let build = || {
        let f = s.build().unwrap();
        let mut x = vec![0.0; 5 * 7];
        f[0].states_into(&mut x).unwrap();
        x
    };
    let a = build();
    assert_eq!(a, build());
    for i in 0..5 {
        assert_eq!(a[i * 7], 5.0);
        let psi = a[i * 7 + 5] / DEG;
        assert!((psi - 10.0).abs() <= 5.0, "{psi}");
    }
    assert_ne!(a[5], a[12]);
}

fn states(f: &dyn AnyFleet) -> Vec<f64> {
    let mut x = vec![0.0; f.len() * f.nx()];
    f.states_into(&mut x).unwrap();
    x
}

#[test]
fn nominal_actuators_are_held_under_a_heading_autopilot() {
    // the tanker (80 rpm) and the container ship (70 rpm) keep their speed within 3 % over
    // 600 s of steering to 30 deg: only the rudder is the autopilot's
    for vessel in ["tanker", "container"] {
        let src = format!(
            "[simulation]\ndt = 0.1\nduration = 600.0\n[[fleet]]\nvessel = \"{vessel}\"\n\
             controller = {{ type = \"heading_pid\", heading_deg = 30.0 }}\n"
        );
        let s = Scenario::from_toml_str(&src, "s.toml").unwrap();
        let mut f = s.build().unwrap();
        let nu0 = {
            let mut v = [0.0; 6];
            f[0].nu_into(&mut v).unwrap();
            v
        };
        f[0].step(s.steps());
        let mut nu = [0.0; 6];
        f[0].nu_into(&mut nu).unwrap();
        let (u0, u1) = (nu0[0].hypot(nu0[1]), nu[0].hypot(nu[1]));
        assert!((u1 / u0 - 1.0).abs() < 0.03, "{vessel}: speed {u0} -> {u1} m/s");
        let mut eta = [0.0; 6];
        f[0].eta_into(&mut eta).unwrap();
        assert!((eta[5].to_degrees() - 30.0).abs() < 3.0, "{vessel} steered: psi = {} deg", eta[5].to_degrees());
    }
}

#[test]
fn inputs_set_the_held_commands() {
    let src = format!(
        "{HEAD}[[fleet]]\nvessel = \"container\"\ncount = 2\ninputs = {{ n_c_rpm = 60.0, delta_c_deg = 2.0 }}\n"
    );
    let f = Scenario::from_toml_str(&src, "s.toml").unwrap().build().unwrap();
    let mut u = vec![0.0; 4];
    f[0].inputs_into(&mut u).unwrap();
    assert_eq!(u, vec![2.0 * DEG, 60.0, 2.0 * DEG, 60.0]);
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"container\"\ninputs = {{ n_rpm = 60.0 }}\n"));
    assert!(
        e.contains("s.toml:6: fleet[0].inputs.n_rpm") && e.contains("unknown input; allowed: delta_c, n_c_rpm"),
        "{e}"
    );
    // without the key the nominal actuators are held
    let f =
        Scenario::from_toml_str(&format!("{HEAD}[[fleet]]\nvessel = \"tanker\"\n"), "s.toml").unwrap().build().unwrap();
    let mut u = vec![0.0; 2];
    f[0].inputs_into(&mut u).unwrap();
    assert_eq!(u, vec![0.0, 80.0]);
}

#[test]
fn per_vessel_parameters_from_a_scenario_match_one_vessel_fleets_bit_for_bit() {
    let nr = [-166e-5, -140e-5, -190e-5];
    let src = format!(
        "{HEAD}[[fleet]]\nvessel = \"mariner\"\ncount = 3\nparams = {{ Nr = [{}, {}, {}], u0 = 7.0 }}\n\
         controller = {{ type = \"heading_pid\", heading_deg = 20.0, nomoto_k = 0.18, nomoto_t = 107.0 }}\n",
        nr[0], nr[1], nr[2]
    );
    let s = Scenario::from_toml_str(&src, "s.toml").unwrap();
    let mut f = s.build().unwrap();
    assert!(f[0].is_per_vessel());
    let k = f[0].param_decls().iter().position(|d| d.name == "Nr").unwrap();
    assert_eq!(f[0].param_values(k), nr.to_vec());
    f[0].step(s.steps());
    let all = states(f[0].as_ref());
    for (i, v) in nr.iter().enumerate() {
        let one = src
            .replace("count = 3", "count = 1")
            .replace(&format!("[{}, {}, {}]", nr[0], nr[1], nr[2]), &v.to_string());
        let s1 = Scenario::from_toml_str(&one, "s.toml").unwrap();
        let mut f1 = s1.build().unwrap();
        f1[0].step(s1.steps());
        assert_eq!(states(f1[0].as_ref()), all[i * 7..(i + 1) * 7], "vessel {i}");
    }
    assert_ne!(all[0..7], all[7..14], "the yaw damping differs");
    let e = err_of(&src.replace("count = 3", "count = 2"));
    assert!(e.contains("fleet[0].params.Nr") && e.contains("3 values: give one, or one per vessel (2)"), "{e}");
    let bad = src.replace(&format!("Nr = [{}, {}, {}]", nr[0], nr[1], nr[2]), "m = [0.00798, 0.00798, -1.0]");
    let e = err_of(&bad);
    assert!(e.contains("s.toml:7: fleet[0].params.m[vessel 2]: value -1 out of range > 0"), "{e}");
}

#[test]
fn groups_draw_from_their_own_streams() {
    // group 1 of seed 7 is not group 0 of seed 8 (the old seed + group rule made them equal)
    let group = "[[fleet]]\nvessel = \"mariner\"\ncount = 2\ndisturbances = [ { type = \"gauss_markov_current\", sigma = 0.05 } ]\n";
    let two = format!("{HEAD}seed = 7\n{group}{group}");
    let one = format!("{HEAD}seed = 8\n{group}");
    let s2 = Scenario::from_toml_str(&two, "s.toml").unwrap();
    let s1 = Scenario::from_toml_str(&one, "s.toml").unwrap();
    let (mut a, mut b) = (s2.build().unwrap(), s1.build().unwrap());
    for f in a.iter_mut().chain(b.iter_mut()) {
        f.step(100);
    }
    assert_ne!(states(a[0].as_ref()), states(a[1].as_ref()), "the groups differ");
    assert_ne!(states(a[1].as_ref()), states(b[0].as_ref()));
    // and a group is reproducible
    let mut again = s2.build().unwrap();
    again[1].step(100);
    assert_eq!(states(a[1].as_ref()), states(again[1].as_ref()));
}

/// `sea` fills in the SES's wave parameters exactly as `seas::ses_head_sea` does (the seed
/// defaulting to the simulation's), and is refused on models whose waves are not parameters,
/// beside the parameters written out, and with a bad spectrum or H_s.
#[test]
fn a_fleet_sea_gives_the_ses_its_waves() {
    let src = "[simulation]\ndt = 0.01\nduration = 1.0\nseed = 4\n[[fleet]]\nvessel = \"ses\"\n";
    let s = Scenario::from_toml_str(&format!("{src}sea = {{ hs = 0.3, tp = 2.0 }}\n"), "s.toml").unwrap();
    let expected = crate::seas::ses_head_sea(0.3, 2.0, 3.3, 4).unwrap();
    for (k, v) in &expected {
        assert_eq!(s.fleets[0].params.get(k), Some(v), "{k}");
    }
    let s = Scenario::from_toml_str(&format!("{src}sea = {{ hs = 0.3, tp = 2.0, gamma = 1.0, seed = 9 }}\n"), "s.toml")
        .unwrap();
    let expected = crate::seas::ses_head_sea(0.3, 2.0, 1.0, 9).unwrap();
    assert_eq!(s.fleets[0].params.get("wave_phases"), expected.get("wave_phases"));
    assert_eq!(s.fleets[0].params.get("wave_amplitudes"), expected.get("wave_amplitudes"));
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\nsea = {{ hs = 0.3, tp = 2.0 }}\n"));
    assert!(e.contains("s.toml:6: fleet[0].sea") && e.contains("does not take its waves") && e.contains("ses"), "{e}");
    let e = err_of(&format!("{src}sea = {{ hs = -1.0, tp = 2.0 }}\n"));
    assert!(e.contains("fleet[0].sea") && e.contains("allowed"), "{e}");
    let e = err_of(&format!("{src}sea = {{ hs = 0.3, tp = 2.0, spectrum = \"pm\" }}\n"));
    assert!(e.contains("fleet[0].sea.spectrum") && e.contains("jonswap"), "{e}");
    let e = err_of(&format!(
        "{src}params = {{ wave_phases = [{}] }}\nsea = {{ hs = 0.3, tp = 2.0 }}\n",
        vec!["0.0"; 49].join(", ")
    ));
    assert!(e.contains("fleet[0].sea") && e.contains("wave_phases") && e.contains("choose one"), "{e}");
}

#[test]
fn a_run_of_too_many_steps_is_refused_before_it_starts() {
    // dt = 1e-300 passed the (0, 10] range and would have run 1e300 steps (a hang)
    let e = err_of("[simulation]\ndt = 1e-300\nduration = 1.0\n[[fleet]]\nvessel = \"mariner\"\n");
    assert!(
        e.contains("s.toml:2: simulation.dt: value 1e-300 s makes 1.000e300 steps") && e.contains("at most 1e9"),
        "{e}"
    );
    let ok = "[simulation]\ndt = 0.1\nduration = 1e8\n[[fleet]]\nvessel = \"mariner\"\n";
    assert_eq!(Scenario::from_toml_str(ok, "s.toml").unwrap().steps(), 1_000_000_000);
}

#[test]
fn toml_type_errors_name_their_key() {
    let e = err_of("[simulation]\ndt = \"x\"\nduration = 1.0\n[[fleet]]\nvessel = \"mariner\"\n");
    assert!(e.starts_with("s.toml:2: simulation.dt: invalid type: string \"x\", expected f64"), "{e}");
    let e = err_of(&format!("{HEAD}[[fleet]]\nvessel = \"mariner\"\ncount = \"3\"\n"));
    assert!(e.starts_with("s.toml:6: fleet[0].count: invalid type: string"), "{e}");
    let e = err_of("[simulation]\ndt = 0.1\nduration = \n");
    assert!(e.starts_with("s.toml:3: simulation.duration: "), "{e}");
    assert!(!e.trim_end().ends_with(':'), "{e}");
}
