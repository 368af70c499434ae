//! Fitting a rational motion to validated data.

use crate::input::KeyTimes;
use crate::{
    Error, FitOptions, HermiteData, KeyDiagnostics, KeyNodes, Layout, MotionSegment,
    RationalMotion, SegmentDiagnostics,
};
use crate::{Position, Velocity};
use nalgebra::Vector3;
use rational_motion_quat::angular_velocity_fixed;
use rational_motion_spherical::{KeySpline, Knots, Spacing, SphericalSpline, VelocitySource};
use rational_motion_time::{KeySpeeds, TimeMap, triple_time_map};
use rational_motion_translation::{
    CenterSpline, Frame, Method, TangentSource, position_betas, speeds_betas,
};

/// How a motion was made: everything needed to reproduce it from its data.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FitInfo {
    /// How the segments lie over the positions ([`Layout::Keys`] or [`Layout::Triples`],
    /// never [`Layout::Auto`]).
    pub layout: Layout,
    /// The translational method, with the β it used for [`Method::FixedBeta`] (one per
    /// position) and its coupling.
    pub method: Method,
    /// The energy weight δ.
    pub delta: f64,
    /// The frame the segments were fitted in.
    pub frame: Frame,
    /// Positions whose quaternion sign was flipped by alignment.
    pub flipped: Vec<usize>,
    /// Whether some velocities were not given (estimated or chosen; see each segment's
    /// [`SegmentDiagnostics::velocity_sources`]).
    pub estimated_velocities: bool,
    /// Whether tangents were estimated (pose-only centres).
    pub estimated_tangents: bool,
}

/// Fits the rational spline motion of degree six to `data`, in the layout `options` ask
/// for ([`Layout::Auto`] by default: the key layout of [maths §12](crate::maths#key-spline)
/// for pose-only, partial and recorded data and any number of positions; the source's
/// triple layout, [maths §4](crate::maths#spherical-part) and
/// [§5](crate::maths#translational-part), where every position has a rotational velocity
/// and the count is odd, or where the method is one of the source's; an even count with
/// every rotational velocity given takes the triple layout with an auxiliary middle pose in
/// its last interval, [maths (K7)](crate::maths#eq-k7)).
///
/// # Errors
/// In the key layout [`Error::Knots`], [`Error::KeyRotation`] and [`Error::KeyCenter`]
/// (given velocities against the keys, a turn of nearly 180° between two keys), each naming
/// the position or segment. In the triple layout [`Error::Spherical`] (vanishing
/// determinants, $t_2 \notin (0,1)$, $\lambda_2 \le 0$, an even count, inadmissible data
/// in strict mode) and [`Error::TranslationalPart`] (bad options, singular systems, β ≤ 0
/// in strict mode). [`Error::Options`] for a method of the triple layout with the key
/// layout, or the method of speeds without key times.
pub fn fit(data: &HermiteData, options: &FitOptions) -> Result<RationalMotion, Error> {
    let triples_method = !matches!(options.method, Method::Natural);
    let n = data.position_count();
    let layout = match options.layout {
        Layout::Auto => {
            let source_case = data.all_velocities_given() && n >= 3 && n % 2 == 1;
            if triples_method || source_case {
                Layout::Triples
            } else {
                Layout::Keys
            }
        }
        other => other,
    };
    let even_source_case = options.layout == Layout::Auto
        && !triples_method
        && data.all_velocities_given()
        && n >= 4
        && n.is_multiple_of(2);
    if even_source_case {
        // exact velocities at an even count of positions: the triple layout through them
        // and one auxiliary middle pose in the last interval ((K7): from the data in time
        // with times, from the odd fit of positions 1…n−1 without), order ≈ 6 as at an odd
        // count; the key layout (order 4) where that cannot be made
        refuse_velocities_against_the_keys(data, options)?;
        let augmented = match data.times() {
            Some(_) => with_auxiliary_middle(data),
            None => with_auxiliary_middle_untimed(data, options),
        };
        if let Some(augmented) = augmented
            && let Ok(m) = triple_fit(&augmented, options)
        {
            return Ok(m.with_auxiliary_middle(data.rotations().flipped().to_vec()));
        }
        return key_fit(data, options);
    }
    if options.layout == Layout::Auto && layout == Layout::Triples && !triples_method {
        refuse_velocities_against_the_keys(data, options)?;
        // the source's case whose closed form has no admissible solution somewhere (a
        // segment across a sign change of the rotation's torsion, or data whose rounding
        // decides t₂): the key layout meets every given velocity as well
        return match triple_fit(data, options) {
            Err(Error::Spherical(_)) => key_fit(data, options),
            other => other,
        };
    }
    match layout {
        Layout::Keys if triples_method => Err(Error::Options(format!(
            "method {} is defined on the triple layout (segments over three positions); use the default method with the key layout, or the layout auto or triples",
            options.method
        ))),
        Layout::Keys => key_fit(data, options),
        _ => triple_fit(data, options),
    }
}

