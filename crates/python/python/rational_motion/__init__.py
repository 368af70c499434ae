"""Exact rational rigid-body motions through poses, in NumPy's idiom.

``fit`` takes positions, rotations and (optionally) times, velocities and tangents as
arrays and returns a :class:`Motion`: a G¹ (C² in the default layout) rational motion of
degree six through every pose. Evaluating it takes arrays of times and returns arrays,
vectorised in Rust with the GIL released. The motion saves to the same motion file the
``ratmotion`` command line reads and writes, and exports body-point paths to STEP, IGES and
NURBS JSON.

>>> import numpy as np, rational_motion as rm
>>> positions = np.array([[0.0, 0.0, 0.0], [1.0, 0.0, 0.0], [2.0, 1.0, 0.0], [3.0, 1.0, 0.5]])
>>> angles = np.array([0.0, 0.3, 0.8, 1.0])          # turns about z
>>> quats = np.stack([np.cos(angles / 2), 0 * angles, 0 * angles, np.sin(angles / 2)], axis=1)
>>> m = rm.fit(positions, quats, times=[0.0, 1.0, 2.0, 3.0], scalar_first=True)
>>> p, q = m([0.0, 1.5, 3.0])                         # positions (3, 3), quaternions (3, 4)
>>> bool(np.allclose(p[[0, 2]], positions[[0, 3]]))   # it passes the keys at their times
True
>>> q.shape                                           # scalar last, as SciPy's as_quat()
(3, 4)

Errors are :class:`RationalMotionError` (a ``ValueError``) subclasses with the messages of
the command line and ``position``, ``segment`` and ``index`` attributes naming where.
"""

from __future__ import annotations

import os
from typing import Any, Optional, Sequence, Tuple, Union

import numpy as np

from . import _native
from ._native import (
    EvaluationError,
    ExportError,
    FitError,
    InputError,
    MotionFileError,
    RationalMotionError,
)

__version__: str = _native.__version__

__all__ = [
    "fit",
    "read_log",
    "Motion",
    "RationalMotionError",
    "InputError",
    "FitError",
    "EvaluationError",
    "MotionFileError",
    "ExportError",
]

ArrayLike = Any
PathLike = Union[str, "os.PathLike[str]"]


def _error(message: str) -> InputError:
    err = InputError(message)
    err.position = None
    err.segment = None
    err.index = None
    return err


def _float_array(name: str, x: ArrayLike, shape: Tuple[Optional[int], ...]) -> np.ndarray:
    """``x`` as a float64 array of ``shape`` (None: any length), or InputError naming it."""
    try:
        a = np.asarray(x)
    except Exception as e:  # a ragged list, an object numpy cannot hold
        raise _error(f"{name} cannot be read as an array: {e}") from None
    if a.dtype.kind not in "biuf":
        raise _error(
            f"{name} has dtype {a.dtype}; give real numbers (float64, or integers to convert)"
        )
    a = a.astype(np.float64, copy=False)
    wanted = "(" + ", ".join("n" if s is None else str(s) for s in shape) + ("," if len(shape) == 1 else "") + ")"
    if a.ndim != len(shape) or any(s is not None and s != d for s, d in zip(shape, a.shape)):
        raise _error(f"{name} has shape {a.shape}; give an array of shape {wanted}")
    return a


def _is_scipy_rotation(r: Any) -> bool:
    # duck-typed, so that SciPy is never imported here: a Rotation is whatever
    # scipy.spatial.transform makes that has as_quat
    return type(r).__module__.startswith("scipy.spatial.transform") and hasattr(r, "as_quat")


def _quaternions_wxyz(rotations: Any, scalar_first: Optional[bool], n: int) -> np.ndarray:
    if _is_scipy_rotation(rotations):
        if scalar_first is not None:
            raise _error(
                "scalar_first applies to quaternion arrays; a scipy Rotation carries its own order"
            )
        if getattr(rotations, "single", False):
            raise _error("rotations is a single Rotation; give one per position (Rotation of length n)")
        xyzw = np.asarray(rotations.as_quat(), dtype=np.float64)  # SciPy's default: scalar last
        return np.ascontiguousarray(xyzw[:, [3, 0, 1, 2]])
    q = _float_array("rotations", rotations, (n, 4))
    if scalar_first is None:
        raise _error(
            "rotations is an (n, 4) array of quaternions: say which order it is in with "
            "scalar_first=True ([w, x, y, z]) or scalar_first=False ([x, y, z, w], SciPy's "
            "as_quat() and ROS's order); a guess could misread every rotation"
        )
    if not scalar_first:
        q = q[:, [3, 0, 1, 2]]
    return np.ascontiguousarray(q)


