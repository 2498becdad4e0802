//! The reference scenario on an archipelago of islands, on threads or on
//! MPI ranks, with the same result for the same seed.
//!
//! ```sh
//! cargo run --release --example islands -- --islands 4 --out results/islands
//! # across MPI ranks (build with the `mpi` feature; K islands on R ranks, R divides K):
//! cargo build --release --example islands --features mpi
//! mpirun -np 2 target/release/examples/islands --mpi --islands 4 --out results/islands
//! ```
//!
//! Each island runs the preset's engine settings (`--preset`, default
//! `memetic`) with `--population` individuals for `--iterations`
//! iterations; every `--migrate-every` iterations each island sends its
//! best `--migrants` along `--topology`. The local stage refines the best
//! points of the whole archipelago with what all islands left of their
//! budgets (`--local each`: each island its own). Rank 0 prints the table and writes
//! `OUT/solution.json`, as the paper example does. With
//! `--checkpoint-every E` the archipelago is checkpointed to
//! `OUT/islands.ckpt` every E migrations and continues from it when run
//! again with the same flags.

use std::io::Write as _;
use std::path::PathBuf;
use std::process::ExitCode;

use clap::Parser;
use hpsoga::islands::{
    Archipelago, InProcess, LocalPlacement, Migration, MigrationTopology, Transport,
};
use hpsoga::study::{Algorithm, Preset, Solution};
use hpsoga::{AnyEngine, Checkpointing, Control, Error, Progress};

#[derive(Debug, Parser)]
#[command(about = "The formation reconfiguration of Table 1 on an archipelago of islands")]
struct Args {
    /// Number of islands.
    #[arg(long, default_value_t = 4)]
    islands: usize,
    /// Engines of the islands, comma-separated (HPSOGA, PSO, GA, DE),
    /// repeated in turn over the islands.
    #[arg(long, value_delimiter = ',', default_value = "HPSOGA")]
    engines: Vec<String>,
    /// Individuals per island.
    #[arg(long, default_value_t = 25)]
    population: usize,
    /// Iterations per island (the preset's by default).
    #[arg(long)]
    iterations: Option<usize>,
    /// The master seed; each island's is derived from it.
    #[arg(long, default_value_t = 2013)]
    seed: u64,
    /// `memetic`, `tuned` or `paper` (docs/results.md).
    #[arg(long, default_value = "memetic")]
    preset: String,
    /// Where the local stage (memetic preset) runs: `pooled` (the
    /// archipelago's best points, with what every island left of its
    /// budget) or `each` (every island its own, with its own share).
    #[arg(long, default_value = "pooled", value_parser = ["pooled", "each"])]
    local: String,
    /// Starts of the local stage (the preset's by default).
    #[arg(long)]
    local_starts: Option<usize>,
    /// `ring`, `full` or `random:D` (a random D-regular graph).
    #[arg(long, default_value = "ring")]
    topology: String,
    /// Iterations between migrations.
    #[arg(long, default_value_t = 20)]
    migrate_every: usize,
    /// Migrants each island sends.
    #[arg(long, default_value_t = 2)]
    migrants: usize,
    /// Folder of solution.json (and of the checkpoint).
    #[arg(long, default_value = "results/islands")]
    out: PathBuf,
    /// Checkpoint every E migrations to OUT/islands.ckpt, and continue from it.
    #[arg(long, value_name = "E")]
    checkpoint_every: Option<usize>,
    /// Spread the islands over the ranks of an MPI job (`mpirun -np R`).
    #[arg(long)]
    mpi: bool,
}

fn main() -> ExitCode {
    let args = Args::parse();
    if args.mpi {
        return on_mpi(&args);
    }
    exit_code(go(&args, &InProcess))
}

/// Prints a run's error and gives the exit status: 2 for a refused setting,
/// file or rank, 1 for anything else.
fn exit_code(result: Result<(), Error>) -> ExitCode {
    let Err(e) = result else {
        return ExitCode::SUCCESS;
    };
    // One write for the whole line: ranks share the terminal, and a line
    // written piece by piece interleaves with another rank's.
    let line = format!("islands: {e}\n");
    let _ = std::io::stderr().write_all(line.as_bytes());
    match e {
        Error::InvalidSetting { .. }
        | Error::Checkpoint { .. }
        | Error::OtherProblem { .. }
        | Error::RanksDisagree { .. } => ExitCode::from(2),
        _ => ExitCode::from(1),
    }
}

