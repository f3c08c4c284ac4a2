//! Multipurpose naval vessel: 4-DOF surge–sway–roll–yaw manoeuvring model of the second-order
//! modulus type (Blanke & Christensen 1993; MSS `navalvessel.m` by T. Perez; spec
//! `navalvessel.md`). Lpp = 51.5 m, 357 m³.

use crate::current::{surface_current_body, surface_current_rate};
use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::{Matrix3, SVector, Vector3};

/// State `[u v p r phi psi x y]` (m/s, m/s, rad/s, rad/s, rad, rad, m, m): the source's six states
/// and the NED position (ẋ = u cos ψ − v sin ψ, ẏ = u sin ψ + v cos ψ, as the reference runs
/// integrate it alongside).
pub type NavalVesselState = SVector<f64, 8>;
/// Input τ = `[X Y K N]` (N, N, N·m, N·m) in body axes; positive N turns to starboard.
pub type NavalVesselInput = SVector<f64, 4>;

const RHO: f64 = 1014.0;
const G: f64 = 9.81;
const DISP: f64 = 357.0;
const M: f64 = DISP * RHO;
const IZZ: f64 = 47.934e6;
const IXX: f64 = 2.3763e6;
const GM: f64 = 1.1;
const XG: f64 = -3.38;
const VCG: f64 = 3.36;
const DRAUGHT: f64 = 2.3;
const XUDOT: f64 = -17400.0;
const XUAU: f64 = -1.96e+003;
const YVDOT: f64 = -393000.0;
const YPDOT: f64 = -296000.0;
const YRDOT: f64 = -1400000.0;
const YAUV: f64 = -11800.0;
const YUR: f64 = 131000.0;
const YVAV: f64 = -3700.0;
const YVAR: f64 = -794000.0;
const YRAV: f64 = -182000.0;
const YBAUV: f64 = 10800.0;
const YBAUR: f64 = 251000.0;
const YBUU: f64 = -74.0;
const KVDOT: f64 = 296000.0;
const KPDOT: f64 = -774000.0;
const KRDOT: f64 = 0.0;
const KAUV: f64 = 9260.0;
const KUR: f64 = -102000.0;
const KVAV: f64 = 29300.0;
const KVAR: f64 = 621000.0;
const KRAV: f64 = 142000.0;
const KBAUV: f64 = -8400.0;
const KBAUR: f64 = -196000.0;
const KBUU: f64 = -1180.0;
const KAUP: f64 = -15500.0;
const KPAP: f64 = -416000.0;
const KP: f64 = -500000.0;
const NVDOT: f64 = 538000.0;
const NPDOT: f64 = 0.0;
const NRDOT: f64 = -38.7e6;
const NAUV: f64 = -92000.0;
const NAUR: f64 = -4710000.0;
const NRAR: f64 = -202000000.0;
const NRAV: f64 = -15600000.0;
const NBAUV: f64 = -214000.0;
const NBUAR: f64 = -4980000.0;
const NBUAU: f64 = -8000.0;

/// The naval vessel (no parameters): forces Xh, Yh, Kh, Nh of spec §4.2, rigid-body centripetal
/// terms, roll restoring −ρ g GM ∇ φ + K_φφφ φ³ (ρ = 1014), and the non-symmetric mass matrix
/// solved for (u̇; v̇, ṗ, ṙ); φ̇ = p, ψ̇ = r (no Euler coupling, as the source). Quirk kept: the
/// N_{φ|uv|} term multiplies φ|u φ| as the source writes it. Hydrodynamic terms use the velocity
/// relative to the current; the rigid-body terms use the absolute velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct NavalVessel {
    m11: f64,
    m3_inv: Matrix3<f64>,
}

impl Default for NavalVessel {
    fn default() -> Self {
        Self::new()
    }
}

impl NavalVessel {
    /// zG = −(VCG − D) (m), CG above the origin at the waterline.
    pub const ZG: f64 = -(VCG - DRAUGHT);

    /// The model with the source's coefficients.
    pub fn new() -> Self {
        let zg = Self::ZG;
        let m3 = Matrix3::new(
            M - YVDOT,
            -(M * zg + YPDOT),
            M * XG - YRDOT,
            -(M * zg + KVDOT),
            IXX - KPDOT,
            -KRDOT,
            M * XG - NVDOT,
            -NPDOT,
            IZZ - NRDOT,
        );
        NavalVessel { m11: M - XUDOT, m3_inv: m3.try_inverse().expect("mass matrix is invertible") }
    }

