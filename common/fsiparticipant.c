/* The participant side of the coupling protocol (fsiprotocol.h), and the standalone time loop of a
 * component that runs without a coupler. */
#include "fsiprotocol.h"
#include "fsistate.h"
#include <math.h>
#include <signal.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <time.h>
#include <sys/resource.h>

typedef struct {
  char name[FSI_NAME_LEN];
  PetscInt ncomp;
  int dir;
  PetscReal *values; /* n * ncomp, in this rank's node order */
  PetscBool written;
} FsiField;

struct _p_FsiParticipant {
  MPI_Comm comm;
  PetscMPIInt rank, size;
  FsiRole role;
  PetscInt n;
  PetscInt *gids;
  PetscReal *coords;
  int nfields;
  FsiField fields[FSI_MAX_FIELDS];
  PetscBool coupled, is_setup, initialized, finished;
  MPI_Comm cpl;                 /* intercommunicator to the coupler */
  MPI_Comm peer[FSI_NUM_ROLES]; /* direct intercommunicators (fluid <-> meshmotion) */
  FsiAction last;
  FsiStepInfo info;
  /* standalone time loop */
  PetscReal dt, t0; /* time step, time_start */
  PetscInt nsteps;
  double t_start, t_step, loop_wall0, loop_cpu0;
  double loop_wall1, loop_cpu1; /* when the time loop ended (FINISH; 0 before) */
  double loop_wait; /* wall time spent waiting in FsiWaitAll during the time loop (rank 0's) */
  /* summary.json figures, as `  "key": value` lines */
  char *summary;
  size_t summary_len, summary_cap;
  char outdir[PETSC_MAX_PATH_LEN];
};

static FsiParticipant fsi_active; /* for the abort hook */

