//! The surface effect ship SES-X "BBGreen" (Lpp 19.2 m, 25.6 t, 22 kn): the linear heave–pitch–
//! uniform-cushion-pressure model of Andal (2022, after Faltinsen 2005 ch. 5) with a vent-valve
//! input for ride control (Fossen 1994 §7.1), spec `ses.md`. A seakeeping perturbation model:
//! its coefficients are frozen at one VERES frequency row (a parameter, default row 43, the ride
//! band), and head-sea wave loads F3, F5 and the wave pumping F7 come from the VERES excitation
//! of the rows the sea excites (`wave_amplitudes`, `wave_phases`, one per row).

use super::ses_veres::{VeresRow, VERES_22KN};
use crate::error::{CoreError, CoreResult};
use crate::lane_form::{LaneForm, RealLoads};
use crate::lanes::{Isa, Lanes, Real, RealVec};
use crate::params::{check_all, ANY, FLAG, NON_NEGATIVE, POSITIVE};
use crate::vessel::{Loads, Signal, StateVector, Vessel, VesselInfo};
use nalgebra::{Complex, Matrix2, Matrix3, SVector, Vector3};

/// State `[eta3 eta5 eta3_dot eta5_dot mu_u]` (m, rad, m/s, rad/s, –): heave (positive **up**),
/// pitch (bow up), their rates, and the uniform cushion pressure p_c = p_0 (1 + μ_u), all
/// perturbations about the mean running condition.
pub type SesState = SVector<f64, 5>;
/// Input `[dA_v, F3, F5, F7]`: the vent (louvre) area change (m², positive opens), and external
/// heave force (N, up), pitch moment (N m, bow up) and cushion volume flux (m³/s), added to the
/// sea's own.
pub type SesInput = SVector<f64, 4>;

/// Rows of the VERES table a sea may excite (rows 1–49, the valid range).
pub const SES_ROWS: usize = 49;

type Rows = SVector<f64, SES_ROWS>;

crate::model_params! {
    /// SES-X parameters (spec §3 exactly as `uniform_pressure_model.py`; the VERES restoring of
    /// the appendix; the fan's operating point at 1800 rpm; the vent constants, a spec choice),
    /// the frozen frequency row and the head sea (per-row amplitudes and phases; zero: calm).
    pub struct SesParams {
        rho: f64 = 1025.0, "kg/m^3", POSITIVE, "sea water density";
        p_a: f64 = 101325.0, "Pa", POSITIVE, "atmospheric pressure";
        g: f64 = 9.81, "m/s^2", POSITIVE, "gravity";
        gamma: f64 = 1.4, "-", POSITIVE, "ratio of specific heats of air (adiabatic cushion)";
        Lpp: f64 = 19.2, "m", POSITIVE, "length between perpendiculars (the thesis's; VERES uses 19.9)";
        m: f64 = 25.6e3, "kg", POSITIVE, "total mass";
        r55: f64 = 0.25 * 19.2, "m", POSITIVE, "pitch radius of gyration (0.25 Lpp)";
        lcg: f64 = 7.83, "m", ANY, "LCG from AP, forward";
        vcg: f64 = 1.98, "m", ANY, "VCG above baseline";
        l_1: f64 = 12.0, "m", POSITIVE, "length of the cushion's rectangular part";
        l_2: f64 = 6.0, "m", NON_NEGATIVE, "length of its triangular bow part";
        b: f64 = 3.4, "m", POSITIVE, "cushion beam";
        p_0: f64 = 3500.0, "Pa", POSITIVE, "mean cushion excess pressure";
        h_0: f64 = 0.64, "m", POSITIVE, "cushion height (the heave domain is |eta3| < h_0)";
        U: f64 = 11.31778, "m/s", POSITIVE, "forward speed (22 kn, the VERES run's)";
        XMTN: f64 = 4.43365, "m", ANY, "VERES motion origin, aft of Lpp/2";
        ZMTN: f64 = 0.17, "m", ANY, "VERES motion origin above the baseline (the waterline)";
        vcg_veres: f64 = 0.5, "m", ANY, "the VCG VERES used (the C55 correction m g (vcg_veres - vcg))";
        C33: f64 = 160920.91, "N/m", ANY, "VERES heave restoring";
        C35: f64 = 73128.695, "N", ANY, "VERES heave-pitch restoring (C35 = C53)";
        C55: f64 = 3790608.0, "N m", ANY, "VERES pitch restoring (before the cushion and CG corrections)";
        Q_0: f64 = 11.921140000000001, "m^3/s", POSITIVE, "fan flow at p_0 (1800 rpm curve)";
        dQdp_0: f64 = -0.006321820292175267, "m^3/(s Pa)", ANY, "fan curve slope at p_0";
        c_n: f64 = 0.61, "-", POSITIVE, "vent orifice constant";
        rho_a: f64 = 1.225, "kg/m^3", POSITIVE, "air density";
        row: u32 = 43, "-", [1.0, 49.0], "VERES row whose added mass and damping the time-domain model freezes (43: omega_e = 21.7 rad/s, the heave-cushion band)";
        b75_consistent: bool = false, "-", FLAG, "pressure-pitch coupling B75 = -x_cp A_c0 (consistent with C57) instead of the source's +x_cp A_c0";
        wave_amplitudes: Rows = Rows::zeros(), "m", NON_NEGATIVE, "head-sea wave amplitude at each VERES row 1..49 (zeta_i = sqrt(2 S(omega_i) d omega_i) for a spectrum; one row for a regular wave)";
        wave_phases: Rows = Rows::zeros(), "rad", ANY, "phase of each row's wave component at t = 0";
    }
}

