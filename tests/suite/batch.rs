//! Batches of decisions in SIMD lanes give each decision exactly the bits
//! it gets alone, on every instruction set this CPU runs, for evaluations
//! and constraint vectors, whatever the batch size and however many lanes
//! of a batch stop early.

use hpsoga::formation::{
    AircraftParams, Alignment, FormationProblem, PathMeasure, PointMassAircraft, Scenario,
    ScenarioBuilder, Vehicle,
};
use hpsoga::lanes::{Real, Simd};
use hpsoga::{Bounds, Evaluation, EvaluationResult, Problem};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;

use crate::common::{Drifter, GUST};

use crate::common::flights;

fn same(a: &EvaluationResult, b: &EvaluationResult) -> bool {
    match (a, b) {
        (Ok(a), Ok(b)) => {
            a.objective.to_bits() == b.objective.to_bits()
                && a.violation.to_bits() == b.violation.to_bits()
        }
        (Err(a), Err(b)) => a == b,
        _ => false,
    }
}

fn same_bits(a: &[f64], b: &[f64]) -> bool {
    a.len() == b.len() && a.iter().zip(b).all(|(x, y)| x.to_bits() == y.to_bits())
}

/// Checks every row of `points` in batches on every level against the
/// one-point methods.
fn check_batches<P: Problem>(problem: &P, points: &[f64]) -> Result<(), TestCaseError> {
    let dim = problem.dimension();
    let rows = points.len() / dim;
    let width = problem.constraint_counts().total();
    let mut out = vec![Ok(Evaluation::WORST); rows];
    problem.evaluate_batch(points, &mut out);
    let mut g = vec![0.0; rows * width];
    let mut out_g = vec![Ok(Evaluation::WORST); rows];
    problem.evaluate_batch_with_constraints(points, &mut g, &mut out_g);
    for (i, x) in points.chunks(dim).enumerate() {
        let alone = problem.evaluate(x);
        prop_assert!(
            same(&out[i], &alone),
            "row {i}: {:?} in a batch, {:?} alone",
            out[i],
            alone
        );
        let mut g1 = vec![0.0; width];
        let alone = problem.evaluate_with_constraints(x, &mut g1, &mut []);
        prop_assert!(same(&out_g[i], &alone), "row {i} with constraints");
        if alone.is_ok() {
            prop_assert!(
                same_bits(&g[i * width..(i + 1) * width], &g1),
                "row {i}'s constraints"
            );
        }
    }
    Ok(())
}

fn problems() -> Vec<FormationProblem<PointMassAircraft, 6, 3>> {
    let mut all = Vec::new();
    let a = PointMassAircraft::default();
    let sc = Scenario::duan2013();
    // The reference scenario's five aircraft on `builder`'s settings.
    let on_level = |builder: ScenarioBuilder<PointMassAircraft, 6, 3>,
                    aircraft: PointMassAircraft,
                    simd: Simd| {
        let mut b = builder.centre(2);
        for i in 0..5 {
            b = b.vehicle(aircraft, sc.initial_states()[i], sc.slots()[i]);
        }
        FormationProblem::new(b.build().unwrap())
            .unwrap()
            .with_simd(simd)
            .unwrap()
    };
    for simd in Simd::available() {
        all.push(
            FormationProblem::new(Scenario::duan2013())
                .unwrap()
                .with_simd(simd)
                .unwrap(),
        );
        all.push(
            FormationProblem::new(Scenario::duan2013())
                .unwrap()
                .with_path_measure(PathMeasure::Integral)
                .with_simd(simd)
                .unwrap(),
        );
        all.push(on_level(
            Scenario::builder().alignment(Alignment::fly_on()),
            a,
            simd,
        ));
        // The tightest distances the formation admits, which the flights
        // break: every pair's closest and farthest approach, whenever it
        // comes, weighs in the violation.
        let slots = sc.slots();
        let spacing = |f: fn(f64, f64) -> f64, from: f64| {
            let mut d = from;
            for i in 0..5 {
                for j in i + 1..5 {
                    d = f(d, (slots[i] - slots[j]).norm());
                }
            }
            d
        };
        // And an envelope they leave: a speed within 1 cm/s of the
        // initial 200 m/s.
        assert!((0..5).all(|i| sc.initial_states()[i][0] == 200.0));
        let strict = PointMassAircraft::new(AircraftParams {
            speed: (199.99, 200.01),
            ..AircraftParams::default()
        })
        .unwrap();
        all.push(on_level(
            Scenario::builder()
                .safety_distance(spacing(f64::min, f64::INFINITY))
                .communication_distance(spacing(f64::max, 0.0)),
            strict,
            simd,
        ));
    }
    all
}

