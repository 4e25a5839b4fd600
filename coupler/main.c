/* fsi-coupler: brokers the components of a coupled scene and runs the block iterations.
 *   mpirun -np 1 fsi-coupler case.yaml : -np 2 fsi-fluid case.yaml : -np 1 fsi-solid case.yaml ...
 * Usually started by fsirun. Options under the prefix cpl_ (case key `cpl:`). */
#include "coupler.h"

static const char help[] =
    "fsi-coupler CASE.yaml [options]: time loop and block iterations of a coupled FSI run.\n"
    "  -cpl_accel_type constant|aitken|iqnils|iqnimvj  -cpl_accel_relaxation W  -cpl_rtol R  -cpl_max_iterations N\n";

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  ierr = FsiInitialize(&argc, &argv, FSI_ROLE_COUPLER, "coupler", help);
  if (!ierr) ierr = CplRun();
  if (ierr) FsiAbort(ierr);
  ierr = FsiFinalize();
  return ierr ? 1 : 0;
}
