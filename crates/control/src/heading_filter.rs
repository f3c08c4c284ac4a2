//! Filters in front of a heading controller, so the rudder does not chase first-order wave
//! motion (Fossen 1994 §6.1.1–6.1.2; control.md §9.1–9.2): a dead-band on the heading error, or
//! the notch + low-pass cascade in the time domain.

use vesselsim_core::angle::ssa;
use vesselsim_core::nalgebra::{Matrix3, Matrix4, Vector3};

/// h_f(s) = h_lp(s) h_n(s), h_n = (s² + 2ζω₀s + ω₀²)/(s + ω₀)², h_lp = ω_f/(s + ω_f)
/// (control.md §9.2), in state space — the notch's A = [−2ω₀ −ω₀²; 1 0], B = e₁,
/// C = [2ω₀(ζ − 1) 0], D = 1 feeding the low-pass — discretised exactly (ZOH, the input held
/// over the step). It starts at rest on its first input (a constant passes unchanged).
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct NotchLowPassFilter {
    phi: Matrix3<f64>,
    gamma: Vector3<f64>,
    a: Matrix3<f64>,
    b: Vector3<f64>,
    x: Option<Vector3<f64>>,
}

impl NotchLowPassFilter {
    /// The filter for notch frequency ω₀ (rad/s), notch depth ζ ∈ (0, 1) and low-pass
    /// corner ω_f (rad/s) at step h (s).
    pub fn new(omega0: f64, zeta: f64, omega_f: f64, h: f64) -> Self {
        let c = [2.0 * omega0 * (zeta - 1.0), 0.0];
        // x = [notch x1, notch x2, low-pass]; the low-pass sees C x_n + y
        let a =
            Matrix3::new(-2.0 * omega0, -omega0 * omega0, 0.0, 1.0, 0.0, 0.0, omega_f * c[0], omega_f * c[1], -omega_f);
        let b = Vector3::new(1.0, 0.0, omega_f);
        let mut big = Matrix4::zeros();
        big.fixed_view_mut::<3, 3>(0, 0).copy_from(&(a * h));
        big.fixed_view_mut::<3, 1>(0, 3).copy_from(&(b * h));
        let e = big.exp();
        NotchLowPassFilter {
            phi: e.fixed_view::<3, 3>(0, 0).into(),
            gamma: e.fixed_view::<3, 1>(0, 3).into(),
            a,
            b,
            x: None,
        }
    }

    /// The filtered value of y (held over the step that follows).
    pub fn step(&mut self, y: f64) -> f64 {
        // at rest on the first input: A x + b y = 0
        let x = *self.x.get_or_insert_with(|| -self.a.try_inverse().unwrap_or_else(Matrix3::zeros) * self.b * y);
        self.x = Some(self.phi * x + self.gamma * y);
        x[2]
    }
}

/// What a heading controller sees of the measured heading and yaw rate.
#[derive(Clone, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
#[allow(clippy::large_enum_variant)] // one per controller, built once
pub enum HeadingFilter {
    /// The measurement as it is.
    None,
    /// Dead-band δ (rad) on the heading error (§9.1): e_db = 0 for |e| ≤ δ, e − sgn(e)δ beyond.
    DeadBand(f64),
    /// The notch + low-pass cascade on the (unwrapped) heading and on the yaw rate.
    NotchLowPass {
        /// On the heading.
        heading: NotchLowPassFilter,
        /// On the yaw rate.
        rate: NotchLowPassFilter,
        /// The unwrapped heading's last raw value and the unwrapped sum.
        unwrap: Option<(f64, f64)>,
    },
}

impl HeadingFilter {
    /// (ψ, r) as the controller should see them, for the set-point ψ_d.
    pub fn apply(&mut self, psi: f64, r: f64, psi_d: f64) -> (f64, f64) {
        match self {
            HeadingFilter::None => (psi, r),
            HeadingFilter::DeadBand(d) => {
                let e = ssa(psi - psi_d);
                let e_db = if e.abs() <= *d { 0.0 } else { e - e.signum() * *d };
                (psi_d + e_db, r)
            }
            HeadingFilter::NotchLowPass { heading, rate, unwrap } => {
                let (last, sum) = unwrap.map_or((psi, psi), |(l, s)| (psi, s + ssa(psi - l)));
                *unwrap = Some((last, sum));
                (heading.step(sum), rate.step(r))
            }
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// Driven by sin ωt, the filter's steady amplitude is |h_f(jω)| of control.md §9.2
    /// (ω₀ = 0.8, ζ = 0.1, ω_f = 0.4): 0.984633 at 0.05, 0.0447214 at ω₀, 0.142658 at 2.0
    /// (h = 0.01, the input held over each step and the peak sampled: measured within 5e-5).
    #[test]
    fn the_time_domain_filter_has_the_spec_gain() {
        for (w, gain) in [(0.05, 0.984633), (0.8, 0.0447214), (2.0, 0.142658)] {
            let h = 0.01;
            let mut f = NotchLowPassFilter::new(0.8, 0.1, 0.4, h);
            let periods = 40.0;
            let n = (periods * 2.0 * std::f64::consts::PI / w / h) as usize;
            let mut peak = 0.0f64;
            for k in 0..n {
                let y = f.step((w * k as f64 * h).sin());
                if k > n / 2 {
                    peak = peak.max(y.abs());
                }
            }
            assert!((peak / gain - 1.0).abs() < 1e-4, "omega {w}: {peak} vs {gain}");
        }
        let mut f = NotchLowPassFilter::new(0.8, 0.1, 0.4, 0.1);
        assert_eq!(f.step(3.0), 3.0, "a constant passes");
        assert!((f.step(3.0) - 3.0).abs() < 1e-12);
    }

    #[test]
    fn the_dead_band_removes_small_errors() {
        let mut f = HeadingFilter::DeadBand(0.02);
        assert_eq!(f.apply(1.01, 0.1, 1.0), (1.0, 0.1));
        let (psi, _) = f.apply(1.05, 0.0, 1.0);
        assert!((psi - 1.03).abs() < 1e-12);
        let (psi, _) = f.apply(-3.1, 0.0, 3.1); // across ±π: error 0.0832 rad
        assert!((ssa(psi - 3.1) - (2.0 * std::f64::consts::PI - 6.2 - 0.02)).abs() < 1e-12, "{psi}");
    }

    #[test]
    fn the_notch_follows_the_heading_across_pi() {
        let mut f = HeadingFilter::NotchLowPass {
            heading: NotchLowPassFilter::new(0.8, 0.1, 0.4, 0.1),
            rate: NotchLowPassFilter::new(0.8, 0.1, 0.4, 0.1),
            unwrap: None,
        };
        let mut last = 0.0;
        for k in 0..400 {
            // turning through ψ = π at 0.01 rad/step, wrapped to [−π, π)
            let psi = ssa(3.0 + 0.01 * k as f64);
            last = f.apply(psi, 0.1, 0.0).0;
        }
        // the unwrapped, lagged heading near 3.0 + 3.99 − lag: no jump of 2π
        assert!(last > 5.0 && last < 7.0, "{last}");
    }
}
