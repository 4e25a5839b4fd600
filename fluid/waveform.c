/* Fourier flow waveforms: file reading and pointwise evaluation. */
#include "waveform.h"
#include <petscviewer.h>
#include <ctype.h>
#include <errno.h>
#include <math.h>
#include <stdarg.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>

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

/* The next occurrence of a lower-case word in hay as a word of its own (no letter just before it;
 * after it no letter, or an optional plural 's' and then no letter), case-insensitive; *len its length. */
static const char *WaveformFindWholeWord(const char *start, const char *hay, const char *word, size_t *len)
{
  for (const char *p = hay; (p = WaveformFindWord(p, word)); p++) {
    size_t n = strlen(word);
    if (p > start && isalpha((unsigned char)p[-1])) continue;
    if (tolower((unsigned char)p[n]) == 's' && !isalpha((unsigned char)p[n + 1])) n++;
    if (isalpha((unsigned char)p[n])) continue;
    *len = n;
    return p;
  }
  return NULL;
}

/* A period declaration inside a comment: "period [T] (=|:) <number> [s|ms]", anywhere in it. A
 * comment that merely mentions the word (no '=' or ':' after it) is not a declaration: *found stays
 * false. what: "waveform file" or "waveform samples", for messages. */
static int WaveformParsePeriod(const char *comment, const char *what, const char *path, int lineno, PetscBool *found,
                               PetscReal *period, WaveformStatus *st)
{
  const char *p = comment, *unit;
  char *end;
  double value;
  size_t len;

  *found = PETSC_FALSE;
  for (; (p = WaveformFindWholeWord(comment, p, "period", &len)); p++) {
    const char *q = p + len, *b = p;
    PetscReal scale = 1;
    /* "sampling period: 20 ms", "frame period = ...": the samples' spacing, not the cycle */
    while (b > comment && (b[-1] == ' ' || b[-1] == '\t')) b--;
    if ((b - comment >= 8 && !strncasecmp(b - 8, "sampling", 8)) || (b - comment >= 5 && !strncasecmp(b - 5, "frame", 5))) continue;
    while (*q == ' ' || *q == '\t') q++;
    if ((*q == 'T' || *q == 't') && (q[1] == ' ' || q[1] == '\t' || q[1] == '=' || q[1] == ':')) q++;
    while (*q == ' ' || *q == '\t') q++;
    if (*q != '=' && *q != ':') continue;
    q++;
    errno = 0;
    value = strtod(q, &end);
    if (end == q || errno == ERANGE || !isfinite(value)) continue; /* prose: "period: the heart's" */
    unit = end;
    while (*unit == ' ' || *unit == '\t') unit++;
    if (!strncasecmp(unit, "ms", 2) || !strncasecmp(unit, "millisecond", 11)) {
      if (isalpha((unsigned char)unit[2]) && strncasecmp(unit, "msec", 4) && strncasecmp(unit, "millisecond", 11)) continue;
      scale = 1e-3;
    } else if (isalpha((unsigned char)unit[0]) && tolower((unsigned char)unit[0]) != 's') continue; /* "period: 40 frames" */
    if (!(value > 0))
      return WaveformFail(st, PETSC_ERR_USER_INPUT, "%s %s, line %d: period T = %g must be positive", what, path, lineno, value);
    *found  = PETSC_TRUE;
    *period = (PetscReal)(value * scale);
    return 0;
  }
  (void)what;
  return 0;
}

/* A period declared in a comment, against the one declared before it (*have, *period on line *line):
 * the first is kept, another value is an error naming both lines. */
