//! The formation problem's exact derivatives against central differences:
//! every entry of the gradient and of the Jacobian, inside its pattern and
//! outside it, on random decisions inside the flight envelope.

use hpsoga::Problem;
use hpsoga::formation::{
    Alignment, FormationProblem, MinimumEffort, MinimumEnergy, PointMassAircraft, Scenario,
    TimeAndEffort, Vehicle,
};
use hpsoga::lanes::Real;
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;
use proptest::test_runner::{Config, RngSeed};

use crate::common::{Drifter, assert_exact};

/// A decision near level flight: each control near its trim (thrust
/// equal to drag at 200 m/s, load factor 1, wings level) by a wobble per
/// coordinate, intervals of 8 to 12 s by `f`; inside the box, flown to
/// the end.
fn decision(problem: &dyn Problem, f: f64, wobble: &[f64]) -> Vec<f64> {
    let drag = PointMassAircraft::default().level_flight_drag(200.0);
    let b = problem.bounds();
    let n = b.dimension();
    let mut w = wobble.iter().cycle();
    let mut x: Vec<f64> = (0..n - 1)
        .map(|j| {
            let w = *w.next().unwrap();
            match j % 3 {
                0 => drag * (1.0 + 0.3 * w),
                1 => 1.0 + 0.15 * w,
                _ => 0.4 * w,
            }
        })
        .collect();
    x.push(8.0 + 4.0 * f);
    for (j, v) in x.iter_mut().enumerate() {
        *v = v.clamp(b.lower()[j], b.upper()[j]);
    }
    x
}

/// 150 wobbles in [-1, 1] from `seed` (a fixed sequence: Weyl's
/// equidistributed one).
fn wobble(seed: u64) -> Vec<f64> {
    (1..=150u64)
        .map(|i| ((i * (seed + 1)) as f64 * 0.618_033_988_749_895).fract() * 2.0 - 1.0)
        .collect()
}

proptest! {
    #![proptest_config(Config { cases: 6, rng_seed: RngSeed::Fixed(2013), ..Config::default() })]

    /// The reference scenario's derivatives, on decisions around the
    /// middle of the box, to 1e-6 relative at every entry.
    #[test]
    fn the_reference_scenarios_derivatives_match_central_differences(
        f in 0.0f64..1.0,
        wobble in proptest::collection::vec(-1.0f64..1.0, 150),
    ) {
        let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
        let x = decision(&problem, f, &wobble);
        assert_exact(&problem, &x);
    }
}

#[test]
fn the_pattern_has_the_structure_of_the_flight() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let p = problem.derivative_pattern().unwrap();
    let layout = problem.constraint_layout();
    assert_eq!((p.rows(), p.columns()), (layout.len(), 151));
    // The terminal row sees every coordinate; a pair's row in interval k
    // sees the two vehicles' 3 (k + 1) controls and the interval length;
    // a vehicle's envelope row, its own 3 (k + 1) and the interval length.
    assert_eq!(p.row(layout.terminal()).len(), 151);
    assert_eq!(p.row(layout.safety(0, 0)).len(), 2 * 3 + 1);
    assert_eq!(p.row(layout.communication(3, 9)).len(), 2 * 30 + 1);
    assert_eq!(p.row(layout.envelope(4, 2, 0)).len(), 3 * 3 + 1);
    // Summed over rows: 151 for the terminal row; for each of 10 pairs
    // and its 2 rows, 6 (k + 1) + 1 over k = 0..9; for each of 5 vehicles
    // and its 3 limits, 3 (k + 1) + 1.
    assert_eq!(p.len(), 151 + 20 * (6 * 55 + 10) + 15 * (3 * 55 + 10));
}

