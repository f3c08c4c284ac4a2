//! Run-time choice of the instruction set: a [`LaneKernel`] is written once, generic over its lane
//! width and [`Isa`], and [`dispatch`] runs the instantiation compiled for the best instruction set
//! the CPU has (checked once per process).

#[cfg(target_arch = "x86_64")]
use super::isa::{Avx2, Avx512};
use super::isa::{Baseline, Isa};
use std::sync::atomic::{AtomicU8, Ordering};

/// A computation over lanes, written once; [`dispatch`] instantiates it per instruction set.
/// Implementations mark `run` and everything it calls `#[inline(always)]`, so the body is compiled
/// inside the instruction set's `#[target_feature]` wrapper.
pub trait LaneKernel {
    /// What the computation returns.
    type Output;
    /// The computation on instruction set `I` (its token `isa` makes its lanes).
    fn run<I: Isa>(self, isa: I) -> Self::Output;
}

/// The instruction-set paths of the lane code.
#[derive(Clone, Copy, Debug, PartialEq, Eq, PartialOrd, Ord)]
pub enum SimdLevel {
    /// What the build targets (SSE2 on generic x86-64; NEON on aarch64), 4 lanes, no FMA.
    Baseline,
    /// AVX2 with FMA (x86-64-v3), 4 lanes.
    Avx2Fma,
    /// AVX-512F (x86-64-v4), 8 lanes, FMA.
    Avx512,
}

impl SimdLevel {
    /// The name used by `VESSELSIM_SIMD` and reports: `baseline`, `avx2`, `avx512`.
    pub fn name(self) -> &'static str {
        match self {
            SimdLevel::Baseline => "baseline",
            SimdLevel::Avx2Fma => "avx2",
            SimdLevel::Avx512 => "avx512",
        }
    }

    /// Lanes per vector on this path: 8 for AVX-512, else 4.
    pub fn width(self) -> usize {
        match self {
            SimdLevel::Avx512 => 8,
            SimdLevel::Baseline | SimdLevel::Avx2Fma => 4,
        }
    }

    /// The best path this CPU runs.
    pub fn detect() -> SimdLevel {
        #[cfg(target_arch = "x86_64")]
        {
            if std::arch::is_x86_feature_detected!("avx512f") {
                return SimdLevel::Avx512;
            }
            if std::arch::is_x86_feature_detected!("avx2") && std::arch::is_x86_feature_detected!("fma") {
                return SimdLevel::Avx2Fma;
            }
        }
        SimdLevel::Baseline
    }

    /// `requested` if this CPU runs it, else the best it has below.
    pub fn capped(requested: SimdLevel) -> SimdLevel {
        requested.min(SimdLevel::detect())
    }
}

/// The path in force: 0 = not decided yet, else `SimdLevel as u8 + 1`.
static LEVEL: AtomicU8 = AtomicU8::new(0);

impl SimdLevel {
    fn from_code(c: u8) -> SimdLevel {
        match c {
            1 => SimdLevel::Baseline,
            2 => SimdLevel::Avx2Fma,
            _ => SimdLevel::Avx512,
        }
    }

    /// Parse a `VESSELSIM_SIMD` value: `baseline`, `avx2`, `avx512`.
    pub fn parse(s: &str) -> Option<SimdLevel> {
        match s {
            "baseline" => Some(SimdLevel::Baseline),
            "avx2" => Some(SimdLevel::Avx2Fma),
            "avx512" => Some(SimdLevel::Avx512),
            _ => None,
        }
    }
}

/// The path lane code takes in this process: the best the CPU has, or `VESSELSIM_SIMD`
/// (`baseline`, `avx2`, `avx512`; capped at what the CPU has; another value is ignored with a
/// warning on stderr), or what [`set_simd_level`] chose. Decided on first use.
pub fn simd_level() -> SimdLevel {
    match LEVEL.load(Ordering::Relaxed) {
        0 => {
            let level = match std::env::var("VESSELSIM_SIMD") {
                Ok(v) => SimdLevel::parse(&v).map(SimdLevel::capped).unwrap_or_else(|| {
                    eprintln!(
                        "vesselsim: VESSELSIM_SIMD={v:?} is not one of baseline, avx2, avx512; using the CPU's best"
                    );
                    SimdLevel::detect()
                }),
                Err(_) => SimdLevel::detect(),
            };
            // a concurrent first use decides the same way; keep whichever landed first
            let _ = LEVEL.compare_exchange(0, level as u8 + 1, Ordering::Relaxed, Ordering::Relaxed);
            SimdLevel::from_code(LEVEL.load(Ordering::Relaxed))
        }
        c => SimdLevel::from_code(c),
    }
}

/// Make every later lane computation of the process take path `level` (capped at what the CPU
/// has); returns the path now in force. For comparing the paths (benches, tests) in one process:
/// results computed before and after differ at round-off.
pub fn set_simd_level(level: SimdLevel) -> SimdLevel {
    let level = SimdLevel::capped(level);
    LEVEL.store(level as u8 + 1, Ordering::Relaxed);
    level
}

/// Run `k` on the path of [`simd_level`].
#[inline]
pub fn dispatch<K: LaneKernel>(k: K) -> K::Output {
    dispatch_at(simd_level(), k)
}

/// Run `k` on path `level` (which must be one this CPU runs: [`SimdLevel::capped`]); tests use it
/// to compare the paths in one process.
#[inline]
pub fn dispatch_at<K: LaneKernel>(level: SimdLevel, k: K) -> K::Output {
    #[cfg(target_arch = "x86_64")]
    {
        match SimdLevel::capped(level) {
            // SAFETY: `capped` returned the level only because the CPU reports its features.
            SimdLevel::Avx512 => unsafe { avx512(k) },
            SimdLevel::Avx2Fma => unsafe { avx2(k) },
            SimdLevel::Baseline => k.run(Baseline(())),
        }
    }
    #[cfg(not(target_arch = "x86_64"))]
    {
        let _ = level;
        k.run(Baseline(()))
    }
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx2,fma")]
unsafe fn avx2<K: LaneKernel>(k: K) -> K::Output {
    k.run(Avx2(()))
}

#[cfg(target_arch = "x86_64")]
#[target_feature(enable = "avx512f,avx2,fma")]
unsafe fn avx512<K: LaneKernel>(k: K) -> K::Output {
    k.run(Avx512(()))
}
