static const char help[] =
    "tube1d-monolithic: the 1D elastic tube in one process, Newton on the fluid equations and the tube\n"
    "law together (the same discrete equations as tube1d-fluid + tube1d-solid): the reference\n"
    "solution of the coupled runs.\n"
    "Reads the same case keys: fluid: {...}, solid: {...}, time: {dt, steps}.\n"
    "Output: <output>/tube1d-monolithic.csv and tube1d-monolithic-fields.csv, summary.json.\n"
    "Usage: tube1d-monolithic CASE.yaml [-output DIR] [options]\n";

#include "tube1dcomponent.h"

static PetscErrorCode MonolithicRun(void)
{
  Tube1dParams par;
  FsiParticipant fp;
  Tube1dState old, cur;
  Tube1dCSV csv = {NULL, NULL};
  PetscBool coupled;
  PetscInt steps = 0, newton = 0, newton_max = 0;
  PetscReal pmax = PETSC_MIN_REAL, pmin = PETSC_MAX_REAL, amax = PETSC_MIN_REAL;
  char dir[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCall(Tube1dParamsSetDefaults(&par));
  PetscCall(Tube1dParamsSetFromOptions(PETSC_COMM_WORLD, &par));
  /* a participant without interface or fields: the framework's standalone time loop (time_dt,
     time_steps), progress lines and summary.json */
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &fp));
  PetscCall(FsiParticipantSetInterface(fp, 0, NULL, NULL));
  PetscCall(FsiParticipantSetUp(fp));
  PetscCall(FsiParticipantIsCoupled(fp, &coupled));
  PetscCheck(!coupled, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "tube1d-monolithic runs alone: start it without a coupler");
  PetscCall(FsiCheckOptionsLeft("fluid_"));
  PetscCall(FsiCheckOptionsLeft("solid_"));
  PetscCall(Tube1dStateCreate(&par, &old));
  PetscCall(Tube1dStateCreate(&par, &cur));
  PetscCall(FsiGetOutputDir(dir, sizeof dir));
  PetscCall(Tube1dCSVOpen(dir, "tube1d-monolithic", &csv));
  PetscCall(FsiParticipantInitialize(fp));
  Tube1dNewtonInfo newton_info = {0}; /* set by ITERATE, written by the ACCEPT of a later pass */
  for (;;) {
    FsiAction action;
    FsiStepInfo info;

    PetscCall(FsiParticipantNextAction(fp, &action, &info));
    if (action == FSI_ACTION_FINISH) break;
    if (action == FSI_ACTION_ITERATE) {
      PetscCall(Tube1dMonolithicStep(&par, &old, info.time + info.dt, info.dt, &cur, &newton_info));
      newton += newton_info.iterations;
      newton_max = PetscMax(newton_max, newton_info.iterations);
    }
    if (action == FSI_ACTION_ACCEPT) {
      steps++;
      PetscCall(Tube1dStateCopy(&cur, &old));
      PetscCall(Tube1dCSVWriteStep(&csv, &par, info.step, info.time + info.dt, &old, 1, newton_info.iterations));
      for (PetscInt i = 0; i < par.cells; i++) {
        pmax = PetscMax(pmax, old.p[i]);
        pmin = PetscMin(pmin, old.p[i]);
        amax = PetscMax(amax, old.a[i]);
      }
    }
  }
  PetscCall(Tube1dCSVClose(&csv));
  if (steps > 0) {
    PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_pressure_max", pmax));
    PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_pressure_min", pmin));
    PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_area_max", amax));
    PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_monolithic_newton_per_step_mean", (PetscReal)newton / steps));
    PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_monolithic_newton_per_step_max", (PetscReal)newton_max));
  }
  PetscCall(FsiParticipantDestroy(&fp));
  PetscCall(Tube1dStateDestroy(&old));
  PetscCall(Tube1dStateDestroy(&cur));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  ierr = FsiInitialize(&argc, &argv, FSI_ROLE_FLUID, "tube1d-monolithic", help);
  if (!ierr) ierr = MonolithicRun();
  if (ierr) FsiAbort(ierr);
  ierr = FsiFinalize();
  return ierr ? 1 : 0;
}
