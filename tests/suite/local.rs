//! The local stage: analytic optima reached, the budget and history kept,
//! the same bits on one thread or many, failures survived, bad settings
//! refused, and the formation problem refined into a solution.

use hpsoga::formation::{FormationProblem, Scenario};
use hpsoga::testfns::Rosenbrock;
use hpsoga::{
    Bounds, ConstrainedProblem, ConstraintCounts, De, Error, Evaluation, EvaluationFailure,
    EvaluationResult, Hpsoga, LocalSearch, LocalSolver, LocalStop, NoObserver, Optimizer,
    Parallelism, Problem, Pso, Ranking, Report, Run, RunOptions, Termination, VectorConstrained,
};

/// Minimise x0 + x1 subject to x0 x1 >= 1 and x0 = 2 x1: the optimum is
/// x = (sqrt 2, 1 / sqrt 2), f = 3 / sqrt 2.
struct Hyperbola(Bounds);

impl ConstrainedProblem for Hyperbola {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(1, 1)
    }
    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        h: &mut [f64],
    ) -> Result<f64, EvaluationFailure> {
        g[0] = 1.0 - x[0] * x[1];
        h[0] = x[0] - 2.0 * x[1];
        Ok(x[0] + x[1])
    }
}

fn hyperbola() -> VectorConstrained<Hyperbola> {
    VectorConstrained::new(Hyperbola(Bounds::uniform(2, 0.0, 4.0).unwrap())).unwrap()
}

fn with_local(limit: u64, seed: u64, local: LocalSearch) -> RunOptions {
    RunOptions::new(Termination::new().max_evaluations(limit), seed).stage(local)
}

fn minimize<E: hpsoga::Engine>(engine: E, problem: &dyn Problem, options: RunOptions) -> Report {
    Run::new(engine, problem.bounds(), options)
        .unwrap()
        .minimize(problem, &mut NoObserver)
        .unwrap()
}

#[test]
fn reaches_the_analytic_optimum_of_a_problem_with_an_equality() {
    let problem = hyperbola();
    // A short engine stage, so that the answer is the local solver's.
    let local = LocalSearch::new().budget_share(0.8).margin(1e-9);
    let report = minimize(
        De::new().population(10),
        &problem,
        with_local(1_000, 4, local),
    );
    let optimum = 1.5 * 2f64.sqrt();
    assert!(report.best.is_feasible(), "{report}");
    assert!(
        (report.best.objective - optimum).abs() < 1e-4,
        "{} against {optimum}",
        report.best.objective
    );
    assert!((report.best_point[0] - 2f64.sqrt()).abs() < 1e-3);
}

#[test]
fn solves_rosenbrock_from_an_engine_that_has_not() {
    // Rosenbrock's minimum is 0 at (1, ..., 1).
    let problem = Rosenbrock::new(10).unwrap();
    let budget = Termination::new().max_evaluations(20_000);
    let alone = Pso::new()
        .minimize(&problem, &budget, 9)
        .unwrap()
        .best
        .objective;
    let options = RunOptions::new(budget, 9).stage(LocalSearch::new());
    let report = minimize(Pso::new(), &problem, options);
    // Forward differences limit how close to 0 it gets: about 1e-7.
    assert!(report.best.objective < 1e-5, "{report}");
    assert!(
        alone > 100.0 * report.best.objective,
        "PSO alone reached {alone}"
    );
}

#[test]
fn spends_the_same_budget_and_records_every_step() {
    let problem = Rosenbrock::new(6).unwrap();
    let report = minimize(
        Hpsoga::new().population(20),
        &problem,
        with_local(5_000, 2, LocalSearch::new().budget_share(0.5).starts(3)),
    );
    let local = report.local.as_ref().unwrap();
    assert!(report.evaluations <= 5_000);
    assert_eq!(local.engine_evaluations, 2_500);
    assert_eq!(
        local.engine_evaluations + local.evaluations,
        report.evaluations
    );
    assert_eq!(
        local.starts.iter().map(|s| s.evaluations).sum::<u64>(),
        local.evaluations
    );
    assert_eq!(report.history.len(), report.iterations + 1);
    assert_eq!(
        report.history.last().unwrap().evaluations,
        report.evaluations
    );
    // The best never gets worse, through the engine and the local stage.
    let ranking = Ranking::default();
    for w in report.history.windows(2) {
        assert!(!ranking.is_better(&w[0].best, &w[1].best));
        assert!(w[0].evaluations <= w[1].evaluations);
    }
    for start in &local.starts {
        assert!(!ranking.is_better(&start.from, &start.to));
        assert_eq!(problem.evaluate(&start.point), Ok(start.to));
    }
    // The run's best is the best of every start, and its point is the
    // point that gave it (the starts' records reach the run after they
    // ran, points only where they could be the best).
    assert_eq!(problem.evaluate(&report.best_point), Ok(report.best));
    assert!(
        local
            .starts
            .iter()
            .all(|s| !ranking.is_better(&s.to, &report.best))
    );
}

