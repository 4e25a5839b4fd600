"""Hard cases stay numerically stable: a high Reynolds number, a strong added mass, a large wall
motion. Each is run with the real executables through fsirun and checked against what the physics
demands, not only for a run that ends.

  high_re       Womersley flow (cases/womersley, the fluid alone) with 10 and 100 times the ICA's flow
                at the same viscosity: Re 3,180 and 31,800 instead of 318. Laminar Womersley flow is an
                exact solution of Navier-Stokes at any Reynolds number (its convective term vanishes),
                and scaling the flow scales it, so the relative errors must stay what they are at
                Re 318: velocity within 3% of the peak and WSS within 5%, the bounds of fluid-womersley
                (measured at 1x / 10x / 100x: velocity 1.20 / 1.45 / 1.51%, WSS 0.69 / 1.75 / 2.17%),
                with Newton converging in at most 3 steps per slab (2.17 measured at every factor).
                An unstable or over-diffusive stabilisation at high cell Reynolds numbers fails this.
                Then the curved ICA (cases/ica/rigid.yaml on its demo mesh, hex-demo-fluid.msh) at
                8 times its flow (Re 2,544 mean, t = 0 to 0.15 s, the ramp into the first systole) with
                the outlet's backflow stabilisation (the fluid's backflow_beta, default 0.2): Newton
                converges at every slab (at most 6 steps measured) and the rigid tube passes on what
                enters (outflow = inflow within 1e-4; 6e-8 measured). The control, without the
                stabilisation, fails at t = 0.08 s (Newton stalls at 20 steps), after the same Newton
                steps for 7 slabs: the stabilisation acts only where flow enters through the outlet.
                (On the coarse mesh, 3.8x the fluid nodes and 5x the time, the same happens at 3 times the
                flow, without it at t = 0.14 s; at 5 times it fails at t = 0.1 s with 0.2 as well,
                and runs through systole at dt = 0.005 s.)
  added_mass    The pressure-pulse tube (cases/pulse-tube, all four executables, the ctest pair of
                tests/fsi) with a wall 10 times lighter (rho_s = 120 kg/m^3): the added-mass ratio
                rho_f R / (rho_s h) is 42 instead of 4.2. IQN-ILS converges at every step of the
                first 6 (15.0 block iterations per step measured, at most 23); the control, Aitken's relaxation,
                does not converge within 60 iterations in the first step (plain under-relaxation
                diverges there). The wall stores what flows in: the lumen's volume change against
                the inflow less the outflow (below).
  large_motion  The same tube with 8 times the inlet pressure (10,666 Pa, 80 mmHg): the wall near the
                inlet moves out by more than 20% of the radius (1.06 mm, 21%, in 24 steps). Every step
                converges, the moving mesh keeps its quality (0.933 of the initial minimum measured,
                bound 0.8) and no element inverts, and the mass balance holds: the lumen volume's
                change per step (fluid.csv volume_m3, the moved fluid mesh's) equals the inflow less
                the outflow within 1% of the inflow (0.27% measured, the lumen 10% larger at the end;
                the fluid conserves mass only weakly, through its continuity equation and the PSPG
                term, so not to round-off). With 10 times the pressure the wall next to the clamped
                inlet folds (30% of R on 2.5 mm elements) and the wall's Newton stalls at step 25:
                the limit of this mesh.
"""
import os
import sys

HERE = os.path.dirname(os.path.abspath(__file__))
sys.path.insert(0, os.path.join(HERE, ".."))
sys.path.insert(0, os.path.join(HERE, "..", "fluid"))
from fsitest import case, check, converged, fail, fsirun, pulse_tube_pair  # noqa: E402
from test_fluid import PIPE_GEO, gmsh  # noqa: E402

PULSE = case("pulse-tube", "pulse-tube.yaml")
R, DT = 0.005, 1e-4


def meshes():
    """The ctest pair of tests/fsi (16 around, 2 + 2 radial, 2.5 mm layers), made once per build folder."""
    d = os.environ.get("FSI_WORK") or os.path.join(os.path.dirname(HERE), "work")
    return pulse_tube_pair(d, "x", 2.5e-3)


def mass_balance(r, tol):
    """(V_{n+1} - V_n) / dt = Q_in - Q_out at every step, within tol of the inflow."""
    rows = r.csv("fluid.csv")
    v = [r.summary["fluid_volume_initial_m3"]] + [float(x["volume_m3"]) for x in rows]
    worst = 0
    for n, x in enumerate(rows):
        qin = float(x["inlet_flow"])
        dv = (v[n + 1] - v[n]) / DT
        worst = max(worst, abs(dv - (qin - float(x["outlet_flow"]))) / abs(qin))
    check(worst < tol, f"the lumen's volume change per step is the inflow less the outflow within {100 * tol:g}% of the inflow ({100 * worst:.2f}% at worst; stored {v[-1] - v[0]:.3e} m^3, {100 * (v[-1] / v[0] - 1):.1f}% of the lumen)")


def newton_steps(rows):
    """fluid.csv's Newton steps per slab"""
    return [int(float(x["newton_iterations"])) for x in rows]


