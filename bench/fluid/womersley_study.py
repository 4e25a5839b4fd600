#!/usr/bin/env python3
"""Womersley verification study (issue 3, Proof 2): the error of fsi-fluid against the analytic
Womersley solution as the mesh and the time step are refined. Not a ctest.

    python3 bench/fluid/womersley_study.py [--bin build/bin] [--work /tmp/womersley-study]
                                           [--study h,dt] [--elements hex,tet]

The case is cases/womersley/womersley.yaml (R = 2 mm, L = 12 mm, ICA waveform, 20 modes, Q_mean
4 mL/s, zero-traction outlet, started from the analytic field), run over the same 0.0285 s window
(6 slabs of T/200) up to peak systole (t = 0.1085 s) and up to end diastole (t = 0.938 s). Per run,
from summary.json (the steps from verify_start, nodes more than 2R from the ends):
  vel  velocity_error_rel: L2 error over the middle of the pipe / sqrt(volume) / centreline velocity
  wss  wss_error_rel and wss_error_rms_rel: max and RMS relative error of the axial WSS at the wall
       nodes (hexahedra: consistent-flux traction, tetrahedra: recovered gradient; fluid/README.md).
h study: three meshes of each element type, dt = T/200; observed order p = log(e1/e2) / log(h1/h2)
with h = (volume / nodes)^(1/3). dt study: the middle hexahedral mesh, dt = T/100, T/200, T/400
over the same window; besides the errors against the analytic solution (which the spatial error
dominates), the temporal self-convergence: d_k = RMS over the nodes of the final velocity of dt_k
minus that of dt_(k+1), over the centreline velocity, and p = log2(d_1/d_2).
Prints a markdown table and writes results.json in the work folder. Runs one at a time under nice;
about 20 runs of 5-60 s each on an idle 2-core machine."""
import argparse
import csv
import json
import math
import os
import subprocess
import sys
import time

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
GEO = os.path.join(REPO, "cases", "poiseuille", "pipe.geo")
CASE = os.path.join(REPO, "cases", "womersley", "womersley.yaml")
T = 0.951
WINDOW = 6 * T / 200
TIMES = {"systole": (0.1085, 0.1), "diastole": (0.938, 0.92)}  # end of the window, verify_start
MESHES = {
    "hex": [dict(hex=1, n=4, nr=2, nz=11), dict(hex=1, n=6, nr=3, nz=16), dict(hex=1, n=9, nr=4, nz=24)],
    "tet": [dict(hex=0, n=6), dict(hex=0, n=8), dict(hex=0, n=11)],
}
VOLUME = math.pi * 2e-3 ** 2 * 12e-3  # the pipe (the meshed polygon is within 2% of it)


def gmsh(work, params):
    name = "-".join(f"{k}{v}" for k, v in params.items())
    out = os.path.join(work, f"pipe-{name}.msh")
    if not os.path.exists(out):
        cmd = ["nice", "gmsh", "-3", GEO, "-format", "msh41", "-o", out]
        for k, v in params.items():
            cmd += ["-setnumber", k, str(v)]
        subprocess.run(cmd, check=True, capture_output=True)
    return name, out


def run(args, mesh, tag, when, dt):
    t_end, vstart = TIMES[when]
    steps = round(WINDOW / dt)
    out = os.path.join(args.work, tag)
    cmd = ["nice", os.path.join(args.bin, "fsirun"), CASE, "-output", out, "-fluid_mesh", mesh, "-time_dt", repr(dt),
           "-time_steps", str(steps), "-fluid_start_time", repr(t_end - steps * dt), "-fluid_verify_start", repr(vstart),
           "-fluid_write_velocity_csv", "true"]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        sys.exit(f"run failed: {' '.join(cmd)}\n{p.stdout[-2000:]}{p.stderr[-2000:]}")
    s = json.load(open(os.path.join(out, "summary.json")))
    s["seconds"] = time.time() - t0
    s["dir"] = out
    print(f"  {tag}: {s['fluid_nodes']} nodes, {steps} slabs, vel {100 * s['velocity_error_rel']:.2f}%, "
          f"wss {100 * s['wss_error_rel']:.2f}% max {100 * s['wss_error_rms_rel']:.2f}% rms, {s['seconds']:.0f} s", flush=True)
    return s


