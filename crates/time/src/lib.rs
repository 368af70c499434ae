//! Time for rational motions: the strictly increasing map $\tau \mapsto u$ from a log's
//! times to a motion's parameter, and how a motion's key times and speeds choose it
//! ([maths §11](crate::maths#time-map)).
//!
//! - [`TimeMap`]: a piecewise polynomial map through given points with one-sided slopes,
//!   cubic pieces or quintic spans of three points, strictly increasing by construction,
//!   with its inverse lookup and derivative.
//! - [`triple_time_map`]: the map of a motion in the source's triple layout, through its
//!   key times, with the junctions' speed ratios and the given angular speeds.
//!
//! The key layout's map is piecewise linear on its knots (`rational_motion_spherical::Knots`).
//!
//! ```
//! use rational_motion_time::{Form, TimeMap};
//! // three key times mapped to u = 0, 1, 2 with the secants' slopes
//! let map = TimeMap::new(vec![0.0, 0.5, 2.0], vec![0.0, 1.0, 2.0],
//!     vec![[2.0, 2.0], [2.0, 2.0 / 3.0], [2.0 / 3.0, 2.0 / 3.0]], Form::Cubic).unwrap();
//! assert_eq!(map.range(), (0.0, 2.0));
//! assert!((map.value(0.5) - 1.0).abs() < 1e-15);
//! let (u, du) = map.eval(1.25);
//! assert!(u > 1.0 && u < 2.0 && du > 0.0);
//! ```

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod timemap;
mod triples;

pub use timemap::{Form, TimeMap};
pub use triples::{KeySpeeds, TimingError, triple_time_map};

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
