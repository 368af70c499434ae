//! Given angular velocities oblique to the turn the rotations make: a tumbling body's keys,
//! pose-only but for one position whose exact angular velocity is turned by α away from
//! itself. In both layouts every direction within 90° of the exact one fits, through the
//! keys and along the given direction (with times: the given velocity, magnitude included);
//! beyond 90° it fits or is refused with advice, never a panic or a NaN. The triple layout
//! does it with speed floors (maths §4b), the key layout by clamping its spline (maths (K4)).

use nalgebra::{Quaternion, Rotation3, Unit, Vector3};
use rational_motion::{Error, FitOptions, HermiteData, Layout, Position, RationalMotion, fit};
use rational_motion_testkit::{Samples, TumblingBody};
use rational_motion_tests::states_in_time;

/// ω = 2 vec(U Q̄)/|Q|² of a velocity quaternion.
fn omega(q: Quaternion<f64>, u: Quaternion<f64>) -> Vector3<f64> {
    (u * q.conjugate()).imag() * 2.0 / q.norm_squared()
}

/// The exact angular velocity at position `p`, turned by `degrees` about the axis
/// `which` (0 or 1) of two orthogonal to it.
fn turned(d: &Samples, p: usize, which: usize, degrees: f64) -> Vector3<f64> {
    let w = omega(d.rotations[p], d.velocities[p]);
    let e1 = w.cross(&Vector3::x()).normalize();
    let axis = if which == 0 {
        e1
    } else {
        w.normalize().cross(&e1)
    };
    Rotation3::from_axis_angle(&Unit::new_normalize(axis), degrees.to_radians()) * w
}

fn keys(d: &Samples, timed: bool, p: usize, given: Vector3<f64>) -> Vec<Position> {
    (0..d.rotations.len())
        .map(|l| {
            let mut k = Position::from_quaternion(d.centers[l], d.rotations[l]);
            if timed {
                k = k.at_time(d.s[l]);
            }
            if l == p {
                k = k.with_angular_velocity(given);
            }
            k
        })
        .collect()
}

/// One case of the sweep: the samples, the position given a velocity and whether the
/// keys have times, with that velocity and the keys.
struct Case<'a> {
    d: &'a Samples,
    timed: bool,
    p: usize,
    given: Vector3<f64>,
    keys: Vec<Position>,
    name: String,
}

/// Every case of the sweep at the angles `degrees`: 9 and 17 keys, with and without times,
/// the velocity at a first, a middle and an interior position, turned about either axis.
fn each_case(degrees: &[f64], mut f: impl FnMut(Case)) {
    let body = TumblingBody::new(6.0);
    for count in [9usize, 17] {
        let d = body.sample_uniform(count);
        for timed in [false, true] {
            for p in [0usize, 3, 4] {
                for which in 0..2 {
                    for &angle in degrees {
                        let given = turned(&d, p, which, angle);
                        f(Case {
                            d: &d,
                            timed,
                            p,
                            given,
                            keys: keys(&d, timed, p, given),
                            name: format!(
                                "{count} keys, timed {timed}, position {p}, axis {which}, {angle}°"
                            ),
                        });
                    }
                }
            }
        }
    }
}

fn fitted(keys: &[Position], layout: Layout) -> Result<RationalMotion, Error> {
    fit(
        &HermiteData::new(keys)?,
        &FitOptions::DEFAULT.with_layout(layout),
    )
}

/// The parameter u of position `l`.
fn parameter(m: &RationalMotion, l: usize) -> f64 {
    m.key_parameters()[l]
}

const LAYOUTS: [Layout; 2] = [Layout::Keys, Layout::Triples];

