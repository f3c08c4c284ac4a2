//! Offshore supply vessel: linear 3-DOF low-speed (DP) model (Fossen, Sagatun & Sørensen 1996;
//! MSS `supply.m`; spec `supply.md`). L = 76.2 m, mass 6000 t, valid for U < 3 m/s.

use crate::current::{surface_current_body, surface_current_rate};
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{mat3_vec, rows3, LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, SVector};

/// Supply state `[x y psi u v r]` (m, m, rad, m/s, m/s, rad/s) — the source's order, positions first.
pub type SupplyState = SVector<f64, 6>;
/// Supply input τ = `[X Y N]` in body axes (N, N, N·m).
pub type SupplyInput = SVector<f64, 3>;

crate::model_params! {
    /// Supply-vessel parameters (spec §3): the length, mass and the non-dimensional "bis"
    /// matrices M'' and D''.
    pub struct SupplyParams {
        L: f64 = 76.2, "m", POSITIVE, "length L";
        m: f64 = 6000e3, "kg", POSITIVE, "mass m";
        g: f64 = 9.81, "m/s^2", POSITIVE, "acceleration of gravity (bis-system scaling)";
        Mbis: Matrix3<f64> = Matrix3::new(1.1274, 0.0, 0.0, 0.0, 1.8902, -0.0744, 0.0, -0.0744, 0.1278), "-", ANY, "non-dimensional inertia M'' (bis system, [surge sway yaw])";
        Dbis: Matrix3<f64> = Matrix3::new(0.0358, 0.0, 0.0, 0.0, 0.1183, -0.0124, 0.0, -0.0041, 0.0308), "-", ANY, "non-dimensional damping D'' (bis system)";
    }
}

/// Length (m) of the default supply vessel.
pub const SUPPLY_LENGTH: f64 = 76.2;
/// Mass (kg) of the default supply vessel.
pub const SUPPLY_MASS: f64 = 6000e3;

/// The supply vessel, with its dimensional M and D from the "bis" system (spec §3):
/// M = m T⁻² (T M'' T⁻¹), D = m T⁻² (√(g/L) T D'' T⁻¹), T = diag(1, 1, 1/L).
///
/// $$\dot\eta = R(\psi)\nu,\qquad \dot\nu_r = M^{-1}(\tau + \tau_{env} - D\nu_r)$$
/// with ν_r = ν − ν_c and ν̇ = ν̇_r + ν̇_c for a current constant in NED. Like the source, the
/// explicit inverse M⁻¹ is formed and ν̇ = (−M⁻¹D) ν_r + M⁻¹ τ. No Coriolis or nonlinear terms.
#[derive(Clone, Debug, PartialEq)]
pub struct Supply {
    p: SupplyParams,
    m: Matrix3<f64>,
    d: Matrix3<f64>,
    minv: Matrix3<f64>,
    minus_minv_d: Matrix3<f64>,
}

impl Default for Supply {
    fn default() -> Self {
        Self::new()
    }
}

impl Supply {
    /// The model with the source's coefficients.
    pub fn new() -> Self {
        Supply::build(SupplyParams::default()).unwrap_or_else(|| unreachable!("the source's M is positive definite"))
    }

    fn build(p: SupplyParams) -> Option<Self> {
        let l = p.L;
        let g = p.g;
        let mass = p.m;
        let (m2, d2) = (p.Mbis, p.Dbis);
        let t = [1.0, 1.0, 1.0 / l];
        let tinv = [1.0, 1.0, l];
        let sg = (g / l).sqrt();
        let mut m = Matrix3::zeros();
        let mut d = Matrix3::zeros();
        for i in 0..3 {
            for j in 0..3 {
                m[(i, j)] = mass * (tinv[i] * tinv[i]) * (t[i] * m2[(i, j)] * tinv[j]);
                d[(i, j)] = mass * (tinv[i] * tinv[i]) * (sg * t[i] * d2[(i, j)] * tinv[j]);
            }
        }
        let minv = m.try_inverse()?;
        Some(Supply { p, m, d, minus_minv_d: -(minv * d), minv })
    }

    /// Mass matrix M (kg, kg·m, kg·m²).
    pub fn mass_matrix(&self) -> &Matrix3<f64> {
        &self.m
    }

    /// Linear damping matrix D.
    pub fn damping_matrix(&self) -> &Matrix3<f64> {
        &self.d
    }
}

crate::lane_coefficients! {
    /// What the equations read: −M⁻¹D and M⁻¹, row by row.
    pub struct SupplyCoef { ; a[9], minv[9] }
}

impl Supply {
    #[inline(always)]
    fn coef(&self) -> SupplyCoef<f64> {
        SupplyCoef { a: rows3(&self.minus_minv_d), minv: rows3(&self.minv) }
    }
}

impl LaneForm<Supply> for Supply {
    const ACTIVE: bool = true;
    type Coef<R: Real> = SupplyCoef<R>;

