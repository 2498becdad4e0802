//! The independent re-simulation (`FormationProblem::recheck`): against a
//! closed-form flight whose dynamics read the time, against the RK4
//! assessment on the reference scenario, and its refusals.

use hpsoga::formation::{FormationProblem, NoFlyZone, RecheckSettings, Scenario};
use hpsoga::{Problem, formation::SlotAssignment};
use nalgebra::{SVector, Vector3};

use crate::common::{Drifter, GUST, flights};

/// Two drifters 10 m apart over three intervals, the second's slot
/// 3 m behind and 12 m to the side of the first.
fn two_drifters() -> FormationProblem<Drifter, 3, 3> {
    let sc = Scenario::builder()
        .vehicle(Drifter, SVector::from([0.0, 0.0, 0.0]), Vector3::zeros())
        .vehicle(
            Drifter,
            SVector::from([0.0, 10.0, 0.0]),
            Vector3::new(-3.0, 12.0, 0.0),
        )
        .safety_distance(1.0)
        .communication_distance(100.0)
        .intervals(3)
        .build()
        .unwrap();
    FormationProblem::new(sc).unwrap()
}

/// Two drifters, each carried by the wind `GUST t` along +x on top of its
/// commanded velocity: at `T` a drifter has moved by `sum_k u_k dt + GUST
/// T^2 / 2` along x, whatever integrator flies it exactly.
#[test]
fn a_flight_with_a_closed_form_is_measured_to_its_formula() {
    let problem = two_drifters();
    let layout = problem.layout();
    let mut x = vec![0.0; layout.len()];
    let u = [[1.0, 0.5, 0.0], [-2.0, 1.0, 0.3], [0.5, -0.5, 1.0]];
    for k in 0..3 {
        for c in 0..3 {
            x[layout.index(0, k, c)] = u[k][c];
            x[layout.index(1, k, c)] = -u[k][c];
        }
    }
    let dt = 2.5;
    x[layout.interval_length_index()] = dt;
    let t = 3.0 * dt;
    let end = |sign: f64, y0: f64| {
        let mut p = Vector3::new(0.0, y0, 0.0);
        for uk in u {
            p += Vector3::from(uk) * sign * dt;
        }
        p.x += GUST * t * t / 2.0;
        p
    };
    let (a, b) = (end(1.0, 0.0), end(-1.0, 10.0));
    let rms = ((b - a - Vector3::new(-3.0, 12.0, 0.0)).norm_squared() / 2.0).sqrt();
    let check = problem.recheck(&x, &RecheckSettings::default()).unwrap();
    assert!(
        (check.rms_slot_error_m - rms).abs() < 1e-9,
        "{} against {rms}",
        check.rms_slot_error_m
    );
    // The drifters' velocity is the command alone: the fastest is the
    // largest command's norm.
    let fastest = u
        .iter()
        .map(|v| Vector3::from(*v).norm())
        .fold(0.0, f64::max);
    assert!((check.max_speed_mps - fastest).abs() < 1e-12);
}

#[test]
fn on_the_reference_scenario_it_agrees_with_the_rk4_assessment() {
    let problem = FormationProblem::new(
        Scenario::duan2013()
            .into_builder()
            .slot_assignment(SlotAssignment::ByType)
            .no_fly_zone(NoFlyZone::cylinder([12e3, 35e3], 4e3, (0.0, 20e3)).unwrap())
            .build()
            .unwrap(),
    )
    .unwrap();
    let rows = flights::full_flights(&problem, 4, 3);
    for x in rows.chunks(problem.dimension()) {
        let a = problem.assess(x).unwrap();
        let c = problem.recheck(x, &RecheckSettings::default()).unwrap();
        // RK4 at 20 sub-steps of about 0.5 s errs by millimetres here.
        assert!((a.rms_slot_error_m - c.rms_slot_error_m).abs() < 0.05);
        // Ten times as many samples: the extremes are at least as far out.
        assert!(c.min_pair_distance_m <= a.min_pair_distance_m + 0.05);
        assert!(c.max_pair_distance_m >= a.max_pair_distance_m - 0.05);
        let (ra, rc) = (
            a.min_zone_clearance_m.unwrap(),
            c.min_zone_clearance_m.unwrap(),
        );
        assert!(rc <= ra + 0.05 && (ra - rc).abs() < 100.0, "{ra} and {rc}");
        assert_eq!(c.samples_per_interval, 200);
        if c.is_solution {
            assert!(a.is_solution);
        }
    }
}

#[test]
fn bad_settings_are_refused_by_name() {
    let problem = FormationProblem::new(Scenario::duan2013()).unwrap();
    let x = flights::full_flights(&problem, 1, 1);
    let zero = RecheckSettings {
        samples_per_interval: 0,
        ..RecheckSettings::default()
    };
    let e = problem.recheck(&x, &zero).unwrap_err().to_string();
    assert!(e.contains("samples_per_interval"), "{e}");
    let loose = RecheckSettings {
        rtol: -1.0,
        ..RecheckSettings::default()
    };
    let e = problem.recheck(&x, &loose).unwrap_err().to_string();
    assert!(e.contains("rtol"), "{e}");
    let e = problem
        .recheck(&x[..10], &RecheckSettings::default())
        .unwrap_err();
    assert!(e.to_string().contains("151"), "{e}");
}

/// A fleet of small vehicles in the plane gets a table in metres with no
/// flight-path column; the reference scenario keeps km and the column.
#[test]
fn the_solution_table_fits_the_vehicles() {
    use hpsoga::study::Solution;
    use hpsoga::{Hpsoga, Optimizer, Termination};
    let problem = two_drifters();
    let mut report = Hpsoga::new()
        .population(8)
        .minimize(&problem, &Termination::new().max_iterations(2), 1)
        .unwrap();
    // Hold every vertical command at zero: the flight stays in the plane.
    let layout = problem.layout();
    for v in 0..2 {
        for k in 0..3 {
            report.best_point[layout.index(v, k, 2)] = 0.0;
        }
    }
    let planar = Solution::new(&problem, "HPSOGA", 1, &report).unwrap();
    let table = Solution::table(&[planar]);
    assert!(
        table.contains("min pair (m)") && !table.contains("gamma"),
        "{table}"
    );

    let reference = FormationProblem::new(Scenario::duan2013()).unwrap();
    let report = Hpsoga::new()
        .population(8)
        .minimize(&reference, &Termination::new().max_iterations(2), 1)
        .unwrap();
    let table = Solution::table(&[Solution::new(&reference, "HPSOGA", 1, &report).unwrap()]);
    assert!(
        table.contains("min pair (km)") && table.contains("max abs gamma (rad)"),
        "{table}"
    );
}
