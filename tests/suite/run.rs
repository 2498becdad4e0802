//! The run loop: ask/tell by hand against `minimize`, misuse of ask/tell,
//! warm starts, what observers see, and how a report reads.

use hpsoga::Cmaes;
use hpsoga::testfns::Rastrigin;
use hpsoga::{
    Bounds, Control, De, Engine, Error, Evaluation, EvaluationFailure, EvaluationResult, Ga,
    Hpsoga, Lshade, NoObserver, Optimizer, Population, Problem, Progress, Pso, Ranking, Run,
    RunOptions, StopReason, Termination,
};

/// A problem with a constraint, failures and NaNs, so that every branch of
/// the run's bookkeeping is taken.
struct Awkward(Bounds);

impl Problem for Awkward {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        if x[0] > 1.8 {
            return Err(EvaluationFailure::new("diverged"));
        }
        if x[1] < -1.9 {
            return Ok(Evaluation::feasible(f64::NAN));
        }
        let f: f64 = x.iter().map(|v| (v - 0.3) * (v - 0.3)).sum();
        Ok(Evaluation::new(f, (0.5 - x[0] - x[1]).max(0.0)))
    }
}

fn awkward() -> Awkward {
    Awkward(Bounds::uniform(4, -2.0, 2.0).unwrap())
}

/// Runs `engine` by hand: the caller's own loop evaluates every row.
fn by_hand<E: Engine>(engine: E, problem: &dyn Problem, options: RunOptions) -> hpsoga::Report {
    let dim = problem.dimension();
    let mut run = Run::new(engine, problem.bounds(), options).unwrap();
    while !run.is_finished() {
        let results: Vec<EvaluationResult> =
            run.ask().chunks(dim).map(|x| problem.evaluate(x)).collect();
        run.tell(&results).unwrap();
    }
    run.into_report()
}

fn by_minimize<E: Engine>(engine: E, problem: &dyn Problem, options: RunOptions) -> hpsoga::Report {
    let mut run = Run::new(engine, problem.bounds(), options).unwrap();
    run.minimize(problem, &mut NoObserver).unwrap()
}

#[test]
fn ask_tell_by_hand_equals_minimize_for_every_engine() {
    let p = awkward();
    for ranking in [Ranking::Penalty, Ranking::Feasibility] {
        // 1,234 is no multiple of any population: the last batch is cut.
        let options =
            RunOptions::new(Termination::new().max_evaluations(1_234), 9).ranking(ranking);
        macro_rules! check {
            ($engine:expr) => {{
                let a = by_hand($engine, &p, options.clone());
                let b = by_minimize($engine, &p, options.clone());
                let c = $engine
                    .minimize_with(&p, &options, &mut NoObserver)
                    .unwrap();
                assert!(a.same_outcome(&b), "{}", Optimizer::name(&$engine));
                assert!(a.same_outcome(&c), "{}", Optimizer::name(&$engine));
                assert_eq!(a.evaluations, 1_234);
                assert!(a.invalid_evaluations > 0);
            }};
        }
        check!(Pso::new());
        check!(Ga::new());
        check!(Hpsoga::new());
        check!(De::new().population(20));
        check!(Lshade::new(4).population(30));
        check!(Lshade::jso(4));
        check!(Cmaes::new(4));
    }
}

#[test]
fn asking_twice_gives_the_same_rows_and_misuse_is_an_error() {
    let p = awkward();
    let options = RunOptions::new(Termination::new().max_iterations(3), 1);
    let mut run = Run::new(Pso::new().population(5), p.bounds(), options).unwrap();
    assert!(matches!(run.tell(&[]), Err(Error::OutOfOrder(_))));
    let first = run.ask().to_vec();
    assert_eq!(first.len(), 5 * 4);
    assert_eq!(run.ask(), first.as_slice());
    // The wrong number of results leaves the run as it was.
    let short = vec![Ok(Evaluation::feasible(1.0)); 4];
    assert!(matches!(
        run.tell(&short),
        Err(Error::LengthMismatch {
            actual: 4,
            expected: 5,
            ..
        })
    ));
    assert_eq!(run.evaluations(), 0);
    let ok = vec![Ok(Evaluation::feasible(1.0)); 5];
    assert_eq!(run.tell(&ok).unwrap(), None);
    assert_eq!(run.evaluations(), 5);
    assert!(matches!(run.tell(&ok), Err(Error::OutOfOrder(_))));
    while !run.is_finished() {
        let n = run.ask().len() / 4;
        run.tell(&vec![Ok(Evaluation::feasible(1.0)); n]).unwrap();
    }
    assert_eq!(run.stop_reason(), Some(StopReason::MaxIterations));
    assert!(run.ask().is_empty());
    assert!(matches!(run.tell(&[]), Err(Error::OutOfOrder(_))));
}

