# The 1D elastic tube: reference components that prove the coupler (issue 2, "Proof").
#   libtube1d          pure numerics (tube1d.c) and CSV output (tube1dio.c), PETSc only, no MPI use
#   tube1d-unit        serial ctest of the numerics (no coupler)
#   tube1d-monolithic  one process, Newton on fluid and tube law together: the reference solution
#   tube1d-fluid       role fluid: reads "area", writes "pressure"; 1 or more ranks
#   tube1d-solid       role solid: reads "pressure", writes "area" (tube law, pointwise)
#   tube1d-solid-newton  the same law solved by Newton, a second swappable solid
add_library(tube1d STATIC tube1d.c tube1dio.c)
target_include_directories(tube1d PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(tube1d PUBLIC PkgConfig::PETSC MPI::MPI_C m)

add_executable(tube1d-unit unit.c)
target_link_libraries(tube1d-unit PRIVATE tube1d)
add_test(NAME tube1d-unit COMMAND tube1d-unit)
set_tests_properties(tube1d-unit PROPERTIES TIMEOUT 120 PASS_REGULAR_EXPRESSION "all checks passed")

# the components: the adapter API (fsicommon) plus what they share (tube1dcomponent.c, solidcomponent.c)
add_library(tube1dcomponent STATIC tube1dcomponent.c solidcomponent.c)
target_link_libraries(tube1dcomponent PUBLIC tube1d fsicommon)
add_executable(tube1d-monolithic monolithic.c)
target_link_libraries(tube1d-monolithic PRIVATE tube1dcomponent)
add_executable(tube1d-fluid fluid.c)
target_link_libraries(tube1d-fluid PRIVATE tube1dcomponent)
add_executable(tube1d-solid solid.c)
target_link_libraries(tube1d-solid PRIVATE tube1dcomponent)
add_executable(tube1d-solid-newton solid-newton.c)
target_link_libraries(tube1d-solid-newton PRIVATE tube1dcomponent)

# coupled across processes with the real fsi-coupler (tests/tube1d/test_tube1d.py)
find_program(PYTHON3 python3 REQUIRED)
foreach(t tight standard aitken_vs_iqnils iqnimvj gauss_seidel ranks swap dies)
  add_test(NAME tube1d-coupled-${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_tube1d.py ${t})
  set_tests_properties(tube1d-coupled-${t} PROPERTIES
    ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR}"
    PROCESSORS 2 TIMEOUT 300)
endforeach()
set_tests_properties(tube1d-coupled-dies PROPERTIES RUN_SERIAL TRUE)
