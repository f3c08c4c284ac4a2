//! Esso Osaka 190 000 dwt tanker: 3-DOF manoeuvring model with shaft speed and shallow-water
//! effects (Van Berlekom & Goddard 1972; MSS `tanker.m`; spec `tanker.md`). L = 304.8 m.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::SVector;

/// State `[u v r x y psi delta n_rpm]` (m/s, m/s, rad/s, m, m, rad, rad, rpm) in vesselsim's
/// conventions: δ positive turns to **starboard** (the source's rudder has the opposite sign).
pub type TankerState = SVector<f64, 8>;
/// Input `[delta_c, n_c_rpm]`: rudder command (rad, positive to starboard), shaft command (rpm).
pub type TankerInput = SVector<f64, 2>;

const DEG: f64 = std::f64::consts::PI / 180.0;

crate::model_params! {
    /// Tanker parameters (spec §5, §6): main data, inertia and damping per unit mass, the
    /// hydrodynamic and shallow-water coefficients exactly as in the source, actuator limits.
    pub struct TankerParams {
        L: f64 = 304.8, "m", POSITIVE, "length L";
        T: f64 = 18.46, "m", POSITIVE, "draft T";
        depth: f64 = 100.0, "m", [18.5, f64::INFINITY], "water depth h (>= 18.5 m and above the draft; shallow-water effects below about 5 drafts)";
        t: f64 = 0.22, "-", ANY, "thrust deduction t";
        Tm: f64 = 50.0, "s", POSITIVE, "shaft time constant T_m";
        cun: f64 = 0.605, "-", ANY, "propeller inflow coefficient c_un of c = sqrt(cun u n + cnn n^2)";
        cnn: f64 = 38.2, "-", ANY, "propeller inflow coefficient c_nn";
        Tuu: f64 = -0.00695, "-", ANY, "propeller thrust coefficient T_uu (gT = Tuu u^2/L + Tun u n + L Tnn |n| n)";
        Tun: f64 = -0.00063, "-", ANY, "propeller thrust coefficient T_un";
        Tnn: f64 = 0.0000354, "-", ANY, "propeller thrust coefficient T_nn";
        m11: f64 = 1.050, "-", POSITIVE, "surge inertia 1 - Xudot (per unit mass)";
        m22: f64 = 2.020, "-", POSITIVE, "sway inertia 1 - Yvdot";
        m33: f64 = 0.1232, "-", POSITIVE, "yaw inertia kz^2 - Nrdot";
        d11: f64 = 2.020, "-", ANY, "1 + Xvr";
        d22: f64 = -0.752, "-", ANY, "Yur - 1";
        d33: f64 = -0.231, "-", ANY, "Nur - xG";
        Xuuz: f64 = -0.0061, "-", ANY, "hydrodynamic coefficient Xuuz (the source's per-unit-mass form; z: shallow-water factor)";
        YT: f64 = 0.04, "-", ANY, "hydrodynamic coefficient YT (the source's per-unit-mass form; z: shallow-water factor)";
        NT: f64 = -0.02, "-", ANY, "hydrodynamic coefficient NT (the source's per-unit-mass form; z: shallow-water factor)";
        Xuu: f64 = -0.0377, "-", ANY, "hydrodynamic coefficient Xuu (the source's per-unit-mass form; z: shallow-water factor)";
        Yvv: f64 = -2.400, "-", ANY, "hydrodynamic coefficient Yvv (the source's per-unit-mass form; z: shallow-water factor)";
        Nvr: f64 = -0.300, "-", ANY, "hydrodynamic coefficient Nvr (the source's per-unit-mass form; z: shallow-water factor)";
        Xvv: f64 = 0.3, "-", ANY, "hydrodynamic coefficient Xvv (the source's per-unit-mass form; z: shallow-water factor)";
        Yuv: f64 = -1.205, "-", ANY, "hydrodynamic coefficient Yuv (the source's per-unit-mass form; z: shallow-water factor)";
        Nuv: f64 = -0.451, "-", ANY, "hydrodynamic coefficient Nuv (the source's per-unit-mass form; z: shallow-water factor)";
        Xudotz: f64 = -0.05, "-", ANY, "hydrodynamic coefficient Xudotz (the source's per-unit-mass form; z: shallow-water factor)";
        Yvdotz: f64 = -0.387, "-", ANY, "hydrodynamic coefficient Yvdotz (the source's per-unit-mass form; z: shallow-water factor)";
        Nrdotz: f64 = -0.0045, "-", ANY, "hydrodynamic coefficient Nrdotz (the source's per-unit-mass form; z: shallow-water factor)";
        Yurz: f64 = 0.182, "-", ANY, "hydrodynamic coefficient Yurz (the source's per-unit-mass form; z: shallow-water factor)";
        Nurz: f64 = -0.047, "-", ANY, "hydrodynamic coefficient Nurz (the source's per-unit-mass form; z: shallow-water factor)";
        Xvrz: f64 = 0.387, "-", ANY, "hydrodynamic coefficient Xvrz (the source's per-unit-mass form; z: shallow-water factor)";
        Yvvz: f64 = -1.5, "-", ANY, "hydrodynamic coefficient Yvvz (the source's per-unit-mass form; z: shallow-water factor)";
        Nvrz: f64 = -0.120, "-", ANY, "hydrodynamic coefficient Nvrz (the source's per-unit-mass form; z: shallow-water factor)";
        Xccdd: f64 = -0.093, "-", ANY, "hydrodynamic coefficient Xccdd (the source's per-unit-mass form; z: shallow-water factor)";
        Nuvz: f64 = -0.241, "-", ANY, "hydrodynamic coefficient Nuvz (the source's per-unit-mass form; z: shallow-water factor)";
        Xccbd: f64 = 0.152, "-", ANY, "hydrodynamic coefficient Xccbd (the source's per-unit-mass form; z: shallow-water factor)";
        Yccd: f64 = 0.208, "-", ANY, "hydrodynamic coefficient Yccd (the source's per-unit-mass form; z: shallow-water factor)";
        Nccd: f64 = -0.098, "-", ANY, "hydrodynamic coefficient Nccd (the source's per-unit-mass form; z: shallow-water factor)";
        Xvvzz: f64 = 0.0125, "-", ANY, "hydrodynamic coefficient Xvvzz (the source's per-unit-mass form; z: shallow-water factor)";
        Yccbbd: f64 = -2.16, "-", ANY, "hydrodynamic coefficient Yccbbd (the source's per-unit-mass form; z: shallow-water factor)";
        Nccbbd: f64 = 0.688, "-", ANY, "hydrodynamic coefficient Nccbbd (the source's per-unit-mass form; z: shallow-water factor)";
        Yccbbdz: f64 = -0.191, "-", ANY, "hydrodynamic coefficient Yccbbdz (the source's per-unit-mass form; z: shallow-water factor)";
        Nccbbdz: f64 = 0.344, "-", ANY, "hydrodynamic coefficient Nccbbdz (the source's per-unit-mass form; z: shallow-water factor)";
        delta_max: f64 = 10.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (10 deg)";
        ddelta_max: f64 = 2.33 * DEG, "rad/s", POSITIVE, "rudder rate limit (2.33 deg/s)";
        n_max: f64 = 80.0, "rpm", POSITIVE, "shaft speed command limit";
        n_nominal: f64 = 80.0, "rpm", ANY, "nominal shaft speed: the nominal state and the command a new fleet holds";
    }
}

