//! Linear (shaping-filter) wave model h(s) = K_w s/(s² + 2λω₀s + ω₀²) with exact discretisation
//! (environment.md §4; Fossen 1994 eqs. 3.47, 3.64).

use crate::current::standard_normal;
use crate::error::{EnvError, EnvResult};
use nalgebra::{Matrix2, Vector2};
use vesselsim_core::nalgebra;
use vesselsim_core::rand_core::RngCore;

/// How the driving-noise intensity q_w is chosen (§4.2).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum WaveFilterScaling {
    /// q_w = 1: the textbook model (variance ≈ m0/π).
    Fossen,
    /// q_w = π: the one-sided output spectrum equals |h|².
    OneSided,
    /// q_w chosen so that Var(y) = m0 exactly.
    Variance(f64),
}

/// The second-order wave model ẋ = A x + E w, y = x₂ with A = [0 1; −ω₀² −2λω₀], E = [0 K_w],
/// K_w = 2λω₀σ (σ² = max S), white noise of intensity q_w.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WaveFilter {
    /// ω₀ (rad/s), the (encounter) peak frequency.
    pub omega0: f64,
    /// Relative damping λ.
    pub lambda: f64,
    /// Gain K_w.
    pub kw: f64,
    /// Noise intensity q_w.
    pub qw: f64,
}

impl WaveFilter {
    /// The filter for a spectrum peaking at ω₀ with peak value σ² = S_max, damping λ, scaling.
    pub fn new(omega0: f64, s_max: f64, lambda: f64, scaling: WaveFilterScaling) -> EnvResult<Self> {
        if !(omega0 > 0.0 && s_max > 0.0 && lambda > 0.0) {
            return Err(EnvError::param(
                "omega0",
                format!("omega0 = {omega0}, s_max = {s_max}, lambda = {lambda}: all must be > 0"),
            ));
        }
        let sigma = s_max.sqrt();
        let kw = 2.0 * lambda * omega0 * sigma;
        let qw = match scaling {
            WaveFilterScaling::Fossen => 1.0,
            WaveFilterScaling::OneSided => std::f64::consts::PI,
            WaveFilterScaling::Variance(m0) => m0 / (lambda * omega0 * s_max),
        };
        Ok(WaveFilter { omega0, lambda, kw, qw })
    }

    /// Stationary covariance P∞ = q_w K_w²/(4λω₀) diag(1/ω₀², 1).
    pub fn stationary_covariance(&self) -> Matrix2<f64> {
        let v = self.qw * self.kw * self.kw / (4.0 * self.lambda * self.omega0);
        Matrix2::new(v / (self.omega0 * self.omega0), 0.0, 0.0, v)
    }

    /// Φ = e^{Ah} in closed form for λ < 1, = 1 and > 1 (§4.3).
    pub fn transition(&self, h: f64) -> Matrix2<f64> {
        let (w0, l) = (self.omega0, self.lambda);
        let a = l * w0;
        let e = (-a * h).exp();
        if l < 1.0 {
            let wd = w0 * (1.0 - l * l).sqrt();
            let (s, c) = (wd * h).sin_cos();
            e * Matrix2::new(c + a / wd * s, s / wd, -(w0 * w0 / wd) * s, c - a / wd * s)
        } else if l == 1.0 {
            e * Matrix2::new(1.0 + w0 * h, h, -w0 * w0 * h, 1.0 - w0 * h)
        } else {
            let r = w0 * (l * l - 1.0).sqrt();
            let (s, c) = ((r * h).sinh(), (r * h).cosh());
            e * Matrix2::new(c + a / r * s, s / r, -(w0 * w0 / r) * s, c - a / r * s)
        }
    }