#[test]
fn same_bits_on_one_thread_or_many() {
    let problem = hyperbola();
    let run = |parallelism| {
        let options = with_local(3_000, 11, LocalSearch::new()).parallelism(parallelism);
        minimize(Pso::new().population(20), &problem, options)
    };
    let serial = run(Parallelism::Serial);
    // Several starts, so that they run side by side on the pool.
    assert!(serial.local.as_ref().is_some_and(|l| l.starts.len() >= 2));
    assert!(serial.same_outcome(&run(Parallelism::Parallel)));
    assert!(serial.same_outcome(&run(Parallelism::Auto)));
    assert!(serial.local.as_ref().is_some_and(|l| l.evaluations > 0));
}

#[test]
fn cobyla_refines_without_gradients() {
    let problem = hyperbola();
    let local = LocalSearch::new()
        .solver(LocalSolver::Cobyla { initial_step: 0.05 })
        .budget_share(0.8)
        .margin(1e-9);
    let report = minimize(
        De::new().population(10),
        &problem,
        with_local(1_500, 4, local),
    );
    assert!(report.best.is_feasible());
    assert!((report.best.objective - 1.5 * 2f64.sqrt()).abs() < 1e-3);
}

/// Minimise -x0 - x1 in [0, 1]^2: the evaluation fails beyond x0 = 0.6 and
/// is NaN beyond x1 = 0.7, so every step towards the corner meets one.
struct Cliff(Bounds);

impl Problem for Cliff {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        if x[0] > 0.6 {
            return Err(EvaluationFailure::new("beyond the cliff"));
        }
        if x[1] > 0.7 {
            return Ok(Evaluation::feasible(f64::NAN));
        }
        Ok(Evaluation::feasible(-x[0] - x[1]))
    }
}

#[test]
fn failures_end_a_start_with_its_best_never_the_run() {
    let problem = Cliff(Bounds::uniform(2, 0.0, 1.0).unwrap());
    let report = minimize(
        Pso::new().population(10),
        &problem,
        with_local(2_000, 5, LocalSearch::new().budget_share(0.5)),
    );
    assert!(report.best.is_valid());
    assert!(report.best_point[0] <= 0.6 && report.best_point[1] <= 0.7);
    assert!(report.invalid_evaluations > 0);
    let local = report.local.unwrap();
    assert!(!local.starts.is_empty());
    // Three starts and at most ten restarts, however little each gains.
    assert!(local.starts.len() <= 13, "{} starts", local.starts.len());
    for s in &local.starts {
        assert!(s.to.is_valid());
        assert!(s.point[0] <= 0.6 && s.point[1] <= 0.7);
    }
    // The corner of the feasible part is -1.3.
    assert!(report.best.objective >= -1.3);
}

