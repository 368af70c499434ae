//! Inputs and outputs as a good Unix citizen handles them: `-` for the standard streams,
//! outputs that never destroy what they point at, bounded input sizes, streamed writing,
//! and temporary files that an interrupted run removes.
//!
//! An output path is resolved before anything is written:
//!
//! - `-` (or no path where the command allows it) is standard output;
//! - a symlink is followed: its target is written and the link stays;
//! - a regular file (or a new one) is replaced atomically, through a temporary file in its
//!   directory and a rename, keeping the existing file's permissions; a regular file with
//!   other hard links is rewritten in place instead, so that the links stay;
//! - anything else — a FIFO, a character device such as `/dev/null` — is written in place;
//! - an output that is one of the command's own inputs is refused.

use crate::error::CliError;
use std::fs::{File, OpenOptions};
use std::io::{BufWriter, Read, Write};
use std::path::{Path, PathBuf};
use std::sync::Mutex;
use std::sync::atomic::{AtomicBool, Ordering};

/// Inputs larger than this are refused (about 6 million input positions, or motion files
/// of about 2 million segments). The environment variable `RATMOTION_MAX_INPUT` (bytes)
/// lowers it, for a service that must bound its memory.
pub const MAX_INPUT_BYTES: u64 = 1 << 30;

/// The input limit in force: [`MAX_INPUT_BYTES`], or less by `RATMOTION_MAX_INPUT`.
fn input_limit() -> u64 {
    std::env::var("RATMOTION_MAX_INPUT")
        .ok()
        .and_then(|v| v.trim().parse::<u64>().ok())
        .map_or(MAX_INPUT_BYTES, |v| v.min(MAX_INPUT_BYTES))
}

/// The path spelling standard input or output.
pub(crate) const STDIO: &str = "-";

/// The temporary files of outputs being written, removed by [`cleanup`] when the process
/// is interrupted.
static TEMPORARY: Mutex<Vec<PathBuf>> = Mutex::new(Vec::new());

/// Removes every temporary file still registered (the signal handler's job).
pub(crate) fn cleanup() {
    if let Ok(mut list) = TEMPORARY.lock() {
        for p in list.drain(..) {
            let _ = std::fs::remove_file(p);
        }
    }
}

fn register(p: &Path) {
    if let Ok(mut list) = TEMPORARY.lock() {
        list.push(p.to_path_buf());
    }
}

fn unregister(p: &Path) {
    if let Ok(mut list) = TEMPORARY.lock() {
        list.retain(|x| x != p);
    }
}

/// Removes the temporary files and exits with 128 + the signal's number when SIGINT or
/// SIGTERM arrives (SIGKILL cannot be caught; its temporary file keeps the name
/// `.NAME.tmp-PID` next to the output).
pub(crate) fn install_signal_handlers() {
    use signal_hook::consts::{SIGINT, SIGTERM};
    if let Ok(mut signals) = signal_hook::iterator::Signals::new([SIGINT, SIGTERM]) {
        std::thread::spawn(move || {
            if let Some(sig) = signals.forever().next() {
                cleanup();
                std::process::exit(128 + sig);
            }
        });
    }
}

fn io_error<'a>(
    path: &'a Path,
    action: &'static str,
) -> impl FnOnce(std::io::Error) -> CliError + 'a {
    move |source| CliError::Io {
        path: path.to_path_buf(),
        action,
        source,
    }
}

/// The identity of an existing file, to compare outputs with inputs.
#[cfg(unix)]
fn identity(path: &Path) -> Option<(u64, u64)> {
    use std::os::unix::fs::MetadataExt;
    std::fs::metadata(path).ok().map(|m| (m.dev(), m.ino()))
}

#[cfg(not(unix))]
fn identity(path: &Path) -> Option<PathBuf> {
    std::fs::canonicalize(path).ok()
}

/// Reads a whole input as text: a file, or standard input for `-`; at most
/// [`MAX_INPUT_BYTES`]; decoded by [`crate::logs::decode_text`].
pub(crate) fn read(path: &Path) -> Result<String, CliError> {
    let mut bytes = Vec::new();
    let max = input_limit();
    let limit = max + 1;
    let result = if path.as_os_str() == STDIO {
        std::io::stdin().lock().take(limit).read_to_end(&mut bytes)
    } else {
        File::open(path).and_then(|f| f.take(limit).read_to_end(&mut bytes))
    };
    result.map_err(io_error(path, "cannot read"))?;
    if bytes.len() as u64 > max {
        return Err(CliError::Usage(format!(
            "{}: the input is larger than {} bytes, the most this tool reads (RATMOTION_MAX_INPUT lowers the limit of {} MiB)",
            display(path),
            max,
            MAX_INPUT_BYTES >> 20
        )));
    }
    crate::logs::decode_text(bytes).map_err(|e| CliError::Usage(format!("{}: {e}", display(path))))
}

