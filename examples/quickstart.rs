//! HPSOGA on a 10-dimensional Rastrigin function.
//!
//! Run with `cargo run --release --example quickstart`.
use hpsoga::{Hpsoga, Optimizer, Termination, testfns::Rastrigin};

fn main() -> Result<(), hpsoga::Error> {
    let problem = Rastrigin::new(10)?;
    let engine = Hpsoga::new().population(40);
    let termination = Termination::new().max_evaluations(200_000);
    let report = engine.minimize(&problem, &termination, 2013)?;

    println!("best value: {:.6e}", report.best.objective);
    println!(
        "{} evaluations, {} iterations, {:.1} ms, stopped by {:?}",
        report.evaluations,
        report.iterations,
        report.elapsed.as_secs_f64() * 1e3,
        report.stop_reason
    );
    Ok(())
}
