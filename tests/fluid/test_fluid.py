"""fsi-fluid verification cases through fsirun: Poiseuille, Womersley, Windkessel steady limits and
the ICA waveform into an RC outlet, moving meshes (radial wall, uniform flow on moving interior nodes),
1 vs 2 ranks, bad input, two Windkessel outlets on a Y (bifurcation: the parallel-RC split, continued
runs). Meshes are generated at test time from the cases' .geo scripts with gmsh (the case files name
them; the test passes -fluid_mesh). Usage: test_fluid.py TEST"""
import json
import math
import os
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import BIN, ICA_PERIOD, case, check, check_outflow_volume, fail, fsirun, ica_waveform, write_case  # noqa: E402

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
    # the inlet's mean pressure over a zero-traction outlet: the whole pipe's drop, 8 mu Q L / (pi R^4) = 9.6 Pa
    # (the profile is developed from the inlet on, so no entrance loss is added). Measured -3.6% on these
    # 0.3-mm layers, -1.35% on 0.15-mm ones: part the slope's error (0.68% in size), part the first layer of elements at the
    # velocity-Dirichlet inlet, where the stabilised equal-order pressure stays flat (fluid/README.md)
    dp = 8 * 4e-3 * 1.2566370614359172e-6 * 12e-3 / (math.pi * 2e-3 ** 4)
    check(abs(s["inlet_pressure"] / dp - 1) < 0.05 and abs(s["outlet_pressure"]) < 0.01 * dp,
          f"inlet pressure {s['inlet_pressure']:.4f} Pa within 5% of the drop {dp:.4f} Pa ({100 * (s['inlet_pressure'] / dp - 1):+.1f}%; outlet {s['outlet_pressure']:.2e} Pa)")
    # max_wss_pa is over every wall node off the rims, end effects included: report it only
    print(f"max WSS {s['max_wss_pa']:.4f} Pa (Poiseuille 0.16 Pa; the inlet corner adds its own shear)")
    # tetrahedra (1498 nodes): the recovered-gradient WSS (fluid/README.md), measured 6.4% max and 2.6%
    # RMS; the consistent-flux traction gave 27% and 6.8% on this mesh. The 2% is met on
    # hexahedra only: on tetrahedra the P1 solution's own error near the wall sets the figure (with the
    # analytic field at the nodes the recovery is exact to 1e-4). Bounds: the figures plus ~30%.
    r = fsirun(case("poiseuille", "poiseuille.yaml"), "-fluid_mesh", gmsh(PIPE_GEO, hex=0, n=6))
    ok(r, "Poiseuille on tetrahedra")
    s = r.summary
    print({k: s[k] for k in s if "error" in k})
    check(s["wss_error_rel"] < 0.085, f"tetrahedra: WSS max error {100 * s['wss_error_rel']:.2f}% < 8.5% (the consistent flux: 27%)")
    check(s["wss_error_rms_rel"] < 0.035, f"tetrahedra: WSS RMS error {100 * s['wss_error_rms_rel']:.2f}% < 3.5%")
    check(s["velocity_error_rel"] < 0.015, f"tetrahedra: velocity within 1.5% of the parabola ({100 * s['velocity_error_rel']:.2f}%)")


Q = 1.2566370614359172e-6


def coarse_pipe():
    return gmsh(PIPE_GEO, hex=1, n=4, nr=2, nz=12)


def windkessel():
    mesh = coarse_pipe()
    wk = case("windkessel", "windkessel.yaml")
    r = fsirun(wk, "-fluid_mesh", mesh)
    ok(r, "RC outlet")
    s = r.summary
    p_ref = Q * 3.3e9
    check(abs(s["outlet_pressure"] / p_ref - 1) < 1e-5, f"RC: outlet pressure {s['outlet_pressure']:.4f} Pa -> Q R = {p_ref:.4f} Pa")
    check(s["fluid_newton_iterations_mean"] <= 3, f"the implicit outlet keeps Newton at {s['fluid_newton_iterations_mean']} iterations per slab with R = 3.3e9 Pa s/m^3")
    r = fsirun(wk, "-fluid_mesh", mesh, "-fluid_outlet_model", "rcr", "-fluid_outlet_proximal_resistance", "1.0e9",
               "-fluid_outlet_distal_resistance", "2.3e9", "-fluid_outlet_distal_pressure", "1000", "-fluid_outlet_resistance", "0",
               "-time_steps", "14")
    ok(r, "RCR outlet")
    s = r.summary
    p_ref = 1000 + Q * 3.3e9
    check(abs(s["outlet_pressure"] / p_ref - 1) < 1e-5, f"RCR: outlet pressure {s['outlet_pressure']:.4f} Pa -> p_d + Q (R_p + R_d) = {p_ref:.4f} Pa")


def rc_trapezoidal(q, R, C, dt):
    """The pressures of an RC element (C dp/dt = Q - p / R) fed by the flows q (one per step), from
    p = 0 and Q = 0, by the trapezoidal rule of fluid/windkessel.h."""
    p, pc, qp = [], 0.0, 0.0
    for qn in q:
        pc = (C * pc / dt + 0.5 * (qn + qp) - 0.5 * pc / R) / (C / dt + 0.5 / R)
        p.append(pc)
        qp = qn
    return p


def rel_dev(a, b, keys):
    """The largest relative difference of the columns keys between the CSV rows a and b, row by row."""
    return max(abs(float(y[k]) / float(x[k]) - 1) for x, y in zip(a, b) for k in keys)


