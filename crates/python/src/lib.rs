//! The native half of the Python package `rational_motion` (built by maturin; see
//! `crates/python/README.md`). Python code imports the package, whose `__init__.py` adds the
//! NumPy/SciPy idiom (array coercion, `scipy.spatial.transform.Rotation` in and out) around
//! what this module does: fit, evaluate, check, save, load and export, with the GIL released
//! while Rust works.
//!
//! Arrays arrive as float64 NumPy arrays of the shapes the Python layer checked; every
//! function here checks them again (a caller may import `rational_motion._native` directly)
//! and refuses what does not fit with [`InputError`], naming the array and the row.
//!
//! ```python
//! import numpy as np, rational_motion as rm
//! m = rm.fit(np.array([[0., 0, 0], [1, 0, 0], [2, 1, 0]]),
//!            np.array([[1., 0, 0, 0]] * 3), scalar_first=True, times=[0., 1, 2])
//! positions, quaternions = m([0.5, 1.5])
//! ```

// a panic here would reach Python as a PanicException: errors are returned instead
#![cfg_attr(
    not(test),
    deny(clippy::unwrap_used, clippy::expect_used, clippy::panic)
)]

use nalgebra::{Isometry3, Point3, Quaternion, Vector3};
use numpy::{
    IntoPyArray, PyArray1, PyArrayDyn, PyArrayMethods, PyReadonlyArray1, PyReadonlyArray2,
    PyReadonlyArrayDyn, PyUntypedArrayMethods,
};
use pyo3::exceptions::PyValueError;
use pyo3::prelude::*;
use pyo3::types::{PyDict, PyList};
use rational_motion::cad::LengthUnit;
use rational_motion::{
    Coupling, Error, FitOptions, Frame, HermiteData, Layout, Method, Mode, Position,
    RationalMotion, State,
};
use rational_motion_cli::writers::{ExportFormat, write_export_with};
use std::path::{Path, PathBuf};

pyo3::create_exception!(
    rational_motion,
    RationalMotionError,
    PyValueError,
    "Base class of rational-motion's errors (a ValueError). `position` and `segment` name \
     the position or segment the message is about, or are None."
);
pyo3::create_exception!(
    rational_motion,
    InputError,
    RationalMotionError,
    "The input cannot be fitted as given: an array of the wrong shape, a value that is not \
     finite, a zero quaternion, times that do not increase, options that do not fit together."
);
pyo3::create_exception!(
    rational_motion,
    FitError,
    RationalMotionError,
    "The fit refused the data: a turn of more than 180° between keys, a velocity that points \
     against the keys, an inadmissible segment in strict mode. The message says what to do."
);
pyo3::create_exception!(
    rational_motion,
    EvaluationError,
    RationalMotionError,
    "A time or parameter outside the motion's range, or a time on a motion without times. \
     `index` is the first offending entry of the array given."
);
pyo3::create_exception!(
    rational_motion,
    MotionFileError,
    RationalMotionError,
    "A motion file that cannot be read or written (not JSON, another format, a positions \
     file, coefficients out of range)."
);
pyo3::create_exception!(
    rational_motion,
    ExportError,
    RationalMotionError,
    "A body point whose path cannot be exported (too far out, or weights that cannot be made \
     positive)."
);

/// Sets the attributes every [`RationalMotionError`] carries.
fn raise(py: Python<'_>, err: PyErr, message: &str, index: Option<usize>) -> PyErr {
    let value = err.value(py);
    let number = |word: &str| {
        // the library's messages name their place as "position N" or "segment N"
        let at = message.find(word)? + word.len();
        let digits: String = message[at..]
            .chars()
            .take_while(char::is_ascii_digit)
            .collect();
        digits.parse::<usize>().ok()
    };
    let _ = value.setattr("position", number("position "));
    let _ = value.setattr("segment", number("segment "));
    let _ = value.setattr("index", index);
    err
}

/// The library's error as the exception of its kind: the same message as the CLI prints.
fn library_error(py: Python<'_>, e: &Error, kind: Kind) -> PyErr {
    let message = e.to_string();
    let index = match e {
        Error::TimeOutOfRange { index, .. } => Some(*index),
        _ => None,
    };
    let err = match (kind, e) {
        (_, Error::TimeOutOfRange { .. } | Error::NoTime(_) | Error::OutOfRange(_)) => {
            EvaluationError::new_err(message.clone())
        }
        (_, Error::NotExportable { .. } | Error::NonPositiveWeight { .. }) => {
            ExportError::new_err(message.clone())
        }
        (Kind::Input, _) => InputError::new_err(message.clone()),
        (Kind::Fit, _) => FitError::new_err(message.clone()),
        (Kind::File, _) => MotionFileError::new_err(message.clone()),
        (Kind::Evaluate, _) => EvaluationError::new_err(message.clone()),
    };
    raise(py, err, &message, index)
}

/// What the call was doing when the library refused: which exception its error becomes.
#[derive(Clone, Copy)]
enum Kind {
    Input,
    Fit,
    File,
    Evaluate,
}

fn input_error(py: Python<'_>, message: String) -> PyErr {
    let err = InputError::new_err(message.clone());
    raise(py, err, &message, None)
}

