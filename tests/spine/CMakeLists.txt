# The spine: protocol, coupler and launcher proven with toy components (closed-form answers).
add_executable(toy-fluid toy.c)
target_compile_definitions(toy-fluid PRIVATE TOY_ROLE_FLUID)
target_link_libraries(toy-fluid PRIVATE fsicommon)
add_executable(toy-solid toy.c)
target_link_libraries(toy-solid PRIVATE fsicommon)

find_program(PYTHON3 python3 REQUIRED)
foreach(t toy_iqnils toy_ranks toy_accels toy_first_iteration gauss_seidel_diverges die_exit die_abort die_segv die_api hang not_mpi outside_build nan_field wait_cpu
          dry_run scenes override bad_cases paths make_meshes)
  add_test(NAME spine-${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_spine.py ${t})
  set_tests_properties(spine-${t} PROPERTIES
    ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR}"
    PROCESSORS 2 TIMEOUT 300)
endforeach()
# these measure time or CPU: alone on the machine, so that a parallel ctest (-j2) cannot disturb them
set_tests_properties(spine-die_exit spine-die_abort spine-die_segv spine-die_api spine-hang spine-wait_cpu PROPERTIES RUN_SERIAL TRUE)
