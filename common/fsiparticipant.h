/* The adapter API: what a solver calls to become a component of a coupled run.
 *
 * In the spirit of preCICE's participant API. A component
 *
 *   FsiInitialize(&argc, &argv, FSI_ROLE_SOLID, "my-solid", help);   // MPI, PETSc, case file
 *   FsiParticipantCreate(PETSC_COMM_WORLD, &p);
 *   FsiParticipantSetInterface(p, n, gids, coords);                   // nodes this rank owns
 *   FsiParticipantAddField(p, "force", 3, FSI_FIELD_READ);
 *   FsiParticipantAddField(p, "displacement", 3, FSI_FIELD_WRITE);
 *   FsiParticipantSetUp(p);                                           // handshake, intercommunicators
 *   FsiCheckOptionsLeft("solid_");                                    // typos in the case are errors
 *   FsiParticipantWriteField(p, "displacement", d0);                  // initial interface data
 *   FsiParticipantInitialize(p);
 *   for (;;) {
 *     FsiAction a; FsiStepInfo s;
 *     FsiParticipantNextAction(p, &a, &s);
 *     if (a == FSI_ACTION_BEGIN_STEP) save the state at t_n;
 *     if (a == FSI_ACTION_ITERATE)    { FsiParticipantReadField(...); solve from t_n; FsiParticipantWriteField(...); }
 *     if (a == FSI_ACTION_ACCEPT)     advance the state to t_{n+1}, write output;
 *     if (a == FSI_ACTION_FINISH)     break;
 *   }
 *   FsiParticipantSummaryAdd(p, "max_displacement_m", dmax);
 *   FsiParticipantDestroy(&p);
 *   FsiFinalize();
 *
 * Interface nodes are identified by a global id (unique within the component) and their coordinates;
 * each node is owned by exactly one rank of the component. The coupler matches the nodes of different
 * components by coordinates. Field values are stored node by node, `ncomp` values per node, in the
 * order in which this rank declared its nodes. SI units: forces in newtons, displacements in metres.
 *
 * What the coupler expects of the fields (the stock components' conventions):
 *   - "force": the force the fluid exerts on each interface node (N; the wall is pushed outward by a
 *     pressure), the consistent nodal reaction of the flow over the step (fluid/stkernel.h);
 *   - "displacement": the wall's total displacement from the mesh file's positions at t_{n+1} (m),
 *     not an increment;
 *   - every field the solid role writes is the coupling's unknown: it is accelerated (IQN-ILS,
 *     Aitken, relaxation) and must converge to rtol. A solid cannot publish diagnostic fields through
 *     the coupler (put them in its own output or in summary.json);
 *   - the values written before FsiParticipantInitialize() are the first iteration's (the initial
 *     state): not written, they are zero;
 *   - Read/Write/SetInterface copy the arrays (the caller keeps its own). A field written goes out
 *     at the next FsiParticipantNextAction(): write in ITERATE, not in ACCEPT.
 *   - At ACCEPT, info holds the step just converged (t_n, dt) and `iteration` the number of its block
 *     iterations; at FINISH, info is the last step's in a coupled run (the run ended at its time + dt),
 *     and in a standalone run the same with step = the number of steps run.
 *
 * Waiting: a process waits for a peer at most `cpl: {timeout}` seconds (the coupler; components
 * 2 timeout + 5, so that the coupler is the one to say who hangs), then the job ends with a line
 * naming what it waited for. The default, 1800 s, leaves room for a large mesh's set-up; a new
 * adapter is best tried with `-cpl_timeout 10`.
 *
 * Without a coupler in the MPI job (a scene of one component, e.g. a rigid wall), the same loop runs:
 * FsiParticipantNextAction() then drives the time loop itself from the case keys `time_dt` and
 * `time_steps` (one ITERATE per step), and FsiParticipantDestroy() writes summary.json.
 *
 * Times are physical: step n runs from t_n = time_start + n dt (case key `time: {start: ...}`,
 * default 0; the coupler sends the same t_n), so a run that continues another (a fluid started from
 * its state file) keeps one clock in every component's output.
 *
 * All functions are collective on the component's communicator unless said otherwise.
 */
#pragma once
#include <petscsys.h>

