//! Numerical linearisation and straight-line stability of a model (control.md §12.10):
//! Jacobians by central differences, the surge equilibrium, the sway–yaw block, its eigenvalues
//! and the Nomoto constants of r/δ, and Bech's reverse spiral as steady turns (§12.5). Over any
//! fleet ([`AnyFleet`], vessel 0's model), with the rudder and shaft taken from the model's typed
//! roles ([`VesselInfo`]).

use crate::error::{ControlError, ControlResult};
use vesselsim_core::fleet::AnyFleet;
use vesselsim_core::nalgebra::DMatrix;
use vesselsim_core::vessel::VesselInfo;

fn param(key: &str, message: impl Into<String>) -> ControlError {
    ControlError::param(key, message)
}

/// Commands that hold the actuators of state `x`: the model's nominal commands, with the shaft
/// command at the shaft state's speed (so an initial shaft speed is held) and the rudder
/// midships.
pub fn held_commands(info: &VesselInfo, x: &[f64]) -> Vec<f64> {
    let mut u = info.nominal_input.clone();
    if let Some(s) = info.shaft {
        if let Some(k) = s.state {
            u[s.command] = x[k];
        }
    }
    if let Some(r) = info.rudder {
        u[r.command] = 0.0;
    }
    u
}

/// The rudder command of a model.
pub fn rudder_channel(info: &VesselInfo) -> ControlResult<usize> {
    info.rudder.map(|a| a.command).ok_or_else(|| {
        let names: Vec<&str> = info.inputs.iter().map(|s| s.name).collect();
        param("vessel", format!("'{}' has no rudder command among its inputs {}", info.name, names.join(", ")))
    })
}

/// A surface ship set up for steady-state analysis: its surge, sway, yaw and rudder indices and
/// its nominal state.
struct Ship<'a> {
    info: VesselInfo,
    fleet: &'a dyn AnyFleet,
    iu: usize,
    iv: usize,
    ir: usize,
    rudder_in: usize,
    rudder_state: Option<usize>,
    x: Vec<f64>,
}

impl<'a> Ship<'a> {
    fn new(fleet: &'a dyn AnyFleet) -> ControlResult<Self> {
        let info = fleet.info();
        let idx = |name: &str| info.states.iter().position(|s| s.name == name);
        let (Some(iu), Some(iv), Some(ir)) = (idx("u"), idx("v"), idx("r")) else {
            return Err(param("vessel", format!("'{}' has no surge, sway and yaw states (u, v, r)", info.name)));
        };
        let rudder_in = rudder_channel(&info)?;
        let rudder_state = info.rudder.and_then(|r| r.state);
        let x = info.nominal_state.clone();
        Ok(Ship { info, fleet, iu, iv, ir, rudder_in, rudder_state, x })
    }
}

