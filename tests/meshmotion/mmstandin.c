/* A stand-in for fsi-fluid in the prescribed scene (fluid + meshmotion), to test the mesh link
 * (common/fsimeshlink.h) across processes: it loads the fluid mesh (key fluid_mesh) as the fluid
 * will, checks meshmotion's vertex ids against its own partition, then receives the mesh displacement
 * of each step and prints the volume of the moved mesh (tetrahedra) and the largest displacement:
 *   mm-fluid-standin: step N t T volume V max_displacement U
 * Without a coupler it writes summary.json, with meshmotion's figures in it (as fsi-fluid does).
 * Built a second time with STANDIN_ROLE_SOLID as mm-solid-standin: in the elastic scene (real coupler) the
 * pair stands in for fluid and solid around the real fsi-meshmotion (StandinCoupled). */
#include <fsimeshlink.h>

static PetscErrorCode StandinVolume(DM dm, const PetscReal u[], PetscReal *vol, PetscReal *umax)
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
    PetscCheck(ct == DM_POLYTOPE_TETRAHEDRON, PETSC_COMM_SELF, PETSC_ERR_SUP, "mm-fluid-standin measures tetrahedral meshes only");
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

/* The wall nodes this rank owns and, for the solid stand-in, the displacement it answers with:
   the wall pushed out radially by `radial` sin(2 pi t) (the prescribed motion of the tests). */
static PetscErrorCode StandinInterface(FsiParticipant p, DM dm, PetscInt *n, PetscReal **xyz)
{
  PetscInt *gids;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetGroupNodes(dm, "wall", n, NULL, &gids, xyz));
  PetscCall(FsiParticipantSetInterface(p, *n, gids, *xyz));
  PetscCall(PetscFree(gids));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Coupled (elastic scene with the real coupler): the fluid stand-in receives the mesh displacement
   of every block iteration and writes a zero force; the solid stand-in reads the force and writes a
   wall displacement that does not depend on it, so the coupler converges in its second iteration. */
static PetscErrorCode StandinCoupled(FsiParticipant p, MPI_Comm mm, DM dm, PetscInt nwall, const PetscReal xyz[], PetscReal *u)
{
  FsiAction   a;
  FsiStepInfo s;
  PetscReal  *w, radial = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-solid_standin_radial", &radial, NULL));
  PetscCall(PetscCalloc1(3 * nwall, &w));
  PetscCall(FsiParticipantInitialize(p));
  for (;;) {
    PetscCall(FsiParticipantNextAction(p, &a, &s));
    if (a == FSI_ACTION_FINISH) break;
    if (a != FSI_ACTION_ITERATE) continue;
#ifdef STANDIN_ROLE_SOLID
    PetscCall(FsiParticipantReadField(p, "force", w));
    for (PetscInt i = 0; i < nwall; i++) {
      PetscReal r = PetscSqrtReal(xyz[3 * i] * xyz[3 * i] + xyz[3 * i + 1] * xyz[3 * i + 1]);
      for (PetscInt d = 0; d < 2; d++) w[3 * i + d] = radial * PetscSinReal(2 * PETSC_PI * (s.time + s.dt)) * xyz[3 * i + d] / r;
      w[3 * i + 2] = 0;
    }
    PetscCall(FsiParticipantWriteField(p, "displacement", w));
#else
    PetscReal vol, umax;
    PetscCall(FsiMeshLinkReceiveDisplacement(p, mm, dm, s.step, s.iteration, u));
    PetscCall(StandinVolume(dm, u, &vol, &umax));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "mm-fluid-standin: step %" PetscInt_FMT " iteration %" PetscInt_FMT " t %.17g volume %.17g max_displacement %.17g\n", s.step, s.iteration, (double)(s.time + s.dt), (double)vol, (double)umax));
    PetscCall(FsiParticipantWriteField(p, "force", w));
