static const char help[] = "Unit test of the 1D elastic tube numerics (serial, no coupler):\n"
                           "  1. the monolithic Jacobian against finite differences;\n"
                           "  2. the fluid Newton converges quadratically;\n"
                           "  3. the monolithic run satisfies the tube law and the fluid equations at every step;\n"
                           "  4. in-process partitioned iterations (constant under-relaxation, Aitken, IQN-ILS)\n"
                           "     converge to the monolithic answer (1e-8 relative at coupling tolerance 1e-10).\n"
                           "Options: -steps N (default 100), -omega w (default 0.01), -verbose\n";

#include "tube1d.h"

typedef enum { ACCEL_CONSTANT, ACCEL_AITKEN, ACCEL_IQNILS } Accel;
static const char *const AccelNames[] = {"constant", "aitken", "iqnils"};

#define MAX_COLS 100

/* The coupling state of the in-process partitioned scheme (fluid first, then the tube law; the
   residual is on the area, as in the preCICE tutorial). */
typedef struct {
  Accel type;
  PetscReal omega, tol;
  PetscInt maxit, reuse_steps;
  /* IQN-ILS columns: differences of residuals (V) and of solid outputs (W), newest first */
  PetscInt ncols, col_step[MAX_COLS];
  PetscReal *V[MAX_COLS], *W[MAX_COLS];
} Coupling;

static PetscReal Dot(PetscInt n, const PetscReal x[], const PetscReal y[])
{
  PetscReal s = 0;
  for (PetscInt i = 0; i < n; i++) s += x[i] * y[i];
  return s;
}

static PetscReal RelMaxDiff(PetscInt n, const PetscReal x[], const PetscReal y[])
{
  PetscReal d = 0, s = 0;
  for (PetscInt i = 0; i < n; i++) {
    d = PetscMax(d, PetscAbsReal(x[i] - y[i]));
    s = PetscMax(s, PetscAbsReal(y[i]));
  }
  return d / (s > 0 ? s : 1);
}

/* 1. The analytic Jacobian of the monolithic residual (which contains the fluid Jacobian with and
   without the area columns) against central differences, at a state away from uniform flow. */
static PetscErrorCode TestJacobian(const Tube1dParams *par)
{
  const PetscInt N = par->cells, n = 3 * N;
  Tube1dState old;
  PetscReal *x, *F1, *F2, *J, err = 0, jmax = 0;

  PetscFunctionBeginUser;
  PetscCall(Tube1dStateCreate(par, &old));
  for (PetscInt i = 0; i < N; i++) {
    old.u[i] = par->u0 * (1 + 0.1 * PetscSinReal(0.3 * i));
    old.p[i] = 300 * PetscCosReal(0.2 * i);
  }
  PetscCall(Tube1dAreaFromPressure(par, N, old.p, old.a, NULL));
  PetscCall(PetscMalloc4(n, &x, n, &F1, n, &F2, n * n, &J));
  for (PetscInt i = 0; i < N; i++) {
    x[3 * i]     = old.u[i] * (1 + 0.05 * PetscCosReal(0.7 * i));
    x[3 * i + 1] = old.p[i] + 100 * PetscSinReal(0.5 * i);
    x[3 * i + 2] = old.a[i] * (1 + 0.02 * PetscSinReal(0.9 * i));
  }
  /* make the flux at one face negative, so that the upwind switch is exercised too */
  x[3 * 50] = -0.5;
  PetscCall(PetscArrayzero(J, n * n));
  PetscCall(Tube1dMonolithicResidual(par, &old, 0.01, 0.01, x, F1, J));
  for (PetscInt j = 0; j < n; j++) {
    const PetscReal xj = x[j], h = 1e-6 * (1 + PetscAbsReal(xj));

    x[j] = xj + h;
    PetscCall(Tube1dMonolithicResidual(par, &old, 0.01, 0.01, x, F1, NULL));
    x[j] = xj - h;
    PetscCall(Tube1dMonolithicResidual(par, &old, 0.01, 0.01, x, F2, NULL));
    x[j] = xj;
    for (PetscInt i = 0; i < n; i++) {
      const PetscReal fd = (F1[i] - F2[i]) / (2 * h);
      err                = PetscMax(err, PetscAbsReal(fd - J[i * n + j]));
      jmax               = PetscMax(jmax, PetscAbsReal(J[i * n + j]));
    }
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF,
                        "[1] Jacobian vs central differences: max |J - J_fd| = %.3e (max |J| = %.3e)\n", (double)err,
                        (double)jmax));
  PetscCheck(err <= 1e-6 * jmax, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "the analytic Jacobian differs from finite differences by %g", (double)err);
  PetscCall(PetscFree4(x, F1, F2, J));
  PetscCall(Tube1dStateDestroy(&old));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* 2. One fluid step with a wavy area: the residual history shows quadratic convergence. With alpha = 0
   the continuity rows and the velocity conditions fix u linearly (the area is given), so Newton is
   exact after two updates and shows no rate; Degroote's alpha = a0/(u0 + dz/dt) couples u and p. */
