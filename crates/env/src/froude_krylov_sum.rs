//! The first-order Froude–Krylov loads of a whole realised sea on a box hull (environment.md §5.1),
//! summed over its components in SIMD lanes: everything that does not depend on the vessel's pose
//! is computed once per realisation and hull; each evaluation (one integrator stage) costs three
//! lane sin/cos per component and no other transcendental — or one, where the hull's phasors at
//! a nearby heading are at hand ([`HullPhasors`]): those two are then rotated to the stage's
//! heading by short polynomials, exactly to round-off.

use crate::wave_loads::BoxHull;
use crate::waves::WaveField;
use vesselsim_core::lanes::{dispatch, sin_cos, sin_cos_n, Isa, LaneKernel, Lanes, Mask};

/// Components per block (the widest lane count of [`vesselsim_core::lanes`]).
const BLOCK: usize = 8;

/// Eight components' pose-independent data, structure of arrays.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Block {
    /// Amplitude A (m).
    amplitude: [f64; BLOCK],
    /// ω (rad/s) and φ (rad): θ = ω t + φ − (k cos μ · x + k sin μ · y).
    omega: [f64; BLOCK],
    phase: [f64; BLOCK],
    /// k cos μ, k sin μ (rad/m); also the hull arguments' u_x = k L/2 cos χ =
    /// L/2 (k cos μ cos ψ + k sin μ sin ψ) and u_y = k B/2 sin χ = B/2 (k sin μ cos ψ − k cos μ sin ψ).
    k_north: [f64; BLOCK],
    k_east: [f64; BLOCK],
    /// 2 A ρ g Z₀, 2 A ρ g Z₁, A ρ g Λ(T) (the depth factors of [`BoxHull::depth_factors`]).
    two_a_z0: [f64; BLOCK],
    two_a_z1: [f64; BLOCK],
    a_zt: [f64; BLOCK],
}

/// A realised sea's components prepared for one box hull: the loads at any (t, x, y, ψ) are
/// Σ_i A_i (c_s,i sin θ_i + c_c,i cos θ_i) (§5.1), θ_i = ω_i t − k_i (x cos μ_i + y sin μ_i) + φ_i,
/// χ_i = μ_i − ψ, in N and N·m about the waterplane centre. Padding components repeat the last
/// component with zero amplitude and contribute exactly nothing.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct FroudeKrylovTable {
    blocks: Vec<Block>,
    /// L, B, L/2, B/2, (L/2)², (B/2)² (m, m²).
    length: f64,
    beam: f64,
    half_l: f64,
    half_b: f64,
    half_l_sq: f64,
    half_b_sq: f64,
    /// 2 (L/2)², 2 (B/2)² (m²).
    half_l_sq_2: f64,
    half_b_sq_2: f64,
    /// The largest k L/2 or k B/2 (rad): |Δu| ≤ it · |Δψ| for a change of heading Δψ.
    max_k_half: f64,
}

/// The hull arguments of every component at one heading ψ_a (an anchor): u_x = k L/2 cos χ,
/// u_y = k B/2 sin χ with χ = μ − ψ_a, and their sines and cosines. At a heading ψ near ψ_a
/// ([`FroudeKrylovTable::loads_near`]) each phasor is the anchor's rotated by Δu = u(ψ) − u(ψ_a):
/// sin(u_a + Δu) = sin u_a + (sin u_a (cos Δu − 1) + cos u_a sin Δu), and likewise the cosine,
/// with Taylor polynomials of sin Δu and cos Δu − 1 for |Δu| ≤ [`ROTATION_LIMIT`] — a block of
/// components with a larger Δu is evaluated afresh.
#[derive(Clone, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct HullPhasors {
    /// ψ_a (rad).
    psi: f64,
    blocks: Vec<PhasorBlock>,
}

impl HullPhasors {
    /// The anchor's heading ψ_a (rad).
    pub fn heading(&self) -> f64 {
        self.psi
    }
}

