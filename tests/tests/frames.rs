//! Fits that do not depend on the world frame (maths §5, local frames): every method and
//! mode gives the moved motion when the data are moved, down to offsets of 1e6 and scales
//! from 1e-6 to 1e6 (interpolating to 1e-9 of the data's spread, or to the rounding of the
//! stored coordinates where that is coarser); coupled fits still minimise the total energy;
//! implausible fits are flagged.

use nalgebra::{Isometry3, Point3, Translation3, UnitQuaternion, Vector3};
use rational_motion::{
    Coupling, FitOptions, Frame, HermiteData, Method, Mode, Position, RationalMotion, Warning, fit,
};
use rational_motion_testkit::{HelicalMotion, SmoothMotion};
use rational_motion_tests::{poses, positions};

fn every_option() -> Vec<FitOptions> {
    let mut out = Vec::new();
    for method in [
        Method::Natural,
        Method::FixedBeta(None),
        Method::Degree4,
        Method::Degree5(Coupling::Local),
        Method::Degree5(Coupling::Coupled),
        Method::Degree6(Coupling::Local),
        Method::Degree6(Coupling::Coupled),
    ] {
        for mode in [Mode::Lenient, Mode::Strict] {
            out.push(
                FitOptions::DEFAULT
                    .with_method(method.clone())
                    .with_mode(mode),
            );
        }
    }
    out
}

/// The positions moved by the rigid motion `g` (centres and rotations, and the derivative
/// data with them: velocity quaternions turn with the rotation, tangents with the world).
fn moved(p: &[Position], g: &Isometry3<f64>) -> Vec<Position> {
    p.iter()
        .map(|x| {
            let r = g.rotation.quaternion();
            Position {
                center: g.transform_point(&Point3::from(x.center)).coords,
                rotation: r * x.rotation,
                time: x.time,
                linear_velocity: x.linear_velocity.map(|v| g.rotation * v),
                velocity: x.velocity.map(|v| match v {
                    rational_motion::Velocity::Quaternion(u) => {
                        rational_motion::Velocity::Quaternion(r * u)
                    }
                    rational_motion::Velocity::Fixed(w) => {
                        rational_motion::Velocity::Fixed(g.rotation * w)
                    }
                    body => body,
                }),
                tangent: x.tangent.map(|t| g.rotation * t),
            }
        })
        .collect()
}

/// The largest distance, relative to `size`, between the body points of `a` mapped by `g`
/// and those of `b`, over samples of every segment and the corners of a box.
fn difference(a: &RationalMotion, b: &RationalMotion, g: &Isometry3<f64>, size: f64) -> f64 {
    let corners = rational_motion::box_corners(&[-0.5, -0.4, -0.3].into(), &[0.5, 0.4, 0.3].into());
    let mut worst = 0.0f64;
    for u in a.uniform_parameters(16) {
        for c in corners {
            let pa = g.transform_point(&a.point(u, c).unwrap());
            let pb = b.point(u, c).unwrap();
            worst = worst.max((pa - pb).norm() / size);
        }
    }
    worst
}

fn spread(p: &[Position]) -> f64 {
    let mean = p.iter().map(|x| x.center).sum::<Vector3<f64>>() / p.len() as f64;
    p.iter()
        .map(|x| (x.center - mean).norm())
        .fold(0.0, f64::max)
}

#[test]
fn every_method_and_mode_is_invariant_under_rigid_motions_of_the_world() {
    let data = [
        positions(&SmoothMotion::new(3).sample_uniform(0.0, 0.35, 9)),
        poses(&SmoothMotion::new(5).sample_uniform(0.0, 0.35, 9)),
    ];
    let turn = UnitQuaternion::from_euler_angles(0.7, -0.4, 2.1);
    for p in &data {
        let size = spread(p);
        for options in every_option() {
            let Ok(reference) = fit(&HermiteData::new(p).unwrap(), &options) else {
                // strict mode may refuse these data (β ≤ 0 of degree 4): then it must
                // refuse the moved data as well
                for offset in [1e3, 1e6] {
                    let g = Isometry3::from_parts(
                        Translation3::new(offset, -0.7 * offset, 0.3 * offset),
                        turn,
                    );
                    assert!(fit(&HermiteData::new(&moved(p, &g)).unwrap(), &options).is_err());
                }
                continue;
            };
            for offset in [1e3, 1e6] {
                let g = Isometry3::from_parts(
                    Translation3::new(offset, -0.7 * offset, 0.3 * offset),
                    turn,
                );
                let m = fit(&HermiteData::new(&moved(p, &g)).unwrap(), &options)
                    .unwrap_or_else(|e| panic!("{} at offset {offset}: {e}", options.method));
                let d = difference(&reference, &m, &g, size);
                // the moved data themselves are rounded to offset·ε (7e-11 of their spread
                // at 1e6), and a method passes that on times its condition: method (b)'s
                // forced β (9) are the worst conditioned, measured 3.5e-9 at 1e6
                let tolerance = if options.method == Method::Degree4 {
                    1e-8
                } else {
                    1e-9
                };
                assert!(
                    d < tolerance,
                    "{} {:?} offset {offset}: {d:e}",
                    options.method,
                    options.mode
                );
                // the energies are the same too
                for (a, b) in reference.diagnostics().iter().zip(m.diagnostics()) {
                    let rel = (a.energy.total - b.energy.total).abs() / a.energy.total;
                    assert!(
                        rel < 1e3 * tolerance,
                        "{}: {} vs {}",
                        options.method,
                        a.energy.total,
                        b.energy.total
                    );
                }
            }
        }
    }
}

