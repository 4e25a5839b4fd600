# Hard cases stay numerically stable (the mission's strong added mass, high Reynolds number, large
# wall motion): test_hard.py says what each asserts and why.
find_program(PYTHON3 python3 REQUIRED)
find_program(GMSH gmsh)
if(GMSH)
  foreach(t high_re added_mass large_motion)
    add_test(NAME hard-${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_hard.py ${t})
    set_tests_properties(hard-${t} PROPERTIES
      ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR};GMSH=${GMSH};FSI_WORK=${CMAKE_CURRENT_BINARY_DIR}/work"
      PROCESSORS 2 TIMEOUT 400)
  endforeach()
else()
  message(STATUS "gmsh not found: the hard-case tests are not registered")
endif()
