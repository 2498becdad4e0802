//! How a scenario file writes its values: lengths in km or in m, arrays
//! of an exact length, and refusals that name the key.

use nalgebra::Vector3;

use crate::error::{Error, Result};

use super::scenario::MAX_DISTANCE;

pub(super) const KM: f64 = 1000.0;

/// An array of exactly `K` numbers (integers or floats), or the error
/// that says how many: serde's own arrays ignore extra elements.
pub(super) fn exactly<'de, D, const K: usize>(
    d: D,
) -> std::result::Result<Option<[f64; K]>, D::Error>
where
    D: serde::Deserializer<'de>,
{
    use serde::de::{self, IgnoredAny, SeqAccess, Visitor};
    struct Exactly<const K: usize>;
    impl<'de, const K: usize> Visitor<'de> for Exactly<K> {
        type Value = [f64; K];
        fn expecting(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
            write!(f, "an array of exactly {K} numbers")
        }
        fn visit_seq<A: SeqAccess<'de>>(
            self,
            mut seq: A,
        ) -> std::result::Result<[f64; K], A::Error> {
            let mut out = [0.0; K];
            for (i, slot) in out.iter_mut().enumerate() {
                *slot = seq
                    .next_element::<f64>()?
                    .ok_or_else(|| de::Error::invalid_length(i, &self))?;
            }
            if seq.next_element::<IgnoredAny>()?.is_some() {
                return Err(de::Error::custom(format!(
                    "an array of more than {K} numbers, expected exactly {K} numbers"
                )));
            }
            Ok(out)
        }
    }
    d.deserialize_seq(Exactly::<K>).map(Some)
}

pub(super) fn refuse(reason: impl Into<String>) -> Error {
    Error::Format {
        what: "scenario file",
        reason: reason.into(),
    }
}

/// `value`, refused naming `key` unless it is finite.
pub(super) fn finite(key: &str, value: f64) -> Result<f64> {
    if value.is_finite() {
        Ok(value)
    } else {
        Err(refuse(format!("{key} = {value} is not finite")))
    }
}

pub(super) fn finite_all<const K: usize>(key: &str, values: [f64; K]) -> Result<[f64; K]> {
    for (i, v) in values.iter().enumerate() {
        finite(&format!("{key}[{i}]"), *v)?;
    }
    Ok(values)
}

/// `metres` (given as `value` under `key`), refused unless its magnitude
/// is at most [`MAX_DISTANCE`]: beyond it a flight cannot be simulated.
pub(super) fn within_reach(key: &str, value: f64, metres: f64) -> Result<f64> {
    if metres.abs() > MAX_DISTANCE {
        return Err(refuse(format!(
            "{key} = {value:?} is beyond MAX_DISTANCE ({MAX_DISTANCE:e} m) from the origin"
        )));
    }
    Ok(metres)
}

/// Numbers given in `unit` metres, each finite and within reach; in m.
pub(super) fn lengths<const K: usize>(key: &str, values: [f64; K], unit: f64) -> Result<[f64; K]> {
    let mut out = finite_all(key, values)?;
    for (i, (m, v)) in out.iter_mut().zip(values).enumerate() {
        *m = within_reach(&format!("{key}[{i}]"), v, v * unit)?;
    }
    Ok(out)
}

/// A length given in km or in m, not both; in m.
pub(super) fn length(key: &str, km: Option<f64>, m: Option<f64>) -> Result<Option<f64>> {
    match (km, m) {
        (Some(_), Some(_)) => Err(refuse(format!("give {key}_km or {key}_m, not both"))),
        (Some(k), None) => {
            let key = format!("{key}_km");
            within_reach(&key, k, finite(&key, k)? * KM).map(Some)
        }
        (None, Some(m)) => {
            let key = format!("{key}_m");
            within_reach(&key, m, finite(&key, m)?).map(Some)
        }
        (None, None) => Ok(None),
    }
}

/// A point given in km or in m (exactly one); in m.
pub(super) fn point(key: &str, km: Option<[f64; 3]>, m: Option<[f64; 3]>) -> Result<Vector3<f64>> {
    match (km, m) {
        (Some(_), Some(_)) => Err(refuse(format!("give {key}_km or {key}_m, not both"))),
        (Some(k), None) => Ok(Vector3::from(lengths(&format!("{key}_km"), k, KM)?)),
        (None, Some(m)) => Ok(Vector3::from(lengths(&format!("{key}_m"), m, 1.0)?)),
        (None, None) => Err(refuse(format!("{key}_km (or {key}_m) is required"))),
    }
}

/// The kilometres that read back as exactly `metres`, if a float has them.
pub(super) fn exact_km(metres: f64) -> Option<f64> {
    let k = metres / KM;
    [k, k.next_down(), k.next_up()]
        .into_iter()
        .find(|&c| c * KM == metres)
}
