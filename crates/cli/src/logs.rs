//! Reading recorded logs: the positions of a fit from the files recorders write
//! ([maths §13](rational_motion::maths#logs)).
//!
//! Besides the JSON positions file ([`rational_motion::format`]), `ratmotion fit` reads:
//!
//! | format  | a line                                   | rotation                  | time                      |
//! |---------|------------------------------------------|---------------------------|---------------------------|
//! | `csv`   | the columns its header names             | `qw,qx,qy,qz` (any order), `r00`…`r22`, or `e1,e2,e3` with `--euler` | a `time` column, `--dt` or `--times` |
//! | `tum`   | `timestamp tx ty tz qx qy qz qw`         | scalar last               | the first number          |
//! | `kitti` | `r00 r01 r02 tx r10 r11 r12 ty r20 r21 r22 tz` | the matrix, to the nearest rotation | `--dt` or `--times` (else none) |
//! | `euroc` | `#timestamp, p_RS_R_x [m],…,q_RS_w [],…` (or `#timestamp [ns],…`) | named, scalar first | nanoseconds (integers where the header names no unit), read as seconds |
//! | `csv` from ROS | `%time,field.header.stamp,…,field.pose.position.x,…,field.pose.orientation.w` (`rostopic echo -p`) | named | `header.stamp` (else `%time`), integer nanoseconds |
//!
//! **The format is never guessed.** [`recognise`] names it from the content only where the
//! content says it: `{` starts JSON, a header naming columns makes a CSV (EuRoC's names make
//! it EuRoC), TUM's own comment line `# timestamp tx ty tz qx qy qz qw` makes TUM, and twelve
//! numbers a line are KITTI's matrix. Eight numbers a line without a header are refused
//! ([`LogError::AmbiguousOrder`]): `t x y z qx qy qz qw` (TUM, SciPy's and ROS's order) and
//! `t x y z qw qx qy qz` cannot be told apart, and reading one as the other turns every
//! rotation wrong without a warning.
//!
//! CSV columns (names are case-insensitive; a unit in brackets, `time [ns]`, is read):
//! `time` (or `t`, `timestamp`; `[ns]`, `[us]`, `[ms]` are converted to seconds), the centre
//! `x,y,z` (or `cx,cy,cz`, `tx,ty,tz`), one rotation — the quaternion `qw,qx,qy,qz`, the
//! matrix `r00,r01,…,r22` (row `i`, column `j`), or the Euler angles `e1,e2,e3` in the order
//! of `--euler SEQ` (SciPy's names: `xyz` about the fixed axes, `XYZ` about the moving ones;
//! radians, or degrees with `--degrees`) — and optionally the angular velocity in the fixed
//! frame `wx,wy,wz`, the centre's velocity per time unit `vx,vy,vz` and its tangent per unit
//! of parameter `dx,dy,dz`. The columns `u` and `s` of `ratmotion sample` are read over, so a
//! sampled CSV fits again, and so is a first column without a name (the index pandas'
//! `to_csv` writes) and a last one (a comma ending every line); any other name is refused,
//! naming the ones known, and a column without a name between others is refused by its
//! number.
//!
//! A ROS export (`rostopic echo -p TOPIC > file.csv`; its header names `%time` or `field.…`)
//! is read by its fields' paths: a PoseStamped's `field.pose.position.x` and
//! `field.pose.orientation.w`, an Odometry's `field.pose.pose.…`, a TransformStamped's
//! `field.transform.translation.…` and `….rotation.…`. The time is the measurement's
//! `header.stamp` (the recorder's receipt time `%time` only without it), nanoseconds written
//! as integers; a stamp with a fraction is refused unless the header names its unit. An
//! Odometry's twist (in the child frame, not the fixed one), the covariances and the header's
//! sequence and frame names are not read.
//!
//! Times must increase: a repeated time (a recorder writing one frame twice is common) is
//! an error naming both lines, or, with [`LogOptions::drop_repeated_times`], the later line
//! is dropped and counted.

use rational_motion::Position;
use rational_motion::nalgebra::{Matrix3, Quaternion, Rotation3, UnitQuaternion, Vector3};

/// A log's format.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InputFormat {
    /// The JSON positions file ([`rational_motion::format`]).
    Json,
    /// CSV with a header naming its columns.
    Csv,
    /// TUM RGB-D: `timestamp tx ty tz qx qy qz qw`, space separated.
    Tum,
    /// KITTI odometry: the 3×4 matrix `[R|t]`, row by row, twelve numbers a line.
    Kitti,
    /// EuRoC MAV ground truth (`state_groundtruth_estimate0/data.csv`, `vicon0/data.csv`).
    Euroc,
}

impl InputFormat {
    /// The format's name in a message: `CSV`, `TUM`, `KITTI`, `EuRoC`, `JSON`.
    pub fn label(self) -> &'static str {
        match self {
            InputFormat::Json => "JSON",
            InputFormat::Csv => "CSV",
            InputFormat::Tum => "TUM",
            InputFormat::Kitti => "KITTI",
            InputFormat::Euroc => "EuRoC",
        }
    }

    /// The name `--input-format` takes.
    pub fn name(self) -> &'static str {
        match self {
            InputFormat::Json => "json",
            InputFormat::Csv => "csv",
            InputFormat::Tum => "tum",
            InputFormat::Kitti => "kitti",
            InputFormat::Euroc => "euroc",
        }
    }
}

/// An Euler-angle convention, as SciPy's `Rotation.from_euler` names it: three axes,
/// lower case for rotations about the fixed axes (extrinsic), upper case about the moving
/// ones (intrinsic).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct EulerSequence {
    axes: [usize; 3],
    intrinsic: bool,
}

impl EulerSequence {
    /// Parses `xyz`, `ZYX`, `zxz`, …: three of `x`, `y`, `z`, no two neighbours equal, all
    /// lower or all upper case.
    ///
    /// # Errors
    /// A message saying what is wrong and what is accepted.
    pub fn parse(text: &str) -> Result<Self, String> {
        let bad = || {
            format!(
                "--euler {text:?}: give three axes as SciPy names them, e.g. xyz (about the fixed axes) or ZYX (about the moving ones); no axis twice in a row"
            )
        };
        let chars: Vec<char> = text.chars().collect();
        if chars.len() != 3 {
            return Err(bad());
        }
        let intrinsic = chars.iter().all(char::is_ascii_uppercase);
        if !intrinsic && !chars.iter().all(char::is_ascii_lowercase) {
            return Err(bad());
        }
        let mut axes = [0; 3];
        for (a, c) in axes.iter_mut().zip(&chars) {
            *a = match c.to_ascii_lowercase() {
                'x' => 0,
                'y' => 1,
                'z' => 2,
                _ => return Err(bad()),
            };
        }
        if axes[0] == axes[1] || axes[1] == axes[2] {
            return Err(bad());
        }
        Ok(Self { axes, intrinsic })
    }

