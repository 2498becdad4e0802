//! The formation-reconfiguration problem as a [`Problem`]: simulate a
//! decision vector, and weigh its terminal error and its path constraints
//! into the penalised objective of eq. (22).

use nalgebra::SVector;

use crate::error::{Error, Result, check_non_negative};
use crate::lanes::Simd;
use crate::problem::{
    Bounds, ConstraintCounts, Evaluation, EvaluationFailure, EvaluationResult, Problem,
};

use super::assignment::SlotAssignment;
use super::batch::Quiet;
use super::cptd::DecisionLayout;
use super::dispatch::Batch;
use super::objective::{MinimumTime, Objective, ObjectiveInputs};
use super::scenario::Scenario;
use super::trajectory::{Flown, Trajectory};
use super::vehicle::{PointMassAircraft, Vehicle};

use super::assessment::{
    ABORT_VIOLATION, Assessment, ConstraintLayout, Outcome, PathMeasure, Penalties, Violations,
};

/// The formation-reconfiguration problem of the paper, for any
/// [`Vehicle`]: a [`Problem`] over the decision vector of eq. (21).
///
/// One evaluation simulates every vehicle with RK4 at the scenario's
/// sub-steps, checks every pair distance and every vehicle's envelope at
/// every sub-step node, and returns the [`Objective`] (minimum time,
/// eq. 17, by default) and the violation
///
/// ```text
/// sigma* max(0, g1 - N tol^2) + sigma_ij (safety) + sigma*_ij (communication)
///     + envelope + alignment
/// ```
///
/// so that `objective + violation` is eq. (22) (with tolerance 0, the
/// paper's reading, exactly). With the terminal tolerance equal to the
/// scenario's solution tolerance (the default) the violation is zero
/// exactly when the decision is a solution, so Deb's feasibility rules mean
/// "a solution beats a non-solution". One evaluation allocates nothing
/// for a vehicle of up to about a dozen states (the point-mass aircraft
/// has 6); a larger model's buffers go on the heap rather than grow the
/// evaluating thread's stack. Populations are evaluated eight at a time in
/// SIMD lanes ([`Problem::evaluate_batch`]), each decision with the bits
/// it gets alone (`docs/measurements/performance.md`).
///
/// ```
/// use hpsoga::Problem;
/// use hpsoga::formation::{FormationProblem, Scenario};
///
/// let problem = FormationProblem::new(Scenario::duan2013())?;
/// assert_eq!(problem.dimension(), 151);
/// let x: Vec<f64> = problem
///     .bounds()
///     .lower()
///     .iter()
///     .zip(problem.bounds().upper())
///     .map(|(lo, hi)| 0.5 * (lo + hi))
///     .collect();
/// let a = problem.assess(&x)?;
/// assert_eq!(a.terminal_time_s, 10.0 * 30.5);
/// assert!(!a.is_solution);
/// # Ok::<(), hpsoga::Error>(())
/// ```
pub struct FormationProblem<V, const S: usize, const C: usize> {
    pub(super) scenario: Scenario<V, S, C>,
    pub(super) layout: DecisionLayout,
    pub(super) bounds: Bounds,
    pub(super) objective: Box<dyn Objective>,
    pub(super) penalties: Penalties,
    pub(super) path_measure: PathMeasure,
    pub(super) terminal_tolerance: f64,
    pub(super) control_scale: [f64; C],
    pub(super) simd: Simd,
}

/// The reference problem's type: point-mass aircraft.
pub type AircraftFormation = FormationProblem<PointMassAircraft, 6, 3>;