def fit(
    positions: Union[ArrayLike, dict],
    rotations: Any = None,
    times: Optional[ArrayLike] = None,
    angular_velocities: Optional[ArrayLike] = None,
    linear_velocities: Optional[ArrayLike] = None,
    tangents: Optional[ArrayLike] = None,
    method: str = "natural",
    *,
    scalar_first: Optional[bool] = None,
    layout: str = "auto",
    coupled: bool = False,
    delta: float = 0.5,
    frame: str = "local",
    body_size: Optional[float] = None,
    betas: Optional[Sequence[float]] = None,
    strict: bool = False,
) -> "Motion":
    """Fit a rational motion of degree six through poses.

    Parameters
    ----------
    positions : array_like, shape (n, 3), or the dict ``read_log`` returns
        The body's centre (origin) at each pose, n >= 2. Or a log as ``read_log`` read it,
        alone: ``rm.fit(rm.read_log(path))`` fits its positions, quaternions (scalar last),
        times and velocity columns, as ``ratmotion fit path`` does.
    rotations : array_like, shape (n, 4), or scipy.spatial.transform.Rotation
        Unit quaternions (any sign; they are normalised and sign-aligned), in the order
        ``scalar_first`` names, or a SciPy ``Rotation`` of length n. Required unless
        ``positions`` is a log.
    times : array_like, shape (n,), optional
        Increasing key times. With times the motion passes each pose at its time, is
        evaluated by time (``m(t)``) and velocities are per time unit.
    angular_velocities : array_like, shape (n, 3), optional
        Fixed-frame angular velocities (rad per time unit with times); a row of NaN means
        "not given" at that pose.
    linear_velocities : array_like, shape (n, 3), optional
        The centre's velocities; NaN rows as above.
    tangents : array_like, shape (n, 3), optional
        The centre's tangent directions (their lengths are chosen); NaN rows as above.
    method : {"natural", "fixed", "deg4", "deg5", "deg6", "speeds"}
        How the tangent lengths are chosen in the triple layout (the source's construction,
        used where every angular velocity is given at an odd count, or with times at any
        count from four); the key layout (the
        default for pose-only and recorded data) does not use it.
    scalar_first : bool
        Required with a quaternion array: True for ``[w, x, y, z]``, False for
        ``[x, y, z, w]`` (SciPy's and ROS's order). There is no default, since a guess
        misreads every rotation silently.
    layout : {"auto", "keys", "triples"}
        "keys": one segment per interval (several over a long interval where the centre
        would stray from its spline), a C² spline (any n). "triples": the source's
        segments over three positions (odd n). "auto" picks as the command line does.
    coupled : bool
        For "deg5"/"deg6": make every body point's path G¹, not only the centre's.
    delta : float
        The stretch/bend weight δ in [0, 1] of the energy minimisers.
    frame : {"local", "given"}
        Fit each segment in a local frame (frame invariant) or in the given coordinates.
    body_size : float, optional
        The length ρ that weighs rotation against translation in the knots without times.
    betas : sequence of float, optional
        One tangent length per position for ``method="fixed"``.
    strict : bool
        Refuse inadmissible data, any β <= 0, and any fit with a warning.

    Returns
    -------
    Motion

    Raises
    ------
    InputError
        Arrays of the wrong shape or dtype, non-finite values, zero quaternions, times that
        do not increase, options that do not fit together.
    FitError
        Data the fit refuses (a turn of more than 180° between keys, a velocity against the
        keys, strict-mode failures); the message names the position and what to do.

    Examples
    --------
    >>> import numpy as np, rational_motion as rm
    >>> t = np.linspace(0.0, 2.0, 9)
    >>> pos = np.stack([np.cos(t), np.sin(t), 0.1 * t], axis=1)
    >>> quat_xyzw = np.stack([0 * t, 0 * t, np.sin(t / 2), np.cos(t / 2)], axis=1)
    >>> m = rm.fit(pos, quat_xyzw, times=t, scalar_first=False)
    >>> m.segments, m.layout
    (8, 'keys')
    >>> p, q = m(1.0)
    >>> float(np.linalg.norm(p - [np.cos(1.0), np.sin(1.0), 0.1])) < 1e-3
    True
    """
    if isinstance(positions, dict):
        log = positions
        if "positions" not in log or "quaternions" not in log:
            raise _error(
                "positions is a dict without \"positions\" and \"quaternions\": give the "
                "dict read_log returns, or the positions as an (n, 3) array"
            )
        for name, given in [
            ("rotations", rotations),
            ("times", times),
            ("angular_velocities", angular_velocities),
            ("linear_velocities", linear_velocities),
            ("tangents", tangents),
            ("scalar_first", scalar_first),
        ]:
            if given is not None:
                raise _error(
                    f"fit(log) takes {name} from the log: leave it out, or give the log's "
                    "arrays one by one"
                )
        positions, rotations, scalar_first = log["positions"], log["quaternions"], False
        times = log.get("times")
        angular_velocities = log.get("angular_velocities")
        linear_velocities = log.get("linear_velocities")
        tangents = log.get("tangents")
    elif rotations is None:
        raise _error(
            "fit() needs the rotations: an (n, 4) quaternion array with scalar_first, or a "
            "SciPy Rotation (or give the dict read_log returns alone)"
        )
    c = _float_array("positions", positions, (None, 3))
    n = c.shape[0]
    q = _quaternions_wxyz(rotations, scalar_first, n)
    if q.shape != (n, 4):
        raise _error(f"rotations has {q.shape[0]} rotations; give one per position ({n})")
    t = None if times is None else np.ascontiguousarray(_float_array("times", times, (n,)))
    def optional(name: str, a: Optional[ArrayLike]) -> Optional[np.ndarray]:
        return None if a is None else _float_array(name, a, (n, 3))
    native = _native.fit(
        c,
        q,
        t,
        optional("angular_velocities", angular_velocities),
        optional("linear_velocities", linear_velocities),
        optional("tangents", tangents),
        method=method,
        layout=layout,
        coupled=coupled,
        delta=float(delta),
        frame=frame,
        body_size=None if body_size is None else float(body_size),
        betas=None if betas is None else [float(b) for b in betas],
        strict=strict,
    )
    return Motion._wrap(native)


