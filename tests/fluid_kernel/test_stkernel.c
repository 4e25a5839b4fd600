/* Tests of the DSD/SST space-time element kernels (fluid/stkernel.h).

   test-stkernel jacobian | gcl | hydrostatic | tau | volume | newton | viscous

   Each prints its measured figures and exits non-zero on failure. Geometry, volumes, surface integrals and
   the closed-form tau values are computed here independently of the kernel. */
#include "stkernel.h"

#include <math.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

static int failures = 0;

static void Check(int ok, const char *what, double value, double limit)
{
  printf("  %-66s %10.3e  (limit %.1e)  %s\n", what, value, limit, ok ? "ok" : "FAILED");
  if (!ok) failures++;
}

static void CheckLess(const char *what, double value, double limit)
{
  Check(value < limit, what, value, limit);
}

/* --- deterministic random numbers --------------------------------------------------------------- */
static unsigned long long rng_state = 88172645463325252ULL;
static double Random(void) /* uniform in [-1, 1] */
{
  rng_state ^= rng_state << 13;
  rng_state ^= rng_state >> 7;
  rng_state ^= rng_state << 17;
  return 2.0 * ((double)(rng_state >> 11) / 9007199254740992.0) - 1.0;
}

/* --- independent geometry -------------------------------------------------------------------------- */
static const int hex_bits[8][3] = {{0, 0, 0}, {1, 0, 0}, {1, 1, 0}, {0, 1, 0},
                                   {0, 0, 1}, {1, 0, 1}, {1, 1, 1}, {0, 1, 1}};

static double Det3(const double a[3], const double b[3], const double c[3])
{
  return a[0] * (b[1] * c[2] - b[2] * c[1]) - a[1] * (b[0] * c[2] - b[2] * c[0]) + a[2] * (b[0] * c[1] - b[1] * c[0]);
}

static double TetVolume(const double x[][3])
{
  double e[3][3];
  for (int k = 0; k < 3; k++)
    for (int i = 0; i < 3; i++) e[k][i] = x[k + 1][i] - x[0][i];
  return Det3(e[0], e[1], e[2]) / 6.0;
}

/* Volume of a trilinear hexahedron with nodes on [0,1]^3 bits, by 3x3x3 Gauss (exact: det is of degree 2
   in each variable). */
static double HexVolume(const double x[][3])
{
  const double gp[3] = {-sqrt(0.6), 0.0, sqrt(0.6)}, gw[3] = {5.0 / 9.0, 8.0 / 9.0, 5.0 / 9.0};
  double V = 0.0;
  for (int i = 0; i < 3; i++)
    for (int j = 0; j < 3; j++)
      for (int k = 0; k < 3; k++) {
        double s[3] = {0.5 * (1 + gp[i]), 0.5 * (1 + gp[j]), 0.5 * (1 + gp[k])}, F[3][3] = {{0}};
        for (int a = 0; a < 8; a++) {
          double f[3], df[3];
          for (int d = 0; d < 3; d++) {
            f[d]  = hex_bits[a][d] ? s[d] : 1.0 - s[d];
            df[d] = hex_bits[a][d] ? 1.0 : -1.0;
          }
          double dN[3] = {df[0] * f[1] * f[2], f[0] * df[1] * f[2], f[0] * f[1] * df[2]};
          for (int r = 0; r < 3; r++)
            for (int c = 0; c < 3; c++) F[r][c] += x[a][r] * dN[c]; /* d/ds on [0,1]^3 */
        }
        double c0[3] = {F[0][0], F[1][0], F[2][0]}, c1[3] = {F[0][1], F[1][1], F[2][1]},
               c2[3] = {F[0][2], F[1][2], F[2][2]};
        V += gw[i] * gw[j] * gw[k] / 8.0 * Det3(c0, c1, c2);
      }
  return V;
}

static double ElementVolume(StElementType type, const double x[][3])
{
  return type == ST_TET4 ? TetVolume(x) : HexVolume(x);
}

/* x(t) = (1 - s) xn + s xn1 */
static void Interpolate(int nen, const double xn[][3], const double xn1[][3], double s, double x[][3])
{
  for (int a = 0; a < nen; a++)
    for (int i = 0; i < 3; i++) x[a][i] = (1.0 - s) * xn[a][i] + s * xn1[a][i];
}

