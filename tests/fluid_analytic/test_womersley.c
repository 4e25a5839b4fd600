/* Womersley flow (fluid/womersley.c), REFERENCES.md "Womersley flow in a rigid straight pipe":
 * the formulas there (Womersley 1955; the seed's eq. 16) are checked through what they must satisfy,
 * not by re-evaluating them:
 *   - the profile carries the flow rate: 2 pi int_0^R u r dr = Q(t) (Gauss-Legendre quadrature);
 *   - no slip, u(R, t) = 0;
 *   - tau_w = -mu du/dr(R) (one-sided finite differences of u);
 *   - the axial momentum equation rho du/dt = -dp/dz + mu (u_rr + u_r / r) (finite differences);
 *   - the Poiseuille limit as alpha -> 0 (REFERENCES.md "Poiseuille"), at the rate alpha^2;
 *   - the seed-case figures REFERENCES.md quotes (alpha_1 = 2.57, mean velocity 0.318 m/s, Re 318,
 *     Poiseuille WSS 2.55 Pa).
 * Option: -data <ica-flow-fourier.txt>. */
#include "testutil.h"
#include "womersley.h"

/* Composite Gauss-Legendre on [0, R] for 2 pi int u r dr, with panels graded towards the wall
 * (the Stokes layer is R sqrt(2) / alpha thick): panel ends s_j = 1 - (1 - j/P)^grade. */