def read_log(
    path: PathLike,
    input_format: str = "auto",
    *,
    times: Optional[ArrayLike] = None,
    dt: Optional[float] = None,
    euler: Optional[str] = None,
    degrees: bool = False,
    drop_repeated_times: bool = False,
) -> dict:
    r"""Read a recorded log as ``ratmotion fit`` reads it: TUM, KITTI, EuRoC, a CSV with a
    header naming its columns (ROS's ``rostopic echo -p`` export too), or a positions JSON
    file.

    Parameters
    ----------
    path : str or path-like
    input_format : {"auto", "tum", "kitti", "euroc", "csv", "json"}
        "auto" recognises the format only where the content says it (a header, TUM's header
        comment, twelve numbers a line); eight numbers a line without a header is refused,
        since the two quaternion orders cannot be told apart.
    times : array_like, optional
        One time per pose, for a log without times (KITTI's ``times.txt``).
    dt : float, optional
        A time step instead: the poses at 0, dt, 2 dt, ...
    euler : str, optional
        The convention of a CSV's ``e1,e2,e3`` columns, as SciPy names it ("xyz", "ZYX").
    degrees : bool
        Euler angles in degrees.
    drop_repeated_times : bool
        Keep the first of poses with the same time (else a repeated time is an error naming
        both lines).

    Returns
    -------
    dict
        ``times`` (n,) or None, ``positions`` (n, 3), ``quaternions`` (n, 4) scalar last as
        read, ``angular_velocities``, ``linear_velocities``, ``tangents`` ((n, 3) with NaN rows
        where a pose has none, or None), ``format`` and ``dropped_repeats``: what ``fit``
        takes, ``rm.fit(log)`` (or ``rm.fit(log["positions"], log["quaternions"],
        times=log["times"], scalar_first=False)``, to change an array first).

    Raises
    ------
    InputError
        A log that does not read, with the line and what to do.
    MotionFileError
        A file that cannot be read.

    Examples
    --------
    >>> import os, tempfile, rational_motion as rm
    >>> path = os.path.join(tempfile.mkdtemp(), "groundtruth.txt")
    >>> with open(path, "w") as f:
    ...     _ = f.write("# timestamp tx ty tz qx qy qz qw\n"
    ...                 "0.0 0 0 0 0 0 0 1\n0.5 1 0 0 0 0 0.2474 0.9689\n1.0 2 1 0 0 0 0.4794 0.8776\n")
    >>> log = rm.read_log(path)
    >>> log["format"], log["positions"].shape, log["times"].tolist()
    ('tum', (3, 3), [0.0, 0.5, 1.0])
    >>> m = rm.fit(log)
    >>> m.segments, m.time_range
    (2, (0.0, 1.0))
    """
    t = None if times is None else [float(x) for x in _float_array("times", times, (None,))]
    return _native.read_log(
        os.fspath(path),
        input_format,
        times=t,
        dt=None if dt is None else float(dt),
        euler=euler,
        degrees=degrees,
        drop_repeated_times=drop_repeated_times,
    )


