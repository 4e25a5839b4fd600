"""Checks of a fluid mesh and its wall mesh (the pair a case hands to the solvers), on the files
as written: groups present and non-empty, the boundary of each volume split exactly into its
surface groups, the fluid's "wall" nodes equal to the solid's "interface" nodes, every element
positive (tetrahedra: signed volume; hexahedra: the Jacobian at all eight corners), no node outside
the volume elements, node counts and volumes in the expected ranges.

    python3 meshcheck.py FLUID.msh SOLID.msh [--fluid-nodes LO:HI] [--solid-nodes LO:HI]
                         [--fluid-volume V] [--solid-volume V] [--volume-tol 0.02]

Standard library only; the reader is mshread.py beside this file."""
import argparse
import math
import os
import sys

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import mshread  # noqa: E402

FLUID_GROUPS = ("fluid", "inlet", "outlet", "wall")
SOLID_GROUPS = ("solid", "interface", "outer", "fixed_inlet", "fixed_outlet")

TET_FACES = ((0, 2, 1), (0, 1, 3), (0, 3, 2), (1, 2, 3))
HEX_FACES = ((0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7))
HEX_CORNERS = ((0, 1, 3, 4), (1, 2, 0, 5), (2, 3, 1, 6), (3, 0, 2, 7), (4, 7, 5, 0), (5, 4, 6, 1), (6, 5, 7, 2),
               (7, 6, 4, 3))
HEX_TETS = ((0, 1, 2, 6), (0, 2, 3, 6), (0, 3, 7, 6), (0, 7, 4, 6), (0, 4, 5, 6), (0, 5, 1, 6))


class Failure(Exception):
    pass


def check(cond, msg):
    if not cond:
        print("FAIL: " + msg, flush=True)
        raise Failure(msg)
    print("ok: " + msg, flush=True)


def det3(a, b, c):
    return (a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]))


def sub(p, q):
    return (p[0] - q[0], p[1] - q[1], p[2] - q[2])


def tet_volume(x0, x1, x2, x3):
    return det3(sub(x1, x0), sub(x2, x0), sub(x3, x0)) / 6.0


def tet_quality(x):
    """6 sqrt(2) V / l_rms^3: 1 for the regular tetrahedron, 0 for a flat one."""
    l2 = 0.0
    for i in range(4):
        for j in range(i + 1, 4):
            d = sub(x[i], x[j])
            l2 += d[0] * d[0] + d[1] * d[1] + d[2] * d[2]
    lrms = math.sqrt(l2 / 6.0)
    return 6.0 * math.sqrt(2.0) * tet_volume(*x) / lrms ** 3


def volume_stats(mesh, group):
    """(volume, number of cells, smallest cell measure relative to the mean, smallest tet quality,
    cell types) of a volume group. The measure is the tet's volume, or the hexahedron's smallest
    corner Jacobian (a positive value everywhere means a valid trilinear map)."""
    total, measures, quality, types = 0.0, [], 1.0, set()
    for etype, conn in mesh.groups[group][1]:
        x = [mesh.nodes[t] for t in conn]
        types.add(etype)
        if etype == 4:
            v = tet_volume(*x)
            measures.append(v)
            quality = min(quality, tet_quality(x))
            total += v
        elif etype == 5:
            jmin = min(det3(sub(x[b], x[a]), sub(x[c], x[a]), sub(x[d], x[a])) for a, b, c, d in HEX_CORNERS)
            measures.append(jmin / 6.0)
            total += sum(tet_volume(*(x[i] for i in t)) for t in HEX_TETS)
        else:
            raise Failure("group %s: element type %d is neither a tetrahedron nor a hexahedron" % (group, etype))
    mean = total / max(1, len(measures))
    return total, len(measures), min(measures) / mean, quality, types


def boundary_faces(mesh, group):
    count = {}
    for etype, conn in mesh.groups[group][1]:
        for f in (TET_FACES if etype == 4 else HEX_FACES):
            key = tuple(sorted(conn[i] for i in f))
            count[key] = count.get(key, 0) + 1
    return {k for k, c in count.items() if c == 1}