/// The centre of a box.
fn midpoint(b: &Bounds) -> Vec<f64> {
    b.lower()
        .iter()
        .zip(b.upper())
        .map(|(l, h)| 0.5 * (l + h))
        .collect()
}

fn in_bounds(u: f64, lo: f64, hi: f64) -> f64 {
    lo + u * (hi - lo)
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(24))]

    /// Random decisions: most loop an aircraft into a singularity at some
    /// point, so lanes stop at different times; some fly to the end.
    #[test]
    fn batches_agree_with_single_evaluations_to_the_bit(
        rows in 1usize..20,
        seed in prop::collection::vec(0.0f64..1.0, 151 * 20),
        gentle in any::<bool>(),
    ) {
        for problem in problems() {
            let b = problem.bounds();
            let mut points = Vec::new();
            for r in 0..rows {
                for (j, (&lo, &hi)) in b.lower().iter().zip(b.upper()).enumerate() {
                    let u = seed[r * 151 + j];
                    // Half the cases keep controls near level flight, so
                    // that lanes fly far and some to the end.
                    let u = if gentle && j < 150 {
                        match j % 3 {
                            0 => 0.1 + 0.05 * u,
                            1 => 0.33 + 0.02 * u,
                            _ => 0.5 + 0.1 * (u - 0.5),
                        }
                    } else {
                        u
                    };
                    points.push(in_bounds(u, lo, hi));
                }
            }
            check_batches(&problem, &points)?;
        }
    }
}

/// Checks every row of `points`, given to the neighbour method with
/// `base`, against the one-point method.
fn check_neighbours<P: Problem>(
    problem: &P,
    base: &[f64],
    points: &[f64],
) -> Result<(), TestCaseError> {
    let dim = problem.dimension();
    let rows = points.len() / dim;
    let width = problem.constraint_counts().total();
    let mut g = vec![0.0; rows * width];
    let mut out = vec![Ok(Evaluation::WORST); rows];
    problem.evaluate_neighbours_with_constraints(base, points, &mut g, &mut out);
    for (i, x) in points.chunks(dim).enumerate() {
        let mut alone_g = vec![0.0; width];
        let alone = problem.evaluate_with_constraints(x, &mut alone_g, &mut []);
        prop_assert!(
            same(&out[i], &alone),
            "row {i}: {:?} as a neighbour, {:?} alone",
            out[i],
            alone
        );
        if alone.is_ok() {
            prop_assert!(
                same_bits(&g[i * width..(i + 1) * width], &alone_g),
                "row {i}'s constraints as a neighbour"
            );
        }
    }
    Ok(())
}

