//! `translation/{fixed,deg4,deg5,deg6}`: one segment's translational part, the spherical
//! part given, on a segment of the benchmark motion (the data of `motion/fit_*`: smooth,
//! each energy integral settles in one Gauss–Kronrod application, as on most data).
//! `translation/*_spec` repeat them on the SPEC §6 segment, whose large swings
//! (φ₃ = 4.1) make each integral take three applications at 1e-12.

// Bench code: fixed, valid data; a panic is a broken benchmark, not a user crash.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic, missing_docs)]

use criterion::{Criterion, criterion_group, criterion_main};
use rational_motion_benches::{SEED, SPACING};
use rational_motion_spherical::{Mode, SphericalSpline};
use rational_motion_testkit::{HelicalMotion, Samples, spec};
use rational_motion_translation::{
    QUADRATURE_TOLERANCE, SegmentInput, SegmentMethod, solve_segment,
};
use std::hint::black_box;

fn input(d: &Samples) -> SegmentInput {
    let s = SphericalSpline::fit(&d.rotations[..3], &d.velocities[..3], Mode::Strict).unwrap();
    SegmentInput::new(
        &s.segments()[0],
        [d.centers[0], d.centers[1], d.centers[2]],
        [d.tangents[0], d.tangents[1], d.tangents[2]],
        0,
    )
    .unwrap()
}

fn segment(c: &mut Criterion) {
    let typical = input(&HelicalMotion::new(SEED).sample_uniform(SPACING, 3));
    let spec = input(&spec::three_positions());
    for (suffix, input) in [("", &typical), ("_spec", &spec)] {
        for (name, method) in [
            ("fixed", SegmentMethod::Fixed([1.0; 3])),
            ("deg4", SegmentMethod::Degree4),
            ("deg5", SegmentMethod::Degree5),
            ("deg6", SegmentMethod::Degree6),
        ] {
            c.bench_function(&format!("translation/{name}{suffix}"), |b| {
                b.iter(|| {
                    solve_segment(black_box(input), method, 0.5, QUADRATURE_TOLERANCE, 0).unwrap()
                })
            });
        }
    }
}

criterion_group!(benches, segment);
criterion_main!(benches);
