/* The periodic pressure of Windkessel outlets in parallel, and their tuning (wknetwork.h). */
#include "wknetwork.h"

#define WK_RANGE_SAMPLES 4000

/* p(t) - p_d at the times t for a network given by its impedances zk[k], k = 0..nmodes. */
static PetscReal PressureAbove(const FsiWaveform *w, PetscReal q_mean, const PetscComplex zk[], PetscReal t)
{
  PetscReal s = PetscFmodReal(t, w->period) / w->period, theta, sum;
  if (s < 0) s += 1.0;
  theta = 2.0 * PETSC_PI * s;
  sum   = PetscRealPart(zk[0]);
  for (PetscInt k = 1; k <= w->nmodes; k++)
    sum += PetscRealPart(zk[k] * PetscCMPLX(w->a[k], -w->b[k]) * PetscCMPLX(PetscCosReal(k * theta), PetscSinReal(k * theta)));
  return q_mean * sum;
}

/* The network's impedance Z_eq at the waveform's harmonics, zk[k] = Z_eq(k w), k = 0..nmodes
   (1/Z_eq = sum of the outlets' 1/Z, windkessel.h's FsiWindkesselImpedance), after checking that the
   outlets share one distal pressure. */
static PetscErrorCode NetworkHarmonics(PetscInt n, const FsiWindkessel wk[], const FsiWaveform *w, PetscComplex zk[])
{
  PetscFunctionBeginUser;
  PetscCheck(n > 0 && wk && w, PETSC_COMM_SELF, PETSC_ERR_ARG_WRONG, "a Windkessel network needs at least one outlet and a waveform");
  for (PetscInt o = 1; o < n; o++)
    PetscCheck(wk[o].p_distal == wk[0].p_distal, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "Windkessel outlets %s and %s have different distal pressures (%g, %g Pa): the parallel network needs one",
               wk[0].name, wk[o].name, (double)wk[0].p_distal, (double)wk[o].p_distal);
  for (PetscInt k = 0; k <= w->nmodes; k++) {
    PetscComplex y = 0, z;
    for (PetscInt o = 0; o < n; o++) {
      PetscCall(FsiWindkesselImpedance(&wk[o], 2.0 * PETSC_PI * k / w->period, &z));
      y += 1.0 / z;
    }
    zk[k] = 1.0 / y;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWindkesselNetworkPressure(PetscInt n, const FsiWindkessel wk[], const FsiWaveform *w, PetscReal q_mean,
                                            PetscReal t, PetscReal *p)
{
  PetscComplex zk[FSI_WAVEFORM_MAX_MODES + 1];

  PetscFunctionBeginUser;
  PetscCall(NetworkHarmonics(n, wk, w, zk));
  *p = wk[0].p_distal + PressureAbove(w, q_mean, zk, t);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWindkesselNetworkOutletFlow(PetscInt n, const FsiWindkessel wk[], PetscInt o, const FsiWaveform *w, PetscReal q_mean,
                                              PetscReal t, PetscReal *q, PetscReal *initial_pressure)
{
  PetscComplex zk[FSI_WAVEFORM_MAX_MODES + 1], share[FSI_WAVEFORM_MAX_MODES + 1], zo;
  PetscReal    qo;

  PetscFunctionBeginUser;
  PetscCheck(o >= 0 && o < n, PETSC_COMM_SELF, PETSC_ERR_ARG_OUTOFRANGE, "outlet %" PetscInt_FMT " of a network of %" PetscInt_FMT, o, n);
  PetscCall(NetworkHarmonics(n, wk, w, zk));
  for (PetscInt k = 0; k <= w->nmodes; k++) { /* the outlet's share of harmonic k, Z_eq / Z_o */
    PetscCall(FsiWindkesselImpedance(&wk[o], 2.0 * PETSC_PI * k / w->period, &zo));
    share[k] = zk[k] / zo;
  }
  qo = PressureAbove(w, q_mean, share, t);
  if (q) *q = qo;
  if (initial_pressure) *initial_pressure = wk[0].p_distal + PressureAbove(w, q_mean, zk, t) - wk[o].r_proximal * qo;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Min and max of p - p_d over a period for the impedances zk, refined by a parabola through the
 * extreme sample and its neighbours. */
static void RangeAbove(const FsiWaveform *w, PetscReal q_mean, const PetscComplex zk[], PetscReal *pmin, PetscReal *tmin,
                       PetscReal *pmax, PetscReal *tmax)
{
  const PetscInt m = WK_RANGE_SAMPLES;
  const PetscReal h = w->period / m;
  PetscInt imin = 0, imax = 0;
  PetscReal vmin = PETSC_MAX_REAL, vmax = PETSC_MIN_REAL;

  for (PetscInt i = 0; i < m; i++) {
    PetscReal v = PressureAbove(w, q_mean, zk, i * h);
    if (v < vmin) vmin = v, imin = i;
    if (v > vmax) vmax = v, imax = i;
  }
  for (int e = 0; e < 2; e++) {
    PetscInt i = e ? imax : imin;
    PetscReal t0 = i * h, fm = PressureAbove(w, q_mean, zk, t0 - h), f0 = e ? vmax : vmin,
              fp = PressureAbove(w, q_mean, zk, t0 + h), den = fm - 2 * f0 + fp, dx = 0, f = f0;
    if (den != 0) {
      dx = 0.5 * (fm - fp) / den; /* the vertex of the parabola, in steps; |dx| <= 1/2 at an extreme sample */
      if (PetscAbsReal(dx) <= 1) f = f0 + 0.25 * (fp - fm) * dx;
      else dx = 0;
    }
    if (e) *pmax = f, *tmax = PetscFmodReal(t0 + dx * h + w->period, w->period);
    else *pmin = f, *tmin = PetscFmodReal(t0 + dx * h + w->period, w->period);
  }
}

PetscErrorCode FsiWindkesselNetworkRange(PetscInt n, const FsiWindkessel wk[], const FsiWaveform *w, PetscReal q_mean,
                                         PetscReal *pmin, PetscReal *tmin, PetscReal *pmax, PetscReal *tmax,
                                         PetscReal *pmean)
{
  PetscComplex zk[FSI_WAVEFORM_MAX_MODES + 1];
  PetscReal lo, hi, tlo, thi;

  PetscFunctionBeginUser;
  PetscCall(NetworkHarmonics(n, wk, w, zk));
  RangeAbove(w, q_mean, zk, &lo, &tlo, &hi, &thi);
  if (pmin) *pmin = wk[0].p_distal + lo;
  if (tmin) *tmin = tlo;
  if (pmax) *pmax = wk[0].p_distal + hi;
  if (tmax) *tmax = thi;
  if (pmean) *pmean = wk[0].p_distal + q_mean * PetscRealPart(zk[0]);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* max / min of p - p_d for R_eq = 1, proximal fraction beta and time constant tau; +inf when the
 * minimum is not positive. Also the maximum itself. */
static PetscReal TuneRatio(const FsiWaveform *w, PetscReal q_mean, PetscReal beta, PetscReal tau, PetscReal *fmax)
{
  PetscComplex zk[FSI_WAVEFORM_MAX_MODES + 1];
  PetscReal lo, hi, tlo, thi;

  for (PetscInt k = 0; k <= w->nmodes; k++) zk[k] = beta + (1 - beta) / PetscCMPLX(1.0, 2.0 * PETSC_PI * k / w->period * tau);
  RangeAbove(w, q_mean, zk, &lo, &tlo, &hi, &thi);
  *fmax = hi;
  return lo > 0 ? hi / lo : PETSC_INFINITY;
}

PetscErrorCode FsiWindkesselTune(const FsiWaveform *w, PetscReal q_mean, PetscReal beta, PetscReal p_d, PetscReal p_lo,
                                 PetscReal p_hi, PetscReal *r_eq, PetscReal *tau)
{
  PetscReal target, lo = 1e-4 * w->period, hi = 1e4 * w->period, rlo, rhi, fmax, t = 0, r;

  PetscFunctionBeginUser;
  PetscCheck(q_mean > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "Windkessel tuning needs a positive mean inflow (got %g m^3/s)", (double)q_mean);
  PetscCheck(beta >= 0 && beta < 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "Windkessel tuning: the proximal fraction R_p / (R_p + R_d) = %g must be in [0, 1)", (double)beta);
  PetscCheck(p_lo > p_d && p_hi > p_lo, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Windkessel tuning: the target %g to %g Pa must rise, above the distal pressure %g Pa", (double)p_lo, (double)p_hi, (double)p_d);
  target = (p_hi - p_d) / (p_lo - p_d);
  rlo    = TuneRatio(w, q_mean, beta, lo, &fmax);
  rhi    = TuneRatio(w, q_mean, beta, hi, &fmax);
  PetscCheck(target < rlo, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Windkessel tuning: the target's ratio (p_hi - p_d) / (p_lo - p_d) = %.4g is wider than this inflow can swing an outlet: at most %.4g (a pure resistance)",
             (double)target, (double)rlo);
  PetscCheck(target > rhi, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "Windkessel tuning: the target's ratio (p_hi - p_d) / (p_lo - p_d) = %.4g is narrower than the proximal resistance alone swings: at least %.4g (a smaller proximal fraction)",
             (double)target, (double)rhi);
  /* bisection in log tau: the ratio falls as tau grows */
  for (int it = 0; it < 200 && hi / lo > 1 + 1e-13; it++) {
    t = PetscSqrtReal(lo * hi);
    r = TuneRatio(w, q_mean, beta, t, &fmax);
    if (r > target) lo = t;
    else hi = t;
  }
  t = PetscSqrtReal(lo * hi);
  r = TuneRatio(w, q_mean, beta, t, &fmax);
  PetscCheck(PetscAbsReal(r / target - 1) < 1e-8, PETSC_COMM_SELF, PETSC_ERR_PLIB,
             "Windkessel tuning: the bisection ended at ratio %.10g for the target %.10g (a ratio not monotone in tau for this inflow)",
             (double)r, (double)target);
  *tau  = t;
  *r_eq = (p_hi - p_d) / fmax;
  PetscFunctionReturn(PETSC_SUCCESS);
}
