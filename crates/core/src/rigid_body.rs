//! Rigid-body mass and Coriolis–centripetal matrices (gnc_blocks.md §6; Fossen 2021 §3.3).

use crate::kinematics::{hmtrx, skew};
use crate::lanes::Real;
use nalgebra::{Matrix3, Matrix6, Vector3, Vector6};

/// M_RB and C_RB(ν₂) about the body origin CO for mass `m` (kg), inertia `ig` about the CG
/// (kg·m²), CG at `r_g` from CO (m), angular velocity `nu2` = [p q r]:
///
/// $$M_{RB}^{CG} = \mathrm{diag}(mI_3, I_g),\quad C_{RB}^{CG} = \begin{bmatrix} mS(\nu_2) & 0\\ 0 & -S(I_g\nu_2)\end{bmatrix}$$
/// moved to CO with H(r_g) (the linear-velocity-independent parametrisation, so C_RB ν = C_RB ν_r
/// for an irrotational current).
pub fn rigid_body_matrices(
    m: f64,
    ig: &Matrix3<f64>,
    r_g: &Vector3<f64>,
    nu2: &Vector3<f64>,
) -> (Matrix6<f64>, Matrix6<f64>) {
    let mut mrb_cg = Matrix6::zeros();
    mrb_cg.fixed_view_mut::<3, 3>(0, 0).copy_from(&(Matrix3::identity() * m));
    mrb_cg.fixed_view_mut::<3, 3>(3, 3).copy_from(ig);
    let mut crb_cg = Matrix6::zeros();
    crb_cg.fixed_view_mut::<3, 3>(0, 0).copy_from(&(skew(nu2) * m));
    crb_cg.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&(ig * nu2))));
    let h = hmtrx(r_g);
    (h.transpose() * mrb_cg * h, h.transpose() * crb_cg * h)
}

/// C_RB(ν₂) v without forming the matrix (the hot-loop form of [`rigid_body_matrices`]): with
/// H(r_g) v = [v₁ + v₂ × r_g; v₂], C_RB^CG (H v) = [m ν₂ × (v₁ + v₂ × r_g); −(I_g ν₂) × v₂] and
/// Hᵀ w = [w₁; r_g × w₁ + w₂].
#[inline]
pub fn coriolis_rb_times(
    m: f64,
    ig: &Matrix3<f64>,
    r_g: &Vector3<f64>,
    nu2: &Vector3<f64>,
    v: &Vector6<f64>,
) -> Vector6<f64> {
    let ig = crate::lane_form::rows3(ig);
    Vector6::from(coriolis_rb_times_real(m, &ig, [r_g[0], r_g[1], r_g[2]], [nu2[0], nu2[1], nu2[2]], vec6(v)))
}

/// [`coriolis_rb_times`] over [`Real`], `ig` row by row.
#[inline(always)]
pub fn coriolis_rb_times_real<R: Real>(m: R, ig: &[R; 9], r_g: [R; 3], nu2: [R; 3], v: [R; 6]) -> [R; 6] {
    let (v1, v2) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
    let a = cross(v2, r_g);
    let w1 = cross(nu2, [v1[0] + a[0], v1[1] + a[1], v1[2] + a[2]]);
    let w1 = [w1[0] * m, w1[1] * m, w1[2] * m];
    let ign = crate::lane_form::mat3_vec(ig, nu2);
    let w2 = cross(ign, v2);
    let b = cross(r_g, w1);
    [w1[0], w1[1], w1[2], b[0] - w2[0], b[1] - w2[1], b[2] - w2[2]]
}

/// a × b.
#[inline(always)]
pub fn cross<R: Real>(a: [R; 3], b: [R; 3]) -> [R; 3] {
    [a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]]
}

#[inline(always)]
fn vec6(v: &Vector6<f64>) -> [f64; 6] {
    [v[0], v[1], v[2], v[3], v[4], v[5]]
}

