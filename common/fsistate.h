/* State files: what a component needs to continue a run from where an earlier one stopped.
 *
 * A run continued from a folder (`continue_from: DIR`, top-level key, or -continue_from DIR) starts
 * every component it runs from that component's `<role>-state.h5` in DIR, at the time stored there:
 *   fluid-state.h5       the flow (fluid/fluidrestart.c), and the mesh's displacement when it moved
 *   solid-state.h5       the wall's Newmark state u, v, a and its interface prestress (solid/)
 *   meshmotion-state.h5  the mesh displacement (meshmotion/)
 *   coupler-state.h5     the predictor's history and the acceleration's columns (coupler/)
 * Every component writes its file at the end of a run and every `checkpoint_interval` steps
 * (top-level key, default 0: at the end only); the file it replaces stays as
 * `<role>-state-previous.h5`. A run killed while its components write one step's files leaves some
 * at that step and some at the one before: the continued run takes the latest step every component
 * has (FsiGetContinueState), and a component whose file's time is not the coupler's stops with one
 * line that says so. The continued run's own folder holds the whole history: its CSV files and XDMF
 * indexes carry the earlier run's rows and output steps up to there (common/fsioutput.h), its steps
 * are numbered on from `history_steps`, and its summary figures are over the whole run.
 *
 * Layout (one serial HDF5 file, written by rank 0 under a temporary name and renamed when complete):
 * attributes `time` (physical, s: t_{n+1} of the last accepted step), `step` (the steps of the run
 * that wrote it) and `history_steps` (the
 * steps since the first run of the chain of continued runs began: every run's own output numbers its
 * steps and files on from there, so that a continued run's folder holds the whole history); nodal
 * datasets [nglobal, ncomp] in global-id order (mesh-file vertex order, so that any number of ranks
 * reads them); plain arrays [n] of rank 0.
 *
 *   FsiState st;
 *   FsiStateCreate(comm, path, time, step, &st);          // collective
 *   FsiStateWriteNodal(st, "velocity", ng, nown, owned_gids, 3, values);
 *   FsiStateCommit(&st);                                   // closes and renames
 *
 *   FsiStateOpen(comm, path, &st);                          // one line if missing or unreadable
 *   FsiStateGetTime(st, &time, &step);
 *   FsiStateReadNodal(st, "velocity", ng, nlocal, local_gids, 3, values);  // any local nodes
 *   FsiStateClose(&st);
 */
#pragma once
#include "fsiparticipant.h"
#include <hdf5.h>

typedef struct _p_FsiState *FsiState;

PetscErrorCode FsiStateCreate(MPI_Comm comm, const char path[], PetscReal time, PetscInt step, FsiState *st);
/* n nodes of this rank by global id in [0, nglobal) (a node on at most one rank; rows no rank gives
   are zero), ncomp values each. */
PetscErrorCode FsiStateWriteNodal(FsiState st, const char name[], PetscInt nglobal, PetscInt n, const PetscInt gids[],
                                  PetscInt ncomp, const PetscReal values[]);
/* n values of rank 0 (the other ranks' are not used). */
PetscErrorCode FsiStateWriteArray(FsiState st, const char name[], PetscInt n, const PetscReal values[]);
PetscErrorCode FsiStateCommit(FsiState *st);

PetscErrorCode FsiStateOpen(MPI_Comm comm, const char path[], FsiState *st);
PetscErrorCode FsiStateGetTime(FsiState st, PetscReal *time, PetscInt *step);
/* Whether the file holds dataset `name` (collective). */
PetscErrorCode FsiStateHas(FsiState st, const char name[], PetscBool *has);
/* Any n nodes of this rank (owned and ghost) by global id; an error naming the file if the dataset is
   missing, of another size (a state of another mesh) or not finite. */
PetscErrorCode FsiStateReadNodal(FsiState st, const char name[], PetscInt nglobal, PetscInt n, const PetscInt gids[],
                                 PetscInt ncomp, PetscReal values[]);
/* n values on every rank; an error if missing or of another length. */
PetscErrorCode FsiStateReadArray(FsiState st, const char name[], PetscInt n, PetscReal values[]);
/* The length of array `name` (-1 if missing). */
PetscErrorCode FsiStateGetArrayLength(FsiState st, const char name[], PetscInt *n);
PetscErrorCode FsiStateClose(FsiState *st);

/* The continued run: whether continue_from is given, and the state file of `role` in it: of the
   latest step for which every component of this job (the roles in the process table) has one, the
   current file or the generation before (an error naming the folder and the files' times if none). */
PetscErrorCode FsiGetContinueState(FsiRole role, char path[], size_t len, PetscBool *set);
/* The same choice for the components `present` (the launcher's, before they start); *time (if not
   NULL) is the chosen step's. */
PetscErrorCode FsiContinueChoose(const char dir[], const PetscBool present[], FsiRole role, char path[], size_t len, PetscReal *time);
/* Renames a finished tmp file to path, keeping the file it replaces as <path>-previous.h5. */
PetscErrorCode FsiStateCommitFile(MPI_Comm comm, const char tmp[], const char path[]);
/* The history a continued run goes on from, for this process's role: whether continue_from is set,
   its folder (dir may be NULL), the time of the step it continues from and the steps up to there
   (attribute history_steps of its state file; 0 and 0 for a run that continues nothing). Read once
   and cached; not collective. A step s of the continued run is step steps + s of the history. */
PetscErrorCode FsiGetContinueHistory(PetscBool *set, char dir[], size_t len, PetscReal *time, PetscInt *steps);
/* The history once FsiGetContinueHistory has read it (1), else 0: no HDF5, no PETSc (summary.json's
   writer calls it, also on an error path). */
int FsiContinueHistoryKnown(long long *steps, const char **dir);
/* checkpoint_interval: a state file every that many steps (0: at the end only). */
PetscErrorCode FsiGetCheckpointInterval(PetscInt *every);
/* Whether a state file is due after this run's run_steps-th step: every checkpoint_interval steps of
   the whole history (a continued run's too, so that it checkpoints at the uninterrupted run's steps). */
PetscErrorCode FsiCheckpointDue(PetscInt run_steps, PetscBool *due);
/* Whether two times are those of one step (1e-9 relative; a CSV's %.10g is within it). */
PetscBool FsiSameTime(double a, double b);
/* The time stored in a state file (not collective). */
PetscErrorCode FsiStateFileTime(const char path[], PetscReal *time);
/* The n nodes' values of every rank gathered on rank 0 into global-id order: *all = [nglobal, ncomp]
   (rows no rank gives are zero) on rank 0, NULL elsewhere; free with PetscFree. */
PetscErrorCode FsiGatherNodal(MPI_Comm comm, PetscInt nglobal, PetscInt n, const PetscInt gids[], PetscInt ncomp,
                              const PetscReal values[], PetscReal **all);
/* Serial HDF5 helpers of the state files (rank 0's): a dataset of doubles, an attribute of n values
   of a type (n = 1: a scalar). 0 on success, -1 on an HDF5 error. */
int FsiH5WriteDoubles(hid_t file, const char name[], int rank, const hsize_t dims[], const double *data);
int FsiH5WriteAttribute(hid_t file, const char name[], hid_t type, hsize_t n, const void *value);