    /// The source function: ẋ of [u v p r φ ψ] for τ = [X Y K N].
    pub fn native_derivative(&self, x: &[f64; 6], tau: [f64; 4]) -> [f64; 6] {
        let s = NavalVesselState::from([x[0], x[1], x[2], x[3], x[4], x[5], 0.0, 0.0]);
        let d = self.derivative(0.0, &s, &NavalVesselInput::from(tau), &Loads::ZERO);
        [d[0], d[1], d[2], d[3], d[4], d[5]]
    }
}

impl Vessel for NavalVessel {
    type State = NavalVesselState;
    type Input = NavalVesselInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo {
            name: "naval_vessel",
            description: "Multipurpose naval vessel, 4-DOF surge-sway-roll-yaw (Blanke & Christensen 1993), Lpp = 51.5 m, 357 m^3; forces in",
            states: vec![
                s("u", "m/s", "surge speed over ground"),
                s("v", "m/s", "sway speed over ground"),
                s("p", "rad/s", "roll rate"),
                s("r", "rad/s", "yaw rate"),
                s("phi", "rad", "roll angle"),
                s("psi", "rad", "yaw angle"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            inputs: vec![
                s("tau_x", "N", "surge force X"),
                s("tau_y", "N", "sway force Y"),
                s("tau_k", "N*m", "roll moment K"),
                s("tau_n", "N*m", "yaw moment N (positive turns to starboard)"),
            ],
            nominal_state: self.nominal_state().as_slice().to_vec(),
            parameters: Vec::<Parameter>::new(),
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &NavalVesselState, tau: &NavalVesselInput, loads: &Loads) -> NavalVesselState {
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, &loads.current_ned);
        let [duc, dvc] = surface_current_rate(x[3], [uc, vc]);
        let (u, v, p, r, phi) = (x[0] - uc, x[1] - vc, x[2], x[3], x[4]);
        let (ua, va) = (x[0], x[1]);
        let zg = Self::ZG;

        let xh = XUAU * u * u.abs() + (0.33 * M) * v * r;
        let yh = YAUV * u.abs() * v
            + YUR * u * r
            + YVAV * v * v.abs()
            + YVAR * v * r.abs()
            + YRAV * r * v.abs()
            + YBAUV * phi * (u * v).abs()
            + YBAUR * phi * (u * r).abs()
            + YBUU * phi * u * u;
        let kbbb = -0.325 * M * G;
        let kh = KAUV * u.abs() * v
            + KUR * u * r
            + KVAV * v * v.abs()
            + KVAR * v * r.abs()
            + KRAV * r * v.abs()
            + KBAUV * phi * (u * v).abs()
            + KBAUR * phi * (u * r).abs()
            + KBUU * phi * u * u
            + KAUP * u.abs() * p
            + KPAP * p * p.abs()
            + KP * p
            + kbbb * phi * phi * phi
            - (RHO * G * GM * DISP) * phi;
        let nh = NAUV * u.abs() * v
            + NAUR * u.abs() * r
            + NRAR * r * r.abs()
            + NRAV * r * v.abs()
            + NBAUV * phi * (u * phi).abs()
            + NBUAR * phi * u * r.abs()
            + NBUAU * phi * u * u.abs();
        let xc = M * (r * va + XG * r * r - zg * p * r);
        let yc = -M * ua * r;
        let kc = M * zg * ua * r;
        let nc = -M * XG * ua * r;
        let f1 = xh + xc + tau[0] + loads.tau[0];
        let f = Vector3::new(
            yh + yc + tau[1] + loads.tau[1],
            kh + kc + tau[2] + loads.tau[3],
            nh + nc + tau[3] + loads.tau[5],
        );
        let vpr = self.m3_inv * f;
        NavalVesselState::from([
            f1 / self.m11 + duc,
            vpr[0] + dvc,
            vpr[1],
            vpr[2],
            p,
            r,
            cpsi * ua - spsi * va,
            spsi * ua + cpsi * va,
        ])
    }

    #[inline]
    fn eta(&self, x: &NavalVesselState) -> [f64; 6] {
        [x[6], x[7], 0.0, x[4], 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &NavalVesselState) -> [f64; 6] {
        [x[0], x[1], 0.0, x[2], 0.0, x[3]]
    }

    /// 8 m/s straight ahead (the nominal speed).
    fn nominal_state(&self) -> NavalVesselState {
        NavalVesselState::from([8.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 6], tau: [f64; 4], e: [f64; 6]) {
        let d = NavalVessel::new().native_derivative(&x, tau);
        for i in 0..6 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12, "[{i}] {:e} vs {:e} (rel {err:e})", d[i], e[i]);
        }
    }

    #[test]
    fn spot_values() {
        check([8.0, 0.0, 0.0, 0.0, 0.0, 0.0], [0.0; 4], [-0.33062904917790814, -0.0, 0.0, 0.0, 0.0, 0.0]);
        check(
            [8.0, 0.1, 0.01, 0.02, 0.05, 0.3],
            [1e5, 1e4, -2e4, 1e6],
            [-0.065603305868771028, 0.036882261582501012, -0.09495761769071516, 0.002906694667095853, 0.01, 0.02],
        );
        check(
            [-2.0, -0.3, -0.02, -0.01, -0.1, -1.0],
            [0.0, 0.0, 0.0, -5e5],
            [0.024351104307350064, -0.10498246764143604, 0.12473512485229196, -0.0052282145718420808, -0.02, -0.01],
        );
        check(
            [6.0, 0.5, 0.05, -0.03, 0.2, 2.0],
            [1e5, 0.0, 0.0, 0.0],
            [0.054141996436459873, 0.22134259859969413, -0.23219239110270642, 0.010031017712599103, 0.05, -0.03],
        );
        check(
            [8.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1e6],
            [-0.33062904917790814, -0.0027535533509437057, 7.6670749583110652e-05, 0.011486823523941319, 0.0, 0.0],
        );
    }
}

/// State `[u v p r phi psi x y delta]`: the naval vessel's states plus the actual rudder angle
/// (rad, positive to starboard).
pub type NavalVesselRudderState = SVector<f64, 9>;
/// Input `[delta_c, tau_x]`: rudder command (rad, positive to starboard) and surge thrust (N).
pub type NavalVesselRudderInput = SVector<f64, 2>;

/// Rudder force of the MSS Simulink "Rudder" block (spec §6) at effective angle α (rad, the
/// source's sign: positive gives +Y at the stern, a turn to port) and relative speed V (m/s):
/// q = ½ρAV², C_L = dC_L sat(α, 23°), τ = [−D, L, −(VCG − ½s_p)L, −LCG L] with ρ = 1025, A = 3 m²,
/// AR = 3, dC_L = 1.25/stall, C_D = C_L²/(0.9πAR) + 0.0065.
pub fn naval_rudder_forces(alpha: f64, v: f64) -> [f64; 4] {
    let stall = 23.0 * std::f64::consts::PI / 180.0;
    let (rho, a, ar, cd0, sp, lcg) = (1025.0, 3.0, 3.0, 0.0065, 1.5, 19.82);
    let q = 0.5 * rho * a * v * v;
    let cl = 1.25 / stall * alpha.clamp(-stall, stall);
    let lift = cl * q;
    let drag = (cl * cl / (0.9 * std::f64::consts::PI * ar) + cd0) * q;
    [-drag, lift, -(VCG - 0.5 * sp) * lift, -lcg * lift]
}

/// The naval vessel with its optional rudder and steering machine (MSS Simulink demo
/// `demoNavalVesselMano`, spec §6): δ̇ = sat((sat(δ_c, 45°) − δ)/0.2 s, 20°/s), rudder forces of
/// [`naval_rudder_forces`] at the speed through the water (the demo feeds a constant 7 m/s; the
/// actual speed is used here, identical at 7 m/s), plus the commanded surge thrust. vesselsim's
/// δ is positive to starboard (the block's rudder turns to port for a positive angle).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct NavalVesselRudder {
    hull: NavalVessel,
}

