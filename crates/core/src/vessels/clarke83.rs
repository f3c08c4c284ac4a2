//! Linear 3-DOF manoeuvring model from main dimensions by Clarke, Gedling & Hine (1983)
//! regressions (MSS `clarke83.m`; spec `clarke83.md`).

use crate::added_mass::surge_added_mass_soding;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Matrix3, SVector};

/// State `[u v r x y psi]` (m/s, m/s, rad/s, m, m, rad); u total surge speed over ground.
pub type Clarke83State = SVector<f64, 6>;
/// Input τ = `[X Y N]` (N, N, N·m) in body axes.
pub type Clarke83Input = SVector<f64, 3>;

crate::model_params! {
    /// Clarke (1983) hull parameters: main dimensions, CG, surge time constant, design speed.
    pub struct Clarke83Params {
        length: f64 = 100.0, "m", [1.0, 500.0], "length L";
        beam: f64 = 20.0, "m", [0.1, 100.0], "beam B";
        draft: f64 = 10.0, "m", [0.1, 50.0], "draft T";
        block_coefficient: f64 = 0.8, "-", [0.1, 1.0], "block coefficient C_b";
        r66: f64 = 27.0, "m", [0.1, 200.0], "yaw radius of gyration about the CG";
        xg: f64 = -3.0, "m", [-100.0, 100.0], "CG x from the body origin, positive forward";
        t_surge: Option<f64> = None, "s", [0.1, 1e5], "surge time constant (unset: L in seconds, the source's choice)";
        speed: f64 = 5.0, "m/s", [0.0, 30.0], "design speed U at which N(U) is evaluated";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density";
    }
}

impl Clarke83Params {
    /// The hull dimensions (with T_surge = L when `t_surge` is unset).
    pub fn hull(&self) -> HullDimensions {
        HullDimensions {
            length: self.length,
            beam: self.beam,
            draft: self.draft,
            block_coefficient: self.block_coefficient,
            r66: self.r66,
            xg: self.xg,
            t_surge: self.t_surge.unwrap_or(self.length),
        }
    }
}

/// Water density of the default hull (kg/m³).
const RHO: f64 = 1025.0;

/// Main dimensions and speed of a Clarke (1983) hull.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct HullDimensions {
    /// Length L (m).
    pub length: f64,
    /// Beam B (m).
    pub beam: f64,
    /// Draft T (m).
    pub draft: f64,
    /// Block coefficient C_b = ∇/(L B T).
    pub block_coefficient: f64,
    /// Yaw radius of gyration about the CG, R66 (m).
    pub r66: f64,
    /// x of the CG from the body origin, positive forward (m).
    pub xg: f64,
    /// Surge time constant (s); the source's default is L (in seconds).
    pub t_surge: f64,
}

impl HullDimensions {
    /// The spec's example hull: L 100, B 20, T 10, C_b 0.8, R66 27, x_g −3, T_surge = L.
    pub const EXAMPLE: HullDimensions = HullDimensions {
        length: 100.0,
        beam: 20.0,
        draft: 10.0,
        block_coefficient: 0.8,
        r66: 27.0,
        xg: -3.0,
        t_surge: 100.0,
    };
}

/// M (rigid body + added mass) and N (linear damping) at speed U (m/s) for `hull`
/// (spec §4; Fossen 2021 app. D): M ν̇ + N ν = τ. The speed guard Ũ = U + 0.001 is always
/// added, as in the source; the prime-to-dimensional products are evaluated in the source's order.
pub fn clarke83_matrices(u: f64, hull: &HullDimensions) -> (Matrix3<f64>, Matrix3<f64>) {
    clarke83_matrices_rho(u, hull, RHO)
}

