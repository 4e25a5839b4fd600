/* Accelerations of the block iterations, chosen by name (-cpl_accel_type) from a registry: constant
 * under-relaxation and Aitken's dynamic relaxation here, IQN-ILS and IQN-IMVJ in cplaccel_iqn.c. */
#include "coupler.h"
#include <math.h>

static PetscFunctionList CplAccelList;
static PetscBool CplAccelRegistered;

static PetscErrorCode CplAccelFinalizePackage(void)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFunctionListDestroy(&CplAccelList));
  CplAccelRegistered = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelRegister(const char name[], PetscErrorCode (*create)(CplAccel))
{
  PetscFunctionBeginUser;
  PetscCall(PetscFunctionListAdd(&CplAccelList, name, create));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelRegisterAll(void)
{
  PetscFunctionBeginUser;
  if (CplAccelRegistered) PetscFunctionReturn(PETSC_SUCCESS);
  CplAccelRegistered = PETSC_TRUE;
  PetscCall(PetscRegisterFinalize(CplAccelFinalizePackage));
  PetscCall(CplAccelRegister("constant", CplAccelCreate_Constant));
  PetscCall(CplAccelRegister("aitken", CplAccelCreate_Aitken));
  PetscCall(CplAccelRegister("iqnils", CplAccelCreate_IQNILS));
  PetscCall(CplAccelRegister("iqnimvj", CplAccelCreate_IQNIMVJ));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelCreate(PetscInt n, CplAccel *acc)
{
  CplAccel a;
  PetscErrorCode (*create)(CplAccel) = NULL;
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(CplAccelRegisterAll());
  PetscCall(PetscNew(&a));
  a->n = n;
  PetscCall(PetscStrcpy(a->type, "iqnils"));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-cpl_accel_type", a->type, sizeof a->type, NULL));
  PetscCall(PetscFunctionListFind(CplAccelList, a->type, &create));
  PetscCheck(create, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_type = %s %s: no such acceleration (known: constant, aitken, iqnils, iqnimvj)", a->type,
             FsiOptionOrigin("cpl_accel_type"));
  a->relaxation = 0.1;
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_accel_relaxation", &a->relaxation, &set));
  PetscCheck(a->relaxation > 0 && a->relaxation <= 2, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_accel_relaxation = %g in %s: the relaxation factor must lie in (0, 2]", (double)a->relaxation,
             FsiCaseFile() ? FsiCaseFile() : "the options");
  /* the keys of every acceleration are known keys, whichever is chosen: a case file tuned for
     IQN-ILS still runs with -cpl_accel_type aitken */
  {
    static const char *const keys[] = {"-cpl_accel_max_columns", "-cpl_accel_reuse", "-cpl_accel_filter", "-cpl_accel_keep_last",
                                       "-cpl_accel_max_rank",    "-cpl_accel_truncation", NULL};
    for (int i = 0; keys[i]; i++) PetscCall(PetscOptionsHasName(NULL, NULL, keys[i], &set));
  }
  PetscCall((*create)(a));
  if (a->setup) PetscCall(a->setup(a));
  *acc = a;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelApply(CplAccel acc, PetscInt k, PetscReal x[], const PetscReal xt[])
{
  PetscFunctionBeginUser;
  PetscCall(acc->apply(acc, k, x, xt));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelEndStep(CplAccel acc, PetscInt k, const PetscReal x[], const PetscReal xt[])
{
  PetscFunctionBeginUser;
  if (acc->end_step) PetscCall(acc->end_step(acc, k, x, xt));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelWriteState(CplAccel acc, FsiState st)
{
  PetscFunctionBeginUser;
  if (acc->write_state) PetscCall(acc->write_state(acc, st));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelReadState(CplAccel acc, FsiState st, const PetscInt vperm[])
{
  PetscFunctionBeginUser;
  if (acc->read_state) PetscCall(acc->read_state(acc, st, vperm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelDestroy(CplAccel *acc)
{
  PetscFunctionBeginUser;
  if (!*acc) PetscFunctionReturn(PETSC_SUCCESS);
  if ((*acc)->destroy) PetscCall((*acc)->destroy(*acc));
  PetscCall(PetscFree(*acc));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ---- constant under-relaxation: x_{k+1} = x_k + omega (x~_k - x_k) ---------------------------- */
static PetscErrorCode CplAccelApply_Constant(CplAccel a, PetscInt k, PetscReal x[], const PetscReal xt[])
{
  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < a->n; i++) x[i] += a->relaxation * (xt[i] - x[i]);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelCreate_Constant(CplAccel a)
{
  PetscFunctionBeginUser;
  a->apply = CplAccelApply_Constant;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ---- Aitken (Irons-Tuck; Kuettler & Wall 2008):
   omega_k = -omega_{k-1} r_{k-1}.(r_k - r_{k-1}) / |r_k - r_{k-1}|^2,
   and at a step's first iteration |omega| is capped by the initial relaxation (as preCICE does). */
typedef struct {
  PetscReal *r_prev, omega;
} CplAitken;

static PetscErrorCode CplAccelApply_Aitken(CplAccel a, PetscInt k, PetscReal x[], const PetscReal xt[])
{
  CplAitken *ai = (CplAitken *)a->data;

  PetscFunctionBeginUser;
  if (k == 0) {
    /* a factor of 0 (num = 0 at the step before: the residual's change orthogonal to it) or not finite
       would keep x where it is at every later step, each then failing at max_iterations: restart it */
    if (ai->omega == 0 || !isfinite((double)ai->omega)) ai->omega = a->relaxation;
    ai->omega = PetscSign(ai->omega) * PetscMin(PetscAbsReal(ai->omega), a->relaxation);
  } else {
    PetscReal num = 0, den = 0;
    for (PetscInt i = 0; i < a->n; i++) {
      PetscReal r = xt[i] - x[i], dr = r - ai->r_prev[i];
      num += ai->r_prev[i] * dr;
      den += dr * dr;
    }
    if (den > 0 && num != 0) ai->omega = -ai->omega * num / den; /* else keep the last factor: a zero one is no update */
  }
  for (PetscInt i = 0; i < a->n; i++) {
    ai->r_prev[i] = xt[i] - x[i];
    x[i] += ai->omega * ai->r_prev[i];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelDestroy_Aitken(CplAccel a)
{
  CplAitken *ai = (CplAitken *)a->data;

  PetscFunctionBeginUser;
  PetscCall(PetscFree(ai->r_prev));
  PetscCall(PetscFree(a->data));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the last step's factor: the next step's first iteration starts from it (capped) */
static PetscErrorCode CplAccelWriteState_Aitken(CplAccel a, FsiState st)
{
  PetscFunctionBeginUser;
  PetscCall(FsiStateWriteArray(st, "aitken_omega", 1, &((CplAitken *)a->data)->omega));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplAccelReadState_Aitken(CplAccel a, FsiState st, const PetscInt vperm[])
{
  PetscInt n;

  PetscFunctionBeginUser;
  (void)vperm;
  PetscCall(FsiStateGetArrayLength(st, "aitken_omega", &n));
  if (n == 1) PetscCall(FsiStateReadArray(st, "aitken_omega", 1, &((CplAitken *)a->data)->omega));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplAccelCreate_Aitken(CplAccel a)
{
  CplAitken *ai;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&ai));
  PetscCall(PetscCalloc1(a->n, &ai->r_prev));
  ai->omega  = a->relaxation;
  a->data    = ai;
  a->write_state = CplAccelWriteState_Aitken;
  a->read_state  = CplAccelReadState_Aitken;
  a->apply   = CplAccelApply_Aitken;
  a->destroy = CplAccelDestroy_Aitken;
  PetscFunctionReturn(PETSC_SUCCESS);
}
