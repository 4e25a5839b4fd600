/* A toy component pair for the spine tests and the example of the adapter API (common/fsiparticipant.h).
 *
 * On n interface nodes along the z axis, the "fluid" answers the area a_i with the pressure
 *   p_i = s (a_i - 1) + sin(t_{n+1} + z_i),
 * and the "solid" answers the pressure with the area a_i = 1 + c p_i. Each step's coupled solution
 * is known in closed form, a_i = 1 + c sin(t + z_i) / (1 - c s), so the tests check it exactly; with
 * c s < -1 plain Gauss-Seidel diverges (the strong added-mass situation in miniature), while the
 * quasi-Newton acceleration solves this linear problem in a few iterations.
 * Built twice: TOY_ROLE_FLUID -> toy-fluid, otherwise toy-solid. */
#include <fsiparticipant.h>
#include <math.h>
#include <signal.h>
#include <stdlib.h>
#include <string.h>

#ifdef TOY_ROLE_FLUID
#define ROLE FSI_ROLE_FLUID
#define NAME "toy-fluid"
#define PREFIX "-fluid_"
#define READS "area"
#define WRITES "pressure"
#else
#define ROLE FSI_ROLE_SOLID
#define NAME "toy-solid"
#define PREFIX "-solid_"
#define READS "pressure"
#define WRITES "area"
#endif

typedef struct {
  PetscInt n, nlocal, start, die_at_step;
  PetscReal coef, work;
  char die_mode[16];
  PetscReal *z, *in, *out;
} Toy;

