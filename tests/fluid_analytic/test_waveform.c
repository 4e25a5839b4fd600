/* The Fourier waveform reader and evaluator (fluid/waveform.c) on the shipped ICA waveform and on
 * deliberately broken files. Options: -data <ica-flow-fourier.txt> -tmpdir <dir for scratch files>. */
#include "testutil.h"
#include "waveform.h"
#include <petscviewer.h>

static PetscErrorCode WriteFile(const char dir[], const char name[], const char text[], char path[], size_t len)
{
  PetscMPIInt rank;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(path, len, "%s/%s", dir, name));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  if (rank == 0) { /* one writer, so that the test also runs on several ranks */
    FILE *fp = fopen(path, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", path);
    fputs(text, fp);
    fclose(fp);
  }
  PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Max and min of q over one period, sampled at n points (plus the time of each). */
static PetscErrorCode Extrema(const FsiWaveform *w, PetscInt n, PetscReal *qmax, PetscReal *tmax, PetscReal *qmin,
                              PetscReal *tmin)
{
  PetscFunctionBeginUser;
  *qmax = -1e300, *tmax = 0;
  *qmin = 1e300, *tmin = 0;
  for (PetscInt i = 0; i < n; i++) {
    PetscReal t = w->period * i / n, q;
    PetscCall(FsiWaveformEval(w, t, &q));
    if (q > *qmax) *qmax = q, *tmax = t;
    if (q < *qmin) *qmin = q, *tmin = t;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  TestTally tally               = {0, 0};
  TestErrorCapture cap          = {{0}, 0};
  char data[PETSC_MAX_PATH_LEN] = "ica-flow-fourier.txt", dir[PETSC_MAX_PATH_LEN] = ".", path[PETSC_MAX_PATH_LEN];
  FsiWaveform w, w5;
  PetscErrorCode ierr;

  PetscCall(PetscInitialize(&argc, &argv, NULL, "Fourier waveform reader"));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-data", data, sizeof(data), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-tmpdir", dir, sizeof(dir), NULL));

  /* 1. The shipped file: 20 modes, T = 0.951 s, and the figures its header states. */
  PetscCall(FsiWaveformLoad(PETSC_COMM_WORLD, data, PETSC_DETERMINE, 0, &w));
  PetscCall(FsiWaveformView(&w, PETSC_VIEWER_STDOUT_WORLD));
  TestCheckLE(&tally, "modes read from the ICA file (20)", (double)PetscAbsInt(w.nmodes - 20), 0);
  TestCheckLE(&tally, "period from its comment (0.951 s)", PetscAbsReal(w.period - 0.951), 1e-15);
  TestCheckLE(&tally, "a_1 = 0.048055, b_20 = 0.001234",
              PetscMax(PetscAbsReal(w.a[1] - 0.048055), PetscAbsReal(w.b[20] - 0.001234)), 0);
  {
    PetscReal qmax, tmax, qmin, tmin, mean = 0, q0, q1, dq, dq_fd, h = 1e-5;
    const PetscInt n = 9510; /* 0.1 ms sampling */
    PetscCall(Extrema(&w, n, &qmax, &tmax, &qmin, &tmin));
    /* The header gives 3 decimals for q and 4 for t: half a unit of each, plus the sampling step. */
    TestCheckLE(&tally, "peak q = 2.189 (header)", PetscAbsReal(qmax - 2.189), 5e-4);
    /* The 20-mode series peaks at t = 0.10817 s (q = 2.18934; found also by an independent evaluation
     * at 1 us steps), 0.3 ms before the header's 0.1085: the header's time is approximate (the peak is
     * flat: q(0.1085) is 5.5e-5 below the maximum). We check it to 0.5 ms. */
    TestCheckLE(&tally, "peak at t = 0.1085 s (header, approximate)", PetscAbsReal(tmax - 0.1085), 5e-4);
    TestCheckLE(&tally, "peak at t = 0.10817 s (independent evaluation)", PetscAbsReal(tmax - 0.10817), 1e-4);
    TestCheckLE(&tally, "minimum q = 0.403 (header)", PetscAbsReal(qmin - 0.403), 5e-4);
    TestCheckLE(&tally, "minimum at t = 0.938 s (header)", PetscAbsReal(tmin - 0.938), 5e-4 + 1e-4);
    /* The rectangle rule over a period is exact for trigonometric polynomials of degree < n. */
    for (PetscInt i = 0; i < n; i++) {
      PetscReal q;
      PetscCall(FsiWaveformEval(&w, w.period * i / n, &q));
      mean += q / n;
    }
    TestCheckLE(&tally, "mean of q over a period = 1", PetscAbsReal(mean - 1), 1e-14);
    /* Periodicity far from t = 0, and the derivative against a central difference (error h^2 q''' / 6
     * ~ 1e-10 * 1e5 with |q'''| <~ (2 pi 20 / T)^3 * sum |c_k| k^0 bounded by ~3e6: 1e-4 relative is safe;
     * in fact it is ~1e-8). */
    PetscCall(FsiWaveformEval(&w, 0.3, &q0));
    PetscCall(FsiWaveformEval(&w, 0.3 + 1000 * w.period, &q1));
    TestCheckLE(&tally, "q(t + 1000 T) = q(t)", PetscAbsReal(q1 - q0), 1e-12);
    PetscCall(FsiWaveformEvalDerivative(&w, 0.3, &dq));
    PetscCall(FsiWaveformEval(&w, 0.3 + h, &q1));
    PetscCall(FsiWaveformEval(&w, 0.3 - h, &q0));
    dq_fd = (q1 - q0) / (2 * h);
    TestCheckLE(&tally, "dq/dt vs central difference (relative)", PetscAbsReal(dq - dq_fd) / PetscAbsReal(dq), 1e-6);
  }
  /* Truncation errors the header states: 0.25 with 5 modes, 0.033 with 10, 0.007 with 15 (given to
   * 2 or 1 significant digits; we check to half a unit of the last). */
  {
    const PetscInt nm[3]   = {5, 10, 15};
    const PetscReal ref[3] = {0.25, 0.033, 0.007}, tol[3] = {0.005, 0.0005, 0.0005};
    for (int i = 0; i < 3; i++) {
      PetscReal err = 0;
      char what[64];
      PetscCall(FsiWaveformLoad(PETSC_COMM_WORLD, data, nm[i], 0, &w5));
      for (PetscInt s = 0; s < 9510; s++) {
        PetscReal t = w.period * s / 9510, q, qn;
        PetscCall(FsiWaveformEval(&w, t, &q));
        PetscCall(FsiWaveformEval(&w5, t, &qn));
        err = PetscMax(err, PetscAbsReal(q - qn));
      }
      PetscCall(
          PetscSNPrintf(what, sizeof(what), "max |q - q_%" PetscInt_FMT "| = %g (header)", nm[i], (double)ref[i]));
      TestCheckLE(&tally, what, PetscAbsReal(err - ref[i]), tol[i]);
    }
  }
  /* 0 modes: steady; a period given explicitly takes precedence. */
  PetscCall(FsiWaveformLoad(PETSC_COMM_WORLD, data, 0, 1.25, &w5));
  {
    PetscReal q;
    PetscCall(FsiWaveformEval(&w5, 0.1, &q));
    TestCheckLE(&tally, "0 modes: q = 1", PetscAbsReal(q - 1), 0);
    TestCheckLE(&tally, "period override 1.25 s", PetscAbsReal(w5.period - 1.25), 0);
  }

  /* 2. Other spellings a user may write: "period: 950 ms", commas, CRLF, inline comments, a "0 1 0" line. */
  PetscCall(WriteFile(
      dir, "wf-variants.txt",
      "# my waveform\r\n# cardiac period: 950 ms\r\n0, 1.0, 0.0\r\n1, 0.5, 0.25 # first\r\n\r\n2\t-0.1\t0.05\r\n", path,
      sizeof(path)));
  PetscCall(FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5));
  TestCheckLE(&tally, "'period: 950 ms', commas, CRLF: T = 0.95", PetscAbsReal(w5.period - 0.95), 1e-15);
  TestCheckLE(&tally, "  ... 2 modes, b_1 = 0.25, a_2 = -0.1",
              PetscAbsReal(w5.nmodes - 2.0) + PetscAbsReal(w5.b[1] - 0.25) + PetscAbsReal(w5.a[2] + 0.1), 0);

  /* 3. Bad input: each a one-line message naming the file (and the line). */
  PetscCall(PetscPushErrorHandler(TestCaptureErrorHandler, &cap));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, "/nonexistent/flow.txt", 20, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "missing file", "/nonexistent/flow.txt", "cannot open");
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, data, 25, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "more modes than the file has", data, "has 20 modes, 25 requested");
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, data, 20, -1, &w5);
  TestExpectError(&tally, &cap, ierr, "negative period given", data, "must be positive");
  PetscCall(WriteFile(dir, "wf-malformed.txt", "# Period T = 1 s\n1 0.1 0.2\n2 0.1 x0.2\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "malformed number", path, "line 3");
  PetscCall(WriteFile(dir, "wf-columns.txt", "# Period T = 1 s\n1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "two columns", path, "line 2");
  PetscCall(WriteFile(dir, "wf-order.txt", "# Period T = 1 s\n1 0.1 0.1\n3 0.1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "mode out of order", path, "line 3");
  PetscCall(WriteFile(dir, "wf-kfloat.txt", "# Period T = 1 s\n1.5 0.1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "non-integer k", path, "line 2");
  PetscCall(WriteFile(dir, "wf-zeroperiod.txt", "# header\n# Period T = 0 s\n1 0.1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "period 0 in the file", path, "line 2");
  PetscCall(WriteFile(dir, "wf-negperiod.txt", "# Period T = -0.9 s\n1 0.1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "negative period in the file", path, "line 1");
  PetscCall(WriteFile(dir, "wf-noperiod.txt", "# a periodic waveform\n1 0.1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "no period anywhere", path, "no period");
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0.8, &w5);
  TestCheckLE(&tally, "  ... but fine with the period given", ierr ? 1.0 : PetscAbsReal(w5.period - 0.8), 0);
  PetscCall(WriteFile(dir, "wf-conflict.txt", "# Period T = 1 s\n# period = 0.9 s\n1 0.1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "two different periods", path, "line 2");
  PetscCall(WriteFile(dir, "wf-mode0.txt", "# Period T = 1 s\n0 0.9 0\n1 0.1 0.1\n", path, sizeof(path)));
  ierr = FsiWaveformLoad(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &w5);
  TestExpectError(&tally, &cap, ierr, "mode 0 not normalised", path, "line 2");
  PetscCall(PetscPopErrorHandler());

  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%d passed, %d failed\n", tally.npass, tally.nfail));
  PetscCall(PetscFinalize());
  return tally.nfail ? 1 : 0;
}
