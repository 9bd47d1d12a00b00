# The client library and sphctl: the pure parts without sockets (unit), then the library and
# the sphctl executable against a real sphd on an ephemeral port (service).
sph_add_test(client_unit_tests LABELS unit
  SOURCES client_unit_test.cpp processes.cpp
  LIBS sph_client sph_client_tools
  TIMEOUT 60)
target_compile_definitions(client_unit_tests PRIVATE SPHD_PATH="$<TARGET_FILE:sphd>"
                                                     SPHCTL_PATH="$<TARGET_FILE:sphctl>")

# Where the client must agree with the solver (the shipped suites' cases): the one test
# that links the solver.
sph_add_test(client_solver_agreement_tests LABELS unit
  SOURCES solver_agreement_test.cpp
  LIBS sph_client sph_client_tools sph_solver
  TIMEOUT 60)

sph_add_test(client_service_tests LABELS service
  SOURCES client_library_test.cpp sphctl_test.cpp tls_test.cpp processes.cpp service_fixtures.cpp
  LIBS sph_client sph_client_tools
  TIMEOUT 300)
target_compile_definitions(client_service_tests PRIVATE SPHD_PATH="$<TARGET_FILE:sphd>"
                                                        SPHCTL_PATH="$<TARGET_FILE:sphctl>")
add_dependencies(client_service_tests sphd sphctl)

# The Python client (client/python/sph_client) under pytest against a real sphd; skipped
# (exit 77) where python3-pytest is missing (scripts/test.sh installs it).
add_test(NAME python_client
  COMMAND ${SPH_SYSTEM_PYTHON} ${PROJECT_SOURCE_DIR}/client/python/tests/run.py
  WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
set_tests_properties(python_client PROPERTIES
  LABELS "service;python" TIMEOUT 600 SKIP_RETURN_CODE 77
  ENVIRONMENT "SPHD=$<TARGET_FILE:sphd>")
