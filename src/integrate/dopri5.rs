use std::ops::ControlFlow;

use super::error::{Error, Result};

use super::{
    OdeSystem, RealField, SVector, all_finite, c, check_inputs, checked_derivative, to_f64,
};

// The Dormand-Prince 5(4) tableau (Dormand and Prince 1980; Hairer, Norsett
// and Wanner, Solving ODEs I, Table II.5.2), the error weights (the fifth-
// minus the fourth-order weights) and the coefficients of its continuous
// extension (Hairer's DOPRI5 code, `contd5`).
const C2: f64 = 1.0 / 5.0;
const C3: f64 = 3.0 / 10.0;
const C4: f64 = 4.0 / 5.0;
const C5: f64 = 8.0 / 9.0;
const A21: f64 = 1.0 / 5.0;
const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;
const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;
const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;
const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;
const A71: f64 = 35.0 / 384.0;
const A73: f64 = 500.0 / 1113.0;
const A74: f64 = 125.0 / 192.0;
const A75: f64 = -2187.0 / 6784.0;
const A76: f64 = 11.0 / 84.0;
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// `x + h sum(a_i k_i)`, the stage arithmetic of an explicit Runge-Kutta
/// method, in place on a copy of `x`.
#[inline(always)]
fn combine<T: RealField + Copy, const N: usize>(
    x: &SVector<T, N>,
    h: T,
    terms: &[(f64, &SVector<T, N>)],
) -> SVector<T, N> {
    let mut out = *x;
    for &(a, k) in terms {
        out.axpy(h * c::<T>(a), k, T::one());
    }
    out
}

/// The adaptive Dormand-Prince 5(4) method with error control and dense
/// output, after Hairer's DOPRI5.
///
/// Each step advances with the fifth-order solution and estimates its error
/// from the embedded fourth-order one, in the mixed norm
/// `sqrt(mean((err_i / (atol_i + rtol_i max(|x_i|, |x_new_i|)))^2))`; a step
/// is accepted when that is at most 1. The last stage of a step is the first
/// of the next (FSAL), so an accepted step costs six evaluations. The step
/// size follows Hairer's PI controller (Gustafsson's), with safety factor,
/// growth limits and a maximum step; the first step is chosen automatically
/// (Hairer, Norsett and Wanner, Solving ODEs I, II.4) unless set. Backward
/// integration (`t1 < t0`) works.
///
/// ```
/// use hpsoga::integrate::Dopri5;
/// use nalgebra::Vector1;
///
/// let decay = |_t: f64, x: &Vector1<f64>| -x;
/// let sol = Dopri5::new(1e-9, 1e-12)?.integrate(&decay, 0.0, &Vector1::new(1.0), 5.0)?;
/// assert!((sol.state[0] - (-5.0f64).exp()).abs() < 1e-9);
/// assert_eq!(sol.evaluations, 6 * (sol.accepted + sol.rejected) + 2);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Dopri5<T: RealField + Copy> {
    rtol: Vec<T>,
    atol: Vec<T>,
    safety: T,
    min_factor: T,
    max_factor: T,
    beta: T,
    max_steps: usize,
    min_step: T,
    max_step: Option<T>,
    initial_step: Option<T>,
}

/// The result of a [`Dopri5`] integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Dopri5Solution<T: RealField + Copy, const N: usize> {
    /// Time reached: `t1`, or where the callback stopped it.
    pub t: T,
    /// State at `t`.
    pub state: SVector<T, N>,
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations of the right-hand side.
    pub evaluations: usize,
    /// Whether the callback stopped the integration before `t1`.
    pub stopped: bool,
}

/// One accepted step, as a callback of [`Dopri5::integrate_with`] sees it,
/// with the method's continuous extension over the step.
#[derive(Debug, Clone, Copy)]
pub struct Dopri5Step<T: RealField + Copy, const N: usize> {
    t_start: T,
    h: T,
    t_end: T,
    dense: [SVector<T, N>; 5],
}

impl<T: RealField + Copy, const N: usize> Dopri5Step<T, N> {
    /// Where the step began.
    pub fn t_start(&self) -> T {
        self.t_start
    }

    /// Where it ended.
    pub fn t_end(&self) -> T {
        self.t_end
    }

