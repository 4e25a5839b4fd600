/* The fluid's state file: what a later run needs to continue from the end of this one.
 *
 * The seed (section 3.2) starts its elastic-wall run from "fully developed flow at the cycle's start,
 * computed with rigid walls". A rigid run writes `fluid-state.h5` (every HDF5 output step and at the
 * end); an elastic run of the same mesh reads it with `fluid: {initial: file, initial_file: PATH}`.
 *
 * Layout (one serial HDF5 file, written by rank 0 under a temporary name and renamed when complete):
 *   /velocity [N,3], /pressure [N]    u, p at t^- of the last accepted slab, rows in mesh-file node order
 *                                     (the vertex_gid of fluid-mesh.h5), so any number of ranks can read it
 *   /outlet_<name> [2]                each Windkessel outlet's state (p_c, Q) at that time
 *   /predictor/velocity [3,N,3], /predictor/pressure [3,N]   Newton's initial-guess history (the
 *                                     `predictor`, FluidInitialGuess): the last slab's t^+ level, then
 *                                     t^- of the two slabs before it; attributes dt [2] (their steps,
 *                                     newest first) and slabs (how many of the three levels are solved
 *                                     slabs, 0-3). Written when the run solved at least one slab.
 *   /mesh_displacement [N,3]          the mesh at that time, when it had moved (a coupled or prescribed run)
 *   /wall_probes [n+1]                  the wall probes' stations and their width (fluidrun.c), when it has
 *                                     probes: a continued run must have the same (its probe history is carried)
 *   /wss_integrals [N,4], /wss_average_time [1]   int tau dt (3) and int |tau| dt per node and the time
 *                                     they cover (TAWSS and OSI), so that a continued run's go on
 *   attributes on /: time (physical, s), step, history_steps (common/fsistate.h), nodes, mesh (the mesh file's path when written),
 *                    ramp_origin (s: where the inflow ramp, inlet: ramp_time, began: the start of the
 *                    run from rest that this state continues)
 * The reader checks the node count against its mesh and every Windkessel outlet's dataset; the
 * physical time becomes start_time unless fluid_start_time is given, and the ramp goes on from the
 * file's ramp_origin (shifted with the clock when a start time is given), so a run continued mid-ramp
 * ramps as the uninterrupted run does and one continued after the ramp does not ramp again (a file
 * without ramp_origin, of an earlier version, counts as a developed flow: no ramp, and the continued
 * run's own state file has none either). A continued run's first slabs
 * then start from the same extrapolated guesses as the uninterrupted run's (without /predictor, as in
 * files of earlier versions, from the constant guess: Newton's first slabs take more steps, to the same
 * solution). The history is used on the mesh it was computed on: the elastic scene's reference mesh is
 * the rigid run's mesh, and the guess is taken only when its residual beats the constant one. */
#include <hdf5.h>
#include "fluidimpl.h"
#include "fsimesh.h"
#include "fsioutput.h"
#include "fsistate.h"

/* The owned vertices' (file id, u, p) of one time level of v (slot 4: t^-, 0: t^+) gathered on rank 0
   into file order: buf[4 * gid + c]. */
