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
mod output;
mod plot;

use clap::{Parser, Subcommand, ValueEnum};
use std::path::PathBuf;
use std::process::ExitCode;

/// Exact rational rigid-body motions through given positions (G¹ Hermite interpolation
/// by rational spline motions of degree six).
#[derive(Debug, Parser)]
#[command(name = "ratmotion", version, about, long_about = None)]
struct Cli {
    /// What to do.
    #[command(subcommand)]
    command: Command,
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
        /// Energy weight δ ∈ [0, 1] for --json (the table shows 1/3, 1/2, 2/3)
        #[arg(long, default_value_t = 0.5)]
        delta: f64,
        /// Print one JSON object for --delta instead of the table
        #[arg(long)]
        json: bool,
        /// Also draw the example's degree-5 motion as an SVG figure
        #[arg(long, value_name = "FILE")]
        svg: Option<PathBuf>,
    },
    /// Fit a motion to the positions of INPUT.json and write the motion file
    Fit {
        /// Input positions as JSON: `{"positions": [{"center": [x,y,z], "rotation": [w,x,y,z], ...}]}`
        input: PathBuf,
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
        /// Refuse rotations that turn backwards somewhere (inadmissible data) and any reversed tangent (β ≤ 0) instead of reporting them
        #[arg(long)]
        strict: bool,
        /// The frame each segment is fitted in: `local` (origin at its middle centre: the fit does not depend on the world's origin or axes) or `given` (the coordinates as they are: the source's formulation)
        #[arg(long, value_enum, default_value_t = FrameArg::Local)]
        frame: FrameArg,
        /// Where to write the motion file (written atomically)
        #[arg(short, long, value_name = "MOTION.json")]
        output: PathBuf,
    },
    /// Sample a motion into CSV: u,cx,cy,cz,qw,qx,qy,qz (and px,py,pz with --point)
    Sample {
        /// A motion file written by `ratmotion fit`
        motion: PathBuf,
        /// Rows per segment K: u = j/K for j = 0 … N·K
        #[arg(long, value_name = "K", value_parser = clap::value_parser!(u32).range(1..))]
        per_segment: u32,
        /// Also output the path of this body point
        #[arg(long, value_name = "x,y,z", value_parser = output::parse_point, allow_hyphen_values = true)]
        point: Option<[f64; 3]>,
        /// Write the CSV here (atomically) instead of standard output
        #[arg(short, long, value_name = "OUT.csv")]
        output: Option<PathBuf>,
    },
    /// Check a motion: admissibility, β flags and G¹ diagnostics per junction
    Check {
        /// A motion file written by `ratmotion fit`
        motion: PathBuf,
        /// Print the report as JSON
        #[arg(long)]
        json: bool,
        /// Body box whose corners are tested for G¹ paths
        #[arg(long = "box", value_name = "x0,y0,z0,x1,y1,z1", value_parser = output::parse_box, allow_hyphen_values = true, default_value = "0,0,0,1,1,1")]
        body_box: [f64; 6],
    },
    /// Export the path of a body point as rational Bézier segments of degree six (JSON)
    Export {
        /// A motion file written by `ratmotion fit`
        motion: PathBuf,
        /// The body point, in body coordinates
        #[arg(long, value_name = "x,y,z", value_parser = output::parse_point, allow_hyphen_values = true)]
        point: [f64; 3],
        /// Write the JSON here (atomically) instead of standard output
        #[arg(short, long, value_name = "OUT.json")]
        output: Option<PathBuf>,
    },
    /// Draw a motion as an SVG figure: boxes at the data and between, and the centre path
    Plot {
        /// A motion file written by `ratmotion fit`
        motion: PathBuf,
        /// Where to write the SVG (atomically)
        #[arg(short, long, value_name = "FIG.svg")]
        output: PathBuf,
        /// Intermediate boxes per segment
        #[arg(long, default_value_t = 3)]
        boxes_per_segment: usize,
    },
}

/// Runs `ratmotion` with the process's arguments: what the binary's `main` does.
pub fn main() -> ExitCode {
    let cli = Cli::parse();
    match commands::run(cli.command) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("error: {e}");
            ExitCode::FAILURE
        }
    }
}
