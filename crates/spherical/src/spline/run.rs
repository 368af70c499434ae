//! Step 2 of the spline: the minimal-energy construction in runs of consecutive segments,
//! with the pins that hold given velocities at their floors and the demotion of closed-form
//! neighbours a run cannot follow ([maths §4b](crate::maths#spherical-energy)).

use super::*;

/// A minimal-energy segment whose speed factor at a direction it shares with a
/// closed-form neighbour differs from its natural one (its size) by more than this factor
/// takes that neighbour in: the estimated direction suits the closed form but not the
/// run (measured: ×1250 where the run balloons, |q|² up to 10⁵; within ×3 on smooth data).
pub(super) const SPEED_MISMATCH: f64 = 10.0;

/// Where the scale $\lambda_2$ of the middle rotation is an unknown (a given middle velocity,
/// or a rest that needs it), it is at least this ([maths §4b](crate::maths#speed-floor)): $r =
/// |q|^2$ at the middle then keeps a quarter of its value at the ends. Lower, the energy is
/// shrinking the cubic towards the origin of ℍ (its energy scales with $\lambda_2^2$), not
/// fitting the data; at zero or below the cubic would reach $-Q_2$.
pub(super) const LAMBDA_FLOOR: f64 = 0.5;

/// Step 2 of [`SphericalSpline::fit_with_construction`]: the minimal-energy construction on
/// the segments the closed form left, in runs of consecutive segments; a run that cannot
/// follow a direction it shares with a closed-form neighbour takes that neighbour in, and
/// only the runs that changed are solved again. The segments in order.
pub(super) fn choose_the_rest(
    keys: &RotationKeys,
    spacing: &Spacing,
    known: &[Known],
    mut closed: Vec<Option<SphericalSegment>>,
) -> Result<Vec<SphericalSegment>, SphericalError> {
    let n = closed.len();
    let mut chosen: Vec<Option<SphericalSegment>> = vec![None; n];
    loop {
        let mut demoted = Vec::new();
        let mut k = 0;
        while k < n {
            if closed[k].is_some() || chosen[k].is_some() {
                k += 1;
                continue;
            }
            // a run ends at a knot whose direction is not chosen (given, or a rest): the
            // segments on its two sides share no unknown there and are solved apart
            let first = k;
            while k < n && closed[k].is_none() {
                k += 1;
                if matches!(known[2 * k], Known::Given(_) | Known::Rest) {
                    break;
                }
            }
            let last = k - 1;
            match solve_run(keys, spacing, known, &closed, first, last) {
                Ok(segments) => {
                    for (s, seg) in segments.into_iter().enumerate() {
                        chosen[first + s] = Some(seg);
                    }
                }
                Err(RunError::Demote(neighbours)) => demoted.extend(neighbours),
                Err(RunError::Fail(e)) => return Err(e),
            }
        }
        if demoted.is_empty() {
            break;
        }
        for &j in &demoted {
            closed[j] = None;
        }
        // the runs next to a demoted segment are solved again
        for &j in &demoted {
            let mut lo = j;
            while lo > 0 && closed[lo - 1].is_none() {
                lo -= 1;
            }
            let mut hi = j;
            while hi + 1 < n && closed[hi + 1].is_none() {
                hi += 1;
            }
            for c in &mut chosen[lo..=hi] {
                *c = None;
            }
        }
    }
    Ok(closed
        .into_iter()
        .zip(chosen)
        .filter_map(|(a, b)| a.or(b))
        .collect())
}

/// Why a run was not built.
pub(super) enum RunError {
    /// These closed-form segments share estimated directions the run cannot follow: they
    /// join the run.
    Demote(Vec<usize>),
    /// The run cannot be built at all.
    Fail(SphericalError),
}

