//! Manoeuvring-trial analysis (control.md §12; Fossen 1994 §5.5, IMO MSC.137(76)): turning
//! circle, zig-zag, the IMO criteria, Norrbin's P number and Nomoto K, T identification from
//! sampled trajectories. Pure functions of the samples; running the manoeuvre is the caller's.
//!
//! Conventions (§12): the rudder is executed at the first sample; event times are interpolated
//! linearly between samples; heading extremes are sample extremes; path length s(t) = ∫U dt by
//! the trapezoidal rule. Angles are rad inside, degrees only in names that say so.

use crate::error::{ControlError, ControlResult};
/// One sample of a trial: time, pose in the horizontal plane, velocities and the rudder.
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct TrialSample {
    /// Time (s).
    pub t: f64,
    /// North position x (m).
    pub x: f64,
    /// East position y (m).
    pub y: f64,
    /// Heading ψ (rad), continuous (not wrapped).
    pub psi: f64,
    /// Surge speed u (m/s).
    pub u: f64,
    /// Sway speed v (m/s).
    pub v: f64,
    /// Yaw rate r (rad/s).
    pub r: f64,
    /// Rudder command held over the step that starts here (rad, positive to starboard).
    pub rudder_command: f64,
    /// Actual rudder angle (rad, positive to starboard); the command if the model has no servo.
    pub rudder: f64,
}

impl TrialSample {
    /// Speed U = √(u² + v²) (m/s).
    pub fn speed(&self) -> f64 {
        self.u.hypot(self.v)
    }
}

/// Linear interpolation of `f` between samples `a` and `b` at the fraction `s` ∈ [0, 1].
fn lerp(a: f64, b: f64, s: f64) -> f64 {
    a + s * (b - a)
}

/// The first crossing of `level` by g(sample) going up (g increasing through it), after index
/// `from`: (index k with g_k < level ≤ g_{k+1}, fraction s). A sample exactly at the level counts.
fn first_crossing(
    samples: &[TrialSample],
    from: usize,
    level: f64,
    g: impl Fn(&TrialSample) -> f64,
) -> Option<(usize, f64)> {
    if let Some(first) = samples.get(from) {
        if g(first) >= level {
            return Some((from, 0.0));
        }
    }
    for k in from..samples.len().saturating_sub(1) {
        let (a, b) = (g(&samples[k]), g(&samples[k + 1]));
        if a < level && b >= level {
            return Some((k, (level - a) / (b - a)));
        }
    }
    None
}

/// Path length s_k = ∫₀^{t_k} U dt (trapezoidal), one value per sample (m).
pub fn path_length(samples: &[TrialSample]) -> Vec<f64> {
    let mut s = Vec::with_capacity(samples.len());
    let mut acc = 0.0;
    for (k, p) in samples.iter().enumerate() {
        if k > 0 {
            let q = &samples[k - 1];
            acc += 0.5 * (p.t - q.t) * (p.speed() + q.speed());
        }
        s.push(acc);
    }
    s
}

/// Turning-circle metrics (§12.1). Lengths in m, times in s; `None` where the run did not get
/// that far (e.g. the heading never changed by 180°).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct TurningCircle {
    /// +1 for a starboard turn, −1 for port (the sign of the heading change).
    pub direction: f64,
    /// Time to a 90° heading change.
    pub t90: Option<f64>,
    /// Time to 180°.
    pub t180: Option<f64>,
    /// Advance: displacement along the original course at 90°.
    pub advance: Option<f64>,
    /// Transfer: |lateral displacement| at 90°.
    pub transfer: Option<f64>,
    /// Tactical diameter: |lateral displacement| at 180°.
    pub tactical_diameter: Option<f64>,
    /// Steady turning diameter 2 U_ss/|r_ss| at the last sample; `None` where the turn is not
    /// steady (see [`TurningCircle::unsteady`]).
    pub steady_diameter: Option<f64>,
    /// Speed ratio U_ss/U₀ (`None` where not steady).
    pub speed_ratio: Option<f64>,
    /// Steady yaw rate r_ss (deg/s) at the last sample (`None` where not steady).
    pub r_ss_deg_s: Option<f64>,
    /// Drift angle β = atan2(v, u) in the steady turn (deg; `None` where not steady).
    pub drift_angle_deg: Option<f64>,
    /// Why the steady values are missing: the run ended before the yaw rate and the speed
    /// settled ([`STEADY_TOLERANCE`] over the last [`STEADY_WINDOW`] of the run), or the vessel
    /// is not turning. `None` when the turn is steady.
    pub unsteady: Option<String>,
}

