//! Distributions of dispersed values and the sampling plans that draw them.
//!
//! Every draw is a function of (seed, fleet group, vessel index, target name) only — not of the
//! thread count, the shard layout or the order of the table: the random plan reads stream
//! `index` of the target's own ChaCha key; Latin hypercube and Sobol plans are computed for the
//! whole group from the same key and read at the vessel's index.

use crate::params::ParamError;
use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};
use statrs::distribution::{ContinuousCDF, Normal};
use vesselsim_core::rng::{unit, Purpose};

/// A distribution of one dispersed target, in the unit of its key (degrees for a `_deg` key).
#[derive(Clone, Debug, PartialEq)]
pub enum Distribution {
    /// Uniform on [lo, hi].
    Uniform { lo: f64, hi: f64 },
    /// Normal N(mean, std²), optionally truncated to `clip` = [lo, hi] (by resampling).
    Normal { mean: f64, std: f64, clip: Option<[f64; 2]> },
    /// exp(N(mu, sigma²)).
    LogNormal { mu: f64, sigma: f64 },
    /// base × (1 + N(0, s²)), `clip` on the result.
    NormalRelative { s: f64, clip: Option<[f64; 2]> },
    /// base × (1 + U(−s, s)).
    UniformRelative { s: f64 },
    /// One of `values`, with probabilities ∝ `weights`.
    Choice { values: Vec<f64>, weights: Vec<f64> },
    /// A grid dimension: the campaign's cases run through every combination of the grid values.
    Grid { values: Vec<f64> },
    /// base + U(−w, w): the short form `disperse = { psi_deg = 90.0 }`.
    Offset { half_width: f64 },
}

/// Most cases a grid campaign may have.
pub const MAX_GRID_CASES: u64 = 100_000_000;

fn normal_cdf(x: f64) -> f64 {
    Normal::standard().cdf(x)
}

fn normal_quantile(p: f64) -> f64 {
    Normal::standard().inverse_cdf(p.clamp(1e-300, 1.0 - 1e-16))
}

impl Distribution {
    /// Check the distribution's numbers: `Err` names the problem (the caller adds file, line, key).
    pub fn check(&self) -> Result<(), String> {
        let finite = |v: &[f64]| v.iter().all(|x| x.is_finite());
        match self {
            Distribution::Uniform { lo, hi } if !(finite(&[*lo, *hi]) && lo <= hi) => {
                Err(format!("uniform = [{lo}, {hi}]: need lo <= hi, finite"))
            }
            Distribution::Normal { mean, std, clip } => {
                if !(finite(&[*mean, *std]) && *std >= 0.0) {
                    return Err(format!("normal = [{mean}, {std}]: need a finite mean and std >= 0"));
                }
                if let Some([lo, hi]) = clip {
                    if lo.partial_cmp(hi) != Some(std::cmp::Ordering::Less) {
                        return Err(format!("clip = [{lo}, {hi}]: need lo < hi"));
                    }
                    let mass = if *std == 0.0 {
                        if (lo..=hi).contains(&mean) {
                            1.0
                        } else {
                            0.0
                        }
                    } else {
                        normal_cdf((hi - mean) / std) - normal_cdf((lo - mean) / std)
                    };
                    if mass < 1e-9 {
                        return Err(format!("clip = [{lo}, {hi}] holds no mass of normal({mean}, {std}) ({mass:e})"));
                    }
                }
                Ok(())
            }
            Distribution::LogNormal { mu, sigma } if !(finite(&[*mu, *sigma]) && *sigma >= 0.0) => {
                Err(format!("lognormal = [{mu}, {sigma}]: need sigma >= 0, finite"))
            }
            Distribution::NormalRelative { s, .. } | Distribution::UniformRelative { s }
                if !(s.is_finite() && *s >= 0.0) =>
            {
                Err(format!("relative spread {s}: must be >= 0"))
            }
            Distribution::Choice { values, weights } => {
                if values.is_empty() || !finite(values) {
                    return Err("choice: give at least one finite value".into());
                }
                if weights.len() != values.len() || weights.iter().any(|w| !(w.is_finite() && *w >= 0.0)) {
                    return Err(format!("weights: {} non-negative numbers, one per value", values.len()));
                }
                if weights.iter().sum::<f64>() <= 0.0 {
                    return Err("weights: at least one must be > 0".into());
                }
                Ok(())
            }
            Distribution::Grid { values } if values.is_empty() || !finite(values) => {
                Err("grid: give at least one finite value".into())
            }
            Distribution::Offset { half_width } if !(half_width.is_finite() && *half_width >= 0.0) => {
                Err(format!("half-width {half_width} must be >= 0"))
            }
            _ => Ok(()),
        }
    }

