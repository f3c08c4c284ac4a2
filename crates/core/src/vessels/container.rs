//! High-speed container ship: 4-DOF surge–sway–roll–yaw nonlinear model with propeller, rudder
//! and shaft dynamics (Son & Nomoto 1982; MSS `container.m`; spec `container.md`). L = 175 m.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::CoreResult;
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, NON_NEGATIVE, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::SVector;
use std::f64::consts::PI;

/// State `[u v r x y psi p phi delta n_rpm]` (m/s, m/s, rad/s, m, m, rad, rad/s, rad, rad, rpm);
/// δ positive turns to starboard; n the actual shaft speed (must stay > 0).
pub type ContainerState = SVector<f64, 10>;
/// Input `[delta_c, n_c_rpm]`: commanded rudder (rad, positive to starboard) and shaft speed (rpm).
pub type ContainerInput = SVector<f64, 2>;

const DEG: f64 = PI / 180.0;

crate::model_params! {
    /// Container-ship parameters (spec §5, §6): prime masses and inertias, main data, the
    /// hydrodynamic derivatives, the rudder and propeller coefficients exactly as in the source,
    /// and the actuator limits.
    pub struct ContainerParams {
        L: f64 = 175.0, "m", POSITIVE, "length L";
        m: f64 = 0.00792, "-", POSITIVE, "mass m' (prime)";
        mx: f64 = 0.000238, "-", ANY, "surge added mass m'_x";
        my: f64 = 0.007049, "-", ANY, "sway added mass m'_y";
        Ix: f64 = 0.0000176, "-", POSITIVE, "roll inertia I'_x";
        alphay: f64 = 0.05, "-", ANY, "alpha_y: sway added-mass coupling into yaw";
        lx: f64 = 0.0313, "-", ANY, "roll arm l'_x of the surge added mass";
        ly: f64 = 0.0313, "-", ANY, "roll arm l'_y of the sway added mass";
        Iz: f64 = 0.000456, "-", POSITIVE, "yaw inertia I'_z";
        Jx: f64 = 0.0000034, "-", ANY, "roll added inertia J'_x";
        Jz: f64 = 0.000419, "-", ANY, "yaw added inertia J'_z";
        g: f64 = 9.81, "m/s^2", POSITIVE, "acceleration of gravity";
        nabla: f64 = 21222.0, "m^3", POSITIVE, "displacement volume";
        AR: f64 = 33.0376, "m^2", POSITIVE, "rudder area";
        Delta: f64 = 1.8219, "-", POSITIVE, "rudder aspect ratio";
        D: f64 = 6.533, "m", POSITIVE, "propeller diameter";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density";
        t: f64 = 0.175, "-", ANY, "thrust deduction";
        Xuu: f64 = -0.0004226, "-", ANY, "hydrodynamic derivative Xuu (prime)";
        Xvr: f64 = -0.00311, "-", ANY, "hydrodynamic derivative Xvr (prime)";
        Xrr: f64 = 0.00020, "-", ANY, "hydrodynamic derivative Xrr (prime)";
        Xphiphi: f64 = -0.00020, "-", ANY, "hydrodynamic derivative Xphiphi (prime)";
        Xvv: f64 = -0.00386, "-", ANY, "hydrodynamic derivative Xvv (prime)";
        Kv: f64 = 0.0003026, "-", ANY, "hydrodynamic derivative Kv (prime)";
        Kr: f64 = -0.000063, "-", ANY, "hydrodynamic derivative Kr (prime)";
        Kp: f64 = -0.0000075, "-", ANY, "hydrodynamic derivative Kp (prime)";
        Kphi: f64 = -0.000021, "-", ANY, "hydrodynamic derivative Kphi (prime)";
        Kvvv: f64 = 0.002843, "-", ANY, "hydrodynamic derivative Kvvv (prime)";
        Krrr: f64 = -0.0000462, "-", ANY, "hydrodynamic derivative Krrr (prime)";
        Kvvr: f64 = -0.000588, "-", ANY, "hydrodynamic derivative Kvvr (prime)";
        Kvrr: f64 = 0.0010565, "-", ANY, "hydrodynamic derivative Kvrr (prime)";
        Kvvphi: f64 = -0.0012012, "-", ANY, "hydrodynamic derivative Kvvphi (prime)";
        Kvphiphi: f64 = -0.0000793, "-", ANY, "hydrodynamic derivative Kvphiphi (prime)";
        Krrphi: f64 = -0.000243, "-", ANY, "hydrodynamic derivative Krrphi (prime)";
        Krphiphi: f64 = 0.00003569, "-", ANY, "hydrodynamic derivative Krphiphi (prime)";
        Yv: f64 = -0.0116, "-", ANY, "hydrodynamic derivative Yv (prime)";
        Yr: f64 = 0.00242, "-", ANY, "hydrodynamic derivative Yr (prime)";
        Yp: f64 = 0.0, "-", ANY, "hydrodynamic derivative Yp (prime)";
        Yphi: f64 = -0.000063, "-", ANY, "hydrodynamic derivative Yphi (prime)";
        Yvvv: f64 = -0.109, "-", ANY, "hydrodynamic derivative Yvvv (prime)";
        Yrrr: f64 = 0.00177, "-", ANY, "hydrodynamic derivative Yrrr (prime)";
        Yvvr: f64 = 0.0214, "-", ANY, "hydrodynamic derivative Yvvr (prime)";
        Yvrr: f64 = -0.0405, "-", ANY, "hydrodynamic derivative Yvrr (prime)";
        Yvvphi: f64 = 0.04605, "-", ANY, "hydrodynamic derivative Yvvphi (prime)";
        Yvphiphi: f64 = 0.00304, "-", ANY, "hydrodynamic derivative Yvphiphi (prime)";
        Yrrphi: f64 = 0.009325, "-", ANY, "hydrodynamic derivative Yrrphi (prime)";
        Yrphiphi: f64 = -0.001368, "-", ANY, "hydrodynamic derivative Yrphiphi (prime)";
        Nv: f64 = -0.0038545, "-", ANY, "hydrodynamic derivative Nv (prime)";
        Nr: f64 = -0.00222, "-", ANY, "hydrodynamic derivative Nr (prime)";
        Np: f64 = 0.000213, "-", ANY, "hydrodynamic derivative Np (prime)";
        Nphi: f64 = -0.0001424, "-", ANY, "hydrodynamic derivative Nphi (prime)";
        Nvvv: f64 = 0.001492, "-", ANY, "hydrodynamic derivative Nvvv (prime)";
        Nrrr: f64 = -0.00229, "-", ANY, "hydrodynamic derivative Nrrr (prime)";
        Nvvr: f64 = -0.0424, "-", ANY, "hydrodynamic derivative Nvvr (prime)";
        Nvrr: f64 = 0.00156, "-", ANY, "hydrodynamic derivative Nvrr (prime)";
        Nvvphi: f64 = -0.019058, "-", ANY, "hydrodynamic derivative Nvvphi (prime)";
        Nvphiphi: f64 = -0.0053766, "-", ANY, "hydrodynamic derivative Nvphiphi (prime)";
        Nrrphi: f64 = -0.0038592, "-", ANY, "hydrodynamic derivative Nrrphi (prime)";
        Nrphiphi: f64 = 0.0024195, "-", ANY, "hydrodynamic derivative Nrphiphi (prime)";
        kk: f64 = 0.631, "-", ANY, "propeller-race coefficient k";
        epsilon: f64 = 0.921, "-", ANY, "rudder inflow ratio epsilon";
        xR: f64 = -0.5, "-", ANY, "rudder position x'_R";
        wp: f64 = 0.184, "-", ANY, "wake fraction w_p";
        tau: f64 = 1.09, "-", ANY, "propeller inflow coefficient tau";
        xp: f64 = -0.526, "-", ANY, "propeller position x'_p";
        cpv: f64 = 0.0, "-", ANY, "propeller inflow coefficient c_pv";
        cpr: f64 = 0.0, "-", ANY, "propeller inflow coefficient c_pr";
        ga: f64 = 0.088, "-", ANY, "rudder flow-straightening coefficient gamma";
        cRr: f64 = -0.156, "-", ANY, "rudder inflow coefficient c_Rr";
        cRrrr: f64 = -0.275, "-", ANY, "rudder inflow coefficient c_Rrrr";
        cRrrv: f64 = 1.96, "-", ANY, "rudder inflow coefficient c_Rrrv";
        cRX: f64 = 0.71, "-", ANY, "rudder drag coefficient c_RX";
        aH: f64 = 0.237, "-", ANY, "rudder-hull interaction a_H";
        zR: f64 = 0.033, "-", ANY, "rudder height z'_R";
        xH: f64 = -0.48, "-", ANY, "hull interaction position x'_H";
        GM: f64 = 0.3, "m", ANY, "metacentric height GM (GM' = GM/L)";
        KT0: f64 = 0.527, "-", ANY, "propeller thrust coefficient K_T = KT0 - KT1 J";
        KT1: f64 = 0.455, "-", ANY, "propeller thrust slope KT1";
        delta_max: f64 = 10.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (10 deg)";
        ddelta_max: f64 = 5.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (5 deg/s)";
        n_max: f64 = 160.0, "rpm", POSITIVE, "shaft speed command limit";
        Tm_n: f64 = 5.65, "-", POSITIVE, "shaft time constant T_m = Tm_n/n (n in rps) above n_Tm";
        Tm_slow: f64 = 18.83, "s", POSITIVE, "shaft time constant at or below n_Tm";
        n_Tm: f64 = 0.3, "rps", NON_NEGATIVE, "shaft speed above which T_m = Tm_n/n";
        n_nominal: f64 = 70.0, "rpm", POSITIVE, "nominal shaft speed: the nominal state and the command a new fleet holds";
    }
}

