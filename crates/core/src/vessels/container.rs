//! High-speed container ship: 4-DOF surge–sway–roll–yaw nonlinear model with propeller, rudder
//! and shaft dynamics (Son & Nomoto 1982; MSS `container.m`; spec `container.md`). L = 175 m.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::vessel::{Loads, Parameter, Signal, Vessel, VesselInfo};
use nalgebra::SVector;
use std::f64::consts::PI;

/// State `[u v r x y psi p phi delta n_rpm]` (m/s, m/s, rad/s, m, m, rad, rad/s, rad, rad, rpm);
/// δ positive turns to starboard; n the actual shaft speed (must stay > 0).
pub type ContainerState = SVector<f64, 10>;
/// Input `[delta_c, n_c_rpm]`: commanded rudder (rad, positive to starboard) and shaft speed (rpm).
pub type ContainerInput = SVector<f64, 2>;

/// Length (m).
pub const CONTAINER_LENGTH: f64 = 175.0;
const DEG: f64 = PI / 180.0;

// spec §5, exactly as in the source
const M: f64 = 0.00792;
const MX: f64 = 0.000238;
const MY: f64 = 0.007049;
const IX: f64 = 0.0000176;
const ALPHAY: f64 = 0.05;
const LX: f64 = 0.0313;
const LY: f64 = 0.0313;
const IZ: f64 = 0.000456;
const JX: f64 = 0.0000034;
const JZ: f64 = 0.000419;
const G: f64 = 9.81;
const NABLA: f64 = 21222.0;
const AR: f64 = 33.0376;
const DELTA_AR: f64 = 1.8219;
const D_PROP: f64 = 6.533;
const RHO: f64 = 1025.0;
const T_DED: f64 = 0.175;
const XUU: f64 = -0.0004226;
const XVR: f64 = -0.00311;
const XRR: f64 = 0.00020;
const XPHIPHI: f64 = -0.00020;
const XVV: f64 = -0.00386;
const KV: f64 = 0.0003026;
const KR: f64 = -0.000063;
const KP: f64 = -0.0000075;
const KPHI: f64 = -0.000021;
const KVVV: f64 = 0.002843;
const KRRR: f64 = -0.0000462;
const KVVR: f64 = -0.000588;
const KVRR: f64 = 0.0010565;
const KVVPHI: f64 = -0.0012012;
const KVPHIPHI: f64 = -0.0000793;
const KRRPHI: f64 = -0.000243;
const KRPHIPHI: f64 = 0.00003569;
const YV: f64 = -0.0116;
const YR: f64 = 0.00242;
const YP: f64 = 0.0;
const YPHI: f64 = -0.000063;
const YVVV: f64 = -0.109;
const YRRR: f64 = 0.00177;
const YVVR: f64 = 0.0214;
const YVRR: f64 = -0.0405;
const YVVPHI: f64 = 0.04605;
const YVPHIPHI: f64 = 0.00304;
const YRRPHI: f64 = 0.009325;
const YRPHIPHI: f64 = -0.001368;
const NV: f64 = -0.0038545;
const NR: f64 = -0.00222;
const NP: f64 = 0.000213;
const NPHI: f64 = -0.0001424;
const NVVV: f64 = 0.001492;
const NRRR: f64 = -0.00229;
const NVVR: f64 = -0.0424;
const NVRR: f64 = 0.00156;
const NVVPHI: f64 = -0.019058;
const NVPHIPHI: f64 = -0.0053766;
const NRRPHI: f64 = -0.0038592;
const NRPHIPHI: f64 = 0.0024195;
const KK: f64 = 0.631;
const EPSILON: f64 = 0.921;
const XR: f64 = -0.5;
const WP: f64 = 0.184;
const TAU_P: f64 = 1.09;
const XP: f64 = -0.526;
const CPV: f64 = 0.0;
const CPR: f64 = 0.0;
const GA: f64 = 0.088;
const CRR: f64 = -0.156;
const CRRRR: f64 = -0.275;
const CRRRV: f64 = 1.96;
const CRX: f64 = 0.71;
const AH: f64 = 0.237;
const ZR: f64 = 0.033;
const XH: f64 = -0.48;

/// The container ship (no parameters).
///
/// Prime system with the speed U = √(u_r² + v_r²) from the state (relative to the current);
/// rudder 10°, 5°/s; shaft 160 rpm with time constant T_m = 5.65/n s (n > 0.3 rps) else 18.83 s;
/// propeller K_T = 0.527 − 0.455 J; rudder inflow u_R, v_R and normal force F_N; X', Y', K', N'
/// of spec §4.6 and the coupled sway–roll–yaw inertia solved in closed form (spec §4.7).
/// Kinematics: ẋ = u cos ψ − v sin ψ cos φ, ẏ = u sin ψ + v cos ψ cos φ, ψ̇ = r cos φ, φ̇ = p.
///
/// Domain (spec §8): U > 0 and n > 0 (the source errors otherwise); a vessel leaving it is
/// marked diverged. Environmental loads `tau` enter as prime forces with ρ = 1025 kg/m³.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Container;

