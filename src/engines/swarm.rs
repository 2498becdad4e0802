//! The particle-swarm move, eqs. (1)-(2) and (23)-(24), shared by
//! [`Pso`](super::Pso) and [`Hpsoga`](super::Hpsoga).

use rand::{Rng, RngExt};

use crate::engine::{Context, SearchRng};
use crate::error::{Error, Result};
use crate::operators::{Repair, RepairBox, RepairOperator};
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::ranking::Ranking;

/// How the previous velocity is weighted in the velocity update.
///
/// ```
/// use hpsoga::Inertia;
/// // Clerc and Kennedy's constriction for c1 = c2 = 2.05.
/// let chi = Inertia::constriction_factor(4.1).unwrap();
/// assert!((chi - 0.729_843_788).abs() < 1e-9);
/// // The paper's c1 = c2 = 2.01 gives the weight of its eq. (23).
/// let w = Inertia::constriction_factor(4.02).unwrap();
/// assert!((w - 0.868_2).abs() < 1e-4);
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Inertia {
    /// A constant weight `w` (eq. 1).
    Constant(f64),
    /// A weight falling linearly from `start` to `end` over the run (Shi and
    /// Eberhart 1998, the paper's reference \[38\]), measured by the tighter
    /// of the iteration and evaluation limits.
    LinearDecreasing {
        /// Weight at the start of the run.
        start: f64,
        /// Weight at the end of the run.
        end: f64,
    },
    /// Clerc and Kennedy's constriction (2002) on the whole velocity:
    /// `v <- chi (v + c1 r1 (p - x) + c2 r2 (g - x))` with
    /// `chi = 2 / |2 - phi - sqrt(phi^2 - 4 phi)|`, `phi = c1 + c2 > 4`.
    #[default]
    Constriction,
    /// The paper's literal eq. (23): the constriction factor `chi` used as
    /// the inertia weight only, `v <- chi v + c1 r1 (p - x) + c2 r2 (g - x)`.
    ConstrictionAsInertia,
}

impl Inertia {
    /// Clerc and Kennedy's `chi = 2 / |2 - phi - sqrt(phi^2 - 4 phi)|`, for
    /// `phi > 4`; `None` otherwise.
    pub fn constriction_factor(phi: f64) -> Option<f64> {
        (phi.is_finite() && phi > 4.0)
            .then(|| 2.0 / (2.0 - phi - (phi * phi - 4.0 * phi).sqrt()).abs())
    }
}

/// Whose best a particle follows: the whole swarm's (the paper's `g` of
/// eq. 1), or its neighbours' on a ring (Kennedy and Mendes' "lbest").
///
/// A ring keeps the swarm from converging on the first good basin: news of
/// a better point travels one neighbourhood per iteration, so different
/// parts of the ring explore different basins for longer. The swarm's best
/// is still the run's best.
///
/// ```
/// use hpsoga::{SwarmMove, Topology};
/// let ring = SwarmMove::new().topology(Topology::Ring { neighbours: 1 });
/// assert!(ring.validate().is_ok());
/// assert!(SwarmMove::new().topology(Topology::Ring { neighbours: 0 }).validate().is_err());
/// ```
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[non_exhaustive]
pub enum Topology {
    /// Every particle follows the best point found by any (the paper's).
    #[default]
    Global,
    /// Particle `i` follows the best personal best among particles
    /// `i - neighbours ..= i + neighbours` (indices around the ring).
    Ring {
        /// Neighbours on each side (>= 1).
        neighbours: usize,
    },
}