def check_boundary_split(mesh, volume, surfaces, label):
    bnd = boundary_faces(mesh, volume)
    seen = set()
    for s in surfaces:
        faces = [tuple(sorted(conn)) for _, conn in mesh.groups[s][1]]
        fs = set(faces)
        check(fs <= bnd, "%s: every face of %s lies on the boundary of %s (%d faces)" % (label, s, volume, len(fs)))
        check(not (fs & seen), "%s: %s shares no face with the other surface groups" % (label, s))
        seen |= fs
    check(seen == bnd, "%s: %s covers the whole boundary of %s (%d faces)" % (label, "+".join(surfaces), volume,
                                                                              len(bnd)))


def coordinate_sets_equal(a, b, tol):
    """True if the point lists a and b are the same set of points, each within tol of one of the other."""
    if len(a) != len(b):
        return False, "%d against %d nodes" % (len(a), len(b))
    cell = 4.0 * tol
    grid = {}
    for i, p in enumerate(b):
        grid.setdefault(tuple(int(math.floor(c / cell)) for c in p), []).append(i)
    used = set()
    worst = 0.0
    for p in a:
        key = tuple(int(math.floor(c / cell)) for c in p)
        best, bestd = None, None
        for dx in (-1, 0, 1):
            for dy in (-1, 0, 1):
                for dz in (-1, 0, 1):
                    for i in grid.get((key[0] + dx, key[1] + dy, key[2] + dz), ()):
                        d = max(abs(p[k] - b[i][k]) for k in range(3))
                        if bestd is None or d < bestd:
                            best, bestd = i, d
        if best is None or bestd > tol:
            return False, "node (%.17g, %.17g, %.17g) has no partner within %g" % (p + (tol,))
        if best in used:
            return False, "two nodes match the same partner near (%.17g, %.17g, %.17g)" % p
        used.add(best)
        worst = max(worst, bestd)
    return True, "largest distance %g" % worst


def bbox_size(points):
    lo = [min(p[k] for p in points) for k in range(3)]
    hi = [max(p[k] for p in points) for k in range(3)]
    return math.sqrt(sum((hi[k] - lo[k]) ** 2 for k in range(3)))


def parse_range(s):
    lo, hi = s.split(":")
    return int(lo), int(hi)


def group_flatness(mesh, group):
    """How far the nodes of a surface group lie off its plane (through its first node, normal to the
    sum of its faces' area vectors, Newell's rule for triangles and quadrangles), and its size across."""
    nrm = [0.0, 0.0, 0.0]
    for _, conn in mesh.groups[group][1]:
        for i in range(len(conn)):
            p, q = mesh.nodes[conn[i]], mesh.nodes[conn[(i + 1) % len(conn)]]
            for k in range(3):
                nrm[k] += p[(k + 1) % 3] * q[(k + 2) % 3] - p[(k + 2) % 3] * q[(k + 1) % 3]
    pts = [mesh.nodes[t] for t in mesh.group_nodes(group)]
    ln = math.sqrt(sum(x * x for x in nrm))
    off = max(abs(sum((q[k] - pts[0][k]) * nrm[k] for k in range(3))) for q in pts) / ln if ln > 0 else float("inf")
    across = max(math.dist(q, pts[0]) for q in pts)
    return off, across


