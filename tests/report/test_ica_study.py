"""The seed's study pipeline on the real ICA case (issue 6): cases/ica/study, shortened to fit ctest.

The default case (`bash quickstart run`) is this script on the committed hex-coarse pair, with a
rigid start-up cycle and a whole compared cycle (about 6 minutes on 2 cores, the elastic wall the case file's:
held at its ends only). Here, on the hex-demo pair
(a quarter of the nodes; its report has the same figures and checks): no start-up
(both walls from rest, the inflow ramped in over 0.1 s, the Windkessel started at its periodic
state 11525 Pa as in rigid.yaml) and 0.2 cycles (19 steps of 0.01 s, through the inflow's peak),
rigid and elastic (the elastic wall with the tissue support, --wall tissue: a tethered cylinder, which
check 3 compares with Lame's), then the report. The runs start at time_start = T = 0.951 s (the waveform and the
Windkessel state are periodic, so the flow is that of t = 0; the study itself continues its start-up's
clock this way). Checked:
  1. the study ends with exit 0 and names its report; both runs ok with 19 steps;
  2. the elastic scene's block iterations converge at every step (the coupler's rtol) with IQN-ILS in
     a few iterations (mean <= 4, max <= 8: measured 2-3 / 4 on this case over a whole cycle; plain
     under-relaxation needs tens on this added-mass ratio, so the bound catches a broken acceleration);
  3. the wall moves as the pressure demands: in the straight inlet segment (4 to 8 mm from the inlet:
     more than 1.7 diameters from the fixed inlet ring, where the end's bending layer of length
     sqrt(R h) = 0.9 mm has decayed, and 4 mm before the first bend) the mean radial displacement of
     the interface nodes (their ring's mean shift removed: the vessel also bends as a beam) is Lame's
     thick cylinder with the tissue support (plane strain: the wall's ends are fixed; E, nu of
     elastic.yaml, k of the study's --wall tissue) under the change of the fluid's wall pressure there since the first step (the
     prestress carries the first step's load: no displacement then). Measured: the least-squares
     displacement per pascal 0.9% below Lame's, every step within 0.9% of the largest displacement
     (4.5% above and 4% with the prestress as a constant nodal force, before 2a481d7: the fluid's
     follower force, p/R softer, without the tension's geometric stiffness, p/R stiffer); bounds
     10% each: the segment is 6 diameters of a curved vessel, not an infinite straight tube, the
     section a 12-sided polygon with two elements through the wall;
  4. one clock: every component's CSV and field index (fluid, solid, mesh motion, coupler) runs from
     T + dt to T + 19 dt, so the report finds the elastic wall's sections at peak systole (t = T +
     0.11 s) and gives their area change; the report's figures for both walls are there and finite;
     its TAWSS and OSI at every wall node are the fluid's own (both summed over every step of the run);
  5. the study's checks of issue 6 in report.md (every step ran, outlet pressure in 80-120 mmHg for
     both walls, max_wss_pa / max_displacement_m / coupling_iterations_mean in summary.json) all met,
     the WSS difference file written; a report whose pressure is 125 mmHg fails its check;
  6. an elastic run from a fluid state file of another time than the case's time_start stops at the
     set-up with one line naming time_start (the components' clocks would disagree);
  7. the study on another case folder (--case cases/bifurcation, two outlets), 3 steps each: its
     report's pressure range spans both outlets and its checks are met; --mesh with --case is refused;
  8. the study stopped by SIGTERM in its elastic stage and run again with --resume goes on from the
     stage's last checkpoint, and its report is the uninterrupted study's (resumed);
  9. the case file's wall, the seed's, held at its fixed ends only (the study's default wall, then
     --resume: the rigid stage kept), runs the same 19 steps, and moves as the seed's does (ends_only).
"""
import csv
import json
import math
import os
import re
import shutil
import subprocess
import sys

import h5py
import numpy as np

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import ExitCaught, case, check, lame_supported  # noqa: E402

STEPS = 19
A, H = 2.0e-3, 0.4e-3  # lumen radius, wall thickness (cases/ica/README.md)
E, NU, K = 1.0e6, 0.49, 1.0e7  # cases/ica/elastic.yaml: E, nu; cases/ica/study --wall tissue: the support's k


