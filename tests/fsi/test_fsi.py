"""The four executables together (issue 6): fsi-coupler, fsi-fluid, fsi-solid and fsi-meshmotion on
the pressure-pulse tube (cases/pulse-tube, Formaggia et al. 2001; REFERENCES.md), on a hexahedral
mesh pair coarser than the committed one, made by gmsh from cases/pulse-tube/pulse-tube.geo at test
time (16 around, 2 + 2 radial, 2.5 mm layers: 1,197 fluid nodes (summary.json fluid_nodes), 336 interface nodes).

  pulse_tube     8 coupled steps: every step converges with IQN-ILS, the three components' interface
                 nodes are matched by the coupler, the wall moves (the fluid sees the solid's
                 displacement through the mesh motion), inflow driven by the traction inlet; the
                 wall-time split of summary.json (loop_wall/wait_seconds_<role>) adds up
  ranks          fluid and meshmotion on 2 ranks against 1: the same wall motion to the coupling
                 tolerance after 3 steps
  jacobian_keep  the fluid's block_jacobian_keep (a block iteration's later solves start with a chord
                 step on the Jacobian of the solve before) against a Jacobian assembled at every
                 Newton step: the first Newton step of every later solve kept it, and the wall motion
                 and the coupling iterations are the same to the coupling tolerance
  traction_inlet the fluid alone (rigid scene) with the traction inlet: the flow accelerates as
                 A p / (rho L) at the start; a traction inlet without a pressure is one error line
  mismatch       a solid mesh whose interface is not the fluid's wall: the coupler refuses it
  continued      continue_from: 3 + 3 steps from the first run's state files (on 2 ranks) are the 6
                 uninterrupted steps to the solvers' tolerances, with the same block iterations and
                 the same TAWSS and OSI over the whole time (and
                 the fluid alone, the rigid scene, its 6 steps); a run killed in its fourth step goes
                 on from its last checkpoint to the uninterrupted run's end; a
                 run stopped between its components' checkpoints goes on from the latest step all
                 of them have; three bad continuations are one error line each
  pulse_speed    the case file pulse-tube.yaml itself on this pair at dt = 2e-4 s to 11 ms (55 coupled
                 steps): every step converges with IQN-ILS; the pulse's front travels at the thick wall's
                 long-wave speed within the issue's 10 % (pulse_speed.py), at one speed along the tube,
                 and the first station bulges by the thick ring's p / K; the peak speed is printed
  stl_artery     the case built on the STL path (cases/stl-artery: meshes from lumen.stl by
                 tools/geometry/stl2meshes, tetrahedra): the rigid scene for 3 steps (the inflow is
                 the ramped ICA waveform's, all of it leaves by the outlet) and the elastic scene for
                 2 steps (every step converges; the first step's load is the prestress)
  bifurcation    a branching artery on the STL path (cases/bifurcation: two outlets, an RC Windkessel
                 each): the rigid scene for 3 steps (both daughters carry all the inflow) and the
                 elastic scene for 2 steps (every step converges; inflow - outflow = the mesh's dV/dt)
"""
import math
import os
import re
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
import fsitest  # noqa: E402
from fsitest import BIN, ICA_PERIOD, case, check, converged, fail, fsirun, ica_waveform, pulse_tube_pair, write_case  # noqa: E402
from pulse_speed import C_L, C_MK, K_LAME, check_speeds  # noqa: E402

COARSE = case("pulse-tube", "pulse-tube-coarse.yaml")
FULL = case("pulse-tube", "pulse-tube.yaml")
L, R, P, RHO = 0.05, 0.005, 1333.2, 1000.0


def meshes():
    """The coarse hexahedral fluid/solid pair (made once per build folder)."""
    d = os.environ.get("FSI_WORK") or os.path.join(fsitest.SYSTEM_TMP, "fsi-test-pulse-tube-meshes")
    return pulse_tube_pair(d, "x", 2.5e-3)


