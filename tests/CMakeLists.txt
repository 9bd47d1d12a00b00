# Tests mirror the source folders. Labels: `unit` (fast, seconds), `physics` (whole-case runs,
# Release), `service` (a real daemon on loopback), `ecosystem` (outputs opened by ParaView and
# meshio), `packaging` (cmake --install and the .deb, each running its sph-run), `slurm` (sphd
# --executor slurm on a one-node Slurm that the tests start and stop).
# `ctest -L unit` runs the fast ones.
include(GoogleTest)

# sph_add_test(NAME LABELS label... SOURCES file... LIBS lib... [TIMEOUT s])
function(sph_add_test name)
  cmake_parse_arguments(T "" "TIMEOUT" "LABELS;SOURCES;LIBS" ${ARGN})
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} sph_warnings GTest::gtest GTest::gtest_main)
  if(NOT T_TIMEOUT)
    set(T_TIMEOUT 600)
  endif()
  gtest_discover_tests(${name}
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
    PROPERTIES LABELS "${T_LABELS}" TIMEOUT ${T_TIMEOUT}
    DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(solver)
add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(client)
add_subdirectory(ecosystem)
add_subdirectory(packaging)
add_subdirectory(slurm)
