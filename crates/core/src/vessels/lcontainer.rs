//! Linearised container ship: sway–yaw–roll at constant forward speed (Son & Nomoto 1982;
//! MSS `Lcontainer.m`; spec `Lcontainer.md`). L = 175 m.

use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{mat3_vec, rows3, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, SVector, Vector3};

/// State `[u v r x y psi p phi delta]` (m/s, m/s, rad/s, m, m, rad, rad/s, rad, rad); δ positive
/// turns to starboard.
pub type LcontainerState = SVector<f64, 9>;
/// Input `[delta_c]` (rad), positive to starboard.
pub type LcontainerInput = SVector<f64, 1>;

const DEG: f64 = std::f64::consts::PI / 180.0;

crate::model_params! {
    /// Linearised container-ship parameters (spec §3–5): the non-dimensional matrices of the
    /// sway–yaw–roll model, the length, service speed and rudder limits.
    pub struct LcontainerParams {
        L: f64 = 175.0, "m", POSITIVE, "length L";
        u0: f64 = 7.0, "m/s", [0.1, 15.0], "service speed U0 (nominal surge speed)";
        M: Matrix3<f64> = Matrix3::new(0.01497, 0.0003525, -0.0002205, 0.0003525, 0.000875, 0.0, -0.0002205, 0.0, 0.0000210), "-", ANY, "non-dimensional inertia M' of [v r p] (prime)";
        N: Matrix3<f64> = Matrix3::new(0.012035, 0.00522, 0.0, 0.0038436, 0.00243, -0.000213, -0.000314, 0.0000692, 0.0000075), "-", ANY, "non-dimensional damping N' (prime)";
        G: Matrix3<f64> = Matrix3::new(0.0, 0.0, 0.0000704, 0.0, 0.0, 0.0001468, 0.0, 0.0, 0.0004966), "-", ANY, "non-dimensional restoring G' of [y psi phi] (prime)";
        b: Vector3<f64> = Vector3::new(-0.002578, 0.00126, 0.0000855), "-", ANY, "non-dimensional rudder input b' (prime)";
        delta_max: f64 = 10.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (10 deg)";
        ddelta_max: f64 = 5.0 * DEG, "rad/s", POSITIVE, "rudder rate limit (5 deg/s)";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density converting environmental loads to prime forces (not in the source model)";
    }
}

/// The linearised container ship.
///
/// $$(TM'T^{-1})\dot\nu + \tfrac{U}{L}(TN'T^{-1})\nu + \tfrac{U^2}{L^2}(TG'T^{-1})\eta = \tfrac{U^2}{L}Tb'\delta$$
/// with ν = [v r p], η = [y ψ φ], T = diag(1, 1/L, 1/L), U = √(u² + v²) (spec §3–4); the source
/// forms the explicit inverse of TM'T⁻¹. Kinematics ẋ = u cos ψ − v sin ψ cos φ,
/// ẏ = u sin ψ + v cos ψ cos φ, ψ̇ = r cos φ, φ̇ = p; rudder 10° / 5°/s.
///
/// Choice: the forward speed is the state u (u̇ = 0 through the water), where the source holds the
/// parameter U0 and ignores x₁; the two agree when u = U0, which is the nominal state. With a
/// current, hydrodynamics use ν_r and u over ground follows u̇ = r v_c.
#[derive(Clone, Debug, PartialEq)]
pub struct Lcontainer {
    p: LcontainerParams,
    minv: Matrix3<f64>,
    n: Matrix3<f64>,
    g: Matrix3<f64>,
    b: Vector3<f64>,
}

impl Default for Lcontainer {
    fn default() -> Self {
        Self::new(7.0)
    }
}

impl Lcontainer {
    /// The model at service speed `u0` (m/s, > 0); panics only if the default M' were singular.
    pub fn new(u0: f64) -> Self {
        Lcontainer::build(LcontainerParams { u0, ..LcontainerParams::default() }).unwrap_or_else(|| unreachable!())
    }

    fn build(p: LcontainerParams) -> Option<Self> {
        let l = p.L;
        let t = Matrix3::from_diagonal(&Vector3::new(1.0, 1.0 / l, 1.0 / l));
        let tinv = Matrix3::from_diagonal(&Vector3::new(1.0, l, l));
        let mt = t * p.M * tinv;
        Some(Lcontainer { minv: mt.try_inverse()?, n: t * p.N * tinv, g: t * p.G * tinv, b: t * p.b, p })
    }

    /// Service speed U0 (m/s).
    pub fn u0(&self) -> f64 {
        self.p.u0
    }

    #[inline(always)]
    fn coef(&self) -> LcontainerCoef<f64> {
        LcontainerCoef {
            L: self.p.L,
            delta_max: self.p.delta_max,
            ddelta_max: self.p.ddelta_max,
            rho: self.p.rho,
            minv: rows3(&self.minv),
            n: rows3(&self.n),
            g: rows3(&self.g),
            b: [self.b[0], self.b[1], self.b[2]],
        }
    }
}

crate::lane_coefficients! {
    /// What the equations read: L (m), the rudder limits (rad, rad/s), ρ (kg/m³), and
    /// (TM'T⁻¹)⁻¹, TN'T⁻¹, TG'T⁻¹ (row by row) and Tb'.
    pub struct LcontainerCoef { L, delta_max, ddelta_max, rho; minv[9], n[9], g[9], b[3] }
}

