#!/usr/bin/env python3
"""fsi-fluid benchmark (issue 3): time per space-time slab on a straight and a curved pipe.

    python3 bench/fluid/bench.py [--bin build-bench/bin] [--work build-bench/bench-fluid]
                                 [--geometry straight,curved,poiseuille] [--levels 0,1,2] [--ranks 1,2] [--steps 2]
                                 [--extra "-fluid_linear_solver asm"]

Rigid scene (fsi-fluid alone), blood (rho 1000, mu 4 mPa s), Womersley inflow of the ICA waveform
(cases/womersley/ica-flow-fourier.txt, 20 modes, Q_mean 4 mL/s), started from the analytic
Womersley field at t = 0.06 s (initial: inflow), zero-traction outlet, dt = 0.01 s, Newton to
1e-5 relative / 1e-9 absolute (cases/ica/rigid.yaml's before 2026-12-24, now 3e-8 absolute), every other option the
fluid's default (exact Jacobian, GMRES(200), linear_solver amg). --geometry poiseuille: the straight
meshes with the Poiseuille test's quasi-steady slabs (POISEUILLE below; use --steps 3).
Per run: -log_view of fsi-fluid, fluid.csv (Newton and GMRES iterations, seconds per slab),
peak RSS per rank (/usr/bin/time %M). Prints a table and writes results.json in the work folder."""
import argparse, json, os, re, sys
sys.path.insert(0, os.path.dirname(os.path.abspath(__file__)))
import benchlib as B

# levels: index -> mesh parameters (about 4k, 10k, 30k nodes)
STRAIGHT = [dict(n=6, nr=3, nz=32), dict(n=8, nr=4, nz=45), dict(n=12, nr=6, nz=65)]   # L = 12 mm
CURVED = [dict(n=5, nrf=3, dz=1.0e-3), dict(n=7, nrf=3, dz=0.7e-3), dict(n=10, nrf=4, dz=0.475e-3)]  # ica.geo level 0, -, level 1

CASE = """scene: rigid
output: {out}
time: {{dt: 0.01, steps: {steps}}}
fluid:
  mesh: {mesh}
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: womersley
    flow: 4.0e-6
    waveform_file: {repo}/cases/womersley/ica-flow-fourier.txt
    modes: 20
  outlets: outlet
  initial: inflow
  start_time: 0.06
  snes_rtol: 1.0e-5
  snes_atol: 1.0e-9
  output_interval: 0
"""


# --geometry poiseuille: the straight meshes with the Poiseuille test's slabs (cases/poiseuille: parabolic
# inflow from rest, dt = 0.4 s = 0.4 R^2/nu, quasi-steady), where the linear solver sees a viscous,
# Laplacian-like operator instead of the mass-dominated one of dt = 0.01 s
POISEUILLE = """scene: rigid
output: {out}
time: {{dt: 0.4, steps: {steps}}}
fluid:
  mesh: {mesh}
  density: 1000
  viscosity: 4.0e-3
  inlet:
    type: parabolic
    flow: 1.2566370614359172e-6
  outlets: outlet
  initial: zero
  output_interval: 0
"""


