//! First-order (Froude–Krylov) wave loads on a block-shaped ship (environment.md §5.1).

/// A block-shaped hull in a fluid (environment.md §5.1): length, beam, draft (m), the water depth
/// (m; `None` = deep), density ρ (kg/m³) and gravity g (m/s²).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct BoxHull {
    /// Length L (m).
    pub length: f64,
    /// Beam B (m).
    pub beam: f64,
    /// Draft T (m).
    pub draft: f64,
    /// Water depth h (m); `None` = deep water.
    pub depth: Option<f64>,
    /// Water density ρ (kg/m³).
    pub rho: f64,
    /// Gravity g (m/s²).
    pub g: f64,
}

/// The heading-independent factors of one wave number k on a [`BoxHull`]: the depth integrals
/// Z₀ = ∫ Λ dz, Z₁ = ∫ z Λ dz over the draft and Λ(T), with Λ(z) = e^{−kz} (deep) or
/// cosh k(h − z)/cosh kh (§5.1).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DepthFactors {
    z0: f64,
    z1: f64,
    zt: f64,
}

impl DepthFactors {
    /// Z₀ = ∫ Λ dz over the draft (m).
    pub fn z0(&self) -> f64 {
        self.z0
    }
    /// Z₁ = ∫ z Λ dz over the draft (m²).
    pub fn z1(&self) -> f64 {
        self.z1
    }
    /// Λ(T), the pressure attenuation at the keel.
    pub fn zt(&self) -> f64 {
        self.zt
    }
}

impl BoxHull {
    /// The depth factors of wave number `k` (rad/m, > 0).
    pub fn depth_factors(&self, k: f64) -> DepthFactors {
        let t = self.draft;
        match self.depth {
            None => {
                let e = (-k * t).exp();
                DepthFactors { z0: (1.0 - e) / k, z1: (1.0 - (1.0 + k * t) * e) / (k * k), zt: e }
            }
            Some(h) => {
                let ch = (k * h).cosh();
                DepthFactors {
                    z0: ((k * h).sinh() - (k * (h - t)).sinh()) / (k * ch),
                    z1: ((k * h).cosh() - (k * (h - t)).cosh() - k * t * (k * (h - t)).sinh()) / (k * k * ch),
                    zt: (k * (h - t)).cosh() / ch,
                }
            }
        }
    }

    /// Froude–Krylov coefficients per unit amplitude for wave number `k` with its `factors`,
    /// travelling at χ = μ − ψ relative to the bow, given as (cos χ, sin χ): each DOF [X Y Z K M N] is
    /// c_s sin θ + c_c cos θ with θ the component's phase at the waterplane centre O (§5.1).
    /// Returns (c_s, c_c), N and N·m per m. Two sin_cos evaluations; no other transcendental.
    #[inline]
    pub fn coefficients(&self, k: f64, factors: &DepthFactors, cos_chi: f64, sin_chi: f64) -> ([f64; 6], [f64; 6]) {
        let (hl, hb) = (self.length / 2.0, self.beam / 2.0);
        let (kx, ky) = (k * cos_chi, k * sin_chi);
        let (sx, cx) = (kx * hl).sin_cos();
        let (sy, cy) = (ky * hb).sin_cos();
        let (ex, gx) = e_and_g(kx, hl, sx, cx);
        let (ey, gy) = e_and_g(ky, hb, sy, cy);
        let DepthFactors { z0, z1, zt } = *factors;
        let rg = self.rho * self.g;
        let cs = [
            -2.0 * rg * z0 * ey * sx,
            -2.0 * rg * z0 * ex * sy,
            0.0,
            rg * ex * (2.0 * z1 * sy - zt * gy),
            rg * ey * (zt * gx - 2.0 * z1 * sx),
            0.0,
        ];
        let cc = [0.0, 0.0, -rg * zt * ex * ey, 0.0, 0.0, 2.0 * rg * z0 * (sy * gx - sx * gy)];
        (cs, cc)
    }
}

/// E(a, c) = 2 sin(ac)/a (→ 2c as a → 0) and G(a, c) = 2[sin(ac)/a² − c cos(ac)/a] (series for
/// |ac| < 1e-4), from s = sin(ac), co = cos(ac).
#[inline]
fn e_and_g(a: f64, c: f64, s: f64, co: f64) -> (f64, f64) {
    let ac = (a * c).abs();
    let e = if ac < 1e-8 { 2.0 * c } else { 2.0 * s / a };
    let g = if ac < 1e-4 {
        2.0 * a * c * c * c / 3.0 - a * a * a * c.powi(5) / 15.0
    } else {
        2.0 * (s / (a * a) - c * co / a)
    };
    (e, g)
}

