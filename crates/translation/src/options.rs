//! The fit's options: the method (carrying its own data), the energy weight, the mode,
//! the quadrature tolerance.

use crate::OptionsError;
use rational_motion_spherical::Mode;

/// Whether the segments choose their tangent lengths independently
/// ([maths §6](crate::maths#coupled)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Coupling {
    /// Each segment minimises its own energy (the source's method). The centre path is
    /// G¹, but at a junction the two segments generally pick different β, so the paths of
    /// other body points kink there.
    #[default]
    Local,
    /// One β per position, shared by the two segments that meet there, minimising the
    /// total energy $\sum_k E^k$: every point of the body moves G¹. Costs a little energy
    /// against the local optimum.
    Coupled,
}

impl std::fmt::Display for Coupling {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Coupling::Local => "local",
            Coupling::Coupled => "coupled",
        })
    }
}

/// How the tangent lengths β (and, for degree 6, $e = w''(t_2)$) are chosen
/// ([maths §5](crate::maths#translational-part)). Each method carries what it needs: the
/// fixed β, or the coupling of the energy minimisers (the other combinations mean
/// nothing, so they cannot be written down).
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub enum Method {
    /// [(a)](crate::maths#method-a): the given β, $w$ of degree 5. `None`: β = 1 at every
    /// position (the source's default); otherwise one β > 0 per position. The β are per
    /// position, so every body point moves G¹.
    FixedBeta(Option<Vec<f64>>),
    /// [(b)](crate::maths#eq-9): $w$ of degree 4; the 18 conditions force β by (9). No
    /// energy is minimised and β may come out ≤ 0 (reported; refused in strict mode).
    Degree4,
    /// [(c)](crate::maths#eq-10): $w$ of degree 5 with β minimising the energy, system (10),
    /// locally or coupled across junctions.
    Degree5(Coupling),
    /// [(d)](crate::maths#eq-11): $w$ of degree 6 with β and $e = w''(t_2)$ minimising the
    /// energy, system (11), locally or coupled. Its family contains degree 5, so its
    /// energy is never higher.
    Degree6(Coupling),
    /// β from the centre's speed along the motion's own parametrisation
    /// ([maths §5](crate::maths#natural-beta)), $w$ of degree 5 as in (a): the tangent
    /// lengths a smooth path through the data would have, estimated from the centres and
    /// the rotation's speed. One β per position, so every body point moves G¹; no energy is
    /// minimised. The most accurate method (order ≈ 5–6 where the energy minimisers reach
    /// ≈ 4).
    Natural,
    /// (e) β from the centre's speeds per time unit ([maths (T4)](crate::maths#speeds)):
    /// with key times, $\beta_\ell = \lvert v_\ell\rvert/(\varphi_\ell m_\ell)$ where the centre's
    /// velocity $v_\ell$ is given or estimated in time ($m_\ell$ the time map's slope), the
    /// natural β elsewhere; $w$ of degree 5 as in (a), one β per position (every body point
    /// G¹). The times live in the facade's data, which computes these β: `None` asks it to
    /// (what the default [`Method::Natural`] does by itself when positions have times and
    /// speeds); `Some(β)`, one per position, is what a fit records, and fits as (a) with them.
    Speeds(Option<Vec<f64>>),
}

impl Method {
    /// The coupling: [`Coupling::Coupled`] only for a coupled energy minimiser.
    pub fn coupling(&self) -> Coupling {
        match self {
            Method::Degree5(c) | Method::Degree6(c) => *c,
            Method::FixedBeta(_) | Method::Degree4 | Method::Natural | Method::Speeds(_) => {
                Coupling::Local
            }
        }
    }
}

impl std::fmt::Display for Method {
    /// The method in words: `natural`, `fixed β`, `degree 4`, `degree 5, coupled`, …
    /// (the command line and the motion file have their own spellings).
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Method::FixedBeta(_) => "fixed β",
            Method::Degree4 => "degree 4",
            Method::Degree5(_) => "degree 5",
            Method::Degree6(_) => "degree 6",
            Method::Natural => "natural",
            Method::Speeds(_) => "speeds",
        })?;
        if self.coupling() == Coupling::Coupled {
            f.write_str(", coupled")?;
        }
        Ok(())
    }
}

