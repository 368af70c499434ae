//! Exact export: rational Bézier segments and control quaternions equal the motion.

use nalgebra::{Point3, Quaternion};
use rational_motion::{Coupling, Error, FitOptions, HermiteData, Method, fit};
use rational_motion_testkit::SmoothMotion;
use rational_motion_tests::{five_positions, positions};

#[test]
fn bezier_evaluation_equals_the_motion() {
    let mut datasets = vec![five_positions()];
    for seed in 0..30 {
        let d = SmoothMotion::new(seed).sample_uniform(0.0, 0.4, 9);
        if let Ok(h) = HermiteData::new(&positions(&d))
            && fit(&h, &FitOptions::DEFAULT).is_ok()
        {
            datasets.push(h);
        }
        if datasets.len() >= 6 {
            break;
        }
    }
    assert!(datasets.len() >= 6);
    let points = [
        Point3::origin(),
        Point3::new(1.0, 0.5, -0.7),
        Point3::new(-2.0, 3.0, 0.25),
    ];
    for data in &datasets {
        for method in [
            Method::Degree5(Coupling::Local),
            Method::Degree6(Coupling::Coupled),
            Method::Degree4,
        ] {
            let m = fit(data, &FitOptions::DEFAULT.with_method(method.clone())).unwrap();
            for k in 0..m.segment_count() {
                for p in points {
                    let b = m.bezier(k, p).unwrap();
                    assert!(b.weights.iter().all(|w| *w > 0.0));
                    for j in 0..=20 {
                        let t = j as f64 / 20.0;
                        let exact = m.point(k as f64 + t, p).unwrap();
                        let err = (b.eval(t) - exact).norm() / exact.coords.norm().max(1.0);
                        assert!(err < 1e-12, "{method} segment {k} t {t}: {err:e}");
                    }
                    // end control points are the end positions of the point
                    assert!(
                        (b.control_points[0] - m.point(k as f64, p).unwrap()).norm()
                            < 1e-12 * b.control_points[0].coords.norm().max(1.0)
                    );
                }
                // control quaternions reproduce q(t) by de Casteljau
                let cq = m.control_quaternions(k).unwrap();
                for t in [0.0, 0.37, 1.0] {
                    let mut c: [Quaternion<f64>; 4] = cq;
                    for level in (1..4).rev() {
                        for i in 0..level {
                            c[i] = c[i] * (1.0 - t) + c[i + 1] * t;
                        }
                    }
                    let q = m.segments()[k].q().eval(t);
                    assert!((c[0] - q).norm() < 1e-13 * q.norm());
                }
            }
        }
    }
}

#[test]
fn segment_indices_are_checked() {
    let m = fit(&five_positions(), &FitOptions::DEFAULT).unwrap();
    assert_eq!(
        m.bezier(2, Point3::origin()).unwrap_err(),
        Error::SegmentOutOfRange {
            segment: 2,
            segments: 2
        }
    );
    assert!(m.control_quaternions(5).is_err());
}