/// An `(n, k)` float64 array as rows, refusing another shape and non-finite entries (a row
/// of NaN is "not given" where `missing` allows it).
fn rows<const K: usize>(
    py: Python<'_>,
    name: &str,
    a: &PyReadonlyArray2<'_, f64>,
    n: Option<usize>,
    missing: bool,
) -> PyResult<Vec<Option<[f64; K]>>> {
    let shape = a.shape();
    if shape[1] != K || n.is_some_and(|n| n != shape[0]) {
        let rows = n.map_or_else(|| "n".to_string(), |n| n.to_string());
        return Err(input_error(
            py,
            format!(
                "{name} has shape ({}, {}); give an array of shape ({rows}, {K})",
                shape[0], shape[1]
            ),
        ));
    }
    let view = a.as_array();
    let mut out = Vec::with_capacity(shape[0]);
    for (i, row) in view.outer_iter().enumerate() {
        let mut r = [0.0; K];
        for (x, y) in r.iter_mut().zip(row.iter()) {
            *x = *y;
        }
        if missing && r.iter().all(|x| x.is_nan()) {
            out.push(None);
        } else if r.iter().all(|x| x.is_finite()) {
            out.push(Some(r));
        } else {
            let hint = if missing {
                " (a row of NaN means \"not given\"; a partly NaN row is not)"
            } else {
                ""
            };
            return Err(input_error(
                py,
                format!("position {i}: {name}[{i}] = {r:?} is not finite{hint}"),
            ));
        }
    }
    Ok(out)
}

/// The translational method of `method`, `coupled` and `betas` (the CLI's `--method`,
/// `--coupled`, `--beta`).
fn method_of(
    py: Python<'_>,
    method: &str,
    coupled: bool,
    betas: Option<Vec<f64>>,
) -> PyResult<Method> {
    let coupling = if coupled {
        Coupling::Coupled
    } else {
        Coupling::Local
    };
    let per_position = |m: &str| {
        input_error(
            py,
            format!(
                "coupled=True does not apply to method=\"{m}\": its β are per position, so every body point moves G¹ already"
            ),
        )
    };
    if betas.is_some() && method != "fixed" {
        return Err(input_error(
            py,
            "betas sets the tangent lengths of method=\"fixed\"; the other methods choose them"
                .into(),
        ));
    }
    match (method, coupled) {
        ("natural" | "fixed" | "speeds", true) => Err(per_position(method)),
        ("natural", false) => Ok(Method::Natural),
        ("fixed", false) => Ok(Method::FixedBeta(betas)),
        ("speeds", false) => Ok(Method::Speeds(None)),
        ("deg4", true) => Err(input_error(
            py,
            "method=\"deg4\" cannot be coupled: its β are forced by the data; use \"deg5\" or \"deg6\" with coupled=True".into(),
        )),
        ("deg4", false) => Ok(Method::Degree4),
        ("deg5", _) => Ok(Method::Degree5(coupling)),
        ("deg6", _) => Ok(Method::Degree6(coupling)),
        (other, _) => Err(input_error(
            py,
            format!(
                "method={other:?}: give one of \"natural\", \"fixed\", \"deg4\", \"deg5\", \"deg6\", \"speeds\""
            ),
        )),
    }
}

/// Fits a motion (the Python layer's `rational_motion.fit` documents the arguments).
#[pyfunction]
#[pyo3(signature = (positions, quaternions_wxyz, times=None, angular_velocities=None,
    linear_velocities=None, tangents=None, method="natural", layout="auto", coupled=false,
    delta=0.5, frame="local", body_size=None, betas=None, strict=false))]
#[allow(clippy::too_many_arguments)]
fn fit(
    py: Python<'_>,
    positions: PyReadonlyArray2<'_, f64>,
    quaternions_wxyz: PyReadonlyArray2<'_, f64>,
    times: Option<PyReadonlyArray1<'_, f64>>,
    angular_velocities: Option<PyReadonlyArray2<'_, f64>>,
    linear_velocities: Option<PyReadonlyArray2<'_, f64>>,
    tangents: Option<PyReadonlyArray2<'_, f64>>,
    method: &str,
    layout: &str,
    coupled: bool,
    delta: f64,
    frame: &str,
    body_size: Option<f64>,
    betas: Option<Vec<f64>>,
    strict: bool,
) -> PyResult<Motion> {
    let centres = rows::<3>(py, "positions", &positions, None, false)?;
    let n = centres.len();
    let quats = rows::<4>(py, "rotations", &quaternions_wxyz, Some(n), false)?;
    let times: Option<Vec<f64>> = match &times {
        Some(t) => {
            if t.len() != n {
                return Err(input_error(
                    py,
                    format!("times has {} entries; give one per position ({n})", t.len()),
                ));
            }
            Some(t.as_array().iter().copied().collect())
        }
        None => None,
    };
    let optional = |name: &str, a: &Option<PyReadonlyArray2<'_, f64>>| match a {
        Some(a) => rows::<3>(py, name, a, Some(n), true),
        None => Ok(vec![None; n]),
    };
    let omega = optional("angular_velocities", &angular_velocities)?;
    let velocity = optional("linear_velocities", &linear_velocities)?;
    let tangent = optional("tangents", &tangents)?;
    let method = method_of(py, method, coupled, betas)?;
    let layout = match layout {
        "auto" => Layout::Auto,
        "keys" => Layout::Keys,
        "triples" => Layout::Triples,
        other => {
            return Err(input_error(
                py,
                format!("layout={other:?}: give \"auto\", \"keys\" or \"triples\""),
            ));
        }
    };
    let frame = match frame {
        "local" => Frame::Local,
        "given" => Frame::Given,
        other => {
            return Err(input_error(
                py,
                format!("frame={other:?}: give \"local\" or \"given\""),
            ));
        }
    };
    if !(delta.is_finite() && (0.0..=1.0).contains(&delta)) {
        return Err(input_error(
            py,
            format!(
                "delta={}: give a weight in [0, 1]",
                rational_motion::poly::Shown(delta)
            ),
        ));
    }
    if let Some(b) = body_size
        && !(b.is_finite() && b > 0.0)
    {
        return Err(input_error(
            py,
            format!("body_size={b}: give a positive length"),
        ));
    }
    let mut keys = Vec::with_capacity(n);
    for i in 0..n {
        let (Some(c), Some(q)) = (centres[i], quats[i]) else {
            continue;
        };
        let mut p =
            Position::from_quaternion(Vector3::from(c), Quaternion::new(q[0], q[1], q[2], q[3]));
        if let Some(t) = &times {
            p = p.at_time(t[i]);
        }
        if let Some(w) = omega[i] {
            p = p.with_angular_velocity(Vector3::from(w));
        }
        if let Some(v) = velocity[i] {
            p = p.with_linear_velocity(Vector3::from(v));
        }
        if let Some(d) = tangent[i] {
            p = p.with_tangent(Vector3::from(d));
        }
        keys.push(p);
    }
    let mut options = FitOptions::DEFAULT
        .with_method(method)
        .with_layout(layout)
        .with_frame(frame)
        .with_delta(delta)
        .with_mode(if strict { Mode::Strict } else { Mode::Lenient });
    if let Some(b) = body_size {
        options = options.with_body_size(b);
    }
    let data = py
        .detach(|| HermiteData::new(&keys))
        .map_err(|e| library_error(py, &e, Kind::Input))?;
    let motion = py
        .detach(|| rational_motion::fit(&data, &options))
        .map_err(|e| library_error(py, &e, Kind::Fit))?;
    if strict && let Some(w) = motion.warnings().first() {
        let message = format!(
            "strict=True: the fit has {} warning(s), which `check()` fails on: {w}",
            motion.warnings().len()
        );
        return Err(raise(
            py,
            FitError::new_err(message.clone()),
            &message,
            None,
        ));
    }
    Ok(Motion { inner: motion })
}

