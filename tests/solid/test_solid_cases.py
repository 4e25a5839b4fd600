"""The solid's runnable cases through fsirun and fsi-solid (issue 4): Lame on hexahedra and
tetrahedra, the vibrating bar, 1 against 2 ranks, and bad input. Usage: test_solid_cases.py NAME
(FSI_BIN, FSI_SOURCE from the environment; SOLID_RUN = the library driver, SOLID_MESHES = the
folder of the generated test meshes)."""
import math
import os
import re
import shutil
import subprocess
import sys
import tempfile

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import BIN, case, check, fail, fsirun, lame_supported  # noqa: E402

LAME_HEX = case("lame", "lame-hex.yaml")
LAME_TET = case("lame", "lame-tet.yaml")
BAR = case("bar-vibration", "bar.yaml")
SOLID_RUN = os.environ.get("SOLID_RUN", os.path.join(BIN, "solid_run"))
MESHES = os.environ.get("SOLID_MESHES", ".")
MPIRUN = os.path.join(os.path.dirname(__file__), "..", "run-mpi")


def lame(path):
    r = fsirun(path)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", "status ok")
    s = r.summary
    print(f"u_r(a) = {s['ur_inner_m']:.6e} m, exact {s['ur_exact_m']:.6e} m")
    check(abs(s["ur_exact_m"] - 1.118e-6) < 1e-9, "analytic u_r(a) = 1.118e-6 m")
    check(s["displacement_error_rel"] < 0.01, f"mean u_r(a) within 1 % ({s['displacement_error_rel']:.2e})")
    check(s["displacement_error_rel_max"] < 0.01, f"every inner node within 1 % ({s['displacement_error_rel_max']:.2e})")
    for f in ["solid.xdmf", "solid-mesh.h5", "solid.csv"]:
        check(os.path.exists(os.path.join(r.outdir, f)), f"{f} written")
    check(not [f for f in os.listdir(r.outdir) if f.endswith(".tmp")], "no temporary files left")
    rows = r.csv("solid.csv")
    check(len(rows) == 1 and float(rows[0]["max_displacement_m"]) > 1e-6, "CSV row of the step")


