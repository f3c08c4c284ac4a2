//! Restoring forces: submerged (Euler angles or rotation matrix) and floating (linear springs)
//! (gnc_blocks.md §11), and WGS-84 gravity (§14).

use crate::kinematics::hmtrx;
use crate::lanes::Real;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// g(η) of a submerged body with weight W and buoyancy B (N), CG r_g and CB r_b from CO (m), at
/// pitch θ and roll φ (rad) (Fossen 1994 eq. 2.169). Enters as M ν̇ + … + g(η) = τ.
pub fn gvect(w: f64, b: f64, theta: f64, phi: f64, r_g: &Vector3<f64>, r_b: &Vector3<f64>) -> Vector6<f64> {
    let (sth, cth) = theta.sin_cos();
    let (sphi, cphi) = phi.sin_cos();
    let (xg, yg, zg) = (r_g[0], r_g[1], r_g[2]);
    let (xb, yb, zb) = (r_b[0], r_b[1], r_b[2]);
    Vector6::new(
        (w - b) * sth,
        -(w - b) * cth * sphi,
        -(w - b) * cth * cphi,
        -(yg * w - yb * b) * cth * cphi + (zg * w - zb * b) * cth * sphi,
        (zg * w - zb * b) * sth + (xg * w - xb * b) * cth * cphi,
        -(xg * w - xb * b) * cth * sphi - (yg * w - yb * b) * sth,
    )
}

/// g from the rotation matrix R (third row R₃₁, R₃₂, R₃₃), valid for any attitude (quaternions).
pub fn g_rvect(w: f64, b: f64, r: &Matrix3<f64>, r_g: &Vector3<f64>, r_b: &Vector3<f64>) -> Vector6<f64> {
    Vector6::from(g_rvect_real(
        w,
        b,
        [r[(2, 0)], r[(2, 1)], r[(2, 2)]],
        [r_g[0], r_g[1], r_g[2]],
        [r_b[0], r_b[1], r_b[2]],
    ))
}

/// [`g_rvect`] over [`Real`] from R's third row `r3` = [R₃₁, R₃₂, R₃₃]: weight `w` and buoyancy
/// `b` (N) at the CG `r_g` and the CB `r_b` (m, {b}).
#[inline(always)]
pub fn g_rvect_real<R: Real>(w: R, b: R, r3: [R; 3], r_g: [R; 3], r_b: [R; 3]) -> [R; 6] {
    let [r31, r32, r33] = r3;
    let [xg, yg, zg] = r_g;
    let [xb, yb, zb] = r_b;
    [
        -(w - b) * r31,
        -(w - b) * r32,
        -(w - b) * r33,
        -(yg * w - yb * b) * r33 + (zg * w - zb * b) * r32,
        -(zg * w - zb * b) * r31 + (xg * w - xb * b) * r33,
        -(xg * w - xb * b) * r32 + (yg * w - yb * b) * r31,
    ]
}

/// Linear restoring matrix of a floating vessel (`Gmtrx`): G_CF = diag(0, 0, ρgA_wp, ρg∇GM_T,
/// ρg∇GM_L, 0) at the centre of flotation x_F, moved to CO and then to r_P; ρ = 1025, g = 9.81.
pub fn gmtrx(nabla: f64, a_wp: f64, gm_t: f64, gm_l: f64, x_f: f64, r_p: &Vector3<f64>) -> Matrix6<f64> {
    let (rho, g) = (1025.0, 9.81);
    let g_cf = Matrix6::from_diagonal(&Vector6::new(
        0.0,
        0.0,
        rho * g * a_wp,
        rho * g * nabla * gm_t,
        rho * g * nabla * gm_l,
        0.0,
    ));
    let h = hmtrx(&Vector3::new(x_f, 0.0, 0.0));
    let g_co = h.transpose() * g_cf * h;
    let hp = hmtrx(r_p);
    hp.transpose() * g_co * hp
}

/// WGS-84 gravity (m/s²) at latitude μ (rad): 9.7803253359 (1 + 0.001931850400 sin²μ)/√(1 − 0.006694384442 sin²μ).
pub fn gravity_wgs84(mu: f64) -> f64 {
    let s2 = mu.sin() * mu.sin();
    9.7803253359 * (1.0 + 0.001931850400 * s2) / (1.0 - 0.006694384442 * s2).sqrt()
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::kinematics::rzyx;

    #[test]
    fn spot_values() {
        let rg = Vector3::new(0.1, 0.02, 0.05);
        let rb = Vector3::new(0.0, 0.0, -0.01);
        let g = gvect(1000.0, 1100.0, 0.1, -0.2, &rg, &rb);
        let e = [
            -9.9833416646828148,
            -19.767681165408387,
            97.517032720181604,
            -31.561692054935435,
            103.60687113563812,
            17.771012832471826,
        ];
        for i in 0..6 {
            assert!((g[i] / e[i] - 1.0).abs() < 1e-12, "gvect [{i}]");
        }
        let gr = g_rvect(1000.0, 1100.0, &rzyx(-0.2, 0.1, 0.7), &rg, &rb);
        for i in 0..6 {
            assert!((gr[i] / e[i] - 1.0).abs() < 1e-12, "gRvect [{i}]");
        }
        let gm = gmtrx(100.0, 50.0, 2.0, 40.0, -1.0, &Vector3::zeros());
        assert!((gm[(2, 2)] / 502762.5 - 1.0).abs() < 1e-12 && (gm[(2, 4)] / 502762.5 - 1.0).abs() < 1e-12);
        assert!((gm[(4, 2)] / 502762.5 - 1.0).abs() < 1e-12 && (gm[(3, 3)] / 2011050.0 - 1.0).abs() < 1e-12);
        assert!((gm[(4, 4)] / 40723762.5 - 1.0).abs() < 1e-12);
        let mu = 63.446827 * std::f64::consts::PI / 180.0;
        assert!((gravity_wgs84(mu) / 9.8217848645790813 - 1.0).abs() < 1e-14);
    }
}
