//! One segment's translational part: methods (a)–(d) of SPEC §5.

use crate::dense::{solve_general, solve_spd};
use crate::energy::{check_delta, energy_of};
use crate::gram::{Gram, gram};
use crate::{Energy, Input, SegmentMethod, System, TranslationError};
use nalgebra::Vector3;
use rational_motion_poly::{HermiteBasis5, HermiteBasis6, Poly, Poly3, PolyError};
use rational_motion_spherical::SphericalSegment;

/// What one segment's translational part depends on: the spherical part's $t_2$,
/// $\varphi_i$ and $r = |q|^2$, and the three centres and unit tangents.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct SegmentInput {
    /// The middle parameter $t_2 \in (0, 1)$.
    pub t2: f64,
    /// The speed factors $\varphi_1, \varphi_2, \varphi_3$.
    pub phi: [f64; 3],
    /// The denominator $r = |q|^2$ (degree 6).
    pub r: Poly<7>,
    /// The centres $C_1, C_2, C_3$.
    pub centers: [Vector3<f64>; 3],
    /// The unit tangents $d_1, d_2, d_3$.
    pub tangents: [Vector3<f64>; 3],
}

impl SegmentInput {
    /// The input of a segment from its spherical part and its three centres and tangents
    /// (any positive length: they are normalised). `first_position` (the segment's first
    /// position, `2k`) names positions in errors.
    ///
    /// # Errors
    /// [`TranslationError::NonFinite`] and [`TranslationError::ZeroTangent`].
    pub fn new(
        spherical: &SphericalSegment,
        centers: [Vector3<f64>; 3],
        tangents: [Vector3<f64>; 3],
        first_position: usize,
    ) -> Result<Self, TranslationError> {
        let mut unit = [Vector3::zeros(); 3];
        for i in 0..3 {
            let position = first_position + i;
            unit[i] = checked_tangent(&tangents[i], position)?;
            if !centers[i].iter().all(|c| c.is_finite()) {
                return Err(TranslationError::NonFinite {
                    position,
                    input: Input::Center,
                });
            }
        }
        Ok(Self {
            t2: spherical.t2,
            phi: spherical.phi,
            r: spherical.r(),
            centers,
            tangents: unit,
        })
    }

    /// $r(t_i)$ and $r'(t_i)$ at the three nodes.
    fn r_at_nodes(&self) -> ([f64; 3], [f64; 3]) {
        let mut r0 = [0.0; 3];
        let mut r1 = [0.0; 3];
        for (i, t) in [0.0, self.t2, 1.0].into_iter().enumerate() {
            let [v, d, _] = self.r.eval_with_derivatives(t);
            r0[i] = v;
            r1[i] = d;
        }
        (r0, r1)
    }
}

/// Normalises a tangent, refusing zero and non-finite ones.
pub(crate) fn checked_tangent(
    d: &Vector3<f64>,
    position: usize,
) -> Result<Vector3<f64>, TranslationError> {
    if !d.iter().all(|c| c.is_finite()) {
        return Err(TranslationError::NonFinite {
            position,
            input: Input::Tangent,
        });
    }
    let n = d.norm();
    if !(n > 0.0 && n.is_finite()) {
        return Err(TranslationError::ZeroTangent { position });
    }
    Ok(d / n)
}

/// One segment's translational part: the numerator $w$ of $c = w/r$ and the chosen
/// tangent lengths.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct TranslationalSegment {
    /// The numerator $w$ (degree ≤ 6; degree 5 for methods (a) and (c), 4 for (b)).
    pub w: Poly3<7>,
    /// $\beta_1, \beta_2, \beta_3$: $c'(t_i) = \varphi_i \beta_i d_i$.
    pub beta: [f64; 3],
    /// $e = w''(t_2)$ of method (d).
    pub e: Option<Vector3<f64>>,
    /// The energy (8) of $c$ at the fit's δ.
    pub energy: Energy,
    /// The error estimate of the integrals $\int F$ (0 for methods that need none).
    pub quadrature_error: f64,
    /// The equilibrated reciprocal condition estimate of the segment's linear system (1
    /// for method (a)).
    pub rcond: f64,
}