    /// Q_d by Van Loan's block exponential exp([[−A, q_w E Eᵀ], [0, Aᵀ]] h) = [[·, F12], [0, F22]]:
    /// Φ = F22ᵀ, Q_d = Φ F12 (§4.3). The 4×4 exponential by scaling and squaring of a Taylor series.
    pub fn van_loan(&self, h: f64) -> (Matrix2<f64>, Matrix2<f64>) {
        use nalgebra::Matrix4;
        let (w0, l) = (self.omega0, self.lambda);
        let a = Matrix2::new(0.0, 1.0, -w0 * w0, -2.0 * l * w0);
        let mut m = Matrix4::zeros();
        m.fixed_view_mut::<2, 2>(0, 0).copy_from(&(-a * h));
        m[(1, 3)] = self.qw * self.kw * self.kw * h;
        m.fixed_view_mut::<2, 2>(2, 2).copy_from(&(a.transpose() * h));
        let norm = m.abs().max();
        let squarings = if norm > 0.5 { (norm / 0.5).log2().ceil() as u32 } else { 0 };
        let ms = m / 2f64.powi(squarings as i32);
        let mut term = Matrix4::identity();
        let mut e = Matrix4::identity();
        for k in 1..=20 {
            term = term * ms / k as f64;
            e += term;
        }
        for _ in 0..squarings {
            e = e * e;
        }
        let f12 = e.fixed_view::<2, 2>(0, 2).into_owned();
        let phi = e.fixed_view::<2, 2>(2, 2).into_owned().transpose();
        let q = phi * f12;
        (phi, (q + q.transpose()) * 0.5)
    }

    /// (Φ, Q_d, L) of the exact discretisation: Q_d = P∞ − Φ P∞ Φᵀ (Van Loan when ω₀h < 0.01,
    /// where the subtraction would lose digits), L its lower Cholesky factor.
    pub fn discretise(&self, h: f64) -> (Matrix2<f64>, Matrix2<f64>, Matrix2<f64>) {
        let phi = self.transition(h);
        let p = self.stationary_covariance();
        let q = if self.omega0 * h < 0.01 { self.van_loan(h).1 } else { p - phi * p * phi.transpose() };
        let l11 = q[(0, 0)].max(0.0).sqrt();
        let l21 = if l11 > 0.0 { q[(1, 0)] / l11 } else { 0.0 };
        let l22 = (q[(1, 1)] - l21 * l21).max(0.0).sqrt();
        (phi, q, Matrix2::new(l11, 0.0, l21, l22))
    }

