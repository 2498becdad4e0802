//! The formation problem against flight mechanics, the integrators against
//! each other, and its encodings and symmetries.

use std::f64::consts::{FRAC_PI_3, TAU};

use hpsoga::formation::{
    ABORT_VIOLATION, Alignment, ControlSchedule, DecisionLayout, FormationProblem, MinimumEffort,
    PathMeasure, PointMassAircraft, Scenario, Vehicle,
};
use hpsoga::integrate::{Dopri5, Rk4};
use hpsoga::{Error, Problem};
use nalgebra::{SVector, Vector3};
use proptest::prelude::*;
use proptest::strategy::ValueTree;

use crate::common::Drifter;

type State = SVector<f64, 6>;
type Control = SVector<f64, 3>;

const G: f64 = 9.80665;

fn level_state(v: f64, x: f64, y: f64, z: f64) -> State {
    SVector::from([v, 0.0, 0.0, x, y, z])
}

/// A decision that holds every vehicle in the same control on every
/// interval.
fn uniform_decision(layout: DecisionLayout, u: [f64; 3], dt: f64) -> Vec<f64> {
    let mut x = vec![0.0; layout.len()];
    for v in 0..layout.vehicles() {
        for k in 0..layout.intervals() {
            for c in 0..3 {
                x[layout.index(v, k, c)] = u[c];
            }
        }
    }
    x[layout.interval_length_index()] = dt;
    x
}

#[test]
fn straight_and_level_flight_keeps_its_state_and_moves_by_v_t() {
    let a = PointMassAircraft::default();
    let v = 200.0;
    let u = a.prepare(&Control::new(a.level_flight_drag(v), 1.0, 0.0));
    let x0 = level_state(v, -12e3, 10e3, 2e3);
    let rhs = |t: f64, s: &State| a.derivative(t, s, &u);
    let t = 300.0;
    let x = Rk4::new(60).unwrap().integrate(&rhs, 0.0, &x0, t).unwrap();
    assert!((x[0] - v).abs() < 1e-9 && x[1].abs() < 1e-12 && x[2] == 0.0);
    assert!((x[3] - (x0[3] + v * t)).abs() < 1e-6);
    assert_eq!((x[4], x[5]), (x0[4], x0[5]));

    // The same through the problem: every aircraft moves by v T along +x.
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let dt = 12.5;
    let d = uniform_decision(problem.layout(), [a.level_flight_drag(v), 1.0, 0.0], dt);
    let traj = problem.simulate(&d).unwrap();
    let last = traj.len() - 1;
    assert_eq!(traj.times[last], 10.0 * dt);
    for i in 0..5 {
        let start = traj.state(0, i).unwrap();
        let end = traj.state(last, i).unwrap();
        assert!((end[3] - start[3] - v * 10.0 * dt).abs() < 1e-6);
        assert!((end[0] - v).abs() < 1e-9);
    }
}

#[test]
fn a_coordinated_level_turn_flies_a_circle_of_radius_v2_over_g_tan_phi() {
    let a = PointMassAircraft::default();
    let (v, phi): (f64, f64) = (200.0, 0.5);
    let n = 1.0 / phi.cos();
    let u = a.prepare(&Control::new(a.drag(v, n), n, phi));
    let radius = v * v / (G * phi.tan());
    let x0 = level_state(v, 0.0, 0.0, 3000.0);
    // Heading +x and banking right (chi grows towards +y): the centre is
    // at (0, R).
    let centre = (0.0, radius);
    let period = TAU * radius / v;
    let rhs = |t: f64, s: &State| a.derivative(t, s, &u);
    let mut worst: f64 = 0.0;
    Rk4::new(2000)
        .unwrap()
        .integrate_with(&rhs, 0.0, &x0, period, |_t, s| {
            let r = ((s[3] - centre.0).powi(2) + (s[4] - centre.1).powi(2)).sqrt();
            worst = worst.max((r - radius).abs());
            assert!((s[0] - v).abs() < 1e-8 && s[1].abs() < 1e-10);
            std::ops::ControlFlow::Continue(())
        })
        .unwrap();
    assert!(
        worst < 1e-3,
        "off the circle by {worst} m (radius {radius} m)"
    );
    // One period brings it back to where it started, heading 2 pi later.
    let x = Rk4::new(2000)
        .unwrap()
        .integrate(&rhs, 0.0, &x0, period)
        .unwrap();
    assert!((x[3] - x0[3]).hypot(x[4] - x0[4]) < 1e-3);
    assert!((x[2] - TAU).abs() < 1e-9);
}