def case_rtol():
    """The block iterations' tolerance of cases/ica/elastic.yaml (its cpl: rtol)."""
    m = re.search(r"^cpl:\n(?:[ ]+.*\n)*?[ ]+rtol:\s*([0-9.eE+-]+)", open(case("ica", "elastic.yaml")).read(), re.M)
    check(m is not None, "cases/ica/elastic.yaml has a cpl: rtol")
    return float(m.group(1))


RTOL = case_rtol()
P0 = "11525"  # rigid.yaml's initial_pressure (the RC's periodic state at t = 0)
T = 0.951  # the waveform's period (cases/womersley/ica-flow-fourier.txt)
# Every study here solves the fluid's slabs to 1e-9 absolute instead of the case files' 3e-8, so that
# check 8 (resumed) can ask for the uninterrupted study's figures to 1e-6: the fluid's kept Jacobian
# and preconditioner (slab_jacobian_keep, the preconditioner's lag) are not in its state file, so a
# resumed stage's solves take another path to their tolerance. At 3e-8 that path shows (measured: the
# figures within 5e-5 and one block iteration more in one of the 19 steps), at 1e-9 it does not (2e-8),
# while a lost predictor or IQN-ILS history gives 1e-2 either way.
NEWTON = ["-fluid_snes_atol", "1e-9"]


def work():
    d = os.path.join(os.environ.get("FSI_WORK", "/tmp/fsi-test-report"), "ica_study")
    shutil.rmtree(d, ignore_errors=True)
    os.makedirs(d)
    return d


def run_study(out):
    env = dict(os.environ, FSIRUN=os.path.join(os.environ["FSI_BIN"], "fsirun"))
    cmd = [sys.executable, case("ica", "study"), "--mesh", "demo", "--wall", "tissue", "--startup-cycles", "0", "--cycles",
           str(STEPS * 0.01 / T), "--out", out, "--", "-fluid_outlet_initial_pressure", P0, "-time_start", str(T), *NEWTON]
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1500)
    tail = p.stdout.strip().splitlines()[-3:]
    print("\n".join(tail))
    if p.returncode != 0:
        print(p.stderr[-3000:])
    check(p.returncode == 0, "the study ends with exit 0")
    check(any("Report:" in l for l in tail), "it names its report")


def summary(run):
    path = os.path.join(run, "summary.json")
    check(os.path.exists(path), f"{path} written")
    s = json.load(open(path))
    check(s.get("status") == "ok" and s.get("steps") == STEPS,
          f"{os.path.basename(run)}: status ok with {STEPS} steps ({s.get('status')}, {s.get('steps')})")
    return s


def coupling(run, s):
    rows = list(csv.DictReader(open(os.path.join(run, "coupling.csv"))))
    check(len(rows) == STEPS, f"coupling.csv has a row per step ({len(rows)})")
    its = [int(r["iterations"]) for r in rows]
    worst = max(min(float(r["force_residual_rel"]), float(r["displacement_residual_rel"])) for r in rows)
    print(f"block iterations per step: {its}, mean {s['coupling_iterations_mean']}")
    check(worst <= RTOL, f"every step converged to the coupler's rtol {RTOL:g} (largest residual {worst:.2e})")
    check(s["coupling_iterations_mean"] <= 4 and max(its) <= 8,
          f"IQN-ILS: mean {s['coupling_iterations_mean']:.2f} <= 4, max {max(its)} <= 8 iterations per step")


def inlet_segment(coords):
    """Nodes on the lumen surface (r = A) of the straight inlet segment 4 mm < z < 8 mm (axis = z)."""
    r = np.hypot(coords[:, 0], coords[:, 1])
    return np.where((np.abs(r - A) < 1e-3 * A) & (coords[:, 2] > 4e-3) & (coords[:, 2] < 8e-3))[0]


