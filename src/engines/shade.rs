//! Success-history adaptive differential evolution with a shrinking
//! population: L-SHADE, and its refinement jSO. Written on the engine core
//! alone, like [`De`](crate::De).

use std::cmp::Ordering;

use rand::RngExt;
use rand_distr::{Distribution, StandardNormal};

use crate::engine::{Context, Engine};
use crate::error::{Error, Result, check_probability};
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::ranking::{Ranking, ranked_rows};
use crate::termination::Termination;

/// Which published rules an [`Lshade`] follows beyond their common core.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum ShadeVariant {
    /// L-SHADE (Tanabe and Fukunaga, IEEE CEC 2014): each memory cell is
    /// replaced by the weighted Lehmer mean of the generation's successes.
    Lshade,
    /// jSO (Brest, Maucec and Boskovic, IEEE CEC 2017; second in that
    /// year's competition), after iL-SHADE: the last memory cell holds
    /// 0.9 for both F and CR and is never updated; a cell becomes the mean
    /// of its old value and the new Lehmer mean; CR is at least 0.7 in the
    /// first quarter of the run and 0.6 in the second; F is at most 0.7 in
    /// the first 60 %; and the pull towards the p-best is weighted,
    /// `F_w = 0.7 F`, `0.8 F`, `1.2 F` before 20 %, 40 % and after.
    Jso,
}

/// Differential evolution with success-history parameter adaptation and
/// linear population-size reduction: L-SHADE (Tanabe and Fukunaga 2014)
/// or jSO (Brest et al. 2017): the winner of the CEC 2014 single-objective
/// competition and the runner-up of CEC 2017's.
///
/// Each generation, every target `x_i` makes a trial by
/// current-to-p-best/1/bin,
///
/// ```text
/// v = x_i + F_w (x_pbest - x_i) + F (x_r1 - x_r2)
/// ```
///
/// with `x_pbest` one of the best `p N` members, `x_r1` another member and
/// `x_r2` another member or a parent that an earlier trial replaced (the
/// archive, at most `archive_rate N` of them, trimmed at random), crossed
/// coordinate by coordinate with probability `CR` (at one random
/// coordinate always). `F` is drawn from a Cauchy and `CR` from a normal
/// distribution (scale 0.1) around the values of a random cell of a memory
/// of `memory_size` cells; after each generation the next cell becomes the
/// weighted Lehmer mean of the `F` and `CR` of the trials that improved,
/// weighted by how much they improved. A cell whose successes all had
/// `CR = 0` is terminal: it gives `CR = 0` from then on. The population
/// shrinks linearly with the run's progress from `population` to
/// `min_population`, dropping its worst members; a trial coordinate
/// outside the box lands halfway between the target's and the bound.
///
/// The schedules follow the run's progress, so a run needs an evaluation
/// or iteration limit. The improvement that weighs a success is the drop
/// in objective between two feasible points, and otherwise the drop in
/// violation (under [`Ranking::Penalty`], the drop in penalised sum).
///
/// The population sizes of both papers grow with the dimension `D`, so
/// the constructors take it: L-SHADE starts with `18 D` members, jSO with
/// `25 ln(D) sqrt(D)`.
///
/// ```
/// use hpsoga::{Lshade, Optimizer, Termination, testfns::{Rastrigin, ShiftedRotated}};
///
/// let f = ShiftedRotated::new(Rastrigin::new(5)?, 1)?;
/// let report = Lshade::jso(5).minimize(&f, &Termination::new().max_evaluations(50_000), 3)?;
/// assert!(report.best.objective < 5.0);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct Lshade {
    /// Members at the start (at least `min_population`).
    pub population: usize,
    /// Members at the end of the run (at least 4).
    pub min_population: usize,
    /// Cells of the success memory (at least 1; jSO's fixed cell makes 2).
    pub memory_size: usize,
    /// Archive size as a multiple of the population (>= 0).
    pub archive_rate: f64,
    /// Fraction of the population the p-best is drawn from, at the start
    /// and at the end of the run (linear in between), in (0, 1].
    pub p_best: (f64, f64),
    /// The value every memory cell starts with, for F (in (0, 1]) and CR
    /// (in [0, 1]).
    pub initial_memory: (f64, f64),
    /// The rules beyond the common core.
    pub variant: ShadeVariant,
}

