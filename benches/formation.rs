//! Evaluations of the reference scenario (5 aircraft, 10 intervals of 20
//! RK4 sub-steps: 4,000 right-hand sides each) on full flights, one
//! decision at a time and in batches of SIMD lanes on each instruction set
//! this CPU has; plus a 40-aircraft scenario, where the pair checks grow as
//! N^2, and an assessment. Throughput is in evaluations per second.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hpsoga::formation::{AircraftFormation, FormationProblem, PointMassAircraft, Scenario};
use hpsoga::lanes::Simd;
use hpsoga::{Evaluation, Problem};
use nalgebra::{SVector, Vector3};

#[path = "../examples/shared/flights.rs"]
mod flights;

const POPULATION: usize = 64;

fn bench_problem(c: &mut Criterion, name: &str, make: impl Fn() -> AircraftFormation) {
    let base = make();
    let points = flights::full_flights(&base, POPULATION, 1);
    let dim = base.dimension();
    let mut group = c.benchmark_group(name);
    group.throughput(Throughput::Elements(POPULATION as u64));
    group.bench_function("single", |b| {
        b.iter(|| {
            for x in points.chunks(dim) {
                black_box(base.evaluate(black_box(x)).ok());
            }
        })
    });
    for simd in Simd::available() {
        let problem = make().with_simd(simd).unwrap();
        let mut out = vec![Ok(Evaluation::WORST); POPULATION];
        group.bench_function(BenchmarkId::new("batch", simd), |b| {
            b.iter(|| problem.evaluate_batch(black_box(&points), &mut out))
        });
    }
    group.finish();
}

/// 40 aircraft in eight columns of five, 6 km apart, flying on into a
/// wider grid: 780 pairs against the reference scenario's 10.
fn forty() -> AircraftFormation {
    let a = PointMassAircraft::default();
    let mut b = Scenario::builder().centre(0);
    for i in 0..40 {
        let (row, col) = ((i / 8) as f64, (i % 8) as f64);
        let start = SVector::from([200.0, 0.0, 0.0, -6e3 * row, 6e3 * col, 2000.0 + 100.0 * row]);
        b = b.vehicle(a, start, Vector3::new(-7e3 * row, 7e3 * col, 100.0 * row));
    }
    let scenario = b.communication_distance(1e5).build().unwrap();
    FormationProblem::new(scenario).unwrap()
}

fn formation(c: &mut Criterion) {
    bench_problem(c, "formation_duan2013", || {
        FormationProblem::new(Scenario::duan2013()).unwrap()
    });
    bench_problem(c, "formation_40_aircraft", forty);
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let x = flights::full_flights(&problem, 1, 1);
    c.bench_function("formation_duan2013_assess", |b| {
        b.iter(|| problem.assess(black_box(&x)).unwrap())
    });
}

criterion_group!(benches, formation);
criterion_main!(benches);