def wall_motion(run):
    smesh = h5py.File(os.path.join(run, "solid-mesh.h5"), "r")["coordinates"][()]
    fmesh = h5py.File(os.path.join(run, "fluid-mesh.h5"), "r")["coordinates"][()]
    si, fi = inlet_segment(smesh), inlet_segment(fmesh)
    check(len(si) >= 12 and len(fi) >= 12, f"interface nodes in the inlet segment: {len(si)} solid, {len(fi)} fluid")
    er = smesh[si, :2] / np.hypot(smesh[si, 0], smesh[si, 1])[:, None]
    zs = np.round(smesh[si, 2], 7)
    per_pa = lame_supported(E, NU, A, A + H, 1.0, K)
    dp, ur = [], []
    for k in range(1, STEPS + 1):
        u = h5py.File(os.path.join(run, f"solid-{k:06d}.h5"), "r")["displacement"][()][si]
        dp.append(h5py.File(os.path.join(run, f"fluid-{k:06d}.h5"), "r")["pressure"][()][fi, 0].mean())
        rings = []
        for z in np.unique(zs):  # each ring: radial part of u minus the ring's mean shift
            ring = zs == z
            rings.append(np.mean(np.sum((u[ring, :2] - u[ring, :2].mean(axis=0)) * er[ring], axis=1)))
        ur.append(np.mean(rings))
    dp, ur = np.array(dp) - dp[0], np.array(ur)
    for k in range(0, STEPS, 3):
        print(f"step {k + 1:2d}: wall pressure change {dp[k]:8.1f} Pa, radial displacement {ur[k] * 1e6:7.3f} um, "
              f"Lame {per_pa * dp[k] * 1e6:7.3f} um")
    check(abs(ur[0]) < 1e-12, f"the first step's load is the prestress: no displacement ({ur[0]:.2e} m)")
    check(np.ptp(dp) > 1000, f"the wall pressure changes by {np.ptp(dp):.0f} Pa (> 1 kPa) over the run")
    slope = np.polyfit(dp, ur, 1)[0]
    lag = np.max(np.abs(ur - per_pa * dp)) / np.max(np.abs(ur))
    check(abs(slope / per_pa - 1) < 0.10, f"displacement per pascal {slope:.4e} m/Pa within 10% of Lame's supported "
          f"cylinder {per_pa:.4e} ({100 * (slope / per_pa - 1):+.1f}%)")
    check(lag < 0.10, f"every step within 10% of the largest displacement of Lame's ({100 * lag:.1f}%)")


def clocks(run, scene):
    """Every component's step times: T + dt .. T + STEPS dt."""
    want = [T + 0.01 * (k + 1) for k in range(STEPS)]
    # (the solid's files hold its initial state at t = T first; the fluid's field index ends with the
    # last step once more, with the time-averaged WSS and the OSI)
    files = [("fluid.csv", want), ("fluid.xdmf", want + want[-1:])]
    if scene == "elastic":
        files += [("solid.csv", [T] + want), ("coupling.csv", want), ("meshmotion.csv", want), ("solid.xdmf", [T] + want),
                  (os.path.join("meshmotion", "meshmotion.xdmf"), want)]
    for name, expect in files:
        path = os.path.join(run, name)
        if name.endswith(".csv"):
            got = [float(r["time"]) for r in csv.DictReader(open(path))]
        else:
            got = [float(t) for t in re.findall(r'Time Value="([^"]+)"', open(path).read())]
        check(len(got) == len(expect) and max(abs(a - b) for a, b in zip(got, expect)) < 1e-9,
              f"{scene} {name}: times {got[0] if got else None} .. {got[-1] if got else None} s (T + dt .. T + {STEPS} dt)")


