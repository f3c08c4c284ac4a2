//! Streaming per-vessel metrics: a signal of the vessel reduced over a run, updated at every step
//! inside the stepper in O(1) memory per vessel (no trajectory is stored). A metric is a
//! [`MetricSpec`] (which signal, how it is reduced, in which time window), shared by a fleet, and
//! one [`MetricAcc`] per vessel.
//!
//! Samples are taken at t = 0 (when the metrics are attached) and at the end of every step; a
//! vessel that diverges stops sampling at its last valid state.

use crate::angle::ssa;
use crate::controller::Controller;

/// A controller's references, for the derived signals (all in SI, NED).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct Reference {
    /// Heading set-point ψ_d (rad) the controller steers to now.
    pub heading: Option<f64>,
    /// Position set-point [north, east] (m).
    pub position: Option<[f64; 2]>,
    /// Cross-track error of a path-following controller (m, positive to starboard of the path).
    pub cross_track: Option<f64>,
}

/// Where a metric's signal comes from, resolved once from its name against the model.
#[derive(Clone, Copy, Debug, PartialEq)]
pub enum SignalSource {
    /// State element k (model order).
    State(usize),
    /// Held command k.
    Input(usize),
    /// Pose element k of η = [x y z φ θ ψ].
    Eta(usize),
    /// Velocity element k of ν = [u v w p q r].
    Nu(usize),
    /// Horizontal speed over ground √(u² + v²) (m/s).
    Speed,
    /// ssa(ψ − ψ_d) with ψ_d the controller's heading reference (rad).
    HeadingError,
    /// The controller's cross-track error (m).
    CrossTrackError,
    /// Horizontal distance to the controller's position reference (m).
    PositionError,
    /// Horizontal distance to a fixed point [north, east] (m).
    DistanceTo([f64; 2]),
}

impl SignalSource {
    /// True if the signal needs a reference the controller must provide.
    pub fn needs(&self, r: &Reference) -> Option<&'static str> {
        match self {
            SignalSource::HeadingError if r.heading.is_none() => Some("a heading set-point"),
            SignalSource::CrossTrackError if r.cross_track.is_none() => Some("a path (cross-track error)"),
            SignalSource::PositionError if r.position.is_none() => Some("a position set-point"),
            _ => None,
        }
    }
}

/// How a metric reduces its signal over the window.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Reduce {
    /// Largest value.
    Max,
    /// Smallest value.
    Min,
    /// Largest |value|.
    MaxAbs,
    /// Mean of the samples.
    Mean,
    /// Root mean square of the samples.
    Rms,
    /// The last sample.
    Final,
    /// ∫ value dt (a sample at the end of each step times dt).
    Integral,
    /// Total time (s) the value is above the threshold.
    TimeAbove,
    /// First time (s) the value is above the threshold (NaN: never).
    FirstTimeAbove,
    /// Last time (s) the value was above the threshold (NaN: never), e.g. a settling time.
    LastTimeAbove,
}

impl Reduce {
    /// Every reduction and its name, as scenario files spell it.
    pub const NAMES: [(&'static str, Reduce); 10] = [
        ("max", Reduce::Max),
        ("min", Reduce::Min),
        ("max_abs", Reduce::MaxAbs),
        ("mean", Reduce::Mean),
        ("rms", Reduce::Rms),
        ("final", Reduce::Final),
        ("integral", Reduce::Integral),
        ("time_above", Reduce::TimeAbove),
        ("first_time_above", Reduce::FirstTimeAbove),
        ("last_time_above", Reduce::LastTimeAbove),
    ];

    /// The reduction called `name`.
    pub fn from_name(name: &str) -> Option<Reduce> {
        Self::NAMES.iter().find(|(n, _)| *n == name).map(|e| e.1)
    }

    /// True for the reductions that compare with a threshold.
    pub fn uses_threshold(self) -> bool {
        matches!(self, Reduce::TimeAbove | Reduce::FirstTimeAbove | Reduce::LastTimeAbove)
    }
}

/// One metric: a signal, scaled (e.g. rad → deg), optionally its rate of change, compared by
/// magnitude for the threshold reductions if `abs`, reduced over the window [after, before].
#[derive(Clone, Debug, PartialEq)]
pub struct MetricSpec {
    /// Name (a results column).
    pub name: String,
    /// The signal.
    pub source: SignalSource,
    /// Factor applied to the signal (180/π for a `_deg` signal).
    pub scale: f64,
    /// Reduce the signal's rate of change (finite difference over the step) instead.
    pub rate: bool,
    /// The reduction.
    pub reduce: Reduce,
    /// Threshold of the `*_above` reductions, in the scaled unit.
    pub threshold: f64,
    /// Compare |value| with the threshold.
    pub abs: bool,
    /// Window start (s).
    pub after: f64,
    /// Window end (s), +∞ for the whole run.
    pub before: f64,
}

/// A metric's running state for one vessel.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct MetricAcc {
    acc: f64,
    n: u64,
    prev: f64,
    prev_t: f64,
    has_prev: bool,
}

