//! `spherical/segment`: one segment of the spherical solve (α's, closed form, cubic
//! coefficients, admissibility) on the worked example's data.

use criterion::{Criterion, criterion_group, criterion_main};
use rational_motion_spherical::SphericalSegment;
use rational_motion_testkit::spec;
use std::hint::black_box;

fn segment(c: &mut Criterion) {
    let (q, u) = spec::three_positions().segment_quaternions(0);
    c.bench_function("spherical/segment", |b| {
        b.iter(|| SphericalSegment::solve(black_box(&q), black_box(&u)).unwrap())
    });
    // the double-double path, taken when positions are close (0.03 apart)
    let (q, u) = spec::close_positions().segment_quaternions(0);
    assert!(
        SphericalSegment::solve(&q, &u)
            .unwrap()
            .alphas()
            .is_some_and(|a| a.accurate())
    );
    c.bench_function("spherical/segment_close", |b| {
        b.iter(|| SphericalSegment::solve(black_box(&q), black_box(&u)).unwrap())
    });
}

criterion_group!(benches, segment);
criterion_main!(benches);