def pulse_tube():
    steps = 8
    r = fsirun(COARSE, *meshes(), "-time_steps", str(steps), timeout=240)
    rows = converged(r, steps)
    check(not r.error_lines(), "no error line (no interface mismatch)")
    check("336 interface nodes" in r.out, "the coupler matched the 336 interface nodes of fluid, solid and meshmotion")
    s = r.summary
    check(s["meshmotion_solves"] == s["coupling_iterations_total"], f"one mesh-motion solve per block iteration ({s['meshmotion_solves']:.0f})")
    fl = r.csv("fluid.csv")
    check(len(fl) == steps, "fluid.csv has a row per step")
    umax = s["max_wall_displacement_m"]
    check(1e-6 < umax < 1e-3, f"the wall moves: largest wall displacement the fluid received {umax:.3e} m")
    rel = abs(umax - s["max_displacement_m"]) / s["max_displacement_m"]
    check(rel < 0.05, f"it is the solid's displacement (solid {s['max_displacement_m']:.4e} m, difference {rel:.1e})")
    pr = [float(x["probe_0_radial_m"]) for x in fl]
    check(pr[-1] > 1e-7 and pr[-1] > pr[2], f"the wall 5 mm from the inlet bulges outwards as the pulse enters: {pr[-1]:.3e} m")
    q = [float(x["inlet_flow"]) for x in fl]
    check(all(v > 0 for v in q), f"the traction inlet drives an inflow ({q[-1]:.3e} m^3/s at 0.8 ms)")
    check(abs(float(fl[-1]["outlet_flow"])) < q[-1], "less flows out than in: the compliant wall stores volume")
    # the pressures at the traction ends over each slab: the inlet's 1333.2 Pa, the outlet's 0. Measured on this
    # pair: the inlet 1212 .. 1395 Pa step by step, -1.0% over the 8 steps, the outlet -9.9 .. -2.3 Pa; the levels'
    # own values, the constraint's multiplier, swing 474 .. 2101 Pa and -76 .. +72 Pa in the first slab
    pin = [float(x["inlet_pressure"]) for x in fl]
    pout = [float(x["outlet_pressure"]) for x in fl]
    check(all(abs(p / 1333.2 - 1) < 0.1 for p in pin) and abs(sum(pin) / len(pin) / 1333.2 - 1) < 0.02 and all(abs(p) < 0.01 * 1333.2 for p in pout),
          f"the slab-mean pressure at the inlet is the applied 1333.2 Pa within 10% at each step ({min(pin):.1f} .. {max(pin):.1f} Pa) and "
          f"2% over the steps ({sum(pin) / len(pin):.1f} Pa), at the zero-traction outlet 0 within 1% of it ({min(pout):.2f} .. {max(pout):.2f} Pa)")
    # the wall-time split (bench/ica): every process's time loop and the part it waited; the block
    # iterations run one component at a time (mesh motion, fluid, solid), so their busy times add up to
    # the coupler's loop at most (15 % for the steps' ends, where all of them accept and write at once)
    loop = s["loop_wall_seconds_coupler"]
    busy = {}
    for role in ("coupler", "fluid", "solid", "meshmotion"):
        lw, wt = s[f"loop_wall_seconds_{role}"], s[f"loop_wait_seconds_{role}"]
        check(0 < wt < lw and abs(lw / loop - 1) < 0.2, f"{role}: waited {wt:.2f} of its loop's {lw:.2f} s (the coupler's {loop:.2f} s)")
        busy[role] = lw - wt
    check(sum(busy.values()) < 1.15 * loop, f"the components' busy times {', '.join(f'{k} {v:.2f}' for k, v in busy.items())} s add up to "
          f"{sum(busy.values()):.2f} s, within the coupler's loop")
    check(busy["coupler"] < 0.2 * loop, f"the coupler mostly waits: busy {busy['coupler']:.2f} s")
    print(f"figures: coupling iterations mean {s['coupling_iterations_mean']:.2f} max {s['coupling_iterations_max']:.0f}, "
          f"fluid {s['fluid_seconds_per_step']:.2f} s/step, wall {r.seconds:.1f} s")


def same_wall_motion(r1, r2, name1, name2, step, why=""):
    """The two runs' last fluid.csv rows agree to 2e-3 in the wall's motion and the inflow."""
    a, b = r1.csv("fluid.csv")[-1], r2.csv("fluid.csv")[-1]
    for key in ("max_wall_displacement_m", "probe_0_radial_m", "inlet_flow"):
        x, y = float(a[key]), float(b[key])
        rel = abs(x - y) / abs(x)
        check(rel < 2e-3, f"{key} at step {step}: {name1} {x:.6e}, {name2} {y:.6e} (difference {rel:.1e}{why})")


def ranks():
    opts = meshes() + ["-time_steps", "3"]
    one = fsirun(COARSE, *opts, timeout=200)
    converged(one, 3)
    two = fsirun(COARSE, *opts, "-launch_fluid_ranks", "2", "-launch_meshmotion_ranks", "2", timeout=200)
    converged(two, 3)
    check(two.summary["fluid_ranks"] == 2, "the fluid ran on 2 ranks")
    same_wall_motion(one, two, "1 rank", "2 ranks", 3, ", coupling rtol 1e-4")


def jacobian_keep():
    steps = 3
    opts = meshes() + ["-time_steps", str(steps)]
    runs = {}
    for keep in (0, 1):
        r = fsirun(COARSE, *opts, "-fluid_block_jacobian_keep", str(keep), timeout=200)
        converged(r, steps)
        runs[keep] = r
    exact, kept = runs[0].summary, runs[1].summary
    later = kept["coupling_iterations_total"] - steps  # the block iterations' second and later solves
    check(later > 0 and kept.get("fluid_jacobians_kept") == later,
          f"each of the {later:.0f} later solves took the Jacobian of the solve before ({kept.get('fluid_jacobians_kept')} kept)")
    check("fluid_jacobians_kept" not in exact, "with block_jacobian_keep 0 every Newton step assembles its Jacobian")
    # the chord step changes only the path to the same fixed point: the wall motion agrees to the
    # coupling tolerance (rtol 1e-4; 2e-3 as in `ranks`, the probe's displacement being the smallest)
    same_wall_motion(runs[0], runs[1], "Jacobian assembled", "kept", steps)
    ie, ik = exact["coupling_iterations_total"], kept["coupling_iterations_total"]
    check(ik <= ie + steps, f"no more block iterations: {ik:.0f} with the kept Jacobian, {ie:.0f} without")
    ne, nk = (s["fluid_newton_iterations_mean"] * steps for s in (exact, kept))
    check(nk <= ne + steps, f"no more Newton steps: {nk:.0f} with the kept Jacobian, {ne:.0f} without")
    print(f"figures: block iterations {ie:.0f} / {ik:.0f}, Newton steps {ne:.0f} / {nk:.0f} (assembled / kept), "
          f"fluid {exact['fluid_seconds_per_step']:.2f} / {kept['fluid_seconds_per_step']:.2f} s per step")


