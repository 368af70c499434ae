//! Criterion benchmarks: `cargo bench -p rational-motion-benches`, one bench target per
//! solver crate (`--bench <name>` to profile one alone). See `benches/benches/`.
