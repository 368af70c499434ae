//! The translational part of a rational spline motion of degree six (SPEC §2, §5): the
//! centre curve $c = w/r$ with $r = |q|^2$ from the spherical part and a polynomial
//! numerator $w$, interpolating centres $C_i$ and unit tangents $d_i$ with $G^1$
//! continuity, $c(t_i) = C_i$ and $c'(t_i) = \varphi_i\beta_i d_i$ (conditions (2)).
//! The tangent lengths $\beta_i > 0$ are free; they are chosen by one of four methods
//! ([`Method`]) and, for the energy minimisers, locally or coupled across junctions
//! ([`Coupling`]).
//!
//! ```
//! use nalgebra::{Quaternion, Vector3};
//! use rational_motion_spherical::{Mode, SphericalSpline};
//! use rational_motion_translation::{fit, Method, TranslationOptions};
//!
//! // Three positions turning about z while the centre moves along a bent path.
//! let turn = |a: f64| Quaternion::new((a / 2.0).cos(), 0.1 * a, 0.05 * a * a, (a / 2.0).sin());
//! let dturn = |a: f64| Quaternion::new(-(a / 2.0).sin() / 2.0, 0.1, 0.1 * a, (a / 2.0).cos() / 2.0);
//! let rotations: Vec<_> = [0.0, 0.5, 1.0].iter().map(|a| turn(*a)).collect();
//! let velocities: Vec<_> = [0.0, 0.5, 1.0].iter().map(|a| dturn(*a)).collect();
//! let spline = SphericalSpline::fit(&rotations, &velocities, Mode::Strict).unwrap();
//!
//! let centers = [Vector3::new(0.0, 0.0, 0.0), Vector3::new(1.0, 0.5, 0.0), Vector3::new(2.0, 0.0, 0.5)];
//! let tangents = [Vector3::new(1.0, 1.0, 0.0), Vector3::new(1.0, 0.0, 0.2), Vector3::new(1.0, -1.0, 0.5)];
//! let options = TranslationOptions { method: Method::Degree5, ..Default::default() };
//! let translation = fit(&spline, &centers, &tangents, &options)?;
//!
//! // c = w/r passes through the centres at t = 0, t₂, 1.
//! let seg = &translation.segments[0];
//! let r = spline.segments()[0].r();
//! for (t, c) in [0.0, spline.segments()[0].t2, 1.0].into_iter().zip(centers) {
//!     assert!((seg.w.eval(t) / r.eval(t) - c).norm() < 1e-12);
//! }
//! assert!(seg.beta.iter().all(|b| *b > 0.0));
//! # Ok::<(), rational_motion_translation::TranslationError>(())
//! ```
//!
//! # The methods
//!
//! With the quintic Hermite basis $h_{k,5}$ on $(0, t_2, 1)$ write $w = A_6 v$,
//! $A_6 = (C_1, C_2, C_3, \beta_1 d_1, \beta_2 d_2, \beta_3 d_3)$ and
//! $v = \big((r(t_i)h_{i,5} + r'(t_i)h_{i+3,5})_i, (\varphi_i r(t_i)h_{i+3,5})_i\big)$. The
//! shape energy (8) is $E = \delta E_1 + (1-\delta)E_2$ with $E_1 = \int_0^1|c'|^2$ (stretch)
//! and $E_2 = \int_0^1|c''|^2$ (bend).
//!
//! | method | $w$ | β | when to use |
//! |---|---|---|---|
//! | [`Method::Fixed`] (a) | degree 5 | given (default 1) | you know good tangent lengths, or want the cheapest fit |
//! | [`Method::Degree4`] (b) | degree 4 | forced by (9) | lowest degree; β may come out ≤ 0 (reported per position; refused in strict mode) |
//! | [`Method::Degree5`] (c) | degree 5 | minimise $E$: $D\beta = g$ (10) | the default: smooth, cheap, robust |
//! | [`Method::Degree6`] (d) | degree 6 | minimise $E$ over β and $e = w''(t_2)$: (11) | lowest energy; the only method invariant under translating the data |
//!
//! The energy's weight δ trades stretch against bend: δ near 1 favours short, taut
//! curves (and small β), δ near 0 favours gently bending ones. [`Coupling::Local`] lets
//! each segment choose its own β: the centre is $G^1$, but other body points kink at the
//! junctions because the two sides' β differ there. [`Coupling::Coupled`] shares one β
//! per position and minimises the total energy, so every point moves $G^1$ (SPEC §5,
//! "Beyond the source"); on the SPEC's five-position example it costs 1.6 % more energy
//! (49.833 against 49.070 for degree 5).
//!
//! # The SPEC §6 degree-6 energy
//!
//! The source reports 433.09 for method (d) on the reference example at δ = ½. At the
//! source's own β and e (which this crate reproduces to every printed digit) the energy
//! is 422.8687842542, and that is what is reported here. It was confirmed three ways: by
//! this crate's adaptive Gauss–Kronrod integrator (error estimate below $10^{-9}$), by a
//! brute-force 64-point Gauss–Legendre rule on 64 subintervals of the explicit curve (a
//! test), and by an independent mpmath computation at 30 digits
//! (`tests/reference/translation.py`). Since the degree-6 family contains the degree-5
//! one, its minimum cannot exceed the degree-5 minimum 443.83, which 433.09 would respect,
//! but the minimiser is unique and its energy is 422.87.
//!
//! # Numerics
//!
//! The integrals $\int F$ of (10), (11) have rational integrands (denominators $r^4$,
//! $r^6$); all entries are integrated on shared nodes by the poly crate's adaptive
//! Gauss–Kronrod rule to relative tolerance [`QUADRATURE_TOLERANCE`] and the estimate is
//! kept ([`TranslationalSegment::quadrature_error`]). On wild segments (where $|q|^2$
//! varies by $10^5$) rounding in the integrands keeps the estimate above $10^{-12}$; the
//! best estimate is then used if it is within [`ACCEPTABLE_RELATIVE_ERROR`], and the
//! achieved error is what `quadrature_error` and [`Energy::error`] report. The small systems are equilibrated
//! and solved with faer (Cholesky for (10), (11); LU for (9)); an equilibrated reciprocal
//! condition estimate at or below [`SINGULAR_TOLERANCE`] is a typed error naming the
//! segment. The coupled system is assembled sparse and solved by faer's sparse Cholesky.
//! A single-segment solve ([`solve_segment`]) allocates nothing.

mod coupled;
mod dense;
mod energy;
mod error;
mod fit;
mod gram;
mod options;
mod segment;

pub use dense::SINGULAR_TOLERANCE;
pub use energy::{Energy, energy};
pub use error::{Input, System, TranslationError};
pub use fit::{NonPositiveBetaFlag, Translation, fit};
pub use gram::ACCEPTABLE_RELATIVE_ERROR;
pub use options::{Coupling, Method, QUADRATURE_TOLERANCE, SegmentMethod, TranslationOptions};
pub use segment::{SegmentInput, TranslationalSegment, solve_segment};

/// The crate README's examples, compiled and run as doctests.
#[cfg(doctest)]
#[doc = include_str!("../README.md")]
struct ReadmeDoctests;
