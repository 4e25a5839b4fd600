/* Private to the fluid library: the solver's data, shared by fluidsolver.c, fluidpost.c, fluidrun.c. */
#pragma once
#include "fluid.h"
#include "stkernel.h"
#include "waveform.h"
#include "windkessel.h"
#include "womersley.h"

#define FLUID_STATE_MAX_PROBES 8 /* fluidrun.c's FLUID_MAX_PROBES */

typedef enum { FLUID_INLET_PLUG = 0, FLUID_INLET_PARABOLIC, FLUID_INLET_WOMERSLEY, FLUID_INLET_TRACTION } FluidInletProfile;
typedef enum { FLUID_OUTLET_TRACTION = 0, FLUID_OUTLET_RC, FLUID_OUTLET_RCR } FluidOutletModel;
typedef enum { FLUID_INITIAL_ZERO = 0, FLUID_INITIAL_INFLOW, FLUID_INITIAL_FILE } FluidInitial;
typedef enum { FLUID_VERIFY_NONE = 0, FLUID_VERIFY_PIPE, FLUID_VERIFY_UNIFORM } FluidVerify;
typedef enum { FLUID_MOTION_NONE = 0, FLUID_MOTION_INTERIOR, FLUID_MOTION_RADIAL } FluidMotion;
typedef enum { FLUID_BC_NONE = 0, FLUID_BC_INLET, FLUID_BC_WALL } FluidBC;
/* the viscous part of the SUPG/PSPG strong residual (stviscous.c): none (the seed's equation 7: left
   out), projection (from the lumped L2 projection of grad u), analytic (the straight-pipe solution's
   gradient: a diagnostic) */
typedef enum { FLUID_VISCOUS_NONE = 0, FLUID_VISCOUS_PROJECTION, FLUID_VISCOUS_ANALYTIC } FluidViscousReconstruction;
/* how the WSS is evaluated (fluidpost.c): auto (flux on hexahedra, gradient on tetrahedra), flux (the
   consistent-flux traction), gradient (the recovered wall gradient) */
typedef enum { FLUID_WSS_AUTO = 0, FLUID_WSS_FLUX, FLUID_WSS_GRADIENT } FluidWssMethod;
extern const char *const FluidWssMethods[];
/* Newton's initial guess on a new slab (FluidSolverSolveStep): constant (both levels = u_n^-), linear
   (the t_{n+1} level extrapolated with the previous slab's slope), quadratic (the parabola through the
   last three slab-end values u_n^-, u_{n-1}^-, u_{n-2}^-) */
typedef enum { FLUID_PREDICTOR_CONSTANT = 0, FLUID_PREDICTOR_LINEAR, FLUID_PREDICTOR_QUADRATIC } FluidPredictor;
extern const char *const FluidPredictors[];
extern const char *const FluidInletProfiles[], *const FluidOutletModels[], *const FluidInitials[], *const FluidVerifyModes[],
  *const FluidMotions[], *const FluidViscousReconstructions[];

typedef struct {
  FluidInletProfile profile;
  PetscReal         q_mean, period, radius, ramp_time, area;
  PetscReal         centre[3], normal[3]; /* area centroid, unit outward normal */
  PetscReal         flux_scale;           /* nodal profile factor that makes the discrete inflow Q */
  PetscInt          nmodes;
  PetscBool         have_waveform, scale_flux, have_fit;
  FsiWaveform       wave;
  FsiWaveformFit    fit;  /* the waveform's fit to the samples of samples_file (have_fit) */
  FsiWomersley      wom;
  PetscComplex     *uhat; /* Womersley radial profile per local vertex (nmodes + 1 each) */
  Vec               c;    /* outward flux weights: Q_out = c . U (level t_{n+1}) */
  /* traction inlet: the traction -p(t) n with p = pressure for start_time + t < pressure_duration
     (for ever if pressure_duration <= 0), then 0; natural boundary, no velocity prescribed */
  PetscReal         pressure, pressure_duration;
  Vec               bt; /* residual += bt: the slab integral of w . p n over the inlet (t_{n+1} geometry) */
} FluidInlet;

