#!/usr/bin/env python3
"""What the pulse tube's physics predicts for the wall probes, without the FSI code: a linear,
axisymmetric one-mode model of the tube (cases/pulse-tube/README.md, "Why the peak speed is not
Moens-Korteweg"), solved in the Laplace domain and turned into the probes' radial wall displacement
u(s, t) at the case's stations, then measured like fsi-fluid measures them (peak time by a parabola
through the largest sample and its neighbours, half-peak time by linear interpolation, samples every
dt = 1e-4 s).

The model, for a wave exp(s t - g x) in a tube 0 < x < L with wall pressure P_in(s) at the inlet
(1333.2 Pa for 3 ms) and 0 at the outlet (open end, the zero-traction outlet):
  fluid  incompressible, p = C J0(g r) (harmonic), radial momentum rho_eff s v_r = -dp/dr;
         rho_eff = rho / (1 - F10(Womersley)) with the viscosity (switch `visc`), or rho;
         without radial inertia (switch `radial` off) the long-wave form J1(gR) = gR/2, J0 = 1
  wall   (K(g) + m s^2) u = p(R): K from the thick (Lame, sigma_z = 0) ring at the lumen
         (switch `thick`; else the thin-wall E h / R^2), m the wall's mass per lumen area for the
         Lame displacement profile (switch `mass`), bending D g^4 (switch `bend`), axial inertia
         of the wall through Poisson (switch `axial`)
  dispersion  (K(g) + m s^2) g J1(gR) = rho_eff s^2 J0(gR), continued in s from the long-wave root
  tube   p_w(x) = P_in sinh(g (L - x)) / sinh(g L), u = p_w / (K + m s^2)
Thin wall without inertia gives exactly c = sqrt(E h / (2 rho R)) = 5.48 m/s (the first row).
The clamped wall ends are left out (their bending layers, about sqrt(R h) = 2 mm, are far from
the stations).

  python3 cases/pulse-tube/pulse-model.py                     the table of effects
  python3 cases/pulse-tube/pulse-model.py -lowpass 1500       also the signals low-passed (exp(-(w/wf)^2))
  python3 cases/pulse-tube/pulse-model.py -csv out/pulse-tube/fluid.csv   and a run's probes beside
Needs mpmath (Debian python3-mpmath) for Bessel functions of complex argument.
"""
import argparse
import cmath
import csv
import math

import mpmath

E, NU, RHO_S = 3.0e5, 0.3, 1200.0  # wall
A, B = 0.005, 0.006  # inner and outer radius
RHO, MU = 1000.0, 0.003  # blood
L, P0, T0 = 0.05, 1333.2, 3.0e-3  # tube length, inlet traction and its duration
H = B - A


def lame():
    """Lumen stiffness p / u_r(a) of the thick ring (sigma_z = 0) and the wall mass per lumen area
    for the Lame profile u(r) ~ (1 - nu) r + (1 + nu) b^2 / r (kinetic energy equivalent)."""
    k = E / (A * ((B * B + A * A) / (B * B - A * A) + NU))
    def prof(r):
        return (1 - NU) * r + (1 + NU) * B * B / r
    n, m = 400, 0.0
    for i in range(n):
        r = A + (i + 0.5) * H / n
        m += (prof(r) / prof(A)) ** 2 * r * H / n
    return k, RHO_S * m / A


def rho_eff(s, visc):
    if not visc:
        return RHO
    lam = cmath.sqrt(-s * A * A * RHO / MU)  # Womersley: Lambda^2 = i^3 alpha^2
    f10 = 2 * complex(mpmath.besselj(1, lam)) / (lam * complex(mpmath.besselj(0, lam)))
    return RHO / (1 - f10)


def transfer(opts, stations, sigma=100.0, period=0.2, wmax=2.0e4):
    """U(x_k, s) on the line s = sigma + i w, w = 0 .. wmax (step 2 pi / period)."""
    k0, m = lame() if opts["thick"] else (E * H / A**2, RHO_S * H)
    if not opts["mass"]:
        m = 0.0
    d = E * H**3 / (12 * (1 - NU**2)) if opts["bend"] else 0.0
    cb2 = E / (RHO_S * (1 - NU**2))  # the wall's bar speed squared

    def stiff(g, s):
        k = k0
        if opts["axial"]:
            k = k0 * (1 - NU**2 * g * g / (g * g - s * s / cb2)) / (1 - NU**2)
        return k + d * g**4

    def f(g, s, re):
        k = stiff(g, s)
        if opts["radial"]:
            return (k + m * s * s) * g * complex(mpmath.besselj(1, g * A)) - re * s * s * complex(mpmath.besselj(0, g * A))
        return (k + m * s * s) * g * g * A / 2 - re * s * s

    dw = 2 * math.pi / period
    nw = int(wmax / dw)
    g, rows = None, []
    for j in range(nw + 1):
        s = complex(sigma, j * dw)
        re = rho_eff(s, opts["visc"])
        if g is None:
            g = s / math.sqrt(k0 * A / (2 * RHO))
        for _ in range(60):  # secant steps from the previous frequency's root
            fg = f(g, s, re)
            dg = 1e-7 * abs(g) + 1e-12
            step = fg * dg / (f(g + dg, s, re) - fg)
            g -= step
            if abs(step) < 1e-12 * abs(g):
                break
        if g.real < 0:
            g = -g
        k = stiff(g, s)
        pin = P0 * (1 - cmath.exp(-s * T0)) / s
        rows.append((s, [pin * cmath.sinh(g * (L - x)) / cmath.sinh(g * L) / (k + m * s * s) for x in stations]))
    return rows