impl Vessel for NavalVesselRudder {
    type State = NavalVesselRudderState;
    type Input = NavalVesselRudderInput;

    fn info(&self) -> VesselInfo {
        let mut info = self.hull.info();
        info.name = "naval_vessel_rudder";
        info.description = "Naval vessel (Blanke & Christensen 1993) with the MSS rudder and steering machine (45 deg, 20 deg/s, 0.2 s)";
        info.states.push(Signal {
            name: "delta",
            unit: "rad",
            description: "actual rudder angle, positive to starboard",
            limits: None,
        });
        let d = std::f64::consts::PI / 180.0;
        info.inputs = vec![
            Signal {
                name: "delta_c",
                unit: "rad",
                description: "rudder command, positive to starboard (45 deg, 20 deg/s)",
                limits: Some([-45.0 * d, 45.0 * d]),
            },
            Signal {
                name: "tau_x",
                unit: "N",
                description: "surge thrust (1960 U^2 balances the drag at U)",
                limits: None,
            },
        ];
        info.nominal_state = self.nominal_state().as_slice().to_vec();
        info
    }

    #[inline]
    fn derivative(
        &self,
        t: f64,
        x: &NavalVesselRudderState,
        u: &NavalVesselRudderInput,
        loads: &Loads,
    ) -> NavalVesselRudderState {
        let d = std::f64::consts::PI / 180.0;
        let delta_src = -x[8];
        let delta_c_src = -u[0];
        let delta_dot_src = ((delta_c_src.clamp(-45.0 * d, 45.0 * d) - delta_src) / 0.2).clamp(-20.0 * d, 20.0 * d);
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, &loads.current_ned);
        let speed = ((x[0] - uc) * (x[0] - uc) + (x[1] - vc) * (x[1] - vc)).sqrt();
        let f = naval_rudder_forces(delta_src, speed);
        let hull_x = NavalVesselState::from_fn(|i, _| x[i]);
        let tau = NavalVesselInput::new(f[0] + u[1], f[1], f[2], f[3]);
        let dh = self.hull.derivative(t, &hull_x, &tau, loads);
        NavalVesselRudderState::from([dh[0], dh[1], dh[2], dh[3], dh[4], dh[5], dh[6], dh[7], -delta_dot_src])
    }

    #[inline]
    fn eta(&self, x: &NavalVesselRudderState) -> [f64; 6] {
        [x[6], x[7], 0.0, x[4], 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &NavalVesselRudderState) -> [f64; 6] {
        [x[0], x[1], 0.0, x[2], 0.0, x[3]]
    }

    /// 7 m/s straight ahead (the demo's start).
    fn nominal_state(&self) -> NavalVesselRudderState {
        let mut x = NavalVesselRudderState::zeros();
        x[0] = 7.0;
        x
    }
}

