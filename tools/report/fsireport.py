#!/usr/bin/env python3
"""Turn a rigid-wall and an elastic-wall run of the same case into a report folder (issue 6):

    /usr/bin/python3 tools/report/fsireport.py --rigid out/ica-rigid --elastic out/ica-elastic \\
        --out out/ica-report [--period 0.951] [--peak-time T] [--diameter D]

writes into OUT
  report.md            a markdown table of the figures the seed (Torii et al. 2006, section 3) reports
                       and what they are measured from
  report.json          the same figures, machine-readable
  inlet_flow.png, outlet_pressure.png, max_wss.png, max_displacement.png, coupling_iterations.png
                       (and wall_probes.png when the fluid recorded wall probes)
  wss-difference.h5/.xdmf   the lumen wall surface with |WSS| of both walls at peak systole, the
                       time-averaged |WSS| (TAWSS) and the oscillatory shear index (OSI) of both, their
                       differences (elastic minus rigid) and the elastic wall displacement at peak
                       systole; open the .xdmf in ParaView

Peak systole is the step of largest inlet flow in the last full cardiac cycle of the common time
range of the two runs (cycles start at t = 0 and last --period seconds); without --period, or when
the runs are shorter than a cycle, in the whole common time range; --peak-time picks the step nearest
to a given time instead. The time-averaged WSS (TAWSS) and the oscillatory shear index,
OSI = (1 - |int WSS dt| / int |WSS| dt) / 2, are taken over the same window from the field outputs in
it (each stands for the interval since the one before: exact when the fields are written every step,
as cases/ica/study does). The table gives the OSI's maximum, its area-weighted mean and the share of
the wall where it exceeds 0.1, the inlet and outlet rims left out as for the maximum WSS.

Needs numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib, for
/usr/bin/python3). Either run may be left out (--rigid or --elastic alone): its own figures, plots and
wall fields (wall-wss.xdmf) are written, the comparison is not."""
import argparse
import csv
import json
import math
import os
import sys
import xml.etree.ElementTree as ET

MMHG = 133.322387415  # Pa (the study and newcase use the same)
FLAT = 5e-3  # two runs' inflow peaks at different steps are one peak if each run's inflow there is this close to its maximum
OSI_THRESHOLD = 0.1  # the report gives the share of the wall where the OSI is above this (a common marker of oscillating shear)
SEED = {"wss_ratio": 139.0 / 186.0, "displacement_over_diameter": 0.815e-3 / 4.0e-3, "area_change_A": 0.06}


PLOTS = ("inlet_flow", "outlet_pressure", "max_wss", "max_displacement", "coupling_iterations", "wall_probes")
OUTPUTS = ["report.md", "report.json"] + [p + ".png" for p in PLOTS] + [f + e for f in ("wss-difference", "wall-wss") for e in (".h5", ".xdmf")]


class ReportError(Exception):
    pass


def need_modules():
    try:
        global np, h5py
        import numpy as np
        import h5py
        import matplotlib
        matplotlib.use("Agg")
    except ImportError as e:
        raise ReportError(f"{e.name} is not importable by {sys.executable}: install the Debian packages python3-numpy "
                          "python3-h5py python3-matplotlib and run the script with /usr/bin/python3")


def read_csv(path):
    if not os.path.exists(path):
        return {}
    with open(path) as f:
        rows = list(csv.DictReader(f))
    if not rows:
        return {}
    for i, r in enumerate(rows):  # a row cut short (a run stopped while writing it) is not read as NaNs
        if None in r.values() or None in r:
            raise ReportError(f"{path}: row {i + 2} has {len([v for v in r.values() if v is not None])} of {len(rows[0])} "
                              "columns (the run stopped while writing it?)")
    try:
        return {k: np.array([float(r[k]) if r[k] != "" else np.nan for r in rows]) for k in rows[0]}
    except ValueError as e:
        raise ReportError(f"{path}: {e}")


def read_xdmf(path):
    """The grids of an XDMF temporal collection written by common/fsioutput.c: a list of
    (time, {attribute: (h5 file, dataset)}), and the mesh file."""
    folder = os.path.dirname(path)
    try:
        root = ET.parse(path).getroot()
    except ET.ParseError as e:
        raise ReportError(f"cannot read {path}: {e}")
    grids, mesh = [], None
    for g in root.iter("Grid"):
        if g.get("GridType") != "Uniform":
            continue
        t = float(g.find("Time").get("Value"))
        attrs = {}
        for a in g.findall("Attribute"):
            f, d = a.find("DataItem").text.strip().split(":")
            attrs[a.get("Name")] = (os.path.join(folder, f), d.lstrip("/"))
        geo = g.find("Geometry/DataItem").text.strip().split(":")[0]
        mesh = os.path.join(folder, geo)
        grids.append((t, attrs))
    return grids, mesh


def h5read(path, name):
    if not os.path.exists(path):
        raise ReportError(f"{path} is missing (named in the XDMF index of its folder)")
    with h5py.File(path, "r") as f:
        if name not in f:
            raise ReportError(f"{path} has no dataset {name}")
        return f[name][...]


class Mesh:
    """A mesh file of fsioutput.c, its rows put in the order of the vertex global ids (the mesh file's
    numbering, the same whatever the partition): self.perm[k] is the file row of sorted node k."""

    def __init__(self, path):
        gid = h5read(path, "vertex_gid").ravel()
        self.path = path
        self.perm = np.argsort(gid, kind="stable")
        self.gid = gid[self.perm]
        self.x = h5read(path, "coordinates")[self.perm]
        inv = np.empty_like(self.perm)
        inv[self.perm] = np.arange(len(self.perm))
        self.cells = inv[h5read(path, "connectivity")]  # in sorted node numbers
        self.size = float(np.max(np.ptp(self.x, axis=0))) if len(self.x) else 1.0

    def field(self, path, name):
        return h5read(path, name)[self.perm]

    def same_as(self, other):
        """None when the two meshes are the same, else what differs."""
        if len(self.gid) != len(other.gid) or len(self.cells) != len(other.cells):
            return f"{len(self.gid)} nodes / {len(self.cells)} cells against {len(other.gid)} / {len(other.cells)}"
        if not np.array_equal(self.gid, other.gid):
            return "different node ids"
        d = float(np.max(np.abs(self.x - other.x))) if len(self.x) else 0.0
        if d > 1e-9 * self.size:  # both written from the same mesh file with 17 digits: equal to round-off
            return f"node coordinates differ by up to {d:.3g} m"
        a, b = np.sort(self.cells, axis=1), np.sort(other.cells, axis=1)
        if not np.array_equal(a[np.lexsort(a.T[::-1])], b[np.lexsort(b.T[::-1])]):
            return "different cells"
        return None


