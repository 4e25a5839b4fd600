/* The fluid <-> meshmotion link; see fsimeshlink.h. */
#include "fsimeshlink.h"

static PetscErrorCode LocalVertexCount(DM dm, PetscInt *nv)
{
  PetscInt vStart, vEnd;

  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  *nv = vEnd - vStart;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* rank r talks to remote rank r: both sides must have the same number of ranks */
static PetscErrorCode CheckPairing(MPI_Comm inter, const char peer[], int *rank)
{
  int size, rsize, is_inter;

  PetscFunctionBeginUser;
  PetscCheck(inter != MPI_COMM_NULL, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "no intercommunicator to the %s: is it in this scene?", peer);
  PetscCallMPI(MPI_Comm_test_inter(inter, &is_inter));
  PetscCheck(is_inter, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "the communicator to the %s is not an intercommunicator",
             peer);
  PetscCallMPI(MPI_Comm_rank(inter, rank));
  PetscCallMPI(MPI_Comm_size(inter, &size));
  PetscCallMPI(MPI_Comm_remote_size(inter, &rsize));
  PetscCheck(size == rsize, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "%s runs on %d ranks and the %s on %d: fluid and meshmotion share one mesh partition and need the same "
             "number of ranks (launch: {fluid: {ranks: N}, meshmotion: {ranks: N}} in %s)",
             FsiGetName(), size, peer, rsize, FsiCaseFile() ? FsiCaseFile() : "the case");
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshLinkSendVertexIds(FsiParticipant p, MPI_Comm inter, DM dm)
{
  const PetscInt *gids;
  PetscInt nv = 0, nglobal = 0;
  long long head[5], *ids;
  MPI_Request req[2];
  int rank;

  PetscFunctionBeginUser;
  PetscCall(CheckPairing(inter, "fluid", &rank));
  PetscCall(LocalVertexCount(dm, &nv));
  PetscCall(FsiMeshGetVertexGlobalIds(dm, &gids));
  PetscCall(FsiMeshGetGlobalVertexCount(dm, &nglobal));
  head[0] = FSI_MESHLINK_MAGIC;
  head[1] = FSI_MESHLINK_VERSION;
  {
    int size;
    PetscCallMPI(MPI_Comm_size(inter, &size));
    head[2] = size;
  }
  head[3] = nv;
  head[4] = nglobal;
  PetscCall(PetscMalloc1(nv, &ids));
  for (PetscInt i = 0; i < nv; i++) ids[i] = gids[i];
  PetscCallMPI(MPI_Isend(head, 5, MPI_LONG_LONG, rank, FSI_MESHLINK_TAG_IDS, inter, &req[0]));
  PetscCallMPI(MPI_Isend(ids, (int)nv, MPI_LONG_LONG, rank, FSI_MESHLINK_TAG_IDS, inter, &req[1]));
  PetscCall(FsiWaitAll(p, 2, req, "the fluid to take the mesh vertex ids"));
  PetscCall(PetscFree(ids));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshLinkCheckVertexIds(FsiParticipant p, MPI_Comm inter, DM dm)
{
  const PetscInt *gids;
  const char *file;
  PetscInt nv = 0, nglobal = 0, bad = -1;
  long long head[5], *ids;
  MPI_Request req;
  int rank;

  PetscFunctionBeginUser;
  PetscCall(CheckPairing(inter, "meshmotion", &rank));
  PetscCall(LocalVertexCount(dm, &nv));
  PetscCall(FsiMeshGetVertexGlobalIds(dm, &gids));
  PetscCall(FsiMeshGetGlobalVertexCount(dm, &nglobal));
  PetscCall(FsiMeshGetFileName(dm, &file));
  PetscCallMPI(MPI_Irecv(head, 5, MPI_LONG_LONG, rank, FSI_MESHLINK_TAG_IDS, inter, &req));
  PetscCall(FsiWaitAll(p, 1, &req, "the mesh vertex ids from meshmotion"));
  PetscCheck(head[0] == FSI_MESHLINK_MAGIC && head[1] == FSI_MESHLINK_VERSION, PETSC_COMM_SELF, PETSC_ERR_LIB,
             "the mesh link message from meshmotion has magic %llx version %lld, expected %llx version %d", head[0],
             head[1], FSI_MESHLINK_MAGIC, FSI_MESHLINK_VERSION);
  PetscCheck(head[4] == nglobal, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "meshmotion's mesh has %lld vertices and the fluid's mesh %s %" PetscInt_FMT
             ": both must load the same file (keys fluid_mesh, meshmotion_mesh)",
             head[4], file, nglobal);
  PetscCheck(head[3] == nv, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "rank %d: meshmotion holds %lld vertices of mesh %s and the fluid %" PetscInt_FMT
             ": the two partitions differ",
             rank, head[3], file, nv);
  PetscCall(PetscMalloc1(nv, &ids));
  PetscCallMPI(MPI_Irecv(ids, (int)nv, MPI_LONG_LONG, rank, FSI_MESHLINK_TAG_IDS, inter, &req));
  PetscCall(FsiWaitAll(p, 1, &req, "the mesh vertex ids from meshmotion"));
  for (PetscInt i = 0; i < nv && bad < 0; i++)
    if (ids[i] != gids[i]) bad = i;
  PetscCheck(bad < 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "rank %d: local vertex %" PetscInt_FMT " of mesh %s is vertex %lld in meshmotion but %" PetscInt_FMT
             " in the fluid: the two partitions differ",
             rank, bad, file, bad >= 0 ? ids[bad] : -1, bad >= 0 ? gids[bad] : -1);
  PetscCall(PetscFree(ids));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshLinkSendDisplacement(FsiParticipant p, MPI_Comm inter, DM dm, PetscInt step, PetscInt iteration,
                                           const PetscReal u[])
{
  PetscInt nv = 0;
  long long head[4];
  MPI_Request req[2];
  int rank;

  PetscFunctionBeginUser;
  PetscCall(CheckPairing(inter, "fluid", &rank));
  PetscCall(LocalVertexCount(dm, &nv));
  head[0] = FSI_MESHLINK_MAGIC;
  head[1] = step;
  head[2] = iteration;
  head[3] = nv;
  PetscCallMPI(MPI_Isend(head, 4, MPI_LONG_LONG, rank, FSI_MESHLINK_TAG_DISP, inter, &req[0]));
  PetscCallMPI(MPI_Isend((void *)u, (int)(3 * nv), MPIU_REAL, rank, FSI_MESHLINK_TAG_DISP, inter, &req[1]));
  PetscCall(FsiWaitAll(p, 2, req, "the fluid to take the mesh displacement"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshLinkReceiveDisplacement(FsiParticipant p, MPI_Comm inter, DM dm, PetscInt step,
                                              PetscInt iteration, PetscReal u[])
{
  PetscInt nv = 0;
  long long head[4];
  MPI_Request req[2];
  int rank;

  PetscFunctionBeginUser;
  PetscCall(CheckPairing(inter, "meshmotion", &rank));
  PetscCall(LocalVertexCount(dm, &nv));
  /* both posted at once: MPI keeps the order of messages with one tag between two ranks */
  PetscCallMPI(MPI_Irecv(head, 4, MPI_LONG_LONG, rank, FSI_MESHLINK_TAG_DISP, inter, &req[0]));
  PetscCallMPI(MPI_Irecv(u, (int)(3 * nv), MPIU_REAL, rank, FSI_MESHLINK_TAG_DISP, inter, &req[1]));
  PetscCall(FsiWaitAll(p, 2, req, "the mesh displacement from meshmotion"));
  PetscCheck(
      head[0] == FSI_MESHLINK_MAGIC && head[3] == nv, PETSC_COMM_SELF, PETSC_ERR_LIB,
      "rank %d: the mesh displacement message has magic %llx and %lld vertices, expected %llx and %" PetscInt_FMT, rank,
      head[0], head[3], FSI_MESHLINK_MAGIC, nv);
  PetscCheck(
      (step < 0 || head[1] == step) && (iteration < 0 || head[2] == iteration), PETSC_COMM_SELF, PETSC_ERR_LIB,
      "the mesh displacement from meshmotion is for step %lld iteration %lld, the fluid is at step %" PetscInt_FMT
      " iteration %" PetscInt_FMT ": the two time loops are out of step",
      head[1], head[2], step, iteration);
  PetscFunctionReturn(PETSC_SUCCESS);
}
