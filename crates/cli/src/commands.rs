//! The subcommands.

use crate::check::{CLOSED_FORM, check_report};
use crate::demo::{DemoMethod, demo};
use crate::error::{CliError, count, given, in_file, num, short};
use crate::logs::{InputFormat, Log, LogError, LogOptions, read_log, read_times};
use crate::output::{Output, display, method_words, read, write_error, write_to};
use crate::progress::Progress;
use crate::writers::{
    EXPORT_FORMAT, ExportFormat, SampleFormat, SampleRows, WriteError, write_export_with,
    write_samples, write_samples_as, write_samples_npy,
};
use crate::{
    Command, ExportFormatArg, FrameArg, InputFormatArg, LayoutArg, MethodArg, Outcome, ReadArgs,
    SampleFormatArg, UnitArg,
};
use rational_motion::cad::LengthUnit;
use rational_motion::nalgebra::Point3;
use rational_motion::nurbs::KnotContinuity;
use rational_motion::{
    Coupling, FitOptions, Frame, HermiteData, Layout, Method, Mode, RationalMotion, fit,
};
use serde::Serialize;
use std::fmt::Write as _;
use std::io::Write as _;
use std::path::Path;

pub(crate) fn run(command: Command) -> Result<Outcome, CliError> {
    match command {
        Command::Demo { delta, json, svg } => run_demo(delta, json, svg.as_deref()),
        Command::Fit {
            input,
            read,
            method,
            beta,
            delta,
            coupled,
            strict,
            frame,
            layout,
            body_size,
            output,
        } => run_fit(
            &input,
            &read,
            method,
            beta,
            delta,
            coupled,
            strict,
            frame,
            (layout, body_size),
            &output,
        ),
        Command::Approximate {
            input,
            read,
            tolerance,
            report,
            output,
        } => run_approximate(&input, &read, tolerance, report.as_deref(), &output),
        Command::Sample {
            motion,
            per_segment,
            dt,
            times,
            arc_length,
            point,
            velocities,
            format,
            output,
        } => run_sample(
            &motion,
            (per_segment, dt, times.as_deref()),
            arc_length,
            point,
            (velocities, format),
            output.as_deref(),
        ),
        Command::Check {
            motion,
            json,
            body_box,
        } => run_check(&motion, json, crate::output::quiet(), &body_box),
        Command::Export {
            motion,
            point,
            format,
            units,
            output,
        } => run_export(&motion, &point, format, units, output.as_deref()),
        Command::View {
            motion,
            output,
            body_box,
            point,
        } => {
            let m = load(&motion)?;
            let html = crate::view::render(&m, body_box, &point, &display(&motion))?;
            write_to(Some(&output), &[&motion], html.as_bytes())?;
            crate::output::note(&format!("wrote {}", display(&output)));
            Ok(Outcome::Done)
        }
        Command::Plot {
            motion,
            output,
            boxes_per_segment,
            view,
            body_box,
            point,
        } => {
            let m = load(&motion)?;
            // the file's name, not its path: a figure does not depend on where it was drawn
            let name = motion
                .file_name()
                .map_or_else(|| display(&motion), |n| n.to_string_lossy().into_owned());
            let title = format!(
                "{name}: {}, {}",
                method_words(&m.info().method),
                count(m.segment_count(), "segment")
            );
            let options = crate::plot::PlotOptions {
                view: crate::svg::View {
                    azimuth: view[0].to_radians(),
                    elevation: view[1].to_radians(),
                },
                box_size: body_box,
                points: &point,
                boxes_per_segment: usize::from(boxes_per_segment),
            };
            let svg = crate::plot::render(&m, &title, &options)?;
            write_to(Some(&output), &[&motion], svg.as_bytes())?;
            crate::output::note(&format!("wrote {}", display(&output)));
            Ok(Outcome::Done)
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
        (MethodArg::Speeds, None, false) => Ok(Method::Speeds(None)),
        (MethodArg::Speeds, None, true) => Err(CliError::Usage(
            "--coupled does not apply to --method speeds: its β are per position, so every body point moves G¹ already".into(),
        )),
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

/// Reads a motion file (or standard input for `-`). A file of another kind (an export, a
/// log or positions file) is named as what it is, with the command that takes it.
fn load(path: &Path) -> Result<RationalMotion, CliError> {
    let text = read(path)?;
    RationalMotion::from_json(&text).map_err(|e| {
        let shown = display(path);
        let kind = |what: String| CliError::Usage(format!("{shown}: {what}"));
        match &e {
            rational_motion::Error::Format { found, .. } if found == EXPORT_FORMAT => kind(
                "this is an export of body-point paths (`ratmotion export` wrote it), not a motion file: give the motion file it was exported from".into(),
            ),
            rational_motion::Error::Json { .. } if !text.trim_start().starts_with('{') => {
                match crate::logs::recognise(&text) {
                    Ok(format) => kind(format!(
                        "this is a {} log of positions, not a motion file: fit it first (`ratmotion fit {shown} -o MOTION.json`)",
                        format.label()
                    )),
                    Err(crate::logs::LogError::AmbiguousOrder { .. }) => kind(format!(
                        "this looks like a log of positions (eight numbers a line), not a motion file: fit it first (`ratmotion fit {shown} --input-format tum -o MOTION.json` if it is TUM)"
                    )),
                    Err(_) => in_file(path)(e),
                }
            }
            _ => in_file(path)(e),
        }
    })
}

/// What a JSON file that is not a positions file is, by its `format` tag, for `fit`'s
/// message: a motion file or an export.
fn json_kind(text: &str) -> Option<&'static str> {
    let value: serde_json::Value = serde_json::from_str(text).ok()?;
    match value.get("format")?.as_str()? {
        rational_motion::format::MOTION_FORMAT => Some(
            "this is a motion file (`ratmotion fit` wrote it), not positions: sample, check, export, view or plot it",
        ),
        EXPORT_FORMAT => Some(
            "this is an export of body-point paths (`ratmotion export` wrote it), not positions: fit the positions it came from",
        ),
        _ => None,
    }
}

fn fmt3(v: &[f64; 3]) -> String {
    format!("({:.6}, {:.6}, {:.6})", v[0], v[1], v[2])
}

fn run_demo(delta: Option<f64>, json: bool, svg: Option<&Path>) -> Result<Outcome, CliError> {
    if delta.is_some() && !json && svg.is_none() {
        return Err(CliError::Usage(
            "--delta applies to --json and --svg; the table shows δ = 1/3, 1/2 and 2/3".into(),
        ));
    }
    let delta = delta.unwrap_or(0.5);
    // `--svg -`: standard output holds the figure alone (an SVG with a table before it is
    // neither), so the table is left out and `--json` has nowhere to go
    let svg_to_stdout = svg.is_some_and(|p| p == Path::new("-"));
    if svg_to_stdout && json {
        return Err(CliError::Usage(
            "--json and --svg - would both write to standard output: give --svg a file".into(),
        ));
    }
    if json {
        write_to(None, &[], to_json(&demo(delta)?)?.as_bytes())?;
    } else if !svg_to_stdout {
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
            let _ = writeln!(
                out,
                "  {:<28} {:>11} {:>11} {:>11} {:>15.6}",
                "original curve", "", "", "", r.original.energy
            );
        }
        let o = reports[0].1.original;
        let _ = writeln!(
            out,
            "\noriginal curve: the energy of c(σ(t)) with σ(t) = {:.6} t {} {:.6} t², the quadratic through σ(0) = 0, σ(t₂) = 1, σ(1) = 2 (the fitted motion passes the middle position at t₂).",
            o.parametrisation[0],
            if o.parametrisation[1] < 0.0 {
                "−"
            } else {
                "+"
            },
            o.parametrisation[1].abs()
        );
        let _ = writeln!(
            out,
            "β₁ < 0 for (b): the degree-4 tangent is reversed there (not a G¹ interpolant)."
        );
        let _ = writeln!(
            out,
            "At δ = 1/2 the source prints 433.09 for (d); its own β and e give 422.8688, as here."
        );
        write_to(None, &[], out.as_bytes())?;
    }
    if let Some(path) = svg {
        let svg = crate::demo::figure(delta)?;
        write_to(Some(path), &[], svg.as_bytes())?;
        if !svg_to_stdout {
            crate::output::note(&format!("wrote {}", display(path)));
        }
    }
    Ok(Outcome::Done)
}

/// The most rows `sample --dt` takes: 10⁹ rows are about 150 GB of CSV (a step this small
/// against the time range is a slip of the unit, e.g. milliseconds for seconds), and each
/// row's index must stay exact in f64 (2⁵³).
const MAX_TIME_ROWS: f64 = 1e9;

/// How many of a fit's warnings its summary prints in full before counting the rest.
const WARNINGS_SHOWN: usize = 5;

/// How many runs of consecutive positions the sign-flip note names before it counts the
/// rest: a recorded log's quaternions change sign in long stretches (fr2/desk: 5 856 of its
/// 20 956 positions, in 15 runs), which listed one by one made a line of about 40 KB.
const FLIPPED_RUNS_SHOWN: usize = 8;

/// `positions` (increasing) as runs of consecutive ones, `a–b`, the first `shown` of them
/// and a count of the rest: "position 4", "positions 3, 7–12", "18 962 positions: 1753–2391,
/// …, and 33 more runs".
fn position_runs(positions: &[usize], shown: usize) -> String {
    let mut runs: Vec<(usize, usize)> = Vec::new();
    for &p in positions {
        match runs.last_mut() {
            Some((_, end)) if p == *end + 1 => *end = p,
            _ => runs.push((p, p)),
        }
    }
    let text: Vec<String> = runs
        .iter()
        .take(shown)
        .map(|&(a, b)| {
            if a == b {
                a.to_string()
            } else {
                format!("{a}–{b}")
            }
        })
        .collect();
    let rest = runs.len().saturating_sub(shown);
    match (positions.len(), rest) {
        (1, _) => format!("position {}", text.join("")),
        (_, 0) => format!("positions {}", text.join(", ")),
        (n, rest) => format!(
            "{n} positions: {}, and {}",
            text.join(", "),
            count(rest, "more run")
        ),
    }
}

/// A warning's kind, for the count of those not shown.
fn warning_kind(w: &rational_motion::Warning) -> &'static str {
    match w {
        rational_motion::Warning::Excursion { .. } => "excursion",
        rational_motion::Warning::LocalExcursion { .. } => "local excursion",
        rational_motion::Warning::AmbiguousTurn { .. } => "ambiguous turn",
        rational_motion::Warning::Energy { .. } => "energy outlier",
        _ => "other warning",
    }
}

