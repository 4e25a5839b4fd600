/* The MeshMotion object: set-up, assembly, solve and evaluation; see meshmotion.h. */
#include "mmimpl.h"
#include <fsiparticipant.h>
#include <fsistate.h>
#include <petscblaslapack.h>
#include <petscsf.h>
#include <limits.h>
#include <string.h>

static PetscClassId mm_classid;

static const char *CaseName(void)
{
  return FsiCaseFile() ? FsiCaseFile() : "the command line";
}

PetscErrorCode MeshMotionCreate(MPI_Comm comm, MeshMotion *mm)
{
  MeshMotion m;

  PetscFunctionBeginUser;
  if (!mm_classid) {
    PetscCall(PetscClassIdRegister("MeshMotion", &mm_classid));
  }
  PetscCall(PetscNew(&m));
  m->comm = comm;
  PetscCallMPI(MPI_Comm_rank(comm, &m->rank));
  PetscCallMPI(MPI_Comm_size(comm, &m->size));
  m->elas.chi = 1.0;
  m->poisson  = 0.3;
  m->matrix_lag = 1;
  PetscCall(PetscStrncpy(m->wall, "wall", sizeof m->wall));
  PetscCall(PetscLogEventRegister("MMAssembly", mm_classid, &m->ev_assembly));
  PetscCall(PetscLogEventRegister("MMSolve", mm_classid, &m->ev_solve));
  PetscCall(PetscLogEventRegister("MMQuality", mm_classid, &m->ev_quality));
  *mm = m;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionSetFromOptions(MeshMotion mm)
{
  char file[PETSC_MAX_PATH_LEN] = "";
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-meshmotion_mesh", file, sizeof file, &set));
  if (!set) PetscCall(PetscOptionsGetString(NULL, NULL, "-fluid_mesh", file, sizeof file, &set));
  PetscCheck(set && file[0], mm->comm, PETSC_ERR_USER_INPUT,
             "no fluid mesh: key meshmotion: {mesh: FILE} (or fluid: {mesh: FILE}) in %s", CaseName());
  PetscCall(FsiResolvePath(file, mm->mesh_file, sizeof mm->mesh_file));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-meshmotion_chi", &mm->elas.chi, NULL));
  PetscCheck(
      mm->elas.chi >= 0 && mm->elas.chi <= 10, mm->comm, PETSC_ERR_USER_INPUT,
      "meshmotion_chi = %g in %s: the stiffening exponent must lie in [0, 10] (1: Jacobian-based stiffening, 0: none)",
      (double)mm->elas.chi, CaseName());
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-meshmotion_poisson", &mm->poisson, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-meshmotion_matrix_lag", &mm->matrix_lag, NULL));
  PetscCheck(mm->matrix_lag >= 1, mm->comm, PETSC_ERR_USER_INPUT,
             "meshmotion_matrix_lag = %" PetscInt_FMT " in %s: the matrix is assembled every matrix_lag steps, at least every 1",
             mm->matrix_lag, CaseName());
  PetscCheck(mm->poisson > -1 && mm->poisson < 0.5, mm->comm, PETSC_ERR_USER_INPUT,
             "meshmotion_poisson = %g in %s: a Poisson ratio lies in (-1, 0.5)", (double)mm->poisson, CaseName());
  PetscCall(PetscOptionsGetString(NULL, NULL, "-meshmotion_wall", mm->wall, sizeof mm->wall, NULL));
  mm->nslip = MM_MAX_GROUPS;
  PetscCall(PetscOptionsGetStringArray(NULL, NULL, "-meshmotion_slip", mm->slip, &mm->nslip, &mm->slip_set));
  if (!mm->slip_set) {
    mm->nslip = 2;
    PetscCall(PetscStrallocpy("inlet", &mm->slip[0]));
    PetscCall(PetscStrallocpy("outlet", &mm->slip[1]));
  }
  mm->nfixed = MM_MAX_GROUPS;
  PetscCall(PetscOptionsGetStringArray(NULL, NULL, "-meshmotion_fixed", mm->fixed, &mm->nfixed, &set));
  if (!set) mm->nfixed = 0;
  /* unit Young's modulus: only ratios matter for a displacement-driven problem */
  mm->elas.mu     = 1.0 / (2 * (1 + mm->poisson));
  mm->elas.lambda = mm->poisson / ((1 + mm->poisson) * (1 - 2 * mm->poisson));
  PetscCall(MMPrescribedSetFromOptions(mm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Marks (1) every local vertex in the closure of a group's entities, on every rank that holds the
   vertex: a vertex can lie in group faces of one rank only and be owned by another. */
static PetscErrorCode MarkGroupVertices(MeshMotion mm, const char group[], PetscInt mark[])
{
  DMLabel label;
  IS values;
  PetscInt nvalues, pStart, pEnd, *root, *leaf;
  const PetscInt *val;
  PetscSF sf;

  PetscFunctionBeginUser;
  PetscCall(DMPlexGetChart(mm->dm, &pStart, &pEnd));
  PetscCall(PetscCalloc2(pEnd - pStart, &root, pEnd - pStart, &leaf));
  PetscCall(DMGetLabel(mm->dm, group, &label));
  if (label) {
    PetscCall(DMLabelGetValueIS(label, &values));
    PetscCall(ISGetLocalSize(values, &nvalues));
    PetscCall(ISGetIndices(values, &val));
    for (PetscInt i = 0; i < nvalues; i++) {
      IS stratum;
      PetscInt n;
      const PetscInt *pts;
      PetscCall(DMLabelGetStratumIS(label, val[i], &stratum));
      if (!stratum) continue;
      PetscCall(ISGetLocalSize(stratum, &n));
      PetscCall(ISGetIndices(stratum, &pts));
      for (PetscInt j = 0; j < n; j++) {
        PetscInt *closure = NULL, ncl;
        PetscCall(DMPlexGetTransitiveClosure(mm->dm, pts[j], PETSC_TRUE, &ncl, &closure));
        for (PetscInt k = 0; k < ncl; k++)
          if (closure[2 * k] >= mm->vStart && closure[2 * k] < mm->vEnd)
            leaf[closure[2 * k] - pStart] = root[closure[2 * k] - pStart] = 1;
        PetscCall(DMPlexRestoreTransitiveClosure(mm->dm, pts[j], PETSC_TRUE, &ncl, &closure));
      }
      PetscCall(ISRestoreIndices(stratum, &pts));
      PetscCall(ISDestroy(&stratum));
    }
    PetscCall(ISRestoreIndices(values, &val));
    PetscCall(ISDestroy(&values));
  }
  /* ghost marks to the owner, then the owner's mark back to every copy */
  PetscCall(DMGetPointSF(mm->dm, &sf));
  PetscCall(PetscSFReduceBegin(sf, MPIU_INT, leaf, root, MPI_MAX));
  PetscCall(PetscSFReduceEnd(sf, MPIU_INT, leaf, root, MPI_MAX));
  PetscCall(PetscSFBcastBegin(sf, MPIU_INT, root, leaf, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sf, MPIU_INT, root, leaf, MPI_REPLACE));
  for (PetscInt v = mm->vStart; v < mm->vEnd; v++) mark[v - mm->vStart] = PetscMax(root[v - pStart], leaf[v - pStart]);
  PetscCall(PetscFree2(root, leaf));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The plane through a group's vertices (least squares: the eigenvector of the smallest eigenvalue of
   their covariance); error if they do not lie in it. */
static PetscErrorCode FitPlane(MeshMotion mm, const char group[], const PetscInt mark[], PetscReal normal[3])
{
  PetscReal s[13] = {0}, c[3], C[9], w[3], work[64], offmax = 0, size;
  PetscBLASInt n = 3, lwork = 64, info;

  PetscFunctionBeginUser;
  for (PetscInt v = 0; v < mm->nv; v++) {
    PetscBool owned;
    PetscCall(FsiMeshIsVertexOwned(mm->dm, v + mm->vStart, &owned));
    if (!mark[v] || !owned) continue;
    s[0] += 1;
    for (PetscInt d = 0; d < 3; d++) s[1 + d] += mm->X0[3 * v + d];
    for (PetscInt d = 0; d < 3; d++)
      for (PetscInt e = 0; e < 3; e++) s[4 + 3 * d + e] += mm->X0[3 * v + d] * mm->X0[3 * v + e];
  }
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, s, 13, MPIU_REAL, MPIU_SUM, mm->comm));
  PetscCheck(s[0] >= 3, mm->comm, PETSC_ERR_USER_INPUT,
             "meshmotion_slip: group \"%s\" of mesh %s has %g nodes; a plane needs 3 (case %s)", group, mm->mesh_file,
             (double)s[0], CaseName());
  for (PetscInt d = 0; d < 3; d++) c[d] = s[1 + d] / s[0];
  for (PetscInt d = 0; d < 3; d++)
    for (PetscInt e = 0; e < 3; e++) C[3 * d + e] = s[4 + 3 * d + e] / s[0] - c[d] * c[e];
  PetscCallBLAS("LAPACKsyev", LAPACKsyev_("V", "U", &n, C, &n, w, work, &lwork, &info));
  PetscCheck(!info, PETSC_COMM_SELF, PETSC_ERR_LIB, "LAPACK syev failed with info %d on the covariance of group %s",
             (int)info, group);
  for (PetscInt d = 0; d < 3; d++) normal[d] = C[d]; /* the first column: smallest eigenvalue */
  size = PetscSqrtReal(PetscMax(w[2], 0));
  for (PetscInt v = 0; v < mm->nv; v++)
    if (mark[v])
      offmax =
          PetscMax(offmax, PetscAbsReal(normal[0] * (mm->X0[3 * v] - c[0]) + normal[1] * (mm->X0[3 * v + 1] - c[1]) +
                                        normal[2] * (mm->X0[3 * v + 2] - c[2])));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &offmax, 1, MPIU_REAL, MPIU_MAX, mm->comm));
  PetscCheck(offmax <= 1e-6 * size, mm->comm, PETSC_ERR_USER_INPUT,
             "meshmotion_slip: group \"%s\" of mesh %s is not planar (a node lies %g m off its best plane, %g m "
             "across): a node can only slide in a plane; list the group under meshmotion: {fixed: ...} (case %s)",
             group, mm->mesh_file, (double)offmax, (double)size, CaseName());
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* columns n, t1, t2 of an orthonormal basis */
static void SlipBasis(const PetscReal n[3], PetscReal R[9])
{
  PetscReal e[3] = {0, 0, 0}, t1[3], t2[3], l;
  PetscInt k     = 0;
  for (PetscInt d = 1; d < 3; d++)
    if (PetscAbsReal(n[d]) < PetscAbsReal(n[k])) k = d;
  e[k]  = 1;
  t1[0] = n[1] * e[2] - n[2] * e[1];
  t1[1] = n[2] * e[0] - n[0] * e[2];
  t1[2] = n[0] * e[1] - n[1] * e[0];
  l     = PetscSqrtReal(t1[0] * t1[0] + t1[1] * t1[1] + t1[2] * t1[2]);
  for (PetscInt d = 0; d < 3; d++) t1[d] /= l;
  t2[0] = n[1] * t1[2] - n[2] * t1[1];
  t2[1] = n[2] * t1[0] - n[0] * t1[2];
  t2[2] = n[0] * t1[1] - n[1] * t1[0];
  for (PetscInt d = 0; d < 3; d++) {
    R[3 * d + 0] = n[d];
    R[3 * d + 1] = t1[d];
    R[3 * d + 2] = t2[d];
  }
}