/// Eight components' hull arguments (rad) and their sines and cosines at the anchor.
#[derive(Clone, Copy, Debug, Default, PartialEq, serde::Serialize, serde::Deserialize)]
struct PhasorBlock {
    ux: [f64; BLOCK],
    sx: [f64; BLOCK],
    cx: [f64; BLOCK],
    uy: [f64; BLOCK],
    sy: [f64; BLOCK],
    cy: [f64; BLOCK],
}

/// The largest |Δu| (rad) a hull phasor is rotated by: the Taylor polynomials of
/// [`rotate`] truncate below 3·10⁻¹⁷ relative there.
pub const ROTATION_LIMIT: f64 = 0.125;

impl FroudeKrylovTable {
    /// The table of `field` on `hull`.
    pub fn new(field: &WaveField, hull: &BoxHull) -> Self {
        let zero = [0.0; BLOCK];
        let empty = Block {
            amplitude: zero,
            omega: zero,
            phase: zero,
            k_north: zero,
            k_east: zero,
            two_a_z0: zero,
            two_a_z1: zero,
            a_zt: zero,
        };
        let rg = hull.rho * hull.g;
        let mut max_k_half = 0.0f64;
        let n = field.components.len();
        let mut blocks = vec![empty; n.div_ceil(BLOCK)];
        // the padding after the last component repeats it (its hull arguments, so the padded
        // lanes take the same branches as it does) with zero amplitude
        for i in 0..blocks.len() * BLOCK {
            let c = &field.components[i.min(n - 1)];
            let a = if i < n { c.amplitude } else { 0.0 };
            let (b, j) = (&mut blocks[i / BLOCK], i % BLOCK);
            let (sin_mu, cos_mu) = c.direction.sin_cos();
            let f = hull.depth_factors(c.wave_number);
            b.amplitude[j] = a;
            b.omega[j] = c.frequency;
            b.phase[j] = c.phase;
            b.k_north[j] = c.wave_number * cos_mu;
            b.k_east[j] = c.wave_number * sin_mu;
            b.two_a_z0[j] = 2.0 * (a * rg * f.z0());
            b.two_a_z1[j] = 2.0 * (a * rg * f.z1());
            b.a_zt[j] = a * rg * f.zt();
            max_k_half = max_k_half.max(c.wave_number * hull.length.max(hull.beam) / 2.0);
        }
        FroudeKrylovTable {
            blocks,
            length: hull.length,
            beam: hull.beam,
            half_l: hull.length / 2.0,
            half_b: hull.beam / 2.0,
            half_l_sq: hull.length * hull.length / 4.0,
            half_b_sq: hull.beam * hull.beam / 4.0,
            half_l_sq_2: 2.0 * (hull.length * hull.length / 4.0),
            half_b_sq_2: 2.0 * (hull.beam * hull.beam / 4.0),
            max_k_half,
        }
    }

    /// max(k L/2, k B/2) over the components (rad).
    pub fn max_k_half(&self) -> f64 {
        self.max_k_half
    }

    /// The largest hull rotation (rad) a stage at a heading within `turn` (rad) of ψ (rad) needs
    /// from `anchor`: max(k L/2, k B/2) (|ψ − ψ_a| + turn) bounds every |Δu|. A stage within
    /// [`ROTATION_LIMIT`] of the anchor everywhere rotates every component; beyond it, blocks
    /// past the limit are evaluated afresh.
    pub fn rotation_bound(&self, anchor: &HullPhasors, psi: f64, turn: f64) -> f64 {
        self.max_k_half * ((psi - anchor.psi).abs() + turn)
    }

    /// Set `anchor` to this table's hull phasors at heading ψ (rad), reusing its storage.
    pub fn anchor_at(&self, psi: f64, anchor: &mut HullPhasors) {
        anchor.psi = psi;
        anchor.blocks.resize(self.blocks.len(), PhasorBlock::default());
        let (sin_psi, cos_psi) = psi.sin_cos();
        dispatch(AnchorKernel { table: self, cos_psi, sin_psi, out: &mut anchor.blocks })
    }

    /// Loads [X Y Z K M N] (N, N·m) at time t (s) on the hull at NED (x, y) (m) with heading ψ (rad).
    pub fn loads(&self, t: f64, x: f64, y: f64, psi: f64) -> [f64; 6] {
        let (sin_psi, cos_psi) = psi.sin_cos();
        dispatch(LoadsKernel { table: self, anchor: None, at_anchor: false, t, x, y, cos_psi, sin_psi })
    }

