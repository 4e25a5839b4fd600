/* Fourier flow waveforms: file reading and pointwise evaluation. */
#include "waveform.h"
#include <petscviewer.h>
#include <ctype.h>
#include <errno.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>

#define WAVEFORM_LINE_LEN 4096
#define WAVEFORM_MSG_LEN 1024

/* What rank 0 found, broadcast as bytes so that every rank raises the same error. */
typedef struct {
  PetscErrorCode code; /* 0, or the PETSc error class to raise */
  char msg[WAVEFORM_MSG_LEN];
} WaveformStatus;

static int WaveformFail(WaveformStatus *st, PetscErrorCode code, const char *fmt, ...) PETSC_ATTRIBUTE_FORMAT(3, 4);
static int WaveformFail(WaveformStatus *st, PetscErrorCode code, const char *fmt, ...)
{
  va_list ap;
  va_start(ap, fmt);
  vsnprintf(st->msg, sizeof(st->msg), fmt, ap);
  va_end(ap);
  st->code = code;
  return 1;
}

/* A short, printable copy of a line for an error message. */
static void WaveformQuote(const char *line, char out[64])
{
  size_t n = 0;
  for (; line[n] && n < 60; n++) out[n] = (isprint((unsigned char)line[n]) ? line[n] : '?');
  if (line[n]) {
    out[n - 3] = out[n - 2] = out[n - 1] = '.';
  }
  out[n] = 0;
}

/* Case-insensitive search for a lower-case needle. */
static const char *WaveformFindWord(const char *hay, const char *needle)
{
  size_t n = strlen(needle);
  for (; *hay; hay++) {
    size_t i = 0;
    while (i < n && hay[i] && tolower((unsigned char)hay[i]) == needle[i]) i++;
    if (i == n) return hay;
  }
  return NULL;
}

/* A period declaration inside a comment: "period [T] (=|:) <number> [s|ms]". A comment that
 * merely mentions the word (no '=' or ':' after it) is not a declaration: *found stays false. */
static int WaveformParsePeriod(const char *comment, const char *path, int lineno, PetscBool *found, PetscReal *period,
                               WaveformStatus *st)
{
  const char *p = WaveformFindWord(comment, "period"), *unit;
  char *end;
  double value;

  *found = PETSC_FALSE;
  if (!p) return 0;
  p += strlen("period");
  while (*p == ' ' || *p == '\t') p++;
  if ((*p == 'T' || *p == 't') && (p[1] == ' ' || p[1] == '\t' || p[1] == '=' || p[1] == ':')) p++;
  while (*p == ' ' || *p == '\t') p++;
  if (*p != '=' && *p != ':') return 0;
  p++;
  errno = 0;
  value = strtod(p, &end);
  if (end == p || errno == ERANGE || !isfinite(value))
    return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                        "waveform file %s, line %d: the period declaration has no valid number after '%c'", path,
                        lineno, p[-1]);
  unit = end;
  while (*unit == ' ' || *unit == '\t') unit++;
  if (tolower((unsigned char)unit[0]) == 'm' && tolower((unsigned char)unit[1]) == 's' &&
      !isalpha((unsigned char)unit[2]))
    value *= 1e-3; /* ms */
  else if (isalpha((unsigned char)unit[0]) &&
           tolower((unsigned char)unit[0]) != 's') /* s, sec, seconds, or no unit: seconds */
    return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                        "waveform file %s, line %d: unknown unit of the period (use s or ms)", path, lineno);
  if (!(value > 0))
    return WaveformFail(st, PETSC_ERR_USER_INPUT, "waveform file %s, line %d: period T = %g must be positive", path,
                        lineno, value);
  *found  = PETSC_TRUE;
  *period = (PetscReal)value;
  return 0;
}

