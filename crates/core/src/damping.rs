//! Linear damping from time constants and relative damping ratios (gnc_blocks.md §8.1, `Dmtrx`).

use nalgebra::{Matrix6, Vector6};

/// Submerged vehicle: D = diag(M₁₁/T₁, M₂₂/T₂, M₃₃/T₂, 2ζ₄ω₄M₄₄, 2ζ₅ω₅M₅₅, M₆₆/T₆) with
/// ω₄ = √(W(z_g − z_b)/M₄₄), ω₅ = √(W(z_g − z_b)/M₅₅); M = M_RB + M_A, W weight (N), z_g, z_b (m).
pub fn damping_submerged(t: [f64; 3], zeta: [f64; 2], m: &Matrix6<f64>, w: f64, zg: f64, zb: f64) -> Matrix6<f64> {
    let w4 = (w * (zg - zb) / m[(3, 3)]).sqrt();
    let w5 = (w * (zg - zb) / m[(4, 4)]).sqrt();
    Matrix6::from_diagonal(&Vector6::new(
        m[(0, 0)] / t[0],
        m[(1, 1)] / t[1],
        m[(2, 2)] / t[1],
        2.0 * zeta[0] * w4 * m[(3, 3)],
        2.0 * zeta[1] * w5 * m[(4, 4)],
        m[(5, 5)] / t[2],
    ))
}

/// Surface craft: D = diag(M₁₁/T₁, M₂₂/T₂, 2ζ₃ω₃M₃₃, 2ζ₄ω₄M₄₄, 2ζ₅ω₅M₅₅, M₆₆/T₆), ζ₃ = 0.2,
/// ω_i = √(G_ii/M_ii) for i = 3, 4, 5.
pub fn damping_surface(t: [f64; 3], zeta: [f64; 2], m: &Matrix6<f64>, g: &Matrix6<f64>) -> Matrix6<f64> {
    let wi = |i: usize| (g[(i, i)] / m[(i, i)]).sqrt();
    Matrix6::from_diagonal(&Vector6::new(
        m[(0, 0)] / t[0],
        m[(1, 1)] / t[1],
        2.0 * 0.2 * wi(2) * m[(2, 2)],
        2.0 * zeta[0] * wi(3) * m[(3, 3)],
        2.0 * zeta[1] * wi(4) * m[(4, 4)],
        m[(5, 5)] / t[2],
    ))
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::added_mass::imlay61;
    use crate::rigid_body::spheroid;
    use nalgebra::Vector3;

    #[test]
    fn dmtrx_spot_value() {
        let (mrb, _) = spheroid(0.8, 0.1, &Vector3::new(0.1, -0.2, 0.3), &Vector3::new(0.0, 0.0, 0.02));
        let ma = imlay61(0.8, 0.1, 0.3).unwrap();
        let d = damping_submerged([20.0, 20.0, 1.0], [0.3, 0.8], &(mrb + ma), mrb[(0, 0)] * 9.81, 0.02, 0.0);
        let e = [
            1.7676918293385306,
            3.3414667967522576,
            3.3414667967522576,
            0.68319175892171191,
            11.916276918239676,
            8.2170170876154636,
        ];
        for i in 0..6 {
            assert!((d[(i, i)] / e[i] - 1.0).abs() < 1e-12, "[{i}] {} vs {}", d[(i, i)], e[i]);
        }
    }
}
