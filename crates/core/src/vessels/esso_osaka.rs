//! Esso Osaka 280 000 dwt tanker: the 3-DOF nonlinear manoeuvring model Abkowitz (1980)
//! identified from full-scale trials (MSS `EssoOsaka.m`, 2018; spec `abkowitz_esso_osaka.md`),
//! L = 325 m. Transcribed term by term in the source's dimensional form (spec §4); the same
//! ship in the general coefficient-set form is [`super::Abkowitz`].

use super::abkowitz::{
    abkowitz_inputs, abkowitz_states, check_identified_range, check_rudder_area, effective_rudder_angle,
    in_identified_range, limit_ahead, pose, propeller_race, rudder_inflow, AbkowitzInput, AbkowitzState, KNOT,
};
use crate::angle::ship_limit;
use crate::current::{surface_current_body, surface_current_rate};
use crate::error::CoreResult;
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, NON_NEGATIVE, POSITIVE};
use crate::vessel::{Loads, StateVector, Vessel, VesselInfo};

const DEG: f64 = std::f64::consts::PI / 180.0;

crate::model_params! {
    /// Esso Osaka parameters (spec §5), the literals exactly as the source writes them; the
    /// prime coefficients are nondimensional (prime system I), the inertia sums as identified.
    pub struct EssoOsakaParams {
        L: f64 = 325.00, "m", POSITIVE, "length between perpendiculars Lpp";
        B: f64 = 53.00, "m", POSITIVE, "beam B";
        T: f64 = 21.73, "m", POSITIVE, "draft T";
        Cb: f64 = 0.831, "-", POSITIVE, "block coefficient (wetted surface S = L (1.7 T + B Cb), Denny-Mumford)";
        Ar: f64 = 119.817, "m^2", POSITIVE, "rudder area (larger than the propeller disk area)";
        xg: f64 = 10.30, "m", ANY, "LCG forward of midship (xg' = xg/L)";
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "water density";
        w: f64 = 0.2, "-", [0.0, 0.99], "wake fraction (the source: 'typical value')";
        d: f64 = 9.10, "m", POSITIVE, "propeller diameter";
        KT: f64 = 0.59, "-", NON_NEGATIVE, "propeller thrust coefficient (the source: 'estimated')";
        k: f64 = 0.95, "-", NON_NEGATIVE, "race factor of the rudder inflow (the source: 'estimated')";
        Umax: f64 = 16.0 * KNOT, "m/s", POSITIVE, "top speed (16 kn): scales -m (u/Umax) in Y and N; the identified range is u <= Umax";
        u0: f64 = 8.0 * KNOT, "m/s", POSITIVE, "approach speed (8 kn) of c0 = c(u0, n0)";
        n0: f64 = 0.68, "rev/s", NON_NEGATIVE, "approach shaft speed of c0 (the trials' constant np)";
        coef1: f64 = 0.0352, "-", POSITIVE, "(m - Yvdot)'";
        coef2: f64 = 0.00222, "-", POSITIVE, "(Iz - Nrdot)'";
        coef3: f64 = 0.0266, "-", ANY, "(Xvr + m)'";
        coef4: f64 = 0.0188, "-", POSITIVE, "(m - Xudot)'";
        m: f64 = 0.0181, "-", NON_NEGATIVE, "nondimensional mass m'";
        Yrdot: f64 = 0.00, "-", ANY, "Yrdot'";
        Nvdot: f64 = 0.00, "-", ANY, "Nvdot'";
        rend1: f64 = -0.962e-5, "-", ANY, "propulsion/resistance polynomial: rend1 h L^2 u^2";
        rend2: f64 = -0.446e-5, "-", ANY, "rend2 h L^3 n u";
        rend3: f64 = 0.0309e-5, "-", ANY, "rend3 h L^4 n^2";
        Xvv: f64 = -0.006, "-", ANY, "Xvv'";
        Xrr: f64 = 0.00515, "-", ANY, "Xrr'";
        Xee: f64 = -0.00224, "-", ANY, "Xee' (c^2 e^2)";
        Xvvrr: f64 = -0.00715, "-", ANY, "Xvvrr'";
        Y0: f64 = 1.90e-6, "-", ANY, "Y0' (propeller sway force, (uAinf/2)^2)";
        Yv: f64 = -0.0261, "-", ANY, "Yv'";
        Yr: f64 = 0.00365, "-", ANY, "Yr'";
        Yd: f64 = 0.00508, "-", ANY, "Yd' (c^2 delta, and the (c - c0) terms)";
        Yrrv: f64 = -0.0450, "-", ANY, "Yrrv'";
        Yeee: f64 = -0.00185, "-", ANY, "Yeee' (c^2 e^3)";
        N0: f64 = -0.00028, "-", ANY, "N0' (propeller yaw moment, (uAinf/2)^2)";
        Nv: f64 = -0.0105, "-", ANY, "Nv'";
        Nr: f64 = -0.00480, "-", ANY, "Nr'";
        Nd: f64 = -0.00283, "-", ANY, "Nd' (c^2 delta, and the (c - c0) terms)";
        Nrrv: f64 = 0.00611, "-", ANY, "Nrrv'";
        Neee: f64 = 0.00116, "-", ANY, "Neee' (c^2 e^3)";
        CR: f64 = 0.00226, "-", ANY, "resistance coefficient including the windmilling propeller (the source marks it uncertain)";
        delta_max: f64 = 35.0 * DEG, "rad", [1e-3, std::f64::consts::FRAC_PI_2], "rudder angle limit (the identified range, 35 deg; the source has none)";
        n_max: f64 = 1.288, "rev/s", POSITIVE, "shaft speed limit: the 16 kn shaft speed 1.28828 rev/s rounded down, so a ship at n_max stays inside u <= Umax (the source has none)";
        n_nominal: f64 = 0.68, "rev/s", NON_NEGATIVE, "nominal shaft speed (the trials' np): the nominal input a new fleet holds";
    }
}

