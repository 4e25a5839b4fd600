/* Element kernels of the mesh motion; see mmelement.h. */
#include "mmelement.h"
#include <math.h>

/* DMPlex's hexahedron corners in closure order (fsimesh.h) */
static const PetscReal hex_corner[8][3] = {{-1, -1, -1}, {-1, 1, -1}, {1, 1, -1}, {1, -1, -1},
                                           {-1, -1, 1},  {1, -1, 1},  {1, 1, 1},  {-1, 1, 1}};

static PetscReal Det3(const PetscReal J[9])
{
  return J[0] * (J[4] * J[8] - J[5] * J[7]) - J[1] * (J[3] * J[8] - J[5] * J[6]) + J[2] * (J[3] * J[7] - J[4] * J[6]);
}

/* inverse of J (row-major), given its determinant */
static void Inv3(const PetscReal J[9], PetscReal det, PetscReal Ji[9])
{
  Ji[0] = (J[4] * J[8] - J[5] * J[7]) / det;
  Ji[1] = (J[2] * J[7] - J[1] * J[8]) / det;
  Ji[2] = (J[1] * J[5] - J[2] * J[4]) / det;
  Ji[3] = (J[5] * J[6] - J[3] * J[8]) / det;
  Ji[4] = (J[0] * J[8] - J[2] * J[6]) / det;
  Ji[5] = (J[2] * J[3] - J[0] * J[5]) / det;
  Ji[6] = (J[3] * J[7] - J[4] * J[6]) / det;
  Ji[7] = (J[1] * J[6] - J[0] * J[7]) / det;
  Ji[8] = (J[0] * J[4] - J[1] * J[3]) / det;
}

/* K += w (lambda g_a,i g_b,j + mu g_a,j g_b,i + mu delta_ij g_a.g_b), g the physical gradients */
static void AddPointStiffness(PetscInt nen, const PetscReal g[][3], PetscReal w, const MMElasticity *e, PetscReal K[])
{
  PetscInt n = 3 * nen;
  for (PetscInt a = 0; a < nen; a++)
    for (PetscInt b = 0; b < nen; b++) {
      PetscReal gg = g[a][0] * g[b][0] + g[a][1] * g[b][1] + g[a][2] * g[b][2];
      for (PetscInt i = 0; i < 3; i++)
        for (PetscInt j = 0; j < 3; j++)
          K[(3 * a + i) * n + 3 * b + j] +=
              w * (e->lambda * g[a][i] * g[b][j] + e->mu * g[a][j] * g[b][i] + (i == j ? e->mu * gg : 0));
    }
}

PetscInt MMElementStiffness(DMPolytopeType ct, const MMElasticity *e, const PetscReal x[], PetscReal K[])
{
  PetscReal J[9], Ji[9], det, g[8][3];

  if (ct == DM_POLYTOPE_TETRAHEDRON) {
    for (PetscInt k = 0; k < 16 * 9; k++) K[k] = 0;
    /* J[d][e] = d x_d / d xi_e, columns x_{e+1} - x_0 */
    for (PetscInt d = 0; d < 3; d++)
      for (PetscInt c = 0; c < 3; c++) J[d * 3 + c] = x[(c + 1) * 3 + d] - x[d];
    det = Det3(J);
    if (!(det < 0)) return -1; /* DMPlex's tetrahedra have det < 0 when valid (fsimesh.h) */
    Inv3(J, det, Ji);
    /* grad N_{c+1} = row c of J^-1, grad N_0 = -sum */
    for (PetscInt d = 0; d < 3; d++) g[0][d] = 0;
    for (PetscInt c = 0; c < 3; c++)
      for (PetscInt d = 0; d < 3; d++) {
        g[c + 1][d] = Ji[c * 3 + d];
        g[0][d] -= Ji[c * 3 + d];
      }
    det = -det;
    /* integrand (J0/J)^chi over the element of volume J/6 */
    AddPointStiffness(4, (const PetscReal(*)[3])g, PetscPowReal(e->J0 / det, e->chi) * det / 6.0, e, K);
    return 4;
  }
  if (ct == DM_POLYTOPE_HEXAHEDRON) {
    const PetscReal gp = 1.0 / PetscSqrtReal(3.0);
    for (PetscInt k = 0; k < 24 * 24; k++) K[k] = 0;
    for (PetscInt q = 0; q < 8; q++) {
      PetscReal xi[3], dN[8][3];
      for (PetscInt d = 0; d < 3; d++) xi[d] = gp * hex_corner[q][d];
      for (PetscInt k = 0; k < 9; k++) J[k] = 0;
      for (PetscInt a = 0; a < 8; a++) {
        for (PetscInt d = 0; d < 3; d++) {
          dN[a][d] = 0.125 * hex_corner[a][d];
          for (PetscInt c = 0; c < 3; c++)
            if (c != d) dN[a][d] *= 1 + hex_corner[a][c] * xi[c];
        }
        for (PetscInt d = 0; d < 3; d++)
          for (PetscInt c = 0; c < 3; c++) J[d * 3 + c] += x[a * 3 + d] * dN[a][c];
      }
      det = Det3(J);
      if (!(det > 0)) return -1;
      Inv3(J, det, Ji);
      /* g_a,d = sum_c dN_a/dxi_c dxi_c/dx_d = sum_c dN[a][c] Ji[c][d] */
      for (PetscInt a = 0; a < 8; a++)
        for (PetscInt d = 0; d < 3; d++)
          g[a][d] = dN[a][0] * Ji[0 * 3 + d] + dN[a][1] * Ji[1 * 3 + d] + dN[a][2] * Ji[2 * 3 + d];
      AddPointStiffness(8, (const PetscReal(*)[3])g, PetscPowReal(e->J0 / det, e->chi) * det, e,
                        K); /* Gauss weights 1 */
    }
    return 8;
  }
  return 0;
}

