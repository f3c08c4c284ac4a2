//! A sum of cosines Σ aᵢ cos(ωᵢ t + φᵢ) evaluated in SIMD lanes: a gust realisation (§6.4), a
//! wave record at a fixed point (§3.3).

use vesselsim_core::lanes::{dispatch, sin_cos, Isa, LaneKernel, Lanes};

const BLOCK: usize = 8;

/// Eight terms, structure of arrays.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Block {
    amplitude: [f64; BLOCK],
    omega: [f64; BLOCK],
    phase: [f64; BLOCK],
}

/// Σ aᵢ cos(ωᵢ t + φᵢ), padded with zero-amplitude terms to a multiple of eight.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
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

/// Evaluations of a [`CosineSum`] between two direct evaluations of a [`CosineSumTracker`].
pub const RESYNC: u32 = 64;

/// Eight terms' phasors z = re + i·im, structure of arrays.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct Phasors {
    re: [f64; BLOCK],
    im: [f64; BLOCK],
}

/// Follows a [`CosineSum`] through a run's evenly spaced times by rotating its terms' phasors
/// zᵢ = e^{i(ωᵢ t + φᵢ)}: from t to t + Δ each is multiplied by e^{iωᵢΔ}, precomputed for the
/// step h and corrected to first order for Δ − h (the round-off of the run's clock, |Δ − h| ≤
/// 1e-9 h, where (ωδ)²/2 is below ε), so the value Σ aᵢ Re zᵢ costs eight flops per term instead
/// of a sine and cosine. Every [`RESYNC`]-th evaluation, and any time the spacing changes, the
/// phasors are recomputed directly (the value then has the bits of [`CosineSum::value`]), which
/// bounds the rotations' accumulated rounding to about 4ε·RESYNC·Σ|aᵢ|.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct CosineSumTracker {
    phasors: Vec<Phasors>,
    /// e^{iωᵢ h} of the step `step`.
    rotation: Vec<Phasors>,
    step: f64,
    /// The time the phasors are at (NaN before the first evaluation).
    t: f64,
    since_sync: u32,
}

impl Default for CosineSumTracker {
    fn default() -> Self {
        CosineSumTracker { phasors: Vec::new(), rotation: Vec::new(), step: f64::NAN, t: f64::NAN, since_sync: 0 }
    }
}

impl CosineSumTracker {
    /// Σ aᵢ cos(ωᵢ t + φᵢ) of `sum` at time t (s), from the phasors of the previous call where
    /// t is one step after it. `sum` must be the same sum at every call.
    pub fn value(&mut self, sum: &CosineSum, t: f64) -> f64 {
        let d = t - self.t;
        let rotate = self.since_sync < RESYNC && (d - self.step).abs() <= 1e-9 * self.step;
        if rotate {
            self.since_sync += 1;
            self.t = t;
            let delta = d - self.step;
            dispatch(RotateKernel { sum, tracker: self, delta })
        } else {
            if d > 0.0 && d != self.step {
                self.step = d;
                let zero = Phasors { re: [0.0; BLOCK], im: [0.0; BLOCK] };
                self.rotation = vec![zero; sum.blocks.len()];
                for (r, b) in self.rotation.iter_mut().zip(&sum.blocks) {
                    for j in 0..BLOCK {
                        (r.im[j], r.re[j]) = (b.omega[j] * d).sin_cos();
                    }
                }
            }
            self.since_sync = 0;
            self.t = t;
            dispatch(SyncKernel { sum, tracker: self })
        }
    }
}

/// Direct evaluation at `tracker.t`, storing the phasors.
struct SyncKernel<'a> {
    sum: &'a CosineSum,
    tracker: &'a mut CosineSumTracker,
}

