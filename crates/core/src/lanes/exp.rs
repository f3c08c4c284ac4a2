//! eˣ of every lane: fdlibm's `exp` (x = k ln 2 + r with |r| ≤ ½ ln 2 + ε, ln 2 in two parts so
//! k·ln2_hi is exact, and the Remez rational form e^r = 1 + 2r/(R(r²) − r) of degree 5), written
//! branch-free: k by rounding (ties to even), 2^k applied in two exact halves so subnormal
//! results round once. No FMA is used, so every instruction set gives the same bits (< 1 ulp).

use super::isa::Isa;
use super::vector::Lanes;

const LN2_HI: f64 = 6.931_471_803_691_238_164_90e-1;
const LN2_LO: f64 = 1.908_214_929_270_587_700_02e-10;
const INV_LN2: f64 = std::f64::consts::LOG2_E;
const P1: f64 = 1.666_666_666_666_660_190_37e-1;
const P2: f64 = -2.777_777_777_701_559_338_42e-3;
const P3: f64 = 6.613_756_321_437_934_361_17e-5;
const P4: f64 = -1.653_390_220_546_525_153_90e-6;
const P5: f64 = 4.138_136_797_057_238_460_39e-8;
/// 1.5·2⁵²: adding it rounds to an integer held in the low mantissa bits.
const ROUND: f64 = 6_755_399_441_055_744.0;
/// Above it eˣ overflows to +∞; below [`UNDERFLOW`] it is +0 (fdlibm's thresholds).
const OVERFLOW: f64 = 7.097_827_128_933_839_730_96e2;
const UNDERFLOW: f64 = -7.451_332_191_019_411_084_9e2;

/// eˣ of every lane; +∞ above 709.78, +0 below −745.13, NaN for NaN.
#[inline(always)]
pub fn exp<I: Isa>(x: Lanes<I>) -> Lanes<I> {
    let l = |v: f64| x.splat_like(v);
    // the reduction on x clamped to [−746, 710] (k then fits both halves' exponents)
    let xc = Lanes::select(x.lt(l(-746.0)), l(-746.0), Lanes::select(l(710.0).lt(x), l(710.0), x));
    let y = xc * INV_LN2 + ROUND;
    let k = y - ROUND;
    let hi = xc - k * LN2_HI;
    let lo = k * LN2_LO;
    let r = hi - lo;
    let t = r * r;
    let c = r - t * (l(P1) + t * (l(P2) + t * (l(P3) + t * (l(P4) + t * P5))));
    let er = l(1.0) - ((lo - (r * c) / (l(2.0) - c)) - hi);
    // 2^k = 2^k₁ 2^k₂, k₁ = round(k/2): each factor normal for |k| ≤ 1077
    let y1 = k * 0.5 + ROUND;
    let k1 = y1 - ROUND;
    let y2 = (k - k1) + ROUND;
    let v = er * y1.pow2() * y2.pow2();
    let v = Lanes::select(l(OVERFLOW).lt(x), l(f64::INFINITY), v);
    let v = Lanes::select(x.lt(l(UNDERFLOW)), l(0.0), v);
    // NaN stays NaN
    Lanes::select(x.le(x), v, x)
}

#[cfg(test)]
mod tests {
    use super::super::dispatch::{dispatch_at, LaneKernel, SimdLevel};
    use super::*;

    struct Exp<'a>(&'a [f64]);
    impl LaneKernel for Exp<'_> {
        type Output = Vec<f64>;
        #[inline(always)]
        fn run<I: Isa>(self, isa: I) -> Vec<f64> {
            let mut out = Vec::with_capacity(self.0.len());
            for c in self.0.chunks_exact(I::W) {
                out.extend_from_slice(&exp(Lanes::load(isa, c)).to_array()[..I::W]);
            }
            out
        }
    }

    #[test]
    fn within_an_ulp_of_libm_and_the_same_on_every_instruction_set() {
        let mut xs: Vec<f64> = Vec::new();
        // the whole finite range, dense near 0 and at the reduction's ties k + ½ (in ln 2)
        for k in 0..100_000 {
            let u = (k as f64 + 0.5) / 100_000.0;
            xs.push(-746.0 + 1456.0 * u);
            xs.push((u - 0.5) * 4.0);
            xs.push(10f64.powf(-300.0 + 300.0 * u));
        }
        for k in -1100i32..1100 {
            xs.push((k as f64 + 0.5) * std::f64::consts::LN_2);
        }
        // the subnormal range and the edges of overflow and underflow
        for e in [709.782712893384f64, -745.1332191019411, -708.3964185322641, -744.4400719213812] {
            let mut v = e;
            for _ in 0..16 {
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
        let base = dispatch_at(SimdLevel::Baseline, Exp(&xs));
        let mut worst = 0.0f64;
        for (x, a) in xs.iter().zip(&base) {
            let want = x.exp();
            if want.is_infinite() || want == 0.0 {
                assert_eq!(a.to_bits(), want.to_bits(), "exp({x:e}) = {a:e}, libm {want:e}");
                continue;
            }
            // one ulp of the result (of the smallest subnormal below the normal range)
            let m = want.max(f64::from_bits(1));
            let ulp = f64::from_bits(m.to_bits() + 1) - m;
            worst = worst.max((a - want).abs() / ulp);
        }
        assert!(worst <= 1.0, "worst {worst} ulp");
        eprintln!("lane exp against libm: worst {worst:.3} ulp over {} arguments", xs.len());
        let nan = dispatch_at(SimdLevel::Baseline, Exp(&[f64::NAN; 8]));
        assert!(nan[0].is_nan());
        for level in [SimdLevel::Avx2Fma, SimdLevel::Avx512] {
            let got = dispatch_at(level, Exp(&xs));
            for (g, b) in got.iter().zip(&base) {
                assert_eq!(g.to_bits(), b.to_bits(), "{level:?}");
            }
        }
    }
}
