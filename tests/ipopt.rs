//! IPOPT as the local stage's solver, as a test binary of its own: a build
//! with the `ipopt` feature then compiles these tests, not the whole suite
//! again. The tests themselves are in `suite/ipopt.rs`.

#[allow(dead_code)]
#[path = "suite/common/mod.rs"]
mod common;

#[path = "suite/ipopt.rs"]
mod ipopt;