def bar():
    r = fsirun(BAR)
    check(r.rc == 0 and r.summary["status"] == "ok", "status ok")
    s = r.summary
    check(s["frequency_error_rel"] < 0.02, f"first frequency {s['frequency_hz']:.3f} Hz within 2 % of {s['frequency_exact_hz']:.3f} Hz")
    check(s["energy_ratio_per_period"] < 0.95, f"seed Newmark (gamma 0.6) damps: energy ratio {s['energy_ratio_per_period']:.4f} per period")
    xdmf = open(os.path.join(r.outdir, "solid.xdmf")).read()
    check(xdmf.count("<Time ") == 41, "41 output steps in the XDMF index (every 10 steps and the initial state)")
    # the solid scene continued (continue_from): 10 + 10 steps, the second on 2 ranks, are the 20 steps
    # of an uninterrupted run (the wall's u, v, a from solid-state.h5)
    full = fsirun(BAR, "-time_steps", "20")
    first = fsirun(BAR, "-time_steps", "10")
    more = fsirun(BAR, "-time_steps", "10", "-continue_from", first.outdir, "-launch_solid_ranks", "2")
    check(more.rc == 0, f"10 steps, then 10 from their state file on 2 ranks ({more.error_lines()})")
    a, b = full.csv("solid.csv"), more.csv("solid.csv")  # the continued run's carries the first part's rows
    keys = ("max_displacement_m", "kinetic_energy_j", "strain_energy_j")
    worst = max(abs(float(x[k]) - float(y[k])) / max(abs(float(z[k])) for z in a) for x, y in zip(a, b) for k in keys)
    check(len(b) == 21 and [x["step"] for x in a] == [x["step"] for x in b] and all(abs(float(x["time"]) - float(y["time"])) < 1e-12 for x, y in zip(a, b)) and worst < 1e-8,
          f"the continued run's solid.csv holds the uninterrupted run's 21 rows (steps 0 to 20): {', '.join(keys)} within {worst:.1e}")
    xf, xm = (open(os.path.join(r_.outdir, "solid.xdmf")).read() for r_ in (full, more))
    steps = lambda x: re.findall(r'Grid Name="step (\d+)"', x)
    check(steps(xf) == steps(xm), f"and its solid.xdmf the uninterrupted run's output steps {steps(xm)}")
    check(abs(more.summary["max_displacement_m"] - full.summary["max_displacement_m"]) <= 1e-8 * full.summary["max_displacement_m"],
          f"summary.json max_displacement_m over both parts: {more.summary['max_displacement_m']:.6g} m (uninterrupted {full.summary['max_displacement_m']:.6g} m)")
    # a folder written before a CSV column was added or renamed (solid.csv's elapsed_seconds was wall_seconds,
    # residual_norm here stands for a column this version no longer writes): its rows are carried by column
    # name, with a note, -1 in the column it lacks
    path = os.path.join(first.outdir, "solid.csv")
    rows = open(path).read().splitlines()
    head = rows[0].split(",")
    drop = head.index("strain_energy_j")
    old_rows = [",".join(c for i, c in enumerate(l.split(",")) if i != drop) for l in rows]
    old_rows[0] = old_rows[0].replace("elapsed_seconds", "wall_seconds")
    open(path, "w").write("\n".join(old_rows) + "\n")
    again = fsirun(BAR, "-time_steps", "10", "-continue_from", first.outdir)
    c = again.csv("solid.csv")
    notes = [l for l in again.err.splitlines() if "carried by column name" in l]
    check(again.rc == 0 and len(c) == 21 and len(notes) == 1 and all(x["strain_energy_j"] == "-1" for x in c[:11])
          and all(abs(float(x["max_displacement_m"]) - float(y["max_displacement_m"])) <= 1e-8 * abs(float(y["max_displacement_m"])) + 1e-30 for x, y in zip(c, a))
          and [x["elapsed_seconds"] for x in c[:11]] == [l.split(",")[-1] for l in rows[1:12]],
          f"a solid.csv of other columns is carried by name: 21 rows, -1 in the column it lacked, elapsed_seconds from its wall_seconds ({notes})")

def dump(np_, *args):
    out = tempfile.mktemp(prefix="solid-dump-")
    cmd = [MPIRUN, "-np", str(np_), SOLID_RUN, "-dump", out, *args]
    p = subprocess.run(cmd, capture_output=True, text=True, timeout=120)
    if p.returncode != 0:
        fail(" ".join(cmd) + "\n" + p.stdout + p.stderr)
    return [list(map(float, l.split()[1:])) for l in open(out)]


def ranks():
    lame = ["-solid_fixed_x", "xsym", "-solid_fixed_y", "ysym", "-solid_fixed_z", "bottom,top", "-solid_pressure", "13332",
            "-solid_pressure_group", "inner", "-solid_static"]
    runs = {
        "Lame hexahedra, St.Venant-Kirchhoff at 13.3 kPa": ["-solid_mesh", os.path.join(MESHES, "lame-hex4.msh"), *lame],
        "Lame tetrahedra (mixed), St.Venant-Kirchhoff at 13.3 kPa": ["-solid_mesh", os.path.join(MESHES, "lame-tet4.msh"), *lame],
        "Lame hexahedra at 13.3 kPa, GMRES + AMG": ["-solid_mesh", os.path.join(MESHES, "lame-hex4.msh"), *lame,
                                                   "-solid_lu_max_size", "0"],
        "bar, 50 dynamic steps": ["-solid_mesh", os.path.join(MESHES, "bar.msh"), "-solid_fixed", "clamped", "-solid_nu", "0",
                                  "-solid_initial_displacement_sine", "1e-5,0.1,0", "-time_dt", "3.16227766e-4", "-time_steps", "50"],
    }
    for name, args in runs.items():
        a, b = dump(1, *args), dump(2, *args)
        check(len(a) == len(b), f"{name}: same nodes")
        umax = max(abs(x) for row in a for x in row)
        diff = max(abs(x - y) for ra, rb in zip(a, b) for x, y in zip(ra, rb))
        check(diff <= 1e-8 * umax, f"{name}: 1 and 2 ranks agree to {diff / umax:.1e} relative")
    r1, r2 = fsirun(LAME_HEX), fsirun(LAME_HEX, "-launch_solid_ranks", "2")
    check(r2.rc == 0 and r2.summary["status"] == "ok", "fsi-solid on 2 ranks: status ok")
    rel = abs(r1.summary["ur_inner_m"] - r2.summary["ur_inner_m"]) / r1.summary["ur_inner_m"]
    check(rel <= 1e-8, f"fsi-solid on 1 and 2 ranks: same u_r(a) ({rel:.1e})")