#[test]
fn the_given_frame_keeps_the_source_behaviour() {
    // the source's degree 5 depends on the origin: moved by (500, 200, 0) its energy on the
    // five-position example changes (49.07 → 103.93 coupled, the measurement);
    // in local frames it does not
    let p = rational_motion_tests::spec_positions(&[0.0, 0.5, 1.0, 1.5, 2.0]);
    let g = Isometry3::translation(500.0, 200.0, 0.0);
    let total = |p: &[Position], frame: Frame| -> f64 {
        let options = FitOptions::DEFAULT
            .with_method(Method::Degree5(Coupling::Coupled))
            .with_frame(frame);
        fit(&HermiteData::new(p).unwrap(), &options)
            .unwrap()
            .diagnostics()
            .iter()
            .map(|d| d.energy.total)
            .sum()
    };
    let (given, given_moved) = (total(&p, Frame::Given), total(&moved(&p, &g), Frame::Given));
    assert!((given - 49.833).abs() < 1e-3, "{given}");
    assert!(given_moved > 2.0 * given, "{given} {given_moved}");
    let (local, local_moved) = (total(&p, Frame::Local), total(&moved(&p, &g), Frame::Local));
    assert!(
        (local - local_moved).abs() < 1e-9 * local,
        "{local} {local_moved}"
    );
    println!(
        "coupled deg5 total energy: given frame {given:.3} (moved {given_moved:.3}), local frames {local:.3}"
    );
}

#[test]
fn offsets_of_a_million_and_scales_from_a_micrometre_to_a_thousand_kilometres() {
    let base = positions(&HelicalMotion::new(4).sample_uniform(0.3, 9));
    for scale in [1e-6, 1e-3, 1.0, 1e3, 1e6] {
        for offset in [0.0, 1e6] {
            let p: Vec<Position> = base
                .iter()
                .map(|x| Position {
                    center: x.center * scale + Vector3::new(offset, -offset, 0.5 * offset),
                    ..*x
                })
                .collect();
            let size = spread(&p);
            for options in every_option() {
                if options.method == Method::Degree4 && options.mode == Mode::Strict {
                    continue; // forces β; may be ≤ 0 on these data (refused, tested elsewhere)
                }
                // fixed β are lengths in the data's units: β = 1 at a micrometre scale would
                // be a million times the data's size
                let options = if options.method == Method::FixedBeta(None) {
                    options.with_method(Method::FixedBeta(Some(vec![scale; p.len()])))
                } else {
                    options
                };
                let m = fit(&HermiteData::new(&p).unwrap(), &options).unwrap_or_else(|e| {
                    panic!("{} scale {scale} offset {offset}: {e}", options.method)
                });
                let mut worst = 0.0f64;
                for (k, d) in m.diagnostics().iter().enumerate() {
                    for (i, t) in [0.0, d.t2, 1.0].into_iter().enumerate() {
                        let c = m.segments()[k].center(t).0;
                        worst = worst.max((c - p[2 * k + i].center).norm() / size);
                    }
                }
                // the centres themselves are only stored to the ulp of the offset: at a
                // micrometre's spread a million away that is 1e-4 of the spread
                let stored = 4.0 * f64::EPSILON * offset / size;
                assert!(
                    worst <= 1e-9 + stored,
                    "{} scale {scale} offset {offset}: residual {worst:e}",
                    options.method
                );
            }
        }
    }
}

