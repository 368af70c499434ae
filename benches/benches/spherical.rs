//! `spherical/segment`: one segment of the spherical solve (α's, closed form, cubic
//! coefficients, admissibility) on the SPEC §6 data.

// Bench code: fixed, valid data; a panic is a broken benchmark, not a user crash.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use rational_motion_spherical::SphericalSegment;
use rational_motion_testkit::spec;
use std::hint::black_box;

fn segment(c: &mut Criterion) {
    let d = spec::three_positions();
    let q = [d.rotations[0], d.rotations[1], d.rotations[2]];
    let u = [d.velocities[0], d.velocities[1], d.velocities[2]];
    c.bench_function("spherical/segment", |b| {
        b.iter(|| SphericalSegment::solve(0, black_box(&q), black_box(&u)).unwrap())
    });
    // the double-double path, taken when positions are close (0.03 apart)
    let close = spec::sample(&[0.5, 0.53, 0.56]);
    let q = [close.rotations[0], close.rotations[1], close.rotations[2]];
    let u = [
        close.velocities[0],
        close.velocities[1],
        close.velocities[2],
    ];
    assert!(SphericalSegment::solve(0, &q, &u).unwrap().alphas.accurate);
    c.bench_function("spherical/segment_close", |b| {
        b.iter(|| SphericalSegment::solve(0, black_box(&q), black_box(&u)).unwrap())
    });
}

criterion_group!(benches, segment);
criterion_main!(benches);
