# Geometry tests (issue 6): each regenerates a case's coarse fluid and wall meshes with gmsh in the
# build tree, checks them in Python (groups, boundary split, matching interface nodes, positive
# elements, node counts, volumes) and loads them with FsiMeshLoad on 1 and 2 ranks (geo_load).
# Without gmsh the tests that need it are skipped with a message.
add_executable(geo_load geo_load.c)
target_link_libraries(geo_load PRIVATE fsicommon)

find_program(PYTHON3 python3 REQUIRED)
find_program(GMSH_EXE gmsh)
if(NOT GMSH_EXE)
  message(STATUS "gmsh not found: the geometry tests that regenerate meshes will be skipped")
  set(GMSH_EXE "")
endif()
set(GEOMETRY_WORK ${CMAKE_CURRENT_BINARY_DIR}/work)
foreach(t pulse-tube-tet pulse-tube-hex pulse-tube-msh22 ica-tet ica-hex stl-artery stl-closed stl-bifurcation committed)
  add_test(NAME geometry-${t}
    COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_geometry.py ${t} --gmsh "${GMSH_EXE}"
            --workdir ${GEOMETRY_WORK} --loader $<TARGET_FILE:geo_load> --mpirun ${FSI_MPIRUN})
  set_tests_properties(geometry-${t} PROPERTIES SKIP_RETURN_CODE 77 PROCESSORS 2 TIMEOUT 300)
endforeach()
