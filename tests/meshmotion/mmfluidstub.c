/* A stand-in for fsi-fluid in the prescribed scene (fluid + meshmotion), to test the mesh link
 * (common/fsimeshlink.h) across processes: it loads the fluid mesh (key fluid_mesh) as the fluid
 * will, checks meshmotion's vertex ids against its own partition, then receives the mesh displacement
 * of each step and prints the volume of the moved mesh (tetrahedra) and the largest displacement:
 *   mm-fluid-stub: step N t T volume V max_displacement U
 * It writes no summary.json (meshmotion does, in the same folder). */
#include <fsimeshlink.h>

static PetscErrorCode StubVolume(DM dm, const PetscReal u[], PetscReal *vol, PetscReal *umax)
{
  PetscInt cStart, cEnd, vStart, vEnd;
  PetscReal v[2] = {0, 0};

  PetscFunctionBeginUser;
  PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  for (PetscInt c = cStart; c < cEnd; c++) {
    DMPolytopeType ct;
    PetscInt       nv, verts[FSI_MESH_MAX_CELL_VERTICES];
    PetscReal      x[3 * FSI_MESH_MAX_CELL_VERTICES];
    PetscCall(DMPlexGetCellType(dm, c, &ct));
    PetscCheck(ct == DM_POLYTOPE_TETRAHEDRON, PETSC_COMM_SELF, PETSC_ERR_SUP, "mm-fluid-stub measures tetrahedral meshes only");
    PetscCall(FsiMeshGetPointVertices(dm, c, &nv, verts, x));
    for (PetscInt a = 0; a < nv; a++)
      for (PetscInt d = 0; d < 3; d++) x[3 * a + d] += u[3 * (verts[a] - vStart) + d];
    v[0] += FsiMeshCellMinJacobian(ct, x) / 6;
  }
  for (PetscInt i = 0; i < vEnd - vStart; i++) v[1] = PetscMax(v[1], PetscSqrtReal(u[3 * i] * u[3 * i] + u[3 * i + 1] * u[3 * i + 1] + u[3 * i + 2] * u[3 * i + 2]));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &v[0], 1, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &v[1], 1, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
  *vol  = v[0];
  *umax = v[1];
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode StubRun(void)
{
  FsiParticipant p;
  MPI_Comm       mm;
  DM             dm;
  char           file[PETSC_MAX_PATH_LEN], path[PETSC_MAX_PATH_LEN];
  PetscInt       steps = 0, vStart, vEnd;
  PetscReal      dt = 0, vol, umax, *u;
  PetscBool      set;

  PetscFunctionBeginUser;
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &p));
  PetscCall(FsiParticipantSetUp(p));
  PetscCall(FsiParticipantGetPeerComm(p, FSI_ROLE_MESHMOTION, &mm));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-fluid_mesh", file, sizeof file, &set));
  PetscCheck(set, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "mm-fluid-stub needs the key fluid: {mesh: FILE}");
  PetscCall(FsiResolvePath(file, path, sizeof path));
  PetscCall(FsiMeshLoad(PETSC_COMM_WORLD, path, 0, NULL, &dm));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-time_steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_dt", &dt, NULL));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(PetscCalloc1(3 * (vEnd - vStart), &u));
  PetscCall(StubVolume(dm, u, &vol, &umax));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "mm-fluid-stub: step -1 t 0 volume %.17g max_displacement 0\n", (double)vol));
  PetscCheck(mm != MPI_COMM_NULL, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "mm-fluid-stub runs in the prescribed scene, with fsi-meshmotion");
  PetscCall(FsiMeshLinkCheckVertexIds(p, mm, dm));
  for (PetscInt n = 0; n < steps; n++) {
    FsiSetCurrentStep(n);
    PetscCall(FsiMeshLinkReceiveDisplacement(p, mm, dm, n, 0, u));
    PetscCall(StubVolume(dm, u, &vol, &umax));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "mm-fluid-stub: step %" PetscInt_FMT " t %.17g volume %.17g max_displacement %.17g\n", n, (double)((n + 1) * dt), (double)vol, (double)umax));
  }
  PetscCall(PetscFree(u));
  PetscCall(DMDestroy(&dm));
  PetscCall(FsiParticipantDestroy(&p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr = FsiInitialize(&argc, &argv, FSI_ROLE_FLUID, "mm-fluid-stub", "stand-in fluid for the mesh-link tests\n");
  if (!ierr) ierr = StubRun();
  if (ierr) FsiAbort(ierr);
  return FsiFinalize() ? 1 : 0;
}