def traction_inlet():
    m = meshes()
    rigid = write_case(f"""scene: rigid
output: out
time: {{dt: 1.0e-4, steps: 2}}
fluid:
  mesh: {m[1]}
  density: {RHO}
  viscosity: 0.003
  inlet: {{type: traction, pressure: {P}, pressure_duration: 1.0e-4}}
  output_interval: 0
""")
    r = fsirun(rigid, timeout=120)
    check(r.rc == 0 and r.summary["status"] == "ok", "rigid pulse tube with a traction inlet runs")
    q = [float(x["inlet_flow"]) for x in r.csv("fluid.csv")]
    ideal = math.pi * R * R * P / (RHO * L) * 1e-4  # the inviscid start: dQ/dt = A p / (rho L)
    # coarse: a 16-sided section (area -2.6%) whose wall ring carries no flow (the no-slip nodes)
    check(abs(q[0] / ideal - 1) < 0.15, f"Q(0.1 ms) = {q[0]:.4e} m^3/s against A p dt/(rho L) = {ideal:.4e} ({q[0] / ideal - 1:+.1%}: polygonal section, no-slip wall nodes)")
    # the pressure acts in slab 1 only: in slab 2 the flow only decays (viscous wall friction)
    check(0.8 * q[0] < q[1] < q[0], f"pressure off after 0.1 ms: Q(0.2 ms) = {q[1]:.4e} m^3/s, a little below Q(0.1 ms)")
    bad = write_case(open(rigid).read().replace(f"pressure: {P}, ", ""))
    r = fsirun(bad, timeout=60)
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "fluid_inlet_type = traction" in errs[0] and "pressure" in errs[0], f"a traction inlet without a pressure: {errs}")


def mismatch():
    m = meshes()
    r = fsirun(COARSE, m[0], m[1], "-solid_mesh", case("pulse-tube", "tet-coarse-solid.msh"), "-time_steps", "1", timeout=120)
    errs = r.error_lines()
    check(r.rc != 0 and errs and "interface" in errs[0], f"a solid whose interface is not the fluid's wall is refused: {errs[:1]}")
    check(r.summary and r.summary["status"] == "failed", "summary.json says failed")


def ica_flow(t, mean=4.0e-6, ramp=0.1):
    """The inflow of cases/stl-artery (and cases/ica): the ICA waveform's Fourier series (20 modes),
    scaled to the mean flow, times the inlet's cosine ramp (fluid/fluidsolver.c FluidRamp)."""
    w = 2 * math.pi / ICA_PERIOD
    q = 1.0 + sum(a * math.cos(k * w * t) + b * math.sin(k * w * t) for k, a, b in ica_waveform())
    return mean * q * (1 if t >= ramp else (1 - math.cos(math.pi * t / ramp)) / 2)


def stl_artery():
    r = fsirun(case("stl-artery", "rigid.yaml"), "-time_steps", "3", timeout=600)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", "the rigid scene on the STL meshes ends ok")
    for row in r.csv("fluid.csv"):
        t, qin, qout = float(row["time"]), float(row["inlet_flow"]), float(row["outlet_flow"])
        want = ica_flow(t)
        # 3%: the Womersley profile's flux on the discrete inlet (fluid/README.md: the discrete inflow
        # lies up to 3% under the waveform where the profile's wall layer is not resolved)
        check(abs(qin / want - 1) < 0.03, f"t = {t:.2f} s: inflow {qin:.4e} m^3/s is the waveform's {want:.4e} within 3% ({100 * (qin / want - 1):+.2f}%)")
        # a rigid wall stores nothing: what flows in flows out, to 1e-3 of the mean flow (4 mL/s). The
        # mismatch is the sum of the continuity rows' residual, which Newton's tolerance bounds in
        # absolute terms: in the first slab from rest (the flow 1% of its mean, the residual 1e-4 ->
        # 8e-11) it is 2e-9 m^3/s, 4% of that slab's tiny flow (+0.4% with asm, -4.4% with amg); from
        # the second slab on it is 1e-5 of the flow
        check(abs(qout - qin) < 1e-3 * 4.0e-6, f"t = {t:.2f} s: outflow {qout:.6e} = inflow {qin:.6e} within 1e-3 of the mean flow")
    steps = 2
    e = fsirun(case("stl-artery", "elastic.yaml"), "-time_steps", str(steps), timeout=900)
    converged(e, steps)
    sol = e.csv("solid.csv")
    first = [row for row in sol if int(row["step"]) == 1]
    check(len(first) == 1 and float(first[0]["max_displacement_m"]) == 0.0, "the first step's load is the wall's prestress: no displacement then")
    check(0 < e.summary["max_displacement_m"] < 1e-4, f"then the wall moves with the change of pressure ({e.summary['max_displacement_m']:.3e} m)")