crate::lane_coefficients! {
    /// What the SES equations read: ẋ = A_c x + B_c u (row-major), and the sea's components in
    /// compact order (active rows first): encounter frequency, phase and the amplitude-scaled
    /// excitations ζ F̂3, ζ F̂5, ζ F̂7 as (re, im); `n_waves` active rows; h_0.
    pub struct SesCoef {
        n_waves, h_0;
        ac[25], bc[20], w_e[49], phase[49], f3r[49], f3i[49], f5r[49], f5i[49], f7r[49], f7i[49],
    }
}

/// The cushion and hull data of spec §3, derived once.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct SesDerived {
    /// Cushion area A_c0 (m²).
    pub a_c0: f64,
    /// Cushion centroid from AP (m).
    pub x_bc: f64,
    /// Cushion volume V_c0 (m³).
    pub v_c0: f64,
    /// Water-level difference h = p_0/(ρ g) (m).
    pub h: f64,
    /// Motion origin from AP, x′ = Lpp/2 − XMTN (m).
    pub x_origin: f64,
    /// CG aft of the origin x_G (m) and above it z_G (m).
    pub x_g: f64,
    /// See `x_g`.
    pub z_g: f64,
    /// Cushion centroid aft of the origin x_cp (m) and z_cp = −h/2 (m).
    pub x_cp: f64,
    /// See `x_cp`.
    pub z_cp: f64,
    /// Cushion terms B73 (m²), B75 (m³), B77 (m³), C37 (N), C57 (N m), C77 (m³/s).
    pub b73: f64,
    /// See `b73`.
    pub b75: f64,
    /// See `b73`.
    pub b77: f64,
    /// See `b73`.
    pub c37: f64,
    /// See `b73`.
    pub c57: f64,
    /// See `b73`.
    pub c77: f64,
    /// C55 with the cushion and CG corrections (N m).
    pub c55: f64,
    /// Pressurised air density ρ_0 (kg/m³), orifice speed K_2 (m/s) and the vent gain K_v (m³/s per m²).
    pub rho_0: f64,
    /// See `rho_0`.
    pub k_2: f64,
    /// See `rho_0`.
    pub k_v: f64,
}

/// The SES-X (spec §4.2): with M_hp, B_hp, C_hp the heave–pitch blocks of M + A(row), B(row)
/// and C (cushion and CG corrections in C55), c_μ = [C37, C57],
///
/// ```text
/// M_hp [eta3_ddot, eta5_ddot] = [F3, F5] - B_hp [eta3_dot, eta5_dot] - C_hp [eta3, eta5] - c_mu mu_u
/// B77 mu_dot = F7 - K_v dA_v - B73 eta3_dot - B75 eta5_dot - C77 mu_u
/// ```
///
/// evaluated as ẋ = A_c x + B_c u. Waves: F_j(t) = Σ_i ζ_i Re(F̂_j(ω₀,i) e^{i(ω_e,i t + ε_i)}),
/// ω_e = ω₀ + U ω₀²/g, with F̂7 the SES-X wave pumping iω_e ∬ e^{−ikx} dA over the cushion
/// planform (spec §4.1) — superposed under coefficients frozen at one row, an approximation the
/// frequency-domain [`Ses::rao`] does not make.
///
/// Native frame x aft, z up; vesselsim's pose η = [0, 0, −η3, 0, η5, 0] (NED z down, pitch bow
/// up), ν = [U, 0, −η̇3, 0, η̇5, 0]. Environmental loads τ_Z (down) and τ_M add to F3 = −τ_Z and F5.
/// Domain: cushion pressure above zero (μ_u > −1) and |η3| < h_0 (a linear model of small motions).
///
/// Known spec inconsistency: §5 lists row 43's added mass as A33 = 4550.2871, A35 = −6603.2114, …
/// while the appendix (and §5's own M_hp and A_c) has 4550.2939, −6603.2051, …; the model uses
/// the appendix, with which every matrix and spot value of the spec agrees.
#[derive(Clone, Debug, PartialEq)]
pub struct Ses {
    p: SesParams,
    d: SesDerived,
    c: SesCoef<f64>,
}

