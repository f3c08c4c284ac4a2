//! Zig-zag manoeuvre (Kempf; control.md §12.2): δ/ψ_sw, e.g. 10°/10°.

use vesselsim_core::controller::{Controller, Observation};

/// Zig-zag rudder command, evaluated at the start of each step: side = +1 (starboard) at the
/// start; if side = +1 and ψ − ψ₀ ≥ +ψ_sw then side = −1, else if side = −1 and ψ − ψ₀ ≤ −ψ_sw
/// then side = +1; command = side · δ_zz on input `channel` (positive to starboard).
/// ψ₀ is the heading at the first call. This is the switching rule of the reference data.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ZigZag {
    /// Rudder amplitude δ_zz (rad).
    pub delta: f64,
    /// Switching heading ψ_sw (rad), relative to the initial heading.
    pub psi_switch: f64,
    /// Input index of the rudder command.
    pub channel: usize,
    side: f64,
    psi0: Option<f64>,
}

impl ZigZag {
    /// A δ/ψ_sw zig-zag (rad) on input 0.
    pub fn new(delta: f64, psi_switch: f64) -> Self {
        ZigZag { delta, psi_switch, channel: 0, side: 1.0, psi0: None }
    }
}

impl Controller for ZigZag {
    vesselsim_core::saved_as!(ZigZag);

    fn name(&self) -> &'static str {
        "zigzag"
    }
    fn control(&mut self, _t: f64, _dt: f64, obs: &Observation, u: &mut [f64]) {
        let psi0 = *self.psi0.get_or_insert(obs.eta[5]);
        let psi = obs.eta[5] - psi0;
        if self.side > 0.0 && psi >= self.psi_switch {
            self.side = -1.0;
        } else if self.side < 0.0 && psi <= -self.psi_switch {
            self.side = 1.0;
        }
        if let Some(o) = u.get_mut(self.channel) {
            *o = self.side * self.delta;
        }
    }
    fn recorded(&self, out: &mut Vec<(String, f64)>) {
        out.push(("zigzag.side".into(), self.side));
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}
