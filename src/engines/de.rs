//! Differential evolution with self-adapted control parameters (jDE).
//! Written on the engine core alone: it touches no other engine.

use rand::RngExt;

use crate::engine::{Context, Engine};
use crate::error::{Error, Result, check_probability};
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::termination::Termination;

use super::check_population;

/// The scale factor and crossover rate every individual starts with (Brest
/// et al. 2006).
const INITIAL_F: f64 = 0.5;
const INITIAL_CR: f64 = 0.9;

/// Differential evolution, DE/rand/1/bin, with the self-adaptive scale
/// factor F and crossover rate CR of jDE (Brest, Greiner, Boskovic, Mernik
/// and Zumer, IEEE Trans. Evolutionary Computation 10(6), 2006).
///
/// For each target `x_i` of the population, a trial is made from three
/// other distinct individuals, `v = x_r1 + F_i (x_r2 - x_r3)`, crossed
/// with the target coordinate by coordinate with probability `CR_i` (and
/// at one random coordinate always); the trial replaces the target when it
/// is at least as good under the run's ranking. Each individual carries
/// its own `F_i` and `CR_i`: before each trial, with probability `tau_f`
/// a new `F` is drawn uniformly in `[f_min, f_max]`, and with probability
/// `tau_cr` a new `CR` uniformly in `[0, 1]`; they survive with the trial
/// when it wins, so good settings spread with good points. A trial
/// coordinate outside the bounds is put halfway between the target's
/// coordinate and the bound it crossed (as in SHADE), which keeps it
/// inside without piling the population on the walls.
///
/// Defaults (jDE's): 100 individuals, F in [0.1, 1.0], tau_f = tau_cr =
/// 0.1, every individual starting from F = 0.5, CR = 0.9.
///
/// ```
/// use hpsoga::{De, Optimizer, Termination, testfns::Rastrigin};
///
/// let report = De::new()
///     .population(40)
///     .minimize(&Rastrigin::new(5)?, &Termination::new().max_evaluations(40_000), 3)?;
/// assert!(report.best.objective < 1e-6);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct De {
    /// Number of individuals (at least 4: a trial needs three others).
    pub population: usize,
    /// Smallest scale factor a new draw can give (> 0).
    pub f_min: f64,
    /// Largest scale factor a new draw can give (>= `f_min`).
    pub f_max: f64,
    /// Probability that an individual draws a new F before its trial.
    pub tau_f: f64,
    /// Probability that an individual draws a new CR before its trial.
    pub tau_cr: f64,
}

impl Default for De {
    fn default() -> Self {
        De {
            population: 100,
            f_min: 0.1,
            f_max: 1.0,
            tau_f: 0.1,
            tau_cr: 0.1,
        }
    }
}

impl De {
    /// The default settings.
    pub fn new() -> Self {
        Self::default()
    }

    /// Number of individuals (at least 4).
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
        self
    }

    /// The range new scale factors are drawn from.
    pub fn scale_factor_range(mut self, f_min: f64, f_max: f64) -> Self {
        self.f_min = f_min;
        self.f_max = f_max;
        self
    }

    /// The probabilities of drawing a new F and a new CR before a trial.
    pub fn adaptation_rates(mut self, tau_f: f64, tau_cr: f64) -> Self {
        self.tau_f = tau_f;
        self.tau_cr = tau_cr;
        self
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad setting.
    pub fn validate(&self) -> Result<()> {
        check_population(self.population, 4)?;
        crate::error::check_positive("f_min", self.f_min)?;
        if !(self.f_max.is_finite() && self.f_max >= self.f_min) {
            return Err(Error::setting(
                "f_max",
                self.f_max,
                "a finite value >= f_min",
            ));
        }
        check_probability("tau_f", self.tau_f)?;
        check_probability("tau_cr", self.tau_cr)
    }
}

/// The state of a [`De`] run.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct DeState {
    dim: usize,
    x: Vec<f64>,
    evals: Vec<Evaluation>,
    f: Vec<f64>,
    cr: Vec<f64>,
    trials: Vec<f64>,
    trial_f: Vec<f64>,
    trial_cr: Vec<f64>,
}

impl Engine for De {
    type State = DeState;

    fn name(&self) -> &str {
        "DE"
    }

    /// The `Debug` form: every setting.
    fn description(&self) -> String {
        format!("{self:?}")
    }

    fn validate(&self, _: &Termination) -> Result<()> {
        De::validate(self)
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, ctx: &mut Context<'_>, initial: &Population) -> DeState {
        let m = initial.len();
        DeState {
            dim: ctx.bounds.dimension(),
            x: initial.points().to_vec(),
            evals: initial.evaluations().to_vec(),
            f: vec![INITIAL_F; m],
            cr: vec![INITIAL_CR; m],
            trials: initial.points().to_vec(),
            trial_f: vec![INITIAL_F; m],
            trial_cr: vec![INITIAL_CR; m],
        }
    }

