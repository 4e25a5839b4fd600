static const char help[] =
    "tube1d-fluid: the flow in the 1D elastic tube, role fluid.\n"
    "Reads the field \"area\" (1 component per cell), writes \"pressure\"; one interface node per cell\n"
    "(global id = cell index, coordinates (0, 0, z_centre)), the cells split over the ranks.\n"
    "Without a coupler it runs alone with a rigid wall (a = a0).\n"
    "Case keys: fluid: {cells, length, density, u0, u_amplitude, frequency, stabilization, newton_max_it,\n"
    "newton_stol}; the outlet's wave speed comes from solid: {E, a0, p0, r0}.\n"
    "Output: <output>/tube1d-fluid.csv and tube1d-fluid-fields.csv (rank 0).\n"
    "Test switch: -fluid_die_at_step N -fluid_die_mode exit|abort|segv [-fluid_die_rank R].\n"
    "Usage: [mpirun -np 2] tube1d-fluid CASE.yaml [options]\n";

#include "tube1dcomponent.h"

/* The whole tube is solved on rank 0: the other ranks own part of the interface and pass their area
   in and their pressure out (nonblocking collectives, waited for without spinning). */
typedef struct {
  FsiParticipant fp;
  MPI_Comm comm;
  PetscMPIInt rank, size;
  PetscMPIInt *counts, *displs; /* rank 0: cells per rank and offsets */
  PetscInt nlocal;
} FluidLayout;

