cmake_minimum_required(VERSION 3.18)
project(cardiofsi VERSION 0.1.0 LANGUAGES C)

# A partitioned fluid-structure interaction framework for arterial blood flow:
# fsi-coupler, fsi-fluid, fsi-solid, fsi-meshmotion and the launcher fsirun,
# all placed in build/bin/.

if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
set(CMAKE_C_STANDARD 11)
set(CMAKE_C_STANDARD_REQUIRED ON)
set(CMAKE_C_EXTENSIONS ON)
add_compile_options(-Wall -Wextra -Wno-unused-parameter)

# The element kernels (the fluid's space-time Jacobian and residual above all) vectorise and use FMA
# for the CPU that builds them: at the seed's size the fluid's Jacobian assembly takes 25-30% less
# time than with the generic x86-64 code (README.md, Performance). Turn it off to build on one CPU for
# another (a login node for older compute nodes).
option(FSI_NATIVE "Compile for the building machine's CPU (-march=native)" ON)
if(FSI_NATIVE)
  include(CheckCCompilerFlag)
  check_c_compiler_flag(-march=native FSI_HAVE_MARCH_NATIVE)
  if(FSI_HAVE_MARCH_NATIVE)
    add_compile_options(-march=native)
  endif()
endif()

option(FSI_SANITIZE "Build with -fsanitize=address,undefined" OFF)
if(FSI_SANITIZE)
  add_compile_options(-fsanitize=address,undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Dependencies, all from Debian 12 packages (the quickstart script installs them).
find_package(MPI REQUIRED COMPONENTS C)
find_package(PkgConfig REQUIRED)
pkg_check_modules(PETSC REQUIRED IMPORTED_TARGET PETSc)
set(HDF5_PREFER_PARALLEL TRUE)
pkg_check_modules(HDF5 REQUIRED IMPORTED_TARGET hdf5-openmpi)
# libyaml (petsc-dev brings it: PETSc reads the case files with it): where a case file is no valid YAML
pkg_check_modules(YAML REQUIRED IMPORTED_TARGET yaml-0.1)
find_path(METIS_INCLUDE_DIR metis.h REQUIRED)
find_library(METIS_LIBRARY metis REQUIRED)
add_library(metis::metis UNKNOWN IMPORTED)
set_target_properties(metis::metis PROPERTIES IMPORTED_LOCATION ${METIS_LIBRARY}
  INTERFACE_INCLUDE_DIRECTORIES ${METIS_INCLUDE_DIR})

find_program(MPIEXEC_EXE NAMES mpirun mpiexec REQUIRED)

enable_testing()

add_subdirectory(common)
add_subdirectory(coupler)
add_subdirectory(fluid)
add_subdirectory(solid)
add_subdirectory(meshmotion)
add_subdirectory(launcher)
add_subdirectory(tools/windkessel)
add_subdirectory(tests)
if(EXISTS ${CMAKE_SOURCE_DIR}/bench/CMakeLists.txt)
  add_subdirectory(bench)
endif()
