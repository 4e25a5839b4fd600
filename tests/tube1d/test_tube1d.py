"""The 1D elastic tube across processes (issue 2, "Proof"): fsi-coupler with tube1d-fluid and
tube1d-solid started by fsirun, against tube1d-monolithic (Newton on the same discrete equations in
one process). Usage: test_tube1d.py TEST."""
import math
import os
import subprocess
import sys
import tempfile
from collections import defaultdict

sys.path.insert(0, os.path.join(os.path.dirname(__file__), ".."))
from fsitest import BIN, case, check, fail, fsirun  # noqa: E402

TUBE = case("tube1d", "tube1d.yaml")


def fields(outdir, name):
    """{step: {"p": [...], "a": [...]}} from a *-fields.csv file."""
    out = defaultdict(lambda: {"p": [], "a": []})
    with open(os.path.join(outdir, name)) as f:
        next(f)
        for line in f:
            step, _, cell, _, _, p, a = line.split(",")
            out[int(step)]["p"].append(float(p))
            out[int(step)]["a"].append(float(a))
    return out


_mono = {}


def monolithic():
    if "ref" not in _mono:
        d = tempfile.mkdtemp(prefix="fsitest-mono-")
        p = subprocess.run([os.path.join(BIN, "tube1d-monolithic"), TUBE, "-output", d], capture_output=True, text=True, timeout=300, cwd=d)
        if p.returncode != 0:
            fail("tube1d-monolithic failed: " + p.stderr[-2000:])
        _mono["ref"] = fields(d, "tube1d-monolithic-fields.csv")
    return _mono["ref"]


def rel_error(a, b):
    """Largest over the steps of |x - y|_2 / |y|_2, for pressure and area."""
    worst = {"p": 0.0, "a": 0.0}
    check(sorted(a) == sorted(b), f"both runs have the same {len(b)} steps")
    for step in b:
        for f in ("p", "a"):
            x, y = a[step][f], b[step][f]
            d = math.sqrt(sum((u - v) ** 2 for u, v in zip(x, y)))
            n = math.sqrt(sum(v * v for v in y))
            worst[f] = max(worst[f], d / n)
    return worst


def coupled(*opts):
    r = fsirun(TUBE, "-cpl_quiet", *opts)
    check(r.rc == 0 and r.summary["status"] == "ok", "coupled tube runs: " + " ".join(opts))
    return r


def tight():
    # with the block iterations converged to 1e-10, the partitioned solution is the monolithic one;
    # 1e-8 leaves two orders for the conditioning of the interface problem
    r = coupled("-cpl_rtol", "1e-10", "-cpl_max_iterations", "200")
    e = rel_error(fields(r.outdir, "tube1d-fluid-fields.csv"), monolithic())
    check(e["p"] < 1e-8 and e["a"] < 1e-8, f"coupled (tolerance 1e-10) = monolithic at every step: pressure {e['p']:.2e}, area {e['a']:.2e} < 1e-8")


def at_tolerance(label, bound, *opts):
    """A run at the case's tolerance (1e-5): within 1e-4 of the monolithic solution at every step, every
    step converged on both fields, and a mean of at most `bound` iterations per step. Returns (run, mean)."""
    r = coupled(*opts)
    e = rel_error(fields(r.outdir, "tube1d-fluid-fields.csv"), monolithic())
    # a relative stopping tolerance of 1e-5 on the change per iteration leaves an error of a few
    # times that (the fixed point's contraction): the issue allows 1e-4, per step in the 2-norm
    check(e["p"] < 1e-4 and e["a"] < 1e-4, f"{label} (tolerance 1e-5) within 1e-4 of monolithic: pressure {e['p']:.2e}, area {e['a']:.2e}")
    m = r.summary["coupling_iterations_mean"]
    print(f"{label}: {m} iterations per step on average, at most {r.summary['coupling_iterations_max']} (preCICE 3.4.1 IQN-ILS: 8.59, at most 20)")
    check(m <= bound, f"{label} mean {m} <= {bound} over the 100 steps")
    rows = r.csv("coupling.csv")
    check(len(rows) == 100 and all(float(x["pressure_residual_rel"]) < 1e-5 and float(x["area_residual_rel"]) < 1e-5 for x in rows), "every step converged on both fields")
    return r, m


