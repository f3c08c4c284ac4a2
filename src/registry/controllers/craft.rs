//! Controllers of particular craft: dynamic positioning (`dp`), the foil-borne craft's
//! flying height (`foil_height`) and the surface effect ship's ride control (`ses_ride`).

use super::{pose_states, VesselContext};
use crate::params::{check_keys_of, choice, list, number, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{from_control, spec, spec_named};
use vesselsim_core::controller::Controller;

pub(super) const DP_PARAMS: &[ParamSpec] = &[
    spec!("x", "m", 0.0, -1e9, 1e9, "set-point north"),
    spec!("y", "m", 0.0, -1e9, 1e9, "set-point east"),
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point heading"),
    ParamSpec {
        name: "omega",
        unit: "rad/s",
        default: None,
        range: [1e-4, 10.0],
        description: "closed-loop natural frequencies [surge, sway, yaw] (default [0.3, 0.3, 0.1])",
    },
    spec!("zeta", "-", 1.0, 0.05, 10.0, "relative damping (all DOFs)"),
    spec!("t_n", "s", 1.0, 0.01, 100.0, "thruster shaft time constant"),
    ParamSpec {
        name: "b",
        unit: "N/rpm^2",
        default: None,
        range: [-1e12, 1e12],
        description: "thrust matrix B (3 x r, row-major), tau = B |n|n (default: the supply vessel's 4 thrusters)",
    },
    ParamSpec {
        name: "n_max",
        unit: "rpm",
        default: None,
        range: [1e-6, 1e6],
        description: "shaft limits, one per thruster (default [250, 250, 160, 160])",
    },
    ParamSpec {
        name: "mass_diag",
        unit: "kg, kg, kg m^2",
        default: None,
        range: [1e-9, 1e15],
        description: "diag(M) for the gains (default: the supply vessel's)",
    },
    ParamSpec {
        name: "damping_diag",
        unit: "N s/m, N s/m, N m s",
        default: None,
        range: [0.0, 1e15],
        description: "diag(D) for the gains (default: the supply vessel's)",
    },
    ParamSpec {
        name: "weights",
        unit: "-",
        default: None,
        range: [1e-12, 1e12],
        description: "allocation weights W, one per thruster (default 1): |n|n = W^-1 B^T (B W^-1 B^T)^-1 tau spares a heavily weighted thruster",
    },
    ParamSpec {
        name: "saturation",
        unit: "-",
        default: None,
        range: [0.0, 0.0],
        description: "\"none\" (default: the shafts' own limit, control.md 10), \"clip\", \"scale\" (keeps the force's direction) or \"redistribute\" (to the free thrusters): the allocation limited to |n|n <= n_max^2 (3.4)",
    },
    ParamSpec {
        name: "observer",
        unit: "-",
        default: None,
        range: [0.0, 0.0],
        description: "\"none\" (default: the measured pose) or \"passive\": the PID on the passive observer's low-frequency estimates (9.5), wave-frequency motion filtered out",
    },
    spec!("observer_omega0", "rad/s", 0.8976, 0.01, 10.0, "observer: wave peak frequency omega_0 (all DOFs; default 7 s waves)"),
    spec!("observer_lambda", "-", 0.1, 0.01, 1.0, "observer: relative damping lambda of the wave model"),
    spec!("observer_zeta_n", "-", 1.0, 0.1, 10.0, "observer: notch damping zeta_n (> lambda)"),
    spec!("observer_omega_c_ratio", "-", 1.1, 1.0001, 100.0, "observer: cut-off omega_c / omega_0 (> 1)"),
    spec!("observer_t_b", "s", 1000.0, 1.0, 1e6, "observer: bias time constant T_b"),
    ParamSpec {
        name: "observer_k4",
        unit: "kg/s, kg/s, kg m^2/s",
        default: None,
        range: [0.0, 1e15],
        description: "observer: K_4 diagonal [surge, sway, yaw], K_3 = 0.1 K_4 (default: diag(M) diag(0.1, 0.1, 0.01))",
    },
    spec!("wind_feedforward", "-", 0.0, 0.0, 1.0, "1: subtract the wind loads the craft's anemometer and wind model estimate (a wind disturbance's) from tau"),
];

pub(super) fn build_dp(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    let info = &vessel.info;
    use vesselsim_control::dp::{DpController, DpGains};
    use vesselsim_core::nalgebra::{DMatrix, DVector, Vector3};
    check_keys_of(p, DP_PARAMS, &[])?;
    if let Some(w) = crate::params::number(p, "wind_feedforward", [0.0, 1.0])? {
        if w != 0.0 && w != 1.0 {
            return Err(ParamError::new("wind_feedforward", format!("value {w}: 0 or 1")));
        }
    }
    let names: Vec<&str> = info.inputs.iter().map(|s| s.name).collect();
    let thrusters = info.thrusters.as_ref();
    if names != ["tau_x", "tau_y", "tau_n"] && thrusters.is_none() {
        return Err(ParamError::new(
            "type",
            format!(
                "dp needs a model whose inputs are tau_x, tau_y, tau_n or that states its thrusters (osv); '{}' has {}",
                info.name,
                names.join(", ")
            ),
        ));
    }
    if thrusters.is_some() {
        for key in ["b", "n_max", "t_n"] {
            if p.contains_key(key) {
                return Err(ParamError::new(
                    key,
                    format!("'{}' has its own thrusters: dp commands them (no {key} here)", info.name),
                ));
            }
        }
    }
    let vec3 = |key: &str, default: Option<[f64; 3]>| -> Result<Vector3<f64>, ParamError> {
        match list(p, key)? {
            Some(v) if v.len() == 3 => {
                let spec = spec_named(DP_PARAMS, key);
                if let Some(bad) = v.iter().find(|x| !(x.is_finite() && **x >= spec.range[0] && **x <= spec.range[1])) {
                    return Err(ParamError::new(
                        key,
                        format!("value {bad} out of range [{}, {}]", spec.range[0], spec.range[1]),
                    ));
                }
                Ok(Vector3::new(v[0], v[1], v[2]))
            }
            Some(v) => Err(ParamError::new(key, format!("{} numbers: give 3 (surge, sway, yaw)", v.len()))),
            None => default
                .map(Vector3::from)
                .ok_or_else(|| ParamError::new(key, format!("required for the model '{}'", info.name))),
        }
    };
    let supply = vesselsim_core::vessels::Supply::new();
    let is_supply = info.name == "supply";
    let diag = |m: &[[f64; 3]; 3]| [m[0][0], m[1][1], m[2][2]];
    let m_default = match thrusters {
        Some(t) => Some(diag(&t.mass)),
        None => is_supply.then(|| supply.mass_matrix().diagonal().into()),
    };
    let d_default = match thrusters {
        Some(t) => Some(diag(&t.damping)),
        None => is_supply.then(|| supply.damping_matrix().diagonal().into()),
    };
    let omega = vec3("omega", Some([0.3, 0.3, 0.1]))?;
    let zeta = number_of(p, spec_named(DP_PARAMS, "zeta"))?;
    let gains = DpGains::pole_placement(
        vec3("mass_diag", m_default)?,
        vec3("damping_diag", d_default)?,
        omega,
        Vector3::repeat(zeta),
    );
    let v = |n: &str| number_of(p, spec_named(DP_PARAMS, n));
    let eta_ref = Vector3::new(v("x")?, v("y")?, v("heading_deg")? * DEG);
    let t_f = omega.map(|w| 5.0 / w);
    let mut c = match thrusters {
        Some(t) => DpController::on_thrusters(gains, t.units.clone(), t_f, eta_ref).map_err(from_control)?,
        None => {
            let (b, n_max) = match (list(p, "b")?, list(p, "n_max")?) {
                (None, None) => {
                    let t = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 30.0, 22.0, -38.1, 38.1];
                    let k = [2.4, 2.4, 17.6, 17.6];
                    (
                        DMatrix::from_fn(3, 4, |i, j| t[4 * i + j] * k[j]),
                        DVector::from_vec(vec![250.0, 250.0, 160.0, 160.0]),
                    )
                }
                (Some(b), Some(n)) => {
                    if b.len() != 3 * n.len() || n.is_empty() {
                        return Err(ParamError::new(
                            "b",
                            format!("{} numbers for {} thrusters: give 3 x r row-major", b.len(), n.len()),
                        ));
                    }
                    (DMatrix::from_row_slice(3, n.len(), &b), DVector::from_vec(n))
                }
                _ => {
                    return Err(ParamError::new(
                        "b",
                        "give both b and n_max, or neither (the supply vessel's thrusters)",
                    ))
                }
            };
            let t_n = number_of(p, spec_named(DP_PARAMS, "t_n"))?;
            DpController::new(gains, b, n_max, t_n, t_f, eta_ref).map_err(from_control)?
        }
    };
    if let Some(w) = list(p, "weights")? {
        let r = c.n_max.len();
        if w.len() != r {
            return Err(ParamError::new("weights", format!("{} numbers: give one per thruster ({r})", w.len())));
        }
        let range = spec_named(DP_PARAMS, "weights").range;
        if let Some(bad) = w.iter().find(|x| !(**x >= range[0] && **x <= range[1])) {
            return Err(ParamError::new("weights", format!("element {bad} out of range [{}, {}]", range[0], range[1])));
        }
        c = c.with_weights(DVector::from_vec(w)).map_err(from_control)?;
    }
    use vesselsim_control::allocation::Saturation;
    if thrusters.is_some() {
        // the model's thrusters: within their ratings by default
        match choice(p, "saturation", &["clip", "scale", "none", "redistribute"])? {
            "scale" => c = c.with_saturation(Saturation::Scale),
            "none" => c.clear_saturation(),
            "redistribute" => {
                return Err(ParamError::new(
                    "saturation",
                    "\"redistribute\": not for azimuth thrusters (their limit is on |f|, not per column); allowed \"clip\", \"scale\", \"none\"",
                ))
            }
            _ => {}
        }
    } else {
        match choice(p, "saturation", &["none", "clip", "scale", "redistribute"])? {
            "clip" => c = c.with_saturation(Saturation::Clip),
            "scale" => c = c.with_saturation(Saturation::Scale),
            "redistribute" => c = c.with_saturation(Saturation::Redistribute),
            _ => {}
        }
    }
    let observer_keys = [
        "observer_omega0",
        "observer_lambda",
        "observer_zeta_n",
        "observer_omega_c_ratio",
        "observer_t_b",
        "observer_k4",
    ];
    if choice(p, "observer", &["none", "passive"])? == "passive" {
        // M and D: the supply vessel's own (3 x 3), else the diagonals the gains use
        let (m, d) = if let Some(t) = thrusters {
            let dm = |a: &[[f64; 3]; 3]| DMatrix::from_fn(3, 3, |i, j| a[i][j]);
            (dm(&t.mass), dm(&t.damping))
        } else if is_supply {
            let dm = |a: &vesselsim_core::nalgebra::Matrix3<f64>| DMatrix::from_fn(3, 3, |i, j| a[(i, j)]);
            (dm(supply.mass_matrix()), dm(supply.damping_matrix()))
        } else {
            (
                DMatrix::from_diagonal(&DVector::from_column_slice(vec3("mass_diag", None)?.as_slice())),
                DMatrix::from_diagonal(&DVector::from_column_slice(vec3("damping_diag", None)?.as_slice())),
            )
        };
        let k4 = match list(p, "observer_k4")? {
            Some(_) => vec3("observer_k4", None)?,
            None => Vector3::new(m[(0, 0)] * 0.1, m[(1, 1)] * 0.1, m[(2, 2)] * 0.01),
        };
        let (lambda, zeta_n) = (v("observer_lambda")?, v("observer_zeta_n")?);
        if zeta_n <= lambda {
            return Err(ParamError::new(
                "observer_zeta_n",
                format!("value {zeta_n}: must exceed observer_lambda = {lambda} (the notch, 9.5)"),
            ));
        }
        let observer = vesselsim_control::observers::PassiveDpObserver::new(
            &m,
            &d,
            [v("observer_omega0")?; 3],
            [lambda; 3],
            zeta_n,
            v("observer_omega_c_ratio")?,
            v("observer_t_b")?,
            k4.into(),
        )
        .map_err(from_control)?;
        c = c.with_observer(observer);
    } else if let Some(k) = observer_keys.iter().find(|k| p.contains_key(**k)) {
        return Err(ParamError::new(*k, "only with observer = \"passive\""));
    }
    if v("wind_feedforward")? != 0.0 {
        c = c.with_wind_feedforward();
    }
    Ok(Box::new(c))
}

