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
