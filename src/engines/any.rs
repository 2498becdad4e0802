//! One type for any engine, the crate's or a user's, so that runs of
//! different engines can sit side by side in one collection (the islands
//! of an [`Archipelago`](crate::islands::Archipelago), a preset's engines)
//! and be checkpointed alike.
//!
//! [`AnyEngine`] holds the engine behind a small object-safe trait
//! (pagmo's type-erased `algorithm`): every call goes to the engine
//! inside, with its own state, so a run of it is exactly the run of the
//! engine inside. Its state ([`AnyState`]) is the engine's state, boxed;
//! in a checkpoint it is the engine's own encoding of that state, read
//! back by the engine the run is resumed with.

use std::any::Any;
use std::fmt;
use std::sync::{Arc, OnceLock};

use crate::engine::{Context, Engine};
use crate::error::Result;
use crate::population::{Population, PopulationView};
use crate::problem::{Bounds, Evaluation};
use crate::termination::Termination;

use super::{Cmaes, De, Ga, Hpsoga, Lshade, Pso};

/// Any engine, as one [`Engine`]: the crate's, or one of your own
/// ([`AnyEngine::new`], or `AnyEngine::checkpointable` (feature `serde`) for one whose
/// runs are checkpointed). A run of it is exactly the run of the engine
/// inside (tested, to the bit); two compare equal when they hold engines
/// of the same name and settings.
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
#[derive(Clone)]
pub struct AnyEngine(Arc<dyn Erased>);

/// The state of an [`AnyEngine`] run: the state of the engine inside,
/// boxed; read back from a checkpoint, the engine's encoding of it until
/// the engine first reads it.
pub struct AnyState {
    live: OnceLock<Box<dyn ErasedState>>,
    /// The engine's encoding, for a state read back from a checkpoint.
    encoded: Vec<u8>,
}

impl AnyEngine {
    /// Any engine of one's own. Its runs go everywhere the crate's
    /// engines' go (islands, presets, stages), except into a checkpoint:
    /// writing one says that the engine was wrapped without a way to
    /// encode its state. Wrap it with `checkpointable` (feature `serde`)
    /// for that.
    ///
    /// ```
    /// use hpsoga::{AnyEngine, De, Engine};
    /// let mine = AnyEngine::new(De::new().population(12));
    /// assert_eq!(mine.population_size(), 12);
    /// assert_eq!(mine, AnyEngine::new(De::new().population(12)));
    /// assert_ne!(mine, AnyEngine::new(De::new()));
    /// ```
    pub fn new<E>(engine: E) -> Self
    where
        E: Engine + Clone + fmt::Debug + Send + Sync + 'static,
        E::State: Clone + fmt::Debug + Send + Sync + 'static,
    {
        let key = format!("{engine:?}").into_bytes();
        AnyEngine(Arc::new(Typed {
            engine,
            key,
            codec: None,
        }))
    }