    /// The rotation of the angles (radians), in the sequence's order: about the fixed axes
    /// $R = R_3 R_2 R_1$, about the moving ones $R = R_1 R_2 R_3$ ([maths (L2)](rational_motion::maths#eq-l2)).
    pub fn rotation(self, angles: [f64; 3]) -> UnitQuaternion<f64> {
        let turn =
            |k: usize| UnitQuaternion::from_axis_angle(&Vector3::ith_axis(self.axes[k]), angles[k]);
        if self.intrinsic {
            turn(0) * turn(1) * turn(2)
        } else {
            turn(2) * turn(1) * turn(0)
        }
    }
}

/// Times given for a log without its own.
#[derive(Debug, Clone, PartialEq)]
pub enum GivenTimes {
    /// One time per pose, in order (KITTI's `times.txt`).
    List(Vec<f64>),
    /// A step Δt: the poses at $0, Δt, 2Δt, …$
    Step(f64),
}

/// How to read a log.
#[derive(Debug, Clone, PartialEq)]
#[non_exhaustive]
pub struct LogOptions {
    /// The format; `None` recognises it from the content ([`recognise`]).
    ///
    /// Default value: `None`.
    pub format: Option<InputFormat>,
    /// The convention of a CSV's `e1,e2,e3` columns.
    ///
    /// Default value: `None` (a CSV with Euler angles is refused without it).
    pub euler: Option<EulerSequence>,
    /// Euler angles in degrees rather than radians.
    ///
    /// Default value: `false`.
    pub degrees: bool,
    /// Times for a log without them (KITTI, a CSV without a time column).
    ///
    /// Default value: `None`.
    pub times: Option<GivenTimes>,
    /// Drop a line whose time equals the previous line's (keeping the first), instead of
    /// refusing the log.
    ///
    /// Default value: `false`.
    pub drop_repeated_times: bool,
}

impl LogOptions {
    /// The default options.
    pub const DEFAULT: Self = Self {
        format: None,
        euler: None,
        degrees: false,
        times: None,
        drop_repeated_times: false,
    };

    /// With a format (instead of recognising it).
    #[must_use]
    pub fn with_format(mut self, format: InputFormat) -> Self {
        self.format = Some(format);
        self
    }

    /// With the convention of Euler-angle columns, in radians or degrees.
    #[must_use]
    pub fn with_euler(mut self, sequence: EulerSequence, degrees: bool) -> Self {
        self.euler = Some(sequence);
        self.degrees = degrees;
        self
    }

    /// With times for a log without them: one per pose, in order.
    #[must_use]
    pub fn with_times(mut self, times: Vec<f64>) -> Self {
        self.times = Some(GivenTimes::List(times));
        self
    }

    /// With times for a log without them: $0, Δt, 2Δt, …$
    #[must_use]
    pub fn with_time_step(mut self, dt: f64) -> Self {
        self.times = Some(GivenTimes::Step(dt));
        self
    }

    /// Dropping repeated times instead of refusing them.
    #[must_use]
    pub fn with_drop_repeated_times(mut self, drop: bool) -> Self {
        self.drop_repeated_times = drop;
        self
    }
}

impl Default for LogOptions {
    fn default() -> Self {
        Self::DEFAULT
    }
}

/// A log read: its positions, its format and how many lines were dropped as repeats.
#[derive(Debug, Clone, PartialEq)]
pub struct Log {
    /// The positions, in the log's order.
    pub positions: Vec<Position>,
    /// The format read.
    pub format: InputFormat,
    /// Lines dropped because their time repeated the previous one's.
    pub dropped_repeats: usize,
}

/// Why a log could not be read. Lines count from 1.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum LogError {
    /// The content does not say its format.
    #[error(
        "cannot tell the file's format: {reason}; give --input-format json, csv, tum, kitti or euroc"
    )]
    Unrecognised {
        /// What was seen.
        reason: String,
    },
    /// Eight numbers a line and no header: the quaternion's order is unknown.
    #[error(
        "line {line}: eight numbers a line and no header naming them: the quaternion's order cannot be told. If it is TUM (`timestamp tx ty tz qx qy qz qw`, scalar last) give --input-format tum; otherwise add a CSV header such as `time,x,y,z,qw,qx,qy,qz` (or `...,qx,qy,qz,qw`) and give --input-format csv"
    )]
    AmbiguousOrder {
        /// The first data line.
        line: usize,
    },
    /// A CSV header that does not name one centre and one rotation, or names a column
    /// not known.
    #[error("line {line}: {reason}")]
    Header {
        /// The header's line.
        line: usize,
        /// What is wrong and what to do.
        reason: String,
    },
    /// A line that does not read.
    #[error("line {line}: {reason}")]
    Line {
        /// The line.
        line: usize,
        /// What is wrong.
        reason: String,
    },
    /// Two consecutive lines with one time.
    #[error(
        "lines {first} and {second} both have time {time}: fix the log, or drop the later line of each repeat with --drop-repeated-times"
    )]
    RepeatedTime {
        /// The earlier line.
        first: usize,
        /// The later line.
        second: usize,
        /// The time.
        time: f64,
    },
    /// A time before the previous line's.
    #[error(
        "line {second}: time {time} is before line {first}'s {previous}: the times must increase"
    )]
    TimeBackwards {
        /// The earlier line.
        first: usize,
        /// The later line.
        second: usize,
        /// The earlier line's time.
        previous: f64,
        /// The later line's time.
        time: f64,
    },
    /// Times given for a log that has its own, or as many as the log has not.
    #[error("{0}")]
    Times(String),
    /// The JSON positions file did not read.
    #[error(transparent)]
    Json(#[from] rational_motion::Error),
}

/// One data line: its number and its fields.
struct Line<'a> {
    number: usize,
    /// The line, trimmed.
    text: &'a str,
    fields: Vec<&'a str>,
}

