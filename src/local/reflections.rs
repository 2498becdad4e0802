//! Descent over basins by reflections: where a problem has a known
//! near-symmetry (an aircraft that may turn left or right round the same
//! obstacle), the basins of its local minima come in mirror pairs, and a
//! local solver never crosses from one to the other. This stage refines
//! the run's best point, then refines from each reflection of the best
//! point so far, moving to the best of them while that improves.

use crate::error::{Error, Result};
use crate::parallel::map_in_order;
use crate::problem::Bounds;
use crate::run::{LocalStart, Stage, StageInput, StageSink};

use super::LocalSearch;
use super::refinements::{Refinements, check_share, share_of};
use super::solve::Buffer;

/// A reflection of some coordinates, each about its own centre:
/// `x_c -> 2 m_c - x_c`, the image kept inside the bounds.
///
/// ```
/// use hpsoga::{Bounds, Reflection};
///
/// // Mirror the second coordinate about 0 and the third about 1.
/// let r = Reflection::new(vec![(1, 0.0), (2, 1.0)])?;
/// let b = Bounds::uniform(3, -2.0, 2.0)?;
/// assert_eq!(r.apply(&[0.5, 0.3, 1.5], &b), vec![0.5, -0.3, 0.5]);
/// // An image outside the box stops at its wall.
/// assert_eq!(r.apply(&[0.5, 0.3, -1.5], &b), vec![0.5, -0.3, 2.0]);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
pub struct Reflection {
    coordinates: Vec<(usize, f64)>,
}

impl Reflection {
    /// The reflection of each `(coordinate, centre)`.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for no coordinate, a coordinate named
    /// twice or a centre that is not finite.
    pub fn new(coordinates: Vec<(usize, f64)>) -> Result<Self> {
        if coordinates.is_empty() {
            return Err(Error::setting(
                "reflection",
                "no coordinate",
                "at least one coordinate",
            ));
        }
        for (k, &(c, m)) in coordinates.iter().enumerate() {
            if !m.is_finite() {
                return Err(Error::setting(
                    "reflection centre",
                    m,
                    "a finite centre for each coordinate",
                ));
            }
            if coordinates[..k].iter().any(|&(d, _)| d == c) {
                return Err(Error::setting(
                    "reflection coordinate",
                    c,
                    "each coordinate once",
                ));
            }
        }
        Ok(Reflection { coordinates })
    }

    /// Both reflections at once, or `None` where they share a coordinate
    /// (the two images of it would cancel).
    ///
    /// ```
    /// use hpsoga::Reflection;
    ///
    /// let a = Reflection::new(vec![(0, 0.0)])?;
    /// let b = Reflection::new(vec![(2, 1.0)])?;
    /// assert_eq!(a.with(&b).unwrap().coordinates(), &[(0, 0.0), (2, 1.0)]);
    /// assert!(a.with(&a).is_none());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn with(&self, other: &Reflection) -> Option<Reflection> {
        let mut coordinates = self.coordinates.clone();
        coordinates.extend_from_slice(&other.coordinates);
        Reflection::new(coordinates).ok()
    }

    /// The coordinates reflected and their centres.
    pub fn coordinates(&self) -> &[(usize, f64)] {
        &self.coordinates
    }

    /// Whether every coordinate lies inside a decision of `dimension`.
    pub fn fits(&self, dimension: usize) -> bool {
        self.coordinates.iter().all(|&(c, _)| c < dimension)
    }

    /// The image of `x`, each reflected coordinate kept inside `bounds`.
    /// A coordinate beyond `x` is left out.
    pub fn apply(&self, x: &[f64], bounds: &Bounds) -> Vec<f64> {
        let mut y = x.to_vec();
        for &(c, m) in &self.coordinates {
            if let Some(v) = y.get_mut(c) {
                // m - (x - m), in that order: no overflow for centres and
                // points inside a box that f64 can hold.
                let image = m - (*v - m);
                *v = image.clamp(bounds.lower()[c], bounds.upper()[c]);
            }
        }
        y
    }
}

