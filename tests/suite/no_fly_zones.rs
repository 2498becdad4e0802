//! No-fly zones: the depth measure against geometry, the constraint rows
//! against the simulated nodes, the penalised sum, the batch and the
//! neighbours against single evaluations, exact derivatives, bad zones
//! refused by name, and the file form.

use hpsoga::formation::{AircraftFormation, FormationProblem, NoFlyZone, Scenario};
use hpsoga::{Evaluation, Problem};
use nalgebra::Vector3;
use proptest::prelude::*;

use crate::common::{assert_exact, climbing_flights, flights};

/// A tower across the reference fleet's paths (the reference solution
/// flies 1.8 km into it), and a sphere out of their way.
fn zones() -> [NoFlyZone; 2] {
    [
        NoFlyZone::cylinder([12e3, 35e3], 4e3, (0.0, 20e3)).unwrap(),
        NoFlyZone::sphere(Vector3::new(-30e3, -30e3, 5e3), 3e3).unwrap(),
    ]
}

fn zoned() -> AircraftFormation {
    let [a, b] = zones();
    let sc = Scenario::duan2013()
        .into_builder()
        .no_fly_zone(a)
        .no_fly_zone(b)
        .build()
        .unwrap();
    FormationProblem::new(sc).unwrap()
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|v| v.to_bits()).collect()
}

proptest! {
    /// The depth's sign is the geometry's: positive exactly inside, and
    /// its magnitude the distance to the nearest face where that is plain.
    #[test]
    fn depth_is_positive_exactly_inside(
        x in -20e3f64..20e3, y in -20e3f64..20e3, z in -20e3f64..20e3,
    ) {
        let cylinder = NoFlyZone::cylinder([1e3, -2e3], 8e3, (-5e3, 6e3)).unwrap();
        let p = Vector3::new(x, y, z);
        let rho = ((x - 1e3).powi(2) + (y + 2e3).powi(2)).sqrt();
        let inside = rho < 8e3 && z > -5e3 && z < 6e3;
        prop_assert_eq!(cylinder.depth(&p) > 0.0, inside);
        if inside {
            let nearest = (8e3 - rho).min(z + 5e3).min(6e3 - z);
            prop_assert!((cylinder.depth(&p) - nearest).abs() < 1e-9);
        }
        let sphere = NoFlyZone::sphere(Vector3::new(2e3, 0.0, -1e3), 9e3).unwrap();
        let r = ((x - 2e3).powi(2) + y * y + (z + 1e3).powi(2)).sqrt();
        prop_assert!((sphere.depth(&p) - (9e3 - r)).abs() < 1e-9);
    }
}

#[test]
fn zone_rows_are_the_deepest_node_of_each_interval() {
    let problem = zoned();
    let sc = problem.scenario();
    let layout = problem.constraint_layout();
    assert_eq!(layout.zones, 2);
    assert_eq!(layout.len(), 351 + 5 * 10 * 2);
    let (k, substeps) = (sc.intervals(), sc.substeps());
    let rows = flights::full_flights(&problem, 4, 21);
    for x in rows.chunks(problem.dimension()) {
        let mut g = vec![0.0; layout.len()];
        problem.constraints(x, &mut g, &mut []).unwrap();
        let t = problem.simulate(x).unwrap();
        for (z, zone) in sc.no_fly_zones().iter().enumerate() {
            for v in 0..5 {
                for interval in 0..k {
                    let first = if interval == 0 {
                        0
                    } else {
                        1 + interval * substeps
                    };
                    let deepest = (first..=(interval + 1) * substeps)
                        .map(|node| {
                            let s = t.state(node, v).unwrap();
                            zone.depth(&Vector3::new(s[3], s[4], s[5])) / zone.radius()
                        })
                        .fold(f64::NEG_INFINITY, f64::max);
                    assert_eq!(g[layout.zone(v, interval, z)], deepest);
                }
            }
        }
    }
}

#[test]
fn a_zone_entered_is_penalised_and_one_kept_clear_changes_nothing() {
    let problem = zoned();
    let plain = FormationProblem::new(Scenario::duan2013()).unwrap();
    let rows = flights::full_flights(&problem, 24, 4);
    let (mut entered, mut clear) = (0, 0);
    for x in rows.chunks(problem.dimension()) {
        let a = problem.assess(x).unwrap();
        let clearance = a.min_zone_clearance_m.unwrap();
        let (with, without) = (problem.evaluate(x).unwrap(), plain.evaluate(x).unwrap());
        if clearance < 0.0 {
            entered += 1;
            assert!(with.violation > without.violation);
            assert!(!a.is_solution);
        } else {
            clear += 1;
            assert_eq!(with, without);
        }
    }
    assert!(entered > 0 && clear > 0, "{entered} entered, {clear} clear");
    assert_eq!(
        plain.assess(&rows[..151]).unwrap().min_zone_clearance_m,
        None
    );
}

