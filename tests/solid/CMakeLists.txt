# Solid tests: mesh I/O, then the wall's physics through libfsisolid.
add_executable(test_solid_mesh test_mesh.c)
target_link_libraries(test_solid_mesh PRIVATE fsicommon)

set(LAME_GEO ${CMAKE_SOURCE_DIR}/cases/lame/lame.geo)
set(SOLID_TEST_DIR ${CMAKE_CURRENT_BINARY_DIR})
find_program(GMSH_EXE gmsh REQUIRED)
# Meshes are generated at test time by a fixture.
foreach(kind hex tet)
  if(kind STREQUAL hex)
    set(hx 1)
  else()
    set(hx 0)
  endif()
  foreach(nr 1 2 4 8)
    add_test(NAME solid_mesh_lame_${kind}${nr}
      COMMAND ${GMSH_EXE} -3 -setnumber hex ${hx} -setnumber nr ${nr} -format msh41 -v 0
              -o ${SOLID_TEST_DIR}/lame-${kind}${nr}.msh ${LAME_GEO})
    set_tests_properties(solid_mesh_lame_${kind}${nr} PROPERTIES FIXTURES_SETUP lame_${kind}${nr})
  endforeach()
endforeach()
add_test(NAME solid_mesh_lame_hex2_msh22
  COMMAND ${GMSH_EXE} -3 -setnumber hex 1 -setnumber nr 2 -format msh22 -v 0 -o ${SOLID_TEST_DIR}/lame-hex2-v22.msh ${LAME_GEO})
set_tests_properties(solid_mesh_lame_hex2_msh22 PROPERTIES FIXTURES_SETUP lame_hex2_v22)

foreach(m hex2 tet2)
  foreach(np 1 2)
    add_test(NAME solid_mesh_io_${m}_np${np}
      COMMAND ${FSI_MPIRUN} -np ${np} $<TARGET_FILE:test_solid_mesh> -mesh ${SOLID_TEST_DIR}/lame-${m}.msh -output ${SOLID_TEST_DIR})
    set_tests_properties(solid_mesh_io_${m}_np${np} PROPERTIES FIXTURES_REQUIRED lame_${m} TIMEOUT 60)
  endforeach()
endforeach()
add_test(NAME solid_mesh_io_hex2_msh22_np2
  COMMAND ${FSI_MPIRUN} -np 2 $<TARGET_FILE:test_solid_mesh> -mesh ${SOLID_TEST_DIR}/lame-hex2-v22.msh -output ${SOLID_TEST_DIR})
set_tests_properties(solid_mesh_io_hex2_msh22_np2 PROPERTIES FIXTURES_REQUIRED lame_hex2_v22 TIMEOUT 60)

add_executable(solid_run solid_run.c)
target_link_libraries(solid_run PRIVATE fsisolid)