/// The part of a turning circle's run over which the steady values are judged: its last tenth.
pub const STEADY_WINDOW: f64 = 0.1;

/// Largest relative change of r and of U over the [`STEADY_WINDOW`] for a steady turn (1 %).
pub const STEADY_TOLERANCE: f64 = 0.01;

/// Why the turn of `samples` is not steady at the end, or `None` if it is: r and U each change
/// by at most [`STEADY_TOLERANCE`] (relative) over the last [`STEADY_WINDOW`] of the run and
/// the vessel is turning and under way.
pub fn unsteady_turn(samples: &[TrialSample]) -> Option<String> {
    let (first, last) = (samples.first()?, samples.last()?);
    let span = last.t - first.t;
    let from = last.t - STEADY_WINDOW * span;
    let k = samples.partition_point(|p| p.t < from).min(samples.len() - 1);
    let start = &samples[k];
    let window = last.t - start.t;
    if !(last.r.is_finite() && last.speed().is_finite()) || last.r.abs() < 1e-12 || last.speed() < 1e-9 {
        return Some(format!(
            "the vessel is not turning under way at the end (r = {:.3e} deg/s, U = {:.3e} m/s)",
            last.r.to_degrees(),
            last.speed()
        ));
    }
    if k + 1 >= samples.len() || window <= 0.0 {
        return Some("too few samples to judge steadiness".to_string());
    }
    let change = |a: f64, b: f64| (b - a).abs() / b.abs();
    let (dr, du) = (change(start.r, last.r), change(start.speed(), last.speed()));
    let tol = STEADY_TOLERANCE;
    if dr > tol || du > tol {
        let (what, by) = if dr >= du { ("yaw rate", dr) } else { ("speed", du) };
        return Some(format!(
            "the {what} still changed by {:.2} % over the last {window:.0} s (steady: at most {:.0} %): a longer \
             duration",
            100.0 * by,
            100.0 * tol
        ));
    }
    None
}

/// Analyse a turning circle from `samples` (execute at the first sample).
pub fn turning_circle(samples: &[TrialSample]) -> ControlResult<TurningCircle> {
    let (Some(first), Some(last)) = (samples.first(), samples.last()) else {
        return Err(ControlError::param("samples", "a turning circle needs samples"));
    };
    let psi0 = first.psi;
    let direction = if last.psi >= psi0 { 1.0 } else { -1.0 };
    let (c, s) = (psi0.cos(), psi0.sin());
    let along = |p: &TrialSample| (p.x - first.x) * c + (p.y - first.y) * s;
    let lateral = |p: &TrialSample| -(p.x - first.x) * s + (p.y - first.y) * c;
    let at = |deg: f64| {
        first_crossing(samples, 0, deg.to_radians(), |p| direction * (p.psi - psi0)).map(|(k, f)| {
            let (a, b) = (&samples[k], &samples[(k + 1).min(samples.len() - 1)]);
            (lerp(a.t, b.t, f), lerp(along(a), along(b), f), lerp(lateral(a), lateral(b), f).abs())
        })
    };
    let (p90, p180) = (at(90.0), at(180.0));
    let unsteady = unsteady_turn(samples);
    let steady = |v: f64| unsteady.is_none().then_some(v);
    Ok(TurningCircle {
        direction,
        t90: p90.map(|p| p.0),
        t180: p180.map(|p| p.0),
        advance: p90.map(|p| p.1),
        transfer: p90.map(|p| p.2),
        tactical_diameter: p180.map(|p| p.2),
        steady_diameter: steady(2.0 * last.speed() / last.r.abs()),
        speed_ratio: steady(last.speed() / first.speed()),
        r_ss_deg_s: steady(last.r.to_degrees()),
        drift_angle_deg: steady(last.v.atan2(last.u).to_degrees()),
        unsteady,
    })
}

