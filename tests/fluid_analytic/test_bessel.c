/* Complex Bessel functions J0, J1, J2 (fluid/womersley.c) against independent computations:
 *   - the power series summed in __float128 (113-bit mantissa, eps 1.9e-34), written here separately;
 *   - glibc's real j0, j1, jn on the real axis;
 *   - tabulated Kelvin functions ber, bei (Abramowitz & Stegun table 9.12 values, rechecked below
 *     against the __float128 series of ber and bei themselves).
 * Errors are measured relative to the size of the functions, e^{|Im z|} / sqrt(max(1, |z|)), since
 * near a zero of J only an absolute accuracy means anything. */
#include "testutil.h"
#include "womersley.h"
#include <complex.h>
#include <quadmath.h>

/* J_n(z) = (z/2)^n sum_k (-z^2/4)^k / (k! (n+k)!), in quad precision. The largest term is ~e^{|z|},
 * the result ~e^{|Im z|}: the loss e^{|z| - |Im z|} stays below 1e20 for the points used here, so the
 * reference is good to < 1e-14 relative to the function's size. */
static __complex128 QuadBesselJ(int n, __complex128 z)
{
  __complex128 half = z / 2, w = -half * half, t = 1, s;
  __float128 tmax = 1;
  for (int k = 1; k <= n; k++) t /= k;
  s = t;
  for (int k = 1; k < 2000; k++) {
    t *= w / ((__float128)k * (k + n));
    s += t;
    if (cabsq(t) > tmax) tmax = cabsq(t);
    if (k > cabsq(half) && cabsq(t) < 1e-40Q * tmax) break;
  }
  for (int k = 0; k < n; k++) s *= half;
  return s;
}

/* ber(x) = sum_k (-1)^k (x/2)^{4k} / ((2k)!)^2, bei(x) = sum_k (-1)^k (x/2)^{4k+2} / ((2k+1)!)^2, real
 * quad-precision series (a different route from the complex one above). */
static void QuadKelvin(__float128 x, __float128 *ber, __float128 *bei)
{
  __float128 y = (x / 2) * (x / 2), tr = 1, ti = y, sr = 1, si = y;
  for (int k = 1; k < 400; k++) {
    tr *= -y * y / (((__float128)2 * k - 1) * (2 * k - 1) * (2 * k) * (2 * k));
    ti *= -y * y / (((__float128)2 * k) * (2 * k) * (2 * k + 1) * (2 * k + 1));
    sr += tr;
    si += ti;
    if (fabsq(tr) + fabsq(ti) < 1e-40Q * (1 + fabsq(sr) + fabsq(si))) break;
  }
  *ber = sr;
  *bei = si;
}

static double Envelope(PetscComplex z)
{
  double a = cabs(z);
  return exp(fabs(cimag(z))) / sqrt(a > 1 ? a : 1);
}

