//! The epsilon-constrained comparison (Takahama and Sakai) and its
//! schedule: constraint violations up to a level that falls to zero count
//! as feasible.

use std::cmp::Ordering;

use crate::error::{Error, Result};
use crate::problem::Evaluation;

/// The settings of [`Ranking::Epsilon`](super::Ranking::Epsilon), and the
/// level it compares at.
///
/// Two evaluations whose violations are both at most the level `eps`
/// compare by objective, as if feasible; otherwise they compare by
/// violation, and equal violations by objective (the epsilon comparison of
/// Takahama and Sakai, "Constrained optimization by the epsilon
/// constrained differential evolution with gradient-based mutation and
/// feasible elites", IEEE CEC 2006). A point slightly outside the feasible
/// region with a good objective thus survives early on, where Deb's rules
/// would drop it for any feasible point.
///
/// The level follows the run: it starts at the violation of the member
/// at `initial_share` of the initial population ranked by violation
/// (Takahama and Sakai's `theta = 0.2 N`), and falls as
///
/// ```text
/// eps(t) = eps(0) (1 - t / until)^exponent   for t < until, else 0,
/// ```
///
/// with `t` the run's progress (the share of its evaluation or iteration
/// limit used). From `until` on, the comparison is Deb's feasibility rules.
/// The run's own best, its stop on a target and its migrants are always
/// judged at level 0: what the run reports is the best under the final
/// rule.
///
/// ```
/// use hpsoga::{EpsilonSchedule, Evaluation, Ranking};
/// use std::cmp::Ordering;
///
/// let schedule = EpsilonSchedule::new();
/// let close = Evaluation::new(1.0, 0.01);
/// let feasible = Evaluation::feasible(2.0);
/// // At level 0 (the setting as built), Deb's rules: feasible first ...
/// assert_eq!(Ranking::Epsilon(schedule).compare(&feasible, &close), Ordering::Less);
/// // ... at a level of 0.05, the closer objective wins.
/// let early = Ranking::Epsilon(schedule.at_level(0.05));
/// assert_eq!(early.compare(&close, &feasible), Ordering::Less);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct EpsilonSchedule {
    initial_share: f64,
    exponent: f64,
    until: f64,
    level: f64,
}

impl Default for EpsilonSchedule {
    fn default() -> Self {
        EpsilonSchedule {
            initial_share: 0.2,
            exponent: 5.0,
            until: 0.5,
            level: 0.0,
        }
    }
}

impl EpsilonSchedule {
    /// The default schedule, at level 0.
    pub fn new() -> Self {
        Self::default()
    }

    /// The share of the initial population (ranked by violation) whose
    /// violation is the first level, in [0, 1]: 0.2 by default.
    ///
    /// ```
    /// let s = hpsoga::EpsilonSchedule::new().initial_share(0.5);
    /// assert_eq!(s.get_initial_share(), 0.5);
    /// ```
    pub fn initial_share(mut self, share: f64) -> Self {
        self.initial_share = share;
        self
    }

    /// How fast the level falls (> 0): 5 by default.
    pub fn exponent(mut self, exponent: f64) -> Self {
        self.exponent = exponent;
        self
    }

    /// The share of the run after which the level is 0, in (0, 1]: 0.5 by
    /// default.
    pub fn until(mut self, share: f64) -> Self {
        self.until = share;
        self
    }

    /// See [`initial_share`](Self::initial_share).
    pub fn get_initial_share(&self) -> f64 {
        self.initial_share
    }

    /// See [`exponent`](Self::exponent).
    pub fn get_exponent(&self) -> f64 {
        self.exponent
    }

    /// See [`until`](Self::until).
    pub fn get_until(&self) -> f64 {
        self.until
    }

    /// The level it compares at now.
    pub fn level(&self) -> f64 {
        self.level
    }

    /// The same schedule comparing at `level` (what a run hands its engine
    /// each iteration; a level that is not a number >= 0 is 0).
    pub fn at_level(mut self, level: f64) -> Self {
        self.level = if level >= 0.0 { level } else { 0.0 };
        self
    }

    /// The first level, from the initial population's evaluations: the
    /// violation at `initial_share` of them ranked by violation, invalid
    /// ones left out; 0 when none is valid.
    ///
    /// ```
    /// use hpsoga::{EpsilonSchedule, Evaluation};
    /// let initial: Vec<_> = (0..10).map(|v| Evaluation::new(0.0, v as f64)).collect();
    /// assert_eq!(EpsilonSchedule::new().start_level(&initial), 2.0);
    /// ```
    pub fn start_level(&self, initial: &[Evaluation]) -> f64 {
        let mut violations: Vec<f64> = initial
            .iter()
            .filter(|e| e.is_valid())
            .map(|e| e.violation)
            .collect();
        if violations.is_empty() {
            return 0.0;
        }
        violations.sort_by(f64::total_cmp);
        let at = (self.initial_share * violations.len() as f64) as usize;
        violations[at.min(violations.len() - 1)]
    }

    /// The level at `progress` (in [0, 1]) from a first level `start`.
    ///
    /// ```
    /// use hpsoga::EpsilonSchedule;
    /// let s = EpsilonSchedule::new();
    /// assert_eq!(s.level_at(8.0, 0.0), 8.0);
    /// assert_eq!(s.level_at(8.0, 0.25), 8.0 * 0.5f64.powi(5));
    /// assert_eq!(s.level_at(8.0, 0.5), 0.0);
    /// ```
    pub fn level_at(&self, start: f64, progress: f64) -> f64 {
        if progress >= self.until {
            return 0.0;
        }
        start * (1.0 - progress.max(0.0) / self.until).powf(self.exponent)
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        if !(0.0..=1.0).contains(&self.initial_share) {
            return Err(Error::setting(
                "initial_share",
                self.initial_share,
                "a share of the population in [0, 1]",
            ));
        }
        if !(self.exponent.is_finite() && self.exponent > 0.0) {
            return Err(Error::setting(
                "exponent",
                self.exponent,
                "a finite number > 0",
            ));
        }
        if !(self.until > 0.0 && self.until <= 1.0) {
            return Err(Error::setting(
                "until",
                self.until,
                "a share of the run in (0, 1]",
            ));
        }
        Ok(())
    }

    /// The epsilon comparison of two valid evaluations. Kept out of line:
    /// [`Ranking::compare`](super::Ranking::compare) is inlined into the
    /// engines' loops, where the two common rules should stay small.
    #[inline(never)]
    pub(super) fn compare(&self, a: &Evaluation, b: &Evaluation) -> Ordering {
        let (ka, kb) = (self.excess(a), self.excess(b));
        ka.total_cmp(&kb)
            .then_with(|| a.objective.total_cmp(&b.objective))
    }

    /// The violation beyond the level, as the comparison sees it: 0 within
    /// the level.
    pub(super) fn excess(&self, e: &Evaluation) -> f64 {
        if e.violation <= self.level {
            0.0
        } else {
            e.violation
        }
    }
}
