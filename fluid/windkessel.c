/* Windkessel outlet models (windkessel.h). */
#include "windkessel.h"

const char *const FsiWindkesselTypes[]   = {"rc", "rcr", "FsiWindkesselType", "FSI_WINDKESSEL_", NULL};
const char *const FsiWindkesselSchemes[] = {"trapezoidal", "backward_euler", "FsiWindkesselScheme", "FSI_WINDKESSEL_",
                                            NULL};

static inline PetscReal WindkesselTheta(const FsiWindkessel *wk)
{
  return wk->scheme == FSI_WINDKESSEL_BACKWARD_EULER ? 1.0 : 0.5;
}

PetscErrorCode FsiWindkesselSetUp(FsiWindkesselType type, PetscReal r_proximal, PetscReal capacitance,
                                  PetscReal r_distal, PetscReal p_distal, FsiWindkesselScheme scheme, const char name[],
                                  FsiWindkessel *wk)
{
  const char *nm = name ? name : "";
  const char *sp = name ? " " : "";

  PetscFunctionBeginUser;
  PetscCheck(wk, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null pointer wk");
  PetscCheck(type == FSI_WINDKESSEL_RC || type == FSI_WINDKESSEL_RCR, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Windkessel%s%s: unknown type %d", sp, nm, (int)type);
  PetscCheck(scheme == FSI_WINDKESSEL_TRAPEZOIDAL || scheme == FSI_WINDKESSEL_BACKWARD_EULER, PETSC_COMM_SELF,
             PETSC_ERR_USER_INPUT, "Windkessel%s%s: unknown time scheme %d", sp, nm, (int)scheme);
  PetscCheck(capacitance > 0 && !PetscIsInfOrNanReal(capacitance), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Windkessel%s%s: capacitance C = %g must be positive", sp, nm, (double)capacitance);
  PetscCheck(r_distal > 0 && !PetscIsInfOrNanReal(r_distal), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Windkessel%s%s: %s R = %g must be positive", sp, nm,
             type == FSI_WINDKESSEL_RC ? "resistance" : "distal resistance", (double)r_distal);
  PetscCheck(!PetscIsInfOrNanReal(p_distal), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Windkessel%s%s: distal pressure p_d = %g must be finite", sp, nm, (double)p_distal);
  if (type == FSI_WINDKESSEL_RC)
    PetscCheck(r_proximal == 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "Windkessel%s%s: an RC model has no proximal resistance (got R_p = %g); use RCR", sp, nm,
               (double)r_proximal);
  else
    PetscCheck(r_proximal >= 0 && !PetscIsInfOrNanReal(r_proximal), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "Windkessel%s%s: proximal resistance R_p = %g must be >= 0", sp, nm, (double)r_proximal);

  PetscCall(PetscMemzero(wk, sizeof(*wk)));
  wk->type        = type;
  wk->scheme      = scheme;
  wk->r_proximal  = r_proximal;
  wk->capacitance = capacitance;
  wk->r_distal    = r_distal;
  wk->p_distal    = p_distal;
  if (name) PetscCall(PetscStrncpy(wk->name, name, sizeof(wk->name)));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWindkesselStateSetSteady(const FsiWindkessel *wk, PetscReal q, FsiWindkesselState *state)
{
  PetscFunctionBeginUser;
  state->p_c = wk->p_distal + wk->r_distal * q;
  state->q   = q;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWindkesselStateSetPressure(const FsiWindkessel *wk, PetscReal q, PetscReal p,
                                             FsiWindkesselState *state)
{
  PetscFunctionBeginUser;
  state->p_c = p - wk->r_proximal * q;
  state->q   = q;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWindkesselPressure(const FsiWindkessel *wk, const FsiWindkesselState *state, PetscReal *p)
{
  PetscFunctionBeginUser;
  *p = wk->r_proximal * state->q + state->p_c;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWindkesselStep(const FsiWindkessel *wk, const FsiWindkesselState *state_n, PetscReal q_next,
                                 PetscReal dt, PetscReal *p_next, PetscReal *dp_dq, FsiWindkesselState *state_next)
{
  const PetscReal theta = WindkesselTheta(wk), c_dt = wk->capacitance / dt, g = 1.0 / wk->r_distal;
  PetscReal diag, p_c;

  PetscFunctionBeginUser;
  PetscCheck(dt > 0 && !PetscIsInfOrNanReal(dt), PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "Windkessel%s%s: time step dt = %g must be positive", wk->name[0] ? " " : "", wk->name, (double)dt);
  PetscCheck(!PetscIsInfOrNanReal(q_next), PETSC_COMM_SELF, PETSC_ERR_FP,
             "Windkessel%s%s: outlet flow Q = %g is not finite", wk->name[0] ? " " : "", wk->name, (double)q_next);
  diag = c_dt + theta * g;
  p_c  = (state_n->p_c * (c_dt - (1.0 - theta) * g) + theta * q_next + (1.0 - theta) * state_n->q + wk->p_distal * g) /
        diag;
  if (p_next) *p_next = wk->r_proximal * q_next + p_c;
  if (dp_dq) *dp_dq = wk->r_proximal + theta / diag;
  if (state_next) {
    state_next->p_c = p_c;
    state_next->q   = q_next;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

#if defined(PETSC_HAVE_COMPLEX)
PetscErrorCode FsiWindkesselImpedance(const FsiWindkessel *wk, PetscReal omega, PetscComplex *z)
{
  PetscFunctionBeginUser;
  *z = wk->r_proximal + wk->r_distal / PetscCMPLX(1.0, omega * wk->r_distal * wk->capacitance);
  PetscFunctionReturn(PETSC_SUCCESS);
}
#endif
