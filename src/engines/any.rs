//! One type for any of the crate's engines, so that runs of different
//! engines can sit side by side in one collection (the islands of an
//! [`Archipelago`](crate::islands::Archipelago)).

use crate::engine::{Context, Engine};
use crate::error::Result;
use crate::population::{Population, PopulationView};
use crate::problem::Evaluation;
use crate::termination::Termination;

use super::{De, DeState, Ga, GaState, Hpsoga, HpsogaState, Pso, PsoState};

/// Any of the crate's four engines, as one [`Engine`]: a run of it is
/// exactly the run of the engine inside (tested, to the bit).
///
/// ```
/// use hpsoga::{AnyEngine, Hpsoga, Optimizer, Pso, Termination, testfns::Sphere};
///
/// let engines = [AnyEngine::from(Pso::new()), AnyEngine::from(Hpsoga::new())];
/// assert_eq!(engines[1].name(), "HPSOGA");
/// let sphere = Sphere::new(3)?;
/// let budget = Termination::new().max_evaluations(2_000);
/// let direct = Pso::new().minimize(&sphere, &budget, 9)?;
/// let through = engines[0].minimize(&sphere, &budget, 9)?;
/// assert!(direct.same_outcome(&through));
/// # Ok::<(), hpsoga::Error>(())
/// ```
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum AnyEngine {
    /// Particle swarm.
    Pso(Pso),
    /// The real-coded genetic algorithm.
    Ga(Ga),
    /// The paper's hybrid.
    Hpsoga(Hpsoga),
    /// Differential evolution.
    De(De),
}

impl AnyEngine {
    /// The engine's name, as [`Engine::name`] gives it.
    pub fn name(&self) -> &str {
        Engine::name(self)
    }
}

impl From<Pso> for AnyEngine {
    fn from(e: Pso) -> Self {
        AnyEngine::Pso(e)
    }
}

impl From<Ga> for AnyEngine {
    fn from(e: Ga) -> Self {
        AnyEngine::Ga(e)
    }
}

impl From<Hpsoga> for AnyEngine {
    fn from(e: Hpsoga) -> Self {
        AnyEngine::Hpsoga(e)
    }
}

impl From<De> for AnyEngine {
    fn from(e: De) -> Self {
        AnyEngine::De(e)
    }
}

/// The state of an [`AnyEngine`] run: the state of the engine inside.
#[derive(Debug, Clone)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
#[allow(missing_docs)]
pub enum AnyState {
    Pso(PsoState),
    Ga(GaState),
    Hpsoga(HpsogaState),
    De(DeState),
}

/// Calls `$method` on the engine inside and its own state. A state of
/// another engine cannot arise: a run makes its state with its engine, and
/// a checkpoint is read back only for the engine settings it was made with
/// and a state that fits them ([`Engine::state_fits`]).
macro_rules! dispatch {
    ($self:ident, $state:expr, $e:ident, $s:ident => $body:expr) => {
        match ($self, $state) {
            (AnyEngine::Pso($e), AnyState::Pso($s)) => $body,
            (AnyEngine::Ga($e), AnyState::Ga($s)) => $body,
            (AnyEngine::Hpsoga($e), AnyState::Hpsoga($s)) => $body,
            (AnyEngine::De($e), AnyState::De($s)) => $body,
            _ => unreachable!("an AnyEngine state of another engine"),
        }
    };
}

/// Calls `$method` on the engine inside.
macro_rules! each {
    ($self:ident, $e:ident => $body:expr) => {
        match $self {
            AnyEngine::Pso($e) => $body,
            AnyEngine::Ga($e) => $body,
            AnyEngine::Hpsoga($e) => $body,
            AnyEngine::De($e) => $body,
        }
    };
}

impl Engine for AnyEngine {
    type State = AnyState;

    fn name(&self) -> &str {
        each!(self, e => e.name())
    }

    fn validate(&self, termination: &Termination) -> Result<()> {
        each!(self, e => Engine::validate(e, termination))
    }

    fn population_size(&self) -> usize {
        each!(self, e => e.population_size())
    }

    fn start(&self, context: &mut Context<'_>, initial: &Population) -> AnyState {
        match self {
            AnyEngine::Pso(e) => AnyState::Pso(e.start(context, initial)),
            AnyEngine::Ga(e) => AnyState::Ga(e.start(context, initial)),
            AnyEngine::Hpsoga(e) => AnyState::Hpsoga(e.start(context, initial)),
            AnyEngine::De(e) => AnyState::De(e.start(context, initial)),
        }
    }

    fn ask(&self, state: &mut AnyState, context: &mut Context<'_>) {
        dispatch!(self, state, e, s => e.ask(s, context))
    }

