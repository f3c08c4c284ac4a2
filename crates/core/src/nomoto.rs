//! Nomoto steering constants from a linear sway–yaw model (Davidson & Schiff 1946; Nomoto et al.
//! 1957; spec `nomoto.md` §4.1–4.2).

use nalgebra::{Matrix2, Vector2};

/// Nomoto constants of r/δ(s) = K(1 + T3 s)/((1 + T1 s)(1 + T2 s)) and
/// v/δ(s) = K_v(1 + T_v s)/((1 + T1 s)(1 + T2 s)). Units follow the inputs (prime or SI).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct NomotoConstants {
    /// Yaw-rate gain K.
    pub k: f64,
    /// T1·T2.
    pub t1_t2: f64,
    /// T1 + T2.
    pub t1_plus_t2: f64,
    /// Zero time constant T3.
    pub t3: f64,
    /// Sway gain K_v.
    pub kv: f64,
    /// Sway zero T_v.
    pub tv: f64,
}

impl NomotoConstants {
    /// (T1, T2) with T1 the larger root, or None when the poles are complex (oscillatory yaw).
    pub fn time_constants(&self) -> Option<(f64, f64)> {
        let disc = self.t1_plus_t2 * self.t1_plus_t2 - 4.0 * self.t1_t2;
        if disc < 0.0 {
            return None;
        }
        let s = disc.sqrt();
        Some(((self.t1_plus_t2 + s) / 2.0, (self.t1_plus_t2 - s) / 2.0))
    }

    /// First-order time constant T = T1 + T2 − T3.
    pub fn t(&self) -> f64 {
        self.t1_plus_t2 - self.t3
    }

    /// Dimensional constants from prime ones at speed U (m/s) and length L (m):
    /// K = K'U/L, T_i = T_i' L/U, K_v = K_v' U.
    pub fn dimensional(&self, u: f64, l: f64) -> NomotoConstants {
        let tl = l / u;
        NomotoConstants {
            k: self.k / tl,
            t1_t2: self.t1_t2 * tl * tl,
            t1_plus_t2: self.t1_plus_t2 * tl,
            t3: self.t3 * tl,
            kv: self.kv * u,
            tv: self.tv * tl,
        }
    }
}

/// Nomoto constants of M ν̇ + N ν = b δ, ν = [v r], by Cramer's rule (spec §4.2):
/// T1T2 = det M/det N, T1 + T2 = a₁/det N, K = (n₁₁b₂ − n₂₁b₁)/det N,
/// T3 = (m₁₁b₂ − m₂₁b₁)/(n₁₁b₂ − n₂₁b₁).
pub fn nomoto_constants(m: &Matrix2<f64>, n: &Matrix2<f64>, b: &Vector2<f64>) -> NomotoConstants {
    let det_m = m[(0, 0)] * m[(1, 1)] - m[(0, 1)] * m[(1, 0)];
    let a1 = m[(0, 0)] * n[(1, 1)] + n[(0, 0)] * m[(1, 1)] - m[(0, 1)] * n[(1, 0)] - n[(0, 1)] * m[(1, 0)];
    let det_n = n[(0, 0)] * n[(1, 1)] - n[(0, 1)] * n[(1, 0)];
    let kn = n[(0, 0)] * b[1] - n[(1, 0)] * b[0];
    let km = m[(0, 0)] * b[1] - m[(1, 0)] * b[0];
    let kvn = n[(1, 1)] * b[0] - n[(0, 1)] * b[1];
    let kvm = m[(1, 1)] * b[0] - m[(0, 1)] * b[1];
    NomotoConstants {
        k: kn / det_n,
        t1_t2: det_m / det_n,
        t1_plus_t2: a1 / det_n,
        t3: km / kn,
        kv: kvn / det_n,
        tv: kvm / kvn,
    }
}

/// The Mariner's linear sway–yaw model in prime units per rad of **commanded** rudder (spec §5.1):
/// (M', N', b').
pub fn mariner_sway_yaw_prime() -> (Matrix2<f64>, Matrix2<f64>, Vector2<f64>) {
    let (m, iz, xg) = (798e-5, 39.2e-5, -0.023);
    let m_p = Matrix2::new(m - -748e-5, m * xg - -9.354e-5, m * xg - 4.646e-5, iz - -43.8e-5);
    let n_p = -Matrix2::new(-1160e-5, -499e-5, -264e-5, -166e-5);
    let b_p = -Vector2::new(278e-5, -139e-5);
    (m_p, n_p, b_p)
}

#[cfg(test)]
mod tests {
    use super::*;

    use crate::test_support::rel_err as rel;

    #[test]
    fn mariner_constants() {
        let (m, n, b) = mariner_sway_yaw_prime();
        let p = nomoto_constants(&m, &n, &b);
        assert!(rel(p.t1_t2, 2.1062573983953694) < 1e-12 && rel(p.t1_plus_t2, 6.0300046034460069) < 1e-12);
        assert!(rel(p.k, 3.8575562278048126) < 1e-12 && rel(p.t3, 0.88862559241706174) < 1e-12);
        assert!(rel(p.kv, -1.8990694462712083) < 1e-12 && rel(p.tv, 0.18892900120336947) < 1e-12);
        let (t1, t2) = p.time_constants().unwrap();
        assert!(rel(t1, 5.6577246634174054) < 1e-12 && rel(t2, 0.37227994002860143) < 1e-12);
        assert!(rel(p.t(), 5.1413790110289455) < 1e-12);
        let d = p.dimensional(7.7175, 160.93);
        let (t1, t2) = d.time_constants().unwrap();
        assert!(rel(d.k, 0.18499155028946523) < 1e-12 && rel(t1, 117.97831293602371) < 1e-12);
        assert!(rel(t2, 7.7630075476258931) < 1e-12 && rel(d.t3, 18.530160879517688) < 1e-12);
        assert!(rel(d.t(), 107.21115960413194) < 1e-12 && rel(d.kv, -14.656068451598051) < 1e-12);
        assert!(rel(d.tv, 3.9396623470888565) < 1e-12);
    }

    #[test]
    fn clarke83_hull_has_complex_poles() {
        use crate::vessels::clarke83::{clarke83_matrices, HullDimensions};
        let (m3, n3) = clarke83_matrices(5.0, &HullDimensions::EXAMPLE);
        let m = Matrix2::new(m3[(1, 1)], m3[(1, 2)], m3[(2, 1)], m3[(2, 2)]);
        let n = Matrix2::new(n3[(1, 1)], n3[(1, 2)], n3[(2, 1)], n3[(2, 2)]);
        let p = nomoto_constants(&m, &n, &Vector2::new(0.0, 1.0));
        assert!(rel(p.k, 3.9393004726771265e-10) < 1e-12 && rel(p.t3, 25.246068295952153) < 1e-12);
        assert!(rel(p.t1_t2, 184.17911478311501) < 1e-12 && rel(p.t1_plus_t2, 23.220741600477151) < 1e-12);
        assert!(p.time_constants().is_none());
        assert!(rel(p.t(), -2.0253266954750018) < 1e-11);
    }
}
