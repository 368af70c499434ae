//! The subcommands.

use crate::check::{CLOSED_FORM, check_report};
use crate::demo::{DemoMethod, demo, positions};
use crate::error::{CliError, in_file};
use crate::output::{emit, read, write_atomic};
use crate::{Command, FrameArg, MethodArg};
use rational_motion::format::positions_from_json;
use rational_motion::nalgebra::Point3;
use rational_motion::{
    Coupling, FitOptions, Frame, HermiteData, Method, Mode, RationalMotion, fit,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::path::Path;

pub(crate) fn run(command: Command) -> Result<(), CliError> {
    match command {
        Command::Demo { delta, json, svg } => run_demo(delta, json, svg.as_deref()),
        Command::Fit {
            input,
            method,
            beta,
            delta,
            coupled,
            strict,
            frame,
            output,
        } => run_fit(&input, method, beta, delta, coupled, strict, frame, &output),
        Command::Sample {
            motion,
            per_segment,
            point,
            output,
        } => run_sample(&motion, per_segment as usize, point, output.as_deref()),
        Command::Check {
            motion,
            json,
            body_box,
        } => run_check(&motion, json, &body_box),
        Command::Export {
            motion,
            point,
            output,
        } => run_export(&motion, &point, output.as_deref()),
        Command::Plot {
            motion,
            output,
            boxes_per_segment,
        } => {
            let m = load(&motion)?;
            let name = motion.file_name().map_or_else(
                || motion.display().to_string(),
                |n| n.to_string_lossy().into_owned(),
            );
            let info = m.info();
            let title = format!(
                "{name}: {} segments, {}, {}, δ = {}",
                m.segment_count(),
                info.method.name(),
                info.method.coupling(),
                info.delta
            );
            let svg = crate::plot::render(&m, boxes_per_segment, &title)?;
            write_atomic(&output, svg.as_bytes())
        }
    }
}

/// The library's method for the command line's `--method`, `--beta` and `--coupled`.
fn method(m: MethodArg, beta: Option<Vec<f64>>, coupled: bool) -> Result<Method, CliError> {
    let coupling = if coupled {
        Coupling::Coupled
    } else {
        Coupling::Local
    };
    match (m, beta, coupled) {
        (MethodArg::Natural, None, false) => Ok(Method::Natural),
        (MethodArg::Natural, None, true) => Err(CliError::Usage(
            "--coupled does not apply to --method natural: its β are per position, so every body point moves G¹ already".into(),
        )),
        (MethodArg::Fixed, beta, false) => Ok(Method::FixedBeta(beta)),
        (MethodArg::Fixed, _, true) => Err(CliError::Usage(
            "--coupled does not apply to --method fixed: fixed β are per position, so every body point moves G¹ already".into(),
        )),
        (_, Some(_), _) => Err(CliError::Usage(
            "--beta sets the tangent lengths of --method fixed; the other methods choose them"
                .into(),
        )),
        (MethodArg::Deg4, None, true) => Err(CliError::Usage(
            "--method deg4 cannot be --coupled: its β are forced by the data; use --method deg5 or deg6 with --coupled".into(),
        )),
        (MethodArg::Deg4, None, false) => Ok(Method::Degree4),
        (MethodArg::Deg5, None, _) => Ok(Method::Degree5(coupling)),
        (MethodArg::Deg6, None, _) => Ok(Method::Degree6(coupling)),
    }
}

pub(crate) fn to_json<T: Serialize>(value: &T) -> Result<String, CliError> {
    serde_json::to_string_pretty(value)
        .map(|s| s + "\n")
        .map_err(|e| CliError::Usage(format!("cannot format the result as JSON: {e}")))
}

/// Reads a motion file.
fn load(path: &Path) -> Result<RationalMotion, CliError> {
    RationalMotion::from_json(&read(path)?).map_err(in_file(path))
}

fn fmt3(v: &[f64; 3]) -> String {
    format!("({:.6}, {:.6}, {:.6})", v[0], v[1], v[2])
}

fn run_demo(delta: f64, json: bool, svg: Option<&Path>) -> Result<(), CliError> {
    if json {
        emit(None, &to_json(&demo(delta)?)?)?;
    } else {
        let mut out = String::new();
        let reports = [
            ("1/3", demo(1.0 / 3.0)?),
            ("1/2", demo(0.5)?),
            ("2/3", demo(2.0 / 3.0)?),
        ];
        // the spherical part does not depend on δ
        let s = reports[0].1.spherical;
        let _ = writeln!(
            out,
            "the source's worked example: q(s) = (s + cos(πs/4), s³, s + sin(πs/4), √(s²+1)), c(s) = 3(log(s+1) sin(πs/3), log(s+1) cos(πs/3), √(s²+1)), s = 0, 1, 2"
        );
        let _ = writeln!(
            out,
            "spherical part: t₂ = {:.6}, λ₂ = {:.6}, φ = {}, μ = {}, {}",
            s.t2,
            s.lambda2,
            fmt3(&s.phi),
            fmt3(&s.mu),
            if s.admissible {
                "admissible"
            } else {
                "NOT admissible"
            }
        );
        for (label, r) in &reports {
            let _ = writeln!(out, "\nδ = {label}");
            let _ = writeln!(
                out,
                "  {:<28} {:>11} {:>11} {:>11} {:>15}",
                "method", "β₁", "β₂", "β₃", "energy E"
            );
            let row = |out: &mut String, name: &str, m: &DemoMethod| {
                let _ = writeln!(
                    out,
                    "  {:<28} {:>11.6} {:>11.6} {:>11.6} {:>15.6}",
                    name, m.beta[0], m.beta[1], m.beta[2], m.energy
                );
            };
            row(&mut out, "(a) degree 5, β = (1, 1, 1)", &r.methods.fixed);
            row(&mut out, "(b) degree 4, β from (9)", &r.methods.deg4);
            row(&mut out, "(c) degree 5, min E (10)", &r.methods.deg5);
            row(&mut out, "(d) degree 6, min E (11)", &r.methods.deg6);
            if let Some(e) = r.methods.deg6.e {
                let _ = writeln!(out, "  {:<28} e = w''(t₂) = {}", "", fmt3(&e));
            }
        }
        let _ = writeln!(
            out,
            "\nβ₁ < 0 for (b): the degree-4 tangent is reversed there (not a G¹ interpolant)."
        );
        let _ = writeln!(
            out,
            "At δ = 1/2 the source prints 433.09 for (d); its own β and e give 422.8688, as here."
        );
        emit(None, &out)?;
    }
    if let Some(path) = svg {
        let data = HermiteData::new(&positions(&[0.0, 1.0, 2.0]))?;
        let m = fit(&data, &FitOptions::DEFAULT.with_delta(delta))?;
        let svg = crate::plot::render(&m, 6, "the source's worked example, degree 5")?;
        write_atomic(path, svg.as_bytes())?;
    }
    Ok(())
}

#[expect(
    clippy::too_many_arguments,
    reason = "one per command-line option of `fit`"
)]
fn run_fit(
    input: &Path,
    m: MethodArg,
    beta: Option<Vec<f64>>,
    delta: f64,
    coupled: bool,
    strict: bool,
    frame: FrameArg,
    output: &Path,
) -> Result<(), CliError> {
    let method = method(m, beta, coupled)?;
    let positions = positions_from_json(&read(input)?).map_err(in_file(input))?;
    let data = HermiteData::new(&positions).map_err(in_file(input))?;
    let options = FitOptions::DEFAULT
        .with_method(method)
        .with_delta(delta)
        .with_mode(if strict { Mode::Strict } else { Mode::Lenient })
        .with_frame(match frame {
            FrameArg::Local => Frame::Local,
            FrameArg::Given => Frame::Given,
        });
    let motion = fit(&data, &options).map_err(in_file(input))?;
    let text = motion.to_json().map_err(in_file(input))?;
    write_atomic(output, (text + "\n").as_bytes())?;
    let total: f64 = motion.diagnostics().iter().map(|d| d.energy.total).sum();
    let info = motion.info();
    let mut summary = format!(
        "fitted {} segments through {} positions ({}, {}, δ = {delta}, {} frames); total energy {total:.6}; wrote {}",
        motion.segment_count(),
        data.position_count(),
        info.method.name(),
        info.method.coupling(),
        info.frame,
        output.display()
    );
    if info.estimated_velocities || info.estimated_tangents {
        let chosen = motion
            .diagnostics()
            .iter()
            .filter(|d| !d.closed_form)
            .count();
        let _ = write!(
            summary,
            "\nnote: derivative data not given everywhere: estimated, or chosen by minimal energy on {chosen} of {} segments (see `ratmotion check`)",
            motion.segment_count()
        );
    }
    if !info.flipped.is_empty() {
        let _ = write!(
            summary,
            "\nnote: quaternion signs flipped at positions {:?}",
            info.flipped
        );
    }
    for w in motion.warnings() {
        let _ = write!(summary, "\nwarning: {w}");
    }
    for (k, d) in motion.diagnostics().iter().enumerate() {
        if !d.admissible {
            let _ = write!(
                summary,
                "\nwarning: segment {k} is not admissible (the rotation turns backwards through a position); run `ratmotion check`"
            );
        }
        for (i, flag) in d.nonpositive_beta.iter().enumerate() {
            if *flag {
                let _ = write!(
                    summary,
                    "\nwarning: position {}: β = {:.6} ≤ 0, the tangent is reversed (not G¹)",
                    2 * k + i,
                    d.beta[i]
                );
            }
        }
    }
    eprintln!("{summary}");
    Ok(())
}

