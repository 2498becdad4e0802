//! No-fly zones: vertical cylinders and spheres that no vehicle may enter,
//! checked at every sub-step node as the pair distances are.

use nalgebra::Vector3;

use crate::error::{Error, Result};
use crate::lanes::Real;

use super::problem::FormationProblem;
use super::scenario::MAX_DISTANCE;
use super::vehicle::Vehicle;

/// A region no vehicle may enter at any sub-step node.
///
/// Each zone is a path constraint per vehicle and interval (after the
/// envelope's limits in the [`ConstraintLayout`](super::ConstraintLayout)):
/// the largest [`depth`](Self::depth) over the interval's nodes, relative
/// to the zone's radius, must be at most zero. In the penalised sum a
/// zone's intrusion counts as leaving the envelope, and a decision that
/// enters a zone at any node is not a solution.
///
/// ```
/// use hpsoga::formation::NoFlyZone;
/// use nalgebra::Vector3;
///
/// let tower = NoFlyZone::cylinder([30e3, 30e3], 5e3, (0.0, 12e3))?;
/// assert_eq!(tower.depth(&Vector3::new(30e3, 31e3, 5e3)), 4e3);
/// assert!(tower.depth(&Vector3::new(30e3, 40e3, 5e3)) < 0.0);
/// assert!(NoFlyZone::sphere(Vector3::zeros(), -1.0).is_err());
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(feature = "serde", serde(rename_all = "snake_case"))]
#[non_exhaustive]
pub enum NoFlyZone {
    /// A vertical cylinder: within `radius` (m) of the vertical line
    /// through `centre` (x, y in m) and with z between `z.0` and `z.1`.
    Cylinder {
        /// x and y of its axis, m.
        centre: [f64; 2],
        /// Radius, m.
        radius: f64,
        /// Lowest and highest z it covers, m (z as the scenario's axes
        /// have it: in the paper's, a climb lowers z).
        z: (f64, f64),
    },
    /// A sphere of `radius` (m) about `centre` (m).
    Sphere {
        /// Centre, m.
        centre: Vector3<f64>,
        /// Radius, m.
        radius: f64,
    },
}

impl NoFlyZone {
    /// A vertical cylinder about the vertical through `centre` (x, y),
    /// covering z from `z.0` to `z.1`, all in m.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a value that is not finite or beyond
    /// [`MAX_DISTANCE`], a radius that is not positive, or `z.0 >= z.1`.
    pub fn cylinder(centre: [f64; 2], radius: f64, z: (f64, f64)) -> Result<Self> {
        let zone = NoFlyZone::Cylinder { centre, radius, z };
        zone.validate()?;
        Ok(zone)
    }

    /// A sphere of `radius` about `centre`, in m.
    ///
    /// # Errors
    /// As [`cylinder`](Self::cylinder).
    pub fn sphere(centre: Vector3<f64>, radius: f64) -> Result<Self> {
        let zone = NoFlyZone::Sphere { centre, radius };
        zone.validate()?;
        Ok(zone)
    }

    /// The zone's radius, m: the scale of its constraint rows.
    pub fn radius(&self) -> f64 {
        match *self {
            NoFlyZone::Cylinder { radius, .. } | NoFlyZone::Sphere { radius, .. } => radius,
        }
    }

    /// How deep `p` lies inside the zone, m: positive inside (the distance
    /// to the nearest face), zero on the surface, negative outside. For a
    /// cylinder, the smallest of the distances inside the curved face, the
    /// bottom and the top; for a sphere, the radius less the distance to
    /// the centre. Continuous everywhere, smooth but where two faces meet
    /// (and on a cylinder's axis or at a sphere's centre).
    pub fn depth<T: Real>(&self, p: &Vector3<T>) -> T {
        match *self {
            NoFlyZone::Cylinder { centre, radius, z } => {
                let (dx, dy) = (p.x - T::splat(centre[0]), p.y - T::splat(centre[1]));
                let side = T::splat(radius) - (dx * dx + dy * dy).sqrt();
                let bottom = p.z - T::splat(z.0);
                let top = T::splat(z.1) - p.z;
                side.min(bottom).min(top)
            }
            NoFlyZone::Sphere { centre, radius } => {
                let (dx, dy, dz) = (
                    p.x - T::splat(centre.x),
                    p.y - T::splat(centre.y),
                    p.z - T::splat(centre.z),
                );
                T::splat(radius) - (dx * dx + dy * dy + dz * dz).sqrt()
            }
        }
    }

    /// The values to check, each finite and within reach.
    pub(crate) fn validate(&self) -> Result<()> {
        let far = |what: &str, v: f64| -> Result<()> {
            if !(v.is_finite() && v.abs() <= MAX_DISTANCE) {
                return Err(Error::setting(
                    "no-fly zone",
                    format!("{what} = {v:?}"),
                    "finite values within MAX_DISTANCE (1e9 m)",
                ));
            }
            Ok(())
        };
        let radius = self.radius();
        far("radius", radius)?;
        if radius <= 0.0 {
            return Err(Error::setting(
                "no-fly zone",
                format!("radius = {radius:?}"),
                "a positive radius",
            ));
        }
        match *self {
            NoFlyZone::Cylinder { centre, z, .. } => {
                far("centre x", centre[0])?;
                far("centre y", centre[1])?;
                far("lowest z", z.0)?;
                far("highest z", z.1)?;
                if z.0 >= z.1 {
                    return Err(Error::setting(
                        "no-fly zone",
                        format!("z from {:?} to {:?}", z.0, z.1),
                        "the lowest z below the highest",
                    ));
                }
            }
            NoFlyZone::Sphere { centre, .. } => {
                for (axis, v) in ["x", "y", "z"].iter().zip(centre.iter()) {
                    far(&format!("centre {axis}"), *v)?;
                }
            }
        }
        Ok(())
    }
}

/// The zones' constraint values at position `p`, each depth relative to
/// its zone's radius, into `out` (one per zone).
#[inline(always)]
pub(super) fn zone_limits<T: Real>(zones: &[NoFlyZone], p: &Vector3<T>, out: &mut [T]) {
    for (zone, o) in zones.iter().zip(out.iter_mut()) {
        *o = zone.depth(p) / zone.radius();
    }
}

/// How far inside the zones `p` is, relative to their radii, summed: zero
/// outside every zone.
#[inline(always)]
pub(super) fn zone_violation<T: Real>(zones: &[NoFlyZone], p: &Vector3<T>) -> T {
    let zero = T::splat(0.0);
    zones.iter().fold(zero, |acc, zone| {
        acc + (zone.depth(p) / zone.radius()).max(zero)
    })
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// The path limits per vehicle, node and interval: the envelope's,
    /// then one per no-fly zone.
    pub(super) fn path_limits(&self) -> usize {
        V::ENVELOPE_LIMITS + self.scenario.zones.len()
    }

    /// [`Assessment::min_zone_clearance_m`] of `x`: every node flown.
    pub(super) fn zone_clearance(&self, x: &[f64]) -> Option<f64> {
        let sc = &self.scenario;
        if sc.zones.is_empty() {
            return None;
        }
        let t = self.record(x);
        let mut clearance = f64::INFINITY;
        for node in 0..t.len() {
            for (state, v) in t.states_at(node)?.iter().zip(&sc.vehicles) {
                let p = v.position(state);
                for zone in &sc.zones {
                    clearance = clearance.min(-zone.depth(&p));
                }
            }
        }
        Some(clearance)
    }
}
