/* DSD/SST space-time element kernels: see stkernel.h for the formulation, the layout and the signs. */
#include "stkernel.h"

#include <math.h>
#include <stddef.h>
#include <string.h>

/* Below this, |grad|u|| h_vol / |u| counts as zero and r = grad|u|/|grad|u|| as undefined. */
#define ST_RGN_FALLBACK_TOL 1e-10

/* Geometry and shape functions at one space-time quadrature point. Space-time node A = l nen + a. */
typedef struct {
  int nen, nst;
  double Ns[ST_MAX_NODES];       /* spatial shape functions */
  double gs[ST_MAX_NODES][3];    /* their spatial gradients at this time */
  double N[2 * ST_MAX_NODES];    /* space-time shape functions N_a T_l */
  double G[2 * ST_MAX_NODES][3]; /* their spatial gradients T_l grad N_a */
  double D[2 * ST_MAX_NODES];    /* their partial time derivatives at fixed x */
  double weight;                 /* dQ */
  double xi[3], theta, x[3], t, v[3];
  double h_vol;
} StGeometry;

/* Fields of one state at one point. */
typedef struct {
  double u[3], p, dudt[3], L[3][3], gp[3], divu;
} StFields;

/* Stabilisation at one point, with what the exact Jacobian needs. */
typedef struct {
  double S, inv3, tau, tau_lsic, h, tau12, tau3;
  int fallback;
  double sigma[3]; /* sum_A sgn(D_A + u.G_A) G_A: dS/dU_{A,k} = N_A sigma_k */
  double speed, H;
} StTau;

static const double st_gauss = 0.57735026918962576451; /* 1/sqrt(3) */

int StElementNumNodes(StElementType type)
{
  switch (type) {
  case ST_TET4:
    return 4;
  case ST_HEX8:
    return 8;
  }
  return 0;
}

static int StNumSpatialPoints(StElementType type)
{
  switch (type) {
  case ST_TET4:
    return 4;
  case ST_HEX8:
    return 8;
  }
  return 0;
}

int StElementNumQuadraturePoints(StElementType type)
{
  return 2 * StNumSpatialPoints(type);
}

const char *StErrorString(int code)
{
  switch (code) {
  case ST_SUCCESS:
    return "success";
  case ST_ERR_INVERTED:
    return "inverted or degenerate space-time element (det F <= 0 at a quadrature point)";
  case ST_ERR_ARGUMENT:
    return "bad argument (element type, NULL array, rho <= 0, mu < 0 or dt <= 0)";
  }
  return "unknown error code";
}

/* Spatial quadrature point q of the reference element: coordinates and weight. */
static void StSpatialPoint(StElementType type, int q, double xi[3], double *w)
{
  if (type == ST_TET4) {
    /* 4-point rule of degree 2 (points on the lines from the centroid to the vertices) */
    const double a = 0.58541019662496845446, b = 0.13819660112501051518;
    xi[0] = xi[1] = xi[2] = b;
    if (q > 0) xi[q - 1] = a;
    *w = 1.0 / 24.0;
  } else {
    xi[0] = (q & 1) ? st_gauss : -st_gauss;
    xi[1] = (q & 2) ? st_gauss : -st_gauss;
    xi[2] = (q & 4) ? st_gauss : -st_gauss;
    *w    = 1.0;
  }
}

