/* The wall solver: setup from options, assembly by element loops on DMPlex, Newmark-beta and Newton. */
#include "solid.h"
#include "fsimesh.h"
#include "fsioutput.h"
#include "fsistate.h"
#include "fsiparticipant.h" /* FsiOptionOrigin */
#include <petscsf.h>
#include <petsctime.h>
#include <limits.h>

#define SOLID_MAX_GROUPS 16
#define SOLID_NAME_LEN 256

struct _p_FsiSolid {
  MPI_Comm comm;
  char mesh_file[PETSC_MAX_PATH_LEN];
  char interface_group[SOLID_NAME_LEN], pressure_group[SOLID_NAME_LEN], support_group[SOLID_NAME_LEN];
  PetscReal support_stiffness; /* Pa/m: traction -k u on support_group (surrounding tissue) */
  Vec support;                 /* k times the lumped nodal area of support_group, per displacement unknown */
  char *fixed[4][SOLID_MAX_GROUPS]; /* all components, x, y, z */
  PetscInt nfixed[4];
  PetscReal E, nu, rho, pressure;
  SolidElementCtx ectx;
  PetscReal beta, gamma;
  PetscBool is_static, compute_energy;
  PetscReal newton_rtol, newton_atol;
  PetscBool newton_monitor;
  PetscInt newton_max_it, output_every;
  PetscInt tangent; /* 0 full Newton, 1 tangent once per solve, 2 frozen while dt stays */
  PetscBool have_factor;
  PetscReal factor_dt;
  PetscReal sine[3]; /* amplitude, length, direction of the initial quarter-sine displacement */
  PetscBool have_sine;

  DM dm;
  PetscSection section;
  PetscInt ndof, nen, vStart, vEnd, cStart, cEnd;
  PetscInt *cell_off;   /* per cell, nen local offsets of its vertices' dofs (closure order) */
  PetscReal *cell_X;    /* per cell, nen x 3 reference coordinates (the same order) */
  DMPolytopeType ct;
  Mat J, M;
  KSP ksp, ksp_mass, ksp_prestress; /* ksp_prestress: made at set-up (its options are read there), used once */
  PetscInt lu_max_size; /* default tangent solver: LU up to this many unknowns, AMG above */
  IS is_u, is_p;        /* mixed form: displacement and pressure dofs (for fieldsplit) */
  Vec Y, Yn, V, Vn, A, An, Fext, Fif, G, dY, Yloc, Gloc;
  PetscBool have_a0;
  PetscInt niface, *iface_vertex, *iface_gid;
  PetscBool iface_prestress, have_f0; /* interface_prestress: the first interface load is carried by a prestress */
  PetscReal *f0;
  PetscBool prestress_stiffness; /* the prestress as a stress field with its geometric stiffness (svk) */
  Vec U0loc;                     /* its displacement u0 (local; NULL until the first step is accepted) */
  PetscInt npface, *pface; /* faces of the pressure group and the wall's side of each */
  PetscReal *psign;
  PetscBool follower;
  PetscReal *iface_xyz;
  FsiSolidStats stats;
  PetscInt step, step0; /* steps accepted (a continued run: from max(1, the state's step)), and at this run's start */
  PetscInt history0;    /* a continued run: the history's steps before it (common/fsistate.h) */
  FsiOutput out;
  FsiCsv csv;
  PetscBool setup;
  PetscLogEvent ev_assemble, ev_solve;
};