/// The reading options of `fit`: the format, and times for a log without them.
fn log_options(a: &ReadArgs) -> Result<LogOptions, CliError> {
    let mut options = LogOptions::DEFAULT.with_drop_repeated_times(a.drop_repeated_times);
    let format = match a.input_format {
        InputFormatArg::Auto => None,
        InputFormatArg::Json => Some(InputFormat::Json),
        InputFormatArg::Csv => Some(InputFormat::Csv),
        InputFormatArg::Tum => Some(InputFormat::Tum),
        InputFormatArg::Kitti => Some(InputFormat::Kitti),
        InputFormatArg::Euroc => Some(InputFormat::Euroc),
    };
    if let Some(f) = format {
        options = options.with_format(f);
    }
    if let Some(e) = a.euler {
        options = options.with_euler(e, a.degrees);
    }
    if let Some(file) = &a.times {
        let list = read_times(&read(file)?)
            .map_err(|e| CliError::Usage(format!("--times {}: {e}", display(file))))?;
        options = options.with_times(list.into_iter().map(|(_, t)| t).collect());
    }
    if let Some(dt) = a.dt {
        options = options.with_time_step(dt);
    }
    Ok(options)
}

#[expect(
    clippy::too_many_arguments,
    reason = "one per command-line option of `fit`"
)]
fn run_fit(
    input: &Path,
    read_args: &ReadArgs,
    m: MethodArg,
    beta: Option<Vec<f64>>,
    delta: f64,
    coupled: bool,
    strict: bool,
    frame: FrameArg,
    (layout, body_size): (LayoutArg, Option<f64>),
    output: &Path,
) -> Result<Outcome, CliError> {
    let method = method(m, beta, coupled)?;
    if let Some(b) = body_size
        && !(b.is_finite() && b > 0.0)
    {
        return Err(CliError::Usage(format!(
            "--body-size {b}: give a positive length"
        )));
    }
    let options = log_options(read_args)?;
    let progress = Progress::start("reading the positions");
    let log = read_input_log(input, &options)?;
    let positions = log.positions;
    let dropped = log.dropped_repeats;
    let data = HermiteData::new(&positions).map_err(in_file(input))?;
    // the validated copy is all the fit needs: at a million positions this is 100+ MB
    drop(positions);
    let options = FitOptions::DEFAULT
        .with_method(method)
        .with_delta(delta)
        .with_mode(if strict { Mode::Strict } else { Mode::Lenient })
        .with_frame(match frame {
            FrameArg::Local => Frame::Local,
            FrameArg::Given => Frame::Given,
        })
        .with_layout(match layout {
            LayoutArg::Auto => Layout::Auto,
            LayoutArg::Keys => Layout::Keys,
            LayoutArg::Triples => Layout::Triples,
        });
    let options = match body_size {
        Some(b) => options.with_body_size(b),
        None => options,
    };
    progress.stage(&format!(
        "fitting {}",
        count(data.position_count(), "position")
    ));
    let motion = fit(&data, &options).map_err(in_file(input))?;
    if strict && let Some(w) = motion.warnings().first() {
        return Err(CliError::Usage(format!(
            "{}: --strict: {} (`ratmotion check` fails on {}), so no motion file was written: {w}",
            display(input),
            count(motion.warnings().len(), "warning"),
            if motion.warnings().len() == 1 {
                "it"
            } else {
                "them"
            }
        )));
    }
    progress.stage("writing the motion file");
    let name = write_motion_file(&motion, input, output)?;
    progress.done();
    let info = motion.info();
    let mut summary = match motion.key_diagnostics() {
        Some(keys) => {
            let knots = match keys.knots {
                rational_motion::spherical::KnotSource::Times => "on the key times".to_string(),
                rational_motion::spherical::KnotSource::Sizes { body_size } => {
                    format!("on the step sizes, body size {}", num(body_size))
                }
            };
            // long intervals carried by several segments (maths (K8)): why there are more
            // segments than intervals
            let cut = motion.key_nodes().map_or(0, |n| n.cut_intervals().count());
            let pieces = if cut > 0 {
                format!(
                    "; {} in pieces, where the centre would stray from its spline",
                    count(cut, "long interval")
                )
            } else {
                String::new()
            };
            let mut text = format!(
                "fitted {} through {} (key layout, {knots}{pieces}); wrote {name}",
                count(motion.segment_count(), "segment"),
                count(data.position_count(), "position"),
            );
            let estimated = keys
                .rotation_sources
                .iter()
                .filter(|s| **s == rational_motion::spherical::VelocitySource::Estimated)
                .count();
            let centre_estimated = keys
                .center_sources
                .iter()
                .filter(|s| **s == rational_motion::translation::TangentSource::Estimated)
                .count();
            if estimated > 0 || centre_estimated > 0 {
                // each part's count: a log with angular velocities but centre velocities at
                // its ends only has 0 of one and n − 2 of the other
                let mut parts = Vec::new();
                if estimated > 0 {
                    parts.push(format!(
                        "the rotation's at {}",
                        count(estimated, "position")
                    ));
                }
                if centre_estimated > 0 {
                    parts.push(format!(
                        "the centre's at {}",
                        count(centre_estimated, "position")
                    ));
                }
                let _ = write!(
                    text,
                    "\nnote: derivative data not given everywhere: estimated {} (the C² splines' own slopes; see `ratmotion check`)",
                    parts.join(" and ")
                );
            }
            text
        }
        None => {
            let total: f64 = motion.diagnostics().iter().map(|d| d.energy.total).sum();
            let auxiliary = if motion.auxiliary_middle() {
                "; the last segment's middle is an auxiliary pose from the last three positions' data (an even count)"
            } else {
                ""
            };
            format!(
                "fitted {} through {} ({}, δ = {delta}, {} frames{auxiliary}); total energy {}; wrote {name}",
                count(motion.segment_count(), "segment"),
                count(data.position_count(), "position"),
                method_words(&info.method),
                info.frame,
                num(total),
            )
        }
    };
    if motion.key_diagnostics().is_none() && (info.estimated_velocities || info.estimated_tangents)
    {
        let chosen = motion
            .diagnostics()
            .iter()
            .filter(|d| !d.closed_form)
            .count();
        let _ = write!(
            summary,
            "\nnote: derivative data not given everywhere: estimated, or chosen by minimal energy on {chosen} of {} (see `ratmotion check`)",
            count(motion.segment_count(), "segment")
        );
    }
    if dropped > 0 {
        let _ = write!(
            summary,
            "\nnote: dropped {} whose time repeated the previous pose's (--drop-repeated-times)",
            count(dropped, "pose")
        );
    }
    if !info.flipped.is_empty() {
        let _ = write!(
            summary,
            "\nnote: quaternion signs flipped at {} (q and −q are the same rotation)",
            position_runs(&info.flipped, FLIPPED_RUNS_SHOWN)
        );
    }
    // the warnings: the first few in full, then a count by kind (a log of 2 000 poses can
    // have a hundred; `ratmotion check` lists them all)
    let mut warnings: Vec<(&'static str, String)> = motion
        .warnings()
        .iter()
        .map(|w| (warning_kind(w), w.to_string()))
        .collect();
    for (k, d) in motion.diagnostics().iter().enumerate() {
        if !d.admissible {
            warnings.push((
                "inadmissible segment",
                format!(
                    "segment {k} is not admissible (the rotation turns backwards through a position); run `ratmotion check`"
                ),
            ));
        }
        for (i, flag) in d.nonpositive_beta.iter().enumerate() {
            if *flag {
                let at = motion.triple_point_position(k, i).map_or_else(
                    || format!("segment {k}'s auxiliary middle"),
                    |p| format!("position {p}"),
                );
                warnings.push((
                    "reversed tangent",
                    format!(
                        "{at}: β = {} ≤ 0, the centre's tangent is reversed there (not G¹); refit with --method natural or deg6",
                        num(d.beta[i])
                    ),
                ));
            }
        }
    }
    if crate::output::quiet() {
        summary.clear();
    }
    let shown = if crate::output::quiet() {
        0
    } else {
        WARNINGS_SHOWN
    };
    for (_, w) in warnings.iter().take(shown) {
        let _ = write!(summary, "\nwarning: {w}");
    }
    if warnings.len() > shown {
        let mut kinds: Vec<(&str, usize)> = Vec::new();
        for (kind, _) in &warnings[shown..] {
            match kinds.iter_mut().find(|(k, _)| k == kind) {
                Some((_, n)) => *n += 1,
                None => kinds.push((kind, 1)),
            }
        }
        let by_kind: Vec<String> = kinds.iter().map(|(k, n)| count(*n, k)).collect();
        let rest = warnings.len() - shown;
        let lead = if shown == 0 {
            count(rest, "warning")
        } else {
            format!("and {rest} more")
        };
        let _ = write!(
            summary,
            "\nwarning: {lead} ({}); `ratmotion check` lists them all",
            by_kind.join(", ")
        );
    }
    let summary = summary.trim_start();
    if !summary.is_empty() {
        let _ = writeln!(std::io::stderr(), "{summary}");
    }
    Ok(Outcome::Done)
}

fn run_sample(
    path: &Path,
    (per_segment, dt, times): (Option<u32>, Option<f64>, Option<&Path>),
    arc_length: Option<f64>,
    point: Option<[f64; 3]>,
    (velocities, format): (bool, SampleFormatArg),
    output: Option<&Path>,
) -> Result<Outcome, CliError> {
    let m = load(path)?;
    let rows = match (per_segment, dt) {
        _ if times.is_some() => {
            let file = times.unwrap_or(Path::new("-"));
            let Some((a, b)) = m.time_range() else {
                return Err(CliError::Usage(format!(
                    "--times: {} has no times (its positions had no \"time\"); fit positions with times, or sample with --per-segment",
                    display(path)
                )));
            };
            let list = read_times(&read(file)?)
                .map_err(|e| CliError::Usage(format!("--times {}: {e}", display(file))))?;
            if let Some((line, t)) = list.iter().find(|(_, t)| !(*t >= a && *t <= b)) {
                return Err(CliError::Usage(format!(
                    "--times {}: line {line}: the time {} is outside the motion's times {} … {}, its first and last key's; give times within them (drop the lines before or after)",
                    display(file),
                    given(*t),
                    given(a),
                    given(b)
                )));
            }
            SampleRows::Times(list.into_iter().map(|(_, t)| t).collect())
        }
        _ if arc_length.is_some() => {
            let step = arc_length.unwrap_or_default();
            if !(step > 0.0 && step.is_finite()) {
                return Err(CliError::Usage(format!(
                    "--arc-length {}: give a positive, finite step",
                    given(step)
                )));
            }
            SampleRows::ArcLength { step }
        }
        (_, Some(dt)) => {
            let Some((a, b)) = m.time_range() else {
                return Err(CliError::Usage(format!(
                    "--dt: {} has no times (its positions had no \"time\"); fit positions with times, or sample with --per-segment",
                    display(path)
                )));
            };
            if !(dt > 0.0 && dt.is_finite()) {
                return Err(CliError::Usage(format!(
                    "--dt {}: give a positive, finite step (in the motion's time unit)",
                    given(dt)
                )));
            }
            // at most MAX_TIME_ROWS rows: a smaller step is a typing slip, not a sampling
            if (b - a) / dt > MAX_TIME_ROWS {
                return Err(CliError::Usage(format!(
                    "--dt {}: that is {} rows over the motion's times {a} … {b}; give a step of at least {} (at most {} rows)",
                    given(dt),
                    num((b - a) / dt),
                    num((b - a) / MAX_TIME_ROWS),
                    given(MAX_TIME_ROWS),
                )));
            }
            SampleRows::Time { dt }
        }
        (Some(k), None) => SampleRows::PerSegment(k as usize),
        (None, None) => {
            return Err(CliError::Usage("give --per-segment K or --dt DT".into()));
        }
    };
    let mut out = Output::open(output, &[path])?;
    let shown = output.map_or_else(|| Path::new("-").to_path_buf(), Path::to_path_buf);
    let p = point.map(Point3::from);
    let format = match format {
        SampleFormatArg::Csv => SampleFormat::Csv,
        SampleFormatArg::Npy => SampleFormat::Npy,
        SampleFormatArg::Tum => SampleFormat::Tum,
    };
    match rows {
        SampleRows::PerSegment(k) if !velocities && format == SampleFormat::Csv => {
            write_samples(&m, k, p.as_ref(), &mut out)
        }
        SampleRows::PerSegment(k) if !velocities && format == SampleFormat::Npy => {
            write_samples_npy(&m, k, p.as_ref(), &mut out)
        }
        rows => write_samples_as(&m, rows, p.as_ref(), velocities, format, &mut out).map(|_| ()),
    }
    .map_err(|e| writer_error(e, &shown, path))?;
    out.finish()?;
    Ok(Outcome::Done)
}

fn run_check(path: &Path, json: bool, quiet: bool, b: &[f64; 6]) -> Result<Outcome, CliError> {
    let m = load(path)?;
    let report = check_report(
        &m,
        Point3::new(b[0], b[1], b[2]),
        Point3::new(b[3], b[4], b[5]),
    );
    let outcome = if report.ok {
        Outcome::Done
    } else {
        Outcome::CheckFailed
    };
    if json {
        write_to(None, &[], to_json(&report)?.as_bytes())?;
        return Ok(outcome);
    }
    let mut out = String::new();
    let verdict = |out: &mut String| {
        if report.ok {
            let _ = writeln!(
                out,
                "ok: continuous, admissible, all β > 0, the centre and every box corner move G¹ at every junction"
            );
        } else {
            let _ = writeln!(
                out,
                "FAILS: {} (see above; exit status 1)",
                count(report.problems.len(), "problem")
            );
        }
    };
    if quiet {
        for p in &report.problems {
            let _ = writeln!(out, "{p}");
        }
        verdict(&mut out);
        write_to(None, &[], out.as_bytes())?;
        return Ok(outcome);
    }
    let _ = writeln!(
        out,
        "{}: {}, {}, δ = {}, {} frames",
        display(path),
        count(m.segment_count(), "segment"),
        method_words(&m.info().method),
        m.info().delta,
        m.info().frame
    );
    // what is recomputed and what is the fit's record, so that a reader knows which to trust
    out += "(gaps, G¹ of the centre and the box corners and r = |q|² are recomputed from the segments; admissibility and β relate the fit to its input data, which a motion file does not hold, and are as the fit recorded them)\n";
    for s in &report.segments {
        let _ = write!(out, "segment {}: ", s.segment);
        if let (Some(t2), Some(e)) = (s.t2, s.energy) {
            let _ = write!(out, "t₂ = {t2:.6}, E = {}, ", num(e));
        }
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
            "junction at position {} (u = {}): gap {} (centre) and {} rad (rotation), rotation G¹ residual {:.1e}{}, centre angle {:.2e} rad, worst box-corner angle {:.3e} rad ({:.4}°) at {:?}{}",
            j.position,
            j.u,
            num(j.center_gap),
            num(j.rotation_gap),
            j.rotation_g1_residual,
            if j.rests {
                " (the body rests)"
            } else if j.speed_ratio.is_none() {
                " (at rest)"
            } else {
                ""
            },
            j.center_angle,
            j.worst_corner_angle,
            j.worst_corner_angle.to_degrees(),
            [j.worst_corner.x, j.worst_corner.y, j.worst_corner.z],
            j.beta
                .map(|b| format!(", β = {} | {}", num(b[0]), num(b[1])))
                .unwrap_or_default()
        );
    }
    for p in &report.problems {
        let _ = writeln!(out, "problem: {p}");
    }
    verdict(&mut out);
    write_to(None, &[], out.as_bytes())?;
    Ok(outcome)
}