/// The lines that are not blank, with their numbers; `#` lines are comments.
fn data_lines(text: &str, separator: fn(&str) -> Vec<&str>) -> impl Iterator<Item = Line<'_>> {
    text.lines().enumerate().filter_map(move |(i, line)| {
        let line = line.trim();
        (!line.is_empty() && !line.starts_with('#')).then(|| Line {
            number: i + 1,
            text: line,
            fields: separator(line),
        })
    })
}

fn by_comma(line: &str) -> Vec<&str> {
    line.split(',').map(str::trim).collect()
}

fn by_space(line: &str) -> Vec<&str> {
    line.split_whitespace().collect()
}

fn is_number(field: &str) -> bool {
    field.parse::<f64>().is_ok()
}

/// TUM's own header comment, as its ground-truth files write it.
const TUM_HEADER: [&str; 8] = ["timestamp", "tx", "ty", "tz", "qx", "qy", "qz", "qw"];

/// The line of a CSV header: the last comment or first line before the data whose
/// comma-separated fields are all names (EuRoC writes it as a comment, `#timestamp,…`).
fn csv_header(text: &str) -> Option<(usize, Vec<String>)> {
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() {
            continue;
        }
        let body = line.strip_prefix('#').unwrap_or(line);
        let fields = by_comma(body);
        // names, not numbers: at least four that name a letter, and empty ones (the unnamed
        // index column pandas' `to_csv` writes first, a trailing comma last, a gap between),
        // which `layout` reads over or refuses by position
        let names = |f: &&str| !is_number(f) && f.chars().any(char::is_alphabetic);
        let named = fields.iter().filter(|f| names(f)).count();
        if named >= 4 && fields.iter().all(|f| f.is_empty() || names(f)) {
            return Some((i + 1, fields.iter().map(|f| (*f).to_string()).collect()));
        }
        if !line.starts_with('#') {
            return None;
        }
    }
    None
}

/// The format a log's content names, or why it names none ([module docs](self)).
///
/// # Errors
/// [`LogError::AmbiguousOrder`] for eight numbers a line without a header,
/// [`LogError::Unrecognised`] otherwise.
pub fn recognise(text: &str) -> Result<InputFormat, LogError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let trimmed = text.trim_start();
    // a JSON object, or a bare JSON array (which the JSON reader refuses, saying how to
    // wrap it)
    if trimmed.starts_with('{') || trimmed.starts_with('[') {
        return Ok(InputFormat::Json);
    }
    if let Some((_, names)) = csv_header(text) {
        let euroc = is_euroc(&names);
        return Ok(if euroc {
            InputFormat::Euroc
        } else {
            InputFormat::Csv
        });
    }
    let tum_header = text
        .lines()
        .map(str::trim)
        .take_while(|l| l.is_empty() || l.starts_with('#'))
        .any(|l| {
            let words: Vec<String> = l
                .trim_start_matches('#')
                .split_whitespace()
                .map(str::to_lowercase)
                .collect();
            words == TUM_HEADER
        });
    let Some(first) = data_lines(text, by_space).next() else {
        return Err(LogError::Unrecognised {
            reason: "it holds no data line".into(),
        });
    };
    let numbers = first.fields.len();
    if tum_header && numbers == 8 {
        return Ok(InputFormat::Tum);
    }
    if !first.fields.iter().all(|f| is_number(f)) {
        // numbers between commas with no header: a CSV that lost its names (or a TUM or
        // KITTI file written with commas), whose columns only names can tell
        let commas = by_comma(first.text);
        if commas.len() > 1 && commas.iter().all(|f| is_number(f)) {
            return Err(LogError::Unrecognised {
                reason: format!(
                    "line {} holds {} comma-separated numbers, but no header line names the columns: add one, such as `time,x,y,z,qx,qy,qz,qw` (the quaternion's order is read from the names; TUM and KITTI files separate their numbers by spaces)",
                    first.number,
                    commas.len()
                ),
            });
        }
        return Err(LogError::Unrecognised {
            reason: format!(
                "line {} is neither numbers nor a CSV header naming the columns (comma separated)",
                first.number
            ),
        });
    }
    match numbers {
        12 => Ok(InputFormat::Kitti),
        8 => Err(LogError::AmbiguousOrder { line: first.number }),
        n => Err(LogError::Unrecognised {
            reason: format!(
                "line {} has {n} numbers and there is no header naming them (TUM has 8, KITTI 12)",
                first.number
            ),
        }),
    }
}

/// Reads the positions of a log.
///
/// # Errors
/// A [`LogError`] naming the line and what to do.
pub fn read_log(text: &str, options: &LogOptions) -> Result<Log, LogError> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let format = match options.format {
        Some(f) => f,
        None => recognise(text)?,
    };
    let rows = match format {
        InputFormat::Json => {
            let positions = rational_motion::format::positions_from_json(text)?;
            if options.times.is_some() {
                return Err(LogError::Times(
                    "--times and --dt are for logs without times; a JSON positions file gives each position's `time`".into(),
                ));
            }
            return Ok(Log {
                positions,
                format,
                dropped_repeats: 0,
            });
        }
        InputFormat::Tum => read_tum(text)?,
        InputFormat::Kitti => read_kitti(text)?,
        InputFormat::Csv | InputFormat::Euroc => read_csv(text, options)?,
    };
    finish(rows, format, options)
}

/// A row read: its line, its time (if the log has times) and its position.
struct Row {
    line: usize,
    time: Option<f64>,
    position: Position,
}

fn number(line: usize, field: &str, what: &str) -> Result<f64, LogError> {
    let x: f64 = field.parse().map_err(|_| LogError::Line {
        line,
        reason: format!("{what}: {:?} is not a number", crate::error::shorten(field)),
    })?;
    if x.is_finite() {
        Ok(x)
    } else {
        Err(LogError::Line {
            line,
            reason: format!("{what} is {x}: give a finite number"),
        })
    }
}

fn numbers<const N: usize>(l: &Line<'_>, what: &str) -> Result<[f64; N], LogError> {
    if l.fields.len() != N {
        return Err(LogError::Line {
            line: l.number,
            reason: format!("{} numbers where {what} has {N}", l.fields.len()),
        });
    }
    let mut out = [0.0; N];
    for (o, f) in out.iter_mut().zip(&l.fields) {
        *o = number(l.number, f, what)?;
    }
    Ok(out)
}