/// A path as messages show it (`-` as "standard input/output").
/// A method as the command line spells it: its `--method` value (the name clap gives
/// [`MethodArg`](crate::MethodArg)), with ` --coupled` for a coupled energy minimiser.
pub(crate) fn method_words(method: &rational_motion::Method) -> String {
    use crate::MethodArg;
    use clap::ValueEnum;
    use rational_motion::Method;
    let arg = match method {
        Method::FixedBeta(_) => MethodArg::Fixed,
        Method::Degree4 => MethodArg::Deg4,
        Method::Degree5(_) => MethodArg::Deg5,
        Method::Degree6(_) => MethodArg::Deg6,
        Method::Natural => MethodArg::Natural,
        Method::Speeds(_) => MethodArg::Speeds,
        // a method without a flag yet: its own words
        _ => return method.to_string(),
    };
    let Some(value) = arg.to_possible_value() else {
        return method.to_string();
    };
    if method.coupling() == rational_motion::Coupling::Coupled {
        format!("{} --coupled", value.get_name())
    } else {
        value.get_name().to_string()
    }
}

/// `--quiet`: the summaries and notes on standard error are left out (errors never are).
static QUIET: AtomicBool = AtomicBool::new(false);

/// Sets `--quiet` for the process (once, before the command runs).
pub(crate) fn set_quiet(quiet: bool) {
    QUIET.store(quiet, Ordering::Relaxed);
}

/// Whether `--quiet` was given.
pub(crate) fn quiet() -> bool {
    QUIET.load(Ordering::Relaxed)
}

/// A summary or note on standard error, unless `--quiet`.
pub(crate) fn note(text: &str) {
    if !quiet() {
        let _ = writeln!(std::io::stderr(), "{text}");
    }
}

pub(crate) fn display(path: &Path) -> String {
    if path.as_os_str() == STDIO {
        "<standard stream>".to_string()
    } else {
        path.display().to_string()
    }
}

/// How an output is finished.
enum Finish {
    /// Flushed.
    Stdout,
    /// Synced, then renamed over `dest` (with `permissions` restored).
    Rename {
        tmp: PathBuf,
        dest: PathBuf,
        permissions: Option<std::fs::Permissions>,
    },
    /// Written in place: flushed.
    InPlace,
}

/// Where an output's bytes go.
enum Sink {
    Stdout(std::io::Stdout),
    File(File),
}

impl Write for Sink {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match self {
            Sink::Stdout(s) => s.write(buf),
            Sink::File(f) => f.write(buf),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match self {
            Sink::Stdout(s) => s.flush(),
            Sink::File(f) => f.flush(),
        }
    }
}

/// An open output (see the module docs): write to it, then [`Output::finish`]. Dropped
/// unfinished, it removes its temporary file.
pub(crate) struct Output {
    writer: Option<BufWriter<Sink>>,
    finish: Finish,
    /// The path as the user gave it, for messages.
    shown: PathBuf,
}

/// The buffer of outputs: large enough that a pipe gets full blocks, small enough that
/// memory does not depend on the output's size.
const BUFFER: usize = 1 << 16;

