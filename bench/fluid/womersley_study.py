#!/usr/bin/env python3
"""Womersley verification study (issue 3, Proof 2): the error of fsi-fluid against the analytic
Womersley solution as the mesh and the time step are refined. Not a ctest.

    python3 bench/fluid/womersley_study.py [--bin build/bin] [--work /tmp/womersley-study]
                                           [--study h,dt] [--elements hex,tet]

The case is cases/womersley/womersley.yaml (R = 2 mm, L = 12 mm, ICA waveform, 20 modes, Q_mean
4 mL/s, zero-traction outlet, started from the analytic field), run up to peak systole (t = 0.1085 s)
and up to end diastole (t = 0.938 s). Per run, from summary.json (the steps from verify_start, nodes
more than 2R from the ends):
  vel  velocity_error_rel: L2 error over the middle of the pipe / sqrt(volume) / centreline velocity
  wss  wss_error_rel and wss_error_rms_rel: max and RMS relative error of the axial WSS at the wall
       nodes (hexahedra: consistent-flux traction, tetrahedra: recovered gradient; fluid/README.md).
h study: 6 slabs of T/200 (0.0285 s) before each time, verify_start 0.1 s or 0.92 s (the last 2 and 4
slabs), three meshes of each element type; observed order p = log(e1/e2) / log(h1/h2)
with h = (volume / nodes)^(1/3).
dt study (--dt-k 50,100,200,400 on the hexahedral meshes --dt-meshes, default the middle one, 2057
nodes): every dt starts from the analytic field at the same physical time, T/10 (0.0951 s) before the
end time, and is compared at the end time only (the same physical time for every dt; the error of a
slab is that of u(t_{n+1}^-)). The start is far enough back if a second run of the finest dt from
2T/10 before (--start-check) ends with a velocity whose d (as d_k below) is under a tenth of the
smallest d_k, so that the start cannot account for what the d_k measure; the study stops otherwise
(measured: 2e-16 and 4e-8, fluid/README.md). Columns: the errors against the
analytic solution at the end time; d_k = RMS over the nodes of the velocity of dt_k minus that of
dt_(k+1), over the centreline velocity, and p = log(d_k / d_(k+1)) / log(dt_k / dt_(k+1)); flow d_k =
the same for the flow rate through the interior node planes of the hexahedral mesh (mean over the
planes more than 2R from the ends, relative): with the inflow prescribed, a change of it with dt is a
change of the discrete mass balance (PSPG), not a time error; mass defect = 1 - that flow rate / the
flux of the imposed nodal inflow through z = 0 (mean over the planes); dG(1) d_k = the velocity d_k
of dG(1) alone on the same flow (bench/fluid/womersley_dg1.py: fully developed, no stabilisation, the flux
imposed at t_n and t_{n+1} as here), the size of the time error to expect. --options passes further
options to every run (e.g. a kernel variant), --tag names the series, --reuse keeps finished runs.
Prints markdown tables and writes results.json in the work folder. Runs one at a time under nice;
the h study is 18 runs of 5-60 s on an idle 2-core machine, the dt study 8 runs (10 with
--start-check) of 1-6 min on the middle mesh at load 6-12."""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import womersley_dg1  # noqa: E402  (the dG(1) time error alone, same flow)

GEO = os.path.join(REPO, "cases", "poiseuille", "pipe.geo")
CASE = os.path.join(REPO, "cases", "womersley", "womersley.yaml")
T = 0.951
R, LENGTH = 2e-3, 12e-3
WINDOW = 6 * T / 200  # h study
DT_WINDOW = T / 10  # dt study: the start before the end time (whole slabs of T/k for k a multiple of 10)
TIMES = {"systole": (0.1085, 0.1), "diastole": (0.938, 0.92)}  # end of the window, verify_start (h study)
MESHES = {
    "hex": [dict(hex=1, n=4, nr=2, nz=11), dict(hex=1, n=6, nr=3, nz=16), dict(hex=1, n=9, nr=4, nz=24)],
    "tet": [dict(hex=0, n=6), dict(hex=0, n=8), dict(hex=0, n=11)],
}
VOLUME = math.pi * R ** 2 * LENGTH  # the pipe (the meshed polygon is within 2% of it)


