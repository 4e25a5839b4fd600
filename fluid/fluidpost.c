/* Post-processing of a solved slab: the consistent wall force, wall shear stress, flows and pressures,
 * and the errors against the straight-pipe analytic solutions (Poiseuille, Womersley). */
#include "fluidimpl.h"

const char *const FluidWssMethods[] = {"auto", "flux", "gradient", "FluidWssMethod", "FLUID_WSS_", NULL};

/* ------------------------------------------------------------------ WSS by a recovered wall gradient
   (used on tetrahedra, see FluidWallPost). G = grad u at wall node a from a least-squares fit of a
   quadratic polynomial q, q(x_a) = u_a (the wall's velocity), to the nodal velocities (the slab mean
   (u_n^+ + u_{n+1}^-)/2 at the slab-mean positions) in the two rings of elements around a: every
   chain (cell K of a, vertex v of K, cell K' of v, vertex j of K') contributes (q(x_j) - u_j)^2 once.
   The fit reproduces any quadratic field exactly on any mesh, so G is as accurate as the nodal values
   allow (fed the analytic Womersley field at the nodes of the 3157-node tetrahedral pipe, it gives
   the WSS within 2.3%). One ring is not enough: around a wall node of a hexahedral mesh it has two
   layers of nodes, too few to see the curvature of the profile normal to the wall.

   The normal equations are sums of moments, which makes the fit parallel without ghost cells: round 1
   sums at every vertex v near the wall the moments of (x_j - x_v)^alpha (|alpha| <= 4) and
   u_j (x_j - x_v)^alpha (|alpha| <= 2) over the vertices j of v's cells; round 2 shifts those of the
   vertices of a's cells to x_a (binomial expansion) and sums them. Both rounds run over the local
   cells and are completed over the ranks by FluidVertexSum, since each cell lives on one rank. */
#define WSS_NMOM 35                          /* monomials of degree <= 4 in 3 variables */
#define WSS_NUMOM 10                         /* monomials of degree <= 2 */
#define WSS_NDATA (WSS_NMOM + 3 * WSS_NUMOM) /* moments per vertex */
#define WSS_NFIT 9                           /* fit basis: the monomials of degree 1 and 2 */

typedef struct {
  PetscInt e[WSS_NMOM][3]; /* exponents, graded order: index 0 = 1, 1-3 = x, y, z, 4-9 degree 2, ... */
  PetscInt index[5][5][5]; /* the index of an exponent triple, -1 beyond degree 4 */
  PetscInt nsub[WSS_NMOM]; /* the exponents beta <= alpha of each alpha, with C(alpha, beta) */
  PetscInt sub[WSS_NMOM][WSS_NMOM];
  PetscReal binom[WSS_NMOM][WSS_NMOM];
} WssMonomials;

static void WssMonomialsSetUp(WssMonomials *m)
{
  PetscInt k        = 0;
  PetscReal C[5][5] = {{1, 0, 0, 0, 0}, {1, 1, 0, 0, 0}, {1, 2, 1, 0, 0}, {1, 3, 3, 1, 0}, {1, 4, 6, 4, 1}};

  for (PetscInt i = 0; i < 5; i++)
    for (PetscInt j = 0; j < 5; j++)
      for (PetscInt l = 0; l < 5; l++) m->index[i][j][l] = -1;
  for (PetscInt deg = 0; deg <= 4; deg++)
    for (PetscInt i = deg; i >= 0; i--)
      for (PetscInt j = deg - i; j >= 0; j--) {
        m->e[k][0]                  = i;
        m->e[k][1]                  = j;
        m->e[k][2]                  = deg - i - j;
        m->index[i][j][deg - i - j] = k++;
      }
  for (PetscInt a = 0; a < WSS_NMOM; a++) {
    m->nsub[a] = 0;
    for (PetscInt b = 0; b < WSS_NMOM; b++) {
      const PetscInt *ea = m->e[a], *eb = m->e[b];
      if (eb[0] > ea[0] || eb[1] > ea[1] || eb[2] > ea[2]) continue;
      m->sub[a][m->nsub[a]]   = b;
      m->binom[a][m->nsub[a]] = C[ea[0]][eb[0]] * C[ea[1]][eb[1]] * C[ea[2]][eb[2]];
      m->nsub[a]++;
    }
  }
}

/* The first n monomials of y in the table's order (n = WSS_NMOM: degree <= 4). */
static void WssMonomialValues(const WssMonomials *m, PetscInt n, const PetscReal y[3], PetscReal val[])
{
  PetscReal p[3][5];
  for (PetscInt d = 0; d < 3; d++) {
    p[d][0] = 1;
    for (PetscInt k = 1; k < 5; k++) p[d][k] = p[d][k - 1] * y[d];
  }
  for (PetscInt a = 0; a < n; a++) val[a] = p[0][m->e[a][0]] * p[1][m->e[a][1]] * p[2][m->e[a][2]];
}

