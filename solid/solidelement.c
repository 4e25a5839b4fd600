/* Element kernels of the wall. See solidelement.h for the formulation. */
#include "solidelement.h"

const char *const SolidModelNames[]       = {"svk", "linear", "SolidModel", "SOLID_MODEL_", NULL};
const char *const SolidFormulationNames[] = {"auto",        "standard", "sri", "mixed", "SolidFormulation",
                                             "SOLID_FORM_", NULL};

/* DMPlex reference hexahedron corners, closure order */
static const PetscReal hex_corner[8][3] = {{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1},
                                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

typedef struct {
  PetscReal N[SOLID_MAX_NEN], g[SOLID_MAX_NEN][3]; /* shape functions and their reference gradients */
  PetscReal w;                                     /* weight x det J */
  PetscReal lambda, mu;                            /* the part of the material integrated here */
} SolidQPoint;

static PetscReal Det3(const PetscReal J[9])
{
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
}

/* inverse of a 3x3 matrix, returns det */
static PetscReal Inv3(const PetscReal J[9], PetscReal Ji[9])
{
  PetscReal d = Det3(J), id = 1.0 / d;
  Ji[0] = (J[4] * J[8] - J[5] * J[7]) * id;
  Ji[1] = (J[2] * J[7] - J[1] * J[8]) * id;
  Ji[2] = (J[1] * J[5] - J[2] * J[4]) * id;
  Ji[3] = (J[5] * J[6] - J[3] * J[8]) * id;
  Ji[4] = (J[0] * J[8] - J[2] * J[6]) * id;
  Ji[5] = (J[2] * J[3] - J[0] * J[5]) * id;
  Ji[6] = (J[3] * J[7] - J[4] * J[6]) * id;
  Ji[7] = (J[1] * J[6] - J[0] * J[7]) * id;
  Ji[8] = (J[0] * J[4] - J[1] * J[3]) * id;
  return d;
}

/* Shape functions at reference point xi and gradients w.r.t. X; returns |det J|. */
static PetscReal ShapeAt(PetscInt nen, const PetscReal X[], const PetscReal xi[3], PetscReal N[], PetscReal g[][3])
{
  PetscReal dN[SOLID_MAX_NEN][3], J[9] = {0}, Ji[9], det;

  if (nen == 4) {
    N[0] = 1 - xi[0] - xi[1] - xi[2], N[1] = xi[0], N[2] = xi[1], N[3] = xi[2];
    for (PetscInt d = 0; d < 3; d++) {
      dN[0][d] = -1;
      for (PetscInt a = 1; a < 4; a++) dN[a][d] = (a - 1 == d) ? 1 : 0;
    }
  } else {
    for (PetscInt a = 0; a < 8; a++) {
      PetscReal f[3];
      for (PetscInt d = 0; d < 3; d++) f[d] = 1 + hex_corner[a][d] * xi[d];
      N[a]     = 0.125 * f[0] * f[1] * f[2];
      dN[a][0] = 0.125 * hex_corner[a][0] * f[1] * f[2];
      dN[a][1] = 0.125 * hex_corner[a][1] * f[0] * f[2];
      dN[a][2] = 0.125 * hex_corner[a][2] * f[0] * f[1];
    }
  }
  for (PetscInt a = 0; a < nen; a++)
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt d = 0; d < 3; d++) J[i * 3 + d] += X[a * 3 + i] * dN[a][d];
  det = Inv3(J, Ji);
  for (PetscInt a = 0; a < nen; a++)
    for (PetscInt j = 0; j < 3; j++)
      g[a][j] = dN[a][0] * Ji[0 * 3 + j] + dN[a][1] * Ji[1 * 3 + j] + dN[a][2] * Ji[2 * 3 + j];
  return PetscAbsReal(det);
}

