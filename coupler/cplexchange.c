/* The coupler's side of the protocol (fsiprotocol.h): handshake, intercommunicators, matching of the
 * interface nodes of the components, and the scatter and gather of interface fields. */
#include "coupler.h"
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static const char *CaseName(void)
{
  return FsiCaseFile() ? FsiCaseFile() : "the case";
}

PetscErrorCode CplWait(CplExchange *ex, int n, MPI_Request reqs[], const char what[])
{
  MPI_Comm watch[FSI_NUM_ROLES];
  int nw = 0;
  PetscBool aborted;
  FsiCommandMsg msg;

  double t0 = MPI_Wtime();

  PetscFunctionBeginUser;
  for (int r = 1; r < FSI_NUM_ROLES; r++)
    if (ex->comp[r].present && ex->comp[r].inter != MPI_COMM_NULL) watch[nw++] = ex->comp[r].inter;
  PetscCall(FsiPollAll(n, reqs, nw, watch, what, &aborted, &msg));
  if (ex->timing) ex->wait_seconds += MPI_Wtime() - t0;
  if (aborted) {
    /* the component printed its one line; keep it for summary.json and stop */
    FsiMarkReported(msg.reason);
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "%s", msg.reason);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Sends `reason` to every component leader that waits for its setup answer, then fails. */
static PetscErrorCode CplSetupRefuse(CplExchange *ex, FsiSetupMsg *setup, const char reason[])
{
  PetscFunctionBeginUser;
  setup->ok = 0;
  snprintf(setup->reason, sizeof setup->reason, "error: coupler: %s (setup)", reason);
  for (int r = 1; r < FSI_NUM_ROLES; r++)
    if (ex->comp[r].present)
      PetscCallMPI(MPI_Send(setup, (int)sizeof *setup, MPI_BYTE, ex->comp[r].leader, FSI_TAG_SETUP, MPI_COMM_WORLD));
  SETERRQ(PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s", reason);
}

typedef struct {
  PetscReal x[3];
  PetscInt idx;
} CplPoint;

static int CplLongCompare(const void *a, const void *b)
{
  long long p = *(const long long *)a, q = *(const long long *)b;
  return p < q ? -1 : (p > q ? 1 : 0);
}

static int CplPointCompare(const void *a, const void *b)
{
  const CplPoint *p = (const CplPoint *)a, *q = (const CplPoint *)b;
  return p->x[0] < q->x[0] ? -1 : (p->x[0] > q->x[0] ? 1 : 0);
}

/* Matches the nodes of component c to the canonical nodes by coordinates (the nodes of the fluid and
   the solid at the interface are the same, seed 2.4): sort by x, search a window of +-tol. */
/* Global ids must be unique within a component: a node sent by two ranks would take two partners. */
static PetscErrorCode CplCheckUniqueIds(const CplComponent *c, const long long *gc)
{
  long long *s;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(c->n, &s));
  PetscCall(PetscArraycpy(s, gc, c->n));
  qsort(s, (size_t)c->n, sizeof(long long), CplLongCompare);
  for (PetscInt i = 1; i < c->n; i++)
    PetscCheck(s[i] != s[i - 1], PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "interface node id %lld appears twice in %s '%s': each node is owned by exactly one rank", s[i],
               FsiRoleNames[c->hello.role], c->hello.name);
  PetscCall(PetscFree(s));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode CplMatchNodes(CplExchange *ex, FsiRole first, CplComponent *c, const PetscReal *xc,
                                    const long long *gc, PetscReal tol)
{
  CplPoint *pts;
  PetscBool *taken;

  PetscFunctionBeginUser;
  PetscCheck(c->n == ex->N, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "interface mismatch: %s '%s' has %" PetscInt_FMT " interface nodes, %s '%s' has %" PetscInt_FMT
             " (the interface nodes must be the same)",
             FsiRoleNames[c->hello.role], c->hello.name, c->n, FsiRoleNames[first], ex->comp[first].hello.name, ex->N);
  PetscCall(CplCheckUniqueIds(c, gc));
  PetscCall(PetscMalloc1(ex->N, &pts));
  PetscCall(PetscCalloc1(ex->N, &taken));
  for (PetscInt i = 0; i < ex->N; i++) {
    PetscCall(PetscArraycpy(pts[i].x, ex->coords + 3 * i, 3));
    pts[i].idx = i;
  }
  qsort(pts, (size_t)ex->N, sizeof(CplPoint), CplPointCompare);
  for (PetscInt i = 0; i < c->n; i++) {
    const PetscReal *y = xc + 3 * i;
    PetscInt lo = 0, hi = ex->N, found = -1;
    while (lo < hi) { /* first point with x >= y0 - tol */
      PetscInt mid = (lo + hi) / 2;
      if (pts[mid].x[0] < y[0] - tol)
        lo = mid + 1;
      else
        hi = mid;
    }
    for (PetscInt j = lo; j < ex->N && pts[j].x[0] <= y[0] + tol; j++) {
      PetscReal d = PetscSqr(pts[j].x[0] - y[0]) + PetscSqr(pts[j].x[1] - y[1]) + PetscSqr(pts[j].x[2] - y[2]);
      if (d <= tol * tol && !taken[pts[j].idx]) {
        found = pts[j].idx;
        break;
      }
    }
    PetscCheck(found >= 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "interface mismatch: node %lld of %s '%s' at (%g, %g, %g) has no partner within %g m among the "
               "interface nodes of the other components",
               gc[i], FsiRoleNames[c->hello.role], c->hello.name, (double)y[0], (double)y[1], (double)y[2],
               (double)tol);
    taken[found]       = PETSC_TRUE;
    c->to_canonical[i] = found;
  }
  PetscCall(PetscFree(taken));
  PetscCall(PetscFree(pts));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplExchangeSetUp(CplExchange *ex)
{
  const FsiProcInfo *table;
  int wsize, myapp = -1, wrank;
  FsiSetupMsg setup;
  MPI_Request reqs[FSI_NUM_ROLES];
  int nreq = 0;
  char reason[FSI_REASON_LEN];
  PetscReal rel_tol = 1e-8;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(MPI_COMM_WORLD, &wrank));
  PetscCall(FsiGetProcTable(&table, &wsize));
  myapp = table[wrank].appnum;
  for (int r = 0; r < FSI_NUM_ROLES; r++) {
    ex->comp[r].inter  = MPI_COMM_NULL;
    ex->comp[r].leader = -1;
  }
  memset(&setup, 0, sizeof setup);
  for (int r = 0; r < FSI_NUM_ROLES; r++) setup.leader[r] = -1;
  for (int w = 0; w < wsize; w++) {
    CplComponent *c = &ex->comp[table[w].role];
    if (table[w].role == FSI_ROLE_COUPLER) {
      PetscCheck(table[w].appnum == myapp, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "two coupler executables in one job");
      PetscCheck(w == wrank, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                 "the coupler runs on one process: start fsi-coupler with -np 1");
      continue;
    }
    if (!c->present) {
      c->present = PETSC_TRUE;
      c->appnum  = table[w].appnum;
      c->leader  = w;
    }
    PetscCheck(c->appnum == table[w].appnum, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "two executables take the role %s in this job: a scene has one of each", FsiRoleNames[table[w].role]);
    c->nranks++;
  }
  for (int r = 1; r < FSI_NUM_ROLES; r++) {
    if (!ex->comp[r].present) continue;
    PetscCallMPI(MPI_Irecv(&ex->comp[r].hello, (int)sizeof(FsiHelloMsg), MPI_BYTE, ex->comp[r].leader, FSI_TAG_HELLO,
                           MPI_COMM_WORLD, &reqs[nreq++]));
    setup.leader[r] = ex->comp[r].leader;
    setup.tag[r]    = FSI_TAG_INTERCOMM + r;
  }
  setup.leader[FSI_ROLE_COUPLER] = wrank;
  setup.peer_tag                 = FSI_TAG_INTERCOMM + 8;
  PetscCall(FsiPollAll(nreq, reqs, 0, NULL, "the components' handshake", NULL, NULL));

  /* the scene must be complete and consistent */
  if (!ex->comp[FSI_ROLE_FLUID].present || !ex->comp[FSI_ROLE_SOLID].present) {
    snprintf(reason, sizeof reason,
             "a coupled scene needs a fluid and a solid; this job has %s%s (check scene and launch in %s)",
             ex->comp[FSI_ROLE_FLUID].present ? "a fluid" : "no fluid",
             ex->comp[FSI_ROLE_SOLID].present ? " and a solid" : " and no solid", CaseName());
    PetscCall(CplSetupRefuse(ex, &setup, reason));
  }
  for (int r = 1; r < FSI_NUM_ROLES; r++) {
    CplComponent *c = &ex->comp[r];
    if (!c->present) continue;
    if (c->hello.version != FSI_PROTOCOL_VERSION || c->hello.role != r || c->hello.nranks != c->nranks) {
      if (c->hello.version != FSI_PROTOCOL_VERSION)
        snprintf(reason, sizeof reason, "%s '%s' speaks protocol version %d, the coupler %d", FsiRoleNames[r], c->hello.name, c->hello.version,
                 FSI_PROTOCOL_VERSION);
      else if (c->hello.role != r)
        snprintf(reason, sizeof reason, "the %s's executable '%s' says it is a %s (FsiInitialize's role)", FsiRoleNames[r], c->hello.name,
                 c->hello.role >= 0 && c->hello.role < FSI_NUM_ROLES ? FsiRoleNames[c->hello.role] : "component of no known role");
      else
        snprintf(reason, sizeof reason, "%s '%s' counts %d ranks, the MPI job gives it %d (its participant must be created on its own communicator, PETSC_COMM_WORLD after FsiInitialize)",
                 FsiRoleNames[r], c->hello.name, (int)c->hello.nranks, (int)c->nranks);
      PetscCall(CplSetupRefuse(ex, &setup, reason));
    }
    if (c->hello.nfields < 0 || c->hello.nfields > FSI_MAX_FIELDS) {
      snprintf(reason, sizeof reason, "%s '%s' announces %d interface fields (0 to %d allowed)", FsiRoleNames[r], c->hello.name,
               c->hello.nfields, FSI_MAX_FIELDS);
      PetscCall(CplSetupRefuse(ex, &setup, reason));
    }
    for (int f = 0; f < c->hello.nfields; f++) {
      if (c->hello.field_ncomp[f] < 1 || c->hello.field_ncomp[f] > 9) {
        snprintf(reason, sizeof reason, "%s '%s' announces field '%.*s' with %d components (1 to 9 allowed)", FsiRoleNames[r],
                 c->hello.name, FSI_NAME_LEN, c->hello.field_name[f], c->hello.field_ncomp[f]);
        PetscCall(CplSetupRefuse(ex, &setup, reason));
      }
      if (c->hello.field_dir[f] != FSI_FIELD_WRITE) continue;
      if (ex->nfields == FSI_MAX_FIELDS) {
        snprintf(reason, sizeof reason, "the components of this scene write more than %d interface fields between them (%s '%s' adds '%.*s')",
                 FSI_MAX_FIELDS, FsiRoleNames[r], c->hello.name, FSI_NAME_LEN, c->hello.field_name[f]);
        PetscCall(CplSetupRefuse(ex, &setup, reason));
      }
      for (int g = 0; g < ex->nfields; g++)
        if (!strcmp(ex->fields[g].name, c->hello.field_name[f])) {
          snprintf(reason, sizeof reason, "field '%s' is written by both %s and %s", ex->fields[g].name,
                   FsiRoleNames[ex->fields[g].writer], FsiRoleNames[r]);
          PetscCall(CplSetupRefuse(ex, &setup, reason));
        }
      CplField *fl = &ex->fields[ex->nfields++];
      snprintf(fl->name, sizeof fl->name, "%s", c->hello.field_name[f]);
      fl->ncomp       = c->hello.field_ncomp[f];
      fl->writer      = (FsiRole)r;
      fl->accelerated = r == FSI_ROLE_SOLID ? PETSC_TRUE : PETSC_FALSE;
    }
  }
  for (int r = 1; r < FSI_NUM_ROLES; r++) {
    CplComponent *c = &ex->comp[r];
    if (!c->present) continue;
    for (int f = 0; f < c->hello.nfields; f++) {
      int g;
      if (c->hello.field_dir[f] != FSI_FIELD_READ) continue;
      for (g = 0; g < ex->nfields; g++)
        if (!strcmp(ex->fields[g].name, c->hello.field_name[f])) break;
      if (g == ex->nfields) {
        snprintf(reason, sizeof reason, "%s '%s' reads field '%s', which no component of this scene writes",
                 FsiRoleNames[r], c->hello.name, c->hello.field_name[f]);
        PetscCall(CplSetupRefuse(ex, &setup, reason));
      }
      if (ex->fields[g].ncomp != c->hello.field_ncomp[f]) {
        snprintf(reason, sizeof reason, "field '%s' has %d components in %s but %" PetscInt_FMT " in %s",
                 c->hello.field_name[f], c->hello.field_ncomp[f], FsiRoleNames[r], ex->fields[g].ncomp,
                 FsiRoleNames[ex->fields[g].writer]);
        PetscCall(CplSetupRefuse(ex, &setup, reason));
      }
      ex->fields[g].readers[r] = PETSC_TRUE;
    }
  }
  {
    PetscBool acc = PETSC_FALSE;
    for (int g = 0; g < ex->nfields; g++) acc = acc || ex->fields[g].accelerated;
    if (!acc) PetscCall(CplSetupRefuse(ex, &setup, "the solid writes no interface field: nothing to iterate on"));
  }
  setup.ok = 1;
  for (int r = 1; r < FSI_NUM_ROLES; r++)
    if (ex->comp[r].present)
      PetscCallMPI(MPI_Send(&setup, (int)sizeof setup, MPI_BYTE, ex->comp[r].leader, FSI_TAG_SETUP, MPI_COMM_WORLD));
  /* intercommunicators, in the order the components create theirs */
  for (int r = 1; r < FSI_NUM_ROLES; r++)
    if (ex->comp[r].present)
      PetscCallMPI(MPI_Intercomm_create(PETSC_COMM_WORLD, 0, MPI_COMM_WORLD, ex->comp[r].leader, setup.tag[r],
                                        &ex->comp[r].inter));

  /* interface nodes from every rank of every component */
  {
    PetscInt64 *counts[FSI_NUM_ROLES] = {NULL};
    long long *gids[FSI_NUM_ROLES]    = {NULL};
    PetscReal *xs[FSI_NUM_ROLES]      = {NULL};
    PetscReal lo[3]                   = {PETSC_MAX_REAL, PETSC_MAX_REAL, PETSC_MAX_REAL},
              hi[3] = {PETSC_MIN_REAL, PETSC_MIN_REAL, PETSC_MIN_REAL}, diag = 0;
    FsiRole first = FSI_ROLE_COUPLER;
    MPI_Request *rq;

    for (int r = 1; r < FSI_NUM_ROLES; r++) {
      CplComponent *c = &ex->comp[r];
      if (!c->present) continue;
      PetscCall(PetscMalloc1(c->nranks, &counts[r]));
      PetscCall(PetscMalloc1(c->nranks, &rq));
      for (int k = 0; k < c->nranks; k++)
        PetscCallMPI(MPI_Irecv(&counts[r][k], 1, MPIU_INT64, k, FSI_TAG_NODES, c->inter, &rq[k]));
      PetscCall(CplWait(ex, c->nranks, rq, "the interface node counts"));
      PetscCall(PetscMalloc2(c->nranks, &c->rank_n, c->nranks + 1, &c->rank_off));
      c->rank_off[0] = 0;
      for (int k = 0; k < c->nranks; k++) {
        c->rank_n[k]       = (PetscInt)counts[r][k];
        c->rank_off[k + 1] = c->rank_off[k] + c->rank_n[k];
      }
      c->n = c->rank_off[c->nranks];
      PetscCall(PetscMalloc2(c->n, &gids[r], 3 * c->n, &xs[r]));
      PetscCall(PetscFree(rq));
      PetscCall(PetscMalloc1(2 * c->nranks, &rq));
      for (int k = 0; k < c->nranks; k++) {
        PetscCallMPI(MPI_Irecv(gids[r] + c->rank_off[k], (int)c->rank_n[k], MPI_LONG_LONG, k, FSI_TAG_NODES, c->inter,
                               &rq[2 * k]));
        PetscCallMPI(MPI_Irecv(xs[r] + 3 * c->rank_off[k], (int)(3 * c->rank_n[k]), MPIU_REAL, k, FSI_TAG_NODES,
                               c->inter, &rq[2 * k + 1]));
      }
      PetscCall(CplWait(ex, 2 * c->nranks, rq, "the interface nodes"));
      PetscCall(PetscFree(rq));
      PetscCall(PetscMalloc2(c->n, &c->to_canonical, 9 * c->n + 1, &c->buf));
      if (c->hello.nfields && first == FSI_ROLE_COUPLER) first = (FsiRole)r;
    }
    /* canonical order: the nodes of the first component with fields, in its order */
    PetscCheck(first != FSI_ROLE_COUPLER, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "no component declares an interface field");
    ex->N = ex->comp[first].n;
    /* no interface node (a misnamed group, a rank layout that sent none): every field's residual would be
       0 and every step "converge" without any coupling */
    PetscCheck(ex->N > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "%s '%s' has no interface node: check its interface group (the mesh's physical group named in %s)",
               FsiRoleNames[first], ex->comp[first].hello.name, CaseName());
    PetscCall(PetscMalloc2(3 * ex->N, &ex->coords, ex->N, &ex->gids));
    PetscCall(PetscArraycpy(ex->coords, xs[first], 3 * ex->N));
    for (PetscInt i = 0; i < ex->N; i++) ex->gids[i] = gids[first][i];
    for (PetscInt i = 0; i < ex->N; i++) {
      ex->comp[first].to_canonical[i] = i;
      for (int d = 0; d < 3; d++) {
        lo[d] = PetscMin(lo[d], ex->coords[3 * i + d]);
        hi[d] = PetscMax(hi[d], ex->coords[3 * i + d]);
      }
    }
    PetscCall(CplCheckUniqueIds(&ex->comp[first], ex->gids));
    for (int d = 0; d < 3; d++) diag += ex->N ? PetscSqr(hi[d] - lo[d]) : 0;
    diag = PetscSqrtReal(diag);
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_match_tol", &rel_tol, NULL));
    PetscCheck(rel_tol > 0 && rel_tol < 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "cpl_match_tol = %g (%s): a fraction of the interface's bounding-box diagonal, in (0, 1)", (double)rel_tol,
               FsiOptionOrigin("cpl_match_tol"));
    for (int r = 1; r < FSI_NUM_ROLES; r++) {
      CplComponent *c = &ex->comp[r];
      if (!c->present || (FsiRole)r == first) continue;
      if (!c->hello.nfields) continue;
      PetscCall(CplMatchNodes(ex, first, c, xs[r], gids[r], rel_tol * (diag > 0 ? diag : 1.0)));
    }
    for (int r = 1; r < FSI_NUM_ROLES; r++) {
      PetscCall(PetscFree(counts[r]));
      PetscCall(PetscFree2(gids[r], xs[r]));
    }
  }
  for (int g = 0; g < ex->nfields; g++) {
    CplField *f = &ex->fields[g];
    PetscCall(PetscCalloc2(ex->N * f->ncomp, &f->values, ex->N * f->ncomp, &f->prev));
  }
  /* all set: tell every rank */
  {
    FsiCommandMsg cmd;
    PetscCall(PetscMemzero(&cmd, sizeof cmd));
    cmd.command = FSI_CMD_READY;
    for (int r = 1; r < FSI_NUM_ROLES; r++)
      if (ex->comp[r].present) PetscCall(CplExchangeSendCommand(ex, (FsiRole)r, &cmd));
  }
  /* initial values of every written field */
  for (int r = 1; r < FSI_NUM_ROLES; r++)
    if (ex->comp[r].present) PetscCall(CplExchangeReceiveWritten(ex, (FsiRole)r, "initial values"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplExchangeSendCommand(CplExchange *ex, FsiRole role, const FsiCommandMsg *cmd)
{
  CplComponent *c = &ex->comp[role];
  MPI_Request *rq;
  int nreq = 0, nread = 0;

  PetscFunctionBeginUser;
  for (int f = 0; f < c->hello.nfields; f++) nread += c->hello.field_dir[f] == FSI_FIELD_READ;
  PetscCall(PetscMalloc1(c->nranks * (1 + nread), &rq));
  for (int k = 0; k < c->nranks; k++)
    PetscCallMPI(MPI_Isend(cmd, (int)sizeof *cmd, MPI_BYTE, k, FSI_TAG_CMD, c->inter, &rq[nreq++]));
  if (cmd->command == FSI_CMD_ITERATE && nread) {
    /* pack each read field in the component's order: the buffer holds one field at a time */
    for (int f = 0; f < c->hello.nfields; f++) {
      CplField *fl = NULL;
      if (c->hello.field_dir[f] != FSI_FIELD_READ) continue;
      for (int g = 0; g < ex->nfields; g++)
        if (!strcmp(ex->fields[g].name, c->hello.field_name[f])) fl = &ex->fields[g];
      for (PetscInt i = 0; i < c->n; i++)
        for (PetscInt d = 0; d < fl->ncomp; d++)
          c->buf[i * fl->ncomp + d] = fl->values[c->to_canonical[i] * fl->ncomp + d];
      for (int k = 0; k < c->nranks; k++)
        PetscCallMPI(MPI_Isend(c->buf + c->rank_off[k] * fl->ncomp, (int)(c->rank_n[k] * fl->ncomp), MPIU_REAL, k,
                               FSI_TAG_FIELD + f, c->inter, &rq[nreq++]));
      /* the buffer is reused by the next field: complete these sends first */
      PetscCall(CplWait(ex, nreq, rq, "a component to take its interface fields"));
      nreq = 0;
    }
  }
  PetscCall(CplWait(ex, nreq, rq, "a component to take its command"));
  PetscCall(PetscFree(rq));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplExchangeReceiveWritten(CplExchange *ex, FsiRole role, const char what[])
{
  CplComponent *c = &ex->comp[role];
  MPI_Request *rq;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(c->nranks, &rq));
  for (int f = 0; f < c->hello.nfields; f++) {
    CplField *fl = NULL;
    char msg[512];
    if (c->hello.field_dir[f] != FSI_FIELD_WRITE) continue;
    for (int g = 0; g < ex->nfields; g++)
      if (!strcmp(ex->fields[g].name, c->hello.field_name[f])) fl = &ex->fields[g];
    for (int k = 0; k < c->nranks; k++)
      PetscCallMPI(MPI_Irecv(c->buf + c->rank_off[k] * fl->ncomp, (int)(c->rank_n[k] * fl->ncomp), MPIU_REAL, k,
                             FSI_TAG_FIELD + f, c->inter, &rq[k]));
    /* the fluid solves on the mesh the mesh motion sends it directly: a mesh motion that hangs shows
       here as a fluid that does not answer (the fluid waits for it longer than this wait lasts) */
    snprintf(msg, sizeof msg, "field '%s' from %s '%s' (%s)%s", fl->name, FsiRoleNames[role], c->hello.name, what,
             role == FSI_ROLE_FLUID && ex->comp[FSI_ROLE_MESHMOTION].present ? ", or for the mesh motion the fluid waits for" : "");
    PetscCall(CplWait(ex, c->nranks, rq, msg));
    PetscCall(PetscArraycpy(fl->prev, fl->values, ex->N * fl->ncomp));
    for (PetscInt i = 0; i < c->n; i++)
      for (PetscInt d = 0; d < fl->ncomp; d++) {
        PetscReal v = c->buf[i * fl->ncomp + d];
        PetscCheck(isfinite((double)v), PETSC_COMM_SELF, PETSC_ERR_FP,
                   "%s in field '%s' from %s '%s' at interface node %lld, %s", isnan((double)v) ? "NaN" : "Inf",
                   fl->name, FsiRoleNames[role], c->hello.name, ex->gids[c->to_canonical[i]], what);
        fl->values[c->to_canonical[i] * fl->ncomp + d] = v;
      }
  }
  PetscCall(PetscFree(rq));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplExchangeReceiveSummaries(CplExchange *ex, char **json)
{
  size_t cap = 1, len = 0;
  char *out;

  PetscFunctionBeginUser;
  PetscCall(PetscCalloc1(cap, &out));
  for (int r = 1; r < FSI_NUM_ROLES; r++) {
    CplComponent *c = &ex->comp[r];
    int n           = 0;
    MPI_Request rq;
    char *s;
    if (!c->present) continue;
    PetscCallMPI(MPI_Irecv(&n, 1, MPI_INT, 0, FSI_TAG_SUMMARY, c->inter, &rq));
    PetscCall(CplWait(ex, 1, &rq, "the components' summaries"));
    PetscCall(PetscCalloc1(n + 1, &s));
    PetscCallMPI(MPI_Irecv(s, n, MPI_CHAR, 0, FSI_TAG_SUMMARY, c->inter, &rq));
    PetscCall(CplWait(ex, 1, &rq, "the components' summaries"));
    if (n) {
      cap += (size_t)n + 3;
      PetscCall(PetscRealloc(cap, &out));
      if (len) {
        strcat(out, ",\n");
        len += 2;
      }
      strcat(out, s);
      len += (size_t)n;
    }
    PetscCall(PetscFree(s));
  }
  *json = out;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode CplExchangeDestroy(CplExchange *ex)
{
  PetscFunctionBeginUser;
  for (int r = 1; r < FSI_NUM_ROLES; r++) {
    CplComponent *c = &ex->comp[r];
    PetscCall(PetscFree2(c->rank_n, c->rank_off));
    PetscCall(PetscFree2(c->to_canonical, c->buf));
    if (c->inter != MPI_COMM_NULL) PetscCallMPI(MPI_Comm_free(&c->inter));
  }
  for (int g = 0; g < ex->nfields; g++) PetscCall(PetscFree2(ex->fields[g].values, ex->fields[g].prev));
  PetscCall(PetscFree2(ex->coords, ex->gids));
  PetscFunctionReturn(PETSC_SUCCESS);
}