impl<V, const S: usize, const C: usize> std::fmt::Debug for FormationProblem<V, S, C> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("FormationProblem")
            .field("vehicles", &self.scenario.vehicles.len())
            .field("decision_length", &self.layout.len())
            .field("objective", &self.objective.name())
            .field("penalties", &self.penalties)
            .field("path_measure", &self.path_measure)
            .field("terminal_tolerance", &self.terminal_tolerance)
            .field("simd", &self.simd)
            .finish()
    }
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> FormationProblem<V, S, C> {
    /// The problem of a scenario, minimising time, with the default
    /// penalties and the scenario's solution tolerance as terminal
    /// tolerance.
    ///
    /// # Errors
    /// [`Error::EmptyInterval`] or [`Error::NonFiniteBound`] when a vehicle
    /// reports control bounds that are empty or not finite (all vehicles'
    /// bounds must agree: the decision box is one box).
    pub fn new(scenario: Scenario<V, S, C>) -> Result<Self> {
        let layout = DecisionLayout::new(scenario.vehicles.len(), scenario.intervals, C)?;
        let (lo, hi) = scenario.vehicles[0].control_bounds();
        for (i, v) in scenario.vehicles.iter().enumerate().skip(1) {
            if v.control_bounds() != (lo, hi) {
                return Err(Error::setting(
                    "control bounds",
                    format!("vehicle {}", i + 1),
                    "the same control bounds for every vehicle",
                ));
            }
        }
        let bounds = layout.bounds(&lo, &hi, scenario.interval_length)?;
        let mut control_scale = [1.0; C];
        for (k, s) in control_scale.iter_mut().enumerate() {
            *s = lo[k].abs().max(hi[k].abs());
        }
        let terminal_tolerance = scenario.solution_tolerance;
        Ok(FormationProblem {
            scenario,
            layout,
            bounds,
            objective: Box::new(MinimumTime),
            penalties: Penalties::default(),
            path_measure: PathMeasure::default(),
            terminal_tolerance,
            control_scale,
            simd: Simd::detected(),
        })
    }

    /// Minimise this objective instead of time.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for an objective that needs the vehicles'
    /// power ([`Objective::needs_power`]) when the vehicle model has none
    /// ([`Vehicle::power`]).
    pub fn with_objective(mut self, objective: impl Objective + 'static) -> Result<Self> {
        let has_power = self.scenario.vehicles[0]
            .power(&self.scenario.initial[0], &SVector::zeros())
            .is_some();
        if objective.needs_power() && !has_power {
            return Err(Error::setting(
                "objective",
                objective.name(),
                "an objective the vehicle model can give (it has no power: Vehicle::power)",
            ));
        }
        self.objective = Box::new(objective);
        Ok(self)
    }

    /// Weigh the violations with these coefficients.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a coefficient that is not finite and
    /// positive.
    pub fn with_penalties(mut self, penalties: Penalties) -> Result<Self> {
        penalties.validate()?;
        self.penalties = penalties;
        Ok(self)
    }

    /// Measure path violations this way.
    #[must_use]
    pub fn with_path_measure(mut self, measure: PathMeasure) -> Self {
        self.path_measure = measure;
        self
    }

    /// The RMS slot error, m, up to which the terminal constraint counts as
    /// met. 0 is the paper's reading (any error is penalised); the default is
    /// the scenario's solution tolerance.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] for a negative or non-finite tolerance.
    pub fn with_terminal_tolerance(mut self, metres: f64) -> Result<Self> {
        check_non_negative("terminal tolerance", metres)?;
        self.terminal_tolerance = metres;
        Ok(self)
    }

    /// Run batches ([`Problem::evaluate_batch`]) on this instruction set
    /// instead of the fastest the CPU has ([`Simd::detected`], the
    /// default). Every level gives the same bits; this is for measuring
    /// them.
    ///
    /// ```
    /// use hpsoga::formation::{FormationProblem, Scenario};
    /// use hpsoga::lanes::Simd;
    ///
    /// let problem = FormationProblem::new(Scenario::duan2013())?.with_simd(Simd::Portable)?;
    /// assert_eq!(problem.simd(), Simd::Portable);
    /// # Ok::<(), hpsoga::Error>(())
    /// ```
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] when this CPU lacks the level.
    pub fn with_simd(mut self, simd: Simd) -> Result<Self> {
        if !simd.is_available() {
            return Err(Error::setting(
                "simd",
                simd,
                "an instruction set this CPU has (Simd::available())",
            ));
        }
        self.simd = simd;
        Ok(self)
    }

    /// The instruction set batches run on.
    pub fn simd(&self) -> Simd {
        self.simd
    }

    /// After a batch of the first `rows` rows: each of them that is not a
    /// decision within bounds gets the failure [`evaluate`](Problem::evaluate)
    /// gives it, and the results past `rows` (their buffer was short) get
    /// `short`.
    fn refuse_bad_rows(
        &self,
        points: &[f64],
        rows: usize,
        out: &mut [EvaluationResult],
        short: &str,
    ) {
        let dim = self.layout.len();
        for (x, slot) in points.chunks_exact(dim).zip(out[..rows].iter_mut()) {
            if let Err(e) = self.check_decision(x) {
                *slot = Err(EvaluationFailure::new(e.to_string()));
            }
        }
        for slot in &mut out[rows..] {
            *slot = Err(EvaluationFailure::new(short));
        }
    }

    /// The rows of a batch one at a time on `f64`, with the bits of the
    /// batch path (the same simulation).
    pub(super) fn one_by_one(
        &self,
        points: &[f64],
        mut constraints: Option<&mut [f64]>,
        out: &mut [EvaluationResult],
    ) {
        let (dim, width) = (self.layout.len(), self.constraint_layout().len());
        for (r, (x, slot)) in points.chunks_exact(dim).zip(out.iter_mut()).enumerate() {
            let o = match constraints.as_deref_mut() {
                Some(g) => self.simulate_constraints(x, &mut g[r * width..(r + 1) * width]),
                None => self.simulate_with::<false>(x, &mut Quiet),
            };
            *slot = Ok(self.evaluation(x, &o));
        }
    }

    /// The scenario.
    pub fn scenario(&self) -> &Scenario<V, S, C> {
        &self.scenario
    }

    /// The layout of the decision vector.
    pub fn layout(&self) -> DecisionLayout {
        self.layout
    }

    /// The penalty coefficients.
    pub fn penalties(&self) -> &Penalties {
        &self.penalties
    }

    /// The objective.
    pub fn objective(&self) -> &dyn Objective {
        self.objective.as_ref()
    }

    /// Where each constraint of [`constraints`](Problem::constraints) sits.
    pub fn constraint_layout(&self) -> ConstraintLayout {
        ConstraintLayout {
            intervals: self.scenario.intervals,
            vehicles: self.scenario.vehicles.len(),
            envelope_limits: V::ENVELOPE_LIMITS,
            zones: self.scenario.zones.len(),
            alignment: !self.scenario.alignment.is_off(),
        }
    }

    /// Fills the constraint vector of [`ConstraintLayout`] and returns what
    /// the same simulation measured; a simulation that stopped early fills
    /// it with NaN.
    fn write_constraints(
        &self,
        x: &[f64],
        g: &mut [f64],
    ) -> std::result::Result<Outcome, EvaluationFailure> {
        self.check_decision(x)
            .map_err(|e| EvaluationFailure::new(e.to_string()))?;
        let layout = self.constraint_layout();
        if g.len() != layout.len() {
            return Err(EvaluationFailure::new(format!(
                "constraint vector of length {}, expected {}",
                g.len(),
                layout.len()
            )));
        }
        Ok(self.simulate_constraints(x, g))
    }

    /// Checks a decision vector: its length, finite values, within bounds.
    ///
    /// # Errors
    /// [`Error::LengthMismatch`], [`Error::NonFiniteInput`] or
    /// [`Error::OutOfBounds`], each naming the entry.
    pub fn check_decision(&self, x: &[f64]) -> Result<()> {
        if x.len() != self.layout.len() {
            return Err(Error::LengthMismatch {
                what: "decision vector",
                actual: x.len(),
                expected: self.layout.len(),
            });
        }
        // Every row of every batch passes here: one pass without early
        // exits (which vectorises) says whether any entry is bad, and only
        // then the loop below finds the first to name.
        let (lower, upper) = (self.bounds.lower(), self.bounds.upper());
        let fine = (x.iter().zip(lower).zip(upper)).fold(true, |fine, ((v, l), u)| {
            fine & v.is_finite() & (v >= l) & (v <= u)
        });
        if fine {
            return Ok(());
        }
        for (index, (&value, (&lower, &upper))) in x
            .iter()
            .zip(self.bounds.lower().iter().zip(self.bounds.upper()))
            .enumerate()
        {
            if !value.is_finite() {
                return Err(Error::NonFiniteInput {
                    what: "decision vector",
                    index,
                    value,
                });
            }
            if value < lower || value > upper {
                return Err(Error::OutOfBounds {
                    what: "decision vector",
                    index,
                    value,
                    lower,
                    upper,
                });
            }
        }
        Ok(())
    }

    /// Everything about one decision: terminal time, RMS slot error, the
    /// distance, speed and flight-path extremes, each violation, and
    /// whether it is a solution.
    ///
    /// # Errors
    /// As [`check_decision`](Self::check_decision).
    pub fn assess(&self, x: &[f64]) -> Result<Assessment> {
        self.check_decision(x)?;
        let o = self.simulate_with::<true>(x, &mut Quiet);
        Ok(self.assessment(x, &o))
    }

    /// The trajectory of one decision at every sub-step node: times, states
    /// and controls, for plots and export.
    ///
    /// # Errors
    /// As [`check_decision`](Self::check_decision).
    pub fn simulate(&self, x: &[f64]) -> Result<Trajectory<S, C>> {
        self.check_decision(x)?;
        Ok(self.record(x))
    }

    /// The trajectory of a decision already checked.
    pub(super) fn record(&self, x: &[f64]) -> Trajectory<S, C> {
        let n = self.scenario.vehicles.len();
        let nodes = self.scenario.intervals * self.scenario.substeps + 1;
        let mut traj = Trajectory::with_capacity(n, nodes);
        let o = self.simulate_with::<false>(
            x,
            &mut |t: f64, states: &[SVector<f64, S>], controls: &[SVector<f64, C>]| {
                traj.push(t, states, controls);
            },
        );
        traj.aborted_at = o.aborted_at;
        traj
    }

    fn assessment(&self, x: &[f64], o: &Outcome) -> Assessment {
        let n = self.scenario.vehicles.len() as f64;
        let violations = self.violations(o);
        Assessment {
            terminal_time_s: o.terminal_time,
            rms_slot_error_m: (o.g1 / n).sqrt(),
            min_pair_distance_m: o.min_d2.sqrt(),
            max_pair_distance_m: o.max_d2.sqrt(),
            min_speed_mps: o.min_speed,
            max_speed_mps: o.max_speed,
            max_abs_flight_path_rad: o.max_abs_gamma,
            min_zone_clearance_m: self.zone_clearance(x),
            control_effort: o.effort,
            violations,
            evaluation: self.evaluation(x, o),
            is_solution: o.g1 <= n * self.scenario.solution_tolerance.powi(2)
                && violations.safety == 0.0
                && violations.communication == 0.0
                && violations.envelope == 0.0
                && violations.alignment == 0.0
                && violations.aborted_at.is_none(),
        }
    }

    fn violations(&self, o: &Outcome) -> Violations {
        let n = self.scenario.vehicles.len() as f64;
        Violations {
            terminal: (o.g1 - n * self.terminal_tolerance.powi(2)).max(0.0),
            safety: o.safety,
            communication: o.communication,
            envelope: o.envelope,
            alignment: o.alignment,
            aborted_at: o.aborted_at,
        }
    }

    pub(super) fn evaluation(&self, x: &[f64], o: &Outcome) -> Evaluation {
        let v = self.violations(o);
        let p = &self.penalties;
        let mut violation = p.terminal * v.terminal
            + p.safety * v.safety
            + p.communication * v.communication
            + p.envelope * v.envelope
            + p.alignment * v.alignment;
        if let Some(t) = v.aborted_at {
            let remaining = 1.0 - (t / o.terminal_time).clamp(0.0, 1.0);
            violation += ABORT_VIOLATION * (1.0 + remaining);
        }
        if !violation.is_finite() {
            // A simulation that diverged without being caught: still finite.
            violation = 4.0 * ABORT_VIOLATION;
        }
        let mut inputs = ObjectiveInputs::new(o.terminal_time, o.effort, x);
        let objective = if self.objective.needs_nodes() {
            let trajectory = self.record(x);
            let flown = Flown {
                trajectory: &trajectory,
                vehicles: &self.scenario.vehicles,
            };
            inputs.nodes = Some(&flown);
            self.objective.value(&inputs)
        } else {
            self.objective.value(&inputs)
        };
        Evaluation::new(objective, violation)
    }
}

