//! `spherical/segment`: one segment of the spherical solve (α's, closed form, cubic
//! coefficients, admissibility) on the SPEC §6 data.

// Bench code: fixed, valid data; a panic is a broken benchmark, not a user crash.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use rational_motion_spherical::SphericalSegment;
use rational_motion_testkit::spec;
use std::hint::black_box;

fn segment(c: &mut Criterion) {
    let (q, u) = spec::three_positions().segment_quaternions(0);
    c.bench_function("spherical/segment", |b| {
        b.iter(|| SphericalSegment::solve(0, black_box(&q), black_box(&u)).unwrap())
    });
    // the double-double path, taken when positions are close (0.03 apart)
    let (q, u) = spec::close_positions().segment_quaternions(0);
    assert!(SphericalSegment::solve(0, &q, &u).unwrap().alphas.accurate);
    c.bench_function("spherical/segment_close", |b| {
        b.iter(|| SphericalSegment::solve(0, black_box(&q), black_box(&u)).unwrap())
    });
}

criterion_group!(benches, segment);
criterion_main!(benches);