def signals(rows, times, lowpass=None):
    """Inverse Laplace transform (Bromwich line, trapezoid in w, Lanczos factors) at the times."""
    sigma, dw, n = rows[0][0].real, rows[1][0].imag, len(rows)
    out = []
    for t in times:
        vals = []
        for k in range(len(rows[0][1])):
            acc = 0.0
            for j, (s, u) in enumerate(rows):
                w = 0.5 if j == 0 else math.sin(math.pi * j / n) / (math.pi * j / n)
                if lowpass:
                    w *= math.exp(-((s.imag / lowpass) ** 2))
                acc += w * (u[k] * cmath.exp(complex(0, s.imag * t))).real
            vals.append(math.exp(sigma * t) * acc * dw / math.pi)
        out.append(vals)
    return out


def measure(times, u):
    """fsi-fluid's probe measurement: peak time and value (parabola), first half-peak time."""
    i = max(range(len(u)), key=lambda j: u[j])
    if i == 0 or i == len(u) - 1:
        return None
    a, b, c = u[i - 1], u[i], u[i + 1]
    x = 0.5 * (a - c) / (a - 2 * b + c) if a - 2 * b + c < 0 else 0.0
    dt = times[1] - times[0]
    tp, up = times[i] + x * dt, b - 0.25 * (a - c) * x
    th = times[i]
    for j in range(i + 1):
        if u[j] >= 0.5 * up:
            u0, t0 = (u[j - 1], times[j - 1]) if j else (0.0, times[0] - dt)
            th = t0 + (0.5 * up - u0) / (u[j] - u0) * (times[j] - t0)
            break
    return tp, up, th


def speeds(stations, times, series):
    m = [measure(times, [v[k] for v in series]) for k in range(len(stations))]
    ds = stations[-1] - stations[0]
    return m, ds / (m[-1][0] - m[0][0]), ds / (m[-1][2] - m[0][2])


ROWS = [
    ("thin wall, no inertia, inviscid (Moens-Korteweg)", dict(thick=False, mass=False, radial=False, visc=False, bend=False, axial=False)),
    ("thick wall (Lame ring at the lumen)", dict(thick=True, mass=False, radial=False, visc=False, bend=False, axial=False)),
    ("+ wall inertia", dict(thick=True, mass=True, radial=False, visc=False, bend=False, axial=False)),
    ("+ fluid radial inertia", dict(thick=True, mass=True, radial=True, visc=False, bend=False, axial=False)),
    ("+ wall bending and axial inertia", dict(thick=True, mass=True, radial=True, visc=False, bend=True, axial=True)),
    ("+ viscosity (Womersley): all", dict(thick=True, mass=True, radial=True, visc=True, bend=True, axial=True)),
]

if __name__ == "__main__":
    ap = argparse.ArgumentParser(description=__doc__.split("\n")[0])
    ap.add_argument("-stations", default="0.0125,0.0375", help="probe positions from the inlet, m")
    ap.add_argument("-lowpass", type=float, nargs="*", default=[], help="also with the signals low-passed at these w (rad/s)")
    ap.add_argument("-csv", help="a run's fluid.csv: its probes measured the same way")
    ap.add_argument("-dt", type=float, default=1.0e-4)
    args = ap.parse_args()
    st = [float(x) for x in args.stations.split(",")]
    times = [i * args.dt for i in range(1, int(round(0.02 / args.dt)) + 1)]
    c_mk = math.sqrt(E * H / (2 * RHO * A))
    print(f"thin-wall Moens-Korteweg c = {c_mk:.3f} m/s; thick-wall long-wave c = {math.sqrt(lame()[0] * A / (2 * RHO)):.3f} m/s")
    print("| model | lowpass (rad/s) | peak times (ms) | peak speed (m/s) | half-peak times (ms) | half-peak speed (m/s) |")
    print("|---|---|---|---|---|---|")
    for name, o in ROWS:
        rows = transfer(o, st)
        for lp in [None] + (args.lowpass if o["visc"] else []):
            m, cp, ch = speeds(st, times, signals(rows, times, lp))
            print(f"| {name} | {lp or '-'} | {' / '.join(f'{x[0] * 1e3:.2f}' for x in m)} | {cp:.2f} ({cp / c_mk - 1:+.0%}) "
                  f"| {' / '.join(f'{x[2] * 1e3:.2f}' for x in m)} | {ch:.2f} ({ch / c_mk - 1:+.0%}) |", flush=True)
    if args.csv:
        r = list(csv.DictReader(open(args.csv)))
        ks = [k for k in r[0] if k.startswith("probe_")]
        t = [float(x["time"]) for x in r]
        ser = [[float(x[k]) for k in (ks[0], ks[-1])] for x in r]
        m, cp, ch = speeds(st, t, ser)
        print(f"| {args.csv} | | {' / '.join(f'{x[0] * 1e3:.2f}' for x in m)} | {cp:.2f} ({cp / c_mk - 1:+.0%}) "
              f"| {' / '.join(f'{x[2] * 1e3:.2f}' for x in m)} | {ch:.2f} ({ch / c_mk - 1:+.0%}) |")
