//! Butcher tableaux of the explicit Runge–Kutta methods (Fossen 1994 app. B.2).

/// Coefficients of an explicit S-stage Runge–Kutta method:
/// kᵢ = f(t + cᵢ h, x + h Σ_{j<i} aᵢⱼ kⱼ), x⁺ = x + h Σ bᵢ kᵢ.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ButcherTableau<const S: usize> {
    /// Strictly lower-triangular stage matrix a.
    pub a: [[f64; S]; S],
    /// Weights b.
    pub b: [f64; S],
    /// Nodes c.
    pub c: [f64; S],
    /// Order of accuracy (global error O(h^order)).
    pub order: u32,
}

/// Forward Euler: x⁺ = x + h f(t, x) (Fossen 1994 eq. B.29), order 1.
pub const EULER: ButcherTableau<1> = ButcherTableau { a: [[0.0]], b: [1.0], c: [0.0], order: 1 };

/// Heun's method (explicit trapezoidal, "RK2"): k₁ = f(t, x), k₂ = f(t + h, x + h k₁),
/// x⁺ = x + h/2 (k₁ + k₂) (Fossen 1994 app. B.2), order 2.
pub const HEUN: ButcherTableau<2> =
    ButcherTableau { a: [[0.0, 0.0], [1.0, 0.0]], b: [0.5, 0.5], c: [0.0, 1.0], order: 2 };

/// The classic fourth-order Runge–Kutta method (Kutta 1901; Fossen 1994 app. B.2):
/// x⁺ = x + h/6 (k₁ + 2k₂ + 2k₃ + k₄), order 4.
pub const RK4: ButcherTableau<4> = ButcherTableau {
    a: [[0.0, 0.0, 0.0, 0.0], [0.5, 0.0, 0.0, 0.0], [0.0, 0.5, 0.0, 0.0], [0.0, 0.0, 1.0, 0.0]],
    b: [1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0],
    c: [0.0, 0.5, 0.5, 1.0],
    order: 4,
};