    /// The engine inside, if it is an `E`.
    ///
    /// ```
    /// use hpsoga::{AnyEngine, De, Pso};
    /// let any = AnyEngine::from(Pso::new().population(12));
    /// assert_eq!(any.downcast_ref::<Pso>(), Some(&Pso::new().population(12)));
    /// assert!(any.downcast_ref::<De>().is_none());
    /// ```
    pub fn downcast_ref<E: Engine + 'static>(&self) -> Option<&E> {
        self.0.as_any().downcast_ref::<E>()
    }

    /// Any engine of one's own whose settings and state serialize (feature
    /// `serde`): its runs also checkpoint and resume bit for bit, alone or
    /// on islands. A checkpoint stores the settings' and the state's
    /// postcard encodings; it resumes only with an engine of the same name
    /// whose settings encode to the same bytes.
    ///
    /// # Errors
    /// [`Error::InvalidSetting`](crate::Error::InvalidSetting) naming the
    /// engine when its settings do not encode (a type that serde cannot
    /// write without knowing its length in advance, say), since its
    /// checkpoints could then not be told apart from another's.
    #[cfg(feature = "serde")]
    pub fn checkpointable<E>(engine: E) -> crate::Result<Self>
    where
        E: Engine
            + Clone
            + fmt::Debug
            + Send
            + Sync
            + serde::Serialize
            + serde::de::DeserializeOwned
            + 'static,
        E::State: Clone
            + fmt::Debug
            + Send
            + Sync
            + serde::Serialize
            + serde::de::DeserializeOwned
            + 'static,
    {
        let settings = postcard::to_stdvec(&engine).map_err(|e| {
            crate::Error::setting(
                "engine",
                format!("{} ({e})", engine.name()),
                "settings that serialize, to tell its checkpoints from another's",
            )
        })?;
        let mut key = vec![b'P'];
        key.extend(settings);
        Ok(AnyEngine(Arc::new(Typed {
            engine,
            key,
            codec: Some(Codec {
                encode: |s| postcard::to_stdvec(s).ok(),
                decode: |b| postcard::from_bytes(b).ok(),
            }),
        })))
    }

    /// The engine's name, as [`Engine::name`] gives it.
    pub fn name(&self) -> &str {
        self.0.name()
    }

    /// The state of this engine inside `state`, read from its encoding
    /// the first time (a state from a checkpoint); `None` when the bytes
    /// are not a state of this engine.
    fn live<'s>(&self, state: &'s AnyState) -> Option<&'s dyn ErasedState> {
        if state.live.get().is_none() {
            let decoded = self.0.decode(&state.encoded)?;
            // A race with another reader can only store the same value.
            let _ = state.live.set(decoded);
        }
        state.live.get().map(|b| &**b)
    }

    fn live_mut<'s>(&self, state: &'s mut AnyState) -> &'s mut dyn ErasedState {
        // A run reads a checkpoint's state through `state_fits` before it
        // asks or tells anything, so the state is live here.
        let _ = self.live(state);
        &mut **state
            .live
            .get_mut()
            .expect("a state read back is checked by state_fits before use")
    }
}

/// The crate's engines, wrapped so that their runs checkpoint (with the
/// `serde` feature). Their settings always encode (plain numbers, and an
/// operator of one's own by its description); were one ever not to, the
/// engine would still run, and refuse to checkpoint.
macro_rules! from_crate_engine {
    ($($engine:ty),*) => {$(
        impl From<$engine> for AnyEngine {
            fn from(e: $engine) -> Self {
                #[cfg(feature = "serde")]
                return AnyEngine::checkpointable(e.clone()).unwrap_or_else(|_| AnyEngine::new(e));
                #[cfg(not(feature = "serde"))]
                return AnyEngine::new(e);
            }
        }
    )*};
}

from_crate_engine!(Pso, Ga, Hpsoga, De, Lshade, Cmaes);

impl fmt::Debug for AnyEngine {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.debug(f)
    }
}

impl PartialEq for AnyEngine {
    fn eq(&self, other: &Self) -> bool {
        self.0.name() == other.0.name() && self.0.key() == other.0.key()
    }
}

impl Clone for AnyState {
    fn clone(&self) -> Self {
        let live = OnceLock::new();
        if let Some(state) = self.live.get() {
            let _ = live.set(state.clone_box());
        }
        AnyState {
            live,
            encoded: self.encoded.clone(),
        }
    }
}

impl fmt::Debug for AnyState {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.live.get() {
            Some(state) => state.debug(f),
            None => write!(f, "AnyState({} encoded bytes)", self.encoded.len()),
        }
    }
}

/// Writes a state as bytes, `None` where it cannot.
type Encode<S> = fn(&S) -> Option<Vec<u8>>;

/// How a checkpointable engine's state is written and read.
struct Codec<S> {
    encode: Encode<S>,
    decode: fn(&[u8]) -> Option<S>,
}

/// An engine of a known type, behind [`Erased`].
struct Typed<E: Engine> {
    engine: E,
    /// What identifies the settings: their encoding (`P` first) or their
    /// `Debug` form.
    key: Vec<u8>,
    codec: Option<Codec<E::State>>,
}

