//! Integrators for systems of ordinary differential equations
//! `x' = f(t, x)`, usable on their own.
//!
//! - [`Rk4`]: classical fourth-order Runge-Kutta with a fixed step, for hot
//!   loops (the formation problem runs it at every evaluation). A callback
//!   after each step sees the state and may stop the integration.
//! - [`Dopri5`]: the adaptive Dormand-Prince 5(4) pair, with error control,
//!   an automatic initial step and dense output; the check on the fixed-step
//!   results, and the integrator for accuracy that matters more than speed.
//!
//! States are nalgebra [`SVector`]s, statically sized, so a step allocates
//! nothing. Both integrators are generic over the float type (`f32` or
//! `f64`, anything [`RealField`]) and integrate backwards when `t1 < t0`.
//!
//! ```
//! use hpsoga::integrate::{Dopri5, Rk4};
//! use nalgebra::Vector2;
//!
//! // The harmonic oscillator x'' = -x, as a first-order system.
//! let oscillator = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -x[0]);
//! let x0 = Vector2::new(1.0, 0.0);
//! let t1 = std::f64::consts::PI;
//!
//! let fixed = Rk4::new(200)?.integrate(&oscillator, 0.0, &x0, t1)?;
//! assert!((fixed - Vector2::new(-1.0, 0.0)).norm() < 1e-7);
//!
//! let adaptive = Dopri5::new(1e-10, 1e-10)?.integrate(&oscillator, 0.0, &x0, t1)?;
//! assert!((adaptive.state - Vector2::new(-1.0, 0.0)).norm() < 1e-8);
//! # Ok::<(), hpsoga::Error>(())
//! ```

mod dopri5;
mod error;
pub mod reference;
mod rk4;

pub use dopri5::{Dopri5, Dopri5Solution, Dopri5Step};
pub use error::{Error, Result};
pub use nalgebra::{RealField, SVector};
pub use rk4::{Rk4, Rk4Outcome};

/// The right-hand side `f(t, x)` of `x' = f(t, x)` for a state of `N`
/// components of type `T`.
///
/// Any `Fn(T, &SVector<T, N>) -> SVector<T, N>` closure is a system. A
/// right-hand side that cannot be evaluated (a singularity) may return NaN
/// or infinite components: the integrators turn them into
/// [`Error::NonFiniteDerivative`], never a NaN result.
///
/// ```
/// use hpsoga::integrate::{OdeSystem, SVector};
///
/// /// Exponential decay x' = -k x.
/// struct Decay { k: f64 }
///
/// impl OdeSystem<f64, 1> for Decay {
///     fn derivative(&self, _t: f64, x: &SVector<f64, 1>) -> SVector<f64, 1> {
///         x * -self.k
///     }
/// }
/// let d = Decay { k: 2.0 };
/// assert_eq!(d.derivative(0.0, &SVector::from([1.5]))[0], -3.0);
/// ```
pub trait OdeSystem<T: RealField + Copy, const N: usize> {
    /// The derivative of the state `x` at time `t`.
    fn derivative(&self, t: T, x: &SVector<T, N>) -> SVector<T, N>;
}

impl<T, const N: usize, F> OdeSystem<T, N> for F
where
    T: RealField + Copy,
    F: Fn(T, &SVector<T, N>) -> SVector<T, N>,
{
    fn derivative(&self, t: T, x: &SVector<T, N>) -> SVector<T, N> {
        self(t, x)
    }
}

/// `T` from an `f64` constant.
#[inline(always)]
pub(crate) fn c<T: RealField + Copy>(v: f64) -> T {
    nalgebra::convert(v)
}

/// `T` as an `f64`, for error messages.
pub(crate) fn to_f64<T: RealField + Copy>(v: T) -> f64 {
    v.to_subset().unwrap_or(f64::NAN)
}

pub(crate) fn all_finite<T: RealField + Copy, const N: usize>(x: &SVector<T, N>) -> bool {
    x.iter().all(|v| v.is_finite())
}

/// Checks the inputs every integration shares.
pub(crate) fn check_inputs<T: RealField + Copy, const N: usize>(
    t0: T,
    x0: &SVector<T, N>,
    t1: T,
) -> Result<()> {
    for (what, t) in [("t0", t0), ("t1", t1)] {
        if !t.is_finite() {
            return Err(Error::NonFiniteInput {
                what,
                index: 0,
                value: to_f64(t),
            });
        }
    }
    if let Some((index, v)) = x0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return Err(Error::NonFiniteInput {
            what: "initial state",
            index,
            value: to_f64(*v),
        });
    }
    Ok(())
}

/// Evaluates the right-hand side and refuses a non-finite result.
#[inline]
pub(crate) fn checked_derivative<T, S, const N: usize>(
    system: &S,
    t: T,
    x: &SVector<T, N>,
) -> Result<SVector<T, N>>
where
    T: RealField + Copy,
    S: OdeSystem<T, N> + ?Sized,
{
    let d = system.derivative(t, x);
    if all_finite(&d) {
        Ok(d)
    } else {
        Err(Error::NonFiniteDerivative { t: to_f64(t) })
    }
}
