/* The coupler's quasi-Newton accelerations without the components: a unit test of
 * coupler/cplaccel.c and cplaccel_iqn.c, which it compiles in (so that it can read IQN-IMVJ's
 * Jacobian).
 *
 * 1. IQN-IMVJ's update. Its Jacobian is a truncated SVD updated by Brand's method; the reference
 *    is the formula itself on dense n x n matrices, J <- J + (W - J V) (V^T V)^-1 V^T, then truncated
 *    by a dense SVD with the same rule, over eight random steps of 1 to 5 columns (n = 30): without
 *    truncation, with max_rank 4, and with truncation 0.3 (singular values below 0.3 times the largest
 *    dropped). Bound 1e-12 relative: both ways are backward stable, the matrices are of norm ~1 and
 *    (V^T V) is far from singular (random columns); round-off gives 1e-14 (measured 5.75e-15
 *    untruncated, 2.5e-14 truncated). The cuts must fall where the singular values are apart (else
 *    round-off may put one on either side): asserted, at least 1e-3 of the largest (measured 0.027). A
 *    lost column, a transposed factor, a wrong orthogonalisation or a wrong cut gives order 1. Then
 *    the first iteration of a step without columns: x = x~ - J r with that J, to 1e-12.
 *
 * 2. A linear interface map, x~ = H(x) = A x + b_s, whose fixed point x* = (I - A)^-1 b_s is known.
 *    A = -Q diag(lambda) Q^T + a skew part of norm 0.127, lambda from 0.02 to 4 on a log scale over
 *    n = 400 unknowns, many more than the 50 columns a model keeps (as on an artery's interface): the
 *    strong added-mass regime, where plain Gauss-Seidel (x_{k+1} = x~_k) diverges since lambda_max > 1.
 *    b_s turns and grows with the step s, so every step has its own fixed point. The loop is the
 *    scheme's (cplscheme.c): x~_k = H(x_k); converged when |x~_k - x_k| <= 1e-10 |x~_k|; else
 *    CplAccelApply; at convergence CplAccelEndStep; the next step starts from the converged x~.
 *    Five runs: iqnils (reuse 8), iqnils with keep_last, iqnils reuse 0, iqnimvj (reuse 8, keep_last
 *    by default), iqnimvj reuse 0 (Lindner et al.'s form). For each it asserts
 *    - that every step converges and its x~ is within 1e-8 of x*, relative. This checks that the
 *      stopping test and the end of a step work (a step that ends unconverged fails it): x~ - x* =
 *      A (A - I)^-1 r with |A| <= 4.13 and |(I - A)^-1| <= 1 / 1.02 (the symmetric part of I - A is at
 *      least 1.02), so a converged step is within 4e-10 (measured 7e-11);
 *    - that a run continued from a state file written after step 20 repeats the uninterrupted run's
 *      steps 20..59 bit for bit (the state file carries the whole model); with its unknowns numbered
 *      in another order (the vperm of CplAccelReadState) it repeats step 20 to the evaluation and to
 *      1e-12 and converges to x* at every step (its sums run in another order, so a singular value at
 *      the truncation or a column at the filter can fall the other way later on);
 *    and for all of them
 *    - that the first step, which has nothing from earlier steps, is the same for all five;
 *    - that IQN-IMVJ continued from IQN-ILS's state file (its columns, J = 0) repeats IQN-ILS's step 20
 *      bit for bit and converges; IQN-ILS from IQN-IMVJ's (the columns, J left) converges;
 *    - that IQN-IMVJ needs fewer evaluations of H over steps 20..59 than IQN-ILS (under 0.75 times:
 *      measured 2.70 against 4.85 per step), than IQN-ILS with the converged pair kept as IQN-IMVJ
 *      keeps it (under 0.8 times: 4.08; so this is J's own part: with J unused or never updated
 *      IQN-IMVJ is that IQN-ILS), and without reuse than IQN-ILS without (under 0.8: 15.85 against 26.0).
 *    The J of the IQN-IMVJ runs is printed against H's exact inverse Jacobian A (A - I)^-1 (0.53 with
 *    reuse, 0.51 without, relative in the Frobenius norm), beside the best any J of rank 100 can do,
 *    that matrix's own truncated SVD (0.508): on this map the cap max_rank = 100 sets how close J gets.
 *    And runs continued with a smaller max_rank and max_columns than the state file's: they read the
 *    largest singular values into their smaller arrays (ctest runs this test with -malloc_debug, which
 *    catches a write past an array), and with rank 30 and 40 columns the run converges at every step.
 * Usage: test-coupler-accel [-tmpdir DIR] */