    /// [`FroudeKrylovTable::loads`] with the hull phasors rotated from `anchor` (a heading near
    /// ψ; see [`HullPhasors`]): the same loads to round-off, two of the three sin/cos per
    /// component replaced by short polynomials.
    pub fn loads_near(&self, anchor: &HullPhasors, t: f64, x: f64, y: f64, psi: f64) -> [f64; 6] {
        let (sin_psi, cos_psi) = psi.sin_cos();
        let at_anchor = psi == anchor.psi;
        let anchor = (anchor.blocks.len() == self.blocks.len()).then_some(anchor);
        dispatch(LoadsKernel { table: self, anchor, at_anchor, t, x, y, cos_psi, sin_psi })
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

/// (L/2 cos ψ, L/2 sin ψ, B/2 cos ψ, B/2 sin ψ) of a stage's heading ψ in every lane.
#[derive(Clone, Copy)]
struct Heading<I: Isa> {
    lc: Lanes<I>,
    ls: Lanes<I>,
    bc: Lanes<I>,
    bs: Lanes<I>,
}

impl<I: Isa> Heading<I> {
    #[inline(always)]
    fn new(isa: I, tb: &FroudeKrylovTable, cos_psi: f64, sin_psi: f64) -> Self {
        Heading {
            lc: Lanes::splat(isa, tb.half_l * cos_psi),
            ls: Lanes::splat(isa, tb.half_l * sin_psi),
            bc: Lanes::splat(isa, tb.half_b * cos_psi),
            bs: Lanes::splat(isa, tb.half_b * sin_psi),
        }
    }
}

/// The hull arguments u_x = L/2 (k_N cos ψ + k_E sin ψ) = k L/2 cos χ and
/// u_y = B/2 (k_E cos ψ − k_N sin ψ) = k B/2 sin χ (χ = μ − ψ) of lanes `o..o + W` of block `b`.
#[inline(always)]
fn hull_arguments<I: Isa>(isa: I, b: &Block, o: usize, h: Heading<I>) -> (Lanes<I>, Lanes<I>) {
    let (kn, ke) = (Lanes::load(isa, &b.k_north[o..]), Lanes::load(isa, &b.k_east[o..]));
    (kn.mul_add(h.lc, ke * h.ls), ke.mul_add(h.bc, -(kn * h.bs)))
}

/// (sin(u_a + d), cos(u_a + d)) from s = sin u_a, c = cos u_a and |d| ≤ [`ROTATION_LIMIT`]:
/// sin d = d − d³/3! + … + d⁹/9! and cos d − 1 = −d²/2! + … − d¹⁰/10! (Taylor; the first term
/// left out is below 3·10⁻¹⁷ relative at the limit; the polynomials in z = d² by Estrin's scheme,
/// depth 2 and 3 where Horner's is 4 and 5 — the rotation is latency-bound, 4 % of a stage), then
/// the angle-sum formulas with the small parts added last.
#[inline(always)]
fn rotate<I: Isa>(s: Lanes<I>, c: Lanes<I>, d: Lanes<I>) -> (Lanes<I>, Lanes<I>) {
    let l = |v: f64| d.splat_like(v);
    let z = d * d;
    let z2 = z * z;
    let ps = z2.mul_add(z.mul_add(l(1.0 / 362_880.0), l(-1.0 / 5040.0)), z.mul_add(l(1.0 / 120.0), l(-1.0 / 6.0)));
    let sin_d = (d * z).mul_add(ps, d);
    let pc = z2.mul_add(
        z2.mul_add(l(-1.0 / 3_628_800.0), z.mul_add(l(1.0 / 40_320.0), l(-1.0 / 720.0))),
        z.mul_add(l(1.0 / 24.0), l(-0.5)),
    );
    let cos_d_minus_1 = z * pc;
    (s + s.mul_add(cos_d_minus_1, c * sin_d), c + c.mul_add(cos_d_minus_1, -(s * sin_d)))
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
    anchor: Option<&'a HullPhasors>,
    /// ψ is the anchor's heading: its phasors are the stage's, as they are.
    at_anchor: bool,
    t: f64,
    x: f64,
    y: f64,
    cos_psi: f64,
    sin_psi: f64,
}

/// Blocks per chunk of [`LoadsKernel`]: the hull coefficients of 16 components are made in one
/// pass and summed with the phases in a second, each pass with few enough live values to stay
/// in registers.
const CHUNK: usize = 2;

/// One block's hull coefficients at a stage's heading, [X_s, Y_s, K_s, M_s, Z_c, N_c]: the
/// block's loads are X = Σ X_s sin θ, Z = Σ Z_c cos θ, and so on (§5.1).
type HullCoefficients = [[f64; BLOCK]; 6];

impl LaneKernel for LoadsKernel<'_> {
    type Output = [f64; 6];

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> [f64; 6] {
        let tb = self.table;
        let zero = Lanes::splat(isa, 0.0);
        // the sums in six locals (an array of them is kept in memory, its updates chained
        // through store forwarding)
        let (mut ax, mut ay, mut az, mut ak, mut am, mut an) = (zero, zero, zero, zero, zero, zero);
        let heading = Heading::new(isa, tb, self.cos_psi, self.sin_psi);
        let mut coefficients = [[[0.0; BLOCK]; 6]; CHUNK];
        for (ci, blocks) in tb.blocks.chunks(CHUNK).enumerate() {
            // pass 1: the hull coefficients (the heading's part)
            for (j, b) in blocks.iter().enumerate() {
                let anchor = self.anchor.map(|a| &a.blocks[ci * CHUNK + j]);
                let mut o = 0;
                while o < BLOCK {
                    hull_coefficients(isa, tb, b, anchor, self.at_anchor, o, heading, &mut coefficients[j]);
                    o += I::W;
                }
            }
            // pass 2: the phases (the time's and the position's part) and the sums, two lane
            // vectors at a time (one sin/cos alone is bound by its latency)
            let slots = blocks.len() * BLOCK / I::W;
            let mut v = 0;
            while v < slots {
                let pair = v + 1 < slots;
                let (j0, o0) = (v * I::W / BLOCK, v * I::W % BLOCK);
                let (j1, o1) = if pair { ((v + 1) * I::W / BLOCK, (v + 1) * I::W % BLOCK) } else { (j0, o0) };
                let th0 = phase(isa, &blocks[j0], o0, self.t, self.x, self.y);
                let th1 = phase(isa, &blocks[j1], o1, self.t, self.x, self.y);
                let [(s0, c0), (s1, c1)] = sin_cos_n([th0, th1]);
                let (k0, k1) = (&coefficients[j0], &coefficients[j1]);
                let l0 = |i: usize| Lanes::load(isa, &k0[i][o0..]);
                let l1 = |i: usize| Lanes::load(isa, &k1[i][o1..]);
                ax = l0(0).mul_add(s0, ax);
                ay = l0(1).mul_add(s0, ay);
                ak = l0(2).mul_add(s0, ak);
                am = l0(3).mul_add(s0, am);
                az = l0(4).mul_add(c0, az);
                an = l0(5).mul_add(c0, an);
                if pair {
                    ax = l1(0).mul_add(s1, ax);
                    ay = l1(1).mul_add(s1, ay);
                    ak = l1(2).mul_add(s1, ak);
                    am = l1(3).mul_add(s1, am);
                    az = l1(4).mul_add(c1, az);
                    an = l1(5).mul_add(c1, an);
                }
                v += 2;
            }
        }
        [ax.reduce_sum(), ay.reduce_sum(), az.reduce_sum(), ak.reduce_sum(), am.reduce_sum(), an.reduce_sum()]
    }
}

/// The hull coefficients (see [`HullCoefficients`]) of lanes `o..o + W` of block `b` at the
/// stage's `heading` into `out`: the phasors of u_x and u_y the anchor's at its heading
/// (`at_anchor`), rotated from it where every lane is within [`ROTATION_LIMIT`] of it, else
/// evaluated afresh; E and G with one
/// division where no |u| is below 10⁻⁴, else by [`e_and_g`] with its series.
#[allow(clippy::too_many_arguments)]
#[inline(always)]
fn hull_coefficients<I: Isa>(
    isa: I,
    tb: &FroudeKrylovTable,
    b: &Block,
    anchor: Option<&PhasorBlock>,
    at_anchor: bool,
    o: usize,
    heading: Heading<I>,
    out: &mut HullCoefficients,
) {
    // no closure around lane arithmetic here (see vesselsim_core::fleet::lanes)
    let l = |a: &[f64; BLOCK]| Lanes::load(isa, &a[o..]);
    let (ux, sx, cx, uy, sy, cy) = match anchor {
        Some(a) if at_anchor => (l(&a.ux), l(&a.sx), l(&a.cx), l(&a.uy), l(&a.sy), l(&a.cy)),
        _ => {
            let (ux, uy) = hull_arguments(isa, b, o, heading);
            let mut near = None;
            if let Some(a) = anchor {
                let (dx, dy) = (ux - l(&a.ux), uy - l(&a.uy));
                let limit = Lanes::splat(isa, ROTATION_LIMIT);
                if !(!dx.abs().le(limit) | !dy.abs().le(limit)).any() {
                    near = Some((a, dx, dy));
                }
            }
            let [(sx, cx), (sy, cy)] = if let Some((a, dx, dy)) = near {
                [rotate(l(&a.sx), l(&a.cx), dx), rotate(l(&a.sy), l(&a.cy), dy)]
            } else {
                sin_cos_n([ux, uy])
            };
            (ux, sx, cx, uy, sy, cy)
        }
    };
    let small = Lanes::splat(isa, 1e-4);
    let (ex, gx, ey, gy) = if (!small.le(ux.abs()) | !small.le(uy.abs())).any() {
        let (ex, gx) = e_and_g(ux, sx, cx, tb.length, tb.half_l_sq);
        let (ey, gy) = e_and_g(uy, sy, cy, tb.beam, tb.half_b_sq);
        (ex, gx, ey, gy)
    } else {
        // 1/u_x and 1/u_y from one division
        let p = Lanes::splat(isa, 1.0) / (ux * uy);
        let (ix, iy) = (uy * p, ux * p);
        let ex = sx * ix * tb.length;
        let gx = (sx - ux * cx) * ix * ix * tb.half_l_sq_2;
        let ey = sy * iy * tb.beam;
        let gy = (sy - uy * cy) * iy * iy * tb.half_b_sq_2;
        (ex, gx, ey, gy)
    };
    let (two_a0, two_a1, at) = (l(&b.two_a_z0), l(&b.two_a_z1), l(&b.a_zt));
    (-(two_a0 * ey * sx)).store(&mut out[0][o..]);
    (-(two_a0 * ex * sy)).store(&mut out[1][o..]);
    (ex * two_a1.mul_add(sy, -(at * gy))).store(&mut out[2][o..]);
    (ey * at.mul_add(gx, -(two_a1 * sx))).store(&mut out[3][o..]);
    (-(at * ex * ey)).store(&mut out[4][o..]);
    (two_a0 * sy.mul_add(gx, -(sx * gy))).store(&mut out[5][o..]);
}

/// Fills the anchor's blocks at one heading ([`FroudeKrylovTable::anchor_at`]).
struct AnchorKernel<'a> {
    table: &'a FroudeKrylovTable,
    cos_psi: f64,
    sin_psi: f64,
    out: &'a mut [PhasorBlock],
}

