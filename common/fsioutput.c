/* HDF5 + XDMF field output and CSV time series. See fsioutput.h. */
#include "fsioutput.h"
#include "fsimesh.h"
#include "fsistate.h"
#include <hdf5.h>
#include <glob.h>
#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <limits.h>
#include <unistd.h>

#define FSI_OUTPUT_MAX_FIELDS 16

/* Every HDF5 call goes through this: a negative return is an error naming the call. */
#define FsiH5Call(expr, what)                                                                                          \
  do {                                                                                                                 \
    if ((expr) < 0) SETERRQ(PETSC_COMM_SELF, PETSC_ERR_LIB, "HDF5 call %s failed (%s)", what, out->current_tmp);       \
  } while (0)

typedef struct {
  char name[64];
  PetscInt ncomp;
  PetscBool cell;
} FsiOutputField;

typedef struct {
  PetscInt step;
  PetscReal time;
  PetscInt nfields;
  FsiOutputField fields[FSI_OUTPUT_MAX_FIELDS];
} FsiOutputStep;

struct _p_FsiOutput {
  DM dm;
  MPI_Comm comm;
  char dir[PETSC_MAX_PATH_LEN], name[256];
  char current_tmp[PETSC_MAX_PATH_LEN], current_path[PETSC_MAX_PATH_LEN];
  PetscInt vStart, vEnd, cStart, cEnd, nen;
  PetscInt nowned, vertex_offset, nvertices; /* owned vertices, first global row, total rows */
  PetscInt cell_offset, ncells;
  const char *topology; /* XDMF TopologyType */
  hid_t file;           /* the step file being written, or -1 */
  FsiOutputStep *steps;
  PetscInt nsteps, maxsteps;
  PetscInt step_offset; /* a continued run's: the steps of the history before it */
};

static PetscErrorCode FsiOutputOpen(FsiOutput out, const char path[])
{
  hid_t fapl;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(out->current_path, sizeof(out->current_path), "%s", path));
  PetscCall(PetscSNPrintf(out->current_tmp, sizeof(out->current_tmp), "%s.tmp", path));
  fapl = H5Pcreate(H5P_FILE_ACCESS);
  FsiH5Call(fapl, "H5Pcreate");
  FsiH5Call(H5Pset_fapl_mpio(fapl, out->comm, MPI_INFO_NULL), "H5Pset_fapl_mpio");
  out->file = H5Fcreate(out->current_tmp, H5F_ACC_TRUNC, H5P_DEFAULT, fapl);
  FsiH5Call(out->file, "H5Fcreate");
  FsiH5Call(H5Pclose(fapl), "H5Pclose");
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiOutputClose(FsiOutput out)
{
  PetscFunctionBeginUser;
  FsiH5Call(H5Fclose(out->file), "H5Fclose");
  out->file = -1;
  PetscCall(FsiOutputCommitFile(out->comm, out->current_tmp, out->current_path));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* A [rows, ncomp] dataset; this rank writes rows [offset, offset + nlocal). */
static PetscErrorCode FsiOutputWriteDataset(FsiOutput out, const char name[], hid_t type, PetscInt nrows,
                                            PetscInt offset, PetscInt nlocal, PetscInt ncomp, const void *buf)
{
  hsize_t dims[2] = {(hsize_t)nrows, (hsize_t)ncomp}, start[2] = {(hsize_t)offset, 0},
          count[2] = {(hsize_t)nlocal, (hsize_t)ncomp};
  hid_t filespace, memspace, dset, dxpl;

  PetscFunctionBeginUser;
  filespace = H5Screate_simple(2, dims, NULL);
  FsiH5Call(filespace, "H5Screate_simple");
  dset = H5Dcreate2(out->file, name, type, filespace, H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
  FsiH5Call(dset, "H5Dcreate2");
  memspace = H5Screate_simple(2, count, NULL);
  FsiH5Call(memspace, "H5Screate_simple");
  if (nlocal > 0)
    FsiH5Call(H5Sselect_hyperslab(filespace, H5S_SELECT_SET, start, NULL, count, NULL), "H5Sselect_hyperslab");
  else {
    FsiH5Call(H5Sselect_none(filespace), "H5Sselect_none");
    FsiH5Call(H5Sselect_none(memspace), "H5Sselect_none");
  }
  dxpl = H5Pcreate(H5P_DATASET_XFER);
  FsiH5Call(dxpl, "H5Pcreate");
  FsiH5Call(H5Pset_dxpl_mpio(dxpl, H5FD_MPIO_COLLECTIVE), "H5Pset_dxpl_mpio");
  FsiH5Call(H5Dwrite(dset, type, memspace, filespace, dxpl, buf), "H5Dwrite");
  FsiH5Call(H5Pclose(dxpl), "H5Pclose");
  FsiH5Call(H5Sclose(memspace), "H5Sclose");
  FsiH5Call(H5Dclose(dset), "H5Dclose");
  FsiH5Call(H5Sclose(filespace), "H5Sclose");
  PetscFunctionReturn(PETSC_SUCCESS);
}

static hid_t FsiH5IntType(void)
{
  return sizeof(PetscInt) == 8 ? H5T_NATIVE_LLONG : H5T_NATIVE_INT;
}

PetscErrorCode FsiOutputCommitFile(MPI_Comm comm, const char tmp[], const char path[])
{
  PetscMPIInt rank;
  int err = 0;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Barrier(comm));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) err = rename(tmp, path);
  PetscCallMPI(MPI_Bcast(&err, 1, MPI_INT, 0, comm));
  PetscCheck(err == 0, comm, PETSC_ERR_FILE_WRITE, "cannot rename %s to %s", tmp, path);
  PetscFunctionReturn(PETSC_SUCCESS);
}


/* ---- a continued run's output carries the history it continues (fsioutput.h) ---- */

