//! Scenarios from TOML files (`docs/scenario-format.md`): positions in km,
//! everything else in SI units, the reference scenario's value for every
//! field a file leaves out.

use hpsoga::formation::{
    AircraftParams, Alignment, PointMassAircraft, RelativeAlignment, Scenario,
};
use nalgebra::{SVector, Vector3};
use serde::Deserialize;

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct File {
    name: Option<String>,
    /// 1-based, as the paper numbers its UAVs.
    centre: Option<usize>,
    safety_distance_km: Option<f64>,
    communication_distance_km: Option<f64>,
    intervals: Option<usize>,
    substeps: Option<usize>,
    interval_length_s: Option<[f64; 2]>,
    solution_tolerance_m: Option<f64>,
    aircraft: Option<Aircraft>,
    alignment: Option<AlignmentFile>,
    uav: Option<Vec<Uav>>,
}

#[derive(Debug, Deserialize, Default)]
#[serde(deny_unknown_fields)]
struct Aircraft {
    gravity_mps2: Option<f64>,
    mass_kg: Option<f64>,
    wing_area_m2: Option<f64>,
    air_density_kgpm3: Option<f64>,
    zero_lift_drag: Option<f64>,
    induced_drag: Option<f64>,
    max_thrust_to_weight: Option<f64>,
    load_factor: Option<[f64; 2]>,
    max_bank_rad: Option<f64>,
    speed_mps: Option<[f64; 2]>,
    max_flight_path_rad: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Uav {
    position_km: [f64; 3],
    slot_km: [f64; 3],
    speed_mps: Option<f64>,
    flight_path_rad: Option<f64>,
    heading_rad: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct AlignmentFile {
    relative: Option<Relative>,
    level_rad: Option<f64>,
    along_axis_rad: Option<f64>,
}

#[derive(Debug, Deserialize)]
#[serde(deny_unknown_fields)]
struct Relative {
    speed_mps: f64,
    heading_rad: f64,
    flight_path_rad: f64,
}

/// The scenario in `text`, and its name.
pub fn parse(text: &str) -> Result<(String, Scenario<PointMassAircraft, 6, 3>), String> {
    let file: File = toml::from_str(text).map_err(|e| e.to_string())?;
    let reference = Scenario::duan2013();
    let km = 1000.0;

    let d = AircraftParams::default();
    let a = file.aircraft.unwrap_or_default();
    let pair = |v: Option<[f64; 2]>, default: (f64, f64)| v.map_or(default, |[x, y]| (x, y));
    let params = AircraftParams {
        gravity: a.gravity_mps2.unwrap_or(d.gravity),
        mass: a.mass_kg.unwrap_or(d.mass),
        wing_area: a.wing_area_m2.unwrap_or(d.wing_area),
        air_density: a.air_density_kgpm3.unwrap_or(d.air_density),
        zero_lift_drag: a.zero_lift_drag.unwrap_or(d.zero_lift_drag),
        induced_drag: a.induced_drag.unwrap_or(d.induced_drag),
        max_thrust_to_weight: a.max_thrust_to_weight.unwrap_or(d.max_thrust_to_weight),
        load_factor: pair(a.load_factor, d.load_factor),
        max_bank: a.max_bank_rad.unwrap_or(d.max_bank),
        speed: pair(a.speed_mps, d.speed),
        max_flight_path: a.max_flight_path_rad.unwrap_or(d.max_flight_path),
    };
    let aircraft = PointMassAircraft::new(params).map_err(|e| format!("[aircraft]: {e}"))?;

    let mut b = Scenario::builder();
    match file.uav {
        Some(uavs) => {
            for (i, u) in uavs.iter().enumerate() {
                let [x, y, z] = u.position_km;
                let state = SVector::from([
                    u.speed_mps.unwrap_or(200.0),
                    u.flight_path_rad.unwrap_or(0.0),
                    u.heading_rad.unwrap_or(0.0),
                    x * km,
                    y * km,
                    z * km,
                ]);
                if !state.iter().all(|v| v.is_finite()) {
                    return Err(format!("uav {}: a value is not finite", i + 1));
                }
                let [sx, sy, sz] = u.slot_km;
                b = b.vehicle(aircraft, state, Vector3::new(sx, sy, sz) * km);
            }
        }
        None => {
            for (x, s) in reference.initial_states().iter().zip(reference.slots()) {
                b = b.vehicle(aircraft, *x, *s);
            }
        }
    }
    let centre = match file.centre {
        Some(0) => return Err("centre: UAVs are numbered from 1".to_string()),
        Some(c) => c - 1,
        None => reference.centre(),
    };
    b = b.centre(centre);
    if let Some(d) = file.safety_distance_km {
        b = b.safety_distance(d * km);
    }
    if let Some(d) = file.communication_distance_km {
        b = b.communication_distance(d * km);
    }
    if let Some(n) = file.intervals {
        b = b.intervals(n);
    }
    if let Some(n) = file.substeps {
        b = b.substeps(n);
    }
    if let Some([lo, hi]) = file.interval_length_s {
        b = b.interval_length(lo, hi);
    }
    if let Some(t) = file.solution_tolerance_m {
        b = b.solution_tolerance(t);
    }
    if let Some(al) = file.alignment {
        b = b.alignment(Alignment {
            relative: al.relative.map(|r| RelativeAlignment {
                speed: r.speed_mps,
                heading: r.heading_rad,
                flight_path: r.flight_path_rad,
            }),
            level: al.level_rad,
            along_axis: al.along_axis_rad,
        });
    }
    let scenario = b.build().map_err(|e| e.to_string())?;
    Ok((file.name.unwrap_or_else(|| "unnamed".to_string()), scenario))
}