/* Parse the whole file (rank 0 only). Returns nonzero with st filled on failure. */
static int WaveformParseFile(const char *path, PetscInt nmodes_requested, PetscReal period_override, FsiWaveform *w,
                             WaveformStatus *st)
{
  FILE *fp;
  char line[WAVEFORM_LINE_LEN], quoted[64];
  int lineno = 0, period_line = 0;
  PetscInt nfile        = 0;
  PetscBool have_period = PETSC_FALSE;
  PetscReal file_period = 0;

  memset(w, 0, sizeof(*w));
  w->a[0] = 1.0;
  fp      = fopen(path, "r");
  if (!fp) return WaveformFail(st, PETSC_ERR_FILE_OPEN, "waveform file %s: cannot open it (%s)", path, strerror(errno));
  while (fgets(line, sizeof(line), fp)) {
    size_t len = strlen(line);
    char *hash, *p, *end;
    double v[3];
    int nv = 0;
    long k;

    lineno++;
    if (len == sizeof(line) - 1 && line[len - 1] != '\n' && !feof(fp)) {
      fclose(fp);
      return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED, "waveform file %s, line %d: line longer than %d characters",
                          path, lineno, WAVEFORM_LINE_LEN - 2);
    }
    while (len && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = 0;
    hash = strchr(line, '#');
    if (hash) {
      PetscBool found;
      PetscReal value = 0;
      if (WaveformParsePeriod(hash + 1, path, lineno, &found, &value, st)) {
        fclose(fp);
        return 1;
      }
      if (found) {
        if (have_period && PetscAbsReal(value - file_period) > 1e-12 * file_period) {
          fclose(fp);
          return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                              "waveform file %s, line %d: period %g contradicts the period %g declared on line %d",
                              path, lineno, (double)value, (double)file_period, period_line);
        }
        have_period = PETSC_TRUE;
        file_period = value;
        period_line = lineno;
      }
      *hash = 0;
    }
    for (p = line; *p; p++)
      if (*p == ',' || *p == '\t') *p = ' ';
    p = line;
    while (*p == ' ') p++;
    if (!*p) continue;

    WaveformQuote(p, quoted);
    /* The mode number: an integer token. */
    errno = 0;
    k     = strtol(p, &end, 10);
    if (end == p || errno == ERANGE || (*end && *end != ' ')) {
      fclose(fp);
      return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                          "waveform file %s, line %d: expected 'k a_k b_k' with an integer k, got '%s'", path, lineno,
                          quoted);
    }
    v[nv++] = (double)k;
    p       = end;
    for (;;) {
      double x;
      while (*p == ' ') p++;
      if (!*p) break;
      if (nv == 3) {
        fclose(fp);
        return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                            "waveform file %s, line %d: more than 3 columns (expected 'k a_k b_k'), got '%s'", path,
                            lineno, quoted);
      }
      errno = 0;
      x     = strtod(p, &end);
      if (end == p || (*end && *end != ' ') || errno == ERANGE || !isfinite(x)) {
        fclose(fp);
        return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                            "waveform file %s, line %d: column %d is not a finite number, got '%s'", path, lineno,
                            nv + 1, quoted);
      }
      v[nv++] = x;
      p       = end;
    }
    if (nv != 3) {
      fclose(fp);
      return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                          "waveform file %s, line %d: expected 3 columns 'k a_k b_k', got %d in '%s'", path, lineno, nv,
                          quoted);
    }
    if (k == 0) {
      if (PetscAbsReal(v[1] - 1.0) > 1e-12 || PetscAbsReal(v[2]) > 1e-12) {
        fclose(fp);
        return WaveformFail(
            st, PETSC_ERR_FILE_UNEXPECTED,
            "waveform file %s, line %d: mode 0 must be '0 1 0' in a waveform normalised by its mean, got '%s'", path,
            lineno, quoted);
      }
      continue;
    }
    if (k != nfile + 1) {
      fclose(fp);
      return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                          "waveform file %s, line %d: mode k = %ld out of order (expected k = %" PetscInt_FMT ")", path,
                          lineno, k, nfile + 1);
    }
    nfile = k;
    if (k <= FSI_WAVEFORM_MAX_MODES) {
      w->a[k] = (PetscReal)v[1];
      w->b[k] = (PetscReal)v[2];
    }
  }
  if (ferror(fp)) {
    fclose(fp);
    return WaveformFail(st, PETSC_ERR_FILE_READ, "waveform file %s: read error after line %d", path, lineno);
  }
  fclose(fp);

  if (nmodes_requested == PETSC_DETERMINE || nmodes_requested == PETSC_DEFAULT) nmodes_requested = nfile;
  if (nmodes_requested < 0)
    return WaveformFail(st, PETSC_ERR_USER_INPUT, "waveform file %s: number of modes %" PetscInt_FMT " must be >= 0",
                        path, nmodes_requested);
  if (nmodes_requested > nfile)
    return WaveformFail(st, PETSC_ERR_USER_INPUT,
                        "waveform file %s has %" PetscInt_FMT " modes, %" PetscInt_FMT " requested", path, nfile,
                        nmodes_requested);
  if (nmodes_requested > FSI_WAVEFORM_MAX_MODES)
    return WaveformFail(st, PETSC_ERR_USER_INPUT,
                        "waveform file %s: %" PetscInt_FMT
                        " modes requested, at most %d supported (FSI_WAVEFORM_MAX_MODES)",
                        path, nmodes_requested, FSI_WAVEFORM_MAX_MODES);
  w->nmodes = nmodes_requested;
  for (PetscInt k = w->nmodes + 1; k <= FSI_WAVEFORM_MAX_MODES; k++) w->a[k] = w->b[k] = 0;

  if (period_override < 0 || PetscIsInfOrNanReal(period_override))
    return WaveformFail(st, PETSC_ERR_USER_INPUT,
                        "waveform file %s: the period given, %g, must be positive (or 0 to read it from the file)",
                        path, (double)period_override);
  if (period_override > 0)
    w->period = period_override;
  else if (have_period)
    w->period = file_period;
  else
    return WaveformFail(
        st, PETSC_ERR_USER_INPUT,
        "waveform file %s: no period in the file (add a comment '# Period T = <seconds> s') and none given", path);
  st->code = 0;
  return 0;
}