PetscErrorCode FsiSolidCreate(MPI_Comm comm, FsiSolid *sp)
{
  FsiSolid s;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&s));
  s->comm            = comm;
  s->E               = 1.0e6;
  s->nu              = 0.49;
  s->rho             = 1000.0;
  s->beta            = 0.3225;
  s->gamma           = 0.6;
  s->prestress_stiffness = PETSC_TRUE;
  s->newton_rtol     = 1e-9;
  s->newton_atol     = -1; /* default: the round-off level of the residual, at setup */
  s->newton_max_it   = 25;
  s->lu_max_size     = 10000;
  s->compute_energy  = PETSC_TRUE;
  s->ectx.model      = SOLID_MODEL_SVK;
  s->ectx.form       = SOLID_FORM_AUTO;
  s->ectx.stab_alpha = 0.1;
  PetscCall(PetscLogEventRegister("SolidAssemble", KSP_CLASSID, &s->ev_assemble));
  PetscCall(PetscLogEventRegister("SolidSolve", KSP_CLASSID, &s->ev_solve));
  *sp = s;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidSetMeshFile(FsiSolid s, const char file[])
{
  PetscFunctionBeginUser;
  PetscCall(PetscStrncpy(s->mesh_file, file, sizeof(s->mesh_file)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidSetFromOptions(FsiSolid s)
{
  const char *fixed_names[4] = {"-fixed", "-fixed_x", "-fixed_y", "-fixed_z"};
  PetscInt nsine             = 3;

  PetscFunctionBeginUser;
  PetscOptionsBegin(s->comm, "solid_", "Arterial wall (Total-Lagrangian St.Venant-Kirchhoff, Newmark-beta)", NULL);
  PetscCall(PetscOptionsString("-mesh", "Gmsh mesh of the wall", NULL, s->mesh_file, s->mesh_file, sizeof(s->mesh_file),
                               NULL));
  PetscCall(PetscOptionsReal("-E", "Young's modulus (Pa)", NULL, s->E, &s->E, NULL));
  PetscCall(PetscOptionsReal("-nu", "Poisson's ratio", NULL, s->nu, &s->nu, NULL));
  PetscCall(PetscOptionsReal("-rho", "Density (kg/m^3)", NULL, s->rho, &s->rho, NULL));
  PetscCall(PetscOptionsEnum("-model", "Material model", NULL, SolidModelNames, (PetscEnum)s->ectx.model,
                             (PetscEnum *)&s->ectx.model, NULL));
  PetscCall(PetscOptionsEnum("-formulation", "Element formulation (auto: sri on hexahedra, mixed on tetrahedra)", NULL,
                             SolidFormulationNames, (PetscEnum)s->ectx.form, (PetscEnum *)&s->ectx.form, NULL));
  PetscCall(PetscOptionsReal("-stabilization", "Pressure stabilisation alpha of the mixed tetrahedron", NULL,
                             s->ectx.stab_alpha, &s->ectx.stab_alpha, NULL));
  PetscCall(PetscOptionsReal("-newmark_beta", "Newmark beta", NULL, s->beta, &s->beta, NULL));
  PetscCall(PetscOptionsReal("-newmark_gamma", "Newmark gamma", NULL, s->gamma, &s->gamma, NULL));
  PetscCall(
      PetscOptionsBool("-static", "Static equilibrium per step (no inertia)", NULL, s->is_static, &s->is_static, NULL));
  for (PetscInt k = 0; k < 4; k++) {
    s->nfixed[k] = SOLID_MAX_GROUPS;
    PetscCall(PetscOptionsStringArray(fixed_names[k], "Physical groups held fixed (all components, or x, y, z)", NULL,
                                      s->fixed[k], &s->nfixed[k], NULL));
  }
  PetscCall(PetscOptionsReal("-pressure", "Pressure (Pa) on -solid_pressure_group, pushing into the wall", NULL,
                             s->pressure, &s->pressure, NULL));
  s->follower = s->ectx.model == SOLID_MODEL_SVK ? PETSC_TRUE : PETSC_FALSE;
  PetscCall(PetscOptionsBool("-pressure_follower",
                             "Pressure on the current configuration (default for svk; dead load for linear)", NULL,
                             s->follower, &s->follower, NULL));
  PetscCall(PetscOptionsString("-pressure_group", "Surface group loaded by -solid_pressure", NULL, s->pressure_group,
                               s->pressure_group, sizeof(s->pressure_group), NULL));
  PetscCall(PetscOptionsString("-support_group", "surface group held by an elastic support (surrounding tissue)", NULL,
                               s->support_group, s->support_group, sizeof(s->support_group), NULL));
  PetscCall(PetscOptionsReal("-support_stiffness", "elastic support: traction -k u on support_group (Pa/m)", NULL,
                             s->support_stiffness, &s->support_stiffness, NULL));
  PetscCall(PetscOptionsBool("-interface_prestress",
                             "the reference geometry is in equilibrium with the first step's interface load (a prestress)",
                             NULL, s->iface_prestress, &s->iface_prestress, NULL));
  PetscCall(PetscOptionsBool("-interface_prestress_stiffness",
                             "svk: the prestress is a stress field with its geometric stiffness (false: a constant nodal force only)",
                             NULL, s->prestress_stiffness, &s->prestress_stiffness, NULL));
  PetscCall(PetscOptionsString("-interface", "Surface group of the fluid-solid interface", NULL, s->interface_group,
                               s->interface_group, sizeof(s->interface_group), NULL));
  PetscCall(PetscOptionsReal("-newton_rtol", "Newton: relative residual tolerance", NULL, s->newton_rtol,
                             &s->newton_rtol, NULL));
  PetscCall(PetscOptionsReal("-newton_atol", "Newton: absolute residual tolerance (N)", NULL, s->newton_atol,
                             &s->newton_atol, NULL));
  PetscCall(PetscOptionsBool("-newton_monitor", "Newton: print the residual norm of every iteration", NULL,
                             s->newton_monitor, &s->newton_monitor, NULL));
  PetscCall(
      PetscOptionsInt("-newton_max_it", "Newton: maximum iterations", NULL, s->newton_max_it, &s->newton_max_it, NULL));
  {
    static const char *const tangents[] = {"full", "step", "frozen", "SolidTangent", "SOLID_TANGENT_", NULL};
    PetscCall(PetscOptionsEnum(
        "-newton_tangent",
        "Tangent: new every iteration (full), once per step solve (step), or kept while dt stays (frozen: "
        "exact for the linear model)",
        NULL, tangents, (PetscEnum)s->tangent, (PetscEnum *)&s->tangent, NULL));
  }
  PetscCall(
      PetscOptionsInt("-lu_max_size",
                      "Default tangent solver: LU (MUMPS) up to this many unknowns, GMRES + AMG on the rigid-body "
                      "modes above (displacement forms; the mixed form always gets LU)",
                      NULL, s->lu_max_size, &s->lu_max_size, NULL));
  PetscCall(PetscOptionsInt("-output_every", "Write fields every n steps (0: at the end only)", NULL, s->output_every,
                            &s->output_every, NULL));
  { /* the fluid's and the mesh motion's key, where 0 means no fields: the wall's has its own name */
    PetscBool other;
    PetscCall(PetscOptionsHasName(NULL, NULL, "-solid_output_interval", &other));
    PetscCheck(!other, s->comm, PETSC_ERR_USER_INPUT,
               "solid_output_interval %s: the wall's key is solid: {output_every: N} (fields every N steps; 0: at the end only)",
               FsiOptionOrigin("solid_output_interval"));
  }
  PetscCall(PetscOptionsBool("-energy", "Compute the energy every step (CSV)", NULL, s->compute_energy,
                             &s->compute_energy, NULL));
  PetscCall(PetscOptionsRealArray("-initial_displacement_sine",
                                  "Initial u_d = A sin(pi X_d / (2 L)): A,L,d (first mode of a clamped-free bar)", NULL,
                                  s->sine, &nsine, &s->have_sine));
  PetscOptionsEnd();

  /* each message names the key and where it was given (FsiOptionOrigin: the case file or the command line) */
  PetscCheck(s->E > 0, s->comm, PETSC_ERR_USER_INPUT, "solid_E = %g (%s): Young's modulus must be positive (Pa)", (double)s->E,
             FsiOptionOrigin("solid_E"));
  PetscCheck(s->nu > -1.0 && s->nu < 0.5, s->comm, PETSC_ERR_USER_INPUT,
             "solid_nu = %g (%s): Poisson's ratio must lie in (-1, 0.5)", (double)s->nu, FsiOptionOrigin("solid_nu"));
  PetscCheck(s->rho > 0, s->comm, PETSC_ERR_USER_INPUT, "solid_rho = %g (%s): the density must be positive (kg/m^3)",
             (double)s->rho, FsiOptionOrigin("solid_rho"));
  /* the implicit Newmark scheme is unconditionally stable for gamma >= 1/2 and beta >= (gamma + 1/2)^2 / 4
     (the seed's 0.3225 / 0.6: 0.3025; the trapezoidal rule 0.25 / 0.5); outside, a step size that works on
     one mesh blows up on a finer one */
  PetscCheck(s->gamma >= 0.5 && s->beta >= 0.25 * PetscSqr(s->gamma + 0.5) * (1 - 1e-12), s->comm, PETSC_ERR_USER_INPUT,
             "solid_newmark_beta = %g (%s) and solid_newmark_gamma = %g (%s): need gamma >= 1/2 and beta >= (gamma + 1/2)^2 / 4 = %g "
             "for an unconditionally stable step (the seed's 0.3225 and 0.6)",
             (double)s->beta, FsiOptionOrigin("solid_newmark_beta"), (double)s->gamma, FsiOptionOrigin("solid_newmark_gamma"),
             (double)(0.25 * PetscSqr(s->gamma + 0.5)));
  PetscCheck(s->ectx.stab_alpha >= 0, s->comm, PETSC_ERR_USER_INPUT, "solid_stabilization = %g (%s): must not be negative",
             (double)s->ectx.stab_alpha, FsiOptionOrigin("solid_stabilization"));
  PetscCheck(!s->have_sine || nsine == 3, s->comm, PETSC_ERR_USER_INPUT,
             "solid_initial_displacement_sine (%s) takes 3 values A,L,d, not %" PetscInt_FMT,
             FsiOptionOrigin("solid_initial_displacement_sine"), nsine);
  PetscCheck(!s->have_sine || (s->sine[1] > 0 && s->sine[2] >= 0 && s->sine[2] < 3), s->comm, PETSC_ERR_USER_INPUT,
             "solid_initial_displacement_sine = %g,%g,%g (%s): needs L > 0 and d in 0..2", (double)s->sine[0], (double)s->sine[1],
             (double)s->sine[2], FsiOptionOrigin("solid_initial_displacement_sine"));
  PetscCheck(s->support_stiffness >= 0, s->comm, PETSC_ERR_USER_INPUT, "solid_support_stiffness = %g: must not be negative (Pa/m)",
             (double)s->support_stiffness);
  PetscCheck(s->support_stiffness == 0 || s->support_group[0], s->comm, PETSC_ERR_USER_INPUT,
             "solid_support_stiffness is set but solid_support_group (the supported surface) is not");
  PetscCheck(s->pressure == 0 || s->pressure_group[0], s->comm, PETSC_ERR_USER_INPUT,
             "solid: pressure %g given without pressure_group", (double)s->pressure);
  s->ectx.lambda = s->E * s->nu / ((1 + s->nu) * (1 - 2 * s->nu));
  s->ectx.mu     = s->E / (2 * (1 + s->nu));
  s->ectx.rho    = s->rho;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Constrained components per point, made consistent across ranks through the point SF. */
static PetscErrorCode FsiSolidFixedMask(FsiSolid s, PetscInt pStart, PetscInt pEnd, PetscInt mask[])
{
  const PetscInt bits[4] = {7, 1, 2, 4};
  PetscSF sf;
  PetscInt *red;

  PetscFunctionBeginUser;
  for (PetscInt p = pStart; p < pEnd; p++) mask[p - pStart] = 0;
  for (PetscInt k = 0; k < 4; k++)
    for (PetscInt g = 0; g < s->nfixed[k]; g++) {
      DMLabel label;
      IS values;
      PetscInt nv;
      const PetscInt *v;
      PetscCall(FsiMeshCheckGroup(s->dm, s->fixed[k][g]));
      PetscCall(DMGetLabel(s->dm, s->fixed[k][g], &label));
      if (!label) continue;
      PetscCall(DMLabelGetValueIS(label, &values));
      PetscCall(ISGetLocalSize(values, &nv));
      PetscCall(ISGetIndices(values, &v));
      for (PetscInt i = 0; i < nv; i++) {
        IS stratum;
        PetscInt np;
        const PetscInt *pts;
        PetscCall(DMLabelGetStratumIS(label, v[i], &stratum));
        if (!stratum) continue;
        PetscCall(ISGetLocalSize(stratum, &np));
        PetscCall(ISGetIndices(stratum, &pts));
        for (PetscInt j = 0; j < np; j++) {
          PetscInt *closure = NULL, nc;
          PetscCall(DMPlexGetTransitiveClosure(s->dm, pts[j], PETSC_TRUE, &nc, &closure));
          for (PetscInt c = 0; c < nc; c++) {
            PetscInt q = closure[2 * c];
            if (q >= s->vStart && q < s->vEnd) mask[q - pStart] |= bits[k];
          }
          PetscCall(DMPlexRestoreTransitiveClosure(s->dm, pts[j], PETSC_TRUE, &nc, &closure));
        }
        PetscCall(ISRestoreIndices(stratum, &pts));
        PetscCall(ISDestroy(&stratum));
      }
      PetscCall(ISRestoreIndices(values, &v));
      PetscCall(ISDestroy(&values));
    }
  PetscCall(DMGetPointSF(s->dm, &sf));
  PetscCall(PetscMalloc1(pEnd - pStart, &red));
  PetscCall(PetscArraycpy(red, mask, pEnd - pStart));
  PetscCall(PetscSFReduceBegin(sf, MPIU_INT, mask, red, MPI_BOR));
  PetscCall(PetscSFReduceEnd(sf, MPIU_INT, mask, red, MPI_BOR));
  PetscCall(PetscSFBcastBegin(sf, MPIU_INT, red, mask, MPI_REPLACE));
  PetscCall(PetscSFBcastEnd(sf, MPIU_INT, red, mask, MPI_REPLACE));
  /* roots keep the reduced value too */
  for (PetscInt p = pStart; p < pEnd; p++) mask[p - pStart] |= red[p - pStart];
  PetscCall(PetscFree(red));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiSolidCreateSection(FsiSolid s)
{
  PetscInt pStart, pEnd, *mask, nconstrained = 0, total;

  PetscFunctionBeginUser;
  PetscCall(DMPlexGetChart(s->dm, &pStart, &pEnd));
  PetscCall(PetscMalloc1(pEnd - pStart, &mask));
  PetscCall(FsiSolidFixedMask(s, pStart, pEnd, mask));
  PetscCall(PetscSectionCreate(s->comm, &s->section));
  PetscCall(PetscSectionSetNumFields(s->section, 1));
  PetscCall(PetscSectionSetFieldComponents(s->section, 0, s->ndof));
  PetscCall(PetscSectionSetFieldName(s->section, 0, s->ndof == 4 ? "displacement_pressure" : "displacement"));
  PetscCall(PetscSectionSetChart(s->section, pStart, pEnd));
  for (PetscInt v = s->vStart; v < s->vEnd; v++) {
    PetscInt nc = 0;
    for (PetscInt d = 0; d < 3; d++) nc += (mask[v - pStart] >> d) & 1;
    PetscCall(PetscSectionSetDof(s->section, v, s->ndof));
    PetscCall(PetscSectionSetFieldDof(s->section, v, 0, s->ndof));
    if (nc) {
      PetscCall(PetscSectionSetConstraintDof(s->section, v, nc));
      PetscCall(PetscSectionSetFieldConstraintDof(s->section, v, 0, nc));
    }
  }
  PetscCall(PetscSectionSetUp(s->section));
  for (PetscInt v = s->vStart; v < s->vEnd; v++) {
    PetscInt idx[3], nc = 0;
    for (PetscInt d = 0; d < 3; d++)
      if ((mask[v - pStart] >> d) & 1) idx[nc++] = d;
    if (nc) {
      PetscCall(PetscSectionSetConstraintIndices(s->section, v, idx));
      PetscCall(PetscSectionSetFieldConstraintIndices(s->section, v, 0, idx));
      nconstrained += nc;
    }
  }
  PetscCall(PetscFree(mask));
  PetscCall(MPIU_Allreduce(&nconstrained, &total, 1, MPIU_INT, MPI_SUM, s->comm));
  PetscCheck(total > 0 || !s->is_static, s->comm, PETSC_ERR_USER_INPUT,
             "solid: a static problem needs fixed groups (options fixed, fixed_x, fixed_y, fixed_z)");
  PetscCall(DMSetLocalSection(s->dm, s->section));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The cells' vertex dof offsets and reference coordinates, once: the section has dofs on vertices only
   and no closure permutation, so DMPlexVecGetClosure / DMPlexVecSetClosure would visit exactly these
   entries in this order; the element loop then reads and adds by index (the closures cost about 4 us
   per tetrahedron, most of a residual assembly: 0.1 s for 23,000 tetrahedra, cases/bifurcation). */
static PetscErrorCode FsiSolidCellCache(FsiSolid s)
{
  PetscInt nc = s->cEnd - s->cStart, verts[SOLID_MAX_NEN], nv;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc2(nc * s->nen, &s->cell_off, nc * s->nen * 3, &s->cell_X));
  for (PetscInt c = s->cStart; c < s->cEnd; c++) {
    PetscCall(FsiMeshGetPointVertices(s->dm, c, &nv, verts, &s->cell_X[(c - s->cStart) * s->nen * 3]));
    PetscCheck(nv == s->nen, PETSC_COMM_SELF, PETSC_ERR_PLIB, "solid: cell %" PetscInt_FMT " has %" PetscInt_FMT " vertices, not %" PetscInt_FMT, c, nv, s->nen);
    for (PetscInt a = 0; a < nv; a++) PetscCall(PetscSectionGetOffset(s->section, verts[a], &s->cell_off[(c - s->cStart) * s->nen + a]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Cell c's reference coordinates X (nen x 3), if X, and, if u, its nodal unknowns (nen x ndof) from the local array y. */
static void FsiSolidCellData(FsiSolid s, PetscInt c, const PetscScalar *y, PetscReal X[], PetscReal u[])
{
  const PetscInt  *off = &s->cell_off[(c - s->cStart) * s->nen];
  const PetscReal *x   = &s->cell_X[(c - s->cStart) * s->nen * 3];

  if (X)
    for (PetscInt i = 0; i < 3 * s->nen; i++) X[i] = x[i];
  if (u)
    for (PetscInt a = 0; a < s->nen; a++)
      for (PetscInt k = 0; k < s->ndof; k++) u[a * s->ndof + k] = PetscRealPart(y[off[a] + k]);
}

static void FsiSolidElement(FsiSolid s, const PetscReal X[], const PetscReal u[], const PetscReal u0[], PetscReal R[],
                            PetscReal K[], SolidElementInfo *info)
{
  if (s->ectx.form == SOLID_FORM_MIXED)
    SolidElementMixedTet(&s->ectx, X, u, u0, R, K, info);
  else
    SolidElementDisplacement(&s->ectx, s->nen, X, u, u0, R, K, info);
}

/* Cell c's prestress displacement (nen x ndof) from the local array y0, or NULL where there is none. */
static const PetscReal *FsiSolidCellPrestress(FsiSolid s, PetscInt c, const PetscScalar *y0, PetscReal u0[])
{
  if (!y0) return NULL;
  FsiSolidCellData(s, c, y0, NULL, u0);
  return u0;
}

/* Internal force vector Fint(Y) (global) and, if K, the tangent stiffness; energy if wanted. */
static PetscErrorCode FsiSolidAssemble(FsiSolid s, Vec Y, Vec Fint, Mat K, PetscReal *energy)
{
  PetscReal X[3 * SOLID_MAX_NEN], u[SOLID_MAX_EDOF], u0[SOLID_MAX_EDOF], Re[SOLID_MAX_EDOF], *Ke = NULL, minJ = PETSC_MAX_REAL, e = 0;
  PetscInt badcell = PETSC_MAX_INT, gbad;
  const PetscInt *cgid;
  const PetscScalar *y, *y0 = NULL;
  PetscScalar *g = NULL;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(s->ev_assemble, 0, 0, 0, 0));
  PetscCall(FsiMeshGetCellGlobalIds(s->dm, &cgid));
  PetscCall(VecZeroEntries(s->Yloc));
  PetscCall(DMGlobalToLocal(s->dm, Y, INSERT_VALUES, s->Yloc));
  if (Fint) PetscCall(VecZeroEntries(s->Gloc));
  if (K) {
    PetscCall(MatZeroEntries(K));
    PetscCall(PetscMalloc1(SOLID_MAX_EDOF * SOLID_MAX_EDOF, &Ke));
  }
  PetscCall(VecGetArrayRead(s->Yloc, &y));
  if (s->U0loc) PetscCall(VecGetArrayRead(s->U0loc, &y0));
  if (Fint) PetscCall(VecGetArray(s->Gloc, &g));
  for (PetscInt c = s->cStart; c < s->cEnd; c++) {
    SolidElementInfo info;
    FsiSolidCellData(s, c, y, X, u);
    FsiSolidElement(s, X, u, FsiSolidCellPrestress(s, c, y0, u0), Fint ? Re : NULL, Ke, &info);
    e += info.energy;
    if (s->ectx.model == SOLID_MODEL_SVK && !(info.min_detF > 0) && cgid[c - s->cStart] < badcell) {
      badcell = cgid[c - s->cStart];
      minJ    = info.min_detF;
    }
    if (Fint) { /* as DMPlexVecSetClosure(ADD_VALUES), also into the fixed dofs, which the global vector does not hold */
      const PetscInt *off = &s->cell_off[(c - s->cStart) * s->nen];
      for (PetscInt a = 0; a < s->nen; a++)
        for (PetscInt k = 0; k < s->ndof; k++) g[off[a] + k] += Re[a * s->ndof + k];
    }
    if (K) PetscCall(DMPlexMatSetClosure(s->dm, s->section, NULL, K, c, Ke, ADD_VALUES));
  }
  if (Fint) PetscCall(VecRestoreArray(s->Gloc, &g));
  if (s->U0loc) PetscCall(VecRestoreArrayRead(s->U0loc, &y0));
  PetscCall(VecRestoreArrayRead(s->Yloc, &y));
  PetscCall(PetscFree(Ke));
  PetscCall(MPIU_Allreduce(&badcell, &gbad, 1, MPIU_INT, MPI_MIN, s->comm));
  PetscCheck(gbad == PETSC_MAX_INT, s->comm, PETSC_ERR_NOT_CONVERGED,
             "solid: volume element %" PetscInt_FMT " of %s turned inside out by the load (det F = %g%s)", gbad,
             s->mesh_file, (double)(gbad == badcell ? minJ : 0), gbad == badcell ? "" : " on another rank");
  if (Fint) {
    PetscCall(VecZeroEntries(Fint));
    PetscCall(DMLocalToGlobal(s->dm, s->Gloc, ADD_VALUES, Fint));
  }
  if (K) {
    PetscCall(MatAssemblyBegin(K, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(K, MAT_FINAL_ASSEMBLY));
  }
  if (energy) PetscCall(MPIU_Allreduce(&e, energy, 1, MPIU_REAL, MPI_SUM, s->comm));
  PetscCall(PetscLogEventEnd(s->ev_assemble, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiSolidAssembleMass(FsiSolid s)
{
  PetscReal X[3 * SOLID_MAX_NEN], Me[SOLID_MAX_NEN * SOLID_MAX_NEN], Ke[SOLID_MAX_EDOF * SOLID_MAX_EDOF];
  PetscInt n = s->nen * s->ndof;

  PetscFunctionBeginUser;
  PetscCall(MatZeroEntries(s->M));
  for (PetscInt c = s->cStart; c < s->cEnd; c++) {
    FsiSolidCellData(s, c, NULL, X, NULL);
    SolidElementMass(s->nen, s->rho, X, Me);
    for (PetscInt i = 0; i < n * n; i++) Ke[i] = 0;
    for (PetscInt a = 0; a < s->nen; a++)
      for (PetscInt b = 0; b < s->nen; b++)
        for (PetscInt d = 0; d < 3; d++) Ke[(a * s->ndof + d) * n + b * s->ndof + d] = Me[a * s->nen + b];
    PetscCall(DMPlexMatSetClosure(s->dm, s->section, NULL, s->M, c, Ke, ADD_VALUES));
  }
  PetscCall(MatAssemblyBegin(s->M, MAT_FINAL_ASSEMBLY));
  PetscCall(MatAssemblyEnd(s->M, MAT_FINAL_ASSEMBLY));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Pressure on the group's faces, pushing into the wall: a dead load on the reference configuration,
   or (follower) on the current one from Yloc, with its load stiffness subtracted from J if given. */
static PetscErrorCode FsiSolidAssemblePressure(FsiSolid s, PetscBool current, Mat J)
{
  PetscReal X[3 * SOLID_MAX_NEN], f[3 * 4], Kf[144], Ke[SOLID_MAX_EDOF * SOLID_MAX_EDOF];

  PetscFunctionBeginUser;
  PetscCall(VecZeroEntries(s->Fext));
  if (!s->pressure_group[0] || s->pressure == 0) PetscFunctionReturn(PETSC_SUCCESS);
  if (!s->psign) { /* the faces and the side the wall is on, once: psign is set on every rank, also on one
                      without faces of the group (pface NULL there), which must not enter this collective
                      set-up again while the others go on */
    PetscInt interior = 0, ginterior;
    PetscCall(FsiMeshGetGroupFaces(s->dm, s->pressure_group, &s->npface, &s->pface));
    PetscCall(PetscMalloc1(s->npface + 1, &s->psign));
    for (PetscInt i = 0; i < s->npface; i++) {
      PetscInt nsupp;
      PetscCall(DMPlexGetSupportSize(s->dm, s->pface[i], &nsupp));
      if (nsupp != 1) interior++;
    }
    PetscCall(MPIU_Allreduce(&interior, &ginterior, 1, MPIU_INT, MPI_SUM, s->comm));
    PetscCheck(!ginterior, s->comm, PETSC_ERR_USER_INPUT,
               "solid: the pressure group %s (key solid_pressure_group) of mesh %s holds %" PetscInt_FMT
               " interior faces: a pressure acts on the wall's boundary faces only",
               s->pressure_group, s->mesh_file, ginterior);
    for (PetscInt i = 0; i < s->npface; i++) {
      PetscInt nv, nsupp, cv;
      const PetscInt *supp;
      PetscReal n[3], fc[3], Xc[3 * SOLID_MAX_NEN], cc[3] = {0, 0, 0}, dot = 0;
      PetscCall(FsiMeshGetPointVertices(s->dm, s->pface[i], &nv, NULL, X));
      PetscCall(DMPlexGetSupportSize(s->dm, s->pface[i], &nsupp));
      PetscCall(DMPlexGetSupport(s->dm, s->pface[i], &supp));
      PetscCall(FsiMeshGetPointVertices(s->dm, supp[0], &cv, NULL, Xc));
      for (PetscInt a = 0; a < cv; a++)
        for (PetscInt d = 0; d < 3; d++) cc[d] += Xc[3 * a + d] / cv;
      SolidFaceAreaVector(nv, X, n, fc);
      for (PetscInt d = 0; d < 3; d++) dot += n[d] * (fc[d] - cc[d]);
      s->psign[i] = dot > 0 ? 1.0 : -1.0; /* outward normal of the wall */
    }
  }
  PetscCall(VecZeroEntries(s->Gloc));
  for (PetscInt i = 0; i < s->npface; i++) {
    PetscInt nv, verts[SOLID_MAX_NEN], n;
    PetscScalar vals[3];
    const PetscScalar *y;
    PetscCall(FsiMeshGetPointVertices(s->dm, s->pface[i], &nv, verts, X));
    n = nv * s->ndof;
    if (current) {
      PetscCall(VecGetArrayRead(s->Yloc, &y));
      for (PetscInt a = 0; a < nv; a++) {
        PetscInt off;
        PetscCall(PetscSectionGetOffset(s->section, verts[a], &off));
        for (PetscInt d = 0; d < 3; d++) X[3 * a + d] += PetscRealPart(y[off + d]);
      }
      PetscCall(VecRestoreArrayRead(s->Yloc, &y));
    }
    SolidFacePressure(nv, X, s->pressure, s->psign[i], f, J ? Kf : NULL);
    for (PetscInt a = 0; a < nv; a++) {
      PetscInt off;
      PetscCall(PetscSectionGetOffset(s->section, verts[a], &off));
      for (PetscInt d = 0; d < 3; d++) vals[d] = f[3 * a + d];
      PetscCall(VecSetValues(s->Gloc, 3, (PetscInt[]){off, off + 1, off + 2}, vals, ADD_VALUES));
    }
    if (J) { /* G = Fint - F_p: J gets -dF_p/du, in the dof layout of the face closure */
      for (PetscInt k = 0; k < n * n; k++) Ke[k] = 0;
      for (PetscInt a = 0; a < nv; a++)
        for (PetscInt b = 0; b < nv; b++)
          for (PetscInt d = 0; d < 3; d++)
            for (PetscInt e = 0; e < 3; e++)
              Ke[(a * s->ndof + d) * n + b * s->ndof + e] = -Kf[(a * 3 + d) * 3 * nv + b * 3 + e];
      PetscCall(DMPlexMatSetClosure(s->dm, s->section, NULL, J, s->pface[i], Ke, ADD_VALUES));
    }
  }
  PetscCall(VecAssemblyBegin(s->Gloc));
  PetscCall(VecAssemblyEnd(s->Gloc));
  PetscCall(DMLocalToGlobal(s->dm, s->Gloc, ADD_VALUES, s->Fext));
  if (J) {
    PetscCall(MatAssemblyBegin(J, MAT_FINAL_ASSEMBLY));
    PetscCall(MatAssemblyEnd(J, MAT_FINAL_ASSEMBLY));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiSolidInitialCondition(FsiSolid s)
{
  PetscFunctionBeginUser;
  PetscCall(VecZeroEntries(s->Yn));
  PetscCall(VecZeroEntries(s->Vn));
  PetscCall(VecZeroEntries(s->An));
  if (s->have_sine) {
    Vec Xl;
    PetscSection cs;
    const PetscScalar *x;
    PetscScalar *y;
    PetscInt dir = (PetscInt)s->sine[2];
    PetscCall(DMGetCoordinatesLocal(s->dm, &Xl));
    PetscCall(DMGetCoordinateSection(s->dm, &cs));
    PetscCall(VecGetArrayRead(Xl, &x));
    PetscCall(VecZeroEntries(s->Yloc));
    PetscCall(VecGetArray(s->Yloc, &y));
    for (PetscInt v = s->vStart; v < s->vEnd; v++) {
      PetscInt off, coff;
      PetscCall(PetscSectionGetOffset(s->section, v, &off));
      PetscCall(PetscSectionGetOffset(cs, v, &coff));
      y[off + dir] = s->sine[0] * PetscSinReal(PETSC_PI * PetscRealPart(x[coff + dir]) / (2 * s->sine[1]));
    }
    PetscCall(VecRestoreArray(s->Yloc, &y));
    PetscCall(VecRestoreArrayRead(Xl, &x));
    PetscCall(DMLocalToGlobal(s->dm, s->Yloc, INSERT_VALUES, s->Yn));
  }
  PetscCall(VecCopy(s->Yn, s->Y));
  PetscCall(VecCopy(s->Vn, s->V));
  PetscCall(VecCopy(s->An, s->A));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The six rigid-body modes (3 translations, 3 rotations about the centroid) in the global layout,
   orthonormalised: the near-null space of the elasticity operator that smoothed aggregation (GAMG)
   needs to build good coarse spaces. Written by hand instead of MatNullSpaceCreateRigidBody() because
   nodes with some components fixed (symmetry planes) keep the others in the global system, so the
   layout is not blocked by 3 everywhere; the pressure of the mixed form is zero in every mode. */
static PetscErrorCode FsiSolidRigidBodyModes(FsiSolid s, Vec modes[6], PetscInt *nmodes)
{
  PetscSection gsec, cs;
  Vec Xl;
  const PetscScalar *x;
  PetscScalar *m[6];
  PetscReal c[4] = {0, 0, 0, 0};
  PetscInt rstart;

  PetscFunctionBeginUser;
  PetscCall(DMGetGlobalSection(s->dm, &gsec));
  PetscCall(DMGetCoordinatesLocal(s->dm, &Xl));
  PetscCall(DMGetCoordinateSection(s->dm, &cs));
  PetscCall(VecGetArrayRead(Xl, &x));
  for (PetscInt v = s->vStart; v < s->vEnd; v++) { /* centroid of the owned nodes */
    PetscInt goff, coff;
    PetscCall(PetscSectionGetOffset(gsec, v, &goff));
    if (goff < 0) continue;
    PetscCall(PetscSectionGetOffset(cs, v, &coff));
    for (PetscInt d = 0; d < 3; d++) c[d] += PetscRealPart(x[coff + d]);
    c[3] += 1;
  }
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, c, 4, MPIU_REAL, MPI_SUM, s->comm));
  for (PetscInt d = 0; d < 3; d++) c[d] /= PetscMax(c[3], 1);
  for (PetscInt k = 0; k < 6; k++) {
    PetscCall(DMCreateGlobalVector(s->dm, &modes[k]));
    PetscCall(VecZeroEntries(modes[k]));
    PetscCall(VecGetArray(modes[k], &m[k]));
  }
  PetscCall(VecGetOwnershipRange(modes[0], &rstart, NULL));
  for (PetscInt v = s->vStart; v < s->vEnd; v++) {
    PetscInt goff, coff, ncon, k = 0;
    const PetscInt *con = NULL;
    PetscReal r[3];
    PetscCall(PetscSectionGetOffset(gsec, v, &goff));
    if (goff < 0) continue; /* not owned */
    PetscCall(PetscSectionGetOffset(cs, v, &coff));
    for (PetscInt d = 0; d < 3; d++) r[d] = PetscRealPart(x[coff + d]) - c[d];
    PetscCall(PetscSectionGetConstraintDof(s->section, v, &ncon));
    if (ncon) PetscCall(PetscSectionGetConstraintIndices(s->section, v, &con));
    for (PetscInt d = 0; d < s->ndof; d++) { /* free components are numbered in order from goff */
      PetscBool fixed = PETSC_FALSE;
      PetscInt i;
      for (PetscInt j = 0; j < ncon; j++) fixed = fixed || con[j] == d ? PETSC_TRUE : PETSC_FALSE;
      if (fixed) continue;
      i = goff + k++ - rstart;
      if (d == 3) continue; /* pressure */
      m[d][i] = 1.0;
      m[3][i] = d == 0 ? -r[1] : (d == 1 ? r[0] : 0); /* about z */
      m[4][i] = d == 1 ? -r[2] : (d == 2 ? r[1] : 0); /* about x */
      m[5][i] = d == 2 ? -r[0] : (d == 0 ? r[2] : 0); /* about y */
    }
  }
  PetscCall(VecRestoreArrayRead(Xl, &x));
  for (PetscInt k = 0; k < 6; k++) PetscCall(VecRestoreArray(modes[k], &m[k]));
  *nmodes = 0; /* modified Gram-Schmidt; a mode removed entirely by the constraints is dropped */
  for (PetscInt k = 0; k < 6; k++) {
    PetscReal n0, n;
    PetscCall(VecNorm(modes[k], NORM_2, &n0));
    for (PetscInt j = 0; j < *nmodes; j++) {
      PetscScalar dot;
      PetscCall(VecDot(modes[k], modes[j], &dot));
      PetscCall(VecAXPY(modes[k], -dot, modes[j]));
    }
    PetscCall(VecNorm(modes[k], NORM_2, &n));
    if (n > 1e-10 * n0 && n0 > 0) {
      PetscCall(VecScale(modes[k], 1.0 / n));
      if (k != *nmodes) {
        Vec t          = modes[*nmodes];
        modes[*nmodes] = modes[k];
        modes[k]       = t;
      }
      (*nmodes)++;
    }
  }
  for (PetscInt k = *nmodes; k < 6; k++) PetscCall(VecDestroy(&modes[k]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The near-null space on the tangent (GAMG and hypre find it there); for the mixed form also the
   displacement and pressure index sets, so that -solid_pc_type fieldsplit works without new code. */
static PetscErrorCode FsiSolidSetUpNullSpace(FsiSolid s)
{
  Vec modes[6];
  PetscInt nmodes;
  MatNullSpace nsp;

  PetscFunctionBeginUser;
  PetscCall(FsiSolidRigidBodyModes(s, modes, &nmodes));
  PetscCall(MatNullSpaceCreate(s->comm, PETSC_FALSE, nmodes, modes, &nsp));
  PetscCall(MatSetNearNullSpace(s->J, nsp));
  PetscCall(MatNullSpaceDestroy(&nsp));
  if (s->ndof == 4) {
    PetscSection gsec;
    PetscInt nlocal, rstart, nu = 0, np = 0, *iu, *ip;
    Vec sub[6];
    PetscCall(DMGetGlobalSection(s->dm, &gsec));
    PetscCall(VecGetLocalSize(modes[0], &nlocal));
    PetscCall(VecGetOwnershipRange(modes[0], &rstart, NULL));
    PetscCall(PetscMalloc2(nlocal, &iu, nlocal, &ip));
    for (PetscInt v = s->vStart; v < s->vEnd; v++) {
      PetscInt goff, gdof, gcdof;
      PetscCall(PetscSectionGetOffset(gsec, v, &goff));
      if (goff < 0) continue;
      PetscCall(PetscSectionGetDof(gsec, v, &gdof));
      PetscCall(PetscSectionGetConstraintDof(gsec, v, &gcdof));
      for (PetscInt k = 0; k < gdof - gcdof - 1; k++) iu[nu++] = goff + k;
      ip[np++] = goff + gdof - gcdof - 1; /* the pressure is never fixed: the last free dof */
    }
    PetscCall(ISCreateGeneral(s->comm, nu, iu, PETSC_COPY_VALUES, &s->is_u));
    PetscCall(ISCreateGeneral(s->comm, np, ip, PETSC_COPY_VALUES, &s->is_p));
    PetscCall(PetscFree2(iu, ip));
    for (PetscInt k = 0; k < nmodes; k++) {
      Vec part;
      PetscCall(VecGetSubVector(modes[k], s->is_u, &part));
      PetscCall(VecDuplicate(part, &sub[k]));
      PetscCall(VecCopy(part, sub[k]));
      PetscCall(VecRestoreSubVector(modes[k], s->is_u, &part));
    }
    PetscCall(MatNullSpaceCreate(s->comm, PETSC_FALSE, nmodes, sub, &nsp));
    PetscCall(PetscObjectCompose((PetscObject)s->is_u, "nearnullspace", (PetscObject)nsp));
    PetscCall(MatNullSpaceDestroy(&nsp));
    for (PetscInt k = 0; k < nmodes; k++) PetscCall(VecDestroy(&sub[k]));
  }
  for (PetscInt k = 0; k < nmodes; k++) PetscCall(VecDestroy(&modes[k]));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The elastic support (surrounding tissue, a Robin condition): traction -k u on the faces of
   support_group, lumped: node a gets -k A_a u_a with A_a its share of the reference area (a face's
   area split equally among its vertices). Held as the diagonal vector k A_a on the displacement
   unknowns: the residual gains support .* Y, the tangent support on its diagonal. */
static PetscErrorCode FsiSolidSetUpSupport(FsiSolid s)
{
  PetscInt  nf, *faces;
  PetscReal X[3 * SOLID_MAX_NEN], area = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetGroupFaces(s->dm, s->support_group, &nf, &faces));
  PetscCall(VecZeroEntries(s->Gloc));
  for (PetscInt i = 0; i < nf; i++) {
    PetscInt    nv, verts[SOLID_MAX_NEN];
    PetscReal   n[3], c[3], a;
    PetscScalar vals[3];
    PetscCall(FsiMeshGetPointVertices(s->dm, faces[i], &nv, verts, X));
    SolidFaceAreaVector(nv, X, n, c);
    a = PetscSqrtReal(n[0] * n[0] + n[1] * n[1] + n[2] * n[2]);
    area += a;
    for (PetscInt d = 0; d < 3; d++) vals[d] = s->support_stiffness * a / nv;
    for (PetscInt v = 0; v < nv; v++) {
      PetscInt off;
      PetscCall(PetscSectionGetOffset(s->section, verts[v], &off));
      PetscCall(VecSetValues(s->Gloc, 3, (PetscInt[]){off, off + 1, off + 2}, vals, ADD_VALUES));
    }
  }
  PetscCall(VecAssemblyBegin(s->Gloc));
  PetscCall(VecAssemblyEnd(s->Gloc));
  PetscCall(PetscFree(faces));
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &area, 1, MPIU_REAL, MPI_SUM, s->comm));
  PetscCheck(area > 0, s->comm, PETSC_ERR_USER_INPUT, "solid_support_group %s: no faces of that name in %s", s->support_group,
             s->mesh_file);
  PetscCall(VecDuplicate(s->Y, &s->support));
  PetscCall(VecZeroEntries(s->support));
  PetscCall(DMLocalToGlobal(s->dm, s->Gloc, ADD_VALUES, s->support));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Defaults, all overridable by -<prefix>ksp_type / -<prefix>pc_type:
   - the tangent of a small system (up to -solid_lu_max_size unknowns, 10,000 by default): LU with
     MUMPS, exact and faster than any AMG setup there (the 4000-step bar: 24 s with LU, 44 s with AMG);
   - the tangent of the displacement forms above that size: GMRES (the follower pressure makes the
     tangent non-symmetric), relative tolerance 1e-8, preconditioned by smoothed-aggregation AMG on
     the rigid-body modes: ML (38 iterations on the seed-size wall, 42 and 44 on its two refinements;
     its SOR smoother copes with nu = 0.49 better than GAMG's Jacobi-Chebyshev, which needs 125), or
     GAMG where PETSc was built without ML;
   - the tangent of the mixed tetrahedron: LU with MUMPS (symmetric indefinite saddle point; AMG on
     the whole system is not robust; -solid_pc_type fieldsplit gets the u/p index sets);
   - the mass matrix (initial acceleration): CG with Jacobi, spectrally equivalent to its diagonal.
   An LU or Cholesky chosen by option gets MUMPS unless -<prefix>pc_factor_mat_solver_type says
   otherwise (PETSc's own LU is serial only). */
static PetscErrorCode FsiSolidCreateKSP(FsiSolid s, const char prefix[], KSP *ksp)
{
  PC pc;
  PetscBool mass, isfactor, islu, ischol, isfs, solver_set;
  PetscInt N;

  PetscFunctionBeginUser;
  PetscCall(PetscStrcmp(prefix, "solid_mass_", &mass));
  PetscCall(MatGetSize(s->J, &N, NULL));
  PetscCall(KSPCreate(s->comm, ksp));
  PetscCall(KSPSetOptionsPrefix(*ksp, prefix));
  PetscCall(KSPGetPC(*ksp, &pc));
  if (mass) {
    PetscCall(KSPSetType(*ksp, KSPCG));
    PetscCall(PCSetType(pc, PCJACOBI));
    PetscCall(KSPSetTolerances(*ksp, 1e-12, PETSC_DEFAULT, PETSC_DEFAULT, 1000));
  } else if (s->ndof == 3 && N > s->lu_max_size) {
    PetscBool has_ml;
    PetscCall(KSPSetType(*ksp, KSPGMRES));
    PetscCall(KSPGMRESSetRestart(*ksp, 100));
    PetscCall(KSPSetTolerances(*ksp, 1e-8, PETSC_DEFAULT, PETSC_DEFAULT, 1000));
    PetscCall(PetscHasExternalPackage("ml", &has_ml));
    PetscCall(PCSetType(pc, has_ml ? PCML : PCGAMG));
    if (!has_ml) PetscCall(PCGAMGSetReuseInterpolation(pc, PETSC_TRUE));
  } else {
    PetscCall(KSPSetType(*ksp, KSPPREONLY));
    PetscCall(PCSetType(pc, PCLU));
  }
  PetscCall(KSPSetFromOptions(*ksp));
  PetscCall(PetscOptionsHasName(NULL, prefix, "-pc_factor_mat_solver_type", &solver_set));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCLU, &islu));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCCHOLESKY, &ischol));
  isfactor = islu || ischol ? PETSC_TRUE : PETSC_FALSE;
  if (isfactor && !solver_set) PetscCall(PCFactorSetMatSolverType(pc, MATSOLVERMUMPS));
  PetscCall(PetscObjectTypeCompare((PetscObject)pc, PCFIELDSPLIT, &isfs));
  if (isfs && s->is_u) {
    PetscCall(PCFieldSplitSetIS(pc, "u", s->is_u));
    PetscCall(PCFieldSplitSetIS(pc, "p", s->is_p));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidSetUp(FsiSolid s)
{
  const char *groups[4 * SOLID_MAX_GROUPS + 3]; /* fixed groups, pressure, interface, support */
  PetscInt ngroups = 0, ct_local, ct_min, ct_max;
  PetscReal vol    = 0, gvol;
  PetscInt ncells;

  PetscFunctionBeginUser;
  PetscCheck(s->mesh_file[0], s->comm, PETSC_ERR_USER_INPUT, "solid: no mesh given (key solid: {mesh: FILE}, option solid_mesh)%s", FsiMissingKeyHint("solid_mesh"));
  for (PetscInt k = 0; k < 4; k++)
    for (PetscInt g = 0; g < s->nfixed[k]; g++) groups[ngroups++] = s->fixed[k][g];
  if (s->pressure_group[0]) groups[ngroups++] = s->pressure_group;
  if (s->interface_group[0]) groups[ngroups++] = s->interface_group;
  if (s->support_group[0] && s->support_stiffness > 0) groups[ngroups++] = s->support_group;
  PetscCall(FsiMeshLoad(s->comm, s->mesh_file, ngroups, groups, &s->dm));
  PetscCall(DMPlexGetDepthStratum(s->dm, 0, &s->vStart, &s->vEnd));
  PetscCall(DMPlexGetHeightStratum(s->dm, 0, &s->cStart, &s->cEnd));
  ct_local = s->cEnd > s->cStart ? DM_POLYTOPE_UNKNOWN : -1;
  if (s->cEnd > s->cStart) {
    DMPolytopeType ct;
    PetscCall(DMPlexGetCellType(s->dm, s->cStart, &ct));
    ct_local = ct;
    for (PetscInt c = s->cStart; c < s->cEnd; c++) {
      PetscCall(DMPlexGetCellType(s->dm, c, &ct));
      if ((PetscInt)ct != ct_local) ct_local = PETSC_MAX_INT;
    }
  }
  ct_min = ct_local < 0 ? PETSC_MAX_INT - 1 : ct_local;
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &ct_min, 1, MPIU_INT, MPI_MIN, s->comm));
  ct_max = ct_local;
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &ct_max, 1, MPIU_INT, MPI_MAX, s->comm));
  PetscCheck(ct_min == ct_max, s->comm, PETSC_ERR_USER_INPUT,
             "solid: mesh %s mixes tetrahedra and hexahedra; use one cell type", s->mesh_file);
  /* one rank holding both types gives ct_min = ct_max = PETSC_MAX_INT, which the check above passes */
  PetscCheck(ct_min == DM_POLYTOPE_TETRAHEDRON || ct_min == DM_POLYTOPE_HEXAHEDRON, s->comm, PETSC_ERR_USER_INPUT,
             "solid: mesh %s %s; the wall takes linear tetrahedra or trilinear hexahedra, one type per mesh", s->mesh_file,
             ct_min == PETSC_MAX_INT ? "mixes cell types" : "has cells that are neither tetrahedra nor hexahedra");
  s->ct  = (DMPolytopeType)ct_min;
  s->nen = s->ct == DM_POLYTOPE_TETRAHEDRON ? 4 : 8;
  /* auto: SRI on hexahedra; on tetrahedra the mixed form where locking matters (nu > 0.25), plain
     P1 below (the mixed form needs lambda > 0) */
  if (s->ectx.form == SOLID_FORM_AUTO)
    s->ectx.form = s->nen == 8 ? SOLID_FORM_SRI : (s->nu > 0.25 ? SOLID_FORM_MIXED : SOLID_FORM_STANDARD);
  PetscCheck(!(s->ectx.form == SOLID_FORM_MIXED && !(s->ectx.lambda > 0)), s->comm, PETSC_ERR_USER_INPUT,
             "solid: formulation mixed needs nu > 0 (nu = %g)", (double)s->nu);
  PetscCheck(!(s->ectx.form == SOLID_FORM_MIXED && s->nen == 8), s->comm, PETSC_ERR_USER_INPUT,
             "solid: formulation mixed is for tetrahedra; use sri on hexahedra");
  PetscCheck(!(s->ectx.form == SOLID_FORM_SRI && s->nen == 4), s->comm, PETSC_ERR_USER_INPUT,
             "solid: formulation sri is for hexahedra; use mixed on tetrahedra");
  s->ndof = s->ectx.form == SOLID_FORM_MIXED ? 4 : 3;

  /* mesh size: pressure scaling of the mixed element and the default absolute tolerance */
  for (PetscInt c = s->cStart; c < s->cEnd; c++) {
    PetscReal X[3 * SOLID_MAX_NEN], xi = 0;
    PetscInt nv;
    PetscCall(FsiMeshGetPointVertices(s->dm, c, &nv, NULL, X));
    xi = FsiMeshCellMinJacobian(s->ct, X);
    vol += s->nen == 4 ? xi / 6.0 : xi * 8.0;
  }
  PetscCall(MPIU_Allreduce(&vol, &gvol, 1, MPIU_REAL, MPI_SUM, s->comm));
  ncells = s->cEnd - s->cStart;
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &ncells, 1, MPIU_INT, MPI_SUM, s->comm));
  {
    PetscReal href = PetscCbrtReal(gvol / ncells);
    s->ectx.pscale = s->ectx.mu / href;
    /* Default absolute tolerance: 100 times the round-off level of the residual. The strains come
       from F = I + grad u, so they carry an absolute error of about eps (not eps times the strain),
       and so do the stresses, times the stiffest modulus lambda + 2 mu (nu = 0.49: 50 E); a nodal
       force adds that over an area of h^2 and the norm over sqrt(N) nodes. On cases/ica's coarse
       hexahedral wall (E 1 MPa, nu 0.49) this is 5.7e-12 N against a measured floor of 5e-14 N;
       the earlier 1e-14 E h^2 (2.7e-15 N there) lay below that floor, so a step with a tiny load
       (the first steps of a coupled run from rest) could not converge. */
    PetscInt nvert;
    PetscCall(FsiMeshGetGlobalVertexCount(s->dm, &nvert));
    if (s->newton_atol < 0)
      s->newton_atol = 100 * PETSC_MACHINE_EPSILON * (s->ectx.lambda + 2 * s->ectx.mu) * href * href *
                       PetscSqrtReal((PetscReal)nvert);
  }

  PetscCall(FsiSolidCreateSection(s));
  PetscCall(FsiSolidCellCache(s));
  PetscCall(DMSetMatType(s->dm, MATAIJ));
  PetscCall(DMCreateMatrix(s->dm, &s->J));
  PetscCall(MatSetOption(s->J, MAT_NEW_NONZERO_ALLOCATION_ERR, PETSC_TRUE));
  PetscCall(MatDuplicate(s->J, MAT_DO_NOT_COPY_VALUES, &s->M));
  PetscCall(DMCreateGlobalVector(s->dm, &s->Y));
  PetscCall(PetscObjectSetName((PetscObject)s->Y, "displacement"));
  PetscCall(VecDuplicate(s->Y, &s->Yn));
  PetscCall(VecDuplicate(s->Y, &s->V));
  PetscCall(VecDuplicate(s->Y, &s->Vn));
  PetscCall(VecDuplicate(s->Y, &s->A));
  PetscCall(VecDuplicate(s->Y, &s->An));
  PetscCall(VecDuplicate(s->Y, &s->Fext));
  PetscCall(VecDuplicate(s->Y, &s->Fif));
  PetscCall(VecDuplicate(s->Y, &s->G));
  PetscCall(VecDuplicate(s->Y, &s->dY));
  PetscCall(DMCreateLocalVector(s->dm, &s->Yloc));
  PetscCall(VecDuplicate(s->Yloc, &s->Gloc));
  PetscCall(FsiSolidAssembleMass(s));
  PetscCall(FsiSolidAssemblePressure(s, PETSC_FALSE, NULL));
  if (s->support_group[0] && s->support_stiffness > 0) PetscCall(FsiSolidSetUpSupport(s));
  if (s->interface_group[0])
    PetscCall(
        FsiMeshGetGroupNodes(s->dm, s->interface_group, &s->niface, &s->iface_vertex, &s->iface_gid, &s->iface_xyz));
  PetscCall(FsiSolidInitialCondition(s));
  PetscCall(FsiSolidSetUpNullSpace(s));
  PetscCall(FsiSolidCreateKSP(s, "solid_", &s->ksp));
  if (!s->is_static) PetscCall(FsiSolidCreateKSP(s, "solid_mass_", &s->ksp_mass));
  if (s->iface_prestress && s->prestress_stiffness && s->ectx.model == SOLID_MODEL_SVK)
    PetscCall(FsiSolidCreateKSP(s, "solid_prestress_", &s->ksp_prestress));
  s->setup = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The global load vector of nodal interface forces f (3 per interface node), less sub where given. */
static PetscErrorCode FsiSolidInterfaceLoad(FsiSolid s, const PetscReal f[], const PetscReal sub[], Vec load)
{
  PetscScalar *g;

  PetscFunctionBeginUser;
  PetscCall(VecZeroEntries(s->Gloc));
  PetscCall(VecGetArray(s->Gloc, &g));
  for (PetscInt i = 0; i < s->niface; i++) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(s->section, s->iface_vertex[i], &off));
    for (PetscInt d = 0; d < 3; d++) g[off + d] = f[3 * i + d] - (sub ? sub[3 * i + d] : 0.0);
  }
  PetscCall(VecRestoreArray(s->Gloc, &g));
  PetscCall(VecZeroEntries(load));
  PetscCall(DMLocalToGlobal(s->dm, s->Gloc, ADD_VALUES, load));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* interface_prestress with its stiffness (svk): the prestress displacement u0, the linear response of
   the wall alone to the load of the reference configuration f0 (no inertia; the support only where no
   group is fixed, so that the solve has a solution: the support carries nothing at u = 0), from which
   the elements take the prestress S0 = C:eps(u0) (solidelement.h). S0 holds the wall's hoop and axial
   tension under that load; a constant nodal force in its place (interface_prestress_stiffness false)
   balances the load as well but gives no geometric stiffness, and the follower part of the fluid's
   force then acts on a wall without the tension that resists it (cases/ica/README.md). Collective. */
static PetscErrorCode FsiSolidComputePrestress(FsiSolid s)
{
  Mat          K;
  KSP          ksp;
  Vec          b, u0;
  MatNullSpace nsp;
  PetscInt     its;
  PetscReal    umax;
  SolidModel   model = s->ectx.model;
  KSPConvergedReason reason;

  PetscFunctionBeginUser;
  PetscCall(VecDestroy(&s->U0loc));
  PetscCall(VecDuplicate(s->Y, &b));
  PetscCall(FsiSolidInterfaceLoad(s, s->f0, NULL, b));
  PetscCall(VecDuplicate(s->Y, &u0));
  PetscCall(VecZeroEntries(u0));
  PetscCall(MatDuplicate(s->J, MAT_DO_NOT_COPY_VALUES, &K));
  s->ectx.model = SOLID_MODEL_LINEAR;
  PetscCall(FsiSolidAssemble(s, u0, NULL, K, NULL));
  s->ectx.model = model;
  PetscCall(DMGlobalToLocal(s->dm, s->Y, INSERT_VALUES, s->Yloc)); /* Yloc holds Y again */
  if (!s->nfixed[0] && s->support) PetscCall(MatDiagonalSet(K, s->support, ADD_VALUES)); /* no group held in all components */
  PetscCall(MatGetNearNullSpace(s->J, &nsp));
  if (nsp) PetscCall(MatSetNearNullSpace(K, nsp));
  if (!s->ksp_prestress) PetscCall(FsiSolidCreateKSP(s, "solid_prestress_", &s->ksp_prestress));
  ksp = s->ksp_prestress;
  PetscCall(KSPSetOperators(ksp, K, K));
  PetscCall(KSPSolve(ksp, b, u0));
  PetscCall(KSPGetConvergedReason(ksp, &reason));
  PetscCall(KSPGetIterationNumber(ksp, &its));
  PetscCheck(reason >= 0, s->comm, PETSC_ERR_NOT_CONVERGED,
             "solid: the prestress of the first interface load (interface_prestress): its linear solve failed (%s); the "
             "wall needs a group fixed in all components (solid_fixed), or a support, to carry that load (or set "
             "interface_prestress_stiffness: false)",
             KSPConvergedReasons[reason]);
  PetscCall(DMCreateLocalVector(s->dm, &s->U0loc));
  PetscCall(VecZeroEntries(s->U0loc));
  PetscCall(DMGlobalToLocal(s->dm, u0, INSERT_VALUES, s->U0loc));
  PetscCall(VecNorm(u0, NORM_INFINITY, &umax));
  PetscCall(PetscInfo(NULL, "solid: prestress displacement of the first interface load: max component %g m (%" PetscInt_FMT " iterations)\n",
                      (double)umax, its));
  s->have_factor = PETSC_FALSE; /* the tangent gains the geometric stiffness */
  PetscCall(KSPDestroy(&s->ksp_prestress)); /* its factorisation is not kept beside the tangent's */
  PetscCall(MatDestroy(&K));
  PetscCall(VecDestroy(&b));
  PetscCall(VecDestroy(&u0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscBool FsiSolidWantsPrestress(FsiSolid s)
{
  return s->iface_prestress && s->have_f0 && s->prestress_stiffness && s->ectx.model == SOLID_MODEL_SVK ? PETSC_TRUE : PETSC_FALSE;
}

PetscErrorCode FsiSolidGetInterface(FsiSolid s, PetscInt *n, const PetscInt **gids, const PetscReal **coords)
{
  PetscFunctionBeginUser;
  *n = s->niface;
  if (gids) *gids = s->iface_gid;
  if (coords) *coords = s->iface_xyz;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidSetInterfaceForce(FsiSolid s, const PetscReal f[])
{
  PetscFunctionBeginUser;
  /* interface_prestress: the wall of the mesh file is taken to be in equilibrium with the load of the
     first step (the flow's force on the wall at rest), as if a prestress carried it; the wall then
     moves with the change of the load since then. That nodal force is subtracted from the load here; with
     svk and interface_prestress_stiffness the elements add the prestress's geometric stiffness, from the
     stress field that carries it (FsiSolidComputePrestress, once the first step is accepted). Every
     coupling iteration of the first step sets it anew, so that the first step's
     displacement is zero exactly: taken from the first iteration only, the next iterations' loads
     differ from it by the fluid's Newton tolerance (a solve that starts from the last iterate is not
     bitwise the one before), and the coupler's relative displacement residual, noise over noise,
     never fell below its tolerance. */
  if (s->iface_prestress && s->step == 0) {
    if (!s->have_f0) PetscCall(PetscMalloc1(3 * s->niface + 1, &s->f0));
    PetscCall(PetscArraycpy(s->f0, f, 3 * s->niface));
    s->have_f0 = PETSC_TRUE;
  }
  PetscCall(FsiSolidInterfaceLoad(s, f, s->have_f0 ? s->f0 : NULL, s->Fif));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetInterfaceDisplacement(FsiSolid s, PetscReal d[])
{
  const PetscScalar *y;

  PetscFunctionBeginUser;
  PetscCall(VecZeroEntries(s->Yloc));
  PetscCall(DMGlobalToLocal(s->dm, s->Y, INSERT_VALUES, s->Yloc));
  PetscCall(VecGetArrayRead(s->Yloc, &y));
  for (PetscInt i = 0; i < s->niface; i++) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(s->section, s->iface_vertex[i], &off));
    for (PetscInt k = 0; k < 3; k++) d[3 * i + k] = PetscRealPart(y[off + k]);
  }
  PetscCall(VecRestoreArrayRead(s->Yloc, &y));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* M A0 = Fext + Fif - Fint(Y0) - k A Y0 (the support's springs) at the start of the first dynamic step.
   Fif is the interface force of the step's first block iteration, the first slab's mean: the load just
   after t0 as the coupling knows it (the pulse tube's traction switched on at t0; with interface_prestress
   the wall carries the first step's load as its prestress, so A0 is about 0). A0 is computed once and kept for the step's
   later iterations, whose Newmark predictor must not change within a step; the step's own load is the
   converged one, and gamma = 0.6 damps what the first guess of A0 leaves. Fext is the reference
   configuration's pressure, exact at Y0 = 0 (Y0 is non-zero only with initial_displacement_sine). */
static PetscErrorCode FsiSolidInitialAcceleration(FsiSolid s)
{
  PetscReal rnorm;

  PetscFunctionBeginUser;
  PetscCall(FsiSolidAssemble(s, s->Yn, s->G, NULL, NULL));
  PetscCall(VecAYPX(s->G, -1.0, s->Fext));
  PetscCall(VecAXPY(s->G, 1.0, s->Fif));
  if (s->support) {
    Vec ky;
    PetscCall(VecDuplicate(s->G, &ky));
    PetscCall(VecPointwiseMult(ky, s->support, s->Yn));
    PetscCall(VecAXPY(s->G, -1.0, ky));
    PetscCall(VecDestroy(&ky));
  }
  PetscCall(VecNorm(s->G, NORM_2, &rnorm));
  PetscCall(VecZeroEntries(s->An));
  if (rnorm > 0) {
    Mat Mp;
    PetscCall(MatDuplicate(s->M, MAT_COPY_VALUES, &Mp));
    if (s->ndof == 4) { /* no inertia on the pressure: identity rows there, zero right-hand side */
      Vec mask;
      PetscScalar *m;
      PetscCall(VecZeroEntries(s->Gloc));
      PetscCall(VecGetArray(s->Gloc, &m));
      for (PetscInt v = s->vStart; v < s->vEnd; v++) {
        PetscInt off;
        PetscCall(PetscSectionGetOffset(s->section, v, &off));
        m[off + 3] = 1.0;
      }
      PetscCall(VecRestoreArray(s->Gloc, &m));
      PetscCall(VecDuplicate(s->G, &mask));
      PetscCall(DMLocalToGlobal(s->dm, s->Gloc, INSERT_VALUES, mask));
      PetscCall(MatDiagonalSet(Mp, mask, ADD_VALUES));
      PetscCall(VecShift(mask, -1.0));
      PetscCall(VecPointwiseMult(s->G, s->G, mask));
      PetscCall(VecScale(s->G, -1.0));
      PetscCall(VecDestroy(&mask));
    }
    if (!s->ksp_mass) PetscCall(FsiSolidCreateKSP(s, "solid_mass_", &s->ksp_mass));
    PetscCall(KSPSetOperators(s->ksp_mass, Mp, Mp));
    PetscCall(KSPSolve(s->ksp_mass, s->G, s->An));
    PetscCall(MatDestroy(&Mp));
  }
  s->have_a0 = PETSC_TRUE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidSolveStep(FsiSolid s, PetscReal t, PetscReal dt)
{
  PetscReal c0 = 0, c1 = 0, r0 = 0, rnorm = 0, rprev = 0;
  PetscInt it;
  KSPConvergedReason reason;

  PetscFunctionBeginUser;
  PetscCheck(s->setup, s->comm, PETSC_ERR_ORDER, "call FsiSolidSetUp() first");
  PetscCheck(dt > 0, s->comm, PETSC_ERR_USER_INPUT, "solid: time step dt = %g must be positive", (double)dt);
  if (!s->is_static) {
    if (!s->have_a0) PetscCall(FsiSolidInitialAcceleration(s));
    c0 = 1.0 / (s->beta * dt * dt);
    c1 = 1.0 / (2 * s->beta) - 1.0;
  }
  PetscCall(VecCopy(s->Yn, s->Y));
  for (it = 0;; it++) {
    if (!s->is_static) { /* A = c0 (Y - Yn - dt Vn) - c1 An */
      PetscCall(VecWAXPY(s->A, -1.0, s->Yn, s->Y));
      PetscCall(VecAXPY(s->A, -dt, s->Vn));
      PetscCall(VecScale(s->A, c0));
      PetscCall(VecAXPY(s->A, -c1, s->An));
    }
    PetscCall(FsiSolidAssemble(s, s->Y, s->G, NULL, NULL));
    if (s->follower) PetscCall(FsiSolidAssemblePressure(s, PETSC_TRUE, NULL)); /* Yloc holds Y here */
    if (s->support) { /* G += k A Y (dY is free until the solve) */
      PetscCall(VecPointwiseMult(s->dY, s->support, s->Y));
      PetscCall(VecAXPY(s->G, 1.0, s->dY));
    }
    PetscCall(VecAXPY(s->G, -1.0, s->Fext));
    PetscCall(VecAXPY(s->G, -1.0, s->Fif));
    if (!s->is_static) PetscCall(MatMultAdd(s->M, s->A, s->G, s->G));
    PetscCall(VecNorm(s->G, NORM_2, &rnorm));
    PetscCheck(!PetscIsInfOrNanReal(rnorm), s->comm, PETSC_ERR_FP,
               "solid: the residual is not a number (Newton iteration %" PetscInt_FMT ")", it);
    if (it == 0) r0 = rnorm;
    if (s->newton_monitor)
      PetscCall(PetscPrintf(s->comm, "solid: Newton %2" PetscInt_FMT "  residual %.6e N  (relative %.3e, atol %.3e)\n", it,
                            (double)rnorm, (double)(r0 > 0 ? rnorm / r0 : 0), (double)s->newton_atol));
    if (rnorm <= s->newton_atol || rnorm <= s->newton_rtol * r0) break;
    PetscCheck(it < s->newton_max_it, s->comm, PETSC_ERR_NOT_CONVERGED,
               "solid: Newton did not converge in %" PetscInt_FMT " iterations (residual %g from %g)", it,
               (double)rnorm, (double)r0);
    /* a reused tangent (modified Newton) is refreshed when the residual stops falling fast */
    if (s->tangent == 0 || !s->have_factor || dt != s->factor_dt || (s->tangent == 1 && it == 0) ||
        (it > 0 && rnorm > 0.5 * rprev)) {
      PetscCall(FsiSolidAssemble(s, s->Y, NULL, s->J, NULL));
      if (s->follower) PetscCall(FsiSolidAssemblePressure(s, PETSC_TRUE, s->J));
      if (s->support) PetscCall(MatDiagonalSet(s->J, s->support, ADD_VALUES));
      if (!s->is_static) PetscCall(MatAXPY(s->J, c0, s->M, SAME_NONZERO_PATTERN));
      PetscCall(KSPSetOperators(s->ksp, s->J, s->J));
      PetscCall(KSPSetReusePreconditioner(s->ksp, PETSC_FALSE));
      s->have_factor = PETSC_TRUE;
      s->factor_dt   = dt;
    } else
      PetscCall(KSPSetReusePreconditioner(s->ksp, PETSC_TRUE));
    rprev = rnorm;
    PetscCall(PetscLogEventBegin(s->ev_solve, 0, 0, 0, 0));
    PetscCall(KSPSolve(s->ksp, s->G, s->dY));
    PetscCall(PetscLogEventEnd(s->ev_solve, 0, 0, 0, 0));
    PetscCall(KSPGetConvergedReason(s->ksp, &reason));
    PetscCheck(reason >= 0, s->comm, PETSC_ERR_NOT_CONVERGED,
               "solid: linear solve failed (%s) in Newton iteration %" PetscInt_FMT, KSPConvergedReasons[reason], it);
    PetscCall(VecAXPY(s->Y, -1.0, s->dY));
  }
  if (!s->is_static) { /* V = Vn + dt ((1 - gamma) An + gamma A) */
    PetscCall(VecCopy(s->Vn, s->V));
    PetscCall(VecAXPY(s->V, dt * (1 - s->gamma), s->An));
    PetscCall(VecAXPY(s->V, dt * s->gamma, s->A));
  }
  s->stats.newton_iterations = it;
  s->stats.residual_norm     = rnorm;
  {
    const PetscScalar *y;
    PetscReal umax = 0;
    PetscCall(VecGetArrayRead(s->Yloc, &y)); /* Yloc holds Y from the last residual assembly */
    for (PetscInt v = s->vStart; v < s->vEnd; v++) {
      PetscInt off;
      PetscReal u2 = 0;
      PetscCall(PetscSectionGetOffset(s->section, v, &off));
      for (PetscInt d = 0; d < 3; d++) u2 += PetscSqr(PetscRealPart(y[off + d]));
      umax = PetscMax(umax, PetscSqrtReal(u2));
    }
    PetscCall(VecRestoreArrayRead(s->Yloc, &y));
    PetscCall(MPIU_Allreduce(&umax, &s->stats.max_displacement, 1, MPIU_REAL, MPI_MAX, s->comm));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidAcceptStep(FsiSolid s)
{
  PetscFunctionBeginUser;
  PetscCall(VecCopy(s->Y, s->Yn));
  PetscCall(VecCopy(s->V, s->Vn));
  PetscCall(VecCopy(s->A, s->An));
  s->step++;
  if (s->step == 1 && !s->U0loc && FsiSolidWantsPrestress(s)) PetscCall(FsiSolidComputePrestress(s)); /* f0 is final */
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidComputeEnergy(FsiSolid s, PetscReal *kinetic, PetscReal *strain)
{
  PetscReal vmv;

  PetscFunctionBeginUser;
  PetscCall(MatMult(s->M, s->V, s->G));
  PetscCall(VecDot(s->G, s->V, &vmv));
  *kinetic = 0.5 * vmv;
  PetscCall(FsiSolidAssemble(s, s->Y, NULL, NULL, strain));
  if (s->support) { /* the support's springs store 1/2 Y . (k A) Y: with them kinetic + strain is the conserved total */
    PetscReal yky;
    PetscCall(VecPointwiseMult(s->G, s->support, s->Y));
    PetscCall(VecDot(s->G, s->Y, &yky));
    *strain += 0.5 * yky;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetStats(FsiSolid s, FsiSolidStats *st)
{
  PetscFunctionBeginUser;
  *st = s->stats;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidProbe(FsiSolid s, const PetscReal X[3], PetscInt comp, PetscReal *value)
{
  Vec Xl;
  PetscSection cs;
  const PetscScalar *x, *y;
  const PetscInt *gid;
  struct {
    double d;
    int gid;
  } best         = {PETSC_MAX_REAL, INT_MAX}, gbest; /* MPI_DOUBLE_INT: an int, whatever PetscInt is */
  PetscReal val  = 0;
  PetscInt bestv = -1;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(s->dm, &gid));
  PetscCall(DMGetCoordinatesLocal(s->dm, &Xl));
  PetscCall(DMGetCoordinateSection(s->dm, &cs));
  PetscCall(VecGetArrayRead(Xl, &x));
  for (PetscInt v = s->vStart; v < s->vEnd; v++) {
    PetscInt off;
    PetscReal d = 0;
    PetscBool owned;
    PetscCall(FsiMeshIsVertexOwned(s->dm, v, &owned));
    if (!owned) continue;
    PetscCall(PetscSectionGetOffset(cs, v, &off));
    for (PetscInt k = 0; k < 3; k++) d += PetscSqr(PetscRealPart(x[off + k]) - X[k]);
    if (d < best.d || (d == best.d && gid[v - s->vStart] < best.gid)) {
      best.d   = d;
      best.gid = (int)gid[v - s->vStart];
      bestv    = v;
    }
  }
  PetscCall(VecRestoreArrayRead(Xl, &x));
  PetscCallMPI(MPI_Allreduce(&best, &gbest, 1, MPI_DOUBLE_INT, MPI_MINLOC, s->comm));
  PetscCall(VecZeroEntries(s->Yloc));
  PetscCall(DMGlobalToLocal(s->dm, s->Y, INSERT_VALUES, s->Yloc));
  if (bestv >= 0 && best.gid == gbest.gid && best.d == gbest.d) {
    PetscInt off;
    PetscCall(PetscSectionGetOffset(s->section, bestv, &off));
    PetscCall(VecGetArrayRead(s->Yloc, &y));
    val = PetscRealPart(y[off + comp]);
    PetscCall(VecRestoreArrayRead(s->Yloc, &y));
  }
  PetscCall(MPIU_Allreduce(&val, value, 1, MPIU_REAL, MPI_SUM, s->comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidRadialDisplacement(FsiSolid s, const char group[], PetscReal *mean, PetscReal *min,
                                          PetscReal *max)
{
  PetscInt n, *verts;
  PetscReal *xyz, sum[2] = {0, 0}, gsum[2], mn = PETSC_MAX_REAL, mx = -PETSC_MAX_REAL;
  const PetscScalar *y;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetGroupNodes(s->dm, group, &n, &verts, NULL, &xyz));
  PetscCall(VecZeroEntries(s->Yloc));
  PetscCall(DMGlobalToLocal(s->dm, s->Y, INSERT_VALUES, s->Yloc));
  PetscCall(VecGetArrayRead(s->Yloc, &y));
  for (PetscInt i = 0; i < n; i++) {
    PetscInt off;
    PetscReal r = PetscSqrtReal(xyz[3 * i] * xyz[3 * i] + xyz[3 * i + 1] * xyz[3 * i + 1]), ur;
    PetscCall(PetscSectionGetOffset(s->section, verts[i], &off));
    ur = (PetscRealPart(y[off]) * xyz[3 * i] + PetscRealPart(y[off + 1]) * xyz[3 * i + 1]) / r;
    sum[0] += ur;
    sum[1] += 1;
    mn = PetscMin(mn, ur);
    mx = PetscMax(mx, ur);
  }
  PetscCall(VecRestoreArrayRead(s->Yloc, &y));
  PetscCall(MPIU_Allreduce(sum, gsum, 2, MPIU_REAL, MPI_SUM, s->comm));
  PetscCall(MPIU_Allreduce(&mn, min, 1, MPIU_REAL, MPI_MIN, s->comm));
  PetscCall(MPIU_Allreduce(&mx, max, 1, MPIU_REAL, MPI_MAX, s->comm));
  *mean = gsum[0] / gsum[1];
  PetscCall(PetscFree(verts));
  PetscCall(PetscFree(xyz));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidOutputOpen(FsiSolid s, const char dir[])
{
  const char *cols[] = {"step",
                        "time",
                        "max_displacement_m",
                        "newton_iterations",
                        "residual_norm",
                        "kinetic_energy_j",
                        "strain_energy_j",
                        "elapsed_seconds"}; /* since this run's time loop began (fluid.csv's wall_seconds is per step) */
  char path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  {
    PetscBool cont;
    PetscCall(FsiGetContinueHistory(&cont, NULL, 0, NULL, &s->history0));
  }
  PetscCall(FsiOutputCreate(s->dm, dir, "solid", &s->out));
  PetscCall(PetscSNPrintf(path, sizeof(path), "%s/solid.csv", dir));
  PetscCall(FsiCsvCreate(s->comm, path, 8, cols, &s->csv));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetHistoryMaxDisplacement(FsiSolid s, PetscReal *umax)
{
  PetscInt n;

  PetscFunctionBeginUser;
  *umax = 0;
  if (s->csv) PetscCall(FsiCsvGetCarried(s->csv, "max_displacement_m", &n, umax, NULL));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetOutputEvery(FsiSolid s, PetscInt *every)
{
  PetscFunctionBeginUser;
  *every = s->output_every;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* CSV row always; fields when step is a multiple of output_every (or step < 0: the final state). */
PetscErrorCode FsiSolidWriteOutput(FsiSolid s, PetscInt step, PetscReal time, PetscReal wall_seconds)
{
  PetscReal kin = 0, strain = 0;
  PetscBool fields = (step < 0 || (s->output_every > 0 && (s->history0 + step) % s->output_every == 0)) ? PETSC_TRUE : PETSC_FALSE; /* on the history's steps */

  PetscFunctionBeginUser;
  if (!s->out) PetscFunctionReturn(PETSC_SUCCESS);
  if (step >= 0) {
    PetscReal row[8];
    if (s->compute_energy) PetscCall(FsiSolidComputeEnergy(s, &kin, &strain));
    row[0] = step, row[1] = time, row[2] = s->stats.max_displacement, row[3] = s->stats.newton_iterations;
    row[4] = s->stats.residual_norm, row[5] = kin, row[6] = strain, row[7] = wall_seconds;
    PetscCall(FsiCsvWriteRow(s->csv, row));
  }
  if (fields) {
    PetscInt nv = s->vEnd - s->vStart, nc = s->cEnd - s->cStart;
    PetscReal *u, *vel, *p = NULL, *stress, *mean;
    const PetscScalar *y, *y0 = NULL;
    PetscCall(PetscMalloc4(3 * nv, &u, 3 * nv, &vel, 6 * nc + 1, &stress, nc + 1, &mean));
    if (s->ndof == 4) PetscCall(PetscMalloc1(nv, &p));
    PetscCall(VecZeroEntries(s->Gloc));
    PetscCall(DMGlobalToLocal(s->dm, s->V, INSERT_VALUES, s->Gloc));
    PetscCall(VecGetArrayRead(s->Gloc, &y));
    for (PetscInt v = 0; v < nv; v++) {
      PetscInt off;
      PetscCall(PetscSectionGetOffset(s->section, v + s->vStart, &off));
      for (PetscInt d = 0; d < 3; d++) vel[3 * v + d] = PetscRealPart(y[off + d]);
    }
    PetscCall(VecRestoreArrayRead(s->Gloc, &y));
    PetscCall(VecZeroEntries(s->Yloc));
    PetscCall(DMGlobalToLocal(s->dm, s->Y, INSERT_VALUES, s->Yloc));
    PetscCall(VecGetArrayRead(s->Yloc, &y));
    for (PetscInt v = 0; v < nv; v++) {
      PetscInt off;
      PetscCall(PetscSectionGetOffset(s->section, v + s->vStart, &off));
      for (PetscInt d = 0; d < 3; d++) u[3 * v + d] = PetscRealPart(y[off + d]);
      if (p) p[v] = s->ectx.pscale * PetscRealPart(y[off + 3]);
    }
    if (s->U0loc) PetscCall(VecGetArrayRead(s->U0loc, &y0));
    for (PetscInt c = s->cStart; c < s->cEnd; c++) {
      PetscReal X[3 * SOLID_MAX_NEN], ue[SOLID_MAX_EDOF], u0[SOLID_MAX_EDOF];
      SolidElementInfo info;
      FsiSolidCellData(s, c, y, X, ue);
      FsiSolidElement(s, X, ue, FsiSolidCellPrestress(s, c, y0, u0), NULL, NULL, &info);
      for (PetscInt k = 0; k < 6; k++) stress[6 * (c - s->cStart) + k] = info.stress[k];
      mean[c - s->cStart] = (info.stress[0] + info.stress[1] + info.stress[2]) / 3.0;
    }
    if (s->U0loc) PetscCall(VecRestoreArrayRead(s->U0loc, &y0));
    PetscCall(VecRestoreArrayRead(s->Yloc, &y));
    PetscCall(FsiOutputBeginStep(s->out, step < 0 ? s->step - s->step0 : step, time)); /* this run's numbering (FsiOutput numbers on from a continued history) */
    PetscCall(FsiOutputAddNodalField(s->out, "displacement", 3, u));
    PetscCall(FsiOutputAddNodalField(s->out, "velocity", 3, vel));
    if (p) PetscCall(FsiOutputAddNodalField(s->out, "pressure_field", 1, p));
    PetscCall(FsiOutputAddCellField(s->out, "stress", 6, stress));
    PetscCall(FsiOutputAddCellField(s->out, "mean_stress", 1, mean));
    PetscCall(FsiOutputEndStep(s->out));
    PetscCall(PetscFree4(u, vel, stress, mean));
    PetscCall(PetscFree(p));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetMaterial(FsiSolid s, PetscReal *E, PetscReal *nu, PetscReal *rho)
{
  PetscFunctionBeginUser;
  if (E) *E = s->E;
  if (nu) *nu = s->nu;
  if (rho) *rho = s->rho;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetWallModel(FsiSolid s, PetscReal *support_stiffness, const char **support_group, PetscBool *prestress)
{
  PetscFunctionBeginUser;
  if (support_stiffness) *support_stiffness = s->support_group[0] ? s->support_stiffness : 0;
  if (support_group) *support_group = s->support_group;
  if (prestress) *prestress = s->iface_prestress;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetPressure(FsiSolid s, PetscReal *p, const char **group)
{
  PetscFunctionBeginUser;
  if (p) *p = s->pressure;
  if (group) *group = s->pressure_group;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetNodalDisplacement(FsiSolid s, PetscInt *n, PetscInt **gids, PetscReal **u)
{
  const PetscInt *gid;
  const PetscScalar *y;
  PetscInt k = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(s->dm, &gid));
  PetscCall(VecZeroEntries(s->Yloc));
  PetscCall(DMGlobalToLocal(s->dm, s->Y, INSERT_VALUES, s->Yloc));
  *n = 0;
  for (PetscInt v = s->vStart; v < s->vEnd; v++) {
    PetscBool owned;
    PetscCall(FsiMeshIsVertexOwned(s->dm, v, &owned));
    *n += owned;
  }
  PetscCall(PetscMalloc1(*n + 1, gids));
  PetscCall(PetscMalloc1(3 * *n + 1, u));
  PetscCall(VecGetArrayRead(s->Yloc, &y));
  for (PetscInt v = s->vStart; v < s->vEnd; v++) {
    PetscBool owned;
    PetscInt off;
    PetscCall(FsiMeshIsVertexOwned(s->dm, v, &owned));
    if (!owned) continue;
    PetscCall(PetscSectionGetOffset(s->section, v, &off));
    (*gids)[k] = gid[v - s->vStart];
    for (PetscInt d = 0; d < 3; d++) (*u)[3 * k + d] = PetscRealPart(y[off + d]);
    k++;
  }
  PetscCall(VecRestoreArrayRead(s->Yloc, &y));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidGetDM(FsiSolid s, DM *dm)
{
  PetscFunctionBeginUser;
  *dm = s->dm;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidDestroy(FsiSolid *sp)
{
  FsiSolid s = *sp;

  PetscFunctionBeginUser;
  if (!s) PetscFunctionReturn(PETSC_SUCCESS);
  for (PetscInt k = 0; k < 4; k++)
    for (PetscInt g = 0; g < s->nfixed[k]; g++) PetscCall(PetscFree(s->fixed[k][g]));
  PetscCall(FsiOutputDestroy(&s->out));
  PetscCall(FsiCsvDestroy(&s->csv));
  PetscCall(PetscFree2(s->cell_off, s->cell_X));
  PetscCall(MatDestroy(&s->J));
  PetscCall(MatDestroy(&s->M));
  PetscCall(KSPDestroy(&s->ksp));
  PetscCall(KSPDestroy(&s->ksp_mass));
  PetscCall(KSPDestroy(&s->ksp_prestress));
  PetscCall(ISDestroy(&s->is_u));
  PetscCall(ISDestroy(&s->is_p));
  PetscCall(VecDestroy(&s->Y));
  PetscCall(VecDestroy(&s->Yn));
  PetscCall(VecDestroy(&s->V));
  PetscCall(VecDestroy(&s->Vn));
  PetscCall(VecDestroy(&s->A));
  PetscCall(VecDestroy(&s->An));
  PetscCall(VecDestroy(&s->Fext));
  PetscCall(VecDestroy(&s->Fif));
  PetscCall(VecDestroy(&s->support));
  PetscCall(VecDestroy(&s->U0loc));
  PetscCall(VecDestroy(&s->G));
  PetscCall(VecDestroy(&s->dY));
  PetscCall(VecDestroy(&s->Yloc));
  PetscCall(VecDestroy(&s->Gloc));
  PetscCall(PetscSectionDestroy(&s->section));
  PetscCall(PetscFree(s->iface_vertex));
  PetscCall(PetscFree(s->iface_gid));
  PetscCall(PetscFree(s->f0));
  PetscCall(PetscFree(s->iface_xyz));
  PetscCall(PetscFree(s->pface));
  PetscCall(PetscFree(s->psign));
  PetscCall(DMDestroy(&s->dm));
  PetscCall(PetscFree(s));
  *sp = NULL;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ---- state file (solid.h, common/fsistate.h) ---- */
static const char *const SolidStateNames[] = {"displacement", "velocity", "acceleration"};

PetscErrorCode FsiSolidWriteState(FsiSolid s, const char path[], PetscReal time)
{
  Vec st[3] = {s->Yn, s->Vn, s->An};
  const PetscInt *gid;
  PetscInt nv = s->vEnd - s->vStart, ng, nown = 0;
  PetscInt *ogid;
  PetscReal *val;
  FsiState f;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(s->dm, &gid));
  PetscCall(FsiMeshGetGlobalVertexCount(s->dm, &ng));
  PetscCall(PetscMalloc2(nv + 1, &ogid, s->ndof * nv + 1, &val));
  PetscCall(FsiStateCreate(s->comm, path, time, s->step - s->step0, &f));
  for (PetscInt k = 0; k < 3; k++) {
    const PetscScalar *y;
    PetscCall(VecZeroEntries(s->Gloc));
    PetscCall(DMGlobalToLocal(s->dm, st[k], INSERT_VALUES, s->Gloc));
    PetscCall(VecGetArrayRead(s->Gloc, &y));
    nown = 0;
    for (PetscInt v = s->vStart; v < s->vEnd; v++) {
      PetscInt off;
      PetscBool owned;
      PetscCall(FsiMeshIsVertexOwned(s->dm, v, &owned));
      if (!owned) continue;
      PetscCall(PetscSectionGetOffset(s->section, v, &off));
      for (PetscInt d = 0; d < s->ndof; d++) val[s->ndof * nown + d] = PetscRealPart(y[off + d]);
      ogid[nown++] = gid[v - s->vStart];
    }
    PetscCall(VecRestoreArrayRead(s->Gloc, &y));
    PetscCall(FsiStateWriteNodal(f, SolidStateNames[k], ng, nown, ogid, s->ndof, val));
  }
  if (s->have_f0) PetscCall(FsiStateWriteNodal(f, "interface_prestress_force", ng, s->niface, s->iface_gid, 3, s->f0));
  PetscCall(FsiStateCommit(&f));
  PetscCall(PetscFree2(ogid, val));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidReadState(FsiSolid s, const char path[])
{
  Vec st[3] = {s->Yn, s->Vn, s->An};
  const PetscInt *gid;
  PetscInt nv = s->vEnd - s->vStart, ng, steps;
  PetscReal *val;
  PetscBool has_f0;
  FsiState f;

  PetscFunctionBeginUser;
  PetscCheck(s->setup, s->comm, PETSC_ERR_ORDER, "FsiSolidReadState() before FsiSolidSetUp()");
  PetscCall(FsiMeshGetVertexGlobalIds(s->dm, &gid));
  PetscCall(FsiMeshGetGlobalVertexCount(s->dm, &ng));
  PetscCall(PetscMalloc1(s->ndof * nv + 1, &val));
  PetscCall(FsiStateOpen(s->comm, path, &f));
  PetscCall(FsiStateGetTime(f, NULL, &steps));
  for (PetscInt k = 0; k < 3; k++) {
    PetscScalar *y;
    PetscCall(FsiStateReadNodal(f, SolidStateNames[k], ng, nv, gid, s->ndof, val));
    if (k == 0) { /* the state's largest displacement: the continued run's first CSV row, as the uninterrupted run's */
      PetscReal umax = 0;
      for (PetscInt v = 0; v < nv; v++) umax = PetscMax(umax, PetscSqrtReal(PetscSqr(val[s->ndof * v]) + PetscSqr(val[s->ndof * v + 1]) + PetscSqr(val[s->ndof * v + 2])));
      PetscCall(MPIU_Allreduce(&umax, &s->stats.max_displacement, 1, MPIU_REAL, MPI_MAX, s->comm));
    }
    PetscCall(VecZeroEntries(s->Gloc));
    PetscCall(VecGetArray(s->Gloc, &y));
    for (PetscInt v = s->vStart; v < s->vEnd; v++) {
      PetscInt off;
      PetscCall(PetscSectionGetOffset(s->section, v, &off));
      for (PetscInt d = 0; d < s->ndof; d++) y[off + d] = val[s->ndof * (v - s->vStart) + d];
    }
    PetscCall(VecRestoreArray(s->Gloc, &y));
    PetscCall(VecZeroEntries(st[k]));
    PetscCall(DMLocalToGlobal(s->dm, s->Gloc, INSERT_VALUES, st[k]));
  }
  PetscCall(VecCopy(s->Yn, s->Y));
  PetscCall(VecCopy(s->Vn, s->V));
  PetscCall(VecCopy(s->An, s->A));
  s->have_a0 = PETSC_TRUE; /* the file's acceleration, not the initial-acceleration solve */
  PetscCall(FsiStateHas(f, "interface_prestress_force", &has_f0));
  PetscCheck(!s->iface_prestress || has_f0, s->comm, PETSC_ERR_FILE_UNEXPECTED,
             "state file %s holds no interface prestress, but solid_interface_prestress is set: continue a run with the same setting",
             path);
  if (has_f0 && s->iface_prestress) {
    if (!s->have_f0) PetscCall(PetscMalloc1(3 * s->niface + 1, &s->f0));
    PetscCall(FsiStateReadNodal(f, "interface_prestress_force", ng, s->niface, s->iface_gid, 3, s->f0));
    s->have_f0 = PETSC_TRUE;
    if (FsiSolidWantsPrestress(s)) PetscCall(FsiSolidComputePrestress(s)); /* the same f0, the same u0 */
  }
  s->step  = PetscMax(steps, 1); /* not the first step: the prestress is not taken again */
  s->step0 = s->step;            /* the state file's step: this run's steps (fsistate.h) */
  PetscCall(FsiStateClose(&f));
  PetscCall(PetscFree(val));
  PetscFunctionReturn(PETSC_SUCCESS);
}