pub(super) const FOIL_HEIGHT_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "height",
        unit: "m",
        default: None,
        range: [-10.0, 10.0],
        description: "flying height of the CG above the mean free surface (default: the vessel's nominal height, -z)",
    },
    ParamSpec {
        name: "roll_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-30.0, 30.0],
        description: "roll angle held",
    },
    ParamSpec {
        name: "pitch_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-30.0, 30.0],
        description: "pitch angle held",
    },
    ParamSpec {
        name: "height_tolerance",
        unit: "m",
        default: Some(0.01),
        range: [1e-6, 10.0],
        description: "Bryson weight of the height error: Q = 1/tolerance^2",
    },
    ParamSpec {
        name: "angle_tolerance_deg",
        unit: "deg",
        default: Some(1.0),
        range: [1e-6, 90.0],
        description: "Bryson weight of the roll and pitch errors",
    },
    ParamSpec {
        name: "servo_tolerance_deg",
        unit: "deg",
        default: Some(5.0),
        range: [1e-6, 90.0],
        description: "Bryson weight of each input's excursion: R = 1/tolerance^2",
    },
    ParamSpec {
        name: "integral_time",
        unit: "s",
        default: Some(1.0),
        range: [1e-3, 1e4],
        description: "integral action: each error's integral weighted as the error over this time",
    },
];

