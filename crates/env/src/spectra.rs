//! Wave spectra S(ω) (one-sided, m²·s), spectral moments and period relations
//! (environment.md §2; Fossen 1994 §3.2).

use crate::error::{EnvError, EnvResult};
use crate::quadrature::integrate;

/// Gravity used by the wind-speed forms (m/s²).
pub const G: f64 = 9.81;

/// Γ(3/4).
const GAMMA_3_4: f64 = 1.2254167024651776;

/// Bretschneider's two-parameter shape S(ω) = A ω⁻⁵ exp(−B ω⁻⁴) (environment.md §2.2);
/// S = 0 for ω ≤ 0.
#[inline]
pub fn bretschneider(a: f64, b: f64, w: f64) -> f64 {
    if w <= 0.0 {
        return 0.0;
    }
    let w4 = w * w * w * w;
    a / (w4 * w) * (-b / w4).exp()
}

/// Pierson–Moskowitz constants (A, B) for the mean wind speed V at 19.5 m (m/s), §2.3:
/// A = 8.1·10⁻³ g², B = 0.74 (g/V)⁴.
pub fn pierson_moskowitz(v: f64) -> (f64, f64) {
    (8.1e-3 * G * G, 0.74 * (G / v).powi(4))
}

/// The period a modified-PM / ITTC spectrum is given by (§2.4).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SpectrumPeriod {
    /// Peak (modal) period Tp (s).
    Peak(f64),
    /// Mean period T1 = 2π m0/m1 (s).
    Mean(f64),
    /// Zero-crossing period Tz = 2π √(m0/m2) (s).
    ZeroCrossing(f64),
}

/// (A, B) of the modified Pierson–Moskowitz (ITTC) spectrum from H_s (m) and a period, with the
/// exact constants that make m0 = H_s²/16 (§2.4); `ittc_rounded` selects the legacy constants
/// (487, 1949), (173, 691), (123, 495).
pub fn modified_pm(hs: f64, period: SpectrumPeriod, ittc_rounded: bool) -> (f64, f64) {
    let two_pi = 2.0 * std::f64::consts::PI;
    let (b, t) = match period {
        SpectrumPeriod::Peak(t) => (if ittc_rounded { 1949.0 } else { 1.25 * two_pi.powi(4) }, t),
        SpectrumPeriod::Mean(t) => (if ittc_rounded { 691.0 } else { (two_pi / GAMMA_3_4).powi(4) }, t),
        SpectrumPeriod::ZeroCrossing(t) => (if ittc_rounded { 495.0 } else { 16.0 * std::f64::consts::PI.powi(3) }, t),
    };
    let t4 = t.powi(4);
    let a = if ittc_rounded {
        let a_c = match period {
            SpectrumPeriod::Peak(_) => 487.0,
            SpectrumPeriod::Mean(_) => 173.0,
            SpectrumPeriod::ZeroCrossing(_) => 123.0,
        };
        a_c * hs * hs / t4
    } else {
        match period {
            SpectrumPeriod::Peak(_) => 5.0 / 16.0 * hs * hs * (two_pi / t).powi(4),
            _ => b / t4 * hs * hs / 4.0,
        }
    };
    (a, b / t4)
}

/// JONSWAP normalisation A_γ (§2.5).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum JonswapNormalisation {
    /// A_γ = 1/I(γ), so that m0 = H_s²/16 exactly (default).
    #[default]
    Exact,
    /// DNV's approximation A_γ = 1 − 0.287 ln γ.
    Dnv,
}

#[inline]
fn jonswap_r(x: f64) -> f64 {
    let sigma = if x <= 1.0 { 0.07 } else { 0.09 };
    (-(x - 1.0) * (x - 1.0) / (2.0 * sigma * sigma)).exp()
}

/// I(γ) = 5 ∫₀^∞ x⁻⁵ exp(−1.25 x⁻⁴) γ^{r̂(x)} dx (§2.5), by adaptive quadrature on [0.05, 1],
/// [1, 3] and, with x = 1/t, the tail (3, ∞). I(1) = 1.
pub fn jonswap_integral(gamma: f64) -> f64 {
    let f = |x: f64| 5.0 * x.powi(-5) * (-1.25 * x.powi(-4)).exp() * gamma.powf(jonswap_r(x));
    let tail = |t: f64| {
        if t <= 0.0 {
            0.0
        } else {
            5.0 * t * t * t * (-1.25 * t.powi(4)).exp() * gamma.powf(jonswap_r(1.0 / t))
        }
    };
    let tol = 1e-15;
    integrate(&f, 0.05, 1.0, tol) + integrate(&f, 1.0, 3.0, tol) + integrate(&tail, 0.0, 1.0 / 3.0, tol)
}

/// A_γ for `normalisation`.
pub fn jonswap_normalisation(gamma: f64, normalisation: JonswapNormalisation) -> f64 {
    match normalisation {
        JonswapNormalisation::Exact => 1.0 / jonswap_integral(gamma),
        JonswapNormalisation::Dnv => 1.0 - 0.287 * gamma.ln(),
    }
}

/// DNV rule for the peak enhancement from H_s (m) and Tp (s): R = Tp/√H_s; γ = 5 for R ≤ 3.6,
/// exp(5.75 − 1.15 R) for 3.6 < R < 5, 1 for R ≥ 5.
pub fn dnv_gamma(hs: f64, tp: f64) -> f64 {
    let r = tp / hs.sqrt();
    if r <= 3.6 {
        5.0
    } else if r < 5.0 {
        (5.75 - 1.15 * r).exp()
    } else {
        1.0
    }
}