/// The tanker in water of depth h (a model parameter; h ≥ 18.5 m).
///
/// Forces per unit mass gX, gY, gLN of spec §4.7 with shallow-water factor z = T/(h − T), the
/// propeller gT = Tuu u²/L + Tun u n + L Tnn |n| n and c = √(cun u n + cnn n²) (n in rps);
/// depth-corrected inertia; rudder 10°, 2.33°/s; shaft 80 rpm, T_m = 50 s.
///
/// Conventions: the source's rudder turns the ship to port for a positive angle; vesselsim's
/// δ = −δ_source (state and command), so positive δ turns to starboard. Hydrodynamics use the
/// velocity relative to the current. Environmental forces `loads.tau` are not applied: the source
/// writes its forces per unit mass and states no mass to scale dimensional loads by (only
/// currents act on this model for now).
///
/// Domain (spec §8): u_r > 0; and c² = cun u n + cnn n² ≥ 0 — the source returns a complex
/// derivative for −cun u/cnn < n < 0. Every c term is multiplied by the actual rudder angle
/// (|c|c δ², |c|c β δ, |c|c δ, |c|c|β|β|δ|), so with the rudder exactly midships the source's
/// derivative is real and the state is inside the domain (a crash stop with the rudder amidships
/// runs, §12.7 of control.md); with δ ≠ 0 a state in that band is outside the domain and the
/// vessel is marked diverged with that reason. Inside a step c² is clamped at 0 so no NaN appears.
#[derive(Clone, Debug, PartialEq)]
pub struct Tanker {
    p: TankerParams,
    /// The coefficients, with z = T/(h − T) and Yuvz = −0.85 (1 − 0.8/z) for z ≥ 0.8, else 0
    /// (spec §4.3).
    c: TankerCoef<f64>,
}

