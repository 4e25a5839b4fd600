/* State files of a continued run (fsistate.h). Rank 0 does the HDF5 work; nodal data are gathered to
 * it in global-id order on writing and broadcast from it on reading. */
#include "fsistate.h"
#include "fsiprotocol.h"
#include "fsioutput.h"
#include <hdf5.h>
#include <stdio.h>
#include <string.h>
#include <unistd.h>
#include <math.h>
#include <errno.h>
#include <sys/stat.h>

struct _p_FsiState {
  MPI_Comm comm;
  PetscMPIInt rank, size;
  char path[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN + 8];
  hid_t file; /* rank 0 only */
  int ok; /* rank 0: every HDF5 call of the writer succeeded */
  PetscReal time;
  PetscInt step;
};

int FsiH5WriteDoubles(hid_t file, const char name[], int rank, const hsize_t dims[], const double *data)
{
  hid_t space = H5Screate_simple(rank, dims, NULL), set;
  herr_t err  = -1;
  if (space < 0) return -1;
  set = H5Dcreate2(file, name, H5T_NATIVE_DOUBLE, space, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  if (set >= 0) {
    err = H5Dwrite(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data);
    if (H5Dclose(set) < 0) err = -1;
  }
  H5Sclose(space);
  return err < 0 ? -1 : 0;
}

int FsiH5WriteAttribute(hid_t file, const char name[], hid_t type, hsize_t n, const void *value)
{
  hid_t space = n == 1 ? H5Screate(H5S_SCALAR) : H5Screate_simple(1, &n, NULL), attr;
  herr_t err  = -1;
  if (space < 0) return -1;
  attr = H5Acreate2(file, name, type, space, H5P_DEFAULT, H5P_DEFAULT);
  if (attr >= 0) {
    err = H5Awrite(attr, type, value);
    if (H5Aclose(attr) < 0) err = -1;
  }
  H5Sclose(space);
  return err < 0 ? -1 : 0;
}

/* attribute history_steps: the steps of every run this one continues, and its own (rank 0) */
static PetscErrorCode FsiStateWriteHistory(FsiState st, PetscInt step)
{
  PetscInt  before;
  PetscBool cont;

  PetscFunctionBeginUser;
  PetscCall(FsiGetContinueHistory(&cont, NULL, 0, NULL, &before));
  if (st->rank == 0) {
    long long h = (long long)(before + step);
    st->ok      = st->ok && FsiH5WriteAttribute(st->file, "history_steps", H5T_NATIVE_LLONG, 1, &h) >= 0;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateCreate(MPI_Comm comm, const char path[], PetscReal time, PetscInt step, FsiState *pst)
{
  FsiState st;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&st));
  st->comm    = comm;
  st->time    = time;
  st->step    = step;
  st->file    = -1;
  st->ok      = 1;
  PetscCallMPI(MPI_Comm_rank(comm, &st->rank));
  PetscCallMPI(MPI_Comm_size(comm, &st->size));
  PetscCall(PetscStrncpy(st->path, path, sizeof st->path));
  PetscCall(PetscSNPrintf(st->tmp, sizeof st->tmp, "%s.tmp", path));
  if (st->rank == 0) {
    double t     = (double)time;
    long long s  = (long long)step;
    st->file     = H5Fcreate(st->tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    st->ok       = st->file >= 0;
    st->ok       = st->ok && FsiH5WriteAttribute(st->file, "time", H5T_NATIVE_DOUBLE, 1, &t) >= 0;
    st->ok       = st->ok && FsiH5WriteAttribute(st->file, "step", H5T_NATIVE_LLONG, 1, &s) >= 0;
  }
  PetscCall(FsiStateWriteHistory(st, step));
  *pst = st;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiGatherNodal(MPI_Comm comm, PetscInt nglobal, PetscInt n, const PetscInt gids[], PetscInt ncomp,
                              const PetscReal values[], PetscReal **all)
{
  PetscReal *send, *recv = NULL;
  PetscMPIInt count, *counts = NULL, *displs = NULL, rank, size;
  PetscInt total = 0;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscMalloc1((1 + ncomp) * n + 1, &send));
  for (PetscInt i = 0; i < n; i++) {
    send[(1 + ncomp) * i] = (PetscReal)gids[i];
    for (PetscInt c = 0; c < ncomp; c++) send[(1 + ncomp) * i + 1 + c] = values[ncomp * i + c];
  }
  PetscCall(PetscMPIIntCast((1 + ncomp) * n, &count));
  if (rank == 0) PetscCall(PetscMalloc2(size, &counts, size, &displs));
  PetscCallMPI(MPI_Gather(&count, 1, MPI_INT, counts, 1, MPI_INT, 0, comm));
  if (rank == 0) {
    displs[0] = 0;
    for (PetscMPIInt r = 1; r < size; r++) displs[r] = displs[r - 1] + counts[r - 1];
    total = (displs[size - 1] + counts[size - 1]) / (1 + ncomp);
    PetscCall(PetscMalloc1((1 + ncomp) * total + 1, &recv));
  }
  PetscCallMPI(MPI_Gatherv(send, count, MPIU_REAL, recv, counts, displs, MPIU_REAL, 0, comm));
  PetscCall(PetscFree(send));
  *all = NULL;
  if (rank == 0) {
    PetscCheck(total <= nglobal, PETSC_COMM_SELF, PETSC_ERR_PLIB, "the ranks hold %" PetscInt_FMT " nodes, more than %" PetscInt_FMT, total, nglobal);
    PetscCall(PetscCalloc1(ncomp * nglobal + 1, all));
    for (PetscInt i = 0; i < total; i++) {
      PetscInt g = (PetscInt)recv[(1 + ncomp) * i];
      PetscCheck(g >= 0 && g < nglobal, PETSC_COMM_SELF, PETSC_ERR_PLIB, "node id %" PetscInt_FMT " outside [0, %" PetscInt_FMT ")", g, nglobal);
      for (PetscInt c = 0; c < ncomp; c++) (*all)[ncomp * g + c] = recv[(1 + ncomp) * i + 1 + c];
    }
    PetscCall(PetscFree2(counts, displs));
    PetscCall(PetscFree(recv));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateWriteNodal(FsiState st, const char name[], PetscInt nglobal, PetscInt n, const PetscInt gids[],
                                  PetscInt ncomp, const PetscReal values[])
{
  PetscReal *all;

  PetscFunctionBeginUser;
  PetscCall(FsiGatherNodal(st->comm, nglobal, n, gids, ncomp, values, &all));
  if (st->rank == 0) {
    hsize_t dims[2] = {(hsize_t)nglobal, (hsize_t)ncomp};
    double *data;
    PetscCall(PetscMalloc1(ncomp * nglobal + 1, &data));
    for (PetscInt i = 0; i < ncomp * nglobal; i++) data[i] = (double)all[i];
    st->ok = st->ok && FsiH5WriteDoubles(st->file, name, 2, dims, data) >= 0;
    PetscCall(PetscFree(data));
    PetscCall(PetscFree(all));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateWriteArray(FsiState st, const char name[], PetscInt n, const PetscReal values[])
{
  PetscFunctionBeginUser;
  if (st->rank == 0) {
    hsize_t dims[1] = {(hsize_t)n};
    double *data;
    PetscCall(PetscMalloc1(n + 1, &data));
    for (PetscInt i = 0; i < n; i++) data[i] = (double)values[i];
    st->ok = st->ok && FsiH5WriteDoubles(st->file, name, 1, dims, data) >= 0;
    PetscCall(PetscFree(data));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateCommit(FsiState *pst)
{
  FsiState st = *pst;
  int ok;

  PetscFunctionBeginUser;
  if (st->rank == 0 && st->file >= 0 && H5Fclose(st->file) < 0) st->ok = 0;
  ok = st->ok;
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, st->comm));
  PetscCheck(ok, st->comm, PETSC_ERR_FILE_WRITE, "cannot write the state file %s (HDF5 error above)", st->tmp);
  PetscCall(FsiStateCommitFile(st->comm, st->tmp, st->path));
  PetscCall(PetscFree(*pst));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateOpen(MPI_Comm comm, const char path[], FsiState *pst)
{
  FsiState st;
  char what[256] = "";
  double tv[2] = {0, 0};

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&st));
  st->comm = comm;
  st->file = -1;
  PetscCallMPI(MPI_Comm_rank(comm, &st->rank));
  PetscCallMPI(MPI_Comm_size(comm, &st->size));
  PetscCall(PetscStrncpy(st->path, path, sizeof st->path));
  if (st->rank == 0) {
    if (access(path, R_OK)) PetscCall(PetscSNPrintf(what, sizeof what, "no such file"));
    else {
      H5E_BEGIN_TRY { st->file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT); }
      H5E_END_TRY;
      if (st->file < 0) PetscCall(PetscSNPrintf(what, sizeof what, "cannot open it as an HDF5 file"));
      else {
        long long s = -1;
        int ok      = 0;
        H5E_BEGIN_TRY
        {
          hid_t a = H5Aexists(st->file, "time") > 0 ? H5Aopen(st->file, "time", H5P_DEFAULT) : -1;
          hid_t b = H5Aexists(st->file, "step") > 0 ? H5Aopen(st->file, "step", H5P_DEFAULT) : -1;
          ok      = a >= 0 && b >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, &tv[0]) >= 0 && H5Aread(b, H5T_NATIVE_LLONG, &s) >= 0;
          if (a >= 0) H5Aclose(a);
          if (b >= 0) H5Aclose(b);
        }
        H5E_END_TRY;
        if (!ok) PetscCall(PetscSNPrintf(what, sizeof what, "attributes time and step missing: not a state file"));
        tv[1] = (double)s;
      }
    }
  }
  PetscCallMPI(MPI_Bcast(what, sizeof what, MPI_CHAR, 0, comm));
  if (what[0] && st->rank == 0 && st->file >= 0) H5Fclose(st->file);
  PetscCheck(!what[0], comm, PETSC_ERR_FILE_OPEN, "state file %s: %s", path, what);
  PetscCallMPI(MPI_Bcast(tv, 2, MPI_DOUBLE, 0, comm));
  st->time = (PetscReal)tv[0];
  st->step = (PetscInt)tv[1];
  *pst     = st;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateGetTime(FsiState st, PetscReal *time, PetscInt *step)
{
  PetscFunctionBeginUser;
  if (time) *time = st->time;
  if (step) *step = st->step;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* rank 0: the number of values of dataset name (-1 missing) and, if data, reads them (n values). */
static long long FsiH5Size(hid_t file, const char name[])
{
  hid_t set, space;
  hsize_t dims[H5S_MAX_RANK];
  long long size = 1;
  int rank;

  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return -1;
  set = H5Dopen2(file, name, H5P_DEFAULT);
  if (set < 0) return -1;
  space = H5Dget_space(set);
  rank  = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
  if (rank >= 1 && rank <= H5S_MAX_RANK && H5Sget_simple_extent_dims(space, dims, NULL) == rank)
    for (int r = 0; r < rank; r++) size *= (long long)dims[r];
  else size = -1;
  if (space >= 0) H5Sclose(space);
  H5Dclose(set);
  return size;
}

PetscErrorCode FsiStateGetArrayLength(FsiState st, const char name[], PetscInt *n)
{
  long long len = -1;

  PetscFunctionBeginUser;
  if (st->rank == 0) {
    H5E_BEGIN_TRY { len = FsiH5Size(st->file, name); }
    H5E_END_TRY;
  }
  PetscCallMPI(MPI_Bcast(&len, 1, MPI_LONG_LONG, 0, st->comm));
  *n = (PetscInt)len;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateHas(FsiState st, const char name[], PetscBool *has)
{
  PetscInt n;

  PetscFunctionBeginUser;
  PetscCall(FsiStateGetArrayLength(st, name, &n));
  *has = n >= 0 ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* All n values of dataset name on every rank (buf of n); an error naming the file otherwise. */
static PetscErrorCode FsiStateReadAll(FsiState st, const char name[], PetscInt n, const char shape[], PetscReal buf[])
{
  char what[256] = "";

  PetscFunctionBeginUser;
  if (st->rank == 0) {
    long long len = -1;
    double *data;
    PetscCall(PetscMalloc1(n + 1, &data));
    H5E_BEGIN_TRY
    {
      len = FsiH5Size(st->file, name);
      if (len == (long long)n) {
        hid_t set = H5Dopen2(st->file, name, H5P_DEFAULT);
        if (set < 0 || H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) < 0) len = -2;
        if (set >= 0) H5Dclose(set);
      }
    }
    H5E_END_TRY;
    if (len == -1) PetscCall(PetscSNPrintf(what, sizeof what, "dataset %s missing", name));
    else if (len == -2) PetscCall(PetscSNPrintf(what, sizeof what, "dataset %s unreadable", name));
    else if (len != (long long)n)
      PetscCall(PetscSNPrintf(what, sizeof what, "dataset %s holds %lld values, this run needs %s (a state of another mesh or case?)", name, len, shape));
    for (PetscInt i = 0; !what[0] && i < n; i++) {
      buf[i] = (PetscReal)data[i];
      if (PetscIsInfOrNanReal(buf[i])) PetscCall(PetscSNPrintf(what, sizeof what, "dataset %s: value %" PetscInt_FMT " is not a number", name, i));
    }
    PetscCall(PetscFree(data));
  }
  PetscCallMPI(MPI_Bcast(what, sizeof what, MPI_CHAR, 0, st->comm));
  PetscCheck(!what[0], st->comm, PETSC_ERR_FILE_UNEXPECTED, "state file %s: %s", st->path, what);
  {
    PetscMPIInt nn;
    PetscCall(PetscMPIIntCast(n, &nn));
    PetscCallMPI(MPI_Bcast(buf, nn, MPIU_REAL, 0, st->comm));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateReadNodal(FsiState st, const char name[], PetscInt nglobal, PetscInt n, const PetscInt gids[],
                                 PetscInt ncomp, PetscReal values[])
{
  PetscReal *all;
  char shape[96];

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(shape, sizeof shape, "[%" PetscInt_FMT ",%" PetscInt_FMT "]", nglobal, ncomp));
  PetscCall(PetscMalloc1(ncomp * nglobal + 1, &all));
  PetscCall(FsiStateReadAll(st, name, ncomp * nglobal, shape, all));
  for (PetscInt i = 0; i < n; i++)
    for (PetscInt c = 0; c < ncomp; c++) values[ncomp * i + c] = all[ncomp * gids[i] + c];
  PetscCall(PetscFree(all));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateReadArray(FsiState st, const char name[], PetscInt n, PetscReal values[])
{
  char shape[64];

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(shape, sizeof shape, "%" PetscInt_FMT, n));
  PetscCall(FsiStateReadAll(st, name, n, shape, values));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateClose(FsiState *pst)
{
  PetscFunctionBeginUser;
  if (!*pst) PetscFunctionReturn(PETSC_SUCCESS);
  if ((*pst)->rank == 0 && (*pst)->file >= 0) H5Fclose((*pst)->file);
  PetscCall(PetscFree(*pst));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The generation before of a state file: X.h5 -> X-previous.h5 (the one rule for the name) */
static void FsiStatePreviousName(const char path[], char prev[], size_t len)
{
  size_t l = strlen(path);
  int    n = (l > 3 && !strcmp(path + l - 3, ".h5")) ? snprintf(prev, len, "%.*s-previous.h5", (int)(l - 3), path) : snprintf(prev, len, "%s-previous", path);
  if (n < 0 || (size_t)n >= len) prev[0] = 0; /* too long a path: no generation before (never on PETSC_MAX_PATH_LEN paths) */
}

/* DIR/<role>-state.h5 (which = 0) or its generation before, DIR/<role>-state-previous.h5 (which = 1) */
static void FsiStatePath(const char dir[], FsiRole role, int which, char path[], size_t len)
{
  char cur[PETSC_MAX_PATH_LEN + 32];
  snprintf(cur, sizeof cur, "%s/%s-state.h5", dir, FsiRoleNames[role]);
  if (which) FsiStatePreviousName(cur, path, len);
  else snprintf(path, len, "%s", cur);
}

PetscErrorCode FsiStateCommitFile(MPI_Comm comm, const char tmp[], const char path[])
{
  PetscMPIInt rank;
  int err = 0;
  char prev[PETSC_MAX_PATH_LEN + 16] = "";

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0 && !access(path, F_OK)) { /* the generation before stays, as <role>-state-previous.h5 */
    FsiStatePreviousName(path, prev, sizeof prev);
    if (prev[0]) err = rename(path, prev);
  }
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(err == 0, comm, PETSC_ERR_FILE_WRITE, "cannot rename %s to %s", path, prev);
  PetscCall(FsiOutputCommitFile(comm, tmp, path));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the time of a state file, or NAN when it is missing or unreadable (not collective) */
static double FsiStateTryTime(const char path[])
{
  double t = NAN;
  if (access(path, R_OK)) return t;
  H5E_BEGIN_TRY
  {
    hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
    if (f >= 0) {
      hid_t a = H5Aexists(f, "time") > 0 ? H5Aopen(f, "time", H5P_DEFAULT) : -1;
      if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, &t) < 0) t = NAN;
      if (a >= 0) H5Aclose(a);
      H5Fclose(f);
    }
  }
  H5E_END_TRY;
  return t;
}

PetscBool FsiSameTime(double a, double b)
{
  return fabs(a - b) <= 1e-9 * PetscMax(1.0, fabs(a)) ? PETSC_TRUE : PETSC_FALSE;
}

PetscErrorCode FsiContinueChoose(const char dir[], const PetscBool present[], FsiRole role, char path[], size_t len, PetscReal *time)
{
  double t[FSI_NUM_ROLES][2];
  char p[PETSC_MAX_PATH_LEN + 32], found[512] = "";
  int first = -1;

  PetscFunctionBeginUser;
  {
    struct stat st;
    int e = stat(dir, &st) ? errno : 0;
    PetscCheck(!e, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "continue_from %s %s: %s (it names the output folder of the run to continue)", dir,
               FsiOptionOrigin("continue_from"), strerror(e));
    PetscCheck(S_ISDIR(st.st_mode), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN,
               "continue_from %s %s is a file, not a folder: give the output folder of the run to continue (the one holding its *-state.h5)", dir,
               FsiOptionOrigin("continue_from"));
  }
  for (int r = 0; r < FSI_NUM_ROLES; r++) {
    if (!present[r]) continue;
    for (int w = 0; w < 2; w++) {
      FsiStatePath(dir, (FsiRole)r, w, p, sizeof p);
      t[r][w] = FsiStateTryTime(p);
    }
    FsiStatePath(dir, (FsiRole)r, 0, p, sizeof p);
    PetscCheck(!isnan(t[r][0]) || !isnan(t[r][1]), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN,
               "continue_from %s %s: there is no readable %s-state.h5 in that folder (a run writes its components' state "
               "files at its end and every checkpoint_interval steps; was it written by a run with a %s?)",
               dir, FsiOptionOrigin("continue_from"), FsiRoleNames[r], FsiRoleNames[r]);
    if (first < 0) first = r;
    snprintf(found + strlen(found), sizeof found - strlen(found), "%s%s at t = %.10g", found[0] ? "; " : "", FsiRoleNames[r], isnan(t[r][0]) ? t[r][1] : t[r][0]);
    if (!isnan(t[r][0]) && !isnan(t[r][1])) snprintf(found + strlen(found), sizeof found - strlen(found), " and %.10g", t[r][1]);
  }
  PetscCheck(first >= 0 && present[role], PETSC_COMM_SELF, PETSC_ERR_PLIB, "FsiContinueChoose: role %s is not in the run", FsiRoleNames[role]);
  /* the latest time at which every component has a state: the current files, or after a run stopped
     between its components' checkpoints of one step, the generation before for some of them */
  {
    double best = NAN;
    for (int w = 0; w < 2; w++) {
      double T = t[first][w];
      PetscBool all = !isnan(T) ? PETSC_TRUE : PETSC_FALSE;
      for (int r = 0; all && r < FSI_NUM_ROLES; r++)
        if (present[r]) all = (FsiSameTime(t[r][0], T) || FsiSameTime(t[r][1], T)) ? PETSC_TRUE : PETSC_FALSE;
      if (all && (isnan(best) || T > best)) best = T;
    }
    PetscCheck(!isnan(best), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
               "continue_from %s: its state files come from different steps and no step is common to all (%s): continue from a folder whose run ended or was stopped between checkpoints",
               dir, found);
    FsiStatePath(dir, role, FsiSameTime(t[role][0], best) ? 0 : 1, path, len);
    if (time) *time = (PetscReal)best;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiGetContinueState(FsiRole role, char path[], size_t len, PetscBool *set)
{
  char dir[PETSC_MAX_PATH_LEN];
  PetscBool present[FSI_NUM_ROLES] = {PETSC_FALSE};
  const FsiProcInfo *table;
  int size;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-continue_from", dir, sizeof dir, set));
  if (*set && !dir[0]) *set = PETSC_FALSE; /* an empty value unsets it */
  if (!*set) PetscFunctionReturn(PETSC_SUCCESS);
  { /* chosen once per process and role: the same answer every time, and the files opened once */
    static char cached_dir[FSI_NUM_ROLES][PETSC_MAX_PATH_LEN], cached_path[FSI_NUM_ROLES][PETSC_MAX_PATH_LEN + 32];
    if (!cached_path[role][0] || strcmp(cached_dir[role], dir)) {
      PetscCall(FsiGetProcTable(&table, &size)); /* the components of this job */
      for (int i = 0; i < size; i++)
        if (table[i].role >= 0 && table[i].role < FSI_NUM_ROLES) present[table[i].role] = PETSC_TRUE;
      present[role] = PETSC_TRUE;
      PetscCall(FsiContinueChoose(dir, present, role, cached_path[role], sizeof cached_path[role], NULL));
      snprintf(cached_dir[role], sizeof cached_dir[role], "%s", dir);
    }
    snprintf(path, len, "%s", cached_path[role]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static struct {
  PetscBool done, cont;
  char      dir[PETSC_MAX_PATH_LEN];
  double    time;
  long long steps;
} history;

int FsiContinueHistoryKnown(long long *steps, const char **dir)
{
  if (!history.done || !history.cont) return 0;
  *steps = history.steps;
  *dir   = history.dir;
  return 1;
}

PetscErrorCode FsiGetContinueHistory(PetscBool *set, char dir[], size_t len, PetscReal *time, PetscInt *steps)
{
  PetscFunctionBeginUser;
  if (!history.done) {
    char path[PETSC_MAX_PATH_LEN];
    PetscCall(FsiGetContinueState(FsiGetRole(), path, sizeof path, &history.cont));
    if (history.cont) {
      int ok = 0;
      PetscCall(PetscOptionsGetString(NULL, NULL, "-continue_from", history.dir, sizeof history.dir, NULL));
      H5E_BEGIN_TRY
      {
        hid_t f = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
        if (f >= 0) {
          /* history_steps; a file of a version before it has step, the steps of the run that wrote it */
          const char *key = H5Aexists(f, "history_steps") > 0 ? "history_steps" : "step";
          hid_t       a   = H5Aexists(f, "time") > 0 ? H5Aopen(f, "time", H5P_DEFAULT) : -1;
          hid_t       b   = H5Aexists(f, key) > 0 ? H5Aopen(f, key, H5P_DEFAULT) : -1;
          ok = a >= 0 && b >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, &history.time) >= 0 && H5Aread(b, H5T_NATIVE_LLONG, &history.steps) >= 0;
          if (a >= 0) H5Aclose(a);
          if (b >= 0) H5Aclose(b);
          H5Fclose(f);
        }
      }
      H5E_END_TRY;
      PetscCheck(ok && history.steps >= 0, PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
                 "state file %s: cannot read its time and steps (attributes time, history_steps): not a state file of this framework", path);
    }
    history.done = PETSC_TRUE;
  }
  *set = history.cont;
  if (dir) snprintf(dir, len, "%s", history.cont ? history.dir : "");
  if (time) *time = history.cont ? (PetscReal)history.time : 0;
  if (steps) *steps = history.cont ? (PetscInt)history.steps : 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiGetCheckpointInterval(PetscInt *every)
{
  PetscFunctionBeginUser;
  *every = 0;
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-checkpoint_interval", every, NULL));
  PetscCheck(*every >= 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "checkpoint_interval = %" PetscInt_FMT " %s must not be negative (steps between state files; 0: at the end only)",
             *every, FsiOptionOrigin("checkpoint_interval"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiCheckpointDue(PetscInt run_steps, PetscBool *due)
{
  PetscInt  every, before;
  PetscBool cont;

  PetscFunctionBeginUser;
  PetscCall(FsiGetCheckpointInterval(&every));
  PetscCall(FsiGetContinueHistory(&cont, NULL, 0, NULL, &before));
  *due = (every > 0 && run_steps > 0 && (before + run_steps) % every == 0) ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiStateFileTime(const char path[], PetscReal *time)
{
  double t = FsiStateTryTime(path);

  PetscFunctionBeginUser;
  PetscCheck(!isnan(t) && isfinite(t), PETSC_COMM_SELF, PETSC_ERR_FILE_UNEXPECTED,
             "state file %s: cannot read its time (attribute time): not a state file of this framework", path);
  *time = (PetscReal)t;
  PetscFunctionReturn(PETSC_SUCCESS);
}