crate::lane_coefficients! {
    /// What the container ship's equations read: the parameters of [`ContainerParams`] and D⁴.
    pub struct ContainerCoef {
        L,
        m,
        mx,
        my,
        Ix,
        alphay,
        lx,
        ly,
        Iz,
        Jx,
        Jz,
        g,
        nabla,
        AR,
        Delta,
        D,
        rho,
        t,
        Xuu,
        Xvr,
        Xrr,
        Xphiphi,
        Xvv,
        Kv,
        Kr,
        Kp,
        Kphi,
        Kvvv,
        Krrr,
        Kvvr,
        Kvrr,
        Kvvphi,
        Kvphiphi,
        Krrphi,
        Krphiphi,
        Yv,
        Yr,
        Yp,
        Yphi,
        Yvvv,
        Yrrr,
        Yvvr,
        Yvrr,
        Yvvphi,
        Yvphiphi,
        Yrrphi,
        Yrphiphi,
        Nv,
        Nr,
        Np,
        Nphi,
        Nvvv,
        Nrrr,
        Nvvr,
        Nvrr,
        Nvvphi,
        Nvphiphi,
        Nrrphi,
        Nrphiphi,
        kk,
        epsilon,
        xR,
        wp,
        tau,
        xp,
        cpv,
        cpr,
        ga,
        cRr,
        cRrrr,
        cRrrv,
        cRX,
        aH,
        zR,
        xH,
        GM,
        KT0,
        KT1,
        delta_max,
        ddelta_max,
        n_max,
        Tm_n,
        Tm_slow,
        n_Tm,
        n_nominal,
        D4,
    }
}

