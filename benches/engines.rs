//! Time per evaluation of each engine on a 30-dimensional sphere: the
//! engine's own overhead plus a trivial objective. Criterion reports it as
//! throughput (evaluations per second), serial and parallel.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hpsoga::testfns::Sphere;
use hpsoga::{Ga, Hpsoga, Optimizer, Parallelism, Problem, Pso, Termination};

const EVALUATIONS: u64 = 40_000;

fn engines(c: &mut Criterion) {
    let problem = Sphere::new(30).unwrap();
    let termination = Termination::new().max_evaluations(EVALUATIONS);
    // The objective alone, to subtract from the engines' time per evaluation.
    let point = vec![0.5; 30];
    c.bench_function("sphere30_objective_alone", |b| {
        b.iter(|| problem.evaluate(black_box(&point)))
    });
    let mut group = c.benchmark_group("sphere30");
    group.throughput(Throughput::Elements(EVALUATIONS));
    group.sample_size(20);
    for (mode, parallelism) in [
        ("serial", Parallelism::Serial),
        ("parallel", Parallelism::Parallel),
        ("auto", Parallelism::Auto),
    ] {
        let list: [Box<dyn Optimizer>; 3] = [
            Box::new(Pso::new().parallelism(parallelism)),
            Box::new(Ga::new().parallelism(parallelism)),
            Box::new(Hpsoga::new().parallelism(parallelism)),
        ];
        for engine in list {
            group.bench_function(BenchmarkId::new(engine.name(), mode), |b| {
                b.iter(|| {
                    black_box(
                        engine
                            .minimize(black_box(&problem), &termination, 1)
                            .unwrap(),
                    )
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, engines);
criterion_main!(benches);