impl Container {
    /// The source function in native conventions (identical to the public ones for this model)
    /// with no current: returns (ẋ, U).
    pub fn native_derivative(&self, x: &[f64; 10], ui: [f64; 2]) -> ([f64; 10], f64) {
        let d = self.derivative(0.0, &ContainerState::from(*x), &ContainerInput::from(ui), &Loads::ZERO);
        let mut out = [0.0; 10];
        out.copy_from_slice(d.as_slice());
        (out, (x[0] * x[0] + x[1] * x[1]).sqrt())
    }
}

impl Vessel for Container {
    type State = ContainerState;
    type Input = ContainerInput;

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo {
            name: "container",
            description: "High-speed container ship, 4-DOF surge-sway-roll-yaw with propeller, rudder and shaft dynamics (Son & Nomoto 1982), L = 175 m",
            states: vec![
                s("u", "m/s", "surge speed over ground"),
                s("v", "m/s", "sway speed over ground"),
                s("r", "rad/s", "yaw rate"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("psi", "rad", "yaw angle"),
                s("p", "rad/s", "roll rate"),
                s("phi", "rad", "roll angle"),
                s("delta", "rad", "actual rudder angle, positive to starboard"),
                s("n_rpm", "rpm", "actual shaft speed (> 0)"),
            ],
            inputs: vec![
                Signal {
                    name: "delta_c",
                    unit: "rad",
                    description: "commanded rudder angle, positive to starboard (limited to 10 deg, rate 5 deg/s)",
                    limits: Some([-10.0 * DEG, 10.0 * DEG]),
                },
                Signal {
                    name: "n_c_rpm",
                    unit: "rpm",
                    description: "commanded shaft speed (limited to 160 rpm)",
                    limits: Some([-160.0, 160.0]),
                },
            ],
            nominal_state: self.nominal_state().as_slice().to_vec(),
            parameters: Vec::<Parameter>::new(),
        }
    }

    #[inline(always)]
    fn derivative(&self, _t: f64, x: &ContainerState, ui: &ContainerInput, loads: &Loads) -> ContainerState {
        let l = CONTAINER_LENGTH;
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, &loads.current_ned);
        let [duc, dvc] = surface_current_rate(x[2], [uc, vc]);
        let (ur, vr) = (x[0] - uc, x[1] - vc);
        let big_u = (ur * ur + vr * vr).sqrt();

        // prime states; shaft speeds round-tripped through the prime system as in the source
        let u = ur / big_u;
        let v = vr / big_u;
        let r = x[2] * l / big_u;
        let p = x[6] * l / big_u;
        let phi = x[7];
        let delta = x[8];
        let n = (x[9] / 60.0) * l / big_u * big_u / l;
        let mut n_c = (ui[1] / 60.0) * l / big_u * big_u / l;

        // rudder servo
        let delta_c = ship_limit(ui[0], 10.0 * DEG);
        let delta_dot = ship_limit(delta_c - delta, 5.0 * DEG);
        // shaft
        n_c = ship_limit(n_c, 160.0 / 60.0);
        let tm = if n > 0.3 { 5.65 / n } else { 18.83 };
        let n_dot = (n_c - n) / tm * 60.0;

        let w = RHO * G * NABLA / (RHO * l * l * big_u * big_u / 2.0);
        let gm = 0.3 / l;

        let m11 = M + MX;
        let m22 = M + MY;
        let m32 = -MY * LY;
        let m42 = MY * ALPHAY;
        let m33 = IX + JX;
        let m44 = IZ + JZ;

        let v_r = GA * v + CRR * r + CRRRR * r * r * r + CRRRV * r * r * v;
        let u_p = u * ((1.0 - WP) + TAU_P * ((v + XP * r) * (v + XP * r) + CPV * v + CPR * r));
        let j = u_p * big_u / (n * D_PROP);
        let kt = 0.527 - 0.455 * j;
        let u_r = u_p * EPSILON * (1.0 + 8.0 * KK * kt / (PI * j * j)).sqrt();
        let alpha_r = delta + (v_r / u_r).atan();
        let f_n = -((6.13 * DELTA_AR) / (DELTA_AR + 2.25)) * (AR / (l * l)) * (u_r * u_r + v_r * v_r) * alpha_r.sin();
        let thrust = 2.0 * RHO * D_PROP.powi(4) / (big_u * big_u * l * l * RHO) * kt * n * n.abs();

