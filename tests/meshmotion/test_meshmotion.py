"""fsi-meshmotion on a straight pipe (cases/meshmotion-pipe/pipe.geo, R = 2 mm, L = 20 mm, elements
of h/3 at the wall growing to h inside), meshed by gmsh at test time. Usage: test_meshmotion.py TEST.

The wall motion is the case's prescribed one (meshmotion_motion_*), a sine profile that reaches its
amplitude at the last step (t = 0.25 s, period 1 s). Runs start fsi-meshmotion with mpirun directly
(it runs alone without a coupler) or through fsirun in the prescribed scene with mm-fluid-standin."""
import csv
import math
import os
import subprocess
import sys
import tempfile
import time

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import BIN, SOURCE, Run, check, check_outflow_volume, fail, fsirun, write_case  # noqa: E402

R, L = 2e-3, 20e-3
GEO = os.path.join(SOURCE, "cases", "meshmotion-pipe", "pipe.geo")
MPIRUN = os.environ.get("FSI_MPIRUN", os.path.join(SOURCE, "tests", "run-mpi"))
GMSH = os.environ.get("GMSH", "gmsh")
WORK = tempfile.mkdtemp(prefix="fsimm-")


def mesh(kind="tet", h=0.8e-3):
    """A pipe mesh of tetrahedra or hexahedra, made by gmsh once per build folder (FSI_WORK; once per test
    without it), under a name that holds a digest of pipe.geo, so that an edited script is meshed anew.
    Written to a temporary name and moved: a test running beside never reads half a file."""
    import hashlib
    digest = hashlib.sha1(open(GEO, "rb").read()).hexdigest()[:10]
    folder = os.environ.get("FSI_WORK") or WORK
    path = os.path.join(folder, f"pipe-{kind}-h{h:g}-{digest}.msh")
    if not os.path.exists(path):
        os.makedirs(folder, exist_ok=True)
        tmp = tempfile.mkdtemp(dir=folder)
        part = os.path.join(tmp, "pipe.msh")
        cmd = [GMSH, "-3", "-format", "msh41", "-setnumber", "h", str(h), "-setnumber", "hex", "1" if kind == "hex" else "0", GEO, "-o", part]
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=60)
        if p.returncode != 0 or not os.path.exists(part):
            fail("gmsh failed: " + " ".join(cmd) + "\n" + p.stdout[-2000:] + p.stderr[-2000:])
        os.replace(part, path)
        os.rmdir(tmp)
    return path


CASE = """scene: prescribed
output: out
time: {{dt: {dt}, steps: {steps}}}
fluid:
  mesh: {mesh}
meshmotion:
  motion_type: sine
  motion_period: 1
  output_interval: 0
  ksp_rtol: 1.0e-12
"""


def case(kind="tet", steps=4):
    return write_case(CASE.format(dt=0.25 / steps, steps=steps, mesh=mesh(kind)))


def meshmotion(case_file, *options, ranks=1, timeout=120):
    """fsi-meshmotion alone (no coupler: it drives its own time loop)."""
    outdir = tempfile.mkdtemp(prefix="fsimm-out-", dir=WORK)
    cmd = [MPIRUN, "-np", str(ranks), os.path.join(BIN, "fsi-meshmotion"), case_file, "-output", outdir, *options]
    t0 = time.time()
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout, cwd=outdir)
    r = Run(p.returncode, p.stdout, p.stderr, outdir, time.time() - t0)
    print("$ " + " ".join(cmd[1:]) + f"  -> exit {r.rc} in {r.seconds:.1f} s", flush=True)
    if r.rc != 0:
        sys.stdout.write("stderr:\n" + r.err[-3000:] + "\n")
    return r


def figures(r):
    s = r.summary
    return {k: s["meshmotion_" + k] for k in ("min_quality_initial", "min_quality", "min_quality_ratio", "min_jacobian_ratio", "ksp_iterations_mean", "max_displacement_m")}


