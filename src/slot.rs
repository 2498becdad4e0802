//! How a setting holds an operator that may be the crate's or a user's:
//! a [`Slot`] shares it, compares it by its description and writes it to a
//! file as the crate's value or, for a user's, as its description.
//!
//! Every open operator family (crossover, mutation, selection, repair,
//! migration topology) describes itself to this module through
//! [`Family`]; the slot, its comparison and its file form are written
//! once, here.

use std::fmt;
use std::sync::Arc;

/// What the file form of a crate's operator needs: nothing without the
/// `serde` feature.
#[cfg(feature = "serde")]
pub(crate) trait Record: serde::Serialize + serde::de::DeserializeOwned {}
#[cfg(feature = "serde")]
impl<T: serde::Serialize + serde::de::DeserializeOwned> Record for T {}
/// What the file form of a crate's operator needs: nothing without the
/// `serde` feature.
#[cfg(not(feature = "serde"))]
pub(crate) trait Record {}
#[cfg(not(feature = "serde"))]
impl<T> Record for T {}

/// One family of open operators: its trait object, the crate's own
/// operators as one value type, and how to tell them apart.
// Without `serde` nothing reads a slot back from a file: `own` and
// `recorded` are then unused.
#[cfg_attr(not(feature = "serde"), allow(dead_code))]
pub(crate) trait Family: 'static {
    /// The family's trait object (`dyn CrossoverOperator`, ...).
    type Dyn: ?Sized + fmt::Debug + Send + Sync;
    /// The crate's operators of the family, as one value (`Crossover`).
    type Own: Clone + Record + 'static;
    /// What identifies an operator's settings.
    fn description(op: &Self::Dyn) -> String;
    /// The crate's operator inside, if it is one.
    fn own(op: &Self::Dyn) -> Option<Self::Own>;
    /// The crate's operator, shared.
    fn from_own(own: Self::Own) -> Arc<Self::Dyn>;
    /// An operator read back from a file that only names its settings: it
    /// refuses to validate, so a run never uses it.
    fn recorded(description: String) -> Arc<Self::Dyn>;
}

/// An operator of family `F`, shared between clones of the setting that
/// holds it.
pub(crate) struct Slot<F: Family>(pub(crate) Arc<F::Dyn>);

impl<F: Family> Slot<F> {
    /// The operator `op` (an `Arc::new(op)` coerces to the family's trait
    /// object at the call).
    pub(crate) fn new(op: Arc<F::Dyn>) -> Self {
        Slot(op)
    }

    /// The crate's operator `own`.
    pub(crate) fn own(own: F::Own) -> Self {
        Slot(F::from_own(own))
    }

    /// The operator itself.
    pub(crate) fn get(&self) -> &F::Dyn {
        &self.0
    }
}

impl<F: Family> Clone for Slot<F> {
    fn clone(&self) -> Self {
        Slot(Arc::clone(&self.0))
    }
}

impl<F: Family> fmt::Debug for Slot<F> {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        self.0.fmt(f)
    }
}

impl<F: Family> PartialEq for Slot<F> {
    fn eq(&self, other: &Self) -> bool {
        F::description(&self.0) == F::description(&other.0)
    }
}

/// An operator read back from a file: its family and description. One
/// type stands for all five families; each implementation refuses to
/// validate, so a run read from a file is given its operators again
/// before it runs.
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(not(feature = "serde"), allow(dead_code))]
pub(crate) struct Recorded {
    /// Which family (`crossover`, `mutation`, ...), for the error.
    pub(crate) family: &'static str,
    /// The operator's description.
    pub(crate) description: String,
}

#[cfg_attr(not(feature = "serde"), allow(dead_code))]
impl Recorded {
    /// The error a recorded operator's `validate` returns.
    pub(crate) fn refusal(&self) -> crate::Error {
        crate::Error::setting(
            self.family,
            self.description.clone(),
            "the operator itself: one read back from a file only names its settings",
        )
    }
}

/// The file form of a slot in a binary file (a checkpoint): tagged.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
enum Tagged<T> {
    Crate(T),
    Other(String),
}

/// The file form of a slot in a human-readable file (JSON, TOML): the
/// crate's value or the description stands alone, as the crate's
/// operators always read.
#[cfg(feature = "serde")]
#[derive(serde::Serialize, serde::Deserialize)]
#[serde(untagged)]
enum Readable<T> {
    Crate(T),
    Other(String),
}

#[cfg(feature = "serde")]
impl<F: Family> serde::Serialize for Slot<F> {
    fn serialize<S: serde::Serializer>(
        &self,
        serializer: S,
    ) -> std::result::Result<S::Ok, S::Error> {
        let own = F::own(&self.0);
        match (serializer.is_human_readable(), own) {
            (true, Some(c)) => Readable::Crate(c).serialize(serializer),
            (true, None) => {
                Readable::<F::Own>::Other(F::description(&self.0)).serialize(serializer)
            }
            (false, Some(c)) => Tagged::Crate(c).serialize(serializer),
            (false, None) => Tagged::<F::Own>::Other(F::description(&self.0)).serialize(serializer),
        }
    }
}

#[cfg(feature = "serde")]
impl<'de, F: Family> serde::Deserialize<'de> for Slot<F> {
    fn deserialize<D: serde::Deserializer<'de>>(
        deserializer: D,
    ) -> std::result::Result<Self, D::Error> {
        let record = if deserializer.is_human_readable() {
            match Readable::<F::Own>::deserialize(deserializer)? {
                Readable::Crate(c) => Tagged::Crate(c),
                Readable::Other(d) => Tagged::Other(d),
            }
        } else {
            Tagged::<F::Own>::deserialize(deserializer)?
        };
        Ok(match record {
            Tagged::Crate(c) => Slot::own(c),
            Tagged::Other(d) => Slot(F::recorded(d)),
        })
    }
}

/// Implements [`Family`] for an operator trait whose crate operators are
/// one type: `family!(Marker, dyn Trait, Own, "name")`.
macro_rules! family {
    ($marker:ident, $dyn:ty, $own:ty, $name:literal) => {
        /// The family of operators of this trait, for [`Slot`](crate::slot::Slot).
        #[derive(Debug)]
        pub(crate) struct $marker;

        impl $crate::slot::Family for $marker {
            type Dyn = $dyn;
            type Own = $own;
            fn description(op: &Self::Dyn) -> String {
                op.description()
            }
            fn own(op: &Self::Dyn) -> Option<Self::Own> {
                let any: &dyn std::any::Any = op;
                any.downcast_ref::<$own>().cloned()
            }
            fn from_own(own: Self::Own) -> std::sync::Arc<Self::Dyn> {
                std::sync::Arc::new(own)
            }
            fn recorded(description: String) -> std::sync::Arc<Self::Dyn> {
                std::sync::Arc::new($crate::slot::Recorded {
                    family: $name,
                    description,
                })
            }
        }
    };
}
pub(crate) use family;
