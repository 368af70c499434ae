//! `ratmotion demo`: the source's worked example, every method at one energy weight.

use rational_motion::example as spec;
use rational_motion::{
    Coupling, Error, FitOptions, Frame, HermiteData, Method, Position, SegmentDiagnostics, fit,
};
use serde::Serialize;

/// The worked example's positions at the parameters `s`, with velocity quaternions
/// $U = \tilde q'(s)$ and tangents $\tilde c'(s)$.
pub fn positions(s: &[f64]) -> Vec<Position> {
    s.iter()
        .map(|s| {
            let (q, u) = spec::rotation(*s);
            let (c, dc) = spec::center(*s);
            Position::from_quaternion(c, q)
                .with_velocity_quaternion(u)
                .with_tangent(dc)
        })
        .collect()
}

/// The spherical part of the demo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoSpherical {
    /// $t_2$.
    pub t2: f64,
    /// $\lambda_2$.
    pub lambda2: f64,
    /// $\varphi_1, \varphi_2, \varphi_3$.
    pub phi: [f64; 3],
    /// $\mu_1, \mu_2, \mu_3$.
    pub mu: [f64; 3],
    /// Whether the admissibility conditions (6) hold.
    pub admissible: bool,
}

/// One method's result in the demo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoMethod {
    /// The tangent lengths β.
    pub beta: [f64; 3],
    /// $e = w''(t_2)$ (degree 6 only).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub e: Option<[f64; 3]>,
    /// The energy $E$ at the demo's δ.
    pub energy: f64,
}

/// The source's "original curve" row: the energy (8) of the example's centre curve
/// $\tilde c$ on the segment, parametrised so that it passes the three positions at the
/// fitted motion's parameters $0, t_2, 1$: $s = \sigma(t) = a t + b t^2$ with
/// $\sigma(0) = 0$, $\sigma(t_2) = 1$, $\sigma(1) = 2$
/// ([maths §10](rational_motion::maths#original-curve)).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoOriginal {
    /// $a$ and $b$ of $\sigma(t) = a t + b t^2$.
    pub parametrisation: [f64; 2],
    /// $E_1 = \int_0^1 \lvert c'\rvert^2$.
    pub e1: f64,
    /// $E_2 = \int_0^1 \lvert c''\rvert^2$.
    pub e2: f64,
    /// $E = \delta E_1 + (1 - \delta) E_2$ at the demo's δ.
    pub energy: f64,
}

/// The energy of the original curve at weight `delta` for the middle parameter `t2`
/// (adaptive Gauss–Kronrod to 1e-13 relative).
pub fn original_curve(delta: f64, t2: f64) -> DemoOriginal {
    use rational_motion::poly::{Tolerance, integrate_adaptive};
    // σ(t2) = 1, σ(1) = 2: a t2 + b t2² = 1, a + b = 2
    let b = (1.0 - 2.0 * t2) / (t2 * t2 - t2);
    let a = 2.0 - b;
    let integrals = integrate_adaptive(
        0.0,
        1.0,
        &Tolerance::relative(1e-13),
        |t, out: &mut [f64; 2]| {
            let s = a * t + b * t * t;
            let (ds, dds) = (a + 2.0 * b * t, 2.0 * b);
            let (_, d1) = spec::center(s);
            let d2 = spec::center_second(s);
            out[0] = (d1 * ds).norm_squared();
            out[1] = (d2 * ds * ds + d1 * dds).norm_squared();
        },
    );
    // the integrands are smooth on [0, 1]: the rule converges; NaN would show a bug
    let [e1, e2] = integrals.map_or([f64::NAN; 2], |r| r.value);
    DemoOriginal {
        parametrisation: [a, b],
        e1,
        e2,
        energy: rational_motion::Energy::weighted(delta, e1, e2),
    }
}

/// The four methods of the demo.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoMethods {
    /// (a), β = (1, 1, 1).
    pub fixed: DemoMethod,
    /// (b), β from (9).
    pub deg4: DemoMethod,
    /// (c), β minimising the energy, (10).
    pub deg5: DemoMethod,
    /// (d), β and e minimising the energy, (11).
    pub deg6: DemoMethod,
}

/// The worked example at one δ: the spherical unknowns and each method's β and energy.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct DemoReport {
    /// The energy weight.
    pub delta: f64,
    /// The spherical part.
    pub spherical: DemoSpherical,
    /// The methods.
    pub methods: DemoMethods,
    /// The source's yardstick: the energy of the original centre curve.
    pub original: DemoOriginal,
}