# local faces of a cell in VTK/XDMF vertex order (fsioutput.c); Boundary turns each one to point out of its cell
FACES = {8: [(0, 3, 2, 1), (4, 5, 6, 7), (0, 1, 5, 4), (1, 2, 6, 5), (2, 3, 7, 6), (3, 0, 4, 7)],
         4: [(0, 2, 1), (0, 1, 3), (1, 2, 3), (0, 3, 2)]}


class Boundary:
    """The boundary faces of a volume mesh and which of them are the lumen wall: a wall face has only
    wall nodes (the fluid writes a non-zero WSS at wall nodes, zero elsewhere). The other boundary
    faces are the openings (inlet, outlets); wall nodes on them are the rims, which the fluid leaves
    out of its max_wss_pa (fluid/fluidpost.c) and so does the report."""

    def __init__(self, mesh, wall_node):
        nen = mesh.cells.shape[1]
        if nen not in FACES:
            raise ReportError(f"{mesh.path}: cells of {nen} vertices are not supported (tetrahedra or hexahedra)")
        faces = np.concatenate([mesh.cells[:, list(f)] for f in FACES[nen]])
        owner = np.tile(np.arange(len(mesh.cells)), len(FACES[nen]))
        key = np.sort(faces, axis=1)
        _, first, count = np.unique(key, axis=0, return_index=True, return_counts=True)
        bf = faces[first[count == 1]]
        bo = owner[first[count == 1]]
        x = mesh.x
        # orient every boundary face away from its cell, whatever the cell's orientation
        centre = x[mesh.cells[bo]].mean(axis=1)
        fc = x[bf].mean(axis=1)
        nrm = np.cross(x[bf[:, 1]] - x[bf[:, 0]], x[bf[:, -1]] - x[bf[:, 0]])
        flip = np.einsum("ij,ij->i", nrm, fc - centre) < 0
        bf[flip] = bf[flip][:, ::-1]
        is_wall = wall_node[bf].all(axis=1)
        self.wall_faces = bf[is_wall]
        self.open_faces = bf[~is_wall]
        self.rim = np.zeros(len(x), bool)
        self.rim[self.open_faces.ravel()] = True
        self.rim &= wall_node
        self.wall_node = wall_node
        # triangles of the wall (quadrilaterals split along a diagonal), outward
        if bf.shape[1] == 4:
            f = self.wall_faces
            self.tri = np.concatenate([f[:, [0, 1, 2]], f[:, [0, 2, 3]]])
        else:
            self.tri = self.wall_faces.copy()
        self.x = x
        self.scale = mesh.size
        a, b, c = x[self.tri[:, 0]], x[self.tri[:, 1]], x[self.tri[:, 2]]
        n2 = np.cross(b - a, c - a)
        self.tri_area = 0.5 * np.linalg.norm(n2, axis=1)
        self.tri_normal = n2 / np.maximum(2 * self.tri_area, 1e-300)[:, None]
        self.tri_centre = (a + b + c) / 3

    def opening_diameter(self):
        """Mean equivalent diameter of the openings (inlet and outlets): 2 sqrt(A / pi) per connected
        patch of opening faces."""
        f = self.open_faces
        if not len(f):
            return None
        parent = {}

        def find(i):
            while parent.setdefault(i, i) != i:
                parent[i] = parent[parent[i]]
                i = parent[i]
            return i
        for row in f:
            r = find(int(row[0]))
            for v in row[1:]:
                parent[find(int(v))] = r
        x = self.x
        area = 0.5 * np.linalg.norm(np.cross(x[f[:, 1]] - x[f[:, 0]], x[f[:, -1]] - x[f[:, 0]]), axis=1)
        if f.shape[1] == 4:  # a planar quadrilateral: the cross product of its diagonals
            area = 0.5 * np.linalg.norm(np.cross(x[f[:, 2]] - x[f[:, 0]], x[f[:, 3]] - x[f[:, 1]]), axis=1)
        patches = {}
        for row, a in zip(f, area):
            r = find(int(row[0]))
            patches[r] = patches.get(r, 0.0) + a
        return float(np.mean([2 * math.sqrt(a / math.pi) for a in patches.values()]))

    def section(self, p, diameter, u=None):
        """The cross-section of the lumen through the point p: the plane through p normal to the local
        axis (the direction the wall normals within one diameter avoid: the eigenvector of the smallest
        eigenvalue of sum(a n n^T) over those wall triangles; estimated twice, the second time around
        the first section's centroid), cut with the wall triangles; the closed loop nearest p. Its
        area in the reference configuration, and with the wall displacement u (per node) the area of
        the same material section projected on that plane. Returns a dict, or None when the cut is not
        one closed loop."""
        centre = np.asarray(p, float)
        out = None
        for _ in range(2):
            near = np.linalg.norm(self.tri_centre - centre, axis=1) < diameter
            if near.sum() < 3:
                return None
            m = self.tri_normal[near]
            M = (m * self.tri_area[near, None]).T @ m
            axis = np.linalg.eigh(M)[1][:, 0]
            out = self._cut(np.asarray(p, float), axis, u)
            if out is None:
                return None
            centre = out["centroid"]
        return out

    def _cut(self, p, n, u):
        x = self.x
        s = (x - p) @ n
        s[np.abs(s) < 1e-9 * self.scale] = 0  # a ring of nodes in the plane (a straight part): on it, not round-off on either side
        pos = s >= 0
        tri = self.tri[(pos[self.tri].sum(axis=1) % 3) != 0]  # crossing triangles
        tnorm = self.tri_normal[(pos[self.tri].sum(axis=1) % 3) != 0]
        segs = []
        for t, m in zip(tri, tnorm):
            pts = []
            for i, j in ((t[0], t[1]), (t[1], t[2]), (t[2], t[0])):
                if pos[i] == pos[j]:
                    continue
                i, j = (i, j) if i < j else (j, i)
                w = s[i] / (s[i] - s[j])
                key = ("n", i) if w == 0 else ("n", j) if w == 1 else ("e", i, j)
                pts.append((key, i, j, w))
            a, b = pts
            if a[0] == b[0]:
                continue  # the triangle touches the plane at one node
            xa, xb = (1 - a[3]) * x[a[1]] + a[3] * x[a[2]], (1 - b[3]) * x[b[1]] + b[3] * x[b[2]]
            if np.dot(xb - xa, np.cross(n, m)) < 0:  # counter-clockwise about n, seen from the lumen
                a, b = b, a
            segs.append((a, b))
        if not segs:
            return None
        parent = {}

        def find(k):
            while parent.setdefault(k, k) != k:
                parent[k] = parent[parent[k]]
                k = parent[k]
            return k
        for a, b in segs:
            parent[find(a[0])] = find(b[0])
        pt = lambda q, X: (1 - q[3]) * X[q[1]] + q[3] * X[q[2]]  # noqa: E731
        best, dmin = None, np.inf
        for a, b in segs:
            d = np.linalg.norm(pt(a, x) - p)
            if d < dmin:
                best, dmin = find(a[0]), d
        loop = [(a, b) for a, b in segs if find(a[0]) == best]
        # a closed loop: every point starts one segment and ends one
        starts, ends = {}, {}
        for a, b in loop:
            starts[a[0]] = starts.get(a[0], 0) + 1
            ends[b[0]] = ends.get(b[0], 0) + 1
        if starts != ends or any(v != 1 for v in starts.values()):
            return None

        def polygon(X):
            area, c = 0.0, np.zeros(3)
            for a, b in loop:
                pa, pb = pt(a, X) - p, pt(b, X) - p
                w = 0.5 * np.dot(np.cross(pa, pb), n)
                area += w
                c += w * (pa + pb) / 3
            return area, p + c / area
        area, centroid = polygon(x)
        if area < 0:  # the loop ran clockwise about n (inward-facing triangles): turn n round
            n = -n
            area = -area
        res = {"point": p.tolist(), "axis": n.tolist(), "area_m2": area, "centroid": centroid, "points": len(loop)}
        if u is not None:
            xd = x + u
            area_d, centroid_d = polygon(xd)
            res.update(area_deformed_m2=area_d, area_change=area_d / area - 1,
                       centroid_shift_m=float(np.linalg.norm(centroid_d - centroid)),
                       radius_change_m=math.sqrt(area_d / math.pi) - math.sqrt(area / math.pi))
        return res