/* out += the moments `in`, taken about a point x_v, shifted to moments about x_a, with delta = x_v - x_a:
   (x - x_a)^alpha = sum_{beta <= alpha} C(alpha, beta) delta^(alpha - beta) (x - x_v)^beta. */
static void WssShiftAdd(const WssMonomials *m, const PetscReal delta[3], const PetscReal in[], PetscReal out[])
{
  PetscReal dp[WSS_NMOM];
  WssMonomialValues(m, WSS_NMOM, delta, dp);
  for (PetscInt a = 0; a < WSS_NMOM; a++) {
    PetscReal s = 0, su[3] = {0, 0, 0};
    for (PetscInt k = 0; k < m->nsub[a]; k++) {
      PetscInt b         = m->sub[a][k];
      const PetscInt *ea = m->e[a], *eb = m->e[b];
      PetscReal w = m->binom[a][k] * dp[m->index[ea[0] - eb[0]][ea[1] - eb[1]][ea[2] - eb[2]]];
      s += w * in[b];
      if (a < WSS_NUMOM)
        for (PetscInt c = 0; c < 3; c++) su[c] += w * in[WSS_NMOM + 3 * b + c];
    }
    out[a] += s;
    if (a < WSS_NUMOM)
      for (PetscInt c = 0; c < 3; c++) out[WSS_NMOM + 3 * a + c] += su[c];
  }
}

/* Solves the n x n system A x = b (nrhs right-hand sides, column-major in b: b[n * r + i]) by Gaussian
   elimination with partial pivoting after symmetric diagonal scaling; A and b are overwritten.
   Returns PETSC_FALSE if a pivot falls under 1e-10 of the scaled diagonal (a degenerate patch). */
static PetscBool WssSolve(PetscInt n, PetscInt nrhs, PetscReal A[], PetscReal b[])
{
  PetscReal s[WSS_NFIT];
  for (PetscInt i = 0; i < n; i++) {
    if (!(A[i * n + i] > 0)) return PETSC_FALSE;
    s[i] = 1 / PetscSqrtReal(A[i * n + i]);
  }
  for (PetscInt i = 0; i < n; i++) {
    for (PetscInt j = 0; j < n; j++) A[i * n + j] *= s[i] * s[j];
    for (PetscInt r = 0; r < nrhs; r++) b[n * r + i] *= s[i];
  }
  for (PetscInt k = 0; k < n; k++) {
    PetscInt p = k;
    for (PetscInt i = k + 1; i < n; i++)
      if (PetscAbsReal(A[i * n + k]) > PetscAbsReal(A[p * n + k])) p = i;
    if (PetscAbsReal(A[p * n + k]) < 1e-10) return PETSC_FALSE;
    if (p != k) {
      for (PetscInt j = 0; j < n; j++) {
        PetscReal t  = A[k * n + j];
        A[k * n + j] = A[p * n + j];
        A[p * n + j] = t;
      }
      for (PetscInt r = 0; r < nrhs; r++) {
        PetscReal t  = b[n * r + k];
        b[n * r + k] = b[n * r + p];
        b[n * r + p] = t;
      }
    }
    for (PetscInt i = k + 1; i < n; i++) {
      PetscReal f = A[i * n + k] / A[k * n + k];
      for (PetscInt j = k; j < n; j++) A[i * n + j] -= f * A[k * n + j];
      for (PetscInt r = 0; r < nrhs; r++) b[n * r + i] -= f * b[n * r + k];
    }
  }
  for (PetscInt r = 0; r < nrhs; r++)
    for (PetscInt i = n - 1; i >= 0; i--) {
      PetscReal t = b[n * r + i];
      for (PetscInt j = i + 1; j < n; j++) t -= A[i * n + j] * b[n * r + j];
      b[n * r + i] = t / A[i * n + i];
    }
  for (PetscInt r = 0; r < nrhs; r++)
    for (PetscInt i = 0; i < n; i++) b[n * r + i] *= s[i];
  return PETSC_TRUE;
}

/* grad u at wall node a from its moment sums S (about x_a) and its velocity ua: G[c][d] = du_c/dx_d.
   The quadratic fit (9 unknowns per component); if the patch cannot determine it, the linear fit
   (3 unknowns, first order), and *degree says which (2, 1, or 0 when even that fails: G = 0). */
