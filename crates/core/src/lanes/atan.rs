//! arctan of every lane: fdlibm's `atan` (reduction of |x| to |x'| ≤ 7/16 about 0, ½, 1, 3/2
//! or ∞ with atan(c) in two parts, and its odd polynomial of degree 23), written branch-free:
//! every lane computes its own reduction by selects and one division. No FMA is used, so every
//! instruction set gives the same bits, fdlibm's (< 1 ulp).

use super::isa::Isa;
use super::vector::Lanes;

// atan(c) = HI + LO for c = ½, 1, 3/2, ∞
const HI: [f64; 4] = [
    4.636_476_090_008_060_935_15e-1,
    std::f64::consts::FRAC_PI_4,
    9.827_937_232_473_290_540_82e-1,
    std::f64::consts::FRAC_PI_2,
];
const LO: [f64; 4] = [
    2.269_877_745_296_168_709_24e-17,
    3.061_616_997_868_383_017_93e-17,
    1.390_331_103_123_099_845_16e-17,
    6.123_233_995_736_766_035_87e-17,
];
const AT: [f64; 11] = [
    3.333_333_333_333_293_180_27e-1,
    -1.999_999_999_987_648_324_76e-1,
    1.428_571_427_250_346_637_11e-1,
    -1.111_111_040_546_235_578_80e-1,
    9.090_887_133_436_506_561_96e-2,
    -7.691_876_205_044_829_994_95e-2,
    6.661_073_137_387_531_206_69e-2,
    -5.833_570_133_790_573_486_45e-2,
    4.976_877_994_615_932_360_17e-2,
    -3.653_157_274_421_691_552_70e-2,
    1.628_582_011_536_578_236_23e-2,
];

/// atan x of every lane (rad, in [−π/2, π/2]); NaN for NaN.
#[inline(always)]
pub fn atan<I: Isa>(x: Lanes<I>) -> Lanes<I> {
    let l = |v: f64| x.splat_like(v);
    let t = x.abs();
    // |x| < 7/16: x' = |x|; < 11/16: (2|x| − 1)/(2 + |x|); < 19/16: (|x| − 1)/(|x| + 1);
    // < 39/16: (|x| − 3/2)/(1 + 3/2 |x|); else −1/|x|
    let (b0, b1, b2, b3) = (t.lt(l(0.4375)), t.lt(l(0.6875)), t.lt(l(1.1875)), t.lt(l(2.4375)));
    let sel = |a: Lanes<I>, c0: Lanes<I>, c1: Lanes<I>, c2: Lanes<I>, c3: Lanes<I>| {
        Lanes::select(b0, a, Lanes::select(b1, c0, Lanes::select(b2, c1, Lanes::select(b3, c2, c3))))
    };
    let num = sel(t, t * 2.0 - 1.0, t - 1.0, t - 1.5, l(-1.0));
    let den = sel(l(1.0), t + 2.0, t + 1.0, t * 1.5 + 1.0, t);
    let hi = sel(l(0.0), l(HI[0]), l(HI[1]), l(HI[2]), l(HI[3]));
    let lo = sel(l(0.0), l(LO[0]), l(LO[1]), l(LO[2]), l(LO[3]));
    let r = num / den;
    let z = r * r;
    let w = z * z;
    let s1 = z * (l(AT[0]) + w * (l(AT[2]) + w * (l(AT[4]) + w * (l(AT[6]) + w * (l(AT[8]) + w * AT[10])))));
    let s2 = w * (l(AT[1]) + w * (l(AT[3]) + w * (l(AT[5]) + w * (l(AT[7]) + w * AT[9]))));
    // atan(c) + atan(x'), the small part first (c = 0: exactly fdlibm's x − x(s1 + s2))
    let a = hi - ((r * (s1 + s2) - lo) - r);
    // the sign of x (atan is odd)
    a.xor(x.xor(t))
}

#[cfg(test)]
mod tests {
    use super::super::dispatch::{dispatch_at, LaneKernel, SimdLevel};
    use super::*;

    /// The worst error (ulp) of the lanes' atan over `xs` against `f64::atan`, and whether every
    /// instruction set's bits are the same (returned as the lanes' values).
    struct Atan<'a>(&'a [f64]);
    impl LaneKernel for Atan<'_> {
        type Output = Vec<f64>;
        #[inline(always)]
        fn run<I: Isa>(self, isa: I) -> Vec<f64> {
            let mut out = Vec::with_capacity(self.0.len());
            for c in self.0.chunks_exact(I::W) {
                out.extend_from_slice(&atan(Lanes::load(isa, c)).to_array()[..I::W]);
            }
            out
        }
    }

    #[test]
    fn within_an_ulp_of_libm_and_the_same_on_every_instruction_set() {
        let mut xs: Vec<f64> = Vec::new();
        // every reduction interval and its edges, tiny and huge arguments, both signs
        for k in 0..40_000 {
            let u = (k as f64 + 0.5) / 40_000.0;
            xs.push(u * 3.0);
            xs.push(10f64.powf(-30.0 + 60.0 * u));
        }
        for e in [0.4375f64, 0.6875, 1.1875, 2.4375, 1.0, 0.5, 1.5] {
            let mut v = e;
            for _ in 0..8 {
                xs.extend([v, f64::from_bits(v.to_bits() + 1)]);
                v = f64::from_bits(v.to_bits() - 1);
            }
        }
        xs.extend([0.0, 1e-310, 7.450580596923828e-9, 1e300, f64::MAX, f64::INFINITY]);
        let neg: Vec<f64> = xs.iter().map(|v| -v).collect();
        xs.extend(neg);
        while !xs.len().is_multiple_of(8) {
            xs.push(0.25);
        }
        let base = dispatch_at(SimdLevel::Baseline, Atan(&xs));
        let mut worst = 0.0f64;
        for (x, a) in xs.iter().zip(&base) {
            let want = x.atan();
            let ulp =
                f64::from_bits(want.abs().max(f64::MIN_POSITIVE).to_bits() + 1) - want.abs().max(f64::MIN_POSITIVE);
            worst = worst.max((a - want).abs() / ulp);
            assert_eq!(a.is_sign_negative(), want.is_sign_negative(), "atan({x}) sign");
        }
        assert!(worst <= 1.0, "worst {worst} ulp");
        assert!(dispatch_at(SimdLevel::Baseline, Atan(&[f64::NAN; 8]))[0].is_nan());
        for level in [SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            let got = dispatch_at(level, Atan(&xs));
            for (g, b) in got.iter().zip(&base) {
                assert_eq!(g.to_bits(), b.to_bits(), "{level:?}");
            }
        }
    }
}
