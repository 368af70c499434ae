"""CI: `ratmotion sample --format npy` read by NumPy itself.

Usage: ci.py RATMOTION WORKDIR

Fits the TUM benchmark log in tests/data (read in TUM format), samples it every 10 ms as
CSV and as .npy, and checks that numpy.load reads the .npy as a float64 array of the
CSV's shape whose every number equals the CSV's bit for bit (the CSV's numbers are the
shortest decimals that read back to the same f64).
"""

import os
import subprocess
import sys

import numpy as np


def run(*args):
    done = subprocess.run(args, capture_output=True, text=True)
    if done.returncode != 0:
        sys.exit(f"{' '.join(args)} failed: {done.stderr}")


def main():
    ratmotion, work = sys.argv[1], sys.argv[2]
    log = os.path.join(os.path.dirname(__file__), "..", "data", "tum-fr1-xyz-groundtruth.txt")
    motion = os.path.join(work, "fr1.motion.json")
    run(ratmotion, "fit", log, "-o", motion)
    csv = os.path.join(work, "fr1.csv")
    npy = os.path.join(work, "fr1.npy")
    for fmt, out in (("csv", csv), ("npy", npy)):
        run(ratmotion, "sample", motion, "--dt", "0.01", "--velocities", "--format", fmt, "-o", out)
    array = np.load(npy)
    with open(csv) as f:
        header = f.readline().strip().split(",")
    table = np.loadtxt(csv, delimiter=",", skiprows=1)
    assert array.dtype == np.float64, array.dtype
    assert array.shape == table.shape, (array.shape, table.shape)
    assert array.shape[1] == len(header) == 15, header
    assert np.array_equal(array, table), np.abs(array - table).max()
    # the quaternions are unit, the times increase by 10 ms
    q = array[:, header.index("qw"):header.index("qz") + 1]
    assert np.abs(np.linalg.norm(q, axis=1) - 1).max() < 1e-12
    dt = np.diff(array[:, 0])
    assert np.abs(dt[:-1] - 0.01).max() < 1e-6, dt
    print(f"ok: numpy.load read {array.shape[0]} rows x {array.shape[1]} columns ({','.join(header)}), equal to the CSV")


if __name__ == "__main__":
    main()