class Run:
    def __init__(self, folder, label):
        self.folder, self.label = folder, label
        if not os.path.isdir(folder):
            raise ReportError(f"{label} run: no folder {folder}")
        path = os.path.join(folder, "summary.json")
        if not os.path.exists(path):
            raise ReportError(f"{label} run: no summary.json in {folder} (run the case first)")
        with open(path) as f:
            try:
                self.summary = json.load(f)
            except ValueError as e:
                raise ReportError(f"{label} run: {path} is no valid JSON ({e}): the run stopped while writing it?")
        self.fluid = read_csv(os.path.join(folder, "fluid.csv"))
        if not self.fluid or not len(self.fluid.get("time", [])):
            raise ReportError(f"{label} run: no steps in {folder}/fluid.csv (status {self.summary.get('status')}"
                              f"{', ' + self.summary['reason'] if self.summary.get('reason') else ''})")
        self.coupling = read_csv(os.path.join(folder, "coupling.csv"))
        self.t = self.fluid["time"]
        if len(self.t) < 2:
            raise ReportError(f"{label} run: one step only in {folder}/fluid.csv: a report needs two at least "
                              "(the time step is read from the first two times)")
        self.dt = float(self.t[1] - self.t[0])
        self.grids, self.mesh_path = [], None
        xdmf = os.path.join(folder, "fluid.xdmf")
        if os.path.exists(xdmf):
            grids, self.mesh_path = read_xdmf(xdmf)
            self.grids = [(t, a) for t, a in grids if "tawss" not in a]  # the last one is the run's average
        self._mesh = None

    def get(self, key, default=None):
        return self.summary.get(key, default)

    @property
    def mesh(self):
        if self._mesh is None:
            if not self.mesh_path:
                raise ReportError(f"{self.label} run: no field output in {self.folder} (fluid.xdmf): set "
                                  "fluid: {output_interval: N} in the case, or -fluid_output_interval 1")
            self._mesh = Mesh(self.mesh_path)
        return self._mesh

    def field_times(self):
        return np.array([t for t, _ in self.grids])

    def wss(self, t):
        """|WSS| per node (sorted by id) at the output time t."""
        return np.linalg.norm(self.wss_vector(t), axis=1)

    def wss_vector(self, t):
        """The WSS vector per node (sorted by id, one row of 3 per node) at the output time t."""
        for tt, attrs in self.grids:
            if abs(tt - t) <= 1e-3 * self.dt:
                if "wss" not in attrs:
                    raise ReportError(f"{self.label} run: the output at t = {t:.6g} s has no wss")
                v = self.mesh.field(*attrs["wss"])
                if v.ndim != 2 or v.shape[1] != 3:
                    raise ReportError(f"{self.label} run: the wss field at t = {t:.6g} s has shape {v.shape}, not one vector per node")
                return v
        ft = self.field_times()
        raise ReportError(f"{self.label} run: no field output at t = {t:.6g} s in {self.folder}/fluid.xdmf "
                          f"(fields at {len(ft)} times{', ' + ', '.join(f'{v:.6g}' for v in ft[:8]) if len(ft) else ''}"
                          f"{' ...' if len(ft) > 8 else ''}): rerun with -fluid_output_interval 1, or pass --peak-time "
                          "one of these times")

    def step_at(self, t):
        k = int(np.argmin(np.abs(self.t - t)))
        return k if abs(self.t[k] - t) <= 0.5 * self.dt else None

    def pressure_keys(self):
        """The outlets' pressure columns (<outlet>_pressure; not the inlet's mean pressure)."""
        return [k for k in self.fluid if k.endswith("_pressure") and k != "inlet_pressure"]


