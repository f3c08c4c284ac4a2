//! The name registry: models, disturbances and controllers by name, with their parameters, so
//! scenario files, the CLI and Python build them the same way.

use crate::params::{check_keys, check_keys_of, flag, list, number, number_of, ParamError, ParamMap, ParamSpec, DEG};
use vesselsim_control::{ConstantCommand, HeadingPid, HeadingPidGains, LosAutopilot, LosLaw, ZigZag};
use vesselsim_core::controller::Controller;
use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::error::CoreResult;
use vesselsim_core::fleet::{AnyFleet, Fleet, StepConfig};
use vesselsim_core::nalgebra;
use vesselsim_core::vessel::{Vessel, VesselInfo};
use vesselsim_core::vessels::clarke83::HullDimensions;
use vesselsim_core::vessels::nomoto_ship;
use vesselsim_core::vessels::{
    Clarke83, Container, Dsrv, Lcontainer, Mariner, NavalVessel, NavalVesselRudder, Nomoto1, Nomoto2, NorrbinShip,
    NpsAuv, Osv, Otter, Remus100, Remus100Quat, RigidBodyCraft, Semisub, Supply, Tanker,
};
use vesselsim_env::spectra::{Jonswap, JonswapNormalisation};
use vesselsim_env::waves::WaveElevation;
use vesselsim_env::{ConstantCurrent, GaussMarkov, GaussMarkovCurrent, Limiter};

/// A [`ParamSpec`] with a default.
macro_rules! spec {
    ($name:expr, $unit:expr, $default:expr, $lo:expr, $hi:expr, $desc:expr) => {
        ParamSpec { name: $name, unit: $unit, default: Some($default), range: [$lo, $hi], description: $desc }
    };
}

/// A model of the library.
pub struct ModelEntry {
    /// Registry name.
    pub name: &'static str,
    /// Settable model parameters.
    pub params: &'static [ParamSpec],
    build: fn(&ParamMap) -> Result<Box<dyn ModelFactory>, ParamError>,
}

/// A configured model that can make fleets and describe itself.
pub trait ModelFactory {
    /// The model's self-description (with the configured parameter values).
    fn info(&self) -> VesselInfo;
    /// A fleet of `n` vessels at the nominal state.
    fn fleet(&self, n: usize, config: StepConfig, seed: u64) -> CoreResult<Box<dyn AnyFleet>>;
}

struct Factory<V: Vessel + Clone>(V);

impl<V: Vessel + Clone> ModelFactory for Factory<V> {
    fn info(&self) -> VesselInfo {
        self.0.info()
    }
    fn fleet(&self, n: usize, config: StepConfig, seed: u64) -> CoreResult<Box<dyn AnyFleet>> {
        Ok(Box::new(Fleet::new(self.0.clone(), n, config, seed)?))
    }
}

const MARINER_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "u0",
    unit: "m/s",
    default: Some(vesselsim_core::vessels::mariner::MARINER_U0_DEFAULT),
    range: [0.1, 20.0],
    description: "nominal speed U0 (prime-system surge perturbation is about it)",
}];

fn build_mariner(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, MARINER_PARAMS, &[])?;
    Ok(Box::new(Factory(Mariner::new(number_of(p, &MARINER_PARAMS[0])?))))
}

const NO_PARAMS: &[ParamSpec] = &[];

fn build_supply(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, NO_PARAMS, &[])?;
    Ok(Box::new(Factory(Supply::new())))
}

const LCONTAINER_PARAMS: &[ParamSpec] =
    &[ParamSpec { name: "u0", unit: "m/s", default: Some(7.0), range: [0.1, 15.0], description: "service speed U0" }];

fn build_lcontainer(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, LCONTAINER_PARAMS, &[])?;
    Ok(Box::new(Factory(Lcontainer::new(number_of(p, &LCONTAINER_PARAMS[0])?))))
}

fn build_container(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, NO_PARAMS, &[])?;
    Ok(Box::new(Factory(Container)))
}

const TANKER_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "depth",
    unit: "m",
    default: Some(100.0),
    range: [18.5, 1e9],
    description: "water depth h (>= 18.5 m, above the 18.46 m draft; shallow-water effects below about 5 drafts)",
}];

fn build_tanker(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, TANKER_PARAMS, &[])?;
    let t = Tanker::new(number_of(p, &TANKER_PARAMS[0])?).map_err(|e| ParamError::new("depth", e))?;
    Ok(Box::new(Factory(t)))
}

const DSRV_PARAMS: &[ParamSpec] =
    &[ParamSpec { name: "u0", unit: "m/s", default: Some(4.11), range: [0.1, 10.0], description: "cruise speed U0" }];

fn build_dsrv(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, DSRV_PARAMS, &[])?;
    Ok(Box::new(Factory(Dsrv { u0: number_of(p, &DSRV_PARAMS[0])? })))
}

const FRIGATE_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "speed",
    unit: "m/s",
    default: Some(8.5),
    range: [5.0, 12.0],
    description: "constant forward speed U (schedules K, T, n3)",
}];

fn build_frigate(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, FRIGATE_PARAMS, &[])?;
    let m = NorrbinShip::frigate(number_of(p, &FRIGATE_PARAMS[0])?).map_err(|e| ParamError::new("speed", e))?;
    Ok(Box::new(Factory(m)))
}

const ZEEFAKKEL_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "speed",
    unit: "m/s",
    default: Some(4.0),
    range: [1.0, 7.0],
    description: "constant forward speed U (schedules K, T)",
}];

fn build_zeefakkel(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, ZEEFAKKEL_PARAMS, &[])?;
    let m = NorrbinShip::zeefakkel(number_of(p, &ZEEFAKKEL_PARAMS[0])?).map_err(|e| ParamError::new("speed", e))?;
    Ok(Box::new(Factory(m)))
}

const CLARKE83_PARAMS: &[ParamSpec] = &[
    ParamSpec { name: "length", unit: "m", default: Some(100.0), range: [1.0, 500.0], description: "length L" },
    ParamSpec { name: "beam", unit: "m", default: Some(20.0), range: [0.1, 100.0], description: "beam B" },
    ParamSpec { name: "draft", unit: "m", default: Some(10.0), range: [0.1, 50.0], description: "draft T" },
    ParamSpec {
        name: "block_coefficient",
        unit: "-",
        default: Some(0.8),
        range: [0.1, 1.0],
        description: "block coefficient Cb",
    },
    ParamSpec {
        name: "r66",
        unit: "m",
        default: Some(27.0),
        range: [0.1, 200.0],
        description: "yaw radius of gyration about the CG",
    },
    ParamSpec {
        name: "xg",
        unit: "m",
        default: Some(-3.0),
        range: [-100.0, 100.0],
        description: "CG x from the body origin, positive forward",
    },
    ParamSpec {
        name: "t_surge",
        unit: "s",
        default: None,
        range: [0.1, 1e5],
        description: "surge time constant (default: L in seconds)",
    },
    ParamSpec {
        name: "speed",
        unit: "m/s",
        default: Some(5.0),
        range: [0.0, 30.0],
        description: "design speed U at which N(U) is evaluated",
    },
];

fn build_clarke83(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, CLARKE83_PARAMS, &[])?;
    let get = |i: usize| number_of(p, &CLARKE83_PARAMS[i]);
    let length = get(0)?;
    let t_surge = number(p, "t_surge", CLARKE83_PARAMS[6].range)?.unwrap_or(length);
    let hull = HullDimensions {
        length,
        beam: get(1)?,
        draft: get(2)?,
        block_coefficient: get(3)?,
        r66: get(4)?,
        xg: get(5)?,
        t_surge,
    };
    let m = Clarke83::new(hull, get(7)?).map_err(|e| ParamError::new("length", e))?;
    Ok(Box::new(Factory(m)))
}

fn build_naval_vessel_rudder(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, NO_PARAMS, &[])?;
    Ok(Box::new(Factory(NavalVesselRudder::default())))
}

fn build_naval_vessel(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, NO_PARAMS, &[])?;
    Ok(Box::new(Factory(NavalVessel::new())))
}

fn build_semisub(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, NO_PARAMS, &[])?;
    Ok(Box::new(Factory(Semisub::default())))
}

const OTTER_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "payload_mass",
        unit: "kg",
        default: Some(25.0),
        range: [0.0, 100.0],
        description: "payload mass (documented 0-45 kg)",
    },
    ParamSpec {
        name: "payload_x",
        unit: "m",
        default: Some(0.05),
        range: [-1.0, 1.0],
        description: "payload x from CO (forward)",
    },
    ParamSpec {
        name: "payload_y",
        unit: "m",
        default: Some(0.0),
        range: [-1.0, 1.0],
        description: "payload y from CO (starboard)",
    },
    ParamSpec {
        name: "payload_z",
        unit: "m",
        default: Some(-0.35),
        range: [-1.0, 1.0],
        description: "payload z from CO (down)",
    },
    spec!(
        "corrected_kinematics",
        "0/1",
        0.0,
        0.0,
        1.0,
        "1: J(eta) with the state's angles; 0 (default): the source's trim-shifted J(eta - eta_0)"
    ),
];