#endif
  }
  PetscCall(PetscFree(w));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode StandinRun(void)
{
  FsiParticipant p;
  MPI_Comm       mm = MPI_COMM_NULL;
  DM             dm;
  char           file[PETSC_MAX_PATH_LEN], path[PETSC_MAX_PATH_LEN];
  PetscInt       steps = 0, vStart, vEnd, nwall;
  PetscReal      dt = 0, vol = 0, umax = 0, *u, *xyz;
  PetscBool      set, coupled;

  PetscFunctionBeginUser;
  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &p));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-fluid_mesh", file, sizeof file, &set));
  PetscCheck(set, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "the stand-ins need the key fluid: {mesh: FILE}");
  PetscCall(FsiResolvePath(file, path, sizeof path));
  PetscCall(FsiMeshLoad(PETSC_COMM_WORLD, path, 0, NULL, &dm));
  PetscCall(StandinInterface(p, dm, &nwall, &xyz));
#ifdef STANDIN_ROLE_SOLID
  PetscCall(FsiParticipantAddField(p, "force", 3, FSI_FIELD_READ));
  PetscCall(FsiParticipantAddField(p, "displacement", 3, FSI_FIELD_WRITE));
#else
  PetscCall(FsiParticipantAddField(p, "force", 3, FSI_FIELD_WRITE));
#endif
  PetscCall(FsiParticipantSetUp(p));
  PetscCall(FsiParticipantIsCoupled(p, &coupled));
#ifndef STANDIN_ROLE_SOLID
  PetscCall(FsiParticipantGetPeerComm(p, FSI_ROLE_MESHMOTION, &mm));
  PetscCheck(mm != MPI_COMM_NULL, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "mm-fluid-standin runs with fsi-meshmotion (prescribed or elastic scene)");
#endif
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-time_steps", &steps, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_dt", &dt, NULL));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(PetscCalloc1(3 * (vEnd - vStart), &u));
#ifndef STANDIN_ROLE_SOLID
  PetscCall(StandinVolume(dm, u, &vol, &umax));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "mm-fluid-standin: step -1 t 0 volume %.17g max_displacement 0\n", (double)vol));
  PetscCall(FsiMeshLinkCheckVertexIds(p, mm, dm));
#endif
  if (coupled) PetscCall(StandinCoupled(p, mm, dm, nwall, xyz, u));
  else {
    /* prescribed scene: the participant drives the steps; one displacement per step; at the end
       this stand-in writes summary.json with meshmotion's figures in it */
    FsiAction   a;
    FsiStepInfo s;
    PetscCall(FsiParticipantInitialize(p));
    for (;;) {
      PetscCall(FsiParticipantNextAction(p, &a, &s));
      if (a == FSI_ACTION_FINISH) break;
      if (a != FSI_ACTION_ITERATE) continue;
      PetscCall(FsiMeshLinkReceiveDisplacement(p, mm, dm, s.step, 0, u));
      PetscCall(StandinVolume(dm, u, &vol, &umax));
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "mm-fluid-standin: step %" PetscInt_FMT " t %.17g volume %.17g max_displacement %.17g\n", s.step, (double)(s.time + s.dt), (double)vol, (double)umax));
    }
  }
  PetscCall(PetscFree(u));
  PetscCall(PetscFree(xyz));
  PetscCall(DMDestroy(&dm));
  PetscCall(FsiParticipantDestroy(&p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
#ifdef STANDIN_ROLE_SOLID
  PetscErrorCode ierr = FsiInitialize(&argc, &argv, FSI_ROLE_SOLID, "mm-solid-standin", "stand-in solid for the coupled mesh-motion test\n");
#else
  PetscErrorCode ierr = FsiInitialize(&argc, &argv, FSI_ROLE_FLUID, "mm-fluid-standin", "stand-in fluid for the mesh-link tests\n");
#endif
  if (!ierr) ierr = StandinRun();
  if (ierr) FsiAbort(ierr);
  return FsiFinalize() ? 1 : 0;
}