def chi_table(motion, amplitude, what):
    """Runs chi = 0, 1, 2 on both meshes; prints the table; checks the proof of the issue."""
    rows = {}
    for kind in ("tet", "hex"):
        c = case(kind)
        for chi in (0, 1, 2):
            r = meshmotion(c, f"-meshmotion_motion_{motion}", str(amplitude), "-meshmotion_chi", str(chi))
            check(r.rc == 0 and r.summary["status"] == "ok", f"{kind}, chi = {chi}: {what} runs")
            rows[kind, chi] = figures(r)
            # interior nodes may move further than the wall: with chi > 0 they also slide axially; the
            # hex mesh has no node layer exactly at mid-length (largest bend sin(pi 12/25) = 0.998)
            check(rows[kind, chi]["max_displacement_m"] >= 0.99 * abs(amplitude), f"{kind}, chi = {chi}: the wall moved by {abs(amplitude) * 1e3:.2f} mm (largest mesh displacement {rows[kind, chi]['max_displacement_m'] * 1e3:.3f} mm)")
    print(f"\n{what}: minimum element quality (mean ratio) at the largest motion")
    print("mesh chi  q_min_initial  q_min   q_min/q_initial  min_e(q_e/q_e0)  min_e(J_e/J_e0)  CG-its/solve")
    for (kind, chi), f in rows.items():
        print(f"{kind:4s} {chi:3d}  {f['min_quality_initial']:13.4f}  {f['min_quality']:.4f}  {f['min_quality'] / f['min_quality_initial']:15.3f}  {f['min_quality_ratio']:15.3f}  {f['min_jacobian_ratio']:15.3f}  {f['ksp_iterations_mean']:12.1f}")
    print()
    for kind in ("tet", "hex"):
        f0, f1 = rows[kind, 0], rows[kind, 1]
        check(f1["min_quality"] >= 0.5 * f1["min_quality_initial"], f"{kind}: chi = 1 keeps the minimum quality {f1['min_quality']:.4f} >= half the initial {f1['min_quality_initial']:.4f}")
        check(all(rows[kind, chi]["min_jacobian_ratio"] > 0 for chi in (0, 1, 2)), f"{kind}: no inverted element for chi = 0, 1, 2")
    # the tetrahedral mesh's worst elements are the small ones near the wall: stiffening them wins;
    # in the hexahedral mesh the worst element sits at the axis, where the motion is a translation
    check(rows["tet", 1]["min_quality"] > rows["tet", 0]["min_quality"], f"tet: chi = 1 beats chi = 0 ({rows['tet', 1]['min_quality']:.4f} > {rows['tet', 0]['min_quality']:.4f})")
    check(rows["hex", 1]["min_quality"] >= rows["hex", 0]["min_quality"] - 1e-12, f"hex: chi = 1 no worse than chi = 0 ({rows['hex', 1]['min_quality']:.4f} >= {rows['hex', 0]['min_quality']:.4f})")
    return rows


def expand():
    chi_table("radial", 0.2 * R, "wall expanded radially by 20% of R")


def bend():
    chi_table("bend", 0.2 * 2 * R, "axis bent, mid-section moved by 20% of D")


def read_final(r):
    with open(os.path.join(r.outdir, "meshmotion-final.csv")) as f:
        return {int(row["gid"]): tuple(float(row[k]) for k in ("ux", "uy", "uz")) for row in csv.DictReader(f)}


def ranks():
    for kind in ("tet", "hex"):
        c = case(kind)
        opts = ("-meshmotion_motion_radial", str(0.2 * R), "-meshmotion_motion_bend", str(0.4 * R), "-meshmotion_final_displacement")
        r1 = meshmotion(c, *opts, ranks=1)
        r2 = meshmotion(c, *opts, ranks=2)
        check(r1.rc == 0 and r2.rc == 0, f"{kind}: expansion and bend together run on 1 and 2 ranks")
        u1, u2 = read_final(r1), read_final(r2)
        check(len(u1) == len(u2) and set(u1) == set(u2), f"{kind}: both runs report the same {len(u1)} vertices")
        umax = max(max(abs(c) for c in v) for v in u1.values())
        diff = max(max(abs(a - b) for a, b in zip(u1[g], u2[g])) for g in u1)
        check(diff <= 1e-8 * umax, f"{kind}: 1 and 2 ranks agree to {diff / umax:.1e} relative (<= 1e-8)")
        for k in ("min_quality", "min_jacobian_ratio"):
            a, b = r1.summary["meshmotion_" + k], r2.summary["meshmotion_" + k]
            check(abs(a - b) <= 1e-8 * abs(a), f"{kind}: {k} {a:.10f} on 1 rank, {b:.10f} on 2")
        rows = r2.csv("meshmotion.csv")
        check(len(rows) == 4 and [int(x["step"]) for x in rows] == [0, 1, 2, 3], f"{kind}: meshmotion.csv has one row per step, numbered as the coupler's")
        print(f"{kind}: CG+GAMG iterations per solve {[int(float(x['ksp_iterations'])) for x in rows]} on 2 ranks, {r1.summary['meshmotion_ksp_iterations_mean']} mean on 1")


