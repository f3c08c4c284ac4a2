//! `rrs`: rudder-roll stabilisation (Fossen 1994 §6.7; control.md §11) — the LQ tracker on the
//! sway–roll–yaw block [v, p, r, φ, ψ] of the craft's own linearisation about straight running,
//! optionally with low-pass filtered yaw feedback and high-pass filtered roll feedback — refused
//! where the filters would make the linear closed loop unstable.

use super::{pose_states, rudder_and_limit, VesselContext, RUDDER_LIMIT};
use crate::params::{check_keys_of, flag, list, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{from_control, spec, spec_named};
use vesselsim_control::rrs::{closed_loop, rrs_gains, spectral_abscissa, Rrs};
use vesselsim_core::controller::Controller;

pub(super) const RRS_PARAMS: &[ParamSpec] = &[
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "heading set-point psi_d"),
    ParamSpec {
        name: "weights",
        unit: "-",
        default: None,
        range: [0.0, 1e12],
        description: "Q = diag of [p, r, phi, psi] in the LQ tracker's cost (default [1e4, 1e3, 10, 1], MSS exRRD2)",
    },
    spec!("rudder_weight", "-", 5.0, 1e-9, 1e9, "R, the rudder's weight in the cost"),
    spec!(
        "omega_lp",
        "rad/s",
        0.0,
        0.0,
        100.0,
        "low-pass of the yaw loop's v, r and heading error (0: none; control.md 11 uses 0.1)"
    ),
    spec!(
        "omega_hp",
        "rad/s",
        0.0,
        0.0,
        100.0,
        "high-pass of the roll loop's p and phi (0: none; control.md 11 uses 0.05)"
    ),
    spec!(
        "roll_damping",
        "-",
        1.0,
        0.0,
        1.0,
        "1: course keeping with roll damping; 0: the roll gains off (course changing)"
    ),
    RUDDER_LIMIT,
];

pub(super) fn build_rrs(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, RRS_PARAMS, &[])?;
    let info = &vessel.info;
    let spec = |n: &str| spec_named(RRS_PARAMS, n);
    let (channel, delta_max) = rudder_and_limit(p, info)?;
    let fleet =
        vessel.fleet().ok_or_else(|| ParamError::new("type", "rrs linearises its vessel: build it for a fleet"))?;
    let q = match list(p, "weights")? {
        Some(w) if w.len() == 4 && w.iter().all(|v| v.is_finite() && *v >= 0.0) => [w[0], w[1], w[2], w[3]],
        Some(w) => return Err(ParamError::new("weights", format!("{w:?}: four weights >= 0 of [p, r, phi, psi]"))),
        None => [1e4, 1e3, 10.0, 1.0],
    };
    let (x0, u0) = (info.nominal_state.clone(), info.nominal_input.clone());
    // v, p, r (ν elements 1, 3, 5) and φ, ψ (η elements 3, 5)
    let k = pose_states(fleet, &x0, [7, 9, 11, 3, 5], "rrs", "sway, roll and yaw (v, p, r, phi, psi)")?;
    let (a, b) = vesselsim_control::linearise::jacobians(fleet, &x0, &u0).map_err(from_control)?;
    let a5: [[f64; 5]; 5] = std::array::from_fn(|i| std::array::from_fn(|j| a[(k[i], k[j])]));
    // the rudder angle as the design input: the servo's state where the model has one
    let b5: [f64; 5] = match info.rudder.and_then(|r| r.state) {
        Some(s) => std::array::from_fn(|i| a[(k[i], s)]),
        None => std::array::from_fn(|i| b[(k[i], channel)]),
    };
    let gains = rrs_gains(&a5, &b5, q, number_of(p, spec("rudder_weight"))?)
        .map_err(|e| ParamError::new("weights", format!("rrs: no LQ tracker for '{}': {e}", info.name)))?;
    let filter =
        |key: &str| -> Result<Option<f64>, ParamError> { Ok(Some(number_of(p, spec(key))?).filter(|w| *w > 0.0)) };
    let (lp, hp) = (filter("omega_lp")?, filter("omega_hp")?);
    let growth = spectral_abscissa(&closed_loop(&a5, &b5, &gains, lp, hp));
    if growth >= 0.0 || growth.is_nan() {
        let key = if lp.is_some() { "omega_lp" } else { "omega_hp" };
        return Err(ParamError::new(
            key,
            format!(
                "with omega_lp = {}, omega_hp = {} the linear closed loop of '{}' is unstable (an eigenvalue with real \
                 part {growth:.3e} 1/s; its gains G1 = {gains:.4?}): filter less, or not at all",
                lp.unwrap_or(0.0),
                hp.unwrap_or(0.0),
                info.name
            ),
        ));
    }
    let mut c = Rrs::new(gains, number_of(p, spec("heading_deg"))? * DEG, lp, hp, delta_max, channel);
    c.roll_damping = flag(p, spec("roll_damping"))?;
    Ok(Box::new(c))
}
