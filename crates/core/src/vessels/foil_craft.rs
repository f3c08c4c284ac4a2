//! HEARP, an experimental-scale hydrofoil craft foil-borne on three fully submerged T-foils (one
//! fore on the centreline, two aft), each pitched by a servo: the nonlinear heave–roll–pitch
//! model of Kapnisis (2022) (spec `foilcat.md`), with its first-order servos and its regular-wave
//! orbital-velocity disturbance. A stand-in for the foil-borne catamarans of Fossen (1994) §7.2
//! (no public Westfoil model has numbers); surge, sway and yaw are frozen at u = U₀, v = r = 0.

use crate::error::{CoreError, CoreResult};
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, NON_NEGATIVE, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{SVector, Vector3};

/// State `[z_n phi theta w p q delta_f delta_ap delta_as]` (m, rad, rad, m/s, rad/s, rad/s, rad ×3):
/// CG depth (positive down; −0.25 m flies 0.25 m above the mean surface), roll, pitch, heave,
/// roll and pitch rates, and the three servo angles (fore, aft port, aft starboard).
pub type FoilState = SVector<f64, 9>;
/// Input: the three servo angle commands (rad). A positive servo angle lowers its foil's incidence.
pub type FoilInput = SVector<f64, 3>;

/// Foil index: fore, aft port, aft starboard.
const FOILS: usize = 3;
/// Servo angles (rad) within which an equilibrium counts as level flight (a foil swing of ±19°).
const SERVO_RANGE: f64 = 1.0;

crate::model_params! {
    /// HEARP parameters (spec §3, exactly as `Define_Parameters.m`), the servo time constant, the
    /// spec's choice I_xz = I_yz = 0, and the regular wave of `Wave_Model.m` (amplitude 0: calm).
    pub struct FoilCraftParams {
        g: f64 = 9.81, "m/s^2", POSITIVE, "gravity";
        rho: f64 = 999.1, "kg/m^3", POSITIVE, "water density";
        m: f64 = 29.38, "kg", POSITIVE, "mass";
        Ix: f64 = 3.77, "kg m^2", POSITIVE, "roll inertia";
        Ixy: f64 = -0.32, "kg m^2", ANY, "product of inertia (M_RB3 = [[m,0,0],[0,Ix,-Ixy],[0,-Ixy,Iy]])";
        Iy: f64 = 7.60, "kg m^2", POSITIVE, "pitch inertia";
        Ixz: f64 = 0.0, "kg m^2", ANY, "product of inertia in C_RB (the source gives no value: spec choice 0)";
        Iyz: f64 = 0.0, "kg m^2", ANY, "product of inertia in C_RB (the source gives no value: spec choice 0)";
        U0: f64 = 4.0, "m/s", POSITIVE, "cruise speed (surge frozen)";
        z_n0: f64 = -0.25, "m", ANY, "operating CG depth (positive down): the nominal state and the wave model's submergence";
        A_h: f64 = 0.0322, "m^2", POSITIVE, "projected area of each hydrofoil";
        CL0: f64 = -3.64e-4, "-", ANY, "lift coefficient C_L = CL0 + CLa alpha_e";
        CLa: f64 = 3.925, "1/rad", ANY, "lift slope";
        CD0: f64 = 0.027, "-", ANY, "drag coefficient C_D = CD0 + CDa alpha_e (linear, as written)";
        CDa: f64 = 0.155, "1/rad", ANY, "drag slope";
        l_s: f64 = 0.06, "m", POSITIVE, "servo moment arm (foil swing alpha_s = -(l_s/h_h) delta_s)";
        h_h: f64 = 0.178, "m", POSITIVE, "hinge-to-rod-joint distance";
        l_c: f64 = 0.484, "m", POSITIVE, "hinge to centre of pressure";
        l_a0: f64 = 0.473, "m", POSITIVE, "vertical hinge-CP distance at alpha_s = 0 (gamma_0 = acos(l_a0/l_c))";
        l_xj: Vector3<f64> = Vector3::new(0.402, -0.298, -0.298), "m", ANY, "x of each hinge from the CG (fore, aft port, aft starboard)";
        l_y: Vector3<f64> = Vector3::new(-0.024, -0.24, 0.19), "m", ANY, "y of each centre of pressure from the CG";
        l_zj: Vector3<f64> = Vector3::new(0.006, 0.006, 0.006), "m", ANY, "z of each hinge from the CG";
        tau_d: f64 = 0.05, "s", POSITIVE, "servo time constant (each servo; no angle or rate limits in the source)";
        wave_amplitude: f64 = 0.0, "m", NON_NEGATIVE, "regular wave amplitude zeta_0 (0: calm water)";
        wave_length: f64 = 3.0, "m", POSITIVE, "wavelength lambda (k = 2 pi/lambda)";
        wave_omega: f64 = (9.81f64 * 2.0 * std::f64::consts::PI / 3.0).sqrt(), "rad/s", POSITIVE, "wave frequency (independent of lambda, as in the source; default: deep water for 3 m)";
        wave_heading: f64 = std::f64::consts::PI, "rad", ANY, "wave heading beta (0: following waves, pi: head waves)";
    }
}

