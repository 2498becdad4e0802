//! Type-2 reconfiguration (the paper's Section I): any aircraft may take
//! any slot of its type, and the search finds the assignment together
//! with the controls. Solves a scenario whose listed order of slots is a
//! poor assignment, prints the assignment found and T, and the T reached
//! when the same scenario is solved as type 1 (each aircraft to its listed
//! slot), then as type 1 under the assignment found.
//!
//! ```sh
//! cargo run --release --example type2_reconfiguration
//! cargo run --release --example type2_reconfiguration -- --every-assignment
//! cargo run --release --example type2_reconfiguration -- --scenario scenarios/type2_scrambled.toml
//! ```
//!
//! Without `--scenario`: the reference scenario's aircraft and V with the
//! slots of UAVs 1 and 5 exchanged, and those of 2 and 4
//! (`scenarios/type2_scrambled.toml`). `--every-assignment` also solves
//! type 1 under every assignment of the slots within types (24 for the
//! reference fleet), for the best T a type-1 solver can reach.

use std::process::ExitCode;
use std::time::Instant;

use clap::Parser;
use hpsoga::formation::{PointMassAircraft, Scenario, SlotAssignment};
use hpsoga::study::{Algorithm, Preset, Solution};
use hpsoga::{Error, NoObserver};

#[derive(Debug, Parser)]
#[command(about = "Type-2 formation reconfiguration against type 1 on the same aircraft and slots")]
struct Args {
    /// Seed of every run.
    #[arg(long, default_value_t = 2013)]
    seed: u64,
    /// A scenario file (docs/scenario-format.md); by type or listed, it is
    /// solved both ways.
    #[arg(long)]
    scenario: Option<std::path::PathBuf>,
    /// Also solve type 1 under every assignment of slots within types.
    #[arg(long)]
    every_assignment: bool,
    /// Engine: HPSOGA, PSO, GA or DE.
    #[arg(long, default_value = "HPSOGA")]
    algorithm: String,
}

type Aircraft = Scenario<PointMassAircraft, 6, 3>;

/// The reference scenario with the slots of UAVs 1 and 5, and 2 and 4,
/// exchanged, by type.
fn scrambled() -> Result<Aircraft, Error> {
    let reference = Scenario::duan2013();
    let order = [4, 3, 2, 1, 0];
    let mut b = Scenario::builder()
        .name("type2_scrambled")
        .slot_assignment(SlotAssignment::ByType);
    for (i, &j) in order.iter().enumerate() {
        b = b.vehicle(
            reference.vehicles()[i],
            reference.initial_states()[i],
            reference.slots()[j],
        );
    }
    b.centre(reference.centre()).build()
}

/// `scenario` with its slots listed in the order `slot_of` (vehicle `i`
/// listed with slot `slot_of[i]`, types along), as type 1.
fn listed(scenario: &Aircraft, slot_of: &[usize]) -> Result<Aircraft, Error> {
    let mut b = scenario
        .clone()
        .into_builder()
        .slots(slot_of.iter().map(|&s| scenario.slots()[s]));
    if !scenario.slot_types().is_empty() {
        b = b.slot_types(slot_of.iter().map(|&s| scenario.slot_types()[s].clone()));
    }
    b.slot_assignment(SlotAssignment::Listed).build()
}

struct Outcome {
    solution: Solution,
    wall: f64,
}

fn solve(preset: &Preset, algorithm: Algorithm, sc: Aircraft, seed: u64) -> Result<Outcome, Error> {
    let problem = preset.problem(sc)?;
    let start = Instant::now();
    let report = preset.solve(algorithm, &problem, seed, &mut NoObserver)?;
    let wall = start.elapsed().as_secs_f64();
    Ok(Outcome {
        solution: Solution::new(&problem, algorithm.name(), seed, &report)?,
        wall,
    })
}

/// Every permutation of `items`.
fn permutations(items: &[usize]) -> Vec<Vec<usize>> {
    if items.len() <= 1 {
        return vec![items.to_vec()];
    }
    let mut out = Vec::new();
    for (i, &first) in items.iter().enumerate() {
        let mut rest = items.to_vec();
        rest.remove(i);
        for mut p in permutations(&rest) {
            p.insert(0, first);
            out.push(p);
        }
    }
    out
}