/// A state of a known type, with the engine's encoder, behind
/// [`ErasedState`].
struct Stored<S> {
    state: S,
    encode: Option<Encode<S>>,
}

/// What [`AnyEngine`] needs of the engine inside: [`Engine`], object-safe.
trait Erased: Send + Sync {
    /// The engine inside, for [`AnyEngine::downcast_ref`].
    fn as_any(&self) -> &dyn Any;
    fn name(&self) -> &str;
    fn key(&self) -> &[u8];
    fn debug(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result;
    fn validate(&self, termination: &Termination) -> Result<()>;
    fn population_size(&self) -> usize;
    fn start(&self, context: &mut Context<'_>, initial: &Population) -> Box<dyn ErasedState>;
    fn ask(&self, state: &mut dyn ErasedState, context: &mut Context<'_>);
    fn candidates<'s>(&self, state: &'s dyn ErasedState) -> &'s [f64];
    fn tell(&self, state: &mut dyn ErasedState, context: &mut Context<'_>, evals: &[Evaluation]);
    fn population<'s>(&self, state: &'s dyn ErasedState) -> PopulationView<'s>;
    fn memory<'s>(&self, state: &'s dyn ErasedState) -> PopulationView<'s>;
    fn state_fits(&self, state: &dyn ErasedState, bounds: &Bounds) -> bool;
    fn takes_migrants(&self) -> bool;
    fn replace(&self, state: &mut dyn ErasedState, slot: usize, point: &[f64], e: Evaluation);
    fn decode(&self, bytes: &[u8]) -> Option<Box<dyn ErasedState>>;
}

/// An engine's state, boxed.
trait ErasedState: Send + Sync {
    fn as_any(&self) -> &dyn Any;
    fn as_any_mut(&mut self) -> &mut dyn Any;
    fn clone_box(&self) -> Box<dyn ErasedState>;
    fn debug(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result;
    /// The engine's encoding, or `None` for an engine wrapped without one.
    #[cfg_attr(not(feature = "serde"), allow(dead_code))]
    fn encode(&self) -> Option<Vec<u8>>;
}

impl<S: Clone + fmt::Debug + Send + Sync + 'static> ErasedState for Stored<S> {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn as_any_mut(&mut self) -> &mut dyn Any {
        self
    }
    fn clone_box(&self) -> Box<dyn ErasedState> {
        Box::new(Stored {
            state: self.state.clone(),
            encode: self.encode,
        })
    }
    fn debug(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.state.fmt(f)
    }
    fn encode(&self) -> Option<Vec<u8>> {
        (self.encode?)(&self.state)
    }
}

impl<E> Typed<E>
where
    E: Engine,
    E::State: 'static,
{
    /// The engine's own state inside `state`. Only this engine makes or
    /// reads the states it is handed (a run makes its state with its
    /// engine, and a checkpoint's is read by the engine it resumes with),
    /// so the type is always this engine's.
    fn own<'s>(&self, state: &'s dyn ErasedState) -> &'s E::State {
        &state
            .as_any()
            .downcast_ref::<Stored<E::State>>()
            .expect("an AnyEngine state of another engine")
            .state
    }

    fn own_mut<'s>(&self, state: &'s mut dyn ErasedState) -> &'s mut E::State {
        &mut state
            .as_any_mut()
            .downcast_mut::<Stored<E::State>>()
            .expect("an AnyEngine state of another engine")
            .state
    }

    fn store(&self, state: E::State) -> Box<dyn ErasedState>
    where
        E::State: Clone + fmt::Debug + Send + Sync,
    {
        Box::new(Stored {
            state,
            encode: self.codec.as_ref().map(|c| c.encode),
        })
    }
}

