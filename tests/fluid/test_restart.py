"""The fluid's state file (fluid/fluidrestart.c): a run continued from fluid-state.h5 gives what the
uninterrupted run gives. This is how cases/ica starts its elastic scene from the rigid wall's
developed flow (the seed's initial condition, section 3.2).

The ICA waveform into the RC outlet of cases/windkessel/ica-pipe.yaml on the coarse hexahedral pipe:
run A does 6 slabs; run B does 3 and writes its state; run C starts from B's state on 2 ranks and does
3 more. C's slabs 1-3 must be A's slabs 4-6: same physical times (the file's time becomes the start
time), and inlet flow, outlet pressure (the Windkessel state travels in the file) and maximum WSS equal
to 1e-7 relative, with as many Newton steps (the file carries the predictor's history, so C's first
slabs start from A's extrapolated guesses). Newton and GMRES run to 1e-10 relative in all three, so the runs differ only by
solver round-off (the 1 vs 2 rank check of test_fluid.py ranks finds 1e-13); 1e-7 leaves room for
that and would still catch a lost Windkessel state (p changes by ~1% per slab here) or a wrong
start time (the waveform changes by ~5% per slab). Bad input: a state of another mesh, a missing file."""
import os
import sys

sys.path.insert(0, os.path.dirname(__file__))
sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import case, check, fail, fsirun  # noqa: E402
from test_fluid import PIPE_GEO, coarse_pipe, gmsh, ok  # noqa: E402

TIGHT = ("-fluid_snes_rtol", "1e-10", "-fluid_snes_atol", "1e-20", "-fluid_ksp_rtol", "1e-12")


def main():
    mesh = coarse_pipe()
    wk = case("windkessel", "ica-pipe.yaml")
    a = fsirun(wk, "-fluid_mesh", mesh, "-time_steps", "6", *TIGHT)
    b = fsirun(wk, "-fluid_mesh", mesh, "-time_steps", "3", *TIGHT)
    ok(a, "run A, 6 slabs")
    ok(b, "run B, 3 slabs")
    state = os.path.join(b.outdir, "fluid-state.h5")
    check(os.path.exists(state), "run B wrote fluid-state.h5")
    c = fsirun(wk, "-fluid_mesh", mesh, "-time_steps", "3", "-fluid_initial", "file", "-fluid_initial_file", state,
               "-launch_fluid_ranks", "2", *TIGHT)
    ok(c, "run C, 3 slabs from B's state on 2 ranks")
    ra, rc = a.csv("fluid.csv")[3:], c.csv("fluid.csv")
    check(len(rc) == 3, "run C did 3 slabs")
    for x, y in zip(ra, rc):
        ta, tc = float(x["time"]), float(y["time"])
        check(abs(ta - tc) < 1e-12, f"C's slab ends at t = {tc:.6f} s, A's at {ta:.6f} s")
        for key in ("inlet_flow", "outlet_pressure", "max_wss_pa"):
            va, vc = float(x[key]), float(y[key])
            rel = abs(vc - va) / abs(va)
            check(rel < 1e-7, f"t = {tc:.4f} s {key}: continued {vc:.9e}, uninterrupted {va:.9e} (relative {rel:.1e} < 1e-7)")
        # the state carries Newton's initial-guess history (the predictor): C's slabs start from A's
        # guesses, so Newton takes as many steps (from the constant guess C's first slab took 1-2 more)
        check(x["newton_iterations"] == y["newton_iterations"],
              f"t = {tc:.4f} s: Newton steps continued {y['newton_iterations']}, uninterrupted {x['newton_iterations']}")
    check(c.summary.get("fluid_extrapolated_slabs") == 3, "run C: all 3 slabs from the extrapolated guess "
          f"(the predictor's history from the state file), {c.summary.get('fluid_extrapolated_slabs')}")
    other = gmsh(PIPE_GEO, hex=1, n=4, nr=2, nz=10)
    d = fsirun(wk, "-fluid_mesh", other, "-time_steps", "1", "-fluid_initial", "file", "-fluid_initial_file", state)
    lines = d.error_lines()
    check(d.rc != 0 and len(lines) == 1 and "nodes" in lines[0] and "fluid-state.h5" in lines[0],
          f"a state of another mesh: one line naming the file and the node counts ({lines})")
    e = fsirun(wk, "-fluid_mesh", mesh, "-time_steps", "1", "-fluid_initial", "file", "-fluid_initial_file", state + ".missing")
    lines = e.error_lines()
    check(e.rc != 0 and len(lines) == 1 and ".missing" in lines[0], f"a missing state file: one line naming it ({lines})")
    e = fsirun(wk, "-fluid_mesh", mesh, "-time_steps", "1", "-fluid_initial", "file")
    lines = e.error_lines()
    check(e.rc != 0 and len(lines) == 1 and "initial_file" in lines[0], f"initial: file without the file: one line ({lines})")


if __name__ == "__main__":
    if len(sys.argv) != 1:
        fail("usage: test_restart.py")
    main()
