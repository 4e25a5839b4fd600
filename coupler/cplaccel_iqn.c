/* Interface quasi-Newton accelerations: IQN-ILS and IQN-IMVJ, on one set of columns.
 *
 * IQN-ILS: an inverse Jacobian from a least-squares model (Degroote, Bathe & Vierendeels 2009).
 * With r_k = x~_k - x_k, the columns V = [r_k - r_{k-1}, ...] and W = [x~_k - x~_{k-1}, ...] (newest
 * first, from this step and the `reuse` steps before it),
 *     c = argmin |V c + r_k|,     x_{k+1} = x~_k + W c,
 * and x_{k+1} = x_k + omega r_k while there is no column yet (the very first iteration).
 * The least-squares problem is solved by a modified Gram-Schmidt QR of V that drops a column whose
 * part orthogonal to the newer ones is below `filter` times its own norm (preCICE's QR2 filter), so
 * that near-dependent columns never make the model singular.
 * Options: -cpl_accel_max_columns (50), -cpl_accel_reuse (8 steps), -cpl_accel_filter (1e-3),
 * -cpl_accel_relaxation (the first iteration's factor), -cpl_accel_keep_last (false).
 * Columns come from the iterations the model is applied at: the converged iteration's pair (its
 * change from the iteration before) is not one, so a step that converged at its second iteration
 * gives none. preCICE adds that pair when a step converges; -cpl_accel_keep_last does too. Measured
 * (2026-12-24): tube1d 7.08 -> 7.01 iterations per step, the ICA study's demo cycle 1.779 -> 1.768,
 * the pulse tube's first 10 steps 80 -> 82 iterations: no clear gain, so the default stays.
 * `reuse` counts the steps that gave columns: a step that converged at its first iteration
 * (-cpl_first_iteration residual) has no pair of iterations to give one, and does not push the
 * older steps' columns out (on the ICA study's coarse cycle such steps would otherwise leave the
 * next one with fewer columns and three iterations instead of two).
 *
 * IQN-IMVJ: the multi-vector update (Bogaers, Kok, Reddy & Franz 2014; Lindner, Mehl & Uekermann
 * 2015). The earlier steps also enter as the inverse Jacobian J the last step ended with:
 *     J_k = J + (W - J V) V^+,      x_{k+1} = x~_k - J_k r_k = x~_k + W c - J (r_k + V c),
 * the J closest to the old one (Frobenius norm) that maps V onto W; a step's first iteration without
 * columns takes x_1 = x~_0 - J r_0. So IQN-ILS's step stands on the span of the columns, and J acts on
 * the part of r_k they do not explain, where IQN-ILS takes x~_k as it is. Lindner et al.'s IMVJ has
 * this step's columns only (-cpl_accel_reuse 0); here the `reuse` steps' columns stay by default, as
 * in IQN-ILS, and each step's end fits J to all of them. With J = 0 its steps are IQN-ILS's. J is n x n, so it is
 * kept as a truncated SVD, J = U diag(s) Phi^T, updated at the end of each step by the rank-k term
 * (W - J V) R^-1 Q^T (V = Q R) with Brand's method (2006): the new columns are orthogonalised
 * against U and Phi, a (rank + k) square matrix is decomposed by LAPACK, and the singular values
 * below `truncation` times the largest are dropped, as are all beyond `max_rank` (preCICE's RS-SVD
 * restart, without its chunks: the SVD and the reused columns are the only memory). Options:
 * -cpl_accel_max_rank (100), -cpl_accel_truncation (1e-3), and the four above (keep_last true by
 * default here: the converged pair updates J). Memory: 3 n (max_rank + max_columns) values besides
 * the columns, allocated at the start (a max_rank above n only wastes it).
 * Measured (2026-12-24, block iterations; README, "Verification" has the table): IQN-ILS / IQN-ILS
 * with keep_last / IQN-IMVJ / IQN-IMVJ without reuse: tube1d 7.08 / 7.01 / 7.00 / 7.39 per step; the
 * pulse tube's ctest pair in 40 steps 273 / 268 / 221 / 261 (200 steps: 1,147 against 786 for IQN-IMVJ);
 * with a wall 10 times lighter, 6 steps, 90 / 93 / 84 / 103; the ICA demo 2.15 / - / 2.15 / 2.20 per
 * step. J acts on the part of the residual the columns do not explain, where IQN-ILS takes x~ as it
 * comes; without reuse J alone (exact on each step's columns, unchanged on their complement) lacks
 * the least-squares step on the earlier columns. The update at a step's end costs 0.14 s at most at
 * the seed's size (12,720 values, 50 columns, rank 100). */
