//! Driving an engine by hand: the run asks for candidates, your own code
//! evaluates them (here a stand-in for an external simulator that takes a
//! whole batch at once), and you tell the run what came back. The result
//! is the same, bit for bit, as letting `minimize` evaluate through the
//! `Problem` trait with the same seed.
//!
//! ```sh
//! cargo run --release --example ask_tell
//! ```

use hpsoga::testfns::Rosenbrock;
use hpsoga::{
    Evaluation, EvaluationFailure, EvaluationResult, Hpsoga, NoObserver, Problem, Run, RunOptions,
    Termination,
};

/// What an external simulator would do with one batch: one result per
/// row, some of them failures.
fn external_simulator(rows: &[f64], dim: usize) -> Vec<EvaluationResult> {
    rows.chunks(dim)
        .map(|x| {
            let f: f64 = x
                .windows(2)
                .map(|w| 100.0 * (w[1] - w[0] * w[0]).powi(2) + (1.0 - w[0]).powi(2))
                .sum();
            if f > 1e5 {
                Err(EvaluationFailure::new("the simulator gave up"))
            } else {
                Ok(Evaluation::feasible(f))
            }
        })
        .collect()
}

/// The same function as a `Problem`, for the one-call path.
struct Simulated(Rosenbrock);

impl Problem for Simulated {
    fn bounds(&self) -> &hpsoga::Bounds {
        self.0.bounds()
    }
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        external_simulator(x, x.len()).remove(0)
    }
}

fn main() -> Result<(), hpsoga::Error> {
    let dim = 6;
    let problem = Simulated(Rosenbrock::new(dim)?);
    let options = RunOptions::new(Termination::new().max_evaluations(30_000), 2013);

    let mut run = Run::new(Hpsoga::new(), problem.bounds(), options.clone())?;
    let mut batches = 0;
    while !run.is_finished() {
        let results = external_simulator(run.ask(), dim);
        run.tell(&results)?;
        batches += 1;
        if run.iterations() % 200 == 0 {
            println!(
                "iteration {:>4}: {} evaluations, best {:.3e}",
                run.iterations(),
                run.evaluations(),
                run.best().objective
            );
        }
    }
    let by_hand = run.into_report();
    println!("by hand ({batches} batches): {by_hand}");

    let mut run = Run::new(Hpsoga::new(), problem.bounds(), options)?;
    let by_minimize = run.minimize(&problem, &mut NoObserver)?;
    println!("minimize:              {by_minimize}");
    println!(
        "same outcome, bit for bit: {}",
        by_hand.same_outcome(&by_minimize)
    );
    Ok(())
}
