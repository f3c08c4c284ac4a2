//! Kinematics: skew-symmetric matrices, Euler-angle and unit-quaternion attitude (Fossen 1994 ch. 2).
//!
//! Frames: NED earth frame {n}, body frame {b} (x forward, y starboard, z down); zyx Euler angles
//! (ψ yaw, then θ pitch, then φ roll). Quaternions are scalar first, q = [η ε₁ ε₂ ε₃].

use crate::error::{CoreError, CoreResult};
use crate::lanes::Real;
use nalgebra::{Matrix3, Matrix4x3, Matrix6, Vector3, Vector4};

/// Tolerance on | |q| − 1 | accepted by [`rquat`].
pub const QUATERNION_UNIT_TOLERANCE: f64 = 1e-6;

/// Skew-symmetric matrix S(a) with S(a) b = a × b and S(a)ᵀ = −S(a) (Fossen 1994 eq. 2.9).
///
/// $$S(a) = \begin{bmatrix}0&-a_3&a_2\\a_3&0&-a_1\\-a_2&a_1&0\end{bmatrix}$$
#[inline]
pub fn skew(a: &Vector3<f64>) -> Matrix3<f64> {
    Matrix3::new(0.0, -a[2], a[1], a[2], 0.0, -a[0], -a[1], a[0], 0.0)
}

/// Inverse of [`skew`]: vex(S) = [S₃₂, S₁₃, S₂₁].
#[inline]
pub fn vex(s: &Matrix3<f64>) -> Vector3<f64> {
    Vector3::new(s[(2, 1)], s[(0, 2)], s[(1, 0)])
}

/// Rotation matrix R(φ, θ, ψ) = R_z(ψ) R_y(θ) R_x(φ) from {b} to {n}: ṗⁿ = R [u v w]ᵀ
/// (Fossen 1994 eq. 2.18). Angles in rad.
#[inline]
pub fn rzyx(phi: f64, theta: f64, psi: f64) -> Matrix3<f64> {
    Matrix3::from_row_slice(&rzyx_rows(phi, theta, psi))
}

/// [`rzyx`] row by row, for one vessel or per lane.
#[inline(always)]
pub fn rzyx_rows<R: Real>(phi: R, theta: R, psi: R) -> [R; 9] {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    let (spsi, cpsi) = psi.sin_cos();
    [
        cpsi * cth,
        -spsi * cphi + cpsi * sth * sphi,
        spsi * sphi + cpsi * cphi * sth,
        spsi * cth,
        cpsi * cphi + sphi * sth * spsi,
        -cpsi * sphi + sth * spsi * cphi,
        -sth,
        cth * sphi,
        cth * cphi,
    ]
}

/// Euler-angle rate transform T(φ, θ): [φ̇ θ̇ ψ̇]ᵀ = T [p q r]ᵀ (Fossen 1994 eq. 2.26).
///
/// Errors with [`CoreError::EulerSingularity`] at the gimbal lock cos θ = 0. In floating point
/// cos(±π/2) is 6e-17, not 0, so the test is |cos θ| ≤ f64::EPSILON (θ within 2e-16 rad of ±90°),
/// which also catches a non-finite θ; the MSS source tests cos θ == 0 only.
pub fn tzyx(phi: f64, theta: f64) -> CoreResult<Matrix3<f64>> {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    if cth.is_nan() || cth.abs() <= f64::EPSILON {
        return Err(CoreError::EulerSingularity { theta });
    }
    Ok(Matrix3::new(1.0, sphi * sth / cth, cphi * sth / cth, 0.0, cphi, -sphi, 0.0, sphi / cth, cphi / cth))
}

