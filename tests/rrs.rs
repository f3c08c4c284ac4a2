//! `rrs` (Fossen 1994 §6.7, control.md §11): on the spec's linear model its LQ tracker has the
//! spec's gains and closed-loop roll mode, and on the nonlinear container ship in a beam sea near
//! its roll resonance it cuts the roll while it keeps the heading.

use vesselsim::control::rrs::{closed_loop, rrs_gains, spectral_abscissa};
use vesselsim::core::fleet::{AnyFleet, StepConfig};
use vesselsim::core::integrator::Method;
use vesselsim::core::recorder::Snapshot;
use vesselsim::params::{ParamMap, ParamValue};
use vesselsim::registry::{self, VesselContext};

const D: f64 = std::f64::consts::PI / 180.0;

fn params(p: &[(&str, f64)]) -> ParamMap {
    p.iter().map(|(k, v)| (k.to_string(), ParamValue::Number(*v))).collect()
}

fn fleet(model: &str, p: &[(&str, f64)]) -> Box<dyn AnyFleet> {
    registry::fleet(model, &params(p), 1, StepConfig { dt: 0.1, method: Method::Rk4 }, 0).unwrap().0
}

/// ω and ζ of the complex pair with the larger frequency.
fn roll_mode(m: &vesselsim::core::nalgebra::DMatrix<f64>) -> (f64, f64) {
    let e = m.complex_eigenvalues();
    let c = e.iter().filter(|c| c.im.abs() > 1e-9).max_by(|x, y| x.norm().total_cmp(&y.norm())).unwrap();
    (c.norm(), -c.re / c.norm())
}

/// §11 (U₀ = 7.3 m/s, its A and b as printed): Q = diag(1e4, 1e3, 10, 1), R = 5 give
/// G₁ = [0.163149, −16.1193, −6.7655, −1.16444, −0.447214] and the roll mode ω 0.196668,
/// ζ 0.359795 → ω 0.193014, ζ 0.518841; with §11's filters (0.1 and 0.05 rad/s) that loop
/// stays stable.
#[test]
fn the_tracker_has_the_specs_gains() {
    let a = [
        [-0.0406341, -1.96135, 0.213711, 0.133564, 0.0],
        [0.00112611, -0.132579, -0.124636, -0.033135, 0.0],
        [-0.000953531, 0.0146696, -0.116339, -0.000599405, 0.0],
        [0.0, 1.0, 0.0, 0.0, 0.0],
        [0.0, 0.0, 1.0, 0.0, 0.0],
    ];
    let b = [-0.0599881, 0.00348533, 0.00264381, 0.0, 0.0];
    let g = rrs_gains(&a, &b, [1e4, 1e3, 10.0, 1.0], 5.0).unwrap();
    for (j, e) in [0.163149, -16.1193, -6.7655, -1.16444, -0.447214].iter().enumerate() {
        assert!((g[j] / e - 1.0).abs() <= 1e-5, "G1[{j}] {} vs {e}", g[j]);
    }
    let rel = |v: f64, e: f64| (v / e - 1.0).abs() <= 5e-6;
    let (w0, z0) = roll_mode(&closed_loop(&a, &b, &[0.0; 5], None, None));
    assert!(rel(w0, 0.196668) && rel(z0, 0.359795), "open loop {w0} {z0}");
    let (w1, z1) = roll_mode(&closed_loop(&a, &b, &g, None, None));
    assert!(rel(w1, 0.193014) && rel(z1, 0.518841), "closed loop {w1} {z1}");
    assert!(spectral_abscissa(&closed_loop(&a, &b, &g, Some(0.1), Some(0.05))) < 0.0);
}

