//! Scenario files in TOML (`docs/scenario-format.md`): positions and
//! distances in km (or m), everything else in SI units, the reference
//! scenario's value for every field a file leaves out.

use nalgebra::{SVector, Vector3};
use serde::{Deserialize, Serialize};

use crate::error::{Error, Result};

use super::assignment::SlotAssignment;
use super::file_values::{exact_km, exactly, finite, finite_all, length, point, refuse};
use super::scenario::{Alignment, RelativeAlignment, Scenario, SlotFrame};
use super::vehicle::{AircraftParams, PointMassAircraft};
use super::zone_file::ZoneFile;

#[derive(Debug, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
struct File {
    #[serde(skip_serializing_if = "Option::is_none")]
    name: Option<String>,
    /// 1-based, as the paper numbers its UAVs.
    #[serde(skip_serializing_if = "Option::is_none")]
    centre: Option<usize>,
    /// Each formation's centre, 1-based, for several formations.
    #[serde(skip_serializing_if = "Option::is_none")]
    centres: Option<Vec<usize>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    safety_distance_km: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    safety_distance_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    communication_distance_km: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    communication_distance_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    intervals: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    substeps: Option<usize>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    interval_length_s: Option<[f64; 2]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    solution_tolerance_m: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    slot_frame: Option<SlotFrame>,
    #[serde(skip_serializing_if = "Option::is_none")]
    slot_assignment: Option<SlotAssignment>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    axis: Option<[f64; 3]>,
    #[serde(skip_serializing_if = "Option::is_none")]
    aircraft: Option<Aircraft>,
    #[serde(skip_serializing_if = "Option::is_none")]
    alignment: Option<AlignmentFile>,
    #[serde(skip_serializing_if = "Option::is_none")]
    uav: Option<Vec<Uav>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    no_fly_zone: Option<Vec<ZoneFile>>,
}