/// Euler-angle rates [φ̇ θ̇ ψ̇] = T(φ, θ) [p q r] (Fossen 1994 eq. 2.26) without the singularity
/// check of [`tzyx`], for derivative functions whose models check the domain after each step.
#[inline(always)]
pub fn euler_rates<R: Real>(phi: R, theta: R, p: R, q: R, r: R) -> [R; 3] {
    let (sphi, cphi) = phi.sin_cos();
    let (sth, cth) = theta.sin_cos();
    [p + (sphi * sth / cth) * q + (cphi * sth / cth) * r, cphi * q - sphi * r, (sphi / cth) * q + (cphi / cth) * r]
}

/// The 6×6 kinematic transform J(η) = diag(R(Θ), T(Θ)) with η̇ = J(η) ν (Fossen 1994 eq. 2.40).
/// `eta` = [x y z φ θ ψ] (m, rad).
pub fn eulerang(eta: &[f64; 6]) -> CoreResult<Matrix6<f64>> {
    let r = rzyx(eta[3], eta[4], eta[5]);
    let t = tzyx(eta[3], eta[4])?;
    let mut j = Matrix6::zeros();
    j.fixed_view_mut::<3, 3>(0, 0).copy_from(&r);
    j.fixed_view_mut::<3, 3>(3, 3).copy_from(&t);
    Ok(j)
}

/// System transformation matrix H(r) = [I₃ S(r)ᵀ; 0 I₃] (gnc_blocks.md §5; Fossen 2021 eq. 3.29):
/// a 6×6 matrix about the point r (from the body origin CO) moves to CO as M_CO = H(r)ᵀ M H(r);
/// H(r)⁻¹ = H(−r).
pub fn hmtrx(r: &Vector3<f64>) -> Matrix6<f64> {
    let mut h = Matrix6::identity();
    h.fixed_view_mut::<3, 3>(0, 3).copy_from(&skew(r).transpose());
    h
}

/// Rotation matrix of a unit quaternion, R(q) = I₃ + 2η S(ε) + 2 S(ε)² (Fossen 1994 eq. 2.39).
///
/// Errors with [`CoreError::QuaternionNotUnit`] unless | |q| − 1 | ≤ 1e-6.
pub fn rquat(q: &Vector4<f64>) -> CoreResult<Matrix3<f64>> {
    let norm = q.norm();
    if norm.is_nan() || (norm - 1.0).abs() > QUATERNION_UNIT_TOLERANCE {
        return Err(CoreError::QuaternionNotUnit { norm, tolerance: QUATERNION_UNIT_TOLERANCE });
    }
    let s = skew(&Vector3::new(q[1], q[2], q[3]));
    Ok(Matrix3::identity() + 2.0 * q[0] * s + 2.0 * s * s)
}

/// Quaternion rate transform T(q) (4×3): q̇ = T(q) [p q r]ᵀ (Fossen 1994 eq. 2.44).
/// The derivative is not renormalised; integrators renormalise after each step.
pub fn tquat(q: &Vector4<f64>) -> Matrix4x3<f64> {
    let (eta, e1, e2, e3) = (q[0], q[1], q[2], q[3]);
    0.5 * Matrix4x3::new(-e1, -e2, -e3, eta, -e3, e2, e3, eta, -e1, -e2, e1, eta)
}

/// Unit quaternion from zyx Euler angles (rad), scalar first.
///
/// Like the MSS `euler2q` the result is divided by qᵀq (= 1 up to rounding).
pub fn euler2q(phi: f64, theta: f64, psi: f64) -> Vector4<f64> {
    let (sy, cy) = (psi / 2.0).sin_cos();
    let (sp, cp) = (theta / 2.0).sin_cos();
    let (sr, cr) = (phi / 2.0).sin_cos();
    let q = Vector4::new(
        cy * cp * cr + sy * sp * sr,
        cy * cp * sr - sy * sp * cr,
        sy * cp * sr + cy * sp * cr,
        sy * cp * cr - cy * sp * sr,
    );
    q / q.dot(&q)
}