impl Default for Ses {
    fn default() -> Self {
        Ses::from_params(&SesParams::default()).expect("the source's data are valid")
    }
}

impl Ses {
    fn derive(p: &SesParams) -> SesDerived {
        let a_c0 = p.b * p.l_1 + 0.5 * p.b * p.l_2;
        let x_bc = (p.b * p.l_1 * (0.5 * p.l_1) + 0.5 * p.b * p.l_2 * (p.l_1 + p.l_2 / 3.0)) / a_c0;
        let v_c0 = a_c0 * p.h_0;
        let h = p.p_0 / (p.rho * p.g);
        let x_origin = p.Lpp / 2.0 - p.XMTN;
        let x_g = x_origin - p.lcg;
        let z_g = -(p.ZMTN - p.vcg);
        let x_cp = x_origin - x_bc;
        let z_cp = -h / 2.0;
        let sign = if p.b75_consistent { -1.0 } else { 1.0 };
        let rho_0 = p.rho_a * ((p.p_0 + p.p_a) / p.p_a).powf(1.0 / p.gamma);
        let k_2 = p.c_n * (2.0 * p.p_0 / p.rho_a).sqrt();
        SesDerived {
            a_c0,
            x_bc,
            v_c0,
            h,
            x_origin,
            x_g,
            z_g,
            x_cp,
            z_cp,
            b73: a_c0,
            b75: sign * x_cp * a_c0,
            b77: p.p_0 * v_c0 / (p.gamma * (p.p_a + p.p_0)),
            c37: -p.p_0 * a_c0,
            c57: p.p_0 * x_cp * a_c0,
            c77: 0.5 * p.Q_0 - p.p_0 * p.dQdp_0,
            c55: p.C55 + p.p_0 * z_cp * a_c0 + p.m * p.g * (p.vcg_veres - p.vcg),
            rho_0,
            k_2,
            k_v: p.rho_a / rho_0 * k_2,
        }
    }

    /// The derived cushion and hull data (spec §3, §9.1).
    pub fn derived(&self) -> &SesDerived {
        &self.d
    }

    /// Encounter frequency ω_e = ω₀ + U ω₀²/g (rad/s) of VERES row `row` (1–49).
    pub fn encounter_frequency(&self, row: usize) -> f64 {
        let w = VERES_22KN[row - 1].omega0;
        w + self.p.U * w * w / self.p.g
    }

    /// The SES-X wave pumping F̂7 (m³/s per m of wave amplitude) of row `row` (1–49), head seas:
    /// iω_e ∬ e^{−ikx} dA over the rectangle x_f ≤ x ≤ x_s, |y| ≤ y_s and the bow triangle
    /// x_b ≤ x ≤ x_f (x aft), in closed form (spec §4.1, `wave_pumping_sesx`).
    pub fn wave_pumping(&self, row: usize) -> Complex<f64> {
        let (p, d) = (&self.p, &self.d);
        let w = VERES_22KN[row - 1].omega0;
        let k = w * w / p.g;
        let w_e = self.encounter_frequency(row);
        let (x_s, x_f, x_b) = (d.x_origin, -(p.l_1 - d.x_origin), -(p.l_1 + p.l_2 - d.x_origin));
        let (y_s, y_p) = (p.b / 2.0, -p.b / 2.0);
        let i = Complex::new(0.0, 1.0);
        let e = |x: f64| Complex::new(0.0, -k * x).exp();
        let t11 = 2.0 * y_s / k * (Complex::new(1.0 / ((x_f - x_b) * k), 0.0) + i) * e(x_f);
        let t12 = -2.0 * y_s / ((x_f - x_b) * k * k) * e(x_b);
        let t2 = i * (y_s - y_p) / k * (e(x_s) - e(x_f));
        i * w_e * (t11 + t12 + t2)
    }

    /// The time-domain matrices (A_c 5×5, B_c 5×4), row-major, for controller design (spec §5).
    pub fn state_space(&self) -> ([f64; 25], [f64; 20]) {
        (self.c.ac, self.c.bc)
    }