crate::lane_coefficients! {
    /// What the Esso Osaka's equations read: the parameters with h = ρ/2 folded into
    /// h L^k, A_p = π (d/2)², S = L (1.7 T + B Cb), xg′ = xg/L, c0 = c(u0, n0), the dimensional
    /// inertia M11, M22, M23, M32, M33 and the determinant f4 = M22 M33 − M32 M23 (spec §4 step 6).
    pub struct EssoCoef {
        L, hl2, hl3, hl4, hl5, hS, w, KT, d, k, Ap, Ar, c0, Umax, mxg, m,
        rend1, rend2, rend3, CR, Xvv, Xrr, Xee, Xvvrr, coef3,
        Y0, Yv, Yr, Yd, Yrrv, Yeee, N0, Nv, Nr, Nd, Nrrv, Neee,
        M11, M23, M32, M22, M33, f4, delta_max, n_max,
    }
}

/// The Esso Osaka (Abkowitz 1980), spec §4 in evaluation order: U = √(u² + v²), the race
/// u_A∞ ([`propeller_race`]), the rudder inflow c ([`rudder_inflow`]) and c0 = c(8 kn, 0.68 rps)
/// (a constant), the effective rudder angle e = δ v/c + rL/(2c) (as written: a product),
///
/// ```text
/// f1 = rend1 h L^2 u^2 + rend2 h L^3 n u + rend3 h L^4 n^2 - CR h S u^2 + Xvv h L^2 v^2
///      + Xee h L^2 c^2 e^2 + (Xrr + m xg) h L^4 r^2 + coef3 h L^3 v r + Xvvrr h L^4 v^2 r^2/U^2
/// f2 = Y0 h L^2 (uAinf/2)^2 + Yv h L^2 U v + Yd (c - c0) h L^2 v + (Yr - m u/Umax) h L^3 U r
///      - (Yd/2)(c - c0) h L^3 r + Yd h L^2 c^2 delta + Yrrv h L^4 r^2 v/U + Yeee h L^2 c^2 e^3
/// f3 = N0 h L^3 (uAinf/2)^2 + Nv h L^3 U v - Nd (c - c0) h L^3 v + (Nr - m xg u/Umax) h L^4 U r
///      + (Nd/2)(c - c0) h L^4 r + Nd h L^3 c^2 delta + Nrrv h L^5 r^2 v/U + Neee h L^3 c^2 e^3
/// ```
///
/// u̇ = f1/M11, v̇ = (M33 f2 − M23 f3)/f4, ṙ = (M22 f3 − M32 f2)/f4, plus the kinematics.
/// Environmental loads τ_X, τ_Y, τ_N add to f1, f2, f3 (a vesselsim choice: the forces are
/// dimensional); the hydrodynamics use the velocity relative to the current (spec §4).
///
/// Conventions: the source's rudder turns the ship to port for a positive angle; vesselsim's δ =
/// −δ_source, so a positive input turns it to starboard. The rudder and shaft act directly (no
/// servo), saturated at ±35° (the identified range) and [0, 1.288] rev/s (spec choices: the source
/// has no limits). Not mirror-symmetric (Y0, N0 and the δ·v product): port and starboard turns
/// differ. Domain: 0 < u_r ≤ U_max (spec §6).
#[derive(Clone, Debug, PartialEq)]
pub struct EssoOsaka {
    p: EssoOsakaParams,
    c: EssoCoef<f64>,
}