/* The quadrature of a formulation; returns the number of points. */
static PetscInt Quadrature(const SolidElementCtx *ctx, PetscInt nen, const PetscReal X[], SolidQPoint q[])
{
  PetscInt nq = 0;

  if (nen == 4) {
    PetscReal xi[3] = {0.25, 0.25, 0.25};
    q[0].w          = ShapeAt(4, X, xi, q[0].N, q[0].g) / 6.0;
    q[0].lambda     = ctx->lambda;
    q[0].mu         = ctx->mu;
    return 1;
  }
  {
    const PetscReal gp = 1.0 / PetscSqrtReal(3.0);
    PetscReal vol      = 0;
    PetscBool sri      = ctx->form == SOLID_FORM_SRI ? PETSC_TRUE : PETSC_FALSE;
    for (PetscInt a = 0; a < 8; a++) {
      PetscReal xi[3] = {gp * hex_corner[a][0], gp * hex_corner[a][1], gp * hex_corner[a][2]};
      q[nq].w         = ShapeAt(8, X, xi, q[nq].N, q[nq].g);
      q[nq].lambda    = sri ? 0.0 : ctx->lambda;
      q[nq].mu        = ctx->mu;
      vol += q[nq].w;
      nq++;
    }
    if (sri) {
      PetscReal xi[3] = {0, 0, 0};
      ShapeAt(8, X, xi, q[nq].N, q[nq].g);
      q[nq].w      = vol;
      q[nq].lambda = ctx->lambda;
      q[nq].mu     = 0;
      nq++;
    }
  }
  return nq;
}

/* Pointwise material: H = grad_X u. P (first Piola-Kirchhoff), A = dP/dF (81, A[((i*3+J)*3+k)*3+L]),
   psi (stored energy density), sigma (Cauchy), detF. extraS is added to S (mixed pressure). */
static void PointMaterial(SolidModel model, PetscReal lam, PetscReal mu, PetscReal extraS, const PetscReal H[9],
                          PetscReal P[9], PetscReal A[81], PetscReal *psi, PetscReal sigma[9], PetscReal *detF)
{
  PetscReal F[9], E[9], S[9], tr = 0, EE = 0;

  for (PetscInt i = 0; i < 9; i++) F[i] = H[i] + ((i % 4) == 0 ? 1.0 : 0.0);
  if (model == SOLID_MODEL_LINEAR) {
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt j = 0; j < 3; j++) E[i * 3 + j] = 0.5 * (H[i * 3 + j] + H[j * 3 + i]);
  } else {
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt j = 0; j < 3; j++) {
        PetscReal c = 0;
        for (PetscInt k = 0; k < 3; k++) c += F[k * 3 + i] * F[k * 3 + j];
        E[i * 3 + j] = 0.5 * (c - (i == j ? 1.0 : 0.0));
      }
  }
  for (PetscInt i = 0; i < 3; i++) tr += E[i * 4];
  for (PetscInt i = 0; i < 9; i++) EE += E[i] * E[i];
  for (PetscInt i = 0; i < 9; i++) S[i] = 2 * mu * E[i] + ((i % 4) == 0 ? lam * tr + extraS : 0.0);
  if (psi) *psi = 0.5 * lam * tr * tr + mu * EE;
  if (model == SOLID_MODEL_LINEAR) {
    for (PetscInt i = 0; i < 9; i++) P[i] = S[i];
    if (A)
      for (PetscInt i = 0; i < 3; i++)
        for (PetscInt J = 0; J < 3; J++)
          for (PetscInt k = 0; k < 3; k++)
            for (PetscInt L = 0; L < 3; L++)
              A[((i * 3 + J) * 3 + k) * 3 + L] =
                  lam * (i == J) * (k == L) + mu * ((i == k) * (J == L) + (i == L) * (k == J));
    if (sigma)
      for (PetscInt i = 0; i < 9; i++) sigma[i] = S[i];
    if (detF) *detF = 1.0;
    return;
  }
  for (PetscInt i = 0; i < 3; i++)
    for (PetscInt J = 0; J < 3; J++) {
      PetscReal p = 0;
      for (PetscInt K = 0; K < 3; K++) p += F[i * 3 + K] * S[K * 3 + J];
      P[i * 3 + J] = p;
    }
  if (A) {
    PetscReal FFt[9];
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt k = 0; k < 3; k++) {
        PetscReal c = 0;
        for (PetscInt M = 0; M < 3; M++) c += F[i * 3 + M] * F[k * 3 + M];
        FFt[i * 3 + k] = c;
      }
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt J = 0; J < 3; J++)
        for (PetscInt k = 0; k < 3; k++)
          for (PetscInt L = 0; L < 3; L++)
            A[((i * 3 + J) * 3 + k) * 3 + L] = (i == k) * S[J * 3 + L] + lam * F[i * 3 + J] * F[k * 3 + L] +
                                               mu * (FFt[i * 3 + k] * (J == L) + F[i * 3 + L] * F[k * 3 + J]);
  }
  {
    PetscReal d = Det3(F);
    if (detF) *detF = d;
    if (sigma)
      for (PetscInt i = 0; i < 3; i++)
        for (PetscInt j = 0; j < 3; j++) {
          PetscReal c = 0;
          for (PetscInt K = 0; K < 3; K++) c += P[i * 3 + K] * F[j * 3 + K];
          sigma[i * 3 + j] = c / d;
        }
  }
}

