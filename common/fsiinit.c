/* Process start-up and shutdown, case loading, and the one-line error reporting shared by every
 * executable of the framework. */
#include "fsiprotocol.h"
#include "fsistate.h"
#include <ctype.h>
#include <errno.h>
#include <fcntl.h>
#include <pthread.h>
#include <signal.h>
#include <sys/prctl.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <strings.h>
#include <sys/resource.h>
#include <sys/stat.h>
#include <unistd.h>
#include <yaml.h>

static struct {
  FsiRole role;
  char name[FSI_NAME_LEN];
  char casefile[PETSC_MAX_PATH_LEN];
  PetscBool have_case;
  int argc; /* the command line, whose options override the case file's */
  char **argv;
  PetscInt step;
  PetscBool finished, reported, printed, quiet_exit;
  FsiProcInfo *table;
  int world_size;
  MPI_Comm comm; /* this executable's own communicator (PETSC_COMM_WORLD), split from MPI_COMM_WORLD */
  char last_error[FSI_REASON_LEN];
  char context[512]; /* FsiSetErrorContext: what the component is doing, for errors PETSc raises */
  char job_error[PETSC_MAX_PATH_LEN]; /* FSI_JOB_DIR/first-error (fsirun's job folder), or "" */
  void (*abort_hook)(const char *, int, void *);
  void *abort_ctx;
} fsi = {.step = -1, .comm = MPI_COMM_NULL};

const char *FsiCaseFile(void)
{
  return fsi.have_case ? fsi.casefile : NULL;
}
FsiRole FsiGetRole(void)
{
  return fsi.role;
}
const char *FsiGetName(void)
{
  return fsi.name;
}
void FsiSetCurrentStep(PetscInt step)
{
  fsi.step = step;
}
PetscInt FsiGetCurrentStep(void)
{
  return fsi.step;
}
void FsiMarkReported(const char *line)
{
  fsi.reported = fsi.printed = PETSC_TRUE; /* by the process that printed it */
  if (line) snprintf(fsi.last_error, sizeof fsi.last_error, "%s", line);
}
PetscBool FsiErrorWasReported(void)
{
  return fsi.reported;
}
const char *FsiLastErrorLine(void)
{
  return fsi.last_error;
}
void FsiSetAbortHook(void (*hook)(const char *, int, void *), void *ctx)
{
  fsi.abort_hook = hook;
  fsi.abort_ctx  = ctx;
}