fn near_level_decision() -> impl Strategy<Value = Vec<f64>> {
    let a = PointMassAircraft::default();
    let per = (-0.05f64..0.05, -0.5f64..0.5, -0.1f64..0.1).prop_map(move |(dn, phi, dt)| {
        let n = (1.0 + dn) / phi.cos();
        [a.drag(200.0, n) * (1.0 + dt), n, phi]
    });
    (prop::collection::vec(per, 50), 1.0f64..20.0).prop_map(|(controls, dt)| {
        let mut x: Vec<f64> = controls.into_iter().flatten().collect();
        x.push(dt);
        x
    })
}

proptest! {
    #![proptest_config(ProptestConfig::with_cases(48))]

    #[test]
    fn decision_round_trip_is_exact(x in prop::collection::vec(-1e6f64..1e6, 151), dt in 1.0f64..60.0) {
        let layout = DecisionLayout::new(5, 10, 3).unwrap();
        let mut x = x;
        x[150] = dt;
        let s = ControlSchedule::from_decision(layout, &x).unwrap();
        prop_assert_eq!(s.to_decision(), x.clone());
        for v in 0..5 {
            for k in 0..10 {
                for c in 0..3 {
                    prop_assert_eq!(s.control(v, k).unwrap()[c], x[(v * 10 + k) * 3 + c]);
                }
            }
        }
        prop_assert_eq!(s.terminal_time(), 10.0 * dt);
    }

    #[test]
    fn layout_indices_are_a_bijection(n in 1usize..6, p in 1usize..8, c in 1usize..4) {
        let layout = DecisionLayout::new(n, p, c).unwrap();
        let mut seen = vec![false; layout.len()];
        for v in 0..n { for k in 0..p { for j in 0..c {
            let i = layout.index(v, k, j);
            prop_assert!(!seen[i]);
            seen[i] = true;
            prop_assert_eq!(layout.locate(i), Some((v, k, j)));
        }}}
        prop_assert!(!seen[layout.interval_length_index()]);
        prop_assert_eq!(layout.locate(layout.interval_length_index()), None);
        prop_assert_eq!(layout.locate(layout.len()), None);
        prop_assert_eq!(seen.iter().filter(|s| **s).count(), layout.len() - 1);
    }

    /// RK4 at the scenario's 20 sub-steps against Dopri5 at rtol 1e-10,
    /// interval by interval, on decisions near level flight (far from the
    /// model's singularities, where the two can be compared at all).
    #[test]
    fn rk4_final_positions_agree_with_dopri5_within_10_m(x in near_level_decision()) {
        let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
        let traj = problem.simulate(&x).unwrap();
        prop_assume!(traj.aborted_at.is_none());
        // Far from the singularity at cos gamma = 0, where the adaptive
        // step collapses while the fixed one steps over it: some of these
        // random decisions loop the aircraft within the 200 s.
        let regular = (0..traj.len()).all(|k| {
            (0..traj.vehicles()).all(|i| traj.state(k, i).unwrap()[1].abs() < 1.2 && traj.state(k, i).unwrap()[0] > 50.0)
        });
        prop_assume!(regular);
        let layout = problem.layout();
        let dt = x[150];
        let dp = Dopri5::with_tolerances(vec![1e-10], vec![1e-8, 1e-10, 1e-10, 1e-6, 1e-6, 1e-6]).unwrap();
        let last = traj.len() - 1;
        for (i, aircraft) in problem.scenario().vehicles().iter().enumerate() {
            let mut s = problem.scenario().initial_states()[i];
            for k in 0..layout.intervals() {
                let j = layout.index(i, k, 0);
                let u = aircraft.prepare(&Control::new(x[j], x[j + 1], x[j + 2]));
                let rhs = |t: f64, s: &State| aircraft.derivative(t, s, &u);
                s = dp.integrate(&rhs, 0.0, &s, dt).unwrap().state;
            }
            let rk = traj.state(last, i).unwrap();
            let gap = ((rk[3] - s[3]).powi(2) + (rk[4] - s[4]).powi(2) + (rk[5] - s[5]).powi(2)).sqrt();
            prop_assert!(gap < 10.0, "vehicle {} differs by {} m", i, gap);
        }
    }

    /// In a scenario that starts in formation, identical straight flight
    /// keeps it: a solution. Perturbing one vehicle's thrust moves it out
    /// of its slot; the violation is zero exactly when the assessment finds
    /// no path violation and a terminal error within the tolerance.
    #[test]
    fn violation_is_zero_exactly_when_the_decision_is_a_solution(
        bump in -3000.0f64..3000.0,
        interval in 0usize..10,
        tolerance in prop_oneof![Just(0.0), Just(100.0), 1.0f64..300.0],
        dt in 1.0f64..20.0,
    ) {
        let problem = FormationProblem::new(in_formation(Alignment::default()))
            .unwrap()
            .with_terminal_tolerance(tolerance)
            .unwrap();
        let a = PointMassAircraft::default();
        let mut x = uniform_decision(problem.layout(), [a.level_flight_drag(200.0), 1.0, 0.0], dt);
        x[problem.layout().index(1, interval, 0)] += bump;
        let e = problem.evaluate(&x).unwrap();
        let s = problem.assess(&x).unwrap();
        let v = s.violations;
        let path_clear = v.safety == 0.0 && v.communication == 0.0 && v.envelope == 0.0 && v.aborted_at.is_none();
        let within = s.rms_slot_error_m * s.rms_slot_error_m * 3.0 <= 3.0 * tolerance * tolerance;
        prop_assert_eq!(e.violation == 0.0, path_clear && within, "{:?}", s);
        if tolerance == 100.0 {
            prop_assert_eq!(e.violation == 0.0, s.is_solution);
        }
        if tolerance == 0.0 && bump != 0.0 {
            prop_assert!(e.violation > 0.0);
        }
        prop_assert_eq!(e, s.evaluation);
    }
}