#include "coupler.h"
#include <petscblaslapack.h>
#include <math.h>

typedef struct {
  PetscInt max_cols, reuse, ncols, step;
  PetscReal filter;
  PetscReal *V, *W;   /* n x max_cols, column j at V + j n, newest at j = 0 */
  PetscInt *col_step; /* the step each column came from, counted over the steps that gave columns */
  PetscReal *r_prev, *xt_prev, *r, *Q, *R, *rhs, *c;
  PetscBool have_prev, added; /* added: this step gave a column */
  PetscBool keep_last;        /* the converged iteration's pair is a column too */
  /* IQN-IMVJ: J = U diag(S) Phi^T of rank `rank`; U and Phi have room for max_rank + max_cols
     columns (the update's), T is as large a work array; K, Ca, Cb, Uk, VTk, work: the update's
     small matrices */
  PetscBool imvj;
  PetscInt rank, max_rank;
  PetscReal truncation;
  PetscReal *U, *Phi, *S, *T, *e;
  PetscReal *K, *Ca, *Cb, *Uk, *VTk, *work;
  PetscBLASInt lwork;
} CplIQN;

static PetscErrorCode CplIQNDeleteColumn(CplAccel a, CplIQN *q, PetscInt j)
{
  PetscFunctionBeginUser;
  for (PetscInt m = j; m + 1 < q->ncols; m++) {
    PetscCall(PetscArraycpy(q->V + m * a->n, q->V + (m + 1) * a->n, a->n));
    PetscCall(PetscArraycpy(q->W + m * a->n, q->W + (m + 1) * a->n, a->n));
    q->col_step[m] = q->col_step[m + 1];
  }
  q->ncols--;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The pair of iteration k (input x, output xt) as the newest column, with the one before; then it is
   the one before the next. */
static PetscErrorCode CplIQNAddPair(CplAccel a, CplIQN *q, PetscInt k, const PetscReal x[], const PetscReal xt[])
{
  PetscInt n = a->n, m;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < n; i++) q->r[i] = xt[i] - x[i];
  if (k > 0 && q->have_prev) {
    /* a new column pair, newest first; the oldest goes when the model is full */
    if (q->ncols == q->max_cols) q->ncols--;
    for (m = q->ncols; m > 0; m--) {
      PetscCall(PetscArraycpy(q->V + m * n, q->V + (m - 1) * n, n));
      PetscCall(PetscArraycpy(q->W + m * n, q->W + (m - 1) * n, n));
      q->col_step[m] = q->col_step[m - 1];
    }
    for (PetscInt i = 0; i < n; i++) {
      q->V[i] = q->r[i] - q->r_prev[i];
      q->W[i] = xt[i] - q->xt_prev[i];
    }
    q->col_step[0] = q->step;
    q->ncols++;
    q->added = PETSC_TRUE;
  }
  PetscCall(PetscArraycpy(q->r_prev, q->r, n));
  PetscCall(PetscArraycpy(q->xt_prev, xt, n));
  q->have_prev = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* V = Q R by modified Gram-Schmidt with the filter (columns of V and W it drops are deleted) */
static PetscErrorCode CplIQNFactor(CplAccel a, CplIQN *q)
{
  PetscInt n = a->n, m = 0;

  PetscFunctionBeginUser;
  for (PetscInt j = 0; j < q->ncols;) {
    PetscReal *qj = q->Q + m * n, norm0 = 0, norm = 0;
    PetscCall(PetscArraycpy(qj, q->V + j * n, n));
    for (PetscInt i = 0; i < n; i++) norm0 += qj[i] * qj[i];
    norm0 = PetscSqrtReal(norm0);
    for (PetscInt l = 0; l < m; l++) {
      PetscReal *ql = q->Q + l * n, d = 0;
      for (PetscInt i = 0; i < n; i++) d += ql[i] * qj[i];
      for (PetscInt i = 0; i < n; i++) qj[i] -= d * ql[i];
      q->R[l * q->max_cols + m] = d;
    }
    for (PetscInt i = 0; i < n; i++) norm += qj[i] * qj[i];
    norm = PetscSqrtReal(norm);
    if (norm == 0 || norm < q->filter * norm0) {
      PetscCall(CplIQNDeleteColumn(a, q, j));
      continue;
    }
    for (PetscInt i = 0; i < n; i++) qj[i] /= norm;
    q->R[m * q->max_cols + m] = norm;
    m++;
    j++;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* y += alpha J v with J = U diag(S) Phi^T (IQN-IMVJ); nothing while J is 0 */
static PetscErrorCode CplIQNJacobianAdd(CplAccel a, CplIQN *q, PetscReal alpha, const PetscReal v[], PetscReal y[])
{
  PetscBLASInt n, r, one = 1;
  PetscReal zero = 0, unit = 1, *t = q->work;

  PetscFunctionBeginUser;
  if (!q->rank) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(PetscBLASIntCast(a->n, &n));
  PetscCall(PetscBLASIntCast(q->rank, &r));
  PetscCallBLAS("BLASgemv", BLASgemv_("T", &n, &r, &unit, q->Phi, &n, v, &one, &zero, t, &one));
  for (PetscInt l = 0; l < q->rank; l++) t[l] *= q->S[l];
  PetscCallBLAS("BLASgemv", BLASgemv_("N", &n, &r, &alpha, q->U, &n, t, &one, &unit, y, &one));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelApply_IQN(CplAccel a, PetscInt k, PetscReal x[], const PetscReal xt[])
{
  CplIQN *q  = (CplIQN *)a->data;
  PetscInt n = a->n;

  PetscFunctionBeginUser;
  PetscCall(CplIQNAddPair(a, q, k, x, xt));
  PetscCall(CplIQNFactor(a, q));

  if (!q->ncols) {
    if (q->rank) { /* IQN-IMVJ: x = x~ - J r */
      PetscCall(PetscArraycpy(x, xt, n));
      PetscCall(CplIQNJacobianAdd(a, q, -1, q->r, x));
    } else
      for (PetscInt i = 0; i < n; i++) x[i] += a->relaxation * q->r[i];
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  /* c = R^-1 Q^T (-r) */
  for (PetscInt l = 0; l < q->ncols; l++) {
    PetscReal *ql = q->Q + l * n, d = 0;
    for (PetscInt i = 0; i < n; i++) d -= ql[i] * q->r[i];
    q->rhs[l] = d;
  }
  for (PetscInt l = q->ncols - 1; l >= 0; l--) {
    PetscReal s = q->rhs[l];
    for (PetscInt j = l + 1; j < q->ncols; j++) s -= q->R[l * q->max_cols + j] * q->c[j];
    q->c[l] = s / q->R[l * q->max_cols + l];
  }
  for (PetscInt i = 0; i < n; i++) {
    PetscReal s = xt[i];
    for (PetscInt j = 0; j < q->ncols; j++) s += q->W[j * n + i] * q->c[j];
    x[i] = s;
  }
  if (q->rank) { /* IQN-IMVJ: minus J (r + V c), the part of r the columns do not explain */
    for (PetscInt i = 0; i < n; i++) {
      PetscReal s = q->r[i];
      for (PetscInt l = 0; l < q->ncols; l++) s += q->Q[l * n + i] * q->rhs[l];
      q->e[i] = s;
    }
    PetscCall(CplIQNJacobianAdd(a, q, -1, q->e, x));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Orthonormalises the k columns of A (ld n) against the r orthonormal columns of B and one another
   by classical Gram-Schmidt twice: result j goes to column r + j of B, and A = B(:, 0:r+k) C with C
   (r + k) x k, ld r + k. A column in the span of those before it gives a zero column and row. */
static PetscErrorCode CplIQNOrthonormalise(PetscInt n_, PetscInt r, PetscInt k, const PetscReal A[], PetscReal B[], PetscReal C[], PetscReal t[])
{
  PetscBLASInt n, m, one = 1, ld = (PetscBLASInt)(r + k);
  PetscReal zero = 0, unit = 1, minus = -1;

  PetscFunctionBeginUser;
  PetscCall(PetscBLASIntCast(n_, &n));
  PetscCall(PetscArrayzero(C, (r + k) * k));
  for (PetscInt j = 0; j < k; j++) {
    PetscReal *v = B + (r + j) * n_, *cj = C + j * ld, norm0 = 0, norm = 0;
    PetscCall(PetscArraycpy(v, A + j * n_, n_));
    for (PetscInt i = 0; i < n_; i++) norm0 += v[i] * v[i];
    norm0 = PetscSqrtReal(norm0);
    PetscCall(PetscBLASIntCast(r + j, &m));
    for (int pass = 0; pass < 2 && m > 0; pass++) {
      PetscCallBLAS("BLASgemv", BLASgemv_("T", &n, &m, &unit, B, &n, v, &one, &zero, t, &one));
      PetscCallBLAS("BLASgemv", BLASgemv_("N", &n, &m, &minus, B, &n, t, &one, &unit, v, &one));
      for (PetscInt l = 0; l < r + j; l++) cj[l] += t[l];
    }
    for (PetscInt i = 0; i < n_; i++) norm += v[i] * v[i];
    norm = PetscSqrtReal(norm);
    if (norm0 == 0 || norm <= 1e-12 * norm0) {
      PetscCall(PetscArrayzero(v, n_));
      continue;
    }
    for (PetscInt i = 0; i < n_; i++) v[i] /= norm;
    cj[r + j] = norm;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* IQN-IMVJ at the end of a step: J <- J + (W - J V) V^+ with V^+ = R^-1 Q^T, as a truncated SVD */
static PetscErrorCode CplIQNJacobianUpdate(CplAccel a, CplIQN *q)
{
  PetscInt n = a->n, k = q->ncols, r = q->rank, m = r + k, keep = 0;
  PetscBLASInt bn, bm, bkeep, info;
  PetscReal zero = 0, unit = 1, *A = q->T, *sv = q->S;

  PetscFunctionBeginUser;
  /* A = (W - J V) R^-1, column by column (R upper triangular, ld max_cols) */
  for (PetscInt j = 0; j < k; j++) {
    PetscReal *aj = A + j * n;
    PetscCall(PetscArraycpy(aj, q->W + j * n, n));
    PetscCall(CplIQNJacobianAdd(a, q, -1, q->V + j * n, aj));
    for (PetscInt l = 0; l < j; l++) {
      PetscReal rl = q->R[l * q->max_cols + j];
      for (PetscInt i = 0; i < n; i++) aj[i] -= rl * A[l * n + i];
    }
    for (PetscInt i = 0; i < n; i++) aj[i] /= q->R[j * q->max_cols + j];
  }
  /* U diag(S) Phi^T + A Q^T = [U P] K [Phi P'] ^T, K = diag(S, 0) + Ca Cb^T */
  PetscCall(CplIQNOrthonormalise(n, r, k, A, q->U, q->Ca, q->work));
  PetscCall(CplIQNOrthonormalise(n, r, k, q->Q, q->Phi, q->Cb, q->work));
  PetscCall(PetscBLASIntCast(n, &bn));
  PetscCall(PetscBLASIntCast(m, &bm));
  {
    PetscBLASInt bk;
    PetscCall(PetscBLASIntCast(k, &bk));
    PetscCallBLAS("BLASgemm", BLASgemm_("N", "T", &bm, &bm, &bk, &unit, q->Ca, &bm, q->Cb, &bm, &zero, q->K, &bm));
  }
  for (PetscInt l = 0; l < r; l++) q->K[l * m + l] += q->S[l];
  PetscCallBLAS("LAPACKgesvd", LAPACKgesvd_("S", "S", &bm, &bm, q->K, &bm, sv, q->Uk, &bm, q->VTk, &bm, q->work, &q->lwork, &info));
  PetscCheck(!info, PETSC_COMM_SELF, PETSC_ERR_LIB, "LAPACK gesvd failed with info %d in the IQN-IMVJ update", (int)info);
  /* the cut: truncation times the largest, and never below round-off (m eps of it), so that
     truncation 0 keeps no noise directions */
  while (keep < PetscMin(m, q->max_rank) && sv[keep] > PetscMax(q->truncation, m * PETSC_MACHINE_EPSILON) * sv[0]) keep++;
  if (keep) {
    PetscCall(PetscBLASIntCast(keep, &bkeep));
    PetscCallBLAS("BLASgemm", BLASgemm_("N", "N", &bn, &bkeep, &bm, &unit, q->U, &bn, q->Uk, &bm, &zero, q->T, &bn));
    PetscCall(PetscArraycpy(q->U, q->T, n * keep));
    PetscCallBLAS("BLASgemm", BLASgemm_("N", "T", &bn, &bkeep, &bm, &unit, q->Phi, &bn, q->VTk, &bm, &zero, q->T, &bn));
    PetscCall(PetscArraycpy(q->Phi, q->T, n * keep));
  }
  q->rank = keep;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelEndStep_IQN(CplAccel a, PetscInt k, const PetscReal x[], const PetscReal xt[])
{
  CplIQN *q = (CplIQN *)a->data;

  PetscFunctionBeginUser;
  /* the converged iteration's pair too, as preCICE does: the next steps' model then holds this step's
     last change (a step that converged at its second iteration gives its one column this way) */
  if (q->keep_last) PetscCall(CplIQNAddPair(a, q, k, x, xt));
  if (q->imvj && q->added) { /* J fitted to the columns (this step's and the reused ones) */
    PetscCall(CplIQNFactor(a, q));
    if (q->ncols) PetscCall(CplIQNJacobianUpdate(a, q));
  }
  if (q->added) {
    /* keep the columns of the last `reuse` steps that gave columns for the next one */
    for (PetscInt j = q->ncols - 1; j >= 0; j--)
      if (q->col_step[j] <= q->step - q->reuse) PetscCall(CplIQNDeleteColumn(a, q, j));
    q->step++;
  }
  q->have_prev = PETSC_FALSE;
  q->added     = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelDestroy_IQN(CplAccel a)
{
  CplIQN *q = (CplIQN *)a->data;

  PetscFunctionBeginUser;
  PetscCall(PetscFree3(q->V, q->W, q->Q));
  PetscCall(PetscFree4(q->r_prev, q->xt_prev, q->r, q->col_step));
  PetscCall(PetscFree3(q->R, q->rhs, q->c));
  if (q->imvj) {
    PetscCall(PetscFree5(q->U, q->Phi, q->T, q->S, q->e));
    PetscCall(PetscFree6(q->K, q->Ca, q->Cb, q->Uk, q->VTk, q->work));
  }
  PetscCall(PetscFree(a->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* What the next steps reuse (continue_from), so that the continued run's first step has the model
   the uninterrupted run's would have: the reused columns and their steps (both; named iqnils_* as
   before IQN-IMVJ, so that either reads the other's), and IQN-IMVJ's J. */
static PetscErrorCode CplAccelWriteState_IQN(CplAccel a, FsiState st)
{
  CplIQN *q = (CplIQN *)a->data;
  PetscReal info[3] = {(PetscReal)q->ncols, (PetscReal)q->step, (PetscReal)a->n}, *cs;

  PetscFunctionBeginUser;
  PetscCall(FsiStateWriteArray(st, "iqnils_info", 3, info));
  PetscCall(FsiStateWriteArray(st, "iqnils_V", q->ncols * a->n, q->V));
  PetscCall(FsiStateWriteArray(st, "iqnils_W", q->ncols * a->n, q->W));
  PetscCall(PetscMalloc1(q->ncols + 1, &cs));
  for (PetscInt j = 0; j < q->ncols; j++) cs[j] = (PetscReal)q->col_step[j];
  PetscCall(FsiStateWriteArray(st, "iqnils_column_steps", q->ncols, cs));
  PetscCall(PetscFree(cs));
  if (q->imvj) {
    PetscReal jinfo[2] = {(PetscReal)q->rank, (PetscReal)a->n};
    PetscCall(FsiStateWriteArray(st, "iqnimvj_info", 2, jinfo));
    PetscCall(FsiStateWriteArray(st, "iqnimvj_U", q->rank * a->n, q->U));
    PetscCall(FsiStateWriteArray(st, "iqnimvj_Phi", q->rank * a->n, q->Phi));
    PetscCall(FsiStateWriteArray(st, "iqnimvj_S", q->rank, q->S));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* k columns of n values in each of the datasets na and nb, and k values in nc (into c, of k + 1):
   the first `keep` columns into A and B, their rows in this run's order (vperm) */
static PetscErrorCode CplIQNReadColumns(FsiState st, const char na[], const char nb[], const char nc[], PetscInt k, PetscInt keep, PetscInt n,
                                        const PetscInt vperm[], PetscReal A[], PetscReal B[], PetscReal c[])
{
  PetscReal *a, *b;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc2(k * n + 1, &a, k * n + 1, &b));
  PetscCall(FsiStateReadArray(st, na, k * n, a));
  PetscCall(FsiStateReadArray(st, nb, k * n, b));
  PetscCall(FsiStateReadArray(st, nc, k, c));
  for (PetscInt j = 0; j < keep; j++)
    for (PetscInt i = 0; i < n; i++) {
      A[j * n + i] = a[j * n + vperm[i]];
      B[j * n + i] = b[j * n + vperm[i]];
    }
  PetscCall(PetscFree2(a, b));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The info array `name` of len values, its last the interface length the file was written for: has
   is false when the file holds none (another acceleration wrote it), an error when it is not n */
static PetscErrorCode CplIQNReadInfo(FsiState st, const char name[], PetscInt len, PetscInt n, const char what[], PetscReal info[], PetscBool *has)
{
  PetscInt l;

  PetscFunctionBeginUser;
  PetscCall(FsiStateGetArrayLength(st, name, &l));
  *has = (PetscBool)(l == len);
  if (!*has) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FsiStateReadArray(st, name, len, info));
  PetscCheck((PetscInt)info[len - 1] == n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "the coupler's state file has %s %" PetscInt_FMT " values, this run's interface needs %" PetscInt_FMT, what,
             (PetscInt)info[len - 1], n);
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplIQNReadJacobian(CplAccel a, CplIQN *q, FsiState st, const PetscInt vperm[])
{
  PetscReal info[2], *S;
  PetscInt rk, n = a->n;
  PetscBool has;

  PetscFunctionBeginUser;
  PetscCall(CplIQNReadInfo(st, "iqnimvj_info", 2, n, "an IQN-IMVJ Jacobian of", info, &has));
  if (!has) PetscFunctionReturn(PETSC_SUCCESS); /* written by IQN-ILS: J starts at 0 */
  rk = (PetscInt)info[0];
  /* a smaller -cpl_accel_max_rank than the run before's keeps the largest singular values */
  q->rank = PetscMin(rk, q->max_rank);
  PetscCall(PetscMalloc1(rk + 1, &S));
  PetscCall(CplIQNReadColumns(st, "iqnimvj_U", "iqnimvj_Phi", "iqnimvj_S", rk, q->rank, n, vperm, q->U, q->Phi, S));
  PetscCall(PetscArraycpy(q->S, S, q->rank));
  PetscCall(PetscFree(S));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelReadState_IQN(CplAccel a, FsiState st, const PetscInt vperm[])
{
  CplIQN *q = (CplIQN *)a->data;
  PetscReal info[3], *cs;
  PetscInt nc, n = a->n;
  PetscBool has;

  PetscFunctionBeginUser;
  if (q->imvj) PetscCall(CplIQNReadJacobian(a, q, st, vperm));
  PetscCall(CplIQNReadInfo(st, "iqnils_info", 3, n, "IQN-ILS columns of", info, &has));
  if (!has) PetscFunctionReturn(PETSC_SUCCESS); /* written with another acceleration: no columns */
  nc = (PetscInt)info[0];
  q->ncols = PetscMin(nc, q->max_cols);
  PetscCall(PetscMalloc1(nc + 1, &cs));
  PetscCall(CplIQNReadColumns(st, "iqnils_V", "iqnils_W", "iqnils_column_steps", nc, q->ncols, n, vperm, q->V, q->W, cs));
  for (PetscInt j = 0; j < q->ncols; j++) q->col_step[j] = (PetscInt)cs[j];
  q->step = (PetscInt)info[1];
  /* a smaller -cpl_accel_reuse than the run before's: drop what this run would no longer keep */
  for (PetscInt j = q->ncols - 1; j >= 0; j--)
    if (q->col_step[j] < q->step - q->reuse) PetscCall(CplIQNDeleteColumn(a, q, j));
  PetscCall(PetscFree(cs));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplIQNCreate(CplAccel a, PetscBool imvj)
{
  CplIQN *q;
  const char *cf = FsiCaseFile() ? FsiCaseFile() : "the options";

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&q));
  q->imvj      = imvj;
  q->max_cols  = 50;
  q->reuse     = 8;
  q->filter    = 1e-3;
  q->keep_last = imvj;
  q->max_rank   = 100;
  q->truncation = 1e-3;
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-cpl_accel_keep_last", &q->keep_last, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-cpl_accel_max_columns", &q->max_cols, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-cpl_accel_reuse", &q->reuse, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_accel_filter", &q->filter, NULL));
  if (imvj) { /* IQN-ILS leaves them unread (and unjudged): cplaccel.c marks them as known keys */
    PetscCall(PetscOptionsGetInt(NULL, NULL, "-cpl_accel_max_rank", &q->max_rank, NULL));
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_accel_truncation", &q->truncation, NULL));
  }
  PetscCheck(q->max_cols >= 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_max_columns = %" PetscInt_FMT " in %s must be at least 1", q->max_cols, cf);
  PetscCheck(q->reuse >= 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_reuse = %" PetscInt_FMT " in %s must not be negative", q->reuse, cf);
  PetscCheck(q->filter >= 0 && q->filter < 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_filter = %g in %s must lie in [0, 1)", (double)q->filter, cf);
  PetscCheck(q->max_rank >= 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_max_rank = %" PetscInt_FMT " in %s must be at least 1", q->max_rank, cf);
  PetscCheck(q->truncation >= 0 && q->truncation < 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_truncation = %g in %s must lie in [0, 1)", (double)q->truncation, cf);
  PetscCall(PetscMalloc3(a->n * q->max_cols, &q->V, a->n * q->max_cols, &q->W, a->n * q->max_cols, &q->Q));
  PetscCall(PetscMalloc4(a->n, &q->r_prev, a->n, &q->xt_prev, a->n, &q->r, q->max_cols, &q->col_step));
  PetscCall(PetscCalloc3(q->max_cols * q->max_cols, &q->R, q->max_cols, &q->rhs, q->max_cols, &q->c));
  if (imvj) {
    PetscInt m = q->max_rank + q->max_cols; /* the update's size at most */

    PetscCall(PetscMalloc5(a->n * m, &q->U, a->n * m, &q->Phi, a->n * m, &q->T, m, &q->S, a->n, &q->e));
    /* gesvd needs 5 m at least; the work array also serves as a vector of m elsewhere */
    PetscCall(PetscBLASIntCast(8 * m, &q->lwork));
    PetscCall(PetscMalloc6(m * m, &q->K, m * q->max_cols, &q->Ca, m * q->max_cols, &q->Cb, m * m, &q->Uk, m * m, &q->VTk, q->lwork, &q->work));
  }
  a->data        = q;
  a->apply       = CplAccelApply_IQN;
  a->end_step    = CplAccelEndStep_IQN;
  a->destroy     = CplAccelDestroy_IQN;
  a->write_state = CplAccelWriteState_IQN;
  a->read_state  = CplAccelReadState_IQN;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelCreate_IQNILS(CplAccel a)
{
  PetscFunctionBeginUser;
  PetscCall(CplIQNCreate(a, PETSC_FALSE));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelCreate_IQNIMVJ(CplAccel a)
{
  PetscFunctionBeginUser;
  PetscCall(CplIQNCreate(a, PETSC_TRUE));
  PetscFunctionReturn(PETSC_SUCCESS);
}
