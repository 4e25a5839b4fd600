/* Mesh loading and output checks: groups exist and lie where the geometry says, the global vertex
 * ids do not depend on the number of ranks (compared with a serial read of the same file on each
 * rank), every shared vertex has exactly one owner, and the HDF5/XDMF writer produces its files.
 * Usage: test_mesh -mesh FILE [-output DIR] */
#include "fsimesh.h"
#include "fsioutput.h"
#include <hdf5.h>

int main(int argc, char **argv)
{
  char file[PETSC_MAX_PATH_LEN] = "", dir[PETSC_MAX_PATH_LEN] = ".";
  DM dm, serial;
  const char *groups[] = {"wall", "inner", "outer", "xsym", "ysym", "bottom", "top"};
  PetscInt n, *gids, nglobal, ntotal;
  PetscReal *xyz;
  PetscMPIInt rank;

  PetscCall(PetscInitialize(&argc, &argv, NULL, NULL));
  PetscCallMPI(MPI_Comm_rank(PETSC_COMM_WORLD, &rank));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-mesh", file, sizeof(file), NULL));
  PetscCall(PetscOptionsGetString(NULL, NULL, "-output", dir, sizeof(dir), NULL));
  PetscCall(FsiMeshLoad(PETSC_COMM_WORLD, file, 7, groups, &dm));
  PetscCall(FsiMeshCheckOrientation(dm));
  PetscCall(FsiMeshLoad(PETSC_COMM_SELF, file, 0, NULL, &serial));
  PetscCall(FsiMeshGetGlobalVertexCount(dm, &nglobal));

  /* group geometry: inner at r = a, outer at r = b, planes */
  {
    const char *g[] = {"inner", "outer", "xsym", "ysym", "bottom"};
    for (int k = 0; k < 5; k++) {
      PetscReal maxerr = 0, lmax;
      PetscCall(FsiMeshGetGroupNodes(dm, g[k], &n, NULL, &gids, &xyz));
      for (PetscInt i = 0; i < n; i++) {
        PetscReal r = PetscSqrtReal(xyz[3 * i] * xyz[3 * i] + xyz[3 * i + 1] * xyz[3 * i + 1]), e = 0;
        if (k == 0) e = PetscAbsReal(r - 2e-3);
        if (k == 1) e = PetscAbsReal(r - 2.5e-3);
        if (k == 2) e = PetscAbsReal(xyz[3 * i]);
        if (k == 3) e = PetscAbsReal(xyz[3 * i + 1]);
        if (k == 4) e = PetscAbsReal(xyz[3 * i + 2]);
        maxerr = PetscMax(maxerr, e);
      }
      PetscCall(MPIU_Allreduce(&maxerr, &lmax, 1, MPIU_REAL, MPI_MAX, PETSC_COMM_WORLD));
      PetscCheck(lmax < 1e-9, PETSC_COMM_WORLD, PETSC_ERR_PLIB, "group %s: node off its surface by %g", g[k],
                 (double)lmax);
      PetscCall(PetscFree(gids));
      PetscCall(PetscFree(xyz));
    }
  }
  /* all vertices: owned once, gid coordinates equal the serial mesh's */
  {
    PetscInt vStart, vEnd, sStart, owned = 0;
    const PetscInt *gid;
    Vec X, XS;
    PetscSection cs, css;
    const PetscScalar *x, *xs;
    PetscReal maxerr = 0, gmax;
    PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
    PetscCall(DMPlexGetDepthStratum(serial, 0, &sStart, NULL));
    PetscCall(FsiMeshGetVertexGlobalIds(dm, &gid));
    PetscCall(DMGetCoordinatesLocal(dm, &X));
    PetscCall(DMGetCoordinateSection(dm, &cs));
    PetscCall(DMGetCoordinatesLocal(serial, &XS));
    PetscCall(DMGetCoordinateSection(serial, &css));
    PetscCall(VecGetArrayRead(X, &x));
    PetscCall(VecGetArrayRead(XS, &xs));
    for (PetscInt v = vStart; v < vEnd; v++) {
      PetscBool o;
      PetscInt off, soff;
      PetscCall(FsiMeshIsVertexOwned(dm, v, &o));
      owned += o;
      PetscCall(PetscSectionGetOffset(cs, v, &off));
      PetscCall(PetscSectionGetOffset(css, sStart + gid[v - vStart], &soff));
      for (int d = 0; d < 3; d++) maxerr = PetscMax(maxerr, PetscAbsReal(PetscRealPart(x[off + d] - xs[soff + d])));
    }
    PetscCall(VecRestoreArrayRead(X, &x));
    PetscCall(VecRestoreArrayRead(XS, &xs));
    PetscCall(MPIU_Allreduce(&owned, &ntotal, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
    PetscCall(MPIU_Allreduce(&maxerr, &gmax, 1, MPIU_REAL, MPI_MAX, PETSC_COMM_WORLD));
    PetscCheck(ntotal == nglobal, PETSC_COMM_WORLD, PETSC_ERR_PLIB,
               "%" PetscInt_FMT " owned vertices, mesh has %" PetscInt_FMT, ntotal, nglobal);
    PetscCheck(gmax == 0, PETSC_COMM_WORLD, PETSC_ERR_PLIB,
               "vertex ids differ from the serial mesh (coordinate mismatch %g)", (double)gmax);
  }
  /* output: coordinates as a nodal field, cell ids as a cell field */
  {
    FsiOutput out;
    PetscInt vStart, vEnd, cStart, cEnd;
    PetscReal *u, *cf;
    Vec X;
    const PetscScalar *x;
    const PetscInt *cgid;
    PetscCall(DMPlexGetDepthStratum(dm, 0, &vStart, &vEnd));
    PetscCall(DMPlexGetHeightStratum(dm, 0, &cStart, &cEnd));
    PetscCall(FsiMeshGetCellGlobalIds(dm, &cgid));
    PetscCall(PetscMalloc2(3 * (vEnd - vStart), &u, cEnd - cStart + 1, &cf));
    PetscCall(DMGetCoordinatesLocal(dm, &X));
    PetscCall(VecGetArrayRead(X, &x));
    for (PetscInt i = 0; i < 3 * (vEnd - vStart); i++) u[i] = PetscRealPart(x[i]);
    PetscCall(VecRestoreArrayRead(X, &x));
    for (PetscInt c = 0; c < cEnd - cStart; c++) cf[c] = cgid[c];
    PetscCall(FsiOutputCreate(dm, dir, "meshtest", &out));
    for (PetscInt s = 0; s < 2; s++) {
      PetscCall(FsiOutputBeginStep(out, s, 0.5 * s));
      PetscCall(FsiOutputAddNodalField(out, "position", 3, u));
      PetscCall(FsiOutputAddCellField(out, "cell_id", 1, cf));
      PetscCall(FsiOutputEndStep(out));
    }
    PetscCall(FsiOutputDestroy(&out));
    {
      /* the mesh file read back: the shapes the XDMF index states, connectivity within the vertices */
      PetscInt ncells, nlocal = cEnd - cStart, bad = 0;
      PetscCall(MPIU_Allreduce(&nlocal, &ncells, 1, MPIU_INT, MPI_SUM, PETSC_COMM_WORLD));
      if (!rank) {
        char path[PETSC_MAX_PATH_LEN];
        hid_t f, ds, sp;
        hsize_t dims[2];
        int *conn;
        PetscCall(PetscSNPrintf(path, sizeof(path), "%s/meshtest-mesh.h5", dir));
        f  = H5Fopen(path, H5F_ACC_RDONLY, H5P_DEFAULT);
        ds = H5Dopen2(f, "coordinates", H5P_DEFAULT);
        sp = H5Dget_space(ds);
        H5Sget_simple_extent_dims(sp, dims, NULL);
        bad += (dims[0] != (hsize_t)nglobal || dims[1] != 3);
        H5Sclose(sp);
        H5Dclose(ds);
        ds = H5Dopen2(f, "connectivity", H5P_DEFAULT);
        sp = H5Dget_space(ds);
        H5Sget_simple_extent_dims(sp, dims, NULL);
        bad += (dims[0] != (hsize_t)ncells || (dims[1] != 4 && dims[1] != 8));
        PetscCall(PetscMalloc1(dims[0] * dims[1], &conn));
        H5Dread(ds, H5T_NATIVE_INT, H5S_ALL, H5S_ALL, H5P_DEFAULT, conn);
        for (hsize_t i = 0; i < dims[0] * dims[1]; i++) bad += (conn[i] < 0 || conn[i] >= nglobal);
        {
          /* VTK/XDMF orientation: det(p1 - p0, p2 - p0, p3 - p0) > 0 (tetrahedron), det(p1 - p0,
             p3 - p0, p4 - p0) > 0 (hexahedron) */
          double *xf;
          hid_t dc = H5Dopen2(f, "coordinates", H5P_DEFAULT);
          PetscCall(PetscMalloc1(3 * nglobal, &xf));
          H5Dread(dc, H5T_NATIVE_DOUBLE, H5S_ALL, H5S_ALL, H5P_DEFAULT, xf);
          H5Dclose(dc);
          for (hsize_t c = 0; !bad && c < dims[0]; c++) {
            const int *r = &conn[c * dims[1]];
            int q[3]     = {r[1], dims[1] == 4 ? r[2] : r[3], dims[1] == 4 ? r[3] : r[4]};
            double e[3][3], det;
            for (int k = 0; k < 3; k++)
              for (int d = 0; d < 3; d++) e[k][d] = xf[3 * q[k] + d] - xf[3 * r[0] + d];
            det = e[0][0] * (e[1][1] * e[2][2] - e[1][2] * e[2][1]) -
                  e[0][1] * (e[1][0] * e[2][2] - e[1][2] * e[2][0]) + e[0][2] * (e[1][0] * e[2][1] - e[1][1] * e[2][0]);
            bad += !(det > 0);
          }
          PetscCall(PetscFree(xf));
        }
        PetscCall(PetscFree(conn));
        H5Sclose(sp);
        H5Dclose(ds);
        H5Fclose(f);
      }
      PetscCallMPI(MPI_Bcast(&bad, 1, MPIU_INT, 0, PETSC_COMM_WORLD));
      PetscCheck(!bad, PETSC_COMM_WORLD, PETSC_ERR_PLIB,
                 "meshtest-mesh.h5 does not have the shapes of the XDMF index, or a cell is not in VTK orientation");
    }
    PetscCall(PetscFree2(u, cf));
  }
  PetscCall(
      PetscPrintf(PETSC_COMM_WORLD, "mesh %s: %" PetscInt_FMT " vertices, ids and groups consistent\n", file, nglobal));
  PetscCall(DMDestroy(&serial));
  PetscCall(DMDestroy(&dm));
  PetscCall(PetscFinalize());
  return 0;
}
