//! The epsilon-constrained ranking: a total order that is Deb's rules at
//! level 0 and the objective's order at a level above every violation,
//! its schedule, what a run hands its engine, and a resume in the middle
//! of the schedule.

use std::cmp::Ordering;
use std::sync::{Arc, Mutex};

use hpsoga::testfns::Cec2006;
use hpsoga::{
    Context, Engine, EpsilonSchedule, Error, Evaluation, Lshade, NoObserver, Optimizer, Population,
    PopulationView, Problem, Ranking, Result, Run, RunOptions, Termination,
};
use proptest::prelude::*;

fn evaluation() -> impl Strategy<Value = Evaluation> {
    (-10.0f64..10.0, prop_oneof![Just(0.0), 0.0f64..5.0]).prop_map(|(f, v)| Evaluation::new(f, v))
}

proptest! {
    /// A total order (antisymmetric and transitive) at any level; at
    /// level 0 it agrees with Deb's rules wherever those decide; at a
    /// level above both violations it is the objective's order.
    #[test]
    fn the_comparison_is_a_total_order_between_deb_and_the_objective(
        a in evaluation(), b in evaluation(), c in evaluation(), level in 0.0f64..6.0,
    ) {
        let eps = Ranking::Epsilon(EpsilonSchedule::new().at_level(level));
        prop_assert_eq!(eps.compare(&a, &b), eps.compare(&b, &a).reverse());
        if eps.compare(&a, &b).is_le() && eps.compare(&b, &c).is_le() {
            prop_assert!(eps.compare(&a, &c).is_le());
        }
        let at_zero = Ranking::Epsilon(EpsilonSchedule::new());
        let deb = Ranking::Feasibility.compare(&a, &b);
        if deb != Ordering::Equal {
            prop_assert_eq!(at_zero.compare(&a, &b), deb);
        }
        if a.violation <= level && b.violation <= level {
            prop_assert_eq!(eps.compare(&a, &b), a.objective.total_cmp(&b.objective));
        }
    }

    /// The level starts at the start level, never rises, and is 0 from
    /// `until` on.
    #[test]
    fn the_level_falls_to_zero_by_until(
        start in 0.0f64..1e6, t in 0.0f64..1.0, dt in 0.0f64..1.0, until in 0.01f64..1.0,
        exponent in 0.1f64..10.0,
    ) {
        let s = EpsilonSchedule::new().until(until).exponent(exponent);
        prop_assert_eq!(s.level_at(start, 0.0), start);
        let (early, late) = (s.level_at(start, t), s.level_at(start, (t + dt).min(1.0)));
        prop_assert!(late <= early && early <= start);
        if t >= until {
            prop_assert_eq!(early, 0.0);
        }
    }
}

#[test]
fn bad_schedules_and_a_run_without_a_limit_are_refused_by_name() {
    let g = Cec2006::problem(6).unwrap();
    let budget = Termination::new().max_evaluations(1_000);
    let bad = [
        (EpsilonSchedule::new().initial_share(1.5), "initial_share"),
        (EpsilonSchedule::new().exponent(0.0), "exponent"),
        (EpsilonSchedule::new().until(f64::NAN), "until"),
    ];
    for (schedule, name) in bad {
        let options = RunOptions::new(budget, 1).ranking(Ranking::Epsilon(schedule));
        match Run::new(Lshade::new(2), g.bounds(), options) {
            Err(Error::InvalidSetting { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: expected a refused setting, got {:?}", other.err()),
        }
    }
    let open = RunOptions::new(Termination::new().target(0.0), 1)
        .ranking(Ranking::Epsilon(EpsilonSchedule::new()));
    match Run::new(hpsoga::De::new(), g.bounds(), open) {
        Err(Error::InvalidSetting { name, .. }) => assert_eq!(name, "ranking"),
        other => panic!("expected a refused ranking, got {:?}", other.err()),
    }
    assert!(matches!(
        "epsilon".parse::<Ranking>(),
        Ok(Ranking::Epsilon(s)) if s == EpsilonSchedule::new()
    ));
}

/// An engine that records the ranking it is handed at each call; it asks
/// for its initial points again and again.
#[derive(Debug, Clone, Default)]
struct Recorder(Arc<Mutex<Vec<Sighting>>>);

/// The run's progress and the level an engine was handed.
type Sighting = (Option<f64>, f64);

struct Seen {
    x: Vec<f64>,
    evals: Vec<Evaluation>,
}

impl Recorder {
    fn record(&self, ctx: &Context<'_>) {
        let level = match ctx.ranking {
            Ranking::Epsilon(schedule) => schedule.level(),
            _ => f64::NAN,
        };
        self.0.lock().unwrap().push((ctx.progress, level));
    }
}

impl Engine for Recorder {
    type State = Seen;
    fn name(&self) -> &str {
        "recorder"
    }
    fn validate(&self, _: &Termination) -> Result<()> {
        Ok(())
    }
    fn population_size(&self) -> usize {
        10
    }
    fn start(&self, ctx: &mut Context<'_>, initial: &Population) -> Seen {
        self.record(ctx);
        Seen {
            x: initial.points().to_vec(),
            evals: initial.evaluations().to_vec(),
        }
    }
    fn ask(&self, _: &mut Seen, ctx: &mut Context<'_>) {
        self.record(ctx);
    }
    fn candidates<'s>(&self, s: &'s Seen) -> &'s [f64] {
        &s.x
    }
    fn tell(&self, _: &mut Seen, ctx: &mut Context<'_>, _: &[Evaluation]) {
        self.record(ctx);
    }
    fn population<'s>(&self, s: &'s Seen) -> PopulationView<'s> {
        PopulationView::new(s.x.len() / s.evals.len(), &s.x, &s.evals)
    }
}