/// The largest H_s (m) a [`Jonswap`] accepts: beyond any sea (the highest measured are about
/// 30 m), and the spectrum's integrals stay far from overflow.
pub const JONSWAP_HS_MAX: f64 = 100.0;
/// The T_p (s) a [`Jonswap`] accepts: from a model basin's ripples to beyond the longest swell,
/// where the spectrum's integrals (moments, band energies, fits) are well scaled; a T_p of
/// 10³⁰⁰ s would put ω_p in the subnormal range and no integral could meet its tolerance.
pub const JONSWAP_TP_RANGE: [f64; 2] = [0.1, 1000.0];

/// A JONSWAP spectrum (§2.5) with its normalisation evaluated once.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Jonswap {
    /// Significant wave height H_s (m).
    pub hs: f64,
    /// Peak period Tp (s).
    pub tp: f64,
    /// Peak enhancement γ ≥ 1.
    pub gamma: f64,
    a_gamma: f64,
}

impl Jonswap {
    /// JONSWAP(H_s, Tp, γ) with `normalisation`; errors unless H_s > 0, Tp > 0 and 1 ≤ γ ≤ 20.
    pub fn new(hs: f64, tp: f64, gamma: f64, normalisation: JonswapNormalisation) -> EnvResult<Self> {
        if !(hs > 0.0 && hs <= JONSWAP_HS_MAX) {
            return Err(EnvError::param("hs", format!("hs = {hs}: allowed (0, {JONSWAP_HS_MAX}] m")));
        }
        if !(JONSWAP_TP_RANGE[0]..=JONSWAP_TP_RANGE[1]).contains(&tp) {
            let [lo, hi] = JONSWAP_TP_RANGE;
            return Err(EnvError::param("tp", format!("tp = {tp}: allowed [{lo}, {hi}] s")));
        }
        if !(1.0..=20.0).contains(&gamma) {
            return Err(EnvError::param("gamma", format!("gamma = {gamma}: allowed [1, 20]")));
        }
        Ok(Jonswap { hs, tp, gamma, a_gamma: jonswap_normalisation(gamma, normalisation) })
    }

    /// Peak frequency ω_p = 2π/Tp (rad/s).
    pub fn peak_frequency(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.tp
    }

    /// The normalisation A_γ in use.
    pub fn a_gamma(&self) -> f64 {
        self.a_gamma
    }

    /// S(ω) = A_γ (5/16) H_s² ω_p⁴ ω⁻⁵ exp(−(5/4)(ω_p/ω)⁴) γ^{r(ω)} (m²·s); 0 for ω ≤ 0.
    pub fn density(&self, w: f64) -> f64 {
        if w <= 0.0 {
            return 0.0;
        }
        let wp = self.peak_frequency();
        let x = w / wp;
        self.a_gamma * 5.0 / 16.0
            * self.hs
            * self.hs
            * wp.powi(4)
            * w.powi(-5)
            * (-1.25 * x.powi(-4)).exp()
            * self.gamma.powf(jonswap_r(x))
    }
}

/// Fetch-limited JONSWAP (Hasselmann et al. 1973; environment.md §2.5, MSS type 6): from the
/// wind speed U10 at 10 m (m/s) and the fetch F (m), with x̃ = g F/U10²,
/// ω_p = 2π·3.5 (g/U10) x̃^−0.33, α = 0.076 x̃^−0.22 and γ = 3.3:
/// S(ω) = α g² ω⁻⁵ exp(−1.25 (ω_p/ω)⁴) γ^{r(ω)} — not normalised; H_s is an output
/// ([`FetchLimitedJonswap::significant_height`], m0 = α g² I(γ)/(5 ω_p⁴) exactly).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FetchLimitedJonswap {
    /// Wind speed U10 (m/s).
    pub u10: f64,
    /// Fetch F (m).
    pub fetch: f64,
    /// Phillips constant α = 0.076 x̃^−0.22.
    pub alpha: f64,
    /// Peak frequency ω_p (rad/s).
    pub peak_frequency: f64,
}

impl FetchLimitedJonswap {
    /// Peak enhancement of the fetch-limited form.
    pub const GAMMA: f64 = 3.3;

    /// The spectrum for wind speed `u10` (m/s, > 0) over fetch `fetch` (m, > 0).
    pub fn new(u10: f64, fetch: f64) -> EnvResult<Self> {
        if !(u10 > 0.0 && u10.is_finite()) {
            return Err(EnvError::param("u10", format!("u10 = {u10}: must be > 0")));
        }
        if !(fetch > 0.0 && fetch.is_finite()) {
            return Err(EnvError::param("fetch", format!("fetch = {fetch}: must be > 0")));
        }
        let x = G * fetch / (u10 * u10);
        Ok(FetchLimitedJonswap {
            u10,
            fetch,
            alpha: 0.076 * x.powf(-0.22),
            peak_frequency: 2.0 * std::f64::consts::PI * 3.5 * (G / u10) * x.powf(-0.33),
        })
    }

    /// S(ω) (m²·s); 0 for ω ≤ 0.
    pub fn density(&self, w: f64) -> f64 {
        if w <= 0.0 {
            return 0.0;
        }
        let x = w / self.peak_frequency;
        self.alpha * G * G * w.powi(-5) * (-1.25 * x.powi(-4)).exp() * Self::GAMMA.powf(jonswap_r(x))
    }

    /// Peak period Tp = 2π/ω_p (s).
    pub fn peak_period(&self) -> f64 {
        2.0 * std::f64::consts::PI / self.peak_frequency
    }

    /// H_s = 4√m0 with m0 = α g² I(3.3)/(5 ω_p⁴) (m).
    pub fn significant_height(&self) -> f64 {
        4.0 * (self.alpha * G * G * jonswap_integral(Self::GAMMA) / (5.0 * self.peak_frequency.powi(4))).sqrt()
    }

    /// The same sea as a normalised [`Jonswap`] (H_s, Tp, γ = 3.3, exact A_γ): identical S(ω).
    pub fn as_jonswap(&self) -> Jonswap {
        Jonswap {
            hs: self.significant_height(),
            tp: self.peak_period(),
            gamma: Self::GAMMA,
            a_gamma: 1.0 / jonswap_integral(Self::GAMMA),
        }
    }
}

