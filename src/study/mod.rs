//! Studies on the formation problem: named settings for every engine
//! ([`Preset`]: the paper's Section VI, and the settings that solve best),
//! every engine over many seeds with success rates and a Mann-Whitney test
//! ([`SeedStudy`]), and, with the `serde` feature, the `solution.json`
//! files the paper's experiment writes (`Solution`).
//!
//! This is the layer that knows both the engines and the problem: the
//! [`formation`](crate::formation) module knows no engine, and the engines
//! know no problem.
//!
//! ```
//! use hpsoga::NoObserver;
//! use hpsoga::formation::Scenario;
//! use hpsoga::study::{Algorithm, Preset};
//!
//! let mut preset = Preset::paper();
//! preset.iterations = 2;
//! preset.population = 20;
//! let problem = preset.problem(Scenario::duan2013())?;
//! let report = preset.solve(Algorithm::Hpsoga, &problem, 1, &mut NoObserver)?;
//! assert!(report.evaluations <= preset.budget()?);
//! # Ok::<(), hpsoga::Error>(())
//! ```

mod front;
mod preset;
mod seeds;
#[cfg(feature = "serde")]
mod solution;

pub use front::TimeEffortFront;
pub use preset::{Algorithm, MAX_PRESET_SIZE, Preset, PresetName};
pub use seeds::{Comparison, MAX_SEEDS, SeedRun, SeedStudy, SeedSummary};
#[cfg(feature = "serde")]
pub use solution::{READ_SLACK_ULPS, Solution};
