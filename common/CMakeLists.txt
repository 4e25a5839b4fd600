# libfsicommon: what two or more executables share (case loading, the coupling protocol and the
# adapter API, mesh I/O and partitioning, output). Every .c file in this folder belongs to it.
file(GLOB FSI_COMMON_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_library(fsicommon STATIC ${FSI_COMMON_SOURCES})
target_include_directories(fsicommon PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(fsicommon PUBLIC PkgConfig::PETSC PkgConfig::HDF5 PkgConfig::YAML metis::metis MPI::MPI_C m)
