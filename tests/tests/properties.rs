//! Property tests (proptest) over random admissible data — interpolation, G¹ (coupled:
//! every point; local: the centre), energy minimality, Bézier export = evaluation, JSON
//! round trip — and over random garbage: fitting returns an error or a finite motion,
//! never panics.

use nalgebra::{Point3, Quaternion, Vector3};
use proptest::prelude::*;
use rational_motion::quat::rotation_angle;
use rational_motion::{
    Coupling, FitOptions, HermiteData, Method, Mode, Position, RationalMotion, Velocity,
    box_corners, fit,
};
use rational_motion_testkit::{HelicalMotion, SmoothMotion};
use rational_motion_tests::positions;

fn with(method: Method) -> FitOptions {
    FitOptions::DEFAULT.with_method(method)
}

fn unit_cube() -> [Point3<f64>; 8] {
    box_corners(&Point3::origin(), &Point3::new(1.0, 1.0, 1.0))
}

/// The method of an index 0..4 and a coupling flag.
fn method_of(index: usize, coupled: bool) -> Method {
    let coupling = if coupled {
        Coupling::Coupled
    } else {
        Coupling::Local
    };
    match index {
        0 => Method::FixedBeta(None),
        1 => Method::Degree4,
        2 => Method::Degree5(coupling),
        _ => Method::Degree6(coupling),
    }
}

/// The factor of the rounding bounds below: a relative error of at most $2n\varepsilon$ on
/// each sum $\sum_j a_j t^j$ against $\sum_j |a_j| t^j$ (a standard bound for evaluating
/// polynomials), degree $n = 6$, with a factor of four to spare.
const ROUNDING: f64 = 48.0 * f64::EPSILON;

/// $\sum_j |a_j|\,|t|^j$ and $\sum_j j\,|a_j|\,|t|^{j-1}$ for the coefficients' sizes
/// $|a_j|$: what evaluating a polynomial and its derivative at `t` can round against.
fn size_sums(sizes: impl Iterator<Item = f64>, t: f64) -> [f64; 2] {
    let t = t.abs();
    // power = |t|^j, below = |t|^(j − 1) (0 at j = 0, where the term vanishes anyway)
    let (mut value, mut slope, mut power, mut below) = (0.0, 0.0, 1.0, 0.0);
    for (j, a) in sizes.enumerate() {
        slope += j as f64 * a * below;
        value += a * power;
        below = power;
        power *= t;
    }
    [value, slope]
}

/// A bound on the rounding of the centre $c = w/r$ of segment `k` at `t`:
/// [`ROUNDING`] $\cdot(\sum_j |w_j| t^j + |c| \sum_j |r_j| t^j) / r(t)$. Where the
/// coefficients are of the size of the values this is about $10^{-14}$, below every
/// tolerance of the tests; it takes over only on segments whose coefficients dwarf their
/// values.
fn evaluation_rounding(m: &RationalMotion, k: usize, t: f64) -> f64 {
    let s = &m.segments()[k];
    let [w_abs, _] = size_sums(s.w().coeffs.iter().map(|c| c.norm()), t);
    let [r_abs, _] = size_sums(s.r().coeffs.iter().map(|c| c.abs()), t);
    let (c, _) = s.center(t);
    ROUNDING * (w_abs + c.norm() * r_abs) / s.r().eval(t)
}

/// A bound on the rounding of the body point `p` on segment `k` at `t`: the centre's
/// ([`evaluation_rounding`]) plus the rotation's, [`ROUNDING`] $\cdot Q_0^2/r$ times $|p|$
/// with $Q_0 = \sum_j |q_j| t^j$ (the rotation matrix is quadratic in $q$ over $r$).
fn point_rounding(m: &RationalMotion, k: usize, t: f64, p: &Point3<f64>) -> f64 {
    let s = &m.segments()[k];
    let [q0, _] = size_sums(s.q().coeffs.iter().map(|c| c.norm()), t);
    let rotation = ROUNDING * q0 * q0 / s.r().eval(t);
    evaluation_rounding(m, k, t) + rotation * p.coords.norm()
}