def bifurcation():
    """Two Windkessel outlets on a Y (cases/bifurcation/two-outlets.yaml): each outlet keeps its own
    R, C and state, the flow splits as two RC elements in parallel, and a run continued from its
    state file on 2 ranks carries both outlets' states."""
    mesh = gmsh(case("bifurcation", "bifurcation.geo"), lc=0.8e-3)
    yaml = case("bifurcation", "two-outlets.yaml")
    tight = ("-fluid_mesh", mesh, "-fluid_snes_rtol", "1e-10", "-fluid_snes_atol", "1e-20", "-fluid_ksp_rtol", "1e-12")
    r = fsirun(yaml, *tight)
    ok(r, "two RC outlets")
    rows = r.csv("fluid.csv")
    R, C, dt, Q = (4.0e9, 8.0e9), (2.0e-12, 8.0e-12), 0.01, 4.0e-6
    t = [float(x["time"]) for x in rows]
    q = [[float(x[f"outlet_{i}_flow"]) for x in rows] for i in (1, 2)]
    p = [[float(x[f"outlet_{i}_pressure"]) for x in rows] for i in (1, 2)]
    qin = [float(x["inlet_flow"]) for x in rows]
    check(len(rows) == 20 and all(k in r.summary for k in ("outlet_1_flow", "outlet_1_pressure", "outlet_2_flow", "outlet_2_pressure")),
          "20 steps; fluid.csv and summary.json have a flow and a pressure per outlet")
    # rigid walls, incompressible: what flows in flows out, at every step (Newton to 1e-10)
    dm = max(abs(a + b - c) / Q for a, b, c in zip(q[0], q[1], qin))
    check(dm < 1e-7, f"outflow 1 + outflow 2 = inflow at every step to {dm:.1e} of Q")
    # each outlet's pressure is its own RC element's (the trapezoidal rule of windkessel.h) fed by its
    # own recorded flow, from p = 0 and Q = 0: a mixed-up R, C or state of the other outlet is off by
    # tens of percent; fluid.csv's 10 digits bound the agreement
    for i in range(2):
        err = max(abs(a - b) / abs(p[i][-1]) for a, b in zip(rc_trapezoidal(q[i], R[i], C[i], dt), p[i]))
        check(err < 1e-8, f"outlet_{i + 1}: its pressure is its own RC element's (R {R[i]:.1e}, C {C[i]:.1e}) under its own flow, to {err:.1e}")
    # the physics: two RC elements in parallel under one pressure, (C1 + C2) dp/dt = Q - p (1/R1 + 1/R2),
    # Q_i = p / R_i + C_i dp/dt, integrated with the same rule. The daughters' own resistance (1.75-3.5%
    # of R_i: the outlet pressures differ by 1.7%) is left out, so 3%; from t = 0.05 s (two R_eq C_eq, after
    # the trapezoidal rule's start-up oscillation of the jump in Q)
    pm, worst = 0.0, 0.0
    for n, pn in enumerate(rc_trapezoidal(qin, R[0] * R[1] / (R[0] + R[1]), C[0] + C[1], dt)):  # the pair as one RC element
        dpdt = (pn - pm) / dt
        if t[n] >= 0.05 - 1e-9:
            for i in range(2):
                worst = max(worst, abs(pn / R[i] + C[i] * dpdt - q[i][n]) / Q)
        if abs(t[n] - 0.02) < 1e-9:
            early = (q[1][n] / q[0][n], (pn / R[1] + C[1] * dpdt) / (pn / R[0] + C[0] * dpdt))
        pm = pn
    check(worst < 0.03, f"from t = 0.05 s each outlet's flow is the parallel RC model's within {100 * worst:.2f}% of Q (bound 3%)")
    check(early[0] > 1.5 and early[1] > 1.5, f"at t = 0.02 s the compliant outlet_2 takes more flow despite its double R: Q2/Q1 = {early[0]:.2f} (model {early[1]:.2f})")
    split = q[0][-1] / q[1][-1]
    check(abs(split / (R[1] / R[0]) - 1) < 0.03, f"at the end outlet_1 takes {split:.4f} times outlet_2's flow, R2/R1 = 2 within 3% (the daughters' own resistance)")
    check(p[0][-1] < p[1][-1], f"the branch with twice the flow loses more pressure: p1 {p[0][-1]:.1f} < p2 {p[1][-1]:.1f} Pa")
    # continued from its state file after 10 steps, on 2 ranks: steps 11-20 as the whole run's
    b = fsirun(yaml, *tight, "-time_steps", "10")
    ok(b, "the first 10 steps")
    c = fsirun(yaml, *tight, "-time_steps", "10", "-fluid_initial", "file", "-fluid_initial_file", os.path.join(b.outdir, "fluid-state.h5"),
               "-launch_fluid_ranks", "2")
    ok(c, "10 more from its fluid-state.h5 on 2 ranks")
    rc = c.csv("fluid.csv")
    dev = rel_dev(rows[10:], rc, [f"outlet_{i}_{k}" for i in (1, 2) for k in ("flow", "pressure")])
    check(len(rc) == 10 and all(abs(float(y["time"]) - float(x["time"])) < 1e-12 for x, y in zip(rows[10:], rc)) and dev < 1e-7,
          f"the continued run's steps are the whole run's 11-20, both outlets' flow and pressure to {dev:.1e} (its inflow is not ramped again)")
    check("step 1/10 t = 0.11 s" in c.out, "its progress line gives the physical time (step 1/10 t = 0.11 s: the state file's clock)")
    # continued in the middle of the inflow's ramp (0.05 s here, from the state at 0.03 s): the ramp goes on
    # from the first run's start, as in the uninterrupted run
    ramp = ("-fluid_inlet_ramp_time", "0.05")
    a = fsirun(yaml, *tight, *ramp, "-time_steps", "6")
    b = fsirun(yaml, *tight, *ramp, "-time_steps", "3")
    ok(a, "6 steps with a 0.05 s ramp")
    ok(b, "its first 3")
    c = fsirun(yaml, *tight, *ramp, "-time_steps", "3", "-fluid_initial", "file", "-fluid_initial_file", os.path.join(b.outdir, "fluid-state.h5"))
    ok(c, "3 more from the state at 0.03 s")
    ra, rc = a.csv("fluid.csv"), c.csv("fluid.csv")
    dev = rel_dev(ra[3:], rc, ("inlet_flow", "outlet_1_flow", "outlet_2_pressure"))
    check(len(rc) == 3 and dev < 1e-7 and float(ra[3]["inlet_flow"]) < 0.95 * Q,
          f"mid-ramp (inflow {float(ra[3]['inlet_flow']) / Q:.3f} Q at 0.04 s): the continued run's inflow and outlets are the uninterrupted run's to {dev:.1e}")
    # the same state on another clock (fluid_start_time 10.03 s): the ramp moves with it (this steady inflow
    # has no waveform, so nothing else depends on the time)
    c = fsirun(yaml, *tight, *ramp, "-time_steps", "3", "-fluid_initial", "file", "-fluid_initial_file", os.path.join(b.outdir, "fluid-state.h5"),
               "-fluid_start_time", "10.03")
    ok(c, "3 more from the same state, its clock at 10.03 s")
    rc = c.csv("fluid.csv")
    dev = rel_dev(ra[3:], rc, ("inlet_flow", "outlet_1_flow", "outlet_2_pressure"))
    check(len(rc) == 3 and abs(float(rc[0]["time"]) - 10.04) < 1e-9 and dev < 1e-7,
          f"on a clock started at 10.03 s the ramp goes on as it was (steps at {rc[0]['time']} s ...; to {dev:.1e})")


def read_velocity(run):
    rows = run.csv("fluid-velocity.csv")
    return {int(r["gid"]): [float(r[k]) for k in ("ux", "uy", "uz")] for r in rows}


def ranks():
    mesh = coarse_pipe()
    wk = case("windkessel", "windkessel.yaml")
    opts = ("-fluid_mesh", mesh, "-fluid_write_velocity_csv", "true", "-fluid_snes_rtol", "1e-10", "-fluid_snes_atol", "1e-20",
            "-fluid_ksp_rtol", "1e-11", "-fluid_inlet_type", "womersley", "-fluid_inlet_waveform_file", case("womersley", "ica-flow-fourier.txt"),
            "-time_dt", "0.005")
    r1 = fsirun(wk, *opts)
    r2 = fsirun(wk, *opts, "-launch_fluid_ranks", "2")
    ok(r1, "1 rank")
    ok(r2, "2 ranks")
    check(r2.summary["fluid_ranks"] == 2, "the second run has 2 fluid ranks")
    u1, u2 = read_velocity(r1), read_velocity(r2)
    check(len(u1) == len(u2) == r1.summary["fluid_nodes"], f"both runs report all {len(u1)} nodes")
    num = sum((a - b) ** 2 for g in u1 for a, b in zip(u1[g], u2[g])) ** 0.5
    den = sum(a * a for g in u1 for a in u1[g]) ** 0.5
    check(num / den < 1e-8, f"velocity after 10 steps on 1 and 2 ranks agrees: relative difference {num / den:.2e} < 1e-8")