/// The basis functions of the degree-5 family, $w = A_6 v$ (SPEC (10)):
/// $v_i = r(t_i)h_{i,5} + r'(t_i)h_{i+3,5}$, $v_{i+3} = \varphi_i r(t_i) h_{i+3,5}$.
pub(crate) fn basis5(input: &SegmentInput) -> Result<Basis<6>, PolyError> {
    let h = HermiteBasis5::new(input.t2)?;
    let (r0, r1) = input.r_at_nodes();
    let mut v = [Poly::<7>::zero(); 6];
    for i in 0..3 {
        v[i] = (h.h[i] * r0[i] + h.h[i + 3] * r1[i]).widen();
        v[i + 3] = (h.h[i + 3] * (input.phi[i] * r0[i])).widen();
    }
    Ok(Basis {
        v,
        hermite: h.h.map(|p| p.widen()),
    })
}

/// The functions $w$ is combined from, and the Hermite basis (values and slopes at the
/// three nodes) used to refine the interpolation conditions.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Basis<const K: usize> {
    pub(crate) v: [Poly<7>; K],
    pub(crate) hermite: [Poly<7>; 6],
}

/// The basis functions of the degree-6 family (SPEC (11)): as [`basis5`] with the sextic
/// basis, and $u_7 = h_{7,6}$.
pub(crate) fn basis6(input: &SegmentInput) -> Result<Basis<7>, PolyError> {
    let h = HermiteBasis6::new(input.t2)?;
    let (r0, r1) = input.r_at_nodes();
    let mut u = [Poly::<7>::zero(); 7];
    for i in 0..3 {
        u[i] = h.h[i] * r0[i] + h.h[i + 3] * r1[i];
        u[i + 3] = h.h[i + 3] * (input.phi[i] * r0[i]);
    }
    u[6] = h.h[6];
    Ok(Basis {
        v: u,
        hermite: [h.h[0], h.h[1], h.h[2], h.h[3], h.h[4], h.h[5]],
    })
}

/// $w = \sum_i C_i v_i + \sum_i \beta_i d_i v_{i+3}\ (+\ e\,u_7)$, followed by one step
/// of iterative refinement of the interpolation conditions (2):
/// $w \mathrel{+}= \sum_i \rho_i h_i + \sigma_i h_{i+3}$ with the residuals
/// $\rho_i = r(t_i)C_i - w(t_i)$ and $\sigma_i = \varphi_i r(t_i)\beta_i d_i + r'(t_i)C_i - w'(t_i)$.
/// The correction lies in the same family (the sextic $h_{k,6}$ have $h''(t_2) = 0$, so
/// $e$ is kept) and is at rounding level; it removes the cancellation error of the
/// assembly, which for the sextic basis reaches $10^{-10}$ of the tangent.
pub(crate) fn assemble_w<const K: usize>(
    input: &SegmentInput,
    basis: &Basis<K>,
    beta: &[f64; 3],
    e: Option<&Vector3<f64>>,
) -> Poly3<7> {
    // the coefficient vector of each basis function: C_i, β_i d_i, and e
    let mut columns = [Vector3::zeros(); K];
    for i in 0..3 {
        columns[i] = input.centers[i];
        columns[i + 3] = input.tangents[i] * beta[i];
    }
    if let (Some(e), Some(c)) = (e, columns.get_mut(6)) {
        *c = *e;
    }
    let mut w = Poly3::<7>::zero();
    for (v, col) in basis.v.iter().zip(&columns) {
        for k in 0..7 {
            w.coeffs[k] += col * v.coeffs[k];
        }
    }
    let (r0, r1) = input.r_at_nodes();
    let mut rho = [Vector3::zeros(); 3];
    let mut sigma = [Vector3::zeros(); 3];
    for (i, t) in [0.0, input.t2, 1.0].into_iter().enumerate() {
        let [w0, w1, _] = w.eval_with_derivatives(t);
        rho[i] = input.centers[i] * r0[i] - w0;
        sigma[i] =
            input.tangents[i] * (input.phi[i] * r0[i] * beta[i]) + input.centers[i] * r1[i] - w1;
    }
    for i in 0..3 {
        for k in 0..7 {
            w.coeffs[k] +=
                rho[i] * basis.hermite[i].coeffs[k] + sigma[i] * basis.hermite[i + 3].coeffs[k];
        }
    }
    w
}