impl Default for EssoOsaka {
    fn default() -> Self {
        EssoOsaka::build(EssoOsakaParams::default())
    }
}

impl EssoOsaka {
    fn build(p: EssoOsakaParams) -> Self {
        let h = p.rho / 2.0;
        let l = p.L;
        let ap = std::f64::consts::PI * (p.d / 2.0) * (p.d / 2.0);
        let ua0 = propeller_race(p.w, p.KT, p.d, p.u0, p.n0);
        let c0 = rudder_inflow(p.w, p.k, ap, p.Ar, p.u0, ua0);
        let xg = p.xg / l;
        let (hl3, hl4, hl5) = (h * l.powi(3), h * l.powi(4), h * l.powi(5));
        let (m22, m33) = (p.coef1 * hl3, p.coef2 * hl5);
        let (m23, m32) = ((p.m * xg - p.Yrdot) * hl4, (p.m * xg - p.Nvdot) * hl4);
        let c = EssoCoef {
            L: l,
            hl2: h * l * l,
            hl3,
            hl4,
            hl5,
            hS: h * l * (1.7 * p.T + p.B * p.Cb),
            w: p.w,
            KT: p.KT,
            d: p.d,
            k: p.k,
            Ap: ap,
            Ar: p.Ar,
            c0,
            Umax: p.Umax,
            mxg: p.m * xg,
            m: p.m,
            rend1: p.rend1,
            rend2: p.rend2,
            rend3: p.rend3,
            CR: p.CR,
            Xvv: p.Xvv,
            Xrr: p.Xrr,
            Xee: p.Xee,
            Xvvrr: p.Xvvrr,
            coef3: p.coef3,
            Y0: p.Y0,
            Yv: p.Yv,
            Yr: p.Yr,
            Yd: p.Yd,
            Yrrv: p.Yrrv,
            Yeee: p.Yeee,
            N0: p.N0,
            Nv: p.Nv,
            Nr: p.Nr,
            Nd: p.Nd,
            Nrrv: p.Nrrv,
            Neee: p.Neee,
            M11: p.coef4 * hl3,
            M23: m23,
            M32: m32,
            M22: m22,
            M33: m33,
            f4: m22 * m33 - m32 * m23,
            delta_max: p.delta_max,
            n_max: p.n_max,
        };
        EssoOsaka { p, c }
    }

    /// c0 = c(u0, n0) (m/s): 4.88934363968406 for the source's data.
    pub fn c0(&self) -> f64 {
        self.c.c0
    }

    /// The source's right-hand side in its native conventions (δ positive to port): `x` =
    /// [u v r x y ψ], `delta` (rad), `n` (rev/s). Returns (ẋ, U, u_A∞, c, e, [f1, f2, f3]).
    pub fn native(&self, x: &[f64; 6], delta: f64, n: f64) -> ([f64; 6], [f64; 4], [f64; 3]) {
        let (d, aux, f) = esso_rhs(&self.c, x, -delta, n, None);
        (d.0, aux, f)
    }
}