static PetscErrorCode FluidGatherArea(FluidLayout *l, const PetscReal a_local[], PetscReal a[])
{
  MPI_Request req;

  PetscFunctionBeginUser;
  PetscCallMPI(
      MPI_Igatherv(a_local, (PetscMPIInt)l->nlocal, MPIU_REAL, a, l->counts, l->displs, MPIU_REAL, 0, l->comm, &req));
  PetscCall(FsiWaitAll(l->fp, 1, &req, "the fluid's ranks to gather the area"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidScatterPressure(FluidLayout *l, const PetscReal p[], PetscReal p_local[])
{
  MPI_Request req;

  PetscFunctionBeginUser;
  PetscCallMPI(
      MPI_Iscatterv(p, l->counts, l->displs, MPIU_REAL, p_local, (PetscMPIInt)l->nlocal, MPIU_REAL, 0, l->comm, &req));
  PetscCall(FsiWaitAll(l->fp, 1, &req, "rank 0 of the fluid to solve the tube"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidRun(void)
{
  Tube1dParams par;
  Tube1dDie die;
  FluidLayout l = {.comm = PETSC_COMM_WORLD};
  Tube1dState old, cur;
  Tube1dCSV csv = {NULL, NULL};
  PetscInt start, *gids, steps = 0, solves = 0, newton = 0, step_solves = 0, step_newton = 0, max_solves = 0;
  PetscReal *coords, *a_local, *p_local, pmax = PETSC_MIN_REAL, pmin = PETSC_MAX_REAL, amax = PETSC_MIN_REAL;
  PetscBool coupled;
  char dir[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(l.comm, &l.rank));
  PetscCallMPI(MPI_Comm_size(l.comm, &l.size));
  PetscCall(Tube1dParamsSetDefaults(&par));
  PetscCall(Tube1dParamsSetFromOptions(l.comm, &par));
  PetscCall(Tube1dDieSetFromOptions(l.comm, "fluid_", &die));
  PetscCall(Tube1dInterfaceCreate(l.comm, &par, &start, &l.nlocal, &gids, &coords));
  PetscCall(FsiParticipantCreate(l.comm, &l.fp));
  PetscCall(FsiParticipantSetInterface(l.fp, l.nlocal, gids, coords));
  PetscCall(FsiParticipantAddField(l.fp, "area", 1, FSI_FIELD_READ));
  PetscCall(FsiParticipantAddField(l.fp, "pressure", 1, FSI_FIELD_WRITE));
  PetscCall(FsiParticipantSetUp(l.fp));
  PetscCall(FsiCheckOptionsLeft("fluid_"));
  PetscCall(FsiParticipantIsCoupled(l.fp, &coupled));

  PetscCall(PetscMalloc2(l.size, &l.counts, l.size, &l.displs));
  {
    PetscMPIInt nl = (PetscMPIInt)l.nlocal;
    PetscCallMPI(MPI_Gather(&nl, 1, MPI_INT, l.counts, 1, MPI_INT, 0, l.comm));
    l.displs[0] = 0;
    for (PetscMPIInt r = 1; r < l.size; r++) l.displs[r] = l.displs[r - 1] + l.counts[r - 1];
  }
  PetscCall(Tube1dStateCreate(&par, &old)); /* the full tube; used on rank 0 only */
  PetscCall(Tube1dStateCreate(&par, &cur));
  PetscCall(PetscMalloc2(l.nlocal, &a_local, l.nlocal, &p_local));
  for (PetscInt i = 0; i < l.nlocal; i++) {
    a_local[i] = par.a0;
    p_local[i] = par.p0;
  }
  PetscCall(FsiGetOutputDir(dir, sizeof dir));
  if (!l.rank) PetscCall(Tube1dCSVOpen(dir, "tube1d-fluid", &csv));

  PetscCall(FsiParticipantWriteField(l.fp, "pressure", p_local));
  PetscCall(FsiParticipantInitialize(l.fp));
  for (;;) {
    FsiAction action;
    FsiStepInfo info;

    PetscCall(FsiParticipantNextAction(l.fp, &action, &info));
    if (action == FSI_ACTION_FINISH) break;
    switch (action) {
    case FSI_ACTION_BEGIN_STEP: /* the state at t_n is `old`, which iterations never touch */
      step_solves = step_newton = 0;
      break;
    case FSI_ACTION_ITERATE:
      if (info.iteration == 0) PetscCall(Tube1dDieCheck(&die, l.comm, info.step));
      if (coupled) PetscCall(FsiParticipantReadField(l.fp, "area", a_local));
      PetscCall(FluidGatherArea(&l, a_local, cur.a));
      if (!l.rank) {
        Tube1dNewtonInfo newton_info;

        PetscCall(Tube1dFluidStep(&par, &old, info.time + info.dt, info.dt, cur.a, cur.u, cur.p, &newton_info));
        step_solves++;
        step_newton += newton_info.iterations;
      }
      PetscCall(FluidScatterPressure(&l, cur.p, p_local));
      PetscCall(FsiParticipantWriteField(l.fp, "pressure", p_local));
      break;
    case FSI_ACTION_ACCEPT:
      steps++;
      if (!l.rank) {
        PetscCall(Tube1dStateCopy(&cur, &old));
        PetscCall(Tube1dCSVWriteStep(&csv, &par, info.step, info.time + info.dt, &old, step_solves, step_newton));
        solves += step_solves;
        newton += step_newton;
        max_solves = PetscMax(max_solves, step_solves);
        for (PetscInt i = 0; i < par.cells; i++) {
          pmax = PetscMax(pmax, old.p[i]);
          pmin = PetscMin(pmin, old.p[i]);
          amax = PetscMax(amax, old.a[i]);
        }
      }
      break;
    default:
      break;
    }
  }
  if (!l.rank) PetscCall(Tube1dCSVClose(&csv));
  if (steps > 0) { /* rank 0's values count */
    PetscCall(FsiParticipantSummaryAdd(l.fp, "tube1d_pressure_max", pmax));
    PetscCall(FsiParticipantSummaryAdd(l.fp, "tube1d_pressure_min", pmin));
    PetscCall(FsiParticipantSummaryAdd(l.fp, "tube1d_fluid_solves_per_step_mean", (PetscReal)solves / steps));
    PetscCall(FsiParticipantSummaryAdd(l.fp, "tube1d_fluid_solves_per_step_max", (PetscReal)max_solves));
    PetscCall(
        FsiParticipantSummaryAdd(l.fp, "tube1d_fluid_newton_per_solve_mean", solves ? (PetscReal)newton / solves : 0));
    PetscCall(FsiParticipantSummaryAdd(l.fp, "tube1d_fluid_ranks", (PetscReal)l.size));
  }
  PetscCall(FsiParticipantDestroy(&l.fp));
  PetscCall(Tube1dStateDestroy(&old));
  PetscCall(Tube1dStateDestroy(&cur));
  PetscCall(PetscFree2(a_local, p_local));
  PetscCall(PetscFree2(l.counts, l.displs));
  PetscCall(PetscFree2(gids, coords));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  ierr = FsiInitialize(&argc, &argv, FSI_ROLE_FLUID, "tube1d-fluid", help);
  if (!ierr) ierr = FluidRun();
  if (ierr) FsiAbort(ierr);
  ierr = FsiFinalize();
  return ierr ? 1 : 0;
}