crate::lane_coefficients! {
    /// What the foil equations read: the parameters, ½ρA_h, the inverse roll–pitch inertia, and
    /// per foil the wave's k l_x and its orbital amplitude ω ζ₀ e^{−k h} at the equilibrium.
    pub struct FoilCoef {
        g, m, U0, CL0, CLa, CD0, CDa, ls_hh, l_c, gamma0, half_rho_a, ixz, iyz, ix, ixy, l21, u22, tau_d,
        omega_e, cos_beta;
        l_xj[3], l_y[3], l_zj[3], wave_phase[3], wave_amp[3],
    }
}

/// HEARP on its three T-foils (spec §4). Per foil i: α_s = −(l_s/h_h) δ_i, the centre of
/// pressure l_x = l_xj + l_c sin(γ₀ + α_s), l_z = l_zj + l_c cos(γ₀ + α_s), the local flow
/// du = q l_z, dw = w + p l_y − q l_x, α_e = α_s + θ + atan((dw + w_w)/(du + U₀ + u_w)),
/// V² = (du + U₀ + u_w)² + (dw + w_w)², α_r = α_e − α_s, lift and drag ½ρV²A_h(C_L0 + C_Lα α_e)
/// and ½ρV²A_h(C_D0 + C_Dα α_e) rotated by α_r, and τ_i = [f_z, l_y f_z, l_z f_x − l_x f_z].
/// Rigid body (CG at the origin): M_RB3 [ẇ ṗ q̇]ᵀ = −C_RB3 ν − g₃ + Σ τ_i + τ_env with
/// C_RB3 ν = [−m U₀ q, −I_yz q² − I_xz p q, I_yz p q + I_xz p²], g₃ = [−m g cos φ cos θ, 0, 0];
/// small-angle kinematics ż = w, φ̇ = p, θ̇ = q; servos δ̇ = (δ_c − δ)/τ_d.
///
/// Waves (`Wave_Model.m`): u_w,i = −ω ζ₀ e^{−k h_i} sin(k l_x,i − ω_e t) cos β,
/// w_w,i = −ω ζ₀ e^{−k h_i} cos(k l_x,i − ω_e t), ω_e = ω − ω² U₀ cos β/g, with l_x,i and the
/// submergence h_i = z_n0 + l_z,i at the equilibrium. The environment's sea states do not act on
/// this model (its loads carry no orbital velocities); environmental forces τ_Z, τ_K, τ_M do.
///
/// The equilibrium servo angles δ₀ (level flight at z_n0, calm water) are solved by Newton's
/// method when the model is built; they are the nominal servo states and commands. The craft is
/// open-loop neutrally stable in height, roll and flight-path angle: it needs control.
///
/// Domain: every foil submerged, h_i = z_n − l_x sin θ + l_y cos θ sin φ + l_z cos θ cos φ > 0
/// below the mean free surface (spec choice; no ventilation, stall or hull contact is modelled).
#[derive(Clone, Debug, PartialEq)]
pub struct FoilCraft {
    p: FoilCraftParams,
    c: FoilCoef<f64>,
    delta0: [f64; FOILS],
}

impl Default for FoilCraft {
    fn default() -> Self {
        FoilCraft::from_params(&FoilCraftParams::default()).expect("the source's craft flies")
    }
}

