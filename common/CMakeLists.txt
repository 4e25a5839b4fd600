# libfsicommon: what two or more executables share (case loading, the coupling protocol and the
# adapter API, mesh I/O and partitioning, output). Every .c file in this folder belongs to it.
file(GLOB FSI_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
# the keys the components query, for the "did you mean" of an unknown key (knownkeys.cmake)
set(FSI_KEY_SPECS "fluid_|${CMAKE_SOURCE_DIR}/fluid;solid_|${CMAKE_SOURCE_DIR}/solid;meshmotion_|${CMAKE_SOURCE_DIR}/meshmotion;cpl_|${CMAKE_SOURCE_DIR}/coupler;cpl_|${CMAKE_SOURCE_DIR}/common|prefixed")
file(GLOB FSI_KEY_SOURCES CONFIGURE_DEPENDS ${CMAKE_SOURCE_DIR}/fluid/*.c ${CMAKE_SOURCE_DIR}/solid/*.c
     ${CMAKE_SOURCE_DIR}/meshmotion/*.c ${CMAKE_SOURCE_DIR}/coupler/*.c ${CMAKE_SOURCE_DIR}/common/*.c)
# (a stamp as the output: the list is rewritten only when it changes, so that an edit which adds no
# key does not rebuild libfsicommon, and the command does not run again at every build)
add_custom_command(OUTPUT ${CMAKE_CURRENT_BINARY_DIR}/fsiknownkeys.stamp
  BYPRODUCTS ${CMAKE_CURRENT_BINARY_DIR}/fsiknownkeys.c
  COMMAND ${CMAKE_COMMAND} "-DSPECS=${FSI_KEY_SPECS}" -DOUT=${CMAKE_CURRENT_BINARY_DIR}/fsiknownkeys.c
          -DSTAMP=${CMAKE_CURRENT_BINARY_DIR}/fsiknownkeys.stamp -P ${CMAKE_CURRENT_SOURCE_DIR}/knownkeys.cmake
  DEPENDS ${FSI_KEY_SOURCES} ${CMAKE_CURRENT_SOURCE_DIR}/knownkeys.cmake
  COMMENT "the components' option keys (fsiknownkeys.c)" VERBATIM)
add_custom_target(fsiknownkeys DEPENDS ${CMAKE_CURRENT_BINARY_DIR}/fsiknownkeys.stamp)
add_library(fsicommon STATIC ${FSI_COMMON_SOURCES} ${CMAKE_CURRENT_BINARY_DIR}/fsiknownkeys.c)
add_dependencies(fsicommon fsiknownkeys)
target_include_directories(fsicommon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
find_package(Threads REQUIRED) # the start-up watch's thread (fsiinit.c)
target_link_libraries(fsicommon PUBLIC PkgConfig::PETSC PkgConfig::HDF5 PkgConfig::YAML metis::metis MPI::MPI_C Threads::Threads m)

# For a component built outside this tree (README.md, "Writing a component"): a pkg-config file in
# the build folder, `PKG_CONFIG_PATH=build/lib/pkgconfig pkg-config --cflags --libs fsicommon`. It
# names the source headers and the build's library (there is no install step).
file(WRITE ${CMAKE_BINARY_DIR}/lib/pkgconfig/fsicommon.pc
"Name: fsicommon
Description: the FSI framework's adapter API and shared code (common/), from the build folder
Version: 1
Requires: PETSc hdf5-openmpi yaml-0.1
Cflags: -I${CMAKE_CURRENT_SOURCE_DIR}
Libs: ${CMAKE_BINARY_DIR}/lib/libfsicommon.a -lmetis -lm -pthread
")