/// The settings of the particle-swarm move, eqs. (1)-(2) and (23)-(24):
/// each particle moves by `v <- k (w v + c1 r1 (p - x) + c2 r2 (g - x))`,
/// `x <- x + v`, with `k` and `w` from the [`Inertia`] rule.
///
/// A value shared by [`Pso`](crate::Pso) and [`Hpsoga`](crate::Hpsoga):
/// set it once and hand it to either. Checked when a run starts.
///
/// Defaults: Clerc and Kennedy's constriction with c1 = c2 = 2.05
/// (chi = 0.7298, equivalent to the widely used w = 0.7298,
/// c1 = c2 = 1.4962), speed clamped to half the range, [`Repair::Clamp`].
///
/// ```
/// use hpsoga::{Hpsoga, Inertia, Pso, SwarmMove};
///
/// let swarm = SwarmMove::new().c1(2.01).c2(2.01).inertia(Inertia::ConstrictionAsInertia);
/// let pso = Pso::new().swarm(swarm.clone());
/// let hybrid = Hpsoga::new().swarm(swarm);
/// assert_eq!(pso.swarm.c1, hybrid.swarm.c1);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[must_use]
pub struct SwarmMove {
    /// Cognitive coefficient c1 (>= 0).
    pub c1: f64,
    /// Social coefficient c2 (>= 0).
    pub c2: f64,
    /// The inertia rule.
    pub inertia: Inertia,
    /// Largest speed along a coordinate, as a fraction of its range (> 0).
    pub velocity_clamp: f64,
    /// What happens at the bounds ([`repair`](Self::repair) sets it).
    repair: RepairBox,
    /// Whose best each particle follows.
    pub topology: Topology,
}

impl SwarmMove {
    /// The default move.
    pub fn new() -> Self {
        Self::default()
    }

    /// The paper's Section VI: c1 = c2 = 2.01, inertia from 0.8 falling
    /// linearly to 0.4 (the paper's "initial value of w = 0.8"; the end
    /// value is Shi and Eberhart's).
    pub fn paper() -> Self {
        SwarmMove::new()
            .c1(2.01)
            .c2(2.01)
            .inertia(Inertia::LinearDecreasing {
                start: 0.8,
                end: 0.4,
            })
    }

    /// Cognitive coefficient c1 (>= 0).
    pub fn c1(mut self, c1: f64) -> Self {
        self.c1 = c1;
        self
    }

    /// Social coefficient c2 (>= 0).
    pub fn c2(mut self, c2: f64) -> Self {
        self.c2 = c2;
        self
    }

    /// The inertia rule.
    pub fn inertia(mut self, inertia: Inertia) -> Self {
        self.inertia = inertia;
        self
    }

    /// Largest speed along a coordinate, as a fraction of its range (> 0).
    pub fn velocity_clamp(mut self, fraction: f64) -> Self {
        self.velocity_clamp = fraction;
        self
    }

    /// What happens at the bounds: one of the crate's ([`Repair`]) or one
    /// of one's own ([`RepairOperator`]), which also says what becomes of
    /// the particle's velocity.
    pub fn repair(mut self, repair: impl RepairOperator) -> Self {
        self.repair = RepairBox::new(std::sync::Arc::new(repair));
        self
    }

    /// The repair.
    pub fn get_repair(&self) -> &dyn RepairOperator {
        self.repair.get()
    }

    /// Whose best each particle follows.
    pub fn topology(mut self, topology: Topology) -> Self {
        self.topology = topology;
        self
    }
}

impl Default for SwarmMove {
    fn default() -> Self {
        SwarmMove {
            c1: 2.05,
            c2: 2.05,
            inertia: Inertia::Constriction,
            velocity_clamp: 0.5,
            repair: RepairBox::own(Repair::Clamp),
            topology: Topology::Global,
        }
    }
}

/// The two coefficients of one velocity update: `v <- k (w v + ...)`.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Coefficients {
    pub(crate) k: f64,
    pub(crate) w: f64,
}

impl SwarmMove {
    /// Checks every setting.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`] naming the first bad one.
    pub fn validate(&self) -> Result<()> {
        for (name, c) in [("c1", self.c1), ("c2", self.c2)] {
            if !(c.is_finite() && c >= 0.0) {
                return Err(Error::setting(name, c, "a finite value >= 0"));
            }
        }
        match self.inertia {
            Inertia::Constant(w) if !w.is_finite() => {
                return Err(Error::setting("inertia", w, "a finite weight"));
            }
            Inertia::LinearDecreasing { start, end } if !(start.is_finite() && end.is_finite()) => {
                return Err(Error::setting(
                    "inertia",
                    format!("{start} -> {end}"),
                    "finite start and end weights",
                ));
            }
            Inertia::Constriction | Inertia::ConstrictionAsInertia
                if Inertia::constriction_factor(self.c1 + self.c2).is_none() =>
            {
                return Err(Error::setting(
                    "c1 + c2",
                    self.c1 + self.c2,
                    "phi = c1 + c2 > 4 for a constriction factor",
                ));
            }
            _ => {}
        }
        if self.topology == (Topology::Ring { neighbours: 0 }) {
            return Err(Error::setting(
                "topology",
                "Ring { neighbours: 0 }",
                "at least 1 neighbour on each side",
            ));
        }
        self.repair.get().validate()?;
        crate::error::check_positive("velocity_clamp", self.velocity_clamp)
    }