def inverted_mesh():
    """A copy of the hexahedral Lame mesh with one element's vertex order mirrored."""
    src = open(os.path.join(os.environ["FSI_SOURCE"], "cases", "lame", "lame-hex.msh")).read().split("\n")
    i = src.index("$Elements") + 2
    while True:
        dim, tag, etype, n = map(int, src[i].split())
        if dim == 3:
            f = src[i + 1].split()
            f[1:5], f[5:9] = f[5:9], f[1:5]  # bottom and top faces swapped: inside out
            src[i + 1] = " ".join(f)
            elem = int(f[0])
            break
        i += n + 1
    d = tempfile.mkdtemp(prefix="solid-bad-")
    path = os.path.join(d, "inverted.msh")
    open(path, "w").write("\n".join(src))
    return path, elem


def mixed_mesh():
    """A copy of the hexahedral Lame mesh with one tetrahedron added (on four vertices of its first
    hexahedron) in a block of its own: a mesh of two cell types."""
    src = open(os.path.join(os.environ["FSI_SOURCE"], "cases", "lame", "lame-hex.msh")).read().split("\n")
    i = src.index("$Elements") + 1
    nblocks, nelem, emin, emax = map(int, src[i].split())
    j = i + 1
    while True:
        dim, tag, etype, n = map(int, src[j].split())
        if dim == 3:
            f = src[j + 1].split()
            break
        j += n + 1
    src[i] = f"{nblocks + 1} {nelem + 1} {emin} {emax + 1}"
    end = src.index("$EndElements")
    src[end:end] = [f"3 {tag} 4 1", f"{emax + 1} {f[1]} {f[2]} {f[4]} {f[5]}"]
    d = tempfile.mkdtemp(prefix="solid-bad-")
    path = os.path.join(d, "mixed.msh")
    open(path, "w").write("\n".join(src))
    return path


def bad(what):
    opts = {
        "nu_half": (["-solid_nu", "0.5"], "Poisson"),
        "nu_above": (["-solid_nu", "0.6"], "Poisson"),
        "E_zero": (["-solid_E", "0"], "Young"),
        "E_negative": (["-solid_E", "-1e6"], "Young"),
        "rho_zero": (["-solid_rho", "0"], "density"),
        # gamma < 1/2: Newmark is then not unconditionally stable; the line names the key and its origin
        "newmark": (["-solid_newmark_gamma", "0.4"], "solid_newmark_gamma = 0.4 (on the command line)"),
        "dt_zero": (["-time_dt", "0"], "time step"),
        "fixed_missing": (["-solid_fixed_z", "bottom,nosuch"], 'no physical group "nosuch"'),
        "inside_out": (["-solid_pressure", "5e6"], "turned inside out"),
        "unknown_key": (["-solid_Youngs", "1"], "solid_Youngs"),
        "output_interval": (["-solid_output_interval", "2"], "the wall's key is solid: {output_every: N}"),  # the fluid's name for it
    }
    if what == "inverted_mesh":
        path, elem = inverted_mesh()
        args, expect = ["-solid_mesh", path], "inverted or degenerate"
    elif what == "mixed_mesh":
        args, expect = ["-solid_mesh", mixed_mesh()], "mixes cell types"
    else:
        args, expect = opts[what]
    r = fsirun(LAME_HEX, *args)
    check(r.rc != 0, f"{what}: non-zero exit ({r.rc})")
    lines = r.error_lines()
    check(len(lines) >= 1 and all(l == lines[0] for l in lines), f"{what}: one error line: {lines[:1]}")
    check(expect in lines[0], f"{what}: the line says '{expect}'")


