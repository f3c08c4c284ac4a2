//! Lift and drag of a submerged wing or hull (gnc_blocks.md §10, `coeffLiftDrag`, `forceLiftDrag`).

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
    let (cl, cd) = coeff_lift_drag(b, s, cd_0, alpha, 0.0);
    let q = 0.5 * 1026.0 * u_r * u_r * s;
    let (f_drag, f_lift) = (q * cd, q * cl);
    let (sa, ca) = alpha.sin_cos();
    Vector6::new(-ca * f_drag + sa * f_lift, 0.0, -sa * f_drag - ca * f_lift, 0.0, 0.0, 0.0)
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
