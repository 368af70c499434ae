//! The command line of [rational-motion](https://docs.rs/rational-motion): `ratmotion`
//! fits exact rational rigid-body motions through given positions, samples, checks,
//! exports and draws them. Run `ratmotion --help` for the commands.
//!
//! The library part holds what the binary prints, so that tests and snapshots can use it:
//! the report of `ratmotion demo` ([`demo`]) and of `ratmotion check` ([`check`]).
//!
//! ```
//! let report = rational_motion_cli::demo::demo(0.5)?;
//! assert!((report.spherical.t2 - 0.660460240777).abs() < 1e-11);
//! assert!((report.methods.deg6.energy - 422.8687842542).abs() < 1e-6);
//! # Ok::<(), rational_motion::Error>(())
//! ```

#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

pub mod check;
mod commands;
pub mod demo;
mod error;
pub mod logs;
mod output;
mod plot;
mod progress;
mod svg;
mod view;
pub mod writers;

use clap::{Args, Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

use error::CliError;
pub use error::{EXIT_BROKEN_PIPE, EXIT_CHECK_FAILED, EXIT_ERROR};
pub use output::MAX_INPUT_BYTES;

/// Exact rational rigid-body motions through given positions (G¹ Hermite interpolation
/// by rational spline motions of degree six).
#[derive(Debug, Parser)]
#[command(name = "ratmotion", version = env!("RATMOTION_VERSION"), about, long_about = None)]
struct Cli {
    /// What to do.
    #[command(subcommand)]
    command: Command,
    /// Print no summary or note on standard error, only errors, a count of the warnings,
    /// and for `check` the problems and the verdict
    #[arg(long, short, global = true)]
    quiet: bool,
}

/// The translational method.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum MethodArg {
    /// β from the centre's speed along the motion's parametrisation, w of degree 5 (the default: every body point G¹, the most accurate)
    Natural,
    /// (a) given β (default 1), w of degree 5
    Fixed,
    /// (b) w of degree 4, β forced by the 18 interpolation conditions
    Deg4,
    /// (c) w of degree 5, β minimising the stretch/bend energy
    Deg5,
    /// (d) w of degree 6, β and w″(t₂) minimising the energy
    Deg6,
    /// (e) β from the centre's speeds per time unit (given linear velocities, or estimated in time), w of degree 5; needs times (the default does this when positions have times)
    Speeds,
}

/// `--input-format` of `fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum InputFormatArg {
    /// Recognised from the content where it says its format (JSON, a CSV header, TUM's header comment, KITTI's twelve numbers); never guessed
    Auto,
    /// The JSON positions file
    Json,
    /// CSV whose first line names its columns: time, x,y,z, qw,qx,qy,qz (any order) or r00…r22 or e1,e2,e3 (with --euler), and optionally wx,wy,wz, vx,vy,vz, dx,dy,dz; or ROS's `rostopic echo -p` export of a pose topic (field.pose.position.x, …, field.header.stamp)
    Csv,
    /// TUM RGB-D: `timestamp tx ty tz qx qy qz qw` (scalar last), space separated
    Tum,
    /// KITTI odometry: the 3×4 matrix [R|t] row by row, 12 numbers a line; times from --times or --dt
    Kitti,
    /// EuRoC MAV ground truth CSV (`#timestamp, p_RS_R_x [m], …, q_RS_w [], …`; times in nanoseconds)
    Euroc,
}

/// The options of `fit` that say how to read its input.
#[derive(Debug, Args)]
struct ReadArgs {
    /// The format of INPUT
    #[arg(long, value_enum, default_value_t = InputFormatArg::Auto)]
    input_format: InputFormatArg,
    /// Times for a log without them (KITTI's times.txt, a CSV without a time column): one a line, as many as poses
    #[arg(long, value_name = "FILE", conflicts_with = "dt")]
    times: Option<PathBuf>,
    /// Times for a log without them: 0, DT, 2·DT, …
    #[arg(long, value_name = "DT")]
    dt: Option<f64>,
    /// The convention of a CSV's Euler-angle columns e1,e2,e3, as SciPy names it: xyz (about the fixed axes), ZYX (about the moving ones), …
    #[arg(long, value_name = "SEQ", value_parser = logs::EulerSequence::parse)]
    euler: Option<logs::EulerSequence>,
    /// The Euler angles are in degrees (else radians)
    #[arg(long, requires = "euler")]
    degrees: bool,
    /// Drop a pose whose time repeats the previous pose's, keeping the first (else a repeated time is an error naming both lines)
    #[arg(long)]
    drop_repeated_times: bool,
}