/// The log at `input` read with `options` (`fit`'s and `approximate`'s input), with a
/// wrong-kind JSON file (a motion, an export) named for what it is; the text is dropped
/// before the fit (at a million poses it is 80+ MB).
fn read_input_log(input: &Path, options: &LogOptions) -> Result<Log, CliError> {
    let text = read(input)?;
    read_log(&text, options).map_err(|source| match (&source, json_kind(&text)) {
        (LogError::Json(_), Some(what)) => CliError::Usage(format!("{}: {what}", display(input))),
        _ => CliError::Log {
            path: input.to_path_buf(),
            source,
        },
    })
}

/// Writes `motion`'s file to `output` (atomically), the errors naming `input` or `output`;
/// returns the name the summary gives it.
fn write_motion_file(
    motion: &RationalMotion,
    input: &Path,
    output: &Path,
) -> Result<String, CliError> {
    let mut out = Output::open(Some(output), &[input])?;
    let name = out.name();
    motion.write_json(&mut out).map_err(|e| match e {
        rational_motion::Error::Io { kind, message, .. } => {
            write_error(output, std::io::Error::new(kind, message))
        }
        // the fit succeeded but its numbers cannot be written: say so, with the positions
        // the segment spans (the data to scale), not as if the input file were bad
        rational_motion::Error::InvalidMotion { segment, reason } => {
            let (a, b) = motion.segment_positions(segment);
            CliError::Usage(format!(
                "{}: the motion fitted from {} cannot be written: segment {segment} (positions {a}–{b}): {reason}",
                display(output),
                display(input)
            ))
        }
        other => in_file(input)(other),
    })?;
    out.finish()?;
    Ok(name)
}