fn read_tum(text: &str) -> Result<Vec<Row>, LogError> {
    data_lines(text, by_space)
        .map(|l| {
            let [t, x, y, z, qx, qy, qz, qw] =
                numbers::<8>(&l, "a TUM line (timestamp tx ty tz qx qy qz qw)")?;
            Ok(Row {
                line: l.number,
                time: Some(t),
                position: Position::from_quaternion(
                    Vector3::new(x, y, z),
                    Quaternion::new(qw, qx, qy, qz),
                ),
            })
        })
        .collect()
}

/// The rotation nearest a matrix read from a file ([maths (L1)](rational_motion::maths#eq-l1)),
/// refused when the matrix is far from one (an RᵀR off the identity by more than
/// [`MATRIX_TOLERANCE`], or a reflection).
fn matrix_rotation(line: usize, m: Matrix3<f64>) -> Result<UnitQuaternion<f64>, LogError> {
    let off = (m.transpose() * m - Matrix3::identity()).norm();
    let det = m.determinant();
    if !(off <= MATRIX_TOLERANCE && det > 0.0) {
        return Err(LogError::Line {
            line,
            reason: format!(
                "the matrix is not a rotation (|RᵀR − I| = {off:.2e}, det = {det:.6}); give a rotation matrix, row by row"
            ),
        });
    }
    // Shepperd's formulas give the quaternion of an exact rotation; Müller's iteration from
    // there gives the nearest rotation of a rounded one (1e-15: f64's rounding of a unit
    // quaternion; 100 iterations: it converges in a handful from so close a start)
    let guess = UnitQuaternion::new_normalize(
        *UnitQuaternion::from_rotation_matrix(&Rotation3::from_matrix_unchecked(m)).quaternion(),
    );
    Ok(UnitQuaternion::from_matrix_eps(&m, 1e-15, 100, guess))
}

/// How far from orthogonal a matrix in a file may be, $|R^T R - I|_F$: files round their
/// matrices (KITTI to six or seven digits, about $10^{-6}$ off); a matrix $10^{-3}$ off is
/// not a rounded rotation.
pub const MATRIX_TOLERANCE: f64 = 1e-3;

fn read_kitti(text: &str) -> Result<Vec<Row>, LogError> {
    data_lines(text, by_space)
        .map(|l| {
            let v = numbers::<12>(&l, "a KITTI line (the 3×4 matrix [R|t], row by row)")?;
            let m = Matrix3::new(v[0], v[1], v[2], v[4], v[5], v[6], v[8], v[9], v[10]);
            let q = matrix_rotation(l.number, m)?;
            Ok(Row {
                line: l.number,
                time: None,
                position: Position::new(Vector3::new(v[3], v[7], v[11]), q),
            })
        })
        .collect()
}

/// A column's name (lower case, without `#` and a unit in brackets) and its unit.
fn column_name(field: &str) -> (String, String) {
    let field = field.trim().trim_start_matches('#').trim();
    let (name, unit) = match field.find('[') {
        Some(i) => (&field[..i], field[i + 1..].trim_end_matches(']').trim()),
        None => (field, ""),
    };
    (name.trim().to_lowercase(), unit.to_string())
}

/// Whether a CSV header is EuRoC's (it names `p_RS_R_x`, the ground truth's position).
fn is_euroc(names: &[String]) -> bool {
    names.iter().any(|n| column_name(n).0 == "p_rs_r_x")
}

/// Whether a CSV header is ROS's `rostopic echo -p` export (`%time`, `field.…`).
fn is_ros(names: &[String]) -> bool {
    names.iter().any(|n| {
        let name = column_name(n).0;
        name == "%time" || name.starts_with("field.")
    })
}

/// Whether a ROS export's header names the measurement's `header.stamp`, which is then its
/// time rather than the recorder's receipt time `%time`.
fn ros_stamped(names: &[String]) -> bool {
    is_ros(names)
        && names
            .iter()
            .any(|n| column_name(n).0.ends_with("header.stamp"))
}

/// What a CSV column holds.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum Column {
    Time,
    Center(usize),
    /// A quaternion component: 0 for w, 1–3 for x, y, z.
    Quaternion(usize),
    Matrix(usize, usize),
    Euler(usize),
    AngularVelocity(usize),
    LinearVelocity(usize),
    Tangent(usize),
    Ignored,
}

const KNOWN_COLUMNS: &str = "time, x,y,z (or cx,cy,cz, tx,ty,tz), qw,qx,qy,qz, r00…r22, e1,e2,e3, wx,wy,wz, vx,vy,vz, dx,dy,dz, u, s";

fn column(name: &str, euroc: bool, ros: bool) -> Option<Column> {
    let axis = |c: &str| match c {
        "x" => Some(0),
        "y" => Some(1),
        "z" => Some(2),
        _ => None,
    };
    if ros {
        // ROS's `rostopic echo -p` export: a message's fields by their paths (a
        // PoseStamped's `field.pose.position.x`, an Odometry's `field.pose.pose.…`, a
        // TransformStamped's `field.transform.translation.x`); the twist (in the child
        // frame, not the fixed one), the covariances and the header's other fields are not
        // read. `%time`, the recorder's receipt time, is read only without `header.stamp`.
        let mut parts = name.rsplit('.');
        let (last, parent) = (parts.next().unwrap_or(""), parts.next().unwrap_or(""));
        match parent {
            "position" | "translation" => return axis(last).map(Column::Center),
            "orientation" | "rotation" if last == "w" => return Some(Column::Quaternion(0)),
            "orientation" | "rotation" => return axis(last).map(|k| Column::Quaternion(k + 1)),
            _ => {}
        }
        if name == "%time" || name.ends_with("header.stamp") {
            return Some(Column::Time);
        }
        if name.ends_with("header.seq")
            || name.ends_with("frame_id")
            || name.contains("covariance")
            || name.contains("twist")
        {
            return Some(Column::Ignored);
        }
    }
    if euroc {
        // EuRoC's ground truth: position, orientation, and the estimator's velocity and
        // biases, which are not read (they are an estimate, not a measurement)
        if let Some(a) = name.strip_prefix("p_rs_r_") {
            return axis(a).map(Column::Center);
        }
        if let Some(a) = name.strip_prefix("q_rs_") {
            return if a == "w" {
                Some(Column::Quaternion(0))
            } else {
                axis(a).map(|k| Column::Quaternion(k + 1))
            };
        }
        if name.starts_with("v_rs_r_")
            || name.starts_with("b_w_rs_s_")
            || name.starts_with("b_a_rs_s_")
        {
            return Some(Column::Ignored);
        }
    }
    Some(match name {
        "time" | "t" | "timestamp" => Column::Time,
        "u" | "s" => Column::Ignored,
        "qw" => Column::Quaternion(0),
        _ => {
            let mut chars = name.chars();
            let tail = chars.next_back().map(String::from).unwrap_or_default();
            let head = chars.as_str();
            if let Some(a) = axis(&tail) {
                match head {
                    "" | "c" | "t" => Column::Center(a),
                    "q" => Column::Quaternion(a + 1),
                    "w" => Column::AngularVelocity(a),
                    "v" => Column::LinearVelocity(a),
                    "d" => Column::Tangent(a),
                    _ => return None,
                }
            } else if let Some(k) = name.strip_prefix('e').and_then(|k| k.parse::<usize>().ok()) {
                if (1..=3).contains(&k) {
                    Column::Euler(k - 1)
                } else {
                    return None;
                }
            } else if let Some(ij) = name.strip_prefix('r') {
                let d: Vec<usize> = ij
                    .chars()
                    .filter_map(|c| c.to_digit(10))
                    .map(|d| d as usize)
                    .collect();
                if ij.len() == 2 && d.len() == 2 && d[0] < 3 && d[1] < 3 {
                    Column::Matrix(d[0], d[1])
                } else {
                    return None;
                }
            } else {
                return None;
            }
        }
    })
}