/// The container ship's own design (its linearisation at 7.33 m/s): the roll mode's damping
/// goes from ζ 0.043 to ζ 0.52; its yaw-rate gain (G_r = −46.9, seven times §11's) makes §11's
/// filters destabilise the loop, which the registry refuses by name.
#[test]
fn the_container_design_damps_the_roll_mode_and_refuses_unstable_filters() {
    let f = fleet("container", &[]);
    let info = f.info();
    let (a, _) =
        vesselsim::control::linearise::jacobians(f.as_ref(), &info.nominal_state, &info.nominal_input).unwrap();
    // [u v r x y psi p phi delta n_rpm]: v, p, r, φ, ψ and the rudder's state
    let k = [1, 6, 2, 7, 5];
    let a5: [[f64; 5]; 5] = std::array::from_fn(|i| std::array::from_fn(|j| a[(k[i], k[j])]));
    let b5: [f64; 5] = std::array::from_fn(|i| a[(k[i], 8)]);
    let g = rrs_gains(&a5, &b5, [1e4, 1e3, 10.0, 1.0], 5.0).unwrap();
    let (_, z0) = roll_mode(&closed_loop(&a5, &b5, &[0.0; 5], None, None));
    let (_, z1) = roll_mode(&closed_loop(&a5, &b5, &g, None, None));
    assert!(z0 < 0.05 && z1 > 0.5, "roll damping {z0} -> {z1}");
    assert!(spectral_abscissa(&closed_loop(&a5, &b5, &g, Some(0.1), Some(0.05))) > 0.0);
    let ctx = VesselContext::of(f.as_ref());
    registry::controller("rrs", &ParamMap::new(), &ctx).unwrap();
    let e =
        registry::controller("rrs", &params(&[("omega_lp", 0.1), ("omega_hp", 0.05)]), &ctx).err().unwrap().to_string();
    assert!(e.contains("omega_lp") && e.contains("unstable"), "{e}");
    let mariner = fleet("mariner", &[]);
    let e =
        registry::controller("rrs", &ParamMap::new(), &VesselContext::of(mariner.as_ref())).err().unwrap().to_string();
    assert!(e.contains("roll"), "{e}");
}

/// RMS roll (deg) and RMS heading error (deg) of the container ship (its rudder at 20 °/s, as
/// rudder-roll stabilisation needs) in a beam sea under `rrs` with roll damping on or off,
/// over 1200 s after 300 s of settling.
fn beam_sea(roll_damping: f64) -> (f64, f64) {
    let mut f = fleet("container", &[("ddelta_max", 20.0 * D), ("delta_max", 20.0 * D)]);
    let sea = params(&[
        ("hs", 0.5),
        ("tp", 20.0),
        ("direction_deg", 90.0),
        ("components", 100.0),
        ("length", 175.0),
        ("beam", 25.4),
        ("draft", 8.5),
    ]);
    f.add_disturbance(0, registry::disturbance("waves", &sea).unwrap()).unwrap();
    let c = registry::controller("rrs", &params(&[("roll_damping", roll_damping)]), &VesselContext::of(f.as_ref()))
        .unwrap();
    f.set_controller(0, Some(c)).unwrap();
    f.step(3000);
    let mut snap = Snapshot::default();
    let (mut roll, mut yaw, mut n) = (0.0, 0.0, 0.0);
    for _ in 0..12_000 {
        f.step(1);
        f.snapshot(&mut snap);
        roll += snap.eta[0][3].powi(2);
        yaw += vesselsim::core::angle::ssa(snap.eta[0][5]).powi(2);
        n += 1.0;
    }
    assert_eq!(f.n_diverged(), 0);
    ((roll / n).sqrt() / D, (yaw / n).sqrt() / D)
}

/// A long beam swell of H_s 0.5 m, T_p 20 s (near the 29 s roll period): roll damping cuts the
/// roll RMS by more than 30 % (measured 1.99° → 1.25°, −37 %) while the heading stays within 0.5°
/// RMS (0.10° → 0.34°), with 9.4° RMS of rudder at its limit 0.4 % of the time. The rudder's
/// authority bounds it: in H_s 1 m the same design saturates 15 % of the time, the cut falls to
/// −24 % and the heading error grows to 2.1° RMS (measured; a 35° rudder: −29 %, 1.1°).
#[test]
fn rudder_roll_stabilisation_cuts_the_roll_in_a_beam_sea() {
    let (roll_off, yaw_off) = beam_sea(0.0);
    let (roll_on, yaw_on) = beam_sea(1.0);
    let cut = 1.0 - roll_on / roll_off;
    eprintln!(
        "beam sea Hs 0.5 m, Tp 20 s: roll RMS {roll_off:.3} -> {roll_on:.3} deg ({:.1} %), heading RMS {yaw_off:.3} -> \
         {yaw_on:.3} deg",
        -100.0 * cut
    );
    assert!(cut > 0.3, "roll RMS {roll_off} -> {roll_on} deg");
    assert!(yaw_on < 0.5 && yaw_off < 0.5, "heading RMS {yaw_off}, {yaw_on} deg");
}