/// The forces of the three foils and the rigid body: [ẇ, ṗ, q̇] and, per foil, (α_e, F_L, F_D).
#[inline(always)]
fn foil_dynamics<R: Real>(
    p: &FoilCoef<R>,
    x: [R; 6],
    delta: [R; FOILS],
    dist: [R; 6],
    tau_env: [R; 3],
) -> ([R; 3], [[R; 3]; FOILS]) {
    let [_, phi, theta, w, pr, q] = x;
    let (mut z, mut k, mut m) = (tau_env[0], tau_env[1], tau_env[2]);
    let mut aux = [[w; 3]; FOILS];
    for i in 0..FOILS {
        let alpha_s = -(p.ls_hh * delta[i]);
        let (sg, cg) = (p.gamma0 + alpha_s).sin_cos();
        let l_x = p.l_xj[i] + p.l_c * sg;
        let l_z = p.l_zj[i] + p.l_c * cg;
        let du = q * l_z;
        let dw = w + pr * p.l_y[i] - q * l_x;
        let (ux, wz) = (du + p.U0 + dist[2 * i], dw + dist[2 * i + 1]);
        let alpha_e = alpha_s + theta + (wz / ux).atan();
        let v2 = ux * ux + wz * wz;
        let alpha_r = alpha_e - alpha_s;
        let q_dyn = p.half_rho_a * v2;
        let f_l = q_dyn * (p.CL0 + p.CLa * alpha_e);
        let f_d = q_dyn * (p.CD0 + p.CDa * alpha_e);
        let (sr, cr) = alpha_r.sin_cos();
        let f_x = -(f_d * cr) + f_l * sr;
        let f_z = -(f_d * sr) - f_l * cr;
        z = z + f_z;
        k = k + p.l_y[i] * f_z;
        m = m + (l_z * f_x - l_x * f_z);
        aux[i] = [alpha_e, f_l, f_d];
    }
    let (_, cphi) = phi.sin_cos();
    let (_, cth) = theta.sin_cos();
    let z = z + p.m * p.U0 * q + p.m * p.g * cphi * cth;
    let k = k + p.iyz * q * q + p.ixz * pr * q;
    let m = m - p.iyz * pr * q - p.ixz * pr * pr;
    // [[Ix, -Ixy], [-Ixy, Iy]] [ṗ q̇] = [K M] by elimination (pivot Ix, as LU does) and back
    // substitution: q̇ = (M - l K)/u22 with l = -Ixy/Ix, u22 = Iy - l (-Ixy); ṗ = (K + Ixy q̇)/Ix
    let q_dot = (m - p.l21 * k) / p.u22;
    let p_dot = (k + p.ixy * q_dot) / p.ix;
    ([z / p.m, p_dot, q_dot], aux)
}

/// The wave's orbital velocities [u_w,f, w_w,f, u_w,ap, w_w,ap, u_w,as, w_w,as] at time t (m/s).
#[inline(always)]
fn orbital_velocities<R: Real>(p: &FoilCoef<R>, t: R) -> [R; 6] {
    let mut d = [t; 6];
    for i in 0..FOILS {
        let (s, c) = (p.wave_phase[i] - p.omega_e * t).sin_cos();
        d[2 * i] = -(p.wave_amp[i] * s * p.cos_beta);
        d[2 * i + 1] = -(p.wave_amp[i] * c);
    }
    d
}

impl FoilCraft {
    fn coef(p: &FoilCraftParams, delta0: Option<[f64; FOILS]>) -> FoilCoef<f64> {
        let k = 2.0 * std::f64::consts::PI / p.wave_length;
        let mut c = FoilCoef {
            g: p.g,
            m: p.m,
            U0: p.U0,
            CL0: p.CL0,
            CLa: p.CLa,
            CD0: p.CD0,
            CDa: p.CDa,
            ls_hh: p.l_s / p.h_h,
            l_c: p.l_c,
            gamma0: (p.l_a0 / p.l_c).acos(),
            half_rho_a: 0.5 * p.rho * p.A_h,
            ixz: p.Ixz,
            iyz: p.Iyz,
            ix: p.Ix,
            ixy: p.Ixy,
            l21: -p.Ixy / p.Ix,
            u22: p.Iy - (-p.Ixy / p.Ix) * -p.Ixy,
            tau_d: p.tau_d,
            omega_e: p.wave_omega - p.wave_omega * p.wave_omega / p.g * p.U0 * p.wave_heading.cos(),
            cos_beta: p.wave_heading.cos(),
            l_xj: p.l_xj.into(),
            l_y: p.l_y.into(),
            l_zj: p.l_zj.into(),
            wave_phase: [0.0; 3],
            wave_amp: [0.0; 3],
        };
        if let Some(d0) = delta0 {
            for (i, d) in d0.iter().enumerate() {
                let alpha_s = -(c.ls_hh * d);
                let l_x = c.l_xj[i] + c.l_c * (c.gamma0 + alpha_s).sin();
                let h = p.z_n0 + c.l_zj[i] + c.l_c * (c.gamma0 + alpha_s).cos();
                c.wave_phase[i] = k * l_x;
                c.wave_amp[i] = p.wave_omega * p.wave_amplitude * (-k * h).exp();
            }
        }
        c
    }