impl Default for Tanker {
    fn default() -> Self {
        Tanker::build(TankerParams::default())
    }
}

impl Tanker {
    /// The default tanker in water of depth `depth` m; errors below 18.5 m (the depth must
    /// exceed the draft).
    pub fn new(depth: f64) -> Result<Self, String> {
        Tanker::from_params(&TankerParams { depth, ..TankerParams::default() }).map_err(|e| e.to_string())
    }

    fn build(p: TankerParams) -> Self {
        let z = p.T / (p.depth - p.T);
        let yuvz = if z >= 0.8 { -0.85 * (1.0 - 0.8 / z) } else { 0.0 };
        let (m11z, m22z, m33z) = (p.m11 - p.Xudotz * z, p.m22 - p.Yvdotz * z, p.m33 - p.Nrdotz * z);
        let c = TankerCoef {
            L: p.L,
            T: p.T,
            depth: p.depth,
            t: p.t,
            Tm: p.Tm,
            cun: p.cun,
            cnn: p.cnn,
            Tuu: p.Tuu,
            Tun: p.Tun,
            Tnn: p.Tnn,
            m11: p.m11,
            m22: p.m22,
            m33: p.m33,
            d11: p.d11,
            d22: p.d22,
            d33: p.d33,
            Xuuz: p.Xuuz,
            YT: p.YT,
            NT: p.NT,
            Xuu: p.Xuu,
            Yvv: p.Yvv,
            Nvr: p.Nvr,
            Xvv: p.Xvv,
            Yuv: p.Yuv,
            Nuv: p.Nuv,
            Xudotz: p.Xudotz,
            Yvdotz: p.Yvdotz,
            Nrdotz: p.Nrdotz,
            Yurz: p.Yurz,
            Nurz: p.Nurz,
            Xvrz: p.Xvrz,
            Yvvz: p.Yvvz,
            Nvrz: p.Nvrz,
            Xccdd: p.Xccdd,
            Nuvz: p.Nuvz,
            Xccbd: p.Xccbd,
            Yccd: p.Yccd,
            Nccd: p.Nccd,
            Xvvzz: p.Xvvzz,
            Yccbbd: p.Yccbbd,
            Nccbbd: p.Nccbbd,
            Yccbbdz: p.Yccbbdz,
            Nccbbdz: p.Nccbbdz,
            delta_max: p.delta_max,
            ddelta_max: p.ddelta_max,
            n_max: p.n_max,
            n_nominal: p.n_nominal,
            z,
            yuvz,
            m11z,
            m22z,
            m33z,
        };
        Tanker { p, c }
    }

    /// Water depth h (m).
    pub fn depth(&self) -> f64 {
        self.p.depth
    }

    /// The source function in its native conventions (δ positive to port): `x` =
    /// [u v r x y ψ δ n], `ui` = [δ_c, n_c] (rad, rpm). Returns (ẋ, U).
    pub fn native_derivative(&self, x: &[f64; 8], ui: [f64; 2]) -> ([f64; 8], f64) {
        let mut xp = TankerState::from(*x);
        xp[6] = -x[6];
        let d = self.derivative(0.0, &xp, &TankerInput::from([-ui[0], ui[1]]), &Loads::ZERO);
        let mut out = [0.0; 8];
        out.copy_from_slice(d.as_slice());
        out[6] = -out[6];
        (out, (x[0] * x[0] + x[1] * x[1]).sqrt())
    }
}

