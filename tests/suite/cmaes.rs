//! CMA-ES: its settings refused by name, the learned metric on a rotated
//! ill-conditioned valley, an optimum on the box's corner, what the
//! restarts buy on a multimodal function, and why they are IPOP's.

use hpsoga::testfns::{Benchmark, Ellipsoid, ModifiedSchwefel, Rastrigin, ShiftedRotated};
use hpsoga::{Bounds, Cmaes, Error, Optimizer, Problem, Restarts, Termination};

#[test]
fn bad_settings_are_refused_by_name() {
    let f = Ellipsoid::new(3).unwrap();
    let budget = Termination::new().max_evaluations(500);
    let cases = [
        (Cmaes::new(3).population(3), "population"),
        (
            Cmaes {
                initial_step: 0.0,
                ..Cmaes::new(3)
            },
            "initial_step",
        ),
        (
            Cmaes {
                initial_step: 1.5,
                ..Cmaes::new(3)
            },
            "initial_step",
        ),
        (
            Cmaes {
                max_doublings: 21,
                ..Cmaes::new(3)
            },
            "max_doublings",
        ),
        (
            Cmaes {
                tol_fun: f64::NAN,
                ..Cmaes::new(3)
            },
            "tol_fun",
        ),
        (
            Cmaes {
                tol_x: -1.0,
                ..Cmaes::new(3)
            },
            "tol_x",
        ),
    ];
    for (engine, name) in cases {
        match engine.minimize(&f, &budget, 1) {
            Err(Error::InvalidSetting { name: n, .. }) => assert_eq!(n, name),
            other => panic!("{name}: {other:?}"),
        }
    }
}

/// A rotated ellipsoid of condition 10^6 costs CMA-ES a few thousand
/// evaluations at n = 10 once the covariance has learned the valley
/// (Hansen and Ostermeier 2001 report about 10^4 to 10^-10 at n = 10 from
/// sigma_0 = 1); a method without a learned metric needs orders of
/// magnitude more. One search, no restart, within 20,000 evaluations.
#[test]
fn the_covariance_learns_a_rotated_ill_conditioned_valley() {
    for seed in 0..3 {
        let f = ShiftedRotated::new(Ellipsoid::new(10).unwrap(), seed).unwrap();
        let engine = Cmaes::new(10).restarts(Restarts::Never);
        let r = engine
            .minimize(&f, &Termination::new().max_evaluations(20_000), seed)
            .unwrap();
        assert!(r.best.objective < 1e-8, "seed {seed}: {}", r.best.objective);
    }
}

/// `sum (x_i - 2)^2` on [-1, 1]^5: the optimum is the corner x = 1, f = 5,
/// reached through the repair of samples outside the box.
#[test]
fn an_optimum_on_the_corner_is_reached_through_the_repair() {
    let corner = crate::common::Corner {
        bounds: Bounds::uniform(5, -1.0, 1.0).unwrap(),
        target: 2.0,
    };
    for seed in 0..3 {
        let r = Cmaes::new(5)
            .minimize(&corner, &Termination::new().max_evaluations(5_000), seed)
            .unwrap();
        assert!(
            r.best.objective - 5.0 < 1e-10,
            "seed {seed}: {}",
            r.best.objective
        );
        assert!(corner.bounds().contains(&r.best_point));
    }
}

/// One search of the default population ends in a local minimum of the
/// rotated Rastrigin; the restarts' larger populations smooth it out
/// (Auger and Hansen 2005), so BIPOP's median over five seeds is lower.
#[test]
fn restarts_beat_a_single_search_on_a_multimodal_function() {
    let median = |restarts: Restarts| {
        let mut errors: Vec<f64> = (0..5)
            .map(|seed| {
                let f = ShiftedRotated::new(Rastrigin::new(10).unwrap(), 7).unwrap();
                let r = Cmaes::new(10)
                    .restarts(restarts)
                    .minimize(&f, &Termination::new().max_evaluations(100_000), seed)
                    .unwrap();
                r.best.objective - f.minimum()
            })
            .collect();
        errors.sort_by(f64::total_cmp);
        errors[2]
    };
    let (single, bipop, ipop) = (
        median(Restarts::Never),
        median(Restarts::Bipop),
        median(Restarts::Ipop),
    );
    assert!(bipop < single && ipop < single, "{single} {bipop} {ipop}");
    assert!(bipop < 3.0, "{bipop}");
}

/// IPOP (the default) against BIPOP where the minimiser is not at the
/// box's centre: on the moved 30-D modified Schwefel function, runs of
/// 200,000 evaluations reach the best basin (an error below 1) in most
/// seeds with IPOP, and in fewer with BIPOP, whose small-population
/// restarts take half of the budget (another shift, 30 seeds: 20
/// against 7; `docs/measurements/benchmarks.md`, the shift check).
#[test]
fn ipop_finds_a_moved_minimiser_more_often_than_bipop() {
    let d = 30;
    let golden = 0.618_033_988_749_895;
    // Each coordinate moved by s_j in [-150, 215], where its range still
    // holds the same basins as unmoved.
    let to = (1..=d)
        .map(|j| -150.0 + 365.0 * (j as f64 * golden).fract())
        .collect();
    let f = ShiftedRotated::moved_to(ModifiedSchwefel::new(d).unwrap(), to).unwrap();
    let solved = |restarts: Restarts| {
        (0..6)
            .filter(|&seed| {
                let r = Cmaes::new(d)
                    .restarts(restarts)
                    .minimize(&f, &Termination::new().max_evaluations(200_000), seed)
                    .unwrap();
                r.best.objective < 1.0
            })
            .count()
    };
    let (ipop, bipop) = (solved(Restarts::Ipop), solved(Restarts::Bipop));
    assert!(ipop >= 3 && ipop > bipop, "IPOP {ipop}, BIPOP {bipop} of 6");
}
