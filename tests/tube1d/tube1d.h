/* The quasi-1D flexible tube (Degroote, Bruggeman, Haelterman & Vierendeels 2008; the preCICE
 * elastic-tube-1d tutorial): pure numerics, no MPI, no coupling.
 *
 * Fluid (kinematic pressure when rho = 1):
 *   da/dt + d(a u)/dz = 0,   d(a u)/dt + d(a u^2)/dz + (a/rho) dp/dz = 0   on 0 < z < L.
 * Wall (tube law): a = a0 ((p0 - 2 c^2) / (p - 2 c^2))^2 with c^2 = E / (2 r0).
 *
 * Discretisation (the tutorial's nonlinear solver, written for N cells): u, p and a live at the
 * N cell centres z_i = (i + 1/2) dz, dz = L/N. Interior cell i, faces i-1/2 and i+1/2:
 *   continuity  dz/dt (a_i - a_i^n) + Q_{i+1/2} - Q_{i-1/2} - (alpha/rho)(p_{i+1} - 2 p_i + p_{i-1}) = 0
 *   momentum    dz/dt (a_i u_i - a_i^n u_i^n) + Q_{i+1/2} u*_{i+1/2} - Q_{i-1/2} u*_{i-1/2}
 *               + 1/(2 rho) [a_{i+1/2}(p_{i+1} - p_i) + a_{i-1/2}(p_i - p_{i-1})] = 0
 * with face averages a_f = (a_L + a_R)/2, u_f = (u_L + u_R)/2, the face flux Q_f = a_f u_f and the
 * transported velocity u*_f taken upwind of Q_f (for the positive flow of this case exactly the
 * tutorial's terms). alpha is the pressure-stabilisation coefficient (case key fluid_stabilization).
 * Cell 0: u_0 = u_in(t_{n+1}) = u0 + A sin(2 pi f t_{n+1}) and p_0 = 2 p_1 - p_2.
 * Cell N-1: u_{N-1} = 2 u_{N-2} - u_{N-3}, and a non-reflecting pressure: the incoming Riemann
 * invariant u + 4 sqrt((c^2 - p/2)/rho) of this tube law is held at its value from t_n.
 * Implicit Euler in time; all unknowns at t_{n+1}. Every solve is Newton with an analytic Jacobian and
 * a banded LU with partial pivoting; it stops when the update is below newton_stol (relative), which
 * with quadratic convergence leaves the residual at round-off.
 */
#pragma once
#include <petscsys.h>

/* PETSc 3.18 (Debian 12) predates PETSC_SUCCESS; newer PETSc defines it. */
#if PETSC_VERSION_LT(3, 19, 0) && !defined(PETSC_SUCCESS)
#define PETSC_SUCCESS 0
#endif

#define TUBE1D_MAX_NEWTON 64

typedef struct {
  /* fluid_ keys */
  PetscInt cells;          /* N */
  PetscReal length;        /* L */
  PetscReal density;       /* rho */
  PetscReal u0;            /* mean inlet velocity, and the initial velocity */
  PetscReal u_amplitude;   /* A in u_in(t) = u0 + A sin(2 pi f t) */
  PetscReal frequency;     /* f (5: the tutorial's sin(10 pi t)) */
  PetscReal stabilization; /* alpha */
  PetscInt newton_max_it;
  PetscReal newton_stol;
  /* solid_ keys */
  PetscReal E, a0, p0, r0;
} Tube1dParams;

/* The state of the tube at one time: N values each. */
typedef struct {
  PetscInt n;
  PetscReal *u, *p, *a;
} Tube1dState;

typedef struct {
  PetscInt iterations;                            /* Newton updates applied */
  PetscReal residual_norm[TUBE1D_MAX_NEWTON + 1]; /* ||F||_2 at each iterate, from the initial guess */
} Tube1dNewtonInfo;

/* The tutorial's values: N = 100, L = 10, rho = 1, u0 = 10, A = 3, f = 5, alpha = 0, E = 10000,
   a0 = 1, p0 = 0, r0 = 1/sqrt(pi). */
PetscErrorCode Tube1dParamsSetDefaults(Tube1dParams *par);
/* Reads the fluid_ and solid_ keys from the options database (both: the fluid's outlet needs the wall's
   wave speed and the wall's nodes are the fluid's cells), and checks them. Collective on comm. */
