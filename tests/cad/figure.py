"""Draws docs/figures/step-export.svg: the curves of a STEP file as OpenCASCADE reads them
(evaluated by OCC, not by rational-motion), with their poles and knots, the knots coloured
by the continuity OCC derives from their multiplicity.

Usage: python figure.py FILE.step OUT.svg
"""

import math
import sys

from OCP.BRepAdaptor import BRepAdaptor_Curve
from OCP.STEPControl import STEPControl_Reader
from OCP.TopAbs import TopAbs_EDGE
from OCP.TopExp import TopExp_Explorer
from OCP.TopoDS import TopoDS

W, H, M = 900, 560, 50
COLOURS = ["#1f5fa8", "#c0392b", "#2e8b57"]


def project(p):
    # an oblique view: x to the right, y up and back, z up
    x, y, z = p
    return (x + 0.45 * y, z + 0.3 * y)


def main():
    step, out = sys.argv[1], sys.argv[2]
    reader = STEPControl_Reader()
    reader.ReadFile(step)
    reader.TransferRoots()
    explorer = TopExp_Explorer(reader.OneShape(), TopAbs_EDGE)
    curves = []
    while explorer.More():
        bs = BRepAdaptor_Curve(TopoDS.Edge(explorer.Current())).BSpline()
        a, b = bs.FirstParameter(), bs.LastParameter()
        pts = [bs.Value(a + (b - a) * i / 600) for i in range(601)]
        poles = [bs.Pole(i) for i in range(1, bs.NbPoles() + 1)]
        knots = [(bs.Knot(k), bs.Multiplicity(k)) for k in range(2, bs.NbKnots())]
        curves.append((
            [project((p.X(), p.Y(), p.Z())) for p in pts],
            [project((p.X(), p.Y(), p.Z())) for p in poles],
            [(project((bs.Value(u).X(), bs.Value(u).Y(), bs.Value(u).Z())), m, bs.Degree()) for u, m in knots],
        ))
        explorer.Next()
    xs = [p[0] for c in curves for p in c[0] + c[1]]
    ys = [p[1] for c in curves for p in c[0] + c[1]]
    scale = min((W - 2 * M) / (max(xs) - min(xs)), (H - 2 * M - 40) / (max(ys) - min(ys)))
    def sx(p):
        return (M + (p[0] - min(xs)) * scale, H - M - (p[1] - min(ys)) * scale)
    svg = [f'<svg xmlns="http://www.w3.org/2000/svg" width="{W}" height="{H}" viewBox="0 0 {W} {H}" font-family="sans-serif" font-size="14">',
           f'<rect width="{W}" height="{H}" fill="white"/>',
           f'<text x="{M}" y="28" font-size="16">The STEP export read back by OpenCASCADE: one rational B-spline of degree 6 per body point</text>']
    for i, (pts, poles, knots) in enumerate(curves):
        colour = COLOURS[i % len(COLOURS)]
        path = " ".join(f"{x:.2f},{y:.2f}" for x, y in map(sx, pts))
        svg.append(f'<polyline points="{" ".join(f"{x:.2f},{y:.2f}" for x, y in map(sx, poles))}" fill="none" stroke="{colour}" stroke-opacity="0.35" stroke-dasharray="4 3"/>')
        for x, y in map(sx, poles):
            svg.append(f'<circle cx="{x:.2f}" cy="{y:.2f}" r="2.5" fill="{colour}" fill-opacity="0.5"/>')
        svg.append(f'<polyline points="{path}" fill="none" stroke="{colour}" stroke-width="2.2"/>')
        for p, m, degree in knots:
            x, y = sx(p)
            c1 = m <= degree - 1
            svg.append(f'<rect x="{x - 5:.2f}" y="{y - 5:.2f}" width="10" height="10" fill="{"#2e8b57" if c1 else "#e67e22"}" stroke="black" stroke-width="0.8"/>')
    ly = H - 18
    svg.append(f'<line x1="{M}" y1="{ly - 5}" x2="{M + 30}" y2="{ly - 5}" stroke="black" stroke-width="2.2"/><text x="{M + 38}" y="{ly}">curve (evaluated by OCC)</text>')
    svg.append(f'<line x1="{M + 230}" y1="{ly - 5}" x2="{M + 260}" y2="{ly - 5}" stroke="black" stroke-opacity="0.35" stroke-dasharray="4 3"/><text x="{M + 268}" y="{ly}">control polygon</text>')
    svg.append(f'<rect x="{M + 410}" y="{ly - 10}" width="10" height="10" fill="#2e8b57" stroke="black" stroke-width="0.8"/><text x="{M + 428}" y="{ly}">knot OCC reads as C1</text>')
    svg.append(f'<rect x="{M + 600}" y="{ly - 10}" width="10" height="10" fill="#e67e22" stroke="black" stroke-width="0.8"/><text x="{M + 618}" y="{ly}">knot read as C0 (kink or G1 only)</text>')
    svg.append("</svg>")
    open(out, "w").write("\n".join(svg) + "\n")
    print(f"wrote {out}: {len(curves)} curves")


main()