/// The key layout's test of given velocities, run where the source's closed form takes
/// them instead: that form would let one that points against the keys through as an
/// inadmissible segment (a swing); the key layout's test refuses it, naming the position
/// ([maths (K4)](crate::maths#eq-k4)).
fn refuse_velocities_against_the_keys(
    data: &HermiteData,
    options: &FitOptions,
) -> Result<(), Error> {
    let knots = knots(data, options)?;
    KeySpline::check_velocities(data.rotations(), &knots)?;
    CenterSpline::check_velocities(data.key_centers(), given_linear(data, &knots), &knots)?;
    Ok(())
}

/// Whether a timing glitch (K6) clamped a slope that a spline would otherwise have chosen:
/// both splines clamp across the same glitch intervals, each at a knot of the interval that
/// no given velocity and no rest clamps already (those it leaves as they are, so a glitch
/// between two such knots changes nothing, and the motion file's reader, which asks whether
/// the slopes follow from the other clamps, finds that they do).
fn glitch_clamped(weights: &[f64], rotation: &[VelocitySource], centre: &[TangentSource]) -> bool {
    weights.iter().enumerate().any(|(i, w)| {
        *w > 0.0
            && [i, i + 1].into_iter().any(|j| {
                rotation.get(j) == Some(&VelocitySource::Estimated)
                    || centre.get(j) == Some(&TangentSource::Estimated)
            })
    })
}

/// The key layout ([maths §12](crate::maths#key-spline)): knots from the times (or the step
/// sizes), the rotation's $C^2$ spline, the centre's $c = w/r$, and with times the linear
/// time map $u = k + (\tau - \tau_k)/h_k$.
fn key_fit(data: &HermiteData, options: &FitOptions) -> Result<RationalMotion, Error> {
    let rotations = data.rotations();
    let knots = knots(data, options)?;
    options
        .settings()
        .map_err(|e| Error::TranslationalPart(e.into()))?;
    let rotation = KeySpline::fit(rotations, &knots)?;
    let centres = data.key_centers();
    let velocities = given_linear(data, &knots);
    let centre = CenterSpline::fit(centres, velocities, &knots)?;
    let keys = KeyDiagnostics {
        rotation_sources: rotation.sources().to_vec(),
        center_sources: centre.sources().to_vec(),
        secant_weights: rotation.secant_weights(),
        knots: knots.source(),
        glitch_clamped: glitch_clamped(
            knots.timing_glitches(),
            rotation.sources(),
            centre.sources(),
        ),
    };
    // the splines give up their keys and slopes to the motion, which forms each segment
    // once: the cubics and numerators are never all held twice (at 10⁶ positions that was
    // 296 MB of the fit's peak)
    let (keys_q, slopes_q) = rotation.into_rotations_and_slopes();
    let mut nodes = KeyNodes::new(
        knots.values().to_vec(),
        keys_q,
        slopes_q,
        centres.centers().to_vec(),
        centre.into_slopes(),
    );
    let info = FitInfo {
        layout: Layout::Keys,
        method: Method::Natural,
        delta: options.delta,
        frame: options.frame,
        flipped: rotations.flipped().to_vec(),
        estimated_velocities: keys.rotation_sources.contains(&VelocitySource::Estimated),
        estimated_tangents: keys.center_sources.contains(&TangentSource::Estimated),
    };
    // an interval whose centre strays from the spline is cut into pieces (K8)
    let segments = nodes.fit_segments();
    let motion = RationalMotion::from_key_nodes_and_segments(nodes, segments, keys, info);
    // the time map is the knots' own: the one parametrisation the rotation and the centre
    // were built on; through the pieces' knots too where intervals are cut, one piece of
    // the map per segment, as the file's reader forms it (where none is cut that is the
    // line through the knots themselves, which `Knots` holds already)
    let map = match motion.key_nodes() {
        Some(n) if knots.is_timed() && !n.pieces().is_empty() => n.time_map(),
        _ => knots.time_map().map_err(|e| e.to_string()),
    };
    match map {
        Ok(Some(map)) => Ok(motion.with_time_map(map)),
        Ok(None) => Ok(motion),
        Err(e) => Err(Error::Time {
            position: 0,
            reason: format!("no time map through the key times: {e}"),
        }),
    }
}