    /// The state at the start of the step.
    pub fn start_state(&self) -> SVector<T, N> {
        self.dense[0]
    }

    /// The state at the end of the step.
    pub fn end_state(&self) -> SVector<T, N> {
        self.dense[0] + self.dense[1]
    }

    /// The state at any `t` inside the step, by the method's fourth-order
    /// continuous extension (exact at both ends). A `t` outside the step is
    /// extrapolated.
    pub fn interpolate(&self, t: T) -> SVector<T, N> {
        let theta = (t - self.t_start) / self.h;
        let theta1 = T::one() - theta;
        let [r1, r2, r3, r4, r5] = &self.dense;
        r1 + (r2 + (r3 + (r4 + r5 * theta1) * theta) * theta1) * theta
    }
}

impl<T: RealField + Copy> Dopri5<T> {
    /// An integrator with the same relative and absolute tolerance for
    /// every component, and Hairer's defaults for the rest: safety factor
    /// 0.9, step growth between 0.2 and 10 times, PI coefficient 0.04,
    /// at most 100,000 steps.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a tolerance that is not finite and
    /// positive.
    pub fn new(rtol: T, atol: T) -> Result<Self> {
        Self::with_tolerances(vec![rtol], vec![atol])
    }

    /// An integrator with a tolerance per component: each of `rtol` and
    /// `atol` holds either one value for every component or one value per
    /// component (checked against the state's size when integrating).
    ///
    /// ```
    /// use hpsoga::integrate::Dopri5;
    /// use nalgebra::Vector2;
    /// // A position in metres and a velocity in metres per second.
    /// let dp = Dopri5::with_tolerances(vec![1e-8], vec![1e-3, 1e-6])?;
    /// let fall = |_t: f64, x: &Vector2<f64>| Vector2::new(x[1], -9.81);
    /// let s = dp.integrate(&fall, 0.0, &Vector2::new(100.0, 0.0), 2.0)?;
    /// assert!((s.state[0] - (100.0 - 0.5 * 9.81 * 4.0)).abs() < 1e-9);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a tolerance that is not finite and
    /// positive, or for an empty list.
    pub fn with_tolerances(rtol: Vec<T>, atol: Vec<T>) -> Result<Self> {
        for (name, tol) in [("rtol", &rtol), ("atol", &atol)] {
            if tol.is_empty() {
                return Err(Error::setting(
                    name,
                    "[]",
                    "one tolerance, or one per component",
                ));
            }
            if let Some(bad) = tol.iter().find(|v| !(v.is_finite() && **v > T::zero())) {
                return Err(Error::setting(name, to_f64(*bad), "a finite tolerance > 0"));
            }
        }
        Ok(Dopri5 {
            rtol,
            atol,
            safety: c(0.9),
            min_factor: c(0.2),
            max_factor: c(10.0),
            beta: c(0.04),
            max_steps: 100_000,
            min_step: T::zero(),
            max_step: None,
            initial_step: None,
        })
    }

    /// Safety factor on the predicted step, in (0, 1). Default 0.9.
    #[must_use]
    pub fn safety(mut self, safety: T) -> Self {
        self.safety = safety;
        self
    }

    /// Smallest and largest ratio of one step to the last, `0 < min <= 1 <= max`.
    /// Default 0.2 and 10.
    #[must_use]
    pub fn step_factors(mut self, min: T, max: T) -> Self {
        self.min_factor = min;
        self.max_factor = max;
        self
    }

    /// The PI controller's coefficient on the last error, in [0, 0.2];
    /// 0 gives the classical I controller. Default 0.04.
    #[must_use]
    pub fn pi_beta(mut self, beta: T) -> Self {
        self.beta = beta;
        self
    }

    /// Most steps (accepted and rejected) before
    /// [`Error::MaxStepsReached`]. Default 100,000.
    #[must_use]
    pub fn max_steps(mut self, n: usize) -> Self {
        self.max_steps = n;
        self
    }

    /// Smallest step magnitude before [`Error::StepSizeUnderflow`]. Default
    /// 0: only the float resolution at the current time limits it.
    #[must_use]
    pub fn min_step(mut self, h: T) -> Self {
        self.min_step = h;
        self
    }