/// A decision from `seed` (a value in [0, 1) per coordinate): most such
/// decisions loop an aircraft into a singularity before the end.
fn anywhere(b: &Bounds, seed: &[f64]) -> Vec<f64> {
    (0..b.dimension())
        .map(|j| in_bounds(seed[j], b.lower()[j], b.upper()[j]))
        .collect()
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(16))]

    /// Neighbours of a decision, each moving one coordinate (a control of
    /// any aircraft and interval, or the interval length), two, or none,
    /// and some out of bounds, get the bits each gets alone: those that
    /// fly only their own aircraft from their own interval on, and those
    /// that fly in full. A base that stops early, or out of bounds, still
    /// gives every row its own result.
    #[test]
    fn neighbours_agree_with_single_evaluations_to_the_bit(
        seed in prop::collection::vec(0.0f64..1.0, 151),
        flight in any::<u64>(),
        moves in prop::collection::vec((0usize..151, 0.0f64..1.0, 0usize..8), 1..40),
        wild in any::<bool>(),
        bad_base in any::<bool>(),
    ) {
        for problem in problems() {
            let b = problem.bounds();
            // A base that flies to the end, or one that may stop early.
            let mut base = if wild {
                anywhere(b, &seed)
            } else {
                flights::full_flights(&problem, 1, flight)
            };
            let mut points = Vec::new();
            for &(j, u, kind) in &moves {
                let mut x = base.clone();
                match kind {
                    // Two coordinates.
                    0 => {
                        x[j] = in_bounds(u, b.lower()[j], b.upper()[j]);
                        let i = (j + 40) % 151;
                        x[i] = in_bounds(1.0 - u, b.lower()[i], b.upper()[i]);
                    }
                    // None.
                    1 => {}
                    // Out of bounds.
                    2 => x[j] = b.upper()[j] + 1.0,
                    // The interval length.
                    3 => x[150] = in_bounds(u, b.lower()[150], b.upper()[150]),
                    // A small step, as a finite difference takes.
                    4 | 5 => x[j] += 1e-7 * (b.upper()[j] - b.lower()[j]) * if u < 0.5 { -1.0 } else { 1.0 },
                    _ => x[j] = in_bounds(u, b.lower()[j], b.upper()[j]),
                }
                if x[j] < b.lower()[j] || x[j] > b.upper()[j] && kind != 2 {
                    x[j] = base[j];
                }
                points.extend_from_slice(&x);
            }
            if bad_base {
                base[3] = f64::NAN;
            }
            check_neighbours(&problem, &base, &points)?;
        }
    }
}

/// Every finite-difference neighbour of a decision that flies to the end,
/// as a local solver asks for them, gets its bits alone, on every level.
#[test]
fn a_whole_gradient_of_neighbours_gets_the_bits_of_each_alone() {
    for problem in problems() {
        let b = problem.bounds();
        let base = flights::full_flights(&problem, 1, 7);
        let mut points = Vec::new();
        for j in 0..151 {
            let mut x = base.clone();
            x[j] += 1e-6 * (b.upper()[j] - b.lower()[j]);
            points.extend_from_slice(&x);
        }
        check_neighbours(&problem, &base, &points).unwrap();
    }
}

/// Neighbours of a vehicle of one's own, with time-dependent dynamics,
/// resume on the right clock.
#[test]
fn time_dependent_neighbours_get_the_bits_of_each_alone() {
    for simd in Simd::available() {
        let problem = FormationProblem::new(drifters())
            .unwrap()
            .with_simd(simd)
            .unwrap();
        let b = problem.bounds();
        let base: Vec<f64> = (0..problem.dimension())
            .map(|j| in_bounds(((j * 5) % 11) as f64 / 10.0, b.lower()[j], b.upper()[j]))
            .collect();
        let mut points = Vec::new();
        for j in 0..problem.dimension() {
            let mut x = base.clone();
            x[j] = in_bounds(((j * 3) % 7) as f64 / 6.0, b.lower()[j], b.upper()[j]);
            points.extend_from_slice(&x);
        }
        check_neighbours(&problem, &base, &points).unwrap();
    }
}

#[test]
fn a_decision_out_of_bounds_fails_in_a_batch_as_alone() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let b = problem.bounds();
    let mid = midpoint(b);
    let mut bad = mid.clone();
    bad[7] = b.upper()[7] + 1.0;
    let points: Vec<f64> = [mid.clone(), bad, mid].concat();
    check_batches(&problem, &points).unwrap();
    let mut g = vec![0.0; 3 * problem.constraint_counts().total()];
    let mut out = vec![Ok(Evaluation::WORST); 3];
    problem.evaluate_batch_with_constraints(&points, &mut g, &mut out);
    assert!(out[0].is_ok() && out[1].is_err() && out[2].is_ok());
}

#[test]
fn every_level_this_cpu_has_can_be_chosen_and_others_are_refused() {
    for simd in [Simd::Portable, Simd::Avx2, Simd::Avx512] {
        let p = FormationProblem::new(Scenario::duan2013())
            .unwrap()
            .with_simd(simd);
        assert_eq!(p.is_ok(), simd.is_available(), "{simd}");
    }
    assert_eq!(
        FormationProblem::new(Scenario::duan2013()).unwrap().simd(),
        Simd::detected()
    );
}

