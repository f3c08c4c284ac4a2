//! Fixed-step integrators (Fossen 1994 app. B.2): forward Euler, Adams–Bashforth 2, Heun, RK4.
//!
//! Runge–Kutta methods are data ([`ButcherTableau`]) fed to one generic stepper, [`rk_step`];
//! the multistep Adams–Bashforth 2 keeps the previous derivative in [`IntegratorState`].
//! Everything is generic over the state type and the right-hand side, so the hot loop is
//! monomorphised and allocation-free.

mod tableau;

pub use tableau::{ButcherTableau, EULER, HEUN, RK4};

use std::fmt;
use std::ops::{Add, Mul};
use std::str::FromStr;

/// Which integration method a fleet uses. Plain `Copy` data.
#[derive(Clone, Copy, Debug, PartialEq, Eq, Hash, Default, serde::Serialize, serde::Deserialize)]
#[serde(rename_all = "snake_case")]
pub enum Method {
    /// Forward Euler, order 1.
    Euler,
    /// Adams–Bashforth 2: x⁺ = x + h (3/2 fₖ − 1/2 fₖ₋₁), first step forward Euler; order 2.
    #[serde(rename = "ab2")]
    AdamsBashforth2,
    /// Heun (RK2), order 2.
    Heun,
    /// Classic RK4, order 4 (default).
    #[default]
    Rk4,
}

impl Method {
    /// Every method, in the order of `Method::NAMES`.
    pub const ALL: [Method; 4] = [Method::Euler, Method::AdamsBashforth2, Method::Heun, Method::Rk4];
    /// Names accepted by `FromStr` (scenario files, CLI, Python).
    pub const NAMES: [&'static str; 4] = ["euler", "ab2", "heun", "rk4"];

    /// The method's name.
    pub fn name(self) -> &'static str {
        match self {
            Method::Euler => "euler",
            Method::AdamsBashforth2 => "ab2",
            Method::Heun => "heun",
            Method::Rk4 => "rk4",
        }
    }

    /// Global order of accuracy.
    pub fn order(self) -> u32 {
        match self {
            Method::Euler => 1,
            Method::AdamsBashforth2 | Method::Heun => 2,
            Method::Rk4 => 4,
        }
    }
}

impl fmt::Display for Method {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        f.write_str(self.name())
    }
}

impl FromStr for Method {
    type Err = String;
    fn from_str(s: &str) -> Result<Self, String> {
        match s.to_ascii_lowercase().as_str() {
            "euler" => Ok(Method::Euler),
            "ab2" | "adams_bashforth2" | "adams-bashforth2" => Ok(Method::AdamsBashforth2),
            "heun" | "rk2" => Ok(Method::Heun),
            "rk4" => Ok(Method::Rk4),
            _ => Err(format!("unknown integrator '{s}'; allowed: {}", Method::NAMES.join(", "))),
        }
    }
}

/// Per-trajectory memory of an integrator: the previous derivative for Adams–Bashforth 2.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct IntegratorState<X> {
    previous_derivative: Option<X>,
}

impl<X> Default for IntegratorState<X> {
    fn default() -> Self {
        IntegratorState { previous_derivative: None }
    }
}

impl<X> IntegratorState<X> {
    /// Forget the history (after the state was set from outside).
    pub fn reset(&mut self) {
        self.previous_derivative = None;
    }

    /// The history: the previous step's derivative, if there was a previous step.
    pub fn previous(&self) -> Option<&X> {
        self.previous_derivative.as_ref()
    }

    /// With history `previous`.
    pub fn with_previous(previous: Option<X>) -> Self {
        IntegratorState { previous_derivative: previous }
    }
}

/// What an integrator steps: a vector that adds and scales by f64 — a vessel's state
/// ([`crate::vessel::StateVector`]) or W states in lanes ([`crate::lanes::RealVec`]).
pub trait OdeVector: Copy + Add<Output = Self> + Mul<f64, Output = Self> {}

impl<X: Copy + Add<Output = X> + Mul<f64, Output = X>> OdeVector for X {}