#[cfg(test)]
mod rudder_tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        ((a - b) / b).abs() < 1e-12
    }

    #[test]
    fn rudder_block_spot_values() {
        let f = naval_rudder_forces(0.1, 7.0);
        let e = [-1350.900026711189, 23459.352114493697, -61228.909018828548, -464964.35890926508];
        assert!((0..4).all(|i| close(f[i], e[i])), "{f:?}");
        let f = naval_rudder_forces(-0.5, 7.0);
        let e = [-14367.396904150075, -94171.875, 245788.59375, 1866486.5625];
        assert!((0..4).all(|i| close(f[i], e[i])), "{f:?}");
    }

    #[test]
    fn hull_with_rudder_spot_value_and_starboard_turn() {
        let m = NavalVesselRudder::default();
        let mut x = m.nominal_state();
        x[8] = -0.1; // source rudder +0.1 rad = vesselsim -0.1 (to port)
        let d = m.derivative(0.0, &x, &NavalVesselRudderInput::new(-0.1, 96040.0), &Loads::ZERO);
        let e = [-0.0035606408750472702, 0.050857549601307603, -0.020851990430070182, -0.0043328956025419692, 0.0, 0.0];
        for i in 0..6 {
            let ok = if e[i] == 0.0 { d[i].abs() < 1e-15 } else { close(d[i], e[i]) };
            assert!(ok, "[{i}] {:e} vs {:e}", d[i], e[i]);
        }
        assert!(d[3] < 0.0, "source-positive rudder turns to port");
        x[8] = 0.1;
        let d = m.derivative(0.0, &x, &NavalVesselRudderInput::new(0.1, 96040.0), &Loads::ZERO);
        assert!(d[3] > 0.0, "vesselsim-positive rudder turns to starboard");
    }
}
