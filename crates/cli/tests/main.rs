//! The integration tests of this crate, one binary: each file beside this one is a module
//! (one link of the crate and its dependencies instead of one per file). One file's tests:
//! `cargo test --test integration <file>::`.

mod cli;
mod human;
mod logs;
mod readme;
mod unix;
