//! `depth`: an AUV's depth through its stern plane (Fossen 1994 §4.4.3; control.md §5.2),
//! designed on the craft's own pitch/depth linearisation.

use super::{pose_states, VesselContext};
use crate::params::{check_keys_of, choice, list, number, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{from_control, spec, spec_named};
use vesselsim_control::depth::DepthController;
use vesselsim_core::controller::Controller;
use vesselsim_core::nalgebra::{Matrix3, Vector3};

pub(super) const DEPTH_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "depth",
        unit: "m",
        default: None,
        range: [-1e4, 1e4],
        description: "depth set-point z_c (down), required",
    },
    ParamSpec {
        name: "method",
        unit: "-",
        default: None,
        range: [0.0, 0.0],
        description: "\"sims\" (default): SIMS sliding mode on [q, theta, z]; \"pid\": PID on the depth with pitch and pitch-rate feedback (integral action)",
    },
    ParamSpec {
        name: "poles",
        unit: "rad/s",
        default: None,
        range: [-100.0, -1e-4],
        description: "sims: the two nonzero poles p2, p3 of A - b k^T (default [-0.5, -0.6], control.md 5.2); pid: the four closed-loop poles with the integral (default [-0.3, -0.4, -0.5, -0.6])",
    },
    spec!("eta", "1/s", 0.05, 1e-9, 100.0, "sims: switching gain eta"),
    spec!("phi", "-", 0.1, 1e-9, 100.0, "sims: boundary layer of tanh(sigma/phi)"),
    spec!("omega_n", "rad/s", 0.1, 1e-4, 10.0, "third-order depth reference: natural frequency"),
    spec!("zeta", "-", 1.0, 0.05, 10.0, "third-order depth reference: relative damping"),
    ParamSpec {
        name: "stern_limit_deg",
        unit: "deg",
        default: None,
        range: [0.1, 90.0],
        description: "stern-plane command limit (default: the model's input limit)",
    },
];

pub(super) fn build_depth(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    Ok(Box::new(depth_controller(p, vessel)?))
}

/// The depth law of `p` for the vessel.
pub(super) fn depth_controller(p: &ParamMap, vessel: &VesselContext) -> Result<DepthController, ParamError> {
    check_keys_of(p, DEPTH_PARAMS, &[])?;
    let info = &vessel.info;
    let spec = |n: &str| spec_named(DEPTH_PARAMS, n);
    let plane = info.stern_plane.ok_or_else(|| {
        ParamError::new("type", format!("depth needs a model with a stern plane; '{}' has none", info.name))
    })?;
    let pid = choice(p, "method", &["sims", "pid"])? == "pid";
    if pid {
        if let Some(k) = ["eta", "phi"].iter().find(|k| p.contains_key(**k)) {
            return Err(ParamError::new(*k, "only with method = \"sims\""));
        }
    }
    let depth =
        number(p, "depth", spec("depth").range)?.ok_or_else(|| ParamError::new("depth", "required key is missing"))?;
    let n_poles = if pid { 4 } else { 2 };
    let poles = match list(p, "poles")? {
        None if pid => vec![-0.3, -0.4, -0.5, -0.6],
        None => vec![-0.5, -0.6],
        Some(v)
            if v.len() == n_poles
                && v.iter().all(|x| (-100.0..=-1e-4).contains(x))
                && v.iter().enumerate().all(|(i, x)| v[..i].iter().all(|y| y != x)) =>
        {
            v
        }
        Some(v) => {
            return Err(ParamError::new(
                "poles",
                format!("{v:?}: give {n_poles} distinct numbers in [-100, -1e-4] rad/s"),
            ))
        }
    };
    let fleet =
        vessel.fleet().ok_or_else(|| ParamError::new("type", "depth linearises its vessel: build it for a fleet"))?;
    let (x0, u0) = (info.nominal_state.clone(), info.nominal_input.clone());
    // q = nu[4], theta = eta[4], z = eta[2]
    let [iq, itheta, iz] = pose_states(fleet, &x0, [10, 4, 2], "depth", "pitch rate q, pitch and depth")?;
    let (a, b) = vesselsim_control::linearise::jacobians(fleet, &x0, &u0).map_err(from_control)?;
    let rows = [iq, itheta, iz];
    let am = Matrix3::from_fn(|i, j| a[(rows[i], rows[j])]);
    // the plane acts through its actual angle where the model has plane dynamics
    let bv = Vector3::from_fn(|i, _| match plane.state {
        Some(k) => a[(rows[i], k)],
        None => b[(rows[i], plane.command)],
    });
    let (_, nu) = fleet.pose_of(0, &x0).map_err(|e| ParamError::new("type", e.to_string()))?;
    let limit = match number(p, "stern_limit_deg", spec("stern_limit_deg").range)? {
        Some(d) => d * DEG,
        None => match info.inputs[plane.command].limits {
            Some([lo, hi]) => hi.min(-lo),
            None => return Err(ParamError::new("stern_limit_deg", "required: the model's stern plane has no limit")),
        },
    };
    let reference = (number_of(p, spec("omega_n"))?, number_of(p, spec("zeta"))?);
    if pid {
        let c = DepthController::pid(
            &am,
            &bv,
            nu[0],
            [poles[0], poles[1], poles[2], poles[3]],
            reference,
            depth,
            limit,
            plane.command,
        )
        .map_err(from_control)?;
        return Ok(c);
    }
    let (eta, phi) = (number_of(p, spec("eta"))?, number_of(p, spec("phi"))?);
    let c =
        DepthController::sims(&am, &bv, nu[0], [poles[0], poles[1]], eta, phi, reference, depth, limit, plane.command)
            .map_err(from_control)?;
    Ok(c)
}
