/* The fsi-meshmotion component's run (mmdriver.c): called by main() after FsiInitialize. */
#pragma once
#include <petscsys.h>

PetscErrorCode MeshMotionRun(void);