def report(out):
    path = os.path.join(out, "report", "report.json")
    check(os.path.exists(path) and os.path.exists(os.path.join(out, "report", "report.md")), "report.md and report.json")
    r = json.load(open(path))
    for wall in ("rigid", "elastic"):
        v = r.get(wall, {}).get("peak_max_wss_pa")
        check(v is not None and math.isfinite(v) and v > 0, f"{wall}: max WSS at the peak {v} Pa")
    d = r["elastic"].get("max_wall_displacement_m")
    check(d is not None and 0 < d < 0.1 * A, f"elastic: max wall displacement {d} m, positive and below R/10")
    check(abs(r["peak_time_s"] - (T + 0.11)) < 1e-9, f"peak systole at t = {r['peak_time_s']} s (T + 0.11)")
    area = r["section_A"].get("area_change")
    check(area is not None and math.isfinite(area), f"section A: the elastic wall's area change at peak systole ({area})")
    check(os.path.exists(os.path.join(out, "report", "wss-difference.xdmf")), "the WSS difference field for ParaView (wss-difference.xdmf)")
    # the report's TAWSS and OSI (from the outputs of every step, over the whole common run here: no full
    # cycle) are the fluid's own, summed at every step (its last field file), at every wall node
    h = h5py.File(os.path.join(out, "report", "wss-difference.h5"), "r")
    gid = h["vertex_gid"][:].ravel()
    for wall in ("rigid", "elastic"):
        run = os.path.join(out, wall)
        own = h5py.File(os.path.join(run, f"fluid-{1000000 + STEPS:07d}.h5"), "r")
        row = {int(g): i for i, g in enumerate(h5py.File(os.path.join(run, "fluid-mesh.h5"), "r")["vertex_gid"][:].ravel())}
        k = np.array([row[int(g)] for g in gid])
        ta, osi = own["tawss"][:].ravel()[k], own["osi"][:].ravel()[k]
        dta = float(np.max(np.abs(h[f"tawss_{wall}"][:].ravel() - ta) / np.maximum(ta, 1.0)))
        dosi = float(np.max(np.abs(h[f"osi_{wall}"][:].ravel() - osi)))
        check(dta < 1e-10 and dosi < 1e-9 and 0 <= r[f"{wall}_max_osi"] <= float(np.max(osi)) + 1e-9,
              f"{wall}: the report's TAWSS and OSI at {len(gid)} wall nodes are the fluid's own (differences {dta:.1e} relative, {dosi:.1e}); "
              f"max OSI {r[f'{wall}_max_osi']:.4f} without the rims, {100 * r[f'{wall}_osi_area_fraction']:.3g}% of the wall above 0.1")
    md = open(os.path.join(out, "report", "report.md")).read()
    rows = re.findall(r"^\| (.*) \| (yes|\*\*no\*\*) \|$", md.split("## Checks", 1)[-1], re.M)
    print("\n".join(f"  {what}: {met}" for what, met in rows))
    check("## Checks" in md and len(rows) == 5 and all(met == "yes" for _, met in rows),
          "report.md's Checks: every step ran and the outlet pressure stayed in 80-120 mmHg for both walls, the summary.json figures are there")
    # this study's wall is held by the tissue support (--wall tissue) and prestressed (cases/ica/elastic.yaml):
    # the report says so beside the seed's figures, from the solid's summary.json
    s = json.load(open(os.path.join(out, "elastic", "summary.json")))
    check(s.get("solid_support_stiffness_pa_m") == 1e7 and s.get("solid_interface_prestress") == 1,
          f"the elastic summary.json names the wall model: support {s.get('solid_support_stiffness_pa_m')} Pa/m, prestress {s.get('solid_interface_prestress')}")
    check("**This wall is not the seed's.**" in md and "1e7 Pa/m" in md and "a prestress" in md and "Against the seed" in md,
          "report.md says why this wall moves less than the seed's: its support and its prestress, with where to read more")


def load_study():
    """cases/ica/study as a module (a script without .py: its loader by hand)."""
    import importlib.util
    from importlib.machinery import SourceFileLoader
    sys.dont_write_bytecode = True  # no __pycache__ in cases/ica
    loader = SourceFileLoader("study", case("ica", "study"))
    study = importlib.util.module_from_spec(importlib.util.spec_from_loader("study", loader))
    loader.exec_module(study)
    return study