        let (sd, cd) = delta.sin_cos();
        let mut xp = XUU * u * u
            + (1.0 - T_DED) * thrust
            + XVR * v * r
            + XVV * v * v
            + XRR * r * r
            + XPHIPHI * phi * phi
            + CRX * f_n * sd
            + (M + MY) * v * r;
        let mut yp = YV * v
            + YR * r
            + YP * p
            + YPHI * phi
            + YVVV * v * v * v
            + YRRR * r * r * r
            + YVVR * v * v * r
            + YVRR * v * r * r
            + YVVPHI * v * v * phi
            + YVPHIPHI * v * phi * phi
            + YRRPHI * r * r * phi
            + YRPHIPHI * r * phi * phi
            + (1.0 + AH) * f_n * cd
            - (M + MX) * u * r;
        let mut kp = KV * v
            + KR * r
            + KP * p
            + KPHI * phi
            + KVVV * v * v * v
            + KRRR * r * r * r
            + KVVR * v * v * r
            + KVRR * v * r * r
            + KVVPHI * v * v * phi
            + KVPHIPHI * v * phi * phi
            + KRRPHI * r * r * phi
            + KRPHIPHI * r * phi * phi
            - (1.0 + AH) * ZR * f_n * cd
            + MX * LX * u * r
            - w * gm * phi;
        let mut np = NV * v
            + NR * r
            + NP * p
            + NPHI * phi
            + NVVV * v * v * v
            + NRRR * r * r * r
            + NVVR * v * v * r
            + NVRR * v * r * r
            + NVVPHI * v * v * phi
            + NVPHIPHI * v * phi * phi
            + NRRPHI * r * r * phi
            + NRPHIPHI * r * phi * phi
            + (XR + AH * XH) * f_n * cd;
        if loads.tau != [0.0; 6] {
            let q = 0.5 * RHO * l * l * big_u * big_u;
            xp += loads.tau[0] / q;
            yp += loads.tau[1] / q;
            kp += loads.tau[3] / (q * l);
            np += loads.tau[5] / (q * l);
        }

        let det_m = m22 * m33 * m44 - m32 * m32 * m44 - m42 * m42 * m33;
        let vd = (m33 * m44 * yp - m32 * m44 * kp - m42 * m33 * np) / det_m;
        let pd = (-m32 * m44 * yp + (m22 * m44 - m42 * m42) * kp + m32 * m42 * np) / det_m;
        let rd = (-m42 * m33 * yp + m32 * m42 * kp + (m22 * m33 - m32 * m32) * np) / det_m;
        let cphi = phi.cos();
        let u2l = big_u * big_u / l;
        ContainerState::from([
            xp * u2l / m11 + duc,
            vd * u2l + dvc,
            rd * u2l / l,
            cpsi * x[0] - spsi * cphi * x[1],
            spsi * x[0] + cpsi * cphi * x[1],
            cphi * x[2],
            pd * u2l / l,
            x[6],
            delta_dot,
            n_dot,
        ])
    }

    #[inline]
    fn eta(&self, x: &ContainerState) -> [f64; 6] {
        [x[3], x[4], 0.0, x[7], 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &ContainerState) -> [f64; 6] {
        [x[0], x[1], 0.0, x[6], 0.0, x[2]]
    }

    /// 7.3296 m/s at 70 rpm (the reference runs' start), straight and level.
    fn nominal_state(&self) -> ContainerState {
        ContainerState::from([7.3296, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 70.0])
    }

    #[inline]
    fn check_domain(&self, x: &ContainerState) -> Result<(), String> {
        if x[9] <= 0.0 {
            return Err(format!("shaft speed n = {} rpm <= 0: the model allows only n > 0 (no astern)", x[9]));
        }
        if x[0] == 0.0 && x[1] == 0.0 {
            return Err("speed U = 0: the prime-system model divides by U".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 10], ui: [f64; 2], e: [f64; 10], u: f64) {
        let (d, big_u) = Container.native_derivative(&x, ui);
        for i in 0..10 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12, "[{i}] {:e} vs {:e} (rel {err:e})", d[i], e[i]);
        }
        assert!(((big_u - u) / u).abs() < 1e-15);
    }

    #[test]
    fn spot_values() {
        check(
            [7.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 70.0],
            [0.0, 70.0],
            [0.0029002768356588839, -0.0, 0.0, 7.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0],
            7.0,
        );
        check(
            [6.0, 0.3, 0.005, 0.0, 0.0, 0.2, 0.01, 0.05, 0.1, 100.0],
            [0.3, 200.0],
            [
                0.051969247069764885,
                -0.034418125817187381,
                -0.00014874089413897495,
                5.8208731532882307,
                1.4856685097173705,
                0.0049937513019748317,
                -0.00243716323862139,
                0.01,
                0.074532925199432942,
                17.699115044247783,
            ],
            6.0074953183502364,
        );
        check(
            [5.0, -0.2, -0.003, 0.0, 0.0, -0.5, -0.02, -0.03, -0.05, 15.0],
            [-0.02, 10.0],
            [
                -0.0092497403433599232,
                0.015006504217340197,
                0.00017629837839859487,
                4.2920708467934725,
                -2.5725652288920235,
                -0.0029986501012469625,
                0.0018872154304304676,
                -0.019999999999999997,
                0.030000000000000002,
                -0.26553372278279336,
            ],
            5.0039984012787215,
        );
    }

    #[test]
    fn out_of_domain_states_are_named() {
        let mut x = Container.nominal_state();
        x[9] = 0.0;
        assert!(Container.check_domain(&x).unwrap_err().contains("shaft speed"));
        let mut x = Container.nominal_state();
        x[0] = 0.0;
        assert!(Container.check_domain(&x).unwrap_err().contains("U = 0"));
    }
}
