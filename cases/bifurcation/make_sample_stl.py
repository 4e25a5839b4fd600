#!/usr/bin/env python3
"""Writes lumen.stl, the sample lumen surface of a branching artery as a segmentation would give it:
the Y of bifurcation.geo (a 4 mm parent into two 3 mm daughters at +-30 degrees), open at its three
ends (no caps), with the sharp edges of the solids' union rounded, binary STL, in metres.

1. gmsh meshes the surface of bifurcation.geo (triangles of --size, default 0.3 mm).
2. The three flat end faces are dropped: a segmentation clipped across the vessels leaves open ends,
   which tools/geometry/stl2meshes closes again.
3. The surface within --radius (default 5 mm) of the branch point is smoothed by --iterations
   (default 20) Laplacian steps (each vertex moves half-way to the mean of its neighbours; the
   open ends' rims stay). The union's edges (where the daughters leave the parent's ball and meet at
   the carina) are sharp, and a wall layer offset along the normals folds at a sharp concave edge
   whatever its thickness; a segmented surface is smooth there. The smoothing takes 3.6% off the
   lumen's volume (the branch region's radius shrinks a little), the price of a wall that does not fold.

    python3 make_sample_stl.py [OUT.stl] [--size H] [--radius RS] [--iterations N] [--gmsh GMSH]

Needs gmsh 4.x with OpenCASCADE (Debian's) and Python 3 (standard library)."""
import argparse
import importlib.machinery
import importlib.util
import math
import os
import shutil
import struct
import subprocess
import sys
import tempfile

HERE = os.path.dirname(os.path.abspath(__file__))
TOOL = os.path.join(HERE, "..", "..", "tools", "geometry", "stl2meshes")
# bifurcation.geo's defaults: parent radius and length, daughter radius and length, angle
R, LP, RD, LD, ANG = 2.0e-3, 12e-3, 1.5e-3, 15e-3, math.radians(30)


def fail(msg):
    sys.stderr.write(f"error: make_sample_stl: {msg}\n")
    sys.exit(1)


def stl_tool():
    """tools/geometry/stl2meshes as a module (its STL reader and vertex merging)."""
    loader = importlib.machinery.SourceFileLoader("stl2meshes", TOOL)
    mod = importlib.util.module_from_spec(importlib.util.spec_from_loader("stl2meshes", loader))
    loader.exec_module(mod)
    return mod


def end_planes():
    """(point, normal) of the inlet plane and of the two daughters' end planes."""
    planes = [((0.0, 0.0, 0.0), (0.0, 0.0, -1.0))]
    for s in (1, -1):
        d = (s * math.sin(ANG), 0.0, math.cos(ANG))
        planes.append(((s * LD * math.sin(ANG), 0.0, LP + LD * math.cos(ANG)), d))
    return planes


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("out", nargs="?", default=os.path.join(HERE, "lumen.stl"))
    ap.add_argument("--size", type=float, default=0.3e-3, help="gmsh's triangle size (m)")
    ap.add_argument("--radius", type=float, default=5e-3, help="smooth within this distance of the branch point (m)")
    ap.add_argument("--iterations", type=int, default=20, help="Laplacian smoothing steps")
    ap.add_argument("--gmsh", default=os.environ.get("GMSH", "gmsh"))
    a = ap.parse_args()
    tool = stl_tool()
    tmp = tempfile.mkdtemp(prefix="fsibif-")
    try:
        raw = os.path.join(tmp, "union.stl")
        cmd = [a.gmsh, "-2", os.path.join(HERE, "bifurcation.geo"), "-setnumber", "lc", repr(a.size), "-format", "stl", "-o", raw]
        try:
            p = subprocess.run(cmd, capture_output=True, text=True)
        except OSError as e:
            fail(f"cannot run {a.gmsh} ({e.strerror}): install gmsh (Debian package gmsh) or pass --gmsh")
        if p.returncode != 0 or not os.path.exists(raw):
            fail("gmsh failed: " + " ".join(cmd) + "\n" + (p.stdout + p.stderr)[-1500:])
        verts, faces, _ = tool.merge_vertices(tool.read_stl(raw))
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    planes = end_planes()

    def on_end(x):
        return any(abs(sum((x[k] - c[k]) * n[k] for k in range(3))) < 1e-9 for c, n in planes)
    end = [on_end(x) for x in verts]
    faces = [f for f in faces if not all(end[i] for i in f)]  # the flat end faces go
    nb = [set() for _ in verts]
    for f in faces:
        for i in range(3):
            nb[f[i]].update((f[(i + 1) % 3], f[(i + 2) % 3]))
    # the rims (vertices on an end plane) stay; so does everything farther than --radius from the branch point
    free = [not end[i] and nb[i] and x[0] ** 2 + x[1] ** 2 + (x[2] - LP) ** 2 < a.radius ** 2 for i, x in enumerate(verts)]
    x = [list(v) for v in verts]
    for _ in range(a.iterations):
        x = [[p[k] + 0.5 * (sum(x[j][k] for j in nb[i]) / len(nb[i]) - p[k]) for k in range(3)] if free[i] else p
             for i, p in enumerate(x)]
    used = sorted({i for f in faces for i in f})
    with open(a.out, "wb") as f:
        f.write(b"bifurcation sample lumen (cases/bifurcation/make_sample_stl.py)".ljust(80, b" "))
        f.write(struct.pack("<I", len(faces)))
        for t in faces:
            p0, p1, p2 = (x[i] for i in t)
            n = tool.unit(tool.cross(tool.sub(p1, p0), tool.sub(p2, p0)))
            f.write(struct.pack("<12fH", *n, *p0, *p1, *p2, 0))
    print(f"make_sample_stl: {a.out}: {len(faces)} triangles, {len(used)} vertices, {sum(free)} smoothed")


if __name__ == "__main__":
    main()