static int WaveformNotePeriod(const char *comment, const char *what, const char *path, int lineno, PetscBool *have,
                              PetscReal *period, int *line, WaveformStatus *st)
{
  PetscBool found;
  PetscReal value = 0;

  if (WaveformParsePeriod(comment, what, path, lineno, &found, &value, st)) return 1;
  if (!found) return 0;
  if (*have && PetscAbsReal(value - *period) > 1e-12 * *period)
    return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED, "%s %s, line %d: period %.10g contradicts the period %.10g declared on line %d", what,
                        path, lineno, (double)value, (double)*period, *line);
  *have   = PETSC_TRUE;
  *period = value;
  *line   = lineno;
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
      if (WaveformNotePeriod(hash + 1, "waveform file", path, lineno, &have_period, &file_period, &period_line, st)) {
        fclose(fp);
        return 1;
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
    return WaveformFail(st, PETSC_ERR_USER_INPUT, "waveform file %s: number of modes %" PetscInt_FMT " (key fluid_inlet_modes) must be >= 0",
                        path, nmodes_requested);
  if (nmodes_requested > nfile)
    return WaveformFail(st, PETSC_ERR_USER_INPUT,
                        "waveform file %s has %" PetscInt_FMT " modes, %" PetscInt_FMT " requested (key fluid_inlet_modes)", path, nfile,
                        nmodes_requested);
  if (nmodes_requested > FSI_WAVEFORM_MAX_MODES)
    return WaveformFail(st, PETSC_ERR_USER_INPUT,
                        "waveform file %s: %" PetscInt_FMT
                        " modes requested (key fluid_inlet_modes), at most %d supported (FSI_WAVEFORM_MAX_MODES)",
                        path, nmodes_requested, FSI_WAVEFORM_MAX_MODES);
  w->nmodes = nmodes_requested;
  for (PetscInt k = w->nmodes + 1; k <= FSI_WAVEFORM_MAX_MODES; k++) w->a[k] = w->b[k] = 0;

  if (period_override < 0 || PetscIsInfOrNanReal(period_override))
    return WaveformFail(st, PETSC_ERR_USER_INPUT,
                        "waveform file %s: the period given (key fluid_inlet_period), %g, must be positive (or 0 to read it from the file)",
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

/* Rank 0's status to every rank, freed; an error on every rank with rank 0's message if it failed. */
static PetscErrorCode WaveformBroadcastStatus(MPI_Comm comm, WaveformStatus **pst)
{
  WaveformStatus *st = *pst;
  PetscErrorCode  code;
  char            msg[WAVEFORM_MSG_LEN];

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Bcast(st, (PetscMPIInt)sizeof(*st), MPI_BYTE, 0, comm));
  code = st->code;
  PetscCall(PetscStrncpy(msg, st->msg, sizeof(msg)));
  PetscCall(PetscFree(*pst));
  PetscCheck(!code, comm, code, "%s", msg);
  PetscFunctionReturn(PETSC_SUCCESS);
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
  PetscCall(WaveformBroadcastStatus(comm, &st));
  PetscCallMPI(MPI_Bcast(w, (PetscMPIInt)sizeof(*w), MPI_BYTE, 0, comm));
  PetscCall(PetscInfo(NULL, "Waveform %s: %" PetscInt_FMT " modes, period %g s%s\n", path, w->nmodes, (double)w->period,
                      period_override > 0 ? " (given, not from the file)" : ""));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* ------------------------------------------------------------------ sampled flows */
#define WAVEFORM_MAX_SAMPLES 20000

static const struct {
  const char *name;
  double factor;
} WaveformUnits[] = {{"m^3/s", 1.0},  {"m3/s", 1.0},  {"l/s", 1e-3},          {"ml/s", 1e-6},         {"cm^3/s", 1e-6},
                     {"cm3/s", 1e-6}, {"cc/s", 1e-6}, {"l/min", 1e-3 / 60.0}, {"ml/min", 1e-6 / 60.0}};

/* A token as a flow unit: lower-cased, brackets and trailing punctuation stripped; 0 if not one. */
static double WaveformUnitFactor(const char *text, size_t len, char tok[32])
{
  size_t n = 0;
  while (len && (*text == '(' || *text == '[')) text++, len--;
  while (len && strchr(")].,;:", text[len - 1])) len--;
  for (; n < len && n < 31; n++) tok[n] = (char)tolower((unsigned char)text[n]);
  tok[n] = 0;
  for (size_t i = 0; i < sizeof(WaveformUnits) / sizeof(WaveformUnits[0]); i++)
    if (!strcmp(tok, WaveformUnits[i].name)) return WaveformUnits[i].factor;
  return 0;
}

/* A flow-unit declaration inside a comment: a comment with the word "unit" (or "units") in it, and
 * after it a flow unit ("# flow unit: mL/s", "# units are mL/s", "# Units: t in s, Q in mL/s",
 * "# time unit: s; flow unit: mL/s"). An unknown unit is an error where the comment says "flow unit"
 * or puts something unit-like (with a '/') right after "unit:"; otherwise the comment is prose. */
static int WaveformParseUnit(const char *comment, const char *path, int lineno, PetscBool *found, PetscReal *unit,
                             WaveformStatus *st)
{
  const char *p, *q;
  size_t len;
  double f0 = 0;
  char tok[32];

  *found = PETSC_FALSE;
  if (!(p = WaveformFindWholeWord(comment, comment, "unit", &len))) return 0;
  for (q = p + len; *q;) {
    size_t n = 0;
    double f;
    while (*q && strchr(" \t:=,;", *q)) q++;
    while (q[n] && !strchr(" \t,;", q[n])) n++;
    if (n && (f = WaveformUnitFactor(q, n, tok)) > 0) {
      if (f0 > 0 && f != f0)
        return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: two different flow units in one comment", path, lineno);
      f0 = f;
    }
    q += n;
  }
  if (f0 > 0) {
    *found = PETSC_TRUE;
    *unit  = (PetscReal)f0;
    return 0;
  }
  for (p = comment; (p = WaveformFindWholeWord(comment, p, "unit", &len)); p++) {
    const char *b = p, *v = p + len;
    size_t n = 0;
    PetscBool flow = PETSC_FALSE;
    while (b > comment && (b[-1] == ' ' || b[-1] == '\t')) b--;
    if (b - comment >= 4 && !strncasecmp(b - 4, "flow", 4)) flow = PETSC_TRUE;
    while (*v == ' ' || *v == '\t') v++;
    if (*v != ':' && *v != '=') continue;
    v++;
    while (*v == ' ' || *v == '\t') v++;
    while (v[n] && !isspace((unsigned char)v[n])) n++;
    (void)WaveformUnitFactor(v, n, tok);
    if (flow || strchr(tok, '/'))
      return WaveformFail(st, PETSC_ERR_FILE_UNEXPECTED,
                          "waveform samples %s, line %d: unknown flow unit '%s' (use m^3/s, L/s, mL/s, cm^3/s, L/min or mL/min)", path,
                          lineno, tok);
  }
  return 0;
}

/* The flow unit named in a header line ("Time (s), Flow (mL/s)"): one token that is a flow unit. */
static PetscReal WaveformHeaderUnit(const char *header)
{
  const char *p = header;
  char tok[32];
  while (*p) {
    size_t n = 0;
    double f;
    while (*p && strchr(" ([", *p)) p++; /* "Flow(mL/s)", "Flow [mL/s]" */
    while (p[n] && !strchr(" ([", p[n])) n++;
    if (n && (f = WaveformUnitFactor(p, n, tok)) > 0) return (PetscReal)f;
    p += n;
  }
  return 0;
}

/* The weighted least-squares fit of K modes to n samples (t_i, q_i) by Householder QR of the
 * n x (2K + 1) matrix [1, cos(k theta_i), sin(k theta_i)], each row scaled by sqrt(w_i): w_i is the
 * sample's share of the cycle, half the time from its neighbour before to its neighbour after (around
 * the cycle), so that the fit approximates the L2 projection of the curve; on uniform samples all w_i
 * are equal and the fit is the truncated discrete Fourier transform. x[0] = Q_0, x[2k - 1] = A_k,
 * x[2k] = B_k. */
static int WaveformLeastSquares(const char *path, PetscInt n, const double *t, const double *q, PetscInt K, double T,
                                double *x, WaveformStatus *st)
{
  const PetscInt m = 2 * K + 1;
  double *A = (double *)malloc(sizeof(double) * (size_t)n * (size_t)m), *b = (double *)malloc(sizeof(double) * (size_t)n),
         *v = (double *)malloc(sizeof(double) * (size_t)n);
  int fail = 0;

  if (!A || !b || !v) {
    free(A), free(b), free(v);
    return WaveformFail(st, PETSC_ERR_MEM, "waveform samples %s: out of memory for the fit", path);
  }
  for (PetscInt i = 0; i < n; i++) {
    double s = fmod(t[i], T) / T, th, before = i ? t[i - 1] : t[n - 1] - T, after = i + 1 < n ? t[i + 1] : t[0] + T;
    double sw = n > 1 ? sqrt(0.5 * (after - before) / T) : 1.0;
    if (s < 0) s += 1.0;
    th   = 2.0 * PETSC_PI * s;
    A[i] = sw;
    b[i] = sw * q[i];
    for (PetscInt k = 1; k <= K; k++) {
      A[(2 * k - 1) * n + i] = sw * cos(k * th);
      A[2 * k * n + i]       = sw * sin(k * th);
    }
  }
  for (PetscInt j = 0; j < m && !fail; j++) {
    double *col = A + j * n, norm = 0, alpha, vv = 0;
    for (PetscInt i = j; i < n; i++) norm += col[i] * col[i];
    norm = sqrt(norm);
    /* the weighted columns have norm ~ sqrt(1 / 2); a diagonal this small means a mode the samples do not fix */
    if (!(norm > 1e-9)) {
      fail = WaveformFail(st, PETSC_ERR_USER_INPUT,
                          "waveform samples %s: the samples do not determine Fourier mode %" PetscInt_FMT " (use fewer modes)", path,
                          (j + 1) / 2);
      break;
    }
    alpha = col[j] > 0 ? -norm : norm;
    for (PetscInt i = j; i < n; i++) v[i] = col[i];
    v[j] -= alpha;
    for (PetscInt i = j; i < n; i++) vv += v[i] * v[i];
    for (PetscInt c = j; c <= m; c++) { /* c == m: the right-hand side */
      double *y = (c < m) ? A + c * n : b, f = 0;
      for (PetscInt i = j; i < n; i++) f += v[i] * y[i];
      f *= 2.0 / vv;
      for (PetscInt i = j; i < n; i++) y[i] -= f * v[i];
    }
  }
  for (PetscInt j = m - 1; j >= 0 && !fail; j--) {
    double r = b[j];
    for (PetscInt c = j + 1; c < m; c++) r -= A[c * n + j] * x[c];
    x[j] = r / A[j * n + j];
  }
  free(A), free(b), free(v);
  return fail;
}

/* Parse a samples file and fit it (rank 0 only). Returns nonzero with st filled on failure. */
static int WaveformParseSamples(const char *path, PetscInt nmodes_requested, PetscReal period_override, FsiWaveform *w,
                                FsiWaveformFit *fit, WaveformStatus *st)
{
  FILE *fp;
  char line[WAVEFORM_LINE_LEN], quoted[64];
  int lineno = 0, period_line = 0, unit_line = 0, first_line = 0, last_line = 0;
  PetscInt n = 0, cap = 0, nd, K, kmax;
  PetscBool have_period = PETSC_FALSE, have_unit = PETSC_FALSE, header_done = PETSC_FALSE;
  PetscReal file_period = 0, unit = 1.0, T;
  double *t = NULL, *q = NULL, *x = NULL, gap = 0, tgap = 0, mingap = PETSC_MAX_REAL, slack, qabs = 0, dev2 = 0;

  memset(w, 0, sizeof(*w));
  memset(fit, 0, sizeof(*fit));
  w->a[0] = 1.0;
  fp      = fopen(path, "r");
  if (!fp) return WaveformFail(st, PETSC_ERR_FILE_OPEN, "waveform samples %s: cannot open it (%s)", path, strerror(errno));
#define SAMPLES_FAIL(...) \
  do { \
    (void)WaveformFail(st, __VA_ARGS__); \
    fclose(fp); \
    free(t), free(q); \
    return 1; \
  } while (0)
  while (fgets(line, sizeof(line), fp)) {
    size_t len = strlen(line);
    char *hash, *p, *end, *text = line;
    double v[2];
    int nv = 0, numbers = 0;

    lineno++;
    if (len == sizeof(line) - 1 && line[len - 1] != '\n' && !feof(fp))
      SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: line longer than %d characters", path, lineno,
                   WAVEFORM_LINE_LEN - 2);
    while (len && (line[len - 1] == '\n' || line[len - 1] == '\r')) line[--len] = 0;
    if (lineno == 1 && !strncmp(text, "\xEF\xBB\xBF", 3)) text += 3; /* a UTF-8 byte-order mark (spreadsheet exports) */
    hash = strchr(text, '#');
    if (hash) {
      PetscBool found;
      PetscReal value = 0;
      if (WaveformNotePeriod(hash + 1, "waveform samples", path, lineno, &have_period, &file_period, &period_line, st)) {
        fclose(fp);
        free(t), free(q);
        return 1;
      }
      if (WaveformParseUnit(hash + 1, path, lineno, &found, &value, st)) {
        fclose(fp);
        free(t), free(q);
        return 1;
      }
      if (found) {
        if (have_unit && value != unit)
          SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: this flow unit contradicts the one declared on line %d",
                       path, lineno, unit_line);
        have_unit = PETSC_TRUE;
        unit      = value;
        unit_line = lineno;
      }
      *hash = 0;
    }
    p = text;
    while (*p == ' ' || *p == '\t') p++;
    if (!*p) continue;
    WaveformQuote(p, quoted);
    for (char *c = p; *c; c++)
      if (*c == ',' || *c == '\t' || *c == ';') *c = ' ';
    /* the numbers on the line: a line without any is a header, allowed once before the data */
    for (char *c = p; *c;) {
      double val;
      while (*c == ' ') c++;
      if (!*c) break;
      val = strtod(c, &end);
      if (end != c && (!*end || *end == ' ') && isfinite(val)) numbers++;
      while (*c && *c != ' ') c++;
    }
    if (!numbers && !n && !header_done) {
      PetscReal hu = WaveformHeaderUnit(p);
      header_done  = PETSC_TRUE;
      fit->header_line = lineno;
      if (hu > 0) {
        if (have_unit && hu != unit)
          SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: the header's flow unit contradicts the one declared on line %d",
                       path, lineno, unit_line);
        have_unit = PETSC_TRUE;
        unit      = hu;
        unit_line = lineno;
      }
      continue;
    }
    for (;;) {
      double val;
      while (*p == ' ') p++;
      if (!*p) break;
      if (nv == 2)
        SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: more than 2 columns (expected 't Q'), got '%s'", path, lineno,
                     quoted);
      errno = 0;
      val   = strtod(p, &end);
      if (end == p || (*end && *end != ' ') || errno == ERANGE || !isfinite(val))
        SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: expected two numbers 't Q', got '%s'", path, lineno, quoted);
      v[nv++] = val;
      p       = end;
    }
    if (nv != 2)
      SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: expected 2 columns 't Q', got %d in '%s'", path, lineno, nv,
                   quoted);
    header_done = PETSC_TRUE;
    if (n && !(v[0] > t[n - 1]))
      SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED,
                   "waveform samples %s, line %d: time %.10g is not after the time before it (%.10g): the samples must be in increasing time",
                   path, lineno, v[0], t[n - 1]);
    if (n == WAVEFORM_MAX_SAMPLES)
      SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s, line %d: more than %d samples (resample the curve)", path, lineno,
                   WAVEFORM_MAX_SAMPLES);
    if (n == cap) {
      double *nt, *nq;
      cap = cap ? 2 * cap : 256;
      nt  = (double *)realloc(t, sizeof(double) * (size_t)cap);
      if (nt) t = nt;
      nq = (double *)realloc(q, sizeof(double) * (size_t)cap);
      if (nq) q = nq;
      if (!nt || !nq) SAMPLES_FAIL(PETSC_ERR_MEM, "waveform samples %s: out of memory at line %d", path, lineno);
    }
    if (!n) first_line = lineno;
    last_line = lineno;
    t[n]      = v[0];
    q[n++]    = v[1];
  }
  if (ferror(fp)) SAMPLES_FAIL(PETSC_ERR_FILE_READ, "waveform samples %s: read error after line %d", path, lineno);
  fclose(fp);