/// The engine sees the schedule's level at the run's progress, from the
/// start level of the initial population (the violation of its third best
/// of ten, `initial_share` 0.2); the run's best is judged at level 0.
#[test]
fn the_engine_sees_the_scheduled_level_and_the_run_keeps_the_deb_best() {
    let g = Cec2006::problem(6).unwrap();
    let schedule = EpsilonSchedule::new();
    let options = RunOptions::new(Termination::new().max_iterations(20), 3)
        .ranking(Ranking::Epsilon(schedule));
    let recorder = Recorder::default();
    let mut run = Run::new(recorder.clone(), g.bounds(), options).unwrap();
    let initial: Vec<Evaluation> = run
        .ask()
        .chunks(2)
        .map(|x| g.evaluate(x).unwrap())
        .collect();
    let results: Vec<_> = initial.iter().map(|e| Ok(*e)).collect();
    run.tell(&results).unwrap();
    let mut violations: Vec<f64> = initial.iter().map(|e| e.violation).collect();
    violations.sort_by(f64::total_cmp);
    let start = violations[2];
    assert!(start > 0.0);
    while !run.is_finished() {
        let results: Vec<_> = run.ask().chunks(2).map(|x| g.evaluate(x)).collect();
        run.tell(&results).unwrap();
    }
    let levels = recorder.0.lock().unwrap().clone();
    assert_eq!(levels.len(), 1 + 2 * 20);
    assert_eq!(levels[0].1, start);
    for &(progress, level) in &levels {
        let t = progress.unwrap();
        assert_eq!(level, schedule.level_at(start, t), "at {t}");
    }
    assert!(levels.iter().any(|&(_, l)| l > 0.0 && l < start));
    assert_eq!(levels.last().unwrap().1, 0.0);
    // The points are the initial ones again and again: the best is the
    // best of them under Deb's rules, whatever the level said.
    let deb_best = initial
        .iter()
        .min_by(|a, b| Ranking::Feasibility.compare(a, b))
        .unwrap();
    assert_eq!(run.best(), *deb_best);
}

/// A run stopped in the middle of the schedule and resumed from its
/// checkpoint ends as the uninterrupted run: the start level travels with
/// the checkpoint.
#[test]
fn a_resume_in_the_middle_of_the_schedule_gives_the_same_run() {
    let g = Cec2006::problem(10).unwrap();
    let options = RunOptions::new(Termination::new().max_evaluations(6_000), 4)
        .ranking(Ranking::Epsilon(EpsilonSchedule::new()));
    let engine = Lshade::new(8).population(40);
    let whole = engine.minimize_with(&g, &options, &mut NoObserver).unwrap();
    let mut run = Run::new(engine.clone(), g.bounds(), options.clone()).unwrap();
    while run.evaluations() < 2_000 {
        let results: Vec<_> = run.ask().chunks(8).map(|x| g.evaluate(x)).collect();
        run.tell(&results).unwrap();
    }
    let bytes = run.to_checkpoint_bytes().unwrap();
    drop(run);
    let resumed = Run::from_checkpoint_bytes(engine, g.bounds(), &options, &bytes)
        .unwrap()
        .minimize(&g, &mut NoObserver)
        .unwrap();
    assert!(resumed.same_outcome(&whole));
    assert!(whole.best.is_feasible());
}