/// A vehicle of one's own with the trait's defaults (integrable while
/// finite, one envelope limit) takes the batch path too.
#[derive(Debug, Clone, Copy)]
struct Glider;

impl Vehicle<4, 2> for Glider {
    type Control<T: Real> = SVector<T, 2>;
    fn control_bounds(&self) -> ([f64; 2], [f64; 2]) {
        ([-1.0, -1.0], [1.0, 1.0])
    }
    fn prepare<T: Real>(&self, u: &SVector<T, 2>) -> SVector<T, 2> {
        *u
    }
    #[inline]
    fn derivative<T: Real>(&self, _t: T, s: &SVector<T, 4>, u: &SVector<T, 2>) -> SVector<T, 4> {
        // Position (x, y), speed v and heading psi; the controls turn and
        // accelerate; speed divides, so a glider stopped is singular.
        let (sin, cos) = s[3].sin_cos();
        SVector::from([s[2] * cos, s[2] * sin, u[0] * 2.0, u[1] / s[2] * 30.0])
    }
    #[inline]
    fn envelope_violation<T: Real>(&self, s: &SVector<T, 4>) -> T {
        (s[2] - 30.0).max(T::splat(0.0)) / 30.0
    }
    #[inline]
    fn position<T: Real>(&self, s: &SVector<T, 4>) -> Vector3<T> {
        Vector3::new(s[0], s[1], T::splat(0.0))
    }
    fn velocity(&self, s: &SVector<f64, 4>, _u: &SVector<f64, 2>) -> Vector3<f64> {
        Vector3::new(s[2] * s[3].cos(), s[2] * s[3].sin(), 0.0)
    }
}

#[test]
fn a_vehicle_of_ones_own_batches_to_the_bit() {
    let start = |x: f64| SVector::from([x, 0.0, 10.0, 0.0]);
    let scenario = Scenario::builder()
        .vehicle(Glider, start(0.0), Vector3::zeros())
        .vehicle(Glider, start(30.0), Vector3::new(0.0, 30.0, 0.0))
        .vehicle(Glider, start(60.0), Vector3::new(30.0, 0.0, 0.0))
        .safety_distance(5.0)
        .communication_distance(200.0)
        .intervals(3)
        .substeps(8)
        .interval_length(0.5, 5.0)
        .solution_tolerance(1.0)
        .build()
        .unwrap();
    for simd in Simd::available() {
        let problem = FormationProblem::new(scenario.clone())
            .unwrap()
            .with_simd(simd)
            .unwrap();
        let b = problem.bounds();
        let mut points = Vec::new();
        for r in 0..11 {
            for (j, (&lo, &hi)) in b.lower().iter().zip(b.upper()).enumerate() {
                let u = ((r * 31 + j * 17) % 23) as f64 / 22.0;
                points.push(in_bounds(u, lo, hi));
            }
        }
        check_batches(&problem, &points).unwrap();
    }
}

/// A vehicle with a large state: its buffers go on the heap, so a thread
/// with a small stack evaluates it (with them on the stack, sized for 64
/// vehicles, this one would need about 640 KB).
#[derive(Debug, Clone, Copy)]
struct Heavy;

const HEAVY: usize = 400;

impl Vehicle<HEAVY, 3> for Heavy {
    type Control<T: Real> = SVector<T, 3>;
    fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
        ([-1.0; 3], [1.0; 3])
    }
    fn prepare<T: Real>(&self, u: &SVector<T, 3>) -> SVector<T, 3> {
        *u
    }
    fn derivative<T: Real>(
        &self,
        _t: T,
        s: &SVector<T, HEAVY>,
        u: &SVector<T, 3>,
    ) -> SVector<T, HEAVY> {
        // Moves at the commanded velocity; the other states decay.
        let mut d = -*s;
        d[0] = u[0];
        d[1] = u[1];
        d[2] = u[2];
        d
    }
    fn envelope_violation<T: Real>(&self, _s: &SVector<T, HEAVY>) -> T {
        T::splat(0.0)
    }
    fn position<T: Real>(&self, s: &SVector<T, HEAVY>) -> Vector3<T> {
        Vector3::new(s[0], s[1], s[2])
    }
    fn velocity(&self, _s: &SVector<f64, HEAVY>, u: &SVector<f64, 3>) -> Vector3<f64> {
        *u
    }
}

