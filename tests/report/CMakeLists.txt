# The report of an elastic against a rigid run (issue 6, tools/report/fsireport.py): a short coupled
# pulse-tube run and the same case as a rigid scene, the report of the two, its figures checked against
# the runs' raw files. The report needs numpy, h5py and matplotlib: the test runs the first python3 that
# imports them (/usr/bin/python3 first: Debian's python3-numpy python3-h5py python3-matplotlib are for it).
find_program(GMSH_REPORT gmsh)
fsi_find_python(FSI_REPORT_PYTHON "import numpy, h5py, matplotlib")
if(NOT FSI_REPORT_PYTHON)
  message(STATUS "no python3 imports numpy, h5py and matplotlib (Debian: python3-numpy python3-h5py python3-matplotlib): the report tests are not registered")
elseif(NOT GMSH_REPORT)
  message(STATUS "gmsh not found: test report-pulse_tube is not registered")
endif()
if(FSI_REPORT_PYTHON)
  set(env "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR};FSI_WORK=${CMAKE_CURRENT_BINARY_DIR}/work")
  foreach(t window bend)
    add_test(NAME report-${t} COMMAND ${FSI_REPORT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py ${t})
    set_tests_properties(report-${t} PROPERTIES ENVIRONMENT "${env}" TIMEOUT 120)
  endforeach()
  # The study script on the real ICA (cases/ica/study, hex-demo pair), 19 steps rigid and elastic through the
  # inflow's peak, its report, a stopped and resumed study, and the wall held at its ends only with its
  # control (test_ica_study.py): 210 s on 2 cores beside other runs (24 Dec 2026), 4 processes.
  add_test(NAME report-ica_study COMMAND ${FSI_REPORT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_ica_study.py)
  set_tests_properties(report-ica_study PROPERTIES ENVIRONMENT "${env}" PROCESSORS 2 TIMEOUT 900)
  # A user's own case from meshes and a measured inflow (tools/newcase), and the study on it: about 30 s.
  add_test(NAME report-newcase COMMAND ${FSI_REPORT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_newcase.py)
  set_tests_properties(report-newcase PROPERTIES ENVIRONMENT "${env}" PROCESSORS 2 TIMEOUT 600)
  if(GMSH_REPORT)
    add_test(NAME report-pulse_tube COMMAND ${FSI_REPORT_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/test_report.py pulse_tube)
    set_tests_properties(report-pulse_tube PROPERTIES ENVIRONMENT "${env};GMSH=${GMSH_REPORT}" PROCESSORS 2 TIMEOUT 300)
  endif()
endif()