/// The coordinate frame each segment's translational part is fitted in
/// ([maths §5](crate::maths#local-frames)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Frame {
    /// Each segment in its own frame, with the origin at its middle centre, mapped back
    /// exactly ($w \mapsto w + T r$, degree ≤ 6): the fit does not depend on where the
    /// world's origin is or how its axes point, and coordinates far from the origin lose
    /// no precision.
    #[default]
    Local,
    /// In the coordinates as given (the source's formulation, which its worked example's
    /// values are defined in). Methods (a)–(c) then depend on the origin: the degree-5
    /// family $w/r$ is not closed under translation.
    Given,
}

impl std::fmt::Display for Frame {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Frame::Local => "local",
            Frame::Given => "given",
        })
    }
}

/// The default relative tolerance of the energy integrals.
pub const QUADRATURE_TOLERANCE: f64 = 1e-12;

/// How a motion's segments lie over its positions, and so who chooses the parametrisation
/// ([maths §12](crate::maths#key-spline)).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
pub enum Layout {
    /// [`Layout::Triples`] for the source's case — a rotational velocity given at every
    /// position and an odd number of positions, or with times any number from four (an
    /// even one gets an auxiliary middle pose in its last interval, the facade's maths
    /// (K7)) — and for the methods defined on triples
    /// ([`Method::FixedBeta`], [`Method::Degree4`], [`Method::Degree5`],
    /// [`Method::Degree6`], [`Method::Speeds`]); [`Layout::Keys`] for everything else:
    /// pose-only, partial, noisy and recorded data, any number of positions. In the source's
    /// case a velocity pointing back against the keys is refused first (as the key layout
    /// refuses it), and where the triple layout has no admissible cubic for the given
    /// velocities (a segment across a sign change of the rotation's torsion), the key layout,
    /// which meets them all, takes the data instead.
    #[default]
    Auto,
    /// The source's layout: segment $k$ interpolates positions $2k, 2k+1, 2k+2$ at
    /// $t = 0, t_2, 1$, with $t_2$ chosen by the construction (the closed form (3)–(5) where
    /// the data determine it) and β by the [`Method`]. Needs $2N + 1$ positions. Order ≈ 6
    /// with exact derivative data.
    Triples,
    /// One segment per interval between consecutive positions, on knots from the key times
    /// (or from the step sizes without times): the rotation is the $C^2$ cubic quaternion
    /// spline through the keys and the centre $c = w/r$ follows the $C^2$ cubic spline through
    /// the centres ([maths §12](crate::maths#key-spline)). Linear in the data, so continuous
    /// in it; any number of positions from two.
    Keys,
}

impl std::fmt::Display for Layout {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Layout::Auto => "auto",
            Layout::Triples => "triples",
            Layout::Keys => "keys",
        })
    }
}

/// The options of a fit ([`fit`](crate::fit)), built from [`FitOptions::DEFAULT`] with the
/// `with_*` methods:
///
/// ```
/// use rational_motion_translation::{Coupling, FitOptions, Method};
/// let options = FitOptions::DEFAULT
///     .with_method(Method::Degree6(Coupling::Coupled))
///     .with_delta(0.25);
/// assert_eq!(options.delta, 0.25);
/// assert_eq!(FitOptions::default(), FitOptions::DEFAULT);
/// ```
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct FitOptions {
    /// How the tangent lengths are chosen.
    ///
    /// Default value: [`Method::Natural`] (every body point G¹, the most accurate; chosen by
    /// measurement, see the README's order table).
    pub method: Method,
    /// The weight δ ∈ [0, 1] of the stretch energy in $E = \delta E_1 + (1-\delta)E_2$
    /// ([(8)](crate::maths#eq-8)): δ near 1 favours short, taut paths, near 0 gently
    /// bending ones.
    ///
    /// Default value: 0.5.
    pub delta: f64,
    /// [`Mode::Strict`] refuses inadmissible rotation data ([(6)](crate::maths#eq-6)) and
    /// any β ≤ 0 (a reversed tangent); [`Mode::Lenient`] reports them.
    ///
    /// Default value: [`Mode::Lenient`].
    pub mode: Mode,
    /// Relative tolerance of the energy integrals.
    ///
    /// Default value: [`QUADRATURE_TOLERANCE`] = 1e-12.
    pub tolerance: f64,
    /// The frame each segment is fitted in.
    ///
    /// Default value: [`Frame::Local`].
    pub frame: Frame,
    /// How the segments lie over the positions.
    ///
    /// Default value: [`Layout::Auto`] (the key layout unless the data are the source's
    /// case or the method is defined on triples).
    pub layout: Layout,
    /// The body size $\rho$ (a length) that makes rotation angles commensurable with the
    /// centre's steps in the key layout's knots without times
    /// ([maths (K1)](crate::maths#eq-k1)): a step's size is $\sqrt{|\Delta C|^2 +
    /// \rho^2\theta^2}$. Unused with times.
    ///
    /// Default value: `None`, the root-mean-square distance of the centres from their
    /// centroid (1 where the centre never moves).
    pub body_size: Option<f64>,
}

