"""Reads `ratmotion export` STEP and IGES files back with OpenCASCADE and checks them.

Usage: python readback.py FILE.step|FILE.igs NURBS.json SAMPLES.csv [SAMPLES.csv ...]

NURBS.json is `ratmotion export --format nurbs` of the same points (the claims: degree,
continuity per knot); each SAMPLES.csv is `ratmotion sample --point P` of one point, in
the order of the points. Asserts: one curve per point, each a rational B-spline of degree
6; every sampled point within 1e-9 of the path's size from the curve (OCC's projection);
at every knot the one-sided tangents of OCC's curve agree (<= 1e-8 rad) where the export
claims G1 or C1, and OCC's own continuity at a knot (from its multiplicity) is C1 exactly
where the export claims C1. Exits non-zero with a message naming what failed.
"""

import csv
import json
import math
import sys

from OCP.BRepAdaptor import BRepAdaptor_Curve
from OCP.GeomAbs import GeomAbs_BSplineCurve
from OCP.GeomAPI import GeomAPI_ProjectPointOnCurve
from OCP.gp import gp_Pnt, gp_Vec
from OCP.IFSelect import IFSelect_RetDone
from OCP.IGESControl import IGESControl_Reader
from OCP.Interface import Interface_Static
from OCP.STEPControl import STEPControl_Reader
from OCP.TopAbs import TopAbs_EDGE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS


class Failure(Exception):
    """A check that failed, with the message naming the file, curve and knot."""


def fail(message):
    raise Failure(message)


def read_curves(path):
    if path.endswith((".step", ".stp")):
        reader = STEPControl_Reader()
    else:
        # OCC's IGES reader splits B-splines at C0 knots into several edges unless told
        # not to: the file holds one curve per point, and that is what is checked
        Interface_Static.SetIVal_s("read.iges.bspline.continuity", 0)
        reader = IGESControl_Reader()
    if reader.ReadFile(path) != IFSelect_RetDone:
        fail(f"{path}: OpenCASCADE cannot read the file")
    reader.TransferRoots()
    shape = reader.OneShape()
    curves = []
    explorer = TopExp_Explorer(shape, TopAbs_EDGE)
    while explorer.More():
        edge = TopoDS.Edge(explorer.Current())
        adaptor = BRepAdaptor_Curve(edge)
        if adaptor.GetType() != GeomAbs_BSplineCurve:
            fail(f"{path}: an edge is not a B-spline curve")
        curves.append(adaptor.BSpline())
        explorer.Next()
    return curves


def angle(a, b):
    na, nb = a.Magnitude(), b.Magnitude()
    if na == 0.0 or nb == 0.0:
        return 0.0
    return math.atan2(a.Crossed(b).Magnitude(), a.Dot(b))


def check(cad, claims_path, samples):
    """Checks one CAD file against its NURBS claims and samples; returns a summary line."""
    claims = json.load(open(claims_path))["paths"]
    curves = read_curves(cad)
    if len(curves) != len(claims) or len(curves) != len(samples):
        fail(f"{cad}: {len(curves)} curves for {len(claims)} points")
    worst_dev = 0.0
    worst_angle = 0.0
    for i, (bs, claim, sample) in enumerate(zip(curves, claims, samples)):
        if bs.Degree() != claim["degree"] or not bs.IsRational():
            fail(f"{cad}, curve {i}: degree {bs.Degree()}, rational {bs.IsRational()}")
        rows = list(csv.DictReader(open(sample)))
        points = [(float(r["px"]), float(r["py"]), float(r["pz"])) for r in rows]
        size = max(math.dist(p, points[0]) for p in points) or 1.0
        for p in points:
            proj = GeomAPI_ProjectPointOnCurve(gp_Pnt(*p), bs)
            if proj.NbPoints() == 0:
                fail(f"{cad}, curve {i}: no projection of {p}")
            d = proj.LowerDistance() / size
            worst_dev = max(worst_dev, d)
            if d > 1e-9:
                fail(f"{cad}, curve {i}: the sampled point {p} is {d:.3e} of the path's size away")
        # the knots OCC holds, against the claims at the interior knots
        occ_knots = [bs.Knot(k) for k in range(1, bs.NbKnots() + 1)]
        mult = [bs.Multiplicity(k) for k in range(1, bs.NbKnots() + 1)]
        interior = claim["knot_continuity"]
        if len(occ_knots) - 2 != len(interior):
            fail(f"{cad}, curve {i}: {len(occ_knots) - 2} interior knots, the export claims {len(interior)}")
        for k, c in enumerate(interior, start=1):
            u = occ_knots[k]
            left, right = gp_Pnt(), gp_Pnt()
            d_left, d_right = gp_Vec(), gp_Vec()
            # one-sided first derivatives: LocalD1 on the spans either side of the knot
            bs.LocalD1(u, k, k + 1, left, d_left)
            bs.LocalD1(u, k + 1, k + 2, right, d_right)
            a = angle(d_left, d_right)
            expected_mult = bs.Degree() - 1 if c["continuity"] == "C1" else bs.Degree()
            if mult[k] != expected_mult:
                fail(f"{cad}, curve {i}, knot {k}: multiplicity {mult[k]}, the export claims {c['continuity']}")
            if c["continuity"] in ("C1", "G1"):
                worst_angle = max(worst_angle, a)
                if a > 1e-8:
                    fail(f"{cad}, curve {i}, knot {k}: tangent angle {a:.3e} where {c['continuity']} is claimed")
            if c["continuity"] == "C1":
                # homogeneous C1 gives equal one-sided derivatives of the point curve too
                diff = (d_left - d_right).Magnitude() / max(d_left.Magnitude(), 1e-300)
                if diff > 1e-7:
                    fail(f"{cad}, curve {i}, knot {k}: one-sided derivatives differ by {diff:.3e} where C1 is claimed")
    return f"ok: {cad}: {len(curves)} curves, worst deviation {worst_dev:.2e} of the path size, worst tangent angle {worst_angle:.2e} rad"


if __name__ == "__main__":
    try:
        print(check(sys.argv[1], sys.argv[2], sys.argv[3:]))
    except Failure as e:
        print("FAIL:", e)
        sys.exit(1)
