//! The name registry: models, disturbances and controllers by name, with their parameters, so
//! scenario files, the CLI and Python build them the same way. One file per kind:
//! [`models`] (generated from each model's parameter table), [`disturbances`], [`controllers`].

pub mod controllers;
pub mod disturbances;
pub mod models;

pub use controllers::{controller, ControllerEntry, VesselContext, CONTROLLERS};
pub use disturbances::{
    checked_disturbance, disturbance, group_disturbance, is_shared, DisturbanceEntry, DISTURBANCES,
};
pub use models::{
    fleet, model, model_entry, model_names, split_per_vessel, ModelEntry, ModelFactory, PerVessel, MODELS,
};

use crate::params::{ParamMap, ParamSpec};

/// A [`ParamSpec`] with a default.
macro_rules! spec {
    ($name:expr, $unit:expr, $default:expr, $lo:expr, $hi:expr, $desc:expr) => {
        $crate::params::ParamSpec {
            name: $name,
            unit: $unit,
            default: Some($default),
            range: [$lo, $hi],
            description: $desc,
        }
    };
}
pub(crate) use spec;

/// The spec called `name` in the table `specs`. Every caller passes a name written next to its
/// table (the registry tests build every entry), so the lookup cannot miss.
pub(crate) fn spec_named(specs: &'static [ParamSpec], name: &str) -> &'static ParamSpec {
    specs.iter().find(|s| s.name == name).expect("a parameter name of its own table")
}

/// A control-crate error as the parameter error it is (its own key).
pub(crate) fn from_control(e: vesselsim_control::ControlError) -> crate::params::ParamError {
    match e {
        vesselsim_control::ControlError::Parameter { key, message } => crate::params::ParamError::new(key, message),
        other => crate::params::ParamError::new("type", other.to_string()),
    }
}

/// An environment-crate error as the parameter error it is.
pub(crate) fn from_env(e: vesselsim_env::error::EnvError) -> crate::params::ParamError {
    crate::params::ParamError::new(e.key(), e.message())
}

/// Everything `vesselsim list --json` prints.
pub fn catalogue() -> serde_json::Value {
    let models: Vec<_> = MODELS
        .iter()
        .map(|m| {
            let info = model(m.name, &ParamMap::new()).map(|f| f.info()).ok();
            serde_json::json!({"name": m.name, "params": (m.defaults)(), "info": info})
        })
        .collect();
    let dist: Vec<_> = DISTURBANCES
        .iter()
        .map(|d| serde_json::json!({"name": d.name, "description": d.description, "params": d.params}))
        .collect();
    let ctrl: Vec<_> = CONTROLLERS
        .iter()
        .map(|d| serde_json::json!({"name": d.name, "description": d.description, "params": d.params}))
        .collect();
    serde_json::json!({"models": models, "disturbances": dist, "controllers": ctrl})
}

#[cfg(test)]
mod tests {
    use super::disturbances::sea_spectrum;
    use super::*;
    use vesselsim_core::fleet::StepConfig;
    use vesselsim_core::integrator::Method;
    use vesselsim_env::spectra::{Jonswap, JonswapNormalisation};

    #[test]
    fn every_model_builds_describes_itself_and_steps() {
        for entry in MODELS {
            let f = model(entry.name, &ParamMap::new()).unwrap_or_else(|e| panic!("{}: {e}", entry.name));
            let info = f.info();
            assert_eq!(info.name, entry.name);
            let mut fleet = f.fleet(2, StepConfig { dt: 0.05, method: Method::Rk4 }, 0).unwrap();
            assert_eq!(info.states.len(), fleet.nx(), "{}", entry.name);
            assert_eq!(info.inputs.len(), fleet.n_inputs(), "{}", entry.name);
            assert_eq!(info.nominal_state.len(), fleet.nx(), "{}", entry.name);
            // every parameter given at its default rebuilds the same model; names are unique
            let mut p = ParamMap::new();
            let defaults = (entry.defaults)();
            let mut names: Vec<&str> = defaults.iter().map(|e| e.decl.name).collect();
            names.sort_unstable();
            names.dedup();
            assert_eq!(names.len(), defaults.len(), "{}: repeated parameter names", entry.name);
            for e in &defaults {
                if e.value.iter().all(|v| v.is_nan()) {
                    continue; // an optional parameter, unset by default
                }
                let v = match e.decl.shape {
                    vesselsim_core::params::ParamShape::Scalar => crate::params::ParamValue::Number(e.value[0]),
                    _ => crate::params::ParamValue::List(e.value.clone()),
                };
                p.insert(e.decl.name.to_string(), v);
            }
            let again = model(entry.name, &p).unwrap_or_else(|e| panic!("{} with defaults: {e}", entry.name)).info();
            let bits = |i: &vesselsim_core::vessel::VesselInfo| -> Vec<u64> {
                i.parameters.iter().flat_map(|e| e.value.iter().map(|v| v.to_bits())).collect()
            };
            assert_eq!(bits(&again), bits(&info), "{}", entry.name);
            assert_eq!(again.parameters.len(), defaults.len());
            fleet.step(20);
            let mut x = vec![0.0; 2 * fleet.nx()];
            fleet.states_into(&mut x).unwrap();
            assert!(x.iter().all(|v| v.is_finite()), "{}", entry.name);
            assert!(fleet.statuses().iter().all(|s| !s.is_diverged()), "{}: {:?}", entry.name, fleet.statuses());
            assert!(model(entry.name, &[("bogus".to_string(), crate::params::ParamValue::Number(1.0))].into()).is_err());
        }
    }

    #[test]
    fn parameter_errors_name_the_key() {
        let depth = [("depth".to_string(), crate::params::ParamValue::Number(10.0))].into();
        let e = model("tanker", &depth).err().unwrap();
        assert!(e.key == "depth" && e.message.contains("out of range"), "{e}");
        let speed = [("speed".to_string(), crate::params::ParamValue::Number(13.0))].into();
        assert!(model("frigate", &speed).err().unwrap().message.contains("out of range"));
        let pm = [("payload_mass".to_string(), crate::params::ParamValue::Number(-5.0))].into();
        assert_eq!(model("otter", &pm).err().unwrap().key, "payload_mass");
        let half = [("corrected_crossflow".to_string(), crate::params::ParamValue::Number(0.5))].into();
        assert!(model("nps_auv", &half).err().unwrap().message.contains("allowed 0, 1, true, false"));
        let t = [("t".to_string(), crate::params::ParamValue::Number(0.0))].into();
        assert!(model("nomoto1", &t).err().unwrap().message.contains("must not be 0"));
    }

    fn pm(kv: &[(&str, crate::params::ParamValue)]) -> ParamMap {
        kv.iter().map(|(k, v)| (k.to_string(), v.clone())).collect()
    }

    /// The current the disturbance imposes (NED, m/s).
    fn current_of(p: &ParamMap) -> [f64; 3] {
        let d = disturbance("current", p).unwrap();
        let mut loads = vesselsim_core::vessel::Loads::ZERO;
        d.add_loads(0.0, &[0.0; 6], &[0.0; 6], &mut loads);
        loads.current_ned
    }

    #[test]
    fn a_wrong_choice_is_named_as_the_user_wrote_it() {
        use crate::params::ParamValue::{Bool, Number as N, Text};
        let msg = |kv: &[(&str, crate::params::ParamValue)]| match disturbance("wind", &pm(kv)) {
            Err(e) => e.to_string(),
            Ok(_) => panic!("{kv:?} accepted"),
        };
        assert_eq!(
            msg(&[("speed", N(10.0)), ("gust", Text("karman".into()))]),
            "gust: \"karman\": allowed \"harris\", \"davenport\", \"norsok\""
        );
        assert!(msg(&[("speed", N(10.0)), ("gust", N(2.5))]).starts_with("gust: 2.5: allowed"));
        assert!(msg(&[("speed", N(10.0)), ("coefficients", Bool(true))]).starts_with("coefficients: true: allowed"));
    }

    #[test]
    fn current_profiles_are_averaged_over_the_draft() {
        use crate::params::ParamValue::{Number as N, Text};
        // environment.md §8.7: 1/7 law v0 = 1, d = 100, T = 10 -> 0.992643007151215;
        // linear v0 = 0.3, d0 = 50, T = 10 -> 0.27
        let c = current_of(&pm(&[
            ("speed", N(1.0)),
            ("profile", Text("power_law".into())),
            ("water_depth", N(100.0)),
            ("draft", N(10.0)),
        ]));
        assert!((c[0] - 0.992643007151215).abs() < 1e-14 && c[1].abs() < 1e-15, "{c:?}");
        let c = current_of(&pm(&[
            ("speed", N(0.3)),
            ("direction_deg", N(90.0)),
            ("profile", Text("linear".into())),
            ("layer_depth", N(50.0)),
            ("draft", N(10.0)),
        ]));
        assert!((c[1] - 0.27).abs() < 1e-15 && c[0].abs() < 1e-15, "{c:?}");
        // 3-D: the vertical component passes through
        let c = current_of(&pm(&[("speed", N(0.5)), ("vertical", N(0.1))]));
        assert!((c[0] - 0.5).abs() < 1e-15 && (c[2] - 0.1).abs() < 1e-15);
        let err = |kv: &[(&str, crate::params::ParamValue)]| disturbance("current", &pm(kv)).err().unwrap();
        let e = err(&[("speed", N(1.0)), ("profile", Text("power_law".into())), ("draft", N(10.0))]);
        assert!(e.key == "water_depth" && e.message.contains("required"), "{e}");
        let e = err(&[("speed", N(1.0)), ("draft", N(10.0))]);
        assert_eq!(e.key, "draft");
        let e = err(&[
            ("speed", N(1.0)),
            ("profile", Text("power_law".into())),
            ("water_depth", N(5.0)),
            ("draft", N(10.0)),
        ]);
        assert!(e.key == "draft" && e.message.contains("exceeds"), "{e}");
        assert_eq!(err(&[("speed", N(1.0)), ("profile", Text("log".into()))]).key, "profile");
    }

    #[test]
    fn waves_take_jonswap_fetch_limited_or_torsethaugen_seas() {
        use crate::params::ParamValue::{Number as N, Text};
        use rand_core::SeedableRng;
        let sea = |kv: &[(&str, crate::params::ParamValue)]| sea_spectrum(&pm(kv)).unwrap();
        let ws = [0.3, 0.6, 0.8, 1.2, 2.0];
        // the same formula on the same numbers: equal to round-off (not bit for bit: an optimised
        // build may fold powi at compile time, which rounds differently from the runtime powi)
        let same = |a: f64, b: f64| (a - b).abs() <= 4.0 * f64::EPSILON * b.abs();
        let j = sea(&[("hs", N(3.0)), ("tp", N(9.0)), ("gamma", N(2.0))]);
        let e = Jonswap::new(3.0, 9.0, 2.0, JonswapNormalisation::Exact).unwrap();
        assert!(ws.iter().all(|&w| same(j.density(w), e.density(w))) && j.hs() == 3.0);
        // fetch-limited: the same function as the Hasselmann form, H_s its output
        let f = vesselsim_env::spectra::FetchLimitedJonswap::new(15.0, 1e5).unwrap();
        let s = sea(&[("u10", N(15.0)), ("fetch", N(1e5))]);
        assert!(ws.iter().all(|&w| (s.density(w) / f.density(w) - 1.0).abs() < 1e-12));
        assert!((s.hs() - f.significant_height()).abs() < 1e-12);
        let t = sea(&[("spectrum", Text("torsethaugen".into())), ("hs", N(4.0)), ("tp", N(8.0))]);
        let e = vesselsim_env::spectra::Torsethaugen::new(4.0, 8.0, true).unwrap();
        assert!(ws.iter().all(|&w| same(t.density(w), e.density(w))));
        // its realised band spans both peaks (wind sea 8 s, swell 12.48 s, §8.1)
        let band = t.band();
        assert!(band[0] < 2.0 * std::f64::consts::PI / 12.4768 && band[1] > 2.0 * std::f64::consts::PI / 8.0);
        // each builds a disturbance that records the elevation once realised
        for kv in [
            vec![("u10", N(15.0)), ("fetch", N(1e5))],
            vec![("spectrum", Text("torsethaugen".into())), ("hs", N(4.0)), ("tp", N(8.0))],
        ] {
            let mut d = disturbance("waves", &pm(&kv)).unwrap();
            d.advance(0.0, 0.1, &mut rand_chacha::ChaCha8Rng::seed_from_u64(3));
            let mut out = Vec::new();
            d.recorded(5.0, &[0.0; 6], &mut out);
            assert!(out[0].0 == "waves.elevation" && out[0].1 != 0.0 && out[0].1.abs() < 10.0, "{out:?}");
        }
        let err = |kv: &[(&str, crate::params::ParamValue)]| disturbance("waves", &pm(kv)).err().unwrap();
        assert_eq!(err(&[("u10", N(15.0))]).key, "fetch");
        assert_eq!(err(&[("u10", N(15.0)), ("fetch", N(1e5)), ("hs", N(2.0))]).key, "hs");
        assert_eq!(err(&[("spectrum", Text("torsethaugen".into())), ("gamma", N(2.0))]).key, "gamma");
        assert_eq!(err(&[("spectrum", Text("bretschneider".into()))]).key, "spectrum");
        assert_eq!(err(&[("drift_time_constant", N(100.0))]).key, "drift_time_constant");
        assert_eq!(err(&[("components", N(10.5))]).key, "components");
    }

    #[test]
    fn los_controller_from_parameters() {
        use crate::params::ParamValue::{List, Number as N};
        let fleet = model("mariner", &ParamMap::new()).unwrap().fleet(1, StepConfig::default(), 0).unwrap();
        let info = VesselContext::of(fleet.as_ref());
        let ok = pm(&[
            ("waypoints", List(vec![0.0, 0.0, 2000.0, 0.0, 4000.0, 2000.0])),
            ("lookahead", N(600.0)),
            ("acceptance_radius", N(300.0)),
            ("kappa", N(0.2)),
        ]);
        assert_eq!(controller("los", &ok, &info).unwrap().name(), "los");
        let err = |kv: &[(&str, crate::params::ParamValue)]| controller("los", &pm(kv), &info).err().unwrap();
        let mut odd = ok.clone();
        odd.insert("waypoints".into(), List(vec![0.0, 0.0, 1.0]));
        assert!(controller("los", &odd, &info).err().unwrap().message.contains("x, y pairs"));
        let mut same = ok.clone();
        same.insert("waypoints".into(), List(vec![5.0, 5.0, 5.0, 5.0]));
        assert!(controller("los", &same, &info).err().unwrap().message.contains("coincide"));
        assert_eq!(err(&[("lookahead", N(600.0)), ("acceptance_radius", N(300.0))]).key, "waypoints");
        let mut bad = ok.clone();
        bad.insert("heading_deg".into(), N(10.0));
        assert_eq!(controller("los", &bad, &info).err().unwrap().key, "heading_deg", "the set-point comes from LOS");
        let mut gains = ok.clone();
        gains.insert("omega_n".into(), N(0.08));
        assert!(controller("los", &gains, &info).is_ok(), "the heading_pid's gain keys apply");
    }

    #[test]
    fn heading_lq_controller() {
        use crate::params::ParamValue::Number as N;
        let fleet = model("mariner", &ParamMap::new()).unwrap().fleet(1, StepConfig::default(), 0).unwrap();
        let info = VesselContext::of(fleet.as_ref());
        let c = controller("heading_lq", &pm(&[("heading_deg", N(30.0)), ("lambda", N(10.0))]), &info).unwrap();
        assert_eq!(c.name(), "heading_pid", "an LQ-tuned PD autopilot");
        let e = controller("heading_lq", &pm(&[("kp", N(1.0))]), &info).err().unwrap();
        assert_eq!(e.key, "kp", "the gains come from the LQ design");
        let e = controller("heading_lq", &pm(&[("lambda", N(-1.0))]), &info).err().unwrap();
        assert_eq!(e.key, "lambda");
    }

    #[test]
    fn autopilot_defaults_come_from_the_vessel() {
        use crate::params::ParamValue::Number as N;
        let ctx = |name: &str| model(name, &ParamMap::new()).unwrap().fleet(1, StepConfig::default(), 0).unwrap();
        // the Mariner's from its numerical linearisation: K 0.184992, T = T1 + T2 - T3 = 107.211 s
        // (nomoto.md §9.2, from the analytic derivatives; the central differences agree to 1e-11)
        use vesselsim_core::vessels::nomoto_ship::{MARINER_K, MARINER_T1, MARINER_T2, MARINER_T3};
        let t_analytic = MARINER_T1 + MARINER_T2 - MARINER_T3;
        let m = ctx("mariner");
        let [k, t] = VesselContext::of(m.as_ref()).nomoto().unwrap();
        assert!((k / MARINER_K - 1.0).abs() < 1e-9 && (t / t_analytic - 1.0).abs() < 1e-9, "{k} {t}");
        // a Nomoto model states its own; the frigate's are scheduled on its speed
        let n = ctx("nomoto1");
        assert_eq!(VesselContext::of(n.as_ref()).nomoto(), Some([MARINER_K, t_analytic]));
        let fr = model("frigate", &pm(&[("speed", N(9.0))])).unwrap().fleet(1, StepConfig::default(), 0).unwrap();
        assert_eq!(VesselContext::of(fr.as_ref()).nomoto(), Some([0.18, 27.0]));
        // the container ship at its 70 rpm equilibrium is course unstable: K < 0 and T < 0 per rad
        // of starboard rudder (K/T > 0), and its autopilot's pole placement takes them as they are
        let c = ctx("container");
        let [kc, tc] = VesselContext::of(c.as_ref()).nomoto().unwrap();
        assert!(kc < 0.0 && tc < 0.0, "{kc} {tc}");
        assert!(controller("heading_pid", &ParamMap::new(), &VesselContext::of(c.as_ref())).is_ok());
        // a vessel without a rudder has none: the keys are then required
        let s = ctx("supply");
        let e = controller("heading_pid", &ParamMap::new(), &VesselContext::of(s.as_ref())).err().unwrap();
        assert!(e.key == "nomoto_k" && e.message.contains("'supply' has no Nomoto constants"), "{e}");
        let e = controller("heading_pid", &pm(&[("nomoto_k", N(0.1))]), &VesselContext::of(m.as_ref())).err().unwrap();
        assert_eq!(e.key, "nomoto_t");
    }

    #[test]
    fn a_constant_command_leaves_the_other_channels_at_their_nominal_values() {
        use crate::params::ParamValue::Number as N;
        let fleet = model("tanker", &ParamMap::new()).unwrap().fleet(1, StepConfig::default(), 0).unwrap();
        let mut c =
            controller("constant", &pm(&[("delta_c_deg", N(5.0))]), &VesselContext::of(fleet.as_ref())).unwrap();
        let mut u = [0.0, 0.0];
        let (eta, nu) = ([0.0; 6], [0.0; 6]);
        let obs = vesselsim_core::controller::Observation { t: 0.0, eta: &eta, nu: &nu, state: &[0.0; 8], wind: None };
        c.control(0.0, 0.1, &obs, &mut u);
        assert_eq!(u, [5f64.to_radians(), 80.0]);
    }
}
