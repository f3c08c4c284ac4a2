//! [`Real`]: the number type model equations are written over, once, for one vessel (`f64`) and
//! for W vessels in lanes ([`Lanes`]); [`RealVec`], a fixed-size vector of it (states, inputs).
//!
//! The arithmetic of both is IEEE 754 double precision operation by operation (no contraction
//! into FMA), so an equation gives the same bits in a lane as in a scalar, except where it calls
//! [`Real::sin_cos`]: the scalar uses the correctly reduced `f64::sin_cos`, the lanes the
//! polynomial of [`super::sin_cos`] (within 2 ulp).

use super::isa::Isa;
use super::trig;
use super::vector::{Lanes, Mask};
use std::fmt::Debug;
use std::ops::{Add, BitAnd, BitOr, Div, Index, IndexMut, Mul, Neg, Not, Sub};

/// A real number, or W of them in lanes: the operators, `√`, `|·|`, sin/cos, comparisons giving
/// a [`Real::Mask`] and masked selects (a branch of scalar code becomes a select: both sides are
/// computed, each lane keeps its own).
///
/// Constants enter as `x * 0.5` or `x + 1.0` (an f64 on the right), or `x.lit(v)` for a lone one.
pub trait Real:
    Copy
    + Send
    + Sync
    + Debug
    + 'static
    + Add<Output = Self>
    + Sub<Output = Self>
    + Mul<Output = Self>
    + Div<Output = Self>
    + Neg<Output = Self>
    + Add<f64, Output = Self>
    + Sub<f64, Output = Self>
    + Mul<f64, Output = Self>
    + Div<f64, Output = Self>
{
    /// Conditions, one per lane (`bool` for a scalar).
    type Mask: Copy + BitAnd<Output = Self::Mask> + BitOr<Output = Self::Mask> + Not<Output = Self::Mask>;

    /// The constant `v` in every lane (of the kind of `self`).
    fn lit(self, v: f64) -> Self;
    /// √x (correctly rounded).
    fn sqrt(self) -> Self;
    /// |x|.
    fn abs(self) -> Self;
    /// (sin x, cos x).
    fn sin_cos(self) -> (Self, Self);
    /// arctan x (rad, in [−π/2, π/2]); fdlibm's in both forms (< 1 ulp, the same bits).
    fn atan(self) -> Self;
    /// eˣ; fdlibm's in both forms (< 1 ulp, the same bits).
    fn exp(self) -> Self;
    /// atan2(y = self, x) (rad, in [−π, π]): [`Real::atan`] of y/x, plus π with the sign of y
    /// where x < 0; ±π/2 (the sign of y) where x = ±0; IEEE's signed zeros and ±π for y = ±0.
    /// The same bits in both forms; within 2 ulp of libm for finite arguments (the ratio is
    /// rounded once). Pairs of infinities give NaN.
    #[inline(always)]
    fn atan2(self, x: Self) -> Self {
        let (y, zero) = (self, self.lit(0.0));
        let pi = y.lit(std::f64::consts::PI).copysign(y);
        let a = (y / x).atan();
        let a = Self::select(x.lt(zero), a + pi, a);
        let x_zero = x.eq(zero);
        let a = Self::select(x_zero, y.lit(std::f64::consts::FRAC_PI_2).copysign(y), a);
        // y = ±0 on x = ±0: ±0 for +0, ±π for −0
        let x_negative_zero = x_zero & x.lit(1.0).copysign(x).lt(zero);
        let on_zero = Self::select(x_negative_zero, pi, zero.copysign(y));
        Self::select(x_zero & y.eq(zero), on_zero, a)
    }
    /// The larger of x and b; b if x is NaN, x if b is NaN (as `f64::max`).
    #[inline(always)]
    fn max(self, b: Self) -> Self {
        Self::select(self.lt(b) | !self.eq(self), b, self)
    }
    /// |x| with the sign of `sign`.
    fn copysign(self, sign: Self) -> Self;
    /// x < b (false for NaN).
    fn lt(self, b: Self) -> Self::Mask;
    /// x ≤ b (false for NaN).
    fn le(self, b: Self) -> Self::Mask;
    /// x ≥ b (false for NaN).
    #[inline(always)]
    fn ge(self, b: Self) -> Self::Mask {
        b.le(self)
    }
    /// x = b (false for NaN).
    #[inline(always)]
    fn eq(self, b: Self) -> Self::Mask {
        self.le(b) & b.le(self)
    }
    /// Where `m`: `a`, else `b`.
    fn select(m: Self::Mask, a: Self, b: Self) -> Self;
    /// Whether any lane of `m` is set.
    fn any(m: Self::Mask) -> bool;
    /// The lanes as f64 values, in `[..W]`.
    fn lanes(self) -> [f64; 8];
    /// Values per vector: 1 for `f64`, W for lanes.
    const LANES: usize;
    /// A vector of the kind of `self` holding `a[..LANES]` (the inverse of [`Real::lanes`]): the
    /// way back from per-lane scalar work, such as a lookup in each lane's own table.
    fn with_lanes(self, a: &[f64; 8]) -> Self;
}