    /// True for a continuous distribution (the dimensions Latin-hypercube and Sobol plans spread).
    pub fn is_continuous(&self) -> bool {
        !matches!(self, Distribution::Choice { .. } | Distribution::Grid { .. })
    }

    /// The value at quantile `p` ∈ (0, 1) around `base` (for the relative and offset forms).
    pub fn quantile(&self, p: f64, base: f64) -> f64 {
        match self {
            Distribution::Uniform { lo, hi } => lo + p * (hi - lo),
            Distribution::Normal { mean, std, clip } => {
                let q = match clip {
                    Some([lo, hi]) if *std > 0.0 => {
                        let (a, b) = (normal_cdf((lo - mean) / std), normal_cdf((hi - mean) / std));
                        a + p * (b - a)
                    }
                    _ => p,
                };
                mean + std * normal_quantile(q)
            }
            Distribution::LogNormal { mu, sigma } => (mu + sigma * normal_quantile(p)).exp(),
            Distribution::NormalRelative { s, clip } => {
                let (m, sd) = (base, base.abs() * s);
                let q = match clip {
                    Some([lo, hi]) if sd > 0.0 => {
                        let (a, b) = (normal_cdf((lo - m) / sd), normal_cdf((hi - m) / sd));
                        a + p * (b - a)
                    }
                    _ => p,
                };
                m + sd * normal_quantile(q)
            }
            Distribution::UniformRelative { s } => base * (1.0 + s * (2.0 * p - 1.0)),
            Distribution::Choice { values, weights } => {
                let total: f64 = weights.iter().sum();
                let mut acc = 0.0;
                for (v, w) in values.iter().zip(weights) {
                    acc += w / total;
                    if p < acc {
                        return *v;
                    }
                }
                values[values.len() - 1]
            }
            Distribution::Grid { values } => values[((p * values.len() as f64) as usize).min(values.len() - 1)],
            Distribution::Offset { half_width } => base + half_width * (2.0 * p - 1.0),
        }
    }

    /// A random draw from `rng` around `base`: the normal forms with a clip are resampled until
    /// inside it (the check guarantees mass in the window).
    pub fn draw(&self, rng: &mut ChaCha8Rng, base: f64) -> f64 {
        match self {
            Distribution::Normal { mean, std, clip: Some([lo, hi]) } => loop {
                let v = mean + std * standard_normal(rng);
                if (*lo..=*hi).contains(&v) {
                    return v;
                }
            },
            Distribution::Normal { mean, std, clip: None } => mean + std * standard_normal(rng),
            Distribution::NormalRelative { s, clip } => loop {
                let v = base * (1.0 + s * standard_normal(rng));
                match clip {
                    Some([lo, hi]) if !(*lo..=*hi).contains(&v) => continue,
                    _ => return v,
                }
            },
            Distribution::LogNormal { mu, sigma } => (mu + sigma * standard_normal(rng)).exp(),
            _ => self.quantile(open_unit(rng), base),
        }
    }
}

/// Uniform in (0, 1) (never 0).
fn open_unit(rng: &mut ChaCha8Rng) -> f64 {
    loop {
        let u = unit(rng);
        if u > 0.0 {
            return u;
        }
    }
}

/// A standard normal draw (Box–Muller, one of the pair).
fn standard_normal(rng: &mut ChaCha8Rng) -> f64 {
    let (u1, u2) = (open_unit(rng), unit(rng));
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// The stream of target `target` of group `group` for vessel `index`: the run's key with the
/// target's name and the group mixed in, `index` the ChaCha stream.
pub fn target_rng(seed: u64, group: u64, target: &str, index: u64) -> ChaCha8Rng {
    let mut key = ChaCha8Rng::seed_from_u64(seed).get_seed();
    for (b, x) in key[8..16].iter_mut().zip(fnv1a(target).to_le_bytes()) {
        *b ^= x;
    }
    for (b, x) in key[16..24].iter_mut().zip((Purpose::Dispersion as u64).to_le_bytes()) {
        *b ^= x;
    }
    for (b, x) in key[24..].iter_mut().zip(group.to_le_bytes()) {
        *b ^= x;
    }
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(index);
    rng
}

/// FNV-1a, 64 bit: a stable hash of a target's name.
fn fnv1a(s: &str) -> u64 {
    s.bytes().fold(0xcbf2_9ce4_8422_2325, |h, b| (h ^ u64::from(b)).wrapping_mul(0x0000_0100_0000_01b3))
}

/// How a campaign places its cases in the dispersion space.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Sampling {
    /// Independent random draws per target and vessel.
    Random,
    /// Latin hypercube over each group: every continuous target's n strata each hit once.
    Lhs,
    /// Owen-scrambled Sobol points over the continuous targets (sobol_burley).
    Sobol,
    /// Full factorial over the `grid` targets (the others random).
    Grid,
}