#[derive(Debug, Deserialize, Serialize, Default)]
#[serde(deny_unknown_fields)]
struct Aircraft {
    gravity_mps2: Option<f64>,
    mass_kg: Option<f64>,
    wing_area_m2: Option<f64>,
    air_density_kgpm3: Option<f64>,
    zero_lift_drag: Option<f64>,
    induced_drag: Option<f64>,
    max_thrust_to_weight: Option<f64>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    load_factor: Option<[f64; 2]>,
    max_bank_rad: Option<f64>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    speed_mps: Option<[f64; 2]>,
    max_flight_path_rad: Option<f64>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct Uav {
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    position_km: Option<[f64; 3]>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    position_m: Option<[f64; 3]>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    slot_km: Option<[f64; 3]>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    slot_m: Option<[f64; 3]>,
    #[serde(rename = "type", skip_serializing_if = "Option::is_none")]
    kind: Option<String>,
    /// 1-based, for several formations.
    #[serde(skip_serializing_if = "Option::is_none")]
    formation: Option<usize>,
    #[serde(skip_serializing_if = "Option::is_none")]
    slot_type: Option<String>,
    #[serde(skip_serializing_if = "Option::is_none")]
    speed_mps: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    flight_path_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    heading_rad: Option<f64>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct AlignmentFile {
    #[serde(skip_serializing_if = "Option::is_none")]
    relative: Option<Relative>,
    #[serde(skip_serializing_if = "Option::is_none")]
    level_rad: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    along_axis_rad: Option<f64>,
}

#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
struct Relative {
    speed_mps: f64,
    heading_rad: f64,
    flight_path_rad: f64,
}

impl Scenario<PointMassAircraft, 6, 3> {
    /// A scenario of point-mass aircraft from the TOML of
    /// `docs/scenario-format.md`. Every field is optional; what the text
    /// leaves out is the reference scenario's ([`Scenario::duan2013`]), so
    /// an empty text is the reference scenario (named `"unnamed"`).
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    ///
    /// let s = Scenario::from_toml_str("name = \"wide\"\nsafety_distance_km = 4.5\n")?;
    /// assert_eq!(s.name(), "wide");
    /// assert_eq!(s.safety_distance(), 4500.0);
    /// assert_eq!(s.slots(), Scenario::duan2013().slots());
    ///
    /// let err = Scenario::from_toml_str("centre = 1\n[[uav]]\nposition_km = [0, 0, nan]\nslot_km = [0, 0, 0]\n")
    ///     .unwrap_err();
    /// assert!(err.to_string().contains("uav 1: position_km[2] = NaN is not finite"));
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Format`] naming the key (UAVs numbered from 1): a syntax
    /// error or a value of the wrong type with its line and column, an
    /// unknown key with the keys allowed, a value that is not finite, a
    /// length given both in km and in m, a missing position or slot, and
    /// every value the [`ScenarioBuilder`](super::ScenarioBuilder) or
    /// [`PointMassAircraft::new`] refuses.
    pub fn from_toml_str(text: &str) -> Result<Self> {
        let file: File = toml::from_str(text).map_err(|e| refuse(e.to_string()))?;
        let reference = Scenario::duan2013();

        let d = AircraftParams::default();
        let a = file.aircraft.unwrap_or_default();
        let scalar = |key: &str, v: Option<f64>, default: f64| -> Result<f64> {
            v.map_or(Ok(default), |v| finite(&format!("aircraft.{key}"), v))
        };
        let pair = |key: &str, v: Option<[f64; 2]>, default: (f64, f64)| -> Result<(f64, f64)> {
            v.map_or(Ok(default), |v| {
                finite_all(&format!("aircraft.{key}"), v).map(|[x, y]| (x, y))
            })
        };
        let params = AircraftParams {
            gravity: scalar("gravity_mps2", a.gravity_mps2, d.gravity)?,
            mass: scalar("mass_kg", a.mass_kg, d.mass)?,
            wing_area: scalar("wing_area_m2", a.wing_area_m2, d.wing_area)?,
            air_density: scalar("air_density_kgpm3", a.air_density_kgpm3, d.air_density)?,
            zero_lift_drag: scalar("zero_lift_drag", a.zero_lift_drag, d.zero_lift_drag)?,
            induced_drag: scalar("induced_drag", a.induced_drag, d.induced_drag)?,
            max_thrust_to_weight: scalar(
                "max_thrust_to_weight",
                a.max_thrust_to_weight,
                d.max_thrust_to_weight,
            )?,
            load_factor: pair("load_factor", a.load_factor, d.load_factor)?,
            max_bank: scalar("max_bank_rad", a.max_bank_rad, d.max_bank)?,
            speed: pair("speed_mps", a.speed_mps, d.speed)?,
            max_flight_path: scalar(
                "max_flight_path_rad",
                a.max_flight_path_rad,
                d.max_flight_path,
            )?,
        };
        let aircraft =
            PointMassAircraft::new(params).map_err(|e| refuse(format!("[aircraft]: {e}")))?;

        let mut b = Scenario::builder().name(file.name.unwrap_or_else(|| "unnamed".to_string()));
        let count = file
            .uav
            .as_ref()
            .map_or(reference.vehicle_count(), Vec::len);
        let centre = match file.centre {
            // Several formations: `centres` sets them all.
            None if file.centres.is_some() => 0,
            Some(c) if (1..=count).contains(&c) => c - 1,
            None if reference.centre() < count => reference.centre(),
            // Too few UAVs for any centre: the builder says so.
            _ if count < 2 => 0,
            c => {
                return Err(refuse(format!(
                    "centre = {} is not one of the {count} UAVs, numbered from 1{}",
                    c.unwrap_or(reference.centre() + 1),
                    if c.is_none() {
                        " (the reference scenario's centre, which the file does not set)"
                    } else {
                        ""
                    }
                )));
            }
        };
        let listed_formations: Vec<Option<usize>> =
            file.uav.iter().flatten().map(|u| u.formation).collect();
        match file.uav {
            Some(uavs) => {
                // Types: every UAV and slot typed, or none.
                let kinds: Vec<Option<&String>> = uavs.iter().map(|u| u.kind.as_ref()).collect();
                let slot_kinds: Vec<Option<&String>> =
                    uavs.iter().map(|u| u.slot_type.as_ref()).collect();
                if kinds.iter().chain(&slot_kinds).any(Option::is_some) {
                    for (key, list) in [("type", &kinds), ("slot_type", &slot_kinds)] {
                        if let Some(i) = list.iter().position(Option::is_none) {
                            return Err(refuse(format!(
                                "uav {}: {key} is missing, and other UAVs have types (a typed scenario gives every UAV a type and a slot_type)",
                                i + 1
                            )));
                        }
                    }
                    b = b
                        .vehicle_types(kinds.iter().flatten().map(|t| t.as_str()))
                        .slot_types(slot_kinds.iter().flatten().map(|t| t.as_str()));
                }
                for (i, u) in uavs.iter().enumerate() {
                    let at = |e: Error| match e {
                        Error::Format { reason, .. } => refuse(format!("uav {}: {reason}", i + 1)),
                        e => e,
                    };
                    let p = point("position", u.position_km, u.position_m).map_err(at)?;
                    let slot = point("slot", u.slot_km, u.slot_m).map_err(at)?;
                    let angle = |key: &str, v: Option<f64>, default: f64| {
                        v.map_or(Ok(default), |v| finite(key, v)).map_err(at)
                    };
                    let state = SVector::from([
                        angle("speed_mps", u.speed_mps, 200.0)?,
                        angle("flight_path_rad", u.flight_path_rad, 0.0)?,
                        angle("heading_rad", u.heading_rad, 0.0)?,
                        p.x,
                        p.y,
                        p.z,
                    ]);
                    b = b.vehicle(aircraft, state, slot);
                }
            }
            None => {
                for (x, s) in reference.initial_states().iter().zip(reference.slots()) {
                    b = b.vehicle(aircraft, *x, *s);
                }
            }
        }
        b = b.centre(centre);
        if let Some(centres) = &file.centres {
            if file.centre.is_some() {
                return Err(refuse(
                    "give centre (one formation) or centres (several), not both",
                ));
            }
            let from_1 = |what: &str, v: usize| {
                v.checked_sub(1).ok_or_else(|| {
                    refuse(format!(
                        "{what} = 0: UAVs and formations are numbered from 1"
                    ))
                })
            };
            let centres = centres
                .iter()
                .map(|&c| from_1("centres", c))
                .collect::<Result<Vec<_>>>()?;
            b = b.centres(centres);
            let formations = listed_formations
                .iter()
                .enumerate()
                .map(|(i, f)| match *f {
                    Some(f) => from_1(&format!("uav {}: formation", i + 1), f),
                    None => Err(refuse(format!(
                        "uav {}: formation is missing, and the file has centres (each UAV of several formations names its own)",
                        i + 1
                    ))),
                })
                .collect::<Result<Vec<_>>>()?;
            b = b.formations(formations);
        } else if let Some(i) = listed_formations.iter().position(Option::is_some) {
            return Err(refuse(format!(
                "uav {}: formation is given, but the file has no centres (one per formation)",
                i + 1
            )));
        }
        if let Some(d) = length(
            "safety_distance",
            file.safety_distance_km,
            file.safety_distance_m,
        )? {
            b = b.safety_distance(d);
        }
        if let Some(d) = length(
            "communication_distance",
            file.communication_distance_km,
            file.communication_distance_m,
        )? {
            b = b.communication_distance(d);
        }
        if let Some(n) = file.intervals {
            b = b.intervals(n);
        }
        if let Some(n) = file.substeps {
            b = b.substeps(n);
        }
        if let Some(range) = file.interval_length_s {
            let [lo, hi] = finite_all("interval_length_s", range)?;
            b = b.interval_length(lo, hi);
        }
        if let Some(t) = file.solution_tolerance_m {
            b = b.solution_tolerance(finite("solution_tolerance_m", t)?);
        }
        if let Some(frame) = file.slot_frame {
            b = b.slot_frame(frame);
        }
        if let Some(a) = file.slot_assignment {
            b = b.slot_assignment(a);
        }
        for (z, zone) in file.no_fly_zone.iter().flatten().enumerate() {
            let zone = zone.zone().map_err(|e| match e {
                Error::Format { reason, .. } => refuse(format!("no_fly_zone {}: {reason}", z + 1)),
                e => e,
            })?;
            b = b.no_fly_zone(zone);
        }
        if let Some(axis) = file.axis {
            b = b.axis(Vector3::from(finite_all("axis", axis)?));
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
        b.build().map_err(|e| refuse(e.to_string()))
    }

    /// The scenario in a TOML file (at most
    /// [`MAX_INPUT_BYTES`](crate::files::MAX_INPUT_BYTES)), as
    /// [`from_toml_str`](Self::from_toml_str) reads it.
    ///
    /// # Errors
    /// [`Error::File`] naming the path when it cannot be read (or is not a
    /// regular file, or is too long), and [`Error::Format`] prefixed with
    /// the path.
    pub fn from_toml_file(path: &std::path::Path) -> Result<Self> {
        let text = crate::files::read_text(path, crate::files::MAX_INPUT_BYTES)?;
        Self::from_toml_str(&text).map_err(|e| match e {
            Error::Format { what, reason } => Error::Format {
                what,
                reason: format!("{}: {reason}", path.display()),
            },
            e => e,
        })
    }

    /// The scenario as the TOML of `docs/scenario-format.md`, every field
    /// spelt out. [`from_toml_str`](Self::from_toml_str) reads it back as
    /// an equal scenario, bit for bit: lengths are written in km where a
    /// float in km reads back as the same metres, in m otherwise.
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    ///
    /// let s = Scenario::duan2013();
    /// let text = s.to_toml_string()?;
    /// assert!(text.contains("safety_distance_km = 5.0"));
    /// assert_eq!(Scenario::from_toml_str(&text)?, s);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::Format`] for a scenario the format cannot hold: vehicles
    /// with different aircraft constants (the file has one `[aircraft]`).
    pub fn to_toml_string(&self) -> Result<String> {
        let aircraft = self.vehicles[0];
        if let Some(i) = self.vehicles.iter().position(|v| *v != aircraft) {
            return Err(refuse(format!(
                "uav {}: the file format has one [aircraft] for every UAV, and this one differs from uav 1",
                i + 1
            )));
        }
        let p = aircraft.params();
        let km_or_m = |v: f64| match exact_km(v) {
            Some(k) => (Some(k), None),
            None => (None, Some(v)),
        };
        let point_km_or_m = |v: &Vector3<f64>| {
            let k = [exact_km(v.x), exact_km(v.y), exact_km(v.z)];
            match k {
                [Some(x), Some(y), Some(z)] => (Some([x, y, z]), None),
                _ => (None, Some([v.x, v.y, v.z])),
            }
        };
        let (safety_distance_km, safety_distance_m) = km_or_m(self.safety_distance);
        let (communication_distance_km, communication_distance_m) =
            km_or_m(self.communication_distance);
        let several = self.plan.centres.len() > 1;
        let uav = self
            .initial
            .iter()
            .zip(&self.slots)
            .enumerate()
            .map(|(i, (x, s))| {
                let (position_km, position_m) = point_km_or_m(&Vector3::new(x[3], x[4], x[5]));
                let (slot_km, slot_m) = point_km_or_m(s);
                Uav {
                    position_km,
                    position_m,
                    slot_km,
                    slot_m,
                    kind: self.vehicle_types.get(i).cloned(),
                    formation: several.then(|| self.plan.formation_of[i] + 1),
                    slot_type: self.slot_types.get(i).cloned(),
                    speed_mps: Some(x[0]),
                    flight_path_rad: Some(x[1]),
                    heading_rad: Some(x[2]),
                }
            })
            .collect();
        let al = &self.alignment;
        let file = File {
            name: Some(self.name.clone()),
            centre: (!several).then_some(self.centre + 1),
            centres: several.then(|| self.plan.centres.iter().map(|c| c + 1).collect()),
            safety_distance_km,
            safety_distance_m,
            communication_distance_km,
            communication_distance_m,
            intervals: Some(self.intervals),
            substeps: Some(self.substeps),
            interval_length_s: Some([self.interval_length.0, self.interval_length.1]),
            solution_tolerance_m: Some(self.solution_tolerance),
            slot_frame: Some(self.slot_frame),
            slot_assignment: (self.slot_assignment != SlotAssignment::Listed)
                .then_some(self.slot_assignment),
            axis: self.axis_given.map(|a| [a.x, a.y, a.z]),
            aircraft: Some(Aircraft {
                gravity_mps2: Some(p.gravity),
                mass_kg: Some(p.mass),
                wing_area_m2: Some(p.wing_area),
                air_density_kgpm3: Some(p.air_density),
                zero_lift_drag: Some(p.zero_lift_drag),
                induced_drag: Some(p.induced_drag),
                max_thrust_to_weight: Some(p.max_thrust_to_weight),
                load_factor: Some([p.load_factor.0, p.load_factor.1]),
                max_bank_rad: Some(p.max_bank),
                speed_mps: Some([p.speed.0, p.speed.1]),
                max_flight_path_rad: Some(p.max_flight_path),
            }),
            alignment: (!al.is_off()).then(|| AlignmentFile {
                relative: al.relative.map(|r| Relative {
                    speed_mps: r.speed,
                    heading_rad: r.heading,
                    flight_path_rad: r.flight_path,
                }),
                level_rad: al.level,
                along_axis_rad: al.along_axis,
            }),
            uav: Some(uav),
            no_fly_zone: (!self.zones.is_empty())
                .then(|| self.zones.iter().map(ZoneFile::from_zone).collect()),
        };
        let text = toml::to_string(&file).map_err(|e| refuse(e.to_string()))?;
        Ok(text)
    }
}
