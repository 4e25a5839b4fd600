"""fsi-fluid verification cases through fsirun: Poiseuille, Womersley, Windkessel steady limits,
1 vs 2 ranks, bad input. Meshes are generated at test time from the cases' .geo scripts with gmsh
(the case files name them; the test passes -fluid_mesh). Usage: test_fluid.py TEST"""
import json
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import case, check, fail, fsirun, write_case  # noqa: E402

PIPE_GEO = case("poiseuille", "pipe.geo")


def gmsh(geo, **params):
    """Meshes geo with the given -setnumber parameters into a fresh temporary .msh (format 4.1)."""
    out = os.path.join(tempfile.mkdtemp(prefix="fsimesh-"), "mesh.msh")
    cmd = ["gmsh", "-3", geo, "-format", "msh41", "-o", out]
    for k, v in params.items():
        cmd += ["-setnumber", k, str(v)]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if p.returncode != 0 or not os.path.exists(out):
        fail("gmsh failed: " + " ".join(cmd) + "\n" + p.stdout[-2000:] + p.stderr[-2000:])
    return out


def ok(r, what):
    check(r.rc == 0 and r.summary is not None and r.summary["status"] == "ok", what + ": status ok")


def poiseuille():
    mesh = gmsh(PIPE_GEO, hex=1, n=6, nr=4, nz=40)
    r = fsirun(case("poiseuille", "poiseuille.yaml"), "-fluid_mesh", mesh)
    ok(r, "Poiseuille on hexahedra")
    s = r.summary
    print({k: s[k] for k in s if "error" in k or "iterations" in k or "seconds" in k})
    check(abs(s["inlet_flow"] / 1.2566370614359172e-6 - 1) < 1e-8, f"the inflow is Q ({s['inlet_flow']:.6e})")
    check(abs(s["outlet_flow"] / s["inlet_flow"] - 1) < 1e-6, f"mass is conserved: outflow / inflow - 1 = {s['outlet_flow'] / s['inlet_flow'] - 1:.1e}")
    check(s["wss_error_rel"] < 0.02, f"WSS within 2% of 4 mu Q/(pi R^3) away from the ends ({100 * s['wss_error_rel']:.2f}%)")
    check(s["pressure_drop_error_rel"] < 0.02, f"pressure drop within 2% of 8 mu Q L/(pi R^4) ({100 * s['pressure_drop_error_rel']:.2f}%)")
    check(s["velocity_error_rel"] < 0.01, f"velocity within 1% of the parabola ({100 * s['velocity_error_rel']:.2f}%)")
    # max_wss_pa is over every wall node off the rims, end effects included: report it only
    print(f"max WSS {s['max_wss_pa']:.4f} Pa (Poiseuille 0.16 Pa; the inlet corner adds its own shear)")


TESTS = {f.__name__: f for f in (poiseuille,)}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_fluid.py " + "|".join(TESTS))
    TESTS[sys.argv[1]]()
