//! The vehicle model: the [`Vehicle`] trait and the paper's point-mass
//! aircraft, eqs. (29)-(34).

use nalgebra::{SVector, Vector3};

use crate::error::{Error, Result, check_positive};
use crate::lanes::{Mask, Real};

/// A vehicle model with `S` states and `C` controls.
///
/// Everything the formation problem needs from a vehicle: how its state
/// evolves under a control, which controls and states are allowed, and
/// where it is and how fast it moves. Implement it for your own model
/// (a quadrotor, a fixed-wing aircraft with another drag law, a ground
/// vehicle) and the scenario, the control parameterisation, the penalties
/// and the engines come for free.
///
/// The equations the simulation runs at every step ([`derivative`],
/// [`envelope_violation`], [`is_integrable`], [`position`]) are written
/// once over any [`Real`]: the problem runs them on `f64` for a single
/// evaluation and on [`Lanes`](crate::lanes::Lanes) for a batch, eight
/// decisions in SIMD lanes, with the same bits in each lane. Mark them
/// `#[inline]` so that they compile into the batch's SIMD code.
///
/// The model is time-invariant: the control is held constant over each
/// interval of the schedule, so the derivative takes no time argument, and
/// what the derivative needs of a control can be computed once per interval
/// ([`prepare`](Vehicle::prepare): the sine of a bank angle, a force that
/// depends on the control only).
///
/// [`derivative`]: Vehicle::derivative
/// [`envelope_violation`]: Vehicle::envelope_violation
/// [`is_integrable`]: Vehicle::is_integrable
/// [`position`]: Vehicle::position
///
/// ```
/// use hpsoga::formation::Vehicle;
/// use hpsoga::lanes::Real;
/// use nalgebra::{SVector, Vector3};
///
/// /// A point that flies at a commanded velocity.
/// struct Drone;
///
/// impl Vehicle<3, 3> for Drone {
///     type Control<T: Real> = SVector<T, 3>;
///     fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
///         ([-20.0; 3], [20.0; 3])
///     }
///     fn prepare<T: Real>(&self, u: &SVector<T, 3>) -> SVector<T, 3> {
///         *u
///     }
///     #[inline]
///     fn derivative<T: Real>(&self, _t: T, _x: &SVector<T, 3>, u: &SVector<T, 3>) -> SVector<T, 3> {
///         *u
///     }
///     #[inline]
///     fn envelope_violation<T: Real>(&self, _x: &SVector<T, 3>) -> T {
///         T::splat(0.0)
///     }
///     #[inline]
///     fn position<T: Real>(&self, x: &SVector<T, 3>) -> Vector3<T> {
///         *x
///     }
///     fn velocity(&self, _x: &SVector<f64, 3>, u: &SVector<f64, 3>) -> Vector3<f64> {
///         *u
///     }
/// }
/// assert_eq!(Drone.control_bounds().1, [20.0; 3]);
/// let u = Drone.prepare(&SVector::from([1.0, 2.0, 3.0]));
/// assert_eq!(Drone.derivative(0.0, &SVector::from([0.0; 3]), &u)[2], 3.0);
/// ```
pub trait Vehicle<const S: usize, const C: usize>: Sync {
    /// What [`derivative`](Vehicle::derivative) needs of a control, from
    /// [`prepare`](Vehicle::prepare). `SVector<T, C>` when nothing is
    /// worth computing ahead.
    type Control<T: Real>: Copy;

    /// Lower and upper bounds of each control.
    fn control_bounds(&self) -> ([f64; C], [f64; C]);

    /// What the derivative needs of `control`, computed once per control
    /// interval rather than at each of its right-hand-side evaluations.
    fn prepare<T: Real>(&self, control: &SVector<T, C>) -> Self::Control<T>;

    /// The state derivative at time `t` (s from the start of the
    /// manoeuvre, the same in every lane of a batch only if their interval
    /// lengths agree) under a constant (prepared) control. Models whose
    /// dynamics do not change with time (the paper's) ignore `t`; a wind
    /// that changes, a moving target or a schedule of their own read it.
    fn derivative<T: Real>(
        &self,
        t: T,
        state: &SVector<T, S>,
        control: &Self::Control<T>,
    ) -> SVector<T, S>;

    /// How far `state` lies outside the vehicle's flight envelope: zero
    /// inside, positive outside, growing with the distance (in whatever
    /// dimensionless measure suits the model).
    fn envelope_violation<T: Real>(&self, state: &SVector<T, S>) -> T;

