/* fsi-fluid: the DSD/SST space-time Navier-Stokes solver on a DMPlex (seed section 2.1), with its
 * boundary conditions (Dirichlet inflow profiles, no-slip walls that move with the mesh, zero-traction
 * and RC/RCR Windkessel outlets), wall shear stress and the consistent interface force.
 *
 *   FluidSolver fs;
 *   FluidSolverCreate(PETSC_COMM_WORLD, &fs);
 *   FluidSolverSetFromOptions(fs);            // options -fluid_*: mesh, physics, boundary conditions
 *   FluidSolverSetUp(fs);                     // matrix, SNES/KSP (prefix fluid_), initial condition
 *   for each step:
 *     FluidSolverBeginStep(fs, t_n, dt);      // state at t_n is kept; mesh at t_{n+1} = mesh at t_n
 *     [FluidSolverSetMeshDisplacement(fs, d)] // coupled / prescribed motion: positions at t_{n+1}
 *     FluidSolverSolveStep(fs);               // Newton on the slab (may be called again: iterations)
 *     FluidSolverGetWallForce(fs, f);         // nodal force of the fluid on the wall nodes, N
 *     FluidSolverAcceptStep(fs);              // t_{n+1} becomes t_n, post-processing, output
 *   FluidSolverDestroy(&fs);
 *
 * Unknowns: 8 per mesh vertex, block size 8, in stkernel.h's layout (u, p at t_n^+ then t_{n+1}^-).
 * Dirichlet rows (velocity at inlet and wall nodes, both time levels) are replaced by identity rows,
 * so the block structure survives. Windkessel outlets add one rank-one term per outlet to the Newton
 * Jacobian (p^{n+1} depends on the outlet flux); the operator is then a shell (assembled part plus
 * the rank-one terms) and the preconditioner is built from the assembled part.
 *
 * All functions are collective on the solver's communicator.
 */
#pragma once
#include <petscsnes.h>
#include "fsiparticipant.h"

#define FLUID_MAX_OUTLETS 16

typedef struct _p_FluidSolver *FluidSolver;

/* What the last accepted step produced (values valid on every rank). */
typedef struct {
  PetscInt  step;
  PetscReal time; /* t_{n+1} */
  PetscReal inlet_flow;
  PetscReal inlet_pressure; /* Pa, the area mean of the pressure over the inlet, over the slab (its two levels' mean) */
  PetscInt  noutlets;
  /* outlet_pressure: a Windkessel's at t_{n+1}, a zero-traction outlet's area mean over the slab;
     outlet_pressure_mean: either over the slab, what inlet_pressure is compared with (the pressure drop) */
  PetscReal outlet_flow[FLUID_MAX_OUTLETS], outlet_pressure[FLUID_MAX_OUTLETS], outlet_pressure_mean[FLUID_MAX_OUTLETS];
  PetscReal max_wss;                    /* Pa, over the wall nodes */
  PetscInt  newton_iterations, linear_iterations;
  PetscReal seconds;                    /* wall time of the step's solves */
  /* verification against the straight-pipe analytic solution (-fluid_verify pipe), else -1 */
  PetscReal velocity_error_rel, wss_error_rel, wss_error_rms_rel, pressure_gradient_error_rel;
  /* the coupler's wall force there (the slab mean): its axial total over the wall's area against the
     analytic WSS at mid-slab, relative; else -1 */
  PetscReal wall_force_error_rel;
  /* uniform flow U = fluid_wall_velocity (-fluid_verify uniform), else -1: max over the nodes and both
     time levels of |u - U| / |U|, and the pressure's spread (max - min) / (rho |U|^2) */
  PetscReal uniform_deviation_rel, uniform_pressure_deviation_rel;
  PetscReal max_mesh_displacement; /* largest |x_{n+1} - x_file| over the nodes (m) */
  PetscReal volume;                /* of the fluid mesh at t_{n+1} (m^3): the lumen's */
} FluidStepReport;

PetscErrorCode FluidSolverCreate(MPI_Comm comm, FluidSolver *fs);
PetscErrorCode FluidSolverSetFromOptions(FluidSolver fs);
PetscErrorCode FluidSolverSetUp(FluidSolver fs);
PetscErrorCode FluidSolverBeginStep(FluidSolver fs, PetscReal t, PetscReal dt);
/* Displacement of every local vertex (3 per vertex, index v - vStart, from the mesh file's positions)
   at t_{n+1}. */
PetscErrorCode FluidSolverSetMeshDisplacement(FluidSolver fs, const PetscReal disp[]);
PetscErrorCode FluidSolverSolveStep(FluidSolver fs);
PetscErrorCode FluidSolverAcceptStep(FluidSolver fs, FluidStepReport *report);
PetscErrorCode FluidSolverDestroy(FluidSolver *fs);

/* The mesh (DMPlex from FsiMeshLoad) and the number of local vertices. */
PetscErrorCode FluidSolverGetDM(FluidSolver fs, DM *dm, PetscInt *nvertices);
/* The wall nodes this rank owns (sorted by global id): local vertex points, global ids, coordinates.
   Borrowed arrays. */
PetscErrorCode FluidSolverGetWallNodes(FluidSolver fs, PetscInt *n, const PetscInt **vertices, const PetscInt **gids,
                                       const PetscReal **coords);
/* Force of the fluid on each owned wall node (3 per node, in GetWallNodes' order), N, slab mean. */
PetscErrorCode FluidSolverGetWallForce(FluidSolver fs, PetscReal force[]);

/* The run: participant loop, CSV, HDF5 output and summary (fluidrun.c). */
PetscErrorCode FluidRun(void);
