static const char help[] =
  "fsi-windkessel: the periodic outlet pressure that a case's inflow gives with its Windkessel outlets,\n"
  "and the R and C that put it in a target range (fluid/wknetwork.h). Reads the case's fluid: keys.\n"
  "Usage: fsi-windkessel CASE.yaml [-target LO,HI (mmHg)] [-split S1,S2,...|area|murray (the outlets' flow shares:\n"
  "       given, or by the outlets' areas A, or by A^(3/2), Murray's law, from the case's fluid mesh)]\n"
  "       [-proximal_fraction B (R_p / (R_p + R_d) of the tuned outlets; default 0, RC)] [-json FILE]\n"
  "       [-inflow_only (the inflow's mean, period and modes, for scripts: cases/ica/study)]\n"
  "       [any -fluid_... option, as for fsi-fluid]\n";

#include "fluidimpl.h"
#include "fsimesh.h"
#include "wknetwork.h"
#include <stdlib.h>

#define MMHG 133.322387415

/* The outlets that are Windkessels, and the case's own flow shares R_eq / R_o. */
typedef struct {
  PetscInt n;
  PetscInt index[FLUID_MAX_OUTLETS];
  FsiWindkessel wk[FLUID_MAX_OUTLETS];
  PetscReal share[FLUID_MAX_OUTLETS];
} Network;

static PetscErrorCode NetworkFromFluid(FluidSolver fs, Network *net)
{
  PetscReal g = 0;

  PetscFunctionBeginUser;
  net->n = 0;
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    if (fs->outlet[o].model == FLUID_OUTLET_TRACTION) continue;
    net->index[net->n] = o;
    net->wk[net->n++]  = fs->outlet[o].wk;
  }
  PetscCheck(net->n, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "no Windkessel outlet in %s: fluid: {<outlet>: {model: rc|rcr, ...}} (a zero-traction outlet has no pressure to predict)",
             FsiCaseFile());
  PetscCheck(net->n == fs->noutlets, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "%s has a zero-traction outlet beside its Windkessels: the parallel-network estimate needs every outlet a Windkessel",
             FsiCaseFile());
  for (PetscInt o = 0; o < net->n; o++) g += 1.0 / (net->wk[o].r_proximal + net->wk[o].r_distal);
  for (PetscInt o = 0; o < net->n; o++) net->share[o] = 1.0 / (net->wk[o].r_proximal + net->wk[o].r_distal) / g;
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode PrintRange(FluidSolver fs, const Network *net, PetscReal t0, PetscBool own, FILE *json, const char *key)
{
  PetscReal pmin, tmin, pmax, tmax, pmean, p0;

  PetscFunctionBeginUser;
  PetscCall(FsiWindkesselNetworkRange(net->n, net->wk, &fs->inlet.wave, fs->inlet.q_mean, &pmin, &tmin, &pmax, &tmax, &pmean));
  PetscCall(FsiWindkesselNetworkPressure(net->n, net->wk, &fs->inlet.wave, fs->inlet.q_mean, t0, &p0));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD,
                        "  periodic pressure %.2f to %.2f mmHg (%.1f to %.1f Pa; lowest at t = %.4f s, highest at %.4f s), mean %.2f mmHg\n"
                        "  at the start, t = %.4f s: p = %.1f Pa; initial_pressure (the state at zero flow, p - R_p Q):",
                        (double)(pmin / MMHG), (double)(pmax / MMHG), (double)pmin, (double)pmax, (double)tmin, (double)tmax,
                        (double)(pmean / MMHG), (double)t0, (double)p0));
  for (PetscInt o = 0; o < net->n; o++) {
    PetscReal pi;
    PetscCall(FsiWindkesselNetworkOutletFlow(net->n, net->wk, o, &fs->inlet.wave, fs->inlet.q_mean, t0, NULL, &pi));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %.1f Pa (%s)", (double)pi, fs->outlet[net->index[o]].name));
  }
  if (own && fs->initial == FLUID_INITIAL_FILE) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "; the case starts from a state file, which holds its outlets' pressures"));
  else if (own) { /* the case's own initial pressures, for comparison */
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "; the case's:"));
    for (PetscInt o = 0; o < net->n; o++) PetscCall(PetscPrintf(PETSC_COMM_WORLD, " %.1f Pa (%s)", (double)fs->outlet[net->index[o]].p_n, fs->outlet[net->index[o]].name));
  }
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "\n"));
  if (json)
    fprintf(json, "  \"%s\": {\"p_min_pa\": %.17g, \"p_max_pa\": %.17g, \"p_mean_pa\": %.17g, \"t_min_s\": %.17g, \"t_max_s\": %.17g, \"p_start_pa\": %.17g},\n",
            key, (double)pmin, (double)pmax, (double)pmean, (double)tmin, (double)tmax, (double)p0);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The area of each outlet of the network: the sum of its faces' areas in the case's fluid mesh. */
