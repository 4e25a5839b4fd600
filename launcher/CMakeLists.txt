# The launcher: fsirun (a shell script) asks fsi-case for the checked mpirun line of a case.
add_executable(fsi-case fsi-case.c)
target_link_libraries(fsi-case PRIVATE fsicommon)
add_custom_command(OUTPUT ${CMAKE_BINARY_DIR}/bin/fsirun
  COMMAND ${CMAKE_COMMAND} -E copy ${CMAKE_CURRENT_SOURCE_DIR}/fsirun ${CMAKE_BINARY_DIR}/bin/fsirun
  DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/fsirun)
add_custom_target(fsirun ALL DEPENDS ${CMAKE_BINARY_DIR}/bin/fsirun)