    fn candidates<'s>(&self, state: &'s AnyState) -> &'s [f64] {
        dispatch!(self, state, e, s => e.candidates(s))
    }

    fn tell(&self, state: &mut AnyState, context: &mut Context<'_>, evaluations: &[Evaluation]) {
        dispatch!(self, state, e, s => e.tell(s, context, evaluations))
    }

    fn population<'s>(&self, state: &'s AnyState) -> PopulationView<'s> {
        dispatch!(self, state, e, s => e.population(s))
    }

    fn memory<'s>(&self, state: &'s AnyState) -> PopulationView<'s> {
        dispatch!(self, state, e, s => e.memory(s))
    }

    fn state_fits(&self, state: &AnyState, bounds: &crate::problem::Bounds) -> bool {
        match (self, state) {
            (AnyEngine::Pso(e), AnyState::Pso(s)) => e.state_fits(s, bounds),
            (AnyEngine::Ga(e), AnyState::Ga(s)) => e.state_fits(s, bounds),
            (AnyEngine::Hpsoga(e), AnyState::Hpsoga(s)) => e.state_fits(s, bounds),
            (AnyEngine::De(e), AnyState::De(s)) => e.state_fits(s, bounds),
            _ => false,
        }
    }

    fn takes_migrants(&self) -> bool {
        each!(self, e => e.takes_migrants())
    }

    fn replace(&self, state: &mut AnyState, slot: usize, point: &[f64], evaluation: Evaluation) {
        dispatch!(self, state, e, s => e.replace(s, slot, point, evaluation))
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::engine::SearchRng;
    use crate::problem::Bounds;
    use crate::ranking::Ranking;
    use proptest::prelude::*;
    use rand::SeedableRng;

    fn engines() -> [AnyEngine; 4] {
        [
            Pso::new().population(6).into(),
            crate::Ga::new().population(6).into(),
            Hpsoga::new().population(6).into(),
            De::new().population(6).into(),
        ]
    }

    proptest! {
        /// A migrant put in a slot is that slot's member and memory, with
        /// its evaluation; every other member is untouched; and the engine
        /// goes on with candidates inside the bounds.
        #[test]
        fn a_replaced_slot_holds_the_migrant_and_nothing_else_moves(
            which in 0usize..4, slot in 0usize..6,
            start in proptest::collection::vec(-2.0f64..2.0, 18),
            migrant in proptest::collection::vec(-2.0f64..2.0, 3),
            objective in -10.0f64..10.0, violation in 0.0f64..3.0, seed: u64,
        ) {
            let engine = engines()[which].clone();
            let bounds = Bounds::uniform(3, -2.0, 2.0).unwrap();
            let evals: Vec<Evaluation> =
                start.chunks(3).map(|x| Evaluation::feasible(x.iter().map(|v| v * v).sum())).collect();
            let initial = Population::with_evaluations(3, start.clone(), evals).unwrap();
            let mut rng = SearchRng::seed_from_u64(seed);
            let best = initial.point(0).to_vec();
            let mut ctx = Context {
                bounds: &bounds,
                ranking: Ranking::Feasibility,
                rng: &mut rng,
                best_point: &best,
                best: initial.evaluations()[0],
                iteration: 1,
                progress: Some(0.5),
            };
            let mut state = engine.start(&mut ctx, &initial);
            prop_assert!(engine.takes_migrants());
            let before = engine.memory(&state).to_population();
            let e = Evaluation { objective, violation };
            engine.replace(&mut state, slot, &migrant, e);
            let after = engine.memory(&state);
            prop_assert_eq!(after.point(slot), &migrant[..]);
            prop_assert_eq!(after.evaluations()[slot], e);
            prop_assert_eq!(engine.population(&state).point(slot), &migrant[..]);
            for i in (0..6).filter(|&i| i != slot) {
                prop_assert_eq!(after.point(i), before.point(i));
                prop_assert_eq!(after.evaluations()[i], before.evaluations()[i]);
            }
            engine.ask(&mut state, &mut ctx);
            for x in engine.candidates(&state).chunks(3) {
                prop_assert!(bounds.contains(x));
            }
            let n = engine.candidates(&state).len() / 3;
            engine.tell(&mut state, &mut ctx, &vec![Evaluation::feasible(1.0); n]);
            // The state fits its own settings, and no others' sizes.
            prop_assert!(engine.state_fits(&state, &bounds));
            prop_assert!(!engine.state_fits(&state, &Bounds::uniform(2, -2.0, 2.0).unwrap()));
            prop_assert!(!engine.state_fits(&state, &Bounds::uniform(4, -2.0, 2.0).unwrap()));
            // Points outside a narrower box do not fit it.
            prop_assert!(!engine.state_fits(&state, &Bounds::uniform(3, -0.0001, 0.0001).unwrap()));
            let bigger = match &engine {
                AnyEngine::Pso(e) => AnyEngine::Pso(e.clone().population(7)),
                AnyEngine::Ga(e) => AnyEngine::Ga(e.clone().population(7)),
                AnyEngine::Hpsoga(e) => AnyEngine::Hpsoga(e.clone().population(7)),
                AnyEngine::De(e) => AnyEngine::De(e.clone().population(7)),
            };
            prop_assert!(!bigger.state_fits(&state, &bounds));
            let other = engines()[(which + 1) % 4].clone();
            prop_assert!(!other.state_fits(&state, &bounds));
        }
    }
}
