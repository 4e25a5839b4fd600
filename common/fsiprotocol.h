/* The coupling protocol between the coupler and the components (internal to libfsicommon and the
 * coupler; a component only sees fsiparticipant.h).
 *
 * Start-up (all over MPI_COMM_WORLD, in FsiInitialize / FsiParticipantSetUp):
 *   1. every process contributes {appnum, role} to an MPI_Allgather: everyone knows who is there;
 *   2. each component's leader (its rank 0) sends an FsiHelloMsg to the coupler's leader;
 *   3. the coupler checks the scene and answers each leader with an FsiSetupMsg (remote leaders,
 *      tags for MPI_Intercomm_create, or a reason to stop), which the leader broadcasts;
 *   4. intercommunicators are created in a fixed order: coupler<->fluid, coupler<->solid,
 *      coupler<->meshmotion, then fluid<->meshmotion (direct, for the volume mesh displacement);
 *   5. every rank of a component sends its interface nodes (count, global ids, coordinates) to the
 *      coupler over the intercommunicator; the coupler matches the nodes of the components and
 *      answers with an FsiCommandMsg FSI_CMD_READY; a mismatch is the coupler's error, which ends the
 *      job (FsiAbort: its line, then MPI_Abort), so the components see no answer but the job's end.
 * Then each written field's initial values, and the loop of commands: the coupler sends an
 * FsiCommandMsg to every rank of a component, followed for FSI_CMD_ITERATE by that rank's part of
 * each field the component reads (in field declaration order, values in the rank's node order);
 * after the solve every rank sends its part of each field it writes. An abort travels on its own tag
 * so that it is seen by a process that waits for something else.
 */
#pragma once
#include "fsiparticipant.h"

enum {
  FSI_TAG_HELLO = 7101,
  FSI_TAG_SETUP,
  FSI_TAG_NODES,
  FSI_TAG_CMD,
  FSI_TAG_ABORT,
  FSI_TAG_SUMMARY,
  FSI_TAG_INTERCOMM = 7200, /* + pair index */
  FSI_TAG_FIELD     = 7300  /* + field index */
};

typedef enum {
  FSI_CMD_READY = 0,
  FSI_CMD_BEGIN_STEP,
  FSI_CMD_ITERATE,
  FSI_CMD_ACCEPT,
  FSI_CMD_FINISH,
  FSI_CMD_ABORT
} FsiCommand;

#define FSI_REASON_LEN 512

typedef struct {
  int role, version, nranks, nfields;
  char name[FSI_NAME_LEN];
  char field_name[FSI_MAX_FIELDS][FSI_NAME_LEN];
  int field_ncomp[FSI_MAX_FIELDS];
  int field_dir[FSI_MAX_FIELDS];
} FsiHelloMsg;

typedef struct {
  int ok;
  int leader[FSI_NUM_ROLES]; /* world rank of each role's leader, -1 if absent */
  int tag[FSI_NUM_ROLES];    /* tag of the intercommunicator coupler<->role */
  int peer_tag;              /* tag of fluid<->meshmotion */
  char reason[FSI_REASON_LEN];
} FsiSetupMsg;

typedef struct {
  int command, step, iteration, pad;
  double time, dt;
  char reason[FSI_REASON_LEN];
} FsiCommandMsg;

typedef struct {
  int appnum, role;
} FsiProcInfo;

/* Internal helpers shared by participant and coupler (fsiinit.c, fsiwait.c). */
PetscErrorCode FsiGetProcTable(const FsiProcInfo **table, int *size);
PetscErrorCode FsiGetTimeout(PetscReal *seconds);
PetscErrorCode FsiGetPollMax(long *ns);
/* Sleep-poll until all requests complete, or until the timeout (FsiGetTimeout) with an error naming
   `what`. With `aborted` given, an FSI_TAG_ABORT message (a component's FSI_CMD_ABORT, sent by its
   abort hook) arriving from any source on one of the nwatch communicators `watch` (MPI_COMM_NULL
   entries skipped) ends the wait: *aborted = PETSC_TRUE and *abort_msg holds it, reason included;
   the pending requests are left behind. */
PetscErrorCode FsiPollAll(int n, MPI_Request reqs[], int nwatch, const MPI_Comm watch[], const char what[],
                          PetscBool *aborted, FsiCommandMsg *abort_msg);
/* Called when this process is about to die: sig is 0 for an error, else the signal. */
void FsiSetAbortHook(void (*hook)(const char *reason, int sig, void *ctx), void *ctx);
/* Another process already printed the error line: stay quiet, remember `line` for summary.json. */
void FsiMarkReported(const char *line);
PetscBool FsiErrorWasReported(void);
const char *FsiLastErrorLine(void);
/* Writes dir/summary.json (through a temporary file and a rename): status, steps, wall_seconds,
   reason when given, then extra_json (lines of `  "key": value` joined by ",\n"). */
PetscErrorCode FsiWriteSummaryJSON(const char dir[], const char *status, const char *reason, PetscInt steps,
                                   PetscReal wall_seconds, const char *extra_json);
/* CPU time (user + system) of this process so far, in seconds. */
double FsiCPUSeconds(void);
/* A duration for a progress line: "0.35 s", "12.5 min", "2.1 h". */
void FsiFormatSeconds(double s, char buf[], size_t len);