/// Zyx Euler angles [φ θ ψ] (rad) of a quaternion (normalised first); θ ∈ [−π/2, π/2].
pub fn q2euler(q: &Vector4<f64>) -> CoreResult<Vector3<f64>> {
    let n = q.norm();
    if !(n > 0.0 && n.is_finite()) {
        return Err(CoreError::QuaternionNotUnit { norm: n, tolerance: QUATERNION_UNIT_TOLERANCE });
    }
    let r = rquat(&(q / n))?;
    let phi = r[(2, 1)].atan2(r[(2, 2)]);
    let r31 = r[(2, 0)].clamp(-1.0, 1.0);
    let theta = -r31.asin();
    let psi = r[(1, 0)].atan2(r[(0, 0)]);
    Ok(Vector3::new(phi, theta, psi))
}

/// Yaw angle ψ (rad) straight from a quaternion: atan2(2(ηε₃ + ε₁ε₂), 1 − 2(ε₂² + ε₃²)).
pub fn quat_yaw(q: &Vector4<f64>) -> f64 {
    (2.0 * (q[0] * q[3] + q[1] * q[2])).atan2(1.0 - 2.0 * (q[2] * q[2] + q[3] * q[3]))
}

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn close(a: f64, b: f64) -> bool {
        crate::test_support::close(a, b, 1e-12)
    }

    fn assert_mat3(m: &Matrix3<f64>, rows: [[f64; 3]; 3]) {
        for i in 0..3 {
            for j in 0..3 {
                assert!(close(m[(i, j)], rows[i][j]), "({i},{j}): {} vs {}", m[(i, j)], rows[i][j]);
            }
        }
    }

    #[test]
    fn rzyx_spot_value() {
        // gnc_blocks.md §16
        assert_mat3(
            &rzyx(0.1, -0.2, 0.3),
            [
                [0.93629336358419923, -0.31299182578546797, -0.15934507930797789],
                [0.28962947762551555, 0.94470248599489426, -0.1537919979889642],
                [0.19866933079506122, 0.09784339500725571, 0.97517032720181596],
            ],
        );
    }

    #[test]
    fn tzyx_spot_value_and_singularity() {
        assert_mat3(
            &tzyx(0.1, -0.2).unwrap(),
            [
                [1.0, -0.020237235433430631, -0.20169732967478565],
                [0.0, 0.99500416527802582, -0.099833416646828155],
                [0.0, 0.10186391302795748, 1.0152414007114565],
            ],
        );
        let half_pi = std::f64::consts::FRAC_PI_2;
        for theta in [half_pi, -half_pi, 3.0 * half_pi, f64::NAN] {
            assert!(matches!(tzyx(0.3, theta), Err(CoreError::EulerSingularity { .. })), "{theta}");
        }
        assert!(tzyx(0.3, half_pi - 1e-9).unwrap().iter().all(|v| v.is_finite()));
        let j = eulerang(&[0.0, 0.0, 0.0, 0.0, f64::INFINITY, 0.0]);
        assert!(j.is_err());
    }

    #[test]
    fn quaternion_spot_values() {
        let q = Vector4::new(0.9, 0.1, -0.2, 0.3).normalize();
        let expect = [0.92338051687663858, 0.1025978352085154, -0.2051956704170308, 0.30779350562554614];
        for i in 0..4 {
            assert!(close(q[i], expect[i]));
        }
        assert_mat3(
            &rquat(&q).unwrap(),
            [
                [0.72631578947368436, -0.61052631578947347, -0.31578947368421045],
                [0.52631578947368396, 0.78947368421052644, -0.3157894736842104],
                [0.44210526315789461, 0.063157894736842107, 0.89473684210526316],
            ],
        );
        let t = tquat(&q);
        let rows = [
            [-0.051298917604257699, 0.1025978352085154, -0.15389675281277307],
            [0.46169025843831929, -0.15389675281277307, -0.1025978352085154],
            [0.15389675281277307, 0.46169025843831929, -0.051298917604257699],
            [0.1025978352085154, 0.051298917604257699, 0.46169025843831929],
        ];
        for i in 0..4 {
            for j in 0..3 {
                assert!(close(t[(i, j)], rows[i][j]));
            }
        }
        let e = q2euler(&q).unwrap();
        let expect = [0.070471344578795628, -0.45794442046709438, 0.627070662589018];
        for i in 0..3 {
            assert!(close(e[i], expect[i]), "{} vs {}", e[i], expect[i]);
        }
        let q2 = euler2q(0.1, -0.2, 0.3);
        let expect = [0.98185617286608096, 0.064071347706071161, -0.09115754934299071, 0.1534393020242226];
        for i in 0..4 {
            assert!(close(q2[i], expect[i]));
        }
        assert!(matches!(rquat(&Vector4::new(1.0, 0.1, 0.0, 0.0)), Err(CoreError::QuaternionNotUnit { .. })));
    }

    #[test]
    fn eulerang_is_block_diagonal() {
        let eta = [1.0, 2.0, 3.0, 0.1, -0.2, 0.3];
        let j = eulerang(&eta).unwrap();
        let r = rzyx(0.1, -0.2, 0.3);
        let t = tzyx(0.1, -0.2).unwrap();
        for i in 0..3 {
            for k in 0..3 {
                assert_eq!(j[(i, k)], r[(i, k)]);
                assert_eq!(j[(i + 3, k + 3)], t[(i, k)]);
                assert_eq!(j[(i, k + 3)], 0.0);
                assert_eq!(j[(i + 3, k)], 0.0);
            }
        }
    }

    #[test]
    fn hmtrx_inverse_is_h_of_minus_r() {
        let r = Vector3::new(0.3, -1.2, 2.0);
        let p = hmtrx(&r) * hmtrx(&-r);
        assert!((p - Matrix6::identity()).abs().max() < 1e-15);
        assert_eq!(hmtrx(&r)[(0, 4)], r[2]);
    }

    proptest! {
        #[test]
        fn rotation_is_orthonormal(phi in -3.2f64..3.2, theta in -1.5f64..1.5, psi in -7.0f64..7.0) {
            let r = rzyx(phi, theta, psi);
            let e = (r.transpose() * r - Matrix3::identity()).abs().max();
            prop_assert!(e < 1e-14);
            prop_assert!((r.determinant() - 1.0).abs() < 1e-14);
        }

        #[test]
        fn skew_is_cross_product(a in prop::array::uniform3(-10.0f64..10.0), b in prop::array::uniform3(-10.0f64..10.0)) {
            let a = Vector3::from(a);
            let b = Vector3::from(b);
            let d = skew(&a) * b - a.cross(&b);
            prop_assert!(d.abs().max() < 1e-12);
            prop_assert_eq!(skew(&a).transpose(), -skew(&a));
            prop_assert_eq!(vex(&skew(&a)), a);
        }

        #[test]
        fn quaternion_and_euler_paths_agree(phi in -3.1f64..3.1, theta in -1.5f64..1.5, psi in -3.1f64..3.1) {
            let q = euler2q(phi, theta, psi);
            prop_assert!((q.norm() - 1.0).abs() < 1e-14);
            let rq = rquat(&q).unwrap();
            let re = rzyx(phi, theta, psi);
            prop_assert!((rq - re).abs().max() < 1e-14);
            let e = q2euler(&q).unwrap();
            prop_assert!((e[0] - phi).abs() < 1e-9 && (e[1] - theta).abs() < 1e-9 && (e[2] - psi).abs() < 1e-9);
            prop_assert!((quat_yaw(&q) - psi).abs() < 1e-12);
            // T(q) maps body rates to dq/dt consistent with the Euler rates: d/dt R = R S(w)
            let w = Vector3::new(0.1, -0.05, 0.2);
            let h = 1e-6;
            let qp = q + h * tquat(&q) * w;
            let dr = (rquat(&qp.normalize()).unwrap() - rq) / h;
            prop_assert!((dr - rq * skew(&w)).abs().max() < 1e-5);
        }
    }
}
