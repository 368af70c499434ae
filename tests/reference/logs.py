#!/usr/bin/env python3
"""SciPy's errors on recorded logs, by the left-out-poses protocol (rational-motion,
tests/src/logs.rs and the README's "Recorded logs").

Every k-th pose of a log is a key (with its time); SciPy's CubicSpline (not-a-knot) through
the keys' centres and RotationSpline through their rotations are evaluated at the times of
the poses left out between the first and the last key, and the position error (length) and
rotation angle error (radians) are summarised as RMS and maximum. The same keys and times go
to rational-motion in tests/tests/real_logs.rs, which asserts against the numbers this
prints for tests/data/tum-fr1-xyz-groundtruth.txt (stored there as constants).

Usage:
    python3 tests/reference/logs.py tests/data/tum-fr1-xyz-groundtruth.txt [k ...]
    python3 tests/reference/logs.py --euroc data.csv [k ...]        # EuRoC state ground truth
    python3 tests/reference/logs.py --kitti poses.txt times.txt [k ...]

Default spacings k: the key spacings 0.05 s, 0.1 s, 0.2 s, 0.5 s at the log's median
sampling interval (those with k >= 2). Needs numpy and scipy (pip install numpy scipy).
Not run by CI: the numbers are stored.
"""
import sys
import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline


def load(argv):
    if argv[0] == "--euroc":
        d = np.loadtxt(argv[1], delimiter=",", comments="#")
        return (d[:, 0] - d[0, 0]) * 1e-9, d[:, 1:4], d[:, [5, 6, 7, 4]], argv[2:]
    if argv[0] == "--kitti":
        m = np.loadtxt(argv[1]).reshape(-1, 3, 4)
        t = np.loadtxt(argv[2])
        return t, m[:, :, 3], Rotation.from_matrix(m[:, :, :3]).as_quat(), argv[3:]
    d = np.loadtxt(argv[0])
    # TUM: timestamp tx ty tz qx qy qz qw (scalar last, as SciPy's as_quat)
    return d[:, 0], d[:, 1:4], d[:, 4:8], argv[1:]


def errors(t, p, q, k):
    keys = np.arange(0, len(t), k)
    last = keys[-1]
    out = np.array([i for i in range(last) if i % k != 0])
    cs = CubicSpline(t[keys], p[keys])
    rs = RotationSpline(t[keys], Rotation.from_quat(q[keys]))
    ep = np.linalg.norm(cs(t[out]) - p[out], axis=1)
    er = (rs(t[out]).inv() * Rotation.from_quat(q[out])).magnitude()
    return [
        float(np.sqrt(np.mean(ep**2))),
        float(ep.max()),
        float(np.sqrt(np.mean(er**2))),
        float(er.max()),
    ]


def main():
    t, p, q, ks = load(sys.argv[1:])
    dt = np.median(np.diff(t))
    ks = [int(k) for k in ks] or [
        k for k in (int(round(s / dt)) for s in (0.05, 0.1, 0.2, 0.5)) if k >= 2
    ]
    print("# k, position RMS, position max, rotation RMS, rotation max (SciPy "
          + __import__("scipy").__version__ + ")")
    for k in ks:
        e = errors(t, p, q, k)
        print(f"({k}, [{e[0]!r}, {e[1]!r}, {e[2]!r}, {e[3]!r}]),")


if __name__ == "__main__":
    main()