def coupled(ranks=1):
    here = os.path.dirname(os.path.abspath(__file__))
    mesh = case("bar-vibration", "bar.msh")
    r = fsirun(os.path.join(here, "coupled-bar.yaml"), "-fluid_mesh", mesh, "-solid_mesh", mesh, "-launch_solid_ranks", str(ranks))
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"coupled with the solid on {ranks} rank(s): status ok")
    u = r.summary["max_displacement_m"]
    check(abs(u - 2e-5) <= 1e-9 * 2e-5, f"coupled equilibrium u = 0.01 N / (250 + 250) N/m = 2e-5 m ({u:.10g})")
    print("coupling iterations per step:", r.summary.get("coupling_iterations_mean"))


def prestress():
    """interface_prestress: the reference geometry is in equilibrium with the first interface load.
    The stand-in fluid pushes force0 (1 + n) - k d at step n (force0 0.01 N per node, k 250 N/m, the
    bar 250 N/m): without the prestress the second step's equilibrium is 0.02 N / 500 N/m = 4e-5 m;
    with it the wall carries the first load (0.01 N) already, and only the growth moves it:
    0.01 N / 500 N/m = 2e-5 m (the same 1e-9 relative bound as the coupled test: rtol 1e-10)."""
    here = os.path.dirname(os.path.abspath(__file__))
    mesh = case("bar-vibration", "bar.msh")
    for pre, expect in (("false", 4e-5), ("true", 2e-5)):
        r = fsirun(os.path.join(here, "coupled-bar.yaml"), "-fluid_mesh", mesh, "-solid_mesh", mesh,
                   "-fluid_force_growth", "1", "-solid_interface_prestress", pre)
        check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"interface_prestress {pre}: status ok")
        u = float(r.csv("solid.csv")[-1]["max_displacement_m"])
        check(abs(u - expect) <= 1e-9 * expect, f"interface_prestress {pre}: second step u = {u:.10g} m (expected {expect:g})")


