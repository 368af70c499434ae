//! Instruction counts of the hot paths, for `valgrind --tool=callgrind`: the timings of
//! a shared VM vary by ±30 %, instruction counts do not.
//!
//! `cargo build --profile bench -p rational-motion-benches --example instructions`, then
//! run `valgrind --tool=callgrind target/release/examples/instructions OP N` for two
//! iteration counts N₁ < N₂: (I₂ − I₁)/(N₂ − N₁) is the cost of one operation without
//! the set-up. OP is `spherical_segment`, `translation_deg5`, `motion_pose`,
//! `motion_pose_at_time`, `poses_into` (N batches of 100 001 poses), `fit_walk` (one fit of N
//! keys) or `fit_log` (N fits of the recorded log of 20 000 timed poses, validation included).

use rational_motion::{FitOptions, fit};
use rational_motion_benches::{SEED, SPACING, data};
use rational_motion_spherical::SphericalSegment;
use rational_motion_testkit::{HelicalMotion, spec};
use rational_motion_translation::{
    QUADRATURE_TOLERANCE, SegmentInput, SegmentMethod, Settings, solve_segment,
};
use std::hint::black_box;

fn main() {
    let args: Vec<String> = std::env::args().collect();
    let op = args.get(1).map_or("", String::as_str);
    let n: usize = args.get(2).and_then(|s| s.parse().ok()).unwrap_or(1000);
    match op {
        "spherical_segment" => {
            let (q, u) = spec::three_positions().segment_quaternions(0);
            for _ in 0..n {
                black_box(SphericalSegment::solve(black_box(&q), black_box(&u)).unwrap());
            }
        }
        "translation_deg5" => {
            let d = HelicalMotion::new(SEED).sample_uniform(SPACING, 3);
            let (q, u) = d.segment_quaternions(0);
            let s = SphericalSegment::solve(&q, &u).unwrap();
            let input = SegmentInput::new(&s, d.segment_centers(0), d.segment_tangents(0));
            let settings = Settings::new(0.5, QUADRATURE_TOLERANCE).unwrap();
            for _ in 0..n {
                black_box(
                    solve_segment(black_box(&input), SegmentMethod::Degree5, &settings).unwrap(),
                );
            }
        }
        "motion_pose" => {
            let m = fit(&data(2001), &FitOptions::DEFAULT).unwrap();
            let mut u = 0.0;
            for _ in 0..n {
                // a deterministic walk over the segments (no RNG cost inside the loop)
                u += 0.618_033_988_749_894_9 * 997.0;
                if u >= 1000.0 {
                    u -= 1000.0;
                }
                black_box(m.pose(black_box(u)).unwrap());
            }
        }
        "motion_pose_at_time" => {
            // the motion of `motion_pose` with the uneven key times of the criterion bench
            let timed = rational_motion_benches::timed_poses(2001);
            let m = fit(
                &rational_motion::HermiteData::new(&timed).unwrap(),
                &FitOptions::DEFAULT,
            )
            .unwrap();
            let (a, b) = m.time_range().unwrap();
            let mut tau = a;
            for _ in 0..n {
                tau += 0.618_033_988_749_894_9 * 0.997 * (b - a);
                if tau >= b {
                    tau -= b - a;
                }
                black_box(m.at_time(black_box(tau)).unwrap());
            }
        }
        "poses_into" => {
            // N batches of 100 001 poses of the 2001-position motion (100 a segment)
            let m = fit(&data(2001), &FitOptions::DEFAULT).unwrap();
            let us: Vec<f64> = m.uniform_parameters(100).collect();
            let mut out = vec![nalgebra::Isometry3::identity(); us.len()];
            for _ in 0..n {
                m.poses_into(black_box(&us), &mut out).unwrap();
                black_box(&out);
            }
        }
        "fit_walk" => {
            // one default fit of a random walk of N rotations (the key layout; under
            // `valgrind --tool=dhat`, the bytes it allocates and touches per key)
            let walk =
                rational_motion::HermiteData::new(&rational_motion_benches::random_walk(n, 0))
                    .unwrap();
            black_box(fit(black_box(&walk), &FitOptions::DEFAULT).unwrap());
        }
        "fit_log" => {
            // `motion/fit_log`: validating and fitting the recorded log of 20 000 timed poses,
            // N times
            let log = rational_motion_benches::recorded_log();
            for _ in 0..n {
                let data = rational_motion::HermiteData::new(black_box(&log)).unwrap();
                black_box(fit(&data, &FitOptions::DEFAULT).unwrap());
            }
        }
        _ => panic!(
            "usage: instructions spherical_segment|translation_deg5|motion_pose|motion_pose_at_time|fit_walk|fit_log N"
        ),
    }
}