    /// How many limits [`envelope_limits`](Vehicle::envelope_limits)
    /// writes (1 by default).
    const ENVELOPE_LIMITS: usize = 1;

    /// The controls whose reflection mirrors the vehicle's motion left for
    /// right about its heading, each with the value it is reflected about
    /// (the aircraft's bank angle, about 0): what
    /// [`FormationProblem::turn_reflections`](super::FormationProblem::turn_reflections)
    /// reflects to turn one vehicle the other way. None by default.
    const MIRRORED_CONTROLS: &'static [(usize, f64)] = &[];

    /// The envelope as signed limits `l_k(state) <= 0`, one per limit, in
    /// a normalised measure (negative inside, telling how far inside), for
    /// the constraint vector a gradient-based solver reads
    /// ([`FormationProblem`](super::FormationProblem)'s
    /// [`constraints`](crate::Problem::constraints)). `out` has
    /// [`ENVELOPE_LIMITS`](Vehicle::ENVELOPE_LIMITS) entries. The default
    /// writes [`envelope_violation`](Vehicle::envelope_violation) alone
    /// (zero inside: correct, but blind to the margin).
    #[inline]
    fn envelope_limits<T: Real>(&self, state: &SVector<T, S>, out: &mut [T]) {
        if let Some(first) = out.first_mut() {
            *first = self.envelope_violation(state);
        }
    }

    /// Whether the model can still be integrated from `state`, lane by
    /// lane. A state where it is singular (or not finite) ends the
    /// simulation with a large, finite violation. Defaults to "every
    /// component is finite".
    #[inline]
    fn is_integrable<T: Real>(&self, state: &SVector<T, S>) -> T::Mask {
        state
            .iter()
            .fold(<T::Mask as Mask>::splat(true), |ok, v| ok & v.is_finite())
    }

    /// Position in the scenario's axes, in metres.
    fn position<T: Real>(&self, state: &SVector<T, S>) -> Vector3<T>;

    /// Velocity in the scenario's axes, in metres per second, under the
    /// control being applied.
    fn velocity(&self, state: &SVector<f64, S>, control: &SVector<f64, C>) -> Vector3<f64>;

    /// The power the vehicle spends on propulsion in `state` under
    /// `control`, W, for energy objectives
    /// ([`MinimumEnergy`](super::MinimumEnergy)); `None` (the default) for
    /// a model without one.
    fn power(&self, state: &SVector<f64, S>, control: &SVector<f64, C>) -> Option<f64> {
        let _ = (state, control);
        None
    }

    /// Names of the states, for trajectories written to files.
    fn state_names(&self) -> [&'static str; S] {
        [""; S]
    }

    /// What identifies this model among others of its type (its
    /// constants), for the formation problem's
    /// [`fingerprint`](crate::Problem::fingerprint): a run resumed with a
    /// model whose constants changed is then refused. `None` (the
    /// default): the model's constants are not checked.
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        None
    }

    /// Names of the controls, for trajectories written to files.
    fn control_names(&self) -> [&'static str; C] {
        [""; C]
    }
}

/// The constants of [`PointMassAircraft`], with the reference scenario's
/// values as defaults (`docs/scenario-duan2013.md`).
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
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
/// let u = a.prepare(&Vector3::new(a.level_flight_drag(200.0), 1.0, 0.0));
/// let d = a.derivative(0.0, &level, &u);
/// assert!(d[0].abs() < 1e-12 && d[1].abs() < 1e-12 && d[2] == 0.0);
/// assert_eq!(d[3], 200.0);
/// ```
#[derive(Debug, Clone, Copy, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[cfg_attr(
    feature = "serde",
    serde(try_from = "AircraftParams", into = "AircraftParams")
)]
pub struct PointMassAircraft {
    params: AircraftParams,
    weight: f64,
    /// `1 / weight`, the same bits as the division: held so that the
    /// right-hand side does not divide for it (a scalar division there
    /// queues on the divider with the lanes' one).
    inverse_weight: f64,
}

impl Default for PointMassAircraft {
    /// The reference scenario's aircraft.
    fn default() -> Self {
        PointMassAircraft::with_weight(AircraftParams::default())
    }
}

/// Serialised as its constants, and checked again when read.
impl TryFrom<AircraftParams> for PointMassAircraft {
    type Error = Error;
    fn try_from(params: AircraftParams) -> Result<Self> {
        PointMassAircraft::new(params)
    }
}

