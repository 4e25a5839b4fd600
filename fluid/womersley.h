/* Womersley flow in a rigid straight pipe of radius R (Womersley 1955; the seed's equation 16), driven
 * by a flow rate Q(t) = Q_mean q(t) given as a Fourier series (waveform.h), and the complex Bessel
 * functions J0, J1, J2 it needs.
 *
 * With w = 2 pi / T, alpha_n = R sqrt(n w / nu), L_n = i^{3/2} alpha_n = e^{3 pi i / 4} alpha_n and
 * Qhat_n = Q_mean (a_n - i b_n) (so that Re(Qhat_n e^{i n w t}) = Q_mean (a_n cos + b_n sin)):
 *
 *   u(r,t)   = 2 Q_mean/(pi R^2) (1 - r^2/R^2) + sum_n Re{ Qhat_n/(pi R^2) Phi_n(r/R) e^{i n w t} },
 *   Phi_n(s) = [1 - J0(L_n s)/J0(L_n)] / [1 - 2 J1(L_n)/(L_n J0(L_n))] = [J0(L_n s) - J0(L_n)] / J2(L_n),
 *   tau_w(t) = -mu du/dr(R) = 4 mu Q_mean/(pi R^3) + sum_n Re{ mu Qhat_n/(pi R^3) L_n J1(L_n)/J2(L_n) e^{i n w t} },
 *   dp/dz(t) = -8 mu Q_mean/(pi R^4) + sum_n Re{ i n w rho Qhat_n J0(L_n)/(pi R^2 J2(L_n)) e^{i n w t} }.
 *
 * The second forms are the REFERENCES.md ones rewritten with J0(z) + J2(z) = 2 J1(z)/z, so that
 * 1 - 2 J1/(L J0) = -J2/J0: they do not cancel as alpha -> 0 (each mode then tends to Poiseuille,
 * Phi_n -> 2 (1 - s^2), L J1/J2 -> 4), and with exponentially scaled Bessel values they neither
 * overflow nor lose digits at large alpha.
 *
 * FsiWomersley is a plain context struct filled once by FsiWomersleySetUp(); the evaluation functions
 * are pointwise, not collective, and cheap: one J0 per mode for a velocity, none for the rest.
 */
#pragma once
#include <petscsys.h>
#include "waveform.h"

#if !defined(PETSC_HAVE_COMPLEX)
#error "womersley.h needs PETSc's C99 complex support (PetscComplex)"
#endif

/* ---------------------------------------------------------------- Bessel functions of complex argument
 * J_n(z), n = 0, 1, 2, for any complex z. Method: the power series summed in long double for moderate
 * |z|, the Hankel asymptotic expansion (summed to its smallest term) for large |z|, the switch made where
 * the estimated errors of the two cross (|z| ~ 19 on the Womersley ray arg z = 3 pi / 4, ~15 on the real
 * axis). Accuracy, relative to the size e^{|Im z|}/sqrt(2 pi |z|) of the functions (measured in
 * tests/fluid_analytic/test_bessel.c against a __float128 series): 1.2e-15 on the Womersley ray for
 * |z| <= 50, and about |z| eps beyond (the phase of e^{+-iz} in double); 1.6e-14 near the real axis,
 * worst for 12 < |z| < 18 (estimate <= 2e-13); 1.2e-15 elsewhere for |z| <= 50. Any output pointer
 * may be NULL. Not collective. */
PetscErrorCode FsiBesselJ012(PetscComplex z, PetscComplex *j0, PetscComplex *j1, PetscComplex *j2);
/* The same scaled by e^{-|Im z|}: finite for any z (J0 itself overflows for |Im z| > ~700). */
PetscErrorCode FsiBesselJ012Scaled(PetscComplex z, PetscComplex *j0, PetscComplex *j1, PetscComplex *j2);
/* Kelvin functions ber(x) + i bei(x) = J0(x e^{3 pi i / 4}), x >= 0. */
PetscErrorCode FsiKelvinBerBei(PetscReal x, PetscReal *ber, PetscReal *bei);

