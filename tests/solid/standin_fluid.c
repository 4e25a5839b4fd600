/* A stand-in fluid for the coupled test of fsi-solid: it declares the nodes of a group of the solid's
 * own mesh as its interface (so that they match the solid's), reads the displacement and writes the
 * nodal force f = force0 - stiffness * d on every node (a constant load plus a spring, so the block
 * iterations have something to converge). Options: -fluid_mesh, -fluid_group, -fluid_force fx,fy,fz,
 * -fluid_stiffness k (N/m), -fluid_force_growth g (force0 becomes force0 (1 + g n) at step n = 0, 1, ...),
 * -fluid_force_after fx,fy,fz (added to every node's force from step n = 1 on: a load change after the first step). */
#include <fsiparticipant.h>
#include "fsimesh.h"

static PetscErrorCode StandinRun(void)
{
  FsiParticipant p;
  FsiAction action;
  FsiStepInfo info;
  DM dm;
  char mesh[PETSC_MAX_PATH_LEN] = "", group[256] = "";
  PetscReal f0[3] = {0, 0, 0}, f1[3] = {0, 0, 0}, k = 0, growth = 0, *xyz, *d, *f;
  PetscInt n, *gids, nf = 3, nf1 = 3;
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &p));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-fluid_mesh", mesh, sizeof mesh, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-fluid_group", group, sizeof group, NULL));
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, "-fluid_force", f0, &nf, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-fluid_stiffness", &k, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-fluid_force_growth", &growth, NULL));
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, "-fluid_force_after", f1, &nf1, &set));
  PetscCheck(!set || nf1 == 3, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "fluid_force_after takes 3 values fx,fy,fz (%" PetscInt_FMT " given)", nf1);
  PetscCall(FsiMeshLoad(PETSC_COMM_WORLD, mesh, 1, (const char *[]){group}, &dm));
  PetscCall(FsiMeshGetGroupNodes(dm, group, &n, NULL, &gids, &xyz));
  PetscCall(PetscMalloc2(3 * n + 1, &d, 3 * n + 1, &f));
  PetscCall(FsiParticipantSetInterface(p, n, gids, xyz));
  PetscCall(FsiParticipantAddField(p, "displacement", 3, FSI_FIELD_READ));
  PetscCall(FsiParticipantAddField(p, "force", 3, FSI_FIELD_WRITE));
  PetscCall(FsiParticipantSetUp(p));
  PetscCall(FsiCheckOptionsLeft("fluid_"));
  for (PetscInt i = 0; i < 3 * n; i++) f[i] = f0[i % 3];
  PetscCall(FsiParticipantWriteField(p, "force", f));
  PetscCall(FsiParticipantInitialize(p));
  for (;;) {
    PetscCall(FsiParticipantNextAction(p, &action, &info));
    if (action == FSI_ACTION_FINISH) break;
    if (action != FSI_ACTION_ITERATE) continue;
    PetscCall(FsiParticipantReadField(p, "displacement", d));
    for (PetscInt i = 0; i < 3 * n; i++)
      f[i] = f0[i % 3] * (1 + growth * (PetscReal)info.step) + (info.step >= 1 ? f1[i % 3] : 0.0) - k * d[i];
    PetscCall(FsiParticipantWriteField(p, "force", f));
  }
  PetscCall(FsiParticipantDestroy(&p));
  PetscCall(PetscFree2(d, f));
  PetscCall(PetscFree(gids));
  PetscCall(PetscFree(xyz));
  PetscCall(DMDestroy(&dm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr =
      FsiInitialize(&argc, &argv, FSI_ROLE_FLUID, "standin-fluid", "stand-in fluid for the solid's coupled test\n");
  if (!ierr) ierr = StandinRun();
  if (ierr) FsiAbort(ierr);
  return FsiFinalize() ? 1 : 0;
}
