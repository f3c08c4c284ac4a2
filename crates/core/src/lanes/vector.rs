//! The lane type: [`Isa::W`] f64 values of one instruction set with arithmetic operators,
//! comparisons to masks and masked selects, so lane code reads like scalar code.

use super::isa::Isa;
use std::ops::{Add, AddAssign, BitAnd, BitOr, Div, Mul, Neg, Not, Sub, SubAssign};

/// W f64 values evaluated together on instruction set `I` (the token rides along; it is zero-sized).
#[derive(Clone, Copy, Debug)]
pub struct Lanes<I: Isa> {
    v: I::V,
    isa: I,
}

/// W conditions of instruction set `I`.
#[derive(Clone, Copy, Debug)]
pub struct Mask<I: Isa> {
    m: I::M,
    isa: I,
}

impl<I: Isa> Lanes<I> {
    #[inline(always)]
    fn wrap(isa: I, v: I::V) -> Self {
        Lanes { v, isa }
    }

    /// Every lane `v`.
    #[inline(always)]
    pub fn splat(isa: I, v: f64) -> Self {
        Lanes::wrap(isa, isa.splat(v))
    }

    /// Lanes `s[..W]` (panics if `s` is shorter).
    #[inline(always)]
    pub fn load(isa: I, s: &[f64]) -> Self {
        Lanes::wrap(isa, isa.load(s))
    }

    /// Lane i = `values[i]`, the last value repeated into lanes beyond `values.len()` (a short
    /// chunk padded with copies of its last member); `values` holds 1 to W values.
    #[inline(always)]
    pub fn gather(isa: I, values: &[f64]) -> Self {
        let mut a = [0.0; 8];
        let last = values.len() - 1;
        for (i, v) in a.iter_mut().enumerate().take(I::W) {
            *v = values[i.min(last)];
        }
        Lanes::load(isa, &a)
    }

    /// The lanes, in `[..W]` of the array.
    #[inline(always)]
    pub fn to_array(self) -> [f64; 8] {
        let mut out = [0.0; 8];
        self.isa.store(self.v, &mut out);
        out
    }

    /// Store the lanes into `out[..W]` (panics if `out` is shorter).
    #[inline(always)]
    pub fn store(self, out: &mut [f64]) {
        out[..I::W].copy_from_slice(&self.to_array()[..I::W]);
    }

    /// Lanes from `a[..W]`.
    #[inline(always)]
    pub fn from_array(isa: I, a: &[f64; 8]) -> Self {
        Lanes::load(isa, a)
    }

    /// The instruction-set token.
    #[inline(always)]
    pub fn isa(self) -> I {
        self.isa
    }

    /// A lane of the same instruction set holding `v` everywhere.
    #[inline(always)]
    pub fn splat_like(self, v: f64) -> Self {
        Lanes::splat(self.isa, v)
    }

    /// `self · b + c`, fused (one rounding) where the instruction set has FMA.
    #[inline(always)]
    pub fn mul_add(self, b: Self, c: Self) -> Self {
        Lanes::wrap(self.isa, self.isa.mul_add(self.v, b.v, c.v))
    }

    /// √x per lane (correctly rounded).
    #[inline(always)]
    pub fn sqrt(self) -> Self {
        Lanes::wrap(self.isa, self.isa.sqrt(self.v))
    }

    /// |x|.
    #[inline(always)]
    pub fn abs(self) -> Self {
        Lanes::wrap(self.isa, self.isa.abs(self.v))
    }

    /// Bitwise exclusive or with `bits` (a lane of sign bits flips signs).
    #[inline(always)]
    pub fn xor(self, bits: Self) -> Self {
        Lanes::wrap(self.isa, self.isa.xor(self.v, bits.v))
    }

    /// `self < b` per lane (false for NaN).
    #[inline(always)]
    pub fn lt(self, b: Self) -> Mask<I> {
        Mask { m: self.isa.lt(self.v, b.v), isa: self.isa }
    }

    /// `self ≤ b` per lane (false for NaN).
    #[inline(always)]
    pub fn le(self, b: Self) -> Mask<I> {
        Mask { m: self.isa.le(self.v, b.v), isa: self.isa }
    }

    /// Where `m`: `a`, else `b`.
    #[inline(always)]
    pub fn select(m: Mask<I>, a: Self, b: Self) -> Self {
        Lanes::wrap(a.isa, a.isa.select(m.m, a.v, b.v))
    }

    /// The sum of the lanes (upper half onto lower half, repeatedly: a fixed order per `I`).
    #[inline(always)]
    pub fn reduce_sum(self) -> f64 {
        self.isa.reduce_sum(self.v)
    }

    /// See [`Isa::quadrant`].
    #[inline(always)]
    pub(super) fn quadrant(self) -> (Mask<I>, Self, Self) {
        let (m, s, c) = self.isa.quadrant(self.v);
        (Mask { m, isa: self.isa }, Lanes::wrap(self.isa, s), Lanes::wrap(self.isa, c))
    }

    /// See [`Isa::pow2`].
    #[inline(always)]
    pub(super) fn pow2(self) -> Self {
        Lanes::wrap(self.isa, self.isa.pow2(self.v))
    }
}

impl<I: Isa> Mask<I> {
    /// Whether any lane is set.
    #[inline(always)]
    pub fn any(self) -> bool {
        self.isa.any(self.m)
    }
}

impl<I: Isa> Not for Mask<I> {
    type Output = Self;
    #[inline(always)]
    fn not(self) -> Self {
        Mask { m: self.isa.not(self.m), isa: self.isa }
    }
}