    /// Checks that the run gives the schedule a length to follow.
    pub(crate) fn check_schedule(&self, termination: &crate::Termination) -> Result<()> {
        let has_length = termination.get_max_iterations().is_some()
            || termination.get_max_evaluations().is_some();
        if matches!(self.inertia, Inertia::LinearDecreasing { .. }) && !has_length {
            return Err(Error::setting(
                "inertia",
                "LinearDecreasing",
                "a termination with max_iterations or max_evaluations to schedule over",
            ));
        }
        Ok(())
    }

    /// The coefficients at a point `fraction` in [0, 1] of the run.
    pub(crate) fn coefficients(&self, fraction: f64) -> Coefficients {
        let chi = || Inertia::constriction_factor(self.c1 + self.c2).unwrap_or(1.0);
        match self.inertia {
            Inertia::Constant(w) => Coefficients { k: 1.0, w },
            Inertia::LinearDecreasing { start, end } => Coefficients {
                k: 1.0,
                w: start + (end - start) * fraction,
            },
            Inertia::Constriction => Coefficients { k: chi(), w: 1.0 },
            Inertia::ConstrictionAsInertia => Coefficients { k: 1.0, w: chi() },
        }
    }

    /// The largest speed along each coordinate.
    pub(crate) fn max_speeds(&self, bounds: &Bounds) -> Vec<f64> {
        bounds
            .lower()
            .iter()
            .zip(bounds.upper())
            .map(|(lo, hi)| self.velocity_clamp * (hi - lo))
            .collect()
    }

    /// Draws every particle's starting velocity (rows of `vmax.len()`),
    /// uniform within the clamp.
    pub(crate) fn initial_velocities(&self, v: &mut [f64], vmax: &[f64], rng: &mut SearchRng) {
        for row in v.chunks_exact_mut(vmax.len()) {
            for (vi, &m) in row.iter_mut().zip(vmax) {
                *vi = m * (2.0 * rng.random::<f64>() - 1.0);
            }
        }
    }

    /// Moves one particle, eqs. (23)-(24), and repairs it into `bounds`.
    #[allow(clippy::too_many_arguments)]
    #[inline]
    pub(crate) fn step(
        &self,
        coef: Coefficients,
        x: &mut [f64],
        v: &mut [f64],
        personal_best: &[f64],
        global_best: &[f64],
        bounds: &Bounds,
        vmax: &[f64],
        rng: &mut SearchRng,
    ) {
        let (c1, c2) = (self.c1, self.c2);
        let lower = bounds.lower();
        let upper = bounds.upper();
        for j in 0..x.len() {
            // One 64-bit draw gives both r1 and r2 at 32-bit resolution:
            // plenty for a random weight, and half the generator's work on
            // the hottest loop of the crate.
            let bits = rng.next_u64();
            let r1 = (bits >> 32) as f64 * TWO_POW_M32;
            let r2 = (bits & 0xffff_ffff) as f64 * TWO_POW_M32;
            let xj = x[j];
            let vj = coef.k
                * (coef.w * v[j]
                    + c1 * r1 * (personal_best[j] - xj)
                    + c2 * r2 * (global_best[j] - xj));
            // On a box wider than f64::MAX / (c1 + c2) the two pulls can
            // overflow to opposite infinities: their sum is no direction.
            let vj = if vj.is_nan() {
                0.0
            } else {
                vj.clamp(-vmax[j], vmax[j])
            };
            let (nx, moved) = self.repair.apply_flagged(xj + vj, lower[j], upper[j]);
            x[j] = nx;
            v[j] = if moved {
                self.repair.get().velocity(vj)
            } else {
                vj
            };
        }
    }
}

/// The particles' memory, shared by [`Pso`](super::Pso) and
/// [`Hpsoga`](super::Hpsoga): positions, velocities, their last
/// evaluations, personal bests, and the speed limit per coordinate.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub(crate) struct Swarm {
    pub(crate) x: Vec<f64>,
    pub(crate) v: Vec<f64>,
    pub(crate) evals: Vec<Evaluation>,
    pub(crate) pbest: Vec<f64>,
    pub(crate) pbest_eval: Vec<Evaluation>,
    pub(crate) vmax: Vec<f64>,
}