pub(super) fn build_foil_height(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    use vesselsim_control::lqi::{Lqi, LqiWeights};
    check_keys_of(p, FOIL_HEIGHT_PARAMS, &[])?;
    let spec = |n: &str| spec_named(FOIL_HEIGHT_PARAMS, n);
    let fleet = vessel
        .fleet()
        .ok_or_else(|| ParamError::new("type", "foil_height linearises its vessel: build it for a fleet"))?;
    let info = &vessel.info;
    let (x0, u0) = (info.nominal_state.clone(), info.nominal_input.clone());
    let states = pose_states(fleet, &x0, [2, 3, 4], "foil_height", "heave z, roll and pitch")?;
    let height = match number(p, "height", spec("height").range)? {
        Some(h) => h,
        None => -x0[states[0]],
    };
    let refs = [-height, number_of(p, spec("roll_deg"))? * DEG, number_of(p, spec("pitch_deg"))? * DEG];
    let angle = number_of(p, spec("angle_tolerance_deg"))? * DEG;
    let weights = LqiWeights {
        output_tolerance: vec![number_of(p, spec("height_tolerance"))?, angle, angle],
        integral_time: number_of(p, spec("integral_time"))?,
        input_tolerance: number_of(p, spec("servo_tolerance_deg"))? * DEG,
    };
    let (a, b) = vesselsim_control::linearise::jacobians(fleet, &x0, &u0).map_err(from_control)?;
    let c = Lqi::design("foil_height", (&a, &b), (&x0, &u0), &states, &refs, &weights).map_err(|e| {
        ParamError::new("type", format!("foil_height: no stabilising LQ design for '{}': {e}", info.name))
    })?;
    Ok(Box::new(c.labelled(&["z", "phi", "theta"])))
}

