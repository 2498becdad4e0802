//! The settings of the local stage.

use crate::error::{Error, Result};

/// Which local solver refines.
///
/// Both are NLopt's algorithms as pure-Rust translations, so that the crate
/// needs no C library: SLSQP (the `slsqp` crate) uses gradients, here by
/// forward differences; COBYLA (the `cobyla` crate) needs none.
/// `docs/local-search.md` compares them on the formation problem: SLSQP
/// reaches the optimal manoeuvre's neighbourhood in tens of thousands of
/// evaluations, COBYLA does not move far in as many, hence the default.
///
/// ```
/// use hpsoga::{LocalSearch, LocalSolver};
/// // For an objective whose forward differences mislead (noise, kinks).
/// let derivative_free = LocalSearch::new().solver(LocalSolver::Cobyla { initial_step: 0.05 });
/// assert!(derivative_free.validate().is_ok());
/// assert_eq!(LocalSolver::default(), LocalSolver::Slsqp);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum LocalSolver {
    /// Sequential quadratic programming (Kraft's SLSQP), with a gradient
    /// and a constraint Jacobian by forward differences, each costing one
    /// batch of `dimension + 1` evaluations spread over the run's threads.
    #[default]
    Slsqp,
    /// Powell's COBYLA: linear models from simplex points, one evaluation
    /// at a time. `initial_step` is the first trust-region radius, as a
    /// fraction of each coordinate's range.
    Cobyla {
        /// First trust-region radius, a fraction of each coordinate's range.
        initial_step: f64,
    },
    /// IPOPT, the primal-dual interior-point method (Wächter and Biegler
    /// 2006), with the constraint Jacobian the stage forms (forward
    /// differences, or the problem's own derivatives with
    /// [`LocalSearch::exact_derivatives`]; in the problem's
    /// [`derivative_pattern`](crate::Problem::derivative_pattern) where it
    /// declares one) and a limited-memory BFGS Hessian;
    /// [`LocalSearch::tolerance`] is its KKT tolerance `tol`. It
    /// starts warm (a barrier of 1e-5, points pushed 1e-8 into the box),
    /// pays for a point's derivatives only where it asks for them (its
    /// line search asks for values alone), and ends by its own
    /// convergence test, not the stall limit. One IPOPT solve runs at a
    /// time in a process (its sequential MUMPS is not thread-safe), and
    /// its evaluations run on the thread that solves.
    /// Needs the crate's `ipopt` feature and the IPOPT library
    /// (`libipopt`, Debian's `coinor-libipopt-dev`); without the feature
    /// a stage asking for it is refused when it is validated.
    ///
    /// ```
    /// use hpsoga::{LocalSearch, LocalSolver};
    /// let ipopt = LocalSearch::new().solver(LocalSolver::Ipopt);
    /// // Accepted in a build with the feature, refused by name without.
    /// assert_eq!(ipopt.validate().is_ok(), cfg!(feature = "ipopt"));
    /// ```
    Ipopt,
}

impl std::str::FromStr for LocalSolver {
    type Err = crate::Error;
    /// `slsqp`, `cobyla` (with a first trust-region radius of 0.02 of
    /// each range) or `ipopt`.
    ///
    /// ```
    /// use hpsoga::LocalSolver;
    /// assert_eq!("slsqp".parse::<LocalSolver>()?, LocalSolver::Slsqp);
    /// assert!("bfgs".parse::<LocalSolver>().is_err());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    fn from_str(s: &str) -> crate::Result<Self> {
        match s {
            "slsqp" => Ok(LocalSolver::Slsqp),
            "cobyla" => Ok(LocalSolver::Cobyla { initial_step: 0.02 }),
            "ipopt" => Ok(LocalSolver::Ipopt),
            _ => Err(crate::Error::setting(
                "local solver",
                s,
                "slsqp, cobyla or ipopt",
            )),
        }
    }
}