/// Descent over mirrored basins: a [`Stage`] that runs an inner stage (a
/// [`LocalSearch`] by default) from the run's best point, then from each
/// [`Reflection`] of the best point found so far, each on
/// [`hop_share`](ReflectionDescent::hop_share) of the stage's budget (the
/// hops of a sweep side by side on the run's threads, their budgets set
/// before any runs); it moves to the best of their ends when that is
/// strictly better (or better by [`min_gain`](ReflectionDescent::min_gain))
/// and sweeps again from there, until a sweep improves nothing (with
/// [`pairs`](ReflectionDescent::pairs), until a sweep of single
/// reflections and one of their pairs both improve nothing) or the budget
/// is spent. With a [`survey`](ReflectionDescent::survey) stage, every
/// refinement but the last runs on it, and the inner stage refines the
/// best end once more. Deterministic: the same seed gives the same hops
/// on any number of threads.
///
/// The formation problem gives its reflections with
/// [`FormationProblem::turn_reflections`](crate::formation::FormationProblem::turn_reflections):
/// one aircraft turning the other way.
///
/// ```
/// use hpsoga::{Bounds, Control, Evaluation, EvaluationResult, LocalSearch, Problem,
///              Reflection, ReflectionDescent, Stage, StageInput, StageSink};
///
/// // Two mirrored wells, at x = -1 (f = 0.6) and x = +1 (f = 0): a local
/// // solver started on the left stays there; the reflection about 0 finds
/// // the right one.
/// struct TwoWells(Bounds);
/// impl Problem for TwoWells {
///     fn bounds(&self) -> &Bounds { &self.0 }
///     fn evaluate(&self, x: &[f64]) -> EvaluationResult {
///         Ok(Evaluation::feasible((x[0] * x[0] - 1.0).powi(2) + 0.3 * (1.0 - x[0])))
///     }
/// }
/// struct Quiet;
/// impl StageSink for Quiet {
///     fn record(&mut self, _: &[f64], _: &EvaluationResult) {}
///     fn count(&mut self, _: &EvaluationResult) {}
///     fn step(&mut self) -> Control { Control::Continue }
/// }
///
/// let wells = TwoWells(Bounds::uniform(1, -2.0, 2.0)?);
/// let x0 = [-1.3];
/// let e0 = wells.evaluate(&x0).expect("never fails");
/// let input = StageInput::new(&wells, &x0, e0, 4_000);
/// let alone = LocalSearch::new().run(input, &mut Quiet)?;
/// assert!(alone.iter().all(|s| s.point[0] < 0.0));
///
/// let mirror = Reflection::new(vec![(0, 0.0)])?;
/// let descent = ReflectionDescent::new(LocalSearch::new(), vec![mirror]);
/// let ends = descent.run(input, &mut Quiet)?;
/// let best = ends.iter().min_by(|a, b| a.to.objective.total_cmp(&b.to.objective)).unwrap();
/// assert!((best.point[0] - 1.0).abs() < 0.1 && best.to.objective < 0.01);
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[must_use]
pub struct ReflectionDescent<S = LocalSearch> {
    inner: S,
    reflections: Vec<Reflection>,
    first_share: f64,
    hop_share: f64,
    pairs: bool,
    survey: Option<S>,
    min_gain: f64,
}

impl<S: Stage> ReflectionDescent<S> {
    /// Descends over the images of `reflections` with `inner`, which also
    /// sets the stage's share of the run's budget: half the stage's budget
    /// for the first refinement and a tenth for each hop.
    pub fn new(inner: S, reflections: Vec<Reflection>) -> Self {
        ReflectionDescent {
            inner,
            reflections,
            first_share: 0.5,
            hop_share: 0.1,
            pairs: false,
            survey: None,
            min_gain: 0.0,
        }
    }

    /// The share of the stage's budget the first refinement gets, in
    /// `(0, 1]`.
    pub fn first_share(mut self, share: f64) -> Self {
        self.first_share = share;
        self
    }

    /// The share of the stage's budget each hop gets, in `(0, 1]`.
    pub fn hop_share(mut self, share: f64) -> Self {
        self.hop_share = share;
        self
    }

