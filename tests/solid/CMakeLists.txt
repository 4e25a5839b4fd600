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
    # all of them write their files into ${SOLID_TEST_DIR}: never two at once under ctest -j
    set_tests_properties(solid_mesh_io_${m}_np${np} PROPERTIES FIXTURES_REQUIRED lame_${m} TIMEOUT 60 RESOURCE_LOCK solid_test_dir_io)
  endforeach()
endforeach()
add_test(NAME solid_mesh_io_hex2_msh22_np2
  COMMAND ${FSI_MPIRUN} -np 2 $<TARGET_FILE:test_solid_mesh> -mesh ${SOLID_TEST_DIR}/lame-hex2-v22.msh -output ${SOLID_TEST_DIR})
set_tests_properties(solid_mesh_io_hex2_msh22_np2 PROPERTIES FIXTURES_REQUIRED lame_hex2_v22 TIMEOUT 60 RESOURCE_LOCK solid_test_dir_io)

add_executable(solid_run solid_run.c)
target_link_libraries(solid_run PRIVATE fsisolid)

# Lame thick-walled cylinder, plane strain (REFERENCES.md): u_r(a) = 1.118e-6 m at 133.32 Pa within 1 %.
set(LAME_OPTS -solid_fixed_x xsym -solid_fixed_y ysym -solid_fixed_z bottom,top -solid_pressure 133.32
  -solid_pressure_group inner -solid_static -solid_verify lame -solid_lame_radii 2e-3,2.5e-3)
foreach(m hex4 tet4)
  add_test(NAME solid_lame_${m}
    COMMAND $<TARGET_FILE:solid_run> -solid_mesh ${SOLID_TEST_DIR}/lame-${m}.msh ${LAME_OPTS}
            -expect displacement_error_rel:0.01,displacement_error_rel_max:0.01 -output ${SOLID_TEST_DIR}/out-lame-${m})
  set_tests_properties(solid_lame_${m} PROPERTIES FIXTURES_REQUIRED lame_${m} TIMEOUT 60)
  file(MAKE_DIRECTORY ${SOLID_TEST_DIR}/out-lame-${m})
endforeach()
# Small-strain model gives the same answer (the geometric nonlinearity is 1e-4 at this load).
add_test(NAME solid_lame_hex4_linear
  COMMAND $<TARGET_FILE:solid_run> -solid_mesh ${SOLID_TEST_DIR}/lame-hex4.msh ${LAME_OPTS} -solid_model linear -expect displacement_error_rel:0.01)
set_tests_properties(solid_lame_hex4_linear PROPERTIES FIXTURES_REQUIRED lame_hex4 TIMEOUT 60)

# The iterative tangent solver (GMRES + AMG on the rigid-body modes, the default above
# -solid_lu_max_size unknowns) forced on the small mesh, whose symmetry planes fix single components
# (not a 3-blocked layout): the same accuracy on 1 and 2 ranks.
foreach(np 1 2)
  add_test(NAME solid_lame_hex4_amg_np${np}
    COMMAND ${FSI_MPIRUN} -np ${np} $<TARGET_FILE:solid_run> -solid_mesh ${SOLID_TEST_DIR}/lame-hex4.msh ${LAME_OPTS}
            -solid_lu_max_size 0 -expect displacement_error_rel:0.01,displacement_error_rel_max:0.01)
  set_tests_properties(solid_lame_hex4_amg_np${np} PROPERTIES FIXTURES_REQUIRED lame_hex4 TIMEOUT 60)
endforeach()

# The mixed tetrahedron through a Schur fieldsplit (AMG on the displacement block with the rigid-body
# modes the solver attaches to its index set), the option for tet walls too large for LU.
add_test(NAME solid_lame_tet4_fieldsplit
  COMMAND $<TARGET_FILE:solid_run> -solid_mesh ${SOLID_TEST_DIR}/lame-tet4.msh ${LAME_OPTS}
          -solid_ksp_type fgmres -solid_ksp_rtol 1e-8 -solid_pc_type fieldsplit -solid_pc_fieldsplit_type schur
          -solid_pc_fieldsplit_schur_fact_type full -solid_pc_fieldsplit_schur_precondition selfp
          -solid_fieldsplit_u_ksp_type preonly -solid_fieldsplit_u_pc_type gamg -solid_fieldsplit_p_ksp_type preonly
          -solid_fieldsplit_p_pc_type jacobi -expect displacement_error_rel:0.01,displacement_error_rel_max:0.01)
set_tests_properties(solid_lame_tet4_fieldsplit PROPERTIES FIXTURES_REQUIRED lame_tet4 TIMEOUT 60)

# No locking at nu = 0.49: refinement sequence beside plain linear elements.
foreach(kind hex tet)
  add_test(NAME solid_locking_${kind} COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/locking.sh $<TARGET_FILE:solid_run> ${SOLID_TEST_DIR} ${kind})
  set_tests_properties(solid_locking_${kind} PROPERTIES FIXTURES_REQUIRED "lame_${kind}1;lame_${kind}2;lame_${kind}4;lame_${kind}8" TIMEOUT 120)