def bifurcation():
    """A branching artery on the STL path (cases/bifurcation: lumen.stl through stl2meshes, two
    outlets, an RC Windkessel each), both scenes."""
    r = fsirun(case("bifurcation", "rigid.yaml"), "-time_steps", "3", timeout=600)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", "the rigid scene on the branching STL meshes ends ok")
    for row in r.csv("fluid.csv"):
        t, qin = float(row["time"]), float(row["inlet_flow"])
        q1, q2 = float(row["outlet_1_flow"]), float(row["outlet_2_flow"])
        # the inflow as in stl_artery (3%: the Womersley profile on the discrete inlet); a rigid wall stores
        # nothing, so the two daughters carry all of it
        check(abs(qin / ica_flow(t) - 1) < 0.03, f"t = {t:.2f} s: inflow {qin:.4e} m^3/s is the ramped waveform's within 3%")
        check(q1 > 0 and q2 > 0 and abs(q1 + q2 - qin) < 1e-3 * 4.0e-6, f"t = {t:.2f} s: outlet_1 {q1:.4e} + outlet_2 {q2:.4e} = inflow {qin:.4e} m^3/s")
    steps = 2
    e = fsirun(case("bifurcation", "elastic.yaml"), "-time_steps", str(steps), timeout=900)
    converged(e, steps, first_iteration="residual")  # as elastic.yaml
    rows = e.csv("fluid.csv")
    sol = e.csv("solid.csv")
    first = [row for row in sol if int(row["step"]) == 1]
    check(len(first) == 1 and float(first[0]["max_displacement_m"]) == 0.0, "the first step's load is the wall's prestress: no displacement then")
    check(0 < e.summary["max_displacement_m"] < 1e-4, f"then the wall moves with the change of pressure ({e.summary['max_displacement_m']:.3e} m)")
    # what the moving wall stores: inflow - outflow = dV/dt of the fluid's mesh (the space-time slab conserves
    # mass on the moving mesh, fluid-moving), to 1e-3 of the mean flow (4 mL/s) as in stl_artery: GMRES to
    # 1e-4 leaves 4e-11 m^3/s in the first slab; the second step's dV/dt, 4.8e-8, is 12 times the bound
    v = e.summary["fluid_volume_initial_m3"]
    for row in rows:
        qin, qout, vn = float(row["inlet_flow"]), float(row["outlet_1_flow"]) + float(row["outlet_2_flow"]), float(row["volume_m3"])
        dv = (vn - v) / 0.01  # elastic.yaml's dt
        check(abs(qin - qout - dv) < 1e-3 * 4.0e-6, f"t = {row['time']} s: inflow - outflow {qin - qout:+.4e} = dV/dt {dv:+.4e} m^3/s (the wall stores it)")
        v = vn