#[test]
fn bad_settings_are_refused_by_name() {
    let bounds = Bounds::uniform(2, 0.0, 1.0).unwrap();
    let name_of =
        |local: LocalSearch| match Run::new(Pso::new(), &bounds, with_local(1_000, 1, local)) {
            Err(Error::InvalidSetting { name, .. }) => name,
            other => panic!("expected a refusal, got {:?}", other.map(|_| ())),
        };
    assert_eq!(
        name_of(LocalSearch::new().budget_share(0.0)),
        "budget_share"
    );
    assert_eq!(
        name_of(LocalSearch::new().budget_share(1.0)),
        "budget_share"
    );
    assert_eq!(
        name_of(LocalSearch::new().budget_share(f64::NAN)),
        "budget_share"
    );
    assert_eq!(name_of(LocalSearch::new().starts(0)), "starts");
    assert_eq!(name_of(LocalSearch::new().screen(Some(0.0))), "screen");
    assert_eq!(name_of(LocalSearch::new().screen(Some(f64::NAN))), "screen");
    assert_eq!(name_of(LocalSearch::new().margin(-1.0)), "margin");
    assert_eq!(name_of(LocalSearch::new().step(0.0)), "step");
    assert_eq!(name_of(LocalSearch::new().stall(0)), "stall");
    assert_eq!(
        name_of(LocalSearch::new().min_separation(f64::INFINITY)),
        "min_separation"
    );
    assert_eq!(
        name_of(LocalSearch::new().equality_tolerance(0.0)),
        "equality_tolerance"
    );
    assert_eq!(
        name_of(LocalSearch::new().solver(LocalSolver::Cobyla { initial_step: 2.0 })),
        "initial_step"
    );
    // A local stage takes a share of an evaluation limit: it needs one.
    let by_iterations =
        RunOptions::new(Termination::new().max_iterations(10), 1).stage(LocalSearch::new());
    assert!(matches!(
        Run::new(Pso::new(), &bounds, by_iterations),
        Err(Error::InvalidSetting { name: "stage", .. })
    ));
}

#[test]
fn refine_by_hand_after_an_ask_tell_loop() {
    let problem = hyperbola();
    let options = with_local(2_000, 3, LocalSearch::new());
    let mut run = Run::new(De::new().population(10), problem.bounds(), options).unwrap();
    let early = run.refine(&problem).map(|_| ());
    assert!(matches!(early, Err(Error::OutOfOrder(_))));
    while !run.is_finished() {
        let results: Vec<_> = run.ask().chunks(2).map(|x| problem.evaluate(x)).collect();
        run.tell(&results).unwrap();
    }
    assert_eq!(run.evaluations(), 1_200);
    let spent = run.refine(&problem).unwrap().evaluations;
    assert_eq!(run.evaluations(), 1_200 + spent);
    // Once only.
    assert_eq!(run.refine(&problem).unwrap().evaluations, spent);
    assert_eq!(run.evaluations(), 1_200 + spent);

    let plain = RunOptions::new(Termination::new().max_evaluations(100), 1);
    let mut run = Run::new(De::new().population(10), problem.bounds(), plain).unwrap();
    assert!(matches!(
        run.refine(&problem).map(|_| ()),
        Err(Error::InvalidSetting { name: "stage", .. })
    ));
}

#[test]
fn turns_the_reference_scenario_into_a_solution() {
    // An engine stage far too short to find a solution alone, then SLSQP.
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let options = with_local(
        40_000,
        2013,
        LocalSearch::new().budget_share(0.75).starts(1),
    )
    .parallelism(Parallelism::Parallel);
    let report = minimize(Hpsoga::new().population(100), &problem, options);
    let local = report.local.as_ref().unwrap();
    let engine_best = local.starts[0].from;
    assert!(!engine_best.is_feasible(), "the engine alone solved it");
    let a = problem.assess(&report.best_point).unwrap();
    assert!(a.is_solution, "{report}");
    // No manoeuvre of this discretisation beats the optimum a gradient
    // optimal-control solver finds for it, 104.8 s.
    assert!(a.terminal_time_s > 104.0);
    assert_ne!(local.starts[0].stop, LocalStop::EvaluationFailed);
}

/// A problem with no constraints of its own: its finite differences carry
/// no constraint rows, on one thread or many.
#[test]
fn an_unconstrained_problem_gets_the_same_bits_on_many_threads() {
    let problem = hpsoga::testfns::Rosenbrock::new(4).unwrap();
    let run = |parallelism| {
        let options = with_local(4_000, 5, LocalSearch::new()).parallelism(parallelism);
        minimize(Pso::new().population(20), &problem, options)
    };
    let serial = run(Parallelism::Serial);
    let local = serial.local.as_ref().unwrap();
    assert!(local.evaluations > 0);
    let first = &local.starts[0];
    assert!(
        first.to.objective < first.from.objective,
        "the local stage improved nothing"
    );
    assert!(serial.same_outcome(&run(Parallelism::Parallel)));
}