/// Fits the single-segment worked example ($s = 0, 1, 2$) with every method at weight
/// `delta`.
///
/// # Errors
/// [`Error::TranslationalPart`] for δ outside [0, 1]; nothing else fails on this data.
pub fn demo(delta: f64) -> Result<DemoReport, Error> {
    let data = HermiteData::new(&positions(&[0.0, 1.0, 2.0]))?;
    // one segment: the three positions
    let run = |method| fit_as_source(&data, method, delta).map(|m| m.diagnostics()[0]);
    let fixed = run(Method::FixedBeta(None))?;
    let deg4 = run(Method::Degree4)?;
    let deg5 = run(Method::Degree5(Coupling::Local))?;
    let deg6 = run(Method::Degree6(Coupling::Local))?;
    let result = |d: SegmentDiagnostics| DemoMethod {
        beta: d.beta,
        e: d.e.map(Into::into),
        energy: d.energy.total,
    };
    Ok(DemoReport {
        delta,
        spherical: DemoSpherical {
            t2: deg5.t2,
            lambda2: deg5.lambda2,
            phi: deg5.phi,
            mu: deg5.mu,
            admissible: deg5.admissible,
        },
        methods: DemoMethods {
            fixed: result(fixed),
            deg4: result(deg4),
            deg5: result(deg5),
            deg6: result(deg6),
        },
        original: original_curve(delta, deg5.t2),
    })
}

/// The worked example fitted by `method` at weight `delta` as the source does: in the frame
/// of its data, where its values are defined.
fn fit_as_source(
    data: &HermiteData,
    method: Method,
    delta: f64,
) -> Result<rational_motion::RationalMotion, Error> {
    fit(
        data,
        &FitOptions::DEFAULT
            .with_method(method)
            .with_delta(delta)
            .with_frame(Frame::Given),
    )
}

/// `ratmotion demo --svg`: the source's figures, one pair of panels per method (a)–(d) at
/// weight `delta`: the cuboid at the three positions and between them (left), and the
/// original centre curve (bold) with the fitted motion's centre path (thin) (right).
pub(crate) fn figure(delta: f64) -> Result<String, crate::error::CliError> {
    use crate::plot::{box_lines, data_parameters, path_of};
    use crate::svg::{Dot, Entry, Line, Panel, Svg, View};
    use rational_motion::nalgebra::{Point3, Vector3};
    let data = HermiteData::new(&positions(&[0.0, 1.0, 2.0]))?;
    let original: Vec<Vector3<f64>> = (0..=200)
        .map(|i| spec::center(2.0 * f64::from(i) / 200.0).0)
        .collect();
    let methods = [
        ("(a) degree 5, β = (1, 1, 1)", Method::FixedBeta(None)),
        ("(b) degree 4, β from (9)", Method::Degree4),
        (
            "(c) degree 5, minimal energy (10)",
            Method::Degree5(Coupling::Local),
        ),
        (
            "(d) degree 6, minimal energy (11)",
            Method::Degree6(Coupling::Local),
        ),
    ];
    let (w, h) = (1000.0, 420.0);
    let mut svg = Svg::new(w, 4.0 * h + 70.0);
    svg.text(
        w / 2.0,
        24.0,
        17.0,
        "middle",
        &format!("The source's worked example (s = 0, 1, 2), δ = {delta}: the four methods"),
    );
    let view = View::DEFAULT;
    let size = [0.9, 0.54, 0.32];
    for (row, (name, method)) in methods.into_iter().enumerate() {
        let m = fit_as_source(&data, method, delta)?;
        let fitted = path_of(&m, &Point3::origin())?;
        let data_u = data_parameters(&m);
        let between: Vec<f64> = (1..=5).map(|j| f64::from(j) / 6.0).collect();
        let mut lines = box_lines(&m, &between, size, "#969696", 0.8, 0.8)?;
        lines.extend(box_lines(&m, &data_u, size, "#143caa", 1.6, 1.0)?);
        lines.push(Line {
            points: fitted.clone(),
            colour: "#c81e1e",
            width: 1.2,
            opacity: 1.0,
        });
        let dots: Vec<Dot> = data_u
            .iter()
            .map(|u| {
                Ok(Dot {
                    at: m.pose(*u)?.translation.vector,
                    colour: "#143caa",
                    radius: 3.0,
                })
            })
            .collect::<Result<_, crate::error::CliError>>()?;
        let top = 40.0 + row as f64 * h;
        svg.panel(
            [0.0, top, w / 2.0, h],
            &Panel {
                title: format!("{name}: the cuboid"),
                lines,
                dots,
            },
            &view,
        );
        let energy = m.diagnostics()[0].energy.total;
        svg.panel(
            [w / 2.0, top, w / 2.0, h],
            &Panel {
                title: format!("{name}: centre paths, E = {energy:.2}"),
                lines: vec![
                    Line {
                        points: original.clone(),
                        colour: "#222222",
                        width: 3.2,
                        opacity: 1.0,
                    },
                    Line {
                        points: fitted,
                        colour: "#c81e1e",
                        width: 1.2,
                        opacity: 1.0,
                    },
                ],
                dots: vec![],
            },
            &view,
        );
    }
    svg.legend(
        20.0,
        4.0 * h + 58.0,
        &[
            Entry {
                colour: "#222222",
                width: 3.2,
                text: "original centre curve (bold)".into(),
            },
            Entry {
                colour: "#c81e1e",
                width: 1.2,
                text: "centre of the G¹ Hermite motion (thin)".into(),
            },
            Entry {
                colour: "#143caa",
                width: 1.6,
                text: "cuboid at the data".into(),
            },
            Entry {
                colour: "#969696",
                width: 0.8,
                text: "cuboid in between".into(),
            },
        ],
    );
    Ok(svg.finish())
}