impl<I: Isa> BitAnd for Mask<I> {
    type Output = Self;
    #[inline(always)]
    fn bitand(self, b: Self) -> Self {
        Mask { m: self.isa.and(self.m, b.m), isa: self.isa }
    }
}

impl<I: Isa> BitOr for Mask<I> {
    type Output = Self;
    #[inline(always)]
    fn bitor(self, b: Self) -> Self {
        Mask { m: self.isa.or(self.m, b.m), isa: self.isa }
    }
}

macro_rules! binop {
    ($tr:ident, $f:ident, $op:ident) => {
        impl<I: Isa> $tr for Lanes<I> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: Self) -> Self {
                Lanes::wrap(self.isa, self.isa.$op(self.v, b.v))
            }
        }
        impl<I: Isa> $tr<f64> for Lanes<I> {
            type Output = Self;
            #[inline(always)]
            fn $f(self, b: f64) -> Self {
                Lanes::wrap(self.isa, self.isa.$op(self.v, self.isa.splat(b)))
            }
        }
    };
}
binop!(Add, add, add);
binop!(Sub, sub, sub);
binop!(Mul, mul, mul);
binop!(Div, div, div);

impl<I: Isa> Neg for Lanes<I> {
    type Output = Self;
    #[inline(always)]
    fn neg(self) -> Self {
        self.xor(self.splat_like(-0.0))
    }
}

impl<I: Isa> AddAssign for Lanes<I> {
    #[inline(always)]
    fn add_assign(&mut self, b: Self) {
        *self = *self + b;
    }
}

impl<I: Isa> SubAssign for Lanes<I> {
    #[inline(always)]
    fn sub_assign(&mut self, b: Self) {
        *self = *self - b;
    }
}

#[cfg(test)]
mod tests {
    use super::super::dispatch::{dispatch_at, LaneKernel, SimdLevel};
    use super::*;

    /// Every operation on every instruction set this CPU has, against the scalar result.
    struct Ops;
    impl LaneKernel for Ops {
        type Output = ();
        #[inline(always)]
        fn run<I: Isa>(self, isa: I) {
            let w = I::W;
            let src = [1.0, -2.0, 3.0, f64::NAN, -0.0, 5.5, -7.25, 8.0];
            let a = Lanes::load(isa, &src);
            let b = Lanes::splat(isa, 2.0);
            let arr = |l: Lanes<I>| l.to_array();
            let sel = |m: Mask<I>| arr(Lanes::select(m, Lanes::splat(isa, 1.0), Lanes::splat(isa, 0.0)));
            for i in 0..w {
                let x = src[i];
                let same = |got: f64, want: f64| got.to_bits() == want.to_bits() || (got.is_nan() && want.is_nan());
                assert!(same(arr(a + b)[i], x + 2.0) && same(arr(a - b)[i], x - 2.0));
                assert!(same(arr(a * b)[i], x * 2.0) && same(arr(a / b)[i], x / 2.0));
                assert!(same(arr(-a)[i], -x) && same(arr(a.abs())[i], x.abs()));
                assert!(same(arr(a.sqrt())[i], x.sqrt()));
                assert_eq!(arr(Lanes::gather(isa, &src[..3]))[i], src[i.min(2)]);
                assert_eq!(sel(a.lt(b))[i], f64::from(x < 2.0));
                assert_eq!(sel(a.le(Lanes::splat(isa, 1.0)))[i], f64::from(x <= 1.0));
                assert_eq!(sel(!a.lt(b))[i], f64::from(x.partial_cmp(&2.0) != Some(std::cmp::Ordering::Less)));
                assert_eq!(sel(a.lt(b) & b.lt(Lanes::splat(isa, 3.0)))[i], f64::from(x < 2.0));
                assert_eq!(sel(a.lt(b) | a.le(Lanes::splat(isa, -100.0)))[i], f64::from(x < 2.0));
                let (tenth, ten) = (std::hint::black_box(0.1f64), std::hint::black_box(10.0));
                let fused = if I::FMA { tenth.mul_add(ten, -1.0) } else { tenth * ten - 1.0 };
                let m = Lanes::splat(isa, 0.1).mul_add(Lanes::splat(isa, 10.0), Lanes::splat(isa, -1.0));
                assert_eq!(arr(m)[i], fused);
            }
            assert!(a.lt(b).any() && !(a.lt(b) & !a.lt(b)).any());
            let ramp = Lanes::load(isa, &[1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]);
            let want = if w == 4 {
                (1.0 + 3.0) + (2.0 + 4.0)
            } else {
                ((1.0 + 5.0) + (3.0 + 7.0)) + ((2.0 + 6.0) + (4.0 + 8.0))
            };
            assert_eq!(ramp.reduce_sum(), want);
            // quadrants of q = −5 .. 2 (two vectors of 4 on a 4-lane set)
            for q0 in [-5.0, -1.0] {
                let qs: Vec<f64> = (0..8).map(|k| q0 + k as f64).collect();
                let y = Lanes::load(isa, &qs) + 6_755_399_441_055_744.0;
                let (odd, s, c) = y.quadrant();
                for i in 0..w {
                    let n = (qs[i] as i64).rem_euclid(4);
                    assert_eq!(sel(odd)[i], f64::from(n % 2 == 1), "q {}", qs[i]);
                    assert_eq!(arr(s)[i].to_bits(), if n >= 2 { 1u64 << 63 } else { 0 });
                    assert_eq!(arr(c)[i].to_bits(), if n == 1 || n == 2 { 1u64 << 63 } else { 0 });
                }
            }
        }
    }

    #[test]
    fn every_operation_on_every_instruction_set() {
        for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            dispatch_at(level, Ops);
        }
    }
}