/// The key layout's knots ([maths (K1)](crate::maths#eq-k1)): the times, with their timing
/// glitches (K6), or the step sizes.
fn knots(data: &HermiteData, options: &FitOptions) -> Result<Knots, Error> {
    let (rotations, centres) = (data.rotations().rotations(), data.key_centers().centers());
    Ok(match data.times() {
        Some(t) => Knots::from_times_and_poses(&t.times, rotations, centres, options.body_size)?,
        None => Knots::from_sizes(rotations, centres, options.body_size)?,
    })
}

/// The linear velocities given with times (none without).
fn given_linear<'a>(data: &'a HermiteData, knots: &Knots) -> &'a [Option<nalgebra::Vector3<f64>>] {
    if knots.is_timed() {
        data.given_linear_velocities()
    } else {
        &[]
    }
}

/// The triple layout: the spherical part ([maths §4](crate::maths#spherical-part)), then
/// the translational part by the method of `options`
/// ([maths §5](crate::maths#translational-part)).
fn triple_fit(data: &HermiteData, options: &FitOptions) -> Result<RationalMotion, Error> {
    let spline = SphericalSpline::fit_with(data.rotations(), &spacing(data), options.mode)?;
    // β from the speeds (method (e)): asked for, or the default's choice where the
    // positions have times and some speed
    let translation = match (data.times(), &options.method) {
        (Some(times), Method::Speeds(None)) => speeds_fit(&spline, data, times, options)?,
        (None, Method::Speeds(None)) => {
            return Err(Error::Options(
                "β from the speeds (method speeds) needs key times: give every position a \"time\", or use another method".into(),
            ));
        }
        (Some(times), Method::Natural)
            if data
                .linear_velocities()
                .unwrap_or_default()
                .iter()
                .flatten()
                .any(|v| v.norm() > 0.0) =>
        {
            speeds_fit(&spline, data, times, options)?
        }
        _ => rational_motion_translation::fit(&spline, data.centers(), options)?,
    };
    let mut segments = Vec::with_capacity(spline.segment_count());
    let mut diagnostics = Vec::with_capacity(spline.segment_count());
    let sources = spline.sources();
    for (k, (sph, tr)) in spline
        .segments()
        .iter()
        .zip(&translation.segments)
        .enumerate()
    {
        segments.push(MotionSegment::new(*sph.q(), tr.w));
        let s = [sources[2 * k], sources[2 * k + 1], sources[2 * k + 2]];
        diagnostics.push(SegmentDiagnostics::new(sph, s, tr));
    }
    // the β of the fixed and speeds methods, one per position, so that the record is
    // complete
    let betas = || -> Vec<f64> { position_betas(diagnostics.iter().map(|d| &d.beta)) };
    let method = match translation.method {
        Method::FixedBeta(_) => Method::FixedBeta(Some(betas())),
        Method::Speeds(_) => Method::Speeds(Some(betas())),
        other => other,
    };
    let motion = RationalMotion::from_parts(
        segments,
        diagnostics,
        FitInfo {
            layout: Layout::Triples,
            method,
            delta: translation.delta,
            frame: options.frame,
            flipped: data.rotations().flipped().to_vec(),
            estimated_velocities: sources.iter().any(|s| *s != VelocitySource::Given),
            estimated_tangents: data.centers().estimated(),
        },
    );
    match data.times() {
        None => Ok(motion),
        Some(times) => {
            let map = time_map(
                &motion,
                times,
                data.estimated_angular_speeds().unwrap_or_default(),
            )?;
            Ok(motion.with_time_map(map))
        }
    }
}