class WallDisplacement:
    """The elastic wall's displacement on the fluid mesh's nodes at the times it was written: from the
    mesh motion's output (meshmotion/meshmotion.xdmf, the fluid mesh, matched by node id) if there is
    one, else from the solid's (solid.xdmf, its interface nodes matched to the fluid's wall nodes by
    coordinates: the two meshes share those points, fsi-coupler matches them the same way)."""

    def __init__(self, run, fluid_mesh, wall_node):
        self.source, self.items = None, []
        mm = os.path.join(run.folder, "meshmotion", "meshmotion.xdmf")
        so = os.path.join(run.folder, "solid.xdmf")
        if os.path.exists(mm):
            grids, mesh_path = read_xdmf(mm)
            grids = [(t, a["mesh_displacement"]) for t, a in grids if "mesh_displacement" in a]
            if grids:
                m = Mesh(mesh_path)
                why = m.same_as(fluid_mesh)
                if why:
                    raise ReportError(f"{run.label} run: the mesh motion's mesh {mesh_path} is not the fluid's ({why})")
                self.source = "mesh motion output (meshmotion/meshmotion.xdmf)"
                self.items = [(t, lambda a=a, m=m: m.field(*a) * wall_node[:, None]) for t, a in grids]
                return
        if os.path.exists(so):
            grids, mesh_path = read_xdmf(so)
            grids = [(t, a["displacement"]) for t, a in grids if "displacement" in a]
            if grids:
                m = Mesh(mesh_path)
                tol = 1e-9 * fluid_mesh.size
                # cells of size tol; a point is looked for in its cell and the 26 around it, so that two copies of
                # one point equal to round-off match also when they fall on either side of a cell's face
                index = {}
                for k, xx in enumerate(m.x):
                    index.setdefault(tuple(np.floor(xx / tol).astype(np.int64)), []).append(k)
                around = [(i, j, l) for i in (-1, 0, 1) for j in (-1, 0, 1) for l in (-1, 0, 1)]
                rows = np.full(len(fluid_mesh.x), -1)
                for v in np.flatnonzero(wall_node):
                    x = fluid_mesh.x[v]
                    c = np.floor(x / tol).astype(np.int64)
                    for o in around:
                        hit = [k for k in index.get((c[0] + o[0], c[1] + o[1], c[2] + o[2]), ()) if np.linalg.norm(m.x[k] - x) <= tol]
                        if hit:
                            rows[v] = hit[0]
                            break
                bad = np.flatnonzero(wall_node & (rows < 0))
                if len(bad):
                    raise ReportError(f"{run.label} run: {len(bad)} fluid wall nodes are not nodes of the solid mesh "
                                      f"{mesh_path} (first at {fluid_mesh.x[bad[0]].tolist()}): not the same interface")

                def load(a, m=m, rows=rows):
                    d = m.field(*a)[np.maximum(rows, 0)]
                    d[rows < 0] = 0
                    return d
                self.source = "solid output (solid.xdmf, interface nodes)"
                self.items = [(t, lambda a=a: load(a)) for t, a in grids]
                return

    def at(self, t, dt):
        for tt, f in self.items:
            if abs(tt - t) <= 1e-3 * dt:
                return f()
        return None

    def maximum(self):
        """(|u| max, time, node) over all written times."""
        best = (0.0, None, None)
        for t, f in self.items:
            m = np.linalg.norm(f(), axis=1)
            k = int(np.argmax(m))
            if m[k] > best[0]:
                best = (float(m[k]), t, k)
        return best


def window(runs, period):
    """The common time range of the runs, and in it the window for peak systole and the time average:
    (start, end, description)."""
    t_end = min(float(r.t[-1]) for r in runs)
    t0 = max(float(r.t[0]) - r.dt for r in runs)
    if t_end <= t0 + 1e-9 * max(1.0, abs(t_end)):
        ranges = ", ".join(f"{r.label} t in ({float(r.t[0]) - r.dt:.6g}, {float(r.t[-1]):.6g}] s" for r in runs)
        raise ReportError(f"the runs share no time ({ranges}): compare runs over the same cycle, as cases/ica/study "
                          "runs both walls from the same start-up")
    for r in runs[1:]:
        def common(x):
            return x.t[(x.t > t0 + 1e-9) & (x.t <= t_end + 1e-9)]
        a, b = common(runs[0]), common(r)
        if len(a) != len(b) or np.max(np.abs(a - b)) > 1e-3 * runs[0].dt:
            raise ReportError(f"the runs do not have the same time steps in their common time t in ({t0:.6g}, {t_end:.6g}] s "
                              f"(dt {runs[0].dt:.6g} s, {len(a)} steps, against {r.dt:.6g} s, {len(b)} steps): not two runs of one case")
    if period:
        # a cycle is full if the common steps cover it to half a step (runs may start at a later cycle: a
        # start-up run before them, as in cases/ica/study)
        k = math.floor((t_end + 0.5 * runs[0].dt) / period)
        if k >= 1 and (k - 1) * period >= t0 - 0.5 * runs[0].dt:
            return (k - 1) * period, k * period, f"cycle {k} (t in ({(k - 1) * period:.4g}, {k * period:.4g}] s, period {period:g} s)"
        return t0, t_end, f"the whole common run (t in ({t0:.4g}, {t_end:.4g}] s: it holds no full {period:g} s cycle)"
    return t0, t_end, f"the whole common run (t in ({t0:.4g}, {t_end:.4g}] s; no --period given)"


def peak_systole(runs, ws, we, peak_time):
    if peak_time is not None:
        k = [r.step_at(peak_time) for r in runs]
        if any(v is None for v in k):
            raise ReportError(f"--peak-time {peak_time:g}: no step at that time in the "
                              + " and ".join(r.label for r, v in zip(runs, k) if v is None) + " run")
        return float(runs[0].t[k[0]]), "given (--peak-time)"
    peaks = []
    for r in runs:
        sel = np.flatnonzero((r.t > ws + 1e-3 * r.dt) & (r.t <= we + 1e-3 * r.dt))
        if not len(sel):
            raise ReportError(f"{r.label} run: no step in the window ({ws:.6g}, {we:.6g}] s")
        k = sel[int(np.argmax(r.fluid["inlet_flow"][sel]))]
        peaks.append((float(r.t[k]), float(r.fluid["inlet_flow"][k])))
    if max(p[0] for p in peaks) - min(p[0] for p in peaks) > 0.5 * runs[0].dt:
        # a flat top (the measured inflows of the two runs differ in the last digits): the first run's peak
        # (the rigid one's, whose inflow is the prescribed one) if it is within FLAT of every run's maximum
        t = peaks[0][0]
        close = all(r.fluid["inlet_flow"][r.step_at(t)] >= (1 - FLAT) * p[1] for r, p in zip(runs, peaks))
        if not close:
            raise ReportError("no common peak-systole time: the largest inlet flow is at "
                              + ", ".join(f"t = {p[0]:.6g} s ({p[1]:.4g} m^3/s) in the {r.label} run" for p, r in zip(peaks, runs))
                              + f" (more than {100 * FLAT:g}% apart): the runs do not have the same inflow; pass --peak-time T to compare at one time")
        return t, f"largest inlet flow in the window ({runs[0].label} run; within {100 * FLAT:g}% of the largest in the others)"
    return peaks[0][0], "largest inlet flow in the window"


def fmt(v, spec=".4g"):
    return "-" if v is None or (isinstance(v, float) and not math.isfinite(v)) else format(v, spec)


def xyz(p):
    return "-" if p is None else "(" + ", ".join(f"{1e3 * c:.2f}" for c in p) + ") mm"