def _rotation(quaternions_xyzw: np.ndarray) -> Any:
    try:
        from scipy.spatial.transform import Rotation
    except ImportError:
        raise ImportError(
            "as_rotation=True needs SciPy (pip install scipy); without it, use the quaternion array"
        ) from None
    return Rotation.from_quat(quaternions_xyzw)


class Motion:
    """A fitted rational motion: evaluate it by time or parameter, check, save, export.

    Evaluation takes a number or a 1-dimensional array and returns arrays: ``(m, 3)``
    positions and ``(m, 4)`` quaternions (scalar last unless ``scalar_first=True``; a
    number gives ``(3,)`` and ``(4,)``). Times outside ``time_range`` raise
    :class:`EvaluationError` naming the first such entry (``index``).

    >>> import numpy as np, rational_motion as rm
    >>> m = rm.fit([[0, 0, 0], [1, 0, 0], [1, 1, 0]], [[1, 0, 0, 0]] * 3,
    ...            times=[0, 1, 2], scalar_first=True)
    >>> m.time_range
    (0.0, 2.0)
    >>> v, w = m.velocities([0.0, 1.0])    # per time unit; w is the fixed-frame angular velocity
    >>> v.shape, float(abs(w).max())
    ((2, 3), 0.0)
    """

    __slots__ = ("_m",)

    def __init__(self) -> None:
        raise TypeError("make a Motion with rational_motion.fit(...) or Motion.load(path)")

    @classmethod
    def _wrap(cls, native: Any) -> "Motion":
        self = object.__new__(cls)
        self._m = native
        return self

    def at_times(self, t: ArrayLike, *, scalar_first: bool = False, as_rotation: bool = False):
        """Positions and rotations at the times ``t``: ``(positions, quaternions)``, or
        ``(positions, scipy Rotation)`` with ``as_rotation=True``."""
        p, q = self._m.at_times(t, scalar_first=scalar_first and not as_rotation)
        return (p, _rotation(q)) if as_rotation else (p, q)

    def __call__(self, t: ArrayLike, *, scalar_first: bool = False, as_rotation: bool = False):
        """``at_times(t)``."""
        return self.at_times(t, scalar_first=scalar_first, as_rotation=as_rotation)

    def at_u(self, u: ArrayLike, *, scalar_first: bool = False, as_rotation: bool = False):
        """Positions and rotations at the motion's parameters ``u`` in ``u_range`` (position
        ℓ at ``key_parameters[ℓ]``); the way to evaluate a motion fitted without times."""
        p, q = self._m.at_u(u, scalar_first=scalar_first and not as_rotation)
        return (p, _rotation(q)) if as_rotation else (p, q)

    def velocities(self, t: ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
        """The centre's linear velocity and the fixed-frame angular velocity at the times
        ``t``, per time unit: two ``(m, 3)`` arrays."""
        return self._m.velocities(t)

    def velocities_at_u(self, u: ArrayLike) -> Tuple[np.ndarray, np.ndarray]:
        """The linear and angular velocity at the parameters ``u``, per unit of u."""
        return self._m.velocities_at_u(u)

    def point(self, t: ArrayLike, body_point: ArrayLike) -> np.ndarray:
        """Where the body point ``body_point`` (body coordinates, 3 numbers) is at the times
        ``t``: ``(m, 3)``."""
        return self._m.point(t, _body_point(body_point))

    def point_at_u(self, u: ArrayLike, body_point: ArrayLike) -> np.ndarray:
        """The body point's place at the parameters ``u``: ``(m, 3)``."""
        return self._m.point_at_u(u, _body_point(body_point))

    @property
    def time_range(self) -> Optional[Tuple[float, float]]:
        """The first and last key time, or None for a motion fitted without times."""
        return self._m.time_range

    @property
    def u_range(self) -> Tuple[float, float]:
        """The parameter range ``(0, N)`` of ``at_u``."""
        return self._m.u_range

    @property
    def segments(self) -> int:
        """The number of segments."""
        return self._m.segments

    @property
    def position_count(self) -> int:
        """The number of poses the motion passes."""
        return self._m.positions

    @property
    def key_parameters(self) -> np.ndarray:
        """The parameters u at which the motion passes its poses."""
        return self._m.key_parameters

    @property
    def layout(self) -> str:
        """``"keys"`` or ``"triples"``: how the segments lie over the poses."""
        return self._m.layout

    @property
    def auxiliary_middle(self) -> bool:
        """Whether the last segment's middle point is an auxiliary pose rather than one of
        the poses: an even count of poses with every angular velocity given, fitted in
        the triple layout (``key_parameters`` and ``position_count`` leave it out)."""
        return self._m.auxiliary_middle

    @property
    def warnings(self) -> list:
        """The fit's warnings (implausible segments), as messages naming the positions;
        ``check()`` fails on them."""
        return self._m.warnings

    @property
    def diagnostics(self) -> list:
        """Per segment, what the construction found, as plain dicts."""
        return self._m.diagnostics

    def check(self, box: ArrayLike = ((0.0, 0.0, 0.0), (1.0, 1.0, 1.0))) -> dict:
        """What ``ratmotion check`` reports, as a dict: ``ok``, ``problems``, ``warnings``,
        per segment and per junction (the corners of the body box ``box = (lo, hi)`` are the
        body points whose paths are tested for G¹)."""
        b = _float_array("box", box, (2, 3))
        return self._m.check(list(b[0]), list(b[1]))

    def to_json(self) -> str:
        """The motion file's text (what ``save`` writes)."""
        return self._m.to_json()

    @classmethod
    def from_json(cls, text: str) -> "Motion":
        """The motion of a motion file's text."""
        return cls._wrap(_native.Motion.from_json(text))

    def save(self, path: PathLike) -> None:
        """Write the motion file to ``path`` (read by ``Motion.load`` and by ``ratmotion``);
        an existing file is replaced only once the new one is complete."""
        self._m.save(os.fspath(path))

    @classmethod
    def load(cls, path: PathLike) -> "Motion":
        """Read a motion file (from ``save`` or ``ratmotion fit``)."""
        return cls._wrap(_native.Motion.load(os.fspath(path)))

    def export(
        self, path: PathLike, points: ArrayLike, format: str = "step", units: str = "mm"
    ) -> None:
        """Write the paths of body points (``(k, 3)``, body coordinates) as exact CAD
        curves: ``format`` "step", "iges", "nurbs" (JSON with each knot's time) or "bezier";
        ``units`` "mm" or "m" names the unit the motion's coordinates are in."""
        pts = _float_array("points", points, (None, 3))
        self._m.export(os.fspath(path), pts, format=format, units=units)

    def __repr__(self) -> str:
        return repr(self._m)

    def __reduce__(self):
        # pickling (multiprocessing) through the motion file's text
        return (Motion.from_json, (self.to_json(),))


def _body_point(p: ArrayLike) -> list:
    return [float(x) for x in _float_array("body_point", p, (3,))]
