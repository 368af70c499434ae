"""`ratmotion approximate` beside SciPy's best uniform stride, on the same samples.

    python benches/compare/approximate.py RATMOTION [--write docs/figures/approximation.json]

For each log and tolerance: the keys `ratmotion approximate` chooses, and the sparsest
uniform stride k (every k-th sample, and the last) at which SciPy's `CubicSpline` (not-a-knot)
+ `RotationSpline` through those samples meets the same tolerance at every sample but our
reported outliers. Logs: the TUM fr1/xyz ground truth in `tests/data` (100 Hz, 3000 poses),
and a synthetic unit-sized motion at 100 Hz for 20 s that runs slow, fast and slow again,
with white noise of σ = 1e-4 (m and rad) on every coordinate. Tolerances run from about the
noise level to ten times it. `--write` stores the table for `cargo xtask figures`.
"""

import argparse
import json
import os
import subprocess
import sys
import tempfile
from pathlib import Path

import numpy as np
from scipy.interpolate import CubicSpline
from scipy.spatial.transform import Rotation, RotationSpline

ROOT = Path(__file__).resolve().parents[2]


def read_tum(path):
    rows = [l.split() for l in Path(path).read_text().splitlines() if l.strip() and not l.startswith("#")]
    a = np.array(rows, dtype=float)
    return a[:, 0], a[:, 1:4], a[:, 4:8]  # times, positions, quaternions [x, y, z, w]


def synthetic(sigma=1e-4, seed=1):
    rng = np.random.default_rng(seed)
    t = np.arange(2001) * 0.01
    s = t + 2.0 * np.sin(0.3 * t)
    pos = np.stack([np.cos(s), np.sin(0.7 * s), 0.1 * s], axis=1) + rng.normal(0, sigma, (len(t), 3))
    rotvec = np.stack([0.3 * s, 0.2 * np.sin(0.5 * s), 0.1 + 0 * s], axis=1) + rng.normal(0, sigma, (len(t), 3))
    return t, pos, Rotation.from_rotvec(rotvec).as_quat()


def ours(exe, t, pos, quat, tol_m, tol_deg, work):
    log = Path(work) / "log.csv"
    with open(log, "w") as f:
        f.write("time,x,y,z,qx,qy,qz,qw\n")
        for i in range(len(t)):
            f.write(",".join(repr(float(x)) for x in (t[i], *pos[i], *quat[i])) + "\n")
    report = Path(work) / "report.json"
    subprocess.run([exe, "-q", "approximate", str(log), "--tolerance", f"{float(tol_m) * 1e3!r}mm,{float(tol_deg)!r}deg",
                    "--report", str(report), "-o", str(Path(work) / "m.json")], check=True)
    return json.loads(report.read_text())


def scipy_stride(t, pos, quat, tol_m, tol_deg, outliers):
    """The largest stride k whose samples' SciPy splines meet the tolerance elsewhere."""
    n = len(t)
    keep = np.ones(n, bool)
    keep[list(outliers)] = False
    rot = Rotation.from_quat(quat)
    tol_rad = np.radians(tol_deg)
    for k in range(n // 2, 0, -1):
        # every k-th sample and the last; a key that falls on an outlier moves to the next
        # sample, as SciPy through a glitch would be pulled by it
        idx = sorted({min(i + (0 if keep[i] else 1), n - 1) for i in range(0, n, k)} | {n - 1})
        cs = CubicSpline(t[idx], pos[idx])
        rs = RotationSpline(t[idx], rot[idx])
        dp = np.linalg.norm(cs(t) - pos, axis=1)
        da = (rs(t) * rot.inv()).magnitude()
        if np.all((dp[keep] <= tol_m) & (da[keep] <= tol_rad)):
            return k, len(idx)
    return 1, n


def main():
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("ratmotion")
    parser.add_argument("--write", type=Path)
    args = parser.parse_args()
    logs = {
        "TUM fr1/xyz (3000 poses, 100 Hz)": (read_tum(ROOT / "tests/data/tum-fr1-xyz-groundtruth.txt"),
                                              [(0.5e-3, 0.25), (1e-3, 0.5), (2e-3, 1.0), (5e-3, 2.5)]),
        "synthetic, σ = 1e-4 (2001 poses, 100 Hz)": (synthetic(),
                                                     [(1e-4 * f, np.degrees(1e-4 * f)) for f in (1.0, 2.0, 3.0, 5.0, 10.0)]),
    }
    table = []
    print("| log | tolerance | ours: keys | outliers | SciPy: stride | SciPy: keys | SciPy keys / ours |")
    print("|---|---|---|---|---|---|---|")
    with tempfile.TemporaryDirectory() as work:
        for name, ((t, pos, quat), tolerances) in logs.items():
            for tol_m, tol_deg in tolerances:
                r = ours(args.ratmotion, t, pos, quat, tol_m, tol_deg, work)
                k, scipy_keys = scipy_stride(t, pos, quat, tol_m, tol_deg, r["outliers"])
                keys = len(r["keys"])
                row = {"log": name, "tolerance_m": tol_m, "tolerance_deg": tol_deg, "ours": keys,
                       "outliers": len(r["outliers"]), "scipy_stride": k, "scipy": scipy_keys}
                table.append(row)
                print(f"| {name} | {tol_m * 1e3:g} mm, {tol_deg:.3g}° | {keys} | {len(r['outliers'])} | {k} | "
                      f"{scipy_keys} | {scipy_keys / keys:.2f}× |", flush=True)
    if args.write:
        args.write.write_text(json.dumps(table, indent=1) + "\n")


if __name__ == "__main__":
    sys.exit(main())