    /// Whether a sweep that improves nothing is followed by one over the
    /// pairs of reflections (each two applied at once, [`Reflection::with`])
    /// from the same point, and a sweep of pairs that improves by one over
    /// the single reflections again: off by default. Some basins are two
    /// reflections away, with each single one worse: on the reference
    /// formation scenario three runs of 20 that ended 2.5 % above the
    /// optimum, with two aircraft turning the wrong way, reached it by a
    /// pair.
    ///
    /// ```
    /// use hpsoga::{LocalSearch, Reflection, ReflectionDescent};
    ///
    /// let flips = vec![Reflection::new(vec![(0, 0.0)])?, Reflection::new(vec![(1, 0.0)])?];
    /// let descent = ReflectionDescent::new(LocalSearch::new(), flips).pairs(true);
    /// assert!(descent.get_pairs());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn pairs(mut self, pairs: bool) -> Self {
        self.pairs = pairs;
        self
    }

    /// Whether it tries pairs of reflections ([`pairs`](Self::pairs)).
    pub fn get_pairs(&self) -> bool {
        self.pairs
    }

    /// A coarser stage for the refinements that only tell basins apart:
    /// the first refinement and every hop run on `survey`, and the best
    /// end the descent finds is then refined once more by the inner stage,
    /// on what is left of the budget, up to the first refinement's share.
    /// The survey runs on the descent's budgets (its own
    /// [`budget_share`](Stage::budget_share) is not used). `None` by
    /// default: every refinement runs on the inner stage.
    ///
    /// A local solver spends most of a refinement's steps on its last
    /// fraction of a per cent: on the reference formation scenario, five
    /// hops from one point took 2,699 SLSQP steps to settle at a relative
    /// tolerance of 1e-6, and 961 at 1e-4 with 15 steps of patience,
    /// ending within 0.08 % of the same times, where the basins they
    /// compare lie 0.3 % and more apart.
    ///
    /// ```
    /// use hpsoga::{LocalSearch, Reflection, ReflectionDescent};
    ///
    /// let flips = vec![Reflection::new(vec![(0, 0.0)])?];
    /// let fine = LocalSearch::new();
    /// let coarse = fine.clone().tolerance(1e-4).stall(15);
    /// let descent = ReflectionDescent::new(fine, flips).survey(coarse.clone());
    /// assert_eq!(descent.get_survey(), Some(&coarse));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn survey(mut self, survey: S) -> Self {
        self.survey = Some(survey);
        self
    }

    /// How much better than the best point so far (relative, on the
    /// objective, between feasible points) a sweep's best end must be for
    /// the descent to move there and sweep again; 0 by default: strictly
    /// better. An end that is better by less is kept as the best, but the
    /// descent goes on as if the sweep had improved nothing. With a
    /// [`survey`](Self::survey) stage each refinement ends short of its
    /// minimum, and a hop back into the same basin lands a little lower
    /// every time: on the reference formation scenario, without a gain
    /// asked for, one run swept a dozen times for steps of 0.01 s.
    ///
    /// ```
    /// use hpsoga::{LocalSearch, Reflection, ReflectionDescent};
    ///
    /// let flips = vec![Reflection::new(vec![(0, 0.0)])?];
    /// let descent = ReflectionDescent::new(LocalSearch::new(), flips).min_gain(1e-3);
    /// assert_eq!(descent.get_min_gain(), 1e-3);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    pub fn min_gain(mut self, gain: f64) -> Self {
        self.min_gain = gain;
        self
    }

    /// The gain a move needs ([`min_gain`](Self::min_gain)).
    pub fn get_min_gain(&self) -> f64 {
        self.min_gain
    }

    /// The survey stage, if any ([`survey`](Self::survey)).
    pub fn get_survey(&self) -> Option<&S> {
        self.survey.as_ref()
    }

    /// Whether `now` (better than `before` by the run's ranking) is better
    /// by the gain asked for. The gain is asked between feasible points
    /// only: against an infeasible point, any improvement counts.
    fn gains(&self, now: &crate::Evaluation, before: &crate::Evaluation) -> bool {
        !(now.is_feasible() && before.is_feasible())
            || now.objective < before.objective - self.min_gain * before.objective.abs()
    }

    /// The stage it refines with.
    pub fn inner(&self) -> &S {
        &self.inner
    }

    /// The reflections it hops by.
    pub fn reflections(&self) -> &[Reflection] {
        &self.reflections
    }
}

impl<S: Stage> Stage for ReflectionDescent<S> {
    fn name(&self) -> &str {
        "reflection descent"
    }

    fn budget_share(&self) -> f64 {
        self.inner.budget_share()
    }