/// Reads a recorded log as `ratmotion fit` does (the Python layer's `read_log` documents it):
/// a dict of arrays.
#[pyfunction]
#[pyo3(signature = (path, input_format="auto", times=None, dt=None, euler=None,
    degrees=false, drop_repeated_times=false))]
#[allow(clippy::too_many_arguments)]
fn read_log(
    py: Python<'_>,
    path: PathBuf,
    input_format: &str,
    times: Option<Vec<f64>>,
    dt: Option<f64>,
    euler: Option<&str>,
    degrees: bool,
    drop_repeated_times: bool,
) -> PyResult<Py<PyAny>> {
    use rational_motion_cli::logs::{self, EulerSequence, InputFormat, LogOptions};
    let mut options = LogOptions::DEFAULT.with_drop_repeated_times(drop_repeated_times);
    let formats = [
        InputFormat::Json,
        InputFormat::Csv,
        InputFormat::Tum,
        InputFormat::Kitti,
        InputFormat::Euroc,
    ];
    if input_format != "auto" {
        let Some(format) = formats.into_iter().find(|f| f.name() == input_format) else {
            return Err(input_error(
                py,
                format!(
                    "input_format={input_format:?}: give \"auto\", \"json\", \"csv\", \"tum\", \"kitti\" or \"euroc\""
                ),
            ));
        };
        options = options.with_format(format);
    }
    if let Some(seq) = euler {
        let sequence = EulerSequence::parse(seq)
            .map_err(|e| input_error(py, e.replacen("--euler", "euler=", 1)))?;
        options = options.with_euler(sequence, degrees);
    }
    match (times, dt) {
        (Some(_), Some(_)) => {
            return Err(input_error(py, "give times or dt, not both".into()));
        }
        (Some(t), None) => options = options.with_times(t),
        (None, Some(step)) => options = options.with_time_step(step),
        (None, None) => {}
    }
    let bytes = std::fs::read(&path).map_err(|e| io_error(py, "read", &path, &e))?;
    // as the command line reads it: UTF-8, or UTF-16 after its byte-order mark
    let text = logs::decode_text(bytes).map_err(|e| {
        let message = format!("{}: {e}", path.display());
        raise(py, InputError::new_err(message.clone()), &message, None)
    })?;
    let log = py.detach(|| logs::read_log(&text, &options)).map_err(|e| {
        let message = format!("{}: {e}", path.display());
        raise(py, InputError::new_err(message.clone()), &message, None)
    })?;
    let n = log.positions.len();
    let mut centres = Vec::with_capacity(3 * n);
    let mut quats = Vec::with_capacity(4 * n);
    let mut stamps = Vec::with_capacity(n);
    let (mut omega, mut velocity, mut tangent) = (
        vec![f64::NAN; 3 * n],
        vec![f64::NAN; 3 * n],
        vec![f64::NAN; 3 * n],
    );
    let (mut any_omega, mut any_velocity, mut any_tangent) = (false, false, false);
    for (i, p) in log.positions.iter().enumerate() {
        centres.extend_from_slice(p.center.as_slice());
        let q = p.rotation;
        // scalar last, as SciPy's as_quat() and the rest of this package
        quats.extend_from_slice(&[q.i, q.j, q.k, q.w]);
        stamps.push(p.time.unwrap_or(f64::NAN));
        let w = p.velocity.map(|v| match v {
            rational_motion::Velocity::Fixed(w) => w,
            // the fixed frame's ω is the body's rotated by the pose
            rational_motion::Velocity::Body(w) => nalgebra::UnitQuaternion::from_quaternion(q) * w,
            rational_motion::Velocity::Quaternion(u) => {
                rational_motion::quat::angular_velocity_fixed(&q, &u)
            }
        });
        for (slot, value, any) in [
            (&mut omega, w, &mut any_omega),
            (&mut velocity, p.linear_velocity, &mut any_velocity),
            (&mut tangent, p.tangent, &mut any_tangent),
        ] {
            if let Some(v) = value {
                slot[3 * i..3 * i + 3].copy_from_slice(v.as_slice());
                *any = true;
            }
        }
    }
    let rows = |v: Vec<f64>, k: usize| -> PyResult<Py<PyAny>> {
        Ok(v.into_pyarray(py).reshape([n, k])?.into_any().unbind())
    };
    let d = PyDict::new(py);
    let timed = log.positions.iter().all(|p| p.time.is_some()) && n > 0;
    d.set_item(
        "times",
        if timed {
            stamps.into_pyarray(py).into_any().unbind()
        } else {
            py.None()
        },
    )?;
    d.set_item("positions", rows(centres, 3)?)?;
    d.set_item("quaternions", rows(quats, 4)?)?;
    for (name, v, any) in [
        ("angular_velocities", omega, any_omega),
        ("linear_velocities", velocity, any_velocity),
        ("tangents", tangent, any_tangent),
    ] {
        d.set_item(name, if any { rows(v, 3)? } else { py.None() })?;
    }
    d.set_item("format", log.format.name())?;
    d.set_item("dropped_repeats", log.dropped_repeats)?;
    Ok(d.into_any().unbind())
}