impl Lshade {
    /// L-SHADE's settings for dimension `dimension`: `18 D` members down
    /// to 4, 6 memory cells from 0.5, an archive of 2.6 times the
    /// population, p = 0.11.
    ///
    /// ```
    /// let e = hpsoga::Lshade::new(10);
    /// assert_eq!((e.population, e.memory_size), (180, 6));
    /// ```
    pub fn new(dimension: usize) -> Self {
        Lshade {
            population: dimension.saturating_mul(18).max(4),
            min_population: 4,
            memory_size: 6,
            archive_rate: 2.6,
            p_best: (0.11, 0.11),
            initial_memory: (0.5, 0.5),
            variant: ShadeVariant::Lshade,
        }
    }

    /// jSO's settings for dimension `dimension`: `25 ln(D) sqrt(D)`
    /// members (rounded, at least 4) down to 4, 5 memory cells from F =
    /// 0.3 and CR = 0.8, an archive the size of the population, p from
    /// 0.25 down to 0.125.
    ///
    /// ```
    /// let e = hpsoga::Lshade::jso(30);
    /// assert_eq!((e.population, e.memory_size), (466, 5));
    /// ```
    pub fn jso(dimension: usize) -> Self {
        let d = dimension as f64;
        let members = (25.0 * d.ln() * d.sqrt()).round();
        Lshade {
            population: if members >= 4.0 { members as usize } else { 4 },
            min_population: 4,
            memory_size: 5,
            archive_rate: 1.0,
            p_best: (0.25, 0.125),
            initial_memory: (0.3, 0.8),
            variant: ShadeVariant::Jso,
        }
    }

    /// Members at the start.
    pub fn population(mut self, n: usize) -> Self {
        self.population = n;
        self
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad setting.
    pub fn validate(&self) -> Result<()> {
        if self.min_population < 4 {
            return Err(Error::setting(
                "min_population",
                self.min_population,
                "at least 4 (a trial needs three members besides its target)",
            ));
        }
        if self.population < self.min_population {
            return Err(Error::setting(
                "population",
                self.population,
                "at least min_population",
            ));
        }
        let fewest_cells = if self.variant == ShadeVariant::Jso {
            2
        } else {
            1
        };
        if self.memory_size < fewest_cells {
            return Err(Error::setting(
                "memory_size",
                self.memory_size,
                "at least 1 cell (2 for jSO, whose last cell is fixed)",
            ));
        }
        if !(self.archive_rate.is_finite() && self.archive_rate >= 0.0) {
            return Err(Error::setting(
                "archive_rate",
                self.archive_rate,
                "a finite multiple >= 0",
            ));
        }
        for p in [self.p_best.0, self.p_best.1] {
            if !(p > 0.0 && p <= 1.0) {
                return Err(Error::setting("p_best", p, "a fraction in (0, 1]"));
            }
        }
        let (f, cr) = self.initial_memory;
        if !(f > 0.0 && f <= 1.0) {
            return Err(Error::setting("initial_memory", f, "an F in (0, 1]"));
        }
        check_probability("initial_memory", cr)
    }

    fn archive_capacity(&self, members: usize) -> usize {
        let c = (self.archive_rate * members as f64).round();
        if c.is_finite() && c >= 0.0 {
            c as usize
        } else {
            0
        }
    }

    /// The population the linear reduction asks for at `progress`.
    fn planned_population(&self, progress: f64) -> usize {
        let (start, end) = (self.population as f64, self.min_population as f64);
        let n = (start + (end - start) * progress.clamp(0.0, 1.0)).round();
        (n as usize).clamp(self.min_population, self.population)
    }

    /// The cells the generations update in turn: all, but jSO's last.
    fn updated_cells(&self) -> usize {
        match self.variant {
            ShadeVariant::Lshade => self.memory_size,
            ShadeVariant::Jso => self.memory_size - 1,
        }
    }
}

/// The state of an [`Lshade`] run.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct LshadeState {
    dim: usize,
    x: Vec<f64>,
    evals: Vec<Evaluation>,
    /// Parents that trials replaced, row after row.
    archive: Vec<f64>,
    memory_f: Vec<f64>,
    /// `None` is the terminal cell: it gives CR = 0.
    memory_cr: Vec<Option<f64>>,
    next_cell: usize,
    trials: Vec<f64>,
    trial_f: Vec<f64>,
    trial_cr: Vec<f64>,
}