/* rank 0, serial HDF5: dataset name as n rows of c values (doubles; c = 1 for a 1-D dataset) */
static int FsiH5ReadRows(hid_t f, const char name[], double **v, hsize_t *n, hsize_t *c)
{
  hid_t d, sp;
  hsize_t dims[2] = {0, 1};
  int nd, ok = 0;

  *v = NULL;
  if (H5Lexists(f, name, H5P_DEFAULT) <= 0) return 0;
  d = H5Dopen2(f, name, H5P_DEFAULT);
  if (d < 0) return 0;
  sp = H5Dget_space(d);
  nd = sp >= 0 ? H5Sget_simple_extent_ndims(sp) : -1;
  if (nd == 1 || nd == 2) {
    H5Sget_simple_extent_dims(sp, dims, NULL);
    if (nd == 1) dims[1] = 1;
    *v = (double *)malloc(sizeof(double) * (dims[0] * dims[1] + 1));
    ok = *v && H5Dread(d, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, *v) >= 0;
  }
  if (sp >= 0) H5Sclose(sp);
  H5Dclose(d);
  if (!ok) {
    free(*v);
    *v = NULL;
  }
  *n = dims[0];
  *c = dims[1];
  return ok;
}

/* the step grids of an XDMF index written by FsiOutputWriteXdmf: *steps (malloc'd), -1 if unreadable */
static PetscInt FsiXdmfParse(const char path[], FsiOutputStep **steps)
{
  FILE *f = fopen(path, "r");
  char *text, *p;
  long len;
  PetscInt n = 0, cap = 16;

  *steps = NULL;
  if (!f) return -1;
  fseek(f, 0, SEEK_END);
  len = ftell(f);
  fseek(f, 0, SEEK_SET);
  text = (char *)malloc((size_t)len + 1);
  if (!text || fread(text, 1, (size_t)len, f) != (size_t)len) {
    fclose(f);
    free(text);
    return -1;
  }
  fclose(f);
  text[len] = 0;
  *steps = (FsiOutputStep *)calloc((size_t)cap, sizeof(FsiOutputStep));
  for (p = strstr(text, "<Grid Name=\"step "); p; p = strstr(p, "<Grid Name=\"step ")) {
    char *end = strstr(p, "</Grid>"), *a, *t;
    FsiOutputStep *s;
    if (!end) break;
    *end = 0;
    if (n == cap) {
      cap *= 2;
      *steps = (FsiOutputStep *)realloc(*steps, sizeof(FsiOutputStep) * (size_t)cap);
    }
    s = &(*steps)[n];
    memset(s, 0, sizeof *s);
    s->step = (PetscInt)strtoll(p + strlen("<Grid Name=\"step "), NULL, 10);
    t       = strstr(p, "<Time Value=\"");
    if (!t) break;
    s->time = (PetscReal)strtod(t + strlen("<Time Value=\""), NULL);
    for (a = strstr(p, "<Attribute Name=\""); a && s->nfields < FSI_OUTPUT_MAX_FIELDS; a = strstr(a + 1, "<Attribute Name=\"")) {
      FsiOutputField *fld = &s->fields[s->nfields];
      char *q = a + strlen("<Attribute Name=\""), *c = strstr(a, "Center=\""), *dm = strstr(a, "Dimensions=\"");
      size_t l = strcspn(q, "\"");
      if (!c || !dm || l >= sizeof fld->name) break;
      memcpy(fld->name, q, l);
      fld->name[l] = 0;
      fld->cell    = !strncmp(c + strlen("Center=\""), "Cell", 4) ? PETSC_TRUE : PETSC_FALSE;
      q            = dm + strlen("Dimensions=\"");
      strtoll(q, &q, 10);
      fld->ncomp = (PetscInt)strtoll(q, NULL, 10);
      s->nfields++;
    }
    n++;
    p = end + 1;
  }
  free(text);
  return n;
}

/* rank 0: writes file `to` with the datasets of `from` (fields of step s), their rows put in this
   run's order (row r of a nodal field is the old file's row vrow[r], of a cell field crow[r]) */
static const char *FsiOutputRewrite(const char from[], const char to[], const FsiOutputStep *s, const long long vrow[], hsize_t nv,
                                    const long long crow[], hsize_t nc)
{
  char tmp[2 * PETSC_MAX_PATH_LEN + 8];
  hid_t in, outf;
  const char *why = NULL;

  snprintf(tmp, sizeof tmp, "%s.tmp", to);
  H5E_BEGIN_TRY { in = H5Fopen(from, H5F_ACC_RDONLY, H5P_DEFAULT); }
  H5E_END_TRY;
  if (in < 0) return "cannot be read";
  outf = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
  if (outf < 0) {
    H5Fclose(in);
    return "cannot be written here";
  }
  for (PetscInt j = 0; j < s->nfields && !why; j++) {
    const FsiOutputField *fld = &s->fields[j];
    double *v, *w;
    hsize_t n, c, dims[2];
    const long long *row = fld->cell ? crow : vrow;
    if (!FsiH5ReadRows(in, fld->name, &v, &n, &c)) {
      why = "lacks a field its index names";
      break;
    }
    if (n != (fld->cell ? nc : nv)) why = "has a field of another mesh";
    w = (double *)malloc(sizeof(double) * (n * c + 1));
    if (!w) why = "is too large to rewrite here (out of memory)";
    for (hsize_t r = 0; !why && r < n; r++)
      for (hsize_t k = 0; k < c; k++) w[r * c + k] = v[(hsize_t)row[r] * c + k];
    dims[0] = n, dims[1] = c;
    if (!why && FsiH5WriteDoubles(outf, fld->name, 2, dims, w) < 0) why = "cannot be written here";
    free(v);
    free(w);
  }
  H5Fclose(in);
  if (H5Fclose(outf) < 0 && !why) why = "cannot be written here";
  if (!why && rename(tmp, to)) why = "cannot be renamed into place";
  if (why) (void)remove(tmp);
  return why;
}

/* rank 0: the rows of this run's mesh file in the old one's order: vrow[r] (crow[r]) is the row of the
   old mesh file with the global id of this file's row r; *same when every row is where it was */