/// Evaluations at or above this many entries run on several threads (below it, starting
/// threads costs more than it saves: a thread starts in ≈ 20 µs, 10⁴ poses take ≈ 400 µs).
const PARALLEL_FROM: usize = 1 << 14;

/// Runs `run` over `xs` with its `A` and `B` outputs per entry in `a` and `b`, in chunks on the
/// machine's threads for long inputs; the error is the earliest chunk's.
fn evaluate<const A: usize, const B: usize>(
    xs: &[f64],
    a: &mut [f64],
    b: &mut [f64],
    run: &(impl Fn(&[f64], &mut [f64], &mut [f64]) -> Result<(), Error> + Sync),
) -> Result<(), Error> {
    // the thread count once per process (it reads the scheduler's affinity and cgroup limits),
    // and not at all for the short inputs most calls are
    static THREADS: std::sync::OnceLock<usize> = std::sync::OnceLock::new();
    if xs.len() < PARALLEL_FROM {
        return run(xs, a, b);
    }
    let threads = *THREADS
        .get_or_init(|| std::thread::available_parallelism().map_or(1, std::num::NonZero::get));
    if threads < 2 {
        return run(xs, a, b);
    }
    let chunk = xs.len().div_ceil(threads);
    std::thread::scope(|s| {
        // B = 0 (one output): every thread gets the empty slice for b
        let bs: Vec<&mut [f64]> = if B == 0 {
            xs.chunks(chunk)
                .map(|_| -> &mut [f64] { &mut [] })
                .collect()
        } else {
            b.chunks_mut(chunk * B).collect()
        };
        let handles: Vec<_> = xs
            .chunks(chunk)
            .zip(a.chunks_mut(chunk * A))
            .zip(bs)
            .map(|((xs, a), b)| s.spawn(move || run(xs, a, b)))
            .collect();
        // joined in order, so the first error reported is the earliest chunk's; a worker's
        // panic (a bug: nothing there indexes out of bounds) goes on as this thread's, which
        // PyO3 raises as PanicException, never as arrays left partly unwritten
        let mut result = Ok(());
        for h in handles {
            let r = h
                .join()
                .unwrap_or_else(|payload| std::panic::resume_unwind(payload));
            if result.is_ok() {
                result = r;
            }
        }
        result
    })
}

/// The chunk kernel of [`evaluate`] that applies `f` to each entry.
fn per_entry<const A: usize, const B: usize>(
    f: impl Fn(f64) -> Result<([f64; A], [f64; B]), Error> + Sync,
) -> impl Fn(&[f64], &mut [f64], &mut [f64]) -> Result<(), Error> + Sync {
    move |xs, a, b| {
        for (i, x) in xs.iter().enumerate() {
            let (va, vb) = f(*x)?;
            a[i * A..(i + 1) * A].copy_from_slice(&va);
            b[i * B..(i + 1) * B].copy_from_slice(&vb);
        }
        Ok(())
    }
}

/// The library's vectorised batch `batch` (`poses_into`, `states_into`, `points_into`) over
/// `xs`, a block at a time into a stack buffer, with `put(i, value, a_i, b_i)` writing entry
/// `i`'s `A` and `B` outputs; the error is the batch's.
fn in_blocks<T: Copy, const A: usize, const B: usize>(
    fill: T,
    batch: impl Fn(&[f64], &mut [T]) -> Result<(), Error>,
    put: impl Fn(&T, &mut [f64], &mut [f64]),
) -> impl Fn(&[f64], &mut [f64], &mut [f64]) -> Result<(), Error> {
    move |xs, a, b| {
        const BLOCK: usize = 256;
        let mut values = [fill; BLOCK];
        for (j, block) in xs.chunks(BLOCK).enumerate() {
            let values = &mut values[..block.len()];
            batch(block, values)?;
            for (i, v) in values.iter().enumerate() {
                let e = j * BLOCK + i;
                put(v, &mut a[e * A..(e + 1) * A], &mut b[e * B..(e + 1) * B]);
            }
        }
        Ok(())
    }
}