/// Three aircraft already in a V at 6 km altitude (z = 6000 m), flying
/// level along +x.
fn in_formation(alignment: Alignment) -> Scenario<PointMassAircraft, 6, 3> {
    let a = PointMassAircraft::default();
    let slots = [
        Vector3::new(-8e3, 8e3, 0.0),
        Vector3::zeros(),
        Vector3::new(-8e3, -8e3, 0.0),
    ];
    let mut b = Scenario::builder().centre(1).alignment(alignment);
    for s in slots {
        b = b.vehicle(a, level_state(200.0, 1e4 + s.x, s.y, 6000.0 + s.z), s);
    }
    b.build().unwrap()
}

#[test]
fn renumbering_the_vehicles_changes_nothing() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let sc = problem.scenario();
    let order = [4usize, 0, 3, 2, 1];
    let mut b = Scenario::builder();
    for &i in &order {
        b = b.vehicle(sc.vehicles()[i], sc.initial_states()[i], sc.slots()[i]);
    }
    let centre = order.iter().position(|&i| i == sc.centre()).unwrap();
    let permuted = FormationProblem::new(b.centre(centre).build().unwrap()).unwrap();

    let mut runner = proptest::test_runner::TestRunner::deterministic();
    let decisions = near_level_decision();
    for _ in 0..8 {
        let x = decisions.new_tree(&mut runner).unwrap().current();
        let layout = problem.layout();
        let mut y = x.clone();
        for (new, &old) in order.iter().enumerate() {
            for k in 0..layout.intervals() {
                for c in 0..3 {
                    y[layout.index(new, k, c)] = x[layout.index(old, k, c)];
                }
            }
        }
        let (a, b) = (problem.assess(&x).unwrap(), permuted.assess(&y).unwrap());
        let close = |p: f64, q: f64| (p - q).abs() <= 1e-9 * p.abs().max(1.0);
        assert_eq!(a.terminal_time_s, b.terminal_time_s);
        assert!(close(a.rms_slot_error_m, b.rms_slot_error_m));
        assert!(close(a.min_pair_distance_m, b.min_pair_distance_m));
        assert!(close(a.max_pair_distance_m, b.max_pair_distance_m));
        assert!(close(a.violations.safety, b.violations.safety));
        assert!(close(
            a.violations.communication,
            b.violations.communication
        ));
        assert!(close(a.evaluation.violation, b.evaluation.violation));
        assert_eq!(a.is_solution, b.is_solution);
    }
}

