//! Irregular sea realisation: dispersion, encounter frequency, wave components with random
//! frequencies and phases, and the elevation at a (moving) point (environment.md §3).

use crate::current::standard_normal;
use crate::froude_krylov_sum::{FroudeKrylovTable, HullPhasors, ROTATION_LIMIT};
use crate::quadrature::integrate;
use std::sync::Arc;
use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::rand_core::RngCore;
use vesselsim_core::vessel::Loads;

/// Wave number k (rad/m) of circular frequency ω (rad/s) in water of depth h (m; `None` = deep):
/// k = ω²/g in deep water, else Newton on ω² = g k tanh(kh) from k₀/√tanh(k₀h) (§3.4);
/// the shallow-water k = |ω|/√(g h) where k h < 10⁻⁸ (the series' next term, (k h)²/6, is then
/// below round-off), so k = 0 at ω = 0 and tiny ω do not underflow into 0/0.
pub fn wave_number(w: f64, depth: Option<f64>, g: f64) -> f64 {
    let k0 = w * w / g;
    let Some(h) = depth else { return k0 };
    if k0 * h < 1e-16 {
        return w.abs() / (g * h).sqrt();
    }
    let mut k = k0 / (k0 * h).tanh().sqrt();
    for _ in 0..50 {
        let th = (k * h).tanh();
        let f = g * k * th - w * w;
        let df = g * th + g * k * h * (1.0 - th * th);
        let dk = f / df;
        k -= dk;
        if dk.abs() < 1e-15 * k {
            break;
        }
    }
    k
}

/// Frequency of encounter ω_e = ω − k(u cos β_e + v sin β_e), β_e = μ − ψ (§3.5), for a
/// component of frequency ω and wave number k seen from a craft with body velocities (u, v).
pub fn encounter_frequency(w: f64, k: f64, u: f64, v: f64, beta_e: f64) -> f64 {
    w - k * (u * beta_e.cos() + v * beta_e.sin())
}

/// One wave component.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WaveComponent {
    /// Amplitude A (m).
    pub amplitude: f64,
    /// Circular frequency ω (rad/s).
    pub frequency: f64,
    /// Phase φ (rad).
    pub phase: f64,
    /// Direction of propagation μ (rad from north, towards).
    pub direction: f64,
    /// Wave number k (rad/m).
    pub wave_number: f64,
}

/// Energy-exact amplitudes of `n` equal frequency bins over [ω_lo, ω_hi]: A_i = √(2 E_i),
/// E_i = ∫_bin S dω (§3.2), so Σ A²/2 = ∫ S dω over the band.
pub fn energy_exact_amplitudes(s: &dyn Fn(f64) -> f64, w_lo: f64, w_hi: f64, n: usize) -> Vec<f64> {
    let dw = (w_hi - w_lo) / n as f64;
    (0..n)
        .map(|i| {
            let a = w_lo + i as f64 * dw;
            let e = integrate(s, a, a + dw, 1e-14 * s((a + 0.5 * dw).max(1e-12)).abs().max(1e-30));
            (2.0 * e).sqrt()
        })
        .collect()
}

/// A sea state realised as a sum of components (§3.2–3.3).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct WaveField {
    /// The components.
    pub components: Vec<WaveComponent>,
}

impl WaveField {
    /// A long- or short-crested realisation of spectrum `s` on [ω_lo, ω_hi] with `n` frequency bins
    /// and direction weights `weights` (bins of π/M around the mean direction `mean_direction`;
    /// one weight = long-crested), frequencies uniformly random inside each bin (ρ = 1), random
    /// phases, energy-exact amplitudes, from `rng`.
    #[allow(clippy::too_many_arguments)]
    pub fn realise(
        s: &dyn Fn(f64) -> f64,
        w_lo: f64,
        w_hi: f64,
        n: usize,
        mean_direction: f64,
        weights: &[f64],
        depth: Option<f64>,
        rng: &mut dyn RngCore,
    ) -> WaveField {
        let uniform = |r: &mut dyn RngCore| ((r.next_u64() >> 11) as f64) * (1.0 / (1u64 << 53) as f64);
        let amps = energy_exact_amplitudes(s, w_lo, w_hi, n);
        let dw = (w_hi - w_lo) / n as f64;
        let m = weights.len();
        let dmu = std::f64::consts::PI / m as f64;
        let mut components = Vec::with_capacity(n * m);
        for (i, a) in amps.iter().enumerate() {
            for (j, wj) in weights.iter().enumerate() {
                let w = w_lo + (i as f64 + uniform(rng)) * dw;
                let mu = if m == 1 {
                    mean_direction
                } else {
                    mean_direction - std::f64::consts::FRAC_PI_2 + (j as f64 + uniform(rng)) * dmu
                };
                components.push(WaveComponent {
                    amplitude: a * wj.sqrt(),
                    frequency: w,
                    phase: 2.0 * std::f64::consts::PI * uniform(rng),
                    direction: mu,
                    wave_number: wave_number(w, depth, crate::spectra::G),
                });
            }
        }
        WaveField { components }
    }