/// [`clarke83_matrices`] in water of density `rho` (kg/m³).
pub fn clarke83_matrices_rho(u: f64, hull: &HullDimensions, rho: f64) -> (Matrix3<f64>, Matrix3<f64>) {
    let HullDimensions { length: l, beam: b, draft: t, block_coefficient: cb, r66, xg, t_surge } = *hull;
    let v = cb * l * b * t;
    let m = rho * v;
    let iz = m * r66 * r66 + m * xg * xg;
    let mrb = Matrix3::new(m, 0.0, 0.0, 0.0, m, m * xg, 0.0, m * xg, iz);
    let xudot = -surge_added_mass_soding(m, l, rho);
    let ut = u + 0.001;
    let xu_p = -((m - xudot) / t_surge) / (0.5 * rho * l * l * ut);
    let xudot_p = xudot / (0.5 * rho * l * l * l);
    let s = std::f64::consts::PI * (t / l) * (t / l);
    let yvdot = -s * (1.0 + 0.16 * cb * b / t - 5.1 * (b / l) * (b / l));
    let yrdot = -s * (0.67 * b / l - 0.0033 * (b / t) * (b / t));
    let nvdot = -s * (1.1 * b / l - 0.041 * b / t);
    let nrdot = -s * (1.0 / 12.0 + 0.017 * cb * b / t - 0.33 * b / l);
    let yv = -s * (1.0 + 0.4 * cb * b / t);
    let yr = -s * (-1.0 / 2.0 + 2.2 * b / l - 0.08 * b / t);
    let nv = -s * (1.0 / 2.0 + 2.4 * t / l);
    let nr = -s * (1.0 / 4.0 + 0.039 * b / t - 0.56 * b / l);
    let ma_p = Matrix3::new(-xudot_p, 0.0, 0.0, 0.0, -yvdot, -yrdot, 0.0, -nvdot, -nrdot);
    let n_p = Matrix3::new(-xu_p, 0.0, 0.0, 0.0, -yv, -yr, 0.0, -nv, -nr);
    let tt = [1.0, 1.0, 1.0 / l];
    let tinv = [1.0, 1.0, l];
    let (sm, sn) = (0.5 * rho * l * l * l, 0.5 * rho * l * l * ut);
    let mut ma = Matrix3::zeros();
    let mut n = Matrix3::zeros();
    for i in 0..3 {
        for j in 0..3 {
            ma[(i, j)] = sm * (tinv[i] * tinv[i]) * (tt[i] * ma_p[(i, j)] * tinv[j]);
            n[(i, j)] = sn * (tinv[i] * tinv[i]) * (tt[i] * n_p[(i, j)] * tinv[j]);
        }
    }
    (mrb + ma, n)
}

/// A Clarke (1983) hull as a vessel: M and N evaluated once at the design speed U and held
/// (as in the reference runs), M ν̇_r + N ν_r = τ + τ_env, η̇ = R(ψ) ν, with ν_r relative to the
/// current. No Coriolis terms (the 2021 source revision removed them).
#[derive(Clone, Debug, PartialEq)]
pub struct Clarke83 {
    p: Clarke83Params,
    m: Matrix3<f64>,
    n: Matrix3<f64>,
    minv: Matrix3<f64>,
}

impl Default for Clarke83 {
    fn default() -> Self {
        Self::new(HullDimensions::EXAMPLE, 5.0).unwrap_or_else(|e| unreachable!("the example hull is valid: {e}"))
    }
}

impl Clarke83 {
    /// The hull at design speed `speed` (m/s); errors for dimensions out of range or a singular M.
    pub fn new(hull: HullDimensions, speed: f64) -> Result<Self, String> {
        let p = Clarke83Params {
            length: hull.length,
            beam: hull.beam,
            draft: hull.draft,
            block_coefficient: hull.block_coefficient,
            r66: hull.r66,
            xg: hull.xg,
            t_surge: Some(hull.t_surge),
            speed,
            rho: RHO,
        };
        Clarke83::from_params(&p).map_err(|e| e.to_string())
    }

    /// (M, N).
    pub fn matrices(&self) -> (&Matrix3<f64>, &Matrix3<f64>) {
        (&self.m, &self.n)
    }