/// Solves segments `first..=last` by the minimal-energy construction. Knot directions are
/// fixed where given or shared with a closed-form neighbour (which uses the estimate there)
/// and chosen elsewhere; a shared estimate the run cannot follow forward at a sensible
/// speed sends its neighbour into the run ([maths §4b](crate::maths#spherical-energy)).
pub(super) fn solve_run(
    keys: &RotationKeys,
    spacing: &Spacing,
    known: &[Known],
    closed: &[Option<SphericalSegment>],
    first: usize,
    last: usize,
) -> Result<Vec<SphericalSegment>, RunError> {
    let count = last + 1 - first;
    let closed_at = |k: usize| closed.get(k).is_some_and(Option::is_some);
    // the closed-form neighbour sharing the run's knot `knot`, if any
    let neighbour = |knot: usize| {
        let j = first + knot;
        match knot {
            0 => j.checked_sub(1).filter(|&k| closed_at(k)),
            k if k == count => Some(j).filter(|&k| closed_at(k)),
            _ => None,
        }
    };
    let (knots, middles) = run_kinds(known, first, last, &neighbour);
    let shared = |knot: usize| matches!(known[2 * (first + knot)], Known::Estimated(_));
    let (t2, sizes): (Vec<f64>, Vec<f64>) = (first..=last).map(|k| spacing.segment(k)).unzip();
    let fail = |segment: usize, error| RunError::Fail(SphericalError { segment, error });
    let rotations = keys.rotations();
    // the floor and the turn at `node` of the run's segment `s`
    let floor = |u: Quaternion<f64>, s: usize, node: usize| {
        speed_floor(
            keys,
            u,
            sizes[s],
            (2 * (first + s), node, t2[s]),
            TIMED_SLOPE,
        )
    };
    let against = |u: Quaternion<f64>, s: usize, node: usize| {
        u.dot(&node_turn(rotations, 2 * (first + s), node)) < 0.0
    };
    let given_at = |p: usize| match known[p] {
        Known::Given(u) => Some(u),
        _ => None,
    };
    let mut run = Run {
        rotations,
        first,
        knots: knots.clone(),
        middles,
        t2: t2.clone(),
        sizes: sizes.clone(),
        pins: vec![[None; 2]; count + 1],
        middle_pins: vec![None; count],
        lambda_pins: vec![None; count],
    };
    // an admissible solution from before the latest pins, and the error the pins were meant
    // to avoid: the fallbacks when the pinned system has no solution
    let mut unpinned: Option<Vec<energy::Solved>> = None;
    let mut first_error: Option<RunError> = None;
    // where the pins would send a closed-form neighbour into the run, the solution from
    // before them stands if it can: without times always (its factors are positive; the
    // floors shape the fit), with times where the time map can follow its given factors
    // (slopes within MONOTONE_LIMIT of the secants); otherwise the neighbour joins
    let followed = |solved: &[energy::Solved]| {
        keys.durations().is_none()
            || solved.iter().enumerate().all(|(s, seg)| {
                let start = 2 * (first + s);
                (0..3).all(|node| {
                    given_at(start + node).is_none_or(|u| {
                        let at = (start, node, t2[s]);
                        seg.phi[node] >= speed_floor(keys, u, sizes[s], at, MONOTONE_LIMIT)
                    })
                })
            })
    };
    let unpinned_usable = |unpinned: &mut Option<Vec<energy::Solved>>| {
        unpinned.take().filter(|solved| followed(solved))
    };
    let solved = 'solve: loop {
        let outcome = energy::solve(&run);
        if let Ok(solved) = &outcome
            && hold_at_floors(&mut run, solved, &given_at, &floor)
        {
            unpinned = Some(solved.clone());
            continue;
        }
        let pinned = unpinned.is_some() || first_error.is_some();
        match outcome {
            Ok(solved) => break solved,
            Err(Infeasible::Backwards(list)) => {
                let mut held = false;
                for b in list.iter().filter(|b| !shared(b.knot)) {
                    // a given direction the body would turn back on
                    let j = first + b.knot;
                    let (segment, node) = if b.side == 0 { (j - 1, 2) } else { (j, 0) };
                    let p = 2 * j;
                    let error = || {
                        fail(
                            segment,
                            SegmentError::GivenVelocityBackwards { node, phi: b.phi },
                        )
                    };
                    let Some(u) = given_at(p) else {
                        return Err(error());
                    };
                    // pointing against the turn the data make: refused; otherwise held at
                    // its floor
                    let s = segment - first;
                    if against(u, s, node) || run.pins[b.knot][b.side].is_some() {
                        // (the solution before the pins, where there was one)
                        if let Some(solved) = unpinned.take() {
                            break 'solve solved;
                        }
                        return Err(first_error.unwrap_or_else(error));
                    }
                    run.pins[b.knot][b.side] = Some(floor(u, s, node));
                    first_error.get_or_insert_with(error);
                    held = true;
                }
                if held {
                    continue;
                }
                // shared estimates the run cannot follow (with or without pins): their
                // neighbours join the run
                if let Some(solved) = unpinned_usable(&mut unpinned) {
                    break 'solve solved;
                }
                return Err(demote(list.iter().map(|b| b.knot).collect(), &neighbour));
            }
            Err(Infeasible::BackwardsMiddle { segment, phi }) => {
                let k = first + segment;
                let error = || fail(k, SegmentError::GivenVelocityBackwards { node: 1, phi });
                match given_at(2 * k + 1) {
                    Some(u) if run.middle_pins[segment].is_none() && !against(u, segment, 1) => {
                        run.middle_pins[segment] = Some(floor(u, segment, 1));
                        first_error.get_or_insert_with(error);
                    }
                    _ => {
                        if let Some(solved) = unpinned.take() {
                            break 'solve solved;
                        }
                        return Err(first_error.unwrap_or_else(error));
                    }
                }
            }
            // a segment held by a shared estimate may have too few unknowns for its conditions
            // (or for a pin as well): the estimate's neighbour joins the run, and the direction
            // becomes the run's
            Err(
                Infeasible::Inconsistent { segment, .. }
                | Infeasible::NegativeLambda { segment, .. },
            ) if [segment, segment + 1]
                .into_iter()
                .any(|knot| shared(knot) && neighbour(knot).is_some()) =>
            {
                if let Some(solved) = unpinned_usable(&mut unpinned) {
                    break 'solve solved;
                }
                return Err(demote(vec![segment, segment + 1], &neighbour));
            }
            // the scale, where it is an unknown, held at its floor
            Err(Infeasible::NegativeLambda { segment, lambda2 })
                if run.lambda_pins[segment].is_none() =>
            {
                run.lambda_pins[segment] = Some(LAMBDA_FLOOR);
                first_error.get_or_insert_with(|| {
                    fail(
                        first + segment,
                        SegmentError::NonPositiveLambda2 { lambda2 },
                    )
                });
            }
            // the pins leave the system no solution: the solution before them, or the error
            // they were meant to avoid
            Err(_) if pinned => match unpinned.take() {
                Some(solved) => break solved,
                None => {
                    return Err(
                        first_error.unwrap_or_else(|| fail(first, SegmentError::Unsolvable))
                    );
                }
            },
            Err(Infeasible::Inconsistent { segment, residual }) => {
                return Err(fail(
                    first + segment,
                    SegmentError::Contradictory { residual },
                ));
            }
            Err(Infeasible::NegativeLambda { segment, lambda2 }) => {
                return Err(first_error.unwrap_or_else(|| {
                    fail(
                        first + segment,
                        SegmentError::NonPositiveLambda2 { lambda2 },
                    )
                }));
            }
            Err(Infeasible::Singular) => return Err(fail(first, SegmentError::Unsolvable)),
        }
    };
    let rejected = speed_mismatches(&solved, &knots, &sizes, &shared);
    if rejected.is_empty() {
        build_chosen(&solved, &t2, first, &fail)
    } else {
        Err(demote(rejected, &neighbour))
    }
}