def write_wall(out, name, mesh, bd, fields, time):
    """The wall surface (wall nodes, wall faces) with the given nodal fields, HDF5 + XDMF."""
    nodes = np.flatnonzero(bd.wall_node)
    local = np.full(len(mesh.x), -1)
    local[nodes] = np.arange(len(nodes))
    conn = local[bd.wall_faces]
    topo = {4: "Quadrilateral", 3: "Triangle"}[conn.shape[1]]
    h5 = os.path.join(out, name + ".h5")
    with h5py.File(h5 + ".tmp", "w") as f:
        f["coordinates"] = mesh.x[nodes]
        f["connectivity"] = conn.astype(np.int64)
        f["vertex_gid"] = mesh.gid[nodes].reshape(-1, 1).astype(np.int64)
        for field, v in fields.items():
            f[field] = np.asarray(v)[nodes].reshape(len(nodes), -1)
    os.replace(h5 + ".tmp", h5)
    lines = ['<?xml version="1.0" ?>', '<!DOCTYPE Xdmf SYSTEM "Xdmf.dtd" []>', '<Xdmf Version="3.0">', " <Domain>",
             '  <Grid Name="wall" GridType="Uniform">', f'   <Time Value="{time:.12g}"/>',
             f'   <Topology TopologyType="{topo}" NumberOfElements="{len(conn)}">',
             f'    <DataItem Dimensions="{len(conn)} {conn.shape[1]}" NumberType="Int" Precision="8" Format="HDF">{name}.h5:/connectivity</DataItem>',
             "   </Topology>", '   <Geometry GeometryType="XYZ">',
             f'    <DataItem Dimensions="{len(nodes)} 3" NumberType="Float" Precision="8" Format="HDF">{name}.h5:/coordinates</DataItem>',
             "   </Geometry>"]
    for field, v in fields.items():
        nc = 1 if np.ndim(v) == 1 else np.shape(v)[1]
        lines += [f'   <Attribute Name="{field}" AttributeType="{"Scalar" if nc == 1 else "Vector"}" Center="Node">',
                  f'    <DataItem Dimensions="{len(nodes)} {nc}" NumberType="Float" Precision="8" Format="HDF">{name}.h5:/{field}</DataItem>',
                  "   </Attribute>"]
    lines += ["  </Grid>", " </Domain>", "</Xdmf>"]
    with open(os.path.join(out, name + ".xdmf"), "w") as f:
        f.write("\n".join(lines) + "\n")


def field_figures(runs, a, fig):
    """The figures from the fluid's (and the elastic wall's) fields: fills fig and writes the wall
    surface with the WSS fields (and their differences when both runs are there)."""
    by = {r.label: r for r in runs}
    for r in runs[1:]:
        why = runs[0].mesh.same_as(r.mesh)
        if why:
            raise ReportError(f"the runs are not on the same fluid mesh ({runs[0].mesh.path} against {r.mesh.path}: {why})")
    mesh = runs[0].mesh
    tp = fig["peak_time_s"]
    w = {r.label: r.wss(tp) for r in runs}
    wall = np.zeros(len(mesh.x), bool)
    for v in w.values():
        wall |= v > 0
    if wall.sum() < 3:
        raise ReportError(f"no wall nodes: the WSS at t = {tp:.6g} s is zero everywhere")
    bd = Boundary(mesh, wall)
    inner = wall & ~bd.rim
    diameter = a.diameter or bd.opening_diameter()
    fig["diameter_m"] = diameter
    fig["diameter_source"] = "--diameter" if a.diameter else "mean equivalent diameter of the inlet and outlets"
    fig["wall_nodes"] = int(wall.sum())
    # the maxima over the wall without the rims (as the fluid's max_wss_pa)
    for lab, v in w.items():
        k = int(np.argmax(np.where(inner, v, -1)))
        fig[f"{lab}_peak_max_wss_field_pa"] = float(v[k])
        fig[f"{lab}_peak_max_wss_node"] = int(mesh.gid[k])
        fig[f"{lab}_peak_max_wss_xyz_m"] = mesh.x[k].tolist()
    u_peak, fig["displacement_source"] = None, None
    if "elastic" in by:
        el = by["elastic"]
        disp = WallDisplacement(el, mesh, wall)
        fig["displacement_source"] = disp.source
        if disp.source:
            u_peak = disp.at(tp, el.dt)
            umax, tmax, kmax = disp.maximum()
            fig["displacement_output_times"] = len(disp.items)
            if kmax is not None:
                fig.update(max_wall_displacement_field_m=umax, max_wall_displacement_field_time_s=tmax,
                           max_wall_displacement_field_node=int(mesh.gid[kmax]), max_wall_displacement_xyz_m=mesh.x[kmax].tolist())
                sec = bd.section(mesh.x[kmax], diameter, disp.at(tmax, el.dt))
                if sec:
                    fig["max_displacement_section"] = {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in sec.items()}
        if u_peak is not None:
            fig["peak_max_wall_displacement_m"] = float(np.max(np.linalg.norm(u_peak, axis=1)))
    for name, lab in (("A", "rigid"), ("B", "elastic")):
        if lab in by:
            sec = bd.section(np.array(fig[f"{lab}_peak_max_wss_xyz_m"]), diameter, u_peak)
            fig[f"section_{name}"] = None if sec is None else {k: (v.tolist() if hasattr(v, "tolist") else v) for k, v in sec.items()}
    # the time average over the window, from the field outputs all runs have in it
    ws, we = fig["window_s"]
    dt = runs[0].dt
    ts = [t for t in runs[0].field_times() if ws + 1e-3 * dt < t <= we + 1e-3 * dt
          and all(len(r.field_times()) and np.min(np.abs(r.field_times() - t)) <= 1e-3 * dt for r in runs)]
    fields = {f"wss_{lab}": v for lab, v in w.items()}
    if len(w) == 2:
        fields["wss_difference"] = w["elastic"] - w["rigid"]
        d = fields["wss_difference"][inner]
        fig["wss_difference_min_pa"], fig["wss_difference_max_pa"] = float(d.min()), float(d.max())
    fig["tawss_outputs"] = len(ts)
    if ts:
        fig["tawss_window_s"] = [ws, ts[-1]]
        # the wall area each node stands for, for the OSI's area figures: a third of each wall triangle's, a
        # quarter of each quadrilateral's (bd.tri splits it along one diagonal, which would give its corners
        # 1/3, 1/6, 1/3, 1/6)
        node_area = np.zeros(len(mesh.x))
        wf = bd.wall_faces
        face_area = bd.tri_area.reshape(2, -1).sum(axis=0) if wf.shape[1] == 4 else bd.tri_area
        for j in range(wf.shape[1]):
            np.add.at(node_area, wf[:, j], face_area / wf.shape[1])
        inner_area = float(node_area[inner].sum())
        fig["osi_threshold"] = OSI_THRESHOLD
        for r in runs:
            tawss, tvec, prev = np.zeros(len(mesh.x)), np.zeros((len(mesh.x), 3)), ws
            for t in ts:  # each output stands for the interval since the previous one (the fluid's own sum, every step)
                v = r.wss_vector(t)
                tawss += (t - prev) * np.linalg.norm(v, axis=1)
                tvec += (t - prev) * v
                prev = t
            # OSI = (1 - |int tau dt| / int |tau| dt) / 2: 0 where the shear keeps its direction, 1/2 where it
            # averages out (fluid/README.md, the fluid's own from every step)
            mean = np.linalg.norm(tvec, axis=1)
            osi = np.where(tawss > 0, 0.5 * (1 - mean / np.where(tawss > 0, tawss, 1)), 0.0)
            fields[f"tawss_{r.label}"] = tawss / (prev - ws)
            fields[f"osi_{r.label}"] = np.clip(osi, 0.0, 0.5)  # round-off can take 1 - |mean| / mean|.| below 0
            fig[f"{r.label}_max_tawss_pa"] = float(np.max(np.where(inner, fields[f"tawss_{r.label}"], -1)))
            o = fields[f"osi_{r.label}"]
            k = int(np.argmax(np.where(inner, o, -1)))
            fig[f"{r.label}_max_osi"] = float(o[k])
            fig[f"{r.label}_max_osi_xyz_m"] = mesh.x[k].tolist()
            fig[f"{r.label}_mean_osi"] = float((o * node_area)[inner].sum() / inner_area) if inner_area > 0 else None
            fig[f"{r.label}_osi_area_fraction"] = float(node_area[inner & (o > OSI_THRESHOLD)].sum() / inner_area) if inner_area > 0 else None
        if len(w) == 2:
            fields["tawss_difference"] = fields["tawss_elastic"] - fields["tawss_rigid"]
            fields["osi_difference"] = fields["osi_elastic"] - fields["osi_rigid"]
    if u_peak is not None:
        fields["displacement"] = u_peak
    fig["wall_file"] = "wss-difference" if len(w) == 2 else "wall-wss"
    write_wall(a.out, fig["wall_file"], mesh, bd, fields, tp)
    fig["wall_fields"] = list(fields)