def pulse_speed():
    """Issue 6's proof 1 in ctest. Coarser than the case in time as well as space: dt = 2e-4 s (the
    case's 1e-4 s takes twice the steps; the front is then 4.645 m/s on this pair, -8.3 %, against
    4.857 m/s at 2e-4 s, cases/pulse-tube/README.md), so the 3 stations' peaks fall inside 55 steps.
    The same run continued from its step 45 gives the same peaks (the probes' history carried: two of the
    three stations peak before it)."""
    steps, cut_step = 55, 45
    r = fsirun(FULL, *meshes(), "-time_dt", "2e-4", "-time_steps", str(steps), "-checkpoint_interval", str(cut_step), timeout=500)
    rows = converged(r, steps)
    s = r.summary
    front, peak = check_speeds(s)
    st = (0.0125, 0.025, 0.0375)  # the case file's wall_probes
    th = [s[f"probe_{k}_half_peak_time_s"] for k in range(3)]
    tp = [s[f"probe_{k}_peak_time_s"] for k in range(3)]
    check(th[0] < th[1] < th[2] and tp[0] < tp[1] < tp[2], f"the pulse passes the stations in order (half-peak at {[round(t * 1e3, 2) for t in th]} ms)")
    c01, c12 = (st[1] - st[0]) / (th[1] - th[0]), (st[2] - st[1]) / (th[2] - th[1])
    # a linear wave in a uniform tube keeps its speed: no end effect 12.5 mm from the clamps (their
    # bending layer is sqrt(R h) = 2 mm); 10 % is the budget of the speed check itself
    check(abs(c12 / c01 - 1) < 0.10, f"the front keeps its speed along the tube: {c01:.3f} then {c12:.3f} m/s")
    u0, want = s["probe_0_peak_radial_m"], P / K_LAME
    # the wall's compliance: the pulse's 1333.2 Pa over the thick ring's lumen stiffness (the thin-wall
    # E h / R^2 would give 1.11e-4 m, 15 % less)
    check(abs(u0 / want - 1) < 0.10, f"the wall at 12.5 mm bulges by the thick ring's p / K = {want:.3e} m within 10%: {u0:.3e} m")
    # continued from step 45 (the run's checkpoint, its state-previous files), the last 10 steps give the
    # same peaks and speeds: the probes' history before step 45 comes from the fluid.csv it carries
    import shutil
    cut = tempfile.mkdtemp(prefix="fsitest-speed-")
    shutil.copytree(r.outdir, cut, dirs_exist_ok=True)
    for role in ("coupler", "fluid", "solid", "meshmotion"):
        os.replace(os.path.join(cut, f"{role}-state-previous.h5"), os.path.join(cut, f"{role}-state.h5"))
    c = fsirun(FULL, *meshes(), "-time_dt", "2e-4", "-time_steps", str(steps - cut_step), "-continue_from", cut, timeout=350)
    converged(c, steps)
    check(s["probe_1_peak_time_s"] < cut_step * 2e-4 < s["probe_2_peak_time_s"],
          f"probes 0 and 1 peak before step {cut_step} ({1e3 * s['probe_1_peak_time_s']:.2f} ms), probe 2 after it ({1e3 * s['probe_2_peak_time_s']:.2f} ms): "
          "the continued run has the first two only from the history it carries")
    keys = ["wave_speed_m_s", "wave_speed_half_peak_m_s"] + [f"probe_{k}_{w}" for k in range(3) for w in ("peak_time_s", "half_peak_time_s")]
    worst = max(abs(c.summary.get(k, 0) / s[k] - 1) for k in keys)
    check(worst < 1e-6, f"{cut_step} + {steps - cut_step} steps (continue_from): the peaks and speeds of the whole run, within {worst:.1e} "
          f"(speed {c.summary.get('wave_speed_m_s', float('nan')):.4f} m/s; probe 1 peaks at {1e3 * c.summary.get('probe_1_peak_time_s', float('nan')):.2f} ms, before step {cut_step})")
    its = [int(x["iterations"]) for x in rows]
    print(f"figures: front {front:.3f} m/s ({front / C_L - 1:+.1%} thick, {front / C_MK - 1:+.1%} thin), peak {peak:.3f} m/s "
          f"({peak / C_L - 1:+.1%} thick, {peak / C_MK - 1:+.1%} thin), iterations mean {sum(its) / len(its):.2f} max {max(its)}, wall {r.seconds:.0f} s")


def no_leaks():
    """All four executables free what they allocate through PETSc: -malloc_dump lists every block
    still held at PetscFinalize, one line '[rank] N bytes func() at file:line' each; in a run from rest and
    in one continued from its state files (on 2 ranks: its output carries the first run's, rewritten
    in the new row order). The continued run, which goes through everything the first does and the
    continuation besides, also runs under -malloc_debug: the whole heap checked at every PetscMalloc and
    PetscFree, and fresh memory filled with NaN (22 s against 4.7 s for the first run's step, which
    -malloc_dump alone still traces and checks block by block at each free)."""
    out = ("-fluid_output_interval", "1", "-solid_output_every", "1")
    r = fsirun(COARSE, *meshes(), "-time_steps", "1", *out, "-malloc_dump", timeout=240)
    converged(r, 1)
    held = [l for l in r.err.splitlines() + r.out.splitlines() if re.match(r"^\[\s*\d+\]\s*\d+ bytes ", l)]
    check(not held, f"nothing left allocated at exit in coupler, fluid, solid and meshmotion: {held[:6]}")
    c = fsirun(COARSE, *meshes(), "-time_steps", "1", "-continue_from", r.outdir, *out, "-launch_fluid_ranks", "2",
               "-launch_meshmotion_ranks", "2", "-malloc_debug", "-malloc_dump", timeout=240)
    converged(c, 2)  # its coupling.csv carries the first run's step
    held = [l for l in c.err.splitlines() + c.out.splitlines() if re.match(r"^\[\s*\d+\]\s*\d+ bytes ", l)]
    check(not held, f"nor in a run continued from its state files (continue_from), with the heap checked at every call: {held[:6]}")