/// C(ν) v for C = [`m2c`](M, ν), without forming the matrix: with a₁, a₂ of the symmetrised M,
/// C(ν) v = [−a₁ × v₂; −a₁ × v₁ − a₂ × v₂].
#[inline]
pub fn m2c_times(m: &Matrix6<f64>, nu: &Vector6<f64>, v: &Vector6<f64>) -> Vector6<f64> {
    Vector6::from(m2c_times_real(&crate::lane_form::rows6(m), vec6(nu), vec6(v)))
}

/// [`m2c_times`] over [`Real`], `m` row by row: a = ½(M + Mᵀ) ν.
#[inline(always)]
pub fn m2c_times_real<R: Real>(m: &[R; 36], nu: [R; 6], v: [R; 6]) -> [R; 6] {
    let mv = crate::lane_form::mat6_vec(m, nu);
    let col = |i: usize| {
        m[i] * nu[0] + m[6 + i] * nu[1] + m[12 + i] * nu[2] + m[18 + i] * nu[3] + m[24 + i] * nu[4] + m[30 + i] * nu[5]
    };
    let a: [R; 6] = [
        (mv[0] + col(0)) * 0.5,
        (mv[1] + col(1)) * 0.5,
        (mv[2] + col(2)) * 0.5,
        (mv[3] + col(3)) * 0.5,
        (mv[4] + col(4)) * 0.5,
        (mv[5] + col(5)) * 0.5,
    ];
    let (a1, a2) = ([a[0], a[1], a[2]], [a[3], a[4], a[5]]);
    let (v1, v2) = ([v[0], v[1], v[2]], [v[3], v[4], v[5]]);
    let top = cross(a1, v2);
    let (b1, b2) = (cross(a1, v1), cross(a2, v2));
    [-top[0], -top[1], -top[2], -b1[0] - b2[0], -b1[1] - b2[1], -b1[2] - b2[2]]
}

/// `rbody(m, R44, R55, R66, ν₂, r_g)`: I_g = m diag(R44², R55², R66²) (radii of gyration, m).
pub fn rbody(
    m: f64,
    r44: f64,
    r55: f64,
    r66: f64,
    nu2: &Vector3<f64>,
    r_g: &Vector3<f64>,
) -> (Matrix6<f64>, Matrix6<f64>) {
    let ig = Matrix3::from_diagonal(&Vector3::new(r44 * r44, r55 * r55, r66 * r66)) * m;
    rigid_body_matrices(m, &ig, r_g, nu2)
}

/// Coriolis–centripetal matrix C(ν) of any 6×6 inertia matrix (`m2c`, gnc_blocks.md §6.3): M is
/// first symmetrised; with a₁ = M₁₁ν₁ + M₁₂ν₂, a₂ = M₂₁ν₁ + M₂₂ν₂,
/// C = [0 −S(a₁); −S(a₁) −S(a₂)]. Skew-symmetric, so νᵀ C(ν) ν = 0.
pub fn m2c(m: &Matrix6<f64>, nu: &Vector6<f64>) -> Matrix6<f64> {
    let ms = (m + m.transpose()) * 0.5;
    let a = ms * nu;
    let a1 = Vector3::new(a[0], a[1], a[2]);
    let a2 = Vector3::new(a[3], a[4], a[5]);
    let mut c = Matrix6::zeros();
    c.fixed_view_mut::<3, 3>(0, 3).copy_from(&(-skew(&a1)));
    c.fixed_view_mut::<3, 3>(3, 0).copy_from(&(-skew(&a1)));
    c.fixed_view_mut::<3, 3>(3, 3).copy_from(&(-skew(&a2)));
    c
}

