//! A piecewise-constant rudder schedule, for pull-out tests and direct spirals (control.md §12.4,
//! §12.6): the rudder command is the value of the last entry whose start time has come.

use crate::error::{ControlError, ControlResult};
use vesselsim_core::controller::{Controller, Observation};

/// Rudder command δ_i (rad, positive to starboard) from t_i on, for entries (t_i, δ_i) sorted by
/// time; before the first entry the command is held. Other inputs are left as they are.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct RudderSchedule {
    /// (start time s, rudder rad), sorted by start time.
    pub entries: Vec<(f64, f64)>,
    /// Input index of the rudder command.
    pub channel: usize,
}

impl RudderSchedule {
    /// The schedule `entries` on input `channel`; errors unless the times are finite and
    /// increasing and the angles finite.
    pub fn new(entries: Vec<(f64, f64)>, channel: usize) -> ControlResult<Self> {
        for (i, &(t, d)) in entries.iter().enumerate() {
            if !t.is_finite() || !d.is_finite() {
                return Err(ControlError::param("schedule", format!("entry {i}: ({t}, {d}) must be finite")));
            }
            if i > 0 && t <= entries[i - 1].0 {
                return Err(ControlError::param(
                    "schedule",
                    format!("entry {i}: start time {t} s is not after {} s", entries[i - 1].0),
                ));
            }
        }
        Ok(RudderSchedule { entries, channel })
    }

    /// The command at time t (s), if an entry has started: a start time counts as reached within
    /// a relative 1e-9, so k·dt grids hit it whatever their rounding.
    pub fn command(&self, t: f64) -> Option<f64> {
        let tol = 1e-9 * t.abs().max(1.0);
        self.entries.iter().rev().find(|(ts, _)| *ts <= t + tol).map(|e| e.1)
    }
}

impl Controller for RudderSchedule {
    vesselsim_core::saved_as!(RudderSchedule);

    fn name(&self) -> &'static str {
        "rudder_schedule"
    }
    fn control(&mut self, t: f64, _dt: f64, _obs: &Observation, u: &mut [f64]) {
        if let (Some(d), Some(o)) = (self.command(t), u.get_mut(self.channel)) {
            *o = d;
        }
    }
    fn boxed_clone(&self) -> Box<dyn Controller> {
        Box::new(self.clone())
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_last_started_entry_commands() {
        let s = RudderSchedule::new(vec![(0.0, 0.2), (600.0, 0.0), (900.0, -0.1)], 0).unwrap();
        assert_eq!(s.command(0.0), Some(0.2));
        assert_eq!(s.command(599.9), Some(0.2));
        // 3000 steps of 0.2 s land at 600.0000000000001 or 599.9999999999999: both are "600"
        assert_eq!(s.command(3000.0 * 0.2), Some(0.0));
        assert_eq!(s.command(600.0 - 1e-10), Some(0.0));
        assert_eq!(s.command(1e6), Some(-0.1));
        let late = RudderSchedule::new(vec![(10.0, 0.1)], 0).unwrap();
        assert_eq!(late.command(5.0), None);
        assert!(RudderSchedule::new(vec![(5.0, 0.1), (5.0, 0.2)], 0).unwrap_err().to_string().contains("not after"));
        assert!(RudderSchedule::new(vec![(5.0, f64::NAN)], 0).is_err());
    }
}
