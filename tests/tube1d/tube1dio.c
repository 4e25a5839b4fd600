/* CSV output of the tube executables, the same columns for the coupled fluid and the monolithic solver
 * so that a test can compare the files directly.
 *
 *   <basename>.csv         step,time,p_max,p_mean,a_max,a_mean,p_outlet,u_outlet,solves,newton_iterations
 *   <basename>-fields.csv  step,time,cell,z,u,p,a
 *
 * step is n (from 0) and time t_{n+1} for the step from t_n to t_{n+1}, as in the coupler's
 * coupling.csv; the values are those at t_{n+1}. Numbers have 17 significant digits (exact round trip).
 */
#include "tube1d.h"

PetscErrorCode Tube1dCSVOpen(const char dir[], const char basename[], Tube1dCSV *csv)
{
  char path[PETSC_MAX_PATH_LEN];

  PetscFunctionBeginUser;
  PetscCall(PetscSNPrintf(path, sizeof path, "%s/%s.csv", dir, basename));
  csv->series = fopen(path, "w");
  PetscCheck(csv->series, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write the time series %s", path);
  PetscCall(PetscSNPrintf(path, sizeof path, "%s/%s-fields.csv", dir, basename));
  csv->fields = fopen(path, "w");
  PetscCheck(csv->fields, PETSC_COMM_SELF, PETSC_ERR_FILE_OPEN, "cannot write the fields %s", path);
  fprintf(csv->series, "step,time,p_max,p_mean,a_max,a_mean,p_outlet,u_outlet,solves,newton_iterations\n");
  fprintf(csv->fields, "step,time,cell,z,u,p,a\n");
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dCSVWriteStep(Tube1dCSV *csv, const Tube1dParams *par, PetscInt step, PetscReal time,
                                  const Tube1dState *s, PetscInt solves, PetscInt newton)
{
  PetscReal pmax = PETSC_MIN_REAL, amax = PETSC_MIN_REAL, psum = 0, asum = 0;

  PetscFunctionBeginUser;
  for (PetscInt i = 0; i < s->n; i++) {
    pmax = PetscMax(pmax, s->p[i]);
    amax = PetscMax(amax, s->a[i]);
    psum += s->p[i];
    asum += s->a[i];
  }
  fprintf(csv->series,
          "%" PetscInt_FMT ",%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%.17g,%" PetscInt_FMT ",%" PetscInt_FMT "\n", step,
          (double)time, (double)pmax, (double)(psum / s->n), (double)amax, (double)(asum / s->n),
          (double)s->p[s->n - 1], (double)s->u[s->n - 1], solves, newton);
  for (PetscInt i = 0; i < s->n; i++)
    fprintf(csv->fields, "%" PetscInt_FMT ",%.17g,%" PetscInt_FMT ",%.17g,%.17g,%.17g,%.17g\n", step, (double)time, i,
            (double)Tube1dCellCentre(par, i), (double)s->u[i], (double)s->p[i], (double)s->a[i]);
  PetscCheck(!ferror(csv->series) && !ferror(csv->fields), PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE,
             "writing the tube CSV files failed (disk full?)");
  PetscFunctionReturn(PETSC_SUCCESS);
}

PetscErrorCode Tube1dCSVClose(Tube1dCSV *csv)
{
  PetscFunctionBeginUser;
  if (csv->series)
    PetscCheck(fclose(csv->series) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "closing the tube time series failed");
  if (csv->fields)
    PetscCheck(fclose(csv->fields) == 0, PETSC_COMM_SELF, PETSC_ERR_FILE_WRITE, "closing the tube fields failed");
  csv->series = csv->fields = NULL;
  PetscFunctionReturn(PETSC_SUCCESS);
}
