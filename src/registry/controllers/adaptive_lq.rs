//! `adaptive_lq`: the adaptive LQ heading autopilot of Fossen (1994) §6.3.4 — the §4.4 LQ gains
//! recomputed every step from a recursive least-squares Nomoto model of the ship (control.md
//! §12.9), with integral action in course keeping.

use super::{rudder_and_limit, steering_nomoto, VesselContext, RUDDER_LIMIT};
use crate::params::{check_keys_of, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{spec, spec_named};
use vesselsim_control::adaptive_lq::{AdaptiveLq, NomotoRls};
use vesselsim_core::controller::Controller;

pub(super) const ADAPTIVE_LQ_PARAMS: &[ParamSpec] = &[
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "heading set-point psi_d"),
    spec!("lambda", "-", 1.0, 1e-6, 1e6, "rudder weight lambda of J = int(psi~^2 + q22 r^2 + lambda delta^2)"),
    spec!("q22", "s^2", 0.0, 0.0, 1e6, "yaw-rate weight"),
    spec!("forgetting", "-", 0.999, 0.9, 1.0, "RLS forgetting factor lambda_f (1: none)"),
    spec!(
        "covariance",
        "-",
        1e8,
        1e-12,
        1e16,
        "RLS initial covariance P0 = covariance * diag(1, 1e-4, 1e-8) of [a, b, c] (relative to a unit equation error)"
    ),
    spec!("integral_band_deg", "deg", 2.0, 0.0, 180.0, "the integral acts while |psi~| is inside it (0: no integral)"),
    spec!("trust", "-", 10.0, 1.01, 1e6, "estimates beyond this factor of the design K, T are not used"),
    ParamSpec {
        name: "nomoto_k",
        unit: "1/s",
        default: None,
        range: [-100.0, 100.0],
        description: "initial Nomoto gain K0 (default: the vessel's, from its linearisation)",
    },
    ParamSpec {
        name: "nomoto_t",
        unit: "s",
        default: None,
        range: [-1e5, 1e5],
        description: "initial Nomoto time constant T0 (default: the vessel's)",
    },
    RUDDER_LIMIT,
];

pub(super) fn build_adaptive_lq(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, ADAPTIVE_LQ_PARAMS, &[])?;
    let info = &vessel.info;
    let spec = |n: &str| spec_named(ADAPTIVE_LQ_PARAMS, n);
    let (channel, delta_max) = rudder_and_limit(p, info)?;
    let [k, t] = steering_nomoto(vessel, p, ADAPTIVE_LQ_PARAMS)?;
    let h = vessel.fleet().map(|f| f.config().dt).ok_or_else(|| {
        ParamError::new("type", "adaptive_lq identifies the ship at the fleet's step: build it for a fleet")
    })?;
    let cov = number_of(p, spec("covariance"))?;
    let rls = NomotoRls::new(
        NomotoRls::nomoto_theta(k, t, h),
        [cov, cov * 1e-4, cov * 1e-8],
        number_of(p, spec("forgetting"))?,
    );
    let weights = [number_of(p, spec("lambda"))?, number_of(p, spec("q22"))?];
    let mut c = AdaptiveLq::new(number_of(p, spec("heading_deg"))? * DEG, weights, rls, [k, t], delta_max, channel);
    c.rudder_state = info.rudder.and_then(|a| a.state);
    c.trust = number_of(p, spec("trust"))?;
    c.integral_band = number_of(p, spec("integral_band_deg"))? * DEG;
    Ok(Box::new(c))
}
