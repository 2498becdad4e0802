//! The local solvers side by side on the paper's reconfiguration: from the
//! point where each engine of the `memetic` preset hands over (the same
//! start for every solver), SLSQP and IPOPT, each with forward-difference
//! or exact derivatives, with one budget large enough to converge. Prints
//! one markdown row per engine and solver. A bench of solution quality and
//! cost, not a criterion timing: a bench target, so that the test suite's
//! build does not compile it. IPOPT's rows need the `ipopt` feature.
//!
//! ```sh
//! cargo bench --bench local_solvers --features ipopt -- [SEED] [BUDGET] [COST]
//! cargo bench --bench local_solvers --features ipopt -- seeds [FIRST] [COUNT] [COST]
//! ```
//!
//! SEED defaults to 2013 (the default command's), BUDGET to 300,000
//! evaluations per solver, COST (what one exact Jacobian is counted as) to
//! 5 evaluations (`cargo bench --bench formation -- jacobian` measures 4
//! to 5.4).
//!
//! With `seeds`, whole runs of the default preset's HPSOGA instead (the
//! engine, then the stage within the preset's budget, on its threads), one
//! per seed from FIRST (5001) for COUNT (20) seeds and solver: a table per
//! seed and a summary per solver.

use std::time::Instant;

use hpsoga::formation::Scenario;
use hpsoga::study::{Algorithm, Preset};
use hpsoga::{
    Control, EvaluationResult, LocalSearch, LocalSolver, NoObserver, Problem, Run, Stage,
    StageInput, StageSink,
};

/// Counts nothing: the stage's own report says what it spent.
struct Quiet;

impl StageSink for Quiet {
    fn record(&mut self, _: &[f64], _: &EvaluationResult) {}
    fn count(&mut self, _: &EvaluationResult) {}
    fn step(&mut self) -> Control {
        Control::Continue
    }
}

/// The solvers and derivatives compared, from the preset's stage.
fn solvers(local: &LocalSearch, cost: u64) -> Vec<(&'static str, &'static str, LocalSearch)> {
    let mut solvers = vec![
        ("SLSQP", "differences", local.clone()),
        (
            "SLSQP",
            "exact",
            local.clone().exact_derivatives(Some(cost)),
        ),
    ];
    if cfg!(feature = "ipopt") {
        let ipopt = local.clone().solver(LocalSolver::Ipopt);
        solvers.push(("IPOPT", "differences", ipopt.clone()));
        solvers.push(("IPOPT", "exact", ipopt.exact_derivatives(Some(cost))));
    }
    solvers
}

/// The median of `v` (sorted here).
fn median(v: &mut [f64]) -> f64 {
    v.sort_by(f64::total_cmp);
    let n = v.len();
    if n == 0 {
        return f64::NAN;
    }
    if n % 2 == 1 {
        v[n / 2]
    } else {
        0.5 * (v[n / 2 - 1] + v[n / 2])
    }
}

