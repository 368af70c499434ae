//! One NURBS per body point: every weight positive after splitting, the curve equal to
//! the motion's sampled path, and G¹ fits joined C¹ in homogeneous form
//! (maths §10, "NURBS export").

use nalgebra::{Point3, UnitQuaternion, Vector3};
use rand::rngs::StdRng;
use rand::{RngExt, SeedableRng};
use rational_motion::nurbs::KnotContinuity;
use rational_motion::{
    Coupling, FitOptions, HermiteData, Layout, Method, Position, RationalMotion, fit,
};

/// Nine pose-only keys of a random motion turning by `step` radians per key (about a
/// random axis that changes from key to key) while the centre wanders.
fn large_rotations(seed: u64, step: f64) -> Vec<Position> {
    let mut rng = StdRng::seed_from_u64(seed);
    let mut q = UnitQuaternion::identity();
    let mut c = Vector3::zeros();
    (0..9)
        .map(|_| {
            let axis = Vector3::new(
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
                rng.random_range(-1.0..1.0),
            )
            .normalize();
            let p = Position::new(c, q);
            q = UnitQuaternion::from_scaled_axis(axis * step * rng.random_range(0.7..1.0)) * q;
            c += Vector3::new(
                1.0,
                rng.random_range(-0.5..0.5),
                rng.random_range(-0.5..0.5),
            );
            p
        })
        .collect()
}

/// The largest distance between the NURBS and the motion's path of `point` over 40 values
/// of u per segment, relative to the path's size.
fn deviation(m: &RationalMotion, point: Point3<f64>) -> (f64, usize) {
    let path = m.nurbs(point).unwrap();
    let n = m.segment_count();
    let mut worst: f64 = 0.0;
    let mut size: f64 = 0.0;
    let first = m.pose(0.0).unwrap().transform_point(&point);
    for j in 0..=40 * n {
        let u = j as f64 / 40.0;
        let exact = m.pose(u).unwrap().transform_point(&point);
        let on_curve = path.curve().eval(path.curve_parameter(u));
        worst = worst.max((exact - on_curve).norm());
        size = size.max((exact - first).norm());
    }
    // every weight positive: the curve type refuses anything else, checked again here
    assert!(path.curve().weights().iter().all(|w| *w > 0.0));
    (worst / size, path.splits().0)
}

#[test]
fn large_rotation_fits_export_with_positive_weights_and_match_the_motion() {
    let mut split = 0;
    let mut fits = 0;
    let mut worst: f64 = 0.0;
    for (seed, layout) in (0..12).flat_map(|s| [(s, Layout::Auto), (s, Layout::Triples)]) {
        for step in [1.0, 2.0, 3.0] {
            let keys = large_rotations(seed, step);
            let options = FitOptions::DEFAULT.with_layout(layout);
            let Ok(m) = fit(&HermiteData::new(&keys).unwrap(), &options) else {
                panic!("seed {seed}, step {step}, {layout}: the fit refused");
            };
            fits += 1;
            for point in [
                Point3::origin(),
                Point3::new(1.0, 0.5, -0.5),
                Point3::new(-2.0, 3.0, 1.0),
            ] {
                let (d, s) = deviation(&m, point);
                assert!(d < 1e-12, "seed {seed}, step {step}, point {point}: {d:e}");
                worst = worst.max(d);
                // the key layout's cubics through unit keys keep |q|² near 1: no splits
                if layout == Layout::Triples {
                    split += s;
                } else {
                    assert_eq!(s, 0, "seed {seed}, step {step}");
                }
            }
        }
    }
    assert_eq!(fits, 72);
    // the triple layout's wilder cubics do exercise the splitting
    assert!(split > 0, "no segment needed splitting");
    println!("{split} segment paths split; worst deviation {worst:e} of the path size");
}

/// Counts the junction knots of `path` by continuity, checking that each knot's
/// multiplicity is the one its continuity claims (C¹: degree − 1) and that G¹ is real.
fn junction_continuity(path: &rational_motion::PathNurbs) -> [usize; 3] {
    let mut counts = [0; 3];
    let multiplicities = path.curve().distinct_knots();
    for (k, (_, m)) in path.knots().iter().zip(&multiplicities[1..]) {
        match k.continuity {
            KnotContinuity::C1 => {
                assert_eq!(*m, 5, "{k:?}");
                counts[0] += 1;
            }
            KnotContinuity::G1 => {
                assert_eq!(*m, 6, "{k:?}");
                counts[1] += 1;
            }
            _ => {
                assert_eq!(*m, 6, "{k:?}");
                counts[2] += 1;
            }
        }
        if k.continuity != KnotContinuity::C0 {
            assert!(k.tangent_angle <= 1e-8, "{k:?}");
        }
    }
    counts
}

#[test]
fn g1_fits_join_g1_everywhere_and_c1_where_claimed() {
    // smooth data, 0.1 rad per key: G¹ everywhere, C¹ in homogeneous form at all but the
    // knots where a chain of C¹ knots is cut (its spans leave [1/100, 100]: maths §10)
    let d = rational_motion_testkit::HelicalMotion::new(1).sample_uniform(0.4, 33);
    let keys: Vec<Position> = d
        .rotations
        .iter()
        .zip(&d.centers)
        .map(|(q, c)| Position::from_quaternion(*c, *q))
        .collect();
    let data = HermiteData::new(&keys).unwrap();
    for options in [
        FitOptions::DEFAULT,
        FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Coupled)),
    ] {
        let m = fit(&data, &options).unwrap();
        for point in [Point3::new(1.0, 0.5, -0.5), Point3::new(0.0, 2.0, 0.0)] {
            let path = m.nurbs(point).unwrap();
            let c = junction_continuity(&path);
            assert!(
                c[0] >= 13 && c[2] == 0,
                "{options:?}: {c:?} {:?}",
                path.knots()
            );
            assert!(deviation(&m, point).0 < 1e-12);
        }
    }
    // large rotations (0.5 rad per key, pose only): G¹ at every junction, C¹ where the
    // condition (10.3) allows
    let mut total = [0; 3];
    for seed in 0..12 {
        let keys = large_rotations(seed, 0.5);
        let m = fit(&HermiteData::new(&keys).unwrap(), &FitOptions::DEFAULT).unwrap();
        let c = junction_continuity(&m.nurbs(Point3::new(1.0, 0.5, -0.5)).unwrap());
        assert_eq!(c[2], 0, "seed {seed}: a kink in a G¹ fit");
        for i in 0..3 {
            total[i] += c[i];
        }
    }
    println!("0.5 rad per key: {total:?} junctions C¹, G¹, C0");
    assert!(total[0] > total[1], "{total:?}");
}

#[test]
fn local_fits_show_their_kinks() {
    let keys = large_rotations(7, 0.5);
    let data = HermiteData::new(&keys).unwrap();
    let local = fit(
        &data,
        &FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Local)),
    )
    .unwrap();
    let path = local.nurbs(Point3::new(1.0, 0.5, -0.5)).unwrap();
    let kinks = path
        .knots()
        .iter()
        .filter(|k| k.junction && k.continuity == KnotContinuity::C0)
        .count();
    assert_eq!(kinks, 3, "{:?}", path.knots());
    assert_eq!(path.worst_junction(), Some(KnotContinuity::C0));
}
