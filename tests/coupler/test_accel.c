/* The coupler's quasi-Newton accelerations without the components: a unit test of
 * coupler/cplaccel.c and cplaccel_iqn.c, which it compiles in (so that it can read IQN-IMVJ's
 * Jacobian).
 *
 * 1. IQN-IMVJ's update. Its Jacobian is a truncated SVD updated by Brand's method; the reference
 *    is the formula itself on dense n x n matrices, J <- J + (W - J V) (V^T V)^-1 V^T, applied to
 *    eight random steps of 1 to 5 columns (n = 30, no truncation). Bound 1e-12 relative: both are
 *    backward stable and the matrices are of norm 1 with (V^T V) far from singular (random columns),
 *    so round-off gives 1e-15 (measured 4.3e-15). A lost column, a transposed factor or a wrong
 *    orthogonalisation gives order 1. With -cpl_accel_max_rank 4 the rank stays at 4.
 *
 * 2. A linear interface map, x~ = H(x) = A x + b_s, whose fixed point x* = (I - A)^-1 b_s is known.
 *    A = -Q diag(lambda) Q^T (+ a small skew part), lambda from 0.02 to 4 on a log scale over n = 40:
 *    the strong added-mass regime, where plain Gauss-Seidel (x_{k+1} = x~_k) diverges since
 *    lambda_max > 1. b_s turns and grows with the step s, so every step has its own fixed point. The
 *    loop is the scheme's (cplscheme.c): x~_k = H(x_k); converged when |x~_k - x_k| <= 1e-10 |x~_k|;
 *    else CplAccelApply; at convergence CplAccelEndStep; the next step starts from the converged x~.
 *    For iqnils (reuse 8), iqnils with reuse 0 and iqnimvj it asserts
 *    - that every step converges and ends within 1e-8 of x*, relative (the stopping test's 1e-10
 *      times the condition number of I - A, at most 1.02 / 0.02 = 51, with two orders to spare);
 *    - that a run continued from a state file written after step 20 repeats the uninterrupted run's
 *      steps 20..59 bit for bit (the state file carries the whole model); with its unknowns numbered
 *      in another order (the vperm of CplAccelReadState) it repeats step 20 to the evaluation and to
 *      1e-12 and converges to x* at every step (its sums run in another order, so a singular value at
 *      the truncation or a column at the filter can fall the other way later on);
 *    and
 *    - that the first step, which has nothing from earlier steps, is the same for all three (J = 0
 *      makes IQN-IMVJ IQN-ILS without reuse);
 *    - that IQN-IMVJ carries what the earlier steps taught: over steps 20..59 it needs under 0.4 times
 *      the evaluations of IQN-ILS without reuse (measured: 4.47 against 21.00 per step). Were the
 *      update or its use at a step's first iteration lost, it would need as many.
 *    IQN-ILS with its 8 steps' 50 columns spans all 40 directions here and is Newton's method after
 *    step 3 (2 evaluations per step); IQN-IMVJ's Jacobian is not exact (the update keeps J on the
 *    complement of each step's columns, not on what earlier steps saw there), which is why it is not
 *    the default (coupler/cplaccel_iqn.c has the coupled cases' figures).
 * Usage: test-coupler-accel [-tmpdir DIR] */
#include "cplaccel.c"
#include "cplaccel_iqn.c"

#define N     40
#define STEPS 60
#define CUT   20

static int fails;

static void Report(PetscBool ok, const char *what, double value, double bound)
{
  if (!ok) fails++;
  PetscCallAbort(PETSC_COMM_SELF, PetscPrintf(PETSC_COMM_WORLD, "%s %-80s %.3g (bound %.3g)\n", ok ? "ok  " : "FAIL", what, value, bound));
}

/* uniform in [-0.5, 0.5), reproducible */
static PetscReal Rand(PetscRandom rnd)
{
  PetscReal v;
  PetscCallAbort(PETSC_COMM_SELF, PetscRandomGetValueReal(rnd, &v));
  return v - 0.5;
}

