/* fsi-solid: the arterial wall as a component (common/fsiparticipant.h); the run is solidrun.c's, the
 * physics solid.c's (libfsisolid); see solid.h for the options (prefix solid_). */
#include <fsiparticipant.h>
#include <stdlib.h>
#include "solid.h"

static const char help[] = "fsi-solid: Total-Lagrangian St.Venant-Kirchhoff wall, Newmark-beta\n";

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  /* MUMPS (the wall's LU) probes for messages between the fronts of its factorisation and solves, on
     one rank as on many; with Open MPI's yield_when_idle, which mpirun sets for an oversubscribed
     run (a coupled run has more processes than cores), every such probe gives the core away
     (sched_yield), and on a machine with other work the wall then took 12 times its CPU time
     (solid/README.md, "Waiting for a core"). The framework's own waits sleep (common/fsiwait.c), so
     this process does not need MPI to yield. Read by MPI_Init in FsiInitialize. FSI_MPI_YIELD (set by
     fsirun when the user's environment has OMPI_MCA_mpi_yield_when_idle, or by hand) keeps MPI's. */
  if (!getenv("FSI_MPI_YIELD")) setenv("OMPI_MCA_mpi_yield_when_idle", "0", 1);
  ierr = FsiInitialize(&argc, &argv, FSI_ROLE_SOLID, "fsi-solid", help);
  if (!ierr) ierr = FsiSolidRun();
  if (ierr) FsiAbort(ierr);
  return FsiFinalize() ? 1 : 0;
}