def matrix_lag():
    """-meshmotion_matrix_lag 4: the matrix (and GAMG) of every 4th step's configuration, kept in
    between. The wall expanded by 10% of R in 8 steps: 2 assemblies instead of 8, the wall nodes where
    the wall puts them (exact, as with every step's matrix), the interior within a few percent of the
    per-step motion's largest displacement (the kept matrix is that of a configuration up to 3 steps
    = 3.75% of R of wall motion back, so its stiffening differs by about that strain) and the mesh
    as good (minimum quality and Jacobian ratio within 1%)."""
    c = write_case(CASE.format(dt=0.25 / 8, steps=8, mesh=mesh("tet")))
    opts = ("-meshmotion_motion_radial", str(0.1 * R), "-meshmotion_final_displacement")
    r1 = meshmotion(c, *opts)
    r4 = meshmotion(c, *opts, "-meshmotion_matrix_lag", "4")
    check(r1.rc == 0 and r4.rc == 0, "lag 1 and lag 4 run")
    check(r1.summary["meshmotion_assemblies"] == 8 and r4.summary["meshmotion_assemblies"] == 2,
          f"assemblies: {r1.summary['meshmotion_assemblies']:g} and {r4.summary['meshmotion_assemblies']:g} (8 and 2)")
    u1, u4 = read_final(r1), read_final(r4)
    umax = max(max(abs(c) for c in v) for v in u1.values())
    with open(os.path.join(r1.outdir, "meshmotion-final.csv")) as f:  # the wall: the nodes at radius R of the mesh file
        wall = [int(row["gid"]) for row in csv.DictReader(f) if abs(math.hypot(float(row["x"]), float(row["y"])) - R) < 1e-6 * R]
    diff = max(max(abs(a - b) for a, b in zip(u1[g], u4[g])) for g in u1)
    wdiff = max(max(abs(a - b) for a, b in zip(u1[g], u4[g])) for g in wall)
    print(f"{len(wall)} wall nodes; largest difference {diff / umax:.2e} of the largest displacement, on the wall {wdiff / umax:.1e}")
    check(len(wall) > 100 and wdiff <= 1e-10 * umax, f"the wall nodes where the wall puts them ({wdiff / umax:.1e} relative)")
    check(diff <= 0.05 * umax, f"the interior within 5% of the largest displacement ({diff / umax:.2e})")
    for k in ("min_quality", "min_jacobian_ratio"):
        a, b = r1.summary["meshmotion_" + k], r4.summary["meshmotion_" + k]
        check(abs(a - b) <= 0.01 * a, f"{k}: {a:.4f} with every step's matrix, {b:.4f} with lag 4")


def invert():
    # the wall pushed through the axis: 1.2 R inwards in one step
    c = case("tet", steps=1)
    r = meshmotion(c, "-meshmotion_motion_radial", str(-1.2 * R))
    check(r.rc != 0, "a motion that inverts elements ends the run with a non-zero exit")
    errs = r.error_lines()
    check(len(errs) == 1, f"one error line: {errs}")
    e = errs[0]
    check("fsi-meshmotion" in e and "inverted element" in e and "(step 0)" in e and " at (" in e, "it names the component, the step, the count and the place")
    n = int(e.split(" has ")[1].split(" inverted")[0])
    check(n > 0, f"{n} inverted elements")
    check(r.summary is not None and r.summary["status"] == "failed" and "inverted" in r.summary["reason"], "summary.json says failed, with the reason")
    rows = r.csv("meshmotion.csv")
    check(len(rows) == 1 and int(float(rows[0]["inverted"])) == n and float(rows[0]["min_jacobian"]) < 0, "meshmotion.csv has the failing step's row (count, negative Jacobian)")


