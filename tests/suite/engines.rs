//! Behaviour every engine must have, checked on each of them.

use std::sync::atomic::{AtomicU64, Ordering};

use hpsoga::Cmaes;
use hpsoga::operators::Selection;
use hpsoga::testfns::{Rastrigin, Sphere};
use hpsoga::{
    Bounds, Control, De, Error, Evaluation, EvaluationFailure, EvaluationResult, Ga, GeneticStep,
    Hpsoga, Inertia, Lshade, NoObserver, Observer, Optimizer, Parallelism, Population, Problem,
    Progress, Pso, Ranking, Report, RunOptions, StopReason, SwarmMove, Termination,
};

/// An engine with the run options a test runs it under.
struct Case {
    engine: Box<dyn Optimizer + Sync>,
    ranking: Ranking,
    parallelism: Parallelism,
}

impl Case {
    fn name(&self) -> &str {
        self.engine.name()
    }

    fn options(&self, t: &Termination, seed: u64) -> RunOptions {
        RunOptions::new(*t, seed)
            .ranking(self.ranking)
            .parallelism(self.parallelism)
    }

    fn minimize(&self, p: &dyn Problem, t: &Termination, seed: u64) -> Result<Report, Error> {
        self.minimize_observed(p, t, seed, &mut NoObserver)
    }

    fn minimize_observed(
        &self,
        p: &dyn Problem,
        t: &Termination,
        seed: u64,
        observer: &mut dyn Observer,
    ) -> Result<Report, Error> {
        self.engine
            .minimize_with(p, &self.options(t, seed), observer)
    }
}

/// Every engine, in its default settings and in the paper's where it has
/// them (at a population a test can afford). Evaluation is forced onto the
/// thread pool, so that the thread-count tests exercise it even on
/// problems this cheap.
fn engines(ranking: Ranking) -> Vec<Case> {
    let threads = Parallelism::Parallel;
    let case = |engine: Box<dyn Optimizer + Sync>, parallelism| Case {
        engine,
        ranking,
        parallelism,
    };
    vec![
        case(Box::new(Pso::new()), threads),
        case(Box::new(Ga::new()), threads),
        case(Box::new(Hpsoga::new()), threads),
        case(Box::new(Hpsoga::paper().population(40)), threads),
        case(
            Box::new(
                Pso::new().swarm(
                    SwarmMove::new()
                        .inertia(Inertia::ConstrictionAsInertia)
                        .c1(2.01)
                        .c2(2.01),
                ),
            ),
            Parallelism::Auto,
        ),
        case(Box::new(De::new().population(30)), threads),
        case(Box::new(Lshade::new(4).population(40)), threads),
        case(Box::new(Lshade::jso(4)), threads),
        case(Box::new(Cmaes::new(4)), threads),
    ]
}

/// Wraps a problem, counting evaluations and any point outside the bounds.
struct Guarded<P> {
    inner: P,
    calls: AtomicU64,
    outside: AtomicU64,
}

impl<P: Problem> Guarded<P> {
    fn new(inner: P) -> Self {
        Guarded {
            inner,
            calls: AtomicU64::new(0),
            outside: AtomicU64::new(0),
        }
    }
}

impl<P: Problem> Problem for Guarded<P> {
    fn bounds(&self) -> &Bounds {
        self.inner.bounds()
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        self.calls.fetch_add(1, Ordering::Relaxed);
        if !self.inner.bounds().contains(x) {
            self.outside.fetch_add(1, Ordering::Relaxed);
        }
        self.inner.evaluate(x)
    }
}

#[test]
fn no_point_outside_the_bounds_is_ever_evaluated() {
    for ranking in [Ranking::Penalty, Ranking::Feasibility] {
        for engine in engines(ranking) {
            let p = Guarded::new(crate::common::Corner {
                bounds: Bounds::uniform(8, -1.0, 1.0).unwrap(),
                target: 3.0,
            });
            let r = engine
                .minimize(&p, &Termination::new().max_evaluations(8_000), 5)
                .unwrap();
            assert_eq!(p.outside.load(Ordering::Relaxed), 0, "{}", engine.name());
            assert_eq!(p.calls.load(Ordering::Relaxed), r.evaluations);
            // The corner (1, ..., 1) is the optimum; the engines reach the wall.
            assert!(r.best.objective < 8.0 * 4.0 + 1.0, "{}", engine.name());
        }
    }
}

