/* HDF5 + XDMF field output and CSV time series. See fsioutput.h. */
#include "fsioutput.h"
#include "fsimesh.h"
#include <hdf5.h>
#include <stdio.h>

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
  *outp = out;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiOutputBeginStep(FsiOutput out, PetscInt step, PetscReal time)
{
  char path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCheck(out->file < 0, out->comm, PETSC_ERR_ORDER, "FsiOutputBeginStep() called twice without FsiOutputEndStep()");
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
};

PetscErrorCode FsiCsvCreate(MPI_Comm comm, const char path[], PetscInt ncols, const char *const columns[], FsiCsv *csvp)
{
  FsiCsv csv;
  PetscMPIInt rank;
  int ok = 1;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&csv));
  csv->comm  = comm;
  csv->ncols = ncols;
  PetscCall(PetscStrncpy(csv->path, path, sizeof(csv->path)));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) {
    csv->f = fopen(path, "w");
    if (!csv->f)
      ok = 0;
    else {
      for (PetscInt i = 0; i < ncols; i++) fprintf(csv->f, "%s%s", i ? "," : "", columns[i]);
      fprintf(csv->f, "\n");
      fflush(csv->f);
    }
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, comm));
  PetscCheck(ok, comm, PETSC_ERR_FILE_OPEN, "cannot create %s", path);
  *csvp = csv;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiCsvWriteRow(FsiCsv csv, const PetscReal values[])
{
  PetscFunctionBeginUser;
  if (csv->f) {
    char line[4096];
    size_t len = 0;
    for (PetscInt i = 0; i < csv->ncols && len < sizeof(line) - 32; i++)
      len += (size_t)snprintf(line + len, sizeof(line) - len, "%s%.10g", i ? "," : "", (double)values[i]);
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
  PetscCall(PetscFree(*csvp));
  PetscFunctionReturn(PETSC_SUCCESS);
}