fn build_otter(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, OTTER_PARAMS, &[])?;
    let g = |i: usize| number_of(p, &OTTER_PARAMS[i]);
    let mut o = Otter::new(g(0)?, [g(1)?, g(2)?, g(3)?]).map_err(|e| ParamError::new("payload_mass", e))?;
    o.corrected_kinematics = flag(p, &OTTER_PARAMS[4])?;
    Ok(Box::new(Factory(o)))
}

const REMUS_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "corrected_surge_fade",
    unit: "0/1",
    default: Some(0.0),
    range: [0.0, 1.0],
    description: "1: surge damping fade exp(-3 sqrt(u^2+v^2)); 0 (default): the source's exp(-3 sqrt(u+v^2))",
}];

fn remus_option(p: &ParamMap) -> Result<bool, ParamError> {
    check_keys_of(p, REMUS_PARAMS, &[])?;
    flag(p, &REMUS_PARAMS[0])
}

fn build_remus100(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    Ok(Box::new(Factory(Remus100::new(remus_option(p)?))))
}

fn build_remus100_quat(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    Ok(Box::new(Factory(Remus100Quat::new(remus_option(p)?))))
}

const OSV_PARAMS: &[ParamSpec] = &[spec!(
    "corrected_added_mass_coriolis",
    "0/1",
    0.0,
    0.0,
    1.0,
    "1: C_A(nu_r) on the relative velocity; 0 (default): the source's C_A(nu)"
)];

fn build_osv(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, OSV_PARAMS, &[])?;
    let mut m = Osv::new();
    m.corrected_added_mass_coriolis = flag(p, &OSV_PARAMS[0])?;
    Ok(Box::new(Factory(m)))
}

const NPS_PARAMS: &[ParamSpec] = &[spec!(
    "corrected_crossflow",
    "0/1",
    0.0,
    0.0,
    1.0,
    "1: pitch cross-flow moment from the strip heave velocity w - x q; 0 (default): the source's w + x q"
)];

fn build_nps_auv(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    check_keys_of(p, NPS_PARAMS, &[])?;
    let mut m = NpsAuv::new();
    m.corrected_crossflow = flag(p, &NPS_PARAMS[0])?;
    Ok(Box::new(Factory(m)))
}

const MARINER_T: f64 = nomoto_ship::MARINER_T1 + nomoto_ship::MARINER_T2 - nomoto_ship::MARINER_T3;

const NOMOTO_COMMON: [ParamSpec; 3] = [
    spec!("speed", "m/s", 7.7175, 0.0, 30.0, "forward speed U (position kinematics only)"),
    spec!("rudder_limit_deg", "deg", 20.0, 0.1, 90.0, "rudder angle limit"),
    spec!("rudder_rate_deg", "deg/s", 5.0, 0.1, 90.0, "rudder rate limit"),
];

const NOMOTO1_PARAMS: &[ParamSpec] = &[
    spec!("k", "1/s", nomoto_ship::MARINER_K, -10.0, 10.0, "Nomoto gain K (default: the Mariner)"),
    spec!("t", "s", MARINER_T, -1e4, 1e4, "time constant T = T1 + T2 - T3 (default: the Mariner)"),
    NOMOTO_COMMON[0],
    NOMOTO_COMMON[1],
    NOMOTO_COMMON[2],
];

const NORRBIN_PARAMS: &[ParamSpec] = &[
    NOMOTO1_PARAMS[0],
    NOMOTO1_PARAMS[1],
    spec!("n3", "-", nomoto_ship::MARINER_NORRBIN[0], -1e9, 1e9, "H_N cubic coefficient (default: Mariner fit)"),
    spec!("n2", "-", nomoto_ship::MARINER_NORRBIN[1], -1e9, 1e9, "H_N quadratic coefficient"),
    spec!("n1", "-", nomoto_ship::MARINER_NORRBIN[2], -1e9, 1e9, "H_N linear coefficient (1 stable, -1 unstable)"),
    spec!("n0", "-", nomoto_ship::MARINER_NORRBIN[3], -1e9, 1e9, "H_N bias"),
    NOMOTO_COMMON[0],
    NOMOTO_COMMON[1],
    NOMOTO_COMMON[2],
];

const NOMOTO2_PARAMS: &[ParamSpec] = &[
    NOMOTO1_PARAMS[0],
    spec!("t1", "s", nomoto_ship::MARINER_T1, -1e4, 1e4, "time constant T1 (default: the Mariner)"),
    spec!("t2", "s", nomoto_ship::MARINER_T2, -1e4, 1e4, "time constant T2"),
    spec!("t3", "s", nomoto_ship::MARINER_T3, -1e4, 1e4, "zero time constant T3"),
    NOMOTO_COMMON[0],
    NOMOTO_COMMON[1],
    NOMOTO_COMMON[2],
];

const BECH_PARAMS: &[ParamSpec] = &[
    NOMOTO2_PARAMS[0],
    NOMOTO2_PARAMS[1],
    NOMOTO2_PARAMS[2],
    NOMOTO2_PARAMS[3],
    spec!("b3", "-", nomoto_ship::MARINER_BECH[0], -1e9, 1e9, "H_B cubic coefficient (default: Mariner fit)"),
    spec!("b2", "-", nomoto_ship::MARINER_BECH[1], -1e9, 1e9, "H_B quadratic coefficient"),
    spec!("b1", "-", nomoto_ship::MARINER_BECH[2], -1e9, 1e9, "H_B linear coefficient"),
    spec!("b0", "-", nomoto_ship::MARINER_BECH[3], -1e9, 1e9, "H_B bias (rudder for a straight course)"),
    NOMOTO_COMMON[0],
    NOMOTO_COMMON[1],
    NOMOTO_COMMON[2],
];

/// Read every spec'd value in order, rejecting unknown keys.
fn values(p: &ParamMap, specs: &[ParamSpec]) -> Result<Vec<f64>, ParamError> {
    check_keys_of(p, specs, &[])?;
    specs.iter().map(|s| number_of(p, s)).collect()
}

fn servo(v: &[f64]) -> nomoto_ship::RudderServo {
    let n = v.len();
    nomoto_ship::RudderServo { max_angle: v[n - 2] * DEG, max_rate: v[n - 1] * DEG }
}

fn nonzero(name: &str, v: f64) -> Result<f64, ParamError> {
    if v == 0.0 {
        Err(ParamError::new(name, "must not be 0"))
    } else {
        Ok(v)
    }
}

fn build_nomoto1(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    let v = values(p, NOMOTO1_PARAMS)?;
    let mut m = Nomoto1::linear(v[0], nonzero("t", v[1])?, v[2]);
    m.servo = servo(&v);
    Ok(Box::new(Factory(m)))
}

fn build_norrbin(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    let v = values(p, NORRBIN_PARAMS)?;
    let mut m = Nomoto1::norrbin(v[0], nonzero("t", v[1])?, [v[2], v[3], v[4], v[5]], v[6]);
    m.servo = servo(&v);
    Ok(Box::new(Factory(m)))
}

fn build_nomoto2(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    let v = values(p, NOMOTO2_PARAMS)?;
    nonzero("t1", v[1])?;
    nonzero("t2", v[2])?;
    let mut m = Nomoto2::linear(nonzero("k", v[0])?, v[1], v[2], v[3], v[4]);
    m.servo = servo(&v);
    Ok(Box::new(Factory(m)))
}

fn build_bech(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    let v = values(p, BECH_PARAMS)?;
    nonzero("t1", v[1])?;
    nonzero("t2", v[2])?;
    let mut m = Nomoto2::bech(nonzero("k", v[0])?, v[1], v[2], v[3], [v[4], v[5], v[6], v[7]], v[8]);
    m.servo = servo(&v);
    Ok(Box::new(Factory(m)))
}

