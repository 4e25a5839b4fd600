#!/usr/bin/env python3
"""What the coupling tolerance costs and buys on the ICA study (issue 6): the elastic cycle of
cases/ica/study at several block-iteration tolerances (cpl rtol), each from the same rigid start-up,
against the tightest one as the reference.

    python3 bench/ica/tolerance.py [--mesh coarse|demo|seed] [--rtol 1e-6,1e-4,3e-4,1e-3]
                                   [--work build/bench-ica-tol] [-- options for every elastic run]

The first tolerance of --rtol is the reference. For each tolerance: block iterations per step (mean
and how many steps took 2, 3, ...), fluid Newton steps per step, the elastic run's wall seconds, and
how far its time series lie from the reference's: the largest difference over the cycle of the
maximum WSS and of the maximum wall displacement, each relative to the reference's peak, and the
report's figures (max WSS over the run, max displacement). Runs stay in --work; a run already done
with the same steps is kept (cases/ica/study --resume), so that a tolerance can be added later.
Timings depend on the machine's load: compare them within one invocation."""
import argparse
import csv
import json
import os
import subprocess
import sys

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
STUDY = os.path.join(REPO, "cases", "ica", "study")


def fail(msg):
    sys.stderr.write(f"error: bench-ica-tolerance: {msg}\n")
    sys.exit(1)


def series(run):
    """The run's max WSS and max wall displacement per step (fluid.csv)."""
    rows = list(csv.DictReader(open(os.path.join(run, "fluid.csv"))))
    return [float(r["max_wss_pa"]) for r in rows], [float(r["max_wall_displacement_m"]) for r in rows]


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mesh", choices=("coarse", "demo", "seed"), default="coarse")
    ap.add_argument("--rtol", default="1e-6,1e-4,3e-4,1e-3", help="comma-separated; the first is the reference")
    ap.add_argument("--work", default=os.path.join(REPO, "build", "bench-ica-tol"))
    ap.add_argument("options", nargs="*", help="after --: options for every run (e.g. -launch_fluid_ranks 2)")
    a = ap.parse_args()
    try:
        tols = [float(x) for x in a.rtol.split(",")]
    except ValueError:
        fail(f"--rtol {a.rtol}: a comma-separated list of numbers")
    if len(tols) < 2 or any(t <= 0 for t in tols):
        fail(f"--rtol {a.rtol}: at least two positive tolerances, the reference first")
    work = os.path.abspath(a.work)
    base = os.path.join(work, f"{a.mesh}-rtol{tols[0]:g}")
    rows = []
    for i, tol in enumerate(tols):
        out = os.path.join(work, f"{a.mesh}-rtol{tol:g}")
        os.makedirs(out, exist_ok=True)
        if i > 0:  # the same start-up and rigid cycle as the reference's
            for stage in ("startup", "rigid"):
                link = os.path.join(out, stage)
                if not os.path.exists(link):
                    os.symlink(os.path.join(base, stage), link)
        cmd = [sys.executable, STUDY, "--mesh", a.mesh, "--out", out, "--resume", "--", "-cpl_rtol", f"{tol:g}", *a.options]
        print("$ " + " ".join(cmd), flush=True)
        if subprocess.call(cmd) != 0:
            fail(f"the study at rtol {tol:g} failed; its output is in {out}")
        run = os.path.join(out, "elastic")
        s = json.load(open(os.path.join(run, "summary.json")))
        its = [int(r["iterations"]) for r in csv.DictReader(open(os.path.join(run, "coupling.csv")))]
        rows.append((tol, run, s, its))
    ref = rows[0][1]
    wss0, u0 = series(ref)
    print(f"\nICA elastic cycle, mesh {a.mesh}, {len(rows[0][3])} steps; reference rtol {tols[0]:g}")
    print("| cpl rtol | block iterations per step (steps with 2/3/4+) | fluid Newton steps per step | elastic run s | "
          "max WSS: largest difference over the cycle / peak | max displacement: same | max WSS over the run (Pa) | max displacement (m) |")
    print("|---:|---|---:|---:|---:|---:|---:|---:|")
    for tol, run, s, its in rows:
        wss, u = series(run)
        dw = max(abs(x - y) for x, y in zip(wss, wss0)) / max(abs(x) for x in wss0)
        du = max(abs(x - y) for x, y in zip(u, u0)) / max(abs(x) for x in u0)
        hist = f"{its.count(2)}/{its.count(3)}/{sum(1 for k in its if k >= 4)}"
        print(f"| {tol:g} | {sum(its) / len(its):.3f} ({hist}) | {s['fluid_newton_iterations_mean']:.3f} | {s['wall_seconds']:.0f} | "
              f"{dw:.1e} | {du:.1e} | {s['max_wss_pa']:.6g} | {s['max_displacement_m']:.7g} |")


if __name__ == "__main__":
    main()