def velocity(run_dir):
    rows = csv.DictReader(open(os.path.join(run_dir, "fluid-velocity.csv")))
    return {int(r["gid"]): [float(r[k]) for k in ("ux", "uy", "uz")] for r in rows}


def order(e1, e2, r):
    return math.log(e1 / e2) / math.log(r) if e1 > 0 and e2 > 0 else float("nan")


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--work", default="/tmp/womersley-study")
    ap.add_argument("--study", default="h,dt")
    ap.add_argument("--elements", default="hex,tet")
    args = ap.parse_args()
    os.makedirs(args.work, exist_ok=True)
    res = {"h": {}, "dt": {}}
    lines = []
    if "h" in args.study.split(","):
        lines += ["| elements | nodes | h (mm) | when | velocity L2 | order | WSS max | order | WSS RMS | order |", "|---|---|---|---|---|---|---|---|---|---|"]
        for el in args.elements.split(","):
            for when in TIMES:
                prev = None
                for params in MESHES[el]:
                    name, mesh = gmsh(args.work, params)
                    s = run(args, mesh, f"h-{name}-{when}", when, T / 200)
                    h = (VOLUME / s["fluid_nodes"]) ** (1 / 3)
                    e = (s["velocity_error_rel"], s["wss_error_rel"], s["wss_error_rms_rel"])
                    o = ["" if prev is None else f"{order(prev[1][k], e[k], prev[0] / h):.2f}" for k in range(3)]
                    lines.append(f"| {el} | {s['fluid_nodes']} | {1e3 * h:.3f} | {when} | {100 * e[0]:.2f}% | {o[0]} | {100 * e[1]:.2f}% | {o[1]} | {100 * e[2]:.2f}% | {o[2]} |")
                    res["h"][f"{name}-{when}"] = dict(nodes=s["fluid_nodes"], h=h, velocity=e[0], wss_max=e[1], wss_rms=e[2], seconds=s["seconds"])
                    prev = (h, e)
    if "dt" in args.study.split(","):
        lines += ["", "| when | dt | velocity L2 | WSS max | WSS RMS | d_k (self) | order |", "|---|---|---|---|---|---|---|"]
        name, mesh = gmsh(args.work, MESHES["hex"][1])
        for when in TIMES:
            runs = [run(args, mesh, f"dt{k}-{name}-{when}", when, T / k) for k in (100, 200, 400)]
            u = [velocity(r["dir"]) for r in runs]
            uc = max(math.sqrt(sum(c * c for c in v)) for v in u[-1].values())  # the centreline velocity
            d = [math.sqrt(sum(sum((a - b) ** 2 for a, b in zip(u[k][g], u[k + 1][g])) for g in u[k]) / len(u[k])) / uc for k in range(2)]
            for k, r in enumerate(runs):
                dk = f"{100 * d[k]:.3f}%" if k < 2 else ""
                ok = f"{order(d[0], d[1], 2):.2f}" if k == 1 else ""
                lines.append(f"| {when} | T/{(100, 200, 400)[k]} | {100 * r['velocity_error_rel']:.2f}% | {100 * r['wss_error_rel']:.2f}% | {100 * r['wss_error_rms_rel']:.2f}% | {dk} | {ok} |")
                res["dt"][f"{when}-T/{(100, 200, 400)[k]}"] = dict(velocity=r["velocity_error_rel"], wss_max=r["wss_error_rel"], wss_rms=r["wss_error_rms_rel"], self_difference=d[k] if k < 2 else None, seconds=r["seconds"])
    print("\n".join(lines))
    json.dump(res, open(os.path.join(args.work, "results.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
