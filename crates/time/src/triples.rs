//! The time map of a triple-layout motion through its key times
//! ([maths §11](crate::maths#time-map)).

use crate::{Form, TimeMap};
use rational_motion_poly::MONOTONE_LIMIT;

/// Angular speeds below this (per unit of u, relative to the motion's largest) count as a
/// rotational rest: the speed ratio at a junction then comes from the centre.
pub(crate) const REST_SPEED: f64 = 1e-9;

/// The key times of a triple-layout motion and what is known of its speed in time there.
#[derive(Debug, Clone, Copy)]
pub struct KeySpeeds<'a> {
    /// One time per position, strictly increasing.
    pub times: &'a [f64],
    /// The given angular speed per time unit at each position, where one was given.
    pub angular_speeds: &'a [Option<f64>],
    /// The angular speed per time unit estimated from the rotations, where nothing was given.
    pub estimated_angular_speeds: &'a [Option<f64>],
}

/// Why no time map passes through the key times: the position and the reason, in the
/// user's terms.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[error("position {position}: {reason}")]
pub struct TimingError {
    /// The position.
    pub position: usize,
    /// What is wrong and what to do.
    pub reason: String,
}

/// The time map of a triple-layout motion of `n` segments with middle parameters `t2`
/// through `keys` ([maths §11](crate::maths#time-map)): at each position the parameter
/// $u_\ell$ ($k$, $k + t_2$); one-sided slopes whose ratio at a junction is the junction's
/// speed ratio, the motion's angular and centre speeds per unit of $u$ on segment `k` at
/// `t` being `speeds(k, t)` (so velocities are continuous in time); and, where an angular
/// speed was given (or estimated, where that keeps the map increasing), the slope that
/// reproduces it.
///
/// # Errors
/// [`TimingError`] naming the position whose given angular speed is too fast for its
/// neighbours' times, or (position 0) when no strictly increasing map passes the times.
pub fn triple_time_map(
    n: usize,
    t2: &[f64],
    speeds: impl Fn(usize, f64) -> (f64, f64),
    keys: KeySpeeds<'_>,
) -> Result<TimeMap, TimingError> {
    let mut values = Vec::with_capacity(2 * n + 1);
    for (k, t) in t2.iter().enumerate() {
        values.push(k as f64);
        values.push(k as f64 + t);
    }
    values.push(n as f64);
    // per position: the motion's angular and centre speeds per unit of u, from the left
    // and from the right
    let sides = |l: usize| -> [(f64, f64); 2] {
        let (k, t) = (
            l / 2,
            if l.is_multiple_of(2) {
                0.0
            } else {
                values[l] - (l / 2) as f64
            },
        );
        if l % 2 == 1 {
            let v = speeds(k, t);
            [v, v]
        } else {
            let left = if k > 0 {
                speeds(k - 1, 1.0)
            } else {
                speeds(0, 0.0)
            };
            let right = if k < n {
                speeds(k, 0.0)
            } else {
                speeds(n - 1, 1.0)
            };
            [left, right]
        }
    };
    let all: Vec<[(f64, f64); 2]> = (0..=2 * n).map(sides).collect();
    let largest = all
        .iter()
        .flat_map(|s| [s[0].0, s[1].0])
        .fold(0.0f64, f64::max);
    let mut ratios = vec![1.0; 2 * n + 1];
    let mut given = vec![None; 2 * n + 1];
    for (l, [left, right]) in all.iter().enumerate() {
        // m⁻/m⁺ = |v(u⁺)|/|v(u⁻)|: the rotation's where it turns, else the centre's
        let rotating = left.0 > REST_SPEED * largest && right.0 > REST_SPEED * largest;
        let rho = if rotating {
            right.0 / left.0
        } else if left.1 > 0.0 && right.1 > 0.0 {
            right.1 / left.1
        } else {
            1.0
        };
        ratios[l] = rho;
        if let Some(speed) = keys.angular_speeds[l]
            && speed > 0.0
            && left.0 > REST_SPEED * largest
        {
            given[l] = Some(speed / left.0);
        }
    }
    let times = keys.times;
    let secant = |a: usize| (values[a + 1] - values[a]) / (times[a + 1] - times[a]);
    // estimated speeds in time set the slope too (the map then follows the rotation's own
    // timing to the stencil's order), where they leave the map strictly increasing
    for (l, [left, _]) in all.iter().enumerate() {
        if given[l].is_some() || left.0 <= REST_SPEED * largest {
            continue;
        }
        if let Some(speed) = keys.estimated_angular_speeds[l] {
            let m = speed / left.0;
            let fits = m > 0.0
                && (l == 0 || m <= MONOTONE_LIMIT * secant(l - 1))
                && (l == 2 * n || m / ratios[l] <= MONOTONE_LIMIT * secant(l));
            if fits {
                given[l] = Some(m);
            }
        }
    }
    // a given speed must leave room for a strictly increasing map on both sides
    for (l, m) in given.iter().enumerate() {
        if let Some(m) = m {
            let too_fast = (l > 0 && *m > MONOTONE_LIMIT * secant(l - 1))
                || (l < 2 * n && m / ratios[l] > MONOTONE_LIMIT * secant(l));
            if too_fast {
                return Err(TimingError {
                    position: l,
                    reason: format!(
                        "its angular speed {} per time unit is too fast for the times of its neighbours (the motion would have to turn back); give a smaller speed or times further apart",
                        keys.angular_speeds[l].unwrap_or_default()
                    ),
                });
            }
        }
    }
    TimeMap::monotone(times.to_vec(), values, &ratios, &given, Form::QuinticSpans).map_err(|e| {
        TimingError {
            position: 0,
            reason: format!("no strictly increasing time map through the key times: {e}"),
        }
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn the_map_passes_every_position_at_its_time_and_refuses_a_speed_it_cannot_reach() {
        // one segment, t₂ = 0.4, the body turning at one radian per unit of u throughout
        let (times, none) = ([0.0, 1.0, 3.0], [None; 3]);
        let keys = KeySpeeds {
            times: &times,
            angular_speeds: &none,
            estimated_angular_speeds: &none,
        };
        let map = triple_time_map(1, &[0.4], |_, _| (1.0, 1.0), keys).unwrap();
        for (tau, u) in [(0.0, 0.0), (1.0, 0.4), (3.0, 1.0)] {
            assert!((map.value(tau) - u).abs() < 1e-12, "u({tau})");
        }
        // equal speeds on both sides of the middle: one slope there
        let [left, right] = map.slopes()[1];
        assert!((left - right).abs() < 1e-15 * left);
        // a given speed of 0.5 rad per time unit at the middle: du/dτ = 0.5 there
        let given = [None, Some(0.5), None];
        let keys = KeySpeeds {
            angular_speeds: &given,
            ..keys
        };
        let map = triple_time_map(1, &[0.4], |_, _| (1.0, 1.0), keys).unwrap();
        assert!((map.eval(1.0).1 - 0.5).abs() < 1e-12, "{:?}", map.eval(1.0));
        // 100 rad per time unit would have to cover u = 0.4 in far less than the time
        // between the positions: refused, naming the position
        let fast = [None, Some(100.0), None];
        let keys = KeySpeeds {
            angular_speeds: &fast,
            ..keys
        };
        let e = triple_time_map(1, &[0.4], |_, _| (1.0, 1.0), keys).unwrap_err();
        assert_eq!(e.position, 1);
        assert!(e.reason.contains("too fast"), "{e}");
    }
}