/// β from the speeds, method (e) ([maths (T4)](crate::maths#speeds)): the time map of the
/// spherical part through the key times, translation's [`speeds_betas`] (the natural β
/// where no speed is known) and one fit with [`Method::Speeds`] and those β (as (a)).
fn speeds_fit(
    spline: &SphericalSpline,
    data: &HermiteData,
    times: &KeyTimes,
    options: &FitOptions,
) -> Result<rational_motion_translation::TranslationalPart, Error> {
    let map = time_map_from_spline(
        spline,
        times,
        data.estimated_angular_speeds().unwrap_or_default(),
    )?;
    let velocities = data.linear_velocities().unwrap_or_default();
    let betas = speeds_betas(spline, data.centers(), &map, velocities)?;
    let fixed = options.clone().with_method(Method::Speeds(Some(betas)));
    Ok(rational_motion_translation::fit(
        spline,
        data.centers(),
        &fixed,
    )?)
}

/// The time map of a fitted motion through its key times ([maths §11](crate::maths#time-map)):
/// at each position the parameter $u_\ell$ ($k$, $k + t_2$), one-sided slopes whose ratio
/// at a junction is the junction's speed ratio (so velocities are continuous in time),
/// and, where an angular velocity was given, the slope that reproduces its magnitude.
fn time_map(
    motion: &RationalMotion,
    times: &KeyTimes,
    estimated: &[Option<f64>],
) -> Result<TimeMap, Error> {
    let n = motion.segment_count();
    let t2: Vec<f64> = motion.diagnostics().iter().map(|d| d.t2).collect();
    let segs = motion.segments();
    let at = |seg: usize, t: f64| {
        let s = segs[seg].state(t);
        (s.angular_velocity.norm(), s.linear_velocity.norm())
    };
    time_map_from(n, &t2, at, times, estimated)
}

/// The time map before the translational part exists: angular speeds from the cubics,
/// and for the centre's speed ratio (used where the rotation rests) the $\varphi$ of each
/// side, which one β per position multiplies alike.
fn time_map_from_spline(
    spline: &SphericalSpline,
    times: &KeyTimes,
    estimated: &[Option<f64>],
) -> Result<TimeMap, Error> {
    let segs = spline.segments();
    let t2: Vec<f64> = segs.iter().map(|s| s.t2()).collect();
    let at = |seg: usize, t: f64| {
        let s = &segs[seg];
        let [q, dq, _] = s.q().eval_with_derivatives(t);
        let phi = s.phi();
        let centre = if t == 0.0 {
            phi[0]
        } else if t == 1.0 {
            phi[2]
        } else {
            phi[1]
        };
        (angular_velocity_fixed(&q, &dq).norm(), centre)
    };
    time_map_from(segs.len(), &t2, at, times, estimated)
}

/// The time crate's [`triple_time_map`] through `times`, its error as the fit's.
fn time_map_from(
    n: usize,
    t2: &[f64],
    at: impl Fn(usize, f64) -> (f64, f64),
    times: &KeyTimes,
    estimated: &[Option<f64>],
) -> Result<TimeMap, Error> {
    let keys = KeySpeeds {
        times: &times.times,
        angular_speeds: &times.angular_speeds,
        estimated_angular_speeds: estimated,
    };
    triple_time_map(n, t2, at, keys).map_err(|e| Error::Time {
        position: e.position,
        reason: e.reason,
    })
}

/// The interval sizes of the spherical part's minimal-energy segments: rotation angles, with
/// the centre's steps where the rotation barely moves ([`Spacing`]).
fn spacing(data: &HermiteData) -> Spacing {
    Spacing::of_motion(data.rotations().rotations(), data.key_centers().centers())
}