def prestress_stiffness():
    """interface_prestress's geometric stiffness against the beam-column of Euler (analytic): a bar
    (L 0.1 m, 10 mm square, E 1 MPa, nu 0.3, so that both parts of the material, lambda and mu, carry
    the prestress), clamped, static, St.Venant-Kirchhoff, on 40 x 4 x 4 hexahedra (cases/bar-vibration's
    bar.geo, selective reduced integration) and on unstructured tetrahedra of 2.5 mm (the mixed form).
    The stand-in fluid's first load is an axial force P on the free end, carried as the prestress; the
    second step adds a transverse tip force Q = 2.5e-4 N (a tip deflection of about L / 1000). A dead
    axial load P keeps its direction, so the tip moves by
        tension P:      w = Q / (P k) (k L - tanh k L),   k = sqrt(P / EI)
        compression P:  w = Q / (P k) (tan k L - k L)
    against Q L^3 / (3 EI) without it. EI is the mesh's own, taken from the run without the geometric
    stiffness (interface_prestress_stiffness false, whose answer does not depend on P: 1.3% stiffer than
    the beam's E b^4 / 12 on the hexahedra, 15% on the tetrahedra, the elements' shear), so the bound
    measures only the prestress's part. Tension k L = 2 (the tip moves 0.39 times as far), compression
    k L = 1 (1.66 times); measured within 0.1% of the formulas on both meshes; bound 1%, where a missing
    geometric stiffness is 61% and 40% off. Newton keeps its quadratic convergence (at most 3 iterations:
    measured 2-3; the tangent is the residual's exact derivative), and the hexahedral tension case on
    2 ranks gives the 1-rank tip within 1e-6 (the prestress's solve and elements across a partition)."""
    d = tempfile.mkdtemp(prefix="solid-beamcol-")
    gmsh = os.environ.get("GMSH", "gmsh")
    hexes, tets = os.path.join(d, "bar-hex.msh"), os.path.join(d, "bar-tet.msh")
    subprocess.run([gmsh, "-3", "-format", "msh41", "-v", "0", "-setnumber", "nx", "40", "-setnumber", "ny", "4",
                    "-o", hexes, case("bar-vibration", "bar.geo")], check=True, timeout=120)
    geo = os.path.join(d, "bar-tet.geo")
    with open(geo, "w") as f:  # the same bar, unstructured tetrahedra (OpenCASCADE box: surface 1 at x = 0, 2 at x = L)
        f.write('SetFactory("OpenCASCADE");\nBox(1) = {0, 0, 0, 0.1, 0.01, 0.01};\nPhysical Volume("wall") = {1};\n'
                'Physical Surface("clamped") = {1};\nPhysical Surface("free") = {2};\nMesh.CharacteristicLengthMax = 0.0025;\n')
    subprocess.run([gmsh, "-3", "-format", "msh41", "-v", "0", "-o", tets, geo], check=True, timeout=120)
    here = os.path.dirname(os.path.abspath(__file__))
    E, b, L, Q = 1.0e6, 0.01, 0.1, 2.5e-4
    EI_beam = E * b**4 / 12
    P_t, P_c = 4 * EI_beam / L**2, -EI_beam / L**2

    def tip_nodes(mesh):
        lines = open(mesh).read().split("\n")
        nodes = lines[lines.index("$Nodes") + 1:lines.index("$EndNodes")]
        return sum(1 for l in nodes if len(l.split()) == 3 and abs(float(l.split()[0]) - L) < 1e-9)

    def tip(mesh, P, stiffness, *more):
        n = tip_nodes(mesh)
        r = fsirun(os.path.join(here, "coupled-bar.yaml"), "-fluid_mesh", mesh, "-solid_mesh", mesh, "-fluid_stiffness", "0",
                   "-solid_model", "svk", "-solid_nu", "0.3", "-solid_interface_prestress", "true",
                   "-solid_interface_prestress_stiffness", stiffness, "-fluid_force", f"{P / n!r},0,0",
                   "-fluid_force_after", f"0,{Q / n!r},0", *more)
        check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"P = {P:.4g} N, prestress stiffness {stiffness}: status ok")
        last = r.csv("solid.csv")[-1]
        return float(last["max_displacement_m"]), int(last["newton_iterations"])

    for name, mesh in (("hexahedra", hexes), ("tetrahedra", tets)):
        plain, _ = tip(mesh, P_t, "false")
        plain_c, _ = tip(mesh, P_c, "false")
        check(abs(plain_c / plain - 1) < 1e-6, f"{name}: without the geometric stiffness P does not matter ({plain:.6e} / {plain_c:.6e} m)")
        EI = Q * L**3 / (3 * plain)
        print(f"{name}: without the prestress's stiffness the tip moves {plain:.6e} m: EI {EI:.6e} N m^2 "
              f"({100 * (EI / EI_beam - 1):+.2f}% against E b^4/12)")
        for P in (P_t, P_c):
            k = (abs(P) / EI) ** 0.5
            want = Q / (abs(P) * k) * ((k * L - math.tanh(k * L)) if P > 0 else (math.tan(k * L) - k * L))
            got, its = tip(mesh, P, "true")
            kind = "tension" if P > 0 else "compression"
            print(f"{name}, {kind} P = {P:.6g} N (k L = {k * L:.4f}): tip {got:.6e} m, beam-column {want:.6e} m "
                  f"({100 * (got / want - 1):+.3f}%), {got / plain:.4f} of the unstressed bar's; {its} Newton iterations")
            check(abs(got / want - 1) < 0.01, f"{name}, {kind}: the tip deflection within 1% of the beam-column's")
            check(its <= 3, f"{name}, {kind}: Newton in at most 3 iterations ({its})")
            if name == "hexahedra" and P > 0:
                two, _ = tip(mesh, P, "true", "-launch_solid_ranks", "2")
                check(abs(two / got - 1) < 1e-6, f"hexahedra, tension on 2 ranks: the same tip ({two:.9e} m)")
    shutil.rmtree(d, ignore_errors=True)


