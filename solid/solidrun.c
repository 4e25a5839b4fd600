/* fsi-solid's run as a component (common/fsiparticipant.h): alone in the job it runs its own time
 * loop (time_dt, time_steps) with a prescribed pressure; in an elastic scene it reads the interface
 * nodal forces and writes the interface displacement at every block iteration, writes its output and
 * its state file (continue_from) on accepted steps, and its figures to summary.json at the end. */
#include <fsiparticipant.h>
#include <fsistate.h>
#include "solid.h"
#include "solidverify.h"

/* A relative mesh path: from the case file's folder, or the working directory for one given on the
   command line (FsiResolvePath), as in every component. */
static PetscErrorCode SolidResolveMesh(FsiSolid s)
{
  char mesh[PETSC_MAX_PATH_LEN] = "", path[PETSC_MAX_PATH_LEN];
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-solid_mesh", mesh, sizeof mesh, &set));
  if (!set) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FsiResolvePath(mesh, path, sizeof path));
  PetscCall(FsiSolidSetMeshFile(s, path));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidRun(void)
{
  FsiSolid s;
  FsiSolidVerify v;
  FsiParticipant p;
  FsiAction action;
  FsiStepInfo info = {0, 0, 0, 0}, last = {0, 0, 0, 0};
  PetscBool coupled;
  PetscInt n, every, newton_total = 0, nsolves = 0, nfig, checkpoint, accepted = 0;
  PetscBool due;
  PetscBool cont;
  char state[PETSC_MAX_PATH_LEN + 32];
  const PetscInt *gids;
  const PetscReal *xyz;
  const char *const *keys;
  const PetscReal *values;
  PetscReal *force, *disp, tstart;
  char dir[PETSC_MAX_PATH_LEN];
  double t0;

  PetscFunctionBeginUser;
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &p)); /* first, so that a setup error reaches summary.json */
  PetscCall(FsiSolidCreate(PETSC_COMM_WORLD, &s));
  PetscCall(FsiSolidSetFromOptions(s));
  PetscCall(SolidResolveMesh(s));
  PetscCall(FsiSolidSetUp(s));
  PetscCall(FsiGetContinueState(FSI_ROLE_SOLID, state, sizeof state, &cont));
  if (cont) PetscCall(FsiSolidReadState(s, state)); /* continue_from: the wall as the run before left it */
  PetscCall(FsiSolidVerifyCreate(s, &v));
  PetscCall(FsiSolidGetInterface(s, &n, &gids, &xyz));
  PetscCall(PetscMalloc2(3 * n + 1, &force, 3 * n + 1, &disp));

  PetscCall(FsiParticipantSetInterface(p, n, gids, xyz));
  PetscCall(FsiParticipantAddField(p, "force", 3, FSI_FIELD_READ));
  PetscCall(FsiParticipantAddField(p, "displacement", 3, FSI_FIELD_WRITE));
  PetscCall(FsiParticipantSetUp(p));
  PetscCall(FsiParticipantIsCoupled(p, &coupled));
  PetscCall(FsiCheckOptionsLeft("solid_"));
  PetscCall(FsiGetOutputDir(dir, sizeof dir));
  PetscCall(FsiSolidOutputOpen(s, dir));
  PetscCall(FsiSolidGetOutputEvery(s, &every));
  PetscCall(FsiGetCheckpointInterval(&checkpoint)); /* a bad value stops the set-up; FsiCheckpointDue says when */
  PetscCall(PetscSNPrintf(state, sizeof state, "%s/solid-state.h5", dir));
  PetscCall(FsiSolidGetInterfaceDisplacement(s, disp));
  PetscCall(FsiParticipantWriteField(p, "displacement", disp));
  PetscCall(FsiParticipantInitialize(p));
  PetscCall(FsiGetStartTime(&tstart, NULL));
  if (every > 0) PetscCall(FsiSolidWriteOutput(s, 0, tstart, 0.0)); /* the initial state, at time_start */
  t0 = MPI_Wtime();
  for (;;) {
    PetscCall(FsiParticipantNextAction(p, &action, &info));
    if (action == FSI_ACTION_FINISH) break;
    if (action == FSI_ACTION_ITERATE) {
      if (coupled) {
        PetscCall(FsiParticipantReadField(p, "force", force));
        PetscCall(FsiSolidSetInterfaceForce(s, force));
      }
      PetscCall(FsiSolidSolveStep(s, info.time, info.dt));
      {
        FsiSolidStats st;
        PetscCall(FsiSolidGetStats(s, &st));
        newton_total += st.newton_iterations;
        nsolves++;
      }
      PetscCall(FsiSolidGetInterfaceDisplacement(s, disp));
      PetscCall(FsiParticipantWriteField(p, "displacement", disp));
      last = info;
    }
    if (action == FSI_ACTION_ACCEPT) {
      PetscCall(FsiSolidAcceptStep(s));
      PetscCall(FsiSolidVerifyStep(v, last.step, last.time + last.dt));
      PetscCall(FsiSolidWriteOutput(s, last.step + 1, last.time + last.dt, MPI_Wtime() - t0));
      accepted++;
      PetscCall(FsiCheckpointDue(accepted, &due));
      if (due) PetscCall(FsiSolidWriteState(s, state, last.time + last.dt));
    }
  }
  if (every <= 0) PetscCall(FsiSolidWriteOutput(s, -1, last.time + last.dt, 0));
  PetscCall(FsiCheckpointDue(accepted, &due));
  if (accepted > 0 && !due) PetscCall(FsiSolidWriteState(s, state, last.time + last.dt)); /* unless the last step wrote it */
  PetscCall(FsiSolidVerifyGetFigures(v, &nfig, &keys, &values));
  for (PetscInt k = 0; k < nfig; k++) PetscCall(FsiParticipantSummaryAdd(p, keys[k], values[k]));
  if (!accepted) { /* a continued run of no steps: the largest displacement of the history it carries */
    PetscReal before;
    PetscCall(FsiSolidGetHistoryMaxDisplacement(s, &before));
    if (before > 0) PetscCall(FsiParticipantSummaryAdd(p, "max_displacement_m", before));
  }
  PetscCall(
      FsiParticipantSummaryAdd(p, "solid_newton_iterations_mean", nsolves ? (PetscReal)newton_total / nsolves : 0));
  { /* the wall model, for a report that sets this wall beside another (tools/report: the seed's free wall) */
    PetscReal k;
    PetscBool pre;
    PetscCall(FsiSolidGetWallModel(s, &k, NULL, &pre));
    PetscCall(FsiParticipantSummaryAdd(p, "solid_support_stiffness_pa_m", k));
    PetscCall(FsiParticipantSummaryAdd(p, "solid_interface_prestress", pre ? 1.0 : 0.0));
  }
  PetscCall(FsiParticipantDestroy(&p));
  PetscCall(FsiSolidVerifyDestroy(&v));
  PetscCall(FsiSolidDestroy(&s));
  PetscCall(PetscFree2(force, disp));
  PetscFunctionReturn(PETSC_SUCCESS);
}