/// Jacobians A = ∂f/∂x and B = ∂f/∂u at (x0, u0) by central differences with steps
/// h_j = ε max(1, |z_j|), ε = 1e-6 (§12.10).
pub fn jacobians(fleet: &dyn AnyFleet, x0: &[f64], u0: &[f64]) -> ControlResult<(DMatrix<f64>, DMatrix<f64>)> {
    let (nx, nu) = (x0.len(), u0.len());
    let eps = 1e-6;
    let mut fp = vec![0.0; nx];
    let mut fm = vec![0.0; nx];
    let mut a = DMatrix::zeros(nx, nx);
    let mut b = DMatrix::zeros(nx, nu);
    let mut x = x0.to_vec();
    for j in 0..nx {
        let h = eps * x0[j].abs().max(1.0);
        x[j] = x0[j] + h;
        fleet.derivative_of(0, 0.0, &x, u0, &mut fp)?;
        x[j] = x0[j] - h;
        fleet.derivative_of(0, 0.0, &x, u0, &mut fm)?;
        x[j] = x0[j];
        for i in 0..nx {
            a[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    let mut u = u0.to_vec();
    for j in 0..nu {
        let h = eps * u0[j].abs().max(1.0);
        u[j] = u0[j] + h;
        fleet.derivative_of(0, 0.0, x0, &u, &mut fp)?;
        u[j] = u0[j] - h;
        fleet.derivative_of(0, 0.0, x0, &u, &mut fm)?;
        u[j] = u0[j];
        for i in 0..nx {
            b[(i, j)] = (fp[i] - fm[i]) / (2.0 * h);
        }
    }
    if a.iter().chain(b.iter()).any(|v| !v.is_finite()) {
        return Err(param("x0", "the derivative is not finite near this point"));
    }
    Ok((a, b))
}

/// The linear sway–yaw model about straight running, and what it says (§12.10).
#[derive(Clone, Debug, PartialEq, serde::Serialize)]
pub struct SwayYaw {
    /// Surge speed of the linearisation point (m/s).
    pub u0: f64,
    /// A = ∂(v̇, ṙ)/∂(v, r), row-major [[a11, a12], [a21, a22]].
    pub a: [[f64; 2]; 2],
    /// b = ∂(v̇, ṙ)/∂δ per rad of (actual) rudder, positive to starboard.
    pub b: [f64; 2],
    /// Eigenvalues of A as (re, im) (1/s).
    pub eigenvalues: [(f64, f64); 2],
    /// Straight-line (dynamically) stable: both eigenvalues in the open left half plane.
    pub stable: bool,
    /// Nomoto gain K = b0/a0 of r/δ = (b1 s + b0)/(s² + a1 s + a0) (1/s).
    pub k: f64,
    /// T1 = −1/λ1 (s), for real eigenvalues (negative for an unstable ship).
    pub t1: Option<f64>,
    /// T2 = −1/λ2 (s).
    pub t2: Option<f64>,
    /// T3 = b1/b0 (s).
    pub t3: f64,
}

/// Linearise the model of `fleet` (vessel 0) about straight running with the rudder midships:
/// from its nominal state with v = r = 0 and the other commands holding the nominal actuators,
/// the surge speed solved to equilibrium (u̇ = 0) unless `u0` (m/s) is given (a model without
/// propulsion, like the Mariner, is linearised at its nominal speed).
pub fn sway_yaw(fleet: &dyn AnyFleet, u0: Option<f64>) -> ControlResult<SwayYaw> {
    let Ship { info, fleet, iu, iv, ir, rudder_in, rudder_state, mut x } = Ship::new(fleet)?;
    x[iv] = 0.0;
    x[ir] = 0.0;
    if let Some(k) = rudder_state {
        x[k] = 0.0;
    }
    let u = held_commands(&info, &x);
    let has_propulsion = info.shaft.is_some();
    x[iu] = match u0 {
        Some(v) if v > 0.0 && v.is_finite() => v,
        Some(v) => return Err(param("u0", format!("value {v}: must be > 0"))),
        None if has_propulsion => surge_equilibrium(fleet, &x, &u, iu)?,
        None => x[iu],
    };
    let (a_full, b_full) = jacobians(fleet, &x, &u)?;
    let a = [[a_full[(iv, iv)], a_full[(iv, ir)]], [a_full[(ir, iv)], a_full[(ir, ir)]]];
    let b = match rudder_state {
        Some(k) => [a_full[(iv, k)], a_full[(ir, k)]],
        None => [b_full[(iv, rudder_in)], b_full[(ir, rudder_in)]],
    };
    let tr = a[0][0] + a[1][1];
    let det = a[0][0] * a[1][1] - a[0][1] * a[1][0];
    let disc = tr * tr / 4.0 - det;
    let eigenvalues = if disc >= 0.0 {
        let s = disc.sqrt();
        [(tr / 2.0 + s, 0.0), (tr / 2.0 - s, 0.0)]
    } else {
        let s = (-disc).sqrt();
        [(tr / 2.0, s), (tr / 2.0, -s)]
    };
    // r/δ = [0 1](sI − A)⁻¹ b = (b_r s + a21 b_v − a11 b_r)/(s² − tr s + det)
    let (b1, b0, a0) = (b[1], a[1][0] * b[0] - a[0][0] * b[1], det);
    let real = disc >= 0.0;
    // T1 belongs to the slow eigenvalue (nearest zero), T2 to the fast one
    let (slow, fast) = if eigenvalues[0].0.abs() < eigenvalues[1].0.abs() {
        (eigenvalues[0].0, eigenvalues[1].0)
    } else {
        (eigenvalues[1].0, eigenvalues[0].0)
    };
    Ok(SwayYaw {
        u0: x[iu],
        a,
        b,
        eigenvalues,
        stable: eigenvalues.iter().all(|e| e.0 < 0.0),
        k: b0 / a0,
        t1: real.then(|| -1.0 / slow),
        t2: real.then(|| -1.0 / fast),
        t3: b1 / b0,
    })
}

/// The surge speed with u̇ = 0 at the other states of `x` and commands `u` (m/s): the secant
/// method from the nominal speed.
fn surge_equilibrium(fleet: &dyn AnyFleet, x: &[f64], u: &[f64], iu: usize) -> ControlResult<f64> {
    let mut d = vec![0.0; x.len()];
    let mut z = x.to_vec();
    let mut f = |s: f64, z: &mut Vec<f64>| -> ControlResult<f64> {
        z[iu] = s;
        fleet.derivative_of(0, 0.0, z, u, &mut d)?;
        Ok(d[iu])
    };
    let (mut s0, mut s1) = (x[iu], x[iu] * 1.01 + 0.01);
    let (mut f0, mut f1) = (f(s0, &mut z)?, f(s1, &mut z)?);
    for _ in 0..100 {
        if f1 == f0 {
            break;
        }
        let s2 = s1 - f1 * (s1 - s0) / (f1 - f0);
        (s0, f0) = (s1, f1);
        s1 = s2;
        f1 = f(s1, &mut z)?;
        if (s1 - s0).abs() <= 1e-13 * s1.abs().max(1.0) {
            return Ok(s1);
        }
    }
    Err(param("u0", "no surge equilibrium found from the nominal speed; give u0"))
}

/// One steady turn of Bech's reverse spiral: the rudder (and speeds) that hold yaw rate r.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize)]
pub struct SteadyTurn {
    /// Yaw rate r (deg/s).
    pub r_deg_s: f64,
    /// Rudder angle δ (deg, positive to starboard) that holds it.
    pub rudder_deg: f64,
    /// Surge speed u (m/s).
    pub u: f64,
    /// Sway speed v (m/s).
    pub v: f64,
}

/// Bech's reverse spiral (§12.5) of the model of `fleet` (vessel 0) computed as steady states:
/// for every yaw rate (deg/s) of `rates_deg_s`, in order, solve u̇ = v̇ = ṙ = 0 for (u, v, δ) by
/// Newton's method with central-difference Jacobians, continuing from the previous solution. The
/// rudder state (if any) equals its command, the other commands hold the nominal actuators.
pub fn reverse_spiral(fleet: &dyn AnyFleet, rates_deg_s: &[f64]) -> ControlResult<Vec<SteadyTurn>> {
    let Ship { info, fleet, iu, iv, ir, rudder_in, rudder_state, mut x } = Ship::new(fleet)?;
    let mut u = held_commands(&info, &x);
    let limit = info.inputs[rudder_in].limits.map(|l| l[1]).unwrap_or(f64::INFINITY);
    let deg = std::f64::consts::PI / 180.0;
    let mut d = vec![0.0; x.len()];
    // residual (u̇, v̇, ṙ) at unknowns z = (u, v, δ) and yaw rate r
    let mut residual = |z: [f64; 3], r: f64, x: &mut Vec<f64>, u: &mut Vec<f64>| -> ControlResult<[f64; 3]> {
        x[iu] = z[0];
        x[iv] = z[1];
        x[ir] = r;
        if let Some(k) = rudder_state {
            x[k] = z[2];
        }
        u[rudder_in] = z[2];
        fleet.derivative_of(0, 0.0, x, u, &mut d)?;
        Ok([d[iu], d[iv], d[ir]])
    };
    let u_nominal = x[iu];
    // Newton from z at yaw rate rd (deg/s)
    let mut newton = |z: &mut [f64; 3], rd: f64| -> ControlResult<()> {
        let r = rd * deg;
        for _ in 0..50 {
            let g = residual(*z, r, &mut x, &mut u)?;
            let mut jac = [[0.0; 3]; 3];
            for j in 0..3 {
                let h = 1e-6 * z[j].abs().max(if j == 0 { 1.0 } else { 1e-3 });
                let (mut zp, mut zm) = (*z, *z);
                zp[j] += h;
                zm[j] -= h;
                let (gp, gm) = (residual(zp, r, &mut x, &mut u)?, residual(zm, r, &mut x, &mut u)?);
                for i in 0..3 {
                    jac[i][j] = (gp[i] - gm[i]) / (2.0 * h);
                }
            }
            let step =
                solve3(jac, g).ok_or_else(|| param("rates_deg_s", format!("singular Jacobian at r = {rd} deg/s")))?;
            for k in 0..3 {
                z[k] -= step[k];
            }
            if z.iter().any(|v| !v.is_finite()) {
                break;
            }
            if step.iter().zip(z.iter()).all(|(s, v)| s.abs() <= 1e-12 * v.abs().max(1e-6)) {
                return Ok(());
            }
        }
        Err(param("rates_deg_s", format!("no steady turn found at r = {rd} deg/s")))
    };
    // natural-parameter continuation in r, in substeps of at most 0.005 deg/s, from straight
    // running (r = 0) to the first rate and from each rate to the next
    let mut z = [u_nominal, 0.0, 0.0];
    let mut at = 0.0;
    newton(&mut z, at)?;
    let mut out = Vec::with_capacity(rates_deg_s.len());
    for &rd in rates_deg_s {
        if !rd.is_finite() {
            return Err(param("rates_deg_s", format!("value {rd}: must be finite")));
        }
        let n = ((rd - at).abs() / 0.005).ceil().max(1.0) as usize;
        for k in 1..=n {
            newton(&mut z, at + (rd - at) * k as f64 / n as f64)?;
        }
        at = rd;
        if z[2].abs() > limit * (1.0 + 1e-9) {
            return Err(param(
                "rates_deg_s",
                format!("r = {rd} deg/s needs {:.3} deg of rudder, beyond the limit {:.3}", z[2] / deg, limit / deg),
            ));
        }
        out.push(SteadyTurn { r_deg_s: rd, rudder_deg: z[2] / deg, u: z[0], v: z[1] });
    }
    Ok(out)
}

/// The fold points of a reverse spiral: the local extremes of δ(r) along the sequence (an
/// unstable ship has two; their rudder band is the direct spiral's hysteresis loop).
pub fn folds(turns: &[SteadyTurn]) -> Vec<SteadyTurn> {
    turns
        .windows(3)
        .filter(|w| {
            let (a, b, c) = (w[0].rudder_deg, w[1].rudder_deg, w[2].rudder_deg);
            (b > a && b > c) || (b < a && b < c)
        })
        .map(|w| w[1])
        .collect()
}

/// Solve the 3×3 system J s = g by Gaussian elimination with partial pivoting.
fn solve3(mut j: [[f64; 3]; 3], mut g: [f64; 3]) -> Option<[f64; 3]> {
    for c in 0..3 {
        let p = (c..3).max_by(|&a, &b| j[a][c].abs().total_cmp(&j[b][c].abs()))?;
        if j[p][c] == 0.0 || !j[p][c].is_finite() {
            return None;
        }
        j.swap(c, p);
        g.swap(c, p);
        for rr in c + 1..3 {
            let f = j[rr][c] / j[c][c];
            let pivot = j[c];
            for (a, p) in j[rr].iter_mut().zip(pivot).skip(c) {
                *a -= f * p;
            }
            g[rr] -= f * g[c];
        }
    }
    let mut s = [0.0; 3];
    for c in (0..3).rev() {
        s[c] = (g[c] - (c + 1..3).map(|k| j[c][k] * s[k]).sum::<f64>()) / j[c][c];
    }
    Some(s)
}
