//! Worker-thread counts, checked before a pool is built: a count given to a fleet, a campaign
//! or a trial, and the `RAYON_NUM_THREADS` that sizes rayon's global pool (which rayon itself
//! ignores silently when it is not a number).

use crate::error::{CoreError, CoreResult};

/// The most worker threads a pool may have: four per logical CPU of this machine, and at
/// least 8. More only add switching; a mistyped count must not spawn a thousand threads.
pub fn max_threads() -> usize {
    std::thread::available_parallelism().map_or(1, |n| n.get()).saturating_mul(4).max(8)
}

/// `n` if it is a usable thread count (1 ..= [`max_threads`]), else an error naming `name`.
pub fn check_threads(name: &str, n: usize) -> CoreResult<usize> {
    let max = max_threads();
    if (1..=max).contains(&n) {
        Ok(n)
    } else {
        Err(CoreError::OutOfRange {
            name: name.into(),
            value: n as f64,
            allowed: format!("1..={max} (4 per logical CPU of this machine, at least 8)"),
        })
    }
}

/// Check `RAYON_NUM_THREADS`: unset, empty and `0` (rayon's "all CPUs") are fine, and so is a
/// count [`check_threads`] accepts; anything else is an error naming the variable and its value.
pub fn check_rayon_num_threads() -> CoreResult<()> {
    match std::env::var("RAYON_NUM_THREADS") {
        Err(std::env::VarError::NotPresent) => Ok(()),
        Err(std::env::VarError::NotUnicode(v)) => Err(rayon_error(&v.to_string_lossy())),
        Ok(v) => check_rayon_value(&v),
    }
}

fn check_rayon_value(v: &str) -> CoreResult<()> {
    let t = v.trim();
    if t.is_empty() {
        return Ok(());
    }
    match t.parse::<usize>() {
        Ok(0) => Ok(()),
        Ok(n) => check_threads("RAYON_NUM_THREADS", n).map(|_| ()),
        Err(_) => Err(rayon_error(v)),
    }
}

fn rayon_error(v: &str) -> CoreError {
    CoreError::Parameter {
        key: "RAYON_NUM_THREADS".into(),
        message: format!("{v:?} is not a thread count: a whole number 1..={} (or 0 or unset: all CPUs)", max_threads()),
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn counts_outside_the_range_are_errors() {
        assert_eq!(check_threads("threads", 1).unwrap(), 1);
        assert_eq!(check_threads("threads", max_threads()).unwrap(), max_threads());
        for n in [0, max_threads() + 1, 1000.max(max_threads() + 1)] {
            let e = check_threads("threads", n).unwrap_err().to_string();
            assert!(e.starts_with(&format!("threads = {n} is out of range: 1..=")), "{e}");
        }
    }

    #[test]
    fn rayon_num_threads_values() {
        // the parser alone (the variable itself is process-wide: not set from a test)
        for ok in ["", " ", "0", "1", "2"] {
            assert!(check_rayon_value(ok).is_ok(), "{ok:?}");
        }
        for bad in ["abc", "-1", "2.5", "1e3", "100000"] {
            let e = check_rayon_value(bad).unwrap_err().to_string();
            assert!(e.starts_with("RAYON_NUM_THREADS"), "{bad:?}: {e}");
        }
    }
}
