//! First-order (Froude–Krylov) wave loads on a block-shaped ship (environment.md §5.1).

/// E(a, c) = 2 sin(ac)/a (→ 2c as a → 0).
fn e_fn(a: f64, c: f64) -> f64 {
    if (a * c).abs() < 1e-8 {
        2.0 * c
    } else {
        2.0 * (a * c).sin() / a
    }
}

/// G(a, c) = 2[sin(ac)/a² − c cos(ac)/a] (series for |ac| < 1e-4).
fn g_fn(a: f64, c: f64) -> f64 {
    if (a * c).abs() < 1e-4 {
        2.0 * a * c * c * c / 3.0 - a * a * a * c.powi(5) / 15.0
    } else {
        2.0 * ((a * c).sin() / (a * a) - c * (a * c).cos() / a)
    }
}

/// Froude–Krylov coefficients per unit amplitude of a box of length `l`, beam `b`, draft `t` (m)
/// for a component of wave number `k` (rad/m) travelling at χ = μ − ψ relative to the bow, in
/// water of depth `depth` (None: deep): each DOF [X Y Z K M N] is c_s sin θ + c_c cos θ with θ the
/// component's phase at the waterplane centre O (§5.1). Returns (c_s, c_c), N and N·m per m.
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
    let (hl, hb) = (l / 2.0, b / 2.0);
    let (kx, ky) = (k * chi.cos(), k * chi.sin());
    let (z0, z1, zt) = match depth {
        None => {
            let e = (-k * t).exp();
            ((1.0 - e) / k, (1.0 - (1.0 + k * t) * e) / (k * k), e)
        }
        Some(h) => {
            let ch = (k * h).cosh();
            (
                ((k * h).sinh() - (k * (h - t)).sinh()) / (k * ch),
                ((k * h).cosh() - (k * (h - t)).cosh() - k * t * (k * (h - t)).sinh()) / (k * k * ch),
                (k * (h - t)).cosh() / ch,
            )
        }
    };
    let rg = rho * g;
    let (ex, ey) = (e_fn(kx, hl), e_fn(ky, hb));
    let (gx, gy) = (g_fn(kx, hl), g_fn(ky, hb));
    let (sx, sy) = ((kx * hl).sin(), (ky * hb).sin());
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

#[cfg(test)]
mod tests {
    use super::*;

    fn close(a: f64, b: f64, tol: f64) -> bool {
        ((a - b) / b).abs() < tol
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
    let f = |j: usize| {
        move |w: f64| {
            let (cs, cc) = froude_krylov_box(l, b, t, w * w / g, chi, None, 1025.0, g);
            (cs[j] * cs[j] + cc[j] * cc[j]) * s(w)
        }
    };
    [0usize, 1, 5].map(|j| {
        let fj = f(j);
        let tail = |u: f64| if u <= 0.0 { 0.0 } else { fj(1.0 / u) / (u * u) };
        let scale = fj(w_peak).abs().max(1e-300) * w_peak;
        let tol = 1e-13 * scale;
        let v = crate::quadrature::integrate(&fj, 0.05 * w_peak, w_peak, tol)
            + crate::quadrature::integrate(&fj, w_peak, 3.0 * w_peak, tol)
            + crate::quadrature::integrate(&tail, 0.0, 1.0 / (3.0 * w_peak), tol);
        v.sqrt()
    })
}

/// Second-order (drift) loads d = d̄ + d̃ on X, Y, N (§5.2): d̃ a Gauss–Markov process per DOF with
/// time constant T_d and stationary std D_j = 0.01 H_s σ₁,j (the seed's rule of thumb), mean
/// d̄ = [D_X sgn cos χ̄, D_Y sgn sin χ̄, 0] pushing along the propagation direction.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct DriftLoads {
    /// D_j (N, N, N·m).
    pub scale: [f64; 3],
    /// Mean d̄ (N, N, N·m).
    pub mean: [f64; 3],
    /// T_d (s).
    pub time_constant: f64,
    /// Slowly varying part d̃ now.
    pub slow: [f64; 3],
}

impl DriftLoads {
    /// From significant height H_s (m), σ₁ of [`first_order_load_std`] and χ̄ (rad), T_d (s).
    pub fn new(hs: f64, sigma1: [f64; 3], chi: f64, time_constant: f64) -> Self {
        let scale = sigma1.map(|s| 0.01 * hs * s);
        let sgn = |x: f64| {
            if x > 0.0 {
                1.0
            } else if x < 0.0 {
                -1.0
            } else {
                0.0
            }
        };
        DriftLoads {
            scale,
            mean: [scale[0] * sgn(chi.cos()), scale[1] * sgn(chi.sin()), 0.0],
            time_constant,
            slow: [0.0; 3],
        }
    }

    /// (a, b_j) of the exact step of length h: d̃⁺ = a d̃ + b_j n.
    pub fn step_coefficients(&self, h: f64) -> (f64, [f64; 3]) {
        let a = (-h / self.time_constant).exp();
        let k = (1.0 - (-2.0 * h / self.time_constant).exp()).sqrt();
        (a, self.scale.map(|d| d * k))
    }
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
        let e = [1421002.3841721, 820416.109020865, 44998646.8514888];
        for i in 0..3 {
            assert!((s1[i] / e[i] - 1.0).abs() < 1e-8, "sigma1[{i}] {} vs {}", s1[i], e[i]);
        }
        let d = DriftLoads::new(3.0, s1, chi, 200.0);
        let e = [42630.0715251631, 24612.4832706259, 1349959.40554466];
        for i in 0..3 {
            assert!((d.scale[i] / e[i] - 1.0).abs() < 1e-8);
        }
        assert_eq!(d.mean[2], 0.0);
        assert!(d.mean[0] > 0.0 && d.mean[1] > 0.0, "drift pushes along the propagation direction");
        let (a, b) = d.step_coefficients(1.0);
        assert!((a / 0.995012479192682 - 1.0).abs() < 1e-12 && (b[0] / 4252.37180452903 - 1.0).abs() < 1e-8);
    }
}