#[test]
fn every_direction_within_a_right_angle_of_the_turn_fits() {
    let degrees: Vec<f64> = (0..9).map(|i| f64::from(i) * 10.0).collect();
    each_case(&degrees, |c| {
        for layout in LAYOUTS {
            let name = &format!("{} {layout}", c.name);
            let m = fitted(&c.keys, layout).unwrap_or_else(|e| panic!("{name}: {e}"));
            // through every key
            for (l, key) in c.keys.iter().enumerate() {
                let pose = match key.time {
                    Some(t) => m.at_time(t).unwrap(),
                    None => m.pose(parameter(&m, l)).unwrap(),
                };
                let q = pose.rotation.into_inner();
                let dot = q.coords.dot(&key.rotation.normalize().coords).abs();
                assert!(1.0 - dot < 1e-12, "{name}: position {l}");
                assert!((pose.translation.vector - key.center).norm() < 1e-12);
            }
            if c.timed {
                // the given angular velocity itself, per time unit
                let s = m.state_at_time(c.d.s[c.p]).unwrap();
                let error = (s.angular_velocity - c.given).norm() / c.given.norm();
                assert!(error < 1e-9, "{name}: ω off by {error:e}");
                states_in_time(&m, 600, name);
            } else {
                // its direction, forwards (from the left at an interior knot, the same as from
                // the right by G¹)
                let w = m.angular_velocity(parameter(&m, c.p)).unwrap();
                // (the sine, as acos near 1 resolves only 1e-8)
                let sine = w.cross(&c.given).norm() / (w.norm() * c.given.norm());
                assert!(
                    w.dot(&c.given) > 0.0 && sine < 1e-9,
                    "{name}: {sine:e} rad from the given"
                );
            }
        }
    });
}

#[test]
fn directions_against_the_turn_fit_or_are_refused_with_advice() {
    let degrees: Vec<f64> = (10..18).map(|i| f64::from(i) * 10.0).collect();
    let mut counts = [(0, 0); 2];
    each_case(&degrees, |c| {
        for (i, layout) in LAYOUTS.into_iter().enumerate() {
            match fitted(&c.keys, layout) {
                Ok(m) => {
                    counts[i].0 += 1;
                    if c.timed {
                        states_in_time(&m, 200, &c.name);
                    }
                }
                Err(e) => {
                    counts[i].1 += 1;
                    let text = e.to_string();
                    assert!(text.contains("drop"), "{} {layout}: {text}", c.name);
                    assert!(
                        text.contains("segment") || text.contains("position"),
                        "{}: {text}",
                        c.name
                    );
                    if layout == Layout::Keys {
                        // the key layout names the position and says why
                        assert!(
                            text.starts_with(&format!(
                                "position {}: the given angular velocity points",
                                c.p
                            )) && text.contains("check its sign"),
                            "{}: {text}",
                            c.name
                        );
                    }
                }
            }
        }
    });
    // the key layout honours a timed velocity up to 120° off the turn and refuses the rest
    // (measured: 33 of 192 fit); the triple layout fits at least as many as before its speed
    // floors (45 of the 192 then; 61 now)
    println!(
        "key layout {:?}, triple layout {:?} (fit, refused)",
        counts[0], counts[1]
    );
    assert!(counts[0].0 > 0 && counts[0].1 > 0, "{counts:?}");
    assert!(counts[1].0 >= 45 && counts[1].1 > 0, "{counts:?}");
}

#[test]
fn a_velocity_slightly_off_the_turn_at_the_first_key_fits() {
    // the case users bring: an angular velocity typed by hand, 10° off the exact one at the
    // start of 17 keys. Before the speed floors the energy took its factor below zero and
    // the fit was refused ("points against the turn").
    let d = TumblingBody::new(6.0).sample_uniform(17);
    for timed in [false, true] {
        let m = fitted(&keys(&d, timed, 0, turned(&d, 0, 0, 10.0)), Layout::Triples).unwrap();
        let diagnostics = &m.diagnostics()[0];
        assert!(diagnostics.admissible, "timed {timed}");
        let m = fitted(&keys(&d, timed, 0, turned(&d, 0, 0, 10.0)), Layout::Auto).unwrap();
        assert_eq!(m.layout(), Layout::Keys);
    }
}