const RIGID_BODY_PARAMS: &[ParamSpec] = &[
    spec!("mass", "kg", 100.0, 1e-6, 1e10, "mass m"),
    ParamSpec {
        name: "inertia",
        unit: "kg*m^2",
        default: None,
        range: [-1e12, 1e12],
        description: "inertia about the CG: 3 (diagonal) or 9 (row-major) numbers (default diag(10, 10, 10))",
    },
    ParamSpec {
        name: "r_g",
        unit: "m",
        default: None,
        range: [-1e3, 1e3],
        description: "CG from the body origin: 3 numbers",
    },
    ParamSpec {
        name: "r_b",
        unit: "m",
        default: None,
        range: [-1e3, 1e3],
        description: "CB from the body origin: 3 numbers",
    },
    ParamSpec {
        name: "added_mass",
        unit: "kg, kg*m, kg*m^2",
        default: None,
        range: [-1e12, 1e12],
        description: "M_A: 6 (diagonal) or 36 (row-major) numbers (default 0)",
    },
    ParamSpec {
        name: "damping_linear",
        unit: "N*s/m, ...",
        default: None,
        range: [-1e12, 1e12],
        description: "D_L: 6 (diagonal) or 36 (row-major) numbers (default diag(10, 10, 10, 1, 1, 1))",
    },
    ParamSpec {
        name: "damping_quadratic",
        unit: "N*s^2/m^2, ...",
        default: None,
        range: [-1e12, 1e12],
        description: "diagonal of the quadratic damping: 6 numbers",
    },
    ParamSpec {
        name: "buoyancy",
        unit: "N",
        default: None,
        range: [0.0, 1e12],
        description: "buoyancy B (submerged restoring; default W = m g, neutral)",
    },
    ParamSpec {
        name: "restoring_matrix",
        unit: "N/m, N*m/rad",
        default: None,
        range: [-1e15, 1e15],
        description: "linear restoring G (floating): 6 or 36 numbers; replaces the submerged model",
    },
    ParamSpec {
        name: "thrusters",
        unit: "-",
        default: None,
        range: [-1e12, 1e12],
        description: "thruster configuration B (tau = B u): 36 row-major numbers (default identity)",
    },
    spec!("coriolis", "0/1", 1.0, 0.0, 1.0, "include C_RB + C_A (0: linear model)"),
];

fn matrix_param<const N: usize>(
    p: &ParamMap,
    key: &str,
    default: nalgebra::SMatrix<f64, N, N>,
) -> Result<nalgebra::SMatrix<f64, N, N>, ParamError> {
    match list(p, key)? {
        None => Ok(default),
        Some(v) if v.len() == N => {
            Ok(nalgebra::SMatrix::<f64, N, N>::from_diagonal(&nalgebra::SVector::<f64, N>::from_column_slice(&v)))
        }
        Some(v) if v.len() == N * N => Ok(nalgebra::SMatrix::<f64, N, N>::from_row_slice(&v)),
        Some(v) => Err(ParamError::new(
            key,
            format!("expected {N} (diagonal) or {} (row-major) numbers, found {}", N * N, v.len()),
        )),
    }
}

fn vector3_param(p: &ParamMap, key: &str) -> Result<nalgebra::Vector3<f64>, ParamError> {
    match list(p, key)? {
        None => Ok(nalgebra::Vector3::zeros()),
        Some(v) if v.len() == 3 => Ok(nalgebra::Vector3::from_column_slice(&v)),
        Some(v) => Err(ParamError::new(key, format!("expected 3 numbers, found {}", v.len()))),
    }
}

fn build_rigid_body(p: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    use vesselsim_core::vessels::rigid_body::{Restoring, RigidBodyParams};
    check_keys_of(p, RIGID_BODY_PARAMS, &[])?;
    let d = RigidBodyParams::default();
    let mass = number_of(p, &RIGID_BODY_PARAMS[0])?;
    let coriolis = flag(p, &RIGID_BODY_PARAMS[10])?;
    let restoring = if p.contains_key("restoring_matrix") {
        if p.contains_key("buoyancy") {
            return Err(ParamError::new(
                "buoyancy",
                "give either buoyancy (submerged) or restoring_matrix (floating), not both",
            ));
        }
        Restoring::Linear(matrix_param(p, "restoring_matrix", nalgebra::Matrix6::zeros())?)
    } else {
        Restoring::Submerged { buoyancy: number(p, "buoyancy", RIGID_BODY_PARAMS[7].range)?.unwrap_or(mass * d.g) }
    };
    let params = RigidBodyParams {
        mass,
        inertia: matrix_param(p, "inertia", d.inertia)?,
        r_g: vector3_param(p, "r_g")?,
        r_b: vector3_param(p, "r_b")?,
        added_mass: matrix_param(p, "added_mass", d.added_mass)?,
        damping_linear: matrix_param(p, "damping_linear", d.damping_linear)?,
        damping_quadratic: match list(p, "damping_quadratic")? {
            None => d.damping_quadratic,
            Some(v) if v.len() == 6 => nalgebra::Vector6::from_column_slice(&v),
            Some(v) => {
                return Err(ParamError::new("damping_quadratic", format!("expected 6 numbers, found {}", v.len())))
            }
        },
        restoring,
        thrusters: matrix_param(p, "thrusters", d.thrusters)?,
        coriolis,
        g: d.g,
    };
    let craft = RigidBodyCraft::new(params).map_err(|e| ParamError::new("mass", e))?;
    Ok(Box::new(Factory(craft)))
}

/// Every model, by name.
pub static MODELS: &[ModelEntry] = &[
    ModelEntry { name: "mariner", params: MARINER_PARAMS, build: build_mariner },
    ModelEntry { name: "clarke83", params: CLARKE83_PARAMS, build: build_clarke83 },
    ModelEntry { name: "container", params: NO_PARAMS, build: build_container },
    ModelEntry { name: "container_linear", params: LCONTAINER_PARAMS, build: build_lcontainer },
    ModelEntry { name: "dsrv", params: DSRV_PARAMS, build: build_dsrv },
    ModelEntry { name: "frigate", params: FRIGATE_PARAMS, build: build_frigate },
    ModelEntry { name: "bech", params: BECH_PARAMS, build: build_bech },
    ModelEntry { name: "nomoto1", params: NOMOTO1_PARAMS, build: build_nomoto1 },
    ModelEntry { name: "nomoto2", params: NOMOTO2_PARAMS, build: build_nomoto2 },
    ModelEntry { name: "norrbin", params: NORRBIN_PARAMS, build: build_norrbin },
    ModelEntry { name: "naval_vessel", params: NO_PARAMS, build: build_naval_vessel },
    ModelEntry { name: "naval_vessel_rudder", params: NO_PARAMS, build: build_naval_vessel_rudder },
    ModelEntry { name: "nps_auv", params: NPS_PARAMS, build: build_nps_auv },
    ModelEntry { name: "osv", params: OSV_PARAMS, build: build_osv },
    ModelEntry { name: "otter", params: OTTER_PARAMS, build: build_otter },
    ModelEntry { name: "remus100", params: REMUS_PARAMS, build: build_remus100 },
    ModelEntry { name: "remus100_quat", params: REMUS_PARAMS, build: build_remus100_quat },
    ModelEntry { name: "rigid_body", params: RIGID_BODY_PARAMS, build: build_rigid_body },
    ModelEntry { name: "semisub", params: NO_PARAMS, build: build_semisub },
    ModelEntry { name: "supply", params: NO_PARAMS, build: build_supply },
    ModelEntry { name: "tanker", params: TANKER_PARAMS, build: build_tanker },
    ModelEntry { name: "zeefakkel", params: ZEEFAKKEL_PARAMS, build: build_zeefakkel },
];

/// Names of the models.
pub fn model_names() -> Vec<&'static str> {
    MODELS.iter().map(|m| m.name).collect()
}

/// The configured model `name` with parameters `params`.
pub fn model(name: &str, params: &ParamMap) -> Result<Box<dyn ModelFactory>, ParamError> {
    let entry = MODELS.iter().find(|m| m.name == name).ok_or_else(|| {
        ParamError::new("vessel", format!("unknown vessel '{name}'; allowed: {}", model_names().join(", ")))
    })?;
    (entry.build)(params)
}

/// A disturbance kind.
pub struct DisturbanceEntry {
    /// Registry name (`type` in scenarios).
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    /// Parameters.
    pub params: &'static [ParamSpec],
    build: fn(&ParamMap) -> Result<Box<dyn Disturbance>, ParamError>,
}

const CURRENT_PARAMS: &[ParamSpec] = &[
    ParamSpec { name: "speed", unit: "m/s", default: None, range: [0.0, 10.0], description: "current speed V_c" },
    ParamSpec {
        name: "direction_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-360.0, 360.0],
        description: "direction the water flows towards, from north clockwise",
    },
    ParamSpec {
        name: "vertical",
        unit: "m/s",
        default: Some(0.0),
        range: [-10.0, 10.0],
        description: "vertical speed w_c, positive down",
    },
    ParamSpec {
        name: "draft",
        unit: "m",
        default: None,
        range: [0.01, 1000.0],
        description: "with profile: the craft's draft T the profile is averaged over",
    },
    ParamSpec {
        name: "water_depth",
        unit: "m",
        default: None,
        range: [0.01, 11000.0],
        description: "profile \"power_law\": water depth d (V_z = speed ((d - z)/d)^(1/7))",
    },
    ParamSpec {
        name: "layer_depth",
        unit: "m",
        default: None,
        range: [0.01, 1000.0],
        description: "profile \"linear\": depth d0 of the wind-driven layer (V_z = speed (d0 - z)/d0)",
    },
];

