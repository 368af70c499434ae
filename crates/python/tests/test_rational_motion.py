"""The Python bindings against the Rust library (through the ratmotion CLI, which is the
library's own front end), against SciPy, and on every kind of bad input.

Run after `pip install ./crates/python`: `pytest crates/python/tests`. The CLI comparisons
need the `ratmotion` binary: $RATMOTION_BIN, or target/debug/ratmotion (built by
`cargo test --workspace`); they are skipped with a message naming both when it is absent.
"""

import doctest
import json
import os
import pickle
import subprocess
from pathlib import Path

import numpy as np
import pytest

import rational_motion as rm

ROOT = Path(__file__).resolve().parents[3]


def ratmotion():
    exe = os.environ.get("RATMOTION_BIN") or str(ROOT / "target" / "debug" / "ratmotion")
    if not Path(exe).exists():
        pytest.skip(f"no ratmotion binary at {exe}: set RATMOTION_BIN or run cargo test --workspace")
    return exe


def tumbling(n, uneven=True):
    """A tumbling body: poses at n times, positions (n, 3), quaternions (n, 4) [w, x, y, z]."""
    s = np.linspace(0.0, 1.0, n)
    t = 6.0 * s**1.3 if uneven else 6.0 * s
    pos = np.stack([np.cos(0.7 * t), np.sin(0.5 * t), 0.2 * t + 0.1 * np.sin(t)], axis=1)
    angle = 0.9 * t + 0.2 * np.sin(1.3 * t)
    axis = np.stack([np.sin(0.3 * t), np.cos(0.3 * t), 0.5 + 0 * t], axis=1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    q = np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], axis=1)
    return t, pos, q, (lambda tt: _exact(tt))


