/* MeshMotion: the fluid mesh displacement from the wall displacement (seed 2.3, DESIGN.md).
 *
 *   MeshMotion mm;
 *   MeshMotionCreate(PETSC_COMM_WORLD, &mm);
 *   MeshMotionSetFromOptions(mm);              // keys under meshmotion_ (below)
 *   MeshMotionSetUp(mm);                       // mesh, boundary nodes, matrix, KSP
 *   MeshMotionGetWallNodes(mm, &n, &gids, &xyz);  // the interface with the coupler
 *   for each step:
 *     MeshMotionBeginStep(mm);                 // stiffness on the configuration at t_n
 *     for each block iteration:
 *       MeshMotionSolve(mm, wall_displacement); // total wall displacement at t_{n+1}
 *       MeshMotionCheckValid(mm);              // error if an element inverted
 *       MeshMotionGetDisplacement(mm, &u);     // every local vertex, for the fluid
 *     MeshMotionAccept(mm);
 *   MeshMotionDestroy(&mm);
 *
 * The problem: linear elasticity for the increment du of the mesh displacement from t_n to t_{n+1},
 * on the configuration at t_n (x_n = X + u_n), each element's stiffness scaled by (J_0/J_e)^chi
 * (mmelement.h). Dirichlet data: du = d_{n+1} - u_n on the wall; on `fixed` groups du = 0; on `slip`
 * groups (planar: inlet, outlet) the normal component is zero and the node slides in the plane. A
 * slip node's three unknowns are rotated into (normal, tangent, tangent) so that the constraint is a
 * plain Dirichlet row; the rows and columns of all Dirichlet unknowns are replaced by the identity
 * (scaled by the mean diagonal) and the lifted right-hand side is -A du_D. The matrix is assembled
 * and the preconditioner set up once per step (MeshMotionBeginStep), the block iterations of a step
 * reuse them; every solve starts from the previous solution (warm start).
 *
 * Options (prefix meshmotion_, every KSP/PC option too, e.g. -meshmotion_ksp_type):
 *   mesh FILE            the fluid mesh (default: the key fluid_mesh, so both load the same file)
 *   chi X                stiffening exponent (default 1; 0: none)
 *   poisson X            Poisson ratio of the pseudo-material (default 0.3)
 *   wall NAME            the group whose nodes take the wall displacement (default wall)
 *   slip A,B             planar groups held in their planes (default inlet,outlet, those present)
 *   fixed A,B            groups held fixed (default none); a node in wall, fixed and slip groups
 *                        takes the first in that order
 *   motion_* keys        the prescribed wall motion (mmprescribed.c), for runs without a coupler
 *
 * Units SI. All functions are collective on the communicator.
 */
#pragma once
#include <fsimesh.h>

typedef struct _p_MeshMotion *MeshMotion;

/* Figures of one configuration (the latest solve, or the initial mesh). */
typedef struct {
  PetscReal min_quality;        /* smallest mean ratio (mmelement.h) */
  PetscReal min_quality_ratio;  /* smallest q / q_initial of an element: what the motion did */
  PetscReal min_jacobian;       /* smallest Jacobian determinant (FsiMeshCellMinJacobian, m^3) */
  PetscReal min_jacobian_ratio; /* smallest J / J_initial of an element */
  PetscInt inverted;            /* elements with Jacobian <= 0 */
  PetscInt worst_cell;          /* global id of the element with the smallest J / J_initial */
  PetscReal worst_centroid[3];  /* its centroid in the moved configuration */
  PetscReal max_displacement;   /* largest |u| of a vertex, m */
  PetscInt ksp_iterations;      /* of the solve */
  PetscReal solve_seconds;      /* wall time of the solve (assembly excluded) */
} MeshMotionStats;

PetscErrorCode MeshMotionCreate(MPI_Comm comm, MeshMotion *mm);
PetscErrorCode MeshMotionSetFromOptions(MeshMotion mm);
PetscErrorCode MeshMotionSetUp(MeshMotion mm);
PetscErrorCode MeshMotionDestroy(MeshMotion *mm);

/* The mesh (from FsiMeshLoad); borrowed. Not collective. */
PetscErrorCode MeshMotionGetDM(MeshMotion mm, DM *dm);
/* The wall vertices this rank owns, sorted by global id, with their coordinates in the mesh file
   (3 per node). The order of the wall displacement given to MeshMotionSolve. Borrowed. Not collective. */
PetscErrorCode MeshMotionGetWallNodes(MeshMotion mm, PetscInt *n, const PetscInt **gids, const PetscReal **coords);

/* Assembles the stiffness on the configuration at t_n and sets up the preconditioner. */
PetscErrorCode MeshMotionBeginStep(MeshMotion mm);
/* Solves for the mesh displacement at t_{n+1} given the total wall displacement (3 per wall node of
   MeshMotionGetWallNodes) and evaluates the moved mesh (MeshMotionGetStats). */
PetscErrorCode MeshMotionSolve(MeshMotion mm, const PetscReal wall_displacement[]);
/* Error (step, number of inverted elements, the worst one's id and position) if the last solve
   inverted an element. */
PetscErrorCode MeshMotionCheckValid(MeshMotion mm);
/* t_{n+1} becomes t_n. */
PetscErrorCode MeshMotionAccept(MeshMotion mm);

/* The displacement from the mesh file's configuration, 3 per local vertex (point v at 3 (v - vStart)),
   ghosts included: after MeshMotionSolve the one at t_{n+1}, after MeshMotionAccept the accepted one.
   Borrowed. Not collective. */
PetscErrorCode MeshMotionGetDisplacement(MeshMotion mm, const PetscReal **u);
/* The figures of the last solve and of the initial mesh. Not collective. */
PetscErrorCode MeshMotionGetStats(MeshMotion mm, MeshMotionStats *last, MeshMotionStats *initial);
PetscErrorCode MeshMotionGetAssemblies(MeshMotion mm, PetscInt *n); /* matrices assembled so far (matrix_lag) */
/* The stiffening exponent. Not collective. */
PetscErrorCode MeshMotionGetChi(MeshMotion mm, PetscReal *chi);

/* Prescribed wall motion (mmprescribed.c): PETSC_TRUE if the case gives one (meshmotion_motion_type
   other than none); the total wall displacement at time t on the nodes of MeshMotionGetWallNodes. */
PetscErrorCode MeshMotionHasPrescribedMotion(MeshMotion mm, PetscBool *has);
PetscErrorCode MeshMotionPrescribedWall(MeshMotion mm, PetscReal t, PetscReal d[]);

/* Writes `path` (rank 0): gid,x,y,z,ux,uy,uz for every vertex of the mesh, sorted by global id, with
   the accepted displacement: a rank-independent dump for comparisons. */
PetscErrorCode MeshMotionWriteDisplacementCSV(MeshMotion mm, const char path[]);
/* The state file (common/fsistate.h): the accepted mesh displacement u_n of every vertex, in
   mesh-file order. MeshMotionReadState (after MeshMotionSetUp) makes it the state at t_n, so that
   the next step moves the mesh on from where the run that wrote it left it. */
PetscErrorCode MeshMotionWriteState(MeshMotion mm, const char path[], PetscReal time, PetscInt step);
PetscErrorCode MeshMotionReadState(MeshMotion mm, const char path[]);