/// `--layout` of `fit`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum LayoutArg {
    /// keys, except for the source's case (a rotational velocity at every position, an odd count, or with times any count ≥ 4: an even one gets an auxiliary middle pose in its last interval) and the methods defined on triples (fixed, deg4, deg5, deg6, speeds)
    Auto,
    /// One segment per interval between positions: C² splines on the key times (or on the step sizes without times); any count from 2
    Keys,
    /// The source's layout: segments over three positions, t₂ chosen by the closed form; needs an odd count
    Triples,
}

/// `--format` of `export`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum ExportFormatArg {
    /// Rational Bézier pieces per segment (JSON)
    Json,
    /// One rational B-spline per point (JSON)
    Nurbs,
    /// STEP, ISO 10303-21 (AP214)
    Step,
    /// IGES 5.3, entity 126
    Iges,
}

/// `--format` of `sample`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum SampleFormatArg {
    /// CSV with a header naming the columns
    Csv,
    /// NumPy .npy: one little-endian f64 array, the CSV's columns in order
    Npy,
    /// TUM trajectory: timestamp tx ty tz qx qy qz qw
    Tum,
}

/// `--units` of `export`.
#[derive(Clone, Copy, Debug, PartialEq, Eq, ValueEnum)]
pub(crate) enum UnitArg {
    /// Millimetres
    Mm,
    /// Metres
    M,
}

/// `--frame`.
#[derive(Debug, Clone, Copy, PartialEq, Eq, ValueEnum)]
enum FrameArg {
    /// Each segment in its own frame (origin at its middle centre)
    Local,
    /// The coordinates as given
    Given,
}