    /// Largest step magnitude. Default: the whole interval.
    #[must_use]
    pub fn max_step(mut self, h: T) -> Self {
        self.max_step = Some(h);
        self
    }

    /// The first step's magnitude, instead of the automatic choice.
    #[must_use]
    pub fn initial_step(mut self, h: T) -> Self {
        self.initial_step = Some(h);
        self
    }

    fn validate(&self, components: usize) -> Result<()> {
        for (what, tol) in [("rtol", &self.rtol), ("atol", &self.atol)] {
            if tol.len() != 1 && tol.len() != components {
                return Err(Error::LengthMismatch {
                    what,
                    actual: tol.len(),
                    expected: components,
                });
            }
        }
        let zero = T::zero();
        let one = T::one();
        let bad = |name, v: T, expected| Err(Error::setting(name, to_f64(v), expected));
        if !(self.safety > zero && self.safety < one) {
            return bad("safety", self.safety, "a factor in (0, 1)");
        }
        if !(self.min_factor > zero && self.min_factor <= one) {
            return bad("min step factor", self.min_factor, "a factor in (0, 1]");
        }
        if !(self.max_factor >= one && self.max_factor.is_finite()) {
            return bad("max step factor", self.max_factor, "a finite factor >= 1");
        }
        if !(self.beta >= zero && self.beta <= c(0.2)) {
            return bad("pi_beta", self.beta, "a coefficient in [0, 0.2]");
        }
        if self.max_steps == 0 {
            return Err(Error::setting("max_steps", 0, "at least 1 step"));
        }
        if !(self.min_step >= zero && self.min_step.is_finite()) {
            return bad("min_step", self.min_step, "a finite step >= 0");
        }
        for (name, h) in [
            ("max_step", self.max_step),
            ("initial_step", self.initial_step),
        ] {
            if let Some(h) = h
                && !(h > zero && h.is_finite())
            {
                return bad(name, h, "a finite step > 0");
            }
        }
        Ok(())
    }

    /// The error scale `atol_i + rtol_i max(|x_i|, |y_i|)`.
    fn scale<const N: usize>(&self, x: &SVector<T, N>, y: &SVector<T, N>) -> SVector<T, N> {
        let pick = |tol: &[T], i: usize| if tol.len() == 1 { tol[0] } else { tol[i] };
        SVector::from_fn(|i, _| {
            pick(&self.atol, i) + pick(&self.rtol, i) * x[i].abs().max(y[i].abs())
        })
    }

    /// The automatic first step (Hairer, Norsett and Wanner, Solving ODEs
    /// I, II.4): one explicit Euler step estimates the second derivative,
    /// and the step is chosen so that a fifth-order local error would meet
    /// the tolerance. Costs one evaluation.
    fn initial_step_size<const N: usize, S>(
        &self,
        system: &S,
        t0: T,
        x0: &SVector<T, N>,
        f0: &SVector<T, N>,
        direction: T,
        h_max: T,
    ) -> Result<T>
    where
        S: OdeSystem<T, N> + ?Sized,
    {
        let sk = self.scale(x0, x0);
        let dnf = f0.component_div(&sk).norm_squared();
        let dny = x0.component_div(&sk).norm_squared();
        let tiny: T = c(1e-10);
        let mut h: T = if dnf <= tiny || dny <= tiny {
            c(1e-6)
        } else {
            (dny / dnf).sqrt() * c(0.01)
        };
        h = h.min(h_max);
        let x1 = x0 + f0 * (h * direction);
        let f1 = checked_derivative(system, t0 + h * direction, &x1)?;
        let der2 = (f1 - f0).component_div(&sk).norm() / h;
        let der12 = der2.abs().max(dnf.sqrt());
        let h1: T = if der12 <= c(1e-15) {
            (h * c(1e-3)).max(c(1e-6))
        } else {
            (c::<T>(0.01) / der12).powf(c(0.2))
        };
        Ok((h * c(100.0)).min(h1).min(h_max))
    }

