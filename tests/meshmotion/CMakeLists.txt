# fsi-meshmotion: pipe meshes made by gmsh from cases/meshmotion-pipe/pipe.geo at test time; the
# prescribed scene with a stand-in fluid that checks the mesh link (mmstandin.c).
add_executable(mm-fluid-standin mmstandin.c)
target_link_libraries(mm-fluid-standin PRIVATE fsicommon)
add_executable(mm-solid-standin mmstandin.c)
target_compile_definitions(mm-solid-standin PRIVATE STANDIN_ROLE_SOLID)
target_link_libraries(mm-solid-standin PRIVATE fsicommon)

find_program(PYTHON3 python3 REQUIRED)
find_program(GMSH gmsh)
if(GMSH)
  foreach(t expand bend ranks matrix_lag invert scene coupled bad_input fluid)
    add_test(NAME meshmotion-${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_meshmotion.py ${t})
    set_tests_properties(meshmotion-${t} PROPERTIES
      ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR};FSI_MPIRUN=${FSI_MPIRUN};GMSH=${GMSH};FSI_WORK=${CMAKE_CURRENT_BINARY_DIR}/work"
      PROCESSORS 2 TIMEOUT 120)
  endforeach()
else()
  message(STATUS "gmsh not found: the meshmotion tests are not registered")
endif()