/* PETSc 3.18 (Debian 12) predates PETSC_SUCCESS; newer PETSc defines it. */
#if PETSC_VERSION_LT(3, 19, 0)
#define PETSC_SUCCESS 0
#endif

#define FSI_PROTOCOL_VERSION 1
#define FSI_MAX_FIELDS 8
#define FSI_NAME_LEN 64

typedef enum { FSI_ROLE_COUPLER = 0, FSI_ROLE_FLUID, FSI_ROLE_SOLID, FSI_ROLE_MESHMOTION, FSI_NUM_ROLES } FsiRole;
extern const char *const FsiRoleNames[]; /* "coupler", "fluid", "solid", "meshmotion" */

typedef enum { FSI_FIELD_READ = 0, FSI_FIELD_WRITE } FsiFieldDirection;

typedef enum {
  FSI_ACTION_BEGIN_STEP = 0, /* a new step: keep the state at t_n */
  FSI_ACTION_ITERATE,        /* solve the step from the state at t_n with the fields just received */
  FSI_ACTION_ACCEPT,         /* the coupled step converged: advance to t_{n+1}, write output */
  FSI_ACTION_FINISH          /* the run is over */
} FsiAction;

typedef struct {
  PetscInt step;      /* index n of the step from t_n to t_{n+1}, from 0 */
  PetscReal time;     /* t_n = time_start + n dt */
  PetscReal dt;       /* t_{n+1} - t_n */
  PetscInt iteration; /* block iteration k within the step, from 0 */
} FsiStepInfo;

typedef struct _p_FsiParticipant *FsiParticipant;

/* Process start-up for every executable of the framework: splits MPI_COMM_WORLD by MPI_APPNUM,
   sets PETSC_COMM_WORLD to this component's communicator, initialises PETSc, reads the case file
   (the first argument not starting with '-') with PetscOptionsInsertFileYAML, then lets the command
   line override it. Installs the one-line error reporting: `error: <name>: <what> (<where>)`. */
PetscErrorCode FsiInitialize(int *argc, char ***argv, FsiRole role, const char name[], const char help[]);
PetscErrorCode FsiFinalize(void);
/* Called by main() when a PetscCall chain failed: tells the coupler (so that the whole job stops and
   summary.json says why), then ends the MPI job with a non-zero exit code. Never returns. */
void FsiAbort(PetscErrorCode ierr);

/* The case file's path (NULL when none was given), this component's role and name. Not collective. */
const char *FsiCaseFile(void);
/* Where an option was given, for messages: "on the command line", "in <the case file>", or "by default"
   when it was given nowhere. */
const char *FsiOptionOrigin(const char name[]);
/* What the component is doing ("reading the mesh file F (key fluid: mesh)"), put before the message of
   an error raised inside it (PETSc's own messages name no file); NULL clears it. Not collective. */
void FsiSetErrorContext(const char *context);
FsiRole FsiGetRole(void);
const char *FsiGetName(void);
/* The output folder (case key `output`, option -output), created if missing. */
PetscErrorCode FsiGetOutputDir(char dir[], size_t len);
/* A file named in the case (a key ending in `mesh` or `file`): relative paths are relative to the
   case file's folder, so that a case runs from any working directory; one given on the command line
   is relative to the working directory (FsiInitialize makes it absolute). Not collective. */
PetscErrorCode FsiResolvePath(const char path[], char out[], size_t len);
/* Whether a key names a file: it ends in `mesh` or `file` (any case). */
PetscBool FsiIsFileKey(const char key[]);
/* Tell the error reporting which step is running, so that messages name it. Not collective. */
#define FSI_STEP_END (-2) /* FsiSetCurrentStep: the run is over (its summaries are being collected) */
void FsiSetCurrentStep(PetscInt step);
PetscInt FsiGetCurrentStep(void);

/* Reports every option under `prefix` (e.g. "fluid_") that nothing has queried, as an error naming
   the key and the case file. Call it after all objects were set up from options. */
PetscErrorCode FsiCheckOptionsLeft(const char prefix[]);
/* The key of cands (NULL-terminated) nearest to name, within FsiCheckOptionsLeft's edit distance
   (1 or 2, by the name's length), into out; "" when none is that near. */
