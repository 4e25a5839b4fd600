/* The viscous part of the SUPG/PSPG strong residual from a reconstructed velocity gradient (option
 * viscous_reconstruction, fluid/README.md "Wall shear stress"; kernel side: StElementResidualProjected).
 *
 * On P1 tetrahedra div(2 mu eps(u_h)) is zero in every element, so the strong momentum residual r_M of
 * the seed's equation 7 misses the viscous force; in a viscous profile (Poiseuille, the Womersley
 * boundary layer) r_M = rho du/dt + rho u.grad u + grad p is then not small but equal to that force, and
 * the SUPG and PSPG terms, weighted by tau, act on it. Following Jansen, Collis, Whiting & Shakib
 * (CMAME 174 (1999) 153), the velocity gradient is projected onto the continuous P1 space (lumped L2
 * projection, per time level, at that level's positions) and the viscous term of r_M is the divergence
 * of 2 mu eps of the interpolated projection. The projection is computed from the current iterate at
 * every residual and Jacobian evaluation (so the residual is a function of U alone), and it is data for
 * the element Jacobian: its derivative is left out of Newton's matrix (Newton then converges linearly).
 * Not the default: on the test pipes neither the projection nor the exact term (analytic) made the WSS
 * better, and both made the Poiseuille solution worse (fluid/README.md has the figures). */
#include "fluidimpl.h"

const char *const FluidViscousReconstructions[] = {
    "none", "projection", "analytic", "FluidViscousReconstruction", "FLUID_VISCOUS_", NULL};

/* The work vector (20 reals per local vertex: the 18 projected gradients of stkernel.h's layout, then
   the two lumped masses), kept on the local state vector so that it lives as long as the solver. */
