#!/usr/bin/env python3
"""Side-by-side: rational-motion against SciPy's RotationSpline and Slerp.

Speed: same keys (the 2001 rotations of the benchmark motion), same number of samples
(100 001), per-key build time and per-sample evaluation time, median of repeated runs; and
the random walk SciPy users benchmark with, Rotation.from_rotvec(cumsum(normal(0.05))).

Accuracy: a tumbling rigid body at 9, 17, 33 and 65 pose-only keys, the largest geometric
rotation error of both interpolants against the exact motion, over the whole range and
over its central half (RotationSpline's end conditions cost it order at the ends).

Our build does much more than theirs: the spherical solve (rotation) *and* the
translational part (the default fit: natural tangent lengths in local frames), giving an
exact rational motion of degree six; RotationSpline and Slerp interpolate rotations only.
Our evaluation returns a full pose (rotation and translation) per sample.

With times (uneven key times on the tumbling body): the largest error in time of the centre
and the rotation, ours against SciPy's CubicSpline and RotationSpline and, where pydrake is
installed, Drake's PiecewisePose (cubic positions, slerp rotations), pose-only and with the
exact velocities.

Run from the repository root:  python3 benches/compare/compare.py
Needs numpy and scipy (pip install numpy scipy); without them it says so and exits 0.
Drake is optional (pip install drake).
"""
import json
import os
import subprocess
import sys
import tempfile
import time

try:
    import numpy as np
    from scipy.interpolate import CubicSpline
    from scipy.spatial.transform import Rotation, RotationSpline, Slerp
    import scipy
except ImportError as e:  # pragma: no cover
    print(f"skipping the SciPy comparison: {e} (pip install numpy scipy)")
    sys.exit(0)


