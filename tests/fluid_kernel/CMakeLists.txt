# The DSD/SST space-time element kernels (fluid/stkernel.c): serial, a second or less each.
add_executable(test-stkernel test_stkernel.c)
target_link_libraries(test-stkernel PRIVATE fsifluid m)
foreach(name jacobian gcl hydrostatic tau volume newton viscous)
  add_test(NAME fluid_kernel_${name} COMMAND test-stkernel ${name})
  set_tests_properties(fluid_kernel_${name} PROPERTIES TIMEOUT 60 LABELS fluid_kernel)
endforeach()
# Newton on a small curved vessel with an exact LU solve converges quadratically (issue 3; fluid/stkernel.h, h_RGN)
find_program(PYTHON3 python3 REQUIRED)
add_test(NAME fluid_kernel_curved_newton COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_curved_newton.py)
set_tests_properties(fluid_kernel_curved_newton PROPERTIES
  ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR}"
  TIMEOUT 120 LABELS fluid_kernel)
