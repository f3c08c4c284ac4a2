//! Multipurpose naval vessel: 4-DOF surge–sway–roll–yaw manoeuvring model of the second-order
//! modulus type (Blanke & Christensen 1993; MSS `navalvessel.m` by T. Perez; spec
//! `navalvessel.md`). Lpp = 51.5 m, 357 m³.

use crate::angle::sat;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{mat3_vec, rows3, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, NON_NEGATIVE, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, SVector};

/// State `[u v p r phi psi x y]` (m/s, m/s, rad/s, rad/s, rad, rad, m, m): the source's six states
/// and the NED position (ẋ = u cos ψ − v sin ψ, ẏ = u sin ψ + v cos ψ, as the reference runs
/// integrate it alongside).
pub type NavalVesselState = SVector<f64, 8>;
/// Input τ = `[X Y K N]` (N, N, N·m, N·m) in body axes; positive N turns to starboard.
pub type NavalVesselInput = SVector<f64, 4>;

crate::model_params! {
    /// Naval-vessel parameters (spec §5): constants, mass and geometry and the hydrodynamic
    /// derivatives exactly as in the source.
    pub struct NavalVesselParams {
        rho: f64 = 1014.0, "kg/m^3", POSITIVE, "water density (the source uses 1014, not 1025)";
        g: f64 = 9.81, "m/s^2", POSITIVE, "acceleration of gravity";
        disp: f64 = 357.0, "m^3", POSITIVE, "displacement volume";
        Izz: f64 = 47.934e6, "kg m^2", POSITIVE, "yaw moment of inertia";
        Ixx: f64 = 2.3763e6, "kg m^2", POSITIVE, "roll moment of inertia";
        GM: f64 = 1.1, "m", ANY, "transverse metacentric height gm";
        xG: f64 = -3.38, "m", ANY, "CG x from the origin, positive forward";
        VCG: f64 = 3.36, "m", ANY, "vertical CG above the keel";
        D: f64 = 2.3, "m", ANY, "draught (zG = -(VCG - D))";
        Xudot: f64 = -17400.0, "SI", ANY, "hydrodynamic derivative Xudot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Xuau: f64 = -1.96e+003, "SI", ANY, "hydrodynamic derivative Xuau (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Xvr_m: f64 = 0.33, "-", ANY, "Xvr = Xvr_m m (surge force from v r)";
        Yvdot: f64 = -393000.0, "SI", ANY, "hydrodynamic derivative Yvdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Ypdot: f64 = -296000.0, "SI", ANY, "hydrodynamic derivative Ypdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Yrdot: f64 = -1400000.0, "SI", ANY, "hydrodynamic derivative Yrdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Yauv: f64 = -11800.0, "SI", ANY, "hydrodynamic derivative Yauv (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Yur: f64 = 131000.0, "SI", ANY, "hydrodynamic derivative Yur (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Yvav: f64 = -3700.0, "SI", ANY, "hydrodynamic derivative Yvav (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Yvar: f64 = -794000.0, "SI", ANY, "hydrodynamic derivative Yvar (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Yrav: f64 = -182000.0, "SI", ANY, "hydrodynamic derivative Yrav (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Ybauv: f64 = 10800.0, "SI", ANY, "hydrodynamic derivative Ybauv (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Ybaur: f64 = 251000.0, "SI", ANY, "hydrodynamic derivative Ybaur (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Ybuu: f64 = -74.0, "SI", ANY, "hydrodynamic derivative Ybuu (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kvdot: f64 = 296000.0, "SI", ANY, "hydrodynamic derivative Kvdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kpdot: f64 = -774000.0, "SI", ANY, "hydrodynamic derivative Kpdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Krdot: f64 = 0.0, "SI", ANY, "hydrodynamic derivative Krdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kauv: f64 = 9260.0, "SI", ANY, "hydrodynamic derivative Kauv (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kur: f64 = -102000.0, "SI", ANY, "hydrodynamic derivative Kur (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kvav: f64 = 29300.0, "SI", ANY, "hydrodynamic derivative Kvav (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kvar: f64 = 621000.0, "SI", ANY, "hydrodynamic derivative Kvar (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Krav: f64 = 142000.0, "SI", ANY, "hydrodynamic derivative Krav (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kbauv: f64 = -8400.0, "SI", ANY, "hydrodynamic derivative Kbauv (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kbaur: f64 = -196000.0, "SI", ANY, "hydrodynamic derivative Kbaur (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kbuu: f64 = -1180.0, "SI", ANY, "hydrodynamic derivative Kbuu (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kaup: f64 = -15500.0, "SI", ANY, "hydrodynamic derivative Kaup (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kpap: f64 = -416000.0, "SI", ANY, "hydrodynamic derivative Kpap (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kp: f64 = -500000.0, "SI", ANY, "hydrodynamic derivative Kp (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Kbbb_mg: f64 = -0.325, "-", ANY, "cubic roll restoring Kbbb = Kbbb_mg m g";
        Nvdot: f64 = 538000.0, "SI", ANY, "hydrodynamic derivative Nvdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Npdot: f64 = 0.0, "SI", ANY, "hydrodynamic derivative Npdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Nrdot: f64 = -38.7e6, "SI", ANY, "hydrodynamic derivative Nrdot (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Nauv: f64 = -92000.0, "SI", ANY, "hydrodynamic derivative Nauv (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Naur: f64 = -4710000.0, "SI", ANY, "hydrodynamic derivative Naur (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Nrar: f64 = -202000000.0, "SI", ANY, "hydrodynamic derivative Nrar (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Nrav: f64 = -15600000.0, "SI", ANY, "hydrodynamic derivative Nrav (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Nbauv: f64 = -214000.0, "SI", ANY, "hydrodynamic derivative Nbauv (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Nbuar: f64 = -4980000.0, "SI", ANY, "hydrodynamic derivative Nbuar (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        Nbuau: f64 = -8000.0, "SI", ANY, "hydrodynamic derivative Nbuau (a: absolute value, b: phi; e.g. Yauv = Y_|u|v)";
        u_nominal: f64 = 8.0, "m/s", ANY, "nominal speed U_nom (the nominal state; unused by the equations)";
    }
}

crate::model_params! {
    /// The optional rudder and steering machine of the MSS Simulink demo (spec §6).
    pub struct NavalRudderParams {
        delta_max: f64 = 45.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "steering machine angle limit (45 deg)";
        ddelta_max: f64 = 20.0 * DEG, "rad/s", POSITIVE, "steering machine rate limit (20 deg/s)";
        T_delta: f64 = 0.2, "s", POSITIVE, "steering machine time constant t_c";
        rho_rudder: f64 = 1025.0, "kg/m^3", POSITIVE, "water density of the rudder block (its default, not the hull's)";
        A_rudder: f64 = 3.0, "m^2", POSITIVE, "rudder area A";
        AR_rudder: f64 = 3.0, "-", POSITIVE, "rudder aspect ratio";
        CD0_rudder: f64 = 0.0065, "-", NON_NEGATIVE, "rudder zero-lift drag coefficient";
        stall: f64 = 23.0 * std::f64::consts::PI / 180.0, "rad", POSITIVE, "rudder stall angle";
        CL_stall: f64 = 1.25, "-", ANY, "lift coefficient at stall (dC_L = CL_stall / stall)";
        s_p: f64 = 1.5, "m", ANY, "rudder span (the lift acts s_p/2 below the CG height VCG)";
        LCG_rudder: f64 = 19.82, "m", ANY, "rudder lever arm aft of the CG";
        u_nominal_rudder: f64 = 7.0, "m/s", ANY, "nominal speed with the rudder (the demo's start)";
    }
}

crate::joined_params! {
    /// The naval vessel with the rudder and steering machine: the hull's parameters, then the
    /// rudder's.
    pub struct NavalVesselRudderParams { hull: NavalVesselParams, rudder: NavalRudderParams }
}

const DEG: f64 = std::f64::consts::PI / 180.0;

/// The naval vessel: forces Xh, Yh, Kh, Nh of spec §4.2, rigid-body centripetal terms, roll
/// restoring −ρ g GM ∇ φ + K_φφφ φ³ (ρ = 1014), and the non-symmetric mass matrix solved for
/// (u̇; v̇, ṗ, ṙ); φ̇ = p, ψ̇ = r (no Euler coupling, as the source). Quirk kept: the N_{φ|uv|} term
/// multiplies φ|u φ| as the source writes it. Hydrodynamic terms use the velocity relative to
/// the current; the rigid-body terms use the absolute velocity.
#[derive(Clone, Debug, PartialEq)]
pub struct NavalVessel {
    c: NavalVesselParams,
    /// m = ∇ ρ (kg).
    m: f64,
    /// zG = −(VCG − D) (m), CG above the origin at the waterline.
    zg: f64,
    m11: f64,
    m3_inv: Matrix3<f64>,
}

impl Default for NavalVessel {
    fn default() -> Self {
        Self::new()
    }
}

impl NavalVessel {
    /// The model with the source's coefficients.
    pub fn new() -> Self {
        NavalVessel::build(NavalVesselParams::default()).unwrap_or_else(|| unreachable!("the source's M is invertible"))
    }

    fn build(c: NavalVesselParams) -> Option<Self> {
        let m = c.disp * c.rho;
        let zg = -(c.VCG - c.D);
        let m3 = Matrix3::new(
            m - c.Yvdot,
            -(m * zg + c.Ypdot),
            m * c.xG - c.Yrdot,
            -(m * zg + c.Kvdot),
            c.Ixx - c.Kpdot,
            -c.Krdot,
            m * c.xG - c.Nvdot,
            -c.Npdot,
            c.Izz - c.Nrdot,
        );
        Some(NavalVessel { m11: m - c.Xudot, m3_inv: m3.try_inverse()?, m, zg, c })
    }

    /// zG = −(VCG − D) (m).
    pub fn zg(&self) -> f64 {
        self.zg
    }

    /// The source function: ẋ of [u v p r φ ψ] for τ = [X Y K N].
    pub fn native_derivative(&self, x: &[f64; 6], tau: [f64; 4]) -> [f64; 6] {
        let s = NavalVesselState::from([x[0], x[1], x[2], x[3], x[4], x[5], 0.0, 0.0]);
        let d = self.derivative(0.0, &s, &NavalVesselInput::from(tau), &Loads::ZERO);
        [d[0], d[1], d[2], d[3], d[4], d[5]]
    }
}

crate::lane_coefficients! {
    /// What the hull's equations read: the parameters of [`NavalVesselParams`], m = ∇ρ, zG, m − Xudot
    /// and the inverse of the sway–roll–yaw mass matrix (row by row).
    pub struct NavalVesselCoef { rho, g, disp, Izz, Ixx, GM, xG, VCG, D, Xudot, Xuau, Xvr_m, Yvdot, Ypdot, Yrdot, Yauv, Yur, Yvav, Yvar, Yrav, Ybauv, Ybaur, Ybuu, Kvdot, Kpdot, Krdot, Kauv, Kur, Kvav, Kvar, Krav, Kbauv, Kbaur, Kbuu, Kaup, Kpap, Kp, Kbbb_mg, Nvdot, Npdot, Nrdot, Nauv, Naur, Nrar, Nrav, Nbauv, Nbuar, Nbuau, u_nominal, m, zg, m11; m3_inv[9] }
}

crate::lane_coefficients! {
    /// What the rudder and steering machine read: the parameters of [`NavalRudderParams`] and the
    /// hull's VCG.
    pub struct NavalRudderCoef { delta_max, ddelta_max, T_delta, rho_rudder, A_rudder, AR_rudder, CD0_rudder, stall, CL_stall, s_p, LCG_rudder, u_nominal_rudder, VCG }
}

impl NavalVessel {
    #[inline(always)]
    fn coef(&self) -> NavalVesselCoef<f64> {
        let c = &self.c;
        NavalVesselCoef {
            rho: c.rho,
            g: c.g,
            disp: c.disp,
            Izz: c.Izz,
            Ixx: c.Ixx,
            GM: c.GM,
            xG: c.xG,
            VCG: c.VCG,
            D: c.D,
            Xudot: c.Xudot,
            Xuau: c.Xuau,
            Xvr_m: c.Xvr_m,
            Yvdot: c.Yvdot,
            Ypdot: c.Ypdot,
            Yrdot: c.Yrdot,
            Yauv: c.Yauv,
            Yur: c.Yur,
            Yvav: c.Yvav,
            Yvar: c.Yvar,
            Yrav: c.Yrav,
            Ybauv: c.Ybauv,
            Ybaur: c.Ybaur,
            Ybuu: c.Ybuu,
            Kvdot: c.Kvdot,
            Kpdot: c.Kpdot,
            Krdot: c.Krdot,
            Kauv: c.Kauv,
            Kur: c.Kur,
            Kvav: c.Kvav,
            Kvar: c.Kvar,
            Krav: c.Krav,
            Kbauv: c.Kbauv,
            Kbaur: c.Kbaur,
            Kbuu: c.Kbuu,
            Kaup: c.Kaup,
            Kpap: c.Kpap,
            Kp: c.Kp,
            Kbbb_mg: c.Kbbb_mg,
            Nvdot: c.Nvdot,
            Npdot: c.Npdot,
            Nrdot: c.Nrdot,
            Nauv: c.Nauv,
            Naur: c.Naur,
            Nrar: c.Nrar,
            Nrav: c.Nrav,
            Nbauv: c.Nbauv,
            Nbuar: c.Nbuar,
            Nbuau: c.Nbuau,
            u_nominal: c.u_nominal,
            m: self.m,
            zg: self.zg,
            m11: self.m11,
            m3_inv: rows3(&self.m3_inv),
        }
    }
}

/// ẋ of the hull's [u v p r φ ψ x y] (the first 8 elements of `x`) under τ = [X Y K N].
#[inline(always)]
fn hull_derivative<R: Real>(c: &NavalVesselCoef<R>, x: &[R], tau: [R; 4], loads: Option<&RealLoads<R>>) -> [R; 8] {
    let (spsi, cpsi) = x[5].sin_cos();
    let zero = x[0].lit(0.0);
    let (uc, vc, duc, dvc, env) = match loads {
        None => (zero, zero, zero, zero, None),
        Some(l) => {
            let [uc, vc] = surface_current_body(spsi, cpsi, &l.current_ned);
            let [duc, dvc] = surface_current_rate(x[3], [uc, vc]);
            (uc, vc, duc, dvc, Some(l.tau))
        }
    };
    let (u, v, p, r, phi) = (x[0] - uc, x[1] - vc, x[2], x[3], x[4]);
    let (ua, va) = (x[0], x[1]);
    let (m, zg) = (c.m, c.zg);

    let xh = c.Xuau * u * u.abs() + (c.Xvr_m * m) * v * r;
    let yh = c.Yauv * u.abs() * v
        + c.Yur * u * r
        + c.Yvav * v * v.abs()
        + c.Yvar * v * r.abs()
        + c.Yrav * r * v.abs()
        + c.Ybauv * phi * (u * v).abs()
        + c.Ybaur * phi * (u * r).abs()
        + c.Ybuu * phi * u * u;
    let kbbb = c.Kbbb_mg * m * c.g;
    let kh = c.Kauv * u.abs() * v
        + c.Kur * u * r
        + c.Kvav * v * v.abs()
        + c.Kvar * v * r.abs()
        + c.Krav * r * v.abs()
        + c.Kbauv * phi * (u * v).abs()
        + c.Kbaur * phi * (u * r).abs()
        + c.Kbuu * phi * u * u
        + c.Kaup * u.abs() * p
        + c.Kpap * p * p.abs()
        + c.Kp * p
        + kbbb * phi * phi * phi
        - (c.rho * c.g * c.GM * c.disp) * phi;
    let nh = c.Nauv * u.abs() * v
        + c.Naur * u.abs() * r
        + c.Nrar * r * r.abs()
        + c.Nrav * r * v.abs()
        + c.Nbauv * phi * (u * phi).abs()
        + c.Nbuar * phi * u * r.abs()
        + c.Nbuau * phi * u * u.abs();
    let xc = m * (r * va + c.xG * r * r - zg * p * r);
    let yc = -m * ua * r;
    let kc = m * zg * ua * r;
    let nc = -m * c.xG * ua * r;
    let (mut f1, mut f) = (xh + xc + tau[0], [yh + yc + tau[1], kh + kc + tau[2], nh + nc + tau[3]]);
    if let Some(e) = env {
        f1 = f1 + e[0];
        f = [f[0] + e[1], f[1] + e[3], f[2] + e[5]];
    }
    let vpr = mat3_vec(&c.m3_inv, f);
    [f1 / c.m11 + duc, vpr[0] + dvc, vpr[1], vpr[2], p, r, cpsi * ua - spsi * va, spsi * ua + cpsi * va]
}

impl LaneForm<NavalVessel> for NavalVessel {
    const ACTIVE: bool = true;
    type Coef<R: Real> = NavalVesselCoef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> NavalVesselCoef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&NavalVesselCoef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        NavalVesselCoef::gather(isa, &refs[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &NavalVesselCoef<R>,
        _t: f64,
        x: &RealVec<R, 8>,
        tau: &RealVec<R, 4>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 8> {
        RealVec(hull_derivative(c, &x.0, tau.0, loads))
    }
}

impl Vessel for NavalVessel {
    type Lanes = Self;

    type State = NavalVesselState;
    type Input = NavalVesselInput;
    type Params = NavalVesselParams;

    fn from_params(c: &NavalVesselParams) -> CoreResult<Self> {
        check_all(c)?;
        let m = NavalVessel::build(c.clone()).ok_or_else(|| CoreError::Parameter {
            key: "Yvdot".into(),
            message: "the sway-roll-yaw mass matrix is singular".into(),
        })?;
        if m.m11 <= 0.0 {
            return Err(CoreError::Parameter {
                key: "Xudot".into(),
                message: format!("m - Xudot = {} must be > 0", m.m11),
            });
        }
        Ok(m)
    }

    fn params(&self) -> &NavalVesselParams {
        &self.c
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo::of(
            self,
            "naval_vessel",
            "Multipurpose naval vessel, 4-DOF surge-sway-roll-yaw (Blanke & Christensen 1993), Lpp = 51.5 m, 357 m^3; forces in",
            vec![
                s("u", "m/s", "surge speed over ground"),
                s("v", "m/s", "sway speed over ground"),
                s("p", "rad/s", "roll rate"),
                s("r", "rad/s", "yaw rate"),
                s("phi", "rad", "roll angle"),
                s("psi", "rad", "yaw angle"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
            ],
            vec![
                s("tau_x", "N", "surge force X"),
                s("tau_y", "N", "sway force Y"),
                s("tau_k", "N*m", "roll moment K"),
                s("tau_n", "N*m", "yaw moment N (positive turns to starboard)"),
            ],
        )
        .with_ship(Some(51.5), Some(self.c.u_nominal))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &NavalVesselState, tau: &NavalVesselInput, loads: &Loads) -> NavalVesselState {
        let l = RealLoads::of(loads);
        NavalVesselState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &tau.to_real(),
            l.as_ref(),
        ))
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
        NavalVesselState::from([self.c.u_nominal, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0])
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
/// source's sign: positive gives +Y at the stern, a turn to port) and relative speed V (m/s), with
/// the default rudder and the hull's VCG: see [`naval_rudder_forces_of`].
pub fn naval_rudder_forces(alpha: f64, v: f64) -> [f64; 4] {
    naval_rudder_forces_of(&NavalRudderParams::default(), NavalVesselParams::default().VCG, alpha, v)
}

/// Rudder force of the MSS Simulink "Rudder" block for rudder `r` on a hull with CG height `vcg`
/// (m): q = ½ρAV², C_L = dC_L sat(α, stall), τ = [−D, L, −(VCG − ½s_p)L, −LCG L] with
/// dC_L = CL_stall/stall, C_D = C_L²/(0.9πAR) + C_D0.
pub fn naval_rudder_forces_of(r: &NavalRudderParams, vcg: f64, alpha: f64, v: f64) -> [f64; 4] {
    rudder_forces(&rudder_coef(r, vcg), alpha, v)
}

fn rudder_coef(r: &NavalRudderParams, vcg: f64) -> NavalRudderCoef<f64> {
    NavalRudderCoef {
        delta_max: r.delta_max,
        ddelta_max: r.ddelta_max,
        T_delta: r.T_delta,
        rho_rudder: r.rho_rudder,
        A_rudder: r.A_rudder,
        AR_rudder: r.AR_rudder,
        CD0_rudder: r.CD0_rudder,
        stall: r.stall,
        CL_stall: r.CL_stall,
        s_p: r.s_p,
        LCG_rudder: r.LCG_rudder,
        u_nominal_rudder: r.u_nominal_rudder,
        VCG: vcg,
    }
}

/// [`naval_rudder_forces_of`] over [`Real`].
#[inline(always)]
fn rudder_forces<R: Real>(r: &NavalRudderCoef<R>, alpha: R, v: R) -> [R; 4] {
    let q = r.rho_rudder * 0.5 * r.A_rudder * v * v;
    let cl = r.CL_stall / r.stall * sat(alpha, r.stall);
    let lift = cl * q;
    let drag = (cl * cl / (r.AR_rudder * (0.9 * std::f64::consts::PI)) + r.CD0_rudder) * q;
    [-drag, lift, -(r.VCG - r.s_p * 0.5) * lift, -r.LCG_rudder * lift]
}

/// The naval vessel with its optional rudder and steering machine (MSS Simulink demo
/// `demoNavalVesselMano`, spec §6): δ̇ = sat((sat(δ_c, δ_max) − δ)/T_δ, δ̇_max) (45°, 20°/s,
/// 0.2 s), rudder forces of [`naval_rudder_forces_of`] at the speed through the water (the demo
/// feeds a constant 7 m/s; the actual speed is used here, identical at 7 m/s), plus the commanded
/// surge thrust. vesselsim's δ is positive to starboard (the block's rudder turns to port for a
/// positive angle).
#[derive(Clone, Debug, PartialEq, Default)]
pub struct NavalVesselRudder {
    p: NavalVesselRudderParams,
    hull: NavalVessel,
}

impl NavalVesselRudder {
    #[inline(always)]
    fn coef(&self) -> (NavalVesselCoef<f64>, NavalRudderCoef<f64>) {
        (self.hull.coef(), rudder_coef(&self.p.rudder, self.p.hull.VCG))
    }
}

impl LaneForm<NavalVesselRudder> for NavalVesselRudder {
    const ACTIVE: bool = true;
    type Coef<R: Real> = (NavalVesselCoef<R>, NavalRudderCoef<R>);

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> (NavalVesselCoef<Lanes<I>>, NavalRudderCoef<Lanes<I>>) {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let n = models.len().min(8);
        let hull: [&NavalVesselCoef<f64>; 8] = std::array::from_fn(|i| &c[i].0);
        let rudder: [&NavalRudderCoef<f64>; 8] = std::array::from_fn(|i| &c[i].1);
        (NavalVesselCoef::gather(isa, &hull[..n]), NavalRudderCoef::gather(isa, &rudder[..n]))
    }

    /// The hull under the rudder force at the speed through the water plus the surge thrust;
    /// the steering machine δ̇ = sat((sat(δ_c, δ_max) − δ)/T_δ, δ̇_max) in the block's sign.
    #[inline(always)]
    fn derivative<R: Real>(
        (hull, rd): &(NavalVesselCoef<R>, NavalRudderCoef<R>),
        _t: f64,
        x: &RealVec<R, 9>,
        u: &RealVec<R, 2>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 9> {
        let delta_src = -x[8];
        let delta_c_src = -u[0];
        let delta_dot_src = sat((sat(delta_c_src, rd.delta_max) - delta_src) / rd.T_delta, rd.ddelta_max);
        let speed = match loads {
            None => (x[0] * x[0] + x[1] * x[1]).sqrt(),
            Some(l) => {
                let (spsi, cpsi) = x[5].sin_cos();
                let [uc, vc] = surface_current_body(spsi, cpsi, &l.current_ned);
                ((x[0] - uc) * (x[0] - uc) + (x[1] - vc) * (x[1] - vc)).sqrt()
            }
        };
        let f = rudder_forces(rd, delta_src, speed);
        let dh = hull_derivative(hull, &x.0[..8], [f[0] + u[1], f[1], f[2], f[3]], loads);
        RealVec([dh[0], dh[1], dh[2], dh[3], dh[4], dh[5], dh[6], dh[7], -delta_dot_src])
    }
}

impl Vessel for NavalVesselRudder {
    type Lanes = Self;

    type State = NavalVesselRudderState;
    type Input = NavalVesselRudderInput;

    type Params = NavalVesselRudderParams;

    fn from_params(p: &NavalVesselRudderParams) -> CoreResult<Self> {
        check_all(&p.rudder)?;
        Ok(NavalVesselRudder { hull: NavalVessel::from_params(&p.hull)?, p: p.clone() })
    }

    fn params(&self) -> &NavalVesselRudderParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let mut states = self.hull.info().states;
        states.push(s("delta", "rad", "actual rudder angle, positive to starboard"));
        let dmax = self.p.rudder.delta_max;
        VesselInfo::of(
            self,
            "naval_vessel_rudder",
            "Naval vessel (Blanke & Christensen 1993) with the MSS rudder and steering machine (45 deg, 20 deg/s, 0.2 s)",
            states,
            vec![
                Signal {
                    name: "delta_c",
                    unit: "rad",
                    description: "rudder command, positive to starboard (limited to delta_max, rate ddelta_max)",
                    limits: Some([-dmax, dmax]),
                },
                s("tau_x", "N", "surge thrust (1960 U^2 balances the drag at U)"),
            ],
        )
        .with_rudder(0, Some(8))
        .with_ship(Some(51.5), Some(self.p.rudder.u_nominal_rudder))
    }

    #[inline(always)]
    fn derivative(
        &self,
        t: f64,
        x: &NavalVesselRudderState,
        u: &NavalVesselRudderInput,
        loads: &Loads,
    ) -> NavalVesselRudderState {
        let l = RealLoads::of(loads);
        NavalVesselRudderState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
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
        x[0] = self.p.rudder.u_nominal_rudder;
        x
    }
}

#[cfg(test)]
mod rudder_tests {
    use super::*;

    fn close(a: f64, b: f64) -> bool {
        crate::test_support::close_rel(a, b, 1e-12, 0.0)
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
