/* Field output shared by the solvers: HDF5 files with an XDMF index that ParaView opens, and CSV
 * time series.
 *
 *   FsiOutput out;
 *   FsiOutputCreate(dm, "out/solid", "solid", &out);   // writes out/solid/solid-mesh.h5
 *   FsiOutputBeginStep(out, step, time);
 *   FsiOutputAddNodalField(out, "displacement", 3, u);  // one value set per local vertex
 *   FsiOutputAddCellField(out, "stress", 6, s);         // one value set per local cell
 *   FsiOutputEndStep(out);                              // out/solid/solid-000010.h5, solid.xdmf
 *   FsiOutputDestroy(&out);
 *
 * Files: `<name>-mesh.h5` (/coordinates [nv,3], /connectivity [nc,nen] in VTK/XDMF vertex order,
 * /vertex_gid, /cell_gid), one `<name>-<step>.h5` per output step (one dataset per field, [n,ncomp],
 * rows in the order of the mesh file's rows), and `<name>.xdmf`, a temporal collection of all steps
 * written so far. Rows of the mesh file: owned vertices rank by rank (global vertex numbering of
 * DMPlex), cells rank by rank.
 *
 * Every file is written under a temporary name and renamed when complete, so an error never leaves
 * a half-written file behind; the XDMF index is rewritten (the same way) after each step.
 * All functions are collective on the DM's communicator. Meshes of one cell type (tetrahedra or
 * hexahedra, or triangles/quadrilaterals for a surface DM).
 */
#pragma once
#include <petscdmplex.h>

#if PETSC_VERSION_LT(3, 19, 0) && !defined(PETSC_SUCCESS)
#define PETSC_SUCCESS 0
#endif

typedef struct _p_FsiOutput *FsiOutput;

/* Steps numbered from here are a run's closing fields (the fluid's time averages at its last step's
   time), not one of its steps: a continued run does not carry them. */
#define FSI_OUTPUT_FINAL_STEP 1000000

PetscErrorCode FsiOutputCreate(DM dm, const char dir[], const char name[], FsiOutput *out);
PetscErrorCode FsiOutputBeginStep(FsiOutput out, PetscInt step, PetscReal time);
/* values: ncomp per local vertex (point v at (v - vStart) * ncomp); only owned vertices are written.
   ncomp 1 is a scalar, 3 a vector, 6 a symmetric tensor (xx yy zz xy yz xz), 9 a tensor. */
PetscErrorCode FsiOutputAddNodalField(FsiOutput out, const char field[], PetscInt ncomp, const PetscReal values[]);
/* values: ncomp per local cell (cell c at (c - cStart) * ncomp). */
PetscErrorCode FsiOutputAddCellField(FsiOutput out, const char field[], PetscInt ncomp, const PetscReal values[]);
PetscErrorCode FsiOutputEndStep(FsiOutput out);
PetscErrorCode FsiOutputDestroy(FsiOutput *out);

/* A CSV time series: a header line, then one line per FsiCsvWriteRow (values from rank 0, "%.10g").
   Lines are written whole and flushed, so after an error the file ends with the last complete row.
   Collective on comm (rank 0 writes). */
typedef struct _p_FsiCsv *FsiCsv;
PetscErrorCode FsiCsvCreate(MPI_Comm comm, const char path[], PetscInt ncols, const char *const columns[], FsiCsv *csv);
PetscErrorCode FsiCsvWriteRow(FsiCsv csv, const PetscReal values[]);
PetscErrorCode FsiCsvDestroy(FsiCsv *csv);

/* A continued run (continue_from, common/fsistate.h): its folder holds the whole history.
   - FsiCsvCreate copies the rows of the same file in the continue_from folder up to the time the run
     continues from (when its columns are this run's), and numbers this run's steps on from there
     (column `step` + the history's steps; a row at a time already there is not written again).
   - FsiOutputCreate brings the continue_from folder's output steps up to that time into this folder
     (their files hard-linked, or rewritten when this run's mesh file orders the rows otherwise) and
     numbers this run's steps on; a step written again replaces the old entry.
   Either notes on stderr when the old file is missing or does not match (this run's steps only).
   FsiCsvGetCarried: the carried rows of a column (count, maximum, sum; 0 if none), for figures over
   the whole history. FsiContinueCounterpart: path's file in the continue_from folder (*has false
   when the run continues nothing, or continues into that folder itself: nothing to carry, the steps
   still number on), with the time and history steps of FsiGetContinueHistory. */
PetscErrorCode FsiCsvGetCarried(FsiCsv csv, const char column[], PetscInt *n, PetscReal *max, PetscReal *sum);
/* The carried rows' values of k named columns, *values = [n, k] on every rank (NAN where a row had
   none); free with PetscFree. Collective on the CSV's communicator. */
PetscErrorCode FsiCsvGetCarriedRows(FsiCsv csv, PetscInt k, const char *const columns[], PetscInt *n, PetscReal **values);
PetscErrorCode FsiContinueCounterpart(const char path[], char old[], size_t len, PetscBool *has, PetscReal *time, PetscInt *steps);

/* Renames `tmp` to `path` on rank 0 after all ranks reached this point. Collective. */
PetscErrorCode FsiOutputCommitFile(MPI_Comm comm, const char tmp[], const char path[]);