/// Zig-zag metrics (§12.2). Overshoots in degrees; `None` where the run ended first.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct ZigZagMetrics {
    /// Times of the rudder executes (s): the first sample, then every sign change of the command.
    pub executes: Vec<f64>,
    /// First overshoot: max ψ between executes 2 and 3 minus ψ_sw (deg).
    pub first_overshoot_deg: Option<f64>,
    /// Second overshoot: −min ψ between executes 3 and 4 minus ψ_sw (deg).
    pub second_overshoot_deg: Option<f64>,
    /// Initial turning time: from execute 1 to ψ = ψ_sw (interpolated, s).
    pub initial_turning_time: Option<f64>,
    /// Path length travelled by then (m).
    pub distance_to_switch: Option<f64>,
    /// Time to check yaw after executes 2 and 3: to the following heading extreme (s).
    pub time_to_check_yaw: Vec<f64>,
    /// Period: time between executes 2 and 4 (s).
    pub period: Option<f64>,
}

/// Analyse a δ/ψ_sw zig-zag with switching heading `psi_switch` (rad) relative to the first
/// sample's heading.
pub fn zigzag(samples: &[TrialSample], psi_switch: f64) -> ControlResult<ZigZagMetrics> {
    let Some(first) = samples.first() else { return Err(ControlError::param("samples", "a zig-zag needs samples")) };
    let psi0 = first.psi;
    let mut executes = vec![0usize];
    for k in 1..samples.len() {
        if samples[k].rudder_command.signum() != samples[k - 1].rudder_command.signum() {
            executes.push(k);
        }
    }
    let rel = |k: usize| samples[k].psi - psi0;
    let extreme = |from: usize, to: usize, sign: f64| {
        (from..=to.min(samples.len() - 1)).max_by(|&a, &b| (sign * rel(a)).total_cmp(&(sign * rel(b))))
    };
    let sw_deg = psi_switch.to_degrees();
    let (mut first_os, mut second_os, mut check) = (None, None, Vec::new());
    if executes.len() >= 3 {
        if let Some(k) = extreme(executes[1], executes[2], 1.0) {
            first_os = Some(rel(k).to_degrees() - sw_deg);
            check.push(samples[k].t - samples[executes[1]].t);
        }
    }
    if executes.len() >= 4 {
        if let Some(k) = extreme(executes[2], executes[3], -1.0) {
            second_os = Some(-rel(k).to_degrees() - sw_deg);
            check.push(samples[k].t - samples[executes[2]].t);
        }
    }
    let s = path_length(samples);
    let reach = first_crossing(samples, 0, psi_switch, |p| p.psi - psi0);
    Ok(ZigZagMetrics {
        executes: executes.iter().map(|&k| samples[k].t).collect(),
        first_overshoot_deg: first_os,
        second_overshoot_deg: second_os,
        initial_turning_time: reach.map(|(k, f)| lerp(samples[k].t, samples[(k + 1).min(samples.len() - 1)].t, f)),
        distance_to_switch: reach.map(|(k, f)| lerp(s[k], s[(k + 1).min(s.len() - 1)], f)),
        time_to_check_yaw: check,
        period: (executes.len() >= 4).then(|| samples[executes[3]].t - samples[executes[1]].t),
    })
}

/// Stopping-test metrics (§12.7): from the order (first sample) until the ahead speed u first
/// falls to `u_stop` (interpolated).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct Stopping {
    /// The stop criterion u ≤ u_stop (m/s).
    pub u_stop: f64,
    /// Time to stop (s); `None` if the run ended first.
    pub time_to_stop: Option<f64>,
    /// Track reach: path length travelled (m).
    pub track_reach: Option<f64>,
    /// Head reach: displacement along the original course (m).
    pub head_reach: Option<f64>,
    /// Lateral deviation at the stop (m, positive to starboard of the original course).
    pub lateral_deviation: Option<f64>,
    /// The run's length (s).
    pub duration: f64,
    /// The surge speed at the run's end (m/s): where the stop was not reached, how far from it
    /// the run ended.
    pub u_end: f64,
}