typedef struct {
  char               name[64];
  FluidOutletModel   model;
  FsiWindkessel      wk;
  FsiWindkesselState state_n, state_next;
  PetscReal          p_n, p_next, dpdq, q_next;
  Vec                c;      /* flux weights at t_{n+1}: Q = c . U */
  Vec                b0, b1; /* residual += p^n b0 + p^{n+1} b1 (the traction -p n over the slab) */
} FluidOutlet;

struct _p_FluidSolver {
  MPI_Comm    comm;
  PetscMPIInt rank, size;
  char        mesh_file[PETSC_MAX_PATH_LEN], inlet_group[64], wall_group[64], mat_type[64];
  DM          dm, dmU;
  PetscInt    vStart, vEnd, nv, cStart, cEnd, ncells, nen;
  StElementType etype;
  PetscInt   *conn;            /* nen local vertex indices per cell, kernel order */
  PetscReal  *X0, *Xn, *Xn1;   /* positions: mesh file, t_n, t_{n+1} (3 per local vertex) */
  PetscBool  *owned, *on_outlet, *on_inlet;
  PetscInt   *bc;              /* FluidBC per local vertex */
  PetscInt   *row;             /* local row of the vertex's first unknown in the global vector, -1 if not owned */
  StContext   ctx;
  PetscReal   rho, mu;
  PetscBool   lsic, freeze_tau;
  PetscBool   block_pc_keep; /* a block iteration's later solves keep the preconditioner's matrix (FluidFormJacobianPC) */
  PetscBool   block_jacobian_keep; /* ... and their first Newton step keeps the Jacobian as well (FluidFormJacobianPC) */
  PetscInt    jacobians_kept;      /* Newton steps that took the Jacobian of the solve before (block_jacobian_keep) */
  PetscBool   slab_jacobian_keep;  /* a slab's first Newton step takes the previous slab's last Jacobian (FluidFormJacobianPC) */
  PetscInt    slab_jacobians_kept; /* how many did */
  PetscReal   jacobian_dt;         /* the time step of the last assembled Jacobian (0: none yet) */
  PetscInt    jacobian_slab;       /* and the slab (fs->step) it was assembled in */
  PetscInt    first_solve_newton;  /* Newton steps of the last slab's first solve */
  PetscInt    keep_failed_slab;    /* the last slab whose kept Jacobian needed a second Newton step */
  PetscBool   kept_this_slab;      /* this slab's first solve started from the kept Jacobian */
  FluidViscousReconstruction viscous_reconstruction;
  FluidWssMethod wss_method;
  FluidPredictor predictor;
  PetscReal      dt_prev[2];      /* the dt of the last two accepted slabs */
  PetscInt       nsolved;         /* slabs accepted since the initial condition (the predictor's history) */
  Vec            Uhist[2];        /* the accepted solutions of the two slabs before the one in Uprev (local) */
  Vec            Uguess;          /* the constant guess, when the extrapolated one competes with it (global) */
  PetscInt       extrapolated;    /* slabs that started from the extrapolated guess */
  Vec            Uretry;          /* a solve's initial guess, for its retry with a line search (global; made at the first) */
  PetscInt       retries;         /* solves that Newton's full steps lost and the backtracking line search saved */
  PetscInt       solves_in_step;  /* FluidSolverSolveStep calls since FluidSolverBeginStep (block iterations) */
  PetscReal      backflow_beta;   /* outlet backflow stabilisation: - beta rho (u.n)_- u on the outlets (0: off) */
  PetscReal     *outlet_n, *outlet_a; /* outward unit normal (3) and area (1) of the outlet nodes at X_{n+1} */
  FluidInlet  inlet;
  PetscInt    noutlets;
  FluidOutlet outlet[FLUID_MAX_OUTLETS];
  PetscInt    ndir, *dir_local, *dir_row, *dir_global; /* owned Dirichlet unknowns */
  PetscReal  *gval;                                     /* Dirichlet values, 8 per local vertex */
  Mat         A, J;
  PetscInt    pc_lag, pc_age; /* the preconditioner is rebuilt every pc_lag Newton steps, counted across slabs */
  SNES        snes;
  Vec         U, F, Fraw, Uloc, Floc, Uprev; /* Uprev: the last accepted slab's solution, both levels */
  PetscReal   t, dt, start_time, length;
  PetscReal   ramp_origin; /* the inflow ramp (inlet: ramp_time) runs from this physical time: the start of the run that
                             began from rest, carried by the state file into the runs that continue it */
  PetscInt    step;
  FluidInitial initial;
  char         initial_file[PETSC_MAX_PATH_LEN]; /* initial: file, a state file of fluidrestart.c */
  PetscBool    continued;       /* continue_from: the run goes on from its state file (fluidrestart.c) */
  PetscReal   *state_mesh_disp; /* continued: the state file's mesh displacement at t_n (3 per local vertex), or NULL */
  /* the WSS time integrals of fluidrun.c (TAWSS and OSI: int tau dt, 3 per local vertex, int |tau| dt,
     and the time they cover), borrowed, written to the state file; and, continued, the state file's, or NULL */
  PetscReal   *wss_int, *wss_abs, wss_time;
  PetscReal   *state_wss; /* 4 per local vertex (int tau dt, int |tau| dt), then the time */
  /* the wall probes' stations and width (fluidrun.c), written to the state file; continued, the state
     file's (state_nprobes -1: the file has none, as one of an earlier version) */
  PetscInt     nprobes, state_nprobes;
  PetscReal    probes[FLUID_STATE_MAX_PROBES + 1], state_probes[FLUID_STATE_MAX_PROBES + 1];
  /* the lumen's volume at the start of the run's history (fluidrun.c's fluid_volume_initial_m3), written to
     the state file; continued, the state file's (0: the file has none, as one of an earlier version) */
  PetscReal    volume_initial, state_volume_initial;
  PetscBool    start_time_set;
  FluidMotion  motion;
  PetscReal    motion_amplitude, motion_period;
  PetscReal    wall_velocity[3]; /* added to the mesh velocity on the wall nodes (sliding wall), m/s */
  /* wall */
  PetscInt   nwall, *wall_vertices, *wall_gids;
  PetscReal *wall_coords, *force, *wss, *wall_weights; /* force: 3 per owned wall node; wss: 3 per local vertex */
  PetscReal  max_wss;
  /* verification */
  FluidVerify verify;
  PetscReal   verify_margin, verify_start;
  /* counters of the current step */
  PetscInt       newton_step, linear_step;
  PetscLogDouble seconds_step;
  PetscLogEvent  ev_residual, ev_jacobian, ev_solve, ev_post;
};

