//! One evaluation of the reference scenario (5 aircraft, 10 intervals of 20
//! RK4 sub-steps: 1,000 aircraft steps and 2,010 pair checks).

use std::hint::black_box;

use criterion::{Criterion, criterion_group, criterion_main};
use hpsoga::Problem;
use hpsoga::formation::{FormationProblem, Scenario};

fn formation(c: &mut Criterion) {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let b = problem.bounds();
    // Every control at mid-bound, dt_p = 10 s.
    let mut x: Vec<f64> = b
        .lower()
        .iter()
        .zip(b.upper())
        .map(|(lo, hi)| 0.5 * (lo + hi))
        .collect();
    *x.last_mut().unwrap() = 10.0;
    // Level flight with a gentle bank, so that the whole 100 s is flown
    // (mid-bound controls pull every aircraft into a loop that ends the
    // simulation early).
    let aircraft = problem.scenario().vehicles()[0];
    let layout = problem.layout();
    let mut level = x.clone();
    for v in 0..layout.vehicles() {
        for k in 0..layout.intervals() {
            level[layout.index(v, k, 0)] = aircraft.level_flight_drag(200.0);
            level[layout.index(v, k, 1)] = 1.0 / 0.2f64.cos();
            level[layout.index(v, k, 2)] = if v % 2 == 0 { 0.2 } else { -0.2 };
        }
    }
    c.bench_function("formation_duan2013_evaluate_level", |bench| {
        bench.iter(|| problem.evaluate(black_box(&level)))
    });
    c.bench_function("formation_duan2013_evaluate_midbound", |bench| {
        bench.iter(|| problem.evaluate(black_box(&x)))
    });
    c.bench_function("formation_duan2013_assess", |bench| {
        bench.iter(|| problem.assess(black_box(&x)).unwrap())
    });
}

criterion_group!(benches, formation);
criterion_main!(benches);