/// The kinds of a run's knots (a given direction or a closed-form neighbour's estimate is
/// fixed, a rest is a rest, the rest free) and of its middles, for segments `first..=last`;
/// `neighbour(knot)` is the closed-form segment sharing the run's knot, if any.
pub(super) fn run_kinds(
    known: &[Known],
    first: usize,
    last: usize,
    neighbour: &impl Fn(usize) -> Option<usize>,
) -> (Vec<Knot>, Vec<Middle>) {
    let knots: Vec<Knot> = (first..=last + 1)
        .enumerate()
        .map(|(knot, j)| match known[2 * j] {
            Known::Given(u) => Knot::Fixed(u),
            Known::Rest => Knot::Rest,
            Known::Estimated(u) if neighbour(knot).is_some() => Knot::Fixed(u),
            Known::Estimated(_) | Known::Unknown => Knot::Free,
        })
        .collect();
    let middles: Vec<Middle> = (first..=last)
        .map(|k| match known[2 * k + 1] {
            Known::Given(u) => Middle::Fixed(u),
            Known::Rest => Middle::Rest,
            _ => Middle::Free,
        })
        .collect();
    (knots, middles)
}

/// Given directions a solution follows below their floors, and scales below
/// [`LAMBDA_FLOOR`]: held there (pinned) for the next solve. Whether any was held.
pub(super) fn hold_at_floors(
    run: &mut Run,
    solved: &[energy::Solved],
    given_at: &impl Fn(usize) -> Option<Quaternion<f64>>,
    floor: &impl Fn(Quaternion<f64>, usize, usize) -> f64,
) -> bool {
    let first = run.first;
    let mut held = false;
    for (s, seg) in solved.iter().enumerate() {
        for node in 0..3 {
            let pin = pin_of(run, s, node);
            if let (Some(u), None) = (given_at(2 * (first + s) + node), *pin) {
                let f = floor(u, s, node);
                if seg.phi[node] < f {
                    *pin = Some(f);
                    held = true;
                }
            }
        }
        if seg.lambda2 < LAMBDA_FLOOR && run.lambda_pins[s].is_none() {
            run.lambda_pins[s] = Some(LAMBDA_FLOOR);
            held = true;
        }
    }
    held
}