/// One explicit Runge–Kutta step of size `h` from (t, x) with right-hand side `f`.
#[inline(always)]
#[allow(clippy::needless_range_loop)] // indices i, j are those of the tableau a_ij, b_i, c_i
pub fn rk_step<X: OdeVector, const S: usize>(
    tableau: &ButcherTableau<S>,
    t: f64,
    x: &X,
    h: f64,
    mut f: impl FnMut(f64, &X) -> X,
) -> X {
    let mut k = [*x; S]; // every k_i is written before it is read
    for i in 0..S {
        let mut xi = *x;
        for j in 0..i {
            let a = tableau.a[i][j];
            if a != 0.0 {
                xi = xi + k[j] * (h * a);
            }
        }
        k[i] = f(t + tableau.c[i] * h, &xi);
    }
    // x⁺ = x + h Σ bᵢ kᵢ, accumulated from the first weight (no zero vector to add to)
    let mut acc = k[0] * (h * tableau.b[0]);
    for i in 1..S {
        let b = tableau.b[i];
        if b != 0.0 {
            acc = acc + k[i] * (h * b);
        }
    }
    *x + acc
}

/// One Adams–Bashforth 2 step x⁺ = x + h (3/2 fₖ − 1/2 fₖ₋₁); forward Euler when there is no
/// previous derivative (first step).
#[inline(always)]
pub fn ab2_step<X: OdeVector>(
    memory: &mut IntegratorState<X>,
    t: f64,
    x: &X,
    h: f64,
    mut f: impl FnMut(f64, &X) -> X,
) -> X {
    let fk = f(t, x);
    let next = match memory.previous_derivative {
        Some(fp) => *x + (fk * 1.5 + fp * -0.5) * h,
        None => *x + fk * h,
    };
    memory.previous_derivative = Some(fk);
    next
}

/// A fixed-step method: one step of size `h` from (t, x) with right-hand side `f`, using the
/// trajectory's `memory` if the method is multistep. Implemented by every [`ButcherTableau`]
/// (one generic explicit Runge–Kutta stepper) and by [`AdamsBashforth2`].
pub trait Integrator: Copy + Send + Sync {
    /// The method keeps history in [`IntegratorState`] (a multistep method).
    const MULTISTEP: bool = false;
    /// One step.
    fn step<X: OdeVector, F: FnMut(f64, &X) -> X>(
        &self,
        memory: &mut IntegratorState<X>,
        t: f64,
        x: &X,
        h: f64,
        f: F,
    ) -> X;
}

