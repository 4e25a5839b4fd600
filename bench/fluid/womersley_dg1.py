#!/usr/bin/env python3
"""The time error of dG(1) alone, for the flow of the Womersley study (bench/fluid/womersley_study.py):
fully developed pipe flow driven by the flow rate, without the 3D code's stabilisation. Not a ctest.

    python3 bench/fluid/womersley_dg1.py [--elements 200] [--cycles 3] [--k 25,50,...,800]
                                         [--flux interpolate,project]

The model: the axial velocity u(r, t) of a straight rigid pipe (R = 2 mm, rho = 1000 kg/m^3, mu = 4e-3
Pa s, the ICA waveform of cases/womersley, 20 modes, Q_mean = 4 mL/s), rho du/dt = -g(t) + mu (1/r)
d/dr (r du/dr), u(R) = 0, with the pressure gradient g(t) the multiplier of the flux constraint
int 2 pi r u dr = Q(t): the same index-2 structure (velocity under a constraint, pressure its
multiplier) as the 3D equations with a Dirichlet inflow. Space: P1 elements in r, uniform, exact
integrals. Time: what fsi-fluid does on each slab: u and g linear in time and discontinuous between
slabs (unknowns at t_n^+ and t_{n+1}^-), tested with linear-in-time functions, the jump rho (u_n^+ -
u_n^-) against w_n^+, and the flux imposed at both levels from Q(t_n) and Q(t_{n+1}) (fsi-fluid
imposes the inlet profile at t_n and t_{n+1}, FluidSetDirichletValues; --flux project imposes instead
the L2 projection of Q(t) onto linear functions on the slab, the data dG(1) itself would take). Started from rest `--cycles`
periods before each end time (the slowest mode decays like exp(-5.78 nu t / R^2), 7e-8 after 3
periods), so every dt is compared at the same physical time from the same periodic state.

Per dt = T/k, at peak systole (t = 0.1085 s) and end diastole (t = 0.938 s), as the 3D study's d_k:
the L2 (area) difference of u(t^-) between dt = T/k and T/2k, over sqrt(pi R^2) and the centreline
velocity; the same, relative, for the WSS (mu du/dr of the wall element) and for g at t^-. Observed
order log2(d_k / d_2k). The radial discretisation is the same for every dt: what differs is time.
Under a minute (pure Python: this machine has no numpy)."""
import argparse
import math
import os

REPO = os.path.abspath(os.path.join(os.path.dirname(__file__), "..", ".."))
WAVE = os.path.join(REPO, "cases", "womersley", "ica-flow-fourier.txt")
T, RHO, MU, R, QMEAN = 0.951, 1000.0, 4.0e-3, 2e-3, 4.0e-6
TIMES = {"systole": 0.1085, "diastole": 0.938}


def waveform(path, modes=20):
    ab = [tuple(map(float, l.split()[1:3])) for l in open(path) if l.strip() and not l.startswith("#")][:modes]
    return lambda t: QMEAN * (1 + sum(a * math.cos(2 * math.pi * (k + 1) * t / T) + b * math.sin(2 * math.pi * (k + 1) * t / T) for k, (a, b) in enumerate(ab)))


