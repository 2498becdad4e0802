//! Decisions of the reference scenario that fly the whole manoeuvre, for
//! measuring what a full evaluation costs: each aircraft holds its initial
//! speed in level flight or a coordinated turn of up to 0.3 rad of bank
//! per interval, with a thrust a few per cent off the level-flight drag.
//! Shared by the `formation_throughput` example and the `formation`
//! bench, so that both time the same work.

use hpsoga::formation::AircraftFormation;
use rand::{RngExt, SeedableRng};
use rand_xoshiro::Xoshiro256PlusPlus;

/// `count` such decisions, row after row, from `seed`.
pub fn full_flights(problem: &AircraftFormation, count: usize, seed: u64) -> Vec<f64> {
    let layout = problem.layout();
    let sc = problem.scenario();
    let mut rng = Xoshiro256PlusPlus::seed_from_u64(seed);
    let mut rows = Vec::with_capacity(count * layout.len());
    for _ in 0..count {
        let mut x = vec![0.0; layout.len()];
        for (v, (aircraft, initial)) in sc.vehicles().iter().zip(sc.initial_states()).enumerate() {
            for k in 0..layout.intervals() {
                let bank: f64 = rng.random_range(-0.3..0.3);
                let n = 1.0 / bank.cos();
                let thrust = aircraft.drag(initial[0], n) * rng.random_range(0.97..1.03);
                x[layout.index(v, k, 0)] = thrust;
                x[layout.index(v, k, 1)] = n;
                x[layout.index(v, k, 2)] = bank;
            }
        }
        x[layout.interval_length_index()] = rng.random_range(8.0..14.0);
        rows.extend_from_slice(&x);
    }
    rows
}
