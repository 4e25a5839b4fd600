"""Geometry tests (issue 6): regenerate a case's coarse fluid and wall meshes with gmsh in a scratch
folder, check them with meshcheck.py, and load them with the solvers' reader (geo_load, through
FsiMeshLoad) on 1 and 2 ranks.

    python3 test_geometry.py CASE --gmsh GMSH --workdir DIR [--loader GEO_LOAD --mpirun RUN_MPI]

CASE: pulse-tube-tet, pulse-tube-hex, pulse-tube-msh22, ica-tet, ica-hex, stl-artery (the sample
STL, open ends; MSH 4.1 and 2.2), stl-closed (the same surface closed by flat caps, found by gmsh's
feature angle), stl-bifurcation (cases/bifurcation's sample: make_sample_stl.py reproduces the
committed lumen.stl, stl2meshes finds two outlets at the daughters' ends), committed (the meshes in
the repository).
Exit code 77 (ctest's SKIP_RETURN_CODE) when gmsh is missing."""
import argparse
import math
import os
import shutil
import subprocess
import sys
import time

HERE = os.path.dirname(os.path.abspath(__file__))
SOURCE = os.path.abspath(os.path.join(HERE, "..", ".."))
sys.path.insert(0, HERE)
import meshcheck  # noqa: E402

FLUID = ",".join(meshcheck.FLUID_GROUPS)
SOLID = ",".join(meshcheck.SOLID_GROUPS)

# Pulse tube: L = 5 cm, R = 0.5 cm, h = 0.1 cm; ICA: R = 2 mm, h = 0.4 mm, centreline 49.5147 mm
# (printed by vessel.geo; a tube's volume is its section times its centreline length, Pappus).
TUBE = dict(L=0.05, R=0.005, h=0.001)
ICA = dict(L=0.0495147, R=2e-3, h=0.4e-3)


def tube_volumes(g):
    return math.pi * g["R"] ** 2 * g["L"], math.pi * ((g["R"] + g["h"]) ** 2 - g["R"] ** 2) * g["L"]


def run(cmd, timeout=120):
    t0 = time.time()
    p = subprocess.run(cmd, stdout=subprocess.PIPE, stderr=subprocess.STDOUT, text=True, timeout=timeout)
    dt = time.time() - t0
    if p.returncode != 0 or "Error" in p.stdout:
        print(p.stdout)
        meshcheck.check(False, "%s exits 0 without errors" % " ".join(cmd))
    return p.stdout, dt


def gmsh_case(gmsh, geo, outdir, *settings):
    cmd = [gmsh, "-v", "4", "-setstring", "outdir", outdir]
    for k, v in settings:
        cmd += ["-setnumber", k, str(v)]
    out, dt = run(cmd + [geo, "-parse_and_exit"])
    meshcheck.check(dt < 60, "gmsh %s %s: %.1f s < 60 s" % (os.path.basename(geo), " ".join("%s=%s" % s for s in settings), dt))
    return out


def load(args, path, groups, counts):
    """The solvers' reader accepts the file and sees the same nodes as the Python reader."""
    if not args.loader:
        print("note: no geo_load given, the FsiMeshLoad check is left out")
        return
    for np in (1, 2):
        out, _ = run([args.mpirun, "-np", str(np), args.loader, "-mesh", path, "-groups", groups])
        got = {}
        for line in out.splitlines():
            v = line.split()
            if v and v[0] == "nodes":
                got["nodes"] = int(v[1])
            elif v and v[0] == "group":
                got[v[1]] = int(v[2])
        want = {k: counts[k] for k in counts}
        meshcheck.check(got == want, "FsiMeshLoad on %d rank(s) reads %s: %s" % (np, os.path.basename(path), got))