impl Output {
    /// Opens `path` (or standard output for `None` and `-`) for writing, after refusing it
    /// when it is one of `inputs`.
    pub(crate) fn open(path: Option<&Path>, inputs: &[&Path]) -> Result<Self, CliError> {
        let Some(path) = path.filter(|p| p.as_os_str() != STDIO) else {
            return Ok(Self {
                writer: Some(BufWriter::with_capacity(
                    BUFFER,
                    Sink::Stdout(std::io::stdout()),
                )),
                finish: Finish::Stdout,
                shown: PathBuf::from(STDIO),
            });
        };
        if let Some(me) = identity(path) {
            for input in inputs.iter().filter(|i| i.as_os_str() != STDIO) {
                if identity(input).as_ref() == Some(&me) {
                    return Err(CliError::Usage(format!(
                        "{} is also an input of this command: write the output elsewhere",
                        path.display()
                    )));
                }
            }
        }
        // a symlink is written through: resolve it (a dangling one names where to create)
        let dest = match std::fs::canonicalize(path) {
            Ok(p) => p,
            Err(_) => match std::fs::read_link(path) {
                Ok(target) if target.is_absolute() => target,
                Ok(target) => path.parent().unwrap_or(Path::new(".")).join(target),
                Err(_) => path.to_path_buf(),
            },
        };
        let meta = std::fs::metadata(&dest).ok();
        let regular = meta.as_ref().is_none_or(std::fs::Metadata::is_file);
        if !regular || meta.as_ref().is_some_and(links_elsewhere) {
            // a FIFO, a device, or a file with other hard links: in place
            let f = OpenOptions::new()
                .write(true)
                .truncate(meta.as_ref().is_some_and(std::fs::Metadata::is_file))
                .open(&dest)
                .map_err(io_error(path, "cannot write"))?;
            return Ok(Self {
                writer: Some(BufWriter::with_capacity(BUFFER, Sink::File(f))),
                finish: Finish::InPlace,
                shown: path.to_path_buf(),
            });
        }
        let dir = match dest.parent() {
            Some(d) if !d.as_os_str().is_empty() => d.to_path_buf(),
            _ => PathBuf::from("."),
        };
        let name = dest
            .file_name()
            .ok_or_else(|| CliError::Usage(format!("{} is not a file name", path.display())))?;
        let tmp = dir.join(format!(
            ".{}.tmp-{}",
            name.to_string_lossy(),
            std::process::id()
        ));
        register(&tmp);
        let f = match File::create(&tmp) {
            Ok(f) => f,
            Err(e) => {
                unregister(&tmp);
                return Err(io_error(path, "cannot write")(e));
            }
        };
        Ok(Self {
            writer: Some(BufWriter::with_capacity(BUFFER, Sink::File(f))),
            finish: Finish::Rename {
                tmp,
                dest,
                permissions: meta.map(|m| m.permissions()),
            },
            shown: path.to_path_buf(),
        })
    }

    /// Finishes the output: flushes it, and for a replaced file syncs and renames it into
    /// place (restoring the permissions the file had).
    pub(crate) fn finish(mut self) -> Result<(), CliError> {
        let shown = self.shown.clone();
        let writer = self.writer.take();
        let result = (|| -> std::io::Result<()> {
            let sink = match writer {
                Some(w) => Some(
                    w.into_inner()
                        .map_err(std::io::IntoInnerError::into_error)?,
                ),
                None => None,
            };
            match &self.finish {
                Finish::Stdout | Finish::InPlace => Ok(()),
                Finish::Rename {
                    tmp,
                    dest,
                    permissions,
                } => {
                    if let Some(Sink::File(f)) = &sink {
                        f.sync_all()?;
                    }
                    drop(sink);
                    if let Some(p) = permissions {
                        std::fs::set_permissions(tmp, p.clone())?;
                    }
                    std::fs::rename(tmp, dest)?;
                    unregister(tmp);
                    Ok(())
                }
            }
        })();
        if result.is_err()
            && let Finish::Rename { tmp, .. } = &self.finish
        {
            let _ = std::fs::remove_file(tmp);
            unregister(tmp);
        }
        result.map_err(|source| write_error(&shown, source))
    }

    /// What messages call this output.
    pub(crate) fn name(&self) -> String {
        display(&self.shown)
    }
}

/// The error of a failed write: a closed pipe on standard output is its own kind (the
/// command ends quietly).
pub(crate) fn write_error(shown: &Path, source: std::io::Error) -> CliError {
    if source.kind() == std::io::ErrorKind::BrokenPipe {
        CliError::BrokenPipe
    } else {
        CliError::Io {
            path: shown.to_path_buf(),
            action: "cannot write",
            source,
        }
    }
}

#[cfg(unix)]
fn links_elsewhere(m: &std::fs::Metadata) -> bool {
    use std::os::unix::fs::MetadataExt;
    m.is_file() && m.nlink() > 1
}

#[cfg(not(unix))]
fn links_elsewhere(_: &std::fs::Metadata) -> bool {
    false
}

impl Write for Output {
    fn write(&mut self, buf: &[u8]) -> std::io::Result<usize> {
        match &mut self.writer {
            Some(w) => w.write(buf),
            None => Ok(0),
        }
    }

    fn flush(&mut self) -> std::io::Result<()> {
        match &mut self.writer {
            Some(w) => w.flush(),
            None => Ok(()),
        }
    }
}

