"""CI check of the CAD export: fits motions with `ratmotion`, exports STEP and IGES files
of several body points, and reads them back with OpenCASCADE (readback.py).

Usage: python ci.py PATH/TO/ratmotion WORKDIR

The motions: the worked example's five positions fitted by default (natural β: every
junction C1), coupled degree 5, local degree 5 (kinks: the export must say C0), and a
pose-only motion turning up to 2.5 rad per key, by default (the key layout: every junction
C1) and in the triple layout (segments split to keep the weights positive).
"""

import json
import math
import os
import random
import subprocess
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from readback import Failure, check  # noqa: E402

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.dirname(os.path.dirname(HERE))


def run(binary, *args):
    done = subprocess.run([binary, *args], capture_output=True, text=True)
    if done.returncode != 0:
        raise Failure(f"ratmotion {' '.join(args)}: {done.stderr.strip()}")
    return done.stderr


def qmul(a, b):
    w1, x1, y1, z1 = a
    w2, x2, y2, z2 = b
    return [w1 * w2 - x1 * x2 - y1 * y2 - z1 * z2, w1 * x2 + x1 * w2 + y1 * z2 - z1 * y2,
            w1 * y2 - x1 * z2 + y1 * w2 + z1 * x2, w1 * z2 + x1 * y2 - y1 * x2 + z1 * w2]


def large_rotations(path, seed, step):
    rng = random.Random(seed)
    q, c, positions = [1.0, 0.0, 0.0, 0.0], [0.0, 0.0, 0.0], []
    for _ in range(9):
        positions.append({"center": list(c), "rotation": list(q)})
        axis = [rng.uniform(-1, 1) for _ in range(3)]
        n = math.sqrt(sum(a * a for a in axis))
        angle = step * rng.uniform(0.7, 1.0)
        s = math.sin(angle / 2) / n
        q = qmul([math.cos(angle / 2), axis[0] * s, axis[1] * s, axis[2] * s], q)
        c = [c[0] + 1.0, c[1] + rng.uniform(-0.5, 0.5), c[2] + rng.uniform(-0.5, 0.5)]
    json.dump({"positions": positions}, open(path, "w"))


def main():
    binary, work = sys.argv[1], sys.argv[2]
    os.makedirs(work, exist_ok=True)
    five = os.path.join(ROOT, "docs", "figures", "five-positions.json")
    turning = os.path.join(work, "turning.json")
    large_rotations(turning, 4, 2.5)
    cases = [
        ("default", five, []),
        ("coupled", five, ["--method", "deg5", "--coupled"]),
        ("local", five, ["--method", "deg5"]),
        # the default (the key layout): G1, its weights positive here
        ("turning", turning, []),
        # the triple layout's minimal-energy segments at 2.5 rad steps: weights that need a split
        ("turning-triples", turning, ["--layout", "triples"]),
    ]
    points = ["0,0,0", "1,0.5,-0.5", "-2,3,1"]
    results = []
    for name, data, options in cases:
        motion = os.path.join(work, f"{name}.motion.json")
        run(binary, "fit", data, "-o", motion, *options)
        samples = []
        for i, p in enumerate(points):
            s = os.path.join(work, f"{name}.{i}.csv")
            run(binary, "sample", motion, "--per-segment", "40", "--point", p, "-o", s)
            samples.append(s)
        point_args = [a for p in points for a in ("--point", p)]
        claims = os.path.join(work, f"{name}.nurbs.json")
        run(binary, "export", motion, *point_args, "--format", "nurbs", "-o", claims)
        summary = json.load(open(claims))["paths"]
        continuity = sorted({k["continuity"] for path in summary for k in path["knot_continuity"]})
        splits = sum(path["split_segments"] for path in summary)
        if name == "local" and "C0" not in continuity:
            raise Failure("the local fit's kinks are not reported as C0")
        if name in ("default", "coupled", "turning") and "C0" in continuity:
            raise Failure(f"the {name} fit is G1 but the export reports a kink")
        if name == "turning-triples" and splits == 0:
            raise Failure("the large-rotation motion needed no split: the case is not exercised")
        for ext, fmt in (("step", "step"), ("igs", "iges")):
            out = os.path.join(work, f"{name}.{ext}")
            run(binary, "export", motion, *point_args, "--format", fmt, "-o", out)
            results.append(f"{check(out, claims, samples)} [{name}: knots {', '.join(continuity)}, {splits} split segment paths]")
    for r in results:
        print(r)


if __name__ == "__main__":
    try:
        main()
    except Failure as e:
        print("FAIL:", e)
        sys.exit(1)