def scene():
    text = open(case("tet", steps=4)).read() + "launch:\n  fluid: {exe: mm-fluid-standin, ranks: 2}\n  meshmotion: {ranks: 2}\n"
    c = write_case(text.replace("  motion_period: 1\n", f"  motion_period: 1\n  motion_radial: {0.2 * R}\n"))
    r = fsirun(c, timeout=120)
    check(r.rc == 0, "the prescribed scene runs: fsirun starts mm-fluid-standin and fsi-meshmotion, 2 ranks each")
    vols = {}
    for line in r.out.splitlines():
        w = line.split()
        if line.startswith("mm-fluid-standin: step") and "volume" in w:  # not the progress lines
            vols[int(w[2])] = (float(w[4]), float(w[6]))  # t, volume
    check(sorted(vols) == [-1, 0, 1, 2, 3], f"the fluid received the vertex ids and a displacement every step: {sorted(vols)}")
    # wall nodes lie on the cylinder and move radially, the ends slide in their planes: the moved
    # polyhedral volume is the initial one times ((R + a s(t)) / R)^2, exactly
    import math
    v0 = vols[-1][1]
    err = max(abs(vols[n][1] / v0 - ((R + 0.2 * R * math.sin(2 * math.pi * t)) / R) ** 2) for n, (t, _) in vols.items() if n >= 0)
    check(err < 1e-9, f"the fluid's moved mesh has the volume of the expanded pipe (error {err:.1e})")
    check(r.summary and r.summary["status"] == "ok" and r.summary["meshmotion_min_quality"] > 0, "summary.json (the fluid's, with meshmotion's figures) says ok")
    bad = write_case(text.replace("fluid: {exe: mm-fluid-standin, ranks: 2}", "fluid: {exe: mm-fluid-standin, ranks: 1}"))
    r = fsirun(bad, timeout=60)
    errs = r.error_lines()
    check(r.rc != 0 and any("same number of ranks" in e for e in errs), f"fluid on 1 rank, meshmotion on 2: a clear error: {errs[:1]}")


def coupled():
    # the real coupler between stand-ins for fluid and solid (mmstandin.c): the solid answers with
    # the wall expanded by 0.2 R sin(2 pi t), meshmotion reads it as its interface field
    c = write_case(f"""scene: elastic
output: out
time: {{dt: 0.0625, steps: 4}}
launch:
  fluid: {{exe: mm-fluid-standin, ranks: 2}}
  solid: {{exe: mm-solid-standin, ranks: 1}}
  meshmotion: {{ranks: 2}}
fluid:
  mesh: {mesh("tet")}
solid:
  standin_radial: {0.2 * R}
meshmotion:
  output_interval: 0
  ksp_rtol: 1.0e-12
""")
    r = fsirun(c, timeout=120)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", "elastic scene: coupler, stand-in fluid and solid, fsi-meshmotion on 2 ranks")
    check(r.summary["meshmotion_solves"] == r.summary["coupling_iterations_total"], f"one mesh-motion solve per block iteration ({r.summary['meshmotion_solves']:.0f})")
    last, v0 = {}, None
    for line in r.out.splitlines():
        w = line.split()
        if line.startswith("mm-fluid-standin: step -1"):
            v0 = float(w[6])
        elif line.startswith("mm-fluid-standin: step"):
            last[int(w[2])] = (int(w[4]), float(w[6]), float(w[8]))  # iteration, t, volume
    import math
    check(sorted(last) == [0, 1, 2, 3] and v0, "the fluid received the mesh of every block iteration")
    err = max(abs(v / v0 - ((R + 0.2 * R * math.sin(2 * math.pi * t)) / R) ** 2) for _, t, v in last.values())
    check(err < 1e-9, f"the converged iteration's mesh has the volume of the expanded pipe (error {err:.1e})")


def bad_input():
    c = case("tet", steps=1)
    for opts, words in ((("-meshmotion_chii", "1"), ("meshmotion_chii", "did you mean meshmotion_chi?")),
                        (("-meshmotion_chi", "-1"), ("meshmotion_chi = -1",)),
                        (("-meshmotion_slip", "wall"), ("not planar", "wall")),
                        (("-meshmotion_wall", "lumen"), ("lumen",)),
                        (("-meshmotion_motion_type", "cosine"), ("meshmotion_motion_type = cosine",))):
        r = meshmotion(c, *opts, timeout=60)
        errs = r.error_lines()
        check(r.rc != 0 and len(errs) == 1 and all(w in errs[0] for w in words), f"{' '.join(opts)}: {errs}")
    r = meshmotion(write_case(CASE.format(dt=0.1, steps=1, mesh=mesh("tet")).replace("  motion_type: sine\n", "")), timeout=60)
    errs = r.error_lines()
    check(r.rc != 0 and len(errs) == 1 and "no wall motion" in errs[0], f"alone without a prescribed motion: {errs}")


