//! Analytic reference problems shared by tests and benches.

use nalgebra::SVector;

/// Damped oscillator ẍ + 2ζω ẋ + ω² x = 0 with ω = 2, ζ = 0.1, as a first-order system.
pub fn damped_oscillator_rhs(_t: f64, x: &SVector<f64, 2>) -> SVector<f64, 2> {
    let (w, z) = (2.0, 0.1);
    SVector::<f64, 2>::new(x[1], -2.0 * z * w * x[1] - w * w * x[0])
}

/// Exact solution of [`damped_oscillator_rhs`] from x(0) = 1, ẋ(0) = 0.
pub fn damped_oscillator_exact(t: f64) -> SVector<f64, 2> {
    let (w, z) = (2.0f64, 0.1f64);
    let wd = w * (1.0 - z * z).sqrt();
    let a = z * w;
    let e = (-a * t).exp();
    let (s, c) = (wd * t).sin_cos();
    let x = e * (c + a / wd * s);
    let xd = e * (-a * c - wd * s + a * c - a * a / wd * s);
    SVector::<f64, 2>::new(x, xd)
}