/* 3 det(A)^(2/3) / |A|_F^2 for the columns a0, a1, a2; negative (-1 - |.|) when det A <= 0 */
static PetscReal MeanRatio(const PetscReal A[9])
{
  PetscReal det = Det3(A), f = 0;
  for (PetscInt k = 0; k < 9; k++) f += A[k] * A[k];
  if (!(f > 0)) return -1;
  if (det <= 0) return det == 0 ? 0 : -3 * PetscPowReal(-det, 2.0 / 3.0) / f;
  return 3 * PetscPowReal(det, 2.0 / 3.0) / f;
}

PetscReal MMElementQuality(DMPolytopeType ct, const PetscReal x[])
{
  if (ct == DM_POLYTOPE_TETRAHEDRON) {
    PetscReal J[9], vol6, l2 = 0;
    for (PetscInt d = 0; d < 3; d++)
      for (PetscInt c = 0; c < 3; c++) J[d * 3 + c] = x[(c + 1) * 3 + d] - x[d];
    vol6 = -Det3(J); /* 6 V, positive when valid */
    for (PetscInt a = 0; a < 4; a++)
      for (PetscInt b = a + 1; b < 4; b++)
        for (PetscInt d = 0; d < 3; d++) l2 += (x[a * 3 + d] - x[b * 3 + d]) * (x[a * 3 + d] - x[b * 3 + d]);
    if (!(l2 > 0)) return -1;
    /* 12 (3V)^(2/3) / sum l^2 = 12 (vol6 / 2)^(2/3) / sum l^2 */
    return (vol6 >= 0 ? 12 : -12) * PetscPowReal(PetscAbsReal(vol6) / 2, 2.0 / 3.0) / l2;
  }
  if (ct == DM_POLYTOPE_HEXAHEDRON) {
    PetscReal qmin = PETSC_MAX_REAL;
    for (PetscInt i = 0; i < 8; i++) {
      PetscReal A[9];
      /* the neighbour along parent axis c differs from corner i in coordinate c only; the edge is
         signed so that the columns are d x / d xi_c */
      for (PetscInt j = 0; j < 8; j++) {
        PetscInt ndiff = 0, c = -1;
        for (PetscInt d = 0; d < 3; d++)
          if (hex_corner[j][d] != hex_corner[i][d]) {
            ndiff++;
            c = d;
          }
        if (ndiff != 1) continue;
        for (PetscInt d = 0; d < 3; d++)
          A[d * 3 + c] = (x[j * 3 + d] - x[i * 3 + d]) * (hex_corner[j][c] > hex_corner[i][c] ? 1 : -1);
      }
      qmin = PetscMin(qmin, MeanRatio(A));
    }
    return qmin;
  }
  return 0;
}