/// 3-DOF `m2c` for ν = [u v r] and a 3×3 M (symmetrised first).
pub fn m2c_3dof(m: &Matrix3<f64>, nu: &Vector3<f64>) -> Matrix3<f64> {
    let ms = (m + m.transpose()) * 0.5;
    let c13 = -(ms[(1, 1)] * nu[1] + ms[(1, 2)] * nu[2]);
    let c23 = ms[(0, 0)] * nu[0];
    Matrix3::new(0.0, 0.0, c13, 0.0, 0.0, c23, -c13, -c23, 0.0)
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn assert_rows(a: &Matrix6<f64>, rows: [[f64; 6]; 6]) {
        for i in 0..6 {
            for j in 0..6 {
                let e = rows[i][j];
                let ok = if e == 0.0 { a[(i, j)].abs() < 1e-15 } else { ((a[(i, j)] - e) / e).abs() < 1e-12 };
                assert!(ok, "[{i},{j}] {:e} vs {e:e}", a[(i, j)]);
            }
        }
    }

    #[test]
    fn matrix_free_coriolis_equals_the_matrix_forms() {
        let ig = Matrix3::new(3.0, 0.2, -0.1, 0.2, 5.0, 0.3, -0.1, 0.3, 7.0);
        let rg = Vector3::new(0.2, -0.05, 0.3);
        let nu2 = Vector3::new(0.1, -0.2, 0.3);
        let ma = Matrix6::from_fn(|i, j| if i == j { 10.0 + i as f64 } else { 0.3 * (i as f64 - j as f64).sin() });
        for v in [Vector6::new(1.0, 0.2, -0.3, 0.05, -0.07, 0.2), Vector6::new(-2.0, 0.5, 0.1, -0.3, 0.2, -0.1)] {
            let (_, crb) = rigid_body_matrices(80.0, &ig, &rg, &nu2);
            let e = crb * v;
            let g = coriolis_rb_times(80.0, &ig, &rg, &nu2, &v);
            let nu = Vector6::new(0.5, -0.1, 0.2, nu2[0], nu2[1], nu2[2]);
            let ea = m2c(&ma, &nu) * v;
            let ga = m2c_times(&ma, &nu, &v);
            for i in 0..6 {
                assert!((g[i] - e[i]).abs() <= 1e-13 * e.norm(), "C_RB v [{i}]: {} vs {}", g[i], e[i]);
                assert!((ga[i] - ea[i]).abs() <= 1e-13 * ea.norm(), "C_A v [{i}]: {} vs {}", ga[i], ea[i]);
            }
        }
    }

    #[test]
    fn rbody_spot_values() {
        let (m, c) = rbody(100.0, 0.5, 1.0, 1.2, &Vector3::new(0.1, -0.2, 0.3), &Vector3::new(0.2, 0.0, -0.1));
        assert_rows(
            &m,
            [
                [100.0, 0.0, 0.0, 0.0, -10.0, 0.0],
                [0.0, 100.0, 0.0, 10.0, 0.0, 20.0],
                [0.0, 0.0, 100.0, 0.0, -20.0, 0.0],
                [0.0, 10.0, 0.0, 26.0, 0.0, 2.0],
                [-10.0, 0.0, -20.0, 0.0, 105.0, 0.0],
                [0.0, 20.0, 0.0, 2.0, 0.0, 148.0],
            ],
        );
        assert_rows(
            &c,
            [
                [0.0, -30.0, -20.0, -3.0, 4.0, -6.0],
                [30.0, 0.0, -10.0, 0.0, -0.99999999999999989, 0.0],
                [20.0, 10.0, 0.0, 1.0, -2.0, 2.0],
                [3.0, 0.0, -1.0, 0.0, 43.099999999999994, 20.0],
                [-4.0, 0.99999999999999989, 2.0, -43.099999999999994, 0.0, 2.7000000000000002],
                [6.0, 0.0, -2.0, -20.0, -2.7000000000000002, 0.0],
            ],
        );
    }

    #[test]
    fn m2c_spot_values() {
        let mut m = Matrix6::from_diagonal(&Vector6::new(10.0, 20.0, 30.0, 1.0, 2.0, 3.0));
        m[(1, 5)] = 1.5;
        m[(5, 1)] = 1.5;
        let c = m2c(&m, &Vector6::new(1.0, 0.2, -0.1, 0.05, -0.02, 0.1));
        assert_rows(
            &c,
            [
                [0.0, 0.0, 0.0, 0.0, -3.0, -4.1500000000000004],
                [0.0, 0.0, 0.0, 3.0, 0.0, 10.0],
                [0.0, 0.0, 0.0, 4.1500000000000004, -10.0, 0.0],
                [0.0, -3.0, -4.1500000000000004, 0.0, 0.60000000000000009, 0.040000000000000001],
                [3.0, 0.0, 10.0, -0.60000000000000009, 0.0, 0.050000000000000003],
                [4.1500000000000004, -10.0, 0.0, -0.040000000000000001, -0.050000000000000003, 0.0],
            ],
        );
        let c3 = m2c_3dof(&Matrix3::new(10.0, 0.0, 0.0, 0.0, 20.0, 1.5, 0.0, 1.2, 30.0), &Vector3::new(1.0, 0.2, 0.1));
        let e = [[0.0, 0.0, -4.1349999999999998], [0.0, 0.0, 10.0], [4.1349999999999998, -10.0, 0.0]];
        for i in 0..3 {
            for j in 0..3 {
                assert!((c3[(i, j)] - e[i][j]).abs() < 1e-14, "[{i},{j}]");
            }
        }
    }

    proptest! {
        #[test]
        fn coriolis_does_no_work(nu in prop::array::uniform6(-3.0f64..3.0), rg in prop::array::uniform3(-1.0f64..1.0)) {
            let nu = Vector6::from(nu);
            let nu2 = Vector3::new(nu[3], nu[4], nu[5]);
            let (mrb, crb) = rbody(50.0, 0.4, 0.6, 0.7, &nu2, &Vector3::from(rg));
            prop_assert!((nu.transpose() * crb * nu)[0].abs() < 1e-9);
            let ca = m2c(&(mrb * 0.7), &nu);
            prop_assert!((nu.transpose() * ca * nu)[0].abs() < 1e-9);
            prop_assert!((ca + ca.transpose()).abs().max() < 1e-12);
        }
    }
}