def same_steps(full, part, name, tol=1e-6):
    """part (a continued run) holds full's history (its CSV files carry the rows of the run it
    continues): the same steps, numbered the same, the same block iterations per step, and fluid.csv
    and solid.csv within tol (relative to each column's largest value in full: the solvers' own
    tolerances, Newton 1e-9 and GMRES, are what a continued run may differ by; a step of the wrong
    state, or a lost predictor or IQN-ILS history, differs by 1e-2 or changes the iterations)."""
    fc, pc = full.csv("coupling.csv"), part.csv("coupling.csv")
    check([(x["step"], int(x["iterations"])) for x in fc] == [(x["step"], int(x["iterations"])) for x in pc],
          f"{name}: coupling.csv holds the uninterrupted run's steps, numbered the same, with its block iterations: {[int(x['iterations']) for x in pc]}")
    check(len(fc) == len(pc) and all(abs(float(a["time"]) - float(b["time"])) < 1e-12 for a, b in zip(fc, pc)),
          f"{name}: on the uninterrupted run's clock (t = {pc[0]['time']} to {pc[-1]['time']} s)")
    for file, keys in (("fluid.csv", ("inlet_flow", "max_wall_displacement_m", "max_mesh_displacement_m", "probe_0_radial_m", "probe_1_radial_m", "volume_m3")),
                       ("solid.csv", ("max_displacement_m", "kinetic_energy_j", "strain_energy_j"))):
        f, q = full.csv(file), part.csv(file)
        worst = 0
        for key in keys:
            scale = max(abs(float(x[key])) for x in f)
            worst = max([worst] + [abs(float(a[key]) - float(b[key])) / scale for a, b in zip(f, q)])
        same = len(q) == len(f) and [x["step"] for x in f] == [x["step"] for x in q]
        check(same and worst < tol, f"{name}: {file} ({len(q)} rows; {', '.join(keys)}) within {worst:.1e} of the uninterrupted run's (tolerance {tol:g})")
    # the mesh motion's extremes are over its accepted steps, the rows of meshmotion.csv (which a continued
    # run carries), not over a step's intermediate block iterations (3e-4 larger on the first 3 steps here)
    for run in (full, part):
        rows = run.csv("meshmotion.csv")
        x, q = max(float(r["max_displacement"]) for r in rows), min(float(r["min_quality"]) for r in rows)
        sx, sq = run.summary["meshmotion_max_displacement_m"], run.summary["meshmotion_min_quality"]
        check(abs(sx - x) <= 1e-9 * x and abs(sq - q) <= 1e-9 * q,
              f"{name}: summary.json's mesh-motion extremes are meshmotion.csv's ({sx:.10g} / {x:.10g} m, quality {sq:.10g} / {q:.10g})")
    for key in ("coupling_iterations_mean", "coupling_iterations_max", "max_wss_pa", "max_displacement_m", "meshmotion_max_displacement_m",
                "meshmotion_min_quality", "meshmotion_min_jacobian_ratio", "fluid_volume_initial_m3"):
        a, b = full.summary[key], part.summary[key]
        check(abs(a - b) <= 1e-6 * abs(a), f"{name}: summary.json {key} over the whole history, {b:.6g} (uninterrupted {a:.6g})")


def same_fields(full, part, name, tol=1e-6):
    """part's fluid.xdmf and solid.xdmf index the uninterrupted run's output steps (the ones of the run
    it continues brought into its folder, on another partition rewritten in its row order), and every
    field of every step is full's within tol (relative to the field's largest value; by node id)."""
    import h5py
    import numpy as np

    def load(run, name):
        m = h5py.File(os.path.join(run.outdir, f"{name}-mesh.h5"), "r")
        vo, co = np.argsort(m["vertex_gid"][:].ravel()), np.argsort(m["cell_gid"][:].ravel())
        steps = [int(x) for x in re.findall(r'Grid Name="step (\d+)"', open(os.path.join(run.outdir, f"{name}.xdmf")).read())]
        out = {}
        for st in steps:
            with h5py.File(os.path.join(run.outdir, f"{name}-{st:06d}.h5"), "r") as h:
                out[st] = {k: v[:][vo] if v.shape[0] == len(vo) else v[:][co] for k, v in h.items()}
        return out
    for comp in ("fluid", "solid"):
        a, b = load(full, comp), load(part, comp)
        worst = max([0.0] + [float(np.max(np.abs(a[s][k] - b[s][k])) / max(float(np.max(np.abs(a[s][k]))), 1e-300))
                             for s in a if s in b for k in a[s] if k in b[s]])
        same = sorted(a) == sorted(b) and all(sorted(a[s]) == sorted(b[s]) for s in a)
        check(same and worst < tol, f"{name}: {comp}.xdmf holds the uninterrupted run's output steps {sorted(b)}, every field within {worst:.1e}")


def same_averages(full, part, first, name):
    """The time-averaged WSS and the OSI of a continued run are over the run it continues as well:
    max_tawss_pa and max_osi as the uninterrupted run's (1e-6), over its whole time; the first part's
    own averages differ (the test's control)."""
    f, p, a = full.summary, part.summary, first.summary
    d = max(abs(p["max_tawss_pa"] / f["max_tawss_pa"] - 1), abs(p["max_osi"] - f["max_osi"]))  # OSI in [0, 1/2]: absolute
    check(abs(p["wss_average_seconds"] - f["wss_average_seconds"]) < 1e-12 and d < 1e-6 and abs(a["max_tawss_pa"] / f["max_tawss_pa"] - 1) > 1e-3,
          f"{name}: TAWSS and OSI over all {1e3 * p['wss_average_seconds']:.2f} ms (max {p['max_tawss_pa']:.6g} Pa, OSI {p['max_osi']:.4g}; "
          f"uninterrupted {f['max_tawss_pa']:.6g} Pa, {f['max_osi']:.4g}; the first part alone {a['max_tawss_pa']:.6g} Pa)")