/* A distorted element of size h around c: reference nodes, random perturbation of relative amplitude amp. */
static void RandomElement(StElementType type, double h, double amp, const double c[3], double x[][3])
{
  static const double tet[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
  int nen                       = StElementNumNodes(type);
  for (int a = 0; a < nen; a++)
    for (int i = 0; i < 3; i++) {
      double r = (type == ST_TET4) ? tet[a][i] : hex_bits[a][i];
      x[a][i]  = c[i] + h * (r + amp * Random());
    }
}

/* --- the patch: 3x3x3 grid nodes, 8 hexahedra or 48 tetrahedra (Kuhn), one interior node (13) ---- */
#define PATCH_NODES 27
#define PATCH_INTERIOR 13
typedef struct {
  StElementType type;
  int nel, nen;
  int conn[48][8];
} Patch;

static void PatchCreate(StElementType type, Patch *P)
{
  static const int perm[6][3] = {{0, 1, 2}, {0, 2, 1}, {1, 0, 2}, {1, 2, 0}, {2, 0, 1}, {2, 1, 0}};
  P->type                     = type;
  P->nen                      = StElementNumNodes(type);
  P->nel                      = 0;
  for (int K = 0; K < 2; K++)
    for (int Jj = 0; Jj < 2; Jj++)
      for (int I = 0; I < 2; I++) {
        int corner[8];
        for (int a = 0; a < 8; a++)
          corner[a] = (I + hex_bits[a][0]) + 3 * (Jj + hex_bits[a][1]) + 9 * (K + hex_bits[a][2]);
        if (type == ST_HEX8) {
          memcpy(P->conn[P->nel++], corner, sizeof(corner));
          continue;
        }
        for (int q = 0; q < 6; q++) {
          int b[3] = {0, 0, 0}, *c = P->conn[P->nel++];
          for (int v = 0; v < 4; v++) {
            if (v > 0) b[perm[q][v - 1]] = 1;
            c[v] = (I + b[0]) + 3 * (Jj + b[1]) + 9 * (K + b[2]);
          }
          /* odd permutations give negatively oriented tetrahedra: swap two nodes */
          if (q == 1 || q == 2 || q == 5) {
            int t = c[1];
            c[1]  = c[2];
            c[2]  = t;
          }
        }
      }
}

static void PatchGather(const Patch *P, int e, const double X[][3], double x[][3])
{
  for (int a = 0; a < P->nen; a++)
    for (int i = 0; i < 3; i++) x[a][i] = X[P->conn[e][a]][i];
}

/* Assemble R over the patch; Rmax[8 node + k] = the largest |element contribution| to that row. */
static int PatchResidual(const StContext *ctx, const Patch *P, const double Xn[][3], const double Xn1[][3],
                         const double Ug[], const double uprev_g[], double Rg[], double Rmax[])
{
  memset(Rg, 0, sizeof(double) * 8 * PATCH_NODES);
  memset(Rmax, 0, sizeof(double) * 8 * PATCH_NODES);
  for (int e = 0; e < P->nel; e++) {
    double xn[8][3], xn1[8][3], U[64], up[24], R[64];
    PatchGather(P, e, Xn, xn);
    PatchGather(P, e, Xn1, xn1);
    for (int a = 0; a < P->nen; a++) {
      int A = P->conn[e][a];
      memcpy(&U[8 * a], &Ug[8 * A], 8 * sizeof(double));
      memcpy(&up[3 * a], &uprev_g[3 * A], 3 * sizeof(double));
    }
    int err = StElementResidual(ctx, P->type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, R);
    if (err) {
      printf("  element %d: %s\n", e, StErrorString(err));
      return err;
    }
    for (int a = 0; a < P->nen; a++)
      for (int k = 0; k < 8; k++) {
        int row = 8 * P->conn[e][a] + k;
        Rg[row] += R[8 * a + k];
        if (fabs(R[8 * a + k]) > Rmax[row]) Rmax[row] = fabs(R[8 * a + k]);
      }
  }
  return 0;
}

/* Grid nodes of spacing h, every node perturbed by amp h (amp_interior for node 13). */
static void PatchNodes(double h, double amp, double amp_interior, double X[][3])
{
  for (int k = 0; k < 3; k++)
    for (int j = 0; j < 3; j++)
      for (int i = 0; i < 3; i++) {
        int n       = i + 3 * j + 9 * k;
        double a    = (n == PATCH_INTERIOR) ? amp_interior : amp;
        double g[3] = {i, j, k};
        for (int d = 0; d < 3; d++) X[n][d] = h * (g[d] + a * Random());
      }
}

/* The patch at t_{n+1}: rotated, stretched, translated and perturbed again (an arbitrary motion). */
static void PatchMove(double h, double amp, const double Xn[][3], double Xn1[][3])
{
  const double ang = 0.3, cs = cos(ang), sn = sin(ang);
  for (int n = 0; n < PATCH_NODES; n++) {
    double y[3] = {cs * Xn[n][0] - sn * Xn[n][1], sn * Xn[n][0] + cs * Xn[n][1], Xn[n][2]};
    Xn1[n][0]   = 1.2 * y[0] + 0.1 * y[2] + 0.4 * h + amp * h * Random();
    Xn1[n][1]   = 0.9 * y[1] - 0.2 * h + amp * h * Random();
    Xn1[n][2]   = 1.1 * y[2] + 0.05 * y[0] + 0.3 * h + amp * h * Random();
  }
}

static double PatchVolume(const Patch *P, const double X[][3])
{
  double V = 0.0;
  for (int e = 0; e < P->nel; e++) {
    double x[8][3];
    PatchGather(P, e, X, x);
    V += ElementVolume(P->type, (const double(*)[3])x);
  }
  return V;
}

static const char *TypeName(StElementType type)
{
  return type == ST_TET4 ? "tet" : "hex";
}

/* ---------------------------------------------------------------------------------------------- */
/* (a) the Jacobian against central differences of the residual                                     */

/* Blockwise relative difference: max over the 4 blocks (momentum/continuity rows x velocity/pressure
   columns) of max|A - B| / max|B| in that block. */
static double BlockDifference(int n, const double A[], const double B[])
{
  double worst = 0.0;
  for (int rb = 0; rb < 2; rb++)
    for (int cb = 0; cb < 2; cb++) {
      double dmax = 0.0, bmax = 0.0;
      for (int i = 0; i < n; i++)
        for (int j = 0; j < n; j++) {
          if (((i % 4) == 3) != rb || ((j % 4) == 3) != cb) continue;
          dmax = fmax(dmax, fabs(A[i * n + j] - B[i * n + j]));
          bmax = fmax(bmax, fabs(B[i * n + j]));
        }
      if (bmax > 0.0) worst = fmax(worst, dmax / bmax);
    }
  return worst;
}

static int TestJacobian(void)
{
  typedef struct {
    const char *name;
    double rho, mu, dt, h, uscale, pscale, motion;
  } Regime;
  const Regime regimes[] = {
      {"unit scales, Re_h ~ 20", 1.3, 0.07, 0.3, 1.0, 1.0, 2.0, 0.25},
      {"blood: rho 1000, mu 4e-3, h 0.5 mm, dt 1 ms, 0.4 m/s, 10 kPa", 1000.0, 4.0e-3, 1.0e-3, 5.0e-4, 0.4, 1.0e4, 0.2},
      {"viscous: Stokes-dominated tau", 1.0, 5.0, 0.5, 0.1, 0.2, 1.0, 0.15},
  };
  double worst_exact = 0.0, worst_frozen = 0.0, min_gap = HUGE_VAL, worst_rj = 0.0;
  printf("(a) Jacobian vs central differences of R, random states on distorted moving elements\n");
  for (int t = 0; t < 2; t++) {
    StElementType type = t ? ST_HEX8 : ST_TET4;
    const int nen = StElementNumNodes(type), n = 8 * nen;
    for (size_t r = 0; r < sizeof(regimes) / sizeof(regimes[0]); r++)
      for (int lsic = 0; lsic < 2; lsic++)
        for (int trial = 0; trial < 3; trial++) {
          const Regime *g = &regimes[r];
          StContext ctx   = {g->rho, g->mu, g->dt, lsic, 0};
          double xn[8][3], xn1[8][3], c0[3] = {0.1, -0.2, 0.3}, U[64], up[24], Rp[64], Rm[64];
          double J[64 * 64], Jf[64 * 64], Jfd[64 * 64], Jfdl[64 * 64], Up[64], Um[64];
          RandomElement(type, g->h, 0.2, c0, xn);
          double shift[3] = {g->motion * g->h * Random(), g->motion * g->h * Random(), g->motion * g->h * Random()};
          for (int a = 0; a < nen; a++)
            for (int i = 0; i < 3; i++) xn1[a][i] = xn[a][i] + shift[i] + g->motion * g->h * Random();
          for (int j = 0; j < n; j++) U[j] = ((j % 4) == 3) ? g->pscale * Random() : g->uscale * (0.5 + Random());
          for (int j = 0; j < 3 * nen; j++) up[j] = g->uscale * Random();
          int err = StElementJacobian(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, NULL, J);
          ctx.freeze_tau_in_jacobian = 1;
          err                        = err ? err
                                           : StElementJacobian(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, NULL, Jf);
          if (!err) { /* the residual that comes with the Jacobian is StElementResidual's */
            double R1[64], R2[64], d = 0.0, m = 0.0;
            err = StElementJacobian(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, R1, Jfd);
            err = err ? err : StElementResidual(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, R2);
            for (int i = 0; i < n; i++) d = fmax(d, fabs(R1[i] - R2[i])), m = fmax(m, fabs(R2[i]));
            worst_rj = fmax(worst_rj, d / m);
          }
          if (err) {
            printf("  %s: %s\n", TypeName(type), StErrorString(err));
            failures++;
            continue;
          }
          for (int j = 0; j < n; j++) {
            double step = 1e-6 * (((j % 4) == 3) ? g->pscale : g->uscale);
            memcpy(Up, U, sizeof(double) * n);
            memcpy(Um, U, sizeof(double) * n);
            Up[j] += step;
            Um[j] -= step;
            StElementResidual(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, Up, up, Rp);
            StElementResidual(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, Um, up, Rm);
            for (int i = 0; i < n; i++) Jfd[i * n + j] = (Rp[i] - Rm[i]) / (2.0 * step);
            StElementResidualLaggedTau(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, Up, U, up, Rp);
            StElementResidualLaggedTau(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, Um, U, up, Rm);
            for (int i = 0; i < n; i++) Jfdl[i * n + j] = (Rp[i] - Rm[i]) / (2.0 * step);
          }
          double e_exact = BlockDifference(n, J, Jfd), e_frozen = BlockDifference(n, Jf, Jfdl);
          double gap   = BlockDifference(n, Jf, Jfd); /* how much the tau derivatives matter */
          worst_exact  = fmax(worst_exact, e_exact);
          worst_frozen = fmax(worst_frozen, e_frozen);
          if (g->mu * g->dt < g->rho * g->h * g->h) /* tau depends on U only through tau_SUGN12 (stkernel.h), */
            min_gap = fmin(min_gap, gap);           /* which the Stokes-dominated regime hides */
          if (trial == 0)
            printf("  %s, %-58s lsic %d: exact %.1e, frozen %.1e, |frozen - exact| %.1e\n", TypeName(type), g->name,
                   lsic, e_exact, e_frozen, gap);
        }
  }
  CheckLess("worst blockwise rel. error, exact Jacobian vs FD of R", worst_exact, 1e-6);
  CheckLess("worst blockwise rel. error, frozen-tau Jacobian vs FD of lagged-tau R", worst_frozen, 1e-6);
  CheckLess("R returned by StElementJacobian vs StElementResidual, rel.", worst_rj, 1e-15);
  Check(min_gap > 1e-4, "smallest difference frozen vs FD of R, advective regimes (test can tell)", min_gap, 1e-4);
  return 0;
}

/* ---------------------------------------------------------------------------------------------- */
/* (b) geometric conservation on an arbitrarily moving patch                                          */

static int TestGcl(void)
{
  printf("(b) uniform flow on an arbitrarily moving patch (27 nodes, interior node %d)\n", PATCH_INTERIOR);
  for (int t = 0; t < 2; t++) {
    StElementType type = t ? ST_HEX8 : ST_TET4;
    Patch P;
    double Xn[PATCH_NODES][3], Xn1[PATCH_NODES][3], Ug[8 * PATCH_NODES], up[3 * PATCH_NODES];
    double Rg[8 * PATCH_NODES], Rmax[8 * PATCH_NODES], U0[3] = {0.7, -0.3, 0.45}, p0 = 1.3e4, h = 1e-3;
    StContext ctx = {1000.0, 4.0e-3, 2.0e-3, 1, 0};
    char what[160];
    PatchCreate(type, &P);
    PatchNodes(h, 0.15, 0.3, Xn);
    PatchMove(h, 0.15, (const double(*)[3])Xn, Xn1);
    for (int n = 0; n < PATCH_NODES; n++) {
      for (int l = 0; l < 2; l++) {
        for (int c = 0; c < 3; c++) Ug[8 * n + 4 * l + c] = U0[c];
        Ug[8 * n + 4 * l + 3] = p0;
      }
      for (int c = 0; c < 3; c++) up[3 * n + c] = U0[c];
    }
    if (PatchResidual(&ctx, &P, (const double(*)[3])Xn, (const double(*)[3])Xn1, Ug, up, Rg, Rmax)) {
      failures++;
      continue;
    }
    /* Element rows at the interior node are O(p0 h^2 dt) (the pressure term); they cancel only through the
       discrete identity sum_e int_Q grad N_a dQ = 0 on the moving, deforming mesh. Continuity rows vanish
       element by element (div u = 0, r_M = 0), so the scale is that of the momentum rows. */
    double rint = 0.0, escale = 0.0, vmax = 0.0;
    for (int k = 0; k < 8; k++) {
      rint   = fmax(rint, fabs(Rg[8 * PATCH_INTERIOR + k]));
      escale = fmax(escale, Rmax[8 * PATCH_INTERIOR + k]);
    }
    double rel = rint / escale;
    for (int n = 0; n < PATCH_NODES; n++)
      for (int i = 0; i < 3; i++) vmax = fmax(vmax, fabs(Xn1[n][i] - Xn[n][i]) / ctx.dt);
    printf("  %s: %d elements, mesh speed up to %.2f m/s (flow 0.9 m/s), largest element row at the interior "
           "node %.3e, assembled %.3e\n",
           TypeName(type), P.nel, vmax, escale, rint);
    snprintf(what, sizeof(what), "%s: interior rows |sum R| / max |element R| (u, p uniform)", TypeName(type));
    CheckLess(what, rel, 1e-12);

    /* The interior node's motion must be invisible to a uniform flow: every row of every node (boundary
       nodes included, where the pressure term is int_Q p0 N_a n over the moving boundary) stays the same when
       node 13 follows another trajectory inside the patch. */
    {
      double Xn_b[PATCH_NODES][3], Xn1_b[PATCH_NODES][3], Rg_b[8 * PATCH_NODES], Rmax_b[8 * PATCH_NODES];
      double dmax = 0.0, rscale = 0.0;
      memcpy(Xn_b, Xn, sizeof(Xn));
      memcpy(Xn1_b, Xn1, sizeof(Xn1));
      for (int i = 0; i < 3; i++) {
        Xn_b[PATCH_INTERIOR][i] += 0.2 * h * Random();
        Xn1_b[PATCH_INTERIOR][i] += 0.25 * h * Random();
      }
      if (PatchResidual(&ctx, &P, (const double(*)[3])Xn_b, (const double(*)[3])Xn1_b, Ug, up, Rg_b, Rmax_b)) {
        failures++;
        continue;
      }
      for (int k = 0; k < 8 * PATCH_NODES; k++) {
        dmax   = fmax(dmax, fabs(Rg_b[k] - Rg[k]));
        rscale = fmax(rscale, fabs(Rg[k]));
      }
      snprintf(what, sizeof(what), "%s: another interior-node trajectory, max |dR| / max |R| (all rows)",
               TypeName(type));
      CheckLess(what, dmax / rscale, 1e-12);
    }

    /* Momentum budget with a jump: u_n^- = U0 - dU; the whole patch's momentum rows sum to rho dU |Omega_n|. */
    double dU[3] = {0.05, 0.02, -0.04}, total[3] = {0, 0, 0}, scale = 0.0;
    for (int n = 0; n < PATCH_NODES; n++)
      for (int c = 0; c < 3; c++) up[3 * n + c] = U0[c] - dU[c];
    PatchResidual(&ctx, &P, (const double(*)[3])Xn, (const double(*)[3])Xn1, Ug, up, Rg, Rmax);
    double Vn = PatchVolume(&P, (const double(*)[3])Xn), err = 0.0;
    for (int n = 0; n < PATCH_NODES; n++)
      for (int c = 0; c < 3; c++) {
        total[c] += Rg[8 * n + c] + Rg[8 * n + 4 + c];
        scale = fmax(scale, Rmax[8 * n + c]);
      }
    for (int c = 0; c < 3; c++) err = fmax(err, fabs(total[c] - ctx.rho * dU[c] * Vn) / (ctx.rho * fabs(dU[c]) * Vn));
    snprintf(what, sizeof(what), "%s: sum of all momentum rows vs rho dU |Omega_n| (jump only), rel.", TypeName(type));
    CheckLess(what, err, 1e-10);

    /* A steady linear field u = A x + b sampled at the moving nodes: du/dt at fixed x must vanish although
       the nodal values change in time; grad u must be A. */
    const double Am[3][3] = {{0.3, -1.2, 0.5}, {0.8, 0.1, -0.4}, {-0.6, 0.9, 0.2}}, b[3] = {0.2, -0.1, 0.3};
    double dudt = 0.0, dtheta = 0.0, gerr = 0.0;
    for (int e = 0; e < P.nel; e++) {
      double xn[8][3], xn1[8][3], U[64];
      StPointData d[ST_MAX_QPOINTS];
      PatchGather(&P, e, (const double(*)[3])Xn, xn);
      PatchGather(&P, e, (const double(*)[3])Xn1, xn1);
      for (int a = 0; a < P.nen; a++)
        for (int i = 0; i < 3; i++) {
          U[8 * a + i] = b[i] + Am[i][0] * xn[a][0] * 1e3 + Am[i][1] * xn[a][1] * 1e3 + Am[i][2] * xn[a][2] * 1e3;
          U[8 * a + 4 + i] =
              b[i] + Am[i][0] * xn1[a][0] * 1e3 + Am[i][1] * xn1[a][1] * 1e3 + Am[i][2] * xn1[a][2] * 1e3;
          U[8 * a + 3] = U[8 * a + 7] = p0;
        }
      double upe[24];
      for (int a = 0; a < P.nen; a++)
        for (int i = 0; i < 3; i++) upe[3 * a + i] = U[8 * a + i];
      StElementPointData(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, upe, d);
      for (int q = 0; q < StElementNumQuadraturePoints(type); q++)
        for (int i = 0; i < 3; i++) {
          double Av = 0.0;
          for (int j = 0; j < 3; j++) {
            Av += 1e3 * Am[i][j] * d[q].mesh_velocity[j];
            gerr = fmax(gerr, fabs(d[q].grad_u[i][j] - 1e3 * Am[i][j]) / 1e3);
          }
          dudt   = fmax(dudt, fabs(d[q].dudt[i]));
          dtheta = fmax(dtheta, fabs(Av)); /* the rate of change of u at fixed reference point */
        }
    }
    printf("  %s: steady u = A x + b on the moving patch: |du/dt at fixed xi| up to %.3e m/s^2, "
           "|du/dt at fixed x| %.3e\n",
           TypeName(type), dtheta, dudt);
    snprintf(what, sizeof(what), "%s: |du/dt at fixed x| / |du/dt at fixed xi|", TypeName(type));
    CheckLess(what, dudt / dtheta, 1e-12);
    snprintf(what, sizeof(what), "%s: |grad u - A| / |A|", TypeName(type));
    CheckLess(what, gerr, 1e-12);
  }
  return 0;
}

/* ---------------------------------------------------------------------------------------------- */
/* (c) a linear pressure field at rest                                                               */

static int TestHydrostatic(void)
{
  const double g[3] = {1.5e3, -2.0e3, 0.8e3}, p0 = 1.2e4;
  StContext ctx = {1000.0, 4.0e-3, 1.0e-3, 1, 0};
  char what[160];
  printf("(c) zero velocity, p = p0 + g.x: the residual is the integral of grad p\n");
  for (int t = 0; t < 2; t++) {
    StElementType type = t ? ST_HEX8 : ST_TET4;
    Patch P;
    double X[PATCH_NODES][3], Ug[8 * PATCH_NODES], up[3 * PATCH_NODES] = {0};
    double Rg[8 * PATCH_NODES], Rmax[8 * PATCH_NODES], h               = 1e-3;
    PatchCreate(type, &P);
    if (type == ST_TET4)
      PatchNodes(h, 0.12, 0.3, X);
    else { /* an affinely sheared uniform patch: every hexahedron the same parallelepiped */
      PatchNodes(h, 0.0, 0.0, X);
      for (int n = 0; n < PATCH_NODES; n++) {
        double y[3] = {X[n][0], X[n][1], X[n][2]};
        X[n][0]     = y[0] + 0.3 * y[1] - 0.1 * y[2];
        X[n][1]     = 0.9 * y[1] + 0.2 * y[2];
        X[n][2]     = 1.1 * y[2] + 0.15 * y[0];
      }
    }
    for (int n = 0; n < PATCH_NODES; n++)
      for (int l = 0; l < 2; l++) {
        for (int c = 0; c < 3; c++) Ug[8 * n + 4 * l + c] = 0.0;
        Ug[8 * n + 4 * l + 3] = p0 + g[0] * X[n][0] + g[1] * X[n][1] + g[2] * X[n][2];
      }
    if (PatchResidual(&ctx, &P, (const double(*)[3])X, (const double(*)[3])X, Ug, up, Rg, Rmax)) {
      failures++;
      continue;
    }
    /* int N_13 dOmega: a linear tetrahedron's shape function integrates to V/4, a parallelepiped's to V/8 */
    double intN = 0.0, err = 0.0;
    for (int e = 0; e < P.nel; e++) {
      double x[8][3];
      int has = 0;
      for (int a = 0; a < P.nen; a++) has |= P.conn[e][a] == PATCH_INTERIOR;
      if (!has) continue;
      PatchGather(&P, e, (const double(*)[3])X, x);
      intN += ElementVolume(type, (const double(*)[3])x) / P.nen;
    }
    for (int c = 0; c < 3; c++) {
      double sum = Rg[8 * PATCH_INTERIOR + c] + Rg[8 * PATCH_INTERIOR + 4 + c], want = g[c] * ctx.dt * intN;
      err = fmax(err, fabs(sum - want) / fabs(want));
    }
    printf("  %s: interior node, sum over both levels of the momentum rows = %.6e %.6e %.6e N s\n", TypeName(type),
           Rg[8 * PATCH_INTERIOR] + Rg[8 * PATCH_INTERIOR + 4], Rg[8 * PATCH_INTERIOR + 1] + Rg[8 * PATCH_INTERIOR + 5],
           Rg[8 * PATCH_INTERIOR + 2] + Rg[8 * PATCH_INTERIOR + 6]);
    /* p0 / (|g| h) ~ 1e4: the nodal pressures carry p0, so grad p and the sum are exact only to ~1e-12 */
    snprintf(what, sizeof(what), "%s: interior momentum rows vs grad p dt int N_a, rel.", TypeName(type));
    CheckLess(what, err, 1e-10);
    if (type == ST_HEX8) { /* congruent elements, equal tau: PSPG's grad q . grad p cancels at the interior node */
      double rc = fmax(fabs(Rg[8 * PATCH_INTERIOR + 3]) / Rmax[8 * PATCH_INTERIOR + 3],
                       fabs(Rg[8 * PATCH_INTERIOR + 7]) / Rmax[8 * PATCH_INTERIOR + 7]);
      CheckLess("hex: interior continuity rows |sum R| / max |element R|", rc, 1e-10);
    }
  }

  /* One distorted tetrahedron at rest: the reaction force is int_{dOmega} N_a p n - int N_a grad p. */
  {
    double xn[4][3], c0[3] = {0.0, 0.0, 0.0}, U[32], F[12], up[12] = {0}, err = 0.0, fmax_ = 0.0;
    RandomElement(ST_TET4, 1e-3, 0.25, c0, xn);
    for (int a = 0; a < 4; a++)
      for (int l = 0; l < 2; l++) {
        for (int c = 0; c < 3; c++) U[8 * a + 4 * l + c] = 0.0;
        U[8 * a + 4 * l + 3] = p0 + g[0] * xn[a][0] + g[1] * xn[a][1] + g[2] * xn[a][2];
      }
    StElementReactionForce(&ctx, ST_TET4, (const double(*)[3])xn, (const double(*)[3])xn, U, up, F);
    double V = TetVolume((const double(*)[3])xn), want[4][3];
    for (int a = 0; a < 4; a++)
      for (int c = 0; c < 3; c++) want[a][c] = -g[c] * V / 4.0;
    for (int f = 0; f < 4; f++) { /* face opposite node f, outward normal */
      int v[3], k = 0;
      double e1[3], e2[3], nA[3], centre[3] = {0, 0, 0};
      for (int a = 0; a < 4; a++)
        if (a != f) v[k++] = a;
      for (int i = 0; i < 3; i++) {
        e1[i] = xn[v[1]][i] - xn[v[0]][i];
        e2[i] = xn[v[2]][i] - xn[v[0]][i];
      }
      nA[0] = 0.5 * (e1[1] * e2[2] - e1[2] * e2[1]);
      nA[1] = 0.5 * (e1[2] * e2[0] - e1[0] * e2[2]);
      nA[2] = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
      for (int i = 0; i < 3; i++) centre[i] = (xn[v[0]][i] + xn[v[1]][i] + xn[v[2]][i]) / 3.0 - xn[f][i];
      double sgn = (centre[0] * nA[0] + centre[1] * nA[1] + centre[2] * nA[2]) > 0 ? 1.0 : -1.0;
      for (int m = 0; m < 3; m++) { /* int_face phi_m p = A/12 sum_j p_j (1 + delta_mj) */
        double s = 0.0;
        for (int j = 0; j < 3; j++) s += U[8 * v[j] + 3] * (j == m ? 2.0 : 1.0);
        for (int c = 0; c < 3; c++) want[v[m]][c] += sgn * nA[c] / 12.0 * s;
      }
    }
    /* nA is the area vector (|nA| = area), so int phi_m p n dA = nA/12 * sum_j p_j (1 + delta_mj) */
    for (int a = 0; a < 4; a++)
      for (int c = 0; c < 3; c++) {
        err   = fmax(err, fabs(F[3 * a + c] - want[a][c]));
        fmax_ = fmax(fmax_, fabs(want[a][c]));
      }
    printf("  tet at rest: F_0 = (%.6e, %.6e, %.6e) N, surface integral (%.6e, %.6e, %.6e) N\n", F[0], F[1], F[2],
           want[0][0], want[0][1], want[0][2]);
    CheckLess("tet: reaction force vs int N_a p n - int N_a grad p, rel.", err / fmax_, 1e-12);
  }

  /* A moving tetrahedron, u = 0, constant p: -R at level l is p0 int T_l(t) (area vector of the faces
     through a)/3 dt, a cubic in t, integrated here with Simpson's rule (exact). */
  {
    double xn[4][3], xn1[4][3], c0[3] = {0.0, 0.0, 0.0}, U[32], R[32], up[12] = {0}, err = 0.0, scale = 0.0;
    RandomElement(ST_TET4, 1e-3, 0.2, c0, xn);
    for (int a = 0; a < 4; a++)
      for (int i = 0; i < 3; i++) xn1[a][i] = 1.3 * xn[a][i] + 0.3e-3 * Random();
    for (int a = 0; a < 4; a++)
      for (int l = 0; l < 2; l++) {
        for (int c = 0; c < 3; c++) U[8 * a + 4 * l + c] = 0.0;
        U[8 * a + 4 * l + 3] = p0;
      }
    StElementResidual(&ctx, ST_TET4, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, R);
    double want[4][2][3] = {{{0}}};
    const double ss[3] = {0.0, 0.5, 1.0}, sw[3] = {1.0 / 6.0, 4.0 / 6.0, 1.0 / 6.0};
    for (int q = 0; q < 3; q++) {
      double x[4][3];
      Interpolate(4, (const double(*)[3])xn, (const double(*)[3])xn1, ss[q], x);
      for (int f = 0; f < 4; f++) {
        int v[3], k = 0;
        double e1[3], e2[3], nA[3], centre[3];
        for (int a = 0; a < 4; a++)
          if (a != f) v[k++] = a;
        for (int i = 0; i < 3; i++) {
          e1[i]     = x[v[1]][i] - x[v[0]][i];
          e2[i]     = x[v[2]][i] - x[v[0]][i];
          centre[i] = (x[v[0]][i] + x[v[1]][i] + x[v[2]][i]) / 3.0 - x[f][i];
        }
        nA[0]      = 0.5 * (e1[1] * e2[2] - e1[2] * e2[1]);
        nA[1]      = 0.5 * (e1[2] * e2[0] - e1[0] * e2[2]);
        nA[2]      = 0.5 * (e1[0] * e2[1] - e1[1] * e2[0]);
        double sgn = (centre[0] * nA[0] + centre[1] * nA[1] + centre[2] * nA[2]) > 0 ? 1.0 : -1.0;
        for (int m = 0; m < 3; m++)
          for (int l = 0; l < 2; l++) {
            double Tl = l ? ss[q] : 1.0 - ss[q];
            for (int c = 0; c < 3; c++) want[v[m]][l][c] += sw[q] * ctx.dt * Tl * p0 * sgn * nA[c] / 3.0;
          }
      }
    }
    for (int a = 0; a < 4; a++)
      for (int l = 0; l < 2; l++)
        for (int c = 0; c < 3; c++) {
          err   = fmax(err, fabs(-R[8 * a + 4 * l + c] - want[a][l][c]));
          scale = fmax(scale, fabs(want[a][l][c]));
        }
    CheckLess("moving tet, constant p: -R per level vs p0 int T_l int N_a n (Simpson), rel.", err / scale, 1e-12);
  }
  return 0;
}

/* ---------------------------------------------------------------------------------------------- */
/* (d) the stabilisation parameters against hand computation                                         */

static int TestTau(void)
{
  const double dt = 0.4, nu = 0.01;
  StContext ctx = {1.0, nu, dt, 1, 0};
  printf("(d) tau on the unit cube [0,1]^3 and the unit tetrahedron, fixed, u = (1 + y, 0, 0), dt = %.2f, nu = %.2f\n",
         dt, nu);
  for (int t = 0; t < 2; t++) {
    StElementType type            = t ? ST_HEX8 : ST_TET4;
    static const double tet[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}};
    const int nen                 = StElementNumNodes(type);
    double x[8][3], U[64], e12 = 0.0, eh = 0.0, esupg = 0.0, elsic = 0.0;
    StPointData d[ST_MAX_QPOINTS];
    char what[160];
    for (int a = 0; a < nen; a++)
      for (int i = 0; i < 3; i++) x[a][i] = t ? hex_bits[a][i] : tet[a][i];
    for (int a = 0; a < nen; a++)
      for (int l = 0; l < 2; l++) {
        U[8 * a + 4 * l + 0] = 1.0 + x[a][1];
        U[8 * a + 4 * l + 1] = U[8 * a + 4 * l + 2] = 0.0;
        U[8 * a + 4 * l + 3]                        = 0.0;
      }
    double up[24]; /* h_RGN's direction from u_prev = the same field (stkernel.h) */
    for (int a = 0; a < nen; a++)
      for (int i = 0; i < 3; i++) up[3 * a + i] = U[8 * a + 4 + i];
    StElementPointData(&ctx, type, (const double(*)[3])x, (const double(*)[3])x, U, up, d);
    for (int q = 0; q < StElementNumQuadraturePoints(type); q++) {
      double px = d[q].x[0], py = d[q].x[1], pz = d[q].x[2], c = 1.0 + py;
      double T0 = 0.5 * (1.0 - d[q].theta), T1 = 0.5 * (1.0 + d[q].theta), S;
      if (type == ST_HEX8) /* sum over the pairs of nodes differing in x only; the y-z weights sum to 1 */
        S = fabs(c * T0 - px / dt) + 1.0 / dt + c + fabs((1.0 - px) / dt - c * T1);
      else {
        double N0 = 1.0 - px - py - pz, N1 = px, N2 = py, N3 = pz;
        S = N0 / dt + c * T0 + fabs(N0 / dt - c * T1) + fabs(-N1 / dt + c * T0) + N1 / dt + c * T1 +
            2.0 * (N2 + N3) / dt;
      }
      double tau12 = 1.0 / S, tau3 = 1.0 / (4.0 * nu), supg = 1.0 / sqrt(S * S + 1.0 / (tau3 * tau3));
      e12   = fmax(e12, fabs(d[q].tau_sugn12 - tau12) / tau12);
      eh    = fmax(eh, fabs(d[q].h_rgn - 1.0) + (d[q].h_rgn_fallback ? 1.0 : 0.0));
      esupg = fmax(esupg, fabs(d[q].tau_supg - supg) / supg + fabs(d[q].tau_pspg - supg) / supg);
      elsic = fmax(elsic, fabs(d[q].tau_lsic - supg * c * c) / (supg * c * c));
      if (q == 0)
        printf("  %s, point (%.4f %.4f %.4f, theta %.4f): tau_SUGN12 %.10f (hand %.10f), h_RGN %.10f (hand 1), "
               "tau_SUPG %.10f (hand %.10f)\n",
               TypeName(type), px, py, pz, d[q].theta, d[q].tau_sugn12, tau12, d[q].h_rgn, d[q].tau_supg, supg);
    }
    snprintf(what, sizeof(what), "%s: tau_SUGN12 vs closed form, all points, rel.", TypeName(type));
    CheckLess(what, e12, 1e-13);
    snprintf(what, sizeof(what), "%s: h_RGN vs 1 (r = e_y, no fallback)", TypeName(type));
    CheckLess(what, eh, 1e-13);
    snprintf(what, sizeof(what), "%s: tau_SUPG = tau_PSPG vs (tau12^-2 + (4 nu / h^2)^2)^-1/2, rel.", TypeName(type));
    CheckLess(what, esupg, 1e-13);
    snprintf(what, sizeof(what), "%s: tau_LSIC vs tau_SUPG |u|^2, rel.", TypeName(type));
    CheckLess(what, elsic, 1e-13);

    /* uniform u: r is undefined, h_RGN falls back to the volume length: 1 (cube), 2^(1/6) (unit tet) */
    for (int a = 0; a < nen; a++) U[8 * a] = U[8 * a + 4] = up[3 * a] = 1.0;
    StElementPointData(&ctx, type, (const double(*)[3])x, (const double(*)[3])x, U, up, d);
    double hfb = (type == ST_HEX8) ? 1.0 : pow(2.0, 1.0 / 6.0), ef = 0.0;
    for (int q = 0; q < StElementNumQuadraturePoints(type); q++)
      ef = fmax(ef, fabs(d[q].h_rgn - hfb) + (d[q].h_rgn_fallback ? 0.0 : 1.0));
    snprintf(what, sizeof(what), "%s: uniform u, fallback h_RGN vs %.6f", TypeName(type), hfb);
    CheckLess(what, ef, 1e-13);

    /* The fluid moving with a translating element: u = v, so dN/dt + u.grad N = N_a dT_l/dt, tau12 = dt/2. */
    double v[3] = {0.3, -0.2, 0.5}, x1[8][3], eg = 0.0;
    for (int a = 0; a < nen; a++)
      for (int i = 0; i < 3; i++) {
        x1[a][i]     = x[a][i] + v[i] * dt;
        U[8 * a + i] = U[8 * a + 4 + i] = v[i];
      }
    StElementPointData(&ctx, type, (const double(*)[3])x, (const double(*)[3])x1, U, up, d);
    for (int q = 0; q < StElementNumQuadraturePoints(type); q++)
      eg = fmax(eg, fabs(d[q].tau_sugn12 - 0.5 * dt) / (0.5 * dt));
    snprintf(what, sizeof(what), "%s: translating with the flow, tau_SUGN12 vs dt/2, rel.", TypeName(type));
    CheckLess(what, eg, 1e-13);

    /* h_RGN takes its direction from u_prev (stkernel.h): with u_prev = (1 + y, 0, 0) it is 1 (r = e_y)
       whatever U is, here U = (0, 0, 1 + x) (r = e_x would give 1 too) plus a random field */
    for (int a = 0; a < nen; a++) {
      up[3 * a]     = 1.0 + x[a][1];
      up[3 * a + 1] = up[3 * a + 2] = 0.0;
      for (int l = 0; l < 2; l++)
        for (int i = 0; i < 3; i++) U[8 * a + 4 * l + i] = (i == 2 ? 1.0 + x[a][0] : 0.0) + 0.3 * Random();
    }
    StElementPointData(&ctx, type, (const double(*)[3])x, (const double(*)[3])x, U, up, d);
    double eu = 0.0;
    for (int q = 0; q < StElementNumQuadraturePoints(type); q++)
      eu = fmax(eu, fabs(d[q].h_rgn - 1.0) + (d[q].h_rgn_fallback ? 1.0 : 0.0));
    snprintf(what, sizeof(what), "%s: h_RGN from u_prev = (1 + y, 0, 0) vs 1, U unrelated", TypeName(type));
    CheckLess(what, eu, 1e-13);
  }
  return 0;
}