static PetscErrorCode FluidGatherState(FluidSolver fs, Vec v_local, PetscInt slot, PetscInt *nglobal, PetscReal **state)
{
  const PetscInt    *gids;
  const PetscScalar *up;
  PetscInt           nown = 0, k = 0, ng;
  PetscReal         *send;
  PetscMPIInt        count, *counts = NULL, *displs = NULL;
  PetscReal         *recv = NULL;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(fs->dm, &gids));
  PetscCall(FsiMeshGetGlobalVertexCount(fs->dm, &ng));
  for (PetscInt v = 0; v < fs->nv; v++)
    if (fs->owned[v]) nown++;
  PetscCall(PetscMalloc1(5 * nown, &send));
  PetscCall(VecGetArrayRead(v_local, &up));
  for (PetscInt v = 0; v < fs->nv; v++) {
    if (!fs->owned[v]) continue;
    send[k++] = (PetscReal)gids[v];
    for (PetscInt c = 0; c < 4; c++) send[k++] = PetscRealPart(up[8 * v + slot + c]);
  }
  PetscCall(VecRestoreArrayRead(v_local, &up));
  PetscCall(PetscMPIIntCast(5 * nown, &count));
  if (fs->rank == 0) PetscCall(PetscMalloc3(fs->size, &counts, fs->size, &displs, 5 * ng, &recv));
  PetscCallMPI(MPI_Gather(&count, 1, MPI_INT, counts, 1, MPI_INT, 0, fs->comm));
  if (fs->rank == 0) {
    displs[0] = 0;
    for (PetscMPIInt r = 1; r < fs->size; r++) displs[r] = displs[r - 1] + counts[r - 1];
    PetscCheck(displs[fs->size - 1] + counts[fs->size - 1] == 5 * ng, PETSC_COMM_SELF, PETSC_ERR_PLIB,
               "state file: owned vertices do not add up to the mesh's %" PetscInt_FMT, ng);
  }
  PetscCallMPI(MPI_Gatherv(send, count, MPIU_REAL, recv, counts, displs, MPIU_REAL, 0, fs->comm));
  PetscCall(PetscFree(send));
  *nglobal = ng;
  *state   = NULL;
  if (fs->rank == 0) {
    PetscCall(PetscMalloc1(4 * ng, state));
    for (PetscInt i = 0; i < ng; i++) {
      PetscInt g = (PetscInt)recv[5 * i];
      for (PetscInt c = 0; c < 4; c++) (*state)[4 * g + c] = recv[5 * i + 1 + c];
    }
    PetscCall(PetscFree3(counts, displs, recv));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* n nodes' (u, p), 4 per node, split into the file's velocity [n,3] and pressure [n] and back. */
static void FluidSplitState(PetscInt n, const PetscReal s4[], double vel[], double p[])
{
  for (PetscInt i = 0; i < n; i++) {
    for (PetscInt d = 0; d < 3; d++) vel[3 * i + d] = (double)s4[4 * i + d];
    p[i] = (double)s4[4 * i + 3];
  }
}

static void FluidJoinState(PetscInt n, const double vel[], const double p[], PetscReal s4[])
{
  for (PetscInt i = 0; i < n; i++) {
    for (PetscInt d = 0; d < 3; d++) s4[4 * i + d] = vel[3 * i + d];
    s4[4 * i + 3] = p[i];
  }
}

/* ncomp values per local vertex (v[ncomp * v + c]) of the owned vertices, on rank 0 in file order */
static PetscErrorCode FluidGatherOwned(FluidSolver fs, PetscInt ng, PetscInt ncomp, const PetscReal v[], PetscReal **all)
{
  const PetscInt *vgid;
  PetscInt       *ogid, nown = 0;
  PetscReal      *d;

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetVertexGlobalIds(fs->dm, &vgid));
  PetscCall(PetscMalloc2(fs->nv + 1, &ogid, ncomp * fs->nv + 1, &d));
  for (PetscInt i = 0; i < fs->nv; i++) {
    if (!fs->owned[i]) continue;
    for (PetscInt c = 0; c < ncomp; c++) d[ncomp * nown + c] = v[ncomp * i + c];
    ogid[nown++] = vgid[i];
  }
  PetscCall(FsiGatherNodal(fs->comm, ng, nown, ogid, ncomp, d, all));
  PetscCall(PetscFree2(ogid, d));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverWriteState(FluidSolver fs, const char path[], PetscInt run_steps)
{
  PetscInt  before;
  PetscBool cont;
  PetscInt  ng    = 0;
  PetscReal *state = NULL;
  char      tmp[PETSC_MAX_PATH_LEN];
  int       ok = 1;

  PetscReal *hist[3]  = {NULL, NULL, NULL}; /* the predictor's levels: Uprev's t^+, Uhist[0..1]'s t^- */
  PetscInt   nhist    = fs->nsolved > 0 ? 3 : 0;

  PetscReal *mesh_disp = NULL; /* rank 0: Xn - X0 in file order, when the mesh has moved */
  PetscReal  moved     = 0;
  PetscReal *wss       = NULL; /* rank 0: the WSS time integrals in file order, 4 per node */

  PetscFunctionBeginUser;
  PetscCall(FsiGetContinueHistory(&cont, NULL, 0, NULL, &before)); /* history_steps (common/fsistate.h) */
  PetscCall(FluidGatherState(fs, fs->Uprev, 4, &ng, &state));
  for (PetscInt h = 0; h < nhist; h++) PetscCall(FluidGatherState(fs, h ? fs->Uhist[h - 1] : fs->Uprev, h ? 4 : 0, &ng, &hist[h]));
  for (PetscInt i = 0; i < 3 * fs->nv; i++) moved = PetscMax(moved, PetscAbsReal(fs->Xn[i] - fs->X0[i]));
  PetscCallMPI(MPI_Allreduce(MPI_IN_PLACE, &moved, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  if (moved > 0) {
    PetscReal *d;
    PetscCall(PetscMalloc1(3 * fs->nv + 1, &d));
    for (PetscInt i = 0; i < 3 * fs->nv; i++) d[i] = fs->Xn[i] - fs->X0[i];
    PetscCall(FluidGatherOwned(fs, ng, 3, d, &mesh_disp));
    PetscCall(PetscFree(d));
  }
  if (fs->wss_int && fs->wss_time > 0) { /* for a run that continues this one: its TAWSS and OSI go on */
    PetscReal *d;
    PetscCall(PetscMalloc1(4 * fs->nv + 1, &d));
    for (PetscInt v = 0; v < fs->nv; v++) {
      for (PetscInt k = 0; k < 3; k++) d[4 * v + k] = fs->wss_int[3 * v + k];
      d[4 * v + 3] = fs->wss_abs[v];
    }
    PetscCall(FluidGatherOwned(fs, ng, 4, d, &wss));
    PetscCall(PetscFree(d));
  }
  PetscCall(PetscSNPrintf(tmp, sizeof tmp, "%s.tmp", path));
  if (fs->rank == 0) {
    hid_t     file;
    hsize_t   dims[2] = {(hsize_t)ng, 3};
    double   *vel, *p, time = (double)(fs->start_time + fs->t + fs->dt), origin = (double)fs->ramp_origin; /* time: t_{n+1} of the accepted slab */
    long long step = (long long)fs->step, nodes = (long long)ng, history = (long long)(before + run_steps);
    hid_t     str;

    PetscCall(PetscMalloc2(3 * ng, &vel, ng, &p));
    FluidSplitState(ng, state, vel, p);
    file = H5Fcreate(tmp, H5F_ACC_TRUNC, H5P_DEFAULT, H5P_DEFAULT);
    if (file < 0) ok = 0;
    else {
      ok = ok && FsiH5WriteDoubles(file, "velocity", 2, dims, vel) >= 0;
      ok = ok && FsiH5WriteDoubles(file, "pressure", 1, dims, p) >= 0;
      for (PetscInt o = 0; ok && o < fs->noutlets; o++) {
        const FluidOutlet *out = &fs->outlet[o];
        char               name[96];
        double             s[2]  = {(double)out->state_n.p_c, (double)out->state_n.q};
        hsize_t            two[] = {2};
        if (out->model == FLUID_OUTLET_TRACTION) continue;
        PetscCall(PetscSNPrintf(name, sizeof name, "outlet_%s", out->name));
        ok = FsiH5WriteDoubles(file, name, 1, two, s) >= 0;
      }
      if (ok && nhist) {
        hsize_t   hdims[3] = {3, (hsize_t)ng, 3};
        double   *hv, *hp, hdt[2] = {(double)fs->dt_prev[0], (double)fs->dt_prev[1]};
        long long slabs = (long long)PetscMin(fs->nsolved, 3);
        hid_t     group = H5Gcreate2(file, "predictor", H5P_DEFAULT, H5P_DEFAULT, H5P_DEFAULT);
        PetscCall(PetscMalloc2(9 * ng, &hv, 3 * ng, &hp));
        for (PetscInt h = 0; h < 3; h++) FluidSplitState(ng, hist[h], hv + 3 * h * ng, hp + h * ng);
        ok = group >= 0;
        ok = ok && FsiH5WriteDoubles(group, "velocity", 3, hdims, hv) >= 0;
        ok = ok && FsiH5WriteDoubles(group, "pressure", 2, hdims, hp) >= 0;
        ok = ok && FsiH5WriteAttribute(group, "dt", H5T_NATIVE_DOUBLE, 2, hdt) >= 0;
        ok = ok && FsiH5WriteAttribute(group, "slabs", H5T_NATIVE_LLONG, 1, &slabs) >= 0;
        if (group >= 0 && H5Gclose(group) < 0) ok = 0;
        PetscCall(PetscFree2(hv, hp));
      }
      if (ok && mesh_disp) { /* the mesh at t_n of a moving-mesh run, for a run that continues it */
        double *md;
        PetscCall(PetscMalloc1(3 * ng, &md));
        for (PetscInt i = 0; i < 3 * ng; i++) md[i] = (double)mesh_disp[i];
        ok = FsiH5WriteDoubles(file, "mesh_displacement", 2, dims, md) >= 0;
        PetscCall(PetscFree(md));
      }
      if (ok && wss) {
        hsize_t wdims[2] = {(hsize_t)ng, 4}, one = 1;
        double *wd, wt = (double)fs->wss_time;
        PetscCall(PetscMalloc1(4 * ng, &wd));
        for (PetscInt i = 0; i < 4 * ng; i++) wd[i] = (double)wss[i];
        ok = FsiH5WriteDoubles(file, "wss_integrals", 2, wdims, wd) >= 0 && FsiH5WriteDoubles(file, "wss_average_time", 1, &one, &wt) >= 0;
        PetscCall(PetscFree(wd));
      }
      ok  = ok && FsiH5WriteAttribute(file, "time", H5T_NATIVE_DOUBLE, 1, &time) >= 0;
      if (origin > -PETSC_MAX_REAL) ok = ok && FsiH5WriteAttribute(file, "ramp_origin", H5T_NATIVE_DOUBLE, 1, &origin) >= 0; /* none: a developed flow, as the file it came from */
      ok  = ok && FsiH5WriteAttribute(file, "step", H5T_NATIVE_LLONG, 1, &step) >= 0;
      ok  = ok && FsiH5WriteAttribute(file, "history_steps", H5T_NATIVE_LLONG, 1, &history) >= 0;
      if (ok && fs->nprobes > 0) { /* the wall probes' stations, then their width */
        hsize_t np = (hsize_t)fs->nprobes + 1;
        double  pv[FLUID_STATE_MAX_PROBES + 1];
        for (PetscInt k = 0; k <= fs->nprobes; k++) pv[k] = (double)fs->probes[k];
        ok = FsiH5WriteDoubles(file, "wall_probes", 1, &np, pv) >= 0;
      }
      if (ok && fs->volume_initial > 0) { /* the history's initial lumen volume, for the summary of a run that continues this one */
        hsize_t one = 1;
        double  v0  = (double)fs->volume_initial;
        ok = FsiH5WriteDoubles(file, "volume_initial", 1, &one, &v0) >= 0;
      }
      ok  = ok && FsiH5WriteAttribute(file, "nodes", H5T_NATIVE_LLONG, 1, &nodes) >= 0;
      str = H5Tcopy(H5T_C_S1);
      ok  = ok && str >= 0 && H5Tset_size(str, strlen(fs->mesh_file) + 1) >= 0;
      ok  = ok && FsiH5WriteAttribute(file, "mesh", str, 1, fs->mesh_file) >= 0;
      if (str >= 0) H5Tclose(str);
      if (H5Fclose(file) < 0) ok = 0;
    }
    PetscCall(PetscFree2(vel, p));
    PetscCall(PetscFree(state));
    for (PetscInt h = 0; h < nhist; h++) PetscCall(PetscFree(hist[h]));
    PetscCall(PetscFree(mesh_disp));
    PetscCall(PetscFree(wss));
  }
  PetscCallMPI(MPI_Bcast(&ok, 1, MPI_INT, 0, fs->comm));
  PetscCheck(ok, fs->comm, PETSC_ERR_FILE_WRITE, "cannot write the fluid state file %s (HDF5 error above)", tmp);
  PetscCall(FsiStateCommitFile(fs->comm, tmp, path)); /* the one before stays as fluid-state-previous.h5 */
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Reads dataset `name` of n doubles; 0 if it is missing, -1 on a size mismatch or read error. */
static int FluidH5ReadDouble(hid_t file, const char name[], hsize_t n, double *data)
{
  hid_t   set, space;
  hsize_t dims[H5S_MAX_RANK], size = 1;
  int     rank, ok;

  if (H5Lexists(file, name, H5P_DEFAULT) <= 0) return 0;
  set = H5Dopen2(file, name, H5P_DEFAULT);
  if (set < 0) return -1;
  space = H5Dget_space(set);
  rank  = space < 0 ? -1 : H5Sget_simple_extent_ndims(space);
  if (rank >= 1 && rank <= H5S_MAX_RANK && H5Sget_simple_extent_dims(space, dims, NULL) == rank)
    for (int r = 0; r < rank; r++) size *= dims[r];
  else rank = -1;
  ok = rank >= 1 && size == n;
  if (ok) ok = H5Dread(set, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, data) >= 0;
  if (space >= 0) H5Sclose(space);
  H5Dclose(set);
  return ok ? 1 : -1;
}

/* The /predictor group into h[12 ng + 3] (4 per node and level, then dt [2] and the slab count); a
   message in what[] if it does not fit. */
static PetscErrorCode FluidReadPredictor(hid_t file, PetscInt ng, PetscReal h[], char what[], size_t len)
{
  double   *hv, *hp, dt[2] = {0, 0};
  long long slabs = -1;
  int       rv, rp, ra = 0;
  hid_t     group;

  PetscFunctionBeginUser;
  PetscCall(PetscMalloc2(9 * ng, &hv, 3 * ng, &hp));
  H5E_BEGIN_TRY
  {
    group = H5Gopen2(file, "predictor", H5P_DEFAULT);
    rv    = group < 0 ? -1 : FluidH5ReadDouble(group, "velocity", 9 * (hsize_t)ng, hv);
    rp    = group < 0 ? -1 : FluidH5ReadDouble(group, "pressure", 3 * (hsize_t)ng, hp);
    if (group >= 0 && H5Aexists(group, "dt") > 0 && H5Aexists(group, "slabs") > 0) {
      hid_t a = H5Aopen(group, "dt", H5P_DEFAULT), b = H5Aopen(group, "slabs", H5P_DEFAULT);
      ra      = a >= 0 && b >= 0 && H5Aread(a, H5T_NATIVE_DOUBLE, dt) >= 0 && H5Aread(b, H5T_NATIVE_LLONG, &slabs) >= 0;
      if (a >= 0) H5Aclose(a);
      if (b >= 0) H5Aclose(b);
    }
    if (group >= 0) H5Gclose(group);
  }
  H5E_END_TRY;
  if (rv != 1 || rp != 1 || !ra) PetscCall(PetscSNPrintf(what, len, "group predictor: datasets velocity [3,%" PetscInt_FMT ",3], pressure [3,%" PetscInt_FMT "] or attributes dt [2], slabs missing or of another size", ng, ng));
  else if (slabs < 1 || slabs > 3 || !(dt[0] > 0) || (slabs > 1 && !(dt[1] > 0)))
    PetscCall(PetscSNPrintf(what, len, "group predictor: slabs = %lld (1 to 3) with steps dt = %g, %g (positive)", slabs, dt[0], dt[1]));
  else {
    for (PetscInt l = 0; l < 3; l++) FluidJoinState(ng, hv + 3 * l * ng, hp + l * ng, h + 4 * l * ng);
    h[12 * ng]     = dt[0];
    h[12 * ng + 1] = dt[1];
    h[12 * ng + 2] = (PetscReal)slabs;
  }
  PetscCall(PetscFree2(hv, hp));
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidSolverReadState(FluidSolver fs, const char path[], PetscBool set_time)
{
  PetscInt        ng;
  PetscReal      *buf; /* 4 per node (u, p), then (p_c, Q) per outlet, then the ramp's origin and the time */
  PetscReal      *hbuf; /* the predictor's history: 3 levels of 4 per node, then dt [2] and the slab count */
  PetscInt        nbuf, nh;
  const PetscInt *gids;
  PetscScalar    *up;
  char            what[256] = "";

  PetscFunctionBeginUser;
  PetscCall(FsiMeshGetGlobalVertexCount(fs->dm, &ng));
  PetscCall(FsiMeshGetVertexGlobalIds(fs->dm, &gids));
  nbuf = 4 * ng + 2 * fs->noutlets + 2;
  nh   = 12 * ng + 3;
  PetscCall(PetscCalloc1(nbuf, &buf));
  PetscCall(PetscCalloc1(nh, &hbuf));
  if (fs->rank == 0) {
    hid_t  file;
    double *vel, *p, time = 0, origin = -PETSC_MAX_REAL; /* no ramp_origin (an earlier version's file): no ramp */
    PetscCall(PetscMalloc2(3 * ng, &vel, ng, &p));
    H5E_BEGIN_TRY { file = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT); }
    H5E_END_TRY;
    if (file < 0) PetscCall(PetscSNPrintf(what, sizeof what, "cannot open it as an HDF5 file"));
    else {
      int rv, rp;
      H5E_BEGIN_TRY
      {
        rv = FluidH5ReadDouble(file, "velocity", 3 * (hsize_t)ng, vel);
        rp = FluidH5ReadDouble(file, "pressure", (hsize_t)ng, p);
      }
      H5E_END_TRY;
      if (rv != 1 || rp != 1) {
        long long nodes = -1;
        if (H5Aexists(file, "nodes") > 0) {
          hid_t a = H5Aopen(file, "nodes", H5P_DEFAULT);
          if (a >= 0) {
            H5Aread(a, H5T_NATIVE_LLONG, &nodes);
            H5Aclose(a);
          }
        }
        if (nodes >= 0 && nodes != (long long)ng)
          PetscCall(PetscSNPrintf(what, sizeof what, "it holds %lld nodes, the mesh %s has %" PetscInt_FMT " (a state of another mesh?)", nodes, fs->mesh_file, ng));
        else PetscCall(PetscSNPrintf(what, sizeof what, "datasets velocity [%" PetscInt_FMT ",3] and pressure [%" PetscInt_FMT "] missing or of another size", ng, ng));
      }
      for (PetscInt o = 0; !what[0] && o < fs->noutlets; o++) {
        char   name[96];
        double s[2];
        int    r;
        if (fs->outlet[o].model == FLUID_OUTLET_TRACTION) continue;
        PetscCall(PetscSNPrintf(name, sizeof name, "outlet_%s", fs->outlet[o].name));
        H5E_BEGIN_TRY { r = FluidH5ReadDouble(file, name, 2, s); }
        H5E_END_TRY;
        if (r != 1) PetscCall(PetscSNPrintf(what, sizeof what, "no Windkessel state for outlet %s (dataset %s): was it written by a run with that outlet model?", fs->outlet[o].name, name));
        else {
          buf[4 * ng + 2 * o]     = s[0];
          buf[4 * ng + 2 * o + 1] = s[1];
        }
      }
      if (!what[0]) {
        hid_t a = H5Aexists(file, "time") > 0 ? H5Aopen(file, "time", H5P_DEFAULT) : -1;
        if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, &time) < 0) PetscCall(PetscSNPrintf(what, sizeof what, "attribute time missing"));
        if (a >= 0) H5Aclose(a);
        if (!what[0] && H5Aexists(file, "ramp_origin") > 0) {
          a = H5Aopen(file, "ramp_origin", H5P_DEFAULT);
          if (a < 0 || H5Aread(a, H5T_NATIVE_DOUBLE, &origin) < 0) PetscCall(PetscSNPrintf(what, sizeof what, "attribute ramp_origin unreadable"));
          if (a >= 0) H5Aclose(a);
        }
      }
      if (!what[0] && H5Lexists(file, "predictor", H5P_DEFAULT) > 0) PetscCall(FluidReadPredictor(file, ng, hbuf, what, sizeof what));
      H5Fclose(file);
    }
    if (!what[0]) FluidJoinState(ng, vel, p, buf);
    for (PetscInt i = 0; !what[0] && i < ng; i++) {
      for (PetscInt c = 0; c < 4; c++)
        if (PetscIsInfOrNanReal(buf[4 * i + c])) PetscCall(PetscSNPrintf(what, sizeof what, "node %" PetscInt_FMT " holds a value that is not a number", i));
    }
    /* the rest of the state too: a NaN there would show only as Newton's NaN at the first slab */
    for (PetscInt i = 4 * ng; !what[0] && i < nbuf - 2; i++)
      if (PetscIsInfOrNanReal(buf[i])) PetscCall(PetscSNPrintf(what, sizeof what, "entry %" PetscInt_FMT " after the nodal values (the outlets' Windkessel state) is not a number", i - 4 * ng));
    for (PetscInt i = 0; !what[0] && i < nh; i++)
      if (PetscIsInfOrNanReal(hbuf[i])) PetscCall(PetscSNPrintf(what, sizeof what, "the predictor's history (dataset predictor) holds a value that is not a number at %" PetscInt_FMT, i));
    buf[nbuf - 2] = origin;
    buf[nbuf - 1] = time;
    PetscCall(PetscFree2(vel, p));
  }
  PetscCallMPI(MPI_Bcast(what, sizeof what, MPI_CHAR, 0, fs->comm));
  PetscCheck(!what[0], fs->comm, PETSC_ERR_FILE_UNEXPECTED, "%s %s (%s): %s", fs->continued ? "the state file of continue_from" : "fluid_initial_file", path,
             FsiOptionOrigin(fs->continued ? "continue_from" : "fluid_initial_file"), what);
  PetscCallMPI(MPI_Bcast(buf, (PetscMPIInt)nbuf, MPIU_REAL, 0, fs->comm));
  PetscCall(VecGetArray(fs->Uprev, &up));
  for (PetscInt v = 0; v < fs->nv; v++)
    for (PetscInt l = 0; l < 2; l++)
      for (PetscInt c = 0; c < 4; c++) up[8 * v + 4 * l + c] = buf[4 * gids[v] + c];
  PetscCall(VecRestoreArray(fs->Uprev, &up));
  PetscCallMPI(MPI_Bcast(hbuf + 12 * ng, 3, MPIU_REAL, 0, fs->comm)); /* dt [2], slabs; the levels only if any */
  fs->nsolved = (PetscInt)hbuf[nh - 1];
  if (fs->nsolved > 0) { /* the predictor's levels: Uprev's t^+, then t^- of Uhist[0] and Uhist[1] */
    Vec lv[3] = {fs->Uprev, fs->Uhist[0], fs->Uhist[1]};
    PetscCallMPI(MPI_Bcast(hbuf, (PetscMPIInt)(12 * ng), MPIU_REAL, 0, fs->comm));
    for (PetscInt h = 0; h < 3; h++) {
      PetscCall(VecGetArray(lv[h], &up));
      for (PetscInt v = 0; v < fs->nv; v++)
        for (PetscInt c = 0; c < 4; c++) up[8 * v + (h ? 4 : 0) + c] = hbuf[4 * (h * ng + gids[v]) + c];
      PetscCall(VecRestoreArray(lv[h], &up));
    }
    fs->dt_prev[0] = hbuf[12 * ng];
    fs->dt_prev[1] = hbuf[12 * ng + 1];
  }
  PetscCall(PetscFree(hbuf));
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet *out = &fs->outlet[o];
    if (out->model == FLUID_OUTLET_TRACTION) continue;
    out->state_n.p_c = buf[4 * ng + 2 * o];
    out->state_n.q   = buf[4 * ng + 2 * o + 1];
    PetscCall(FsiWindkesselPressure(&out->wk, &out->state_n, &out->p_n));
  }
  { /* the mesh at t_n and the WSS integrals, for a run that continues this one (continue_from: fluidrun.c) */
    FsiState  st;
    PetscBool has, cont = fs->continued;
    PetscCall(FsiStateOpen(fs->comm, path, &st));
    PetscCall(FsiStateHas(st, "mesh_displacement", &has));
    PetscCall(PetscFree(fs->state_mesh_disp));
    if (has && !cont) PetscCall(PetscPrintf(fs->comm, "fsi-fluid: %s holds a moved mesh; this run does not continue that one (continue_from), so the flow starts on the mesh file's\n", path));
    if (has && cont) {
      PetscCall(PetscMalloc1(3 * fs->nv + 1, &fs->state_mesh_disp));
      PetscCall(FsiStateReadNodal(st, "mesh_displacement", ng, fs->nv, gids, 3, fs->state_mesh_disp));
    }
    fs->state_nprobes = -1;
    if (cont) { /* the wall probes it had (none: the dataset is missing, as in files of earlier versions) */
      PetscInt np;
      PetscCall(FsiStateGetArrayLength(st, "wall_probes", &np));
      if (np > 0 && np <= FLUID_STATE_MAX_PROBES + 1) {
        PetscCall(FsiStateReadArray(st, "wall_probes", np, fs->state_probes));
        fs->state_nprobes = np - 1;
      }
    }
    fs->state_volume_initial = 0;
    if (cont) { /* the history's initial volume (missing in files of earlier versions) */
      PetscInt nv0;
      PetscCall(FsiStateGetArrayLength(st, "volume_initial", &nv0));
      if (nv0 == 1) PetscCall(FsiStateReadArray(st, "volume_initial", 1, &fs->state_volume_initial));
    }
    PetscCall(FsiStateHas(st, "wss_integrals", &has));
    PetscCall(PetscFree(fs->state_wss));
    if (has && cont) {
      PetscCall(PetscMalloc1(4 * fs->nv + 1, &fs->state_wss));
      PetscCall(FsiStateReadNodal(st, "wss_integrals", ng, fs->nv, gids, 4, fs->state_wss));
      PetscCall(FsiStateReadArray(st, "wss_average_time", 1, &fs->state_wss[4 * fs->nv]));
    }
    PetscCall(FsiStateClose(&st));
  }
  if (set_time) fs->start_time = buf[nbuf - 1];
  /* the ramp goes on where it was: as far past its origin as the file's time is, on this run's clock
     (a start time given with the file, fluid_start_time or time_start, moves the origin with it) */
  fs->ramp_origin = buf[nbuf - 2] == -PETSC_MAX_REAL ? -PETSC_MAX_REAL : fs->start_time - (buf[nbuf - 1] - buf[nbuf - 2]);
  PetscCall(PetscFree(buf));
  PetscFunctionReturn(PETSC_SUCCESS);
}