/// What `approximate --report` writes.
#[derive(Serialize)]
struct ApproximationReport {
    samples: usize,
    tolerance_position: f64,
    tolerance_angle_degrees: f64,
    keys: Vec<usize>,
    outliers: Vec<usize>,
    rounds: usize,
    /// The largest errors over the samples that are not outliers.
    max_position_error: f64,
    max_angle_error_degrees: f64,
}

fn run_approximate(
    input: &Path,
    read_args: &ReadArgs,
    (length, angle): (f64, f64),
    report: Option<&Path>,
    output: &Path,
) -> Result<Outcome, CliError> {
    use rational_motion::approximate::{Tolerance, approximate_with_progress};
    let tolerance = Tolerance::new(length, angle).map_err(in_file(input))?;
    let options = log_options(read_args)?;
    let progress = Progress::start("reading the samples");
    let log = read_input_log(input, &options)?;
    let samples = log.positions;
    progress.stage(&format!("approximating {}", count(samples.len(), "sample")));
    let a = approximate_with_progress(&samples, &tolerance, |keys, missing| {
        progress.stage(&format!(
            "approximating {}: {}, {} outside the tolerance",
            count(samples.len(), "sample"),
            count(keys, "key"),
            count(missing, "sample")
        ));
    })
    .map_err(in_file(input))?;
    progress.stage("writing the motion file");
    let name = write_motion_file(a.motion(), input, output)?;
    progress.done();
    let (mut worst_p, mut worst_a) = (0.0f64, 0.0f64);
    for (i, e) in a.errors().iter().enumerate() {
        if a.outliers().binary_search(&i).is_err() {
            worst_p = worst_p.max(e.position);
            worst_a = worst_a.max(e.angle);
        }
    }
    if let Some(path) = report {
        let r = ApproximationReport {
            samples: samples.len(),
            tolerance_position: length,
            tolerance_angle_degrees: angle.to_degrees(),
            keys: a.keys().to_vec(),
            outliers: a.outliers().to_vec(),
            rounds: a.rounds(),
            max_position_error: worst_p,
            max_angle_error_degrees: worst_a.to_degrees(),
        };
        write_to(Some(path), &[input], to_json(&r)?.as_bytes())?;
    }
    let shown: Vec<String> = a
        .outliers()
        .iter()
        .take(5)
        .map(ToString::to_string)
        .collect();
    let outliers = match a.outliers().len() {
        0 => "no outliers".to_string(),
        k => format!(
            "{} (sample{} {}{}, numbered from 0: the tolerance is not promised there)",
            count(k, "outlier"),
            if k == 1 { "" } else { "s" },
            shown.join(", "),
            if k > 5 { ", …" } else { "" }
        ),
    };
    crate::output::note(&format!(
        "approximated {} by {} ({}) within {} m and {}°: largest error {} m and {}° at the other samples; {outliers}; wrote {name}",
        count(samples.len(), "sample"),
        count(a.keys().len(), "key"),
        count(a.motion().segment_count(), "segment"),
        short(length),
        short(angle.to_degrees()),
        num(worst_p),
        num(worst_a.to_degrees()),
    ));
    Ok(Outcome::Done)
}

