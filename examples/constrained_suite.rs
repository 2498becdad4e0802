//! Every engine under every ranking on the CEC 2006 problems g01 to g13
//! (`testfns::Cec2006`): a Markdown table of the final error over seeds.
//!
//! ```sh
//! cargo run --release --example constrained_suite                      # 500,000 evaluations, 10 seeds
//! cargo run --release --example constrained_suite -- --evals 50000     # a tenth of the budget
//! cargo run --release --example constrained_suite -- --problems 1,2,10 --engines jSO --rankings epsilon
//! ```
//!
//! The error of a run is its best objective less the best known value,
//! for a feasible best (equalities within 1e-4, as in the competition);
//! an infeasible best counts as an error of +inf. A run succeeds when its
//! error is at most 1e-4 of the best known value's magnitude. Seeds run side by side on rayon's threads, each run on one
//! thread, so the table is the same on any machine.

use std::process::ExitCode;
use std::time::Instant;

#[path = "shared/median.rs"]
mod median;
use median::median;

use clap::Parser;
use hpsoga::testfns::Cec2006;
use hpsoga::{
    AnyEngine, Cmaes, De, Error, Ga, Hpsoga, Lshade, NoObserver, Optimizer, Parallelism, Pso,
    Ranking, RunOptions, Termination,
};
use rayon::prelude::*;

#[derive(Debug, Parser)]
#[command(about = "The engines on the CEC 2006 constrained problems g01 to g13")]
struct Args {
    /// Evaluations per run (the competition's budget is 500,000).
    #[arg(long, default_value_t = 500_000)]
    evals: u64,
    /// Seeds per problem, engine and ranking: 0 to SEEDS - 1.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Problems, comma-separated numbers from 1 to 13.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "1,2,3,4,5,6,7,8,9,10,11,12,13"
    )]
    problems: Vec<usize>,
    /// Engines, comma-separated: PSO, GA, HPSOGA, DE, L-SHADE, jSO, CMA-ES.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "PSO,GA,HPSOGA,DE,L-SHADE,jSO,CMA-ES"
    )]
    engines: Vec<String>,
    /// Rankings, comma-separated: feasibility, penalty, epsilon.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "feasibility,penalty,epsilon"
    )]
    rankings: Vec<String>,
    /// The epsilon ranking's share of the run after which its level is 0.
    #[arg(long)]
    epsilon_until: Option<f64>,
    /// The epsilon ranking's exponent.
    #[arg(long)]
    epsilon_exponent: Option<f64>,
}

fn engine(name: &str, dimension: usize) -> Result<AnyEngine, Error> {
    Ok(match name.to_ascii_lowercase().as_str() {
        "pso" => Pso::new().into(),
        "ga" => Ga::new().into(),
        "hpsoga" => Hpsoga::new().into(),
        "de" => De::new().into(),
        "l-shade" | "lshade" => Lshade::new(dimension).into(),
        "jso" => Lshade::jso(dimension).into(),
        "cma-es" | "cmaes" => Cmaes::new(dimension).into(),
        _ => {
            return Err(Error::setting(
                "--engines",
                name,
                "PSO, GA, HPSOGA, DE, L-SHADE, jSO or CMA-ES",
            ));
        }
    })
}

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("constrained_suite: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(args: &Args) -> Result<(), Error> {
    let problems: Vec<Cec2006> = (args.problems.iter())
        .map(|&n| Cec2006::new(n))
        .collect::<Result<_, _>>()?;
    let rankings: Vec<Ranking> = (args.rankings.iter())
        .map(|r| {
            Ok(match r.parse()? {
                Ranking::Epsilon(mut schedule) => {
                    if let Some(until) = args.epsilon_until {
                        schedule = schedule.until(until);
                    }
                    if let Some(exponent) = args.epsilon_exponent {
                        schedule = schedule.exponent(exponent);
                    }
                    schedule.validate()?;
                    Ranking::Epsilon(schedule)
                }
                other => other,
            })
        })
        .collect::<Result<_, Error>>()?;
    for name in &args.engines {
        engine(name, 2)?;
    }
    let termination = Termination::new().max_evaluations(args.evals);
    println!(
        "{} evaluations, seeds 0 to {}\n",
        args.evals,
        args.seeds - 1
    );
    println!(
        "problem | engine | ranking | median error | best | worst | feasible | success | evals/s"
    );
    println!("---|---|---|---|---|---|---|---|---");
    for g in &problems {
        let problem = Cec2006::problem(g.number())?;
        let best = g.best_known();
        let dimension = g.best_known_point().len();
        for name in &args.engines {
            let engine = engine(name, dimension)?;
            for &ranking in &rankings {
                let started = Instant::now();
                let runs: Vec<(f64, u64)> = (0..args.seeds)
                    .into_par_iter()
                    .map(|seed| {
                        let options = RunOptions::new(termination, seed)
                            .ranking(ranking)
                            .parallelism(Parallelism::Serial);
                        let r = engine.minimize_with(&problem, &options, &mut NoObserver)?;
                        let error = if r.best.is_feasible() {
                            r.best.objective - best
                        } else {
                            f64::INFINITY
                        };
                        Ok((error, r.evaluations))
                    })
                    .collect::<Result<_, Error>>()?;
                let seconds = started.elapsed().as_secs_f64();
                let mut errors: Vec<f64> = runs.iter().map(|r| r.0).collect();
                errors.sort_by(f64::total_cmp);
                let evaluations: u64 = runs.iter().map(|r| r.1).sum();
                let feasible = errors.iter().filter(|e| e.is_finite()).count();
                let tolerance = 1e-4 * best.abs();
                let solved = errors.iter().filter(|&&e| e <= tolerance).count();
                let ranking_name = match ranking {
                    Ranking::Penalty => "penalty",
                    Ranking::Epsilon(_) => "epsilon",
                    _ => "feasibility",
                };
                println!(
                    "{} | {} | {} | {:.3e} | {:.3e} | {:.3e} | {}/{} | {}/{} | {:.2e}",
                    g.name(),
                    engine.name(),
                    ranking_name,
                    median(&errors),
                    errors[0],
                    errors[errors.len() - 1],
                    feasible,
                    errors.len(),
                    solved,
                    errors.len(),
                    // Two threads shared the runs: evaluations per second of
                    // wall time, not per core.
                    evaluations as f64 / seconds
                );
            }
        }
    }
    Ok(())
}
