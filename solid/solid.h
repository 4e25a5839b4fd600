/* The arterial wall: Total-Lagrangian St.Venant-Kirchhoff (or small-strain linear) elasticity,
 * Newmark-beta in time, Newton increments (M/(beta dt^2) + K) dY = R (seed eqs. 14-15).
 *
 * Own element loops on DMPlex topology (solidelement.[ch]); one field on the vertices (3 dofs, or 4
 * with the mixed tetrahedron's pressure); fixed groups are constrained dofs of the PetscSection, so
 * they vanish from the global system. The linear systems go to a KSP with prefix solid_, so that any
 * -solid_ksp_type / -solid_pc_type applies; default: MUMPS LU up to -solid_lu_max_size unknowns and
 * for the mixed form at any size; above that size the displacement forms take GMRES + AMG (ML, else
 * GAMG) on the rigid-body near-null space (README.md, "Linear systems").
 *
 *   FsiSolidCreate(comm, &s); FsiSolidSetFromOptions(s); FsiSolidSetUp(s);
 *   loop: FsiSolidSetInterfaceForce(s, f); FsiSolidSolveStep(s, t_n, dt); FsiSolidGetInterfaceDisplacement(s, d);
 *         ... repeated from the same t_n state as often as the coupler asks ...; FsiSolidAcceptStep(s);
 *
 * Options (prefix solid_): mesh, E, nu, rho, model (svk|linear), formulation (auto|standard|sri|mixed),
 * stabilization, newmark_beta, newmark_gamma, static, fixed, fixed_x, fixed_y, fixed_z, pressure,
 * pressure_group, pressure_follower, interface, newton_rtol, newton_atol, newton_max_it, newton_tangent,
 * lu_max_size, support_group, support_stiffness, interface_prestress, interface_prestress_stiffness,
 * initial_displacement_sine, output_every, energy. See FsiSolidSetFromOptions() in solid.c and the
 * table in README.md for their meaning and defaults.
 * All functions are collective on the solid's communicator.
 */
#pragma once
#include <petscdmplex.h>
#include <petscksp.h>
#include "solidelement.h"

#if PETSC_VERSION_LT(3, 19, 0) && !defined(PETSC_SUCCESS)
#define PETSC_SUCCESS 0
#endif

typedef struct _p_FsiSolid *FsiSolid;

typedef struct {
  PetscInt newton_iterations; /* of the last solve */
  PetscReal residual_norm;    /* final residual of the last solve */
  PetscReal max_displacement; /* max over nodes of |u| (current iterate) */
  PetscReal kinetic_energy, strain_energy;
} FsiSolidStats;

PetscErrorCode FsiSolidCreate(MPI_Comm comm, FsiSolid *s);
PetscErrorCode FsiSolidSetFromOptions(FsiSolid s);
/* Sets the mesh file (resolved by the caller); overrides -solid_mesh. */
PetscErrorCode FsiSolidSetMeshFile(FsiSolid s, const char file[]);
PetscErrorCode FsiSolidSetUp(FsiSolid s);
PetscErrorCode FsiSolidDestroy(FsiSolid *s);

/* Interface nodes (group -solid_interface) owned by this rank, sorted by global id. Borrowed. */
PetscErrorCode FsiSolidGetInterface(FsiSolid s, PetscInt *n, const PetscInt **gids, const PetscReal **coords);
/* Nodal forces (N) at the interface nodes, 3 per node in FsiSolidGetInterface() order. */
PetscErrorCode FsiSolidSetInterfaceForce(FsiSolid s, const PetscReal f[]);
PetscErrorCode FsiSolidGetInterfaceDisplacement(FsiSolid s, PetscReal d[]);

/* Solves the step from the accepted state at t_n to t_n + dt (static: equilibrium at t_n + dt).
   May be called again for the same step (coupling iterations); starts from the state at t_n. */
PetscErrorCode FsiSolidSolveStep(FsiSolid s, PetscReal t, PetscReal dt);
/* The last solution becomes the state at t_{n+1}. The first accepted step of a run with
   interface_prestress (svk, interface_prestress_stiffness) also solves for the prestress that carries
   that step's interface load (one linear solve; it fails when nothing holds the wall). Collective. */
PetscErrorCode FsiSolidAcceptStep(FsiSolid s);
PetscErrorCode FsiSolidGetStats(FsiSolid s, FsiSolidStats *st);
/* The state file (common/fsistate.h): the accepted u, v, a at every vertex (ndof per vertex, in
   mesh-file order), the interface prestress's nodal force if there is one, time = the accepted
   state's physical time. FsiSolidReadState (after FsiSolidSetUp, before the first solve) makes the
   file's state the state at t_n, so that the next step continues the run that wrote it. */
PetscErrorCode FsiSolidWriteState(FsiSolid s, const char path[], PetscReal time);
PetscErrorCode FsiSolidReadState(FsiSolid s, const char path[]);
/* Total energy terms of the current iterate: 1/2 V^T M V and the stored energy. */
PetscErrorCode FsiSolidComputeEnergy(FsiSolid s, PetscReal *kinetic, PetscReal *strain);
/* Displacement component `comp` at the vertex nearest to X (reference), the same on all ranks. */
PetscErrorCode FsiSolidProbe(FsiSolid s, const PetscReal X[3], PetscInt comp, PetscReal *value);
/* Radial displacement (about the z axis) over the nodes of a group: mean, min and max. */
PetscErrorCode FsiSolidRadialDisplacement(FsiSolid s, const char group[], PetscReal *mean, PetscReal *min,
                                          PetscReal *max);

/* Output: HDF5/XDMF fields (displacement, velocity, pressure for the mixed form; Cauchy stress and
   mean stress per cell) under dir, and a CSV row per call to FsiSolidWriteCSV. */
PetscErrorCode FsiSolidOutputOpen(FsiSolid s, const char dir[]);
/* A continued run: the largest displacement in the rows its solid.csv carries (0 otherwise). */
PetscErrorCode FsiSolidGetHistoryMaxDisplacement(FsiSolid s, PetscReal *umax);
PetscErrorCode FsiSolidWriteOutput(FsiSolid s, PetscInt step, PetscReal time, PetscReal wall_seconds);
/* -solid_output_every (0: fields only at the end; the CSV gets every step). */
PetscErrorCode FsiSolidGetOutputEvery(FsiSolid s, PetscInt *every);

/* Material parameters as set (E, nu, rho), and the applied pressure. Not collective. */
PetscErrorCode FsiSolidGetMaterial(FsiSolid s, PetscReal *E, PetscReal *nu, PetscReal *rho);
PetscErrorCode FsiSolidGetPressure(FsiSolid s, PetscReal *p, const char **group);
/* What holds the wall besides its fixed groups: the elastic support's stiffness (Pa/m, 0 without one)
   and its group, and whether the first interface load is carried as a prestress. Not collective. */
PetscErrorCode FsiSolidGetWallModel(FsiSolid s, PetscReal *support_stiffness, const char **support_group, PetscBool *prestress);
PetscErrorCode FsiSolidGetDM(FsiSolid s, DM *dm);
/* Displacement of every vertex this rank owns, with its rank-independent global id (the vertex number
   in the serial mesh). Arrays allocated with PetscMalloc; free with PetscFree. */
PetscErrorCode FsiSolidGetNodalDisplacement(FsiSolid s, PetscInt *n, PetscInt **gids, PetscReal **u);
/* The fsi-solid executable's run (solidrun.c): the component on the adapter API, from the options to
   summary.json; between FsiInitialize and FsiFinalize. */
PetscErrorCode FsiSolidRun(void);