/// A C-contiguous float64 array of any shape from `obj` (a number, a sequence or an array;
/// `numpy.asarray(obj, "float64", "C")`, which copies only what is not already that).
fn float_array<'py>(
    py: Python<'py>,
    name: &str,
    obj: &Bound<'py, PyAny>,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let numpy = py.import("numpy")?;
    let array = numpy
        .call_method1("asarray", (obj, "float64", "C"))
        .map_err(|e| input_error(py, format!("{name} cannot be read as float64 numbers: {e}")))?;
    array
        .cast_into::<PyArrayDyn<f64>>()
        .map_err(|e| input_error(py, format!("{name}: {e}")))
}

/// Whether a float array is a scalar (0 dimensions); an error for more than one dimension.
fn is_scalar(py: Python<'_>, name: &str, a: &PyReadonlyArrayDyn<'_, f64>) -> PyResult<bool> {
    match a.ndim() {
        0 | 1 => Ok(a.ndim() == 0),
        d => Err(input_error(
            py,
            format!(
                "{name} has {d} dimensions (shape {:?}); give a number or a 1-dimensional array",
                a.shape()
            ),
        )),
    }
}

/// A serde value as Python objects (dicts, lists, floats, ints, strings, None).
fn to_python(py: Python<'_>, v: &serde_json::Value) -> PyResult<Py<PyAny>> {
    use serde_json::Value;
    Ok(match v {
        Value::Null => py.None(),
        Value::Bool(b) => b.into_pyobject(py)?.to_owned().into_any().unbind(),
        Value::Number(x) => match (x.as_i64(), x.as_f64()) {
            (Some(i), _) => i.into_pyobject(py)?.into_any().unbind(),
            (None, Some(f)) => f.into_pyobject(py)?.into_any().unbind(),
            _ => py.None(),
        },
        Value::String(s) => s.into_pyobject(py)?.into_any().unbind(),
        Value::Array(a) => {
            let items: PyResult<Vec<Py<PyAny>>> = a.iter().map(|x| to_python(py, x)).collect();
            PyList::new(py, items?)?.into_any().unbind()
        }
        Value::Object(o) => {
            let d = PyDict::new(py);
            for (k, x) in o {
                d.set_item(k, to_python(py, x)?)?;
            }
            d.into_any().unbind()
        }
    })
}

/// Writes `bytes` to `path` through a temporary file beside it, renamed over it at the end:
/// a failed write never leaves a half-written or destroyed file.
fn write_atomically(path: &Path, bytes: &[u8]) -> std::io::Result<()> {
    let name = path
        .file_name()
        .map_or_else(|| "output".into(), |n| n.to_string_lossy().into_owned());
    let tmp: PathBuf = path.with_file_name(format!(".{name}.{}.tmp", std::process::id()));
    let result = std::fs::write(&tmp, bytes).and_then(|()| std::fs::rename(&tmp, path));
    if result.is_err() {
        let _ = std::fs::remove_file(&tmp);
    }
    result
}

fn io_error(py: Python<'_>, action: &str, path: &Path, e: &std::io::Error) -> PyErr {
    let message = format!("cannot {action} {}: {e}", path.display());
    raise(
        py,
        MotionFileError::new_err(message.clone()),
        &message,
        None,
    )
}

/// A fitted rational motion (see the package docs).
#[pyclass(frozen, module = "rational_motion")]
struct Motion {
    inner: RationalMotion,
}

impl Motion {
    /// `run` over the entries of `x` (times when `timed`, else parameters) with an `(m, A)`
    /// and an `(m, B)` output array (`(A,)` and `(B,)` for a number). The entries are read in
    /// place (one conversion to contiguous float64 at most), the outputs are NumPy's own
    /// uninitialised arrays written once, and the GIL is released while they are computed.
    fn batch<const A: usize, const B: usize>(
        &self,
        py: Python<'_>,
        x: &Bound<'_, PyAny>,
        timed: bool,
        run: &(impl Fn(&[f64], &mut [f64], &mut [f64]) -> Result<(), Error> + Sync),
    ) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let name = if timed { "times" } else { "u" };
        let array = float_array(py, name, x)?;
        let ro = array.readonly();
        let scalar = is_scalar(py, name, &ro)?;
        let xs = ro
            .as_slice()
            .map_err(|e| input_error(py, format!("{name}: {e}")))?;
        let m = &self.inner;
        if timed {
            times_within(m, xs).map_err(|e| library_error(py, &e, Kind::Evaluate))?;
        }
        let (a, b) = (
            empty(py, xs.len(), A, scalar)?,
            empty(py, xs.len(), B, scalar)?,
        );
        {
            let (mut aw, mut bw) = (a.readwrite(), b.readwrite());
            let as_ = aw
                .as_slice_mut()
                .map_err(|e| input_error(py, e.to_string()))?;
            let bs = bw
                .as_slice_mut()
                .map_err(|e| input_error(py, e.to_string()))?;
            py.detach(|| evaluate::<A, B>(xs, as_, bs, run))
                .map_err(|e| library_error(py, &e, Kind::Evaluate))?;
        }
        Ok((a.into_any().unbind(), b.into_any().unbind()))
    }
}

