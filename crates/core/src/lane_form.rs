//! The lane form of a vessel model: its equations written once over [`Real`], so the same code
//! is the model's `f64` derivative and, over [`Lanes`], W vessels at once in a fleet.
//!
//! A model with a lane form names itself as its [`Vessel::Lanes`] and implements [`LaneForm`];
//! a model without one names [`NoLanes`], and its fleets step vessel by vessel.

use crate::lanes::{Isa, Lanes, Real};
use crate::vessel::{Loads, StateVector, Vessel};

/// The state vector of model `V` over `R` (`f64`: one vessel; [`Lanes`]: W vessels).
pub type StateOf<V, R> = <<V as Vessel>::State as StateVector>::Of<R>;
/// The input vector of model `V` over `R`.
pub type InputOf<V, R> = <<V as Vessel>::Input as StateVector>::Of<R>;

/// [`Loads`] over `R`: τ_env = [X Y Z K M N] in {b} (N, N·m) and the ocean current in {n} (m/s).
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct RealLoads<R> {
    /// Generalised environmental force in body axes.
    pub tau: [R; 6],
    /// Ocean-current velocity [north east down].
    pub current_ned: [R; 3],
}

impl RealLoads<f64> {
    /// The loads of one vessel; `None` for no loads and no current, so a model skips them.
    #[inline(always)]
    pub fn of(loads: &Loads) -> Option<RealLoads<f64>> {
        if *loads == Loads::ZERO {
            None
        } else {
            Some(RealLoads { tau: loads.tau, current_ned: loads.current_ned })
        }
    }
}

/// A model's equations over [`Real`]: the derivative and the domain check, reading the model's
/// coefficients in the form [`LaneForm::Coef`] (one value per coefficient for `f64`; one lane per
/// vessel, gathered once per chunk of W vessels, for [`Lanes`], so vessels of a fleet may have
/// different parameters).
///
/// Implementations mark every function `#[inline(always)]` (they are compiled inside the
/// instruction set's `#[target_feature]` wrapper) and write branches as masked selects.
pub trait LaneForm<V: Vessel>: 'static {
    /// Whether the model has a lane form (false only for [`NoLanes`]).
    const ACTIVE: bool;

    /// Whether a fleet's lane kernel inlines the derivative at every integrator stage (fastest
    /// for small models) or calls one copy per instruction set ([`crate::lanes::Isa::outline`]:
    /// for the large 6-DOF models, whose inlined copies would multiply the build time for a
    /// call's few nanoseconds). Default: inline.
    const INLINE: bool = true;

    /// The coefficients the equations read, over `R`.
    type Coef<R: Real>: Copy + Send + Sync;

    /// The coefficients of `models` (one per lane, exactly W of them) as lanes.
    fn coef<I: Isa>(isa: I, models: &[&V]) -> Self::Coef<Lanes<I>>;

    /// ẋ = f(t, x, u, loads), as [`Vessel::derivative`]; `loads` is `None` when no disturbance
    /// acts (the model then skips the current and the environmental forces).
    fn derivative<R: Real>(
        c: &Self::Coef<R>,
        t: f64,
        x: &StateOf<V, R>,
        u: &InputOf<V, R>,
        loads: Option<&RealLoads<R>>,
    ) -> StateOf<V, R>;

    /// Per lane: whether `x` is inside the model's domain with the water's velocity
    /// `current_ned` ([`Vessel::check_domain`] says why not). Default: a model whose domain is
    /// every finite state (true for every finite lane).
    #[inline(always)]
    fn in_domain<R: Real>(_c: &Self::Coef<R>, x: &StateOf<V, R>, _current_ned: &[R; 3]) -> R::Mask {
        let zero = x[0] * 0.0;
        zero.eq(zero)
    }

    /// (ψ, u, v) of every lane: the heading (rad) and the surge and sway velocity (m/s), as
    /// [`Vessel::eta`]`[5]`, [`Vessel::nu`]`[0]` and `[1]` give them — what a
    /// [`crate::flow_load::FlowLoad`] reads, so the fleet evaluates such loads (wind) in lanes.
    /// `None` (the default) if the state does not hold them; such loads are then evaluated vessel
    /// by vessel.
    #[inline(always)]
    fn heading_and_velocity<R: Real>(_x: &StateOf<V, R>) -> Option<[R; 3]> {
        None
    }

    /// Projection after each step, as [`Vessel::normalize`] (default: none).
    #[inline(always)]
    fn normalize<R: Real>(_c: &Self::Coef<R>, _x: &mut StateOf<V, R>) {}
}

/// Per lane: |cos θ| > [`crate::vessel::PITCH_SINGULARITY_COS`], the Euler-angle models' domain
/// (as [`crate::vessel::check_pitch`]).
#[inline(always)]
pub fn pitch_in_domain<R: Real>(theta: R) -> R::Mask {
    let (_, cth) = theta.sin_cos();
    theta.lit(crate::vessel::PITCH_SINGULARITY_COS).lt(cth.abs())
}

/// m v for a 3×3 matrix `m` stored row by row: ((m₀v₀ + m₁v₁) + m₂v₂, …).
#[inline(always)]
pub fn mat3_vec<R: Real>(m: &[R; 9], v: [R; 3]) -> [R; 3] {
    [
        m[0] * v[0] + m[1] * v[1] + m[2] * v[2],
        m[3] * v[0] + m[4] * v[1] + m[5] * v[2],
        m[6] * v[0] + m[7] * v[1] + m[8] * v[2],
    ]
}