impl Real for f64 {
    type Mask = bool;

    #[inline(always)]
    fn lit(self, v: f64) -> f64 {
        v
    }
    #[inline(always)]
    fn sqrt(self) -> f64 {
        f64::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> f64 {
        f64::abs(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (f64, f64) {
        f64::sin_cos(self)
    }
    #[inline(always)]
    fn atan(self) -> f64 {
        // the lanes' fdlibm kernel on one lane, so scalar and lanes agree bit for bit
        super::atan(Lanes::splat(super::Baseline(()), self)).to_array()[0]
    }
    #[inline(always)]
    fn exp(self) -> f64 {
        super::exp(Lanes::splat(super::Baseline(()), self)).to_array()[0]
    }
    #[inline(always)]
    fn copysign(self, sign: f64) -> f64 {
        f64::copysign(self, sign)
    }
    #[inline(always)]
    fn lt(self, b: f64) -> bool {
        self < b
    }
    #[inline(always)]
    fn le(self, b: f64) -> bool {
        self <= b
    }
    #[inline(always)]
    fn select(m: bool, a: f64, b: f64) -> f64 {
        if m {
            a
        } else {
            b
        }
    }
    #[inline(always)]
    fn any(m: bool) -> bool {
        m
    }
    #[inline(always)]
    fn lanes(self) -> [f64; 8] {
        [self; 8]
    }
    const LANES: usize = 1;
    #[inline(always)]
    fn with_lanes(self, a: &[f64; 8]) -> f64 {
        a[0]
    }
}

impl<I: Isa> Real for Lanes<I> {
    type Mask = Mask<I>;

    #[inline(always)]
    fn lit(self, v: f64) -> Self {
        self.splat_like(v)
    }
    #[inline(always)]
    fn sqrt(self) -> Self {
        Lanes::sqrt(self)
    }
    #[inline(always)]
    fn abs(self) -> Self {
        Lanes::abs(self)
    }
    #[inline(always)]
    fn sin_cos(self) -> (Self, Self) {
        trig::sin_cos(self)
    }
    #[inline(always)]
    fn atan(self) -> Self {
        super::atan(self)
    }
    #[inline(always)]
    fn exp(self) -> Self {
        super::exp(self)
    }
    #[inline(always)]
    fn copysign(self, sign: Self) -> Self {
        // sign ^ |sign| is the sign bit alone
        let a = Lanes::abs(self);
        a.xor(sign.xor(Lanes::abs(sign)))
    }
    #[inline(always)]
    fn lt(self, b: Self) -> Mask<I> {
        Lanes::lt(self, b)
    }
    #[inline(always)]
    fn le(self, b: Self) -> Mask<I> {
        Lanes::le(self, b)
    }
    #[inline(always)]
    fn select(m: Mask<I>, a: Self, b: Self) -> Self {
        Lanes::select(m, a, b)
    }
    #[inline(always)]
    fn any(m: Mask<I>) -> bool {
        m.any()
    }
    #[inline(always)]
    fn lanes(self) -> [f64; 8] {
        self.to_array()
    }
    const LANES: usize = I::W;
    #[inline(always)]
    fn with_lanes(self, a: &[f64; 8]) -> Self {
        Lanes::from_array(self.isa(), a)
    }
}

/// `N` values of a [`Real`]: a state or input vector, for one vessel or W in lanes (structure of
/// arrays: element j of every lane together). Adds and scales element by element, so the
/// integrators step it like a state vector.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealVec<R, const N: usize>(pub [R; N]);

/// A fixed-size vector of [`Real`] elements that integrators step: [`RealVec`] (the form every
/// [`crate::vessel::StateVector`] has over any `R`, see its `Of`).
pub trait RealVector<R: Real>:
    Copy + Send + Sync + Debug + Add<Output = Self> + Mul<f64, Output = Self> + Index<usize, Output = R> + IndexMut<usize>
{
    /// Number of elements.
    const DIM: usize;
    /// Every element `v`.
    fn filled(v: R) -> Self;
    /// The elements.
    fn as_slice(&self) -> &[R];
    /// The elements, mutable.
    fn as_mut_slice(&mut self) -> &mut [R];
}

impl<R: Real, const N: usize> RealVector<R> for RealVec<R, N> {
    const DIM: usize = N;
    #[inline(always)]
    fn filled(v: R) -> Self {
        RealVec([v; N])
    }
    #[inline(always)]
    fn as_slice(&self) -> &[R] {
        &self.0
    }
    #[inline(always)]
    fn as_mut_slice(&mut self) -> &mut [R] {
        &mut self.0
    }
}

impl<R, const N: usize> Index<usize> for RealVec<R, N> {
    type Output = R;
    #[inline(always)]
    fn index(&self, i: usize) -> &R {
        &self.0[i]
    }
}

impl<R, const N: usize> IndexMut<usize> for RealVec<R, N> {
    #[inline(always)]
    fn index_mut(&mut self, i: usize) -> &mut R {
        &mut self.0[i]
    }
}

impl<R: Real, const N: usize> Add for RealVec<R, N> {
    type Output = Self;
    #[inline(always)]
    fn add(mut self, b: Self) -> Self {
        for i in 0..N {
            self.0[i] = self.0[i] + b.0[i];
        }
        self
    }
}

impl<R: Real, const N: usize> Mul<f64> for RealVec<R, N> {
    type Output = Self;
    #[inline(always)]
    fn mul(mut self, h: f64) -> Self {
        for v in self.0.iter_mut() {
            *v = *v * h;
        }
        self
    }
}

#[cfg(test)]
mod tests {
    use super::super::dispatch::{dispatch_at, LaneKernel, SimdLevel};
    use super::*;

    /// Scalar and lanes agree bit for bit on everything but sin/cos (within 2 ulp).
    struct Agree;
    impl LaneKernel for Agree {
        type Output = ();
        #[inline(always)]
        fn run<I: Isa>(self, isa: I) {
            let src = [1.5, -2.0, 0.0, -0.0, 7.25, -1e-300, 3.0e8, f64::NAN];
            let x = Lanes::load(isa, &src);
            let y = x.lit(-3.0);
            for i in 0..I::W {
                let s = src[i];
                let same = |a: f64, b: f64| a.to_bits() == b.to_bits() || (a.is_nan() && b.is_nan());
                assert!(same(Real::copysign(y, x).lanes()[i], Real::copysign(-3.0, s)), "copysign {s}");
                assert!(same(Real::sqrt(x.abs()).lanes()[i], s.abs().sqrt()));
                let m = Real::select(Real::ge(x, y.lit(0.0)), x, y);
                assert!(same(m.lanes()[i], f64::select(s >= 0.0, s, -3.0)));
                let e = Real::select(Real::eq(x, x.lit(0.0)), y, x);
                assert!(same(e.lanes()[i], f64::select(Real::eq(s, 0.0), -3.0, s)));
                if s.is_finite() {
                    let (sn, cs) = Real::sin_cos(x);
                    let (sw, cw) = Real::sin_cos(s);
                    for (got, want) in [(sn.lanes()[i], sw), (cs.lanes()[i], cw)] {
                        let ulp = (want.abs() * f64::EPSILON).max(f64::MIN_POSITIVE);
                        assert!((got - want).abs() <= 2.0 * ulp, "sin_cos({s}): {got} vs {want}");
                    }
                }
            }
            let v = RealVec([x, y]) * 0.5 + RealVec::filled(x.lit(1.0));
            assert_eq!(v[1].lanes()[0], -0.5);
        }
    }

    /// atan2 of every lane against libm's over all four quadrants, both axes, signed zeros and
    /// tiny and huge ratios: within 2 ulp, exact on the axes, and the same bits in lanes and f64.
    struct Atan2(Vec<(f64, f64)>);
    impl LaneKernel for Atan2 {
        type Output = f64;
        #[inline(always)]
        fn run<I: Isa>(self, isa: I) -> f64 {
            let mut worst = 0.0f64;
            for c in self.0.chunks_exact(I::W) {
                let (ys, xs): (Vec<f64>, Vec<f64>) = c.iter().copied().unzip();
                let got = Real::atan2(Lanes::load(isa, &ys), Lanes::load(isa, &xs)).lanes();
                for i in 0..I::W {
                    let (y, x) = c[i];
                    let want = y.atan2(x);
                    assert_eq!(got[i].to_bits(), Real::atan2(y, x).to_bits(), "atan2({y}, {x}): lanes vs f64");
                    assert_eq!(got[i].is_sign_negative(), want.is_sign_negative(), "atan2({y}, {x}) sign");
                    if y == 0.0 || x == 0.0 {
                        assert_eq!(got[i], want, "atan2({y}, {x}) on an axis");
                    }
                    let ulp = want.abs().max(f64::MIN_POSITIVE) * f64::EPSILON;
                    worst = worst.max((got[i] - want).abs() / ulp);
                }
            }
            worst
        }
    }

    #[test]
    fn atan2_within_two_ulp_of_libm_in_every_quadrant() {
        let mut pairs = Vec::new();
        for k in 0..2000 {
            let a = (k as f64 + 0.5) / 2000.0 * 2.0 * std::f64::consts::PI - std::f64::consts::PI;
            for r in [1e-200, 1e-3, 1.0, 1.7e5, 1e250] {
                pairs.push((r * a.sin(), r * a.cos()));
            }
            pairs.push((a, 1e-9 * a.cos()));
        }
        for y in [0.0, -0.0, 1.0, -2.5, 1e-310] {
            for x in [0.0, -0.0, 3.0, -3.0, 1e-310, -1e-310] {
                pairs.push((y, x));
            }
        }
        while !pairs.len().is_multiple_of(8) {
            pairs.push((1.0, 1.0));
        }
        for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            let worst = dispatch_at(level, Atan2(pairs.clone()));
            assert!(worst <= 2.0, "{level:?}: worst {worst} ulp");
        }
    }

    #[test]
    fn lanes_compute_what_scalars_do() {
        for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            dispatch_at(level, Agree);
        }
    }
}
