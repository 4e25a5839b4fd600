/* The fsi-meshmotion component: MeshMotion inside the adapter's loop.
 *
 * Coupled (elastic scene): the interface is the wall nodes this rank owns; each ITERATE reads the
 * field "displacement" (3 per node, the total wall displacement at t_{n+1}) from the coupler.
 * Without a coupler (prescribed scene, or alone): the wall displacement is the case's prescribed
 * motion at t_{n+1}. Either way the mesh displacement then goes to the fluid, if one runs, through
 * the mesh link (fsimeshlink.h).
 *
 * Output, in the case's output folder: meshmotion.csv (one row per accepted step: step, time, linear
 * iterations, minimum quality, minimum Jacobian and J/J_initial, inverted elements, largest
 * displacement, solve seconds), meshmotion/ (HDF5 + XDMF of the mesh displacement every
 * meshmotion_output_interval steps, 0: never; default 1), summary.json figures (below), and with
 * meshmotion_final_displacement: true the file meshmotion-final.csv (MeshMotionWriteDisplacementCSV). */
#include "meshmotion.h"
#include <fsistate.h>
#include "mmdriver.h"
#include <fsimeshlink.h>
#include <fsioutput.h>

static const char *const MMColumns[] = {"step", "time", "ksp_iterations", "min_quality", "min_quality_ratio", "min_jacobian", "min_jacobian_ratio", "inverted", "max_displacement", "solve_seconds"};

typedef struct {
  PetscReal min_quality, min_quality_ratio, min_jacobian, min_jacobian_ratio, max_displacement, solve_seconds;
  PetscInt solves, iterations, iterations_max, steps;
} MMTotals;

/* the mesh's extremes over the accepted steps (the rows of meshmotion.csv, which a continued run
   carries), not over a step's intermediate block iterations */
static void MMTotalsAccept(MMTotals *t, const MeshMotionStats *s)
{
  t->min_quality        = PetscMin(t->min_quality, s->min_quality);
  t->min_quality_ratio  = PetscMin(t->min_quality_ratio, s->min_quality_ratio);
  t->min_jacobian       = PetscMin(t->min_jacobian, s->min_jacobian);
  t->min_jacobian_ratio = PetscMin(t->min_jacobian_ratio, s->min_jacobian_ratio);
  t->max_displacement   = PetscMax(t->max_displacement, s->max_displacement);
}

/* the cost of every solve */
static void MMTotalsSolve(MMTotals *t, const MeshMotionStats *s)
{
  t->solve_seconds += s->solve_seconds;
  t->iterations += s->ksp_iterations;
  t->iterations_max = PetscMax(t->iterations_max, s->ksp_iterations);
  t->solves++;
}

