#!/usr/bin/env python3
"""The pulse-tube speed check of issue 6 (proof 1), on a finished run of cases/pulse-tube/pulse-tube.yaml
(200 coupled steps, too long for ctest; ctest fsi-pulse_speed runs check_speeds on a coarse 55-step
version, tests/fsi/test_fsi.py; cases/pulse-tube/README.md, "Pulse speed", has the figures):

  build/bin/fsirun cases/pulse-tube/pulse-tube.yaml                 # writes out/pulse-tube
  python3 tests/fsi/pulse_speed.py out/pulse-tube                   # checks it
  python3 tests/fsi/pulse_speed.py --run [fsirun options]           # both, into out/pulse-tube-check

Checks: every step converged with IQN-ILS (mean and max iterations printed); the front (half-peak)
speed between the two wall probes (summary.json wave_speed_half_peak_m_s) within 10 % of the
long-wave speed of this thick wall, c_L = sqrt(K R / (2 rho)) = 5.07 m/s with K the Lame ring's
lumen stiffness (the thin-wall Moens-Korteweg sqrt(E h / (2 rho R)) = 5.48 m/s is 8 % above it); the
pulse reaches the outlet (half of the outlet flow's first peak) between 9 and 11 ms. The peak speed
(wave_speed_m_s, the issue's measure) is printed against both, not asserted: for this dispersed
flat-topped pulse it does not converge to either (README.md, "Pulse speed").
"""
import math
import os
import sys

sys.path.insert(0, os.path.join(os.path.dirname(os.path.abspath(__file__)), ".."))
from fsitest import BIN, Run, case, check, fail, fsirun  # noqa: E402

E, H, RHO, R, L = 3.0e5, 1.0e-3, 1000.0, 5.0e-3, 0.05
NU, B = 0.3, 6.0e-3  # Poisson, outer radius
C_MK = math.sqrt(E * H / (2 * RHO * R))  # thin wall: 5.477 m/s
K_LAME = E / (R * ((B * B + R * R) / (B * B - R * R) + NU))  # p / u_r(R) of the thick ring, sigma_z = 0
C_L = math.sqrt(K_LAME * R / (2 * RHO))  # 5.066 m/s


def half_time(t, q):
    """Time the series first reaches half of its first local maximum above 20 % of its largest value."""
    top = max(q)
    i = next(j for j in range(1, len(q) - 1) if q[j] >= 0.2 * top and q[j] >= q[j - 1] and q[j] >= q[j + 1])
    j = next(k for k in range(i + 1) if q[k] >= 0.5 * q[i])
    return t[j - 1] + (0.5 * q[i] - q[j - 1]) / (q[j] - q[j - 1]) * (t[j] - t[j - 1])


def check_speeds(s):
    """The wave speeds of a run's summary.json: the front (half-peak) speed asserted within the issue's
    10 % of the thick wall's long-wave speed, the peak speed (the issue's measure) printed against both
    references. Returns (front, peak)."""
    for k in ("wave_speed_m_s", "wave_speed_half_peak_m_s"):
        check(k in s, f"summary.json has {k} (both probes' peaks inside the run)")
    front, peak = s["wave_speed_half_peak_m_s"], s["wave_speed_m_s"]
    # the 10 %, about the speed this wall has (pulse-model.py: the front of a converged model
    # travels at 5.07-5.19 m/s, the long-wave speed; the remaining error is the discretisation's)
    check(abs(front / C_L - 1) < 0.10, f"front (half-peak) speed {front:.3f} m/s within 10% of the thick-wall long-wave speed {C_L:.3f} m/s "
          f"({front / C_L - 1:+.1%}; {front / C_MK - 1:+.1%} against thin-wall Moens-Korteweg {C_MK:.3f} m/s)")
    print(f"peak speed {peak:.3f} m/s: {peak / C_L - 1:+.1%} against {C_L:.3f}, {peak / C_MK - 1:+.1%} against {C_MK:.3f} m/s (not asserted: README.md)")
    return front, peak


def check_run(r, rtol=1e-4, max_it=60):
    s = r.summary
    check(s is not None and s["status"] == "ok", f"the coupled run ended ok ({s and s.get('reason', '')})")
    rows = r.csv("coupling.csv")
    its = [int(x["iterations"]) for x in rows]
    bad = [x["step"] for x in rows if int(x["iterations"]) >= max_it or float(x["force_residual_rel"]) > rtol
           or float(x["displacement_residual_rel"]) > rtol]
    check(not bad, f"all {len(rows)} steps converged with IQN-ILS below rtol {rtol}: iterations mean {sum(its) / len(its):.2f}, max {max(its)}")
    fl = r.csv("fluid.csv")
    check(float(fl[-1]["time"]) > 0.0195, f"the run reached 20 ms ({float(fl[-1]['time']) * 1e3:.1f} ms)")
    front, peak = check_speeds(s)
    t = [float(x["time"]) for x in fl]
    q = [float(x["outlet_flow"]) for x in fl]
    ta = half_time(t, q)
    # thin wall: 50 mm / 5.48 m/s = 9.1 ms; thick wall 9.9 ms, plus the pulse's build-up at the inlet
    check(0.009 < ta < 0.011, f"the pulse reaches the outlet (half of the outlet flow's first peak) at {ta * 1e3:.2f} ms")
    print(f"figures: peak speed {peak:.3f} m/s ({peak / C_MK - 1:+.1%} thin, {peak / C_L - 1:+.1%} thick), front speed {front:.3f} m/s "
          f"({front / C_MK - 1:+.1%} thin, {front / C_L - 1:+.1%} thick), outlet at {ta * 1e3:.2f} ms, iterations mean {sum(its) / len(its):.2f} max {max(its)}")


if __name__ == "__main__":
    if len(sys.argv) >= 2 and sys.argv[1] == "--run":
        # an hour's run: into a folder that stays (the tests' scratch goes when they pass)
        out = os.path.abspath(os.path.join("out", "pulse-tube-check"))
        os.makedirs(out, exist_ok=True)
        check_run(fsirun(case("pulse-tube", "pulse-tube.yaml"), *sys.argv[2:], timeout=36000, outdir=out))
        print(f"the run is in {out}")
    elif len(sys.argv) == 2 and os.path.isdir(sys.argv[1]):
        check_run(Run(0, "", "", sys.argv[1], 0.0))
    else:
        fail(f"usage: pulse_speed.py OUTDIR | --run [fsirun options]   (fsirun in {BIN})")
