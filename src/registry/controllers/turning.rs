//! `turning`: the turning controllers of Fossen (1994) §6.4 (control.md §7.4) on a model's
//! rudder — a yaw-rate reference and a PID, LQ + feed-forward, feedback-linearising or adaptive
//! law, designed on the vessel's first-order Nomoto constants. Every law has integral action by
//! default except the adaptive one, which learns the bias n₀ instead: a single-screw ship (the
//! Mariner holds −1.1° of rudder to run straight) otherwise settles off its heading.

use super::{rudder_and_limit, steering_nomoto, VesselContext, RUDDER_LIMIT};
use crate::params::{check_keys_of, choice, list, number, number_of, ParamError, ParamMap, ParamSpec, DEG};
use crate::registry::{spec, spec_named};
use vesselsim_control::turning::{SteeringModel, TurnLaw, TurnReference, Turning};
use vesselsim_control::HeadingPidGains;
use vesselsim_core::controller::Controller;

pub(super) const TURNING_PARAMS: &[ParamSpec] = &[
    ParamSpec {
        name: "heading_deg",
        unit: "deg",
        default: None,
        range: [-360.0, 360.0],
        description: "final heading psi_f: turn to it at most rate_deg_s (default: none, turn at rate_deg_s)",
    },
    ParamSpec {
        name: "rate_deg_s",
        unit: "deg/s",
        default: None,
        range: [-30.0, 30.0],
        description: "turn rate r_c (no heading_deg; positive: starboard), or the rate limit r_max (default with \
                      heading_deg: K delta_max/2, the steady rate of half the rudder)",
    },
    ParamSpec {
        name: "time_constant",
        unit: "s",
        default: None,
        range: [1e-3, 1e5],
        description: "tau of the rate build-up r_d' = (r_c - r_d)/tau (default: |T|/4)",
    },
    ParamSpec {
        name: "method",
        unit: "-",
        default: None,
        range: [0.0, 0.0],
        description: "\"lq\" (default: LQ gains + feed-forward, 6.4.2), \"pid\" (PID + feed-forward, 6.4.1), \
                      \"fl\" (feedback linearisation, 6.4.3) or \"adaptive_fl\" (6.4.4)",
    },
    ParamSpec {
        name: "kp",
        unit: "-",
        default: None,
        range: [0.0, 1e9],
        description: "lq, pid: K_p (rad/rad); fl: K_p (1/s^2) (default: from the design; give ki = 0 with fl for \
                      K_p = omega_n^2, K_d = 2 zeta omega_n)",
    },
    ParamSpec {
        name: "kd",
        unit: "-",
        default: None,
        range: [0.0, 1e9],
        description: "lq, pid: K_d (s); fl: K_d (1/s); adaptive_fl: K_D (s) (default: from the design; \
                      adaptive_fl: omega_n T/K)",
    },
    ParamSpec {
        name: "ki",
        unit: "-",
        default: None,
        range: [0.0, 1e9],
        description: "K_i (default: lq, pid: w K_p/10 with w the closed loop's natural frequency; fl: omega_n^3/10, \
                      with K_p = omega_n^2 (1 + zeta/5), K_d = omega_n (2 zeta + 1/10))",
    },
    spec!("omega_n", "rad/s", 0.05, 1e-4, 10.0, "pid, fl, adaptive_fl: closed-loop natural frequency"),
    spec!("zeta", "-", 1.0, 0.05, 10.0, "pid, fl: closed-loop relative damping"),
    spec!(
        "rudder_weight",
        "-",
        1.0,
        1e-6,
        1e6,
        "lq: rudder weight lambda of J = int(psi~^2 + q22 r~^2 + lambda delta^2), K_p = 1/sqrt(lambda)"
    ),
    spec!("q22", "s^2", 0.0, 0.0, 1e6, "lq: yaw-rate weight"),
    ParamSpec {
        name: "lambda",
        unit: "rad/s",
        default: None,
        range: [1e-5, 10.0],
        description: "adaptive_fl: sliding-surface bandwidth, s = r~ + lambda psi~ (default: omega_n)",
    },
    ParamSpec {
        name: "gamma",
        unit: "-",
        default: None,
        range: [0.0, 1e30],
        description: "adaptive_fl: adaptation gains of [T/K, n1/K, n3/K, n0/K] (default: K_D/(t_a Phi_i^2) with \
                      t_a = 10/omega_n and Phi = [r/tau, r, r^3, 1] at the turn rate)",
    },
    spec!("sigma", "1/s", 0.0, 0.0, 10.0, "adaptive_fl: sigma-modification leakage towards the initial estimates"),
    ParamSpec {
        name: "nomoto_k",
        unit: "1/s",
        default: None,
        range: [-100.0, 100.0],
        description: "Nomoto gain K of the design (default: the vessel's, from its linearisation)",
    },
    ParamSpec {
        name: "nomoto_t",
        unit: "s",
        default: None,
        range: [-1e5, 1e5],
        description: "Nomoto time constant T of the design (default: the vessel's)",
    },
    spec!("n1_hat", "-", 1.0, -1e3, 1e3, "H_N(r) = n3 r^3 + n1 r: linear term of the design"),
    spec!("n3_hat", "s^2", 0.0, 0.0, 1e9, "H_N cubic term of the design (0: linear Nomoto)"),
    spec!("n0_hat", "rad/s", 0.0, -1.0, 1.0, "H_N bias of the design"),
    RUDDER_LIMIT,
];

