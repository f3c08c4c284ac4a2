//! Angle and saturation helpers (gnc_blocks.md §13): the one home of angle wrapping. Two
//! conventions are specified and each has one definition here: [`ssa`] (MSS, [−π, π), for
//! heading errors and every controller) and [`wrap`] (environment.md §0, (−π, π], for the
//! environment's directions, where "from astern" is +π).

use std::f64::consts::PI;

/// Smallest signed angle: ssa(a) = ((a + π) mod 2π) − π ∈ [−π, π), with the floored modulus.
/// So ssa(π) = −π. Radians.
#[inline]
pub fn ssa(angle: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let a = angle + PI;
    (a - (a / two_pi).floor() * two_pi) - PI
}

/// An angle in (−π, π] (environment.md §0): directions of waves, wind and currents.
#[inline]
pub fn wrap(a: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let r = a - two_pi * ((a + PI) / two_pi).floor();
    if r <= -PI {
        r + two_pi
    } else {
        r
    }
}

/// Smallest signed angle in degrees, ∈ [−180, 180).
#[inline]
pub fn ssa_deg(angle_deg: f64) -> f64 {
    let a = angle_deg + 180.0;
    (a - (a / 360.0).floor() * 360.0) - 180.0
}

/// Symmetric saturation min(max(x, −x_max), x_max); `x_max` must be > 0.
#[inline]
pub fn sat(x: f64, x_max: f64) -> f64 {
    x.clamp(-x_max, x_max)
}

/// The inline limiter of the MSS ship models: if |x| ≥ x_max then x := sign(x) x_max.
#[inline]
pub fn ship_limit(x: f64, x_max: f64) -> f64 {
    if x.abs() >= x_max {
        x.signum() * x_max
    } else {
        x
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn ssa_spot_values() {
        let got = [ssa(4.0), ssa(-4.0), ssa(PI), ssa(-PI), ssa(3.0 * PI)];
        let expect = [-2.2831853071795862, 2.2831853071795862, -PI, -PI, -PI];
        for (g, e) in got.iter().zip(expect) {
            assert!((g - e).abs() <= 1e-15, "{g} vs {e}");
        }
        assert_eq!(ssa_deg(190.0), -170.0);
        assert_eq!(ssa_deg(-190.0), 170.0);
        assert_eq!(ssa_deg(180.0), -180.0);
        // the environment's convention keeps +π
        assert_eq!(wrap(PI), PI);
        assert_eq!(wrap(-PI), PI);
        assert!((wrap(3.0 * PI / 2.0) + PI / 2.0).abs() < 1e-15 && (wrap(0.5) - 0.5).abs() < 1e-16);
    }

    #[test]
    fn limiters() {
        assert_eq!(sat(2.0, 1.0), 1.0);
        assert_eq!(sat(-2.0, 1.0), -1.0);
        assert_eq!(sat(0.5, 1.0), 0.5);
        assert_eq!(ship_limit(1.0, 1.0), 1.0);
        assert_eq!(ship_limit(-3.0, 1.0), -1.0);
        assert_eq!(ship_limit(0.3, 1.0), 0.3);
    }
}