static void GradU(PetscInt nen, PetscInt ndof, const PetscReal u[], const PetscReal g[][3], PetscReal H[9])
{
  for (PetscInt k = 0; k < 9; k++) H[k] = 0;
  for (PetscInt a = 0; a < nen; a++)
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt J = 0; J < 3; J++) H[i * 3 + J] += u[a * ndof + i] * g[a][J];
}

static void Sym6(const PetscReal s[9], PetscReal v[6])
{
  v[0] = s[0], v[1] = s[4], v[2] = s[8], v[3] = s[1], v[4] = s[5], v[5] = s[2];
}

/* The prestress S0 at a point: the small-strain stress of the prestress displacement u0 (H0 = grad_X u0)
   with the point's part (lam, mu) of the material, plus extra I (the mixed form's pressure). */
static void PrestressAt(PetscReal lam, PetscReal mu, PetscReal extra, const PetscReal H0[9], PetscReal S0[9])
{
  PetscReal tr = H0[0] + H0[4] + H0[8];
  for (PetscInt i = 0; i < 3; i++)
    for (PetscInt j = 0; j < 3; j++) S0[i * 3 + j] = mu * (H0[i * 3 + j] + H0[j * 3 + i]) + (i == j ? lam * tr + extra : 0.0);
}

/* The prestress's part of one point: P gains F S0 - S0 = H S0 (the constant S0 : grad dv, which the
   reference configuration's load balances, is left out with that load; solidelement.h), the tangent
   its geometric stiffness delta_ik g_a . S0 . g_b, the energy (1/2) S0 : (H^T H). */
static void AddPrestress(PetscInt nen, PetscInt ndof, const PetscReal g[][3], PetscReal w, const PetscReal S0[9],
                         const PetscReal H[9], PetscReal R[], PetscReal K[], SolidElementInfo *info)
{
  PetscInt n = nen * ndof;
  if (R || info) {
    PetscReal HS[9];
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt J = 0; J < 3; J++) HS[i * 3 + J] = H[i * 3 + 0] * S0[0 * 3 + J] + H[i * 3 + 1] * S0[1 * 3 + J] + H[i * 3 + 2] * S0[2 * 3 + J];
    if (R)
      for (PetscInt a = 0; a < nen; a++)
        for (PetscInt i = 0; i < 3; i++) R[a * ndof + i] += w * (HS[i * 3 + 0] * g[a][0] + HS[i * 3 + 1] * g[a][1] + HS[i * 3 + 2] * g[a][2]);
    if (info)
      for (PetscInt k = 0; k < 9; k++) info->energy += 0.5 * w * HS[k] * H[k];
  }
  if (K)
    for (PetscInt a = 0; a < nen; a++) {
      PetscReal gS[3];
      for (PetscInt L = 0; L < 3; L++) gS[L] = g[a][0] * S0[0 * 3 + L] + g[a][1] * S0[1 * 3 + L] + g[a][2] * S0[2 * 3 + L];
      for (PetscInt b = 0; b < nen; b++) {
        PetscReal kab = w * (gS[0] * g[b][0] + gS[1] * g[b][1] + gS[2] * g[b][2]);
        for (PetscInt i = 0; i < 3; i++) K[(a * ndof + i) * n + b * ndof + i] += kab;
      }
    }
}