def standard():
    r, m = at_tolerance("IQN-ILS", 8)
    # preCICE's variant, the converged iteration's pair a column too (cpl: accel_keep_last): the same solution,
    # and on this tube about as many iterations (7.01 against 7.08 per step); a model the extra column spoiled
    # would take many more (the bound leaves 5% for round-off to move a step's count)
    k = coupled("-cpl_accel_keep_last", "1")
    ek = rel_error(fields(k.outdir, "tube1d-fluid-fields.csv"), monolithic())
    mk = k.summary["coupling_iterations_mean"]
    check(ek["p"] < 1e-4 and ek["a"] < 1e-4 and mk < 1.05 * m, f"accel_keep_last: within 1e-4 of monolithic (pressure {ek['p']:.2e}, area {ek['a']:.2e}), "
          f"{mk} iterations per step against {m}")


def aitken_vs_iqnils():
    iq = coupled()
    ai = coupled("-cpl_accel_type", "aitken", "-cpl_max_iterations", "200")
    mi, ma = iq.summary["coupling_iterations_mean"], ai.summary["coupling_iterations_mean"]
    print(f"mean coupling iterations per step: IQN-ILS {mi}, Aitken {ma}")
    check(mi < ma, f"IQN-ILS ({mi}) needs fewer iterations per step than Aitken ({ma})")


def iqnimvj():
    # IQN-IMVJ (coupler/cplaccel_iqn.c) across processes, as `standard`, with no more iterations than
    # preCICE's IQN-ILS on this tube (8.59 per step; measured 7.00, ours 7.08; 7.39 without reuse)
    at_tolerance("IQN-IMVJ", 8.59, "-cpl_accel_type", "iqnimvj")


def gauss_seidel():
    r = fsirun(TUBE, "-cpl_quiet", "-cpl_accel_type", "constant", "-cpl_accel_relaxation", "1")
    check(r.rc != 0, "plain Gauss-Seidel on the tube stops with a non-zero exit")
    check(r.summary is not None and r.summary["status"] == "failed", "summary.json says failed")
    errs = r.error_lines()
    check(len(errs) == 1, f"with one clear error line: {errs}")
    check(r.summary["steps"] < 100, f"and did not go on ({r.summary['steps']} steps accepted)")


def ranks():
    one = coupled("-cpl_rtol", "1e-10", "-cpl_max_iterations", "200")
    two = coupled("-cpl_rtol", "1e-10", "-cpl_max_iterations", "200", "-launch_fluid_ranks", "2")
    check(two.summary["tube1d_fluid_ranks"] == 2, "the fluid ran on 2 ranks, the interface split across them")
    e = rel_error(fields(two.outdir, "tube1d-fluid-fields.csv"), fields(one.outdir, "tube1d-fluid-fields.csv"))
    check(e["p"] < 1e-12 and e["a"] < 1e-12, f"2 ranks = 1 rank: pressure {e['p']:.1e}, area {e['a']:.1e}")


def swap():
    ref = coupled()
    alt = coupled("-launch_solid_exe", "tube1d-solid-newton")
    check("tube1d_solid_newton_iterations_max" in alt.summary, "the other solid executable ran (named in the options, no rebuild)")
    e = rel_error(fields(alt.outdir, "tube1d-fluid-fields.csv"), fields(ref.outdir, "tube1d-fluid-fields.csv"))
    check(e["p"] < 1e-4 and e["a"] < 1e-4, f"and gives the same tube within the coupling tolerance: {e['p']:.1e}, {e['a']:.1e}")


def dies():
    for who, mode in (("solid", "segv"), ("fluid", "abort"), ("fluid", "exit")):
        r = fsirun(TUBE, "-cpl_quiet", f"-{who}_die_at_step", "5", f"-{who}_die_mode", mode, timeout=60)
        errs = r.error_lines()
        check(r.rc != 0 and r.seconds < 10, f"tube {who} dying by {mode}: non-zero exit, all ended in {r.seconds:.1f} s")
        check(len(errs) == 1 and f"tube1d-{who}" in errs[0] and "step 5" in errs[0], f"one line naming the component and the step: {errs}")


TESTS = {"tight": tight, "standard": standard, "aitken_vs_iqnils": aitken_vs_iqnils, "iqnimvj": iqnimvj, "gauss_seidel": gauss_seidel, "ranks": ranks, "swap": swap, "dies": dies}

if __name__ == "__main__":
    if len(sys.argv) != 2 or sys.argv[1] not in TESTS:
        fail("usage: test_tube1d.py " + "|".join(TESTS))
    TESTS[sys.argv[1]]()
