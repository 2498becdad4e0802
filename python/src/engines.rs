//! Engines by name, with settings given as a JSON object of overrides on
//! the engine's defaults: the Python classes' keyword arguments. Each
//! override is checked on its own, so that an error names the setting.

use hpsoga::{AnyEngine, Cmaes, De, Ga, Hpsoga, Lshade, Pso};
use serde::Serialize;
use serde::de::DeserializeOwned;
use serde_json::{Map, Value};

use crate::errors::{to_py, value_error};
use pyo3::PyResult;

/// The engines the package offers, by the name Python uses, with the
/// crate's name for each.
pub const ENGINES: [(&str, &str); 7] = [
    ("pso", "PSO"),
    ("ga", "GA"),
    ("hpsoga", "HPSOGA"),
    ("de", "jDE"),
    ("lshade", "L-SHADE"),
    ("jso", "jSO"),
    ("cmaes", "CMA-ES"),
];

fn known_names() -> String {
    ENGINES.map(|(name, _)| name).join(", ")
}

/// The engine `name` (any case) for a problem of `dimension` variables,
/// with `overrides` (a JSON object) on its defaults, checked.
pub fn build(name: &str, overrides: &Value, dimension: usize) -> PyResult<AnyEngine> {
    described(name, overrides, dimension).map(|(engine, _)| engine)
}

/// Every setting of the engine `name` for `dimension` variables, with
/// `overrides` applied, as a JSON object.
pub fn settings(name: &str, overrides: &Value, dimension: usize) -> PyResult<Value> {
    described(name, overrides, dimension).map(|(_, settings)| settings)
}

/// The engine and its settings as they were read back.
fn described(name: &str, overrides: &Value, dimension: usize) -> PyResult<(AnyEngine, Value)> {
    let key = name.to_ascii_lowercase().replace(['-', '_'], "");
    let overrides = match overrides {
        Value::Object(map) => map,
        Value::Null => &Map::new(),
        other => {
            return Err(value_error(format!(
                "engine settings must be a mapping, not {other}"
            )));
        }
    };
    match key.as_str() {
        "pso" => typed(Pso::new(), overrides, "PSO", Pso::validate),
        "ga" => typed(Ga::new(), overrides, "GA", Ga::validate),
        "hpsoga" => typed(Hpsoga::new(), overrides, "HPSOGA", Hpsoga::validate),
        "de" | "jde" => typed(De::new(), overrides, "jDE", De::validate),
        "lshade" => typed(
            Lshade::new(dimension),
            overrides,
            "L-SHADE",
            Lshade::validate,
        ),
        "jso" => typed(Lshade::jso(dimension), overrides, "jSO", Lshade::validate),
        "cmaes" => typed(Cmaes::new(dimension), overrides, "CMA-ES", Cmaes::validate),
        _ => Err(value_error(format!(
            "unknown engine {name:?}: the engines are {}",
            known_names()
        ))),
    }
}

fn typed<E>(
    defaults: E,
    overrides: &Map<String, Value>,
    engine: &str,
    validate: fn(&E) -> hpsoga::Result<()>,
) -> PyResult<(AnyEngine, Value)>
where
    E: Serialize + DeserializeOwned,
    AnyEngine: From<E>,
{
    let (value, settings) = with_overrides(&defaults, overrides, engine)?;
    validate(&value).map_err(to_py)?;
    Ok((AnyEngine::from(value), settings))
}

/// `defaults` with each override applied in turn (nested objects merged
/// key by key), read back after each so that a bad one is named; with
/// the settings as they were last read back.
pub fn with_overrides<T: Serialize + DeserializeOwned>(
    defaults: &T,
    overrides: &Map<String, Value>,
    what: &str,
) -> PyResult<(T, Value)> {
    let mut current = serde_json::to_value(defaults).map_err(|e| value_error(e.to_string()))?;
    let mut value: T =
        serde_json::from_value(current.clone()).map_err(|e| value_error(e.to_string()))?;
    for (key, given) in overrides {
        let mut next = current.clone();
        merge(&mut next, key, given);
        value = serde_json::from_value(next.clone())
            .map_err(|e| value_error(format!("{what} setting {key:?} = {given}: {e}")))?;
        // serde ignores names it does not know; a setting that reads back
        // without the key was not a setting at all.
        let read_back = serde_json::to_value(&value).map_err(|e| value_error(e.to_string()))?;
        if let Some((path, known)) = missing(key, given, &read_back, &current) {
            return Err(value_error(format!(
                "{what} has no setting {path:?}; the settings there are {}",
                known.join(", ")
            )));
        }
        current = read_back;
    }
    Ok((value, current))
}

/// Whether `old` and `new` are two variants of one enum as serde writes
/// them (an object of one key, the variant's name): `new` then replaces
/// `old` instead of merging into it.
fn another_variant(old: &Map<String, Value>, new: &Map<String, Value>) -> bool {
    old.len() == 1 && new.len() == 1 && old.keys().next() != new.keys().next()
}

/// Sets `object[key]` to `given`, merging into an object already there
/// when both are objects (so that `{"swarm": {"c1": 2.1}}` changes one
/// value of the swarm's move and keeps the rest), unless `given` names
/// another variant of an enum (`{"crossover": {"Blend": {"alpha": 0.5}}}`
/// where the default is `{"SimulatedBinary": {...}}`).
fn merge(object: &mut Value, key: &str, given: &Value) {
    let Some(map) = object.as_object_mut() else {
        return;
    };
    match (map.get_mut(key), given) {
        (Some(Value::Object(old)), Value::Object(new)) if !another_variant(old, new) => {
            for (k, v) in new {
                let mut inner = Value::Object(std::mem::take(old));
                merge(&mut inner, k, v);
                if let Value::Object(m) = inner {
                    *old = m;
                }
            }
        }
        _ => {
            map.insert(key.to_string(), given.clone());
        }
    }
}

/// The first key of `given` (at `key` in the settings) that the settings
/// read back do not have, as a dotted path, with the keys that level does
/// have (from `before`, the settings before this override).
fn missing(
    key: &str,
    given: &Value,
    read_back: &Value,
    before: &Value,
) -> Option<(String, Vec<String>)> {
    let keys_of = |v: &Value| -> Vec<String> {
        v.as_object()
            .map(|m| m.keys().cloned().collect())
            .unwrap_or_default()
    };
    let Some(found) = read_back.get(key) else {
        return (!given.is_null()).then(|| (key.to_string(), keys_of(before)));
    };
    let (Value::Object(inner), Value::Object(_)) = (given, found) else {
        return None;
    };
    let below = before.get(key).unwrap_or(&Value::Null);
    inner.iter().find_map(|(k, v)| {
        missing(k, v, found, below).map(|(path, known)| (format!("{key}.{path}"), known))
    })
}