def bad_input():
    mesh = coarse_pipe()
    wk = case("windkessel", "windkessel.yaml")
    bad_wave = os.path.join(tempfile.mkdtemp(prefix="fsiwave-"), "broken.txt")
    with open(bad_wave, "w") as f:
        f.write("# Period T = 1 s\n1 0.1 0.2\n2 zero 0.1\n")
    # an inverted element: the first hexahedron of the mesh file with its bottom and top faces swapped
    # (a valid topology, negative volume)
    inverted = os.path.join(tempfile.mkdtemp(prefix="fsimesh-"), "inverted.msh")
    lines = open(mesh).read().split("\n")
    i = lines.index("$Elements") + 2
    while True:
        dim, tag, etype, n = map(int, lines[i].split())
        if etype == 5:
            t = lines[i + 1].split()
            t = t[:1] + t[5:9] + t[1:5]
            lines[i + 1] = " ".join(t)
            break
        i += n + 1
    open(inverted, "w").write("\n".join(lines))
    # a mesh file cut short (PETSc's reader names no file: the message must)
    cut = os.path.join(tempfile.mkdtemp(prefix="fsimesh-"), "cut.msh")
    open(cut, "w").write(open(mesh).read()[:3000])
    cases = [
        (("-fluid_mesh", cut), "reading the mesh file " + cut),
        # the misspelt key, not "R = 0", and the key meant: an outlet's, whose prefix is made at run time
        (("-fluid_outlet_resistence", "3e9"), "unknown key fluid_outlet_resistence on the command line: no part of fsi-fluid uses it; did you mean fluid_outlet_resistance?"),
        (("-fluid_viscosty", "3e-3"), "unknown key fluid_viscosty on the command line: no part of fsi-fluid uses it; did you mean fluid_viscosity?"),
        (("-fluid_ksp_rtoll", "1e-6"), "did you mean fluid_ksp_rtol?"),  # a PETSc solver key under the prefix
        (("-fluid_outlet_resistance", "0"), "fluid_outlet_resistance = 0. on the command line: must be positive"),
        (("-fluid_ksp_type", "gmress"), "fluid_ksp_type = gmress on the command line: PETSc has no KSP type"),
        (("-fluid_density", "1000 kg"), "fluid_density = 1000 kg on the command line: not a number"),
        (("-fluid_outlets", "outflow"), "outflow"),
        (("-fluid_density", "0"), "fluid_density"),
        (("-fluid_viscosity", "-1"), "fluid_viscosity"),
        (("-time_dt", "0"), "dt"),
        (("-fluid_inlet_type", "womersley", "-fluid_inlet_waveform_file", bad_wave), "broken.txt"),
        (("-fluid_inlet_type", "womersley", "-fluid_inlet_waveform_file", case("womersley", "ica-flow-fourier.txt"), "-fluid_inlet_modes", "25"), "modes"),
        (("-fluid_inlet_type", "womersley"), "waveform_file"),
        (("-fluid_inlet_waveform_file", case("womersley", "ica-flow-fourier.txt"), "-fluid_inlet_samples_file", case("womersley", "ica-flow-samples.csv")), "give one of them"),
        (("-fluid_inlet_samples_file", case("womersley", "ica-flow-samples.csv"), "-fluid_inlet_modes", "30"), "at most 23"),
        (("-fluid_inlet_samples_file", case("womersley", "nothere.csv")), "nothere.csv"),
        (("-fluid_inlet_typo", "1"), "fluid_inlet_typo"),
        (("-fluid_outlet_model", "rcr"), "outlet"),
        # at set-up, before a slab is solved
        (("-fluid_verify", "pipe", "-fluid_inlet_type", "plug"), "fluid_verify = pipe on the command line needs fluid_inlet_type parabolic or womersley"),
    ]
    for opts, word in cases:
        r = fsirun(wk, "-fluid_mesh", mesh, *opts, timeout=60)
        errs = r.error_lines()
        check(r.rc != 0 and len(errs) >= 1 and word in errs[0] and ".c:" not in errs[0],
              f"{' '.join(opts)}: non-zero exit, one error line naming {word!r} (and no place in the source): {errs[:1]}")
        check(not os.path.exists(os.path.join(r.outdir, "fluid-velocity.csv")), "no field output left behind")
    # a misspelt required key: the message that it is missing names the misspelling too
    d = tempfile.mkdtemp(prefix="fsicase-")
    typo = os.path.join(d, "typo.yaml")
    text = open(wk).read()
    check("  mesh: pipe-coarse.msh\n" in text, "the windkessel case names its mesh as this test expects")
    open(typo, "w").write(text.replace("  mesh: pipe-coarse.msh\n", "  mseh: " + mesh + "\n"))
    r = fsirun(typo, timeout=60)
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "key fluid: {mesh: FILE} missing" in errs[0] and "fluid_mseh is given in " + typo + ": a misspelling of fluid_mesh?" in errs[0],
          f"a misspelt mesh key: missing, and the misspelling named: {errs}")
    # keys far from every known one get no guess; several at once, each its own
    r = fsirun(wk, "-fluid_mesh", mesh, "-fluid_zzzz", "1", "-fluid_dencity", "1000", timeout=60)
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "unknown keys fluid_dencity, fluid_zzzz on the command line" in errs[0]
          and errs[0].count("did you mean") == 1 and "did you mean fluid_density for fluid_dencity? " in errs[0] + " ",
          f"two unknown keys: one line, a guess only for the one near a key: {errs}")
    # a mesh in millimetres (R = 2, L = 12): the run goes on, with one note on the units
    mm = gmsh(PIPE_GEO, hex=1, n=4, nr=2, nz=12, R=2, L=12)
    r = fsirun(wk, "-fluid_mesh", mesh, "-time_steps", "1", timeout=60)
    check(r.rc == 0 and "note:" not in r.err, "the pipe in metres: no note on the units")
    r = fsirun(wk, "-fluid_mesh", mm, "-time_steps", "1", timeout=60)
    notes = [l for l in r.err.splitlines() if "note:" in l]
    check(len(notes) == 1 and "is the mesh in millimetres?" in notes[0], f"the pipe in millimetres: one note asks whether the mesh is in millimetres: {notes}")
    check(r.summary and abs(r.summary["inlet_radius_m"] - 2) < 1e-9, f"  ... and summary.json shows the radius the solvers took: inlet_radius_m = {r.summary and r.summary.get('inlet_radius_m')}")
    r = fsirun(wk, "-fluid_mesh", inverted, timeout=60)
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) >= 1 and "inverted" in errs[0], f"inverted element: one error line: {errs[:1]}")
    # a level smoother of the user's own is no bad input: the code's ILU sub-solver defaults must not
    # then be reported as unused keys of the case (they were, before the defaults looked at the choice)
    # (a Krylov smoother: one Richardson step of point-block Jacobi diverges here; FGMRES outside it)
    smoother = ("-fluid_mg_levels_pc_type", "pbjacobi", "-fluid_mg_levels_ksp_type", "gmres", "-fluid_mg_levels_ksp_max_it", "3",
                "-fluid_ksp_type", "fgmres")
    r = fsirun(wk, "-fluid_mesh", mesh, "-time_steps", "1", *smoother, timeout=60)
    check(r.rc == 0 and not r.error_lines(), f"{' '.join(smoother)} runs (exit {r.rc}, {r.error_lines()[:1]})")


