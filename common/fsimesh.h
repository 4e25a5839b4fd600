/* Mesh input shared by the solvers: a Gmsh file (format 2.2 or 4.1) becomes a distributed DMPlex.
 *
 *   DM dm;
 *   const char *groups[] = {"wall", "inner", "ends"};
 *   FsiMeshLoad(PETSC_COMM_WORLD, "wall.msh", 3, groups, &dm);      // read, check, partition, distribute
 *   FsiMeshGetGroupNodes(dm, "inner", &n, &vertices, &gids, &coords); // nodes of a physical group
 *
 * - Physical groups become DMLabels named after the group (Gmsh's -dm_plex_gmsh_use_regions). The
 *   label marks the entities of the group (cells of a volume group, faces of a surface group).
 * - The mesh is read on rank 0, its elements checked (tetrahedra or hexahedra only; no inverted or
 *   degenerate element), partitioned with METIS (METIS_PartGraphKway on the cell dual graph) and
 *   distributed without overlap through PETSCPARTITIONERSHELL.
 * - Every vertex and cell carries a global id that does not depend on the number of ranks: its number
 *   in the serial mesh (vertex: 0 .. nvertices-1, cell: 0 .. ncells-1, in the order of the file).
 * - Vertex ownership: a vertex shared by several ranks is owned by exactly one of them (the root of
 *   the point SF). Helpers that return nodes return the owned ones only.
 *
 * Cell vertex order is DMPlex's closure order: for a tetrahedron det[x1-x0, x2-x0, x3-x0] < 0 when it
 * is valid (DMPlex orients the first face inwards); for a hexahedron the reference vertices are
 * (-1,-1,-1) (-1,1,-1) (1,1,-1) (1,-1,-1) (-1,-1,1) (1,-1,1) (1,1,1) (-1,1,1).
 */
#pragma once
#include <petscdmplex.h>

#if PETSC_VERSION_LT(3, 19, 0) && !defined(PETSC_SUCCESS)
#define PETSC_SUCCESS 0
#endif

#define FSI_MESH_MAX_CELL_VERTICES 8

/* Reads `file` on rank 0 of `comm`, checks that each of the `ngroups` physical groups exists (error
   naming the file and the group), checks every element, partitions with METIS and distributes.
   The returned DM is interpolated (faces and edges exist) and named after the file. Collective. */
PetscErrorCode FsiMeshLoad(MPI_Comm comm, const char file[], PetscInt ngroups, const char *const groups[], DM *dm);

/* Error (PETSC_ERR_USER_INPUT, naming the mesh file and the group) unless the physical group exists
   and marks at least one entity on some rank. Collective. */
PetscErrorCode FsiMeshCheckGroup(DM dm, const char group[]);
/* PETSC_TRUE if the group exists with at least one entity on some rank. Collective. */
PetscErrorCode FsiMeshHasGroup(DM dm, const char group[], PetscBool *has);

/* Error naming the first (lowest global id) inverted or degenerate cell. Collective. */
PetscErrorCode FsiMeshCheckOrientation(DM dm);

/* The rank-independent global ids of this rank's vertices (indexed by point - vStart) and cells
   (indexed by point - cStart). Borrowed arrays, valid while the DM lives. Not collective. */
PetscErrorCode FsiMeshGetVertexGlobalIds(DM dm, const PetscInt **gids);
PetscErrorCode FsiMeshGetCellGlobalIds(DM dm, const PetscInt **gids);
/* The number of vertices in the whole (serial) mesh. Not collective. */
PetscErrorCode FsiMeshGetGlobalVertexCount(DM dm, PetscInt *n);
/* The file the mesh was read from. Not collective. */
PetscErrorCode FsiMeshGetFileName(DM dm, const char **file);

/* PETSC_TRUE if this rank owns vertex point v (a shared vertex has one owner). Not collective. */
PetscErrorCode FsiMeshIsVertexOwned(DM dm, PetscInt v, PetscBool *owned);

/* The vertices of the closure of a group's entities that this rank owns, sorted by global id:
   their local point numbers, global ids and coordinates (3 per node). Arrays allocated with
   PetscMalloc; free them with PetscFree (any may be NULL if not wanted). Collective (checks the group). */
PetscErrorCode FsiMeshGetGroupNodes(DM dm, const char group[], PetscInt *n, PetscInt **vertices, PetscInt **gids,
                                    PetscReal **coords);

/* The boundary faces of a group on this rank (faces of the group's entities; each face belongs to
   one cell of this rank since the mesh has no overlap). Free with PetscFree. Collective. */
PetscErrorCode FsiMeshGetGroupFaces(DM dm, const char group[], PetscInt *n, PetscInt **faces);

/* The vertices of cell or face `p` in closure order, and their coordinates (3 per vertex). `verts`
   and `coords` hold at least FSI_MESH_MAX_CELL_VERTICES entries (times 3). Not collective. */
PetscErrorCode FsiMeshGetPointVertices(DM dm, PetscInt p, PetscInt *nv, PetscInt verts[], PetscReal coords[]);

/* The signed volume measure of a cell from its vertex coordinates: the smallest Jacobian determinant
   over the corners (hexahedron) or 6 x volume (tetrahedron); positive for a valid cell. Not collective. */
PetscReal FsiMeshCellMinJacobian(DMPolytopeType ct, const PetscReal coords[]);