static const char *FsiOutputRowMap(const char oldmesh[], const char newmesh[], long long **vrow, hsize_t *nv, long long **crow, hsize_t *nc, PetscBool *same)
{
  const char *names[2] = {"vertex_gid", "cell_gid"};
  long long **rows[2] = {vrow, crow};
  hsize_t *counts[2] = {nv, nc};
  const char *why = NULL;
  hid_t fo = -1, fn = -1;

  H5E_BEGIN_TRY
  {
    fo = H5Fopen(oldmesh, H5F_ACC_RDONLY, H5P_DEFAULT);
    fn = fo >= 0 ? H5Fopen(newmesh, H5F_ACC_RDONLY, H5P_DEFAULT) : -1;
  }
  H5E_END_TRY;
  *same = PETSC_TRUE;
  *vrow = *crow = NULL;
  if (fo < 0 || fn < 0) why = "its mesh file cannot be read";
  for (int k = 0; k < 2 && !why; k++) {
    double *go, *gn;
    hsize_t no, nn, c;
    long long gmax = -1, *pos;
    int have = FsiH5ReadRows(fo, names[k], &go, &no, &c);
    have     = FsiH5ReadRows(fn, names[k], &gn, &nn, &c) && have;
    if (!have) {
      free(go);
      free(gn);
      why = "its mesh file has no node ids";
      break;
    }
    if (no != nn) why = "it is on another mesh";
    for (hsize_t r = 0; !why && r < no; r++) gmax = PetscMax(gmax, (long long)go[r]);
    pos = (long long *)malloc(sizeof(long long) * (size_t)(gmax + 2));
    *rows[k] = (long long *)malloc(sizeof(long long) * (nn + 1));
    if (!pos || !*rows[k]) why = "its node ids take too much memory";
    for (long long g = 0; !why && g <= gmax; g++) pos[g] = -1;
    for (hsize_t r = 0; !why && r < no; r++)
      if (go[r] >= 0) pos[(long long)go[r]] = (long long)r;
    for (hsize_t r = 0; !why && r < nn; r++) {
      long long g = (long long)gn[r];
      if (g < 0 || g > gmax || pos[g] < 0) why = "it is on another mesh";
      else (*rows[k])[r] = pos[g];
      if (!why && (*rows[k])[r] != (long long)r) *same = PETSC_FALSE;
    }
    *counts[k] = nn;
    free(pos);
    free(go);
    free(gn);
  }
  if (fo >= 0) H5Fclose(fo);
  if (fn >= 0) H5Fclose(fn);
  return why;
}

static PetscErrorCode FsiOutputWriteXdmf(FsiOutput out);

/* A continued run: the old folder's steps up to the time it continues from, their files brought into
   this folder (hard links when the rows are in the same order, else rewritten in this run's order) */
