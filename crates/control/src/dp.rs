//! Dynamic positioning (control.md §2.2, §10): the nonlinear MIMO PID of MSS / Python Vehicle
//! Simulator with a set-point filter, allocation to thrusters by the generalised inverse (with
//! the §3.4 saturation strategies), and the thrusters' first-order shaft dynamics with
//! saturation, for a 3-DOF craft whose input is τ = [X, Y, N]; optionally fed from the passive
//! observer (§9.5) instead of the measured pose, and with wind feed-forward (§10).

use crate::allocation::{shaft_speed, Allocator, Saturation};
use crate::error::{ControlError, ControlResult};
use crate::observers::PassiveDpObserver;
use vesselsim_core::angle::ssa;
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::nalgebra::{DMatrix, DVector, Vector3};
use vesselsim_core::vessel::Thruster;

/// PID gains (diagonals, surge/sway/yaw).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DpGains {
    /// K_p.
    pub kp: Vector3<f64>,
    /// K_d.
    pub kd: Vector3<f64>,
    /// K_i.
    pub ki: Vector3<f64>,
}

impl DpGains {
    /// Pole placement (§2.2): K_p = M_diag Ω², K_d = 2 M_diag Z Ω − D_diag (the PVS variant; pass
    /// zero damping for the MSS form), K_i = K_p Ω/10, from the diagonals of M and D, the natural
    /// frequencies Ω (rad/s) and the relative damping Z.
    pub fn pole_placement(m_diag: Vector3<f64>, d_diag: Vector3<f64>, omega: Vector3<f64>, zeta: Vector3<f64>) -> Self {
        let kp = m_diag.component_mul(&omega).component_mul(&omega);
        let kd = (m_diag.component_mul(&zeta).component_mul(&omega) * 2.0) - d_diag;
        DpGains { kp, kd, ki: kp.component_mul(&omega) / 10.0 }
    }
}

/// The DP controller (§10): η̃ = η − η_d (yaw by ssa), τ = −Rᵀ(ψ)(K_p η̃ + K_i z) − K_d ν − τ̂_w,
/// allocated as u = B†τ in the |n|n domain — limited to |u_i| ≤ n_max,i² by a §3.4 strategy if
/// one is set, else left to the shafts' own limit — and n_c = sgn(u)√|u|; the thrusters follow
/// ṅ = (n_c − n)/T_n with |n| ≤ n_max and deliver τ = B(|n|n) to the craft. Each step (Euler, h):
/// the output comes from (η_k, ν_k, z_k, η_d,k, n_k), then z, η_d (η̇_d = (η_ref − η_d)/T_f) and n
/// are propagated.
///
/// With the passive observer ([`DpController::with_observer`]) η and ν are its low-frequency
/// estimates η̂, ν̂ (the wave-frequency motion filtered out of the measured pose), and the
/// observer takes one RK4 step per step with the measured [x, y, ψ] and the delivered τ. With wind
/// feed-forward ([`DpController::with_wind_feedforward`]) τ̂_w = [X, Y, N] of
/// [`Observation::wind`]; without it τ̂_w = 0 and the integral takes up the mean wind.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct DpController {
    /// Gains.
    pub gains: DpGains,
    /// Set-point η_ref = [x, y, ψ] (m, m, rad).
    pub eta_ref: Vector3<f64>,
    /// Set-point filter time constants T_f (s).
    pub t_f: Vector3<f64>,
    /// Shaft time constant T_n (s).
    pub t_n: f64,
    /// Shaft limits n_max (the allocation's unit, e.g. rpm).
    pub n_max: DVector<f64>,
    allocator: Allocator,
    eta_d: Option<Vector3<f64>>,
    z: Vector3<f64>,
    n: DVector<f64>,
    n_c: DVector<f64>,
    last_tau: Vector3<f64>,
    saturation: Option<Saturation>,
    observer: Option<PassiveDpObserver>,
    observer_started: bool,
    wind_feedforward: bool,
    last_wind: Vector3<f64>,
    on_thrusters: Option<OnThrusters>,
}