static PetscErrorCode TestFluidNewton(const Tube1dParams *par_case, PetscBool verbose)
{
  const PetscInt N = par_case->cells;
  Tube1dParams par = *par_case;
  Tube1dState old;
  PetscReal *a, *u, *p;
  Tube1dNewtonInfo info;
  PetscBool quadratic = PETSC_FALSE;

  PetscFunctionBeginUser;
  par.stabilization = par.a0 / (par.u0 + Tube1dCellWidth(&par) / 0.01);
  PetscCall(Tube1dStateCreate(&par, &old));
  PetscCall(PetscMalloc3(N, &a, N, &u, N, &p));
  for (PetscInt i = 0; i < N; i++)
    a[i] = par.a0 * (1 + 0.3 * PetscSinReal(6 * PETSC_PI * Tube1dCellCentre(&par, i) / par.length));
  PetscCall(Tube1dFluidStep(&par, &old, 0.01, 0.01, a, u, p, &info));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "[2] fluid Newton (alpha = %g): %" PetscInt_FMT " iterations, ||F||/||F_0||:",
                        (double)par.stabilization, info.iterations));
  for (PetscInt k = 0; k <= info.iterations; k++)
    PetscCall(PetscPrintf(PETSC_COMM_SELF, " %.2e", (double)(info.residual_norm[k] / info.residual_norm[0])));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "\n"));
  /* quadratic: somewhere e_{k+1} <= e_k^2 while e_k is small but e_{k+1} still above round-off */
  for (PetscInt k = 0; k < info.iterations; k++) {
    const PetscReal e0 = info.residual_norm[k] / info.residual_norm[0],
                    e1 = info.residual_norm[k + 1] / info.residual_norm[0];

    if (verbose)
      PetscCall(PetscPrintf(PETSC_COMM_SELF,
                            "    k = %" PetscInt_FMT ": e_k = %.3e, e_k+1 = %.3e, e_k+1/e_k^2 = %.3e\n", k, (double)e0,
                            (double)e1, (double)(e1 / (e0 * e0))));
    if (e0 < 1e-2 && e1 > 1e-13 && e1 <= e0 * e0) quadratic = PETSC_TRUE;
  }
  PetscCheck(quadratic, PETSC_COMM_SELF, PETSC_ERR_PLIB, "the fluid Newton does not converge quadratically");
  PetscCheck(info.iterations <= 8, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "the fluid Newton needed %" PetscInt_FMT " iterations", info.iterations);
  PetscCheck(info.residual_norm[info.iterations] <= 1e-12 * info.residual_norm[0], PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "the fluid Newton stopped at residual %g", (double)info.residual_norm[info.iterations]);
  /* the case's own alpha: converged to round-off too */
  PetscCall(Tube1dFluidStep(par_case, &old, 0.01, 0.01, a, u, p, &info));
  PetscCall(PetscPrintf(PETSC_COMM_SELF,
                        "    fluid Newton (alpha = %g): %" PetscInt_FMT " iterations, final ||F||/||F_0|| = %.2e\n",
                        (double)par_case->stabilization, info.iterations,
                        (double)(info.residual_norm[info.iterations] / info.residual_norm[0])));
  PetscCheck(info.iterations <= 8 && info.residual_norm[info.iterations] <= 1e-12 * info.residual_norm[0],
             PETSC_COMM_SELF, PETSC_ERR_PLIB, "the fluid Newton needed %" PetscInt_FMT " iterations, residual %g",
             info.iterations, (double)info.residual_norm[info.iterations]);
  PetscCall(PetscFree3(a, u, p));
  PetscCall(Tube1dStateDestroy(&old));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* 3. The monolithic run: all states kept (hist[0] initial, hist[n] at t_n). */
