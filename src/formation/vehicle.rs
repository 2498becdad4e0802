//! The vehicle model: the [`Vehicle`] trait and the paper's point-mass
//! aircraft, eqs. (29)-(34).

use nalgebra::{SVector, Vector3};

use crate::error::{Error, Result, check_positive};

/// A vehicle model with `S` states and `C` controls.
///
/// Everything the formation problem needs from a vehicle: how its state
/// evolves under a control, which controls and states are allowed, and
/// where it is and how fast it moves. Implement it for your own model
/// (a quadrotor, a fixed-wing aircraft with another drag law, a ground
/// vehicle) and the scenario, the control parameterisation, the penalties
/// and the engines come for free.
///
/// The model is time-invariant: the control is held constant over each
/// interval of the schedule, so the derivative takes no time argument.
///
/// ```
/// use hpsoga::formation::Vehicle;
/// use nalgebra::{SVector, Vector3};
///
/// /// A point that flies at a commanded velocity.
/// struct Drone;
///
/// impl Vehicle<3, 3> for Drone {
///     fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
///         ([-20.0; 3], [20.0; 3])
///     }
///     fn derivative(&self, _x: &SVector<f64, 3>, u: &SVector<f64, 3>) -> SVector<f64, 3> {
///         *u
///     }
///     fn envelope_violation(&self, _x: &SVector<f64, 3>) -> f64 {
///         0.0
///     }
///     fn position(&self, x: &SVector<f64, 3>) -> Vector3<f64> {
///         *x
///     }
///     fn velocity(&self, _x: &SVector<f64, 3>, u: &SVector<f64, 3>) -> Vector3<f64> {
///         *u
///     }
/// }
/// assert_eq!(Drone.control_bounds().1, [20.0; 3]);
/// ```
pub trait Vehicle<const S: usize, const C: usize>: Sync {
    /// Lower and upper bounds of each control.
    fn control_bounds(&self) -> ([f64; C], [f64; C]);

    /// The state derivative under a constant control.
    fn derivative(&self, state: &SVector<f64, S>, control: &SVector<f64, C>) -> SVector<f64, S>;

    /// How far `state` lies outside the vehicle's flight envelope: zero
    /// inside, positive outside, growing with the distance (in whatever
    /// dimensionless measure suits the model).
    fn envelope_violation(&self, state: &SVector<f64, S>) -> f64;

    /// How many limits [`envelope_limits`](Vehicle::envelope_limits)
    /// writes (1 by default).
    const ENVELOPE_LIMITS: usize = 1;

    /// The envelope as signed limits `l_k(state) <= 0`, one per limit, in
    /// a normalised measure (negative inside, telling how far inside), for
    /// the constraint vector a gradient-based solver reads
    /// ([`FormationProblem`](super::FormationProblem)'s
    /// [`constraints`](crate::Problem::constraints)). `out` has
    /// [`ENVELOPE_LIMITS`](Vehicle::ENVELOPE_LIMITS) entries. The default
    /// writes [`envelope_violation`](Vehicle::envelope_violation) alone
    /// (zero inside: correct, but blind to the margin).
    fn envelope_limits(&self, state: &SVector<f64, S>, out: &mut [f64]) {
        if let Some(first) = out.first_mut() {
            *first = self.envelope_violation(state);
        }
    }

    /// Whether the model can still be integrated from `state`. A state
    /// where it is singular (or not finite) ends the simulation with a
    /// large, finite violation. Defaults to "every component is finite".
    fn is_integrable(&self, state: &SVector<f64, S>) -> bool {
        state.iter().all(|v| v.is_finite())
    }

    /// Position in the scenario's axes, in metres.
    fn position(&self, state: &SVector<f64, S>) -> Vector3<f64>;

    /// Velocity in the scenario's axes, in metres per second, under the
    /// control being applied.
    fn velocity(&self, state: &SVector<f64, S>, control: &SVector<f64, C>) -> Vector3<f64>;

    /// Names of the states, for trajectories written to files.
    fn state_names(&self) -> [&'static str; S] {
        [""; S]
    }

    /// Names of the controls, for trajectories written to files.
    fn control_names(&self) -> [&'static str; C] {
        [""; C]
    }
}