/// The local energy model of a segment: the system whose solution minimises its energy
/// (SPEC (10): $D\beta = g$; (11): the bordered system in $(\beta, e)$).
#[derive(Debug, Clone, Copy)]
pub(crate) struct LocalSystem<const S: usize> {
    /// Columns of the symmetric matrix.
    pub(crate) matrix: [[f64; S]; S],
    pub(crate) rhs: [f64; S],
}

/// $D_{ij} = d_i^\top d_j \int F_{i+3,j+3}$, $g_k = -d_k^\top \sum_i (\int F_{i,k+3}) C_i$.
fn system5<const K: usize>(input: &SegmentInput, g: &Gram<K>) -> ([[f64; 3]; 3], [f64; 3]) {
    let d = &input.tangents;
    let c = &input.centers;
    let mut dm = [[0.0; 3]; 3];
    let mut rhs = [0.0; 3];
    for i in 0..3 {
        for j in 0..3 {
            dm[j][i] = d[i].dot(&d[j]) * g.f[i + 3][j + 3];
        }
        rhs[i] = -(0..3).map(|k| d[i].dot(&c[k]) * g.f[k][i + 3]).sum::<f64>();
    }
    (dm, rhs)
}

pub(crate) fn local_system5(input: &SegmentInput, g: &Gram<6>) -> LocalSystem<3> {
    let (matrix, rhs) = system5(input, g);
    LocalSystem { matrix, rhs }
}

/// SPEC (11): $\begin{pmatrix} D & H^\top \\ H & (\int F_{77}) I_3 \end{pmatrix}
/// \binom{\beta}{e} = \binom{g}{-\sum_i (\int F_{i,7}) C_i}$ with
/// $H = (d_1 \int F_{47}, d_2 \int F_{57}, d_3 \int F_{67})$.
pub(crate) fn local_system6(input: &SegmentInput, g: &Gram<7>) -> LocalSystem<6> {
    let (dm, g5) = system5(input, g);
    let mut matrix = [[0.0; 6]; 6];
    let mut rhs = [0.0; 6];
    for i in 0..3 {
        for j in 0..3 {
            matrix[j][i] = dm[j][i];
        }
        rhs[i] = g5[i];
        // H column i = d_i ∫F_{i+3,7}: rows 3..6 of column i, and its transpose
        for m in 0..3 {
            let h = input.tangents[i][m] * g.f[i + 3][6];
            matrix[i][3 + m] = h;
            matrix[3 + m][i] = h;
        }
    }
    for m in 0..3 {
        matrix[3 + m][3 + m] = g.f[6][6];
        rhs[3 + m] = -(0..3).map(|i| g.f[i][6] * input.centers[i][m]).sum::<f64>();
    }
    LocalSystem { matrix, rhs }
}