def womersley():
    """Womersley flow (cases/womersley), from the analytic field 6 slabs of T/200 before peak systole
    (t = 0.1085 s) and before end diastole (t = 0.938 s), on hexahedra (2057 nodes) and on layered
    tetrahedra (pipe.geo hex 2: the structured O-grid triangulated and extruded, 3553 nodes), both with
    the consistent-flux WSS; then the unstructured tetrahedra (3157 nodes, the recovered-gradient WSS)
    at peak systole as a regression guard (fluid/README.md, "Wall shear stress"). Velocity: L2 over the
    middle of the pipe (2R from the ends) at each step from verify_start, over the centreline velocity.
    WSS: the worst wall node there."""
    wom = case("womersley", "womersley.yaml")
    times = (("peak systole (t = 0.1085 s)", ()), ("end diastole (t = 0.938 s)", ("-fluid_start_time", "0.9095", "-fluid_verify_start", "0.92")))
    # the figures, velocity within 3% of the peak and WSS within 5%, on hexahedra (measured
    # 1.20% / 1.16% and 0.69% / 4.03% max) and on layered tetrahedra (measured 0.60% / 0.61% and
    # 1.25% / 2.58% max, 0.72% / 1.97% RMS, fluid/README.md)
    meshes = (("hexahedra", gmsh(PIPE_GEO, hex=1, n=6, nr=3, nz=16), ()),
              ("layered tetrahedra", gmsh(PIPE_GEO, hex=2, n=8, nr=4, nz=16), ("-fluid_wss_method", "flux")))
    runs = {}
    for kind, mesh, extra in meshes:
        for name, opts in times:
            r = runs[kind, name] = fsirun(wom, "-fluid_mesh", mesh, *extra, *opts)
            ok(r, f"Womersley on {kind}, {name}")
            s = r.summary
            check(s["velocity_error_rel"] < 0.03, f"{kind}, {name}: velocity at mid-length within 3% of the peak ({100 * s['velocity_error_rel']:.2f}%)")
            check(s["wss_error_rel"] < 0.05, f"{kind}, {name}: WSS within 5% of Womersley's ({100 * s['wss_error_rel']:.2f}% max over the wall nodes, {100 * s['wss_error_rms_rel']:.2f}% RMS)")
            # the force the coupler gets (the slab mean of the consistent reaction): its axial total over the
            # wall's area is Womersley's WSS at mid-slab (measured on hexahedra 0.47% at peak systole, 3.7% at
            # end diastole, where the WSS is small; 0.15% on the systolic upstroke)
            check(s["wall_force_error_rel"] < 0.05, f"{kind}, {name}: the coupler's wall force within 5% of Womersley's WSS times the area ({100 * s['wall_force_error_rel']:.2f}%)")
            # the axial gradient of the slab-mean pressure against Womersley's at mid-slab: measured 4.2% / 12.5%
            # (hexahedra) and 2.0% / 7.8% (layered tetrahedra) at peak systole / end diastole, where the gradient
            # is small and passes through zero; the t_{n+1}^- level alone gave 18% and 430% (fluid/README.md)
            bound = 0.06 if "systole" in name else 0.16
            check(s["pressure_drop_error_rel"] < bound, f"{kind}, {name}: the pressure gradient within {100 * bound:.0f}% of Womersley's ({100 * s['pressure_drop_error_rel']:.2f}%)")
    inflow_samples(wom, meshes[0][1], runs["hexahedra", times[0][0]])
    # unstructured tetrahedra: the velocity is within the 3%, the WSS is not within 5% at this
    # size (measured 12.0% max / 5.4% RMS at peak systole, 20.5% / 14.0% at end diastole): the error is
    # the P1 solution's on irregular near-wall elements (the recovery fed the analytic field at these
    # nodes gives 2.3% / 2.0%; neither the exact viscous term in the stabilisation nor dt T/400-T/100
    # change it, fluid/README.md). The bounds are the peak-systole figures with about 30% of headroom,
    # so that a regression of the recovery fails (the consistent flux of the same run: 100% / 28%).
    r = fsirun(wom, "-fluid_mesh", gmsh(PIPE_GEO, hex=0, n=8))
    ok(r, "Womersley on unstructured tetrahedra, peak systole")
    s = r.summary
    check(s["velocity_error_rel"] < 0.03, f"unstructured tetrahedra, peak systole: velocity within 3% of the peak ({100 * s['velocity_error_rel']:.2f}%)")
    check(s["wss_error_rel"] < 0.16, f"unstructured tetrahedra, peak systole: WSS max error {100 * s['wss_error_rel']:.2f}% < 16% (regression guard; 5% is met on layered tetrahedra)")
    check(s["wss_error_rms_rel"] < 0.07, f"unstructured tetrahedra, peak systole: WSS RMS error {100 * s['wss_error_rms_rel']:.2f}% < 7%")


def ica_samples(path, n, mean_ml_s):
    """Writes n uniform samples of one cycle of the ICA waveform at mean_ml_s mL/s, as a measured
    curve would come (a header, mL/s, commas)."""
    import math
    w = 2 * math.pi / ICA_PERIOD
    with open(path, "w") as f:
        f.write(f"# {n} uniform samples of one cycle of ica-flow-fourier.txt at a mean of {mean_ml_s} mL/s, as a measured\n"
                "# curve would come (written by ica_samples in tests/fluid/test_fluid.py; the format of\n"
                "# fluid: {inlet: {samples_file: FILE}}, fluid/README.md)\n"
                f"# Period T = {ICA_PERIOD} s\n# flow unit: mL/s\ntime_s,flow_ml_s\n")
        for i in range(n):
            t = i * ICA_PERIOD / n
            q = 1 + sum(a * math.cos(k * w * t) + b * math.sin(k * w * t) for k, a, b in ica_waveform())
            f.write(f"{t:.12f},{mean_ml_s * q:.12f}\n")