/// DNV's polynomial period ratios for JONSWAP, γ in 1…7 (environment.md §2.5; DNV-RP-C205):
/// (Tz/Tp, T1/Tp) = (0.6673 + 0.05037γ − 0.006230γ² + 0.0003341γ³,
/// 0.7303 + 0.04936γ − 0.006556γ² + 0.0003610γ³). Approximations of the exact moment ratios.
pub fn dnv_period_ratios(gamma: f64) -> (f64, f64) {
    let g = gamma;
    (0.6673 + g * (0.05037 + g * (-0.006230 + g * 0.0003341)), 0.7303 + g * (0.04936 + g * (-0.006556 + g * 0.0003610)))
}

/// Spectral moment m_n = ∫ ω^n S(ω) dω over (0, ∞) for a spectrum peaking at `w_peak`, by
/// adaptive quadrature on [0.05 ω_p, 3 ω_p] and the tail (3 ω_p, ∞) mapped to t = 1/ω.
/// `n` < 4 for the ω⁻⁵ tails (m4 diverges).
pub fn spectral_moment(s: &dyn Fn(f64) -> f64, n: i32, w_peak: f64) -> f64 {
    let f = |w: f64| w.powi(n) * s(w);
    let tail = |t: f64| if t <= 0.0 { 0.0 } else { (1.0 / t).powi(n) * s(1.0 / t) / (t * t) };
    let scale = s(w_peak).abs().max(1e-300) * w_peak.powi(n + 1);
    let tol = 1e-15 * scale;
    integrate(&f, 0.05 * w_peak, w_peak, tol)
        + integrate(&f, w_peak, 3.0 * w_peak, tol)
        + integrate(&tail, 0.0, 1.0 / (3.0 * w_peak), tol)
}

/// (H_s, T1, Tz) from the moments: H_s = 4√m0, T1 = 2π m0/m1, Tz = 2π√(m0/m2).
pub fn wave_statistics(s: &dyn Fn(f64) -> f64, w_peak: f64) -> (f64, f64, f64) {
    let m0 = spectral_moment(s, 0, w_peak);
    let m1 = spectral_moment(s, 1, w_peak);
    let m2 = spectral_moment(s, 2, w_peak);
    let two_pi = 2.0 * std::f64::consts::PI;
    (4.0 * m0.sqrt(), two_pi * m0 / m1, two_pi * (m0 / m2).sqrt())
}

/// cos-2s spreading constant K(s) = Γ(s + 1)/(√π Γ(s + ½)) (§2.7), computed as
/// 1/∫_{−π/2}^{π/2} cos^{2s}u du by adaptive quadrature (any real s > 0).
pub fn spreading_constant(s: f64) -> f64 {
    let pi = std::f64::consts::PI;
    1.0 / integrate(&|u: f64| u.cos().max(0.0).powf(2.0 * s), -pi / 2.0, pi / 2.0, 1e-15)
}

/// Weights of `m` equal direction bins over [−π/2, π/2] for the cos-2s law (Σ w = 1).
pub fn spreading_weights(s: f64, m: usize) -> Vec<f64> {
    let pi = std::f64::consts::PI;
    let k = spreading_constant(s);
    let du = pi / m as f64;
    (0..m)
        .map(|j| {
            let lo = -pi / 2.0 + j as f64 * du;
            if s == 1.0 {
                let w = |u: f64| (u + (2.0 * u).sin() / 2.0) / pi;
                w(lo + du) - w(lo)
            } else {
                k * integrate(&|u: f64| u.cos().max(0.0).powf(2.0 * s), lo, lo + du, 1e-15)
            }
        })
        .collect()
}

#[cfg(test)]
mod tests {
    use super::*;

    use vesselsim_core::test_support::rel_err as rel;

    #[test]
    fn jonswap_rejects_seas_outside_its_range() {
        for (hs, tp) in
            [(0.0, 9.0), (-1.0, 9.0), (f64::NAN, 9.0), (101.0, 9.0), (3.0, 1e300), (3.0, 0.05), (3.0, f64::INFINITY)]
        {
            let e = Jonswap::new(hs, tp, 3.3, JonswapNormalisation::Exact).unwrap_err().to_string();
            assert!(e.contains("allowed"), "{hs} {tp}: {e}");
        }
        for (hs, tp) in [(100.0, 9.0), (0.01, 0.1), (3.0, 1000.0)] {
            let j = Jonswap::new(hs, tp, 3.3, JonswapNormalisation::Exact).unwrap();
            // the range's ends are well scaled: m0 = Hs²/16
            let m0 = spectral_moment(&|w| j.density(w), 0, j.peak_frequency());
            assert!(rel(m0, hs * hs / 16.0) < 1e-9, "{hs} {tp}: m0 {m0}");
        }
    }

    #[test]
    fn pierson_moskowitz_spot_values() {
        let (a, b) = pierson_moskowitz(15.0);
        assert!(rel(a, 0.77951241) < 1e-12 && rel(b, 0.13537632272544) < 1e-12);
        for (w, e) in [(0.4, 0.384515715911049), (0.8, 1.70936590510602), (1.2, 0.293469928395545)] {
            assert!(rel(bretschneider(a, b, w), e) < 1e-10, "S({w})");
        }
        let wp = (0.8 * b).powf(0.25);
        assert!(rel(wp, 0.573664763753948) < 1e-12);
        let m0 = spectral_moment(&|w| bretschneider(a, b, w), 0, wp);
        assert!(rel(m0, 1.43952870469999) < 1e-10, "{m0}");
        assert!(rel(m0, a / (4.0 * b)) < 1e-10);
    }

