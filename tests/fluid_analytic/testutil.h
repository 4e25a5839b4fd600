/* Small helpers shared by the fluid_analytic tests: pass/fail bookkeeping, capture of PETSc error
 * messages (to check that a bad input gives the right one-line message), Gauss-Legendre rules. */
#pragma once
#include <petscsys.h>
#include <stdio.h>
#include <string.h>

#if !defined(PETSC_SUCCESS)
#define PETSC_SUCCESS 0
#endif

typedef struct {
  int npass, nfail;
} TestTally;

/* Record one check: value <= tol passes. */
static inline void TestCheck(TestTally *tally, PetscBool ok, const char *what, double value, double tol)
{
  if (ok)
    tally->npass++;
  else
    tally->nfail++;
  PetscCallAbort(PETSC_COMM_SELF, PetscPrintf(PETSC_COMM_WORLD, "%s %-64s %.3e (tolerance %.1e)\n",
                                              ok ? "ok  " : "FAIL", what, value, tol));
}
static inline void TestCheckLE(TestTally *tally, const char *what, double value, double tol)
{
  TestCheck(tally, (value <= tol) ? PETSC_TRUE : PETSC_FALSE, what, value, tol); /* NaN fails */
}

/* The first message of the last error raised, captured by an error handler. */
typedef struct {
  char message[2048];
  int count;
} TestErrorCapture;

static inline PetscErrorCode TestCaptureErrorHandler(MPI_Comm comm, int line, const char *func, const char *file,
                                                     PetscErrorCode n, PetscErrorType p, const char *mess, void *ctx)
{
  TestErrorCapture *cap = (TestErrorCapture *)ctx;
  if (p == PETSC_ERROR_INITIAL) {
    snprintf(cap->message, sizeof(cap->message), "%s", mess ? mess : "");
    cap->count++;
  }
  return n;
}

/* After a call that must fail: it returned an error, and the message is one line that contains each
 * of the (up to two) needles. */
static inline void TestExpectError(TestTally *tally, TestErrorCapture *cap, PetscErrorCode ierr, const char *what,
                                   const char *needle1, const char *needle2)
{
  PetscBool ok = (ierr != 0) ? PETSC_TRUE : PETSC_FALSE;
  if (ok && needle1 && !strstr(cap->message, needle1)) ok = PETSC_FALSE;
  if (ok && needle2 && !strstr(cap->message, needle2)) ok = PETSC_FALSE;
  if (ok && strchr(cap->message, '\n')) ok = PETSC_FALSE;
  if (ok)
    tally->npass++;
  else
    tally->nfail++;
  PetscCallAbort(PETSC_COMM_SELF, PetscPrintf(PETSC_COMM_WORLD, "%s %-40s error %d: \"%s\"\n", ok ? "ok  " : "FAIL",
                                              what, (int)ierr, ierr ? cap->message : "(no error)"));
  cap->message[0] = 0;
}

/* Gauss-Legendre nodes and weights on [-1, 1], by Newton's method on P_n (n <= 200). */
static inline void TestGaussLegendre(int n, double x[], double w[])
{
  for (int i = 0; i < n; i++) {
    double z = cos(PETSC_PI * (i + 0.75) / (n + 0.5)), dp = 1;
    for (int it = 0; it < 100; it++) {
      double p0 = 1, p1 = z, dz;
      for (int k = 2; k <= n; k++) {
        double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
        p0        = p1;
        p1        = p2;
      }
      if (n == 1) p0 = 1, p1 = z;
      dp = n * (z * p1 - p0) / (z * z - 1);
      dz = p1 / dp;
      z -= dz;
      if (fabs(dz) < 1e-16) break;
    }
    {
      double p0 = 1, p1 = z;
      for (int k = 2; k <= n; k++) {
        double p2 = ((2.0 * k - 1) * z * p1 - (k - 1.0) * p0) / k;
        p0        = p1;
        p1        = p2;
      }
      dp = n * (z * p1 - p0) / (z * z - 1);
    }
    x[i] = z;
    w[i] = 2.0 / ((1 - z * z) * dp * dp);
  }
}