#[test]
fn coupled_fits_minimise_the_total_energy_over_local_frames() {
    // the shared β of the coupled mode minimise Σ_k E_k, each E_k computed in its segment's
    // frame: perturbing any β (refitting with those fixed β) raises the total
    let p = positions(&SmoothMotion::new(3).sample_uniform(0.0, 0.35, 9));
    let data = HermiteData::new(&p).unwrap();
    let coupled = fit(
        &data,
        &FitOptions::DEFAULT.with_method(Method::Degree5(Coupling::Coupled)),
    )
    .unwrap();
    let beta: Vec<f64> = coupled
        .diagnostics()
        .iter()
        .flat_map(|d| [d.beta[0], d.beta[1]])
        .chain([coupled.diagnostics().last().unwrap().beta[2]])
        .collect();
    let total = |beta: Vec<f64>| -> f64 {
        fit(
            &data,
            &FitOptions::DEFAULT.with_method(Method::FixedBeta(Some(beta))),
        )
        .unwrap()
        .diagnostics()
        .iter()
        .map(|d| d.energy.total)
        .sum()
    };
    let best = total(beta.clone());
    let claimed: f64 = coupled.diagnostics().iter().map(|d| d.energy.total).sum();
    assert!((best - claimed).abs() < 1e-9 * claimed, "{best} {claimed}");
    for i in 0..beta.len() {
        for step in [-1e-3, 1e-3] {
            let mut b = beta.clone();
            b[i] *= 1.0 + step;
            assert!(total(b) > best, "β{i} × (1 {step:+})");
        }
    }
}

#[test]
fn a_turn_of_nearly_180_degrees_between_keys_is_flagged() {
    // five positions along a line, the body turning a little except between positions 2
    // and 3, where it turns by 179°: which way it turns is decided by a hair. In the key
    // layout that is what is flagged (its centre stays on the line); in the triple layout
    // the rotation's cubic dips towards the origin of ℍ, and the centre path swings far
    // outside the data
    let angles = [
        0.0,
        0.1,
        0.2,
        0.2 + 179f64.to_radians(),
        0.3 + 179f64.to_radians(),
    ];
    let p: Vec<Position> = angles
        .iter()
        .enumerate()
        .map(|(i, a)| {
            Position::new(
                [i as f64, 0.1 * i as f64, 0.0],
                UnitQuaternion::from_euler_angles(0.1 * a, 0.05, *a),
            )
        })
        .collect();
    let keys = fit(&HermiteData::new(&p).unwrap(), &FitOptions::DEFAULT).unwrap();
    let w = keys.warnings();
    assert!(
        matches!(w[..], [Warning::AmbiguousTurn { segment: 2, positions: (2, 3), angle }] if angle.to_degrees() > 175.0),
        "{w:?}"
    );
    assert!(
        w[0].to_string()
            .starts_with("segment 2 (positions 2–3): the rotation turns by 178.1°"),
        "{}",
        w[0]
    );
    assert!(
        !rational_motion_cli::check::check_report(
            &keys,
            Point3::origin(),
            Point3::new(1.0, 1.0, 1.0)
        )
        .ok
    );
    let m = fit(
        &HermiteData::new(&p).unwrap(),
        &FitOptions::DEFAULT.with_layout(rational_motion::Layout::Triples),
    )
    .unwrap();
    let w = m.warnings();
    println!("{w:?}");
    assert!(
        w.iter().any(|w| w.segment() == 1),
        "segment 1 (positions 2–4) is flagged: {w:?}"
    );
    let text = w
        .iter()
        .map(ToString::to_string)
        .collect::<Vec<_>>()
        .join("\n");
    assert!(text.contains("segment 1 (positions 2–4)"), "{text}");
    // the check fails on it
    let report =
        rational_motion_cli::check::check_report(&m, Point3::origin(), Point3::new(1.0, 1.0, 1.0));
    assert!(!report.ok && !report.warnings.is_empty());
    // smooth data are not flagged
    let smooth = fit(
        &HermiteData::new(&positions(
            &SmoothMotion::new(3).sample_uniform(0.0, 0.35, 9),
        ))
        .unwrap(),
        &FitOptions::DEFAULT,
    )
    .unwrap();
    assert!(smooth.warnings().is_empty(), "{:?}", smooth.warnings());
    let _ = Warning::Excursion {
        segment: 0,
        positions: (0, 2),
        ratio: 0.0,
    };
}