#[test]
fn a_warm_start_begins_with_the_given_points_and_fills_the_rest_inside_the_bounds() {
    let p = awkward();
    let given = vec![0.1, 0.2, 0.3, 0.4, -1.0, -1.0, 1.0, 1.0];
    let options = RunOptions::new(Termination::new().max_iterations(1), 3)
        .initial_population(Population::from_points(4, given.clone()).unwrap());
    let mut run = Run::new(Ga::new().population(6), p.bounds(), options.clone()).unwrap();
    let first = run.ask().to_vec();
    assert_eq!(&first[..8], given.as_slice());
    assert_eq!(first.len(), 6 * 4);
    assert!(first[8..].chunks(4).all(|x| p.bounds().contains(x)));
    // A warm start from a finished run's population is a valid start.
    let report = Ga::new()
        .population(6)
        .minimize_with(&p, &options, &mut NoObserver)
        .unwrap();
    assert_eq!(report.population.len(), 6);
    assert!(report.population.is_evaluated());
    let again = RunOptions::new(Termination::new().max_iterations(1), 4)
        .initial_population(report.population.clone());
    let next = Ga::new()
        .population(6)
        .minimize_with(&p, &again, &mut NoObserver)
        .unwrap();
    // The best of the warm start is at least as good as where it began.
    assert!(
        Ranking::Feasibility
            .compare(&next.best, &report.best)
            .is_le()
    );
}

#[test]
fn the_observer_sees_the_population_and_its_evaluations() {
    let p = Rastrigin::new(3).unwrap();
    let mut sizes = Vec::new();
    let mut observer = |progress: &Progress| {
        let pop = progress.population;
        sizes.push(pop.len());
        assert_eq!(pop.dimension(), 3);
        assert_eq!(pop.evaluations().len(), pop.len());
        assert!(pop.points().chunks(3).all(|x| p.bounds().contains(x)));
        // The best so far is no worse than any member of the population.
        assert!(
            pop.evaluations()
                .iter()
                .all(|e| progress.best.objective <= e.objective)
        );
        Control::Continue
    };
    let options = RunOptions::new(Termination::new().max_iterations(10), 2);
    Hpsoga::new()
        .population(12)
        .minimize_with(&p, &options, &mut observer)
        .unwrap();
    assert_eq!(sizes, vec![12; 11]);
}

#[test]
fn a_report_says_plainly_when_its_best_is_infeasible() {
    /// x0 + x1 >= 10 cannot hold in [0, 1]^2.
    struct Impossible(Bounds);
    impl Problem for Impossible {
        fn bounds(&self) -> &Bounds {
            &self.0
        }
        fn evaluate(&self, x: &[f64]) -> EvaluationResult {
            Ok(Evaluation::new(x[0], 10.0 - x[0] - x[1]))
        }
    }
    let p = Impossible(Bounds::uniform(2, 0.0, 1.0).unwrap());
    let r = Pso::new()
        .minimize(&p, &Termination::new().max_iterations(20), 1)
        .unwrap();
    assert!(!r.best.is_feasible());
    let text = r.to_string();
    assert!(text.starts_with("INFEASIBLE"), "{text}");
    assert!(text.contains("MaxIterations"), "{text}");
}

#[test]
fn a_problem_with_other_bounds_than_the_run_is_refused() {
    let options = RunOptions::new(Termination::new().max_iterations(2), 0);
    let mut run = Run::new(Pso::new(), &Bounds::uniform(3, 0.0, 1.0).unwrap(), options).unwrap();
    let other = Rastrigin::new(3).unwrap();
    assert!(run.minimize(&other, &mut NoObserver).is_err());
    assert_eq!(run.evaluations(), 0);
}

/// A population too large for memory is refused before anything is
/// allocated, naming the setting, instead of aborting the process.
#[test]
fn a_population_too_large_is_refused_before_it_is_allocated() {
    use hpsoga::{Bounds, De, MAX_POPULATION_VALUES, Pso};
    let bounds = Bounds::uniform(256, -1.0, 1.0).unwrap();
    let options = || RunOptions::new(Termination::new().max_iterations(1), 1);
    for size in [usize::MAX, MAX_POPULATION_VALUES / 256 + 1] {
        let err = Run::new(Pso::new().population(size), &bounds, options()).unwrap_err();
        assert!(err.to_string().contains("population"), "{err}");
        assert!(Run::new(De::new().population(size), &bounds, options()).is_err());
    }
    assert!(
        Run::new(
            Pso::new().population(MAX_POPULATION_VALUES / 256),
            &Bounds::uniform(1, 0.0, 1.0).unwrap(),
            options()
        )
        .is_ok()
    );
}