/// `spheroid(a, b, ν₂, r_g)`: M_RB, C_RB of a prolate spheroid of semi-axes a > b (m) of water
/// density ρ = 1025 (gnc_blocks.md §6.2): m = 4/3 π ρ a b², I_x = 2/5 m b², I_y = I_z = 1/5 m(a² + b²).
pub fn spheroid(a: f64, b: f64, nu2: &Vector3<f64>, r_g: &Vector3<f64>) -> (Matrix6<f64>, Matrix6<f64>) {
    let m = 4.0 / 3.0 * std::f64::consts::PI * 1025.0 * a * b * b;
    let ix = 2.0 / 5.0 * m * b * b;
    let iy = 1.0 / 5.0 * m * (a * a + b * b);
    rigid_body_matrices(m, &Matrix3::from_diagonal(&Vector3::new(ix, iy, iy)), r_g, nu2)
}

#[cfg(test)]
mod spheroid_tests {
    use super::*;

    #[test]
    fn spheroid_spot_value() {
        let (m, _) = spheroid(0.8, 0.1, &Vector3::new(0.1, -0.2, 0.3), &Vector3::new(0.0, 0.0, 0.02));
        let d = [
            34.348079679248407,
            34.348079679248407,
            34.348079679248407,
            0.15113155058869304,
            4.4789895901739936,
            4.4652503583022938,
        ];
        for i in 0..6 {
            assert!((m[(i, i)] / d[i] - 1.0).abs() < 1e-12, "[{i}]");
        }
        assert!((m[(0, 4)] / 0.68696159358496811 - 1.0).abs() < 1e-12);
        assert!((m[(1, 3)] / -0.68696159358496811 - 1.0).abs() < 1e-12);
    }
}