impl From<PointMassAircraft> for AircraftParams {
    fn from(a: PointMassAircraft) -> Self {
        a.params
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
        Ok(PointMassAircraft::with_weight(params))
    }

    /// The aircraft of checked `params`, with its weight and inverse.
    fn with_weight(params: AircraftParams) -> Self {
        let weight = params.mass * params.gravity;
        PointMassAircraft {
            params,
            weight,
            inverse_weight: 1.0 / weight,
        }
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

/// A control of [`PointMassAircraft`] with what its equations need of it,
/// computed once per interval ([`Vehicle::prepare`]).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct AircraftControl<T> {
    /// Thrust T, N.
    pub thrust: T,
    /// Load factor n.
    pub load_factor: T,
    /// `n cos(phi)`, in the flight-path equation (30).
    pub n_cos_bank: T,
    /// `g n sin(phi)`, in the heading equation (31), m/s^2.
    pub g_n_sin_bank: T,
    /// `K (n W)^2 / (rho S / 2)`: the induced drag is this over `v^2`,
    /// N m^2/s^2.
    pub induced_drag_v2: T,
}

impl Vehicle<6, 3> for PointMassAircraft {
    type Control<T: Real> = AircraftControl<T>;

    /// The bank angle, about wings level: banked the other way, the
    /// aircraft turns the other way (eqs. 32-33).
    const MIRRORED_CONTROLS: &'static [(usize, f64)] = &[(2, 0.0)];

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

    #[inline(always)]
    fn prepare<T: Real>(&self, u: &SVector<T, 3>) -> AircraftControl<T> {
        let (thrust, n, phi) = (u[0], u[1], u[2]);
        let (sin_p, cos_p) = phi.sin_cos();
        let lift = n * self.weight;
        AircraftControl {
            thrust,
            load_factor: n,
            n_cos_bank: n * cos_p,
            g_n_sin_bank: T::splat(self.params.gravity) * n * sin_p,
            induced_drag_v2: T::splat(self.params.induced_drag) * lift * lift
                / (0.5 * self.params.air_density * self.params.wing_area),
        }
    }

    /// Eqs. (29)-(34), with the drag of [`drag`](PointMassAircraft::drag).
    ///
    /// One division, `1 / (v cos gamma)`: `1 / v` and `1 / W` become
    /// products with it and with a constant. That moves the last bit of
    /// some derivatives, far below RK4's truncation error; a division costs
    /// as much as the rest of the right-hand side in SIMD lanes.
    #[inline(always)]
    fn derivative<T: Real>(
        &self,
        _t: T,
        s: &SVector<T, 6>,
        u: &AircraftControl<T>,
    ) -> SVector<T, 6> {
        let p = &self.params;
        let g = T::splat(p.gravity);
        let (v, gamma, chi) = (s[0], s[1], s[2]);
        let (sin_g, cos_g) = gamma.sin_cos();
        let (sin_c, cos_c) = chi.sin_cos();
        let v_cos_g = v * cos_g;
        let over_v_cos_g = T::splat(1.0) / v_cos_g;
        let over_v = over_v_cos_g * cos_g;
        let drag = v * v * (0.5 * p.air_density * p.wing_area * p.zero_lift_drag)
            + u.induced_drag_v2 * (over_v * over_v);
        SVector::from([
            g * ((u.thrust - drag) * self.inverse_weight - sin_g),
            g * over_v * (u.n_cos_bank - cos_g),
            u.g_n_sin_bank * over_v_cos_g,
            v_cos_g * cos_c,
            v_cos_g * sin_c,
            -v * sin_g,
        ])
    }

    /// Relative excess over the envelope: `(v_min - v) / v_min` below the
    /// speed range, `(v - v_max) / v_max` above it, and
    /// `(|gamma| - gamma_max) / gamma_max` beyond the flight-path limit.
    #[inline(always)]
    fn envelope_violation<T: Real>(&self, s: &SVector<T, 6>) -> T {
        let p = &self.params;
        let (v, gamma) = (s[0], s[1].abs());
        let (lo, hi) = p.speed;
        let zero = T::splat(0.0);
        relative_excess((T::splat(lo) - v).max(zero), lo)
            + relative_excess((v - hi).max(zero), hi)
            + relative_excess((gamma - p.max_flight_path).max(zero), p.max_flight_path)
    }