/* ---------------------------------------------------------------------------------------------- */
/* (e) space-time volume                                                                             */

static double SlabVolume(const StContext *ctx, StElementType type, const double xn[][3], const double xn1[][3])
{
  double U[64] = {0}, up[24] = {0}, V = 0.0;
  StPointData d[ST_MAX_QPOINTS];
  if (StElementPointData(ctx, type, xn, xn1, U, up, d)) return NAN;
  for (int q = 0; q < StElementNumQuadraturePoints(type); q++) V += d[q].weight;
  return V;
}

static int TestVolume(void)
{
  StContext ctx = {1000.0, 4.0e-3, 1.0e-3, 0, 0};
  char what[160];
  printf("(e) space-time volume of a moving element: int V(t) dt (V cubic in t for linear node motion)\n");
  for (int t = 0; t < 2; t++) {
    StElementType type = t ? ST_HEX8 : ST_TET4;
    const int nen      = StElementNumNodes(type);
    double worst = 0.0, trap = 0.0;
    for (int trial = 0; trial < 20; trial++) {
      double xn[8][3], xn1[8][3], xm[8][3], c0[3] = {0.01, 0.0, -0.02};
      RandomElement(type, 1e-3, 0.2, c0, xn);
      for (int a = 0; a < nen; a++)
        for (int i = 0; i < 3; i++) xn1[a][i] = xn[a][i] + 0.3e-3 * Random() + 0.2e-3;
      Interpolate(nen, (const double(*)[3])xn, (const double(*)[3])xn1, 0.5, xm);
      double V0 = ElementVolume(type, (const double(*)[3])xn), V1 = ElementVolume(type, (const double(*)[3])xn1);
      double Vm = ElementVolume(type, (const double(*)[3])xm), simpson = ctx.dt / 6.0 * (V0 + 4.0 * Vm + V1);
      double Q = SlabVolume(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1);
      worst    = fmax(worst, fabs(Q - simpson) / simpson);
      trap     = fmax(trap, fabs(0.5 * ctx.dt * (V0 + V1) - simpson) / simpson);
    }
    printf("  %s: 20 random motions; dt (V_n + V_n+1)/2 is off by up to %.2e relative (not exact)\n", TypeName(type),
           trap);
    snprintf(what, sizeof(what), "%s: sum of dQ vs dt/6 (V_n + 4 V_n+1/2 + V_n+1) (exact), rel.", TypeName(type));
    CheckLess(what, worst, 1e-13);

    /* Self-similar growth x_{n+1} = (1 + s) x_n: V(t) = V_n (1 + s t/dt)^3, int = V_n dt ((1+s)^4 - 1)/(4 s). */
    double xn[8][3], xn1[8][3], c0[3] = {0.3e-3, 0.1e-3, 0.2e-3}, s = 0.4;
    RandomElement(type, 1e-3, 0.2, c0, xn);
    for (int a = 0; a < nen; a++)
      for (int i = 0; i < 3; i++) xn1[a][i] = (1.0 + s) * xn[a][i];
    double Vn = ElementVolume(type, (const double(*)[3])xn), exact = Vn * ctx.dt * (pow(1.0 + s, 4) - 1.0) / (4.0 * s);
    double Q = SlabVolume(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1);
    snprintf(what, sizeof(what), "%s: 40%% self-similar growth vs V_n dt ((1+s)^4 - 1)/(4s), rel.", TypeName(type));
    CheckLess(what, fabs(Q - exact) / exact, 1e-13);
  }
  /* One moving tet node: V(t) is linear, and then the trapezoidal average is exact too. */
  {
    double xn[4][3], xn1[4][3], c0[3] = {0, 0, 0};
    RandomElement(ST_TET4, 1e-3, 0.2, c0, xn);
    memcpy(xn1, xn, sizeof(xn));
    xn1[2][0] += 0.2e-3;
    xn1[2][1] += 0.3e-3;
    double V0 = TetVolume((const double(*)[3])xn), V1 = TetVolume((const double(*)[3])xn1);
    double Q  = SlabVolume(&ctx, ST_TET4, (const double(*)[3])xn, (const double(*)[3])xn1),
           tr = 0.5 * ctx.dt * (V0 + V1);
    CheckLess("tet, one node moving: sum of dQ vs dt (V_n + V_n+1)/2, rel.", fabs(Q - tr) / tr, 1e-13);
  }
  /* An inverted element is refused. */
  {
    double xn[4][3] = {{0, 0, 0}, {1, 0, 0}, {0, 1, 0}, {0, 0, 1}}, xn1[4][3], U[32] = {0}, up[12] = {0}, R[32];
    memcpy(xn1, xn, sizeof(xn));
    xn1[3][2] = -1.0; /* passes through a flat element inside the slab */
    int err   = StElementResidual(&ctx, ST_TET4, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, R);
    Check(err == ST_ERR_INVERTED, "element inverted during the slab: ST_ERR_INVERTED returned", (double)err, 1);
    StContext bad = ctx;
    bad.dt        = 0.0;
    err           = StElementResidual(&bad, ST_TET4, (const double(*)[3])xn, (const double(*)[3])xn, U, up, R);
    Check(err == ST_ERR_ARGUMENT, "dt = 0: ST_ERR_ARGUMENT returned", (double)err, 2);
  }
  return 0;
}