/// The container ship.
///
/// Prime system with the speed U = √(u_r² + v_r²) from the state (relative to the current);
/// rudder 10°, 5°/s; shaft 160 rpm with time constant T_m = 5.65/n s (n > 0.3 rps) else 18.83 s;
/// propeller K_T = 0.527 − 0.455 J; rudder inflow u_R, v_R and normal force F_N; X', Y', K', N'
/// of spec §4.6 and the coupled sway–roll–yaw inertia solved in closed form (spec §4.7).
/// Kinematics: ẋ = u cos ψ − v sin ψ cos φ, ẏ = u sin ψ + v cos ψ cos φ, ψ̇ = r cos φ, φ̇ = p.
///
/// Domain (spec §8): U > 0 and n > 0 (the source errors otherwise); a vessel leaving it is
/// marked diverged. Environmental loads `tau` enter as prime forces with ρ = 1025 kg/m³.
#[derive(Clone, Debug, PartialEq)]
pub struct Container {
    c: ContainerParams,
    k: ContainerCoef<f64>,
}

impl Default for Container {
    fn default() -> Self {
        Container::build(ContainerParams::default())
    }
}

impl Container {
    fn build(c: ContainerParams) -> Self {
        let k = ContainerCoef {
            L: c.L,
            m: c.m,
            mx: c.mx,
            my: c.my,
            Ix: c.Ix,
            alphay: c.alphay,
            lx: c.lx,
            ly: c.ly,
            Iz: c.Iz,
            Jx: c.Jx,
            Jz: c.Jz,
            g: c.g,
            nabla: c.nabla,
            AR: c.AR,
            Delta: c.Delta,
            D: c.D,
            rho: c.rho,
            t: c.t,
            Xuu: c.Xuu,
            Xvr: c.Xvr,
            Xrr: c.Xrr,
            Xphiphi: c.Xphiphi,
            Xvv: c.Xvv,
            Kv: c.Kv,
            Kr: c.Kr,
            Kp: c.Kp,
            Kphi: c.Kphi,
            Kvvv: c.Kvvv,
            Krrr: c.Krrr,
            Kvvr: c.Kvvr,
            Kvrr: c.Kvrr,
            Kvvphi: c.Kvvphi,
            Kvphiphi: c.Kvphiphi,
            Krrphi: c.Krrphi,
            Krphiphi: c.Krphiphi,
            Yv: c.Yv,
            Yr: c.Yr,
            Yp: c.Yp,
            Yphi: c.Yphi,
            Yvvv: c.Yvvv,
            Yrrr: c.Yrrr,
            Yvvr: c.Yvvr,
            Yvrr: c.Yvrr,
            Yvvphi: c.Yvvphi,
            Yvphiphi: c.Yvphiphi,
            Yrrphi: c.Yrrphi,
            Yrphiphi: c.Yrphiphi,
            Nv: c.Nv,
            Nr: c.Nr,
            Np: c.Np,
            Nphi: c.Nphi,
            Nvvv: c.Nvvv,
            Nrrr: c.Nrrr,
            Nvvr: c.Nvvr,
            Nvrr: c.Nvrr,
            Nvvphi: c.Nvvphi,
            Nvphiphi: c.Nvphiphi,
            Nrrphi: c.Nrrphi,
            Nrphiphi: c.Nrphiphi,
            kk: c.kk,
            epsilon: c.epsilon,
            xR: c.xR,
            wp: c.wp,
            tau: c.tau,
            xp: c.xp,
            cpv: c.cpv,
            cpr: c.cpr,
            ga: c.ga,
            cRr: c.cRr,
            cRrrr: c.cRrrr,
            cRrrv: c.cRrrv,
            cRX: c.cRX,
            aH: c.aH,
            zR: c.zR,
            xH: c.xH,
            GM: c.GM,
            KT0: c.KT0,
            KT1: c.KT1,
            delta_max: c.delta_max,
            ddelta_max: c.ddelta_max,
            n_max: c.n_max,
            Tm_n: c.Tm_n,
            Tm_slow: c.Tm_slow,
            n_Tm: c.n_Tm,
            n_nominal: c.n_nominal,
            D4: c.D.powi(4),
        };
        Container { c, k }
    }