/* sigma += F S0 F^T / det F: the prestress in the Cauchy stress */
static void AddPrestressCauchy(const PetscReal H[9], const PetscReal S0[9], PetscReal sigma[9])
{
  PetscReal F[9], FS[9], d;
  for (PetscInt i = 0; i < 9; i++) F[i] = H[i] + ((i % 4) == 0 ? 1.0 : 0.0);
  d = Det3(F);
  for (PetscInt i = 0; i < 3; i++)
    for (PetscInt J = 0; J < 3; J++) FS[i * 3 + J] = F[i * 3 + 0] * S0[0 * 3 + J] + F[i * 3 + 1] * S0[1 * 3 + J] + F[i * 3 + 2] * S0[2 * 3 + J];
  for (PetscInt i = 0; i < 3; i++)
    for (PetscInt j = 0; j < 3; j++) sigma[i * 3 + j] += (FS[i * 3 + 0] * F[j * 3 + 0] + FS[i * 3 + 1] * F[j * 3 + 1] + FS[i * 3 + 2] * F[j * 3 + 2]) / d;
}

/* Adds the contribution of one point with material part (lam, mu) to R and K; dof stride ndof. */
static void AddPoint(const SolidElementCtx *ctx, PetscInt nen, PetscInt ndof, const PetscReal g[][3], PetscReal w,
                     PetscReal lam, PetscReal mu, PetscReal extraS, const PetscReal H[9], PetscReal R[], PetscReal K[],
                     SolidElementInfo *info)
{
  PetscReal P[9], A[81], psi, detF;
  PetscInt n = nen * ndof;

  PointMaterial(ctx->model, lam, mu, extraS, H, P, K ? A : NULL, &psi, NULL, &detF);
  if (info) {
    info->energy += w * psi;
    info->min_detF = PetscMin(info->min_detF, detF);
  }
  if (R)
    for (PetscInt a = 0; a < nen; a++)
      for (PetscInt i = 0; i < 3; i++)
        R[a * ndof + i] += w * (P[i * 3 + 0] * g[a][0] + P[i * 3 + 1] * g[a][1] + P[i * 3 + 2] * g[a][2]);
  if (K)
    for (PetscInt a = 0; a < nen; a++) {
      PetscReal B[3][3][3]; /* B[i][k][L] = sum_J g_aJ A_iJkL */
      for (PetscInt i = 0; i < 3; i++)
        for (PetscInt k = 0; k < 3; k++)
          for (PetscInt L = 0; L < 3; L++) {
            PetscReal c = 0;
            for (PetscInt J = 0; J < 3; J++) c += g[a][J] * A[((i * 3 + J) * 3 + k) * 3 + L];
            B[i][k][L] = w * c;
          }
      for (PetscInt b = 0; b < nen; b++)
        for (PetscInt i = 0; i < 3; i++)
          for (PetscInt k = 0; k < 3; k++)
            K[(a * ndof + i) * n + b * ndof + k] += B[i][k][0] * g[b][0] + B[i][k][1] * g[b][1] + B[i][k][2] * g[b][2];
    }
}