    /// The state at `t1`, starting from `x0` at `t0`, with the step counts.
    ///
    /// # Errors
    /// [`Error::NonFiniteInput`] for a NaN or infinite time or initial
    /// state; [`Error::InvalidSetting`] for a bad setting;
    /// [`Error::NonFiniteDerivative`], [`Error::StepSizeUnderflow`] or
    /// [`Error::MaxStepsReached`], each with the time it happened at.
    pub fn integrate<const N: usize, S>(
        &self,
        system: &S,
        t0: T,
        x0: &SVector<T, N>,
        t1: T,
    ) -> Result<Dopri5Solution<T, N>>
    where
        S: OdeSystem<T, N> + ?Sized,
    {
        self.integrate_with(system, t0, x0, t1, |_| ControlFlow::Continue(()))
    }

    /// The states at each of `times` (which must run monotonically away
    /// from `t0`), by dense output: the integration runs to the last time
    /// and never steps to the output times, so asking for more of them
    /// costs no evaluation.
    ///
    /// ```
    /// use hpsoga::integrate::Dopri5;
    /// use nalgebra::Vector1;
    /// let grow = |_t: f64, x: &Vector1<f64>| *x;
    /// let times = [0.25, 0.5, 1.0];
    /// let (states, _solution) = Dopri5::new(1e-10, 1e-10)?.integrate_dense(&grow, 0.0, &Vector1::new(1.0), &times)?;
    /// for (t, x) in times.iter().zip(&states) {
    ///     assert!((x[0] - t.exp()).abs() < 1e-8);
    /// }
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// As [`integrate`](Self::integrate); [`Error::InvalidSetting`] for
    /// times that are empty, not finite or not monotone away from `t0`.
    pub fn integrate_dense<const N: usize, S>(
        &self,
        system: &S,
        t0: T,
        x0: &SVector<T, N>,
        times: &[T],
    ) -> Result<(Vec<SVector<T, N>>, Dopri5Solution<T, N>)>
    where
        S: OdeSystem<T, N> + ?Sized,
    {
        let Some(&t_last) = times.last() else {
            return Err(Error::setting("times", "[]", "at least one output time"));
        };
        let direction = if t_last >= t0 { T::one() } else { -T::one() };
        let mut previous = t0;
        for &t in times {
            if !t.is_finite() || (t - previous) * direction < T::zero() {
                return Err(Error::setting(
                    "times",
                    to_f64(t),
                    "finite output times running monotonically away from t0",
                ));
            }
            previous = t;
        }
        let mut out = Vec::with_capacity(times.len());
        let mut next = 0;
        // Times at t0 itself come before any step.
        while next < times.len() && times[next] == t0 {
            out.push(*x0);
            next += 1;
        }
        let sol = self.integrate_with(system, t0, x0, t_last, |step| {
            while next < times.len() && (times[next] - step.t_end()) * direction <= T::zero() {
                out.push(if times[next] == step.t_end() {
                    step.end_state()
                } else {
                    step.interpolate(times[next])
                });
                next += 1;
            }
            ControlFlow::Continue(())
        })?;
        Ok((out, sol))
    }

