//! Angle and saturation helpers (gnc_blocks.md §13): the one home of angle wrapping. Two
//! conventions are specified and each has one definition here: [`ssa`] (MSS, [−π, π), for
//! heading errors and every controller) and [`wrap`] (environment.md §0, (−π, π], for the
//! environment's directions, where "from astern" is +π).

use crate::lanes::Real;

use std::f64::consts::PI;

/// Smallest signed angle: ssa(a) = ((a + π) mod 2π) − π ∈ [−π, π), with the floored modulus.
/// So ssa(π) = −π. Radians.
#[inline]
pub fn ssa(angle: f64) -> f64 {
    let two_pi = 2.0 * PI;
    let a = angle + PI;
    // the common case 0 <= a < 2π, where a / 2π < 1 and its floor is 0: the same bits
    // (a − 0·2π = a) without the division and the floor
    if (0.0..two_pi).contains(&a) {
        return a - PI;
    }
    (a - (a / two_pi).floor() * two_pi) - PI
}

/// An angle in (−π, π] (environment.md §0): directions of waves, wind and currents.
#[inline]
pub fn wrap(a: f64) -> f64 {
    // already inside (the formula below returns it unchanged there, bit for bit)
    if a > -PI && a <= PI {
        return a;
    }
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

/// Symmetric saturation min(max(x, −x_max), x_max) (`x_max` > 0; NaN stays NaN), for one value
/// or per lane (masked selects).
#[inline(always)]
pub fn sat<R: Real>(x: R, x_max: R) -> R {
    let lo = -x_max;
    R::select(x_max.lt(x), x_max, R::select(x.lt(lo), lo, x))
}

/// The inline limiter of the MSS ship models: if |x| ≥ x_max then x := sign(x) x_max
/// (`x_max` > 0), for one value or per lane (a masked select).
#[inline(always)]
pub fn ship_limit<R: Real>(x: R, x_max: R) -> R {
    R::select(x.abs().ge(x_max), x_max.copysign(x), x)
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
    fn wrap_short_cut_is_the_formula_bit_for_bit() {
        let formula = |a: f64| {
            let two_pi = 2.0 * PI;
            let r = a - two_pi * ((a + PI) / two_pi).floor();
            if r <= -PI {
                r + two_pi
            } else {
                r
            }
        };
        let mut rng = crate::rng::vessel_rng(5, 0, 0);
        let mut xs: Vec<f64> = (0..100_000).map(|_| crate::rng::symmetric_unit(&mut rng) * PI).collect();
        for edge in [PI, -PI, 0.0, -0.0, 1e-300, -1e-300] {
            let mut v = edge;
            for _ in 0..50 {
                xs.extend([v, -v]);
                v = f64::from_bits(v.to_bits().wrapping_sub(1));
            }
        }
        for a in xs.into_iter().filter(|a| *a > -PI && *a <= PI) {
            assert_eq!(wrap(a).to_bits(), formula(a).to_bits(), "{a:e}");
        }
    }

    /// The definition with its floored modulus, evaluated in full.
    fn ssa_by_definition(angle: f64) -> f64 {
        let two_pi = 2.0 * PI;
        let a = angle + PI;
        (a - (a / two_pi).floor() * two_pi) - PI
    }

    #[test]
    fn ssa_short_cut_is_the_definition_bit_for_bit() {
        let two_pi = 2.0 * PI;
        // the edges of the short cut: a = angle + π at 0 and 2π and a few ulps either side
        let mut cases = vec![0.0, PI, -PI, two_pi, -two_pi, 3.0 * PI, f64::NAN, f64::INFINITY, f64::NEG_INFINITY];
        for edge in [-PI, PI] {
            for dir in [1i64, -1] {
                let mut x = edge;
                for _ in 0..4 {
                    x = f64::from_bits((x.to_bits() as i64 + dir) as u64);
                    cases.push(x);
                }
            }
        }
        let mut state = 0x9E37_79B9_7F4A_7C15u64;
        for _ in 0..200_000 {
            state ^= state << 13;
            state ^= state >> 7;
            state ^= state << 17;
            cases.push(((state >> 11) as f64 / (1u64 << 53) as f64 - 0.5) * 40.0);
        }
        for a in cases {
            let (fast, full) = (ssa(a), ssa_by_definition(a));
            assert!(fast.to_bits() == full.to_bits() || (fast.is_nan() && full.is_nan()), "{a:e}: {fast:e} {full:e}");
        }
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