/// A local, constraint-aware refinement that follows an engine: a
/// memetic stage.
///
/// Set it on a run with [`RunOptions::stage`](crate::RunOptions::stage):
/// the engine then stops when it has used its share of the evaluation
/// budget, and [`Run::minimize`](crate::Run::minimize) hands the rest to a
/// local solver, started from the best point and from a few other good,
/// distinct points the engine remembers (multi-start). Every point the
/// solver visits, finite-difference neighbours included, is an evaluation
/// of the run: counted against its budget, ranked for its best point, and
/// evaluated on its threads with the same results on any number of them.
///
/// The solver works in the unit box (each coordinate scaled to [0, 1]),
/// on the problem's objective and its constraint vector
/// ([`Problem::constraints`](crate::Problem::constraints)); a problem
/// without one is refined on its penalised value. A solver's iterates
/// approach the constraints' boundary from either side, so the solver is
/// asked for a margin (`g + margin <= 0`): its nearly converged iterates
/// then hold the problem's own constraints exactly. Equality constraints
/// become `|h| <= equality_tolerance`. Constraint entries should be of
/// order one near their limits, as [`FormationProblem`](crate::formation::FormationProblem)'s are.
///
/// A solver that makes no progress, meets a failed evaluation or a
/// non-finite difference ends that start with the best point it found and
/// a reason ([`LocalStop`](crate::LocalStop)); it never loses the run.
///
/// ```
/// use hpsoga::{LocalSearch, LocalSolver};
///
/// let local = LocalSearch::new().budget_share(0.3).starts(2);
/// assert_eq!(local.get_solver(), LocalSolver::Slsqp);
/// assert!(local.validate().is_ok());
/// assert!(LocalSearch::new().budget_share(1.5).validate().is_err());
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct LocalSearch {
    pub(crate) solver: LocalSolver,
    pub(crate) budget_share: f64,
    pub(crate) starts: usize,
    pub(crate) min_separation: f64,
    pub(crate) margin: f64,
    pub(crate) equality_tolerance: f64,
    pub(crate) step: f64,
    pub(crate) stall: usize,
    pub(crate) tolerance: f64,
    #[cfg_attr(feature = "serde", serde(default))]
    pub(crate) screen: Option<f64>,
    /// Evaluations one call of the problem's derivatives is counted as,
    /// when SLSQP uses them; `None`: forward differences.
    #[cfg_attr(
        feature = "serde",
        serde(default, skip_serializing_if = "Option::is_none")
    )]
    pub(crate) exact_derivatives: Option<u64>,
    /// Whether a start that settled is followed by restarts at smaller
    /// margins.
    #[cfg_attr(feature = "serde", serde(default = "polish_by_default"))]
    pub(crate) polish: bool,
    /// Most restarts from the best point after the chosen starts.
    #[cfg_attr(feature = "serde", serde(default = "restarts_by_default"))]
    pub(crate) restarts: usize,
}

#[cfg(feature = "serde")]
fn polish_by_default() -> bool {
    true
}

#[cfg(feature = "serde")]
fn restarts_by_default() -> usize {
    LocalSearch::new().restarts
}

impl Default for LocalSearch {
    fn default() -> Self {
        Self::new()
    }
}

impl LocalSearch {
    /// The most memory a solver may allocate for one start, 2 GiB: its
    /// dense workspace grows as the square of the variables and
    /// constraints (SLSQP needs about 3.5 n^2 + 4 n m numbers), so a run
    /// whose stage would need more is refused when it first meets the
    /// problem, before its first evaluation, with the figure.
    ///
    /// ```
    /// use hpsoga::{De, Error, LocalSearch, NoObserver, Run, RunOptions, Termination};
    /// use hpsoga::testfns::Sphere;
    ///
    /// let big = Sphere::new(20_000)?;
    /// let options = RunOptions::new(Termination::new().max_evaluations(10_000), 1)
    ///     .stage(LocalSearch::new());
    /// let mut run = Run::new(De::new().population(4), hpsoga::Problem::bounds(&big), options)?;
    /// let refused = run.minimize(&big, &mut NoObserver).unwrap_err();
    /// assert!(refused.to_string().contains("GB"), "{refused}");
    /// assert_eq!(run.evaluations(), 0);
    /// # Ok::<(), Error>(())
    /// ```
    pub const MAX_SOLVER_BYTES: u64 = 1 << 31;

    /// SLSQP on 40 % of the budget from up to 3 starts at least 0.05 apart
    /// (RMS, in the unit box), with a margin of 1e-3, equality tolerance
    /// 1e-4, difference step 1e-7, ending a start after 30 steps that
    /// improved its best by less than 1e-6 (relative).
    pub fn new() -> Self {
        LocalSearch {
            solver: LocalSolver::Slsqp,
            budget_share: 0.4,
            starts: 3,
            min_separation: 0.01,
            margin: 1e-3,
            equality_tolerance: 1e-4,
            step: 1e-7,
            stall: 30,
            tolerance: 1e-6,
            screen: None,
            exact_derivatives: None,
            polish: true,
            restarts: 10,
        }
    }