/// A bound on the rounding of the centre's direction of motion on segment `k` at `t`, in
/// radians: the rounding of $c' = (w' - c\,r')/r$ (the bound of [`evaluation_rounding`] on
/// the derivatives' sums, and on $c$ itself times $|r'|$) over $|c'|$.
fn tangent_rounding(m: &RationalMotion, k: usize, t: f64) -> f64 {
    let s = &m.segments()[k];
    let [_, dw_abs] = size_sums(s.w().coeffs.iter().map(|c| c.norm()), t);
    let [_, dr_abs] = size_sums(s.r().coeffs.iter().map(|c| c.abs()), t);
    let (c, dc) = s.center(t);
    let rt = s.r().eval(t);
    let dr = s.r().derivative().eval(t);
    let rounding =
        ROUNDING * (dw_abs + c.norm() * dr_abs) / rt + evaluation_rounding(m, k, t) * dr.abs() / rt;
    rounding / dc.norm()
}

/// A bound on the rounding of the direction of motion of the unit cube's corners on segment
/// `k` at `t`, in radians, the largest over the corners: the centre's velocity's rounding
/// ([`tangent_rounding`]) plus the rotation's, [`ROUNDING`] $\cdot(2 Q_0 Q_1 + Q_0^2
/// |r'|/r)/r$ times the corner's distance from the centre, with $Q_0 = \sum_j |q_j| t^j$ and
/// $Q_1 = \sum_j j |q_j| t^{j-1}$ (the rotation matrix is quadratic in $q$ over $r$), over
/// the corner's speed.
fn corner_rounding(m: &RationalMotion, k: usize, t: f64) -> f64 {
    let s = &m.segments()[k];
    let [q0, q1] = size_sums(s.q().coeffs.iter().map(|c| c.norm()), t);
    let (rt, dr) = (s.r().eval(t), s.r().derivative().eval(t));
    let rotation = ROUNDING * (2.0 * q0 * q1 + q0 * q0 * dr.abs() / rt) / rt;
    let centre = tangent_rounding(m, k, t) * s.center(t).1.norm();
    unit_cube()
        .iter()
        .map(|p| (centre + rotation * p.coords.norm()) / s.point_velocity(t, p).norm())
        .fold(0.0, f64::max)
}

