//! The integration tests, as modules of one test binary: one link instead
//! of one per file, the pattern cargo itself uses. `no_alloc` stays a
//! binary of its own, since it installs a counting global allocator.

mod common;

mod batch;
mod cec2006;
mod checkpoint;
mod cmaes;
mod constraints;
mod derivatives;
mod engines;
mod epsilon;
mod extreme_bounds;
mod files;
mod formation;
mod formation_derivatives;
mod formations;
mod fuzz_regressions;
mod integrate;
mod islands;
mod json_roundtrip;
mod lanes;
mod local;
mod multi;
mod no_fly_zones;
mod operators;
mod problem_identity;
mod recheck;
mod reflections;
mod run;
mod scenario_file;
mod shade;
mod slot_assignment;
mod test_functions;
mod user_engine;
