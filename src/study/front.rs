//! The formation problem with two objectives: the manoeuvre's terminal
//! time and its control effort, the trade-off the paper's conclusions name
//! ("the shortest time and minimum energy integrated control problem").

use crate::error::Result;
use crate::fingerprint::Fingerprint;
use crate::formation::{FormationProblem, MinimumEffort, Vehicle};
use crate::multi::{MultiProblem, MultiResult};
use crate::problem::{Bounds, EvaluationResult, Problem};

/// A formation problem seen as a [`MultiProblem`] of two objectives: the
/// terminal time `T = n_p dt_p` (eq. 17), s, and the control effort (the
/// time integral of the squared normalised controls,
/// [`MinimumEffort`]), s; the violation is the formation problem's, under
/// its penalties and tolerances.
///
/// One simulation a point, through the formation problem's batch (SIMD
/// lanes included): the time is read off the decision's interval length.
///
/// ```
/// use hpsoga::formation::{FormationProblem, PointMassAircraft, Scenario};
/// use hpsoga::multi::MultiProblem;
/// use hpsoga::study::TimeEffortFront;
///
/// let front = TimeEffortFront::new(FormationProblem::new(Scenario::duan2013())?)?;
/// // Five aircraft at level-flight thrust, wings level, for 10 intervals of 10 s.
/// let drag = PointMassAircraft::default().level_flight_drag(200.0);
/// let mut x: Vec<f64> = [drag, 1.0, 0.0].iter().copied().cycle().take(150).collect();
/// x.push(10.0);
/// let mut f = [0.0; 2];
/// front.evaluate(&x, &mut f)?;
/// assert_eq!(f[0], 100.0);
/// assert!(f[1] > 0.0);
/// # Ok::<(), Box<dyn std::error::Error>>(())
/// ```
#[derive(Debug)]
pub struct TimeEffortFront<V, const S: usize, const C: usize> {
    problem: FormationProblem<V, S, C>,
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> TimeEffortFront<V, S, C> {
    /// The two objectives of `problem`, whose own objective is replaced by
    /// the control effort (its scenario, penalties and tolerances kept).
    ///
    /// # Errors
    /// As [`FormationProblem::with_objective`].
    pub fn new(problem: FormationProblem<V, S, C>) -> Result<Self> {
        Ok(TimeEffortFront {
            problem: problem.with_objective(MinimumEffort)?,
        })
    }

    /// The formation problem (minimising the effort), for assessing,
    /// simulating and rechecking a point of the front.
    pub fn problem(&self) -> &FormationProblem<V, S, C> {
        &self.problem
    }

    /// The terminal time of decision `x`, s: `n_p` times its interval
    /// length (eq. 17).
    ///
    /// # Errors
    /// [`Error::LengthMismatch`](crate::Error::LengthMismatch) for a
    /// decision of another length than the problem's.
    pub fn terminal_time(&self, x: &[f64]) -> Result<f64> {
        if x.len() != self.problem.dimension() {
            return Err(crate::Error::LengthMismatch {
                what: "decision",
                actual: x.len(),
                expected: self.problem.dimension(),
            });
        }
        Ok(self.time_of(x))
    }

    /// `x`'s time, `x` of the problem's length.
    fn time_of(&self, x: &[f64]) -> f64 {
        let layout = self.problem.layout();
        x[layout.interval_length_index()] * layout.intervals() as f64
    }

    fn objectives(&self, x: &[f64], result: EvaluationResult, f: &mut [f64]) -> MultiResult {
        let e = result?;
        f[0] = self.time_of(x);
        f[1] = e.objective;
        Ok(e.violation)
    }
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> MultiProblem for TimeEffortFront<V, S, C> {
    fn bounds(&self) -> &Bounds {
        self.problem.bounds()
    }

    fn objective_count(&self) -> usize {
        2
    }

    fn evaluate(&self, x: &[f64], objectives: &mut [f64]) -> MultiResult {
        self.objectives(x, self.problem.evaluate(x), objectives)
    }

    fn evaluate_batch(&self, points: &[f64], objectives: &mut [f64], out: &mut [MultiResult]) {
        let mut results = vec![Ok(crate::Evaluation::WORST); out.len()];
        self.problem.evaluate_batch(points, &mut results);
        let dim = self.problem.dimension();
        for (((x, r), f), slot) in points
            .chunks_exact(dim)
            .zip(results)
            .zip(objectives.chunks_exact_mut(2))
            .zip(out)
        {
            *slot = self.objectives(x, r, f);
        }
    }

    fn fingerprint(&self) -> Option<Fingerprint> {
        self.problem
            .fingerprint()
            .map(|f| f.with_text("objectives", "terminal time, control effort"))
    }
}