/// Random admissible data: seeded smooth or helical motions, random spacing and length;
/// inadmissible draws (a torsion sign change inside a segment) are discarded.
fn admissible() -> impl Strategy<Value = Vec<Position>> {
    (any::<u64>(), 0.15f64..0.6, 1usize..7, any::<bool>()).prop_filter_map(
        "inadmissible",
        |(seed, h, n, helical)| {
            let count = 2 * n + 1;
            let d = if helical {
                HelicalMotion::new(seed).sample_uniform(h, count)
            } else {
                SmoothMotion::new(seed).sample_uniform(0.0, h, count)
            };
            let p = positions(&d);
            let data = HermiteData::new(&p).ok()?;
            let triples = FitOptions::DEFAULT.with_layout(rational_motion::Layout::Triples);
            fit(&data, &triples.with_mode(Mode::Strict)).ok()?;
            Some(p)
        },
    )
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn interpolation_and_g1(p in admissible(), deg6 in any::<bool>(), delta in 0.0f64..=1.0) {
        let data = HermiteData::new(&p).unwrap();
        let (centres, rotations) = (data.centers().centers(), data.rotations().rotations());
        let scale = centres.iter().map(|c| c.norm()).fold(1.0, f64::max);
        for coupling in [Coupling::Local, Coupling::Coupled] {
            let method = if deg6 { Method::Degree6(coupling) } else { Method::Degree5(coupling) };
            let m = fit(&data, &with(method).with_delta(delta)).unwrap();
            // a middle parameter t₂ near 0 or 1 stretches the quintic Hermite basis of w
            // (maths (2)) by 1/t₂ or 1/(1 − t₂), and the rounding with it; an end position
            // is shared by two segments
            let skew = m.diagnostics().iter().map(|d| d.t2.min(1.0 - d.t2)).fold(0.5, f64::min);
            for (k, d) in m.diagnostics().iter().enumerate() {
                for (i, t) in [0.0, d.t2, 1.0].into_iter().enumerate() {
                    let pose = m.pose(k as f64 + t).unwrap();
                    let residual = (pose.translation.vector - centres[2 * k + i]).norm();
                    // or the rounding of c = w/r itself where the segment's coefficients
                    // dwarf its values (wild minimal-energy segments: r's reach 10⁶ with
                    // r = 1 at the ends)
                    // (u = k is segment k − 1's end: the pose there is that segment's)
                    let (segment, at) = if t == 0.0 && k > 0 { (k - 1, 1.0) } else { (k, t) };
                    let bound = (1e-11 * scale / skew).max(evaluation_rounding(&m, segment, at));
                    prop_assert!(residual <= bound, "residual {residual} (bound {bound}) at segment {k}, t = {t}, t₂ = {}", d.t2);
                    prop_assert!(rotation_angle(pose.rotation.quaternion(), &rotations[2 * k + i]) <= 1e-11);
                }
            }
            for j in m.junctions(&unit_cube()) {
                // the centre is G¹ when the two sides' β agree in sign (a minimiser may
                // return β ≤ 0 on wild data: reported, and the tangent reverses there)
                if j.beta.is_some_and(|b| b[0] * b[1] > 0.0) {
                    let k = j.position / 2; // the junction of segments k − 1 and k
                    let bound = (1e-9 / skew)
                        .max(tangent_rounding(&m, k - 1, 1.0))
                        .max(tangent_rounding(&m, k, 0.0));
                    prop_assert!(j.center_angle < bound, "centre kinks: {} (bound {bound})", j.center_angle);
                }
                prop_assert!(j.rotation_g1_residual < 1e-10);
                if coupling == Coupling::Coupled {
                    let k = j.position / 2;
                    let bound = 1e-8f64
                        .max(corner_rounding(&m, k - 1, 1.0))
                        .max(corner_rounding(&m, k, 0.0));
                    prop_assert!(j.worst_corner_angle < bound, "corner turns by {} (bound {bound})", j.worst_corner_angle);
                }
            }
        }
    }

    #[test]
    fn coupled_energy_is_minimal(p in admissible(), dir in proptest::collection::vec(-1.0f64..1.0, 15), eps in 1e-3f64..1e-2) {
        let data = HermiteData::new(&p).unwrap();
        let m = fit(&data, &with(Method::Degree5(Coupling::Coupled))).unwrap();
        let n = data.position_count();
        let beta: Vec<f64> = (0..n).map(|i| {
            let d = &m.diagnostics()[(i / 2).min(m.segment_count() - 1)];
            if i / 2 < m.segment_count() { d.beta[i % 2] } else { d.beta[2] }
        }).collect();
        // the energy and the quadrature's error estimate of E (maths §9), summed over the
        // segments
        let total = |b: Vec<f64>| -> (f64, f64) {
            let f = fit(&data, &with(Method::FixedBeta(Some(b)))).unwrap();
            f.diagnostics().iter().map(|d| (d.energy.total, d.energy.error)).fold((0.0, 0.0), |a, e| (a.0 + e.0, a.1 + e.1))
        };
        // method (a) takes positive β only
        prop_assume!(beta.iter().all(|b| *b > 0.0));
        let e0: f64 = m.diagnostics().iter().map(|d| d.energy.total).sum();
        let error0: f64 = m.diagnostics().iter().map(|d| d.energy.error).sum();
        prop_assert!((total(beta.clone()).0 - e0).abs() <= 1e-9 * e0, "method (a) at the coupled β reproduces it");
        // the minimiser is bounded (maths, β floors): a β held at its floor, the smaller of
        // its segments' BETA_FLOOR·chord/φ, may only move up
        let centres = data.centers().centers();
        let floor = |i: usize| -> f64 {
            [i.checked_sub(1).map(|i| i / 2), (i / 2 < m.segment_count()).then_some(i / 2)]
                .into_iter()
                .flatten()
                .filter(|k| 2 * k <= i && i <= 2 * k + 2)
                .map(|k| {
                    let chord = (centres[2 * k + 1] - centres[2 * k]).norm() + (centres[2 * k + 2] - centres[2 * k + 1]).norm();
                    rational_motion::translation::BETA_FLOOR * chord / m.diagnostics()[k].phi[i - 2 * k]
                })
                .fold(f64::INFINITY, f64::min)
        };
        let perturbed: Vec<f64> = beta.iter().zip(dir.iter().cycle()).enumerate().map(|(i, (b, v))| {
            let held = *b <= floor(i) * (1.0 + 1e-9);
            b * (1.0 + eps * if held { v.abs() } else { *v })
        }).collect();
        // no lower, up to the two quadratures' errors (a perturbation of 1e-3 raises E by
        // about 1e-6 of it, which an integral's error of that size can hide)
        let (e1, error1) = total(perturbed);
        prop_assert!(e1 >= e0 * (1.0 - 1e-12) - error0 - error1, "E {e1} below {e0} (errors {error0:e}, {error1:e})");
    }

    #[test]
    fn bezier_export_equals_evaluation(p in admissible(), px in -2.0f64..2.0, py in -2.0f64..2.0, pz in -2.0f64..2.0) {
        let data = HermiteData::new(&p).unwrap();
        let m = fit(&data, &with(Method::Degree6(Coupling::Local))).unwrap();
        let point = Point3::new(px, py, pz);
        for k in 0..m.segment_count() {
            // r > 0 does not force positive Bernstein weights (a few random segments have
            // one below zero): the export splits those, and every piece must match
            let pieces = m.bezier_pieces(k, point).unwrap();
            prop_assert_eq!(pieces.len() == 1, m.bezier(k, point).is_ok());
            prop_assert_eq!(pieces[0].t[0], 0.0);
            prop_assert_eq!(pieces[pieces.len() - 1].t[1], 1.0);
            prop_assert!(pieces.windows(2).all(|w| w[0].t[1] == w[1].t[0]), "pieces cover the segment");
            // rounding grows like 1/t₂ or 1/(1 − t₂) on a skewed segment (maths (2))
            let t2 = m.diagnostics()[k].t2;
            let skew = t2.min(1.0 - t2);
            for piece in &pieces {
                let b = piece.curve();
                let [t0, t1] = piece.t;
                for j in 0..=8 {
                    let s = j as f64 / 8.0;
                    let t = t0 + s * (t1 - t0);
                    // the segment's own point (u = k is segment k − 1's end)
                    let exact = m.segments()[k].pose(t) * point;
                    let difference = (b.eval(s) - exact).norm();
                    let bound = (1e-11 * exact.coords.norm().max(1.0) / skew).max(point_rounding(&m, k, t, &point));
                    prop_assert!(difference <= bound, "difference {difference} (bound {bound}) at segment {k}, t = {t}, t₂ = {t2}");
                }
            }
        }
    }

    #[test]
    fn motion_files_round_trip(p in admissible(), method in 0usize..4, coupled in any::<bool>()) {
        let m = fit(&HermiteData::new(&p).unwrap(), &with(method_of(method, coupled))).unwrap();
        let back = RationalMotion::from_json(&m.to_json().unwrap()).unwrap();
        prop_assert_eq!(back, m);
    }
}

