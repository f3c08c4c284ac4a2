//! Helpers the test suites of every crate share (one definition, not one per file): the rule
//! by which a figure quoted by a spec is matched, and relative error.

/// |a − b| / |b| (|a| when b = 0).
pub fn rel_err(a: f64, b: f64) -> f64 {
    if b == 0.0 {
        a.abs()
    } else {
        ((a - b) / b).abs()
    }
}

/// |a − b| ≤ tol · max(|b|, 1): relative `tol` for |b| ≥ 1, absolute below.
pub fn close(a: f64, b: f64, tol: f64) -> bool {
    (a - b).abs() <= tol * b.abs().max(1.0)
}

/// |a − b| < tol |b| for b ≠ 0, and |a| ≤ `zero_tol` for an expected exact zero.
pub fn close_rel(a: f64, b: f64, tol: f64, zero_tol: f64) -> bool {
    if b == 0.0 {
        a.abs() <= zero_tol
    } else {
        rel_err(a, b) < tol
    }
}

/// True when `value` rounds to the figure `text` as the spec quotes it: within half a unit of
/// its last quoted digit (the rounding of the quotation), nothing more. `"570.179"` accepts
/// [570.1785, 570.1795].
pub fn is_quoted(value: f64, text: &str) -> bool {
    let Ok(expected) = text.parse::<f64>() else { return false };
    let mantissa = text.split(['e', 'E']).next().unwrap_or(text);
    let decimals = mantissa.split_once('.').map(|(_, d)| d.len()).unwrap_or(0) as i32;
    let exponent: i32 = text.split_once(['e', 'E']).and_then(|(_, e)| e.parse().ok()).unwrap_or(0);
    let tol = 0.5 * 10f64.powi(exponent - decimals) * (1.0 + 1e-9);
    (value - expected).abs() <= tol
}

/// Assert [`is_quoted`], naming both figures.
#[track_caller]
pub fn quoted(value: f64, text: &str) {
    assert!(is_quoted(value, text), "{value} vs quoted {text} (±half a unit of its last digit)");
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn quoted_figures_accept_half_a_unit_of_the_last_digit() {
        assert!(is_quoted(570.1785, "570.179") && is_quoted(570.1794, "570.179"));
        assert!(!is_quoted(570.1796, "570.179") && !is_quoted(570.1784, "570.179"));
        assert!(is_quoted(-6.9684, "-6.968") && !is_quoted(-6.9674, "-6.968"));
        assert!(is_quoted(1.5e-4, "1.5e-4") && is_quoted(1.549e-4, "1.5e-4") && !is_quoted(1.56e-4, "1.5e-4"));
        assert!(is_quoted(12.4, "12") && !is_quoted(12.6, "12"));
        assert!(!is_quoted(1.0, "one"));
        assert_eq!(rel_err(1.1, 1.0), 0.10000000000000009);
        assert_eq!(rel_err(1e-3, 0.0), 1e-3);
    }

    #[test]
    fn the_deviation_table_is_well_formed() {
        let mut ids: Vec<&str> = KNOWN_DEVIATIONS.iter().map(|d| d.id).collect();
        ids.sort_unstable();
        ids.dedup();
        assert_eq!(ids.len(), KNOWN_DEVIATIONS.len(), "ids are unique");
        for d in KNOWN_DEVIATIONS {
            assert!(d.spec.parse::<f64>().is_ok() && !d.reason.is_empty(), "{d:?}");
            assert!(!is_quoted(d.measured, d.spec), "{}: the measured figure matches the spec", d.id);
        }
    }
}

/// A spec figure the project does not reproduce: the figure measured instead, how far apart
/// they are, and why. Every entry is asserted where its figure is computed, at its measured
/// size, so a change in either direction (the deviation growing, or disappearing) fails a test
/// and brings the entry up for review.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct KnownDeviation {
    /// Where: the spec section and the figure.
    pub id: &'static str,
    /// The spec's figure, as printed.
    pub spec: &'static str,
    /// The figure this implementation computes.
    pub measured: f64,
    /// What was checked and why the figures differ.
    pub reason: &'static str,
}