PetscErrorCode Tube1dParamsSetFromOptions(MPI_Comm comm, Tube1dParams *par);
PetscErrorCode Tube1dParamsView(const Tube1dParams *par, FILE *fp);

static inline PetscReal Tube1dCellWidth(const Tube1dParams *par)
{
  return par->length / par->cells;
}
static inline PetscReal Tube1dCellCentre(const Tube1dParams *par, PetscInt i)
{
  return (i + 0.5) * Tube1dCellWidth(par);
}
static inline PetscReal Tube1dWaveSpeed2(const Tube1dParams *par)
{
  return par->E / (2 * par->r0);
}
PetscReal Tube1dInletVelocity(const Tube1dParams *par, PetscReal t);

/* The reference state: u = u0, p = p0, a = a0 (the tube law's own reference point). */
PetscErrorCode Tube1dStateCreate(const Tube1dParams *par, Tube1dState *s);
PetscErrorCode Tube1dStateCopy(const Tube1dState *from, Tube1dState *to);
PetscErrorCode Tube1dStateDestroy(Tube1dState *s);

/* Tube law, pointwise for n values: a = A(p), and dA/dp when dadp is not NULL. Fails with a clear
   message where p >= 2 c^2 (no area: the tube bursts). */
PetscErrorCode Tube1dAreaFromPressure(const Tube1dParams *par, PetscInt n, const PetscReal p[], PetscReal a[],
                                      PetscReal dadp[]);
/* The inverse law p = P(a) = 2 c^2 - (2 c^2 - p0) sqrt(a0 / a). */
PetscErrorCode Tube1dPressureFromArea(const Tube1dParams *par, PetscInt n, const PetscReal a[], PetscReal p[]);
/* The same tube law solved for a by Newton on r(a) = P(a) - p, from the guess in a[] (non-positive
   guesses start from a0). *maxit returns the most Newton iterations any point needed. */
PetscErrorCode Tube1dAreaFromPressureNewton(const Tube1dParams *par, PetscInt n, const PetscReal p[], PetscReal a[],
                                            PetscInt *maxit);

/* One fluid step with a given area: from the state `old` at t_n, with the area a_new at t_{n+1} in all
   cells, solves for u and p at t_{n+1} = t_new (dt = t_new - t_n). The initial guess is old's u and p,
   so the result depends on (old, a_new) only. info may be NULL. */
PetscErrorCode Tube1dFluidStep(const Tube1dParams *par, const Tube1dState *old, PetscReal t_new, PetscReal dt,
                               const PetscReal a_new[], PetscReal u[], PetscReal p[], Tube1dNewtonInfo *info);

/* The monolithic step: Newton on the fluid equations and the tube law together (the same discrete
   equations) for u, p, a at t_{n+1}. The initial guess is old. */
PetscErrorCode Tube1dMonolithicStep(const Tube1dParams *par, const Tube1dState *old, PetscReal t_new, PetscReal dt,
                                    Tube1dState *new_state, Tube1dNewtonInfo *info);

/* The monolithic residual F(x) and, if J is not NULL, its Jacobian (dense, row-major, 3N x 3N, added
   to: zero it first), with x packed per cell as (u_i, p_i, a_i) and F per cell as (fluid row 1, fluid
   row 2, tube law). The fluid rows are exactly those of Tube1dFluidStep. For tests. */
PetscErrorCode Tube1dMonolithicResidual(const Tube1dParams *par, const Tube1dState *old, PetscReal t_new, PetscReal dt,
                                        const PetscReal x[], PetscReal F[], PetscReal J[]);

/* Output shared by the executables: a time series (one row per accepted step) and the fields (one
   row per cell and step), both CSV with a header line. See tube1dio.c for the columns. */
typedef struct {
  FILE *series, *fields;
} Tube1dCSV;
PetscErrorCode Tube1dCSVOpen(const char dir[], const char basename[], Tube1dCSV *csv);
/* One row per accepted step, numbered as the coupler's coupling.csv: step = n (from 0) for the step
   from t_n to t_{n+1}, time = t_{n+1}, the state s at t_{n+1}; solves = fluid solves in the step
   (coupling iterations; 1 for the monolithic solver); newton = Newton iterations summed over them. */
PetscErrorCode Tube1dCSVWriteStep(Tube1dCSV *csv, const Tube1dParams *par, PetscInt step, PetscReal time,
                                  const Tube1dState *s, PetscInt solves, PetscInt newton);
PetscErrorCode Tube1dCSVClose(Tube1dCSV *csv);
