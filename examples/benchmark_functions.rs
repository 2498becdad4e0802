//! Every engine on every test function: a Markdown table of the final
//! error (best value less the known minimum) over several seeds.
//!
//! ```sh
//! cargo run --release --example benchmark_functions                    # the six plain functions, 30-D
//! cargo run --release --example benchmark_functions -- --suite rotated --instances rotated-30.json
//! cargo run --release --example benchmark_functions -- --suite shift-check
//! cargo run --release --example benchmark_functions -- --dim 10 --evals 100000 --local 0.1
//! ```
//!
//! Suites:
//! - `plain`: sphere, Rosenbrock, Rastrigin, Ackley, Griewank and Schwefel
//!   2.26 as defined, optima at the origin or on the diagonal.
//! - `rotated`: the ill-conditioned ellipsoid, Rosenbrock, Rastrigin, the
//!   modified Schwefel, Ackley, Griewank and Weierstrass, each shifted and
//!   rotated (`testfns::ShiftedRotated`) by one instance per function drawn
//!   from `--instance-seed`, the same for every run seed, as the CEC suites
//!   fix theirs. `--instances FILE` writes each instance (shift, rotation,
//!   the inner function's minimiser) as JSON, which
//!   `benches/reference/peers.py` reads to run other libraries on exactly
//!   these functions.
//! - `shift-check`: each function plain and shifted only (no rotation),
//!   with the ratio of the shifted median to the plain one (both floored at
//!   1e-8): a ratio far above 1 is an engine pulled to the box's centre.
//!   The modified Schwefel gets a third row, its minimiser moved by the
//!   shift scaled into [-150, 215] per coordinate, where the box holds the
//!   same basins as plain (the full shift brings Schwefel's deep negative
//!   basins into the box and its mirrored best one out);
//!   `--functions "modified schwefel"` runs that function alone.
//!
//! A run succeeds when its error is at most 1e-8. With `--local SHARE`
//! every engine also runs followed by SLSQP on the last `SHARE` of the
//! budget, in rows named `engine + SLSQP`. Population 40 for PSO, GA and
//! HPSOGA, jDE's 100 for DE, the papers' own for L-SHADE, jSO and CMA-ES.
//! Evaluation stays on one thread (`Parallelism::Serial`): the objectives
//! cost nanoseconds, and `evals/s` then measures the engine itself.

use std::process::ExitCode;

#[path = "shared/median.rs"]
mod median;
use median::median;

use clap::{Parser, ValueEnum};
use hpsoga::testfns::{
    Ackley, Benchmark, Ellipsoid, Griewank, ModifiedSchwefel, Rastrigin, Rosenbrock, Schwefel,
    ShiftedRotated, Sphere, Weierstrass,
};
use hpsoga::{
    Cmaes, De, Error, Ga, Hpsoga, LocalSearch, Lshade, NoObserver, Optimizer, Parallelism, Problem,
    Pso, RunOptions, Termination,
};

#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum Suite {
    Plain,
    Rotated,
    ShiftCheck,
}

#[derive(Debug, Parser)]
#[command(about = "Every engine on every test function")]
struct Args {
    /// Which functions.
    #[arg(long, value_enum, default_value_t = Suite::Plain)]
    suite: Suite,
    /// Dimension.
    #[arg(long, default_value_t = 30)]
    dim: usize,
    /// Evaluations per run.
    #[arg(long, default_value_t = 200_000)]
    evals: u64,
    /// Seeds per function and engine: 0 to SEEDS - 1.
    #[arg(long, default_value_t = 10, value_parser = clap::value_parser!(u64).range(1..))]
    seeds: u64,
    /// Also run each engine followed by SLSQP on this share of the budget.
    #[arg(long)]
    local: Option<f64>,
    /// The seed every function's shift and rotation are drawn from.
    #[arg(long, default_value_t = 1)]
    instance_seed: u64,
    /// Write the rotated suite's instances to this JSON file.
    #[arg(long)]
    instances: Option<std::path::PathBuf>,
    /// Engines, comma-separated (default: all seven).
    #[arg(long, value_delimiter = ',')]
    engines: Option<Vec<String>>,
    /// Functions of the shift check, comma-separated names as the table
    /// writes them (default: all seven).
    #[arg(long, value_delimiter = ',')]
    functions: Option<Vec<String>>,
}

type Functions = Vec<Box<dyn Benchmark>>;

fn plain(d: usize) -> Result<Functions, Error> {
    Ok(vec![
        Box::new(Sphere::new(d)?),
        Box::new(Rosenbrock::new(d)?),
        Box::new(Rastrigin::new(d)?),
        Box::new(Ackley::new(d)?),
        Box::new(Griewank::new(d)?),
        Box::new(Schwefel::new(d)?),
    ])
}

