//! The file form of a no-fly zone (`[[no_fly_zone]]` in a scenario file).

use nalgebra::Vector3;
use serde::{Deserialize, Serialize};

use crate::error::Result;

use super::file_values::{KM, exact_km, exactly, finite, length, lengths, refuse, within_reach};
use super::zones::NoFlyZone;

#[derive(Debug, Deserialize, Serialize, Clone, Copy, PartialEq)]
#[serde(rename_all = "lowercase")]
enum Shape {
    Cylinder,
    Sphere,
}

/// A no-fly zone: a cylinder's centre is its axis's [x, y] and it covers
/// z from `z[0]` to `z[1]`; a sphere's centre is [x, y, z].
#[derive(Debug, Deserialize, Serialize)]
#[serde(deny_unknown_fields)]
pub(super) struct ZoneFile {
    shape: Shape,
    #[serde(skip_serializing_if = "Option::is_none")]
    centre_km: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    centre_m: Option<Vec<f64>>,
    #[serde(skip_serializing_if = "Option::is_none")]
    radius_km: Option<f64>,
    #[serde(skip_serializing_if = "Option::is_none")]
    radius_m: Option<f64>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    z_km: Option<[f64; 2]>,
    #[serde(
        default,
        deserialize_with = "exactly",
        skip_serializing_if = "Option::is_none"
    )]
    z_m: Option<[f64; 2]>,
}

impl ZoneFile {
    /// The zone it describes, in m; errors name the key.
    pub(super) fn zone(&self) -> Result<NoFlyZone> {
        let count = match self.shape {
            Shape::Cylinder => 2,
            Shape::Sphere => 3,
        };
        let centre = match (&self.centre_km, &self.centre_m) {
            (Some(_), Some(_)) => return Err(refuse("give centre_km or centre_m, not both")),
            (None, None) => return Err(refuse("centre_km (or centre_m) is required")),
            (Some(v), None) | (None, Some(v)) => {
                let (key, unit) = if self.centre_km.is_some() {
                    ("centre_km", KM)
                } else {
                    ("centre_m", 1.0)
                };
                if v.len() != count {
                    let (shape, what) = match self.shape {
                        Shape::Cylinder => ("cylinder", "x, y of its axis"),
                        Shape::Sphere => ("sphere", "x, y, z"),
                    };
                    return Err(refuse(format!(
                        "{key} has {} numbers; a {shape}'s has {count} ({what})",
                        v.len()
                    )));
                }
                let mut out = [0.0; 3];
                for (i, (o, &x)) in out.iter_mut().zip(v).enumerate() {
                    let key = format!("{key}[{i}]");
                    *o = within_reach(&key, x, finite(&key, x)? * unit)?;
                }
                out
            }
        };
        let radius = length("radius", self.radius_km, self.radius_m)?
            .ok_or_else(|| refuse("radius_km (or radius_m) is required"))?;
        let zone = match self.shape {
            Shape::Cylinder => {
                let z = match (self.z_km, self.z_m) {
                    (Some(_), Some(_)) => return Err(refuse("give z_km or z_m, not both")),
                    (Some(k), None) => lengths("z_km", k, KM)?,
                    (None, Some(m)) => lengths("z_m", m, 1.0)?,
                    (None, None) => {
                        return Err(refuse(
                            "z_km (or z_m) is required: the z range the cylinder covers",
                        ));
                    }
                };
                NoFlyZone::cylinder([centre[0], centre[1]], radius, (z[0], z[1]))
            }
            Shape::Sphere => {
                if self.z_km.is_some() || self.z_m.is_some() {
                    return Err(refuse("a sphere has no z range: its centre_km gives z"));
                }
                NoFlyZone::sphere(Vector3::from(centre), radius)
            }
        };
        zone.map_err(|e| refuse(e.to_string()))
    }

    /// A zone as the file writes it: km where they read back as the same
    /// metres, m otherwise.
    pub(super) fn from_zone(zone: &NoFlyZone) -> Self {
        let all_km = |v: &[f64]| v.iter().map(|&m| exact_km(m)).collect::<Option<Vec<f64>>>();
        let (shape, centre, radius, z) = match *zone {
            NoFlyZone::Cylinder { centre, radius, z } => {
                (Shape::Cylinder, centre.to_vec(), radius, Some([z.0, z.1]))
            }
            NoFlyZone::Sphere { centre, radius } => (
                Shape::Sphere,
                centre.iter().copied().collect(),
                radius,
                None,
            ),
        };
        let (centre_km, centre_m) = match all_km(&centre) {
            Some(k) => (Some(k), None),
            None => (None, Some(centre)),
        };
        let (radius_km, radius_m) = match exact_km(radius) {
            Some(k) => (Some(k), None),
            None => (None, Some(radius)),
        };
        let (z_km, z_m) = match z.map(|z| (z, all_km(&z))) {
            Some((_, Some(k))) => (Some([k[0], k[1]]), None),
            Some((z, None)) => (None, Some(z)),
            None => (None, None),
        };
        ZoneFile {
            shape,
            centre_km,
            centre_m,
            radius_km,
            radius_m,
            z_km,
            z_m,
        }
    }
}
