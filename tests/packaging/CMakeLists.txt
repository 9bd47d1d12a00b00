# What users install: `cmake --install` into a prefix and the .deb unpacked into a scratch root,
# each running its own sph-run on a shipped case. Label `packaging`.
add_test(NAME packaging.install
  COMMAND ${CMAKE_CURRENT_SOURCE_DIR}/install_test.sh ${PROJECT_BINARY_DIR}
    ${CMAKE_CURRENT_BINARY_DIR}/scratch)
set_tests_properties(packaging.install PROPERTIES
  LABELS packaging SKIP_RETURN_CODE 77 TIMEOUT 600)