#include "cplaccel.c"
#include "cplaccel_iqn.c"

#define N     400
#define STEPS 60
#define CUT   20

static int fails;

static void Report(PetscBool ok, const char *what, double value, double bound)
{
  if (!ok) fails++;
  PetscCallAbort(PETSC_COMM_SELF, PetscPrintf(PETSC_COMM_WORLD, "%s %-92s %.3g (bound %.3g)\n", ok ? "ok  " : "FAIL", what, value, bound));
}

/* the larger of a and b, with NaN as the largest */
static PetscReal Worse(PetscReal a, PetscReal b)
{
  if (PetscIsNanReal(a) || PetscIsNanReal(b)) return PETSC_INFINITY;
  return PetscMax(a, b);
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

/* J = its best approximation of rank <= maxrank without the singular values below trunc times the largest */
static PetscReal gap_min = PETSC_INFINITY; /* the smallest relative gap of singular values at a cut */

static PetscErrorCode DenseTruncate(PetscReal J[], PetscInt maxrank, PetscReal trunc)
{
  PetscReal M[NS * NS], U[NS * NS], VT[NS * NS], s[NS], work[10 * NS];
  PetscBLASInt n = NS, lw = 10 * NS, info;
  PetscInt keep = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscArraycpy(M, J, NS * NS));
  PetscCallBLAS("LAPACKgesvd", LAPACKgesvd_("A", "A", &n, &n, M, &n, s, U, &n, VT, &n, work, &lw, &info));
  while (keep < PetscMin(NS, maxrank) && s[keep] > trunc * s[0]) keep++;
  if (keep > 0 && keep < NS && s[keep] > 1e-12 * s[0]) gap_min = PetscMin(gap_min, (s[keep - 1] - s[keep]) / s[0]);
  for (int i = 0; i < NS; i++)
    for (int j = 0; j < NS; j++) {
      PetscReal v = 0;
      for (PetscInt l = 0; l < keep; l++) v += U[l * NS + i] * s[l] * VT[j * NS + l];
      J[j * NS + i] = v;
    }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscReal JacobianError(CplIQN *q, PetscInt n, const PetscReal J[])
{
  PetscReal e = 0, nrm = 0;
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt j = 0; j < n; j++) {
      PetscReal v = 0;
      for (PetscInt l = 0; l < q->rank; l++) v += q->U[l * n + i] * q->S[l] * q->Phi[l * n + j];
      e += PetscSqr(v - J[j * n + i]);
      nrm += PetscSqr(J[j * n + i]);
    }
  return PetscSqrtReal(e / nrm);
}