def high_re():
    wom = case("womersley", "womersley.yaml")
    mesh = gmsh(PIPE_GEO, hex=1, n=6, nr=3, nz=16)
    for k in (10, 100):
        r = fsirun(wom, "-fluid_mesh", mesh, "-fluid_inlet_flow", repr(4.0e-6 * k))
        check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"Re {318 * k}: the run ends ok")
        s = r.summary
        check(s["velocity_error_rel"] < 0.03, f"Re {318 * k}: velocity within 3% of the peak ({100 * s['velocity_error_rel']:.2f}%)")
        check(s["wss_error_rel"] < 0.05, f"Re {318 * k}: WSS within 5% of Womersley's ({100 * s['wss_error_rel']:.2f}% max over the wall nodes)")
        newton = newton_steps(r.csv("fluid.csv"))
        check(max(newton) <= 3, f"Re {318 * k}: Newton converges in at most 3 steps per slab ({newton})")
    # the curved ICA on its demo mesh at 8 times its flow, through the ramp into the first systole: with
    # the outlet's backflow stabilisation every slab converges; the control, without it, does not
    steps, k = 15, 8
    ica = (case("ica", "rigid.yaml"), "-fluid_mesh", case("ica", "hex-demo-fluid.msh"),
           "-fluid_inlet_flow", repr(4.0e-6 * k), "-fluid_outlet_resistance", repr(3.4e9 / k), "-time_steps", str(steps))
    r = fsirun(*ica, "-fluid_backflow_beta", "0.2", timeout=360)
    check(r.rc == 0 and r.summary and r.summary["status"] == "ok", f"the ICA at {k} times its flow (Re {318 * k} mean) runs {steps} slabs with backflow stabilisation ({r.summary and r.summary.get('reason', '')})")
    rows = r.csv("fluid.csv")
    check(len(rows) == steps, f"{steps} slabs, Newton steps {newton_steps(rows)}")
    worst = max(abs(float(x["inlet_flow"]) - float(x["outlet_flow"])) / float(x["inlet_flow"]) for x in rows[2:])
    check(worst < 1e-4, f"the rigid tube passes on what enters: |Q_in - Q_out| / Q_in = {worst:.1e} < 1e-4 from the third slab on")
    c = fsirun(*ica, "-fluid_backflow_beta", "0", timeout=360)
    reason = (c.summary or {}).get("reason", "")
    check(c.rc != 0 and c.summary and c.summary["status"] == "failed" and "did not converge" in reason,
          f"control: without the stabilisation Newton fails ({reason[:120]})")
    # and only where the stabilisation acts: the slabs before, without inflow at the outlet, take the
    # stabilised run's Newton steps (measured: the first 7, then 6 against 4, then the failure)
    cn = newton_steps(c.csv("fluid.csv") if os.path.exists(os.path.join(c.outdir, "fluid.csv")) else [])
    same = next((i for i, (a, b) in enumerate(zip(cn, newton_steps(rows))) if a != b), len(cn))
    check(5 <= same and len(cn) < steps, f"control: {len(cn)} slabs before the failure, the first {same} with the stabilised run's Newton steps ({cn})")


def added_mass():
    steps = 6
    r = fsirun(PULSE, *meshes(), "-solid_rho", "120", "-time_steps", str(steps), timeout=360)
    converged(r, steps)
    mass_balance(r, 0.01)
    print(f"figures: coupling iterations mean {r.summary['coupling_iterations_mean']:.2f} max {r.summary['coupling_iterations_max']:.0f}, wall {r.seconds:.1f} s")
    # IQN-IMVJ (coupler/cplaccel_iqn.c) in the same regime: every step converged, and the same lumen
    # (measured: 84 block iterations against IQN-ILS's 90). Both stop at a relative change of 1e-4 of
    # the interface data, so their walls, and the lumen's growth, may differ by a few 1e-4 of it: bound 1e-3
    m = fsirun(PULSE, *meshes(), "-solid_rho", "120", "-time_steps", str(steps), "-cpl_accel_type", "iqnimvj", timeout=360)
    converged(m, steps)
    mass_balance(m, 0.01)
    vi, vm = float(r.csv("fluid.csv")[-1]["volume_m3"]), float(m.csv("fluid.csv")[-1]["volume_m3"])
    grow = abs(vi - r.summary["fluid_volume_initial_m3"])
    check(abs(vm - vi) < 1e-3 * grow, f"IQN-IMVJ gives IQN-ILS's lumen within {abs(vm - vi) / grow:.1e} of its growth (bound 1e-3); "
          f"{m.summary['coupling_iterations_total']:.0f} block iterations against {r.summary['coupling_iterations_total']:.0f}")
    c = fsirun(PULSE, *meshes(), "-solid_rho", "120", "-time_steps", "1", "-cpl_accel_type", "aitken", timeout=240)
    check(c.rc != 0 and c.summary and c.summary["status"] == "failed" and "did not converge" in c.summary.get("reason", ""),
          f"control: Aitken's relaxation does not converge in the first step ({c.summary and c.summary.get('reason', '')[:120]})")


def large_motion():
    steps = 24
    r = fsirun(PULSE, *meshes(), "-fluid_inlet_pressure", "10666", "-time_steps", str(steps), timeout=360)
    converged(r, steps)
    s = r.summary
    check(s["max_displacement_m"] > 0.2 * R, f"the wall moves by more than 20% of the radius ({1e3 * s['max_displacement_m']:.3f} mm, {100 * s['max_displacement_m'] / R:.1f}%)")
    check(abs(s["max_wall_displacement_m"] / s["max_displacement_m"] - 1) < 0.01, "the fluid's wall moved with the solid's")
    check(s["meshmotion_min_quality_ratio"] > 0.8 and s["meshmotion_min_jacobian_m3"] > 0,
          f"the moved mesh keeps its quality: min quality {s['meshmotion_min_quality_ratio']:.3f} of the initial, min Jacobian {s['meshmotion_min_jacobian_m3']:.2e} m^3 > 0")
    mass_balance(r, 0.01)


TESTS = {f.__name__: f for f in (high_re, added_mass, large_motion)}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_hard.py " + "|".join(TESTS))
    TESTS[sys.argv[1]]()