/// The craft's own thrusters as the output ([`DpController::on_thrusters`]): the extended thrust
/// vector (§3.3) — one force per fixed thruster, (f_x, f_y) per azimuth — in N, W = I.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct OnThrusters {
    units: Vec<Thruster>,
    /// Per thruster its first column in the extended vector (an azimuth has two).
    column: Vec<usize>,
    /// Commanded n (rpm) and α (rad) per thruster (α of a fixed thruster: its direction).
    n: Vec<f64>,
    alpha: Vec<f64>,
}

impl OnThrusters {
    /// T of the extended thrust vector: [cos β, sin β, l_x sin β − l_y cos β] per fixed
    /// thruster, [1, 0, −l_y] and [0, 1, l_x] per azimuth.
    fn configuration(units: &[Thruster]) -> (DMatrix<f64>, Vec<usize>) {
        let mut cols: Vec<[f64; 3]> = Vec::new();
        let mut column = Vec::new();
        for t in units {
            column.push(cols.len());
            let [lx, ly] = t.position;
            match t.azimuth {
                Some(_) => {
                    cols.push([1.0, 0.0, -ly]);
                    cols.push([0.0, 1.0, lx]);
                }
                None => {
                    let (s, c) = t.direction.sin_cos();
                    cols.push([c, s, lx * s - ly * c]);
                }
            }
        }
        (DMatrix::from_fn(3, cols.len(), |i, j| cols[j][i]), column)
    }

    /// Each thruster's force (f_x, f_y) in {b} (N) from the extended solution `f`.
    fn forces(&self, f: &DVector<f64>) -> Vec<[f64; 2]> {
        self.units
            .iter()
            .zip(&self.column)
            .map(|(t, &j)| match t.azimuth {
                Some(_) => [f[j], f[j + 1]],
                None => {
                    let (s, c) = t.direction.sin_cos();
                    [f[j] * c, f[j] * s]
                }
            })
            .collect()
    }

    /// Commands n (and α) for the forces `f` (N, in {b}), each thruster's thrust within
    /// k n_max² by `strategy` (clip each, or scale all by one factor; `None`: unlimited). An
    /// azimuth takes α = atan2(f_y, f_x) with n ≥ 0, or α − π with n ≤ 0, whichever is nearer
    /// its last angle, so the pod never swings round for a reversed force.
    fn command(&mut self, mut f: Vec<[f64; 2]>, strategy: Option<Saturation>) {
        let magnitude = |v: &[f64; 2]| v[0].hypot(v[1]);
        let limit = |t: &Thruster| t.k * t.n_max * t.n_max;
        match strategy {
            Some(Saturation::Scale) => {
                let c = self.units.iter().zip(&f).map(|(t, v)| (limit(t) / magnitude(v)).min(1.0)).fold(1.0, f64::min);
                for v in f.iter_mut() {
                    *v = [v[0] * c, v[1] * c];
                }
            }
            Some(_) => {
                for (t, v) in self.units.iter().zip(f.iter_mut()) {
                    let c = (limit(t) / magnitude(v)).min(1.0);
                    *v = [v[0] * c, v[1] * c];
                }
            }
            None => {}
        }
        for (i, (t, v)) in self.units.iter().zip(&f).enumerate() {
            let thrust = magnitude(v);
            let n = (thrust / t.k).sqrt();
            match t.azimuth {
                Some(_) => {
                    if thrust == 0.0 {
                        self.n[i] = 0.0;
                        continue;
                    }
                    let a = v[1].atan2(v[0]);
                    let reversed = ssa(a - std::f64::consts::PI);
                    let last = self.alpha[i];
                    if ssa(a - last).abs() <= ssa(reversed - last).abs() {
                        (self.n[i], self.alpha[i]) = (n, a);
                    } else {
                        (self.n[i], self.alpha[i]) = (-n, reversed);
                    }
                }
                None => {
                    let (s, c) = t.direction.sin_cos();
                    self.n[i] = n.copysign(v[0] * c + v[1] * s);
                }
            }
        }
    }

