//! Ocean currents (environment.md §7; Fossen 1994 §3.4).

use vesselsim_core::angle::wrap;
use vesselsim_core::disturbance::Disturbance;
use vesselsim_core::error::{ensure_range, CoreResult};
use vesselsim_core::vessel::Loads;

/// A current constant in NED: speed V_c ≥ 0 (m/s) flowing **towards** direction β_c (rad from
/// north, clockwise), optionally with a vertical component w_c (m/s, positive down).
///
/// $$v^n_c = [V_c\cos\beta_c,\ V_c\sin\beta_c,\ w_c]$$ (environment.md §7.1, F94 eqs. 3.122–3.126).
/// It reaches the vessel through `Loads::current_ned`; models use the relative velocity
/// ν_r = ν − [Rᵀvⁿ_c; 0] for their hydrodynamics (Fossen 1994 eq. 3.11).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct ConstantCurrent {
    speed: f64,
    direction: f64,
    vertical: f64,
    /// vⁿ_c, computed once.
    ned: [f64; 3],
}

/// Largest current speed accepted (m/s).
pub const MAX_CURRENT_SPEED: f64 = 10.0;

impl ConstantCurrent {
    /// Horizontal current of `speed` m/s towards `direction` rad (from north, clockwise).
    pub fn new(speed: f64, direction: f64) -> CoreResult<Self> {
        Self::new_3d(speed, direction, 0.0)
    }

    /// As [`ConstantCurrent::new`], with vertical speed `vertical` (m/s, positive down).
    pub fn new_3d(speed: f64, direction: f64, vertical: f64) -> CoreResult<Self> {
        ensure_range("current.speed", speed, 0.0, MAX_CURRENT_SPEED)?;
        ensure_range("current.direction", direction, -100.0, 100.0)?;
        ensure_range("current.vertical", vertical, -MAX_CURRENT_SPEED, MAX_CURRENT_SPEED)?;
        let (s, c) = direction.sin_cos();
        Ok(ConstantCurrent { speed, direction, vertical, ned: [speed * c, speed * s, vertical] })
    }

    /// Velocity in NED (m/s).
    pub fn velocity_ned(&self) -> [f64; 3] {
        self.ned
    }

    /// Body-frame components for a surface vessel at heading ψ:
    /// u_c = V_c cos(β_c − ψ), v_c = V_c sin(β_c − ψ) (environment.md §7.1).
    pub fn body_components(&self, psi: f64) -> [f64; 2] {
        let (s, c) = (self.direction - psi).sin_cos();
        [self.speed * c, self.speed * s]
    }
}

impl Disturbance for ConstantCurrent {
    vesselsim_core::saved_as!(ConstantCurrent);

    fn name(&self) -> &'static str {
        "current"
    }

    #[inline]
    fn add_loads(&self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6], loads: &mut Loads) {
        let v = self.velocity_ned();
        loads.current_ned[0] += v[0];
        loads.current_ned[1] += v[1];
        loads.current_ned[2] += v[2];
    }

    /// The current is constant in time and space, or held by its process over a step.
    fn loads_vary_within_step(&self) -> bool {
        false
    }

    fn recorded(&self, _t: f64, _eta: &[f64; 6], out: &mut Vec<(String, f64)>) {
        out.push(("current.speed".into(), self.speed));
        out.push(("current.direction".into(), self.direction));
    }

    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(*self)
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn spot_value_2d() {
        // environment.md §8.7: V_c = 0.5, β_c = 20°, ψ = 45°
        let d = std::f64::consts::PI / 180.0;
        let c = ConstantCurrent::new(0.5, 20.0 * d).unwrap();
        let [u, v] = c.body_components(45.0 * d);
        assert!((u - 0.453153893518325).abs() < 1e-14);
        assert!((v - -0.21130913087035).abs() < 1e-14);
    }

    #[test]
    fn loads_add_up() {
        let a = ConstantCurrent::new(1.0, 0.0).unwrap();
        let b = ConstantCurrent::new(1.0, std::f64::consts::FRAC_PI_2).unwrap();
        let mut l = Loads::ZERO;
        a.add_loads(0.0, &[0.0; 6], &[0.0; 6], &mut l);
        b.add_loads(0.0, &[0.0; 6], &[0.0; 6], &mut l);
        assert!((l.current_ned[0] - 1.0).abs() < 1e-15 && (l.current_ned[1] - 1.0).abs() < 1e-15);
    }

    #[test]
    fn bad_values_are_errors() {
        assert!(ConstantCurrent::new(-1.0, 0.0).unwrap_err().to_string().contains("current.speed"));
        assert!(ConstantCurrent::new(f64::NAN, 0.0).is_err());
        assert!(ConstantCurrent::new(11.0, 0.0).is_err());
    }
}