pub(super) const SES_RIDE_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "gain",
        unit: "m^2",
        default: Some(3.0),
        range: [0.0, 1e3],
        description: "passive: vent area change per unit of cushion pressure perturbation mu_u (dA_v = gain mu_u)",
    },
    ParamSpec {
        name: "acceleration_tolerance",
        unit: "m/s^2",
        default: Some(0.3),
        range: [1e-6, 100.0],
        description: "lq: Bryson weight of the heave acceleration",
    },
    ParamSpec {
        name: "vent_tolerance",
        unit: "m^2",
        default: Some(0.2),
        range: [1e-6, 100.0],
        description: "lq: Bryson weight of the vent area change",
    },
    ParamSpec {
        name: "vent_area",
        unit: "m^2",
        default: Some(1.0),
        range: [0.0, 1e3],
        description: "mean vent opening A_v0: the vent closes at dA_v = -vent_area",
    },
    ParamSpec {
        name: "vent_area_max",
        unit: "m^2",
        default: Some(2.0),
        range: [0.0, 1e3],
        description: "largest vent opening: dA_v <= vent_area_max - vent_area",
    },
];

pub(super) fn build_ses_ride(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    use vesselsim_control::ride_control::RideControl;
    check_keys_of(p, SES_RIDE_PARAMS, &["method"])?;
    let spec = |n: &str| spec_named(SES_RIDE_PARAMS, n);
    let info = &vessel.info;
    let cushion = info.cushion.ok_or_else(|| {
        ParamError::new(
            "type",
            format!("ses_ride needs a model with an air cushion and a vent; '{}' has none", info.name),
        )
    })?;
    let (mean, max) = (number_of(p, spec("vent_area"))?, number_of(p, spec("vent_area_max"))?);
    if max < mean {
        return Err(ParamError::new(
            "vent_area_max",
            format!("value {max}: below the mean opening vent_area = {mean}"),
        ));
    }
    let limits = [-mean, max - mean];
    let nx = info.states.len();
    let method = match p.get("method") {
        None => "passive",
        Some(crate::params::ParamValue::Text(t)) => t.as_str(),
        Some(other) => {
            return Err(ParamError::new("method", format!("expected a string, found a {}", other.type_name())))
        }
    };
    let c = match method {
        "passive" => {
            for k in ["acceleration_tolerance", "vent_tolerance"] {
                if p.contains_key(k) {
                    return Err(ParamError::new(k, "only with method = \"lq\""));
                }
            }
            RideControl::passive(number_of(p, spec("gain"))?, nx, cushion.vent, cushion.pressure, cushion.p_0, limits)
        }
        "lq" => {
            if p.contains_key("gain") {
                return Err(ParamError::new("gain", "only with method = \"passive\" (lq computes its gains)"));
            }
            let fleet = vessel
                .fleet()
                .ok_or_else(|| ParamError::new("type", "ses_ride lq linearises its vessel: build it for a fleet"))?;
            let (a, b) = vesselsim_control::linearise::jacobians(fleet, &info.nominal_state, &info.nominal_input)
                .map_err(from_control)?;
            // the heave acceleration the state produces: the row of the heave rate's derivative
            let heave = (0..nx)
                .find(|&j| {
                    let mut x = info.nominal_state.clone();
                    x[j] += 1.0;
                    matches!(fleet.pose_of(0, &x), Ok((_, nu)) if nu[2] != 0.0)
                })
                .ok_or_else(|| {
                    ParamError::new("type", "ses_ride lq needs a model whose state holds its heave velocity")
                })?;
            let row: Vec<f64> = (0..nx).map(|j| a[(heave, j)]).collect();
            let (a_rows, b_rows): (Vec<f64>, Vec<f64>) = (
                (0..nx * nx).map(|k| a[(k / nx, k % nx)]).collect(),
                (0..nx * b.ncols()).map(|k| b[(k / b.ncols(), k % b.ncols())]).collect(),
            );
            let tol = (number_of(p, spec("acceleration_tolerance"))?, number_of(p, spec("vent_tolerance"))?);
            RideControl::lq(&a_rows, &b_rows, nx, cushion.vent, cushion.pressure, cushion.p_0, &row, tol, limits)
        }
        other => return Err(ParamError::new("method", format!("\"{other}\": allowed \"passive\", \"lq\""))),
    }
    .map_err(from_control)?;
    Ok(Box::new(c))
}