    /// Elevation ζ(x, y, t) = Σ A cos(ω t − k(x cos μ + y sin μ) + φ) (m) at north x, east y (m).
    pub fn elevation(&self, x: f64, y: f64, t: f64) -> f64 {
        self.components
            .iter()
            .map(|c| {
                let (s, co) = c.direction.sin_cos();
                c.amplitude * (c.frequency * t - c.wave_number * (x * co + y * s) + c.phase).cos()
            })
            .sum()
    }

    /// Σ A²/2 (m²): the realisation's variance.
    pub fn variance(&self) -> f64 {
        self.components.iter().map(|c| c.amplitude * c.amplitude / 2.0).sum()
    }
}

/// The spectrum of a realised sea (environment.md §2): JONSWAP (γ = 1 is the modified
/// Pierson–Moskowitz; the fetch-limited form converts exactly, [`crate::spectra::FetchLimitedJonswap::as_jonswap`])
/// or the Torsethaugen two-peak spectrum.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub enum SeaSpectrum {
    /// JONSWAP(H_s, Tp, γ).
    Jonswap(crate::spectra::Jonswap),
    /// Torsethaugen (1996) from H_s (m) and the primary peak period Tp (s).
    Torsethaugen { spectrum: crate::spectra::Torsethaugen, hs: f64, tp: f64 },
}

impl SeaSpectrum {
    /// S(ω) (m²·s).
    pub fn density(&self, w: f64) -> f64 {
        match self {
            SeaSpectrum::Jonswap(j) => j.density(w),
            SeaSpectrum::Torsethaugen { spectrum, .. } => spectrum.density(w),
        }
    }

    /// Significant wave height H_s (m).
    pub fn hs(&self) -> f64 {
        match self {
            SeaSpectrum::Jonswap(j) => j.hs,
            SeaSpectrum::Torsethaugen { hs, .. } => *hs,
        }
    }

    /// The (primary) peak frequency 2π/Tp (rad/s).
    pub fn peak_frequency(&self) -> f64 {
        match self {
            SeaSpectrum::Jonswap(j) => j.peak_frequency(),
            SeaSpectrum::Torsethaugen { tp, .. } => 2.0 * std::f64::consts::PI / tp,
        }
    }

    /// The realised band: [0.5 ω_p, 4 ω_p] (≥ 99.5 % of m0 for the JONSWAP shapes, §3.1), spanning
    /// both peaks of a two-peak spectrum.
    pub fn band(&self) -> [f64; 2] {
        let two_pi = 2.0 * std::f64::consts::PI;
        match self {
            SeaSpectrum::Jonswap(j) => [0.5 * j.peak_frequency(), 4.0 * j.peak_frequency()],
            SeaSpectrum::Torsethaugen { spectrum, .. } => {
                let (a, b) = (two_pi / spectrum.wind.t, two_pi / spectrum.swell.t);
                [0.5 * a.min(b), 4.0 * a.max(b)]
            }
        }
    }
}

impl From<crate::spectra::Jonswap> for SeaSpectrum {
    fn from(j: crate::spectra::Jonswap) -> Self {
        SeaSpectrum::Jonswap(j)
    }
}

/// A sea state seen by one vessel: the wave elevation at its position is recorded and, when a box
/// hull (L, B, T) is given, the first-order Froude–Krylov loads of every component act on it
/// (environment.md §5.1, moments about the waterplane centre, taken as the body origin), evaluated
/// exactly at each integrator stage from the vessel's position and heading, summed in SIMD lanes
/// ([`FroudeKrylovTable`]). Each vessel draws its own realisation from its RNG stream on the first
/// step (recorded from then on), unless one was drawn for a whole group
/// ([`Disturbance::realise_shared`]): clones share the realisation, its load table and the drift
/// table (reference-counted, never copied).
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct WaveElevation {
    spectrum: SeaSpectrum,
    band: [f64; 2],
    n: usize,
    direction: f64,
    weights: Vec<f64>,
    field: Option<Arc<WaveField>>,
    hull: Option<crate::wave_loads::BoxHull>,
    /// The box-hull table of the realisation (None without a hull or before the first step).
    fk: Option<Arc<FroudeKrylovTable>>,
    /// Drift: D_j(χ̄) tabulated every 5° of χ̄ over [−180°, 180°] and T_d (shared by clones).
    drift: Option<(Arc<Vec<[f64; 3]>>, f64)>,
    /// The drift's unit-variance Gauss–Markov states ξ_j (d̃_j = D_j ξ_j), this vessel's own.
    xi: [f64; 3],
    /// This vessel's hull phasors at a recent step's heading (set by `begin_step`), so the
    /// stages rotate them rather than evaluate them afresh, and whether this step uses them
    /// (not while the vessel turns too fast for the rotations).
    anchor: Option<HullPhasors>,
    use_anchor: bool,
    /// The step (s), from `advance`.
    dt: f64,
}

