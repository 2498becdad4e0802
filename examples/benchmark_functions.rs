//! Every engine on every test function: a markdown table of the best value
//! over several seeds.
//!
//! ```sh
//! cargo run --release --example benchmark_functions -- [--dim 30] [--evals 200000] [--seeds 10] [--local 0.1] [--shifted-rotated]
//! ```
//!
//! With `--shifted-rotated` each function is moved off the origin and off
//! the axes (`testfns::ShiftedRotated`, drawn from the run's seed: every
//! seed meets another instance), as the CEC suites do; Schwefel 2.26,
//! whose minimum holds only inside its box, is left out.
//!
//! With `--local SHARE` every engine runs twice, as it is and followed by
//! SLSQP on the last `SHARE` of the same budget (the memetic stage,
//! `LocalSearch`), in rows named `engine + SLSQP`.
//!
//! Population 40 for PSO, GA and HPSOGA (5,000 iterations of the default
//! budget), jDE's own 100 for DE (2,000 generations).
//! Evaluation stays on one thread (`Parallelism::Serial`): the objectives
//! cost nanoseconds, and `evals/s` then measures the engine itself. Only the
//! table goes to stdout.

use std::process::ExitCode;

use hpsoga::testfns::{
    Ackley, Benchmark, Griewank, Rastrigin, Rosenbrock, Schwefel, ShiftedRotated, Sphere,
};
use hpsoga::{
    De, Ga, Hpsoga, LocalSearch, Lshade, NoObserver, Optimizer, Parallelism, Pso, RunOptions,
    Termination,
};

struct Args {
    dim: usize,
    evals: u64,
    seeds: u64,
    local: Option<f64>,
    shifted_rotated: bool,
}

fn parse_args() -> Result<Args, String> {
    let mut args = Args {
        dim: 30,
        evals: 200_000,
        seeds: 10,
        local: None,
        shifted_rotated: false,
    };
    let mut it = std::env::args().skip(1);
    while let Some(flag) = it.next() {
        let mut value = |name: &str| {
            it.next()
                .ok_or_else(|| format!("{name} needs a value"))
                .and_then(|v| {
                    v.parse::<u64>()
                        .map_err(|e| format!("{name} {v}: {e}"))
                        .and_then(|n| {
                            if n == 0 {
                                Err(format!("{name} must be at least 1"))
                            } else {
                                Ok(n)
                            }
                        })
                })
        };
        match flag.as_str() {
            "--dim" => args.dim = value("--dim")? as usize,
            "--evals" => args.evals = value("--evals")?,
            "--seeds" => args.seeds = value("--seeds")?,
            "--local" => {
                let v = it.next().ok_or("--local needs a share of the budget")?;
                let share: f64 = v.parse().map_err(|e| format!("--local {v}: {e}"))?;
                args.local = Some(share);
            }
            "--shifted-rotated" => args.shifted_rotated = true,
            "-h" | "--help" => {
                return Err(
                    "usage: benchmark_functions [--dim N] [--evals N] [--seeds N] [--local SHARE] [--shifted-rotated]"
                        .into(),
                );
            }
            other => return Err(format!("unknown argument {other}")),
        }
    }
    Ok(args)
}

fn median(sorted: &[f64]) -> f64 {
    let n = sorted.len();
    if n % 2 == 1 {
        sorted[n / 2]
    } else {
        0.5 * (sorted[n / 2 - 1] + sorted[n / 2])
    }
}

fn main() -> ExitCode {
    let args = match parse_args() {
        Ok(a) => a,
        Err(msg) => {
            eprintln!("{msg}");
            return ExitCode::from(2);
        }
    };
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}

fn run(args: &Args) -> Result<(), hpsoga::Error> {
    let d = args.dim;
    // The functions of one seed: plain, or shifted and rotated by draws
    // from that seed.
    let functions = |seed: u64| -> Result<Vec<Box<dyn Benchmark>>, hpsoga::Error> {
        if args.shifted_rotated {
            return Ok(vec![
                Box::new(ShiftedRotated::new(Sphere::new(d)?, seed)?),
                Box::new(ShiftedRotated::new(Rosenbrock::new(d)?, seed)?),
                Box::new(ShiftedRotated::new(Rastrigin::new(d)?, seed)?),
                Box::new(ShiftedRotated::new(Ackley::new(d)?, seed)?),
                Box::new(ShiftedRotated::new(Griewank::new(d)?, seed)?),
            ]);
        }
        Ok(vec![
            Box::new(Sphere::new(d)?),
            Box::new(Rosenbrock::new(d)?),
            Box::new(Rastrigin::new(d)?),
            Box::new(Ackley::new(d)?),
            Box::new(Griewank::new(d)?),
            Box::new(Schwefel::new(d)?),
        ])
    };
    let count = functions(0)?.len();
    let engines: Vec<Box<dyn Optimizer>> = vec![
        Box::new(Pso::new().population(40)),
        Box::new(Ga::new().population(40)),
        Box::new(Hpsoga::new().population(40)),
        Box::new(De::new()),
        Box::new(Lshade::new(d)),
        Box::new(Lshade::jso(d)),
    ];
    let termination = Termination::new().max_evaluations(args.evals);

    // Each engine alone, then (with --local) followed by the local stage;
    // a share outside (0, 1) is the library's error, named, before any run.
    let stages: Vec<Option<LocalSearch>> = std::iter::once(None)
        .chain(args.local.map(|s| Some(LocalSearch::new().budget_share(s))))
        .collect();
    for local in stages.iter().flatten() {
        local.validate()?;
    }

    println!("function | engine | median | min | max | evals/s");
    println!("---|---|---|---|---|---");
    for which in 0..count {
        let name = functions(0)?[which].name();
        for (engine, local) in engines
            .iter()
            .flat_map(|e| stages.iter().map(move |l| (e, l)))
        {
            let mut best = Vec::new();
            let (mut evals, mut secs) = (0u64, 0.0f64);
            for seed in 0..args.seeds {
                let f = &functions(seed)?[which];
                let mut options =
                    RunOptions::new(termination, seed).parallelism(Parallelism::Serial);
                if let Some(l) = local {
                    options = options.stage(l.clone());
                }
                let r = engine.minimize_with(f.as_ref(), &options, &mut NoObserver)?;
                best.push(r.best.objective - f.minimum());
                evals += r.evaluations;
                secs += r.elapsed.as_secs_f64();
            }
            best.sort_by(f64::total_cmp);
            println!(
                "{}{} | {} | {:.3e} | {:.3e} | {:.3e} | {:.2e}",
                if args.shifted_rotated {
                    "shifted rotated "
                } else {
                    ""
                },
                name,
                match local {
                    Some(_) => format!("{} + SLSQP", engine.name()),
                    None => engine.name().to_string(),
                },
                median(&best),
                best[0],
                best[best.len() - 1],
                evals as f64 / secs
            );
        }
    }
    Ok(())
}