    #[inline(always)]
    fn coef(&self) -> Clarke83Coef<f64> {
        let (a, n) = (&self.minv, &self.n);
        Clarke83Coef {
            a00: a[(0, 0)],
            a01: a[(0, 1)],
            a02: a[(0, 2)],
            a10: a[(1, 0)],
            a11: a[(1, 1)],
            a12: a[(1, 2)],
            a20: a[(2, 0)],
            a21: a[(2, 1)],
            a22: a[(2, 2)],
            n00: n[(0, 0)],
            n01: n[(0, 1)],
            n02: n[(0, 2)],
            n10: n[(1, 0)],
            n11: n[(1, 1)],
            n12: n[(1, 2)],
            n20: n[(2, 0)],
            n21: n[(2, 1)],
            n22: n[(2, 2)],
        }
    }
}

crate::lane_coefficients! {
    /// What the equations read: M⁻¹ = [a_ij] and N = [n_ij] (row i, column j).
    pub struct Clarke83Coef { a00, a01, a02, a10, a11, a12, a20, a21, a22, n00, n01, n02, n10, n11, n12, n20, n21, n22 }
}

impl LaneForm<Clarke83> for Clarke83 {
    const ACTIVE: bool = true;
    type Coef<R: Real> = Clarke83Coef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> Clarke83Coef<Lanes<I>> {
        let mut c = [models[0].coef(); 8];
        for (ci, m) in c.iter_mut().zip(models) {
            *ci = m.coef();
        }
        let refs: [&Clarke83Coef<f64>; 8] = std::array::from_fn(|i| &c[i]);
        Clarke83Coef::gather(isa, &refs[..models.len().min(8)])
    }

    /// ν̇_r = M⁻¹(τ + τ_env − N ν_r), ν_r = ν − ν_c; ν̇ = ν̇_r + ν̇_c; η̇ = R(ψ) ν.
    #[inline(always)]
    fn derivative<R: Real>(
        c: &Clarke83Coef<R>,
        _t: f64,
        x: &RealVec<R, 6>,
        u: &RealVec<R, 3>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 6> {
        let (spsi, cpsi) = x[5].sin_cos();
        let (nu_r, tau, dc) = match loads {
            None => ([x[0], x[1], x[2]], [u[0], u[1], u[2]], None),
            Some(l) => {
                let [uc, vc] = surface_current_body(spsi, cpsi, &l.current_ned);
                let dc = surface_current_rate(x[2], [uc, vc]);
                ([x[0] - uc, x[1] - vc, x[2]], [u[0] + l.tau[0], u[1] + l.tau[1], u[2] + l.tau[5]], Some(dc))
            }
        };
        let [u_r, v_r, r] = nu_r;
        let f0 = tau[0] - (c.n00 * u_r + c.n01 * v_r + c.n02 * r);
        let f1 = tau[1] - (c.n10 * u_r + c.n11 * v_r + c.n12 * r);
        let f2 = tau[2] - (c.n20 * u_r + c.n21 * v_r + c.n22 * r);
        let mut du = c.a00 * f0 + c.a01 * f1 + c.a02 * f2;
        let mut dv = c.a10 * f0 + c.a11 * f1 + c.a12 * f2;
        let dr = c.a20 * f0 + c.a21 * f1 + c.a22 * f2;
        if let Some([duc, dvc]) = dc {
            du = du + duc;
            dv = dv + dvc;
        }
        RealVec([du, dv, dr, cpsi * x[0] - spsi * x[1], spsi * x[0] + cpsi * x[1], x[2]])
    }
}

impl Vessel for Clarke83 {
    type Lanes = Self;

    type State = Clarke83State;
    type Input = Clarke83Input;

    type Params = Clarke83Params;

    fn from_params(p: &Clarke83Params) -> CoreResult<Self> {
        check_all(p)?;
        let (m, n) = clarke83_matrices_rho(p.speed, &p.hull(), p.rho);
        let minv = m.try_inverse().ok_or_else(|| CoreError::Parameter {
            key: "length".into(),
            message: "mass matrix M is singular for these dimensions".into(),
        })?;
        Ok(Clarke83 { p: p.clone(), m, n, minv })
    }