/// The unit of a time column, from its bracketed unit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
enum TimeUnit {
    Seconds,
    Milliseconds,
    Microseconds,
    Nanoseconds,
    /// The times of a header that names no unit but whose format fixes nanoseconds
    /// (EuRoC's ground truth, ROS's stamps): integers only, since a time with a fraction is
    /// some other tool's seconds, which the header does not say.
    IntegerNanoseconds,
}

impl TimeUnit {
    /// The unit of a time column whose header writes `unit` in brackets (or nothing), in a
    /// format that fixes nanoseconds where no unit is named (`fixed`: EuRoC's times and ROS's
    /// stamps, integers of nanoseconds; EuRoC's ground truth says so nowhere,
    /// `#timestamp, p_RS_R_x [m], …`, only its sensors' files write `#timestamp [ns]`).
    fn of_column(line: usize, unit: &str, fixed: bool) -> Result<Self, LogError> {
        if fixed && unit.is_empty() {
            Ok(TimeUnit::IntegerNanoseconds)
        } else {
            TimeUnit::parse(line, unit)
        }
    }

    fn parse(line: usize, unit: &str) -> Result<Self, LogError> {
        Ok(match unit {
            "" | "s" => TimeUnit::Seconds,
            "ms" => TimeUnit::Milliseconds,
            "us" | "µs" => TimeUnit::Microseconds,
            "ns" => TimeUnit::Nanoseconds,
            other => {
                return Err(LogError::Header {
                    line,
                    reason: format!("time unit [{other}] not known: give s, ms, us or ns"),
                });
            }
        })
    }

    /// A time field in seconds. Nanoseconds written as integers (EuRoC's 19 digits are
    /// beyond f64's 16) are split into seconds and the fraction before converting.
    fn seconds(self, line: usize, field: &str) -> Result<f64, LogError> {
        if self == TimeUnit::IntegerNanoseconds && field.parse::<u64>().is_err() {
            return Err(LogError::Line {
                line,
                reason: integer_nanoseconds_refused(field),
            });
        }
        // (`number` refuses every field `seconds_of` does, with the reader's message for
        // what is not a finite number)
        self.seconds_of(field)
            .map_or_else(|| number(line, field, "the time"), Ok)
    }

    /// [`TimeUnit::seconds`] without the message: `None` where the field is not a finite
    /// number.
    fn seconds_of(self, field: &str) -> Option<f64> {
        if matches!(self, TimeUnit::Nanoseconds | TimeUnit::IntegerNanoseconds)
            && let Ok(ns) = field.parse::<u64>()
        {
            return Some((ns / 1_000_000_000) as f64 + (ns % 1_000_000_000) as f64 * 1e-9);
        }
        let scale = match self {
            TimeUnit::Seconds => 1.0,
            TimeUnit::Milliseconds => 1e-3,
            TimeUnit::Microseconds => 1e-6,
            TimeUnit::Nanoseconds => 1e-9,
            TimeUnit::IntegerNanoseconds => return None,
        };
        field
            .parse::<f64>()
            .ok()
            .filter(|t| t.is_finite())
            .map(|t| t * scale)
    }
}

/// Why a time that is not an integer of nanoseconds is refused where the format fixes them.
fn integer_nanoseconds_refused(field: &str) -> String {
    format!(
        "the time {:?} is not an integer: EuRoC's and ROS's exports write their times as nanoseconds; for seconds, name the unit in the header (`#timestamp [s]`, `field.header.stamp [s]`)",
        crate::error::shorten(field)
    )
}

/// The parts of a CSV row the header names, by column index.
struct Layout {
    time: Option<(usize, TimeUnit)>,
    center: [usize; 3],
    rotation: RotationColumns,
    angular_velocity: Option<[usize; 3]>,
    linear_velocity: Option<[usize; 3]>,
    tangent: Option<[usize; 3]>,
    width: usize,
}

enum RotationColumns {
    Quaternion([usize; 4]),
    Matrix([[usize; 3]; 3]),
    Euler([usize; 3], EulerSequence, f64),
}

