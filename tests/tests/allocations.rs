//! Hot paths allocate nothing; a fit allocates a fixed number of buffers whatever N.
//! (allocation-counter replaces the global allocator in this test binary and counts the
//! allocations of the calling thread.)

// Test code: a panic here is a failing test, not a crash a user can reach.
#![allow(clippy::unwrap_used, clippy::expect_used, clippy::panic)]

use allocation_counter::measure;
use nalgebra::Isometry3;
use rational_motion::{Coupling, FitOptions, HermiteData, Method, fit};
use rational_motion_spherical::SphericalSegment;
use rational_motion_testkit::{HelicalMotion, spec};
use rational_motion_tests::positions;
use rational_motion_translation::{
    QUADRATURE_TOLERANCE, SegmentInput, SegmentMethod, solve_segment,
};

fn data(count: usize) -> HermiteData {
    let p = positions(&HelicalMotion::new(1).sample_uniform(0.4, count));
    HermiteData::new(&p).unwrap()
}

#[test]
fn evaluation_allocates_nothing() {
    let m = fit(&data(201), Method::Degree5, &FitOptions::default()).unwrap();
    let mut out = vec![Isometry3::identity(); 100 * 10 + 1];
    let info = measure(|| {
        let mut acc = 0.0;
        for j in 0..=1000 {
            acc += m.pose(j as f64 / 10.0).unwrap().translation.x;
            acc += m
                .point_velocity(j as f64 / 10.0, &nalgebra::Vector3::x())
                .unwrap()
                .y;
        }
        m.sample_uniform_into(10, &mut out).unwrap();
        std::hint::black_box(acc);
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}

#[test]
fn single_segment_solves_allocate_nothing() {
    let d = spec::three_positions();
    let (q, u) = d.segment_quaternions(0);
    let (qc, uc) = spec::close_positions().segment_quaternions(0);
    let seg = SphericalSegment::solve(0, &q, &u).unwrap();
    let input = SegmentInput::new(
        &seg,
        [d.centers[0], d.centers[1], d.centers[2]],
        [d.tangents[0], d.tangents[1], d.tangents[2]],
        0,
    )
    .unwrap();
    let info = measure(|| {
        std::hint::black_box(SphericalSegment::solve(0, &q, &u).unwrap());
        std::hint::black_box(SphericalSegment::solve(0, &qc, &uc).unwrap());
        for method in [
            SegmentMethod::Fixed([1.0; 3]),
            SegmentMethod::Degree4,
            SegmentMethod::Degree5,
            SegmentMethod::Degree6,
        ] {
            // the SPEC segment subdivides its integrals: the subinterval store is on the stack too
            std::hint::black_box(
                solve_segment(&input, method, 0.5, QUADRATURE_TOLERANCE, 0).unwrap(),
            );
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}

#[test]
fn fits_allocate_a_bounded_number_of_buffers_of_size_linear_in_n() {
    let run = |n: usize, method: Method, coupling: Coupling| {
        let d = data(n);
        let options = FitOptions {
            coupling,
            ..Default::default()
        };
        measure(|| {
            std::hint::black_box(fit(&d, method, &options).unwrap());
        })
    };
    for (method, coupling) in [
        (Method::Degree5, Coupling::Local),
        (Method::Degree6, Coupling::Coupled),
    ] {
        let small = run(201, method, coupling);
        let large = run(2001, method, coupling);
        println!(
            "{method} {coupling:?}: N = 100: {} allocations, {} bytes; N = 1000: {} allocations, {} bytes",
            small.count_total, small.bytes_total, large.count_total, large.bytes_total
        );
        // a few buffers per stage (with the parallel feature rayon's work splitting adds
        // a few), never one per segment: O(N) memory in O(1) allocations
        assert!(
            large.count_total <= 100 && large.count_total < small.count_total + 30,
            "{small:?} {large:?}"
        );
        let ratio = large.bytes_total as f64 / small.bytes_total as f64;
        assert!(
            (5.0..15.0).contains(&ratio),
            "bytes grow by {ratio} for 10× the segments"
        );
    }
}
