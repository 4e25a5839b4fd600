/* Post-processing of a solved slab: the consistent wall force, wall shear stress, flows and pressures,
 * and the errors against the straight-pipe analytic solutions (Poiseuille, Womersley). */
#include "fluidimpl.h"

/* Wall force and WSS from the assembled residual at the solution (fs->Fraw, before the Dirichlet rows
 * were replaced). The force of the fluid on wall node a is -(R_a0 + R_a1)/dt (stkernel.h), the slab
 * mean of int N_a (-sigma n). The traction at the node is that force over the node's area int N_a dA
 * (the consistent-flux traction, which for linear elements is more accurate than the gradient of the
 * velocity in the cell next to the wall), the WSS its part tangential to the nodal normal. */
PetscErrorCode FluidWallPost(FluidSolver fs)
{
  PetscReal         *wn, *wa, wmax = 0;
  const PetscScalar *f;

  PetscFunctionBeginUser;
  PetscCall(PetscLogEventBegin(fs->ev_post, 0, 0, 0, 0));
  PetscCall(PetscMalloc2(3 * fs->nv, &wn, fs->nv, &wa));
  PetscCall(FluidGroupWeights(fs, fs->wall_group, fs->Xn1, wn, wa));
  PetscCall(PetscArrayzero(fs->wss, 3 * fs->nv));
  PetscCall(VecGetArrayRead(fs->Fraw, &f));
  for (PetscInt i = 0; i < fs->nwall; i++) {
    PetscInt  v = fs->wall_vertices[i] - fs->vStart, row = fs->row[v];
    PetscReal *F = &fs->force[3 * i], n[3], nn, t[3], tn = 0, w = 0;
    nn = PetscSqrtReal(wn[3 * v] * wn[3 * v] + wn[3 * v + 1] * wn[3 * v + 1] + wn[3 * v + 2] * wn[3 * v + 2]);
    for (PetscInt d = 0; d < 3; d++) {
      F[d] = -PetscRealPart(f[row + d] + f[row + 4 + d]) / fs->dt;
      n[d] = nn > 0 ? wn[3 * v + d] / nn : 0;
      t[d] = wa[v] > 0 ? F[d] / wa[v] : 0;
      tn += t[d] * n[d];
    }
    for (PetscInt d = 0; d < 3; d++) {
      fs->wss[3 * v + d] = t[d] - tn * n[d];
      w += PetscSqr(fs->wss[3 * v + d]);
    }
    /* not on the rims of the inlet and outlets: there the reaction also holds the constraint force of
       the inflow profile, or the outlet face's share of the traction, not a wall shear */
    if (!fs->on_inlet[v] && !fs->on_outlet[v]) wmax = PetscMax(wmax, PetscSqrtReal(w));
  }
  PetscCall(VecRestoreArrayRead(fs->Fraw, &f));
  PetscCall(MPIU_Allreduce(&wmax, &fs->max_wss, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  PetscCall(PetscFree2(wn, wa));
  PetscCall(PetscLogEventEnd(fs->ev_post, 0, 0, 0, 0));
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Errors against the analytic solution of a straight rigid pipe whose inflow profile is fully
 * developed (parabolic: Poiseuille; womersley: Womersley), over the nodes farther than the margin
 * from the inlet and the outlet: velocity (RMS of the nodal error over the centreline velocity),
 * axial WSS (max and RMS relative error), axial pressure gradient (least-squares slope). */
static PetscErrorCode FluidVerifyPipe(FluidSolver fs, FluidStepReport *rep)
{
  FluidInlet        *in = &fs->inlet;
  const PetscScalar *u;
  PetscReal          t1 = fs->start_time + fs->t + fs->dt, tm = t1 - fs->dt / 2, e[3], wss_ex, dpdz_ex, u0;
  PetscReal          loc[8] = {0, 0, 0, 0, 0, 0, 0, 0}, glob[8], wmax = 0, gwmax, lo = fs->verify_margin, hi = fs->length - fs->verify_margin;
  PetscReal          R = in->radius, q, mu = fs->mu;

  PetscFunctionBeginUser;
  for (PetscInt d = 0; d < 3; d++) e[d] = -in->normal[d];
  if (in->profile == FLUID_INLET_WOMERSLEY) {
    PetscCall(FsiWomersleyWallShearStress(&in->wom, tm, &wss_ex));
    PetscCall(FsiWomersleyPressureGradient(&in->wom, t1, &dpdz_ex));
    PetscCall(FsiWomersleyCentrelineVelocity(&in->wom, t1, &u0));
    wss_ex *= 1; /* ramps are not part of the analytic solution: use verify_start past the ramp */
  } else {
    PetscReal s = 1;
    if (in->have_waveform) PetscCall(FsiWaveformEval(&in->wave, tm, &s));
    q       = in->q_mean * s;
    wss_ex  = 4 * mu * q / (PETSC_PI * R * R * R);
    dpdz_ex = -8 * mu * in->q_mean / (PETSC_PI * R * R * R * R);
    u0      = 2 * in->q_mean / (PETSC_PI * R * R);
    if (in->have_waveform) {
      PetscCall(FsiWaveformEval(&in->wave, t1, &s));
      dpdz_ex *= s;
      u0 *= s;
    }
    PetscCheck(in->profile == FLUID_INLET_PARABOLIC, fs->comm, PETSC_ERR_USER_INPUT, "fluid_verify = pipe needs fluid_inlet_type parabolic or womersley");
  }
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt v = 0; v < fs->nv; v++) {
    PetscReal r, s, uex, err = 0, p;
    if (!fs->owned[v]) continue;
    FluidPipeCoordinates(fs, &fs->Xn1[3 * v], &r, &s);
    if (s < lo || s > hi) continue;
    PetscCall(FluidProfileVelocity(fs, r, NULL, t1, &uex));
    for (PetscInt d = 0; d < 3; d++) err += PetscSqr(PetscRealPart(u[8 * v + 4 + d]) - uex * e[d]);
    loc[0] += err;
    loc[1] += 1;
    p = PetscRealPart(u[8 * v + 7]);
    loc[2] += s;
    loc[3] += p;
    loc[4] += s * s;
    loc[5] += s * p;
  }
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  for (PetscInt i = 0; i < fs->nwall; i++) {
    PetscInt  v = fs->wall_vertices[i] - fs->vStart;
    PetscReal r, s, tau = 0, rel;
    FluidPipeCoordinates(fs, &fs->Xn1[3 * v], &r, &s);
    if (s < lo || s > hi) continue;
    for (PetscInt d = 0; d < 3; d++) tau += fs->wss[3 * v + d] * e[d];
    rel = PetscAbsReal(tau - wss_ex) / PetscAbsReal(wss_ex);
    wmax = PetscMax(wmax, rel);
    loc[6] += rel * rel;
    loc[7] += 1;
  }
  PetscCall(MPIU_Allreduce(loc, glob, 8, MPIU_REAL, MPIU_SUM, fs->comm));
  PetscCall(MPIU_Allreduce(&wmax, &gwmax, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  PetscCheck(glob[1] > 2 && glob[7] > 0, fs->comm, PETSC_ERR_USER_INPUT, "fluid_verify_margin = %g: no node left between the ends of the pipe (length %g)", (double)fs->verify_margin, (double)fs->length);
  rep->velocity_error_rel = PetscSqrtReal(glob[0] / glob[1]) / PetscAbsReal(u0);
  rep->wss_error_rel      = gwmax;
  rep->wss_error_rms_rel  = PetscSqrtReal(glob[6] / glob[7]);
  {
    PetscReal n = glob[1], slope = (n * glob[5] - glob[2] * glob[3]) / (n * glob[4] - glob[2] * glob[2]);
    rep->pressure_gradient_error_rel = PetscAbsReal(slope - dpdz_ex) / PetscAbsReal(dpdz_ex);
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

/* Deviation from the uniform flow U = fluid_wall_velocity (prescribed on every velocity boundary, and
 * the initial field): max over the owned nodes and both levels of the slab of |u - U| / |U|, and the
 * pressure's spread (max - min over the same) over rho |U|^2. */
static PetscErrorCode FluidVerifyUniform(FluidSolver fs, FluidStepReport *rep)
{
  const PetscReal   *U = fs->wall_velocity, u2 = U[0] * U[0] + U[1] * U[1] + U[2] * U[2];
  const PetscScalar *u;
  PetscReal          loc[3] = {0, PETSC_MIN_REAL, PETSC_MIN_REAL}, glob[3]; /* max |u - U|^2, max p, max -p */

  PetscFunctionBeginUser;
  PetscCall(VecGetArrayRead(fs->Uloc, &u));
  for (PetscInt v = 0; v < fs->nv; v++) {
    if (!fs->owned[v]) continue;
    for (PetscInt l = 0; l < 2; l++) {
      PetscReal e = 0, p = PetscRealPart(u[8 * v + 4 * l + 3]);
      for (PetscInt d = 0; d < 3; d++) e += PetscSqr(PetscRealPart(u[8 * v + 4 * l + d]) - U[d]);
      loc[0] = PetscMax(loc[0], e);
      loc[1] = PetscMax(loc[1], p);
      loc[2] = PetscMax(loc[2], -p);
    }
  }
  PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
  PetscCall(MPIU_Allreduce(loc, glob, 3, MPIU_REAL, MPIU_MAX, fs->comm));
  rep->uniform_deviation_rel          = PetscSqrtReal(glob[0] / u2);
  rep->uniform_pressure_deviation_rel = (glob[1] + glob[2]) / (fs->rho * u2);
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode FluidReport(FluidSolver fs, FluidStepReport *rep)
{
  PetscScalar q;

  PetscFunctionBeginUser;
  rep->step = fs->step;
  rep->time = fs->start_time + fs->t + fs->dt;
  PetscCall(VecDot(fs->U, fs->inlet.c, &q));
  rep->inlet_flow = -PetscRealPart(q);
  rep->noutlets   = fs->noutlets;
  for (PetscInt o = 0; o < fs->noutlets; o++) {
    FluidOutlet *out = &fs->outlet[o];
    PetscCall(VecDot(fs->U, out->c, &q));
    rep->outlet_flow[o] = PetscRealPart(q);
    if (out->model != FLUID_OUTLET_TRACTION) rep->outlet_pressure[o] = out->p_n;
    else { /* the area mean of the nodal pressure */
      PetscReal         *wa, loc[2] = {0, 0}, glob[2];
      const PetscScalar *u;
      PetscCall(PetscMalloc1(fs->nv, &wa));
      PetscCall(FluidGroupWeights(fs, out->name, fs->Xn1, NULL, wa));
      PetscCall(VecGetArrayRead(fs->Uloc, &u));
      for (PetscInt v = 0; v < fs->nv; v++)
        if (fs->owned[v]) {
          loc[0] += wa[v] * PetscRealPart(u[8 * v + 7]);
          loc[1] += wa[v];
        }
      PetscCall(VecRestoreArrayRead(fs->Uloc, &u));
      PetscCall(PetscFree(wa));
      PetscCall(MPIU_Allreduce(loc, glob, 2, MPIU_REAL, MPIU_SUM, fs->comm));
      rep->outlet_pressure[o] = glob[0] / glob[1];
    }
  }
  rep->max_wss           = fs->max_wss;
  rep->newton_iterations = fs->newton_step;
  rep->linear_iterations = fs->linear_step;
  rep->seconds           = fs->seconds_step;
  rep->velocity_error_rel = rep->wss_error_rel = rep->wss_error_rms_rel = rep->pressure_gradient_error_rel = -1;
  rep->uniform_deviation_rel = rep->uniform_pressure_deviation_rel = -1;
  {
    PetscReal m = 0;
    for (PetscInt v = 0; v < fs->nv; v++) {
      PetscReal e = 0;
      for (PetscInt d = 0; d < 3; d++) e += PetscSqr(fs->Xn1[3 * v + d] - fs->X0[3 * v + d]);
      m = PetscMax(m, e);
    }
    m = PetscSqrtReal(m);
    PetscCall(MPIU_Allreduce(&m, &rep->max_mesh_displacement, 1, MPIU_REAL, MPIU_MAX, fs->comm));
  }
  if (fs->verify == FLUID_VERIFY_PIPE) PetscCall(FluidVerifyPipe(fs, rep));
  if (fs->verify == FLUID_VERIFY_UNIFORM) PetscCall(FluidVerifyUniform(fs, rep));
  PetscFunctionReturn(PETSC_SUCCESS);
}