    /// τ = [X, Y, N] (N, N·m) the commanded thrusters deliver: Σ k |n| n (cos α, sin α) at (l_x, l_y).
    fn delivered(&self) -> Vector3<f64> {
        let mut tau = Vector3::zeros();
        for (i, t) in self.units.iter().enumerate() {
            let thrust = t.k * self.n[i].abs() * self.n[i];
            let (s, c) = self.alpha[i].sin_cos();
            let [lx, ly] = t.position;
            tau += Vector3::new(c, s, lx * s - ly * c) * thrust;
        }
        tau
    }
}

impl DpController {
    /// The controller for thrusters B (3 × r, τ = B |n|n) with limits `n_max`, shaft time
    /// constant `t_n` (s), set-point filter `t_f` (s) and set-point `eta_ref`. The set-point
    /// filter starts from the craft's pose at the first step.
    pub fn new(
        gains: DpGains,
        b: DMatrix<f64>,
        n_max: DVector<f64>,
        t_n: f64,
        t_f: Vector3<f64>,
        eta_ref: Vector3<f64>,
    ) -> ControlResult<Self> {
        if b.nrows() != 3 || n_max.len() != b.ncols() {
            return Err(ControlError::param(
                "b",
                format!("B is {}x{} with {} limits: need 3 x r and r limits", b.nrows(), b.ncols(), n_max.len()),
            ));
        }
        if !(t_n > 0.0 && t_n.is_finite()) || t_f.iter().any(|t| !(*t > 0.0 && t.is_finite())) {
            return Err(ControlError::param("t_n", format!("t_n = {t_n}, t_f = {t_f:?}: must be > 0")));
        }
        if n_max.iter().any(|m| !(*m > 0.0 && m.is_finite())) {
            return Err(ControlError::param("n_max", "n_max: every limit must be > 0"));
        }
        let r = b.ncols();
        Ok(DpController {
            gains,
            eta_ref,
            t_f,
            t_n,
            n_max,
            allocator: Allocator::new(b, None)?,
            eta_d: None,
            z: Vector3::zeros(),
            n: DVector::zeros(r),
            last_tau: Vector3::zeros(),
            n_c: DVector::zeros(r),
            saturation: None,
            observer: None,
            observer_started: false,
            wind_feedforward: false,
            last_wind: Vector3::zeros(),
            on_thrusters: None,
        })
    }

    /// The controller for a craft whose inputs command its own thrusters (`units`: speeds and
    /// azimuth angles, [`vesselsim_core::vessel::Thrusters`]): the same PID, allocated in the
    /// extended thrust vector (forces, W = I, §3.3), each thruster's thrust limited to k n_max²
    /// (clip; [`DpController::with_saturation`] `Scale` keeps the force's direction), and
    /// written to the model's inputs — no shaft dynamics here, the model has its thrusters.
    /// `n_max` and `shaft_speeds` are the thrusters' ratings and commanded speeds.
    pub fn on_thrusters(
        gains: DpGains,
        units: Vec<Thruster>,
        t_f: Vector3<f64>,
        eta_ref: Vector3<f64>,
    ) -> ControlResult<Self> {
        if units.is_empty() {
            return Err(ControlError::param("thrusters", "no thrusters"));
        }
        if let Some(t) = units.iter().find(|t| !(t.k > 0.0 && t.k.is_finite() && t.n_max > 0.0 && t.n_max.is_finite()))
        {
            return Err(ControlError::param(
                "thrusters",
                format!("thruster on input {}: k = {}, n_max = {}: need > 0", t.speed, t.k, t.n_max),
            ));
        }
        let (b, column) = OnThrusters::configuration(&units);
        let n_max = DVector::from_iterator(units.len(), units.iter().map(|t| t.n_max));
        let mut c = DpController::new(gains, b.clone(), DVector::from_element(b.ncols(), 1.0), 1.0, t_f, eta_ref)?;
        c.n_max = n_max;
        c.n = DVector::zeros(units.len());
        c.n_c = DVector::zeros(units.len());
        c.saturation = Some(Saturation::Clip);
        let alpha = units.iter().map(|t| t.direction).collect();
        c.on_thrusters = Some(OnThrusters { n: vec![0.0; units.len()], alpha, column, units });
        Ok(c)
    }

