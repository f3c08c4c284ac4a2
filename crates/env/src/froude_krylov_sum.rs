//! The first-order Froude–Krylov loads of a whole realised sea on a box hull (environment.md §5.1),
//! summed over its components in SIMD lanes: everything that does not depend on the vessel's pose
//! is computed once per realisation and hull; each evaluation (one integrator stage) costs three
//! lane sin/cos per component and no other transcendental.

use crate::wave_loads::BoxHull;
use crate::waves::WaveField;
use vesselsim_core::lanes::{dispatch, sin_cos, sin_cos_n, Isa, LaneKernel, Lanes, Mask};

/// Components per block (the widest lane count of [`vesselsim_core::lanes`]).
const BLOCK: usize = 8;

/// Eight components' pose-independent data, structure of arrays.
#[derive(Clone, Debug, PartialEq)]
struct Block {
    /// Amplitude A (m).
    amplitude: [f64; BLOCK],
    /// ω (rad/s) and φ (rad): θ = ω t + φ − (k cos μ · x + k sin μ · y).
    omega: [f64; BLOCK],
    phase: [f64; BLOCK],
    /// k cos μ, k sin μ (rad/m).
    k_north: [f64; BLOCK],
    k_east: [f64; BLOCK],
    cos_mu: [f64; BLOCK],
    sin_mu: [f64; BLOCK],
    /// k L/2 and k B/2: u_x = k L/2 cos χ, u_y = k B/2 sin χ.
    k_half_l: [f64; BLOCK],
    k_half_b: [f64; BLOCK],
    /// A ρ g Z₀, A ρ g Z₁, A ρ g Λ(T) (the depth factors of [`BoxHull::depth_factors`]).
    a_z0: [f64; BLOCK],
    a_z1: [f64; BLOCK],
    a_zt: [f64; BLOCK],
}

/// A realised sea's components prepared for one box hull: the loads at any (t, x, y, ψ) are
/// Σ_i A_i (c_s,i sin θ_i + c_c,i cos θ_i) (§5.1), θ_i = ω_i t − k_i (x cos μ_i + y sin μ_i) + φ_i,
/// χ_i = μ_i − ψ, in N and N·m about the waterplane centre. Padding components have zero
/// amplitude and contribute exactly nothing.
#[derive(Clone, Debug, PartialEq)]
pub struct FroudeKrylovTable {
    blocks: Vec<Block>,
    /// L, B, (L/2)², (B/2)² (m, m²).
    length: f64,
    beam: f64,
    half_l_sq: f64,
    half_b_sq: f64,
}

impl FroudeKrylovTable {
    /// The table of `field` on `hull`.
    pub fn new(field: &WaveField, hull: &BoxHull) -> Self {
        let pad = Block {
            amplitude: [0.0; BLOCK],
            omega: [0.0; BLOCK],
            phase: [0.0; BLOCK],
            k_north: [0.0; BLOCK],
            k_east: [0.0; BLOCK],
            cos_mu: [1.0; BLOCK],
            sin_mu: [0.0; BLOCK],
            k_half_l: [1.0; BLOCK],
            k_half_b: [1.0; BLOCK],
            a_z0: [0.0; BLOCK],
            a_z1: [0.0; BLOCK],
            a_zt: [0.0; BLOCK],
        };
        let rg = hull.rho * hull.g;
        let mut blocks = vec![pad; field.components.len().div_ceil(BLOCK)];
        for (i, c) in field.components.iter().enumerate() {
            let (b, j) = (&mut blocks[i / BLOCK], i % BLOCK);
            let (sin_mu, cos_mu) = c.direction.sin_cos();
            let f = hull.depth_factors(c.wave_number);
            b.amplitude[j] = c.amplitude;
            b.omega[j] = c.frequency;
            b.phase[j] = c.phase;
            b.k_north[j] = c.wave_number * cos_mu;
            b.k_east[j] = c.wave_number * sin_mu;
            b.cos_mu[j] = cos_mu;
            b.sin_mu[j] = sin_mu;
            b.k_half_l[j] = c.wave_number * hull.length / 2.0;
            b.k_half_b[j] = c.wave_number * hull.beam / 2.0;
            b.a_z0[j] = c.amplitude * rg * f.z0();
            b.a_z1[j] = c.amplitude * rg * f.z1();
            b.a_zt[j] = c.amplitude * rg * f.zt();
        }
        FroudeKrylovTable {
            blocks,
            length: hull.length,
            beam: hull.beam,
            half_l_sq: hull.length * hull.length / 4.0,
            half_b_sq: hull.beam * hull.beam / 4.0,
        }
    }

    /// Loads [X Y Z K M N] (N, N·m) at time t (s) on the hull at NED (x, y) (m) with heading ψ (rad).
    pub fn loads(&self, t: f64, x: f64, y: f64, psi: f64) -> [f64; 6] {
        let (sin_psi, cos_psi) = psi.sin_cos();
        dispatch(LoadsKernel { table: self, t, x, y, cos_psi, sin_psi })
    }