    #[test]
    fn modified_pm_spot_values_and_periods() {
        let (a, b) = modified_pm(3.0, SpectrumPeriod::Peak(9.0), false);
        assert!(rel(a, 0.668100761550085) < 1e-12 && rel(b, 0.296933671800038) < 1e-12);
        for (w, e) in
            [(0.4, 5.98649560774405e-4), (0.6, 0.869060068546037), (0.8, 0.98754398465702), (1.2, 0.232673001115371)]
        {
            assert!(rel(bretschneider(a, b, w), e) < 1e-10, "S({w})");
        }
        let wp = 2.0 * std::f64::consts::PI / 9.0;
        let s = |w: f64| bretschneider(a, b, w);
        assert!(rel(spectral_moment(&s, 0, wp), 0.5625) < 1e-10);
        assert!(rel(spectral_moment(&s, 1, wp), 0.508828213938442) < 1e-10);
        assert!(rel(spectral_moment(&s, 2, wp), 0.543284340825137) < 1e-10);
        let (hs, t1, tz) = wave_statistics(&s, wp);
        assert!(rel(hs, 3.0) < 1e-10 && rel(t1, 6.94594293019313) < 1e-10 && rel(tz, 6.39333612887095) < 1e-10);
        let (a, b) = modified_pm(3.0, SpectrumPeriod::Mean(7.0), false);
        assert!(rel(bretschneider(a, b, 0.8), 0.978818682517438) < 1e-10);
        let (a, b) = modified_pm(3.0, SpectrumPeriod::ZeroCrossing(6.5), false);
        assert!(rel(bretschneider(a, b, 1.2), 0.219778610757242) < 1e-10);
        let (a, b) = modified_pm(3.0, SpectrumPeriod::Peak(9.0), true);
        assert!(rel(bretschneider(a, b, 0.8), 0.987151233062035) < 1e-10);
        // every H_s-parameterised exact form integrates to H_s²/16 (spec §8.8: within 1e-9 H_s²)
        for hs in [0.5, 3.0, 8.0] {
            for p in [SpectrumPeriod::Peak(7.0), SpectrumPeriod::Mean(6.0), SpectrumPeriod::ZeroCrossing(5.5)] {
                let (a, b) = modified_pm(hs, p, false);
                let wp = (0.8 * b).powf(0.25);
                let m0 = spectral_moment(&|w| bretschneider(a, b, w), 0, wp);
                assert!((m0 - hs * hs / 16.0).abs() <= 1e-9 * hs * hs, "{hs} {p:?}: {m0}");
            }
        }
    }

    #[test]
    fn jonswap_spot_values() {
        for (g, i) in
            [(2.0, 1.24562446917554), (3.3, 1.52494860967129), (5.0, 1.85842563933876), (7.0, 2.22516923569822)]
        {
            assert!(rel(jonswap_integral(g), i) < 1e-12, "I({g}) = {}", jonswap_integral(g));
        }
        assert!(rel(jonswap_integral(1.0), 1.0) < 1e-12);
        let exact = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let dnv = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Dnv).unwrap();
        let wp = exact.peak_frequency();
        let rows = [
            (0.4, 3.93518851360135e-4, 3.92570321976891e-4),
            (0.6, 0.669720044320171, 0.668105765516528),
            (wp, 2.50376681565963, 2.49773178992901),
            (0.8, 0.894658021474548, 0.89250155700432),
            (1.2, 0.152946259773709, 0.152577601395715),
        ];
        for (w, ed, ee) in rows {
            assert!(rel(dnv.density(w), ed) < 1e-10, "dnv S({w})");
            assert!(rel(exact.density(w), ee) < 1e-10, "exact S({w})");
        }
        assert!(rel(spectral_moment(&|w| dnv.density(w), 0, wp), 0.563859113891716) < 1e-10);
        let (hs, t1, tz) = wave_statistics(&|w| exact.density(w), wp);
        assert!(
            rel(hs, 3.0) < 1e-10 && rel(t1, 7.50895167050969) < 1e-9 && rel(tz, 6.99659286848446) < 1e-9,
            "{hs} {t1} {tz}"
        );
        for (g, e) in
            [(2.0, 0.80281017653891), (3.3, 0.65575980308973), (5.0, 0.538089864255106), (7.0, 0.449404020133425)]
        {
            assert!(rel(jonswap_normalisation(g, JonswapNormalisation::Exact), e) < 1e-12);
        }
        // exact normalisation: m0 = H_s²/16 for several (H_s, Tp, γ)
        for (hs, tp, g) in [(1.0, 5.0, 1.0), (3.0, 9.0, 3.3), (6.0, 12.0, 5.0), (2.5, 7.0, 7.0)] {
            let j = Jonswap::new(hs, tp, g, JonswapNormalisation::Exact).unwrap();
            let m0 = spectral_moment(&|w| j.density(w), 0, j.peak_frequency());
            assert!((m0 / (hs * hs / 16.0) - 1.0).abs() < 1e-9, "{hs} {tp} {g}: {m0}");
        }
        assert!(Jonswap::new(3.0, 9.0, 0.5, JonswapNormalisation::Exact).unwrap_err().to_string().contains("gamma"));
    }

    #[test]
    fn dnv_gamma_rule() {
        assert_eq!(dnv_gamma(3.0, 9.0), 1.0);
        assert!(rel(dnv_gamma(4.0, 8.0), 3.15819290968977) < 1e-12);
        assert_eq!(dnv_gamma(9.0, 10.0), 5.0);
        assert!(rel(dnv_gamma(2.0, 6.0), 2.38921105709221) < 1e-12);
    }

    #[test]
    fn spreading() {
        // K(1) = 2/pi (spec value 0.636619772367581)
        for (s, k) in [(1.0, std::f64::consts::FRAC_2_PI), (2.0, 0.848826363156775), (5.0, 1.2934496962389)] {
            assert!(rel(spreading_constant(s), k) < 1e-12, "K({s}) = {}", spreading_constant(s));
        }
        let w = spreading_weights(1.0, 5);
        let e = [0.0486346542718686, 0.257816417349268, 0.387097856757728, 0.257816417349268, 0.0486346542718686];
        for j in 0..5 {
            assert!(rel(w[j], e[j]) < 1e-12);
        }
        for s in [1.0, 2.0, 3.5] {
            for m in [1, 5, 9] {
                assert!((spreading_weights(s, m).iter().sum::<f64>() - 1.0).abs() < 1e-12, "s {s} M {m}");
            }
        }
    }
}