    /// The frequency-domain response amplitudes [η3, η5, μ_u] per metre of wave amplitude at VERES
    /// row `row` (1–49), with its own A(ω₀), B(ω₀) (spec §4.1): [−ω_e²(M + A) + iω_e B + C] x = F̂,
    /// with the wave pumping F̂7 if `pumping`. `None` if the system is singular.
    pub fn rao(&self, row: usize, pumping: bool) -> Option<[Complex<f64>; 3]> {
        let (p, d) = (&self.p, &self.d);
        let r = &VERES_22KN[row - 1];
        let w = self.encounter_frequency(row);
        let m35 = -d.x_g * p.m;
        let mass = Matrix3::new(
            p.m + r.a[0],
            m35 + r.a[1],
            0.0,
            m35 + r.a[2],
            p.r55 * p.r55 * p.m + r.a[3],
            0.0,
            0.0,
            0.0,
            0.0,
        );
        let damp = Matrix3::new(r.b[0], r.b[1], 0.0, r.b[2], r.b[3], 0.0, d.b73, d.b75, d.b77);
        let stiff = Matrix3::new(p.C33, p.C35, d.c37, p.C35, d.c55, d.c57, 0.0, 0.0, d.c77);
        let i = Complex::new(0.0, 1.0);
        let sys =
            mass.map(|v| Complex::new(-w * w * v, 0.0)) + damp.map(|v| i * w * v) + stiff.map(|v| Complex::new(v, 0.0));
        let f7 = if pumping { self.wave_pumping(row) } else { Complex::new(0.0, 0.0) };
        let f = Vector3::new(Complex::new(r.f3[0], r.f3[1]), Complex::new(r.f5[0], r.f5[1]), f7);
        let x = sys.lu().solve(&f)?;
        Some([x[0], x[1], x[2]])
    }

    /// The sea's loads [F3, F5, F7] at time `t` (s).
    pub fn wave_loads(&self, t: f64) -> [f64; 3] {
        wave_loads(&self.c, t)
    }

    fn coef(p: &SesParams, d: &SesDerived) -> Option<SesCoef<f64>> {
        let r: &VeresRow = &VERES_22KN[p.row as usize - 1];
        let m35 = -d.x_g * p.m;
        let m_hp = Matrix2::new(p.m + r.a[0], m35 + r.a[1], m35 + r.a[2], p.r55 * p.r55 * p.m + r.a[3]);
        let mi = m_hp.try_inverse()?;
        let b_hp = Matrix2::new(r.b[0], r.b[1], r.b[2], r.b[3]);
        let c_hp = Matrix2::new(p.C33, p.C35, p.C35, d.c55);
        let (mb, mc) = (-(mi * b_hp), -(mi * c_hp));
        let mmu = -(mi * nalgebra::Vector2::new(d.c37, d.c57));
        let ac = [
            0.0,
            0.0,
            1.0,
            0.0,
            0.0, //
            0.0,
            0.0,
            0.0,
            1.0,
            0.0, //
            mc[(0, 0)],
            mc[(0, 1)],
            mb[(0, 0)],
            mb[(0, 1)],
            mmu[0], //
            mc[(1, 0)],
            mc[(1, 1)],
            mb[(1, 0)],
            mb[(1, 1)],
            mmu[1], //
            0.0,
            0.0,
            -d.b73 / d.b77,
            -d.b75 / d.b77,
            -d.c77 / d.b77,
        ];
        let bc = [
            0.0,
            0.0,
            0.0,
            0.0, //
            0.0,
            0.0,
            0.0,
            0.0, //
            0.0,
            mi[(0, 0)],
            mi[(0, 1)],
            0.0, //
            0.0,
            mi[(1, 0)],
            mi[(1, 1)],
            0.0, //
            -d.k_v / d.b77,
            0.0,
            0.0,
            1.0 / d.b77,
        ];
        Some(SesCoef {
            n_waves: 0.0,
            h_0: p.h_0,
            ac,
            bc,
            w_e: [0.0; 49],
            phase: [0.0; 49],
            f3r: [0.0; 49],
            f3i: [0.0; 49],
            f5r: [0.0; 49],
            f5i: [0.0; 49],
            f7r: [0.0; 49],
            f7i: [0.0; 49],
        })
    }
}

/// F_j(t) = Σ_i Re(ζ_i F̂_j,i e^{i(ω_e,i t + ε_i)}) over the active rows, j = 3, 5, 7.
#[inline(always)]
fn wave_loads<R: Real>(c: &SesCoef<R>, t: R) -> [R; 3] {
    let zero = t.lit(0.0);
    let mut f = [zero; 3];
    let lanes = c.n_waves.lanes();
    let n = lanes[..R::LANES].iter().fold(0.0f64, |a, b| a.max(*b)) as usize;
    for i in 0..n {
        let (s, co) = (c.w_e[i] * t + c.phase[i]).sin_cos();
        f[0] = f[0] + (c.f3r[i] * co - c.f3i[i] * s);
        f[1] = f[1] + (c.f5r[i] * co - c.f5i[i] * s);
        f[2] = f[2] + (c.f7r[i] * co - c.f7i[i] * s);
    }
    f
}

impl LaneForm<Ses> for Ses {
    const ACTIVE: bool = true;
    type Coef<R: Real> = SesCoef<R>;

    #[inline(always)]
    fn coef<I: Isa>(isa: I, models: &[&Self]) -> SesCoef<Lanes<I>> {
        SesCoef::gather_of(isa, models, |m| &m.c)
    }

