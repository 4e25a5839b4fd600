/* Standalone driver of the solid library for the tests: the same time loop as fsi-solid alone
 * (-time_dt, -time_steps), then the verification figures, checked against bounds.
 * Usage: solid_run -solid_... -time_dt DT -time_steps N [-output DIR]
 *        [-expect key:max,key:max] [-expect_min key:min]   (exit code 1 when a bound fails)
 *        [-interface_force fx,fy,fz] (N on every node of -solid_interface)
 *        [-expect_interface interface_ux_max:v] [-expect_min_interface interface_ux_min:v] */
#include "solid.h"
#include "solidverify.h"
#include <petsctime.h>

static PetscErrorCode CheckBounds(const char *opt, PetscBool upper, PetscInt n, const char *const keys[],
                                  const PetscReal values[], PetscBool *ok)
{
  char *items[16];
  PetscInt nitems = 16;
  PetscBool set;

  PetscFunctionBeginUser;
  PetscCall(PetscOptionsGetStringArray(NULL, NULL, opt, items, &nitems, &set));
  for (PetscInt i = 0; set && i < nitems; i++) {
    char *colon     = strchr(items[i], ':');
    PetscBool found = PETSC_FALSE;
    PetscCheck(colon, PETSC_COMM_WORLD, PETSC_ERR_USER_INPUT, "%s wants key:bound, got %s", opt, items[i]);
    *colon = 0;
    for (PetscInt k = 0; k < n; k++)
      if (!strcmp(keys[k], items[i])) {
        PetscReal b = atof(colon + 1);
        found       = PETSC_TRUE;
        if (upper ? !(values[k] <= b) : !(values[k] >= b)) {
          *ok = PETSC_FALSE;
          PetscCall(PetscPrintf(PETSC_COMM_WORLD, "FAIL: %s = %g, bound %s %g\n", keys[k], (double)values[k],
                                upper ? "<=" : ">=", (double)b));
        }
      }
    if (!found) {
      *ok = PETSC_FALSE;
      PetscCall(PetscPrintf(PETSC_COMM_WORLD, "FAIL: no figure %s\n", items[i]));
    }
    PetscCall(PetscFree(items[i]));
  }
  PetscFunctionReturn(PETSC_SUCCESS);
}

static PetscErrorCode DumpDisplacement(FsiSolid s, const char path[])
{
  PetscInt n, *gids, *allg = NULL, total = 0;
  PetscReal *u, *allu = NULL;
  PetscMPIInt size, rank, *counts = NULL, *displs = NULL, *counts3 = NULL, *displs3 = NULL, nn = 0;

  PetscFunctionBeginUser;
  PetscCall(FsiSolidGetNodalDisplacement(s, &n, &gids, &u));
  PetscCallMPI(MPI_Comm_size(PETSC_COMM_WORLD, &size));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCall(PetscMPIIntCast(n, &nn));
  if (!rank) PetscCall(PetscMalloc4(size, &counts, size, &displs, size, &counts3, size, &displs3));
  PetscCallMPI(MPI_Gather(&nn, 1, MPI_INT, counts, 1, MPI_INT, 0, PETSC_COMM_WORLD));
  if (!rank) {
    for (PetscMPIInt r = 0; r < size; r++) {
      displs[r]  = (PetscMPIInt)total;
      counts3[r] = 3 * counts[r];
      displs3[r] = 3 * displs[r];
      total += counts[r];
    }
    PetscCall(PetscMalloc2(total, &allg, 3 * total, &allu));
  }
  PetscCallMPI(MPI_Gatherv(gids, nn, MPIU_INT, allg, counts, displs, MPIU_INT, 0, PETSC_COMM_WORLD));
  PetscCallMPI(MPI_Gatherv(u, 3 * nn, MPIU_REAL, allu, counts3, displs3, MPIU_REAL, 0, PETSC_COMM_WORLD));
  if (!rank) {
    FILE *f;
    PetscReal *sorted;
    PetscCall(PetscMalloc1(3 * total, &sorted));
    for (PetscInt i = 0; i < total; i++)
      for (PetscInt d = 0; d < 3; d++) sorted[3 * allg[i] + d] = allu[3 * i + d];
    PetscCall(PetscFOpen(PETSC_COMM_SELF, path, "w", &f));
    for (PetscInt i = 0; i < total; i++)
      PetscCall(PetscFPrintf(PETSC_COMM_SELF, f, "%" PetscInt_FMT " %.17g %.17g %.17g\n", i, (double)sorted[3 * i],
                             (double)sorted[3 * i + 1], (double)sorted[3 * i + 2]));
    PetscCall(PetscFClose(PETSC_COMM_SELF, f));
    PetscCall(PetscFree(sorted));
    PetscCall(PetscFree2(allg, allu));
    PetscCall(PetscFree4(counts, displs, counts3, displs3));
  }
  PetscCall(PetscFree(gids));
  PetscCall(PetscFree(u));
  PetscFunctionReturn(PETSC_SUCCESS);
}