impl LaneKernel for AnchorKernel<'_> {
    type Output = ();

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) {
        let heading = Heading::new(isa, self.table, self.cos_psi, self.sin_psi);
        for (b, a) in self.table.blocks.iter().zip(self.out.iter_mut()) {
            let mut o = 0;
            while o < BLOCK {
                let (ux, uy) = hull_arguments(isa, b, o, heading);
                let [(sx, cx), (sy, cy)] = sin_cos_n([ux, uy]);
                ux.store(&mut a.ux[o..]);
                sx.store(&mut a.sx[o..]);
                cx.store(&mut a.cx[o..]);
                uy.store(&mut a.uy[o..]);
                sy.store(&mut a.sy[o..]);
                cy.store(&mut a.cy[o..]);
                o += I::W;
            }
        }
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
                    let got = dispatch_at(
                        level,
                        LoadsKernel {
                            table: &tb,
                            anchor: None,
                            at_anchor: false,
                            t,
                            x,
                            y,
                            cos_psi: psi.cos(),
                            sin_psi: psi.sin(),
                        },
                    );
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

    #[test]
    fn a_rotated_phasor_is_the_phasor_of_the_sum() {
        // sin/cos(u + d) by rotation against libm at u + d, over |d| up to the limit
        struct Rot<'a>(&'a [f64], &'a [f64]);
        impl LaneKernel for Rot<'_> {
            type Output = f64;
            #[inline(always)]
            fn run<I: Isa>(self, isa: I) -> f64 {
                let mut worst = 0.0f64;
                for (u, d) in self.0.chunks_exact(I::W).zip(self.1.chunks_exact(I::W)) {
                    let (s0, c0) = sin_cos_n([Lanes::load(isa, u)])[0];
                    let (s, c) = rotate(s0, c0, Lanes::load(isa, d));
                    let (s, c) = (s.to_array(), c.to_array());
                    for i in 0..I::W {
                        let (es, ec) = (u[i] + d[i]).sin_cos();
                        worst = worst.max((s[i] - es).abs()).max((c[i] - ec).abs());
                    }
                }
                worst
            }
        }
        let mut us = Vec::new();
        let mut ds = Vec::new();
        for i in 0..4000 {
            // multiples of 2⁻¹⁰ below 128: u + d is exact
            us.push(-100.0 + 0.078_125 * i as f64 + 3.0 / 1024.0);
            ds.push(ROTATION_LIMIT * ((i % 257) as f64 / 128.0 - 1.0));
        }
        for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            let w = dispatch_at(level, Rot(&us, &ds));
            // the anchor's 2 ulp and the rotation's rounding: a few ε absolute
            assert!(w <= 4.0 * f64::EPSILON, "{level:?}: worst {w:e}");
        }
    }

    #[test]
    fn the_loads_near_an_anchor_are_the_loads() {
        let hull = BoxHull { length: 160.0, beam: 23.0, draft: 8.0, depth: None, rho: 1025.0, g: 9.81 };
        for f in [sea(37, 1), sea(20, 5)] {
            let tb = FroudeKrylovTable::new(&f, &hull);
            let mut anchor = HullPhasors::default();
            for (t, x, y, psi) in
                [(3600.0, 25_000.0, 1_000.0, 0.3), (12.5, 30.0, -10.0, 0.4 - std::f64::consts::FRAC_PI_2)]
            {
                let (e, tol) = reference(&f, &hull, t, x, y, psi);
                // anchors 0, 1e-4 (every block rotated: |Δu| ≤ 0.1 · 1e-4 · 80 ≪ the limit),
                // 2e-3 (some blocks rotated, some afresh) and 0.5 rad (all afresh) away
                for d_psi in [0.0, 1e-4, -2e-3, 0.5] {
                    tb.anchor_at(psi - d_psi, &mut anchor);
                    let bound = tb.rotation_bound(&anchor, psi, 1e-3);
                    assert!((bound - tb.max_k_half * (d_psi.abs() + 1e-3)).abs() <= 1e-12 * bound);
                    for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
                        let got = dispatch_at(
                            level,
                            LoadsKernel {
                                table: &tb,
                                anchor: Some(&anchor),
                                at_anchor: d_psi == 0.0,
                                t,
                                x,
                                y,
                                cos_psi: psi.cos(),
                                sin_psi: psi.sin(),
                            },
                        );
                        for i in 0..6 {
                            assert!(
                                (got[i] - e[i]).abs() <= tol[i],
                                "{level:?} Δψ {d_psi} [{i}]: {} vs {} (tolerance {})",
                                got[i],
                                e[i],
                                tol[i]
                            );
                        }
                    }
                }
            }
        }
    }
}