#[test]
fn a_singular_flight_gets_a_large_finite_violation_never_nan() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let b = problem.bounds();
    // Every control at mid-bound: n = 1.5 pulls every aircraft into a loop.
    let mut x: Vec<f64> = b
        .lower()
        .iter()
        .zip(b.upper())
        .map(|(l, h)| 0.5 * (l + h))
        .collect();
    x[150] = 10.0;
    let e = problem.evaluate(&x).unwrap();
    assert!(e.violation.is_finite() && e.violation >= ABORT_VIOLATION);
    let a = problem.assess(&x).unwrap();
    let stop = a
        .violations
        .aborted_at
        .expect("the loop passes |gamma| = 1.5");
    assert!(stop > 0.0 && stop < 100.0);
    assert!(!a.is_solution);
    // Every corner of the box, too: finite.
    for corner in [b.lower(), b.upper()] {
        let e = problem.evaluate(corner).unwrap();
        assert!(e.objective.is_finite() && e.violation.is_finite(), "{e:?}");
    }
}

#[test]
fn path_constraints_are_measured_as_documented() {
    // Two aircraft 6 km apart head on towards each other's track: fly
    // straight, they stay 6 km apart; D_safe = 8 km is violated by 2 km at
    // every node.
    let a = PointMassAircraft::default();
    let sc = Scenario::builder()
        .vehicle(a, level_state(200.0, 0.0, 0.0, 5000.0), Vector3::zeros())
        .vehicle(
            a,
            level_state(200.0, 0.0, 6000.0, 5000.0),
            Vector3::new(0.0, 9000.0, 0.0),
        )
        .safety_distance(8000.0)
        .build()
        .unwrap();
    let worst = FormationProblem::new(sc.clone()).unwrap();
    let dt = 10.0;
    let x = uniform_decision(worst.layout(), [a.level_flight_drag(200.0), 1.0, 0.0], dt);
    let v = worst.assess(&x).unwrap().violations;
    assert!((v.safety - 2000.0).abs() < 1e-6, "{v:?}");
    let integral = FormationProblem::new(sc)
        .unwrap()
        .with_path_measure(PathMeasure::Integral);
    let v = integral.assess(&x).unwrap().violations;
    assert!((v.safety - 2000.0 * 10.0 * dt).abs() < 1e-3, "{v:?}");
}

#[test]
fn minimum_effort_integrates_the_squared_normalised_controls() {
    let problem = FormationProblem::new(Scenario::duan2013())
        .unwrap()
        .with_objective(MinimumEffort)
        .unwrap();
    let a = PointMassAircraft::default();
    let thrust = a.level_flight_drag(200.0);
    let dt = 8.0;
    let x = uniform_decision(problem.layout(), [thrust, 1.0, 0.2], dt);
    let per_second =
        (thrust / (0.5 * a.weight())).powi(2) + (1.0f64 / 3.0).powi(2) + (0.2 / FRAC_PI_3).powi(2);
    let expected = 5.0 * per_second * 10.0 * dt;
    let e = problem.evaluate(&x).unwrap();
    assert!((e.objective - expected).abs() < 1e-9 * expected);
}

#[test]
fn terminal_alignment_holds_for_a_formation_flying_on_and_fails_for_one_turning() {
    let problem = FormationProblem::new(in_formation(Alignment::fly_on())).unwrap();
    let a = PointMassAircraft::default();
    let straight = uniform_decision(
        problem.layout(),
        [a.level_flight_drag(200.0), 1.0, 0.0],
        5.0,
    );
    let s = problem.assess(&straight).unwrap();
    assert_eq!(s.violations.alignment, 0.0);
    assert!(s.is_solution);
    // The same in a coordinated turn: still in formation? No: the V
    // rotates with the turn, so headings differ from the axis at the end.
    let n = 1.0 / 0.3f64.cos();
    let turning = uniform_decision(problem.layout(), [a.drag(200.0, n), n, 0.3], 5.0);
    let t = problem.assess(&turning).unwrap();
    assert!(t.violations.alignment > 0.0);
    assert!(!t.is_solution);
}