impl<V: Vehicle<S, C>, const S: usize, const C: usize> Problem for FormationProblem<V, S, C> {
    fn bounds(&self) -> &Bounds {
        &self.bounds
    }

    /// Every value an evaluation depends on, a part each: each vehicle's
    /// start (and its model's constants, where the model gives them), the
    /// slots and their frame, the distances, the discretisation, the
    /// objective, the penalties and the tolerances; the slot assignment,
    /// types, formations and no-fly zones where there are any. Not the scenario's
    /// name, nor the instruction set, which change no result.
    fn fingerprint(&self) -> Option<crate::Fingerprint> {
        let sc = &self.scenario;
        let mut f = crate::Fingerprint::new("formation reconfiguration");
        for (i, (start, vehicle)) in sc.initial.iter().zip(&sc.vehicles).enumerate() {
            f = f.with_f64s(format!("start of vehicle {}", i + 1), start.as_slice());
            if let Some(model) = vehicle.fingerprint() {
                f = f.with_parts_of(&format!("model of vehicle {}", i + 1), &model);
            }
        }
        let slots: Vec<f64> = sc.slots.iter().flat_map(|s| s.iter().copied()).collect();
        let axis = sc.axis.as_slice();
        let objective = match self.objective.time_effort_weights() {
            Some((a, b)) => format!("{} {:?} {:?}", self.objective.name(), a, b),
            None => self.objective.name().to_string(),
        };
        let sizes = [sc.centre, sc.intervals, sc.substeps].map(|n| n as u64);
        let f = f
            .with_f64s("slots", &slots)
            .with_text("slot frame", &format!("{:?}", sc.slot_frame))
            .with_text("alignment", &format!("{:?} {axis:?}", sc.alignment))
            .with_f64s(
                "safety and communication distances",
                &[sc.safety_distance, sc.communication_distance],
            )
            .with_u64s("centre, intervals and sub-steps", &sizes)
            .with_f64s(
                "interval length bounds",
                &[sc.interval_length.0, sc.interval_length.1],
            )
            .with_f64s("solution tolerance", &[sc.solution_tolerance])
            .with_text("objective", &objective)
            .with_text("penalties", &format!("{:?}", self.penalties))
            .with_text("path measure", &format!("{:?}", self.path_measure))
            .with_f64s("terminal tolerance", &[self.terminal_tolerance])
            .with_f64s("control scale", &self.control_scale);
        // Parts that only scenarios using them have, so that every other
        // scenario keeps the identity it had before they existed.
        let f = if sc.slot_assignment == SlotAssignment::Listed && sc.vehicle_types.is_empty() {
            f
        } else {
            f.with_text(
                "slot assignment and types",
                &format!(
                    "{:?} {:?} {:?}",
                    sc.slot_assignment, sc.vehicle_types, sc.slot_types
                ),
            )
        };
        let f = if sc.plan.centres.len() == 1 {
            f
        } else {
            let formations: Vec<u64> = sc.plan.formation_of.iter().map(|&k| k as u64).collect();
            let centres: Vec<u64> = sc.plan.centres.iter().map(|&c| c as u64).collect();
            f.with_u64s("formations", &formations)
                .with_u64s("centres", &centres)
        };
        let f = if sc.zones.is_empty() {
            f
        } else {
            f.with_text("no-fly zones", &format!("{:?}", sc.zones))
        };
        Some(f)
    }

