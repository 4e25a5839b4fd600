/* Windkessel outlet models, advanced implicitly over one time step.
 *
 *   RC  (two-element, the seed's equation 18):  Q = C dp/dt + (p - p_d) / R
 *   RCR (three-element):                        p = R_p Q + p_c,   C dp_c/dt + (p_c - p_d) / R_d = Q
 *
 * RC is RCR with R_p = 0 (R_d = R, p_c = p); one implementation serves both. p_d is the distal
 * (venous) pressure, usually 0. SI units: Q in m^3/s, p in Pa, R in Pa s/m^3, C in m^3/Pa.
 *
 * Time stepping is the theta rule on the capacitor equation,
 *   C (p_c^{n+1} - p_c^n)/dt = theta [Q^{n+1} - (p_c^{n+1} - p_d)/R_d] + (1 - theta) [Q^n - (p_c^n - p_d)/R_d],
 * with theta = 1/2 (trapezoidal, Crank-Nicolson) or theta = 1 (backward Euler). Both are implicit in
 * Q^{n+1}, so the fluid can impose p^{n+1} = p0 + (dp/dQ) (Q^{n+1} - Q0) as an outlet traction inside
 * its Newton iteration and stay stable for any R.
 *
 * Default: trapezoidal. It is second order and A-stable, and it hardly damps the pulse: on a sinusoidal
 * flow its pressure error is ~(w dt)^2 / 12 of the amplitude (5e-6 at 800 steps per period), against
 * ~w dt / 2 for backward Euler (4e-3 at 800 steps, 10% at 25; tests/fluid_analytic/test_windkessel.c).
 * Backward Euler is the choice when dt is not small against R_d C: trapezoidal is not L-stable (its
 * amplification tends to -1 as dt / (R_d C) grows), so a jump in Q, e.g. a start-up from rest, leaves
 * an error that changes sign every step and decays slowly; backward Euler approaches monotonically.
 * It is also enough when the fluid's own time error is first order.
 *
 * The step function is pure: it reads the state at t_n and returns the state at t_{n+1} without changing
 * the former, so a coupling iteration can call it again and again and keep the result only when the step
 * is accepted.
 */
#pragma once
#include <petscsys.h>

#if !defined(PETSC_SUCCESS) /* PETSc < 3.19 */
#define PETSC_SUCCESS 0
#endif

typedef enum { FSI_WINDKESSEL_RC = 0, FSI_WINDKESSEL_RCR } FsiWindkesselType;
typedef enum { FSI_WINDKESSEL_TRAPEZOIDAL = 0, FSI_WINDKESSEL_BACKWARD_EULER } FsiWindkesselScheme;
/* For PetscOptionsEnum(): "rc", "rcr" and "trapezoidal", "backward_euler". */
extern const char *const FsiWindkesselTypes[];
extern const char *const FsiWindkesselSchemes[];

#define FSI_WINDKESSEL_NAME_LEN 64

typedef struct {
  FsiWindkesselType type;
  FsiWindkesselScheme scheme;
  PetscReal r_proximal;               /* R_p (0 for RC) */
  PetscReal capacitance;              /* C */
  PetscReal r_distal;                 /* R_d (R for RC) */
  PetscReal p_distal;                 /* p_d */
  char name[FSI_WINDKESSEL_NAME_LEN]; /* for messages: the outlet or its option prefix */
} FsiWindkessel;

/* The state at one time level: the capacitor pressure p_c and the flow Q through the outlet. */
typedef struct {
  PetscReal p_c;
  PetscReal q;
} FsiWindkesselState;

/* FsiWindkesselSetUp - check and store the parameters. r_proximal must be 0 for RC and >= 0 for RCR,
 * capacitance and r_distal > 0, p_distal finite. name (may be NULL) is quoted in error messages, e.g.
 * the outlet's option prefix "-fluid_outlet1_". Not collective. */
PetscErrorCode FsiWindkesselSetUp(FsiWindkesselType type, PetscReal r_proximal, PetscReal capacitance,
                                  PetscReal r_distal, PetscReal p_distal, FsiWindkesselScheme scheme, const char name[],
                                  FsiWindkessel *wk);

/* The state in equilibrium with a steady flow q: p_c = p_d + R_d q (outlet pressure p_d + (R_p + R_d) q). */
PetscErrorCode FsiWindkesselStateSetSteady(const FsiWindkessel *wk, PetscReal q, FsiWindkesselState *state);
/* The state with outlet pressure p at flow q: p_c = p - R_p q. */
PetscErrorCode FsiWindkesselStateSetPressure(const FsiWindkessel *wk, PetscReal q, PetscReal p,
                                             FsiWindkesselState *state);
/* The outlet pressure of a state, p = R_p q + p_c. */
PetscErrorCode FsiWindkesselPressure(const FsiWindkessel *wk, const FsiWindkesselState *state, PetscReal *p);

/* FsiWindkesselStep - one implicit step of length dt from state_n (p_c^n, Q^n) with the flow Q^{n+1} = q_next.
 * Output (each may be NULL):
 *   p_next     - outlet pressure p^{n+1}
 *   dp_dq      - d p^{n+1} / d Q^{n+1} (a constant: the model is linear), for the fluid's Jacobian
 *   state_next - (p_c^{n+1}, Q^{n+1}); may be the same struct as state_n
 * Not collective. */
PetscErrorCode FsiWindkesselStep(const FsiWindkessel *wk, const FsiWindkesselState *state_n, PetscReal q_next,
                                 PetscReal dt, PetscReal *p_next, PetscReal *dp_dq, FsiWindkesselState *state_next);

/* The input impedance Z(w) = R_p + R_d / (1 + i w R_d C): a flow Re(Qhat e^{i w t}) gives the periodic
 * pressure p_d + Re(Z Qhat e^{i w t}). For choosing R and C, and for tests. Needs complex support. */
#if defined(PETSC_HAVE_COMPLEX)
PetscErrorCode FsiWindkesselImpedance(const FsiWindkessel *wk, PetscReal omega, PetscComplex *z);
#endif