    /// Level flight at z_n0 in calm water: the servo angles with [ẇ, ṗ, q̇] = 0, by Newton's
    /// method from [−0.25, −0.28, −0.32] rad (spec §4) with a central-difference Jacobian.
    fn equilibrium(p: &FoilCraftParams, c: &FoilCoef<f64>) -> Option<[f64; FOILS]> {
        let x = [p.z_n0, 0.0, 0.0, 0.0, 0.0, 0.0];
        let f = |d: [f64; 3]| foil_dynamics(c, x, d, [0.0; 6], [0.0; 3]).0;
        let mut d = [-0.25, -0.28, -0.32];
        for _ in 0..50 {
            let r = f(d);
            if r.iter().all(|v| v.abs() < 1e-13) {
                // a root of the periodic swing geometry far from the operating range is no flight
                return d.iter().all(|v| v.abs() <= SERVO_RANGE).then_some(d);
            }
            let mut j = nalgebra::Matrix3::zeros();
            for col in 0..FOILS {
                let h = 1e-7;
                let (mut a, mut b) = (d, d);
                a[col] += h;
                b[col] -= h;
                let (fa, fb) = (f(a), f(b));
                for row in 0..3 {
                    j[(row, col)] = (fa[row] - fb[row]) / (2.0 * h);
                }
            }
            let step = j.lu().solve(&nalgebra::Vector3::from(r))?;
            for i in 0..FOILS {
                d[i] -= step[i];
            }
            if !d.iter().all(|v| v.is_finite()) {
                return None;
            }
        }
        None
    }

    /// The equilibrium servo angles δ₀ (rad): level flight at z_n0 in calm water.
    pub fn equilibrium_servos(&self) -> [f64; FOILS] {
        self.delta0
    }

    /// The source's 6-state right-hand side `f(x, δ_s, dist)` (spec §7) with `x` = [z_n φ θ w p q]:
    /// returns (ẋ, per foil (α_e, F_L, F_D)).
    pub fn native(&self, x: &[f64; 6], delta: [f64; FOILS], dist: [f64; 6]) -> ([f64; 6], [[f64; 3]; FOILS]) {
        let (acc, aux) = foil_dynamics(&self.c, *x, delta, dist, [0.0; 3]);
        ([x[3], x[4], x[5], acc[0], acc[1], acc[2]], aux)
    }

    /// Per foil (l_x, l_z) (m) at servo angles `delta`: the centre of pressure from the CG.
    pub fn pressure_centres(&self, delta: [f64; FOILS]) -> [[f64; 2]; FOILS] {
        let c = &self.c;
        std::array::from_fn(|i| {
            let alpha_s = -(c.ls_hh * delta[i]);
            let (sg, cg) = (c.gamma0 + alpha_s).sin_cos();
            [c.l_xj[i] + c.l_c * sg, c.l_zj[i] + c.l_c * cg]
        })
    }

    /// The regular wave's orbital velocities at the three foils at time `t` (s), m/s.
    pub fn orbital_velocities(&self, t: f64) -> [f64; 6] {
        orbital_velocities(&self.c, t)
    }
}

/// Per foil, the submergence of its centre of pressure below the mean free surface (m).
#[inline(always)]
fn submergence<R: Real>(p: &FoilCoef<R>, x: &RealVec<R, 9>) -> [R; FOILS] {
    let (sphi, cphi) = x[1].sin_cos();
    let (sth, cth) = x[2].sin_cos();
    let mut h = [x[0]; FOILS];
    for (i, hi) in h.iter_mut().enumerate() {
        let alpha_s = -(p.ls_hh * x[6 + i]);
        let (sg, cg) = (p.gamma0 + alpha_s).sin_cos();
        let (l_x, l_z) = (p.l_xj[i] + p.l_c * sg, p.l_zj[i] + p.l_c * cg);
        *hi = x[0] - l_x * sth + p.l_y[i] * cth * sphi + l_z * cth * cphi;
    }
    h
}

impl LaneForm<FoilCraft> for FoilCraft {
    const ACTIVE: bool = true;
    type Coef<R: Real> = FoilCoef<R>;

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> FoilCoef<Lanes<I>> {
        FoilCoef::gather_of(isa, models, |m| &m.c)
    }

