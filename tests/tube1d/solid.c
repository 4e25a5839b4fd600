static const char help[] =
    "tube1d-solid: the wall of the 1D elastic tube, role solid.\n"
    "Reads the field \"pressure\", writes \"area\" by the tube law a = a0 ((p0 - 2c^2)/(p - 2c^2))^2, c^2 = E/(2 r0).\n"
    "Case keys: solid: {E, a0, p0, r0}; the nodes are the fluid's cells (fluid: {cells, length}).\n"
    "Test switch: -solid_die_at_step N -solid_die_mode exit|abort|segv [-solid_die_rank R].\n"
    "Usage: tube1d-solid CASE.yaml [options]\n";

#include "tube1dcomponent.h"

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  ierr = FsiInitialize(&argc, &argv, FSI_ROLE_SOLID, "tube1d-solid", help);
  if (!ierr) ierr = Tube1dSolidRun(PETSC_FALSE);
  if (ierr) FsiAbort(ierr);
  ierr = FsiFinalize();
  return ierr ? 1 : 0;
}