    fn validate(&self) -> Result<()> {
        check_share("first_share", self.first_share)?;
        check_share("hop_share", self.hop_share)?;
        if !(self.min_gain >= 0.0 && self.min_gain < 1.0) {
            return Err(Error::setting(
                "min_gain",
                self.min_gain,
                "a relative gain in [0, 1)",
            ));
        }
        if let Some(survey) = &self.survey {
            survey.validate()?;
        }
        self.inner.validate()
    }

    fn check_problem(&self, problem: &dyn crate::Problem) -> Result<()> {
        let dimension = problem.dimension();
        if let Some(r) = self.reflections.iter().find(|r| !r.fits(dimension)) {
            let largest = r.coordinates.iter().map(|&(c, _)| c).max().unwrap_or(0);
            return Err(Error::setting(
                "reflection coordinate",
                format!("{largest} (the decision has {dimension})"),
                "coordinates of the problem's decision",
            ));
        }
        if let Some(survey) = &self.survey {
            survey.check_problem(problem)?;
        }
        self.inner.check_problem(problem)
    }

    fn run(&self, input: StageInput<'_>, sink: &mut dyn StageSink) -> Result<Vec<LocalStart>> {
        let explore = self.survey.as_ref().unwrap_or(&self.inner);
        let mut r = Refinements::first(explore, input, self.first_share, sink)?;
        let hop = share_of(input.budget, self.hop_share).max(1);
        let bounds = input.problem.bounds();
        let pairs: Vec<Reflection> = if self.pairs {
            let singles = &self.reflections;
            (0..singles.len())
                .flat_map(|a| {
                    (a + 1..singles.len()).filter_map(move |b| singles[a].with(&singles[b]))
                })
                .collect()
        } else {
            Vec::new()
        };
        let mut on_pairs = false;
        let mut sweep = 0u64;
        while !r.stopped && !r.best.0.is_empty() {
            let from = r.best.0.clone();
            let reflections = if on_pairs { &pairs } else { &self.reflections };
            // The sweep's hops from the same point, each planned with its
            // whole budget (its image's evaluation and its refinement)
            // before any of them runs: they can then run side by side and
            // still spend the same evaluations on any number of threads.
            let mut hops = Vec::new();
            let mut left = r.left;
            for (k, reflection) in reflections.iter().enumerate() {
                if left <= 1 {
                    break;
                }
                let budget = hop.min(left - 1);
                left -= 1 + budget;
                // Each hop its own seed, from the run's.
                let seed = input
                    .seed
                    .wrapping_add(sweep.wrapping_mul(0x9E37_79B9_7F4A_7C15))
                    .wrapping_add(k as u64 + 1);
                hops.push((reflection.apply(&from, bounds), budget, seed));
            }
            let one = |(x, budget, seed): &(Vec<f64>, u64, u64)| {
                let mut buffer = Buffer::new(input.ranking);
                let result = input.problem.evaluate(x);
                buffer.record(x, &result);
                // A buffer never asks to stop; its replay reports the run's
                // answer.
                let _ = buffer.step();
                let e = crate::ranking::admit(&result, &mut 0);
                let hop_input = StageInput {
                    budget: *budget,
                    seed: *seed,
                    ..input
                };
                let starts = explore.run(hop_input.with_start(x, e), &mut buffer);
                (starts, buffer)
            };
            let done = map_in_order(input.parallelism.spreads_jobs(), &hops, one);
            // The hops reach the run in their order, each whole; a stop
            // asked for in one ends the stage before the next.
            let before = r.best.1;
            let mut moved = false;
            for (starts, buffer) in done {
                if r.stopped {
                    break;
                }
                r.stopped |= buffer.replay(sink);
                r.left -= 1;
                moved |= r.take(starts?);
            }
            moved &= self.gains(&r.best.1, &before);
            sweep += 1;
            if r.left <= 1 {
                break;
            }
            if moved {
                on_pairs = false;
            } else if !on_pairs && !pairs.is_empty() {
                on_pairs = true;
            } else {
                break;
            }
        }
        if self.survey.is_some() && !r.stopped && r.left > 1 && !r.best.0.is_empty() {
            // The survey's best end, refined at the inner stage's own
            // tolerances.
            let budget = share_of(input.budget, self.first_share).min(r.left);
            let (x, e) = r.best.clone();
            let polish = StageInput { budget, ..input }.with_start(&x, e);
            let starts = self.inner.run(polish, sink)?;
            r.take(starts);
        }
        Ok(r.starts)
    }
}