static PetscErrorCode UpdateTest(PetscRandom rnd)
{
  const char *label[] = {"without truncation", "max_rank 4", "truncation 0.3"}, *rank[] = {"100", "4", "100"}, *trunc[] = {"0", "0", "0.3"};
  const PetscInt cap[] = {100, 4, 100};
  const PetscReal cut[] = {0, 0, 0.3};

  PetscFunctionBeginUser;
  for (int pass = 0; pass < 3; pass++) {
    CplAccel a;
    CplIQN *q;
    PetscReal J[NS * NS] = {0}, Jn[NS * NS], D[NS * 5], G[25], P[5 * NS], worst = 0;
    PetscBLASInt piv[5], info;
    PetscInt maxrank = 0;
    char what[128];

    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_truncation", trunc[pass]));
    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_max_rank", rank[pass]));
    PetscCall(PetscNew(&a));
    a->n          = NS;
    a->relaxation = 0.1;
    PetscCall(CplAccelCreate_IQNIMVJ(a));
    q = (CplIQN *)a->data;
    for (int s = 0; s < 8; s++) {
      PetscInt k = 1 + (s * 3) % 5;
      PetscBLASInt bk = (PetscBLASInt)k, ns = NS;
      q->ncols = k;
      for (int i = 0; i < NS * k; i++) q->V[i] = Rand(rnd), q->W[i] = Rand(rnd);
      /* dense: D = W - J V; P = (V^T V)^-1 V^T; Jn = J + D P, truncated */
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
      PetscCallBLAS("LAPACKgesv", LAPACKgesv_(&bk, &ns, G, &bk, piv, P, &bk, &info));
      for (int i = 0; i < NS; i++)
        for (int j = 0; j < NS; j++) {
          PetscReal v = J[j * NS + i];
          for (int c = 0; c < k; c++) v += D[c * NS + i] * P[j * k + c];
          Jn[j * NS + i] = v;
        }
      PetscCall(DenseTruncate(Jn, cap[pass], cut[pass]));
      PetscCall(CplIQNFactor(a, q));
      PetscCall(CplIQNJacobianUpdate(a, q));
      maxrank = PetscMax(maxrank, q->rank);
      worst   = Worse(worst, JacobianError(q, NS, Jn));
      PetscCall(PetscArraycpy(J, Jn, NS * NS));
    }
    PetscCall(PetscSNPrintf(what, sizeof what, "iqnimvj, %s: the SVD-updated J is the dense J + (W - J V) V^+ over 8 steps (rank %d)",
                            label[pass], (int)maxrank));
    Report(worst < 1e-12 && (pass != 1 || maxrank == 4), what, worst, 1e-12);
    if (pass == 2) /* both cut where the singular values are apart, or round-off could pick the other side */
      Report(gap_min > 1e-3, "iqnimvj: the truncated runs' singular values at the cuts are apart by at least, of the largest", gap_min, 1e-3);
    if (!pass) { /* a step's first iteration: x = x~ - J (x~ - x) */
      PetscReal x[NS], xt[NS], ref[NS], d = 0;
      for (int i = 0; i < NS; i++) x[i] = Rand(rnd), xt[i] = Rand(rnd);
      for (int i = 0; i < NS; i++) {
        ref[i] = xt[i];
        for (int j = 0; j < NS; j++) ref[i] -= J[j * NS + i] * (xt[j] - x[j]);
      }
      q->ncols     = 0;
      q->have_prev = PETSC_FALSE;
      PetscCall(CplAccelApply(a, 0, x, xt));
      for (int i = 0; i < NS; i++) d = Worse(d, PetscAbsReal(x[i] - ref[i]));
      Report(d < 1e-12, "iqnimvj: a step's first iteration is x~ - J r with that J, to", d, 1e-12);
    }
    PetscCall(CplAccelDestroy(&a));
  }
  PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_truncation"));
  PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_max_rank"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ---- 2. the linear map ------------------------------------------------------------------------ */
typedef struct {
  PetscReal A[N * N];       /* column-major */
  PetscReal xs[STEPS][N];   /* x* of each step */
  PetscReal Jstar[N * N];   /* A (A - I)^-1, H's inverse Jacobian in the accelerations' sense */
} Map;

static void Load(PetscInt s, PetscInt i, PetscReal *b)
{
  *b = (1 + 0.05 * s) * PetscCosReal(0.3 * s + 0.7 * i) + 0.2 * PetscSinReal(1.3 * i);
}

static PetscErrorCode MapInit(Map *m, PetscRandom rnd)
{
  static PetscReal Q[N * N], M[N * N], B[N * STEPS], T[N * N];
  PetscBLASInt n = N, nrhs = STEPS, piv[N], info;

  PetscFunctionBeginUser;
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
    for (int l = 0; l < N; l++) T[l * N + i] = -Q[l * N + i] * 0.02 * PetscPowReal(200.0, l / (N - 1.0));
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) {
      PetscReal s = 0;
      for (int l = 0; l < N; l++) s += T[l * N + i] * Q[l * N + j];
      m->A[j * N + i] = s + 0.01 * (i < j ? 1 : (i > j ? -1 : 0)) / PetscSqrtReal(N);
    }
  /* x* = (I - A)^-1 b_s for every step, by one LU */
  for (int i = 0; i < N * N; i++) M[i] = -m->A[i];
  for (int i = 0; i < N; i++) M[i * N + i] += 1;
  for (int s = 0; s < STEPS; s++)
    for (int i = 0; i < N; i++) Load(s, i, &B[s * N + i]);
  PetscCallBLAS("LAPACKgesv", LAPACKgesv_(&n, &nrhs, M, &n, piv, B, &n, &info));
  for (int s = 0; s < STEPS; s++)
    for (int i = 0; i < N; i++) m->xs[s][i] = B[s * N + i];
  /* J* = A (A - I)^-1 = -A (I - A)^-1: solve (I - A)^T Z = A^T, J* = -Z^T */
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) T[j * N + i] = m->A[i * N + j];
  {
    PetscBLASInt nn = N;
    PetscCallBLAS("LAPACKgetrs", LAPACKgetrs_("T", &n, &nn, M, &n, piv, T, &n, &info));
  }
  for (int i = 0; i < N; i++)
    for (int j = 0; j < N; j++) m->Jstar[j * N + i] = -T[i * N + j];
  PetscFunctionReturn(PETSC_SUCCESS);
}

