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
    // the vectorised batches: poses, body points, states
    let us: Vec<f64> = m.uniform_parameters(10).collect();
    let mut points = vec![nalgebra::Point3::origin(); us.len()];
    let mut states = vec![m.state(0.0).unwrap(); us.len()];
    let info = measure(|| {
        m.poses_into(&us, &mut out).unwrap();
        m.points_into(&us, [1.0, 0.0, 0.0], &mut points).unwrap();
        m.states_into(&us, &mut states).unwrap();
    });
    assert_eq!(info.count_total, 0, "{info:?}");
}

#[test]
fn single_segment_solves_allocate_nothing() {
    let d = spec::three_positions();
    let (q, u) = d.segment_quaternions(0);
    let (qc, uc) = spec::close_positions().segment_quaternions(0);
    let seg = SphericalSegment::solve(&q, &u).unwrap();
    let input = SegmentInput::new(&seg, d.segment_centers(0), d.segment_tangents(0));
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

/// A fit at 10× the positions: a few buffers per stage (with the parallel feature rayon's
/// work splitting adds a few), never one per segment: O(N) memory in O(1) allocations.
fn assert_buffers_bounded(
    small: &allocation_counter::AllocationInfo,
    large: &allocation_counter::AllocationInfo,
) {
    assert!(
        large.count_total <= 100 && large.count_total < small.count_total + 30,
        "{small:?} {large:?}"
    );
    let ratio = large.bytes_total as f64 / small.bytes_total as f64;
    assert!(
        (5.0..15.0).contains(&ratio),
        "bytes grow by {ratio} for 10× the positions"
    );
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
        assert_buffers_bounded(&small, &large);
    }
}

#[test]
fn default_fits_of_poses_allocate_a_bounded_number_of_buffers() {
    // the default options on pose-only data, untimed and timed: the key layout
    let poses = |n: usize, timed: bool| -> HermiteData {
        let d = HelicalMotion::new(1).sample_uniform(0.4, n);
        let p: Vec<rational_motion::Position> = d
            .rotations
            .iter()
            .zip(&d.centers)
            .enumerate()
            .map(|(i, (q, c))| {
                let p = rational_motion::Position::from_quaternion(*c, *q);
                if timed { p.at_time(0.4 * i as f64) } else { p }
            })
            .collect();
        HermiteData::new(&p).unwrap()
    };
    for timed in [false, true] {
        let run = |n: usize| {
            let d = poses(n, timed);
            measure(|| {
                std::hint::black_box(fit(&d, &FitOptions::DEFAULT).unwrap());
            })
        };
        let (small, large) = (run(201), run(2001));
        println!(
            "default, timed {timed}: N = 200: {} allocations, {} bytes; N = 2000: {} allocations, {} bytes",
            small.count_total, small.bytes_total, large.count_total, large.bytes_total
        );
        assert_buffers_bounded(&small, &large);
    }
}

#[test]
fn evaluation_at_times_allocates_nothing() {
    // a key-layout motion through 2001 timed poses; 10 000 times, into a caller's buffer
    let d = HelicalMotion::new(2).sample_uniform(0.05, 2001);
    let keys: Vec<rational_motion::Position> = d
        .rotations
        .iter()
        .zip(&d.centers)
        .enumerate()
        .map(|(i, (q, c))| {
            rational_motion::Position::from_quaternion(*c, *q).at_time(0.01 * i as f64)
        })
        .collect();
    let m = fit(&HermiteData::new(&keys).unwrap(), &FitOptions::DEFAULT).unwrap();
    assert_eq!(m.layout(), rational_motion::Layout::Keys);
    let times: Vec<f64> = (0..10_000).map(|j| 20.0 * f64::from(j) / 9_999.0).collect();
    let mut out = vec![Isometry3::identity(); times.len()];
    let info = measure(|| {
        m.poses_at_times_into(&times, &mut out).unwrap();
    });
    assert_eq!(info.count_total, 0, "{info:?}");
    // the same poses as one at a time, and the keys at their times
    assert_eq!(out[1234], m.at_time(times[1234]).unwrap());
    assert_eq!(m.poses_at_times(&times).unwrap(), out);
    let at = m.poses_at_times(&[0.0, 5.0]).unwrap();
    assert!((at[1].translation.vector - d.centers[500]).norm() < 1e-12);
    // a time outside the range names its index
    let e = m.poses_at_times(&[1.0, 25.0]).unwrap_err();
    assert!(
        matches!(e, rational_motion::Error::TimeOutOfRange { index: 1, .. }),
        "{e:?}"
    );
    assert!(
        e.to_string()
            .starts_with("time 1 of the list, 25, is outside the motion's times 0 … 20"),
        "{e}"
    );
}

#[test]
fn a_fit_with_cut_intervals_holds_its_segments_in_a_tight_buffer() {
    // on the random walk a few intervals turn far enough that their centre is cut into
    // pieces (maths (K8)): more segments than intervals. Their vector grows to what it
    // holds and an eighth more, not to twice the intervals (the vector's own doubling): the
    // fit's peak here was 3.4 times the segments' bytes (2.41 MB for 2 002 segments of 352
    // bytes, 0.70 MB), now 2.5 times (1.77 MB); the rest is the splines' and nodes' arrays
    let walk = rational_motion_tests::random_walk(2001, 0);
    let d = HermiteData::new(&walk).unwrap();
    let mut motion = None;
    let info = measure(|| motion = Some(fit(&d, &FitOptions::DEFAULT).unwrap()));
    let motion = motion.unwrap();
    let segments = motion.segment_count();
    assert!(
        segments > walk.len() - 1,
        "{segments} segments: no interval cut"
    );
    let held = (segments * std::mem::size_of::<rational_motion::MotionSegment>()) as u64;
    println!(
        "{segments} segments ({held} bytes): peak {} bytes, {} allocated",
        info.bytes_max, info.bytes_total
    );
    assert!(
        info.bytes_max < 3 * held,
        "peak {} bytes for {held} bytes of segments",
        info.bytes_max
    );
}
