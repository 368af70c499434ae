//! Polynomials, Hermite bases, rational curves and quadrature for rational spline motions:
//! the bottom layer of [rational-motion](https://docs.rs/rational-motion) and its one home
//! for shared numerics.
//!
//! ```
//! use rational_motion_poly::{HermiteBasis5, Poly, Tolerance, integrate_adaptive};
//!
//! // p(t) = 1 − 2t + t³, evaluated with its first two derivatives in one Horner pass.
//! let p = Poly::new([1.0, -2.0, 0.0, 1.0]);
//! let [v, d1, d2] = p.eval_with_derivatives(0.5);
//! assert_eq!([v, d1, d2], [0.125, -1.25, 3.0]);
//!
//! // The quintic Hermite basis on the nodes (0, τ, 1) reproduces any quintic.
//! let basis = HermiteBasis5::new(0.3).unwrap();
//! let q = Poly::new([0.5, -1.0, 2.0, 0.0, 3.0, -1.5]);
//! let rebuilt = basis.interpolate(
//!     [q.eval(0.0), q.eval(0.3), q.eval(1.0)],
//!     [q.derivative().eval(0.0), q.derivative().eval(0.3), q.derivative().eval(1.0)],
//! );
//! assert!(rebuilt.coeffs.iter().zip(&q.coeffs).all(|(a, b)| (a - b).abs() < 1e-12));
//!
//! // Two integrals on shared nodes, with an error estimate.
//! let tol = Tolerance::relative(1e-12);
//! let r = integrate_adaptive(0.0, 1.0, &tol, |t, out: &mut [f64; 2]| {
//!     out[0] = 1.0 / (1.0 + t * t);
//!     out[1] = t.exp();
//! })
//! .unwrap();
//! assert!((r.value[0] - std::f64::consts::FRAC_PI_4).abs() < 1e-14);
//! assert!((r.value[1] - (std::f64::consts::E - 1.0)).abs() < 1e-14);
//! assert!(r.error < 1e-12 * 2.0);
//! ```
//!
//! - [`Poly`] is a dense polynomial in the monomial basis whose coefficients are scalars
//!   (`Poly<C>`), vectors of ℝ³ ([`Poly3`]) or quaternions ([`Coefficient`]); the capacity
//!   `C` is a type parameter, so polynomials live on the stack. Evaluation by Horner's
//!   scheme (value and two derivatives in one pass), derivative, sum, product, scaling,
//!   exact integral over $\[0, 1\]$, the squared norm $|p|^2$ of a vector or quaternion
//!   curve, the cubic Hermite interpolant, conversion to and from the Bernstein basis,
//!   degree elevation and the product of Bernstein forms ([`to_bernstein`],
//!   [`from_bernstein`], [`elevate_bernstein`], [`bernstein_product`]), and de Casteljau's
//!   algorithm ([`bernstein_point`], [`bernstein_split`]).
//! - [`RationalBezier`]: the rational Bézier curve of degree six, the exact form of a body
//!   point's path over one segment.
//! - [`RationalCurve`] and [`Quotient`]: $c = w/r$ and the quotient rule for $c'$, $c''$.
//! - [`HermiteBasis5`] and [`HermiteBasis6`]: the quintic and sextic Hermite bases on the
//!   nodes $(0, \tau, 1)$ ([maths §5](crate::maths#translational-part)).
//! - [`GaussLegendre`]: Gauss–Legendre rules on $\[0, 1\]$, computed by Newton's method on
//!   the Legendre polynomials and polished in double-double.
//! - [`integrate_adaptive`]: globally adaptive Gauss–Kronrod quadrature of vector-valued
//!   integrands (all entries on shared nodes), with an error estimate and a typed
//!   failure when the tolerance cannot be met ([`GaussKronrod`]: generated tables).
//! - [`DoubleDouble`]: double-double arithmetic (sums, products, quotients, $2\times2$
//!   determinants) for the computations that need more than f64.
//! - [`lagrange_slopes`]: derivative estimates from samples.
//! - [`angle_between`]: the angle between two vectors, robust for any size.
//! - [`Derived`]: a value formed from its owner's data when first read, outside the owner's
//!   equality (the keys' estimates).
//! - [`MONOTONE_LIMIT`]: the slope bound that keeps a cubic Hermite piece increasing (shared
//!   by the time map of `rational-motion-time` and the spherical speed floors).
//! - [`locate`] and [`map_pieces`]: the unit-knot convention of piecewise curves, and
//!   per-piece work (in parallel with the `parallel` feature).
//! - [`Shown`]: a number as every layer's error messages print it (never hundreds of
//!   digits).
//!
//! The mathematics the crates of the workspace implement is in [`maths`].

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

mod adaptive;
mod angle;
mod bernstein;
mod coefficient;
mod derived;
mod double_double;
mod error;
mod gauss;
mod hermite;
mod kronrod;
mod kronrod_tables;
mod piecewise;
mod polynomial;
mod rational;
mod shown;
mod spline;
mod stencil;

pub use adaptive::{
    MAX_SUBINTERVALS, MIN_RELATIVE_TOLERANCE, Quadrature, QuadratureError, Tolerance,
    integrate_adaptive, integrate_adaptive_with,
};
pub use angle::angle_between;
pub use bernstein::{
    RationalBezier, bernstein_point, bernstein_product, bernstein_split, elevate_bernstein,
    from_bernstein, to_bernstein,
};
pub use coefficient::{Coefficient, InnerProduct, all_finite};
pub use derived::Derived;
pub use double_double::{DoubleDouble, PreSplit};
pub use error::PolyError;
pub use gauss::{GaussLegendre, MAX_GAUSS_LEGENDRE_POINTS, legendre};
pub use hermite::{HermiteBasis5, HermiteBasis6, InteriorNode};
pub use kronrod::GaussKronrod;
pub use piecewise::{OutOfRange, locate, locate_checked, map_pieces};
pub use polynomial::{Poly, Poly3, Powers};
pub use rational::{Quotient, RationalCurve};
pub use shown::Shown;
pub use spline::{against_every_step, glitch_clamps, hermite_curvatures, spline_slopes_with};
pub use stencil::{lagrange_slopes, spline_slopes, stretch_slopes};

/// Slopes up to this multiple of a piece's secant keep the cubic Hermite piece strictly
/// increasing: with $\alpha, \beta \in (0, 3)$ for the two end slopes over the secant,
/// the piece's derivative is positive inside (Fritsch and Carlson's square); 2.9 keeps a
/// margin from the boundary, where the derivative touches zero.
pub const MONOTONE_LIMIT: f64 = 2.9;

#[doc = include_str!("../maths.md")]
pub mod maths {}

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