static PetscErrorCode FsiFindField(FsiParticipant p, const char name[], FsiField **f)
{
  PetscFunctionBeginUser;
  *f = NULL;
  for (int i = 0; i < p->nfields; i++)
    if (!strcmp(p->fields[i].name, name)) *f = &p->fields[i];
  PetscCheck(*f, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "%s declares no interface field named '%s'", FsiGetName(), name);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Abort hook: tell the coupler why this process dies, so that summary.json says it; in a
   standalone run write summary.json here. Called from an error path or a signal handler: plain
   MPI, no PETSc. */
static void FsiParticipantAbortHook(const char *reason, int sig, void *ctx)
{
  FsiParticipant p = (FsiParticipant)ctx;
  if (!p || sig == SIGTERM) return;
  if (p->coupled && p->cpl != MPI_COMM_NULL) {
    FsiCommandMsg msg;
    MPI_Request req;
    int done  = 0;
    double t0 = MPI_Wtime();
    memset(&msg, 0, sizeof msg);
    msg.command = FSI_CMD_ABORT;
    msg.step    = (int)p->info.step;
    snprintf(msg.reason, sizeof msg.reason, "%s", reason ? reason : "unknown error");
    MPI_Isend(&msg, (int)sizeof msg, MPI_BYTE, 0, FSI_TAG_ABORT, p->cpl, &req);
    /* the coupler writes summary.json and ends the job; give it a moment, then go anyway */
    while (!done && MPI_Wtime() - t0 < 3.0) {
      struct timespec ts = {0, 2000000L};
      MPI_Test(&req, &done, MPI_STATUS_IGNORE);
      nanosleep(&ts, NULL);
    }
    {
      struct timespec ts = {0, 500000000L};
      nanosleep(&ts, NULL);
    }
  } else if (!p->coupled && p->outdir[0]) {
    PetscErrorCode ierr = FsiWriteSummaryJSON(p->outdir, "failed", reason, p->info.step < 0 ? 0 : p->info.step,
                                              MPI_Wtime() - p->t_start, p->summary);
    (void)ierr;
  }
}

PetscErrorCode FsiParticipantCreate(MPI_Comm comm, FsiParticipant *p)
{
  FsiParticipant q;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&q));
  q->comm = comm;
  PetscCallMPI(MPI_Comm_rank(comm, &q->rank));
  PetscCallMPI(MPI_Comm_size(comm, &q->size));
  q->role = FsiGetRole();
  q->cpl  = MPI_COMM_NULL;
  for (int r = 0; r < FSI_NUM_ROLES; r++) q->peer[r] = MPI_COMM_NULL;
  q->info.step = -1;
  q->t_start   = MPI_Wtime();
  *p           = q;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantSetInterface(FsiParticipant p, PetscInt n, const PetscInt gids[], const PetscReal coords[])
{
  PetscFunctionBeginUser;
  PetscCheck(!p->is_setup, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "FsiParticipantSetInterface() after FsiParticipantSetUp()");
  PetscCheck(n >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "negative number of interface nodes %" PetscInt_FMT, n);
  PetscCall(PetscFree2(p->gids, p->coords));
  PetscCall(PetscMalloc2(n, &p->gids, 3 * n, &p->coords));
  PetscCall(PetscArraycpy(p->gids, gids, n));
  PetscCall(PetscArraycpy(p->coords, coords, 3 * n));
  p->n = n;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantAddField(FsiParticipant p, const char name[], PetscInt ncomp, FsiFieldDirection dir)
{
  FsiField *f;

  PetscFunctionBeginUser;
  PetscCheck(!p->is_setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "FsiParticipantAddField() after FsiParticipantSetUp()");
  PetscCheck(p->nfields < FSI_MAX_FIELDS, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "more than %d interface fields",
             FSI_MAX_FIELDS);
  PetscCheck(ncomp >= 1 && ncomp <= 9, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "field %s: %" PetscInt_FMT " components", name, ncomp);
  PetscCheck(strlen(name) < FSI_NAME_LEN, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "field name %s too long", name);
  for (int i = 0; i < p->nfields; i++)
    PetscCheck(strcmp(p->fields[i].name, name), PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "field %s declared twice", name);
  f = &p->fields[p->nfields++];
  snprintf(f->name, sizeof f->name, "%s", name);
  f->ncomp = ncomp;
  f->dir   = dir;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiGetStartTime(PetscReal *t0, PetscBool *set)
{
  PetscReal t = 0;
  PetscBool given;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_start", &t, &given));
  PetscCheck(PetscIsNormalReal(t) || t == 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "time_start = %g in %s: the start time must be a finite number of seconds", (double)t,
             FsiCaseFile() ? FsiCaseFile() : "the options");
  { /* a continued run is on its state files' clock */
    char path[PETSC_MAX_PATH_LEN];
    PetscBool cont;
    PetscCall(FsiGetContinueState(FsiGetRole(), path, sizeof path, &cont));
    if (cont) {
      PetscCheck(!given, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                 "time_start is given %s together with continue_from: a continued run starts at the time of its state files; drop time_start",
                 FsiOptionOrigin("time_start"));
      PetscCall(FsiStateFileTime(path, &t));
      given = PETSC_TRUE;
    }
  }
  *t0 = t;
  if (set) *set = given;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantIsCoupled(FsiParticipant p, PetscBool *coupled)
{
  PetscFunctionBeginUser;
  *coupled = p->coupled;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantSetStartTime(FsiParticipant p, PetscReal t0)
{
  PetscFunctionBeginUser;
  PetscCheck(p->is_setup && !p->initialized, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "FsiParticipantSetStartTime() goes between FsiParticipantSetUp() and FsiParticipantInitialize()");
  PetscCheck(!p->coupled, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONGSTATE,
             "FsiParticipantSetStartTime(): in a coupled job the coupler's clock (time_start) is every component's");
  p->t0 = t0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantGetPeerComm(FsiParticipant p, FsiRole peer, MPI_Comm *inter)
{
  PetscFunctionBeginUser;
  *inter = p->peer[peer];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* An abort from the coupler: it has printed the reason and written summary.json. */
static PetscErrorCode FsiParticipantAborted(FsiParticipant p, const FsiCommandMsg *msg)
{
  PetscFunctionBeginUser;
  FsiMarkReported(msg->reason);
  FsiSetAbortHook(NULL, NULL);
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "stopped by the coupler: %s", msg->reason);
}

PetscErrorCode FsiWaitAll(FsiParticipant p, int n, MPI_Request reqs[], const char what[])
{
  PetscBool aborted;
  FsiCommandMsg msg;

  double t0 = MPI_Wtime();

  PetscFunctionBeginUser;
  PetscCall(FsiPollAll(n, reqs, 1, &p->cpl, what, &aborted, &msg));
  if (p->initialized) p->loop_wait += MPI_Wtime() - t0;
  if (aborted) PetscCall(FsiParticipantAborted(p, &msg));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Creates the direct intercommunicator fluid <-> meshmotion: the lower role goes first. */
static PetscErrorCode FsiCreatePeer(FsiParticipant p, FsiRole other, int other_leader, int tag)
{
  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Intercomm_create(p->comm, 0, MPI_COMM_WORLD, other_leader, tag, &p->peer[other]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantSetUp(FsiParticipant p)
{
  const FsiProcInfo *table;
  int wsize, leader[FSI_NUM_ROLES];

  PetscFunctionBeginUser;
  PetscCheck(!p->is_setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "FsiParticipantSetUp() called twice");
  PetscCall(FsiGetProcTable(&table, &wsize));
  for (int r = 0; r < FSI_NUM_ROLES; r++) leader[r] = -1;
  for (int w = wsize - 1; w >= 0; w--) leader[table[w].role] = w;
  p->coupled = leader[FSI_ROLE_COUPLER] >= 0 ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(FsiGetOutputDir(p->outdir, sizeof p->outdir));
  fsi_active = p;
  FsiSetAbortHook(FsiParticipantAbortHook, p);

  if (p->coupled) {
    FsiHelloMsg hello;
    FsiSetupMsg setup;
    MPI_Request req;
    FsiCommandMsg cmd;
    PetscInt64 n64 = p->n;
    MPI_Request reqs[3];
    long long *gids;

    memset(&hello, 0, sizeof hello);
    memset(&setup, 0, sizeof setup);
    hello.role    = p->role;
    hello.version = FSI_PROTOCOL_VERSION;
    hello.nranks  = p->size;
    hello.nfields = p->nfields;
    snprintf(hello.name, sizeof hello.name, "%s", FsiGetName());
    for (int i = 0; i < p->nfields; i++) {
      snprintf(hello.field_name[i], FSI_NAME_LEN, "%s", p->fields[i].name);
      hello.field_ncomp[i] = (int)p->fields[i].ncomp;
      hello.field_dir[i]   = p->fields[i].dir;
    }
    if (!p->rank) {
      PetscCallMPI(
          MPI_Send(&hello, (int)sizeof hello, MPI_BYTE, leader[FSI_ROLE_COUPLER], FSI_TAG_HELLO, MPI_COMM_WORLD));
      PetscCallMPI(MPI_Irecv(&setup, (int)sizeof setup, MPI_BYTE, leader[FSI_ROLE_COUPLER], FSI_TAG_SETUP,
                             MPI_COMM_WORLD, &req));
      PetscCall(FsiPollAll(1, &req, 0, NULL, "the coupler's answer to the handshake", NULL, NULL));
    }
    PetscCallMPI(MPI_Ibcast(&setup, (int)sizeof setup, MPI_BYTE, 0, p->comm, &req));
    PetscCall(FsiPollAll(1, &req, 0, NULL, "the handshake", NULL, NULL));
    if (!setup.ok) {
      FsiMarkReported(setup.reason);
      FsiSetAbortHook(NULL, NULL);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s", setup.reason);
    }
    PetscCallMPI(
        MPI_Intercomm_create(p->comm, 0, MPI_COMM_WORLD, setup.leader[FSI_ROLE_COUPLER], setup.tag[p->role], &p->cpl));
    if (p->role == FSI_ROLE_FLUID && setup.leader[FSI_ROLE_MESHMOTION] >= 0)
      PetscCall(FsiCreatePeer(p, FSI_ROLE_MESHMOTION, setup.leader[FSI_ROLE_MESHMOTION], setup.peer_tag));
    if (p->role == FSI_ROLE_MESHMOTION && setup.leader[FSI_ROLE_FLUID] >= 0)
      PetscCall(FsiCreatePeer(p, FSI_ROLE_FLUID, setup.leader[FSI_ROLE_FLUID], setup.peer_tag));

    /* interface nodes of this rank */
    PetscCall(PetscMalloc1(p->n, &gids));
    for (PetscInt i = 0; i < p->n; i++) gids[i] = (long long)p->gids[i];
    PetscCallMPI(MPI_Isend(&n64, 1, MPIU_INT64, 0, FSI_TAG_NODES, p->cpl, &reqs[0]));
    PetscCallMPI(MPI_Isend(gids, (int)p->n, MPI_LONG_LONG, 0, FSI_TAG_NODES, p->cpl, &reqs[1]));
    PetscCallMPI(MPI_Isend(p->coords, (int)(3 * p->n), MPIU_REAL, 0, FSI_TAG_NODES, p->cpl, &reqs[2]));
    PetscCall(FsiWaitAll(p, 3, reqs, "the coupler to take the interface nodes"));
    PetscCall(PetscFree(gids));
    PetscCallMPI(MPI_Irecv(&cmd, (int)sizeof cmd, MPI_BYTE, 0, FSI_TAG_CMD, p->cpl, &req));
    PetscCall(FsiWaitAll(p, 1, &req, "the coupler to match the interface nodes"));
    if (cmd.command == FSI_CMD_ABORT) PetscCall(FsiParticipantAborted(p, &cmd));
  } else {
    /* no coupler: a scene such as prescribed wall motion (fluid + meshmotion) or a component alone */
    PetscBool set;
    if (p->role == FSI_ROLE_FLUID && leader[FSI_ROLE_MESHMOTION] >= 0)
      PetscCall(FsiCreatePeer(p, FSI_ROLE_MESHMOTION, leader[FSI_ROLE_MESHMOTION], FSI_TAG_INTERCOMM + 9));
    if (p->role == FSI_ROLE_MESHMOTION && leader[FSI_ROLE_FLUID] >= 0)
      PetscCall(FsiCreatePeer(p, FSI_ROLE_FLUID, leader[FSI_ROLE_FLUID], FSI_TAG_INTERCOMM + 9));
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_dt", &p->dt, &set));
    PetscCheck(set, p->comm, PETSC_ERR_USER_INPUT,
               "%s runs without a coupler and needs the time step: key time: {dt: ...} in %s", FsiGetName(),
               FsiCaseFile() ? FsiCaseFile() : "the case");
    PetscCheck(p->dt > 0, p->comm, PETSC_ERR_USER_INPUT, "time_dt = %g in %s: the time step must be positive",
               (double)p->dt, FsiCaseFile() ? FsiCaseFile() : "the case");
    PetscCall(FsiGetStartTime(&p->t0, NULL));
    PetscCall(PetscOptionsGetInt(NULL, NULL, "-time_steps", &p->nsteps, &set));
    PetscCheck(set, p->comm, PETSC_ERR_USER_INPUT,
               "%s runs without a coupler and needs the number of steps: key time: {steps: ...} in %s", FsiGetName(),
               FsiCaseFile() ? FsiCaseFile() : "the case");
    PetscCheck(p->nsteps >= 0, p->comm, PETSC_ERR_USER_INPUT,
               "time_steps = %" PetscInt_FMT " in %s must not be negative", p->nsteps,
               FsiCaseFile() ? FsiCaseFile() : "the case");
  }
  for (int i = 0; i < p->nfields; i++) PetscCall(PetscCalloc1(p->n * p->fields[i].ncomp, &p->fields[i].values));
  p->is_setup = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiSendWritten(FsiParticipant p, const char what[])
{
  MPI_Request reqs[FSI_MAX_FIELDS];
  int nreq = 0;

  PetscFunctionBeginUser;
  for (int i = 0; i < p->nfields; i++) {
    FsiField *f = &p->fields[i];
    if (f->dir != FSI_FIELD_WRITE) continue;
    PetscCheck(f->written, PETSC_COMM_SELF, PETSC_ERR_ORDER, "%s did not write its field '%s' (%s)", FsiGetName(),
               f->name, what);
    PetscCallMPI(MPI_Isend(f->values, (int)(p->n * f->ncomp), MPIU_REAL, 0, FSI_TAG_FIELD + i, p->cpl, &reqs[nreq++]));
    f->written = PETSC_FALSE;
  }
  PetscCall(FsiWaitAll(p, nreq, reqs, "the coupler to take the interface fields"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantInitialize(FsiParticipant p)
{
  PetscFunctionBeginUser;
  PetscCheck(p->is_setup && !p->initialized, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "FsiParticipantInitialize() must follow FsiParticipantSetUp(), once");
  if (p->coupled) {
    /* initial values of the written fields: zero unless the component wrote them */
    for (int i = 0; i < p->nfields; i++) p->fields[i].written = PETSC_TRUE;
    PetscCall(FsiSendWritten(p, "initial values"));
  }
  p->initialized = PETSC_TRUE;
  p->last        = FSI_ACTION_ACCEPT;
  p->loop_wall0  = MPI_Wtime();
  p->loop_cpu0   = FsiCPUSeconds();
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Standalone: the participant is its own coupler, one iteration per step. */
static PetscErrorCode FsiStandaloneNext(FsiParticipant p, FsiAction *action)
{
  PetscFunctionBeginUser;
  switch (p->last) {
  case FSI_ACTION_ACCEPT:
    if (p->info.step >= 0 && !p->rank) {
      double now = MPI_Wtime(), per = now - p->t_step;
      char a[32], b[32], run[64] = "";
      long long before;
      const char *from;
      FsiFormatSeconds(per, a, sizeof a);
      FsiFormatSeconds(per * (double)(p->nsteps - p->info.step - 1), b, sizeof b);
      if (FsiContinueHistoryKnown(&before, &from)) /* a continued run: where it is in the whole run */
        snprintf(run, sizeof run, " (%lld/%lld of the run)", before + (long long)p->info.step + 1, before + (long long)p->nsteps);
      PetscCall(PetscPrintf(PETSC_COMM_SELF,
                            "%s: step %" PetscInt_FMT "/%" PetscInt_FMT " t = %.6g s%s  %s/step, %s left\n", FsiGetName(),
                            p->info.step + 1, p->nsteps, (double)(p->info.time + p->info.dt), run, a, b));
    }
    if (p->info.step + 1 >= p->nsteps) {
      *action = FSI_ACTION_FINISH;
      if (p->info.step + 1 == p->nsteps) p->info.step = p->nsteps;
      break;
    }
    p->info.step++;
    p->info.time      = p->t0 + (PetscReal)p->info.step * p->dt;
    p->info.dt        = p->dt;
    p->info.iteration = 0;
    p->t_step         = MPI_Wtime();
    *action           = FSI_ACTION_BEGIN_STEP;
    break;
  case FSI_ACTION_BEGIN_STEP:
    *action = FSI_ACTION_ITERATE;
    break;
  case FSI_ACTION_ITERATE:
    *action = FSI_ACTION_ACCEPT;
    break;
  case FSI_ACTION_FINISH:
    *action = FSI_ACTION_FINISH;
    break;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantNextAction(FsiParticipant p, FsiAction *action, FsiStepInfo *info)
{
  PetscFunctionBeginUser;
  PetscCheck(p->initialized, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "FsiParticipantNextAction() before FsiParticipantInitialize()");
  if (p->coupled) {
    FsiCommandMsg cmd;
    MPI_Request req;
    if (p->last == FSI_ACTION_ITERATE) PetscCall(FsiSendWritten(p, "an iteration"));
    if (p->last == FSI_ACTION_FINISH) {
      *action = FSI_ACTION_FINISH;
      if (info) *info = p->info;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
    PetscCallMPI(MPI_Irecv(&cmd, (int)sizeof cmd, MPI_BYTE, 0, FSI_TAG_CMD, p->cpl, &req));
    PetscCall(FsiWaitAll(p, 1, &req, "the coupler's next command"));
    switch (cmd.command) {
    case FSI_CMD_BEGIN_STEP:
      *action = FSI_ACTION_BEGIN_STEP;
      break;
    case FSI_CMD_ITERATE:
      *action = FSI_ACTION_ITERATE;
      break;
    case FSI_CMD_ACCEPT:
      *action = FSI_ACTION_ACCEPT;
      break;
    case FSI_CMD_FINISH:
      *action = FSI_ACTION_FINISH;
      break;
    default:
      PetscCall(FsiParticipantAborted(p, &cmd));
    }
    if (*action == FSI_ACTION_BEGIN_STEP && cmd.step == 0) { /* a continued run: its files of one step */
      char path[PETSC_MAX_PATH_LEN];
      PetscBool cont;
      PetscReal ts;
      PetscCall(FsiGetContinueState(p->role, path, sizeof path, &cont));
      if (cont) {
        PetscCall(FsiStateFileTime(path, &ts));
        PetscCheck(PetscAbsReal(ts - cmd.time) <= 1e-9 * PetscMax(1, PetscAbsReal(ts)), p->comm, PETSC_ERR_FILE_UNEXPECTED,
                   "continue_from: %s is at t = %.10g s, the coupler's state at t = %.10g s: the state files in that folder come from different steps (a run stopped between two of its components' checkpoints?)",
                   path, (double)ts, (double)cmd.time);
      }
    }
    if (*action != FSI_ACTION_FINISH) {
      p->info.step      = cmd.step;
      p->info.time      = cmd.time;
      p->info.dt        = cmd.dt;
      p->info.iteration = cmd.iteration;
    } /* at FINISH info stays the last step's, which adapters read (its end time: time + dt) */
    if (*action == FSI_ACTION_ITERATE) {
      MPI_Request reqs[FSI_MAX_FIELDS];
      int nreq = 0;
      for (int i = 0; i < p->nfields; i++) {
        FsiField *f = &p->fields[i];
        if (f->dir != FSI_FIELD_READ) continue;
        PetscCallMPI(
            MPI_Irecv(f->values, (int)(p->n * f->ncomp), MPIU_REAL, 0, FSI_TAG_FIELD + i, p->cpl, &reqs[nreq++]));
      }
      PetscCall(FsiWaitAll(p, nreq, reqs, "the interface fields from the coupler"));
    }
  } else
    PetscCall(FsiStandaloneNext(p, action));
  if (*action == FSI_ACTION_FINISH && p->loop_wall1 == 0) { /* the loop's clocks stop at FINISH, as the coupler's */
    p->loop_wall1 = MPI_Wtime();
    p->loop_cpu1  = FsiCPUSeconds();
  }
  p->last = *action;
  FsiSetCurrentStep(*action == FSI_ACTION_FINISH ? FSI_STEP_END : p->info.step); /* as the coupler's "at the end of the run" */
  if (info) *info = p->info;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantReadField(FsiParticipant p, const char name[], PetscReal values[])
{
  FsiField *f;

  PetscFunctionBeginUser;
  PetscCall(FsiFindField(p, name, &f));
  PetscCheck(f->dir == FSI_FIELD_READ, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "%s reads field '%s', which it declared as written", FsiGetName(), name);
  PetscCheck(p->coupled, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "%s reads field '%s' from the coupler, but no coupler runs in this job (scene)", FsiGetName(), name);
  PetscCall(PetscArraycpy(values, f->values, p->n * f->ncomp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantWriteField(FsiParticipant p, const char name[], const PetscReal values[])
{
  FsiField *f;

  PetscFunctionBeginUser;
  PetscCall(FsiFindField(p, name, &f));
  PetscCheck(f->dir == FSI_FIELD_WRITE, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG,
             "%s writes field '%s', which it declared as read", FsiGetName(), name);
  PetscCheck(p->is_setup, PETSC_COMM_SELF, PETSC_ERR_ORDER, "FsiParticipantWriteField() before FsiParticipantSetUp()");
  PetscCall(PetscArraycpy(f->values, values, p->n * f->ncomp));
  f->written = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantAbort(FsiParticipant p, const char reason[])
{
  (void)p;
  /* the error handler prints the one line and keeps it; FsiAbort tells the coupler and ends the job */
  (void)PetscError(PETSC_COMM_SELF, __LINE__, PETSC_FUNCTION_NAME, __FILE__, PETSC_ERR_LIB, PETSC_ERROR_INITIAL, "%s", reason ? reason : "stopped");
  FsiAbort(PETSC_ERR_LIB);
  return PETSC_ERR_LIB; /* not reached */
}

PetscErrorCode FsiParticipantSummaryAdd(FsiParticipant p, const char key[], PetscReal value)
{
  char line[256];
  size_t len;

  PetscFunctionBeginUser;
  if (isfinite((double)value))
    snprintf(line, sizeof line, "%s  \"%s\": %.10g", p->summary_len ? ",\n" : "", key, (double)value);
  else
    snprintf(line, sizeof line, "%s  \"%s\": null", p->summary_len ? ",\n" : "", key);
  len = strlen(line);
  if (p->summary_len + len + 1 > p->summary_cap) {
    p->summary_cap = 2 * (p->summary_len + len + 1) + 256;
    PetscCall(PetscRealloc(p->summary_cap, &p->summary));
  }
  memcpy(p->summary + p->summary_len, line, len + 1);
  p->summary_len += len;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantDestroyActive(void)
{
  PetscFunctionBeginUser;
  if (!fsi_active) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCheck(fsi_active->last == FSI_ACTION_FINISH, PETSC_COMM_SELF, PETSC_ERR_USER,
             "FsiFinalize() was called before the run ended (FSI_ACTION_FINISH): the coupler would wait for this component");
  PetscCall(PetscInfo(NULL, "FsiFinalize: destroying the participant the component left (its summary goes to the coupler)\n"));
  {
    FsiParticipant p = fsi_active;
    PetscCall(FsiParticipantDestroy(&p));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiParticipantDestroy(FsiParticipant *pp)
{
  FsiParticipant p = *pp;

  PetscFunctionBeginUser;
  if (!p) PetscFunctionReturn(PETSC_SUCCESS);
  if (p->last == FSI_ACTION_FINISH) {
    /* what this component cost (rank 0): a waiting component must cost almost nothing */
    char key[64];
    snprintf(key, sizeof key, "cpu_seconds_%s", FsiRoleNames[p->role]);
    PetscCall(FsiParticipantSummaryAdd(p, key, FsiCPUSeconds()));
    snprintf(key, sizeof key, "wall_seconds_%s", FsiRoleNames[p->role]);
    PetscCall(FsiParticipantSummaryAdd(p, key, MPI_Wtime() - p->t_start));
    /* the share of a core this process used during the time loop (start-up excluded) */
    snprintf(key, sizeof key, "loop_cpu_fraction_%s", FsiRoleNames[p->role]);
    PetscCall(FsiParticipantSummaryAdd(p, key, (p->loop_cpu1 - p->loop_cpu0) / PetscMax(p->loop_wall1 - p->loop_wall0, 1e-9)));
    if (p->coupled) {
      /* the wall-time split of a coupled run: the time loop's wall time and the part of it this
         component spent waiting for the coupler or a peer (the rest it was busy: solving, writing) */
      snprintf(key, sizeof key, "loop_wall_seconds_%s", FsiRoleNames[p->role]);
      PetscCall(FsiParticipantSummaryAdd(p, key, p->loop_wall1 - p->loop_wall0));
      snprintf(key, sizeof key, "loop_wait_seconds_%s", FsiRoleNames[p->role]);
      PetscCall(FsiParticipantSummaryAdd(p, key, p->loop_wait));
    }
    { /* peak resident memory of the component: its ranks' peaks added up (ru_maxrss is in KiB on Linux) */
      struct rusage ru;
      double        mine = 0, sum = 0;
      if (!getrusage(RUSAGE_SELF, &ru)) mine = (double)ru.ru_maxrss / 1024.0;
      PetscCallMPI(MPI_Reduce(&mine, &sum, 1, MPI_DOUBLE, MPI_SUM, 0, p->comm));
      snprintf(key, sizeof key, "peak_memory_mb_%s", FsiRoleNames[p->role]);
      PetscCall(FsiParticipantSummaryAdd(p, key, sum));
    }
  }
  if (p->coupled && p->last == FSI_ACTION_FINISH) {
    /* this component's figures for summary.json */
    int len = (int)p->summary_len;
    MPI_Request reqs[2];
    if (!p->rank) {
      PetscCallMPI(MPI_Isend(&len, 1, MPI_INT, 0, FSI_TAG_SUMMARY, p->cpl, &reqs[0]));
      PetscCallMPI(MPI_Isend(p->summary ? p->summary : "", len, MPI_CHAR, 0, FSI_TAG_SUMMARY, p->cpl, &reqs[1]));
      PetscCall(FsiWaitAll(p, 2, reqs, "the coupler to take the summary"));
    }
  } else if (!p->coupled && p->last == FSI_ACTION_FINISH && !p->rank) {
    /* without a coupler, the fluid writes summary.json (with the figures of a meshmotion beside it);
       a component alone writes its own */
    MPI_Comm mm = p->role == FSI_ROLE_FLUID ? p->peer[FSI_ROLE_MESHMOTION] : MPI_COMM_NULL;
    if (p->role == FSI_ROLE_MESHMOTION && p->peer[FSI_ROLE_FLUID] != MPI_COMM_NULL) {
      int         len = (int)p->summary_len;
      MPI_Request reqs[2];
      PetscCallMPI(MPI_Isend(&len, 1, MPI_INT, 0, FSI_TAG_SUMMARY, p->peer[FSI_ROLE_FLUID], &reqs[0]));
      PetscCallMPI(MPI_Isend(p->summary ? p->summary : "", len, MPI_CHAR, 0, FSI_TAG_SUMMARY, p->peer[FSI_ROLE_FLUID], &reqs[1]));
      PetscCall(FsiWaitAll(p, 2, reqs, "the fluid to take the summary"));
    } else {
      if (mm != MPI_COMM_NULL) {
        int         len = 0;
        MPI_Request req;
        char       *other;
        PetscCallMPI(MPI_Irecv(&len, 1, MPI_INT, 0, FSI_TAG_SUMMARY, mm, &req));
        PetscCall(FsiWaitAll(p, 1, &req, "the meshmotion's summary"));
        PetscCall(PetscCalloc1(len + 1, &other));
        PetscCallMPI(MPI_Irecv(other, len, MPI_CHAR, 0, FSI_TAG_SUMMARY, mm, &req));
        PetscCall(FsiWaitAll(p, 1, &req, "the meshmotion's summary"));
        if (len) {
          p->summary_cap = p->summary_len + (size_t)len + 4;
          PetscCall(PetscRealloc(p->summary_cap, &p->summary));
          snprintf(p->summary + p->summary_len, p->summary_cap - p->summary_len, "%s%s", p->summary_len ? ",\n" : "", other);
          p->summary_len = strlen(p->summary);
        }
        PetscCall(PetscFree(other));
      }
      PetscCall(FsiWriteSummaryJSON(p->outdir, "ok", NULL, p->nsteps, MPI_Wtime() - p->t_start, p->summary));
    }
    PetscCall(PetscPrintf(PETSC_COMM_SELF, "%s: done, %" PetscInt_FMT " steps in %.1f s; output in %s\n", FsiGetName(),
                          p->nsteps, MPI_Wtime() - p->t_start, p->outdir));
  }
  FsiSetAbortHook(NULL, NULL);
  fsi_active = NULL;
  /* the intercommunicators (freeing one is local: a peer that has ended or died is not waited for) */
  if (p->cpl != MPI_COMM_NULL) PetscCallMPI(MPI_Comm_free(&p->cpl));
  for (int r = 0; r < FSI_NUM_ROLES; r++)
    if (p->peer[r] != MPI_COMM_NULL) PetscCallMPI(MPI_Comm_free(&p->peer[r]));
  for (int i = 0; i < p->nfields; i++) PetscCall(PetscFree(p->fields[i].values));
  PetscCall(PetscFree2(p->gids, p->coords));
  PetscCall(PetscFree(p->summary));
  PetscCall(PetscFree(p));
  *pp = NULL;
  PetscFunctionReturn(PETSC_SUCCESS);
}