    /// As [`integrate`](Self::integrate), calling `on_step` after every
    /// accepted step with the step and its continuous extension; returning
    /// [`ControlFlow::Break`] ends the integration at the end of that step.
    ///
    /// # Errors
    /// As [`integrate`](Self::integrate).
    pub fn integrate_with<const N: usize, S, F>(
        &self,
        system: &S,
        t0: T,
        x0: &SVector<T, N>,
        t1: T,
        mut on_step: F,
    ) -> Result<Dopri5Solution<T, N>>
    where
        S: OdeSystem<T, N> + ?Sized,
        F: FnMut(&Dopri5Step<T, N>) -> ControlFlow<()>,
    {
        self.validate(N)?;
        check_inputs(t0, x0, t1)?;
        let mut sol = Dopri5Solution {
            t: t0,
            state: *x0,
            accepted: 0,
            rejected: 0,
            evaluations: 0,
            stopped: false,
        };
        if t1 == t0 {
            return Ok(sol);
        }
        let direction = if t1 > t0 { T::one() } else { -T::one() };
        let h_max = self
            .max_step
            .unwrap_or((t1 - t0).abs())
            .min((t1 - t0).abs());

        let mut k1 = checked_derivative(system, t0, x0)?;
        sol.evaluations += 1;
        let mut h = match self.initial_step {
            Some(h) => h.min(h_max),
            None => {
                sol.evaluations += 1;
                self.initial_step_size(system, t0, x0, &k1, direction, h_max)?
            }
        } * direction;

        let expo1 = c::<T>(0.2) - self.beta * c(0.75);
        let inv_min = T::one() / self.min_factor;
        let inv_max = T::one() / self.max_factor;
        let mut fac_old: T = c(1e-4);
        let mut rejected_last = false;
        let (mut t, mut x) = (t0, *x0);
        loop {
            if sol.accepted + sol.rejected >= self.max_steps {
                return Err(Error::MaxStepsReached {
                    t: to_f64(t),
                    max_steps: self.max_steps,
                });
            }
            if h.abs() < self.min_step || h.abs() * c(0.1) <= t.abs() * T::default_epsilon() {
                return Err(Error::StepSizeUnderflow {
                    t: to_f64(t),
                    step: to_f64(h.abs()),
                    min_step: to_f64(self.min_step),
                });
            }
            let mut last = false;
            if (t + h * c(1.01) - t1) * direction > T::zero() {
                h = t1 - t;
                last = true;
            }

            let k2 = checked_derivative(system, t + h * c(C2), &combine(&x, h, &[(A21, &k1)]))?;
            let x3 = combine(&x, h, &[(A31, &k1), (A32, &k2)]);
            let k3 = checked_derivative(system, t + h * c(C3), &x3)?;
            let x4 = combine(&x, h, &[(A41, &k1), (A42, &k2), (A43, &k3)]);
            let k4 = checked_derivative(system, t + h * c(C4), &x4)?;
            let x5 = combine(&x, h, &[(A51, &k1), (A52, &k2), (A53, &k3), (A54, &k4)]);
            let k5 = checked_derivative(system, t + h * c(C5), &x5)?;
            let x6 = combine(
                &x,
                h,
                &[(A61, &k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
            );
            let k6 = checked_derivative(system, t + h, &x6)?;
            let y1 = combine(
                &x,
                h,
                &[(A71, &k1), (A73, &k3), (A74, &k4), (A75, &k5), (A76, &k6)],
            );
            let t_new = if last { t1 } else { t + h };
            let k7 = checked_derivative(system, t_new, &y1)?;
            sol.evaluations += 6;

            let zero = SVector::zeros();
            let err_vec = combine(
                &zero,
                h,
                &[
                    (E1, &k1),
                    (E3, &k3),
                    (E4, &k4),
                    (E5, &k5),
                    (E6, &k6),
                    (E7, &k7),
                ],
            );
            let sk = self.scale(&x, &y1);
            let err = (err_vec.component_div(&sk).norm_squared() / c(N.max(1) as f64)).sqrt();
            if !err.is_finite() || !all_finite(&y1) {
                return Err(Error::NonFiniteDerivative { t: to_f64(t_new) });
            }

            // Hairer's PI controller (Gustafsson 1991).
            let fac11 = err.powf(expo1);
            let fac = (fac11 / fac_old.powf(self.beta) / self.safety)
                .min(inv_min)
                .max(inv_max);
            let mut h_new = h / fac;

            if err <= T::one() {
                fac_old = err.max(c(1e-4));
                sol.accepted += 1;
                let ydiff = y1 - x;
                let bspl = k1 * h - ydiff;
                let step = Dopri5Step {
                    t_start: t,
                    h,
                    t_end: t_new,
                    dense: [
                        x,
                        ydiff,
                        bspl,
                        ydiff - k7 * h - bspl,
                        combine(
                            &zero,
                            h,
                            &[
                                (D1, &k1),
                                (D3, &k3),
                                (D4, &k4),
                                (D5, &k5),
                                (D6, &k6),
                                (D7, &k7),
                            ],
                        ),
                    ],
                };
                k1 = k7;
                x = y1;
                t = t_new;
                sol.t = t;
                sol.state = x;
                if on_step(&step).is_break() {
                    sol.stopped = !last;
                    return Ok(sol);
                }
                if last {
                    return Ok(sol);
                }
                if h_new.abs() > h_max {
                    h_new = h_max * direction;
                }
                if rejected_last {
                    h_new = h_new.abs().min(h.abs()) * direction;
                }
                rejected_last = false;
            } else {
                h_new = h / inv_min.min(fac11 / self.safety);
                rejected_last = true;
                sol.rejected += 1;
            }
            h = h_new;
        }
    }
}