fn layout(
    line: usize,
    names: &[String],
    euroc: bool,
    options: &LogOptions,
) -> Result<Layout, LogError> {
    let header = |reason: String| LogError::Header { line, reason };
    let ros = is_ros(names);
    let stamped = ros_stamped(names);
    let mut time = None;
    let mut center = [None; 3];
    let mut quaternion = [None; 4];
    let mut matrix = [[None; 3]; 3];
    let mut euler = [None; 3];
    let mut angular = [None; 3];
    let mut linear = [None; 3];
    let mut tangent = [None; 3];
    for (i, field) in names.iter().enumerate() {
        let (name, unit) = column_name(field);
        // pandas' index column: unnamed when written, `Unnamed: 0` once read and written again
        if i == 0 && (name.is_empty() || name == "unnamed: 0") {
            continue;
        }
        // a trailing comma: the rows end with an empty field too
        if i + 1 == names.len() && name.is_empty() {
            continue;
        }
        if name.is_empty() {
            return Err(header(format!(
                "column {} has no name (between {:?} and {:?}): name it, or remove the column",
                i + 1,
                names[i - 1],
                names[i + 1]
            )));
        }
        if stamped && name == "%time" {
            continue;
        }
        let c = column(&name, euroc, ros).ok_or_else(|| {
            // angles by their aircraft names: which convention they follow is the user's to
            // say, so they are not read as one (ROS's and aerospace's is the fixed x, y, z)
            let euler = if ["roll", "pitch", "yaw", "heading"].contains(&name.as_str()) {
                "; Euler angles are read from columns e1,e2,e3 in the order of --euler SEQ: roll, pitch, yaw about the fixed x, y, z axes (ROS's and aerospace's convention, yaw applied last) are e1,e2,e3 with --euler xyz, and --degrees if they are in degrees"
            } else if ros {
                "; of a ROS export (rostopic echo -p), the fields …position.x/y/z (or …translation.…), …orientation.x/y/z/w (or …rotation.…), header.stamp and %time"
            } else {
                ""
            };
            header(format!(
                "column {:?} is not known; the columns read are {KNOWN_COLUMNS}{euler}",
                crate::error::shorten(field)
            ))
        })?;
        let slot = match c {
            Column::Time => {
                if time.is_some() {
                    return Err(header(format!("a second time column, {field:?}")));
                }
                time = Some((i, TimeUnit::of_column(line, &unit, ros || euroc)?));
                continue;
            }
            Column::Ignored => continue,
            Column::Center(a) => &mut center[a],
            Column::Quaternion(a) => &mut quaternion[a],
            Column::Matrix(r, c) => &mut matrix[r][c],
            Column::Euler(k) => &mut euler[k],
            Column::AngularVelocity(a) => &mut angular[a],
            Column::LinearVelocity(a) => &mut linear[a],
            Column::Tangent(a) => &mut tangent[a],
        };
        if slot.replace(i).is_some() {
            return Err(header(format!("column {field:?} is named twice")));
        }
    }
    // all of a group's columns, none, or an error naming the missing ones
    fn group<const N: usize>(
        cols: [Option<usize>; N],
        what: &str,
        names: [&str; N],
        header: &dyn Fn(String) -> LogError,
    ) -> Result<Option<[usize; N]>, LogError> {
        if cols.iter().all(Option::is_none) {
            return Ok(None);
        }
        let missing: Vec<&str> = cols
            .iter()
            .zip(names)
            .filter(|(c, _)| c.is_none())
            .map(|(_, n)| n)
            .collect();
        if missing.is_empty() {
            Ok(Some(cols.map(|c| c.unwrap_or_default())))
        } else {
            Err(header(format!(
                "{what} lacks column {}",
                missing.join(", ")
            )))
        }
    }
    let center = group(center, "the centre", ["x", "y", "z"], &header)?.ok_or_else(|| {
        header(format!(
            "no centre columns (x,y,z); the columns read are {KNOWN_COLUMNS}"
        ))
    })?;
    let q = group(
        quaternion,
        "the quaternion",
        ["qw", "qx", "qy", "qz"],
        &header,
    )?;
    let m = group(
        std::array::from_fn::<_, 9, _>(|k| matrix[k / 3][k % 3]),
        "the matrix",
        [
            "r00", "r01", "r02", "r10", "r11", "r12", "r20", "r21", "r22",
        ],
        &header,
    )?;
    let e = group(euler, "the Euler angles", ["e1", "e2", "e3"], &header)?;
    let rotation = match (q, m, e) {
        (Some(q), None, None) => RotationColumns::Quaternion(q),
        (None, Some(m), None) => {
            RotationColumns::Matrix([[m[0], m[1], m[2]], [m[3], m[4], m[5]], [m[6], m[7], m[8]]])
        }
        (None, None, Some(e)) => {
            let sequence = options.euler.ok_or_else(|| {
                header("Euler angle columns e1,e2,e3 need their convention: give --euler SEQ as SciPy names it (xyz about the fixed axes, XYZ about the moving ones) and --degrees if they are in degrees".into())
            })?;
            let scale = if options.degrees {
                std::f64::consts::PI / 180.0
            } else {
                1.0
            };
            RotationColumns::Euler(e, sequence, scale)
        }
        (None, None, None) => {
            return Err(header(format!(
                "no rotation columns: give the quaternion qw,qx,qy,qz, the matrix r00…r22 or the Euler angles e1,e2,e3; the columns read are {KNOWN_COLUMNS}"
            )));
        }
        _ => {
            return Err(header(
                "several rotations (a quaternion, a matrix, Euler angles): give one".into(),
            ));
        }
    };
    let angular_velocity = group(angular, "the angular velocity", ["wx", "wy", "wz"], &header)?;
    let linear_velocity = group(linear, "the linear velocity", ["vx", "vy", "vz"], &header)?;
    let tangent = group(tangent, "the tangent", ["dx", "dy", "dz"], &header)?;
    if linear_velocity.is_some() && tangent.is_some() {
        return Err(header(
            "both a linear velocity (vx,vy,vz) and a tangent (dx,dy,dz): give one".into(),
        ));
    }
    Ok(Layout {
        time,
        center,
        rotation,
        angular_velocity,
        linear_velocity,
        tangent,
        width: names.len(),
    })
}