def split(ev, steps):
    """per-slab seconds from the -log_view events (max over ranks). Assembly: SNESJacobianEval (the
    Jacobians inside the slabs; the set-up's one, FluidSolverSetUpPreconditioner, is outside) plus
    every FluidResidual. Linear: SNESSolve minus the Jacobians, the function evaluations outside the
    line search and the line search, i.e. KSPSolve plus the PCSetUp calls inside the slabs (PETSc
    3.18 logs PCSetUp outside KSPSolve: KSPSolve = MatMult + PCApply + KSPGMRESOrthog). Rest:
    FluidSolve minus both (line-search norms, Dirichlet values, outlet geometry, wall post)."""
    g = lambda k: ev.get(k, (0, 0.0))
    _, tsolve = g("FluidSolve")
    _, tsnes = g("SNESSolve")
    _, tjac = g("SNESJacobianEval")
    nfe, tfe = g("SNESFunctionEval")
    nls, tls = g("SNESLineSearch")
    _, tres = g("FluidResidual")
    _, tk = g("KSPSolve")
    fe_out = tfe - nls * (tfe / nfe) if nfe else 0
    lin = tsnes - tjac - fe_out - tls
    s = max(steps, 1)
    return dict(slab=tsolve / s, jacobian=tjac / s, residual=tres / s, ksp=tk / s, pcsetup=(lin - tk) / s,
                linear=lin / s, rest=(tsolve - tjac - tres - lin) / s)


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--bin", default=os.path.join(B.REPO, "build-bench", "bin"))
    ap.add_argument("--work", default=os.path.join(B.REPO, "build-bench", "bench-fluid"))
    ap.add_argument("--geometry", default="straight,curved")
    ap.add_argument("--levels", default="0,1,2")
    ap.add_argument("--ranks", default="1,2")
    ap.add_argument("--steps", type=int, default=2)
    ap.add_argument("--extra", default="", help="options appended to every run")
    ap.add_argument("--tag", default="")
    a = ap.parse_args()
    os.makedirs(a.work, exist_ok=True)
    resfile = os.path.join(a.work, "results.json")
    results = json.load(open(resfile)) if os.path.exists(resfile) else []
    for geo in a.geometry.split(","):
        for lv in map(int, a.levels.split(",")):
            p = (CURVED if geo == "curved" else STRAIGHT)[lv]
            mesh = B.curved_mesh(a.work, **p) if geo == "curved" else B.straight_mesh(a.work, **p)
            nodes = B.msh_nodes(mesh)
            for nr in map(int, a.ranks.split(",")):
                # the options are part of the name, so that runs with other options never replace each other
                name = f"{geo}-L{lv}-np{nr}{a.tag}" + ("-" + re.sub(r"[^A-Za-z0-9]+", "_", a.extra.strip()).strip("_") if a.extra.strip() else "")
                rd = os.path.join(a.work, name)
                os.makedirs(rd, exist_ok=True)
                case = os.path.join(rd, "case.yaml")
                with open(case, "w") as f:
                    f.write((POISEUILLE if geo == "poiseuille" else CASE).format(out=os.path.join(rd, "out"), steps=a.steps, mesh=mesh, repo=B.REPO))
                extra = ["-launch_fluid_ranks", str(nr)] + a.extra.split()
                la0 = B.loadavg()
                r = B.run(a.bin, case, rd, extra)
                la1 = B.loadavg()
                ev, raw = B.log_events(os.path.join(rd, "log-fsi-fluid.txt"))
                rows = B.read_csv(os.path.join(rd, "out", "fluid.csv"))
                sp = split(ev, len(rows))
                mem = B.peak_rss_mb(rd, "fsi-fluid")
                cpu = B.cpu_share(rd, "fsi-fluid")
                err = [l for l in r["stderr"].splitlines() if l.startswith("error:")]
                res = dict(name=name, tag=a.tag, geometry=geo, level=lv, params=p, nodes=nodes, ranks=nr, rc=r["rc"], wall=r["wall"],
                           slabs=len(rows), newton=[int(x["newton_iterations"]) for x in rows],
                           gmres=[int(x["linear_iterations"]) for x in rows], slab_seconds=[float(x["wall_seconds"]) for x in rows],
                           split=sp, rss_mb=mem, cpu_share=cpu, load_before=la0, load_after=la1, error=err[:1], extra=a.extra,
                           events={k: raw[k] for k in raw if k.startswith(("Fluid", "SNES", "KSP", "PC", "Mat", "Vec", "DM"))},
                           cmd=r["cmd"])
                results = [x for x in results if x["name"] != name] + [res]
                json.dump(results, open(resfile, "w"), indent=1)
                print(f"{name}: nodes {nodes} rc {r['rc']} slabs {len(rows)} s/slab {sp['slab']:.2f} (jac {sp['jacobian']:.2f} res {sp['residual']:.2f} "
                      f"lin {sp['linear']:.2f} [pcsetup {sp['pcsetup']:.2f}] rest {sp['rest']:.2f}) newton {res['newton']} gmres {res['gmres']} "
                      f"rss {['%.0f' % m for m in mem]} MB cpu/wall {['%.2f' % c for c in cpu]} load {la0[0]}->{la1[0]} {err[:1]}", flush=True)
    table(results)


def table(results):
    # s/slab is the mean over the run's slabs, the first one included (Newton from the initial condition
    # with the constant predictor, and the first preconditioner); "later slab" is the median wall time
    # (fluid.csv) of the others: the cost of a slab in a long run
    print("\n| geometry | nodes | ranks | s/slab | later slab (s, median) | CPU s/slab | Jacobian | residual | linear = KSPSolve + PCSetUp (PCSetUp) | rest | Newton/slab | GMRES/Newton | peak RSS MB (sum) | CPU/wall per rank | load |")
    print("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|")
    for x in sorted(results, key=lambda x: (x["geometry"], x["nodes"], x["ranks"], x["name"])):
        sp = x["split"]
        nn = sum(x["newton"]) or 1
        st = f"{sp['slab']:.2f}" if x["rc"] == 0 else f"failed ({sp['slab']:.2f} over {x['slabs']} slabs)"
        later = sorted(x.get("slab_seconds", [])[1:])
        k = len(later) // 2
        lt = f"{later[k] if len(later) % 2 else 0.5 * (later[k - 1] + later[k]):.2f}" if later else "-"
        cs = x.get("cpu_share", [])
        cpu = sp["slab"] * sum(cs) / len(cs) if cs else float("nan")  # rank-mean CPU seconds of a slab (wall x CPU/wall)
        label = x["geometry"] + (" " + x["extra"] if x["extra"] else "") + (" " + x.get("tag", "").lstrip("-") if x.get("tag") else "")
        print(f"| {label} | {x['nodes']} | {x['ranks']} | {st} | {lt} | {cpu:.1f} | {sp['jacobian']:.2f} | {sp['residual']:.2f} | "
              f"{sp['linear']:.2f} ({sp['pcsetup']:.2f}) | {sp['rest']:.2f} | {nn / max(x['slabs'], 1):.1f} | {sum(x['gmres']) / nn:.0f} | "
              f"{sum(x['rss_mb']):.0f} | {' '.join('%.2f' % c for c in x.get('cpu_share', []))} | {x['load_before'][0]} |")
    for geo in ("straight", "curved", "poiseuille"):
        for nr in (1, 2):
            xs = [x for x in results if x["geometry"] == geo and x["ranks"] == nr and x["rc"] == 0 and not x["extra"] and not x.get("tag")]
            if len(xs) >= 2:
                e = B.fit_exponent([x["nodes"] for x in xs], [x["split"]["slab"] for x in xs])
                print(f"{geo}, {nr} rank(s): time per slab ~ nodes^{e:.2f} over {sorted(x['nodes'] for x in xs)}")


if __name__ == "__main__":
    main()