fn run_sample(
    path: &Path,
    k: usize,
    point: Option<[f64; 3]>,
    output: Option<&Path>,
) -> Result<(), CliError> {
    let m = load(path)?;
    let mut csv = String::from("u,cx,cy,cz,qw,qx,qy,qz");
    if point.is_some() {
        csv += ",px,py,pz";
    }
    csv.push('\n');
    let p = point.map(Point3::from);
    for u in m.uniform_parameters(k) {
        let pose = m.pose(u)?;
        let q = m.quaternion(u)?.normalize();
        let c = pose.translation.vector;
        let _ = write!(
            csv,
            "{u},{},{},{},{},{},{},{}",
            c.x, c.y, c.z, q.w, q.i, q.j, q.k
        );
        if let Some(p) = p {
            let x = m.point(u, p)?;
            let _ = write!(csv, ",{},{},{}", x.x, x.y, x.z);
        }
        csv.push('\n');
    }
    emit(output, &csv)
}

fn run_check(path: &Path, json: bool, b: &[f64; 6]) -> Result<(), CliError> {
    let m = load(path)?;
    let report = check_report(
        &m,
        Point3::new(b[0], b[1], b[2]),
        Point3::new(b[3], b[4], b[5]),
    );
    if json {
        return emit(None, &to_json(&report)?);
    }
    let mut out = String::new();
    let _ = writeln!(
        out,
        "{}: {} segments, {}, {}, δ = {}",
        path.display(),
        m.segment_count(),
        m.info().method.name(),
        m.info().method.coupling(),
        m.info().delta
    );
    for s in &report.segments {
        let _ = write!(
            out,
            "segment {}: t₂ = {:.6}, E = {:.6}, ",
            s.segment, s.t2, s.energy
        );
        if s.admissible {
            out += "admissible";
        } else {
            let _ = write!(out, "NOT admissible ({})", s.failed_conditions.join(", "));
        }
        if s.construction != CLOSED_FORM {
            let _ = write!(out, ", rotation by {}", s.construction);
        }
        if let Some(sources) = &s.velocity_sources {
            let _ = write!(out, ", velocities {}", sources.join(" | "));
        }
        if !s.nonpositive_beta.is_empty() {
            let _ = write!(
                out,
                "; β ≤ 0 at positions {:?} (tangent reversed)",
                s.nonpositive_beta
            );
        }
        out.push('\n');
    }
    for j in &report.junctions {
        let _ = writeln!(
            out,
            "junction at position {} (u = {}): rotation G¹ residual {:.1e}{}, centre angle {:.2e} rad, worst box-corner angle {:.3e} rad ({:.4}°) at {:?}, β = {:.6} | {:.6}",
            j.position,
            j.u,
            j.rotation_g1_residual,
            if j.speed_ratio.is_none() {
                " (at rest)"
            } else {
                ""
            },
            j.center_angle,
            j.worst_corner_angle,
            j.worst_corner_angle.to_degrees(),
            j.worst_corner,
            j.beta[0],
            j.beta[1]
        );
    }
    for w in &report.warnings {
        let _ = writeln!(out, "warning: {w}");
    }
    let _ = writeln!(
        out,
        "{}",
        if report.ok {
            "ok: admissible, all β > 0, every box corner moves G¹ at every junction"
        } else {
            "not G¹ for every point, or inadmissible: see above (fit with --coupled for G¹ of every point)"
        }
    );
    emit(None, &out)
}