impl Sampling {
    /// The plan called `name`.
    pub fn from_name(name: &str) -> Result<Sampling, ParamError> {
        match name {
            "random" => Ok(Sampling::Random),
            "lhs" => Ok(Sampling::Lhs),
            "sobol" => Ok(Sampling::Sobol),
            "grid" => Ok(Sampling::Grid),
            other => Err(ParamError::new("sampling", format!("'{other}': allowed random, lhs, sobol, grid"))),
        }
    }
}

/// The values of every target (rows: targets in order; columns: vessels 0..n of the group).
/// `targets` are (name, distribution, base value).
pub fn draw_group(
    targets: &[(String, Distribution, f64)],
    sampling: Sampling,
    seed: u64,
    group: u64,
    n: usize,
) -> Vec<Vec<f64>> {
    let grid_dims: Vec<usize> =
        (0..targets.len()).filter(|&k| matches!(targets[k].1, Distribution::Grid { .. })).collect();
    let continuous: Vec<usize> = (0..targets.len()).filter(|&k| targets[k].1.is_continuous()).collect();
    let mut out = vec![vec![0.0; n]; targets.len()];
    for (k, (name, dist, base)) in targets.iter().enumerate() {
        let row = &mut out[k];
        match (sampling, dist) {
            (_, Distribution::Grid { values }) => {
                // mixed radix over the grid dimensions in key order, the last fastest
                let pos = grid_dims.iter().position(|&g| g == k).unwrap_or(0);
                let stride: usize = grid_dims[pos + 1..]
                    .iter()
                    .map(|&g| match &targets[g].1 {
                        Distribution::Grid { values } => values.len(),
                        _ => 1,
                    })
                    .product();
                for (i, v) in row.iter_mut().enumerate() {
                    *v = values[(i / stride) % values.len()];
                }
            }
            (Sampling::Lhs, d) if d.is_continuous() => {
                // a permutation of the strata from the target's stream 0, jitter from stream i
                let mut perm: Vec<usize> = (0..n).collect();
                let mut r = target_rng(seed, group, name, u64::MAX);
                for i in (1..n).rev() {
                    let j = (r.next_u64() % (i as u64 + 1)) as usize;
                    perm.swap(i, j);
                }
                for (i, v) in row.iter_mut().enumerate() {
                    let u = open_unit(&mut target_rng(seed, group, name, i as u64));
                    *v = d.quantile((perm[i] as f64 + u) / n as f64, *base);
                }
            }
            (Sampling::Sobol, d) if d.is_continuous() => {
                let dim = continuous.iter().position(|&c| c == k).unwrap_or(0) as u32;
                let scramble = (fnv1a(name) ^ seed.rotate_left(17) ^ group.rotate_left(41)) as u32;
                for (i, v) in row.iter_mut().enumerate() {
                    let u = sobol_burley::sample(i as u32, dim, scramble) as f64;
                    *v = d.quantile(u.clamp(1e-12, 1.0 - 1e-12), *base);
                }
            }
            (_, d) => {
                for (i, v) in row.iter_mut().enumerate() {
                    *v = d.draw(&mut target_rng(seed, group, name, i as u64), *base);
                }
            }
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    fn stats(v: &[f64]) -> (f64, f64) {
        let n = v.len() as f64;
        let m = v.iter().sum::<f64>() / n;
        (m, (v.iter().map(|x| (x - m) * (x - m)).sum::<f64>() / (n - 1.0)).sqrt())
    }

    #[test]
    fn each_plan_draws_its_distribution() {
        let t = |d: Distribution| vec![("params.x".to_string(), d, 2.0)];
        let n = 20_000;
        for plan in [Sampling::Random, Sampling::Lhs, Sampling::Sobol] {
            let v = &draw_group(&t(Distribution::Normal { mean: 1.0, std: 0.5, clip: None }), plan, 3, 0, n)[0];
            let (m, s) = stats(v);
            // 4 standard errors of the mean and of the std
            assert!((m - 1.0).abs() < 4.0 * 0.5 / (n as f64).sqrt(), "{plan:?} mean {m}");
            assert!((s - 0.5).abs() < 4.0 * 0.5 / (2.0 * n as f64).sqrt(), "{plan:?} std {s}");
            let u = &draw_group(&t(Distribution::UniformRelative { s: 0.1 }), plan, 3, 0, n)[0];
            assert!(u.iter().all(|x| (1.8..=2.2).contains(x)), "{plan:?}");
        }
        // a clip truncates
        let c = &draw_group(
            &t(Distribution::Normal { mean: 0.5, std: 0.2, clip: Some([0.0, 0.6]) }),
            Sampling::Random,
            1,
            0,
            5000,
        )[0];
        assert!(c.iter().all(|x| (0.0..=0.6).contains(x)) && c.iter().any(|x| *x < 0.2));
        // LHS puts exactly one point in each of the n strata
        let l = &draw_group(&t(Distribution::Uniform { lo: 0.0, hi: 1.0 }), Sampling::Lhs, 9, 0, 1000)[0];
        let mut strata: Vec<usize> = l.iter().map(|x| (x * 1000.0) as usize).collect();
        strata.sort_unstable();
        assert_eq!(strata, (0..1000).collect::<Vec<_>>());
        // choice with weights
        let ch = &draw_group(
            &t(Distribution::Choice { values: vec![1.0, 2.0], weights: vec![3.0, 1.0] }),
            Sampling::Random,
            2,
            0,
            8000,
        )[0];
        let ones = ch.iter().filter(|x| **x == 1.0).count() as f64 / 8000.0;
        assert!((ones - 0.75).abs() < 4.0 * (0.75f64 * 0.25 / 8000.0).sqrt(), "{ones}");
    }

    #[test]
    fn draws_depend_on_seed_group_index_and_target_only() {
        let a = vec![("params.Nr".to_string(), Distribution::Normal { mean: 0.0, std: 1.0, clip: None }, 0.0)];
        let mut b = a.clone();
        b.insert(0, ("initial.psi_deg".to_string(), Distribution::Uniform { lo: -5.0, hi: 5.0 }, 0.0));
        let x = draw_group(&a, Sampling::Random, 1, 0, 50);
        let y = draw_group(&b, Sampling::Random, 1, 0, 80);
        assert_eq!(x[0], y[1][..50], "another target and a larger group change nothing");
        assert_ne!(x[0], draw_group(&a, Sampling::Random, 1, 1, 50)[0], "the group does");
        assert_ne!(x[0], draw_group(&a, Sampling::Random, 2, 0, 50)[0], "the seed does");
        let renamed = vec![("params.Nv".to_string(), a[0].1.clone(), 0.0)];
        assert_ne!(x[0], draw_group(&renamed, Sampling::Random, 1, 0, 50)[0], "the target does");
    }

    #[test]
    fn grids_run_through_every_combination() {
        let g = vec![
            ("disturbances.0.direction_deg".to_string(), Distribution::Grid { values: vec![0.0, 90.0, 180.0] }, 0.0),
            ("disturbances.0.speed".to_string(), Distribution::Grid { values: vec![0.5, 1.0] }, 0.0),
        ];
        let v = draw_group(&g, Sampling::Grid, 0, 0, 6);
        let pairs: Vec<(f64, f64)> = (0..6).map(|i| (v[0][i], v[1][i])).collect();
        assert_eq!(pairs, [(0.0, 0.5), (0.0, 1.0), (90.0, 0.5), (90.0, 1.0), (180.0, 0.5), (180.0, 1.0)]);
    }

    #[test]
    fn bad_distributions_say_why() {
        assert!(Distribution::Uniform { lo: 2.0, hi: 1.0 }.check().unwrap_err().contains("lo <= hi"));
        assert!(Distribution::Normal { mean: 0.0, std: -1.0, clip: None }.check().unwrap_err().contains("std >= 0"));
        let e = Distribution::Normal { mean: 0.0, std: 0.1, clip: Some([5.0, 6.0]) }.check().unwrap_err();
        assert!(e.contains("holds no mass"), "{e}");
        assert!(Distribution::Choice { values: vec![1.0], weights: vec![0.0] }.check().is_err());
    }
}