    #[inline(always)]
    fn derivative<R: Real>(
        c: &SesCoef<R>,
        t: f64,
        x: &RealVec<R, 5>,
        u: &RealVec<R, 4>,
        loads: Option<&RealLoads<R>>,
    ) -> RealVec<R, 5> {
        let w = wave_loads(c, x[0].lit(t));
        let (tz, tm) = match loads {
            None => (x[0].lit(0.0), x[0].lit(0.0)),
            Some(l) => (l.tau[2], l.tau[4]),
        };
        let v = [u[0], u[1] + w[0] - tz, u[2] + w[1] + tm, u[3] + w[2]];
        let mut out = [x[0]; 5];
        for (i, o) in out.iter_mut().enumerate() {
            let a = &c.ac[5 * i..5 * i + 5];
            let b = &c.bc[4 * i..4 * i + 4];
            *o = a[0] * x[0]
                + a[1] * x[1]
                + a[2] * x[2]
                + a[3] * x[3]
                + a[4] * x[4]
                + (b[0] * v[0] + b[1] * v[1] + b[2] * v[2] + b[3] * v[3]);
        }
        RealVec(out)
    }

    /// μ_u > −1 and |η3| < h_0.
    #[inline(always)]
    fn in_domain<R: Real>(c: &SesCoef<R>, x: &RealVec<R, 5>, _current_ned: &[R; 3]) -> R::Mask {
        x[4].lit(-1.0).lt(x[4]) & x[0].abs().lt(c.h_0)
    }
}

impl Vessel for Ses {
    type Lanes = Self;
    type State = SesState;
    type Input = SesInput;
    type Params = SesParams;

    fn from_params(p: &SesParams) -> CoreResult<Self> {
        check_all(p)?;
        let d = Ses::derive(p);
        let mut c = Ses::coef(p, &d).ok_or_else(|| CoreError::Parameter {
            key: "m".into(),
            message: "the heave-pitch mass matrix m + A(row) is singular".into(),
        })?;
        if !(d.b77 > 0.0 && d.c77 > 0.0) {
            return Err(CoreError::Parameter {
                key: "dQdp_0".into(),
                message: format!(
                    "the cushion's leakage and fan stiffness C77 = 0.5 Q_0 - p_0 dQdp_0 = {} m^3/s must be positive (a fan curve falling with pressure)",
                    d.c77
                ),
            });
        }
        let ses = Ses { p: p.clone(), d, c };
        let mut k = 0;
        for (i, r) in VERES_22KN.iter().enumerate() {
            let zeta = p.wave_amplitudes[i];
            if zeta == 0.0 {
                continue;
            }
            let f7 = ses.wave_pumping(i + 1);
            c.w_e[k] = ses.encounter_frequency(i + 1);
            c.phase[k] = p.wave_phases[i];
            (c.f3r[k], c.f3i[k]) = (zeta * r.f3[0], zeta * r.f3[1]);
            (c.f5r[k], c.f5i[k]) = (zeta * r.f5[0], zeta * r.f5[1]);
            (c.f7r[k], c.f7i[k]) = (zeta * f7.re, zeta * f7.im);
            k += 1;
        }
        c.n_waves = k as f64;
        Ok(Ses { c, ..ses })
    }

    fn params(&self) -> &SesParams {
        &self.p
    }

    fn info(&self) -> VesselInfo {
        let s = |name, unit, description| Signal { name, unit, description, limits: None };
        VesselInfo::of(
            self,
            "ses",
            "SES-X BBGreen surface effect ship at 22 kn (Andal 2022): linear heave-pitch-uniform cushion pressure, vent-valve input, head-sea wave loads and wave pumping from VERES",
            vec![
                s("eta3", "m", "heave, positive up (|eta3| < h_0)"),
                s("eta5", "rad", "pitch, bow up"),
                s("eta3_dot", "m/s", "heave velocity, up"),
                s("eta5_dot", "rad/s", "pitch rate"),
                s("mu_u", "-", "cushion pressure perturbation: p_c = p_0 (1 + mu_u), > -1"),
            ],
            vec![
                s("dA_v", "m^2", "vent area change from its mean, positive opens (not limited: the mean area is the user's)"),
                s("F3", "N", "external heave force, up (added to the sea's)"),
                s("F5", "N m", "external pitch moment, bow up"),
                s("F7", "m^3/s", "external volume flux into the cushion"),
            ],
        )
        .with_ship(Some(self.p.Lpp), Some(self.p.U))
        .with_cushion(0, 4, self.p.p_0)
    }

    #[inline(always)]
    fn derivative(&self, t: f64, x: &SesState, u: &SesInput, loads: &Loads) -> SesState {
        let l = RealLoads::of(loads);
        SesState::from_real(&<Self as LaneForm<Self>>::derivative(&self.c, t, &x.to_real(), &u.to_real(), l.as_ref()))
    }

