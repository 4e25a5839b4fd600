/* Prescribed wall motion, for a scene without a coupler (fluid + meshmotion):
 *
 *   d(X, t) = s(t) [ radial e_r(X) + bend sin(pi xi(X)) e_b ]
 *
 * on every wall node X of the mesh file: e_r the outward unit radius from the axis (origin, axis),
 * xi in [0, 1] the position along the axis between the wall's two ends, e_b the bend direction (made
 * normal to the axis). `radial` expands a straight pipe (a negative value contracts it); `bend`
 * moves the axis, most at mid-length, not at the ends. s(t) is a time profile chosen by name:
 *
 *   sine  s = sin(2 pi t / period)        ramp  s = min(t / period, 1)
 *
 * Keys (prefix meshmotion_): motion_type (none | sine | ramp), motion_radial (m), motion_bend (m),
 * motion_period (s, default 1), motion_axis_origin (x,y,z; default 0,0,0), motion_axis (default
 * 0,0,1), motion_bend_direction (default 1,0,0). */
#include "mmimpl.h"
#include <fsiparticipant.h>

static PetscFunctionList mm_profiles;

static PetscReal ProfileSine(PetscReal t, PetscReal period)
{
  return PetscSinReal(2 * PETSC_PI * t / period);
}

static PetscReal ProfileRamp(PetscReal t, PetscReal period)
{
  return PetscMin(t / period, 1.0);
}

static const char *CaseName(void)
{
  return FsiCaseFile() ? FsiCaseFile() : "the command line";
}