#[test]
fn effort_objectives_have_exact_gradients_and_others_offer_none() {
    let scenario = Scenario::duan2013();
    let effort = FormationProblem::new(scenario.clone())
        .unwrap()
        .with_objective(MinimumEffort)
        .unwrap();
    let mixed = FormationProblem::new(scenario.clone())
        .unwrap()
        .with_objective(TimeAndEffort::new(1.0, 0.5).unwrap())
        .unwrap();
    for p in [&effort, &mixed] {
        let x = decision(p, 0.5, &wobble(1));
        assert_exact(p, &x);
    }
    // An objective that is not a sum of time and effort, and an alignment
    // measured on the terminal velocity: forward differences, honestly.
    let energy = FormationProblem::new(scenario.clone())
        .unwrap()
        .with_objective(MinimumEnergy)
        .unwrap();
    assert!(energy.derivative_pattern().is_none());
    let aligned = FormationProblem::new(aligned_reference()).unwrap();
    assert!(aligned.derivative_pattern().is_none());
    let x = decision(&aligned, 0.5, &[0.0]);
    let e = aligned
        .derivatives(&x, &mut vec![0.0; 151], &mut [])
        .unwrap_err();
    assert!(e.reason().contains("no derivatives"), "{}", e.reason());
}

/// The same decision gives the same derivatives, bit for bit.
#[test]
fn derivatives_are_the_same_bits_every_time() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let x = decision(&problem, 0.45, &wobble(2));
    let n = problem.derivative_pattern().unwrap().len();
    let run = || {
        let (mut g, mut j) = (vec![0.0; 151], vec![0.0; n]);
        problem.derivatives(&x, &mut g, &mut j).unwrap();
        (g, j)
    };
    let (a, b) = (run(), run());
    assert!(
        a.0.iter()
            .zip(&b.0)
            .all(|(p, q)| p.to_bits() == q.to_bits())
    );
    assert!(
        a.1.iter()
            .zip(&b.1)
            .all(|(p, q)| p.to_bits() == q.to_bits())
    );
}

/// The reference scenario's fleet, asked to end flying on in formation.
fn aligned_reference() -> Scenario<PointMassAircraft, 6, 3> {
    let reference = Scenario::duan2013();
    let mut b = Scenario::builder().alignment(Alignment::fly_on()).centre(2);
    for i in 0..5 {
        b = b.vehicle(
            PointMassAircraft::default(),
            reference.initial_states()[i],
            reference.slots()[i],
        );
    }
    b.build().unwrap()
}

/// A decision at fractions of the box in (0.2, 0.8), from Weyl's sequence.
fn inside(problem: &dyn Problem, seed: u64) -> Vec<f64> {
    let b = problem.bounds();
    let w = wobble(seed);
    (0..b.dimension())
        .map(|j| {
            let u = 0.5 + 0.3 * w[j % w.len()];
            b.lower()[j] + u * (b.upper()[j] - b.lower()[j])
        })
        .collect()
}

/// Three vehicles of `vehicle`, starting on a line 30 apart, for a V.
fn three<V: Vehicle<S, C> + Copy, const S: usize, const C: usize>(
    vehicle: V,
    start: impl Fn(f64) -> SVector<f64, S>,
    intervals: usize,
) -> Scenario<V, S, C> {
    Scenario::builder()
        .vehicle(vehicle, start(0.0), Vector3::zeros())
        .vehicle(vehicle, start(30.0), Vector3::new(-20.0, 20.0, 0.0))
        .vehicle(vehicle, start(60.0), Vector3::new(-20.0, -20.0, 0.0))
        .safety_distance(5.0)
        .communication_distance(200.0)
        .intervals(intervals)
        .substeps(6)
        .interval_length(0.5, 3.0)
        .solution_tolerance(1.0)
        .build()
        .unwrap()
}

/// Dynamics that read the time (a wind growing with it, so the interval
/// length moves the flight through the clock as well), over 15 intervals:
/// 46 directions per vehicle, more than one dual carries at once, and the
/// flight is carried from interval to interval.
#[test]
fn time_varying_dynamics_over_many_intervals_have_exact_derivatives() {
    let scenario = three(Drifter, |x| SVector::from([x, 0.0, 0.0]), 15);
    let problem = FormationProblem::new(scenario).unwrap();
    assert_eq!(problem.bounds().dimension(), 3 * 15 * 3 + 1);
    for seed in 0..3 {
        assert_exact(&problem, &inside(&problem, seed));
    }
}

/// A vehicle of 13 states and 3 controls (17 local directions, the wide
/// dual): a point whose acceleration lags its command through a chain of
/// first-order filters, one of them nonlinear, the position read off
/// several states.
#[derive(Debug, Clone, Copy)]
struct Lagged;