PetscErrorCode FsiGetProcTable(const FsiProcInfo **table, int *size)
{
  PetscFunctionBeginUser;
  *table = fsi.table;
  *size  = fsi.world_size;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static void FsiWhere(char where[], size_t len)
{
  if (fsi.step >= 0)
    snprintf(where, len, "step %" PetscInt_FMT, fsi.step);
  else if (fsi.step == FSI_STEP_END)
    snprintf(where, len, "at the end of the run");
  else
    snprintf(where, len, "setup");
}

/* The job's first error line, kept where fsirun made a folder for the job (FSI_JOB_DIR): a process that
   fails before it can tell the coupler (in its set-up) is killed by MPI_Abort, and the survivors,
   stopped by SIGTERM, then know why, for summary.json. The first writer wins (O_EXCL). Signal-safe. */
static void FsiJobErrorWrite(const char *line)
{
  int fd;
  if (!fsi.job_error[0]) return;
  fd = open(fsi.job_error, O_WRONLY | O_CREAT | O_EXCL, 0644);
  if (fd < 0) return;
  if (write(fd, line, strlen(line)) < 0) {
  }
  close(fd);
}

static const char *FsiJobErrorRead(char buf[], size_t len)
{
  int     fd;
  ssize_t n;
  if (!fsi.job_error[0] || (fd = open(fsi.job_error, O_RDONLY)) < 0) return NULL;
  n = read(fd, buf, len - 1);
  close(fd);
  if (n <= 0) return NULL;
  buf[n] = 0;
  while (n > 0 && (buf[n - 1] == '\n' || buf[n - 1] == ' ')) buf[--n] = 0;
  return buf;
}

/* Prints `error: <name>: <what> (<where>)` once per process; remembers the line for summary.json. */
static void FsiReport(const char *what, const char *extra_where)
{
  char where[256], line[1024], clean[FSI_REASON_LEN];
  if (fsi.reported) return;
  fsi.reported = PETSC_TRUE;
  FsiWhere(where, sizeof where);
  /* PETSc messages may span lines: keep the report on one */
  snprintf(clean, sizeof clean, "%s", what);
  for (char *c = clean; *c; c++)
    if (*c == '\n' || *c == '\r') *c = ' ';
  for (size_t n = strlen(clean); n > 0 && clean[n - 1] == ' '; n--) clean[n - 1] = 0;
  if (extra_where && extra_where[0])
    snprintf(line, sizeof line, "error: %s: %s (%s, %s)", fsi.name, clean, where, extra_where);
  else
    snprintf(line, sizeof line, "error: %s: %s (%s)", fsi.name, clean, where);
  memcpy(fsi.last_error, line, sizeof fsi.last_error - 1); /* truncates a very long line for summary.json */
  fsi.printed = PETSC_TRUE;
  fprintf(stderr, "%s\n", line);
  fflush(stderr);
  FsiJobErrorWrite(fsi.last_error);
}

void FsiSetErrorContext(const char *context)
{
  snprintf(fsi.context, sizeof fsi.context, "%s", context ? context : "");
}

/* The key whose value is `value` in the options (case file and command line), or 0: PETSc's own
   messages on a value it cannot parse name the value only. Of several keys with that value, those of
   this process's part (fluid_, solid_, meshmotion_, cpl_; the launcher's have none) are taken; if
   still more than one, all of them ("time_dt or time_steps"). */
static int FsiKeyOfValue(const char *value, char key[], size_t len)
{
  static const char *const prefix[] = {"cpl_", "fluid_", "solid_", "meshmotion_"};
  char  *all = NULL, found[4][128];
  size_t n   = strlen(value);
  int    nfound = 0, nours = 0, ours[4];
  if (!n || PetscOptionsGetAll(NULL, &all) || !all) return 0;
  for (char *c = strstr(all, value); c && nfound < 4; c = strstr(c + 1, value)) {
    char *k;
    if (c - all < 3 || c[-1] != ' ' || (c[n] && strncmp(c + n, " -", 2) && strcmp(c + n, " "))) continue; /* "-key value " */
    for (k = c - 2; k > all && k[-1] != ' '; k--) {}
    if (*k != '-' || c - 1 - (k + 1) <= 0 || c - 1 - (k + 1) >= (long)sizeof found[0]) continue;
    snprintf(found[nfound], sizeof found[0], "%.*s", (int)(c - 1 - (k + 1)), k + 1);
    nfound++;
  }
  PetscFree(all);
  for (int i = 0; i < nfound; i++) { /* this process's part: the launcher (fsirun) has the keys with no part's prefix */
    int part = -1;
    for (int r = 0; r < 4; r++)
      if (!strncmp(found[i], prefix[r], strlen(prefix[r]))) part = r;
    if (!strcmp(fsi.name, "fsirun") ? part < 0 : part == (int)fsi.role) ours[nours++] = i;
  }
  if (!nours)
    for (int i = 0; i < nfound; i++) ours[nours++] = i;
  key[0] = 0;
  for (int i = 0; i < nours; i++) {
    size_t l = strlen(key);
    snprintf(key + l, len - l, "%s%s", i ? " or " : "", found[ours[i]]);
  }
  return nours > 0;
}

/* FsiOptionOrigin of the first of FsiKeyOfValue's keys ("time_dt or time_steps") */
static const char *FsiOriginOf(const char *keys)
{
  char        first[128];
  const char *or = strstr(keys, " or ");
  snprintf(first, sizeof first, "%.*s", or ? (int)(or - keys) : (int)strlen(keys), keys);
  return FsiOptionOrigin(first);
}

/* Messages a user can act on, said in the case's terms: PETSc's parse errors name the value only,
   and the framework's messages name the case file as the place of a key (a key given on the command
   line is said to be there). */
static void FsiExplain(const char *mess, char out[], size_t len)
{
  char        key[128], value[128], kind[32];
  const char *c;
  snprintf(out, len, "%s", mess);
  if (!strncmp(mess, "Input string ", 13) && (c = strstr(mess, " has no ")) && c - mess - 13 < (int)sizeof value) {
    snprintf(value, sizeof value, "%.*s", (int)(c - mess - 13), mess + 13); /* "1000 kg": up to " has no" */
    if (FsiKeyOfValue(value, key, sizeof key))
      snprintf(out, len, "%.100s = %.100s %s: not %s", key, value, FsiOriginOf(key), !strncmp(c + 8, "integer", 7) ? "an integer" : "a number");
  } else if ((c = strstr(mess, "Unknown logical value: ")) && sscanf(c + 23, "%127s", value) == 1) {
    if (FsiKeyOfValue(value, key, sizeof key))
      snprintf(out, len, "%.100s = %.100s %s: not true or false (yes/no, 1/0)", key, value, FsiOriginOf(key));
  } else if (sscanf(mess, "Unable to find requested %31s type %127s", kind, value) == 2) {
    if (FsiKeyOfValue(value, key, sizeof key)) snprintf(out, len, "%.100s = %.100s %s: PETSc has no %s type of that name", key, value, FsiOriginOf(key), kind);
  } else if (sscanf(mess, "Unknown option %127s for -%127[a-zA-Z0-9_]", value, key) == 2) {
    const char *avail = strstr(mess, "Available options:");
    snprintf(out, len, "%.100s = %.100s %s is not one of the choices:%.200s", key, value, FsiOriginOf(key), avail ? avail + 18 : "");
    for (char *d = out + strlen(out); d > out && (d[-1] == '.' || d[-1] == ' '); d--) d[-1] = 0;
  } else if (!strncmp(mess, "Insufficient data, read only", 28)) { /* PetscViewerRead at the end of a file */
    snprintf(out, len, "the file ends before its data does (cut short?): %.200s", mess);
  } else if (fsi.have_case) { /* "key = value in CASE: ..." with the key given on the command line */
    char        in_case[PETSC_MAX_PATH_LEN + 8];
    const char *at;
    size_t      k = strspn(mess, "abcdefghijklmnopqrstuvwxyz0123456789_");
    snprintf(in_case, sizeof in_case, " in %s", fsi.casefile);
    at = strstr(mess, in_case);
    if (k > 0 && k < sizeof key && at && (!strncmp(mess + k, " = ", 3) || !strncmp(mess + k, " in ", 4))) {
      snprintf(key, sizeof key, "%.*s", (int)k, mess);
      if (!strcmp(FsiOptionOrigin(key), "on the command line"))
        snprintf(out, len, "%.*s on the command line%s", (int)(at - mess), mess, at + strlen(in_case));
    }
  }
  if (fsi.context[0] && strncmp(out, fsi.context, strlen(fsi.context))) { /* what the component was doing */
    char tmp[FSI_REASON_LEN];
    snprintf(tmp, sizeof tmp, "%s", out);
    snprintf(out, len, "%.250s: %.250s", fsi.context, tmp);
  }
}

static PetscErrorCode FsiErrorHandler(MPI_Comm comm, int line, const char *fun, const char *file, PetscErrorCode n,
                                      PetscErrorType p, const char *mess, void *ctx)
{
  int rank = 0, size = 1;
  const char *text = NULL;
  char loc[256]    = "";
  if (p != PETSC_ERROR_INITIAL || fsi.reported) return n;
  if (comm != MPI_COMM_NULL) {
    MPI_Comm_rank(comm, &rank);
    MPI_Comm_size(comm, &size);
  }
  char said[FSI_REASON_LEN];
  if (!mess || !mess[0]) {
    PetscErrorMessage(n, &text, NULL);
    mess = text ? text : "unknown error";
  }
  FsiExplain(mess, said, sizeof said);
  mess = said;
  /* a collective error is seen by every rank: one of them speaks */
  if (size > 1 && rank != 0) { /* kept in the form FsiReport prints, for FsiAbort if no rank printed it */
    char where[64];
    FsiWhere(where, sizeof where);
    fsi.reported = PETSC_TRUE;
    snprintf(fsi.last_error, sizeof fsi.last_error, "error: %.40s: %.400s (%.40s)", fsi.name, mess, where);
    return n;
  }
  /* errors a user can act on say what and where in the case; the others (a bug, memory) also say
     where in the source */
  switch (n) {
  case PETSC_ERR_USER_INPUT:
  case PETSC_ERR_ARG_OUTOFRANGE:
  case PETSC_ERR_ARG_WRONG:
  case PETSC_ERR_FILE_OPEN:
  case PETSC_ERR_FILE_READ:
  case PETSC_ERR_FILE_WRITE:
  case PETSC_ERR_FILE_UNEXPECTED:
  case PETSC_ERR_FP:
  case PETSC_ERR_NOT_CONVERGED:
  case PETSC_ERR_LIB:
  case PETSC_ERR_ARG_UNKNOWN_TYPE: /* a misspelt solver type */
    break;
  default:
    if (fun && !strncmp(fun, "PetscOptions", 12)) break; /* a value PETSc's options cannot take */
    snprintf(loc, sizeof loc, "%s() in %s:%d", fun, file, line);
  }
  FsiReport(mess, loc);
  return n;
}

/* A fatal signal: say which component died in which step, then die with the signal. SIGTERM is how
   mpirun stops the survivors when another process died: they stay quiet. */
static void FsiSignal(int sig)
{
  char msg[256] = "";
  if (sig != SIGTERM && !fsi.reported) {
    char where[64];
    FsiWhere(where, sizeof where);
    int n =
        snprintf(msg, sizeof msg, "error: %s: killed by signal %d (%s) (%s)\n", fsi.name, sig, strsignal(sig), where);
    if (write(STDERR_FILENO, msg, (size_t)n) < 0) {
    }
    fsi.reported = fsi.printed = PETSC_TRUE;
    FsiJobErrorWrite(msg);
  }
  if (fsi.abort_hook) {
    static char first[FSI_REASON_LEN];
    const char *why = sig == SIGTERM ? FsiJobErrorRead(first, sizeof first) : msg[0] ? msg : fsi.last_error; /* a signal after the report */
    fsi.abort_hook(why ? why : "the MPI job was stopped (SIGTERM): another process died, or the job was stopped from outside", sig, fsi.abort_ctx);
  }
  fsi.quiet_exit = PETSC_TRUE;
  signal(sig, SIG_DFL);
  raise(sig);
}

static void FsiAtExit(void)
{
  if (!fsi.finished && !fsi.quiet_exit && !fsi.reported) {
    char where[64];
    FsiWhere(where, sizeof where);
    char line[256];
    snprintf(line, sizeof line, "error: %s: exited without finishing the run (%s)", fsi.name, where);
    fprintf(stderr, "%s\n", line);
    fsi.reported = fsi.printed = PETSC_TRUE;
    snprintf(fsi.last_error, sizeof fsi.last_error, "%s", line);
    FsiJobErrorWrite(line);
    /* still inside MPI: let the coupler write why the run failed */
    if (fsi.abort_hook) fsi.abort_hook(line, 0, fsi.abort_ctx);
  }
}

PetscBool FsiIsCaseFileName(const char a[])
{
  size_t len = strlen(a);
  return a[0] != '-' && ((len > 5 && !strcmp(a + len - 5, ".yaml")) || (len > 4 && !strcmp(a + len - 4, ".yml"))) ? PETSC_TRUE : PETSC_FALSE;
}

static PetscErrorCode FsiFindCaseFile(int argc, char **argv)
{
  PetscFunctionBeginUser;
  fsi.have_case = PETSC_FALSE;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if ((i == 1 && a[0] != '-') || FsiIsCaseFileName(a)) {
      snprintf(fsi.casefile, sizeof fsi.casefile, "%s", a);
      fsi.have_case = PETSC_TRUE;
      break;
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscBool FsiIsFileKey(const char key[])
{
  size_t l = strlen(key);
  return (l >= 4 && (!strcasecmp(key + l - 4, "mesh") || !strcasecmp(key + l - 4, "file"))) ? PETSC_TRUE : PETSC_FALSE;
}

/* A file named on the command line is the user's, relative to the working directory; one named in
   the case file is relative to the case file's folder (FsiResolvePath). So each relative file value
   of the command line (a component's key ending in mesh or file: fluid_, solid_, meshmotion_; not
   PETSc's own -options_file) is made absolute here, in the database and in argv,
   so that the mpirun line the launcher prints from argv runs the same from any folder. */
static PetscErrorCode FsiCommandLinePaths(void)
{
  char cwd[PETSC_MAX_PATH_LEN], path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  for (int i = 1; i + 1 < fsi.argc; i++) {
    const char *key = fsi.argv[i], *val = fsi.argv[i + 1];
    PetscBool ours = PETSC_FALSE;
    if (key[0] != '-' || !FsiIsFileKey(key) || !val[0] || val[0] == '-' || val[0] == '/') continue;
    for (int r = 1; r < FSI_NUM_ROLES; r++) { /* a component's key: not PETSc's -options_file */
      size_t l = strlen(FsiRoleNames[r]);
      if (!strncasecmp(key + 1, FsiRoleNames[r], l) && key[1 + l] == '_') ours = PETSC_TRUE;
    }
    if (!ours) continue;
    PetscCheck(getcwd(cwd, sizeof cwd), PETSC_COMM_SELF, PETSC_ERR_SYS, "%s %s: cannot read the working directory: %s", key, val, strerror(errno));
    PetscCall(PetscSNPrintf(path, sizeof path, "%s/%s", cwd, val));
    PetscCall(PetscOptionsSetValue(NULL, key, path));
    fsi.argv[i + 1] = strdup(path); /* lives as long as argv */
    PetscCheck(fsi.argv[i + 1], PETSC_COMM_SELF, PETSC_ERR_MEM, "out of memory");
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

const char *FsiOptionOrigin(const char name[])
{
  static char in_case[PETSC_MAX_PATH_LEN + 3];
  while (name[0] == '-') name++;
  for (int i = 1; i < fsi.argc; i++) { /* -key or --key */
    const char *a = fsi.argv[i];
    if (a[0] != '-') continue;
    while (a[0] == '-') a++;
    if (!strcasecmp(a, name)) return "on the command line";
  }
  {
    char      opt[256];
    PetscBool set = PETSC_TRUE;
    snprintf(opt, sizeof opt, "-%s", name);
    if (PetscOptionsHasName(NULL, NULL, opt, &set) == PETSC_SUCCESS && !set) return "by default"; /* given nowhere */
  }
  if (!fsi.have_case) return "in the options";
  snprintf(in_case, sizeof in_case, "in %s", fsi.casefile);
  return in_case;
}

/* A case file that is no valid YAML: where and why, from libyaml itself (PETSc's loader says only
   "YAML parser loading error"). */
static PetscErrorCode FsiCheckYAML(const char path[])
{
  yaml_parser_t   parser;
  yaml_document_t doc;
  FILE           *f = fopen(path, "rb");
  char            why[512] = "";

  PetscFunctionBeginUser;
  PetscCheck(f, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "cannot open case file %s: %s", path, strerror(errno));
  if (!yaml_parser_initialize(&parser)) fclose(f);
  PetscCheck(f && parser.error == YAML_NO_ERROR, PETSC_COMM_WORLD, PETSC_ERR_MEM, "cannot start a YAML parser for %s", path);
  yaml_parser_set_input_file(&parser, f);
  for (;;) {
    int empty;
    if (!yaml_parser_load(&parser, &doc)) {
      if (parser.error == YAML_READER_ERROR) /* not UTF-8 text (a Latin-1 letter, UTF-16): no line is known */
        snprintf(why, sizeof why, "byte %lu: %s (save it as UTF-8 text)", (unsigned long)parser.problem_offset + 1,
                 parser.problem ? parser.problem : "cannot read it");
      else
        snprintf(why, sizeof why, "line %lu, column %lu: %s%s%s", (unsigned long)parser.problem_mark.line + 1,
                 (unsigned long)parser.problem_mark.column + 1, parser.problem ? parser.problem : "not valid YAML",
                 parser.context ? " " : "", parser.context ? parser.context : "");
      break;
    }
    empty = !yaml_document_get_root_node(&doc);
    yaml_document_delete(&doc);
    if (empty) break; /* the end of the stream */
  }
  yaml_parser_delete(&parser);
  fclose(f);
  PetscCheck(!why[0], PETSC_COMM_WORLD, PETSC_ERR_FILE_UNEXPECTED, "case file %s is not valid YAML: %s", path, why);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The start-up watch of a job typed by hand (fsirun has its own, outside the job: FSI_JOB_DIR set).
   An executable of the mpirun line that is no MPI program leaves the others in MPI_Init, or in the
   first collective on MPI_COMM_WORLD, for ever: no timeout of the framework runs there yet. A thread
   started before MPI_Init ends the process with one line after FSI_START_TIMEOUT seconds (default
   120, 0: none) unless MPI has started in time; mpirun then stops the rest of the job. World rank 0
   (from Open MPI's OMPI_COMM_WORLD_RANK, known before MPI_Init) says it; rank r waits 3 r s more, by
   when mpirun has ended it, and speaks only if no lower rank did (one of them being the program that
   is no MPI program). */
static int fsi_started;
static int fsi_start_limit, fsi_start_later; /* s, and tenths of a second more for world ranks above 0 */

static void *FsiStartWatch(void *arg)
{
  (void)arg;
  for (int tick = 0; tick < 10 * fsi_start_limit + fsi_start_later; tick++) {
    struct timespec ts = {0, 100000000L};
    if (__atomic_load_n(&fsi_started, __ATOMIC_ACQUIRE)) return NULL;
    nanosleep(&ts, NULL);
  }
  if (__atomic_load_n(&fsi_started, __ATOMIC_ACQUIRE)) return NULL;
  {
    char msg[512];
    int  n = snprintf(msg, sizeof msg,
                      "error: %s: the job's processes have not all started MPI within %d s (FSI_START_TIMEOUT): is every "
                      "executable of the mpirun line a component of this framework (an MPI program)? (setup)\n",
                      fsi.name, fsi_start_limit);
    if (write(STDERR_FILENO, msg, (size_t)n) < 0) {
    }
  }
  _exit(1);
}

static void FsiStartWatchBegin(const char name[])
{
  const char *job = getenv("FSI_JOB_DIR"), *limit = getenv("FSI_START_TIMEOUT");
  char       *end;
  long        v = 120;
  pthread_t   thread;

  if (job && job[0]) return; /* fsirun watches this job */
  if (limit && limit[0]) {
    errno = 0;
    v     = strtol(limit, &end, 10);
    if (errno || *end || v < 0 || v > 86400) {
      const char *rank = getenv("OMPI_COMM_WORLD_RANK"); /* one line for the job: world rank 0's */
      if (!rank || !strcmp(rank, "0")) fprintf(stderr, "error: %s: FSI_START_TIMEOUT=%s in the environment must be a whole number of seconds (0: no start-up watch) (setup)\n", name, limit);
      fsi.reported = PETSC_TRUE; /* that line is the report */
      exit(1);
    }
  }
  if (!v) return;
  fsi_start_limit = (int)v;
  { /* read here, not in the thread: MPI_Init sets environment variables meanwhile. Rank r > 0 speaks
       3 s x r later (at most 30 s), after mpirun's stop of a job whose lower rank spoke (SIGCONT, 1 s,
       SIGTERM): one line, also when world rank 0 is the program that is no MPI program */
    const char *rank = getenv("OMPI_COMM_WORLD_RANK");
    long        r    = rank ? strtol(rank, NULL, 10) : 0;
    fsi_start_later  = (int)(30 * PetscMin(PetscMax(r, 0), 10));
  }
  { /* the thread takes no signal: SIGTERM and the fatal ones go to the main thread's handlers */
    sigset_t all, old;
    sigfillset(&all);
    pthread_sigmask(SIG_SETMASK, &all, &old);
    if (!pthread_create(&thread, NULL, FsiStartWatch, NULL)) pthread_detach(thread);
    pthread_sigmask(SIG_SETMASK, &old, NULL);
  }
}

PetscErrorCode FsiInitialize(int *argc, char ***argv, FsiRole role, const char name[], const char help[])
{
  int flag = 0, *appnum_attr = NULL, appnum = 0, wrank, initialized;
  MPI_Comm comm;
  FsiProcInfo me;

  fsi.role = role;
  snprintf(fsi.name, sizeof fsi.name, "%s", name);
  atexit(FsiAtExit);
  MPI_Initialized(&initialized);
  if (!initialized) FsiStartWatchBegin(name);
  if (!initialized && MPI_Init(argc, argv) != MPI_SUCCESS) {
    fprintf(stderr, "error: %s: MPI_Init failed (setup)\n", name);
    fsi.reported = PETSC_TRUE;
    exit(1);
  }
  MPI_Comm_rank(MPI_COMM_WORLD, &wrank);
  MPI_Comm_size(MPI_COMM_WORLD, &fsi.world_size);
  MPI_Comm_get_attr(MPI_COMM_WORLD, MPI_APPNUM, &appnum_attr, &flag);
  if (flag && appnum_attr) appnum = *appnum_attr;
  /* each executable of an MPMD job computes on its own communicator, never on MPI_COMM_WORLD */
  MPI_Comm_split(MPI_COMM_WORLD, appnum, wrank, &comm);
  PETSC_COMM_WORLD = comm;
  fsi.comm         = comm;
  me.appnum        = appnum;
  me.role          = role;
  fsi.table        = (FsiProcInfo *)malloc(sizeof(FsiProcInfo) * (size_t)fsi.world_size);
  MPI_Allgather(&me, 2, MPI_INT, fsi.table, 2, MPI_INT, MPI_COMM_WORLD);
  __atomic_store_n(&fsi_started, 1, __ATOMIC_RELEASE); /* every process of the job is in MPI: the watch ends */
  { /* fsirun's folder for the job: "started" once every process of the job has started MPI (its
       start-up watch ends), and the job's first error line */
    const char *job = getenv("FSI_JOB_DIR");
    if (job && job[0]) {
      char  path[PETSC_MAX_PATH_LEN];
      FILE *f;
      snprintf(fsi.job_error, sizeof fsi.job_error, "%s/first-error", job);
      snprintf(path, sizeof path, "%s/started", job);
      if (wrank == 0 && (f = fopen(path, "w"))) fclose(f);
    }
  }

  /* the sleep-poll waits (fsiwait.c) sleep for microseconds: without this, Linux rounds each sleep
     up by its default 50 us timer slack, and every hand-over between processes pays for it */
  prctl(PR_SET_TIMERSLACK, 1UL, 0UL, 0UL, 0UL);
  PetscCall(PetscInitialize(argc, argv, NULL, help));
  PetscCall(PetscPushErrorHandler(FsiErrorHandler, NULL));
  signal(SIGSEGV, FsiSignal);
  signal(SIGBUS, FsiSignal);
  signal(SIGFPE, FsiSignal);
  signal(SIGILL, FsiSignal);
  signal(SIGABRT, FsiSignal);
  signal(SIGTERM, FsiSignal);

  PetscFunctionBeginUser;
  fsi.argc = *argc;
  fsi.argv = *argv;
  PetscCall(FsiFindCaseFile(*argc, *argv));
  if (fsi.have_case) {
    FILE *f = fopen(fsi.casefile, "r");
    PetscCheck(f, PETSC_COMM_WORLD, PETSC_ERR_FILE_OPEN, "cannot open case file %s: %s", fsi.casefile, strerror(errno));
    fclose(f);
    PetscCall(FsiCheckYAML(fsi.casefile));
    PetscCall(PetscOptionsInsertFileYAML(PETSC_COMM_WORLD, NULL, fsi.casefile, PETSC_TRUE));
    /* the command line overrides the case file */
    PetscCall(PetscOptionsInsertArgs(NULL, *argc - 1, *argv + 1));
    PetscCall(FsiCommandLinePaths());
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiFinalize(void)
{
  PetscFunctionBeginUser;
  PetscCall(FsiParticipantDestroyActive()); /* a participant not destroyed: its summary still goes to the coupler */
  fsi.finished = PETSC_TRUE;
  free(fsi.table);
  fsi.table = NULL;
  PetscCall(PetscPopErrorHandler());
  PetscCall(PetscFinalize());
  if (fsi.comm != MPI_COMM_NULL) MPI_Comm_free(&fsi.comm); /* after PETSc, which used it */
  MPI_Finalize();
  PetscFunctionReturn(PETSC_SUCCESS);
}

void FsiAbort(PetscErrorCode ierr)
{
  if (!fsi.reported) FsiReport("the run stopped on an error", NULL);
  else if (!fsi.printed && fsi.job_error[0] && fsi.last_error[0]) {
    /* a rank other than a communicator's first kept quiet on an error it took for a collective one,
       which that first rank reports: if none has after a second, it was this rank's alone */
    struct stat st;
    for (int i = 0; i < 20 && stat(fsi.job_error, &st); i++) usleep(50000);
    if (stat(fsi.job_error, &st)) {
      fprintf(stderr, "%s\n", fsi.last_error);
      fflush(stderr);
      FsiJobErrorWrite(fsi.last_error);
    }
  }
  if (fsi.abort_hook) fsi.abort_hook(fsi.last_error, 0, fsi.abort_ctx);
  fsi.quiet_exit = PETSC_TRUE;
  if (fsi.world_size <= 1) exit(1);
  /* MPI_Abort takes the whole MPMD job down, so that no process waits for this one */
  MPI_Abort(MPI_COMM_WORLD, 1);
  exit(1);
}

/* The keys the components query (generated from their sources by common/knownkeys.cmake), and PETSc
   solver keys a case sets most, for the "did you mean" of an unknown key */
extern const char *const FsiKnownKeys[];
static const char *const FsiSolverKeys[] = {"ksp_type", "ksp_rtol", "ksp_atol", "ksp_max_it", "ksp_gmres_restart", "ksp_monitor",
                                            "ksp_converged_reason", "ksp_view", "pc_type", "pc_factor_mat_solver_type",
                                            "pc_gamg_threshold", "pc_gamg_coarse_eq_limit", "mg_levels_ksp_type", "mg_levels_pc_type",
                                            "snes_type", "snes_rtol", "snes_atol", "snes_stol", "snes_max_it", "snes_monitor",
                                            "snes_converged_reason", "snes_linesearch_type", "snes_lag_preconditioner", NULL};
/* which of them a prefix has: the fluid a SNES and a KSP, the wall and the mesh motion a KSP under their
   own Newton or none, the coupler no PETSc solver */
static PetscBool FsiSolverKeyApplies(const char prefix[], const char key[])
{
  if (!strcmp(prefix, "fluid_")) return PETSC_TRUE;
  if (!strcmp(prefix, "solid_") || !strcmp(prefix, "meshmotion_")) return strncmp(key, "snes_", 5) ? PETSC_TRUE : PETSC_FALSE;
  return PETSC_FALSE;
}

/* Levenshtein distance of a and b, letters compared without case, capped at 9 */
static int FsiKeyDistance(const char *a, const char *b)
{
  size_t la = strlen(a), lb = strlen(b);
  int    row[128];
  if (la >= 127 || lb >= 127) return 9;
  for (size_t j = 0; j <= lb; j++) row[j] = (int)j;
  for (size_t i = 1; i <= la; i++) {
    int diag = row[0], best = (int)i;
    row[0] = (int)i;
    for (size_t j = 1; j <= lb; j++) {
      int up = row[j], cost = tolower((unsigned char)a[i - 1]) != tolower((unsigned char)b[j - 1]);
      int v  = PetscMin(PetscMin(up + 1, row[j - 1] + 1), diag + cost);
      row[j] = v;
      diag   = up;
      best   = PetscMin(best, v);
    }
    if (best > 8) return 9;
  }
  return PetscMin(row[lb], 9);
}

static struct {
  char               prefix[64];
  const char *const *tails;
} fsi_key_subs[32]; /* more than the fluid's FLUID_MAX_OUTLETS */
static int fsi_nkey_subs;

PetscErrorCode FsiAddKeyPrefix(const char sub[], const char *const tails[])
{
  PetscFunctionBeginUser;
  if (fsi_nkey_subs < 32) {
    snprintf(fsi_key_subs[fsi_nkey_subs].prefix, sizeof fsi_key_subs[0].prefix, "%s", sub);
    fsi_key_subs[fsi_nkey_subs++].tails = tails;
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* whether key (under prefix) is one of a run-time prefix's tails, read only under that prefix
   (FsiKnownKeys has the outlet's -resistance as fluid_resistance) */
static PetscBool FsiKeyIsSubTail(const char prefix[], const char key[])
{
  const char *tail = key + strlen(prefix);
  for (int s = 0; s < fsi_nkey_subs; s++)
    for (int i = 0; fsi_key_subs[s].tails && fsi_key_subs[s].tails[i]; i++)
      if (!strcmp(tail, fsi_key_subs[s].tails[i])) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* The known key under prefix nearest to name, if it is near enough to be a misspelling of it (at most
   one edit in 5 letters, and 2 at most): "" otherwise */
/* the candidate head + tail against name: kept in out if nearer than best */
static void FsiKeyConsider(const char name[], const char head[], const char tail[], int *best, char out[], size_t len)
{
  char cand[256];
  int  d;

  snprintf(cand, sizeof cand, "%.127s%.127s", head, tail); /* keys are short: FsiKeyDistance compares 127 letters */
  d = FsiKeyDistance(name, cand);
  if (d > 0 && d < *best) {
    *best = d;
    snprintf(out, len, "%s", cand);
  }
}

/* how many edits a misspelling of name may have: one in 5 letters, 2 at most */
static int FsiKeyLimit(const char name[])
{
  return PetscMin(2, PetscMax(1, (int)strlen(name) / 5));
}

static void FsiKeySuggestion(const char prefix[], const char name[], char out[], size_t len)
{
  size_t plen  = strlen(prefix);
  int    best  = 9;
  int    limit = FsiKeyLimit(name);
  int    own   = !strcmp(fsi.name, "fsi-fluid") || !strcmp(fsi.name, "fsi-solid") || !strcmp(fsi.name, "fsi-meshmotion") ||
            !strcmp(fsi.name, "coupler"); /* the components FsiKnownKeys was made from; another in a role (tube1d-solid, yours) has keys of its own */

  out[0] = 0;
  for (int i = 0; own && FsiKnownKeys[i]; i++) /* the prefix's own keys */
    if (!strncmp(FsiKnownKeys[i], prefix, plen) && !FsiKeyIsSubTail(prefix, FsiKnownKeys[i])) FsiKeyConsider(name, "", FsiKnownKeys[i], &best, out, len);
  for (int i = 0; FsiSolverKeys[i]; i++) /* the PETSc solver keys under it */
    if (FsiSolverKeyApplies(prefix, FsiSolverKeys[i])) FsiKeyConsider(name, prefix, FsiSolverKeys[i], &best, out, len);
  for (int s = 0; s < fsi_nkey_subs; s++) /* each run-time prefix's keys */
    if (!strncmp(fsi_key_subs[s].prefix, prefix, plen))
      for (int i = 0; fsi_key_subs[s].tails && fsi_key_subs[s].tails[i]; i++) FsiKeyConsider(name, fsi_key_subs[s].prefix, fsi_key_subs[s].tails[i], &best, out, len);
  if (best > limit) out[0] = 0;
}

const char *FsiMissingKeyHint(const char key[])
{
  static char hint[400];
  PetscInt n;
  char **names, **values;
  int best = 3;

  hint[0] = 0;
  while (key[0] == '-') key++;
  if (PetscOptionsLeftGet(NULL, &n, &names, &values)) return hint;
  for (PetscInt i = 0; i < n; i++) {
    int d = FsiKeyDistance(names[i], key);
    if (d > 0 && d < best) {
      best = d;
      snprintf(hint, sizeof hint, "; %.100s is given %.150s: a misspelling of %.60s?", names[i], FsiOptionOrigin(names[i]), key);
    }
  }
  (void)PetscOptionsLeftRestore(NULL, &n, &names, &values);
  return hint;
}

void FsiKeyNearest(const char name[], const char *const cands[], char out[], size_t len)
{
  int best = 9, limit = FsiKeyLimit(name);

  out[0] = 0;
  for (int i = 0; cands[i]; i++) FsiKeyConsider(name, "", cands[i], &best, out, len);
  if (best > limit) out[0] = 0;
}

PetscErrorCode FsiCheckOptionsLeft(const char prefix[])
{
  PetscInt n;
  char **names, **values;
  size_t plen;
  char bad[4096] = "", hint[2048] = "", hint1[256] = "";
  int nbad = 0, nhint = 0;
  char where[PETSC_MAX_PATH_LEN + 64] = "";

  PetscFunctionBeginUser;
  PetscCall(PetscStrlen(prefix, &plen));
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  for (PetscInt i = 0; i < n; i++) {
    PetscBool match;
    PetscCall(PetscStrncmp(names[i], prefix, plen, &match));
    if (!match) continue;
    /* viewer and monitor options are queried only when a solve happens: never flag those */
    if (strstr(names[i], "_view") || strstr(names[i], "monitor") || strstr(names[i], "converged_reason")) continue;
    if (!where[0]) snprintf(where, sizeof where, "%s", FsiOptionOrigin(names[i]));
    else if (strcmp(where, FsiOptionOrigin(names[i]))) snprintf(where, sizeof where, "in the case file and on the command line");
    if (nbad++ < 8) {
      size_t l = strlen(bad), m = strlen(hint);
      char   near[256];
      snprintf(bad + l, sizeof bad - l, "%s%s", nbad > 1 ? ", " : "", names[i]);
      FsiKeySuggestion(prefix, names[i], near, sizeof near);
      if (near[0] && nhint < 3) { /* the pair, and the suggestion alone for a single unknown key (3 at most: one line) */
        size_t q = strlen(hint1);
        snprintf(hint + m, sizeof hint - m, "%s%s for %s", hint[0] ? ", " : "", near, names[i]);
        snprintf(hint1 + q, sizeof hint1 - q, "%s", near);
        nhint++;
      }
    }
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscCheck(!nbad, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "unknown key%s %s %s: no part of %s uses %s%s%s%s",
             nbad > 1 ? "s" : "", bad, where[0] ? where : "in the options", fsi.name, nbad > 1 ? "them" : "it",
             nhint ? "; did you mean " : "", nbad > 1 ? hint : hint1, nhint ? "?" : "");
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FsiMkdirP(const char dir[])
{
  char path[PETSC_MAX_PATH_LEN];
  size_t len;

  PetscFunctionBeginUser;
  snprintf(path, sizeof path, "%s", dir);
  len = strlen(path);
  for (size_t i = 1; i <= len; i++) {
    if (path[i] == '/' || path[i] == 0) {
      char c  = path[i];
      path[i] = 0;
      if (mkdir(path, 0775) && errno != EEXIST)
        SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot create output folder %s: %s", path, strerror(errno));
      path[i] = c;
    }
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiGetOutputDir(char dir[], size_t len)
{
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetString(NULL, NULL, "-output", dir, len, &set));
  if (!set) snprintf(dir, len, "out/%s", fsi.name);
  PetscCall(FsiMkdirP(dir));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiResolvePath(const char path[], char out[], size_t len)
{
  PetscFunctionBeginUser;
  if (path[0] == '/' || !fsi.have_case)
    snprintf(out, len, "%s", path);
  else {
    const char *slash = strrchr(fsi.casefile, '/');
    if (!slash)
      snprintf(out, len, "%s", path);
    else
      snprintf(out, len, "%.*s/%s", (int)(slash - fsi.casefile), fsi.casefile, path);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Whether this process is the one to report a bad waiting option: the coupler when the job has one
   (the components then take the default quietly and are stopped by the coupler's error, so that the
   user reads one line, not one per process), else every process (a scene without the coupler). */
static PetscBool FsiReportsWaitOptions(void)
{
  if (fsi.role == FSI_ROLE_COUPLER) return PETSC_TRUE;
  for (int i = 0; i < fsi.world_size; i++)
    if (fsi.table && fsi.table[i].role == FSI_ROLE_COUPLER) return PETSC_FALSE;
  return PETSC_TRUE;
}

PetscErrorCode FsiGetPollMax(long *ns)
{
  static long cached = -1;
  PetscReal us       = 300;

  PetscFunctionBeginUser;
  if (cached < 0) {
    PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_poll_max_us", &us, NULL));
    /* FsiPollAll's sleep grows to 1% of the time waited, at most 10 ms: a larger floor is no sleep */
    if (!(us >= 1 && us <= 1e4) && !FsiReportsWaitOptions()) us = 300;
    PetscCheck(us >= 1 && us <= 1e4, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "cpl_poll_max_us = %g (%s) must lie in [1, 10000] microseconds", (double)us,
               FsiOptionOrigin("cpl_poll_max_us"));
    cached = (long)(us * 1000);
  }
  *ns = cached;
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FsiGetTimeout(PetscReal *seconds)
{
  PetscFunctionBeginUser;
  *seconds = 1800;
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-cpl_timeout", seconds, NULL));
  if (!(*seconds > 0) && !FsiReportsWaitOptions()) *seconds = 1800;
  PetscCheck(*seconds > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "cpl_timeout = %g s (%s) must be positive: the longest a process waits for another", (double)*seconds,
             FsiOptionOrigin("cpl_timeout"));
  /* the coupler knows which peer it waits for: it must be the one to give up first */
  if (fsi.role != FSI_ROLE_COUPLER) *seconds = 2 * *seconds + 5;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static void FsiJSONString(FILE *f, const char *s)
{
  fputc('"', f);
  for (; s && *s; s++) {
    if (*s == '"' || *s == '\\')
      fprintf(f, "\\%c", *s);
    else if ((unsigned char)*s < 0x20)
      fprintf(f, "\\u%04x", *s);
    else
      fputc(*s, f);
  }
  fputc('"', f);
}

PetscErrorCode FsiWriteSummaryJSON(const char dir[], const char *status, const char *reason, PetscInt steps,
                                   PetscReal wall_seconds, const char *extra_json)
{
  char path[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN + 32];
  FILE *f;

  PetscFunctionBeginUser;
  snprintf(path, sizeof path, "%s/summary.json", dir);
  /* a file of its own per process, then an atomic rename: several ranks that fail together leave
     one whole summary.json, never a mixture */
  snprintf(tmp, sizeof tmp, "%s.tmp.%ld", path, (long)getpid());
  f = fopen(tmp, "w");
  PetscCheck(f, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s: %s", tmp, strerror(errno));
  fprintf(f, "{\n  \"status\": \"%s\",\n  \"steps\": %" PetscInt_FMT ",\n  \"wall_seconds\": %.6g", status, steps,
          (double)wall_seconds);
  { /* a continued run: its folder holds the whole history (common/fsistate.h), these steps its last */
    long long before;
    const char *from;
    if (FsiContinueHistoryKnown(&before, &from)) {
      fprintf(f, ",\n  \"history_steps\": %lld,\n  \"continued_from\": ", before + (long long)steps);
      FsiJSONString(f, from);
    }
  }
  if (reason && reason[0]) {
    fprintf(f, ",\n  \"reason\": ");
    FsiJSONString(f, reason);
  }
  if (extra_json && extra_json[0]) fprintf(f, ",\n%s", extra_json);
  fprintf(f, "\n}\n");
  PetscCheck(!fclose(f), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot write %s", tmp);
  PetscCheck(!rename(tmp, path), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s: %s", tmp, strerror(errno));
  PetscFunctionReturn(PETSC_SUCCESS);
}

double FsiCPUSeconds(void)
{
  struct rusage ru;
  if (getrusage(RUSAGE_SELF, &ru)) return -1;
  return (double)ru.ru_utime.tv_sec + 1e-6 * (double)ru.ru_utime.tv_usec + (double)ru.ru_stime.tv_sec +
         1e-6 * (double)ru.ru_stime.tv_usec;
}

void FsiFormatSeconds(double s, char buf[], size_t len)
{
  if (s < 100) snprintf(buf, len, "%.2g s", s);
  else if (s < 6000) snprintf(buf, len, "%.1f min", s / 60);
  else snprintf(buf, len, "%.1f h", s / 3600);
}