impl Engine for Lshade {
    type State = LshadeState;

    fn name(&self) -> &str {
        match self.variant {
            ShadeVariant::Lshade => "L-SHADE",
            ShadeVariant::Jso => "jSO",
        }
    }

    /// The `Debug` form: every setting.
    fn description(&self) -> String {
        format!("{self:?}")
    }

    fn validate(&self, termination: &Termination) -> Result<()> {
        Lshade::validate(self)?;
        if termination.get_max_iterations().is_none() && termination.get_max_evaluations().is_none()
        {
            return Err(Error::setting(
                "termination",
                "no max_iterations or max_evaluations",
                "a limit for the population reduction to schedule over",
            ));
        }
        Ok(())
    }

    fn population_size(&self) -> usize {
        self.population
    }

    fn start(&self, ctx: &mut Context<'_>, initial: &Population) -> LshadeState {
        let m = initial.len();
        let mut memory_f = vec![self.initial_memory.0; self.memory_size];
        let mut memory_cr = vec![Some(self.initial_memory.1); self.memory_size];
        if self.variant == ShadeVariant::Jso {
            memory_f[self.memory_size - 1] = 0.9;
            memory_cr[self.memory_size - 1] = Some(0.9);
        }
        LshadeState {
            dim: ctx.bounds.dimension(),
            x: initial.points().to_vec(),
            evals: initial.evaluations().to_vec(),
            archive: Vec::new(),
            memory_f,
            memory_cr,
            next_cell: 0,
            trials: initial.points().to_vec(),
            trial_f: vec![0.0; m],
            trial_cr: vec![0.0; m],
        }
    }

    fn ask(&self, s: &mut LshadeState, ctx: &mut Context<'_>) {
        let (m, dim) = (s.evals.len(), s.dim);
        let t = ctx.progress.unwrap_or(0.0);
        let p = self.p_best.0 + (self.p_best.1 - self.p_best.0) * t;
        let best_count = ((p * m as f64).round() as usize).clamp(2, m);
        let order = ranked_rows(ctx.ranking, &s.evals);
        let (lower, upper) = (ctx.bounds.lower(), ctx.bounds.upper());
        let archived = s.archive.len() / dim;
        let jso = self.variant == ShadeVariant::Jso;
        let rng = &mut *ctx.rng;
        for i in 0..m {
            let cell = rng.random_range(0..self.memory_size);
            let mut cr = match s.memory_cr[cell] {
                None => 0.0,
                Some(mean) => {
                    let n: f64 = StandardNormal.sample(rng);
                    (mean + 0.1 * n).clamp(0.0, 1.0)
                }
            };
            let mut f = loop {
                let u: f64 = rng.random();
                let draw = s.memory_f[cell] + 0.1 * (std::f64::consts::PI * (u - 0.5)).tan();
                if draw > 0.0 {
                    break draw.min(1.0);
                }
            };
            let mut f_w = f;
            if jso {
                if t < 0.25 {
                    cr = cr.max(0.7);
                } else if t < 0.5 {
                    cr = cr.max(0.6);
                }
                if t < 0.6 {
                    f = f.min(0.7);
                }
                f_w = f * if t < 0.2 {
                    0.7
                } else if t < 0.4 {
                    0.8
                } else {
                    1.2
                };
            }
            s.trial_f[i] = f;
            s.trial_cr[i] = cr;
            let pbest = order[rng.random_range(0..best_count)];
            let r1 = loop {
                let r = rng.random_range(0..m);
                if r != i {
                    break r;
                }
            };
            let r2 = loop {
                let r = rng.random_range(0..m + archived);
                if r != i && r != r1 {
                    break r;
                }
            };
            let row = |k: usize| k * dim..(k + 1) * dim;
            let (target, best, a) = (&s.x[row(i)], &s.x[row(pbest)], &s.x[row(r1)]);
            let b = if r2 < m {
                &s.x[row(r2)]
            } else {
                &s.archive[row(r2 - m)]
            };
            let always = rng.random_range(0..dim);
            let trial = &mut s.trials[row(i)];
            for j in 0..dim {
                trial[j] = if j == always || rng.random::<f64>() < cr {
                    let v = target[j] + f_w * (best[j] - target[j]) + f * (a[j] - b[j]);
                    super::de::inside(v, (lower[j], upper[j]), target[j])
                } else {
                    target[j]
                };
            }
        }
    }

