use std::ops::ControlFlow;

use super::error::{Error, Result};

use super::{OdeSystem, RealField, SVector, c, check_inputs, checked_derivative};

/// Classical fourth-order Runge-Kutta with a fixed step.
///
/// Integrates over `[t0, t1]` in a fixed number of equal steps (backwards
/// when `t1 < t0`). Each step costs four evaluations of the right-hand side
/// and allocates nothing.
///
/// ```
/// use hpsoga::integrate::Rk4;
/// use nalgebra::Vector1;
///
/// // x' = 3 t^2 is integrated exactly: RK4 is Simpson's rule on it.
/// let x = Rk4::new(3)?.integrate(&|t: f64, _: &Vector1<f64>| Vector1::new(3.0 * t * t), 0.0, &Vector1::new(0.0), 2.0)?;
/// assert!((x[0] - 8.0).abs() < 1e-12);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Rk4 {
    steps: usize,
}

/// How an [`Rk4::integrate_with`] run ended.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rk4Outcome<T: RealField + Copy, const N: usize> {
    /// Time reached: `t1`, or where the callback stopped it.
    pub t: T,
    /// State at `t`.
    pub state: SVector<T, N>,
    /// Steps taken.
    pub steps: usize,
    /// Whether the callback stopped the integration before `t1`.
    pub stopped: bool,
}

impl Rk4 {
    /// An integrator taking `steps` equal steps over the interval.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for zero steps.
    pub fn new(steps: usize) -> Result<Self> {
        if steps == 0 {
            return Err(Error::setting("steps", 0, "at least 1 step"));
        }
        Ok(Rk4 { steps })
    }

    /// The number of steps.
    pub fn steps(&self) -> usize {
        self.steps
    }

    /// One classical RK4 step of size `h` from `(t, x)`, with no checks:
    /// the building block for hot loops that check what they need
    /// themselves.
    ///
    /// ```
    /// use hpsoga::integrate::Rk4;
    /// use nalgebra::Vector1;
    /// let x = Rk4::step(&|_t: f64, x: &Vector1<f64>| -x, 0.0, &Vector1::new(1.0), 0.1);
    /// // The Taylor series of exp(-0.1) to fourth order.
    /// let h: f64 = 0.1;
    /// assert!((x[0] - (1.0 - h + h * h / 2.0 - h.powi(3) / 6.0 + h.powi(4) / 24.0)).abs() < 1e-15);
    /// ```
    #[inline]
    pub fn step<T, S, const N: usize>(system: &S, t: T, x: &SVector<T, N>, h: T) -> SVector<T, N>
    where
        T: RealField + Copy,
        S: OdeSystem<T, N> + ?Sized,
    {
        let step = rk4_step(
            |t, x| Ok::<_, std::convert::Infallible>(system.derivative(t, x)),
            t,
            x,
            h,
        );
        match step {
            Ok(x) => x,
            Err(never) => match never {},
        }
    }

    /// The state at `t1`, starting from `x0` at `t0`.
    ///
    /// # Errors
    /// [`Error::NonFiniteInput`] for a NaN or infinite time or initial
    /// state; [`Error::NonFiniteDerivative`] (with its time) when the
    /// right-hand side returns a NaN or infinite value.
    pub fn integrate<T, S, const N: usize>(
        &self,
        system: &S,
        t0: T,
        x0: &SVector<T, N>,
        t1: T,
    ) -> Result<SVector<T, N>>
    where
        T: RealField + Copy,
        S: OdeSystem<T, N> + ?Sized,
    {
        self.integrate_with(system, t0, x0, t1, |_, _| ControlFlow::Continue(()))
            .map(|o| o.state)
    }

    /// As [`integrate`](Self::integrate), calling `after_step(t, x)` after
    /// every step; returning [`ControlFlow::Break`] ends the integration there.
    ///
    /// ```
    /// use std::ops::ControlFlow;
    /// use hpsoga::integrate::Rk4;
    /// use nalgebra::Vector1;
    /// // Stop the first time x' = 1 carries x past 0.5.
    /// let out = Rk4::new(10)?.integrate_with(
    ///     &|_t: f64, _x: &Vector1<f64>| Vector1::new(1.0),
    ///     0.0, &Vector1::new(0.0), 1.0,
    ///     |_t, x| if x[0] > 0.5 { ControlFlow::Break(()) } else { ControlFlow::Continue(()) },
    /// )?;
    /// assert!(out.stopped);
    /// assert_eq!(out.steps, 6);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`integrate`](Self::integrate).
    pub fn integrate_with<T, S, F, const N: usize>(
        &self,
        system: &S,
        t0: T,
        x0: &SVector<T, N>,
        t1: T,
        mut after_step: F,
    ) -> Result<Rk4Outcome<T, N>>
    where
        T: RealField + Copy,
        S: OdeSystem<T, N> + ?Sized,
        F: FnMut(T, &SVector<T, N>) -> ControlFlow<()>,
    {
        check_inputs(t0, x0, t1)?;
        let n: T = c(self.steps as f64);
        let h = (t1 - t0) / n;
        let mut x = *x0;
        for i in 0..self.steps {
            // t from the step index, not by accumulation: no drift, and the
            // last step ends exactly at t1.
            let t = t0 + h * c::<T>(i as f64);
            x = rk4_step(|t, x| checked_derivative(system, t, x), t, &x, h)?;
            let t_next = if i + 1 == self.steps {
                t1
            } else {
                t0 + h * c::<T>((i + 1) as f64)
            };
            if after_step(t_next, &x).is_break() {
                return Ok(Rk4Outcome {
                    t: t_next,
                    state: x,
                    steps: i + 1,
                    stopped: i + 1 < self.steps,
                });
            }
        }
        Ok(Rk4Outcome {
            t: t1,
            state: x,
            steps: self.steps,
            stopped: false,
        })
    }
}

/// The classical tableau, once for both the unchecked step and the checked
/// integration: `f` may refuse a stage, and the refusal ends the step.
#[inline(always)]
fn rk4_step<T, E, F, const N: usize>(
    mut f: F,
    t: T,
    x: &SVector<T, N>,
    h: T,
) -> std::result::Result<SVector<T, N>, E>
where
    T: RealField + Copy,
    F: FnMut(T, &SVector<T, N>) -> std::result::Result<SVector<T, N>, E>,
{
    let half: T = c(0.5);
    let sixth: T = c(1.0 / 6.0);
    let two: T = c(2.0);
    let k1 = f(t, x)?;
    let k2 = f(t + half * h, &(x + k1 * (half * h)))?;
    let k3 = f(t + half * h, &(x + k2 * (half * h)))?;
    let k4 = f(t + h, &(x + k3 * h))?;
    Ok(x + (k1 + (k2 + k3) * two + k4) * (h * sixth))
}
