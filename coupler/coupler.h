/* fsi-coupler: the time loop and the block (Dirichlet-Neumann) iterations of a coupled run.
 *
 * Layers, as in preCICE: the exchange with the components (cplexchange.c: handshake, node matching,
 * scatter and gather of interface fields) under the coupling scheme (cplscheme.c: steps,
 * iterations, convergence, output) which calls an acceleration (cplaccel*.c) that sees only the
 * coupling data: vectors x_k (what went into the iteration) and x~_k (what came out). */
#pragma once
#include "fsiprotocol.h"
#include "fsistate.h"

/* ---- acceleration ---------------------------------------------------------------------------- */
typedef struct _p_CplAccel *CplAccel;
struct _p_CplAccel {
  PetscInt n;           /* length of the accelerated vector */
  PetscReal relaxation; /* constant factor / initial factor, -cpl_accel_relaxation */
  char type[64];
  void *data;
  PetscErrorCode (*setup)(CplAccel);
  /* x: in x_k, out x_{k+1}; xt: x~_k = H(x_k); k: iteration within the step */
  PetscErrorCode (*apply)(CplAccel, PetscInt k, PetscReal x[], const PetscReal xt[]);
  PetscErrorCode (*end_step)(CplAccel, PetscInt k, const PetscReal x[], const PetscReal xt[]); /* the step converged at iteration k with input x, output xt */
  PetscErrorCode (*destroy)(CplAccel);
  /* optional: what the next steps reuse, into and out of a state file (continue_from); vperm[i] is
     the index in the file's vectors of entry i of this run's (the canonical order may differ) */
  PetscErrorCode (*write_state)(CplAccel, FsiState);
  PetscErrorCode (*read_state)(CplAccel, FsiState, const PetscInt vperm[]);
};

PetscErrorCode CplAccelRegisterAll(void);
PetscErrorCode CplAccelRegister(const char name[], PetscErrorCode (*create)(CplAccel));
/* Creates the acceleration named by -cpl_accel_type (default iqnils) for vectors of length n. */
PetscErrorCode CplAccelCreate(PetscInt n, CplAccel *acc);
PetscErrorCode CplAccelApply(CplAccel acc, PetscInt k, PetscReal x[], const PetscReal xt[]);
PetscErrorCode CplAccelEndStep(CplAccel acc, PetscInt k, const PetscReal x[], const PetscReal xt[]);
PetscErrorCode CplAccelDestroy(CplAccel *acc);
PetscErrorCode CplAccelWriteState(CplAccel acc, FsiState st);
PetscErrorCode CplAccelReadState(CplAccel acc, FsiState st, const PetscInt vperm[]);

PetscErrorCode CplAccelCreate_Constant(CplAccel);
PetscErrorCode CplAccelCreate_Aitken(CplAccel);
PetscErrorCode CplAccelCreate_IQNILS(CplAccel);
PetscErrorCode CplAccelCreate_IQNIMVJ(CplAccel);

/* ---- exchange with the components ------------------------------------------------------------ */
typedef struct {
  PetscBool present;
  int appnum, leader, nranks;
  FsiHelloMsg hello;
  MPI_Comm inter;
  PetscInt *rank_n, *rank_off; /* nodes per rank, offsets into the component order */
  PetscInt n;                  /* interface nodes of the component */
  PetscInt *to_canonical;      /* component order -> canonical node index */
  PetscReal *buf;              /* packing buffer, n * 9 values */
} CplComponent;

typedef struct {
  char name[FSI_NAME_LEN];
  PetscInt ncomp;
  FsiRole writer;
  PetscBool readers[FSI_NUM_ROLES];
  PetscReal *values, *prev; /* canonical order, N * ncomp */
  PetscReal rtol, atol, res_abs, res_rel;
  PetscBool accelerated; /* written by the solid (the Dirichlet data of the flow side) */
} CplField;

typedef struct {
  CplComponent comp[FSI_NUM_ROLES];
  CplField fields[FSI_MAX_FIELDS];
  int nfields;
  PetscInt N;        /* canonical interface nodes */
  PetscReal *coords; /* 3 N */
  long long *gids;   /* canonical node -> gid in the first component with nodes */
  char outdir[PETSC_MAX_PATH_LEN];
  PetscBool timing;    /* the time loop runs: CplWait adds to wait_seconds */
  double wait_seconds; /* wall time the coupler waited on components in the time loop */
} CplExchange;

PetscErrorCode CplExchangeSetUp(CplExchange *ex);
/* Sends the command to every rank of component `role`, then, for ITERATE, its read fields. */
PetscErrorCode CplExchangeSendCommand(CplExchange *ex, FsiRole role, const FsiCommandMsg *cmd);
/* Receives the fields that component `role` writes (after an iteration or at initialisation). */
PetscErrorCode CplExchangeReceiveWritten(CplExchange *ex, FsiRole role, const char what[]);
/* Waits on requests while watching every component for an abort. */
PetscErrorCode CplWait(CplExchange *ex, int n, MPI_Request reqs[], const char what[]);
PetscErrorCode CplExchangeReceiveSummaries(CplExchange *ex, char **json);
PetscErrorCode CplExchangeDestroy(CplExchange *ex);

/* ---- the coupling scheme --------------------------------------------------------------------- */
PetscErrorCode CplRun(void);