static PetscErrorCode RunMonolithic(const Tube1dParams *par, PetscReal dt, PetscInt steps, Tube1dState hist[])
{
  const PetscInt N = par->cells;
  PetscReal *u, *p, *a, law = 0, fluid = 0, pmax = 0, amax = 0, newton = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc3(N, &u, N, &p, N, &a));
  PetscCall(Tube1dStateCreate(par, &hist[0]));
  for (PetscInt n = 0; n < steps; n++) {
    Tube1dNewtonInfo info;

    PetscCall(Tube1dStateCreate(par, &hist[n + 1]));
    PetscCall(Tube1dMonolithicStep(par, &hist[n], (n + 1) * dt, dt, &hist[n + 1], &info));
    newton += info.iterations;
    /* the tube law holds ... */
    PetscCall(Tube1dAreaFromPressure(par, N, hist[n + 1].p, a, NULL));
    law = PetscMax(law, RelMaxDiff(N, hist[n + 1].a, a));
    /* ... and the fluid step with the monolithic area gives the monolithic u and p */
    PetscCall(Tube1dFluidStep(par, &hist[n], (n + 1) * dt, dt, hist[n + 1].a, u, p, NULL));
    fluid = PetscMax(fluid, PetscMax(RelMaxDiff(N, p, hist[n + 1].p), RelMaxDiff(N, u, hist[n + 1].u)));
    for (PetscInt i = 0; i < N; i++) {
      pmax = PetscMax(pmax, PetscAbsReal(hist[n + 1].p[i]));
      amax = PetscMax(amax, PetscAbsReal(hist[n + 1].a[i] - par->a0));
    }
  }
  PetscCall(PetscPrintf(PETSC_COMM_SELF,
                        "[3] monolithic, %" PetscInt_FMT
                        " steps: %.2f Newton iterations per step, max |p| = %.4g, max |a - a0| = %.4g\n",
                        steps, (double)(newton / steps), (double)pmax, (double)amax));
  PetscCall(
      PetscPrintf(PETSC_COMM_SELF,
                  "    tube law: max rel |a - A(p)| = %.2e; fluid step on the monolithic area: max rel diff %.2e\n",
                  (double)law, (double)fluid));
  PetscCheck(law <= 1e-13, PETSC_COMM_SELF, PETSC_ERR_PLIB, "the monolithic solution misses the tube law by %g",
             (double)law);
  PetscCheck(fluid <= 1e-11, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "the monolithic solution misses the fluid equations by %g", (double)fluid);
  PetscCheck(pmax > 1 && amax > 1e-4, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "the tube hardly moves (max |p| %g, max |a - a0| %g): not a test", (double)pmax, (double)amax);
  PetscCall(PetscFree3(u, p, a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Least squares min ||V c + r|| over the columns by modified Gram-Schmidt, dropping columns whose new
   direction is below 1e-3 of their length (a QR filter). Returns x_new = xt + W c. */
static PetscErrorCode IQNILSUpdate(Coupling *cp, PetscInt n, const PetscReal r[], const PetscReal xt[],
                                   PetscReal x_new[])
{
  PetscReal *Q[MAX_COLS], R[MAX_COLS][MAX_COLS], rhs[MAX_COLS], c[MAX_COLS];
  PetscInt keep[MAX_COLS], m = 0;

  PetscFunctionBeginUser;
  for (PetscInt j = 0; j < cp->ncols; j++) {
    const PetscReal norm0 = PetscSqrtReal(Dot(n, cp->V[j], cp->V[j]));
    PetscReal norm;

    PetscCall(PetscMalloc1(n, &Q[m]));
    PetscCall(PetscArraycpy(Q[m], cp->V[j], n));
    for (PetscInt l = 0; l < m; l++) {
      const PetscReal d = Dot(n, Q[l], Q[m]);
      R[l][m]           = d;
      for (PetscInt i = 0; i < n; i++) Q[m][i] -= d * Q[l][i];
    }
    norm = PetscSqrtReal(Dot(n, Q[m], Q[m]));
    if (norm < 1e-3 * norm0 || norm == 0) {
      PetscCall(PetscFree(Q[m]));
      continue;
    }
    R[m][m] = norm;
    for (PetscInt i = 0; i < n; i++) Q[m][i] /= norm;
    keep[m++] = j;
  }
  for (PetscInt l = 0; l < m; l++) rhs[l] = -Dot(n, Q[l], r);
  for (PetscInt l = m - 1; l >= 0; l--) {
    PetscReal s = rhs[l];
    for (PetscInt k = l + 1; k < m; k++) s -= R[l][k] * c[k];
    c[l] = s / R[l][l];
  }
  for (PetscInt i = 0; i < n; i++) x_new[i] = xt[i];
  for (PetscInt l = 0; l < m; l++)
    for (PetscInt i = 0; i < n; i++) x_new[i] += c[l] * cp->W[keep[l]][i];
  for (PetscInt l = 0; l < m; l++) PetscCall(PetscFree(Q[l]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode AddColumn(Coupling *cp, PetscInt n, PetscInt step, const PetscReal dr[], const PetscReal dxt[])
{
  PetscFunctionBeginUser;
  /* drop columns from steps too old, and the oldest column if full */
  while (cp->ncols > 0 && (cp->col_step[cp->ncols - 1] < step - cp->reuse_steps || cp->ncols >= 50)) {
    cp->ncols--;
    PetscCall(PetscFree2(cp->V[cp->ncols], cp->W[cp->ncols]));
  }
  for (PetscInt j = cp->ncols; j > 0; j--) {
    cp->V[j]        = cp->V[j - 1];
    cp->W[j]        = cp->W[j - 1];
    cp->col_step[j] = cp->col_step[j - 1];
  }
  PetscCall(PetscMalloc2(n, &cp->V[0], n, &cp->W[0]));
  PetscCall(PetscArraycpy(cp->V[0], dr, n));
  PetscCall(PetscArraycpy(cp->W[0], dxt, n));
  cp->col_step[0] = step;
  cp->ncols++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* 4. Partitioned serial Gauss-Seidel in one process: fluid(a_k) -> p_k, tube law(p_k) -> at_k, residual
   r_k = at_k - a_k, accelerated. Converged when ||r_k|| <= tol ||at_k|| and the pressure changed by at
   most tol ||p_k|| since the previous iteration (preCICE's relative measures). Compares every step with
   the monolithic states hist[]. */
static PetscErrorCode RunPartitioned(const Tube1dParams *par, PetscReal dt, PetscInt steps, const Tube1dState hist[],
                                     Coupling *cp, PetscReal *iters_mean, PetscReal *maxdiff)
{
  const PetscInt N = par->cells;
  Tube1dState old, cur;
  PetscReal *x, *xt, *r, *r_prev, *xt_prev, *p_prev, *dr, *dxt, total = 0, diff = 0, aitken = cp->omega;

  PetscFunctionBeginUser;
  PetscCall(Tube1dStateCreate(par, &old));
  PetscCall(Tube1dStateCreate(par, &cur));
  PetscCall(PetscMalloc4(N, &x, N, &xt, N, &r, N, &r_prev));
  PetscCall(PetscMalloc4(N, &xt_prev, N, &p_prev, N, &dr, N, &dxt));
  PetscCall(PetscArrayzero(p_prev, N));
  cp->ncols = 0;
  for (PetscInt n = 0; n < steps; n++) {
    PetscInt k;

    PetscCall(PetscArraycpy(x, old.a, N)); /* predictor: constant */
    for (k = 0;; k++) {
      PetscReal rnorm, pchange = 0;

      PetscCheck(k < cp->maxit, PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
                 "%s: no coupling convergence in step %" PetscInt_FMT " within %" PetscInt_FMT " iterations",
                 AccelNames[cp->type], n, cp->maxit);
      PetscCall(Tube1dFluidStep(par, &old, (n + 1) * dt, dt, x, cur.u, cur.p, NULL));
      PetscCall(Tube1dAreaFromPressure(par, N, cur.p, xt, NULL));
      for (PetscInt i = 0; i < N; i++) {
        r[i] = xt[i] - x[i];
        pchange += (cur.p[i] - p_prev[i]) * (cur.p[i] - p_prev[i]);
      }
      rnorm = PetscSqrtReal(Dot(N, r, r));
      if (k > 0 && rnorm <= cp->tol * PetscSqrtReal(Dot(N, xt, xt)) &&
          PetscSqrtReal(pchange) <= cp->tol * PetscSqrtReal(Dot(N, cur.p, cur.p)))
        break;
      PetscCall(PetscArraycpy(p_prev, cur.p, N));
      if (k > 0) {
        for (PetscInt i = 0; i < N; i++) {
          dr[i]  = r[i] - r_prev[i];
          dxt[i] = xt[i] - xt_prev[i];
        }
      }
      switch (cp->type) {
      case ACCEL_CONSTANT:
        for (PetscInt i = 0; i < N; i++) x[i] += cp->omega * r[i];
        break;
      case ACCEL_AITKEN:
        if (k == 0)
          aitken = PetscSign(aitken) * PetscMin(PetscAbsReal(aitken), cp->omega);
        else
          aitken = -aitken * Dot(N, r_prev, dr) / Dot(N, dr, dr);
        for (PetscInt i = 0; i < N; i++) x[i] += aitken * r[i];
        break;
      case ACCEL_IQNILS:
        if (k > 0) PetscCall(AddColumn(cp, N, n, dr, dxt));
        if (cp->ncols == 0) {
          for (PetscInt i = 0; i < N; i++) x[i] += cp->omega * r[i];
        } else
          PetscCall(IQNILSUpdate(cp, N, r, xt, x));
        break;
      }
      PetscCall(PetscArraycpy(r_prev, r, N));
      PetscCall(PetscArraycpy(xt_prev, xt, N));
    }
    total += k;
    PetscCall(PetscArraycpy(cur.a, x, N));
    diff = PetscMax(diff, PetscMax(RelMaxDiff(N, cur.p, hist[n + 1].p), RelMaxDiff(N, cur.a, hist[n + 1].a)));
    PetscCall(Tube1dStateCopy(&cur, &old));
  }
  *iters_mean = total / steps;
  *maxdiff    = diff;
  while (cp->ncols > 0) {
    cp->ncols--;
    PetscCall(PetscFree2(cp->V[cp->ncols], cp->W[cp->ncols]));
  }
  PetscCall(PetscFree4(x, xt, r, r_prev));
  PetscCall(PetscFree4(xt_prev, p_prev, dr, dxt));
  PetscCall(Tube1dStateDestroy(&old));
  PetscCall(Tube1dStateDestroy(&cur));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode TestPartitioned(const Tube1dParams *par, PetscReal dt, PetscInt steps, const Tube1dState hist[],
                                      PetscReal omega)
{
  Coupling cp = {.omega = omega, .maxit = 20000, .reuse_steps = 8};
  PetscReal mean, diff, mean_aitken, mean_iqn;
  PetscInt gs_steps = PetscMin(steps, 5);

  PetscFunctionBeginUser;
  /* constant under-relaxation: slow, so only the first steps */
  cp.type = ACCEL_CONSTANT;
  cp.tol  = 1e-10;
  PetscCall(RunPartitioned(par, dt, gs_steps, hist, &cp, &mean, &diff));
  PetscCall(PetscPrintf(PETSC_COMM_SELF,
                        "[4] constant relaxation %g, tol 1e-10, %" PetscInt_FMT
                        " steps: %.1f iterations per step, max rel diff to monolithic %.2e\n",
                        (double)omega, gs_steps, (double)mean, (double)diff));
  PetscCheck(diff <= 1e-8, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "partitioned (constant relaxation) differs from monolithic by %g", (double)diff);

  for (PetscInt t = 0; t < 2; t++) {
    const PetscReal tol = t ? 1e-5 : 1e-10, bound = t ? 1e-4 : 1e-8, bound_aitken = t ? 1e-3 : 1e-8;

    cp.type = ACCEL_AITKEN;
    cp.tol  = tol;
    PetscCall(RunPartitioned(par, dt, steps, hist, &cp, &mean_aitken, &diff));
    PetscCall(PetscPrintf(PETSC_COMM_SELF,
                          "    Aitken (initial %g), tol %.0e, %" PetscInt_FMT
                          " steps: %.2f iterations per step, max rel diff to monolithic %.2e\n",
                          (double)omega, (double)tol, steps, (double)mean_aitken, (double)diff));
    PetscCheck(diff <= bound_aitken, PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "partitioned (Aitken, tol %g) differs from monolithic by %g", (double)tol, (double)diff);
    cp.type = ACCEL_IQNILS;
    PetscCall(RunPartitioned(par, dt, steps, hist, &cp, &mean_iqn, &diff));
    PetscCall(PetscPrintf(PETSC_COMM_SELF,
                          "    IQN-ILS (initial %g, 8 steps reused), tol %.0e, %" PetscInt_FMT
                          " steps: %.2f iterations per step, max rel diff to monolithic %.2e\n",
                          (double)omega, (double)tol, steps, (double)mean_iqn, (double)diff));
    PetscCheck(diff <= bound, PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "partitioned (IQN-ILS, tol %g) differs from monolithic by %g", (double)tol, (double)diff);
    PetscCheck(mean_iqn < mean_aitken, PETSC_COMM_SELF, PETSC_ERR_PLIB, "IQN-ILS (%g) is not faster than Aitken (%g)",
               (double)mean_iqn, (double)mean_aitken);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode RunTests(void)
{
  Tube1dParams par;
  PetscReal dt = 0.01, omega = 0.01;
  PetscInt steps    = 100;
  PetscBool verbose = PETSC_FALSE;
  Tube1dState *hist;

  PetscFunctionBeginUser;
  PetscCall(Tube1dParamsSetDefaults(&par));
  PetscCall(Tube1dParamsSetFromOptions(PETSC_COMM_SELF, &par));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-omega", &omega, NULL));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-verbose", &verbose, NULL));
  PetscCheck(steps >= 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "-steps %" PetscInt_FMT " must be positive", steps);
  PetscCall(Tube1dParamsView(&par, PETSC_STDOUT));
  PetscCall(TestJacobian(&par));
  PetscCall(TestFluidNewton(&par, verbose));
  PetscCall(PetscMalloc1(steps + 1, &hist));
  PetscCall(RunMonolithic(&par, dt, steps, hist));
  PetscCall(TestPartitioned(&par, dt, steps, hist, omega));
  for (PetscInt n = 0; n <= steps; n++) PetscCall(Tube1dStateDestroy(&hist[n]));
  PetscCall(PetscFree(hist));
  PetscCall(PetscPrintf(PETSC_COMM_SELF, "tube1d-unit: all checks passed\n"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscCall(PetscInitialize(&argc, &argv, NULL, help));
  PetscCall(RunTests());
  PetscCall(PetscFinalize());
  return 0;
}