def gmsh(work, params):
    name = "-".join(f"{k}{v}" for k, v in params.items())
    out = os.path.join(work, f"pipe-{name}.msh")
    if not os.path.exists(out):
        cmd = ["nice", "gmsh", "-3", GEO, "-format", "msh41", "-o", out]
        for k, v in params.items():
            cmd += ["-setnumber", k, str(v)]
        subprocess.run(cmd, check=True, capture_output=True)
    return name, out


def run(args, mesh, tag, t_end, dt, window, vstart):
    steps = round(window / dt)
    if abs(steps * dt - window) > 1e-9 * window:
        sys.exit(f"window {window} s is not a whole number of slabs of dt = {dt} s")
    out = os.path.join(args.work, tag)
    cmd = ["nice", os.path.join(args.bin, "fsirun"), CASE, "-output", out, "-fluid_mesh", mesh, "-time_dt", repr(dt),
           "-time_steps", str(steps), "-fluid_start_time", repr(t_end - steps * dt), "-fluid_verify_start", repr(vstart),
           "-fluid_write_velocity_csv", "true"] + args.options.split()
    stamp = os.path.join(out, "study-command.json")
    if args.reuse and os.path.exists(stamp) and json.load(open(stamp)) == cmd:
        s = json.load(open(os.path.join(out, "summary.json")))
        s["seconds"] = json.load(open(os.path.join(out, "study-seconds.json")))
    else:
        t0 = time.time()
        p = subprocess.run(cmd, capture_output=True, text=True)
        if p.returncode != 0:
            sys.exit(f"run failed: {' '.join(cmd)}\n{p.stdout[-2000:]}{p.stderr[-2000:]}")
        s = json.load(open(os.path.join(out, "summary.json")))
        s["seconds"] = time.time() - t0
        json.dump(cmd, open(stamp, "w"))
        json.dump(s["seconds"], open(os.path.join(out, "study-seconds.json"), "w"))
    s["dir"] = out
    print(f"  {tag}: {s['fluid_nodes']} nodes, {steps} slabs, vel {100 * s['velocity_error_rel']:.2f}%, "
          f"wss {100 * s['wss_error_rel']:.2f}% max {100 * s['wss_error_rms_rel']:.2f}% rms, {s['seconds']:.0f} s", flush=True)
    return s


def velocity(run_dir):
    rows = csv.DictReader(open(os.path.join(run_dir, "fluid-velocity.csv")))
    return {int(r["gid"]): [float(r[k]) for k in ("ux", "uy", "uz")] for r in rows}


def msh41(path):
    """Node coordinates {tag: (x, y, z)} and the hexahedra (8 node tags each) of a Gmsh 4.1 file."""
    lines, xyz, hexes = open(path).read().split("\n"), {}, []
    i = lines.index("$Nodes") + 1
    nblocks = int(lines[i].split()[0])
    i += 1
    for _ in range(nblocks):
        n = int(lines[i].split()[3])
        tags = [int(lines[i + 1 + j]) for j in range(n)]
        for j in range(n):
            xyz[tags[j]] = tuple(map(float, lines[i + 1 + n + j].split()[:3]))
        i += 1 + 2 * n
    i = lines.index("$Elements") + 1
    nblocks = int(lines[i].split()[0])
    i += 1
    for _ in range(nblocks):
        etype, n = int(lines[i].split()[2]), int(lines[i].split()[3])
        if etype == 5:
            hexes += [[int(v) for v in lines[i + 1 + j].split()[1:9]] for j in range(n)]
        i += 1 + n
    return xyz, hexes