    fn candidates<'s>(&self, s: &'s LshadeState) -> &'s [f64] {
        &s.trials
    }

    fn tell(&self, s: &mut LshadeState, ctx: &mut Context<'_>, evaluations: &[Evaluation]) {
        let dim = s.dim;
        let mut successes: Vec<(f64, f64, f64)> = Vec::new();
        for (i, e) in evaluations.iter().enumerate() {
            let order = ctx.ranking.compare(e, &s.evals[i]);
            if order == Ordering::Less {
                s.archive.extend_from_slice(&s.x[i * dim..(i + 1) * dim]);
                let gain = improvement(ctx.ranking, &s.evals[i], e);
                successes.push((s.trial_f[i], s.trial_cr[i], gain));
            }
            // "At least as good" lets the population drift across plateaus.
            if order.is_le() {
                s.x[i * dim..(i + 1) * dim].copy_from_slice(&s.trials[i * dim..(i + 1) * dim]);
                s.evals[i] = *e;
            }
        }
        if !successes.is_empty() {
            self.remember(s, &successes);
        }
        let keep = self.planned_population(ctx.progress.unwrap_or(0.0));
        if keep < s.evals.len() {
            shrink(s, keep, ctx.ranking);
        }
        // Random removal keeps the archive's mix of old and recent parents.
        let capacity = self.archive_capacity(s.evals.len());
        while s.archive.len() / dim > capacity {
            let rows = s.archive.len() / dim;
            let victim = ctx.rng.random_range(0..rows);
            let last = (rows - 1) * dim;
            s.archive.copy_within(last..last + dim, victim * dim);
            s.archive.truncate(last);
        }
    }

    fn population<'s>(&self, s: &'s LshadeState) -> PopulationView<'s> {
        PopulationView::new(s.dim, &s.x, &s.evals)
    }

    fn state_fits(&self, s: &LshadeState, bounds: &Bounds) -> bool {
        let dimension = bounds.dimension();
        let m = s.evals.len();
        let unit = |v: f64| (0.0..=1.0).contains(&v);
        s.dim == dimension
            && dimension > 0
            && (self.min_population..=self.population).contains(&m)
            && [s.x.len(), s.trials.len()] == [m.saturating_mul(dimension); 2]
            && [s.trial_f.len(), s.trial_cr.len()] == [m; 2]
            && s.archive.len().is_multiple_of(dimension)
            && s.archive.len() / dimension <= self.archive_capacity(self.population)
            && [s.memory_f.len(), s.memory_cr.len()] == [self.memory_size; 2]
            && s.next_cell < self.updated_cells()
            && s.memory_f.iter().all(|&f| f > 0.0 && f <= 1.0)
            && s.memory_cr.iter().flatten().all(|&cr| unit(cr))
            && s.trial_f.iter().chain(&s.trial_cr).all(|&v| unit(v))
            && Population::rows_within(bounds, &s.x)
            && Population::rows_within(bounds, &s.trials)
            && Population::rows_within(bounds, &s.archive)
    }

    fn takes_migrants(&self) -> bool {
        true
    }

    fn replace(&self, s: &mut LshadeState, slot: usize, point: &[f64], evaluation: Evaluation) {
        s.x[slot * s.dim..(slot + 1) * s.dim].copy_from_slice(point);
        s.evals[slot] = evaluation;
    }
}

