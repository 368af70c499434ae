//! Pose-only input through the facade: plain waypoints fit, pass through the data, and the
//! fit records that the derivative data were estimated.

use nalgebra::UnitQuaternion;
use rational_motion::{FitOptions, HermiteData, fit};
use rational_motion_testkit::spec;
use rational_motion_tests::poses;

#[test]
fn pose_only_waypoints_fit_and_pass_through_the_data() {
    // 17 poses of the worked example's curve, no derivatives
    let s: Vec<f64> = (0..=16).map(|i| i as f64 / 8.0).collect();
    let data = HermiteData::new(&poses(&spec::sample(&s))).unwrap();
    assert!(data.rotations().pose_only() && data.centers().estimated());
    let motion = fit(&data, &FitOptions::DEFAULT).unwrap();
    assert!(motion.info().estimated_velocities && motion.info().estimated_tangents);
    for (k, d) in motion.diagnostics().iter().enumerate() {
        for (i, t) in [0.0, d.t2, 1.0].into_iter().enumerate() {
            let pose = motion.pose(k as f64 + t).unwrap();
            let p = 2 * k + i;
            assert!((pose.translation.vector - spec::center(s[p]).0).norm() < 1e-11);
            let want = UnitQuaternion::from_quaternion(spec::rotation(s[p]).0);
            assert!(pose.rotation.angle_to(&want) < 1e-12);
        }
    }
}