impl<E> Erased for Typed<E>
where
    E: Engine + fmt::Debug + Send + Sync + 'static,
    E::State: Clone + fmt::Debug + Send + Sync + 'static,
{
    fn as_any(&self) -> &dyn Any {
        &self.engine
    }
    fn name(&self) -> &str {
        self.engine.name()
    }
    fn key(&self) -> &[u8] {
        &self.key
    }
    fn debug(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.engine.fmt(f)
    }
    fn validate(&self, termination: &Termination) -> Result<()> {
        self.engine.validate(termination)
    }
    fn population_size(&self) -> usize {
        self.engine.population_size()
    }
    fn start(&self, context: &mut Context<'_>, initial: &Population) -> Box<dyn ErasedState> {
        self.store(self.engine.start(context, initial))
    }
    fn ask(&self, state: &mut dyn ErasedState, context: &mut Context<'_>) {
        self.engine.ask(self.own_mut(state), context);
    }
    fn candidates<'s>(&self, state: &'s dyn ErasedState) -> &'s [f64] {
        self.engine.candidates(self.own(state))
    }
    fn tell(&self, state: &mut dyn ErasedState, context: &mut Context<'_>, evals: &[Evaluation]) {
        self.engine.tell(self.own_mut(state), context, evals);
    }
    fn population<'s>(&self, state: &'s dyn ErasedState) -> PopulationView<'s> {
        self.engine.population(self.own(state))
    }
    fn memory<'s>(&self, state: &'s dyn ErasedState) -> PopulationView<'s> {
        self.engine.memory(self.own(state))
    }
    fn state_fits(&self, state: &dyn ErasedState, bounds: &Bounds) -> bool {
        // A state of another engine never fits.
        state
            .as_any()
            .downcast_ref::<Stored<E::State>>()
            .is_some_and(|s| self.engine.state_fits(&s.state, bounds))
    }
    fn takes_migrants(&self) -> bool {
        self.engine.takes_migrants()
    }
    fn replace(&self, state: &mut dyn ErasedState, slot: usize, point: &[f64], e: Evaluation) {
        self.engine.replace(self.own_mut(state), slot, point, e);
    }
    fn decode(&self, bytes: &[u8]) -> Option<Box<dyn ErasedState>> {
        let codec = self.codec.as_ref()?;
        Some(self.store((codec.decode)(bytes)?))
    }
}

impl Engine for AnyEngine {
    type State = AnyState;

    fn name(&self) -> &str {
        self.0.name()
    }

    fn validate(&self, termination: &Termination) -> Result<()> {
        self.0.validate(termination)
    }

    fn population_size(&self) -> usize {
        self.0.population_size()
    }

    /// The engine inside's `Debug` form.
    fn description(&self) -> String {
        format!("{self:?}")
    }

    fn start(&self, context: &mut Context<'_>, initial: &Population) -> AnyState {
        let live = OnceLock::new();
        let _ = live.set(self.0.start(context, initial));
        AnyState {
            live,
            encoded: Vec::new(),
        }
    }

    fn ask(&self, state: &mut AnyState, context: &mut Context<'_>) {
        self.0.ask(self.live_mut(state), context);
    }

    fn candidates<'s>(&self, state: &'s AnyState) -> &'s [f64] {
        self.live(state).map_or(&[], |s| self.0.candidates(s))
    }

    fn tell(&self, state: &mut AnyState, context: &mut Context<'_>, evaluations: &[Evaluation]) {
        self.0.tell(self.live_mut(state), context, evaluations);
    }

    fn population<'s>(&self, state: &'s AnyState) -> PopulationView<'s> {
        match self.live(state) {
            Some(s) => self.0.population(s),
            None => PopulationView::new(1, &[], &[]),
        }
    }

    fn memory<'s>(&self, state: &'s AnyState) -> PopulationView<'s> {
        match self.live(state) {
            Some(s) => self.0.memory(s),
            None => PopulationView::new(1, &[], &[]),
        }
    }

    fn state_fits(&self, state: &AnyState, bounds: &Bounds) -> bool {
        self.live(state)
            .is_some_and(|s| self.0.state_fits(s, bounds))
    }

    fn takes_migrants(&self) -> bool {
        self.0.takes_migrants()
    }

    fn replace(&self, state: &mut AnyState, slot: usize, point: &[f64], evaluation: Evaluation) {
        self.0
            .replace(self.live_mut(state), slot, point, evaluation);
    }
}