impl Swarm {
    /// The swarm of the evaluated initial population, each particle its
    /// own personal best; velocities drawn uniformly within the clamp when
    /// `draw_velocities`, zero otherwise.
    pub(crate) fn start(
        moves: &SwarmMove,
        ctx: &mut Context<'_>,
        initial: &Population,
        draw_velocities: bool,
    ) -> Self {
        let vmax = moves.max_speeds(ctx.bounds);
        let mut v = vec![0.0; initial.points().len()];
        if draw_velocities {
            moves.initial_velocities(&mut v, &vmax, ctx.rng);
        }
        Swarm {
            x: initial.points().to_vec(),
            v,
            evals: initial.evaluations().to_vec(),
            pbest: initial.points().to_vec(),
            pbest_eval: initial.evaluations().to_vec(),
            vmax,
        }
    }

    /// Records the evaluations of the current positions and keeps each
    /// particle's personal best: a new position replaces it only if
    /// strictly better under the ranking.
    pub(crate) fn tell(&mut self, ranking: Ranking, evaluations: &[Evaluation]) {
        self.evals.copy_from_slice(evaluations);
        let dim = self.vmax.len();
        for (i, e) in self.evals.iter().enumerate() {
            if ranking.is_better(e, &self.pbest_eval[i]) {
                self.pbest_eval[i] = *e;
                self.pbest[i * dim..(i + 1) * dim].copy_from_slice(&self.x[i * dim..(i + 1) * dim]);
            }
        }
    }

    /// For each particle, the personal best it follows under `topology`
    /// (`None`: the run's best), chosen under the ranking; ties go to the
    /// lowest index, so that the choice is deterministic.
    pub(crate) fn leaders(
        &self,
        topology: Topology,
        ranking: Ranking,
        out: &mut Vec<Option<usize>>,
    ) {
        let m = self.pbest_eval.len();
        out.clear();
        match topology {
            Topology::Global => out.resize(m, None),
            Topology::Ring { neighbours } => {
                let k = neighbours.min(m / 2);
                for i in 0..m {
                    let mut best = (i + m - k) % m;
                    for d in 0..=2 * k {
                        let j = (i + m - k + d) % m;
                        // One comparison decides both: better, or tied
                        // and earlier in the ring's order.
                        let order = ranking.compare(&self.pbest_eval[j], &self.pbest_eval[best]);
                        if order.then(j.cmp(&best)) == std::cmp::Ordering::Less {
                            best = j;
                        }
                    }
                    out.push(Some(best));
                }
            }
        }
    }

    /// The point a particle follows, from [`leaders`](Self::leaders): row
    /// `leader` of the personal bests `pbest`, or the run's best.
    pub(crate) fn leader<'a>(
        pbest: &'a [f64],
        dim: usize,
        leader: Option<usize>,
        global: &'a [f64],
    ) -> &'a [f64] {
        match leader {
            Some(j) => &pbest[j * dim..(j + 1) * dim],
            None => global,
        }
    }

    /// The current positions and their evaluations.
    pub(crate) fn view(&self) -> PopulationView<'_> {
        PopulationView::new(self.vmax.len(), &self.x, &self.evals)
    }

    /// The personal bests and their evaluations.
    pub(crate) fn memory(&self) -> PopulationView<'_> {
        PopulationView::new(self.vmax.len(), &self.pbest, &self.pbest_eval)
    }

    /// Whether the swarm is one `moves` makes of `size` particles inside
    /// `bounds`: positions and personal bests inside, the speed limits its
    /// own, every velocity within them.
    pub(crate) fn fits(&self, moves: &SwarmMove, size: usize, bounds: &Bounds) -> bool {
        let n = size.saturating_mul(bounds.dimension());
        [self.x.len(), self.v.len(), self.pbest.len()] == [n; 3]
            && self.evals.len() == size
            && self.pbest_eval.len() == size
            && self.vmax == moves.max_speeds(bounds)
            && Population::rows_within(bounds, &self.x)
            && Population::rows_within(bounds, &self.pbest)
            && (self.v.chunks_exact(self.vmax.len().max(1)))
                .all(|v| v.iter().zip(&self.vmax).all(|(v, m)| v.abs() <= *m))
    }

    /// Makes particle `slot` a migrant at rest: its position and personal
    /// best become `point`, its velocity zero (the old one pointed from a
    /// place the particle no longer is).
    pub(crate) fn replace(&mut self, slot: usize, point: &[f64], evaluation: Evaluation) {
        let dim = self.vmax.len();
        let r = slot * dim..(slot + 1) * dim;
        self.x[r.clone()].copy_from_slice(point);
        self.pbest[r.clone()].copy_from_slice(point);
        self.v[r].fill(0.0);
        self.evals[slot] = evaluation;
        self.pbest_eval[slot] = evaluation;
    }
}

