/* The quasi-1D flexible tube: parameters, tube law, fluid step and monolithic step (see tube1d.h). */
#include "tube1d.h"
#include <math.h>
#include <string.h>

PetscErrorCode Tube1dParamsSetDefaults(Tube1dParams *par)
{
  PetscFunctionBeginUser;
  par->cells         = 100;
  par->length        = 10;
  par->density       = 1;
  par->u0            = 10;
  par->u_amplitude   = 3;
  par->frequency     = 5;
  par->stabilization = 0;
  par->newton_max_it = 50;
  par->newton_stol   = 1e-12;
  par->E             = 10000;
  par->a0            = 1;
  par->p0            = 0;
  par->r0            = 1 / PetscSqrtReal(PETSC_PI);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dParamsSetFromOptions(MPI_Comm comm, Tube1dParams *par)
{
  PetscFunctionBeginUser;
  PetscOptionsBegin(comm, NULL, "1D elastic tube: fluid", NULL);
  PetscCall(PetscOptionsInt("-fluid_cells", "Number of cells along the tube (the interface nodes)", NULL, par->cells,
                            &par->cells, NULL));
  PetscCall(PetscOptionsReal("-fluid_length", "Tube length L", NULL, par->length, &par->length, NULL));
  PetscCall(PetscOptionsReal("-fluid_density", "Fluid density rho", NULL, par->density, &par->density, NULL));
  PetscCall(
      PetscOptionsReal("-fluid_u0", "Mean inlet velocity, and the initial velocity", NULL, par->u0, &par->u0, NULL));
  PetscCall(PetscOptionsReal("-fluid_u_amplitude", "Amplitude A of u_in(t) = u0 + A sin(2 pi f t)", NULL,
                             par->u_amplitude, &par->u_amplitude, NULL));
  PetscCall(PetscOptionsReal("-fluid_frequency", "Frequency f of the inlet velocity", NULL, par->frequency,
                             &par->frequency, NULL));
  PetscCall(PetscOptionsReal("-fluid_stabilization",
                             "Pressure-stabilisation coefficient alpha in the continuity equation", NULL,
                             par->stabilization, &par->stabilization, NULL));
  PetscCall(PetscOptionsInt("-fluid_newton_max_it", "Most Newton iterations per solve", NULL, par->newton_max_it,
                            &par->newton_max_it, NULL));
  PetscCall(PetscOptionsReal("-fluid_newton_stol", "Newton stops when |update| <= stol (1 + |x|) (max norms)", NULL,
                             par->newton_stol, &par->newton_stol, NULL));
  PetscOptionsEnd();
  PetscOptionsBegin(comm, NULL, "1D elastic tube: wall", NULL);
  PetscCall(PetscOptionsReal("-solid_E", "Young's modulus E (c^2 = E/(2 r0))", NULL, par->E, &par->E, NULL));
  PetscCall(PetscOptionsReal("-solid_a0", "Reference area a0 of the tube law", NULL, par->a0, &par->a0, NULL));
  PetscCall(PetscOptionsReal("-solid_p0", "Reference pressure p0 of the tube law", NULL, par->p0, &par->p0, NULL));
  PetscCall(PetscOptionsReal("-solid_r0", "Reference radius r0", NULL, par->r0, &par->r0, NULL));
  PetscOptionsEnd();

  PetscCheck(par->cells >= 4, comm, PETSC_ERR_USER_INPUT,
             "fluid: cells = %" PetscInt_FMT ": the tube needs at least 4 cells", par->cells);
  PetscCheck(par->length > 0, comm, PETSC_ERR_USER_INPUT, "fluid: length = %g must be positive", (double)par->length);
  PetscCheck(par->density > 0, comm, PETSC_ERR_USER_INPUT, "fluid: density = %g must be positive",
             (double)par->density);
  PetscCheck(par->stabilization >= 0, comm, PETSC_ERR_USER_INPUT, "fluid: stabilization = %g must not be negative",
             (double)par->stabilization);
  PetscCheck(par->newton_max_it >= 1 && par->newton_max_it <= TUBE1D_MAX_NEWTON, comm, PETSC_ERR_USER_INPUT,
             "fluid: newton_max_it = %" PetscInt_FMT " must be in 1..%d", par->newton_max_it, TUBE1D_MAX_NEWTON);
  PetscCheck(par->newton_stol > 0, comm, PETSC_ERR_USER_INPUT, "fluid: newton_stol = %g must be positive",
             (double)par->newton_stol);
  PetscCheck(par->E > 0, comm, PETSC_ERR_USER_INPUT, "solid: E = %g must be positive", (double)par->E);
  PetscCheck(par->a0 > 0, comm, PETSC_ERR_USER_INPUT, "solid: a0 = %g must be positive", (double)par->a0);
  PetscCheck(par->r0 > 0, comm, PETSC_ERR_USER_INPUT, "solid: r0 = %g must be positive", (double)par->r0);
  PetscCheck(par->p0 < 2 * Tube1dWaveSpeed2(par), comm, PETSC_ERR_USER_INPUT,
             "solid: p0 = %g must be below 2 c^2 = E/r0 = %g", (double)par->p0, (double)(2 * Tube1dWaveSpeed2(par)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dParamsView(const Tube1dParams *par, FILE *fp)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFPrintf(PETSC_COMM_SELF, fp,
                         "tube: N = %" PetscInt_FMT ", L = %g, rho = %g, u_in = %g + %g sin(2 pi %g t), alpha = %g; "
                                                    "wall: E = %g, a0 = %g, p0 = %g, r0 = %g, c^2 = %g\n",
                         par->cells, (double)par->length, (double)par->density, (double)par->u0,
                         (double)par->u_amplitude, (double)par->frequency, (double)par->stabilization, (double)par->E,
                         (double)par->a0, (double)par->p0, (double)par->r0, (double)Tube1dWaveSpeed2(par)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscReal Tube1dInletVelocity(const Tube1dParams *par, PetscReal t)
{
  return par->u0 + par->u_amplitude * PetscSinReal(2 * PETSC_PI * par->frequency * t);
}

PetscErrorCode Tube1dStateCreate(const Tube1dParams *par, Tube1dState *s)
{
  PetscFunctionBeginUser;
  s->n = par->cells;
  PetscCall(PetscMalloc3(s->n, &s->u, s->n, &s->p, s->n, &s->a));
  for (PetscInt i = 0; i < s->n; i++) {
    s->u[i] = par->u0;
    s->p[i] = par->p0;
    s->a[i] = par->a0;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dStateCopy(const Tube1dState *from, Tube1dState *to)
{
  PetscFunctionBeginUser;
  PetscCheck(from->n == to->n, PETSC_COMM_SELF, PETSC_ERR_ARG_SIZ,
             "states of %" PetscInt_FMT " and %" PetscInt_FMT " cells", from->n, to->n);
  PetscCall(PetscArraycpy(to->u, from->u, from->n));
  PetscCall(PetscArraycpy(to->p, from->p, from->n));
  PetscCall(PetscArraycpy(to->a, from->a, from->n));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dStateDestroy(Tube1dState *s)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree3(s->u, s->p, s->a));
  s->n = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dAreaFromPressure(const Tube1dParams *par, PetscInt n, const PetscReal p[], PetscReal a[],
                                      PetscReal dadp[])
{
  const PetscReal twoc2 = 2 * Tube1dWaveSpeed2(par);

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++) {
    const PetscReal q = (twoc2 - par->p0) / (twoc2 - p[i]);

    PetscCheck(p[i] < twoc2 && PetscIsNormalReal(q), PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
               "tube law: pressure %g at node %" PetscInt_FMT " is not below 2 c^2 = %g: the tube has no area there",
               (double)p[i], i, (double)twoc2);
    a[i] = par->a0 * q * q;
    if (dadp) dadp[i] = 2 * a[i] / (twoc2 - p[i]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dPressureFromArea(const Tube1dParams *par, PetscInt n, const PetscReal a[], PetscReal p[])
{
  const PetscReal twoc2 = 2 * Tube1dWaveSpeed2(par);

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++) {
    PetscCheck(a[i] > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
               "tube law: area %g at node %" PetscInt_FMT " is not positive", (double)a[i], i);
    p[i] = twoc2 - (twoc2 - par->p0) * PetscSqrtReal(par->a0 / a[i]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dAreaFromPressureNewton(const Tube1dParams *par, PetscInt n, const PetscReal p[], PetscReal a[],
                                            PetscInt *maxit)
{
  const PetscReal twoc2 = 2 * Tube1dWaveSpeed2(par), k = twoc2 - par->p0;
  const PetscInt itmax = 100;

  PetscFunctionBeginUser;
  *maxit = 0;
  for (PetscInt i = 0; i < n; i++) {
    PetscReal x = a[i] > 0 && PetscIsNormalReal(a[i]) ? a[i] : par->a0;
    PetscInt it;

    PetscCheck(p[i] < twoc2, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
               "tube law: pressure %g at node %" PetscInt_FMT " is not below 2 c^2 = %g: the tube has no area there",
               (double)p[i], i, (double)twoc2);
    for (it = 0; it < itmax; it++) {
      const PetscReal w    = PetscSqrtReal(par->a0 / x);
      const PetscReal r    = twoc2 - k * w - p[i]; /* P(x) - p */
      const PetscReal drdx = 0.5 * k * w / x;
      PetscReal dx         = -r / drdx;

      while (x + dx <= 0) dx *= 0.5; /* P is concave: a step from above the root may overshoot below zero */
      x += dx;
      if (PetscAbsReal(dx) <= 4 * PETSC_MACHINE_EPSILON * x) break;
    }
    PetscCheck(it < itmax, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
               "tube law Newton: no convergence in %" PetscInt_FMT " iterations at node %" PetscInt_FMT
               " (pressure %g)",
               itmax, i, (double)p[i]);
    a[i]   = x;
    *maxit = PetscMax(*maxit, it + 1);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The fluid rows for N cells. Unknowns are packed per cell with stride nc: u_j at nc j, p_j at nc j + 1
   and, when nc == 3, a_j at nc j + 2 (then the area derivatives enter J too). Rows: nc i (momentum, or
   the inlet velocity / outlet velocity condition) and nc i + 1 (continuity, or the inlet pressure /
   outlet pressure condition). J is dense row-major of size nc N, added to; NULL for F only. */
static PetscErrorCode FluidAssemble(const Tube1dParams *par, const Tube1dState *old, PetscReal t_new, PetscReal dt,
                                    const PetscReal u[], const PetscReal p[], const PetscReal a[], PetscInt nc,
                                    PetscReal F[], PetscReal J[])
{
  const PetscInt N = par->cells, n = nc * N;
  const PetscReal h = Tube1dCellWidth(par) / dt, rho = par->density, alpha = par->stabilization;
  const PetscReal c2        = Tube1dWaveSpeed2(par);
  const PetscBool with_area = (PetscBool)(nc == 3);

#define UC(j) (nc * (j))
#define PC(j) (nc * (j) + 1)
#define AC(j) (nc * (j) + 2)
#define JADD(r, c, v) (J[(r)*n + (c)] += (v))
  PetscFunctionBeginUser;
  for (PetscInt i = 1; i < N - 1; i++) {
    const PetscInt rm = nc * i, rc = nc * i + 1;

    F[rm] = h * (a[i] * u[i] - old->a[i] * old->u[i]);
    F[rc] = h * (a[i] - old->a[i]) - alpha / rho * (p[i + 1] - 2 * p[i] + p[i - 1]);
    if (J) {
      JADD(rm, UC(i), h * a[i]);
      JADD(rc, PC(i - 1), -alpha / rho);
      JADD(rc, PC(i), 2 * alpha / rho);
      JADD(rc, PC(i + 1), -alpha / rho);
      if (with_area) {
        JADD(rm, AC(i), h * u[i]);
        JADD(rc, AC(i), h);
      }
    }
    for (PetscInt side = 0; side < 2; side++) {
      const PetscInt L = side ? i : i - 1, R = L + 1;
      const PetscReal sg = side ? 1 : -1; /* outflow face +, inflow face - */
      const PetscReal af = 0.5 * (a[L] + a[R]), uf = 0.5 * (u[L] + u[R]), Q = af * uf;
      const PetscInt up   = Q >= 0 ? L : R;
      const PetscReal uup = u[up], dp = p[R] - p[L];

      F[rm] += sg * Q * uup + 0.5 / rho * af * dp;
      F[rc] += sg * Q;
      if (J) {
        JADD(rc, UC(L), sg * 0.5 * af);
        JADD(rc, UC(R), sg * 0.5 * af);
        JADD(rm, UC(L), sg * 0.5 * af * uup);
        JADD(rm, UC(R), sg * 0.5 * af * uup);
        JADD(rm, UC(up), sg * Q);
        JADD(rm, PC(R), 0.5 / rho * af);
        JADD(rm, PC(L), -0.5 / rho * af);
        if (with_area) {
          JADD(rc, AC(L), sg * 0.5 * uf);
          JADD(rc, AC(R), sg * 0.5 * uf);
          JADD(rm, AC(L), sg * 0.5 * uf * uup + 0.25 / rho * dp);
          JADD(rm, AC(R), sg * 0.5 * uf * uup + 0.25 / rho * dp);
        }
      }
    }
  }
  /* inlet: prescribed velocity, pressure extrapolated linearly */
  F[UC(0)] = u[0] - Tube1dInletVelocity(par, t_new);
  F[PC(0)] = p[0] - 2 * p[1] + p[2];
  if (J) {
    JADD(UC(0), UC(0), 1);
    JADD(PC(0), PC(0), 1);
    JADD(PC(0), PC(1), -2);
    JADD(PC(0), PC(2), 1);
  }
  /* outlet: velocity extrapolated linearly, non-reflecting pressure */
  {
    const PetscInt i   = N - 1;
    const PetscReal s2 = (c2 - 0.5 * old->p[i]) / rho;
    PetscReal s;

    PetscCheck(s2 > 0, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
               "fluid outlet: pressure %g at t_n is not below 2 c^2 = %g", (double)old->p[i], (double)(2 * c2));
    s        = PetscSqrtReal(rho) * (PetscSqrtReal(s2) - 0.25 * (u[i] - old->u[i])); /* sqrt(c^2 - p/2) at t_{n+1} */
    F[UC(i)] = u[i] - 2 * u[i - 1] + u[i - 2];
    F[PC(i)] = p[i] - 2 * (c2 - s * s);
    if (J) {
      JADD(UC(i), UC(i), 1);
      JADD(UC(i), UC(i - 1), -2);
      JADD(UC(i), UC(i - 2), 1);
      JADD(PC(i), PC(i), 1);
      JADD(PC(i), UC(i), -PetscSqrtReal(rho) * s);
    }
  }
#undef UC
#undef PC
#undef AC
#undef JADD
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Solves A x = b in place (x returned in b) by Gaussian elimination with partial pivoting restricted to
   the band of A, which is found from A's nonzeros. A is dense row-major n x n and is overwritten. */
static PetscErrorCode BandSolve(PetscInt n, PetscReal A[], PetscReal b[])
{
  PetscInt kl = 0, ku = 0;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt j = 0; j < n; j++)
      if (A[i * n + j] != 0) {
        kl = PetscMax(kl, i - j);
        ku = PetscMax(ku, j - i);
      }
  for (PetscInt k = 0; k < n; k++) {
    const PetscInt rmax = PetscMin(n - 1, k + kl), cmax = PetscMin(n - 1, k + ku + kl);
    PetscInt piv = k;

    for (PetscInt r = k + 1; r <= rmax; r++)
      if (PetscAbsReal(A[r * n + k]) > PetscAbsReal(A[piv * n + k])) piv = r;
    PetscCheck(A[piv * n + k] != 0, PETSC_COMM_SELF, PETSC_ERR_MAT_LU_ZRPVT,
               "Newton: the Jacobian is singular (column %" PetscInt_FMT ")", k);
    if (piv != k) {
      for (PetscInt c = k; c <= cmax; c++) {
        const PetscReal t = A[k * n + c];
        A[k * n + c]      = A[piv * n + c];
        A[piv * n + c]    = t;
      }
      {
        const PetscReal t = b[k];
        b[k]              = b[piv];
        b[piv]            = t;
      }
    }
    for (PetscInt r = k + 1; r <= rmax; r++) {
      const PetscReal m = A[r * n + k] / A[k * n + k];

      if (m == 0) continue;
      for (PetscInt c = k + 1; c <= cmax; c++) A[r * n + c] -= m * A[k * n + c];
      b[r] -= m * b[k];
    }
  }
  for (PetscInt k = n - 1; k >= 0; k--) {
    const PetscInt cmax = PetscMin(n - 1, k + ku + kl);
    PetscReal s         = b[k];

    for (PetscInt c = k + 1; c <= cmax; c++) s -= A[k * n + c] * b[c];
    b[k] = s / A[k * n + k];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

typedef struct {
  const Tube1dParams *par;
  const Tube1dState *old;
  PetscReal t_new, dt;
  const PetscReal *a_given; /* fluid step: the area; monolithic: NULL */
  PetscInt nc;
  PetscReal *u, *p, *a; /* unpacked work arrays */
} AssembleCtx;

static PetscErrorCode Assemble(AssembleCtx *ctx, const PetscReal x[], PetscReal F[], PetscReal J[])
{
  const PetscInt N = ctx->par->cells, nc = ctx->nc, n = nc * N;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < N; i++) {
    ctx->u[i] = x[nc * i];
    ctx->p[i] = x[nc * i + 1];
    ctx->a[i] = nc == 3 ? x[nc * i + 2] : ctx->a_given[i];
  }
  PetscCall(FluidAssemble(ctx->par, ctx->old, ctx->t_new, ctx->dt, ctx->u, ctx->p, ctx->a, nc, F, J));
  if (nc == 3) { /* tube law rows: a_i - A(p_i) = 0 */
    const PetscReal twoc2 = 2 * Tube1dWaveSpeed2(ctx->par);

    for (PetscInt i = 0; i < N; i++) {
      const PetscReal q = (twoc2 - ctx->par->p0) / (twoc2 - ctx->p[i]), A = ctx->par->a0 * q * q;

      PetscCheck(ctx->p[i] < twoc2, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
                 "monolithic Newton: pressure %g at cell %" PetscInt_FMT " is not below 2 c^2 = %g", (double)ctx->p[i],
                 i, (double)twoc2);
      F[3 * i + 2] = ctx->a[i] - A;
      if (J) {
        J[(3 * i + 2) * n + 3 * i + 2] += 1;
        J[(3 * i + 2) * n + 3 * i + 1] -= 2 * A / (twoc2 - ctx->p[i]);
      }
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscReal Norm2(PetscInt n, const PetscReal x[])
{
  PetscReal s = 0;
  for (PetscInt i = 0; i < n; i++) s += x[i] * x[i];
  return PetscSqrtReal(s);
}

static PetscReal NormInf(PetscInt n, const PetscReal x[])
{
  PetscReal s = 0;
  for (PetscInt i = 0; i < n; i++) s = PetscMax(s, PetscAbsReal(x[i]));
  return s;
}

/* Newton on the packed unknowns x (in: initial guess, out: solution). */
static PetscErrorCode NewtonSolve(AssembleCtx *ctx, PetscReal x[], Tube1dNewtonInfo *info, const char what[])
{
  const PetscInt n = ctx->nc * ctx->par->cells, maxit = ctx->par->newton_max_it;
  PetscReal *F, *J, *work, dxnorm = PETSC_MAX_REAL, xnorm = NormInf(n, x), rnorm_prev = PETSC_MAX_REAL;
  PetscInt k;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc2(n, &F, n * n, &J));
  PetscCall(PetscMalloc1(3 * ctx->par->cells, &work));
  ctx->u = work;
  ctx->p = work + ctx->par->cells;
  ctx->a = work + 2 * ctx->par->cells;
  for (k = 0;; k++) {
    PetscReal rnorm;

    PetscCall(Assemble(ctx, x, F, NULL));
    rnorm = Norm2(n, F);
    if (info) info->residual_norm[k] = rnorm;
    PetscCheck(!PetscIsInfOrNanReal(rnorm), PETSC_COMM_SELF, PETSC_ERR_FP,
               "%s Newton: the residual is not a number at iteration %" PetscInt_FMT, what, k);
    if (rnorm == 0 || (k > 0 && dxnorm <= ctx->par->newton_stol * (1 + xnorm))) break;
    /* round-off: the residual stopped falling after a small update (with alpha = 0 the collocated
       pressure has a nearly free odd-even mode, so the updates stall near 1e-10, not at 1e-16) */
    if (k > 1 && rnorm > 0.5 * rnorm_prev && dxnorm <= PetscSqrtReal(ctx->par->newton_stol) * (1 + xnorm)) break;
    rnorm_prev = rnorm;
    PetscCheck(k < maxit, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
               "%s Newton: no convergence in %" PetscInt_FMT " iterations (residual %g, last update %g)", what, maxit,
               (double)rnorm, (double)dxnorm);
    PetscCall(PetscArrayzero(J, n * n));
    PetscCall(Assemble(ctx, x, F, J));
    for (PetscInt i = 0; i < n; i++) F[i] = -F[i];
    PetscCall(BandSolve(n, J, F));
    for (PetscInt i = 0; i < n; i++) x[i] += F[i];
    dxnorm = NormInf(n, F);
    xnorm  = NormInf(n, x);
  }
  if (info) info->iterations = k;
  PetscCall(PetscFree2(F, J));
  PetscCall(PetscFree(work));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dFluidStep(const Tube1dParams *par, const Tube1dState *old, PetscReal t_new, PetscReal dt,
                               const PetscReal a_new[], PetscReal u[], PetscReal p[], Tube1dNewtonInfo *info)
{
  const PetscInt N = par->cells;
  AssembleCtx ctx  = {.par = par, .old = old, .t_new = t_new, .dt = dt, .a_given = a_new, .nc = 2};
  PetscReal *x;

  PetscFunctionBeginUser;
  PetscCheck(dt > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "fluid step: dt = %g must be positive", (double)dt);
  for (PetscInt i = 0; i < N; i++)
    PetscCheck(a_new[i] > 0 && PetscIsNormalReal(a_new[i]), PETSC_COMM_SELF, PETSC_ERR_FP,
               "fluid step: area %g at cell %" PetscInt_FMT " is not a positive number", (double)a_new[i], i);
  PetscCall(PetscMalloc1(2 * N, &x));
  for (PetscInt i = 0; i < N; i++) {
    x[2 * i]     = old->u[i];
    x[2 * i + 1] = old->p[i];
  }
  PetscCall(NewtonSolve(&ctx, x, info, "fluid"));
  for (PetscInt i = 0; i < N; i++) {
    u[i] = x[2 * i];
    p[i] = x[2 * i + 1];
  }
  PetscCall(PetscFree(x));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dMonolithicStep(const Tube1dParams *par, const Tube1dState *old, PetscReal t_new, PetscReal dt,
                                    Tube1dState *s, Tube1dNewtonInfo *info)
{
  const PetscInt N = par->cells;
  AssembleCtx ctx  = {.par = par, .old = old, .t_new = t_new, .dt = dt, .a_given = NULL, .nc = 3};
  PetscReal *x;

  PetscFunctionBeginUser;
  PetscCheck(dt > 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "monolithic step: dt = %g must be positive",
             (double)dt);
  PetscCall(PetscMalloc1(3 * N, &x));
  for (PetscInt i = 0; i < N; i++) {
    x[3 * i]     = old->u[i];
    x[3 * i + 1] = old->p[i];
    x[3 * i + 2] = old->a[i];
  }
  PetscCall(NewtonSolve(&ctx, x, info, "monolithic"));
  for (PetscInt i = 0; i < N; i++) {
    s->u[i] = x[3 * i];
    s->p[i] = x[3 * i + 1];
    s->a[i] = x[3 * i + 2];
  }
  PetscCall(PetscFree(x));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dMonolithicResidual(const Tube1dParams *par, const Tube1dState *old, PetscReal t_new, PetscReal dt,
                                        const PetscReal x[], PetscReal F[], PetscReal J[])
{
  AssembleCtx ctx = {.par = par, .old = old, .t_new = t_new, .dt = dt, .a_given = NULL, .nc = 3};
  PetscReal *work;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(3 * par->cells, &work));
  ctx.u = work;
  ctx.p = work + par->cells;
  ctx.a = work + 2 * par->cells;
  PetscCall(Assemble(&ctx, x, F, J));
  PetscCall(PetscFree(work));
  PetscFunctionReturn(PETSC_SUCCESS);
}