/// The constants of [`PointMassAircraft`], with the reference scenario's
/// values as defaults (`docs/scenario-duan2013.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AircraftParams {
    /// Gravity g, m/s^2 (9.80665).
    pub gravity: f64,
    /// Mass m, kg (5000).
    pub mass: f64,
    /// Wing area S, m^2 (20).
    pub wing_area: f64,
    /// Air density rho, kg/m^3, constant (1.0).
    pub air_density: f64,
    /// Zero-lift drag coefficient C_D0 (0.02).
    pub zero_lift_drag: f64,
    /// Induced drag factor K in C_D = C_D0 + K C_L^2 (0.1).
    pub induced_drag: f64,
    /// Largest thrust as a fraction of the weight (0.5).
    pub max_thrust_to_weight: f64,
    /// Load factor range (0 to 3).
    pub load_factor: (f64, f64),
    /// Largest bank angle magnitude, rad (pi / 3).
    pub max_bank: f64,
    /// Speed envelope, m/s (100 to 350).
    pub speed: (f64, f64),
    /// Largest flight-path angle magnitude, rad (1.2).
    pub max_flight_path: f64,
}

impl Default for AircraftParams {
    fn default() -> Self {
        AircraftParams {
            gravity: 9.80665,
            mass: 5000.0,
            wing_area: 20.0,
            air_density: 1.0,
            zero_lift_drag: 0.02,
            induced_drag: 0.1,
            max_thrust_to_weight: 0.5,
            load_factor: (0.0, 3.0),
            max_bank: std::f64::consts::FRAC_PI_3,
            speed: (100.0, 350.0),
            max_flight_path: 1.2,
        }
    }
}

/// The point-mass aircraft of the paper's eqs. (29)-(34), with a parabolic
/// drag polar.
///
/// State `[v, gamma, chi, x, y, z]` (speed, flight-path angle, heading,
/// position), control `[T, n, phi]` (thrust, load factor, bank angle):
///
/// ```text
/// v'     = g ((T - D) / W - sin gamma)              (29)
/// gamma' = (g / v) (n cos phi - cos gamma)          (30)
/// chi'   = g n sin phi / (v cos gamma)              (31)
/// x'     = v cos gamma cos chi                      (32)
/// y'     = v cos gamma sin chi                      (33)
/// z'     = -v sin gamma                             (34)
/// ```
///
/// with `W = m g`, `q = rho v^2 / 2` and `D = q S C_D0 + K (n W)^2 / (q S)`.
/// The sign of (34) is the paper's: a climb lowers z.
///
/// ```
/// use hpsoga::formation::{PointMassAircraft, Vehicle};
/// use nalgebra::{SVector, Vector3};
///
/// let a = PointMassAircraft::default();
/// let level = SVector::from([200.0, 0.0, 0.0, 0.0, 0.0, 2000.0]);
/// // Thrust equal to the drag of level flight at n = 1 holds everything.
/// let u = Vector3::new(a.level_flight_drag(200.0), 1.0, 0.0);
/// let d = a.derivative(&level, &u);
/// assert!(d[0].abs() < 1e-12 && d[1].abs() < 1e-12 && d[2] == 0.0);
/// assert_eq!(d[3], 200.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PointMassAircraft {
    params: AircraftParams,
    weight: f64,
}

impl Default for PointMassAircraft {
    /// The reference scenario's aircraft.
    fn default() -> Self {
        let params = AircraftParams::default();
        PointMassAircraft {
            params,
            weight: params.mass * params.gravity,
        }
    }
}

impl PointMassAircraft {
    /// An aircraft with the given constants.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a non-positive mass, wing area,
    /// density, gravity or thrust ratio, a negative drag coefficient, or an
    /// empty control or envelope range.
    pub fn new(params: AircraftParams) -> Result<Self> {
        check_positive("gravity", params.gravity)?;
        check_positive("mass", params.mass)?;
        check_positive("wing_area", params.wing_area)?;
        check_positive("air_density", params.air_density)?;
        check_positive("max_thrust_to_weight", params.max_thrust_to_weight)?;
        check_positive("max_bank", params.max_bank)?;
        check_positive("max_flight_path", params.max_flight_path)?;
        crate::error::check_non_negative("zero_lift_drag", params.zero_lift_drag)?;
        crate::error::check_non_negative("induced_drag", params.induced_drag)?;
        let (n_lo, n_hi) = params.load_factor;
        if !(n_lo.is_finite() && n_hi.is_finite() && n_lo < n_hi) {
            return Err(Error::setting(
                "load_factor",
                format!("{n_lo}..{n_hi}"),
                "a finite range with lower < upper",
            ));
        }
        let (v_lo, v_hi) = params.speed;
        if !(v_lo.is_finite() && v_hi.is_finite() && 0.0 < v_lo && v_lo < v_hi) {
            return Err(Error::setting(
                "speed",
                format!("{v_lo}..{v_hi}"),
                "a finite range with 0 < lower < upper",
            ));
        }
        if params.max_flight_path >= std::f64::consts::FRAC_PI_2 {
            return Err(Error::setting(
                "max_flight_path",
                params.max_flight_path,
                "below pi / 2, where the heading equation is singular",
            ));
        }
        Ok(PointMassAircraft {
            params,
            weight: params.mass * params.gravity,
        })
    }

