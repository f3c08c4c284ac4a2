//! Rudder-roll stabilisation (Fossen 1994 §6.7; control.md §11; Van Amerongen, Van der Klugt
//! & Van Nauta Lemke 1990): one rudder damps the roll at wave frequencies while it steers at
//! low ones. An LQ tracker on the linear sway–roll–yaw model x = [v, p, r, φ, ψ] (control.md
//! §4.3), optionally with the yaw loop fed low-pass filtered v, r, ψ̃ and the roll loop
//! high-pass filtered p, φ (§11's 0.1 and 0.05 rad/s suit its gains; [`closed_loop`] tells
//! whether a choice keeps a design stable).

use crate::error::{ControlError, ControlResult};
use crate::lq::lq_tracker;
use vesselsim_core::angle::{sat, ssa};
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::nalgebra::DMatrix;

/// The LQ tracker gains of the sway–roll–yaw model ẋ = A x + b δ, x = [v, p, r, φ, ψ], with
/// C selecting y = [p, r, φ, ψ], cost ∫((y − y_d)ᵀQ(y − y_d) + R δ²) dt (§4.3, §11): returns G₁,
/// so that δ = G₁x + G₂y_d; for y_d = [0, 0, 0, ψ_d] G₂ = [0, 0, 0, −G₁[4]] (checked), which
/// makes the law δ = G₁[0..4]·[v, p, r, φ] + G₁[4] ssa(ψ − ψ_d).
pub fn rrs_gains(a: &[[f64; 5]; 5], b: &[f64; 5], q: [f64; 4], r: f64) -> ControlResult<[f64; 5]> {
    let am = DMatrix::from_fn(5, 5, |i, j| a[i][j]);
    let bm = DMatrix::from_column_slice(5, 1, b);
    let c = DMatrix::from_fn(4, 5, |i, j| if j == i + 1 { 1.0 } else { 0.0 });
    let qm = DMatrix::from_diagonal(&vesselsim_core::nalgebra::DVector::from_vec(q.to_vec()));
    let (g1, g2) = lq_tracker(&am, &bm, &c, &qm, &DMatrix::from_element(1, 1, r))?;
    let g: [f64; 5] = std::array::from_fn(|j| g1[(0, j)]);
    // a heading set-point alone: G₂ = [0, 0, 0, −G₁ψ] (the tracker of a pure integrator state)
    let scale = g[4].abs().max(f64::MIN_POSITIVE);
    if (0..3).any(|j| g2[(0, j)].abs() > 1e-6 * scale) || (g2[(0, 3)] + g[4]).abs() > 1e-6 * scale {
        return Err(ControlError::param(
            "rrs",
            format!(
                "the tracker's G2 = {:?} is not [0, 0, 0, -G1[psi]]: the model has no pure heading integrator",
                g2.as_slice()
            ),
        ));
    }
    Ok(g)
}

/// The linear closed loop of the model ẋ = A x + b δ (x = [v, p, r, φ, ψ]) under the law of
/// [`Rrs`] with gains G₁ and its filters (ω_lp on v, r, ψ; ω_hp on p, φ; `None`: unfiltered):
/// the 5 + filters state matrix, z_i' = ω (x_i − z_i) for each filter's low-pass state z_i (a
/// high-pass output is x_i − z_i).
pub fn closed_loop(
    a: &[[f64; 5]; 5],
    b: &[f64; 5],
    g: &[f64; 5],
    omega_lp: Option<f64>,
    omega_hp: Option<f64>,
) -> DMatrix<f64> {
    // filters: (state index, ω, high-pass?)
    let mut filters = Vec::new();
    for (i, high) in [(0, false), (1, true), (2, false), (3, true), (4, false)] {
        if let Some(w) = if high { omega_hp } else { omega_lp } {
            filters.push((i, w, high));
        }
    }
    let n = 5 + filters.len();
    let mut m = DMatrix::zeros(n, n);
    for i in 0..5 {
        for j in 0..5 {
            m[(i, j)] = a[i][j];
        }
    }
    // δ = Σ_j g_j (the signal the law sees of x_j): x_j, z_j (low-pass) or x_j − z_j (high-pass)
    let mut law = vec![0.0; n];
    law[..5].copy_from_slice(g);
    for (k, &(i, w, high)) in filters.iter().enumerate() {
        let z = 5 + k;
        if high {
            law[z] = -g[i];
        } else {
            law[i] = 0.0;
            law[z] = g[i];
        }
        m[(z, i)] = w;
        m[(z, z)] = -w;
    }
    for i in 0..5 {
        for (j, l) in law.iter().enumerate() {
            m[(i, j)] += b[i] * l;
        }
    }
    m
}