static PetscErrorCode ToySetUp(Toy *toy, FsiParticipant p)
{
  PetscMPIInt rank, size;
  PetscInt *gids;
  PetscReal *xyz;

  PetscFunctionBeginUser;
  toy->n           = 10;
  toy->coef        = ROLE == FSI_ROLE_FLUID ? -4.0 : 0.5;
  toy->die_at_step = -1;
  PetscCall(PetscStrcpy(toy->die_mode, "exit"));
  PetscCall(PetscOptionsGetInt(NULL, NULL, PREFIX "nodes", &toy->n, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, PREFIX "coef", &toy->coef, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, PREFIX "die_at_step", &toy->die_at_step, NULL));
  /* seconds of busy computation per iteration, to measure what the waiting peers cost */
  PetscCall(PetscOptionsGetReal(NULL, NULL, PREFIX "work", &toy->work, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, PREFIX "die_mode", toy->die_mode, sizeof toy->die_mode, NULL));
  PetscCheck(toy->n > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "%snodes = %" PetscInt_FMT " must be positive",
             PREFIX + 1, toy->n);
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  /* a block of the nodes on each rank, in reverse order on odd ranks so that the coupler's
     matching by coordinates is exercised */
  toy->start  = toy->n * rank / size;
  toy->nlocal = toy->n * (rank + 1) / size - toy->start;
  PetscCall(PetscMalloc2(toy->nlocal, &gids, 3 * toy->nlocal, &xyz));
  PetscCall(PetscMalloc3(toy->nlocal, &toy->z, toy->nlocal, &toy->in, toy->nlocal, &toy->out));
  for (PetscInt i = 0; i < toy->nlocal; i++) {
    PetscInt g = rank % 2 ? toy->start + toy->nlocal - 1 - i : toy->start + i;
    gids[i]    = g;
    toy->z[i]  = (PetscReal)g / (PetscReal)toy->n;
    xyz[3 * i] = xyz[3 * i + 1] = 0;
    xyz[3 * i + 2]              = toy->z[i];
    toy->out[i]                 = ROLE == FSI_ROLE_FLUID ? 0.0 : 1.0;
  }
  PetscCall(FsiParticipantSetInterface(p, toy->nlocal, gids, xyz));
  PetscCall(FsiParticipantAddField(p, READS, 1, FSI_FIELD_READ));
  PetscCall(FsiParticipantAddField(p, WRITES, 1, FSI_FIELD_WRITE));
  PetscCall(PetscFree2(gids, xyz));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static void ToyDie(const char *mode)
{
  if (!strcmp(mode, "abort")) abort();
  if (!strcmp(mode, "segv")) raise(SIGSEGV);
  if (!strcmp(mode, "hang"))
    for (;;) {
    }
  exit(3);
}

static PetscErrorCode ToyRun(void)
{
  FsiParticipant p;
  Toy toy;
  FsiAction action;
  FsiStepInfo s;
  PetscBool coupled;

  PetscFunctionBeginUser;
  PetscCall(PetscMemzero(&toy, sizeof toy));
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &p));
  PetscCall(ToySetUp(&toy, p));
  PetscCall(FsiParticipantSetUp(p));
  PetscCall(FsiParticipantIsCoupled(p, &coupled));
  PetscCheck(coupled, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "%s needs a coupler: run it in an elastic scene", NAME);
  PetscCall(FsiCheckOptionsLeft(PREFIX + 1));
  PetscCall(FsiParticipantWriteField(p, WRITES, toy.out));
  PetscCall(FsiParticipantInitialize(p));
  for (;;) {
    PetscCall(FsiParticipantNextAction(p, &action, &s));
    if (action == FSI_ACTION_FINISH) break;
    if (action != FSI_ACTION_ITERATE) continue;
    if (s.step == toy.die_at_step && s.iteration == 1 && !strcmp(toy.die_mode, "api")) {
      /* the adapter API's way to give up; not in a PetscCall on purpose: it must not return */
      (void)FsiParticipantAbort(p, NAME " gives up: the toy's reason");
      ToyDie("exit"); /* not reached */
    }
    if (s.step == toy.die_at_step && s.iteration == 1 && strcmp(toy.die_mode, "nan")) ToyDie(toy.die_mode);
    PetscCall(FsiParticipantReadField(p, READS, toy.in));
    if (toy.work > 0) {
      volatile double acc = 0;
      double t0           = MPI_Wtime();
      while (MPI_Wtime() - t0 < toy.work) acc += 1e-9;
    }
    for (PetscInt i = 0; i < toy.nlocal; i++) {
#ifdef TOY_ROLE_FLUID
      toy.out[i] = toy.coef * (toy.in[i] - 1) + PetscSinReal(s.time + s.dt + toy.z[i]);
#else
      toy.out[i] = 1 + toy.coef * toy.in[i];
#endif
    }
    /* die_mode nan: hand the coupler garbage instead of dying */
    if (s.step == toy.die_at_step && s.iteration == 1 && !strcmp(toy.die_mode, "nan") && toy.nlocal)
      toy.out[toy.nlocal - 1] = NAN;
    PetscCall(FsiParticipantWriteField(p, WRITES, toy.out));
  }
#ifndef TOY_ROLE_FLUID
  {
    /* the last step's area against the closed form: a = 1 + c sin(t + z) / (1 - c s), with the
       fluid's s from the case (default -4) */
    PetscReal s_fluid = -4.0, err = 0, t_end = s.time + s.dt;
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-fluid_coef", &s_fluid, NULL));
    for (PetscInt i = 0; i < toy.nlocal; i++) {
      PetscReal exact = 1 + toy.coef * PetscSinReal(t_end + toy.z[i]) / (1 - toy.coef * s_fluid);
      err             = PetscMax(err, PetscAbsReal(toy.out[i] - exact));
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &err, 1, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
    PetscCall(FsiParticipantSummaryAdd(p, "area_error_max", err));
  }
#endif
  if (strcmp(toy.die_mode, "no_destroy")) PetscCall(FsiParticipantDestroy(&p)); /* no_destroy: FsiFinalize must do it */
  PetscCall(PetscFree3(toy.z, toy.in, toy.out));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr = FsiInitialize(&argc, &argv, ROLE, NAME, "toy component for the spine tests\n");
  if (!ierr) ierr = ToyRun();
  if (ierr) FsiAbort(ierr);
  return FsiFinalize() ? 1 : 0;
}