    #[inline(always)]
    fn derivative<R: Real>(
        p: &FoilCoef<R>,
        t: f64,
        x: &RealVec<R, 9>,
        u: &RealVec<R, 3>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 9> {
        let tau = match loads {
            None => [x[0].lit(0.0); 3],
            Some(l) => [l.tau[2], l.tau[3], l.tau[4]],
        };
        let dist = orbital_velocities(p, x[0].lit(t));
        let (acc, _) = foil_dynamics(p, [x[0], x[1], x[2], x[3], x[4], x[5]], [x[6], x[7], x[8]], dist, tau);
        // (no closure: lane arithmetic stays inside the instruction set's target features)
        let (s0, s1, s2) = ((u[0] - x[6]) / p.tau_d, (u[1] - x[7]) / p.tau_d, (u[2] - x[8]) / p.tau_d);
        RealVec([x[3], x[4], x[5], acc[0], acc[1], acc[2], s0, s1, s2])
    }

    /// Every foil submerged: h_i > 0.
    #[inline(always)]
    fn in_domain<R: Real>(p: &FoilCoef<R>, x: &RealVec<R, 9>, _current_ned: &[R; 3]) -> R::Mask {
        let h = submergence(p, x);
        let zero = x[0].lit(0.0);
        zero.lt(h[0]) & zero.lt(h[1]) & zero.lt(h[2])
    }
}

impl Vessel for FoilCraft {
    type Lanes = Self;
    type State = FoilState;
    type Input = FoilInput;
    type Params = FoilCraftParams;

    fn from_params(p: &FoilCraftParams) -> CoreResult<Self> {
        check_all(p)?;
        if p.Ix * p.Iy <= p.Ixy * p.Ixy {
            return Err(CoreError::Parameter {
                key: "Ixy".into(),
                message: format!(
                    "value {} kg m^2: the roll-pitch inertia must be positive definite (Ixy^2 < Ix Iy = {})",
                    p.Ixy,
                    p.Ix * p.Iy
                ),
            });
        }
        if p.l_a0 > p.l_c {
            return Err(CoreError::Parameter {
                key: "l_a0".into(),
                message: format!("value {} m: must not exceed l_c = {} m (gamma_0 = acos(l_a0/l_c))", p.l_a0, p.l_c),
            });
        }
        let c0 = FoilCraft::coef(p, None);
        let delta0 = FoilCraft::equilibrium(p, &c0).ok_or_else(|| CoreError::Parameter {
            key: "m".into(),
            message: format!("the foils cannot hold this craft in level flight at z_n0: no servo angles within ±{SERVO_RANGE} rad give zero heave, roll and pitch acceleration"),
        })?;
        Ok(FoilCraft { p: p.clone(), c: FoilCraft::coef(p, Some(delta0)), delta0 })
    }

    fn params(&self) -> &FoilCraftParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let servo = |name, description| Signal { name, unit: "rad", description, limits: None };
        VesselInfo::of(
            self,
            "foil_craft",
            "HEARP experimental hydrofoil craft on three T-foils (Kapnisis 2022), heave-roll-pitch at 4 m/s with servo-pitched foils and a regular-wave disturbance",
            vec![
                s("z_n", "m", "CG depth, positive down (-0.25: 0.25 m above the mean surface)"),
                s("phi", "rad", "roll, positive starboard down"),
                s("theta", "rad", "pitch, positive bow up"),
                s("w", "m/s", "heave velocity"),
                s("p", "rad/s", "roll rate"),
                s("q", "rad/s", "pitch rate"),
                servo("delta_f", "fore servo angle (a positive angle lowers the foil's incidence)"),
                servo("delta_ap", "aft port servo angle"),
                servo("delta_as", "aft starboard servo angle"),
            ],
            vec![
                servo("delta_f_c", "fore servo command (no limits in the source)"),
                servo("delta_ap_c", "aft port servo command"),
                servo("delta_as_c", "aft starboard servo command"),
            ],
        )
        .with_ship(None, Some(self.p.U0))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &FoilState, u: &FoilInput, loads: &Loads) -> FoilState {
        let l = RealLoads::of(loads);
        FoilState::from_real(&<Self as LaneForm<Self>>::derivative(&self.c, t, &x.to_real(), &u.to_real(), l.as_ref()))
    }

    /// [0, 0, z_n, φ, θ, 0] (spec choice).
    #[inline]
    fn eta(&self, x: &FoilState) -> [f64; 6] {
        [0.0, 0.0, x[0], x[1], x[2], 0.0]
    }

    /// [U₀, 0, w, p, q, 0].
    #[inline]
    fn nu(&self, x: &FoilState) -> [f64; 6] {
        [self.p.U0, 0.0, x[3], x[4], x[5], 0.0]
    }

