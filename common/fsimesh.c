/* Gmsh -> distributed DMPlex with rank-independent vertex and cell ids. See fsimesh.h. */
#include "fsimesh.h"
#include "fsiparticipant.h"
#include <petscsf.h>
#include <metis.h>

typedef struct {
  char file[PETSC_MAX_PATH_LEN];
  PetscInt nvertices_global, ncells_global;
  PetscInt vStart, vEnd, cStart, cEnd;
  PetscInt *vertex_gid, *cell_gid;
  PetscBool *vertex_owned;
} FsiMeshInfo;

static const char FSI_MESH_INFO_KEY[] = "FsiMeshInfo";

/* Reference corners of DMPlex's hexahedron, in closure order. */
static const PetscReal hex_corner[8][3] = {{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1},
                                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

static PetscErrorCode FsiMeshInfoDestroy(void *ctx)
{
  FsiMeshInfo *info = (FsiMeshInfo *)ctx;

  PetscFunctionBeginUser;
  PetscCall(PetscFree(info->vertex_gid));
  PetscCall(PetscFree(info->cell_gid));
  PetscCall(PetscFree(info->vertex_owned));
  PetscCall(PetscFree(info));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiMeshGetInfo(DM dm, FsiMeshInfo **info)
{
  PetscContainer c;

  PetscFunctionBeginUser;
  PetscCall(PetscObjectQuery((PetscObject)dm, FSI_MESH_INFO_KEY, (PetscObject *)&c));
  PetscCheck(c, PetscObjectComm((PetscObject)dm), PETSC_ERR_ARG_WRONG, "DM was not created by FsiMeshLoad()");
  PetscCall(PetscContainerGetPointer(c, (void **)info));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscReal Det3(const PetscReal J[9])
{
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
}

PetscReal FsiMeshCellMinJacobian(DMPolytopeType ct, const PetscReal x[])
{
  PetscReal J[9], detmin = PETSC_MAX_REAL;

  if (ct == DM_POLYTOPE_TETRAHEDRON) {
    for (PetscInt d = 0; d < 3; d++)
      for (PetscInt e = 0; e < 3; e++) J[d * 3 + e] = x[(e + 1) * 3 + d] - x[d];
    return -Det3(J); /* DMPlex's first face points inwards */
  }
  if (ct == DM_POLYTOPE_HEXAHEDRON) {
    for (PetscInt i = 0; i < 8; i++) {
      for (PetscInt k = 0; k < 9; k++) J[k] = 0;
      for (PetscInt a = 0; a < 8; a++) {
        PetscReal dN[3];
        for (PetscInt d = 0; d < 3; d++) {
          dN[d] = 0.125 * hex_corner[a][d];
          for (PetscInt e = 0; e < 3; e++)
            if (e != d) dN[d] *= 1 + hex_corner[a][e] * hex_corner[i][e];
        }
        for (PetscInt d = 0; d < 3; d++)
          for (PetscInt e = 0; e < 3; e++) J[d * 3 + e] += x[a * 3 + d] * dN[e];
      }
      detmin = PetscMin(detmin, Det3(J));
    }
    return detmin;
  }
  return 0;
}

PetscErrorCode FsiMeshGetPointVertices(DM dm, PetscInt p, PetscInt *nv, PetscInt verts[], PetscReal coords[])
{
  PetscInt vStart, vEnd, nclosure, *closure = NULL;
  Vec X;
  PetscSection cs;
  const PetscScalar *x;

  PetscFunctionBeginUser;
  PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
  PetscCall(DMGetCoordinatesLocal(dm, &X));
  PetscCall(DMGetCoordinateSection(dm, &cs));
  PetscCall(VecGetArrayRead(X, &x));
  PetscCall(DMPlexGetTransitiveClosure(dm, p, PETSC_TRUE, &nclosure, &closure));
  *nv = 0;
  for (PetscInt i = 0; i < nclosure; i++) {
    PetscInt q = closure[2 * i], off;
    if (q < vStart || q >= vEnd) continue;
    PetscCheck(*nv < FSI_MESH_MAX_CELL_VERTICES, PETSC_COMM_SELF, PETSC_ERR_SUP,
               "point %" PetscInt_FMT " has more than %d vertices", p, FSI_MESH_MAX_CELL_VERTICES);
    if (verts) verts[*nv] = q;
    if (coords) {
      PetscCall(PetscSectionGetOffset(cs, q, &off));
      for (PetscInt d = 0; d < 3; d++) coords[*nv * 3 + d] = PetscRealPart(x[off + d]);
    }
    (*nv)++;
  }
  PetscCall(DMPlexRestoreTransitiveClosure(dm, p, PETSC_TRUE, &nclosure, &closure));
  PetscCall(VecRestoreArrayRead(X, &x));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* On rank 0 (which holds the whole serial mesh): the first cell that is not a tetrahedron or a
   hexahedron, and the first inverted one. Broadcast so that every rank raises the same error. */
static PetscErrorCode FsiMeshCheckSerialCells(DM dm, const char file[])
{
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt rank;
  PetscInt bad[3]  = {-1, -1, 0}; /* wrong type cell, its type, inverted cell */
  PetscReal badjac = 0;
  PetscInt dim;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCall(DMGetDimension(dm, &dim));
  PetscCheck(dim == 3, comm, PETSC_ERR_USER_INPUT, "mesh %s: dimension %" PetscInt_FMT ", expected a 3D volume mesh",
             file, dim);
  bad[2] = -1;
  if (rank == 0) {
    PetscInt cStart, cEnd;
    PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
    for (PetscInt c = cStart; c < cEnd; c++) {
      DMPolytopeType ct;
      PetscInt nv;
      PetscReal x[3 * FSI_MESH_MAX_CELL_VERTICES], jac;
      PetscCall(DMPlexGetCellType(dm, c, &ct));
      if (ct != DM_POLYTOPE_TETRAHEDRON && ct != DM_POLYTOPE_HEXAHEDRON) {
        bad[0] = c - cStart;
        bad[1] = (PetscInt)ct;
        break;
      }
      PetscCall(FsiMeshGetPointVertices(dm, c, &nv, NULL, x));
      jac = FsiMeshCellMinJacobian(ct, x);
      if (!(jac > 0)) {
        bad[2] = c - cStart;
        badjac = jac;
        break;
      }
    }
  }
  PetscCallMPI(MPI_Bcast(bad, 3, MPIU_INT, 0, comm));
  PetscCallMPI(MPI_Bcast(&badjac, 1, MPIU_REAL, 0, comm));
  PetscCheck(bad[0] < 0, comm, PETSC_ERR_USER_INPUT,
             "mesh %s: volume element %" PetscInt_FMT " is a %s; only tetrahedra and hexahedra are supported", file,
             bad[0], DMPolytopeTypes[bad[1]]);
  PetscCheck(bad[2] < 0, comm, PETSC_ERR_USER_INPUT,
             "mesh %s: volume element %" PetscInt_FMT
             " (counted from 0 in file order) is inverted or degenerate (smallest Jacobian determinant %g)",
             file, bad[2], (double)badjac);
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiMeshGroupSize(DM dm, const char group[], PetscInt *n)
{
  PetscBool has;
  PetscInt local = 0;
  DMLabel label;

  PetscFunctionBeginUser;
  PetscCall(DMHasLabel(dm, group, &has));
  if (has) {
    IS values;
    PetscInt nvalues;
    const PetscInt *v;
    PetscCall(DMGetLabel(dm, group, &label));
    PetscCall(DMLabelGetValueIS(label, &values));
    PetscCall(ISGetLocalSize(values, &nvalues));
    PetscCall(ISGetIndices(values, &v));
    for (PetscInt i = 0; i < nvalues; i++) {
      PetscInt s;
      PetscCall(DMLabelGetStratumSize(label, v[i], &s));
      local += s;
    }
    PetscCall(ISRestoreIndices(values, &v));
    PetscCall(ISDestroy(&values));
  }
  PetscCall(MPIU_Allreduce(&local, n, 1, MPIU_INT, MPI_SUM, PetscObjectComm((PetscObject)dm)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshHasGroup(DM dm, const char group[], PetscBool *has)
{
  PetscInt n;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGroupSize(dm, group, &n));
  *has = n > 0 ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiMeshCheckGroupFile(DM dm, const char file[], const char group[])
{
  PetscBool has = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshHasGroup(dm, group, &has));
  if (!has) { /* the groups the mesh has: a user's own mesh names them its own way */
    static const char *const plex[] = {"depth", "celltype", "Cell Sets", "Face Sets", "Edge Sets", "Vertex Sets", NULL};
    char list[1024] = "";
    PetscInt nl;
    PetscCall(DMGetNumLabels(dm, &nl));
    for (PetscInt i = 0; i < nl; i++) {
      const char *name;
      PetscBool skip = PETSC_FALSE;
      size_t l = strlen(list);
      PetscCall(DMGetLabelName(dm, i, &name));
      for (int k = 0; plex[k]; k++)
        if (!strcmp(name, plex[k])) skip = PETSC_TRUE;
      if (!skip && l + strlen(name) + 3 < sizeof list) snprintf(list + l, sizeof list - l, "%s%s", l ? ", " : "", name);
    }
    SETERRQ(PetscObjectComm((PetscObject)dm), PETSC_ERR_USER_INPUT, "mesh %s has no physical group \"%s\" (its groups: %s)", file,
            group, list[0] ? list : "none");
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshCheckGroup(DM dm, const char group[])
{
  const char *file = NULL;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetFileName(dm, &file));
  PetscCall(FsiMeshCheckGroupFile(dm, file, group));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* METIS k-way on the cell dual graph of the serial mesh (all on rank 0), handed to DMPlex. */
static PetscErrorCode FsiMeshPartition(DM dm, const char file[])
{
  MPI_Comm comm = PetscObjectComm((PetscObject)dm);
  PetscMPIInt size;
  PetscPartitioner part;
  PetscInt ncells = 0, *offsets = NULL, *adjacency = NULL, *sizes, *points = NULL;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCall(PetscCalloc1(size, &sizes));
  PetscCall(DMPlexCreateNeighborCSR(dm, 0, &ncells, &offsets, &adjacency));
  if (ncells > 0) {
    idx_t nvtxs = (idx_t)ncells, ncon = 1, nparts = (idx_t)size, objval, options[METIS_NOPTIONS];
    idx_t *xadj, *adjncy, *owner;
    int status;
    PetscCheck(ncells >= size, comm, PETSC_ERR_USER_INPUT,
               "mesh %s: %" PetscInt_FMT " elements cannot be split over %d ranks", file, ncells, size);
    PetscCall(PetscMalloc3(ncells + 1, &xadj, offsets[ncells] > 0 ? offsets[ncells] : 1, &adjncy, ncells, &owner));
    for (PetscInt i = 0; i <= ncells; i++) xadj[i] = (idx_t)offsets[i];
    for (PetscInt i = 0; i < offsets[ncells]; i++) adjncy[i] = (idx_t)adjacency[i];
    METIS_SetDefaultOptions(options);
    options[METIS_OPTION_SEED]      = 1; /* reproducible partitions */
    options[METIS_OPTION_NUMBERING] = 0;
    status = METIS_PartGraphKway(&nvtxs, &ncon, xadj, adjncy, NULL, NULL, NULL, &nparts, NULL, NULL, options, &objval,
                                 owner);
    PetscCheck(status == METIS_OK, PETSC_COMM_SELF, PETSC_ERR_LIB,
               "METIS_PartGraphKway failed with code %d on mesh %s (%s)", status, file,
               status == METIS_ERROR_INPUT ? "input error"
                                           : (status == METIS_ERROR_MEMORY ? "out of memory" : "error"));
    PetscCall(PetscMalloc1(ncells, &points));
    for (PetscInt c = 0; c < ncells; c++) sizes[owner[c]]++;
    {
      PetscInt *start;
      PetscCall(PetscCalloc1(size, &start));
      for (PetscMPIInt r = 1; r < size; r++) start[r] = start[r - 1] + sizes[r - 1];
      for (PetscInt c = 0; c < ncells; c++) points[start[owner[c]]++] = c;
      PetscCall(PetscFree(start));
    }
    for (PetscMPIInt r = 0; r < size; r++)
      PetscCheck(sizes[r] > 0, PETSC_COMM_SELF, PETSC_ERR_LIB, "METIS left rank %d without elements of mesh %s", r,
                 file);
    PetscCall(PetscFree3(xadj, adjncy, owner));
  }
  PetscCall(PetscFree(offsets));
  PetscCall(PetscFree(adjacency));
  PetscCall(DMPlexGetPartitioner(dm, &part));
  PetscCall(PetscPartitionerSetType(part, PETSCPARTITIONERSHELL));
  PetscCall(PetscPartitionerShellSetPartition(part, size, sizes, points));
  PetscCall(PetscFree(sizes));
  PetscCall(PetscFree(points));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshLoad(MPI_Comm comm, const char file[], PetscInt ngroups, const char *const groups[], DM *dm)
{
  PetscMPIInt size, rank;
  PetscBool exists = PETSC_FALSE, set;
  DM serial, dist = NULL;
  PetscSF migration        = NULL;
  PetscInt serial_range[4] = {0, 0, 0, 0}; /* vStart, vEnd, cStart, cEnd of the serial mesh */
  FsiMeshInfo *info;
  PetscContainer container;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(comm, &size));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  PetscCheck(file && file[0], comm, PETSC_ERR_USER_INPUT, "no mesh file given");
  if (rank == 0) PetscCall(PetscTestFile(file, 'r', &exists));
  PetscCallMPI(MPI_Bcast(&exists, 1, MPIU_BOOL, 0, comm));
  PetscCheck(exists, comm, PETSC_ERR_FILE_OPEN, "mesh file %s cannot be read", file);

  PetscCall(PetscOptionsHasName(NULL, NULL, "-dm_plex_gmsh_use_regions", &set));
  if (!set) PetscCall(PetscOptionsSetValue(NULL, "-dm_plex_gmsh_use_regions", "true"));
  {
    char what[PETSC_MAX_PATH_LEN + 64];
    snprintf(what, sizeof what, "reading the mesh file %s (gmsh MSH 2.2 or 4.1)", file);
    FsiSetErrorContext(what); /* PETSc's reader names no file */
    PetscCall(DMPlexCreateGmshFromFile(comm, file, PETSC_TRUE, &serial));
    FsiSetErrorContext(NULL);
  }
  if (!set) PetscCall(PetscOptionsClearValue(NULL, "-dm_plex_gmsh_use_regions"));
  PetscCall(FsiMeshCheckSerialCells(serial, file));
  for (PetscInt g = 0; g < ngroups; g++) PetscCall(FsiMeshCheckGroupFile(serial, file, groups[g]));

  if (rank == 0) {
    PetscCall(DMPlexGetDepthStratum(serial, 0, &serial_range[0], &serial_range[1]));
    PetscCall(DMPlexGetHeightStratum(serial, 0, &serial_range[2], &serial_range[3]));
  }
  PetscCallMPI(MPI_Bcast(serial_range, 4, MPIU_INT, 0, comm));

  if (size > 1) {
    PetscCall(FsiMeshPartition(serial, file));
    PetscCall(DMPlexDistribute(serial, 0, &migration, &dist));
  }
  if (dist) {
    PetscCall(DMDestroy(&serial));
    *dm = dist;
  } else
    *dm = serial;
  PetscCall(PetscObjectSetName((PetscObject)*dm, "mesh"));

  PetscCall(PetscNew(&info));
  PetscCall(PetscStrncpy(info->file, file, sizeof(info->file)));
  info->nvertices_global = serial_range[1] - serial_range[0];
  info->ncells_global    = serial_range[3] - serial_range[2];
  PetscCall(DMPlexGetDepthStratum(*dm, 0, &info->vStart, &info->vEnd));
  PetscCall(DMPlexGetHeightStratum(*dm, 0, &info->cStart, &info->cEnd));
  PetscCall(PetscMalloc1(info->vEnd - info->vStart, &info->vertex_gid));
  PetscCall(PetscMalloc1(info->cEnd - info->cStart, &info->cell_gid));
  PetscCall(PetscMalloc1(info->vEnd - info->vStart, &info->vertex_owned));
  for (PetscInt v = 0; v < info->vEnd - info->vStart; v++) info->vertex_gid[v] = v;
  for (PetscInt c = 0; c < info->cEnd - info->cStart; c++) info->cell_gid[c] = c;
  if (migration) {
    PetscInt nleaves;
    const PetscInt *ilocal;
    const PetscSFNode *iremote;
    PetscCall(PetscSFGetGraph(migration, NULL, &nleaves, &ilocal, &iremote));
    for (PetscInt i = 0; i < nleaves; i++) {
      PetscInt p = ilocal ? ilocal[i] : i, q = iremote[i].index;
      if (p >= info->vStart && p < info->vEnd) info->vertex_gid[p - info->vStart] = q - serial_range[0];
      if (p >= info->cStart && p < info->cEnd) info->cell_gid[p - info->cStart] = q - serial_range[2];
    }
    PetscCall(PetscSFDestroy(&migration));
  }
  for (PetscInt v = 0; v < info->vEnd - info->vStart; v++) info->vertex_owned[v] = PETSC_TRUE;
  {
    PetscSF sf;
    PetscInt nleaves;
    const PetscInt *ilocal;
    PetscCall(DMGetPointSF(*dm, &sf));
    PetscCall(PetscSFGetGraph(sf, NULL, &nleaves, &ilocal, NULL));
    for (PetscInt i = 0; i < nleaves; i++) {
      PetscInt p = ilocal ? ilocal[i] : i;
      if (p >= info->vStart && p < info->vEnd) info->vertex_owned[p - info->vStart] = PETSC_FALSE;
    }
  }
  PetscCall(PetscContainerCreate(comm, &container));
  PetscCall(PetscContainerSetPointer(container, info));
  PetscCall(PetscContainerSetUserDestroy(container, FsiMeshInfoDestroy));
  PetscCall(PetscObjectCompose((PetscObject)*dm, FSI_MESH_INFO_KEY, (PetscObject)container));
  PetscCall(PetscContainerDestroy(&container));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshCheckOrientation(DM dm)
{
  FsiMeshInfo *info;
  PetscInt bad     = PETSC_MAX_INT, gbad;
  PetscReal badjac = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  for (PetscInt c = info->cStart; c < info->cEnd; c++) {
    DMPolytopeType ct;
    PetscInt nv;
    PetscReal x[3 * FSI_MESH_MAX_CELL_VERTICES], jac;
    PetscCall(DMPlexGetCellType(dm, c, &ct));
    PetscCall(FsiMeshGetPointVertices(dm, c, &nv, NULL, x));
    jac = FsiMeshCellMinJacobian(ct, x);
    if (!(jac > 0) && info->cell_gid[c - info->cStart] < bad) {
      bad    = info->cell_gid[c - info->cStart];
      badjac = jac;
    }
  }
  PetscCall(MPIU_Allreduce(&bad, &gbad, 1, MPIU_INT, MPI_MIN, PetscObjectComm((PetscObject)dm)));
  PetscCheck(gbad == PETSC_MAX_INT, PetscObjectComm((PetscObject)dm), PETSC_ERR_USER_INPUT,
             "mesh %s: volume element %" PetscInt_FMT " (counted from 0 in file order) is inverted or degenerate "
                                                      "(smallest Jacobian determinant %g on the rank holding it)",
             info->file, gbad, (double)(bad == gbad ? badjac : 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshGetVertexGlobalIds(DM dm, const PetscInt **gids)
{
  FsiMeshInfo *info;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  *gids = info->vertex_gid;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshGetCellGlobalIds(DM dm, const PetscInt **gids)
{
  FsiMeshInfo *info;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  *gids = info->cell_gid;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshGetGlobalVertexCount(DM dm, PetscInt *n)
{
  FsiMeshInfo *info;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  *n = info->nvertices_global;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshGetFileName(DM dm, const char **file)
{
  FsiMeshInfo *info;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  *file = info->file;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshIsVertexOwned(DM dm, PetscInt v, PetscBool *owned)
{
  FsiMeshInfo *info;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  PetscCheck(v >= info->vStart && v < info->vEnd, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "point %" PetscInt_FMT " is not a vertex", v);
  *owned = info->vertex_owned[v - info->vStart];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* All points of a label, any value. */
static PetscErrorCode FsiMeshGroupPoints(DM dm, const char group[], PetscInt *n, PetscInt **points)
{
  DMLabel label;
  IS values;
  PetscInt nvalues, total = 0;
  const PetscInt *v;

  PetscFunctionBeginUser;
  *n      = 0;
  *points = NULL;
  PetscCall(DMGetLabel(dm, group, &label));
  if (!label) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(DMLabelGetValueIS(label, &values));
  PetscCall(ISGetLocalSize(values, &nvalues));
  PetscCall(ISGetIndices(values, &v));
  for (PetscInt i = 0; i < nvalues; i++) {
    PetscInt s;
    PetscCall(DMLabelGetStratumSize(label, v[i], &s));
    total += s;
  }
  PetscCall(PetscMalloc1(total, points));
  for (PetscInt i = 0; i < nvalues; i++) {
    IS stratum;
    PetscInt s;
    const PetscInt *p;
    PetscCall(DMLabelGetStratumIS(label, v[i], &stratum));
    if (!stratum) continue;
    PetscCall(ISGetLocalSize(stratum, &s));
    PetscCall(ISGetIndices(stratum, &p));
    for (PetscInt j = 0; j < s; j++) (*points)[(*n)++] = p[j];
    PetscCall(ISRestoreIndices(stratum, &p));
    PetscCall(ISDestroy(&stratum));
  }
  PetscCall(ISRestoreIndices(values, &v));
  PetscCall(ISDestroy(&values));
  PetscCall(PetscSortRemoveDupsInt(n, *points));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshGetGroupNodes(DM dm, const char group[], PetscInt *n, PetscInt **vertices, PetscInt **gids,
                                    PetscReal **coords)
{
  FsiMeshInfo *info;
  PetscInt npoints, *points, nv = 0, *verts, *key;
  PetscBool *mark;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  PetscCall(FsiMeshCheckGroupFile(dm, info->file, group));
  PetscCall(FsiMeshGroupPoints(dm, group, &npoints, &points));
  PetscCall(PetscCalloc1(info->vEnd - info->vStart, &mark));
  {
    /* a vertex of the group may be owned by a rank that holds none of the group's faces around it:
       mark on every rank that sees a face, then hand the marks to the owners over the point SF */
    PetscSF  sf;
    PetscInt pStart, pEnd, nroots;
    int     *leaf, *root;
    PetscCall(DMPlexGetChart(dm, &pStart, &pEnd));
    PetscCall(PetscCalloc2(pEnd - pStart, &leaf, pEnd - pStart, &root));
    for (PetscInt i = 0; i < npoints; i++) {
      PetscInt *closure = NULL, nclosure;
      PetscCall(DMPlexGetTransitiveClosure(dm, points[i], PETSC_TRUE, &nclosure, &closure));
      for (PetscInt j = 0; j < nclosure; j++) {
        PetscInt q = closure[2 * j];
        if (q >= info->vStart && q < info->vEnd) leaf[q - pStart] = root[q - pStart] = 1;
      }
      PetscCall(DMPlexRestoreTransitiveClosure(dm, points[i], PETSC_TRUE, &nclosure, &closure));
    }
    PetscCall(DMGetPointSF(dm, &sf));
    PetscCall(PetscSFGetGraph(sf, &nroots, NULL, NULL, NULL));
    if (nroots >= 0) {
      PetscCall(PetscSFReduceBegin(sf, MPI_INT, leaf, root, MPI_MAX));
      PetscCall(PetscSFReduceEnd(sf, MPI_INT, leaf, root, MPI_MAX));
    }
    for (PetscInt v = info->vStart; v < info->vEnd; v++)
      if (root[v - pStart] && info->vertex_owned[v - info->vStart]) mark[v - info->vStart] = PETSC_TRUE;
    PetscCall(PetscFree2(leaf, root));
  }
  for (PetscInt v = 0; v < info->vEnd - info->vStart; v++) nv += mark[v] ? 1 : 0;
  PetscCall(PetscMalloc2(nv, &verts, nv, &key));
  nv = 0;
  for (PetscInt v = 0; v < info->vEnd - info->vStart; v++)
    if (mark[v]) {
      key[nv]     = info->vertex_gid[v];
      verts[nv++] = v + info->vStart;
    }
  PetscCall(PetscSortIntWithArray(nv, key, verts));
  *n = nv;
  if (vertices) {
    PetscCall(PetscMalloc1(nv, vertices));
    PetscCall(PetscArraycpy(*vertices, verts, nv));
  }
  if (gids) {
    PetscCall(PetscMalloc1(nv, gids));
    PetscCall(PetscArraycpy(*gids, key, nv));
  }
  if (coords) {
    Vec X;
    PetscSection cs;
    const PetscScalar *x;
    PetscCall(DMGetCoordinatesLocal(dm, &X));
    PetscCall(DMGetCoordinateSection(dm, &cs));
    PetscCall(VecGetArrayRead(X, &x));
    PetscCall(PetscMalloc1(3 * nv, coords));
    for (PetscInt i = 0; i < nv; i++) {
      PetscInt off;
      PetscCall(PetscSectionGetOffset(cs, verts[i], &off));
      for (PetscInt d = 0; d < 3; d++) (*coords)[3 * i + d] = PetscRealPart(x[off + d]);
    }
    PetscCall(VecRestoreArrayRead(X, &x));
  }
  PetscCall(PetscFree2(verts, key));
  PetscCall(PetscFree(mark));
  PetscCall(PetscFree(points));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiMeshGetGroupFaces(DM dm, const char group[], PetscInt *n, PetscInt **faces)
{
  FsiMeshInfo *info;
  PetscInt npoints, *points, fStart, fEnd;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetInfo(dm, &info));
  PetscCall(FsiMeshCheckGroupFile(dm, info->file, group));
  PetscCall(FsiMeshGroupPoints(dm, group, &npoints, &points));
  PetscCall(DMPlexGetHeightStratum(dm, 1, &fStart, &fEnd));
  *n = 0;
  for (PetscInt i = 0; i < npoints; i++)
    if (points[i] >= fStart && points[i] < fEnd) points[(*n)++] = points[i];
  *faces = points;
  PetscFunctionReturn(PETSC_SUCCESS);
}
