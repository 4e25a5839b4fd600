"""The report of an elastic against a rigid run (issue 6, tools/report/fsireport.py).

  pulse_tube  the coarse pulse tube (cases/pulse-tube/pulse-tube-coarse.yaml on a coarser hexahedral
              pair made with gmsh here: 16 around, 2 + 2 radial, 5 mm layers) for 3 steps as an
              elastic scene and the same case as a rigid scene (-scene rigid, the fluid on 2 ranks, so
              its files hold the nodes in another order), fields every step; the
              report of the two, and its figures against the runs' raw files: peak systole is the step
              of largest inlet flow, the max WSS at it is fluid.csv's for each wall (and the maximum of
              the fluid's WSS field without the rims), the difference fields at nodes are the
              differences of the two runs' values there (the time average and the OSI: the fluid's own), the
              max wall displacement and its node are the mesh motion's, the area change of section A
              is the polygon of the displaced wall ring through that node, the same from the solid's
              output; valid PNG files; one error line each for a mesh, a peak time or field output
              that does not match, and a missing run
  window      synthetic fluid.csv files (no solver): peak systole in the last full cycle (--period),
              in the whole run without one or when the run is shorter, --peak-time, and the errors for
              runs with different inflow peaks or time steps
  bend        synthetic runs on a bent tube (150 degrees of a 5 mm bend radius, 2 mm tube radius; no
              solver), the elastic one's mesh rows in another order (another partition): the sections
              through the max-WSS nodes in the bend are normal to the centreline, their area change is
              the prescribed dilation's and their centroid shift the prescribed translation; the max
              displacement is found at its node; the difference fields match node by node; the OSI is
              1/3 where the shear reverses between the two outputs (weights 0.5 and 1) and 0.127 where it
              turns by 90 degrees, and the share of the wall above 0.1 is that of the turned layers
"""
import csv
import json
import math
import os
import re
import shutil
import struct
import subprocess
import sys
import tempfile

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import fsitest  # noqa: E402
from fsitest import SOURCE, case, check, fail, fsirun, pulse_tube_pair  # noqa: E402

SCRIPT = os.path.join(SOURCE, "tools", "report", "fsireport.py")
COARSE = case("pulse-tube", "pulse-tube-coarse.yaml")
R, L = 0.005, 0.05
STEPS = 3


def work():
    """This test's own folder in the build tree (the two tests may run at the same time)."""
    return os.path.join(os.environ.get("FSI_WORK") or os.path.join(fsitest.SYSTEM_TMP, "fsi-test-report"), sys.argv[1])


def fresh(name):
    """An empty folder of this name in the test's work folder (what an earlier run left is removed)."""
    d = os.path.join(work(), name)
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def report(*args):
    reports = os.path.join(work(), "reports")
    os.makedirs(reports, exist_ok=True)
    out = tempfile.mkdtemp(prefix="report-", dir=reports)
    p = subprocess.run([sys.executable, SCRIPT, *args, "--out", out], capture_output=True, text=True, timeout=120)
    print(f"$ fsireport.py {' '.join(args)} -> exit {p.returncode}", flush=True)
    fig = None
    if p.returncode == 0 and os.path.exists(os.path.join(out, "report.json")):
        fig = json.load(open(os.path.join(out, "report.json")))
    return p, out, fig


def refused(p, what, msg):
    lines = [l for l in p.stderr.splitlines() if l.strip()]
    check(p.returncode != 0 and len(lines) == 1 and lines[0].startswith("error: fsireport:") and what in lines[0],
          f"{msg}: {lines[-1] if lines else '(nothing on stderr)'}")


def valid_png(path):
    """PNG signature, an IHDR chunk with a non-zero size first, an IEND chunk last."""
    data = open(path, "rb").read()
    if len(data) < 57 or data[:8] != b"\x89PNG\r\n\x1a\n" or data[12:16] != b"IHDR" or data[-8:-4] != b"IEND":
        return None
    w, h = struct.unpack(">II", data[16:24])
    return (w, h, len(data)) if w > 0 and h > 0 else None


def meshes():
    return pulse_tube_pair(os.path.join(work(), "meshes"), "r", 5e-3)


def rows_by_gid(mesh_h5):
    gid = h5py.File(mesh_h5, "r")["vertex_gid"][:].ravel()
    return {int(g): k for k, g in enumerate(gid)}


def csv_cols(path):
    with open(path) as f:
        rows = list(csv.DictReader(f))
    return {k: np.array([float(r[k]) for r in rows]) for k in rows[0]}