/// One system (wind sea or swell) of the Torsethaugen (1996) spectrum (§2.6.1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TorsethaugenSystem {
    /// Significant height H_j (m).
    pub h: f64,
    /// Peak period T_j (s).
    pub t: f64,
    /// Peak enhancement γ_j (≥ 1).
    pub gamma: f64,
    /// High-frequency exponent N_j.
    pub n: f64,
    /// Exponent M_j.
    pub m: f64,
    /// G0(N, M).
    pub g0: f64,
    /// A_γ (parametric, or 1/I_j with exact normalisation).
    pub a_gamma: f64,
}

fn gamma_fn(x: f64) -> f64 {
    // Lanczos approximation (g = 7, n = 9), accurate to ~1e-15 for x > 0.5
    const C: [f64; 9] = [
        0.999_999_999_999_809_9,
        676.520_368_121_885_1,
        -1_259.139_216_722_402_8,
        771.323_428_777_653_1,
        -176.615_029_162_140_6,
        12.507_343_278_686_905,
        -0.138_571_095_265_720_12,
        9.984_369_578_019_572e-6,
        1.505_632_735_149_311_6e-7,
    ];
    if x < 0.5 {
        return std::f64::consts::PI / ((std::f64::consts::PI * x).sin() * gamma_fn(1.0 - x));
    }
    let x = x - 1.0;
    let mut a = C[0];
    let t = x + 7.5;
    for (i, c) in C.iter().enumerate().skip(1) {
        a += c / (x + i as f64);
    }
    (2.0 * std::f64::consts::PI).sqrt() * t.powf(x + 0.5) * (-t).exp() * a
}

impl TorsethaugenSystem {
    fn new(h: f64, t: f64, gamma: f64, n: f64, m: f64) -> Self {
        let g0 = m * (n / m).powf((n - 1.0) / m) / gamma_fn((n - 1.0) / m);
        let a_gamma = if gamma == 1.0 {
            1.0
        } else {
            let b1m = 2.0 * m.powf(0.28) - 5.3;
            let c1m = -1.45 * m.powf(0.1) + 0.96;
            let a2m = 2.2 * m.powf(-3.3) + 0.57;
            let b2m = -0.58 * m.powf(0.37) + 0.53;
            let c2m = -1.04 * m.powf(-1.9) + 0.94;
            let f1 = 4.1 * (n - b1m).powf(c1m);
            let f2 = a2m * n.powf(b2m) + c2m;
            (1.0 + f1 * gamma.ln().powf(f2)) / gamma
        };
        TorsethaugenSystem { h, t, gamma, n, m, g0, a_gamma }
    }

    /// S_j(f) (m²/Hz) at frequency f (Hz).
    fn density_hz(&self, f: f64) -> f64 {
        if self.h == 0.0 || f <= 0.0 {
            return 0.0;
        }
        let fnn = f * self.t;
        let sigma = if fnn < 1.0 { 0.07 } else { 0.09 };
        self.h * self.h * self.t / 16.0
            * self.g0
            * self.a_gamma
            * fnn.powf(-self.n)
            * (-(self.n / self.m) * fnn.powf(-self.m)).exp()
            * self.gamma.powf((-(fnn - 1.0) * (fnn - 1.0) / (2.0 * sigma * sigma)).exp())
    }

    /// 1/I_j: the normalisation that makes this system's m0 = H_j²/16 exactly.
    fn exact_a_gamma(&self) -> f64 {
        let f = |x: f64| {
            let sigma = if x < 1.0 { 0.07 } else { 0.09 };
            self.g0
                * x.powf(-self.n)
                * (-(self.n / self.m) * x.powf(-self.m)).exp()
                * self.gamma.powf((-(x - 1.0) * (x - 1.0) / (2.0 * sigma * sigma)).exp())
        };
        let tail = |t: f64| if t <= 0.0 { 0.0 } else { f(1.0 / t) / (t * t) };
        let i =
            integrate(&f, 0.05, 1.0, 1e-15) + integrate(&f, 1.0, 3.0, 1e-15) + integrate(&tail, 0.0, 1.0 / 3.0, 1e-15);
        1.0 / i
    }
}

/// The Torsethaugen (1996) two-peak spectrum (§2.6.1, MSS-compatible), optionally with the
/// exact per-system normalisation (m0 = H_s²/16).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Torsethaugen {
    /// Wind sea.
    pub wind: TorsethaugenSystem,
    /// Swell.
    pub swell: TorsethaugenSystem,
}