    /// The solver.
    pub fn solver(mut self, solver: LocalSolver) -> Self {
        self.solver = solver;
        self
    }

    /// The share of the run's evaluation budget kept for the local stage,
    /// in (0, 1). The engine stops at the rest; if it stops earlier (an
    /// iteration limit, a stall), the local stage gets all that is left.
    pub fn budget_share(mut self, share: f64) -> Self {
        self.budget_share = share;
        self
    }

    /// Most starts: the best point, then the engine's best remembered
    /// points that lie at least [`min_separation`](Self::min_separation)
    /// from every start already chosen. Each start gets an equal share of
    /// the stage's budget, and the starts run side by side on rayon's pool
    /// unless the run is serial (the same result either way).
    pub fn starts(mut self, n: usize) -> Self {
        self.starts = n;
        self
    }

    /// Least RMS distance, in the unit box, between two starts.
    pub fn min_separation(mut self, distance: f64) -> Self {
        self.min_separation = distance;
        self
    }

    /// How far inside each inequality constraint the solver aims, in the
    /// constraint's own units.
    pub fn margin(mut self, margin: f64) -> Self {
        self.margin = margin;
        self
    }

    /// Whether a start that settled on the constraints is polished:
    /// followed by restarts at a thousandth of the margin, down to a
    /// millionth, so that it ends on the constraints rather than a margin
    /// inside them (the default). A problem whose constraints are checked
    /// at sampled points only, as the formation problem's are at its RK4
    /// nodes, keeps its margin with `polish(false)`, which keeps the
    /// manoeuvre inside its envelope between the nodes too.
    ///
    /// ```
    /// use hpsoga::LocalSearch;
    ///
    /// assert!(LocalSearch::new().get_polish());
    /// assert!(!LocalSearch::new().polish(false).get_polish());
    /// ```
    pub fn polish(mut self, polish: bool) -> Self {
        self.polish = polish;
        self
    }

    /// Whether a settled start is polished ([`polish`](LocalSearch::polish)).
    pub fn get_polish(&self) -> bool {
        self.polish
    }

    /// At most this many restarts from the stage's best point once the
    /// chosen starts are done (10 by default; 0 for none). A restart gives
    /// the solver a fresh quasi-Newton model where the last one had
    /// stalled, and the restarts go on while each improves the best
    /// significantly ([`tolerance`](LocalSearch::tolerance)) and the
    /// budget leaves room for a few steps; the polishing restarts of
    /// [`polish`](LocalSearch::polish) are among them.
    ///
    /// ```
    /// use hpsoga::LocalSearch;
    ///
    /// assert_eq!(LocalSearch::new().get_restarts(), 10);
    /// assert_eq!(LocalSearch::new().restarts(1).get_restarts(), 1);
    /// ```
    pub fn restarts(mut self, restarts: usize) -> Self {
        self.restarts = restarts;
        self
    }

    /// The most restarts ([`restarts`](LocalSearch::restarts)).
    pub fn get_restarts(&self) -> usize {
        self.restarts
    }

    /// Tolerance of equality constraints, `|h| <= tolerance`.
    pub fn equality_tolerance(mut self, tolerance: f64) -> Self {
        self.equality_tolerance = tolerance;
        self
    }

    /// Forward-difference step in the unit box (backward at an upper
    /// bound).
    pub fn step(mut self, step: f64) -> Self {
        self.step = step;
        self
    }

    /// A start ends after this many solver steps without a significant
    /// improvement of its best point (not with IPOPT, whose iterates
    /// leave the boundary before they improve: it ends by its own
    /// convergence test or the budget).
    pub fn stall(mut self, steps: usize) -> Self {
        self.stall = steps;
        self
    }

    /// What counts as significant: a relative decrease of the objective
    /// (or of the violation, while infeasible) by more than this. It is
    /// also SLSQP's relative tolerance on the objective and IPOPT's KKT
    /// tolerance `tol`.
    pub fn tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// Constraint screening: the inequalities that hold by more than
    /// `slack` at a start (value below `-slack`, after the margin) reach
    /// the solver as one constraint, their maximum, instead of one row
    /// each, for the whole start. The maximum holds exactly when each of
    /// them does, so no constraint is dropped; what is lost is only the
    /// separate linearisation of constraints far from binding, and what is
    /// gained is a smaller quadratic subproblem at every step (SLSQP's cost
    /// grows with its rows). Off by default (`None`): the slack is in the
    /// problem's own constraint units.
    ///
    /// ```
    /// use hpsoga::LocalSearch;
    ///
    /// assert!(LocalSearch::new().screen(Some(0.25)).validate().is_ok());
    /// assert!(LocalSearch::new().screen(Some(-1.0)).validate().is_err());
    /// assert_eq!(LocalSearch::new().get_screen(), None);
    /// ```
    pub fn screen(mut self, slack: Option<f64>) -> Self {
        self.screen = slack;
        self
    }