def continued():
    """continue_from (common/fsistate.h): a coupled run continued from the state files of a shorter
    one is the uninterrupted run, on other rank counts too; a run stopped between its components'
    checkpoints continues from the latest step they all have; bad continuations are one line each."""
    opts = meshes()
    fields = ("-fluid_output_interval", "2", "-solid_output_every", "2")
    full = fsirun(COARSE, *opts, "-time_steps", "6", *fields, timeout=240)
    converged(full, 6)
    full8 = fsirun(COARSE, *opts, "-time_steps", "8", *fields, timeout=240)
    converged(full8, 8)
    first = fsirun(COARSE, *opts, "-time_steps", "3", "-checkpoint_interval", "2", *fields, timeout=240)
    converged(first, 3)
    names = sorted(f for f in os.listdir(first.outdir) if f.endswith(".h5") and "state" in f)
    want = sorted(f"{r}-state{g}.h5" for r in ("coupler", "fluid", "solid", "meshmotion") for g in ("", "-previous"))
    check(names == want, f"every component wrote its state at step 2 (checkpoint_interval) and 3 (the end): {names}")
    # continued by no steps: summary.json still has the whole-run figures of the history it carries
    zero = fsirun(COARSE, *opts, "-time_steps", "0", "-continue_from", first.outdir, timeout=120)
    keys = ("max_wss_pa", "max_displacement_m", "max_wall_displacement_m", "max_mesh_displacement_m", "coupling_iterations_mean")
    same = zero.rc == 0 and zero.summary and all(k in zero.summary and abs(zero.summary[k] - first.summary[k]) <= 1e-9 * abs(first.summary[k]) for k in keys)
    check(same, f"a continuation of 0 steps: summary.json has the first run's {', '.join(keys)} ({zero.summary and {k: zero.summary.get(k) for k in keys}})")
    more = fsirun(COARSE, *opts, "-time_steps", "3", "-continue_from", first.outdir, *fields, "-checkpoint_interval", "2",
                  "-launch_fluid_ranks", "2", "-launch_meshmotion_ranks", "2", timeout=240)
    converged(more, 6)
    check("coupler: step 1/3 t = 0.0004 s (4/6 of the run)" in more.out, "its progress lines say where it is in the whole run (step 1/3 ... 4/6 of the run)")
    import h5py
    gens = {r: [round(float(h5py.File(os.path.join(more.outdir, f"{r}-state{g}.h5"), "r").attrs["time"]) / 1e-4) for g in ("-previous", "")]
            for r in ("coupler", "fluid", "solid", "meshmotion")}
    check(all(v == [4, 6] for v in gens.values()), f"the continued run checkpoints at the history's steps 4 and 6 (checkpoint_interval 2), as the uninterrupted run would: {gens}")
    same_steps(full, more, "3 + 3 steps (fluid and mesh motion on 2 ranks in the second)")
    same_fields(full, more, "3 + 3 steps")
    same_averages(full, more, first, "3 + 3 steps")
    further = fsirun(COARSE, *opts, "-time_steps", "2", "-continue_from", more.outdir, *fields, timeout=240)
    converged(further, 8)
    same_steps(full8, further, "3 + 3 + 2 steps (the third part on 1 rank again)")
    same_fields(full8, further, "3 + 3 + 2 steps")
    # killed: a run with a checkpoint every step, stopped (SIGTERM to mpirun) in its fourth step, goes on
    # from the last step its components all wrote, to the uninterrupted run's end
    import signal
    import subprocess
    import time
    killed = tempfile.mkdtemp(prefix="fsitest-killed-")
    p = subprocess.Popen([os.path.join(BIN, "fsirun"), COARSE, "-output", killed, *opts, "-time_steps", "6", "-checkpoint_interval", "1", *fields],
                         stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL, cwd=killed, start_new_session=True)
    t0, log = time.time(), os.path.join(killed, "coupling.csv")
    while time.time() - t0 < 240 and p.poll() is None and (not os.path.exists(log) or len(open(log).readlines()) < 4):
        time.sleep(0.05)
    os.killpg(p.pid, signal.SIGTERM)
    try:
        rc = p.wait(timeout=60)
    except subprocess.TimeoutExpired:
        os.killpg(p.pid, signal.SIGKILL)
        fail("the stopped run's mpirun did not end within 60 s of SIGTERM")
    left, t1 = True, time.time()
    while left and time.time() - t1 < 30:  # every process of the job ends: none waits for the others forever
        try:
            os.killpg(p.pid, 0)
            time.sleep(0.2)
        except ProcessLookupError:
            left = False
    if left:
        os.killpg(p.pid, signal.SIGKILL)
    done = len(open(log).readlines()) - 1
    check(rc != 0 and 3 <= done < 6 and not left, f"the run was stopped after {done} of its 6 steps (exit {rc}), and no process of it was left")
    dry = fsirun(COARSE, *opts, "-continue_from", killed, dry_run=True)
    m = re.search(r"continuing the run of .* from t = ([0-9.e+-]+) s", dry.err)
    check(dry.rc == 0 and m, f"fsirun names the time it continues from: {m[0] if m else dry.err[-300:]}")
    k = round(float(m[1]) / 1e-4)
    check(done - 1 <= k <= done + 1, f"the step it continues from, {k}, is the last one the stopped run finished ({done}) or next to it")
    rest = fsirun(COARSE, *opts, "-time_steps", str(6 - k), "-continue_from", killed, *fields, timeout=240)
    rows = converged(rest, 6)
    check(abs(float(rows[-1]["time"]) - 6e-4) < 1e-12, f"continued from step {k} to the end, t = {rows[-1]['time']} s")
    same_steps(full, rest, "killed and continued")
    # the fluid alone (the rigid scene): its state file alone, on its own clock
    rigid = ["-scene", "rigid", "-fluid_output_interval", "0"]
    ra = fsirun(COARSE, *opts, *rigid, "-time_steps", "6", timeout=120)
    rb = fsirun(COARSE, *opts, *rigid, "-time_steps", "3", timeout=120)
    rc = fsirun(COARSE, *opts, *rigid, "-time_steps", "3", "-continue_from", rb.outdir, timeout=120)
    fa, fc = ra.csv("fluid.csv"), rc.csv("fluid.csv") if rc.rc == 0 else []
    dq = max(abs(float(a["inlet_flow"]) - float(c["inlet_flow"])) / abs(float(a["inlet_flow"])) for a, c in zip(fa, fc)) if len(fc) == 6 else 1
    check(len(fc) == 6 and [(x["step"], x["time"]) for x in fc] == [(x["step"], x["time"]) for x in fa] and dq < 1e-6,
          f"rigid scene, 3 + 3 steps: fluid.csv holds the uninterrupted run's 6 steps, the inflow within {dq:.1e}")
    same_averages(ra, rc, rb, "rigid scene, 3 + 3 steps")
    check("step 3/3 t = 0.0006 s (6/6 of the run)" in rc.out, "the fluid alone says where it is in the whole run too (step 3/3 ... 6/6 of the run)")
    # the wall killed while it wrote step 3's file: its step-2 file is its newest, the others have 3 and 2
    import shutil
    cut = tempfile.mkdtemp(prefix="fsitest-cut-")
    shutil.copytree(first.outdir, cut, dirs_exist_ok=True)  # the stopped run's folder, its output up to step 3 with it
    os.replace(os.path.join(cut, "solid-state-previous.h5"), os.path.join(cut, "solid-state.h5"))
    late = fsirun(COARSE, *opts, "-time_steps", "4", "-continue_from", cut, *fields, timeout=240)
    converged(late, 6)
    same_steps(full, late, "stopped between the checkpoints of step 3: from step 2")
    # no step common to all: the coupler's files are both of step 3 now
    shutil.copy(os.path.join(cut, "coupler-state.h5"), os.path.join(cut, "coupler-state-previous.h5"))
    os.remove(os.path.join(cut, "solid-state-previous.h5")) if os.path.exists(os.path.join(cut, "solid-state-previous.h5")) else None
    for o in ("coupler-state.h5", "coupler-state-previous.h5"):
        shutil.copy(os.path.join(first.outdir, "coupler-state.h5"), os.path.join(cut, o))
    bad = [("no step common to all", [cut], "different steps"),
           ("a folder without state files", [tempfile.mkdtemp(prefix="fsitest-empty-")], "no readable coupler-state.h5"),
           ("time_start with continue_from", [first.outdir, "-time_start", "0.5"], "drop time_start"),
           ("the output folder itself", [first.outdir, "-output", first.outdir], "another output folder"),
           ("other wall probes (their histories are carried)", [first.outdir, "-fluid_wall_probes", "0.01,0.03"], "keep its wall_probes")]
    for what, args, text in bad:
        r = fsirun(COARSE, *opts, "-time_steps", "1", "-continue_from", *args, timeout=120)
        lines = r.error_lines()
        check(r.rc != 0 and lines and text in lines[0], f"{what}: one error line ({lines[0] if lines else r.err[-300:]})")
    # a run that wrote no mesh-motion field step (output_interval beyond its steps) has no index to carry:
    # that is no loss, and no note; with its field files there but its index gone, the note says so
    none = ("-meshmotion_output_interval", "5")
    a = fsirun(COARSE, *opts, "-time_steps", "1", *none, timeout=120)
    b = fsirun(COARSE, *opts, "-time_steps", "1", "-continue_from", a.outdir, *none, timeout=120)
    notes = [l for l in b.err.splitlines() if "note:" in l]
    check(a.rc == 0 and b.rc == 0 and not notes, f"continued from a run without mesh-motion fields: no note ({notes})")
    lost = tempfile.mkdtemp(prefix="fsitest-lost-")
    shutil.copytree(first.outdir, lost, dirs_exist_ok=True)
    os.remove(os.path.join(lost, "solid.xdmf"))
    c = fsirun(COARSE, *opts, "-time_steps", "1", "-continue_from", lost, *fields, timeout=120)
    notes = [l for l in c.err.splitlines() if "note:" in l]
    check(c.rc == 0 and len(notes) == 1 and "solid.xdmf is missing" in notes[0], f"continued from a folder whose solid.xdmf is gone, beside its field files: one note ({notes})")


TESTS = {f.__name__: f for f in (pulse_tube, ranks, jacobian_keep, traction_inlet, mismatch, stl_artery, bifurcation, no_leaks, pulse_speed, continued)}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_fsi.py " + " | ".join(TESTS))
    TESTS[sys.argv[1]]()
