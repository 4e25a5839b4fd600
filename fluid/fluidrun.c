/* The fsi-fluid run: the participant loop (rigid scene: its own time loop; coupled: the coupler's
 * commands and the mesh motion from fsi-meshmotion), CSV and HDF5 output, summary.json figures. */
#include "fluidimpl.h"
#include "fsimesh.h"
#include "fsioutput.h"
#include "fsimeshlink.h"
#include "fsistate.h"

/* The mesh motion from fsi-meshmotion arrives over the direct intercommunicator with the message of
 * common/fsimeshlink.h: once the global ids of the local vertices (checked against this rank's mesh),
 * then at every ITERATE the displacement at t_{n+1} (from the mesh file's positions) of every local
 * vertex, in local vertex order. */
typedef struct {
  FsiParticipant p;
  MPI_Comm       motion; /* intercommunicator to fsi-meshmotion, or MPI_COMM_NULL */
  PetscReal     *disp;   /* 3 per local vertex */
} FluidMotionLink;

static PetscErrorCode FluidMotionLinkSetUp(FluidSolver fs, FluidMotionLink *l)
{
  DM       dm;
  PetscInt nv;

  PetscFunctionBeginUser;
  PetscCall(FsiParticipantGetPeerComm(l->p, FSI_ROLE_MESHMOTION, &l->motion));
  if (l->motion == MPI_COMM_NULL) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(FluidSolverGetDM(fs, &dm, &nv));
  PetscCall(FsiMeshLinkCheckVertexIds(l->p, l->motion, dm));
  PetscCall(PetscCalloc1(3 * nv, &l->disp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidMotionReceive(FluidSolver fs, FluidMotionLink *l, const FsiStepInfo *info)
{
  DM dm;

  PetscFunctionBeginUser;
  PetscCall(FluidSolverGetDM(fs, &dm, NULL));
  PetscCall(FsiMeshLinkReceiveDisplacement(l->p, l->motion, dm, info->step, info->iteration, l->disp));
  PetscCall(FluidSolverSetMeshDisplacement(fs, l->disp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Wall probes (option wall_probes: axial positions s from the inlet centre along the inflow axis, m):
 * the mean radial displacement, from the mesh file's positions, of the wall nodes within probe_width
 * of each station (inlet and outlet rims left out), per accepted step. It is the displacement the
 * fluid received from fsi-meshmotion, i.e. the solid's interface displacement in an elastic scene.
 * From the times at which the probes peak, the pulse speed (first to last probe). */
#define FLUID_MAX_PROBES FLUID_STATE_MAX_PROBES
typedef struct {
  PetscInt   n, nsteps, cap;
  PetscReal  s[FLUID_MAX_PROBES + 1], width; /* one more: a probe too many is read, to be refused */
  PetscReal *hist; /* nsteps x (1 + n): time, then the probes */
} FluidProbes;

/* max |u| over the wall nodes and the probes' mean radial displacements at the accepted step */
static PetscErrorCode FluidWallDisplacement(FluidSolver fs, FluidProbes *pr, PetscReal *umax, PetscReal radial[])
{
  PetscReal loc[2 * FLUID_MAX_PROBES] = {0}, glob[2 * FLUID_MAX_PROBES], m = 0;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < fs->nwall; i++) {
    PetscInt         v = fs->wall_vertices[i] - fs->vStart;
    const PetscReal *X = &fs->X0[3 * v];
    PetscReal        u[3], r, s, uu = 0;
    for (PetscInt d = 0; d < 3; d++) {
      u[d] = fs->Xn[3 * v + d] - X[d];
      uu += u[d] * u[d];
    }
    m = PetscMax(m, PetscSqrtReal(uu));
    if (fs->on_inlet[v] || fs->on_outlet[v] || pr->n == 0) continue;
    FluidPipeCoordinates(fs, X, &r, &s);
    if (r <= 0) continue;
    for (PetscInt k = 0; k < pr->n; k++) {
      PetscReal ur = 0;
      if (PetscAbsReal(s - pr->s[k]) > pr->width) continue;
      for (PetscInt d = 0; d < 3; d++) ur += u[d] * (X[d] - fs->inlet.centre[d] + s * fs->inlet.normal[d]) / r;
      loc[2 * k] += ur;
      loc[2 * k + 1] += 1;
    }
  }
  PetscCall(MPIU_Allreduce(&m, umax, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  if (pr->n == 0) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCall(MPIU_Allreduce(loc, glob, (PetscMPIInt)(2 * pr->n), MPIU_REAL, MPIU_SUM, fs->comm));
  for (PetscInt k = 0; k < pr->n; k++) {
    PetscCheck(glob[2 * k + 1] > 0, fs->comm, PETSC_ERR_USER_INPUT, "fluid_wall_probes: no wall node within probe_width = %g m of s = %g m (mesh %s)", (double)pr->width, (double)pr->s[k], fs->mesh_file);
    radial[k] = glob[2 * k] / glob[2 * k + 1];
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidProbesRecord(FluidProbes *pr, PetscReal t, const PetscReal radial[])
{
  PetscFunctionBeginUser;
  if (pr->n == 0) PetscFunctionReturn(PETSC_SUCCESS);
  if (pr->nsteps == pr->cap) {
    PetscReal *h;
    pr->cap = PetscMax(64, 2 * pr->cap);
    PetscCall(PetscMalloc1(pr->cap * (1 + pr->n), &h));
    if (pr->nsteps) PetscCall(PetscArraycpy(h, pr->hist, pr->nsteps * (1 + pr->n)));
    PetscCall(PetscFree(pr->hist));
    pr->hist = h;
  }
  pr->hist[(1 + pr->n) * pr->nsteps] = t;
  for (PetscInt k = 0; k < pr->n; k++) pr->hist[(1 + pr->n) * pr->nsteps + 1 + k] = radial[k];
  pr->nsteps++;
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Time of probe k's largest radial displacement (parabola through the largest sample and its two
   neighbours), its value, and the time its displacement first reaches half of that (linear
   interpolation). PETSC_FALSE when the peak is the first or the last sample (not resolved). */
static PetscBool FluidProbePeak(const FluidProbes *pr, PetscInt k, PetscReal *tpeak, PetscReal *upeak, PetscReal *thalf)
{
  const PetscInt   w = 1 + pr->n;
  const PetscReal *h = pr->hist;
  PetscInt         im = 0;
  PetscReal        a, b, c, dt, x = 0;

  for (PetscInt i = 1; i < pr->nsteps; i++)
    if (h[w * i + 1 + k] > h[w * im + 1 + k]) im = i;
  if (im == 0 || im == pr->nsteps - 1 || h[w * im + 1 + k] <= 0) return PETSC_FALSE;
  a  = h[w * (im - 1) + 1 + k];
  b  = h[w * im + 1 + k];
  c  = h[w * (im + 1) + 1 + k];
  dt = (h[w * (im + 1)] - h[w * (im - 1)]) / 2;
  if (a - 2 * b + c < 0) x = 0.5 * (a - c) / (a - 2 * b + c);
  *tpeak = h[w * im] + x * dt;
  *upeak = b - 0.25 * (a - c) * x;
  *thalf = h[w * im];
  for (PetscInt i = 0; i <= im; i++) {
    PetscReal ui = h[w * i + 1 + k];
    if (ui >= 0.5 * (*upeak)) {
      PetscReal u0 = i ? h[w * (i - 1) + 1 + k] : 0, t0 = i ? h[w * (i - 1)] : h[0] - dt;
      *thalf = t0 + (0.5 * (*upeak) - u0) / (ui - u0) * (h[w * i] - t0);
      break;
    }
  }
  return PETSC_TRUE;
}

/* velocity.csv: gid, u, p at t_{n+1}^- (the state, not the output's slab-mean pressure) of every vertex, by global id (rank 0 writes). For comparisons
   across rank counts. */
static PetscErrorCode FluidWriteNodalCSV(FluidSolver fs, const char dir[])
{
  PetscInt        n = 0, k = 0;
  PetscReal      *loc, *all = NULL;
  PetscMPIInt     size, rank, cnt, *counts = NULL, *displs = NULL;
  const PetscInt *gids;
  const PetscScalar *u;

  PetscFunctionBeginUser;
  PetscCallMPI(MPI_Comm_size(fs->comm, &size));
  PetscCallMPI(MPI_Comm_rank(fs->comm, &rank));
  PetscCall(FsiMeshGetVertexGlobalIds(fs->dm, &gids));
  for (PetscInt v = 0; v < fs->nv; v++) n += fs->owned[v];
  PetscCall(PetscMalloc1(5 * n, &loc));
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt v = 0; v < fs->nv; v++) {
    if (!fs->owned[v]) continue;
    loc[5 * k] = (PetscReal)gids[v];
    for (PetscInt d = 0; d < 4; d++) loc[5 * k + 1 + d] = PetscRealPart(u[8 * v + 4 + d]);
    k++;
  }
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  cnt = (PetscMPIInt)(5 * n);
  if (!rank) PetscCall(PetscMalloc2(size, &counts, size, &displs));
  PetscCallMPI(MPI_Gather(&cnt, 1, MPI_INT, counts, 1, MPI_INT, 0, fs->comm));
  if (!rank) {
    PetscInt tot = 0;
    for (PetscMPIInt r = 0; r < size; r++) {
      displs[r] = (PetscMPIInt)tot;
      tot += counts[r];
    }
    PetscCall(PetscMalloc1(tot, &all));
  }
  PetscCallMPI(MPI_Gatherv(loc, cnt, MPIU_REAL, all, counts, displs, MPIU_REAL, 0, fs->comm));
  if (!rank) {
    char      path[PETSC_MAX_PATH_LEN], tmp[PETSC_MAX_PATH_LEN];
    FILE     *fp;
    PetscInt  tot = (displs[size - 1] + counts[size - 1]) / 5, *key, *perm;
    PetscCall(PetscMalloc2(tot, &key, tot, &perm));
    for (PetscInt i = 0; i < tot; i++) {
      key[i]  = (PetscInt)all[5 * i];
      perm[i] = i;
    }
    PetscCall(PetscSortIntWithArray(tot, key, perm));
    PetscCall(PetscSNPrintf(path, sizeof path, "%s/fluid-velocity.csv", dir));
    PetscCall(PetscSNPrintf(tmp, sizeof tmp, "%s.tmp", path));
    fp = fopen(tmp, "w");
    PetscCheck(fp, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write %s", tmp);
    fprintf(fp, "gid,ux,uy,uz,p\n");
    for (PetscInt i = 0; i < tot; i++) {
      const PetscReal *r = &all[5 * perm[i]];
      fprintf(fp, "%" PetscInt_FMT ",%.17g,%.17g,%.17g,%.17g\n", key[i], (double)r[1], (double)r[2], (double)r[3], (double)r[4]);
    }
    fclose(fp);
    PetscCheck(!rename(tmp, path), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "cannot rename %s", tmp);
    PetscCall(PetscFree2(key, perm));
    PetscCall(PetscFree(all));
    PetscCall(PetscFree2(counts, displs));
  }
  PetscCall(PetscFree(loc));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidWriteFields(FluidSolver fs, FsiOutput out, PetscInt step, PetscReal time, const PetscReal tawss[], const PetscReal osi[])
{
  PetscReal         *vel, *p;
  const PetscScalar *u;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc2(3 * fs->nv, &vel, fs->nv, &p));
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt v = 0; v < fs->nv; v++) {
    for (PetscInt d = 0; d < 3; d++) vel[3 * v + d] = PetscRealPart(u[8 * v + 4 + d]);
    /* the pressure over the slab, like the WSS and the wall force: its level values, the incompressibility
       constraint's multiplier, swing about it (README, "Inlet pressure") */
    p[v] = PetscRealPart(u[8 * v + 3] + u[8 * v + 7]) / 2;
  }
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  PetscCall(FsiOutputBeginStep(out, step, time));
  PetscCall(FsiOutputAddNodalField(out, "velocity", 3, vel));
  PetscCall(FsiOutputAddNodalField(out, "pressure", 1, p));
  PetscCall(FsiOutputAddNodalField(out, "wss", 3, fs->wss));
  if (tawss) PetscCall(FsiOutputAddNodalField(out, "tawss", 1, tawss));
  if (osi) PetscCall(FsiOutputAddNodalField(out, "osi", 1, osi));
  PetscCall(FsiOutputEndStep(out));
  PetscCall(PetscFree2(vel, p));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidRun(void)
{
  FluidSolver     fs;
  FluidMotionLink link = {0};
  FluidStepReport rep;
  PetscBool       coupled, write_csv = PETSC_FALSE;
  FsiCsv          csv;
  FsiOutput       out = NULL;
  char            dir[PETSC_MAX_PATH_LEN], path[PETSC_MAX_PATH_LEN], state_path[PETSC_MAX_PATH_LEN], names[3 * FLUID_MAX_OUTLETS][96];
  const char     *cols[17 + 3 * FLUID_MAX_OUTLETS + FLUID_MAX_PROBES];
  PetscInt        checkpoint = 0, state_steps = -1, ncols = 0, interval = 10, steps = 0, nwall, newton = 0, linear = 0, nout = 0, nverified = 0;
  PetscInt        before = 0; /* a continued run: the history's steps before it (common/fsistate.h) */
  PetscReal      *force, max_wss = 0, seconds = 0, err[7] = {0, 0, 0, 0, 0, 0, 0}, avg_start = 0, max_avg[2] = {0, 0};
  PetscReal      *tau_int, *tau_abs, volume0 = 0, last_time = 0, max_wall_disp = 0, max_mesh_disp = 0, t0 = 0;
  PetscBool       t0_set;
  FluidProbes     probes = {0};
  char            probe_names[FLUID_MAX_PROBES][64];
  const PetscInt *gids;
  const PetscReal *coords;

  PetscFunctionBeginUser;
  PetscCall(FluidSolverCreate(PETSC_COMM_WORLD, &fs));
  PetscCall(FluidSolverSetFromOptions(fs));
  /* One clock for every component: the case's time_start is the fluid's start time too, unless
     fluid_start_time is given; without either, initial: file takes its state file's time. */
  PetscCall(FsiGetStartTime(&t0, &t0_set));
  if (t0_set && !fs->start_time_set) {
    fs->start_time     = t0;
    fs->start_time_set = PETSC_TRUE;
  }
  PetscCall(PetscOptionsGetInt(NULL, "fluid_", "-output_interval", &interval, NULL));
  PetscCall(PetscOptionsGetBool(NULL, "fluid_", "-write_velocity_csv", &write_csv, NULL));
  PetscCall(PetscOptionsGetReal(NULL, "fluid_", "-wss_average_start", &avg_start, NULL));
  probes.n     = FLUID_MAX_PROBES + 1; /* one more than allowed: PETSc stops reading at the array's size without a word */
  probes.width = 1e-3;
  {
    PetscBool set;
    PetscCall(PetscOptionsGetRealArray(NULL, "fluid_", "-wall_probes", probes.s, &probes.n, &set));
    if (!set) probes.n = 0;
    PetscCheck(probes.n <= FLUID_MAX_PROBES, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "fluid_wall_probes %s: at most %d stations, more given",
               FsiOptionOrigin("fluid_wall_probes"), FLUID_MAX_PROBES);
  }
  PetscCall(PetscOptionsGetReal(NULL, "fluid_", "-probe_width", &probes.width, NULL));
  fs->nprobes = probes.n; /* in the state file: a continued run must keep them (its probe history is carried) */
  for (PetscInt k = 0; k < probes.n; k++) fs->probes[k] = probes.s[k];
  fs->probes[probes.n] = probes.width;
  PetscCall(FluidSolverSetUp(fs));
  PetscCall(FluidSolverGetWallNodes(fs, &nwall, NULL, &gids, &coords));
  PetscCall(PetscMalloc1(3 * nwall, &force));
  PetscCall(PetscCalloc2(3 * fs->nv, &tau_int, fs->nv, &tau_abs));
  fs->wss_int = tau_int; /* the state file carries them, so that a continued run's averages go on */
  fs->wss_abs = tau_abs;
  for (PetscInt i = 0; i < 3 * nwall; i++) force[i] = 0;

  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &link.p));
  PetscCall(FsiParticipantSetInterface(link.p, nwall, gids, coords));
  PetscCall(FsiParticipantAddField(link.p, "force", 3, FSI_FIELD_WRITE));
  PetscCall(FsiParticipantSetUp(link.p));
  PetscCall(FsiParticipantIsCoupled(link.p, &coupled));
  PetscCall(FluidMotionLinkSetUp(fs, &link));
  if (fs->state_mesh_disp) { /* continued from a moving-mesh run: its mesh at t_n is the one to go on from */
    if (link.motion != MPI_COMM_NULL || fs->motion != FLUID_MOTION_NONE) PetscCall(FluidSolverSetMeshPosition(fs, fs->state_mesh_disp));
    else PetscCall(PetscPrintf(PETSC_COMM_WORLD, "fsi-fluid: %s holds a moved mesh; this scene does not move the mesh, so the flow goes on on the mesh file's\n", fs->initial_file));
    PetscCall(PetscFree(fs->state_mesh_disp));
  }
  if (fs->continued && fs->state_nprobes >= 0) { /* the probes' histories are carried: the same stations, or none */
    PetscBool same = fs->state_nprobes == probes.n ? PETSC_TRUE : PETSC_FALSE;
    char      was[256] = "", now[256] = "";
    for (PetscInt k = 0; same && k <= probes.n; k++) same = PetscAbsReal(fs->state_probes[k] - fs->probes[k]) <= 1e-12 * PetscMax(1, PetscAbsReal(fs->probes[k])) ? PETSC_TRUE : PETSC_FALSE;
    for (PetscInt k = 0; k < fs->state_nprobes; k++) PetscCall(PetscSNPrintf(was + strlen(was), sizeof was - strlen(was), "%s%g", k ? "," : "", (double)fs->state_probes[k]));
    for (PetscInt k = 0; k < probes.n; k++) PetscCall(PetscSNPrintf(now + strlen(now), sizeof now - strlen(now), "%s%g", k ? "," : "", (double)probes.s[k]));
    PetscCheck(same, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
               "fluid_wall_probes = [%s] (width %g) %s, the run it continues had [%s] (width %g): a continued run goes on with the probes' histories, so keep its wall_probes and probe_width",
               now, (double)probes.width, FsiOptionOrigin("fluid_wall_probes"), was, (double)fs->state_probes[fs->state_nprobes]);
  }
  if (fs->state_wss) { /* continued: the WSS averages of the run before go on over this one's steps */
    for (PetscInt v = 0; v < fs->nv; v++) { /* owned vertices: a ghost's accumulate nothing (its WSS is its owner's) */
      if (!fs->owned[v]) continue;
      for (PetscInt d = 0; d < 3; d++) tau_int[3 * v + d] = fs->state_wss[4 * v + d];
      tau_abs[v] = fs->state_wss[4 * v + 3];
    }
    fs->wss_time = fs->state_wss[4 * fs->nv];
    PetscCall(PetscFree(fs->state_wss));
  }
  PetscCall(FsiGetCheckpointInterval(&checkpoint)); /* a bad value stops the set-up; FsiCheckpointDue says when */
  PetscCheck((!coupled && link.motion == MPI_COMM_NULL) || PetscAbsReal(fs->start_time - t0) <= 1e-9 * PetscMax(1, PetscAbsReal(t0)),
             PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT,
             "the fluid starts at t = %g s (%s), the other components at time_start = %g s: give time: {start: %g} in %s (or -time_start %g)",
             (double)fs->start_time, fs->initial == FLUID_INITIAL_FILE ? "the time of its state file" : "fluid_start_time", (double)t0,
             (double)fs->start_time, FsiCaseFile() ? FsiCaseFile() : "the case", (double)fs->start_time);
  if (!coupled && link.motion == MPI_COMM_NULL) { /* alone: the participant runs on the fluid's clock (a state file's time) */
    t0 = fs->start_time;
    PetscCall(FsiParticipantSetStartTime(link.p, t0));
  }
  PetscCall(FluidSolverSetUpPreconditioner(fs));
  PetscCall(FsiCheckOptionsLeft("fluid_"));
  PetscCall(FluidMeshVolume(fs, fs->Xn, &volume0)); /* fluid.csv's volume_m3 at t_0 */
  if (fs->continued && fs->state_volume_initial > 0) volume0 = fs->state_volume_initial; /* at the history's t_0 */
  fs->volume_initial = volume0;

  PetscCall(FsiGetOutputDir(dir, sizeof dir));
  PetscCall(PetscSNPrintf(state_path, sizeof state_path, "%s/fluid-state.h5", dir));
  cols[ncols++] = "step";
  cols[ncols++] = "time";
  cols[ncols++] = "inlet_flow";
  cols[ncols++] = "inlet_pressure";
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    PetscCall(PetscSNPrintf(names[3 * o], sizeof names[0], "%s_flow", fs->outlet[o].name));
    PetscCall(PetscSNPrintf(names[3 * o + 1], sizeof names[0], "%s_pressure", fs->outlet[o].name));
    PetscCall(PetscSNPrintf(names[3 * o + 2], sizeof names[0], "%s_pressure_drop", fs->outlet[o].name)); /* from the inlet, over the slab */
    cols[ncols++] = names[3 * o];
    cols[ncols++] = names[3 * o + 1];
    cols[ncols++] = names[3 * o + 2];
  }
  cols[ncols++] = "max_wss_pa";
  cols[ncols++] = "newton_iterations";
  cols[ncols++] = "linear_iterations";
  cols[ncols++] = "wall_seconds";
  cols[ncols++] = "velocity_error_rel";
  cols[ncols++] = "wss_error_rel";
  cols[ncols++] = "wss_error_rms_rel";
  cols[ncols++] = "pressure_gradient_error_rel";
  cols[ncols++] = "uniform_deviation_rel";
  cols[ncols++] = "uniform_pressure_deviation_rel";
  cols[ncols++] = "max_wall_displacement_m";
  cols[ncols++] = "max_mesh_displacement_m";
  cols[ncols++] = "volume_m3";
  for (PetscInt k = 0; k < probes.n; k++) {
    PetscCall(PetscSNPrintf(probe_names[k], sizeof probe_names[k], "probe_%" PetscInt_FMT "_radial_m", k));
    cols[ncols++] = probe_names[k];
  }
  PetscCall(PetscSNPrintf(path, sizeof path, "%s/fluid.csv", dir));
  PetscCall(FsiCsvCreate(PETSC_COMM_WORLD, path, ncols, cols, &csv));
  { /* a continued run's maxima are over the history its fluid.csv carries */
    PetscInt  nb;
    PetscReal m;
    PetscBool cont;
    PetscCall(FsiGetContinueHistory(&cont, NULL, 0, NULL, &before));
    PetscCall(FsiCsvGetCarried(csv, "max_wss_pa", &nb, &m, NULL));
    if (nb) max_wss = PetscMax(max_wss, m);
    PetscCall(FsiCsvGetCarried(csv, "max_wall_displacement_m", &nb, &m, NULL));
    if (nb) max_wall_disp = PetscMax(max_wall_disp, m);
    PetscCall(FsiCsvGetCarried(csv, "max_mesh_displacement_m", &nb, &m, NULL));
    if (nb) max_mesh_disp = PetscMax(max_mesh_disp, m);
    if (probes.n > 0) { /* the probes' history too: the pulse's peak times and speed over the whole run */
      const char *pc[1 + FLUID_MAX_PROBES];
      PetscReal  *v;
      pc[0] = "time";
      for (PetscInt j = 0; j < probes.n; j++) pc[1 + j] = probe_names[j];
      PetscCall(FsiCsvGetCarriedRows(csv, 1 + probes.n, pc, &nb, &v));
      for (PetscInt r = 0; r < nb; r++) PetscCall(FluidProbesRecord(&probes, v[r * (1 + probes.n)], &v[r * (1 + probes.n) + 1]));
      PetscCall(PetscFree(v));
    }
  }
  if (interval > 0) PetscCall(FsiOutputCreate(fs->dm, dir, "fluid", &out));

  if (coupled) PetscCall(FsiParticipantWriteField(link.p, "force", force));
  PetscCall(FsiParticipantInitialize(link.p));
  for (;;) {
    FsiAction   action;
    FsiStepInfo info;

    PetscCall(FsiParticipantNextAction(link.p, &action, &info));
    if (action == FSI_ACTION_FINISH) break;
    FsiSetCurrentStep(info.step);
    if (action == FSI_ACTION_BEGIN_STEP) {
      PetscCall(FluidSolverBeginStep(fs, info.time - t0, info.dt)); /* the slab's time from the start */
    } else if (action == FSI_ACTION_ITERATE) {
      if (link.motion != MPI_COMM_NULL) PetscCall(FluidMotionReceive(fs, &link, &info));
      PetscCall(FluidSolverSolveStep(fs));
      if (coupled) {
        PetscCall(FluidSolverGetWallForce(fs, force));
        PetscCall(FsiParticipantWriteField(link.p, "force", force));
      }
    } else if (action == FSI_ACTION_ACCEPT) {
      PetscReal row[17 + 3 * FLUID_MAX_OUTLETS + FLUID_MAX_PROBES], umax, radial[FLUID_MAX_PROBES];
      PetscInt  k = 0;
      PetscCall(FluidSolverAcceptStep(fs, &rep));
      PetscCall(FluidWallDisplacement(fs, &probes, &umax, radial));
      PetscCall(FluidProbesRecord(&probes, rep.time, radial));
      max_wall_disp = PetscMax(max_wall_disp, umax);
      max_mesh_disp = PetscMax(max_mesh_disp, rep.max_mesh_displacement);
      steps++;
      newton += rep.newton_iterations;
      linear += rep.linear_iterations;
      seconds += rep.seconds;
      max_wss   = PetscMax(max_wss, rep.max_wss);
      last_time = rep.time;
      row[k++]  = (PetscReal)info.step;
      row[k++]  = rep.time;
      row[k++]  = rep.inlet_flow;
      row[k++]  = rep.inlet_pressure;
      for (PetscInt o = 0; o < fs->noutlets; o++) {
        row[k++] = rep.outlet_flow[o];
        row[k++] = rep.outlet_pressure[o];
        row[k++] = rep.inlet_pressure - rep.outlet_pressure_mean[o];
      }
      row[k++] = rep.max_wss;
      row[k++] = (PetscReal)rep.newton_iterations;
      row[k++] = (PetscReal)rep.linear_iterations;
      row[k++] = rep.seconds;
      row[k++] = rep.velocity_error_rel;
      row[k++] = rep.wss_error_rel;
      row[k++] = rep.wss_error_rms_rel;
      row[k++] = rep.pressure_gradient_error_rel;
      row[k++] = rep.uniform_deviation_rel;
      row[k++] = rep.uniform_pressure_deviation_rel;
      row[k++] = umax;
      row[k++] = rep.max_mesh_displacement;
      row[k++] = rep.volume;
      for (PetscInt j = 0; j < probes.n; j++) row[k++] = radial[j];
      PetscCall(FsiCsvWriteRow(csv, row));
      if (fs->verify != FLUID_VERIFY_NONE && rep.time >= fs->verify_start - 1e-12) {
        err[0] = PetscMax(err[0], rep.velocity_error_rel);
        err[1] = PetscMax(err[1], rep.wss_error_rel);
        err[2] = PetscMax(err[2], rep.wss_error_rms_rel);
        err[3] = PetscMax(err[3], rep.pressure_gradient_error_rel);
        err[4] = PetscMax(err[4], rep.uniform_deviation_rel);
        err[5] = PetscMax(err[5], rep.uniform_pressure_deviation_rel);
        err[6] = PetscMax(err[6], rep.wall_force_error_rel);
        nverified++;
      }
      if (rep.time > avg_start) { /* WSS time average and oscillatory shear index */
        for (PetscInt v = 0; v < fs->nv; v++) {
          PetscReal *w = &fs->wss[3 * v];
          for (PetscInt d = 0; d < 3; d++) tau_int[3 * v + d] += info.dt * w[d];
          tau_abs[v] += info.dt * PetscSqrtReal(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        }
        fs->wss_time += info.dt;
      }
      if (out && (before + info.step + 1) % interval == 0) { /* on the history's steps (a continued run's too) */
        PetscCall(FluidWriteFields(fs, out, info.step + 1, rep.time, NULL, NULL));
        nout++;
      }
      /* a run stopped later can be continued: alone, from every output step; with other components,
         at the checkpoints they write theirs at too (common/fsistate.h) */
      PetscBool due;
      PetscCall(FsiCheckpointDue(steps, &due));
      if (due || (!coupled && link.motion == MPI_COMM_NULL && out && (before + info.step + 1) % interval == 0)) {
        PetscCall(FluidSolverWriteState(fs, state_path, steps));
        state_steps = steps;
      }
    }
  }
  if (steps > 0) { /* the time-averaged WSS and the OSI: their largest values, and the last step's fields */
    PetscReal *tawss, *osi;
    PetscCall(PetscMalloc2(fs->nv + 1, &tawss, fs->nv + 1, &osi));
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal m = PetscSqrtReal(PetscSqr(tau_int[3 * v]) + PetscSqr(tau_int[3 * v + 1]) + PetscSqr(tau_int[3 * v + 2]));
      tawss[v] = fs->wss_time > 0 ? tau_abs[v] / fs->wss_time : 0;
      osi[v]   = tau_abs[v] > 0 ? 0.5 * (1 - m / tau_abs[v]) : 0;
      if (!fs->owned[v] || fs->on_inlet[v] || fs->on_outlet[v]) continue; /* the rims left out, as for max_wss_pa */
      max_avg[0] = PetscMax(max_avg[0], tawss[v]);
      max_avg[1] = PetscMax(max_avg[1], osi[v]);
    }
    PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, max_avg, 2, MPIU_REAL, MPIU_MAX, PETSC_COMM_WORLD));
    if (out) PetscCall(FluidWriteFields(fs, out, steps + 1000000, last_time, tawss, osi));
    PetscCall(PetscFree2(tawss, osi));
  }
  if (write_csv && steps > 0) PetscCall(FluidWriteNodalCSV(fs, dir));
  if (steps > 0 && state_steps != steps) PetscCall(FluidSolverWriteState(fs, state_path, steps)); /* unless the last step wrote it */
  PetscCall(FsiCsvDestroy(&csv));
  PetscCall(FsiOutputDestroy(&out));
  {
    PetscInt ng;
    PetscCall(FsiMeshGetGlobalVertexCount(fs->dm, &ng));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_nodes", (PetscReal)ng));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_volume_initial_m3", volume0));
    /* the inlet's lumen radius, in metres as the solvers take the mesh: a mesh in millimetres shows here */
    if (fs->inlet.radius > 0) PetscCall(FsiParticipantSummaryAdd(link.p, "inlet_radius_m", fs->inlet.radius));
  }
  PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_ranks", (PetscReal)fs->size));
  if (steps > 0 || before > 0) { /* over the history a continued run carries too, also one of no steps */
    PetscCall(FsiParticipantSummaryAdd(link.p, "max_wss_pa", max_wss));
    PetscCall(FsiParticipantSummaryAdd(link.p, "max_wall_displacement_m", max_wall_disp));
    PetscCall(FsiParticipantSummaryAdd(link.p, "max_mesh_displacement_m", max_mesh_disp));
  }
  if (steps > 0) {
    /* over wss_average_seconds: from wss_average_start, and over the runs this one continues */
    PetscCall(FsiParticipantSummaryAdd(link.p, "max_tawss_pa", max_avg[0]));
    PetscCall(FsiParticipantSummaryAdd(link.p, "max_osi", max_avg[1]));
    PetscCall(FsiParticipantSummaryAdd(link.p, "wss_average_seconds", fs->wss_time));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_newton_iterations_mean", (PetscReal)newton / steps));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_linear_iterations_per_newton", newton ? (PetscReal)linear / newton : 0));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_seconds_per_step", seconds / steps));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_extrapolated_slabs", (PetscReal)fs->extrapolated));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_newton_retries", (PetscReal)fs->retries)); /* solves the line search saved (FluidSolverSolveStep) */
    if (fs->block_jacobian_keep) PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_jacobians_kept", (PetscReal)fs->jacobians_kept));
    if (fs->slab_jacobian_keep) PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_slab_jacobians_kept", (PetscReal)fs->slab_jacobians_kept));
    PetscCall(FsiParticipantSummaryAdd(link.p, "inlet_flow", rep.inlet_flow));
    PetscCall(FsiParticipantSummaryAdd(link.p, "inlet_pressure", rep.inlet_pressure));
    if (fs->inlet.have_fit) { /* the inflow's series fitted to samples_file */
      PetscCall(FsiParticipantSummaryAdd(link.p, "inlet_waveform_modes", (PetscReal)fs->inlet.wave.nmodes));
      PetscCall(FsiParticipantSummaryAdd(link.p, "inlet_flow_mean", fs->inlet.q_mean));
      PetscCall(FsiParticipantSummaryAdd(link.p, "inlet_waveform_fit_max_deviation_rel", fs->inlet.fit.max_dev));
    }
    for (PetscInt o = 0; o < fs->noutlets; o++) {
      char key[128];
      PetscCall(PetscSNPrintf(key, sizeof key, "%s_flow", fs->outlet[o].name));
      PetscCall(FsiParticipantSummaryAdd(link.p, key, rep.outlet_flow[o]));
      PetscCall(PetscSNPrintf(key, sizeof key, "%s_pressure", fs->outlet[o].name));
      PetscCall(FsiParticipantSummaryAdd(link.p, key, rep.outlet_pressure[o]));
    }
    if (probes.n > 0) {
      PetscReal tp[FLUID_MAX_PROBES], up[FLUID_MAX_PROBES], th[FLUID_MAX_PROBES];
      PetscBool all = PETSC_TRUE;
      for (PetscInt j = 0; j < probes.n; j++) {
        char key[64];
        if (!FluidProbePeak(&probes, j, &tp[j], &up[j], &th[j])) {
          all = PETSC_FALSE;
          continue;
        }
        PetscCall(PetscSNPrintf(key, sizeof key, "probe_%" PetscInt_FMT "_peak_time_s", j));
        PetscCall(FsiParticipantSummaryAdd(link.p, key, tp[j]));
        PetscCall(PetscSNPrintf(key, sizeof key, "probe_%" PetscInt_FMT "_peak_radial_m", j));
        PetscCall(FsiParticipantSummaryAdd(link.p, key, up[j]));
        PetscCall(PetscSNPrintf(key, sizeof key, "probe_%" PetscInt_FMT "_half_peak_time_s", j));
        PetscCall(FsiParticipantSummaryAdd(link.p, key, th[j]));
      }
      if (all && probes.n > 1 && tp[probes.n - 1] != tp[0]) {
        PetscCall(FsiParticipantSummaryAdd(link.p, "wave_speed_m_s", (probes.s[probes.n - 1] - probes.s[0]) / (tp[probes.n - 1] - tp[0])));
        if (th[probes.n - 1] != th[0]) PetscCall(FsiParticipantSummaryAdd(link.p, "wave_speed_half_peak_m_s", (probes.s[probes.n - 1] - probes.s[0]) / (th[probes.n - 1] - th[0])));
      }
    }
    if (nverified > 0 && fs->verify == FLUID_VERIFY_PIPE) {
      PetscCall(FsiParticipantSummaryAdd(link.p, "velocity_error_rel", err[0]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "wss_error_rel", err[1]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "wss_error_rms_rel", err[2]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "pressure_drop_error_rel", err[3]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "wall_force_error_rel", err[6]));
    }
    if (nverified > 0 && fs->verify == FLUID_VERIFY_UNIFORM) {
      PetscCall(FsiParticipantSummaryAdd(link.p, "uniform_flow_deviation_rel", err[4]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "uniform_flow_pressure_deviation_rel", err[5]));
    }
  }
  PetscCall(FsiParticipantDestroy(&link.p));
  PetscCall(PetscFree(link.disp));
  PetscCall(PetscFree(probes.hist));
  PetscCall(PetscFree(force));
  fs->wss_int = fs->wss_abs = NULL;
  PetscCall(PetscFree2(tau_int, tau_abs));
  PetscCall(FluidSolverDestroy(&fs));
  (void)nout;
  PetscFunctionReturn(PETSC_SUCCESS);
}