#define NGAUSS 24
static PetscErrorCode FlowIntegral(const FsiWomersley *wom, PetscInt npanel, PetscReal grade, PetscInt nt,
                                   const PetscReal t[], PetscReal q[])
{
  double x[NGAUSS], wt[NGAUSS];
  PetscComplex *uhat;

  PetscFunctionBeginUser;
  TestGaussLegendre(NGAUSS, x, wt);
  PetscCall(PetscMalloc1(wom->nmodes + 1, &uhat));
  for (PetscInt k = 0; k < nt; k++) q[k] = 0;
  for (PetscInt j = 0; j < npanel; j++) {
    PetscReal a = 1 - PetscPowReal(1 - (PetscReal)j / npanel, grade),
              b = 1 - PetscPowReal(1 - (PetscReal)(j + 1) / npanel, grade);
    for (int g = 0; g < NGAUSS; g++) {
      PetscReal s = 0.5 * (a + b) + 0.5 * (b - a) * x[g], r = s * wom->radius,
                weight = 0.5 * (b - a) * wt[g] * wom->radius;
      PetscCall(FsiWomersleyProfile(wom, r, uhat));
      for (PetscInt k = 0; k < nt; k++) {
        PetscReal u;
        PetscCall(FsiWomersleyProfileEval(wom, uhat, t[k], &u));
        q[k] += 2 * PETSC_PI * u * r * weight;
      }
    }
  }
  PetscCall(PetscFree(uhat));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* tau_w against -mu du/dr(R) by the 7-point one-sided difference (error ~ h^6 |u^(7)| / 7), and the
 * momentum balance at interior radii by 4th-order central differences in r and t. Returns both
 * residuals relative to the size of the terms, maximised over a few times. */
static PetscErrorCode DerivativeChecks(const FsiWomersley *wom, PetscReal h_wall, PetscReal h_r, PetscReal h_t,
                                       PetscReal *err_wss, PetscReal *err_momentum)
{
  const PetscReal c[7] = {-49.0 / 20, 6.0, -15.0 / 2, 20.0 / 3, -15.0 / 4, 6.0 / 5, -1.0 / 6};
  const PetscReal R = wom->radius, s_probe[4] = {0.3, 0.7, 0.9, 0.97};
  PetscReal tau_scale = 0, mom_scale = 0, e_wss = 0, e_mom = 0;

  PetscFunctionBeginUser;
  for (int it = 0; it < 12; it++) {
    PetscReal t = wom->period * it / 12, tau, dudr = 0, dpdz;
    for (int k = 0; k < 7; k++) {
      PetscReal u;
      PetscCall(FsiWomersleyVelocity(wom, R - k * h_wall, t, &u));
      dudr -= c[k] * u / h_wall; /* points at R - k h: d/dr = -d/d(kh) */
    }
    PetscCall(FsiWomersleyWallShearStress(wom, t, &tau));
    tau_scale = PetscMax(tau_scale, PetscAbsReal(tau));
    e_wss     = PetscMax(e_wss, PetscAbsReal(tau + wom->mu * dudr));

    PetscCall(FsiWomersleyPressureGradient(wom, t, &dpdz));
    for (int ip = 0; ip < 4; ip++) {
      PetscReal r = s_probe[ip] * R, u[5], ut[5], u_r, u_rr, u_t;
      for (int k = -2; k <= 2; k++) {
        PetscCall(FsiWomersleyVelocity(wom, r + k * h_r, t, &u[k + 2]));
        PetscCall(FsiWomersleyVelocity(wom, r, t + k * h_t, &ut[k + 2]));
      }
      u_r       = (u[0] - 8 * u[1] + 8 * u[3] - u[4]) / (12 * h_r);
      u_rr      = (-u[0] + 16 * u[1] - 30 * u[2] + 16 * u[3] - u[4]) / (12 * h_r * h_r);
      u_t       = (ut[0] - 8 * ut[1] + 8 * ut[3] - ut[4]) / (12 * h_t);
      mom_scale = PetscMax(mom_scale, PetscMax(PetscAbsReal(wom->rho * u_t), PetscAbsReal(dpdz)));
      e_mom     = PetscMax(e_mom, PetscAbsReal(wom->rho * u_t + dpdz - wom->mu * (u_rr + u_r / r)));
    }
  }
  *err_wss      = e_wss / tau_scale;
  *err_momentum = e_mom / mom_scale;
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  TestTally tally               = {0, 0};
  TestErrorCapture cap          = {{0}, 0};
  char data[PETSC_MAX_PATH_LEN] = "ica-flow-fourier.txt";
  FsiWaveform wave;
  FsiWomersley wom;
  const PetscReal R = 2e-3, nu = 4.0e-6, rho = 1000, q_mean = 4e-6; /* seed 3.3; 4 mL/s */
  const PetscInt nt = 7;
  PetscReal t[7], qnum[7];
  PetscErrorCode ierr;

  PetscCall(PetscInitialize(&argc, &argv, NULL, "Womersley flow: consistency and limits"));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-data", data, sizeof(data), NULL));
  PetscCall(FsiWaveformLoad(PETSC_COMM_WORLD, data, 20, 0, &wave));
  for (PetscInt k = 0; k < nt; k++)
    t[k] = wave.period * (0.03 + 0.14 * k); /* spread over the cycle, peak systole near 0.11 T */

  /* 1. The seed case. */
  PetscCall(FsiWomersleySetUp(&wave, q_mean, R, nu, rho, &wom));
  {
    PetscReal umean = q_mean / (PETSC_PI * R * R), tau_p = 4 * rho * nu * q_mean / (PETSC_PI * R * R * R), tau_mean = 0,
              tau_max = -1e300, t_max = 0, uc_max = -1e300;
    PetscCall(PetscPrintf(
        PETSC_COMM_WORLD,
        "     seed case: alpha_1 = %.4f, alpha_20 = %.3f, mean velocity %.4f m/s, Re %.1f, Poiseuille WSS %.4f Pa\n",
        (double)wom.alpha[1], (double)wom.alpha[20], (double)umean, (double)(umean * 2 * R / nu), (double)tau_p));
    /* REFERENCES.md gives these to 3 significant digits */
    TestCheckLE(&tally, "alpha_1 = 2.57", PetscAbsReal(wom.alpha[1] - 2.57), 0.005);
    TestCheckLE(&tally, "mean velocity 0.318 m/s", PetscAbsReal(umean - 0.318), 0.0005);
    TestCheckLE(&tally, "Reynolds number 318", PetscAbsReal(umean * 2 * R / nu - 318), 0.5);
    TestCheckLE(&tally, "Poiseuille WSS 2.55 Pa", PetscAbsReal(tau_p - 2.55), 0.005);
    for (int i = 0; i < 951; i++) {
      PetscReal ti = wave.period * i / 951, tau, uc;
      PetscCall(FsiWomersleyWallShearStress(&wom, ti, &tau));
      PetscCall(FsiWomersleyCentrelineVelocity(&wom, ti, &uc));
      tau_mean += tau / 951;
      if (tau > tau_max) tau_max = tau, t_max = ti;
      uc_max = PetscMax(uc_max, uc);
    }
    PetscCall(PetscPrintf(
        PETSC_COMM_WORLD,
        "     seed case over a cycle: WSS mean %.4f Pa, max %.4f Pa at t = %.3f s; centreline velocity max %.4f m/s\n",
        (double)tau_mean, (double)tau_max, (double)t_max, (double)uc_max));
    TestCheckLE(&tally, "cycle-mean WSS = Poiseuille WSS of Q_mean (relative)", PetscAbsReal(tau_mean - tau_p) / tau_p,
                1e-13);
  }
  {
    PetscReal err = 0, err_wave = 0, err_slip = 0, err_centre = 0;
    PetscCall(FlowIntegral(&wom, 8, 1.0, nt, t, qnum));
    for (PetscInt k = 0; k < nt; k++) {
      PetscReal qex, q, u_wall, u0, uc;
      PetscCall(FsiWomersleyFlowRate(&wom, t[k], &qex));
      PetscCall(FsiWaveformEval(&wave, t[k], &q));
      err      = PetscMax(err, PetscAbsReal(qnum[k] - qex) / PetscAbsReal(qex));
      err_wave = PetscMax(err_wave, PetscAbsReal(qex - q_mean * q) / PetscAbsReal(qex));
      PetscCall(FsiWomersleyVelocity(&wom, R, t[k], &u_wall));
      err_slip = PetscMax(err_slip, PetscAbsReal(u_wall) / (q_mean / (PETSC_PI * R * R)));
      PetscCall(FsiWomersleyVelocity(&wom, 0, t[k], &u0));
      PetscCall(FsiWomersleyCentrelineVelocity(&wom, t[k], &uc));
      err_centre = PetscMax(err_centre, PetscAbsReal(u0 - uc) / PetscAbsReal(uc));
    }
    /* 8 x 24 Gauss points integrate these entire profiles to round-off (1e-15); 1e-10 is the task's bar */
    TestCheckLE(&tally, "seed: 2 pi int u r dr = Q(t), 7 times (relative)", err, 1e-10);
    TestCheckLE(&tally, "seed: Q(t) = Q_mean q(t) of the waveform (relative)", err_wave, 1e-14);
    TestCheckLE(&tally, "seed: no slip, |u(R,t)| / mean velocity", err_slip, 1e-14);
    TestCheckLE(&tally, "seed: centreline velocity = u(0,t) (relative)", err_centre, 1e-14);
  }
  {
    PetscReal e_wss, e_mom;
    /* h = R/100: the profile varies on R/alpha_20 = R/11.5, (11.5/100)^6 ~ 2e-6 at most, in fact smaller */
    PetscCall(DerivativeChecks(&wom, R / 100, R / 200, wave.period / 4000, &e_wss, &e_mom));
    TestCheckLE(&tally, "seed: tau_w = -mu du/dr(R) by differences (relative)", e_wss, 1e-6);
    TestCheckLE(&tally, "seed: rho u_t + p_z - mu (u_rr + u_r/r) = 0 (relative)", e_mom, 1e-6);
  }

  /* 2. A wide pipe, R = 1 cm: alpha_1 = 12.9, alpha_20 = 57.5, |L_n| beyond 50; the Stokes layer is
   *    R/40 thick, hence graded panels and smaller steps. */
  PetscCall(FsiWomersleySetUp(&wave, q_mean, 10 * R / 2, nu, rho, &wom));
  {
    PetscReal err = 0, e_wss, e_mom;
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "     wide pipe: alpha_1 = %.3f, alpha_20 = %.3f\n", (double)wom.alpha[1],
                          (double)wom.alpha[20]));
    PetscCall(FlowIntegral(&wom, 16, 2.0, nt, t, qnum));
    for (PetscInt k = 0; k < nt; k++) {
      PetscReal qex;
      PetscCall(FsiWomersleyFlowRate(&wom, t[k], &qex));
      err = PetscMax(err, PetscAbsReal(qnum[k] - qex) / PetscAbsReal(qex));
    }
    TestCheckLE(&tally, "wide: 2 pi int u r dr = Q(t), 7 times (relative)", err, 1e-10);
    /* h_wall = R/2000 = Stokes layer / 50 */
    PetscCall(DerivativeChecks(&wom, wom.radius / 2000, wom.radius / 1000, wave.period / 8000, &e_wss, &e_mom));
    TestCheckLE(&tally, "wide: tau_w = -mu du/dr(R) by differences (relative)", e_wss, 1e-6);
    TestCheckLE(&tally, "wide: momentum balance (relative)", e_mom, 1e-5);
  }

  /* 3. The Poiseuille limit. One mode, q = 1 + 0.5 cos + 0.3 sin (|qhat_1| = 0.5831), period set for
   *    alpha = 1e-1 ... 1e-6. With eps = -L^2/4 = i alpha^2/4 the series give
   *      Phi(s)     = 2 (1 - s^2) + eps (1 - s^2)(3 s^2 - 1) / 6 + O(eps^2),
   *      L J1 / J2  = 4 (1 + eps/6 + O(eps^2)),     J0 / J2 = -(2/eps)(1 + 2 eps/3 + O(eps^2)),
   *    so the departures from quasi-steady Poiseuille are, at their maximum over r and t and in the
   *    units used below, c alpha^2 with c = 0.5831 / 24 / 3.6 (velocity, at r = 0, per 3.6 Q_mean/(pi R^2)),
   *    0.5831 / 24 (WSS) and 0.5831 / 6 (pressure gradient). Sampling 8 phases catches at least
   *    cos(pi/8) = 0.924 of a maximum: each measured error must lie in [0.92, 1.001] c alpha^2 (+-1e-14
   *    round-off). Down to alpha = 1e-6, where the textbook form [1 - J0(L s)/J0(L)] / [1 - 2 J1/(L J0)]
   *    would have lost all but ~4 digits to cancellation. */
  {
    const PetscReal a1[1] = {0.5}, b1[1] = {0.3}, qhat = PetscSqrtReal(0.34);
    const PetscReal c_u = qhat / 24 / 3.6, c_tau = qhat / 24, c_dp = qhat / 6;
    PetscReal dev_u = 0, dev_tau = 0, dev_dp = 0;
    for (int e = 1; e <= 6; e++) {
      PetscReal alpha = PetscPowReal(10.0, -e), a2 = alpha * alpha, period = 2 * PETSC_PI * R * R / (nu * a2), eu = 0,
                etau = 0, edp = 0;
      PetscReal umax      = 2 * q_mean * 1.8 / (PETSC_PI * R * R),
                tau_scale = 4 * rho * nu * q_mean / (PETSC_PI * R * R * R),
                dp_scale  = 8 * rho * nu * q_mean / (PETSC_PI * R * R * R * R);
      FsiWaveform w1;
      PetscCall(FsiWaveformSetCoefficients(1, a1, b1, period, &w1));
      PetscCall(FsiWomersleySetUp(&w1, q_mean, R, nu, rho, &wom));
      for (int it = 0; it < 8; it++) {
        PetscReal ti = period * it / 8, q, tau, dpdz;
        PetscCall(FsiWaveformEval(&w1, ti, &q));
        q *= q_mean;
        for (int ir = 0; ir <= 10; ir++) {
          PetscReal s = ir / 10.0, u;
          PetscCall(FsiWomersleyVelocity(&wom, s * R, ti, &u));
          eu = PetscMax(eu, PetscAbsReal(u - 2 * q / (PETSC_PI * R * R) * (1 - s * s)) / umax);
        }
        PetscCall(FsiWomersleyWallShearStress(&wom, ti, &tau));
        PetscCall(FsiWomersleyPressureGradient(&wom, ti, &dpdz));
        etau = PetscMax(etau, PetscAbsReal(tau - 4 * rho * nu * q / (PETSC_PI * R * R * R)) / tau_scale);
        edp  = PetscMax(edp, PetscAbsReal(dpdz + 8 * rho * nu * q / (PETSC_PI * R * R * R * R)) / dp_scale);
      }
      PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                            "     alpha = %.0e: |u - u_P| %.3e, |tau - tau_P| %.3e, |dp/dz - dp/dz_P| %.3e (relative; "
                            "/ (c alpha^2): %.3f %.3f %.3f)\n",
                            (double)alpha, (double)eu, (double)etau, (double)edp, (double)(eu / (c_u * a2)),
                            (double)(etau / (c_tau * a2)), (double)(edp / (c_dp * a2))));
      /* distance outside [0.92, 1.001] c alpha^2, widened by 1e-14, in units of c alpha^2 */
      dev_u   = PetscMax(dev_u, PetscMax(0.92 * c_u * a2 - 1e-14 - eu, eu - 1.001 * c_u * a2 - 1e-14) / (c_u * a2));
      dev_tau = PetscMax(dev_tau,
                         PetscMax(0.92 * c_tau * a2 - 1e-14 - etau, etau - 1.001 * c_tau * a2 - 1e-14) / (c_tau * a2));
      dev_dp =
          PetscMax(dev_dp, PetscMax(0.92 * c_dp * a2 - 1e-14 - edp, edp - 1.001 * c_dp * a2 - 1e-14) / (c_dp * a2));
    }
    TestCheckLE(&tally, "Poiseuille limit, velocity: error = c alpha^2 (outside band)", dev_u, 0);
    TestCheckLE(&tally, "  tau_w -> 4 mu Q/(pi R^3): error = c alpha^2 (outside band)", dev_tau, 0);
    TestCheckLE(&tally, "  dp/dz -> -8 mu Q/(pi R^4): error = c alpha^2 (outside band)", dev_dp, 0);
  }

  /* 4. Bad input. */
  PetscCall(PetscPushErrorHandler(TestCaptureErrorHandler, &cap));
  ierr = FsiWomersleySetUp(&wave, q_mean, -R, nu, rho, &wom);
  TestExpectError(&tally, &cap, ierr, "negative radius", "radius R = -0.002", NULL);
  ierr = FsiWomersleySetUp(&wave, q_mean, R, 0, rho, &wom);
  TestExpectError(&tally, &cap, ierr, "zero viscosity", "viscosity", NULL);
  PetscCall(PetscPopErrorHandler());
  PetscCall(FsiWomersleySetUp(&wave, q_mean, R, nu, rho, &wom));
  PetscCall(PetscPushErrorHandler(TestCaptureErrorHandler, &cap));
  {
    PetscReal u;
    ierr = FsiWomersleyVelocity(&wom, 1.01 * R, 0, &u);
    TestExpectError(&tally, &cap, ierr, "r outside the pipe", "outside the pipe", NULL);
  }
  PetscCall(PetscPopErrorHandler());

  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%d passed, %d failed\n", tally.npass, tally.nfail));
  PetscCall(PetscFinalize());
  return tally.nfail ? 1 : 0;
}