def figures(runs, a):
    fig = {"runs": {r.label: os.path.abspath(r.folder) for r in runs}}
    ws, we, desc = window(runs, a.period)
    tp, how = peak_systole(runs, ws, we, a.peak_time)
    fig.update(window_s=[ws, we], window=desc, peak_time_s=tp, peak_definition=how)
    for r in runs:
        k = r.step_at(tp)
        f = r.fluid
        fig[r.label] = per = {"status": r.get("status"), "steps": len(r.t), "end_time_s": float(r.t[-1]), "dt_s": r.dt,
                              "peak_step": int(f["step"][k]), "peak_inlet_flow_m3_s": float(f["inlet_flow"][k]),
                              "peak_max_wss_pa": float(f["max_wss_pa"][k]),
                              "max_wss_pa": float(np.nanmax(f["max_wss_pa"])),
                              "max_wss_time_s": float(r.t[int(np.nanargmax(f["max_wss_pa"]))])}
        if "max_wall_displacement_m" in f:
            j = int(np.nanargmax(f["max_wall_displacement_m"]))
            moved = f["max_wall_displacement_m"][j] > 0
            per.update(max_wall_displacement_m=float(f["max_wall_displacement_m"][j]), max_wall_displacement_time_s=float(r.t[j]) if moved else None,
                       peak_wall_displacement_m=float(f["max_wall_displacement_m"][k]))
        ps = [f[key] for key in r.pressure_keys()]
        drops = [f[key + "_drop"] for key in r.pressure_keys() if key + "_drop" in f]
        if drops:  # the drop along the vessel at peak systole, inlet to each outlet, both over the slab (fluid.csv)
            per["peak_pressure_drop_mmhg"] = [float(d[k] / MMHG) for d in drops]
        if ps:
            sel = (r.t > ws + 1e-3 * r.dt) & (r.t <= we + 1e-3 * r.dt)
            allp = np.concatenate(ps)
            win = np.concatenate([p[sel] for p in ps])
            per.update(pressure_min_mmhg=float(allp.min() / MMHG), pressure_max_mmhg=float(allp.max() / MMHG),
                       window_pressure_min_mmhg=float(win.min() / MMHG), window_pressure_max_mmhg=float(win.max() / MMHG))
        for key in ("coupling_iterations_mean", "coupling_iterations_max", "max_displacement_m", "wall_seconds",
                    "fluid_seconds_per_step", "wave_speed_m_s", "wave_speed_half_peak_m_s", "fluid_nodes",
                    "solid_support_stiffness_pa_m", "solid_interface_prestress"):
            if r.get(key) is not None:
                per[key] = r.get(key)
        for role in ("solid", "meshmotion", "coupler"):  # a continued run's CPU time is its own steps' (summary.json steps)
            n = r.get("steps") or len(r.t)
            if r.get(f"cpu_seconds_{role}") is not None and n:
                per[f"{role}_cpu_seconds_per_step"] = r.get(f"cpu_seconds_{role}") / n
    if len(runs) == 2:
        fig["wss_ratio_peak"] = fig["elastic"]["peak_max_wss_pa"] / fig["rigid"]["peak_max_wss_pa"]
    if len(runs) == 2 or all(r.mesh_path for r in runs):  # one run without fields: the figures from its CSV files only
        field_figures(runs, a, fig)
    else:
        fig["no_fields"] = f"no field output in {runs[0].folder} (fluid.xdmf)"
    return fig