static PetscErrorCode FsiOutputCarry(FsiOutput out)
{
  char index[PETSC_MAX_PATH_LEN + 300], old[PETSC_MAX_PATH_LEN], olddir[PETSC_MAX_PATH_LEN];
  char why[5 * PETSC_MAX_PATH_LEN] = "";
  PetscBool cont;
  PetscReal time;
  PetscMPIInt rank;
  PetscInt nkeep = 0;
  FsiOutputStep *keep = NULL;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(index, sizeof index, "%s/%s.xdmf", out->dir, out->name));
  PetscCall(FsiContinueCounterpart(index, old, sizeof old, &cont, &time, &out->step_offset));
  if (!cont) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_rank(out->comm, &rank));
  snprintf(olddir, sizeof olddir, "%s", old);
  if (strrchr(olddir, '/')) *strrchr(olddir, '/') = 0;
  if (rank == 0) {
    FsiOutputStep *steps;
    PetscInt n = FsiXdmfParse(old, &steps);
    long long *vrow = NULL, *crow = NULL;
    hsize_t nv = 0, nc = 0;
    PetscBool same = PETSC_FALSE;
    char oldmesh[2 * PETSC_MAX_PATH_LEN], newmesh[2 * PETSC_MAX_PATH_LEN];
    const char *w = NULL;
    snprintf(oldmesh, sizeof oldmesh, "%s/%s-mesh.h5", olddir, out->name);
    snprintf(newmesh, sizeof newmesh, "%s/%s-mesh.h5", out->dir, out->name);
    if (n < 0) { /* no index: a loss only if the run wrote field steps (with output_interval beyond its steps it wrote none) */
      char   pattern[2 * PETSC_MAX_PATH_LEN];
      glob_t g;
      snprintf(pattern, sizeof pattern, "%s/%s-[0-9][0-9][0-9][0-9][0-9][0-9].h5", olddir, out->name);
      if (!glob(pattern, 0, NULL, &g)) snprintf(why, sizeof why, "%s is missing or unreadable", old);
      globfree(&g);
    }
    else if (n > 0 && (w = FsiOutputRowMap(oldmesh, newmesh, &vrow, &nv, &crow, &nc, &same))) snprintf(why, sizeof why, "%s: %s", old, w);
    PetscCall(PetscCalloc1(PetscMax(n, 0) + 1, &keep));
    for (PetscInt i = 0; i < n && !why[0]; i++) {
      const FsiOutputStep *s = &steps[i];
      char from[2 * PETSC_MAX_PATH_LEN], to[2 * PETSC_MAX_PATH_LEN];
      /* the steps up to the continued one; a run's closing fields (its averages) are the continued run's to write */
      if (s->step >= FSI_OUTPUT_FINAL_STEP || (s->time > time && !FsiSameTime(s->time, time))) continue;
      snprintf(from, sizeof from, "%s/%s-%06" PetscInt_FMT ".h5", olddir, out->name, s->step);
      snprintf(to, sizeof to, "%s/%s-%06" PetscInt_FMT ".h5", out->dir, out->name, s->step);
      (void)remove(to);
      if (!(same && !link(from, to)) && (w = FsiOutputRewrite(from, to, s, vrow, nv, crow, nc))) snprintf(why, sizeof why, "%s %s", from, w);
      else keep[nkeep++] = *s;
    }
    free(steps);
    free(vrow);
    free(crow);
    if (why[0]) { /* none carried: the files brought so far go again */
      for (PetscInt i = 0; i < nkeep; i++) {
        char to[2 * PETSC_MAX_PATH_LEN];
        snprintf(to, sizeof to, "%s/%s-%06" PetscInt_FMT ".h5", out->dir, out->name, keep[i].step);
        (void)remove(to);
      }
      nkeep = 0;
      PetscCall(PetscFPrintf(PETSC_COMM_SELF, stderr, "%s: note: %s, so %s/%s.xdmf holds this run's steps only\n", FsiGetName(), why, out->dir, out->name));
    }
  }
  PetscCallMPI(MPI_Bcast(&nkeep, 1, MPIU_INT, 0, out->comm));
  if (rank) PetscCall(PetscCalloc1(nkeep + 1, &keep));
  PetscCallMPI(MPI_Bcast(keep, (PetscMPIInt)(nkeep * (PetscInt)sizeof(FsiOutputStep)), MPI_BYTE, 0, out->comm));
  out->maxsteps = PetscMax(16, 2 * nkeep);
  PetscCall(PetscCalloc1(out->maxsteps, &out->steps));
  PetscCall(PetscArraycpy(out->steps, keep, nkeep));
  out->nsteps = nkeep;
  PetscCall(PetscFree(keep));
  PetscCall(FsiOutputWriteXdmf(out));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiOutputCreate(DM dm, const char dir[], const char name[], FsiOutput *outp)
{
  FsiOutput out;
  IS numbering;
  const PetscInt *num;
  PetscInt dim, nc, local[2], scan[2], total[2];
  DMPolytopeType ct = DM_POLYTOPE_UNKNOWN;
  PetscInt *conn, *cgid_rows, *vgid_rows;
  PetscReal *xyz;
  const PetscInt *vgid, *cgid;
  char path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&out));
  out->dm   = dm;
  out->comm = PetscObjectComm((PetscObject)dm);
  out->file = -1;
  PetscCall(PetscObjectReference((PetscObject)dm));
  PetscCall(PetscStrncpy(out->dir, dir, sizeof(out->dir)));
  PetscCall(PetscStrncpy(out->name, name, sizeof(out->name)));
  PetscCall(DMGetDimension(dm, &dim));
  PetscCall(DMPlexGetDepthStratum(dm, 0, &out->vStart, &out->vEnd));
  PetscCall(DMPlexGetHeightStratum(dm, 0, &out->cStart, &out->cEnd));
  nc = out->cEnd - out->cStart;
  if (nc > 0) PetscCall(DMPlexGetCellType(dm, out->cStart, &ct));
  {
    PetscInt cti = (PetscInt)ct, ctmax;
    PetscCall(MPIU_Allreduce(&cti, &ctmax, 1, MPIU_INT, MPI_MAX, out->comm));
    ct = (DMPolytopeType)ctmax;
  }
  for (PetscInt c = out->cStart; c < out->cEnd; c++) {
    DMPolytopeType cc;
    PetscCall(DMPlexGetCellType(dm, c, &cc));
    PetscCheck(cc == ct, PETSC_COMM_SELF, PETSC_ERR_SUP, "output of meshes with mixed cell types is not supported");
  }
  switch (ct) {
  case DM_POLYTOPE_TETRAHEDRON:
    out->topology = "Tetrahedron";
    out->nen      = 4;
    break;
  case DM_POLYTOPE_HEXAHEDRON:
    out->topology = "Hexahedron";
    out->nen      = 8;
    break;
  case DM_POLYTOPE_TRIANGLE:
    out->topology = "Triangle";
    out->nen      = 3;
    break;
  case DM_POLYTOPE_QUADRILATERAL:
    out->topology = "Quadrilateral";
    out->nen      = 4;
    break;
  default:
    SETERRQ(out->comm, PETSC_ERR_SUP, "output of cell type %s is not supported", DMPolytopeTypes[ct]);
  }

  /* global rows: owned vertices rank by rank in local order (DMPlex's vertex numbering) */
  PetscCall(DMPlexGetVertexNumbering(dm, &numbering));
  PetscCall(ISGetIndices(numbering, &num));
  out->nowned = 0;
  for (PetscInt v = 0; v < out->vEnd - out->vStart; v++)
    if (num[v] >= 0) out->nowned++;
  local[0] = out->nowned;
  local[1] = nc;
  PetscCallMPI(MPI_Scan(local, scan, 2, MPIU_INT, MPI_SUM, out->comm));
  PetscCall(MPIU_Allreduce(local, total, 2, MPIU_INT, MPI_SUM, out->comm));
  out->vertex_offset = scan[0] - local[0];
  out->cell_offset   = scan[1] - local[1];
  out->nvertices     = total[0];
  out->ncells        = total[1];

  PetscCall(PetscMalloc4(3 * out->nowned + 1, &xyz, out->nen * nc + 1, &conn, nc + 1, &cgid_rows, out->nowned + 1,
                         &vgid_rows));
  {
    Vec X;
    PetscSection cs;
    const PetscScalar *x;
    PetscInt k        = 0;
    PetscBool havegid = PETSC_TRUE;
    PetscContainer cont;
    PetscCall(PetscObjectQuery((PetscObject)dm, "FsiMeshInfo", (PetscObject *)&cont));
    havegid = cont ? PETSC_TRUE : PETSC_FALSE;
    vgid = cgid = NULL;
    if (havegid) {
      PetscCall(FsiMeshGetVertexGlobalIds(dm, &vgid));
      PetscCall(FsiMeshGetCellGlobalIds(dm, &cgid));
    }
    PetscCall(DMGetCoordinatesLocal(dm, &X));
    PetscCall(DMGetCoordinateSection(dm, &cs));
    PetscCall(VecGetArrayRead(X, &x));
    for (PetscInt v = out->vStart; v < out->vEnd; v++) {
      PetscInt off, cdim;
      if (num[v - out->vStart] < 0) continue;
      PetscCall(PetscSectionGetOffset(cs, v, &off));
      PetscCall(PetscSectionGetDof(cs, v, &cdim));
      for (PetscInt d = 0; d < 3; d++) xyz[3 * k + d] = d < cdim ? PetscRealPart(x[off + d]) : 0.0;
      vgid_rows[k] = vgid ? vgid[v - out->vStart] : num[v - out->vStart];
      k++;
    }
    PetscCall(VecRestoreArrayRead(X, &x));
    for (PetscInt c = out->cStart; c < out->cEnd; c++) {
      PetscInt nv, verts[FSI_MESH_MAX_CELL_VERTICES], g[FSI_MESH_MAX_CELL_VERTICES];
      PetscInt *row = &conn[(c - out->cStart) * out->nen];
      PetscCall(FsiMeshGetPointVertices(dm, c, &nv, verts, NULL));
      PetscCheck(nv == out->nen, PETSC_COMM_SELF, PETSC_ERR_PLIB,
                 "cell %" PetscInt_FMT " has %" PetscInt_FMT " vertices", c, nv);
      for (PetscInt i = 0; i < nv; i++) {
        PetscInt n = num[verts[i] - out->vStart];
        g[i]       = n >= 0 ? n : -(n + 1);
      }
      /* DMPlex closure order -> VTK/XDMF order */
      if (ct == DM_POLYTOPE_TETRAHEDRON) {
        row[0] = g[0], row[1] = g[2], row[2] = g[1], row[3] = g[3];
      } else if (ct == DM_POLYTOPE_HEXAHEDRON) {
        row[0] = g[0], row[1] = g[3], row[2] = g[2], row[3] = g[1];
        for (PetscInt i = 4; i < 8; i++) row[i] = g[i];
      } else
        for (PetscInt i = 0; i < nv; i++) row[i] = g[i];
      cgid_rows[c - out->cStart] = cgid ? cgid[c - out->cStart] : out->cell_offset + c - out->cStart;
    }
  }
  PetscCall(ISRestoreIndices(numbering, &num));

  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/%s-mesh.h5", out->dir, out->name));
  PetscCall(FsiOutputOpen(out, path));
  PetscCall(FsiOutputWriteDataset(out, "coordinates", H5T_NATIVE_DOUBLE, out->nvertices, out->vertex_offset,
                                  out->nowned, 3, xyz));
  PetscCall(
      FsiOutputWriteDataset(out, "connectivity", FsiH5IntType(), out->ncells, out->cell_offset, nc, out->nen, conn));
  PetscCall(FsiOutputWriteDataset(out, "vertex_gid", FsiH5IntType(), out->nvertices, out->vertex_offset, out->nowned, 1,
                                  vgid_rows));
  PetscCall(FsiOutputWriteDataset(out, "cell_gid", FsiH5IntType(), out->ncells, out->cell_offset, nc, 1, cgid_rows));
  PetscCall(FsiOutputClose(out));
  PetscCall(PetscFree4(xyz, conn, cgid_rows, vgid_rows));
  PetscCall(FsiOutputCarry(out));
  *outp = out;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiOutputBeginStep(FsiOutput out, PetscInt step, PetscReal time)
{
  char path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCheck(out->file < 0, out->comm, PETSC_ERR_ORDER, "FsiOutputBeginStep() called twice without FsiOutputEndStep()");
  step += out->step_offset; /* a continued run's steps number on from the history's */
  for (PetscInt i = 0; i < out->nsteps; i++) /* a step written again (a continued run's first): it replaces the old entry */
    if (out->steps[i].step == step) {
      PetscCall(PetscArraymove(&out->steps[i], &out->steps[i + 1], out->nsteps - i - 1));
      out->nsteps--;
      break;
    }
  if (out->nsteps == out->maxsteps) {
    FsiOutputStep *s;
    out->maxsteps = PetscMax(16, 2 * out->maxsteps);
    PetscCall(PetscCalloc1(out->maxsteps, &s));
    if (out->nsteps) PetscCall(PetscArraycpy(s, out->steps, out->nsteps));
    PetscCall(PetscFree(out->steps));
    out->steps = s;
  }
  out->steps[out->nsteps].step    = step;
  out->steps[out->nsteps].time    = time;
  out->steps[out->nsteps].nfields = 0;
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/%s-%06" PetscInt_FMT ".h5", out->dir, out->name, step));
  PetscCall(FsiOutputOpen(out, path));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiOutputAddField(FsiOutput out, const char field[], PetscInt ncomp, PetscBool cell)
{
  FsiOutputStep *s = &out->steps[out->nsteps];

  PetscFunctionBeginUser;
  PetscCheck(out->file >= 0, out->comm, PETSC_ERR_ORDER, "call FsiOutputBeginStep() before adding field %s", field);
  PetscCheck(s->nfields < FSI_OUTPUT_MAX_FIELDS, out->comm, PETSC_ERR_SUP, "at most %d fields per output step",
             FSI_OUTPUT_MAX_FIELDS);
  PetscCheck(ncomp == 1 || ncomp == 3 || ncomp == 6 || ncomp == 9, out->comm, PETSC_ERR_ARG_OUTOFRANGE,
             "field %s: %" PetscInt_FMT " components (1, 3, 6 or 9)", field, ncomp);
  PetscCall(PetscStrncpy(s->fields[s->nfields].name, field, sizeof(s->fields[0].name)));
  s->fields[s->nfields].ncomp = ncomp;
  s->fields[s->nfields].cell  = cell;
  s->nfields++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiOutputAddNodalField(FsiOutput out, const char field[], PetscInt ncomp, const PetscReal values[])
{
  IS numbering;
  const PetscInt *num;
  PetscReal *buf;
  PetscInt k = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiOutputAddField(out, field, ncomp, PETSC_FALSE));
  PetscCall(DMPlexGetVertexNumbering(out->dm, &numbering));
  PetscCall(ISGetIndices(numbering, &num));
  PetscCall(PetscMalloc1(ncomp * out->nowned + 1, &buf));
  for (PetscInt v = 0; v < out->vEnd - out->vStart; v++) {
    if (num[v] < 0) continue;
    for (PetscInt d = 0; d < ncomp; d++) buf[k * ncomp + d] = values[v * ncomp + d];
    k++;
  }
  PetscCall(ISRestoreIndices(numbering, &num));
  PetscCall(FsiOutputWriteDataset(out, field, H5T_NATIVE_DOUBLE, out->nvertices, out->vertex_offset, out->nowned, ncomp,
                                  buf));
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiOutputAddCellField(FsiOutput out, const char field[], PetscInt ncomp, const PetscReal values[])
{
  PetscFunctionBeginUser;
  PetscCall(FsiOutputAddField(out, field, ncomp, PETSC_TRUE));
  PetscCall(FsiOutputWriteDataset(out, field, H5T_NATIVE_DOUBLE, out->ncells, out->cell_offset, out->cEnd - out->cStart,
                                  ncomp, values));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static const char *FsiXdmfAttributeType(PetscInt ncomp)
{
  switch (ncomp) {
  case 1:
    return "Scalar";
  case 3:
    return "Vector";
  case 6:
    return "Tensor6";
  default:
    return "Tensor";
  }
}

static PetscErrorCode FsiOutputWriteXdmf(FsiOutput out)
{
  PetscMPIInt rank;
  char path[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN];
  int ok = 1;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(out->comm, &rank));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/%s.xdmf", out->dir, out->name));
  PetscCall(PetscSNPrintf(tmp, sizeof(tmp), "%s.tmp", path));
  if (rank == 0) {
    FILE *f = fopen(tmp, "w");
    if (!f)
      ok = 0;
    else {
      const int isz = (int)sizeof(PetscInt);
      fprintf(f,
              "<?xml version=\"1.0\" ?>\n<!DOCTYPE Xdmf SYSTEM \"Xdmf.dtd\" []>\n<Xdmf Version=\"3.0\">\n <Domain>\n");
      fprintf(f, "  <Grid Name=\"%s\" GridType=\"Collection\" CollectionType=\"Temporal\">\n", out->name);
      for (PetscInt i = 0; i < out->nsteps; i++) {
        const FsiOutputStep *s = &out->steps[i];
        fprintf(f, "   <Grid Name=\"step %" PetscInt_FMT "\" GridType=\"Uniform\">\n", s->step);
        fprintf(f, "    <Time Value=\"%.12g\"/>\n", (double)s->time);
        fprintf(f, "    <Topology TopologyType=\"%s\" NumberOfElements=\"%" PetscInt_FMT "\">\n", out->topology,
                out->ncells);
        fprintf(f,
                "     <DataItem Dimensions=\"%" PetscInt_FMT " %" PetscInt_FMT
                "\" NumberType=\"Int\" Precision=\"%d\" Format=\"HDF\">%s-mesh.h5:/connectivity</DataItem>\n",
                out->ncells, out->nen, isz, out->name);
        fprintf(f, "    </Topology>\n    <Geometry GeometryType=\"XYZ\">\n");
        fprintf(f,
                "     <DataItem Dimensions=\"%" PetscInt_FMT
                " 3\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s-mesh.h5:/coordinates</DataItem>\n",
                out->nvertices, out->name);
        fprintf(f, "    </Geometry>\n");
        for (PetscInt j = 0; j < s->nfields; j++) {
          const FsiOutputField *fld = &s->fields[j];
          fprintf(f, "    <Attribute Name=\"%s\" AttributeType=\"%s\" Center=\"%s\">\n", fld->name,
                  FsiXdmfAttributeType(fld->ncomp), fld->cell ? "Cell" : "Node");
          fprintf(f,
                  "     <DataItem Dimensions=\"%" PetscInt_FMT " %" PetscInt_FMT
                  "\" NumberType=\"Float\" Precision=\"8\" Format=\"HDF\">%s-%06" PetscInt_FMT ".h5:/%s</DataItem>\n",
                  fld->cell ? out->ncells : out->nvertices, fld->ncomp, out->name, s->step, fld->name);
          fprintf(f, "    </Attribute>\n");
        }
        fprintf(f, "   </Grid>\n");
      }
      fprintf(f, "  </Grid>\n </Domain>\n</Xdmf>\n");
      if (fclose(f)) ok = 0;
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, out->comm));
  PetscCheck(ok, out->comm, PETSC_ERR_FILE_WRITE, "cannot write %s", tmp);
  PetscCall(FsiOutputCommitFile(out->comm, tmp, path));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiOutputEndStep(FsiOutput out)
{
  PetscFunctionBeginUser;
  PetscCheck(out->file >= 0, out->comm, PETSC_ERR_ORDER, "FsiOutputEndStep() without FsiOutputBeginStep()");
  PetscCall(FsiOutputClose(out));
  out->nsteps++;
  PetscCall(FsiOutputWriteXdmf(out));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiOutputDestroy(FsiOutput *outp)
{
  FsiOutput out = *outp;

  PetscFunctionBeginUser;
  if (!out) PetscFunctionReturn(PETSC_SUCCESS);
  if (out->file >= 0) { /* an unfinished step: drop the temporary file */
    H5Fclose(out->file);
    (void)remove(out->current_tmp);
  }
  PetscCall(DMDestroy(&out->dm));
  PetscCall(PetscFree(out->steps));
  PetscCall(PetscFree(out));
  *outp = NULL;
  PetscFunctionReturn(PETSC_SUCCESS);
}

struct _p_FsiCsv {
  MPI_Comm comm;
  FILE *f;
  PetscInt ncols;
  char path[PETSC_MAX_PATH_LEN];
  PetscInt step_col, time_col; /* -1: no such column */
  PetscInt step_offset;        /* a continued run's: the steps of the history before it */
  PetscBool carried;           /* the rows of the run it continues are in the file */
  PetscReal last_time;         /* the last carried row's time */
  PetscInt ncarried;
  PetscReal *carried_max, *carried_sum; /* per column, over the carried rows (every rank) */
  PetscReal *rows;                      /* rank 0: the carried rows' values, ncols each (NAN: empty) */
  PetscInt rows_cap;
  char **names;
};

/* The same file in the run a continued one goes on from: <continue_from>/<path below the output folder> */
PetscErrorCode FsiContinueCounterpart(const char path[], char old[], size_t len, PetscBool *has, PetscReal *time, PetscInt *steps)
{
  char out[PETSC_MAX_PATH_LEN], dir[PETSC_MAX_PATH_LEN];
  size_t n;

  PetscFunctionBeginUser;
  PetscCall(FsiGetContinueHistory(has, dir, sizeof dir, time, steps));
  if (!*has) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FsiGetOutputDir(out, sizeof out));
  {
    char a[PATH_MAX], b[PATH_MAX];
    if (realpath(dir, a) && realpath(out, b) && !strcmp(a, b)) { /* continued in place (fsirun refuses it): nothing to carry, the steps number on */
      *has = PETSC_FALSE;
      PetscFunctionReturn(PETSC_SUCCESS);
    }
  }
  n = strlen(out);
  if (!strncmp(path, out, n) && path[n] == '/') snprintf(old, len, "%s%s", dir, path + n);
  else {
    const char *base = strrchr(path, '/');
    snprintf(old, len, "%s/%s", dir, base ? base + 1 : path);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}


/* The old file's column of each of this run's (by name; -1: none). A column renamed since is found by its
   old name: solid.csv's elapsed_seconds was wall_seconds (a file with a wall_seconds column of its own,
   fluid.csv's, per step, is not given it). *added and *gone count the columns that have no counterpart. */
static void FsiCsvColumnMap(FsiCsv csv, char *oldhead, PetscInt map[], PetscInt *nold, PetscInt *added, PetscInt *gone)
{
  char    *names[256], *save = NULL, *tok;
  PetscInt n = 0, used[256] = {0};
  PetscBool new_has_wall = PETSC_FALSE;

  oldhead[strcspn(oldhead, "\r\n")] = 0;
  for (tok = strtok_r(oldhead, ",", &save); tok && n < 256; tok = strtok_r(NULL, ",", &save)) names[n++] = tok;
  for (PetscInt c = 0; c < csv->ncols; c++)
    if (!strcmp(csv->names[c], "wall_seconds")) new_has_wall = PETSC_TRUE;
  *added = 0;
  for (PetscInt c = 0; c < csv->ncols; c++) {
    map[c] = -1;
    for (PetscInt j = 0; j < n && map[c] < 0; j++)
      if (!strcmp(csv->names[c], names[j]) || (!new_has_wall && !strcmp(csv->names[c], "elapsed_seconds") && !strcmp(names[j], "wall_seconds"))) map[c] = j;
    if (map[c] < 0) (*added)++;
    else used[map[c]] = 1;
  }
  *gone = 0;
  for (PetscInt j = 0; j < n; j++) *gone += !used[j];
  *nold = n;
}

/* rank 0: copies the rows of the run this one continues up to its time into the new file, with their
   column maxima and sums. A file of other columns (one written before a column was added) is carried by
   column name, -1 in a column it does not have (as in any column that does not apply); a line on
   stderr says so, or why nothing could be carried. */
static PetscErrorCode FsiCsvCarry(FsiCsv csv, const char header[], const char old[], PetscReal time)
{
  FILE *g = fopen(old, "r");
  char *line;
  size_t cap = 1 << 16;
  const char *why = NULL;
  PetscBool same = PETSC_TRUE;
  PetscInt map[256], nold = csv->ncols, added = 0, gone = 0;

  PetscFunctionBeginUser;
  if (!g) {
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, stderr, "%s: note: %s is missing, so %s holds this run's steps only\n", FsiGetName(), old, csv->path));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(PetscMalloc1(cap, &line));
  for (PetscInt c = 0; c < csv->ncols; c++) csv->carried_max[c] = NAN; /* no value yet */
  if (!fgets(line, (int)cap, g)) why = "is empty";
  else if (strcmp(line, header)) {
    same = PETSC_FALSE;
    FsiCsvColumnMap(csv, line, map, &nold, &added, &gone);
    if (csv->time_col < 0 || map[csv->time_col] < 0) why = "has no time column";
  } else if (csv->time_col < 0) why = "has no time column";
  while (!why && fgets(line, (int)cap, g)) {
    double v[256], w[256];
    PetscInt k = 0, tcol = same ? csv->time_col : map[csv->time_col];
    char *p = line, *e, *tok[256];
    size_t len = strlen(line), tlen[256];
    if (len == 0 || line[len - 1] != '\n') break; /* a row cut off by a stop: not carried */
    for (; k < nold && k < 256; k++) {
      tok[k] = p; /* the value's text, written again as it was when the columns differ */
      v[k]   = strtod(p, &e);
      if (e == p) v[k] = NAN; /* an empty value */
      p       = strchr(e, ',');
      tlen[k] = p ? (size_t)(p - tok[k]) : strcspn(tok[k], "\r\n");
      if (!p) break;
      p++;
    }
    if (k + 1 < nold) break;
    if (!FsiSameTime(v[tcol], time) && v[tcol] > time) break; /* after the continued step */
    if (same) {
      fputs(line, csv->f);
      for (PetscInt c = 0; c < csv->ncols && c < 256; c++) w[c] = v[c];
    } else { /* this run's columns, by name */
      for (PetscInt c = 0; c < csv->ncols && c < 256; c++) {
        w[c] = map[c] >= 0 ? v[map[c]] : NAN;
        if (map[c] >= 0) fprintf(csv->f, "%s%.*s", c ? "," : "", (int)tlen[map[c]], tok[map[c]]);
        else fprintf(csv->f, "%s-1", c ? "," : "");
      }
      fputc('\n', csv->f);
    }
    csv->last_time = w[csv->time_col];
    if (csv->ncarried == csv->rows_cap) {
      PetscReal *r;
      csv->rows_cap = PetscMax(64, 2 * csv->rows_cap);
      PetscCall(PetscMalloc1(csv->rows_cap * csv->ncols, &r));
      if (csv->ncarried) PetscCall(PetscArraycpy(r, csv->rows, csv->ncarried * csv->ncols));
      PetscCall(PetscFree(csv->rows));
      csv->rows = r;
    }
    for (PetscInt c = 0; c < csv->ncols; c++) csv->rows[csv->ncarried * csv->ncols + c] = c < 256 ? (PetscReal)w[c] : NAN;
    for (PetscInt c = 0; c < csv->ncols && c < 256; c++) {
      if (isnan(w[c])) continue;
      csv->carried_max[c] = isnan(csv->carried_max[c]) ? w[c] : PetscMax(csv->carried_max[c], w[c]);
      csv->carried_sum[c] += w[c];
    }
    csv->ncarried++;
  }
  fclose(g);
  PetscCall(PetscFree(line));
  for (PetscInt c = 0; c < csv->ncols; c++)
    if (isnan(csv->carried_max[c])) csv->carried_max[c] = 0; /* an empty column */
  if (why) PetscCall(PetscFPrintf(PETSC_COMM_SELF, stderr, "%s: note: %s %s, so %s holds this run's steps only\n", FsiGetName(), old, why, csv->path));
  else {
    csv->carried = PETSC_TRUE;
    if (!same)
      PetscCall(PetscFPrintf(PETSC_COMM_SELF, stderr,
                             "%s: note: %s has other columns than this run's (%" PetscInt_FMT " new, %" PetscInt_FMT " no longer written): its rows are carried by column name, -1 in the new ones\n",
                             FsiGetName(), old, added, gone));
  }
  fflush(csv->f);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiCsvCreate(MPI_Comm comm, const char path[], PetscInt ncols, const char *const columns[], FsiCsv *csvp)
{
  FsiCsv csv;
  PetscMPIInt rank;
  int ok = 1;
  char old[PETSC_MAX_PATH_LEN + 8];
  PetscBool cont;
  PetscReal time;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&csv));
  csv->comm     = comm;
  csv->ncols    = ncols;
  csv->step_col = csv->time_col = -1;
  for (PetscInt i = 0; i < ncols; i++) {
    if (!strcmp(columns[i], "step") && csv->step_col < 0) csv->step_col = i;
    if (!strcmp(columns[i], "time") && csv->time_col < 0) csv->time_col = i;
  }
  PetscCall(PetscStrncpy(csv->path, path, sizeof(csv->path)));
  PetscCall(PetscCalloc2(ncols + 1, &csv->carried_max, ncols + 1, &csv->carried_sum));
  PetscCall(PetscCalloc1(ncols + 1, &csv->names));
  for (PetscInt i = 0; i < ncols; i++) PetscCall(PetscStrallocpy(columns[i], &csv->names[i]));
  PetscCall(FsiContinueCounterpart(path, old, sizeof old, &cont, &time, &csv->step_offset));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    csv->f = fopen(path, "w");
    if (!csv->f)
      ok = 0;
    else {
      char header[4096];
      size_t len = 0;
      for (PetscInt i = 0; i < ncols && len < sizeof(header) - 2; i++) {
        len += (size_t)snprintf(header + len, sizeof(header) - 1 - len, "%s%s", i ? "," : "", columns[i]);
        len = PetscMin(len, sizeof(header) - 2);
      }
      snprintf(header + len, sizeof(header) - len, "\n");
      fputs(header, csv->f);
      if (cont) PetscCall(FsiCsvCarry(csv, header, old, time));
      fflush(csv->f);
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "cannot create %s", path);
  if (cont) { /* the carried rows' figures on every rank */
    PetscInt n[2] = {csv->carried ? 1 : 0, csv->ncarried};
    PetscCallMPI(MPI_Bcast(n, 2, MPIU_INT, 0, comm));
    csv->carried  = n[0] ? PETSC_TRUE : PETSC_FALSE;
    csv->ncarried = n[1];
    PetscCallMPI(MPI_Bcast(csv->carried_max, (PetscMPIInt)ncols, MPIU_REAL, 0, comm));
    PetscCallMPI(MPI_Bcast(csv->carried_sum, (PetscMPIInt)ncols, MPIU_REAL, 0, comm));
    PetscCallMPI(MPI_Bcast(&csv->last_time, 1, MPIU_REAL, 0, comm));
  }
  *csvp = csv;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiCsvGetCarried(FsiCsv csv, const char column[], PetscInt *n, PetscReal *max, PetscReal *sum)
{
  PetscInt c = -1;

  PetscFunctionBeginUser;
  *n = 0;
  if (max) *max = 0;
  if (sum) *sum = 0;
  for (PetscInt i = 0; i < csv->ncols; i++)
    if (!strcmp(csv->names[i], column)) c = i;
  PetscCheck(c >= 0, csv->comm, PETSC_ERR_ARG_WRONG, "%s has no column %s", csv->path, column);
  if (!csv->carried || !csv->ncarried) PetscFunctionReturn(PETSC_SUCCESS);
  *n = csv->ncarried;
  if (max) *max = csv->carried_max[c];
  if (sum) *sum = csv->carried_sum[c];
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiCsvGetCarriedRows(FsiCsv csv, PetscInt k, const char *const columns[], PetscInt *n, PetscReal **values)
{
  PetscInt col[64];
  PetscMPIInt rank;

  PetscFunctionBeginUser;
  PetscCheck(k > 0 && k <= 64, csv->comm, PETSC_ERR_ARG_OUTOFRANGE, "FsiCsvGetCarriedRows: 1 to 64 columns, not %" PetscInt_FMT, k);
  for (PetscInt j = 0; j < k; j++) {
    col[j] = -1;
    for (PetscInt i = 0; i < csv->ncols; i++)
      if (!strcmp(csv->names[i], columns[j])) col[j] = i;
    PetscCheck(col[j] >= 0, csv->comm, PETSC_ERR_ARG_WRONG, "%s has no column %s", csv->path, columns[j]);
  }
  *n = csv->carried ? csv->ncarried : 0;
  PetscCall(PetscMalloc1(*n * k + 1, values));
  PetscCallMPI(MPI_Comm_rank(csv->comm, &rank));
  if (rank == 0)
    for (PetscInt r = 0; r < *n; r++)
      for (PetscInt j = 0; j < k; j++) (*values)[r * k + j] = csv->rows[r * csv->ncols + col[j]];
  PetscCallMPI(MPI_Bcast(*values, (PetscMPIInt)(*n * k), MPIU_REAL, 0, csv->comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiCsvWriteRow(FsiCsv csv, const PetscReal values[])
{
  PetscFunctionBeginUser;
  /* a continued run: a row of the step it continues from is there already; its steps number on */
  if (csv->carried && csv->ncarried && csv->time_col >= 0 &&
      (values[csv->time_col] < csv->last_time || FsiSameTime(values[csv->time_col], csv->last_time)))
    PetscFunctionReturn(PETSC_SUCCESS);
  if (csv->f) {
    char line[4096];
    size_t len = 0;
    for (PetscInt i = 0; i < csv->ncols && len < sizeof(line) - 32; i++)
      len += (size_t)snprintf(line + len, sizeof(line) - len, "%s%.10g", i ? "," : "", (double)(i == csv->step_col ? values[i] + csv->step_offset : values[i]));
    fprintf(csv->f, "%s\n", line);
    fflush(csv->f);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiCsvDestroy(FsiCsv *csvp)
{
  PetscFunctionBeginUser;
  if (!*csvp) PetscFunctionReturn(PETSC_SUCCESS);
  if ((*csvp)->f) fclose((*csvp)->f);
  for (PetscInt i = 0; i < (*csvp)->ncols; i++) PetscCall(PetscFree((*csvp)->names[i]));
  PetscCall(PetscFree((*csvp)->names));
  PetscCall(PetscFree2((*csvp)->carried_max, (*csvp)->carried_sum));
  PetscCall(PetscFree((*csvp)->rows));
  PetscCall(PetscFree(*csvp));
  PetscFunctionReturn(PETSC_SUCCESS);
}