/// Froude–Krylov coefficients per unit amplitude of a box of length `l`, beam `b`, draft `t` (m)
/// for a component of wave number `k` (rad/m) travelling at χ = μ − ψ relative to the bow, in
/// water of depth `depth` (None: deep): each DOF [X Y Z K M N] is c_s sin θ + c_c cos θ with θ the
/// component's phase at the waterplane centre O (§5.1). Returns (c_s, c_c), N and N·m per m.
/// (One-off form of [`BoxHull::coefficients`].)
#[allow(clippy::too_many_arguments)] // the box, the component and the fluid, as in the spec
pub fn froude_krylov_box(
    l: f64,
    b: f64,
    t: f64,
    k: f64,
    chi: f64,
    depth: Option<f64>,
    rho: f64,
    g: f64,
) -> ([f64; 6], [f64; 6]) {
    let hull = BoxHull { length: l, beam: b, draft: t, depth, rho, g };
    let (s, c) = chi.sin_cos();
    hull.coefficients(k, &hull.depth_factors(k), c, s)
}

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        vesselsim_core::test_support::close_rel(a, b, tol, 0.0)
    }

    #[test]
    fn spot_values() {
        let d = std::f64::consts::PI / 180.0;
        let (l, b, t, rho, g) = (100.0, 20.0, 8.0, 1025.0, 9.81);
        let rows = [
            (
                0.6,
                30.0,
                [
                    -2772297.26903342,
                    -1600586.57455011,
                    -9381613.35900519,
                    338620.66105923,
                    293208121.6519,
                    50123973.5858014,
                ],
            ),
            (
                0.3,
                30.0,
                [
                    -1199888.80314,
                    -692756.123490496,
                    -18193321.5619481,
                    -45112.5537866497,
                    117003627.449276,
                    4452229.85050362,
                ],
            ),
            (
                1.0,
                135.0,
                [
                    -898655.309934573,
                    898655.309934573,
                    1008408.88435563,
                    -600207.771004801,
                    -90273072.118302,
                    -79913016.3894129,
                ],
            ),
        ];
        for (w, chi, e) in rows {
            let k = w * w / g;
            let (cs, cc) = froude_krylov_box(l, b, t, k, chi * d, None, rho, g);
            let got = [cs[0], cs[1], cc[2], cs[3], cs[4], cc[5]];
            for i in 0..6 {
                assert!(close(got[i], e[i], 1e-10), "w {w} chi {chi} [{i}] {} vs {}", got[i], e[i]);
            }
        }
        // loads at theta = 0.7, deep and 30 m deep
        let theta: f64 = 0.7;
        let load = |depth: Option<f64>, k: f64| {
            let (cs, cc) = froude_krylov_box(l, b, t, k, 30.0 * d, depth, rho, g);
            [0, 1, 2, 3, 4, 5].map(|i| cs[i] * theta.sin() + cc[i] * theta.cos())
        };
        let deep = load(None, 0.36 / g);
        let e = [
            -1785962.93499207,
            -1031126.18128037,
            -7175453.6817589,
            218145.419118475,
            188889858.009894,
            38336929.5927543,
        ];
        for i in 0..6 {
            assert!(close(deep[i], e[i], 1e-10), "deep [{i}]");
        }
        let k30 = crate::waves::wave_number(0.6, Some(30.0), g);
        assert!(close(k30, 0.0427951857835327, 1e-12));
        let shallow = load(Some(30.0), k30);
        let e = [
            -1721654.37257667,
            -993997.615458635,
            -6011180.31471369,
            171336.882888108,
            203467496.081042,
            47493259.8899631,
        ];
        for i in 0..6 {
            assert!(close(shallow[i], e[i], 1e-10), "h = 30 m [{i}]");
        }
    }

    #[test]
    fn symmetries_and_long_wave_limit() {
        let (l, b, t, rho, g) = (100.0, 20.0, 8.0, 1025.0, 9.81);
        // X vanishes for beam seas, Y for head/following seas
        let k = 0.05;
        let (cs, _) = froude_krylov_box(l, b, t, k, std::f64::consts::FRAC_PI_2, None, rho, g);
        assert!(cs[0].abs() < 1e-6 * cs[1].abs());
        let (cs, _) = froude_krylov_box(l, b, t, k, 0.0, None, rho, g);
        assert!(cs[1].abs() < 1e-9 * cs[0].abs());
        // long waves: X -> -rho g V k cos(chi) (spec: -35470.1419 vs -35507.0416 at omega = 0.05)
        let k = 0.05f64 * 0.05 / g;
        let chi = 30f64.to_radians();
        let (cs, cc) = froude_krylov_box(l, b, t, k, chi, None, rho, g);
        assert!((cs[0] - -35470.1419).abs() < 1e-3, "{}", cs[0]);
        assert!((cc[5] - 3615.7433).abs() < 1e-3, "{}", cc[5]);
    }
}