def _exact(tt):
    tt = np.asarray(tt)
    pos = np.stack([np.cos(0.7 * tt), np.sin(0.5 * tt), 0.2 * tt + 0.1 * np.sin(tt)], axis=1)
    angle = 0.9 * tt + 0.2 * np.sin(1.3 * tt)
    axis = np.stack([np.sin(0.3 * tt), np.cos(0.3 * tt), 0.5 + 0 * tt], axis=1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    q = np.concatenate([np.cos(angle / 2)[:, None], np.sin(angle / 2)[:, None] * axis], axis=1)
    return pos, q


def exact_angular_velocity(tt):
    """The tumbling body's angular velocity in the fixed frame, ω = 2 q' q̄ (central
    differences of the exact quaternion, to about 1e-10)."""
    e = 1e-5
    dq = (_exact(tt + e)[1] - _exact(tt - e)[1]) / (2.0 * e)
    q = _exact(tt)[1]
    w1, v1 = dq[:, 0:1], dq[:, 1:]
    w2, v2 = q[:, 0:1], -q[:, 1:]
    return 2.0 * (w1 * v2 + w2 * v1 + np.cross(v1, v2))


def angle_between(qa, qb):
    """Rotation angle between unit quaternions (either sign), per row."""
    d = np.abs(np.sum(qa * qb, axis=1)).clip(0.0, 1.0)
    return 2.0 * np.arccos(d)


def positions_file(path, t, pos, q_wxyz, omega=None):
    rows = []
    for i in range(len(pos)):
        row = {"time": float(t[i]), "center": list(map(float, pos[i])), "rotation": list(map(float, q_wxyz[i]))}
        if omega is not None:
            row["angular_velocity"] = list(map(float, omega[i]))
        rows.append(row)
    Path(path).write_text(json.dumps({"positions": rows}))


# ---------------------------------------------------------------- the docs run as written


def test_docstring_examples_run():
    result = doctest.testmod(rm, verbose=False)
    assert result.attempted >= 10
    assert result.failed == 0


# ------------------------------------------------- equal to the Rust library's to 1e-12


def test_fit_equals_the_cli_fit_to_1e_12(tmp_path):
    exe = ratmotion()
    t, pos, q, _ = tumbling(17)
    positions_file(tmp_path / "keys.json", t, pos, q)
    subprocess.run([exe, "-q", "fit", str(tmp_path / "keys.json"), "-o", str(tmp_path / "m.json")], check=True)
    cli = rm.Motion.load(tmp_path / "m.json")
    ours = rm.fit(pos, q, times=t, scalar_first=True)
    tt = np.linspace(t[0], t[-1], 1001)
    pc, qc = cli(tt)
    po, qo = ours(tt)
    assert np.max(np.abs(pc - po)) <= 1e-12
    assert np.max(np.abs(qc - qo)) <= 1e-12
    # and the CLI's own evaluation of its file at the same times
    (tmp_path / "times.txt").write_text("\n".join(repr(float(x)) for x in tt))
    out = subprocess.run(
        [exe, "-q", "sample", str(tmp_path / "m.json"), "--times", str(tmp_path / "times.txt")],
        check=True, capture_output=True, text=True,
    ).stdout.splitlines()
    header = out[0].split(",")
    table = np.array([[float(x) for x in line.split(",")] for line in out[1:]])
    c = table[:, [header.index(k) for k in ("cx", "cy", "cz")]]
    qw = table[:, [header.index(k) for k in ("qw", "qx", "qy", "qz")]]
    assert np.max(np.abs(c - po)) <= 1e-12
    assert np.max(np.abs(qw - qo[:, [3, 0, 1, 2]])) <= 1e-12


def test_given_angular_velocities_equal_the_cli_to_1e_12(tmp_path):
    exe = ratmotion()
    # the body's own angular velocities at an odd count and an even one (the triple layout,
    # the even count with an auxiliary middle pose)
    for n, auxiliary in ((9, False), (10, True)):
        t, pos, q, _ = tumbling(n, uneven=False)
        omega = exact_angular_velocity(t)
        positions_file(tmp_path / "keys.json", t, pos, q, omega)
        subprocess.run([exe, "-q", "fit", str(tmp_path / "keys.json"), "-o", str(tmp_path / "m.json")], check=True)
        cli = rm.Motion.load(tmp_path / "m.json")
        ours = rm.fit(pos, q, times=t, angular_velocities=omega, scalar_first=True)
        assert cli.layout == ours.layout == "triples", n
        assert ours.auxiliary_middle == cli.auxiliary_middle == auxiliary, n
        assert ours.position_count == len(ours.key_parameters) == n
        tt = np.linspace(t[0], t[-1], 333)
        assert np.max(np.abs(cli(tt)[0] - ours(tt)[0])) <= 1e-12
        # the given angular velocity is met at its key (per time unit)
        _, w = ours.velocities(t)
        assert np.max(np.abs(w - omega)) <= 1e-9, n


def test_save_load_and_the_cli_read_what_python_writes(tmp_path):
    exe = ratmotion()
    t, pos, q, _ = tumbling(12)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    m.save(tmp_path / "m.json")
    back = rm.Motion.load(tmp_path / "m.json")
    tt = np.linspace(t[0], t[-1], 500)
    assert np.array_equal(m(tt)[0], back(tt)[0]) and np.array_equal(m(tt)[1], back(tt)[1])
    assert subprocess.run([exe, "-q", "check", str(tmp_path / "m.json")]).returncode == 0
    # pickling goes through the motion file: bit-identical evaluation
    again = pickle.loads(pickle.dumps(m))
    assert np.array_equal(m(tt)[0], again(tt)[0])


# ------------------------------------------------------------------- what the API promises


def test_the_motion_passes_every_pose_at_its_time_with_every_count():
    for n in (2, 3, 4, 7, 10):
        t, pos, q, _ = tumbling(n)
        m = rm.fit(pos, q, times=t, scalar_first=True)
        p, qq = m(t, scalar_first=True)
        assert np.max(np.abs(p - pos)) <= 1e-12, n
        assert np.max(angle_between(qq, q)) <= 1e-7, n
        # a segment per interval, or several where a long interval is cut into pieces
        # (maths (K8)): three keys of the tumbling body turn 2-3.6 rad per interval
        assert m.segments >= n - 1 and m.position_count == n


def test_scalar_first_orders_and_scipy_rotations_agree():
    t, pos, q, _ = tumbling(9)
    a = rm.fit(pos, q, times=t, scalar_first=True)
    b = rm.fit(pos, q[:, [1, 2, 3, 0]], times=t, scalar_first=False)
    tt = np.linspace(0, t[-1], 101)
    assert np.array_equal(a(tt)[0], b(tt)[0])
    pa, qa = a(tt)
    pf, qf = a(tt, scalar_first=True)
    assert np.array_equal(qa[:, [3, 0, 1, 2]], qf)
    scipy = pytest.importorskip("scipy.spatial.transform", reason="SciPy is not installed: pip install scipy")
    r = scipy.Rotation.from_quat(q[:, [1, 2, 3, 0]])
    c = rm.fit(pos, r, times=t)
    assert np.max(np.abs(c(tt)[1] - qa)) <= 1e-15
    _, rot = a(tt, as_rotation=True)
    assert np.max(angle_between(rot.as_quat(), qa)) <= 1e-7


def test_velocities_are_the_derivatives_of_the_poses():
    t, pos, q, _ = tumbling(15)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    tt = np.linspace(0.3, 5.5, 50)
    h = 1e-6
    v, w = m.velocities(tt)
    p1, q1 = m(tt + h, scalar_first=True)
    p0, q0 = m(tt - h, scalar_first=True)
    assert np.max(np.abs((p1 - p0) / (2 * h) - v)) <= 1e-6
    # ω = 2 q' q̄ (fixed frame), from the quaternion's central difference
    dq = (q1 - q0) / (2 * h)
    qm, _ = m(tt, scalar_first=True)[1], None
    conj = qm * np.array([1, -1, -1, -1])
    def mul(a, b):
        w1, x1, y1, z1 = a.T
        w2, x2, y2, z2 = b.T
        return np.stack([w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
                         w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2], axis=1)
    omega = 2 * mul(dq, conj)[:, 1:]
    assert np.max(np.abs(omega - w)) <= 1e-6


def test_body_points_and_parameters():
    t, pos, q, _ = tumbling(11)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    tt = np.linspace(0, t[-1], 40)
    body = np.array([0.3, -0.2, 0.5])
    p, qq = m(tt, scalar_first=True)
    w, x, y, z = qq.T
    rot = np.stack([
        np.stack([1 - 2 * (y * y + z * z), 2 * (x * y - w * z), 2 * (x * z + w * y)], -1),
        np.stack([2 * (x * y + w * z), 1 - 2 * (x * x + z * z), 2 * (y * z - w * x)], -1),
        np.stack([2 * (x * z - w * y), 2 * (y * z + w * x), 1 - 2 * (x * x + y * y)], -1),
    ], 1)
    assert np.max(np.abs(m.point(tt, body) - (p + rot @ body))) <= 1e-12
    # parameters: position ℓ at key_parameters[ℓ]
    pu, _ = m.at_u(m.key_parameters)
    assert np.max(np.abs(pu - pos)) <= 1e-12
    assert m.u_range == (0.0, float(m.segments))


def test_untimed_fits_evaluate_by_parameter_and_refuse_times():
    _, pos, q, _ = tumbling(7)
    m = rm.fit(pos, q, scalar_first=True)
    assert m.time_range is None
    p, _ = m.at_u([0.0, 6.0])
    assert np.max(np.abs(p - pos[[0, 6]])) <= 1e-12
    with pytest.raises(rm.EvaluationError, match="no times"):
        m(0.5)


def test_a_scalar_gives_one_pose_and_long_inputs_match_short_ones():
    t, pos, q, _ = tumbling(30)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    p, qq = m(1.25)
    assert p.shape == (3,) and qq.shape == (4,)
    # the threaded path (long inputs) gives exactly what one call per time gives
    tt = np.linspace(0.0, t[-1], 70001)
    pl, ql = m(tt)
    idx = [0, 12345, 40000, 70000]
    for i in idx:
        pi, qi = m(tt[i])
        assert np.array_equal(pl[i], pi) and np.array_equal(ql[i], qi)


def test_check_diagnostics_warnings_and_export(tmp_path):
    t, pos, q, _ = tumbling(9)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    report = m.check()
    assert report["ok"] is True and len(report["segments"]) == 8
    assert m.warnings == []
    d = m.diagnostics
    assert len(d) == 8 and d[0]["construction"] == "key spline"
    assert d[0]["rotation_sources"] == ["estimated", "estimated"]
    os.environ["SOURCE_DATE_EPOCH"] = "0"
    m.export(tmp_path / "paths.step", [[0, 0, 0], [0.1, 0, 0]])
    text = (tmp_path / "paths.step").read_text()
    assert text.startswith("ISO-10303-21;") and "paths.step" in text and "1970-01-01" in text
    m.export(tmp_path / "paths.json", [[0, 0, 0]], format="nurbs", units="m")
    nurbs = json.loads((tmp_path / "paths.json").read_text())
    assert nurbs["units"] == "m" and len(nurbs["paths"]) == 1


def test_diagnostics_of_intervals_cut_into_pieces():
    # turns of 90°–150° between keys one unit apart: the centre would stray, so intervals are
    # cut into several segments (more segments than intervals); each names its two positions
    q = [[0.38, -0.88, -1.51, 1.75], [-0.11, -0.69, 0.14, -0.19], [0.85, 0.03, 0.01, -0.71], [0.47, -1.03, 0.67, 1.52]]
    pos = [[float(i), 0.0, 0.0] for i in range(4)]
    m = rm.fit(pos, q, scalar_first=True)
    d = m.diagnostics
    assert m.layout == "keys" and len(d) > 3 and len(d) == len(m.check()["segments"])
    spans = [x["positions"] for x in d]
    assert spans[0] == (0, 1) and spans[-1] == (2, 3) and spans == sorted(spans)
    assert {s for s in spans} == {(0, 1), (1, 2), (2, 3)}
    assert all(x["rotation_sources"] == ["estimated", "estimated"] for x in d)


# ------------------------------------------------------------------ SciPy on the same keys


def test_more_accurate_than_scipy_on_a_tumbling_body():
    transform = pytest.importorskip("scipy.spatial.transform", reason="SciPy is not installed: pip install scipy")
    interpolate = pytest.importorskip("scipy.interpolate", reason="SciPy is not installed: pip install scipy")
    t, pos, q, exact = tumbling(17)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    spline = transform.RotationSpline(t, transform.Rotation.from_quat(q[:, [1, 2, 3, 0]]))
    cubic = interpolate.CubicSpline(t, pos)
    tt = np.linspace(t[0], t[-1], 2001)
    p_true, q_true = exact(tt)
    po, qo = m(tt, scalar_first=True)
    ours_rot = np.max(angle_between(qo, q_true))
    scipy_rot = np.max(angle_between(spline(tt).as_quat()[:, [3, 0, 1, 2]], q_true))
    ours_pos = np.max(np.linalg.norm(po - p_true, axis=1))
    scipy_pos = np.max(np.linalg.norm(cubic(tt) - p_true, axis=1))
    # the rotation is several times ahead; the centre is SciPy's cubic spline to 0.1 %
    assert ours_rot < 0.5 * scipy_rot, (ours_rot, scipy_rot)
    assert ours_pos <= 1.001 * scipy_pos, (ours_pos, scipy_pos)


# --------------------------------------------------------------------------- bad input


def test_arrays_of_the_wrong_shape_dtype_or_values_are_refused_by_name():
    t, pos, q, _ = tumbling(5)
    with pytest.raises(rm.InputError, match=r"positions has shape \(5, 2\); give an array of shape \(n, 3\)"):
        rm.fit(pos[:, :2], q, scalar_first=True)
    with pytest.raises(rm.InputError, match=r"rotations has shape \(4, 4\)"):
        rm.fit(pos, q[:4], scalar_first=True)
    with pytest.raises(rm.InputError, match="dtype"):
        rm.fit(pos.astype(complex), q, scalar_first=True)
    with pytest.raises(rm.InputError, match="dtype"):
        rm.fit([["a", "b", "c"]] * 5, q, scalar_first=True)
    with pytest.raises(rm.InputError, match="scalar_first=True"):
        rm.fit(pos, q)
    with pytest.raises(rm.InputError, match=r"times has shape \(4,\)"):
        rm.fit(pos, q, times=t[:4], scalar_first=True)
    bad = pos.copy()
    bad[3, 1] = np.nan
    with pytest.raises(rm.InputError, match=r"position 3: positions\[3\]") as e:
        rm.fit(bad, q, scalar_first=True)
    assert e.value.position == 3 and isinstance(e.value, ValueError)
    with pytest.raises(rm.InputError, match="method="):
        rm.fit(pos, q, scalar_first=True, method="cubic")
    with pytest.raises(rm.InputError, match="coupled=True does not apply"):
        rm.fit(pos, q, scalar_first=True, method="natural", coupled=True)
    with pytest.raises(rm.InputError, match="delta"):
        rm.fit(pos, q, scalar_first=True, delta=2.0)
    zero = q.copy()
    zero[2] = 0.0
    with pytest.raises(rm.InputError, match="position 2") as e:
        rm.fit(pos, zero, scalar_first=True)
    assert e.value.position == 2
    late = t.copy()
    late[3] = late[2]
    with pytest.raises(rm.InputError, match="position 3") as e:
        rm.fit(pos, q, times=late, scalar_first=True)
    assert e.value.position == 3


def test_missing_rows_are_nan_and_partial_rows_are_refused():
    t, pos, q, _ = tumbling(5)
    omega = np.full((5, 3), np.nan)
    omega[2] = [0.0, 0.0, 0.0]  # a rest given at position 2
    m = rm.fit(pos, q, times=t, angular_velocities=omega, scalar_first=True)
    _, w = m.velocities(t[2])
    assert np.max(np.abs(w)) <= 1e-12
    omega[1] = [np.nan, 0.0, 0.0]
    with pytest.raises(rm.InputError, match="position 1: angular_velocities"):
        rm.fit(pos, q, times=t, angular_velocities=omega, scalar_first=True)


def test_a_velocity_against_the_keys_is_refused_naming_the_position():
    t, pos, q, _ = tumbling(7, uneven=False)
    free = rm.fit(pos, q, times=t, scalar_first=True)
    _, w = free.velocities(t[3])
    omega = np.full((7, 3), np.nan)
    omega[3] = -40.0 * w  # a sign mistake: against the turn and every step
    with pytest.raises(rm.FitError, match="check its sign and its frame") as e:
        rm.fit(pos, q, times=t, angular_velocities=omega, scalar_first=True)
    assert e.value.position == 3, str(e.value)
    # the same direction with the right sign is met exactly, magnitude included
    omega[3] = 1.5 * w
    m = rm.fit(pos, q, times=t, angular_velocities=omega, scalar_first=True)
    assert np.max(np.abs(m.velocities(t[3])[1] - 1.5 * w)) <= 1e-9


def test_options_the_data_cannot_serve_are_fit_errors():
    # four poses in the source's layout, and the method of speeds without times: the fit is
    # refused as a fit (not an evaluation) error, naming no segment past the end
    _, pos, q, _ = tumbling(5)
    with pytest.raises(rm.FitError, match="needs key times"):
        rm.fit(pos, q, method="speeds", scalar_first=True)
    with pytest.raises(rm.FitError, match="^4 positions: the triple layout needs an odd number"):
        rm.fit(pos[:4], q[:4], method="deg5", scalar_first=True)


def test_times_outside_the_range_name_the_first_entry():
    t, pos, q, _ = tumbling(5)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    with pytest.raises(rm.EvaluationError, match="outside the motion's times") as e:
        m([0.0, 1.0, t[-1] + 1.0, -1.0])
    assert e.value.index == 2
    with pytest.raises(rm.EvaluationError) as e:
        m([0.0, np.nan])
    assert e.value.index == 1
    with pytest.raises(rm.EvaluationError):
        m.at_u(m.segments + 1.0)
    with pytest.raises(rm.InputError, match="2 dimensions"):
        m(np.zeros((2, 2)))


def test_non_contiguous_fortran_read_only_and_integer_arrays_are_read_as_given():
    t, pos, q, _ = tumbling(9)
    ref = rm.fit(pos, q, times=t, scalar_first=True)
    wide = np.zeros((9, 6))
    wide[:, ::2] = pos  # a strided view
    fortran = np.asfortranarray(q)
    ro = t.copy()
    ro.setflags(write=False)
    m = rm.fit(wide[:, ::2], fortran, times=ro, scalar_first=True)
    tt = np.linspace(0, t[-1], 64)
    assert np.array_equal(ref(tt)[0], m(tt)[0])
    tr = tt[::-1]  # negative stride, read-only
    tr.setflags(write=False)
    assert np.array_equal(ref(tr)[0], ref(tt)[0][::-1])
    ints = rm.fit([[0, 0, 0], [1, 0, 0], [2, 1, 0]], [[1, 0, 0, 0]] * 3, times=[0, 1, 2], scalar_first=True)
    assert ints.time_range == (0.0, 2.0)


def test_motion_files_and_exports_fail_with_their_own_errors(tmp_path):
    (tmp_path / "keys.json").write_text(json.dumps({"positions": [{"center": [0, 0, 0], "rotation": [1, 0, 0, 0]}] * 2}))
    with pytest.raises(rm.MotionFileError, match="positions file"):
        rm.Motion.load(tmp_path / "keys.json")
    with pytest.raises(rm.MotionFileError, match="cannot read"):
        rm.Motion.load(tmp_path / "missing.json")
    (tmp_path / "text.json").write_text("not json")
    with pytest.raises(rm.MotionFileError):
        rm.Motion.load(tmp_path / "text.json")
    t, pos, q, _ = tumbling(5)
    m = rm.fit(pos, q, times=t, scalar_first=True)
    m.save(tmp_path / "keep.json")
    before = (tmp_path / "keep.json").read_text()
    with pytest.raises(rm.MotionFileError, match="cannot write"):
        m.save(tmp_path / "no-such-dir" / "m.json")
    with pytest.raises(rm.ExportError, match=r"body point \[1\.7e\+?308.*too far out"):
        m.export(tmp_path / "far.step", [[1.7e308, 1.7e308, 1.7e308]])
    assert not (tmp_path / "far.step").exists()
    with pytest.raises(rm.EvaluationError, match="too far out") as e:
        m.point(t, [1.7e308, -1.7e308, 1.7e308])
    assert e.value.index == 1
    with pytest.raises(rm.InputError, match=r"points\[1\]"):
        m.export(tmp_path / "bad.step", [[0, 0, 0], [np.inf, 0, 0]])
    assert not (tmp_path / "bad.step").exists()
    with pytest.raises(rm.InputError, match="format="):
        m.export(tmp_path / "x.dxf", [[0, 0, 0]], format="dxf")
    assert (tmp_path / "keep.json").read_text() == before
    with pytest.raises(TypeError, match="fit"):
        rm.Motion()


def test_every_error_is_a_value_error_with_its_place():
    for cls in (rm.InputError, rm.FitError, rm.EvaluationError, rm.MotionFileError, rm.ExportError):
        assert issubclass(cls, rm.RationalMotionError) and issubclass(cls, ValueError)


def test_the_readme_python_blocks_run_as_written(tmp_path, monkeypatch):
    pytest.importorskip("scipy", reason="the README's example uses SciPy's Rotation: pip install scipy")
    text = (ROOT / "README.md").read_text()
    blocks = text.split("```python\n")[1:]
    assert blocks, "the README has a Python example"
    monkeypatch.chdir(tmp_path)
    (tmp_path / "tests" / "data").mkdir(parents=True)
    log = "tum-fr1-xyz-groundtruth.txt"
    (tmp_path / "tests" / "data" / log).write_bytes((ROOT / "tests" / "data" / log).read_bytes())
    for block in blocks:
        code = block.split("```", 1)[0]
        exec(compile(code, "README.md", "exec"), {})
    assert (tmp_path / "motion.json").exists() and (tmp_path / "tip.step").exists()
    back = rm.Motion.load(tmp_path / "motion.json")
    assert back.segments == 8 and back.time_range == (0.0, 4.0)


def test_read_log_reads_the_repository_log_as_the_cli_does(tmp_path):
    exe = ratmotion()
    path = ROOT / "tests" / "data" / "tum-fr1-xyz-groundtruth.txt"
    log = rm.read_log(path)
    assert log["format"] == "tum" and log["positions"].shape == (3000, 3)
    assert log["angular_velocities"] is None and log["dropped_repeats"] == 0
    ours = rm.fit(log["positions"], log["quaternions"], times=log["times"], scalar_first=False)
    assert ours.warnings == [] and ours.check()["ok"]
    # the log itself: the same motion, and what it holds is not given twice
    whole = rm.fit(log)
    tt = np.linspace(*ours.time_range, 101)
    assert np.array_equal(whole(tt)[0], ours(tt)[0]) and np.array_equal(whole(tt)[1], ours(tt)[1])
    with pytest.raises(rm.InputError, match="fit\\(log\\) takes scalar_first from the log"):
        rm.fit(log, scalar_first=True)
    with pytest.raises(rm.InputError, match="without \"positions\" and \"quaternions\""):
        rm.fit({"positions": log["positions"]})
    with pytest.raises(rm.InputError, match="fit\\(\\) needs the rotations"):
        rm.fit(log["positions"])
    subprocess.run([exe, "-q", "fit", str(path), "-o", str(tmp_path / "m.json")], check=True)
    cli = rm.Motion.load(tmp_path / "m.json")
    tt = np.linspace(*ours.time_range, 5001)
    assert np.max(np.abs(cli(tt)[0] - ours(tt)[0])) <= 1e-12
    assert np.max(np.abs(cli(tt)[1] - ours(tt)[1])) <= 1e-12
    # eight numbers a line without a header: the order cannot be told, and the message says so
    (tmp_path / "plain.txt").write_text("0 0 0 0 0 0 0 1\n1 1 0 0 0 0 0 1\n")
    with pytest.raises(rm.InputError, match="quaternion's order cannot be told"):
        rm.read_log(tmp_path / "plain.txt")
    log = rm.read_log(tmp_path / "plain.txt", "tum")
    assert log["times"].tolist() == [0.0, 1.0]
    with pytest.raises(rm.InputError, match="input_format="):
        rm.read_log(path, "bvh")
    with pytest.raises(rm.MotionFileError, match="cannot read"):
        rm.read_log(tmp_path / "missing.txt")


def test_read_log_reads_utf16_as_the_cli_does(tmp_path):
    # a spreadsheet's "Unicode text": UTF-16 with its byte-order mark, either byte order
    text = "time,x,y,z,qw,qx,qy,qz\n0,0,0,0,1,0,0,0\n1,1,0,0,0.8,0.6,0,0\n"
    for encoding in ("utf-16-le", "utf-16-be"):
        mark = b"\xff\xfe" if encoding.endswith("le") else b"\xfe\xff"
        path = tmp_path / f"{encoding}.csv"
        path.write_bytes(mark + text.encode(encoding))
        log = rm.read_log(path)
        assert log["format"] == "csv" and log["times"].tolist() == [0.0, 1.0]
        assert log["quaternions"].tolist()[1] == [0.6, 0.0, 0.0, 0.8]
        # an odd byte after the text is not UTF-16: refused with the offset
        path.write_bytes(mark + text.encode(encoding) + b" ")
        with pytest.raises(rm.InputError, match=r"not UTF-16 at byte \d+; save it as UTF-8"):
            rm.read_log(path)
    (tmp_path / "latin1.csv").write_bytes("time,x\n0,\xe9\n".encode("latin-1"))
    with pytest.raises(rm.InputError, match="not UTF-8 text"):
        rm.read_log(tmp_path / "latin1.csv")