    /// [0, 0, −η3, 0, η5, 0].
    #[inline]
    fn eta(&self, x: &SesState) -> [f64; 6] {
        [0.0, 0.0, -x[0], 0.0, x[1], 0.0]
    }

    /// [U, 0, −η̇3, 0, η̇5, 0].
    #[inline]
    fn nu(&self, x: &SesState) -> [f64; 6] {
        [self.p.U, 0.0, -x[2], 0.0, x[3], 0.0]
    }

    /// The mean running condition (all perturbations zero).
    fn nominal_state(&self) -> SesState {
        SesState::zeros()
    }

    fn check_domain(&self, x: &SesState, _current_ned: &[f64; 3]) -> Result<(), String> {
        if x[4].is_nan() || x[4] <= -1.0 {
            return Err(format!(
                "cushion pressure p_c = p_0 (1 + mu_u) <= 0 (mu_u = {}): the cushion has collapsed",
                x[4]
            ));
        }
        if x[0].is_nan() || x[0].abs() >= self.p.h_0 {
            return Err(format!(
                "heave eta3 = {} m beyond the cushion height h_0 = {} m: outside the linear model",
                x[0], self.p.h_0
            ));
        }
        Ok(())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::integrator::{step, IntegratorState, Method};

    use crate::test_support::rel_err as rel;

    fn close(what: &str, got: f64, spec: f64, tol: f64) {
        assert!(rel(got, spec) < tol, "{what}: {got:e} vs spec {spec:e} (relative {:e})", rel(got, spec));
    }

    #[test]
    fn parameters_of_the_spec() {
        let s = Ses::default();
        let d = s.derived();
        let quoted = [
            ("A_c0", d.a_c0, 51.0),
            ("x_Bc", d.x_bc, 7.6),
            ("V_c0", d.v_c0, 32.64),
            ("h", d.h, 0.348076875264165),
            ("x'", d.x_origin, 5.16635),
            ("x_G", d.x_g, -2.66365),
            ("z_G", d.z_g, 1.81),
            ("x_cp", d.x_cp, -2.43365),
            ("z_cp", d.z_cp, -0.174038437632083),
            ("B77", d.b77, 0.778440257572144),
            ("C77", d.c77, 28.0869410226134),
            ("C37", d.c37, -178500.0),
            ("C57", d.c57, -434406.525),
            ("B75", d.b75, -124.11615),
            ("C55", d.c55, 3387860.85888267),
            ("rho_0", d.rho_0, 1.25507754393363),
            ("K_2", d.k_2, 46.1116657071257),
            ("K_v", d.k_v, 45.0066139452943),
        ];
        for (what, got, spec) in quoted {
            close(what, got, spec, 1e-12);
        }
        close("omega_e row 43", s.encounter_frequency(43), 21.7184699930621, 1e-12);
    }

    #[test]
    fn state_space_of_the_spec() {
        // §5: A_c and B_c at row 43, source B75
        let (ac, bc) = Ses::default().state_space();
        let a = [
            [0.0, 0.0, 1.0, 0.0, 0.0],
            [0.0, 0.0, 0.0, 1.0, 0.0],
            [-6.2965579111381, 10.0476199356883, -0.316251178527629, 5.2680536199007, 5.62489736279162],
            [0.469620551185601, -6.10635460451734, -0.00546182960716466, -1.32221240758079, 0.14463769978732],
            [0.0, 0.0, -65.515625, 159.44210078125, -36.0810489300913],
        ];
        let b = [
            [0.0; 4],
            [0.0; 4],
            [0.0, 4.08770125929626e-05, -3.84812218244696e-06, 0.0],
            [0.0, -3.77444641337903e-06, 1.88389523977679e-06, 0.0],
            [-57.8164008188171, 0.0, 0.0, 1.28462009803922],
        ];
        for i in 0..5 {
            for j in 0..5 {
                close(&format!("A_c[{i}][{j}]"), ac[5 * i + j], a[i][j], 1e-12);
            }
            for j in 0..4 {
                close(&format!("B_c[{i}][{j}]"), bc[4 * i + j], b[i][j], 1e-12);
            }
        }
    }

    #[test]
    fn spot_values_of_the_spec() {
        let s = Ses::default();
        let cases: [([f64; 5], [f64; 4], [f64; 5]); 5] = [
            ([0.0; 5], [0.1, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0, 0.0, -5.78164008188171]),
            ([0.05, 0.0, 0.0, 0.0, 0.0], [0.0; 4], [0.0, 0.0, -0.314827895556905, 0.0234810275592801, 0.0]),
            (
                [0.0, 0.01, 0.0, 0.02, 0.0],
                [0.0; 4],
                [0.0, 0.02, 0.205837271754897, -0.0875077941967891, 3.188842015625],
            ),
            (
                [-0.02, 0.005, 0.1, -0.03, 0.05],
                [-0.02, 1000.0, -2000.0, 1.5],
                [0.1, -0.03, 0.316320656548858, -0.00111434668315824, -10.0556198065069],
            ),
            ([0.0, 0.0, 0.0, 0.0, 0.1], [0.0; 4], [0.0, 0.0, 0.562489736279162, 0.014463769978732, -3.60810489300913]),
        ];
        for (k, (x, u, e)) in cases.iter().enumerate() {
            let d = s.derivative(0.0, &SesState::from(*x), &SesInput::from(*u), &Loads::ZERO);
            for i in 0..5 {
                close(&format!("spot {} [{i}]", k + 1), d[i], e[i], 1e-12);
            }
        }
    }

    fn eigenvalues(s: &Ses) -> Vec<(f64, f64)> {
        let (ac, _) = s.state_space();
        let m = nalgebra::Matrix5::from_row_slice(&ac);
        let mut ev: Vec<(f64, f64)> = m.complex_eigenvalues().iter().map(|c| (c.re, c.im)).collect();
        ev.sort_by(|a, b| a.0.total_cmp(&b.0).then(a.1.total_cmp(&b.1)));
        ev
    }

    #[test]
    fn eigenvalues_of_the_spec_for_both_couplings() {
        let source = eigenvalues(&Ses::default());
        let spec = [
            (-17.6478312154966, -3.79479774397746),
            (-17.6478312154966, 3.79479774397746),
            (-0.817726219826833, -2.01711561763845),
            (-0.817726219826833, 2.01711561763845),
            (-0.788397645552905, 0.0),
        ];
        for (g, e) in source.iter().zip(spec) {
            close("re", g.0, e.0, 1e-10);
            assert!((g.1 - e.1).abs() < 1e-10 * e.0.abs().max(1.0), "{g:?} vs {e:?}");
        }
        let p = SesParams { b75_consistent: true, ..SesParams::default() };
        let consistent = eigenvalues(&Ses::from_params(&p).unwrap());
        let spec = [
            (-17.9337019188877, -8.21527166571513),
            (-17.9337019188877, 8.21527166571513),
            (-0.7148557474293, -2.62558925655145),
            (-0.7148557474293, 2.62558925655145),
            (-0.422397183565795, 0.0),
        ];
        for (g, e) in consistent.iter().zip(spec) {
            close("re", g.0, e.0, 1e-10);
            assert!((g.1 - e.1).abs() < 1e-10 * e.0.abs().max(1.0), "{g:?} vs {e:?}");
        }
        // row 1: the heave-cushion pair splits into two real roots
        let row1 = eigenvalues(&Ses::from_params(&SesParams { row: 1, ..SesParams::default() }).unwrap());
        close("row 1 fastest", row1[0].0, -21.142459408985, 1e-10);
        close("row 1 next", row1[1].0, -14.4191532980316, 1e-10);
    }

    /// §9.4: the vent-area step, RK4 at 1 ms, and its steady state.
    #[test]
    fn vent_step_of_the_spec() {
        let s = Ses::default();
        let u = SesInput::from([0.1, 0.0, 0.0, 0.0]);
        let rows: [(usize, [f64; 5]); 8] = [
            (
                50,
                [
                    -0.000438022731034207,
                    -1.10877458133722e-05,
                    -0.0226116782512051,
                    -0.000569248365973272,
                    -0.116363862647309,
                ],
            ),
            (
                100,
                [
                    -0.00234546825101509,
                    -5.86840601402744e-05,
                    -0.0523464690773524,
                    -0.0012994354544119,
                    -0.0926155856540395,
                ],
            ),
            (
                200,
                [
                    -0.00930893993518904,
                    -0.000232630050205732,
                    -0.080406022899407,
                    -0.00205067946746295,
                    -0.0323522524702981,
                ],
            ),
            (
                500,
                [
                    -0.0338575989759244,
                    -0.00106958383925726,
                    -0.078364120836928,
                    -0.00379365037110467,
                    -0.0323543710110328,
                ],
            ),
            (
                1000,
                [
                    -0.0709861632623278,
                    -0.00412715380828617,
                    -0.0711042545677158,
                    -0.00822835596829678,
                    -0.0660081388232144,
                ],
            ),
            (
                2000,
                [-0.129422550785421, -0.0125049467370638, -0.040686402382002, -0.00604562153578865, -0.111956632550254],
            ),
            (
                5000,
                [
                    -0.166169965064714,
                    -0.0164379005693848,
                    -0.0038163753520281,
                    -0.000569656304448967,
                    -0.155728740495055,
                ],
            ),
            (
                10000,
                [
                    -0.16999862134217,
                    -0.0168663158799979,
                    -5.02571161435301e-05,
                    -4.08003032380576e-06,
                    -0.160165734543857,
                ],
            ),
        ];
        let (mut x, mut mem, mut k) = (SesState::zeros(), IntegratorState::default(), 0usize);
        for (n, row) in rows {
            while k < n {
                x = step(Method::Rk4, &mut mem, k as f64 * 1e-3, &x, 1e-3, |t, x| s.derivative(t, x, &u, &Loads::ZERO));
                k += 1;
            }
            for i in 0..5 {
                close(&format!("t = {} s [{i}]", n as f64 * 1e-3), x[i], row[i], 1e-9);
            }
        }
        // steady state -A_c^{-1} B_c u: mu_u = -K_v dA_v / C77
        let (ac, bc) = s.state_space();
        let a = nalgebra::Matrix5::from_row_slice(&ac);
        let bu = nalgebra::Vector5::from_fn(|i, _| bc[4 * i] * 0.1);
        let xs = -(a.lu().solve(&bu).unwrap());
        close("steady eta3", xs[0], -0.170076198294287, 1e-12);
        close("steady eta5", xs[1], -0.016875547031076, 1e-12);
        close("steady mu", xs[4], -0.160240354793562, 1e-12);
    }

    /// §9.5: the frequency-domain RAOs (each row's own A and B) and §9.6's wave pumping.
    #[test]
    fn raos_and_wave_pumping_of_the_spec() {
        let s = Ses::default();
        let c = |re: f64, im: f64| Complex::new(re, im);
        let cases = [
            (
                1,
                true,
                [
                    c(1.29207143185012, 0.226194686311783),
                    c(0.157007898735778, 0.108255150349869),
                    c(-1.26663976655355, -0.284134129867431),
                ],
            ),
            (
                19,
                true,
                [
                    c(0.566571258426688, -0.0732021885877349),
                    c(0.0755714482280559, -0.0160443487429357),
                    c(-2.30278734860177, 0.456671017609812),
                ],
            ),
            (
                43,
                true,
                [
                    c(-0.0126453383004889, -0.0173007753638692),
                    c(-0.000109340161913806, -0.00054862014991306),
                    c(1.00425302852009, 1.40909270700631),
                ],
            ),
            (
                43,
                false,
                [
                    c(-0.000772906412004721, -0.000648426974679987),
                    c(0.00015695865885477, -0.000120529672326948),
                    c(0.00984420368647542, 0.0396188400689165),
                ],
            ),
        ];
        for (row, pumping, e) in cases {
            let x = s.rao(row, pumping).unwrap();
            for k in 0..3 {
                let err = (x[k] - e[k]).norm() / e[k].norm();
                assert!(err < 1e-10, "row {row} pumping {pumping} [{k}]: {} vs {} ({err:e})", x[k], e[k]);
            }
        }
        let pumping = [
            (1, c(-30.4055219608409, 102.7247886486)),
            (19, c(-58.5536708811716, 91.1162476498606)),
            (43, c(22.0677228802951, 42.8437704193669)),
        ];
        for (row, e) in pumping {
            let f = s.wave_pumping(row);
            assert!((f - e).norm() / e.norm() < 1e-12, "row {row}: {f} vs {e}");
        }
    }

    /// §9.5: the time-domain model at row 43 in a regular 5 cm wave of that row, RK4 at 1 ms.
    #[test]
    fn regular_wave_response_of_the_spec() {
        let mut amp = Rows::zeros();
        amp[42] = 0.05;
        let s = Ses::from_params(&SesParams { wave_amplitudes: amp, ..SesParams::default() }).unwrap();
        let u = SesInput::zeros();
        let (mut x, mut mem) = (SesState::zeros(), IntegratorState::default());
        for k in 0..20_000 {
            x = step(Method::Rk4, &mut mem, k as f64 * 1e-3, &x, 1e-3, |t, x| s.derivative(t, x, &u, &Loads::ZERO));
        }
        let e =
            [0.000211231276003853, 1.65438664313005e-05, 0.0228140579867313, 0.000489820849861251, -0.0180706992731799];
        for i in 0..5 {
            close(&format!("x(20 s)[{i}]"), x[i], e[i], 1e-9);
        }
        // the loads are the row's excitation: F3(t) = 0.05 Re(F3_hat e^{i w_e t})
        let w = s.encounter_frequency(43);
        let f = s.wave_loads(0.3);
        close("F3(0.3 s)", f[0], 0.05 * (4498.707 * (w * 0.3).cos() - 5108.3682 * (w * 0.3).sin()), 1e-12);
        // public pose and the domain
        assert_eq!(s.eta(&x), [0.0, 0.0, -x[0], 0.0, x[1], 0.0]);
        let mut out = SesState::zeros();
        out[4] = -1.0;
        assert!(s.check_domain(&out, &[0.0; 3]).unwrap_err().contains("collapsed"));
        out[4] = 0.0;
        out[0] = -0.7;
        assert!(s.check_domain(&out, &[0.0; 3]).unwrap_err().contains("cushion height"));
    }
}
