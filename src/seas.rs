//! Sea states for models that take their waves as per-component parameters: the SES-X's head
//! sea on its VERES rows (`ses`'s `wave_amplitudes` and `wave_phases`), drawn from a spectrum of
//! the environment crate. This crate composes the two, as core (the model) cannot know env (the
//! spectra).

use crate::params::{ParamMap, ParamValue};
use vesselsim_core::rng::{stream, unit, Purpose};
use vesselsim_core::vessels::ses_veres::VERES_22KN;
use vesselsim_env::spectra::{Jonswap, JonswapNormalisation};

/// A sea-state builder: (H_s m, T_p s, γ, seed) to the model's wave parameters.
pub type SeaBuilder = fn(f64, f64, f64, u64) -> crate::Result<ParamMap>;

/// The models whose waves are parameters, which a scenario's `sea = { hs, tp, gamma, seed }`
/// and Python's `vesselsim.env.ses_head_sea` fill in.
pub const SEA_MODELS: &[&str] = &["ses"];

/// The sea-state builder of a registry model, if its waves are parameters.
pub fn sea_builder(model: &str) -> Option<SeaBuilder> {
    match model {
        "ses" => Some(ses_head_sea),
        _ => None,
    }
}

/// A JONSWAP head sea (H_s m, T_p s, peak enhancement γ) on the SES's VERES rows 1–49:
/// ζ_i = √(2 S(ω₀,i) Δω_i) with trapezoid bins Δω_i = (ω₀,i+1 − ω₀,i−1)/2 (half bins at the
/// ends), phases uniform in [0, 2π) from `seed` (a stream of its own, `Purpose::Shared`). The
/// rows span ω₀ = 1.08–6.28 rad/s, and a sea's energy outside is cut (5 % of a T_p = 2 s
/// JONSWAP lies above). Returns the `ses` parameters `wave_amplitudes` and
/// `wave_phases`; errors name the bad H_s, T_p or γ.
pub fn ses_head_sea(hs: f64, tp: f64, gamma: f64, seed: u64) -> crate::Result<ParamMap> {
    let s = Jonswap::new(hs, tp, gamma, JonswapNormalisation::Exact)
        .map_err(|e| crate::params::ParamError::new("sea", e.to_string()))?;
    let w: Vec<f64> = VERES_22KN.iter().map(|r| r.omega0).collect();
    let n = w.len();
    let amplitudes: Vec<f64> = (0..n)
        .map(|i| {
            let dw = (w[(i + 1).min(n - 1)] - w[i.saturating_sub(1)]) / 2.0;
            (2.0 * s.density(w[i]) * dw).sqrt()
        })
        .collect();
    let mut rng = stream(seed, Purpose::Shared, 0, 0);
    let phases: Vec<f64> = (0..n).map(|_| 2.0 * std::f64::consts::PI * unit(&mut rng)).collect();
    Ok([
        ("wave_amplitudes".to_string(), ParamValue::List(amplitudes)),
        ("wave_phases".to_string(), ParamValue::List(phases)),
    ]
    .into())
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The components carry the sea's variance between the first and the last row: Σ ζ²/2 is
    /// ∫ S dω over [ω₁, ω₄₉] (a fine trapezoid rule) within 1 %, which at T_p = 2 s is 95 % of
    /// m0 = H_s²/16 (the tail above 6.28 rad/s is cut); a seed fixes the phases.
    #[test]
    fn the_components_carry_the_spectrum() {
        let p = ses_head_sea(0.3, 2.0, 3.3, 7).unwrap();
        let Some(ParamValue::List(a)) = p.get("wave_amplitudes") else { panic!() };
        let m0: f64 = a.iter().map(|z| z * z / 2.0).sum();
        let s = Jonswap::new(0.3, 2.0, 3.3, JonswapNormalisation::Exact).unwrap();
        let (lo, hi, n) = (VERES_22KN[0].omega0, VERES_22KN[48].omega0, 100_000);
        let h = (hi - lo) / n as f64;
        let band: f64 =
            (0..=n).map(|k| s.density(lo + k as f64 * h) * if k == 0 || k == n { h / 2.0 } else { h }).sum();
        assert!((m0 / band - 1.0).abs() < 0.01, "m0 {m0} vs the band's {band}");
        let full = 0.3f64 * 0.3 / 16.0;
        assert!(band / full > 0.94 && band / full < 0.97, "{}", band / full);
        assert_eq!(a.len(), 49);
        assert_eq!(p, ses_head_sea(0.3, 2.0, 3.3, 7).unwrap());
        assert_ne!(p.get("wave_phases"), ses_head_sea(0.3, 2.0, 3.3, 8).unwrap().get("wave_phases"));
        assert!(ses_head_sea(-1.0, 2.0, 3.3, 0).is_err());
    }
}