    /// A decision of the wrong length, with a value that is not finite or
    /// out of bounds (a negative interval length would fly backwards in
    /// time) is a failure naming the entry.
    fn evaluate(&self, x: &[f64]) -> EvaluationResult {
        self.check_decision(x)
            .map_err(|e| EvaluationFailure::new(e.to_string()))?;
        let o = self.simulate_with::<false>(x, &mut Quiet);
        Ok(self.evaluation(x, &o))
    }

    /// Eight decisions at a time in SIMD lanes, on the instruction set of
    /// [`simd`](FormationProblem::simd): each gets the bits
    /// [`evaluate`](Problem::evaluate) gives it.
    fn evaluate_batch(&self, points: &[f64], out: &mut [EvaluationResult]) {
        let dim = self.layout.len();
        let rows = out.len().min(points.len() / dim);
        self.batch(Batch::Rows {
            points: &points[..rows * dim],
            constraints: None,
            out: &mut out[..rows],
        });
        self.refuse_bad_rows(points, rows, out, "points buffer too short");
    }

    /// The constraints one by one, as [`ConstraintLayout`] orders them.
    /// The Jacobian's pattern when the problem offers exact derivatives
    /// (its objective a sum of time and effort, slots in the world frame,
    /// no alignment): see `docs/local-search.md`.
    fn derivative_pattern(&self) -> Option<crate::Sparsity> {
        self.offers_derivatives().then(|| self.jacobian_pattern())
    }

