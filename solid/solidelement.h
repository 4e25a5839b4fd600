/* Pointwise and element kernels of the wall: pure loops over arrays, no PETSc calls.
 *
 * Total-Lagrangian St.Venant-Kirchhoff: E = (F^T F - I)/2, S = lambda tr(E) I + 2 mu E, first
 * Piola-Kirchhoff P = F S, internal force f_a = int P grad_X N_a dV, consistent tangent
 * dP/dF = delta_ik S_JL + lambda F_iJ F_kL + mu ((F F^T)_ik delta_JL + F_iL F_kJ).
 * Small-strain option: eps = sym(grad u), sigma = lambda tr(eps) I + 2 mu eps, constant tangent.
 *
 * Formulations (how nu -> 0.5 is kept from locking):
 *  - STANDARD: full integration (hexahedra 2x2x2 Gauss, tetrahedra 1 point). Locks at nu = 0.49.
 *  - SRI (hexahedra): selective reduced integration. The mu part of the energy is integrated with
 *    2x2x2 Gauss points, the lambda part (lambda/2 tr(E)^2) with the one centre point. For small
 *    strains this is the B-bar / mean-dilatation element of Hughes (1980); in the TL setting it is a
 *    split of the stored energy, so residual and tangent stay consistent and symmetric.
 *  - MIXED (tetrahedra): P1/P1 displacement-pressure with Brezzi-Pitkaranta stabilisation. Stored
 *    energy mu E:E + p tr(E) - p^2/(2 lambda) - (tau/2) |grad p|^2, tau = alpha h^2 / (2 mu); the
 *    pressure dof is scaled, p = pscale * q, so that the blocks of the saddle-point system have
 *    comparable size. At equilibrium p = lambda tr(E) up to the stabilisation (exactly where grad p = 0).
 *
 * Prestress (svk only; u0 != NULL): S = S0 + C:E with S0 = C:eps(u0), the small-strain stress of a
 * prestress displacement u0 (the wall's linear response to the load its reference configuration
 * carries, solid.c), each quadrature point's S0 with that point's part of the material (the mixed
 * form: 2 mu eps(u0) + p0 I). The element gives P = F S + (F - I) S0: the constant int S0 : grad dv
 * is left out, since it is balanced by the reference configuration's load, which the solid leaves
 * out of its load as well; what stays is the prestress's geometric stiffness, int grad du S0 . grad dv
 * (a tensioned wall resists bending and lateral motion).
 */
#pragma once
#include <petscsys.h>

#define SOLID_MAX_NEN 8
#define SOLID_MAX_EDOF 32 /* 8 nodes x 3, or 4 nodes x 4 */

typedef enum { SOLID_MODEL_SVK = 0, SOLID_MODEL_LINEAR } SolidModel;
typedef enum { SOLID_FORM_AUTO = 0, SOLID_FORM_STANDARD, SOLID_FORM_SRI, SOLID_FORM_MIXED } SolidFormulation;
extern const char *const SolidModelNames[];
extern const char *const SolidFormulationNames[];

typedef struct {
  SolidModel model;
  SolidFormulation form;
  PetscReal lambda, mu, rho;
  PetscReal stab_alpha; /* MIXED: tau = stab_alpha h^2 / (2 mu) */
  PetscReal pscale;     /* MIXED: pressure = pscale * dof */
} SolidElementCtx;

typedef struct {
  PetscReal energy;    /* stored energy of the element */
  PetscReal min_detF;  /* smallest det F over the quadrature points */
  PetscReal volume;    /* reference volume */
  PetscReal stress[6]; /* volume-averaged Cauchy stress xx yy zz xy yz xz */
} SolidElementInfo;

/* Displacement element (STANDARD or SRI), nen = 4 (tetrahedron) or 8 (hexahedron) in DMPlex closure
   order. X: reference coordinates (3 per node), u: displacement (3 per node), u0: the prestress
   displacement (NULL: none). R (3 nen) and K ((3 nen)^2, row-major) are overwritten when not NULL;
   info when not NULL (its stress includes the prestress). */
void SolidElementDisplacement(const SolidElementCtx *ctx, PetscInt nen, const PetscReal X[], const PetscReal u[],
                              const PetscReal u0[], PetscReal R[], PetscReal K[], SolidElementInfo *info);

/* Mixed tetrahedron: dofs per node (ux, uy, uz, q), uq0 the prestress's (NULL: none); R (16) and K (256). */
void SolidElementMixedTet(const SolidElementCtx *ctx, const PetscReal X[], const PetscReal uq[], const PetscReal uq0[],
                          PetscReal R[], PetscReal K[], SolidElementInfo *info);

/* Consistent mass matrix for one displacement component, nen x nen (the same for x, y, z). */
void SolidElementMass(PetscInt nen, PetscReal rho, const PetscReal X[], PetscReal Me[]);

/* Nodal forces of a pressure p on a face (3 or 4 vertices, quadrilateral in cyclic order) with
   coordinates x (reference for a dead load, current for a follower load), whose normal (right-hand
   rule over the vertex order) is multiplied by `sign`: f_a = -p int N_a n dA. Kf (when not NULL,
   (3 nv)^2 row-major) = d f / d x, the load stiffness of the follower pressure. */
void SolidFacePressure(PetscInt nv, const PetscReal x[], PetscReal p, PetscReal sign, PetscReal f[], PetscReal Kf[]);
/* Area vector (right-hand rule) and centroid of a face. */
void SolidFaceAreaVector(PetscInt nv, const PetscReal X[], PetscReal n[3], PetscReal centroid[3]);