pub(super) fn build_turning(p: &ParamMap, vessel: &VesselContext) -> Result<Box<dyn Controller>, ParamError> {
    check_keys_of(p, TURNING_PARAMS, &[])?;
    let info = &vessel.info;
    let spec = |n: &str| spec_named(TURNING_PARAMS, n);
    let (channel, delta_max) = rudder_and_limit(p, info)?;
    let [k, t] = steering_nomoto(vessel, p, TURNING_PARAMS)?;
    let model = SteeringModel {
        k,
        t,
        n1: number_of(p, spec("n1_hat"))?,
        n3: number_of(p, spec("n3_hat"))?,
        n0: number_of(p, spec("n0_hat"))?,
    };
    let target = number(p, "heading_deg", spec("heading_deg").range)?.map(|d| d * DEG);
    let rate = match (number(p, "rate_deg_s", spec("rate_deg_s").range)?, target) {
        (Some(r), Some(_)) if r <= 0.0 => {
            return Err(ParamError::new("rate_deg_s", format!("{r}: with heading_deg it is a rate limit, > 0")))
        }
        (Some(r), _) => r * DEG,
        (None, Some(_)) => (k * delta_max / 2.0).abs(),
        (None, None) => return Err(ParamError::new("rate_deg_s", "give rate_deg_s (a steady turn) or heading_deg")),
    };
    let tau = number(p, "time_constant", spec("time_constant").range)?.unwrap_or(t.abs() / 4.0);
    let reference = TurnReference { rate, tau, target, psi_d: 0.0, r_d: 0.0 };
    let method = choice(p, "method", &["lq", "pid", "fl", "adaptive_fl"])?;
    let owned: &[(&str, &[&str])] = &[
        ("rudder_weight", &["lq"]),
        ("q22", &["lq"]),
        ("omega_n", &["pid", "fl", "adaptive_fl"]),
        ("zeta", &["pid", "fl"]),
        ("lambda", &["adaptive_fl"]),
        ("gamma", &["adaptive_fl"]),
        ("sigma", &["adaptive_fl"]),
        ("kp", &["lq", "pid", "fl"]),
        ("ki", &["lq", "pid", "fl"]),
    ];
    for (key, methods) in owned {
        if p.contains_key(*key) && !methods.contains(&method) {
            return Err(ParamError::new(*key, format!("not with method = \"{method}\" (only {})", methods.join(", "))));
        }
    }
    let given = |key: &str| number(p, key, spec(key).range);
    let (w, zeta) = (number_of(p, spec("omega_n"))?, number_of(p, spec("zeta"))?);
    let law = match method {
        "pid" => {
            let g =
                HeadingPidGains::from_nomoto(k, t, w, zeta).map_err(|e| ParamError::new("omega_n", e.to_string()))?;
            TurnLaw::FeedForward {
                kp: given("kp")?.unwrap_or(g.kp),
                kd: given("kd")?.unwrap_or(g.kd),
                ki: given("ki")?.unwrap_or(g.ki),
            }
        }
        "fl" => {
            // (s² + 2ζωs + ω²)(s + ω/10), or the second-order placement without integral
            let ki = given("ki")?.unwrap_or(w * w * w / 10.0);
            let integral = ki > 0.0;
            TurnLaw::Linearising {
                kp: given("kp")?.unwrap_or(if integral { w * w * (1.0 + zeta / 5.0) } else { w * w }),
                kd: given("kd")?.unwrap_or(if integral { w * (2.0 * zeta + 0.1) } else { 2.0 * zeta * w }),
                ki,
            }
        }
        "adaptive_fl" => {
            let lambda = given("lambda")?.unwrap_or(w);
            let kd = given("kd")?.unwrap_or(w * t / k);
            let gamma = match list(p, "gamma")? {
                Some(g) if g.len() == 4 && g.iter().all(|v| v.is_finite() && *v >= 0.0) => [g[0], g[1], g[2], g[3]],
                Some(g) => return Err(ParamError::new("gamma", format!("{g:?}: four adaptation gains >= 0, finite"))),
                None => {
                    let (r, t_a) = (rate.abs(), 10.0 / w);
                    [r / tau, r, r * r * r, 1.0].map(|phi| kd / (t_a * phi * phi))
                }
            };
            TurnLaw::Adaptive { lambda, kd, gamma, sigma: number_of(p, spec("sigma"))? }
        }
        _ => {
            let (kp, kd) = vesselsim_control::lq::nomoto_lq_gains(
                k,
                t,
                number_of(p, spec("rudder_weight"))?,
                number_of(p, spec("q22"))?,
            );
            let kp = given("kp")?.unwrap_or(kp);
            // the integral a decade below the closed loop's natural frequency √(K K_p/T)
            let ki = given("ki")?.unwrap_or((k * kp / t).sqrt() / 10.0 * kp);
            TurnLaw::FeedForward { kp, kd: given("kd")?.unwrap_or(kd), ki }
        }
    };
    if let TurnLaw::Adaptive { gamma, .. } = law {
        if gamma.iter().any(|g| !g.is_finite()) {
            return Err(ParamError::new("gamma", "the default needs a turn rate: give rate_deg_s > 0 or gamma"));
        }
    }
    Ok(Box::new(Turning::new(reference, model, law, delta_max, channel)))
}
