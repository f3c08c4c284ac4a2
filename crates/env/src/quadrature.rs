//! Adaptive quadrature for spectral integrals (normalisation constants, moments, band energies,
//! load variances): Gauss–Kronrod 7–15 on each interval, bisected until QUADPACK's error estimate
//! (the two rules' difference, scaled) meets the tolerance or the round-off of the sum.

// the published 33-digit values, as printed
#![allow(clippy::excessive_precision)]

/// Kronrod 15-point abscissae on [−1, 1] (non-negative half; the Gauss 7-point nodes are every
/// other one, starting with the second) and weights (Piessens et al. 1983, QUADPACK).
const XGK: [f64; 8] = [
    0.991_455_371_120_812_639_206_854_697_526_329,
    0.949_107_912_342_758_524_526_189_684_047_851,
    0.864_864_423_359_769_072_789_712_788_640_926,
    0.741_531_185_599_394_439_863_864_773_280_788,
    0.586_087_235_467_691_130_294_144_845_693_013,
    0.405_845_151_377_397_166_906_606_412_076_961,
    0.207_784_955_007_898_467_600_689_403_773_245,
    0.0,
];
const WGK: [f64; 8] = [
    0.022_935_322_010_529_224_963_732_008_058_970,
    0.063_092_092_629_978_553_290_700_663_189_204,
    0.104_790_010_322_250_183_839_876_322_541_518,
    0.140_653_259_715_525_918_745_189_590_510_238,
    0.169_004_726_639_267_902_826_583_426_598_550,
    0.190_350_578_064_785_409_913_256_402_421_014,
    0.204_432_940_075_298_892_414_161_999_234_649,
    0.209_482_141_084_727_828_012_999_174_891_714,
];
/// Gauss 7-point weights of the nodes XGK[1], XGK[3], XGK[5], XGK[7].
const WG: [f64; 4] = [
    0.129_484_966_168_869_693_270_611_432_679_082,
    0.279_705_391_489_276_667_901_467_771_423_780,
    0.381_830_050_505_118_944_950_369_775_488_975,
    0.417_959_183_673_469_387_755_102_040_816_327,
];

/// ∫_a^b f to absolute tolerance `tol` (adaptive Gauss–Kronrod 7–15).
pub fn integrate(f: &dyn Fn(f64) -> f64, a: f64, b: f64, tol: f64) -> f64 {
    integrate_n(&|x| [f(x)], a, b, [tol])[0]
}

/// At most this many intervals are refined in one integral (≈ 15·2·10⁵ evaluations): a tolerance
/// below what the integrand's round-off allows ends there instead of splitting without end.
pub const MAX_INTERVALS: usize = 100_000;

/// ∫_a^b of the `N` components of f at once, each to its absolute tolerance `tol[j]`: one
/// evaluation of f serves all components (the intervals are split until every one is met, or
/// [`MAX_INTERVALS`] were refined).
pub fn integrate_n<const N: usize>(f: &dyn Fn(f64) -> [f64; N], a: f64, b: f64, tol: [f64; N]) -> [f64; N] {
    if a == b {
        return [0.0; N];
    }
    let mut budget = MAX_INTERVALS;
    gk(f, a, b, tol, 50, &mut budget)
}

fn gk<const N: usize>(
    f: &dyn Fn(f64) -> [f64; N],
    a: f64,
    b: f64,
    tol: [f64; N],
    depth: u32,
    budget: &mut usize,
) -> [f64; N] {
    let (c, h) = (0.5 * (a + b), 0.5 * (b - a));
    // node k of `values`: ∓XGK[k / 2] for k < 14, the centre (XGK[7] = 0) last
    let mut values = [[0.0; N]; 15];
    for i in 0..7 {
        values[2 * i] = f(c - h * XGK[i]);
        values[2 * i + 1] = f(c + h * XGK[i]);
    }
    values[14] = f(c);
    let weight = |k: usize| WGK[k / 2];
    let gauss_weight = |k: usize| if (k / 2) % 2 == 1 { WG[k / 4] } else { 0.0 };
    let mut out = [0.0; N];
    let mut done = true;
    for j in 0..N {
        let (mut kr, mut ga) = (0.0, 0.0);
        for (k, v) in values.iter().enumerate() {
            kr += weight(k) * v[j];
            ga += gauss_weight(k) * v[j];
        }
        // QUADPACK's qk15 error estimate: the rules' difference scaled by the integrand's mean
        // absolute deviation (resasc), raised to 1.5, and a round-off floor
        let mean = 0.5 * kr;
        let (mut asc, mut abs) = (0.0, 0.0);
        for (k, v) in values.iter().enumerate() {
            asc += weight(k) * (v[j] - mean).abs();
            abs += weight(k) * v[j].abs();
        }
        let (kr, asc, abs) = (kr * h, asc * h.abs(), abs * h.abs());
        let mut err = (kr - ga * h).abs();
        if asc != 0.0 && err != 0.0 {
            err = asc * (200.0 * err / asc).powf(1.5).min(1.0);
        }
        out[j] = kr;
        // a NaN estimate is not met
        let met = err <= tol[j].max(50.0 * f64::EPSILON * abs);
        done &= met;
    }
    // stop where the estimate meets the tolerance, at the depth limit, or where the interval
    // cannot be halved
    if done || depth == 0 || *budget == 0 || c <= a || c >= b || !out.iter().all(|v| v.is_finite()) {
        return out;
    }
    *budget -= 1;
    let half = tol.map(|t| t / 2.0);
    let l = gk(f, a, c, half, depth - 1, budget);
    let r = gk(f, c, b, half, depth - 1, budget);
    for j in 0..N {
        out[j] = l[j] + r[j];
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn integrates_known_functions() {
        let v = integrate(&|x: f64| x.sin(), 0.0, std::f64::consts::PI, 1e-13);
        assert!((v - 2.0).abs() < 1e-13, "{v}");
        let g = integrate(&|x: f64| (-x * x).exp(), -8.0, 8.0, 1e-13);
        assert!((g - std::f64::consts::PI.sqrt()).abs() < 1e-13, "{g}");
        // an integrable endpoint singularity: the interval is split towards it
        let s = integrate(&|x: f64| 1.0 / x.sqrt(), 0.0, 1.0, 1e-10);
        assert!((s - 2.0).abs() < 1e-8, "{s}");
        assert_eq!(integrate(&|x: f64| x, 2.0, 2.0, 1e-12), 0.0);
        // several components at once, each to its own tolerance
        let [p, q] = integrate_n(&|x: f64| [x.cos(), x * x], 0.0, 1.0, [1e-14, 1e-14]);
        assert!((p - 1f64.sin()).abs() < 1e-14 && (q - 1.0 / 3.0).abs() < 1e-14);
        // an unreachable tolerance (noise-level integrand) ends at the interval budget
        let noisy = integrate(&|x: f64| 1e-20 * (1e6 * x).sin(), 0.0, 1.0, 1e-300);
        assert!(noisy.is_finite() && noisy.abs() < 1e-20);
        // the 15-point rule is exact for polynomials of degree 22 on one interval
        let e = integrate(&|x: f64| x.powi(22), -1.0, 1.0, 1e-300);
        assert!((e - 2.0 / 23.0).abs() < 1e-15);
    }
}