/// An engine read back from a file: its name and settings, which a
/// checkpoint compares with the engine the run is resumed with. It keeps
/// no population and never runs: the resumed run takes the given engine.
#[cfg(feature = "serde")]
#[derive(Debug, serde::Serialize, serde::Deserialize)]
struct Recorded {
    name: String,
    key: Vec<u8>,
}

#[cfg(feature = "serde")]
impl Erased for Recorded {
    fn as_any(&self) -> &dyn Any {
        self
    }
    fn name(&self) -> &str {
        &self.name
    }
    fn key(&self) -> &[u8] {
        &self.key
    }
    fn debug(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        match self.key.split_first() {
            Some((b'P', _)) | None => write!(f, "{} (settings as encoded)", self.name),
            Some(_) => f.write_str(&String::from_utf8_lossy(&self.key)),
        }
    }
    fn validate(&self, _: &Termination) -> Result<()> {
        Err(crate::Error::setting(
            "engine",
            self.name.clone(),
            "the engine itself: an engine read back from a file only names its settings",
        ))
    }
    fn population_size(&self) -> usize {
        0
    }
    fn start(&self, _: &mut Context<'_>, _: &Population) -> Box<dyn ErasedState> {
        Box::new(Stored {
            state: (),
            encode: None,
        })
    }
    fn ask(&self, _: &mut dyn ErasedState, _: &mut Context<'_>) {}
    fn candidates<'s>(&self, _: &'s dyn ErasedState) -> &'s [f64] {
        &[]
    }
    fn tell(&self, _: &mut dyn ErasedState, _: &mut Context<'_>, _: &[Evaluation]) {}
    fn population<'s>(&self, _: &'s dyn ErasedState) -> PopulationView<'s> {
        PopulationView::new(1, &[], &[])
    }
    fn memory<'s>(&self, _: &'s dyn ErasedState) -> PopulationView<'s> {
        PopulationView::new(1, &[], &[])
    }
    fn state_fits(&self, _: &dyn ErasedState, _: &Bounds) -> bool {
        false
    }
    fn takes_migrants(&self) -> bool {
        false
    }
    fn replace(&self, _: &mut dyn ErasedState, _: usize, _: &[f64], _: Evaluation) {}
    fn decode(&self, _: &[u8]) -> Option<Box<dyn ErasedState>> {
        None
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for AnyEngine {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        Recorded {
            name: self.0.name().to_string(),
            key: self.0.key().to_vec(),
        }
        .serialize(serializer)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for AnyEngine {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Self, D::Error> {
        Recorded::deserialize(deserializer).map(|r| AnyEngine(Arc::new(r)))
    }
}

#[cfg(feature = "serde")]
impl serde::Serialize for AnyState {
    /// The engine's encoding of the state; an error for an engine wrapped
    /// with [`AnyEngine::new`], which has none.
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        let bytes = match self.live.get() {
            Some(state) => state.encode().ok_or_else(|| {
                serde::ser::Error::custom(
                    "the engine was wrapped by AnyEngine::new, which cannot encode its state: \
                     wrap it with AnyEngine::checkpointable",
                )
            })?,
            None => self.encoded.clone(),
        };
        serde::Serialize::serialize(&bytes, serializer)
    }
}

#[cfg(feature = "serde")]
impl<'de> serde::Deserialize<'de> for AnyState {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Self, D::Error> {
        let encoded: Vec<u8> = serde::Deserialize::deserialize(deserializer)?;
        Ok(AnyState {
            live: OnceLock::new(),
            encoded,
        })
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
            let bigger: AnyEngine = match which {
                0 => Pso::new().population(7).into(),
                1 => crate::Ga::new().population(7).into(),
                2 => Hpsoga::new().population(7).into(),
                _ => De::new().population(7).into(),
            };
            prop_assert!(!bigger.state_fits(&state, &bounds));
            let other = engines()[(which + 1) % 4].clone();
            prop_assert!(!other.state_fits(&state, &bounds));
        }
    }
}