endforeach()

# Dynamics: clamped-free bar in axial free vibration (nu = 0: exactly 1D), first frequency
# c/(4L) = 79.057 Hz with c = sqrt(E/rho); 40 steps per period.
add_test(NAME solid_mesh_bar COMMAND ${GMSH_EXE} -3 -format msh41 -v 0 -o ${SOLID_TEST_DIR}/bar.msh ${CMAKE_SOURCE_DIR}/cases/bar-vibration/bar.geo)
set_tests_properties(solid_mesh_bar PROPERTIES FIXTURES_SETUP bar)
set(BAR_OPTS -solid_mesh ${SOLID_TEST_DIR}/bar.msh -solid_fixed clamped -solid_E 1e6 -solid_nu 0 -solid_rho 1000
  -solid_verify bar -time_dt 3.16227766e-4)
# seed's Newmark (beta 0.3225, gamma 0.6): 10 periods, frequency within 2 %, energy decays
add_test(NAME solid_bar_frequency
  COMMAND $<TARGET_FILE:solid_run> ${BAR_OPTS} -solid_initial_displacement_sine 1e-5,0.1,0 -time_steps 400
          -expect frequency_error_rel:0.02,energy_ratio_per_period:0.95)
# trapezoidal rule (beta 1/4, gamma 1/2): energy constant to 1e-6 over 100 periods (St.Venant-Kirchhoff)
add_test(NAME solid_bar_energy
  COMMAND $<TARGET_FILE:solid_run> ${BAR_OPTS} -solid_initial_displacement_sine 1e-6,0.1,0 -time_steps 4000
          -solid_newmark_beta 0.25 -solid_newmark_gamma 0.5 -solid_energy false
          -expect frequency_error_rel:0.02,energy_drift_rel:1e-6)
set_tests_properties(solid_bar_frequency solid_bar_energy PROPERTIES FIXTURES_REQUIRED bar TIMEOUT 120)

# The runnable cases through fsirun / fsi-solid (summary.json), rank comparison, bad input.
find_program(PYTHON3 python3 REQUIRED)
foreach(t lame_hex lame_tet bar ranks tiny_load support bad_nu_half bad_nu_above bad_E_zero bad_E_negative bad_rho_zero bad_newmark bad_dt_zero
          bad_fixed_missing bad_inside_out bad_unknown_key bad_output_interval bad_inverted_mesh bad_mixed_mesh)
  add_test(NAME solid_case_${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_solid_cases.py ${t})
  set_tests_properties(solid_case_${t} PROPERTIES
    ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR};SOLID_RUN=$<TARGET_FILE:solid_run>;SOLID_MESHES=${SOLID_TEST_DIR}"
    TIMEOUT 120)
endforeach()
set_tests_properties(solid_case_ranks PROPERTIES FIXTURES_REQUIRED "lame_hex4;lame_tet4;bar" PROCESSORS 2)

# Coupled path: nodal forces on the interface group (0.01 N x 4 nodes on the bar's free end) give
# the bar's exact stretch F L / (E A) = 4e-5 m at every interface node, on 1 and 2 ranks.
foreach(np 1 2)
  add_test(NAME solid_interface_force_np${np}
    COMMAND ${FSI_MPIRUN} -np ${np} $<TARGET_FILE:solid_run> -solid_mesh ${SOLID_TEST_DIR}/bar.msh -solid_fixed clamped
            -solid_nu 0 -solid_model linear -solid_static -solid_interface free -interface_force 0.01,0,0
            -expect_interface interface_ux_max:4.000001e-5 -expect_min_interface interface_ux_min:3.999999e-5)
  set_tests_properties(solid_interface_force_np${np} PROPERTIES FIXTURES_REQUIRED bar TIMEOUT 60)
endforeach()

# fsi-solid coupled through the real coupler to a stand-in fluid (force = 0.01 N - k d per node).
add_executable(standin-fluid standin_fluid.c)
target_link_libraries(standin-fluid PRIVATE fsicommon)
foreach(t coupled coupled_ranks prestress prestress_stiffness)
  add_test(NAME solid_case_${t} COMMAND ${PYTHON3} ${CMAKE_CURRENT_SOURCE_DIR}/test_solid_cases.py ${t})
  set_tests_properties(solid_case_${t} PROPERTIES
    ENVIRONMENT "FSI_BIN=${CMAKE_BINARY_DIR}/bin;FSI_SOURCE=${CMAKE_SOURCE_DIR};SOLID_RUN=$<TARGET_FILE:solid_run>;SOLID_MESHES=${SOLID_TEST_DIR};GMSH=${GMSH_EXE}"
    TIMEOUT 120 PROCESSORS 2)
endforeach()