#[test]
fn max_evaluations_is_never_exceeded_even_by_the_last_batch() {
    for engine in engines(Ranking::Penalty) {
        for budget in [1, 39, 41, 1_001] {
            let p = Guarded::new(Sphere::new(3).unwrap());
            let r = engine
                .minimize(&p, &Termination::new().max_evaluations(budget), 1)
                .unwrap();
            let calls = p.calls.load(Ordering::Relaxed);
            assert_eq!(calls, r.evaluations);
            assert_eq!(calls, budget, "{} with budget {budget}", engine.name());
            assert_eq!(r.stop_reason, Some(StopReason::MaxEvaluations));
        }
    }
}

#[test]
fn the_best_never_gets_worse() {
    for ranking in [Ranking::Penalty, Ranking::Feasibility] {
        for engine in engines(ranking) {
            let p = ConstrainedSphere::new(6);
            let r = engine
                .minimize(&p, &Termination::new().max_iterations(150), 9)
                .unwrap();
            assert_eq!(r.history.len(), r.iterations + 1);
            for w in r.history.windows(2) {
                assert!(
                    ranking.compare(&w[1].best, &w[0].best).is_le(),
                    "{}: {:?} after {:?}",
                    engine.name(),
                    w[1],
                    w[0]
                );
            }
            if ranking == Ranking::Penalty {
                let v: Vec<f64> = r.best_values().collect();
                assert!(v.windows(2).all(|w| w[1] <= w[0]));
            }
            assert_eq!(r.history.last().unwrap().best, r.best);
            assert!(
                r.history
                    .windows(2)
                    .all(|w| w[1].evaluations > w[0].evaluations)
            );
            assert_eq!(r.history.last().unwrap().evaluations, r.evaluations);
        }
    }
}

fn run_on_threads(engine: &Case, threads: usize) -> Report {
    let pool = rayon::ThreadPoolBuilder::new()
        .num_threads(threads)
        .build()
        .unwrap();
    pool.install(|| {
        engine
            .minimize(
                &Rastrigin::new(12).unwrap(),
                &Termination::new().max_evaluations(6_123),
                77,
            )
            .unwrap()
    })
}

#[test]
fn same_seed_same_report_on_one_two_and_eight_threads() {
    for engine in engines(Ranking::Feasibility) {
        let one = run_on_threads(&engine, 1);
        let two = run_on_threads(&engine, 2);
        assert!(one.same_outcome(&two), "{}", engine.name());
        let eight = run_on_threads(&engine, 8);
        assert!(two.same_outcome(&eight), "{}", engine.name());
    }
}

#[test]
fn different_seeds_give_different_runs() {
    let t = Termination::new().max_iterations(5);
    let a = Pso::new()
        .minimize(&Sphere::new(4).unwrap(), &t, 1)
        .unwrap();
    let b = Pso::new()
        .minimize(&Sphere::new(4).unwrap(), &t, 2)
        .unwrap();
    assert_ne!(a.best_point, b.best_point);
}

#[test]
fn sphere_10d_below_1e_6_within_50_000_evaluations() {
    let engines: Vec<Box<dyn Optimizer>> = vec![
        Box::new(Pso::new()),
        Box::new(Ga::new()),
        Box::new(Hpsoga::new()),
    ];
    for engine in engines {
        for seed in 0..3 {
            let r = engine
                .minimize(
                    &Sphere::new(10).unwrap(),
                    &Termination::new().max_evaluations(50_000),
                    seed,
                )
                .unwrap();
            assert!(r.evaluations <= 50_000);
            assert!(
                r.best.objective < 1e-6,
                "{} seed {seed}: {}",
                engine.name(),
                r.best.objective
            );
        }
    }
}

/// Minimise sum x_i^2 subject to sum x_i >= 1 in [-2, 2]^n: the optimum is
/// on the constraint, at x_i = 1 / n, with value 1 / n.
struct ConstrainedSphere(Bounds);

