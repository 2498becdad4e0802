//! The cost of ranking a front: non-dominated sorting of 10,000 points
//! (two and three objectives) beside Deb's O(M N^2) fast non-dominated
//! sort on the same points, the crowding distance, the hypervolume,
//! NSGA-II's generations on ZDT1 under each truncation, and a DTLZ2 run
//! with its archive bounded or not.

use std::hint::black_box;

use criterion::{BenchmarkId, Criterion, criterion_group, criterion_main};
use hpsoga::multi::{
    FrontOptions, FrontRun, Hypervolume, MultiProblem, Nsga2, Truncation, crowding_distances,
    dominates, nondominated_ranks,
};
use hpsoga::testfns::Zdt;
use hpsoga::{NoObserver, Parallelism, SearchRng, Termination};
use rand::{RngExt, SeedableRng};

/// Deb, Pratap, Agarwal and Meyarivan's fast non-dominated sort (2002):
/// domination counts and dominated sets, then fronts peeled one by one.
fn deb_fast_sort(f: &[f64], m: usize, ranks: &mut [usize]) -> usize {
    let n = ranks.len();
    let row = |i: usize| &f[i * m..(i + 1) * m];
    let mut count = vec![0usize; n];
    let mut dominated: Vec<Vec<usize>> = vec![Vec::new(); n];
    for p in 0..n {
        for q in p + 1..n {
            if dominates(row(p), row(q)) {
                dominated[p].push(q);
                count[q] += 1;
            } else if dominates(row(q), row(p)) {
                dominated[q].push(p);
                count[p] += 1;
            }
        }
    }
    let mut front: Vec<usize> = (0..n).filter(|&i| count[i] == 0).collect();
    let mut k = 0;
    while !front.is_empty() {
        let mut next = Vec::new();
        for &p in &front {
            ranks[p] = k;
            for &q in &dominated[p] {
                count[q] -= 1;
                if count[q] == 0 {
                    next.push(q);
                }
            }
        }
        front = next;
        k += 1;
    }
    k
}

/// `n` points spread around a few fronts: the shape of a population.
fn points(n: usize, m: usize) -> Vec<f64> {
    let mut rng = SearchRng::seed_from_u64(1);
    (0..n * m).map(|_| rng.random::<f64>()).collect()
}

fn sorting(c: &mut Criterion) {
    let mut group = c.benchmark_group("nondominated_sort_10000");
    group.sample_size(20);
    for m in [2, 3] {
        let f = points(10_000, m);
        let violations = vec![0.0; 10_000];
        let mut ranks = vec![0; 10_000];
        let mut check = vec![0; 10_000];
        // Both give the same ranks.
        nondominated_ranks(&f, m, &violations, &mut ranks);
        deb_fast_sort(&f, m, &mut check);
        assert_eq!(ranks, check);
        group.bench_function(BenchmarkId::new("hpsoga", m), |b| {
            b.iter(|| nondominated_ranks(black_box(&f), m, &violations, &mut ranks))
        });
        group.bench_function(BenchmarkId::new("deb_fast_sort", m), |b| {
            b.iter(|| deb_fast_sort(black_box(&f), m, &mut check))
        });
    }
    group.finish();

    let f = points(10_000, 2);
    let members: Vec<usize> = (0..10_000).collect();
    let mut d = vec![0.0; 10_000];
    c.bench_function("crowding_10000_2", |b| {
        b.iter(|| crowding_distances(black_box(&f), 2, &members, &mut d))
    });
    for (m, n) in [(2usize, 10_000usize), (3, 1_000)] {
        let hv = Hypervolume::new(vec![1.1; m]).unwrap();
        let f = points(n, m);
        c.bench_function(&format!("hypervolume_{n}_{m}"), |b| {
            b.iter(|| hv.compute(black_box(&f)).unwrap())
        });
    }
}

fn generation(c: &mut Criterion) {
    let zdt1 = Zdt::new(1).unwrap();
    let mut group = c.benchmark_group("nsga2_zdt1");
    group.sample_size(20);
    for truncation in [
        Truncation::Crowding,
        Truncation::Pruning,
        Truncation::Neighbours,
    ] {
        let name = format!("100_generations_of_100_{truncation:?}");
        group.bench_function(&name, |b| {
            b.iter(|| {
                let options = FrontOptions::new(Termination::new().max_iterations(100), 1)
                    .parallelism(Parallelism::Serial);
                let engine = Nsga2::new().truncation(truncation);
                let mut run = FrontRun::new(engine, zdt1.bounds(), 2, options).unwrap();
                run.run(&zdt1, &mut NoObserver).unwrap()
            })
        });
    }
    group.finish();

    // DTLZ2, three objectives, 40,000 evaluations: the archive of every
    // non-dominated point against one held to 200.
    let dtlz2 = hpsoga::testfns::Dtlz::new(2, 3).unwrap();
    let mut group = c.benchmark_group("nsga2_dtlz2_40000");
    group.sample_size(10);
    for capacity in [None, Some(200)] {
        let name = format!(
            "archive_{}",
            capacity.map_or("unbounded".to_string(), |c| c.to_string())
        );
        group.bench_function(&name, |b| {
            b.iter(|| {
                let mut options = FrontOptions::new(Termination::new().max_evaluations(40_000), 1)
                    .parallelism(Parallelism::Serial);
                options.archive_capacity = capacity;
                let mut run = FrontRun::new(Nsga2::new(), dtlz2.bounds(), 3, options).unwrap();
                run.run(&dtlz2, &mut NoObserver).unwrap()
            })
        });
    }
    group.finish();
}

criterion_group!(benches, sorting, generation);
criterion_main!(benches);