/// The rotated suite, or (with `rotate` false) the same functions shifted
/// only.
fn moved(d: usize, seed: u64, rotate: bool) -> Result<Vec<Box<dyn Moved>>, Error> {
    fn one<F: Benchmark + Clone + 'static>(
        f: F,
        seed: u64,
        rotate: bool,
    ) -> Result<Box<dyn Moved>, Error> {
        Ok(Box::new(if rotate {
            ShiftedRotated::new(f, seed)?
        } else {
            ShiftedRotated::shifted(f, seed)?
        }))
    }
    Ok(vec![
        one(Ellipsoid::new(d)?, seed, rotate)?,
        one(Rosenbrock::new(d)?, seed, rotate)?,
        one(Rastrigin::new(d)?, seed, rotate)?,
        one(ModifiedSchwefel::new(d)?, seed, rotate)?,
        one(Ackley::new(d)?, seed, rotate)?,
        one(Griewank::new(d)?, seed, rotate)?,
        one(Weierstrass::new(d)?, seed, rotate)?,
    ])
}

/// A shifted (and rotated) function, with what another library needs to
/// build it again.
trait Moved: Benchmark {
    fn benchmark(&self) -> &dyn Benchmark;
    fn instance(&self, seed: u64) -> serde_json::Value;
}

impl<F: Benchmark + Clone + 'static> Moved for ShiftedRotated<F> {
    fn benchmark(&self) -> &dyn Benchmark {
        self
    }
    fn instance(&self, seed: u64) -> serde_json::Value {
        // Two points and their values, for a reader to check its own
        // definition against: the golden-ratio sequence through the box.
        let (lo, hi) = (self.bounds().lower(), self.bounds().upper());
        let checks: Vec<_> = (1..=2)
            .map(|k| {
                let x: Vec<f64> = (0..lo.len())
                    .map(|j| {
                        let u = ((k * (j + 1)) as f64 * 0.618_033_988_749_895).fract();
                        lo[j] + u * (hi[j] - lo[j])
                    })
                    .collect();
                let value = self.evaluate(&x).map(|e| e.objective).unwrap_or(f64::NAN);
                serde_json::json!({ "x": x, "value": value })
            })
            .collect();
        serde_json::json!({
            "checks": checks,
            "function": self.name(),
            "dimension": self.dimension(),
            "seed": seed,
            "lower": self.bounds().lower(),
            "upper": self.bounds().upper(),
            "shift": self.minimizer(),
            "rotation_row_major": self.rotation(),
            "inner_minimizer": self.inner().minimizer(),
            "minimum": self.minimum(),
        })
    }
}

fn engines(d: usize, chosen: &Option<Vec<String>>) -> Result<Vec<Box<dyn Optimizer>>, Error> {
    let all: Vec<Box<dyn Optimizer>> = vec![
        Box::new(Pso::new().population(40)),
        Box::new(Ga::new().population(40)),
        Box::new(Hpsoga::new().population(40)),
        Box::new(De::new()),
        Box::new(Lshade::new(d)),
        Box::new(Lshade::jso(d)),
        Box::new(Cmaes::new(d)),
    ];
    let Some(names) = chosen else {
        return Ok(all);
    };
    for name in names {
        if !all.iter().any(|e| e.name().eq_ignore_ascii_case(name)) {
            return Err(Error::setting(
                "--engines",
                name,
                "PSO, GA, HPSOGA, DE, L-SHADE, jSO or CMA-ES",
            ));
        }
    }
    Ok(all
        .into_iter()
        .filter(|e| names.iter().any(|n| e.name().eq_ignore_ascii_case(n)))
        .collect())
}

/// Errors over the seeds, sorted, and evaluations per second.
fn errors(
    f: &dyn Benchmark,
    engine: &dyn Optimizer,
    local: Option<&LocalSearch>,
    args: &Args,
) -> Result<(Vec<f64>, f64), Error> {
    let mut best = Vec::new();
    let (mut evals, mut secs) = (0u64, 0.0f64);
    for seed in 0..args.seeds {
        let termination = Termination::new().max_evaluations(args.evals);
        let mut options = RunOptions::new(termination, seed).parallelism(Parallelism::Serial);
        if let Some(l) = local {
            options = options.stage(l.clone());
        }
        let r = engine.minimize_with(f, &options, &mut NoObserver)?;
        best.push(r.best.objective - f.minimum());
        evals += r.evaluations;
        secs += r.elapsed.as_secs_f64();
    }
    best.sort_by(f64::total_cmp);
    Ok((best, evals as f64 / secs))
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("benchmark_functions: {e}");
            ExitCode::from(2)
        }
    }
}