#[test]
fn batches_and_neighbours_give_each_decision_its_bits_alone() {
    let problem = zoned();
    let dim = problem.dimension();
    let width = problem.constraint_counts().total();
    let rows = flights::full_flights(&problem, 11, 9);
    let mut g = vec![0.0; 11 * width];
    let mut out = vec![Ok(Evaluation::WORST); 11];
    problem.evaluate_batch_with_constraints(&rows, &mut g, &mut out);
    for (i, x) in rows.chunks(dim).enumerate() {
        let mut alone = vec![0.0; width];
        assert_eq!(
            out[i],
            problem.evaluate_with_constraints(x, &mut alone, &mut [])
        );
        assert_eq!(bits(&g[i * width..(i + 1) * width]), bits(&alone));
    }
    // Neighbours of one base, each a step in one coordinate: the resumed
    // flights give the bits of flights from the start.
    let base = &rows[..dim];
    let mut points = Vec::new();
    for j in [0, 40, 77, 149, 150] {
        let mut x = base.to_vec();
        x[j] *= 1.0 + 1e-7;
        points.extend_from_slice(&x);
    }
    let count = points.len() / dim;
    let mut g = vec![0.0; count * width];
    let mut out = vec![Ok(Evaluation::WORST); count];
    problem.evaluate_neighbours_with_constraints(base, &points, &mut g, &mut out);
    for (i, x) in points.chunks(dim).enumerate() {
        let mut alone = vec![0.0; width];
        assert_eq!(
            out[i],
            problem.evaluate_with_constraints(x, &mut alone, &mut [])
        );
        assert_eq!(
            bits(&g[i * width..(i + 1) * width]),
            bits(&alone),
            "neighbour {i}"
        );
    }
}

#[test]
fn zone_rows_have_exact_derivatives() {
    let problem = zoned();
    let rows = climbing_flights(&problem, 3, 8);
    for x in rows.chunks(problem.dimension()) {
        assert_exact(&problem, x);
    }
}

#[test]
fn bad_zones_are_refused_by_name() {
    let e = NoFlyZone::cylinder([0.0, 0.0], 0.0, (0.0, 1.0)).unwrap_err();
    assert!(e.to_string().contains("radius = 0.0"), "{e}");
    let e = NoFlyZone::cylinder([0.0, 0.0], 1.0, (2.0, 1.0)).unwrap_err();
    assert!(e.to_string().contains("z from 2.0 to 1.0"), "{e}");
    let e = NoFlyZone::sphere(Vector3::new(f64::NAN, 0.0, 0.0), 1.0).unwrap_err();
    assert!(e.to_string().contains("centre x = NaN"), "{e}");
    // UAV 1 starts at (-12, 10, 2) km.
    let over = NoFlyZone::cylinder([-12e3, 11e3], 2e3, (0.0, 3e3)).unwrap();
    let e = Scenario::duan2013()
        .into_builder()
        .no_fly_zone(zones()[0])
        .no_fly_zone(over)
        .build()
        .unwrap_err();
    assert!(
        e.to_string()
            .contains("vehicle 1 starts inside no-fly zone 2"),
        "{e}"
    );
}

#[test]
fn zones_have_a_file_form_that_reads_back() {
    let text = "[[no_fly_zone]]\nshape = \"cylinder\"\ncentre_km = [12, 35]\nradius_km = 4\nz_km = [0, 20]\n\
                [[no_fly_zone]]\nshape = \"sphere\"\ncentre_km = [-30, -30, 5]\nradius_km = 3\n";
    let sc = Scenario::from_toml_str(text).unwrap();
    assert_eq!(sc.no_fly_zones(), zones());
    let back = Scenario::from_toml_str(&sc.to_toml_string().unwrap()).unwrap();
    assert_eq!(back, sc);
    let bad = |t: &str| Scenario::from_toml_str(t).unwrap_err().to_string();
    let e = bad("[[no_fly_zone]]\nshape = \"sphere\"\ncentre_km = [1, 2]\nradius_km = 1\n");
    assert!(
        e.contains("no_fly_zone 1: centre_km has 2 numbers; a sphere's has 3"),
        "{e}"
    );
    let e = bad(
        "[[no_fly_zone]]\nshape = \"sphere\"\ncentre_km = [1, 2, 3]\nradius_km = 1\nz_km = [0, 1]\n",
    );
    assert!(e.contains("a sphere has no z range"), "{e}");
    let e = bad("[[no_fly_zone]]\nshape = \"cylinder\"\ncentre_km = [1, 2]\nz_km = [0, 1]\n");
    assert!(e.contains("radius_km (or radius_m) is required"), "{e}");
    let e = bad("[[no_fly_zone]]\nshape = \"cone\"\n");
    assert!(e.contains("cone"), "{e}");
}