def table(fig, runs):
    labels = [r.label for r in runs]
    n = len(runs[0].pressure_keys())
    every = ", both outlets" if n == 2 else f", all {n} outlets" if n > 2 else ""
    T = lambda k, spec=".4g", s=1.0: [fmt(fig[l].get(k) * s if fig[l].get(k) is not None else None, spec) for l in labels]  # noqa: E731
    rows = [("status", [str(fig[l]["status"]) for l in labels]),
            ("steps, dt (s), end time (s)", [f"{fig[l]['steps']}, {fmt(fig[l]['dt_s'])}, {fmt(fig[l]['end_time_s'])}" for l in labels]),
            ("inlet flow at peak systole (mL/s)", T("peak_inlet_flow_m3_s", ".4g", 1e6)),
            ("**max WSS at peak systole (Pa)**", T("peak_max_wss_pa")),
            ("max WSS over the run (Pa), at t (s)", [f"{fmt(fig[l]['max_wss_pa'])}, {fmt(fig[l]['max_wss_time_s'])}" for l in labels])]
    if all(f"{l}_peak_max_wss_xyz_m" in fig for l in labels):
        rows.append(("where (node id, x y z), peak systole", [f"{fig[l + '_peak_max_wss_node']}, {xyz(fig[l + '_peak_max_wss_xyz_m'])}" for l in labels]))
    if all(f"{l}_max_tawss_pa" in fig for l in labels):
        rows.append(("max time-averaged WSS over the window (Pa)", [fmt(fig[l + "_max_tawss_pa"]) for l in labels]))
        rows.append(("OSI over the window: max, at (x y z) / area-weighted mean",
                     [f"{fmt(fig[l + '_max_osi'], '.3f')}, {xyz(fig[l + '_max_osi_xyz_m'])} / {fmt(fig[l + '_mean_osi'], '.3g')}" for l in labels]))
        rows.append((f"wall area with OSI > {fig['osi_threshold']:g} (% of the wall)",
                     [fmt(100 * fig[l + "_osi_area_fraction"] if fig[l + "_osi_area_fraction"] is not None else None, ".3g") for l in labels]))
    rows += [("max wall displacement (m), at t (s)", [f"{fmt(fig[l].get('max_wall_displacement_m'))}, {fmt(fig[l].get('max_wall_displacement_time_s'))}" for l in labels]),
             ("wall displacement at peak systole (m)", T("peak_wall_displacement_m")),
             ("max solid displacement, whole wall (m)", T("max_displacement_m")),
             (f"outlet pressure over the run{every} (mmHg)", [f"{fmt(fig[l].get('pressure_min_mmhg'), '.1f')} .. {fmt(fig[l].get('pressure_max_mmhg'), '.1f')}" for l in labels]),
             (f"outlet pressure in the window{every} (mmHg)", [f"{fmt(fig[l].get('window_pressure_min_mmhg'), '.1f')} .. {fmt(fig[l].get('window_pressure_max_mmhg'), '.1f')}" for l in labels]),
             ("coupling iterations per step, mean / max", [f"{fmt(fig[l].get('coupling_iterations_mean'), '.2f')} / {fmt(fig[l].get('coupling_iterations_max'), '.0f')}" for l in labels]),
             (f"pressure drop, inlet to outlet{'s' if n > 1 else ''}, at peak systole (mmHg)",
              [" / ".join(fmt(d, ".3g") for d in fig[l]["peak_pressure_drop_mmhg"]) if fig[l].get("peak_pressure_drop_mmhg") else fmt(None) for l in labels]),
             ("wall time (s)", T("wall_seconds", ".1f")),
             ("fluid s per step (its solves, all block iterations)", T("fluid_seconds_per_step", ".2f")),
             ("solid / meshmotion / coupler CPU s per step", [" / ".join(fmt(fig[l].get(f"{c}_cpu_seconds_per_step"), ".2f") for c in ("solid", "meshmotion", "coupler")) for l in labels])]
    if any(fig[l].get("wave_speed_m_s") is not None for l in labels):
        rows.append(("wave speed, displacement peaks / half-peak arrivals (m/s)", [f"{fmt(fig[l].get('wave_speed_m_s'), '.3f')} / {fmt(fig[l].get('wave_speed_half_peak_m_s'), '.3f')}" for l in labels]))
    out = ["| figure | " + " | ".join(labels) + " |", "|---|" + "---:|" * len(labels)]
    out += [f"| {n} | " + " | ".join(v) + " |" for n, v in rows]
    return out


def comparison(fig):
    """The seed's figures beside this model's (those the runs given allow)."""
    out = ["## The seed's figures", "", "| figure | this model | seed (Torii et al. 2006) |", "|---|---:|---:|"]
    if "wss_ratio_peak" in fig:
        out.append(f"| max WSS at peak systole, elastic / rigid | {fig['wss_ratio_peak']:.3f} ({fig['elastic']['peak_max_wss_pa']:.4g} / "
                   f"{fig['rigid']['peak_max_wss_pa']:.4g} Pa) | {SEED['wss_ratio']:.3f} (13.9 / 18.6 Pa) |")
    D = fig.get("diameter_m")
    if fig.get("max_wall_displacement_xyz_m"):
        um = fig["elastic"].get("max_wall_displacement_m", fig["max_wall_displacement_field_m"])
        out.append(f"| max wall displacement / lumen diameter | {um / D:.3g} ({um * 1e3:.4g} mm / {D * 1e3:.3g} mm) | "
                   f"{SEED['displacement_over_diameter']:.3f} (0.815 mm / 4 mm) |")
        out.append(f"| where: node {fig['max_wall_displacement_field_node']} (field output at t = {fig['max_wall_displacement_field_time_s']:.4g} s, "
                   f"{fig['max_wall_displacement_field_m'] * 1e3:.4g} mm) | {xyz(fig['max_wall_displacement_xyz_m'])} | between the fixed ends |")
        s = fig.get("max_displacement_section")
        if s and "centroid_shift_m" in s:
            out.append(f"| there: section centroid shift / mean radius change | {s['centroid_shift_m'] * 1e3:.4g} mm / {s['radius_change_m'] * 1e3:+.4g} mm "
                       "| the axis moves more than the radius changes |")
    for name, lab in (("A", "rigid"), ("B", "elastic")):
        if f"section_{name}" not in fig:
            continue
        s = fig[f"section_{name}"]
        where = f"section {name}, through the {lab} wall's max-WSS node at peak systole"
        if s is None:
            out.append(f"| {where}: area | - (the plane's cut with the wall is not one closed loop) | |")
        elif "area_change" in s:
            seed = f"{100 * SEED['area_change_A']:+.0f}% at section A" if name == "A" else "(section B: WSS higher with the elastic wall)"
            out.append(f"| {where}: area elastic / rigid - 1 | {100 * s['area_change']:+.2f}% ({s['area_m2'] * 1e6:.4g} -> "
                       f"{s['area_deformed_m2'] * 1e6:.4g} mm^2) | {seed} |")
            out.append(f"| {where}: centroid shift / mean radius change | {s['centroid_shift_m'] * 1e3:.4g} mm / "
                       f"{s['radius_change_m'] * 1e3:+.4g} mm | {'section A moves away from the high-velocity region' if name == 'A' else ''} |")
        else:
            out.append(f"| {where}: area (rigid wall) | {s['area_m2'] * 1e6:.4g} mm^2 (no elastic wall displacement at peak systole) | |")
    if "wss_difference_min_pa" in fig:
        out.append(f"| WSS difference elastic - rigid at peak systole, min .. max (Pa) | {fig['wss_difference_min_pa']:.4g} .. "
                   f"{fig['wss_difference_max_pa']:.4g} | |")
    if len(out) <= 4:
        return []
    why = wall_model(fig.get("elastic", {}))
    return out + (["", why] if why else [])


def wall_model(el):
    """What holds this elastic wall that did not hold the seed's (free but for its fixed ends, loaded by the
    whole pressure), from the solid's summary figures; '' when nothing does (or the run does not say)."""
    k, pre = el.get("solid_support_stiffness_pa_m") or 0, el.get("solid_interface_prestress") or 0
    held = []
    if k > 0:
        held.append(f"held by an elastic support (surrounding tissue, {f'{k:g}'.replace('e+0', 'e').replace('e+', 'e')} Pa/m on its supported surface)")
    if pre:
        held.append("in equilibrium with the first step's interface load (a prestress: it moves with the change of the "
                    "load since then, about the pulse pressure, not with the whole pressure)")
    if not held:
        return ""
    seed = ("the seed's wall was held at its ends only and took the whole pressure as its load" if k > 0 else
            "the seed's wall, held at its ends only as this one is, took the whole pressure as its load")
    return ("**This wall is not the seed's.** The elastic wall of these runs is " + " and ".join(held) + "; " + seed +
            ". Expect a smaller displacement and a smaller elastic-against-rigid change of the WSS than the seed's "
            "(cases/ica/README.md, \"Against the seed\" and \"The seed's wall\").")


