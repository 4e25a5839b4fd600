/* Windkessel outlets (fluid/windkessel.c): RC (the seed's eq. 18) and RCR.
 *   - steady flow: p -> p_d + Q R (RC) and p_d + Q (R_p + R_d) (RCR), for both time schemes;
 *   - d p_{n+1} / d Q_{n+1} from the step equals a difference quotient (the model is linear);
 *   - sinusoidal flow: the periodic state matches the complex-impedance solution
 *     p = p_d + Re(Z(w) Qhat e^{i w t}), Z = R_p + R_d / (1 + i w R_d C), with observed order 2
 *     (trapezoidal) and 1 (backward Euler) as dt is halved;
 *   - the stiff limit dt >> R_d C: backward Euler approaches the steady pressure monotonically,
 *     trapezoidal with alternating sign (why it is not used there, windkessel.h);
 *   - bad parameters give one-line messages naming the outlet. */
#include "testutil.h"
#include "windkessel.h"

/* The RC and RCR parameters: a mean pressure near 100 mmHg at Q = 4 mL/s, time constant ~0.3 s. */
static PetscErrorCode MakeModel(FsiWindkesselType type, FsiWindkesselScheme scheme, PetscReal p_d, FsiWindkessel *wk)
{
  PetscFunctionBeginUser;
  if (type == FSI_WINDKESSEL_RC)
    PetscCall(FsiWindkesselSetUp(type, 0, 1.0e-10, 3.0e9, p_d, scheme, "test-rc", wk));
  else
    PetscCall(FsiWindkesselSetUp(type, 3.0e8, 1.0e-10, 2.7e9, p_d, scheme, "test-rcr", wk));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Max over the last of 40 periods of |p_n - p(t_n)|, relative to the pressure amplitude, with
 * nper steps per period of Q(t) = Q0 + Q1 sin(w t). */
static PetscErrorCode SinusoidError(const FsiWindkessel *wk, PetscInt nper, PetscReal *err)
{
  const PetscReal T = 1.0, w = 2 * PETSC_PI / T, Q0 = 4e-6, Q1 = 2e-6, dt = T / nper;
  const PetscComplex qhat = PetscCMPLX(0, -Q1); /* Q1 sin(w t) = Re(-i Q1 e^{i w t}) */
  PetscComplex z0, zw;
  FsiWindkesselState s;
  PetscReal e = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiWindkesselImpedance(wk, 0, &z0));
  PetscCall(FsiWindkesselImpedance(wk, w, &zw));
  PetscCall(FsiWindkesselStateSetSteady(wk, Q0, &s)); /* start-up transient decays as e^{-t/0.3 s} */
  for (PetscInt n = 1; n <= 40 * nper; n++) {
    PetscReal t = n * dt, p, pex;
    PetscCall(FsiWindkesselStep(wk, &s, Q0 + Q1 * PetscSinReal(w * t), dt, &p, NULL, &s));
    if (n > 39 * nper) {
      pex = wk->p_distal + PetscRealPartComplex(z0) * Q0 +
            PetscRealPartComplex(zw * qhat * PetscExpComplex(PetscCMPLX(0, w * t)));
      e = PetscMax(e, PetscAbsReal(p - pex));
    }
  }
  *err = e / (PetscAbsComplex(zw) * Q1);
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  TestTally tally      = {0, 0};
  TestErrorCapture cap = {{0}, 0};
  const char *tname[2] = {"RC", "RCR"}, *sname[2] = {"trapezoidal", "backward Euler"};
  FsiWindkessel wk;
  FsiWindkesselState s;
  PetscErrorCode ierr;
  char what[128];

  PetscCall(PetscInitialize(&argc, &argv, NULL, "Windkessel outlet models"));

  for (int type = 0; type < 2; type++) {
    for (int scheme = 0; scheme < 2; scheme++) {
      /* 1. Steady flow from rest, 60 time constants: the transient is e^{-60}; what remains is
       *    round-off, ~1e-15. With and without a distal pressure. */
      for (int withpd = 0; withpd < 2; withpd++) {
        const PetscReal Q = 4e-6, p_d = withpd ? 666.6 : 0.0, dt = 1e-3;
        PetscReal p = 0, pinf;
        PetscCall(MakeModel((FsiWindkesselType)type, (FsiWindkesselScheme)scheme, p_d, &wk));
        pinf = p_d + Q * (wk.r_proximal + wk.r_distal);
        PetscCall(FsiWindkesselStateSetPressure(&wk, Q, 0, &s));
        for (int n = 0; n < (int)(60 * wk.r_distal * wk.capacitance / dt); n++)
          PetscCall(FsiWindkesselStep(&wk, &s, Q, dt, &p, NULL, &s));
        PetscCall(PetscSNPrintf(what, sizeof(what), "%s %s: steady p -> %s%s (relative)", tname[type], sname[scheme],
                                withpd ? "p_d + " : "", type ? "Q (R_p + R_d)" : "Q R"));
        TestCheckLE(&tally, what, PetscAbsReal(p - pinf) / pinf, 1e-13);
      }
      /* 2. The derivative handed to the fluid's Newton iteration. */
      {
        const PetscReal Q = 4e-6, dq = 1e-9, dt = 1e-3;
        PetscReal p1, p2, dpdq;
        PetscCall(MakeModel((FsiWindkesselType)type, (FsiWindkesselScheme)scheme, 0, &wk));
        PetscCall(FsiWindkesselStateSetPressure(&wk, 3e-6, 1.2e4, &s));
        PetscCall(FsiWindkesselStep(&wk, &s, Q, dt, &p1, &dpdq, NULL));
        PetscCall(FsiWindkesselStep(&wk, &s, Q + dq, dt, &p2, NULL, NULL));
        PetscCall(PetscSNPrintf(what, sizeof(what), "%s %s: dp/dQ = difference quotient (relative)", tname[type],
                                sname[scheme]));
        /* linear: exact but for round-off in p ~ 1e4 Pa over dp ~ 3 Pa: ~1e-12 */
        TestCheckLE(&tally, what, PetscAbsReal((p2 - p1) / dq - dpdq) / dpdq, 1e-9);
      }
      /* 3. Sinusoidal flow: error against the impedance solution at 25 ... 800 steps per period. */
      {
        PetscReal err[6], order_min = 1e300, order_max = -1e300, expected = scheme == 0 ? 2.0 : 1.0;
        PetscCall(MakeModel((FsiWindkesselType)type, (FsiWindkesselScheme)scheme, 0, &wk));
        for (int k = 0; k < 6; k++) PetscCall(SinusoidError(&wk, 25 << k, &err[k]));
        PetscCall(PetscPrintf(PETSC_COMM_WORLD, "     %s %s, steps per period 25..800, relative error:", tname[type],
                              sname[scheme]));
        for (int k = 0; k < 6; k++) PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %.3e", (double)err[k]));
        PetscCall(PetscPrintf(PETSC_COMM_WORLD, "\n     observed orders:"));
        for (int k = 0; k < 5; k++) {
          PetscReal order = PetscLog2Real(err[k] / err[k + 1]);
          PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %.3f", (double)order));
          order_min = PetscMin(order_min, order);
          order_max = PetscMax(order_max, order);
        }
        PetscCall(PetscPrintf(PETSC_COMM_WORLD, "\n"));
        /* asymptotic orders: within 0.1 of the scheme's order on every halving from 25 steps */
        PetscCall(PetscSNPrintf(what, sizeof(what), "%s %s: observed order - %g", tname[type], sname[scheme],
                                (double)expected));
        TestCheckLE(&tally, what, PetscMax(PetscAbsReal(order_min - expected), PetscAbsReal(order_max - expected)),
                    0.1);
        PetscCall(
            PetscSNPrintf(what, sizeof(what), "%s %s: error at 800 steps per period", tname[type], sname[scheme]));
        /* trapezoidal: ~(w dt)^2 / 12 = 5e-6; backward Euler: ~w dt / 2 = 4e-3 */
        TestCheckLE(&tally, what, err[5], scheme == 0 ? 1e-5 : 5e-3);
      }
    }
  }

  /* 4. The stiff limit: dt = 10 R C, start-up from p = 0 under a steady flow. */
  {
    const PetscReal Q     = 4e-6;
    int flips[2]          = {0, 0};
    PetscBool monotone[2] = {PETSC_TRUE, PETSC_TRUE};
    for (int scheme = 0; scheme < 2; scheme++) {
      PetscReal p = 0, pinf, prev;
      PetscCall(MakeModel(FSI_WINDKESSEL_RC, (FsiWindkesselScheme)scheme, 0, &wk));
      pinf = Q * wk.r_distal;
      prev = -pinf; /* p - pinf at the start */
      PetscCall(FsiWindkesselStateSetPressure(&wk, Q, 0, &s));
      for (int n = 0; n < 10; n++) {
        PetscCall(FsiWindkesselStep(&wk, &s, Q, 10 * wk.r_distal * wk.capacitance, &p, NULL, &s));
        if ((p - pinf) * prev < 0) flips[scheme]++;
        if (PetscAbsReal(p - pinf) > PetscAbsReal(prev)) monotone[scheme] = PETSC_FALSE;
        prev = p - pinf;
      }
    }
    /* trapezoidal amplification (1 - 5)/(1 + 5) = -2/3: the error changes sign every step */
    TestCheckLE(&tally, "dt = 10 RC: trapezoidal error alternates (10 - sign changes)", 10.0 - flips[0], 0);
    TestCheckLE(&tally, "dt = 10 RC: backward Euler monotone (sign changes)", flips[1] + (monotone[1] ? 0.0 : 100.0),
                0);
  }

  /* 5. Bad parameters. */
  PetscCall(PetscPushErrorHandler(TestCaptureErrorHandler, &cap));
  ierr = FsiWindkesselSetUp(FSI_WINDKESSEL_RC, 0, -1e-10, 3e9, 0, FSI_WINDKESSEL_TRAPEZOIDAL, "-fluid_outlet1_", &wk);
  TestExpectError(&tally, &cap, ierr, "negative capacitance", "-fluid_outlet1_", "capacitance C = -1e-10");
  ierr = FsiWindkesselSetUp(FSI_WINDKESSEL_RCR, 1e8, 1e-10, 0, 0, FSI_WINDKESSEL_TRAPEZOIDAL, "-fluid_outlet2_", &wk);
  TestExpectError(&tally, &cap, ierr, "zero distal resistance", "-fluid_outlet2_", "distal resistance");
  ierr = FsiWindkesselSetUp(FSI_WINDKESSEL_RC, 1e8, 1e-10, 3e9, 0, FSI_WINDKESSEL_TRAPEZOIDAL, "-fluid_outlet3_", &wk);
  TestExpectError(&tally, &cap, ierr, "RC with a proximal resistance", "-fluid_outlet3_", "no proximal resistance");
  PetscCall(PetscPopErrorHandler());
  PetscCall(MakeModel(FSI_WINDKESSEL_RC, FSI_WINDKESSEL_TRAPEZOIDAL, 0, &wk));
  PetscCall(FsiWindkesselStateSetSteady(&wk, 1e-6, &s));
  PetscCall(PetscPushErrorHandler(TestCaptureErrorHandler, &cap));
  ierr = FsiWindkesselStep(&wk, &s, 1e-6, 0, NULL, NULL, NULL);
  TestExpectError(&tally, &cap, ierr, "zero time step", "test-rc", "dt = 0");
  PetscCall(PetscPopErrorHandler());

  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%d passed, %d failed\n", tally.npass, tally.nfail));
  PetscCall(PetscFinalize());
  return tally.nfail ? 1 : 0;
}