/// A standard normal sample from two uniforms of `rng` (Box–Muller).
pub fn standard_normal(rng: &mut dyn vesselsim_core::rand_core::RngCore) -> f64 {
    let u = |r: &mut dyn vesselsim_core::rand_core::RngCore| {
        ((r.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    };
    let (u1, u2) = (u(rng), u(rng));
    (-2.0 * u1.ln()).sqrt() * (2.0 * std::f64::consts::PI * u2).cos()
}

/// Two independent standard normal samples from two uniforms of `rng` (both outputs of one
/// Box–Muller transform: r (cos 2πu₂, sin 2πu₂), r = √(−2 ln u₁); sin and cos by the lanes' kernel,
/// within 2 ulp).
pub fn standard_normal_pair(rng: &mut dyn vesselsim_core::rand_core::RngCore) -> (f64, f64) {
    let u = |r: &mut dyn vesselsim_core::rand_core::RngCore| {
        ((r.next_u64() >> 11) as f64 + 0.5) * (1.0 / (1u64 << 53) as f64)
    };
    let (u1, u2) = (u(rng), u(rng));
    let r = (-2.0 * u1.ln()).sqrt();
    let (s, c) = vesselsim_core::lanes::sin_cos_one(2.0 * std::f64::consts::PI * u2);
    (r * c, r * s)
}

/// What happens when a Gauss–Markov value would leave its limits (environment.md §7.4).
#[derive(Clone, Copy, Debug, PartialEq, Eq, Default, serde::Serialize, serde::Deserialize)]
pub enum Limiter {
    /// Undo the increment, V⁺ = V − (V* − V), then clamp (the seed's limiter; default).
    #[default]
    Reflect,
    /// V⁺ = min(max(V*, V_min), V_max).
    Clamp,
}

/// First-order Gauss–Markov process ẋ + μx = w (environment.md §7.4; Fossen 1994 eqs.
/// 3.127–3.128), exactly discretised: x⁺ = a x + b n, a = e^{−μh}, b = σ√(1 − e^{−2μh}) for μ > 0
/// (stationary variance σ²), and the random walk x⁺ = x + √(q h) n for μ = 0 (σ² read as q).
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GaussMarkov {
    /// μ ≥ 0 (1/s).
    pub mu: f64,
    /// Stationary standard deviation σ (μ > 0), or √q of the random walk (μ = 0).
    pub sigma: f64,
}

impl GaussMarkov {
    /// (a, b) of the exact discretisation with step h (s).
    pub fn coefficients(&self, h: f64) -> (f64, f64) {
        if self.mu > 0.0 {
            let a = (-self.mu * h).exp();
            (a, self.sigma * (1.0 - (-2.0 * self.mu * h).exp()).sqrt())
        } else {
            (1.0, (self.sigma * self.sigma * h).sqrt())
        }
    }
}

/// Apply the limiter to the candidate `v_star` from `v` within [lo, hi].
pub fn limit(limiter: Limiter, v: f64, v_star: f64, lo: f64, hi: f64) -> f64 {
    if v_star >= lo && v_star <= hi {
        return v_star;
    }
    match limiter {
        Limiter::Reflect => (v - (v_star - v)).clamp(lo, hi),
        Limiter::Clamp => v_star.clamp(lo, hi),
    }
}

/// A slowly varying current: speed V = V̄ + x_V and direction β = β̄ + x_β, each a Gauss–Markov
/// process (§7.4) advanced once per step with the vessel's RNG stream; the speed is kept in
/// [V_min, V_max] by the limiter, the direction wrapped to (−π, π]. Acts like
/// [`ConstantCurrent`] over each step (held), so it reaches the models through `Loads`.
#[derive(Clone, Copy, Debug, PartialEq, serde::Serialize, serde::Deserialize)]
pub struct GaussMarkovCurrent {
    mean_speed: f64,
    mean_direction: f64,
    speed_process: GaussMarkov,
    direction_process: GaussMarkov,
    limits: [f64; 2],
    limiter: Limiter,
    speed: f64,
    direction: f64,
    /// The exact-step coefficients (a, b) of the speed and direction processes for `step`.
    step: f64,
    coefficients: [(f64, f64); 2],
    /// [V cos β, V sin β] (m/s), held over the step.
    ned: [f64; 2],
}

impl GaussMarkovCurrent {
    /// A current of mean speed `mean_speed` (m/s) towards `mean_direction` (rad), speed process
    /// `speed_process` limited to `limits` (m/s), direction process `direction_process` (rad);
    /// it starts at the mean.
    pub fn new(
        mean_speed: f64,
        mean_direction: f64,
        speed_process: GaussMarkov,
        direction_process: GaussMarkov,
        limits: [f64; 2],
        limiter: Limiter,
    ) -> CoreResult<Self> {
        ensure_range("current.min_speed", limits[0], 0.0, MAX_CURRENT_SPEED)?;
        ensure_range("current.max_speed", limits[1], limits[0], MAX_CURRENT_SPEED)?;
        ensure_range("current.speed", mean_speed, limits[0], limits[1])?;
        ensure_range("current.direction", mean_direction, -100.0, 100.0)?;
        for (n, p) in [("current.mu", speed_process.mu), ("current.direction_mu", direction_process.mu)] {
            ensure_range(n, p, 0.0, 100.0)?;
        }
        ensure_range("current.sigma", speed_process.sigma, 0.0, MAX_CURRENT_SPEED)?;
        ensure_range("current.direction_sigma", direction_process.sigma, 0.0, 10.0)?;
        Ok(GaussMarkovCurrent {
            mean_speed,
            mean_direction,
            speed_process,
            direction_process,
            limits,
            limiter,
            speed: mean_speed,
            direction: mean_direction,
            step: 0.0,
            coefficients: [(1.0, 0.0); 2],
            ned: [mean_speed * mean_direction.cos(), mean_speed * mean_direction.sin()],
        })
    }

    /// Current speed (m/s) and direction (rad).
    pub fn value(&self) -> (f64, f64) {
        (self.speed, self.direction)
    }
}

impl Disturbance for GaussMarkovCurrent {
    vesselsim_core::saved_as!(GaussMarkovCurrent);

    fn name(&self) -> &'static str {
        "gauss_markov_current"
    }

    fn advance(&mut self, _t: f64, dt: f64, rng: &mut dyn vesselsim_core::rand_core::RngCore) {
        if dt != self.step {
            self.coefficients = [self.speed_process.coefficients(dt), self.direction_process.coefficients(dt)];
            self.step = dt;
        }
        let [(a, b), (ab, bb)] = self.coefficients;
        let (n_speed, n_direction) = standard_normal_pair(rng);
        let x = self.speed - self.mean_speed;
        let v_star = self.mean_speed + a * x + b * n_speed;
        self.speed = limit(self.limiter, self.speed, v_star, self.limits[0], self.limits[1]);
        let xb = wrap(self.direction - self.mean_direction);
        self.direction = wrap(self.mean_direction + ab * xb + bb * n_direction);
        let (s, c) = vesselsim_core::lanes::sin_cos_one(self.direction);
        self.ned = [self.speed * c, self.speed * s];
    }

    #[inline]
    fn add_loads(&self, _t: f64, _eta: &[f64; 6], _nu: &[f64; 6], loads: &mut Loads) {
        loads.current_ned[0] += self.ned[0];
        loads.current_ned[1] += self.ned[1];
    }

    /// The current is constant in time and space, or held by its process over a step.
    fn loads_vary_within_step(&self) -> bool {
        false
    }

    fn recorded(&self, _t: f64, _eta: &[f64; 6], out: &mut Vec<(String, f64)>) {
        out.push(("current.speed".into(), self.speed));
        out.push(("current.direction".into(), self.direction));
    }

    fn boxed_clone(&self) -> Box<dyn Disturbance> {
        Box::new(*self)
    }
}

#[cfg(test)]
mod gauss_markov_tests {
    use super::*;
    use vesselsim_core::rng::vessel_rng;

    #[test]
    fn a_normal_pair_is_two_independent_standard_normals() {
        let mut rng = vessel_rng(11, 0, 0);
        let n = 200_000;
        let (mut sa, mut sb, mut saa, mut sbb, mut sab) = (0.0, 0.0, 0.0, 0.0, 0.0);
        for _ in 0..n {
            let (a, b) = standard_normal_pair(&mut rng);
            (sa, sb, saa, sbb, sab) = (sa + a, sb + b, saa + a * a, sbb + b * b, sab + a * b);
        }
        let nf = n as f64;
        // 5 standard errors: mean 1/√n, variance √(2/n), correlation 1/√n
        let se = 1.0 / nf.sqrt();
        for (mean, var) in [(sa / nf, saa / nf), (sb / nf, sbb / nf)] {
            assert!(mean.abs() < 5.0 * se && (var - 1.0).abs() < 5.0 * 2f64.sqrt() * se, "{mean} {var}");
        }
        assert!((sab / nf).abs() < 5.0 * se, "correlation {}", sab / nf);
    }

    #[test]
    fn discretisation_spot_values() {
        let rows = [
            (0.01, 0.1, 0.1, 0.999000499833375, 4.46990081843761e-3),
            (0.01, 0.1, 1.0, 0.990049833749168, 0.0140717186914907),
            (0.01, 0.1, 10.0, 0.90483741803596, 0.0425757262911648),
            (0.001, 0.05, 1.0, 0.999000499833375, 2.2349504092188e-3),
        ];
        for (mu, sigma, h, a, b) in rows {
            let (ga, gb) = GaussMarkov { mu, sigma }.coefficients(h);
            assert!((ga / a - 1.0).abs() < 1e-12 && (gb / b - 1.0).abs() < 1e-12, "{mu} {sigma} {h}");
        }
        let (_, b) = GaussMarkov { mu: 0.0, sigma: 1e-2 }.coefficients(1.0); // q = 1e-4
        assert!((b - 0.01).abs() < 1e-15);
        assert!((limit(Limiter::Reflect, 0.98, 1.03, 0.0, 1.0) - 0.93).abs() < 1e-15);
        assert_eq!(limit(Limiter::Clamp, 0.98, 1.03, 0.0, 1.0), 1.0);
    }

    #[test]
    fn stationary_mean_and_variance_match_theory() {
        // M independent processes (one RNG stream each) started at x = 0; after K steps
        // E x = 0 and Var x = σ²(1 − a^{2K}) exactly. The ensemble estimates have standard errors
        // σ_x/√M (mean) and Var·√(2/M) (variance, Gaussian); the test allows 5 standard errors.
        let (mu, sigma) = (0.2, 0.3);
        let m = 4000usize;
        for h in [0.01, 0.1, 1.0] {
            let p = GaussMarkov { mu, sigma };
            let (a, b) = p.coefficients(h);
            let k = (20.0 / h) as usize; // 20 s: a^{2K} = e^{-8}
            let var = sigma * sigma * (1.0 - a.powi(2 * k as i32));
            let (mut s1, mut s2) = (0.0, 0.0);
            for i in 0..m {
                let mut rng = vessel_rng(7, 0, i as u64);
                let mut x = 0.0;
                for _ in 0..k {
                    x = a * x + b * standard_normal(&mut rng);
                }
                s1 += x;
                s2 += x * x;
            }
            let mean = s1 / m as f64;
            let sample_var = s2 / m as f64 - mean * mean;
            assert!(mean.abs() < 5.0 * var.sqrt() / (m as f64).sqrt(), "h {h}: mean {mean}");
            assert!((sample_var - var).abs() < 5.0 * var * (2.0 / m as f64).sqrt(), "h {h}: var {sample_var} vs {var}");
        }
    }

    #[test]
    fn limits_hold_and_streams_are_independent() {
        let c = GaussMarkovCurrent::new(
            0.5,
            0.3,
            GaussMarkov { mu: 0.0, sigma: 0.05 },
            GaussMarkov { mu: 0.01, sigma: 0.1 },
            [0.3, 0.7],
            Limiter::Reflect,
        )
        .unwrap();
        let (mut a, mut b) = (c, c);
        let (mut ra, mut rb) = (vessel_rng(1, 0, 0), vessel_rng(1, 0, 1));
        let mut differ = false;
        for k in 0..20000 {
            a.advance(k as f64, 1.0, &mut ra);
            b.advance(k as f64, 1.0, &mut rb);
            let (va, da) = a.value();
            assert!((0.3..=0.7).contains(&va), "speed {va}");
            assert!(da > -std::f64::consts::PI && da <= std::f64::consts::PI);
            differ |= va != b.value().0;
        }
        assert!(differ);
        assert!(GaussMarkovCurrent::new(
            0.9,
            0.0,
            GaussMarkov { mu: 0.0, sigma: 0.1 },
            GaussMarkov { mu: 0.0, sigma: 0.0 },
            [0.0, 0.5],
            Limiter::Reflect
        )
        .is_err());
    }
}

/// NED velocity of a 3-D current of speed V_c oriented by the angle of attack α (about y) and the
/// sideslip β (about z) (environment.md §7.2, F94 eqs. 3.115–3.121):
/// [V_c cos α cos β, V_c sin β, V_c sin α cos β] (m/s, w positive down).
pub fn current_3d_ned(speed: f64, alpha: f64, beta: f64) -> [f64; 3] {
    [speed * alpha.cos() * beta.cos(), speed * beta.sin(), speed * alpha.sin() * beta.cos()]
}

/// Current speed averaged over the draft T (m) for the 1/7 power-law profile
/// V_z = v₀((d − z)/d)^{1/7} in depth d (m): V_c = v₀ (7/8)(d/T)[1 − ((d − T)/d)^{8/7}] (§7.3).
pub fn draft_average_power_law(v0: f64, depth: f64, draft: f64) -> f64 {
    v0 * (7.0 / 8.0) * (depth / draft) * (1.0 - ((depth - draft) / depth).powf(8.0 / 7.0))
}

/// Draft average of the linear wind-driven profile V_z = v₀(d₀ − z)/d₀ (z ≤ d₀):
/// V_c = v₀ (1 − T/(2d₀)) (§7.3).
pub fn draft_average_linear(v0: f64, d0: f64, draft: f64) -> f64 {
    v0 * (1.0 - draft / (2.0 * d0))
}

#[cfg(test)]
mod current_3d_tests {
    use super::*;
    use vesselsim_core::kinematics::rzyx;
    use vesselsim_core::nalgebra::Vector3;

    #[test]
    fn spot_values() {
        let d = std::f64::consts::PI / 180.0;
        let n = current_3d_ned(0.5, 10.0 * d, 30.0 * d);
        assert!(
            (n[0] - 0.426434265976222).abs() < 1e-14
                && (n[1] - 0.25).abs() < 1e-15
                && (n[2] - 0.0751918665902176).abs() < 1e-14
        );
        let b = rzyx(5.0 * d, -3.0 * d, 45.0 * d).transpose() * Vector3::from(n);
        assert!(
            (b[0] - 0.481590985784894).abs() < 1e-14
                && (b[1] - -0.119920461777258).abs() < 1e-14
                && (b[2] - 0.0607388282555972).abs() < 1e-14
        );
        assert!((draft_average_power_law(1.0, 100.0, 10.0) - 0.992643007151215).abs() < 1e-14);
        assert!((draft_average_linear(0.3, 50.0, 10.0) - 0.27).abs() < 1e-15);
    }
}