    fn params(&self) -> &Clarke83Params {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo::of(
            self,
            "clarke83",
            "Linear 3-DOF manoeuvring model from main dimensions by Clarke, Gedling & Hine (1983) regressions",
            vec![
                s("u", "m/s", "surge speed over ground"),
                s("v", "m/s", "sway speed over ground"),
                s("r", "rad/s", "yaw rate"),
                s("x", "m", "north position"),
                s("y", "m", "east position"),
                s("psi", "rad", "yaw angle"),
            ],
            vec![s("tau_x", "N", "surge force X"), s("tau_y", "N", "sway force Y"), s("tau_n", "N*m", "yaw moment N")],
        )
        .with_ship(Some(self.p.length), Some(self.p.speed))
        .with_beam(self.p.beam)
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &Clarke83State, u: &Clarke83Input, loads: &Loads) -> Clarke83State {
        let l = RealLoads::of(loads);
        Clarke83State::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.coef(),
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &Clarke83State) -> [f64; 6] {
        [x[3], x[4], 0.0, 0.0, 0.0, x[5]]
    }

    #[inline]
    fn nu(&self, x: &Clarke83State) -> [f64; 6] {
        [x[0], x[1], 0.0, 0.0, 0.0, x[2]]
    }

    /// Straight ahead at the design speed.
    fn nominal_state(&self) -> Clarke83State {
        Clarke83State::from([self.p.speed, 0.0, 0.0, 0.0, 0.0, 0.0])
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    fn assert_mat(a: &Matrix3<f64>, e: [[f64; 3]; 3], what: &str) {
        for i in 0..3 {
            for j in 0..3 {
                let err = if e[i][j] == 0.0 { a[(i, j)].abs() } else { ((a[(i, j)] - e[i][j]) / e[i][j]).abs() };
                assert!(err < 1e-12, "{what}[{i},{j}] = {:e} vs {:e}", a[(i, j)], e[i][j]);
            }
        }
    }

    #[test]
    fn spot_values() {
        let (m, n) = clarke83_matrices(5.0, &HullDimensions::EXAMPLE);
        let m1 = [
            [19211604.743246078, 0.0, 0.0],
            [0.0, 33337896.791829374, 145296001.1837441],
            [0.0, 172989140.42513812, 19273361633.043106],
        ];
        assert_mat(&m, m1, "M1");
        assert_mat(
            &n,
            [
                [192116.04743246079, 0.0, 0.0],
                [0.0, 1320518.3635336449, -17714270.730329379],
                [0.0, 59584365.183835201, 1739219308.0687032],
            ],
            "N1",
        );
        let (m, n) = clarke83_matrices(0.0, &HullDimensions::EXAMPLE);
        assert_mat(&m, m1, "M2");
        assert_mat(
            &n,
            [
                [192116.04743246079, 0.0, 0.0],
                [0.0, 264.05086253422218, -3542.1457169224918],
                [0.0, 11914.490138739291, 347774.30675239017],
            ],
            "N2",
        );
        let hull = HullDimensions {
            length: 160.93,
            beam: 23.17,
            draft: 8.23,
            block_coefficient: 0.6,
            r66: 0.25 * 160.93,
            xg: -3.7,
            t_surge: 200.0,
        };
        let (m, n) = clarke83_matrices(7.7175, &hull);
        assert_mat(
            &m,
            [
                [20244818.51391834, 0.0, 0.0],
                [0.0, 39310913.71225711, 128744224.63963321],
                [0.0, 51463201.153941169, 60140717442.809334],
            ],
            "M3",
        );
        assert_mat(
            &n,
            [
                [101224.0925695917, 0.0, 0.0],
                [0.0, 1410476.7973839887, -55332768.911423564],
                [0.0, 84356338.201136887, 6085835617.9890785],
            ],
            "N3",
        );
    }

    #[test]
    fn bad_dimensions_are_errors() {
        let mut h = HullDimensions::EXAMPLE;
        h.draft = 0.0;
        assert!(Clarke83::new(h, 5.0).unwrap_err().contains("draft: value 0 out of range"));
        assert!(Clarke83::new(HullDimensions::EXAMPLE, -1.0).is_err());
    }
}