/// SPEC (9): the β that make $w$ quartic.
fn degree4_beta(input: &SegmentInput, segment: usize) -> Result<([f64; 3], f64), TranslationError> {
    let t = input.t2;
    let s = 1.0 - t;
    let (r0, r1) = input.r_at_nodes();
    let [d1, d2, d3] = input.tangents;
    let [c1, c2, c3] = input.centers;
    let cols = [
        d1 * (input.phi[0] * r0[0] * t * s * s * s),
        d2 * (input.phi[1] * r0[1] * t * s),
        d3 * (input.phi[2] * r0[2] * t * t * t * s),
    ];
    let rhs = -(c1 * (2.0 * r0[0] * (1.0 + t) * s * s * s + r1[0] * t * s * s * s)
        + c2 * (2.0 * r0[1] * (2.0 * t - 1.0) + r1[1] * t * s)
        + c3 * (2.0 * r0[2] * t * t * t * (t - 2.0) + r1[2] * t * t * t * s));
    let a = cols.map(|c| [c[0], c[1], c[2]]);
    solve_general(&a, &[rhs[0], rhs[1], rhs[2]]).map_err(|rcond| TranslationError::Singular {
        segment,
        system: System::Degree4,
        rcond,
    })
}

fn node_error(e: PolyError, segment: usize, t2: f64) -> TranslationError {
    match e {
        PolyError::NodeOutOfRange { tau } => TranslationError::MiddleParameter { segment, t2: tau },
        _ => TranslationError::MiddleParameter { segment, t2 },
    }
}

/// Solves one segment's translational part by `method` for the energy weight `delta`,
/// integrating to relative tolerance `tolerance`. `segment` names the segment in errors.
///
/// Allocation free: bases, integrals and systems live on the stack.
///
/// # Errors
/// [`TranslationError::Delta`], [`TranslationError::Singular`] (naming the system),
/// [`TranslationError::NonPositiveFixedBeta`] for method (a) with a β ≤ 0, and
/// quadrature failures.
pub fn solve_segment(
    input: &SegmentInput,
    method: SegmentMethod,
    delta: f64,
    tolerance: f64,
    segment: usize,
) -> Result<TranslationalSegment, TranslationError> {
    check_delta(delta)?;
    if !(tolerance > 0.0 && tolerance.is_finite()) {
        return Err(TranslationError::Tolerance { tolerance });
    }
    if !(input.t2 > 0.0 && input.t2 < 1.0) {
        return Err(TranslationError::MiddleParameter {
            segment,
            t2: input.t2,
        });
    }
    let t2 = input.t2;
    let check_beta = |beta: &[f64; 3]| {
        for (i, b) in beta.iter().enumerate() {
            if !(*b > 0.0 && b.is_finite()) {
                return Err(TranslationError::NonPositiveFixedBeta {
                    position: 2 * segment + i,
                    beta: *b,
                });
            }
        }
        Ok(())
    };
    match method {
        SegmentMethod::Fixed(beta) => {
            check_beta(&beta)?;
            let v = basis5(input).map_err(|e| node_error(e, segment, t2))?;
            finish(input, &v, beta, None, 0.0, 1.0, delta, tolerance, segment)
        }
        SegmentMethod::Sextic { beta, e } => {
            check_beta(&beta)?;
            if !e.iter().all(|x| x.is_finite()) {
                return Err(TranslationError::NonFinite {
                    position: 2 * segment + 1,
                    input: Input::SecondDerivative,
                });
            }
            let u = basis6(input).map_err(|err| node_error(err, segment, t2))?;
            finish(
                input,
                &u,
                beta,
                Some(Vector3::from(e)),
                0.0,
                1.0,
                delta,
                tolerance,
                segment,
            )
        }
        SegmentMethod::Degree4 => {
            let (beta, rcond) = degree4_beta(input, segment)?;
            let v = basis5(input).map_err(|e| node_error(e, segment, t2))?;
            finish(input, &v, beta, None, 0.0, rcond, delta, tolerance, segment)
        }
        SegmentMethod::Degree5 => DEGREE5
            .model(input, delta, tolerance, segment)?
            .finish(input, delta, tolerance, segment),
        SegmentMethod::Degree6 => DEGREE6
            .model(input, delta, tolerance, segment)?
            .finish(input, delta, tolerance, segment),
    }
}