/// Minimise sum x_i subject to x_i >= 1 / 2 (binding at the optimum) and
/// x_i <= 9 (never binding): the optimum is x = 1/2 everywhere, f = d / 2.
struct FloorAndCeiling(Bounds);

impl ConstrainedProblem for FloorAndCeiling {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(2 * self.0.dimension(), 0)
    }
    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        _h: &mut [f64],
    ) -> Result<f64, EvaluationFailure> {
        let d = x.len();
        for (i, v) in x.iter().enumerate() {
            g[i] = 0.5 - v;
            g[d + i] = v - 9.0;
        }
        Ok(x.iter().sum())
    }
}

#[test]
fn screening_merges_the_far_constraints_and_keeps_the_optimum() {
    let d = 6;
    let problem =
        VectorConstrained::new(FloorAndCeiling(Bounds::uniform(d, 0.0, 10.0).unwrap())).unwrap();
    let run = |screen: Option<f64>| {
        let local = LocalSearch::new()
            .budget_share(0.8)
            .margin(1e-9)
            .starts(1)
            .screen(screen);
        minimize(
            De::new().population(12),
            &problem,
            with_local(3_000, 7, local),
        )
    };
    let plain = run(None);
    let screened = run(Some(1.0));
    for report in [&plain, &screened] {
        assert!(report.best.is_feasible(), "{report}");
        assert!(
            (report.best.objective - 0.5 * d as f64).abs() < 1e-6,
            "{} against {}",
            report.best.objective,
            0.5 * d as f64
        );
    }
    let first = |r: &Report| r.local.as_ref().unwrap().starts[0].solver_constraints;
    assert_eq!(first(&plain), 2 * d);
    // After 600 evaluations of a linear objective the engine's best is
    // within 1 of every floor (none merged: they are what binds) and far
    // below every ceiling (all merged into one column).
    assert_eq!(first(&screened), d + 1, "{screened}");
}

/// The hyperbola with its derivatives: f = x0 + x1, g = 1 - x0 x1,
/// h = x0 - 2 x1.
struct ExactHyperbola(Hyperbola);

impl ConstrainedProblem for ExactHyperbola {
    fn bounds(&self) -> &Bounds {
        self.0.bounds()
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        self.0.constraint_counts()
    }
    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        h: &mut [f64],
    ) -> Result<f64, EvaluationFailure> {
        self.0.objective_and_constraints(x, g, h)
    }
    fn derivative_pattern(&self) -> Option<hpsoga::Sparsity> {
        Some(hpsoga::Sparsity::dense(2, 2))
    }
    fn derivatives(
        &self,
        x: &[f64],
        gradient: &mut [f64],
        jacobian: &mut [f64],
    ) -> Result<(), EvaluationFailure> {
        gradient.copy_from_slice(&[1.0, 1.0]);
        jacobian.copy_from_slice(&[-x[1], -x[0], 1.0, -2.0]);
        Ok(())
    }
}

/// SLSQP on the problem's own derivatives reaches the same analytic
/// optimum, and each call of them is counted as its declared cost: the
/// run's evaluations are the points evaluated plus the calls times the
/// cost, never more than the budget.
#[test]
fn exact_derivatives_reach_the_optimum_and_are_counted_at_their_cost() {
    let problem = VectorConstrained::new(ExactHyperbola(Hyperbola(
        Bounds::uniform(2, 0.0, 4.0).unwrap(),
    )))
    .unwrap();
    assert!(
        hpsoga::check_derivatives(&problem, &[1.0, 2.0], None)
            .unwrap()
            .worst_error()
            < 1e-8
    );
    let cost = 5;
    let local = LocalSearch::new()
        .budget_share(0.8)
        .margin(1e-9)
        .exact_derivatives(Some(cost));
    let report = minimize(
        De::new().population(10),
        &problem,
        with_local(1_000, 4, local),
    );
    let optimum = 1.5 * 2f64.sqrt();
    assert!(report.best.is_feasible(), "{report}");
    assert!((report.best.objective - optimum).abs() < 1e-4, "{report}");
    assert!(report.evaluations <= 1_000);
    let stage = report.local.as_ref().unwrap();
    for start in &stage.starts {
        // One point and one derivative call per step.
        assert_eq!(
            start.evaluations,
            start.steps as u64 * (1 + cost),
            "{start:?}"
        );
    }
}

