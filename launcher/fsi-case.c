/* fsi-case: reads a case file, checks it, and prints the mpirun MPMD command of its scene (the
 * arguments separated by NUL bytes) for fsirun. Every problem that can be seen before a solver
 * starts is reported here, as one line `error: fsirun: <what> (<where>)`:
 *   - a key that no part of the framework owns (keys under fluid_, solid_, meshmotion_ and cpl_ are
 *     checked by the component that owns them, when it starts);
 *   - a value of the wrong type for a key the launcher reads;
 *   - a file named by a key ending in `mesh` or `file` that does not exist (relative paths are
 *     relative to the case file's folder);
 *   - a scene without the components it needs, or a launch executable that is not there.
 *
 * Scenes (DESIGN.md): which effects the case calls for decides which executables run.
 *   rigid       fsi-fluid alone (its own time loop)
 *   elastic     fsi-coupler + fsi-fluid + fsi-solid + fsi-meshmotion
 *   prescribed  fsi-fluid + fsi-meshmotion (wall motion from a function or file)
 *   solid       fsi-solid alone (given pressure)
 * launch: {<role>: {exe: NAME, ranks: N}} replaces a role's executable (a name in build/bin, or a
 * path: relative to the case file's folder, or on the command line to the working directory) or its number
 * of ranks; exe: none leaves the role out (e.g. a 1D fluid that needs no mesh
 * motion). */
#include <fsiprotocol.h>
#include <fsistate.h>
#include <limits.h>
#include <stdio.h>
#include <stdlib.h>
#include <string.h>
#include <sys/stat.h>
#include <unistd.h>
#include <fcntl.h>
#include <errno.h>

typedef enum { SCENE_RIGID, SCENE_ELASTIC, SCENE_PRESCRIBED, SCENE_SOLID } Scene;
static const char *const SceneNames[] = {"rigid", "elastic", "prescribed", "solid", "Scene", "SCENE_", NULL};

/* Options that PETSc itself reads anywhere, allowed at the top level of a case or on the command line. */
static const char *const PetscGlobalKeys[] = {"log_view",
                                              "log_view_memory",
                                              "log_trace",
                                              "help",
                                              "options_left",
                                              "options_view",
                                              "malloc_debug",
                                              "malloc_dump",
                                              "malloc_view",
                                              "info",
                                              "on_error_abort",
                                              "on_error_attach_debugger",
                                              "start_in_debugger",
                                              "no_signal_handler",
                                              "fp_trap",
                                              "history",
                                              "memory_view",
                                              "check_pointer_intensity",
                                              NULL};

static const char *Case(void)
{
  return FsiCaseFile() ? FsiCaseFile() : "the command line";
}

/* FsiOptionOrigin of the key launch_<role>_<what> */
static const char *Origin(const char *fmt, const char *role)
{
  char key[64];
  snprintf(key, sizeof key, fmt, role);
  return FsiOptionOrigin(key);
}