/// `points` (a body point's places) if every coordinate is finite; else the
/// [`EvaluationError`] naming the first entry where it is not (a point so far from the body's
/// origin that its coordinates overflow).
fn finite_points(
    py: Python<'_>,
    points: Py<PyAny>,
    body_point: [f64; 3],
    what: &str,
    at: &Bound<'_, PyAny>,
) -> PyResult<Py<PyAny>> {
    let array = points.bind(py).cast::<PyArrayDyn<f64>>()?.readonly();
    let values = array
        .as_slice()
        .map_err(|e| input_error(py, e.to_string()))?;
    match values.iter().position(|x| !x.is_finite()) {
        None => Ok(points),
        Some(j) => {
            let index = j / 3;
            let value = float_array(py, what, at)?
                .readonly()
                .as_slice()
                .ok()
                .and_then(|s| s.get(index).copied())
                .unwrap_or(f64::NAN);
            let message = format!(
                "body point {body_point:?} at {what} {value} (entry {index}) is too far out: its place is not finite (the coordinates overflow); give a point within about 1e150 of the body's origin"
            );
            Err(raise(
                py,
                EvaluationError::new_err(message.clone()),
                &message,
                Some(index),
            ))
        }
    }
}

/// An uninitialised float64 array of `m` rows of `k` (or `k` numbers for a scalar input):
/// `numpy.empty`, which every caller then writes in full.
fn empty<'py>(
    py: Python<'py>,
    m: usize,
    k: usize,
    scalar: bool,
) -> PyResult<Bound<'py, PyArrayDyn<f64>>> {
    let numpy = py.import("numpy")?;
    let shape: Vec<usize> = if scalar { vec![k] } else { vec![m, k] };
    Ok(numpy
        .call_method1("empty", (shape, "float64"))?
        .cast_into::<PyArrayDyn<f64>>()?)
}

/// Refuses a time outside the motion's times (or any time on a motion without times),
/// naming the first such entry, as the library's batch evaluation does.
fn times_within(m: &RationalMotion, ts: &[f64]) -> Result<(), Error> {
    let Some((first, last)) = m.time_range() else {
        return Err(Error::NoTime(
            "the motion has no times: fit positions with times to evaluate it at times, or use at_u".into(),
        ));
    };
    match ts.iter().position(|t| !(*t >= first && *t <= last)) {
        Some(index) => Err(Error::TimeOutOfRange {
            index,
            time: ts[index],
            first,
            last,
        }),
        None => Ok(()),
    }
}

fn quaternion_out(q: &nalgebra::UnitQuaternion<f64>, scalar_first: bool) -> [f64; 4] {
    let c = q.coords; // [x, y, z, w]
    if scalar_first {
        [c.w, c.x, c.y, c.z]
    } else {
        [c.x, c.y, c.z, c.w]
    }
}