def pulse_tube():
    # fields every step for the checks below; coupling rtol 1e-3 (the test checks the report, not the
    # physics: the coupled steps then take 3-11 block iterations); probes on the 5 mm layers
    opts = meshes() + ["-time_steps", str(STEPS), "-fluid_output_interval", "1", "-meshmotion_output_interval", "1",
                       "-solid_output_every", "1", "-cpl_rtol", "1e-3", "-fluid_wall_probes", "0.005,0.015"]
    fresh("reports")
    el = fsirun(COARSE, *opts, timeout=240, outdir=fresh("elastic"))
    check(el.rc == 0 and el.summary and el.summary["status"] == "ok", "the elastic pulse tube runs (3 coupled steps)")
    # the rigid run on 2 ranks: its field files hold the nodes in another order (rank by rank), which the
    # report must match by node id
    ri = fsirun(COARSE, "-scene", "rigid", "-launch_fluid_ranks", "2", *opts, timeout=120, outdir=fresh("rigid"))
    check(ri.rc == 0 and ri.summary and ri.summary["status"] == "ok", "the same case as a rigid scene runs (fsi-fluid alone, 2 ranks)")
    ge = h5py.File(os.path.join(el.outdir, "fluid-mesh.h5"), "r")["vertex_gid"][:].ravel()
    gr = h5py.File(os.path.join(ri.outdir, "fluid-mesh.h5"), "r")["vertex_gid"][:].ravel()
    check(sorted(ge) == sorted(gr) and not np.array_equal(ge, gr), "the two runs' field files hold the same nodes in different orders")
    p, out, fig = report("--rigid", ri.outdir, "--elastic", el.outdir)
    check(p.returncode == 0 and fig is not None, f"the report is written ({p.stderr.strip()[-300:]})")
    md = open(os.path.join(out, "report.md")).read()

    fr, fe = csv_cols(os.path.join(ri.outdir, "fluid.csv")), csv_cols(os.path.join(el.outdir, "fluid.csv"))
    k = int(np.argmax(fe["inlet_flow"]))
    check(int(np.argmax(fr["inlet_flow"])) == k and fig["peak_time_s"] == fe["time"][k],
          f"peak systole is the step of largest inlet flow in both runs: t = {fig['peak_time_s']:g} s, stated in report.md")
    check(f"Peak systole: t = {fig['peak_time_s']:.6g} s" in md, "report.md states the peak-systole time and how it was chosen")
    check("not the seed's" not in md and el.summary.get("solid_support_stiffness_pa_m") == 0 and el.summary.get("solid_interface_prestress") == 0,
          "the pulse tube's wall is held at its ends only, as the seed's: summary.json says so, and report.md adds no note on the wall model")
    step = int(fe["step"][k]) + 1  # the field files are numbered by the step that ends at t
    for lab, f in (("rigid", fr), ("elastic", fe)):
        v, vmax = fig[lab]["peak_max_wss_pa"], fig[lab]["max_wss_pa"]
        check(v == f["max_wss_pa"][k] and vmax == f["max_wss_pa"].max(),
              f"{lab}: max WSS at peak systole {v:.6g} Pa is fluid.csv's max_wss_pa at that step; over the run {vmax:.6g} Pa, its column's maximum")
        # fluid.csv holds 10 digits (%.10g); the field is the same WSS in double precision
        fv = fig[f"{lab}_peak_max_wss_field_pa"]
        check(abs(fv - v) <= 1e-9 * v, f"{lab}: the maximum of the WSS field without the inlet/outlet rims, {fv:.10g} Pa, is the same")
        check(f"| {v:.4g}" in md or f"{v:.4g} |" in md, f"{lab}: report.md shows it ({v:.4g})")
    ratio = fe["max_wss_pa"][k] / fr["max_wss_pa"][k]
    check(abs(fig["wss_ratio_peak"] - ratio) < 1e-12 and f"{ratio:.3f}" in md, f"the ratio elastic / rigid {ratio:.3f} is in the report")

    # the difference fields at nodes: the difference of the two runs' values there
    h = h5py.File(os.path.join(out, "wss-difference.h5"), "r")
    gids = h["vertex_gid"][:].ravel()
    rr, re_ = rows_by_gid(os.path.join(ri.outdir, "fluid-mesh.h5")), rows_by_gid(os.path.join(el.outdir, "fluid-mesh.h5"))
    wr = np.linalg.norm(h5py.File(os.path.join(ri.outdir, f"fluid-{step:06d}.h5"), "r")["wss"][:], axis=1)
    we = np.linalg.norm(h5py.File(os.path.join(el.outdir, f"fluid-{step:06d}.h5"), "r")["wss"][:], axis=1)
    tr = h5py.File(os.path.join(ri.outdir, f"fluid-{1000000 + STEPS:07d}.h5"), "r")["tawss"][:].ravel()
    te = h5py.File(os.path.join(el.outdir, f"fluid-{1000000 + STEPS:07d}.h5"), "r")["tawss"][:].ravel()
    orr = h5py.File(os.path.join(ri.outdir, f"fluid-{1000000 + STEPS:07d}.h5"), "r")["osi"][:].ravel()
    ore = h5py.File(os.path.join(el.outdir, f"fluid-{1000000 + STEPS:07d}.h5"), "r")["osi"][:].ravel()
    d, dt, do = h["wss_difference"][:].ravel(), h["tawss_difference"][:].ravel(), h["osi_difference"][:].ravel()
    oe = h["osi_elastic"][:].ravel()
    check(len(gids) == 176 and h["connectivity"].shape == (160, 4),
          f"the difference field lives on the lumen wall: {len(gids)} nodes (16 around x 11 layers), {h['connectivity'].shape[0]} quadrilaterals")
    for i in sorted({int(np.argmax(d)), int(np.argmin(d)), len(d) // 3}):
        g = int(gids[i])
        want = we[re_[g]] - wr[rr[g]]
        check(abs(d[i] - want) <= 1e-12 * max(1.0, abs(we[re_[g]])),
              f"node {g}: wss_difference {d[i]:.10g} Pa = |WSS| elastic - rigid at peak systole {want:.10g} Pa")
        # the fluid's TAWSS sums |WSS| dt over every step from t = 0, the report over the field outputs of
        # its window, here every step of the run: the same sum, in another order
        want = te[re_[g]] - tr[rr[g]]
        check(abs(dt[i] - want) <= 1e-10 * max(1.0, abs(te[re_[g]])),
              f"node {g}: tawss_difference {dt[i]:.10g} Pa = the fluid's TAWSS elastic - rigid {want:.10g} Pa")
    # the OSI: the report's from the WSS vectors of the outputs, the fluid's own summed at every step
    # (fluid/fluidrun.c); the same sums, so the same to round-off (1e-9 of the OSI's range 1/2)
    ko = int(np.argmax(np.abs(do)))
    for i in sorted({int(np.argmax(oe)), ko, len(oe) // 3}):
        g = int(gids[i])
        check(abs(oe[i] - ore[re_[g]]) <= 5e-10 and abs(do[i] - (ore[re_[g]] - orr[rr[g]])) <= 1e-9,
              f"node {g}: osi_elastic {oe[i]:.10g} = the fluid's OSI {ore[re_[g]]:.10g}; osi_difference {do[i]:.6g} = the fluid's elastic - rigid")
    check(float(oe.max()) > 0.1, f"the pulse's passage reverses the wall shear somewhere: max OSI {float(oe.max()):.3f} (so the comparison above bites)")
    check("| OSI over the window: max" in md and f"{fig['elastic_max_osi']:.3f}" in md, f"report.md shows the OSI (elastic max {fig['elastic_max_osi']:.3f})")

    # the maximum wall displacement and where: the mesh motion's field on the fluid's wall nodes
    um = fig["elastic"]["max_wall_displacement_m"]
    check(um == fe["max_wall_displacement_m"].max(), f"max wall displacement {um:.6g} m is fluid.csv's column maximum")
    tmax, g = fig["max_wall_displacement_field_time_s"], fig["max_wall_displacement_field_node"]
    mstep = int(round(tmax / 1e-4))
    mm = os.path.join(el.outdir, "meshmotion")
    u = h5py.File(os.path.join(mm, f"meshmotion-{mstep:06d}.h5"), "r")["mesh_displacement"][:]
    rm = rows_by_gid(os.path.join(mm, "meshmotion-mesh.h5"))
    xm = h5py.File(os.path.join(mm, "meshmotion-mesh.h5"), "r")["coordinates"][:]
    un = np.linalg.norm(u[rm[g]])
    x = xm[rm[g]]
    check(abs(un - um) <= 1e-9 * um and abs(fig["max_wall_displacement_field_m"] - un) <= 1e-15,
          f"it is |u| of node {g} in meshmotion-{mstep:06d}.h5 ({un:.10g} m)")
    check(abs(math.hypot(x[0], x[1]) - R) < 1e-9 and 0 < x[2] < L and np.allclose(fig["max_wall_displacement_xyz_m"], x, atol=1e-15),
          f"where: on the lumen wall between the clamped ends, at {fig['max_wall_displacement_xyz_m']}")

    # section A: through the rigid wall's max-WSS node; by hand, the ring of wall nodes in its plane
    s = fig["section_A"]
    z0 = s["point"][2]
    check(abs(abs(s["axis"][2]) - 1) < 1e-12, f"section A is normal to the tube's axis ({s['axis']}), at z = {z0 * 1e3:g} mm")
    r = np.hypot(xm[:, 0], xm[:, 1])
    ring = np.flatnonzero((np.abs(r - R) < 1e-9) & (np.abs(xm[:, 2] - z0) < 1e-9))
    ring = ring[np.argsort(np.arctan2(xm[ring, 1], xm[ring, 0]))]
    up = h5py.File(os.path.join(mm, f"meshmotion-{step:06d}.h5"), "r")["mesh_displacement"][:]

    def shoelace(p):
        return 0.5 * abs(np.sum(p[:, 0] * np.roll(p[:, 1], -1) - np.roll(p[:, 0], -1) * p[:, 1]))
    a0, a1 = shoelace(xm[ring]), shoelace(xm[ring] + up[ring])
    n = len(ring)
    check(n == 16 and abs(a0 - 0.5 * n * R * R * math.sin(2 * math.pi / n)) < 1e-12 * a0 and abs(s["area_m2"] - a0) < 1e-12 * a0,
          f"its area {s['area_m2'] * 1e6:.6g} mm^2 is the 16-gon's, 8 R^2 sin(pi/8) ({a0 * 1e6:.6g} mm^2)")
    check(abs(s["area_change"] - (a1 / a0 - 1)) < 1e-10,
          f"area change elastic / rigid - 1 at section A {s['area_change']:+.6e} = the displaced ring's polygon {a1 / a0 - 1:+.6e}")
    check(f"{100 * s['area_change']:+.2f}%" in md, "report.md shows it")

    for name in ("inlet_flow", "outlet_pressure", "max_wss", "max_displacement", "coupling_iterations", "wall_probes"):
        path = os.path.join(out, name + ".png")
        v = valid_png(path) if os.path.exists(path) else None
        check(v is not None and f"![{name}.png]({name}.png)" in md, f"{name}.png is a PNG file ({v}) and report.md shows it")
    xd = open(os.path.join(out, "wss-difference.xdmf")).read()
    check(all(f'Name="{f}"' in xd for f in ("wss_difference", "tawss_difference", "displacement")) and 'TopologyType="Quadrilateral"' in xd,
          "wss-difference.xdmf indexes the wall surface and its fields for ParaView")

    # the same from the solid's output (no mesh-motion fields): the solid's own interface displacement,
    # which differs from the coupler's accelerated one the mesh motion got by at most about the last
    # step's displacement residual (coupling rtol 1e-3)
    so = os.path.join(fresh("elastic-solid-only"), "run")
    shutil.copytree(el.outdir, so, ignore=shutil.ignore_patterns("meshmotion"))
    p, _, f2 = report("--rigid", ri.outdir, "--elastic", so)
    check(p.returncode == 0 and "solid" in f2["displacement_source"], f"without mesh-motion fields: {f2 and f2['displacement_source']}")
    dm = abs(f2["max_wall_displacement_field_m"] / fig["max_wall_displacement_field_m"] - 1)
    da = abs(f2["section_A"]["area_change"] - s["area_change"]) / abs(s["area_change"])
    g2 = f2["max_wall_displacement_field_node"]
    u2 = np.linalg.norm(u[rm[g2]])  # the ring's 16 nodes move alike: the node may be another of them
    check(dm < 1e-3 and da < 1e-3 and abs(u2 / un - 1) < 1e-3,
          f"the same max displacement (relative difference {dm:.1e}; node {g2}, where the mesh motion has {u2:.6e} m) and area "
          f"change at section A ({da:.1e}) within the coupling rtol 1e-3")

    # errors
    bad = os.path.join(fresh("rigid-changed"), "run")
    shutil.copytree(ri.outdir, bad)
    with h5py.File(os.path.join(bad, "fluid-mesh.h5"), "r+") as m:
        m["coordinates"][5, 0] += 1e-4
    p, _, _ = report("--rigid", bad, "--elastic", el.outdir)
    refused(p, "not on the same fluid mesh", "runs on different meshes are refused")
    shutil.rmtree(bad)
    shutil.copytree(ri.outdir, bad)
    xdmf = os.path.join(bad, "fluid.xdmf")
    text = open(xdmf).read()
    open(xdmf, "w").write(re.sub(rf'   <Grid Name="step {step}" GridType="Uniform">.*?\n   </Grid>\n', "", text, flags=re.S))
    p, _, _ = report("--rigid", bad, "--elastic", el.outdir)
    refused(p, f"no field output at t = {fig['peak_time_s']:.6g} s", "a run without fields at peak systole is refused")
    shutil.rmtree(bad)
    shutil.copytree(ri.outdir, bad)
    rows = open(os.path.join(bad, "fluid.csv")).read().splitlines()
    head = rows[0].split(",")
    first = rows[1].split(",")
    first[head.index("inlet_flow")] = "1"
    rows[1] = ",".join(first)
    open(os.path.join(bad, "fluid.csv"), "w").write("\n".join(rows) + "\n")
    p, _, _ = report("--rigid", bad, "--elastic", el.outdir)
    refused(p, "no common peak-systole time", "runs whose inflow peaks at different steps are refused")
    p, _, _ = report("--rigid", os.path.join(work(), "no-such-run"), "--elastic", el.outdir)
    refused(p, "no folder", "a missing run folder is one error line")


def fake_run(folder, times, flow, status="ok"):
    os.makedirs(folder, exist_ok=True)
    json.dump({"status": status, "steps": len(times)}, open(os.path.join(folder, "summary.json"), "w"))
    with open(os.path.join(folder, "fluid.csv"), "w") as f:
        f.write("step,time,inlet_flow,inlet_pressure,outlet_flow,outlet_pressure,outlet_pressure_drop,max_wss_pa,max_wall_displacement_m\n")
        for i, (t, q) in enumerate(zip(times, flow)):  # the drop along the vessel: 100 q Pa
            f.write(f"{i},{t:.10g},{q:.10g},{13332 + 1100 * q:.10g},{q:.10g},{13332 + 1000 * q:.10g},{100 * q:.10g},{2 * q:.10g},0\n")


def window():
    fresh("reports")
    d = fresh("window")
    t = [0.1 * (i + 1) for i in range(25)]  # to t = 2.5 s: cycles (0,1], (1,2] and part of the third
    q = [10.0 if abs(x - 0.3) < 1e-9 else 5.0 if abs(x - 1.6) < 1e-9 else 20.0 if abs(x - 2.2) < 1e-9 else 1.0 for x in t]
    a = os.path.join(d, "a")
    fake_run(a, t, q)
    # through the command line once (the figures, the pressure range of the window), then the script's
    # functions in this process (one import of matplotlib instead of one per case)
    p, _, fig = report("--elastic", a, "--period", "1")
    check(p.returncode == 0 and fig["peak_time_s"] == 1.6 and fig["elastic"]["peak_max_wss_pa"] == 10.0,
          f"peak systole {fig and fig['peak_time_s']} s: the largest inflow of the last full cycle, (1, 2] s; max WSS there 10 Pa")
    check(abs(fig["elastic"]["window_pressure_max_mmhg"] - (13332 + 5000) / 133.322387415) < 1e-9,
          "the outlet pressure range of the window is that of the last full cycle")
    drop = fig["elastic"]["peak_pressure_drop_mmhg"]
    check(len(drop) == 1 and abs(drop[0] - 500 / 133.322387415) < 1e-9, f"the pressure drop at peak systole, inlet to outlet: 500 Pa ({drop} mmHg)")
    sys.path.insert(0, os.path.dirname(SCRIPT))
    import fsireport
    fsireport.need_modules()

    def peak(folders, period=None, peak_time=None):
        runs = [fsireport.Run(f, lab) for f, lab in zip(folders, ("rigid", "elastic"))]
        ws, we, _ = fsireport.window(runs, period)
        return fsireport.peak_systole(runs, ws, we, peak_time)[0]
    for period, pt, want, what in ((1.26, None, 2.2, "period 1.26 s: the run to 2.5 s ends within half a step of 2 periods, the last full cycle is (1.26, 2.52] s"),
                                   (1.28, None, 0.3, "period 1.28 s: the last full cycle is (0, 1.28] s"),
                                   (None, None, 2.2, "without --period: of the whole run"),
                                   (3.0, None, 2.2, "a run shorter than the period: of the whole run"),
                                   (1.0, 0.31, 0.3, "--peak-time 0.31: the step nearest to it")):
        got = peak([a], period, pt)
        check(abs(got - want) < 1e-12, f"peak systole {got:g} s: {what}")
    # runs after a start-up (cases/ica/study): from t = 0.95 s; the last full cycle (0.951, 1.902] s when
    # they reach 1.9 s (within half a step), none when they stop at 1.5 s
    late = os.path.join(d, "late")
    tl = [0.95 + 0.01 * (i + 1) for i in range(95)]
    fake_run(late, tl, [3.0 if abs(x - 1.2) < 1e-9 else 2.0 if abs(x - 0.96) < 1e-9 else 1.0 for x in tl])
    got = peak([late], 0.951)
    check(abs(got - 1.2) < 1e-12, f"a run from 0.95 s to 1.90 s: cycle 2, peak systole {got:g} s")
    ws, we, desc = fsireport.window([fsireport.Run(late, "rigid")], 0.951)
    check(abs(ws - 0.951) < 1e-12 and abs(we - 1.902) < 1e-12 and "cycle 2" in desc,
          f"and its window is cycle 2, (0.951, 1.902] s, not the whole run from 0.95 s: {desc}")
    short = os.path.join(d, "short")
    fake_run(short, tl[:55], [3.0 if abs(x - 1.2) < 1e-9 else 2.0 if abs(x - 0.96) < 1e-9 else 1.0 for x in tl[:55]])
    runs = [fsireport.Run(short, "rigid")]
    ws, we, desc = fsireport.window(runs, 0.951)
    check(abs(ws - 0.95) < 1e-12 and abs(we - 1.5) < 1e-12 and "no full" in desc, f"a run from 0.95 s to 1.5 s: {desc}")
    b = os.path.join(d, "b")
    fake_run(b, t, [5.5 if abs(x - 1.5) < 1e-9 else v for x, v in zip(t, q)])
    p, _, _ = report("--rigid", a, "--elastic", b, "--period", "1")
    refused(p, "no common peak-systole time", "two runs whose inflow peaks at 1.6 s and 1.5 s, 10% apart")
    b2 = os.path.join(d, "b2")
    fake_run(b2, t, [5.02 if abs(x - 1.5) < 1e-9 else v for x, v in zip(t, q)])
    got = peak([a, b2], 1.0)
    check(got == 1.6, f"peaks at 1.6 s and 1.5 s 0.4% apart (a flat top): one peak, at the rigid run's {got:g} s")
    c = os.path.join(d, "c")
    fake_run(c, [0.05 * (i + 1) for i in range(50)], [1.0] * 50)
    try:
        peak([a, c])
        fail("two runs with different time steps are accepted")
    except fsireport.ReportError as err:
        check("do not have the same time steps" in str(err), f"two runs with different time steps: {err}")
    # a rigid run and an elastic one over different times (a start-up and the cycle after it): said so, with both ranges
    f1, f2 = os.path.join(d, "f1"), os.path.join(d, "f2")
    fake_run(f1, [0.01 * (i + 1) for i in range(12)], [1.0] * 12)
    fake_run(f2, [0.13 + 0.01 * i for i in range(3)], [1.0] * 3)
    try:
        fsireport.window([fsireport.Run(f1, "rigid"), fsireport.Run(f2, "elastic")], None)
        fail("two runs that share no time are accepted")
    except fsireport.ReportError as err:
        check("share no time" in str(err) and "rigid t in (0, 0.12]" in str(err) and "elastic t in (0.12, 0.15]" in str(err),
              f"two runs over different times: {err}")
    # overlapping, from different starts: compared over their common time
    fake_run(f2, [0.05 + 0.01 * i for i in range(10)], [1.0] * 10)
    ws, we, desc = fsireport.window([fsireport.Run(f1, "rigid"), fsireport.Run(f2, "elastic")], None)
    check(abs(ws - 0.04) < 1e-12 and abs(we - 0.12) < 1e-12, f"runs from 0 and 0.04 s: their common time, {desc}")
    e = os.path.join(d, "e")
    os.makedirs(e)
    json.dump({"status": "failed", "reason": "fsi-solid: diverged"}, open(os.path.join(e, "summary.json"), "w"))
    p, _, _ = report("--elastic", e)
    refused(p, "no steps", "a run that failed before its first step (no fluid.csv)")
    # files of a run cut short: one line each, not a traceback, and no row read as NaNs
    g = os.path.join(d, "g")
    fake_run(g, t, q)
    with open(os.path.join(g, "fluid.csv"), "a") as f:
        f.write("25,2.6,1.0,13333")  # the last row as a run stopped while writing it leaves it
    p, _, _ = report("--elastic", g)
    refused(p, "row 27 has 4 of 9 columns", "a fluid.csv whose last row is cut short")
    fake_run(g, t, q)
    open(os.path.join(g, "summary.json"), "w").write('{"status": "o')
    p, _, _ = report("--elastic", g)
    refused(p, "is no valid JSON", "a summary.json cut short")
    fake_run(g, t[:1], q[:1])
    p, _, _ = report("--elastic", g)
    refused(p, "one step only", "a run of one step (no time step to read)")


# A synthetic pair of runs on a bent tube (no solver): what the fluid, the mesh motion and fsioutput.c write,
# with fields chosen so that the report's figures are known exactly.
RB, RT, THETA, LAYERS, M = 5e-3, 2e-3, math.radians(150), 30, 5  # bend radius, tube radius, bend, layers, M x M section grid


def bent_tube():
    """Hexahedral mesh of a torus segment: centreline C(t) = (RB (1 - cos t), 0, RB sin t), t in [0, THETA]
    (inlet at z = 0, inflow along +z); the section an M x M grid mapped onto the disk (Shirley-Chiu: its
    boundary nodes are a regular 4 (M - 1)-gon). Returns coordinates, hexahedra (VTK order), the local
    section coordinates (a, b) per node (on the wall |a| or |b| = 1 in grid terms), its layer and the
    frame (e1 outward from the bend centre, e2 = y) per node."""
    g = np.linspace(-1, 1, M)
    sec = []
    for b in g:
        for a in g:
            if a == 0 and b == 0:
                r, phi = 0.0, 0.0
            elif abs(a) > abs(b):
                r, phi = a, math.pi / 4 * b / a
            else:
                r, phi = b, math.pi / 2 - math.pi / 4 * a / b
            sec.append((r * math.cos(phi), r * math.sin(phi), max(abs(a), abs(b)) == 1))
    x, uv, layer, e1s = [], [], [], []
    for k in range(LAYERS + 1):
        t = THETA * k / LAYERS
        c = np.array([RB * (1 - math.cos(t)), 0, RB * math.sin(t)])
        e1 = np.array([-math.cos(t), 0, math.sin(t)])
        for u, v, w in sec:
            x.append(c + RT * (u * e1 + v * np.array([0, 1, 0])))
            uv.append((u, v, w))
            layer.append(k)
            e1s.append(e1)
    cells = []
    for k in range(LAYERS):
        for j in range(M - 1):
            for i in range(M - 1):
                q = [k * M * M + j * M + i, k * M * M + j * M + i + 1, k * M * M + (j + 1) * M + i + 1, k * M * M + (j + 1) * M + i]
                cells.append(q + [v + M * M for v in q])
    return np.array(x), np.array(cells), np.array(uv), np.array(layer), np.array(e1s)


def write_run(folder, x, cells, perm, times, flows, wss, max_wss, disp=None):
    """A run folder as the components write it: fluid-mesh.h5 with rows in the order perm (another
    partition's), fluid-<step>.h5, fluid.xdmf, fluid.csv, summary.json, and meshmotion/ when disp is given."""
    inv = np.empty_like(perm)
    inv[perm] = np.arange(len(perm))

    def mesh_file(path):
        with h5py.File(path, "w") as f:
            f["coordinates"] = x[perm]
            f["connectivity"] = inv[cells].astype(np.int32)
            f["vertex_gid"] = perm.reshape(-1, 1).astype(np.int32)
            f["cell_gid"] = np.arange(len(cells)).reshape(-1, 1).astype(np.int32)

    def xdmf(path, name, fields):
        grids = ""
        for n, t in enumerate(times):
            attrs = "".join(f'<Attribute Name="{fl}" AttributeType="{"Vector" if nc == 3 else "Scalar"}" Center="Node"><DataItem Dimensions="{len(x)} {nc}" '
                            f'NumberType="Float" Precision="8" Format="HDF">{name}-{n + 1:06d}.h5:/{fl}</DataItem></Attribute>' for fl, nc in fields)
            grids += (f'<Grid Name="step {n + 1}" GridType="Uniform"><Time Value="{t:.12g}"/><Topology TopologyType="Hexahedron" NumberOfElements="{len(cells)}">'
                      f'<DataItem Dimensions="{len(cells)} 8" NumberType="Int" Precision="4" Format="HDF">{name}-mesh.h5:/connectivity</DataItem></Topology>'
                      f'<Geometry GeometryType="XYZ"><DataItem Dimensions="{len(x)} 3" NumberType="Float" Precision="8" Format="HDF">{name}-mesh.h5:/coordinates</DataItem>'
                      f'</Geometry>{attrs}</Grid>\n')
        open(path, "w").write(f'<?xml version="1.0" ?>\n<Xdmf Version="3.0"><Domain><Grid Name="{name}" GridType="Collection" CollectionType="Temporal">\n'
                              f'{grids}</Grid></Domain></Xdmf>\n')
    os.makedirs(folder, exist_ok=True)
    mesh_file(os.path.join(folder, "fluid-mesh.h5"))
    for n in range(len(times)):
        with h5py.File(os.path.join(folder, f"fluid-{n + 1:06d}.h5"), "w") as f:
            f["wss"] = wss[n][perm]
            f["velocity"] = np.zeros((len(x), 3))
            f["pressure"] = np.zeros((len(x), 1))
    xdmf(os.path.join(folder, "fluid.xdmf"), "fluid", [("velocity", 3), ("pressure", 1), ("wss", 3)])
    with open(os.path.join(folder, "fluid.csv"), "w") as f:
        f.write("step,time,inlet_flow,outlet_flow,outlet_pressure,max_wss_pa,max_wall_displacement_m\n")
        for n, t in enumerate(times):
            um = 0 if disp is None else np.linalg.norm(disp[n], axis=1).max()
            f.write(f"{n},{t:.10g},{flows[n]:.10g},{flows[n]:.10g},13000,{max_wss[n]:.10g},{um:.10g}\n")
    json.dump({"status": "ok", "steps": len(times)}, open(os.path.join(folder, "summary.json"), "w"))
    if disp is not None:
        mm = os.path.join(folder, "meshmotion")
        os.makedirs(mm, exist_ok=True)
        mesh_file(os.path.join(mm, "meshmotion-mesh.h5"))
        for n in range(len(times)):
            with h5py.File(os.path.join(mm, f"meshmotion-{n + 1:06d}.h5"), "w") as f:
                f["mesh_displacement"] = disp[n][perm]
        xdmf(os.path.join(mm, "meshmotion.xdmf"), "meshmotion", [("mesh_displacement", 3)])


def bend():
    x, cells, uv, layer, e1 = bent_tube()
    wall = uv[:, 2] == 1
    rim = wall & ((layer == 0) | (layer == LAYERS))
    node = lambda k, u, v: int(np.flatnonzero((layer == k) & wall & (np.abs(uv[:, 0] - u) < 1e-12) & (np.abs(uv[:, 1] - v) < 1e-12))[0])  # noqa: E731
    ka, kb, kr = node(12, 1, 0), node(18, 0, 1), node(0, -1, 0)
    times, flows = [0.01, 0.02], [1e-6, 2e-6]
    # |WSS|: about 1 Pa on the wall (varying along it), 10 Pa (rigid) and 8 Pa (elastic) at one node each in
    # the bend, and 100 Pa on the inlet rim, which the fluid leaves out of max_wss_pa and so must the report
    base = np.where(wall, 1 + 0.2 * layer / LAYERS + 0.05 * uv[:, 0], 0.0)
    wr, we = base.copy(), 0.8 * base
    wr[ka], we[kb], wr[kr], we[kr] = 10, 8, 100, 100
    vec = lambda m, s: np.outer(s * m, [0.6, 0, 0.8])  # noqa: E731
    d, b = 1e-4, 3e-4  # each section: dilated by (1 + d / RT) about its centre and moved by b sin(pi k / LAYERS) along y
    centre = x - RT * (uv[:, 0, None] * e1 + uv[:, 1, None] * np.array([0, 1, 0]))
    disp = [s * ((d / RT) * (x - centre) + np.outer(b * np.sin(np.pi * layer / LAYERS), [0, 1, 0])) for s in (0.5, 1.0)]
    mx = lambda w: float(np.max(np.where(wall & ~rim, w, 0)))  # noqa: E731
    base_dir = fresh("runs")
    rng = np.random.default_rng(6)
    rigid, elastic = os.path.join(base_dir, "rigid"), os.path.join(base_dir, "elastic")
    # the shear's direction, for the OSI (the magnitudes above stay): the rigid wall's reverses everywhere
    # between the two outputs, so OSI = (1 - |0.5 - 1| / (0.5 + 1)) / 2 = 1/3 at every wall node; the
    # elastic wall's turns by 90 degrees in layers 10-19 (OSI = (1 - sqrt(0.5^2 + 1) / 1.5) / 2 = 0.1273,
    # above the report's 0.1) and keeps its direction elsewhere (OSI 0)
    turned = wall & (layer >= 10) & (layer < 20)
    e_first = vec(we, 0.5)
    e_first[turned] = np.outer(0.5 * we[turned], [0, 1, 0])
    write_run(rigid, x, cells, np.arange(len(x)), times, flows, [-vec(wr, 0.5), vec(wr, 1.0)], [0.5 * mx(wr), mx(wr)])
    write_run(elastic, x, cells, rng.permutation(len(x)), times, flows, [e_first, vec(we, 1.0)], [0.5 * mx(we), mx(we)], disp)
    p, out, fig = report("--rigid", rigid, "--elastic", elastic)
    check(p.returncode == 0 and fig, f"the report of two runs on a bent tube, the elastic one's rows in another order {p.stderr.strip()[-300:]}")
    check(fig["peak_time_s"] == 0.02 and fig["wall_nodes"] == int(wall.sum()), f"peak systole at 0.02 s; {fig['wall_nodes']} wall nodes (16 x 31)")
    a16 = 8 * RT * RT * math.sin(math.pi / 8)
    check(abs(fig["diameter_m"] - 2 * math.sqrt(a16 / math.pi)) < 1e-12, f"lumen diameter from the inlet and outlet: {fig['diameter_m'] * 1e3:.6f} mm (the 16-gon's)")
    check(fig["rigid_peak_max_wss_node"] == ka and fig["elastic_peak_max_wss_node"] == kb and fig["rigid_peak_max_wss_field_pa"] == 10,
          "the max-WSS nodes are the ones in the bend, not the inlet rim's 100 Pa")
    gid = h5py.File(os.path.join(out, "wss-difference.h5"), "r")["vertex_gid"][:].ravel()
    h = h5py.File(os.path.join(out, "wss-difference.h5"), "r")
    c = 0.5 * (1 - math.sqrt(1.25) / 1.5)
    for i in (0, len(gid) // 2, int(np.flatnonzero(gid == ka)[0]), int(np.flatnonzero(gid == kb)[0])):
        g = int(gid[i])
        check(abs(h["wss_difference"][i, 0] - (we[g] - wr[g])) < 1e-12 and abs(h["tawss_difference"][i, 0] - 0.75 * (we[g] - wr[g])) < 1e-12,
              f"node {g}: difference {h['wss_difference'][i, 0]:.6g} Pa at peak systole, {h['tawss_difference'][i, 0]:.6g} Pa time-averaged (0.75 of it)")
        oe = c if turned[g] else 0.0
        check(abs(h["osi_rigid"][i, 0] - 1 / 3) < 1e-12 and abs(h["osi_elastic"][i, 0] - oe) < 1e-12 and abs(h["osi_difference"][i, 0] - (oe - 1 / 3)) < 1e-12,
              f"node {g} (layer {layer[g]}): OSI rigid {h['osi_rigid'][i, 0]:.6f} (1/3: the shear reverses), elastic {h['osi_elastic'][i, 0]:.6f} ({oe:.6f})")
    # every layer inside the rims stands for one ring of the wall's quadrilaterals (all alike on the
    # torus), so layers 10-19 are 10 of the 29 inner layers' area
    check(abs(fig["rigid_max_osi"] - 1 / 3) < 1e-12 and abs(fig["rigid_mean_osi"] - 1 / 3) < 1e-12 and abs(fig["rigid_osi_area_fraction"] - 1) < 1e-12,
          f"rigid wall: max and mean OSI 1/3, all of the wall above 0.1 ({fig['rigid_osi_area_fraction']:.12g})")
    check(abs(fig["elastic_max_osi"] - c) < 1e-12 and abs(fig["elastic_osi_area_fraction"] - 10 / 29) < 1e-9
          and abs(fig["elastic_mean_osi"] - c * fig["elastic_osi_area_fraction"]) < 1e-12,
          f"elastic wall: max OSI {fig['elastic_max_osi']:.6f} = {c:.6f}, above 0.1 on {100 * fig['elastic_osi_area_fraction']:.4f}% "
          f"of the wall (layers 10-19: 10/29 = {100 * 10 / 29:.4f}%), mean OSI {fig['elastic_mean_osi']:.6f} = {c:.4f} x that share")

    def tangent(k):
        t = THETA * k / LAYERS
        return np.array([math.sin(t), 0, math.cos(t)])
    for name, k, wantc in (("A", 12, b * math.sin(math.pi * 12 / LAYERS)), ("B", 18, b * math.sin(math.pi * 18 / LAYERS))):
        s = fig[f"section_{name}"]
        ang = math.degrees(math.acos(min(1.0, abs(np.dot(s["axis"], tangent(k))))))
        # in the bend the wall normals within one diameter are not quite symmetric about the section (the
        # triangles of the split quadrilaterals, the ball's cut of the mesh): the plane tilts a little, and
        # the tilted cut is a slightly longer section
        # (measured 0.18 degrees; the area then differs from the polygon's by 5e-6, the area change and the
        # centroid shift, which vary from layer to layer with the translation, by up to 7e-4)
        check(ang < 0.5, f"section {name} (layer {k}) is normal to the centreline within 0.5 degrees ({ang:.3f})")
        check(abs(s["area_m2"] / a16 - 1) < 1e-3, f"its area {s['area_m2'] * 1e6:.6f} mm^2, the 16-gon's {a16 * 1e6:.6f} within 0.1%")
        want = (1 + d / RT) ** 2 - 1
        check(abs(s["area_change"] / want - 1) < 1e-3, f"area change {s['area_change']:.6f}: the dilation's (1 + d/R)^2 - 1 = {want:.6f} within 0.1%")
        check(abs(s["centroid_shift_m"] / wantc - 1) < 1e-3, f"centroid shift {s['centroid_shift_m'] * 1e6:.4f} um: the translation b sin(pi k / n) {wantc * 1e6:.4f} um within 0.1%")
    km = node(15, 0, 1)
    check(fig["max_wall_displacement_field_node"] == km and abs(fig["max_wall_displacement_field_m"] - (d + b)) < 1e-15,
          f"max wall displacement {fig['max_wall_displacement_field_m'] * 1e3:.4f} mm = d + b at mid-bend, node {km}, {xyz(x[km])}")


def xyz(p):
    return "(" + ", ".join(f"{1e3 * c:.2f}" for c in p) + ") mm"


TESTS = {f.__name__: f for f in (pulse_tube, window, bend)}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_report.py " + " | ".join(TESTS))
    TESTS[sys.argv[1]]()