    /// Elevation ζ = Σ A cos θ (m) at time t (s) and NED (x, y) (m).
    pub fn elevation(&self, t: f64, x: f64, y: f64) -> f64 {
        dispatch(ElevationKernel { table: self, t, x, y })
    }
}

/// θ = ω t + φ − (k_N x + k_E y) of lanes `o..o + W` of block `b`.
#[inline(always)]
fn phase<I: Isa>(isa: I, b: &Block, o: usize, t: f64, x: f64, y: f64) -> Lanes<I> {
    let l = |a: &[f64; BLOCK]| Lanes::load(isa, &a[o..]);
    let (t, x, y) = (Lanes::splat(isa, t), Lanes::splat(isa, x), Lanes::splat(isa, y));
    l(&b.omega).mul_add(t, l(&b.phase)) - l(&b.k_north).mul_add(x, l(&b.k_east) * y)
}

/// E = 2c sin u / u and G = 2c² (sin u − u cos u)/u² of u = a c (§5.1's E(a, c) and G(a, c)),
/// from s = sin u, co = cos u and c² (`c_sq`), with the series E = 2c for |u| < 1e-8 and
/// G = 2c² (u/3 − u³/30) for |u| < 1e-4.
#[inline(always)]
fn e_and_g<I: Isa>(u: Lanes<I>, s: Lanes<I>, co: Lanes<I>, two_c: f64, c_sq: f64) -> (Lanes<I>, Lanes<I>) {
    let l = |v: f64| u.splat_like(v);
    let au = u.abs();
    let tiny: Mask<I> = au.lt(l(1e-8));
    let small: Mask<I> = au.lt(l(1e-4));
    let inv = l(1.0) / Lanes::select(tiny, l(1.0), u);
    let e = Lanes::select(tiny, l(two_c), s * inv * two_c);
    let series = u * (l(1.0 / 3.0) - u * u * (1.0 / 30.0));
    let exact = (s - u * co) * inv * inv;
    let g = Lanes::select(small, series, exact) * (2.0 * c_sq);
    (e, g)
}

struct LoadsKernel<'a> {
    table: &'a FroudeKrylovTable,
    t: f64,
    x: f64,
    y: f64,
    cos_psi: f64,
    sin_psi: f64,
}

impl LaneKernel for LoadsKernel<'_> {
    type Output = [f64; 6];

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> [f64; 6] {
        let tb = self.table;
        let zero = Lanes::splat(isa, 0.0);
        let mut acc = [zero; 6];
        let (cos_psi, sin_psi) = (Lanes::splat(isa, self.cos_psi), Lanes::splat(isa, self.sin_psi));
        for b in &tb.blocks {
            let mut o = 0;
            while o < BLOCK {
                let l = |a: &[f64; BLOCK]| Lanes::load(isa, &a[o..]);
                let theta = phase(isa, b, o, self.t, self.x, self.y);
                // χ = μ − ψ by the difference formulas
                let (cos_mu, sin_mu) = (l(&b.cos_mu), l(&b.sin_mu));
                let cos_chi = cos_mu.mul_add(cos_psi, sin_mu * sin_psi);
                let sin_chi = sin_mu.mul_add(cos_psi, -(cos_mu * sin_psi));
                let (ux, uy) = (l(&b.k_half_l) * cos_chi, l(&b.k_half_b) * sin_chi);
                let [(st, ct), (sx, cx), (sy, cy)] = sin_cos_n([theta, ux, uy]);
                let (ex, gx) = e_and_g(ux, sx, cx, tb.length, tb.half_l_sq);
                let (ey, gy) = e_and_g(uy, sy, cy, tb.beam, tb.half_b_sq);
                let (a0, a1, at) = (l(&b.a_z0), l(&b.a_z1), l(&b.a_zt));
                let two_a0 = a0 * 2.0;
                let two_a1 = a1 * 2.0;
                acc[0] -= two_a0 * ey * sx * st;
                acc[1] -= two_a0 * ex * sy * st;
                acc[2] -= at * ex * ey * ct;
                acc[3] += ex * two_a1.mul_add(sy, -(at * gy)) * st;
                acc[4] += ey * at.mul_add(gx, -(two_a1 * sx)) * st;
                acc[5] += two_a0 * sy.mul_add(gx, -(sx * gy)) * ct;
                o += I::W;
            }
        }
        acc.map(|a| a.reduce_sum())
    }
}

struct ElevationKernel<'a> {
    table: &'a FroudeKrylovTable,
    t: f64,
    x: f64,
    y: f64,
}

