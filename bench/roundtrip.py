#!/usr/bin/env python3
"""Benchmark (not a test): the cost of the coupling itself.

1. Round trip through the coupler for 1K, 10K and 100K interface nodes: the toy scene
   (tests/spine/toy.c: fluid and solid do almost nothing) with a scalar field each way; one block
   iteration is coupler -> fluid -> coupler -> solid -> coupler, so its time is the round trip.
2. The coupler's share of a step of the 1D tube (cases/tube1d): its own CPU time in the time loop
   (packing, convergence, IQN-ILS) against the wall time.
3. IQN-IMVJ's cost beside IQN-ILS's on the round trip's runs (its Jacobian's update at each step's
   end included).

Usage: python3 bench/roundtrip.py [BUILD_BIN]   (default build/bin). Prints a markdown table."""
import json
import os
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
from machine import cpu_name  # noqa: E402

top = os.path.dirname(os.path.dirname(os.path.abspath(__file__)))
bindir = sys.argv[1] if len(sys.argv) > 1 else os.path.join(top, "build", "bin")


def run(case, *opts):
    out = tempfile.mkdtemp(prefix="fsibench-")
    subprocess.run([os.path.join(bindir, "fsirun"), case, "-output", out, "-cpl_quiet", *opts], check=True, capture_output=True, cwd=out)
    return json.load(open(os.path.join(out, "summary.json")))


print(f"machine: {cpu_name()}, {os.cpu_count()} cores")
print()
print("| interface nodes | iterations | round trip per iteration | IQN-ILS per iteration | IQN-IMVJ per iteration (its iterations) |")
print("|---:|---:|---:|---:|---:|")
toy = os.path.join(top, "cases", "toy", "toy.yaml")
for n in (1000, 10000, 100000):
    s = run(toy, "-fluid_nodes", str(n), "-solid_nodes", str(n), "-time_steps", "20", "-cpl_rtol", "1e-8")
    m = run(toy, "-fluid_nodes", str(n), "-solid_nodes", str(n), "-time_steps", "20", "-cpl_rtol", "1e-8", "-cpl_accel_type", "iqnimvj")
    its = s["coupling_iterations_total"]
    rt = (s["coupler_exchange_seconds"]) / its
    # the acceleration's time (its steps within a step and at a step's end) per iteration
    acc = s["coupler_accel_seconds"] / its
    macc = m["coupler_accel_seconds"] / m["coupling_iterations_total"]
    print(f"| {n} | {its} | {1e3 * rt:.2f} ms | {1e3 * acc:.2f} ms | {1e3 * macc:.2f} ms ({m['coupling_iterations_total']}) |")
print()
tube = os.path.join(top, "cases", "tube1d", "tube1d.yaml")
s = run(tube)
loop_wall = s["wall_seconds"]
own = s["loop_cpu_fraction_coupler"]
print(f"1D tube, 100 steps: {s['coupling_iterations_total']} iterations in {loop_wall:.2f} s "
      f"({1e3 * loop_wall / s['steps']:.1f} ms per step, {1e3 * loop_wall / s['coupling_iterations_total']:.2f} ms per iteration); "
      f"the coupler's own CPU is {100 * own:.0f}% of the loop's wall time, IQN-ILS {1e3 * s['coupler_accel_seconds'] / s['steps']:.2f} ms per step")