static void WssFitGradient(const WssMonomials *m, const PetscReal S[], const PetscReal ua[3], PetscReal G[3][3],
                           PetscInt *degree)
{
  for (PetscInt deg = 2; deg >= 1; deg--) {
    PetscInt n = deg == 2 ? WSS_NFIT : 3;
    PetscReal A[WSS_NFIT * WSS_NFIT], b[3 * WSS_NFIT];
    for (PetscInt p = 0; p < n; p++) {
      const PetscInt *ep = m->e[1 + p];
      for (PetscInt q = 0; q < n; q++) {
        const PetscInt *eq = m->e[1 + q];
        A[p * n + q]       = S[m->index[ep[0] + eq[0]][ep[1] + eq[1]][ep[2] + eq[2]]];
      }
      for (PetscInt c = 0; c < 3; c++) b[n * c + p] = S[WSS_NMOM + 3 * (1 + p) + c] - ua[c] * S[1 + p];
    }
    if (WssSolve(n, 3, A, b)) {
      for (PetscInt c = 0; c < 3; c++)
        for (PetscInt d = 0; d < 3; d++) G[c][d] = b[n * c + d]; /* basis 1, 2, 3 = x, y, z */
      *degree = deg;
      return;
    }
  }
  for (PetscInt c = 0; c < 3; c++) G[c][0] = G[c][1] = G[c][2] = 0;
  *degree = 0;
}

/* The recovered wall gradient G (9 per local vertex, row-major du_c/dx_d) at every wall vertex
   (wall[v] > 0), on every rank that has it, and the degree of its fit (2; 1: the linear fit, first
   order; 0: none, G = 0), zero elsewhere. */