#[derive(Debug, Subcommand)]
enum Command {
    /// Run the source's worked example: β and energy of every method for δ = 1/3, 1/2, 2/3
    Demo {
        /// Energy weight δ ∈ [0, 1] for --json and --svg (default 0.5; the table shows 1/3, 1/2, 2/3)
        #[arg(long)]
        delta: Option<f64>,
        /// Print one JSON object for --delta instead of the table
        #[arg(long)]
        json: bool,
        /// Also draw the example's degree-5 motion as an SVG figure
        #[arg(long, value_name = "FILE")]
        svg: Option<PathBuf>,
    },
    /// Fit a motion to the positions of INPUT (JSON, CSV, TUM, KITTI or EuRoC) and write the motion file
    Fit {
        /// The positions: a JSON positions file `{"positions": [{"center": [x,y,z], "rotation": [w,x,y,z], ...}]}`, a CSV whose header names its columns, or a TUM, KITTI or EuRoC log (`-` reads standard input)
        input: PathBuf,
        /// How to read INPUT.
        #[command(flatten)]
        read: ReadArgs,
        /// Translational method
        #[arg(long, value_enum, default_value_t = MethodArg::Natural)]
        method: MethodArg,
        /// With --method fixed: one β > 0 per position, comma separated
        #[arg(long, value_delimiter = ',', allow_hyphen_values = true)]
        beta: Option<Vec<f64>>,
        /// Energy weight δ ∈ [0, 1] (stretch δ, bend 1 − δ)
        #[arg(long, default_value_t = 0.5)]
        delta: f64,
        /// Share one β per position across junctions, so every body point moves G¹ (deg5, deg6)
        #[arg(long)]
        coupled: bool,
        /// Refuse rotations that turn backwards somewhere (inadmissible data), any reversed tangent (β ≤ 0), and a fit with any warning `ratmotion check` fails on (a swing, a turn of nearly 180°), instead of reporting them; nothing is written
        #[arg(long)]
        strict: bool,
        /// The frame each segment is fitted in: `local` (origin at its middle centre: the fit does not depend on the world's origin or axes) or `given` (the coordinates as they are: the source's formulation)
        #[arg(long, value_enum, default_value_t = FrameArg::Local)]
        frame: FrameArg,
        /// How the segments lie over the positions
        #[arg(long, value_enum, default_value_t = LayoutArg::Auto)]
        layout: LayoutArg,
        /// Without times, the key layout's knots are the step sizes √(|ΔC|² + (ρθ)²): the body size ρ (a length) weighs the rotation angle θ against the centre's step (default: the centres' RMS spread)
        #[arg(long, value_name = "LENGTH")]
        body_size: Option<f64>,
        /// Where to write the motion file (`-` for standard output; a file is replaced atomically)
        #[arg(short, long, value_name = "MOTION.json")]
        output: PathBuf,
    },
    /// Approximate a dense log within a tolerance by a motion through few of its samples (the keys, chosen where the motion turns or changes speed); reports the samples it finds to be outliers
    Approximate {
        /// The log: any input `fit` reads (a CSV with a header, TUM, KITTI, EuRoC, a JSON positions file; `-` reads standard input), poses only
        input: PathBuf,
        /// How to read INPUT.
        #[command(flatten)]
        read: ReadArgs,
        /// The tolerance: a length and an angle with their units, e.g. `1mm,0.5deg` (lengths m, cm, mm, um, the log's coordinates being metres; angles deg, rad, mrad), met at every sample's time but the reported outliers
        #[arg(long, value_name = "LENGTH,ANGLE", value_parser = output::parse_tolerance)]
        tolerance: (f64, f64),
        /// Also write a JSON report: the keys (sample indices), the outliers, the largest errors
        #[arg(long, value_name = "REPORT.json")]
        report: Option<PathBuf>,
        /// Where to write the motion file (`-` for standard output; a file is replaced atomically)
        #[arg(short, long, value_name = "MOTION.json")]
        output: PathBuf,
    },
    /// Sample a motion into CSV: u,cx,cy,cz,qw,qx,qy,qz (and px,py,pz with --point); or as NumPy .npy, or TUM lines
    // one of the four ways to choose the rows, named together when none is given
    #[command(group(clap::ArgGroup::new("rows").required(true).args(["per_segment", "dt", "times", "arc_length"])))]
    Sample {
        /// A motion file written by `ratmotion fit` (`-` reads standard input)
        motion: PathBuf,
        /// Rows per segment K: u = j/K for j = 0 … N·K
        #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
        per_segment: Option<u32>,
        /// Sample every DT time units from the first to the last key time (a motion fitted to positions with times); adds a first column `time`
        #[arg(long, value_name = "DT")]
        dt: Option<f64>,
        /// Sample at the times in FILE (`-` reads standard input): one time a line, or a CSV with a header, whose `time` column (else its first) is read as `fit` reads a log's (a unit such as `[ms]` converted, EuRoC's nanoseconds as seconds), so the log a motion was fitted from gives its own times; `#` lines are comments. A motion with times; adds a first column `time`
        #[arg(long, value_name = "FILE")]
        times: Option<PathBuf>,
        /// Sample the centre's path (or the --point's) at equal steps of arc length, and its end; adds a first column `s`, the arc length
        #[arg(long, value_name = "STEP")]
        arc_length: Option<f64>,
        /// Also output the path of this body point
        #[arg(long, value_name = "x,y,z", value_parser = output::parse_point, allow_hyphen_values = true)]
        point: Option<[f64; 3]>,
        /// Add vx,vy,vz (the point's, or the centre's, linear velocity) and wx,wy,wz (the angular velocity in the fixed frame) per time unit with --dt or --times; else per unit of u, as vx_du,…,wz_du
        #[arg(long)]
        velocities: bool,
        /// The output's format: csv (a header naming the columns), npy (NumPy's .npy, one f64 array of the same columns; `numpy.load` reads it) or tum (`timestamp tx ty tz qx qy qz qw`; with --dt or --times)
        #[arg(long, value_enum, default_value_t = SampleFormatArg::Csv)]
        format: SampleFormatArg,
        /// Write the samples here (`-` for standard output, the default; a file is replaced atomically)
        #[arg(short, long, value_name = "OUT.csv")]
        output: Option<PathBuf>,
    },
    /// Check a motion: continuity, G¹ of the centre and of the box corners at every junction, admissibility, β; exit status 0 when it passes, 1 when it does not
    Check {
        /// A motion file written by `ratmotion fit` (`-` reads standard input)
        motion: PathBuf,
        /// Print the report as JSON
        #[arg(long)]
        json: bool,
        /// Body box whose corners are tested for G¹ paths
        #[arg(long = "box", value_name = "x0,y0,z0,x1,y1,z1", value_parser = output::parse_box, allow_hyphen_values = true, default_value = "0,0,0,1,1,1")]
        body_box: [f64; 6],
    },
    /// Export the paths of body points: rational Bézier pieces (json), one NURBS per point (nurbs), STEP or IGES
    Export {
        /// A motion file written by `ratmotion fit` (`-` reads standard input)
        motion: PathBuf,
        /// A body point, in body coordinates (repeat for several points)
        #[arg(long, value_name = "x,y,z", value_parser = output::parse_point, allow_hyphen_values = true, required = true)]
        point: Vec<[f64; 3]>,
        /// What to write: json (Bézier pieces per segment), nurbs (one rational B-spline per point, with the continuity at each knot, and the motion itself), step (ISO 10303-21 AP214), iges (entity 126)
        #[arg(long, value_enum, default_value_t = ExportFormatArg::Json)]
        format: ExportFormatArg,
        /// The length unit of the coordinates, written into STEP and IGES files (and recorded in JSON)
        #[arg(long, value_enum, default_value_t = UnitArg::Mm)]
        units: UnitArg,
        /// Write here (`-` for standard output, the default; a file is replaced atomically)
        #[arg(short, long, value_name = "FILE")]
        output: Option<PathBuf>,
    },
    /// Draw a motion as an SVG figure: boxes at the data and between, and the centre path
    Plot {
        /// A motion file written by `ratmotion fit` (`-` reads standard input)
        motion: PathBuf,
        /// Where to write the SVG (`-` for standard output; a file is replaced atomically)
        #[arg(short, long, value_name = "FIG.svg")]
        output: PathBuf,
        /// Intermediate boxes per segment (at most 100)
        #[arg(long, default_value_t = 3, value_parser = clap::value_parser!(u16).range(0..=100))]
        boxes_per_segment: u16,
        /// The view: azimuth about the vertical z axis and elevation above the x–y plane, in degrees
        #[arg(long, value_name = "azimuth,elevation", value_parser = output::parse_view, allow_hyphen_values = true, default_value = "35,25")]
        view: [f64; 2],
        /// The box's size along its x, y, z axes (default: 12 % of the centre path's extent)
        #[arg(long = "box", value_name = "x,y,z", value_parser = output::parse_box_size)]
        body_box: Option<[f64; 3]>,
        /// A body point whose path is drawn (repeat for several)
        #[arg(long, value_name = "x,y,z", value_parser = output::parse_point, allow_hyphen_values = true)]
        point: Vec<[f64; 3]>,
    },
    /// Write an interactive 3-D viewer of a motion: one self-contained HTML file (orbit, zoom, a slider and play for u)
    View {
        /// A motion file written by `ratmotion fit` (`-` reads standard input)
        motion: PathBuf,
        /// Where to write the HTML (`-` for standard output; a file is replaced atomically)
        #[arg(short, long, value_name = "VIEW.html")]
        output: PathBuf,
        /// The body box's size along its x, y, z axes (default: 12 % of the centre path's extent)
        #[arg(long = "box", value_name = "x,y,z", value_parser = output::parse_box_size)]
        body_box: Option<[f64; 3]>,
        /// A body point whose path is drawn (repeat for several)
        #[arg(long, value_name = "x,y,z", value_parser = output::parse_point, allow_hyphen_values = true)]
        point: Vec<[f64; 3]>,
    },
}