impl ConstrainedSphere {
    fn new(n: usize) -> Self {
        ConstrainedSphere(Bounds::uniform(n, -2.0, 2.0).unwrap())
    }
}

impl Problem for ConstrainedSphere {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        let f = x.iter().map(|v| v * v).sum();
        let g = 1.0 - x.iter().sum::<f64>();
        Ok(Evaluation::new(f, g.max(0.0)))
    }
}

#[test]
fn constrained_optimum_on_the_constraint_under_feasibility_rules() {
    let n = 5;
    // The default ranking is Deb's feasibility rules.
    let engines: Vec<Box<dyn Optimizer>> = vec![
        Box::new(Pso::new()),
        Box::new(Ga::new()),
        Box::new(Hpsoga::new()),
        Box::new(De::new().population(40)),
        Box::new(Lshade::new(5)),
        Box::new(Lshade::jso(5)),
        Box::new(Cmaes::new(5)),
    ];
    for engine in engines {
        let r = engine
            .minimize(
                &ConstrainedSphere::new(n),
                &Termination::new().max_evaluations(40_000),
                3,
            )
            .unwrap();
        assert!(r.best.is_feasible(), "{}: {:?}", engine.name(), r.best);
        let optimum = 1.0 / n as f64;
        assert!(
            (r.best.objective - optimum).abs() < 1e-3,
            "{}: {} against {optimum}",
            engine.name(),
            r.best.objective
        );
        for &xi in &r.best_point {
            assert!((xi - optimum).abs() < 0.03, "{}: {xi}", engine.name());
        }
    }
}

/// NaN above the plane x0 > 0.5, a failure below x0 < -0.5, a sphere in
/// between.
struct Treacherous(Bounds);

impl Problem for Treacherous {
    fn bounds(&self) -> &Bounds {
        &self.0
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        if x[0] > 0.5 {
            Ok(Evaluation::feasible(f64::NAN))
        } else if x[0] < -0.5 {
            Err(EvaluationFailure::new("blew up"))
        } else if x[1] > 0.9 {
            Ok(Evaluation::feasible(f64::NEG_INFINITY))
        } else {
            Ok(Evaluation::feasible(x.iter().map(|v| v * v).sum()))
        }
    }
}

#[test]
fn nan_failed_and_infinite_evaluations_are_counted_and_never_best() {
    for ranking in [Ranking::Penalty, Ranking::Feasibility] {
        for engine in engines(ranking) {
            let p = Treacherous(Bounds::uniform(3, -1.0, 1.0).unwrap());
            let r = engine
                .minimize(&p, &Termination::new().max_evaluations(4_000), 2)
                .unwrap();
            assert!(r.invalid_evaluations > 0, "{}", engine.name());
            assert!(r.best.is_valid(), "{}: {:?}", engine.name(), r.best);
            assert!(r.best_point[0].abs() <= 0.5 && r.best_point[1] <= 0.9);
            assert!(r.history.iter().all(|e| e.best.is_valid()));
        }
    }
}

#[test]
fn an_all_failing_problem_ends_normally_with_every_evaluation_counted() {
    struct Broken(Bounds);
    impl Problem for Broken {
        fn bounds(&self) -> &Bounds {
            &self.0
        }
        fn evaluate(&self, _: &[f64]) -> EvaluationResult {
            Err(EvaluationFailure::new("always"))
        }
    }
    for engine in engines(Ranking::Penalty) {
        let r = engine
            .minimize(
                &Broken(Bounds::uniform(2, 0.0, 1.0).unwrap()),
                &Termination::new().max_iterations(3),
                0,
            )
            .unwrap();
        assert_eq!(r.invalid_evaluations, r.evaluations);
        assert_eq!(r.best, Evaluation::WORST);
        assert_eq!(r.best_point.len(), 2);
    }
}