/// The right-hand side with the inspection values: (ẋ, [U, u_A∞, c, e], [f1, f2, f3]), for the
/// public rudder `delta` (positive to starboard) and shaft `n` (rev/s), limited.
#[inline(always)]
fn esso_rhs<R: Real>(
    p: &EssoCoef<R>,
    x: &[R; 6],
    delta_in: R,
    n_in: R,
    loads: Option<&RealLoads<R>>,
) -> (RealVec<R, 6>, [R; 4], [R; 3]) {
    let (spsi, cpsi) = x[5].sin_cos();
    let zero = x[0].lit(0.0);
    let (uc, vc, duc, dvc, tau) = match loads {
        None => (zero, zero, zero, zero, [zero; 6]),
        Some(ld) => {
            let [uc, vc] = surface_current_body(spsi, cpsi, &ld.current_ned);
            let [duc, dvc] = surface_current_rate(x[2], [uc, vc]);
            (uc, vc, duc, dvc, ld.tau)
        }
    };
    let (u, v, r) = (x[0] - uc, x[1] - vc, x[2]);
    let delta = -ship_limit(delta_in, p.delta_max); // the source's sign: positive to port
    let n = limit_ahead(n_in, p.n_max);

    let big_u = (u * u + v * v).sqrt();
    let ua = propeller_race(p.w, p.KT, p.d, u, n);
    let c = rudder_inflow(p.w, p.k, p.Ap, p.Ar, u, ua);
    let e = effective_rudder_angle(delta, v, r, c, p.L);
    let (ua2, cc, dc) = (ua * 0.5 * (ua * 0.5), c * c, c - p.c0);
    let s = u / p.Umax;

    let f1 = p.rend1 * p.hl2 * u * u + p.rend2 * p.hl3 * n * u + p.rend3 * p.hl4 * n * n - p.CR * p.hS * u * u
        + p.Xvv * p.hl2 * v * v
        + p.Xee * p.hl2 * cc * e * e
        + (p.Xrr + p.mxg) * p.hl4 * r * r
        + p.coef3 * p.hl3 * v * r
        + p.Xvvrr * p.hl4 * (big_u.lit(1.0) / (big_u * big_u)) * v * v * r * r
        + tau[0];
    let f2 =
        p.Y0 * p.hl2 * ua2 + p.Yv * p.hl2 * big_u * v + p.Yd * dc * p.hl2 * v + (p.Yr - p.m * s) * p.hl3 * big_u * r
            - p.Yd * 0.5 * dc * p.hl3 * r
            + p.Yd * p.hl2 * cc * delta
            + p.Yrrv * p.hl4 * (big_u.lit(1.0) / big_u) * r * r * v
            + p.Yeee * p.hl2 * cc * e * e * e
            + tau[1];
    let f3 = p.N0 * p.hl3 * ua2 + p.Nv * p.hl3 * big_u * v - p.Nd * dc * p.hl3 * v
        + (p.Nr - p.mxg * s) * p.hl4 * big_u * r
        + p.Nd * 0.5 * dc * p.hl4 * r
        + p.Nd * p.hl3 * cc * delta
        + p.Nrrv * p.hl5 * (big_u.lit(1.0) / big_u) * r * r * v
        + p.Neee * p.hl3 * cc * e * e * e
        + tau[5];

    let d = RealVec([
        f1 / p.M11 + duc,
        (p.M33 * f2 - p.M23 * f3) / p.f4 + dvc,
        (p.M22 * f3 - p.M32 * f2) / p.f4,
        cpsi * x[0] - spsi * x[1],
        spsi * x[0] + cpsi * x[1],
        r,
    ]);
    (d, [big_u, ua, c, e], [f1, f2, f3])
}

impl LaneForm<EssoOsaka> for EssoOsaka {
    const ACTIVE: bool = true;
    type Coef<R: Real> = EssoCoef<R>;

    /// ψ = x[5], u = x[0], v = x[1].
    #[inline(always)]
    fn heading_and_velocity<R: Real>(x: &crate::lane_form::StateOf<Self, R>) -> Option<[R; 3]> {
        Some([x[5], x[0], x[1]])
    }

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> EssoCoef<Lanes<I>> {
        EssoCoef::gather_of(isa, models, |m| &m.c)
    }

    #[inline(always)]
    fn derivative<R: Real>(
        p: &EssoCoef<R>,
        _t: f64,
        x: &RealVec<R, 6>,
        u: &RealVec<R, 2>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 6> {
        esso_rhs(p, &x.0, u[0], u[1], loads).0
    }

    /// 0 < u_r ≤ U_max.
    #[inline(always)]
    fn in_domain<R: Real>(p: &EssoCoef<R>, x: &RealVec<R, 6>, current_ned: &[R; 3]) -> R::Mask {
        in_identified_range(p.Umax, x, current_ned)
    }
}

impl Vessel for EssoOsaka {
    type Lanes = Self;
    type State = AbkowitzState;
    type Input = AbkowitzInput;
    type Params = EssoOsakaParams;

    fn from_params(p: &EssoOsakaParams) -> CoreResult<Self> {
        check_all(p)?;
        check_rudder_area(p.Ar, p.d)?;
        Ok(EssoOsaka::build(p.clone()))
    }

