# Tests, registered with ctest. Each subfolder with a CMakeLists.txt holds one group of them.
# Coupled tests start the real executables with mpirun through tests/run-mpi (which adds the
# switches Open MPI needs as root and on few cores).
set(FSI_MPIRUN ${CMAKE_SOURCE_DIR}/tests/run-mpi)
file(GLOB FSI_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${FSI_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