impl FitOptions {
    /// The defaults (see each field).
    pub const DEFAULT: Self = Self {
        method: Method::Natural,
        delta: 0.5,
        mode: Mode::Lenient,
        tolerance: QUADRATURE_TOLERANCE,
        frame: Frame::Local,
        layout: Layout::Auto,
        body_size: None,
    };

    /// With another layout.
    #[must_use]
    pub fn with_layout(mut self, layout: Layout) -> Self {
        self.layout = layout;
        self
    }

    /// With a body size for the key layout's knots without times.
    #[must_use]
    pub fn with_body_size(mut self, body_size: f64) -> Self {
        self.body_size = Some(body_size);
        self
    }

    /// With another method.
    #[must_use]
    pub fn with_method(mut self, method: Method) -> Self {
        self.method = method;
        self
    }

    /// With another frame.
    #[must_use]
    pub fn with_frame(mut self, frame: Frame) -> Self {
        self.frame = frame;
        self
    }

    /// With another energy weight δ.
    #[must_use]
    pub fn with_delta(mut self, delta: f64) -> Self {
        self.delta = delta;
        self
    }

    /// With another mode.
    #[must_use]
    pub fn with_mode(mut self, mode: Mode) -> Self {
        self.mode = mode;
        self
    }

    /// With another quadrature tolerance.
    #[must_use]
    pub fn with_tolerance(mut self, tolerance: f64) -> Self {
        self.tolerance = tolerance;
        self
    }

    /// The validated energy weight and tolerance.
    ///
    /// # Errors
    /// [`OptionsError`] for δ outside [0, 1] or a tolerance that is not a positive number.
    pub fn settings(&self) -> Result<Settings, OptionsError> {
        Settings::new(self.delta, self.tolerance)
    }
}

impl Default for FitOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A validated energy weight δ ∈ [0, 1] and quadrature tolerance > 0: what one segment's
/// solve needs besides its method. Checked once, here.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settings {
    delta: f64,
    tolerance: f64,
}

impl Settings {
    /// The settings, if usable.
    ///
    /// # Errors
    /// [`OptionsError::Delta`] for δ outside [0, 1] (or NaN), [`OptionsError::Tolerance`]
    /// for a tolerance that is not a positive finite number.
    pub fn new(delta: f64, tolerance: f64) -> Result<Self, OptionsError> {
        if !(0.0..=1.0).contains(&delta) {
            return Err(OptionsError::Delta { delta });
        }
        if !(tolerance > 0.0 && tolerance.is_finite()) {
            return Err(OptionsError::Tolerance { tolerance });
        }
        Ok(Self { delta, tolerance })
    }

    /// δ.
    pub fn delta(&self) -> f64 {
        self.delta
    }

    /// The relative quadrature tolerance.
    pub fn tolerance(&self) -> f64 {
        self.tolerance
    }
}

/// How one segment's translational part is chosen ([`solve_segment`](crate::solve_segment)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentMethod {
    /// (a) with the segment's three β.
    FixedBeta([f64; 3]),
    /// (b), [(9)](crate::maths#eq-9).
    Degree4,
    /// (c), [(10)](crate::maths#eq-10).
    Degree5,
    /// (d), [(11)](crate::maths#eq-11).
    Degree6,
    /// The degree-6 family of (d) at given β and $e = w''(t_2)$ (no minimisation): to
    /// evaluate or adjust a member of the family by hand.
    Sextic {
        /// $\beta_1, \beta_2, \beta_3$.
        beta: [f64; 3],
        /// $e = w''(t_2)$.
        e: [f64; 3],
    },
}
