"""Newton on a curved vessel converges quadratically with an exact linear solve (issue 3).

The bent vessel of bent.geo (796 nodes, hexahedra, a 90 degree bend with an oblique outlet), the
features of cases/ica/rigid.yaml: Womersley inflow of the ICA waveform ramped in from rest, an RC
Windkessel outlet (the MATSHELL Newton operator A + dp/dQ b c^T), the exact Jacobian (freeze_tau
false), an exact LU solve of each Newton step. Before h_RGN took its direction from the previous
slab (fluid/stkernel.h), the residual was not smooth in U on curved meshes and Newton lost its
quadratic convergence: measured on this mesh, first slab 1.4e-4 -> 1.1e-10 -> 3.6e-13 -> 2.2e-15
(relative 2.6e-9 after two iterations), second slab relative 1.8e-10 after three. With the fix:
1.4e-4 -> 7.6e-11 -> 6.6e-16 (relative 4.8e-12), second slab 1.9e-13 after three, then round-off
(~2.5e-19, the sum of element terms of 1e-4 at 1e-16 each). The bounds sit a factor ~20 from both.
Usage: test_curved_newton.py (FSI_BIN, FSI_SOURCE from ctest)."""
import os
import re
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import SOURCE, check, fail, fsirun, write_case  # noqa: E402

GEO = os.path.join(SOURCE, "tests", "fluid_kernel", "bent.geo")
WAVEFORM = os.path.join(SOURCE, "cases", "womersley", "ica-flow-fourier.txt")


def mesh():
    out = tempfile.mkdtemp(prefix="fsimesh-")
    cmd = ["gmsh", GEO, "-parse_and_exit", "-setstring", "outdir", out]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    path = os.path.join(out, "bent-fluid.msh")
    if p.returncode != 0 or not os.path.exists(path):
        fail("gmsh failed: " + " ".join(cmd) + "\n" + p.stdout[-2000:] + p.stderr[-2000:])
    return path


CASE = """scene: rigid
time: {{dt: 0.01, steps: 2}}
fluid:
  mesh: {mesh}
  density: 1000
  viscosity: 4.0e-3
  inlet: {{type: womersley, flow: 4.0e-6, waveform_file: {wave}, modes: 20, ramp_time: 0.1}}
  outlets: outlet
  outlet: {{model: rc, resistance: 3.4e9, capacitance: 1.5e-10, initial_pressure: 10906}}
  initial: zero
  freeze_tau: false
  output_interval: 0
  pc_type: lu
  pc_factor_mat_solver_type: mumps
  ksp_rtol: 1.0e-12
  snes_rtol: 1.0e-14
  snes_atol: 1.0e-18
  snes_max_it: 8
  snes_monitor: ""
"""


def main():
    r = fsirun(write_case(CASE.format(mesh=mesh(), wave=WAVEFORM)), timeout=300)
    check(r.rc == 0 and r.summary is not None and r.summary["status"] == "ok", "the bent vessel runs 2 slabs")
    slabs = []
    for line in r.out.splitlines():
        m = re.match(r"\s*(\d+) SNES Function norm (\S+)", line)
        if m:
            if int(m.group(1)) == 0:
                slabs.append([])
            slabs[-1].append(float(m.group(2)))
    check(len(slabs) == 2, f"two Newton histories in the output ({len(slabs)})")
    for k, h in enumerate(slabs):
        print(f"slab {k + 1}: " + " -> ".join(f"{x:.3e}" for x in h))
    rel1 = slabs[0][2] / slabs[0][0] if len(slabs[0]) > 2 else 1.0
    rel2 = slabs[1][3] / slabs[1][0] if len(slabs[1]) > 3 else 1.0
    check(rel1 < 1e-10, f"slab 1 (from rest): |F_2| / |F_0| = {rel1:.2e} < 1e-10 (quadratic; 2.6e-9 before the fix)")
    check(rel2 < 1e-11, f"slab 2: |F_3| / |F_0| = {rel2:.2e} < 1e-11 (quadratic; 1.8e-10 before the fix)")


if __name__ == "__main__":
    main()
