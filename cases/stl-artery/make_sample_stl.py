#!/usr/bin/env python3
"""Writes lumen.stl, the sample lumen surface of the stl-artery case: a gently curved tube as a
segmentation would give it, open at both ends (no caps), binary STL, in metres.

Centreline: an arc of radius 30 mm over 75 degrees in the x-z plane, starting at the origin along
+z and bending towards +x (length 39.27 mm). Lumen radius 2 mm with a mild, smooth narrowing of 15 %
in the middle (r = R (1 - 0.15 exp(-((s - S/2) / 4 mm)^2))), so the case is not just a torus.
32 points around, 80 sections along: 5,120 triangles, 256 KB.

    python3 make_sample_stl.py [OUT.stl]"""
import math
import struct
import sys

RC, ANGLE, R, NT, NS = 30e-3, math.radians(75), 2e-3, 32, 80


def section_point(s, theta):
    """Point of the lumen at arc length s along the centreline and angle theta around it."""
    S = RC * ANGLE
    r = R * (1 - 0.15 * math.exp(-((s - S / 2) / 4e-3) ** 2))
    phi = s / RC
    c = (RC * (1 - math.cos(phi)), 0.0, RC * math.sin(phi))   # centreline point
    n = (-math.cos(phi), 0.0, math.sin(phi))                    # normal in the bend plane (x-z)
    b = (0.0, 1.0, 0.0)
    return tuple(c[k] + r * (math.cos(theta) * n[k] + math.sin(theta) * b[k]) for k in range(3))


def main():
    out = sys.argv[1] if len(sys.argv) > 1 else "lumen.stl"
    S = RC * ANGLE
    rings = [[section_point(S * i / NS, 2 * math.pi * j / NT) for j in range(NT)] for i in range(NS + 1)]
    tris = []
    for i in range(NS):
        for j in range(NT):
            a, b = rings[i][j], rings[i][(j + 1) % NT]
            c, d = rings[i + 1][j], rings[i + 1][(j + 1) % NT]
            tris += [(a, c, b), (b, c, d)]
    with open(out, "wb") as f:
        f.write(b"stl-artery sample lumen (cases/stl-artery/make_sample_stl.py)".ljust(80, b" "))
        f.write(struct.pack("<I", len(tris)))
        for t in tris:
            u = [t[1][k] - t[0][k] for k in range(3)]
            v = [t[2][k] - t[0][k] for k in range(3)]
            nrm = (u[1] * v[2] - u[2] * v[1], u[2] * v[0] - u[0] * v[2], u[0] * v[1] - u[1] * v[0])
            ln = math.sqrt(sum(x * x for x in nrm)) or 1.0
            f.write(struct.pack("<3f", *(x / ln for x in nrm)))
            for p in t:
                f.write(struct.pack("<3f", *p))
            f.write(b"\0\0")
    print("%s: %d triangles, centreline %.5g m" % (out, len(tris), S))


if __name__ == "__main__":
    main()