void SolidElementDisplacement(const SolidElementCtx *ctx, PetscInt nen, const PetscReal X[], const PetscReal u[],
                              const PetscReal u0[], PetscReal R[], PetscReal K[], SolidElementInfo *info)
{
  SolidQPoint q[9];
  PetscInt nq = Quadrature(ctx, nen, X, q), n = 3 * nen;

  if (R)
    for (PetscInt i = 0; i < n; i++) R[i] = 0;
  if (K)
    for (PetscInt i = 0; i < n * n; i++) K[i] = 0;
  if (info) {
    info->energy   = 0;
    info->min_detF = PETSC_MAX_REAL;
    info->volume   = 0;
  }
  for (PetscInt k = 0; k < nq; k++) {
    PetscReal H[9];
    GradU(nen, 3, u, (const PetscReal(*)[3])q[k].g, H);
    AddPoint(ctx, nen, 3, (const PetscReal(*)[3])q[k].g, q[k].w, q[k].lambda, q[k].mu, 0.0, H, R, K, info);
    if (u0 && ctx->model == SOLID_MODEL_SVK) {
      PetscReal H0[9], S0[9];
      GradU(nen, 3, u0, (const PetscReal(*)[3])q[k].g, H0);
      PrestressAt(q[k].lambda, q[k].mu, 0.0, H0, S0);
      AddPrestress(nen, 3, (const PetscReal(*)[3])q[k].g, q[k].w, S0, H, R, K, info);
    }
    if (info && q[k].mu > 0) info->volume += q[k].w;
  }
  if (info) { /* Cauchy stress at the centre with the whole material */
    PetscReal xi[3] = {0, 0, 0}, N[SOLID_MAX_NEN], g[SOLID_MAX_NEN][3], H[9], P[9], sigma[9];
    if (nen == 4) xi[0] = xi[1] = xi[2] = 0.25;
    ShapeAt(nen, X, xi, N, g);
    GradU(nen, 3, u, (const PetscReal(*)[3])g, H);
    PointMaterial(ctx->model, ctx->lambda, ctx->mu, 0.0, H, P, NULL, NULL, sigma, NULL);
    if (u0 && ctx->model == SOLID_MODEL_SVK) {
      PetscReal H0[9], S0[9];
      GradU(nen, 3, u0, (const PetscReal(*)[3])g, H0);
      PrestressAt(ctx->lambda, ctx->mu, 0.0, H0, S0);
      AddPrestressCauchy(H, S0, sigma);
    }
    Sym6(sigma, info->stress);
  }
}