typedef struct {
  PetscInt its[STEPS]; /* evaluations of H per step */
  PetscReal err[STEPS], x[STEPS][N];
  PetscBool ok;
} Run;

/* Steps from..to-1 starting at x (left at the last step's x~), with the unknowns in the order perm
   (entry i is the map's perm[i]); the state file `save` after step CUT - 1 */
static PetscErrorCode Steps(const Map *m, const PetscInt perm[], CplAccel acc, PetscInt from, PetscInt to, PetscReal x[], Run *run, const char save[])
{
  PetscReal xt[N], b[N];

  PetscFunctionBeginUser;
  run->ok = PETSC_TRUE;
  for (PetscInt s = from; s < to; s++) {
    PetscInt k;
    PetscReal d = 0, v = 0;
    for (int i = 0; i < N; i++) Load(s, perm[i], &b[i]);
    for (k = 0; k < 500; k++) {
      d = v = 0;
      for (int i = 0; i < N; i++) {
        PetscReal y = b[i];
        for (int j = 0; j < N; j++) y += m->A[perm[j] * N + perm[i]] * x[j];
        xt[i] = y;
        d += PetscSqr(xt[i] - x[i]);
        v += PetscSqr(xt[i]);
      }
      if (PetscIsInfOrNanReal(d) || PetscIsInfOrNanReal(v)) k = 499; /* diverged: not converged */
      else if (d <= 1e-20 * v) break;
      if (k == 499) break;
      PetscCall(CplAccelApply(acc, k, x, xt));
    }
    if (k >= 499) run->ok = PETSC_FALSE;
    PetscCall(CplAccelEndStep(acc, k, x, xt));
    d = v = 0;
    for (int i = 0; i < N; i++) d += PetscSqr(xt[i] - m->xs[s][perm[i]]), v += PetscSqr(m->xs[s][perm[i]]);
    run->err[s] = PetscIsInfOrNanReal(d) ? PETSC_INFINITY : PetscSqrtReal(d / v);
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

/* A run continued from the state file path with the unknowns in the order perm, from x20, to step to */
static PetscErrorCode Continue(const Map *m, const PetscInt perm[], const char path[], const PetscReal x20[], Run *cont, PetscInt *rank, PetscInt to)
{
  CplAccel acc;
  FsiState st;
  PetscReal xc[N];

  PetscFunctionBeginUser;
  for (int i = 0; i < N; i++) xc[i] = x20[perm[i]];
  PetscCall(CplAccelCreate(N, &acc));
  PetscCall(FsiStateOpen(PETSC_COMM_SELF, path, &st));
  PetscCall(CplAccelReadState(acc, st, perm));
  PetscCall(FsiStateClose(&st));
  if (rank) *rank = ((CplIQN *)acc->data)->rank;
  PetscCall(Steps(m, perm, acc, CUT, to, xc, cont, NULL));
  PetscCall(CplAccelDestroy(&acc));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  enum { ILS, ILS_KEEP, ILS_0, MVJ, MVJ_0, NRUN };
  const char *name[] = {"iqnils", "iqnils keep_last", "iqnils reuse 0", "iqnimvj", "iqnimvj reuse 0"};
  const char *type[] = {"iqnils", "iqnils", "iqnils", "iqnimvj", "iqnimvj"}, *reuse[] = {"8", "8", "0", "8", "0"};
  const char *keep[] = {"0", "1", "0", NULL, NULL}; /* NULL: the acceleration's default */
  char tmpdir[PETSC_MAX_PATH_LEN] = ".", path[PETSC_MAX_PATH_LEN], what[256];
  static Map m;
  static Run run[NRUN], cont;
  static PetscInt id[N], vperm[N];
  PetscInt late[NRUN] = {0};
  PetscRandom rnd;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-tmpdir", tmpdir, sizeof tmpdir, NULL));
  PetscCall(PetscRandomCreate(PETSC_COMM_SELF, &rnd));
  PetscCall(PetscRandomSetSeed(rnd, 12345));
  PetscCall(PetscRandomSeed(rnd));
  PetscCall(UpdateTest(rnd));
  PetscCall(MapInit(&m, rnd));
  PetscCall(PetscRandomDestroy(&rnd));
  /* the reordered continuation's entry i is the first run's vperm[i] */
  for (int i = 0; i < N; i++) id[i] = i, vperm[i] = (7 * i + 3) % N;
  for (int t = 0; t < NRUN; t++) {
    CplAccel acc;
    PetscReal x[N] = {0}, x20[N], emax = 0;

    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_type", type[t]));
    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_reuse", reuse[t]));
    if (keep[t]) PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_keep_last", keep[t]));
    else PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_keep_last"));
    PetscCall(PetscSNPrintf(path, sizeof path, "%s/accel-%d.h5", tmpdir, t));
    PetscCall(CplAccelCreate(N, &acc));
    PetscCall(Steps(&m, id, acc, 0, CUT, x, &run[t], path));
    PetscCall(PetscArraycpy(x20, x, N));
    {
      PetscBool ok = run[t].ok;
      PetscCall(Steps(&m, id, acc, CUT, STEPS, x, &run[t], NULL));
      run[t].ok = (PetscBool)(ok && run[t].ok);
    }
    if (t >= MVJ)
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: J (rank %d) against H's inverse Jacobian after step %d: %.3f relative (Frobenius)\n", name[t],
                            (int)((CplIQN *)acc->data)->rank, STEPS - 1, (double)JacobianError((CplIQN *)acc->data, N, m.Jstar)));
    PetscCall(CplAccelDestroy(&acc));
    for (PetscInt s = 0; s < STEPS; s++) emax = Worse(emax, run[t].err[s]);
    for (PetscInt s = CUT; s < STEPS; s++) late[t] += run[t].its[s];
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: evaluations per step:", name[t]));
    for (PetscInt s = 0; s < STEPS; s++) PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %" PetscInt_FMT, run[t].its[s]));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "\n"));
    PetscCall(PetscSNPrintf(what, sizeof what, "%s: every step converged; largest error against x*", name[t]));
    Report(run[t].ok && emax < 1e-8, what, emax, 1e-8);
    /* continued from the state file: in the same order bit for bit; in another, its first step and
       converged to x* at every step */
    for (int o = 0; o < 2; o++) {
      const PetscInt *perm = o ? vperm : id;
      PetscReal dmax = 0, cmax = 0, d0 = 0;
      PetscBool same;

      PetscCall(Continue(&m, perm, path, x20, &cont, NULL, STEPS));
      same = cont.ok;
      for (PetscInt s = CUT; s < STEPS; s++) {
        same = (PetscBool)(same && cont.its[s] == run[t].its[s]);
        cmax = Worse(cmax, cont.err[s]);
        for (int i = 0; i < N; i++) dmax = Worse(dmax, PetscAbsReal(cont.x[s][i] - run[t].x[s][perm[i]]));
      }
      for (int i = 0; i < N; i++) d0 = Worse(d0, PetscAbsReal(cont.x[CUT][i] - run[t].x[CUT][perm[i]]));
      if (!o) {
        PetscCall(PetscSNPrintf(what, sizeof what, "%s: continued after step %d, the same evaluations (%s) and x to", name[t], CUT, same ? "yes" : "no"));
        Report((PetscBool)(same && dmax == 0), what, dmax, 0);
      } else {
        PetscCall(PetscSNPrintf(what, sizeof what, "%s: continued, unknowns reordered: step %d the same (%s), x to", name[t], CUT,
                                cont.its[CUT] == run[t].its[CUT] ? "yes" : "no"));
        Report((PetscBool)(cont.its[CUT] == run[t].its[CUT] && d0 < 1e-12), what, d0, 1e-12);
        PetscCall(PetscSNPrintf(what, sizeof what, "%s: continued, unknowns reordered: every step converged; error against x*", name[t]));
        Report((PetscBool)(cont.ok && cmax < 1e-8), what, cmax, 1e-8);
      }
    }
    if (t == MVJ) { /* continued with smaller arrays than the run that wrote the file (rank 100, 50 columns) */
      const char *sizes[][2] = {{"3", "2"}, {"30", "40"}};
      for (int z = 0; z < 2; z++) {
        PetscInt rank = -1;
        PetscReal cmax = 0;
        PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_max_rank", sizes[z][0]));
        PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_max_columns", sizes[z][1]));
        PetscCall(Continue(&m, id, path, x20, &cont, &rank, z ? STEPS : CUT));
        PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_max_rank"));
        PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_max_columns"));
        if (!z) {
          Report((PetscBool)(rank == 3), "iqnimvj: a state file of rank 100 read with max_rank 3, max_columns 2: rank", rank, 3);
        } else {
          for (PetscInt s = CUT; s < STEPS; s++) cmax = Worse(cmax, cont.err[s]);
          PetscCall(PetscSNPrintf(what, sizeof what, "iqnimvj: continued with max_rank 30, max_columns 40: rank %d, every step converged; error", (int)rank));
          Report((PetscBool)(rank == 30 && cont.ok && cmax < 1e-8), what, cmax, 1e-8);
        }
      }
    }
  }
  {
    PetscReal d = 0;
    PetscBool same = PETSC_TRUE;
    for (int t = 1; t < NRUN; t++) {
      same = (PetscBool)(same && run[t].its[0] == run[0].its[0]);
      for (int i = 0; i < N; i++) d = Worse(d, PetscAbsReal(run[t].x[0][i] - run[0].x[0][i]));
    }
    Report((PetscBool)(same && d < 1e-12), "the first step: the same evaluations and x for all five, x to", d, 1e-12);
  }
  /* each acceleration continued from the other's state file: IQN-IMVJ from IQN-ILS's has its columns
     and J = 0, so its step 20 is IQN-ILS's own, bit for bit; IQN-ILS from IQN-IMVJ's has the columns */
  {
    PetscReal x20[N], d0 = 0, cmax = 0;
    for (int i = 0; i < N; i++) x20[i] = run[ILS].x[CUT - 1][i];
    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_type", "iqnimvj"));
    PetscCall(PetscOptionsClearValue(NULL, "-cpl_accel_keep_last"));
    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_reuse", "8"));
    PetscCall(PetscSNPrintf(path, sizeof path, "%s/accel-%d.h5", tmpdir, (int)ILS));
    PetscCall(Continue(&m, id, path, x20, &cont, NULL, STEPS));
    for (int i = 0; i < N; i++) d0 = Worse(d0, PetscAbsReal(cont.x[CUT][i] - run[ILS].x[CUT][i]));
    for (PetscInt s = CUT; s < STEPS; s++) cmax = Worse(cmax, cont.err[s]);
    PetscCall(PetscSNPrintf(what, sizeof what, "iqnimvj from iqnils's state file: step %d the same (%s), x to", CUT, cont.its[CUT] == run[ILS].its[CUT] ? "yes" : "no"));
    Report((PetscBool)(cont.its[CUT] == run[ILS].its[CUT] && d0 == 0 && cont.ok && cmax < 1e-8), what, d0, 0);
    for (int i = 0; i < N; i++) x20[i] = run[MVJ].x[CUT - 1][i];
    PetscCall(PetscOptionsSetValue(NULL, "-cpl_accel_type", "iqnils"));
    PetscCall(PetscSNPrintf(path, sizeof path, "%s/accel-%d.h5", tmpdir, (int)MVJ));
    PetscCall(Continue(&m, id, path, x20, &cont, NULL, STEPS));
    cmax = 0;
    for (PetscInt s = CUT; s < STEPS; s++) cmax = Worse(cmax, cont.err[s]);
    Report((PetscBool)(cont.ok && cmax < 1e-8), "iqnils from iqnimvj's state file: every step converged; error against x*", cmax, 1e-8);
  }
  {
    /* the best that a J of rank 100 can be: J*'s own truncated SVD */
    static PetscReal M[N * N], sv[N], work[10 * N];
    PetscBLASInt n = N, lw = 10 * N, info, one = 1;
    PetscReal all = 0, tail = 0;
    PetscCall(PetscArraycpy(M, m.Jstar, N * N));
    PetscCallBLAS("LAPACKgesvd", LAPACKgesvd_("N", "N", &n, &n, M, &n, sv, NULL, &one, NULL, &one, work, &lw, &info));
    for (int l = 0; l < N; l++) all += sv[l] * sv[l], tail += l >= 100 ? sv[l] * sv[l] : 0;
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "H's inverse Jacobian's best rank-100 approximation: %.3f relative (Frobenius)\n", (double)PetscSqrtReal(tail / all)));
  }
  {
    const int pair[][2] = {{MVJ, ILS}, {MVJ, ILS_KEEP}, {MVJ_0, ILS_0}};
    const PetscReal bound[] = {0.75, 0.8, 0.8};
    for (int r = 0; r < 3; r++) {
      int a = pair[r][0], b = pair[r][1];
      PetscReal ratio = late[a] / (double)late[b];
      PetscCall(PetscSNPrintf(what, sizeof what, "%s against %s, steps %d-%d: %.2f against %.2f evaluations per step, ratio", name[a], name[b], CUT,
                              STEPS - 1, late[a] / (double)(STEPS - CUT), late[b] / (double)(STEPS - CUT)));
      Report((PetscBool)(ratio < bound[r]), what, ratio, bound[r]);
    }
  }
  PetscCall(PetscFinalize());
  return fails ? 1 : 0;
}
