# Tests, registered with ctest. Each subfolder with a CMakeLists.txt holds one group of them.
# Coupled tests start the real executables with mpirun through tests/run-mpi (which adds the
# switches Open MPI needs as root and on few cores).
set(FSI_MPIRUN ${CMAKE_SOURCE_DIR}/tests/run-mpi)

# fsi_find_python(VAR "import numpy, h5py"): the first python3 that runs the import (Debian's
# /usr/bin/python3 first, with the python3-* packages quickstart installs; then the one on PATH),
# or VAR empty.
function(fsi_find_python var imports)
  find_program(FSI_PATH_PYTHON3 python3)
  set(found "")
  foreach(py /usr/bin/python3 ${FSI_PATH_PYTHON3})
    if(NOT found AND EXISTS ${py})
      execute_process(COMMAND ${py} -c "${imports}" RESULT_VARIABLE rc OUTPUT_QUIET ERROR_QUIET)
      if(rc EQUAL 0)
        set(found ${py})
      endif()
    endif()
  endforeach()
  set(${var} ${found} PARENT_SCOPE)
endfunction()
file(GLOB FSI_TEST_DIRS LIST_DIRECTORIES true CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*)
foreach(dir ${FSI_TEST_DIRS})
  if(IS_DIRECTORY ${dir} AND EXISTS ${dir}/CMakeLists.txt)
    add_subdirectory(${dir})
  endif()
endforeach()
