/* What the tube executables share beyond the numerics: the interface nodes (one per cell) split over
 * the ranks of a component, the test switch that makes a component die mid-step on purpose, and the
 * solid component's run (two executables, two ways of solving the tube law). */
#pragma once
#include "tube1d.h"
#include <fsiparticipant.h>

typedef enum { TUBE1D_DIE_EXIT, TUBE1D_DIE_ABORT, TUBE1D_DIE_SEGV } Tube1dDieMode;

typedef struct {
  PetscInt step; /* -1: never */
  PetscMPIInt rank;
  Tube1dDieMode mode;
  char option[32]; /* e.g. "-fluid_die_at_step", for the message */
} Tube1dDie;

/* Reads -<prefix>die_at_step N, -<prefix>die_mode exit|abort|segv, -<prefix>die_rank R. Collective. */
PetscErrorCode Tube1dDieSetFromOptions(MPI_Comm comm, const char prefix[], Tube1dDie *die);
/* Ends this process on purpose when step is the chosen one and this is the chosen rank. Not collective. */
PetscErrorCode Tube1dDieCheck(const Tube1dDie *die, MPI_Comm comm, PetscInt step);

/* The interface nodes of this rank: a contiguous block of cells [*start, *start + *n), global id = cell
   index, coordinates (0, 0, z_centre). Free gids and coords with PetscFree2(). Collective. */
PetscErrorCode Tube1dInterfaceCreate(MPI_Comm comm, const Tube1dParams *par, PetscInt *start, PetscInt *n,
                                     PetscInt **gids, PetscReal **coords);

/* The solid component: reads "pressure", writes "area". newton = PETSC_FALSE: the tube law pointwise;
   PETSC_TRUE: the same law solved for the area by Newton on the inverse law. */
PetscErrorCode Tube1dSolidRun(PetscBool newton);