crate::lane_coefficients! {
    /// What the tanker's equations read: the parameters of [`TankerParams`], the shallow-water
    /// factor z = T/(h − T), Yuvz(z) and the depth-corrected inertia m11 − Xudotz z, m22 − Yvdotz z,
    /// m33 − Nrdotz z.
    pub struct TankerCoef {
        L,
        T,
        depth,
        t,
        Tm,
        cun,
        cnn,
        Tuu,
        Tun,
        Tnn,
        m11,
        m22,
        m33,
        d11,
        d22,
        d33,
        Xuuz,
        YT,
        NT,
        Xuu,
        Yvv,
        Nvr,
        Xvv,
        Yuv,
        Nuv,
        Xudotz,
        Yvdotz,
        Nrdotz,
        Yurz,
        Nurz,
        Xvrz,
        Yvvz,
        Nvrz,
        Xccdd,
        Nuvz,
        Xccbd,
        Yccd,
        Nccd,
        Xvvzz,
        Yccbbd,
        Nccbbd,
        Yccbbdz,
        Nccbbdz,
        delta_max,
        ddelta_max,
        n_max,
        n_nominal,
        z,
        yuvz,
        m11z,
        m22z,
        m33z,
    }
}

/// c² = cun u n + cnn n² (n in rps).
#[inline(always)]
fn c_squared<R: Real>(cun: R, cnn: R, u: R, n: R) -> R {
    cun * u * n + cnn * n * n
}