impl LaneKernel for ElevationKernel<'_> {
    type Output = f64;

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> f64 {
        let mut acc = Lanes::splat(isa, 0.0);
        for b in &self.table.blocks {
            let mut o = 0;
            while o < BLOCK {
                let (_, ct) = sin_cos(phase(isa, b, o, self.t, self.x, self.y));
                acc = Lanes::load(isa, &b.amplitude[o..]).mul_add(ct, acc);
                o += I::W;
            }
        }
        acc.reduce_sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::spectra::{Jonswap, JonswapNormalisation};
    use vesselsim_core::lanes::{dispatch_at, SimdLevel};

    fn sea(n: usize, m: usize) -> WaveField {
        let j = Jonswap::new(3.0, 9.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let weights = if m == 1 { vec![1.0] } else { crate::spectra::spreading_weights(2.0, m) };
        let mut rng = vesselsim_core::rng::vessel_rng(3, 0, 0);
        let wp = j.peak_frequency();
        WaveField::realise(&|w| j.density(w), 0.5 * wp, 4.0 * wp, n, 0.4, &weights, None, &mut rng)
    }

    /// The scalar sum over the one-off coefficients of `froude_krylov_box`, component by component,
    /// and its round-off bound: each term A (c_s sin θ + c_c cos θ) is known to within
    /// A (|c_s| + |c_c|)(4ε Θ + 1e-13), Θ = |ω t| + |φ| + |k x cos μ| + |k y sin μ| bounding the
    /// rounding of the phase argument and 1e-13 that of the coefficients (their arguments k L/2 are
    /// below 100 rad), plus |∂c/∂χ| δχ for the rounding of χ itself, δχ = 8ε (1 + |μ| + |ψ|)
    /// (the beam-on X is a sine of a rounded zero).
    fn reference(f: &WaveField, h: &BoxHull, t: f64, x: f64, y: f64, psi: f64) -> ([f64; 6], [f64; 6]) {
        let (mut e, mut tol) = ([0.0; 6], [0.0; 6]);
        for c in &f.components {
            let (s, co) = c.direction.sin_cos();
            let theta = c.frequency * t - c.wave_number * (x * co + y * s) + c.phase;
            let big = (c.frequency * t).abs()
                + c.phase.abs()
                + (c.wave_number * x * co).abs()
                + (c.wave_number * y * s).abs();
            let coef = |chi: f64| {
                crate::wave_loads::froude_krylov_box(h.length, h.beam, h.draft, c.wave_number, chi, h.depth, h.rho, h.g)
            };
            let chi = c.direction - psi;
            let (cs, cc) = coef(chi);
            let ((sp, cp), (sm, cm)) = (coef(chi + 1e-6), coef(chi - 1e-6));
            let d_chi = 8.0 * f64::EPSILON * (1.0 + c.direction.abs() + psi.abs());
            for i in 0..6 {
                e[i] += c.amplitude * (cs[i] * theta.sin() + cc[i] * theta.cos());
                let slope = ((sp[i] - sm[i]).abs() + (cp[i] - cm[i]).abs()) / 2e-6;
                tol[i] +=
                    c.amplitude * ((cs[i].abs() + cc[i].abs()) * (4.0 * f64::EPSILON * big + 1e-13) + slope * d_chi);
            }
        }
        (e, tol)
    }

    #[test]
    fn the_lane_sum_equals_the_component_by_component_sum() {
        let hull = BoxHull { length: 160.0, beam: 23.0, draft: 8.0, depth: None, rho: 1025.0, g: 9.81 };
        let shallow = BoxHull { depth: Some(30.0), ..hull };
        // 37 components (not a multiple of the block: padding), and a short-crested 20 x 5 sea
        for (f, h) in [(sea(37, 1), hull), (sea(20, 5), hull), (sea(20, 5), shallow)] {
            let tb = FroudeKrylovTable::new(&f, &h);
            // late and far (large phase arguments), head/beam/quartering and exactly beam-on
            // (u_x = 0 for μ − ψ = π/2 in the long-crested sea: the series branches)
            for (t, x, y, psi) in [
                (0.0, 0.0, 0.0, 0.0),
                (3600.0, 25_000.0, 1_000.0, 0.3),
                (12.5, 30.0, -10.0, 0.4 - std::f64::consts::FRAC_PI_2),
                (1e5, -3e5, 2e4, -2.9),
            ] {
                let (e, tol) = reference(&f, &h, t, x, y, psi);
                for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
                    let got =
                        dispatch_at(level, LoadsKernel { table: &tb, t, x, y, cos_psi: psi.cos(), sin_psi: psi.sin() });
                    for i in 0..6 {
                        assert!(
                            (got[i] - e[i]).abs() <= tol[i],
                            "{level:?} t {t} [{i}]: {} vs {} (tolerance {})",
                            got[i],
                            e[i],
                            tol[i]
                        );
                    }
                }
                let z: f64 = f.elevation(x, y, t);
                let tol_z: f64 = f
                    .components
                    .iter()
                    .map(|c| {
                        let big = (c.frequency * t).abs() + c.phase.abs() + c.wave_number * (x.abs() + y.abs());
                        c.amplitude * (4.0 * f64::EPSILON * big + 1e-15)
                    })
                    .sum();
                assert!((tb.elevation(t, x, y) - z).abs() <= tol_z, "elevation {} vs {z}", tb.elevation(t, x, y));
            }
        }
    }
}