def plots(runs, fig, out):
    import matplotlib.pyplot as plt
    made = []
    tp = fig["peak_time_s"]

    def figure(name, title, ylabel, series):
        series = [s for s in series if len(s[1])]
        if not series:
            return
        f, ax = plt.subplots(figsize=(7, 4))
        for label, x, y in series:
            ax.plot(x, y, label=label, marker="." if len(x) < 40 else None)
        ax.axvline(tp, color="grey", linestyle="--", linewidth=0.8, label=f"peak systole t = {tp:.4g} s")
        if fig["window_s"][0] > min(float(x[0]) for _, x, _ in series) + 1e-12:  # a cycle of a longer run: shade it
            ax.axvspan(*fig["window_s"], color="grey", alpha=0.08, label="last full cycle (peak, time average)")
        ax.set_xlabel("time (s)")
        ax.set_ylabel(ylabel)
        ax.set_title(title)
        ax.grid(True, alpha=0.3)
        ax.legend(fontsize=8)
        f.tight_layout()
        f.savefig(os.path.join(out, name), dpi=120)
        plt.close(f)
        made.append(name)

    figure("inlet_flow.png", "inlet flow", "Q (mL/s)", [(r.label, r.t, 1e6 * r.fluid["inlet_flow"]) for r in runs])
    figure("outlet_pressure.png", "outlet pressure (and the inlet's mean)", "p (mmHg)",
           [(f"{r.label} {k}", r.t, r.fluid[k] / MMHG) for r in runs for k in r.pressure_keys() + ["inlet_pressure"] if k in r.fluid])
    figure("max_wss.png", "maximum WSS on the wall (without the rims)", "WSS (Pa)", [(r.label, r.t, r.fluid["max_wss_pa"]) for r in runs])
    figure("max_displacement.png", "maximum wall displacement", "|u| (mm)",
           [(r.label, r.t, 1e3 * r.fluid["max_wall_displacement_m"]) for r in runs
            if "max_wall_displacement_m" in r.fluid and np.nanmax(r.fluid["max_wall_displacement_m"]) > 0])
    figure("coupling_iterations.png", "coupling (block) iterations per step", "iterations",
           [(r.label, r.coupling["time"], r.coupling["iterations"]) for r in runs if r.coupling])
    figure("wall_probes.png", "mean radial wall displacement at the probes", "u_r (mm)",
           [(f"{r.label} {k}", r.t, 1e3 * r.fluid[k]) for r in runs for k in r.fluid if k.startswith("probe_") and np.nanmax(np.abs(r.fluid[k])) > 0])
    return made


def report(a):
    need_modules()
    runs = [Run(d, l) for d, l in ((a.rigid, "rigid"), (a.elastic, "elastic")) if d]
    if not runs:
        raise ReportError("give --rigid DIR and/or --elastic DIR")
    os.makedirs(a.out, exist_ok=True)
    for name in OUTPUTS:  # what an earlier report left here would pass for this one's
        if os.path.exists(os.path.join(a.out, name)):
            os.remove(os.path.join(a.out, name))
    fig = figures(runs, a)
    lines = ["# FSI report", "", "Runs: " + ", ".join(f"{r.label} = `{r.folder}`" for r in runs), "",
             f"**Peak systole: t = {fig['peak_time_s']:.6g} s** ({fig['peak_definition']}; window: {fig['window']}).", ""]
    if "diameter_m" in fig:
        src = ""
        if "elastic" in fig:
            src = f"; wall displacement from the {fig['displacement_source']}" if fig["displacement_source"] else \
                "; no wall displacement fields in the elastic run (mesh motion or solid output)"
        lines += [f"Lumen diameter {fig['diameter_m'] * 1e3:.4g} mm ({fig['diameter_source']}); {fig['wall_nodes']} wall nodes{src}.", ""]
    lines += table(fig, runs) + [""]
    lines += comparison(fig) + [""]
    if "wall_file" in fig:
        ta = (f"time-averaged over {fig['tawss_outputs']} field outputs in t in ({fig['tawss_window_s'][0]:.4g}, {fig['tawss_window_s'][1]:.4g}] s"
              if fig["tawss_outputs"] else "no time average (no field outputs of all runs in the window)")
        notes = ["`wss_*`: |WSS| in Pa at peak systole", f"`tawss_*`: {ta}", "`osi_*`: the oscillatory shear index over the same outputs"]
        if "wss_difference" in fig["wall_fields"]:
            notes.append("`*_difference`: elastic minus rigid")
        if "displacement" in fig["wall_fields"]:
            notes.append("`displacement`: the elastic wall's at peak systole (Warp By Vector shows the deformed wall)")
        lines += [f"WSS fields for ParaView: `{fig['wall_file']}.xdmf`, the lumen wall with the nodal fields "
                  + ", ".join(f"`{n}`" for n in fig["wall_fields"]) + " (" + "; ".join(notes) + ").", ""]
    elif "no_fields" in fig:
        lines += [f"No field figures: {fig['no_fields']}.", ""]
    made = plots(runs, fig, a.out)
    lines += [f"![{m}]({m})" for m in made]
    fig["plots"] = made
    with open(os.path.join(a.out, "report.json"), "w") as f:
        json.dump(fig, f, indent=1, default=lambda o: o.tolist() if hasattr(o, "tolist") else str(o))
    with open(os.path.join(a.out, "report.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print(f"report: {os.path.join(a.out, 'report.md')} (peak systole t = {fig['peak_time_s']:.6g} s)")


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--rigid", help="output folder of the rigid-wall run")
    ap.add_argument("--elastic", help="output folder of the elastic-wall run")
    ap.add_argument("--out", required=True, help="report folder (made if missing)")
    ap.add_argument("--period", type=float, help="cardiac cycle (s): peak systole and the time average in the last full cycle")
    ap.add_argument("--peak-time", type=float, help="compare at the step nearest this time instead of the largest inflow")
    ap.add_argument("--diameter", type=float, help="lumen diameter (m) for the displacement ratio and the section axis "
                    "(default: the mean equivalent diameter of the inlet and outlets)")
    a = ap.parse_args()
    try:
        report(a)
    except ReportError as e:
        sys.exit(f"error: fsireport: {e}")
    except (OSError, KeyError, ValueError) as e:  # a file of a run cut short or of another version: one line, no traceback
        what = f"a column or key {e} is missing" if isinstance(e, KeyError) else str(e)
        sys.exit(f"error: fsireport: cannot read the runs ({type(e).__name__}: {what}); are they finished runs of this version?")


if __name__ == "__main__":
    main()
