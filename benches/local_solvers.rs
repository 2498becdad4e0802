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
//! ```
//!
//! SEED defaults to 2013 (the default command's), BUDGET to 300,000
//! evaluations per solver, COST (what one exact Jacobian is counted as) to
//! 40 evaluations.

use std::time::Instant;

use hpsoga::formation::Scenario;
use hpsoga::study::{Algorithm, Preset};
use hpsoga::{Control, EvaluationResult, LocalSolver, Problem, Run, Stage, StageInput, StageSink};

/// Counts nothing: the stage's own report says what it spent.
struct Quiet;

impl StageSink for Quiet {
    fn record(&mut self, _: &[f64], _: &EvaluationResult) {}
    fn count(&mut self, _: &EvaluationResult) {}
    fn step(&mut self) -> Control {
        Control::Continue
    }
}

fn main() -> Result<(), Box<dyn std::error::Error>> {
    let mut args = std::env::args().skip(1).filter(|a| !a.starts_with("--"));
    let seed: u64 = args.next().map_or(Ok(2013), |s| s.parse())?;
    let budget: u64 = args.next().map_or(Ok(300_000), |s| s.parse())?;
    let cost: u64 = args.next().map_or(Ok(40), |s| s.parse())?;
    let preset = Preset::memetic();
    let problem = preset.problem(Scenario::duan2013())?;
    let local = preset
        .local
        .clone()
        .ok_or("the memetic preset has a stage")?;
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
    println!(
        "| engine | start T (s) | solver | derivatives | solution | T (s) | T / 104.82 | evaluations | steps | stop | wall (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|");
    for algorithm in [Algorithm::Hpsoga, Algorithm::Pso, Algorithm::Ga] {
        let mut run = Run::new(
            preset.engine(algorithm),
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