/// Standard deviations σ₁ of the first-order X, Y, N box loads in a long-crested sea of spectrum
/// `s` at relative direction χ̄ (rad), σ₁² = ∫(c_s² + c_c²) S dω (§5.2), deep water, ρ = 1025.
pub fn first_order_load_std(s: &dyn Fn(f64) -> f64, w_peak: f64, l: f64, b: f64, t: f64, chi: f64) -> [f64; 3] {
    let g = crate::spectra::G;
    // X, Y and N of one frequency at relative direction `chi` from one coefficient evaluation
    let at = |w: f64, chi: f64| {
        let (cs, cc) = froude_krylov_box(l, b, t, w * w / g, chi, None, 1025.0, g);
        let sw = s(w);
        [0usize, 1, 5].map(|j| (cs[j] * cs[j] + cc[j] * cc[j]) * sw)
    };
    let f = |w: f64| at(w, chi);
    let tail = |u: f64| if u <= 0.0 { [0.0; 3] } else { f(1.0 / u).map(|v| v / (u * u)) };
    // tolerance 1e-13 of the integrand at the peak, floored at 1e-6 of its value at χ = 45° (all
    // three loads present): a load that vanishes by symmetry (Y, N in head seas) is round-off
    // noise, which no tolerance relative to itself can resolve
    let (here, oblique) = (at(w_peak, chi), at(w_peak, std::f64::consts::FRAC_PI_4));
    let tol: [f64; 3] = [0, 1, 2].map(|j| 1e-13 * here[j].abs().max(1e-6 * oblique[j].abs()).max(1e-300) * w_peak);
    let quad = crate::quadrature::integrate_n;
    let (p1, p2, p3) = (
        quad(&f, 0.05 * w_peak, w_peak, tol),
        quad(&f, w_peak, 3.0 * w_peak, tol),
        quad(&tail, 0.0, 1.0 / (3.0 * w_peak), tol),
    );
    [0, 1, 2].map(|j| (p1[j] + p2[j] + p3[j]).sqrt())
}

/// Second-order (drift) load scales (§5.2): the slowly varying part d̃_j is a Gauss–Markov process
/// per DOF [X, Y, N] with stationary std D_j = 0.01 H_s σ₁,j (the seed's rule of thumb), from H_s (m)
/// and σ₁ of [`first_order_load_std`].
pub fn drift_scale(hs: f64, sigma1: [f64; 3]) -> [f64; 3] {
    sigma1.map(|s| 0.01 * hs * s)
}

/// The mean drift d̄ = [D_X sgn cos χ̄, D_Y sgn sin χ̄, 0] (N, N, N·m) for scales `scale` and the
/// relative mean direction χ̄ = μ̄ − ψ (rad): it pushes along the propagation direction (§5.2).
pub fn drift_mean(scale: [f64; 3], chi: f64) -> [f64; 3] {
    let sgn = |x: f64| if x == 0.0 { 0.0 } else { x.signum() };
    [scale[0] * sgn(chi.cos()), scale[1] * sgn(chi.sin()), 0.0]
}

#[cfg(test)]
mod drift_tests {
    use super::*;
    use crate::spectra::{Jonswap, JonswapNormalisation};

    #[test]
    fn drift_defaults_spot_values() {
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let chi = 30f64.to_radians();
        let s1 = first_order_load_std(&|w| j.density(w), j.peak_frequency(), 100.0, 20.0, 8.0, chi);
        // the spec quotes σ₁ 7.6e-9 (X, Y) and 6.9e-9 (N) relative lower than the converged
        // integral: a known deviation, asserted at its measured size
        use vesselsim_core::test_support::assert_known_deviation;
        assert_known_deviation(
            "environment.md §8.5 drift defaults: sigma_1 X (N), JONSWAP(3, 9, 3.3), chi = 30 deg",
            s1[0],
            1e-12,
        );
        let measured = [1421002.3950145023, 820416.1152807258, 44998647.16131151];
        let spec = [1421002.3841721, 820416.109020865, 44998646.8514888];
        for i in 0..3 {
            assert!((s1[i] / measured[i] - 1.0).abs() < 1e-12, "sigma1[{i}] {} vs {}", s1[i], measured[i]);
            assert!((s1[i] / spec[i] - 1.0).abs() < 8e-9, "sigma1[{i}] within 8e-9 of the spec");
        }
        let scale = drift_scale(3.0, s1);
        for i in 0..3 {
            assert!((scale[i] / (0.03 * measured[i]) - 1.0).abs() < 1e-12);
        }
        let mean = drift_mean(scale, chi);
        assert_eq!(mean[2], 0.0);
        assert!(mean[0] > 0.0 && mean[1] > 0.0, "drift pushes along the propagation direction");
        let back = drift_mean(scale, chi + std::f64::consts::PI);
        assert!(back[0] < 0.0 && back[1] < 0.0);
        // the slow part's exact step with T_d = 200 s, h = 1 s (§8.5): a = e^{−h/T_d}, b = D √(1 − a²)
        let (a, b) = crate::current::GaussMarkov { mu: 1.0 / 200.0, sigma: scale[0] }.coefficients(1.0);
        assert!((a / 0.995012479192682 - 1.0).abs() < 1e-12 && (b / 4252.37180452903 - 1.0).abs() < 1e-8);
    }
}