impl Torsethaugen {
    /// From H_s (m) and the primary peak period Tp (s).
    pub fn new(hs: f64, tp: f64, exact: bool) -> EnvResult<Self> {
        if !(hs > 0.0 && tp > 0.0 && hs.is_finite() && tp.is_finite()) {
            return Err(EnvError::param("hs", format!("hs = {hs}, tp = {tp}: must be > 0")));
        }
        let (af, ae, au, a10, a1, kg, kg0, kg1, r, k0, k00, m0, b1) =
            (6.6, 2.0, 25.0, 0.7, 0.5, 35.0, 3.5, 1.0, 0.857, 0.5, 3.2, 4.0, 2.0);
        let (a20, a2, a3, s0, s1, b2, b3) = (0.6, 0.3, 6.0, 0.08, 3.0, 0.7, 3.0);
        let tf = af * hs.powf(1.0 / 3.0);
        let n = k0 * hs.sqrt() + k00;
        let (wind, swell) = if tp < tf {
            let tl = ae * hs.sqrt();
            let el = (tf - tp) / (tf - tl);
            let rw = (1.0 - a10) * (-(el / a1) * (el / a1)).exp() + a10;
            let hw = rw * hs;
            let sp = 2.0 * std::f64::consts::PI * hw / (G * tp * tp);
            let gw = (kg * (1.0 + kg0 * (-hs / kg1).exp()) * sp.powf(r)).max(1.0);
            let hsw = (1.0 - rw * rw).sqrt() * hs;
            (TorsethaugenSystem::new(hw, tp, gw, n, m0), TorsethaugenSystem::new(hsw, tf + b1, 1.0, n, 4.0))
        } else {
            let eu = (tp - tf) / (au - tf);
            let rs = (1.0 - a20) * (-(eu / a2) * (eu / a2)).exp() + a20;
            let hsw = rs * hs;
            let sf = 2.0 * std::f64::consts::PI * hs / (G * tf * tf);
            let gsw = (kg * (1.0 + kg0 * (-hs / kg1).exp()) * sf.powf(r) * (1.0 + a3 * eu)).max(1.0);
            let hw = (1.0 - rs * rs).sqrt() * hs;
            let mw = m0 * (1.0 - b2 * (-hs / b3).exp());
            let s4 = s0 * (1.0 - (-hs / s1).exp());
            let g0w = mw * (n / mw).powf((n - 1.0) / mw) / gamma_fn((n - 1.0) / mw);
            let tw = (g0w * hw * hw / (16.0 * s4 * 0.4f64.powf(n))).powf(1.0 / (n - 1.0));
            (TorsethaugenSystem::new(hw, tw, 1.0, n, mw), TorsethaugenSystem::new(hsw, tp, gsw, n, m0))
        };
        let mut s = Torsethaugen { wind, swell };
        if exact {
            s.wind.a_gamma = s.wind.exact_a_gamma();
            s.swell.a_gamma = s.swell.exact_a_gamma();
        }
        Ok(s)
    }

    /// S(ω) = [S_w(f) + S_sw(f)]/(2π) (m²·s), f = ω/2π.
    pub fn density(&self, w: f64) -> f64 {
        let f = w / (2.0 * std::f64::consts::PI);
        (self.wind.density_hz(f) + self.swell.density_hz(f)) / (2.0 * std::f64::consts::PI)
    }
}

#[cfg(test)]
mod torsethaugen_tests {
    use super::*;

    use vesselsim_core::test_support::rel_err as rel;

    fn m0(t: &Torsethaugen) -> f64 {
        let f = |w: f64| t.density(w);
        let tail = |x: f64| if x <= 0.0 { 0.0 } else { f(1.0 / x) / (x * x) };
        integrate(&f, 0.05, 1.0, 1e-15) + integrate(&f, 1.0, 4.0, 1e-15) + integrate(&tail, 0.0, 0.25, 1e-15)
    }

    #[test]
    fn wind_dominated_spot_values() {
        let t = Torsethaugen::new(4.0, 8.0, false).unwrap();
        let (w, s) = (t.wind, t.swell);
        assert!(rel(w.h, 3.46854936921627) < 1e-12 && w.t == 8.0 && rel(w.gamma, 2.09046415010887) < 1e-12);
        assert!(
            rel(w.n, 4.2) < 1e-14 && rel(w.g0, 3.57250422710494) < 1e-12 && rel(w.a_gamma, 0.841652976159889) < 1e-12
        );
        assert!(rel(s.h, 1.99227640484684) < 1e-12 && rel(s.t, 12.4768469429901) < 1e-12 && s.gamma == 1.0);
        for (om, e) in
            [(0.4, 0.331092130773748), (0.6, 0.910610578621973), (0.8, 2.28115969960219), (1.2, 0.444660006608511)]
        {
            assert!(rel(t.density(om), e) < 1e-11, "S({om}) = {}", t.density(om));
        }
        assert!(rel(m0(&t), 1.02907298652647) < 1e-9, "{}", m0(&t));
        let x = Torsethaugen::new(4.0, 8.0, true).unwrap();
        assert!(rel(x.wind.a_gamma, 0.810322168581583) < 1e-10 && rel(m0(&x), 1.0) < 1e-9);
    }

    #[test]
    fn swell_dominated_spot_values() {
        let t = Torsethaugen::new(4.0, 14.0, false).unwrap();
        let (w, s) = (t.wind, t.swell);
        assert!(rel(w.h, 2.35667799781328) < 1e-12 && rel(w.t, 9.0280400890986) < 1e-12 && w.gamma == 1.0);
        assert!(rel(w.m, 3.26192801327596) < 1e-12 && rel(w.g0, 4.13310119704107) < 1e-12);
        assert!(rel(s.h, 3.23203787332741) < 1e-12 && s.t == 14.0 && rel(s.gamma, 3.65315453914758) < 1e-12);
        assert!(rel(s.a_gamma, 0.678252275528642) < 1e-12);
        for (om, e) in
            [(0.4, 1.60355884852471), (0.6, 1.22629136100254), (0.8, 0.787377844218791), (1.2, 0.223723391812604)]
        {
            assert!(rel(t.density(om), e) < 1e-11, "S({om}) = {}", t.density(om));
        }
        assert!(rel(m0(&t), 1.0220721571846) < 1e-9);
        let x = Torsethaugen::new(4.0, 14.0, true).unwrap();
        assert!(rel(x.swell.a_gamma, 0.656072175527889) < 1e-10 && rel(m0(&x), 1.0) < 1e-9);
    }

    #[test]
    fn gamma_function() {
        assert!(rel(gamma_fn(0.75), GAMMA_3_4) < 1e-14);
        assert!(rel(gamma_fn(5.0), 24.0) < 1e-14);
        assert!(rel(gamma_fn(0.5), std::f64::consts::PI.sqrt()) < 1e-14);
    }
}