impl Default for MetricAcc {
    fn default() -> Self {
        MetricAcc { acc: f64::NAN, n: 0, prev: 0.0, prev_t: 0.0, has_prev: false }
    }
}

/// The vessel's quantities a signal is read from at one sample.
pub struct SampleView<'a> {
    /// Time (s).
    pub t: f64,
    /// Step (s).
    pub dt: f64,
    /// State (model order).
    pub x: &'a [f64],
    /// Held commands.
    pub u: &'a [f64],
    /// Pose η.
    pub eta: &'a [f64; 6],
    /// Velocity ν.
    pub nu: &'a [f64; 6],
    /// The controller's references.
    pub reference: Reference,
}

impl SignalSource {
    /// The raw signal (SI) at a sample; NaN where a reference is missing.
    #[inline(always)]
    pub fn value(&self, s: &SampleView) -> f64 {
        match *self {
            SignalSource::State(k) => s.x[k],
            SignalSource::Input(k) => s.u[k],
            SignalSource::Eta(k) => s.eta[k],
            SignalSource::Nu(k) => s.nu[k],
            SignalSource::Speed => s.nu[0].hypot(s.nu[1]),
            SignalSource::HeadingError => s.reference.heading.map_or(f64::NAN, |h| ssa(s.eta[5] - h)),
            SignalSource::CrossTrackError => s.reference.cross_track.unwrap_or(f64::NAN),
            SignalSource::PositionError => {
                s.reference.position.map_or(f64::NAN, |p| (s.eta[0] - p[0]).hypot(s.eta[1] - p[1]))
            }
            SignalSource::DistanceTo(p) => (s.eta[0] - p[0]).hypot(s.eta[1] - p[1]),
        }
    }
}

impl MetricSpec {
    /// Add the sample `s` to `acc`.
    #[inline(always)]
    pub fn update(&self, acc: &mut MetricAcc, s: &SampleView) {
        let raw = self.source.value(s) * self.scale;
        let v = if self.rate {
            let prev = (acc.prev, acc.prev_t, acc.has_prev);
            acc.prev = raw;
            acc.prev_t = s.t;
            acc.has_prev = true;
            match prev {
                (p, tp, true) if s.t > tp => (raw - p) / (s.t - tp),
                _ => return,
            }
        } else {
            raw
        };
        if s.t < self.after || s.t > self.before {
            return;
        }
        // the threshold reductions compare |v| if `abs`
        let c = || if self.abs { v.abs() } else { v };
        let first = acc.n == 0;
        acc.n += 1;
        match self.reduce {
            Reduce::Max => acc.acc = if first { v } else { acc.acc.max(v) },
            Reduce::Min => acc.acc = if first { v } else { acc.acc.min(v) },
            Reduce::MaxAbs => acc.acc = if first { v.abs() } else { acc.acc.max(v.abs()) },
            Reduce::Mean => acc.acc = if first { v } else { acc.acc + v },
            Reduce::Rms => acc.acc = if first { v * v } else { acc.acc + v * v },
            Reduce::Final => acc.acc = v,
            // each sample stands for the step that ends at it (the one at t = 0 for none)
            Reduce::Integral => acc.acc = if first { 0.0 } else { acc.acc + v * s.dt },
            Reduce::TimeAbove => {
                let above = if c() > self.threshold && !first { s.dt } else { 0.0 };
                acc.acc = if first { 0.0 } else { acc.acc + above };
            }
            Reduce::FirstTimeAbove => {
                if acc.acc.is_nan() && c() > self.threshold {
                    acc.acc = s.t;
                }
            }
            Reduce::LastTimeAbove => {
                if c() > self.threshold {
                    acc.acc = s.t;
                }
            }
        }
    }

    /// The metric's value (NaN if the window held no sample or, for the `first`/`last` time
    /// reductions, the threshold was never exceeded).
    pub fn value(&self, acc: &MetricAcc) -> f64 {
        if acc.n == 0 {
            return f64::NAN;
        }
        match self.reduce {
            Reduce::Mean => acc.acc / acc.n as f64,
            Reduce::Rms => (acc.acc / acc.n as f64).sqrt(),
            _ => acc.acc,
        }
    }
}

