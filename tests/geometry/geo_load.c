/* Loads a case mesh the way the solvers do (FsiMeshLoad: read, check the groups and the elements,
 * partition, distribute) and prints what a geometry test compares with the file:
 *   nodes <global vertex count>
 *   group <name> <nodes>        (owned closure nodes summed over the ranks: each node counted once)
 * Usage: geo_load -mesh FILE -groups a,b,c */
#include "fsimesh.h"

int main(int argc, char **argv)
{
  char file[PETSC_MAX_PATH_LEN] = "", *names[16];
  PetscInt ngroups = 16, nglobal;
  DM dm;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-mesh", file, sizeof(file), NULL));
  PetscCall(PetscOptionsGetStringArray(NULL, NULL, "-groups", names, &ngroups, NULL));
  PetscCall(FsiMeshLoad(PETSC_COMM_WORLD, file, ngroups, (const char *const *)names, &dm));
  PetscCall(FsiMeshCheckOrientation(dm));
  PetscCall(FsiMeshGetGlobalVertexCount(dm, &nglobal));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "nodes %" PetscInt_FMT "\n", nglobal));
  for (PetscInt g = 0; g < ngroups; g++) {
    PetscInt n, total;
    PetscCall(FsiMeshGetGroupNodes(dm, names[g], &n, NULL, NULL, NULL));
    PetscCallMPI(MPI_Allreduce(&n, &total, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "group %s %" PetscInt_FMT "\n", names[g], total));
    PetscCall(PetscFree(names[g]));
  }
  PetscCall(DMDestroy(&dm));
  PetscCall(PetscFinalize());
  return 0;
}
