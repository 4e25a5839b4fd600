/* The coupling scheme: the time loop and serial Dirichlet-Neumann block iterations.
 *
 *   BEGIN_STEP(n, t_n, dt) to all components
 *   x_0 = predictor from the accepted values of earlier steps
 *   k = 0, 1, ...: the flow side (meshmotion, fluid) solves with x_k and writes the force f_k,
 *                  the solid solves with f_k and writes x~_k;
 *                  converged when every exchanged field's change is below its tolerance
 *                  (at k = 0 with -cpl_first_iteration residual: the solid's fields alone),
 *                  otherwise x_{k+1} = acceleration(x_k, x~_k)
 *   ACCEPT to all; CSV row and a progress line.
 * The accelerated data x are the fields the solid writes (the displacement, or the tube's area). */
#include "coupler.h"
#include "fsioutput.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

typedef enum { CPL_PREDICTOR_CONSTANT, CPL_PREDICTOR_LINEAR, CPL_PREDICTOR_QUADRATIC } CplPredictor;
static const char *const CplPredictorNames[] = {"constant",     "linear",         "quadratic",
                                                "CplPredictor", "CPL_PREDICTOR_", NULL};

/* How the first block iteration of a step is judged (-cpl_first_iteration).
   all: every field, as at later iterations (preCICE's way). A field the flow side writes (the force)
        is then measured against the last step's value: its change over the step, the change of
        load, not an iteration error, so a step takes two iterations unless the load stands still.
   residual: the solid's fields alone, whose measure is the residual |x~_0 - x_0| / |x~_0| of the
        interface's fixed point (the wall's displacement under the flow's force against the
        displacement the flow solved with: the interface equations' own residual); the other fields
        count from the second iteration on, where their change is the iteration's. A step whose
        predicted displacement the wall confirms to rtol takes one block iteration. */
typedef enum { CPL_FIRST_ALL, CPL_FIRST_RESIDUAL } CplFirstIteration;
static const char *const CplFirstIterationNames[] = {"all", "residual", "CplFirstIteration", "CPL_FIRST_", NULL};

static struct {
  CplExchange ex;
  double accel_seconds, exchange_seconds;
  PetscLogEvent ev_accel, ev_iterate;
  PetscInt steps_done, its_total, its_max; /* its_*: over the history a continued run carries (coupling.csv) */
  PetscInt steps_before;                  /* the steps of that history before this run */
  double t0, loop_wall0, loop_cpu0, step1_wall0; /* step1_wall0: when step 0 ended */
  double loop_wall1, loop_cpu1;                  /* when the time loop ended (0: still running) */
  char accel[64];
  PetscBool active;
} cpl;

static void CplSummaryExtra(char buf[], size_t len)
{
  /* the loop's end: when it ended, or now (a run that fails inside it) */
  const double w1 = cpl.loop_wall1 > 0 ? cpl.loop_wall1 : MPI_Wtime();
  const double c1 = cpl.loop_wall1 > 0 ? cpl.loop_cpu1 : FsiCPUSeconds();

  snprintf(
      buf, len,
      "  \"coupler_accel_seconds\": %.6g,\n  \"coupler_exchange_seconds\": %.6g,\n  \"cpu_seconds_coupler\": %.6g,\n  "
      "\"loop_cpu_fraction_coupler\": %.6g,\n  \"coupling_iterations_mean\": %.6g,\n  \"coupling_iterations_max\": "
      "%" PetscInt_FMT ",\n  \"coupling_iterations_total\": %" PetscInt_FMT ",\n  \"accel_type\": \"%s\",\n  "
      "\"loop_wall_seconds_coupler\": %.6g,\n  \"loop_wait_seconds_coupler\": %.6g",
      cpl.accel_seconds, cpl.exchange_seconds, FsiCPUSeconds(),
      cpl.loop_wall0 > 0 ? (c1 - cpl.loop_cpu0) / PetscMax(w1 - cpl.loop_wall0, 1e-9) : 0.0,
      cpl.steps_before + cpl.steps_done ? (double)cpl.its_total / (double)(cpl.steps_before + cpl.steps_done) : 0.0, cpl.its_max, cpl.its_total, cpl.accel,
      cpl.loop_wall0 > 0 ? w1 - cpl.loop_wall0 : 0.0, cpl.ex.wait_seconds);
}