#[pymethods]
impl Motion {
    /// Positions (m, 3) and unit quaternions (m, 4) at the times `t`.
    #[pyo3(signature = (t, *, scalar_first=false))]
    fn at_times(
        &self,
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        scalar_first: bool,
    ) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let m = &self.inner;
        // the library's batch evaluation, writing each pose into the two arrays
        self.batch::<3, 4>(py, t, true, &|ts, a, b| {
            m.poses_at_times_with(ts, |i, pose| {
                a[3 * i..3 * i + 3].copy_from_slice(pose.translation.vector.as_slice());
                b[4 * i..4 * i + 4].copy_from_slice(&quaternion_out(&pose.rotation, scalar_first));
            })
        })
    }

    /// `at_times(t)`.
    #[pyo3(signature = (t, *, scalar_first=false))]
    fn __call__(
        &self,
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        scalar_first: bool,
    ) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        self.at_times(py, t, scalar_first)
    }

    /// Positions and unit quaternions at the motion's parameters `u` (position ℓ at
    /// `key_parameters()[ℓ]`: u = ℓ in the key layout unless an interval is cut into pieces,
    /// k or k + t₂ in the triple layout).
    #[pyo3(signature = (u, *, scalar_first=false))]
    fn at_u(
        &self,
        py: Python<'_>,
        u: &Bound<'_, PyAny>,
        scalar_first: bool,
    ) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let m = &self.inner;
        self.batch::<3, 4>(
            py,
            u,
            false,
            &in_blocks::<_, 3, 4>(
                Isometry3::identity(),
                |us, out| m.poses_into(us, out),
                |p, a, b| {
                    a.copy_from_slice(p.translation.vector.as_slice());
                    b.copy_from_slice(&quaternion_out(&p.rotation, scalar_first));
                },
            ),
        )
    }

    /// The centre's linear velocity (m, 3) and the fixed-frame angular velocity (m, 3) at the
    /// times `t`, per time unit.
    fn velocities(&self, py: Python<'_>, t: &Bound<'_, PyAny>) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let m = &self.inner;
        self.batch::<3, 3>(
            py,
            t,
            true,
            &per_entry(|tau| {
                let s = m.state_at_time(tau)?;
                let (v, w) = (s.linear_velocity, s.angular_velocity);
                Ok(([v.x, v.y, v.z], [w.x, w.y, w.z]))
            }),
        )
    }

    /// The linear and angular velocity at the parameters `u`, per unit of u.
    fn velocities_at_u(
        &self,
        py: Python<'_>,
        u: &Bound<'_, PyAny>,
    ) -> PyResult<(Py<PyAny>, Py<PyAny>)> {
        let m = &self.inner;
        self.batch::<3, 3>(
            py,
            u,
            false,
            &in_blocks::<_, 3, 3>(
                State {
                    pose: Isometry3::identity(),
                    linear_velocity: Vector3::zeros(),
                    angular_velocity: Vector3::zeros(),
                },
                |us, out| m.states_into(us, out),
                |s, a, b| {
                    a.copy_from_slice(s.linear_velocity.as_slice());
                    b.copy_from_slice(s.angular_velocity.as_slice());
                },
            ),
        )
    }

    /// Where the body point `body_point` (body coordinates) is at the times `t`: (m, 3).
    fn point(
        &self,
        py: Python<'_>,
        t: &Bound<'_, PyAny>,
        body_point: [f64; 3],
    ) -> PyResult<Py<PyAny>> {
        let p = Point3::from(body_point);
        let m = &self.inner;
        let (a, _) = self.batch::<3, 0>(py, t, true, &|ts, a, _| {
            m.poses_at_times_with(ts, |i, pose| {
                a[3 * i..3 * i + 3].copy_from_slice((pose * p).coords.as_slice());
            })
        })?;
        finite_points(py, a, body_point, "time", t)
    }

    /// The body point's place at the parameters `u`: (m, 3).
    fn point_at_u(
        &self,
        py: Python<'_>,
        u: &Bound<'_, PyAny>,
        body_point: [f64; 3],
    ) -> PyResult<Py<PyAny>> {
        let p = Point3::from(body_point);
        let m = &self.inner;
        let (a, _) = self.batch::<3, 0>(
            py,
            u,
            false,
            &in_blocks::<_, 3, 0>(
                Point3::origin(),
                |us, out| m.points_into(us, p, out),
                |x, a, _| a.copy_from_slice(x.coords.as_slice()),
            ),
        )?;
        finite_points(py, a, body_point, "u", u)
    }

    /// The first and last key time, or None for a motion without times.
    #[getter]
    fn time_range(&self) -> Option<(f64, f64)> {
        self.inner.time_range()
    }

    /// The parameter range (0, N) of `at_u`.
    #[getter]
    fn u_range(&self) -> (f64, f64) {
        self.inner.range()
    }

    /// Number of segments.
    #[getter]
    fn segments(&self) -> usize {
        self.inner.segment_count()
    }

    /// Number of positions the motion passes.
    #[getter]
    fn positions(&self) -> usize {
        self.inner.position_count()
    }

    /// The parameters u at which the motion passes its positions.
    #[getter]
    fn key_parameters<'py>(&self, py: Python<'py>) -> Bound<'py, PyArray1<f64>> {
        self.inner.key_parameters().into_pyarray(py)
    }

    /// "keys" or "triples": how the segments lie over the positions.
    #[getter]
    fn layout(&self) -> String {
        self.inner.layout().to_string()
    }

    /// Whether the last segment's middle point is an auxiliary pose, not a position (an even
    /// count of timed positions with every angular velocity given, in the triple layout).
    #[getter]
    fn auxiliary_middle(&self) -> bool {
        self.inner.auxiliary_middle()
    }

    /// The fit's warnings (implausible segments), as messages naming the positions.
    #[getter]
    fn warnings(&self) -> Vec<String> {
        self.inner
            .warnings()
            .iter()
            .map(ToString::to_string)
            .collect()
    }

    /// Per segment, what the construction found, as a list of dicts, each with `segment` and
    /// `positions` (the first and last position it spans). Key layout: `construction` "key
    /// spline", `rotation_sources` and `center_sources` of those two positions ("given",
    /// "estimated", "rest"; an interval cut into several segments where its centre would
    /// stray gives each of them its two positions). Triple layout: `construction` "closed form"
    /// or "minimal energy", `t2`, `beta` (three tangent lengths), `energy`,
    /// `velocity_sources`, `admissible`, `nonpositive_beta`.
    #[getter]
    fn diagnostics(&self, py: Python<'_>) -> PyResult<Py<PyAny>> {
        let m = &self.inner;
        let list = PyList::empty(py);
        for k in 0..m.segment_count() {
            let d = PyDict::new(py);
            d.set_item("segment", k)?;
            // the positions at the ends of the interval the segment lies on: an interval
            // cut into pieces (maths (K8)) has several segments, so k is not the interval
            let (first, last) = m.segment_positions(k);
            d.set_item("positions", (first, last))?;
            if let Some(keys) = m.key_diagnostics() {
                fn names<T: ToString>(sources: &[T]) -> Vec<String> {
                    sources.iter().map(ToString::to_string).collect()
                }
                d.set_item("construction", "key spline")?;
                let rotation = keys.rotation_sources.get(first..=last).unwrap_or_default();
                d.set_item("rotation_sources", names(rotation))?;
                let centre = keys.center_sources.get(first..=last).unwrap_or_default();
                d.set_item("center_sources", names(centre))?;
            } else if let Some(s) = m.diagnostics().get(k) {
                let construction = if s.closed_form {
                    "closed form"
                } else {
                    "minimal energy"
                };
                d.set_item("construction", construction)?;
                d.set_item("t2", s.t2)?;
                d.set_item("beta", s.beta.to_vec())?;
                d.set_item("energy", s.energy.total)?;
                let sources: Vec<String> =
                    s.velocity_sources.iter().map(ToString::to_string).collect();
                d.set_item("velocity_sources", sources)?;
                d.set_item("admissible", s.admissible)?;
                d.set_item("nonpositive_beta", s.nonpositive_beta.to_vec())?;
            }
            list.append(d)?;
        }
        Ok(list.into_any().unbind())
    }

    /// The check `ratmotion check` runs, as a dict (`ok`, `problems`, `warnings`, per segment
    /// and per junction), with the corners of the body box `[lo, hi]` as the G¹ test points.
    #[pyo3(signature = (box_lo=[0.0, 0.0, 0.0], box_hi=[1.0, 1.0, 1.0]))]
    fn check(&self, py: Python<'_>, box_lo: [f64; 3], box_hi: [f64; 3]) -> PyResult<Py<PyAny>> {
        let m = &self.inner;
        let report = py.detach(|| {
            rational_motion_cli::check::check_report(m, Point3::from(box_lo), Point3::from(box_hi))
        });
        let value = serde_json::to_value(&report)
            .map_err(|e| input_error(py, format!("check report: {e}")))?;
        to_python(py, &value)
    }

    /// The motion file (JSON) as a string: what `save` writes and `ratmotion` reads.
    fn to_json(&self, py: Python<'_>) -> PyResult<String> {
        self.inner
            .to_json()
            .map_err(|e| library_error(py, &e, Kind::File))
    }

    /// Reads a motion from the text of a motion file.
    #[staticmethod]
    fn from_json(py: Python<'_>, text: &str) -> PyResult<Self> {
        let inner = py
            .detach(|| RationalMotion::from_json(text))
            .map_err(|e| library_error(py, &e, Kind::File))?;
        Ok(Self { inner })
    }

    /// Writes the motion file to `path` (through a temporary file: a failure leaves any
    /// existing file as it was).
    fn save(&self, py: Python<'_>, path: PathBuf) -> PyResult<()> {
        let text = self.to_json(py)?;
        write_atomically(&path, text.as_bytes()).map_err(|e| io_error(py, "write", &path, &e))
    }

    /// Reads the motion file at `path` (written by `save` or by `ratmotion fit`).
    #[staticmethod]
    fn load(py: Python<'_>, path: PathBuf) -> PyResult<Self> {
        let text = std::fs::read_to_string(&path).map_err(|e| io_error(py, "read", &path, &e))?;
        Self::from_json(py, &text).map_err(|e| {
            let message = format!("{}: {}", path.display(), e.value(py));
            raise(
                py,
                MotionFileError::new_err(message.clone()),
                &message,
                None,
            )
        })
    }

    /// Writes the paths of `points` (body coordinates, (k, 3)) as CAD curves: `format`
    /// "step", "iges", "nurbs" (JSON NURBS with each knot's time) or "bezier" (JSON rational
    /// Bézier pieces), lengths in `units` "mm" or "m" (the motion's coordinates are taken to
    /// be in that unit).
    #[pyo3(signature = (path, points, format="step", units="mm"))]
    fn export(
        &self,
        py: Python<'_>,
        path: PathBuf,
        points: PyReadonlyArray2<'_, f64>,
        format: &str,
        units: &str,
    ) -> PyResult<()> {
        let pts: Vec<Point3<f64>> = rows::<3>(py, "points", &points, None, false)?
            .into_iter()
            .flatten()
            .map(Point3::from)
            .collect();
        let format = match format {
            "step" => ExportFormat::Step,
            "iges" => ExportFormat::Iges,
            "nurbs" => ExportFormat::Nurbs,
            "bezier" => ExportFormat::Json,
            other => {
                return Err(input_error(
                    py,
                    format!("format={other:?}: give \"step\", \"iges\", \"nurbs\" or \"bezier\""),
                ));
            }
        };
        let unit = match units {
            "mm" => LengthUnit::Millimetre,
            "m" => LengthUnit::Metre,
            other => {
                return Err(input_error(
                    py,
                    format!("units={other:?}: give \"mm\" or \"m\""),
                ));
            }
        };
        let options = rational_motion_cli::writers::export_options(Some(&path), unit);
        let m = &self.inner;
        let mut out = Vec::new();
        py.detach(|| write_export_with(m, &pts, format, &options, &mut out))
            .map_err(|e| {
                // the CLI's words name its flag; here the point is an argument
                let message = e.to_string().replacen("--point ", "body point ", 1);
                raise(py, ExportError::new_err(message.clone()), &message, None)
            })?;
        write_atomically(&path, &out).map_err(|e| io_error(py, "write", &path, &e))
    }

    fn __repr__(&self) -> String {
        let m = &self.inner;
        match m.time_range() {
            Some((a, b)) => format!(
                "<rational_motion.Motion: {} segments through {} positions, times {a} … {b}, {} layout>",
                m.segment_count(),
                m.position_count(),
                m.layout()
            ),
            None => format!(
                "<rational_motion.Motion: {} segments through {} positions, u in 0 … {}, {} layout>",
                m.segment_count(),
                m.position_count(),
                m.range().1,
                m.layout()
            ),
        }
    }
}

/// The extension module `rational_motion._native`.
#[pymodule]
fn _native(m: &Bound<'_, PyModule>) -> PyResult<()> {
    let py = m.py();
    m.add_function(wrap_pyfunction!(fit, m)?)?;
    m.add_function(wrap_pyfunction!(read_log, m)?)?;
    m.add_class::<Motion>()?;
    m.add("RationalMotionError", py.get_type::<RationalMotionError>())?;
    m.add("InputError", py.get_type::<InputError>())?;
    m.add("FitError", py.get_type::<FitError>())?;
    m.add("EvaluationError", py.get_type::<EvaluationError>())?;
    m.add("MotionFileError", py.get_type::<MotionFileError>())?;
    m.add("ExportError", py.get_type::<ExportError>())?;
    m.add("__version__", env!("CARGO_PKG_VERSION"))?;
    Ok(())
}