fn run(args: &Args) -> Result<(), Error> {
    let d = args.dim;
    let engines = engines(d, &args.engines)?;
    let stages: Vec<Option<LocalSearch>> = std::iter::once(None)
        .chain(args.local.map(|s| Some(LocalSearch::new().budget_share(s))))
        .collect();
    for local in stages.iter().flatten() {
        local.validate()?;
    }
    let label = |engine: &dyn Optimizer, local: &Option<LocalSearch>| match local {
        Some(_) => format!("{} + SLSQP", engine.name()),
        None => engine.name().to_string(),
    };
    let success = |e: &[f64]| e.iter().filter(|&&v| v <= 1e-8).count();
    println!(
        "{:?} suite, {d}-D, {} evaluations, seeds 0 to {}\n",
        args.suite,
        args.evals,
        args.seeds - 1
    );
    if args.suite == Suite::ShiftCheck {
        let plain = moved(d, args.instance_seed, false)?;
        println!("function | engine | median plain | median shifted | ratio");
        println!("---|---|---|---|---");
        let wanted = |name: &str| {
            args.functions
                .as_ref()
                .is_none_or(|f| f.iter().any(|w| w == name))
        };
        for shifted in plain.iter().filter(|f| wanted(f.name())) {
            let name = shifted.name();
            let unmoved = plain_of(name, d)?;
            let moved_only = (name == "modified schwefel")
                .then(|| minimiser_moved(shifted.minimizer()))
                .transpose()?;
            for engine in &engines {
                let (a, _) = errors(unmoved.as_ref(), engine.as_ref(), None, args)?;
                let ma = median(&a);
                let row = |label: &str, f: &dyn Benchmark| -> Result<(), Error> {
                    let (b, _) = errors(f, engine.as_ref(), None, args)?;
                    let mb = median(&b);
                    println!(
                        "{label} | {} | {ma:.3e} | {mb:.3e} | {:.2}",
                        engine.name(),
                        mb.max(1e-8) / ma.max(1e-8)
                    );
                    Ok(())
                };
                row(name, shifted.benchmark())?;
                if let Some(f) = &moved_only {
                    row("modified schwefel, minimiser moved only", f)?;
                }
            }
        }
        return Ok(());
    }
    let functions: Functions = match args.suite {
        Suite::Plain => plain(d)?,
        _ => {
            let suite = moved(d, args.instance_seed, true)?;
            if let Some(path) = &args.instances {
                let all: Vec<_> = suite
                    .iter()
                    .map(|f| f.instance(args.instance_seed))
                    .collect();
                let text = serde_json::to_string_pretty(&serde_json::json!({
                    "generator": "hpsoga::testfns::ShiftedRotated::new(function, seed)",
                    "evaluate": "f(z) with z = M (x - shift) + inner_minimizer, M row-major",
                    "instances": all,
                }))
                .map_err(|e| Error::setting("--instances", e.to_string(), "JSON"))?;
                std::fs::write(path, text).map_err(|e| Error::file(path, "write", e))?;
            }
            suite.into_iter().map(|f| f as Box<dyn Benchmark>).collect()
        }
    };
    println!("function | engine | median | best | worst | success | evals/s");
    println!("---|---|---|---|---|---|---");
    for f in &functions {
        for (engine, local) in engines
            .iter()
            .flat_map(|e| stages.iter().map(move |l| (e, l)))
        {
            let (e, rate) = errors(f.as_ref(), engine.as_ref(), local.as_ref(), args)?;
            println!(
                "{} | {} | {:.3e} | {:.3e} | {:.3e} | {}/{} | {:.2e}",
                f.name(),
                label(engine.as_ref(), local),
                median(&e),
                e[0],
                e[e.len() - 1],
                success(&e),
                e.len(),
                rate
            );
        }
    }
    Ok(())
}

/// The modified Schwefel with its minimiser moved to `shift` scaled from
/// [-400, 400] (where `ShiftedRotated` draws it) into [-150, 215] per
/// coordinate. There the box `[-500, 500]` holds around the minimiser the
/// basins it holds plain: Schwefel 2.26's deep negative basins stay out
/// (a shift above 223 brings the one at `z = -302.5` in), the mirror of
/// the best basin 158 above the minimiser stays in (a shift above 342
/// pushes it out), and no second mirror comes in (a shift below -158
/// brings one, 1.1 above the minimum). So the shift moves the minimiser
/// and nothing else.
fn minimiser_moved(shift: Vec<f64>) -> Result<ShiftedRotated<ModifiedSchwefel>, Error> {
    let to = shift
        .iter()
        .map(|&o| -150.0 + (o + 400.0) * 365.0 / 800.0)
        .collect::<Vec<f64>>();
    ShiftedRotated::moved_to(ModifiedSchwefel::new(to.len())?, to)
}

/// The plain function of a name in the moved suites.
fn plain_of(name: &str, d: usize) -> Result<Box<dyn Benchmark>, Error> {
    Ok(match name {
        "ellipsoid" => Box::new(Ellipsoid::new(d)?),
        "rosenbrock" => Box::new(Rosenbrock::new(d)?),
        "rastrigin" => Box::new(Rastrigin::new(d)?),
        "modified schwefel" => Box::new(ModifiedSchwefel::new(d)?),
        "ackley" => Box::new(Ackley::new(d)?),
        "griewank" => Box::new(Griewank::new(d)?),
        _ => Box::new(Weierstrass::new(d)?),
    })
}
