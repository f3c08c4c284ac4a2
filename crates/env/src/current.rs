//! Ocean currents (environment.md §7; Fossen 1994 §3.4).

use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::error::{ensure_range, CoreResult};
use vesselsim_core::vessel::Loads;

/// A current constant in NED: speed V_c ≥ 0 (m/s) flowing **towards** direction β_c (rad from
/// north, clockwise), optionally with a vertical component w_c (m/s, positive down).
///
/// $$v^n_c = [V_c\cos\beta_c,\ V_c\sin\beta_c,\ w_c]$$ (environment.md §7.1, F94 eqs. 3.122–3.126).
/// It reaches the vessel through `Loads::current_ned`; models use the relative velocity
/// ν_r = ν − [Rᵀvⁿ_c; 0] for their hydrodynamics (Fossen 1994 eq. 3.11).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ConstantCurrent {
    speed: f64,
    direction: f64,
    vertical: f64,
}

/// Largest current speed accepted (m/s).
pub const MAX_CURRENT_SPEED: f64 = 10.0;

impl ConstantCurrent {
    /// Horizontal current of `speed` m/s towards `direction` rad (from north, clockwise).
    pub fn new(speed: f64, direction: f64) -> CoreResult<Self> {
        Self::new_3d(speed, direction, 0.0)
    }

    /// As [`ConstantCurrent::new`], with vertical speed `vertical` (m/s, positive down).
    pub fn new_3d(speed: f64, direction: f64, vertical: f64) -> CoreResult<Self> {
        ensure_range("current.speed", speed, 0.0, MAX_CURRENT_SPEED)?;
        ensure_range("current.direction", direction, -100.0, 100.0)?;
        ensure_range("current.vertical", vertical, -MAX_CURRENT_SPEED, MAX_CURRENT_SPEED)?;
        Ok(ConstantCurrent { speed, direction, vertical })
    }

    /// Velocity in NED (m/s).
    pub fn velocity_ned(&self) -> [f64; 3] {
        let (s, c) = self.direction.sin_cos();
        [self.speed * c, self.speed * s, self.vertical]
    }

    /// Body-frame components for a surface vessel at heading ψ:
    /// u_c = V_c cos(β_c − ψ), v_c = V_c sin(β_c − ψ) (environment.md §7.1).
    pub fn body_components(&self, psi: f64) -> [f64; 2] {
        let (s, c) = (self.direction - psi).sin_cos();
        [self.speed * c, self.speed * s]
    }
}

impl Disturbance for ConstantCurrent {
    fn name(&self) -> &'static str {
        "current"
    }

    #[inline]
    fn add_loads(&self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6], loads: &mut Loads) {
        let v = self.velocity_ned();
        loads.current_ned[0] += v[0];
        loads.current_ned[1] += v[1];
        loads.current_ned[2] += v[2];
    }

    fn recorded(&self, _t: f64, _eta: &[f64; 6], out: &mut Vec<(String, f64)>) {
        out.push(("current.speed".into(), self.speed));
        out.push(("current.direction".into(), self.direction));
    }

    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(*self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spot_value_2d() {
        // environment.md §8.7: V_c = 0.5, β_c = 20°, ψ = 45°
        let d = std::f64::consts::PI / 180.0;
        let c = ConstantCurrent::new(0.5, 20.0 * d).unwrap();
        let [u, v] = c.body_components(45.0 * d);
        assert!((u - 0.453153893518325).abs() < 1e-14);
        assert!((v - -0.21130913087035).abs() < 1e-14);
    }

    #[test]
    fn loads_add_up() {
        let a = ConstantCurrent::new(1.0, 0.0).unwrap();
        let b = ConstantCurrent::new(1.0, std::f64::consts::FRAC_PI_2).unwrap();
        let mut l = Loads::ZERO;
        a.add_loads(0.0, &[0.0; 6], &[0.0; 6], &mut l);
        b.add_loads(0.0, &[0.0; 6], &[0.0; 6], &mut l);
        assert!((l.current_ned[0] - 1.0).abs() < 1e-15 && (l.current_ned[1] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_values_are_errors() {
        assert!(ConstantCurrent::new(-1.0, 0.0).unwrap_err().to_string().contains("current.speed"));
        assert!(ConstantCurrent::new(f64::NAN, 0.0).is_err());
        assert!(ConstantCurrent::new(11.0, 0.0).is_err());
    }
}