#undef SAMPLES_FAIL
#define SAMPLES_FAIL(...) \
  do { \
    (void)WaveformFail(st, __VA_ARGS__); \
    free(t), free(q), free(x); \
    return 1; \
  } while (0)
  if (n < 2) SAMPLES_FAIL(PETSC_ERR_FILE_UNEXPECTED, "waveform samples %s: %s 't Q', at least 2 needed", path, n ? "only one sample" : "no samples");
  if (period_override < 0 || PetscIsInfOrNanReal(period_override))
    SAMPLES_FAIL(PETSC_ERR_USER_INPUT, "waveform samples %s: the period given (key fluid_inlet_period), %g, must be positive (or 0 to read it from the file)", path,
                 (double)period_override);
  /* samples carry their own times: a period given where the file declares another would cut or pad the cycle */
  if (period_override > 0 && have_period && PetscAbsReal(period_override - file_period) > 1e-9 * file_period)
    SAMPLES_FAIL(PETSC_ERR_USER_INPUT,
                 "waveform samples %s: the period given, %.10g s, contradicts the one the file declares on line %d (%.10g s): the samples' times "
                 "belong to that cycle",
                 path, (double)period_override, period_line, (double)file_period);
  if (period_override > 0) T = period_override;
  else if (have_period) T = file_period;
  else SAMPLES_FAIL(PETSC_ERR_USER_INPUT, "waveform samples %s: no period in the file (add a comment '# Period T = <seconds> s') and none given", path);
  /* times printed with a few digits: a slack of a thousandth of the smallest gap */
  for (PetscInt i = 0; i + 1 < n; i++) mingap = PetscMin(mingap, t[i + 1] - t[i]);
  slack = 1e-3 * mingap;
  if (t[n - 1] - t[0] > T + slack)
    SAMPLES_FAIL(PETSC_ERR_USER_INPUT, "waveform samples %s: the samples span %.10g s (t = %.10g to %.10g, lines %d to %d), more than one period T = %.10g s",
                 path, t[n - 1] - t[0], t[0], t[n - 1], first_line, last_line, (double)T);
  /* a last sample one period after the first closes the cycle: the first one again, left out of the fit */
  nd = (t[n - 1] - t[0] >= T - slack) ? n - 1 : n;
  for (PetscInt i = 0; i < nd; i++) {
    double g = (i + 1 < nd) ? t[i + 1] - t[i] : t[0] + T - t[nd - 1];
    if (g > gap) gap = g, tgap = t[i];
  }
  kmax = (PetscInt)ceil(T / (2.0 * gap) - 1e-6) - 1;
  kmax = PetscMin(PetscMax(kmax, 0), FSI_WAVEFORM_MAX_MODES);
  if (nmodes_requested == PETSC_DETERMINE || nmodes_requested == PETSC_DEFAULT) nmodes_requested = kmax;
  if (nmodes_requested < 0)
    SAMPLES_FAIL(PETSC_ERR_USER_INPUT, "waveform samples %s: number of modes %" PetscInt_FMT " (key fluid_inlet_modes) must be >= 0", path, nmodes_requested);
  if (nmodes_requested > kmax)
    SAMPLES_FAIL(PETSC_ERR_USER_INPUT,
                 "waveform samples %s: %" PetscInt_FMT " modes requested (key fluid_inlet_modes), the spacing of the %" PetscInt_FMT " samples supports at most %" PetscInt_FMT
                 " (K modes need every gap between samples under T / (2 K): the largest is %.6g s, after t = %.6g s; at most %d modes are supported)",
                 path, nmodes_requested, nd, kmax, gap, tgap, FSI_WAVEFORM_MAX_MODES);
  K = nmodes_requested;
  x = (double *)malloc(sizeof(double) * (size_t)(2 * K + 1));
  if (!x) SAMPLES_FAIL(PETSC_ERR_MEM, "waveform samples %s: out of memory for the fit", path);
  if (WaveformLeastSquares(path, nd, t, q, K, T, x, st)) {
    free(t), free(q), free(x);
    return 1;
  }
  for (PetscInt i = 0; i < n; i++) qabs = PetscMax(qabs, fabs(q[i]));
  if (!(fabs(x[0]) > 1e-9 * qabs))
    SAMPLES_FAIL(PETSC_ERR_USER_INPUT, "waveform samples %s: the samples' mean flow is %g, zero: the inflow is Q_mean q(t) with q normalised by the mean",
                 path, x[0]);
  w->nmodes = K;
  w->period = T;
  for (PetscInt k = 1; k <= K; k++) {
    w->a[k] = (PetscReal)(x[2 * k - 1] / x[0]);
    w->b[k] = (PetscReal)(x[2 * k] / x[0]);
  }
  fit->nsamples  = nd;
  fit->max_modes = kmax;
  fit->unit      = unit;
  fit->have_unit = have_unit;
  fit->q_mean    = (PetscReal)(x[0] * unit);
  for (PetscInt i = 0; i < n; i++) { /* the closing sample too: how far it is from the first shows here */
    PetscReal qf;
    double d;
    (void)FsiWaveformEval(w, (PetscReal)t[i], &qf);
    d = fabs(q[i] - x[0] * qf) / fabs(x[0]);
    dev2 += d * d;
    if (d > fit->max_dev || i == 0) fit->max_dev = (PetscReal)d, fit->t_max_dev = (PetscReal)t[i];
  }
  fit->rms_dev = (PetscReal)sqrt(dev2 / n);