impl Vehicle<13, 3> for Lagged {
    type Control<T: Real> = SVector<T, 3>;
    fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
        ([-4.0; 3], [4.0; 3])
    }
    fn prepare<T: Real>(&self, u: &SVector<T, 3>) -> SVector<T, 3> {
        *u
    }
    fn derivative<T: Real>(&self, _t: T, s: &SVector<T, 13>, u: &SVector<T, 3>) -> SVector<T, 13> {
        let mut d = SVector::<T, 13>::from_element(T::splat(0.0));
        for a in 0..3 {
            d[a] = s[3 + a];
            d[3 + a] = s[6 + a] - s[3 + a] * 0.1;
            d[6 + a] = (u[a] - s[6 + a]) * 2.0;
        }
        let (sin, cos) = s[9].sin_cos();
        d[9] = s[10] * 0.5 + u[0] * 0.2;
        d[10] = -sin * 0.3 - s[10] * 0.05;
        d[11] = cos * s[3] * 0.3 - s[11];
        d[12] = (s[11] * s[11] + T::splat(1.0)).sqrt() * s[11] - s[12] * 0.5;
        d
    }
    fn envelope_violation<T: Real>(&self, s: &SVector<T, 13>) -> T {
        (s[3] * s[3] + s[4] * s[4] - T::splat(400.0)).max(T::splat(0.0))
    }
    fn position<T: Real>(&self, s: &SVector<T, 13>) -> Vector3<T> {
        Vector3::new(s[0] + s[11] * 0.5, s[1] + s[12] * 0.5, s[2])
    }
    fn velocity(&self, s: &SVector<f64, 13>, _u: &SVector<f64, 3>) -> Vector3<f64> {
        Vector3::new(s[3], s[4], s[5])
    }
}

#[test]
fn a_vehicle_of_many_states_has_exact_derivatives() {
    let start = |x: f64| {
        let mut s = SVector::<f64, 13>::zeros();
        s[0] = x;
        s[9] = 0.3;
        s
    };
    let problem = FormationProblem::new(three(Lagged, start, 4)).unwrap();
    assert!(problem.derivative_pattern().is_some());
    for seed in 0..3 {
        assert_exact(&problem, &inside(&problem, seed));
    }
}

/// A vehicle whose states and controls need more directions than a dual
/// carries is offered none, and says why; its local stage takes forward
/// differences.
#[derive(Debug, Clone, Copy)]
struct Wide;

impl Vehicle<40, 3> for Wide {
    type Control<T: Real> = SVector<T, 3>;
    fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
        ([-1.0; 3], [1.0; 3])
    }
    fn prepare<T: Real>(&self, u: &SVector<T, 3>) -> SVector<T, 3> {
        *u
    }
    fn derivative<T: Real>(&self, _t: T, s: &SVector<T, 40>, u: &SVector<T, 3>) -> SVector<T, 40> {
        let mut d = -*s;
        d[0] = u[0];
        d[1] = u[1];
        d[2] = u[2];
        d
    }
    fn envelope_violation<T: Real>(&self, _s: &SVector<T, 40>) -> T {
        T::splat(0.0)
    }
    fn position<T: Real>(&self, s: &SVector<T, 40>) -> Vector3<T> {
        Vector3::new(s[0], s[1], s[2])
    }
    fn velocity(&self, _s: &SVector<f64, 40>, u: &SVector<f64, 3>) -> Vector3<f64> {
        *u
    }
}

#[test]
fn a_vehicle_wider_than_a_dual_is_offered_no_derivatives() {
    let start = |x: f64| {
        let mut s = SVector::<f64, 40>::zeros();
        s[0] = x;
        s
    };
    let problem = FormationProblem::new(three(Wide, start, 2)).unwrap();
    assert!(problem.derivative_pattern().is_none());
    let x = inside(&problem, 0);
    let e = problem
        .derivatives(&x, &mut vec![0.0; x.len()], &mut [])
        .unwrap_err();
    assert!(e.reason().contains("more than 31"), "{}", e.reason());
}
