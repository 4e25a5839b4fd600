#!/usr/bin/env python3
"""The ICA elastic scene's benchmark (issue 6): what one cardiac cycle costs, split per component.

    python3 bench/ica/bench.py [--mesh seed|coarse|demo] [--steps 5] [--startup 10] [--dt 0.01]
                               [--bin build/bin] [--work build/bench-ica] [--reuse-startup] [-- fsirun options]
    python3 bench/ica/bench.py --from DIR [--dt 0.01]   # the figures of a finished elastic run, e.g.
                                                        # cases/ica/study's elastic/ (the developed cycle)

1. Meshes: cases/ica/ica.geo at the level asked (seed: hexahedra, 29,786 fluid / 12,720 wall nodes,
   the seed's 29,643 / 11,808; made by gmsh into --work; coarse and demo are committed).
2. A rigid start-up of --startup steps from rest (the inflow ramp), whose state starts
3. the elastic scene (cases/ica/elastic.yaml: coupler, fluid, solid, meshmotion, IQN-ILS) for
   --steps steps of --dt.
Figures from the elastic run's summary.json: wall seconds per step; the wall-time split: each
component's busy wall time per step (its time loop less the time it waited in the framework's waits,
loop_wall_seconds_<role> - loop_wait_seconds_<role>, rank 0), its share of the coupler's loop, the
share it waited, and what is left in between (messages); each component's CPU seconds per step on its
rank 0 (a component waiting for another sleeps, so CPU time is its own work; busy wall above CPU means
the component waited for a core); coupling iterations per step; each component's peak memory. The cycle's cost is extrapolated as
seconds per step x steps per cycle (T = 0.951 s), printed beside the issue's target (15 minutes at
dt = 0.01 s on 2 cores). The machine, its load and the date are printed with the figures: the
README records them."""
import argparse
import csv
import datetime
import json
import os
import shutil
import subprocess
import sys
import time

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from machine import cpu_name, load  # noqa: E402

REPO = os.path.dirname(os.path.dirname(os.path.dirname(os.path.abspath(__file__))))
ICA = os.path.join(REPO, "cases", "ica")
PERIOD = 0.951
LEVELS = {"seed": ["-setnumber", "hex", "1", "-setnumber", "level", "1"], "coarse": None, "demo": None}
PREFIX = {"seed": "hex-seed", "coarse": "hex-coarse", "demo": "hex-demo"}


def fail(msg):
    sys.stderr.write(f"error: bench-ica: {msg}\n")
    sys.exit(1)


def meshes(level, work):
    pre = PREFIX[level]
    if LEVELS[level] is None:
        return [os.path.join(ICA, f"{pre}-{k}.msh") for k in ("fluid", "solid")]
    out = [os.path.join(work, f"{pre}-{k}.msh") for k in ("fluid", "solid")]
    if not all(os.path.exists(p) for p in out):
        cmd = ["gmsh", *LEVELS[level], "-setstring", "outdir", work, os.path.join(ICA, "ica.geo"), "-parse_and_exit"]
        if subprocess.run(cmd, capture_output=True).returncode != 0:
            fail("gmsh failed: " + " ".join(cmd))
    return out


def fsirun(binary, case, outdir, steps, dt, options):
    cmd = [os.path.join(binary, "fsirun"), os.path.join(ICA, case), "-output", outdir, "-time_steps", str(steps),
           "-time_dt", repr(dt), *options]
    print("$ " + " ".join(cmd), flush=True)
    t0 = time.time()
    if subprocess.call(cmd) != 0:
        fail(f"run failed: {outdir}")
    return json.load(open(os.path.join(outdir, "summary.json"))), time.time() - t0