/// The data with one more position, the auxiliary middle of the last interval
/// ([maths (K7)](crate::maths#eq-k7)): at the mean of its two times, the pose and
/// velocities of the interpolant through the last three positions' values and derivatives
/// in time (the quintic Hermite interpolant of the quaternions in ℝ⁴, normalised; of the
/// centres with their velocities in time, given or estimated, else the polynomial through
/// the last six centres). `None` for data without times or velocities at those positions, or
/// when the augmented data do not validate.
fn with_auxiliary_middle(data: &HermiteData) -> Option<HermiteData> {
    let times = data.times()?;
    let n = data.position_count();
    if n < 4 {
        return None;
    }
    let tau = &times.times;
    let keys = data.rotations();
    let (q, c) = (keys.rotations(), data.key_centers().centers());
    let last3 = [n - 3, n - 2, n - 1];
    let mid = 0.5 * (tau[n - 2] + tau[n - 1]);
    // the quaternion quintic, and the unit curve's value and derivative at the middle
    let mut q_data = Vec::with_capacity(3);
    for &l in &last3 {
        let u = keys.given(l)?;
        q_data.push((
            tau[l],
            [q[l].w, q[l].i, q[l].j, q[l].k],
            Some([u.w, u.i, u.j, u.k]),
        ));
    }
    let (p, dp) = hermite_at(&q_data, mid);
    let p = nalgebra::Quaternion::new(p[0], p[1], p[2], p[3]);
    let dp = nalgebra::Quaternion::new(dp[0], dp[1], dp[2], dp[3]);
    let len = p.norm();
    if !(len > 0.0 && len.is_finite()) {
        return None;
    }
    // d/dτ (p/|p|) = p'/|p| − p (p·p')/|p|³
    let unit = p / len;
    let velocity = dp / len - unit * (p.coords.dot(&dp.coords) / (len * len));
    // the centre: quintic Hermite with the velocities in time at the three (given, or the
    // seven-point estimates), else the polynomial through the last (up to) six centres; the
    // middle's velocity is passed on only where the three were given
    let given = data.given_linear_velocities();
    let velocities = data.linear_velocities().unwrap_or_default();
    let (centre, linear) = if last3.iter().all(|l| velocities[*l].is_some()) {
        let c_data: Vec<_> = last3
            .iter()
            .map(|&l| {
                (
                    tau[l],
                    [c[l].x, c[l].y, c[l].z],
                    velocities[l].map(|v| [v.x, v.y, v.z]),
                )
            })
            .collect();
        let (x, v) = hermite_at(&c_data, mid);
        let all_given = last3.iter().all(|l| given[*l].is_some());
        (x, all_given.then(|| Vector3::from(v)))
    } else {
        let c_data: Vec<_> = (n.saturating_sub(6)..n)
            .map(|l| (tau[l], [c[l].x, c[l].y, c[l].z], None))
            .collect();
        (hermite_at(&c_data, mid).0, None)
    };
    let mut positions = data_positions(data);
    let mut middle = Position::from_quaternion(Vector3::from(centre), unit)
        .at_time(mid)
        .with_velocity_quaternion(velocity);
    middle.linear_velocity = linear;
    positions.insert(n - 1, middle);
    HermiteData::new(&positions).ok()
}

/// The data as positions again (keys after their sign choices, given velocities and
/// tangents, times): what an augmented copy of the data starts from.
fn data_positions(data: &HermiteData) -> Vec<Position> {
    let (keys, c) = (data.rotations(), data.key_centers().centers());
    let q = keys.rotations();
    let times = data.times().map(|t| &t.times);
    (0..data.position_count())
        .map(|l| {
            let mut p = Position::from_quaternion(c[l], q[l]);
            if let Some(tau) = times {
                p = p.at_time(tau[l]);
            }
            p.velocity = keys.given(l).map(Velocity::Quaternion);
            p.tangent = data.given_tangents()[l];
            p.linear_velocity = data.given_linear_velocities()[l];
            p
        })
        .collect()
}