impl LaneKernel for SyncKernel<'_> {
    type Output = f64;

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> f64 {
        let zero = Phasors { re: [0.0; BLOCK], im: [0.0; BLOCK] };
        self.tracker.phasors.resize(self.sum.blocks.len(), zero);
        let t = Lanes::splat(isa, self.tracker.t);
        let mut acc = Lanes::splat(isa, 0.0);
        for (b, z) in self.sum.blocks.iter().zip(self.tracker.phasors.iter_mut()) {
            let mut o = 0;
            while o < BLOCK {
                let arg = Lanes::load(isa, &b.omega[o..]).mul_add(t, Lanes::load(isa, &b.phase[o..]));
                let (s, c) = sin_cos(arg);
                acc = Lanes::load(isa, &b.amplitude[o..]).mul_add(c, acc);
                c.store(&mut z.re[o..]);
                s.store(&mut z.im[o..]);
                o += I::W;
            }
        }
        acc.reduce_sum()
    }
}

/// One step on: z ← z · e^{iωh} (1 + iωδ).
struct RotateKernel<'a> {
    sum: &'a CosineSum,
    tracker: &'a mut CosineSumTracker,
    delta: f64,
}

impl LaneKernel for RotateKernel<'_> {
    type Output = f64;

    #[inline(always)]
    fn run<I: Isa>(self, isa: I) -> f64 {
        let delta = Lanes::splat(isa, self.delta);
        let mut acc = Lanes::splat(isa, 0.0);
        let tr = self.tracker;
        for ((b, z), r) in self.sum.blocks.iter().zip(tr.phasors.iter_mut()).zip(&tr.rotation) {
            let mut o = 0;
            while o < BLOCK {
                let wd = Lanes::load(isa, &b.omega[o..]) * delta;
                let (rr, ri) = (Lanes::load(isa, &r.re[o..]), Lanes::load(isa, &r.im[o..]));
                let (cr, ci) = ((-ri).mul_add(wd, rr), rr.mul_add(wd, ri));
                let (zr, zi) = (Lanes::load(isa, &z.re[o..]), Lanes::load(isa, &z.im[o..]));
                let nr = zr.mul_add(cr, -(zi * ci));
                let ni = zr.mul_add(ci, zi * cr);
                acc = Lanes::load(isa, &b.amplitude[o..]).mul_add(nr, acc);
                nr.store(&mut z.re[o..]);
                ni.store(&mut z.im[o..]);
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

    #[test]
    fn the_tracker_follows_the_direct_sum() {
        let terms: Vec<(f64, f64, f64)> =
            (0..21).map(|i| (0.1 + 0.05 * i as f64, 0.01 + 0.37 * i as f64, 0.3 * i as f64 - 2.0)).collect();
        let s = CosineSum::new(terms.iter().copied());
        let total: f64 = terms.iter().map(|(a, _, _)| a).sum();
        let mut tr = CosineSumTracker::default();
        let mut rotated = 0;
        let mut worst = 0.0f64;
        // a run's clock t = k h, a change of step, a jump back in time, a long run
        let times = (0..3000)
            .map(|k| k as f64 * 0.1)
            .chain((0..3000).map(|k| 300.0 + k as f64 * 0.05))
            .chain((0..40_000).map(|k| 100.0 + k as f64 * 0.1));
        for t in times {
            let before = tr.since_sync;
            let got = tr.value(&s, t);
            rotated += usize::from(tr.since_sync > before);
            let e: f64 = terms.iter().map(|(a, w, p)| a * (w * t + p).cos()).sum();
            // the direct sum's rounding, and at most RESYNC rotations of 8ε each
            let tol: f64 =
                terms.iter().map(|(a, w, p)| a * (4.0 * f64::EPSILON * ((w * t).abs() + p.abs()) + 1e-15)).sum::<f64>()
                    + 8.0 * f64::EPSILON * RESYNC as f64 * total;
            assert!((got - e).abs() <= tol, "t {t}: {got} vs {e} (tol {tol})");
            worst = worst.max((got - e).abs() / total);
            // after a direct evaluation, the value has the bits of CosineSum::value
            if tr.since_sync == 0 {
                assert_eq!(got.to_bits(), s.value(t).to_bits());
            }
        }
        // the phasors were rotated, not recomputed, at all but one step in RESYNC + 1 (and
        // at the two changes of spacing)
        assert!(rotated >= 46_000 * RESYNC as usize / (RESYNC as usize + 1) - 10, "rotated {rotated}");
        // (dominated by the direct evaluations' rounding of ω t + φ at the late times)
        assert!(worst < 1e-11, "worst {worst} of Σ|a|");
    }
}