impl Lshade {
    /// Writes the generation's successes into the next memory cell.
    fn remember(&self, s: &mut LshadeState, successes: &[(f64, f64, f64)]) {
        let total: f64 = successes.iter().map(|&(_, _, g)| g).sum();
        // Equal weights where the gains cannot weigh (all zero, or one
        // infinite: a trial that replaced a failed evaluation).
        let even = !(total.is_finite() && total > 0.0);
        let weight = |g: f64| {
            if even {
                1.0 / successes.len() as f64
            } else {
                g / total
            }
        };
        let lehmer = |value: fn(&(f64, f64, f64)) -> f64| {
            let (mut squares, mut sum) = (0.0, 0.0);
            for s in successes {
                let (w, v) = (weight(s.2), value(s));
                squares += w * v * v;
                sum += w * v;
            }
            (squares, sum)
        };
        let cell = s.next_cell;
        let (f_squares, f_sum) = lehmer(|s| s.0);
        let (cr_squares, cr_sum) = lehmer(|s| s.1);
        let new_f = (f_squares / f_sum).clamp(f64::MIN_POSITIVE, 1.0);
        let all_zero_cr = successes.iter().all(|&(_, cr, _)| cr == 0.0);
        let new_cr = if all_zero_cr {
            None
        } else {
            Some((cr_squares / cr_sum).clamp(0.0, 1.0))
        };
        match self.variant {
            ShadeVariant::Lshade => {
                s.memory_f[cell] = new_f;
                s.memory_cr[cell] = if s.memory_cr[cell].is_none() {
                    None
                } else {
                    new_cr
                };
            }
            ShadeVariant::Jso => {
                s.memory_f[cell] = 0.5 * (s.memory_f[cell] + new_f);
                s.memory_cr[cell] = match (s.memory_cr[cell], new_cr) {
                    (Some(old), Some(new)) => Some(0.5 * (old + new)),
                    _ => None,
                };
            }
        }
        s.next_cell = (cell + 1) % self.updated_cells();
    }
}

/// Keeps the best `keep` members, in their present order.
fn shrink(s: &mut LshadeState, keep: usize, ranking: Ranking) {
    let dim = s.dim;
    let mut kept = ranked_rows(ranking, &s.evals);
    kept.truncate(keep);
    kept.sort_unstable();
    for (to, &from) in kept.iter().enumerate() {
        s.x.copy_within(from * dim..(from + 1) * dim, to * dim);
        s.evals[to] = s.evals[from];
    }
    s.x.truncate(keep * dim);
    s.evals.truncate(keep);
    s.trials.truncate(keep * dim);
    s.trial_f.truncate(keep);
    s.trial_cr.truncate(keep);
}

/// How much better `trial` is than `parent` (which it beat): the drop in
/// objective between feasible points, else in violation, or in penalised
/// sum under the penalty ranking.
fn improvement(ranking: Ranking, parent: &Evaluation, trial: &Evaluation) -> f64 {
    let gain = if matches!(ranking, Ranking::Penalty) {
        parent.penalized() - trial.penalized()
    } else if parent.is_feasible() && trial.is_feasible() {
        parent.objective - trial.objective
    } else {
        parent.violation - trial.violation
    };
    if gain.is_nan() {
        f64::INFINITY
    } else {
        gain.abs()
    }
}