/// Analyse a crash or inertia stop from `samples` with the stop criterion u ≤ `u_stop` (m/s).
pub fn stopping(samples: &[TrialSample], u_stop: f64) -> ControlResult<Stopping> {
    let Some(first) = samples.first() else {
        return Err(ControlError::param("samples", "a stopping test needs samples"));
    };
    if !(u_stop.is_finite() && u_stop < first.u) {
        return Err(ControlError::param(
            "u_stop",
            format!("u_stop = {u_stop} m/s: must be below the initial speed {} m/s", first.u),
        ));
    }
    let (c, s) = (first.psi.cos(), first.psi.sin());
    let path = path_length(samples);
    let at = first_crossing(samples, 0, -u_stop, |p| -p.u);
    let pick = |f: &dyn Fn(usize) -> f64| {
        at.map(|(k, fr)| {
            let k1 = (k + 1).min(samples.len() - 1);
            lerp(f(k), f(k1), fr)
        })
    };
    Ok(Stopping {
        u_stop,
        time_to_stop: pick(&|k| samples[k].t - first.t),
        track_reach: pick(&|k| path[k]),
        head_reach: pick(&|k| (samples[k].x - first.x) * c + (samples[k].y - first.y) * s),
        lateral_deviation: pick(&|k| -(samples[k].x - first.x) * s + (samples[k].y - first.y) * c),
        duration: samples[samples.len() - 1].t - first.t,
        u_end: samples[samples.len() - 1].u,
    })
}

/// One IMO MSC.137(76) criterion: value, limit (same unit) and whether it passes.
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct Criterion {
    /// What is measured.
    pub name: &'static str,
    /// The unit of value and limit.
    pub unit: &'static str,
    /// Achieved.
    pub value: f64,
    /// Allowed maximum.
    pub limit: f64,
    /// value ≤ limit.
    pub pass: bool,
}

/// The trial results the IMO criteria are judged on; any may be missing (not run).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ImoTrials {
    /// Advance in the 35° turning circle (m).
    pub advance: Option<f64>,
    /// Tactical diameter in the 35° turning circle (m).
    pub tactical_diameter: Option<f64>,
    /// Distance travelled by a 10° heading change with 10° rudder (m): the 10/10 zig-zag's
    /// distance to the switch.
    pub initial_turning_distance: Option<f64>,
    /// 10/10 zig-zag first and second overshoots (deg).
    pub zz10_overshoots_deg: (Option<f64>, Option<f64>),
    /// 20/20 zig-zag first overshoot (deg).
    pub zz20_first_overshoot_deg: Option<f64>,
    /// Track reach of the full-astern stopping test (m).
    pub track_reach: Option<f64>,
}

/// The names of the IMO criteria whose trial value is missing in `trials`, in the order of
/// [`imo_criteria`].
pub fn imo_missing(trials: &ImoTrials) -> Vec<&'static str> {
    imo_rows(1.0, 1.0, trials).iter().filter(|r| r.2.is_none()).map(|r| r.0).collect()
}

/// The IMO MSC.137(76) criteria (§12.3) for ship length `length` (m) at test speed `speed`
/// (m/s), each with its value, limit and pass/fail; criteria whose trial is missing are left out
/// (see [`imo_missing`]).
pub fn imo_criteria(length: f64, speed: f64, trials: &ImoTrials) -> Vec<Criterion> {
    imo_rows(length, speed, trials)
        .iter()
        .filter_map(|&(name, unit, value, limit)| {
            value.map(|v| Criterion { name, unit, value: v, limit, pass: v <= limit })
        })
        .collect()
}

/// (name, unit, value, limit) of every IMO criterion.
fn imo_rows(length: f64, speed: f64, trials: &ImoTrials) -> [(&'static str, &'static str, Option<f64>, f64); 7] {
    let lv = length / speed;
    let (first10, second10) = if lv < 10.0 {
        (10.0, 25.0)
    } else if lv < 30.0 {
        (5.0 + 0.5 * lv, 17.5 + 0.75 * lv)
    } else {
        (20.0, 40.0)
    };
    [
        ("turning ability: advance", "m", trials.advance, 4.5 * length),
        ("turning ability: tactical diameter", "m", trials.tactical_diameter, 5.0 * length),
        (
            "initial turning ability: distance to 10 deg heading change",
            "m",
            trials.initial_turning_distance,
            2.5 * length,
        ),
        ("yaw checking: 10/10 first overshoot", "deg", trials.zz10_overshoots_deg.0, first10),
        ("yaw checking: 10/10 second overshoot", "deg", trials.zz10_overshoots_deg.1, second10),
        ("yaw checking: 20/20 first overshoot", "deg", trials.zz20_first_overshoot_deg, 25.0),
        ("stopping ability: track reach", "m", trials.track_reach, 15.0 * length),
    ]
}

