//! A vehicle model of one's own, reconfigured by HPSOGA: four quadrotors,
//! modelled as point masses with commanded acceleration, move from a line
//! into a square.
//!
//! ```sh
//! cargo run --release --example custom_vehicle
//! ```
//!
//! Everything but the `Vehicle` implementation comes from the crate: the
//! scenario and its checks, the control parameterisation, the penalties,
//! the engine.

use hpsoga::formation::{FormationProblem, Scenario, Vehicle};
use hpsoga::lanes::Real;
use hpsoga::nalgebra::{SVector, Vector3};
use hpsoga::{Hpsoga, Optimizer, Termination};

/// State `[x, y, z, vx, vy, vz]` (m, m/s), control `[ax, ay, az]` (m/s^2).
#[derive(Debug, Clone, Copy)]
struct Quadrotor {
    max_accel: f64,
    max_speed: f64,
}

impl Vehicle<6, 3> for Quadrotor {
    // Nothing to compute once per interval: the control is used as it is.
    type Control<T: Real> = SVector<T, 3>;

    fn control_bounds(&self) -> ([f64; 3], [f64; 3]) {
        ([-self.max_accel; 3], [self.max_accel; 3])
    }

    fn prepare<T: Real>(&self, u: &SVector<T, 3>) -> SVector<T, 3> {
        *u
    }

    // Written once over `T: Real`, the dynamics run on one decision (`f64`)
    // or on eight in SIMD lanes (`Lanes<8>`) when the engines evaluate a
    // population.
    #[inline]
    fn derivative<T: Real>(&self, _t: T, s: &SVector<T, 6>, u: &SVector<T, 3>) -> SVector<T, 6> {
        SVector::from([s[3], s[4], s[5], u[0], u[1], u[2]])
    }

    /// Relative excess over the speed limit.
    #[inline]
    fn envelope_violation<T: Real>(&self, s: &SVector<T, 6>) -> T {
        let speed = (s[3] * s[3] + s[4] * s[4] + s[5] * s[5]).sqrt();
        (speed - self.max_speed).max(T::splat(0.0)) / self.max_speed
    }

    #[inline]
    fn position<T: Real>(&self, s: &SVector<T, 6>) -> Vector3<T> {
        Vector3::new(s[0], s[1], s[2])
    }

    fn velocity(&self, s: &SVector<f64, 6>, _u: &SVector<f64, 3>) -> Vector3<f64> {
        Vector3::new(s[3], s[4], s[5])
    }

    fn state_names(&self) -> [&'static str; 6] {
        ["x", "y", "z", "vx", "vy", "vz"]
    }

    fn control_names(&self) -> [&'static str; 3] {
        ["ax", "ay", "az"]
    }
}

fn main() -> Result<(), hpsoga::Error> {
    let quad = Quadrotor {
        max_accel: 3.0,
        max_speed: 15.0,
    };
    let at_rest = |x: f64, y: f64| SVector::from([x, y, 20.0, 0.0, 0.0, 0.0]);
    // From a line along x, 20 m apart, into a 30 m square around vehicle 0.
    let scenario = Scenario::builder()
        .vehicle(quad, at_rest(0.0, 0.0), Vector3::zeros())
        .vehicle(quad, at_rest(20.0, 0.0), Vector3::new(30.0, 0.0, 0.0))
        .vehicle(quad, at_rest(40.0, 0.0), Vector3::new(30.0, 30.0, 0.0))
        .vehicle(quad, at_rest(60.0, 0.0), Vector3::new(0.0, 30.0, 0.0))
        .centre(0)
        .safety_distance(8.0)
        .communication_distance(120.0)
        .intervals(4)
        .substeps(10)
        .interval_length(0.5, 10.0)
        .solution_tolerance(1.0)
        .build()?;
    let problem = FormationProblem::new(scenario)?;

    // The default ranking, Deb's feasibility rules, needs no penalty weights.
    let engine = Hpsoga::new().population(60);
    let report = engine.minimize(&problem, &Termination::new().max_iterations(1500), 7)?;
    let a = problem.assess(&report.best_point)?;

    println!(
        "{} evaluations in {:.2} s",
        report.evaluations,
        report.elapsed.as_secs_f64()
    );
    println!("terminal time      {:.2} s", a.terminal_time_s);
    println!("RMS slot error     {:.3} m", a.rms_slot_error_m);
    println!(
        "pair distances     {:.1} to {:.1} m (D_safe 8, D_comm 120)",
        a.min_pair_distance_m, a.max_pair_distance_m
    );
    println!("top speed          {:.1} m/s (limit 15)", a.max_speed_mps);
    println!(
        "solution           {}",
        if a.is_solution { "yes" } else { "no" }
    );
    Ok(())
}