def check_case(args, fluid, solid, geom, fluid_nodes, solid_nodes):
    vf, vs = tube_volumes(geom)
    fig = meshcheck.check_pair(fluid, solid, fluid_nodes, solid_nodes, vf, vs, 0.02)
    for path, label, groups in ((fluid, "fluid", meshcheck.FLUID_GROUPS), (solid, "solid", meshcheck.SOLID_GROUPS)):
        counts = {"nodes": fig[label + "_nodes"]}
        for g in groups[1:]:
            counts[g] = fig["%s_%s_nodes" % (label, g)]
        counts[groups[0]] = fig[label + "_nodes"]
        load(args, path, ",".join(groups), counts)
    print("figures: " + ", ".join("%s %s" % (k, v) for k, v in fig.items()))
    return fig


def stl_sample_volumes(t=0.4e-3, n=2000):
    """Lumen and wall volumes of the sample (cases/stl-artery/make_sample_stl.py): the integral of
    pi r(s)^2 and pi ((r + t)^2 - r^2) along the arc centreline (exact for an arc, Pappus)."""
    sys.path.insert(0, os.path.join(SOURCE, "cases", "stl-artery"))
    import make_sample_stl as sample
    S = sample.RC * sample.ANGLE
    vf = vs = 0.0
    for i in range(n):
        s = (i + 0.5) * S / n
        r = sample.R * (1 - 0.15 * math.exp(-((s - S / 2) / 4e-3) ** 2))
        vf += math.pi * r * r * S / n
        vs += math.pi * ((r + t) ** 2 - r * r) * S / n
    return vf, vs


STL_TOOL = os.path.join(SOURCE, "tools", "geometry", "stl2meshes")
STL_ARGS = ["--thickness", "0.4e-3", "--size", "0.5e-3", "--inlet", "0,0,0"]


def stl_case(args, stl, prefix, *extra):
    out, dt = run([sys.executable, STL_TOOL, stl] + STL_ARGS + ["--gmsh", args.gmsh, "--out-prefix", prefix] +
                  list(extra))
    print(out)
    meshcheck.check(dt < 60, "stl2meshes %s: %.1f s < 60 s" % (os.path.basename(stl), dt))
    vf, vs = stl_sample_volumes()
    f, s = prefix + "-fluid.msh", prefix + "-solid.msh"
    fig = meshcheck.check_pair(f, s, (3000, 8000), (5000, 12000), vf, vs, 0.02)
    for path, label, groups in ((f, "fluid", meshcheck.FLUID_GROUPS), (s, "solid", meshcheck.SOLID_GROUPS)):
        counts = {"nodes": fig[label + "_nodes"], groups[0]: fig[label + "_nodes"]}
        for g in groups[1:]:
            counts[g] = fig["%s_%s_nodes" % (label, g)]
        load(args, path, ",".join(groups), counts)
    import mshread
    inlet = mshread.read(f)
    z = max(abs(inlet.nodes[t][2]) for t in inlet.group_nodes("inlet"))
    meshcheck.check(z < 1e-9, "the inlet is the cap at z = 0 (--inlet 0,0,0): |z| <= %.2g" % z)
    return fig