/// Norrbin's measure of manoeuvrability P = K'(1 − T' + T' e^{−1/T'}) with K' = K L/U, T' = T U/L
/// (§12.8): the heading change per unit rudder in one ship length. K in 1/s, T in s, L in m, U in m/s.
pub fn norrbin_p(k: f64, t: f64, length: f64, speed: f64) -> f64 {
    let (kp, tp) = (k * length / speed, t * speed / length);
    kp * (1.0 - tp + tp * (-1.0 / tp).exp())
}

/// First-order Nomoto model T ṙ + r = K δ + δ₀ identified from a trajectory (§12.9).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct NomotoFit {
    /// Gain K (1/s).
    pub k: f64,
    /// Time constant T (s).
    pub t: f64,
    /// Bias δ₀ (rad/s: the steady yaw rate at zero rudder), absorbing the hull's asymmetry.
    pub delta0: f64,
    /// The discrete coefficients r_{k+1} = a r_k + b δ_k + c (for the `Discrete` fit).
    pub abc: Option<[f64; 3]>,
}

/// Nomoto K, T by linear least squares on the exact discretisation r_{k+1} = a r_k + b δ_k + c
/// over equally spaced samples (§12.9): T = −h/ln a, K = b/(1 − a), δ₀ = c/(1 − a). δ is the
/// actual rudder angle (positive to starboard). Solved by Householder QR.
pub fn nomoto_discrete(samples: &[TrialSample]) -> ControlResult<NomotoFit> {
    if samples.len() < 4 {
        return Err(ControlError::param("samples", format!("{} samples: need at least 4", samples.len())));
    }
    let h = samples[1].t - samples[0].t;
    let rows: Vec<([f64; 3], f64)> = samples.windows(2).map(|w| ([w[0].r, w[0].rudder, 1.0], w[1].r)).collect();
    let [a, b, c] = least_squares3(&rows)?;
    if !(a > 0.0 && a < 1.0) {
        return Err(ControlError::param(
            "samples",
            format!("fitted a = {a}: not a stable first-order response (need 0 < a < 1)"),
        ));
    }
    Ok(NomotoFit { k: b / (1.0 - a), t: -h / a.ln(), delta0: c / (1.0 - a), abc: Some([a, b, c]) })
}

/// Nomoto K, T by linear least squares on ṙ = −r/T + (K/T) δ + c′ with ṙ from central
/// differences (§12.9, the continuous alternative): T = −1/p, K = qT, δ₀ = c′T.
pub fn nomoto_continuous(samples: &[TrialSample]) -> ControlResult<NomotoFit> {
    if samples.len() < 5 {
        return Err(ControlError::param("samples", format!("{} samples: need at least 5", samples.len())));
    }
    let rows: Vec<([f64; 3], f64)> =
        samples.windows(3).map(|w| ([w[1].r, w[1].rudder, 1.0], (w[2].r - w[0].r) / (w[2].t - w[0].t))).collect();
    let [p, q, c] = least_squares3(&rows)?;
    if p >= 0.0 {
        return Err(ControlError::param("samples", format!("fitted −1/T = {p}: not a stable first-order response")));
    }
    let t = -1.0 / p;
    Ok(NomotoFit { k: q * t, t, delta0: c * t, abc: None })
}