#[test]
fn every_builder_refusal_names_the_bad_value() {
    let a = PointMassAircraft::default();
    let at = |x: f64, y: f64| level_state(200.0, x, y, 3000.0);
    let two = || {
        Scenario::builder()
            .vehicle(a, at(0.0, 0.0), Vector3::zeros())
            .vehicle(a, at(0.0, 20e3), Vector3::new(-10e3, 10e3, 0.0))
    };
    let named = |r: Result<Scenario<PointMassAircraft, 6, 3>, Error>, name: &str| {
        let e = r.unwrap_err();
        assert!(e.to_string().contains(name), "{e} should name {name}");
    };
    named(
        Scenario::builder()
            .vehicle(a, at(0.0, 0.0), Vector3::zeros())
            .build(),
        "vehicles",
    );
    named(two().centre(2).build(), "centre");
    named(
        Scenario::builder()
            .vehicle(a, at(0.0, 0.0), Vector3::new(1.0, 0.0, 0.0))
            .vehicle(a, at(0.0, 20e3), Vector3::new(-10e3, 10e3, 0.0))
            .build(),
        "centre slot",
    );
    named(two().safety_distance(50e3).build(), "safety_distance");
    named(two().safety_distance(-1.0).build(), "safety_distance");
    named(
        two().communication_distance(f64::NAN).build(),
        "communication_distance",
    );
    named(
        Scenario::builder()
            .vehicle(a, at(0.0, 0.0), Vector3::zeros())
            .vehicle(
                a,
                level_state(f64::NAN, 0.0, 20e3, 3000.0),
                Vector3::new(-10e3, 10e3, 0.0),
            )
            .build(),
        "vehicle 2, component 0",
    );
    named(
        Scenario::builder()
            .vehicle(a, at(0.0, 0.0), Vector3::zeros())
            .vehicle(
                a,
                level_state(50.0, 0.0, 20e3, 3000.0),
                Vector3::new(-10e3, 10e3, 0.0),
            )
            .build(),
        "envelope",
    );
    named(
        Scenario::builder()
            .vehicle(a, at(0.0, 0.0), Vector3::zeros())
            .vehicle(a, at(0.0, 20e3), Vector3::new(-1e3, 1e3, 0.0))
            .build(),
        "between the slots of vehicles 1 and 2 (D_safe is the builder's aircraft-scale default",
    );
    named(
        Scenario::builder()
            .vehicle(a, at(0.0, 0.0), Vector3::zeros())
            .vehicle(a, at(0.0, 20e3), Vector3::new(-40e3, 40e3, 0.0))
            .build(),
        "between the slots of vehicles 1 and 2 (D_comm is the builder's aircraft-scale default",
    );
    named(two().intervals(0).build(), "intervals");
    named(two().intervals(1001).build(), "intervals = 1001");
    named(two().intervals(usize::MAX).build(), "MAX_INTERVALS");
    named(two().substeps(0).build(), "substeps");
    named(two().substeps(usize::MAX).build(), "MAX_SUBSTEPS");
    named(two().intervals(500).substeps(500).build(), "500 x 500");
    named(two().interval_length(5.0, 5.0).build(), "interval_length");
    named(two().solution_tolerance(0.0).build(), "solution_tolerance");
    let mut too_many = Scenario::builder();
    for i in 0..65 {
        too_many = too_many.vehicle(a, at(0.0, i as f64 * 6e3), Vector3::zeros());
    }
    named(too_many.build(), "vehicles");
}

#[test]
fn bad_decision_vectors_are_refused_with_their_index() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let mut x = problem.bounds().lower().to_vec();
    assert!(problem.assess(&x).is_ok());
    assert!(matches!(
        problem.assess(&x[..150]),
        Err(Error::LengthMismatch {
            actual: 150,
            expected: 151,
            ..
        })
    ));
    x[17] = f64::NAN;
    assert!(matches!(
        problem.assess(&x),
        Err(Error::NonFiniteInput { index: 17, .. })
    ));
    x[17] = 0.0;
    x[150] = 0.5;
    assert!(matches!(
        problem.simulate(&x),
        Err(Error::OutOfBounds { index: 150, .. })
    ));
    assert!(problem.evaluate(&x[..3]).is_err());
}