def median_time(f, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        f()
        times.append(time.perf_counter() - t)
    times.sort()
    return times[len(times) // 2]


def to_rotation(q):
    q = np.array(q)
    return Rotation.from_quat(np.column_stack([q[:, 1], q[:, 2], q[:, 3], q[:, 0]]))  # scalar last


def run(root, *args):
    return subprocess.run(
        ["cargo", "run", "--quiet", "--release", "-p", "rational-motion-benches",
         "--example", "compare_data", "--", *args],
        cwd=root, check=True, stdout=subprocess.PIPE, text=True).stdout


def main():
    root = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
    with tempfile.TemporaryDirectory() as d:
        run(root, d)
        keys = json.load(open(os.path.join(d, "keys.json")))
        ours = json.load(open(os.path.join(d, "ours.json")))
        walk = json.load(open(os.path.join(d, "walk.json")))
        log = json.load(open(os.path.join(d, "log.json")))
        # SciPy on the tumbling body's keys, sampled where we compare
        for n in (9, 17, 33, 65):
            t = json.load(open(os.path.join(d, f"tumbling_{n}.json")))
            spline = RotationSpline(np.array(t["s"]), to_rotation(t["rotations"]))
            q = spline(np.array(t["samples"])).as_quat()  # scalar last
            json.dump([[x[3], x[0], x[1], x[2]] for x in q.tolist()],
                      open(os.path.join(d, f"scipy_tumbling_{n}.json"), "w"))
        # SciPy with times: CubicSpline (not-a-knot) on the centres, RotationSpline on the rotations
        for n in (9, 17, 33, 65):
            t = json.load(open(os.path.join(d, f"timed_{n}.json")))
            times_n = np.array(t["times"])
            centres = CubicSpline(times_n, np.array(t["centers"]))(np.array(t["samples"]))
            q = RotationSpline(times_n, to_rotation(t["rotations"]))(np.array(t["samples"])).as_quat()
            json.dump({"centers": centres.tolist(), "rotations": [[x[3], x[0], x[1], x[2]] for x in q.tolist()]},
                      open(os.path.join(d, f"scipy_timed_{n}.json"), "w"))
        # Drake's PiecewisePose with times, where pydrake is installed (pip install drake):
        # not-a-knot cubic positions (CubicWithContinuousSecondDerivatives) and, with the
        # velocities, cubic Hermite positions; rotations by PiecewiseQuaternionSlerp in both
        try:
            from pydrake.common.eigen_geometry import Quaternion as DrakeQuaternion
            from pydrake.trajectories import PiecewisePolynomial, PiecewisePose, PiecewiseQuaternionSlerp
        except ImportError as e:
            print(f"without Drake: {e} (pip install drake)")
        else:
            for n in (9, 17, 33, 65):
                t = json.load(open(os.path.join(d, f"timed_{n}.json")))
                times_n = list(t["times"])
                positions = np.array(t["centers"]).T
                slerp = PiecewiseQuaternionSlerp(
                    times_n, [DrakeQuaternion(np.array(q) / np.linalg.norm(q)) for q in t["rotations"]])
                for name, position in (
                    ("drake_timed", PiecewisePolynomial.CubicWithContinuousSecondDerivatives(times_n, positions, False)),
                    ("drake_hermite", PiecewisePolynomial.CubicHermite(times_n, positions, np.array(t["velocities"]).T)),
                ):
                    pose = PiecewisePose(position, slerp)
                    out = {"centers": [], "rotations": []}
                    for s in t["samples"]:
                        x = pose.GetPose(s)
                        out["centers"].append(x.translation().tolist())
                        out["rotations"].append(x.rotation().ToQuaternion().wxyz().tolist())
                    json.dump(out, open(os.path.join(d, f"{name}_{n}.json"), "w"))
        errors = json.loads(run(root, "--errors", d))
        accuracy, timed = errors["tumbling"], errors["timed"]
    n = len(keys)
    rot = to_rotation(keys)
    times = np.arange(n, dtype=float)
    samples = ours["samples"]
    ts = np.linspace(0.0, n - 1, samples)

    spline_build = median_time(lambda: RotationSpline(times, rot), 15)
    spline = RotationSpline(times, rot)
    spline_eval = median_time(lambda: spline(ts), 15)
    slerp_build = median_time(lambda: Slerp(times, rot), 15)
    slerp = Slerp(times, rot)
    slerp_eval = median_time(lambda: slerp(ts), 15)

    per_key = lambda s: s / n * 1e9
    per_sample = lambda s: s / samples * 1e9
    ob, oe = per_key(ours["fit_seconds"]), per_sample(ours["sample_seconds"])
    rows = [
        ("rational-motion (rotation + translation, default fit, triple layout)", ob, oe),
        ("SciPy RotationSpline (rotation only)", per_key(spline_build), per_sample(spline_eval)),
        ("SciPy Slerp (rotation only)", per_key(slerp_build), per_sample(slerp_eval)),
    ]
    print(f"{n} keys, {samples} samples; numpy {np.__version__}, scipy {scipy.__version__}")
    print(f"| {'method':<56} | {'build ns/key':>12} | {'eval ns/sample':>14} | {'build ×ours':>11} | {'eval ×ours':>10} |")
    print(f"|{'-' * 58}|{'-' * 14}|{'-' * 16}|{'-' * 13}|{'-' * 12}|")
    for name, b, e in rows:
        print(f"| {name:<56} | {b:12.1f} | {e:14.1f} | {b / ob:11.2f} | {e / oe:10.2f} |")

    walk_rot = to_rotation(walk["rotations"])
    walk_times = np.arange(len(walk["rotations"]), dtype=float)
    walk_build = median_time(lambda: RotationSpline(walk_times, walk_rot), 15)
    print()
    print(f"random walk of {len(walk['rotations'])} rotations (from_rotvec(cumsum(normal(0.05)))), pose-only:")
    print(f"  rational-motion fits it in {walk['fit_seconds'] * 1e3:.1f} ms "
          f"({walk['layout']} layout, rotation and translation), "
          f"RotationSpline builds in {walk_build * 1e3:.1f} ms (rotation only)")
    # a recorded log of 20 000 timed poses: SciPy's CubicSpline + RotationSpline build on the
    # same keys and times against our validation and fit (rotation and centre, one motion)
    log_t = np.array(log["times"])
    log_c = np.array(log["centres"])
    log_r = to_rotation(log["rotations"])
    log_build = median_time(lambda: (CubicSpline(log_t, log_c), RotationSpline(log_t, log_r)), 7)
    print(f"recorded log of {len(log_t)} timed poses (300 Hz, noise, rounding, holds, late frames):")
    print(f"  rational-motion validates and fits it in {log['fit_seconds'] * 1e3:.1f} ms, "
          f"SciPy's CubicSpline + RotationSpline build in {log_build * 1e3:.1f} ms "
          f"({log['fit_seconds'] / log_build:.2f}× SciPy's time)")

    print()
    print("tumbling rigid body, pose-only keys: largest geometric rotation error (rad)")
    print("| keys | ours, whole range | SciPy, whole range | ratio | ours, central half | SciPy, central half | ratio | layout |")
    print("|---|---|---|---|---|---|---|---|")
    for r in accuracy:
        print(f"| {r['keys']} | {r['ours_full']:.2e} | {r['scipy_full']:.2e} | {r['scipy_full'] / r['ours_full']:.0f}× "
              f"| {r['ours_central']:.2e} | {r['scipy_central']:.2e} | {r['scipy_central'] / r['ours_central']:.1f}× "
              f"| {r['layout']}, {r['segments']} segments |")

    print()
    print("tumbling rigid body with uneven key times (poses and times only): largest error in time")
    print("| keys | centre, ours | centre, SciPy CubicSpline | ratio | rotation, ours | rotation, SciPy RotationSpline | ratio |")
    print("|---|---|---|---|---|---|---|")
    for r in timed:
        print(f"| {r['keys']} | {r['ours_centre']:.2e} | {r['scipy_centre']:.2e} | {r['scipy_centre'] / r['ours_centre']:.4f}× "
              f"| {r['ours_rotation']:.2e} | {r['scipy_rotation']:.2e} | {r['scipy_rotation'] / r['ours_rotation']:.1f}× |")
    if timed[0]["drake_centre"] is not None:
        from importlib.metadata import version
        print()
        print(f"the same against Drake {version('drake')} PiecewisePose (cubic positions, slerp rotations): "
              "poses and times only (not-a-knot cubic), and with the exact linear and angular velocities "
              "(cubic Hermite positions; slerp takes no velocities)")
        print("| keys | centre, ours | centre, Drake | ratio | rotation, ours | rotation, Drake | ratio "
              "| with velocities: centre, ours | centre, Drake Hermite | ratio | rotation, ours | rotation, Drake | ratio |")
        print("|---|---|---|---|---|---|---|---|---|---|---|---|---|")
        for r in timed:
            print(f"| {r['keys']} | {r['ours_centre']:.2e} | {r['drake_centre']:.2e} | {r['drake_centre'] / r['ours_centre']:.1f}× "
                  f"| {r['ours_rotation']:.2e} | {r['drake_rotation']:.2e} | {r['drake_rotation'] / r['ours_rotation']:.0f}× "
                  f"| {r['ours_v_centre']:.2e} | {r['drake_v_centre']:.2e} | {r['drake_v_centre'] / r['ours_v_centre']:.1f}× "
                  f"| {r['ours_v_rotation']:.2e} | {r['drake_v_rotation']:.2e} | {r['drake_v_rotation'] / r['ours_v_rotation']:.0f}× |")


if __name__ == "__main__":
    main()