static PetscErrorCode OutletAreas(FluidSolver fs, const Network *net, PetscReal area[])
{
  const char *groups[FLUID_MAX_OUTLETS];
  DM dm;

  PetscFunctionBeginUser;
  for (PetscInt o = 0; o < net->n; o++) groups[o] = fs->outlet[net->index[o]].name;
  PetscCall(FsiMeshLoad(PETSC_COMM_WORLD, fs->mesh_file, net->n, groups, &dm));
  for (PetscInt o = 0; o < net->n; o++) {
    PetscInt nf, *faces, nv, verts[FSI_MESH_MAX_CELL_VERTICES];
    PetscReal x[3 * FSI_MESH_MAX_CELL_VERTICES], a = 0;
    PetscCall(FsiMeshGetGroupFaces(dm, groups[o], &nf, &faces));
    for (PetscInt f = 0; f < nf; f++) {
      PetscReal u[3], v[3], c[3];
      PetscCall(FsiMeshGetPointVertices(dm, faces[f], &nv, verts, x));
      PetscCheck(nv == 3 || nv == 4, PETSC_COMM_SELF, PETSC_ERR_SUP, "outlet %s of %s: a face with %" PetscInt_FMT " vertices", groups[o], fs->mesh_file, nv);
      for (int d = 0; d < 3; d++) { /* a triangle: (x1 - x0) x (x2 - x0) / 2; a quadrilateral: its diagonals' */
        u[d] = nv == 3 ? x[3 + d] - x[d] : x[6 + d] - x[d];
        v[d] = nv == 3 ? x[6 + d] - x[d] : x[9 + d] - x[3 + d];
      }
      c[0] = u[1] * v[2] - u[2] * v[1], c[1] = u[2] * v[0] - u[0] * v[2], c[2] = u[0] * v[1] - u[1] * v[0];
      a += 0.5 * PetscSqrtReal(c[0] * c[0] + c[1] * c[1] + c[2] * c[2]);
    }
    PetscCall(PetscFree(faces));
    PetscCallMPI(MPI_Allreduce(&a, &area[o], 1, MPIU_REAL, MPIU_SUM, PETSC_COMM_WORLD));
  }
  PetscCall(DMDestroy(&dm));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* -split: the shares of the outlets (normalised), given as numbers or by a rule on their areas. */
static PetscErrorCode SplitShares(FluidSolver fs, const Network *net, const char text[], PetscReal split[], FILE *json)
{
  PetscReal s = 0;

  PetscFunctionBeginUser;
  if (!strcmp(text, "area") || !strcmp(text, "murray")) {
    PetscReal area[FLUID_MAX_OUTLETS], e = strcmp(text, "area") ? 1.5 : 1.0;
    PetscCall(OutletAreas(fs, net, area));
    for (PetscInt o = 0; o < net->n; o++) {
      split[o] = PetscPowReal(area[o], e);
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  %-12s area %.6e m^2 (radius of that circle %.4e m)\n", fs->outlet[net->index[o]].name, (double)area[o],
                            (double)PetscSqrtReal(area[o] / PETSC_PI)));
      if (json) fprintf(json, "  \"area_%s\": %.17g,\n", fs->outlet[net->index[o]].name, (double)area[o]);
    }
  } else {
    const char *p = text;
    PetscInt    n = 0;
    while (*p) {
      char  *end;
      double v = strtod(p, &end);
      PetscCheck(end != p && (*end == ',' || !*end), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                 "-split %s: shares S1,S2,... (numbers, in the order of fluid: {outlets}), area or murray", text);
      PetscCheck(n < FLUID_MAX_OUTLETS, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-split %s: more than %d shares", text, FLUID_MAX_OUTLETS);
      split[n++] = (PetscReal)v;
      p          = *end ? end + 1 : end;
    }
    PetscCheck(n == net->n, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-split: %" PetscInt_FMT " shares for %" PetscInt_FMT " outlets", n, net->n);
  }
  for (PetscInt o = 0; o < net->n; o++) {
    PetscCheck(split[o] > 0, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-split: share %.4f of outlet %s must be positive", (double)split[o], fs->outlet[net->index[o]].name);
    s += split[o];
  }
  for (PetscInt o = 0; o < net->n; o++) split[o] /= s;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* A command-line option that nothing read (a typo of -target, say) is an error; the framework's keys
 * (a run's command line pasted here: -time_steps, the solver options) are not. */
static PetscErrorCode CheckCommandLineLeft(void)
{
  PetscInt n;
  char **names, **values, bad[256] = "";

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsLeftGet(NULL, &n, &names, &values));
  for (PetscInt i = 0; i < n && !bad[0]; i++) {
    static const char *const framework[] = {"fluid_", "solid_", "meshmotion_", "cpl_", "time_", "launch_", "output", "scene", NULL};
    PetscBool known = PETSC_FALSE;
    for (int j = 0; framework[j]; j++)
      if (!strncmp(names[i], framework[j], strlen(framework[j]))) known = PETSC_TRUE;
    if (!known && !strcmp(FsiOptionOrigin(names[i]), "on the command line")) PetscCall(PetscStrncpy(bad, names[i], sizeof bad));
  }
  PetscCall(PetscOptionsLeftRestore(NULL, &n, &names, &values));
  PetscCheck(!bad[0], PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "unknown option -%s on the command line (fsi-windkessel takes -target, -split, -proximal_fraction, -json, -inflow_only and the case's keys)", bad);
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* The -json file, on rank 0 only (the figures are the same on every rank); NULL elsewhere or without -json. */
static PetscErrorCode OpenJson(const char path[], PetscMPIInt rank, FILE **json)
{
  PetscFunctionBeginUser;
  *json = NULL;
  if (!path[0] || rank) PetscFunctionReturn(PETSC_SUCCESS);
  *json = fopen(path, "w");
  PetscCheck(*json, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "-json %s: cannot write it", path);
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode Run(void)
{
  FluidSolver fs;
  Network net;
  PetscReal target[3], split[FLUID_MAX_OUTLETS], beta = 0, t0 = 0, qmin, qmax;
  PetscInt ntarget = 3; /* room for a third value, so that one is an error */
  char splittext[1024] = "";
  PetscBool tune, have_split, have_beta, set, inflow_only = PETSC_FALSE;
  char jsonpath[PETSC_MAX_PATH_LEN] = "";
  FILE *json = NULL;
  const char *cf = FsiCaseFile();
  PetscMPIInt rank;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCheck(cf, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "no case file: usage fsi-windkessel CASE.yaml [-target LO,HI] [-split S1,S2,...]");
  PetscCall(PetscOptionsGetRealArray(NULL, NULL, "-target", target, &ntarget, &tune));
  PetscCheck(!tune || ntarget == 2, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-target LO,HI: two pressures in mmHg, got %" PetscInt_FMT, ntarget);
  PetscCheck(!tune || (target[0] > 0 && target[1] > target[0]), PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "-target %.4f,%.4f: LO and HI in mmHg with 0 < LO < HI", (double)target[0], (double)target[1]);
  PetscCall(PetscOptionsGetString(NULL, NULL, "-split", splittext, sizeof splittext, &have_split));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-proximal_fraction", &beta, &have_beta));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-json", jsonpath, sizeof jsonpath, &set));
  PetscCall(PetscOptionsGetBool(NULL, NULL, "-inflow_only", &inflow_only, NULL));
  PetscCheck(!have_split || tune, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-split is for tuning: give -target LO,HI too");
  PetscCheck(!have_beta || tune, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "-proximal_fraction is for tuning: give -target LO,HI too");

  PetscCall(FluidSolverCreate(PETSC_COMM_WORLD, &fs));
  PetscCall(FluidSolverSetFromOptions(fs));
  PetscCall(CheckCommandLineLeft());
  PetscCheck(fs->inlet.profile != FLUID_INLET_TRACTION, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "the inlet of %s is a traction (a pressure): there is no inflow to predict the outlets' pressure from", cf);
  if (!fs->inlet.have_waveform) { /* a steady inflow: the waveform q = 1 */
    PetscCall(FsiWaveformSetCoefficients(0, NULL, NULL, 1.0, &fs->inlet.wave));
  }
  if (inflow_only) {
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: %s: inflow mean %.6e m^3/s, period %.10g s, %" PetscInt_FMT " Fourier modes%s\n", FsiGetName(), cf,
                          (double)fs->inlet.q_mean, (double)fs->inlet.wave.period, fs->inlet.wave.nmodes, fs->inlet.have_waveform ? "" : " (steady)"));
    PetscCall(OpenJson(jsonpath, rank, &json));
    if (json) {
      fprintf(json, "{\n  \"inflow\": {\"q_mean_m3_s\": %.17g, \"period_s\": %.17g, \"modes\": %" PetscInt_FMT ", \"steady\": %s}\n}\n", (double)fs->inlet.q_mean,
              (double)fs->inlet.wave.period, fs->inlet.wave.nmodes, fs->inlet.have_waveform ? "false" : "true");
      fclose(json);
    }
    PetscCall(FluidSolverDestroy(&fs));
    PetscFunctionReturn(PETSC_SUCCESS);
  }
  PetscCall(NetworkFromFluid(fs, &net));
  if (fs->start_time_set) t0 = fs->start_time;
  else PetscCall(FsiGetStartTime(&t0, &set));
  PetscCall(FsiWaveformRange(&fs->inlet.wave, &qmin, NULL, &qmax, NULL));
  PetscCall(OpenJson(jsonpath, rank, &json));
  if (json) fprintf(json, "{\n");
  if (fs->inlet.wave.nmodes)
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: %s\n  inflow: mean %.4e m^3/s, %" PetscInt_FMT " Fourier modes, period %.4f s, Q from %.3f to %.3f of the mean\n",
                          FsiGetName(), cf, (double)fs->inlet.q_mean, fs->inlet.wave.nmodes, (double)fs->inlet.wave.period, (double)qmin, (double)qmax));
  else PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s: %s\n  inflow: steady, %.4e m^3/s\n", FsiGetName(), cf, (double)fs->inlet.q_mean));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  %" PetscInt_FMT " Windkessel outlet%s (the vessel's own resistance left out)%s:\n", net.n, net.n > 1 ? "s" : "",
                        net.n > 1 ? ", in parallel at one pressure" : ""));
  for (PetscInt o = 0; o < net.n; o++) {
    const FsiWindkessel *wk = &net.wk[o];
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "    %-12s %s  R %.4e%s Pa s/m^3, C %.4e m^3/Pa, R_d C %.4f s, mean flow share %.2f%%\n",
                          fs->outlet[net.index[o]].name, FsiWindkesselTypes[wk->type], (double)(wk->r_proximal + wk->r_distal),
                          wk->type == FSI_WINDKESSEL_RCR ? " (R_p + R_d)" : "", (double)wk->capacitance, (double)(wk->r_distal * wk->capacitance),
                          (double)(100 * net.share[o])));
  }
  PetscCall(PrintRange(fs, &net, t0, PETSC_TRUE, json, "case"));
  if (tune) {
    PetscReal r_eq, tau, p_lo = target[0] * MMHG, p_hi = target[1] * MMHG, p_d = net.wk[0].p_distal;
    Network tuned = net;

    if (!have_beta) { /* the case's own fraction when every outlet has one and the same */
      PetscReal b0 = net.wk[0].r_proximal / (net.wk[0].r_proximal + net.wk[0].r_distal);
      PetscBool same = PETSC_TRUE;
      for (PetscInt o = 1; o < net.n; o++)
        if (PetscAbsReal(net.wk[o].r_proximal / (net.wk[o].r_proximal + net.wk[o].r_distal) - b0) > 1e-12) same = PETSC_FALSE;
      PetscCheck(same, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
                 "the outlets of %s have different proximal fractions R_p / (R_p + R_d): give the tuned one with -proximal_fraction B", cf);
      beta = b0;
    }
    if (have_split) {
      PetscCall(SplitShares(fs, &net, splittext, split, json));
    } else
      for (PetscInt o = 0; o < net.n; o++) split[o] = net.share[o];
    PetscCall(FsiWindkesselTune(&fs->inlet.wave, fs->inlet.q_mean, beta, p_d, p_lo, p_hi, &r_eq, &tau));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "tuned for %.1f to %.1f mmHg: R_eq %.6e Pa s/m^3, R_d C %.6f s, proximal fraction %.4f; paste under fluid:\n",
                          (double)target[0], (double)target[1], (double)r_eq, (double)tau, (double)beta));
    for (PetscInt o = 0; o < net.n; o++) {
      PetscReal r = r_eq / split[o], rp = beta * r, rd = (1 - beta) * r, c = tau / rd;
      PetscCall(FsiWindkesselSetUp(beta > 0 ? FSI_WINDKESSEL_RCR : FSI_WINDKESSEL_RC, rp, c, rd, p_d, net.wk[o].scheme, net.wk[o].name, &tuned.wk[o]));
      tuned.share[o] = split[o];
    }
    {
      for (PetscInt o = 0; o < net.n; o++) {
        const FsiWindkessel *wk = &tuned.wk[o];
        PetscReal p0; /* the capacitor's pressure at t0: the fluid starts the outlet's state at zero flow */
        PetscCall(FsiWindkesselNetworkOutletFlow(tuned.n, tuned.wk, o, &fs->inlet.wave, fs->inlet.q_mean, t0, NULL, &p0));
        if (beta > 0)
          PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  %s:\n    model: rcr\n    proximal_resistance: %.6e\n    distal_resistance: %.6e\n    capacitance: %.6e\n    initial_pressure: %.1f\n",
                                fs->outlet[net.index[o]].name, (double)wk->r_proximal, (double)wk->r_distal, (double)wk->capacitance, (double)p0));
        else
          PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  %s:\n    model: rc\n    resistance: %.6e\n    capacitance: %.6e\n    initial_pressure: %.1f\n",
                                fs->outlet[net.index[o]].name, (double)wk->r_distal, (double)wk->capacitance, (double)p0));
        if (json)
          fprintf(json, "  \"tuned_%s\": {\"proximal_resistance\": %.17g, \"distal_resistance\": %.17g, \"capacitance\": %.17g, \"initial_pressure\": %.17g, \"share\": %.17g},\n",
                  fs->outlet[net.index[o]].name, (double)wk->r_proximal, (double)wk->r_distal, (double)wk->capacitance, (double)p0, (double)split[o]);
      }
    }
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  with these:\n"));
    PetscCall(PrintRange(fs, &tuned, t0, PETSC_FALSE, json, "tuned"));
    PetscCall(PetscPrintf(PETSC_COMM_WORLD, "  (a run lies up to ~3%% off this: the vessel's own resistance, and the discrete inflow's deficit in early systole; leave a margin)\n"));
  }
  if (json) {
    fprintf(json, "  \"outlets\": %" PetscInt_FMT ",\n  \"start_time_s\": %.17g\n}\n", net.n, (double)t0);
    fclose(json);
  }
  PetscCall(FluidSolverDestroy(&fs));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  PetscErrorCode ierr;

  for (int i = 1; i < argc; i++) /* --help, -h: the tool's text alone (PETSc's -help adds every option PETSc has) */
    if (!strcmp(argv[i], "--help") || !strcmp(argv[i], "-h")) {
      fputs(help, stdout);
      return 0;
    }
  ierr = FsiInitialize(&argc, &argv, FSI_ROLE_FLUID, "fsi-windkessel", help);
  if (!ierr) ierr = Run();
  if (ierr) FsiAbort(ierr);
  ierr = FsiFinalize();
  return ierr ? 1 : 0;
}
