/* Pointwise kernels of the mesh motion: element stiffness of linear elasticity with Jacobian-based
 * stiffening, and element quality. Pure functions on coordinate arrays (3 per vertex, DMPlex closure
 * order, see fsimesh.h): no PETSc objects, no options.
 *
 * Stiffening (Tezduyar's Jacobian-based stiffening, seed 2.3): the integrand of the elasticity form is
 * multiplied by (J_0/J)^chi, J the Jacobian determinant of the map from the parent element (the unit
 * tetrahedron: J = 6 x volume; the cube [-1,1]^3: J at each Gauss point). chi = 0 is plain elasticity;
 * chi = 1 makes the small elements (near the wall in an arterial mesh) stiffer, so that they move
 * nearly rigidly and the larger elements inside take up the deformation. J_0 only scales the matrix. */
#pragma once
#include <petscdmplex.h>

typedef struct {
  PetscReal lambda, mu; /* Lame coefficients of the pseudo-material */
  PetscReal chi, J0;    /* stiffening exponent and reference Jacobian */
} MMElasticity;

/* Element stiffness K[(3a+i)(3 nen) + 3b+j] of a tetrahedron (nen 4) or hexahedron (nen 8; 2x2x2 Gauss
   points). Returns the number of vertices, 0 for another cell type, or -1 if the cell is inverted or
   degenerate at a point where the stiffness is evaluated. */
PetscInt MMElementStiffness(DMPolytopeType ct, const MMElasticity *e, const PetscReal x[], PetscReal K[]);

/* The mean-ratio quality of a cell: 1 for the regular tetrahedron and the cube, tending to 0 as the
   cell degenerates, negative when inverted. Tetrahedron: 12 (3V)^(2/3) / (sum of squared edge
   lengths); hexahedron: the smallest over its 8 corners of 3 det(A)^(2/3) / |A|_F^2, A the three edges
   that leave the corner (the corner tetrahedra's mean ratio; det A < 0 counts as inverted). */
PetscReal MMElementQuality(DMPolytopeType ct, const PetscReal x[]);