/* ---- 1. the SVD update against the dense formula ------------------------------------------ */
#define NS 30
static PetscErrorCode UpdateTest(PetscRandom rnd)
{
  CplAccel a;
  CplIQN *q;
  PetscReal J[NS * NS] = {0}, Jn[NS * NS], D[NS * 5], G[25], P[5 * NS], worst = 0;
  PetscBLASInt piv[5], info;

  PetscFunctionBeginUser;
  for (int pass = 0; pass < 2; pass++) {
    PetscInt maxrank = 0;
    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_truncation", "0"));
    if (pass) PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_max_rank", "4"));
    PetscCall(PetscNew(&a));
    a->n          = NS;
    a->relaxation = 0.1;
    PetscCall(CplAccelCreate_IQNIMVJ(a));
    q = (CplIQN *)a->data;
    PetscCall(PetscArrayzero(J, NS * NS));
    for (int s = 0; s < 8; s++) {
      PetscInt k = 1 + (s * 3) % 5;
      PetscBLASInt bk = (PetscBLASInt)k;
      q->ncols = k;
      for (int i = 0; i < NS * k; i++) q->V[i] = Rand(rnd), q->W[i] = Rand(rnd);
      /* dense: D = W - J V; P = (V^T V)^-1 V^T; Jn = J + D P */
      for (int c = 0; c < k; c++)
        for (int i = 0; i < NS; i++) {
          PetscReal v = q->W[c * NS + i];
          for (int j = 0; j < NS; j++) v -= J[j * NS + i] * q->V[c * NS + j];
          D[c * NS + i] = v;
        }
      for (int c = 0; c < k; c++)
        for (int d = 0; d < k; d++) {
          PetscReal v = 0;
          for (int i = 0; i < NS; i++) v += q->V[c * NS + i] * q->V[d * NS + i];
          G[d * k + c] = v;
        }
      for (int c = 0; c < k; c++)
        for (int j = 0; j < NS; j++) P[j * k + c] = q->V[c * NS + j];
      {
        PetscBLASInt ns = NS;
        PetscCallBLAS("LAPACKgesv", LAPACKgesv_(&bk, &ns, G, &bk, piv, P, &bk, &info));
      }
      for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++) {
          PetscReal v = J[j * NS + i];
          for (int c = 0; c < k; c++) v += D[c * NS + i] * P[j * k + c];
          Jn[j * NS + i] = v;
        }
      PetscCall(CplIQNFactor(a, q));
      PetscCall(CplIQNJacobianUpdate(a, q));
      maxrank = PetscMax(maxrank, q->rank);
      if (!pass) {
        PetscReal e = 0, nrm = 0;
        for (int i = 0; i < NS; i++)
          for (int j = 0; j < NS; j++) {
            PetscReal v = 0;
            for (PetscInt l = 0; l < q->rank; l++) v += q->U[l * NS + i] * q->S[l] * q->Phi[l * NS + j];
            e += PetscSqr(v - Jn[j * NS + i]);
            nrm += PetscSqr(Jn[j * NS + i]);
          }
        worst = PetscMax(worst, PetscSqrtReal(e / nrm));
      }
      PetscCall(PetscArraycpy(J, Jn, NS * NS));
    }
    if (!pass) Report(worst < 1e-12, "iqnimvj: the SVD-updated J is the dense J + (W - J V) V^+ over 8 steps, relative", worst, 1e-12);
    else Report(maxrank == 4, "iqnimvj: with max_rank 4 the rank stays at 4", maxrank, 4);
    PetscCall(CplAccelDestroy(&a));
  }
  PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_truncation"));
  PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_max_rank"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ---- 2. the linear map ------------------------------------------------------------------------ */
typedef struct {
  PetscReal A[N * N]; /* column-major */
} Map;

static void MapInit(Map *m, PetscRandom rnd)
{
  PetscReal Q[N * N];

  for (int i = 0; i < N * N; i++) Q[i] = Rand(rnd);
  for (int j = 0; j < N; j++) { /* orthonormal columns by Gram-Schmidt */
    PetscReal *qj = Q + j * N, nrm = 0;
    for (int l = 0; l < j; l++) {
      PetscReal d = 0;
      for (int i = 0; i < N; i++) d += Q[l * N + i] * qj[i];
      for (int i = 0; i < N; i++) qj[i] -= d * Q[l * N + i];
    }
    for (int i = 0; i < N; i++) nrm += qj[i] * qj[i];
    for (int i = 0; i < N; i++) qj[i] /= PetscSqrtReal(nrm);
  }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      PetscReal s = 0;
      for (int l = 0; l < N; l++) s -= Q[l * N + i] * 0.02 * PetscPowReal(200.0, l / (N - 1.0)) * Q[l * N + j];
      m->A[j * N + i] = s + 0.01 * (i < j ? 1 : (i > j ? -1 : 0));
    }
}