fn read_csv(text: &str, options: &LogOptions) -> Result<Vec<Row>, LogError> {
    let (header_line, names) = csv_header(text).ok_or_else(|| LogError::Header {
        line: 1,
        reason: format!(
            "a CSV needs a first line naming its columns, comma separated: {KNOWN_COLUMNS}"
        ),
    })?;
    let l = layout(header_line, &names, is_euroc(&names), options)?;
    // each column's name as the messages give it, once (not per number read)
    let shown: Vec<String> = names.iter().map(|n| column_name(n).0).collect();
    let rows = data_lines(text, by_comma).filter(|line| line.number > header_line);
    rows.map(|line| {
        let n = line.number;
        if line.fields.len() != l.width {
            return Err(LogError::Line {
                line: n,
                reason: format!(
                    "{} fields where the header names {}",
                    line.fields.len(),
                    l.width
                ),
            });
        }
        let f = |i: usize| number(n, line.fields[i], &shown[i]);
        let v3 = |c: [usize; 3]| -> Result<Vector3<f64>, LogError> {
            Ok(Vector3::new(f(c[0])?, f(c[1])?, f(c[2])?))
        };
        let time = match l.time {
            Some((i, unit)) => Some(unit.seconds(n, line.fields[i])?),
            None => None,
        };
        let center = v3(l.center)?;
        let mut position = match &l.rotation {
            RotationColumns::Quaternion(q) => Position::from_quaternion(
                center,
                Quaternion::new(f(q[0])?, f(q[1])?, f(q[2])?, f(q[3])?),
            ),
            RotationColumns::Matrix(m) => {
                let mut r = Matrix3::zeros();
                for (i, row) in m.iter().enumerate() {
                    for (j, &c) in row.iter().enumerate() {
                        r[(i, j)] = f(c)?;
                    }
                }
                Position::new(center, matrix_rotation(n, r)?)
            }
            RotationColumns::Euler(e, sequence, scale) => {
                let a = [f(e[0])? * scale, f(e[1])? * scale, f(e[2])? * scale];
                Position::new(center, sequence.rotation(a))
            }
        };
        if let Some(c) = l.angular_velocity {
            position = position.with_angular_velocity(v3(c)?);
        }
        if let Some(c) = l.linear_velocity {
            position = position.with_linear_velocity(v3(c)?);
        }
        if let Some(c) = l.tangent {
            position = position.with_tangent(v3(c)?);
        }
        Ok(Row {
            line: n,
            time,
            position,
        })
    })
    .collect()
}

/// Times from the options or the rows, repeats dropped or refused, and the positions.
fn finish(rows: Vec<Row>, format: InputFormat, options: &LogOptions) -> Result<Log, LogError> {
    let own_times = rows.first().is_some_and(|r| r.time.is_some());
    let times: Option<Vec<f64>> = match (&options.times, own_times) {
        (Some(_), true) => {
            return Err(LogError::Times(format!(
                "--times and --dt are for logs without times; this {} log has its own",
                format.name()
            )));
        }
        (Some(GivenTimes::List(t)), false) => {
            if t.len() != rows.len() {
                return Err(LogError::Times(format!(
                    "{} times for {} poses: give one time per pose",
                    t.len(),
                    rows.len()
                )));
            }
            Some(t.clone())
        }
        (Some(GivenTimes::Step(dt)), false) => {
            if !(*dt > 0.0 && dt.is_finite()) {
                return Err(LogError::Times(format!(
                    "--dt {}: give a positive, finite step between the poses",
                    crate::error::given(*dt)
                )));
            }
            Some((0..rows.len()).map(|k| k as f64 * dt).collect())
        }
        (None, true) => Some(rows.iter().map(|r| r.time.unwrap_or_default()).collect()),
        (None, false) => None,
    };
    let Some(times) = times else {
        return Ok(Log {
            positions: rows.into_iter().map(|r| r.position).collect(),
            format,
            dropped_repeats: 0,
        });
    };
    let mut positions: Vec<Position> = Vec::with_capacity(rows.len());
    let mut dropped = 0;
    let mut previous: Option<(usize, f64)> = None;
    for (row, t) in rows.into_iter().zip(times) {
        if let Some((line, p)) = previous {
            if t == p {
                if options.drop_repeated_times {
                    dropped += 1;
                    continue;
                }
                return Err(LogError::RepeatedTime {
                    first: line,
                    second: row.line,
                    time: t,
                });
            }
            if t < p {
                return Err(LogError::TimeBackwards {
                    first: line,
                    second: row.line,
                    previous: p,
                    time: t,
                });
            }
        }
        previous = Some((row.line, t));
        positions.push(row.position.at_time(t));
    }
    Ok(Log {
        positions,
        format,
        dropped_repeats: dropped,
    })
}

/// Why [`decode_text`] could not read an input as text.
#[derive(Debug, Clone, PartialEq, Eq)]
#[non_exhaustive]
pub enum TextError {
    /// Not UTF-8 from the byte at `offset` on (and no UTF-16 byte-order mark at the start).
    NotUtf8 {
        /// The offset in the input of the first byte that is not UTF-8.
        offset: usize,
    },
    /// A UTF-16 byte-order mark, then something that is not UTF-16 at `offset` (a lone
    /// surrogate, or an odd byte at the end).
    NotUtf16 {
        /// The offset in the input of the first unit that is not UTF-16.
        offset: usize,
    },
}

impl std::fmt::Display for TextError {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        match self {
            Self::NotUtf8 { offset } => write!(
                f,
                "the input is not UTF-8 text (invalid byte at offset {offset}); save it as UTF-8"
            ),
            Self::NotUtf16 { offset } => write!(
                f,
                "the input starts as UTF-16 text but is not UTF-16 at byte {offset}; save it as UTF-8"
            ),
        }
    }
}

impl std::error::Error for TextError {}

/// An input file's bytes as text, as every reader of this crate takes them: UTF-8, a
/// byte-order mark dropped; or, after a UTF-16 byte-order mark (little- or big-endian: what
/// spreadsheet programs write as "Unicode text"), UTF-16.
///
/// # Errors
/// [`TextError`] with the byte offset where the input stops being text.
///
/// # Examples
/// ```
/// use rational_motion_cli::logs::decode_text;
/// let mut utf16 = vec![0xff, 0xfe]; // the little-endian mark
/// utf16.extend("time,x\n".encode_utf16().flat_map(u16::to_le_bytes));
/// assert_eq!(decode_text(utf16).unwrap(), "time,x\n");
/// assert_eq!(decode_text(b"\xef\xbb\xbftime".to_vec()).unwrap(), "time");
/// ```
pub fn decode_text(bytes: Vec<u8>) -> Result<String, TextError> {
    if let Some(big_endian) = match bytes.get(..2) {
        Some([0xff, 0xfe]) => Some(false),
        Some([0xfe, 0xff]) => Some(true),
        _ => None,
    } {
        return utf16(&bytes[2..], big_endian).map_err(|offset| TextError::NotUtf16 { offset });
    }
    let mut text = String::from_utf8(bytes).map_err(|e| TextError::NotUtf8 {
        offset: e.utf8_error().valid_up_to(),
    })?;
    if text.starts_with('\u{feff}') {
        text.drain(..'\u{feff}'.len_utf8());
    }
    Ok(text)
}

