/* The tube wall as a component: reads "pressure", writes "area", the tube law node by node. Two
 * executables run this, one evaluating the law directly (tube1d-solid), one solving it by Newton
 * (tube1d-solid-newton): the same field names, so a case swaps them by naming the executable. */
#include "tube1dcomponent.h"

PetscErrorCode Tube1dSolidRun(PetscBool newton)
{
  Tube1dParams par;
  Tube1dDie die;
  FsiParticipant fp;
  PetscInt start, n, *gids, steps = 0, newton_max = 0;
  PetscReal *coords, *p, *a, amax = PETSC_MIN_REAL, amin = PETSC_MAX_REAL;
  PetscBool coupled;

  PetscFunctionBeginUser;
  PetscCall(Tube1dParamsSetDefaults(&par));
  PetscCall(Tube1dParamsSetFromOptions(PETSC_COMM_WORLD, &par));
  PetscCall(Tube1dDieSetFromOptions(PETSC_COMM_WORLD, "solid_", &die));
  PetscCall(Tube1dInterfaceCreate(PETSC_COMM_WORLD, &par, &start, &n, &gids, &coords));
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &fp));
  PetscCall(FsiParticipantSetInterface(fp, n, gids, coords));
  PetscCall(FsiParticipantAddField(fp, "pressure", 1, FSI_FIELD_READ));
  PetscCall(FsiParticipantAddField(fp, "area", 1, FSI_FIELD_WRITE));
  PetscCall(FsiParticipantSetUp(fp));
  PetscCall(FsiCheckOptionsLeft("solid_"));
  PetscCall(FsiParticipantIsCoupled(fp, &coupled));

  PetscCall(PetscMalloc2(n, &p, n, &a));
  for (PetscInt i = 0; i < n; i++) {
    p[i] = par.p0;
    a[i] = par.a0;
  }
  PetscCall(FsiParticipantWriteField(fp, "area", a));
  PetscCall(FsiParticipantInitialize(fp));
  for (;;) {
    FsiAction action;
    FsiStepInfo info;

    PetscCall(FsiParticipantNextAction(fp, &action, &info));
    if (action == FSI_ACTION_FINISH) break;
    if (action == FSI_ACTION_ITERATE) {
      if (info.iteration == 0) PetscCall(Tube1dDieCheck(&die, PETSC_COMM_WORLD, info.step));
      /* alone (no coupler) the wall feels its reference pressure */
      if (coupled) PetscCall(FsiParticipantReadField(fp, "pressure", p));
      for (PetscInt i = 0; i < n; i++) {
        PetscCheck(!PetscIsInfOrNanReal(p[i]), PETSC_COMM_SELF, PETSC_ERR_FP,
                   "received pressure %g at cell %" PetscInt_FMT, (double)p[i], start + i);
        /* the law has no area there: say so with the cell and the iteration (a diverging coupling) */
        PetscCheck(p[i] < 2 * Tube1dWaveSpeed2(&par), PETSC_COMM_SELF, PETSC_ERR_NOT_CONVERGED,
                   "received pressure %g at cell %" PetscInt_FMT " in coupling iteration %" PetscInt_FMT
                   " is not below 2 c^2 = %g, where the tube law has no area (the coupling diverges?)",
                   (double)p[i], start + i, info.iteration, (double)(2 * Tube1dWaveSpeed2(&par)));
      }
      if (newton) {
        PetscInt it;

        for (PetscInt i = 0; i < n; i++) a[i] = par.a0; /* the same guess every time: a pure function of p */
        PetscCall(Tube1dAreaFromPressureNewton(&par, n, p, a, &it));
        newton_max = PetscMax(newton_max, it);
      } else
        PetscCall(Tube1dAreaFromPressure(&par, n, p, a, NULL));
      PetscCall(FsiParticipantWriteField(fp, "area", a));
    }
    if (action == FSI_ACTION_ACCEPT) {
      steps++;
      for (PetscInt i = 0; i < n; i++) {
        amax = PetscMax(amax, a[i]);
        amin = PetscMin(amin, a[i]);
      }
    }
  }
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &amax, 1, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &amin, 1, MPIU_REAL, MPIU_MIN, PETSC_COMM_WORLD));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &newton_max, 1, MPIU_INT, MPI_MAX, PETSC_COMM_WORLD));
  if (steps > 0) {
    PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_area_max", amax));
    PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_area_min", amin));
  }
  if (newton) PetscCall(FsiParticipantSummaryAdd(fp, "tube1d_solid_newton_iterations_max", (PetscReal)newton_max));
  PetscCall(FsiParticipantDestroy(&fp));
  PetscCall(PetscFree2(p, a));
  PetscCall(PetscFree2(gids, coords));
  PetscFunctionReturn(PETSC_SUCCESS);
}