/// The run's knots whose shared estimate a solution follows only at a speed factor far
/// from the natural one, the segment's size (beyond [`SPEED_MISMATCH`] either way).
pub(super) fn speed_mismatches(
    solved: &[energy::Solved],
    knots: &[Knot],
    sizes: &[f64],
    shared: &impl Fn(usize) -> bool,
) -> Vec<usize> {
    let mut rejected = Vec::new();
    for (s, seg) in solved.iter().enumerate() {
        for (node, knot) in [(0, s), (2, s + 1)] {
            let ratio = seg.phi[node] / sizes[s];
            let fixed = matches!(knots[knot], Knot::Fixed(_)) && shared(knot);
            if fixed && !(1.0 / SPEED_MISMATCH..=SPEED_MISMATCH).contains(&ratio) {
                rejected.push(knot);
            }
        }
    }
    rejected
}

/// The closed-form neighbours of the run's knots `rejected` (estimates are fixed only where
/// shared with one), which join the run.
pub(super) fn demote(
    rejected: Vec<usize>,
    neighbour: &impl Fn(usize) -> Option<usize>,
) -> RunError {
    let mut demote: Vec<usize> = rejected.into_iter().filter_map(neighbour).collect();
    demote.sort_unstable();
    demote.dedup();
    RunError::Demote(demote)
}

/// The segments of a solved run.
pub(super) fn build_chosen(
    solved: &[energy::Solved],
    t2: &[f64],
    first: usize,
    fail: &impl Fn(usize, SegmentError) -> RunError,
) -> Result<Vec<SphericalSegment>, RunError> {
    solved
        .iter()
        .enumerate()
        .map(|(s, seg)| {
            let node = InteriorNode::new(t2[s]).map_err(|_| {
                fail(
                    first + s,
                    SegmentError::T2OutOfRange {
                        cube_root_argument: 0.0,
                        t2: t2[s],
                    },
                )
            })?;
            SphericalSegment::chosen(node, seg).map_err(|e| fail(first + s, e))
        })
        .collect()
}
