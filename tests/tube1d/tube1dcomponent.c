/* Interface layout and the die-on-purpose test switch of the tube components (tube1dcomponent.h). */
#include "tube1dcomponent.h"
#include <signal.h>
#include <stdlib.h>

static const char *const Tube1dDieModes[] = {"exit", "abort", "segv", "Tube1dDieMode", "TUBE1D_DIE_", NULL};

PetscErrorCode Tube1dDieSetFromOptions(MPI_Comm comm, const char prefix[], Tube1dDie *die)
{
  char title[64];
  PetscInt rank = 0;

  PetscFunctionBeginUser;
  die->step = -1;
  die->mode = TUBE1D_DIE_EXIT;
  PetscCall(PetscSNPrintf(die->option, sizeof die->option, "-%sdie_at_step", prefix));
  PetscCall(PetscSNPrintf(title, sizeof title, "Test switch: die mid-step (%s)", prefix));
  PetscOptionsBegin(comm, prefix, title, NULL);
  PetscCall(PetscOptionsInt("-die_at_step", "Die in this step (from 0), at its first iteration", NULL, die->step,
                            &die->step, NULL));
  PetscCall(PetscOptionsEnum("-die_mode", "How to die", NULL, Tube1dDieModes, (PetscEnum)die->mode,
                             (PetscEnum *)&die->mode, NULL));
  PetscCall(PetscOptionsInt("-die_rank", "Which rank of the component dies", NULL, rank, &rank, NULL));
  PetscOptionsEnd();
  die->rank = (PetscMPIInt)rank;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dDieCheck(const Tube1dDie *die, MPI_Comm comm, PetscInt step)
{
  PetscMPIInt rank;

  PetscFunctionBeginUser;
  if (die->step < 0 || step != die->step) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank != die->rank) PetscFunctionReturn(PETSC_SUCCESS);
  /* on stdout: the one error line on stderr is the framework's */
  printf("%s: test switch %s %" PetscInt_FMT ": dying by %s in step %" PetscInt_FMT " on rank %d\n", FsiGetName(),
         die->option, die->step, Tube1dDieModes[die->mode], step, (int)rank);
  fflush(stdout);
  switch (die->mode) {
  case TUBE1D_DIE_EXIT:
    exit(3);
  case TUBE1D_DIE_ABORT:
    abort();
  case TUBE1D_DIE_SEGV:
    raise(SIGSEGV);
    break;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dInterfaceCreate(MPI_Comm comm, const Tube1dParams *par, PetscInt *start, PetscInt *n,
                                     PetscInt **gids, PetscReal **coords)
{
  PetscMPIInt rank, size;
  PetscInt N = par->cells;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCheck(N >= size, comm, PETSC_ERR_USER_INPUT, "%s: %" PetscInt_FMT " cells cannot be split over %d ranks",
             FsiGetName(), N, (int)size);
  *n     = N / size + (rank < N % size ? 1 : 0);
  *start = rank * (N / size) + PetscMin(rank, N % size);
  PetscCall(PetscMalloc2(*n, gids, 3 * *n, coords));
  for (PetscInt i = 0; i < *n; i++) {
    (*gids)[i]           = *start + i;
    (*coords)[3 * i]     = 0;
    (*coords)[3 * i + 1] = 0;
    (*coords)[3 * i + 2] = Tube1dCellCentre(par, *start + i);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
