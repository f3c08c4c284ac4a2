//! Ride control of a surface effect ship through its vent valve (Fossen 1994 §7.1, after
//! Sørensen & Egeland 1995): the waves pump air in and out of the cushion, its pressure swings,
//! and the pressure swing is the heave force that shakes the craft at the heave–cushion
//! ("ride") frequency. Opening the vent when the pressure rises and closing it when it falls
//! lets the cushion breathe and takes out that force.
//!
//! Two laws, both linear state feedback dA_v = −K x limited to the vent's travel:
//! * **passive** (collocated pressure feedback, as Sørensen used): dA_v = k_p μ_u. The vent's
//!   volume flux −K_v dA_v acts on the pressure equation B77 μ̇ = … − C77 μ_u like extra leakage,
//!   C77 → C77 + K_v k_p: the input (vent flux) and the output (pressure) are collocated, and the
//!   feedback only removes energy from the cushion.
//! * **lq**: K from the CARE for (A_c, b_vent) with Q = c_aᵀ c_a/a_tol², R = 1/A_tol², where
//!   c_a x is the heave acceleration the state produces (row η̈3 of A_c): the vent weighed
//!   against the vertical acceleration it removes.

use crate::error::{ControlError, ControlResult};
use crate::lq::care;
use vesselsim_core::controller::{Controller, Observation};
use vesselsim_core::nalgebra::DMatrix;

/// The ride controller (module docs): dA_v = clamp(−K x, limits) on input `vent`.
#[derive(Clone, Debug, serde::Serialize, serde::Deserialize)]
pub struct RideControl {
    gain: Vec<f64>,
    vent: usize,
    limits: [f64; 2],
    pressure: usize,
    p_0: f64,
    command: f64,
    pressure_change: f64,
    last_w: Option<f64>,
    heave_acceleration: f64,
}

impl RideControl {
    /// The passive law dA_v = `k_p` μ_u (m² per unit of μ_u, ≥ 0) on a model with `nx` states,
    /// its vent command at input `vent` and its pressure μ_u at state `pressure` (p_c = p_0 (1 + μ_u)),
    /// dA_v limited to `limits` (m²).
    pub fn passive(
        k_p: f64,
        nx: usize,
        vent: usize,
        pressure: usize,
        p_0: f64,
        limits: [f64; 2],
    ) -> ControlResult<Self> {
        if !(k_p.is_finite() && k_p >= 0.0) {
            return Err(ControlError::param("gain", format!("value {k_p}: must be finite and >= 0")));
        }
        let mut gain = vec![0.0; nx];
        gain[pressure] = -k_p;
        Self::with_gain(gain, vent, pressure, p_0, limits)
    }

    /// The LQ law for ẋ = A x + B u (A `nx`×`nx` and B `nx`×m row-major), the heave
    /// acceleration c_a x (`c_a`, length nx), weights `a_tol` (m/s²) and `vent_tol` (m²).
    #[allow(clippy::too_many_arguments)]
    pub fn lq(
        a: &[f64],
        b: &[f64],
        nx: usize,
        vent: usize,
        pressure: usize,
        p_0: f64,
        c_a: &[f64],
        (a_tol, vent_tol): (f64, f64),
        limits: [f64; 2],
    ) -> ControlResult<Self> {
        let m = b.len() / nx;
        if a.len() != nx * nx || b.len() != nx * m || c_a.len() != nx || vent >= m {
            return Err(ControlError::param("ses_ride", "shapes: A nx x nx, B nx x m, c_a nx, vent < m"));
        }
        if !(a_tol > 0.0 && a_tol.is_finite() && vent_tol > 0.0 && vent_tol.is_finite()) {
            return Err(ControlError::param("acceleration_tolerance", "tolerances must be positive and finite"));
        }
        let am = DMatrix::from_row_slice(nx, nx, a);
        let bv = DMatrix::from_fn(nx, 1, |i, _| b[i * m + vent]);
        let ca = DMatrix::from_row_slice(1, nx, c_a);
        let q = ca.transpose() * &ca / (a_tol * a_tol);
        let r = DMatrix::from_element(1, 1, 1.0 / (vent_tol * vent_tol));
        let lqr = care(&am, &bv, &q, &r)?;
        Self::with_gain(lqr.k.row(0).iter().copied().collect(), vent, pressure, p_0, limits)
    }

    fn with_gain(gain: Vec<f64>, vent: usize, pressure: usize, p_0: f64, limits: [f64; 2]) -> ControlResult<Self> {
        if !(limits[0] <= 0.0 && limits[1] >= 0.0 && limits.iter().all(|v| v.is_finite())) {
            return Err(ControlError::param(
                "vent_area",
                format!("vent travel {limits:?}: must contain 0 and be finite"),
            ));
        }
        Ok(RideControl {
            gain,
            vent,
            limits,
            pressure,
            p_0,
            command: 0.0,
            pressure_change: 0.0,
            last_w: None,
            heave_acceleration: 0.0,
        })
    }

    /// K of dA_v = −K x.
    pub fn gain(&self) -> &[f64] {
        &self.gain
    }
}

impl Controller for RideControl {
    vesselsim_core::saved_as!(RideControl);

    fn name(&self) -> &'static str {
        "ses_ride"
    }

    fn control(&mut self, _t: f64, dt: f64, obs: &Observation, u: &mut [f64]) {
        let v: f64 = -self.gain.iter().zip(obs.state).map(|(k, x)| k * x).sum::<f64>();
        self.command = v.clamp(self.limits[0], self.limits[1]);
        u[self.vent] = self.command;
        self.pressure_change = self.p_0 * obs.state[self.pressure];
        // the heave acceleration (up) from the heave velocity over the last step, as an
        // accelerometer's reading would be logged
        let w_up = -obs.nu[2];
        if let Some(prev) = self.last_w {
            self.heave_acceleration = (w_up - prev) / dt;
        }
        self.last_w = Some(w_up);
    }

    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("vent_area_change".into(), self.command));
        out.push(("cushion_pressure_change_pa".into(), self.pressure_change));
        out.push(("heave_acceleration".into(), self.heave_acceleration));
    }

    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