def inflow_period(out):
    """Without --period the study compares a cycle of the case's own inflow (fsi-windkessel
    -inflow_only): the ICA waveform file's 0.951 s for cases/bifurcation, and 0.8 s for a copy of its
    rigid.yaml whose inflow is 40 samples of a 0.8-s cycle, and 0.8 s when an option after -- sets it;
    a case whose inflow has no period to read (the pulse tube's traction inlet, a steady inflow) is one
    error line asking for --period."""
    study = load_study()
    fsirun = os.path.join(os.environ["FSI_BIN"], "fsirun")
    T0 = study.inflow_period(fsirun, case("bifurcation", "rigid.yaml"), [])
    check(abs(T0 - 0.951) < 1e-15, f"cases/bifurcation: the inflow's period {T0} s, the waveform file's")
    d = os.path.join(out, "period-case")
    os.makedirs(d, exist_ok=True)
    with open(os.path.join(d, "flow.csv"), "w") as f:
        f.write("# Period T = 0.8 s\n# flow unit: mL/s\n")
        for i in range(40):
            t = i * 0.8 / 40
            f.write(f"{t:.6f},{4 + 3 * math.sin(2 * math.pi * t / 0.8):.6f}\n")
    text = open(case("bifurcation", "rigid.yaml")).read().replace("waveform_file: ../womersley/ica-flow-fourier.txt", "samples_file: flow.csv")
    text = text.replace("    flow: 4.0e-6\n", "").replace("    modes: 20\n", "").replace("mesh: lumen-fluid.msh", "mesh: " + case("bifurcation", "lumen-fluid.msh"))
    open(os.path.join(d, "rigid.yaml"), "w").write(text)
    T1 = study.inflow_period(fsirun, os.path.join(d, "rigid.yaml"), [])
    check(abs(T1 - 0.8) < 1e-15, f"a case with 40 samples of a 0.8-s cycle: the inflow's period {T1} s")
    T2 = study.inflow_period(fsirun, case("bifurcation", "rigid.yaml"), ["-cpl_rtol", "1e-3", "-fluid_inlet_period", "0.8", "-time_steps", "3"])
    check(abs(T2 - 0.8) < 1e-15, f"an option after -- that sets the inflow's period (-fluid_inlet_period 0.8) counts: {T2} s")
    import contextlib
    import io
    for path, words in ((case("pulse-tube", "pulse-tube.yaml"), ("traction", "--period")), (case("windkessel", "windkessel.yaml"), ("steady", "--period"))):
        err = io.StringIO()
        with ExitCaught() as e, contextlib.redirect_stderr(err):
            study.inflow_period(fsirun, path, [])
        code = e.code
        lines = [l for l in err.getvalue().splitlines() if l.startswith("error:")]
        check(code == 1 and len(lines) == 1 and all(w in lines[0] for w in words),
              f"{os.path.basename(path)}: no period to read, one error line naming {', '.join(words)}: {lines}")


def checks_fail(out):
    """The study's checks say no when a figure is out of bounds: the same report with the elastic
    wall's outlet pressure raised to 125 mmHg."""
    study = load_study()
    bad = os.path.join(out, "report-bad")
    shutil.copytree(os.path.join(out, "report"), bad)
    r = json.load(open(os.path.join(bad, "report.json")))
    r["elastic"]["pressure_max_mmhg"] = 125.0
    json.dump(r, open(os.path.join(bad, "report.json"), "w"))
    failed = study.checks(out, STEPS, 0, bad)
    check(len(failed) == 1 and "elastic wall: outlet pressure" in failed[0], f"a pressure of 125 mmHg fails the check: {failed}")


