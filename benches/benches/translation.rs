//! `translation/{fixed,deg4,deg5,deg6}`: one segment's translational part, the spherical
//! part given, on a segment of the benchmark motion (the data of `motion/fit_*`: smooth,
//! each energy integral settles in one Gauss–Kronrod application, as on most data).
//! `translation/*_spec` repeat them on the worked example's segment, whose large swings
//! (φ₃ = 4.1) make each integral take three applications at 1e-12.

use criterion::{Criterion, criterion_group, criterion_main};
use rational_motion_benches::{SEED, SPACING};
use rational_motion_spherical::SphericalSegment;
use rational_motion_testkit::{HelicalMotion, Samples, spec};
use rational_motion_translation::{
    QUADRATURE_TOLERANCE, SegmentInput, SegmentMethod, Settings, solve_segment,
};
use std::hint::black_box;

fn input(d: &Samples) -> SegmentInput {
    let (q, u) = d.segment_quaternions(0);
    let s = SphericalSegment::solve(&q, &u).unwrap();
    SegmentInput::new(&s, d.segment_centers(0), d.segment_tangents(0))
}

fn segment(c: &mut Criterion) {
    let typical = input(&HelicalMotion::new(SEED).sample_uniform(SPACING, 3));
    let spec = input(&spec::three_positions());
    let settings = Settings::new(0.5, QUADRATURE_TOLERANCE).unwrap();
    for (suffix, input) in [("", &typical), ("_spec", &spec)] {
        for (name, method) in [
            ("fixed", SegmentMethod::FixedBeta([1.0; 3])),
            ("deg4", SegmentMethod::Degree4),
            ("deg5", SegmentMethod::Degree5),
            ("deg6", SegmentMethod::Degree6),
        ] {
            c.bench_function(&format!("translation/{name}{suffix}"), |b| {
                b.iter(|| solve_segment(black_box(input), method, &settings).unwrap())
            });
        }
    }
}

criterion_group!(benches, segment);
criterion_main!(benches);