class Pipe:
    """P1 in r on [0, R], the wall node removed (u = 0): mass M, stiffness K (weight 2 pi r), flux b, as
    tridiagonal bands (diagonal, upper = lower)."""

    def __init__(self, ne):
        self.n, self.h = ne, R / ne
        n, h = ne, R / ne
        self.Md, self.Mo, self.Kd, self.Ko, self.b = [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n, [0.0] * n
        for e in range(ne):
            ra, rb, i = e * h, (e + 1) * h, e
            me = [2 * math.pi * h / 12 * v for v in (3 * ra + rb, ra + rb, ra + 3 * rb)]
            ke = 2 * math.pi * (ra + rb) / 2 / h
            be = [2 * math.pi * h / 6 * v for v in (2 * ra + rb, ra + 2 * rb)]
            self.Md[i] += me[0]
            self.Kd[i] += ke
            self.b[i] += be[0]
            if i + 1 < n:
                self.Md[i + 1] += me[2]
                self.Kd[i + 1] += ke
                self.b[i + 1] += be[1]
                self.Mo[i] += me[1]
                self.Ko[i] -= ke

    def mass(self, u):
        n = self.n
        return [self.Md[i] * u[i] + (self.Mo[i] * u[i + 1] if i + 1 < n else 0) + (self.Mo[i - 1] * u[i - 1] if i > 0 else 0) for i in range(n)]


def solve2(a, x):
    det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
    return [(a[1][1] * x[0] - a[0][1] * x[1]) / det, (a[0][0] * x[1] - a[1][0] * x[0]) / det]


def mul2(a, b):
    return [[a[i][0] * b[0][j] + a[i][1] * b[1][j] for j in range(2)] for i in range(2)]


class Slab:
    """One dG(1) slab of length dt: the 2x2-block tridiagonal matrix of (u_n^+, u_{n+1}^-) per node,
    factored once (block Thomas), and its response to the two pressure-gradient unknowns."""

    def __init__(self, p, dt):
        self.p, self.dt = p, dt

        def block(m, k):  # rows: test level 0, 1; columns: u0, u1
            return [[RHO * m / 2 + MU * k * dt / 3, RHO * m / 2 + MU * k * dt / 6],
                    [-RHO * m / 2 + MU * k * dt / 6, RHO * m / 2 + MU * k * dt / 3]]
        n = p.n
        self.D = [block(p.Md[i], p.Kd[i]) for i in range(n)]
        self.O = [block(p.Mo[i], p.Ko[i]) for i in range(n - 1)]
        # block Thomas: D'_i = D_i - O_{i-1} D'_{i-1}^-1 O_{i-1}; keep the multipliers
        self.Dp, self.L = [self.D[0]], []
        for i in range(1, n):
            inv = self.inv(self.Dp[i - 1])
            l = mul2(self.O[i - 1], inv)
            self.L.append(l)
            lo = mul2(l, self.O[i - 1])
            self.Dp.append([[self.D[i][r][c] - lo[r][c] for c in range(2)] for r in range(2)])
        # response to g0 = 1 and g1 = 1 (the b g term moved to the right-hand side)
        self.Z = [self.solve([[-p.b[i] * dt * 2 / 6, -p.b[i] * dt / 6] for i in range(n)]),
                  self.solve([[-p.b[i] * dt / 6, -p.b[i] * dt * 2 / 6] for i in range(n)])]
        self.C = [[sum(p.b[i] * self.Z[j][i][l] for i in range(n)) for j in range(2)] for l in range(2)]

    @staticmethod
    def inv(a):
        det = a[0][0] * a[1][1] - a[0][1] * a[1][0]
        return [[a[1][1] / det, -a[0][1] / det], [-a[1][0] / det, a[0][0] / det]]

    def solve(self, rhs):
        n, y = self.p.n, [list(rhs[0])]
        for i in range(1, n):
            l = self.L[i - 1]
            y.append([rhs[i][r] - l[r][0] * y[i - 1][0] - l[r][1] * y[i - 1][1] for r in range(2)])
        x = [None] * n
        x[n - 1] = solve2(self.Dp[n - 1], y[n - 1])
        for i in range(n - 2, -1, -1):
            o = self.O[i]
            x[i] = solve2(self.Dp[i], [y[i][r] - o[r][0] * x[i + 1][0] - o[r][1] * x[i + 1][1] for r in range(2)])
        return x

    def step(self, u_prev, q0, q1):
        """u_prev = u_n^-; returns u_{n+1}^- and (g_n^+, g_{n+1}^-)."""
        p, mu_prev = self.p, self.p.mass(u_prev)
        y = self.solve([[RHO * mu_prev[i], 0.0] for i in range(p.n)])
        f = [sum(p.b[i] * y[i][l] for i in range(p.n)) for l in range(2)]
        g = solve2(self.C, [q0 - f[0], q1 - f[1]])
        u1 = [y[i][1] + g[0] * self.Z[0][i][1] + g[1] * self.Z[1][i][1] for i in range(p.n)]
        return u1, g


GAUSS4 = [(-0.8611363115940526, 0.3478548451374538), (-0.3399810435848563, 0.6521451548625461),
          (0.3399810435848563, 0.6521451548625461), (0.8611363115940526, 0.3478548451374538)]


def flux_levels(Q, ta, dt, flux):
    """The flux imposed at t_n^+ and t_{n+1}^-: interpolate (Q(t_n), Q(t_{n+1})), what fsi-fluid does,
    or project (the L2 projection of Q onto linear functions on the slab, the dG(1)-consistent data)."""
    if flux == "interpolate":
        return Q(ta), Q(ta + dt)
    m = [0.0, 0.0]  # int psi_l Q dt / dt, psi_0 = 1 - s, psi_1 = s, s in [0, 1]
    for x, w in GAUSS4:
        s = (1 + x) / 2
        q = Q(ta + s * dt) * w / 2
        m[0] += (1 - s) * q
        m[1] += s * q
    return 4 * m[0] - 2 * m[1], 4 * m[1] - 2 * m[0]  # inverse of [[1/3, 1/6], [1/6, 1/3]]


def run(p, k, t_end, cycles, Q, flux="interpolate"):
    dt, steps = T / k, cycles * k
    slab, u, g, t0 = Slab(p, dt), [0.0] * p.n, None, t_end - cycles * T
    for s in range(steps):
        u, g = slab.step(u, *flux_levels(Q, t0 + s * dt, dt, flux))
    return u, g[1]


def l2_difference(p, u, v):
    """The L2 (area) norm of u - v over sqrt(pi R^2) and v's centreline velocity."""
    e = [a - b for a, b in zip(u, v)]
    return math.sqrt(sum(x * y for x, y in zip(e, p.mass(e))) / (math.pi * R * R)) / v[0]


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("--elements", type=int, default=200)
    ap.add_argument("--cycles", type=int, default=3)
    ap.add_argument("--k", default="25,50,100,200,400,800", help="dt = T/k")
    ap.add_argument("--flux", default="interpolate,project", help="time treatment of the imposed flux (flux_levels)")
    args = ap.parse_args()
    p, Q, ks = Pipe(args.elements), waveform(WAVE), [int(x) for x in args.k.split(",")]
    print(f"dG(1) in time, {args.elements} radial P1 elements, from rest {args.cycles} periods before each time")
    print("d_k = the difference between dt = T/k and T/2k (definitions in the docstring)")
    print("\n| flux | when | dt | centreline (m/s) | velocity d_k | order | WSS d_k | order | dp/dz d_k | order |\n|---|---|---|---|---|---|---|---|---|---|")
    wss = lambda u: MU * u[-1] / p.h  # mu |du/dr| at the wall from the wall element (u(R) = 0)
    for flux, (when, t_end) in [(f, w) for f in args.flux.split(",") for w in TIMES.items()]:
        res = [run(p, k, t_end, args.cycles, Q, flux) for k in ks]
        d = [(l2_difference(p, u, v), abs(wss(u) - wss(v)) / wss(v), abs(g - h) / abs(h)) for (u, g), (v, h) in zip(res, res[1:])]
        for i, k in enumerate(ks[:-1]):
            o = ["" if i == 0 else f"{math.log(d[i - 1][j] / d[i][j]) / math.log(ks[i] / ks[i - 1]):.2f}" for j in range(3)]
            print(f"| {flux} | {when} | T/{k} | {res[i][0][0]:.4f} | {100 * d[i][0]:.2e}% | {o[0]} | {100 * d[i][1]:.2e}% | {o[1]} | {100 * d[i][2]:.2e}% | {o[2]} |", flush=True)

if __name__ == "__main__":
    main()