def plane_flow_rates(mesh, runs):
    """Flow rates through the node planes z = const of an extruded hexahedral pipe mesh, for each velocity
    field in runs ({gid: u}, gid = node tag - 1): each planar face of a hexahedron contributes its area
    times the mean of its nodes' u_z (exact for the bilinear interpolant on a parallelogram), halved
    inside the pipe, where two hexahedra share it. Returns ([[Q per run] per plane more than 2R from
    the ends], [Q per run] of the inlet plane z = 0: the flux of the imposed nodal inflow)."""
    xyz, hexes = msh41(mesh)
    planes, inlet = {}, [0.0] * len(runs)
    for h in hexes:
        for face in (h[0:4], h[4:8]):
            z = [xyz[v][2] for v in face]
            if max(z) - min(z) > 1e-9 * LENGTH:
                continue
            if abs(z[0]) < 1e-9 * LENGTH:
                q, w = inlet, 1.0
            elif 2 * R < z[0] < LENGTH - 2 * R:
                q, w = planes.setdefault(round(z[0] / LENGTH, 6), [0.0] * len(runs)), 0.5
            else:
                continue
            p = [xyz[v] for v in face]
            area = 0.5 * abs((p[2][0] - p[0][0]) * (p[3][1] - p[1][1]) - (p[3][0] - p[1][0]) * (p[2][1] - p[0][1]))
            for k, u in enumerate(runs):
                q[k] += w * area * sum(u[v - 1][2] for v in face) / 4
    if not planes or not inlet[0]:
        sys.exit(f"{mesh}: no hexahedral node planes at z = 0 and between 2R from the ends (the flow rates need an extruded hexahedral pipe)")
    return list(planes.values()), inlet


def order(e1, e2, r):
    return math.log(e1 / e2) / math.log(r) if e1 > 0 and e2 > 0 else float("nan")


def rms_difference(u, v, uc):
    return math.sqrt(sum(sum((a - b) ** 2 for a, b in zip(u[g], v[g])) for g in u) / len(u)) / uc


def h_study(args, res, lines):
    lines += ["| elements | nodes | h (mm) | when | velocity L2 | order | WSS max | order | WSS RMS | order |", "|---|---|---|---|---|---|---|---|---|---|"]
    for el in args.elements.split(","):
        for when, (t_end, vstart) in TIMES.items():
            prev = None
            for params in MESHES[el]:
                name, mesh = gmsh(args.work, params)
                s = run(args, mesh, f"h-{name}-{when}{args.tag}", t_end, T / 200, WINDOW, vstart)
                h = (VOLUME / s["fluid_nodes"]) ** (1 / 3)
                e = (s["velocity_error_rel"], s["wss_error_rel"], s["wss_error_rms_rel"])
                o = ["" if prev is None else f"{order(prev[1][k], e[k], prev[0] / h):.2f}" for k in range(3)]
                lines.append(f"| {el} | {s['fluid_nodes']} | {1e3 * h:.3f} | {when} | {100 * e[0]:.2f}% | {o[0]} | {100 * e[1]:.2f}% | {o[1]} | {100 * e[2]:.2f}% | {o[2]} |")
                res["h"][f"{name}-{when}"] = dict(nodes=s["fluid_nodes"], h=h, velocity=e[0], wss_max=e[1], wss_rms=e[2], seconds=s["seconds"])
                prev = (h, e)