def inflow_samples(wom, mesh, ref):
    """cases/womersley/womersley-samples.yaml: the Womersley case with its inflow given as 48 samples
    of the cycle in mL/s (inlet: {samples_file: ica-flow-samples.csv}, no flow key) instead of the
    Fourier series and Q_mean. The fit (20 modes, exact for a 20-mode series on 48 uniform samples,
    fluid/waveform.h) and its mean give the same inflow, so the run equals the Fourier run to the
    summary's digits. The committed samples are what ica_samples writes. ref: the Fourier run of wom on
    mesh (womersley's first)."""
    d = tempfile.mkdtemp(prefix="fsisamples-")
    samples = os.path.join(d, "flow.csv")
    ica_samples(samples, 48, 4.0)
    check(open(samples).read() == open(case("womersley", "ica-flow-samples.csv")).read(),
          "cases/womersley/ica-flow-samples.csv is the ICA waveform's 48 samples at 4 mL/s")
    text = open(case("womersley", "womersley-samples.yaml")).read()
    check("samples_file: ica-flow-samples.csv" in text and "flow:" not in text, "the samples case has the samples and no flow key")
    r = fsirun(case("womersley", "womersley-samples.yaml"), "-fluid_mesh", mesh)
    ok(ref, "Womersley from the Fourier series")
    ok(r, "Womersley from 48 samples in mL/s")
    line = [l for l in r.out.splitlines() if "inflow from 48 samples" in l]
    check(len(line) == 1 and "20 Fourier modes (the spacing supports 23)" in line[0], f"the set-up says how the samples were fitted: {line[:1]}")
    s, s0 = r.summary, ref.summary
    check(abs(s["inlet_flow_mean"] / 4e-6 - 1) < 1e-11, f"the samples' mean, 4 mL/s, is the inflow's Q_mean ({s['inlet_flow_mean']:.12e} m^3/s)")
    check(s["inlet_waveform_modes"] == 20 and s["inlet_waveform_fit_max_deviation_rel"] < 1e-10,
          f"20 modes through every sample ({s['inlet_waveform_fit_max_deviation_rel']:.1e} of the mean)")
    keys = ("inlet_flow", "outlet_flow", "velocity_error_rel", "wss_error_rel", "max_wss_pa")
    dev = rel_dev([s0], [s], keys)
    check(dev < 1e-9, f"the run from the samples equals the run from the series: {', '.join(keys)} within {dev:.1e}")
    dp = abs(s["outlet_pressure"] - s0["outlet_pressure"]) / abs(s0["outlet_pressure"])
    check(dp < 1e-7, f"  ... and the outlet pressure ({dp:.1e})")
    # the Fourier case with its inflow swapped on the command line (an empty value unsets a key)
    r = fsirun(wom, "-fluid_mesh", mesh, "-fluid_inlet_waveform_file", "", "-fluid_inlet_samples_file", case("womersley", "ica-flow-samples.csv"))
    ok(r, "womersley.yaml with -fluid_inlet_waveform_file '' -fluid_inlet_samples_file ica-flow-samples.csv")
    dev = rel_dev([s0], [r.summary], keys)
    check(dev < 1e-9 and "inflow from 48 samples" in r.out, f"  ... runs from the samples (with the case's flow as the mean): the same run ({dev:.1e})")
    # the mean from the samples needs their unit, and a positive sign (one line each, naming the file)
    src = open(case("womersley", "ica-flow-samples.csv")).read().splitlines()
    data = [l for l in src if l and not l.startswith("#") and not l.startswith("time")]
    for name, text, word in (("nounit.csv", f"# Period T = {ICA_PERIOD} s\n" + "\n".join(data), "declares no flow unit"),
                             ("negative.csv", f"# Period T = {ICA_PERIOD} s\n# flow unit: mL/s\n" + "\n".join(f"{l.split(',')[0]},-{l.split(',')[1]}" for l in data), "negative")):
        bad = os.path.join(d, name)
        open(bad, "w").write(text + "\n")
        r = fsirun(case("womersley", "womersley-samples.yaml"), "-fluid_mesh", mesh, "-fluid_inlet_samples_file", bad, "-time_steps", "1", timeout=60)
        errs = r.error_lines()
        check(r.rc != 0 and len(errs) == 1 and word in errs[0] and name in errs[0], f"{name}: one error line naming {word!r}: {errs[:1]}")
    # 8 modes of the same samples: a smoother inflow, and the fit says how far it is from them
    r = fsirun(case("womersley", "womersley-samples.yaml"), "-fluid_mesh", mesh, "-fluid_inlet_modes", "8", "-time_steps", "1")
    ok(r, "8 modes of the samples")
    check(0.05 < r.summary["inlet_waveform_fit_max_deviation_rel"] < 0.1,
          f"8 modes miss the samples by {100 * r.summary['inlet_waveform_fit_max_deviation_rel']:.1f}% of the mean (the waveform file's truncation errors: 0.25 with 5 modes, 0.033 with 10)")


def moving():
    import math
    r = fsirun(case("fluid-moving", "radial.yaml"), "-fluid_mesh", coarse_pipe())
    ok(r, "radially moving wall")
    R, L, A, T, dt = 2e-3, 12e-3, 1e-4, 0.1, 0.005
    f = 16 / (2 * math.pi) * math.sin(2 * math.pi / 16)  # area of the mesh's 16-gon over pi R^2

    def volume(t):
        a = A * math.sin(2 * math.pi * t / T)
        return f * math.pi * (R * R * L + 4 * R * a * L / math.pi + a * a * L / 2)

    rows = r.csv("fluid.csv")
    check(len(rows) == 5, "5 steps")
    check_outflow_volume(rows, volume, dt)


def uniform():
    """Geometric conservation: the uniform flow U on a pipe whose interior nodes move arbitrarily
    (cases/fluid-moving/uniform.yaml), hexahedra and tetrahedra. One Newton step is forced per slab
    and solved to round-off, so that the slab's system is solved, not only its residual checked."""
    tight = ("-fluid_snes_force_iteration", "true", "-fluid_snes_rtol", "1e-12", "-fluid_ksp_rtol", "1e-14")
    uni = case("fluid-moving", "uniform.yaml")
    A = 4e-5
    for name, mesh in (("hexahedra", coarse_pipe()), ("tetrahedra", gmsh(PIPE_GEO, hex=0, n=4))):
        r = fsirun(uni, "-fluid_mesh", mesh, *tight)
        ok(r, f"uniform flow, moving interior nodes, {name}")
        s = r.summary
        check(A <= s["max_mesh_displacement_m"] < 2 * A, f"{name}: the interior nodes move (largest displacement {1e6 * s['max_mesh_displacement_m']:.1f} um, amplitude {1e6 * A:.0f} um per component)")
        check(s["fluid_newton_iterations_mean"] >= 1, f"{name}: Newton iterates ({s['fluid_newton_iterations_mean']} per slab)")
        check(s["uniform_flow_deviation_rel"] < 1e-10, f"{name}: max |u - U| / |U| over 5 slabs = {s['uniform_flow_deviation_rel']:.2e} < 1e-10")
        check(s["uniform_flow_pressure_deviation_rel"] < 1e-10, f"{name}: pressure constant, (max p - min p) / (rho U^2) = {s['uniform_flow_pressure_deviation_rel']:.2e} < 1e-10")
    # control: the measure sees a non-uniform flow (the wall 1% slower than the inflow)
    r = fsirun(uni, "-fluid_mesh", coarse_pipe(), "-fluid_wall_velocity", "0,0,0.099", *tight)
    ok(r, "control run")
    check(r.summary["uniform_flow_deviation_rel"] > 1e-3, f"control: a wall at 0.99 U gives deviation {r.summary['uniform_flow_deviation_rel']:.2e}")


