//! Lift and drag of a submerged wing or hull (gnc_blocks.md §10, `coeffLiftDrag`, `forceLiftDrag`).

use crate::lanes::Real;
use nalgebra::Vector6;

/// (C_L, C_D) of a wing of span b (m) and area S (m²) with parasitic drag C_D0 at angle of attack
/// α (rad), blending the linear and the cross-flow lift by σ ∈ [0, 1]; Oswald e = 0.3:
/// AR = b²/S, C_Lα = πAR/(1 + √(1 + (AR/2)²)), C_L = (1 − σ)C_Lα α + 2σ sgn(α) sin²α cos α,
/// C_D = C_D0 + C_L²/(π e AR).
pub fn coeff_lift_drag(b: f64, s: f64, cd_0: f64, alpha: f64, sigma: f64) -> (f64, f64) {
    let e = 0.3;
    let ar = b * b / s;
    let cl_alpha = std::f64::consts::PI * ar / (1.0 + (1.0 + (ar / 2.0) * (ar / 2.0)).sqrt());
    let sgn = if alpha > 0.0 {
        1.0
    } else if alpha < 0.0 {
        -1.0
    } else {
        0.0
    };
    let cl = (1.0 - sigma) * cl_alpha * alpha + sigma * 2.0 * sgn * alpha.sin() * alpha.sin() * alpha.cos();
    let cd = cd_0 + cl * cl / (std::f64::consts::PI * e * ar);
    (cl, cd)
}

/// Lift and drag forces [X 0 Z 0 0 0] (N) at relative speed U_r (m/s), ρ = 1026, σ = 0.
pub fn force_lift_drag(b: f64, s: f64, cd_0: f64, alpha: f64, u_r: f64) -> Vector6<f64> {
    let (cl_alpha, induced) = lift_drag_constants(b, s);
    let [x, z] = force_lift_drag_real(cl_alpha, induced, s, cd_0, alpha, u_r);
    Vector6::new(x, 0.0, z, 0.0, 0.0, 0.0)
}

/// The wing's constants of [`coeff_lift_drag`]: C_Lα = πAR/(1 + √(1 + (AR/2)²)) and the induced-
/// drag denominator π e AR (e = 0.3), AR = b²/S.
pub fn lift_drag_constants(b: f64, s: f64) -> (f64, f64) {
    let e = 0.3;
    let ar = b * b / s;
    let cl_alpha = std::f64::consts::PI * ar / (1.0 + (1.0 + (ar / 2.0) * (ar / 2.0)).sqrt());
    (cl_alpha, std::f64::consts::PI * e * ar)
}

/// [`force_lift_drag`] over [`Real`] from the constants of [`lift_drag_constants`]: [X, Z] (N),
/// C_L = C_Lα α, C_D = C_D0 + C_L²/(π e AR), q = ½ 1026 U_r² S,
/// X = −cos α q C_D + sin α q C_L, Z = −sin α q C_D − cos α q C_L.
#[inline(always)]
pub fn force_lift_drag_real<R: Real>(cl_alpha: R, induced: R, s: R, cd_0: R, alpha: R, u_r: R) -> [R; 2] {
    let cl = cl_alpha * alpha;
    let cd = cd_0 + cl * cl / induced;
    let q = u_r * (0.5 * 1026.0) * u_r * s;
    let (f_drag, f_lift) = (q * cd, q * cl);
    let (sa, ca) = alpha.sin_cos();
    [-ca * f_drag + sa * f_lift, -sa * f_drag - ca * f_lift]
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spot_values() {
        let (cl, cd) = coeff_lift_drag(0.19, 0.2128, 0.1, 0.1, 0.0);
        assert!((cl / 0.026599679423594032 - 1.0).abs() < 1e-12 && (cd / 0.10442533445902466 - 1.0).abs() < 1e-12);
        let (cl, cd) = coeff_lift_drag(0.19, 0.2128, 0.1, 0.3, 0.5);
        assert!((cl / 0.12333114934912642 - 1.0).abs() < 1e-12 && (cd / 0.19513467785415362 - 1.0).abs() < 1e-12);
        let f = force_lift_drag(0.19, 0.2128, 0.1, 0.1, 2.0);
        assert!((f[0] / -44.211564898024989 - 1.0).abs() < 1e-12 && (f[2] / -16.109436637288162 - 1.0).abs() < 1e-12);
    }
}