/* ---------------------------------------------------------------------------------------------- */
/* (f) Newton on an assembled patch: quadratic convergence with the exact Jacobian                     */

/* Solve A x = b in place (dense, partial pivoting); returns 0 or -1 if singular. */
static int DenseSolve(int n, double *A, double *b)
{
  for (int k = 0; k < n; k++) {
    int piv = k;
    for (int i = k + 1; i < n; i++)
      if (fabs(A[i * n + k]) > fabs(A[piv * n + k])) piv = i;
    if (A[piv * n + k] == 0.0) return -1;
    if (piv != k) {
      for (int j = 0; j < n; j++) {
        double t       = A[k * n + j];
        A[k * n + j]   = A[piv * n + j];
        A[piv * n + j] = t;
      }
      double t = b[k];
      b[k]     = b[piv];
      b[piv]   = t;
    }
    for (int i = k + 1; i < n; i++) {
      double f = A[i * n + k] / A[k * n + k];
      for (int j = k; j < n; j++) A[i * n + j] -= f * A[k * n + j];
      b[i] -= f * b[k];
    }
  }
  for (int k = n - 1; k >= 0; k--) {
    for (int j = k + 1; j < n; j++) b[k] -= A[k * n + j] * b[j];
    b[k] /= A[k * n + k];
  }
  return 0;
}