    /// Level flight at z_n0 with the servos at the equilibrium δ₀.
    fn nominal_state(&self) -> FoilState {
        let d = self.delta0;
        FoilState::from([self.p.z_n0, 0.0, 0.0, 0.0, 0.0, 0.0, d[0], d[1], d[2]])
    }

    /// The equilibrium servo angles δ₀.
    fn nominal_input(&self) -> FoilInput {
        FoilInput::from(self.delta0)
    }

    fn check_domain(&self, x: &FoilState, _current_ned: &[f64; 3]) -> Result<(), String> {
        let h = submergence(&self.c, &x.to_real());
        match h.iter().position(|v| v.is_nan() || *v <= 0.0) {
            None => Ok(()),
            Some(i) => Err(format!(
                "the {} foil left the water (its centre of pressure {:.4} m below the mean surface): the model holds only while every foil is submerged",
                ["fore", "aft port", "aft starboard"][i],
                h[i]
            )),
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::{step, IntegratorState, Method};

    use crate::test_support::rel_err as rel;

    /// Spec §9.1: the equilibrium servo angles and, per foil, l_x, l_z, h, α_e, F_L, F_D.
    #[test]
    fn equilibrium_of_the_spec() {
        let f = FoilCraft::default();
        let d0 = f.equilibrium_servos();
        for (g, e) in d0.iter().zip([-0.244392811026933, -0.252791417123805, -0.350078991077477]) {
            assert!(rel(*g, e) < 1e-12, "{g} vs {e}");
        }
        let rows = [
            [
                0.543174712982697,
                0.46895323782673,
                0.21895323782673,
                0.0823795992225617,
                83.1237200430439,
                10.2352326303845,
            ],
            [
                -0.155515238124594,
                0.468551718874018,
                0.218551718874018,
                0.0852105900417321,
                85.983502118113,
                10.348166699591,
            ],
            [
                -0.140425845712717,
                0.463631277231624,
                0.213631277231624,
                0.118004154295779,
                119.110577838843,
                11.6563696898364,
            ],
        ];
        let centres = f.pressure_centres(d0);
        let (_, aux) = f.native(&[-0.25, 0.0, 0.0, 0.0, 0.0, 0.0], d0, [0.0; 6]);
        let h = submergence(&f.c, &f.nominal_state().to_real());
        for i in 0..3 {
            let got = [centres[i][0], centres[i][1], h[i], aux[i][0], aux[i][1], aux[i][2]];
            for (k, (g, e)) in got.iter().zip(rows[i]).enumerate() {
                assert!(rel(*g, e) < 1e-12, "foil {i} column {k}: {g} vs {e}");
            }
        }
        assert!(rel(f.c.gamma0, 0.213606584498037) < 1e-12);
    }

    /// Spec §9.2: the 6-state derivative at four points.
    #[test]
    fn spot_values_of_the_spec() {
        let f = FoilCraft::default();
        let d0 = f.equilibrium_servos();
        // 1: the equilibrium, zero to round-off
        let (d, _) = f.native(&[-0.25, 0.0, 0.0, 0.0, 0.0, 0.0], d0, [0.0; 6]);
        assert!(d.iter().all(|v| v.abs() < 1e-12), "{d:?}");
        // (state, servo angles, wave velocities, spec derivative)
        type Case = ([f64; 6], [f64; 3], [f64; 6], [f64; 6]);
        let cases: [Case; 3] = [
            (
                [-0.25, 0.0, 0.0, 0.0, 0.0, 0.0],
                [d0[0] + 0.05, d0[1], d0[2]],
                [0.0; 6],
                [0.0, 0.0, 0.0, 0.579487323027971, -0.00260982590502861, -1.24615330484852],
            ),
            (
                [-0.2, 0.05, 0.03, 0.1, -0.2, 0.15],
                d0,
                [0.0; 6],
                [0.1, -0.2, 0.15, -5.45506629735545, 2.30881681793641, 1.20128082944921],
            ),
            (
                [-0.3, -0.1, -0.05, -0.2, 0.3, -0.1],
                [-0.1, -0.4, -0.2],
                [0.1, -0.2, 0.05, 0.15, -0.1, 0.3],
                [-0.2, 0.3, -0.1, 9.57828686999646, 0.852980951429454, -10.0157534793639],
            ),
        ];
        // 1e-12 relative, with a floor of 1e-14 (m/s², rad/s²): spot 2's roll acceleration,
        // -0.0026 rad/s², is the difference of roll moments of about 20 N m (the aft foils'
        // l_y f_z) and of the product-of-inertia term, so round-off in those sums reaches it at
        // about 5e-15 rad/s² (1.9e-12 relative) in any summation order
        for (k, (x, delta, dist, e)) in cases.iter().enumerate() {
            let (d, _) = f.native(x, *delta, *dist);
            for i in 0..6 {
                let ok = (d[i] - e[i]).abs() <= 1e-12 * e[i].abs() + 1e-14;
                assert!(ok, "spot {}: [{i}] {:e} vs {:e} (relative {:e})", k + 2, d[i], e[i], rel(d[i], e[i]));
            }
        }
    }

    /// Spec §9.5: the open-loop fore-servo step, 9 states with servos, RK4 at 1 ms. A positive
    /// fore servo lowers the fore foil's incidence: the bow drops and the craft sinks.
    #[test]
    fn servo_step_response_of_the_spec() {
        let f = FoilCraft::default();
        let d0 = f.equilibrium_servos();
        let u = FoilInput::from([d0[0] + 0.02, d0[1], d0[2]]);
        let mut x = f.nominal_state();
        let mut mem = IntegratorState::default();
        let rows: [(usize, [f64; 9]); 3] = [
            (
                100,
                [
                    -0.249739618775844,
                    3.77958236089673e-06,
                    -0.000770669519567793,
                    0.00572035765317639,
                    9.76801892871699e-06,
                    -0.0179558205961848,
                    -0.227099516699004,
                    -0.252791417123805,
                    -0.350078991077477,
                ],
            ),
            (
                500,
                [
                    -0.238507133867868,
                    -0.00143515785796037,
                    -0.0163091199963112,
                    0.0592687508382735,
                    -0.00753077575156592,
                    -0.0478609624953363,
                    -0.224393719025541,
                    -0.252791417123805,
                    -0.350078991077477,
                ],
            ),
            (
                1000,
                [
                    -0.184919224756622,
                    -0.00625533565319799,
                    -0.0411191241332485,
                    0.156158173033671,
                    -0.0108183156664907,
                    -0.0505301696502441,
                    -0.224392811068156,
                    -0.252791417123805,
                    -0.350078991077477,
                ],
            ),
        ];
        let mut k = 0;
        let mut worst: f64 = 0.0;
        for (n, row) in rows {
            while k < n {
                x = step(Method::Rk4, &mut mem, k as f64 * 1e-3, &x, 1e-3, |t, x| f.derivative(t, x, &u, &Loads::ZERO));
                k += 1;
            }
            for i in 0..9 {
                let e = (x[i] - row[i]).abs() / row[i].abs().max(1e-3);
                worst = worst.max(e);
                assert!(e < 1e-11, "t = {} s, [{i}]: {} vs {}", n as f64 * 1e-3, x[i], row[i]);
            }
        }
        eprintln!("servo step: worst difference to the spec {worst:.2e} (relative, floor 1e-3)");
    }

    #[test]
    fn waves_enter_as_orbital_velocities_and_the_domain_is_submerged_foils() {
        let calm = FoilCraft::default();
        assert_eq!(calm.orbital_velocities(1.3), [0.0; 6]);
        let p = FoilCraftParams { wave_amplitude: 0.05, wave_heading: 0.0, ..FoilCraftParams::default() };
        let f = FoilCraft::from_params(&p).unwrap();
        // Wave_Model.m at t = 0.7 s: u_w = -omega zeta0 e^{-k h} sin(k l_x - omega_e t) cos(beta)
        let (k, om) = (2.0 * std::f64::consts::PI / 3.0, p.wave_omega);
        let om_e = om - om * om / 9.81 * 4.0;
        let c = f.pressure_centres(f.equilibrium_servos());
        let w = f.orbital_velocities(0.7);
        for i in 0..3 {
            let h = -0.25 + c[i][1];
            let a = om * 0.05 * (-k * h).exp();
            assert!(rel(w[2 * i], -a * (k * c[i][0] - om_e * 0.7).sin()) < 1e-12);
            assert!(rel(w[2 * i + 1], -a * (k * c[i][0] - om_e * 0.7).cos()) < 1e-12);
        }
        // the state derivative sees them at the stage's time
        let x = f.nominal_state();
        let u = f.nominal_input();
        let (d, _) = f.native(&[-0.25, 0.0, 0.0, 0.0, 0.0, 0.0], f.equilibrium_servos(), w);
        let full = f.derivative(0.7, &x, &u, &Loads::ZERO);
        assert_eq!(&full.as_slice()[..6], &d[..]);
        assert!(full[3].abs() > 0.1);
        // submergence: fine at the operating point, out of the water 0.25 m higher
        assert!(calm.check_domain(&x, &[0.0; 3]).is_ok());
        let mut high = x;
        high[0] = -0.5;
        let e = calm.check_domain(&high, &[0.0; 3]).unwrap_err();
        assert!(e.contains("left the water"), "{e}");
        let e = FoilCraft::from_params(&FoilCraftParams { m: 300.0, ..FoilCraftParams::default() }).unwrap_err();
        assert!(e.to_string().contains("level flight"), "{e}");
    }

    /// Spec §9.3: the linearisation at the equilibrium, A (rows ẇ, ṗ, q̇ over z_n φ θ w p q),
    /// B (over the servo angles) and B_d (over the wave velocities), from Richardson-extrapolated
    /// central differences of the 6-state form (error O(h⁴) at h = 1e-3), and A's eigenvalues.
    #[test]
    fn linearisation_of_the_spec() {
        let f = FoilCraft::default();
        let d0 = f.equilibrium_servos();
        let x0 = [-0.25, 0.0, 0.0, 0.0, 0.0, 0.0];
        // z = [x (6), delta (3), dist (6)]
        let eval = |z: &[f64; 15]| {
            let x = [z[0], z[1], z[2], z[3], z[4], z[5]];
            f.native(&x, [z[6], z[7], z[8]], [z[9], z[10], z[11], z[12], z[13], z[14]]).0
        };
        let mut z0 = [0.0; 15];
        z0[..6].copy_from_slice(&x0);
        z0[6..9].copy_from_slice(&d0);
        let central = |j: usize, h: f64| {
            let (mut a, mut b) = (z0, z0);
            a[j] += h;
            b[j] -= h;
            let (fa, fb) = (eval(&a), eval(&b));
            std::array::from_fn::<f64, 6, _>(|i| (fa[i] - fb[i]) / (2.0 * h))
        };
        let column = |j: usize| {
            let (c1, c2) = (central(j, 1e-3), central(j, 5e-4));
            std::array::from_fn::<f64, 6, _>(|i| (4.0 * c2[i] - c1[i]) / 3.0)
        };
        let a_rows = [
            [0.0, 0.0, -104.246080769905, -26.0615201924763, 0.640461856892122, 3.85599794961596],
            [0.0, 0.0, 16.3301335843845, 4.08253339609612, -6.40274931577783, 0.825675020838926],
            [0.0, 0.0, 42.8202306526024, 10.7050576631506, 0.231191625396075, -11.4866061098098],
        ];
        let b_rows = [
            [11.5897464605594, 11.5897464605594, 11.5897464605594],
            [-0.0222090599543964, -22.2628938866341, 16.8294256160278],
            [-25.276355838255, 6.9046553434811, 3.90421287409363],
        ];
        let bd_rows = [
            [
                -1.41463104225738,
                -8.68282216329463,
                -1.46329989989981,
                -8.68378314073852,
                -2.0270690578428,
                -8.69491488844313,
            ],
            [
                0.0393962122343102,
                0.0198925078811358,
                2.84880409210198,
                16.6841248008128,
                -2.88820030433629,
                -12.6214839125979,
            ],
            [
                2.65300287622868,
                18.8982400283451,
                -1.31865991578411,
                -5.21268380340304,
                -1.33434296044457,
                -2.98049856179144,
            ],
        ];
        let mut a = nalgebra::Matrix6::<f64>::zeros();
        let mut worst: f64 = 0.0;
        for j in 0..15 {
            let col = column(j);
            for r in 0..3 {
                let spec = match j {
                    0..=5 => a_rows[r][j],
                    6..=8 => b_rows[r][j - 6],
                    _ => bd_rows[r][j - 9],
                };
                let err = (col[3 + r] - spec).abs() / spec.abs().max(1.0);
                worst = worst.max(err);
                assert!(err < 1e-10, "column {j}, row {}: {} vs {spec}", 3 + r, col[3 + r]);
            }
            if j < 6 {
                for i in 0..6 {
                    a[(i, j)] = col[i];
                }
            }
        }
        eprintln!("linearisation: worst difference to the spec {worst:.2e}");
        let mut ev: Vec<f64> = a.complex_eigenvalues().iter().map(|c| c.re).collect();
        ev.sort_by(f64::total_cmp);
        for (g, e) in ev.iter().zip([-30.5538907427944, -7.85376866279046, -5.5432162124791]) {
            assert!(rel(*g, e) < 1e-10, "eigenvalue {g} vs {e}");
        }
        assert!(ev[3..].iter().all(|v| v.abs() < 1e-6), "three zero eigenvalues: {ev:?}");
    }
}