MMHG = 133.322387415


def rc_periodic_pressure(t, q_mean=4.0e-6, R=3.4e9, C=2.0e-10, Rp=0.0):
    """The RC Windkessel's periodic pressure under the ICA waveform's 20 harmonics (the formula of
    cases/windkessel/ica-pipe.yaml): p = Q R + sum_k Re(Q (a_k - i b_k) R / (1 + i k w R C) e^{i k w t});
    with Rp the RCR's, Z = Rp + R / (1 + i w R C) (R then the distal resistance)."""
    import cmath
    import math
    w = 2 * math.pi / ICA_PERIOD
    p = q_mean * (Rp + R)
    for k, a, b in ica_waveform():
        p += (q_mean * (a - 1j * b) * (Rp + R / (1 + 1j * k * w * R * C)) * cmath.exp(1j * k * w * t)).real
    return p


def ica_tolerance_slabs(start):
    """The Womersley case and the options of 10 slabs of 0.01 s from t = start on a hexahedral pipe
    (2057 nodes) with Newton to 1e-5 relative and 1e-9 absolute (the ICA case's before 2026-12-24; it now stops at 3e-8 absolute)."""
    mesh = gmsh(PIPE_GEO, hex=1, n=6, nr=3, nz=16)
    return case("womersley", "womersley.yaml"), ("-fluid_mesh", mesh, "-time_dt", "0.01", "-time_steps", "10", "-fluid_start_time", str(start),
                                                 "-fluid_verify", "none", "-fluid_snes_rtol", "1e-5", "-fluid_snes_atol", "1e-9")


def predictor():
    """Newton's initial guess on a new slab (fluid/fluidsolver.c, FluidInitialGuess). The Womersley pipe
    (hexahedra, 2057 nodes) from the analytic field at t = 0.06 s through the systolic upstroke, 10 slabs
    of 0.01 s (the ICA case's step) with Newton to 1e-5 relative and 1e-9
    absolute, the ICA case's before 2026-12-24), once with the constant guess (both levels = u_n^-) and once with the default quadratic
    extrapolation (linear on slabs 2-3, which have a shorter history). The two must give the same slabs
    within what the Newton tolerance leaves: the converged residual is <= 1e-9 against ~1e-7 at the
    start of a slab, so either solution may be off by ~1% of the slab's change, which for the maximum
    WSS (up to 15% per slab here) is ~1e-3 relative (measured 1.3e-4) and for the outlet flow, set by
    the Dirichlet inflow and the mass balance, far less (bound 1e-6, measured 9e-9). The extrapolated
    guess must win on the slabs with a history (measured: all 9) and save Newton steps on slabs 4-10
    (measured 7 against 14): with wrong weights or history its residual would lose to the constant
    guess's and no slab would start from it."""
    wom, common = ica_tolerance_slabs(0.06)
    runs = {p: fsirun(wom, *common, "-fluid_predictor", p) for p in ("constant", "quadratic")}
    for p, r in runs.items():
        ok(r, f"predictor {p}")
    rc, rq = runs["constant"].csv("fluid.csv"), runs["quadratic"].csv("fluid.csv")
    check(len(rc) == len(rq) == 10, f"10 slabs each ({len(rc)}, {len(rq)})")
    for key, tol in (("outlet_flow", 1e-6), ("max_wss_pa", 1e-3)):
        worst = max(abs(float(a[key]) - float(b[key])) / abs(float(a[key])) for a, b in zip(rc, rq))
        check(worst < tol, f"the two guesses give the same slabs: {key} within {worst:.1e} < {tol:g} relative")
    ext = runs["quadratic"].summary["fluid_extrapolated_slabs"]
    check(runs["constant"].summary["fluid_extrapolated_slabs"] == 0, "predictor constant: no slab starts from an extrapolation")
    check(ext >= 8, f"predictor quadratic: {ext:g} of the 9 slabs with a history start from the extrapolation (>= 8)")
    nc = sum(int(x["newton_iterations"]) for x in rc[3:])
    nq = sum(int(x["newton_iterations"]) for x in rq[3:])
    check(nq < nc, f"slabs 4-10: {nq} Newton steps from the extrapolation against {nc} from the constant guess")


def windkessel_ica():
    """One cardiac cycle (40 steps of T/40) of the ICA waveform into a short pipe with the RC outlet of
    cases/ica (R = 3.4e9, C = 2.0e-10), started in the periodic state: 80-120 mmHg after 0.2 s."""
    r = fsirun(case("windkessel", "ica-pipe.yaml"), "-fluid_mesh", coarse_pipe())
    ok(r, "ICA waveform into an RC outlet")
    rows = r.csv("fluid.csv")
    check(len(rows) == 40, "40 steps of T / 40: one cycle")
    t = [float(x["time"]) for x in rows]
    p = [float(x["outlet_pressure"]) for x in rows]
    later = [pi for ti, pi in zip(t, p) if ti >= 0.2]
    lo, hi = min(later) / MMHG, max(later) / MMHG
    print(f"outlet pressure over the cycle: {min(p) / MMHG:.2f} to {max(p) / MMHG:.2f} mmHg; RC formula 85.06 to 114.85 mmHg")
    check(80 <= lo and hi <= 120, f"outlet pressure within 80-120 mmHg from t = 0.2 s: {lo:.2f} to {hi:.2f} mmHg")
    dev = max(abs(pi / rc_periodic_pressure(ti) - 1) for ti, pi in zip(t, p))
    check(dev < 0.03, f"within 3% of the RC model's periodic response at every step ({100 * dev:.2f}% max)")
    p0 = 11525
    check(abs(p[-1] / p0 - 1) < 0.01, f"periodic: p(T) = {p[-1]:.0f} Pa vs p(0) = {p0} Pa ({100 * (p[-1] / p0 - 1):+.2f}%)")
    # the pressure drop from the inlet is taken over the slab at both ends: the Windkessel's pressure is at t_{n+1}
    # (outlet_pressure), its traction linear from t_n's over the slab, so the drop is against their mean
    pin, drop = [float(x["inlet_pressure"]) for x in rows], [float(x["outlet_pressure_drop"]) for x in rows]
    worst = max(abs(drop[k] - (pin[k] - (p[k - 1] + p[k]) / 2)) for k in range(1, len(rows)))
    check(worst < 1e-6 * max(p) and 0 < max(drop) < 0.05 * max(p), f"outlet_pressure_drop = inlet_pressure less the outlet's slab mean "
          f"(within {worst:.1e} Pa; the drop up to {max(drop):.1f} Pa)")
    print(f"{r.seconds:.1f} s for the cycle, {r.summary['fluid_newton_iterations_mean']:.2f} Newton iterations per slab")


def windkessel_tool(case_file, *options, expect_ok=True):
    """Runs build/bin/fsi-windkessel CASE [options] -json FILE; returns (exit code, stdout, stderr, the JSON or None)."""
    out = os.path.join(tempfile.mkdtemp(prefix="fsiwk-"), "wk.json")
    cmd = [os.path.join(BIN, "fsi-windkessel"), case_file, *options, "-json", out]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
    print("$ " + " ".join(cmd) + f"  -> exit {p.returncode}", flush=True)
    if expect_ok and p.returncode != 0:
        fail(f"fsi-windkessel failed: {p.stderr[-1500:]}")
    return p.returncode, p.stdout, p.stderr, (json.load(open(out)) if p.returncode == 0 else None)


