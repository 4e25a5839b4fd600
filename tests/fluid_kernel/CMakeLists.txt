# The DSD/SST space-time element kernels (fluid/stkernel.c): serial, a second or less each.
add_executable(test-stkernel test_stkernel.c)
target_link_libraries(test-stkernel PRIVATE fsifluid m)
foreach(name jacobian gcl hydrostatic tau volume newton)
  add_test(NAME fluid_kernel_${name} COMMAND test-stkernel ${name})
  set_tests_properties(fluid_kernel_${name} PROPERTIES TIMEOUT 60 LABELS fluid_kernel)
endforeach()