/// The data without times with one more position, the auxiliary middle of the last interval
/// ([maths (K7)](crate::maths#eq-k7)): the pose of the source's closed form through positions
/// 1…n−1 (an odd count) at the middle of its last segment's second half, with its angular
/// velocity and tangent converted from that fit's parameter $u$ to the data's own by
/// $\lambda = du/ds$: the ratio of the given angular speed to the fit's at the last
/// segment's three positions, interpolated quadratically in $u$. `None` where that fit
/// fails, a speed there is zero, or the augmented data do not validate.
fn with_auxiliary_middle_untimed(data: &HermiteData, options: &FitOptions) -> Option<HermiteData> {
    let n = data.position_count();
    let mut positions = data_positions(data);
    let odd = triple_fit(&HermiteData::new(&positions[1..]).ok()?, options).ok()?;
    let t2 = odd.diagnostics().last()?.t2;
    // the last segment's three points (positions n−3, n−2, n−1) and the middle of its
    // second half, in its local parameter: at t = 0 the segment's own velocity, not the
    // previous segment's end (u = N − 1 would locate there, and its scale differs)
    let segment = odd.segments().last()?;
    let nodes = [0.0, t2, 1.0];
    let at = t2 + 0.5 * (1.0 - t2);
    let keys = data.rotations();
    let mut lambda = [0.0; 3];
    for (i, (t, l)) in nodes.iter().zip([n - 3, n - 2, n - 1]).enumerate() {
        let given = angular_velocity_fixed(&keys.rotations()[l], &keys.given(l)?).norm();
        let fitted = segment.state(*t).angular_velocity.norm();
        lambda[i] = given / fitted;
        if !(lambda[i].is_finite() && lambda[i] > 0.0) {
            return None;
        }
    }
    // Lagrange's quadratic through the three ratios, at the middle
    let [a, b, c] = nodes;
    let scale = lambda[0] * (at - b) * (at - c) / ((a - b) * (a - c))
        + lambda[1] * (at - a) * (at - c) / ((b - a) * (b - c))
        + lambda[2] * (at - a) * (at - b) / ((c - a) * (c - b));
    let state = segment.state(at);
    let q = *state.pose.rotation.quaternion();
    // the unit curve's derivative from the fixed-frame angular velocity: q' = ½ ω q
    let velocity = nalgebra::Quaternion::from_imag(state.angular_velocity * scale) * q * 0.5;
    let middle = Position::from_quaternion(state.pose.translation.vector, q)
        .with_velocity_quaternion(velocity)
        .with_tangent(state.linear_velocity * scale);
    positions.insert(n - 1, middle);
    HermiteData::new(&positions).ok()
}

/// A point of [`hermite_at`]: a time, a value and optionally the derivative there.
type HermitePoint<const D: usize> = (f64, [f64; D], Option<[f64; D]>);

/// The value and derivative at `at` of the polynomial through `points`: each a time, a
/// value and optionally the derivative there (a derivative counts as a repeated node, the
/// confluent divided differences of Hermite interpolation). Times are taken relative to
/// `at` so that the differences are of the data's own size.
fn hermite_at<const D: usize>(points: &[HermitePoint<D>], at: f64) -> ([f64; D], [f64; D]) {
    // the nodes with repeats, and the first column of the divided-difference table
    let mut z: Vec<f64> = Vec::new();
    let mut coeffs: Vec<[f64; D]> = Vec::new();
    let mut derivative: Vec<Option<[f64; D]>> = Vec::new();
    for (t, v, d) in points {
        z.push(t - at);
        coeffs.push(*v);
        derivative.push(None);
        if let Some(d) = d {
            z.push(t - at);
            coeffs.push(*v);
            derivative.push(Some(*d));
        }
    }
    let m = z.len();
    // coefficients of the Newton form, in place: after column j, coeffs[i] = f[z_{i-j} … z_i]
    for j in 1..m {
        for i in (j..m).rev() {
            let dz = z[i] - z[i - j];
            coeffs[i] = if dz == 0.0 {
                // a repeated node: only in the first column, where it is the derivative
                derivative[i].unwrap_or([0.0; D])
            } else {
                std::array::from_fn(|k| (coeffs[i][k] - coeffs[i - 1][k]) / dz)
            };
        }
    }
    // Newton's form at 0 (the time `at`) and its derivative, by Horner's rule from the top
    let (mut value, mut slope) = (coeffs[m - 1], [0.0; D]);
    for i in (0..m - 1).rev() {
        for k in 0..D {
            slope[k] = slope[k] * (0.0 - z[i]) + value[k];
            value[k] = value[k] * (0.0 - z[i]) + coeffs[i][k];
        }
    }
    (value, slope)
}