def windkessel_tune():
    """tools/windkessel/fsi-windkessel (fluid/wknetwork.c): the outlets' periodic pressure under a case's
    inflow, and R and C for a target range.
    1. The ICA case (one RC outlet): the range and the start value equal the RC formula evaluated here
       independently (rc_periodic_pressure, 20000 samples: its own extremes within ~1e-8), and the
       case's initial_pressure 11525 Pa is that start value (to its 5 digits).
    2. The bifurcation (two RC outlets, R 5.1e9 and 10.2e9, C 1.3333e-10 and 0.6667e-10): in parallel
       one RC of R1 R2 / (R1 + R2) = 3.4e9 and C1 + C2 = 2e-10, the ICA's, so the same range; the
       shares 2/3 and 1/3.
    3. Tuned to 80-120 mmHg and the printed values pasted back (7 digits): the range is 80-120 to
       0.01 mmHg, for RC and for RCR with a tenth of R proximal.
    4. Runs with the tuned RC and RCR (the ICA waveform into a short pipe, one cycle from the tuned
       initial_pressure, cases/windkessel/ica-pipe.yaml): within 3% of the tuned outlet's periodic
       p(t) (the formula evaluated here) at every step (the bound fluid-windkessel_ica holds the run
       to the RC formula; measured 1.8% RC, 1.6% RCR), the first step within 2% of it (measured -1.2%
       and -1.1%: the RCR's initial_pressure is its capacitor's, p - R_p Q; the outlet's pressure
       given there instead starts it at +4.0%), spanning 80-120 mmHg within 2 mmHg, and periodic:
       p(T) within 1% of p(0).
    5. Bad input: one error line each.
    6. Flow shares by the outlets' areas from the mesh (-split area|murray)."""
    import math
    ica = case("ica", "rigid.yaml")
    rc, out, err, j = windkessel_tool(ica)
    print(out)
    ts = [ICA_PERIOD * i / 20000 for i in range(20000)]
    ps = [rc_periodic_pressure(t) for t in ts]
    lo, hi = min(ps), max(ps)
    c = j["case"]
    check(abs(c["p_min_pa"] / lo - 1) < 1e-7 and abs(c["p_max_pa"] / hi - 1) < 1e-7,
          f"ICA: {c['p_min_pa'] / MMHG:.3f} to {c['p_max_pa'] / MMHG:.3f} mmHg, the RC formula's {lo / MMHG:.3f} to {hi / MMHG:.3f}")
    check(abs(c["p_start_pa"] / rc_periodic_pressure(0.0) - 1) < 1e-12, f"ICA: p(0) = {c['p_start_pa']:.3f} Pa is the formula's")
    check(abs(c["p_start_pa"] - 11525) < 0.5, f"  ... and the case's initial_pressure 11525 Pa ({c['p_start_pa']:.2f})")
    check(abs(c["p_mean_pa"] / (4e-6 * 3.4e9) - 1) < 1e-12, f"ICA: the mean is Q_mean R ({c['p_mean_pa']:.2f} Pa)")
    check("85.06 to 114.85 mmHg" in out, "the ICA case's comment figures (85.1-114.8 mmHg) are printed")
    rc, out, err, jb = windkessel_tool(case("bifurcation", "rigid.yaml"))
    print(out)
    dev = max(abs(jb["case"][k] / c[k] - 1) for k in ("p_min_pa", "p_max_pa", "p_mean_pa", "p_start_pa"))
    check(dev < 1e-4, f"bifurcation: its two RC outlets in parallel give the ICA's range ({dev:.1e}; C1 + C2 = 2.0000e-10 to the case's 5 digits)")
    check("mean flow share 66.67%" in out and "mean flow share 33.33%" in out, "bifurcation: shares 2/3 and 1/3")
    # 3. tuning, and the printed values pasted back
    tuned = {}
    for label, extra in (("RC", ()), ("RCR, proximal fraction 0.1", ("-proximal_fraction", "0.1"))):
        rc, out, err, jt = windkessel_tool(ica, "-target", "80,120", *extra)
        t = jt["tuned_outlet"]
        check(abs(jt["tuned"]["p_min_pa"] / MMHG - 80) < 1e-6 and abs(jt["tuned"]["p_max_pa"] / MMHG - 120) < 1e-6, f"{label}: tuned to 80-120 mmHg")
        keys = [l.strip() for l in out.splitlines() if l.startswith("    ") and ":" in l and "R_d C" not in l]
        opts = []
        for l in keys:
            k, v = (x.strip() for x in l.split(":", 1))
            opts += ["-fluid_outlet_" + k, v]
        check(len(opts) >= 8, f"{label}: the printed YAML has the outlet's keys ({' '.join(opts)})")
        if label != "RC":  # pasted over the case's RC block: its resistance key goes
            opts += ["-fluid_outlet_resistance", "0"]
        rc, out2, err, jp = windkessel_tool(ica, *opts)
        lo2, hi2 = jp["case"]["p_min_pa"] / MMHG, jp["case"]["p_max_pa"] / MMHG
        check(abs(lo2 - 80) < 0.01 and abs(hi2 - 120) < 0.01, f"{label}: pasted back, {lo2:.4f} to {hi2:.4f} mmHg")
        tuned[label] = (opts, jt)
    # 4. runs with the tuned outlets: the ICA waveform into a short pipe for one cycle, against the
    # tool's p(t) (RC: the formula here; RCR: the tool's own, through its JSON at the run's times)
    mesh = coarse_pipe()
    for label, (opts, jt) in tuned.items():
        r = fsirun(case("windkessel", "ica-pipe.yaml"), "-fluid_mesh", mesh, *opts)
        ok(r, f"the ICA waveform into the tuned {label} outlet")
        rows = r.csv("fluid.csv")
        p = [float(x["outlet_pressure"]) for x in rows]
        t = jt["tuned_outlet"]
        ref = [rc_periodic_pressure(float(x["time"]), R=t["distal_resistance"], C=t["capacitance"], Rp=t["proximal_resistance"]) for x in rows]
        worst = max(abs(a / b - 1) for a, b in zip(p, ref))
        print(f"{label}: the run spans {min(p) / MMHG:.2f} to {max(p) / MMHG:.2f} mmHg; first step {p[0]:.1f} Pa against {ref[0]:.1f}")
        check(worst < 0.03, f"{label}: the run is within 3% of the tuned outlet's p(t) at every step ({100 * worst:.2f}%)")
        check(abs(p[0] / ref[0] - 1) < 0.02, f"{label}: from the tuned initial_pressure the first step is in the periodic state ({100 * (p[0] / ref[0] - 1):+.2f}%)")
        check(abs(min(p) / MMHG - 80) < 2 and abs(max(p) / MMHG - 120) < 2, f"{label}: the run spans the target within 2 mmHg ({min(p) / MMHG:.2f} to {max(p) / MMHG:.2f})")
        check(abs(p[-1] / jt["tuned"]["p_start_pa"] - 1) < 0.01, f"{label}: periodic, p(T) / p(0) - 1 = {p[-1] / jt['tuned']['p_start_pa'] - 1:+.2%}")
    # 6. shares by the outlets' areas: a Y with daughters of 1.5 and 1.2 mm radius (bifurcation.geo
    # rd2); the mesh's areas are those of inscribed polygons (measured 0.955 and 0.935 of pi r^2), and
    # Murray's law (Q ~ r^3 ~ A^(3/2)) gives 0.661 / 0.339 on circles
    mesh = gmsh(case("bifurcation", "bifurcation.geo"), lc=0.8e-3, rd2=1.2e-3)
    for rule, e in (("murray", 1.5), ("area", 1.0)):
        rc, out, err, ja = windkessel_tool(case("bifurcation", "rigid.yaml"), "-fluid_mesh", mesh, "-target", "80,120", "-split", rule)
        a1, a2 = ja["area_outlet_1"], ja["area_outlet_2"]
        c1, c2 = math.pi * 1.5e-3 ** 2, math.pi * 1.2e-3 ** 2
        check(0.9 < a1 / c1 < 1 and 0.9 < a2 / c2 < 1, f"{rule}: outlet areas {a1:.4e}, {a2:.4e} m^2, {a1 / c1:.3f} and {a2 / c2:.3f} of pi r^2 (polygons)")
        s1 = ja["tuned_outlet_1"]["share"]
        check(abs(s1 - a1 ** e / (a1 ** e + a2 ** e)) < 1e-12, f"{rule}: outlet_1's share {s1:.4f} is A1^{e:g} / (A1^{e:g} + A2^{e:g})")
        exact = 1.5 ** (2 * e) / (1.5 ** (2 * e) + 1.2 ** (2 * e))
        check(abs(s1 / exact - 1) < 0.02, f"{rule}: ... {s1:.4f} against {exact:.4f} on circles (the polygons' 2%)")
        check(abs(ja["tuned"]["p_min_pa"] / MMHG - 80) < 1e-6 and abs(ja["tuned"]["p_max_pa"] / MMHG - 120) < 1e-6, f"{rule}: still 80-120 mmHg")
        r1, r2 = ja["tuned_outlet_1"]["distal_resistance"], ja["tuned_outlet_2"]["distal_resistance"]
        check(abs(r2 / r1 - s1 / (1 - s1)) < 1e-9 * r2 / r1, f"{rule}: R2 / R1 = share1 / share2 ({r2 / r1:.4f})")
    # 5. bad input
    bad = [((ica, "-target", "80"), "two pressures"),
           ((ica, "-target", "80,100,120"), "got 3"),
           ((ica, "-target", "120,80"), "0 < LO < HI"),
           ((ica, "-target", "50,500"), "wider than this inflow"),
           ((ica, "-target", "100,101", "-proximal_fraction", "0.3"), "narrower than the proximal resistance"),
           ((ica, "-split", "1"), "give -target"),
           ((case("bifurcation", "rigid.yaml"), "-target", "80,120", "-split", "1,2,3"), "3 shares for 2 outlets"),
           ((case("bifurcation", "rigid.yaml"), "-target", "80,120", "-split", "1,x"), "area or murray"),
           ((case("bifurcation", "rigid.yaml"), "-target", "80,120", "-split", "1,-1"), "must be positive"),
           ((ica, "-taget", "80,120"), "-taget"),
           ((case("poiseuille", "poiseuille.yaml"),), "no Windkessel outlet"),
           ((case("pulse-tube", "pulse-tube.yaml"),), "traction")]
    for args, word in bad:
        rc, out, err, _ = windkessel_tool(*args, expect_ok=False)
        errs = [l for l in err.splitlines() if l.startswith("error:")]
        check(rc != 0 and len(errs) == 1 and word in errs[0], f"{' '.join(args[1:]) or os.path.basename(args[0])}: one error line naming {word!r}: {errs[:1]}")


