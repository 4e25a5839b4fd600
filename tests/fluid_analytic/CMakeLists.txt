# Unit tests of the fluid's analytic and boundary-model numerics (fluid/waveform.c, womersley.c,
# windkessel.c). Serial, a second or so each. The tolerances are justified in each test's source.
foreach(name bessel waveform womersley windkessel)
  add_executable(test-fluid-analytic-${name} test_${name}.c)
  target_link_libraries(test-fluid-analytic-${name} PRIVATE fsifluid)
  set_target_properties(test-fluid-analytic-${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_CURRENT_BINARY_DIR})
endforeach()
# The Bessel test's reference series runs in __float128.
target_link_libraries(test-fluid-analytic-bessel PRIVATE quadmath)

add_test(NAME fluid-analytic-bessel COMMAND test-fluid-analytic-bessel)
add_test(NAME fluid-analytic-waveform COMMAND test-fluid-analytic-waveform -data ${CMAKE_CURRENT_SOURCE_DIR}/data/ica-flow-fourier.txt -tmpdir ${CMAKE_CURRENT_BINARY_DIR})
add_test(NAME fluid-analytic-womersley COMMAND test-fluid-analytic-womersley -data ${CMAKE_CURRENT_SOURCE_DIR}/data/ica-flow-fourier.txt)
add_test(NAME fluid-analytic-windkessel COMMAND test-fluid-analytic-windkessel)
set_tests_properties(fluid-analytic-bessel fluid-analytic-waveform fluid-analytic-womersley fluid-analytic-windkessel PROPERTIES TIMEOUT 60 LABELS fluid)