/// f = x0 on [0, 1]^10 with g0 = 1 - sum(x) <= 0 and g1 = 0, a row that
/// holds exactly and so can never hold with a margin (SLSQP failed on it,
/// and then asked for points of NaN, while the stage asked it for one).
/// The problem is never handed a point that is not a number or lies
/// outside its box, and the row is held without the margin.
struct NeverWithMargin {
    bounds: Bounds,
    bad: std::sync::atomic::AtomicUsize,
}

impl ConstrainedProblem for NeverWithMargin {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(2, 0)
    }
    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        _h: &mut [f64],
    ) -> Result<f64, EvaluationFailure> {
        if !self.bounds.contains(x) {
            self.bad.fetch_add(1, std::sync::atomic::Ordering::Relaxed);
        }
        g[0] = 1.0 - x.iter().sum::<f64>();
        g[1] = 0.0;
        Ok(x[0])
    }
}

#[test]
fn a_failing_solver_never_hands_the_problem_a_point_outside_its_box() {
    let problem = VectorConstrained::new(NeverWithMargin {
        bounds: Bounds::uniform(10, 0.0, 1.0).unwrap(),
        bad: std::sync::atomic::AtomicUsize::new(0),
    })
    .unwrap();
    let report = minimize(
        De::new().population(20),
        &problem,
        with_local(20_000, 1, LocalSearch::new()),
    );
    assert_eq!(
        problem
            .inner()
            .bad
            .load(std::sync::atomic::Ordering::Relaxed),
        0
    );
    assert!(report.best.objective.is_finite());
    assert!(report.best.is_feasible(), "{report}");
    // The optimum, f = 0 at x0 = 0, is reached; every start held the
    // constant row without the margin.
    assert!(report.best.objective < 1e-9, "{report}");
    let stage = report.local.as_ref().unwrap();
    assert!(
        stage.starts.iter().all(|s| s.rows_without_margin == 1),
        "{stage:?}"
    );
}

/// With the margin the solver is asked for (1e-3 of each scaled row) the
/// stage would end 0.17 % above the pressure vessel's optimum; a restart
/// from a converged start asks for a thousand times less, down to a
/// millionth, and the stage ends on the optimum itself, feasible.
#[test]
fn the_stage_ends_on_the_constraints_not_a_margin_away() {
    use crate::common::{PRESSURE_VESSEL_OPTIMUM, pressure_vessel};
    let problem = pressure_vessel();
    for seed in 0..3 {
        let options = with_local(60_000, seed, LocalSearch::new());
        let reports = [
            minimize(De::new(), &problem, options.clone()),
            minimize(Hpsoga::new(), &problem, options.clone()),
            minimize(Pso::new(), &problem, options.clone()),
            minimize(hpsoga::Ga::new(), &problem, options.clone()),
        ];
        for report in reports {
            let stage = report.local.as_ref().unwrap();
            assert!(report.best.is_feasible(), "seed {seed}: {report}");
            let gap = report.best.objective / PRESSURE_VESSEL_OPTIMUM - 1.0;
            // A margin of 1e-3 costs 1.7e-3; what is left is the limit of
            // difference gradients (measured: 3e-9 to 2.4e-6).
            assert!(gap.abs() < 1e-5, "seed {seed}: gap {gap:e}, {stage:?}");
            let smallest = stage.starts.iter().map(|s| s.margin).fold(1.0, f64::min);
            assert!(smallest <= 1e-6, "seed {seed}: {stage:?}");
            let mut g = [0.0; 4];
            problem
                .constraints(&report.best_point, &mut g, &mut [])
                .unwrap();
            assert!(g.iter().all(|&v| v <= 0.0), "{g:?}");
            // The shell's thickness binds, not 1e-3 inside its bound.
            assert!(g[0] > -1e-5, "{g:?}");
        }
    }
}

/// Minimise x on [0, 10] subject to 1e6 (1 - x) <= 0, a row in units where
/// 1e6 is "a lot", as its measure says.
struct Huge(Bounds);

impl ConstrainedProblem for Huge {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(1, 0)
    }
    fn objective_and_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
        _: &mut [f64],
    ) -> Result<f64, EvaluationFailure> {
        g[0] = 1e6 * (1.0 - x[0]);
        Ok(x[0])
    }
}