def log_count(path, event):
    """The call count of a -log_view event (its first column)."""
    for line in open(path):
        f = line.split()
        if f and f[0] == event:
            return int(f[1])
    fail(f"no event {event} in {path}")


def slab_jacobian_keep():
    """-fluid_slab_jacobian_keep (fluid/fluidsolver.c, FluidFormJacobianPC): a slab's first Newton step
    takes the Jacobian of the slab before when that one was assembled there and its first solve took
    one Newton step (and no kept Jacobian fell short in the 4 slabs before). The Womersley pipe of the
    predictor test, 10 slabs of diastole (from t = 0.5 s: in the systolic upstroke the chord steps fall
    short and it keeps 2 slabs, costing a Newton step each) with Newton to 1e-5 / 1e-9, with and
    without: the same slabs within what the Newton tolerance
    leaves (as in the predictor test: 1e-3 relative for the maximum WSS, 1e-6 for the outlet flow),
    at least 3 slabs kept, and fewer Jacobian assemblies (-log_view event FluidJacobian) in all,
    with at most as many Newton steps more as there were kept slabs (a chord step that falls short
    of the tolerance costs one more step, which assembles)."""
    wom, common = ica_tolerance_slabs(0.5)
    runs, logs = {}, {}
    for flag in ("false", "true"):
        logs[flag] = os.path.join(tempfile.mkdtemp(prefix="fsilog-"), "log.txt")
        runs[flag] = fsirun(wom, *common, "-fluid_slab_jacobian_keep", flag, "-log_view", ":" + logs[flag])
        ok(runs[flag], f"slab_jacobian_keep {flag}")
    a, b = runs["false"].csv("fluid.csv"), runs["true"].csv("fluid.csv")
    check(len(a) == len(b) == 10, f"10 slabs each ({len(a)}, {len(b)})")
    for key, tol in (("outlet_flow", 1e-6), ("max_wss_pa", 1e-3)):
        worst = max(abs(float(x[key]) - float(y[key])) / abs(float(x[key])) for x, y in zip(a, b))
        check(worst < tol, f"the same slabs: {key} within {worst:.1e} < {tol:g} relative")
    kept = runs["true"].summary["fluid_slab_jacobians_kept"]
    ja, jb = log_count(logs["false"], "FluidJacobian"), log_count(logs["true"], "FluidJacobian")
    na, nb = (sum(int(x["newton_iterations"]) for x in rows) for rows in (a, b))
    print(f"kept {kept:g} slabs; Jacobians {ja} and {jb}; Newton steps {na} and {nb}")
    check(kept >= 3, f"at least 3 of the 10 slabs keep the Jacobian ({kept:g})")
    check(jb < ja, f"fewer Jacobian assemblies ({jb} < {ja})")
    check(nb <= na + kept, f"at most one Newton step more per kept slab ({nb} <= {na} + {kept:g})")


TESTS = {f.__name__: f for f in (poiseuille, windkessel, ranks, bad_input, womersley, moving, uniform, windkessel_ica, predictor, slab_jacobian_keep, bifurcation, windkessel_tune)}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_fluid.py " + "|".join(TESTS))
    TESTS[sys.argv[1]]()
