# The four executables together (issue 6): the pressure-pulse tube, coupled, on a coarse hexahedral
# pair made by gmsh at test time.
find_program(PYTHON3 python3 REQUIRED)
# fsi-continued reads the output's HDF5 fields: a python3 that imports numpy and h5py (Debian's
# /usr/bin/python3 with python3-numpy python3-h5py, which quickstart installs) runs the fsi tests
fsi_find_python(FSI_H5_PYTHON "import numpy, h5py")
if(FSI_H5_PYTHON)
  set(PYTHON3 ${FSI_H5_PYTHON})
else()
  message(STATUS "no python3 imports numpy and h5py (Debian: python3-numpy python3-h5py): fsi-continued will fail on its field check")
endif()
find_program(GMSH gmsh)
if(GMSH)
  # no resource lock: the tests share the pair of meshes in FSI_WORK, which fsitest.pulse_tube_pair
  # writes under a temporary name and moves, so that two tests starting together may both make it
  foreach(t pulse_tube ranks jacobian_keep traction_inlet mismatch no_leaks pulse_speed continued)
    add_test(NAME fsi-${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_fsi.py ${t})
    set_tests_properties(fsi-${t} PROPERTIES
      ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR};GMSH=${GMSH};FSI_WORK=${CMAKE_CURRENT_BINARY_DIR}/work"
      PROCESSORS 2 TIMEOUT 300)
  endforeach()
  # 55 coupled steps and the last 10 again (continued), 100-140 s on 2 idle cores: the time-out leaves room for a loaded machine
  set_tests_properties(fsi-pulse_speed PROPERTIES TIMEOUT 900)
  # about 20 coupled runs, 60-120 s alone (146-186 s in fresh-clone CIs on a machine 1.6x slower than usual, 24 Dec 2026)
  set_tests_properties(fsi-continued PROPERTIES TIMEOUT 900)
else()
  message(STATUS "gmsh not found: the fsi tests are not registered")
endif()
# The cases on the STL path's committed meshes (cases/stl-artery, cases/bifurcation), rigid and elastic: no gmsh needed.
foreach(t stl_artery bifurcation)
  add_test(NAME fsi-${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_fsi.py ${t})
  set_tests_properties(fsi-${t} PROPERTIES
    ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR}" PROCESSORS 2 TIMEOUT 900)
endforeach()