impl Drop for Output {
    fn drop(&mut self) {
        if let Finish::Rename { tmp, .. } = &self.finish
            && self.writer.is_some()
        {
            // unfinished: an error or a panic elsewhere; the destination stays as it was
            self.writer = None;
            let _ = std::fs::remove_file(tmp);
            unregister(tmp);
        }
    }
}

/// Writes `contents` to `path` (see the module docs for what that means for each kind of
/// target), refusing `inputs` as targets.
pub(crate) fn write_to(
    path: Option<&Path>,
    inputs: &[&Path],
    contents: &[u8],
) -> Result<(), CliError> {
    let mut out = Output::open(path, inputs)?;
    let shown = out.shown.clone();
    out.write_all(contents)
        .map_err(|e| write_error(&shown, e))?;
    out.finish()
}

fn parse_list<const N: usize>(s: &str, what: &str) -> Result<[f64; N], String> {
    let parts: Vec<&str> = s.split(',').map(str::trim).collect();
    if parts.len() != N {
        return Err(format!(
            "expected {N} comma-separated numbers for {what}, got {}",
            parts.len()
        ));
    }
    let mut out = [0.0; N];
    for (o, p) in out.iter_mut().zip(&parts) {
        let shown = crate::error::shorten(p);
        let v: f64 = p
            .parse()
            .map_err(|_| format!("`{shown}` is not a number"))?;
        if !v.is_finite() {
            return Err(format!("`{shown}` is not a finite number"));
        }
        *o = v;
    }
    Ok(out)
}

/// `x,y,z`.
/// `--box x,y,z` of `plot` and `view`: three positive sizes.
pub(crate) fn parse_box_size(s: &str) -> Result<[f64; 3], String> {
    let b = parse_list::<3>(s, "x,y,z (the box's sizes)")?;
    if b.iter().any(|x| !(*x > 0.0)) {
        return Err(format!(
            "the box's sizes {b:?} must be positive; give three positive lengths"
        ));
    }
    Ok(b)
}

/// `--view azimuth,elevation` in degrees (elevation within ±90).
pub(crate) fn parse_view(s: &str) -> Result<[f64; 2], String> {
    let v = parse_list::<2>(s, "azimuth,elevation (degrees)")?;
    if !(-90.0..=90.0).contains(&v[1]) {
        return Err(format!(
            "the elevation {} is not within -90 … 90 degrees",
            v[1]
        ));
    }
    Ok(v)
}

pub(crate) fn parse_point(s: &str) -> Result<[f64; 3], String> {
    parse_list(s, "a point (x,y,z)")
}

/// `--tolerance LENGTH,ANGLE` with units (`1mm,0.5deg`): the length in the log's unit
/// (metres) and the angle in radians.
pub(crate) fn parse_tolerance(s: &str) -> Result<(f64, f64), String> {
    let usage = "give a length and an angle with their units, e.g. 1mm,0.5deg (lengths m, cm, mm, um; angles deg, rad, mrad)";
    let Some((length, angle)) = s.split_once(',') else {
        return Err(format!("--tolerance {s:?}: {usage}"));
    };
    let with_unit = |text: &str, units: &[(&str, f64)]| -> Option<f64> {
        let text = text.trim();
        units.iter().find_map(|(unit, scale)| {
            let number = text.strip_suffix(unit)?.trim();
            let x: f64 = number.parse().ok()?;
            (x.is_finite() && x > 0.0).then_some(x * scale)
        })
    };
    // longest suffixes first, so that "mm" is not read as "m" and "mrad" not as "rad"
    let lengths = [
        ("mm", 1e-3),
        ("cm", 1e-2),
        ("um", 1e-6),
        ("µm", 1e-6),
        ("m", 1.0),
    ];
    let angles = [
        ("mrad", 1e-3),
        ("rad", 1.0),
        ("deg", std::f64::consts::PI / 180.0),
        ("°", std::f64::consts::PI / 180.0),
    ];
    match (with_unit(length, &lengths), with_unit(angle, &angles)) {
        (Some(l), Some(a)) => Ok((l, a)),
        _ => Err(format!("--tolerance {s:?}: {usage}, both positive")),
    }
}

/// `x0,y0,z0,x1,y1,z1`.
pub(crate) fn parse_box(s: &str) -> Result<[f64; 6], String> {
    parse_list(s, "a box (x0,y0,z0,x1,y1,z1)")
}