static PetscErrorCode FluidWallGradient(FluidSolver fs, const PetscReal wall[], PetscReal grad[], PetscInt fitdeg[])
{
  WssMonomials m;
  const PetscScalar *u;
  PetscReal *near, *m1, *m2, *xm;
  const PetscInt nen = fs->nen;
  PetscInt nlow[2]   = {0, 0}, glob[2];

  PetscFunctionBeginUser;
  WssMonomialsSetUp(&m);
  PetscCall(PetscCalloc4(fs->nv, &near, WSS_NDATA * fs->nv, &m1, WSS_NDATA * fs->nv, &m2, 3 * fs->nv, &xm));
  for (PetscInt i = 0; i < 3 * fs->nv; i++) xm[i] = (fs->Xn[i] + fs->Xn1[i]) / 2;
  /* the vertices of the cells of the wall vertices: where round 1 is needed */
  for (PetscInt c = 0; c < fs->ncells; c++) {
    const PetscInt *cv = &fs->conn[nen * c];
    PetscBool touch    = PETSC_FALSE;
    for (PetscInt a = 0; a < nen; a++) touch = touch || wall[cv[a]] > 0;
    if (touch)
      for (PetscInt a = 0; a < nen; a++) near[cv[a]] = 1;
  }
  PetscCall(FluidVertexSum(fs, 1, near));
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt c = 0; c < fs->ncells; c++) {
    const PetscInt *cv = &fs->conn[nen * c];
    for (PetscInt a = 0; a < nen; a++) {
      PetscInt v = cv[a];
      if (near[v] == 0) continue;
      for (PetscInt b = 0; b < nen; b++) {
        PetscInt j = cv[b];
        PetscReal y[3], val[WSS_NMOM], uj[3], *mv = &m1[WSS_NDATA * v];
        for (PetscInt d = 0; d < 3; d++) {
          y[d]  = xm[3 * j + d] - xm[3 * v + d];
          uj[d] = PetscRealPart(u[8 * j + d] + u[8 * j + 4 + d]) / 2;
        }
        WssMonomialValues(&m, WSS_NMOM, y, val);
        for (PetscInt k = 0; k < WSS_NMOM; k++) mv[k] += val[k];
        for (PetscInt k = 0; k < WSS_NUMOM; k++)
          for (PetscInt d = 0; d < 3; d++) mv[WSS_NMOM + 3 * k + d] += val[k] * uj[d];
      }
    }
  }
  PetscCall(FluidVertexSum(fs, WSS_NDATA, m1));
  for (PetscInt c = 0; c < fs->ncells; c++) {
    const PetscInt *cv = &fs->conn[nen * c];
    for (PetscInt a = 0; a < nen; a++) {
      PetscInt w = cv[a];
      if (wall[w] == 0) continue;
      for (PetscInt b = 0; b < nen; b++) {
        PetscInt v = cv[b];
        PetscReal delta[3];
        for (PetscInt d = 0; d < 3; d++) delta[d] = xm[3 * v + d] - xm[3 * w + d];
        WssShiftAdd(&m, delta, &m1[WSS_NDATA * v], &m2[WSS_NDATA * w]);
      }
    }
  }
  PetscCall(FluidVertexSum(fs, WSS_NDATA, m2));
  for (PetscInt v = 0; v < fs->nv; v++) {
    PetscReal G[3][3] = {{0}}, ua[3];
    PetscInt degree   = 0;
    if (wall[v] > 0) {
      for (PetscInt d = 0; d < 3; d++) ua[d] = PetscRealPart(u[8 * v + d] + u[8 * v + 4 + d]) / 2;
      WssFitGradient(&m, &m2[WSS_NDATA * v], ua, G, &degree);
      if (fs->owned[v] && degree < 2) nlow[degree]++;
    }
    for (PetscInt c = 0; c < 3; c++)
      for (PetscInt d = 0; d < 3; d++) grad[9 * v + 3 * c + d] = G[c][d];
    fitdeg[v] = degree;
  }
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  PetscCall(MPIU_Allreduce(nlow, glob, 2, MPIU_INT, MPI_SUM, fs->comm));
  if ((glob[0] > 0 || glob[1] > 0) && fs->step == 0)
    PetscCall(PetscInfo(NULL,
                        "WSS: %" PetscInt_FMT " wall nodes without a fit (consistent flux there), %" PetscInt_FMT
                        " with the linear fit only (their two rings do not determine a quadratic)\n",
                        glob[0], glob[1]));
  PetscCall(PetscFree4(near, m1, m2, xm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Wall force from the assembled residual at the solution (fs->Fraw, before the Dirichlet rows were
 * replaced): the force of the fluid on wall node a is -(R_a0 + R_a1)/dt (stkernel.h), the slab mean of
 * int N_a (-sigma n), the field the coupler receives; the wall's Newmark step applies it at t_{n+1}, dt/2
 * after the time it is second-order accurate at (README, "Coupled mode"). Its value at t_{n+1} cannot be
 * had from the two levels' reactions: read as a traction linear over the slab, -(4 R_a1 - 2 R_a0)/dt is
 * 47-62% off Womersley's on the systolic upstroke (the levels' reactions also hold the fluid's inertia in
 * the nodes' support and the jump term), while their sum is within 0.47% (peak systole) and 3.7% (end diastole) of it at mid-slab
 * (wall_force_error_rel). WSS, the slab mean too, tangential to the nodal
 * area-weighted normal n:
 *   hexahedra: the consistent-flux traction F_a / int N_a dA (the most accurate on hexahedra: README);
 *   tetrahedra: -mu (G + G^T) n with G the recovered wall gradient (above) of the slab-mean velocity
 *     (u_n^+ + u_{n+1}^-)/2 at the slab-mean positions (the flux at a node without a fit: -info says). On unstructured
 * wall triangles the consistent flux is noisy (README: 27-42% max error on Poiseuille, 100% on Womersley), the fit is
 * not. */
PetscErrorCode FluidWallPost(FluidSolver fs)
{
  PetscReal *wn, *wa, *grad = NULL, wmax = 0;
  PetscInt *fitdeg = NULL;
  const PetscScalar *f;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(fs->ev_post, 0, 0, 0, 0));
  PetscCall(PetscMalloc2(3 * fs->nv, &wn, fs->nv, &wa));
  PetscCall(FluidGroupWeights(fs, fs->wall_group, fs->Xn1, wn, wa));
  if (fs->wss_method == FLUID_WSS_GRADIENT || (fs->wss_method == FLUID_WSS_AUTO && fs->etype == ST_TET4)) {
    PetscCall(PetscMalloc2(9 * fs->nv, &grad, fs->nv, &fitdeg));
    PetscCall(FluidWallGradient(fs, wa, grad, fitdeg));
  }
  PetscCall(PetscArrayzero(fs->wss, 3 * fs->nv));
  PetscCall(VecGetArrayRead(fs->Fraw, &f));
  for (PetscInt i = 0; i < fs->nwall; i++) {
    PetscInt v = fs->wall_vertices[i] - fs->vStart, row = fs->row[v];
    PetscReal *F = &fs->force[3 * i], n[3], nn, t[3], tn = 0, w = 0;
    nn = PetscSqrtReal(wn[3 * v] * wn[3 * v] + wn[3 * v + 1] * wn[3 * v + 1] + wn[3 * v + 2] * wn[3 * v + 2]);
    for (PetscInt d = 0; d < 3; d++) {
      F[d] = -PetscRealPart(f[row + d] + f[row + 4 + d]) / fs->dt;
      n[d] = nn > 0 ? wn[3 * v + d] / nn : 0;
    }
    for (PetscInt c = 0; c < 3; c++) {
      if (grad && fitdeg[v] > 0) { /* -2 mu eps(u) n, n outward: the fluid's viscous traction on the wall */
        t[c] = 0;
        for (PetscInt d = 0; d < 3; d++) t[c] -= fs->mu * (grad[9 * v + 3 * c + d] + grad[9 * v + 3 * d + c]) * n[d];
      } else
        t[c] = wa[v] > 0 ? F[c] / wa[v] : 0;
      tn += t[c] * n[c];
    }
    for (PetscInt d = 0; d < 3; d++) {
      fs->wss[3 * v + d] = t[d] - tn * n[d];
      w += PetscSqr(fs->wss[3 * v + d]);
    }
    /* not on the rims of the inlet and outlets: there the reaction also holds the constraint force of
       the inflow profile, or the outlet face's share of the traction, and the fit straddles the corner
       between the no-slip wall and the inflow profile */
    if (!fs->on_inlet[v] && !fs->on_outlet[v]) wmax = PetscMax(wmax, PetscSqrtReal(w));
  }
  PetscCall(VecRestoreArrayRead(fs->Fraw, &f));
  PetscCall(MPIU_Allreduce(&wmax, &fs->max_wss, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  PetscCall(PetscFree2(wn, wa));
  PetscCall(PetscFree2(grad, fitdeg));
  PetscCall(PetscLogEventEnd(fs->ev_post, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* int_K |sum_a N_a e_a|^2 dx and |K| for a cell with nodal vectors e (3 per node) at positions x:
   4-point (degree 2) rule on the P1 tetrahedron, 2x2x2 Gauss on the Q1 hexahedron (exact for the
   square of a P1 field; for Q1, exact on a parallelepiped). */
static void CellErrorSquare(StElementType type, const PetscReal x[][3], const PetscReal e[][3], PetscReal *e2,
                            PetscReal *vol)
{
  PetscInt nq = 0, nen = type == ST_TET4 ? 4 : 8;
  PetscReal N[8][8], dN[8][8][3], wq[8];

  if (type == ST_TET4) {
    const PetscReal a = 0.5854101966249685, b = 0.1381966011250105;
    for (PetscInt q = 0; q < 4; q++) {
      PetscReal xi[3] = {b, b, b};
      if (q > 0) xi[q - 1] = a;
      N[q][0] = 1 - xi[0] - xi[1] - xi[2];
      for (PetscInt k = 0; k < 3; k++) N[q][k + 1] = xi[k];
      for (PetscInt k = 0; k < 3; k++) {
        dN[q][0][k] = -1;
        for (PetscInt l = 0; l < 3; l++) dN[q][l + 1][k] = l == k;
      }
      wq[q] = 1.0 / 24;
    }
    nq = 4;
  } else {
    const PetscReal g = 1 / PetscSqrtReal(3.0), s[8][3] = {{-1, -1, -1}, {1, -1, -1}, {1, 1, -1}, {-1, 1, -1},
                                                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};
    for (PetscInt q = 0; q < 8; q++) {
      PetscReal xi[3] = {g * s[q][0], g * s[q][1], g * s[q][2]};
      for (PetscInt a = 0; a < 8; a++) {
        PetscReal f[3];
        for (PetscInt k = 0; k < 3; k++) f[k] = (1 + s[a][k] * xi[k]) / 2;
        N[q][a]     = f[0] * f[1] * f[2];
        dN[q][a][0] = s[a][0] / 2 * f[1] * f[2];
        dN[q][a][1] = f[0] * s[a][1] / 2 * f[2];
        dN[q][a][2] = f[0] * f[1] * s[a][2] / 2;
      }
      wq[q] = 1;
    }
    nq = 8;
  }
  *e2 = *vol = 0;
  for (PetscInt q = 0; q < nq; q++) {
    PetscReal J[3][3] = {{0}}, det, eq[3] = {0, 0, 0};
    for (PetscInt a = 0; a < nen; a++)
      for (PetscInt i = 0; i < 3; i++) {
        eq[i] += N[q][a] * e[a][i];
        for (PetscInt k = 0; k < 3; k++) J[i][k] += x[a][i] * dN[q][a][k];
      }
    det = J[0][0] * (J[1][1] * J[2][2] - J[1][2] * J[2][1]) - J[0][1] * (J[1][0] * J[2][2] - J[1][2] * J[2][0]) +
          J[0][2] * (J[1][0] * J[2][1] - J[1][1] * J[2][0]);
    *e2 += wq[q] * det * (eq[0] * eq[0] + eq[1] * eq[1] + eq[2] * eq[2]);
    *vol += wq[q] * det;
  }
}

/* Errors against the analytic solution of a straight rigid pipe whose inflow profile is fully
 * developed (parabolic: Poiseuille; womersley: Womersley) at t_{n+1}, over the part of the pipe
 * farther than the margin from the inlet and the outlet:
 *   velocity: the L2 norm over that part of the velocity error (u_h - the interpolated analytic
 *     field, i.e. the nodal errors, interpolated) divided by sqrt(volume), over the centreline
 *     velocity: the RMS over the sections of the section's L2 error;
 *   WSS: the axial WSS of the wall nodes there, max and RMS relative error;
 *   axial pressure gradient: least-squares slope of the nodal pressure over the slab (the mean of its two
 *     levels, as the output's) against the analytic gradient at mid-slab. */
static PetscErrorCode FluidVerifyPipe(FluidSolver fs, FluidStepReport *rep)
{
  FluidInlet *in = &fs->inlet;
  const PetscScalar *u;
  PetscReal t1 = fs->start_time + fs->t + fs->dt, tm = t1 - fs->dt / 2, e[3], wss_ex, dpdz_ex, u0, *err, *need;
  PetscReal loc[8] = {0, 0, 0, 0, 0, 0, 0, 0}, glob[8], wmax = 0, gwmax, lo = fs->verify_margin,
            hi = fs->length - fs->verify_margin;
  PetscReal R = in->radius, q, mu = fs->mu, wss2 = 0, gwss2, nwss = 0, fwss_ex, floc[2] = {0, 0}, fglob[2];
  PetscReal *wa;

  PetscFunctionBeginUser;
  for (PetscInt d = 0; d < 3; d++) e[d] = -in->normal[d];
  if (in->profile == FLUID_INLET_WOMERSLEY) {
    PetscCall(FsiWomersleyWallShearStress(&in->wom, tm, &wss_ex));
    fwss_ex = wss_ex; /* the wall force is the slab mean too */
    PetscCall(FsiWomersleyPressureGradient(&in->wom, tm, &dpdz_ex));
    PetscCall(FsiWomersleyCentrelineVelocity(&in->wom, t1, &u0));
    /* ramps are not part of the analytic solution: use verify_start past the ramp */
  } else {
    PetscReal s = 1;
    PetscCheck(in->profile == FLUID_INLET_PARABOLIC, fs->comm, PETSC_ERR_USER_INPUT,
               "fluid_verify = pipe needs fluid_inlet_type parabolic or womersley");
    if (in->have_waveform) PetscCall(FsiWaveformEval(&in->wave, tm, &s));
    wss_ex  = 4 * mu * in->q_mean * s / (PETSC_PI * R * R * R); /* the WSS and the pressure are the slab mean */
    fwss_ex = wss_ex;
    dpdz_ex = -8 * mu * in->q_mean * s / (PETSC_PI * R * R * R * R);
    if (in->have_waveform) PetscCall(FsiWaveformEval(&in->wave, t1, &s));
    q  = in->q_mean * s;
    u0 = 2 * q / (PETSC_PI * R * R);
  }
  PetscCall(PetscCalloc2(3 * fs->nv, &err, fs->nv, &need));
  for (PetscInt c = 0; c < fs->ncells; c++) { /* the cells of the middle part and their vertices */
    PetscReal xc[3] = {0, 0, 0}, r, s;
    for (PetscInt a = 0; a < fs->nen; a++)
      for (PetscInt d = 0; d < 3; d++) xc[d] += fs->Xn1[3 * fs->conn[fs->nen * c + a] + d] / fs->nen;
    FluidPipeCoordinates(fs, xc, &r, &s);
    if (s >= lo && s <= hi)
      for (PetscInt a = 0; a < fs->nen; a++) need[fs->conn[fs->nen * c + a]] = 1;
  }
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt v = 0; v < fs->nv; v++) {
    PetscReal r, s, uex, p;
    FluidPipeCoordinates(fs, &fs->Xn1[3 * v], &r, &s);
    if (need[v] > 0) {
      PetscCall(FluidProfileVelocity(fs, r, NULL, t1, &uex));
      for (PetscInt d = 0; d < 3; d++) err[3 * v + d] = PetscRealPart(u[8 * v + 4 + d]) - uex * e[d];
    }
    if (!fs->owned[v] || s < lo || s > hi) continue;
    p = PetscRealPart(u[8 * v + 3] + u[8 * v + 7]) / 2;
    loc[1] += 1;
    loc[2] += s;
    loc[3] += p;
    loc[4] += s * s;
    loc[5] += s * p;
  }
  for (PetscInt c = 0; c < fs->ncells; c++) {
    PetscReal x[ST_MAX_NODES][3], ec[ST_MAX_NODES][3], xc[3] = {0, 0, 0}, r, s, e2, vol;
    for (PetscInt a = 0; a < fs->nen; a++) {
      PetscInt v = fs->conn[fs->nen * c + a];
      for (PetscInt d = 0; d < 3; d++) {
        x[a][d]  = fs->Xn1[3 * v + d];
        ec[a][d] = err[3 * v + d];
        xc[d] += x[a][d] / fs->nen;
      }
    }
    FluidPipeCoordinates(fs, xc, &r, &s);
    if (s < lo || s > hi) continue;
    CellErrorSquare(fs->etype, (const PetscReal(*)[3])x, (const PetscReal(*)[3])ec, &e2, &vol);
    loc[0] += e2;
    loc[6] += vol;
  }
  PetscCall(PetscFree2(err, need));
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  for (PetscInt i = 0; i < fs->nwall; i++) {
    PetscInt v = fs->wall_vertices[i] - fs->vStart;
    PetscReal r, s, tau = 0, rel;
    FluidPipeCoordinates(fs, &fs->Xn1[3 * v], &r, &s);
    if (s < lo || s > hi) continue;
    for (PetscInt d = 0; d < 3; d++) tau += fs->wss[3 * v + d] * e[d];
    rel  = PetscAbsReal(tau - wss_ex) / PetscAbsReal(wss_ex);
    wmax = PetscMax(wmax, rel);
    wss2 += rel * rel;
    nwss += 1;
  }
  loc[7] = nwss;
  /* the wall force the coupler gets (fs->force, the fluid's on the wall): its axial part over the middle
     part's wall area, as a mean WSS */
  PetscCall(PetscMalloc1(fs->nv + 1, &wa));
  PetscCall(FluidGroupWeights(fs, fs->wall_group, fs->Xn1, NULL, wa));
  for (PetscInt i = 0; i < fs->nwall; i++) {
    PetscInt v = fs->wall_vertices[i] - fs->vStart;
    PetscReal r, s;
    FluidPipeCoordinates(fs, &fs->Xn1[3 * v], &r, &s);
    if (!fs->owned[v] || s < lo || s > hi) continue;
    for (PetscInt d = 0; d < 3; d++) floc[0] += fs->force[3 * i + d] * e[d];
    floc[1] += wa[v];
  }
  PetscCall(PetscFree(wa));
  PetscCall(MPIU_Allreduce(floc, fglob, 2, MPIU_REAL, MPIU_SUM, fs->comm));
  rep->wall_force_error_rel = fglob[1] > 0 ? PetscAbsReal(fglob[0] / fglob[1] - fwss_ex) / PetscAbsReal(fwss_ex) : -1;
  PetscCall(MPIU_Allreduce(loc, glob, 8, MPIU_REAL, MPIU_SUM, fs->comm));
  PetscCall(MPIU_Allreduce(&wss2, &gwss2, 1, MPIU_REAL, MPIU_SUM, fs->comm));
  PetscCall(MPIU_Allreduce(&wmax, &gwmax, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  PetscCheck(glob[1] > 2 && glob[6] > 0 && glob[7] > 0, fs->comm, PETSC_ERR_USER_INPUT,
             "fluid_verify_margin = %g: no node left between the ends of the pipe (length %g)",
             (double)fs->verify_margin, (double)fs->length);
  rep->velocity_error_rel = PetscSqrtReal(glob[0] / glob[6]) / PetscAbsReal(u0);
  rep->wss_error_rel      = gwmax;
  rep->wss_error_rms_rel  = PetscSqrtReal(gwss2 / glob[7]);
  {
    PetscReal n = glob[1], slope = (n * glob[5] - glob[2] * glob[3]) / (n * glob[4] - glob[2] * glob[2]);
    rep->pressure_gradient_error_rel = PetscAbsReal(slope - dpdz_ex) / PetscAbsReal(dpdz_ex);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Deviation from the uniform flow U = fluid_wall_velocity (prescribed on every velocity boundary, and
 * the initial field): max over the owned nodes and both levels of the slab of |u - U| / |U|, and the
 * pressure's spread (max - min over the same) over rho |U|^2. */
static PetscErrorCode FluidVerifyUniform(FluidSolver fs, FluidStepReport *rep)
{
  const PetscReal   *U = fs->wall_velocity, u2 = U[0] * U[0] + U[1] * U[1] + U[2] * U[2];
  const PetscScalar *u;
  PetscReal          loc[3] = {0, PETSC_MIN_REAL, PETSC_MIN_REAL}, glob[3]; /* max |u - U|^2, max p, max -p */

  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt v = 0; v < fs->nv; v++) {
    if (!fs->owned[v]) continue;
    for (PetscInt l = 0; l < 2; l++) {
      PetscReal e = 0, p = PetscRealPart(u[8 * v + 4 * l + 3]);
      for (PetscInt d = 0; d < 3; d++) e += PetscSqr(PetscRealPart(u[8 * v + 4 * l + d]) - U[d]);
      loc[0] = PetscMax(loc[0], e);
      loc[1] = PetscMax(loc[1], p);
      loc[2] = PetscMax(loc[2], -p);
    }
  }
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_MAX, fs->comm));
  rep->uniform_deviation_rel          = PetscSqrtReal(glob[0] / u2);
  rep->uniform_pressure_deviation_rel = (glob[1] + glob[2]) / (fs->rho * u2);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The volume of the fluid mesh at the positions X (3 per local vertex): the space-time kernel's
   quadrature weights of a slab of unit length that does not move (xn = xn1 = X), summed; exact for
   tetrahedra and trilinear hexahedra (stkernel.h). The lumen's volume, whose change against the
   inflow less the outflow is the mass balance of a moving wall (tests/hard). Collective. */
PetscErrorCode FluidMeshVolume(FluidSolver fs, const PetscReal X[], PetscReal *volume)
{
  const PetscReal zero[ST_MAX_DOF] = {0};
  StContext       ctx = fs->ctx;
  PetscReal       loc = 0;

  PetscFunctionBeginUser;
  ctx.dt = 1; /* a slab of unit length: its weights are the cell's volume */
  for (PetscInt c = 0; c < fs->ncells; c++) {
    PetscReal   x[ST_MAX_NODES][3];
    StPointData data[ST_MAX_QPOINTS];
    for (PetscInt a = 0; a < fs->nen; a++)
      for (PetscInt d = 0; d < 3; d++) x[a][d] = X[3 * fs->conn[fs->nen * c + a] + d];
    int         err;
    err = StElementPointData(&ctx, fs->etype, (const double(*)[3])x, (const double(*)[3])x, zero, zero, data);
    PetscCheck(!err, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "fluid: volume of cell %" PetscInt_FMT " of %s: %s", c, fs->mesh_file, StErrorString(err));
    for (PetscInt q = 0; q < StElementNumQuadraturePoints(fs->etype); q++) loc += data[q].weight;
  }
  PetscCall(MPIU_Allreduce(&loc, volume, 1, MPIU_REAL, MPIU_SUM, fs->comm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The area mean of the pressure over a surface group (the inlet, a zero-traction outlet), over the slab:
   the mean of its two levels' area means (t_n^+ on the positions at t_n, t_{n+1}^- on those at t_{n+1}).
   The levels' own values are the incompressibility constraint's multiplier and swing about the mean:
   on the pulse tube's traction inlet (1333.2 Pa) they were 474 and 2101 Pa in the first slab, their
   mean 1288 Pa, and at its zero-traction outlet -76 and +72 Pa (fluid/README.md, "Inlet pressure").
   FluidReport calls it before the accepted step's positions replace t_n's. */
static PetscErrorCode FluidGroupMeanPressure(FluidSolver fs, const char group[], PetscReal *p)
{
  PetscReal         *wa, loc[4] = {0, 0, 0, 0}, glob[4];
  const PetscScalar *u;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc1(fs->nv + 1, &wa));
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt l = 0; l < 2; l++) {
    PetscCall(FluidGroupWeights(fs, group, l ? fs->Xn1 : fs->Xn, NULL, wa));
    for (PetscInt v = 0; v < fs->nv; v++)
      if (fs->owned[v]) {
        loc[2 * l] += wa[v] * PetscRealPart(u[8 * v + 4 * l + 3]);
        loc[2 * l + 1] += wa[v];
      }
  }
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  PetscCall(PetscFree(wa));
  PetscCall(MPIU_Allreduce(loc, glob, 4, MPIU_REAL, MPIU_SUM, fs->comm));
  *p = glob[1] > 0 && glob[3] > 0 ? (glob[0] / glob[1] + glob[2] / glob[3]) / 2 : 0;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidReport(FluidSolver fs, FluidStepReport *rep)
{
  PetscScalar q;

  PetscFunctionBeginUser;
  rep->step = fs->step;
  rep->time = fs->start_time + fs->t + fs->dt;
  PetscCall(VecDot(fs->U, fs->inlet.c, &q));
  rep->inlet_flow = -PetscRealPart(q);
  rep->noutlets   = fs->noutlets;
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet *out = &fs->outlet[o];
    PetscCall(VecDot(fs->U, out->c, &q));
    rep->outlet_flow[o] = PetscRealPart(q);
    if (out->model != FLUID_OUTLET_TRACTION) { /* the Windkessel's pressure at t_{n+1}; over the slab its traction is linear from p_n */
      rep->outlet_pressure[o]      = out->p_next;
      rep->outlet_pressure_mean[o] = (out->p_n + out->p_next) / 2;
    } else {
      PetscCall(FluidGroupMeanPressure(fs, out->name, &rep->outlet_pressure[o]));
      rep->outlet_pressure_mean[o] = rep->outlet_pressure[o];
    }
  }
  PetscCall(FluidGroupMeanPressure(fs, fs->inlet_group, &rep->inlet_pressure));
  rep->max_wss           = fs->max_wss;
  rep->newton_iterations = fs->newton_step;
  rep->linear_iterations = fs->linear_step;
  rep->seconds           = fs->seconds_step;
  rep->velocity_error_rel = rep->wss_error_rel = rep->wss_error_rms_rel = rep->pressure_gradient_error_rel = -1;
  rep->wall_force_error_rel = -1;
  rep->uniform_deviation_rel = rep->uniform_pressure_deviation_rel = -1;
  {
    PetscReal m = 0;
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal e = 0;
      for (PetscInt d = 0; d < 3; d++) e += PetscSqr(fs->Xn1[3 * v + d] - fs->X0[3 * v + d]);
      m = PetscMax(m, e);
    }
    m = PetscSqrtReal(m);
    PetscCall(MPIU_Allreduce(&m, &rep->max_mesh_displacement, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  }
  PetscCall(FluidMeshVolume(fs, fs->Xn1, &rep->volume));
  if (fs->verify == FLUID_VERIFY_PIPE) PetscCall(FluidVerifyPipe(fs, rep));
  if (fs->verify == FLUID_VERIFY_UNIFORM) PetscCall(FluidVerifyUniform(fs, rep));
  PetscFunctionReturn(PETSC_SUCCESS);
}