fn run_export(
    path: &Path,
    points: &[[f64; 3]],
    format: ExportFormatArg,
    units: UnitArg,
    output: Option<&Path>,
) -> Result<Outcome, CliError> {
    let m = load(path)?;
    let points: Vec<Point3<f64>> = points.iter().map(|p| Point3::from(*p)).collect();
    let mut out = Output::open(output, &[path])?;
    let shown = output.map_or_else(|| Path::new("-").to_path_buf(), Path::to_path_buf);
    let format = match format {
        ExportFormatArg::Json => ExportFormat::Json,
        ExportFormatArg::Nurbs => ExportFormat::Nurbs,
        ExportFormatArg::Step => ExportFormat::Step,
        ExportFormatArg::Iges => ExportFormat::Iges,
    };
    let units = match units {
        UnitArg::Mm => LengthUnit::Millimetre,
        UnitArg::M => LengthUnit::Metre,
    };
    let options = crate::writers::export_options(output, units);
    write_export_with(&m, &points, format, &options, &mut out)
        .map_err(|e| writer_error(e, &shown, path))?;
    out.finish()?;
    // what a CAD user must know: splits and kinks, on standard error
    if output.is_some() {
        let mut summary = format!("wrote {}", display(&shown));
        if m.time_range().is_some() && matches!(format, ExportFormat::Step | ExportFormat::Iges) {
            let _ = write!(
                summary,
                "\nnote: {} has no time: the curves are the paths' shapes; the motion's times are in the motion file and in `--format nurbs` or `json` (each knot's and piece's time)",
                if format == ExportFormat::Step {
                    "STEP"
                } else {
                    "IGES"
                }
            );
        }
        for p in &points {
            if let Ok(path) = m.nurbs(*p) {
                let (split, _) = path.splits();
                // a C0 knot is a kink where the tangent turns, a stop where the point rests
                // (no direction to turn: the body at rest there, or a point that never moves)
                let c0 = |stop: bool| {
                    path.knots()
                        .iter()
                        .filter(|k| {
                            k.continuity == KnotContinuity::C0 && (k.tangent_angle == 0.0) == stop
                        })
                        .count()
                };
                let (kinks, stops) = (c0(false), c0(true));
                let c1 = path
                    .knots()
                    .iter()
                    .filter(|k| k.continuity == KnotContinuity::C1)
                    .count();
                let _ = write!(
                    summary,
                    "\npoint {}: {} of {} junction knots C1{}{}{}",
                    fmt3(&[p.x, p.y, p.z]),
                    c1,
                    path.knots().len(),
                    if stops > 0 {
                        format!(", {} (the point rests there)", count(stops, "stop"))
                    } else {
                        String::new()
                    },
                    if kinks > 0 {
                        format!(
                            ", {} (fit with --method natural or --coupled for G¹)",
                            count(kinks, "kink")
                        )
                    } else {
                        String::new()
                    },
                    if split > 0 {
                        format!(
                            ", {} split to keep the weights positive",
                            count(split, "segment")
                        )
                    } else {
                        String::new()
                    }
                );
            }
        }
        crate::output::note(&summary);
    }
    Ok(Outcome::Done)
}

/// A writer's error in the command's terms: the output named, the motion file named.
fn writer_error(e: WriteError, output: &Path, motion: &Path) -> CliError {
    match e {
        WriteError::Io(e) => write_error(output, e),
        WriteError::Motion(e) => in_file(motion)(e),
        other => CliError::Usage(other.to_string()),
    }
}

#[cfg(test)]
mod tests {
    use super::position_runs;

    #[test]
    fn flipped_positions_are_named_as_runs_and_the_rest_counted() {
        assert_eq!(position_runs(&[4], 8), "position 4");
        assert_eq!(position_runs(&[3, 7, 8, 9], 8), "positions 3, 7–9");
        let long: Vec<usize> = (10..20).chain(30..31).chain(40..45).collect();
        assert_eq!(
            position_runs(&long, 2),
            "16 positions: 10–19, 30, and 1 more run"
        );
        let many: Vec<usize> = (0..100).map(|i| 3 * i).collect();
        assert_eq!(
            position_runs(&many, 3),
            "100 positions: 0, 3, 6, and 97 more runs"
        );
    }
}
