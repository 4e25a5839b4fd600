# Unit test of the coupler's accelerations (coupler/cplaccel.c, cplaccel_iqn.c, compiled into the
# test so that it can look at IQN-IMVJ's Jacobian); serial, a few seconds. What it asserts and why:
# test_accel.c.
find_package(LAPACK REQUIRED)
add_executable(test-coupler-accel test_accel.c)
target_include_directories(test-coupler-accel PRIVATE ${CMAKE_SOURCE_DIR}/coupler)
target_link_libraries(test-coupler-accel PRIVATE fsicommon ${LAPACK_LIBRARIES})
set_target_properties(test-coupler-accel PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME coupler-accel COMMAND test-coupler-accel -tmpdir ${CMAKE_CURRENT_BINARY_DIR} -malloc_debug)
set_tests_properties(coupler-accel PROPERTIES TIMEOUT 60)
