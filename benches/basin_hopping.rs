//! Monotonic basin hopping against the plain local stage, on the paper's
//! reconfiguration: HPSOGA of the `memetic` preset followed by its SLSQP
//! stage, or by the same SLSQP inside `BasinHopping`, on the same budget
//! and seeds. Prints one markdown row a seed and a median row. A bench of
//! solution quality, not of speed: it is a bench target so that the test
//! suite's build does not compile it.
//!
//! ```sh
//! cargo bench --bench basin_hopping -- [SEEDS] [PERTURBATION] [FIRST] [HOP]
//! ```
//!
//! SEEDS (default 5) runs seeds 1..=SEEDS; PERTURBATION (default 0.01) is
//! each coordinate's hop, as a fraction of its range; FIRST (default 0.5)
//! and HOP (default 0.1) are the shares of the stage's budget of the first
//! refinement and of each hop.

use std::time::Instant;

use hpsoga::formation::Scenario;
use hpsoga::study::Preset;
use hpsoga::{BasinHopping, NoObserver, Optimizer, stats};

fn main() -> Result<(), Box<dyn std::error::Error>> {
    // `cargo bench` adds flags of its own (`--bench`): only the numbers
    // are this program's.
    let mut args = std::env::args().skip(1).filter(|a| !a.starts_with("--"));
    let seeds: u64 = args.next().map_or(Ok(5), |s| s.parse())?;
    let perturbation: f64 = args.next().map_or(Ok(0.01), |s| s.parse())?;
    let first: f64 = args.next().map_or(Ok(0.5), |s| s.parse())?;
    let hop: f64 = args.next().map_or(Ok(0.1), |s| s.parse())?;
    let preset = Preset::memetic();
    let local = preset
        .local
        .clone()
        .ok_or("the memetic preset has a local stage")?;
    let problem = preset.problem(Scenario::duan2013())?;
    let hopping = BasinHopping::new(local)
        .perturbation(perturbation)
        .first_share(first)
        .hop_share(hop);
    hpsoga::Stage::validate(&hopping)?;
    println!(
        "| seed | plain: solution | T (s) | wall (s) | hopping: solution | T (s) | hops | wall (s) |"
    );
    println!("|---|---|---|---|---|---|---|---|");
    let (mut plain_t, mut hop_t) = (Vec::new(), Vec::new());
    for seed in 1..=seeds {
        let clock = Instant::now();
        let plain =
            preset
                .hpsoga()
                .minimize_with(&problem, &preset.options(seed)?, &mut NoObserver)?;
        let plain_wall = clock.elapsed().as_secs_f64();
        let clock = Instant::now();
        let options = preset.options(seed)?.stage(hopping.clone());
        let hopped = preset
            .hpsoga()
            .minimize_with(&problem, &options, &mut NoObserver)?;
        let hop_wall = clock.elapsed().as_secs_f64();
        let (a, b) = (
            problem.assess(&plain.best_point)?,
            problem.assess(&hopped.best_point)?,
        );
        let starts = hopped.local.as_ref().map_or(0, |l| l.starts.len());
        println!(
            "| {seed} | {} | {:.2} | {plain_wall:.1} | {} | {:.2} | {starts} | {hop_wall:.1} |",
            if a.is_solution { "yes" } else { "no" },
            a.terminal_time_s,
            if b.is_solution { "yes" } else { "no" },
            b.terminal_time_s,
        );
        if a.is_solution {
            plain_t.push(a.terminal_time_s);
        }
        if b.is_solution {
            hop_t.push(b.terminal_time_s);
        }
    }
    println!(
        "| median | {}/{seeds} | {:.2} | | {}/{seeds} | {:.2} | | |",
        plain_t.len(),
        stats::median(&plain_t),
        hop_t.len(),
        stats::median(&hop_t),
    );
    Ok(())
}