def support():
    """The elastic support (support_group, support_stiffness k): Lame's cylinder (cases/lame, a 2 mm,
    b 2.5 mm, E 1 MPa, nu 0.49, plane strain, small strain, 133.32 Pa inside) with the traction -k u
    on its outer surface. u = A r + B / r with sigma_rr = 2 (lambda + mu) A - 2 mu B / r^2, and
    sigma_rr(a) = -p, sigma_rr(b) = -k u(b): a 2x2 system. k = 4e8 Pa/m (E / b: the support about as
    stiff as the wall) cuts u(a) to 27%; the bound is the unsupported case's (1%: its measured error is 0.075%)."""
    E, nu, a, b, p, k = 1.0e6, 0.49, 2.0e-3, 2.5e-3, 133.32, 4.0e8
    ua = lame_supported(E, nu, a, b, p, k)
    r = fsirun(LAME_HEX, "-solid_model", "linear", "-solid_support_group", "outer", "-solid_support_stiffness", str(k))
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", "status ok")
    got = r.summary["ur_inner_m"]
    free = r.summary["ur_exact_m"]
    print(f"u_r(a) = {got:.6e} m supported, analytic {ua:.6e} m; unsupported {free:.6e} m")
    check(ua < 0.75 * free, f"the support carries a good part of the load (u_r(a) {ua:.3e} against {free:.3e} m free)")
    check(abs(got / ua - 1) < 0.01, f"u_r(a) within 1% of the supported cylinder's ({100 * abs(got / ua - 1):.3f}%)")
    bad = fsirun(LAME_HEX, "-solid_support_stiffness", str(k))
    check(bad.rc != 0 and any("support_group" in l for l in bad.error_lines()), "a stiffness without a group: one line naming the key")


def tiny_load():
    """Newton's default absolute tolerance sits above the residual's round-off floor: the ICA wall
    (cases/ica hex-coarse-solid.msh, E 1 MPa, nu 0.49, dynamic, dt 0.01 s) under 1e-6 Pa on its
    lumen must converge (with the earlier 1e-14 E h^2 = 2.7e-15 N it stalled at the 5e-14 N floor,
    as the first steps of a coupled run from rest did), and its answer must be the 1 Pa answer
    scaled by 1e-6: at 1 Pa the strain is p R / (E h) = 5e-6, so the St.Venant-Kirchhoff response
    is linear to ~5e-6 relative; 1e-4 leaves room for the Newton tolerance (atol 5e-12 N against
    a 3e-11 N first residual at 1e-6 Pa: 1e-3 of the increment's residual, displacement ~1e-3 of
    a Newton update that is itself ~1e-3 of the answer)."""
    mesh = case("ica", "hex-coarse-solid.msh")
    text = f"""scene: solid
time: {{dt: 0.01, steps: 2}}
solid:
  mesh: {mesh}
  E: 1.0e6
  nu: 0.49
  rho: 1000
  fixed: fixed_inlet,fixed_outlet
  pressure_group: interface
"""
    path = os.path.join(tempfile.mkdtemp(prefix="fsicase-"), "tiny.yaml")
    open(path, "w").write(text)
    u = {}
    for p in ("1e-6", "1"):
        r = fsirun(path, "-solid_pressure", p)
        check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"pressure {p} Pa: both steps converge")
        u[p] = r.summary["max_displacement_m"]
    ratio = u["1e-6"] / (1e-6 * u["1"])
    check(abs(ratio - 1) < 1e-4, f"linear at small loads: u(1e-6 Pa) / (1e-6 u(1 Pa)) = {ratio:.8f} (within 1e-4 of 1)")


if __name__ == "__main__":
    name = sys.argv[1]
    if name == "lame_hex":
        lame(LAME_HEX)
    elif name == "lame_tet":
        lame(LAME_TET)
    elif name == "bar":
        bar()
    elif name == "ranks":
        ranks()
    elif name == "support":
        support()
    elif name == "prestress":
        prestress()
    elif name == "prestress_stiffness":
        prestress_stiffness()
    elif name == "tiny_load":
        tiny_load()
    elif name == "coupled":
        coupled(1)
    elif name == "coupled_ranks":
        coupled(2)
    elif name.startswith("bad_"):
        bad(name[4:])
    else:
        fail("unknown test " + name)