/// Nomoto K, T from a rudder-step response by nonlinear least squares (§12.9): fit
/// r(t) = K δ_R (1 − e^{−t/T}) to samples (t_i, r_i) for the step δ_R, by Levenberg–Marquardt on
/// (1/T, K) from the start (`inv_t0`, `k0`). Units are the caller's (e.g. r in deg/s and δ_R in
/// deg give K in 1/s).
pub fn nomoto_step(t: &[f64], r: &[f64], delta_r: f64, inv_t0: f64, k0: f64) -> ControlResult<NomotoFit> {
    if t.len() != r.len() || t.len() < 3 {
        return Err(ControlError::param(
            "samples",
            format!("t and r: need equal lengths >= 3, got {} and {}", t.len(), r.len()),
        ));
    }
    if !(delta_r.is_finite() && delta_r != 0.0) {
        return Err(ControlError::param("delta_r", format!("delta_r = {delta_r}: must be finite and nonzero")));
    }
    if t.iter().chain(r).any(|v| !v.is_finite()) {
        return Err(ControlError::param("samples", "t and r must be finite"));
    }
    let cost = |p: [f64; 2]| -> f64 {
        t.iter().zip(r).map(|(&ti, &ri)| (ri - p[1] * delta_r * (1.0 - (-p[0] * ti).exp())).powi(2)).sum()
    };
    let mut p = [inv_t0, k0];
    let mut c = cost(p);
    let mut lambda = 1e-3;
    for _ in 0..500 {
        // normal equations of the Gauss–Newton step, J_i = ∂r̂_i/∂(1/T, K)
        let (mut jtj, mut jtr) = ([[0.0; 2]; 2], [0.0; 2]);
        for (&ti, &ri) in t.iter().zip(r) {
            let e = (-p[0] * ti).exp();
            let j = [p[1] * delta_r * ti * e, delta_r * (1.0 - e)];
            let res = ri - p[1] * delta_r * (1.0 - e);
            for a in 0..2 {
                jtr[a] += j[a] * res;
                for b in 0..2 {
                    jtj[a][b] += j[a] * j[b];
                }
            }
        }
        let mut improved = false;
        while lambda < 1e12 {
            let m = [[jtj[0][0] * (1.0 + lambda), jtj[0][1]], [jtj[1][0], jtj[1][1] * (1.0 + lambda)]];
            let det = m[0][0] * m[1][1] - m[0][1] * m[1][0];
            if det == 0.0 || !det.is_finite() {
                lambda *= 10.0;
                continue;
            }
            let step = [(m[1][1] * jtr[0] - m[0][1] * jtr[1]) / det, (m[0][0] * jtr[1] - m[1][0] * jtr[0]) / det];
            let q = [p[0] + step[0], p[1] + step[1]];
            let cq = cost(q);
            if cq.is_finite() && cq < c {
                let done = step.iter().zip(q).all(|(s, v)| s.abs() <= 1e-14 * v.abs().max(1e-12));
                p = q;
                c = cq;
                lambda = (lambda / 10.0).max(1e-15);
                improved = true;
                if done {
                    return finish_step(p);
                }
                break;
            }
            lambda *= 10.0;
        }
        if !improved {
            // no step lowers the cost: at the minimum to round-off
            return finish_step(p);
        }
    }
    finish_step(p)
}

fn finish_step(p: [f64; 2]) -> ControlResult<NomotoFit> {
    if p[0].is_nan() || p[0] <= 0.0 || !p[1].is_finite() {
        return Err(ControlError::param(
            "samples",
            format!("fitted 1/T = {}: not a stable first-order step response", p[0]),
        ));
    }
    Ok(NomotoFit { k: p[1], t: 1.0 / p[0], delta0: 0.0, abc: None })
}