#[test]
fn each_termination_rule_ends_the_run_and_is_reported() {
    let sphere = Sphere::new(4).unwrap();
    for engine in engines(Ranking::Penalty) {
        let r = engine
            .minimize(&sphere, &Termination::new().max_iterations(7), 0)
            .unwrap();
        assert_eq!(
            (r.iterations, r.stop_reason),
            (7, Some(StopReason::MaxIterations))
        );

        let r = engine
            .minimize(
                &sphere,
                &Termination::new().target(1e-2).max_iterations(10_000),
                0,
            )
            .unwrap();
        assert_eq!(
            r.stop_reason,
            Some(StopReason::TargetReached),
            "{}",
            engine.name()
        );
        assert!(r.best.objective <= 1e-2);
        // The run stopped the first time the target was met.
        let before = &r.history[..r.history.len() - 1];
        assert!(before.iter().all(|e| e.best.objective > 1e-2));

        // A constant function never improves after the first population.
        struct Flat(Bounds);
        impl Problem for Flat {
            fn bounds(&self) -> &Bounds {
                &self.0
            }
            fn evaluate(&self, _: &[f64]) -> EvaluationResult {
                Ok(Evaluation::feasible(1.0))
            }
        }
        let flat = Flat(Bounds::uniform(2, 0.0, 1.0).unwrap());
        let r = engine
            .minimize(
                &flat,
                &Termination::new().stall_iterations(4).max_iterations(1_000),
                0,
            )
            .unwrap();
        assert_eq!(
            (r.iterations, r.stop_reason),
            (4, Some(StopReason::Stalled))
        );

        let mut seen = Vec::new();
        let mut observer = |p: &Progress| {
            seen.push((p.iteration, p.evaluations));
            if p.iteration == 3 {
                Control::Stop
            } else {
                Control::Continue
            }
        };
        let r = engine
            .minimize_observed(
                &sphere,
                &Termination::new().max_iterations(100),
                0,
                &mut observer,
            )
            .unwrap();
        assert_eq!(
            (r.iterations, r.stop_reason),
            (3, Some(StopReason::ObserverStop))
        );
        assert_eq!(seen.len(), 4);
        assert!(
            seen.windows(2)
                .all(|w| w[1].0 == w[0].0 + 1 && w[1].1 > w[0].1)
        );
    }
}