#[test]
fn a_large_state_does_not_grow_a_threads_stack() {
    let start = |x: f64| {
        let mut s = SVector::<f64, HEAVY>::from_element(1.0);
        s[0] = x;
        s[1] = 0.0;
        s[2] = 0.0;
        s
    };
    let scenario = Scenario::builder()
        .vehicle(Heavy, start(0.0), Vector3::zeros())
        .vehicle(Heavy, start(10.0), Vector3::new(10.0, 0.0, 0.0))
        .safety_distance(1.0)
        .communication_distance(100.0)
        .intervals(2)
        .substeps(2)
        .interval_length(0.5, 2.0)
        .solution_tolerance(0.5)
        .build()
        .unwrap();
    let problem = FormationProblem::new(scenario).unwrap();
    let x = midpoint(problem.bounds());
    let alone = problem.evaluate(&x).unwrap();
    // Zero velocity for 2 intervals: the two stay 10 m apart, on their slots.
    assert_eq!(alone.violation, 0.0);
    let on_small_stack = std::thread::Builder::new()
        .stack_size(256 * 1024)
        .spawn(move || {
            let mut out = vec![Ok(Evaluation::WORST); 3];
            problem.evaluate_batch(&[x.clone(), x.clone(), x.clone()].concat(), &mut out);
            (problem.evaluate(&x).unwrap(), out)
        })
        .unwrap()
        .join()
        .unwrap();
    assert_eq!(on_small_stack.0, alone);
    assert!(on_small_stack.1.iter().all(|r| r.as_ref() == Ok(&alone)));
}

fn drifters() -> Scenario<Drifter, 3, 3> {
    Scenario::builder()
        .vehicle(Drifter, SVector::from([0.0, 0.0, 100.0]), Vector3::zeros())
        .vehicle(
            Drifter,
            SVector::from([0.0, 30.0, 100.0]),
            Vector3::new(0.0, 30.0, 0.0),
        )
        .safety_distance(5.0)
        .communication_distance(200.0)
        .intervals(4)
        .substeps(3)
        .interval_length(0.5, 5.0)
        .solution_tolerance(1.0)
        .build()
        .unwrap()
}

/// The wind's displacement is `GUST T^2 / 2`, which RK4 integrates
/// exactly (a quadrature of a linear function of time): the trajectory's
/// last node is where the analytic solution puts it, so the simulation
/// hands each stage its own time.
#[test]
fn the_dynamics_see_the_time_of_each_stage() {
    let problem = FormationProblem::new(drifters()).unwrap();
    let dt = 2.5;
    let controls = [1.0, -0.5, 0.25];
    let mut x: Vec<f64> = controls.iter().copied().cycle().take(2 * 4 * 3).collect();
    x.push(dt);
    let traj = problem.simulate(&x).unwrap();
    let t_end = 4.0 * dt;
    let end = traj.state(traj.len() - 1, 0).unwrap();
    let expected = [
        controls[0] * t_end + GUST * t_end * t_end / 2.0,
        controls[1] * t_end,
        100.0 + controls[2] * t_end,
    ];
    for k in 0..3 {
        assert!(
            (end[k] - expected[k]).abs() < 1e-12 * (1.0 + expected[k].abs()),
            "{k}: {end:?}"
        );
    }
}

/// Lanes with different interval lengths fly on different clocks, each
/// getting the bits of its decision alone.
#[test]
fn time_dependent_dynamics_batch_to_the_bit() {
    for simd in Simd::available() {
        let problem = FormationProblem::new(drifters())
            .unwrap()
            .with_simd(simd)
            .unwrap();
        let b = problem.bounds();
        let mut points = Vec::new();
        for r in 0..13 {
            for (j, (&lo, &hi)) in b.lower().iter().zip(b.upper()).enumerate() {
                points.push(in_bounds(((r * 7 + j * 5) % 11) as f64 / 10.0, lo, hi));
            }
        }
        check_batches(&problem, &points).unwrap();
    }
}
