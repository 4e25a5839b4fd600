# fsi-fluid verification cases (cases/poiseuille, womersley, windkessel, fluid-moving) through fsirun.
find_program(PYTHON3 python3 REQUIRED)
foreach(t poiseuille windkessel ranks bad_input womersley moving uniform windkessel_ica predictor slab_jacobian_keep bifurcation windkessel_tune)
  add_test(NAME fluid-${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_fluid.py ${t})
  set_tests_properties(fluid-${t} PROPERTIES
    ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR}"
    PROCESSORS 2 TIMEOUT 300)
endforeach()
# the Womersley verification's seven runs: 60-110 s
set_tests_properties(fluid-womersley PROPERTIES TIMEOUT 600)
# Continuing a run from its fluid-state.h5 (fluid/fluidrestart.c)
add_test(NAME fluid-restart COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_restart.py)
set_tests_properties(fluid-restart PROPERTIES
  ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR}"
  PROCESSORS 2 TIMEOUT 300)
