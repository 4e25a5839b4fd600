/* The fsi-fluid run: the participant loop (rigid scene: its own time loop; coupled: the coupler's
 * commands and the mesh motion from fsi-meshmotion), CSV and HDF5 output, summary.json figures. */
#include "fluidimpl.h"
#include "fsimesh.h"
#include "fsioutput.h"

/* The mesh-motion message (fsi-meshmotion rank r -> fsi-fluid rank r over their intercommunicator,
 * tag FLUID_MESH_TAG, MPI_DOUBLE): a header {step, iteration, n} then n records {gid, dx, dy, dz}: the
 * displacement at t_{n+1}, from the mesh file's positions, of every vertex local to rank r (owned or
 * shared), in any order. Both components load the same mesh on the same number of ranks with
 * FsiMeshLoad, so rank r of each holds the same vertices; a mismatch is an error. */
#define FLUID_MESH_TAG 7301

typedef struct {
  FsiParticipant p;
  MPI_Comm       motion; /* intercommunicator to fsi-meshmotion, or MPI_COMM_NULL */
  PetscInt      *gid_sorted, *gid_vertex; /* local vertices sorted by global id */
  PetscReal     *buf, *disp;
} FluidMotionLink;

static PetscErrorCode FluidMotionLinkSetUp(FluidSolver fs, FluidMotionLink *l)
{
  DM              dm;
  PetscInt        nv;
  const PetscInt *gids;
  int             rsize, size;

  PetscFunctionBeginUser;
  PetscCall(FsiParticipantGetPeerComm(l->p, FSI_ROLE_MESHMOTION, &l->motion));
  if (l->motion == MPI_COMM_NULL) PetscFunctionReturn(PETSC_SUCCESS);
  PetscCallMPI(MPI_Comm_remote_size(l->motion, &rsize));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCheck(rsize == size, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "fsi-meshmotion runs on %d ranks, fsi-fluid on %d: the volume displacement is exchanged rank to rank, give both the same number (launch: {fluid: {ranks}, meshmotion: {ranks}})", rsize, size);
  PetscCall(FluidSolverGetDM(fs, &dm, &nv));
  PetscCall(FsiMeshGetVertexGlobalIds(dm, &gids));
  PetscCall(PetscMalloc4(nv, &l->gid_sorted, nv, &l->gid_vertex, 3 + 4 * nv, &l->buf, 3 * nv, &l->disp));
  for (PetscInt v = 0; v < nv; v++) {
    l->gid_sorted[v] = gids[v];
    l->gid_vertex[v] = v;
  }
  PetscCall(PetscSortIntWithArray(nv, l->gid_sorted, l->gid_vertex));
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode FluidMotionReceive(FluidSolver fs, FluidMotionLink *l, const FsiStepInfo *info)
{
  DM          dm;
  PetscInt    nv;
  MPI_Request req;
  PetscMPIInt rank;

  PetscFunctionBeginUser;
  PetscCall(FluidSolverGetDM(fs, &dm, &nv));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCallMPI(MPI_Irecv(l->buf, (int)(3 + 4 * nv), MPI_DOUBLE, rank, FLUID_MESH_TAG, l->motion, &req));
  PetscCall(FsiWaitAll(l->p, 1, &req, "fsi-meshmotion's volume displacement"));
  PetscCheck((PetscInt)l->buf[0] == info->step && (PetscInt)l->buf[1] == info->iteration && (PetscInt)l->buf[2] == nv, PETSC_COMM_SELF, PETSC_ERR_PLIB, "mesh motion message for step %d iteration %d with %d vertices, expected step %" PetscInt_FMT " iteration %" PetscInt_FMT " with %" PetscInt_FMT " (rank %d)", (int)l->buf[0], (int)l->buf[1], (int)l->buf[2], info->step, info->iteration, nv, rank);
  for (PetscInt i = 0; i < nv; i++) {
    PetscInt gid = (PetscInt)l->buf[3 + 4 * i], k;
    PetscCall(PetscFindInt(gid, nv, l->gid_sorted, &k));
    PetscCheck(k >= 0, PETSC_COMM_SELF, PETSC_ERR_USER_INPUT, "mesh motion: vertex %" PetscInt_FMT " is not on fluid rank %d: fsi-meshmotion and fsi-fluid must load the same mesh file", gid, rank);
    for (PetscInt d = 0; d < 3; d++) l->disp[3 * l->gid_vertex[k] + d] = l->buf[3 + 4 * i + 1 + d];
  }
  PetscCall(FluidSolverSetMeshDisplacement(fs, l->disp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* velocity.csv: gid, u, p at t_{n+1} of every vertex, by global id (rank 0 writes). For comparisons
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
    p[v] = PetscRealPart(u[8 * v + 7]);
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
  char            dir[PETSC_MAX_PATH_LEN], path[PETSC_MAX_PATH_LEN], names[2 * FLUID_MAX_OUTLETS][96];
  const char     *cols[16 + 2 * FLUID_MAX_OUTLETS];
  PetscInt        ncols = 0, interval = 10, steps = 0, nwall, newton = 0, linear = 0, nout = 0, nverified = 0;
  PetscReal      *force, max_wss = 0, seconds = 0, err[4] = {0, 0, 0, 0}, avg_start = 0, avg_time = 0;
  PetscReal      *tau_int, *tau_abs, last_time = 0;
  const PetscInt *gids;
  const PetscReal *coords;

  PetscFunctionBeginUser;
  PetscCall(FluidSolverCreate(PETSC_COMM_WORLD, &fs));
  PetscCall(FluidSolverSetFromOptions(fs));
  PetscCall(PetscOptionsGetInt(NULL, "fluid_", "-output_interval", &interval, NULL));
  PetscCall(PetscOptionsGetBool(NULL, "fluid_", "-write_velocity_csv", &write_csv, NULL));
  PetscCall(PetscOptionsGetReal(NULL, "fluid_", "-wss_average_start", &avg_start, NULL));
  PetscCall(FluidSolverSetUp(fs));
  PetscCall(FluidSolverGetWallNodes(fs, &nwall, NULL, &gids, &coords));
  PetscCall(PetscMalloc1(3 * nwall, &force));
  PetscCall(PetscCalloc2(3 * fs->nv, &tau_int, fs->nv, &tau_abs));
  for (PetscInt i = 0; i < 3 * nwall; i++) force[i] = 0;

  PetscCall(FsiParticipantCreate(PETSC_COMM_WORLD, &link.p));
  PetscCall(FsiParticipantSetInterface(link.p, nwall, gids, coords));
  PetscCall(FsiParticipantAddField(link.p, "force", 3, FSI_FIELD_WRITE));
  PetscCall(FsiParticipantSetUp(link.p));
  PetscCall(FsiParticipantIsCoupled(link.p, &coupled));
  PetscCall(FluidMotionLinkSetUp(fs, &link));
  PetscCall(FluidSolverSetUpPreconditioner(fs));
  PetscCall(FsiCheckOptionsLeft("fluid_"));

  PetscCall(FsiGetOutputDir(dir, sizeof dir));
  cols[ncols++] = "step";
  cols[ncols++] = "time";
  cols[ncols++] = "inlet_flow";
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    PetscCall(PetscSNPrintf(names[2 * o], sizeof names[0], "%s_flow", fs->outlet[o].name));
    PetscCall(PetscSNPrintf(names[2 * o + 1], sizeof names[0], "%s_pressure", fs->outlet[o].name));
    cols[ncols++] = names[2 * o];
    cols[ncols++] = names[2 * o + 1];
  }
  cols[ncols++] = "max_wss_pa";
  cols[ncols++] = "newton_iterations";
  cols[ncols++] = "linear_iterations";
  cols[ncols++] = "wall_seconds";
  cols[ncols++] = "velocity_error_rel";
  cols[ncols++] = "wss_error_rel";
  cols[ncols++] = "wss_error_rms_rel";
  cols[ncols++] = "pressure_gradient_error_rel";
  PetscCall(PetscSNPrintf(path, sizeof path, "%s/fluid.csv", dir));
  PetscCall(FsiCsvCreate(PETSC_COMM_WORLD, path, ncols, cols, &csv));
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
      PetscCall(FluidSolverBeginStep(fs, info.time, info.dt));
    } else if (action == FSI_ACTION_ITERATE) {
      if (link.motion != MPI_COMM_NULL) PetscCall(FluidMotionReceive(fs, &link, &info));
      PetscCall(FluidSolverSolveStep(fs));
      if (coupled) {
        PetscCall(FluidSolverGetWallForce(fs, force));
        PetscCall(FsiParticipantWriteField(link.p, "force", force));
      }
    } else if (action == FSI_ACTION_ACCEPT) {
      PetscReal row[16 + 2 * FLUID_MAX_OUTLETS];
      PetscInt  k = 0;
      PetscCall(FluidSolverAcceptStep(fs, &rep));
      steps++;
      newton += rep.newton_iterations;
      linear += rep.linear_iterations;
      seconds += rep.seconds;
      max_wss   = PetscMax(max_wss, rep.max_wss);
      last_time = rep.time;
      row[k++]  = (PetscReal)info.step;
      row[k++]  = rep.time;
      row[k++]  = rep.inlet_flow;
      for (PetscInt o = 0; o < fs->noutlets; o++) {
        row[k++] = rep.outlet_flow[o];
        row[k++] = rep.outlet_pressure[o];
      }
      row[k++] = rep.max_wss;
      row[k++] = (PetscReal)rep.newton_iterations;
      row[k++] = (PetscReal)rep.linear_iterations;
      row[k++] = rep.seconds;
      row[k++] = rep.velocity_error_rel;
      row[k++] = rep.wss_error_rel;
      row[k++] = rep.wss_error_rms_rel;
      row[k++] = rep.pressure_gradient_error_rel;
      PetscCall(FsiCsvWriteRow(csv, row));
      if (fs->verify != FLUID_VERIFY_NONE && rep.time >= fs->verify_start - 1e-12) {
        err[0] = PetscMax(err[0], rep.velocity_error_rel);
        err[1] = PetscMax(err[1], rep.wss_error_rel);
        err[2] = PetscMax(err[2], rep.wss_error_rms_rel);
        err[3] = PetscMax(err[3], rep.pressure_gradient_error_rel);
        nverified++;
      }
      if (rep.time > avg_start) { /* WSS time average and oscillatory shear index */
        for (PetscInt v = 0; v < fs->nv; v++) {
          PetscReal *w = &fs->wss[3 * v];
          for (PetscInt d = 0; d < 3; d++) tau_int[3 * v + d] += info.dt * w[d];
          tau_abs[v] += info.dt * PetscSqrtReal(w[0] * w[0] + w[1] * w[1] + w[2] * w[2]);
        }
        avg_time += info.dt;
      }
      if (out && (info.step + 1) % interval == 0) {
        PetscCall(FluidWriteFields(fs, out, info.step + 1, rep.time, NULL, NULL));
        nout++;
      }
    }
  }
  if (out && steps > 0) { /* the last step, with the time-averaged WSS and the OSI */
    PetscReal *tawss, *osi;
    PetscCall(PetscMalloc2(fs->nv, &tawss, fs->nv, &osi));
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal m = PetscSqrtReal(PetscSqr(tau_int[3 * v]) + PetscSqr(tau_int[3 * v + 1]) + PetscSqr(tau_int[3 * v + 2]));
      tawss[v] = avg_time > 0 ? tau_abs[v] / avg_time : 0;
      osi[v]   = tau_abs[v] > 0 ? 0.5 * (1 - m / tau_abs[v]) : 0;
    }
    PetscCall(FluidWriteFields(fs, out, steps + 1000000, last_time, tawss, osi));
    PetscCall(PetscFree2(tawss, osi));
  }
  if (write_csv && steps > 0) PetscCall(FluidWriteNodalCSV(fs, dir));
  PetscCall(FsiCsvDestroy(&csv));
  PetscCall(FsiOutputDestroy(&out));
  {
    PetscInt ng;
    PetscCall(FsiMeshGetGlobalVertexCount(fs->dm, &ng));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_nodes", (PetscReal)ng));
  }
  PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_ranks", (PetscReal)fs->size));
  if (steps > 0) {
    PetscCall(FsiParticipantSummaryAdd(link.p, "max_wss_pa", max_wss));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_newton_iterations_mean", (PetscReal)newton / steps));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_linear_iterations_per_newton", newton ? (PetscReal)linear / newton : 0));
    PetscCall(FsiParticipantSummaryAdd(link.p, "fluid_seconds_per_step", seconds / steps));
    PetscCall(FsiParticipantSummaryAdd(link.p, "inlet_flow", rep.inlet_flow));
    for (PetscInt o = 0; o < fs->noutlets; o++) {
      char key[128];
      PetscCall(PetscSNPrintf(key, sizeof key, "%s_flow", fs->outlet[o].name));
      PetscCall(FsiParticipantSummaryAdd(link.p, key, rep.outlet_flow[o]));
      PetscCall(PetscSNPrintf(key, sizeof key, "%s_pressure", fs->outlet[o].name));
      PetscCall(FsiParticipantSummaryAdd(link.p, key, rep.outlet_pressure[o]));
    }
    if (nverified > 0) {
      PetscCall(FsiParticipantSummaryAdd(link.p, "velocity_error_rel", err[0]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "wss_error_rel", err[1]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "wss_error_rms_rel", err[2]));
      PetscCall(FsiParticipantSummaryAdd(link.p, "pressure_drop_error_rel", err[3]));
    }
  }
  PetscCall(FsiParticipantDestroy(&link.p));
  if (link.gid_sorted) PetscCall(PetscFree4(link.gid_sorted, link.gid_vertex, link.buf, link.disp));
  PetscCall(PetscFree(force));
  PetscCall(PetscFree2(tau_int, tau_abs));
  PetscCall(FluidSolverDestroy(&fs));
  (void)nout;
  PetscFunctionReturn(PETSC_SUCCESS);
}