static PetscErrorCode MMWriteRow(FsiCsv csv, const FsiStepInfo *s, const MeshMotionStats *st, PetscInt iterations)
{
  PetscReal row[10];

  PetscFunctionBeginUser;
  row[0] = (PetscReal)s->step; /* the coupler's numbering: step n ends at t_{n+1} */
  row[1] = s->time + s->dt;
  row[2] = (PetscReal)iterations;
  row[3] = st->min_quality;
  row[4] = st->min_quality_ratio;
  row[5] = st->min_jacobian;
  row[6] = st->min_jacobian_ratio;
  row[7] = (PetscReal)st->inverted;
  row[8] = st->max_displacement;
  row[9] = st->solve_seconds;
  PetscCall(FsiCsvWriteRow(csv, row));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionRun(void)
{
  MeshMotion mm;
  FsiParticipant p;
  PetscBool coupled, prescribed, final_dump = PETSC_FALSE, cont;
  PetscInt checkpoint;
  PetscBool due;
  PetscReal last_time = 0;
  char state[PETSC_MAX_PATH_LEN + 64];
  MPI_Comm fluid;
  DM dm;
  PetscInt nwall, output_interval = 1, step_iterations = 0;
  const PetscInt *gids;
  const PetscReal *xyz, *u;
  PetscReal *wall_d, chi;
  char outdir[PETSC_MAX_PATH_LEN], path[PETSC_MAX_PATH_LEN + 64];
  FsiCsv csv;
  FsiOutput out = NULL;
  PetscInt before = 0; /* a continued run: the history's steps before it */
  MMTotals tot  = {PETSC_MAX_REAL, PETSC_MAX_REAL, PETSC_MAX_REAL, PETSC_MAX_REAL, 0, 0, 0, 0, 0, 0};
  MeshMotionStats st, st0;
  FsiAction action;
  FsiStepInfo s;

  PetscFunctionBeginUser;
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &p));
  PetscCall(MeshMotionCreate(PETSC_COMM_WORLD, &mm));
  PetscCall(MeshMotionSetFromOptions(mm));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-meshmotion_output_interval", &output_interval, NULL));
  PetscCheck(output_interval >= 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "meshmotion_output_interval = %" PetscInt_FMT " in %s must not be negative", output_interval,
             FsiCaseFile() ? FsiCaseFile() : "the command line");
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-meshmotion_final_displacement", &final_dump, NULL));
  PetscCall(MeshMotionSetUp(mm));
  PetscCall(FsiGetContinueState(FSI_ROLE_MESHMOTION, path, sizeof path, &cont));
  if (cont) PetscCall(MeshMotionReadState(mm, path)); /* continue_from: the mesh where the run before left it */
  PetscCall(FsiGetCheckpointInterval(&checkpoint)); /* a bad value stops the set-up; FsiCheckpointDue says when */
  PetscCall(MeshMotionGetDM(mm, &dm));
  PetscCall(MeshMotionGetWallNodes(mm, &nwall, &gids, &xyz));
  PetscCall(MeshMotionHasPrescribedMotion(mm, &prescribed));
  PetscCall(FsiParticipantSetInterface(p, nwall, gids, xyz));
  PetscCall(FsiParticipantAddField(p, "displacement", 3, FSI_FIELD_READ));
  PetscCall(FsiParticipantSetUp(p));
  PetscCall(FsiParticipantIsCoupled(p, &coupled));
  PetscCheck(!coupled || !prescribed, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "meshmotion_motion_type is given in %s, but this scene has a coupler: the wall motion comes from the "
             "solid (drop the motion_ keys)",
             FsiCaseFile() ? FsiCaseFile() : "the case");
  PetscCheck(coupled || prescribed, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "fsi-meshmotion runs without a coupler and the case gives no wall motion: key meshmotion: {motion_type: "
             "sine | ramp, motion_radial: ..., motion_bend: ...} in %s",
             FsiCaseFile() ? FsiCaseFile() : "the case");
  PetscCall(FsiCheckOptionsLeft("meshmotion_"));
  PetscCall(FsiParticipantGetPeerComm(p, FSI_ROLE_FLUID, &fluid));
  if (fluid != MPI_COMM_NULL) PetscCall(FsiMeshLinkSendVertexIds(p, fluid, dm));

  PetscCall(FsiGetOutputDir(outdir, sizeof outdir));
  snprintf(path, sizeof path, "%s/meshmotion.csv", outdir);
  PetscCall(FsiCsvCreate(PETSC_COMM_WORLD, path, 10, MMColumns, &csv));
  { /* a continued run: the largest displacement is over the history meshmotion.csv carries */
    PetscInt nb;
    PetscBool cont;
    const char *mins[] = {"min_quality", "min_quality_ratio", "min_jacobian", "min_jacobian_ratio"};
    PetscReal  *v, *to[] = {&tot.min_quality, &tot.min_quality_ratio, &tot.min_jacobian, &tot.min_jacobian_ratio};
    PetscCall(FsiCsvGetCarried(csv, "max_displacement", &nb, &tot.max_displacement, NULL));
    PetscCall(FsiCsvGetCarriedRows(csv, 4, mins, &nb, &v)); /* and the mesh's quality (the carried part's at its accepted steps) */
    for (PetscInt r = 0; r < nb; r++)
      for (PetscInt k = 0; k < 4; k++)
        if (!PetscIsNanReal(v[4 * r + k])) *to[k] = PetscMin(*to[k], v[4 * r + k]);
    PetscCall(PetscFree(v));
    PetscCall(FsiGetContinueHistory(&cont, NULL, 0, NULL, &before)); /* its output steps are the history's */
  }
  snprintf(state, sizeof state, "%s/meshmotion-state.h5", outdir);
  if (output_interval > 0) {
    PetscMPIInt rank;
    snprintf(path, sizeof path, "%s/meshmotion", outdir);
    PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
    if (!rank) PetscCall(PetscMkdir(path));
    PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
    PetscCall(FsiOutputCreate(dm, path, "meshmotion", &out));
  }
  PetscCall(PetscMalloc1(3 * nwall, &wall_d));
  PetscCall(MeshMotionGetStats(mm, NULL, &st0));
  PetscCall(MeshMotionGetChi(mm, &chi));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "fsi-meshmotion: chi = %g, initial mesh: min quality %.4f, min Jacobian %.4g m^3\n",
                        (double)chi, (double)st0.min_quality, (double)st0.min_jacobian));

  PetscCall(FsiParticipantInitialize(p));
  for (;;) {
    PetscCall(FsiParticipantNextAction(p, &action, &s));
    if (action == FSI_ACTION_FINISH) break;
    if (action == FSI_ACTION_BEGIN_STEP) {
      PetscCall(MeshMotionBeginStep(mm));
      step_iterations = 0;
    } else if (action == FSI_ACTION_ITERATE) {
      if (coupled)
        PetscCall(FsiParticipantReadField(p, "displacement", wall_d));
      else
        PetscCall(MeshMotionPrescribedWall(mm, s.time + s.dt, wall_d));
      PetscCall(MeshMotionSolve(mm, wall_d));
      PetscCall(MeshMotionGetStats(mm, &st, NULL));
      step_iterations += st.ksp_iterations;
      MMTotalsSolve(&tot, &st);
      if (st.inverted) PetscCall(MMWriteRow(csv, &s, &st, step_iterations));
      PetscCall(MeshMotionCheckValid(mm));
      PetscCall(MeshMotionGetDisplacement(mm, &u));
      if (fluid != MPI_COMM_NULL) PetscCall(FsiMeshLinkSendDisplacement(p, fluid, dm, s.step, s.iteration, u));
    } else if (action == FSI_ACTION_ACCEPT) {
      PetscCall(MeshMotionAccept(mm));
      PetscCall(MeshMotionGetStats(mm, &st, NULL));
      PetscCall(MMWriteRow(csv, &s, &st, step_iterations));
      MMTotalsAccept(&tot, &st);
      tot.steps++;
      PetscCall(FsiCheckpointDue(tot.steps, &due));
      if (due) PetscCall(MeshMotionWriteState(mm, state, s.time + s.dt, tot.steps));
      last_time = s.time + s.dt;
      if (out && (before + s.step + 1) % output_interval == 0) {
        PetscCall(MeshMotionGetDisplacement(mm, &u));
        PetscCall(FsiOutputBeginStep(out, s.step + 1, s.time + s.dt));
        PetscCall(FsiOutputAddNodalField(out, "mesh_displacement", 3, u));
        PetscCall(FsiOutputEndStep(out));
      }
    }
  }
  PetscCall(FsiCheckpointDue(tot.steps, &due));
  if (tot.steps > 0 && !due) PetscCall(MeshMotionWriteState(mm, state, last_time, tot.steps)); /* unless the last step wrote it */
  if (final_dump) {
    snprintf(path, sizeof path, "%s/meshmotion-final.csv", outdir);
    PetscCall(MeshMotionWriteDisplacementCSV(mm, path));
  }
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_chi", chi));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_min_quality_initial", st0.min_quality));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_min_quality", tot.min_quality < PETSC_MAX_REAL ? tot.min_quality : st0.min_quality));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_min_quality_ratio", tot.min_quality_ratio < PETSC_MAX_REAL ? tot.min_quality_ratio : 1));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_min_jacobian_m3", tot.min_jacobian < PETSC_MAX_REAL ? tot.min_jacobian : st0.min_jacobian));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_min_jacobian_ratio", tot.min_jacobian_ratio < PETSC_MAX_REAL ? tot.min_jacobian_ratio : 1));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_max_displacement_m", tot.max_displacement));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_solves", (PetscReal)tot.solves));
  {
    PetscInt na;
    PetscCall(MeshMotionGetAssemblies(mm, &na));
    PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_assemblies", (PetscReal)na));
  }
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_ksp_iterations_mean",
                                     tot.solves ? (PetscReal)tot.iterations / tot.solves : 0));
  PetscCall(FsiParticipantSummaryAdd(p, "meshmotion_ksp_iterations_max", (PetscReal)tot.iterations_max));
  PetscCall(
      FsiParticipantSummaryAdd(p, "meshmotion_solve_seconds_mean", tot.solves ? tot.solve_seconds / tot.solves : 0));
  PetscCall(PetscFree(wall_d));
  PetscCall(FsiOutputDestroy(&out));
  PetscCall(FsiCsvDestroy(&csv));
  PetscCall(FsiParticipantDestroy(&p));
  PetscCall(MeshMotionDestroy(&mm));
  PetscFunctionReturn(PETSC_SUCCESS);
}