fn build_current(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    use vesselsim_env::current::{draft_average_linear, draft_average_power_law};
    check_keys_of(p, CURRENT_PARAMS, &["profile"])?;
    let speed = number_of(p, &CURRENT_PARAMS[0])?;
    let dir = number_of(p, &CURRENT_PARAMS[1])? * DEG;
    let w = number_of(p, &CURRENT_PARAMS[2])?;
    let draft = number(p, "draft", CURRENT_PARAMS[3].range)?;
    let depth = number(p, "water_depth", CURRENT_PARAMS[4].range)?;
    let layer = number(p, "layer_depth", CURRENT_PARAMS[5].range)?;
    let text = |k: &str| match p.get(k) {
        None => Ok(None),
        Some(crate::params::ParamValue::Text(t)) => Ok(Some(t.as_str())),
        Some(other) => Err(ParamError::new(k, format!("expected a string, found a {}", other.type_name()))),
    };
    let need = |v: Option<f64>, key: &str, profile: &str| {
        v.ok_or_else(|| ParamError::new(key, format!("required with profile = \"{profile}\"")))
    };
    // `speed` is the surface speed of the profile; the craft feels its average over the draft
    // (environment.md §7.3)
    let mean = match text("profile")? {
        None | Some("uniform") => {
            for (key, v) in [("draft", draft), ("water_depth", depth), ("layer_depth", layer)] {
                if v.is_some() {
                    return Err(ParamError::new(key, "only with profile = \"power_law\" or \"linear\""));
                }
            }
            speed
        }
        Some("power_law") => {
            let (t, d) = (need(draft, "draft", "power_law")?, need(depth, "water_depth", "power_law")?);
            if t > d {
                return Err(ParamError::new("draft", format!("value {t} exceeds water_depth {d}")));
            }
            draft_average_power_law(speed, d, t)
        }
        Some("linear") => {
            let (t, d0) = (need(draft, "draft", "linear")?, need(layer, "layer_depth", "linear")?);
            if t > d0 {
                return Err(ParamError::new("draft", format!("value {t} exceeds layer_depth {d0}")));
            }
            draft_average_linear(speed, d0, t)
        }
        Some(other) => {
            return Err(ParamError::new(
                "profile",
                format!("\"{other}\": allowed \"uniform\", \"power_law\", \"linear\""),
            ))
        }
    };
    ConstantCurrent::new_3d(mean, dir, w)
        .map(|c| Box::new(c) as Box<dyn Disturbance>)
        .map_err(|e| ParamError::new("speed", e.to_string()))
}

const GM_CURRENT_PARAMS: &[ParamSpec] = &[
    spec!("speed", "m/s", 0.5, 0.0, 10.0, "mean current speed"),
    spec!("direction_deg", "deg", 0.0, -360.0, 360.0, "mean direction the water flows towards"),
    spec!("mu", "1/s", 0.0, 0.0, 100.0, "speed Gauss-Markov rate mu (0: random walk)"),
    spec!(
        "sigma",
        "m/s",
        0.01,
        0.0,
        10.0,
        "speed stationary std (mu > 0) or sqrt(q) of the random walk, m/s per sqrt(s)"
    ),
    spec!("min_speed", "m/s", 0.0, 0.0, 10.0, "lower speed limit"),
    spec!("max_speed", "m/s", 1.0, 0.0, 10.0, "upper speed limit"),
    spec!("direction_mu", "1/s", 0.0, 0.0, 100.0, "direction Gauss-Markov rate (0: random walk)"),
    spec!("direction_sigma_deg", "deg", 0.0, 0.0, 180.0, "direction std (or sqrt(q) of the random walk)"),
];

fn build_gm_current(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    check_keys_of(p, GM_CURRENT_PARAMS, &["limiter"])?;
    let limiter = match p.get("limiter") {
        None => Limiter::Reflect,
        Some(crate::params::ParamValue::Text(t)) if t == "reflect" => Limiter::Reflect,
        Some(crate::params::ParamValue::Text(t)) if t == "clamp" => Limiter::Clamp,
        Some(other) => return Err(ParamError::new("limiter", format!("{other:?}: allowed \"reflect\", \"clamp\""))),
    };
    let v: Vec<f64> = GM_CURRENT_PARAMS.iter().map(|s| number_of(p, s)).collect::<Result<_, _>>()?;
    GaussMarkovCurrent::new(
        v[0],
        v[1] * DEG,
        GaussMarkov { mu: v[2], sigma: v[3] },
        GaussMarkov { mu: v[6], sigma: v[7] * DEG },
        [v[4], v[5]],
        limiter,
    )
    .map(|c| Box::new(c) as Box<dyn Disturbance>)
    .map_err(|e| ParamError::new("speed", e.to_string()))
}

const WAVES_PARAMS: &[ParamSpec] = &[
    spec!("hs", "m", 2.0, 0.01, 30.0, "significant wave height H_s"),
    spec!("tp", "s", 8.0, 1.0, 30.0, "peak period T_p (Torsethaugen: of the primary peak)"),
    spec!("gamma", "-", 3.3, 1.0, 20.0, "JONSWAP peak enhancement (1: modified Pierson-Moskowitz)"),
    spec!("direction_deg", "deg", 0.0, -360.0, 360.0, "mean direction the waves travel towards"),
    spec!("components", "-", 100.0, 1.0, 10000.0, "frequency components over [0.5, 4] omega_p"),
    spec!("spreading", "-", 1.0, 0.1, 50.0, "cos-2s spreading exponent s"),
    spec!("directions", "-", 1.0, 1.0, 101.0, "direction bins M (1: long-crested)"),
    ParamSpec {
        name: "u10",
        unit: "m/s",
        default: None,
        range: [0.5, 60.0],
        description: "fetch-limited JONSWAP (with fetch, instead of hs, tp, gamma): wind speed at 10 m",
    },
    ParamSpec {
        name: "fetch",
        unit: "m",
        default: None,
        range: [100.0, 5e6],
        description: "fetch-limited JONSWAP: fetch F",
    },
    ParamSpec {
        name: "length",
        unit: "m",
        default: None,
        range: [1.0, 500.0],
        description: "box-hull length: with beam and draft, apply Froude-Krylov loads",
    },
    ParamSpec { name: "beam", unit: "m", default: None, range: [0.1, 100.0], description: "box-hull beam" },
    ParamSpec { name: "draft", unit: "m", default: None, range: [0.1, 50.0], description: "box-hull draft" },
    ParamSpec {
        name: "drift_time_constant",
        unit: "s",
        default: None,
        range: [1.0, 1e5],
        description: "with a box hull: add second-order drift loads (Gauss-Markov, this time constant)",
    },
];

/// The spec called `name` in the table `specs`. Every caller passes a name written next to its
/// table in this file (the registry tests build every entry), so the lookup cannot miss.
fn spec_named(specs: &'static [ParamSpec], name: &str) -> &'static ParamSpec {
    specs.iter().find(|s| s.name == name).expect("a parameter name of its own table")
}

fn waves_spec(name: &str) -> &'static ParamSpec {
    spec_named(WAVES_PARAMS, name)
}