/* Moving tetrahedral patch; velocity prescribed on the boundary nodes (a rotating, shearing flow plus the
   mesh velocity), the pressure of node 0 fixed at both levels (the rest of the 2D constant-pressure null
   space); unknowns: the interior node's velocity and all other pressures. Newton from a zero guess. */
static double PatchNewton(int freeze, int verbose, int *iterations, double *factor)
{
  StContext ctx = {1000.0, 4.0e-3, 2.0e-3, 1, freeze};
  Patch P;
  double Xn[PATCH_NODES][3], Xn1[PATCH_NODES][3], Ug[8 * PATCH_NODES] = {0}, up[3 * PATCH_NODES], h = 1e-3;
  int free_dof[8 * PATCH_NODES], nf = 0;
  double rate = 0.0, prev = 0.0, prev2 = 0.0, norm0 = 0.0;
  rng_state = 424242ULL;
  PatchCreate(ST_TET4, &P);
  PatchNodes(h, 0.1, 0.2, Xn);
  PatchMove(h, 0.05, (const double(*)[3])Xn, Xn1);
  for (int n = 0; n < PATCH_NODES; n++) {
    for (int l = 0; l < 2; l++) {
      const double *X       = l ? Xn1[n] : Xn[n];
      double y[3]           = {X[0] / h - 1, X[1] / h - 1, X[2] / h - 1};
      Ug[8 * n + 4 * l + 0] = 0.3 - 0.4 * y[1] + 0.1 * y[2] * y[2] + 0.05 * l;
      Ug[8 * n + 4 * l + 1] = 0.4 * y[0] + 0.1 * y[2];
      Ug[8 * n + 4 * l + 2] = -0.2 + 0.15 * y[0] * y[1];
      if (n == PATCH_INTERIOR)
        for (int c = 0; c < 3; c++) Ug[8 * n + 4 * l + c] = 0.0;
    }
    for (int c = 0; c < 3; c++) up[3 * n + c] = Ug[8 * n + c];
  }
  for (int n = 0; n < PATCH_NODES; n++)
    for (int k = 0; k < 8; k++) {
      int is_p = (k % 4) == 3;
      if ((n == PATCH_INTERIOR && !is_p) || (is_p && n != 0)) free_dof[nf++] = 8 * n + k;
    }
  *iterations = 0;
  *factor     = 0.0;
  for (int it = 0; it < 12; it++) {
    static double Jg[8 * PATCH_NODES * 8 * PATCH_NODES];
    double Rg[8 * PATCH_NODES] = {0}, A[216 * 216], b[216], norm = 0.0;
    memset(Jg, 0, sizeof(Jg));
    for (int e = 0; e < P.nel; e++) {
      double xn[8][3], xn1[8][3], U[64], upe[24], R[64], J[64 * 64];
      PatchGather(&P, e, (const double(*)[3])Xn, xn);
      PatchGather(&P, e, (const double(*)[3])Xn1, xn1);
      for (int a = 0; a < P.nen; a++) {
        memcpy(&U[8 * a], &Ug[8 * P.conn[e][a]], 8 * sizeof(double));
        memcpy(&upe[3 * a], &up[3 * P.conn[e][a]], 3 * sizeof(double));
      }
      if (StElementJacobian(&ctx, ST_TET4, (const double(*)[3])xn, (const double(*)[3])xn1, U, upe, R, J)) return NAN;
      for (int a = 0; a < P.nen; a++)
        for (int i = 0; i < 8; i++) {
          int gi = 8 * P.conn[e][a] + i;
          Rg[gi] += R[8 * a + i];
          for (int bb = 0; bb < P.nen; bb++)
            for (int j = 0; j < 8; j++)
              Jg[gi * 8 * PATCH_NODES + 8 * P.conn[e][bb] + j] += J[(8 * a + i) * 32 + 8 * bb + j];
        }
    }
    for (int i = 0; i < nf; i++) {
      b[i] = -Rg[free_dof[i]];
      norm += b[i] * b[i];
      for (int j = 0; j < nf; j++) A[i * nf + j] = Jg[free_dof[i] * 8 * PATCH_NODES + free_dof[j]];
    }
    norm = sqrt(norm);
    if (verbose) printf("    iteration %2d  |R| = %.3e\n", it, norm);
    if (it == 0) norm0 = norm;
    if (norm < 1e-13 * norm0) break; /* round-off level: |R| ~ 1e-16 of the element terms */
    if (it >= 2) { /* observed order log(|R_k|/|R_k-1|) / log(|R_k-1|/|R_k-2|), the worst of the steps */
      double order = log(norm / prev) / log(prev / prev2);
      rate         = (it == 2) ? order : fmin(rate, order);
    }
    if (it >= 1) *factor = fmax(*factor, norm / prev);
    prev2 = prev;
    prev  = norm;
    if (DenseSolve(nf, A, b)) return NAN;
    for (int i = 0; i < nf; i++) Ug[free_dof[i]] += b[i];
    *iterations = it + 1;
  }
  return rate;
}

