//! Evaluations of the reference scenario (5 aircraft, 10 intervals of 20
//! RK4 sub-steps: 4,000 right-hand sides each) on full flights, one
//! decision at a time and in batches of SIMD lanes on each instruction set
//! this CPU has; plus a 40-aircraft scenario, where the pair checks grow as
//! N^2, and an assessment; and a finite-difference gradient's 151
//! neighbours with their constraint vectors, flown in full and as
//! neighbours of their base; and a run that is mostly its local stage
//! (SLSQP's gradients and least-squares subproblems). Throughput is in
//! evaluations per second.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hpsoga::formation::{AircraftFormation, FormationProblem, PointMassAircraft, Scenario};
use hpsoga::lanes::Simd;
use hpsoga::study::{Algorithm, Preset};
use hpsoga::{Evaluation, NoObserver, Optimizer, Parallelism, Problem};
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

/// Evaluations of `Scenario::line_to_wedge(n)` for growing fleets, one at
/// a time and in batches on the detected instruction set: the cost per
/// aircraft as the pair checks grow as N^2. Throughput is in evaluations.
fn bench_fleets(c: &mut Criterion) {
    let mut group = c.benchmark_group("formation_fleet");
    group.throughput(Throughput::Elements(POPULATION as u64));
    for n in [5, 10, 20, 40] {
        let problem = FormationProblem::new(Scenario::line_to_wedge(n).unwrap()).unwrap();
        let points = flights::full_flights(&problem, POPULATION, 1);
        let dim = problem.dimension();
        group.bench_function(BenchmarkId::new("single", n), |b| {
            b.iter(|| {
                for x in points.chunks(dim) {
                    black_box(problem.evaluate(black_box(x)).ok());
                }
            })
        });
        let mut out = vec![Ok(Evaluation::WORST); POPULATION];
        group.bench_function(BenchmarkId::new("batch", n), |b| {
            b.iter(|| problem.evaluate_batch(black_box(&points), &mut out))
        });
    }
    group.finish();
}

/// One forward-difference gradient of a full flight, as the local stage
/// asks for it: the 151 neighbours with their constraint vectors, flown
/// in full (`evaluate_batch_with_constraints`) and from where each departs
/// from the base (`evaluate_neighbours_with_constraints`).
fn bench_gradient(c: &mut Criterion) {
    let mut group = c.benchmark_group("formation_duan2013_gradient");
    for simd in Simd::available() {
        let problem = FormationProblem::new(Scenario::duan2013())
            .unwrap()
            .with_simd(simd)
            .unwrap();
        let base = flights::full_flights(&problem, 1, 1);
        let (lower, upper) = (problem.bounds().lower(), problem.bounds().upper());
        let dim = base.len();
        let mut points = Vec::with_capacity(dim * dim);
        for j in 0..dim {
            let mut x = base.clone();
            x[j] += 1e-7 * (upper[j] - lower[j]);
            points.extend_from_slice(&x);
        }
        let width = problem.constraint_counts().total();
        let mut g = vec![0.0; dim * width];
        let mut out = vec![Ok(Evaluation::WORST); dim];
        group.throughput(Throughput::Elements(dim as u64));
        group.bench_function(BenchmarkId::new("full", simd), |b| {
            b.iter(|| problem.evaluate_batch_with_constraints(black_box(&points), &mut g, &mut out))
        });
        group.bench_function(BenchmarkId::new("neighbours", simd), |b| {
            b.iter(|| {
                problem.evaluate_neighbours_with_constraints(
                    &base,
                    black_box(&points),
                    &mut g,
                    &mut out,
                )
            })
        });
    }
    group.finish();
}

/// One Jacobian of the constraint vector with the objective's gradient,
/// three ways, each timed per Jacobian: exact (forward-mode duals through
/// the flight, `Problem::derivatives`), and forward differences from the
/// 151 neighbours flown from where they depart from the base on the best
/// instruction set; beside one evaluation with its constraints, the unit
/// that the local stage's budget counts in.
fn bench_jacobian(c: &mut Criterion) {
    let mut group = c.benchmark_group("formation_duan2013_jacobian");
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let base = flights::full_flights(&problem, 1, 1);
    let dim = base.len();
    let width = problem.constraint_counts().total();
    let entries = problem.derivative_pattern().unwrap().len();
    let (mut gradient, mut jacobian) = (vec![0.0; dim], vec![0.0; entries]);
    group.bench_function("exact", |b| {
        b.iter(|| {
            problem
                .derivatives(black_box(&base), &mut gradient, &mut jacobian)
                .unwrap()
        })
    });
    let mut g = vec![0.0; width];
    group.bench_function("one_evaluation", |b| {
        b.iter(|| black_box(problem.evaluate_with_constraints(black_box(&base), &mut g, &mut [])))
    });
    let (lower, upper) = (problem.bounds().lower(), problem.bounds().upper());
    let mut points = Vec::with_capacity(dim * dim);
    for j in 0..dim {
        let mut x = base.clone();
        x[j] += 1e-7 * (upper[j] - lower[j]);
        points.extend_from_slice(&x);
    }
    let mut rows = vec![0.0; dim * width];
    let mut out = vec![Ok(Evaluation::WORST); dim];
    group.bench_function("forward_differences", |b| {
        b.iter(|| {
            problem.evaluate_neighbours_with_constraints(
                &base,
                black_box(&points),
                &mut rows,
                &mut out,
            )
        })
    });
    group.finish();
}

/// The default preset's HPSOGA on 3,000 evaluations, 90 % of them for
/// SLSQP, on one thread: 300 for the engine, then one start of about 24
/// steps, each a gradient (151 neighbours) and a least-squares subproblem
/// on 151 variables and 653 rows (351 constraints and the bounds).
fn bench_local_stage(c: &mut Criterion) {
    let mut preset = Preset::memetic();
    preset.population = 100;
    preset.iterations = 29;
    preset.local = preset.local.map(|l| l.budget_share(0.9));
    let problem = preset.problem(Scenario::duan2013()).unwrap();
    let engine = preset.engine(Algorithm::Hpsoga, problem.dimension());
    let options = (preset.options(2013).unwrap()).parallelism(Parallelism::Serial);
    let mut group = c.benchmark_group("formation_duan2013_local_stage");
    group.sample_size(20);
    group.bench_function("hpsoga_3000", |b| {
        b.iter(|| {
            engine
                .minimize_with(&problem, &options, &mut NoObserver)
                .unwrap()
        })
    });
    group.finish();
}

fn formation(c: &mut Criterion) {
    bench_local_stage(c);
    bench_gradient(c);
    bench_jacobian(c);
    bench_problem(c, "formation_duan2013", || {
        FormationProblem::new(Scenario::duan2013()).unwrap()
    });
    bench_problem(c, "formation_40_aircraft", forty);
    bench_fleets(c);
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let x = flights::full_flights(&problem, 1, 1);
    c.bench_function("formation_duan2013_assess", |b| {
        b.iter(|| problem.assess(black_box(&x)).unwrap())
    });
}

criterion_group!(benches, formation);
criterion_main!(benches);