#[cfg(feature = "mpi")]
fn on_mpi(args: &Args) -> ExitCode {
    use hpsoga::islands::mpi::collective::CommunicatorCollectives;
    let Some(universe) = hpsoga::islands::mpi::initialize() else {
        return exit_code(Err(Error::Transport {
            reason: "MPI is already initialised".to_string(),
        }));
    };
    let result = go(args, &hpsoga::islands::MpiTransport::new(universe.world()));
    // Every rank reaches the same refusal (the ranks agreed on it), so every
    // rank prints it and then waits for the others: a rank that left first
    // would have mpirun end the job before the others had said why. After
    // any other error a rank may be gone, and waiting could hang.
    let agreed = matches!(result, Err(Error::RanksDisagree { .. }));
    let code = exit_code(result);
    if agreed {
        universe.world().barrier();
    }
    code
}

#[cfg(not(feature = "mpi"))]
fn on_mpi(_: &Args) -> ExitCode {
    exit_code(Err(Error::InvalidSetting {
        name: "--mpi",
        value: "a build without the mpi feature".to_string(),
        expected: "cargo build --release --example islands --features mpi",
    }))
}

fn topology(text: &str) -> Result<MigrationTopology, Error> {
    match text {
        "ring" => Ok(MigrationTopology::Ring),
        "full" => Ok(MigrationTopology::Full),
        _ => match text.strip_prefix("random:").map(str::parse) {
            Some(Ok(degree)) => Ok(MigrationTopology::RandomRegular { degree }),
            _ => Err(Error::InvalidSetting {
                name: "--topology",
                value: text.to_string(),
                expected: "ring, full or random:D with D a whole number",
            }),
        },
    }
}

/// Every flag is checked, on every rank, before the first evaluation.
fn go(args: &Args, transport: &dyn Transport) -> Result<(), Error> {
    let mut preset = Preset::by_name(&args.preset)?;
    preset.population = args.population;
    preset.iterations = args.iterations.unwrap_or(preset.iterations);
    if let Some(n) = args.local_starts {
        preset.local = preset.local.map(|l| l.starts(n));
    }
    if let Some(l) = &preset.local {
        l.validate()?;
    }
    let kinds: Vec<Algorithm> = args
        .engines
        .iter()
        .map(|e| e.parse())
        .collect::<Result<_, _>>()?;
    if kinds.is_empty() {
        return Err(Error::InvalidSetting {
            name: "--engines",
            value: "none".to_string(),
            expected: "at least one engine",
        });
    }
    // Before the engines are built: a number of islands past the limit
    // would allocate them all first.
    if args.islands == 0 || args.islands > hpsoga::islands::MAX_ISLANDS {
        return Err(Error::setting(
            "--islands",
            args.islands,
            "1 to MAX_ISLANDS (4096) islands",
        ));
    }
    let problem = preset.problem(hpsoga::formation::Scenario::duan2013())?;
    let dimension = hpsoga::Problem::dimension(&problem);
    let engines: Vec<AnyEngine> = (0..args.islands)
        .map(|i| preset.engine(kinds[i % kinds.len()], dimension))
        .collect();
    let migration = Migration::new(args.migrate_every, args.migrants)?;
    let placement = match args.local.as_str() {
        "each" => LocalPlacement::EachIsland,
        _ => LocalPlacement::Pooled,
    };
    let options = preset.options_for(&problem, args.seed)?;
    let islands = Archipelago::new(engines, topology(&args.topology)?, migration, options)?
        .local_placement(placement);
    let checkpointing = (args.checkpoint_every)
        .map(|e| Checkpointing::every(e, args.out.join("islands.ckpt")))
        .transpose()?;
    let root = transport.rank() == 0;
    if root {
        eprintln!(
            "{} islands of {} on {} rank(s), {} topology, {} migrants every {} iterations",
            islands.islands(),
            args.population,
            transport.ranks(),
            args.topology,
            args.migrants,
            args.migrate_every
        );
    }
    let mut observer = |p: &Progress| {
        if root
            && p.iteration
                .is_multiple_of(args.migrate_every.saturating_mul(10))
        {
            eprintln!(
                "iteration {:>5}: {:>9} evaluations, best {:.4} (violation {:.3e})",
                p.iteration, p.evaluations, p.best.objective, p.best.violation
            );
        }
        Control::Continue
    };
    let report = match &checkpointing {
        Some(c) => islands.minimize_checkpointed(&problem, &mut observer, transport, c)?,
        None => islands.minimize_on(&problem, &mut observer, transport)?,
    };
    if root {
        println!("{report}");
        let mut solution = Solution::from_archipelago(&problem, args.seed, &report)?;
        solution.settings = preset.record();
        print!("{}", Solution::table(std::slice::from_ref(&solution)));
        std::fs::create_dir_all(&args.out).map_err(|e| Error::file(&args.out, "create", e))?;
        solution.write(&args.out.join("solution.json"))?;
    }
    Ok(())
}