/// A number that is usually ordinary and sometimes hostile.
fn wild() -> impl Strategy<Value = f64> {
    prop_oneof![
        6 => -10.0f64..10.0,
        1 => prop_oneof![Just(0.0), Just(-0.0), Just(f64::NAN), Just(f64::INFINITY), Just(f64::NEG_INFINITY), Just(1e300), Just(-1e-300), Just(f64::MIN_POSITIVE)],
        1 => any::<f64>(),
    ]
}

fn garbage_position() -> impl Strategy<Value = Position> {
    position_of(wild)
}

/// Poses of any numbers in [−10, 10], without velocity data: random, but fittable (random
/// velocity data point against their keys in most cases, and are refused).
fn tame_position() -> impl Strategy<Value = Position> {
    position_of(|| -10.0f64..10.0).prop_map(|p| Position {
        velocity: None,
        tangent: None,
        ..p
    })
}

fn position_of<S: Strategy<Value = f64>>(
    number: impl Fn() -> S,
) -> impl Strategy<Value = Position> {
    (
        [number(), number(), number()],
        [number(), number(), number(), number()],
        proptest::option::of([number(), number(), number()]),
        proptest::option::of((0usize..3, [number(), number(), number(), number()])),
    )
        .prop_map(|(c, q, t, v)| Position {
            center: Vector3::from(c),
            rotation: Quaternion::new(q[0], q[1], q[2], q[3]),
            tangent: t.map(Vector3::from),
            time: None,
            linear_velocity: None,
            velocity: v.map(|(kind, v)| match kind {
                0 => Velocity::Quaternion(Quaternion::new(v[0], v[1], v[2], v[3])),
                1 => Velocity::Fixed(Vector3::new(v[0], v[1], v[2])),
                _ => Velocity::Body(Vector3::new(v[0], v[1], v[2])),
            }),
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 256, ..ProptestConfig::default() })]

    #[test]
    fn garbage_json_never_panics(text in "\\PC{0,200}") {
        let _ = rational_motion::format::positions_from_json(&text);
        let _ = RationalMotion::from_json(&text);
    }
}