/// The sea spectrum of `waves` parameters: JONSWAP (hs, tp, gamma), fetch-limited JONSWAP
/// (u10, fetch) or Torsethaugen (hs, tp).
fn sea_spectrum(p: &ParamMap) -> Result<vesselsim_env::waves::SeaSpectrum, ParamError> {
    use vesselsim_env::spectra::{FetchLimitedJonswap, Torsethaugen};
    use vesselsim_env::waves::SeaSpectrum;
    let get = |name: &str| number_of(p, waves_spec(name));
    let opt = |name: &str| number(p, name, waves_spec(name).range);
    let reject = |keys: &[&str], why: &str| -> Result<(), ParamError> {
        match keys.iter().find(|k| p.contains_key(**k)) {
            Some(k) => Err(ParamError::new(*k, why.to_string())),
            None => Ok(()),
        }
    };
    let kind = match p.get("spectrum") {
        None => "jonswap",
        Some(crate::params::ParamValue::Text(t)) => t.as_str(),
        Some(other) => {
            return Err(ParamError::new("spectrum", format!("expected a string, found a {}", other.type_name())))
        }
    };
    Ok(match kind {
        "jonswap" => match (opt("u10")?, opt("fetch")?) {
            (None, None) => Jonswap::new(get("hs")?, get("tp")?, get("gamma")?, JonswapNormalisation::Exact)
                .map_err(|e| ParamError::new("hs", e))?
                .into(),
            (Some(u10), Some(fetch)) => {
                reject(
                    &["hs", "tp", "gamma"],
                    "not with u10 and fetch: the fetch-limited sea sets H_s, T_p and gamma = 3.3",
                )?;
                FetchLimitedJonswap::new(u10, fetch).map_err(|e| ParamError::new("u10", e))?.as_jonswap().into()
            }
            (Some(_), None) => return Err(ParamError::new("fetch", "required with u10 (fetch-limited JONSWAP)")),
            (None, Some(_)) => return Err(ParamError::new("u10", "required with fetch (fetch-limited JONSWAP)")),
        },
        "torsethaugen" => {
            reject(&["gamma", "u10", "fetch"], "not with spectrum = \"torsethaugen\" (H_s and T_p set both peaks)")?;
            let (hs, tp) = (get("hs")?, get("tp")?);
            SeaSpectrum::Torsethaugen {
                spectrum: Torsethaugen::new(hs, tp, true).map_err(|e| ParamError::new("hs", e))?,
                hs,
                tp,
            }
        }
        other => {
            return Err(ParamError::new("spectrum", format!("\"{other}\": allowed \"jonswap\", \"torsethaugen\"")))
        }
    })
}

fn build_waves(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    check_keys_of(p, WAVES_PARAMS, &["spectrum"])?;
    let get = |name: &str| number_of(p, waves_spec(name));
    let opt = |name: &str| number(p, name, waves_spec(name).range);
    let whole = |name: &str| -> Result<usize, ParamError> {
        let v = get(name)?;
        if v.fract() != 0.0 {
            return Err(ParamError::new(name, format!("value {v}: must be a whole number")));
        }
        Ok(v as usize)
    };
    let spectrum = sea_spectrum(p)?;
    let waves = WaveElevation::new(
        spectrum,
        whole("components")?,
        get("direction_deg")? * DEG,
        get("spreading")?,
        whole("directions")?,
    );
    let drift = opt("drift_time_constant")?;
    Ok(Box::new(match (opt("length")?, opt("beam")?, opt("draft")?) {
        (None, None, None) => {
            if drift.is_some() {
                return Err(ParamError::new("drift_time_constant", "needs the box hull: length, beam, draft"));
            }
            waves
        }
        (Some(l), Some(b), Some(t)) => match drift {
            Some(t_d) => waves.with_box_hull(l, b, t).with_drift(t_d),
            None => waves.with_box_hull(l, b, t),
        },
        _ => return Err(ParamError::new("length", "give all of length, beam, draft (box hull) or none")),
    }))
}

const WIND_PARAMS: &[ParamSpec] = &[
    spec!("speed", "m/s", 10.0, 0.0, 100.0, "mean wind speed"),
    spec!("direction_deg", "deg", 0.0, -360.0, 360.0, "direction the air moves towards"),
    spec!("loa", "m", 100.0, 1.0, 500.0, "length overall"),
    spec!("beam", "m", 20.0, 0.5, 100.0, "beam (Isherwood)"),
    spec!("a_lateral", "m^2", 900.0, 0.1, 1e5, "lateral projected area"),
    spec!("a_frontal", "m^2", 300.0, 0.1, 1e5, "frontal (transverse) projected area"),
    spec!("a_superstructure", "m^2", 100.0, 0.0, 1e5, "lateral area of the superstructure (Isherwood)"),
    spec!("perimeter", "m", 100.0, 0.0, 2000.0, "perimeter of the lateral projection (Isherwood)"),
    spec!("centroid", "m", 50.0, 0.0, 500.0, "lateral centroid from the bow (Isherwood)"),
    spec!("masts", "-", 1.0, 0.0, 20.0, "number of mast groups (Isherwood)"),
    spec!("ship_type", "-", 4.0, 1.0, 17.0, "Blendermann ship type 1..17"),
    spec!("s_l", "m", 0.0, -250.0, 250.0, "lateral centroid from midships, forward (Blendermann)"),
    spec!("s_h", "m", 5.0, 0.0, 100.0, "lateral centroid height above the waterline (Blendermann)"),
];

fn build_wind(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    use vesselsim_env::wind::{BlendermannShip, GustSpectrum, IsherwoodShip, Wind, WindCoefficients};
    check_keys_of(p, WIND_PARAMS, &["coefficients", "gust"])?;
    let v: Vec<f64> = WIND_PARAMS.iter().map(|s| number_of(p, s)).collect::<Result<_, _>>()?;
    let coefficients = match p.get("coefficients") {
        None => WindCoefficients::Isherwood(IsherwoodShip {
            loa: v[2],
            beam: v[3],
            a_lateral: v[4],
            a_transverse: v[5],
            a_superstructure: v[6],
            perimeter: v[7],
            centroid: v[8],
            masts: v[9],
        }),
        Some(crate::params::ParamValue::Text(t)) if t == "isherwood" => WindCoefficients::Isherwood(IsherwoodShip {
            loa: v[2],
            beam: v[3],
            a_lateral: v[4],
            a_transverse: v[5],
            a_superstructure: v[6],
            perimeter: v[7],
            centroid: v[8],
            masts: v[9],
        }),
        Some(crate::params::ParamValue::Text(t)) if t == "blendermann" => {
            if v[10].fract() != 0.0 {
                return Err(ParamError::new("ship_type", format!("value {}: a whole number 1..17", v[10])));
            }
            WindCoefficients::Blendermann(BlendermannShip {
                ship_type: v[10] as usize - 1,
                a_frontal: v[5],
                a_lateral: v[4],
                loa: v[2],
                s_l: v[11],
                s_h: v[12],
            })
        }
        Some(other) => {
            return Err(ParamError::new("coefficients", format!("{other:?}: allowed \"isherwood\", \"blendermann\"")))
        }
    };
    let gust = match p.get("gust") {
        None => None,
        Some(crate::params::ParamValue::Text(t)) if t == "harris" => Some(GustSpectrum::Harris),
        Some(crate::params::ParamValue::Text(t)) if t == "davenport" => Some(GustSpectrum::Davenport),
        Some(crate::params::ParamValue::Text(t)) if t == "norsok" => Some(GustSpectrum::Norsok),
        Some(other) => {
            return Err(ParamError::new("gust", format!("{other:?}: allowed \"harris\", \"davenport\", \"norsok\"")))
        }
    };
    Ok(Box::new(match gust {
        None => Wind::new(v[0], v[1] * DEG, coefficients),
        Some(g) => Wind::gusting(v[0], v[1] * DEG, coefficients, g, 100),
    }))
}

const WF_PARAMS: &[ParamSpec] = &[
    spec!("omega0", "rad/s", 0.7, 0.01, 10.0, "(encounter) peak frequency of the wave-frequency motion"),
    spec!("lambda", "-", 0.1, 0.01, 2.0, "relative damping of the oscillators"),
    spec!("sigma_north", "m", 0.0, 0.0, 100.0, "RMS of the north offset"),
    spec!("sigma_east", "m", 0.0, 0.0, 100.0, "RMS of the east offset"),
    spec!("sigma_yaw_deg", "deg", 0.0, 0.0, 90.0, "RMS of the heading offset"),
];

fn build_wf_motion(p: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    let v = values(p, WF_PARAMS)?;
    vesselsim_env::wave_filter::WaveFrequencyMotion::new(v[0], v[1], [v[2], v[3], v[4] * DEG])
        .map(|w| Box::new(w) as Box<dyn Disturbance>)
        .map_err(|e| ParamError::new("omega0", e))
}

/// Every disturbance kind.
pub static DISTURBANCES: &[DisturbanceEntry] = &[
    DisturbanceEntry {
        name: "current",
        description: "constant 2-D or 3-D ocean current in NED (relative-velocity hydrodynamics, Fossen 1994 eq. 3.11); profile = \"uniform\" | \"power_law\" | \"linear\" averages the profile over the draft",
        params: CURRENT_PARAMS,
        build: build_current,
    },
    DisturbanceEntry {
        name: "gauss_markov_current",
        description: "slowly varying current: Gauss-Markov speed and direction with limits (Fossen 1994 eqs. 3.127-3.128); limiter = \"reflect\" | \"clamp\"",
        params: GM_CURRENT_PARAMS,
        build: build_gm_current,
    },
    DisturbanceEntry {
        name: "waves",
        description: "irregular sea: spectrum = \"jonswap\" (exact normalisation; or fetch-limited from u10 and fetch) | \"torsethaugen\" (two-peak, exact); random frequencies and phases per vessel; records the elevation at the vessel; with length, beam, draft also applies first-order Froude-Krylov box loads",
        params: WAVES_PARAMS,
        build: build_waves,
    },
    DisturbanceEntry {
        name: "wind",
        description: "mean wind with Isherwood (1972) or Blendermann (1994) loads from the relative wind; coefficients = \"isherwood\" | \"blendermann\"; gust = \"harris\" | \"davenport\" | \"norsok\" (100 components)",
        params: WIND_PARAMS,
        build: build_wind,
    },
    DisturbanceEntry {
        name: "wave_frequency_motion",
        description: "wave-frequency motion added to the measured pose seen by controllers (y = y_L + y_H, Fossen 1994 eq. 3.68)",
        params: WF_PARAMS,
        build: build_wf_motion,
    },
];