/* The run is failing (an error here, an abort from a component, or a signal): summary.json says so. */
static void CplAbortHook(const char *reason, int sig, void *ctx)
{
  char extra[1024];
  if (!cpl.active || !cpl.ex.outdir[0]) return;
  cpl.active = PETSC_FALSE;
  CplSummaryExtra(extra, sizeof extra);
  (void)FsiWriteSummaryJSON(cpl.ex.outdir, "failed", reason, cpl.steps_done, MPI_Wtime() - cpl.t0, extra);
}

static FsiCommandMsg CplCommandMsg(FsiCommand command, PetscInt step, PetscReal t, PetscReal dt, PetscInt k)
{
  FsiCommandMsg cmd;

  memset(&cmd, 0, sizeof cmd);
  cmd.command   = command;
  cmd.step      = (int)step;
  cmd.time      = t;
  cmd.dt        = dt;
  cmd.iteration = (int)k;
  return cmd;
}

static PetscErrorCode CplBroadcast(FsiCommand command, PetscInt step, PetscReal t, PetscReal dt, PetscInt k)
{
  FsiCommandMsg cmd = CplCommandMsg(command, step, t, dt, k);

  PetscFunctionBeginUser;
  for (int r = 1; r < FSI_NUM_ROLES; r++)
    if (cpl.ex.comp[r].present) PetscCall(CplExchangeSendCommand(&cpl.ex, (FsiRole)r, &cmd));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* One block iteration: the flow side with x_k, then the solid with its force. */
static PetscErrorCode CplIterate(PetscInt step, PetscReal t, PetscReal dt, PetscInt k)
{
  static const FsiRole order[] = {FSI_ROLE_MESHMOTION, FSI_ROLE_FLUID};
  FsiCommandMsg cmd            = CplCommandMsg(FSI_CMD_ITERATE, step, t, dt, k);
  char what[64];

  PetscFunctionBeginUser;
  snprintf(what, sizeof what, "iteration %" PetscInt_FMT, k);
  for (int i = 0; i < 2; i++)
    if (cpl.ex.comp[order[i]].present) PetscCall(CplExchangeSendCommand(&cpl.ex, order[i], &cmd));
  for (int i = 0; i < 2; i++)
    if (cpl.ex.comp[order[i]].present) PetscCall(CplExchangeReceiveWritten(&cpl.ex, order[i], what));
  PetscCall(CplExchangeSendCommand(&cpl.ex, FSI_ROLE_SOLID, &cmd));
  PetscCall(CplExchangeReceiveWritten(&cpl.ex, FSI_ROLE_SOLID, what));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The coupler's state file (common/fsistate.h): the canonical nodes' ids, the predictor's history
   (the converged interface data of the last three steps, newest first) and the acceleration's. */
static PetscErrorCode CplWriteState(const char path[], PetscReal t, PetscInt steps, CplAccel acc, PetscInt n,
                                    PetscReal *hist[3], PetscInt nhist)
{
  CplExchange *ex = &cpl.ex;
  FsiState st;
  PetscReal *buf, levels = (PetscReal)nhist;

  PetscFunctionBeginUser;
  PetscCall(FsiStateCreate(PETSC_COMM_SELF, path, t, steps, &st));
  PetscCall(PetscMalloc1(3 * n + ex->N + 1, &buf));
  for (PetscInt i = 0; i < ex->N; i++) buf[i] = (PetscReal)ex->gids[i];
  PetscCall(FsiStateWriteArray(st, "interface_gids", ex->N, buf));
  for (PetscInt l = 0; l < 3; l++) PetscCall(PetscArraycpy(buf + l * n, hist[l], n));
  PetscCall(FsiStateWriteArray(st, "predictor", 3 * n, buf));
  PetscCall(FsiStateWriteArray(st, "predictor_levels", 1, &levels));
  for (int g = 0; g < ex->nfields; g++) { /* the last accepted force: the continued first iteration's reference */
    char name[FSI_NAME_LEN + 8];
    if (ex->fields[g].accelerated) continue;
    snprintf(name, sizeof name, "field_%s", ex->fields[g].name);
    PetscCall(FsiStateWriteArray(st, name, ex->N * ex->fields[g].ncomp, ex->fields[g].values));
  }
  PetscCall(CplAccelWriteState(acc, st));
  PetscCall(FsiStateCommit(&st));
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(PETSC_SUCCESS);
}

typedef struct {
  long long gid;
  PetscInt index;
} CplGidIndex;

static int CplCompareGid(const void *a, const void *b)
{
  long long x = ((const CplGidIndex *)a)->gid, y = ((const CplGidIndex *)b)->gid;
  return x < y ? -1 : (x > y ? 1 : 0);
}

/* hist[0] stays the solid's initial values (its state file's interface displacement); the older
   levels and the acceleration's columns come from the file, mapped to this run's node order. */
static PetscErrorCode CplReadState(const char path[], CplAccel acc, PetscInt n, PetscReal *hist[3], PetscInt *nhist)
{
  CplExchange *ex = &cpl.ex;
  FsiState st;
  PetscInt len, *nodeperm, *vperm, o = 0;
  PetscReal *buf, levels;
  CplGidIndex *file;

  PetscFunctionBeginUser;
  PetscCall(FsiStateOpen(PETSC_COMM_SELF, path, &st));
  PetscCall(FsiStateGetArrayLength(st, "interface_gids", &len));
  PetscCheck(len == ex->N, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "state file %s: its interface has %" PetscInt_FMT " nodes, this run's %" PetscInt_FMT " (a state of another case?)", path, len,
             ex->N);
  PetscCall(PetscMalloc4(3 * n + ex->N + 1, &buf, ex->N + 1, &file, ex->N + 1, &nodeperm, n + 1, &vperm));
  PetscCall(FsiStateReadArray(st, "interface_gids", ex->N, buf));
  for (PetscInt i = 0; i < ex->N; i++) {
    file[i].gid   = (long long)buf[i];
    file[i].index = i;
  }
  qsort(file, (size_t)ex->N, sizeof *file, CplCompareGid);
  for (PetscInt i = 0; i < ex->N; i++) {
    CplGidIndex key = {ex->gids[i], 0}, *hit = bsearch(&key, file, (size_t)ex->N, sizeof *file, CplCompareGid);
    PetscCheck(hit, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED, "state file %s: interface node %lld of this run is not in it (a state of another mesh?)", path, ex->gids[i]);
    nodeperm[i] = hit->index;
  }
  for (int g = 0; g < ex->nfields; g++) {
    CplField *f = &ex->fields[g];
    if (!f->accelerated) continue;
    for (PetscInt i = 0; i < ex->N; i++)
      for (PetscInt d = 0; d < f->ncomp; d++) vperm[o + f->ncomp * i + d] = o + f->ncomp * nodeperm[i] + d;
    o += ex->N * f->ncomp;
  }
  PetscCall(FsiStateReadArray(st, "predictor_levels", 1, &levels));
  PetscCall(FsiStateReadArray(st, "predictor", 3 * n, buf));
  for (PetscInt l = 1; l < 3; l++)
    for (PetscInt i = 0; i < n; i++) hist[l][i] = buf[l * n + vperm[i]];
  *nhist = PetscMax(1, PetscMin(3, (PetscInt)levels));
  for (int g = 0; g < ex->nfields; g++) {
    CplField *f = &ex->fields[g];
    char name[FSI_NAME_LEN + 8];
    PetscReal *v;
    if (f->accelerated) continue;
    snprintf(name, sizeof name, "field_%s", f->name);
    PetscCall(FsiStateGetArrayLength(st, name, &len));
    if (len != ex->N * f->ncomp) continue;
    PetscCall(PetscMalloc1(len + 1, &v));
    PetscCall(FsiStateReadArray(st, name, len, v));
    for (PetscInt i = 0; i < ex->N; i++)
      for (PetscInt d = 0; d < f->ncomp; d++) f->values[f->ncomp * i + d] = v[f->ncomp * nodeperm[i] + d];
    PetscCall(PetscFree(v));
  }
  PetscCall(CplAccelReadState(acc, st, vperm));
  PetscCall(FsiStateClose(&st));
  PetscCall(PetscFree4(buf, file, nodeperm, vperm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplRun(void)
{
  CplExchange *ex = &cpl.ex;
  CplAccel acc;
  PetscReal dt = 0, t0 = 0, rtol = 1e-5, atol = 0;
  PetscInt nsteps = 0, max_its = 50, min_its = 1, n = 0;
  PetscBool set, quiet = PETSC_FALSE;
  CplPredictor predictor = CPL_PREDICTOR_LINEAR;
  CplFirstIteration first = CPL_FIRST_ALL;
  PetscReal *x, *xt, *hist[3];
  PetscInt nhist = 0, checkpoint;
  PetscBool due;
  PetscBool cont;
  char state_path[PETSC_MAX_PATH_LEN + 32];
  FsiCsv csv;
  char path[PETSC_MAX_PATH_LEN + 32], *components_json, extra[1024], *all_json;
  const char *cf = FsiCaseFile() ? FsiCaseFile() : "the case";

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(ex, sizeof *ex));
  {
    PetscClassId cid;
    PetscCall(PetscClassIdRegister("Coupler", &cid));
    /* -log_view: where the coupler's time goes (an iteration's exchange includes waiting for the
       components; the acceleration is the coupler's own work) */
    PetscCall(PetscLogEventRegister("CplIterate", cid, &cpl.ev_iterate));
    PetscCall(PetscLogEventRegister("CplAccelApply", cid, &cpl.ev_accel));
  }
  cpl.t0 = MPI_Wtime();
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_dt", &dt, &set));
  PetscCheck(set, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "the time step is missing: key time: {dt: ...} in %s", cf);
  PetscCheck(dt > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "time_dt = %g in %s: the time step must be positive",
             (double)dt, cf);
  PetscCall(FsiGetStartTime(&t0, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-time_steps", &nsteps, &set));
  PetscCheck(set, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "the number of steps is missing: key time: {steps: ...} in %s",
             cf);
  PetscCheck(nsteps >= 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "time_steps = %" PetscInt_FMT " in %s must not be negative", nsteps, cf);
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-cpl_max_iterations", &max_its, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-cpl_min_iterations", &min_its, NULL));
  PetscCheck(max_its >= 1 && min_its >= 1 && min_its <= max_its, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_min_iterations = %" PetscInt_FMT " (%s) and cpl_max_iterations = %" PetscInt_FMT
             " (%s): need 1 <= min <= max",
             min_its, FsiOptionOrigin("cpl_min_iterations"), max_its, FsiOptionOrigin("cpl_max_iterations"));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_rtol", &rtol, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_atol", &atol, NULL));
  PetscCheck(rtol >= 0 && atol >= 0 && (rtol > 0 || atol > 0), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_rtol = %g (%s) and cpl_atol = %g: neither may be negative, and at least one must be positive",
             (double)rtol, FsiOptionOrigin("cpl_rtol"), (double)atol);
  PetscCall(PetscOptionsGetEnum(NULL, NULL, "-cpl_predictor", CplPredictorNames, (PetscEnum *)&predictor, NULL));
  PetscCall(PetscOptionsGetEnum(NULL, NULL, "-cpl_first_iteration", CplFirstIterationNames, (PetscEnum *)&first, NULL));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-cpl_quiet", &quiet, NULL));
  PetscCall(FsiGetOutputDir(ex->outdir, sizeof ex->outdir));
  cpl.active = PETSC_TRUE;
  FsiSetAbortHook(CplAbortHook, NULL);

  PetscCall(CplExchangeSetUp(ex));
  for (int g = 0; g < ex->nfields; g++) {
    CplField *f = &ex->fields[g];
    char key[128];
    f->rtol = rtol;
    f->atol = atol;
    snprintf(key, sizeof key, "-cpl_%s_rtol", f->name);
    PetscCall(PetscOptionsGetReal(NULL, NULL, key, &f->rtol, NULL));
    snprintf(key, sizeof key, "-cpl_%s_atol", f->name);
    PetscCall(PetscOptionsGetReal(NULL, NULL, key, &f->atol, NULL));
    /* a field whose two tolerances are both zero could never be judged converged: every step would run
       to max_iterations and fail with a message that hides why */
    PetscCheck(f->rtol >= 0 && f->atol >= 0 && (f->rtol > 0 || f->atol > 0), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "field '%s': rtol = %g and atol = %g (keys cpl_%s_rtol and cpl_%s_atol, or cpl_rtol and cpl_atol; %s): "
               "neither may be negative, and at least one must be positive",
               f->name, (double)f->rtol, (double)f->atol, f->name, f->name, cf);
    if (f->accelerated) n += ex->N * f->ncomp;
  }
  PetscCall(CplAccelCreate(n, &acc));
  PetscCall(PetscStrncpy(cpl.accel, acc->type, sizeof cpl.accel));
  PetscCall(FsiCheckOptionsLeft("cpl_"));
  PetscCall(PetscCalloc5(n, &x, n, &xt, n, &hist[0], n, &hist[1], n, &hist[2])); /* zero: the state file holds all three levels */

  snprintf(path, sizeof path, "%s/coupling.csv", ex->outdir);
  {
    char names[2 * FSI_MAX_FIELDS][FSI_NAME_LEN + 16];
    const char *cols[3 + 2 * FSI_MAX_FIELDS + 1];
    PetscInt nc = 0, nbefore;
    PetscReal sum, max;
    cols[nc++] = "step";
    cols[nc++] = "time";
    cols[nc++] = "iterations";
    for (int g = 0; g < ex->nfields; g++) {
      snprintf(names[2 * g], sizeof names[0], "%s_residual_rel", ex->fields[g].name);
      snprintf(names[2 * g + 1], sizeof names[0], "%s_residual_abs", ex->fields[g].name);
      cols[nc++] = names[2 * g];
      cols[nc++] = names[2 * g + 1];
    }
    cols[nc++] = "wall_step_s";
    PetscCall(FsiCsvCreate(PETSC_COMM_SELF, path, nc, cols, &csv));
    PetscCall(FsiCsvGetCarried(csv, "iterations", &nbefore, &max, &sum)); /* a continued run's figures are over the whole history */
    cpl.steps_before = nbefore;
    cpl.its_total    = (PetscInt)sum;
    cpl.its_max      = (PetscInt)max;
  }
  if (!quiet)
    PetscCall(PetscPrintf(PETSC_COMM_SELF,
                          "coupler: %" PetscInt_FMT " steps of %g s, %" PetscInt_FMT
                          " interface nodes, acceleration %s, tolerance %g; output in %s\n",
                          nsteps, (double)dt, ex->N, acc->type, (double)rtol, ex->outdir));

  /* the accepted interface data of step -1 are the solid's initial values */
  {
    PetscInt o = 0;
    for (int g = 0; g < ex->nfields; g++)
      if (ex->fields[g].accelerated) {
        PetscCall(PetscArraycpy(hist[0] + o, ex->fields[g].values, ex->N * ex->fields[g].ncomp));
        o += ex->N * ex->fields[g].ncomp;
      }
    nhist = 1;
  }

  PetscCall(FsiGetCheckpointInterval(&checkpoint)); /* a bad value stops the set-up; FsiCheckpointDue says when */
  snprintf(state_path, sizeof state_path, "%s/coupler-state.h5", ex->outdir);
  PetscCall(FsiGetContinueState(FSI_ROLE_COUPLER, path, sizeof path, &cont));
  if (cont) PetscCall(CplReadState(path, acc, n, hist, &nhist));

  cpl.loop_wall0 = MPI_Wtime();
  cpl.loop_cpu0  = FsiCPUSeconds();
  ex->timing     = PETSC_TRUE;
  for (PetscInt step = 0; step < nsteps; step++) {
    PetscReal t = t0 + (PetscReal)step * dt;
    double ts   = MPI_Wtime();
    PetscInt k, used = PetscMin(nhist, (PetscInt)predictor + 1);
    PetscBool converged = PETSC_FALSE;

    FsiSetCurrentStep(step);
    PetscCall(CplBroadcast(FSI_CMD_BEGIN_STEP, step, t, dt, 0));
    for (PetscInt i = 0; i < n; i++) {
      if (used == 1)
        x[i] = hist[0][i];
      else if (used == 2)
        x[i] = 2 * hist[0][i] - hist[1][i];
      else
        x[i] = 3 * hist[0][i] - 3 * hist[1][i] + hist[2][i];
    }
    for (k = 0; k < max_its; k++) {
      PetscInt o = 0;
      for (int g = 0; g < ex->nfields; g++)
        if (ex->fields[g].accelerated) {
          PetscCall(PetscArraycpy(ex->fields[g].values, x + o, ex->N * ex->fields[g].ncomp));
          o += ex->N * ex->fields[g].ncomp;
        }
      {
        double t1 = MPI_Wtime();
        PetscCall(PetscLogEventBegin(cpl.ev_iterate, 0, 0, 0, 0));
        PetscCall(CplIterate(step, t, dt, k));
        PetscCall(PetscLogEventEnd(cpl.ev_iterate, 0, 0, 0, 0));
        cpl.exchange_seconds += MPI_Wtime() - t1;
      }
      converged = PETSC_TRUE;
      o         = 0;
      for (int g = 0; g < ex->nfields; g++) {
        CplField *f  = &ex->fields[g];
        PetscReal d2 = 0, v2 = 0;
        for (PetscInt i = 0; i < ex->N * f->ncomp; i++) {
          d2 += PetscSqr(f->values[i] - f->prev[i]);
          v2 += PetscSqr(f->values[i]);
        }
        f->res_abs = PetscSqrtReal(d2);
        f->res_rel = v2 > 0 ? PetscSqrtReal(d2 / v2) : (d2 > 0 ? PETSC_INFINITY : 0);
        if ((k > 0 || first == CPL_FIRST_ALL || f->accelerated) && /* CplFirstIteration */
            !((f->rtol > 0 && f->res_rel < f->rtol) || (f->atol > 0 && f->res_abs < f->atol)))
          converged = PETSC_FALSE;
        if (f->accelerated) {
          PetscCall(PetscArraycpy(xt + o, f->values, ex->N * f->ncomp));
          o += ex->N * f->ncomp;
        }
      }
      if (converged && k + 1 >= min_its) break;
      if (k + 1 == max_its) break;
      {
        double t1 = MPI_Wtime();
        PetscCall(PetscLogEventBegin(cpl.ev_accel, 0, 0, 0, 0));
        PetscCall(CplAccelApply(acc, k, x, xt));
        PetscCall(PetscLogEventEnd(cpl.ev_accel, 0, 0, 0, 0));
        cpl.accel_seconds += MPI_Wtime() - t1;
      }
      for (PetscInt i = 0; i < n; i++)
        PetscCheck(isfinite((double)x[i]), PETSC_COMM_SELF, PETSC_ERR_FP,
                   "the %s acceleration produced a non-finite interface value at iteration %" PetscInt_FMT
                   ": the block iterations diverge",
                   acc->type, k);
    }
    if (!converged) {
      char res[1024] = "";
      for (int g = 0; g < ex->nfields; g++) {
        size_t l = strlen(res);
        snprintf(res + l, sizeof res - l, "%s%s %.3g (rtol %g) / %.3g (atol %g)", g ? ", " : "", ex->fields[g].name,
                 (double)ex->fields[g].res_rel, (double)ex->fields[g].rtol, (double)ex->fields[g].res_abs,
                 (double)ex->fields[g].atol);
      }
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
              "the block iterations did not converge in %" PetscInt_FMT
              " iterations with acceleration %s at t = %g s (residuals relative / absolute: %s)",
              max_its, acc->type, (double)(t + dt), res);
    }
    {
      double t1 = MPI_Wtime();
      PetscCall(PetscLogEventBegin(cpl.ev_accel, 0, 0, 0, 0));
      PetscCall(CplAccelEndStep(acc, PetscMin(k, max_its - 1), x, xt)); /* the converged iteration's pair; IQN-IMVJ's update */
      PetscCall(PetscLogEventEnd(cpl.ev_accel, 0, 0, 0, 0));
      cpl.accel_seconds += MPI_Wtime() - t1;
    }
    k = PetscMin(k + 1, max_its);
    PetscCall(CplBroadcast(FSI_CMD_ACCEPT, step, t, dt, k));
    /* history for the predictor: the solid's output of the converged iteration */
    {
      PetscReal *tmp = hist[2];
      hist[2]        = hist[1];
      hist[1]        = hist[0];
      hist[0]        = tmp;
      PetscCall(PetscArraycpy(hist[0], xt, n));
      nhist = PetscMin(nhist + 1, 3);
    }
    cpl.steps_done = step + 1;
    cpl.its_total += k;
    cpl.its_max = PetscMax(cpl.its_max, k);
    {
      /* time left from the steps after the first: the first carries the components' first
         assemblies and factorisations */
      double now = MPI_Wtime(), wall = now - ts, left;
      if (step == 0) cpl.step1_wall0 = now;
      left = (step == 0 ? wall : (now - cpl.step1_wall0) / (double)step) * (double)(nsteps - step - 1);
      char a[32], b[32], res[256] = "", run[64] = "";
      long long before;
      const char *from;
      if (FsiContinueHistoryKnown(&before, &from)) /* a continued run: where it is in the whole run */
        snprintf(run, sizeof run, " (%lld/%lld of the run)", before + (long long)step + 1, before + (long long)nsteps);
      {
        PetscReal row[3 + 2 * FSI_MAX_FIELDS + 1];
        PetscInt  nc = 0;
        row[nc++] = (PetscReal)step;
        row[nc++] = t + dt;
        row[nc++] = (PetscReal)k;
        for (int g = 0; g < ex->nfields; g++) {
          size_t l = strlen(res);
          row[nc++] = ex->fields[g].res_rel;
          row[nc++] = ex->fields[g].res_abs;
          /* a field not judged at a first iteration (first_iteration residual: the force's change is then
             the step's change of load) says so, so that a step ended after one iteration does not look unconverged */
          PetscBool unjudged = k == 1 && first == CPL_FIRST_RESIDUAL && !ex->fields[g].accelerated ? PETSC_TRUE : PETSC_FALSE;
          snprintf(res + l, sizeof res - l, " %s %.2e%s", ex->fields[g].name, (double)ex->fields[g].res_rel, unjudged ? " (the step's load change)" : "");
        }
        row[nc++] = wall;
        PetscCall(FsiCsvWriteRow(csv, row));
      }
      FsiFormatSeconds(wall, a, sizeof a);
      FsiFormatSeconds(left, b, sizeof b);
      if (!quiet)
        PetscCall(PetscPrintf(PETSC_COMM_SELF,
                              "coupler: step %" PetscInt_FMT "/%" PetscInt_FMT " t = %.6g s%s  iterations %2" PetscInt_FMT
                              "  residual%s  %s/step, %s left\n",
                              step + 1, nsteps, (double)(t + dt), run, k, res, a, b));
    }
    /* after the step's row, as every component: a state file's step has its rows in the CSV files */
    PetscCall(FsiCheckpointDue(step + 1, &due));
    if (due) PetscCall(CplWriteState(state_path, t + dt, step + 1, acc, n, hist, nhist));
  }
  PetscCall(FsiCsvDestroy(&csv));
  PetscCall(FsiCheckpointDue(nsteps, &due));
  if (nsteps > 0 && !due) PetscCall(CplWriteState(state_path, t0 + nsteps * dt, nsteps, acc, n, hist, nhist)); /* unless the last step wrote it */
  ex->timing     = PETSC_FALSE;
  cpl.loop_wall1 = MPI_Wtime();
  cpl.loop_cpu1  = FsiCPUSeconds();
  FsiSetCurrentStep(FSI_STEP_END); /* an error from here on is "at the end of the run" */
  PetscCall(CplBroadcast(FSI_CMD_FINISH, nsteps, t0 + nsteps * dt, dt, 0)); /* the end time */
  PetscCall(CplExchangeReceiveSummaries(ex, &components_json));
  CplSummaryExtra(extra, sizeof extra);
  {
    size_t l1 = strlen(extra), l2 = strlen(components_json);
    PetscCall(PetscMalloc1(l1 + l2 + 4, &all_json));
    snprintf(all_json, l1 + l2 + 4, "%s%s%s", extra, l2 ? ",\n" : "", components_json);
  }
  cpl.active = PETSC_FALSE;
  PetscCall(FsiWriteSummaryJSON(ex->outdir, "ok", NULL, nsteps, MPI_Wtime() - cpl.t0, all_json));
  if (!quiet) {
    char whole[64] = ""; /* a continued run's iteration figures are over the whole run (summary.json's) */
    if (cpl.steps_before > 0) snprintf(whole, sizeof whole, " (%" PetscInt_FMT " in the whole run)", cpl.steps_before + nsteps);
    PetscCall(PetscPrintf(PETSC_COMM_SELF,
                          "coupler: done, %" PetscInt_FMT " steps%s, %.3g coupling iterations per step%s (at most %" PetscInt_FMT "), %.3g s; summary in %s/summary.json\n",
                          nsteps, whole, cpl.steps_before + nsteps ? (double)cpl.its_total / (double)(cpl.steps_before + nsteps) : 0.0,
                          cpl.steps_before > 0 ? " over the whole run" : "", cpl.its_max, MPI_Wtime() - cpl.t0, ex->outdir));
  }
  PetscCall(PetscFree(all_json));
  PetscCall(PetscFree(components_json));
  PetscCall(PetscFree5(x, xt, hist[0], hist[1], hist[2]));
  PetscCall(CplAccelDestroy(&acc));
  FsiSetAbortHook(NULL, NULL); /* the hook tells the components through ex's communicators */
  PetscCall(CplExchangeDestroy(ex));
  PetscFunctionReturn(PETSC_SUCCESS);
}