/* Spatial shape functions and their reference derivatives. */
static void StShape(StElementType type, const double xi[3], double N[], double dN[][3])
{
  if (type == ST_TET4) {
    N[0] = 1.0 - xi[0] - xi[1] - xi[2];
    N[1] = xi[0];
    N[2] = xi[1];
    N[3] = xi[2];
    for (int a = 0; a < 4; a++)
      for (int j = 0; j < 3; j++) dN[a][j] = (a == 0) ? -1.0 : (a - 1 == j ? 1.0 : 0.0);
  } else {
    static const double sgn[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                     {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    for (int a = 0; a < 8; a++) {
      double f[3];
      for (int j = 0; j < 3; j++) f[j] = 0.5 * (1.0 + sgn[a][j] * xi[j]);
      N[a]     = f[0] * f[1] * f[2];
      dN[a][0] = 0.5 * sgn[a][0] * f[1] * f[2];
      dN[a][1] = 0.5 * sgn[a][1] * f[0] * f[2];
      dN[a][2] = 0.5 * sgn[a][2] * f[0] * f[1];
    }
  }
}

/* Inverse of a 3x3 matrix and its determinant; returns the determinant (inverse unset if it is <= 0). */
static double StInvert3(const double F[3][3], double Finv[3][3])
{
  double c[3][3];
  c[0][0]    = F[1][1] * F[2][2] - F[1][2] * F[2][1];
  c[0][1]    = F[1][2] * F[2][0] - F[1][0] * F[2][2];
  c[0][2]    = F[1][0] * F[2][1] - F[1][1] * F[2][0];
  c[1][0]    = F[0][2] * F[2][1] - F[0][1] * F[2][2];
  c[1][1]    = F[0][0] * F[2][2] - F[0][2] * F[2][0];
  c[1][2]    = F[0][1] * F[2][0] - F[0][0] * F[2][1];
  c[2][0]    = F[0][1] * F[1][2] - F[0][2] * F[1][1];
  c[2][1]    = F[0][2] * F[1][0] - F[0][0] * F[1][2];
  c[2][2]    = F[0][0] * F[1][1] - F[0][1] * F[1][0];
  double det = F[0][0] * c[0][0] + F[0][1] * c[0][1] + F[0][2] * c[0][2];
  if (!(det > 0.0)) return det;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++) Finv[i][j] = c[j][i] / det;
  return det;
}

/* Geometry at spatial point qs and time point qt (qt = -1: the spatial element at t_n, weight dOmega). */
static int StGeometrySetUp(StElementType type, const double xn[][3], const double xn1[][3], double dt, int qs, int qt,
                           StGeometry *g)
{
  const int nen = StElementNumNodes(type);
  double dNref[ST_MAX_NODES][3], F[3][3] = {{0}}, Finv[3][3], w;
  double T[2], dT[2]                     = {-0.5, 0.5};

  g->nen = nen;
  g->nst = 2 * nen;
  StSpatialPoint(type, qs, g->xi, &w);
  StShape(type, g->xi, g->Ns, dNref);
  g->theta = (qt < 0) ? -1.0 : (qt == 0 ? -st_gauss : st_gauss);
  T[0]     = 0.5 * (1.0 - g->theta);
  T[1]     = 0.5 * (1.0 + g->theta);
  g->t     = 0.5 * (1.0 + g->theta) * dt;
  for (int i = 0; i < 3; i++) g->x[i] = g->v[i] = 0.0;
  for (int a = 0; a < nen; a++) {
    for (int i = 0; i < 3; i++) {
      double X = T[0] * xn[a][i] + T[1] * xn1[a][i];
      g->x[i] += g->Ns[a] * X;
      g->v[i] += g->Ns[a] * (xn1[a][i] - xn[a][i]) / dt;
      for (int j = 0; j < 3; j++) F[i][j] += X * dNref[a][j];
    }
  }
  double det = StInvert3(F, Finv);
  if (!(det > 0.0) || !isfinite(det)) return ST_ERR_INVERTED;
  for (int a = 0; a < nen; a++)
    for (int j = 0; j < 3; j++) {
      g->gs[a][j] = 0.0;
      for (int k = 0; k < 3; k++) g->gs[a][j] += dNref[a][k] * Finv[k][j];
    }
  {
    double V = det * (type == ST_TET4 ? 1.0 / 6.0 : 8.0);
    g->h_vol = (type == ST_TET4) ? cbrt(6.0 * sqrt(2.0) * V) : cbrt(V);
  }
  if (qt < 0) { /* the spatial element at t_n, for the jump term */
    g->weight = w * det;
    return ST_SUCCESS;
  }
  g->weight = w * det * 0.5 * dt; /* 2-point Gauss in theta has unit weights */
  for (int l = 0; l < 2; l++)
    for (int a = 0; a < nen; a++) {
      int A     = l * nen + a;
      double vg = 0.0;
      g->N[A]   = g->Ns[a] * T[l];
      for (int j = 0; j < 3; j++) {
        g->G[A][j] = T[l] * g->gs[a][j];
        vg += g->v[j] * g->G[A][j];
      }
      g->D[A] = g->Ns[a] * dT[l] * 2.0 / dt - vg;
    }
  return ST_SUCCESS;
}

/* Index in U/R of component c (0..3) of space-time node A. */
static inline int StIndex(int nen, int A, int c)
{
  return 8 * (A % nen) + 4 * (A / nen) + c;
}

static void StFieldsEvaluate(const StGeometry *g, const double U[], StFields *f)
{
  memset(f, 0, sizeof(*f));
  for (int A = 0; A < g->nst; A++) {
    const double *UA = &U[StIndex(g->nen, A, 0)];
    for (int i = 0; i < 3; i++) {
      f->u[i] += g->N[A] * UA[i];
      f->dudt[i] += g->D[A] * UA[i];
      f->gp[i] += g->G[A][i] * UA[3];
      for (int j = 0; j < 3; j++) f->L[i][j] += UA[i] * g->G[A][j];
    }
    f->p += g->N[A] * UA[3];
  }
  f->divu = f->L[0][0] + f->L[1][1] + f->L[2][2];
}

/* The direction r of h_RGN at this point from the previous slab's solution u_n^- (nodal values u_prev,
   3 per spatial node): r = grad|u_prev| / |grad|u_prev||, grad taken with this point's spatial gradients.
   Returns 0 and leaves r unset where r is undefined (the volume fallback, stkernel.h). */
static int StDirection(const StGeometry *g, const double u_prev[], double r[3])
{
  double u[3] = {0, 0, 0}, L[3][3] = {{0}}, m[3], speed = 0.0, mnorm = 0.0;
  for (int a = 0; a < g->nen; a++)
    for (int i = 0; i < 3; i++) {
      u[i] += g->Ns[a] * u_prev[3 * a + i];
      for (int j = 0; j < 3; j++) L[i][j] += u_prev[3 * a + i] * g->gs[a][j];
    }
  speed = sqrt(u[0] * u[0] + u[1] * u[1] + u[2] * u[2]);
  if (!(speed > 0.0)) return 0;
  for (int j = 0; j < 3; j++) {
    m[j] = (u[0] * L[0][j] + u[1] * L[1][j] + u[2] * L[2][j]) / speed;
    mnorm += m[j] * m[j];
  }
  mnorm = sqrt(mnorm);
  if (!(mnorm * g->h_vol > ST_RGN_FALLBACK_TOL * speed)) return 0;
  for (int j = 0; j < 3; j++) r[j] = m[j] / mnorm;
  return 1;
}

static void StTauEvaluate(const StContext *ctx, const StGeometry *g, const StFields *f, const double u_prev[], StTau *s)
{
  const double nu = ctx->mu / ctx->rho;
  double r[3];

  s->S = 0.0;
  for (int j = 0; j < 3; j++) s->sigma[j] = 0.0;
  for (int A = 0; A < g->nst; A++) {
    double adv = g->D[A];
    for (int j = 0; j < 3; j++) adv += f->u[j] * g->G[A][j];
    double sg = (adv > 0.0) ? 1.0 : (adv < 0.0 ? -1.0 : 0.0);
    s->S += fabs(adv);
    for (int j = 0; j < 3; j++) s->sigma[j] += sg * g->G[A][j];
  }
  s->speed    = sqrt(f->u[0] * f->u[0] + f->u[1] * f->u[1] + f->u[2] * f->u[2]);
  s->fallback = !StDirection(g, u_prev, r);
  if (s->fallback) {
    s->h = g->h_vol;
    s->H = 2.0 / s->h;
  } else {
    s->H = 0.0;
    for (int a = 0; a < g->nen; a++) s->H += fabs(r[0] * g->gs[a][0] + r[1] * g->gs[a][1] + r[2] * g->gs[a][2]);
    s->h = 2.0 / s->H;
  }
  s->inv3     = nu * s->H * s->H; /* 1/tau_SUGN3 = 4 nu / h^2, independent of U */
  s->tau      = 1.0 / sqrt(s->S * s->S + s->inv3 * s->inv3);
  s->tau12    = 1.0 / s->S;
  s->tau3     = (s->inv3 > 0.0) ? 1.0 / s->inv3 : HUGE_VAL;
  s->tau_lsic = s->tau * s->speed * s->speed;
}

/* d tau / dU_{A,k} and d tau_LSIC / dU_{A,k} for the velocity unknowns (tau does not depend on p; h_RGN,
   from u_prev, does not depend on U: only tau_SUGN12 does). */
static void StTauDerivative(const StGeometry *g, const StFields *f, const StTau *s, double dtau[][3], double dlsic[][3])
{
  const double tau3 = s->tau * s->tau * s->tau;
  for (int A = 0; A < g->nst; A++)
    for (int k = 0; k < 3; k++) {
      dtau[A][k]  = -tau3 * s->S * g->N[A] * s->sigma[k]; /* dS/dU_Ak = N_A sigma_k */
      dlsic[A][k] = dtau[A][k] * s->speed * s->speed + 2.0 * s->tau * f->u[k] * g->N[A];
    }
}

static int StCheckArguments(const StContext *ctx, StElementType type, const void *xn, const void *xn1, const void *U)
{
  if (!ctx || !xn || !xn1 || !U) return ST_ERR_ARGUMENT;
  if (StElementNumNodes(type) == 0) return ST_ERR_ARGUMENT;
  if (!(ctx->rho > 0.0) || !(ctx->mu >= 0.0) || !(ctx->dt > 0.0)) return ST_ERR_ARGUMENT;
  if (!isfinite(ctx->rho) || !isfinite(ctx->mu) || !isfinite(ctx->dt)) return ST_ERR_ARGUMENT;
  return ST_SUCCESS;
}

/* The jump term int_{Omega_n} w_n^+ . rho (u_n^+ - u_n^-): into R (if R) and J (if J). */
static int StJumpTerm(const StContext *ctx, StElementType type, const double xn[][3], const double U[],
                      const double u_prev[], double R[], double J[])
{
  const int nen = StElementNumNodes(type), n = 8 * nen;
  for (int qs = 0; qs < StNumSpatialPoints(type); qs++) {
    StGeometry g;
    int err = StGeometrySetUp(type, xn, xn, ctx->dt, qs, -1, &g);
    if (err) return err;
    const double w = ctx->rho * g.weight;
    if (R) {
      double du[3] = {0, 0, 0};
      for (int a = 0; a < nen; a++)
        for (int c = 0; c < 3; c++) du[c] += g.Ns[a] * (U[8 * a + c] - u_prev[3 * a + c]);
      for (int b = 0; b < nen; b++)
        for (int c = 0; c < 3; c++) R[8 * b + c] += w * g.Ns[b] * du[c];
    }
    if (J) {
      for (int b = 0; b < nen; b++)
        for (int a = 0; a < nen; a++)
          for (int c = 0; c < 3; c++) J[(8 * b + c) * n + 8 * a + c] += w * g.Ns[b] * g.Ns[a];
    }
  }
  return ST_SUCCESS;
}

/* div(2 mu eps) of the field whose gradient at space-time node A = l nen + a is the nodal value
   P_A = grad_proj[18 a + 9 l + 3 i + j] (du_i/dx_j) interpolated with the space-time shape functions:
   visc_i = mu sum_A sum_j G_Aj (P_A,ij + P_A,ji). */
static void StViscousTerm(const StGeometry *g, double mu, const double grad_proj[], double visc[3])
{
  for (int i = 0; i < 3; i++) visc[i] = 0.0;
  for (int A = 0; A < g->nst; A++) {
    const double *P = &grad_proj[18 * (A % g->nen) + 9 * (A / g->nen)];
    for (int i = 0; i < 3; i++)
      for (int j = 0; j < 3; j++) visc[i] += mu * g->G[A][j] * (P[3 * i + j] + P[3 * j + i]);
  }
}

/* The space-time integrals: residual with tau from U_tau (if R), Jacobian at U (if J, with U_tau = U). */
static int StVolumeTerms(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                         const double U[], const double U_tau[], const double u_prev[], const double grad_proj[],
                         double R[], double J[])
{
  const int nen = StElementNumNodes(type), n = 8 * nen;
  const double rho = ctx->rho, mu = ctx->mu;
  const int lsic = ctx->include_lsic != 0, exact = J && !ctx->freeze_tau_in_jacobian;

  for (int qt = 0; qt < 2; qt++)
    for (int qs = 0; qs < StNumSpatialPoints(type); qs++) {
      StGeometry g;
      StFields f, ft;
      StTau s;
      double rm[3], acc[3], adv[2 * ST_MAX_NODES];
      int err = StGeometrySetUp(type, xn, xn1, ctx->dt, qs, qt, &g);
      if (err) return err;
      StFieldsEvaluate(&g, U, &f);
      if (U_tau != U) StFieldsEvaluate(&g, U_tau, &ft);
      StTauEvaluate(ctx, &g, (U_tau != U) ? &ft : &f, u_prev, &s);
      const double dQ = g.weight, tau = s.tau, tl = lsic ? s.tau_lsic : 0.0;
      for (int i = 0; i < 3; i++) {
        acc[i] = f.dudt[i] + f.L[i][0] * f.u[0] + f.L[i][1] * f.u[1] + f.L[i][2] * f.u[2];
        rm[i]  = rho * acc[i] + f.gp[i];
      }
      if (grad_proj) { /* - div(2 mu eps(u)) of the strong residual from the projected gradient (data) */
        double visc[3];
        StViscousTerm(&g, mu, grad_proj, visc);
        for (int i = 0; i < 3; i++) rm[i] -= visc[i];
      }
      for (int A = 0; A < g.nst; A++) adv[A] = g.D[A] + f.u[0] * g.G[A][0] + f.u[1] * g.G[A][1] + f.u[2] * g.G[A][2];

      if (R) {
        for (int B = 0; B < g.nst; B++) {
          const double *GB = g.G[B];
          for (int i = 0; i < 3; i++) {
            double visc = 0.0;
            for (int j = 0; j < 3; j++) visc += GB[j] * (f.L[i][j] + f.L[j][i]);
            R[StIndex(nen, B, i)] += dQ * (rho * g.N[B] * acc[i] + mu * visc - f.p * GB[i] + tau * adv[B] * rm[i] +
                                           tl * rho * GB[i] * f.divu);
          }
          R[StIndex(nen, B, 3)] += dQ * (g.N[B] * f.divu + tau / rho * (GB[0] * rm[0] + GB[1] * rm[1] + GB[2] * rm[2]));
        }
      }
      if (!J) continue;

      double dtau[2 * ST_MAX_NODES][3], dlsic[2 * ST_MAX_NODES][3];
      memset(dtau, 0, sizeof(dtau));
      memset(dlsic, 0, sizeof(dlsic));
      if (exact) StTauDerivative(&g, &f, &s, dtau, dlsic);
      if (!lsic) memset(dlsic, 0, sizeof(dlsic));

      /* Per trial node A (columns): index, and e_A = tau_LSIC G_A + div u d(tau_LSIC)/dU_A */
      int col[2 * ST_MAX_NODES];
      double eA[2 * ST_MAX_NODES][3];
      for (int A = 0; A < g.nst; A++) {
        col[A] = StIndex(nen, A, 0);
        for (int k = 0; k < 3; k++) eA[A][k] = tl * g.G[A][k] + f.divu * dlsic[A][k];
      }
      for (int B = 0; B < g.nst; B++) {
        /* Per test node B (rows), everything already multiplied by dQ. The momentum block is
           val_ik = delta_ik (wB adv_A + mu G_B.G_A) + N_A M_ik + mu G_Ai G_Bk + a_i dtau_Ak + b_i e_Ak. */
        const double *GB = g.G[B];
        const double wB  = dQ * rho * (g.N[B] + tau * adv[B]); /* Galerkin + SUPG weight of d(acc) */
        double M[3][3], a[3], b[3], muG[3], pc[3], gq[3], cN, cT, cL[3], cR, cP[3];
        for (int i = 0; i < 3; i++) {
          for (int k = 0; k < 3; k++) M[i][k] = wB * f.L[i][k] + dQ * tau * GB[k] * rm[i];
          a[i]   = dQ * adv[B] * rm[i];
          b[i]   = dQ * rho * GB[i];
          muG[i] = dQ * mu * GB[i];
          pc[i]  = dQ * tau * adv[B];
          gq[i]  = dQ * GB[i];
          cP[i]  = dQ * tau / rho * GB[i];
          cL[i]  = dQ * tau * (f.L[0][i] * GB[0] + f.L[1][i] * GB[1] + f.L[2][i] * GB[2]);
        }
        cN = dQ * g.N[B];
        cT = dQ * tau;
        cR = dQ / rho * (GB[0] * rm[0] + GB[1] * rm[1] + GB[2] * rm[2]);
        double *Jm[3], *Jc = &J[StIndex(nen, B, 3) * n];
        for (int i = 0; i < 3; i++) Jm[i] = &J[StIndex(nen, B, i) * n];
        for (int A = 0; A < g.nst; A++) {
          const double *GA = g.G[A], *dA = dtau[A], NA = g.N[A];
          const double diag = wB * adv[A] + (muG[0] * GA[0] + muG[1] * GA[1] + muG[2] * GA[2]);
          const int cA      = col[A];
          for (int i = 0; i < 3; i++) {
            double *Jrow = Jm[i] + cA;
            for (int k = 0; k < 3; k++) Jrow[k] += NA * M[i][k] + muG[k] * GA[i] + a[i] * dA[k] + b[i] * eA[A][k];
            Jrow[i] += diag;
            Jrow[3] += pc[i] * GA[i] - NA * gq[i];
          }
          for (int k = 0; k < 3; k++) Jc[cA + k] += cN * GA[k] + cT * GB[k] * adv[A] + NA * cL[k] + dA[k] * cR;
          Jc[cA + 3] += cP[0] * GA[0] + cP[1] * GA[1] + cP[2] * GA[2];
        }
      }
    }
  return ST_SUCCESS;
}

static int StResidual(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                      const double U[], const double U_tau[], const double u_prev[], const double grad_proj[],
                      double R[])
{
  int err = StCheckArguments(ctx, type, xn, xn1, U);
  if (err) return err;
  if (!U_tau || !u_prev || !R) return ST_ERR_ARGUMENT;
  memset(R, 0, sizeof(double) * 8 * StElementNumNodes(type));
  err = StVolumeTerms(ctx, type, xn, xn1, U, U_tau, u_prev, grad_proj, R, NULL);
  if (err) return err;
  return StJumpTerm(ctx, type, xn, U, u_prev, R, NULL);
}

int StElementResidualLaggedTau(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                               const double U[], const double U_tau[], const double u_prev[], double R[])
{
  return StResidual(ctx, type, xn, xn1, U, U_tau, u_prev, NULL, R);
}

int StElementResidual(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                      const double U[], const double u_prev[], double R[])
{
  return StResidual(ctx, type, xn, xn1, U, U, u_prev, NULL, R);
}

int StElementResidualProjected(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                               const double U[], const double u_prev[], const double grad_proj[], double R[])
{
  if (!grad_proj) return ST_ERR_ARGUMENT;
  return StResidual(ctx, type, xn, xn1, U, U, u_prev, grad_proj, R);
}

static int StJacobian(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                      const double U[], const double u_prev[], const double grad_proj[], double R[], double J[])
{
  int err = StCheckArguments(ctx, type, xn, xn1, U);
  if (err) return err;
  if (!J || !u_prev) return ST_ERR_ARGUMENT;
  const int n = 8 * StElementNumNodes(type);
  memset(J, 0, sizeof(double) * n * n);
  if (R) memset(R, 0, sizeof(double) * n);
  err = StVolumeTerms(ctx, type, xn, xn1, U, U, u_prev, grad_proj, R, J);
  if (err) return err;
  return StJumpTerm(ctx, type, xn, U, u_prev, R, J);
}

int StElementJacobian(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                      const double U[], const double u_prev[], double R[], double J[])
{
  return StJacobian(ctx, type, xn, xn1, U, u_prev, NULL, R, J);
}

int StElementJacobianProjected(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                               const double U[], const double u_prev[], const double grad_proj[], double R[],
                               double J[])
{
  if (!grad_proj) return ST_ERR_ARGUMENT;
  return StJacobian(ctx, type, xn, xn1, U, u_prev, grad_proj, R, J);
}

int StElementGradientMoments(StElementType type, const double xn[][3], const double xn1[][3], const double U[],
                             double M[], double P[])
{
  if (!xn || !xn1 || !U || !M || !P || StElementNumNodes(type) == 0) return ST_ERR_ARGUMENT;
  const int nen = StElementNumNodes(type);
  memset(M, 0, sizeof(double) * 2 * nen);
  memset(P, 0, sizeof(double) * 18 * nen);
  for (int l = 0; l < 2; l++) {
    const double(*x)[3] = l ? xn1 : xn;
    for (int qs = 0; qs < StNumSpatialPoints(type); qs++) {
      StGeometry g;
      double L[3][3] = {{0}};
      int err        = StGeometrySetUp(type, x, x, 1.0, qs, -1, &g); /* the spatial element at this level */
      if (err) return err;
      for (int a = 0; a < nen; a++)
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) L[i][j] += U[8 * a + 4 * l + i] * g.gs[a][j];
      for (int a = 0; a < nen; a++) {
        const double w = g.weight * g.Ns[a];
        M[2 * a + l] += w;
        for (int i = 0; i < 3; i++)
          for (int j = 0; j < 3; j++) P[18 * a + 9 * l + 3 * i + j] += w * L[i][j];
      }
    }
  }
  return ST_SUCCESS;
}