#undef SAMPLES_FAIL
  free(t), free(q), free(x);
  st->code = 0;
  return 0;
}

PetscErrorCode FsiWaveformLoadSamples(MPI_Comm comm, const char path[], PetscInt nmodes_requested,
                                      PetscReal period_override, FsiWaveform *w, FsiWaveformFit *fit)
{
  PetscMPIInt rank;
  WaveformStatus *st;

  PetscFunctionBeginUser;
  PetscCheck(path, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null file name");
  PetscCheck(w && fit, PETSC_COMM_SELF, PETSC_ERR_ARG_NULL, "null pointer w or fit");
  PetscCall(PetscNew(&st));
  PetscCallMPI(MPI_Comm_rank(comm, &rank));
  if (rank == 0) (void)WaveformParseSamples(path, nmodes_requested, period_override, w, fit, st);
  PetscCall(WaveformBroadcastStatus(comm, &st));
  PetscCallMPI(MPI_Bcast(w, (PetscMPIInt)sizeof(*w), MPI_BYTE, 0, comm));
  PetscCallMPI(MPI_Bcast(fit, (PetscMPIInt)sizeof(*fit), MPI_BYTE, 0, comm));
  PetscCall(PetscInfo(NULL, "Waveform samples %s: %" PetscInt_FMT " samples, %" PetscInt_FMT " modes, period %g s, max deviation %g\n",
                      path, fit->nsamples, w->nmodes, (double)w->period, (double)fit->max_dev));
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

PetscErrorCode FsiWaveformRange(const FsiWaveform *w, PetscReal *qmin, PetscReal *tmin, PetscReal *qmax, PetscReal *tmax)
{
  const PetscInt nsample = 2000;
  PetscReal      lo = PETSC_MAX_REAL, hi = PETSC_MIN_REAL, tlo = 0, thi = 0;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < nsample; i++) {
    PetscReal t = w->period * i / nsample, q;
    PetscCall(FsiWaveformEval(w, t, &q));
    if (q < lo) lo = q, tlo = t;
    if (q > hi) hi = q, thi = t;
  }
  if (qmin) *qmin = lo;
  if (tmin) *tmin = tlo;
  if (qmax) *qmax = hi;
  if (tmax) *tmax = thi;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiWaveformView(const FsiWaveform *w, PetscViewer viewer)
{
  PetscReal qmin, qmax, tmin, tmax;

  PetscFunctionBeginUser;
  if (!viewer) PetscCall(PetscViewerASCIIGetStdout(PETSC_COMM_SELF, &viewer));
  PetscCall(FsiWaveformRange(w, &qmin, &tmin, &qmax, &tmax));
  PetscCall(PetscViewerASCIIPrintf(
      viewer, "Waveform: %" PetscInt_FMT " modes, period %g s, q in [%.4f (t = %.4f s), %.4f (t = %.4f s)]\n",
      w->nmodes, (double)w->period, (double)qmin, (double)tmin, (double)qmax, (double)tmax));
  PetscFunctionReturn(PETSC_SUCCESS);
}