static PetscErrorCode GetDirection(MeshMotion mm, const char key[], PetscReal v[3], PetscBool unit)
{
  PetscInt n = 3;
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, key, v, &n, &set));
  PetscCheck(!set || n == 3, mm->comm, PETSC_ERR_USER_INPUT, "%s in %s has %" PetscInt_FMT " values; it takes x,y,z",
             key + 1, CaseName(), n);
  if (unit) {
    PetscReal l = PetscSqrtReal(v[0] * v[0] + v[1] * v[1] + v[2] * v[2]);
    PetscCheck(l > 0, mm->comm, PETSC_ERR_USER_INPUT, "%s = (%g, %g, %g) in %s: a direction must not be zero", key + 1,
               (double)v[0], (double)v[1], (double)v[2], CaseName());
    for (PetscInt d = 0; d < 3; d++) v[d] /= l;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode MMProfilesDestroy(void)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFunctionListDestroy(&mm_profiles));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MMPrescribedSetFromOptions(MeshMotion mm)
{
  MMPrescribed *m = &mm->motion;
  PetscBool set_r, set_b;

  PetscFunctionBeginUser;
  if (!mm_profiles) {
    PetscCall(PetscRegisterFinalize(MMProfilesDestroy));
    PetscCall(PetscFunctionListAdd(&mm_profiles, "sine", ProfileSine));
    PetscCall(PetscFunctionListAdd(&mm_profiles, "ramp", ProfileRamp));
  }
  PetscCall(PetscStrncpy(m->type, "none", sizeof m->type));
  m->period            = 1;
  m->axis[2]           = 1;
  m->bend_direction[0] = 1;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-meshmotion_motion_type", m->type, sizeof m->type, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-meshmotion_motion_radial", &m->radial, &set_r));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-meshmotion_motion_bend", &m->bend, &set_b));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-meshmotion_motion_period", &m->period, NULL));
  PetscCall(GetDirection(mm, "-meshmotion_motion_axis_origin", m->origin, PETSC_FALSE));
  PetscCall(GetDirection(mm, "-meshmotion_motion_axis", m->axis, PETSC_TRUE));
  PetscCall(GetDirection(mm, "-meshmotion_motion_bend_direction", m->bend_direction, PETSC_TRUE));
  m->profile = NULL;
  if (strcmp(m->type, "none")) {
    PetscCall(PetscFunctionListFind(mm_profiles, m->type, &m->profile));
    PetscCheck(m->profile, mm->comm, PETSC_ERR_USER_INPUT,
               "meshmotion_motion_type = %s in %s: unknown time profile (none, sine, ramp)", m->type, CaseName());
    PetscCheck(m->period > 0, mm->comm, PETSC_ERR_USER_INPUT, "meshmotion_motion_period = %g in %s must be positive",
               (double)m->period, CaseName());
  } else
    PetscCheck(!set_r && !set_b, mm->comm, PETSC_ERR_USER_INPUT,
               "meshmotion_motion_%s is given in %s but meshmotion_motion_type is none: say sine or ramp",
               set_r ? "radial" : "bend", CaseName());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MMPrescribedSetUp(MeshMotion mm)
{
  MMPrescribed *m = &mm->motion;
  PetscReal ab = 0, ext[2] = {PETSC_MAX_REAL, PETSC_MAX_REAL};

  PetscFunctionBeginUser;
  if (!m->profile) PetscFunctionReturn(PETSC_SUCCESS);
  for (PetscInt d = 0; d < 3; d++) ab += m->axis[d] * m->bend_direction[d];
  for (PetscInt d = 0; d < 3; d++) m->bend_direction[d] -= ab * m->axis[d];
  ab = PetscSqrtReal(m->bend_direction[0] * m->bend_direction[0] + m->bend_direction[1] * m->bend_direction[1] +
                     m->bend_direction[2] * m->bend_direction[2]);
  PetscCheck(
      ab > 1e-8, mm->comm, PETSC_ERR_USER_INPUT,
      "meshmotion_motion_bend_direction in %s is parallel to meshmotion_motion_axis: the axis bends across itself",
      CaseName());
  for (PetscInt d = 0; d < 3; d++) m->bend_direction[d] /= ab;
  for (PetscInt i = 0; i < mm->nwall; i++) {
    PetscReal s = 0;
    for (PetscInt d = 0; d < 3; d++) s += (mm->wall_coords[3 * i + d] - m->origin[d]) * m->axis[d];
    ext[0] = PetscMin(ext[0], s);
    ext[1] = PetscMin(ext[1], -s);
  }
  PetscCall(MPIU_Allreduce(MPI_IN_PLACE, ext, 2, MPIU_REAL, MPIU_MIN, mm->comm));
  m->smin = ext[0];
  m->smax = -ext[1];
  PetscCheck(m->smax > m->smin, mm->comm, PETSC_ERR_USER_INPUT,
             "the wall of mesh %s has no extent along meshmotion_motion_axis (case %s)", mm->mesh_file, CaseName());
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionHasPrescribedMotion(MeshMotion mm, PetscBool *has)
{
  PetscFunctionBeginUser;
  *has = mm->motion.profile ? PETSC_TRUE : PETSC_FALSE;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode MeshMotionPrescribedWall(MeshMotion mm, PetscReal t, PetscReal disp[])
{
  MMPrescribed *m = &mm->motion;
  PetscReal st;

  PetscFunctionBeginUser;
  PetscCheck(m->profile, PETSC_COMM_SELF, PETSC_ERR_ORDER,
             "no prescribed wall motion: key meshmotion: {motion_type: sine | ramp} in %s", CaseName());
  st = m->profile(t, m->period);
  for (PetscInt i = 0; i < mm->nwall; i++) {
    const PetscReal *X = &mm->wall_coords[3 * i];
    PetscReal s        = 0, r[3], lr, xi;
    for (PetscInt d = 0; d < 3; d++) s += (X[d] - m->origin[d]) * m->axis[d];
    for (PetscInt d = 0; d < 3; d++) r[d] = X[d] - m->origin[d] - s * m->axis[d];
    lr = PetscSqrtReal(r[0] * r[0] + r[1] * r[1] + r[2] * r[2]);
    xi = (s - m->smin) / (m->smax - m->smin);
    for (PetscInt d = 0; d < 3; d++)
      disp[3 * i + d] =
          st * ((lr > 0 ? m->radial * r[d] / lr : 0) + m->bend * PetscSinReal(PETSC_PI * xi) * m->bend_direction[d]);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
