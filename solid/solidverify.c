/* Verification figures (Lame cylinder, vibrating bar). See solidverify.h. */
#include "solidverify.h"
#include "fsiparticipant.h" /* FsiGetStartTime */

#define VERIFY_MAX_FIGURES 12

typedef enum { VERIFY_NONE = 0, VERIFY_LAME, VERIFY_BAR } VerifyKind;
static const char *const VerifyKindNames[] = {"none", "lame", "bar", "VerifyKind", "VERIFY_", NULL};

struct _p_FsiSolidVerify {
  FsiSolid s;
  VerifyKind kind;
  PetscReal radii[2];
  PetscReal sine[3];
  PetscReal max_disp;
  PetscInt steps; /* FsiSolidVerifyStep calls */
  /* bar */
  PetscReal probe_X[3], last_u, last_t, first_cross, last_cross, E0, drift, E_last, t_last;
  PetscReal t0; /* the time of E0: the case's time_start (0 unless given) */
  PetscInt ncross;
  PetscBool have_last;
  /* figures */
  PetscInt n;
  const char *keys[VERIFY_MAX_FIGURES];
  PetscReal values[VERIFY_MAX_FIGURES];
};

static void VerifySet(FsiSolidVerify v, const char *key, PetscReal value)
{
  for (PetscInt i = 0; i < v->n; i++)
    if (!strcmp(v->keys[i], key)) {
      v->values[i] = value;
      return;
    }
  if (v->n < VERIFY_MAX_FIGURES) {
    v->keys[v->n]     = key;
    v->values[v->n++] = value;
  }
}

PetscErrorCode FsiSolidVerifyCreate(FsiSolid s, FsiSolidVerify *vp)
{
  FsiSolidVerify v;
  PetscInt nr = 2, ns = 3;
  PetscBool has_r = PETSC_FALSE, has_s = PETSC_FALSE;

  PetscFunctionBeginUser;
  PetscCall(PetscNew(&v));
  v->s = s;
  PetscOptionsBegin(PETSC_COMM_WORLD, "solid_", "Verification against analytic solutions", NULL);
  PetscCall(PetscOptionsEnum("-verify", "Analytic solution to compare with", NULL, VerifyKindNames, (PetscEnum)v->kind,
                             (PetscEnum *)&v->kind, NULL));
  PetscCall(PetscOptionsRealArray("-lame_radii", "Inner and outer radius a,b (m)", NULL, v->radii, &nr, &has_r));
  PetscOptionsEnd();
  /* the bar's length comes from the initial condition (queried by the solid too) */
  PetscCall(PetscOptionsGetRealArray(NULL, "solid_", "-initial_displacement_sine", v->sine, &ns, &has_s));
  if (v->kind == VERIFY_LAME)
    PetscCheck(has_r && nr == 2 && v->radii[0] > 0 && v->radii[1] > v->radii[0], PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "solid: verify lame needs lame_radii a,b with 0 < a < b");
  if (v->kind == VERIFY_BAR) {
    PetscCheck(has_s && ns == 3, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "solid: verify bar needs initial_displacement_sine A,L,d");
    v->probe_X[(PetscInt)v->sine[2]] = v->sine[1];
    {
      PetscReal kin, strain;
      PetscCall(FsiSolidComputeEnergy(s, &kin, &strain));
      v->E0 = kin + strain;
      PetscCall(FsiGetStartTime(&v->t0, NULL));
    }
  }
  *vp = v;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidVerifyStep(FsiSolidVerify v, PetscInt step, PetscReal time)
{
  FsiSolidStats st;
  PetscReal E, nu, rho;

  PetscFunctionBeginUser;
  PetscCall(FsiSolidGetStats(v->s, &st));
  PetscCall(FsiSolidGetMaterial(v->s, &E, &nu, &rho));
  if (!v->steps++) { /* a continued run: the largest displacement of the history it carries (solid.csv) */
    PetscReal before;
    PetscCall(FsiSolidGetHistoryMaxDisplacement(v->s, &before));
    v->max_disp = PetscMax(v->max_disp, before);
  }
  v->max_disp = PetscMax(v->max_disp, st.max_displacement);
  VerifySet(v, "max_displacement_m", v->max_disp);
  if (v->kind == VERIFY_LAME) {
    PetscReal p, a = v->radii[0], b = v->radii[1], K, exact, mean, mn, mx;
    const char *group;
    PetscCall(FsiSolidGetPressure(v->s, &p, &group));
    K     = p * a * a / (b * b - a * a);
    exact = (1 + nu) / E * K * ((1 - 2 * nu) * a + b * b / a);
    PetscCall(FsiSolidRadialDisplacement(v->s, group, &mean, &mn, &mx));
    VerifySet(v, "ur_inner_m", mean);
    VerifySet(v, "ur_exact_m", exact);
    VerifySet(v, "displacement_error_rel", PetscAbsReal(mean - exact) / PetscAbsReal(exact));
    VerifySet(v, "displacement_error_rel_max",
              PetscMax(PetscAbsReal(mn - exact), PetscAbsReal(mx - exact)) / PetscAbsReal(exact));
  }
  if (v->kind == VERIFY_BAR) {
    PetscReal u, kin, strain, Et, fexact = PetscSqrtReal(E / rho) / (4 * v->sine[1]);
    PetscCall(FsiSolidProbe(v->s, v->probe_X, (PetscInt)v->sine[2], &u));
    if (v->have_last && ((v->last_u > 0 && u <= 0) || (v->last_u < 0 && u >= 0)) && u != v->last_u) {
      PetscReal tc = v->last_t + (time - v->last_t) * v->last_u / (v->last_u - u);
      if (v->ncross == 0) v->first_cross = tc;
      v->last_cross = tc;
      v->ncross++;
    }
    v->last_u    = u;
    v->last_t    = time;
    v->have_last = PETSC_TRUE;
    PetscCall(FsiSolidComputeEnergy(v->s, &kin, &strain));
    Et       = kin + strain;
    v->drift = PetscMax(v->drift, PetscAbsReal(Et - v->E0) / v->E0);
    VerifySet(v, "frequency_exact_hz", fexact);
    if (v->ncross >= 2) {
      PetscReal f = 0.5 * (v->ncross - 1) / (v->last_cross - v->first_cross);
      VerifySet(v, "frequency_hz", f);
      VerifySet(v, "frequency_error_rel", PetscAbsReal(f - fexact) / fexact);
    }
    VerifySet(v, "energy_drift_rel", v->drift);
    VerifySet(v, "energy_ratio_per_period", PetscPowReal(Et / v->E0, 1.0 / ((time - v->t0) * fexact)));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidVerifyGetFigures(FsiSolidVerify v, PetscInt *n, const char *const **keys,
                                        const PetscReal **values)
{
  PetscFunctionBeginUser;
  *n      = v->n;
  *keys   = v->keys;
  *values = v->values;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiSolidVerifyDestroy(FsiSolidVerify *v)
{
  PetscFunctionBeginUser;
  PetscCall(PetscFree(*v));
  PetscFunctionReturn(PETSC_SUCCESS);
}
