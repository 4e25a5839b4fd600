/* The space-time slab problem of fsi-fluid: set-up from options, assembly with the stkernel.h kernels,
 * Newton (PETSc SNES, prefix fluid_) per slab, boundary conditions and the post-processing that needs
 * the assembled residual (interface force, WSS). See fluid.h for the design. */
#include "fluidimpl.h"
#include "fsimesh.h"
#include "fsistate.h"
#include <petscsf.h>
#include <string.h>

const char *const FluidInletProfiles[] = {"plug", "parabolic", "womersley", "traction", "FluidInletProfile", "FLUID_INLET_", NULL};
const char *const FluidOutletModels[]  = {"traction", "rc", "rcr", "FluidOutletModel", "FLUID_OUTLET_", NULL};
const char *const FluidInitials[]      = {"zero", "inflow", "file", "FluidInitial", "FLUID_INITIAL_", NULL};
const char *const FluidVerifyModes[]   = {"none", "pipe", "uniform", "FluidVerify", "FLUID_VERIFY_", NULL};
const char *const FluidMotions[]       = {"none", "interior", "radial", "FluidMotion", "FLUID_MOTION_", NULL};
const char *const FluidPredictors[]     = {"constant", "linear", "quadratic", "FluidPredictor", "FLUID_PREDICTOR_", NULL};
/* the preconditioner sets of FluidSetLinearSolverDefaults (key linear_solver) */
enum { FLUID_LINEAR_SOLVER_ASM = 0, FLUID_LINEAR_SOLVER_AMG };
static const char *const FluidLinearSolvers[] = {"asm", "amg"};

/* ------------------------------------------------------------------ small geometry helpers */
static void Cross(const PetscReal a[3], const PetscReal b[3], PetscReal c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}
static PetscReal Dot(const PetscReal a[3], const PetscReal b[3])
{
  return a[0] * b[0] + a[1] * b[1] + a[2] * b[2];
}

/* Nodal weights of a boundary face with vertex positions x (3 or 4, cyclic): wn[a] = int N_a n dA and
   wa[a] = int N_a dA, n the unit normal of the vertex order's right-hand rule (oriented by the caller). */
static void FaceWeights(PetscInt nfv, const PetscReal x[][3], PetscReal wn[][3], PetscReal wa[])
{
  for (PetscInt a = 0; a < nfv; a++) wa[a] = wn[a][0] = wn[a][1] = wn[a][2] = 0;
  if (nfv == 3) {
    PetscReal e1[3], e2[3], n[3];
    for (PetscInt d = 0; d < 3; d++) {
      e1[d] = x[1][d] - x[0][d];
      e2[d] = x[2][d] - x[0][d];
    }
    Cross(e1, e2, n); /* 2 A n */
    for (PetscInt a = 0; a < 3; a++) {
      for (PetscInt d = 0; d < 3; d++) wn[a][d] = n[d] / 6;
      wa[a] = PetscSqrtReal(Dot(n, n)) / 6;
    }
  } else { /* bilinear quadrilateral, 2x2 Gauss: exact for int N_a n dA of a bilinear surface */
    const PetscReal g = 1 / PetscSqrtReal(3.0), sv[4] = {-1, 1, 1, -1}, tv[4] = {-1, -1, 1, 1};
    for (PetscInt q = 0; q < 4; q++) {
      PetscReal s = sv[q] * g, t = tv[q] * g, xs[3] = {0, 0, 0}, xt[3] = {0, 0, 0}, n[3], N[4];
      for (PetscInt a = 0; a < 4; a++) {
        N[a] = (1 + sv[a] * s) * (1 + tv[a] * t) / 4;
        for (PetscInt d = 0; d < 3; d++) {
          xs[d] += sv[a] * (1 + tv[a] * t) / 4 * x[a][d];
          xt[d] += tv[a] * (1 + sv[a] * s) / 4 * x[a][d];
        }
      }
      Cross(xs, xt, n);
      for (PetscInt a = 0; a < 4; a++) {
        for (PetscInt d = 0; d < 3; d++) wn[a][d] += N[a] * n[d];
        wa[a] += N[a] * PetscSqrtReal(Dot(n, n));
      }
    }
  }
}

/* The weights of boundary face f at positions X (3 per local vertex), oriented out of the fluid.
   verts: local vertex indices (v - vStart). */
static PetscErrorCode FluidFaceWeights(FluidSolver fs, PetscInt f, const PetscReal X[], PetscInt *nfv, PetscInt verts[],
                                       PetscReal wn[][3], PetscReal wa[])
{
  PetscInt        nv, pv[FSI_MESH_MAX_CELL_VERTICES], ncv, cv[FSI_MESH_MAX_CELL_VERTICES], ssize;
  PetscReal       xc[FSI_MESH_MAX_CELL_VERTICES * 3], x[4][3], fc[3] = {0, 0, 0}, cc[3] = {0, 0, 0}, tot[3] = {0, 0, 0};
  const PetscInt *supp;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetPointVertices(fs->dm, f, &nv, pv, xc));
  PetscCheck(nv == 3 || nv == 4, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "mesh %s: boundary face with %" PetscInt_FMT " vertices", fs->mesh_file, nv);
  PetscCall(DMPlexGetSupportSize(fs->dm, f, &ssize));
  PetscCall(DMPlexGetSupport(fs->dm, f, &supp));
  PetscCheck(ssize == 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "mesh %s: a face of a boundary group is not on the boundary (it has %" PetscInt_FMT " cells)", fs->mesh_file, ssize);
  PetscCall(FsiMeshGetPointVertices(fs->dm, supp[0], &ncv, cv, xc));
  for (PetscInt a = 0; a < nv; a++) {
    verts[a] = pv[a] - fs->vStart;
    for (PetscInt d = 0; d < 3; d++) {
      x[a][d] = X[3 * verts[a] + d];
      fc[d] += x[a][d] / nv;
    }
  }
  for (PetscInt a = 0; a < ncv; a++)
    for (PetscInt d = 0; d < 3; d++) cc[d] += X[3 * (cv[a] - fs->vStart) + d] / ncv;
  FaceWeights(nv, (const PetscReal(*)[3])x, wn, wa);
  for (PetscInt a = 0; a < nv; a++)
    for (PetscInt d = 0; d < 3; d++) tot[d] += wn[a][d];
  for (PetscInt d = 0; d < 3; d++) fc[d] -= cc[d];
  if (Dot(tot, fc) < 0)
    for (PetscInt a = 0; a < nv; a++)
      for (PetscInt d = 0; d < 3; d++) wn[a][d] = -wn[a][d];
  *nfv = nv;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Sum per-vertex values (ncomp per local vertex) over the ranks that share a vertex, so that every
   copy holds the total. */
PetscErrorCode FluidVertexSum(FluidSolver fs, PetscInt ncomp, PetscReal values[])
{
  PetscSF    sf;
  PetscInt   pStart, pEnd;
  PetscReal *root, *leaf;

  PetscFunctionBeginUser;
  if (fs->size == 1) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(DMGetPointSF(fs->dm, &sf));
  PetscCall(DMPlexGetChart(fs->dm, &pStart, &pEnd));
  PetscCall(PetscCalloc2(pEnd - pStart, &root, pEnd - pStart, &leaf));
  for (PetscInt c = 0; c < ncomp; c++) {
    for (PetscInt p = 0; p < pEnd - pStart; p++) root[p] = leaf[p] = 0;
    for (PetscInt v = 0; v < fs->nv; v++) root[fs->vStart + v - pStart] = leaf[fs->vStart + v - pStart] = values[ncomp * v + c];
    PetscCall(PetscSFReduceBegin(sf, MPIU_REAL, leaf, root, MPI_SUM));
    PetscCall(PetscSFReduceEnd(sf, MPIU_REAL, leaf, root, MPI_SUM));
    PetscCall(PetscSFBcastBegin(sf, MPIU_REAL, root, leaf, MPI_REPLACE));
    PetscCall(PetscSFBcastEnd(sf, MPIU_REAL, root, leaf, MPI_REPLACE));
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscInt  p     = fs->vStart + v - pStart;
      PetscBool owned = fs->owned[v];
      values[ncomp * v + c] = owned ? root[p] : leaf[p];
    }
  }
  PetscCall(PetscFree2(root, leaf));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Marks (flag, 1 per local vertex) the vertices of a group's faces on every rank that shares them. */