/// Least squares min ‖A x − y‖ for three unknowns by Householder QR (rows (a_i, y_i)).
fn least_squares3(rows: &[([f64; 3], f64)]) -> ControlResult<[f64; 3]> {
    use vesselsim_core::nalgebra::{DMatrix, DVector};
    let a = DMatrix::from_fn(rows.len(), 3, |i, j| rows[i].0[j]);
    let y = DVector::from_iterator(rows.len(), rows.iter().map(|r| r.1));
    let qr = a.qr();
    let qty = qr.q().transpose() * y;
    let r = qr.r();
    let scale = (0..3).map(|i| r[(i, i)].abs()).fold(0.0, f64::max);
    if (0..3).any(|i| r[(i, i)].abs() <= 1e-12 * scale) {
        return Err(ControlError::param("samples", "the regressors are collinear (is the rudder ever moved?)"));
    }
    let x = r
        .solve_upper_triangular(&qty.rows(0, 3).into_owned())
        .ok_or_else(|| ControlError::param("samples", "singular least-squares system"))?;
    Ok([x[0], x[1], x[2]])
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A steady circle of radius R at speed U from the origin heading north, turning `dir`.
    fn circle(radius: f64, speed: f64, dir: f64, dt: f64, n: usize) -> Vec<TrialSample> {
        let r = dir * speed / radius;
        (0..n)
            .map(|k| {
                let t = k as f64 * dt;
                let psi = r * t;
                TrialSample {
                    t,
                    x: radius * psi.abs().sin(),
                    y: dir * radius * (1.0 - psi.cos()),
                    psi,
                    u: speed,
                    v: 0.0,
                    r,
                    rudder_command: dir * 0.6,
                    rudder: dir * 0.6,
                }
            })
            .collect()
    }

    #[test]
    fn a_perfect_circle_has_the_textbook_metrics() {
        for dir in [1.0, -1.0] {
            let c = turning_circle(&circle(500.0, 5.0, dir, 0.1, 10_000)).unwrap();
            assert_eq!(c.direction, dir);
            // advance = transfer = R at 90 deg, tactical = steady = 2R; t90 = (π/2) R/U. Linear
            // interpolation between samples 0.001 rad apart errs by at most R (Δψ)²/8 = 6.25e-5 m.
            assert!(
                (c.advance.unwrap() - 500.0).abs() < 6.25e-5 && (c.transfer.unwrap() - 500.0).abs() < 6.25e-5,
                "{c:?}"
            );
            assert!((c.tactical_diameter.unwrap() - 1000.0).abs() < 6.25e-5);
            assert!((c.steady_diameter.unwrap() - 1000.0).abs() < 1e-9 && (c.speed_ratio.unwrap() - 1.0).abs() < 1e-15);
            assert!((c.t90.unwrap() - std::f64::consts::FRAC_PI_2 * 100.0).abs() < 1e-3);
            assert!((c.t180.unwrap() - std::f64::consts::PI * 100.0).abs() < 1e-3);
            assert_eq!(c.drift_angle_deg, Some(0.0));
            assert_eq!(c.unsteady, None);
        }
        // too short a run: no 180 deg, so no tactical diameter
        let c = turning_circle(&circle(500.0, 5.0, 1.0, 0.1, 2000)).unwrap();
        assert!(c.t90.is_some() && c.t180.is_none() && c.tactical_diameter.is_none());
    }

    #[test]
    fn a_turn_still_settling_has_no_steady_values_and_says_why() {
        // the yaw rate decays as r0 e^(-t/τ) with τ = 300 s: over the last 100 s of a 1000 s run
        // it changes by e^(1/3) − 1 = 39.6 % of its final value
        let tau = 300.0;
        let s: Vec<TrialSample> = (0..=10_000)
            .map(|k| {
                let t = k as f64 * 0.1;
                TrialSample {
                    t,
                    u: 5.0,
                    r: 0.01 * (-t / tau).exp(),
                    psi: 0.01 * tau * (1.0 - (-t / tau).exp()),
                    ..Default::default()
                }
            })
            .collect();
        let c = turning_circle(&s).unwrap();
        assert_eq!((c.steady_diameter, c.speed_ratio, c.r_ss_deg_s, c.drift_angle_deg), (None, None, None, None));
        let why = c.unsteady.unwrap();
        assert!(why.contains("yaw rate still changed by 39.56 %") && why.contains("100 s"), "{why}");
        // a slower decay (τ = 1e5 s: 0.1 % over the window) counts as steady
        let slow: Vec<TrialSample> = s.iter().map(|p| TrialSample { r: 0.01 * (-p.t / 1e5).exp(), ..*p }).collect();
        assert!(turning_circle(&slow).unwrap().steady_diameter.is_some());
        // no yaw rate at all: not a turn
        let straight: Vec<TrialSample> = s.iter().map(|p| TrialSample { r: 0.0, ..*p }).collect();
        assert!(turning_circle(&straight).unwrap().unsteady.unwrap().contains("not turning"));
    }

    #[test]
    fn a_uniform_deceleration_stops_where_kinematics_says() {
        // u = u0 - a t along a course of 30 deg: stops (u = 0.05) at t = (u0 - 0.05)/a after
        // travelling u0 t - a t²/2, all of it head reach
        let (u0, a, psi) = (8.0, 0.01, 30f64.to_radians());
        let s: Vec<TrialSample> = (0..12_000)
            .map(|k| {
                let t = k as f64 * 0.1;
                let d = u0 * t - a * t * t / 2.0;
                TrialSample { t, x: d * psi.cos(), y: d * psi.sin(), psi, u: u0 - a * t, ..Default::default() }
            })
            .collect();
        let m = stopping(&s, 0.05).unwrap();
        let t = (u0 - 0.05) / a;
        let reach = u0 * t - a * t * t / 2.0;
        assert!((m.time_to_stop.unwrap() - t).abs() < 1e-9, "{m:?}");
        // the trapezoidal path of a linear speed is exact; the positions are interpolated linearly
        // between samples 0.1 s apart: error <= a (0.1)²/8
        assert!((m.track_reach.unwrap() - reach).abs() < 1e-9);
        assert!((m.head_reach.unwrap() - reach).abs() < a * 0.01 / 8.0 + 1e-9);
        assert!(m.lateral_deviation.unwrap().abs() < 1e-9);
        assert!(stopping(&s[..100], 0.05).unwrap().time_to_stop.is_none());
        assert!(stopping(&s, 9.0).is_err());
    }

    #[test]
    fn imo_limits_follow_the_length_over_speed_bands() {
        // Mariner (§12.3): L = 160.93, V = 7.7175 -> L/V = 20.8526 s
        let t = ImoTrials {
            advance: Some(570.18),
            tactical_diameter: Some(1029.2),
            initial_turning_distance: Some(231.0),
            zz10_overshoots_deg: (Some(4.979), Some(4.475)),
            zz20_first_overshoot_deg: Some(7.785),
            track_reach: None,
        };
        let c = imo_criteria(160.93, 7.7175, &t);
        assert_eq!(c.len(), 6, "no stopping trial, no stopping criterion");
        let limit = |i: usize| c[i].limit;
        assert!(
            (limit(0) - 724.185).abs() < 1e-9 && (limit(1) - 804.65).abs() < 1e-9 && (limit(2) - 402.325).abs() < 1e-9
        );
        assert!((limit(3) - 15.4263).abs() < 1e-4 && (limit(4) - 33.1395).abs() < 1e-4 && limit(5) == 25.0);
        let pass: Vec<bool> = c.iter().map(|x| x.pass).collect();
        assert_eq!(pass, [true, false, true, true, true, true], "only the tactical diameter fails");
        // the bands' ends
        let short = imo_criteria(50.0, 10.0, &t);
        assert_eq!((short[3].limit, short[4].limit), (10.0, 25.0));
        let long = imo_criteria(400.0, 5.0, &t);
        assert_eq!((long[3].limit, long[4].limit), (20.0, 40.0));
    }

    #[test]
    fn norrbin_p_of_the_mariner() {
        // §12.8: K' = 3.85756, T' = 5.14138, P = 0.351964 (K = 0.184992, T = 107.211 s)
        let (l, u) = (160.93, 7.7175);
        let k = 3.85756 * u / l;
        let t = 5.14138 * l / u;
        assert!((norrbin_p(k, t, l, u) - 0.351964).abs() < 1e-5);
        assert!((norrbin_p(0.184992, 107.21081, l, u) - 0.351964).abs() < 2e-5);
    }

    #[test]
    fn nomoto_identification_recovers_a_first_order_model() {
        // exact samples of T r' + r = K delta + d0 under a zig-zag-like rudder, with the exact
        // discretisation: both fits return K, T, d0
        let (k, t, d0, h): (f64, f64, f64, f64) = (0.05, 25.0, 0.002, 0.1);
        let a = (-h / t).exp();
        let mut r = 0.0;
        let mut s = Vec::new();
        for i in 0..6000 {
            let delta = if (i / 900) % 2 == 0 { 0.3 } else { -0.3 };
            s.push(TrialSample { t: i as f64 * h, r, rudder: delta, rudder_command: delta, ..Default::default() });
            r = a * r + (1.0 - a) * (k * delta + d0);
        }
        let f = nomoto_discrete(&s).unwrap();
        assert!(
            (f.k / k - 1.0).abs() < 1e-9 && (f.t / t - 1.0).abs() < 1e-9 && (f.delta0 / d0 - 1.0).abs() < 1e-6,
            "{f:?}"
        );
        let c = nomoto_continuous(&s).unwrap();
        // central differences of a piecewise-exponential: close, not exact
        assert!((c.k / k - 1.0).abs() < 1e-2 && (c.t / t - 1.0).abs() < 1e-2, "{c:?}");
        let flat: Vec<TrialSample> = s.iter().map(|p| TrialSample { rudder: 0.1, ..*p }).collect();
        assert!(nomoto_discrete(&flat).unwrap_err().to_string().contains("collinear"));
    }
}