int main(int argc, char **argv)
{
  FsiSolid s;
  FsiSolidVerify v;
  PetscReal dt = 1.0, t = 0;
  PetscInt nsteps              = 1, n, every;
  char dir[PETSC_MAX_PATH_LEN] = "";
  const char *const *keys;
  const PetscReal *values;
  PetscBool ok = PETSC_TRUE;
  PetscLogDouble t0, t1;
  PetscInt newton_total = 0;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCall(PetscOptionsGetReal(NULL, NULL, "-time_dt", &dt, NULL));
  PetscCall(PetscOptionsGetInt(NULL, NULL, "-time_steps", &nsteps, NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-output", dir, sizeof(dir), NULL));
  PetscCall(FsiSolidCreate(PETSC_COMM_WORLD, &s));
  PetscCall(FsiSolidSetFromOptions(s));
  PetscCall(FsiSolidSetUp(s));
  PetscCall(FsiSolidVerifyCreate(s, &v));
  if (dir[0]) PetscCall(FsiSolidOutputOpen(s, dir));
  PetscCall(FsiSolidGetOutputEvery(s, &every));
  PetscCall(PetscTime(&t0));
  {
    /* -interface_force fx,fy,fz: the same nodal force (N) on every interface node, as the coupler
       would hand it over */
    PetscReal f[3] = {0, 0, 0}, *fall;
    PetscInt nf    = 3, ni;
    PetscBool set;
    PetscCall(PetscOptionsGetRealArray(NULL, NULL, "-interface_force", f, &nf, &set));
    PetscCall(FsiSolidGetInterface(s, &ni, NULL, NULL));
    if (set) {
      PetscCall(PetscMalloc1(3 * ni + 1, &fall));
      for (PetscInt i = 0; i < 3 * ni; i++) fall[i] = f[i % 3];
      PetscCall(FsiSolidSetInterfaceForce(s, fall));
      PetscCall(PetscFree(fall));
    }
  }
  for (PetscInt step = 0; step < nsteps; step++) {
    FsiSolidStats st;
    PetscCall(FsiSolidSolveStep(s, t, dt));
    PetscCall(FsiSolidAcceptStep(s));
    t += dt;
    PetscCall(FsiSolidGetStats(s, &st));
    newton_total += st.newton_iterations;
    PetscCall(FsiSolidVerifyStep(v, step, t));
    PetscCall(PetscTime(&t1));
    PetscCall(FsiSolidWriteOutput(s, step + 1, t, t1 - t0));
  }
  if (dir[0] && every <= 0) PetscCall(FsiSolidWriteOutput(s, -1, t, 0));
  {
    /* -dump FILE: every node's displacement by global id, for the comparison across rank counts */
    char dump[PETSC_MAX_PATH_LEN];
    PetscBool set;
    PetscCall(PetscOptionsGetString(NULL, NULL, "-dump", dump, sizeof(dump), &set));
    if (set) PetscCall(DumpDisplacement(s, dump));
  }
  PetscCall(FsiSolidVerifyGetFigures(v, &n, &keys, &values));
  {
    /* interface displacement range, component x: the coupled path's output */
    PetscInt ni;
    PetscReal *d, mn = PETSC_MAX_REAL, mx = -PETSC_MAX_REAL;
    static const char *ikeys[2];
    static PetscReal ivalues[2];
    PetscCall(FsiSolidGetInterface(s, &ni, NULL, NULL));
    PetscCall(PetscMalloc1(3 * ni + 1, &d));
    PetscCall(FsiSolidGetInterfaceDisplacement(s, d));
    for (PetscInt i = 0; i < ni; i++) mn = PetscMin(mn, d[3 * i]), mx = PetscMax(mx, d[3 * i]);
    PetscCall(PetscFree(d));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &mn, 1, MPIU_REAL, MPI_MIN, PETSC_COMM_WORLD));
    PetscCall(MPIU_Allreduce(MPI_IN_PLACE, &mx, 1, MPIU_REAL, MPI_MAX, PETSC_COMM_WORLD));
    if (mx >= mn) {
      ikeys[0] = "interface_ux_min", ikeys[1] = "interface_ux_max", ivalues[0] = mn, ivalues[1] = mx;
      for (PetscInt k = 0; k < 2; k++)
        PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s = %.10g\n", ikeys[k], (double)ivalues[k]));
      PetscCall(CheckBounds("-expect_interface", PETSC_TRUE, 2, ikeys, ivalues, &ok));
      PetscCall(CheckBounds("-expect_min_interface", PETSC_FALSE, 2, ikeys, ivalues, &ok));
    }
  }
  for (PetscInt k = 0; k < n; k++) PetscCall(PetscPrintf(PETSC_COMM_WORLD, "%s = %.10g\n", keys[k], (double)values[k]));
  PetscCall(PetscPrintf(PETSC_COMM_WORLD, "newton_iterations_mean = %g\n", (double)newton_total / nsteps));
  PetscCall(CheckBounds("-expect", PETSC_TRUE, n, keys, values, &ok));
  PetscCall(CheckBounds("-expect_min", PETSC_FALSE, n, keys, values, &ok));
  PetscCall(FsiSolidVerifyDestroy(&v));
  PetscCall(FsiSolidDestroy(&s));
  PetscCall(PetscFinalize());
  return ok ? 0 : 1;
}
