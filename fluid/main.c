static const char help[] =
  "fsi-fluid: incompressible Navier-Stokes with the DSD/SST space-time finite element method (seed 2.1)\n"
  "on tetrahedra or hexahedra, with Womersley/parabolic/plug inflow, RC/RCR Windkessel or zero-traction\n"
  "outlets, WSS and the consistent wall force for the coupler. Options under fluid_ (see fluid/README.md).\n"
  "Usage: [mpirun -np N] fsi-fluid CASE.yaml [options]\n";

#include "fluid.h"

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  ierr = FsiInitialize(&argc, &argv, FSI_ROLE_FLUID, "fsi-fluid", help);
  if (!ierr) ierr = FluidRun();
  if (ierr) FsiAbort(ierr);
  ierr = FsiFinalize();
  return ierr ? 1 : 0;
}
