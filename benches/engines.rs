//! Time per evaluation of each engine on 30-dimensional sphere and
//! Rastrigin functions: the engine's own overhead plus a cheap objective.
//! Criterion reports it as throughput (evaluations per second), serial and
//! parallel; subtract the objective's own time (benched alone) to get the
//! engine's overhead per evaluation.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, Throughput, criterion_group, criterion_main};
use hpsoga::testfns::{Rastrigin, Sphere};
use hpsoga::{
    Cmaes, De, Ga, Hpsoga, Lshade, NoObserver, Optimizer, Parallelism, Problem, Pso, Restarts,
    RunOptions, Termination,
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
            let list: [Box<dyn Optimizer>; 7] = [
                Box::new(Pso::new()),
                Box::new(Ga::new()),
                Box::new(Hpsoga::new()),
                Box::new(De::new()),
                Box::new(Lshade::new(30)),
                Box::new(Lshade::jso(30)),
                Box::new(Cmaes::new(30)),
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

/// CMA-ES's cost per sample as the dimension grows: drawing a sample is
/// O(n^2), the update O(mu n^2) per generation and the eigendecomposition
/// O(n^3) every O(n) generations, so per evaluation it grows about as n^2.
/// Both restart schemes, side by side: their populations differ once the
/// first search has converged.
fn cmaes_by_dimension(c: &mut Criterion) {
    let mut group = c.benchmark_group("cmaes_sphere");
    group.sample_size(10);
    for n in [10usize, 30, 100] {
        let problem = Sphere::new(n).unwrap();
        let evaluations = 20_000;
        group.throughput(Throughput::Elements(evaluations));
        let options = RunOptions::new(Termination::new().max_evaluations(evaluations), 1)
            .parallelism(Parallelism::Serial);
        for (name, restarts) in [("IPOP", Restarts::Ipop), ("BIPOP", Restarts::Bipop)] {
            let engine = Cmaes::new(n).restarts(restarts);
            group.bench_function(BenchmarkId::new(name, n), |b| {
                b.iter(|| {
                    black_box(
                        engine
                            .minimize_with(black_box(&problem), &options, &mut NoObserver)
                            .unwrap(),
                    )
                })
            });
        }
    }
    group.finish();
}

criterion_group!(benches, engines, cmaes_by_dimension);
criterion_main!(benches);