/// The disturbance `kind` with parameters `params`.
pub fn disturbance(kind: &str, params: &ParamMap) -> Result<Box<dyn Disturbance>, ParamError> {
    let entry = DISTURBANCES.iter().find(|d| d.name == kind).ok_or_else(|| {
        let names: Vec<_> = DISTURBANCES.iter().map(|d| d.name).collect();
        ParamError::new("type", format!("unknown disturbance '{kind}'; allowed: {}", names.join(", ")))
    })?;
    (entry.build)(params)
}

/// Builds a controller from its parameters for a model.
type ControllerBuilder = fn(&ParamMap, &VesselInfo) -> Result<Box<dyn Controller>, ParamError>;

/// A controller kind.
pub struct ControllerEntry {
    /// Registry name (`type` in scenarios).
    pub name: &'static str,
    /// One line.
    pub description: &'static str,
    /// Parameters (for `constant`, also every input name, and `<input>_deg` for angles).
    pub params: &'static [ParamSpec],
    build: ControllerBuilder,
}

const BIG: f64 = 1e12;

const CONSTANT_PARAMS: &[ParamSpec] = &[ParamSpec {
    name: "u",
    unit: "model units",
    default: None,
    range: [-BIG, BIG],
    description:
        "all commands as a list in the model's input order; or give each input by name (e.g. delta_c, or delta_c_deg)",
}];

fn build_constant(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    let mut allowed: Vec<String> = vec!["u".into()];
    for s in &info.inputs {
        allowed.push(s.name.to_string());
        if s.unit == "rad" {
            allowed.push(format!("{}_deg", s.name));
        }
    }
    let allowed_ref: Vec<&str> = allowed.iter().map(|s| s.as_str()).collect();
    check_keys(p, &allowed_ref)?;
    let nu = info.inputs.len();
    let mut u = vec![0.0; nu];
    if let Some(v) = list(p, "u")? {
        if v.len() != nu {
            return Err(ParamError::new(
                "u",
                format!("expected {nu} commands ({}), found {}", input_names(info), v.len()),
            ));
        }
        u = v;
    }
    for (k, s) in info.inputs.iter().enumerate() {
        if let Some(v) = number(p, s.name, [-BIG, BIG])? {
            u[k] = v;
        }
        let deg_key = format!("{}_deg", s.name);
        if let Some(v) = number(p, &deg_key, [-BIG, BIG])? {
            u[k] = v * DEG;
        }
    }
    // commands beyond an actuator limit are saturated inside the model, as in MSS
    Ok(Box::new(ConstantCommand { u }))
}

fn input_names(info: &VesselInfo) -> String {
    info.inputs.iter().map(|s| s.name).collect::<Vec<_>>().join(", ")
}

const HEADING_PID_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "heading_deg",
        unit: "deg",
        default: Some(0.0),
        range: [-360.0, 360.0],
        description: "heading set-point psi_d",
    },
    ParamSpec {
        name: "kp",
        unit: "rad/rad",
        default: None,
        range: [0.0, 1e6],
        description: "proportional gain (give kp, kd, ki, or omega_n and zeta)",
    },
    ParamSpec { name: "kd", unit: "s", default: None, range: [0.0, 1e6], description: "derivative gain on yaw rate" },
    ParamSpec { name: "ki", unit: "1/s", default: None, range: [0.0, 1e6], description: "integral gain" },
    ParamSpec {
        name: "omega_n",
        unit: "rad/s",
        default: Some(0.05),
        range: [1e-4, 10.0],
        description: "closed-loop natural frequency (Nomoto pole placement)",
    },
    ParamSpec {
        name: "zeta",
        unit: "-",
        default: Some(1.0),
        range: [0.05, 10.0],
        description: "closed-loop relative damping",
    },
    ParamSpec {
        name: "nomoto_k",
        unit: "1/s",
        default: Some(0.184992),
        range: [1e-6, 100.0],
        description: "Nomoto gain K (default: the Mariner's)",
    },
    ParamSpec {
        name: "nomoto_t",
        unit: "s",
        default: Some(107.21081),
        range: [1e-3, 1e5],
        description: "Nomoto time constant T = T1 + T2 - T3 (default: the Mariner's)",
    },
    ParamSpec {
        name: "rudder_limit_deg",
        unit: "deg",
        default: None,
        range: [0.1, 90.0],
        description: "rudder limit for saturation and anti-windup (default: the model's input limit)",
    },
    ParamSpec {
        name: "channel",
        unit: "-",
        default: Some(0.0),
        range: [0.0, 64.0],
        description: "index of the rudder command among the inputs",
    },
];

fn build_heading_pid(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, HEADING_PID_PARAMS, &[])?;
    Ok(Box::new(heading_pid(p, info)?))
}

/// The heading PID of `p` (keys already checked by the caller).
fn heading_pid(p: &ParamMap, info: &VesselInfo) -> Result<HeadingPid, ParamError> {
    let spec = |n: &str| spec_named(HEADING_PID_PARAMS, n);
    let gains = match (
        number(p, "kp", spec("kp").range)?,
        number(p, "kd", spec("kd").range)?,
        number(p, "ki", spec("ki").range)?,
    ) {
        (Some(kp), Some(kd), Some(ki)) => {
            for k in ["omega_n", "zeta", "nomoto_k", "nomoto_t"] {
                if p.contains_key(k) {
                    return Err(ParamError::new(k, "give either kp, kd, ki or the pole-placement keys, not both"));
                }
            }
            HeadingPidGains { kp, kd, ki }
        }
        (None, None, None) => HeadingPidGains::from_nomoto(
            number_of(p, spec("nomoto_k"))?,
            number_of(p, spec("nomoto_t"))?,
            number_of(p, spec("omega_n"))?,
            number_of(p, spec("zeta"))?,
        )
        .map_err(|e| ParamError::new("omega_n", e.to_string()))?,
        _ => return Err(ParamError::new("kp", "give all three of kp, kd, ki (or none, for pole placement)")),
    };
    let channel = number_of(p, spec("channel"))?;
    if channel.fract() != 0.0 || channel as usize >= info.inputs.len() {
        return Err(ParamError::new(
            "channel",
            format!("must be an input index 0..{} ({})", info.inputs.len() - 1, input_names(info)),
        ));
    }
    let channel = channel as usize;
    let limit = match number(p, "rudder_limit_deg", spec("rudder_limit_deg").range)? {
        Some(d) => d * DEG,
        None => match info.inputs[channel].limits {
            Some([lo, hi]) => hi.min(-lo),
            None => return Err(ParamError::new("rudder_limit_deg", "required: the model's input has no limit")),
        },
    };
    let psi_d = number_of(p, spec("heading_deg"))? * DEG;
    let mut c = HeadingPid::new(gains, psi_d, limit).map_err(|e| ParamError::new("kp", e.to_string()))?;
    c.channel = channel;
    Ok(c)
}

const HEADING_KF_PARAMS: &[ParamSpec] = &[
    spec!("wave_omega0", "rad/s", 0.8, 0.01, 10.0, "Kalman wave filter: wave (encounter) peak frequency"),
    spec!("wave_lambda", "-", 0.1, 0.01, 2.0, "Kalman wave filter: relative damping of the wave model"),
    spec!("wave_gain", "-", 0.02, 1e-9, 100.0, "Kalman wave filter: K_w of the wave model"),
    spec!("sigma_deg", "deg", 0.5, 1e-6, 90.0, "Kalman wave filter: heading measurement noise std"),
    spec!("q_wave", "-", 1.0, 0.0, 1e9, "Kalman wave filter: wave process-noise intensity"),
    spec!("q_r", "rad^2/s^3", 1e-8, 0.0, 1e9, "Kalman wave filter: yaw-rate process-noise intensity"),
    spec!("q_bias", "rad^2/s", 1e-10, 0.0, 1e9, "Kalman wave filter: rudder-bias process-noise intensity"),
];