def other_case(out):
    """The study on another case folder (--case cases/bifurcation: two outlets, the meshes its case files
    name), 3 steps rigid and elastic from rest: the same stages, a report, the checks for both outlets;
    --mesh with --case is one error line."""
    other = os.path.join(out, "bifurcation")
    env = dict(os.environ, FSIRUN=os.path.join(os.environ["FSI_BIN"], "fsirun"))
    cmd = [sys.executable, case("ica", "study"), "--case", case("bifurcation"), "--startup-cycles", "0", "--cycles", "0.03", "--out", other]
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=600)
    print(p.stdout[-1500:])
    check(p.returncode == 0, f"the study on cases/bifurcation ends with exit 0 ({p.stderr.strip()[-300:]})")
    check("period 0.951 s (the inflow's)" in p.stdout, "without --period it compares the inflow's own cycle, 0.951 s")
    r = json.load(open(os.path.join(other, "report", "report.json")))
    rows = {}
    for wall in ("rigid", "elastic"):
        with open(os.path.join(other, wall, "fluid.csv")) as f:
            rows[wall] = list(csv.DictReader(f))
        ps = [float(x[k]) / 133.322387415 for x in rows[wall] for k in ("outlet_1_pressure", "outlet_2_pressure")]
        # the report reads the same CSV: its range agrees to round-off of the CSV's 10-digit values (1e-6 mmHg
        # against pressures of 1e2), so that a report that read one outlet only would not pass on the two
        # outlets' closeness (their R and C are the same; only the branches' flows tell them apart)
        check(len(rows[wall]) == 3 and abs(r[wall]["pressure_min_mmhg"] - min(ps)) < 1e-6 and abs(r[wall]["pressure_max_mmhg"] - max(ps)) < 1e-6,
              f"{wall}: 3 steps; the report's outlet pressure range {r[wall]['pressure_min_mmhg']:.7f} .. {r[wall]['pressure_max_mmhg']:.7f} mmHg spans both outlets "
              f"({min(ps):.7f} .. {max(ps):.7f})")
    md = open(os.path.join(other, "report", "report.md")).read()
    met = re.findall(r"^\| (.*) \| (yes|\*\*no\*\*) \|$", md.split("## Checks", 1)[-1], re.M)
    check(len(met) == 5 and all(m == "yes" for _, m in met), f"its checks are all met ({len(met)} rows)")
    check("Windkessels in their periodic state under this inflow predict 85.06 to 114.85 mmHg" in md,
          "the report gives the outlets' predicted periodic range (fsi-windkessel: 85.06-114.85 mmHg, the ICA's in parallel)")
    # a stage is kept by --resume only with the settings it ran with, its case file's text among them:
    # a study of an earlier version's case file (another wall, another tolerance) runs again
    study = load_study()
    kept = json.load(open(os.path.join(other, "elastic", "study-stage.json")))
    again = study.stage_settings(kept["case"], kept["steps"], kept["dt"], kept["options"])
    copy = os.path.join(other, "elastic-copy.yaml")
    shutil.copy(case("bifurcation", "elastic.yaml"), copy)
    same = study.stage_settings(copy, kept["steps"], kept["dt"], kept["options"])["case_sha256"]
    with open(copy, "a") as f:
        f.write("# one more line\n")
    edited = study.stage_settings(copy, kept["steps"], kept["dt"], kept["options"])["case_sha256"]
    check(again == kept and study.same_settings(os.path.join(other, "elastic"), again) and same == kept["case_sha256"] != edited,
          "--resume keeps a stage with the settings it ran with; a case file with other text (one line more) has other settings")
    p = subprocess.run([sys.executable, case("ica", "study"), "--case", case("bifurcation"), "--mesh", "seed", "--out", other],
                       capture_output=True, text=True, env=env, timeout=60)
    lines = [l for l in p.stderr.splitlines() if l.startswith("error:")]
    check(p.returncode != 0 and len(lines) == 1 and "--mesh" in lines[0], f"--mesh with --case: one error line ({lines})")


def clock_mismatch(out):
    """A state file at T + 19 dt, a case starting at 0: one line naming time_start."""
    cmd = [os.path.join(os.environ["FSI_BIN"], "fsirun"), case("ica", "elastic.yaml"), "-output", os.path.join(out, "mismatch"),
           "-time_steps", "1", "-fluid_mesh", case("ica", "hex-demo-fluid.msh"), "-solid_mesh", case("ica", "hex-demo-solid.msh"),
           "-fluid_initial", "file", "-fluid_initial_file", os.path.join(out, "rigid", "fluid-state.h5")]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=300)
    lines = sorted({l for l in p.stderr.splitlines() if l.startswith("error:")})
    print("\n".join(lines))
    check(p.returncode != 0 and len(lines) == 1 and "time_start" in lines[0],
          "a fluid state of another time than time_start: non-zero exit, one error line naming time_start")