static PetscErrorCode FluidMarkGroup(FluidSolver fs, const char group[], PetscReal mark[])
{
  PetscInt nfaces, *faces;

  PetscFunctionBeginUser;
  for (PetscInt v = 0; v < fs->nv; v++) mark[v] = 0;
  PetscCall(FsiMeshGetGroupFaces(fs->dm, group, &nfaces, &faces));
  for (PetscInt i = 0; i < nfaces; i++) {
    PetscInt  nv, pv[FSI_MESH_MAX_CELL_VERTICES];
    PetscReal xc[3 * FSI_MESH_MAX_CELL_VERTICES];
    PetscCall(FsiMeshGetPointVertices(fs->dm, faces[i], &nv, pv, xc));
    for (PetscInt a = 0; a < nv; a++) mark[pv[a] - fs->vStart] = 1;
  }
  PetscCall(PetscFree(faces));
  PetscCall(FluidVertexSum(fs, 1, mark));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Assembled per-vertex face weights of a group at positions X: wn (3 per vertex) and wa (1), summed
   over ranks. Any of wn, wa may be NULL. */
PetscErrorCode FluidGroupWeights(FluidSolver fs, const char group[], const PetscReal X[], PetscReal wn[], PetscReal wa[])
{
  PetscInt   nfaces, *faces;
  PetscReal *w;

  PetscFunctionBeginUser;
  PetscCall(PetscCalloc1(4 * fs->nv, &w));
  PetscCall(FsiMeshGetGroupFaces(fs->dm, group, &nfaces, &faces));
  for (PetscInt i = 0; i < nfaces; i++) {
    PetscInt  nfv = 0, verts[4];
    PetscReal fwn[4][3], fwa[4];
    PetscCall(FluidFaceWeights(fs, faces[i], X, &nfv, verts, fwn, fwa));
    for (PetscInt a = 0; a < nfv; a++) {
      for (PetscInt d = 0; d < 3; d++) w[4 * verts[a] + d] += fwn[a][d];
      w[4 * verts[a] + 3] += fwa[a];
    }
  }
  PetscCall(PetscFree(faces));
  PetscCall(FluidVertexSum(fs, 4, w));
  for (PetscInt v = 0; v < fs->nv; v++) {
    if (wn)
      for (PetscInt d = 0; d < 3; d++) wn[3 * v + d] = w[4 * v + d];
    if (wa) wa[v] = w[4 * v + 3];
  }
  PetscCall(PetscFree(w));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* A global vector with per-vertex 3-vectors put at the velocity slots of level `level` (0, 1), times
   scale[level]; owned vertices only (the values are already summed over ranks). */
static PetscErrorCode FluidSetVelocitySlots(FluidSolver fs, const PetscReal wn[], const PetscReal scale[2], Vec V)
{
  PetscScalar *v;

  PetscFunctionBeginUser;
  PetscCall(VecSet(V, 0));
  PetscCall(VecGetArray(V, &v));
  for (PetscInt i = 0; i < fs->nv; i++) {
    if (!fs->owned[i]) continue;
    for (PetscInt l = 0; l < 2; l++)
      for (PetscInt d = 0; d < 3; d++) v[fs->row[i] + 4 * l + d] = scale[l] * wn[3 * i + d];
  }
  PetscCall(VecRestoreArray(V, &v));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ inflow profile */
/* The inflow's smooth start from rest, at time t since the ramp's origin (fs->ramp_origin). */
static PetscReal FluidRamp(FluidSolver fs, PetscReal t)
{
  if (fs->inlet.ramp_time <= 0 || t >= fs->inlet.ramp_time) return 1;
  if (t <= 0) return 0;
  return (1 - PetscCosReal(PETSC_PI * t / fs->inlet.ramp_time)) / 2;
}

/* Q(t) of the inlet, m^3/s, without ramp (physical time). */
static PetscErrorCode FluidInletFlowRate(FluidSolver fs, PetscReal t, PetscReal *q)
{
  PetscReal s = 1;

  PetscFunctionBeginUser;
  if (fs->inlet.have_waveform) PetscCall(FsiWaveformEval(&fs->inlet.wave, t, &s));
  *q = fs->inlet.q_mean * s;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The analytic axial velocity of the inflow profile at radius r, time t (physical), unscaled,
   ramp included. uhat: the vertex's Womersley profile (or NULL to compute it). */
PetscErrorCode FluidProfileVelocity(FluidSolver fs, PetscReal r, const PetscComplex uhat[], PetscReal t, PetscReal *u)
{
  FluidInlet *in = &fs->inlet;
  PetscReal   q = 0, R = in->radius, s = PetscMin(r / R, 1.0);

  PetscFunctionBeginUser;
  switch (in->profile) {
  case FLUID_INLET_PLUG:
    PetscCall(FluidInletFlowRate(fs, t, &q));
    *u = q / (PETSC_PI * R * R);
    break;
  case FLUID_INLET_PARABOLIC:
    PetscCall(FluidInletFlowRate(fs, t, &q));
    *u = 2 * q / (PETSC_PI * R * R) * (1 - s * s);
    break;
  case FLUID_INLET_WOMERSLEY:
    if (uhat) PetscCall(FsiWomersleyProfileEval(&in->wom, uhat, t, u));
    else PetscCall(FsiWomersleyVelocity(&in->wom, PetscMin(r, R), t, u));
    break;
  case FLUID_INLET_TRACTION:
    *u = 0;
    break;
  }
  *u *= FluidRamp(fs, t - fs->ramp_origin);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Radius and axial distance (from the inlet centre, along the inflow direction) of a point. */
void FluidPipeCoordinates(FluidSolver fs, const PetscReal x[3], PetscReal *r, PetscReal *s)
{
  PetscReal d[3], e[3], a, r2 = 0;
  for (PetscInt k = 0; k < 3; k++) {
    d[k] = x[k] - fs->inlet.centre[k];
    e[k] = -fs->inlet.normal[k];
  }
  a = Dot(d, e);
  for (PetscInt k = 0; k < 3; k++) r2 += PetscSqr(d[k] - a * e[k]);
  *r = PetscSqrtReal(r2);
  *s = a;
}

/* Inflow velocity at local vertex v, time t (physical): -normal * u * flux_scale. */
static PetscErrorCode FluidInletVelocity(FluidSolver fs, PetscInt v, PetscReal t, PetscReal u[3])
{
  PetscReal r, s, w;

  PetscFunctionBeginUser;
  FluidPipeCoordinates(fs, &fs->X0[3 * v], &r, &s);
  PetscCall(FluidProfileVelocity(fs, r, fs->inlet.uhat ? &fs->inlet.uhat[v * (fs->inlet.wom.nmodes + 1)] : NULL, t, &w));
  for (PetscInt d = 0; d < 3; d++) u[d] = -fs->inlet.normal[d] * w * fs->inlet.flux_scale;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ options */
/* The keys given under this outlet's prefix that it did not read (a misspelt one): one error line.
   Keys of another outlet whose name begins with this one's and "_" (outlet, outlet_2) are that
   outlet's, not yet read. */
static PetscErrorCode FluidOutletUnknownKeys(FluidSolver fs, FluidOutlet *o, const char prefix[])
{
  PetscInt n;
  char   **names, **values, bad[512] = "";

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  for (PetscInt i = 0; i < n; i++) {
    PetscBool other = PETSC_FALSE;
    if (strncmp(names[i], prefix, strlen(prefix))) continue;
    for (PetscInt k = 0; k < fs->noutlets; k++) {
      size_t l = strlen(fs->outlet[k].name);
      if (&fs->outlet[k] != o && l > strlen(o->name) && !strncmp(names[i] + 6, fs->outlet[k].name, l) && names[i][6 + l] == '_') other = PETSC_TRUE; /* after "fluid_" */
    }
    if (!other && !bad[0]) PetscCall(PetscSNPrintf(bad, sizeof bad, "%s", names[i]));
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscCheck(!bad[0], fs->comm, PETSC_ERR_USER_INPUT, "unknown key %s %s: outlet %s takes model, resistance, capacitance, proximal_resistance, distal_resistance, distal_pressure, initial_pressure, scheme",
             bad, FsiOptionOrigin(bad), o->name);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* the keys read under an outlet's prefix fluid_<name>_, below (for FsiAddKeyPrefix) */
static const char *const FluidOutletKeys[] = {"model", "resistance", "capacitance", "proximal_resistance", "distal_resistance",
                                              "distal_pressure", "initial_pressure", "scheme", NULL};

static PetscErrorCode FluidOutletSetFromOptions(FluidSolver fs, FluidOutlet *o)
{
  char      prefix[128], key[160], model_key[160];
  PetscReal r = 0, c = 0, rp = 0, rd = 0, pd = 0, p0 = PETSC_MIN_REAL;
  PetscBool set;
  FsiWindkesselScheme scheme = FSI_WINDKESSEL_TRAPEZOIDAL;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(prefix, sizeof prefix, "fluid_%s_", o->name));
  PetscCall(FsiAddKeyPrefix(prefix, FluidOutletKeys)); /* a misspelt outlet key gets a "did you mean" too */
  o->model = FLUID_OUTLET_TRACTION;
  PetscOptionsBegin(fs->comm, prefix, "Outlet", NULL);
  PetscCall(PetscOptionsEnum("-model", "Outlet model", NULL, FluidOutletModels, (PetscEnum)o->model, (PetscEnum *)&o->model, NULL));
  PetscCall(PetscOptionsReal("-resistance", "RC: resistance R (Pa s/m^3)", NULL, r, &r, NULL));
  PetscCall(PetscOptionsReal("-capacitance", "RC/RCR: compliance C (m^3/Pa)", NULL, c, &c, NULL));
  PetscCall(PetscOptionsReal("-proximal_resistance", "RCR: R_p (Pa s/m^3)", NULL, rp, &rp, NULL));
  PetscCall(PetscOptionsReal("-distal_resistance", "RCR: R_d (Pa s/m^3)", NULL, rd, &rd, NULL));
  PetscCall(PetscOptionsReal("-distal_pressure", "RC/RCR: p_d (Pa)", NULL, pd, &pd, NULL));
  PetscCall(PetscOptionsReal("-initial_pressure", "RC/RCR: outlet pressure at t = 0 (Pa; default p_d)", NULL, p0, &p0, &set));
  PetscCall(PetscOptionsEnum("-scheme", "Windkessel time scheme", NULL, FsiWindkesselSchemes, (PetscEnum)scheme, (PetscEnum *)&scheme, NULL));
  PetscOptionsEnd();
  PetscCall(PetscSNPrintf(key, sizeof key, "-%s", prefix));
  PetscCall(PetscSNPrintf(model_key, sizeof model_key, "%smodel", prefix));
  if (o->model != FLUID_OUTLET_TRACTION) { /* a value missing or wrong: a misspelt key first, then the value, in the case's terms */
    const char *need[3]   = {"capacitance", o->model == FLUID_OUTLET_RC ? "resistance" : "distal_resistance", "proximal_resistance"};
    PetscReal   values[3] = {c, o->model == FLUID_OUTLET_RC ? r : rd, rp};
    for (int k = 0; k < (o->model == FLUID_OUTLET_RC ? 2 : 3); k++) {
      char name[200];
      if (values[k] > 0 && !PetscIsInfOrNanReal(values[k])) continue;
      if (k == 2 && values[k] == 0) continue; /* R_p = 0: an RCR outlet that is an RC one */
      PetscCall(FluidOutletUnknownKeys(fs, o, prefix));
      PetscCall(PetscSNPrintf(name, sizeof name, "%s%s", prefix, need[k]));
      SETERRQ(fs->comm, PETSC_ERR_USER_INPUT, "%s = %g %s: must be %s (an %s outlet takes %s)", name, (double)values[k], FsiOptionOrigin(name),
              k == 2 ? "0 or positive" : "positive", o->model == FLUID_OUTLET_RC ? "RC" : "RCR",
              o->model == FLUID_OUTLET_RC ? "resistance and capacitance" : "proximal_resistance, distal_resistance and capacitance");
    }
  }
  if (o->model == FLUID_OUTLET_RC) {
    PetscCheck(rp == 0 && rd == 0, fs->comm, PETSC_ERR_USER_INPUT, "%smodel = rc %s: give resistance and capacitance (proximal/distal_resistance are for rcr)", key + 1, FsiOptionOrigin(model_key));
    PetscCall(FsiWindkesselSetUp(FSI_WINDKESSEL_RC, 0, c, r, pd, scheme, key, &o->wk));
  } else if (o->model == FLUID_OUTLET_RCR) {
    PetscCheck(r == 0, fs->comm, PETSC_ERR_USER_INPUT, "%smodel = rcr %s: give proximal_resistance, distal_resistance and capacitance (resistance is for rc)", key + 1, FsiOptionOrigin(model_key));
    PetscCall(FsiWindkesselSetUp(FSI_WINDKESSEL_RCR, rp, c, rd, pd, scheme, key, &o->wk));
  }
  if (o->model != FLUID_OUTLET_TRACTION) {
    PetscCall(FsiWindkesselStateSetPressure(&o->wk, 0, set ? p0 : pd, &o->state_n));
    PetscCall(FsiWindkesselPressure(&o->wk, &o->state_n, &o->p_n));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverCreate(MPI_Comm comm, FluidSolver *fs)
{
  PetscFunctionBeginUser;
  PetscCall(PetscNew(fs));
  (*fs)->comm = comm;
  PetscCallMPI(MPI_Comm_rank(comm, &(*fs)->rank));
  PetscCallMPI(MPI_Comm_size(comm, &(*fs)->size));
  PetscCall(PetscLogEventRegister("FluidResidual", DM_CLASSID, &(*fs)->ev_residual));
  PetscCall(PetscLogEventRegister("FluidJacobian", DM_CLASSID, &(*fs)->ev_jacobian));
  PetscCall(PetscLogEventRegister("FluidSolve", DM_CLASSID, &(*fs)->ev_solve));
  PetscCall(PetscLogEventRegister("FluidPost", DM_CLASSID, &(*fs)->ev_post));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverSetFromOptions(FluidSolver fs)
{
  char        mesh[PETSC_MAX_PATH_LEN] = "", wave[PETSC_MAX_PATH_LEN] = "", samples[PETSC_MAX_PATH_LEN] = "", *outlets[FLUID_MAX_OUTLETS + 1];
  PetscInt    noutlets = FLUID_MAX_OUTLETS + 1; /* one more than allowed: PETSc stops reading at the array's size without a word */
  PetscBool   set, wave_set, samples_set, flow_set = PETSC_FALSE;
  const char *cf = FsiCaseFile() ? FsiCaseFile() : "the options";
  FluidInlet *in = &fs->inlet;

  PetscFunctionBeginUser;
  fs->rho = 1000;
  fs->mu  = 4e-3;
  fs->freeze_tau = PETSC_FALSE;
  fs->viscous_reconstruction = FLUID_VISCOUS_NONE;
  fs->wss_method             = FLUID_WSS_AUTO;
  fs->predictor              = FLUID_PREDICTOR_QUADRATIC;
  fs->block_pc_keep          = PETSC_TRUE;
  fs->block_jacobian_keep    = PETSC_TRUE;
  fs->slab_jacobian_keep     = PETSC_FALSE;
  fs->backflow_beta          = 0.2; /* fluid/README.md: a departure from the seed's outlets, none at its Re */
  fs->keep_failed_slab       = PETSC_MIN_INT / 2;
  fs->lsic = PETSC_FALSE;
  PetscCall(PetscStrncpy(fs->inlet_group, "inlet", sizeof fs->inlet_group));
  PetscCall(PetscStrncpy(fs->wall_group, "wall", sizeof fs->wall_group));
  PetscCall(PetscStrncpy(fs->mat_type, MATBAIJ, sizeof fs->mat_type));
  in->profile   = FLUID_INLET_PARABOLIC;
  in->nmodes    = PETSC_DETERMINE;
  in->scale_flux = PETSC_TRUE;
  fs->initial   = FLUID_INITIAL_ZERO;
  fs->verify    = FLUID_VERIFY_NONE;
  fs->motion    = FLUID_MOTION_NONE;
  fs->verify_margin = -1;
  in->radius    = 0;
  PetscOptionsBegin(fs->comm, "fluid_", "fsi-fluid", NULL);
  PetscCall(PetscOptionsString("-mesh", "Gmsh mesh file", NULL, mesh, mesh, sizeof mesh, &set));
  PetscCheck(set && mesh[0], fs->comm, PETSC_ERR_USER_INPUT, "no fluid mesh: key fluid: {mesh: FILE} missing in %s%s", cf, FsiMissingKeyHint("fluid_mesh"));
  PetscCall(PetscOptionsReal("-density", "rho (kg/m^3)", NULL, fs->rho, &fs->rho, NULL));
  PetscCall(PetscOptionsReal("-viscosity", "dynamic viscosity mu (Pa s)", NULL, fs->mu, &fs->mu, NULL));
  PetscCall(PetscOptionsBool("-lsic", "add the LSIC term", NULL, fs->lsic, &fs->lsic, NULL));
  PetscCall(PetscOptionsBool("-freeze_tau", "Jacobian with frozen stabilisation parameters (Newton-like)", NULL, fs->freeze_tau, &fs->freeze_tau, NULL));
  PetscCall(PetscOptionsEnum("-wss_method", "WSS: auto (flux on hexahedra, gradient on tetrahedra), flux (consistent-flux traction), gradient (recovered wall gradient)", NULL, FluidWssMethods, (PetscEnum)fs->wss_method, (PetscEnum *)&fs->wss_method, NULL));
  PetscCall(PetscOptionsEnum("-predictor", "Newton's initial guess on a new slab: quadratic (through the last three slab-end values, default), linear (the previous slab's slope) or constant (u_n^- on both levels)", NULL, FluidPredictors, (PetscEnum)fs->predictor, (PetscEnum *)&fs->predictor, NULL));
  PetscCall(PetscOptionsBool("-block_pc_keep", "a block iteration's second and later solves of a slab keep the preconditioner and its matrix of the first solve's last Newton step (the Jacobian itself stays exact)", NULL, fs->block_pc_keep, &fs->block_pc_keep, NULL));
  PetscCall(PetscOptionsBool("-block_jacobian_keep", "the first Newton step of a block iteration's second and later solves of a slab takes the Jacobian of the solve before (a chord step; later Newton steps assemble it)", NULL, fs->block_jacobian_keep, &fs->block_jacobian_keep, NULL));
  PetscCall(PetscOptionsReal("-backflow_beta", "outlet backflow stabilisation: the traction beta rho (u.n)_- u on the outlets where the flow enters (0: off, the seed's outlets)", NULL, fs->backflow_beta, &fs->backflow_beta, NULL));
  PetscCheck(fs->backflow_beta >= 0, fs->comm, PETSC_ERR_USER_INPUT, "fluid_backflow_beta = %g in %s: must be 0 (off) or positive", (double)fs->backflow_beta, FsiCaseFile() ? FsiCaseFile() : "the options");
  PetscCall(PetscOptionsBool("-slab_jacobian_keep", "the first Newton step of a slab's first solve takes the Jacobian and preconditioner of the slab before (a chord step; later Newton steps assemble it)", NULL, fs->slab_jacobian_keep, &fs->slab_jacobian_keep, NULL));
  PetscCall(PetscOptionsEnum("-viscous_reconstruction", "viscous term of the SUPG/PSPG strong residual: none (seed eq. 7), projection (L2-projected gradient), analytic (straight-pipe diagnostic)", NULL, FluidViscousReconstructions, (PetscEnum)fs->viscous_reconstruction, (PetscEnum *)&fs->viscous_reconstruction, NULL));
  {
    PetscInt ls = FLUID_LINEAR_SOLVER_AMG;
    PetscCall(PetscOptionsEList("-linear_solver", "preconditioner set: amg (PCGAMG on the coupled system, default) or asm (ASM/ILU(0))", NULL, FluidLinearSolvers, 2, FluidLinearSolvers[ls], &ls, NULL));
  }
  PetscCall(PetscOptionsString("-mat_type", "matrix type (baij, aij)", NULL, fs->mat_type, fs->mat_type, sizeof fs->mat_type, NULL));
  PetscCall(PetscOptionsString("-inlet_group", "physical group of the inlet", NULL, fs->inlet_group, fs->inlet_group, sizeof fs->inlet_group, NULL));
  PetscCall(PetscOptionsString("-wall_group", "physical group of the wall", NULL, fs->wall_group, fs->wall_group, sizeof fs->wall_group, NULL));
  PetscCall(PetscOptionsStringArray("-outlets", "physical groups of the outlets, comma-separated", NULL, outlets, &noutlets, &set));
  if (!set) {
    PetscCall(PetscStrallocpy("outlet", &outlets[0]));
    noutlets = 1;
  }
  PetscCall(PetscOptionsEnum("-inlet_type", "inflow profile (plug, parabolic, womersley) or a prescribed pressure (traction)", NULL, FluidInletProfiles, (PetscEnum)in->profile, (PetscEnum *)&in->profile, NULL));
  if (in->profile == FLUID_INLET_TRACTION) {
    PetscCall(PetscOptionsReal("-inlet_pressure", "traction inlet: pressure p (Pa), traction -p n", NULL, in->pressure, &in->pressure, &set));
    PetscCheck(set, fs->comm, PETSC_ERR_USER_INPUT, "fluid_inlet_type = traction in %s needs fluid: {inlet: {pressure: P}} (Pa)", cf);
    PetscCall(PetscOptionsReal("-inlet_pressure_duration", "traction inlet: the pressure acts for physical times below this (s); <= 0: always", NULL, in->pressure_duration, &in->pressure_duration, NULL));
  } else {
    PetscCall(PetscOptionsReal("-inlet_flow", "mean flow rate Q_mean (m^3/s)", NULL, in->q_mean, &in->q_mean, &flow_set));
  }
  PetscCall(PetscOptionsString("-inlet_waveform_file", "normalised Fourier waveform q(t)", NULL, wave, wave, sizeof wave, &wave_set));
  PetscCall(PetscOptionsString("-inlet_samples_file", "flow samples 't Q' of one cycle, fitted by a Fourier series", NULL, samples, samples, sizeof samples, &samples_set));
  /* an empty value unsets the key: -fluid_inlet_waveform_file '' -fluid_inlet_samples_file FLOW.csv swaps a case's inflow */
  if (wave_set && !wave[0]) wave_set = PETSC_FALSE;
  if (samples_set && !samples[0]) samples_set = PETSC_FALSE;
  PetscCheck(in->profile == FLUID_INLET_TRACTION || flow_set || samples_set, fs->comm, PETSC_ERR_USER_INPUT,
             "no inflow: key fluid: {inlet: {flow: Q_MEAN}} (m^3/s) missing in %s (or the flow's samples: {inlet: {samples_file: FILE}})%s", cf,
             FsiMissingKeyHint("fluid_inlet_flow"));
  PetscCheck(!wave_set || !samples_set, fs->comm, PETSC_ERR_USER_INPUT,
             "fluid: {inlet: {waveform_file, samples_file}} in %s: give one of them (a Fourier series or the samples of one cycle)", cf);
  PetscCall(PetscOptionsInt("-inlet_modes", "Fourier modes of the waveform to keep (default all)", NULL, in->nmodes, &in->nmodes, NULL));
  PetscCall(PetscOptionsReal("-inlet_period", "period T (s), overrides the file's", NULL, in->period, &in->period, NULL));
  PetscCall(PetscOptionsReal("-inlet_radius", "radius R of the inlet (m; default from the mesh)", NULL, in->radius, &in->radius, NULL));
  PetscCall(PetscOptionsReal("-inlet_ramp_time", "smooth start of the inflow over this time (s)", NULL, in->ramp_time, &in->ramp_time, NULL));
  PetscCall(PetscOptionsBool("-inlet_scale_flux", "scale the nodal profile so that the discrete inflow is Q", NULL, in->scale_flux, &in->scale_flux, NULL));
  PetscCall(PetscOptionsEnum("-initial", "initial velocity", NULL, FluidInitials, (PetscEnum)fs->initial, (PetscEnum *)&fs->initial, NULL));
  PetscCall(PetscOptionsString("-initial_file", "initial: file: the state file (fluid-state.h5) of an earlier run on this mesh", NULL, fs->initial_file, fs->initial_file, sizeof fs->initial_file, &set));
  if (set) { /* relative to the case file's folder, like every path in it */
    char given[PETSC_MAX_PATH_LEN];
    PetscCall(PetscStrncpy(given, fs->initial_file, sizeof given));
    PetscCall(FsiResolvePath(given, fs->initial_file, sizeof fs->initial_file));
  }
  {
    char state[PETSC_MAX_PATH_LEN];
    PetscCall(FsiGetContinueState(FSI_ROLE_FLUID, state, sizeof state, &fs->continued));
    if (fs->continued) { /* continue_from DIR: the flow of DIR's fluid-state.h5, on its clock */
      if (fs->initial == FLUID_INITIAL_FILE && fs->initial_file[0]) /* the command line the run before was started with */
        PetscCall(PetscPrintf(fs->comm, "fsi-fluid: continue_from: the flow of %s, not fluid_initial_file %s\n", state, fs->initial_file));
      fs->initial = FLUID_INITIAL_FILE;
      PetscCall(PetscStrncpy(fs->initial_file, state, sizeof fs->initial_file));
    }
  }
  PetscCall(PetscOptionsReal("-start_time", "physical time of step 0 (s; initial: file: default the file's time)", NULL, fs->start_time, &fs->start_time, &fs->start_time_set));
  PetscCheck(!fs->continued || !fs->start_time_set, fs->comm, PETSC_ERR_USER_INPUT,
             "fluid_start_time is given %s together with continue_from: a continued run starts at the time of its state files; drop fluid_start_time",
             FsiOptionOrigin("fluid_start_time"));
  PetscCall(PetscOptionsEnum("-verify", "compare with an analytic solution", NULL, FluidVerifyModes, (PetscEnum)fs->verify, (PetscEnum *)&fs->verify, NULL));
  PetscCall(PetscOptionsReal("-verify_margin", "verification: distance from inlet and outlet left out (m)", NULL, fs->verify_margin, &fs->verify_margin, NULL));
  PetscCall(PetscOptionsReal("-verify_start", "verification: errors counted from this physical time (s)", NULL, fs->verify_start, &fs->verify_start, NULL));
  PetscCall(PetscOptionsEnum("-motion", "prescribed mesh motion (rigid and prescribed scenes)", NULL, FluidMotions, (PetscEnum)fs->motion, (PetscEnum *)&fs->motion, NULL));
  PetscCall(PetscOptionsReal("-motion_amplitude", "prescribed motion: amplitude (m)", NULL, fs->motion_amplitude, &fs->motion_amplitude, NULL));
  PetscCall(PetscOptionsReal("-motion_period", "prescribed motion: period (s)", NULL, fs->motion_period, &fs->motion_period, NULL));
  {
    PetscInt  n = 4; /* room for a fourth value, so that one is an error */
    PetscReal w[4];
    for (PetscInt d = 0; d < 3; d++) w[d] = fs->wall_velocity[d];
    PetscCall(PetscOptionsRealArray("-wall_velocity", "velocity added to the mesh velocity on the wall nodes: ux,uy,uz (m/s)", NULL, w, &n, &set));
    if (set && n == 3)
      for (PetscInt d = 0; d < 3; d++) fs->wall_velocity[d] = w[d];
    PetscCheck(!set || n == 3, fs->comm, PETSC_ERR_USER_INPUT, "fluid_wall_velocity in %s: three components ux,uy,uz (m/s), got %" PetscInt_FMT, cf, n);
  }
  PetscOptionsEnd();
  PetscCheck(fs->verify != FLUID_VERIFY_UNIFORM || fs->wall_velocity[0] != 0 || fs->wall_velocity[1] != 0 || fs->wall_velocity[2] != 0, fs->comm, PETSC_ERR_USER_INPUT,
             "fluid_verify = uniform in %s needs the uniform velocity as fluid_wall_velocity (ux,uy,uz, m/s)", cf);
  /* at set-up, not at the first accepted slab (fluidpost.c checks it again there) */
  PetscCheck(fs->verify != FLUID_VERIFY_PIPE || in->profile == FLUID_INLET_PARABOLIC || in->profile == FLUID_INLET_WOMERSLEY, fs->comm, PETSC_ERR_USER_INPUT,
             "fluid_verify = pipe in %s needs fluid_inlet_type parabolic or womersley (the analytic pipe flows), not %s", cf, FluidInletProfiles[in->profile]);
  PetscCheck(fs->initial != FLUID_INITIAL_FILE || fs->initial_file[0], fs->comm, PETSC_ERR_USER_INPUT, "fluid_initial = file in %s needs fluid: {initial_file: FILE} (the fluid-state.h5 of an earlier run on this mesh)", cf);
  PetscCheck(fs->rho > 0, fs->comm, PETSC_ERR_USER_INPUT, "fluid_density = %g in %s: must be positive", (double)fs->rho, cf);
  PetscCheck(fs->mu > 0, fs->comm, PETSC_ERR_USER_INPUT, "fluid_viscosity = %g in %s: must be positive (dynamic viscosity, Pa s)", (double)fs->mu, cf);
  PetscCheck(in->q_mean == in->q_mean, fs->comm, PETSC_ERR_USER_INPUT, "fluid_inlet_flow in %s is not a number", cf);
  PetscCheck(in->radius >= 0, fs->comm, PETSC_ERR_USER_INPUT, "fluid_inlet_radius = %g in %s: must be positive", (double)in->radius, cf);
  PetscCheck(in->profile != FLUID_INLET_WOMERSLEY || wave_set || samples_set, fs->comm, PETSC_ERR_USER_INPUT, "fluid_inlet_type = womersley in %s needs fluid: {inlet: {waveform_file: FILE}} (or samples_file: FILE)", cf);
  PetscCheck(in->profile != FLUID_INLET_TRACTION || !samples_set, fs->comm, PETSC_ERR_USER_INPUT, "fluid_inlet_type = traction in %s: samples_file is a flow's, the traction inlet takes pressure and pressure_duration", cf);
  PetscCheck(noutlets <= FLUID_MAX_OUTLETS, fs->comm, PETSC_ERR_USER_INPUT, "fluid_outlets in %s: at most %d outlets, %s", cf, FLUID_MAX_OUTLETS,
             noutlets > FLUID_MAX_OUTLETS ? "more given" : "");
  PetscCall(FsiResolvePath(mesh, fs->mesh_file, sizeof fs->mesh_file));
  if (wave_set) {
    char path[PETSC_MAX_PATH_LEN];
    PetscCall(FsiResolvePath(wave, path, sizeof path));
    PetscCall(FsiWaveformLoad(fs->comm, path, in->nmodes, in->period, &in->wave));
    in->have_waveform = PETSC_TRUE;
  }
  if (samples_set) {
    char path[PETSC_MAX_PATH_LEN], note[256] = "";
    FsiWaveformFit *fit = &in->fit;
    PetscCall(FsiResolvePath(samples, path, sizeof path));
    PetscCall(FsiWaveformLoadSamples(fs->comm, path, in->nmodes, in->period, &in->wave, fit));
    if (in->nmodes == PETSC_DETERMINE) { /* the default, the most the spacing supports, also within what the time steps resolve */
      PetscReal dt;
      PetscBool dt_set;
      PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_dt", &dt, &dt_set));
      if (dt_set && dt > 0 && in->wave.nmodes > (PetscInt)(in->wave.period / (2 * dt))) {
        PetscCall(FsiWaveformLoadSamples(fs->comm, path, (PetscInt)(in->wave.period / (2 * dt)), in->period, &in->wave, fit));
        PetscCall(PetscSNPrintf(note, sizeof note, "; capped at T / (2 dt), the shortest period the time steps resolve"));
      } else if (in->wave.nmodes == fit->max_modes)
        PetscCall(PetscSNPrintf(note, sizeof note, "; as many as the spacing supports, so the series follows the samples' noise too: give fewer modes to smooth a noisy curve"));
    }
    PetscCheck(flow_set || fit->have_unit, fs->comm, PETSC_ERR_USER_INPUT,
               "samples file %s declares no flow unit: add a comment '# flow unit: mL/s' (or m^3/s, L/s, cm^3/s, L/min, mL/min), or give the mean as fluid: {inlet: {flow: Q_MEAN}} in %s",
               samples, cf);
    PetscCheck(flow_set || fit->q_mean > 0, fs->comm, PETSC_ERR_USER_INPUT,
               "samples file %s: the mean flow is negative (%g m^3/s), out of the inlet: flip the samples' sign (through-plane MRI flow takes the sign of the slice's normal) or give the mean as fluid: {inlet: {flow: Q_MEAN}} in %s",
               samples, (double)fit->q_mean, cf);
    in->have_waveform = in->have_fit = PETSC_TRUE;
    if (!flow_set) in->q_mean = fit->q_mean;
    PetscCall(PetscPrintf(fs->comm, "%s: inflow from %" PetscInt_FMT " samples of %s: %" PetscInt_FMT " Fourier modes (the spacing supports %" PetscInt_FMT "%s), period %g s, mean %.4e m^3/s%s; the samples lie within %.2g%% of the mean flow from the series (RMS %.2g%%, the largest at t = %.4f s)\n",
                          FsiGetName(), fit->nsamples, samples, in->wave.nmodes, fit->max_modes, note, (double)in->wave.period, (double)in->q_mean,
                          flow_set ? " (the case's flow: the samples give the shape)" : "", (double)(100 * fit->max_dev), (double)(100 * fit->rms_dev), (double)fit->t_max_dev));
    if (fit->header_line) PetscCall(PetscInfo(NULL, "samples file %s: line %" PetscInt_FMT " read as a header (no numbers in it)\n", samples, fit->header_line));
  }
  fs->noutlets = noutlets;
  for (PetscInt i = 0; i < noutlets; i++) { /* all the names first: FluidOutletUnknownKeys tells the outlets' keys apart */
    PetscCall(PetscStrncpy(fs->outlet[i].name, outlets[i], sizeof fs->outlet[i].name));
    PetscCall(PetscFree(outlets[i]));
  }
  for (PetscInt i = 0; i < noutlets; i++) PetscCall(FluidOutletSetFromOptions(fs, &fs->outlet[i]));
  fs->ctx.rho                    = fs->rho;
  fs->ctx.mu                     = fs->mu;
  fs->ctx.include_lsic           = fs->lsic ? 1 : 0;
  fs->ctx.freeze_tau_in_jacobian = fs->freeze_tau ? 1 : 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ assembly */
static PetscErrorCode FluidKernelCheck(FluidSolver fs, int code, PetscInt cell)
{
  PetscFunctionBeginUser;
  if (code) {
    const PetscInt *cg;
    PetscCall(FsiMeshGetCellGlobalIds(fs->dm, &cg));
    SETERRQ(PETSC_COMM_SELF, code == ST_ERR_INVERTED ? PETSC_ERR_USER_INPUT : PETSC_ERR_ARG_WRONG, "mesh %s, cell %" PetscInt_FMT " (0-based, file order), step %" PetscInt_FMT ": %s", fs->mesh_file, cg[cell], fs->step, StErrorString(code));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The element's positions, unknowns, previous-slab velocity and (if gp) projected gradients gpe (18 per
   node, from FluidViscousProjection's 20 per vertex). */
static void FluidGather(FluidSolver fs, PetscInt c, const PetscScalar *u, const PetscScalar *up, const PetscReal *gp, PetscReal xn[][3], PetscReal xn1[][3], PetscReal Ue[], PetscReal upe[], PetscReal gpe[])
{
  const PetscInt *cv = &fs->conn[fs->nen * c];
  for (PetscInt a = 0; a < fs->nen; a++) {
    PetscInt v = cv[a];
    for (PetscInt d = 0; d < 3; d++) {
      xn[a][d]  = fs->Xn[3 * v + d];
      xn1[a][d] = fs->Xn1[3 * v + d];
    }
    if (u)
      for (PetscInt i = 0; i < 8; i++) Ue[8 * a + i] = PetscRealPart(u[8 * v + i]);
    if (up)
      for (PetscInt d = 0; d < 3; d++) upe[3 * a + d] = PetscRealPart(up[8 * v + 4 + d]);
    if (gp)
      for (PetscInt k = 0; k < 18; k++) gpe[18 * a + k] = gp[20 * v + k];
  }
}

/* Outlet backflow stabilisation (Esmaily Moghadam et al., Comput. Mech. 48 (2011) 277): the traction
   beta rho (u.n)_- u on the outlets, (u.n)_- = min(u.n, 0), which takes out the kinetic energy that
   flow entering through an outlet would bring in (the zero-traction and Windkessel outlets let it in
   unbounded: the coarse ICA at 3 times its flow stalled Newton at t = 0.14 s without it, also in
   sub-slabs of dt / 8, and runs with beta 0.2; fluid/README.md). Nodal quadrature on the outlet faces (the node's area and
   area-weighted unit normal at X_{n+1}), 2-point Gauss in time. Into the global residual rows of the
   owned outlet nodes (f: F's array) and, if blk, their 8x8 diagonal Jacobian blocks (row-major). */
static void FluidBackflowNode(FluidSolver fs, PetscInt v, const PetscScalar *u, PetscScalar *f, PetscReal blk[64])
{
  const PetscReal *n = &fs->outlet_n[3 * v], c = fs->backflow_beta * fs->rho * fs->outlet_a[v] * fs->dt / 2, g = 1 / PetscSqrtReal(3.0);
  if (blk)
    for (PetscInt i = 0; i < 64; i++) blk[i] = 0;
  for (PetscInt q = 0; q < 2; q++) {
    const PetscReal T[2] = {(1 - (q ? g : -g)) / 2, (1 + (q ? g : -g)) / 2};
    PetscReal       ug[3], un = 0;
    for (PetscInt d = 0; d < 3; d++) {
      ug[d] = T[0] * PetscRealPart(u[8 * v + d]) + T[1] * PetscRealPart(u[8 * v + 4 + d]);
      un += ug[d] * n[d];
    }
    if (un >= 0) continue;
    for (PetscInt l = 0; l < 2; l++)
      for (PetscInt i = 0; i < 3; i++) {
        if (f) f[4 * l + i] -= c * T[l] * un * ug[i];
        if (blk)
          for (PetscInt m = 0; m < 2; m++)
            for (PetscInt k = 0; k < 3; k++) blk[(4 * l + i) * 8 + 4 * m + k] -= c * T[l] * T[m] * ((i == k ? un : 0) + ug[i] * n[k]);
      }
  }
}

PetscErrorCode FluidFormFunction(SNES snes, Vec U, Vec F, void *ctx)
{
  FluidSolver        fs = (FluidSolver)ctx;
  const PetscScalar *u, *up, *ug;
  const PetscReal   *gp = NULL;
  PetscScalar       *f;

  PetscFunctionBeginUser;
  (void)snes;
  PetscCall(PetscLogEventBegin(fs->ev_residual, 0, 0, 0, 0));
  PetscCall(DMGlobalToLocal(fs->dmU, U, INSERT_VALUES, fs->Uloc));
  PetscCall(VecSet(fs->Floc, 0));
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  PetscCall(VecGetArrayRead(fs->Uprev, &up));
  if (fs->viscous_reconstruction != FLUID_VISCOUS_NONE) PetscCall(FluidViscousProjection(fs, u, &gp));
  PetscCall(VecGetArray(fs->Floc, &f));
  for (PetscInt c = 0; c < fs->ncells; c++) {
    PetscReal xn[ST_MAX_NODES][3], xn1[ST_MAX_NODES][3], Ue[ST_MAX_DOF], upe[3 * ST_MAX_NODES], gpe[18 * ST_MAX_NODES], Re[ST_MAX_DOF];
    FluidGather(fs, c, u, up, gp, xn, xn1, Ue, upe, gpe);
    if (gp) PetscCall(FluidKernelCheck(fs, StElementResidualProjected(&fs->ctx, fs->etype, (const double(*)[3])xn, (const double(*)[3])xn1, Ue, upe, gpe, Re), c));
    else PetscCall(FluidKernelCheck(fs, StElementResidual(&fs->ctx, fs->etype, (const double(*)[3])xn, (const double(*)[3])xn1, Ue, upe, Re), c));
    for (PetscInt a = 0; a < fs->nen; a++)
      for (PetscInt i = 0; i < 8; i++) f[8 * fs->conn[fs->nen * c + a] + i] += Re[8 * a + i];
  }
  PetscCall(VecRestoreArray(fs->Floc, &f));
  PetscCall(VecRestoreArrayRead(fs->Uprev, &up));
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  PetscCall(VecSet(F, 0));
  PetscCall(DMLocalToGlobal(fs->dmU, fs->Floc, ADD_VALUES, F));
  if (fs->backflow_beta > 0 && fs->outlet_n) { /* (from the first slab's outlet geometry on) */
    PetscCall(VecGetArray(F, &f));
    PetscCall(VecGetArrayRead(fs->Uloc, &u));
    for (PetscInt v = 0; v < fs->nv; v++)
      if (fs->owned[v] && fs->outlet_a[v] > 0) FluidBackflowNode(fs, v, u, &f[fs->row[v]], NULL);
    PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
    PetscCall(VecRestoreArray(F, &f));
  }
  /* Windkessel outlets: + int w . p n over the slab, p linear in time from p^n to p^{n+1}(Q^{n+1}) */
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet *out = &fs->outlet[o];
    PetscScalar  q;
    if (out->model == FLUID_OUTLET_TRACTION) continue;
    PetscCall(VecDot(U, out->c, &q));
    out->q_next = PetscRealPart(q);
    PetscCall(FsiWindkesselStep(&out->wk, &out->state_n, out->q_next, fs->dt, &out->p_next, &out->dpdq, &out->state_next));
    PetscCall(VecAXPY(F, out->p_n, out->b0));
    PetscCall(VecAXPY(F, out->p_next, out->b1));
  }
  if (fs->inlet.profile == FLUID_INLET_TRACTION) PetscCall(VecAXPY(F, 1.0, fs->inlet.bt));
  PetscCall(VecCopy(F, fs->Fraw));
  { /* where Fraw (and the Windkessel state) was evaluated: FluidSolverSolveStep needs no new evaluation at the solution when it is this U */
    Vec at;
    PetscCall(PetscObjectQuery((PetscObject)fs->Fraw, "FluidResidualAt", (PetscObject *)&at));
    if (!at) {
      PetscCall(VecDuplicate(U, &at));
      PetscCall(PetscObjectCompose((PetscObject)fs->Fraw, "FluidResidualAt", (PetscObject)at));
      PetscCall(VecDestroy(&at));
      PetscCall(PetscObjectQuery((PetscObject)fs->Fraw, "FluidResidualAt", (PetscObject *)&at));
    }
    PetscCall(VecCopy(U, at));
  }
  /* Dirichlet rows: U - g */
  PetscCall(VecGetArray(F, &f));
  PetscCall(VecGetArrayRead(U, &ug));
  for (PetscInt i = 0; i < fs->ndir; i++) f[fs->dir_row[i]] = ug[fs->dir_row[i]] - fs->gval[fs->dir_local[i]];
  PetscCall(VecRestoreArrayRead(U, &ug));
  PetscCall(VecRestoreArray(F, &f));
  PetscCall(PetscLogEventEnd(fs->ev_residual, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidFormJacobian(SNES snes, Vec U, Mat J, Mat P, void *ctx)
{
  FluidSolver        fs = (FluidSolver)ctx;
  const PetscScalar *u, *up;
  const PetscReal   *gp = NULL;

  PetscFunctionBeginUser;
  (void)snes;
  PetscCall(PetscLogEventBegin(fs->ev_jacobian, 0, 0, 0, 0));
  PetscCall(DMGlobalToLocal(fs->dmU, U, INSERT_VALUES, fs->Uloc));
  PetscCall(MatZeroEntries(P));
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  PetscCall(VecGetArrayRead(fs->Uprev, &up)); /* h_RGN comes from u_n^- (stkernel.h) */
  /* the projected gradient of this U, held fixed: its derivative is not in the matrix (stviscous.c) */
  if (fs->viscous_reconstruction != FLUID_VISCOUS_NONE) PetscCall(FluidViscousProjection(fs, u, &gp));
  for (PetscInt c = 0; c < fs->ncells; c++) {
    PetscReal xn[ST_MAX_NODES][3], xn1[ST_MAX_NODES][3], Ue[ST_MAX_DOF], Je[ST_MAX_DOF * ST_MAX_DOF], Js[ST_MAX_DOF * ST_MAX_DOF];
    PetscInt  nodes[ST_MAX_NODES], perm[ST_MAX_NODES];
    const PetscInt n = 8 * fs->nen;
    PetscReal upe[3 * ST_MAX_NODES], gpe[18 * ST_MAX_NODES];
    FluidGather(fs, c, u, up, gp, xn, xn1, Ue, upe, gpe);
    if (gp) PetscCall(FluidKernelCheck(fs, StElementJacobianProjected(&fs->ctx, fs->etype, (const double(*)[3])xn, (const double(*)[3])xn1, Ue, upe, gpe, NULL, Je), c));
    else PetscCall(FluidKernelCheck(fs, StElementJacobian(&fs->ctx, fs->etype, (const double(*)[3])xn, (const double(*)[3])xn1, Ue, upe, NULL, Je), c));
    /* Je is row-major (8 nen)^2, node-major: the layout MatSetValuesBlocked takes. The nodes go in
       ascending order, so that the matrix's column search of each row continues from the previous
       column instead of starting again (several times faster insertion, for AIJ and BAIJ) */
    for (PetscInt a = 0; a < fs->nen; a++) {
      nodes[a] = fs->conn[fs->nen * c + a];
      perm[a]  = a;
    }
    PetscCall(PetscSortIntWithArray(fs->nen, nodes, perm));
    for (PetscInt a = 0; a < fs->nen; a++)
      for (PetscInt i = 0; i < 8; i++)
        for (PetscInt b = 0; b < fs->nen; b++) PetscCall(PetscArraycpy(&Js[(8 * a + i) * n + 8 * b], &Je[(8 * perm[a] + i) * n + 8 * perm[b]], 8));
    PetscCall(MatSetValuesBlockedLocal(P, fs->nen, nodes, fs->nen, nodes, Js, ADD_VALUES));
  }
  if (fs->backflow_beta > 0 && fs->outlet_n)
    for (PetscInt v = 0; v < fs->nv; v++)
      if (fs->owned[v] && fs->outlet_a[v] > 0) {
        PetscReal blk[64];
        FluidBackflowNode(fs, v, u, NULL, blk);
        PetscCall(MatSetValuesBlockedLocal(P, 1, &v, 1, &v, blk, ADD_VALUES));
      }
  PetscCall(VecRestoreArrayRead(fs->Uprev, &up));
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  PetscCall(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY));
  PetscCall(MatZeroRows(P, fs->ndir, fs->dir_global, 1.0, NULL, NULL));
  if (J != P) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscCall(PetscLogEventEnd(fs->ev_jacobian, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The Newton operator with Windkessel outlets: A x + sum_o (dp/dQ)_o (c_o . x) b1_o, identity rows kept. */
static PetscErrorCode FluidJacobianMult(Mat J, Vec x, Vec y)
{
  FluidSolver        fs;
  PetscScalar       *yy;
  const PetscScalar *xx;

  PetscFunctionBeginUser;
  PetscCall(MatShellGetContext(J, &fs));
  PetscCall(MatMult(fs->A, x, y));
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet *out = &fs->outlet[o];
    PetscScalar  q;
    if (out->model == FLUID_OUTLET_TRACTION) continue;
    PetscCall(VecDot(x, out->c, &q));
    PetscCall(VecAXPY(y, out->dpdq * q, out->b1));
  }
  PetscCall(VecGetArray(y, &yy));
  PetscCall(VecGetArrayRead(x, &xx));
  for (PetscInt i = 0; i < fs->ndir; i++) yy[fs->dir_row[i]] = xx[fs->dir_row[i]];
  PetscCall(VecRestoreArrayRead(x, &xx));
  PetscCall(VecRestoreArray(y, &yy));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ set-up */
static PetscErrorCode FluidSetUpMesh(FluidSolver fs)
{
  const char  *groups[2 + FLUID_MAX_OUTLETS];
  PetscSection s;
  PetscInt     pStart, pEnd;
  DMPolytopeType ct;

  PetscFunctionBeginUser;
  groups[0] = fs->inlet_group;
  groups[1] = fs->wall_group;
  for (PetscInt o = 0; o < fs->noutlets; o++) groups[2 + o] = fs->outlet[o].name;
  PetscCall(FsiMeshLoad(fs->comm, fs->mesh_file, 2 + fs->noutlets, groups, &fs->dm));
  PetscCall(DMPlexGetDepthStratum(fs->dm, 0, &fs->vStart, &fs->vEnd));
  PetscCall(DMPlexGetHeightStratum(fs->dm, 0, &fs->cStart, &fs->cEnd));
  fs->nv     = fs->vEnd - fs->vStart;
  fs->ncells = fs->cEnd - fs->cStart;
  if (fs->ncells > 0) {
    PetscCall(DMPlexGetCellType(fs->dm, fs->cStart, &ct));
  } else ct = DM_POLYTOPE_UNKNOWN;
  {
    PetscInt ict = (PetscInt)ct, gct;
    PetscCall(MPIU_Allreduce(&ict, &gct, 1, MPIU_INT, MPI_MIN, fs->comm));
    ct = (DMPolytopeType)gct;
  }
  PetscCheck(ct == DM_POLYTOPE_TETRAHEDRON || ct == DM_POLYTOPE_HEXAHEDRON, fs->comm, PETSC_ERR_USER_INPUT, "mesh %s: fsi-fluid needs tetrahedra or hexahedra", fs->mesh_file);
  fs->etype = ct == DM_POLYTOPE_TETRAHEDRON ? ST_TET4 : ST_HEX8;
  fs->nen   = ct == DM_POLYTOPE_TETRAHEDRON ? 4 : 8;

  /* connectivity in the kernel's vertex order: DMPlex's tetrahedron is negatively oriented (swap 1, 2);
     its hexahedron lists the bottom face the other way round (see fsimesh.h and stkernel.h) */
  {
    const PetscInt tet[4] = {0, 2, 1, 3}, hex[8] = {0, 3, 2, 1, 4, 5, 6, 7};
    const PetscInt *perm = fs->nen == 4 ? tet : hex;
    PetscCall(PetscMalloc1(fs->nen * fs->ncells, &fs->conn));
    for (PetscInt c = 0; c < fs->ncells; c++) {
      PetscInt  nv, pv[FSI_MESH_MAX_CELL_VERTICES];
      PetscReal xc[3 * FSI_MESH_MAX_CELL_VERTICES];
      PetscCall(DMPlexGetCellType(fs->dm, fs->cStart + c, &ct));
      PetscCheck((fs->nen == 4 && ct == DM_POLYTOPE_TETRAHEDRON) || (fs->nen == 8 && ct == DM_POLYTOPE_HEXAHEDRON), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "mesh %s mixes cell types: fsi-fluid needs only tetrahedra or only hexahedra", fs->mesh_file);
      PetscCall(FsiMeshGetPointVertices(fs->dm, fs->cStart + c, &nv, pv, xc));
      for (PetscInt a = 0; a < fs->nen; a++) fs->conn[fs->nen * c + a] = pv[perm[a]] - fs->vStart;
    }
  }
  /* coordinates */
  {
    Vec                X;
    PetscSection       cs;
    const PetscScalar *x;
    PetscCall(PetscMalloc4(3 * fs->nv, &fs->X0, 3 * fs->nv, &fs->Xn, 3 * fs->nv, &fs->Xn1, fs->nv, &fs->owned));
    PetscCall(DMGetCoordinatesLocal(fs->dm, &X));
    PetscCall(DMGetCoordinateSection(fs->dm, &cs));
    PetscCall(VecGetArrayRead(X, &x));
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscInt off;
      PetscCall(PetscSectionGetOffset(cs, fs->vStart + v, &off));
      for (PetscInt d = 0; d < 3; d++) fs->X0[3 * v + d] = fs->Xn[3 * v + d] = fs->Xn1[3 * v + d] = PetscRealPart(x[off + d]);
      PetscCall(FsiMeshIsVertexOwned(fs->dm, fs->vStart + v, &fs->owned[v]));
    }
    PetscCall(VecRestoreArrayRead(X, &x));
  }
  /* 8 unknowns per vertex */
  PetscCall(DMClone(fs->dm, &fs->dmU));
  PetscCall(DMPlexGetChart(fs->dm, &pStart, &pEnd));
  PetscCall(PetscSectionCreate(fs->comm, &s));
  PetscCall(PetscSectionSetChart(s, pStart, pEnd));
  for (PetscInt v = fs->vStart; v < fs->vEnd; v++) PetscCall(PetscSectionSetDof(s, v, 8));
  PetscCall(PetscSectionSetUp(s));
  PetscCall(DMSetLocalSection(fs->dmU, s));
  PetscCall(PetscSectionDestroy(&s));
  PetscCall(DMSetBasicAdjacency(fs->dmU, PETSC_FALSE, PETSC_TRUE));
  PetscCall(DMSetMatType(fs->dmU, fs->mat_type));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidSetUpBoundary(FluidSolver fs)
{
  PetscReal *mark, *wall, *wn, *wa;
  FluidInlet *in = &fs->inlet;
  ISLocalToGlobalMapping ltog;
  PetscInt   rstart;
  const char *cf = FsiCaseFile() ? FsiCaseFile() : "the options";

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc2(fs->nv, &mark, fs->nv, &wall));
  PetscCall(PetscMalloc3(fs->nv, &fs->bc, fs->nv, &fs->on_outlet, fs->nv, &fs->on_inlet));
  for (PetscInt v = 0; v < fs->nv; v++) fs->on_outlet[v] = PETSC_FALSE;
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    PetscCall(FluidMarkGroup(fs, fs->outlet[o].name, mark));
    for (PetscInt v = 0; v < fs->nv; v++)
      if (mark[v] > 0) fs->on_outlet[v] = PETSC_TRUE;
  }
  PetscCall(FluidMarkGroup(fs, fs->wall_group, wall));
  PetscCall(FluidMarkGroup(fs, fs->inlet_group, mark));
  for (PetscInt v = 0; v < fs->nv; v++) {
    fs->bc[v] = wall[v] > 0 ? FLUID_BC_WALL : (mark[v] > 0 && in->profile != FLUID_INLET_TRACTION ? FLUID_BC_INLET : FLUID_BC_NONE);
    fs->on_inlet[v] = mark[v] > 0 ? PETSC_TRUE : PETSC_FALSE;
  }

  /* global rows of the owned vertices */
  PetscCall(DMGetLocalToGlobalMapping(fs->dmU, &ltog));
  PetscCall(VecGetOwnershipRange(fs->U, &rstart, NULL));
  PetscCall(PetscMalloc1(fs->nv, &fs->row));
  for (PetscInt v = 0; v < fs->nv; v++) {
    PetscInt l = 8 * v, g;
    PetscCall(ISLocalToGlobalMappingApply(ltog, 1, &l, &g));
    fs->row[v] = fs->owned[v] ? g - rstart : -1;
  }
  fs->ndir = 0;
  for (PetscInt v = 0; v < fs->nv; v++)
    if (fs->owned[v] && fs->bc[v] != FLUID_BC_NONE) fs->ndir += 6;
  PetscCall(PetscMalloc3(fs->ndir, &fs->dir_local, fs->ndir, &fs->dir_row, fs->ndir, &fs->dir_global));
  PetscCall(PetscCalloc1(8 * fs->nv, &fs->gval));
  fs->ndir = 0;
  for (PetscInt v = 0; v < fs->nv; v++) {
    if (!fs->owned[v] || fs->bc[v] == FLUID_BC_NONE) continue;
    for (PetscInt l = 0; l < 2; l++)
      for (PetscInt d = 0; d < 3; d++) {
        fs->dir_local[fs->ndir]  = 8 * v + 4 * l + d;
        fs->dir_row[fs->ndir]    = fs->row[v] + 4 * l + d;
        fs->dir_global[fs->ndir] = fs->row[v] + 4 * l + d + rstart;
        fs->ndir++;
      }
  }

  /* inlet geometry: centre, outward normal, radius */
  PetscCall(PetscMalloc2(3 * fs->nv, &wn, fs->nv, &wa));
  PetscCall(FluidGroupWeights(fs, fs->inlet_group, fs->X0, wn, wa));
  {
    PetscReal loc[7] = {0, 0, 0, 0, 0, 0, 0}, glob[7], rmax = 0, grmax, smax = 0, gsmax, nn;
    for (PetscInt v = 0; v < fs->nv; v++) {
      if (!fs->owned[v] || mark[v] == 0) continue;
      for (PetscInt d = 0; d < 3; d++) {
        loc[d] += wn[3 * v + d];
        loc[3 + d] += wa[v] * fs->X0[3 * v + d];
      }
      loc[6] += wa[v];
    }
    PetscCall(MPIU_Allreduce(loc, glob, 7, MPIU_REAL, MPIU_SUM, fs->comm));
    nn = PetscSqrtReal(Dot(glob, glob));
    PetscCheck(glob[6] > 0 && nn > 0.99 * glob[6], fs->comm, PETSC_ERR_USER_INPUT, "mesh %s: the inlet group \"%s\" is not a plane surface (|int n dA| = %g of area %g)", fs->mesh_file, fs->inlet_group, (double)nn, (double)glob[6]);
    for (PetscInt d = 0; d < 3; d++) {
      in->normal[d] = glob[d] / nn;
      in->centre[d] = glob[3 + d] / glob[6];
    }
    in->area = glob[6];
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal r, s;
      FluidPipeCoordinates(fs, &fs->X0[3 * v], &r, &s);
      if (mark[v] > 0) rmax = PetscMax(rmax, r);
      smax = PetscMax(smax, s);
    }
    PetscCall(MPIU_Allreduce(&rmax, &grmax, 1, MPIU_REAL, MPIU_MAX, fs->comm));
    PetscCall(MPIU_Allreduce(&smax, &gsmax, 1, MPIU_REAL, MPIU_MAX, fs->comm));
    if (in->radius == 0) in->radius = grmax;
    fs->length = gsmax;
    /* the framework works in metres: an artery's lumen radius is 0.5-15 mm; a note outside 0.1-50 mm */
    if (grmax > 0.05 || (grmax > 0 && grmax < 1e-4))
      PetscCall(PetscFPrintf(fs->comm, PETSC_STDERR,
                            "%s: note: the inlet's radius in the mesh is %g m; the solvers work in metres (an artery's lumen radius lies well inside 0.1-50 mm): "
                            "is the mesh in %s? (tools/geometry/stl2meshes --scale; gmsh -setnumber ...)\n",
                            FsiGetName(), (double)grmax, grmax > 0.05 ? "millimetres" : "other units"));
    if (fs->verify_margin < 0) fs->verify_margin = 2 * in->radius;
  }
  PetscCall(VecDuplicate(fs->U, &in->c));
  if (in->profile == FLUID_INLET_TRACTION) PetscCall(VecDuplicate(fs->U, &in->bt));
  {
    const PetscReal scale[2] = {0, 1};
    PetscCall(FluidSetVelocitySlots(fs, wn, scale, in->c));
  }
  if (in->profile == FLUID_INLET_WOMERSLEY) {
    PetscCall(FsiWomersleySetUp(&in->wave, in->q_mean, in->radius, fs->mu / fs->rho, fs->rho, &in->wom));
    PetscCall(PetscCalloc1((in->wom.nmodes + 1) * fs->nv, &in->uhat));
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal r, s;
      if (fs->initial != FLUID_INITIAL_INFLOW && mark[v] == 0) continue;
      FluidPipeCoordinates(fs, &fs->X0[3 * v], &r, &s);
      PetscCall(FsiWomersleyProfile(&in->wom, PetscMin(r, in->radius), &in->uhat[(in->wom.nmodes + 1) * v]));
    }
  }
  /* the nodal steady profile's discrete flux, for the flux scaling */
  in->flux_scale = 1;
  {
    PetscReal          loc = 0, glob, q, R = in->radius;
    const PetscScalar *c;
    PetscCall(VecGetArrayRead(in->c, &c));
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal r, s, u;
      if (!fs->owned[v] || fs->bc[v] != FLUID_BC_INLET) continue;
      FluidPipeCoordinates(fs, &fs->X0[3 * v], &r, &s);
      r = PetscMin(r / R, 1);
      u = in->profile == FLUID_INLET_PLUG ? in->q_mean / (PETSC_PI * R * R) : 2 * in->q_mean / (PETSC_PI * R * R) * (1 - r * r);
      for (PetscInt d = 0; d < 3; d++) loc += -PetscRealPart(c[fs->row[v] + 4 + d]) * -in->normal[d] * u;
    }
    PetscCall(VecRestoreArrayRead(in->c, &c));
    PetscCall(MPIU_Allreduce(&loc, &glob, 1, MPIU_REAL, MPIU_SUM, fs->comm));
    q = in->q_mean;
    if (in->scale_flux && q != 0) {
      PetscCheck(glob != 0, fs->comm, PETSC_ERR_USER_INPUT, "mesh %s: the inlet \"%s\" has no free node (every node is also on the wall)", fs->mesh_file, fs->inlet_group);
      in->flux_scale = q / glob;
    }
  }
  PetscCall(PetscFree2(wn, wa));

  /* outlets: flux weights at t_{n+1} (built in FluidOutletGeometry) */
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    PetscCall(VecDuplicate(fs->U, &fs->outlet[o].c));
    PetscCall(VecDuplicate(fs->U, &fs->outlet[o].b0));
    PetscCall(VecDuplicate(fs->U, &fs->outlet[o].b1));
  }
  /* wall nodes this rank owns */
  PetscCall(FsiMeshGetGroupNodes(fs->dm, fs->wall_group, &fs->nwall, &fs->wall_vertices, &fs->wall_gids, &fs->wall_coords));
  PetscCall(PetscCalloc3(3 * fs->nwall, &fs->force, 3 * fs->nv, &fs->wss, 4 * fs->nv, &fs->wall_weights));
  PetscCall(PetscFree2(mark, wall));
  (void)cf;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Outlet flux and traction vectors at the current t_{n+1} geometry. */
static PetscErrorCode FluidOutletGeometry(FluidSolver fs)
{
  PetscReal *wn, *wa = NULL;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(3 * fs->nv, &wn));
  if (fs->backflow_beta > 0) { /* the outlet nodes' areas and normals for the backflow term */
    if (!fs->outlet_n) PetscCall(PetscMalloc2(3 * fs->nv, &fs->outlet_n, fs->nv, &fs->outlet_a));
    PetscCall(PetscArrayzero(fs->outlet_n, 3 * fs->nv));
    PetscCall(PetscArrayzero(fs->outlet_a, fs->nv));
    PetscCall(PetscMalloc1(fs->nv, &wa));
  }
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet    *out = &fs->outlet[o];
    const PetscReal sc[2] = {0, 1}, s0[2] = {fs->dt / 3, fs->dt / 6}, s1[2] = {fs->dt / 6, fs->dt / 3};
    PetscCall(FluidGroupWeights(fs, out->name, fs->Xn1, wn, wa));
    if (wa)
      for (PetscInt v = 0; v < fs->nv; v++) {
        for (PetscInt d = 0; d < 3; d++) fs->outlet_n[3 * v + d] += wn[3 * v + d];
        fs->outlet_a[v] += wa[v];
      }
    PetscCall(FluidSetVelocitySlots(fs, wn, sc, out->c));
    PetscCall(FluidSetVelocitySlots(fs, wn, s0, out->b0));
    PetscCall(FluidSetVelocitySlots(fs, wn, s1, out->b1));
  }
  if (fs->backflow_beta > 0)
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal *n = &fs->outlet_n[3 * v], m = PetscSqrtReal(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
      for (PetscInt d = 0; d < 3; d++) n[d] = m > 0 ? n[d] / m : 0;
    }
  if (fs->inlet.profile == FLUID_INLET_TRACTION) {
    /* int over the slab of N_l(t) p(t), N_0 = 1 - theta, N_1 = theta, p = P for theta < theta_e */
    FluidInlet *in = &fs->inlet;
    PetscReal   te = 1, sc[2];
    if (in->pressure_duration > 0) te = PetscClipInterval((in->pressure_duration - (fs->start_time + fs->t)) / fs->dt, 0, 1);
    sc[0] = in->pressure * fs->dt * (te - te * te / 2);
    sc[1] = in->pressure * fs->dt * te * te / 2;
    PetscCall(FluidGroupWeights(fs, fs->inlet_group, fs->Xn1, wn, NULL));
    PetscCall(FluidSetVelocitySlots(fs, wn, sc, in->bt));
  }
  PetscCall(PetscFree(wa));
  PetscCall(PetscFree(wn));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Initial velocity (the previous slab's t_n^- values) */
static PetscErrorCode FluidSetInitial(FluidSolver fs)
{
  PetscScalar *up;

  PetscFunctionBeginUser;
  fs->dt_prev[0] = fs->dt_prev[1] = 0;
  fs->nsolved                     = 0; /* no solved slab: the first slab's predictor is constant */
  fs->ramp_origin                 = fs->start_time; /* a run from rest ramps its inflow from its start; a
                                                       state file gives the origin of the run it continues */
  PetscCall(VecSet(fs->Uprev, 0));
  if (fs->initial == FLUID_INITIAL_INFLOW) {
    PetscCall(VecGetArray(fs->Uprev, &up));
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal u[3];
      if (fs->bc[v] == FLUID_BC_WALL) { /* at rest: the prescribed wall velocity */
        for (PetscInt d = 0; d < 3; d++) up[8 * v + 4 + d] = up[8 * v + d] = fs->wall_velocity[d];
        continue;
      }
      PetscCall(FluidInletVelocity(fs, v, fs->start_time, u));
      for (PetscInt d = 0; d < 3; d++) up[8 * v + 4 + d] = up[8 * v + d] = u[d];
    }
    PetscCall(VecRestoreArray(fs->Uprev, &up));
  }
  if (fs->initial == FLUID_INITIAL_FILE) PetscCall(FluidSolverReadState(fs, fs->initial_file, fs->start_time_set ? PETSC_FALSE : PETSC_TRUE));
  PetscCall(DMLocalToGlobal(fs->dmU, fs->Uprev, INSERT_VALUES, fs->U));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The linear solver's defaults (fluid/README.md, "Linear solver"; bench/fluid/README.md for the
   measurements), every one an option that the case file or the command line overrides.
   - amg (default): GMRES(200), right-preconditioned, by PCGAMG on the whole coupled system with
     unsmoothed (plain) aggregation of the 8-unknown vertex blocks (block size 8: every coarse node keeps
     u, p at both time levels, so P^T A P keeps the stabilised saddle-point structure), one Richardson
     step of block Jacobi / ILU(0) as smoother on every level, and two choices that make its count
     bounded on quasi-steady slabs too: no squared graph on the first level (PETSc 3.18's default
     squares it, which gives aggregates of ~100 vertices; with plain aggregation the coarse spaces are
     then too poor for the viscous, Laplacian-like operator of a long slab: ~206 iterations per Newton
     step on the Poiseuille test, dt = 0.4 s = 0.4 R^2/nu, 11-14 without), and a coarsest level of up
     to 2000 unknowns, solved by LU (with 50 the few-vertex coarse matrices of small meshes are nearly
     singular: on the 741-node Windkessel test GMRES's residual fell while the true residual stalled
     at 1e-3). Smoothed aggregation fails on the Windkessel test the same way; two smoothing steps
     diverge from rest (Richardson with ILU(0) is not a contraction there). GAMG needs AIJ in PETSc
     3.18: the Jacobian stays BAIJ (assembled by 8x8 blocks, 2x faster than AIJ) and the preconditioner
     is built from an AIJ copy, refreshed block by block at every Newton step (FluidFormJacobianPC).
     The ILU's zero-pivot test is off on the levels: it is an absolute 2.2e-14, and in SI units the
     PSPG pressure pivots are that small (1e-14 on a 10k-node mesh), so it rejected regular pivots; a
     true zero pivot gives an Inf that GMRES reports, and Newton stops with DIVERGED_LINEAR_SOLVE. The
     level smoothers and the graph option exist only inside PCSetUp, so their defaults go into the
     options database, and only when the preconditioner is GAMG (otherwise they would be unused keys).
   - asm: GMRES(200), additive Schwarz (overlap 1) with ILU(0) blocks on the BAIJ Jacobian. Robust on
     every case and test, but its iterations grow with refinement (52, 68, 93 per Newton step on 4k,
     10k, 30k nodes of the benchmark pipe).
   Both keep the preconditioner for 4 Newton steps, counted across slabs (fs->pc_lag, from
   -fluid_snes_lag_preconditioner): on the benchmark pipe a preconditioner 3 Newton steps old needs 0-3
   GMRES iterations more than a fresh one, and a fresh one costs as much as 10-25 iterations. */
/* name = value in the options database unless the case or the command line set it */
static PetscErrorCode FluidOptionDefault(const char name[], const char value[])
{
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsHasName(NULL, NULL, name, &set));
  if (!set) PetscCall(PetscOptionsSetValue(NULL, name, value));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidSetLinearSolverDefaults(FluidSolver fs, KSP ksp)
{
  const char *const levels[][2] = {
    {"-fluid_mg_levels_ksp_type", "richardson"},
    {"-fluid_mg_levels_ksp_max_it", "1"},
    {"-fluid_mg_levels_pc_type", "bjacobi"},
    {"-fluid_pc_gamg_square_graph", "0"}, /* PETSc 3.18's PCSetFromOptions_GAMG overrides PCGAMGSetAggressiveLevels */
  };
  char lt[64] = PCBJACOBI, st[64] = "";
  char      type[64] = "";
  PetscInt  ls       = FLUID_LINEAR_SOLVER_AMG;
  PetscBool set;
  PC        pc;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetEList(NULL, "fluid_", "-linear_solver", FluidLinearSolvers, 2, &ls, NULL));
  PetscCall(KSPSetType(ksp, KSPGMRES));
  PetscCall(KSPGMRESSetRestart(ksp, 200));
  /* modified Gram-Schmidt: with classical Gram-Schmidt the Krylov basis loses orthogonality on the
     Windkessel outlets (their rank-one terms, in the operator but not in the preconditioner, give one
     eigenvalue far from the rest), so that GMRES's residual falls while the true one stays at ~1e-8
     relative until the restart: the 1 vs 2 ranks test (GMRES to 1e-11) needed 209 iterations per Newton
     step with amg (230 with asm), 15-16 with this (38-43); no change at rtol 1e-6 (benchmark pipe) */
  PetscCall(KSPGMRESSetOrthogonalization(ksp, KSPGMRESModifiedGramSchmidtOrthogonalization));
  PetscCall(KSPSetTolerances(ksp, 1e-6, 1e-50, PETSC_DEFAULT, 1000));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(SNESSetLagPreconditioner(fs->snes, 4)); /* read back into fs->pc_lag after SNESSetFromOptions */
  if (ls == FLUID_LINEAR_SOLVER_ASM) {
    PetscCall(PCSetType(pc, PCASM));
    PetscCall(PCASMSetOverlap(pc, 1));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(KSPSetPCSide(ksp, PC_RIGHT)); /* the convergence test on the true residual, the one Newton needs */
  PetscCall(PCSetType(pc, PCGAMG));
  PetscCall(PCGAMGSetNSmooths(pc, 0));
  PetscCall(PCGAMGSetCoarseEqLim(pc, 2000));
  PetscCall(PCGAMGSetReuseInterpolation(pc, PETSC_TRUE)); /* the aggregates of the first matrix for every later one (same graph) */
  PetscCall(PetscOptionsGetString(NULL, "fluid_", "-pc_type", type, sizeof type, &set));
  if (set && strcmp(type, PCGAMG)) PetscFunctionReturn(PETSC_SUCCESS);
  for (size_t i = 0; i < sizeof levels / sizeof levels[0]; i++) PetscCall(FluidOptionDefault(levels[i][0], levels[i][1]));
  /* the level sub-solver's defaults only where they are read, so that a level smoother chosen by the
     user does not leave them as unused keys of the case: ILU(0) under bjacobi/asm, its pivot test
     under a factorisation */
  PetscCall(PetscOptionsGetString(NULL, NULL, "-fluid_mg_levels_pc_type", lt, sizeof lt, NULL));
  if (strcmp(lt, PCBJACOBI) && strcmp(lt, PCASM)) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FluidOptionDefault("-fluid_mg_levels_sub_pc_type", PCILU));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-fluid_mg_levels_sub_pc_type", st, sizeof st, NULL));
  if (strcmp(st, PCILU) && strcmp(st, PCLU) && strcmp(st, PCICC) && strcmp(st, PCCHOLESKY)) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FluidOptionDefault("-fluid_mg_levels_sub_pc_factor_zeropivot", "0"));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The values of the 8x8-block part B (SeqBAIJ, each block stored by columns) into the part C (SeqAIJ) of
   its AIJ copy (MatConvert: the same blocks, expanded row by row, zeros included); *same = false if C's
   pattern is not that expansion (then nothing is written past the row found). */
static PetscErrorCode FluidCopyBlockPart(Mat B, Mat C, PetscBool *same)
{
  const PetscInt *bi, *bj, *ci, *cj;
  PetscInt        mb, m;
  PetscBool       done;
  PetscScalar    *ba, *ca;

  PetscFunctionBeginUser;
  PetscCall(MatGetRowIJ(B, 0, PETSC_FALSE, PETSC_TRUE, &mb, &bi, &bj, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "fluid preconditioner copy: no block row structure of the Jacobian");
  PetscCall(MatGetRowIJ(C, 0, PETSC_FALSE, PETSC_FALSE, &m, &ci, &cj, &done));
  PetscCheck(done, PETSC_COMM_SELF, PETSC_ERR_SUP, "fluid preconditioner copy: no row structure of the AIJ copy");
  *same = (PetscBool)(m == 8 * mb);
  PetscCall(MatSeqBAIJGetArray(B, &ba));
  PetscCall(MatSeqAIJGetArray(C, &ca));
  for (PetscInt ib = 0; *same && ib < mb; ib++) {
    const PetscInt nb = bi[ib + 1] - bi[ib];
    for (PetscInt r = 0; r < 8; r++) {
      const PetscInt row = 8 * ib + r, c0 = ci[row];
      if (ci[row + 1] - c0 != 8 * nb || (nb && (cj[c0] != 8 * bj[bi[ib]] || cj[c0 + 8 * nb - 1] != 8 * bj[bi[ib + 1] - 1] + 7))) {
        *same = PETSC_FALSE;
        break;
      }
      for (PetscInt k = 0; k < nb; k++)
        for (PetscInt c = 0; c < 8; c++) ca[c0 + 8 * k + c] = ba[64 * (bi[ib] + k) + 8 * c + r];
    }
  }
  PetscCall(MatSeqAIJRestoreArray(C, &ca));
  PetscCall(MatSeqBAIJRestoreArray(B, &ba));
  PetscCall(MatRestoreRowIJ(C, 0, PETSC_FALSE, PETSC_FALSE, &m, &ci, &cj, &done));
  PetscCall(MatRestoreRowIJ(B, 0, PETSC_FALSE, PETSC_TRUE, &mb, &bi, &bj, &done));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* fs->A's values into P, its AIJ copy (FluidSolverSetUpPreconditioner): block by block on the local
   parts (the off-process part's columns are the expanded block columns in the same order), MatCopy
   (MatGetRow/MatSetValues) if a pattern differs. */
static PetscErrorCode FluidCopyJacobianToAIJ(FluidSolver fs, Mat P)
{
  PetscMPIInt size;
  PetscBool   same = PETSC_TRUE, all;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(fs->comm, &size));
  if (size == 1) PetscCall(FluidCopyBlockPart(fs->A, P, &same));
  else {
    Mat             Ad, Ao, Pd, Po;
    const PetscInt *garray, *colmap;
    PetscInt        nbo, no;
    PetscCall(MatMPIBAIJGetSeqBAIJ(fs->A, &Ad, &Ao, &garray));
    PetscCall(MatMPIAIJGetSeqAIJ(P, &Pd, &Po, &colmap));
    PetscCall(MatGetSize(Ao, NULL, &nbo));
    PetscCall(MatGetSize(Po, NULL, &no));
    nbo /= 8;
    same = (PetscBool)(no == 8 * nbo);
    for (PetscInt j = 0; same && j < nbo; j++)
      for (PetscInt c = 0; c < 8; c++) same = (PetscBool)(same && colmap[8 * j + c] == 8 * garray[j] + c);
    if (same) PetscCall(FluidCopyBlockPart(Ad, Pd, &same));
    if (same) PetscCall(FluidCopyBlockPart(Ao, Po, &same));
  }
  PetscCall(MPIU_Allreduce(&same, &all, 1, MPIU_BOOL, MPI_LAND, fs->comm));
  if (all) { /* no entries to move: only P's state, by which PCSetUp sees that its values changed */
    PetscCall(MatAssemblyBegin(P, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(P, MAT_FINAL_ASSEMBLY));
  } else PetscCall(MatCopy(fs->A, P, SAME_NONZERO_PATTERN));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* SNES's Jacobian callback: the Jacobian into fs->A (FluidFormJacobian), its values into the
   preconditioner's matrix P when that is not fs->A (the AIJ copy that PCGAMG needs,
   FluidSolverSetUpPreconditioner), and every fs->pc_lag Newton steps, counted across slabs, a rebuilt
   preconditioner: SNES is told to rebuild once (lag -2); it stays at -1 (reuse) otherwise. P is
   refreshed at every step, as the one matrix was before the copy: a kept GAMG hierarchy with the
   current matrix on the finest level (its residual and smoother's residual; factors and coarse levels
   kept) converges where the kept whole does not (the Poiseuille test's first slab from rest: 11, 14,
   then > 1000 iterations at the third Newton step with P refreshed only at a rebuild, 11, 11, 12, 19
   with P refreshed). The pattern is the same, so a rebuild keeps GAMG's aggregates and interpolation.
   SNES's own lag would count from each SNESSolve's first step.
   With block_pc_keep, a block iteration's second and later solves of a slab keep P and the
   preconditioner as the first solve left them (no copy, no rebuild, no lag counted): the slab has
   changed since only by the interface's relaxed update, a mesh motion of microns. Refreshing P also
   refactors the finest level's ILU(0) smoother (the level's PCSetUpOnBlocks sees its matrix change),
   ~1 s of a ~6 s Newton step at the seed's size (reference BLAS, before -march=native). The Jacobian (the operator) is assembled as
   always, so Newton and its convergence are unchanged; only GMRES may need a few more iterations.
   With block_jacobian_keep as well, the first Newton step of such a later solve keeps the Jacobian
   too: a chord step on the operator of the solve before, whose state and mesh differ from this
   solve's answer by the interface's update only; a second Newton step, if the solve needs one,
   assembles it. The later solve starts within ~1e-7 of its answer, so the chord step converges as
   Newton's does (seed-size ICA, 8 coupled steps: the same 28 Newton steps and block iterations, 20.9
   against 21.4 GMRES iterations per Newton step, 9.6 against 12.9 fluid CPU s per step). */
static PetscErrorCode FluidFormJacobianPC(SNES snes, Vec U, Mat J, Mat P, void *ctx)
{
  FluidSolver fs = (FluidSolver)ctx;

  PetscFunctionBeginUser;
  {
    /* a block iteration's later solve: J, P and the preconditioner as the solve before left them;
       a slab's first solve (slab_jacobian_keep): the slab before's last ones */
    const PetscBool later = (PetscBool)(fs->block_jacobian_keep && fs->solves_in_step > 1);
    const PetscBool slab  = (PetscBool)(fs->slab_jacobian_keep && fs->solves_in_step == 1 && fs->jacobian_dt == fs->dt &&
                                       fs->jacobian_slab == fs->step - 1 && fs->first_solve_newton == 1 && fs->step - fs->keep_failed_slab > 4);
    PetscInt        it;
    PetscCall(SNESGetIterationNumber(snes, &it));
    if (it == 0 && (later || slab)) {
      if (later) fs->jacobians_kept++;
      else {
        fs->slab_jacobians_kept++;
        fs->kept_this_slab = PETSC_TRUE;
      }
      PetscFunctionReturn(PETSC_SUCCESS);
    }
  }
  PetscCall(FluidFormJacobian(snes, U, J, fs->A, fs));
  fs->jacobian_dt   = fs->dt;
  fs->jacobian_slab = fs->step;
  if (P != fs->A) {
    if (fs->block_pc_keep && fs->solves_in_step > 1) PetscFunctionReturn(PETSC_SUCCESS);
    PetscCall(FluidCopyJacobianToAIJ(fs, P));
  }
  if (fs->pc_age >= fs->pc_lag) {
    PetscCall(SNESSetLagPreconditioner(snes, -2));
    fs->pc_age = 0;
  }
  fs->pc_age++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverSetUp(FluidSolver fs)
{
  KSP  ksp;
  PetscBool windkessel = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCall(FluidSetUpMesh(fs));
  PetscCall(DMCreateGlobalVector(fs->dmU, &fs->U));
  PetscCall(VecDuplicate(fs->U, &fs->F));
  PetscCall(VecDuplicate(fs->U, &fs->Fraw));
  PetscCall(DMCreateLocalVector(fs->dmU, &fs->Uloc));
  PetscCall(VecDuplicate(fs->Uloc, &fs->Floc));
  PetscCall(VecDuplicate(fs->Uloc, &fs->Uprev));
  PetscCall(VecDuplicate(fs->U, &fs->Uguess));
  PetscCall(VecDuplicate(fs->Uloc, &fs->Uhist[0]));
  PetscCall(VecDuplicate(fs->Uloc, &fs->Uhist[1]));
  PetscCall(FluidSetUpBoundary(fs));
  PetscCall(DMCreateMatrix(fs->dmU, &fs->A));
  PetscCall(MatSetOption(fs->A, MAT_KEEP_NONZERO_PATTERN, PETSC_TRUE));
  PetscCall(MatSetOption(fs->A, MAT_NO_OFF_PROC_ZERO_ROWS, PETSC_TRUE));
  PetscCall(MatSetOption(fs->A, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  for (PetscInt o = 0; o < fs->noutlets; o++) windkessel = windkessel || fs->outlet[o].model != FLUID_OUTLET_TRACTION;
  if (windkessel) {
    PetscInt m, n, M, N;
    PetscCall(MatGetLocalSize(fs->A, &m, &n));
    PetscCall(MatGetSize(fs->A, &M, &N));
    PetscCall(MatCreateShell(fs->comm, m, n, M, N, fs, &fs->J));
    PetscCall(MatShellSetOperation(fs->J, MATOP_MULT, (void (*)(void))FluidJacobianMult));
  } else {
    PetscCall(PetscObjectReference((PetscObject)fs->A));
    fs->J = fs->A;
  }
  PetscCall(FluidSetInitial(fs));

  PetscCall(SNESCreate(fs->comm, &fs->snes));
  PetscCall(SNESSetOptionsPrefix(fs->snes, "fluid_"));
  PetscCall(SNESSetFunction(fs->snes, fs->F, FluidFormFunction, fs));
  PetscCall(SNESSetJacobian(fs->snes, fs->J, fs->A, FluidFormJacobianPC, fs));
  PetscCall(SNESSetTolerances(fs->snes, 1e-14, 1e-6, 1e-12, 20, -1));
  /* at least one Newton step per solve: a block iteration's warm start (FluidInitialGuess) can lie within
     snes_atol of the slab's solution, and a solve that returned it unchanged would hide the interface's
     latest change from the coupler (IQN-ILS on the ICA study: 5.6 iterations per step instead of 2.8) */
  PetscCall(SNESSetForceIteration(fs->snes, PETSC_TRUE));
  PetscCall(SNESGetKSP(fs->snes, &ksp));
  PetscCall(FluidSetLinearSolverDefaults(fs, ksp));
  PetscCall(SNESSetFromOptions(fs->snes));
  /* the lag is counted by FluidFormJacobianPC; SNES reuses the preconditioner unless told otherwise */
  PetscCall(SNESGetLagPreconditioner(fs->snes, &fs->pc_lag));
  if (fs->pc_lag < 1) fs->pc_lag = PETSC_MAX_INT; /* -1: built once, at the first Newton step */
  fs->pc_age = fs->pc_lag;
  PetscCall(SNESSetLagPreconditioner(fs->snes, -1));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Queries the sub-solver options (-fluid_sub_*) that PETSc only reads when the preconditioner is
   built, so that FsiCheckOptionsLeft sees them: one Jacobian assembly and PCSetUp at t = 0. */
PetscErrorCode FluidSolverSetUpPreconditioner(FluidSolver fs)
{
  KSP       ksp;
  PC        pc;
  Mat       P;
  PetscBool gamg, aij;

  PetscFunctionBeginUser;
  PetscCall(FluidSolverBeginStep(fs, 0, 1));
  PetscCall(SNESGetKSP(fs->snes, &ksp));
  PetscCall(FluidFormJacobian(fs->snes, fs->U, fs->J, fs->A, fs));
  PetscCall(KSPGetPC(ksp, &pc));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCGAMG, &gamg));
  PetscCall(PetscObjectTypeCompareAny((PetscObject)fs->A, &aij, MATSEQAIJ, MATMPIAIJ, MATAIJ, ""));
  P = fs->A;
  if (gamg && !aij) { /* PCGAMG takes no BAIJ in PETSc 3.18: an AIJ copy, refreshed at each rebuild (FluidFormJacobianPC) */
    PetscCall(MatConvert(fs->A, MATAIJ, MAT_INITIAL_MATRIX, &P));
    PetscCall(MatSetOption(P, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
    PetscCall(SNESSetJacobian(fs->snes, fs->J, P, FluidFormJacobianPC, fs));
    PetscCall(MatDestroy(&P)); /* SNES holds it */
    PetscCall(SNESGetJacobian(fs->snes, NULL, &P, NULL, NULL));
  }
  PetscCall(KSPSetOperators(ksp, fs->J, P));
  PetscCall(KSPSetUp(ksp));
  PetscCall(KSPSetUpOnBlocks(ksp));
  fs->pc_age = fs->pc_lag; /* built at dt = 1 for the options check: the first Newton step builds it anew */
  fs->dt = 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ the step */
static PetscErrorCode FluidSetDirichletValues(FluidSolver fs)
{
  PetscFunctionBeginUser;
  for (PetscInt v = 0; v < fs->nv; v++) {
    if (fs->bc[v] == FLUID_BC_WALL) {
      for (PetscInt l = 0; l < 2; l++)
        for (PetscInt d = 0; d < 3; d++) fs->gval[8 * v + 4 * l + d] = (fs->Xn1[3 * v + d] - fs->Xn[3 * v + d]) / fs->dt + fs->wall_velocity[d];
    } else if (fs->bc[v] == FLUID_BC_INLET) {
      PetscReal u[3];
      for (PetscInt l = 0; l < 2; l++) {
        PetscCall(FluidInletVelocity(fs, v, fs->start_time + fs->t + l * fs->dt, u));
        for (PetscInt d = 0; d < 3; d++) fs->gval[8 * v + 4 * l + d] = u[d];
      }
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Prescribed motions (tests of the space-time geometry): displacement of vertex v at time t. */
static void FluidMotionDisplacement(FluidSolver fs, PetscInt v, PetscReal t, PetscReal d[3])
{
  const PetscReal *x = &fs->X0[3 * v], A = fs->motion_amplitude, T = fs->motion_period > 0 ? fs->motion_period : 1;
  PetscReal        r, s;
  d[0] = d[1] = d[2] = 0;
  if (fs->motion == FLUID_MOTION_INTERIOR) { /* interior nodes move smoothly and arbitrarily; boundary nodes stay */
    if (fs->bc[v] != FLUID_BC_NONE || fs->on_outlet[v] || fs->on_inlet[v]) return; /* a traction inlet's nodes have no Dirichlet bc */
    for (PetscInt k = 0; k < 3; k++) d[k] = A * PetscSinReal(2 * PETSC_PI * t / T + 1.7 * k) * PetscSinReal(4321.0 * x[(k + 1) % 3] / (fs->inlet.radius) + 13.0 * x[(k + 2) % 3] / fs->inlet.radius + k);
  } else if (fs->motion == FLUID_MOTION_RADIAL) { /* the wall moves radially by A sin(2 pi t/T) sin(pi s/L); every node scales with r/R */
    PetscReal e[3], amp;
    FluidPipeCoordinates(fs, x, &r, &s);
    amp = A * PetscSinReal(2 * PETSC_PI * t / T) * PetscSinReal(PETSC_PI * PetscClipInterval(s / fs->length, 0, 1)) / fs->inlet.radius;
    for (PetscInt k = 0; k < 3; k++) e[k] = x[k] - fs->inlet.centre[k] + s * fs->inlet.normal[k]; /* radial vector */
    for (PetscInt k = 0; k < 3; k++) d[k] = amp * e[k];
  }
}

PetscErrorCode FluidSolverBeginStep(FluidSolver fs, PetscReal t, PetscReal dt)
{
  const char *cf = FsiCaseFile() ? FsiCaseFile() : "the options";

  PetscFunctionBeginUser;
  PetscCheck(dt > 0, fs->comm, PETSC_ERR_USER_INPUT, "time_dt = %g in %s: must be positive", (double)dt, cf);
  fs->t      = t;
  fs->dt     = dt;
  fs->ctx.dt = dt;
  fs->newton_step = fs->linear_step = 0;
  fs->seconds_step = 0;
  fs->solves_in_step = 0;
  PetscCall(PetscArraycpy(fs->Xn1, fs->Xn, 3 * fs->nv));
  if (fs->motion != FLUID_MOTION_NONE) {
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal d[3];
      FluidMotionDisplacement(fs, v, fs->start_time + t + dt, d);
      for (PetscInt k = 0; k < 3; k++) fs->Xn1[3 * v + k] = fs->X0[3 * v + k] + d[k];
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverSetMeshPosition(FluidSolver fs, const PetscReal disp[])
{
  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < 3 * fs->nv; i++) fs->Xn[i] = fs->Xn1[i] = fs->X0[i] + disp[i];
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverSetMeshDisplacement(FluidSolver fs, const PetscReal disp[])
{
  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < 3 * fs->nv; i++) fs->Xn1[i] = fs->X0[i] + disp[i];
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Newton's initial guess on the slab into fs->U, Dirichlet values imposed. A block iteration's second
   and later solves of the same slab start from the last solution (fs->Uloc), which differs from the
   answer only by the interface's latest change. The first solve of a slab takes the t_n^+ level = u_n^-
   and extrapolates the t_{n+1}^- level (velocity and pressure) with the `predictor`: constant u_n^-,
   linear u_n^- + (dt / dt_n)(u_n^- - u_{n-1}^+) (the previous slab's line), or quadratic (the Lagrange
   parabola through the slab-end values u_n^-, u_{n-1}^-, u_{n-2}^-, the nodal values dG(1) is most
   accurate at; 3, -3, 1 for equal steps). With an extrapolation the t_n^+ level carries the previous
   slab's jump too, u_n^+ = u_n^- + (u_{n-1}^+ - u_{n-1}^-): on the curved benchmark pipe the jump is
   what the guess missed (initial residuals of the developed slabs 2-4e-8 with it, 5e-7 without, and
   1 Newton step instead of 2). In smooth periodic flow the guess is then O(dt), O(dt^2),
   O(dt^3) from the slab's solution: on the benchmark pipe (30k nodes, dt = 0.01 s, ICA waveform) the
   initial residual falls from 1.1-1.4e-7 (constant) to 0.7-6e-8 (quadratic) and Newton meets the ICA
   case's tolerance in one step instead of two (bench/fluid/README.md). In a transient that dG(1)
   damps within a slab (the curved pipe started from a straight pipe's profile) extrapolation is worse
   than the constant guess (2-4e-6 against 0.8e-6), so the extrapolated guess is taken only when its
   residual is the smaller of the two: two residual evaluations per slab, ~5% of a one-step slab. Only
   solved slabs count as history: the initial condition (an analytic profile, a state file) is not a
   dG(1) solution of this mesh, and a parabola through it amplified its mismatch 3x on the curved pipe
   (the third slab's Newton diverged). */
static PetscErrorCode FluidInitialGuess(FluidSolver fs)
{
  const PetscReal   h0 = fs->dt_prev[0], h1 = fs->dt_prev[1], x = fs->dt;
  PetscReal         w[3] = {1, 0, 0}; /* weights of u_n^-, u_{n-1}^-, u_{n-2}^- (linear: of u_n^-, u_{n-1}^+) */
  FluidPredictor    order = fs->predictor;
  PetscReal         nx, nc;

  PetscFunctionBeginUser;
  if (fs->solves_in_step > 0) { /* a block iteration's later solve: the last solution, new Dirichlet values */
    PetscScalar *u;
    PetscCall(VecGetArray(fs->Uloc, &u));
    for (PetscInt v = 0; v < fs->nv; v++)
      if (fs->bc[v] != FLUID_BC_NONE)
        for (PetscInt l = 0; l < 2; l++)
          for (PetscInt c = 0; c < 3; c++) u[8 * v + 4 * l + c] = fs->gval[8 * v + 4 * l + c];
    PetscCall(VecRestoreArray(fs->Uloc, &u));
    PetscCall(DMLocalToGlobal(fs->dmU, fs->Uloc, INSERT_VALUES, fs->U));
    fs->solves_in_step++;
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  if (order == FLUID_PREDICTOR_QUADRATIC && fs->nsolved < 3) order = FLUID_PREDICTOR_LINEAR;
  if (order == FLUID_PREDICTOR_LINEAR && fs->nsolved < 1) order = FLUID_PREDICTOR_CONSTANT;
  if (order == FLUID_PREDICTOR_LINEAR) {
    w[0] = 1 + x / h0;
    w[1] = -x / h0;
  } else if (order == FLUID_PREDICTOR_QUADRATIC) { /* nodes 0, -h0, -h0 - h1, evaluated at x */
    const PetscReal x1 = -h0, x2 = -h0 - h1;
    w[0] = (x - x1) * (x - x2) / (x1 * x2);
    w[1] = x * (x - x2) / (x1 * (x1 - x2));
    w[2] = x * (x - x1) / (x2 * (x2 - x1));
  }
  for (PetscInt pass = 0; pass < (order == FLUID_PREDICTOR_CONSTANT ? 1 : 2); pass++) {
    const FluidPredictor o = pass ? FLUID_PREDICTOR_CONSTANT : order;
    const PetscScalar   *up, *uh0, *uh1;
    PetscScalar         *u;
    PetscCall(VecGetArrayRead(fs->Uprev, &up));
    PetscCall(VecGetArrayRead(fs->Uhist[0], &uh0));
    PetscCall(VecGetArrayRead(fs->Uhist[1], &uh1));
    PetscCall(VecGetArray(fs->Uloc, &u));
    for (PetscInt v = 0; v < fs->nv; v++)
      for (PetscInt l = 0; l < 2; l++)
        for (PetscInt c = 0; c < 4; c++) {
          const PetscInt i = 8 * v + 4 * l + c, e = 8 * v + 4 + c; /* e: the t^- slot */
          if (c < 3 && fs->bc[v] != FLUID_BC_NONE) u[i] = fs->gval[i];
          else if (o == FLUID_PREDICTOR_CONSTANT) u[i] = up[e];
          else if (!l) u[i] = up[e] + (fs->nsolved >= 2 ? up[8 * v + c] - uh0[e] : 0.0); /* u_n^- + [u]_{n-1} */
          else if (o == FLUID_PREDICTOR_LINEAR) u[i] = w[0] * up[e] + w[1] * up[8 * v + c];
          else u[i] = w[0] * up[e] + w[1] * uh0[e] + w[2] * uh1[e];
        }
    PetscCall(VecRestoreArray(fs->Uloc, &u));
    PetscCall(VecRestoreArrayRead(fs->Uhist[1], &uh1));
    PetscCall(VecRestoreArrayRead(fs->Uhist[0], &uh0));
    PetscCall(VecRestoreArrayRead(fs->Uprev, &up));
    if (order == FLUID_PREDICTOR_CONSTANT) {
      PetscCall(DMLocalToGlobal(fs->dmU, fs->Uloc, INSERT_VALUES, fs->U));
      break;
    }
    /* pass 0: the extrapolated guess into fs->U; pass 1: the constant one into fs->Uguess */
    PetscCall(DMLocalToGlobal(fs->dmU, fs->Uloc, INSERT_VALUES, pass ? fs->Uguess : fs->U));
    PetscCall(FluidFormFunction(fs->snes, pass ? fs->Uguess : fs->U, fs->F, fs));
    PetscCall(VecNorm(fs->F, NORM_2, pass ? &nc : &nx));
  }
  if (order != FLUID_PREDICTOR_CONSTANT) {
    PetscCall(PetscInfo(fs->snes, "slab %" PetscInt_FMT ": initial residual %g extrapolated (%s), %g constant\n", fs->step, (double)nx, FluidPredictors[order], (double)nc));
    if (nc < nx) PetscCall(VecCopy(fs->Uguess, fs->U));
    else fs->extrapolated++;
  }
  fs->solves_in_step++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverSolveStep(FluidSolver fs)
{
  SNESConvergedReason reason;
  PetscInt            its, lits;
  PetscLogDouble      t0, t1;
  PetscReal           fnorm;

  PetscFunctionBeginUser;
  PetscCall(PetscTime(&t0));
  PetscCall(PetscLogEventBegin(fs->ev_solve, 0, 0, 0, 0));
  PetscCall(FluidSetDirichletValues(fs));
  PetscCall(FluidOutletGeometry(fs));
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet *out = &fs->outlet[o];
    if (out->model != FLUID_OUTLET_TRACTION) PetscCall(FsiWindkesselStep(&out->wk, &out->state_n, 0, fs->dt, NULL, &out->dpdq, NULL));
  }
  PetscCall(FluidInitialGuess(fs));
  {
    /* Newton's full steps (line search basic: the coupled cases', whose later block-iteration solves start
       at round-off, where a backtracking search has nothing to decrease) can leave a slab whose guess lies
       outside their reach: the seed-size ICA's first elastic slab after a one-cycle start-up, at the end of
       that cycle's diastole, went 9.3e-8 -> 1.3e-6 -> ... -> 1.2e-2 (DIVERGED_DTOL), also with GMRES to
       1e-10. Such a solve runs again from the same guess with the backtracking line search (the rigid
       scene's default), which takes it there in 3 steps (9.3e-8 -> 8.5e-8 at lambda 0.1 -> 7.0e-8 -> 1.9e-8). */
    SNESLineSearch ls;
    const char    *lstype;
    PetscBool      basic;
    PetscInt       its0 = 0, lits0 = 0;
    PetscCall(SNESGetLineSearch(fs->snes, &ls));
    PetscCall(SNESLineSearchGetType(ls, &lstype));
    PetscCall(PetscStrcmp(lstype, SNESLINESEARCHBASIC, &basic));
    if (basic) {
      if (!fs->Uretry) PetscCall(VecDuplicate(fs->U, &fs->Uretry));
      PetscCall(VecCopy(fs->U, fs->Uretry));
    }
    PetscCall(SNESSolve(fs->snes, NULL, fs->U));
    PetscCall(SNESGetConvergedReason(fs->snes, &reason));
    if (reason < 0 && basic && reason != SNES_DIVERGED_FUNCTION_DOMAIN) {
      PetscCall(SNESGetIterationNumber(fs->snes, &its0));
      PetscCall(SNESGetLinearSolveIterations(fs->snes, &lits0));
      PetscCall(PetscPrintf(fs->comm, "fsi-fluid: note: Newton's full steps diverged at step %" PetscInt_FMT " (t = %g s, %s after %" PetscInt_FMT " iterations): the slab is solved again from the same guess with a backtracking line search\n", fs->step, (double)(fs->start_time + fs->t), SNESConvergedReasons[reason], its0));
      PetscCall(VecCopy(fs->Uretry, fs->U));
      PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHBT));
      PetscCall(SNESSolve(fs->snes, NULL, fs->U));
      PetscCall(SNESGetConvergedReason(fs->snes, &reason));
      PetscCall(SNESLineSearchSetType(ls, SNESLINESEARCHBASIC));
      fs->retries++;
    }
    PetscCall(SNESGetIterationNumber(fs->snes, &its));
    PetscCall(SNESGetLinearSolveIterations(fs->snes, &lits));
    its += its0;
    lits += lits0;
  }
  PetscCall(SNESGetFunctionNorm(fs->snes, &fnorm));
  PetscCheck(reason > 0, fs->comm, PETSC_ERR_NOT_CONVERGED, "Newton on the space-time slab did not converge at step %" PetscInt_FMT " (t = %g s): %s after %" PetscInt_FMT " iterations, residual %g (options -fluid_snes_*, -fluid_ksp_*)", fs->step, (double)(fs->start_time + fs->t), SNESConvergedReasons[reason], its, (double)fnorm);
  PetscCheck(!PetscIsInfOrNanReal(fnorm), fs->comm, PETSC_ERR_FP, "NaN in the fluid residual at step %" PetscInt_FMT, fs->step);
  fs->newton_step += its;
  fs->linear_step += lits;
  if (fs->solves_in_step == 1) {
    fs->first_solve_newton = its;
    if (fs->kept_this_slab && its > 1) fs->keep_failed_slab = fs->step; /* not again for 4 slabs */
    fs->kept_this_slab = PETSC_FALSE;
  }
  /* the residual at the solution, for the reaction force (and the Windkessel state): SNES's last
     evaluation is normally there already (Newton's line search ends at the accepted iterate) */
  {
    Vec       at;
    PetscBool same = PETSC_FALSE;
    PetscCall(PetscObjectQuery((PetscObject)fs->Fraw, "FluidResidualAt", (PetscObject *)&at));
    if (at) PetscCall(VecEqual(at, fs->U, &same));
    if (!same) PetscCall(FluidFormFunction(fs->snes, fs->U, fs->F, fs));
  }
  PetscCall(DMGlobalToLocal(fs->dmU, fs->U, INSERT_VALUES, fs->Uloc));
  PetscCall(FluidWallPost(fs));
  PetscCall(PetscLogEventEnd(fs->ev_solve, 0, 0, 0, 0));
  PetscCall(PetscTime(&t1));
  fs->seconds_step += t1 - t0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverGetWallForce(FluidSolver fs, PetscReal force[])
{
  PetscFunctionBeginUser;
  PetscCall(PetscArraycpy(force, fs->force, 3 * fs->nwall));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverGetWallNodes(FluidSolver fs, PetscInt *n, const PetscInt **vertices, const PetscInt **gids, const PetscReal **coords)
{
  PetscFunctionBeginUser;
  if (n) *n = fs->nwall;
  if (vertices) *vertices = fs->wall_vertices;
  if (gids) *gids = fs->wall_gids;
  if (coords) *coords = fs->wall_coords;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverGetDM(FluidSolver fs, DM *dm, PetscInt *nv)
{
  PetscFunctionBeginUser;
  if (dm) *dm = fs->dm;
  if (nv) *nv = fs->nv;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverAcceptStep(FluidSolver fs, FluidStepReport *rep)
{
  PetscFunctionBeginUser;
  PetscCall(VecCopy(fs->Uhist[0], fs->Uhist[1]));
  PetscCall(VecCopy(fs->Uprev, fs->Uhist[0]));
  PetscCall(VecCopy(fs->Uloc, fs->Uprev));
  PetscCall(FluidReport(fs, rep)); /* before t_n's positions and outlet states give way to t_{n+1}'s: it needs both */
  PetscCall(PetscArraycpy(fs->Xn, fs->Xn1, 3 * fs->nv));
  fs->dt_prev[1] = fs->dt_prev[0];
  fs->dt_prev[0] = fs->dt;
  fs->nsolved++;
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet *out = &fs->outlet[o];
    if (out->model == FLUID_OUTLET_TRACTION) continue;
    out->state_n = out->state_next;
    out->p_n     = out->p_next;
  }
  fs->step++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverDestroy(FluidSolver *pfs)
{
  FluidSolver fs = *pfs;

  PetscFunctionBeginUser;
  if (!fs) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(SNESDestroy(&fs->snes));
  PetscCall(MatDestroy(&fs->J));
  PetscCall(MatDestroy(&fs->A));
  PetscCall(VecDestroy(&fs->U));
  PetscCall(VecDestroy(&fs->F));
  PetscCall(VecDestroy(&fs->Fraw));
  PetscCall(VecDestroy(&fs->Uloc));
  PetscCall(VecDestroy(&fs->Floc));
  PetscCall(VecDestroy(&fs->Uprev));
  PetscCall(VecDestroy(&fs->Uguess));
  PetscCall(VecDestroy(&fs->Uretry));
  PetscCall(VecDestroy(&fs->Uhist[0]));
  PetscCall(VecDestroy(&fs->Uhist[1]));
  PetscCall(VecDestroy(&fs->inlet.c));
  PetscCall(VecDestroy(&fs->inlet.bt));
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    PetscCall(VecDestroy(&fs->outlet[o].c));
    PetscCall(VecDestroy(&fs->outlet[o].b0));
    PetscCall(VecDestroy(&fs->outlet[o].b1));
  }
  PetscCall(PetscFree(fs->inlet.uhat));
  PetscCall(PetscFree(fs->conn));
  PetscCall(PetscFree4(fs->X0, fs->Xn, fs->Xn1, fs->owned));
  PetscCall(PetscFree(fs->state_mesh_disp));
  PetscCall(PetscFree(fs->state_wss));
  PetscCall(PetscFree3(fs->bc, fs->on_outlet, fs->on_inlet));
  PetscCall(PetscFree(fs->row));
  PetscCall(PetscFree3(fs->dir_local, fs->dir_row, fs->dir_global));
  PetscCall(PetscFree(fs->gval));
  PetscCall(PetscFree(fs->wall_vertices));
  PetscCall(PetscFree(fs->wall_gids));
  PetscCall(PetscFree(fs->wall_coords));
  PetscCall(PetscFree3(fs->force, fs->wss, fs->wall_weights));
  PetscCall(PetscFree2(fs->outlet_n, fs->outlet_a));
  PetscCall(DMDestroy(&fs->dmU));
  PetscCall(DMDestroy(&fs->dm));
  PetscCall(PetscFree(fs));
  *pfs = NULL;
  PetscFunctionReturn(PETSC_SUCCESS);
}