def check_pair(fluid_path, solid_path, fluid_nodes=None, solid_nodes=None, fluid_volume=None, solid_volume=None,
               volume_tol=0.02, min_quality=0.02):
    """Runs every check on the pair; returns a dict of figures (node and cell counts, volumes). Raises
    Failure at the first failed check."""
    fluid = mshread.read(fluid_path)
    solid = mshread.read(solid_path)
    figures = {}
    for mesh, groups, label, vol in ((fluid, FLUID_GROUPS, "fluid", "fluid"), (solid, SOLID_GROUPS, "solid", "solid")):
        for g in groups:
            check(g in mesh.groups and len(mesh.groups[g][1]) > 0,
                  "%s mesh (MSH %s): group %s exists and is not empty (%d elements)" %
                  (label, mesh.version, g, len(mesh.groups.get(g, (0, []))[1])))
        check(mesh.groups[vol][0] == 3, "%s: group %s is a volume" % (label, vol))
        for g in groups[1:]:
            check(mesh.groups[g][0] == 2, "%s: group %s is a surface" % (label, g))
        used = mesh.group_nodes(vol)
        check(used == set(mesh.nodes), "%s: every node of the file belongs to a volume element (%d nodes)" %
              (label, len(mesh.nodes)))
        check_boundary_split(mesh, vol, groups[1:], label)
        v, ncells, rel, quality, types = volume_stats(mesh, vol)
        check(rel > 1e-3, "%s: every cell positive, the smallest %.3g of the mean (%d cells, types %s)" %
              (label, rel, ncells, sorted(types)))
        if 4 in types:
            check(quality > min_quality, "%s: smallest tetrahedron quality %.3f > %g" % (label, quality, min_quality))
        figures[label + "_nodes"] = len(mesh.nodes)
        figures[label + "_cells"] = ncells
        figures[label + "_volume"] = v
        for g in groups[1:]:
            figures["%s_%s_nodes" % (label, g)] = len(mesh.group_nodes(g))
    wall = [fluid.nodes[t] for t in sorted(fluid.group_nodes("wall"))]
    iface = [solid.nodes[t] for t in sorted(solid.group_nodes("interface"))]
    tol = 1e-12 * bbox_size(list(fluid.nodes.values()))
    same, why = coordinate_sets_equal(wall, iface, tol)
    check(same, "fluid wall nodes = solid interface nodes (%d nodes, tolerance %g m): %s" % (len(wall), tol, why))
    for end in ("inlet", "outlet"):
        ring = [solid.nodes[t] for t in solid.group_nodes("fixed_" + end)]
        fluid_end = {fluid.nodes[t] for t in fluid.group_nodes(end)}
        shared = [p for p in ring if p in fluid_end]
        rim = {fluid.nodes[t] for t in fluid.group_nodes(end) & fluid.group_nodes("wall")}
        check(set(shared) == rim and len(rim) > 0,
              "the fluid's %s rim (%d nodes) is the inner edge of the solid's fixed_%s" % (end, len(rim), end))
    # the ends are planes: the mesh motion slides their nodes in their plane and checks it to 1e-6 of
    # their size (meshmotion_slip); a mesh made in double precision is flat to roundoff
    ends = sorted(g for g in fluid.groups if g.startswith("outlet_")) or ["outlet"]
    for mesh, label, g in [(fluid, "fluid", "inlet")] + [(fluid, "fluid", g) for g in ends] + [(solid, "solid", "fixed_inlet")]:
        off, across = group_flatness(mesh, g)
        check(off <= 1e-9 * across, "%s: %s is flat (%.2g m off its plane, %.3g m across)" % (label, g, off, across))
    for key, rng in (("fluid_nodes", fluid_nodes), ("solid_nodes", solid_nodes)):
        if rng:
            lo, hi = rng
            check(lo <= figures[key] <= hi, "%s = %d in [%d, %d]" % (key, figures[key], lo, hi))
    for key, ref in (("fluid_volume", fluid_volume), ("solid_volume", solid_volume)):
        if ref:
            err = abs(figures[key] / ref - 1)
            check(err < volume_tol, "%s %.6g m^3 against %.6g: %.2f%% < %.1f%%" %
                  (key, figures[key], ref, 100 * err, 100 * volume_tol))
    return figures


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("fluid")
    ap.add_argument("solid")
    ap.add_argument("--fluid-nodes", type=parse_range)
    ap.add_argument("--solid-nodes", type=parse_range)
    ap.add_argument("--fluid-volume", type=float)
    ap.add_argument("--solid-volume", type=float)
    ap.add_argument("--volume-tol", type=float, default=0.02)
    a = ap.parse_args()
    try:
        fig = check_pair(a.fluid, a.solid, a.fluid_nodes, a.solid_nodes, a.fluid_volume, a.solid_volume, a.volume_tol)
    except (Failure, mshread.MshError) as e:
        print("FAIL: %s" % e)
        return 1
    for k, v in fig.items():
        print("%s: %s" % (k, v))
    return 0


if __name__ == "__main__":
    sys.exit(main())