#[derive(Serialize)]
struct ExportSegment {
    segment: usize,
    u: [f64; 2],
    control_points: Vec<[f64; 3]>,
    weights: [f64; 7],
    control_quaternions: Vec<[f64; 4]>,
}

#[derive(Serialize)]
struct Export {
    point: [f64; 3],
    degree: usize,
    knots: [f64; 14],
    note: &'static str,
    segments: Vec<ExportSegment>,
}

fn run_export(path: &Path, point: &[f64; 3], output: Option<&Path>) -> Result<(), CliError> {
    let m = load(path)?;
    let p = Point3::from(*point);
    let mut segments = Vec::with_capacity(m.segment_count());
    for k in 0..m.segment_count() {
        let b = m.bezier(k, p).map_err(in_file(path))?;
        let cq = m.control_quaternions(k)?;
        segments.push(ExportSegment {
            segment: k,
            u: [k as f64, (k + 1) as f64],
            control_points: b.control_points.iter().map(|c| [c.x, c.y, c.z]).collect(),
            weights: b.weights,
            control_quaternions: cq.iter().map(|q| [q.w, q.i, q.j, q.k]).collect(),
        });
    }
    let export = Export {
        point: *point,
        degree: 6,
        knots: [
            0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0, 1.0,
        ],
        note: "each segment is a rational Bézier curve of degree 6 on its local t ∈ [0, 1] (a one-span NURBS with these knots); weights are the Bernstein coefficients of |q|²; control_quaternions are the cubic's Bézier points (scalar first)",
        segments,
    };
    emit(output, &to_json(&export)?)
}