    /// Least speed, greatest speed and greatest flight-path angle, each
    /// relative to its limit: `envelope_violation` is the sum of their
    /// positive parts.
    const ENVELOPE_LIMITS: usize = 3;

    #[inline(always)]
    fn envelope_limits<T: Real>(&self, s: &SVector<T, 6>, out: &mut [T]) {
        let p = &self.params;
        let (v, gamma) = (s[0], s[1].abs());
        let (lo, hi) = p.speed;
        out[0] = (T::splat(lo) - v) / lo;
        out[1] = (v - hi) / hi;
        out[2] = (gamma - p.max_flight_path) / p.max_flight_path;
    }

    /// The model is singular at v = 0 and at cos gamma = 0: integration
    /// stops below 1 m/s or beyond |gamma| = 1.5 rad.
    #[inline(always)]
    fn is_integrable<T: Real>(&self, s: &SVector<T, 6>) -> T::Mask {
        let finite = s
            .iter()
            .fold(<T::Mask as Mask>::splat(true), |ok, v| ok & v.is_finite());
        finite & s[0].gt(T::splat(1.0)) & s[1].abs().lt(T::splat(1.5))
    }

    #[inline(always)]
    fn position<T: Real>(&self, s: &SVector<T, 6>) -> Vector3<T> {
        Vector3::new(s[3], s[4], s[5])
    }

    fn velocity(&self, s: &SVector<f64, 6>, _u: &SVector<f64, 3>) -> Vector3<f64> {
        let (sin_g, cos_g) = s[1].sin_cos();
        let (sin_c, cos_c) = s[2].sin_cos();
        Vector3::new(s[0] * cos_g * cos_c, s[0] * cos_g * sin_c, -s[0] * sin_g)
    }

    /// Thrust times speed.
    fn power(&self, s: &SVector<f64, 6>, u: &SVector<f64, 3>) -> Option<f64> {
        Some(u[0] * s[0])
    }

    /// Every constant of the model.
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        let p = &self.params;
        let constants = [
            p.gravity,
            p.mass,
            p.wing_area,
            p.air_density,
            p.zero_lift_drag,
            p.induced_drag,
            p.max_thrust_to_weight,
            p.load_factor.0,
            p.load_factor.1,
            p.max_bank,
            p.speed.0,
            p.speed.1,
            p.max_flight_path,
        ];
        Some(crate::Fingerprint::new("point-mass aircraft").with_f64s("constants", &constants))
    }

    fn state_names(&self) -> [&'static str; 6] {
        ["v", "gamma", "chi", "x", "y", "z"]
    }

    fn control_names(&self) -> [&'static str; 3] {
        ["thrust", "load_factor", "bank"]
    }
}

/// `excess / limit` for a positive part `excess` (every lane at least 0,
/// or NaN) and a positive `limit`, with the bits of the division: where
/// no lane is above 0 it is `excess` itself, since 0 and -0 divided by a
/// positive number are themselves (and a NaN stays that NaN), and the
/// division is skipped. Inside the envelope that is every node: three
/// divisions per aircraft and node were 8 % of an AVX-512 batch.
#[inline(always)]
fn relative_excess<T: Real>(excess: T, limit: f64) -> T {
    if excess.gt(T::splat(0.0)).any() {
        excess / limit
    } else {
        excess
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::lanes::Lanes;
    use proptest::prelude::*;

    /// A positive part as the envelope forms it: at least 0, sometimes
    /// exactly 0 or -0 (the `max` of a negative and 0 gives +0; -0 comes
    /// in as a state component), sometimes NaN.
    fn excess() -> impl Strategy<Value = f64> {
        prop_oneof![
            Just(0.0),
            Just(-0.0),
            Just(f64::NAN),
            0.0f64..1e3,
            (0.0f64..1.0).prop_map(|x| x * f64::MIN_POSITIVE),
        ]
    }

    proptest! {
        #[test]
        fn relative_excess_has_the_divisions_bits(
            lanes in prop::array::uniform8(excess()),
            limit in 1e-3f64..1e3,
        ) {
            for &x in &lanes {
                prop_assert_eq!(relative_excess(x, limit).to_bits(), (x / limit).to_bits());
            }
            let got = relative_excess(Lanes(lanes), limit);
            for (g, x) in got.0.iter().zip(&lanes) {
                prop_assert_eq!(g.to_bits(), (x / limit).to_bits());
            }
        }
    }
}
