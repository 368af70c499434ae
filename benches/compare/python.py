"""rational_motion from Python beside SciPy, on the same keys, in one run.

Needs the package (`pip install ./crates/python`), numpy and scipy:

    python benches/compare/python.py [--keys 2001] [--times 1000000]

A random walk of rotations (SciPy users' benchmark: `from_rotvec(cumsum(normal(0.05)))`) and a
random walk of positions at `--keys` uniform times; both libraries build their interpolant
(ours: `rational_motion.fit`; SciPy: `RotationSpline` + `CubicSpline`) and evaluate it at
`--times` sorted times, positions and quaternions out. Each figure is the best of several
runs (the least disturbed by the machine). It also prints the accuracy of both on a smooth
tumbling body, against its exact motion, from pose-only timed keys.
"""

import argparse
import os
import platform
import time

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

import rational_motion as rm


def best(f, repeat):
    times = []
    for _ in range(repeat):
        start = time.perf_counter()
        f()
        times.append(time.perf_counter() - start)
    return min(times)


def speed(keys, count, repeat):
    rng = np.random.default_rng(7)
    t = np.linspace(0.0, (keys - 1) * 0.01, keys)
    rot = Rotation.from_rotvec(np.cumsum(rng.normal(0.0, 0.05, (keys, 3)), axis=0))
    pos = np.cumsum(rng.normal(0.0, 0.01, (keys, 3)), axis=0)
    tt = np.linspace(t[0], t[-1], count)

    build_ours = best(lambda: rm.fit(pos, rot, times=t), repeat)
    build_scipy = best(lambda: (RotationSpline(t, rot), CubicSpline(t, pos)), repeat)
    m = rm.fit(pos, rot, times=t)
    rs, cs = RotationSpline(t, rot), CubicSpline(t, pos)
    eval_ours = best(lambda: m(tt), repeat)
    eval_scipy = best(lambda: (rs(tt).as_quat(), cs(tt)), max(2, repeat // 2))
    # the same numbers? (both interpolate the same keys; they differ between the keys)
    p_ours, q_ours = m(t)
    assert np.max(np.abs(p_ours - pos)) < 1e-12
    print(f"{keys} keys (random walk), {count} times, {platform.machine()}, {os.cpu_count()} CPUs, "
          f"numpy {np.__version__}, scipy {__import__('scipy').__version__}, rational_motion {rm.__version__}:")
    print("| | rational_motion | SciPy RotationSpline + CubicSpline | ratio |")
    print("|---|---|---|---|")
    print(f"| build | {build_ours * 1e3:.2f} ms | {build_scipy * 1e3:.2f} ms | {build_scipy / build_ours:.1f}× |")
    print(f"| evaluate {count} times | {eval_ours * 1e3:.1f} ms ({eval_ours / count * 1e9:.1f} ns per pose) | "
          f"{eval_scipy * 1e3:.1f} ms ({eval_scipy / count * 1e9:.0f} ns per pose) | {eval_scipy / eval_ours:.0f}× |")


def exact(tt):
    pos = np.stack([np.cos(0.7 * tt), np.sin(0.5 * tt), 0.2 * tt + 0.1 * np.sin(tt)], axis=1)
    angle = 0.9 * tt + 0.2 * np.sin(1.3 * tt)
    axis = np.stack([np.sin(0.3 * tt), np.cos(0.3 * tt), 0.5 + 0 * tt], axis=1)
    axis /= np.linalg.norm(axis, axis=1, keepdims=True)
    return pos, Rotation.from_rotvec(angle[:, None] * axis)


def accuracy():
    print()
    print("tumbling body, pose-only keys at uneven times: largest error over the whole range")
    print("| keys | position, ours | position, SciPy | rotation (rad), ours | rotation, SciPy | rotation ratio |")
    print("|---|---|---|---|---|---|")
    for n in (9, 17, 33, 65):
        t = 6.0 * np.linspace(0.0, 1.0, n) ** 1.3
        pos, rot = exact(t)
        m = rm.fit(pos, rot, times=t)
        rs, cs = RotationSpline(t, rot), CubicSpline(t, pos)
        tt = np.linspace(t[0], t[-1], 4001)
        p_true, r_true = exact(tt)
        p, r = m(tt, as_rotation=True)
        ours_p = np.max(np.linalg.norm(p - p_true, axis=1))
        scipy_p = np.max(np.linalg.norm(cs(tt) - p_true, axis=1))
        ours_r = np.max((r * r_true.inv()).magnitude())
        scipy_r = np.max((rs(tt) * r_true.inv()).magnitude())
        print(f"| {n} | {ours_p:.2e} | {scipy_p:.2e} | {ours_r:.2e} | {scipy_r:.2e} | {scipy_r / ours_r:.1f}× |")


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--keys", type=int, default=2001)
    parser.add_argument("--times", type=int, default=1_000_000)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    speed(args.keys, args.times, args.repeat)
    accuracy()


if __name__ == "__main__":
    main()