fn build_heading_kf(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    let pid_keys: Vec<&str> = HEADING_PID_PARAMS.iter().map(|s| s.name).collect();
    check_keys_of(p, HEADING_KF_PARAMS, &pid_keys)?;
    let v: Vec<f64> = HEADING_KF_PARAMS.iter().map(|s| number_of(p, s)).collect::<Result<_, _>>()?;
    let spec = |n: &str| spec_named(HEADING_PID_PARAMS, n);
    let (k, t) = (number_of(p, spec("nomoto_k"))?, number_of(p, spec("nomoto_t"))?);
    let mut pid = p.clone();
    for s in HEADING_KF_PARAMS {
        pid.remove(s.name);
    }
    let design = (k, t, v[0], v[1], v[2], [v[4], v[5], v[6]], (v[3] * DEG).powi(2));
    vesselsim_control::observers::FilteredHeadingAutopilot::new(heading_pid(&pid, info)?, design)
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .map_err(|e| ParamError::new("wave_omega0", e))
}

const HEADING_SMC_PARAMS: &[ParamSpec] = &[
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point psi_ref"),
    spec!("k_hat", "1/s", 0.184992, 1e-6, 100.0, "Nomoto gain estimate (default: the Mariner's)"),
    spec!("t_hat", "s", 107.21081, 1e-3, 1e5, "Nomoto time-constant estimate"),
    spec!("n3_hat", "s^2", 0.0, 0.0, 1e6, "Norrbin cubic term estimate (0: linear Nomoto)"),
    spec!("n1_hat", "-", 1.0, 0.0, 1e3, "Norrbin linear term estimate"),
    spec!("lambda", "rad/s", 0.05, 1e-4, 10.0, "sliding-surface bandwidth"),
    spec!("kd", "-", 0.0, 0.0, 1e6, "linear gain K_d (with k_sigma = 0: a PID)"),
    spec!("k_sigma", "-", 0.1, 0.0, 1e6, "switching gain K_sigma"),
    spec!("phi_b", "rad/s", 0.01, 1e-9, 10.0, "boundary layer"),
    spec!("omega_ref", "rad/s", 0.05, 1e-4, 10.0, "bandwidth of the reference model (s + omega)^3"),
    spec!("rudder_limit_deg", "deg", 35.0, 0.1, 90.0, "rudder command limit"),
];

fn build_heading_smc(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    use vesselsim_control::sliding_mode::{IntegralSmcHeading, SmcHeadingAutopilot};
    let v = values(p, HEADING_SMC_PARAMS)?;
    let smc = IntegralSmcHeading {
        k_hat: v[1],
        t_hat: v[2],
        n3_hat: v[3],
        n1_hat: v[4],
        lambda: v[5],
        kd: v[6],
        k_sigma: v[7],
        phi_b: v[8],
        z: 0.0,
    };
    let mut c =
        SmcHeadingAutopilot::new(smc, v[0] * DEG, v[9], v[10] * DEG).map_err(|e| ParamError::new("k_hat", e))?;
    c.channel =
        crate::trial::rudder_channel(info).map_err(|_| ParamError::new("type", "the model has no rudder command"))?;
    Ok(Box::new(c))
}

const HEADING_MRAS_PARAMS: &[ParamSpec] = &[
    spec!("heading_deg", "deg", 0.0, -360.0, 360.0, "set-point psi_r"),
    spec!("omega_n", "rad/s", 0.05, 1e-4, 10.0, "reference-model natural frequency"),
    spec!("zeta", "-", 1.0, 0.05, 10.0, "reference-model relative damping"),
    spec!("gamma_p", "-", 1e-2, 0.0, 1e6, "adaptation gain of K_p"),
    spec!("gamma_d", "-", 3.0, 0.0, 1e6, "adaptation gain of K_d"),
    spec!("nomoto_k", "1/s", 0.184992, 1e-6, 100.0, "Nomoto K for the initial gains (default: the Mariner's)"),
    spec!("nomoto_t", "s", 107.21081, 1e-3, 1e5, "Nomoto T for the initial gains"),
    spec!("initial_fraction", "-", 1.0, 1e-3, 10.0, "initial gains as a fraction of the ideal K_p*, K_d*"),
    spec!("rudder_limit_deg", "deg", 35.0, 0.1, 90.0, "rudder command limit"),
];

fn build_heading_mras(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    use vesselsim_control::adaptive::{MrasAutopilot, MrasHeading};
    let v = values(p, HEADING_MRAS_PARAMS)?;
    let (wn, z, k, t, f) = (v[1], v[2], v[5], v[6], v[7]);
    let ideal = [t * wn * wn / k, (2.0 * z * wn * t - 1.0) / k];
    if ideal[1] < 0.0 {
        return Err(ParamError::new("omega_n", format!("value {wn}: K_d* < 0, need 2 zeta omega_n T >= 1")));
    }
    let mras = MrasHeading::new(wn, z, [v[3], v[4]], [f * ideal[0], f * ideal[1]])
        .map_err(|e| ParamError::new("omega_n", e))?;
    let mut c = MrasAutopilot::new(mras, v[0] * DEG, v[8] * DEG).map_err(|e| ParamError::new("heading_deg", e))?;
    c.channel =
        crate::trial::rudder_channel(info).map_err(|_| ParamError::new("type", "the model has no rudder command"))?;
    Ok(Box::new(c))
}

const HEADING_LQ_PARAMS: &[ParamSpec] = &[
    spec!("lambda", "-", 10.0, 1e-6, 1e6, "rudder weight lambda in J = int(psi_err^2 + q22 r^2 + lambda delta^2)"),
    spec!("q22", "s^2", 0.0, 0.0, 1e6, "yaw-rate weight q22"),
];

fn build_heading_lq(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    let pid_keys: Vec<&str> = HEADING_PID_PARAMS
        .iter()
        .map(|s| s.name)
        .filter(|n| !["kp", "kd", "ki", "omega_n", "zeta"].contains(n))
        .collect();
    check_keys_of(p, HEADING_LQ_PARAMS, &pid_keys)?;
    let spec = |n: &str| spec_named(HEADING_PID_PARAMS, n);
    let (k, t) = (number_of(p, spec("nomoto_k"))?, number_of(p, spec("nomoto_t"))?);
    let (kp, kd) = vesselsim_control::lq::nomoto_lq_gains(
        k,
        t,
        number_of(p, &HEADING_LQ_PARAMS[0])?,
        number_of(p, &HEADING_LQ_PARAMS[1])?,
    );
    let mut pid = p.clone();
    for key in ["lambda", "q22", "nomoto_k", "nomoto_t"] {
        pid.remove(key);
    }
    for (key, v) in [("kp", kp), ("kd", kd), ("ki", 0.0)] {
        pid.insert(key.into(), crate::params::ParamValue::Number(v));
    }
    Ok(Box::new(heading_pid(&pid, info)?))
}

const LOS_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "waypoints",
        unit: "m",
        default: None,
        range: [-BIG, BIG],
        description: "waypoints as a flat list [x1, y1, x2, y2, ...] (north, east), at least two",
    },
    ParamSpec {
        name: "lookahead",
        unit: "m",
        default: None,
        range: [0.1, 1e6],
        description: "LOS lookahead distance Delta",
    },
    ParamSpec {
        name: "acceptance_radius",
        unit: "m",
        default: None,
        range: [0.1, 1e6],
        description: "circle of acceptance R around each waypoint",
    },
    ParamSpec {
        name: "kappa",
        unit: "-",
        default: Some(0.0),
        range: [0.0, 100.0],
        description: "integral LOS gain (0: plain lookahead LOS)",
    },
];

const DP_PARAMS: &[ParamSpec] = &[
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
];