impl LaneForm<Lcontainer> for Lcontainer {
    const ACTIVE: bool = true;
    type Coef<R: Real> = LcontainerCoef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> LcontainerCoef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&LcontainerCoef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        LcontainerCoef::gather(isa, &refs[..models.len().min(8)])
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &LcontainerCoef<R>,
        _t: f64,
        x: &RealVec<R, 9>,
        u: &RealVec<R, 1>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 9> {
        let l = c.L;
        let delta_c = ship_limit(u[0], c.delta_max);
        let delta_dot = ship_limit(delta_c - x[8], c.ddelta_max);
        let (spsi, cpsi) = x[5].sin_cos();
        let (_, cphi) = x[7].sin_cos();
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
        let ul = big_u / l;
        let nn = mat3_vec(&c.n, [vr, x[2], x[6]]);
        let gg = mat3_vec(&c.g, [x[4], x[5], x[7]]);
        let bu = big_u * big_u / l * x[8];
        let ul2 = ul * ul;
        let mut rhs = [
            c.b[0] * bu - nn[0] * ul - gg[0] * ul2,
            c.b[1] * bu - nn[1] * ul - gg[1] * ul2,
            c.b[2] * bu - nn[2] * ul - gg[2] * ul2,
        ];
        if let Some(ld) = loads {
            // environmental Y, N, K as prime forces Y/(½ρL²U²), N/(½ρL³U²), K/(½ρL³U²) in the rows
            // (U²/L) T of the equation: Y/(½ρL³), N/(½ρL⁵), K/(½ρL⁵), with ρ = `rho` (a choice:
            // the source takes no external forces)
            let q3 = c.rho * 0.5 * l * l * l;
            rhs[0] = rhs[0] + ld.tau[1] / q3;
            rhs[1] = rhs[1] + ld.tau[5] / (q3 * l * l);
            rhs[2] = rhs[2] + ld.tau[3] / (q3 * l * l);
        }
        let nu_dot = mat3_vec(&c.minv, rhs);
        RealVec([
            duc,
            nu_dot[0] + dvc,
            nu_dot[1],
            cpsi * x[0] - spsi * cphi * x[1],
            spsi * x[0] + cpsi * cphi * x[1],
            cphi * x[2],
            nu_dot[2],
            x[6],
            delta_dot,
        ])
    }
}

impl Vessel for Lcontainer {
    type Lanes = Self;

    type State = LcontainerState;
    type Input = LcontainerInput;

    type Params = LcontainerParams;

    fn from_params(p: &LcontainerParams) -> CoreResult<Self> {
        check_all(p)?;
        Lcontainer::build(p.clone()).ok_or_else(|| CoreError::Parameter {
            key: "M".into(),
            message: "the inertia matrix M' is singular".into(),
        })
    }

    fn params(&self) -> &LcontainerParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        let dmax = self.p.delta_max;
        VesselInfo::of(
            self,
            "container_linear",
            "Linearised container ship, sway-yaw-roll at constant speed (Son & Nomoto 1982), L = 175 m, rudder 10 deg / 5 deg/s",
            vec![
                s("u", "m/s", "surge speed over ground (constant through the water)"),
                s("v", "m/s", "sway speed over ground"),
                s("r", "rad/s", "yaw rate"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("psi", "rad", "yaw angle"),
                s("p", "rad/s", "roll rate"),
                s("phi", "rad", "roll angle"),
                s("delta", "rad", "actual rudder angle, positive to starboard"),
            ],
            vec![Signal {
                name: "delta_c",
                unit: "rad",
                description: "commanded rudder angle, positive to starboard (limited to delta_max, rate ddelta_max)",
                limits: Some([-dmax, dmax]),
            }],
        )
        .with_rudder(0, Some(8))
        .with_ship(Some(self.p.L), Some(self.p.u0))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &LcontainerState, u: &LcontainerInput, loads: &Loads) -> LcontainerState {
        let l = RealLoads::of(loads);
        LcontainerState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &LcontainerState) -> [f64; 6] {
        [x[3], x[4], 0.0, x[7], 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &LcontainerState) -> [f64; 6] {
        [x[0], x[1], 0.0, x[6], 0.0, x[2]]
    }

    fn nominal_state(&self) -> LcontainerState {
        let mut x = LcontainerState::zeros();
        x[0] = self.p.u0;
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn check(x: [f64; 9], ui: f64, u0: f64, e: [f64; 9]) {
        let m = Lcontainer::new(u0);
        let mut xs = LcontainerState::from(x);
        // the source ignores x1 and uses U0: the public model uses u, so set u = U0
        xs[0] = u0;
        let d = m.derivative(0.0, &xs, &LcontainerInput::from([ui]), &Loads::ZERO);
        for i in 0..9 {
            let err = if e[i] == 0.0 { d[i].abs() } else { ((d[i] - e[i]) / e[i]).abs() };
            assert!(err < 1e-12, "[{i}] {:e} vs {:e}", d[i], e[i]);
        }
    }

    #[test]
    fn spot_values() {
        check([0.0; 9], 0.0, 7.0, [0.0, 0.0, 0.0, 7.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        check(
            [0.0, 0.3, 0.005, 0.0, 0.0, 0.2, 0.01, 0.05, 0.1],
            0.3,
            7.0,
            [
                0.0,
                -0.032492951603000586,
                -0.00046778992823171152,
                6.800939731129473,
                1.6843378405124314,
                0.0049937513019748317,
                -0.0029686298683526242,
                0.01,
                0.074532925199432942,
            ],
        );
        check(
            [1.0, -0.2, -0.003, 10.0, 20.0, -0.5, -0.02, -0.03, -0.05],
            -0.02,
            5.0,
            [
                0.0,
                0.01360558733747314,
                0.00015649232585622942,
                4.2920708467934725,
                -2.572565228892024,
                -0.0029986501012469625,
                0.0012282287918156868,
                -0.02,
                0.030000000000000002,
            ],
        );
    }
}
