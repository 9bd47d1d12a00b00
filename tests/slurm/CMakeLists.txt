# sphd --executor slurm against a one-node Slurm on localhost (label `slurm`). The fixture starts
# it with scripts/slurm-local.sh before the first test and stops it after the last, whatever the
# tests did (FIXTURES_CLEANUP runs after failures too). Needs root (or sudo) and the packages
# slurm-wlm and munge, which scripts/test.sh installs. The tests share the one node: they run
# one at a time.
add_test(NAME slurm_local_start COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh start)
add_test(NAME slurm_local_stop COMMAND ${PROJECT_SOURCE_DIR}/scripts/slurm-local.sh stop)
set_tests_properties(slurm_local_start PROPERTIES FIXTURES_SETUP slurm LABELS slurm TIMEOUT 120
                     RUN_SERIAL TRUE)
set_tests_properties(slurm_local_stop PROPERTIES FIXTURES_CLEANUP slurm LABELS slurm TIMEOUT 120
                     RUN_SERIAL TRUE)

add_executable(slurm_tests slurm_test.cpp ${PROJECT_SOURCE_DIR}/tests/server/sphd_process.cpp)
target_include_directories(slurm_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/server)
target_link_libraries(slurm_tests PRIVATE sph_service_test_support sph_warnings GTest::gtest
                      GTest::gtest_main)
target_compile_definitions(slurm_tests PRIVATE SPHD_PATH="$<TARGET_FILE:sphd>")
add_dependencies(slurm_tests sphd)
gtest_discover_tests(slurm_tests
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR}
  PROPERTIES LABELS slurm TIMEOUT 400 FIXTURES_REQUIRED slurm RUN_SERIAL TRUE
  DISCOVERY_TIMEOUT 60)

sph_add_test(slurm_parse_tests LABELS unit
  SOURCES slurm_parse_test.cpp command_test.cpp
  LIBS sph_server
  TIMEOUT 60)