static PetscErrorCode SetUpVertexTypes(MeshMotion mm)
{
  PetscInt *mark;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(mm->nv, &mark));
  PetscCall(PetscCalloc2(mm->nv, &mm->vtype, 9 * mm->nv, &mm->R));
  PetscCall(MarkGroupVertices(mm, mm->wall, mark));
  for (PetscInt v = 0; v < mm->nv; v++)
    if (mark[v]) mm->vtype[v] = MM_VERTEX_WALL;
  for (PetscInt g = 0; g < mm->nfixed; g++) {
    PetscCall(MarkGroupVertices(mm, mm->fixed[g], mark));
    for (PetscInt v = 0; v < mm->nv; v++)
      if (mark[v] && mm->vtype[v] == MM_VERTEX_FREE) mm->vtype[v] = MM_VERTEX_FIXED;
  }
  for (PetscInt g = 0; g < mm->nslip; g++) {
    PetscReal n[3], R[9];
    PetscBool has;
    PetscCall(FsiMeshHasGroup(mm->dm, mm->slip[g], &has));
    if (!has) continue; /* only the default inlet,outlet may be missing: FsiMeshLoad checked the others */
    PetscCall(MarkGroupVertices(mm, mm->slip[g], mark));
    PetscCall(FitPlane(mm, mm->slip[g], mark, n));
    SlipBasis(n, R);
    for (PetscInt v = 0; v < mm->nv; v++) {
      if (!mark[v] || mm->vtype[v] == MM_VERTEX_WALL || mm->vtype[v] == MM_VERTEX_FIXED) continue;
      if (mm->vtype[v] == MM_VERTEX_SLIP) {
        /* in two planes: on their common line if parallel, else nowhere to slide */
        const PetscReal *m = &mm->R[9 * v];
        if (PetscAbsReal(m[0] * n[0] + m[3] * n[1] + m[6] * n[2]) < 1 - 1e-10) mm->vtype[v] = MM_VERTEX_FIXED;
        continue;
      }
      mm->vtype[v] = MM_VERTEX_SLIP;
      PetscCall(PetscArraycpy(&mm->R[9 * v], R, 9));
    }
  }
  PetscCall(PetscFree(mark));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode Evaluate(MeshMotion mm, const PetscReal u[], MeshMotionStats *s)
{
  const PetscInt *cgid;
  struct {
    double val;
    int rank;
  } loc, glob;
  PetscReal vals[4], worst[4] = {0, 0, 0, 0}, q;
  PetscInt worst_cell = -1, inverted = 0;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(mm->ev_quality, 0, 0, 0, 0));
  PetscCall(FsiMeshGetCellGlobalIds(mm->dm, &cgid));
  vals[0] = PETSC_MAX_REAL; /* quality */
  vals[1] = PETSC_MAX_REAL; /* Jacobian */
  vals[2] = 0;              /* -max |u| */
  vals[3] = PETSC_MAX_REAL; /* quality ratio */
  loc.val = PETSC_MAX_REAL;
  for (PetscInt c = 0; c < mm->nc; c++) {
    PetscReal x[3 * FSI_MESH_MAX_CELL_VERTICES], jac, ratio;
    for (PetscInt a = 0; a < mm->nen; a++)
      for (PetscInt d = 0; d < 3; d++) {
        PetscInt v   = mm->cell_vertices[c * mm->nen + a];
        x[3 * a + d] = mm->X0[3 * v + d] + (u ? u[3 * v + d] : 0);
      }
    jac     = FsiMeshCellMinJacobian(mm->ct, x);
    ratio   = mm->J_initial ? jac / mm->J_initial[c] : 1;
    q       = MMElementQuality(mm->ct, x);
    vals[0] = PetscMin(vals[0], q);
    vals[3] = PetscMin(vals[3], mm->q_initial ? q / mm->q_initial[c] : 1);
    vals[1] = PetscMin(vals[1], jac);
    if (!(jac > 0)) inverted++;
    if (ratio < loc.val) {
      loc.val    = ratio;
      worst_cell = cgid[c];
      for (PetscInt d = 0; d < 3; d++) {
        worst[d] = 0;
        for (PetscInt a = 0; a < mm->nen; a++) worst[d] += x[3 * a + d] / mm->nen;
      }
    }
  }
  for (PetscInt v = 0; v < mm->nv && u; v++)
    vals[2] = PetscMin(vals[2],
                       -PetscSqrtReal(u[3 * v] * u[3 * v] + u[3 * v + 1] * u[3 * v + 1] + u[3 * v + 2] * u[3 * v + 2]));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, vals, 4, MPIU_REAL, MPIU_MIN, mm->comm));
  PetscCall(MPIU_Allreduce(&inverted, &s->inverted, 1, MPIU_INT, MPI_SUM, mm->comm));
  loc.rank = mm->rank;
  PetscCallMPI(MPI_Allreduce(&loc, &glob, 1, MPI_DOUBLE_INT, MPI_MINLOC, mm->comm));
  worst[3] = (PetscReal)worst_cell;
  PetscCallMPI(MPI_Bcast(worst, 4, MPIU_REAL, glob.rank, mm->comm));
  s->min_quality        = vals[0];
  s->min_jacobian       = vals[1];
  s->max_displacement   = -vals[2];
  s->min_jacobian_ratio = glob.val;
  s->min_quality_ratio  = vals[3];
  s->worst_cell         = (PetscInt)worst[3];
  for (PetscInt d = 0; d < 3; d++) s->worst_centroid[d] = worst[d];
  PetscCall(PetscLogEventEnd(mm->ev_quality, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The unknowns: 3 per vertex; a local section whose offsets are 3 (v - vStart). */
static PetscErrorCode SetUpUnknowns(MeshMotion mm)
{
  PetscSection s, gs;
  PetscInt pStart, pEnd, rstart, nbc = 0;

  PetscFunctionBeginUser;
  PetscCall(DMClone(mm->dm, &mm->udm));
  PetscCall(DMPlexGetChart(mm->dm, &pStart, &pEnd));
  PetscCall(PetscSectionCreate(mm->comm, &s));
  PetscCall(PetscSectionSetChart(s, pStart, pEnd));
  for (PetscInt v = mm->vStart; v < mm->vEnd; v++) PetscCall(PetscSectionSetDof(s, v, 3));
  PetscCall(PetscSectionSetUp(s));
  for (PetscInt v = mm->vStart; v < mm->vEnd; v++) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(s, v, &off));
    PetscCheck(off == 3 * (v - mm->vStart), PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "vertex %" PetscInt_FMT " has offset %" PetscInt_FMT ", expected %" PetscInt_FMT, v, off,
               3 * (v - mm->vStart));
  }
  PetscCall(DMSetLocalSection(mm->udm, s));
  PetscCall(PetscSectionDestroy(&s));
  PetscCall(DMGetGlobalSection(mm->udm, &gs));
  PetscCall(DMCreateMatrix(mm->udm, &mm->A));
  PetscCall(MatSetOption(mm->A, MAT_SPD, PETSC_TRUE));
  PetscCall(MatDuplicate(mm->A, MAT_DO_NOT_COPY_VALUES, &mm->Abc));
  PetscCall(DMCreateGlobalVector(mm->udm, &mm->du));
  PetscCall(VecSetBlockSize(mm->du, 3));
  PetscCall(VecDuplicate(mm->du, &mm->b));
  PetscCall(VecDuplicate(mm->du, &mm->xbc));
  PetscCall(DMCreateLocalVector(mm->udm, &mm->du_local));
  PetscCall(VecGetOwnershipRange(mm->du, &rstart, NULL));

  /* Dirichlet unknowns this rank owns; the wall nodes it owns, by global id */
  for (PetscInt pass = 0; pass < 2; pass++) {
    nbc = 0;
    for (PetscInt v = 0; v < mm->nv; v++) {
      PetscInt goff, n = mm->vtype[v] == MM_VERTEX_SLIP ? 1 : (mm->vtype[v] == MM_VERTEX_FREE ? 0 : 3);
      PetscCall(PetscSectionGetOffset(gs, v + mm->vStart, &goff));
      if (goff < 0) continue;
      for (PetscInt i = 0; i < n && pass; i++) {
        mm->bc_rows[nbc + i]  = goff + i;
        mm->bc_local[nbc + i] = goff + i - rstart;
      }
      nbc += n;
    }
    if (!pass) PetscCall(PetscMalloc2(nbc, &mm->bc_rows, nbc, &mm->bc_local));
  }
  mm->nbc = nbc;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode SetUpWallNodes(MeshMotion mm)
{
  const PetscInt *vgid;
  PetscInt *perm, *gid, *vert, n = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(mm->dm, &vgid));
  PetscCall(PetscMalloc3(mm->nv, &perm, mm->nv, &gid, mm->nv, &vert));
  for (PetscInt v = 0; v < mm->nv; v++) {
    PetscBool owned;
    PetscCall(FsiMeshIsVertexOwned(mm->dm, v + mm->vStart, &owned));
    if (mm->vtype[v] != MM_VERTEX_WALL || !owned) continue;
    perm[n]   = n;
    gid[n]    = vgid[v];
    vert[n++] = v;
  }
  PetscCall(PetscSortIntWithPermutation(n, gid, perm));
  mm->nwall = n;
  PetscCall(PetscMalloc3(n, &mm->wall_vertex, n, &mm->wall_gid, 3 * n, &mm->wall_coords));
  for (PetscInt i = 0; i < n; i++) {
    mm->wall_vertex[i] = vert[perm[i]];
    mm->wall_gid[i]    = gid[perm[i]];
    for (PetscInt d = 0; d < 3; d++) mm->wall_coords[3 * i + d] = mm->X0[3 * mm->wall_vertex[i] + d];
  }
  PetscCall(PetscFree3(perm, gid, vert));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Rigid-body modes in the unknowns' basis (rotated at slip nodes), orthonormalised, as GAMG's near
   null space. */
static PetscErrorCode SetUpNearNullSpace(MeshMotion mm)
{
  Vec modes[6], loc;
  MatNullSpace nsp;
  PetscReal c[4] = {0, 0, 0, 0};

  PetscFunctionBeginUser;
  /* the rotations about one point on every rank: the centroid of the owned vertices of all ranks */
  for (PetscInt v = 0; v < mm->nv; v++) {
    PetscBool owned;
    PetscCall(FsiMeshIsVertexOwned(mm->dm, v + mm->vStart, &owned));
    if (!owned) continue;
    for (PetscInt d = 0; d < 3; d++) c[d] += mm->X0[3 * v + d];
    c[3] += 1;
  }
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, c, 4, MPIU_REAL, MPI_SUM, mm->comm));
  for (PetscInt d = 0; d < 3; d++) c[d] /= PetscMax(c[3], 1);
  PetscCall(VecDuplicate(mm->du_local, &loc));
  for (PetscInt k = 0; k < 6; k++) {
    PetscScalar *l;
    PetscCall(VecDuplicate(mm->du, &modes[k]));
    PetscCall(VecGetArray(loc, &l));
    for (PetscInt v = 0; v < mm->nv; v++) {
      PetscReal m[3] = {0, 0, 0}, r[3];
      for (PetscInt d = 0; d < 3; d++) r[d] = mm->X0[3 * v + d] - c[d];
      if (k < 3)
        m[k] = 1;
      else {
        /* e_k x r */
        PetscInt a = k - 3, b = (a + 1) % 3, e = (a + 2) % 3;
        m[b] = -r[e];
        m[e] = r[b];
      }
      for (PetscInt i = 0; i < 3; i++) {
        if (mm->vtype[v] == MM_VERTEX_SLIP) {
          const PetscReal *R = &mm->R[9 * v];
          l[3 * v + i]       = R[0 * 3 + i] * m[0] + R[1 * 3 + i] * m[1] + R[2 * 3 + i] * m[2];
        } else
          l[3 * v + i] = m[i];
      }
    }
    PetscCall(VecRestoreArray(loc, &l));
    PetscCall(DMLocalToGlobal(mm->udm, loc, INSERT_VALUES, modes[k]));
    /* modified Gram-Schmidt */
    for (PetscInt j = 0; j < k; j++) {
      PetscScalar dot;
      PetscCall(VecDot(modes[k], modes[j], &dot));
      PetscCall(VecAXPY(modes[k], -dot, modes[j]));
    }
    PetscCall(VecNormalize(modes[k], NULL));
  }
  PetscCall(MatNullSpaceCreate(mm->comm, PETSC_FALSE, 6, modes, &nsp));
  PetscCall(MatSetNearNullSpace(mm->Abc, nsp));
  PetscCall(MatNullSpaceDestroy(&nsp));
  for (PetscInt k = 0; k < 6; k++) PetscCall(VecDestroy(&modes[k]));
  PetscCall(VecDestroy(&loc));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionSetUp(MeshMotion mm)
{
  const char *groups[1 + 2 * MM_MAX_GROUPS];
  PetscInt ngroups = 0;
  Vec X;
  PetscSection cs;
  const PetscScalar *x;
  PetscReal jsum[2] = {0, 0};
  PC pc;

  PetscFunctionBeginUser;
  groups[ngroups++] = mm->wall;
  for (PetscInt g = 0; g < mm->nfixed; g++) groups[ngroups++] = mm->fixed[g];
  for (PetscInt g = 0; g < mm->nslip && mm->slip_set; g++) groups[ngroups++] = mm->slip[g];
  PetscCall(FsiMeshLoad(mm->comm, mm->mesh_file, ngroups, groups, &mm->dm));
  PetscCall(DMPlexGetDepthStratum(mm->dm, 0, &mm->vStart, &mm->vEnd));
  PetscCall(DMPlexGetHeightStratum(mm->dm, 0, &mm->cStart, &mm->cEnd));
  mm->nv = mm->vEnd - mm->vStart;
  mm->nc = mm->cEnd - mm->cStart;
  mm->ct = DM_POLYTOPE_UNKNOWN;
  PetscCall(PetscMalloc1(mm->nc * FSI_MESH_MAX_CELL_VERTICES, &mm->cell_vertices));
  for (PetscInt c = 0; c < mm->nc; c++) {
    DMPolytopeType ct;
    PetscInt nv, verts[FSI_MESH_MAX_CELL_VERTICES];
    PetscCall(DMPlexGetCellType(mm->dm, c + mm->cStart, &ct));
    if (mm->ct == DM_POLYTOPE_UNKNOWN) mm->ct = ct;
    PetscCheck(ct == mm->ct, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "mesh %s mixes %s and %s elements: the mesh motion takes one element type", mm->mesh_file,
               DMPolytopeTypes[mm->ct], DMPolytopeTypes[ct]);
    PetscCall(FsiMeshGetPointVertices(mm->dm, c + mm->cStart, &nv, verts, NULL));
    mm->nen = nv;
    for (PetscInt a = 0; a < nv; a++) mm->cell_vertices[c * FSI_MESH_MAX_CELL_VERTICES + a] = verts[a] - mm->vStart;
  }
  { /* one type on every rank too: a partition can put the types of a mixed mesh on different ranks */
    int lmin = mm->nc ? (int)mm->ct : INT_MAX, lmax = mm->nc ? (int)mm->ct : -1, gmin, gmax;
    PetscCall(MPIU_Allreduce(&lmin, &gmin, 1, MPI_INT, MPI_MIN, mm->comm));
    PetscCall(MPIU_Allreduce(&lmax, &gmax, 1, MPI_INT, MPI_MAX, mm->comm));
    PetscCheck(gmin == gmax, mm->comm, PETSC_ERR_USER_INPUT,
               "mesh %s mixes %s and %s elements: the mesh motion takes one element type", mm->mesh_file,
               DMPolytopeTypes[gmin], DMPolytopeTypes[gmax]);
  }
  /* pack to nen per cell */
  for (PetscInt c = 0; c < mm->nc; c++)
    for (PetscInt a = 0; a < mm->nen; a++)
      mm->cell_vertices[c * mm->nen + a] = mm->cell_vertices[c * FSI_MESH_MAX_CELL_VERTICES + a];

  PetscCall(PetscCalloc4(3 * mm->nv, &mm->X0, 3 * mm->nv, &mm->u, 3 * mm->nv, &mm->u_new, 3 * mm->nv, &mm->u_matrix));
  PetscCall(DMGetCoordinatesLocal(mm->dm, &X));
  PetscCall(DMGetCoordinateSection(mm->dm, &cs));
  PetscCall(VecGetArrayRead(X, &x));
  for (PetscInt v = 0; v < mm->nv; v++) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(cs, v + mm->vStart, &off));
    for (PetscInt d = 0; d < 3; d++) mm->X0[3 * v + d] = PetscRealPart(x[off + d]);
  }
  PetscCall(VecRestoreArrayRead(X, &x));

  PetscCall(SetUpVertexTypes(mm));
  PetscCall(SetUpUnknowns(mm));
  PetscCall(SetUpWallNodes(mm));

  /* the initial mesh, and J_0: the mean Jacobian (it only scales the matrix) */
  PetscCall(PetscMalloc2(mm->nc, &mm->J_initial, mm->nc, &mm->q_initial));
  for (PetscInt c = 0; c < mm->nc; c++) {
    PetscReal xc[3 * FSI_MESH_MAX_CELL_VERTICES];
    for (PetscInt a = 0; a < mm->nen; a++)
      for (PetscInt d = 0; d < 3; d++) xc[3 * a + d] = mm->X0[3 * mm->cell_vertices[c * mm->nen + a] + d];
    mm->J_initial[c] = FsiMeshCellMinJacobian(mm->ct, xc);
    mm->q_initial[c] = MMElementQuality(mm->ct, xc);
    jsum[0] += mm->J_initial[c];
    jsum[1] += 1;
  }
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, jsum, 2, MPIU_REAL, MPIU_SUM, mm->comm));
  mm->elas.J0 = jsum[0] / jsum[1];
  PetscCall(Evaluate(mm, NULL, &mm->initial));
  mm->last = mm->initial;

  PetscCall(SetUpNearNullSpace(mm));
  PetscCall(KSPCreate(mm->comm, &mm->ksp));
  PetscCall(KSPSetOptionsPrefix(mm->ksp, "meshmotion_"));
  PetscCall(KSPSetType(mm->ksp, KSPCG));
  PetscCall(KSPGetPC(mm->ksp, &pc));
  PetscCall(PCSetType(pc, PCGAMG));
  PetscCall(KSPSetTolerances(mm->ksp, 1e-10, 1e-300, PETSC_DEFAULT, 1000));
  PetscCall(KSPSetInitialGuessNonzero(mm->ksp, PETSC_TRUE));
  PetscCall(KSPSetFromOptions(mm->ksp));
  PetscCall(MMPrescribedSetUp(mm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionGetDM(MeshMotion mm, DM *dm)
{
  PetscFunctionBeginUser;
  *dm = mm->dm;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionGetWallNodes(MeshMotion mm, PetscInt *n, const PetscInt **gids, const PetscReal **coords)
{
  PetscFunctionBeginUser;
  if (n) *n = mm->nwall;
  if (gids) *gids = mm->wall_gid;
  if (coords) *coords = mm->wall_coords;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* K <- T^T K T, T block diagonal with the rotations of the element's slip vertices */
static void RotateElementMatrix(MeshMotion mm, const PetscInt cv[], PetscReal K[])
{
  PetscInt n = 3 * mm->nen;
  for (PetscInt a = 0; a < mm->nen; a++) {
    const PetscReal *R = &mm->R[9 * cv[a]];
    if (mm->vtype[cv[a]] != MM_VERTEX_SLIP) continue;
    for (PetscInt col = 0; col < n; col++) { /* rows of block a: R^T K */
      PetscReal r[3];
      for (PetscInt j = 0; j < 3; j++)
        r[j] = R[0 * 3 + j] * K[(3 * a + 0) * n + col] + R[1 * 3 + j] * K[(3 * a + 1) * n + col] +
               R[2 * 3 + j] * K[(3 * a + 2) * n + col];
      for (PetscInt j = 0; j < 3; j++) K[(3 * a + j) * n + col] = r[j];
    }
    for (PetscInt row = 0; row < n; row++) { /* columns of block a: K R */
      PetscReal r[3];
      for (PetscInt j = 0; j < 3; j++)
        r[j] = K[row * n + 3 * a + 0] * R[0 * 3 + j] + K[row * n + 3 * a + 1] * R[1 * 3 + j] +
               K[row * n + 3 * a + 2] * R[2 * 3 + j];
      for (PetscInt j = 0; j < 3; j++) K[row * n + 3 * a + j] = r[j];
    }
  }
}

/* The matrix of the step's increment on the configuration x_n = X + u_n, its Dirichlet form and its
   preconditioner; with matrix_lag N > 1 only at every Nth step, kept in between: the increment is
   then that of the elasticity of an earlier configuration. The wall nodes still take the wall's
   displacement exactly, and any smooth valid motion of the interior nodes is a valid mesh motion
   for the space-time fluid (which moves with whatever mesh it gets); what changes is only how the
   interior follows, by the change of the stiffening since the assembly (the mesh moves microns on
   the ICA study: the Jacobians change by < 5%; every solve still checks the moved mesh). */
PetscErrorCode MeshMotionBeginStep(MeshMotion mm)
{
  const PetscInt *cgid;
  PetscReal K[24 * 24], x[3 * FSI_MESH_MAX_CELL_VERTICES];
  PetscInt idx[24], N, inverted = -1; /* the first inverted cell of this rank, by global id */
  Vec dg;

  PetscFunctionBeginUser;
  if (mm->matrix_saved) { /* a continued run: the matrix the uninterrupted run would keep, or a new one when it would assemble */
    mm->matrix_saved = PETSC_FALSE;
    if (++mm->matrix_age >= mm->matrix_lag) mm->matrix_age = 0;
    if (mm->matrix_age == 0) PetscCall(PetscArraycpy(mm->u_matrix, mm->u, 3 * mm->nv));
  } else if (mm->assemblies && ++mm->matrix_age < mm->matrix_lag) {
    mm->step_begun = PETSC_TRUE;
    PetscFunctionReturn(PETSC_SUCCESS);
  } else {
    mm->matrix_age = 0;
    PetscCall(PetscArraycpy(mm->u_matrix, mm->u, 3 * mm->nv));
  }
  mm->assemblies++;
  PetscCall(PetscLogEventBegin(mm->ev_assembly, 0, 0, 0, 0));
  PetscCall(FsiMeshGetCellGlobalIds(mm->dm, &cgid));
  PetscCall(MatZeroEntries(mm->A));
  for (PetscInt c = 0; c < mm->nc; c++) {
    const PetscInt *cv = &mm->cell_vertices[c * mm->nen];
    PetscInt nen;
    for (PetscInt a = 0; a < mm->nen; a++)
      for (PetscInt d = 0; d < 3; d++) {
        x[3 * a + d]   = mm->X0[3 * cv[a] + d] + mm->u_matrix[3 * cv[a] + d];
        idx[3 * a + d] = 3 * cv[a] + d;
      }
    nen = MMElementStiffness(mm->ct, &mm->elas, x, K);
    if (nen != mm->nen) { /* det J <= 0 at a quadrature point: reported below, on every rank */
      if (inverted < 0) inverted = cgid[c];
      continue;
    }
    RotateElementMatrix(mm, cv, K);
    PetscCall(MatSetValuesLocal(mm->A, 3 * nen, idx, 3 * nen, idx, K, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(mm->A, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(mm->A, MAT_FINAL_ASSEMBLY));
  {
    PetscInt ginverted;
    PetscCall(MPIU_Allreduce(&inverted, &ginverted, 1, MPIU_INT, MPI_MAX, mm->comm));
    PetscCheck(ginverted < 0, mm->comm, PETSC_ERR_USER_INPUT,
               "element %" PetscInt_FMT " of mesh %s is inverted (det J <= 0 at a quadrature point) in the mesh the "
               "step starts from: the wall moved further than the mesh motion can follow (a smaller time step, or a "
               "finer mesh near the wall; the stiffening exponent meshmotion_chi)",
               ginverted, mm->mesh_file);
  }
  /* the Dirichlet rows get the mean diagonal, so that they do not spoil the conditioning */
  PetscCall(VecDuplicate(mm->du, &dg));
  PetscCall(MatGetDiagonal(mm->A, dg));
  PetscCall(VecNorm(dg, NORM_1, &mm->diag));
  PetscCall(VecGetSize(dg, &N));
  mm->diag /= N;
  PetscCall(VecDestroy(&dg));
  PetscCall(MatCopy(mm->A, mm->Abc, SAME_NONZERO_PATTERN));
  PetscCall(MatZeroRowsColumns(mm->Abc, mm->nbc, mm->bc_rows, mm->diag, NULL, NULL));
  PetscCall(KSPSetOperators(mm->ksp, mm->Abc, mm->Abc));
  PetscCall(KSPSetUp(mm->ksp));
  PetscCall(PetscLogEventEnd(mm->ev_assembly, 0, 0, 0, 0));
  mm->step_begun = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionSolve(MeshMotion mm, const PetscReal wall_displacement[])
{
  PetscScalar *xb, *bb, *ub;
  const PetscScalar *dl;
  PetscSection gs;
  PetscInt rstart, its;
  KSPConvergedReason reason;
  double t0;

  PetscFunctionBeginUser;
  PetscCheck(mm->step_begun, PETSC_COMM_SELF, PETSC_ERR_ORDER, "MeshMotionSolve() before MeshMotionBeginStep()");
  PetscCall(PetscLogEventBegin(mm->ev_solve, 0, 0, 0, 0));
  t0 = MPI_Wtime();
  PetscCall(DMGetGlobalSection(mm->udm, &gs));
  PetscCall(VecGetOwnershipRange(mm->xbc, &rstart, NULL));
  PetscCall(VecZeroEntries(mm->xbc));
  PetscCall(VecGetArray(mm->xbc, &xb));
  for (PetscInt i = 0; i < mm->nwall; i++) {
    PetscInt v = mm->wall_vertex[i], goff;
    PetscCall(PetscSectionGetOffset(gs, v + mm->vStart, &goff));
    for (PetscInt d = 0; d < 3; d++) xb[goff - rstart + d] = wall_displacement[3 * i + d] - mm->u[3 * v + d];
  }
  PetscCall(VecRestoreArray(mm->xbc, &xb));
  /* lifted right-hand side -A du_D; the Dirichlet rows say diag du = diag du_D */
  PetscCall(MatMult(mm->A, mm->xbc, mm->b));
  PetscCall(VecScale(mm->b, -1));
  PetscCall(VecGetArray(mm->xbc, &xb));
  PetscCall(VecGetArray(mm->b, &bb));
  PetscCall(VecGetArray(mm->du, &ub));
  for (PetscInt i = 0; i < mm->nbc; i++) {
    bb[mm->bc_local[i]] = mm->diag * xb[mm->bc_local[i]];
    ub[mm->bc_local[i]] = xb[mm->bc_local[i]];
  }
  PetscCall(VecRestoreArray(mm->du, &ub));
  PetscCall(VecRestoreArray(mm->b, &bb));
  PetscCall(VecRestoreArray(mm->xbc, &xb));
  PetscCall(KSPSolve(mm->ksp, mm->b, mm->du));
  PetscCall(KSPGetConvergedReason(mm->ksp, &reason));
  PetscCall(KSPGetIterationNumber(mm->ksp, &its));
  if (reason == KSP_DIVERGED_INDEFINITE_PC || reason == KSP_DIVERGED_INDEFINITE_MAT) {
    /* a strongly distorted (still valid) mesh: GAMG's Chebyshev smoothers, set up from eigenvalue
       estimates, can lose definiteness; GMRES does not need it. From now on, for this run. */
    PetscBool cg;
    PetscCall(PetscObjectTypeCompare((PetscObject)mm->ksp, KSPCG, &cg));
    if (cg) {
      PetscCall(PetscPrintf(mm->comm, "fsi-meshmotion: CG stopped on %s in step %" PetscInt_FMT " (a strongly distorted mesh); GMRES from now on\n", KSPConvergedReasons[reason], FsiGetCurrentStep()));
      PetscCall(KSPSetType(mm->ksp, KSPGMRES));
      PetscCall(VecCopy(mm->xbc, mm->du));
      PetscCall(KSPSolve(mm->ksp, mm->b, mm->du));
      PetscCall(KSPGetConvergedReason(mm->ksp, &reason));
      PetscCall(KSPGetIterationNumber(mm->ksp, &its));
    }
  }
  PetscCheck(reason > 0, mm->comm, PETSC_ERR_NOT_CONVERGED, "the mesh-motion solve did not converge (%s after %" PetscInt_FMT " iterations; options -meshmotion_ksp_*, -meshmotion_pc_*)", KSPConvergedReasons[reason], its);
  /* the Dirichlet values exactly: the Krylov method meets their rows only to its tolerance (the
     preconditioner couples them to the free unknowns), and the fluid's wall must be the solid's */
  PetscCall(VecGetArrayRead(mm->xbc, (const PetscScalar **)&xb));
  PetscCall(VecGetArray(mm->du, &ub));
  for (PetscInt i = 0; i < mm->nbc; i++) ub[mm->bc_local[i]] = xb[mm->bc_local[i]];
  PetscCall(VecRestoreArray(mm->du, &ub));
  PetscCall(VecRestoreArrayRead(mm->xbc, (const PetscScalar **)&xb));
  mm->last.ksp_iterations = its;
  mm->last.solve_seconds  = MPI_Wtime() - t0;
  PetscCall(PetscLogEventEnd(mm->ev_solve, 0, 0, 0, 0));

  PetscCall(DMGlobalToLocal(mm->udm, mm->du, INSERT_VALUES, mm->du_local));
  PetscCall(VecGetArrayRead(mm->du_local, &dl));
  for (PetscInt v = 0; v < mm->nv; v++) {
    if (mm->vtype[v] == MM_VERTEX_SLIP) {
      const PetscReal *R = &mm->R[9 * v];
      for (PetscInt i = 0; i < 3; i++)
        mm->u_new[3 * v + i] =
            mm->u[3 * v + i] + R[3 * i] * dl[3 * v] + R[3 * i + 1] * dl[3 * v + 1] + R[3 * i + 2] * dl[3 * v + 2];
    } else
      for (PetscInt i = 0; i < 3; i++) mm->u_new[3 * v + i] = mm->u[3 * v + i] + dl[3 * v + i];
  }
  PetscCall(VecRestoreArrayRead(mm->du_local, &dl));
  {
    PetscInt kits = mm->last.ksp_iterations;
    PetscReal ks  = mm->last.solve_seconds;
    PetscCall(Evaluate(mm, mm->u_new, &mm->last));
    mm->last.ksp_iterations = kits;
    mm->last.solve_seconds  = ks;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionCheckValid(MeshMotion mm)
{
  const MeshMotionStats *s = &mm->last;

  PetscFunctionBeginUser;
  PetscCheck(!s->inverted, mm->comm, PETSC_ERR_ARG_OUTOFRANGE, "the moved mesh has %" PetscInt_FMT " inverted element%s; the worst, element %" PetscInt_FMT " of %s at (%.4g, %.4g, %.4g) m, has J/J_initial = %.3g: the wall motion is too large for this mesh (meshmotion_chi = %g)", s->inverted, s->inverted > 1 ? "s" : "",
             s->worst_cell, mm->mesh_file, (double)s->worst_centroid[0], (double)s->worst_centroid[1], (double)s->worst_centroid[2], (double)s->min_jacobian_ratio, (double)mm->elas.chi);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionAccept(MeshMotion mm)
{
  PetscFunctionBeginUser;
  PetscCall(PetscArraycpy(mm->u, mm->u_new, 3 * mm->nv));
  mm->step_begun = PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionGetDisplacement(MeshMotion mm, const PetscReal **u)
{
  PetscFunctionBeginUser;
  *u = mm->u_new;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionGetStats(MeshMotion mm, MeshMotionStats *last, MeshMotionStats *initial)
{
  PetscFunctionBeginUser;
  if (last) *last = mm->last;
  if (initial) *initial = mm->initial;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionGetAssemblies(MeshMotion mm, PetscInt *n)
{
  PetscFunctionBeginUser;
  *n = mm->assemblies;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionGetChi(MeshMotion mm, PetscReal *chi)
{
  PetscFunctionBeginUser;
  *chi = mm->elas.chi;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionWriteDisplacementCSV(MeshMotion mm, const char path[])
{
  const PetscInt *vgid;
  PetscInt n = 0, *gid, *allgid = NULL, *perm = NULL, ntot = 0;
  PetscReal *val, *allval = NULL;
  PetscMPIInt *counts = NULL, *displs = NULL, cnt;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(mm->dm, &vgid));
  PetscCall(PetscMalloc2(mm->nv, &gid, 6 * mm->nv, &val));
  for (PetscInt v = 0; v < mm->nv; v++) {
    PetscBool owned;
    PetscCall(FsiMeshIsVertexOwned(mm->dm, v + mm->vStart, &owned));
    if (!owned) continue;
    gid[n] = vgid[v];
    for (PetscInt d = 0; d < 3; d++) {
      val[6 * n + d]     = mm->X0[3 * v + d];
      val[6 * n + 3 + d] = mm->u[3 * v + d];
    }
    n++;
  }
  PetscCall(PetscMPIIntCast(n, &cnt));
  if (!mm->rank) PetscCall(PetscMalloc2(mm->size, &counts, mm->size + 1, &displs));
  PetscCallMPI(MPI_Gather(&cnt, 1, MPI_INT, counts, 1, MPI_INT, 0, mm->comm));
  if (!mm->rank) {
    displs[0] = 0;
    for (PetscMPIInt r = 0; r < mm->size; r++) displs[r + 1] = displs[r] + counts[r];
    ntot = displs[mm->size];
    PetscCall(PetscMalloc3(ntot, &allgid, 6 * ntot, &allval, ntot, &perm));
  }
  PetscCallMPI(MPI_Gatherv(gid, cnt, MPIU_INT, allgid, counts, displs, MPIU_INT, 0, mm->comm));
  if (!mm->rank)
    for (PetscMPIInt r = 0; r < mm->size; r++) {
      counts[r] *= 6;
      displs[r] *= 6;
    }
  PetscCallMPI(MPI_Gatherv(val, 6 * cnt, MPIU_REAL, allval, counts, displs, MPIU_REAL, 0, mm->comm));
  if (!mm->rank) {
    FILE *f;
    for (PetscInt i = 0; i < ntot; i++) perm[i] = i;
    PetscCall(PetscSortIntWithPermutation(ntot, allgid, perm));
    PetscCall(PetscFOpen(PETSC_COMM_SELF, path, "w", &f));
    PetscCall(PetscFPrintf(PETSC_COMM_SELF, f, "gid,x,y,z,ux,uy,uz\n"));
    for (PetscInt i = 0; i < ntot; i++) {
      const PetscReal *w = &allval[6 * perm[i]];
      PetscCall(PetscFPrintf(PETSC_COMM_SELF, f, "%" PetscInt_FMT ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g\n",
                             allgid[perm[i]], (double)w[0], (double)w[1], (double)w[2], (double)w[3], (double)w[4],
                             (double)w[5]));
    }
    PetscCall(PetscFClose(PETSC_COMM_SELF, f));
    PetscCall(PetscFree3(allgid, allval, perm));
    PetscCall(PetscFree2(counts, displs));
  }
  PetscCall(PetscFree2(gid, val));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionDestroy(MeshMotion *pmm)
{
  MeshMotion mm = *pmm;

  PetscFunctionBeginUser;
  if (!mm) PetscFunctionReturn(PETSC_SUCCESS);
  for (PetscInt g = 0; g < mm->nslip; g++) PetscCall(PetscFree(mm->slip[g]));
  for (PetscInt g = 0; g < mm->nfixed; g++) PetscCall(PetscFree(mm->fixed[g]));
  PetscCall(KSPDestroy(&mm->ksp));
  PetscCall(MatDestroy(&mm->A));
  PetscCall(MatDestroy(&mm->Abc));
  PetscCall(VecDestroy(&mm->b));
  PetscCall(VecDestroy(&mm->du));
  PetscCall(VecDestroy(&mm->xbc));
  PetscCall(VecDestroy(&mm->du_local));
  PetscCall(PetscFree(mm->cell_vertices));
  PetscCall(PetscFree4(mm->X0, mm->u, mm->u_new, mm->u_matrix));
  PetscCall(PetscFree2(mm->J_initial, mm->q_initial));
  PetscCall(PetscFree2(mm->vtype, mm->R));
  PetscCall(PetscFree3(mm->wall_vertex, mm->wall_gid, mm->wall_coords));
  PetscCall(PetscFree2(mm->bc_rows, mm->bc_local));
  PetscCall(DMDestroy(&mm->udm));
  PetscCall(DMDestroy(&mm->dm));
  PetscCall(PetscFree(mm));
  *pmm = NULL;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionWriteState(MeshMotion mm, const char path[], PetscReal time, PetscInt step)
{
  const PetscInt *vgid;
  PetscInt n = 0, *gid, ng;
  PetscReal *val;
  FsiState st;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(mm->dm, &vgid));
  PetscCall(FsiMeshGetGlobalVertexCount(mm->dm, &ng));
  PetscCall(PetscMalloc2(mm->nv + 1, &gid, 3 * mm->nv + 1, &val));
  for (PetscInt v = 0; v < mm->nv; v++) {
    PetscBool owned;
    PetscCall(FsiMeshIsVertexOwned(mm->dm, v + mm->vStart, &owned));
    if (!owned) continue;
    gid[n] = vgid[v];
    for (PetscInt d = 0; d < 3; d++) val[3 * n + d] = mm->u[3 * v + d];
    n++;
  }
  PetscCall(FsiStateCreate(mm->comm, path, time, step, &st));
  PetscCall(FsiStateWriteNodal(st, "mesh_displacement", ng, n, gid, 3, val));
  if (mm->assemblies && mm->matrix_lag > 1) { /* the kept matrix's configuration and age: a continued run keeps it as long (matrix_lag) */
    PetscReal age = (PetscReal)mm->matrix_age;
    n = 0;
    for (PetscInt v = 0; v < mm->nv; v++) {
      PetscBool owned;
      PetscCall(FsiMeshIsVertexOwned(mm->dm, v + mm->vStart, &owned));
      if (!owned) continue;
      for (PetscInt d = 0; d < 3; d++) val[3 * n + d] = mm->u_matrix[3 * v + d];
      n++;
    }
    PetscCall(FsiStateWriteNodal(st, "matrix_displacement", ng, n, gid, 3, val));
    PetscCall(FsiStateWriteArray(st, "matrix_age", 1, &age));
  }
  PetscCall(FsiStateCommit(&st));
  PetscCall(PetscFree2(gid, val));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionReadState(MeshMotion mm, const char path[])
{
  const PetscInt *vgid;
  PetscInt ng;
  FsiState st;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(mm->dm, &vgid));
  PetscCall(FsiMeshGetGlobalVertexCount(mm->dm, &ng));
  PetscCall(FsiStateOpen(mm->comm, path, &st));
  PetscCall(FsiStateReadNodal(st, "mesh_displacement", ng, mm->nv, vgid, 3, mm->u));
  {
    PetscBool has;
    PetscCall(FsiStateHas(st, "matrix_displacement", &has));
    if (has) { /* the matrix the run kept (matrix_lag > 1), assembled again at its configuration */
      PetscReal age;
      PetscCall(FsiStateReadNodal(st, "matrix_displacement", ng, mm->nv, vgid, 3, mm->u_matrix));
      PetscCall(FsiStateReadArray(st, "matrix_age", 1, &age));
      mm->matrix_age   = (PetscInt)age;
      mm->matrix_saved = PETSC_TRUE;
    }
  }
  PetscCall(FsiStateClose(&st));
  PetscCall(PetscArraycpy(mm->u_new, mm->u, 3 * mm->nv));
  PetscCall(Evaluate(mm, mm->u, &mm->last)); /* the continued mesh's quality, and an error if it is inverted */
  PetscCall(MeshMotionCheckValid(mm));
  PetscFunctionReturn(PETSC_SUCCESS);
}