/// The command line's definition (every command, option and help text), for tools that
/// render it: `cargo xtask man` writes the man page and the shell completions from it.
pub fn command() -> clap::Command {
    <Cli as clap::CommandFactory>::command()
}

/// Runs `ratmotion` with the process's arguments: what the binary's `main` does. Never
/// panics on a closed or full standard stream: a closed standard output ends the command
/// with [`EXIT_BROKEN_PIPE`], a standard error that cannot be written loses its message but
/// not the exit status.
pub fn main() -> ExitCode {
    use std::io::Write as _;
    output::install_signal_handlers();
    let cli = match Cli::try_parse() {
        Ok(cli) => cli,
        Err(e) => {
            // --help and --version go to standard output, usage errors to standard error
            let _ = e.print();
            return ExitCode::from(u8::try_from(e.exit_code()).unwrap_or(EXIT_ERROR));
        }
    };
    output::set_quiet(cli.quiet);
    match commands::run(cli.command) {
        Ok(Outcome::Done) => ExitCode::SUCCESS,
        Ok(Outcome::CheckFailed) => ExitCode::from(EXIT_CHECK_FAILED),
        Err(CliError::BrokenPipe) => {
            output::cleanup();
            ExitCode::from(EXIT_BROKEN_PIPE)
        }
        Err(e) => {
            output::cleanup();
            let _ = writeln!(std::io::stderr(), "error: {e}");
            ExitCode::from(EXIT_ERROR)
        }
    }
}

/// How a command ended without an error.
pub(crate) enum Outcome {
    /// It did its job.
    Done,
    /// `check` ran, and the motion does not pass.
    CheckFailed,
}