impl LaneForm<Tanker> for Tanker {
    const ACTIVE: bool = true;
    type Coef<R: Real> = TankerCoef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> TankerCoef<Lanes<I>> {
        let mut c = [&models[0].c; 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = &m.c;
        }
        TankerCoef::gather(isa, &c[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        p: &TankerCoef<R>,
        _t: f64,
        x: &RealVec<R, 8>,
        u_in: &RealVec<R, 2>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 8> {
        let l = p.L;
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
        let (u, v, r) = (x[0] - uc, x[1] - vc, x[2]);
        let delta = -x[6]; // source sign: positive to port
        let n = x[7] / 60.0;
        let z = p.z;

        let delta_c = ship_limit(-u_in[0], p.delta_max);
        let delta_dot = ship_limit(delta_c - delta, p.ddelta_max);
        let n_c = ship_limit(u_in[1] / 60.0, p.n_max / 60.0);
        let n_dot = (n_c - n) / p.Tm * 60.0;

        let beta = (v / u).atan();
        let g_t = l.lit(1.0) / l * p.Tuu * u * u + p.Tun * u * n + l * p.Tnn * n.abs() * n;
        let cp = c_squared(p.cun, p.cnn, u, n).max(zero).sqrt();
        let cc = cp.abs() * cp;

        let g_x = l.lit(1.0) / l
            * (p.Xuu * u * u
                + l * p.d11 * v * r
                + p.Xvv * v * v
                + p.Xccdd * cc * delta * delta
                + p.Xccbd * cc * beta * delta
                + l * g_t * (-p.t + 1.0)
                + p.Xuuz * u * u * z
                + l * p.Xvrz * v * r * z
                + p.Xvvzz * v * v * z * z);
        let g_y = l.lit(1.0) / l
            * (p.Yuv * u * v
                + p.Yvv * v.abs() * v
                + p.Yccd * cc * delta
                + l * p.d22 * u * r
                + p.Yccbbd * cc * beta.abs() * beta * delta.abs()
                + p.YT * g_t * l
                + l * p.Yurz * u * r * z
                + p.yuvz * u * v * z
                + p.Yvvz * v.abs() * v * z
                + p.Yccbbdz * cc * beta.abs() * beta * delta.abs() * z);
        let g_ln = p.Nuv * u * v
            + l * p.Nvr * v.abs() * r
            + p.Nccd * cc * delta
            + l * p.d33 * u * r
            + p.Nccbbd * cc * beta.abs() * beta * delta.abs()
            + l * p.NT * g_t
            + l * p.Nurz * u * r * z
            + p.Nuvz * u * v * z
            + l * p.Nvrz * v.abs() * r * z
            + p.Nccbbdz * cc * beta.abs() * beta * delta.abs() * z;

        let (m11z, m22z, m33z) = (p.m11z, p.m22z, p.m33z);
        RealVec([
            g_x / m11z + duc,
            g_y / m22z + dvc,
            g_ln / (l * l * m33z),
            cpsi * x[0] - spsi * x[1],
            spsi * x[0] + cpsi * x[1],
            r,
            -delta_dot,
            n_dot,
        ])
    }

    /// u_r > 0, and c² ≥ 0 unless the rudder is exactly midships (see [`Tanker`]).
    #[inline(always)]
    fn in_domain<R: Real>(p: &TankerCoef<R>, x: &RealVec<R, 8>, current_ned: &[R; 3]) -> R::Mask {
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, _] = surface_current_body(spsi, cpsi, current_ned);
        let u = x[0] - uc;
        let zero = u.lit(0.0);
        let complex = c_squared(p.cun, p.cnn, u, x[7] / 60.0).lt(zero) & !x[6].eq(zero);
        zero.lt(u) & !complex
    }
}

impl Vessel for Tanker {
    type Lanes = Self;

    type State = TankerState;
    type Input = TankerInput;

    type Params = TankerParams;

    fn from_params(p: &TankerParams) -> CoreResult<Self> {
        check_all(p)?;
        if p.depth <= p.T {
            return Err(CoreError::Parameter {
                key: "depth".into(),
                message: format!("value {} m: must be larger than the draft T = {} m", p.depth, p.T),
            });
        }
        Ok(Tanker::build(p.clone()))
    }

    fn params(&self) -> &TankerParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let (dmax, nmax) = (self.p.delta_max, self.p.n_max);
        VesselInfo::of(
            self,
            "tanker",
            "Esso Osaka 190 000 dwt tanker, 3-DOF with shaft speed and shallow water (Van Berlekom & Goddard 1972), L = 304.8 m, rudder 10 deg / 2.33 deg/s",
            vec![
                s("u", "m/s", "surge speed over ground (> 0)"),
                s("v", "m/s", "sway speed over ground"),
                s("r", "rad/s", "yaw rate"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("psi", "rad", "yaw angle"),
                s("delta", "rad", "actual rudder angle, positive to starboard"),
                s("n_rpm", "rpm", "actual shaft speed"),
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
                    description: "commanded shaft speed (limited to n_max)",
                    limits: Some([-nmax, nmax]),
                },
            ],
        )
        .with_rudder(0, Some(6))
        .with_shaft(1, Some(7))
        .with_ship(Some(self.p.L), Some(8.23))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &TankerState, u: &TankerInput, loads: &Loads) -> TankerState {
        let l = RealLoads::of(loads);
        TankerState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.c,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &TankerState) -> [f64; 6] {
        [x[3], x[4], 0.0, 0.0, 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &TankerState) -> [f64; 6] {
        [x[0], x[1], 0.0, 0.0, 0.0, x[2]]
    }

    /// 8.125 m/s at `n_nominal` = 80 rpm (the reference run's start).
    fn nominal_state(&self) -> TankerState {
        TankerState::from([8.125, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, self.p.n_nominal])
    }

    /// Rudder midships, shaft at `n_nominal`.
    fn nominal_input(&self) -> TankerInput {
        TankerInput::from([0.0, self.p.n_nominal])
    }

    #[inline]
    fn check_domain(&self, x: &TankerState, current_ned: &[f64; 3]) -> Result<(), String> {
        // the hydrodynamics use the surge speed through the water
        let (spsi, cpsi) = x[5].sin_cos();
        let [uc, _] = surface_current_body(spsi, cpsi, current_ned);
        let u = x[0] - uc;
        if u <= 0.0 {
            return Err(format!("surge speed through the water u_r = {u} m/s <= 0: the model requires u_r > 0"));
        }
        let p = &self.p;
        let n = x[7] / 60.0;
        if c_squared(p.cun, p.cnn, u, n) < 0.0 && x[6] != 0.0 {
            return Err(format!(
                "shaft speed n = {} rpm in (-cun u_r/cnn, 0) = ({:.3}, 0) rpm: propeller term c = sqrt(cun u n + cnn n^2) is complex",
                x[7],
                -p.cun * u / p.cnn * 60.0
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 8], ui: [f64; 3], e: [f64; 8]) {
        let t = Tanker::new(ui[2]).unwrap();
        let (d, _) = t.native_derivative(&x, [ui[0], ui[1]]);
        for i in 0..8 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12, "[{i}] {:e} vs {:e} (rel {err:e})", d[i], e[i]);
        }
    }

    #[test]
    fn spot_values() {
        check(
            [8.23, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 80.0],
            [0.0, 80.0, 200.0],
            [
                -0.0001426391351209512,
                0.00020830715244118437,
                -5.6907448757854442e-06,
                8.2300000000000004,
                0.0,
                0.0,
                0.0,
                0.0,
            ],
        );
        check(
            [7.0, 0.5, 0.002, 0.0, 0.0, 0.5, 0.05, 60.0],
            [0.3, 100.0, 25.0],
            [
                -0.0010415727892837958,
                -0.013106817140050346,
                -0.00046951944483903741,
                5.9033651639305074,
                3.7947700511746074,
                0.002,
                0.040666171571467881,
                0.39999999999999991,
            ],
        );
        check(
            [5.0, -0.3, -0.001, 0.0, 0.0, -2.0, -0.1, 70.0],
            [-0.05, 40.0, 50.0],
            [
                0.005114090415435933,
                0.0030726198406698913,
                0.00015214701628803303,
                -2.3535234107834166,
                -4.4216430831642661,
                -0.001,
                0.040666171571467881,
                -0.60000000000000009,
            ],
        );
        check(
            [8.0, 0.2, -0.001, 0.0, 0.0, 1.0, 0.01, -20.0],
            [0.02, -100.0, 30.0],
            [
                -0.0099221895604886274,
                -0.0025985409303297801,
                -4.6096605259484236e-05,
                4.1541242499835391,
                6.8398283396368003,
                -0.001,
                0.01,
                -1.2,
            ],
        );
    }

    #[test]
    fn positive_rudder_turns_to_starboard() {
        let t = Tanker::default();
        let mut x = t.nominal_state();
        x[6] = 0.05;
        let d = t.derivative(0.0, &x, &TankerInput::from([0.05, 80.0]), &Loads::ZERO);
        x[6] = 0.0;
        let d0 = t.derivative(0.0, &x, &TankerInput::from([0.0, 80.0]), &Loads::ZERO);
        assert!(d[2] > d0[2]);
    }

    #[test]
    fn domain_limits_are_named() {
        assert!(Tanker::new(18.0).unwrap_err().contains("depth: value 18 out of range >= 18.5"));
        let shallow = TankerParams { T: 20.0, ..TankerParams::default() };
        let e = Tanker::from_params(&TankerParams { depth: 19.0, ..shallow }).unwrap_err().to_string();
        assert!(e.contains("larger than the draft"), "{e}");
        let t = Tanker::default();
        let mut x = t.nominal_state();
        x[0] = 0.0;
        assert!(t.check_domain(&x, &[0.0; 3]).unwrap_err().contains("u_r > 0"));
        let mut x = t.nominal_state();
        x[7] = -5.0; // band at u = 8.125: (-7.72, 0) rpm
        assert!(t.check_domain(&x, &[0.0; 3]).is_ok(), "rudder midships: c does not enter the derivative");
        x[6] = 0.01;
        assert!(t.check_domain(&x, &[0.0; 3]).unwrap_err().contains("complex"));
        x[6] = 0.0;
        x[7] = -20.0;
        assert!(t.check_domain(&x, &[0.0; 3]).is_ok());
        // inside a step the radicand is clamped, so the derivative stays finite in the band
        let mut xb = t.nominal_state();
        xb[7] = -5.0;
        let d = t.derivative(0.0, &xb, &TankerInput::from([0.01, -5.0]), &Loads::ZERO);
        assert!(d.iter().all(|v| v.is_finite()));
    }
}