    /// The source function in native conventions (identical to the public ones for this model)
    /// with no current: returns (ẋ, U).
    pub fn native_derivative(&self, x: &[f64; 10], ui: [f64; 2]) -> ([f64; 10], f64) {
        let d = self.derivative(0.0, &ContainerState::from(*x), &ContainerInput::from(ui), &Loads::ZERO);
        let mut out = [0.0; 10];
        out.copy_from_slice(d.as_slice());
        (out, (x[0] * x[0] + x[1] * x[1]).sqrt())
    }
}

impl LaneForm<Container> for Container {
    const ACTIVE: bool = true;
    type Coef<R: Real> = ContainerCoef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> ContainerCoef<Lanes<I>> {
        let mut k = [&models[0].k; 8];
        for (ki, m) in k.iter_mut().zip(models) {
            *ki = &m.k;
        }
        ContainerCoef::gather(isa, &k[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &ContainerCoef<R>,
        _t: f64,
        x: &RealVec<R, 10>,
        u_in: &RealVec<R, 2>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 10> {
        let l = c.L;
        let (spsi, cpsi) = x[5].sin_cos();
        let zero = x[0].lit(0.0);
        let (uc, vc, duc, dvc) = match loads {
            None => (zero, zero, zero, zero),
            Some(ld) => {
                let [uc, vc] = surface_current_body(spsi, cpsi, &ld.current_ned);
                let [duc, dvc] = surface_current_rate(x[2], [uc, vc]);
                (uc, vc, duc, dvc)
            }
        };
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
        let mut n_c = (u_in[1] / 60.0) * l / big_u * big_u / l;

        // rudder servo
        let delta_c = ship_limit(u_in[0], c.delta_max);
        let delta_dot = ship_limit(delta_c - delta, c.ddelta_max);
        // shaft
        n_c = ship_limit(n_c, c.n_max / 60.0);
        let tm = R::select(c.n_Tm.lt(n), c.Tm_n / n, c.Tm_slow);
        let n_dot = (n_c - n) / tm * 60.0;

        let w = c.rho * c.g * c.nabla / (c.rho * l * l * big_u * big_u / 2.0);
        let gm = c.GM / l;

        let m11 = c.m + c.mx;
        let m22 = c.m + c.my;
        let m32 = -c.my * c.ly;
        let m42 = c.my * c.alphay;
        let m33 = c.Ix + c.Jx;
        let m44 = c.Iz + c.Jz;

        let v_r = c.ga * v + c.cRr * r + c.cRrrr * r * r * r + c.cRrrv * r * r * v;
        let u_p = u * ((-c.wp + 1.0) + c.tau * ((v + c.xp * r) * (v + c.xp * r) + c.cpv * v + c.cpr * r));
        let j = u_p * big_u / (n * c.D);
        let kt = c.KT0 - c.KT1 * j;
        let u_r = u_p * c.epsilon * (c.kk * 8.0 * kt / (j * PI * j) + 1.0).sqrt();
        let alpha_r = delta + (v_r / u_r).atan();
        let f_n =
            -((c.Delta * 6.13) / (c.Delta + 2.25)) * (c.AR / (l * l)) * (u_r * u_r + v_r * v_r) * alpha_r.sin_cos().0;
        let thrust = c.rho * 2.0 * c.D4 / (big_u * big_u * l * l * c.rho) * kt * n * n.abs();

        let (sd, cd) = delta.sin_cos();
        let mut xp = c.Xuu * u * u
            + (-c.t + 1.0) * thrust
            + c.Xvr * v * r
            + c.Xvv * v * v
            + c.Xrr * r * r
            + c.Xphiphi * phi * phi
            + c.cRX * f_n * sd
            + (c.m + c.my) * v * r;
        let mut yp = c.Yv * v
            + c.Yr * r
            + c.Yp * p
            + c.Yphi * phi
            + c.Yvvv * v * v * v
            + c.Yrrr * r * r * r
            + c.Yvvr * v * v * r
            + c.Yvrr * v * r * r
            + c.Yvvphi * v * v * phi
            + c.Yvphiphi * v * phi * phi
            + c.Yrrphi * r * r * phi
            + c.Yrphiphi * r * phi * phi
            + (c.aH + 1.0) * f_n * cd
            - (c.m + c.mx) * u * r;
        let mut kp = c.Kv * v
            + c.Kr * r
            + c.Kp * p
            + c.Kphi * phi
            + c.Kvvv * v * v * v
            + c.Krrr * r * r * r
            + c.Kvvr * v * v * r
            + c.Kvrr * v * r * r
            + c.Kvvphi * v * v * phi
            + c.Kvphiphi * v * phi * phi
            + c.Krrphi * r * r * phi
            + c.Krphiphi * r * phi * phi
            - (c.aH + 1.0) * c.zR * f_n * cd
            + c.mx * c.lx * u * r
            - w * gm * phi;
        let mut np = c.Nv * v
            + c.Nr * r
            + c.Np * p
            + c.Nphi * phi
            + c.Nvvv * v * v * v
            + c.Nrrr * r * r * r
            + c.Nvvr * v * v * r
            + c.Nvrr * v * r * r
            + c.Nvvphi * v * v * phi
            + c.Nvphiphi * v * phi * phi
            + c.Nrrphi * r * r * phi
            + c.Nrphiphi * r * phi * phi
            + (c.xR + c.aH * c.xH) * f_n * cd;
        if let Some(ld) = loads {
            let q = c.rho * 0.5 * l * l * big_u * big_u;
            xp = xp + ld.tau[0] / q;
            yp = yp + ld.tau[1] / q;
            kp = kp + ld.tau[3] / (q * l);
            np = np + ld.tau[5] / (q * l);
        }

        let det_m = m22 * m33 * m44 - m32 * m32 * m44 - m42 * m42 * m33;
        let vd = (m33 * m44 * yp - m32 * m44 * kp - m42 * m33 * np) / det_m;
        let pd = (-m32 * m44 * yp + (m22 * m44 - m42 * m42) * kp + m32 * m42 * np) / det_m;
        let rd = (-m42 * m33 * yp + m32 * m42 * kp + (m22 * m33 - m32 * m32) * np) / det_m;
        let (_, cphi) = phi.sin_cos();
        let u2l = big_u * big_u / l;
        RealVec([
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

    /// n > 0 and U > 0 through the water (spec §8).
    #[inline(always)]
    fn in_domain<R: Real>(_c: &ContainerCoef<R>, x: &RealVec<R, 10>, current_ned: &[R; 3]) -> R::Mask {
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, current_ned);
        let zero = x[0].lit(0.0);
        zero.lt(x[9]) & !((x[0] - uc).eq(zero) & (x[1] - vc).eq(zero))
    }
}

impl Vessel for Container {
    type Lanes = Self;

    type State = ContainerState;
    type Input = ContainerInput;

    type Params = ContainerParams;

    fn from_params(c: &ContainerParams) -> CoreResult<Self> {
        check_all(c)?;
        Ok(Container::build(c.clone()))
    }

    fn params(&self) -> &ContainerParams {
        &self.c
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let (dmax, nmax) = (self.c.delta_max, self.c.n_max);
        VesselInfo::of(
            self,
            "container",
            "High-speed container ship, 4-DOF surge-sway-roll-yaw with propeller, rudder and shaft dynamics (Son & Nomoto 1982), L = 175 m",
            vec![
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
            vec![
                Signal {
                    name: "delta_c",
                    unit: "rad",
                    description: "commanded rudder angle, positive to starboard (limited to delta_max, rate ddelta_max)",
                    limits: Some([-dmax, dmax]),
                },
                Signal {
                    name: "n_c_rpm",
                    unit: "rpm",
                    description: "commanded shaft speed, 0 to n_max (the model has no astern: the shaft must turn ahead)",
                    limits: Some([0.0, nmax]),
                },
            ],
        )
        .with_rudder(0, Some(8))
        .with_shaft(1, Some(9))
        .with_ship(Some(self.c.L), Some(7.3296))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &ContainerState, u: &ContainerInput, loads: &Loads) -> ContainerState {
        let l = RealLoads::of(loads);
        ContainerState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.k,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &ContainerState) -> [f64; 6] {
        [x[3], x[4], 0.0, x[7], 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &ContainerState) -> [f64; 6] {
        [x[0], x[1], 0.0, x[6], 0.0, x[2]]
    }

    /// 7.3296 m/s at `n_nominal` = 70 rpm (the reference runs' start), straight and level.
    fn nominal_state(&self) -> ContainerState {
        ContainerState::from([7.3296, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, self.c.n_nominal])
    }

    /// Rudder midships, shaft at `n_nominal`.
    fn nominal_input(&self) -> ContainerInput {
        ContainerInput::from([0.0, self.c.n_nominal])
    }

    #[inline]
    fn check_domain(&self, x: &ContainerState, current_ned: &[f64; 3]) -> Result<(), String> {
        if x[9] <= 0.0 {
            return Err(format!("shaft speed n = {} rpm <= 0: the model allows only n > 0 (no astern)", x[9]));
        }
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, vc] = surface_current_body(spsi, cpsi, current_ned);
        if x[0] - uc == 0.0 && x[1] - vc == 0.0 {
            return Err("speed through the water U = 0: the prime-system model divides by U".into());
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 10], ui: [f64; 2], e: [f64; 10], u: f64) {
        let (d, big_u) = Container::default().native_derivative(&x, ui);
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
        let mut x = Container::default().nominal_state();
        x[9] = 0.0;
        assert!(Container::default().check_domain(&x, &[0.0; 3]).unwrap_err().contains("shaft speed"));
        let mut x = Container::default().nominal_state();
        x[0] = 0.0;
        assert!(Container::default().check_domain(&x, &[0.0; 3]).unwrap_err().contains("U = 0"));
    }
}