/// The one table of known deviations from the specs' figures.
pub const KNOWN_DEVIATIONS: &[KnownDeviation] = &[
    KnownDeviation {
        id: "control.md §10 DP run: peak |n| of the second main propeller (rpm)",
        spec: "129.7",
        measured: 121.94997044971807,
        reason: "not reproduced by any reading of §10: the same run matches the spec's other 14 figures within its \
                 ±2 % (pose, overshoots, bow saturation, first main peak 139.2 vs 139.5, final rpm); the peak is \
                 converged in the step (121.4 rpm at h = 0.005 s with RK4), hardly moved by propagating the shafts \
                 before the plant (121.2) and the commanded speed peaks at 123.9: the spec's figure is taken as wrong",
    },
    KnownDeviation {
        id: "control.md §9.4 wave-frequency tracker: omega-hat(50 s) for y = sin t",
        spec: "0.998916",
        measured: 1.0,
        reason: "the stated ODE converges faster than the listed transient: within 1e-5 of the true frequency \
                 from t = 50 s on; the listed figures (0.998916, 0.998822, 0.999255, 1.00005) are a slower transient",
    },
    KnownDeviation {
        id: "control.md §9.3 Kalman wave filter: Phi[3,5]",
        spec: "-8.62476e-6",
        measured: -8.62479e-6,
        reason: "the closed form -K(h - T(1 - exp(-h/T))) gives -8.62479e-6 (3.5e-6 relative from the spec), and the \
                 matrix exponential agrees with it to 1e-9: the spec's last digit is off",
    },
    KnownDeviation {
        id: "control.md §6.4 Sadegh-Horowitz: m-hat(300 s)",
        spec: "201.859",
        measured: 201.894,
        reason: "d-hat and the tracking error match to the spec's digits; m-hat ends 1.7e-4 relative higher (the \
                 estimate is still converging to the true 200 kg and sensitive to the integration order)",
    },
    KnownDeviation {
        id: "control.md §6.5 MRAS on the Mariner Nomoto model: K_d(300 s)",
        spec: "46.0077",
        measured: 46.00753,
        reason: "K_p and the errors match to the spec's digits; K_d is 4e-6 relative below its quoted value",
    },
    KnownDeviation {
        id: "environment.md §8.5 drift defaults: sigma_1 X (N), JONSWAP(3, 9, 3.3), chi = 30 deg",
        spec: "1421002.3841721",
        measured: 1421002.3950145023,
        reason: "the variance integral converges to 16 digits (adaptive Gauss-Kronrod at tolerances 1e-13 to 1e-17, \
                 and the earlier adaptive Simpson to 1e-13): 7.6e-9 relative above the quoted figure; Y (820416.1152807 \
                 vs 820416.109020865) is 7.6e-9 above too and N (44998647.161312 vs 44998646.8514888) 6.9e-9, a common \
                 factor that points at the spec's quadrature of the spectrum, not at the loads",
    },
    KnownDeviation {
        id: "control.md §6.3 Slotine-Li: m-hat(300 s)",
        spec: "200.885",
        measured: 200.8863,
        reason: "d-hat and the errors match to the spec's digits; m-hat is 6.5e-6 relative above its quoted value",
    },
];

/// The entry `id` of [`KNOWN_DEVIATIONS`] (panics in a test with the ids if there is none).
pub fn known_deviation(id: &str) -> &'static KnownDeviation {
    KNOWN_DEVIATIONS.iter().find(|d| d.id == id).unwrap_or_else(|| {
        let ids: Vec<&str> = KNOWN_DEVIATIONS.iter().map(|d| d.id).collect();
        panic!("no known deviation '{id}'; the table has {ids:?}")
    })
}

/// Assert that `measured` is the recorded figure of deviation `id` (within `rel` relative, the
/// figure's own precision) and still not the spec's quoted figure.
#[track_caller]
pub fn assert_known_deviation(id: &str, measured: f64, rel: f64) {
    let d = known_deviation(id);
    assert!(
        rel_err(measured, d.measured) <= rel,
        "{id}: measured {measured:e}, the table records {:e} (±{rel:e} relative): update the table",
        d.measured
    );
    assert!(!is_quoted(measured, d.spec), "{id}: {measured} now matches the spec's {}: remove the entry", d.spec);
}