/// Whole default-preset HPSOGA runs over `count` seeds from `first`, each
/// solver in turn.
fn seeds(first: u64, count: u64, cost: u64) -> Result<(), Box<dyn std::error::Error>> {
    let mut preset = Preset::memetic();
    let problem = preset.problem(Scenario::duan2013())?;
    let local = preset
        .local
        .clone()
        .ok_or("the memetic preset has a stage")?;
    println!("| seed | solver | derivatives | solution | T (s) | evaluations | stops | wall (s) |");
    println!("|---|---|---|---|---|---|---|---|");
    let mut summary = Vec::new();
    for (solver, derivatives, settings) in solvers(&local, cost) {
        preset.local = Some(settings);
        let (mut times, mut evaluations, mut walls) = (Vec::new(), Vec::new(), Vec::new());
        let mut solved = 0;
        for seed in first..first + count {
            let clock = Instant::now();
            let report = preset.solve(Algorithm::Hpsoga, &problem, seed, &mut NoObserver)?;
            let wall = clock.elapsed().as_secs_f64();
            let a = problem.assess(&report.best_point)?;
            let stops: Vec<String> = report
                .local
                .as_ref()
                .map(|l| l.starts.iter().map(|s| s.stop.to_string()).collect())
                .unwrap_or_default();
            println!(
                "| {seed} | {solver} | {derivatives} | {} | {:.2} | {} | {} | {wall:.1} |",
                if a.is_solution { "yes" } else { "no" },
                a.terminal_time_s,
                report.evaluations,
                stops.join(", "),
            );
            if a.is_solution {
                solved += 1;
                times.push(a.terminal_time_s);
            }
            evaluations.push(report.evaluations as f64);
            walls.push(wall);
        }
        let (best, worst) = (
            times.iter().copied().fold(f64::INFINITY, f64::min),
            times.iter().copied().fold(f64::NEG_INFINITY, f64::max),
        );
        let within = times.iter().filter(|&&t| t <= 1.01 * 104.82).count();
        let m = median(&mut times);
        summary.push(format!(
            "| {solver} | {derivatives} | {solved}/{count} | {m:.2} | {:.4} | {best:.2} to {worst:.2} | {within} | {:.0} | {:.1} |",
            m / 104.82,
            median(&mut evaluations),
            median(&mut walls),
        ));
    }
    println!();
    println!(
        "| solver | derivatives | solutions | median T (s) | T / 104.82 | range (s) | T <= 105.87 s | median evaluations | median wall (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|");
    for row in summary {
        println!("{row}");
    }
    Ok(())
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args()
        .skip(1)
        .filter(|a| !a.starts_with("--"))
        .peekable();
    if args.peek().map(String::as_str) == Some("seeds") {
        args.next();
        let first: u64 = args.next().map_or(Ok(5001), |s| s.parse())?;
        let count: u64 = args.next().map_or(Ok(20), |s| s.parse())?;
        let cost: u64 = args.next().map_or(Ok(5), |s| s.parse())?;
        return seeds(first, count, cost);
    }
    let seed: u64 = args.next().map_or(Ok(2013), |s| s.parse())?;
    let budget: u64 = args.next().map_or(Ok(300_000), |s| s.parse())?;
    let cost: u64 = args.next().map_or(Ok(5), |s| s.parse())?;
    let preset = Preset::memetic();
    let problem = preset.problem(Scenario::duan2013())?;
    let local = preset
        .local
        .clone()
        .ok_or("the memetic preset has a stage")?;
    let solvers = solvers(&local, cost);
    println!(
        "| engine | start T (s) | solver | derivatives | solution | T (s) | T / 104.82 | evaluations | steps | stop | wall (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for algorithm in [Algorithm::Hpsoga, Algorithm::Pso, Algorithm::Ga] {
        let mut run = Run::new(
            preset.engine(algorithm, problem.dimension()),
            problem.bounds(),
            preset.options(seed)?,
        )?;
        while !run.is_finished() {
            let results: Vec<_> = run
                .ask()
                .chunks(problem.dimension())
                .map(|x| problem.evaluate(x))
                .collect();
            run.tell(&results)?;
        }
        let (start, best) = (run.best_point().to_vec(), run.best());
        let from = problem.assess(&start)?.terminal_time_s;
        for (solver, derivatives, settings) in &solvers {
            let settings = settings.clone().starts(1);
            let clock = Instant::now();
            let input = StageInput::new(&problem, &start, best, budget);
            let ends = settings.run(input, &mut Quiet)?;
            let wall = clock.elapsed().as_secs_f64();
            let end = ends
                .iter()
                .min_by(|a, b| a.to.objective.total_cmp(&b.to.objective))
                .ok_or("the stage made no start")?;
            let best_end = ends
                .iter()
                .filter(|s| s.to.is_feasible())
                .min_by(|a, b| a.to.objective.total_cmp(&b.to.objective))
                .unwrap_or(end);
            let a = problem.assess(&best_end.point)?;
            let (evaluations, steps): (u64, usize) = ends
                .iter()
                .fold((0, 0), |(e, s), x| (e + x.evaluations, s + x.steps));
            println!(
                "| {} | {from:.2} | {solver} | {derivatives} | {} | {:.2} | {:.4} | {evaluations} | {steps} | {} ({} restarts) | {wall:.1} |",
                algorithm.name(),
                if a.is_solution { "yes" } else { "no" },
                a.terminal_time_s,
                a.terminal_time_s / 104.82,
                ends[0].stop,
                ends.len() - 1,
            );
        }
    }
    Ok(())
}