/// Recorded-like keys: a seeded smooth motion at 2–40 keys (any count), with white noise of
/// size `noise` (relative), at uneven random times or without times, exact velocity data at
/// some positions and a rest (a repeated pose) at one.
#[derive(Debug, Clone)]
struct Recorded {
    keys: Vec<Position>,
    /// Whether one step is a tracking gap (1–6 units of s among 0.05–0.3).
    gap: bool,
}

fn recorded() -> impl Strategy<Value = Recorded> {
    (
        any::<u64>(),
        2usize..40,
        prop_oneof![Just(0.0), 1e-6f64..1e-3],
        any::<bool>(),
        proptest::collection::vec(0usize..8, 0..4),
        proptest::option::of(0usize..40),
        // a tracking gap: one step of 1–6 units of s after key g instead of 0.05–0.3
        proptest::option::of((0usize..40, 1.0f64..6.0)),
    )
        .prop_map(|(seed, count, noise, timed, given, rest, gap)| {
            use rand::{RngExt, SeedableRng};
            let motion = SmoothMotion::new(seed);
            let mut rng = rand::rngs::StdRng::seed_from_u64(seed ^ 0x5eed);
            let mut s = 0.0;
            let mut keys: Vec<Position> = (0..count)
                .map(|i| {
                    let (q, dq) = motion.rotation(s);
                    let (c, dc) = motion.center(s);
                    let jitter = Vector3::new(
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                        rng.random_range(-1.0..1.0),
                    ) * noise;
                    let mut p =
                        Position::from_quaternion(c + jitter, q + Quaternion::from_imag(jitter));
                    if timed {
                        p = p.at_time(s);
                    }
                    if given.contains(&(i % 8)) && noise == 0.0 {
                        // exact data, per time unit with times (τ = s)
                        p = p.with_velocity_quaternion(dq);
                        p = if timed {
                            p.with_linear_velocity(dc)
                        } else {
                            p.with_tangent(dc)
                        };
                    }
                    s += match gap {
                        Some((g, length)) if g == i => length,
                        _ => rng.random_range(0.05..0.3),
                    };
                    p
                })
                .collect();
            if let Some(r) = rest.filter(|r| r + 1 < count) {
                // a repeated pose: the body rests between r and r + 1 (a velocity given
                // there would contradict the rest without times, and is refused: not here)
                keys[r] = Position {
                    velocity: None,
                    tangent: None,
                    linear_velocity: None,
                    ..keys[r]
                };
                keys[r + 1] = Position {
                    time: keys[r + 1].time,
                    ..keys[r]
                };
            }
            Recorded {
                keys,
                gap: gap.is_some_and(|(g, _)| g + 1 < count),
            }
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 96, ..ProptestConfig::default() })]

    #[test]
    fn recorded_like_keys_fit_through_every_pose_c1_without_a_swing(r in recorded()) {
        let data = HermiteData::new(&r.keys).unwrap();
        let m = match fit(&data, &FitOptions::DEFAULT) {
            Ok(m) => m,
            // between sparse keys (across a tracking gap, or where the rotation barely moves
            // between two keys) the body may turn back: an exact velocity then points against
            // the turn and against the steps of the keys beside it, which the fit refuses
            // (maths (K4): a sign or frame mistake looks the same) — only then
            Err(rational_motion::Error::KeyRotation(
                rational_motion::spherical::KeySplineError::AgainstTheTurn { position, .. },
            )) => {
                let keys = data.rotations().rotations();
                let Some(Velocity::Quaternion(u)) = r.keys[position].velocity else {
                    return Err(TestCaseError::fail(format!("position {position} has no velocity quaternion")));
                };
                // the velocity in the aligned key's sign
                let u = if keys[position].coords.dot(&r.keys[position].rotation.coords) < 0.0 { -u } else { u };
                prop_assert!(rational_motion::poly::against_every_step(keys, position, &u), "refused at {position} though it follows a step");
                return Ok(());
            }
            // the same for the centre, which may turn back within the gap too
            Err(rational_motion::Error::KeyCenter(
                rational_motion::translation::CenterSplineError::AgainstThePath { position, .. },
            )) => {
                let centres: Vec<Vector3<f64>> = r.keys.iter().map(|k| k.center).collect();
                let Some(v) = r.keys[position].tangent.or(r.keys[position].linear_velocity) else {
                    return Err(TestCaseError::fail(format!("position {position} has no tangent or linear velocity")));
                };
                prop_assert!(rational_motion::poly::against_every_step(&centres, position, &v), "refused at {position} though it follows a step");
                return Ok(());
            }
            Err(e) => return Err(TestCaseError::fail(format!("{e}"))),
        };
        // through every pose (at its time)
        let scale = r.keys.iter().map(|k| k.center.norm()).fold(1.0, f64::max);
        for (k, u) in r.keys.iter().zip(m.key_parameters()) {
            let pose = match k.time {
                Some(t) => m.at_time(t).unwrap(),
                None => m.pose(u).unwrap(),
            };
            prop_assert!((pose.translation.vector - k.center).norm() <= 1e-11 * scale);
            prop_assert!(rotation_angle(pose.rotation.quaternion(), &k.rotation) <= 1e-11);
        }
        // C¹ (hence G¹) for every body point at every junction that is not a stop
        for j in m.junctions(&unit_cube()) {
            prop_assert!(j.rotation_g1_residual < 1e-9, "{j:?}");
            prop_assert!(j.center_angle < 1e-8 && j.worst_corner_angle < 1e-8, "{j:?}");
        }
        // the centre is the centre's spline to PIECE_DEVIATION of each interval's extent
        // (maths (K8); twice it, for the three samples the fit tests), whether or not the
        // interval was cut into pieces (a gap makes cuts)
        // (exact derivative data at every key, which a few draws give, fit the triple
        // layout: no nodes, and the closed form passes every pose as asserted above)
        let u = m.key_parameters();
        let nodes = m.key_nodes();
        for i in 0..nodes.map_or(0, |n| n.knots().len() - 1) {
            let Some(nodes) = nodes else { break };
            let h = nodes.knots()[i + 1] - nodes.knots()[i];
            let (c0, c1) = (nodes.centres()[i], nodes.centres()[i + 1]);
            let (v0, v1) = (nodes.centre_slopes()[i] * h, nodes.centre_slopes()[i + 1] * h);
            let extent = (c1 - c0).norm().max(v0.norm()).max(v1.norm());
            for j in 1..16 {
                let t = f64::from(j) / 16.0;
                let (t2, t3) = (t * t, t * t * t);
                let spline = c0 * (2.0 * t3 - 3.0 * t2 + 1.0) + v0 * (t3 - 2.0 * t2 + t)
                    + c1 * (-2.0 * t3 + 3.0 * t2) + v1 * (t3 - t2);
                let at = m.pose(u[i] + (u[i + 1] - u[i]) * t).unwrap().translation.vector;
                prop_assert!(
                    (at - spline).norm() <= 2.0 * rational_motion::PIECE_DEVIATION * extent + 1e-12 * scale,
                    "interval {i} ({} pieces) at t = {t}: {:e} of {extent:e}",
                    nodes.interval_pieces(i), (at - spline).norm()
                );
            }
        }
        // no swing: the centre stays within its neighbours' box (maths §12, plausibility);
        // across a tracking gap a cubic spline (SciPy's too) follows the motion's turn out of
        // the box of the four positions around it, which the fit rightly warns about
        if !r.gap {
            prop_assert!(
                m.warnings().iter().all(|w| matches!(w, rational_motion::Warning::AmbiguousTurn { .. })),
                "{:?}", m.warnings()
            );
        }
        // the motion file gives back the same motion, bit for bit, timed or not
        let text = m.to_json().unwrap();
        let back = RationalMotion::from_json(&text).unwrap();
        prop_assert_eq!(&back, &m);
        prop_assert_eq!(back.to_json().unwrap(), text);
        // continuous in the data: a perturbation of 1e-9 moves the key layout by about that.
        // (Exact data at every key take the source's closed form, whose t₂ and φ react to
        // the data at O(h⁻³): across a gap 2 000 times the perturbation, measured. Its
        // continuity is the source's, not the layout's; `interpolation_and_g1` covers it.)
        let Some(nodes) = nodes else { return Ok(()) };
        let mut moved = r.keys.clone();
        let last = moved.len() - 1;
        moved[last / 2].center += Vector3::new(1e-9, -1e-9, 1e-9);
        let m2 = fit(&HermiteData::new(&moved).unwrap(), &FitOptions::DEFAULT).unwrap();
        // (a spline's sensitivity grows with the ratio of its longest interval to its
        // shortest: about 6 here, up to 120 with a gap; faster than the ratio itself where
        // the rotation's end weight (maths (K3)), which reads third divided differences of
        // the first knots, moves an end slope that a long interval then carries: 220 times
        // the perturbation at a ratio of 35, a gap at the first interval)
        let h: Vec<f64> = nodes.knots().windows(2).map(|w| w[1] - w[0]).collect();
        let ratio = h.iter().fold(0.0f64, |a, b| a.max(*b)) / h.iter().fold(f64::INFINITY, |a, b| a.min(*b));
        let tolerance = 1e-8 * scale.max(1.0) * (ratio / 6.0).powf(1.5).max(1.0);
        for u in m.uniform_parameters(5) {
            let (a, b) = (m.pose(u).unwrap(), m2.pose(u).unwrap());
            let moved_by = (a.translation.vector - b.translation.vector).norm();
            prop_assert!(moved_by < tolerance, "{u}: {moved_by:e}, spacing ratio {ratio}");
        }
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 64, ..ProptestConfig::default() })]

    /// An orientation-only log (every centre the same point: the origin, as an IMU's
    /// attitude is often written, or an offset) or a body at rest: the centre stays on its
    /// point, no warning, and `ratmotion check` passes (no 0/0 excursion, no kink between
    /// rounding errors), in either layout and with or without times.
    #[test]
    fn a_body_turning_in_place_fits_without_warnings_and_passes_check(
        seed in any::<u64>(),
        count in 2usize..30,
        offset in prop_oneof![Just(0.0), -1e6f64..1e6],
        noise in prop_oneof![Just(0.0), 1e-6f64..1e-3],
        still in any::<bool>(),
        timed in any::<bool>(),
        triples in any::<bool>(),
    ) {
        use rand::{RngExt, SeedableRng};
        let motion = SmoothMotion::new(seed);
        let mut rng = rand::rngs::StdRng::seed_from_u64(seed ^ 0x5eed);
        let centre = Vector3::new(offset, -0.5 * offset, 0.25 * offset);
        let (q0, _) = motion.rotation(0.0);
        let mut s = 0.0;
        let keys: Vec<Position> = (0..count)
            .map(|_| {
                let q = if still { q0 } else { motion.rotation(s).0 };
                let jitter = Quaternion::new(
                    0.0,
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                    rng.random_range(-1.0..1.0),
                ) * noise;
                let p = Position::from_quaternion(centre, q + jitter);
                let p = if timed { p.at_time(s) } else { p };
                s += rng.random_range(0.05..0.3);
                p
            })
            .collect();
        // (the triple layout on noisy rotations far from the origin: its cubics through noise
        // have coefficients that dwarf their values, so the centre's rounding is many ulps
        // of the coordinates, which the warnings and check's gap test must not read as motion)
        let layout = if triples && count % 2 == 1 {
            rational_motion::Layout::Triples
        } else {
            rational_motion::Layout::Keys
        };
        let m = fit(
            &HermiteData::new(&keys).unwrap(),
            &FitOptions::DEFAULT.with_layout(layout),
        )
        .unwrap();
        prop_assert!(m.warnings().is_empty(), "{:?}", m.warnings());
        let report = rational_motion_cli::check::check_report(&m, Point3::origin(), Point3::new(1.0, 1.0, 1.0));
        prop_assert!(report.ok, "{:?}", report.problems);
        // on its point to the rounding of c = w/r there, as the library bounds it (exactly
        // at the origin: w = 0)
        for u in m.uniform_parameters(7) {
            let c = m.pose(u).unwrap().translation.vector;
            let (k, t) = m.locate(u).unwrap();
            let rounding = m.segments()[k].center_rounding(t);
            prop_assert!((c - centre).norm() <= rounding, "{u}: {c:?}, rounding {rounding:e}");
        }
    }
}