static int TestNewton(void)
{
  int its_exact, its_frozen;
  double f_exact, f_frozen;
  printf("(f) Newton on an assembled moving tetrahedral patch (Re_h ~ 100, Dirichlet velocity on the boundary)\n");
  printf("  exact Jacobian:\n");
  double order_exact = PatchNewton(0, 1, &its_exact, &f_exact);
  printf("  frozen tau:\n");
  double order_frozen = PatchNewton(1, 1, &its_frozen, &f_frozen);
  printf("  to |R| < 1e-13 |R_0|: exact %d iterations (worst observed order %.2f), frozen tau %d iterations "
         "(worst order %.2f, worst factor |R_k|/|R_k-1| %.1e)\n",
         its_exact, order_exact, its_frozen, order_frozen, f_frozen);
  Check(order_exact > 1.7, "exact Jacobian: worst observed order of convergence (2 expected)", order_exact, 1.7);
  Check(its_frozen < 12 && f_frozen < 0.2, "frozen tau: converges linearly, worst factor", f_frozen, 0.2);
  return 0;
}

/* ---------------------------------------------------------------------------------------------- */
/* (g) the viscous term of the strong residual from a projected gradient (StElement*Projected)       */
static int TestViscous(void)
{
  double worst_moments = 0.0, worst_cont = 0.0, worst_const = 0.0, worst_jac = 0.0, min_seed = HUGE_VAL;
  printf("(g) projected velocity gradient and the viscous term of r_M, distorted moving elements\n");
  for (int t = 0; t < 2; t++) {
    StElementType type = t ? ST_HEX8 : ST_TET4;
    const int nen = StElementNumNodes(type), n = 8 * nen;
    for (int trial = 0; trial < 3; trial++) {
      StContext ctx = {1000.0, 4.0e-3, 1.0e-3, 0, 0};
      double xn[8][3], xn1[8][3], c0[3] = {0.1, -0.2, 0.3}, h = 5e-4, U[64], up[24], M[16], P[144], G[144];
      double A[2][3][3], b[2][3], g[3], U0[3], R[64], Rp[64], J[64 * 64], Jfd[64 * 64], Rplus[64], Rminus[64];
      RandomElement(type, h, 0.2, c0, xn);
      for (int a = 0; a < nen; a++)
        for (int i = 0; i < 3; i++) xn1[a][i] = xn[a][i] + 0.2 * h * Random();
      /* (1) a linear velocity field per level: the element's projection is its gradient at every node */
      for (int l = 0; l < 2; l++)
        for (int i = 0; i < 3; i++) {
          b[l][i] = Random();
          for (int j = 0; j < 3; j++) A[l][i][j] = 100.0 * Random();
        }
      for (int a = 0; a < nen; a++)
        for (int l = 0; l < 2; l++) {
          const double *x = l ? xn1[a] : xn[a];
          for (int i = 0; i < 3; i++) {
            U[8 * a + 4 * l + i] = b[l][i] + A[l][i][0] * x[0] + A[l][i][1] * x[1] + A[l][i][2] * x[2];
          }
          U[8 * a + 4 * l + 3] = Random();
        }
      if (StElementGradientMoments(type, (const double(*)[3])xn, (const double(*)[3])xn1, U, M, P)) failures++;
      for (int a = 0; a < nen; a++)
        for (int l = 0; l < 2; l++)
          for (int k = 0; k < 9; k++)
            worst_moments =
                fmax(worst_moments, fabs(P[18 * a + 9 * l + k] / M[2 * a + l] - A[l][k / 3][k % 3]) / 100.0);
      /* (2) uniform flow U0, pressure p = g . x, and the nodal gradient of a field with div(2 mu eps) = g:
         G_cj = (g_c / mu) x_j / 2 for j != c (its Laplacian, component c: g_c / mu; its transpose part
         has zero divergence). Then r_M = rho (du/dt + u . grad u) + grad p - div(2 mu eps) = 0 and the
         continuity rows are the Galerkin q div u = 0 exactly; without the term they hold tau grad q . g / rho. */
      for (int i = 0; i < 3; i++) {
        g[i]  = 1e4 * Random();
        U0[i] = 0.4 * Random();
      }
      for (int a = 0; a < nen; a++) {
        for (int l = 0; l < 2; l++) {
          const double *x = l ? xn1[a] : xn[a];
          for (int i = 0; i < 3; i++) U[8 * a + 4 * l + i] = U0[i];
          U[8 * a + 4 * l + 3] = g[0] * x[0] + g[1] * x[1] + g[2] * x[2];
          for (int c = 0; c < 3; c++)
            for (int j = 0; j < 3; j++) G[18 * a + 9 * l + 3 * c + j] = (j == c) ? 0.0 : g[c] / ctx.mu * x[j] / 2.0;
        }
        for (int i = 0; i < 3; i++) up[3 * a + i] = U0[i];
      }
      int err     = StElementResidual(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, R);
      err         = err ? err
                        : StElementResidualProjected(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, G, Rp);
      double cmax = 0.0, cseed = 0.0;
      for (int a = 0; a < nen; a++)
        for (int l = 0; l < 2; l++) {
          cmax  = fmax(cmax, fabs(Rp[8 * a + 4 * l + 3]));
          cseed = fmax(cseed, fabs(R[8 * a + 4 * l + 3]));
        }
      worst_cont = fmax(worst_cont, cmax / cseed);
      min_seed   = fmin(min_seed, cseed);
      /* (3) a constant nodal gradient has no divergence: the seed's residual */
      for (int k = 0; k < 18 * nen; k++) G[k] = G[k % 18];
      err      = err ? err
                     : StElementResidualProjected(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, G, Rp);
      double d = 0.0, m = 0.0;
      for (int i = 0; i < n; i++) d = fmax(d, fabs(Rp[i] - R[i])), m = fmax(m, fabs(R[i]));
      worst_const = fmax(worst_const, d / m);
      /* (4) the Jacobian with the projection held fixed is the derivative of the projected residual */
      for (int k = 0; k < 18 * nen; k++) G[k] = 10.0 * Random();
      for (int j = 0; j < n; j++) U[j] = ((j % 4) == 3) ? 1e4 * Random() : 0.4 * (0.5 + Random());
      err = err ? err
                : StElementJacobianProjected(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, U, up, G,
                                             NULL, J);
      if (err) {
        printf("  %s: %s\n", TypeName(type), StErrorString(err));
        failures++;
        continue;
      }
      for (int j = 0; j < n; j++) {
        double step = ((j % 4) == 3) ? 1e-2 : 1e-6, Um[64], Upl[64];
        memcpy(Upl, U, sizeof(double) * n);
        memcpy(Um, U, sizeof(double) * n);
        Upl[j] += step;
        Um[j] -= step;
        StElementResidualProjected(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, Upl, up, G, Rplus);
        StElementResidualProjected(&ctx, type, (const double(*)[3])xn, (const double(*)[3])xn1, Um, up, G, Rminus);
        for (int i = 0; i < n; i++) Jfd[i * n + j] = (Rplus[i] - Rminus[i]) / (2.0 * step);
      }
      worst_jac = fmax(worst_jac, BlockDifference(n, J, Jfd));
    }
  }
  CheckLess("projection of a linear field's gradient vs its gradient, rel.", worst_moments, 1e-12);
  CheckLess("continuity rows with r_M = 0 (exact viscous term) / without it", worst_cont, 1e-9);
  Check(min_seed > 0.0, "continuity rows without the viscous term are not zero (test can tell)", min_seed, 0.0);
  CheckLess("constant nodal gradient: projected residual vs the seed's, rel.", worst_const, 1e-14);
  CheckLess("Jacobian (projection fixed) vs FD of the projected residual, rel.", worst_jac, 1e-6);
  return 0;
}

int main(int argc, char **argv)
{
  if (argc != 2) {
    fprintf(stderr, "usage: %s jacobian|gcl|hydrostatic|tau|volume|newton|viscous\n", argv[0]);
    return 2;
  }
  if (!strcmp(argv[1], "jacobian"))
    TestJacobian();
  else if (!strcmp(argv[1], "gcl"))
    TestGcl();
  else if (!strcmp(argv[1], "hydrostatic"))
    TestHydrostatic();
  else if (!strcmp(argv[1], "tau"))
    TestTau();
  else if (!strcmp(argv[1], "volume"))
    TestVolume();
  else if (!strcmp(argv[1], "newton"))
    TestNewton();
  else if (!strcmp(argv[1], "viscous"))
    TestViscous();
  else {
    fprintf(stderr, "error: test-stkernel: unknown test '%s'\n", argv[1]);
    return 2;
  }
  printf("%s\n", failures ? "FAILED" : "passed");
  return failures ? 1 : 0;
}
