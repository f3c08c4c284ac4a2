//! Ocean-current building blocks (gnc_blocks.md §12; Fossen 1994 §3.4), for one vessel or per lane.

use crate::lanes::Real;

/// Body-frame current [u_c, v_c] (m/s) of a surface vessel at heading ψ (rad) for a current
/// `current_ned` = [north, east, down] (m/s): u_c = V_c cos(β_c − ψ), v_c = V_c sin(β_c − ψ),
/// written with the NED components and (sin ψ, cos ψ) as given.
#[inline(always)]
pub fn surface_current_body<R: Real>(spsi: R, cpsi: R, current_ned: &[R; 3]) -> [R; 2] {
    let [cn, ce, _] = *current_ned;
    [cpsi * cn + spsi * ce, -spsi * cn + cpsi * ce]
}

/// Rate of change in {b} of a current constant in {n}, for a surface vessel with yaw rate r:
/// u̇_c = r v_c, v̇_c = −r u_c (environment.md §7.1). Added to the relative accelerations
/// ν̇_r to give ν̇ = ν̇_r + ν̇_c.
#[inline(always)]
pub fn surface_current_rate<R: Real>(r: R, current_body: [R; 2]) -> [R; 2] {
    [r * current_body[1], -r * current_body[0]]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn body_components_spot_value() {
        // environment.md §8.7: V_c = 0.5, β_c = 20°, ψ = 45°
        let d = std::f64::consts::PI / 180.0;
        let (s, c) = (20.0 * d).sin_cos();
        let ned = [0.5 * c, 0.5 * s, 0.0];
        let (sp, cp) = (45.0 * d).sin_cos();
        let [u, v] = surface_current_body(sp, cp, &ned);
        assert!((u - 0.453153893518325).abs() < 1e-14 && (v - -0.21130913087035).abs() < 1e-14);
        let [du, dv] = surface_current_rate(0.1, [u, v]);
        assert_eq!((du, dv), (0.1 * v, -0.1 * u));
    }
}