    /// Limit the allocation to |u_i| ≤ n_max,i² (u = |n|n) by `strategy` (§3.4: clip, scale
    /// keeping the force's direction, or redistribute to the free thrusters) before the shaft
    /// commands; default none (the shafts' limit alone, as in §10).
    pub fn with_saturation(mut self, strategy: Saturation) -> Self {
        self.saturation = Some(strategy);
        self
    }

    /// No limit on the allocation (the shafts' own alone, or none on a model's thrusters).
    pub fn clear_saturation(&mut self) {
        self.saturation = None;
    }

    /// Feed the PID from `observer` (§9.5): its η̂ and ν̂ replace the measured pose and velocity;
    /// it starts at the first step with η̂ = the measured pose and every other state zero.
    pub fn with_observer(mut self, observer: PassiveDpObserver) -> Self {
        self.observer = Some(observer);
        self
    }

    /// Subtract the estimated wind loads [X, Y, N] of [`Observation::wind`] from τ.
    pub fn with_wind_feedforward(mut self) -> Self {
        self.wind_feedforward = true;
        self
    }

    /// The observer in the loop, if any.
    pub fn observer(&self) -> Option<&PassiveDpObserver> {
        self.observer.as_ref()
    }

    /// The allocation weighted by W = diag(`weights`) (one per thruster, > 0; default W = I):
    /// |n|n = W⁻¹Bᵀ(BW⁻¹Bᵀ)⁻¹τ_c minimises Σ w_j (|n_j|n_j)² (control.md §3.3), so a heavily
    /// weighted thruster is spared.
    pub fn with_weights(mut self, weights: DVector<f64>) -> ControlResult<Self> {
        let weights = match &self.on_thrusters {
            // an azimuth's weight on both its columns
            Some(th) if weights.len() == th.units.len() => DVector::from_iterator(
                self.allocator.b.ncols(),
                th.units
                    .iter()
                    .zip(weights.iter())
                    .flat_map(|(t, w)| std::iter::repeat_n(*w, 1 + t.azimuth.is_some() as usize)),
            ),
            _ => weights,
        };
        self.allocator = Allocator::new(self.allocator.b.clone(), Some(weights))?;
        Ok(self)
    }

    /// The allocator (B and W).
    pub fn allocator(&self) -> &Allocator {
        &self.allocator
    }

    /// Actual shaft speeds n.
    pub fn shaft_speeds(&self) -> &DVector<f64> {
        &self.n
    }

    /// The integrator and the set-point filter over one step (Euler).
    fn propagate(&mut self, dt: f64, e: Vector3<f64>, eta_d: Vector3<f64>) {
        self.z += e * dt;
        let mut next = eta_d;
        for i in 0..3 {
            let err = if i == 2 { ssa(self.eta_ref[2] - eta_d[2]) } else { self.eta_ref[i] - eta_d[i] };
            next[i] += dt * err / self.t_f[i];
        }
        self.eta_d = Some(next);
    }
}

impl Controller for DpController {
    vesselsim_core::saved_as!(DpController);