    /// SLSQP's gradients from the problem's own derivatives
    /// ([`Problem::derivatives`](crate::Problem::derivatives)) where it
    /// offers them, each call counted against the budget as `cost`
    /// evaluations (what it costs next to one evaluation: 4 to 5.4 for
    /// the formation problem's exact Jacobian, measured in
    /// `cargo bench --bench formation -- jacobian`); `None` (the default):
    /// forward differences, one neighbour per coordinate. A problem
    /// without derivatives is differenced either way.
    ///
    /// ```
    /// use hpsoga::LocalSearch;
    /// let local = LocalSearch::new().exact_derivatives(Some(40));
    /// assert_eq!(local.get_exact_derivatives(), Some(40));
    /// assert!(LocalSearch::new().exact_derivatives(Some(0)).validate().is_err());
    /// ```
    pub fn exact_derivatives(mut self, cost: Option<u64>) -> Self {
        self.exact_derivatives = cost;
        self
    }

    /// The cost of one call of the problem's derivatives, if SLSQP uses
    /// them ([`exact_derivatives`](LocalSearch::exact_derivatives)).
    pub fn get_exact_derivatives(&self) -> Option<u64> {
        self.exact_derivatives
    }

    /// The screening slack, if constraints are screened
    /// ([`screen`](LocalSearch::screen)).
    pub fn get_screen(&self) -> Option<f64> {
        self.screen
    }

    /// The solver.
    pub fn get_solver(&self) -> LocalSolver {
        self.solver
    }

    /// The share of the budget.
    pub fn get_budget_share(&self) -> f64 {
        self.budget_share
    }

    /// Most starts.
    pub fn get_starts(&self) -> usize {
        self.starts
    }

    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad value.
    pub fn validate(&self) -> Result<()> {
        let open_unit = |v: f64| v > 0.0 && v < 1.0;
        if !open_unit(self.budget_share) {
            return Err(Error::setting(
                "budget_share",
                self.budget_share,
                "a share in (0, 1)",
            ));
        }
        if self.starts == 0 {
            return Err(Error::setting("starts", 0, "at least 1 start"));
        }
        if self.solver == LocalSolver::Ipopt && !cfg!(feature = "ipopt") {
            return Err(Error::setting(
                "local solver",
                "ipopt",
                "a build of the crate with its ipopt feature (cargo add hpsoga --features ipopt)",
            ));
        }
        if self.exact_derivatives == Some(0) {
            return Err(Error::setting(
                "exact_derivatives",
                "Some(0)",
                "a cost of at least 1 evaluation per call",
            ));
        }
        if !(self.min_separation.is_finite() && self.min_separation >= 0.0) {
            return Err(Error::setting(
                "min_separation",
                self.min_separation,
                "a finite distance >= 0",
            ));
        }
        if !(self.margin.is_finite() && self.margin >= 0.0) {
            return Err(Error::setting(
                "margin",
                self.margin,
                "a finite margin >= 0",
            ));
        }
        if !(self.equality_tolerance.is_finite() && self.equality_tolerance > 0.0) {
            return Err(Error::setting(
                "equality_tolerance",
                self.equality_tolerance,
                "a finite tolerance > 0",
            ));
        }
        if !(self.step > 0.0 && self.step <= 0.1) {
            return Err(Error::setting("step", self.step, "a step in (0, 0.1]"));
        }
        if self.stall == 0 {
            return Err(Error::setting("stall", 0, "at least 1 step"));
        }
        if !(self.tolerance.is_finite() && self.tolerance >= 0.0) {
            return Err(Error::setting(
                "tolerance",
                self.tolerance,
                "a finite tolerance >= 0",
            ));
        }
        if let Some(slack) = self.screen
            && !(slack.is_finite() && slack > 0.0)
        {
            return Err(Error::setting(
                "screen",
                slack,
                "a finite slack > 0 (or no screening)",
            ));
        }
        if let LocalSolver::Cobyla { initial_step } = self.solver
            && !(initial_step > 0.0 && initial_step <= 1.0)
        {
            return Err(Error::setting(
                "initial_step",
                initial_step,
                "a fraction in (0, 1]",
            ));
        }
        Ok(())
    }
}