/// The references of a vessel's controller (none without one).
#[inline]
pub fn reference_of(c: Option<&dyn Controller>) -> Reference {
    c.map(|c| c.reference()).unwrap_or_default()
}

#[cfg(test)]
mod tests {
    use super::*;

    fn spec(source: SignalSource, reduce: Reduce) -> MetricSpec {
        MetricSpec {
            name: "m".into(),
            source,
            scale: 1.0,
            rate: false,
            reduce,
            threshold: 0.5,
            abs: false,
            after: 0.0,
            before: f64::INFINITY,
        }
    }

    /// Feed samples v(t) of state element 0 at t = 0, 1, ..., and return the metric.
    fn run(m: &MetricSpec, values: &[f64]) -> f64 {
        let mut acc = MetricAcc::default();
        for (k, v) in values.iter().enumerate() {
            let x = [*v];
            let s = SampleView {
                t: k as f64,
                dt: 1.0,
                x: &x,
                u: &[],
                eta: &[0.0; 6],
                nu: &[0.0; 6],
                reference: Reference::default(),
            };
            m.update(&mut acc, &s);
        }
        m.value(&acc)
    }

    #[test]
    fn reductions_of_a_known_signal() {
        let v = [0.0, 1.0, -2.0, 0.6, 0.2];
        let st = SignalSource::State(0);
        assert_eq!(run(&spec(st, Reduce::Max), &v), 1.0);
        assert_eq!(run(&spec(st, Reduce::Min), &v), -2.0);
        assert_eq!(run(&spec(st, Reduce::MaxAbs), &v), 2.0);
        assert!((run(&spec(st, Reduce::Mean), &v) - (-0.2 / 5.0)).abs() < 1e-15);
        assert!((run(&spec(st, Reduce::Rms), &v) - ((1.0 + 4.0 + 0.36 + 0.04) / 5.0f64).sqrt()).abs() < 1e-15);
        assert_eq!(run(&spec(st, Reduce::Final), &v), 0.2);
        assert!((run(&spec(st, Reduce::Integral), &v) - (1.0 - 2.0 + 0.6 + 0.2)).abs() < 1e-15);
        // threshold 0.5: above at t = 1 and t = 3
        assert_eq!(run(&spec(st, Reduce::TimeAbove), &v), 2.0);
        assert_eq!(run(&spec(st, Reduce::FirstTimeAbove), &v), 1.0);
        assert_eq!(run(&spec(st, Reduce::LastTimeAbove), &v), 3.0);
        let mut abs = spec(st, Reduce::LastTimeAbove);
        abs.abs = true;
        assert_eq!(run(&abs, &v), 3.0);
        assert!(run(&spec(st, Reduce::FirstTimeAbove), &[0.0, 0.1]).is_nan(), "never above");
        // a window, a scale, a rate
        let mut w = spec(st, Reduce::Max);
        w.after = 2.5;
        assert_eq!(run(&w, &v), 0.6);
        let mut r = spec(st, Reduce::MaxAbs);
        r.rate = true;
        r.scale = 10.0;
        assert_eq!(run(&r, &v), 30.0, "the fastest change, -20 then +26 per unit time, scaled");
        assert!(run(&w, &[1.0, 2.0]).is_nan(), "an empty window");
    }

    #[test]
    fn derived_signals() {
        let eta = [3.0, 4.0, 0.0, 0.0, 0.0, 0.1];
        let nu = [3.0, 4.0, 0.0, 0.0, 0.0, 0.0];
        let r = Reference { heading: Some(0.3), position: Some([0.0, 0.0]), cross_track: Some(-2.0) };
        let s = SampleView { t: 0.0, dt: 0.1, x: &[], u: &[], eta: &eta, nu: &nu, reference: r };
        assert_eq!(SignalSource::Speed.value(&s), 5.0);
        assert!((SignalSource::HeadingError.value(&s) - -0.2).abs() < 1e-15);
        assert_eq!(SignalSource::PositionError.value(&s), 5.0);
        assert_eq!(SignalSource::CrossTrackError.value(&s), -2.0);
        assert_eq!(SignalSource::DistanceTo([3.0, 0.0]).value(&s), 4.0);
        assert_eq!(SignalSource::HeadingError.needs(&Reference::default()), Some("a heading set-point"));
        assert_eq!(SignalSource::Speed.needs(&Reference::default()), None);
    }
}
