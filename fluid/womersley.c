/* Womersley flow and complex Bessel functions J0, J1, J2. Formulas in womersley.h. */
#include "womersley.h"
#include <complex.h>
#include <float.h>

typedef long double _Complex LongComplex;

/* ------------------------------------------------------------------------------------------------ */
/* Bessel functions                                                                                  */
/* ------------------------------------------------------------------------------------------------ */

/* Which method is more accurate at z. The power series sum_k (-z^2/4)^k / (k! (n+k)!) has terms up to
 * ~e^{|z|}/sqrt(2 pi |z|) while the result is ~e^{|Im z|}/sqrt(2 pi |z|): it loses a factor
 * e^{|z| - |Im z|} of the long double epsilon. The Hankel expansion's smallest term, where we stop it,
 * is ~e^{-2|z|}. Take the asymptotic expansion where e^{-2|z|} < eps_ld e^{|z| - |Im z|}. */
static PetscBool BesselUseAsymptotic(PetscComplex z)
{
  const PetscReal log_eps_ld = -43.66; /* log(LDBL_EPSILON = 1.08e-19) on x86-64 */
  PetscReal a = PetscAbsComplex(z), y = PetscAbsReal(PetscImaginaryPartComplex(z));
  PetscReal log_eps = (LDBL_MANT_DIG >= 64) ? log_eps_ld : PetscLogReal(DBL_EPSILON);

  return (3.0 * a - y > -log_eps) ? PETSC_TRUE : PETSC_FALSE;
}

/* Power series of J0, J1, J2 in long double complex (unscaled). */
static void BesselSeries(PetscComplex z, PetscComplex j[3])
{
  const LongComplex zl = z, half = zl / 2, w = -half * half;
  LongComplex t0 = 1, t1 = 1, t2 = 0.5L, s0 = 1, s1 = 1, s2 = 0.5L;
  long double tmax = 1, khalf = cabsl(half);

  for (int k = 1; k < 1000; k++) {
    t0 *= w / ((long double)k * k);
    t1 *= w / ((long double)k * (k + 1));
    t2 *= w / ((long double)k * (k + 2));
    s0 += t0;
    s1 += t1;
    s2 += t2;
    if (cabsl(t0) > tmax) tmax = cabsl(t0);
    if (k > khalf && cabsl(t0) < 1e-3L * LDBL_EPSILON * tmax) break;
  }
  j[0] = (PetscComplex)s0;
  j[1] = (PetscComplex)(half * s1);
  j[2] = (PetscComplex)(half * half * s2);
}

/* Hankel asymptotic expansions, scaled by e^{-|Im z|}, for Re z >= 0:
 *   H^(1,2)_nu(z) ~ sqrt(2/(pi z)) e^{+-i chi} sum_k (+-i)^k a_k(nu) / z^k,  chi = z - nu pi/2 - pi/4,
 *   a_k(nu) = (mu - 1)(mu - 9)...(mu - (2k-1)^2) / (k! 8^k),  mu = 4 nu^2,   J_nu = (H^(1) + H^(2)) / 2. */
static void BesselAsymptoticScaled(PetscComplex z, PetscComplex j[3])
{
  const PetscReal y       = PetscAbsReal(PetscImaginaryPartComplex(z));
  const PetscComplex root = PetscSqrtComplex(2.0 / (PETSC_PI * z)), iu = PetscCMPLX(0, 1);

  for (int nu = 0; nu < 3; nu++) {
    const PetscReal mu = 4.0 * nu * nu;
    PetscComplex term = 1, sum_p = 1, sum_m = 1, ik = 1, chi, e_p, e_m;
    PetscReal last = 1;

    for (int k = 1; k < 200; k++) {
      PetscComplex next = term * (mu - (2.0 * k - 1) * (2.0 * k - 1)) / (8.0 * k * z);
      PetscReal size    = PetscAbsComplex(next);
      if (size > last) break; /* the series has started to diverge: stop at its smallest term */
      term = next;
      last = size;
      ik *= iu;
      sum_p += ik * term;
      sum_m += PetscConjComplex(ik) * term;
      if (size < 1e-18) break;
    }
    chi = z - (nu * 0.5 + 0.25) * PETSC_PI;
    /* e^{+-i chi - |Im z|}: the exponent's real part is <= 0, so neither overflows. */
    e_p   = PetscExpComplex(iu * chi - y);
    e_m   = PetscExpComplex(-iu * chi - y);
    j[nu] = 0.5 * root * (e_p * sum_p + e_m * sum_m);
  }
}