/// The simplified Torsethaugen & Haver (2004) two-peak spectrum (§2.6.2): wind sea and swell with
/// the exact ω⁻⁴ normaliser 3.26/16 (≈ 4/Γ(3/4)/16) and A_γ = (1 + 1.1 (ln γ₁)^1.19)/γ₁ on the
/// primary system.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct TorsethaugenHaver {
    /// Primary (H1 m, T1 s, γ1).
    pub primary: (f64, f64, f64),
    /// Secondary (H2 m, T2 s); γ2 = 1.
    pub secondary: (f64, f64),
    a_gamma: f64,
}

impl TorsethaugenHaver {
    /// From H_s (m) and the peak period Tp (s).
    pub fn new(hs: f64, tp: f64) -> EnvResult<Self> {
        if !(hs > 0.0 && tp > 0.0 && hs.is_finite() && tp.is_finite()) {
            return Err(EnvError::param("hs", format!("hs = {hs}, tp = {tp}: must be > 0")));
        }
        let (af, ae, au, a10, a1, kg, b1, a20, a2, a3) = (6.6, 2.0, 25.0, 0.7, 0.5, 35.0, 2.0, 0.6, 0.3, 6.0);
        let tf = af * hs.powf(1.0 / 3.0);
        let two_pi = 2.0 * std::f64::consts::PI;
        let (primary, secondary) = if tp <= tf {
            let el = ((tf - tp) / (tf - ae * hs.sqrt())).min(1.0);
            let rw = a10 + (1.0 - a10) * (-(el / a1) * (el / a1)).exp();
            let h1 = rw * hs;
            let g1 = (kg * (two_pi * h1 / (G * tp * tp)).powf(0.857)).max(1.0);
            let h2 = (1.0 - rw * rw).sqrt() * hs;
            ((h1, tp, g1), (h2, tf + b1))
        } else {
            let eu = ((tp - tf) / (au - tf)).min(1.0);
            let rs = a20 + (1.0 - a20) * (-(eu / a2) * (eu / a2)).exp();
            let h1 = rs * hs;
            let g1 = (kg * (two_pi * hs / (G * tf * tf)).powf(0.857) * (1.0 + a3 * eu)).max(1.0);
            let h2 = (1.0 - rs * rs).sqrt() * hs;
            ((h1, tp, g1), (h2, af * h2.powf(1.0 / 3.0)))
        };
        let g1 = primary.2;
        let a_gamma = (1.0 + 1.1 * g1.ln().powf(1.19)) / g1;
        Ok(TorsethaugenHaver { primary, secondary, a_gamma })
    }

    /// A_γ of the primary system.
    pub fn a_gamma(&self) -> f64 {
        self.a_gamma
    }

    /// S(ω) (m²·s).
    pub fn density(&self, w: f64) -> f64 {
        if w <= 0.0 {
            return 0.0;
        }
        let two_pi = 2.0 * std::f64::consts::PI;
        let (h1, t1, g1) = self.primary;
        let (h2, t2) = self.secondary;
        let w1 = two_pi / t1;
        let w2 = two_pi / t2;
        let sigma = if w <= w1 { 0.07 } else { 0.09 };
        let r1 = (-(w - w1) * (w - w1) / (2.0 * sigma * sigma * w1 * w1)).exp();
        let s1 =
            self.a_gamma * (3.26 / 16.0) * h1 * h1 * w1.powi(3) * w.powi(-4) * (-(w1 / w).powi(4)).exp() * g1.powf(r1);
        let s2 = (3.26 / 16.0) * h2 * h2 * w2.powi(3) * w.powi(-4) * (-(w2 / w).powi(4)).exp();
        s1 + s2
    }
}

#[cfg(test)]
mod torsethaugen_haver_tests {
    use super::*;

    use vesselsim_core::test_support::rel_err as rel;

    #[test]
    fn spot_values() {
        let t = TorsethaugenHaver::new(4.0, 8.0).unwrap();
        assert!(rel(t.primary.0, 3.46854936921627) < 1e-12 && rel(t.primary.2, 1.96452856487583) < 1e-12);
        assert!(rel(t.a_gamma(), 0.859940577162187) < 1e-12);
        assert!(rel(t.secondary.0, 1.99227640484684) < 1e-12 && rel(t.secondary.1, 12.4768469429901) < 1e-12);
        for (w, e) in
            [(0.4, 0.327153093581465), (0.6, 0.904393405435407), (0.8, 2.122704287287), (1.2, 0.458220460490399)]
        {
            assert!(rel(t.density(w), e) < 1e-11, "S({w}) = {}", t.density(w));
        }
        let s = TorsethaugenHaver::new(4.0, 14.0).unwrap();
        assert!(rel(s.primary.2, 3.43307798112083) < 1e-12 && rel(s.a_gamma(), 0.70257241658729) < 1e-12);
        assert!(rel(s.secondary.0, 2.35667799781328) < 1e-12 && rel(s.secondary.1, 8.78302295775402) < 1e-12);
        for (w, e) in
            [(0.4, 1.56630315590855), (0.6, 1.18721805784272), (0.8, 0.832539710003357), (1.2, 0.240012676405663)]
        {
            assert!(rel(s.density(w), e) < 1e-11, "S({w}) = {}", s.density(w));
        }
    }
}

#[cfg(test)]
mod period_and_fetch_tests {
    use super::*;

    use vesselsim_core::test_support::rel_err as rel;

    /// (T1/Tp, Tz/Tp) of a spectrum from its numerical moments.
    fn ratios(s: &dyn Fn(f64) -> f64, tp: f64) -> (f64, f64) {
        let (_, t1, tz) = wave_statistics(s, 2.0 * std::f64::consts::PI / tp);
        (t1 / tp, tz / tp)
    }