/// The largest real part of the eigenvalues of `m` (1/s): the loop is stable when it is < 0.
pub fn spectral_abscissa(m: &DMatrix<f64>) -> f64 {
    m.complex_eigenvalues().iter().map(|c| c.re).fold(f64::NEG_INFINITY, f64::max)
}

/// First-order low-pass y' = ω (x − y), stepped exactly with x held: y ← x + (y − x) e^{−ωh}.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
struct LowPass {
    y: f64,
}

impl LowPass {
    fn step(&mut self, x: f64, omega: f64, h: f64) -> f64 {
        self.y = x + (self.y - x) * (-omega * h).exp();
        self.y
    }
}

/// The rudder-roll stabiliser: δ = sat(G_v v_lp + G_r r_lp + G_ψ ψ̃_lp + G_p p_hp + G_φ φ_hp, δ_max)
/// with ψ̃ = ssa(ψ − ψ_d), each low-pass (ω_lp) and high-pass (ω_hp: x − LP_ω_hp(x)) filter the
/// exact first-order recursion of its input sampled at the step (a filter set to `None` passes
/// its signal as it is). With `roll_damping` off the roll
/// gains are zero (course changing without roll damping); on, the course is kept with roll
/// damping (§11's two modes). The filters start at the first measurement, so nothing steps in.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct Rrs {
    /// G₁ = [G_v, G_p, G_r, G_φ, G_ψ] (rad per m/s, rad/s, rad/s, rad, rad).
    pub gains: [f64; 5],
    /// Heading set-point ψ_d (rad).
    pub psi_d: f64,
    /// ω_lp (rad/s) of the yaw loop's filters.
    pub omega_lp: Option<f64>,
    /// ω_hp (rad/s) of the roll loop's filters.
    pub omega_hp: Option<f64>,
    /// Roll damping on (course keeping) or off (course changing).
    pub roll_damping: bool,
    /// Rudder limit (rad).
    pub delta_max: f64,
    /// Rudder command input index.
    pub channel: usize,
    filters: [LowPass; 5],
    started: bool,
    last: [f64; 2],
}

impl Rrs {
    /// A stabiliser with gains G₁ holding ψ_d.
    pub fn new(
        gains: [f64; 5],
        psi_d: f64,
        omega_lp: Option<f64>,
        omega_hp: Option<f64>,
        delta_max: f64,
        channel: usize,
    ) -> Self {
        Rrs {
            gains,
            psi_d,
            omega_lp,
            omega_hp,
            roll_damping: true,
            delta_max,
            channel,
            filters: [LowPass { y: 0.0 }; 5],
            started: false,
            last: [0.0; 2],
        }
    }
}

impl Controller for Rrs {
    vesselsim_core::saved_as!(Rrs);

    fn name(&self) -> &'static str {
        "rrs"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let e = ssa(obs.eta[5] - self.psi_d);
        // [v, r, ψ̃] low-passed; [p, φ] high-passed (their low-pass subtracted)
        let x = [obs.nu[1], obs.nu[5], e, obs.nu[3], obs.eta[3]];
        if !self.started {
            self.started = true;
            for (f, xi) in self.filters.iter_mut().zip(x) {
                f.y = xi;
            }
        }
        let (lp, hp) = (self.omega_lp, self.omega_hp);
        let mut f = |i: usize, w: Option<f64>| w.map_or(0.0, |w| self.filters[i].step(x[i], w, dt));
        let [v, r, psi] = [0, 1, 2].map(|i| if lp.is_some() { f(i, lp) } else { x[i] });
        let [p, phi] = [3, 4].map(|i| x[i] - f(i, hp));
        let g = self.gains;
        let roll = if self.roll_damping { g[1] * p + g[3] * phi } else { 0.0 };
        let delta = sat(g[0] * v + g[2] * r + g[4] * psi + roll, self.delta_max);
        self.last = [e, roll];
        if let Some(o) = u.get_mut(self.channel) {
            *o = delta;
        }
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("rrs.psi_d".into(), self.psi_d));
        out.push(("rrs.error".into(), self.last[0]));
        out.push(("rrs.roll_rudder".into(), self.last[1]));
    }

    fn reference(&self) -> vesselsim_core::metric::Reference {
        vesselsim_core::metric::Reference { heading: Some(self.psi_d), ..Default::default() }
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
