//! The helical test motion is what the benchmarks need: long, smooth and admissible.

use rational_motion_testkit::HelicalMotion;

#[test]
fn velocities_are_the_derivatives() {
    let m = HelicalMotion::new(3);
    let h = 1e-6;
    for s in [0.0, 1.7, 40.0] {
        let (q, u) = m.rotation(s);
        assert!((q.norm() - 1.0).abs() < 1e-14 && q.dot(&u).abs() < 1e-14);
        let fd = (m.rotation(s + h).0 - m.rotation(s - h).0) / (2.0 * h);
        assert!((fd - u).norm() < 1e-8);
        let fdc = (m.center(s + h).0 - m.center(s - h).0) / (2.0 * h);
        assert!((fdc - m.center(s).1).norm() < 1e-7);
    }
}
