#!/usr/bin/env python3
"""Benchmark of the wall solver (issue 4; not a ctest): the seed-size tube wall and two refinements,
a few steps of the pressurised tube on 1 and 2 ranks, with the default tangent solver (GMRES + AMG on
the rigid-body modes) and, on the smaller meshes, MUMPS LU beside it.

Geometry: tests/solid/tube.geo (inner radius 2 mm, wall 0.4 mm, 40 mm long, hexahedra; both end rings
fixed, 16 kPa follower pressure inside, dt = 1 ms, St.Venant-Kirchhoff, nu = 0.49, from rest).

  level 1: nr 2, nt 48, nz  81:  11,808 nodes,  7,776 hexahedra (the seed's wall: 11,808 / 7,808)
  level 2: nr 3, nt 72, nz 121:  35,136 nodes, 26,136 hexahedra
  level 3: nr 4, nt 96, nz 161:  77,760 nodes, 61,824 hexahedra

Prints per run: unknowns, Newton iterations per step, linear iterations per Newton iteration (mean,
max), time per step and per Newton iteration, the SolidAssemble / SolidSolve split, and the largest
process memory (PETSc -memory_view, per rank).

Usage: bench/solid/bench_solid.py [--build build] [--work DIR] [--levels 1,2,3] [--ranks 1,2]
                                  [--steps 2] [--lu-levels 1] [extra solid_run options ...]
"""
import argparse
import os
import re
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
ROOT = os.path.abspath(os.path.join(HERE, "..", ".."))
LEVELS = {1: (2, 48, 81), 2: (3, 72, 121), 3: (4, 96, 161)}


def mesh(work, level):
    nr, nt, nz = LEVELS[level]
    path = os.path.join(work, f"tube{level}.msh")
    if not os.path.exists(path):
        subprocess.run(["gmsh", "-3", "-format", "msh41", "-v", "0", "-setnumber", "nr", str(nr), "-setnumber", "nt",
                        str(nt), "-setnumber", "nz", str(nz), "-o", path, os.path.join(ROOT, "tests", "solid", "tube.geo")],
                       check=True)
    return path


def event(log, name):
    """count and max time over ranks of a -log_view event"""
    m = re.search(r"^" + name + r"\s+(\d+)\s+[\d.]+\s+([\d.e+-]+)", log, re.M)
    return (int(m.group(1)), float(m.group(2))) if m else (0, 0.0)


def run(args, level, ranks, solver):
    out = os.path.join(args.work, f"out-{level}-{ranks}-{solver}")
    os.makedirs(out, exist_ok=True)
    opts = ["-solid_mesh", mesh(args.work, level), "-solid_fixed", "inlet_ring,outlet_ring", "-solid_pressure", "16000",
            "-solid_pressure_group", "inner", "-time_dt", "1e-3", "-time_steps", str(args.steps), "-solid_energy", "false",
            "-output", out, "-log_view", "-memory_view", "-solid_ksp_converged_reason"]
    if solver == "lu":
        opts += ["-solid_lu_max_size", "1000000000"]
    cmd = [os.path.join(ROOT, "tests", "run-mpi"), "-np", str(ranks), os.path.join(args.build, "bin", "solid_run"), *opts,
           *args.extra]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True)
    wall = time.time() - t0
    if p.returncode != 0:
        print(" ".join(cmd) + "\n" + p.stdout[-3000:] + p.stderr[-3000:], file=sys.stderr)
        return None
    log = p.stdout
    lines = [l.split(",") for l in open(os.path.join(out, "solid.csv")).read().split("\n") if l.strip()]
    rows, col = lines[1:], lines[0].index("elapsed_seconds")  # since the time loop began
    secs = [float(r[col]) for r in rows]
    step_times = [b - a for a, b in zip([0.0] + secs[:-1], secs)]
    newton = [int(float(r[3])) for r in rows]
    lin = [int(x) for x in re.findall(r"Linear solid_ solve converged due to \w+ iterations (\d+)", log)]
    mem = re.search(r"Maximum \(over computational time\) process memory:\s+total\s+([\d.e+-]+)\s+max\s+([\d.e+-]+)", log)
    n_asm, t_asm = event(log, "SolidAssemble")
    n_sol, t_sol = event(log, "SolidSolve")
    return {
        "level": level, "ranks": ranks, "solver": solver, "newton": newton, "step_s": step_times,
        "per_newton_s": sum(step_times) / max(sum(newton), 1), "lin_mean": sum(lin) / len(lin) if lin else 0,
        "lin_max": max(lin) if lin else 0, "assemble_s": t_asm / max(n_asm, 1), "solve_s": t_sol / max(n_sol, 1),
        "mem_max_mb": float(mem.group(2)) / 1e6 if mem else 0, "mem_total_mb": float(mem.group(1)) / 1e6 if mem else 0,
        "wall_s": wall, "unknowns": 3 * (LEVELS[level][0] + 1) * LEVELS[level][1] * (LEVELS[level][2] - 1),
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--build", default=os.path.join(ROOT, "build"))
    ap.add_argument("--work", default="/tmp/fsi-bench-solid")
    ap.add_argument("--levels", default="1,2,3")
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--steps", type=int, default=2)
    ap.add_argument("--lu-levels", default="1", help="levels also run with MUMPS LU ('' for none)")
    args, args.extra = ap.parse_known_args()
    os.makedirs(args.work, exist_ok=True)
    levels = [int(x) for x in args.levels.split(",") if x]
    lu_levels = [int(x) for x in args.lu_levels.split(",") if x]
    print(f"# {time.strftime('%Y-%m-%d %H:%M')}, {os.uname().nodename}, {os.cpu_count()} cores, "
          f"load {os.getloadavg()[0]:.1f}; {args.steps} steps of the 16 kPa tube from rest")
    print("| level | nodes | unknowns | ranks | solver | Newton its per step | linear its mean (max) | assembly (R or K) "
          "| solve | per Newton it | per step | memory per rank (max) |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for level in levels:
        nr, nt, nz = LEVELS[level]
        for solver in ["amg"] + (["lu"] if level in lu_levels else []):
            for ranks in [int(x) for x in args.ranks.split(",")]:
                r = run(args, level, ranks, solver)
                if not r:
                    print(f"| {level} | | | {ranks} | {solver} | failed |")
                    continue
                lin = f"{r['lin_mean']:.0f} ({r['lin_max']})" if solver == "amg" else "direct"
                steps = " / ".join(f"{t:.1f}" for t in r["step_s"])
                print(f"| {level} | {(nr + 1) * nt * (nz + 1)} | {r['unknowns']} | {ranks} | {solver} | "
                      f"{' / '.join(map(str, r['newton']))} | {lin} | {r['assemble_s']:.2f} s | {r['solve_s']:.2f} s | "
                      f"{r['per_newton_s']:.2f} s | {steps} s | {r['mem_max_mb']:.0f} MB |", flush=True)


if __name__ == "__main__":
    main()
