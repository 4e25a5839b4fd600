file(GLOB FSI_coupler_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.c)
add_executable(fsi-coupler ${FSI_coupler_SOURCES})
# BLAS and LAPACK (IQN-IMVJ's SVD) are PETSc's dependencies, but its pkg-config file names only libpetsc;
# Debian's PETSc and LAPACK both use 32-bit BLAS integers (PetscBLASInt), as meshmotion/ assumes too
find_package(LAPACK REQUIRED)
target_link_libraries(fsi-coupler PRIVATE fsicommon ${LAPACK_LIBRARIES})
