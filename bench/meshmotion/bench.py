#!/usr/bin/env python3
"""fsi-meshmotion benchmark (issue 5): time per mesh-motion solve against a fluid slab on the same mesh.

    python3 bench/meshmotion/bench.py [--bin build-bench/bin] [--work build-bench/bench-meshmotion]
                                      [--level 2] [--ranks 1] [--steps 2] [--fluid fsi-fluid|mm-fluid-standin]

Prescribed scene: fsi-fluid (the real one: mm-fluid-standin measures tetrahedra only) + fsi-meshmotion
on the ~30k-node hexahedral straight pipe of bench/fluid (cases/poiseuille/pipe.geo, n 12, nr 6,
nz 65), the fluid as in bench/fluid (Womersley from the analytic field), the wall moved radially by
0.05 mm sin(2 pi t / 1 s), inlet and outlet slip, chi = 1, rtol 1e-10 (cases/meshmotion-pipe).
Split of a mesh-motion step from its -log_view: MMAssembly = matrix assembly + KSPSetUp (GAMG set-up,
the PCSetUp event inside it); MMSolve = the solve (KSPSolve); MMQuality. The fluid slab from the
fluid's own log (FluidSolve / slabs) of the same run."""
import argparse, json, os, sys
sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), "..", "fluid"))
import benchlib as B
import bench as FB

# both components start where bench/fluid's analytic field starts (fluid start_time 0.06 s)
CASE = FB.CASE.replace("scene: rigid", "scene: prescribed").replace("time: {{", "time: {{start: 0.06, ") + """meshmotion:
  chi: 1
  slip: inlet,outlet
  motion_type: sine
  motion_period: 1
  motion_radial: 0.05e-3
  ksp_rtol: 1.0e-10
  output_interval: 0
launch:
  fluid: {{exe: {fluid}, ranks: {ranks}}}
  meshmotion: {{ranks: {ranks}}}
"""


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(B.REPO, "build-bench", "bin"))
    ap.add_argument("--work", default=os.path.join(B.REPO, "build-bench", "bench-meshmotion"))
    ap.add_argument("--level", type=int, default=2)
    ap.add_argument("--ranks", type=int, default=1)
    ap.add_argument("--steps", type=int, default=2)
    ap.add_argument("--fluid", default="fsi-fluid")
    ap.add_argument("--tag", default="")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    mesh = B.straight_mesh(os.path.join(B.REPO, "build-bench", "bench-fluid"), **FB.STRAIGHT[a.level])
    nodes = B.msh_nodes(mesh)
    name = f"straight-L{a.level}-np{a.ranks}-{a.fluid}{a.tag}"
    rd = os.path.join(a.work, name)
    os.makedirs(rd, exist_ok=True)
    case = os.path.join(rd, "case.yaml")
    with open(case, "w") as f:
        f.write(CASE.format(out=os.path.join(rd, "out"), steps=a.steps, mesh=mesh, repo=B.REPO, fluid=a.fluid, ranks=a.ranks))
    la0 = B.loadavg()
    r = B.run(a.bin, case, rd)
    la1 = B.loadavg()
    mev, mraw = B.log_events(os.path.join(rd, "log-fsi-meshmotion.txt"))
    fev, fraw = B.log_events(os.path.join(rd, f"log-{a.fluid}.txt"))
    mrows = B.read_csv(os.path.join(rd, "out", "meshmotion.csv"))
    frows = B.read_csv(os.path.join(rd, "out", "fluid.csv"))
    g = lambda ev, k: ev.get(k, (0, 0.0))
    nsolve, tsolve = g(mev, "MMSolve")
    nasm, tasm = g(mev, "MMAssembly")
    npc, tpc = g(mev, "PCSetUp")
    _, tq = g(mev, "MMQuality")
    nk, tk = g(mev, "KSPSolve")
    nsl, tfl = g(fev, "FluidSolve")
    n = max(nsolve, 1)
    res = dict(name=name, nodes=nodes, ranks=a.ranks, rc=r["rc"], wall=r["wall"], steps=len(mrows),
               mm_assembly_matrix=(tasm - tpc) / max(nasm, 1), mm_pcsetup=tpc / max(nasm, 1), mm_solve=tsolve / n, mm_quality=tq / max(nsolve, 1),
               mm_ksp_iterations=[int(float(x["ksp_iterations"])) for x in mrows], mm_solve_seconds_csv=[float(x["solve_seconds"]) for x in mrows],
               fluid_slab=tfl / max(nsl, 1) if nsl else None, fluid_newton=[int(x["newton_iterations"]) for x in frows],
               fluid_gmres=[int(x["linear_iterations"]) for x in frows],
               rss_mb={"fsi-meshmotion": B.peak_rss_mb(rd, "fsi-meshmotion"), a.fluid: B.peak_rss_mb(rd, a.fluid)},
               cpu_share={"fsi-meshmotion": B.cpu_share(rd, "fsi-meshmotion"), a.fluid: B.cpu_share(rd, a.fluid)},
               load_before=la0, load_after=la1, error=[l for l in r["stderr"].splitlines() if l.startswith("error:")][:1], cmd=r["cmd"],
               events={k: mraw[k] for k in mraw if k.startswith(("MM", "KSP", "PC", "Mat", "Vec"))},
               fluid_events={k: fraw[k] for k in fraw if k.startswith(("Fluid", "SNES", "KSP", "PC"))})
    res["mm_step"] = res["mm_assembly_matrix"] + res["mm_pcsetup"] + res["mm_solve"] + res["mm_quality"]
    if res["fluid_slab"]:
        res["ratio"] = res["mm_step"] / res["fluid_slab"]
    resfile = os.path.join(a.work, "results.json")
    allres = json.load(open(resfile)) if os.path.exists(resfile) else []
    allres = [x for x in allres if x["name"] != name] + [res]
    json.dump(allres, open(resfile, "w"), indent=1)
    print("| run | nodes | ranks | MM matrix assembly s | GAMG PCSetUp s | MM solve s | quality s | MM step s | CG its | fluid slab s | MM / fluid | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|")
    for x in allres:
        fs = f"{x['fluid_slab']:.2f}" if x.get("fluid_slab") else "-"
        ra = f"{100 * x['ratio']:.1f}%" if x.get("ratio") else "-"
        print(f"| {x['name']} (rc {x['rc']}) | {x['nodes']} | {x['ranks']} | {x['mm_assembly_matrix']:.3f} | {x['mm_pcsetup']:.3f} | {x['mm_solve']:.3f} | "
              f"{x['mm_quality']:.3f} | {x['mm_step']:.3f} | {x['mm_ksp_iterations']} | {fs} | {ra} | {x['load_before'][0]} |")
    print(res["error"])


if __name__ == "__main__":
    main()