    /// One exact step x⁺ = Φx + L n with n ~ N(0, I₂) from `rng`.
    pub fn step(&self, x: &Vector2<f64>, phi: &Matrix2<f64>, l: &Matrix2<f64>, rng: &mut dyn RngCore) -> Vector2<f64> {
        let n = Vector2::new(standard_normal(rng), standard_normal(rng));
        phi * x + l * n
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectra::{Jonswap, JonswapNormalisation};

    use vesselsim_core::test_support::rel_err as rel;

    fn filter(scaling: WaveFilterScaling) -> WaveFilter {
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let w0 = j.peak_frequency();
        WaveFilter::new(w0, j.density(w0), 0.1, scaling).unwrap()
    }

    #[test]
    fn spot_values() {
        let f = filter(WaveFilterScaling::Fossen);
        assert!(rel(f.kw, 0.220668455477248) < 1e-12);
        let p = f.stationary_covariance();
        assert!(rel(p[(0, 0)], 0.357773724796472) < 1e-12 && rel(p[(1, 1)], 0.17437457426397) < 1e-12);
        assert!(rel(filter(WaveFilterScaling::OneSided).stationary_covariance()[(1, 1)], 0.547813881480536) < 1e-12);
        let fv = filter(WaveFilterScaling::Variance(0.5625));
        assert!(rel(fv.qw, 3.22581432742873) < 1e-12 && rel(fv.stationary_covariance()[(1, 1)], 0.5625) < 1e-12);
        let rows = [
            (
                0.05,
                [0.999392242129508, 0.0498157545956458, -0.0242795946074456, 0.992436650633032],
                [2.01785980341596e-6, 6.04204480436933e-5, 2.41682953359521e-3],
                [1.42051392228867e-3, 0.0425342174375498, 0.0246509610476029],
            ),
            (
                0.5,
                [0.941069068030281, 0.473198659223827, -0.230631287390867, 0.874998071074454],
                [1.87995539154162e-3, 5.45177000279335e-3, 0.0218393621426775],
                [0.0433584523656186, 0.125737190913123, 0.0776499901091704],
            ),
            (
                5.0,
                [-0.690005049067419, -0.330547802356632, 0.161104989872071, -0.643851869176582],
                [0.168382673032347, 2.66022924224731e-3, 0.0928024745398207],
                [0.410344578412274, 6.48291553537858e-3, 0.304565996700193],
            ),
        ];
        for (h, ph, q, l) in rows {
            let (p_, q_, l_) = f.discretise(h);
            let phi = [p_[(0, 0)], p_[(0, 1)], p_[(1, 0)], p_[(1, 1)]];
            for i in 0..4 {
                assert!(rel(phi[i], ph[i]) < 1e-12, "h {h} Phi[{i}]");
            }
            // Q_d by subtraction loses digits where Φ P Φᵀ ≈ P (small h): tolerance 1e-9 there
            let tol = if h < 0.1 { 1e-9 } else { 1e-12 };
            for (got, e) in [
                (q_[(0, 0)], q[0]),
                (q_[(0, 1)], q[1]),
                (q_[(1, 1)], q[2]),
                (l_[(0, 0)], l[0]),
                (l_[(1, 0)], l[1]),
                (l_[(1, 1)], l[2]),
            ] {
                assert!(rel(got, e) < tol, "h {h}: {got:e} vs {e:e}");
            }
        }
    }

    #[test]
    fn van_loan_agrees_and_is_accurate_for_tiny_steps() {
        let f = filter(WaveFilterScaling::Fossen);
        for h in [0.05, 0.5, 5.0] {
            let (phi_v, q_v) = f.van_loan(h);
            let phi = f.transition(h);
            let p = f.stationary_covariance();
            let q = p - phi * p * phi.transpose();
            assert!((phi_v - phi).abs().max() <= 1e-13 * phi.abs().max(), "Phi at h {h}");
            let tol = if h < 0.1 { 1e-9 } else { 5e-13 };
            assert!((q_v - q).abs().max() <= tol * q.abs().max(), "Q at h {h}");
        }
        // tiny step: Q_d = q K_w² [h³/3, h²/2; h²/2, h] to leading order
        let h = 1e-5;
        let (_, q, _) = f.discretise(h);
        let k2 = f.qw * f.kw * f.kw;
        assert!(
            (q[(1, 1)] / (k2 * h) - 1.0).abs() < 1e-4 && (q[(0, 1)] / (k2 * h * h / 2.0) - 1.0).abs() < 1e-4,
            "{q}"
        );
        assert!((q[(0, 0)] / (k2 * h * h * h / 3.0) - 1.0).abs() < 1e-3);
    }

    #[test]
    fn exact_discretisation_keeps_the_stationary_variance_at_any_step() {
        // P⁺ = Φ P Φᵀ + L Lᵀ reproduces P∞ for any h, even beyond the oscillator period (2π/ω₀ = 9 s)
        let f = filter(WaveFilterScaling::Fossen);
        let p = f.stationary_covariance();
        for h in [0.01, 0.5, 5.0, 20.0] {
            let (phi, _, l) = f.discretise(h);
            let next = phi * p * phi.transpose() + l * l.transpose();
            assert!((next - p).abs().max() < 1e-12 * p.abs().max(), "h {h}");
        }
    }
}

/// (h, Φ per DOF, L per DOF) of the exact discretisation at step h.
type ExactSteps = (f64, [Matrix2<f64>; 3], [Matrix2<f64>; 3]);

/// Wave-frequency motion added to the measured pose (environment.md §5.3; Fossen 1994 eq. 3.68):
/// y = y_L + y_H with y_H = x₂ of one §4 oscillator per measured DOF (north, east, yaw), each
/// discretised exactly, gain from the target RMS σ_H,i: K_w,i = σ_H,i √(4λω₀/q_w) (q_w = 1).
/// Acts only on what controllers see (and is recorded); the vessel's motion is unchanged.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WaveFrequencyMotion {
    filters: [WaveFilter; 3],
    step: Option<ExactSteps>,
    x: [Vector2<f64>; 3],
}