#[test]
fn bad_settings_are_refused_before_any_evaluation() {
    let p = Guarded::new(Sphere::new(2).unwrap());
    let t = Termination::new().max_iterations(10);
    let check = |r: Result<Report, Error>, name: &str| {
        let e = r.unwrap_err();
        assert!(e.to_string().contains(name), "{e} should name {name}");
    };
    check(Pso::new().population(1).minimize(&p, &t, 0), "population");
    check(Ga::new().population(0).minimize(&p, &t, 0), "population");
    check(
        Hpsoga::new().population(1).minimize(&p, &t, 0),
        "population",
    );
    check(
        Pso::new()
            .swarm(SwarmMove::new().c1(-1.0))
            .minimize(&p, &t, 0),
        "c1",
    );
    check(
        Hpsoga::new()
            .swarm(SwarmMove::new().c2(f64::NAN))
            .minimize(&p, &t, 0),
        "c2",
    );
    check(
        Pso::new()
            .swarm(
                SwarmMove::new()
                    .c1(2.0)
                    .c2(2.0)
                    .inertia(Inertia::Constriction),
            )
            .minimize(&p, &t, 0),
        "c1 + c2",
    );
    check(
        Hpsoga::new()
            .swarm(
                SwarmMove::new()
                    .c1(1.0)
                    .c2(1.0)
                    .inertia(Inertia::ConstrictionAsInertia),
            )
            .minimize(&p, &t, 0),
        "c1 + c2",
    );
    check(
        Hpsoga::new().hybrid_probability(1.5).minimize(&p, &t, 0),
        "hybrid_probability",
    );
    check(
        Ga::new()
            .genetic(GeneticStep::new().crossover_probability(-0.1))
            .minimize(&p, &t, 0),
        "crossover_probability",
    );
    check(
        Hpsoga::new()
            .genetic(GeneticStep::new().mutation_probability(f64::NAN))
            .minimize(&p, &t, 0),
        "mutation_probability",
    );
    check(Ga::new().elites(40).minimize(&p, &t, 0), "elites");
    // A tournament that large would never finish a pick.
    check(
        Ga::new()
            .genetic(GeneticStep::new().selection(Selection::Tournament { size: usize::MAX }))
            .minimize(&p, &t, 0),
        "tournament size",
    );
    check(
        Pso::new()
            .swarm(SwarmMove::new().velocity_clamp(0.0))
            .minimize(&p, &t, 0),
        "velocity_clamp",
    );
    check(De::new().population(3).minimize(&p, &t, 0), "population");
    check(
        De::new().scale_factor_range(0.0, 1.0).minimize(&p, &t, 0),
        "f_min",
    );
    check(
        De::new().scale_factor_range(0.5, 0.4).minimize(&p, &t, 0),
        "f_max",
    );
    check(
        De::new().adaptation_rates(0.1, 2.0).minimize(&p, &t, 0),
        "tau_cr",
    );
    let warm = |points: Vec<f64>| {
        let options =
            RunOptions::new(t, 0).initial_population(Population::from_points(2, points).unwrap());
        Pso::new()
            .population(2)
            .minimize_with(&p, &options, &mut NoObserver)
    };
    check(warm(vec![0.0, 0.0, 9.0, 0.0]), "outside");
    check(warm(vec![0.0; 6]), "initial_population");
    check(Pso::new().minimize(&p, &Termination::new(), 0), "no limit");
    check(
        Pso::new()
            .swarm(SwarmMove::new().inertia(Inertia::LinearDecreasing {
                start: 0.9,
                end: 0.4,
            }))
            .minimize(&p, &Termination::new().stall_iterations(3), 0),
        "max_iterations",
    );
    check(
        Ga::new().minimize(&p, &Termination::new().max_evaluations(0), 0),
        "max_evaluations",
    );
    check(
        Ga::new().minimize(&p, &Termination::new().target(f64::NAN), 0),
        "target",
    );
    assert_eq!(p.calls.load(Ordering::Relaxed), 0);

    assert_eq!(Bounds::uniform(0, 0.0, 1.0), Err(Error::ZeroDimension));
    assert!(matches!(
        Bounds::new(vec![0.0, 2.0], vec![1.0, 2.0]),
        Err(Error::EmptyInterval { index: 1, .. })
    ));
    assert!(matches!(
        Bounds::new(vec![0.0], vec![f64::INFINITY]),
        Err(Error::NonFiniteBound { index: 0, .. })
    ));
    assert!(matches!(
        Bounds::new(vec![0.0], vec![1.0, 2.0]),
        Err(Error::BoundsLength { lower: 1, upper: 2 })
    ));
    assert_eq!(Sphere::new(0), Err(Error::ZeroDimension));
}

/// The hybrid is exactly its halves at the ends of its hybrid probability:
/// with P = 1 it is the particle swarm, with P = 0 the genetic algorithm
/// without elites, bit for bit, for the same seed and settings.
#[test]
fn the_hybrid_at_p_1_is_pso_and_at_p_0_is_the_ga() {
    let p = Rastrigin::new(6).unwrap();
    let t = Termination::new().max_iterations(60);
    for ranking in [Ranking::Penalty, Ranking::Feasibility] {
        let run = |engine: &dyn Optimizer| {
            engine
                .minimize_with(&p, &RunOptions::new(t, 4).ranking(ranking), &mut NoObserver)
                .unwrap()
        };
        // The same move, on either topology.
        for swarm in [
            hpsoga::SwarmMove::new(),
            hpsoga::SwarmMove::new().topology(hpsoga::Topology::Ring { neighbours: 2 }),
        ] {
            let pso = run(&Pso::new().swarm(swarm.clone()));
            let hybrid = run(&Hpsoga::new().swarm(swarm).hybrid_probability(1.0));
            assert!(pso.same_outcome(&hybrid));
        }

        let step = GeneticStep::new()
            .selection(hpsoga::operators::Selection::paper())
            .mutation(hpsoga::operators::AccelerationMutation::section_vi())
            .mutation_probability(0.3);
        let ga = run(&Ga::new().elites(0).genetic(step.clone()));
        // The GA breeds from its population, which is the particles'
        // positions, and mates anywhere in it; with P held at 0 the hybrid
        // is that GA.
        let hybrid = run(&Hpsoga::new()
            .hybrid_probability(0.0)
            .genetic(step)
            .breed_from(hpsoga::BreedFrom::Positions)
            .mating(hpsoga::Mating::GeneticSide)
            .schedule(hpsoga::HybridSchedule::Constant));
        assert!(ga.same_outcome(&hybrid));
    }
}