def fluid():
    """The prescribed scene with the real fsi-fluid (the fluid issue's test 3): the wall expands by
    a(t) = A sin(2 pi t / T), moved by fsi-meshmotion; with no inflow the outlet flow must be -dV/dt.
    The same run in two parts (continue_from) gives the same steps."""
    import math
    geo = os.path.join(SOURCE, "cases", "poiseuille", "pipe.geo")
    msh = os.path.join(WORK, "pipe-coarse.msh")
    cmd = [GMSH, "-3", geo, "-setnumber", "hex", "1", "-setnumber", "n", "4", "-setnumber", "nr", "2", "-setnumber", "nz", "12", "-format", "msh41", "-o", msh]
    p = subprocess.run(cmd, capture_output=True, text=True)
    if p.returncode != 0:
        fail("gmsh failed: " + " ".join(cmd) + "\n" + p.stdout[-2000:] + p.stderr[-2000:])
    case = os.path.join(SOURCE, "cases", "meshmotion-pipe", "fluid-radial.yaml")
    # a whole period (20 steps); its first 5 are the case's own run (time: steps: 5), the reference of the
    # continuations below
    f20 = fsirun(case, "-fluid_mesh", msh, "-time_steps", "20", timeout=300)
    check(f20.rc == 0 and f20.summary["status"] == "ok", "prescribed scene: fsirun starts fsi-fluid and fsi-meshmotion, the fluid takes the moved mesh")
    R, L, A, T, dt = 2e-3, 12e-3, 1e-4, 0.1, 0.005
    f = 16 / (2 * math.pi) * math.sin(2 * math.pi / 16)  # the mesh's 16-gon section over pi R^2

    def volume(t):
        return f * math.pi * (R + A * math.sin(2 * math.pi * t / T)) ** 2 * L

    all_rows = f20.csv("fluid.csv")
    check(len(all_rows) == 20, "20 steps")
    check_outflow_volume(all_rows, volume, dt)
    rows = all_rows[:5]
    check("meshmotion_min_quality" in f20.summary, "summary.json (the fluid's) carries meshmotion's figures")
    # continue_from without a coupler: 2 steps, then 3 more from their state files (the fluid's moved
    # mesh at t_n and the mesh motion's displacement) are the uninterrupted run's first 5 steps
    a = fsirun(case, "-fluid_mesh", msh, "-time_steps", "2", timeout=300)
    b = fsirun(case, "-fluid_mesh", msh, "-time_steps", "3", "-continue_from", a.outdir, timeout=300)
    check(a.rc == 0 and b.rc == 0, f"2 steps, then 3 from their state files (exit {a.rc}, {b.rc}; {b.error_lines()})")
    rb = b.csv("fluid.csv")  # the continued run's carries the first part's rows
    worst = max(abs(float(x["outlet_flow"]) - float(y["outlet_flow"])) / max(abs(float(z["outlet_flow"])) for z in rows) for x, y in zip(rows, rb))
    check(len(rb) == 5 and [x["step"] for x in rb] == [x["step"] for x in rows] and all(abs(float(x["time"]) - float(y["time"])) < 1e-12 for x, y in zip(rows, rb)) and worst < 1e-6,
          f"the continued run's fluid.csv holds the uninterrupted run's 5 steps: t = {', '.join(y['time'] for y in rb)} s, outlet flow within {worst:.1e}")
    mb = b.csv("meshmotion.csv")
    check([x["step"] for x in mb] == [str(k) for k in range(5)], f"and its meshmotion.csv steps 0 to 4: {[x['step'] for x in mb]}")
    # the whole period as 16 + 4: the mesh motion's extremes (the largest expansion at a quarter
    # period, the lowest quality at the largest contraction, three quarters) fall in the first part, so
    # the continued summary has them only from the rows it carries
    c16 = fsirun(case, "-fluid_mesh", msh, "-time_steps", "16", timeout=300)
    d4 = fsirun(case, "-fluid_mesh", msh, "-time_steps", "4", "-continue_from", c16.outdir, timeout=300)
    rows20 = f20.csv("meshmotion.csv")
    peak = max(range(len(rows20)), key=lambda k: float(rows20[k]["max_displacement"]))
    low = min(range(len(rows20)), key=lambda k: float(rows20[k]["min_quality"]))
    check(f20.rc == c16.rc == d4.rc == 0 and peak < 16 and low < 16, f"20 steps: the mesh moves most at step {peak} and its quality is lowest at step {low}, in the first 16")
    for key in ("meshmotion_max_displacement_m", "meshmotion_min_quality", "meshmotion_min_jacobian_ratio", "max_wall_displacement_m",
                "max_mesh_displacement_m"):
        x, y = f20.summary[key], d4.summary[key]
        check(abs(y - x) <= 1e-6 * abs(x), f"16 + 4 steps: summary.json {key} {y:.8g} over the whole run (uninterrupted {x:.8g})")

TESTS = {f.__name__: f for f in (expand, bend, ranks, matrix_lag, invert, scene, coupled, bad_input, fluid)}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_meshmotion.py " + " | ".join(TESTS))
    TESTS[sys.argv[1]]()