    /// The constants.
    pub fn params(&self) -> &AircraftParams {
        &self.params
    }

    /// The weight W = m g, N.
    pub fn weight(&self) -> f64 {
        self.weight
    }

    /// Aerodynamic drag at speed `v` and load factor `n`, N.
    #[inline]
    pub fn drag(&self, v: f64, n: f64) -> f64 {
        let p = &self.params;
        let qs = 0.5 * p.air_density * v * v * p.wing_area;
        let lift = n * self.weight;
        qs * p.zero_lift_drag + p.induced_drag * lift * lift / qs
    }

    /// The drag of straight and level flight (n = 1) at speed `v`: the
    /// thrust that holds that speed.
    pub fn level_flight_drag(&self, v: f64) -> f64 {
        self.drag(v, 1.0)
    }
}

impl Vehicle<6, 3> for PointMassAircraft {
    fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
        let p = &self.params;
        (
            [0.0, p.load_factor.0, -p.max_bank],
            [
                p.max_thrust_to_weight * self.weight,
                p.load_factor.1,
                p.max_bank,
            ],
        )
    }

    #[inline]
    fn derivative(&self, s: &SVector<f64, 6>, u: &SVector<f64, 3>) -> SVector<f64, 6> {
        let g = self.params.gravity;
        let (v, gamma, chi) = (s[0], s[1], s[2]);
        let (thrust, n, phi) = (u[0], u[1], u[2]);
        let (sin_g, cos_g) = gamma.sin_cos();
        let (sin_c, cos_c) = chi.sin_cos();
        let (sin_p, cos_p) = phi.sin_cos();
        let drag = self.drag(v, n);
        SVector::from([
            g * ((thrust - drag) / self.weight - sin_g),
            g / v * (n * cos_p - cos_g),
            g * n * sin_p / (v * cos_g),
            v * cos_g * cos_c,
            v * cos_g * sin_c,
            -v * sin_g,
        ])
    }

    /// Relative excess over the envelope: `(v_min - v) / v_min` below the
    /// speed range, `(v - v_max) / v_max` above it, and
    /// `(|gamma| - gamma_max) / gamma_max` beyond the flight-path limit.
    #[inline]
    fn envelope_violation(&self, s: &SVector<f64, 6>) -> f64 {
        let p = &self.params;
        let (v, gamma) = (s[0], s[1].abs());
        let (lo, hi) = p.speed;
        (lo - v).max(0.0) / lo
            + (v - hi).max(0.0) / hi
            + (gamma - p.max_flight_path).max(0.0) / p.max_flight_path
    }

    /// Least speed, greatest speed and greatest flight-path angle, each
    /// relative to its limit: `envelope_violation` is the sum of their
    /// positive parts.
    const ENVELOPE_LIMITS: usize = 3;

    fn envelope_limits(&self, s: &SVector<f64, 6>, out: &mut [f64]) {
        let p = &self.params;
        let (v, gamma) = (s[0], s[1].abs());
        let (lo, hi) = p.speed;
        out[0] = (lo - v) / lo;
        out[1] = (v - hi) / hi;
        out[2] = (gamma - p.max_flight_path) / p.max_flight_path;
    }

    /// The model is singular at v = 0 and at cos gamma = 0: integration
    /// stops below 1 m/s or beyond |gamma| = 1.5 rad.
    #[inline]
    fn is_integrable(&self, s: &SVector<f64, 6>) -> bool {
        s.iter().all(|v| v.is_finite()) && s[0] > 1.0 && s[1].abs() < 1.5
    }

    fn position(&self, s: &SVector<f64, 6>) -> Vector3<f64> {
        Vector3::new(s[3], s[4], s[5])
    }

    fn velocity(&self, s: &SVector<f64, 6>, _u: &SVector<f64, 3>) -> Vector3<f64> {
        let (sin_g, cos_g) = s[1].sin_cos();
        let (sin_c, cos_c) = s[2].sin_cos();
        Vector3::new(s[0] * cos_g * cos_c, s[0] * cos_g * sin_c, -s[0] * sin_g)
    }

    fn state_names(&self) -> [&'static str; 6] {
        ["v", "gamma", "chi", "x", "y", "z"]
    }

    fn control_names(&self) -> [&'static str; 3] {
        ["thrust", "load_factor", "bank"]
    }
}
