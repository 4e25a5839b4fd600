/* Verification figures of the solid's runnable cases, for summary.json.
 *
 * -solid_verify lame: Lame thick-walled cylinder, plane strain (REFERENCES.md, Lame section):
 *    u_r(a) = (1+nu)/E K ((1-2nu) a + b^2/a), K = p a^2/(b^2-a^2), with a, b from -solid_lame_radii a,b
 *    and p, the group and the material from the solid. Figures: ur_inner_m (mean over the nodes of
 *    the pressure group), ur_exact_m, displacement_error_rel (of the mean), displacement_error_rel_max
 *    (worst node).
 * -solid_verify bar: clamped-free bar in axial vibration from -solid_initial_displacement_sine A,L,d
 *    (nu = 0, so the 3D bar is exactly 1D): first frequency c/(4L), c = sqrt(E/rho). The free-end
 *    displacement's zero crossings give the period. Figures: frequency_hz, frequency_exact_hz,
 *    frequency_error_rel, energy_drift_rel (max |E(t)-E(0)|/E(0)), energy_ratio_per_period
 *    ((E_end/E_0)^(1/periods); 1 means no numerical damping).
 * Always: max_displacement_m (largest over the run).
 */
#pragma once
#include "solid.h"

typedef struct _p_FsiSolidVerify *FsiSolidVerify;

PetscErrorCode FsiSolidVerifyCreate(FsiSolid s, FsiSolidVerify *v);
/* After each accepted step (time = t_{n+1}). */
PetscErrorCode FsiSolidVerifyStep(FsiSolidVerify v, PetscInt step, PetscReal time);
/* Figures computed so far; borrowed arrays. */
PetscErrorCode FsiSolidVerifyGetFigures(FsiSolidVerify v, PetscInt *n, const char *const **keys,
                                        const PetscReal **values);
PetscErrorCode FsiSolidVerifyDestroy(FsiSolidVerify *v);
