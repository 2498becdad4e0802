//! Time per evaluation of each engine on 30-dimensional sphere and
//! Rastrigin functions: the engine's own overhead plus a cheap objective.
//! Criterion reports it as throughput (evaluations per second), serial and
//! parallel; subtract the objective's own time (benched alone) to get the
//! engine's overhead per evaluation.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hpsoga::testfns::{Rastrigin, Sphere};
use hpsoga::{
    De, Ga, Hpsoga, NoObserver, Optimizer, Parallelism, Problem, Pso, RunOptions, Termination,
};

const EVALUATIONS: u64 = 40_000;

fn engines(c: &mut Criterion) {
    let problems: [(&str, Box<dyn Problem>); 2] = [
        ("sphere30", Box::new(Sphere::new(30).unwrap())),
        ("rastrigin30", Box::new(Rastrigin::new(30).unwrap())),
    ];
    let termination = Termination::new().max_evaluations(EVALUATIONS);
    for (name, problem) in &problems {
        // The objective alone, to subtract from the engines' time per
        // evaluation.
        let point = vec![0.5; 30];
        c.bench_function(&format!("{name}_objective_alone"), |b| {
            b.iter(|| problem.evaluate(black_box(&point)))
        });
        let mut group = c.benchmark_group(*name);
        group.throughput(Throughput::Elements(EVALUATIONS));
        group.sample_size(20);
        for (mode, parallelism) in [
            ("serial", Parallelism::Serial),
            ("parallel", Parallelism::Parallel),
            ("auto", Parallelism::Auto),
        ] {
            let list: [Box<dyn Optimizer>; 4] = [
                Box::new(Pso::new()),
                Box::new(Ga::new()),
                Box::new(Hpsoga::new()),
                Box::new(De::new()),
            ];
            let options = RunOptions::new(termination, 1).parallelism(parallelism);
            for engine in list {
                group.bench_function(BenchmarkId::new(engine.name(), mode), |b| {
                    b.iter(|| {
                        black_box(
                            engine
                                .minimize_with(
                                    black_box(problem.as_ref()),
                                    &options,
                                    &mut NoObserver,
                                )
                                .unwrap(),
                        )
                    })
                });
            }
        }
        group.finish();
    }
}

criterion_group!(benches, engines);
criterion_main!(benches);