fn build_dp(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    use vesselsim_control::dp::{DpController, DpGains};
    use vesselsim_core::nalgebra::{DMatrix, DVector, Vector3};
    check_keys_of(p, DP_PARAMS, &[])?;
    let names: Vec<&str> = info.inputs.iter().map(|s| s.name).collect();
    if names != ["tau_x", "tau_y", "tau_n"] {
        return Err(ParamError::new(
            "type",
            format!("dp needs a model whose inputs are tau_x, tau_y, tau_n; '{}' has {}", info.name, names.join(", ")),
        ));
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
    let m_default = is_supply.then(|| supply.mass_matrix().diagonal().into());
    let d_default = is_supply.then(|| supply.damping_matrix().diagonal().into());
    let omega = vec3("omega", Some([0.3, 0.3, 0.1]))?;
    let zeta = number_of(p, spec_named(DP_PARAMS, "zeta"))?;
    let gains = DpGains::pole_placement(
        vec3("mass_diag", m_default)?,
        vec3("damping_diag", d_default)?,
        omega,
        Vector3::repeat(zeta),
    );
    let (b, n_max) = match (list(p, "b")?, list(p, "n_max")?) {
        (None, None) => {
            let t = [0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 0.0, 0.0, 30.0, 22.0, -38.1, 38.1];
            let k = [2.4, 2.4, 17.6, 17.6];
            (DMatrix::from_fn(3, 4, |i, j| t[4 * i + j] * k[j]), DVector::from_vec(vec![250.0, 250.0, 160.0, 160.0]))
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
        _ => return Err(ParamError::new("b", "give both b and n_max, or neither (the supply vessel's thrusters)")),
    };
    let eta_ref =
        Vector3::new(number_of(p, &DP_PARAMS[0])?, number_of(p, &DP_PARAMS[1])?, number_of(p, &DP_PARAMS[2])? * DEG);
    let t_n = number_of(p, spec_named(DP_PARAMS, "t_n"))?;
    DpController::new(gains, b, n_max, t_n, omega.map(|w| 5.0 / w), eta_ref)
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .map_err(|e| ParamError::new("b", e))
}

fn build_los(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    let pid_keys: Vec<&str> = HEADING_PID_PARAMS.iter().map(|s| s.name).filter(|n| *n != "heading_deg").collect();
    check_keys_of(p, LOS_PARAMS, &pid_keys)?;
    let flat = list(p, "waypoints")?.ok_or_else(|| ParamError::new("waypoints", "required key is missing"))?;
    if flat.len() % 2 != 0 || flat.len() < 4 {
        return Err(ParamError::new(
            "waypoints",
            format!("{} numbers: give x, y pairs of at least two waypoints", flat.len()),
        ));
    }
    let waypoints: Vec<[f64; 2]> = flat.chunks_exact(2).map(|c| [c[0], c[1]]).collect();
    let kappa = number_of(p, &LOS_PARAMS[3])?;
    let law = if kappa > 0.0 { LosLaw::Integral { kappa } } else { LosLaw::Lookahead };
    let mut pid_params = p.clone();
    for k in ["waypoints", "lookahead", "acceptance_radius", "kappa"] {
        pid_params.remove(k);
    }
    let pid = heading_pid(&pid_params, info)?;
    LosAutopilot::new(waypoints, number_of(p, &LOS_PARAMS[1])?, number_of(p, &LOS_PARAMS[2])?, law, pid)
        .map(|c| Box::new(c) as Box<dyn Controller>)
        .map_err(|e| ParamError::new("waypoints", e))
}

const ZIGZAG_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "rudder_deg",
        unit: "deg",
        default: Some(10.0),
        range: [0.1, 90.0],
        description: "rudder amplitude delta",
    },
    ParamSpec {
        name: "switch_deg",
        unit: "deg",
        default: Some(10.0),
        range: [0.1, 180.0],
        description: "heading change psi_sw at which the rudder reverses",
    },
];

fn build_zigzag(p: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, ZIGZAG_PARAMS, &[])?;
    if info.inputs.is_empty() {
        return Err(ParamError::new("type", "the model has no inputs"));
    }
    Ok(Box::new(ZigZag::new(number_of(p, &ZIGZAG_PARAMS[0])? * DEG, number_of(p, &ZIGZAG_PARAMS[1])? * DEG)))
}

/// Every controller kind.
pub static CONTROLLERS: &[ControllerEntry] = &[
    ControllerEntry { name: "constant", description: "constant actuator commands", params: CONSTANT_PARAMS, build: build_constant },
    ControllerEntry {
        name: "heading_pid",
        description: "PID heading autopilot: smallest-signed-angle error, derivative on yaw rate, back-calculation anti-windup at the rudder limit",
        params: HEADING_PID_PARAMS,
        build: build_heading_pid,
    },
    ControllerEntry { name: "zigzag", description: "zig-zag manoeuvre delta/psi_sw (Kempf)", params: ZIGZAG_PARAMS, build: build_zigzag },
    ControllerEntry {
        name: "heading_kf",
        description: "heading_pid acting on the low-frequency heading and yaw rate of a Kalman wave filter (Fossen 1994 §6.1.4): the rudder does not chase first-order wave motion",
        params: HEADING_KF_PARAMS,
        build: build_heading_kf,
    },
    ControllerEntry {
        name: "heading_smc",
        description: "integral sliding-mode heading autopilot (MSS integralSMCheading, Fossen 2021 eq. 16.479) with a third-order reference model (default estimates: the Mariner's)",
        params: HEADING_SMC_PARAMS,
        build: build_heading_smc,
    },
    ControllerEntry {
        name: "heading_mras",
        description: "model-reference adaptive heading autopilot (Van Amerongen 1982): PD gains adapted by Lyapunov laws to follow a second-order reference model",
        params: HEADING_MRAS_PARAMS,
        build: build_heading_mras,
    },
    ControllerEntry {
        name: "heading_lq",
        description: "LQ heading autopilot on the Nomoto model (Fossen 1994 §6.3.3): delta = -Kp e - Kd r from the CARE's closed form for lambda, q22 (default: the Mariner's K, T)",
        params: HEADING_LQ_PARAMS,
        build: build_heading_lq,
    },
    ControllerEntry {
        name: "dp",
        description: "dynamic positioning of a tau_x/tau_y/tau_n model: MIMO PID (R^T form, pole placement, set-point filter 5/omega), generalised-inverse allocation to thrusters with first-order saturated shafts (default: the supply vessel's 4)",
        params: DP_PARAMS,
        build: build_dp,
    },
    ControllerEntry {
        name: "los",
        description: "waypoint following: lookahead or integral LOS guidance with circle-of-acceptance switching, and the heading_pid as a course autopilot (its gain keys apply)",
        params: LOS_PARAMS,
        build: build_los,
    },
];

/// The controller `kind` for a model described by `info`, with parameters `params`.
pub fn controller(kind: &str, params: &ParamMap, info: &VesselInfo) -> Result<Box<dyn Controller>, ParamError> {
    let entry = CONTROLLERS.iter().find(|d| d.name == kind).ok_or_else(|| {
        let names: Vec<_> = CONTROLLERS.iter().map(|d| d.name).collect();
        ParamError::new("type", format!("unknown controller '{kind}'; allowed: {}", names.join(", ")))
    })?;
    (entry.build)(params, info)
}

/// Everything `vesselsim list --json` prints.
pub fn catalogue() -> serde_json::Value {
    let models: Vec<_> = MODELS
        .iter()
        .map(|m| {
            let info = (m.build)(&ParamMap::new()).map(|f| f.info()).ok();
            serde_json::json!({"name": m.name, "params": m.params, "info": info})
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
    use super::*;
    use vesselsim_core::integrator::Method;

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
            // every spec'd parameter with a default is accepted at its default
            let mut p = ParamMap::new();
            for s in entry.params {
                if let Some(d) = s.default {
                    p.insert(s.name.to_string(), crate::params::ParamValue::Number(d));
                }
            }
            model(entry.name, &p).unwrap_or_else(|e| panic!("{} with defaults: {e}", entry.name));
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
        let j = sea(&[("hs", N(3.0)), ("tp", N(9.0)), ("gamma", N(2.0))]);
        let e = Jonswap::new(3.0, 9.0, 2.0, JonswapNormalisation::Exact).unwrap();
        assert!(ws.iter().all(|&w| j.density(w) == e.density(w)) && j.hs() == 3.0);
        // fetch-limited: the same function as the Hasselmann form, H_s its output
        let f = vesselsim_env::spectra::FetchLimitedJonswap::new(15.0, 1e5).unwrap();
        let s = sea(&[("u10", N(15.0)), ("fetch", N(1e5))]);
        assert!(ws.iter().all(|&w| (s.density(w) / f.density(w) - 1.0).abs() < 1e-12));
        assert!((s.hs() - f.significant_height()).abs() < 1e-12);
        let t = sea(&[("spectrum", Text("torsethaugen".into())), ("hs", N(4.0)), ("tp", N(8.0))]);
        let e = vesselsim_env::spectra::Torsethaugen::new(4.0, 8.0, true).unwrap();
        assert!(ws.iter().all(|&w| t.density(w) == e.density(w)));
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
        let info = model("mariner", &ParamMap::new()).unwrap().info();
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
        let info = model("mariner", &ParamMap::new()).unwrap().info();
        let c = controller("heading_lq", &pm(&[("heading_deg", N(30.0)), ("lambda", N(10.0))]), &info).unwrap();
        assert_eq!(c.name(), "heading_pid", "an LQ-tuned PD autopilot");
        let e = controller("heading_lq", &pm(&[("kp", N(1.0))]), &info).err().unwrap();
        assert_eq!(e.key, "kp", "the gains come from the LQ design");
        let e = controller("heading_lq", &pm(&[("lambda", N(-1.0))]), &info).err().unwrap();
        assert_eq!(e.key, "lambda");
    }
}