/// A zero-sized integrator for one constant tableau, so the coefficients are compile-time
/// constants in the monomorphised stepper (stages unrolled, zero terms dropped).
macro_rules! explicit_rk {
    ($(#[$doc:meta])* $name:ident, $tableau:ident) => {
        $(#[$doc])*
        #[derive(Clone, Copy, Debug, Default, PartialEq)]
        pub struct $name;

        impl Integrator for $name {
            #[inline(always)]
            fn step<X: OdeVector, F: FnMut(f64, &X) -> X>(&self, _memory: &mut IntegratorState<X>, t: f64, x: &X, h: f64, f: F) -> X {
                rk_step(&$tableau, t, x, h, f)
            }
        }
    };
}

explicit_rk!(
    /// Forward Euler ([`EULER`]).
    ForwardEuler,
    EULER
);
explicit_rk!(
    /// Heun's method ([`HEUN`]).
    HeunRk2,
    HEUN
);
/// The classic fourth-order Runge–Kutta method ([`RK4`]), its four stages written out so the
/// compiler keeps them in registers (a generic stage loop around an inlined derivative is not
/// unrolled). The operations are exactly those of [`rk_step`] with [`RK4`], in the same order,
/// so both give bit-identical results (tested).
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct ClassicRk4;

impl Integrator for ClassicRk4 {
    #[inline(always)]
    fn step<X: OdeVector, F: FnMut(f64, &X) -> X>(
        &self,
        _memory: &mut IntegratorState<X>,
        t: f64,
        x: &X,
        h: f64,
        mut f: F,
    ) -> X {
        let a = &RK4.a;
        let b = &RK4.b;
        let c = &RK4.c;
        let k1 = f(t + c[0] * h, x);
        let k2 = f(t + c[1] * h, &(*x + k1 * (h * a[1][0])));
        let k3 = f(t + c[2] * h, &(*x + k2 * (h * a[2][1])));
        let k4 = f(t + c[3] * h, &(*x + k3 * (h * a[3][2])));
        *x + (k1 * (h * b[0]) + k2 * (h * b[1]) + k3 * (h * b[2]) + k4 * (h * b[3]))
    }
}

/// The two-step Adams–Bashforth method (Fossen 1994 app. B.2), see [`ab2_step`].
#[derive(Clone, Copy, Debug, Default, PartialEq)]
pub struct AdamsBashforth2;

impl Integrator for AdamsBashforth2 {
    const MULTISTEP: bool = true;
    #[inline(always)]
    fn step<X: OdeVector, F: FnMut(f64, &X) -> X>(
        &self,
        memory: &mut IntegratorState<X>,
        t: f64,
        x: &X,
        h: f64,
        f: F,
    ) -> X {
        ab2_step(memory, t, x, h, f)
    }
}

/// One step of `method` of size `h` from (t, x) (dispatching on the method at each call; hot
/// loops dispatch once and use [`Integrator`] directly).
#[inline(always)]
pub fn step<X: OdeVector>(
    method: Method,
    memory: &mut IntegratorState<X>,
    t: f64,
    x: &X,
    h: f64,
    f: impl FnMut(f64, &X) -> X,
) -> X {
    match method {
        Method::Euler => rk_step(&EULER, t, x, h, f),
        Method::AdamsBashforth2 => ab2_step(memory, t, x, h, f),
        Method::Heun => rk_step(&HEUN, t, x, h, f),
        Method::Rk4 => rk_step(&RK4, t, x, h, f),
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::test_models::{damped_oscillator_exact, damped_oscillator_rhs};
    use nalgebra::SVector;

    fn global_error(method: Method, h: f64) -> f64 {
        let t_end = 4.0;
        let n = (t_end / h).round() as usize;
        let mut x = SVector::<f64, 2>::new(1.0, 0.0);
        let mut mem = IntegratorState::default();
        for k in 0..n {
            x = step(method, &mut mem, k as f64 * h, &x, h, damped_oscillator_rhs);
        }
        (x - damped_oscillator_exact(t_end)).norm()
    }

    #[test]
    fn order_of_convergence() {
        // Halving h divides the global error by 2^order: 2 (Euler), 4 (AB2, second order even with
        // its Euler starting step, whose local error is O(h²)), 4 (Heun), 16 (RK4).
        for method in Method::ALL {
            let e1 = global_error(method, 0.02);
            let e2 = global_error(method, 0.01);
            let ratio = e1 / e2;
            let expected = 2f64.powi(method.order() as i32);
            assert!(
                (ratio / expected - 1.0).abs() < 0.06,
                "{method}: error ratio {ratio:.4}, expected {expected} (errors {e1:e}, {e2:e})"
            );
        }
    }

    #[test]
    fn unrolled_rk4_is_bitwise_the_tableau_stepper() {
        let f = |t: f64, x: &SVector<f64, 3>| {
            SVector::<f64, 3>::new(x[1] * t.cos(), -x[0] * x[2] + 0.3, (x[0] * x[1]).sin())
        };
        let mut mem = IntegratorState::default();
        let mut x = SVector::<f64, 3>::new(0.3, -1.2, 2.5);
        for k in 0..200 {
            let t = k as f64 * 0.037;
            let a = ClassicRk4.step(&mut mem, t, &x, 0.037, f);
            let b = rk_step(&RK4, t, &x, 0.037, f);
            assert_eq!(a, b, "step {k}");
            x = a;
        }
    }

    #[test]
    fn rk4_tableau_is_consistent() {
        for (i, row) in RK4.a.iter().enumerate() {
            let sum: f64 = row.iter().sum();
            assert_eq!(sum, RK4.c[i]);
        }
        assert!((RK4.b.iter().sum::<f64>() - 1.0).abs() < 1e-15);
    }

    #[test]
    fn method_names_round_trip() {
        for (m, n) in Method::ALL.iter().zip(Method::NAMES) {
            assert_eq!(n.parse::<Method>().unwrap(), *m);
            assert_eq!(m.name(), n);
        }
        assert!("rk45".parse::<Method>().unwrap_err().contains("allowed: euler, ab2, heun, rk4"));
    }
}