/// The margin is in the row's scaled units: the first start ends 1e-3
/// inside the scaled row (x = 1.001), where the raw row would have put it
/// 1e-9 inside; the polishing restarts then end on the bound itself.
#[test]
fn the_margin_is_in_each_rows_own_scale() {
    let measure = hpsoga::ViolationMeasure::new(ConstraintCounts::new(1, 0))
        .unwrap()
        .with_inequality_scales(vec![1e6])
        .unwrap();
    let problem =
        VectorConstrained::with_measure(Huge(Bounds::uniform(1, 0.0, 10.0).unwrap()), measure)
            .unwrap();
    assert_eq!(problem.constraint_scales(), Some(&[1e6][..]));
    // From x = 5, by hand (a stage outside a run).
    use hpsoga::{Stage, StageInput, StageSink};
    struct Best(f64);
    impl StageSink for Best {
        fn record(&mut self, _: &[f64], r: &EvaluationResult) {
            if let Ok(e) = r
                && e.is_feasible()
            {
                self.0 = self.0.min(e.objective);
            }
        }
        fn count(&mut self, _: &EvaluationResult) {}
        fn step(&mut self) -> hpsoga::Control {
            hpsoga::Control::Continue
        }
    }
    let x0 = [5.0];
    let e0 = problem.evaluate(&x0).unwrap();
    let mut best = Best(f64::INFINITY);
    let starts = LocalSearch::new()
        .run(StageInput::new(&problem, &x0, e0, 1_000), &mut best)
        .unwrap();
    assert_eq!(starts[0].margin, 1e-3);
    assert!((starts[0].to.objective - 1.001).abs() < 1e-9, "{starts:?}");
    let last = starts.last().unwrap();
    assert!(last.margin < 1e-3 && last.to.is_feasible(), "{starts:?}");
    assert!(best.0 - 1.0 < 1e-8, "{starts:?}");
}

/// After the stage the run's stop reason says what ended it: the stage
/// with budget left (SLSQP converges on a sphere), or the budget (too
/// little for Rosenbrock's valley); why the engine stopped is kept beside.
#[test]
fn the_stop_reason_says_what_ended_the_run() {
    use hpsoga::StopReason;
    let sphere = hpsoga::testfns::Sphere::new(4).unwrap();
    let report = minimize(
        De::new().population(10),
        &sphere,
        with_local(5_000, 1, LocalSearch::new()),
    );
    let stage = report.local.as_ref().unwrap();
    assert!(report.evaluations < 5_000, "{report}");
    assert_eq!(report.stop_reason, Some(StopReason::StageEnded));
    assert_eq!(stage.engine_stop, Some(StopReason::MaxEvaluations));
    let rosenbrock = Rosenbrock::new(10).unwrap();
    let report = minimize(
        De::new().population(10),
        &rosenbrock,
        with_local(1_000, 1, LocalSearch::new()),
    );
    assert!(report.evaluations > 990, "{report}");
    assert_eq!(report.stop_reason, Some(StopReason::MaxEvaluations));
}

/// The observer sees the stage's steps (an empty population: the engine
/// has ended) and can end it. With two starts, which run side by side,
/// each reaches the run whole, so a stop during the first ends the stage
/// before the second, on one thread or many alike.
#[test]
fn the_observer_sees_the_stage_and_can_stop_it() {
    use hpsoga::{Control, Progress, StopReason};
    let problem = Rosenbrock::new(6).unwrap();
    let run = |parallelism: Parallelism| {
        let mut stage_steps = 0;
        let mut observer = |p: &Progress| {
            if p.population.is_empty() {
                stage_steps += 1;
            }
            if stage_steps == 5 {
                Control::Stop
            } else {
                Control::Continue
            }
        };
        let options = with_local(20_000, 3, LocalSearch::new().starts(2).budget_share(0.5))
            .parallelism(parallelism);
        let report = Run::new(De::new().population(20), problem.bounds(), options)
            .unwrap()
            .minimize(&problem, &mut observer)
            .unwrap();
        (report, stage_steps)
    };
    let (serial, serial_steps) = run(Parallelism::Serial);
    let (parallel, parallel_steps) = run(Parallelism::Parallel);
    assert!(serial.same_outcome(&parallel), "{serial}\n{parallel}");
    assert_eq!(serial_steps, parallel_steps);
    assert_eq!(serial.stop_reason, Some(StopReason::ObserverStop));
    let stage = serial.local.as_ref().unwrap();
    // Both starts were chosen; the first reached the run whole, the
    // second never did, and no restart followed.
    assert_eq!(stage.starts.len(), 1, "{stage:?}");
    assert!(stage.starts[0].steps > 5, "{stage:?}");
    assert!(serial.evaluations < 20_000);
}