PetscErrorCode FluidFormFunction(SNES, Vec, Vec, void *);
/* The projected velocity gradient of the local state u (Uloc's array) at every local vertex, 20 reals
   per vertex (the first 18 as StElementResidualProjected's grad_proj of one node); borrowed. Collective. */
PetscErrorCode FluidViscousProjection(FluidSolver fs, const PetscScalar *u, const PetscReal **grad);
PetscErrorCode FluidVertexSum(FluidSolver fs, PetscInt ncomp, PetscReal values[]);
PetscErrorCode FluidProfileVelocity(FluidSolver fs, PetscReal r, const PetscComplex uhat[], PetscReal t, PetscReal *u);
void           FluidPipeCoordinates(FluidSolver fs, const PetscReal x[3], PetscReal *r, PetscReal *s);
PetscErrorCode FluidWallPost(FluidSolver fs);
PetscErrorCode FluidGroupWeights(FluidSolver fs, const char group[], const PetscReal X[], PetscReal wn[], PetscReal wa[]);
PetscErrorCode FluidReport(FluidSolver fs, FluidStepReport *rep);
PetscErrorCode FluidMeshVolume(FluidSolver fs, const PetscReal X[], PetscReal *volume);
PetscErrorCode FluidSolverSetUpPreconditioner(FluidSolver fs);
/* State files (fluidrestart.c): u, p at t^- of the last accepted slab and the Windkessel states.
   Read: into the previous-slab state, with the inflow ramp's origin; set_time: the file's time becomes
   start_time. Collective. */
PetscErrorCode FluidSolverWriteState(FluidSolver fs, const char path[], PetscInt run_steps); /* run_steps: this run's accepted steps */
PetscErrorCode FluidSolverReadState(FluidSolver fs, const char path[], PetscBool set_time);
/* The state file's mesh displacement becomes the mesh at t_n (a continued run whose mesh moves). */
PetscErrorCode FluidSolverSetMeshPosition(FluidSolver fs, const PetscReal disp[]);