impl WaveElevation {
    /// A sea of `spectrum` (a [`SeaSpectrum`] or a [`crate::spectra::Jonswap`]) towards
    /// `direction` (rad) with `n` frequency bins over [`SeaSpectrum::band`] and cos-2s spreading
    /// `spreading` over `m` bins (m = 1: long-crested).
    pub fn new(spectrum: impl Into<SeaSpectrum>, n: usize, direction: f64, spreading: f64, m: usize) -> Self {
        let spectrum = spectrum.into();
        let weights = if m <= 1 { vec![1.0] } else { crate::spectra::spreading_weights(spreading, m) };
        WaveElevation {
            spectrum,
            band: spectrum.band(),
            n,
            direction,
            weights,
            field: None,
            hull: None,
            fk: None,
            drift: None,
            xi: [0.0; 3],
            anchor: None,
            use_anchor: false,
            dt: 0.0,
        }
    }

    /// Add second-order drift loads (§5.2) with time constant `t_d` (s) on the box hull: D_j(χ̄)
    /// is tabulated at construction; needs [`WaveElevation::with_box_hull`] first.
    pub fn with_drift(mut self, t_d: f64) -> Self {
        if let Some(h) = self.hull {
            let sp = self.spectrum;
            let table = (0..=72)
                .map(|i| {
                    let chi = (-180.0 + 5.0 * i as f64).to_radians();
                    let s1 = crate::wave_loads::first_order_load_std(
                        &|w| sp.density(w),
                        sp.peak_frequency(),
                        h.length,
                        h.beam,
                        h.draft,
                        chi,
                    );
                    crate::wave_loads::drift_scale(sp.hs(), s1)
                })
                .collect();
            self.drift = Some((Arc::new(table), t_d));
        }
        self
    }

    /// Drift loads [X, Y, N] at relative mean direction χ̄ = μ̄ − ψ (rad).
    pub fn drift_loads(&self, psi: f64) -> [f64; 3] {
        let Some((table, _)) = &self.drift else { return [0.0; 3] };
        let xi = &self.xi;
        let chi = vesselsim_core::angle::wrap(self.direction - psi);
        let pos = (chi.to_degrees() + 180.0) / 5.0;
        let k = (pos.floor() as usize).min(71);
        let f = pos - k as f64;
        let d = [0, 1, 2].map(|j| table[k][j] + f * (table[k + 1][j] - table[k][j]));
        let mean = crate::wave_loads::drift_mean(d, chi);
        [mean[0] + d[0] * xi[0], mean[1] + d[1] * xi[1], d[2] * xi[2]]
    }

    /// Apply Froude–Krylov loads on a box hull of length, beam and draft (m), deep water,
    /// ρ = 1025 kg/m³.
    pub fn with_box_hull(mut self, length: f64, beam: f64, draft: f64) -> Self {
        self.hull =
            Some(crate::wave_loads::BoxHull { length, beam, draft, depth: None, rho: 1025.0, g: crate::spectra::G });
        self.fk = self.fk_table();
        self.anchor = None;
        self.use_anchor = false;
        self
    }

    fn fk_table(&self) -> Option<Arc<FroudeKrylovTable>> {
        let (Some(field), Some(hull)) = (self.field.as_ref(), self.hull.as_ref()) else { return None };
        Some(Arc::new(FroudeKrylovTable::new(field, hull)))
    }

    /// Wave loads [X Y Z K M N] (N, N·m) at time t for a vessel at NED (x, y) with heading ψ:
    /// Σ_i A_i (c_s sin θ_i + c_c cos θ_i) with χ_i = μ_i − ψ (§5.1); zero without a hull or
    /// before the realisation is drawn.
    pub fn box_loads(&self, t: f64, x: f64, y: f64, psi: f64) -> [f64; 6] {
        match &self.fk {
            Some(table) => table.loads(t, x, y, psi),
            None => [0.0; 6],
        }
    }

    /// Draw the realisation from `rng` (the first step does it from the vessel's stream).
    fn realise(&mut self, rng: &mut dyn RngCore) {
        let sp = self.spectrum;
        // draw a throw-away normal first so this stream's use differs from a current's
        let _ = standard_normal(rng);
        self.field = Some(Arc::new(WaveField::realise(
            &|w| sp.density(w),
            self.band[0],
            self.band[1],
            self.n,
            self.direction,
            &self.weights,
            None,
            rng,
        )));
        self.fk = self.fk_table();
        self.anchor = None;
        self.use_anchor = false;
    }