/// A local stage whose solver would need more than its documented memory
/// is refused with the figure before the run's first evaluation (COBYLA
/// at a million variables panicked inside its crate; SLSQP at 5 x 10^4
/// asked for tens of gigabytes).
#[test]
fn a_local_stage_too_large_for_memory_is_refused_before_any_evaluation() {
    use hpsoga::testfns::Sphere;
    for (solver, n) in [
        (LocalSolver::Slsqp, 50_000),
        (LocalSolver::Cobyla { initial_step: 0.1 }, 100_000),
        (LocalSolver::Cobyla { initial_step: 0.1 }, 1_000_000),
    ] {
        let problem = Sphere::new(n).unwrap();
        let options = RunOptions::new(Termination::new().max_evaluations(10_000), 1)
            .stage(LocalSearch::new().solver(solver));
        let mut run = Run::new(De::new().population(4), problem.bounds(), options).unwrap();
        let e = run
            .minimize(&problem, &mut NoObserver)
            .unwrap_err()
            .to_string();
        assert!(
            e.contains("GB") && e.contains(&format!("{n} variables")),
            "{e}"
        );
        assert_eq!(run.evaluations(), 0);
    }
}

/// Constraint scales of the wrong length, or not positive, are refused
/// before the first evaluation instead of being replaced by unit scales.
#[test]
fn constraint_scales_of_the_wrong_shape_are_refused() {
    struct Scaled(Bounds, Vec<f64>);
    impl Problem for Scaled {
        fn bounds(&self) -> &Bounds {
            &self.0
        }
        fn evaluate(&self, x: &[f64]) -> EvaluationResult {
            Ok(Evaluation::new(x[0], (0.5 - x[0]).max(0.0)))
        }
        fn constraint_counts(&self) -> ConstraintCounts {
            ConstraintCounts::new(1, 0)
        }
        fn constraints(
            &self,
            x: &[f64],
            g: &mut [f64],
            _: &mut [f64],
        ) -> Result<(), EvaluationFailure> {
            g[0] = 0.5 - x[0];
            Ok(())
        }
        fn constraint_scales(&self) -> Option<&[f64]> {
            Some(&self.1)
        }
    }
    for (scales, needle) in [
        (vec![1.0, 1.0], "length 2"),
        (vec![0.0], "row 0"),
        (vec![f64::NAN], "row 0"),
    ] {
        let p = Scaled(Bounds::uniform(2, 0.0, 1.0).unwrap(), scales);
        let options =
            RunOptions::new(Termination::new().max_evaluations(1_000), 1).stage(LocalSearch::new());
        let mut run = Run::new(De::new().population(4), p.bounds(), options).unwrap();
        let e = run.minimize(&p, &mut NoObserver).unwrap_err().to_string();
        assert!(e.contains(needle), "{e}");
        assert_eq!(run.evaluations(), 0);
    }
}

/// `restarts` bounds the restarts after the chosen starts: none with 0,
/// some by default where a start settles with budget left (the hyperbola
/// settles in a few steps of a large budget and is polished by restarts).
#[test]
fn restarts_follow_the_chosen_starts_up_to_their_limit() {
    let problem = hyperbola();
    let starts_run = |local: LocalSearch| {
        let report = minimize(
            De::new().population(10),
            &problem,
            with_local(20_000, 4, local.starts(1).budget_share(0.8)),
        );
        report.local.expect("the stage ran").starts.len()
    };
    assert_eq!(starts_run(LocalSearch::new().restarts(0)), 1);
    let two = starts_run(LocalSearch::new().restarts(2));
    assert!((2..=3).contains(&two), "{two} starts");
    assert!(starts_run(LocalSearch::new()) >= two);
}
