//! The workspace's integration tests, one binary (as nalgebra's `tests/lib.rs`): each file
//! beside this one is a module, so the facade, the CLI's library and their dependencies are
//! compiled and linked into one test executable instead of one per file. Run one file's tests
//! with a filter: `cargo test -p rational-motion-tests --test integration real_logs::`.

mod allocations;
mod approximation;
mod bad_input;
mod coverage;
mod defaults;
mod degenerate;
mod estimation;
mod evaluation;
mod examples;
mod export;
mod files;
mod foundation;
mod frames;
mod fuzz_regressions;
mod inputs;
mod junctions;
mod key_layout;
mod long_motion;
mod noise;
mod nurbs;
mod oblique;
mod properties;
mod real_logs;
mod snapshots;
mod tidy;
mod time;