void SolidElementMixedTet(const SolidElementCtx *ctx, const PetscReal X[], const PetscReal uq[], const PetscReal uq0[],
                          PetscReal R[], PetscReal K[], SolidElementInfo *info)
{
  PetscReal xi[3] = {0.25, 0.25, 0.25}, N[4], g[4][3], V, H[9], F[9], pbar = 0, tr = 0, h, tau, s = ctx->pscale;
  PetscReal E[9], P[9], sigma[9], detF, psi, S0[9];
  const PetscInt n = 16;

  V   = ShapeAt(4, X, xi, N, g) / 6.0;
  h   = PetscCbrtReal(6.0 * PetscSqrtReal(2.0) * V); /* edge of the regular tetrahedron of volume V */
  tau = ctx->stab_alpha * h * h / (2 * ctx->mu);
  for (PetscInt a = 0; a < 4; a++) pbar += 0.25 * s * uq[a * 4 + 3];
  GradU(4, 4, uq, (const PetscReal(*)[3])g, H);
  for (PetscInt i = 0; i < 9; i++) F[i] = (ctx->model == SOLID_MODEL_LINEAR ? 0.0 : H[i]) + ((i % 4) == 0 ? 1.0 : 0.0);
  /* tr E (or tr eps) */
  if (ctx->model == SOLID_MODEL_LINEAR)
    tr = H[0] + H[4] + H[8];
  else {
    for (PetscInt i = 0; i < 3; i++)
      for (PetscInt j = 0; j < 3; j++) {
        PetscReal c = 0;
        for (PetscInt k = 0; k < 3; k++) c += F[k * 3 + i] * F[k * 3 + j];
        E[i * 3 + j] = 0.5 * (c - (i == j ? 1.0 : 0.0));
      }
    tr = E[0] + E[4] + E[8];
  }
  if (R)
    for (PetscInt i = 0; i < n; i++) R[i] = 0;
  if (K)
    for (PetscInt i = 0; i < n * n; i++) K[i] = 0;
  if (info) {
    info->energy   = 0;
    info->min_detF = PETSC_MAX_REAL;
    info->volume   = V;
  }
  /* displacement block: mu part plus the pressure in S */
  AddPoint(ctx, 4, 4, (const PetscReal(*)[3])g, V, 0.0, ctx->mu, pbar, H, R, K, info);
  if (uq0 && ctx->model == SOLID_MODEL_SVK) { /* the prestress: 2 mu eps(u0) + p0 I, p0 the mean of its pressure */
    PetscReal H0[9], pbar0 = 0;
    for (PetscInt a = 0; a < 4; a++) pbar0 += 0.25 * s * uq0[a * 4 + 3];
    GradU(4, 4, uq0, (const PetscReal(*)[3])g, H0);
    PrestressAt(0.0, ctx->mu, pbar0, H0, S0);
    AddPrestress(4, 4, (const PetscReal(*)[3])g, V, S0, H, R, K, NULL);
  }
  for (PetscInt a = 0; a < 4; a++) {
    PetscReal Fg[3];
    for (PetscInt i = 0; i < 3; i++) Fg[i] = F[i * 3 + 0] * g[a][0] + F[i * 3 + 1] * g[a][1] + F[i * 3 + 2] * g[a][2];
    if (R) {
      PetscReal rp = 0.25 * V * tr;
      for (PetscInt b = 0; b < 4; b++) {
        PetscReal pb = s * uq[b * 4 + 3], mab = V / 20.0 * (a == b ? 2.0 : 1.0),
                  gg = g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2];
        rp -= mab * pb / ctx->lambda + tau * V * gg * pb;
      }
      R[a * 4 + 3] = s * rp;
    }
    if (K)
      for (PetscInt b = 0; b < 4; b++) {
        PetscReal mab = V / 20.0 * (a == b ? 2.0 : 1.0), gg = g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2];
        for (PetscInt i = 0; i < 3; i++) {
          K[(a * 4 + i) * n + b * 4 + 3] += s * 0.25 * V * Fg[i]; /* d R_u(a,i) / d q_b */
          K[(b * 4 + 3) * n + a * 4 + i] += s * 0.25 * V * Fg[i]; /* d R_q(b) / d u(a,i) */
        }
        K[(a * 4 + 3) * n + b * 4 + 3] = -s * s * (mab / ctx->lambda + tau * V * gg);
      }
  }
  if (info) {
    PointMaterial(ctx->model, 0.0, ctx->mu, pbar, H, P, NULL, &psi, sigma, &detF);
    info->energy = V * (psi + pbar * tr - pbar * pbar / (2 * ctx->lambda));
    if (uq0 && ctx->model == SOLID_MODEL_SVK) {
      AddPrestress(4, 4, (const PetscReal(*)[3])g, V, S0, H, NULL, NULL, info); /* its energy */
      AddPrestressCauchy(H, S0, sigma);
    }
    Sym6(sigma, info->stress);
  }
}

void SolidElementMass(PetscInt nen, PetscReal rho, const PetscReal X[], PetscReal Me[])
{
  if (nen == 4) {
    PetscReal xi[3] = {0.25, 0.25, 0.25}, N[4], g[4][3], V = ShapeAt(4, X, xi, N, g) / 6.0;
    for (PetscInt a = 0; a < 4; a++)
      for (PetscInt b = 0; b < 4; b++) Me[a * 4 + b] = rho * V / 20.0 * (a == b ? 2.0 : 1.0);
    return;
  }
  {
    const PetscReal gp = 1.0 / PetscSqrtReal(3.0);
    for (PetscInt i = 0; i < 64; i++) Me[i] = 0;
    for (PetscInt k = 0; k < 8; k++) {
      PetscReal xi[3] = {gp * hex_corner[k][0], gp * hex_corner[k][1], gp * hex_corner[k][2]}, N[8], g[8][3], w;
      w               = ShapeAt(8, X, xi, N, g);
      for (PetscInt a = 0; a < 8; a++)
        for (PetscInt b = 0; b < 8; b++) Me[a * 8 + b] += rho * w * N[a] * N[b];
    }
  }
}

static void Cross(const PetscReal a[3], const PetscReal b[3], PetscReal c[3])
{
  c[0] = a[1] * b[2] - a[2] * b[1];
  c[1] = a[2] * b[0] - a[0] * b[2];
  c[2] = a[0] * b[1] - a[1] * b[0];
}