/// Garbage positions (NaN, infinities, zero quaternions, huge and tiny coordinates, any
/// count) with any method, mode and δ never panic, and where a fit succeeds its poses,
/// junctions and file are finite. The checks run only on the fits that succeed, so the
/// test counts them: a generator that stopped producing fittable input would make it vacuous.
#[test]
fn garbage_never_panics() {
    use proptest::test_runner::{Config, TestRunner};
    use std::cell::Cell;
    let mut runner = TestRunner::new(Config {
        cases: 256,
        ..Config::default()
    });
    let fitted = Cell::new(0usize);
    // half the cases wild throughout (almost all refused), half random but tame numbers
    // with a δ in [0, 1] (many fit, some are refused for what the numbers say)
    let strategy = prop_oneof![
        (
            proptest::collection::vec(garbage_position(), 0..12),
            0usize..4,
            any::<bool>(),
            any::<bool>(),
            wild(),
        ),
        (
            proptest::collection::vec(tame_position(), 2..12),
            0usize..4,
            any::<bool>(),
            any::<bool>(),
            0.0f64..=1.0,
        ),
    ];
    runner
        .run(&strategy, |(p, method, coupled, strict, delta)| {
            let mode = if strict { Mode::Strict } else { Mode::Lenient };
            let options = with(method_of(method, coupled))
                .with_mode(mode)
                .with_delta(delta);
            if let Ok(data) = HermiteData::new(&p)
                && let Ok(m) = fit(&data, &options)
            {
                fitted.set(fitted.get() + 1);
                for u in m.uniform_parameters(3) {
                    let pose = m.pose(u).unwrap();
                    prop_assert!(pose.translation.vector.iter().all(|x| x.is_finite()));
                    prop_assert!(pose.rotation.coords.iter().all(|x| x.is_finite()));
                }
                prop_assert!(
                    m.junctions(&unit_cube())
                        .iter()
                        .all(|j| j.worst_corner_angle.is_finite())
                );
                // a motion the file cannot hold (coefficients beyond 1e100, from coordinates
                // of 1e107) is refused by the writer with its reason; any file written reads
                match m.to_json() {
                    Ok(text) => {
                        RationalMotion::from_json(&text).unwrap();
                    }
                    Err(e) => prop_assert!(
                        matches!(e, rational_motion::Error::InvalidMotion { .. }),
                        "{e}"
                    ),
                }
            }
            Ok(())
        })
        .unwrap();
    println!("garbage: {} of 256 cases fitted", fitted.get());
    assert!(
        fitted.get() >= 16,
        "only {} of 256 garbage cases fitted: the checks barely ran",
        fitted.get()
    );
}