    fn ask(&self, s: &mut DeState, ctx: &mut Context<'_>) {
        let (m, dim) = (s.evals.len(), s.dim);
        let (lower, upper) = (ctx.bounds.lower(), ctx.bounds.upper());
        let rng = &mut *ctx.rng;
        for i in 0..m {
            let f = if rng.random::<f64>() < self.tau_f {
                self.f_min + (self.f_max - self.f_min) * rng.random::<f64>()
            } else {
                s.f[i]
            };
            let cr = if rng.random::<f64>() < self.tau_cr {
                rng.random::<f64>()
            } else {
                s.cr[i]
            };
            s.trial_f[i] = f;
            s.trial_cr[i] = cr;
            // Three distinct individuals other than the target.
            let mut pick = |taken: &[usize]| loop {
                let r = rng.random_range(0..m);
                if !taken.contains(&r) {
                    return r;
                }
            };
            let r1 = pick(&[i]);
            let r2 = pick(&[i, r1]);
            let r3 = pick(&[i, r1, r2]);
            let always = rng.random_range(0..dim);
            let row = |k: usize| k * dim..(k + 1) * dim;
            let (target, a, b, c) = (&s.x[row(i)], &s.x[row(r1)], &s.x[row(r2)], &s.x[row(r3)]);
            let trial = &mut s.trials[row(i)];
            for j in 0..dim {
                let crossed = j == always || rng.random::<f64>() < cr;
                trial[j] = if crossed {
                    inside(a[j] + f * (b[j] - c[j]), (lower[j], upper[j]), target[j])
                } else {
                    target[j]
                };
            }
        }
    }

    fn candidates<'s>(&self, s: &'s DeState) -> &'s [f64] {
        &s.trials
    }

    fn tell(&self, s: &mut DeState, ctx: &mut Context<'_>, evaluations: &[Evaluation]) {
        let dim = s.dim;
        for (i, e) in evaluations.iter().enumerate() {
            // "At least as good" lets the population drift across plateaus.
            if ctx.ranking.compare(e, &s.evals[i]).is_le() {
                s.x[i * dim..(i + 1) * dim].copy_from_slice(&s.trials[i * dim..(i + 1) * dim]);
                s.evals[i] = *e;
                s.f[i] = s.trial_f[i];
                s.cr[i] = s.trial_cr[i];
            }
        }
    }

    fn population<'s>(&self, s: &'s DeState) -> PopulationView<'s> {
        PopulationView::new(s.dim, &s.x, &s.evals)
    }

    fn state_fits(&self, s: &DeState, bounds: &Bounds) -> bool {
        let dimension = bounds.dimension();
        let (m, n) = (self.population, self.population.saturating_mul(dimension));
        s.dim == dimension
            && [s.x.len(), s.trials.len()] == [n; 2]
            && s.evals.len() == m
            && [s.f.len(), s.cr.len(), s.trial_f.len(), s.trial_cr.len()] == [m; 4]
            && Population::rows_within(bounds, &s.x)
            && Population::rows_within(bounds, &s.trials)
            && (s.f.iter().chain(&s.cr).chain(&s.trial_f).chain(&s.trial_cr)).all(|v| v.is_finite())
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    /// The migrant keeps the slot's own F and CR: they are the slot's
    /// adapted step, not the point's.
    fn replace(&self, s: &mut DeState, slot: usize, point: &[f64], evaluation: Evaluation) {
        s.x[slot * s.dim..(slot + 1) * s.dim].copy_from_slice(point);
        s.evals[slot] = evaluation;
    }
}

/// A mutant coordinate `v` kept in `[lower, upper]`: halfway between the
/// target's coordinate and the bound it crossed (as in SHADE), which keeps
/// it inside without piling the population on the walls; the target's own
/// coordinate for a NaN.
#[inline]
pub(super) fn inside(v: f64, (lower, upper): (f64, f64), target: f64) -> f64 {
    if v < lower {
        midpoint(lower, target)
    } else if v > upper {
        midpoint(upper, target)
    } else if v.is_nan() {
        target
    } else {
        v
    }
}

/// The midpoint of a bound and a point inside the box: `(a + b) / 2`
/// where that sum is finite (the bits every run has had), else a form that
/// cannot overflow (both near `f64::MAX` of one sign), inside the box
/// since the width is finite ([`Bounds::new`](crate::Bounds::new) refuses
/// another).
#[inline]
fn midpoint(bound: f64, point: f64) -> f64 {
    let m = 0.5 * (bound + point);
    if m.is_finite() {
        m
    } else {
        bound + 0.5 * (point - bound)
    }
}
