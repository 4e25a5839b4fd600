/* The MeshMotion object's data, shared by the files of meshmotion/ (not a public header). */
#pragma once
#include "meshmotion.h"
#include "mmelement.h"
#include <petscksp.h>

#define MM_MAX_GROUPS 8

typedef enum { MM_VERTEX_FREE = 0, MM_VERTEX_SLIP, MM_VERTEX_FIXED, MM_VERTEX_WALL } MMVertexType;

/* A time profile s(t) of the prescribed motion, registered by name (mmprescribed.c). */
typedef PetscReal (*MMTimeProfile)(PetscReal t, PetscReal period);

typedef struct {
  char type[64]; /* none, sine, ramp, ... (MMTimeProfile registry) */
  MMTimeProfile profile;
  PetscReal radial; /* m: wall moves by radial s(t) along the outward radius */
  PetscReal bend;   /* m: wall moves by bend s(t) sin(pi xi) along bend_direction */
  PetscReal period; /* s */
  PetscReal origin[3], axis[3], bend_direction[3];
  PetscReal smin, smax; /* axial extent of the wall (xi = (s - smin)/(smax - smin)) */
} MMPrescribed;

struct _p_MeshMotion {
  MPI_Comm comm;
  PetscMPIInt rank, size;
  char mesh_file[PETSC_MAX_PATH_LEN];
  char wall[64];
  char *slip[MM_MAX_GROUPS], *fixed[MM_MAX_GROUPS];
  PetscInt nslip, nfixed;
  PetscBool slip_set;
  MMElasticity elas;
  PetscReal poisson;
  MMPrescribed motion;

  DM dm, udm; /* the mesh, and its clone with 3 unknowns per vertex */
  DMPolytopeType ct;
  PetscInt vStart, vEnd, cStart, cEnd, nv, nc, nen;
  PetscInt *cell_vertices; /* nen per local cell: local vertex index v - vStart */
  PetscReal *X0;           /* 3 per local vertex: the mesh file's coordinates */
  PetscReal *u, *u_new;    /* 3 per local vertex: displacement at t_n, and from the last solve */
  PetscReal *u_matrix;     /* 3 per local vertex: the displacement the matrix was assembled at */
  PetscReal *J_initial;    /* per local cell: FsiMeshCellMinJacobian of the initial mesh */
  PetscReal      *q_initial;     /* per local cell: its quality in the initial mesh */
  PetscInt *vtype;         /* MMVertexType per local vertex */
  PetscReal *R;            /* 9 per local vertex: rotation [n t1 t2] (columns) of slip nodes */
  PetscInt nwall, *wall_vertex, *wall_gid;
  PetscReal *wall_coords;
  PetscInt nbc, *bc_rows, *bc_local; /* Dirichlet unknowns this rank owns: global rows, index in the global Vec */

  Mat A, Abc;
  Vec b, du, xbc, du_local;
  KSP ksp;
  PetscReal diag;
  PetscInt matrix_lag, matrix_age; /* the matrix is assembled every matrix_lag steps; steps since (MeshMotionBeginStep) */
  PetscBool matrix_saved;          /* a continued run: its first step assembles at u_matrix, the state's (MeshMotionReadState) */
  PetscInt assemblies;             /* how many times */

  MeshMotionStats last, initial;
  PetscBool step_begun;
  PetscLogEvent ev_assembly, ev_solve, ev_quality;
};

PetscErrorCode MMPrescribedSetFromOptions(MeshMotion mm);
PetscErrorCode MMPrescribedSetUp(MeshMotion mm);