    fn params(&self) -> &EssoOsakaParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        VesselInfo::of(
            self,
            "esso_osaka",
            "Esso Osaka 280 000 dwt tanker, Abkowitz (1980) model identified from full-scale trials, L = 325 m; rudder (35 deg) and shaft (rev/s) applied directly",
            abkowitz_states(),
            abkowitz_inputs(self.p.delta_max, self.p.n_max),
        )
        .with_rudder(0, None)
        .with_shaft(1, None)
        .with_ship(Some(self.p.L), Some(self.p.u0))
        .with_beam(self.p.B)
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &AbkowitzState, u: &AbkowitzInput, loads: &Loads) -> AbkowitzState {
        let l = RealLoads::of(loads);
        AbkowitzState::from_real(&<Self as LaneForm<Self>>::derivative(
            &self.c,
            t,
            &x.to_real(),
            &u.to_real(),
            l.as_ref(),
        ))
    }

    #[inline]
    fn eta(&self, x: &AbkowitzState) -> [f64; 6] {
        pose(x).0
    }

    #[inline]
    fn nu(&self, x: &AbkowitzState) -> [f64; 6] {
        pose(x).1
    }

    /// The trials' start: 8 kn straight ahead (not an equilibrium: at 0.68 rev/s the ship
    /// accelerates slowly towards 4.3443 m/s).
    fn nominal_state(&self) -> AbkowitzState {
        AbkowitzState::from([self.p.u0, 0.0, 0.0, 0.0, 0.0, 0.0])
    }

    /// Rudder midships, shaft at `n_nominal`.
    fn nominal_input(&self) -> AbkowitzInput {
        AbkowitzInput::from([0.0, self.p.n_nominal])
    }