proptest! {
    /// A decision is refused exactly when an entry is not finite or lies
    /// outside its bounds, by the smallest representable step, and the
    /// error names the first such entry; a bound itself is fine.
    #[test]
    fn check_decision_names_the_first_bad_entry(
        fill in 0.0f64..=1.0,
        changes in prop::collection::vec((0usize..151, 0u8..6), 0..4),
    ) {
        let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
        let (lower, upper) = (problem.bounds().lower(), problem.bounds().upper());
        let mut x: Vec<f64> =
            lower.iter().zip(upper).map(|(l, u)| l + fill * (u - l)).collect();
        for &(i, kind) in &changes {
            x[i] = match kind {
                0 => f64::NAN,
                1 => f64::INFINITY,
                2 => lower[i].next_down(),
                3 => upper[i].next_up(),
                4 => lower[i],
                _ => upper[i],
            };
        }
        let first = (0..x.len()).find(|&i| !(x[i] >= lower[i] && x[i] <= upper[i]));
        match (problem.check_decision(&x), first) {
            (Ok(()), None) => {}
            (Err(Error::NonFiniteInput { index, .. }), Some(f)) => {
                prop_assert_eq!(index, f);
                prop_assert!(!x[f].is_finite());
            }
            (Err(Error::OutOfBounds { index, .. }), Some(f)) => {
                prop_assert_eq!(index, f);
                prop_assert!(x[f].is_finite());
            }
            (result, first) => prop_assert!(false, "{result:?} with the first bad entry {first:?}"),
        }
    }
}

/// An objective of one's own sees the decision it scores: here the mean
/// thrust, which is the decision's own average over its thrust entries.
#[test]
fn an_objective_sees_the_decision() {
    struct MeanThrust(DecisionLayout);
    impl hpsoga::formation::Objective for MeanThrust {
        fn value(&self, inputs: &hpsoga::formation::ObjectiveInputs<'_>) -> f64 {
            let l = self.0;
            let thrusts: Vec<f64> = (0..l.vehicles())
                .flat_map(|v| (0..l.intervals()).map(move |k| inputs.decision[l.index(v, k, 0)]))
                .collect();
            thrusts.iter().sum::<f64>() / thrusts.len() as f64
        }
        fn name(&self) -> &str {
            "mean thrust"
        }
    }
    let base = FormationProblem::new(Scenario::duan2013()).unwrap();
    let layout = base.layout();
    let problem = FormationProblem::new(Scenario::duan2013())
        .unwrap()
        .with_objective(MeanThrust(layout))
        .unwrap();
    let a = PointMassAircraft::default();
    let x = uniform_decision(layout, [a.level_flight_drag(200.0), 1.0, 0.0], 10.0);
    let e = problem.evaluate(&x).unwrap();
    let drag = a.level_flight_drag(200.0);
    assert!(
        (e.objective - drag).abs() <= 1e-12 * drag,
        "{}",
        e.objective
    );
    assert_eq!(
        problem.assess(&x).unwrap().evaluation.objective,
        e.objective
    );
}