def straight_tube_positions(fluid, solid, g):
    """Straight tube: the groups lie where the geometry says (radius, end planes)."""
    import mshread
    f, s = mshread.read(fluid), mshread.read(solid)

    def worst(mesh, group, fn):
        return max(abs(fn(mesh.nodes[t])) for t in mesh.group_nodes(group))

    def r(p):
        return math.hypot(p[0], p[1])
    tol = 1e-9
    for mesh, group, fn in ((f, "wall", lambda p: r(p) - g["R"]), (f, "inlet", lambda p: p[2]),
                            (f, "outlet", lambda p: p[2] - g["L"]), (s, "interface", lambda p: r(p) - g["R"]),
                            (s, "outer", lambda p: r(p) - g["R"] - g["h"]), (s, "fixed_inlet", lambda p: p[2]),
                            (s, "fixed_outlet", lambda p: p[2] - g["L"])):
        e = worst(mesh, group, fn)
        meshcheck.check(e < tol, "straight tube: %s on its surface (%.2g m)" % (group, e))


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("case")
    ap.add_argument("--gmsh", default="")
    ap.add_argument("--workdir", required=True)
    ap.add_argument("--loader", default="")
    ap.add_argument("--mpirun", default="")
    args = ap.parse_args()
    if args.case != "committed" and (not args.gmsh or not os.path.exists(args.gmsh)):
        print("SKIP: gmsh not found (install the Debian package gmsh); the geometry tests need it")
        return 77
    work = os.path.join(args.workdir, args.case)
    shutil.rmtree(work, ignore_errors=True)
    os.makedirs(work)
    tube_geo = os.path.join(SOURCE, "cases", "pulse-tube", "pulse-tube.geo")
    ica_geo = os.path.join(SOURCE, "cases", "ica", "ica.geo")
    try:
        if args.case == "pulse-tube-tet":
            gmsh_case(args.gmsh, tube_geo, work)
            f, s = (os.path.join(work, "tet-coarse-%s.msh" % k) for k in ("fluid", "solid"))
            straight_tube_positions(f, s, TUBE)
            check_case(args, f, s, TUBE, (2000, 5000), (3000, 7000))
        elif args.case == "pulse-tube-hex":
            gmsh_case(args.gmsh, tube_geo, work, ("hex", 1))
            f, s = (os.path.join(work, "hex-coarse-%s.msh" % k) for k in ("fluid", "solid"))
            straight_tube_positions(f, s, TUBE)
            # 24 around, 40 layers, 3 node rings through the wall: 24 * 3 * 41 wall nodes
            check_case(args, f, s, TUBE, (5945, 5945), (2952, 2952))
        elif args.case == "pulse-tube-msh22":
            gmsh_case(args.gmsh, tube_geo, work, ("msh22", 1))
            f, s = (os.path.join(work, "tet-coarse-%s.msh" % k) for k in ("fluid", "solid"))
            meshcheck.check(open(f).read(64).split()[1] == "2.2", "MSH 2.2 written")
            check_case(args, f, s, TUBE, (2000, 5000), (3000, 7000))
        elif args.case == "ica-tet":
            out = gmsh_case(args.gmsh, ica_geo, work)
            meshcheck.check("centreline length 0.0495147 m" in out, "ICA centreline length 49.5 mm")
            f, s = (os.path.join(work, "tet-coarse-%s.msh" % k) for k in ("fluid", "solid"))
            check_case(args, f, s, ICA, (3000, 7000), (4000, 9000))
        elif args.case == "ica-hex":
            gmsh_case(args.gmsh, ica_geo, work, ("hex", 1))
            f, s = (os.path.join(work, "hex-coarse-%s.msh" % k) for k in ("fluid", "solid"))
            check_case(args, f, s, ICA, (4992, 4992), (3120, 3120))
        elif args.case == "stl-artery":
            stl = os.path.join(work, "lumen.stl")
            run([sys.executable, os.path.join(SOURCE, "cases", "stl-artery", "make_sample_stl.py"), stl])
            committed = os.path.join(SOURCE, "cases", "stl-artery", "lumen.stl")
            meshcheck.check(open(stl, "rb").read() == open(committed, "rb").read(),
                            "make_sample_stl.py writes the committed lumen.stl byte for byte")
            stl_case(args, stl, os.path.join(work, "coarse"))
            stl_case(args, stl, os.path.join(work, "coarse22"), "--msh22")
            meshcheck.check(open(os.path.join(work, "coarse22-fluid.msh")).read(64).split()[1] == "2.2", "MSH 2.2 written")
        elif args.case == "stl-closed":
            # the sample closed by flat caps, in millimetres (--scale 1e-3): caps from the feature angle
            sys.path.insert(0, os.path.join(SOURCE, "cases", "stl-artery"))
            import importlib.machinery
            import importlib.util
            loader = importlib.machinery.SourceFileLoader("stl2meshes", STL_TOOL)
            spec = importlib.util.spec_from_loader("stl2meshes", loader)
            tool = importlib.util.module_from_spec(spec)
            loader.exec_module(tool)
            v, faces, _ = tool.merge_vertices(tool.read_stl(os.path.join(SOURCE, "cases", "stl-artery", "lumen.stl")))
            v, caps = tool.cap_open_ends(v, faces, tool.boundary_loops(faces))
            v = [tuple(1e3 * c for c in p) for p in v]
            closed_faces = faces + [t for c in caps for t in c[3]]
            # as a segmentation tool exports it: binary, single precision (the caps then flat only to ~1e-7 of
            # their distance from the origin, which stl2meshes mends), into a folder not made yet
            import struct

            def write_binary(path, tris):
                with open(path, "wb") as f:
                    f.write(b"stl-closed test".ljust(80, b" ") + struct.pack("<I", len(tris)))
                    for t in tris:
                        f.write(struct.pack("<12fH", 0, 0, 0, *v[t[0]], *v[t[1]], *v[t[2]], 0))
            stl = os.path.join(work, "closed-mm.stl")
            write_binary(stl, closed_faces)
            tmp = os.path.join(work, "tmp")  # stl2meshes' work folders: none may stay
            os.makedirs(tmp)
            env = dict(os.environ, TMPDIR=tmp)
            p = subprocess.run([sys.executable, STL_TOOL, stl, "--thickness", "0.4", "--size", "0.5", "--inlet", "0,0,0",
                                "--scale", "1e-3", "--gmsh", args.gmsh, "--out-prefix", os.path.join(work, "new", "closed")],
                               capture_output=True, text=True, timeout=120, env=env)
            out = p.stdout + p.stderr
            meshcheck.check(p.returncode == 0, "a binary single-precision STL, written into a folder not made before: runs (%s)" % out.strip().splitlines()[-1:])
            import mshread
            m = mshread.read(os.path.join(work, "new", "closed-fluid.msh"))
            for g in ("inlet", "outlet"):
                off, across = meshcheck.group_flatness(m, g)
                # the mesh motion slides these nodes in their plane and wants it flat to 1e-6 of the group's size
                meshcheck.check(off < 1e-12 * across, "the %s of a single-precision STL is flat: %.2g m off its plane, %.2g across" % (g, off, across))
            shutil.copy(os.path.join(work, "new", "closed-fluid.msh"), os.path.join(work, "closed-fluid.msh"))
            shutil.copy(os.path.join(work, "new", "closed-solid.msh"), os.path.join(work, "closed-solid.msh"))
            # a hole (two triangles taken out of the closed surface): one line that says where, no work folder left
            write_binary(os.path.join(work, "hole.stl"), closed_faces[:40] + closed_faces[42:])
            p = subprocess.run([sys.executable, STL_TOOL, os.path.join(work, "hole.stl"), "--thickness", "0.4", "--size", "0.5", "--gmsh", args.gmsh,
                                "--out-prefix", os.path.join(work, "hole")], capture_output=True, text=True, timeout=120, env=env)
            lines = p.stderr.strip().splitlines()
            meshcheck.check(p.returncode != 0 and len(lines) == 1 and "a hole in the surface?" in lines[0] and " at (" in lines[0],
                            "a hole in the STL is named with its place, in one line: %s" % lines)
            # sizes in millimetres for an STL in metres (the open sample): every open end is narrower than the elements,
            # which says the units, not holes
            p = subprocess.run([sys.executable, STL_TOOL, os.path.join(SOURCE, "cases", "stl-artery", "lumen.stl"), "--thickness", "0.4", "--size", "0.5",
                                "--gmsh", args.gmsh, "--out-prefix", os.path.join(work, "units")], capture_output=True, text=True, timeout=120, env=env)
            lines = p.stderr.strip().splitlines()
            meshcheck.check(p.returncode != 0 and len(lines) == 1 and "in the STL's units" in lines[0] and not os.path.exists(os.path.join(work, "units-fluid.msh")),
                            "sizes in other units than the STL's: one line that says so: %s" % lines)
            # triangles wound against their neighbours (every 7th): turned, with a note, and meshed
            write_binary(os.path.join(work, "flipped.stl"), [(t[0], t[2], t[1]) if i % 7 == 3 else t for i, t in enumerate(closed_faces)])
            p = subprocess.run([sys.executable, STL_TOOL, os.path.join(work, "flipped.stl"), "--thickness", "0.4", "--size", "0.5", "--inlet", "0,0,0",
                                "--scale", "1e-3", "--gmsh", args.gmsh, "--out-prefix", os.path.join(work, "flipped")],
                               capture_output=True, text=True, timeout=120, env=env)
            nflip = len([i for i in range(len(closed_faces)) if i % 7 == 3])
            meshcheck.check(p.returncode == 0 and ("%d of %d triangles were wound against" % (nflip, len(closed_faces))) in p.stderr,
                            "%d triangles wound the wrong way are turned, with a note, and the STL meshes: %s" % (nflip, (p.stderr or p.stdout).strip().splitlines()[-1:]))
            meshcheck.check(not os.listdir(tmp), "no work folder of stl2meshes is left behind (%s)" % os.listdir(tmp))
            # and the surface as a 17-digit ASCII STL, the caps flat: the same meshing
            stl = os.path.join(work, "closed-mm-ascii.stl")
            tool.write_stl_ascii(stl, v, [("lumen", closed_faces)])
            out, dt = run([sys.executable, STL_TOOL, stl, "--thickness", "0.4", "--size", "0.5", "--inlet", "0,0,0",
                           "--scale", "1e-3", "--gmsh", args.gmsh, "--out-prefix", os.path.join(work, "closed-ascii")])
            print(out)
            meshcheck.check("closed surface" in out, "the STL is taken as closed")
            meshcheck.check("note:" not in out, "in metres after --scale 1e-3: no note on the units")
            # the same STL without --scale: meshes 1000 times too large for the solvers (metres); it says so
            out, dt = run([sys.executable, STL_TOOL, stl, "--thickness", "0.4", "--size", "0.5", "--inlet", "0,0,0",
                           "--gmsh", args.gmsh, "--out-prefix", os.path.join(work, "closed-noscale")])
            note = [l for l in out.splitlines() if "note:" in l]
            meshcheck.check(len(note) == 1 and "--scale 1e-3" in note[0], "without --scale: one note asks whether the STL is in millimetres: %s" % note)
            vf, vs = stl_sample_volumes()
            meshcheck.check_pair(os.path.join(work, "closed-fluid.msh"), os.path.join(work, "closed-solid.msh"),
                                 (3000, 8000), (5000, 12000), vf, vs, 0.02)
            # broken STL files: one error line each, no Python traceback
            import struct
            bad = {"empty-ascii.stl": b"solid x\nendsolid x\n", "empty-binary.stl": b"\0" * 80 + struct.pack("<I", 0),
                   "word.stl": b"solid x\nfacet normal 0 0 1\nouter loop\nvertex 0 0 0\nvertex 1 0 zz\nvertex 0 1 0\nendloop\nendfacet\nendsolid\n"}
            for name, data in bad.items():
                path = os.path.join(work, name)
                open(path, "wb").write(data)
                p = subprocess.run([sys.executable, STL_TOOL, path, "--thickness", "0.4", "--gmsh", args.gmsh], capture_output=True, text=True, timeout=60)
                lines = p.stderr.strip().splitlines()
                meshcheck.check(p.returncode != 0 and len(lines) == 1 and lines[0].startswith("error: stl2meshes:") and name in lines[0],
                                "%s is refused with one line: %s" % (name, lines[-1] if lines else "(none)"))
        elif args.case == "stl-bifurcation":
            # the branching sample (cases/bifurcation): gmsh's surface of bifurcation.geo, its ends opened and its
            # branch region smoothed, then the STL path; two outlets
            stl = os.path.join(work, "lumen.stl")
            run([sys.executable, os.path.join(SOURCE, "cases", "bifurcation", "make_sample_stl.py"), stl, "--gmsh", args.gmsh])
            committed = os.path.join(SOURCE, "cases", "bifurcation", "lumen.stl")
            meshcheck.check(open(stl, "rb").read() == open(committed, "rb").read(),
                            "make_sample_stl.py writes the committed lumen.stl byte for byte")
            out, dt = run([sys.executable, STL_TOOL, stl, "--thickness", "0.3e-3", "--size", "0.6e-3", "--inlet", "0,0,0",
                           "--gmsh", args.gmsh, "--out-prefix", os.path.join(work, "lumen")])
            print(out)
            meshcheck.check("2 outlet(s)" in out, "stl2meshes finds the inlet and two outlets")
            f, s_ = (os.path.join(work, "lumen-%s.msh" % k) for k in ("fluid", "solid"))
            fig = meshcheck.check_pair(f, s_, (2500, 4000), (5000, 7000))
            # the union of bifurcation.geo holds 3.513e-7 m^3 (its 0.5 mm tetrahedra); the smoothing of the branch
            # region takes 3.6% of it (make_sample_stl.py), the remeshing a little more
            meshcheck.check(0.94 < fig["fluid_volume"] / 3.513e-7 < 0.98, "fluid volume %.4e m^3: 2-6%% under the sharp-edged union's" % fig["fluid_volume"])
            import mshread
            m = mshread.read(f)
            counts = {"nodes": fig["fluid_nodes"], "fluid": fig["fluid_nodes"]}
            counts.update({g: fig["fluid_%s_nodes" % g] for g in meshcheck.FLUID_GROUPS[1:]})
            for g, sign in (("outlet_1", 1), ("outlet_2", -1)):
                x = [m.nodes[t] for t in m.group_nodes(g)]
                cx = sum(p[0] for p in x) / len(x)
                meshcheck.check(len(x) > 10 and abs(cx - sign * 15e-3 * math.sin(math.radians(30))) < 2e-4,
                                "%s: %d nodes around x = %+.2f mm, its daughter's end" % (g, len(x), 1e3 * cx))
                counts[g] = len(x)
            meshcheck.check(counts["outlet_1"] + counts["outlet_2"] == counts["outlet"], "outlet is outlet_1 and outlet_2 (%d nodes)" % counts["outlet"])
            load(args, f, ",".join(list(meshcheck.FLUID_GROUPS) + ["outlet_1", "outlet_2"]), counts)
        elif args.case == "committed":
            # the meshes in the repository pass the same checks (they are what a case file points at)
            for d, geom, names in (("pulse-tube", TUBE, ("tet-coarse", "hex-coarse")),
                                   ("ica", ICA, ("tet-coarse", "hex-coarse"))):
                for n in names:
                    f, s = (os.path.join(SOURCE, "cases", d, "%s-%s.msh" % (n, k)) for k in ("fluid", "solid"))
                    meshcheck.check(os.path.exists(f) and os.path.exists(s), "cases/%s/%s-{fluid,solid}.msh exist" % (d, n))
                    check_case(args, f, s, geom, None, None)
            f, s = (os.path.join(SOURCE, "cases", "stl-artery", "coarse-%s.msh" % k) for k in ("fluid", "solid"))
            vf, vs = stl_sample_volumes()
            meshcheck.check_pair(f, s, None, None, vf, vs, 0.02)
            f, s = (os.path.join(SOURCE, "cases", "bifurcation", "lumen-%s.msh" % k) for k in ("fluid", "solid"))
            meshcheck.check_pair(f, s)
        else:
            print("unknown case " + args.case)
            return 2
    except meshcheck.Failure:
        return 1
    print("PASS " + args.case)
    return 0


if __name__ == "__main__":
    sys.exit(main())