/// An energy-minimising family of SPEC §5: the basis of $w$ (`K` functions), the number
/// `M` of integrals its system needs, and the size `S` of that system.
pub(crate) struct Family<const K: usize, const M: usize, const S: usize> {
    basis: fn(&SegmentInput) -> Result<Basis<K>, PolyError>,
    system: fn(&SegmentInput, &Gram<K>) -> LocalSystem<S>,
    name: System,
}

/// Method (c): $w$ quintic, unknowns β.
pub(crate) const DEGREE5: Family<6, 15, 3> = Family {
    basis: basis5,
    system: local_system5,
    name: System::Degree5,
};

/// Method (d): $w$ sextic, unknowns β and $e$.
pub(crate) const DEGREE6: Family<7, 22, 6> = Family {
    basis: basis6,
    system: local_system6,
    name: System::Degree6,
};

/// One segment's energy model in a family: its basis, its local system and that system's
/// (local) solution.
pub(crate) struct Model<const K: usize, const S: usize> {
    pub(crate) basis: Basis<K>,
    pub(crate) system: LocalSystem<S>,
    pub(crate) solution: [f64; S],
    pub(crate) rcond: f64,
    pub(crate) quadrature_error: f64,
}

impl<const K: usize, const M: usize, const S: usize> Family<K, M, S> {
    /// Bases, integrals and the local system of one segment, solved.
    pub(crate) fn model(
        &self,
        input: &SegmentInput,
        delta: f64,
        tolerance: f64,
        segment: usize,
    ) -> Result<Model<K, S>, TranslationError> {
        let basis = (self.basis)(input).map_err(|e| node_error(e, segment, input.t2))?;
        let g = gram::<K, M>(&basis.v, &input.r, delta, tolerance, segment)?;
        let system = (self.system)(input, &g);
        let (solution, rcond) =
            solve_spd(&system.matrix, &system.rhs).map_err(|rcond| TranslationError::Singular {
                segment,
                system: self.name,
                rcond,
            })?;
        Ok(Model {
            basis,
            system,
            solution,
            rcond,
            quadrature_error: g.error,
        })
    }
}

impl<const K: usize, const S: usize> Model<K, S> {
    /// The segment built from unknowns `x` (β, then $e$ when `S = 6`).
    pub(crate) fn build(
        &self,
        input: &SegmentInput,
        x: &[f64; S],
        delta: f64,
        tolerance: f64,
        segment: usize,
    ) -> Result<TranslationalSegment, TranslationError> {
        let beta = [x[0], x[1], x[2]];
        let e = (S == 6).then(|| Vector3::new(x[3], x[4], x[5]));
        finish(
            input,
            &self.basis,
            beta,
            e,
            self.quadrature_error,
            self.rcond,
            delta,
            tolerance,
            segment,
        )
    }

    /// The segment at the local minimiser.
    fn finish(
        &self,
        input: &SegmentInput,
        delta: f64,
        tolerance: f64,
        segment: usize,
    ) -> Result<TranslationalSegment, TranslationError> {
        self.build(input, &self.solution, delta, tolerance, segment)
    }
}

/// Builds $w$ from the chosen unknowns and evaluates the energy.
#[allow(clippy::too_many_arguments)]
fn finish<const K: usize>(
    input: &SegmentInput,
    basis: &Basis<K>,
    beta: [f64; 3],
    e: Option<Vector3<f64>>,
    quadrature_error: f64,
    rcond: f64,
    delta: f64,
    tolerance: f64,
    segment: usize,
) -> Result<TranslationalSegment, TranslationError> {
    let w = assemble_w(input, basis, &beta, e.as_ref());
    let energy = energy_of(&w, &input.r, delta, tolerance, Some(segment))?;
    Ok(TranslationalSegment {
        w,
        beta,
        e,
        energy,
        quadrature_error,
        rcond,
    })
}