/* b_s, its entry i at entry perm[i] (the continued run numbers the unknowns in another order) */
static void Load(PetscInt s, const PetscInt perm[], PetscReal b[])
{
  for (int i = 0; i < N; i++) {
    PetscInt p = perm[i];
    b[i] = (1 + 0.05 * s) * PetscCosReal(0.3 * s + 0.7 * p) + 0.2 * PetscSinReal(1.3 * p);
  }
}

/* x = (I - A)^-1 b by LAPACK's LU */
static PetscErrorCode Exact(const Map *m, const PetscReal b[], PetscReal x[])
{
  PetscReal M[N * N];
  PetscBLASInt n = N, one = 1, piv[N], info;

  PetscFunctionBeginUser;
  for (int i = 0; i < N * N; i++) M[i] = -m->A[i];
  for (int i = 0; i < N; i++) M[i * N + i] += 1, x[i] = b[i];
  PetscCallBLAS("LAPACKgesv", LAPACKgesv_(&n, &one, M, &n, piv, x, &n, &info));
  PetscFunctionReturn(PETSC_SUCCESS);
}

typedef struct {
  PetscInt its[STEPS]; /* evaluations of H per step */
  PetscReal err[STEPS], x[STEPS][N];
  PetscBool ok;
} Run;

/* Steps from..to-1 starting at x (left at the last step's x~); the state file `save` after step CUT - 1 */
static PetscErrorCode Steps(const Map *m, const PetscInt perm[], CplAccel acc, PetscInt from, PetscInt to, PetscReal x[], Run *run, const char save[])
{
  PetscReal xt[N], b[N], xs[N];

  PetscFunctionBeginUser;
  for (PetscInt s = from; s < to; s++) {
    PetscInt k;
    PetscReal d = 0, v = 0;
    Load(s, perm, b);
    for (k = 0; k < 500; k++) {
      d = v = 0;
      for (int i = 0; i < N; i++) {
        xt[i] = b[i];
        for (int j = 0; j < N; j++) xt[i] += m->A[j * N + i] * x[j];
        d += PetscSqr(xt[i] - x[i]);
        v += PetscSqr(xt[i]);
      }
      if (d <= 1e-20 * v) break;
      PetscCall(CplAccelApply(acc, k, x, xt));
    }
    if (k == 500) run->ok = PETSC_FALSE;
    PetscCall(CplAccelEndStep(acc, k, x, xt));
    PetscCall(Exact(m, b, xs));
    d = v = 0;
    for (int i = 0; i < N; i++) d += PetscSqr(xt[i] - xs[i]), v += PetscSqr(xs[i]);
    run->err[s] = PetscSqrtReal(d / v);
    run->its[s] = k + 1;
    PetscCall(PetscArraycpy(run->x[s], xt, N));
    PetscCall(PetscArraycpy(x, xt, N));
    if (save && s + 1 == CUT) {
      FsiState st;
      PetscCall(FsiStateCreate(PETSC_COMM_SELF, save, 0, s + 1, &st));
      PetscCall(CplAccelWriteState(acc, st));
      PetscCall(FsiStateCommit(&st));
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  const char *name[] = {"iqnils", "iqnils reuse 0", "iqnimvj"}, *type[] = {"iqnils", "iqnils", "iqnimvj"};
  char tmpdir[PETSC_MAX_PATH_LEN] = ".", path[PETSC_MAX_PATH_LEN], what[256];
  static Map m;
  static Run run[3], cont;
  static Map mp;
  PetscInt id[N], vperm[N], late[3] = {0, 0, 0};
  PetscRandom rnd;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-tmpdir", tmpdir, sizeof tmpdir, NULL));
  PetscCall(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
  PetscCall(PetscRandomSetSeed(rnd, 12345));
  PetscCall(PetscRandomSeed(rnd));
  PetscCall(UpdateTest(rnd));
  MapInit(&m, rnd);
  PetscCall(PetscRandomDestroy(&rnd));
  /* the continued run's unknowns in another order: its entry i is the first run's vperm[i] */
  for (int i = 0; i < N; i++) id[i] = i, vperm[i] = (7 * i + 3) % N;
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) mp.A[j * N + i] = m.A[vperm[j] * N + vperm[i]];
  for (int t = 0; t < 3; t++) {
    CplAccel acc;
    PetscReal x[N] = {0}, xc[N], x20[N], emax = 0;
    FsiState st;

    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_type", type[t]));
    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_reuse", t == 1 ? "0" : "8"));
    PetscCall(PetscSNPrintf(path, sizeof path, "%s/accel-%d.h5", tmpdir, t));
    run[t].ok = PETSC_TRUE;
    PetscCall(CplAccelCreate(N, &acc));
    PetscCall(Steps(&m, id, acc, 0, CUT, x, &run[t], path));
    PetscCall(PetscArraycpy(x20, x, N));
    PetscCall(Steps(&m, id, acc, CUT, STEPS, x, &run[t], NULL));
    PetscCall(CplAccelDestroy(&acc));
    for (PetscInt s = 0; s < STEPS; s++) emax = PetscMax(emax, run[t].err[s]);
    for (PetscInt s = CUT; s < STEPS; s++) late[t] += run[t].its[s];
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: evaluations per step:", name[t]));
    for (PetscInt s = 0; s < STEPS; s++) PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %" PetscInt_FMT, run[t].its[s]));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "\n"));
    PetscCall(PetscSNPrintf(what, sizeof what, "%s: every step converged; largest error against x*", name[t]));
    Report(run[t].ok && emax < 1e-8, what, emax, 1e-8);
    /* continued from the state file: in the same order, bit for bit; in another, its first step (the
       sums run in another order, and a singular value at the truncation or a column at the filter
       can then fall the other way later on) and converged to x* at every step */
    for (int o = 0; o < 2; o++) {
      const PetscInt *perm = o ? vperm : id;
      PetscReal dmax = 0, cmax = 0, d0 = 0;
      PetscBool same;

      cont.ok = PETSC_TRUE;
      for (int i = 0; i < N; i++) xc[i] = x20[perm[i]];
      PetscCall(CplAccelCreate(N, &acc));
      PetscCall(FsiStateOpen(PETSC_COMM_SELF, path, &st));
      PetscCall(CplAccelReadState(acc, st, perm));
      PetscCall(FsiStateClose(&st));
      PetscCall(Steps(o ? &mp : &m, perm, acc, CUT, STEPS, xc, &cont, NULL));
      PetscCall(CplAccelDestroy(&acc));
      same = cont.ok;
      for (PetscInt s = CUT; s < STEPS; s++) {
        same = same && cont.its[s] == run[t].its[s];
        cmax = PetscMax(cmax, cont.err[s]);
        for (int i = 0; i < N; i++) dmax = PetscMax(dmax, PetscAbsReal(cont.x[s][i] - run[t].x[s][perm[i]]));
      }
      for (int i = 0; i < N; i++) d0 = PetscMax(d0, PetscAbsReal(cont.x[CUT][i] - run[t].x[CUT][perm[i]]));
      if (!o) {
        PetscCall(PetscSNPrintf(what, sizeof what, "%s: continued after step %d, the same evaluations (%s) and x to", name[t], CUT, same ? "yes" : "no"));
        Report(same && dmax == 0, what, dmax, 0);
      } else {
        PetscCall(PetscSNPrintf(what, sizeof what, "%s: continued, unknowns reordered: step %d the same (%s), x to", name[t], CUT,
                                cont.its[CUT] == run[t].its[CUT] ? "yes" : "no"));
        Report(cont.its[CUT] == run[t].its[CUT] && d0 < 1e-12, what, d0, 1e-12);
        PetscCall(PetscSNPrintf(what, sizeof what, "%s: continued, unknowns reordered: every step converged; error against x*", name[t]));
        Report(cont.ok && cmax < 1e-8, what, cmax, 1e-8);
      }
    }
  }
  {
    PetscReal d = 0;
    for (int t = 1; t < 3; t++)
      for (int i = 0; i < N; i++) d = PetscMax(d, PetscAbsReal(run[t].x[0][i] - run[0].x[0][i]));
    Report(run[1].its[0] == run[0].its[0] && run[2].its[0] == run[0].its[0] && d < 1e-12,
           "the first step: the same evaluations and x for all three, x to", d, 1e-12);
  }
  PetscCall(PetscSNPrintf(what, sizeof what, "iqnimvj: steps %d-%d against iqnils reuse 0: %.2f against %.2f evaluations per step, ratio", CUT,
                          STEPS - 1, late[2] / (double)(STEPS - CUT), late[1] / (double)(STEPS - CUT)));
  Report(late[2] < 0.4 * late[1], what, late[2] / (double)late[1], 0.4);
  PetscCall(PetscFinalize());
  return fails ? 1 : 0;
}