/// Every assignment of slots to vehicles within types, the centre to its
/// own slot.
fn assignments(sc: &Aircraft) -> Vec<Vec<usize>> {
    let n = sc.vehicle_count();
    let type_of = |list: &[String], i: usize| list.get(i).cloned().unwrap_or_default();
    let mut all: Vec<Vec<usize>> = vec![(0..n).collect()];
    let mut names: Vec<String> = (0..n).map(|i| type_of(sc.vehicle_types(), i)).collect();
    names.sort();
    names.dedup();
    for t in names {
        let vehicles: Vec<usize> = (0..n)
            .filter(|&v| v != sc.centre() && type_of(sc.vehicle_types(), v) == t)
            .collect();
        let slots: Vec<usize> = (0..n)
            .filter(|&s| s != sc.centre() && type_of(sc.slot_types(), s) == t)
            .collect();
        let mut next = Vec::new();
        for base in &all {
            for p in permutations(&slots) {
                let mut a = base.clone();
                for (v, s) in vehicles.iter().zip(p) {
                    a[*v] = s;
                }
                next.push(a);
            }
        }
        all = next;
    }
    all
}

fn describe(slot_of: &[usize]) -> String {
    let pairs: Vec<String> = slot_of
        .iter()
        .enumerate()
        .map(|(v, s)| format!("{}->{}", v + 1, s + 1))
        .collect();
    pairs.join(" ")
}

fn t_of(o: &Outcome) -> String {
    let a = &o.solution.assessment;
    if a.is_solution {
        format!("{:.2}", a.terminal_time_s)
    } else {
        format!("no solution ({:.2})", a.terminal_time_s)
    }
}

fn run(args: &Args) -> Result<(), Error> {
    let algorithm: Algorithm = args.algorithm.parse()?;
    let preset = Preset::memetic();
    let scenario = match &args.scenario {
        Some(path) => Scenario::from_toml_file(path)?,
        None => scrambled()?,
    };
    let n = scenario.vehicle_count();
    let by_type = scenario
        .clone()
        .into_builder()
        .slot_assignment(SlotAssignment::ByType)
        .build()?;
    let free = solve(&preset, algorithm, by_type, args.seed)?;
    let found: Vec<usize> = free
        .solution
        .assigned_slots
        .as_ref()
        .map(|s| s.iter().map(|v| v - 1).collect())
        .unwrap_or_else(|| (0..n).collect());
    let as_listed = solve(
        &preset,
        algorithm,
        listed(&scenario, &(0..n).collect::<Vec<_>>())?,
        args.seed,
    )?;
    let under_found = solve(&preset, algorithm, listed(&scenario, &found)?, args.seed)?;

    println!(
        "scenario {} ({} aircraft, {}, seed {})",
        scenario.name(),
        n,
        algorithm.name(),
        args.seed
    );
    println!();
    println!("| run | assignment (vehicle->slot) | T (s) | wall (s) |");
    println!("|---|---|---|---|");
    println!(
        "| type 2 | {} | {} | {:.1} |",
        describe(&found),
        t_of(&free),
        free.wall
    );
    println!(
        "| type 1, listed order | {} | {} | {:.1} |",
        describe(&(0..n).collect::<Vec<_>>()),
        t_of(&as_listed),
        as_listed.wall
    );
    println!(
        "| type 1, the assignment found | {} | {} | {:.1} |",
        describe(&found),
        t_of(&under_found),
        under_found.wall
    );
    if args.every_assignment {
        let all = assignments(&scenario);
        eprintln!("solving type 1 under {} assignments", all.len());
        let mut best: Option<(f64, Vec<usize>)> = None;
        println!();
        println!("| type 1 under | T (s) | wall (s) |");
        println!("|---|---|---|");
        for a in all {
            let o = solve(&preset, algorithm, listed(&scenario, &a)?, args.seed)?;
            println!("| {} | {} | {:.1} |", describe(&a), t_of(&o), o.wall);
            let s = &o.solution.assessment;
            if s.is_solution && best.as_ref().is_none_or(|(t, _)| s.terminal_time_s < *t) {
                best = Some((s.terminal_time_s, a));
            }
        }
        match best {
            Some((t, a)) => {
                let t2 = free.solution.assessment.terminal_time_s;
                println!();
                println!(
                    "best type 1: T = {t:.2} s under {}; type 2: T = {t2:.2} s ({:+.2} %)",
                    describe(&a),
                    100.0 * (t2 / t - 1.0)
                );
            }
            None => println!("\nno assignment solved as type 1"),
        }
    }
    Ok(())
}

fn main() -> ExitCode {
    let args = Args::parse();
    match run(&args) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("type2_reconfiguration: {e}");
            ExitCode::from(2)
        }
    }
}