    #[inline]
    fn check_domain(&self, x: &AbkowitzState, current_ned: &[f64; 3]) -> Result<(), String> {
        check_identified_range(x, current_ned, self.p.Umax)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::vessels::Abkowitz;

    /// Spec §9.1: state, native δ, n; ẋ; [U, u_A∞, c, e] (NaN: not quoted); [f1, f2, f3].
    type Spot = ([f64; 6], f64, f64, [f64; 6], [f64; 4], [f64; 3]);

    const NQ: f64 = f64::NAN;

    pub(crate) const SPOTS: [Spot; 8] = [
        (
            [4.1152, 0.0, 0.0, 0.0, 0.0, 0.0],
            0.0,
            0.68,
            [0.000218639966082259, 4.03517350928585e-05, -7.42470411590568e-06, 4.1152, 0.0, 0.0],
            [4.1152, 4.97634049765929, 4.88934363968406, 0.0],
            [72315.493325407, 636.7579537351, -30497354.6262601],
        ),
        (
            [4.1152, 0.0, 0.0, 0.0, 0.0, 0.0],
            0.174532925199433,
            0.68,
            [0.000218639966082259, 0.00216875853021681, -5.9472205405278e-05, 4.1152, 0.0, 0.0],
            [NQ; 4],
            [72315.493325407, 1148004.92264904, -238231974.602344],
        ),
        (
            [4.1152, 0.0, 0.0, 0.0, 0.0, 0.0],
            0.610865238198015,
            0.68,
            [0.000218639966082259, 0.00748977551802669, -0.000189590958628709, 4.1152, 0.0, 0.0],
            [NQ; 4],
            [72315.493325407, 4016425.3343873, -757568524.542554],
        ),
        (
            [3.5, -0.55, 0.0088, 100.0, -50.0, 0.5],
            -0.610865238198015,
            0.68,
            [
                -9.9735841839589e-05,
                2.272205024875e-05,
                -1.2313172931686e-06,
                3.33522301284862,
                1.19531897607501,
                0.0088,
            ],
            [3.54295074761137, 5.2851581935168, 4.64834313364238, 0.379915128947271],
            [-32987.7777338343, 10032.7073966715, -5005122.20583794],
        ),
        (
            [4.0, -0.8, -0.001, 0.0, 0.0, 1.2],
            0.0872664625997165,
            0.68,
            [
                0.000902704536511872,
                0.00832750159488459,
                0.000135776562279258,
                2.19506228668048,
                3.43827014028757,
                -0.001,
            ],
            [4.07921561087423, 5.03224046139275, 4.84231512255696, -0.0479756406181804],
            [298570.865403348, 5602382.65740607, 587442834.041902],
        ),
        (
            [0.5, 0.05, 0.0002, 0.0, 0.0, -0.3],
            0.349065850398866,
            0.68,
            [
                0.00238062031617403,
                0.0027955112343937,
                -8.4962837347436e-05,
                0.49244425489587,
                -0.0999932788743895,
                0.0002,
            ],
            [0.502493781056044, 7.19537905664963, 3.93692039292296, 0.0126884182392257],
            [787393.703307844, 1452533.38561162, -341334760.644855],
        ),
        (
            [8.2304, 0.1, -0.0005, 0.0, 0.0, 0.0],
            -0.174532925199433,
            0.68,
            [-0.00526720642381504, -0.00431512521995408, 0.000100428717737076, 8.2304, 0.1, -0.0005],
            [8.23100748146908, 3.45973559903926, 6.96638891676325, -0.0141685016009418],
            [-1742136.34318636, -2342872.54309088, 400153176.638179],
        ),
        (
            [6.0, -0.2, 0.002, -20.0, 30.0, 2.0],
            0.3,
            1.2,
            [
                0.00237354291789321,
                0.00934350313911541,
                -0.000327727417020275,
                -2.31502153391772,
                5.53901392826352,
                0.002,
            ],
            [6.00333240792145, 9.41965167702157, 8.13819468198781, 0.0325625043827622],
            [785052.843320947, 4711327.73448173, -1321353471.56268],
        ),
    ];

    use crate::test_support::rel_err as rel;

    #[test]
    fn spot_values_of_the_spec() {
        let m = EssoOsaka::default();
        for (k, (x, delta, n, xdot, aux, f)) in SPOTS.iter().enumerate() {
            let (d, a, g) = m.native(x, *delta, *n);
            for i in 0..6 {
                assert!(rel(d[i], xdot[i]) < 1e-12, "spot {}: xdot[{i}] = {:e}, spec {:e}", k + 1, d[i], xdot[i]);
            }
            for i in 0..4 {
                if !aux[i].is_nan() {
                    assert!(rel(a[i], aux[i]) < 1e-12, "spot {}: aux[{i}] = {:e}, spec {:e}", k + 1, a[i], aux[i]);
                }
            }
            for i in 0..3 {
                assert!(rel(g[i], f[i]) < 1e-12, "spot {}: f{} = {:e}, spec {:e}", k + 1, i + 1, g[i], f[i]);
            }
            // the Vessel form: public rudder = -native
            let pd = m.derivative(0.0, &AbkowitzState::from(*x), &AbkowitzInput::from([-delta, *n]), &Loads::ZERO);
            assert_eq!(pd.as_slice(), &d[..], "spot {}", k + 1);
        }
    }

    #[test]
    fn derived_values_of_the_spec() {
        let m = EssoOsaka::default();
        let c = &m.c;
        let quoted = [
            (c.Ap, 65.0388219109427),
            (m.c0(), 4.88934363968406),
            (c.M11, 330751484.375),
            (c.M22, 619279375.0),
            (c.M23, 3279893576.17188),
            (c.M32, 3279893576.17188),
            (c.M33, 4125377058105.47),
            (c.f4, 2.54400322431188e+21),
            (c.hS / 512.5, 26319.8),
        ];
        for (k, (got, spec)) in quoted.iter().enumerate() {
            assert!(rel(*got, *spec) < 1e-12, "{k}: {got:e} vs {spec:e}");
        }
    }

    #[test]
    fn straight_line_equilibrium_and_shaft_speeds() {
        // spec §9.1 "other figures": f1 = 0 at v = r = delta = 0
        // (the 16 kn shaft speed is above the default limit n_max = 1.288 rev/s)
        let m = EssoOsaka::from_params(&EssoOsakaParams { n_max: 2.0, ..EssoOsakaParams::default() }).unwrap();
        let surge = |u: f64, n: f64| m.native(&[u, 0.0, 0.0, 0.0, 0.0, 0.0], 0.0, n).0[0];
        // each quoted root brackets a sign change within 1e-13 relative of itself
        let root = |f: &dyn Fn(f64) -> f64, x: f64| {
            assert!(f(x * (1.0 - 1e-13)) * f(x * (1.0 + 1e-13)) < 0.0, "no root near {x}");
        };
        root(&|u| surge(u, 0.68), 4.34430096702863);
        root(&|n| surge(8.0 * KNOT, n), 0.644139533894674);
        root(&|n| surge(16.0 * KNOT, n), 1.28827906778935);
    }

    #[test]
    fn positive_rudder_turns_to_starboard_and_limits_saturate() {
        let m = EssoOsaka::default();
        let x = m.nominal_state();
        let r_dot = |delta: f64, n: f64| m.derivative(0.0, &x, &AbkowitzInput::from([delta, n]), &Loads::ZERO);
        assert!(r_dot(0.1, 0.68)[2] > r_dot(0.0, 0.68)[2]);
        assert_eq!(r_dot(40.0 * DEG, 0.68), r_dot(35.0 * DEG, 0.68));
        assert_eq!(r_dot(0.0, 3.0), r_dot(0.0, 1.288));
        assert_eq!(r_dot(0.0, -1.0), r_dot(0.0, 0.0));
        assert!(r_dot(0.0, 0.0).iter().all(|v| v.is_finite()));
    }

    #[test]
    fn environmental_loads_add_to_the_forces() {
        let m = EssoOsaka::default();
        let x = AbkowitzState::from([3.5, -0.55, 0.0088, 100.0, -50.0, 0.5]);
        let u = AbkowitzInput::from([0.2, 0.68]);
        let tau = [1.0e5, -2.0e5, 0.0, 0.0, 0.0, 3.0e7];
        let loads = Loads { tau, ..Loads::ZERO };
        let (d0, d1) = (m.derivative(0.0, &x, &u, &Loads::ZERO), m.derivative(0.0, &x, &u, &loads));
        let c = &m.c;
        let expect =
            [tau[0] / c.M11, (c.M33 * tau[1] - c.M23 * tau[5]) / c.f4, (c.M22 * tau[5] - c.M32 * tau[1]) / c.f4];
        for i in 0..3 {
            assert!(rel(d1[i] - d0[i], expect[i]) < 1e-6, "{i}: {:e} vs {:e}", d1[i] - d0[i], expect[i]);
        }
    }

    #[test]
    fn the_domain_is_the_identified_range() {
        let m = EssoOsaka::default();
        let mut x = m.nominal_state();
        assert!(m.check_domain(&x, &[0.0; 3]).is_ok());
        x[0] = 8.2304;
        assert!(m.check_domain(&x, &[0.0; 3]).is_ok());
        x[0] = 8.3;
        assert!(m.check_domain(&x, &[0.0; 3]).unwrap_err().contains("Umax"));
        x[0] = 0.0;
        assert!(m.check_domain(&x, &[0.0; 3]).unwrap_err().contains("u_r = 0"));
        x[0] = 1.0;
        assert!(m.check_domain(&x, &[2.0, 0.0, 0.0]).is_err(), "u_r = -1 m/s against a 2 m/s current");
        let e = EssoOsaka::from_params(&EssoOsakaParams { Ar: 60.0, ..EssoOsakaParams::default() }).unwrap_err();
        assert!(e.to_string().contains("propeller disk area"), "{e}");
    }

    /// The general model with its default coefficient set is the same ship, written in the prime
    /// form (a second formulation): every spot state agrees at round-off.
    #[test]
    fn the_general_abkowitz_model_with_the_esso_osaka_set_is_the_esso_osaka() {
        let (e, a) = (EssoOsaka::default(), Abkowitz::default());
        assert!(rel(a.c0(), e.c0()) < 1e-15);
        let mut worst: f64 = 0.0;
        for (x, delta, n, xdot, _, _) in SPOTS.iter() {
            let (xs, us) = (AbkowitzState::from(*x), AbkowitzInput::from([-delta, *n]));
            let (de, da) = (e.derivative(0.0, &xs, &us, &Loads::ZERO), a.derivative(0.0, &xs, &us, &Loads::ZERO));
            for i in 0..3 {
                // spot 4's Y sums terms of about 1e6 N to 1e4 N: its v̇ carries that cancellation
                let bound = if x[0] == 3.5 { 5e-13 } else { 1e-14 };
                assert!(rel(da[i], de[i]) < bound, "{x:?} [{i}]: {:e}", rel(da[i], de[i]));
                worst = worst.max(rel(da[i], de[i]));
                assert!(rel(da[i], xdot[i]) < 1e-12, "xdot[{i}] {:e} vs spec {:e}", da[i], xdot[i]);
            }
            assert_eq!(&da.as_slice()[3..], &de.as_slice()[3..]);
        }
        assert!(worst > 0.0, "two formulations: round-off differs somewhere");
    }
}