def resumed(out):
    """The study stopped (SIGTERM) in its elastic stage after a checkpoint and run again with --resume:
    the rigid stage is kept, the elastic one goes on from its last checkpoint, and its folder is the
    uninterrupted study's (19 rows per CSV, steps 0 to 18; the report's figures within 1e-6: measured
    2e-8, the solvers' tolerances; the mesh motion's kept matrix (matrix_lag 10) not restored from
    the state gives 1.8e-5, a lost predictor or IQN-ILS history 1e-2)."""
    import signal
    import time
    env = dict(os.environ, FSIRUN=os.path.join(os.environ["FSI_BIN"], "fsirun"))
    again = out + "-resumed"
    shutil.rmtree(again, ignore_errors=True)
    cmd = [sys.executable, case("ica", "study"), "--mesh", "demo", "--wall", "tissue", "--startup-cycles", "0", "--cycles", str(STEPS * 0.01 / T),
           "--checkpoint", "4", "--out", again, "--", "-fluid_outlet_initial_pressure", P0, "-time_start", str(T), *NEWTON]
    p = subprocess.Popen(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, env=env, start_new_session=True)
    log, t0 = os.path.join(again, "elastic", "coupling.csv"), time.time()
    while p.poll() is None and time.time() - t0 < 600 and (not os.path.exists(log) or len(open(log).readlines()) < 7):
        time.sleep(0.02)
    os.killpg(p.pid, signal.SIGTERM)
    p.wait(timeout=60)
    t1, left = time.time(), True
    while left and time.time() - t1 < 60:  # every process of the stopped study ends (the components finish writing)
        try:
            os.killpg(p.pid, 0)
            time.sleep(0.1)
        except ProcessLookupError:
            left = False
    check(not left, "every process of the stopped study ended within 60 s of SIGTERM")
    rows = len(open(log).readlines()) - 1 if os.path.exists(log) else 0
    check(p.returncode != 0 and 4 <= rows < STEPS, f"the study was stopped in its elastic stage after {rows} of {STEPS} steps (exit {p.returncode})")
    k = cmd.index("--")
    q = subprocess.run(cmd[:k] + ["--resume"] + cmd[k:], capture_output=True, text=True, env=env, timeout=900)
    m = re.search(r"elastic wall: stopped at t = \S+ s, (\d+) of 19 steps done", q.stdout)
    check(q.returncode == 0 and "rigid wall: done before" in q.stdout and m and 4 <= int(m[1]) <= rows,
          f"--resume keeps the rigid stage and goes on with the elastic one from its last checkpoint ({m[0] if m else q.stdout[-800:] + q.stderr[-800:]})")
    check(not os.path.exists(os.path.join(again, "elastic.stopped")), "the stopped folder is removed when the continued stage has ended")
    for name in ("coupling.csv", "fluid.csv", "solid.csv", "meshmotion.csv"):
        steps = [r["step"] for r in csv.DictReader(open(os.path.join(again, "elastic", name)))]
        want = [str(k) for k in range(STEPS + (name == "solid.csv"))]  # solid.csv: row 0 is the initial state
        check(steps == want, f"elastic/{name}: the whole stage, steps {steps[0]} to {steps[-1]} ({len(steps)} rows)")
    a, b = (json.load(open(os.path.join(d, "report", "report.json"))) for d in (out, again))
    worst, what = 0.0, ""
    keys = {lab: sorted(k for k in a[lab] if "second" not in k) for lab in ("rigid", "elastic")}
    check(all(keys[lab] == sorted(k for k in b[lab] if "second" not in k) for lab in keys),
          f"the resumed study's report has the uninterrupted one's figures ({sum(map(len, keys.values()))})")
    for lab in ("rigid", "elastic"):
        for k, v in a[lab].items():
            if isinstance(v, (int, float)) and not isinstance(v, bool) and "second" not in k:
                w = b[lab][k]
                d = abs(w / v - 1) if v else abs(w)  # relative; a zero figure must stay zero
                worst, what = max((worst, what), (d, f"{lab} {k}"))
    check(worst < 1e-6 and b["elastic"]["steps"] == STEPS, f"the report's figures are the uninterrupted study's within {worst:.1e} (largest: {what})")