static PetscErrorCode FindExecutable(const char bindir[], const char role[], const char name[], char path[], size_t len)
{
  struct stat st;

  PetscFunctionBeginUser;
  if (strchr(name, '/')) {
    if (name[0] == '/')
      snprintf(path, len, "%s", name);
    else { /* relative: in the case file to its folder (as its files are), on the command line to the working directory */
      char cwd[PETSC_MAX_PATH_LEN / 2], rel[PETSC_MAX_PATH_LEN];
      PetscCheck(getcwd(cwd, sizeof cwd), PETSC_COMM_SELF, PETSC_ERR_SYS, "cannot read the working directory");
      if (strcmp(Origin("launch_%s_exe", role), "on the command line")) PetscCall(FsiResolvePath(name, rel, sizeof rel));
      else snprintf(rel, sizeof rel, "%s", name);
      if (rel[0] == '/') snprintf(path, len, "%.4000s", rel);
      else snprintf(path, len, "%s/%.2000s", cwd, rel);
    }
  } else
    snprintf(path, len, "%.2000s/%.2000s", bindir, name);
  PetscCheck(
      !stat(path, &st) && S_ISREG(st.st_mode) && !access(path, X_OK), PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN,
      "launch_%s_exe = %s %s: no such executable (%s); build it, or name one that speaks the coupling protocol",
      role, name, Origin("launch_%s_exe", role), path);
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscBool IsGlobalKey(const char *key)
{
  for (int i = 0; PetscGlobalKeys[i]; i++)
    if (!strcmp(key, PetscGlobalKeys[i])) return PETSC_TRUE;
  return PETSC_FALSE;
}

/* The case file's own recipe for a missing file, a comment line "# Mesh: gmsh ... -o FILE" (cases/make-meshes
   runs them), as a hint for the message; "" if it has none. */
static void MeshHint(const char *file, char hint[], size_t len)
{
  char line[2048];
  FILE *f = FsiCaseFile() ? fopen(FsiCaseFile(), "r") : NULL;

  hint[0] = 0;
  if (!f) return;
  while (fgets(line, sizeof line, f)) {
    const char *o = strstr(line, " -o ");
    size_t n;
    if (strncmp(line, "# Mesh: gmsh ", 13) || !o) continue;
    o += 4;
    n = strcspn(o, " \t\n");
    if (n != strlen(file) || strncmp(o, file, n)) continue;
    line[strcspn(line, "\n")] = 0;
    {
      /* cases/make-meshes makes the meshes of the cases beside it: name it only for those */
      char tool[PETSC_MAX_PATH_LEN + 32];
      const char *slash = strrchr(FsiCaseFile(), '/');
      snprintf(tool, sizeof tool, "%.*s../make-meshes", slash ? (int)(slash - FsiCaseFile() + 1) : 0, FsiCaseFile());
      snprintf(hint, len, "; make it %sin the case file's folder with: %s", access(tool, X_OK) ? "" : "with cases/make-meshes, or ", line + 8);
    }
    break;
  }
  fclose(f);
}

/* Whether a component the scene starts reads the file key: the keys of a component it does not start
   are not checked (a rigid scene ignores solid: and cpl:, so that one case file serves both scenes);
   the mesh motion reads the fluid's mesh. */
static PetscBool FileKeyRead(const char *name, const PetscBool need[])
{
  if (!strncmp(name, "fluid_", 6)) return need[FSI_ROLE_FLUID] || need[FSI_ROLE_MESHMOTION];
  if (!strncmp(name, "solid_", 6)) return need[FSI_ROLE_SOLID];
  if (!strncmp(name, "meshmotion_", 11)) return need[FSI_ROLE_MESHMOTION];
  if (!strncmp(name, "cpl_", 4)) return need[FSI_ROLE_COUPLER];
  return PETSC_TRUE;
}

/* Every file a case names, for a component the scene starts, must exist before anything starts. */
static PetscErrorCode CheckFiles(const PetscBool need[])
{
  PetscInt n;
  char **names, **values;

  PetscFunctionBeginUser;
  /* PetscOptionsLeftGet lists unused options only; files are under component prefixes, which the
     launcher never reads, so all of them are in that list */
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  for (PetscInt i = 0; i < n; i++) {
    PetscBool is_file = FsiIsFileKey(names[i]);
    char path[PETSC_MAX_PATH_LEN], hint[2200];
    struct stat st;
    if (!is_file || !values[i] || !values[i][0] || !FileKeyRead(names[i], need)) continue;
    PetscCall(FsiResolvePath(values[i], path, sizeof path));
    if (!stat(path, &st)) continue;
    MeshHint(values[i], hint, sizeof hint);
    SETERRQ(PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "%s = %s %s: no such file (%s)%s", names[i], values[i],
            FsiOptionOrigin(names[i]), path, hint);
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The top-level keys the launcher owns besides launch_<role>_exe|ranks (continue_from and
   checkpoint_interval every component reads too: common/fsistate.h). */
static const char *const LauncherKeys[] = {"scene", "output", "time_dt", "time_steps", "time_start", "continue_from", "checkpoint_interval", NULL};

/* The launcher's keys given without a value (`-time_steps` as the last word): PETSc takes them as
   not set, and the run would be said to miss what the case file does give. */
static PetscErrorCode CheckValuesGiven(void)
{
  PetscFunctionBeginUser;
  for (int i = 0; LauncherKeys[i]; i++) {
    char      opt[64], value[8];
    PetscBool has, set;
    snprintf(opt, sizeof opt, "-%s", LauncherKeys[i]);
    PetscCall(PetscOptionsHasName(NULL, NULL, opt, &has));
    if (!has) continue;
    PetscCall(PetscOptionsGetString(NULL, NULL, opt, value, sizeof value, &set));
    PetscCheck(set && value[0], PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "%s %s has no value", LauncherKeys[i], FsiOptionOrigin(LauncherKeys[i]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The output folder can be made (or is one): tried by making the missing levels and removing them
   again, since a writability test cannot tell (root may "write" into /proc). Otherwise every process
   of the job would fail on it, each with its own line. */
static PetscErrorCode CheckOutputFolder(const char out[])
{
  struct stat st;
  char        path[PETSC_MAX_PATH_LEN];
  size_t      made[PETSC_MAX_PATH_LEN / 2]; /* where each level this made ends in path */
  int         nmade = 0, err = 0;

  PetscFunctionBeginUser;
  if (!stat(out, &st)) {
    PetscCheck(S_ISDIR(st.st_mode), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "output %s %s is a file, not a folder", out, FsiOptionOrigin("output"));
    int e = access(out, W_OK | X_OK) ? errno : 0;
    PetscCheck(!e, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "output folder %s %s: cannot write in it (%s)", out, FsiOptionOrigin("output"), strerror(e));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  snprintf(path, sizeof path, "%s", out);
  for (char *c = path + 1;; c++) { /* each level from the top: mkdir -p, noting what it made */
    char keep = *c;
    if (keep != '/' && keep) continue;
    *c = 0;
    if (stat(path, &st)) {
      if (mkdir(path, 0755)) {
        err = errno;
        *c = keep;
        break;
      }
      made[nmade++] = (size_t)(c - path);
    } else if (!S_ISDIR(st.st_mode)) {
      err = ENOTDIR;
      *c = keep;
      break;
    }
    *c = keep;
    if (!keep) break;
  }
  for (int k = nmade - 1; k >= 0; k--) { /* the deepest first */
    path[made[k]] = 0;
    rmdir(path);
  }
  PetscCheck(!err, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "output folder %s %s cannot be made: %s", out, FsiOptionOrigin("output"), strerror(err));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The keys the launcher owns: scene, output, time_dt, time_steps, time_start, launch_<role>_exe|ranks,
   and the keys every component reads: continue_from, checkpoint_interval (common/fsistate.h); NULL-ended,
   made once. */
static const char *const *AllLauncherKeys(void)
{
  static char        launch[2 * FSI_NUM_ROLES][64];
  static const char *all[sizeof LauncherKeys / sizeof LauncherKeys[0] + 2 * FSI_NUM_ROLES];
  if (!all[0]) {
    int n = 0;
    for (int i = 0; LauncherKeys[i]; i++) all[n++] = LauncherKeys[i];
    for (int r = 0; r < FSI_NUM_ROLES; r++) {
      snprintf(launch[2 * r], sizeof launch[0], "launch_%s_exe", FsiRoleNames[r]);
      snprintf(launch[2 * r + 1], sizeof launch[0], "launch_%s_ranks", FsiRoleNames[r]);
      all[n++] = launch[2 * r];
      all[n++] = launch[2 * r + 1];
    }
    all[n] = NULL;
  }
  return all;
}

static PetscBool IsLauncherKey(const char *key)
{
  for (const char *const *k = AllLauncherKeys(); *k; k++)
    if (!strcmp(key, *k)) return PETSC_TRUE;
  return PETSC_FALSE;
}

static PetscErrorCode CheckTopLevelKeys(void)
{
  static const char *const owned[] = {"fluid_", "solid_", "meshmotion_", "cpl_", NULL};
  PetscInt n;
  char **names, **values;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  for (PetscInt i = 0; i < n; i++) {
    PetscBool ok = IsGlobalKey(names[i]) || IsLauncherKey(names[i]);
    for (int j = 0; owned[j] && !ok; j++)
      ok = !strncmp(names[i], owned[j], strlen(owned[j])) ? PETSC_TRUE : PETSC_FALSE;
    if (!ok) {
      /* the nearest top-level key (-timesteps, -time_step), or the hint for -key=value */
      char near[64], hint[160] = "";
      FsiKeyNearest(names[i], AllLauncherKeys(), near, sizeof near);
      if (strchr(names[i], '='))
        snprintf(hint, sizeof hint, "; a value follows its key after a space: -%.*s VALUE", (int)(strchr(names[i], '=') - names[i]), names[i]);
      else if (near[0])
        snprintf(hint, sizeof hint, "; did you mean %s?", near);
      SETERRQ(PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
              "unknown key %s %s: no part of the framework uses it (top-level keys: scene, output, time: {dt, "
              "steps, start}, launch: {<role>: {exe, ranks}}, continue_from, checkpoint_interval; component keys go under fluid:, solid:, meshmotion:, cpl:)%s",
              names[i], FsiOptionOrigin(names[i]), hint);
    }
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Every word after the case file is an option (-key) or the value of the option before it: a word
   without its dash (`time_steps 3`) or a second case file would otherwise pass on to the components,
   which ignore it, and the run would go with the case's value unasked. A word that reads as a number
   (-1e6) is a value, not a key. */
static PetscBool IsNumber(const char *a)
{
  char *end;
  if (!a[0]) return PETSC_FALSE;
  (void)strtod(a, &end);
  return *end == 0 ? PETSC_TRUE : PETSC_FALSE;
}

static PetscErrorCode CheckStrayArguments(int argc, char **argv)
{
  PetscBool after_key = PETSC_FALSE, seen_case = PETSC_FALSE;

  PetscFunctionBeginUser;
  for (int i = 1; i < argc; i++) {
    const char *a = argv[i];
    if (!seen_case && !strcmp(a, FsiCaseFile())) {
      seen_case = PETSC_TRUE;
      after_key = PETSC_FALSE;
      continue;
    }
    if (a[0] == '-' && !IsNumber(a)) {
      after_key = PETSC_TRUE;
      continue;
    }
    if (after_key) { /* the value of the option before */
      after_key = PETSC_FALSE;
      continue;
    }
    PetscCheck(!FsiIsCaseFileName(a), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "a second case file %s on the command line (after %s): fsirun runs one case; give options as -key value", a,
               i > 1 ? argv[i - 1] : FsiCaseFile());
    PetscCheck(PETSC_FALSE, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "stray word \"%s\" on the command line (after %s): options start with '-' (e.g. -%s VALUE), and an option "
               "takes one value",
               a, i > 1 ? argv[i - 1] : FsiCaseFile(), a);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode Run(int argc, char **argv)
{
  static const FsiRole order[] = {FSI_ROLE_COUPLER, FSI_ROLE_FLUID, FSI_ROLE_SOLID, FSI_ROLE_MESHMOTION};
  Scene scene;
  PetscBool set, need[FSI_NUM_ROLES] = {PETSC_FALSE};
  char bindir[PETSC_MAX_PATH_LEN], exe[FSI_NUM_ROLES][PETSC_MAX_PATH_LEN], output[PETSC_MAX_PATH_LEN];
  PetscInt ranks[FSI_NUM_ROLES], total = 0, steps;
  PetscReal dt;
  long ncores = sysconf(_SC_NPROCESSORS_ONLN);
  ssize_t l;

  PetscFunctionBeginUser;
  PetscCheck(FsiCaseFile(), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "no case file: usage fsirun CASE.yaml [--dry-run] [options]");
  PetscCall(CheckStrayArguments(argc, argv));
  l = readlink("/proc/self/exe", bindir, sizeof bindir - 1);
  PetscCheck(l > 0, PETSC_COMM_SELF, PETSC_ERR_SYS, "cannot find the folder of fsi-case");
  bindir[l]             = 0;
  *strrchr(bindir, '/') = 0;

  /* a typo first: a misspelt key would otherwise show up as a missing one */
  PetscCall(CheckTopLevelKeys());
  PetscCall(CheckValuesGiven());
  PetscCall(PetscOptionsGetEnum(NULL, NULL, "-scene", SceneNames, (PetscEnum *)&scene, &set));
  PetscCheck(set, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "the case has no scene: key scene: rigid | elastic | prescribed | solid in %s", Case());
  PetscCall(PetscOptionsGetString(NULL, NULL, "-output", output, sizeof output, &set));
  PetscCheck(set && output[0], PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "the case has no output folder: key output in %s",
             Case());
  PetscCall(CheckOutputFolder(output));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_dt", &dt, &set));
  PetscCheck(set, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "the case has no time step: key time: {dt: ...} in %s",
             Case());
  PetscCheck(dt > 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "time_dt = %g %s: the time step must be positive",
             (double)dt, FsiOptionOrigin("time_dt"));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-time_steps", &steps, &set));
  PetscCheck(set, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "the case has no number of steps: key time: {steps: ...} in %s", Case());
  PetscCheck(steps >= 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
             "time_steps = %" PetscInt_FMT " %s must not be negative", steps, FsiOptionOrigin("time_steps"));

  switch (scene) {
  case SCENE_RIGID:
    need[FSI_ROLE_FLUID] = PETSC_TRUE;
    break;
  case SCENE_ELASTIC:
    need[FSI_ROLE_COUPLER] = need[FSI_ROLE_FLUID] = need[FSI_ROLE_SOLID] = need[FSI_ROLE_MESHMOTION] = PETSC_TRUE;
    break;
  case SCENE_PRESCRIBED:
    need[FSI_ROLE_FLUID] = need[FSI_ROLE_MESHMOTION] = PETSC_TRUE;
    break;
  case SCENE_SOLID:
    need[FSI_ROLE_SOLID] = PETSC_TRUE;
    break;
  }
  for (int i = 0; i < FSI_NUM_ROLES; i++) {
    FsiRole r = order[i];
    char key[64], name[PETSC_MAX_PATH_LEN];
    snprintf(name, sizeof name, "fsi-%s", FsiRoleNames[r]);
    ranks[r] = 1;
    snprintf(key, sizeof key, "-launch_%s_exe", FsiRoleNames[r]);
    PetscCall(PetscOptionsGetString(NULL, NULL, key, name, sizeof name, &set));
    if (set && !strcmp(name, "none")) {
      PetscCheck(r == FSI_ROLE_MESHMOTION, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                 "launch_%s_exe = none %s: the %s scene needs a %s", FsiRoleNames[r], Origin("launch_%s_exe", FsiRoleNames[r]), SceneNames[scene],
                 FsiRoleNames[r]);
      need[r] = PETSC_FALSE;
    }
    PetscCheck(!set || need[r] || !strcmp(name, "none"), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "launch_%s_exe = %s %s: the %s scene does not run a %s", FsiRoleNames[r], name, Origin("launch_%s_exe", FsiRoleNames[r]),
               SceneNames[scene], FsiRoleNames[r]);
    snprintf(key, sizeof key, "-launch_%s_ranks", FsiRoleNames[r]);
    PetscCall(PetscOptionsGetInt(NULL, NULL, key, &ranks[r], NULL));
    PetscCheck(ranks[r] >= 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "launch_%s_ranks = %" PetscInt_FMT " %s must be at least 1", FsiRoleNames[r], ranks[r], Origin("launch_%s_ranks", FsiRoleNames[r]));
    PetscCheck(r != FSI_ROLE_COUPLER || ranks[r] == 1, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
               "launch_coupler_ranks = %" PetscInt_FMT " %s: the coupler runs on one process", ranks[r], FsiOptionOrigin("launch_coupler_ranks"));
    if (!need[r]) continue;
    PetscCall(FindExecutable(bindir, FsiRoleNames[r], name, exe[r], sizeof exe[r]));
    total += ranks[r];
  }
  { /* continue_from: the started components' state files are there and share a step (one line before any process starts) */
    char dir[PETSC_MAX_PATH_LEN], state[PETSC_MAX_PATH_LEN + 32];
    PetscCall(PetscOptionsGetString(NULL, NULL, "-continue_from", dir, sizeof dir, &set));
    PetscReal tc = 0;
    PetscBool older = PETSC_FALSE;
    for (int r = 0; set && dir[0] && r < FSI_NUM_ROLES; r++)
      if (need[r]) {
        PetscCall(FsiContinueChoose(dir, need, (FsiRole)r, state, sizeof state, &tc));
        if (strstr(state, "-previous.h5")) older = PETSC_TRUE;
      }
    if (set && dir[0]) {
      char a[PATH_MAX], b[PATH_MAX];
      PetscCheck(!(realpath(dir, a) && realpath(output, b) && !strcmp(a, b)), PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                 "continue_from %s is the output folder too: the continued run would write its CSV and field files over the first run's; give it another output folder (-output DIR)",
                 dir);
      fprintf(stderr, "fsirun: continuing the run of %s from t = %.10g s%s\n", dir, (double)tc,
              older ? " (some components' files from before their last checkpoint: it stopped while writing that one)" : "");
      PetscBool given;
      PetscCall(PetscOptionsHasName(NULL, NULL, "-time_start", &given));
      PetscCheck(!given, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT,
                 "time_start is given %s together with continue_from: a continued run starts at the time of its state files; drop time_start",
                 FsiOptionOrigin("time_start"));
    }
  }
  PetscCall(CheckFiles(need));

  /* the command: mpirun [switches] -np N exe case [options] : ... */
  {
    char casepath[PETSC_MAX_PATH_LEN];
    /* the command goes to file descriptor 3 when fsirun opened it, so that whatever PETSc prints on
       stdout (-log_view, -memory_view, ... at PetscFinalize) never becomes part of the command */
    FILE *o = fcntl(3, F_GETFD) != -1 ? fdopen(3, "w") : stdout;
    PetscCheck(o, PETSC_COMM_SELF, PETSC_ERR_SYS, "cannot write the command");
    if (fcntl(4, F_GETFD) != -1) { /* the output folder, for fsirun's job folder (in it: every process sees it) */
      FILE *d = fdopen(4, "w");
      PetscCheck(d, PETSC_COMM_SELF, PETSC_ERR_SYS, "cannot write the output folder's name");
      fprintf(d, "%s", output);
      fclose(d);
    }
    if (FsiCaseFile()[0] == '/')
      snprintf(casepath, sizeof casepath, "%s", FsiCaseFile());
    else {
      char cwd[PETSC_MAX_PATH_LEN / 2];
      PetscCheck(getcwd(cwd, sizeof cwd), PETSC_COMM_SELF, PETSC_ERR_SYS, "cannot read the working directory");
      snprintf(casepath, sizeof casepath, "%s/%s", cwd, FsiCaseFile());
    }
    fprintf(o, "mpirun%c", 0);
    if (geteuid() == 0) fprintf(o, "--allow-run-as-root%c", 0);
    if (total > ncores) fprintf(o, "--oversubscribe%c", 0);
    fprintf(o, "-q%c", 0);
    /* A job without the coupler (the rigid, prescribed and solid scenes): no grace time before SIGKILL.
       Once a process has ended with a non-zero status, Open MPI's mpirun sends the job SIGCONT, SIGTERM
       and SIGKILL, a second (odls_base_sigkill_timeout) apart, and waits that out even when no other
       process is left: every failed run of the fluid alone paid 2.0 s after its error line (0.4 s with
       0). The grace is for the SIGTERM handler of the coupler, which writes summary.json in it; the
       components' handlers write nothing on SIGTERM (the failing rank wrote its summary before). */
    if (!need[FSI_ROLE_COUPLER]) fprintf(o, "--mca%codls_base_sigkill_timeout%c0%c", 0, 0, 0);
    /* a yield the user chose for Open MPI stays: fsi-solid turns it off only when it is mpirun's own
       (solid/README.md, "Waiting for a core") */
    if (getenv("OMPI_MCA_mpi_yield_when_idle")) fprintf(o, "-x%cFSI_MPI_YIELD=user%c", 0, 0);
    for (int i = 0, first = 1; i < FSI_NUM_ROLES; i++) {
      FsiRole r = order[i];
      if (!need[r]) continue;
      if (!first) fprintf(o, ":%c", 0);
      first = 0;
      fprintf(o, "-np%c%" PetscInt_FMT "%c%s%c%s%c", 0, ranks[r], 0, exe[r], 0, casepath, 0);
      for (int a = 1; a < argc; a++)
        if (strcmp(argv[a], FsiCaseFile())) fprintf(o, "%s%c", argv[a], 0);
    }
    fflush(o);
    if (o != stdout) fclose(o);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr =
      FsiInitialize(&argc, &argv, FSI_ROLE_COUPLER, "fsirun", "fsirun CASE.yaml [--dry-run] [options]\n");
  if (!ierr) ierr = Run(argc, argv);
  if (ierr) FsiAbort(ierr);
  return FsiFinalize() ? 1 : 0;
}