int StElementReactionForce(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                           const double U[], const double u_prev[], double F[])
{
  double R[ST_MAX_DOF];
  if (!F) return ST_ERR_ARGUMENT;
  int err = StElementResidual(ctx, type, xn, xn1, U, u_prev, R);
  if (err) return err;
  for (int a = 0; a < StElementNumNodes(type); a++)
    for (int c = 0; c < 3; c++) F[3 * a + c] = -(R[8 * a + c] + R[8 * a + 4 + c]) / ctx->dt;
  return ST_SUCCESS;
}

int StElementPointData(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3],
                       const double U[], const double u_prev[], StPointData data[])
{
  int err = StCheckArguments(ctx, type, xn, xn1, U);
  if (err) return err;
  if (!data || !u_prev) return ST_ERR_ARGUMENT;
  const int nqs = StNumSpatialPoints(type);
  for (int qt = 0; qt < 2; qt++)
    for (int qs = 0; qs < nqs; qs++) {
      StGeometry g;
      StFields f;
      StTau s;
      StPointData *d = &data[qt * nqs + qs];
      err            = StGeometrySetUp(type, xn, xn1, ctx->dt, qs, qt, &g);
      if (err) return err;
      StFieldsEvaluate(&g, U, &f);
      StTauEvaluate(ctx, &g, &f, u_prev, &s);
      d->weight = g.weight;
      d->theta  = g.theta;
      d->t      = g.t;
      d->p      = f.p;
      for (int i = 0; i < 3; i++) {
        d->xi[i]            = g.xi[i];
        d->x[i]             = g.x[i];
        d->mesh_velocity[i] = g.v[i];
        d->u[i]             = f.u[i];
        d->dudt[i]          = f.dudt[i];
        d->grad_p[i]        = f.gp[i];
        for (int j = 0; j < 3; j++) d->grad_u[i][j] = f.L[i][j];
      }
      d->tau_sugn12     = s.tau12;
      d->tau_sugn3      = s.tau3;
      d->h_rgn          = s.h;
      d->tau_supg       = s.tau;
      d->tau_pspg       = s.tau;
      d->tau_lsic       = s.tau_lsic;
      d->h_rgn_fallback = s.fallback;
    }
  return ST_SUCCESS;
}