/// A selection that records the size of every pool it is prepared for,
/// and picks at random.
#[derive(Debug, Clone, Default)]
struct PoolSizes(std::sync::Arc<std::sync::Mutex<Vec<usize>>>);

impl hpsoga::operators::SelectionOperator for PoolSizes {
    fn prepare(&self, pool: hpsoga::operators::SelectionPool<'_>, _: &mut Vec<f64>) {
        self.0.lock().unwrap().push(pool.evaluations.len());
    }
    fn pick(
        &self,
        pool: hpsoga::operators::SelectionPool<'_>,
        _: &[f64],
        rng: &mut hpsoga::SearchRng,
    ) -> usize {
        use rand::RngExt;
        rng.random_range(0..pool.evaluations.len())
    }
}

#[test]
fn the_hybrid_mates_within_a_neighbourhood_or_anywhere_on_its_genetic_side() {
    let p = Rastrigin::new(4).unwrap();
    let (particles, iterations) = (12, 10);
    let sizes = |mating: hpsoga::Mating| {
        let recorder = PoolSizes::default();
        let engine = Hpsoga::new()
            .population(particles)
            .hybrid_probability(0.5)
            .schedule(hpsoga::HybridSchedule::Constant)
            .genetic(GeneticStep::deb().selection(recorder.clone()))
            .mating(mating);
        engine
            .minimize(&p, &Termination::new().max_iterations(iterations), 5)
            .unwrap();
        recorder.0.lock().unwrap().clone()
    };
    // Anywhere: one pool a generation, the genetic side (about half of
    // the particles, never all twelve in every generation).
    let anywhere = sizes(hpsoga::Mating::GeneticSide);
    assert!(anywhere.len() <= iterations);
    assert!(anywhere.iter().all(|&n| (1..=particles).contains(&n)));
    assert!(anywhere.iter().any(|&n| n < particles));
    // Neighbours: one pool a pair, the 2 radius + 1 places around each of
    // its two children (one child for an odd last one).
    for radius in [1, 2] {
        let near = sizes(hpsoga::Mating::Neighbours { radius });
        assert!(near.len() > anywhere.len());
        let around = 2 * radius + 1;
        assert!(
            near.iter().all(|&n| n == around || n == 2 * around),
            "{near:?}"
        );
        assert!(near.contains(&(2 * around)));
    }
    // A radius past half the ring is the whole ring once around each.
    let wide = sizes(hpsoga::Mating::Neighbours { radius: 100 });
    assert!(wide.iter().all(|&n| n == 13 || n == 26), "{wide:?}");
}

/// The default hybrid (a ring, Deb's operators on the personal bests, P
/// rising to 1 by half the run) reaches the global minimum 0 of a
/// multimodal function that the paper's hybrid does not.
#[test]
fn the_default_hybrid_reaches_rastrigins_global_minimum() {
    let p = Rastrigin::new(10).unwrap();
    let t = Termination::new().max_evaluations(60_000);
    let default = Hpsoga::new().minimize(&p, &t, 1).unwrap();
    let paper_like = Hpsoga::new()
        .swarm(hpsoga::SwarmMove::new())
        .genetic(GeneticStep::new())
        .breed_from(hpsoga::BreedFrom::Positions)
        .schedule(hpsoga::HybridSchedule::Constant)
        .minimize(&p, &t, 1)
        .unwrap();
    assert!(default.best.objective < 1e-9, "{default}");
    assert!(paper_like.best.objective > 0.5, "{paper_like}");
}

#[test]
fn a_rising_hybrid_probability_needs_a_run_length() {
    let p = Rastrigin::new(2).unwrap();
    let no_length = Termination::new().stall_iterations(10);
    match Hpsoga::new().minimize(&p, &no_length, 1) {
        Err(Error::InvalidSetting { name, .. }) => assert_eq!(name, "schedule"),
        other => panic!("expected a refusal, got {:?}", other.map(|r| r.best)),
    }
    let constant = Hpsoga::new().schedule(hpsoga::HybridSchedule::Constant);
    assert!(constant.minimize(&p, &no_length, 1).is_ok());
}