impl WaveFrequencyMotion {
    /// Oscillators at ω₀ (rad/s) with damping λ and RMS `sigma` = [σ_x (m), σ_y (m), σ_ψ (rad)]
    /// (0 disables a DOF).
    pub fn new(omega0: f64, lambda: f64, sigma: [f64; 3]) -> EnvResult<Self> {
        if !(omega0 > 0.0 && lambda > 0.0) || sigma.iter().any(|s| !(*s >= 0.0 && s.is_finite())) {
            return Err(EnvError::param(
                "omega0",
                format!("omega0 = {omega0}, lambda = {lambda} must be > 0, sigma = {sigma:?} >= 0"),
            ));
        }
        let filters = sigma.map(|s| WaveFilter { omega0, lambda, kw: s * (4.0 * lambda * omega0).sqrt(), qw: 1.0 });
        Ok(WaveFrequencyMotion { filters, step: None, x: [Vector2::zeros(); 3] })
    }

    /// y_H = [north, east, yaw] offsets now.
    pub fn offsets(&self) -> [f64; 3] {
        [self.x[0][1], self.x[1][1], self.x[2][1]]
    }

    /// Stationary variance of each offset (the target σ_H²).
    pub fn stationary_variance(&self) -> [f64; 3] {
        self.filters.map(|f| f.stationary_covariance()[(1, 1)])
    }
}

impl vesselsim_core::disturbance::Disturbance for WaveFrequencyMotion {
    vesselsim_core::saved_as!(WaveFrequencyMotion);

    fn name(&self) -> &'static str {
        "wave_frequency_motion"
    }

    fn advance(&mut self, _t: f64, dt: f64, rng: &mut dyn RngCore) {
        if self.step.as_ref().is_none_or(|(h, _, _)| *h != dt) {
            let d = self.filters.map(|f| f.discretise(dt));
            self.step = Some((dt, d.map(|x| x.0), d.map(|x| x.2)));
            // start from the stationary distribution
            for (i, f) in self.filters.iter().enumerate() {
                let p = f.stationary_covariance();
                self.x[i] =
                    Vector2::new(p[(0, 0)].sqrt() * standard_normal(rng), p[(1, 1)].sqrt() * standard_normal(rng));
            }
        }
        if let Some((_, phi, l)) = &self.step {
            for i in 0..3 {
                self.x[i] = self.filters[i].step(&self.x[i], &phi[i], &l[i], rng);
            }
        }
    }

    fn add_loads(&self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6], _loads: &mut vesselsim_core::vessel::Loads) {}

    /// No loads (the motion is added to the measurement only).
    fn loads_vary_within_step(&self) -> bool {
        false
    }

    fn add_measurement_offset(&self, _t: f64, eta_offset: &mut [f64; 6]) {
        let o = self.offsets();
        eta_offset[0] += o[0];
        eta_offset[1] += o[1];
        eta_offset[5] += o[2];
    }

    fn recorded(&self, _t: f64, _eta: &[f64; 6], out: &mut Vec<(String, f64)>) {
        let o = self.offsets();
        out.push(("wf.north".into(), o[0]));
        out.push(("wf.east".into(), o[1]));
        out.push(("wf.yaw".into(), o[2]));
    }

    fn boxed_clone(&self) -> Box<dyn vesselsim_core::disturbance::Disturbance> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod wf_tests {
    use super::*;
    use vesselsim_core::disturbance::Disturbance;

    #[test]
    fn offsets_have_the_target_rms() {
        // M independent streams, K steps of h = 0.5 s from the stationary start: the ensemble
        // variance of each offset equals σ_H² within 5 standard errors σ²√(2/M)
        let sigma = [0.5, 0.3, 0.02];
        let m = 3000;
        let mut acc = [0.0f64; 3];
        for i in 0..m {
            let mut w = WaveFrequencyMotion::new(0.7, 0.1, sigma).unwrap();
            let mut rng = vesselsim_core::rng::vessel_rng(11, 0, i as u64);
            for k in 0..40 {
                w.advance(k as f64 * 0.5, 0.5, &mut rng);
            }
            let o = w.offsets();
            for j in 0..3 {
                acc[j] += o[j] * o[j];
            }
        }
        let v = WaveFrequencyMotion::new(0.7, 0.1, sigma).unwrap().stationary_variance();
        for j in 0..3 {
            assert!((v[j] / (sigma[j] * sigma[j]) - 1.0).abs() < 1e-12);
            let est = acc[j] / m as f64;
            assert!((est - v[j]).abs() < 5.0 * v[j] * (2.0 / m as f64).sqrt(), "dof {j}: {est} vs {}", v[j]);
        }
        let mut off = [0.0; 6];
        let mut w = WaveFrequencyMotion::new(0.7, 0.1, sigma).unwrap();
        w.advance(0.0, 0.5, &mut vesselsim_core::rng::vessel_rng(1, 0, 0));
        w.add_measurement_offset(0.0, &mut off);
        assert!(off[0] != 0.0 && off[1] != 0.0 && off[5] != 0.0 && off[2] == 0.0 && off[3] == 0.0 && off[4] == 0.0);
    }
}