/// `bytes` (after the byte-order mark) as UTF-16 text in the byte order given, or the byte
/// offset in the file where it is not UTF-16: a lone surrogate, or an odd byte left over.
fn utf16(bytes: &[u8], big_endian: bool) -> Result<String, usize> {
    let units = bytes.chunks_exact(2).map(|pair| {
        let pair = [pair[0], pair[1]];
        if big_endian {
            u16::from_be_bytes(pair)
        } else {
            u16::from_le_bytes(pair)
        }
    });
    let mut text = String::with_capacity(bytes.len() / 2);
    // the offset in the file of each character: two bytes of mark, then two a unit
    let mut at = 2;
    for c in char::decode_utf16(units) {
        let c = c.map_err(|_| at)?;
        text.push(c);
        at += 2 * c.len_utf16();
    }
    // every unit read: `at` is now the offset of an odd byte left over
    if bytes.len() % 2 == 1 {
        return Err(at);
    }
    Ok(text)
}

/// The times of a `--times` file, each with its line number (from 1), in seconds: one
/// number a line (the first field of a comma, tab or space separated line), or a CSV whose
/// header names its columns, whose `time` column is read (`t` or `timestamp` too, else the
/// first; a ROS export's `header.stamp`, else its `%time`) as `fit` reads a log's ([module
/// docs](self)): its unit in brackets converted, and EuRoC's and ROS's nanoseconds (EuRoC's
/// header is a `#` comment naming `p_RS_R_x`) read as seconds. So a log's own file gives the
/// times `fit` gave its poses. Empty lines and other lines starting with `#` are skipped.
///
/// # Errors
/// A message naming the line that does not read.
pub fn read_times(text: &str) -> Result<Vec<(usize, f64)>, String> {
    let text = text.strip_prefix('\u{feff}').unwrap_or(text);
    let split = |line: &str| -> Vec<String> {
        line.split([',', '\t', ' '])
            .filter(|f| !f.is_empty())
            .map(|f| f.trim().to_string())
            .collect()
    };
    // the time column and its unit from a header's names, as `layout` reads them (a ROS
    // export's `header.stamp`, else its `%time`), or the first column in seconds
    let time_column = |line: usize, names: &[String], euroc: bool| {
        let (ros, stamped) = (is_ros(names), ros_stamped(names));
        let found = names.iter().enumerate().find_map(|(i, f)| {
            let (name, unit) = column_name(f);
            let time =
                !(stamped && name == "%time") && column(&name, euroc, ros) == Some(Column::Time);
            time.then_some((i, unit))
        });
        match found {
            Some((i, unit)) => TimeUnit::of_column(line, &unit, ros || euroc)
                .map(|u| (i, u))
                .map_err(|e| e.to_string()),
            None => Ok((0, TimeUnit::Seconds)),
        }
    };
    // a header as `fit` finds one (a CSV's first line, or EuRoC's `#` comment line)
    let header = csv_header(text);
    let (mut column, mut unit) = match &header {
        Some((line, names)) => time_column(*line, names, is_euroc(names))?,
        None => (0, TimeUnit::Seconds),
    };
    let mut out = Vec::new();
    let mut first = header.is_none();
    for (i, line) in text.lines().enumerate() {
        let line = line.trim();
        if line.is_empty() || line.starts_with('#') || header.as_ref().is_some_and(|h| h.0 == i + 1)
        {
            continue;
        }
        let fields = split(line);
        if first {
            first = false;
            if fields.first().is_some_and(|f| f.parse::<f64>().is_err()) {
                // a header of fewer names than a log's (`time [ms]` alone: a unit in
                // brackets is part of its name, not a field of its own)
                let names: Vec<String> = if line.contains([',', '\t']) {
                    line.split([',', '\t'])
                        .map(|f| f.trim().to_string())
                        .collect()
                } else if line.contains('[') {
                    vec![line.to_string()]
                } else {
                    fields
                };
                (column, unit) = time_column(i + 1, &names, false)?;
                continue;
            }
        }
        let field = fields
            .get(column)
            .ok_or_else(|| format!("line {}: no column {} here", i + 1, column + 1))?;
        let t = unit
            .seconds_of(field)
            .ok_or_else(|| match field.parse::<f64>() {
                _ if unit == TimeUnit::IntegerNanoseconds => {
                    format!("line {}: {}", i + 1, integer_nanoseconds_refused(field))
                }
                Ok(t) => format!("line {}: the time is {t}: give a finite number", i + 1),
                Err(_) => format!("line {}: {field:?} is not a number", i + 1),
            })?;
        out.push((i + 1, t));
    }
    if out.is_empty() {
        return Err("no times in it".into());
    }
    Ok(out)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn utf16_text_is_decoded_and_its_faults_are_found_at_their_offset() {
        // "t😀x": the emoji is a surrogate pair, four bytes; little- and big-endian
        let units: Vec<u16> = "t😀x".encode_utf16().collect();
        for (mark, unit) in [
            ([0xff, 0xfe], u16::to_le_bytes as fn(u16) -> [u8; 2]),
            ([0xfe, 0xff], u16::to_be_bytes as fn(u16) -> [u8; 2]),
        ] {
            let file = |units: &[u16], tail: &[u8]| -> Vec<u8> {
                let mut bytes = mark.to_vec();
                bytes.extend(units.iter().flat_map(|u| unit(*u)));
                bytes.extend_from_slice(tail);
                bytes
            };
            assert_eq!(decode_text(file(&units, &[])).unwrap(), "t😀x");
            // an odd byte after the text: at its own offset, 2 + 2·4
            assert_eq!(
                decode_text(file(&units, b" ")),
                Err(TextError::NotUtf16 { offset: 10 })
            );
            // a lone high surrogate (the pair's second half dropped): at its offset, 4
            let lone = [units[0], units[1], units[3]];
            assert_eq!(
                decode_text(file(&lone, &[])),
                Err(TextError::NotUtf16 { offset: 4 })
            );
            // a lone low surrogate
            assert_eq!(
                decode_text(file(&[units[0], units[2]], &[])),
                Err(TextError::NotUtf16 { offset: 4 })
            );
        }
        // not UTF-8 and no mark: the first bad byte
        assert_eq!(
            decode_text(b"time\xe9".to_vec()),
            Err(TextError::NotUtf8 { offset: 4 })
        );
    }
}