def dt_study(args, res, lines):
    ks = [int(k) for k in args.dt_k.split(",")]
    model = womersley_dg1.Pipe(200), womersley_dg1.waveform(womersley_dg1.WAVE)
    lines += ["", f"dt study{args.tag}: errors at the end time, self-differences d_k between T/k and the next dt",
              "", "| nodes | when | dt | velocity L2 | WSS max | WSS RMS | mass defect | d_k | order | flow d_k | order | dG(1) d_k | order |",
              "|---|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for m in [int(i) for i in args.dt_meshes.split(",")]:
        name, mesh = gmsh(args.work, MESHES["hex"][m])
        for when, (t_end, _) in TIMES.items():
            runs = [run(args, mesh, f"dt{k}-{name}-{when}{args.tag}", t_end, T / k, DT_WINDOW, t_end - T / (2 * k)) for k in ks]
            u = [velocity(r["dir"]) for r in runs]
            uc = max(math.sqrt(sum(c * c for c in v)) for v in u[-1].values())  # the centreline velocity
            d = [rms_difference(u[i], u[i + 1], uc) for i in range(len(ks) - 1)]
            q, qin = plane_flow_rates(mesh, u)
            dq = [sum(abs(p[i] - p[i + 1]) / abs(p[i + 1]) for p in q) / len(q) for i in range(len(ks) - 1)]
            defect = [sum(1 - p[i] / qin[i] for p in q) / len(q) for i in range(len(ks))]
            dm = [womersley_dg1.run(model[0], k, t_end, 3, model[1])[0] for k in ks]
            dg = [womersley_dg1.l2_difference(model[0], dm[i], dm[i + 1]) for i in range(len(ks) - 1)]
            if args.start_check:  # the finest dt again, from twice as far back
                s2 = run(args, mesh, f"dt{ks[-1]}-{name}-{when}{args.tag}-start2", t_end, T / ks[-1], 2 * DT_WINDOW, t_end - T / (2 * ks[-1]))
                ds = rms_difference(u[-1], velocity(s2["dir"]), uc)
                print(f"  start check {when}: d = {ds:.2e} (the smallest d_k: {min(d):.2e})", flush=True)
                if not ds < 0.1 * min(d):
                    sys.exit(f"start check failed at {when}: a start {DT_WINDOW} s earlier changes the end velocity by {ds:.2e}, not below a tenth of the smallest d_k {min(d):.2e}")
                res["dt"][f"{name}-{when}-start_check"] = ds
            for i, (k, r) in enumerate(zip(ks, runs)):
                cells = [f"{100 * x[i]:.3f}%" if i < len(x) else "" for x in (d, dq, dg)]
                ords = [f"{order(x[i - 1], x[i], ks[i] / ks[i - 1]):.2f}" if 0 < i < len(x) else "" for x in (d, dq, dg)]
                lines.append(f"| {r['fluid_nodes']} | {when} | T/{k} | {100 * r['velocity_error_rel']:.2f}% | {100 * r['wss_error_rel']:.2f}% | {100 * r['wss_error_rms_rel']:.2f}% | {100 * defect[i]:.2f}% | "
                             f"{cells[0]} | {ords[0]} | {cells[1]} | {ords[1]} | {cells[2]} | {ords[2]} |")
                res["dt"][f"{name}-{when}-T/{k}"] = dict(nodes=r["fluid_nodes"], velocity=r["velocity_error_rel"], wss_max=r["wss_error_rel"], wss_rms=r["wss_error_rms_rel"],
                                                          mass_defect=defect[i], self_difference=d[i] if i < len(d) else None, flow_difference=dq[i] if i < len(dq) else None,
                                                          dg1_model_difference=dg[i] if i < len(dg) else None, seconds=r["seconds"])


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--work", default="/tmp/womersley-study")
    ap.add_argument("--study", default="h,dt")
    ap.add_argument("--elements", default="hex,tet")
    ap.add_argument("--dt-k", default="50,100,200,400", help="dt = T/k, coarsest first, k multiples of 10 (whole slabs in T/10)")
    ap.add_argument("--dt-meshes", default="1", help="hexahedral meshes of the dt study: 0, 1, 2 (684, 2057, 6100 nodes)")
    ap.add_argument("--start-check", action="store_true", help="dt study: rerun the finest dt from twice as far back")
    ap.add_argument("--options", default="", help="further options for every run (one string)")
    ap.add_argument("--tag", default="", help="suffix of the run folders and the table title")
    ap.add_argument("--reuse", action="store_true", help="keep a run whose folder holds the same command and a summary")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    res, lines = {"h": {}, "dt": {}}, []
    if "h" in args.study.split(","):
        h_study(args, res, lines)
    if "dt" in args.study.split(","):
        dt_study(args, res, lines)
    print("\n".join(lines))
    json.dump(res, open(os.path.join(args.work, f"results{args.tag}.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