/// λ of the wave filter fitted to a spectral shape (§4.1): the continuous L2 fit of the normalised
/// |h(jω)|²/σ² = 4λ²x²/((1 − x²)² + 4λ²x²) to S(xω₀)/S(ω₀) over x ∈ [0.001, 60], minimised by
/// golden-section search on λ ∈ [0.01, 1].
pub fn fit_lambda(s: &dyn Fn(f64) -> f64, omega0: f64) -> f64 {
    let s0 = s(omega0);
    let cost = |l: f64| {
        let f = |x: f64| {
            let h = 4.0 * l * l * x * x / ((1.0 - x * x) * (1.0 - x * x) + 4.0 * l * l * x * x);
            let d = h - s(x * omega0) / s0;
            d * d
        };
        let tol = 1e-14;
        crate::quadrature::integrate(&f, 0.001, 0.9, tol)
            + crate::quadrature::integrate(&f, 0.9, 1.1, tol)
            + crate::quadrature::integrate(&f, 1.1, 3.0, tol)
            + crate::quadrature::integrate(&f, 3.0, 60.0, tol)
    };
    let (mut a, mut b) = (0.01f64, 1.0f64);
    let gr = (5f64.sqrt() - 1.0) / 2.0;
    let (mut c, mut d) = (b - gr * (b - a), a + gr * (b - a));
    let (mut fc, mut fd) = (cost(c), cost(d));
    while (b - a).abs() > 1e-13 {
        if fc < fd {
            b = d;
            d = c;
            fd = fc;
            c = b - gr * (b - a);
            fc = cost(c);
        } else {
            a = c;
            c = d;
            fc = fd;
            d = a + gr * (b - a);
            fd = cost(d);
        }
    }
    0.5 * (a + b)
}

#[cfg(test)]
mod fit_tests {
    use super::*;
    use crate::spectra::{bretschneider, modified_pm, Jonswap, JonswapNormalisation, SpectrumPeriod};

    #[test]
    fn lambda_fits_match_the_spec() {
        let (a, b) = modified_pm(3.0, SpectrumPeriod::Peak(9.0), false);
        let w0 = 2.0 * std::f64::consts::PI / 9.0;
        let l_pm = fit_lambda(&|w| bretschneider(a, b, w), w0);
        assert!((l_pm - 0.256222396907901).abs() < 1e-9, "PM lambda {l_pm}");
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let l_j = fit_lambda(&|w| j.density(w), w0);
        assert!((l_j - 0.101683941022448).abs() < 1e-9, "JONSWAP lambda {l_j}");
    }
}
