/* The Fourier waveform reader and evaluator (fluid/waveform.c) on the shipped ICA waveform and on
 * deliberately broken files, and the least-squares fit to sampled flows (FsiWaveformLoadSamples). Options: -data <ica-flow-fourier.txt> -tmpdir <dir for scratch files>. */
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

/* Write n samples (t_i, scale q(t_i)) of w to a file: t_i = (i + jitter sin(i)) T / n for i = 0..n-1
 * (plus t = T when close is true), comments declaring the period (if declare_period) and the unit, and a
 * column header. */
static PetscErrorCode WriteSamples(const char dir[], const char name[], const FsiWaveform *w, PetscInt n, PetscReal jitter,
                                   PetscBool close, PetscReal scale, const char unit[], PetscBool declare_period, char path[], size_t len)
{
  PetscMPIInt rank;

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(path, len, "%s/%s", dir, name));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  if (rank == 0) {
    FILE *fp = fopen(path, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", path);
    fprintf(fp, "# sampled flow\n");
    if (declare_period) fprintf(fp, "# Period T = %.17g s\n", (double)w->period);
    fprintf(fp, "# flow unit: %s\ntime,flow\n", unit);
    for (PetscInt i = 0; i < n + (close ? 1 : 0); i++) {
      PetscReal t = (i == n) ? w->period : (i + jitter * PetscSinReal((PetscReal)i)) * w->period / n, q;
      PetscCall(FsiWaveformEval(w, t, &q));
      fprintf(fp, "%.17g, %.17g\n", (double)t, (double)(scale * q));
    }
    fclose(fp);
  }
  PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* max_k max(|a_k - a'_k|, |b_k - b'_k|) over k = 1..max(N, N'), a missing mode counting as 0. */
static PetscReal CoefficientDistance(const FsiWaveform *u, const FsiWaveform *v)
{
  PetscReal d = 0;
  for (PetscInt k = 1; k <= PetscMax(u->nmodes, v->nmodes); k++) {
    PetscReal ua = k <= u->nmodes ? u->a[k] : 0, ub = k <= u->nmodes ? u->b[k] : 0;
    PetscReal va = k <= v->nmodes ? v->a[k] : 0, vb = k <= v->nmodes ? v->b[k] : 0;
    d = PetscMax(d, PetscMax(PetscAbsReal(ua - va), PetscAbsReal(ub - vb)));
  }
  return d;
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

  /* 4. Sampled flows (FsiWaveformLoadSamples): a least-squares Fourier fit. The samples are written
   * with 17 digits, so every recovery below is exact to round-off: on uniform samples the fit is the
   * truncated discrete Fourier transform, exact for a series of the modes fitted or fewer as long as no
   * mode aliases onto another (k +- j != 0 mod n); on jittered samples it is exact for such a series
   * whenever the samples determine it (the gap condition, waveform.h). 1e-11 allows the QR's
   * round-off, ~1e-15 times the condition number (near 1 for uniform, below 1e3 for the jitter). */
  {
    FsiWaveform ws, wx;
    FsiWaveformFit fit;

    /* 48 uniform frames of the ICA waveform at 4 mL/s (a PC-MRI-like cycle), in mL/s */
    PetscCall(WriteSamples(dir, "wf-samples48.csv", &w, 48, 0, PETSC_FALSE, 4.0, "mL/s", PETSC_TRUE, path, sizeof(path)));
    PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 20, 0, &ws, &fit));
    TestCheckLE(&tally, "48 uniform samples, 20 modes: the ICA coefficients", CoefficientDistance(&ws, &w), 1e-11);
    TestCheckLE(&tally, "  ... mean 4 mL/s read as 4e-6 m^3/s (relative)", PetscAbsReal(fit.q_mean / 4e-6 - 1), 1e-13);
    TestCheckLE(&tally, "  ... period from the file, 0.951 s", PetscAbsReal(ws.period - 0.951), 1e-15);
    TestCheckLE(&tally, "  ... the series through every sample (max deviation / mean)", fit.max_dev, 1e-12);
    TestCheckLE(&tally, "  ... 48 samples, at most 23 modes (every gap under T / (2 K))",
                (PetscReal)(PetscAbsInt(fit.nsamples - 48) + PetscAbsInt(fit.max_modes - 23)), 0);
    PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit));
    TestCheckLE(&tally, "  ... by default those 23 modes, 21-23 zero: the same series", (PetscReal)PetscAbsInt(ws.nmodes - 23) + CoefficientDistance(&ws, &w), 1e-11);
    /* the same frames closed by a last sample at t = T, in L/min: the same fit */
    PetscCall(WriteSamples(dir, "wf-samples49.csv", &w, 48, 0, PETSC_TRUE, 4.0 * 60e-3, "L/min", PETSC_TRUE, path, sizeof(path)));
    PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit));
    TestCheckLE(&tally, "closed cycle (a 49th sample at t = T), in L/min: the same 23 modes", (PetscReal)PetscAbsInt(ws.nmodes - 23) + CoefficientDistance(&ws, &w), 1e-11);
    TestCheckLE(&tally, "  ... mean 0.24 L/min = 4e-6 m^3/s (relative)", PetscAbsReal(fit.q_mean / 4e-6 - 1), 1e-13);
    /* jittered times, t_i = (i + 0.3 sin i) T / 97: the gaps are (1 + 0.6 sin(1/2) cos(i + 1/2)) T / 97,
     * the largest 1.2873 T / 97 (i = 56), so K < 97 / (2 1.2873) = 37.68: up to 37 modes */
    PetscCall(WriteSamples(dir, "wf-jitter.csv", &w, 97, 0.3, PETSC_FALSE, 5e-6, "m^3/s", PETSC_TRUE, path, sizeof(path)));
    PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 20, 0, &ws, &fit));
    TestCheckLE(&tally, "97 jittered samples, 20 modes: the ICA coefficients", CoefficientDistance(&ws, &w), 1e-11);
    TestCheckLE(&tally, "  ... mean 5e-6 m^3/s (relative)", PetscAbsReal(fit.q_mean / 5e-6 - 1), 1e-13);
    TestCheckLE(&tally, "  ... at most 37 modes (the gap condition on 97 jittered samples)",
                (PetscReal)PetscAbsInt(fit.max_modes - 37), 0);
    /* truncation: a 40-mode series (the ICA's 20 and 20 more of amplitude 0.02 / (k - 20)) on 128
     * uniform samples, fitted by 20 modes: exactly the first 20 (no aliasing: 40 + 20 < 128), and the
     * reported deviation is that of the 20 modes left out, evaluated here at the samples */
    {
      PetscReal a[40], b[40], dmax = 0;
      for (PetscInt k = 1; k <= 40; k++) {
        a[k - 1] = k <= 20 ? w.a[k] : 0.02 / (k - 20);
        b[k - 1] = k <= 20 ? w.b[k] : -0.01 / (k - 20);
      }
      PetscCall(FsiWaveformSetCoefficients(40, a, b, w.period, &wx));
      PetscCall(WriteSamples(dir, "wf-trunc.csv", &wx, 128, 0, PETSC_FALSE, 1.0, "mL/s", PETSC_TRUE, path, sizeof(path)));
      PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 20, 0, &ws, &fit));
      TestCheckLE(&tally, "40-mode series on 128 samples fitted by 20: its first 20 modes", CoefficientDistance(&ws, &w), 1e-12);
      for (PetscInt i = 0; i < 128; i++) {
        PetscReal t = i * w.period / 128, q40, q20;
        PetscCall(FsiWaveformEval(&wx, t, &q40));
        PetscCall(FsiWaveformEval(&w, t, &q20));
        dmax = PetscMax(dmax, PetscAbsReal(q40 - q20));
      }
      TestCheckLE(&tally, "  ... max deviation reported = modes 21-40 at the samples", PetscAbsReal(fit.max_dev - dmax), 1e-12);
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "     (that deviation: %.4f of the mean, RMS %.4f)\n", (double)fit.max_dev, (double)fit.rms_dev));
      TestCheckLE(&tally, "  ... and it is not trivial (> 0.05 of the mean)", fit.max_dev > 0.05 ? 0 : 1, 0);
    }
    /* a period given to a file without one: 0.96 s leaves a gap of 0.96 - 47 (0.951 / 48)
     * = 0.0288 s from the last sample to the next cycle's first, so K < 0.96 / (2 0.0288) = 16.7 */
    PetscCall(WriteSamples(dir, "wf-samples48-noperiod.csv", &w, 48, 0, PETSC_FALSE, 4.0, "mL/s", PETSC_FALSE, path, sizeof(path)));
    PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0.96, &ws, &fit));
    TestCheckLE(&tally, "period given (0.96 s), none in the file: T = 0.96, at most 16 modes (the closing gap)",
                PetscAbsReal(ws.period - 0.96) + PetscAbsInt(fit.max_modes - 16) + PetscAbsInt(ws.nmodes - 16), 0);

    /* a closing sample (t = T) is the first again and left out of the fit: on samples that a 3-mode
     * series does not pass through (the ICA's 20 modes), the fit with it equals the fit without */
    {
      FsiWaveform w3, w3c;
      PetscCall(WriteSamples(dir, "wf-open48.csv", &w, 48, 0, PETSC_FALSE, 4.0, "mL/s", PETSC_TRUE, path, sizeof(path)));
      PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 3, 0, &w3, &fit));
      PetscCall(WriteSamples(dir, "wf-closed48.csv", &w, 48, 0, PETSC_TRUE, 4.0, "mL/s", PETSC_TRUE, path, sizeof(path)));
      PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 3, 0, &w3c, &fit));
      TestCheckLE(&tally, "closing sample left out: 3 modes of 48 + 1 samples = of the 48", CoefficientDistance(&w3, &w3c), 1e-14);
      {
        PetscReal d3 = 0;
        for (PetscInt k = 1; k <= 3; k++) d3 = PetscMax(d3, PetscMax(PetscAbsReal(w3c.a[k] - w.a[k]), PetscAbsReal(w3c.b[k] - w.b[k])));
        TestCheckLE(&tally, "  ... 48 samples counted, the 3 modes the ICA's first 3 (uniform: the truncated DFT)", PetscAbsInt(fit.nsamples - 48) + d3, 1e-13);
      }
    }
    /* samples crowded into systole (every T/400 up to 0.3 s, T/40 after): each sample weighted by its
     * share of the cycle, the 5-mode fit's mean approximates the curve's, 1 (the L2 projection keeps
     * the mean exactly), as a quadrature of the curve would: measured 2.0e-4 */
    {
      PetscMPIInt rank;
      FsiWaveform w5c;
      PetscCall(PetscSNPrintf(path, sizeof(path), "%s/wf-crowded.csv", dir));
      PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
      if (rank == 0) {
        FILE *fp = fopen(path, "w");
        PetscReal tt = 0;
        PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", path);
        fprintf(fp, "# Period T = %.17g s\n# flow unit: m^3/s\n", (double)w.period);
        while (tt < w.period * (1 - 1e-9)) {
          PetscReal qq;
          PetscCall(FsiWaveformEval(&w, tt, &qq));
          fprintf(fp, "%.17g %.17g\n", (double)tt, (double)qq);
          tt += (tt < 0.3) ? w.period / 400 : w.period / 40;
        }
        fclose(fp);
      }
      PetscCallMPI(MPI_Barrier(PETSC_COMM_WORLD));
      PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 5, 0, &w5c, &fit));
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "     (crowded samples: %" PetscInt_FMT ", fitted mean %.6f)\n", fit.nsamples, (double)fit.q_mean));
      TestCheckLE(&tally, "crowded samples, weighted 5-mode fit: the mean within 0.5% of the curve's", PetscAbsReal(fit.q_mean - 1), 5e-3);
    }
    /* what a spreadsheet writes: a byte-order mark, CRLF, a header naming the unit; units and periods
     * declared in prose around other words */
    {
      const char *const files[][2] = {
        {"\xEF\xBB\xBFTime (s),Flow (mL/s)\r\n# Period T = 1 s\r\n0,1\r\n0.5,2\r\n", "BOM, CRLF, header 'Flow (mL/s)'"},
        {"# Community hospital data; unit: mL/s\n# Period T = 1 s\n0 1\n0.5 2\n", "'# Community ...; unit: mL/s'"},
        {"# flow units are mL/s\n# one periodic cycle, Period T = 1 s\n0 1\n0.5 2\n", "'# flow units are mL/s', 'one periodic cycle, Period T = 1 s'"},
        {"# unit mL/s.\n# Period T = 1 s\n0 1\n0.5 2\n", "'# unit mL/s.'"},
        {"# time unit: s; flow unit: mL/s\n# sampling period: 20 ms\n# Period T = 1 s\n0 1\n0.5 2\n", "'time unit: s; flow unit: mL/s', 'sampling period: 20 ms'"},
        {"# Units: t in s, Q in mL/s\n# one cardiac period: 40 frames\n# Period = 1000 ms\n0 1\n0.5 2\n", "'Units: t in s, Q in mL/s', 'period: 40 frames', 'Period = 1000 ms'"},
        {"# Period T = 1 s\nTime(s),Flow(mL/s)\n0 1\n0.5 2\n", "header 'Time(s),Flow(mL/s)'"},
      };
      for (int i = 0; i < 7; i++) {
        char what[160];
        PetscCall(WriteFile(dir, "ws-spreadsheet.csv", files[i][0], path, sizeof(path)));
        PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 0, 0, &ws, &fit));
        PetscCall(PetscSNPrintf(what, sizeof(what), "%s: mean 1.5 mL/s, period 1 s", files[i][1]));
        TestCheckLE(&tally, what, PetscAbsReal(fit.q_mean / 1.5e-6 - 1) + PetscAbsReal(ws.period - 1) + (fit.have_unit ? 0 : 1) + (fit.nsamples == 2 ? 0 : 1), 1e-14);
      }
      PetscCall(WriteFile(dir, "ws-nounit.csv", "# Period T = 1 s\nt,Q\n0 1\n0.5 2\n", path, sizeof(path)));
      PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 0, 0, &ws, &fit));
      TestCheckLE(&tally, "no unit declared: have_unit false (the fluid then needs flow), header line 2 skipped",
                  (fit.have_unit ? 1 : 0) + PetscAbsInt(fit.header_line - 2), 0);
      /* times printed with 6 digits: the last at T rounded is the closing sample */
      {
        char text[4096];
        size_t l = 0;
        const double Tp = 0.9510417;
        l += (size_t)snprintf(text + l, sizeof(text) - l, "# Period T = %.7f s\n# unit: mL/s\n", Tp);
        for (int i = 0; i <= 48; i++) l += (size_t)snprintf(text + l, sizeof(text) - l, "%.6f %.6f\n", i * Tp / 48, 4.0 + (i % 48 == 0 ? 0 : PetscSinReal(i)));
        PetscCall(WriteFile(dir, "ws-rounded.csv", text, path, sizeof(path)));
        PetscCall(FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit));
        TestCheckLE(&tally, "times to 6 digits, the last at T (0.951042 > T = 0.9510417): the closing sample, 48 fitted", PetscAbsInt(fit.nsamples - 48), 0);
      }
    }

    /* bad input: one line naming the file and what is wrong */
    PetscCall(PetscPushErrorHandler(TestCaptureErrorHandler, &cap));
    PetscCall(WriteSamples(dir, "wf-samples48.csv", &w, 48, 0, PETSC_FALSE, 4.0, "mL/s", PETSC_TRUE, path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 24, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: 24 modes from 48 samples", path, "at most 23");
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, "/nonexistent/flow.csv", 5, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: missing file", "/nonexistent/flow.csv", "cannot open");
    PetscCall(WriteFile(dir, "ws-order.csv", "# Period T = 1 s\n0 1\n0.5 2\n0.4 1\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: time going back", path, "line 4");
    PetscCall(WriteFile(dir, "ws-span.csv", "# Period T = 1 s\n0 1\n0.5 2\n1.2 1\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: more than one period", path, "more than one period");
    PetscCall(WriteFile(dir, "ws-cols.csv", "# Period T = 1 s\n0 1 3\n0.5 2 3\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: three columns", path, "line 2");
    PetscCall(WriteFile(dir, "ws-onecol.csv", "# Period T = 1 s\n0\n0.5\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: one column", path, "line 2");
    PetscCall(WriteFile(dir, "ws-text.csv", "# Period T = 1 s\ntime,flow\n0 1\n0.5 x\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: a word among the numbers (after the header)", path, "line 4");
    PetscCall(WriteFile(dir, "ws-unit.csv", "# Period T = 1 s\n# unit: gallons/s\n0 1\n0.5 2\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: unknown unit", path, "gallons/s");
    PetscCall(WriteFile(dir, "ws-noperiod.csv", "0 1\n0.5 2\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: no period", path, "no period");
    PetscCall(WriteFile(dir, "ws-one.csv", "# Period T = 1 s\n0 1\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, PETSC_DETERMINE, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: a single sample", path, "at least 2");
    PetscCall(WriteFile(dir, "ws-sine.csv", "# Period T = 1 s\n0 0\n0.25 1\n0.5 0\n0.75 -1\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 1, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: zero mean (a pure sine)", path, "zero");
    /* samples in the first half of the cycle only: the gap of T / 2 leaves no mode determined */
    PetscCall(WriteFile(dir, "ws-half.csv", "# Period T = 1 s\n0 1\n0.1 2\n0.2 3\n0.3 2\n0.4 1.5\n0.5 1\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 2, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: half a cycle, 2 modes", path, "the largest is 0.5 s");
    PetscCall(WriteFile(dir, "ws-typo.csv", "# Period T = 1 s\nO.000,1.71\n0.5 2\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 0, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: a typo in the first line ('O.000') is no header", path, "line 2");
    PetscCall(WriteFile(dir, "ws-period.csv", "# Period T = 1 s\n0 1\n0.5 2\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 0, 1.2, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: a period given against the file's", path, "contradicts");
    PetscCall(WriteFile(dir, "ws-badunit.csv", "# flow unit: gallons\n# Period T = 1 s\n0 1\n0.5 2\n", path, sizeof(path)));
    ierr = FsiWaveformLoadSamples(PETSC_COMM_WORLD, path, 0, 0, &ws, &fit);
    TestExpectError(&tally, &cap, ierr, "samples: 'flow unit: gallons'", path, "unknown flow unit");
    PetscCall(PetscPopErrorHandler());
  }

  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%d passed, %d failed\n", tally.npass, tally.nfail));
  PetscCall(PetscFinalize());
  return tally.nfail ? 1 : 0;
}