    fn name(&self) -> &'static str {
        "dp"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let y = [obs.eta[0], obs.eta[1], obs.eta[5]];
        let (eta, nu) = match &mut self.observer {
            Some(o) => {
                if !self.observer_started {
                    o.state = [0.0; 15];
                    o.state[6..9].copy_from_slice(&y);
                    self.observer_started = true;
                }
                let (e, n) = o.estimate();
                (Vector3::from(e), Vector3::from(n))
            }
            None => (Vector3::from(y), Vector3::new(obs.nu[0], obs.nu[1], obs.nu[5])),
        };
        let eta_d = *self.eta_d.get_or_insert(eta);
        let e = Vector3::new(eta[0] - eta_d[0], eta[1] - eta_d[1], ssa(eta[2] - eta_d[2]));
        let (s, c) = eta[2].sin_cos();
        // Rᵀ(ψ) w for the horizontal components
        let rt = |w: Vector3<f64>| Vector3::new(c * w[0] + s * w[1], -s * w[0] + c * w[1], w[2]);
        let g = self.gains;
        let mut tau_c = -rt(g.kp.component_mul(&e) + g.ki.component_mul(&self.z)) - g.kd.component_mul(&nu);
        if self.wind_feedforward {
            self.last_wind = obs.wind.map_or(Vector3::zeros(), |w| Vector3::new(w[0], w[1], w[5]));
            tau_c -= self.last_wind;
        }
        let tau_c = DVector::from_column_slice(tau_c.as_slice());
        if let Some(th) = &mut self.on_thrusters {
            // u holds the model's last commands: the azimuths continue from them
            for (i, t) in th.units.iter().enumerate() {
                if let Some(a) = t.azimuth {
                    th.alpha[i] = u[a];
                }
            }
            let f = th.forces(&self.allocator.allocate(&tau_c));
            th.command(f, self.saturation);
            for (i, t) in th.units.iter().enumerate() {
                u[t.speed] = th.n[i];
                if let Some(a) = t.azimuth {
                    u[a] = th.alpha[i];
                }
                self.n[i] = th.n[i];
                self.n_c[i] = th.n[i];
            }
            let tau = th.delivered();
            self.last_tau = tau;
            if let Some(o) = &mut self.observer {
                o.step(dt, y, [tau[0], tau[1], tau[2]]);
            }
            self.propagate(dt, e, eta_d);
            return;
        }
        let cmd = match self.saturation {
            Some(strategy) => {
                let u_max = self.n_max.map(|n| n * n);
                self.allocator.allocate_limited(&tau_c, &u_max, strategy).0
            }
            None => self.allocator.allocate(&tau_c),
        };
        // the thrusters deliver B |n|n from their present speeds
        let nn = self.n.map(|n| n.abs() * n);
        let tau = &self.allocator.b * nn;
        for (o, v) in u.iter_mut().zip(tau.iter()) {
            *o = *v;
        }
        self.last_tau = Vector3::new(tau[0], tau[1], tau[2]);
        if let Some(o) = &mut self.observer {
            o.step(dt, y, [tau[0], tau[1], tau[2]]);
        }
        // propagate: shafts (Euler, then the limit), integrator, set-point filter
        for i in 0..self.n.len() {
            let nc = shaft_speed(cmd[i]);
            self.n_c[i] = nc;
            self.n[i] = (self.n[i] + dt * (nc - self.n[i]) / self.t_n).clamp(-self.n_max[i], self.n_max[i]);
        }
        self.propagate(dt, e, eta_d);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        for (i, n) in self.n.iter().enumerate() {
            out.push((format!("dp.n{}", i + 1), *n));
        }
        for (i, n) in self.n_c.iter().enumerate() {
            out.push((format!("dp.n_c{}", i + 1), *n));
        }
        if let Some(th) = &self.on_thrusters {
            for (i, t) in th.units.iter().enumerate() {
                if t.azimuth.is_some() {
                    out.push((format!("dp.alpha{}", i + 1), th.alpha[i]));
                }
            }
        }
        // the filtered set-point: NaN until the first control step sets it (a log's schema
        // holds a fixed set of values)
        let d = self.eta_d.unwrap_or(Vector3::new(f64::NAN, f64::NAN, f64::NAN));
        out.push(("dp.x_d".into(), d[0]));
        out.push(("dp.y_d".into(), d[1]));
        out.push(("dp.psi_d".into(), d[2]));
        if let Some(o) = &self.observer {
            let s = &o.state;
            for (name, v) in ["x_hat", "y_hat", "psi_hat", "bias_x", "bias_y", "bias_n", "u_hat", "v_hat", "r_hat"]
                .iter()
                .zip(s[6..15].iter())
            {
                out.push((format!("dp.{name}"), *v));
            }
        }
        if self.wind_feedforward {
            out.push(("dp.wind_x".into(), self.last_wind[0]));
            out.push(("dp.wind_y".into(), self.last_wind[1]));
            out.push(("dp.wind_n".into(), self.last_wind[2]));
        }
    }

    fn uses_wind(&self) -> bool {
        self.wind_feedforward
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference {
            heading: Some(self.eta_ref[2]),
            position: Some([self.eta_ref[0], self.eta_ref[1]]),
            cross_track: None,
        }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use vesselsim_core::test_support::quoted as q;

    fn qs(v: f64, e: f64, sig: i32) {
        let unit = 10f64.powi(e.abs().log10().floor() as i32 - (sig - 1));
        assert!((v - e).abs() <= 0.5 * unit * (1.0 + 1e-9), "{v} vs {e}");
    }

    #[test]
    fn supply_vessel_gains() {
        // §2.2 (MSS form, ω_n = 0.1, ζ = 1) and §10 (PVS form, Ω = (0.3, 0.3, 0.1), Z = I)
        let m = Vector3::new(6.7644e6, 1.13412e7, 4.45238e9);
        let g = DpGains::pole_placement(m, Vector3::zeros(), Vector3::repeat(0.1), Vector3::repeat(1.0));
        for (v, e) in g.kp.iter().zip([67644.0, 113412.0, 4.45238e7]) {
            qs(*v, e, 6);
        }
        for (v, e) in g.kd.iter().zip([1.35288e6, 2.26824e6, 8.90476e8]) {
            qs(*v, e, 6);
        }
        for (v, e) in g.ki.iter().zip([676.44, 1134.12, 445238.0]) {
            qs(*v, e, 6);
        }
        // the exact A.3 matrices, from the library's supply vessel
        let supply = vesselsim_core::vessels::Supply::new();
        let (m, d) = (supply.mass_matrix().diagonal(), supply.damping_matrix().diagonal());
        let p = DpGains::pole_placement(m, d, Vector3::new(0.3, 0.3, 0.1), Vector3::repeat(1.0));
        for (v, e) in p.kp.iter().zip([608796.0, 1.02071e6, 4.45238e7]) {
            qs(*v, e, 6);
        }
        for (v, e) in p.kd.iter().zip([3.98157e6, 6.55004e6, 5.05468e8]) {
            qs(*v, e, 6);
        }
        for (v, e) in p.ki.iter().zip([18263.9, 30621.2, 445238.0]) {
            qs(*v, e, 6);
        }
    }

    /// §2.2: the supply vessel under the MSS-form PID (ω_n = 0.1, ζ = 1), linearised at ψ = 0
    /// with states [z, η, ν]: ż = η, η̇ = ν, M ν̇ = −D ν − K_p η − K_i z − K_d ν. Every
    /// eigenvalue has a negative real part, at the spec's figures.
    #[test]
    fn the_supply_vessels_closed_loop_eigenvalues() {
        use vesselsim_core::nalgebra::{Matrix3, SMatrix};
        let supply = vesselsim_core::vessels::Supply::new();
        let (m, d) = (supply.mass_matrix(), supply.damping_matrix());
        let g = DpGains::pole_placement(m.diagonal(), Vector3::zeros(), Vector3::repeat(0.1), Vector3::repeat(1.0));
        let minv = m.try_inverse().unwrap();
        let mut a = SMatrix::<f64, 9, 9>::zeros();
        a.fixed_view_mut::<3, 3>(0, 3).copy_from(&Matrix3::identity());
        a.fixed_view_mut::<3, 3>(3, 6).copy_from(&Matrix3::identity());
        a.fixed_view_mut::<3, 3>(6, 0).copy_from(&(-minv * Matrix3::from_diagonal(&g.ki)));
        a.fixed_view_mut::<3, 3>(6, 3).copy_from(&(-minv * Matrix3::from_diagonal(&g.kp)));
        a.fixed_view_mut::<3, 3>(6, 6).copy_from(&(-minv * (d + Matrix3::from_diagonal(&g.kd))));
        let mut eig: Vec<(f64, f64)> = a.complex_eigenvalues().iter().map(|e| (e.re, e.im.abs())).collect();
        eig.sort_by(|x, y| x.0.total_cmp(&y.0).then(x.1.total_cmp(&y.1)));
        let expected = [
            (-0.264758, 0.0),
            (-0.158872, 0.0),
            (-0.148645, 0.0),
            (-0.0490264, 0.0),
            (-0.0424139, 0.0),
            (-0.0193794, 0.0053479),
            (-0.0193794, 0.0053479),
            (-0.014194, 0.0),
            (-0.0137221, 0.0),
        ];
        for ((re, im), (er, ei)) in eig.iter().zip(expected) {
            qs(*re, er, 6);
            if ei == 0.0 {
                assert!(im.abs() < 1e-12, "{eig:?}");
            } else {
                qs(*im, ei, 5);
            }
        }
    }

    /// §3.3's extended thrust vector: a tunnel at l_x = 30 m and a free azimuth at (−30, 0) for
    /// τ = [10⁵, 5·10⁴, 0] N: f_t = f_y = 2.5·10⁴ N, the azimuth's f = 103078 N at α =
    /// 14.0362° (exact); from a last angle of 180° the pod keeps its angle and reverses instead.
    #[test]
    fn extended_thrust_allocation_of_an_azimuth() {
        let t =
            |speed, azimuth, direction, position| Thruster { speed, azimuth, direction, position, k: 2.0, n_max: 1e6 };
        let units = vec![t(0, None, std::f64::consts::FRAC_PI_2, [30.0, 0.0]), t(1, Some(2), 0.0, [-30.0, 0.0])];
        let gains = DpGains { kp: Vector3::zeros(), kd: Vector3::zeros(), ki: Vector3::zeros() };
        let c = DpController::on_thrusters(gains, units, Vector3::repeat(1.0), Vector3::zeros()).unwrap();
        let mut th = c.on_thrusters.clone().unwrap();
        let tau = DVector::from_vec(vec![1e5, 5e4, 0.0]);
        let f = th.forces(&c.allocator.allocate(&tau));
        assert!((f[0][1] - 2.5e4).abs() < 1e-8 && f[0][0].abs() < 1e-9, "{f:?}");
        th.command(f.clone(), None);
        q(th.n[1] * th.n[1] * 2.0, "103078");
        q(th.alpha[1] / (std::f64::consts::PI / 180.0), "14.0362");
        assert!((th.n[0] - (2.5e4f64 / 2.0).sqrt()).abs() < 1e-9);
        let delivered = th.delivered();
        assert!((delivered - Vector3::new(1e5, 5e4, 0.0)).norm() < 1e-6, "{delivered}");
        th.alpha[1] = std::f64::consts::PI;
        th.command(f, None);
        assert!(
            th.n[1] < 0.0 && (th.alpha[1] - (14.0362 - 180.0) * std::f64::consts::PI / 180.0).abs() < 1e-5,
            "{:?}",
            th.alpha
        );
        assert!((th.delivered() - delivered).norm() < 1e-6);
    }

    #[test]
    fn the_kinematic_transform_points_back_to_the_set_point() {
        // §2.2: heading east, 10 m north of the set-point, K_p = I: τ = [0, 10, 0] (a starboard force)
        let gains = DpGains { kp: Vector3::repeat(1.0), kd: Vector3::zeros(), ki: Vector3::zeros() };
        let b = DMatrix::identity(3, 3);
        let mut c = DpController::new(
            gains,
            b,
            DVector::from_element(3, 1e9),
            1.0,
            Vector3::repeat(1.0),
            Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2),
        )
        .unwrap();
        // η̃ = η − η_d = [10, 0, 0]: same heading as the set-point
        c.eta_d = Some(Vector3::new(0.0, 0.0, std::f64::consts::FRAC_PI_2));
        let eta = [10.0, 0.0, 0.0, 0.0, 0.0, std::f64::consts::FRAC_PI_2];
        let obs = Observation { t: 0.0, eta: &eta, nu: &[0.0; 6], state: &[0.0; 6], wind: None };
        let mut u = [0.0; 3];
        // with h = T_n the Euler shaft reaches its command in one step: the second step delivers it
        c.control(0.0, 1.0, &obs, &mut u);
        c.control(1.0, 1.0, &obs, &mut u);
        assert!(u[0].abs() < 1e-9 && (u[1] - 10.0).abs() < 1e-9 && u[2].abs() < 1e-9, "{u:?}");
    }
}