def ends_only(out):
    """The seed's wall: held at its fixed ends only (the case file's wall, the study's default: the elastic
    stage without the tissue support), prestressed by the first step's load as before. The prestress is a stress field with its
    geometric stiffness (solid/solidelement.h): the wall's tension under the mean pressure, which
    resists the beam-like motion that the pressure's follower force on the bends drives. Measured on
    these 19 steps: every step converged (2.9 block iterations per step, at most 6), the largest displacement 0.167 mm,
    7.3 times the supported wall's 0.023 mm, and there mostly a motion of the axis (the section's
    centroid moves 0.101 mm, its mean radius 0.011 mm; with the support 0.005 and 0.018 mm), as in the
    seed ("mostly a motion of the centreline"); the max WSS at peak systole 0.80 of the rigid wall's
    (0.97 with the support; the seed 0.75). Bounds: the displacement at least 3 times the supported
    wall's and below R / 4, the centroid shift above the radius change, the ratio at least 0.05 below
    the supported wall's. Control: with the prestress as a constant nodal force only
    (interface_prestress_stiffness false, the model before) an element turns inside out in the fourth
    step (measured), so within 8 steps the run must stop, with the solid's line."""
    with_support = json.load(open(os.path.join(out, "report", "report.json")))
    env = dict(os.environ, FSIRUN=os.path.join(os.environ["FSI_BIN"], "fsirun"))
    cmd = [sys.executable, case("ica", "study"), "--mesh", "demo", "--startup-cycles", "0", "--cycles",
           str(STEPS * 0.01 / T), "--out", out, "--resume", "--",
           "-fluid_outlet_initial_pressure", P0, "-time_start", str(T), *NEWTON]
    print("$ " + " ".join(cmd), flush=True)
    p = subprocess.run(cmd, capture_output=True, text=True, env=env, timeout=1500)
    print("\n".join(p.stdout.strip().splitlines()[-3:]))
    check(p.returncode == 0 and "rigid wall: done before" in p.stdout,
          f"the default wall, --resume: exit 0 ({p.returncode}), the rigid stage kept, the elastic one run again")
    el = os.path.join(out, "elastic")
    stage = json.load(open(os.path.join(el, "study-stage.json")))["options"]
    check(not any(o.startswith("-solid_support") for o in stage), f"the elastic stage ran without the support's options ({stage})")
    s = summary(el)
    check(s.get("solid_support_stiffness_pa_m") == 0, f"its summary.json: support {s.get('solid_support_stiffness_pa_m')} Pa/m")
    coupling(el, s)
    r = json.load(open(os.path.join(out, "report", "report.json")))
    d, d0 = r["max_wall_displacement_field_m"], with_support["max_wall_displacement_field_m"]
    sec = r["max_displacement_section"]
    ratio, ratio0 = r["wss_ratio_peak"], with_support["wss_ratio_peak"]
    print(f"ends only: max displacement {d:.4e} m ({d / d0:.2f} times the supported wall's {d0:.4e} m), there the "
          f"centroid moves {sec['centroid_shift_m']:.4e} m, the radius {sec['radius_change_m']:.4e} m; max WSS at peak "
          f"systole elastic / rigid {ratio:.4f} (supported {ratio0:.4f})")
    check(3 * d0 < d < A / 4, "the wall held at its ends moves at least 3 times as far as the supported one, less than R / 4")
    check(sec["centroid_shift_m"] > sec["radius_change_m"], "where it moves most, its axis moves more than its radius changes")
    check(ratio < ratio0 - 0.05, "its max WSS at peak systole falls further below the rigid wall's than the supported wall's")
    ctl = os.path.join(os.path.dirname(out), "ends-only-control")
    shutil.rmtree(ctl, ignore_errors=True)
    os.makedirs(ctl)
    cmd = [os.path.join(os.environ["FSI_BIN"], "fsirun"), case("ica", "elastic.yaml"), "-output", ctl, *stage,
           "-time_steps", "8", "-time_dt", "0.01", "-solid_interface_prestress_stiffness", "false"]
    print("$ " + " ".join(cmd), flush=True)
    q = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    lines = [l for l in q.stderr.splitlines() if l.startswith("error:")]
    print("\n".join(lines))
    check(q.returncode != 0 and any("fsi-solid" in l and "turned inside out" in l for l in lines),
          "control: the prestress without its geometric stiffness, the wall held at its ends only, stops within 8 steps: "
          "the solid's line says an element turned inside out")


def main():
    out = work()
    run_study(out)
    summary(os.path.join(out, "rigid"))
    s = summary(os.path.join(out, "elastic"))
    coupling(os.path.join(out, "elastic"), s)
    wall_motion(os.path.join(out, "elastic"))
    for scene in ("rigid", "elastic"):
        clocks(os.path.join(out, scene), scene)
    report(out)
    checks_fail(out)
    inflow_period(out)
    other_case(out)
    clock_mismatch(out)
    resumed(out)
    ends_only(out)


if __name__ == "__main__":
    main()
