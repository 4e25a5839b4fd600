/* fsi-meshmotion: the fluid mesh moved by Jacobian-stiffened elasticity (seed 2.3); see mmdriver.c. */
#include <fsiparticipant.h>
#include "mmdriver.h"

int main(int argc, char **argv)
{
  PetscErrorCode ierr =
      FsiInitialize(&argc, &argv, FSI_ROLE_MESHMOTION, "fsi-meshmotion",
                    "fsi-meshmotion CASE.yaml [options]: the fluid mesh displacement from the wall displacement\n");
  if (!ierr) ierr = MeshMotionRun();
  if (ierr) FsiAbort(ierr);
  return FsiFinalize() ? 1 : 0;
}