void FsiKeyNearest(const char name[], const char *const cands[], char out[], size_t len);
/* Whether a command-line word names a case file (no leading '-', ending in .yaml or .yml). */
PetscBool FsiIsCaseFileName(const char a[]);
/* For a message that a required key is missing: "; KEY2 is given in CASE: a misspelling of KEY?" when
   an unused option is within 2 edits of key (mseh for mesh), else "". A static buffer. */
const char *FsiMissingKeyHint(const char key[]);
/* Keys read under a prefix made at run time (an outlet's "fluid_<name>_" with its tails "model",
   "resistance", ...; tails NULL-terminated, kept, not copied): FsiCheckOptionsLeft's "did you mean"
   offers them under that prefix, and not under the component's own */
PetscErrorCode FsiAddKeyPrefix(const char sub[], const char *const tails[]);

PetscErrorCode FsiParticipantCreate(MPI_Comm comm, FsiParticipant *p);
PetscErrorCode FsiParticipantSetInterface(FsiParticipant p, PetscInt n, const PetscInt gids[],
                                          const PetscReal coords[]);
PetscErrorCode FsiParticipantAddField(FsiParticipant p, const char name[], PetscInt ncomp, FsiFieldDirection dir);
PetscErrorCode FsiParticipantSetUp(FsiParticipant p);
PetscErrorCode FsiParticipantInitialize(FsiParticipant p);
PetscErrorCode FsiParticipantNextAction(FsiParticipant p, FsiAction *action, FsiStepInfo *info);
PetscErrorCode FsiParticipantReadField(FsiParticipant p, const char name[], PetscReal values[]);
PetscErrorCode FsiParticipantWriteField(FsiParticipant p, const char name[], const PetscReal values[]);
/* Tell the coupler this component cannot go on (NaN, divergence, bad input); the whole job stops with
   `reason` in summary.json and as the component's one error line. Does not return: it ends the
   process with a non-zero exit code (ctest spine-die_api). */
PetscErrorCode FsiParticipantAbort(FsiParticipant p, const char reason[]);
/* Adds a figure to the run's summary.json (flat key -> number). Rank 0's value counts: reduce a
   figure over the ranks first (MPI_Allreduce). */
PetscErrorCode FsiParticipantSummaryAdd(FsiParticipant p, const char key[], PetscReal value);
/* Ends the participant: after FSI_ACTION_FINISH it sends this component's summary figures to the
   coupler (which waits for them before it writes summary.json), or without a coupler writes
   summary.json. FsiFinalize() calls it for a participant still alive; FsiFinalize() before the run's
   FINISH is an error. */
PetscErrorCode FsiParticipantDestroy(FsiParticipant *p);
PetscErrorCode FsiParticipantDestroyActive(void); /* for FsiFinalize() */

/* PETSC_TRUE when a coupler runs this job (otherwise the participant drives its own time loop). */
PetscErrorCode FsiParticipantIsCoupled(FsiParticipant p, PetscBool *coupled);
/* Without a coupler: the participant's clock starts at t0 instead of the case's time_start (a fluid
   continued from its state file's time), so that info.time and the progress line are physical times.
   Between FsiParticipantSetUp() and FsiParticipantInitialize(); an error in a coupled job. */
PetscErrorCode FsiParticipantSetStartTime(FsiParticipant p, PetscReal t0);
/* The case's time_start (physical time of step 0, s; 0 when not given) and whether it was given.
   Not collective. */
PetscErrorCode FsiGetStartTime(PetscReal *t0, PetscBool *set);
/* The direct intercommunicator to another component (fluid <-> meshmotion), MPI_COMM_NULL if that
   role is not in the job. Use FsiWaitAll() on its requests so that waiting does not spin. */
PetscErrorCode FsiParticipantGetPeerComm(FsiParticipant p, FsiRole peer, MPI_Comm *inter);

/* Waits for MPI requests by polling with a back-off sleep (never a spin in MPI_Wait), while watching
   for an abort from the coupler. `what` names the wait in the timeout message. Not collective. */
PetscErrorCode FsiWaitAll(FsiParticipant p, int n, MPI_Request reqs[], const char what[]);