/// A state-dependent objective of one's own in a few lines: the fleet's
/// time spent below 190 m/s, read from the nodes. Checked against the same
/// sum computed from `simulate`'s trajectory, and shown to change when the
/// aircraft slow down.
#[test]
fn an_objective_of_ones_own_reads_the_nodes() {
    struct TimeSlow;
    impl hpsoga::formation::Objective for TimeSlow {
        fn value(&self, inputs: &hpsoga::formation::ObjectiveInputs<'_>) -> f64 {
            let nodes = inputs.nodes.expect("asked for");
            (1..nodes.len())
                .map(|k| {
                    let slow = (0..nodes.vehicles())
                        .filter(|&i| nodes.state(k, i).is_some_and(|s| s[0] < 190.0))
                        .count();
                    slow as f64 * (nodes.time(k) - nodes.time(k - 1))
                })
                .sum()
        }
        fn name(&self) -> &str {
            "time slow"
        }
        fn needs_nodes(&self) -> bool {
            true
        }
    }
    let problem = FormationProblem::new(Scenario::duan2013())
        .unwrap()
        .with_objective(TimeSlow)
        .unwrap();
    let a = PointMassAircraft::default();
    let cruise = uniform_decision(
        problem.layout(),
        [a.level_flight_drag(200.0), 1.0, 0.0],
        10.0,
    );
    assert_eq!(problem.evaluate(&cruise).unwrap().objective, 0.0);
    let idle = uniform_decision(problem.layout(), [0.0, 1.0, 0.0], 10.0);
    let e = problem.evaluate(&idle).unwrap().objective;
    let traj = problem.simulate(&idle).unwrap();
    let by_hand: f64 = (1..traj.len())
        .map(|k| {
            let slow = (0..5)
                .filter(|&i| traj.state(k, i).unwrap()[0] < 190.0)
                .count();
            slow as f64 * (traj.times[k] - traj.times[k - 1])
        })
        .sum();
    assert!(by_hand > 100.0, "{by_hand}");
    assert_eq!(e, by_hand);
    // The batch path gives the same.
    let mut out = vec![Ok(hpsoga::Evaluation::WORST); 2];
    problem.evaluate_batch(&[cruise, idle].concat(), &mut out);
    assert_eq!(out[1].as_ref().unwrap().objective, by_hand);
}

/// The energy of a climb from rest of thrust: with thrust switched between
/// intervals, the trapezoid of each sub-step uses the thrust applied over
/// it, so the energy equals the sum over intervals of thrust times the
/// distance flown in it (the work of the thrust), computed from the
/// trajectory.
#[test]
fn minimum_energy_is_the_work_of_the_thrust() {
    use hpsoga::formation::MinimumEnergy;
    let problem = FormationProblem::new(Scenario::duan2013())
        .unwrap()
        .with_objective(MinimumEnergy)
        .unwrap();
    let a = PointMassAircraft::default();
    let layout = problem.layout();
    let drag = a.level_flight_drag(200.0);
    let mut x = vec![0.0; layout.len()];
    for v in 0..5 {
        for k in 0..10 {
            let i = layout.index(v, k, 0);
            // Thrust alternating between 0.6 and 1.4 drag.
            x[i] = drag * if k % 2 == 0 { 0.6 } else { 1.4 };
            x[i + 1] = 1.0;
        }
    }
    x[layout.interval_length_index()] = 6.0;
    let energy = problem.evaluate(&x).unwrap().objective;
    // The work: thrust x the arc length, each sub-step's length by the
    // trapezoid of the speed.
    let traj = problem.simulate(&x).unwrap();
    let mut work = 0.0;
    for k in 0..traj.len() - 1 {
        for v in 0..5 {
            let thrust = traj.control(k, v).unwrap()[0];
            let (s0, s1) = (
                traj.state(k, v).unwrap()[0],
                traj.state(k + 1, v).unwrap()[0],
            );
            work += thrust * 0.5 * (s0 + s1) * (traj.times[k + 1] - traj.times[k]);
        }
    }
    assert!(
        (energy - work).abs() <= 1e-12 * work,
        "{energy} against {work}"
    );
    // Evaluating the power at a boundary node with the next interval's
    // thrust would move it by about 1 %.
    let naive: f64 = (0..traj.len() - 1)
        .map(|k| {
            (0..5)
                .map(|v| {
                    let p =
                        |n: usize| traj.control(n, v).unwrap()[0] * traj.state(n, v).unwrap()[0];
                    0.5 * (p(k) + p(k + 1)) * (traj.times[k + 1] - traj.times[k])
                })
                .sum::<f64>()
        })
        .sum();
    assert!((naive - work).abs() > 1e-4 * work);
}

/// An energy objective on a vehicle model without a power is refused when
/// it is set, not discovered as NaN during a run.
#[test]
fn an_objective_the_vehicle_cannot_give_is_refused() {
    use hpsoga::formation::MinimumEnergy;
    let scenario = Scenario::builder()
        .vehicle(Drifter, SVector::from([0.0, 0.0, 0.0]), Vector3::zeros())
        .vehicle(
            Drifter,
            SVector::from([0.0, 10.0, 0.0]),
            Vector3::new(0.0, 10.0, 0.0),
        )
        .safety_distance(1.0)
        .communication_distance(100.0)
        .build()
        .unwrap();
    let err = FormationProblem::new(scenario)
        .unwrap()
        .with_objective(MinimumEnergy)
        .unwrap_err();
    assert!(err.to_string().contains("minimum energy"), "{err}");
}

