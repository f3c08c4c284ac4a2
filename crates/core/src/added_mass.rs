//! Added-mass building blocks (gnc_blocks.md §7).

/// Surge added mass by Söding (1982): A11 = 2.7 ρ ∇^{5/3} / L² with ∇ = m/ρ (kg), returned
/// positive (X_u̇ = −A11). `m` mass (kg), `l` length (m), `rho` water density (kg/m³).
pub fn surge_added_mass_soding(m: f64, l: f64, rho: f64) -> f64 {
    let nabla = m / rho;
    2.7 * rho * nabla.powf(5.0 / 3.0) / (l * l)
}

#[cfg(test)]
mod tests {
    #[test]
    fn soding_spot_value() {
        // gnc_blocks.md §16: addedMassSurge(55, 2, 1025) = 5.2815210095763954
        let a = super::surge_added_mass_soding(55.0, 2.0, 1025.0);
        assert!((a / 5.2815210095763954 - 1.0).abs() < 1e-12, "{a}");
    }
}

/// Added mass of a prolate spheroid with semi-axes a > b > 0 (m) by Lamb's k-factors (Imlay 1961;
/// gnc_blocks.md §7.1), ρ = 1026: M_A = diag(m k₁, m k₂, m k₂, r44 I_x, k′ I_y, k′ I_y) with
/// m = 4/3 π ρ a b², I_x = 2/5 m b², I_y = 1/5 m (a² + b²). Errors unless a > b > 0.
pub fn imlay61(a: f64, b: f64, r44: f64) -> Result<nalgebra::Matrix6<f64>, String> {
    if !(a > b && b > 0.0) {
        return Err(format!("spheroid semi-axes a = {a}, b = {b}: need a > b > 0"));
    }
    let rho = 1026.0;
    let m = 4.0 / 3.0 * std::f64::consts::PI * rho * a * b * b;
    let ix = 2.0 / 5.0 * m * b * b;
    let iy = 1.0 / 5.0 * m * (a * a + b * b);
    let e = (1.0 - (b / a) * (b / a)).sqrt();
    let ln = ((1.0 + e) / (1.0 - e)).ln();
    let alpha0 = (2.0 * (1.0 - e * e) / (e * e * e)) * (0.5 * ln - e);
    let beta0 = 1.0 / (e * e) - ((1.0 - e * e) / (2.0 * e * e * e)) * ln;
    let k1 = alpha0 / (2.0 - alpha0);
    let k2 = beta0 / (2.0 - beta0);
    let e4 = e * e * e * e;
    let kprime = e4 * (beta0 - alpha0) / ((2.0 - e * e) * (2.0 * e * e - (2.0 - e * e) * (beta0 - alpha0)));
    Ok(nalgebra::Matrix6::from_diagonal(&nalgebra::Vector6::new(
        m * k1,
        m * k2,
        m * k2,
        r44 * ix,
        kprime * iy,
        kprime * iy,
    )))
}

#[cfg(test)]
mod imlay_tests {
    #[test]
    fn imlay61_spot_value() {
        let ma = super::imlay61(0.8, 0.1, 0.3).unwrap();
        let e = [
            1.0057569075222041,
            32.481256255796744,
            32.481256255796744,
            0.041257908001064054,
            3.7517667293131698,
            3.7517667293131698,
        ];
        for i in 0..6 {
            assert!((ma[(i, i)] / e[i] - 1.0).abs() < 1e-12, "[{i}] {} vs {}", ma[(i, i)], e[i]);
        }
        assert!(super::imlay61(0.1, 0.8, 0.0).is_err());
    }
}
