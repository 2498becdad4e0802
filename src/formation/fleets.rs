//! Generated scenarios of any size, for measuring how the problem and the
//! engines grow with the fleet.

use nalgebra::{SVector, Vector3};

use crate::error::{Error, Result};

use super::scenario::{MAX_VEHICLES, Scenario};
use super::vehicle::PointMassAircraft;

/// Lateral spacing of the line abreast and of the wedge, m.
const LATERAL: f64 = 6000.0;
/// How far behind the rank ahead each rank of the wedge flies, m.
const AFT: f64 = 1500.0;

impl Scenario<PointMassAircraft, 6, 3> {
    /// `n` of the reference scenario's aircraft in a line abreast, 6 km
    /// apart at z = 5 km, 200 m/s, level, heading +x, reconfiguring into a
    /// wedge around the middle one: the aircraft `k` places to its side
    /// takes the slot 1.5 |k| km behind it and 6 k km to the side, so that
    /// no two paths need cross. D_safe is the reference's 5 km (neighbours
    /// in the wedge are 6.2 km apart); D_comm is 10 % over the line's width
    /// (at least the reference's 45 km), which the start must meet. The
    /// rest is the reference scenario's: 10 intervals of 1 to 60 s, 20 RK4
    /// sub-steps, 100 m RMS slot error. Named `"line_to_wedge_<n>"`.
    ///
    /// ```
    /// use hpsoga::formation::Scenario;
    ///
    /// let s = Scenario::line_to_wedge(40)?;
    /// assert_eq!((s.vehicle_count(), s.centre()), (40, 20));
    /// assert_eq!(s.decision_length(), 40 * 10 * 3 + 1);
    /// assert!(s.communication_distance() > 39.0 * 6000.0);
    /// assert!(Scenario::line_to_wedge(1).is_err());
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for fewer than 2 or more than
    /// [`MAX_VEHICLES`] aircraft.
    pub fn line_to_wedge(n: usize) -> Result<Self> {
        if !(2..=MAX_VEHICLES).contains(&n) {
            return Err(Error::setting("aircraft", n, "from 2 to MAX_VEHICLES (64)"));
        }
        let centre = n / 2;
        let aircraft = PointMassAircraft::default();
        let width = (n - 1) as f64 * LATERAL;
        let mut b = Scenario::builder()
            .name(format!("line_to_wedge_{n}"))
            .communication_distance((1.1 * width).max(45e3));
        for i in 0..n {
            let k = i as f64 - centre as f64;
            let start = SVector::from([200.0, 0.0, 0.0, 0.0, k * LATERAL, 5000.0]);
            let slot = Vector3::new(-k.abs() * AFT, k * LATERAL, 0.0);
            b = b.vehicle(aircraft, start, slot);
        }
        b.centre(centre).build()
    }
}