    /// ψ = x[2], u = x[3], v = x[4].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[2], x[3], x[4]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> SupplyCoef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&SupplyCoef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        SupplyCoef::gather(isa, &refs[..models.len().min(8)])
    }

    /// ν̇ = −M⁻¹D ν_r + M⁻¹(τ + τ_env) (+ ν̇_c), η̇ = R(ψ) ν.
    #[inline(always)]
    fn derivative<R: Real>(
        c: &SupplyCoef<R>,
        _t: f64,
        x: &RealVec<R, 6>,
        u: &RealVec<R, 3>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 6> {
        let (spsi, cpsi) = x[2].sin_cos();
        let zero = x[0].lit(0.0);
        let (nu_r, tau, duc, dvc) = match loads {
            None => ([x[3], x[4], x[5]], [u[0], u[1], u[2]], zero, zero),
            Some(l) => {
                let [uc, vc] = surface_current_body(spsi, cpsi, &l.current_ned);
                let [duc, dvc] = surface_current_rate(x[5], [uc, vc]);
                ([x[3] - uc, x[4] - vc, x[5]], [u[0] + l.tau[0], u[1] + l.tau[1], u[2] + l.tau[5]], duc, dvc)
            }
        };
        let (ad, bt) = (mat3_vec(&c.a, nu_r), mat3_vec(&c.minv, tau));
        RealVec([
            cpsi * x[3] - spsi * x[4],
            spsi * x[3] + cpsi * x[4],
            x[5],
            ad[0] + bt[0] + duc,
            ad[1] + bt[1] + dvc,
            ad[2] + bt[2],
        ])
    }
}

impl Vessel for Supply {
    type Lanes = Self;

    type State = SupplyState;
    type Input = SupplyInput;

    type Params = SupplyParams;

    fn from_params(p: &SupplyParams) -> CoreResult<Self> {
        check_all(p)?;
        Supply::build(p.clone())
            .ok_or_else(|| CoreError::Parameter { key: "Mbis".into(), message: "the mass matrix M is singular".into() })
    }

    fn params(&self) -> &SupplyParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo::of(
            self,
            "supply",
            "Offshore supply vessel, linear 3-DOF DP model (Fossen, Sagatun & Sørensen 1996), L = 76.2 m, 6000 t, U < 3 m/s",
            vec![
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("psi", "rad", "yaw angle"),
                s("u", "m/s", "surge speed over ground"),
                s("v", "m/s", "sway speed over ground"),
                s("r", "rad/s", "yaw rate"),
            ],
            vec![s("tau_x", "N", "surge force X"), s("tau_y", "N", "sway force Y"), s("tau_n", "N*m", "yaw moment N")],
        )
        .with_ship(Some(self.p.L), Some(0.0))
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &SupplyState, u: &SupplyInput, loads: &Loads) -> SupplyState {
        let l = RealLoads::of(loads);
        SupplyState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &SupplyState) -> [f64; 6] {
        [x[0], x[1], 0.0, 0.0, 0.0, x[2]]
    }

    #[inline]
    fn nu(&self, x: &SupplyState) -> [f64; 6] {
        [x[3], x[4], 0.0, 0.0, 0.0, x[5]]
    }

    fn nominal_state(&self) -> SupplyState {
        SupplyState::zeros()
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_support::rel_err as rel;

    #[test]
    fn matrices_match_the_spec() {
        let s = Supply::new();
        let m = [[6764400.0, 0.0, 0.0], [0.0, 11341200.0, -34015680.0], [0.0, -34015679.999999993, 4452378192.0]];
        let d = [
            [77071.053422089361, 0.0, 0.0],
            [0.0, 254678.92792830087, -2034159.1328900501],
            [0.0, -672584.87458461348, 385007267.62319618],
        ];
        for i in 0..3 {
            for j in 0..3 {
                assert!(rel(s.m[(i, j)], m[i][j]) < 1e-15, "M{i}{j}");
                assert!(rel(s.d[(i, j)], d[i][j]) < 1e-14, "D{i}{j}");
            }
        }
    }

    #[test]
    fn spot_values() {
        let s = Supply::new();
        let d = s.derivative(0.0, &SupplyState::zeros(), &SupplyInput::new(1e5, 0.0, 0.0), &Loads::ZERO);
        let e = [0.0, 0.0, 0.0, 0.014783277156880138, 0.0, 0.0];
        for i in 0..6 {
            assert!(rel(d[i], e[i]) < 1e-12, "spot 1 [{i}] {} vs {}", d[i], e[i]);
        }
        let x = SupplyState::from([10.0, -5.0, 0.5, 1.0, 0.5, 0.01]);
        let d = s.derivative(0.0, &x, &SupplyInput::new(2e5, -1e5, 5e6), &Loads::ZERO);
        let e = [
            0.63786979258827126,
            0.91821681954938938,
            0.01,
            0.018172926878645652,
            -0.017655229466668435,
            0.00019891956320937355,
        ];
        for i in 0..6 {
            assert!(rel(d[i], e[i]) < 1e-12, "spot 2 [{i}] {} vs {}", d[i], e[i]);
        }
    }
}
