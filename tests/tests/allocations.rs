//! Hot paths allocate nothing; a fit allocates a fixed number of buffers whatever N.
//! (allocation-counter replaces the global allocator in this test binary and counts the
//! allocations of the calling thread.)

use allocation_counter::measure;
use nalgebra::Isometry3;
use rational_motion::{Coupling, FitOptions, HermiteData, Method, fit};
use rational_motion_spherical::SphericalSegment;
use rational_motion_testkit::{HelicalMotion, spec};
use rational_motion_tests::positions;
use rational_motion_translation::{SegmentInput, SegmentMethod, Settings, solve_segment};

fn data(count: usize) -> HermiteData {
    let p = positions(&HelicalMotion::new(1).sample_uniform(0.4, count));
    HermiteData::new(&p).unwrap()
}

#[test]
fn evaluation_allocates_nothing() {
    let m = fit(&data(201), &FitOptions::DEFAULT).unwrap();
    let mut out = vec![Isometry3::identity(); 100 * 10 + 1];
    let info = measure(|| {
        let mut acc = 0.0;
        for j in 0..=1000 {
            acc += m.pose(j as f64 / 10.0).unwrap().translation.x;
            acc += m
                .point_velocity(j as f64 / 10.0, [1.0, 0.0, 0.0])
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
    let seg = SphericalSegment::solve(&q, &u).unwrap();
    let input = SegmentInput::new(&seg, d.segment_centres(0), d.segment_tangents(0));
    let settings = Settings::new(0.5, rational_motion_translation::QUADRATURE_TOLERANCE).unwrap();
    let info = measure(|| {
        std::hint::black_box(SphericalSegment::solve(&q, &u).unwrap());
        std::hint::black_box(SphericalSegment::solve(&qc, &uc).unwrap());
        for method in [
            SegmentMethod::FixedBeta([1.0; 3]),
            SegmentMethod::Degree4,
            SegmentMethod::Degree5,
            SegmentMethod::Degree6,
        ] {
            // the worked example's segment subdivides its integrals: the subinterval store
            // is on the stack too
            std::hint::black_box(solve_segment(&input, method, &settings).unwrap());
        }
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}

#[test]
fn fits_allocate_a_bounded_number_of_buffers_of_size_linear_in_n() {
    let run = |n: usize, method: &Method| {
        let d = data(n);
        let options = FitOptions::DEFAULT.with_method(method.clone());
        measure(|| {
            std::hint::black_box(fit(&d, &options).unwrap());
        })
    };
    for method in [
        Method::Degree5(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
    ] {
        let small = run(201, &method);
        let large = run(2001, &method);
        println!(
            "{method}: N = 100: {} allocations, {} bytes; N = 1000: {} allocations, {} bytes",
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
