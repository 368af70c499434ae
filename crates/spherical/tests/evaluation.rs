//! Evaluation of the spline: segment lookup, rotation, angular velocity, sign alignment.

use crate::common;

use common::fit;
use nalgebra::UnitQuaternion;
use rational_motion_quat::rotation_angle;
use rational_motion_spherical::{Mode, SphericalSpline};
use rational_motion_testkit::{SmoothMotion, spec};

fn five() -> SphericalSpline {
    let d = spec::five_positions();
    fit(&d.rotations, &d.velocities, Mode::Strict).unwrap()
}

#[test]
fn locate_follows_the_knot_convention() {
    let s = five();
    assert_eq!(s.segment_count(), 2);
    assert_eq!(s.locate(0.0).unwrap(), (0, 0.0));
    assert_eq!(s.locate(0.25).unwrap(), (0, 0.25));
    assert_eq!(s.locate(1.0).unwrap(), (0, 1.0)); // u = k is the end of segment k
    assert_eq!(s.locate(1.5).unwrap(), (1, 0.5));
    assert_eq!(s.locate(2.0).unwrap(), (1, 1.0));
}

#[test]
fn the_spline_passes_through_every_position() {
    let d = spec::five_positions();
    let s = five();
    for (k, seg) in s.segments().iter().enumerate() {
        for (i, t) in seg.nodes().into_iter().enumerate() {
            let got = s.rotation(k as f64 + t).unwrap();
            let want = UnitQuaternion::from_quaternion(d.rotations[2 * k + i]);
            assert!(got.angle_to(&want) < 1e-14);
            let m = s.rotation_matrix(k as f64 + t).unwrap();
            assert!((m - want.to_rotation_matrix().matrix()).norm() < 1e-14);
        }
    }
}

#[test]
fn angular_velocity_matches_finite_differences_of_the_rotation() {
    let s = five();
    let h = 1e-6;
    for u in [0.1, 0.7, 1.3, 1.9] {
        let r0 = s.rotation_matrix(u - h).unwrap();
        let r1 = s.rotation_matrix(u + h).unwrap();
        let rdot = (r1 - r0) / (2.0 * h);
        let r = s.rotation_matrix(u).unwrap();
        // fixed frame: Ṙ = [ω]× R; body frame: Ṙ = R [ω_b]×
        let w = s.angular_velocity_fixed(u).unwrap();
        let wb = s.angular_velocity_body(u).unwrap();
        assert!((rdot - w.cross_matrix() * r).norm() < 1e-7 * w.norm().max(1.0));
        assert!((rdot - r * wb.cross_matrix()).norm() < 1e-7 * w.norm().max(1.0));
        assert!((r * wb - w).norm() < 1e-13 * w.norm().max(1.0));
    }
}

#[test]
fn at_the_data_the_angular_velocity_is_phi_times_the_data_velocity() {
    // q'(tᵢ) = μQ + λφU ⇒ ω(tᵢ) = φᵢ · ω of the data (the μ part only changes |q|).
    let d = spec::five_positions();
    let s = five();
    for (k, seg) in s.segments().iter().enumerate() {
        for (i, t) in seg.nodes().into_iter().enumerate() {
            if k > 0 && i == 0 {
                continue; // u = k is evaluated on segment k − 1 (its φ₃)
            }
            let p = 2 * k + i;
            let data_w =
                rational_motion_quat::angular_velocity_fixed(&d.rotations[p], &d.velocities[p]);
            let w = s.angular_velocity_fixed(k as f64 + t).unwrap();
            assert!((w - data_w * seg.phi()[i]).norm() < 1e-12 * w.norm());
        }
    }
}

#[test]
fn sign_flips_are_aligned_and_reported() {
    let motion = SmoothMotion::new(3);
    let mut d = motion.sample_uniform(0.0, 0.4, 9);
    let clean = fit(&d.rotations, &d.velocities, Mode::Strict).unwrap();
    assert!(
        common::keys(&d.rotations, &d.velocities)
            .unwrap()
            .flipped()
            .is_empty()
    );
    for p in [2, 3, 7] {
        d.rotations[p] = -d.rotations[p];
        d.velocities[p] = -d.velocities[p];
    }
    let flipped = fit(&d.rotations, &d.velocities, Mode::Strict).unwrap();
    // 2 flipped, 3 then agrees with the flipped 2? No: 3 was flipped too, so relative to
    // the aligned 2 it must be flipped back; 7 likewise.
    assert_eq!(
        common::keys(&d.rotations, &d.velocities).unwrap().flipped(),
        &[2, 3, 7]
    );
    for j in 0..=40 {
        let u = j as f64 / 10.0;
        let a = clean.q(u).unwrap();
        let b = flipped.q(u).unwrap();
        assert!(rotation_angle(&a, &b) < 1e-13, "u = {u}");
    }
}

#[test]
fn scaled_inputs_give_the_same_spline() {
    // Q is normalised with its U; U's length only rescales φ.
    let d = spec::three_positions();
    let base = fit(&d.rotations, &d.velocities, Mode::Strict).unwrap();
    let r: Vec<_> = d.rotations.iter().map(|q| q * 3.0).collect();
    let v: Vec<_> = d
        .velocities
        .iter()
        .zip([2.0, 5.0, 0.5])
        .map(|(u, s)| u * (3.0 * s))
        .collect();
    let scaled = fit(&r, &v, Mode::Strict).unwrap();
    let (a, b) = (&base.segments()[0], &scaled.segments()[0]);
    assert!((a.t2() - b.t2()).abs() < 1e-14);
    for (i, s) in [2.0, 5.0, 0.5].iter().enumerate() {
        assert!((a.phi()[i] - b.phi()[i] * s).abs() < 1e-13 * a.phi()[i]);
    }
    assert!((a.q().eval(0.4) - b.q().eval(0.4)).norm() < 1e-14);
}