/* ---------------------------------------------------------------- Womersley flow */
typedef struct {
  PetscInt nmodes;
  PetscReal period, omega;                             /* T and w = 2 pi / T */
  PetscReal radius, nu, rho, mu;                       /* R, kinematic viscosity, density, mu = rho nu */
  PetscReal q_mean;                                    /* Q_mean in m^3/s */
  PetscReal alpha[FSI_WAVEFORM_MAX_MODES + 1];         /* alpha_n (alpha[0] = 0) */
  PetscComplex q_hat[FSI_WAVEFORM_MAX_MODES + 1];      /* Qhat_n; q_hat[0] = Q_mean */
  PetscComplex lambda[FSI_WAVEFORM_MAX_MODES + 1];     /* L_n */
  PetscBool series[FSI_WAVEFORM_MAX_MODES + 1];        /* L_n in the power-series range of the Bessel functions */
  PetscComplex j0_scaled[FSI_WAVEFORM_MAX_MODES + 1];  /* e^{-|Im L_n|} J0(L_n) */
  PetscComplex j2_scaled[FSI_WAVEFORM_MAX_MODES + 1];  /* e^{-|Im L_n|} J2(L_n) */
  PetscComplex wss_hat[FSI_WAVEFORM_MAX_MODES + 1];    /* complex amplitude of tau_w per mode, Pa */
  PetscComplex dpdz_hat[FSI_WAVEFORM_MAX_MODES + 1];   /* complex amplitude of dp/dz per mode, Pa/m */
  PetscComplex centre_hat[FSI_WAVEFORM_MAX_MODES + 1]; /* complex amplitude of u(0, t) per mode, m/s */
} FsiWomersley;

/* FsiWomersleySetUp - precompute the modes for a pipe of radius R (m), kinematic viscosity nu (m^2/s),
 * density rho (kg/m^3) and mean flow q_mean (m^3/s; any sign) with the waveform w. Not collective;
 * errors name the bad value. */
PetscErrorCode FsiWomersleySetUp(const FsiWaveform *w, PetscReal q_mean, PetscReal radius, PetscReal nu, PetscReal rho,
                                 FsiWomersley *wom);

/* Axial velocity u(r, t) in m/s, 0 <= r <= R (r up to R (1 + 1e-6) is taken as R: mesh round-off). */
PetscErrorCode FsiWomersleyVelocity(const FsiWomersley *wom, PetscReal r, PetscReal t, PetscReal *u);
/* The radial profile at r, once per node: uhat[0] the steady part, uhat[n] the complex amplitude of
 * mode n (array of nmodes + 1); then u(r, t) = FsiWomersleyProfileEval() at each t without Bessel calls. */
PetscErrorCode FsiWomersleyProfile(const FsiWomersley *wom, PetscReal r, PetscComplex uhat[]);
PetscErrorCode FsiWomersleyProfileEval(const FsiWomersley *wom, const PetscComplex uhat[], PetscReal t, PetscReal *u);
/* Wall shear stress tau_w(t) = -mu du/dr at r = R, in Pa (positive for forward flow). */
PetscErrorCode FsiWomersleyWallShearStress(const FsiWomersley *wom, PetscReal t, PetscReal *tau_w);
/* Centreline velocity u(0, t), m/s. */
PetscErrorCode FsiWomersleyCentrelineVelocity(const FsiWomersley *wom, PetscReal t, PetscReal *u0);
/* Axial pressure gradient dp/dz(t), Pa/m (negative for a steady forward flow). */
PetscErrorCode FsiWomersleyPressureGradient(const FsiWomersley *wom, PetscReal t, PetscReal *dpdz);
/* The flow rate Q(t) = Q_mean q(t) that the profile carries, m^3/s. */
PetscErrorCode FsiWomersleyFlowRate(const FsiWomersley *wom, PetscReal t, PetscReal *q);