def main():
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("--mesh", choices=sorted(LEVELS), default="seed")
    ap.add_argument("--steps", type=int, default=5)
    ap.add_argument("--startup", type=int, default=10)
    ap.add_argument("--dt", type=float, default=0.01)
    ap.add_argument("--bin", default=os.path.join(REPO, "build", "bin"))
    ap.add_argument("--work", default=os.path.join(REPO, "build", "bench-ica"))
    ap.add_argument("--reuse-startup", action="store_true",
                    help="keep the start-up's state from an earlier run of the same mesh, dt and --startup")
    ap.add_argument("--from", dest="run", metavar="DIR",
                    help="print the figures of a finished elastic run (its summary.json; e.g. the elastic stage of cases/ica/study) instead of running")
    ap.add_argument("options", nargs="*")
    a = ap.parse_args()
    if a.run:
        path = os.path.join(a.run, "summary.json")
        if not os.path.exists(path):
            fail(f"no summary.json in {a.run}")
        s = json.load(open(path))
        if s.get("status") != "ok" or not s.get("steps"):
            fail(f"{path}: the run did not end ok ({s.get('status')})")
        dt = a.dt
        try:  # the run's own step, from its fluid.csv
            t = [float(r["time"]) for r in csv.DictReader(open(os.path.join(a.run, "fluid.csv")))]
            dt = (t[-1] - t[0]) / (len(t) - 1) if len(t) > 1 else dt
        except (OSError, KeyError, ValueError):
            pass
        figures(s, dt, f"run {a.run}", load())
        return
    if a.steps < 1 or a.startup < 1 or a.dt <= 0:
        fail("--steps and --startup at least 1, --dt positive")
    if not shutil.which("gmsh") and a.mesh == "seed":
        fail("gmsh is needed for the seed-size meshes")
    work = os.path.abspath(a.work)
    os.makedirs(work, exist_ok=True)
    fluid, solid = meshes(a.mesh, work)
    tag = f"{a.mesh}-dt{a.dt:g}"
    load0 = load()
    state = os.path.join(work, f"startup-{tag}", "fluid-state.h5")
    done = os.path.join(work, f"startup-{tag}", "summary.json")
    opts_file = os.path.join(work, f"startup-{tag}", "bench-options.json")  # the options the start-up ran with
    startup_opts = ["-fluid_mesh", fluid, "-fluid_output_interval", "0", *a.options]

    def reusable():
        try:
            s = json.load(open(done))
            return s.get("status") == "ok" and s.get("steps") == a.startup and os.path.exists(state) and json.load(open(opts_file)) == startup_opts
        except (OSError, ValueError):
            return False
    if a.reuse_startup and reusable():
        print(f"start-up: reusing {state} ({a.startup} steps, the same options)", flush=True)
    else:
        if a.reuse_startup and os.path.exists(done):
            print("start-up: the one in the work folder is not reusable (not finished ok, other steps or options): it runs again", flush=True)
        fsirun(a.bin, "rigid.yaml", os.path.join(work, f"startup-{tag}"), a.startup, a.dt, startup_opts)
        json.dump(startup_opts, open(opts_file, "w"))
    s, wall = fsirun(a.bin, "elastic.yaml", os.path.join(work, f"elastic-{tag}"), a.steps, a.dt,
                     ["-fluid_mesh", fluid, "-solid_mesh", solid, "-fluid_initial", "file", "-fluid_initial_file", state,
                      "-time_start", f"{a.startup * a.dt:.12g}", "-fluid_output_interval", "0",
                      "-meshmotion_output_interval", "0", *a.options])
    figures(s, a.dt, f"mesh {a.mesh}, from t = {a.startup * a.dt:.2f} s (after a rigid start-up of {a.startup} steps)", load0, work, tag)


def figures(s, dt, title, load0, work=None, tag=None):
    """The benchmark's figures of a finished elastic run's summary.json."""
    if "coupling_iterations_mean" not in s or not s.get("steps"):
        fail("the run's summary.json has no coupling figures or no steps: the benchmark reads a finished elastic run (status "
             f"{s.get('status')})")
    steps = s["steps"]
    per_step = s["wall_seconds"] / steps
    cycle_steps = round(PERIOD / dt)
    print(f"\nICA elastic benchmark, {datetime.date.today()}, {cpu_name()}, {os.cpu_count()} cores, load {load0} -> {load()}")
    print(f"{title}: {s.get('fluid_nodes', float('nan')):.0f} fluid nodes, {s.get('fluid_ranks', 1):.0f} fluid rank(s); dt {dt} s; {steps} elastic steps")
    print(f"coupling iterations per step: mean {s['coupling_iterations_mean']:.2f}, max {s['coupling_iterations_max']:.0f}")
    print(f"wall time per step {per_step:.1f} s  ->  one cycle ({cycle_steps} steps) {per_step * cycle_steps / 60:.1f} min "
          f"(target: 15 min at dt = 0.01 s)")
    roles = ("fluid", "solid", "meshmotion", "coupler")
    loop = s.get("loop_wall_seconds_coupler")
    if not loop:
        fail("summary.json has no loop_wall_seconds_coupler: a run from before the wait timers (23b7bb3)")
    # the wall-time split: each process's time loop less the part it waited in the framework's waits
    # (FsiWaitAll, CplWait) is the wall time it was busy (rank 0 of each component)
    print("component    busy wall s/step  share of the loop  waiting  CPU s/step (rank 0)  peak memory (MB, all ranks)")
    busy_all = 0.0
    for role in roles:
        if f"loop_wall_seconds_{role}" not in s:
            continue
        lw, wt = s[f"loop_wall_seconds_{role}"], s[f"loop_wait_seconds_{role}"]
        busy = lw - wt
        busy_all += busy
        cpu = s.get(f"loop_cpu_fraction_{role}", 0) * lw
        mem = s.get(f"peak_memory_mb_{role}")
        print(f"{role:<12} {busy / steps:16.2f}  {100 * busy / loop:16.1f}%  {100 * wt / lw:6.1f}%  {cpu / steps:19.2f}  "
              + (f"{mem:27.0f}" if mem is not None else f"{'-':>27}"))
    print(f"in between (messages; negative where components overlap): {100 * (1 - busy_all / loop):.1f}% of the loop's "
          f"{loop:.0f} s")
    if "fluid_linear_iterations_per_newton" in s:
        print(f"fluid: {s['fluid_newton_iterations_mean']:.2f} Newton iterations per step, "
              f"{s['fluid_linear_iterations_per_newton']:.1f} linear iterations per Newton step")
    if work:
        json.dump({"summary": s, "wall_seconds_per_step": per_step, "cycle_minutes": per_step * cycle_steps / 60,
                   "load_before": load0, "load_after": load(), "cpu": cpu_name(), "date": str(datetime.date.today())},
                  open(os.path.join(work, f"bench-{tag}.json"), "w"), indent=1)


if __name__ == "__main__":
    main()