#[test]
fn a_decision_length_that_overflows_is_refused() {
    let err = DecisionLayout::new(usize::MAX, 2, 3).unwrap_err();
    assert!(err.to_string().contains("decision length"), "{err}");
    assert!(DecisionLayout::new(usize::MAX / 2 + 1, 2, 1).is_err());
    assert!(DecisionLayout::new(usize::MAX, 1, 1).is_err());
    assert!(DecisionLayout::new(1 << 20, 1 << 20, 1).is_ok());
}

/// A preset serves a scenario of any size: its search tolerance is a
/// fraction of the scenario's own solution tolerance, never the reference
/// scenario's 100 m. The tuned HPSOGA solution of the reference scenario
/// (an RMS slot error under 100 m, more than 1 m) is a solution there and
/// not one of the same scenario asking for 1 m.
#[test]
fn a_presets_terminal_tolerance_follows_the_scenarios() {
    use hpsoga::formation::ScenarioBuilder;
    use hpsoga::study::Preset;
    let x = crate::common::tuned_hpsoga_decision();
    let reference = Scenario::duan2013();
    let strict = ScenarioBuilder::from(Scenario::duan2013())
        .solution_tolerance(1.0)
        .build()
        .unwrap();
    for preset in [Preset::memetic(), Preset::tuned(), Preset::paper()] {
        let loose = preset.problem(reference.clone()).unwrap();
        let tight = preset.problem(strict.clone()).unwrap();
        let a = loose.assess(&x).unwrap();
        assert!(
            a.rms_slot_error_m > 1.0 && a.rms_slot_error_m < 100.0,
            "{a:?}"
        );
        assert!(
            !tight.evaluate(&x).unwrap().is_feasible(),
            "{}",
            preset.name_str()
        );
    }
}

/// Every algorithm a preset names reads back from its name (with or
/// without the hyphen, in any case, and as JSON), and the three that take
/// their papers' settings are sized by the problem, not by the preset, and
/// keep to the preset's budget.
#[test]
fn every_algorithm_is_named_read_back_and_keeps_the_presets_budget() {
    use hpsoga::study::{Algorithm, Preset};
    use hpsoga::{Engine, NoObserver};
    for a in Algorithm::ALL {
        assert_eq!(a.name().parse::<Algorithm>().unwrap(), a);
        let plain = a.name().replace('-', "").to_uppercase();
        assert_eq!(plain.parse::<Algorithm>().unwrap(), a);
        let json = serde_json::to_string(&a).unwrap();
        assert_eq!(json, format!("\"{}\"", a.name()));
        assert_eq!(serde_json::from_str::<Algorithm>(&json).unwrap(), a);
    }
    let names = Algorithm::ALL.map(Algorithm::name);
    assert_eq!(
        names,
        ["HPSOGA", "PSO", "GA", "DE", "L-SHADE", "jSO", "CMA-ES"]
    );
    let error = "SHADE".parse::<Algorithm>().unwrap_err().to_string();
    assert!(
        error.contains("SHADE") && error.contains("CMA-ES"),
        "{error}"
    );

    let mut preset = Preset::tuned();
    preset.population = 10;
    preset.iterations = 99;
    let problem = preset.problem(Scenario::duan2013()).unwrap();
    let budget = preset.budget().unwrap();
    for a in [Algorithm::Lshade, Algorithm::Jso, Algorithm::Cmaes] {
        let engine = preset.engine(a, problem.dimension());
        assert_ne!(engine.population_size(), preset.population, "{a}");
        let report = preset.solve(a, &problem, 3, &mut NoObserver).unwrap();
        assert!(report.evaluations <= budget, "{a}: {}", report.evaluations);
        assert!(
            report.evaluations >= budget / 2,
            "{a}: {}",
            report.evaluations
        );
    }
}
