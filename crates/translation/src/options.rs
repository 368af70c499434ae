//! Methods, coupling modes and options.

/// How the tangent lengths β (and, for degree 6, $e = w''(t_2)$) are chosen (SPEC §5).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Method {
    /// (a) Given β (default 1 at every position), $w$ of degree 5. Cheapest; the shape
    /// depends on how well the β suit the data.
    #[cfg_attr(feature = "serde", serde(rename = "fixed"))]
    Fixed,
    /// (b) $w$ of degree 4: the 18 conditions fix β by the 3×3 system (9). No energy is
    /// minimised and β may come out ≤ 0 (reported; refused in strict mode).
    #[cfg_attr(feature = "serde", serde(rename = "deg4"))]
    Degree4,
    /// (c) $w$ of degree 5 with β minimising $E$, system (10).
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "deg5"))]
    Degree5,
    /// (d) $w$ of degree 6 with β and $e = w''(t_2)$ minimising $E$, system (11). Its
    /// family contains degree 5, so its energy is never higher; it is also invariant
    /// under translation of the data (degree 5 is not: $r$ has degree 6).
    #[cfg_attr(feature = "serde", serde(rename = "deg6"))]
    Degree6,
}

impl std::fmt::Display for Method {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(match self {
            Method::Fixed => "Fixed (a)",
            Method::Degree4 => "Degree4 (b)",
            Method::Degree5 => "Degree5 (c)",
            Method::Degree6 => "Degree6 (d)",
        })
    }
}

/// Whether the segments choose their tangent lengths independently.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub enum Coupling {
    /// Each segment minimises its own energy (the source's method). The centre path is
    /// G¹, but at a junction the two segments generally pick different β, so the paths of
    /// other body points kink there.
    #[default]
    #[cfg_attr(feature = "serde", serde(rename = "local"))]
    Local,
    /// One β per position, shared by the two segments that meet there, minimising the
    /// total energy $\sum_k E^k$ (SPEC §5, "Beyond the source"): every point of the body
    /// moves G¹. Costs a little energy against the local optimum.
    #[cfg_attr(feature = "serde", serde(rename = "coupled"))]
    Coupled,
}

/// The default relative tolerance of the energy integrals.
pub const QUADRATURE_TOLERANCE: f64 = 1e-12;

/// Options of [`fit`](crate::fit).
#[derive(Debug, Clone, PartialEq)]
#[cfg_attr(feature = "serde", derive(serde::Serialize, serde::Deserialize))]
pub struct TranslationOptions {
    /// The method.
    pub method: Method,
    /// Local or coupled tangent lengths (coupling needs [`Method::Degree5`] or
    /// [`Method::Degree6`]; for [`Method::Fixed`] the β are shared anyway).
    pub coupling: Coupling,
    /// The weight δ ∈ [0, 1] of the stretch energy in $E = \delta E_1 + (1-\delta)E_2$.
    pub delta: f64,
    /// For [`Method::Fixed`]: one β > 0 per position (`None`: all 1). Ignored otherwise.
    pub beta: Option<Vec<f64>>,
    /// Refuse a β ≤ 0 (a reversed tangent: not G¹) instead of reporting it. Degree 4
    /// forces β; the energy minimisers of degrees 5 and 6 are unconstrained and can give
    /// β ≤ 0 on wild data.
    pub strict: bool,
    /// Relative tolerance of the energy integrals (default [`QUADRATURE_TOLERANCE`]).
    pub tolerance: f64,
}

impl Default for TranslationOptions {
    fn default() -> Self {
        Self {
            method: Method::Degree5,
            coupling: Coupling::Local,
            delta: 0.5,
            beta: None,
            strict: false,
            tolerance: QUADRATURE_TOLERANCE,
        }
    }
}

/// How one segment's translational part is chosen ([`solve_segment`](crate::solve_segment)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum SegmentMethod {
    /// (a) with the segment's three β.
    Fixed([f64; 3]),
    /// (b).
    Degree4,
    /// (c).
    Degree5,
    /// (d).
    Degree6,
    /// The degree-6 family of (d) at given β and $e = w''(t_2)$ (no minimisation): to
    /// evaluate or adjust a member of the family by hand.
    Sextic {
        /// $\beta_1, \beta_2, \beta_3$ (positive).
        beta: [f64; 3],
        /// $e = w''(t_2)$.
        e: [f64; 3],
    },
}