/// m v for a 6×6 matrix `m` stored row by row (each row summed left to right).
#[inline(always)]
pub fn mat6_vec<R: Real>(m: &[R; 36], v: [R; 6]) -> [R; 6] {
    let row = |i: usize| {
        let r = &m[6 * i..6 * i + 6];
        r[0] * v[0] + r[1] * v[1] + r[2] * v[2] + r[3] * v[3] + r[4] * v[4] + r[5] * v[5]
    };
    [row(0), row(1), row(2), row(3), row(4), row(5)]
}

/// The rows of a 6×6 matrix, one after the other (the form [`mat6_vec`] reads).
pub fn rows6(m: &nalgebra::Matrix6<f64>) -> [f64; 36] {
    std::array::from_fn(|k| m[(k / 6, k % 6)])
}

/// The rows of a 3×3 matrix, one after the other (the form [`mat3_vec`] reads).
pub fn rows3(m: &nalgebra::Matrix3<f64>) -> [f64; 9] {
    std::array::from_fn(|k| m[(k / 3, k % 3)])
}

/// The lane form of a model that has none yet: its fleets step vessel by vessel.
#[derive(Clone, Copy, Debug)]
pub struct NoLanes;

impl<V: Vessel> LaneForm<V> for NoLanes {
    const ACTIVE: bool = false;
    type Coef<R: Real> = ();

    fn coef<I: Isa>(_isa: I, _models: &[&V]) {}

    fn derivative<R: Real>(
        _c: &(),
        _t: f64,
        _x: &StateOf<V, R>,
        _u: &InputOf<V, R>,
        _loads: Option<&RealLoads<R>>,
    ) -> StateOf<V, R> {
        unreachable!("a fleet steps a model without a lane form vessel by vessel (LaneForm::ACTIVE is false)")
    }

    fn in_domain<R: Real>(_c: &(), _x: &StateOf<V, R>, _current_ned: &[R; 3]) -> R::Mask {
        unreachable!("a fleet steps a model without a lane form vessel by vessel (LaneForm::ACTIVE is false)")
    }
}

/// Declares a model's coefficient struct for its [`LaneForm`]: `pub struct Name<R> { pub a: R, …,
/// pub m: [R; 9], … }` (scalar coefficients, then after a `;` fixed-size arrays such as matrices
/// stored row by row), `Name::<f64>::zeroed()` and `Name::<f64>::gather(isa, &[&Name<f64>])`,
/// which makes lane i hold the i-th model's values (a short list padded with its last).
#[macro_export]
macro_rules! lane_coefficients {
    (
        $(#[$meta:meta])*
        $vis:vis struct $Name:ident { $( $field:ident ),* $(,)? $( ; $( $afield:ident [$n:literal] ),* $(,)? )? }
    ) => {
        $(#[$meta])*
        #[derive(Clone, Copy, Debug, PartialEq)]
        #[allow(non_snake_case)]
        $vis struct $Name<R> {
            $( #[allow(missing_docs)] pub $field: R, )*
            $( $( #[allow(missing_docs)] pub $afield: [R; $n], )* )?
        }

        impl $Name<f64> {
            /// Every coefficient zero (a placeholder before a model fills in its own).
            pub fn zeroed() -> Self {
                $Name {
                    $( $field: 0.0, )*
                    $( $( $afield: [0.0; $n], )* )?
                }
            }

            /// [`Self::gather`] of the coefficients `coef` finds in each of `models` (1 to W
            /// models, e.g. a model's cached coefficients: `|m| &m.coef`).
            #[inline(always)]
            pub fn gather_of<I: $crate::lanes::Isa, M>(
                isa: I,
                models: &[&M],
                coef: impl Fn(&M) -> &$Name<f64>,
            ) -> $Name<$crate::lanes::Lanes<I>> {
                let n = models.len().min(8);
                let refs: [&$Name<f64>; 8] = std::array::from_fn(|i| coef(models[i.min(n - 1)]));
                Self::gather(isa, &refs[..n])
            }

            /// The coefficients of `models` as lanes: lane i holds `models[i]`'s (1 to W models;
            /// the last fills the lanes beyond).
            #[inline(always)]
            pub fn gather<I: $crate::lanes::Isa>(isa: I, models: &[&$Name<f64>]) -> $Name<$crate::lanes::Lanes<I>> {
                let mut a = [0.0f64; 8];
                let n = models.len().min(8);
                $Name {
                    $( $field: {
                        for (v, m) in a.iter_mut().zip(models) {
                            *v = m.$field;
                        }
                        $crate::lanes::Lanes::gather(isa, &a[..n])
                    }, )*
                    $( $( $afield: {
                        let mut out = [$crate::lanes::Lanes::splat(isa, 0.0); $n];
                        for (k, o) in out.iter_mut().enumerate() {
                            for (v, m) in a.iter_mut().zip(models) {
                                *v = m.$afield[k];
                            }
                            *o = $crate::lanes::Lanes::gather(isa, &a[..n]);
                        }
                        out
                    }, )* )?
                }
            }
        }
    };
}