PetscErrorCode FsiWaveformLoad(MPI_Comm comm, const char path[], PetscInt nmodes_requested, PetscReal period_override,
                               FsiWaveform *w)
{
  PetscMPIInt rank;
  WaveformStatus *st;

  PetscFunctionBeginUser;
  PetscCheck(path, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null file name");
  PetscCheck(w, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null pointer w");
  PetscCall(PetscNew(&st));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) (void)WaveformParseFile(path, nmodes_requested, period_override, w, st);
  PetscCallMPI(MPI_Bcast(st, (PetscMPIInt)sizeof(*st), MPI_BYTE, 0, comm));
  if (st->code) {
    char msg[WAVEFORM_MSG_LEN];
    PetscCall(PetscStrncpy(msg, st->msg, sizeof(msg)));
    PetscErrorCode code = st->code;
    PetscCall(PetscFree(st));
    SETERRQ(comm, code, "%s", msg);
  }
  PetscCall(PetscFree(st));
  PetscCallMPI(MPI_Bcast(w, (PetscMPIInt)sizeof(*w), MPI_BYTE, 0, comm));
  PetscCall(PetscInfo(NULL, "Waveform %s: %" PetscInt_FMT " modes, period %g s%s\n", path, w->nmodes, (double)w->period,
                      period_override > 0 ? " (given, not from the file)" : ""));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWaveformSetCoefficients(PetscInt nmodes, const PetscReal a[], const PetscReal b[], PetscReal period,
                                          FsiWaveform *w)
{
  PetscFunctionBeginUser;
  PetscCheck(w, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null pointer w");
  PetscCheck(nmodes >= 0 && nmodes <= FSI_WAVEFORM_MAX_MODES, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "waveform: number of modes %" PetscInt_FMT " must be in [0, %d]", nmodes, FSI_WAVEFORM_MAX_MODES);
  PetscCheck(period > 0 && !PetscIsInfOrNanReal(period), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "waveform: period T = %g must be positive", (double)period);
  PetscCall(PetscMemzero(w, sizeof(*w)));
  w->nmodes = nmodes;
  w->period = period;
  w->a[0]   = 1.0;
  for (PetscInt k = 1; k <= nmodes; k++) {
    PetscCheck(!PetscIsInfOrNanReal(a[k - 1]) && !PetscIsInfOrNanReal(b[k - 1]), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "waveform: coefficient of mode %" PetscInt_FMT " is not finite", k);
    w->a[k] = a[k - 1];
    w->b[k] = b[k - 1];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The phase 2 pi t / T reduced to [0, 2 pi), so that long runs keep full accuracy. */
static inline PetscReal WaveformPhase(const FsiWaveform *w, PetscReal t)
{
  PetscReal s = PetscFmodReal(t, w->period) / w->period;
  if (s < 0) s += 1.0;
  return 2.0 * PETSC_PI * s;
}

PetscErrorCode FsiWaveformEval(const FsiWaveform *w, PetscReal t, PetscReal *q)
{
  PetscReal theta, sum = 1.0;

  PetscFunctionBeginUser;
  theta = WaveformPhase(w, t);
  for (PetscInt k = 1; k <= w->nmodes; k++)
    sum += w->a[k] * PetscCosReal(k * theta) + w->b[k] * PetscSinReal(k * theta);
  *q = sum;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWaveformEvalDerivative(const FsiWaveform *w, PetscReal t, PetscReal *dqdt)
{
  PetscReal theta, omega = 2.0 * PETSC_PI / w->period, sum = 0.0;

  PetscFunctionBeginUser;
  theta = WaveformPhase(w, t);
  for (PetscInt k = 1; k <= w->nmodes; k++)
    sum += k * omega * (-w->a[k] * PetscSinReal(k * theta) + w->b[k] * PetscCosReal(k * theta));
  *dqdt = sum;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWaveformView(const FsiWaveform *w, PetscViewer viewer)
{
  const PetscInt nsample = 2000;
  PetscReal qmin = PETSC_MAX_REAL, qmax = PETSC_MIN_REAL, tmin = 0, tmax = 0;

  PetscFunctionBeginUser;
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PETSC_COMM_SELF, &viewer));
  for (PetscInt i = 0; i < nsample; i++) {
    PetscReal t = w->period * i / nsample, q;
    PetscCall(FsiWaveformEval(w, t, &q));
    if (q < qmin) qmin = q, tmin = t;
    if (q > qmax) qmax = q, tmax = t;
  }
  PetscCall(PetscViewerASCIIPrintf(
      viewer, "Waveform: %" PetscInt_FMT " modes, period %g s, q in [%.4f (t = %.4f s), %.4f (t = %.4f s)]\n",
      w->nmodes, (double)w->period, (double)qmin, (double)tmin, (double)qmax, (double)tmax));
  PetscFunctionReturn(PETSC_SUCCESS);
}
