/* The fluid <-> meshmotion link: the volume mesh displacement, sent by fsi-meshmotion straight to
 * fsi-fluid over their direct intercommunicator (FsiParticipantGetPeerComm), never through the
 * coupler. Owned by the mesh-motion component; the fluid calls the two receiving functions.
 *
 * Pairing. Both components load the same mesh file with FsiMeshLoad on the same number of ranks, so
 * that METIS (fixed seed) and DMPlexDistribute give both the same local meshes: rank r of one talks
 * to rank r of the other, and the values are in the local vertex order (point v at v - vStart),
 * ghost vertices included, so that the fluid needs no communication to use them.
 *
 * Messages, rank r -> rank r (int64 headers, PetscReal = double values):
 *   once, after FsiParticipantSetUp:
 *     tag FSI_MESHLINK_TAG_IDS   header {FSI_MESHLINK_MAGIC, version, nranks, nv_local, nv_global}
 *                                then nv_local int64: the rank-independent global id of each local
 *                                vertex (FsiMeshGetVertexGlobalIds)
 *     The fluid compares them with its own and stops with an error naming the first difference:
 *     the assumption "same mesh, same partition" is checked, not trusted.
 *   each block iteration (coupled scene) or each step (prescribed scene), before the fluid solves:
 *     tag FSI_MESHLINK_TAG_DISP  header {FSI_MESHLINK_MAGIC, step n, iteration k, nv_local}
 *                                then 3 nv_local doubles: the displacement at t_{n+1} of every local
 *                                vertex from the mesh file's coordinates (x_{n+1} = X + u), in metres
 *     The fluid keeps the previous accepted one for x_n (the displacement at t_0 is zero).
 *
 *   fluid side:                                   meshmotion side:
 *     FsiParticipantSetUp(p);                       FsiParticipantSetUp(p);
 *     FsiParticipantGetPeerComm(p, FSI_ROLE_MESHMOTION, &mm);
 *     if (mm != MPI_COMM_NULL)                      FsiMeshLinkSendVertexIds(p, fl, dm);
 *       FsiMeshLinkCheckVertexIds(p, mm, dm);
 *     ... ITERATE(step n, iteration k):              ... ITERATE: solve, then
 *       FsiMeshLinkReceiveDisplacement(p, mm, dm, n, k, u);   FsiMeshLinkSendDisplacement(p, fl, dm, n, k, u);
 *
 * Waits poll with a back-off sleep (FsiWaitAll). Collective on the component's communicator only in
 * the sense that every rank must call them. */
#pragma once
#include "fsiparticipant.h"
#include "fsimesh.h"

#define FSI_MESHLINK_MAGIC 0x4d4c4e4bLL /* "MLNK" */
#define FSI_MESHLINK_VERSION 1
#define FSI_MESHLINK_TAG_IDS 7401
#define FSI_MESHLINK_TAG_DISP 7402

/* meshmotion: the global ids of this rank's local vertices, once. */
PetscErrorCode FsiMeshLinkSendVertexIds(FsiParticipant p, MPI_Comm inter, DM dm);
/* fluid: receives them and checks them against its own mesh; error (PETSC_ERR_USER_INPUT) on a
   different number of ranks, vertices or ids, naming the first difference. */
PetscErrorCode FsiMeshLinkCheckVertexIds(FsiParticipant p, MPI_Comm inter, DM dm);
/* meshmotion: u holds 3 values per local vertex of dm. */
PetscErrorCode FsiMeshLinkSendDisplacement(FsiParticipant p, MPI_Comm inter, DM dm, PetscInt step, PetscInt iteration,
                                           const PetscReal u[]);
/* fluid: fills u (3 per local vertex of dm); error if the message is for another step or iteration
   than the one given (pass -1 for either to accept any). */
PetscErrorCode FsiMeshLinkReceiveDisplacement(FsiParticipant p, MPI_Comm inter, DM dm, PetscInt step,
                                              PetscInt iteration, PetscReal u[]);