    /// The realisation, once drawn.
    pub fn field(&self) -> Option<&WaveField> {
        self.field.as_deref()
    }
}

impl Disturbance for WaveElevation {
    vesselsim_core::saved_as!(WaveElevation);

    fn name(&self) -> &'static str {
        "waves"
    }

    fn advance(&mut self, _t: f64, dt: f64, rng: &mut dyn RngCore) {
        self.dt = dt;
        if self.field.is_none() {
            self.realise(rng);
        }
        // drift: unit-variance Gauss-Markov states, exact step
        if let Some((_, t_d)) = &self.drift {
            let (a, b) = crate::current::GaussMarkov { mu: 1.0 / *t_d, sigma: 1.0 }.coefficients(dt);
            for x in self.xi.iter_mut() {
                *x = a * *x + b * standard_normal(rng);
            }
        }
    }

    fn realise_shared(&mut self, rng: &mut dyn RngCore) -> bool {
        self.realise(rng);
        true
    }

    fn uses_begin_step(&self) -> bool {
        self.hull.is_some()
    }

    /// Keep the anchor while this step's stages stay within the rotation limit of it (heading
    /// change over the step taken as |r| dt); else move it to this heading if the step's turn
    /// uses at most half the limit; else evaluate this step's hull phasors afresh.
    fn begin_step(&mut self, _t: f64, eta: &[f64; 6], nu: &[f64; 6]) {
        let Some(table) = &self.fk else { return };
        let (psi, turn) = (eta[5], nu[5].abs() * self.dt);
        let keep = self.anchor.as_ref().is_some_and(|a| table.rotation_bound(a, psi, turn) <= ROTATION_LIMIT);
        self.use_anchor = keep || table.max_k_half() * turn <= 0.5 * ROTATION_LIMIT;
        if !keep && self.use_anchor {
            table.anchor_at(psi, self.anchor.get_or_insert_with(HullPhasors::default));
        }
    }

    fn add_loads(&self, t: f64, eta: &[f64; 6], _nu: &[f64; 6], loads: &mut Loads) {
        if self.hull.is_some() {
            let tau = match (&self.fk, &self.anchor) {
                (Some(table), Some(a)) if self.use_anchor => table.loads_near(a, t, eta[0], eta[1], eta[5]),
                _ => self.box_loads(t, eta[0], eta[1], eta[5]),
            };
            for (l, v) in loads.tau.iter_mut().zip(tau) {
                *l += v;
            }
            let d = self.drift_loads(eta[5]);
            loads.tau[0] += d[0];
            loads.tau[1] += d[1];
            loads.tau[5] += d[2];
        }
    }

    fn recorded(&self, t: f64, eta: &[f64; 6], out: &mut Vec<(String, f64)>) {
        let z = match (&self.fk, &self.field) {
            (Some(table), _) => table.elevation(t, eta[0], eta[1]),
            (None, Some(f)) => f.elevation(eta[0], eta[1], t),
            (None, None) => 0.0,
        };
        out.push(("waves.elevation".into(), z));
    }

    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectra::{Jonswap, JonswapNormalisation};

    use vesselsim_core::test_support::rel_err as rel;

    #[test]
    fn dispersion_and_encounter_spot_values() {
        let g = 9.81;
        assert!(rel(wave_number(0.8, None, g), 0.0652395514780836) < 1e-12);
        assert!(rel(wave_number(0.8, Some(20.0), g), 0.0727553226430102) < 1e-12);
        assert!(rel(wave_number(0.4, Some(20.0), g), 0.0302053901650181) < 1e-12);
        assert!(rel(wave_number(1.2, Some(50.0), g), 0.14678911463503) < 1e-12);
        // ω = 0 and frequencies whose ω² underflows: the shallow-water limit, not 0/0
        assert_eq!(wave_number(0.0, Some(10.0), g), 0.0);
        assert_eq!(wave_number(1e-200, Some(10.0), g), 1e-200 / (g * 10.0f64).sqrt());
        // the limit joins the Newton solution: at k h = 1e-6 (ω ≈ 9.9e-7) they agree to round-off
        let w = 1e-6 * (g * 10.0f64).sqrt() / 10.0;
        let k = wave_number(w, Some(10.0), g);
        assert!(rel(k, w / (g * 10.0f64).sqrt()) < 1e-12, "{k}");
        let k = wave_number(0.8, None, g);
        let d = std::f64::consts::PI / 180.0;
        for (b, e) in [
            (0.0, 0.473802242609582),
            (45.0, 0.569343353741391),
            (90.0, 0.8),
            (135.0, 1.03065664625861),
            (180.0, 1.12619775739042),
        ] {
            assert!(rel(encounter_frequency(0.8, k, 5.0, 0.0, b * d), e) < 1e-12, "{b}");
        }
        let kh = wave_number(0.8, Some(20.0), g);
        assert!(rel(encounter_frequency(0.8, kh, 5.0, 0.0, 0.0), 0.436223386784949) < 1e-12);
        // ω_e(β) + ω_e(β + π) = 2ω
        assert!(
            (encounter_frequency(0.8, k, 5.0, 0.0, 0.3)
                + encounter_frequency(0.8, k, 5.0, 0.0, 0.3 + std::f64::consts::PI)
                - 1.6)
                .abs()
                < 1e-14
        );
    }

    #[test]
    fn energy_exact_amplitudes_spot_values() {
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let a = energy_exact_amplitudes(&|w| j.density(w), 0.3, 1.9, 8);
        let e = [
            0.0798579224707795,
            0.619423849261209,
            0.682850677766132,
            0.365005971304853,
            0.250153570971313,
            0.175555241892202,
            0.12751056169578,
            0.0956453595124939,
        ];
        for i in 0..8 {
            assert!(rel(a[i], e[i]) < 1e-10, "A[{i}] {} vs {}", a[i], e[i]);
        }
        let var: f64 = a.iter().map(|x| x * x / 2.0).sum();
        assert!(rel(var, 0.554190515097283) < 1e-10);
    }

    #[test]
    fn deterministic_elevation_spot_values() {
        let d = std::f64::consts::PI / 180.0;
        let comp = |a: f64, w: f64, p: f64, mu: f64| WaveComponent {
            amplitude: a,
            frequency: w,
            phase: p,
            direction: mu * d,
            wave_number: w * w / 9.81,
        };
        let f = WaveField {
            components: vec![comp(0.5, 0.6, 0.3, 30.0), comp(0.3, 0.9, 2.0, 60.0), comp(0.2, 1.3, 4.5, -20.0)],
        };
        assert!(rel(f.elevation(0.0, 0.0, 0.0), 0.310665033712504) < 1e-12);
        assert!(rel(f.elevation(10.0, -5.0, 3.0), 0.026324943467666) < 1e-10);
        assert!(rel(f.elevation(120.0, 40.0, 17.5), 0.0925426390691301) < 1e-12);
    }

    #[test]
    fn box_loads_sum_the_froude_krylov_components() {
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let mut w = WaveElevation::new(j, 20, 0.4, 1.0, 1).with_box_hull(100.0, 20.0, 8.0);
        let mut rng = vesselsim_core::rng::vessel_rng(1, 0, 0);
        w.advance(0.0, 0.1, &mut rng);
        let (t, x, y, psi) = (12.5, 30.0, -10.0, 0.1);
        let got = w.box_loads(t, x, y, psi);
        let mut e = [0.0; 6];
        for c in &w.field().unwrap().components {
            let theta = c.frequency * t - c.wave_number * (x * c.direction.cos() + y * c.direction.sin()) + c.phase;
            let (cs, cc) = crate::wave_loads::froude_krylov_box(
                100.0,
                20.0,
                8.0,
                c.wave_number,
                c.direction - psi,
                None,
                1025.0,
                9.81,
            );
            for i in 0..6 {
                e[i] += c.amplitude * (cs[i] * theta.sin() + cc[i] * theta.cos());
            }
        }
        for i in 0..6 {
            assert!((got[i] - e[i]).abs() <= 1e-9 * e[i].abs().max(1.0), "[{i}]");
        }
        assert!(got.iter().any(|v| v.abs() > 1e3), "a 3 m sea loads a 100 m box: {got:?}");
        // without a hull, no loads
        let mut plain = WaveElevation::new(j, 20, 0.4, 1.0, 1);
        plain.advance(0.0, 0.1, &mut vesselsim_core::rng::vessel_rng(1, 0, 0));
        let mut loads = Loads::ZERO;
        plain.add_loads(t, &[x, y, 0.0, 0.0, 0.0, psi], &[0.0; 6], &mut loads);
        assert_eq!(loads, Loads::ZERO);
    }

    #[test]
    fn a_step_begun_nearby_gives_the_same_loads() {
        // begin_step at one heading, then stages at nearby headings and far away: the loads are
        // box_loads' to round-off, the anchor kept while it serves and moved when it does not
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let mut w = WaveElevation::new(j, 50, 0.4, 1.0, 1).with_box_hull(160.0, 23.0, 8.0);
        w.advance(0.0, 0.1, &mut vesselsim_core::rng::vessel_rng(1, 0, 0));
        let eta = [30.0, -10.0, 0.0, 0.0, 0.0, 0.2];
        w.begin_step(0.0, &eta, &[0.0; 6]);
        let first = w.anchor.as_ref().unwrap().heading();
        for d_psi in [0.0, 1e-4, 5e-4, -1e-3, 0.3] {
            let pose = [eta[0], eta[1], 0.0, 0.0, 0.0, eta[5] + d_psi];
            let mut loads = Loads::ZERO;
            w.add_loads(12.5, &pose, &[0.0; 6], &mut loads);
            let want = w.box_loads(12.5, pose[0], pose[1], pose[5]);
            let scale = want.iter().fold(0.0f64, |m, v| m.max(v.abs()));
            for i in 0..6 {
                assert!(
                    (loads.tau[i] - want[i]).abs() <= 1e-12 * scale,
                    "Δψ {d_psi} [{i}]: {} vs {}",
                    loads.tau[i],
                    want[i]
                );
            }
        }
        // a step begun 1e-5 rad on keeps the anchor; one begun 0.3 rad on moves it there
        w.begin_step(0.1, &[eta[0], eta[1], 0.0, 0.0, 0.0, eta[5] + 1e-5], &[0.0; 6]);
        assert_eq!(w.anchor.as_ref().unwrap().heading(), first);
        assert!(w.use_anchor);
        w.begin_step(0.2, &[eta[0], eta[1], 0.0, 0.0, 0.0, eta[5] + 0.3], &[0.0; 6]);
        assert_eq!(w.anchor.as_ref().unwrap().heading(), eta[5] + 0.3);
        // turning at 0.5 rad/s (0.05 rad a step, past the limit): afresh, exactly box_loads
        let pose = [eta[0], eta[1], 0.0, 0.0, 0.0, eta[5] + 0.3];
        w.begin_step(0.3, &pose, &[0.0, 0.0, 0.0, 0.0, 0.0, 0.5]);
        assert!(!w.use_anchor);
        let mut loads = Loads::ZERO;
        w.add_loads(12.5, &pose, &[0.0; 6], &mut loads);
        assert_eq!(loads.tau, w.box_loads(12.5, pose[0], pose[1], pose[5]));
    }

    #[test]
    fn drift_loads_follow_the_tabulated_scales() {
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let w = WaveElevation::new(j, 20, 30f64.to_radians(), 1.0, 1).with_box_hull(100.0, 20.0, 8.0).with_drift(200.0);
        // heading 0: chi = 30 deg, a table node; with xi = 0 the loads are the mean d = [D_X, D_Y, 0]
        let d = w.drift_loads(0.0);
        // D = 0.01 H_s σ₁ of the converged σ₁ (the spec's figures are 7.6e-9 lower: see the known
        // deviation asserted in wave_loads)
        let e = [0.03 * 1421002.3950145023, 0.03 * 820416.1152807258];
        assert!((d[0] / e[0] - 1.0).abs() < 1e-12 && (d[1] / e[1] - 1.0).abs() < 1e-12 && d[2] == 0.0, "{d:?}");
        // heading the other way: the drift still pushes along the waves, now astern and to port
        let back = w.drift_loads(std::f64::consts::PI);
        assert!(back[0] < 0.0 && back[1] < 0.0);
    }

    #[test]
    fn realisation_variance_matches_the_spectrum() {
        // Σ A²/2 equals the band integral exactly. The mean of ζ² over N samples at spacing dt
        // differs from Σ A²/2 only by averages of cos(Ω k dt + c) with Ω = ω_i ± ω_j (and 2ω_i),
        // each bounded by 1/(N |sin(Ω dt/2)|): the test's tolerance is that bound, summed.
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let wp = j.peak_frequency();
        let mut rng = vesselsim_core::rng::vessel_rng(5, 0, 0);
        let f = WaveField::realise(&|w| j.density(w), 0.5 * wp, 4.0 * wp, 200, 0.0, &[1.0], None, &mut rng);
        let band = crate::quadrature::integrate(&|w| j.density(w), 0.5 * wp, 4.0 * wp, 1e-14);
        assert!(rel(f.variance(), band) < 1e-9);
        assert!(band > 0.995 * 0.5625, "band keeps >= 99.5 % of m0: {}", band / 0.5625);
        let (n, dt) = (200_000, 0.5);
        let (mut s1, mut s2) = (0.0, 0.0);
        for k in 0..n {
            let z = f.elevation(0.0, 0.0, k as f64 * dt);
            s1 += z;
            s2 += z * z;
        }
        let mean_sq = s2 / n as f64;
        let avg_bound = |om: f64| 1.0 / (n as f64 * (om * dt / 2.0).sin().abs());
        let c = &f.components;
        let mut bound = 0.0;
        for i in 0..c.len() {
            bound += c[i].amplitude * c[i].amplitude / 2.0 * avg_bound(2.0 * c[i].frequency);
            for jj in (i + 1)..c.len() {
                let (wi, wj) = (c[i].frequency, c[jj].frequency);
                bound += c[i].amplitude * c[jj].amplitude * (avg_bound(wi - wj) + avg_bound(wi + wj));
            }
        }
        assert!(
            (mean_sq - f.variance()).abs() <= bound,
            "mean of zeta^2 {mean_sq} vs {} (bound {bound})",
            f.variance()
        );
        assert!(bound < 0.05 * f.variance(), "the record is long enough for a meaningful test: bound {bound}");
        let mean_bound: f64 = c.iter().map(|ci| ci.amplitude * avg_bound(ci.frequency)).sum();
        assert!((s1 / n as f64).abs() <= mean_bound, "mean elevation {} (bound {mean_bound})", s1 / n as f64);
    }

    /// Welch's estimate of the spectrum of one long record of a realisation against S(ω), band by
    /// band. Setup: Hann segments of L = 1024 samples at dt = 1 s (ordinate spacing Δω = 2π/(L dt)),
    /// 50 % overlap, K = 255 segments; the realisation's 200 frequency bins are exactly two ordinate
    /// cells wide and the 25 bands are 8 bins wide, so a band's true energy ∫_band S dω equals
    /// Σ_{i∈band} A_i²/2 (energy-exact amplitudes, asserted).
    ///
    /// Tolerance, derived for the random-phase model given the drawn frequencies: the windowed DFT
    /// of segment s at ordinate ω_k is X_sk = Σ_i (a_isk e^{iφ_i} + b_isk e^{−iφ_i}) with
    /// a_isk = (A_i/2) e^{iω_i t_s} W(ω_k − ω_i), b_isk = (A_i/2) e^{−iω_i t_s} W(ω_k + ω_i) and W the
    /// Hann window's transform. The band estimate from the a-terms, B_a = c Σ_ij e^{i(φ_i−φ_j)} M_ij,
    /// M_ij = Σ_sk a_isk conj(a_jsk), has mean E = c Σ_i M_ii (the band energy plus the window's
    /// leakage across the band edges) and, for independent uniform phases, variance
    /// c² Σ_{i≠j} |M_ij|². The image terms change |X|² by at most 2|X|β_k + β_k², β_k = Σ_i |b_ik|.
    /// So |B̂ − ∫_band S| ≤ |E − Σ_band A²/2| + 5σ + image bound, and the test also asserts that this
    /// tolerance is tight (below 10 % of the band energy) wherever a band holds ≥ 2 % of m0.
    #[test]
    fn welch_estimate_of_a_realisation_matches_the_spectrum() {
        use rustfft::num_complex::Complex64;
        use std::f64::consts::PI;
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let (dt, l, n_seg, bins, per_band) = (1.0f64, 1024usize, 255usize, 200usize, 8usize);
        let hop = l / 2;
        let dw = 2.0 * PI / (l as f64 * dt);
        let k0 = (0.5 * j.peak_frequency() / dw).round() as usize;
        let w_lo = (k0 as f64 - 0.5) * dw;
        let w_hi = w_lo + (2 * bins) as f64 * dw;
        assert!(w_hi < PI / dt, "no component above the Nyquist frequency");
        let mut rng = vesselsim_core::rng::vessel_rng(11, 0, 0);
        let f = WaveField::realise(&|w| j.density(w), w_lo, w_hi, bins, 0.0, &[1.0], None, &mut rng);
        let c = &f.components;

        // Welch estimate: the record, Hann segments, FFT, the ordinates k0 .. k0 + 2·bins
        let n = hop * (n_seg + 1);
        let z: Vec<f64> = (0..n).map(|i| f.elevation(0.0, 0.0, i as f64 * dt)).collect();
        let hann: Vec<f64> = (0..l).map(|i| 0.5 - 0.5 * (2.0 * PI * i as f64 / l as f64).cos()).collect();
        let fft = rustfft::FftPlanner::<f64>::new().plan_fft_forward(l);
        let n_ord = 2 * bins;
        let mut x = vec![Complex64::new(0.0, 0.0); n_seg * n_ord];
        let mut buf = vec![Complex64::new(0.0, 0.0); l];
        for s in 0..n_seg {
            for i in 0..l {
                buf[i] = Complex64::new(hann[i] * z[s * hop + i], 0.0);
            }
            fft.process(&mut buf);
            x[s * n_ord..(s + 1) * n_ord].copy_from_slice(&buf[k0..k0 + n_ord]);
        }
        // one-sided density in ω, band-integrated and segment-averaged: c Σ_sk |X_sk|²
        let cnorm = dt * dw / (PI * (3.0 * l as f64 / 8.0) * n_seg as f64);

        // Hann transform W(ν) = Σ_n w_n e^{−iνn dt}, from the Dirichlet kernel D(x) = Σ_n e^{−ixn}
        let dirichlet = |xx: f64| {
            let sh = (xx / 2.0).sin();
            if sh.abs() < 1e-12 {
                Complex64::new(l as f64, 0.0)
            } else {
                Complex64::from_polar((l as f64 * xx / 2.0).sin() / sh, -xx * (l as f64 - 1.0) / 2.0)
            }
        };
        let step = 2.0 * PI / l as f64;
        let w_hann = |nu: f64| {
            let xx = nu * dt;
            dirichlet(xx) * 0.5 - (dirichlet(xx - step) + dirichlet(xx + step)) * 0.25
        };
        // Σ_s e^{iδ t_s}, t_s = s·hop·dt
        let tau = hop as f64 * dt;
        let geometric = |d: f64| {
            let sh = (d * tau / 2.0).sin();
            if sh.abs() < 1e-12 {
                // δτ a multiple of 2π: every term equals 1 (δτ/2π even) or alternates with the sign
                let m = (d * tau / (2.0 * PI)).round() as i64;
                Complex64::new(if m % 2 == 0 { n_seg as f64 } else { 0.0 }, 0.0)
            } else {
                Complex64::from_polar((n_seg as f64 * d * tau / 2.0).sin() / sh, d * tau * (n_seg as f64 - 1.0) / 2.0)
            }
        };

        let m0 = 0.5625;
        let mut tight_bands = 0;
        for b in 0..bins / per_band {
            let ords: Vec<usize> = (2 * per_band * b..2 * per_band * (b + 1)).collect();
            let (lo, hi) = (w_lo + ords[0] as f64 * dw, w_lo + (ords[ords.len() - 1] + 1) as f64 * dw);
            let energy = crate::quadrature::integrate(&|w| j.density(w), lo, hi, 1e-15);
            let in_band: f64 =
                c[per_band * b..per_band * (b + 1)].iter().map(|ci| ci.amplitude * ci.amplitude / 2.0).sum();
            assert!((in_band - energy).abs() <= 1e-9 * energy, "band {b}: Σ A²/2 = ∫ S dω");

            let estimate: f64 = (0..n_seg)
                .flat_map(|s| ords.iter().map(move |&r| (s, r)))
                .map(|(s, r)| x[s * n_ord + r].norm_sqr())
                .sum::<f64>()
                * cnorm;

            let wk = |r: usize| (k0 + r) as f64 * dw;
            let wa: Vec<Vec<Complex64>> = c
                .iter()
                .map(|ci| ords.iter().map(|&r| w_hann(wk(r) - ci.frequency) * (ci.amplitude / 2.0)).collect())
                .collect();
            let mut mean = 0.0;
            let mut var = 0.0;
            for i in 0..c.len() {
                mean += wa[i].iter().map(|v| v.norm_sqr()).sum::<f64>() * n_seg as f64;
                for jj in 0..c.len() {
                    if jj != i {
                        let inner: Complex64 = wa[i].iter().zip(&wa[jj]).map(|(p, q)| p * q.conj()).sum();
                        var += (geometric(c[i].frequency - c[jj].frequency) * inner).norm_sqr();
                    }
                }
            }
            let (mean, sigma) = (mean * cnorm, var.sqrt() * cnorm);
            let image: f64 = ords
                .iter()
                .map(|&r| {
                    let beta: f64 = c.iter().map(|ci| ci.amplitude / 2.0 * w_hann(wk(r) + ci.frequency).norm()).sum();
                    (0..n_seg).map(|s| 2.0 * x[s * n_ord + r].norm() * beta + beta * beta).sum::<f64>()
                })
                .sum::<f64>()
                * cnorm;
            let tol = (mean - in_band).abs() + 5.0 * sigma + image;
            assert!(
                (estimate - energy).abs() <= tol,
                "band {b} [{lo:.3}, {hi:.3}] rad/s: Welch {estimate:.6e} vs ∫S {energy:.6e} (tolerance {tol:.3e}: leakage {:.3e}, σ {sigma:.3e}, image {image:.1e})",
                (mean - in_band).abs()
            );
            if energy >= 0.02 * m0 {
                assert!(tol < 0.10 * energy, "band {b}: the test has teeth (tolerance {tol:.3e} vs {energy:.3e})");
                tight_bands += 1;
            }
        }
        assert!(tight_bands >= 5, "{tight_bands} bands hold >= 2 % of m0");
    }
}
