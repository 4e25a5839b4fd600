/* IQN-ILS: interface quasi-Newton with an inverse Jacobian from a least-squares model
 * (Degroote, Bathe & Vierendeels 2009).
 *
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
 * next one with fewer columns and three iterations instead of two). */
#include "coupler.h"
#include <math.h>

typedef struct {
  PetscInt max_cols, reuse, ncols, step;
  PetscReal filter;
  PetscReal *V, *W;   /* n x max_cols, column j at V + j n, newest at j = 0 */
  PetscInt *col_step; /* the step each column came from, counted over the steps that gave columns */
  PetscReal *r_prev, *xt_prev, *r, *Q, *R, *rhs, *c;
  PetscBool have_prev, added; /* added: this step gave a column */
  PetscBool keep_last;        /* the converged iteration's pair is a column too */
} CplIQNILS;

static PetscErrorCode CplIQNILSDeleteColumn(CplAccel a, CplIQNILS *q, PetscInt j)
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
static PetscErrorCode CplIQNILSAddPair(CplAccel a, CplIQNILS *q, PetscInt k, const PetscReal x[], const PetscReal xt[])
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

static PetscErrorCode CplAccelApply_IQNILS(CplAccel a, PetscInt k, PetscReal x[], const PetscReal xt[])
{
  CplIQNILS *q = (CplIQNILS *)a->data;
  PetscInt n   = a->n, m;

  PetscFunctionBeginUser;
  PetscCall(CplIQNILSAddPair(a, q, k, x, xt));

  /* QR of V by modified Gram-Schmidt with the filter */
  m = 0;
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
    if (norm0 == 0 || norm < q->filter * norm0) {
      PetscCall(CplIQNILSDeleteColumn(a, q, j));
      continue;
    }
    for (PetscInt i = 0; i < n; i++) qj[i] /= norm;
    q->R[m * q->max_cols + m] = norm;
    m++;
    j++;
  }

  if (!q->ncols) {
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
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelEndStep_IQNILS(CplAccel a, PetscInt k, const PetscReal x[], const PetscReal xt[])
{
  CplIQNILS *q = (CplIQNILS *)a->data;

  PetscFunctionBeginUser;
  /* the converged iteration's pair too, as preCICE does: the next steps' model then holds this step's
     last change (a step that converged at its second iteration gives its one column this way) */
  if (q->keep_last) PetscCall(CplIQNILSAddPair(a, q, k, x, xt));
  /* keep the columns of the last `reuse` steps that gave columns for the next one */
  if (q->added) {
    for (PetscInt j = q->ncols - 1; j >= 0; j--)
      if (q->col_step[j] <= q->step - q->reuse) PetscCall(CplIQNILSDeleteColumn(a, q, j));
    q->step++;
  }
  q->have_prev = PETSC_FALSE;
  q->added     = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelDestroy_IQNILS(CplAccel a)
{
  CplIQNILS *q = (CplIQNILS *)a->data;

  PetscFunctionBeginUser;
  PetscCall(PetscFree3(q->V, q->W, q->Q));
  PetscCall(PetscFree4(q->r_prev, q->xt_prev, q->r, q->col_step));
  PetscCall(PetscFree3(q->R, q->rhs, q->c));
  PetscCall(PetscFree(a->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The reused columns and their steps (continue_from): the continued run's first step has the model
   the uninterrupted run's would have. */
static PetscErrorCode CplAccelWriteState_IQNILS(CplAccel a, FsiState st)
{
  CplIQNILS *q = (CplIQNILS *)a->data;
  PetscReal info[3] = {(PetscReal)q->ncols, (PetscReal)q->step, (PetscReal)a->n}, *cs;

  PetscFunctionBeginUser;
  PetscCall(FsiStateWriteArray(st, "iqnils_info", 3, info));
  PetscCall(FsiStateWriteArray(st, "iqnils_V", q->ncols * a->n, q->V));
  PetscCall(FsiStateWriteArray(st, "iqnils_W", q->ncols * a->n, q->W));
  PetscCall(PetscMalloc1(q->ncols + 1, &cs));
  for (PetscInt j = 0; j < q->ncols; j++) cs[j] = (PetscReal)q->col_step[j];
  PetscCall(FsiStateWriteArray(st, "iqnils_column_steps", q->ncols, cs));
  PetscCall(PetscFree(cs));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelReadState_IQNILS(CplAccel a, FsiState st, const PetscInt vperm[])
{
  CplIQNILS *q = (CplIQNILS *)a->data;
  PetscReal info[3], *V, *W, *cs;
  PetscInt len, nc, n = a->n;

  PetscFunctionBeginUser;
  PetscCall(FsiStateGetArrayLength(st, "iqnils_info", &len));
  if (len != 3) PetscFunctionReturn(PETSC_SUCCESS); /* written with another acceleration: start afresh */
  PetscCall(FsiStateReadArray(st, "iqnils_info", 3, info));
  nc = (PetscInt)info[0];
  PetscCheck((PetscInt)info[2] == n, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "the coupler's state file has IQN-ILS columns of %" PetscInt_FMT " values, this run's interface needs %" PetscInt_FMT,
             (PetscInt)info[2], n);
  PetscCall(PetscMalloc3(nc * n + 1, &V, nc * n + 1, &W, nc + 1, &cs));
  PetscCall(FsiStateReadArray(st, "iqnils_V", nc * n, V));
  PetscCall(FsiStateReadArray(st, "iqnils_W", nc * n, W));
  PetscCall(FsiStateReadArray(st, "iqnils_column_steps", nc, cs));
  q->ncols = PetscMin(nc, q->max_cols);
  for (PetscInt j = 0; j < q->ncols; j++) {
    for (PetscInt i = 0; i < n; i++) {
      q->V[j * n + i] = V[j * n + vperm[i]];
      q->W[j * n + i] = W[j * n + vperm[i]];
    }
    q->col_step[j] = (PetscInt)cs[j];
  }
  q->step = (PetscInt)info[1];
  /* a smaller -cpl_accel_reuse than the run before's: drop what this run would no longer keep */
  for (PetscInt j = q->ncols - 1; j >= 0; j--)
    if (q->col_step[j] < q->step - q->reuse) PetscCall(CplIQNILSDeleteColumn(a, q, j));
  PetscCall(PetscFree3(V, W, cs));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelCreate_IQNILS(CplAccel a)
{
  CplIQNILS *q;
  const char *cf = FsiCaseFile() ? FsiCaseFile() : "the options";

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&q));
  q->max_cols = 50;
  q->reuse    = 8;
  q->filter   = 1e-3;
  q->keep_last = PETSC_FALSE;
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-cpl_accel_keep_last", &q->keep_last, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-cpl_accel_max_columns", &q->max_cols, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-cpl_accel_reuse", &q->reuse, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_accel_filter", &q->filter, NULL));
  PetscCheck(q->max_cols >= 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_max_columns = %" PetscInt_FMT " in %s must be at least 1", q->max_cols, cf);
  PetscCheck(q->reuse >= 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_reuse = %" PetscInt_FMT " in %s must not be negative", q->reuse, cf);
  PetscCheck(q->filter >= 0 && q->filter < 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_filter = %g in %s must lie in [0, 1)", (double)q->filter, cf);
  PetscCall(PetscMalloc3(a->n * q->max_cols, &q->V, a->n * q->max_cols, &q->W, a->n * q->max_cols, &q->Q));
  PetscCall(PetscMalloc4(a->n, &q->r_prev, a->n, &q->xt_prev, a->n, &q->r, q->max_cols, &q->col_step));
  PetscCall(PetscCalloc3(q->max_cols * q->max_cols, &q->R, q->max_cols, &q->rhs, q->max_cols, &q->c));
  a->data     = q;
  a->apply    = CplAccelApply_IQNILS;
  a->end_step = CplAccelEndStep_IQNILS;
  a->destroy  = CplAccelDestroy_IQNILS;
  a->write_state = CplAccelWriteState_IQNILS;
  a->read_state  = CplAccelReadState_IQNILS;
  PetscFunctionReturn(PETSC_SUCCESS);
}