const TWO_POW_M32: f64 = 1.0 / 4_294_967_296.0;

#[cfg(test)]
mod tests {
    use super::*;
    use proptest::prelude::*;

    fn swarm_of(evals: Vec<Evaluation>) -> Swarm {
        let m = evals.len();
        Swarm {
            x: vec![0.0; m],
            v: vec![0.0; m],
            evals: evals.clone(),
            pbest: (0..m).map(|i| i as f64).collect(),
            pbest_eval: evals,
            vmax: vec![1.0],
        }
    }

    /// A particle between a personal best and a global best half of
    /// f64::MAX away on either side: the pulls overflow to opposite
    /// infinities for some draws, and the velocity stays a number inside
    /// its clamp, the position inside the box.
    #[test]
    fn opposite_overflowing_pulls_give_no_velocity_that_is_not_a_number() {
        use rand::SeedableRng;
        let half = f64::MAX / 2.0;
        let bounds = Bounds::new(vec![-half], vec![half]).unwrap();
        // Reflection keeps the velocity a repaired particle had, negated.
        let moves = SwarmMove::new()
            .inertia(Inertia::Constant(1.0))
            .repair(crate::operators::Repair::Reflect);
        let vmax = moves.max_speeds(&bounds);
        let mut rng = SearchRng::seed_from_u64(3);
        let coef = moves.coefficients(0.0);
        for _ in 0..20_000 {
            let (mut x, mut v) = ([0.0], [0.0]);
            moves.step(
                coef,
                &mut x,
                &mut v,
                &[half],
                &[-half],
                &bounds,
                &vmax,
                &mut rng,
            );
            assert!(v[0].abs() <= vmax[0], "{v:?}");
            assert!(bounds.contains(&x), "{x:?}");
        }
    }

    proptest! {
        /// On a ring, each particle follows the best personal best within
        /// `neighbours` places of it on either side, itself included, the
        /// lowest index among equals; the whole swarm follows the run's
        /// best under the global topology.
        #[test]
        fn ring_leaders_are_the_best_of_each_neighbourhood(
            values in proptest::collection::vec(0u8..6, 1..30),
            neighbours in 1usize..5,
        ) {
            let evals: Vec<Evaluation> =
                values.iter().map(|&v| Evaluation::feasible(f64::from(v))).collect();
            let m = evals.len();
            let swarm = swarm_of(evals.clone());
            let mut leaders = Vec::new();
            swarm.leaders(Topology::Global, Ranking::Feasibility, &mut leaders);
            prop_assert!(leaders.len() == m && leaders.iter().all(Option::is_none));

            swarm.leaders(Topology::Ring { neighbours }, Ranking::Feasibility, &mut leaders);
            let k = neighbours.min(m / 2);
            for (i, leader) in leaders.iter().enumerate() {
                let j = leader.unwrap();
                let ring = |a: usize, b: usize| (a + m - b) % m;
                prop_assert!(ring(i, j).min(ring(j, i)) <= k);
                let around: Vec<usize> = (0..=2 * k).map(|d| (i + m - k + d) % m).collect();
                let best = around.iter().map(|&a| values[a]).min().unwrap();
                prop_assert_eq!(values[j], best);
                let first = around.iter().filter(|&&a| values[a] == best).min().unwrap();
                prop_assert_eq!(j, *first);
                let dim = 1;
                prop_assert_eq!(Swarm::leader(&swarm.pbest, dim, Some(j), &[99.0])[0], j as f64);
            }
        }
    }
}