    #[test]
    fn bretschneider_shape_has_the_universal_period_ratios() {
        // §2.2: T1/Tp = (4/5)^{1/4}/Γ(3/4), Tz/Tp = (4/(5π))^{1/4}, T1/Tz = π^{1/4}/Γ(3/4) for any (A, B)
        for (hs, tp) in [(0.5, 4.0), (3.0, 9.0), (12.0, 16.0)] {
            let (a, b) = modified_pm(hs, SpectrumPeriod::Peak(tp), false);
            let (r1, rz) = ratios(&|w| bretschneider(a, b, w), tp);
            assert!(rel(r1, 0.771771436688126) < 1e-10 && rel(rz, 0.710370680985661) < 1e-10, "{hs} {tp}");
            assert!(rel(r1 / rz, 1.08643481121331) < 1e-10);
        }
        // PM in the wind-speed form: the same shape, ω_p = 0.877163247330196 g/V
        let (a, b) = pierson_moskowitz(15.0);
        let tp = 2.0 * std::f64::consts::PI / (0.877163247330196 * G / 15.0);
        let (r1, rz) = ratios(&|w| bretschneider(a, b, w), tp);
        assert!(rel(r1, 0.771771436688126) < 1e-10 && rel(rz, 0.710370680985661) < 1e-10);
    }

    #[test]
    fn jonswap_period_ratios_and_the_dnv_fits() {
        // §8.1, γ = 3.3: exact T1/Tp = 0.834327963, Tz/Tp = 0.777399208 (quoted to 9 digits)
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let (r1, rz) = ratios(&|w| j.density(w), 9.0);
        assert!(rel(r1, 0.834327963) < 1e-8 && rel(rz, 0.777399208) < 1e-8, "{r1} {rz}");
        let (dz, d1) = dnv_period_ratios(3.3);
        assert!(rel(d1, 0.834766417) < 1e-9 && rel(dz, 0.7776828517) < 1e-10, "{d1} {dz}");
        // the ratios do not depend on H_s, Tp or the normalisation
        let d = Jonswap::new(7.0, 14.0, 3.3, JonswapNormalisation::Dnv).unwrap();
        let (q1, qz) = ratios(&|w| d.density(w), 14.0);
        assert!(rel(q1, r1) < 1e-10 && rel(qz, rz) < 1e-10);
        // γ = 1 is the Bretschneider shape; DNV's cubic fits follow the exact ratios over γ in 1..7
        // to within 0.25 % (their fitting accuracy: 0.22 % at γ = 1, <= 0.11 % for γ in 1.5..7) — a sign
        // or coefficient slip in either is far larger
        let one = Jonswap::new(3.0, 9.0, 1.0, JonswapNormalisation::Exact).unwrap();
        let (o1, oz) = ratios(&|w| one.density(w), 9.0);
        assert!(rel(o1, 0.771771436688126) < 1e-10 && rel(oz, 0.710370680985661) < 1e-10);
        for g in [7.0, 6.0, 5.0, 4.0, 3.3, 2.0, 1.5, 1.0] {
            let j = Jonswap::new(3.0, 9.0, g, JonswapNormalisation::Exact).unwrap();
            let (r1, rz) = ratios(&|w| j.density(w), 9.0);
            let (dz, d1) = dnv_period_ratios(g);
            assert!(rel(d1, r1) < 2.5e-3 && rel(dz, rz) < 2.5e-3, "γ {g}: T1/Tp {d1} vs {r1}, Tz/Tp {dz} vs {rz}");
        }
    }

    #[test]
    fn fetch_limited_jonswap() {
        // U10 = 15 m/s over F = 100 km: x̃ = gF/U10² = 4360
        let f = FetchLimitedJonswap::new(15.0, 1e5).unwrap();
        let x: f64 = 9.81 * 1e5 / 225.0;
        assert!(rel(f.alpha, 0.076 * x.powf(-0.22)) < 1e-15);
        assert!(rel(f.peak_frequency, 2.0 * std::f64::consts::PI * 3.5 * 9.81 / 15.0 * x.powf(-0.33)) < 1e-15);
        // S peaks at ω_p with S(ω_p) = α g² ω_p⁻⁵ e^{−5/4} γ
        let wp = f.peak_frequency;
        let peak = f.alpha * 9.81 * 9.81 * wp.powi(-5) * (-1.25f64).exp() * 3.3;
        assert!(rel(f.density(wp), peak) < 1e-14);
        assert!(f.density(0.99 * wp) < peak && f.density(1.01 * wp) < peak);
        // H_s is an output: the numerical m0 equals α g² I(3.3)/(5 ω_p⁴), I(3.3) = 1.52494860967129 (§2.5)
        let m0 = spectral_moment(&|w| f.density(w), 0, wp);
        assert!(rel(m0, f.alpha * 9.81 * 9.81 * 1.52494860967129 / (5.0 * wp.powi(4))) < 1e-10);
        assert!(rel(f.significant_height(), 4.0 * m0.sqrt()) < 1e-10);
        assert!(f.significant_height() > 2.5 && f.significant_height() < 3.5, "{}", f.significant_height());
        // the equivalent normalised JONSWAP is the same function
        let j = f.as_jonswap();
        for w in [0.4, 0.8, wp, 1.2, 2.0] {
            assert!(rel(j.density(w), f.density(w)) < 1e-12, "{w}");
        }
        // a longer fetch grows a higher, longer sea
        let far = FetchLimitedJonswap::new(15.0, 4e5).unwrap();
        assert!(far.significant_height() > f.significant_height() && far.peak_period() > f.peak_period());
        assert!(FetchLimitedJonswap::new(0.0, 1e5).unwrap_err().to_string().contains("u10"));
        assert!(FetchLimitedJonswap::new(10.0, -1.0).unwrap_err().to_string().contains("fetch"));
    }
}
