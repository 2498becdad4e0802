//! Every engine on the paper's reference scenario with the default
//! preset's budget and local stage (`Preset::memetic`), over seeds: which
//! engine finds the best manoeuvre, and how surely.
//!
//! ```sh
//! cargo run --release --example formation_engines                        # seeds 1 to 10, every engine
//! cargo run --release --example formation_engines -- --engines HPSOGA,jSO --seeds 20
//! ```
//!
//! HPSOGA, PSO, GA and DE run with the preset's settings; L-SHADE, jSO
//! and CMA-ES with their papers' own for the problem's dimension
//! (`Preset::engine`). Each run is checked by the assessment (the
//! scenario's tolerances); the table gives the runs that are solutions,
//! the median, best and worst T over them, and the median wall time of a
//! run. Per-run lines go to stderr.

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use hpsoga::formation::Scenario;
use hpsoga::study::{Algorithm, Preset, Solution};
use hpsoga::{AnyEngine, Error, NoObserver, Optimizer, Problem};

#[path = "shared/median.rs"]
mod median;
use median::median;

#[derive(Debug, Parser)]
#[command(about = "Every engine on the reference scenario, over seeds")]
struct Args {
    /// Engines, comma-separated: HPSOGA, PSO, GA, DE, L-SHADE, jSO, CMA-ES.
    #[arg(
        long,
        value_delimiter = ',',
        default_value = "HPSOGA,PSO,GA,DE,L-SHADE,jSO,CMA-ES"
    )]
    engines: Vec<String>,
    /// Seeds per engine, from --seed.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// First seed.
    #[arg(long, default_value_t = 1)]
    seed: u64,
}

fn engine(preset: &Preset, name: &str, dimension: usize) -> Result<AnyEngine, Error> {
    let algorithm = name.parse::<Algorithm>().map_err(|_| {
        Error::setting(
            "--engines",
            name,
            "HPSOGA, PSO, GA, DE, L-SHADE, jSO or CMA-ES",
        )
    })?;
    Ok(preset.engine(algorithm, dimension))
}

fn main() -> ExitCode {
    match run(&Args::parse()) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("formation_engines: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(args: &Args) -> Result<(), Error> {
    let preset = Preset::memetic();
    let problem = preset.problem(Scenario::duan2013())?;
    for name in &args.engines {
        engine(&preset, name, problem.dimension())?;
    }
    println!(
        "{preset}, seeds {} to {}\n",
        args.seed,
        args.seed + args.seeds - 1
    );
    println!("| engine | solutions | median T (s) | best T (s) | worst T (s) | median wall (s) |");
    println!("|---|---|---|---|---|---|");
    for name in &args.engines {
        let engine = engine(&preset, name, problem.dimension())?;
        let (mut times, mut walls) = (Vec::new(), Vec::new());
        for seed in args.seed..args.seed + args.seeds {
            let start = Instant::now();
            let report = engine.minimize_with(
                &problem,
                &preset.options_for(&problem, seed)?,
                &mut NoObserver,
            )?;
            walls.push(start.elapsed().as_secs_f64());
            let s = Solution::new(&problem, engine.name(), seed, &report)?;
            eprintln!(
                "{} seed {seed}: {} T = {:.3} s",
                engine.name(),
                if s.assessment.is_solution {
                    "solution"
                } else {
                    "no solution"
                },
                s.assessment.terminal_time_s
            );
            if s.assessment.is_solution {
                times.push(s.assessment.terminal_time_s);
            }
        }
        times.sort_by(f64::total_cmp);
        walls.sort_by(f64::total_cmp);
        let (best, worst) = match (times.first(), times.last()) {
            (Some(b), Some(w)) => (format!("{b:.2}"), format!("{w:.2}")),
            _ => ("-".into(), "-".into()),
        };
        let middle = if times.is_empty() {
            "-".into()
        } else {
            format!("{:.2}", median(&times))
        };
        println!(
            "| {} | {}/{} | {middle} | {best} | {worst} | {:.1} |",
            engine.name(),
            times.len(),
            args.seeds,
            median(&walls)
        );
    }
    Ok(())
}
