//! A sum of cosines Σ aᵢ cos(ωᵢ t + φᵢ) evaluated in SIMD lanes: a gust realisation (§6.4), a
//! wave record at a fixed point (§3.3).

use vesselsim_core::lanes::{dispatch, sin_cos, Isa, LaneKernel, Lanes};

const BLOCK: usize = 8;

/// Eight terms, structure of arrays.
#[derive(Clone, Debug, PartialEq)]
struct Block {
    amplitude: [f64; BLOCK],
    omega: [f64; BLOCK],
    phase: [f64; BLOCK],
}

/// Σ aᵢ cos(ωᵢ t + φᵢ), padded with zero-amplitude terms to a multiple of eight.
#[derive(Clone, Debug, PartialEq)]
pub struct CosineSum {
    blocks: Vec<Block>,
}

impl CosineSum {
    /// From (amplitude, circular frequency rad/s, phase rad) terms.
    pub fn new(terms: impl IntoIterator<Item = (f64, f64, f64)>) -> Self {
        let pad = Block { amplitude: [0.0; BLOCK], omega: [0.0; BLOCK], phase: [0.0; BLOCK] };
        let mut blocks: Vec<Block> = Vec::new();
        for (i, (a, w, p)) in terms.into_iter().enumerate() {
            if i % BLOCK == 0 {
                blocks.push(pad.clone());
            }
            let b = blocks.last_mut().expect("a block was pushed");
            (b.amplitude[i % BLOCK], b.omega[i % BLOCK], b.phase[i % BLOCK]) = (a, w, p);
        }
        CosineSum { blocks }
    }

    /// The sum at time t (s).
    pub fn value(&self, t: f64) -> f64 {
        dispatch(ValueKernel { sum: self, t })
    }
}

struct ValueKernel<'a> {
    sum: &'a CosineSum,
    t: f64,
}

impl LaneKernel for ValueKernel<'_> {
    type Output = f64;

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> f64 {
        let t = Lanes::splat(isa, self.t);
        let mut acc = Lanes::splat(isa, 0.0);
        for b in &self.sum.blocks {
            let mut o = 0;
            while o < BLOCK {
                let arg = Lanes::load(isa, &b.omega[o..]).mul_add(t, Lanes::load(isa, &b.phase[o..]));
                let (_, c) = sin_cos(arg);
                acc = Lanes::load(isa, &b.amplitude[o..]).mul_add(c, acc);
                o += I::W;
            }
        }
        acc.reduce_sum()
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vesselsim_core::lanes::{dispatch_at, SimdLevel};

    #[test]
    fn equals_the_term_by_term_sum() {
        let terms: Vec<(f64, f64, f64)> =
            (0..21).map(|i| (0.1 + 0.05 * i as f64, 0.01 + 0.37 * i as f64, 0.3 * i as f64 - 2.0)).collect();
        let s = CosineSum::new(terms.iter().copied());
        for t in [0.0, 1.5, 3600.0, 86_400.0] {
            let e: f64 = terms.iter().map(|(a, w, p)| a * (w * t + p).cos()).sum();
            // each argument rounds to within 2ε |ω t + φ|; the term to within a of that
            let tol: f64 =
                terms.iter().map(|(a, w, p)| a * (4.0 * f64::EPSILON * ((w * t).abs() + p.abs()) + 1e-15)).sum();
            for level in [SimdLevel::Baseline, SimdLevel::Avx2Fma, SimdLevel::Avx512] {
                let got = dispatch_at(level, ValueKernel { sum: &s, t });
                assert!((got - e).abs() <= tol, "{level:?} t {t}: {got} vs {e} (tol {tol})");
            }
        }
        assert_eq!(CosineSum::new([]).value(3.0), 0.0);
    }
}