void SolidFaceAreaVector(PetscInt nv, const PetscReal X[], PetscReal n[3], PetscReal centroid[3])
{
  PetscReal e1[3], e2[3];

  for (PetscInt d = 0; d < 3; d++) {
    centroid[d] = 0;
    for (PetscInt a = 0; a < nv; a++) centroid[d] += X[a * 3 + d] / nv;
  }
  if (nv == 3) {
    for (PetscInt d = 0; d < 3; d++) e1[d] = X[3 + d] - X[d], e2[d] = X[6 + d] - X[d];
    Cross(e1, e2, n);
    for (PetscInt d = 0; d < 3; d++) n[d] *= 0.5;
  } else { /* quadrilateral: half the cross product of the diagonals */
    for (PetscInt d = 0; d < 3; d++) e1[d] = X[6 + d] - X[d], e2[d] = X[9 + d] - X[3 + d];
    Cross(e1, e2, n);
    for (PetscInt d = 0; d < 3; d++) n[d] *= 0.5;
  }
}

void SolidFacePressure(PetscInt nv, const PetscReal x[], PetscReal p, PetscReal sign, PetscReal f[], PetscReal Kf[])
{
  /* f_a = -p sign sum_q w_q N_a (x_xi x x_eta); triangles: one point of the linear map (exact) */
  const PetscReal gp = 1.0 / PetscSqrtReal(3.0), cs[4][2] = {{-1, -1}, {1, -1}, {1, 1}, {-1, 1}};
  PetscInt nq = nv == 3 ? 1 : 4, n = 3 * nv;

  for (PetscInt i = 0; i < n; i++) f[i] = 0;
  if (Kf)
    for (PetscInt i = 0; i < n * n; i++) Kf[i] = 0;
  for (PetscInt q = 0; q < nq; q++) {
    PetscReal N[4], dxi[4], deta[4], xx[3] = {0, 0, 0}, xe[3] = {0, 0, 0}, nrm[3], w;
    if (nv == 3) {
      N[0] = N[1] = N[2] = 1.0 / 3.0;
      dxi[0] = -1, dxi[1] = 1, dxi[2] = 0;
      deta[0] = -1, deta[1] = 0, deta[2] = 1;
      w = 0.5;
    } else {
      PetscReal xi = gp * cs[q][0], eta = gp * cs[q][1];
      for (PetscInt a = 0; a < 4; a++) {
        N[a]    = 0.25 * (1 + cs[a][0] * xi) * (1 + cs[a][1] * eta);
        dxi[a]  = 0.25 * cs[a][0] * (1 + cs[a][1] * eta);
        deta[a] = 0.25 * cs[a][1] * (1 + cs[a][0] * xi);
      }
      w = 1.0;
    }
    for (PetscInt a = 0; a < nv; a++)
      for (PetscInt d = 0; d < 3; d++) xx[d] += x[a * 3 + d] * dxi[a], xe[d] += x[a * 3 + d] * deta[a];
    Cross(xx, xe, nrm);
    for (PetscInt a = 0; a < nv; a++)
      for (PetscInt d = 0; d < 3; d++) f[a * 3 + d] += -p * sign * w * N[a] * nrm[d];
    if (Kf) /* d nrm / d x_b = -dxi_b [x_eta]_x + deta_b [x_xi]_x */
      for (PetscInt b = 0; b < nv; b++) {
        PetscReal D[3][3], ce[3][3] = {{0, -xe[2], xe[1]}, {xe[2], 0, -xe[0]}, {-xe[1], xe[0], 0}};
        PetscReal cx[3][3] = {{0, -xx[2], xx[1]}, {xx[2], 0, -xx[0]}, {-xx[1], xx[0], 0}};
        for (PetscInt i = 0; i < 3; i++)
          for (PetscInt k = 0; k < 3; k++) D[i][k] = -dxi[b] * ce[i][k] + deta[b] * cx[i][k];
        for (PetscInt a = 0; a < nv; a++)
          for (PetscInt i = 0; i < 3; i++)
            for (PetscInt k = 0; k < 3; k++) Kf[(a * 3 + i) * n + b * 3 + k] += -p * sign * w * N[a] * D[i][k];
      }
  }
}
