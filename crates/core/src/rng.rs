//! Random streams: every random number of a run comes from a stream derived from
//! (seed, purpose, group, vessel index), so results depend on neither the thread count nor how
//! the fleet is split into groups or shards.
//!
//! The ChaCha8 key is the seed's `seed_from_u64` key with the purpose and the group mixed into
//! its last 16 bytes; the vessel's global index is the ChaCha stream. Distinct (purpose, group)
//! pairs of one seed therefore get distinct keys, and distinct vessels distinct streams: no two
//! vessels share numbers, whatever the group sizes (the earlier `seed + group` made shard k's
//! group 1 reuse shard k+1's group 0).

use rand_chacha::ChaCha8Rng;
use rand_core::{RngCore, SeedableRng};

/// What a stream is for.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
#[repr(u64)]
pub enum Purpose {
    /// The vessel's own stochastic processes (disturbances), advanced every step.
    Vessel = 0,
    /// Draws of a scenario's dispersions (initial states and parameters), once at build time.
    Dispersion = 1,
    /// Realisations shared by a whole fleet group (`shared = true` waves: one sea), once at build
    /// time; the stream index is the disturbance's slot in the group's list.
    Shared = 2,
}

/// The stream of vessel `index` (global, across groups and shards) in group `group` for
/// `purpose`, from the run's `seed`.
pub fn stream(seed: u64, purpose: Purpose, group: u64, index: u64) -> ChaCha8Rng {
    let mut key = ChaCha8Rng::seed_from_u64(seed).get_seed();
    for (b, x) in key[16..24].iter_mut().zip((purpose as u64).to_le_bytes()) {
        *b ^= x;
    }
    for (b, x) in key[24..].iter_mut().zip(group.to_le_bytes()) {
        *b ^= x;
    }
    let mut rng = ChaCha8Rng::from_seed(key);
    rng.set_stream(index);
    rng
}

/// The disturbance stream of vessel `index` of group `group` (see [`stream`]).
pub fn vessel_rng(seed: u64, group: u64, index: u64) -> ChaCha8Rng {
    stream(seed, Purpose::Vessel, group, index)
}

/// Uniform in [0, 1) with 53 random bits.
pub fn unit(rng: &mut impl RngCore) -> f64 {
    (rng.next_u64() >> 11) as f64 * (1.0 / (1u64 << 53) as f64)
}

/// Uniform in [−1, 1).
pub fn symmetric_unit(rng: &mut impl RngCore) -> f64 {
    unit(rng) * 2.0 - 1.0
}

#[cfg(test)]
mod tests {
    use super::*;

    fn first(mut r: ChaCha8Rng) -> [u64; 4] {
        [r.next_u64(), r.next_u64(), r.next_u64(), r.next_u64()]
    }

    #[test]
    fn streams_differ_by_every_coordinate_and_repeat_exactly() {
        let base = first(vessel_rng(7, 0, 0));
        assert_eq!(base, first(vessel_rng(7, 0, 0)));
        assert_ne!(base, first(vessel_rng(8, 0, 0)));
        assert_ne!(base, first(vessel_rng(7, 1, 0)));
        assert_ne!(base, first(vessel_rng(7, 0, 1)));
        assert_ne!(base, first(stream(7, Purpose::Dispersion, 0, 0)));
        // the old seed + group scheme: group 1 of seed 7 was group 0 of seed 8
        assert_ne!(first(vessel_rng(7, 1, 3)), first(vessel_rng(8, 0, 3)));
    }

    #[test]
    fn unit_draws_lie_in_their_intervals() {
        let mut r = vessel_rng(1, 0, 0);
        let mut lo: f64 = 1.0;
        let mut hi: f64 = -1.0;
        for _ in 0..10_000 {
            let u = unit(&mut r);
            assert!((0.0..1.0).contains(&u));
            let s = symmetric_unit(&mut r);
            assert!((-1.0..1.0).contains(&s));
            lo = lo.min(s);
            hi = hi.max(s);
        }
        assert!(lo < -0.99 && hi > 0.99, "{lo} {hi}");
    }
}