static PetscErrorCode FluidViscousWork(FluidSolver fs, PetscReal **work)
{
  Vec w;
  PetscScalar *a;

  PetscFunctionBeginUser;
  PetscCall(PetscObjectQuery((PetscObject)fs->Uloc, "FluidViscousProjection", (PetscObject *)&w));
  if (!w) {
    PetscCall(VecCreateSeq(PETSC_COMM_SELF, 20 * fs->nv, &w));
    PetscCall(PetscObjectCompose((PetscObject)fs->Uloc, "FluidViscousProjection", (PetscObject)w));
    PetscCall(VecDestroy(&w));
    PetscCall(PetscObjectQuery((PetscObject)fs->Uloc, "FluidViscousProjection", (PetscObject *)&w));
  }
  PetscCall(VecGetArray(w, &a));
  *work = (PetscReal *)a; /* real scalars (the fluid is real); a VECSEQ keeps its array in place */
  PetscCall(VecRestoreArray(w, &a));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The analytic straight-pipe gradient (a diagnostic: the ceiling of any reconstruction): the axial
   velocity u(r, t) of the inflow profile along e = -inlet normal, grad u = e u'(r) r_hat^T. */
static PetscErrorCode FluidViscousAnalytic(FluidSolver fs, PetscReal grad[])
{
  FluidInlet *in = &fs->inlet;
  PetscReal e[3], R = in->radius;

  PetscFunctionBeginUser;
  PetscCheck(in->profile == FLUID_INLET_PARABOLIC || in->profile == FLUID_INLET_WOMERSLEY, fs->comm,
             PETSC_ERR_USER_INPUT,
             "fluid_viscous_reconstruction = analytic needs fluid_inlet_type parabolic or womersley (a straight pipe)");
  PetscCheck(in->ramp_time <= 0, fs->comm, PETSC_ERR_USER_INPUT,
             "fluid_viscous_reconstruction = analytic: no inlet ramp_time");
  for (PetscInt d = 0; d < 3; d++) e[d] = -in->normal[d];
  for (PetscInt v = 0; v < fs->nv; v++)
    for (PetscInt l = 0; l < 2; l++) {
      const PetscReal *x = l ? &fs->Xn1[3 * v] : &fs->Xn[3 * v];
      PetscReal t = fs->start_time + fs->t + l * fs->dt, r, s, rhat[3] = {0, 0, 0}, du = 0;
      PetscReal *G = &grad[20 * v + 9 * l];
      FluidPipeCoordinates(fs, x, &r, &s);
      if (r > 1e-9 * R) {
        for (PetscInt d = 0; d < 3; d++) rhat[d] = (x[d] - in->centre[d] - s * e[d]) / r;
        if (in->profile == FLUID_INLET_PARABOLIC) {
          PetscReal q, f = 1;
          if (in->have_waveform) PetscCall(FsiWaveformEval(&in->wave, t, &f));
          q  = in->q_mean * f;
          du = -4 * q * r / (PETSC_PI * R * R * R * R);
        } else { /* second-order differences of the Bessel solution inside the pipe (u is even in r) */
          PetscReal h = 1e-5 * R, rc = PetscMin(r, R), u0, u1, u2;
          if (rc + h <= R) {
            PetscCall(FsiWomersleyVelocity(&in->wom, rc + h, t, &u0));
            PetscCall(FsiWomersleyVelocity(&in->wom, PetscAbsReal(rc - h), t, &u1));
            du = (u0 - u1) / (2 * h);
          } else {
            PetscCall(FsiWomersleyVelocity(&in->wom, rc, t, &u0));
            PetscCall(FsiWomersleyVelocity(&in->wom, rc - h, t, &u1));
            PetscCall(FsiWomersleyVelocity(&in->wom, rc - 2 * h, t, &u2));
            du = (3 * u0 - 4 * u1 + u2) / (2 * h);
          }
        }
      }
      for (PetscInt i = 0; i < 3; i++)
        for (PetscInt j = 0; j < 3; j++) G[3 * i + j] = e[i] * du * rhat[j];
    }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The nodal gradients (20 reals per local vertex, the first 18 in StElementResidualProjected's layout)
   of the local state u (Uloc's array), on every rank that has the vertex. Collective. */
PetscErrorCode FluidViscousProjection(FluidSolver fs, const PetscScalar *u, const PetscReal **grad)
{
  PetscReal *work = NULL;

  PetscFunctionBeginUser;
  PetscCall(FluidViscousWork(fs, &work));
  *grad = work;
  if (fs->viscous_reconstruction == FLUID_VISCOUS_ANALYTIC) {
    PetscCall(FluidViscousAnalytic(fs, work));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(PetscArrayzero(work, 20 * fs->nv));
  for (PetscInt c = 0; c < fs->ncells; c++) {
    const PetscInt *cv = &fs->conn[fs->nen * c];
    PetscReal xn[ST_MAX_NODES][3], xn1[ST_MAX_NODES][3], Ue[ST_MAX_DOF], M[2 * ST_MAX_NODES], P[18 * ST_MAX_NODES];
    for (PetscInt a = 0; a < fs->nen; a++) {
      for (PetscInt d = 0; d < 3; d++) {
        xn[a][d]  = fs->Xn[3 * cv[a] + d];
        xn1[a][d] = fs->Xn1[3 * cv[a] + d];
      }
      for (PetscInt i = 0; i < 8; i++) Ue[8 * a + i] = PetscRealPart(u[8 * cv[a] + i]);
    }
    PetscCheck(!StElementGradientMoments(fs->etype, (const double(*)[3])xn, (const double(*)[3])xn1, Ue, M, P),
               PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "mesh %s: inverted element (local cell %" PetscInt_FMT ") in the gradient projection", fs->mesh_file, c);
    for (PetscInt a = 0; a < fs->nen; a++) {
      PetscReal *w = &work[20 * cv[a]];
      for (PetscInt k = 0; k < 18; k++) w[k] += P[18 * a + k];
      w[18] += M[2 * a];
      w[19] += M[2 * a + 1];
    }
  }
  PetscCall(FluidVertexSum(fs, 20, work)); /* each cell lives on one rank: complete the sums */
  for (PetscInt v = 0; v < fs->nv; v++) {
    PetscReal *w = &work[20 * v];
    for (PetscInt l = 0; l < 2; l++)
      for (PetscInt k = 0; k < 9; k++) w[9 * l + k] /= w[18 + l];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}