static void BesselJ012Scaled(PetscComplex z, PetscComplex j[3])
{
  if (BesselUseAsymptotic(z)) {
    /* Reduce to Re z >= 0, where the expansions are most accurate: J_n(-z) = (-1)^n J_n(z). */
    if (PetscRealPartComplex(z) < 0) {
      BesselAsymptoticScaled(-z, j);
      j[1] = -j[1];
    } else
      BesselAsymptoticScaled(z, j);
  } else {
    PetscReal scale = PetscExpReal(-PetscAbsReal(PetscImaginaryPartComplex(z)));
    BesselSeries(z, j);
    for (int n = 0; n < 3; n++) j[n] *= scale;
  }
}

PetscErrorCode FsiBesselJ012Scaled(PetscComplex z, PetscComplex *j0, PetscComplex *j1, PetscComplex *j2)
{
  PetscComplex j[3];

  PetscFunctionBeginUser;
  PetscCheck(!PetscIsInfOrNanReal(PetscRealPartComplex(z)) && !PetscIsInfOrNanReal(PetscImaginaryPartComplex(z)),
             PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Bessel J: argument %g%+gi is not finite",
             (double)PetscRealPartComplex(z), (double)PetscImaginaryPartComplex(z));
  BesselJ012Scaled(z, j);
  if (j0) *j0 = j[0];
  if (j1) *j1 = j[1];
  if (j2) *j2 = j[2];
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiBesselJ012(PetscComplex z, PetscComplex *j0, PetscComplex *j1, PetscComplex *j2)
{
  PetscComplex j[3];
  PetscReal y = PetscAbsReal(PetscImaginaryPartComplex(z)), scale;

  PetscFunctionBeginUser;
  PetscCheck(y < 700, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "Bessel J: |Im z| = %g overflows; use FsiBesselJ012Scaled()", (double)y);
  PetscCall(FsiBesselJ012Scaled(z, &j[0], &j[1], &j[2]));
  scale = PetscExpReal(y);
  if (j0) *j0 = scale * j[0];
  if (j1) *j1 = scale * j[1];
  if (j2) *j2 = scale * j[2];
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiKelvinBerBei(PetscReal x, PetscReal *ber, PetscReal *bei)
{
  PetscComplex j0;

  PetscFunctionBeginUser;
  PetscCheck(x >= 0, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "Kelvin ber/bei: argument x = %g must be >= 0",
             (double)x);
  PetscCall(FsiBesselJ012(x * PetscCMPLX(-PETSC_SQRT2 / 2, PETSC_SQRT2 / 2), &j0, NULL, NULL));
  if (ber) *ber = PetscRealPartComplex(j0);
  if (bei) *bei = PetscImaginaryPartComplex(j0);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------------------------------------ */
/* Womersley flow                                                                                    */
/* ------------------------------------------------------------------------------------------------ */

static void WomersleyShape(const FsiWomersley *wom, PetscInt n, PetscReal s, PetscComplex *phi);

PetscErrorCode FsiWomersleySetUp(const FsiWaveform *w, PetscReal q_mean, PetscReal radius, PetscReal nu, PetscReal rho,
                                 FsiWomersley *wom)
{
  const PetscComplex ray = PetscCMPLX(-PETSC_SQRT2 / 2, PETSC_SQRT2 / 2); /* i^{3/2} */
  PetscReal pr2;

  PetscFunctionBeginUser;
  PetscCheck(w, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null pointer w");
  PetscCheck(wom, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null pointer wom");
  PetscCheck(radius > 0 && !PetscIsInfOrNanReal(radius), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Womersley: radius R = %g must be positive", (double)radius);
  PetscCheck(nu > 0 && !PetscIsInfOrNanReal(nu), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Womersley: kinematic viscosity nu = %g must be positive", (double)nu);
  PetscCheck(rho > 0 && !PetscIsInfOrNanReal(rho), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Womersley: density rho = %g must be positive", (double)rho);
  PetscCheck(!PetscIsInfOrNanReal(q_mean), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Womersley: mean flow rate Q_mean = %g must be finite", (double)q_mean);
  PetscCheck(w->period > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "Womersley: waveform period T = %g must be positive",
             (double)w->period);
  PetscCheck(w->nmodes >= 0 && w->nmodes <= FSI_WAVEFORM_MAX_MODES, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Womersley: waveform has %" PetscInt_FMT " modes, expected 0 to %d", w->nmodes, FSI_WAVEFORM_MAX_MODES);

  PetscCall(PetscMemzero(wom, sizeof(*wom)));
  wom->nmodes = w->nmodes;
  wom->period = w->period;
  wom->omega  = 2.0 * PETSC_PI / w->period;
  wom->radius = radius;
  wom->nu     = nu;
  wom->rho    = rho;
  wom->mu     = rho * nu;
  wom->q_mean = q_mean;
  pr2         = PETSC_PI * radius * radius;

  wom->q_hat[0]      = q_mean;
  wom->wss_hat[0]    = 4.0 * wom->mu * q_mean / (pr2 * radius);
  wom->dpdz_hat[0]   = -8.0 * wom->mu * q_mean / (pr2 * radius * radius);
  wom->centre_hat[0] = 2.0 * q_mean / pr2;
  for (PetscInt n = 1; n <= w->nmodes; n++) {
    PetscComplex L, j0s, j1s, j2s, phi0;

    wom->alpha[n]  = radius * PetscSqrtReal(n * wom->omega / nu);
    wom->q_hat[n]  = q_mean * PetscCMPLX(w->a[n], -w->b[n]);
    L              = ray * wom->alpha[n];
    wom->lambda[n] = L;
    wom->series[n] = BesselUseAsymptotic(L) ? PETSC_FALSE : PETSC_TRUE;
    PetscCall(FsiBesselJ012Scaled(L, &j0s, &j1s, &j2s));
    PetscCheck(PetscAbsComplex(j2s) > 0, PETSC_COMM_SELF, PETSC_ERR_FP,
               "Womersley: J2(L_%" PetscInt_FMT ") = 0 (alpha = %g)", n, (double)wom->alpha[n]);
    wom->j0_scaled[n] = j0s;
    wom->j2_scaled[n] = j2s;
    /* The common scale e^{-|Im L|} cancels in J1/J2 and J0/J2. */
    wom->wss_hat[n]  = wom->mu * wom->q_hat[n] / (pr2 * radius) * L * j1s / j2s;
    wom->dpdz_hat[n] = PetscCMPLX(0, n * wom->omega * rho) * wom->q_hat[n] * j0s / (pr2 * j2s);
    WomersleyShape(wom, n, 0.0, &phi0); /* (1 - J0(L)) / J2(L) */
    wom->centre_hat[n] = wom->q_hat[n] / pr2 * phi0;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Phi_n(s) = (J0(L s) - J0(L)) / J2(L). For L in the series range, the difference is summed term by
 * term, sum_k w^k (s^{2k} - 1) / (k!)^2 with w = -L^2/4, so that nothing cancels as alpha -> 0; beyond,
 * with scaled values: (J0s(L s) e^{|Im L| (s - 1)} - J0s(L)) / J2s(L). */
static void WomersleyShape(const FsiWomersley *wom, PetscInt n, PetscReal s, PetscComplex *phi)
{
  const PetscComplex L = wom->lambda[n];

  if (wom->series[n]) {
    const LongComplex wl     = -(LongComplex)L * L / 4;
    const long double log_s2 = (s > 0) ? 2.0L * logl((long double)s) : 0;
    LongComplex t = 1, sum = 0;
    long double tmax = 1;
    PetscComplex j[3];

    for (int k = 1; k < 1000; k++) {
      long double factor = (s > 0) ? expm1l(k * log_s2) : -1.0L; /* s^{2k} - 1 */
      t *= wl / ((long double)k * k);
      sum += t * factor;
      if (cabsl(t) > tmax) tmax = cabsl(t);
      if (k > cabsl(L) / 2 && cabsl(t) < 1e-3L * LDBL_EPSILON * tmax) break;
    }
    BesselSeries(L, j);
    *phi = (PetscComplex)sum / j[2];
  } else {
    PetscComplex j[3];
    PetscReal y = PetscAbsReal(PetscImaginaryPartComplex(L));
    BesselJ012Scaled(L * s, j);
    *phi = (j[0] * PetscExpReal(y * (s - 1.0)) - wom->j0_scaled[n]) / wom->j2_scaled[n];
  }
}

/* e^{i theta}, theta = 2 pi frac(t / T): the phase of mode 1, reduced so that long runs keep accuracy. */
static inline PetscReal WomersleyPhase(const FsiWomersley *wom, PetscReal t)
{
  PetscReal f = PetscFmodReal(t, wom->period) / wom->period;
  if (f < 0) f += 1.0;
  return 2.0 * PETSC_PI * f;
}

/* sum_n Re(hat[n] e^{i n theta}) plus the real hat[0]. */
static inline PetscReal WomersleySum(PetscInt nmodes, const PetscComplex hat[], PetscReal theta)
{
  PetscReal sum = PetscRealPartComplex(hat[0]);
  for (PetscInt n = 1; n <= nmodes; n++)
    sum += PetscRealPartComplex(hat[n]) * PetscCosReal(n * theta) -
           PetscImaginaryPartComplex(hat[n]) * PetscSinReal(n * theta);
  return sum;
}

PetscErrorCode FsiWomersleyProfile(const FsiWomersley *wom, PetscReal r, PetscComplex uhat[])
{
  PetscReal s = r / wom->radius, pr2 = PETSC_PI * wom->radius * wom->radius;

  PetscFunctionBeginUser;
  PetscCheck(s >= 0 && s <= 1 + 1e-6, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE,
             "Womersley: radial position r = %g outside the pipe of radius R = %g", (double)r, (double)wom->radius);
  if (s > 1) s = 1;
  uhat[0] = 2.0 * wom->q_mean / pr2 * (1.0 - s * s);
  for (PetscInt n = 1; n <= wom->nmodes; n++) {
    PetscComplex phi;
    WomersleyShape(wom, n, s, &phi);
    uhat[n] = wom->q_hat[n] / pr2 * phi;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWomersleyProfileEval(const FsiWomersley *wom, const PetscComplex uhat[], PetscReal t, PetscReal *u)
{
  PetscFunctionBeginUser;
  *u = WomersleySum(wom->nmodes, uhat, WomersleyPhase(wom, t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWomersleyVelocity(const FsiWomersley *wom, PetscReal r, PetscReal t, PetscReal *u)
{
  PetscComplex uhat[FSI_WAVEFORM_MAX_MODES + 1];

  PetscFunctionBeginUser;
  PetscCall(FsiWomersleyProfile(wom, r, uhat));
  PetscCall(FsiWomersleyProfileEval(wom, uhat, t, u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWomersleyWallShearStress(const FsiWomersley *wom, PetscReal t, PetscReal *tau_w)
{
  PetscFunctionBeginUser;
  *tau_w = WomersleySum(wom->nmodes, wom->wss_hat, WomersleyPhase(wom, t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWomersleyCentrelineVelocity(const FsiWomersley *wom, PetscReal t, PetscReal *u0)
{
  PetscFunctionBeginUser;
  *u0 = WomersleySum(wom->nmodes, wom->centre_hat, WomersleyPhase(wom, t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWomersleyPressureGradient(const FsiWomersley *wom, PetscReal t, PetscReal *dpdz)
{
  PetscFunctionBeginUser;
  *dpdz = WomersleySum(wom->nmodes, wom->dpdz_hat, WomersleyPhase(wom, t));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWomersleyFlowRate(const FsiWomersley *wom, PetscReal t, PetscReal *q)
{
  PetscFunctionBeginUser;
  *q = WomersleySum(wom->nmodes, wom->q_hat, WomersleyPhase(wom, t));
  PetscFunctionReturn(PETSC_SUCCESS);
}