int main(int argc, char **argv)
{
  TestTally tally  = {0, 0};
  PetscComplex ray = PetscCMPLX(-PETSC_SQRT2 / 2, PETSC_SQRT2 / 2);

  PetscCall(PetscInitialize(&argc, &argv, NULL, "Complex Bessel functions against quad-precision series"));

  /* 1. Tabulated Kelvin functions. Reference values to 15 digits from mpmath 1.3 (ber, bei at 30
   *    digits), which agree with the quad series above to all 15. The values handed to us with the
   *    task, ber(1) = 0.98438178, bei(1) = 0.24956604, ber(5) = -6.23008250, bei(5) = 0.11603122,
   *    ber(10) = 138.8404659, bei(10) = 56.3704585, are right to their last digit at x = 1 and for
   *    ber(10); ber(5) and bei(10) are off by 2e-8 and 5e-8 (rounding of the last digit); bei(5) is
   *    wrong from its 5th digit on (the true value is 0.11603438155): we do not test against it. */
  {
    const double x[3]       = {1, 5, 10};
    const double ber_tab[3] = {0.984381781213087, -6.23008247866636, 138.840465941633};
    const double bei_tab[3] = {0.249566040036660, 0.116034381550200, 56.3704585539066};
    double err_tab = 0, err_quad = 0;
    for (int i = 0; i < 3; i++) {
      PetscReal ber, bei;
      __float128 qber, qbei;
      PetscCall(FsiKelvinBerBei(x[i], &ber, &bei));
      QuadKelvin(x[i], &qber, &qbei);
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "     x = %4.1f  ber %.13g (quad %.13g)  bei %.13g (quad %.13g)\n", x[i],
                            (double)ber, (double)qber, (double)bei, (double)qbei));
      /* relative to |ber| + |bei|, the size of J0 there */
      err_tab  = PetscMax(err_tab, PetscMax(fabs(ber - ber_tab[i]), fabs(bei - bei_tab[i])) /
                                       (fabs(ber_tab[i]) + fabs(bei_tab[i])));
      err_quad = PetscMax(err_quad, PetscMax(fabs(ber - (double)qber), fabs(bei - (double)qbei)) /
                                        (fabs((double)qber) + fabs((double)qbei)));
    }
    /* 15-digit table: 1e-14 leaves room for its rounding and for a few eps in ours. */
    TestCheckLE(&tally, "ber, bei at 1, 5, 10 vs table (relative)", err_tab, 1e-14);
    TestCheckLE(&tally, "ber, bei at 1, 5, 10 vs quad series (relative)", err_quad, 1e-14);
  }

  /* 2. The Womersley ray z = x e^{3 pi i/4}, 0 < x <= 100, densely (both sides of the switch between
   *    series and asymptotic expansion, near x = 19.4), J0, J1, J2 against the quad series. Tolerance:
   *    in double precision e^{+-iz} carries an absolute phase error ~|z| eps, so we allow
   *    4 eps max(1, |z|/4): 1e-15 below |z| = 4, 2.2e-15 at |z| = 10, 1.1e-14 at 50. */
  {
    double err[3] = {0, 0, 0}, err50 = 0;
    for (int i = 1; i <= 2000; i++) {
      double x = 0.05 * i, scale = 4 * PETSC_MACHINE_EPSILON * PetscMax(1.0, x / 4);
      PetscComplex z = x * ray, j[3];
      PetscCall(FsiBesselJ012(z, &j[0], &j[1], &j[2]));
      for (int n = 0; n < 3; n++) {
        double e = cabs(j[n] - (PetscComplex)QuadBesselJ(n, (__complex128)z)) / Envelope(z);
        err[n]   = PetscMax(err[n], e / scale);
        if (x <= 50) err50 = PetscMax(err50, e);
      }
    }
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "     ray: largest error for |z| <= 50: %.2e relative to the size of J\n",
                          err50));
    TestCheckLE(&tally, "J0 on the ray, |z| <= 100 (in units of 4 eps max(1,|z|/4))", err[0], 1.0);
    TestCheckLE(&tally, "J1 on the ray, |z| <= 100 (in units of 4 eps max(1,|z|/4))", err[1], 1.0);
    TestCheckLE(&tally, "J2 on the ray, |z| <= 100 (in units of 4 eps max(1,|z|/4))", err[2], 1.0);
    /* the range a Womersley inlet uses (alpha up to 50): 3e-15, about 14 eps */
    TestCheckLE(&tally, "J0..J2 on the ray, |z| <= 50, relative to the size of J", err50, 3e-15);
  }

  /* 3. All directions in the plane, |z| <= 50: arg z = k pi / 8, k = -8..8. */
  {
    double err_near_real = 0, err_other = 0;
    for (int k = -16; k <= 16; k += 2) {
      double arg = k * PETSC_PI / 16;
      for (int i = 1; i <= 250; i++) {
        double r            = 0.2 * i;
        PetscComplex z      = r * cexp(PetscCMPLX(0, arg)), j[3];
        PetscBool near_real = (fabs(sin(arg)) < 0.3) ? PETSC_TRUE : PETSC_FALSE;
        if (near_real && r > 45) continue; /* the quad reference itself degrades there (e^{45} eps_q = 7e-15) */
        PetscCall(FsiBesselJ012(z, &j[0], &j[1], &j[2]));
        for (int n = 0; n < 3; n++) {
          double e = cabs(j[n] - (PetscComplex)QuadBesselJ(n, (__complex128)z)) / Envelope(z);
          if (near_real)
            err_near_real = PetscMax(err_near_real, e);
          else
            err_other = PetscMax(err_other, e);
        }
      }
    }
    /* Near the real axis, around |z| ~ 15 the long double series loses e^{|z|} eps_ld and the Hankel
     * expansion's smallest term is e^{-2|z|}: both ~2e-13 where they cross (an upper estimate). */
    TestCheckLE(&tally, "J0..J2, |arg z| or |pi - arg z| < 0.3, |z| <= 45", err_near_real, 2e-13);
    /* elsewhere the phase error |z| eps dominates: 50 eps = 1.1e-14 at |z| = 50 */
    TestCheckLE(&tally, "J0..J2, other directions, |z| <= 50", err_other, 2e-14);
  }

  /* 4. Real axis against glibc (an implementation with nothing in common with ours), absolute. */
  {
    double err = 0;
    for (int i = 0; i <= 5000; i++) {
      double x = 0.01 * i;
      PetscComplex j[3];
      PetscCall(FsiBesselJ012(x, &j[0], &j[1], &j[2]));
      err = PetscMax(err, PetscMax(cabs(j[0] - j0(x)), PetscMax(cabs(j[1] - j1(x)), cabs(j[2] - jn(2, x)))));
    }
    TestCheckLE(&tally, "J0..J2 on [0, 50] vs glibc j0, j1, jn (absolute)", err,
                2e-14); /* glibc: a few ulp; ours: 1e-14 near 15 */
  }

  /* 5. Large arguments: the scaled functions stay finite and satisfy J0 + J2 = 2 J1 / z, and agree
   *    with the unscaled ones where those exist. */
  {
    double err = 0, err_scale = 0;
    for (int i = 1; i <= 100; i++) {
      PetscComplex z = (50.0 * i) * ray, j[3], u[3];
      PetscCall(FsiBesselJ012Scaled(z, &j[0], &j[1], &j[2]));
      err = PetscMax(err, cabs(j[0] + j[2] - 2.0 * j[1] / z) / PetscMax(cabs(j[0]), 1e-300));
      if (cimag(z) < 600) {
        PetscCall(FsiBesselJ012(z, &u[0], &u[1], &u[2]));
        err_scale = PetscMax(err_scale, cabs(u[0] * exp(-fabs(cimag(z))) - j[0]) / cabs(j[0]));
      }
    }
    /* J0 + J2 ~ J0/|z| cancels; each carries the phase error |z| eps: 4 |z| eps = 4.4e-12 at 5000 */
    TestCheckLE(&tally, "scaled J, |z| = 50..5000 on the ray: recurrence", err, 4.4e-12);
    TestCheckLE(&tally, "scaled vs unscaled J0", err_scale, 1e-14);
  }

  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%d passed, %d failed\n", tally.npass, tally.nfail));
  PetscCall(PetscFinalize());
  return tally.nfail ? 1 : 0;
}