    /// Exact derivatives by forward-mode differentiation through the RK4
    /// flight, one vehicle at a time (see [`DIRECTIONS`](super::DIRECTIONS)).
    fn derivatives(
        &self,
        x: &[f64],
        gradient: &mut [f64],
        jacobian: &mut [f64],
    ) -> std::result::Result<(), EvaluationFailure> {
        self.exact_derivatives(x, gradient, jacobian)
    }

    fn constraint_counts(&self) -> ConstraintCounts {
        ConstraintCounts::new(self.constraint_layout().len(), 0)
    }

    /// Fills the constraint vector of [`ConstraintLayout`]; a decision that
    /// is out of bounds, or whose simulation stops early, is a failure.
    fn constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        _equality: &mut [f64],
    ) -> std::result::Result<(), EvaluationFailure> {
        let o = self.write_constraints(x, inequality)?;
        match o.aborted_at {
            Some(t) => Err(EvaluationFailure::new(format!(
                "the simulation stopped at t = {t} s: the model went singular"
            ))),
            None => Ok(()),
        }
    }

    /// Eight decisions at a time in SIMD lanes, as
    /// [`evaluate_batch`](Problem::evaluate_batch); each gets the bits
    /// [`evaluate_with_constraints`](Problem::evaluate_with_constraints)
    /// gives it, a decision out of bounds its failure.
    fn evaluate_batch_with_constraints(
        &self,
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        let (dim, width) = (self.layout.len(), self.constraint_layout().len());
        let rows = out
            .len()
            .min(points.len() / dim)
            .min(constraints.len() / width);
        self.batch(Batch::Rows {
            points: &points[..rows * dim],
            constraints: Some(&mut constraints[..rows * width]),
            out: &mut out[..rows],
        });
        self.refuse_bad_rows(points, rows, out, "constraint buffer too short");
    }

    /// As [`evaluate_batch_with_constraints`](Problem::evaluate_batch_with_constraints),
    /// with the same bits, at a fraction of the work for rows that differ
    /// from `base` in one control coordinate: `base` is flown once, and
    /// such a row integrates only that coordinate's vehicle, from that
    /// coordinate's interval on, the other vehicles following `base`'s
    /// flight (the vehicles' dynamics do not act on each other). Rows
    /// that move the interval length, or more than one coordinate, fly in
    /// full, as does every row when `base` is not a decision within bounds
    /// or its flight stops early.
    fn evaluate_neighbours_with_constraints(
        &self,
        base: &[f64],
        points: &[f64],
        constraints: &mut [f64],
        out: &mut [EvaluationResult],
    ) {
        if self.check_decision(base).is_err() {
            return self.evaluate_batch_with_constraints(points, constraints, out);
        }
        let (dim, width) = (self.layout.len(), self.constraint_layout().len());
        let rows = out
            .len()
            .min(points.len() / dim)
            .min(constraints.len() / width);
        self.batch(Batch::Neighbours {
            base,
            points: &points[..rows * dim],
            constraints: &mut constraints[..rows * width],
            out: &mut out[..rows],
        });
        self.refuse_bad_rows(points, rows, out, "constraint buffer too short");
    }

    /// One simulation for both. A simulation that stops early gives the
    /// evaluation [`evaluate`](Problem::evaluate) gives it and NaN
    /// constraints.
    fn evaluate_with_constraints(
        &self,
        x: &[f64],
        inequality: &mut [f64],
        _equality: &mut [f64],
    ) -> EvaluationResult {
        let o = self.write_constraints(x, inequality)?;
        Ok(self.evaluation(x, &o))
    }
}

/// Most states a vehicle may have for batches to run in SIMD lanes: the
/// integrator keeps a few state vectors of eight lanes on the stack, 64
/// bytes a state each, which for a large state would overflow a worker
/// thread's stack. A vehicle with more states evaluates a batch one
/// decision at a time, with the same bits.
pub const MAX_BATCH_STATES: usize = 64;
