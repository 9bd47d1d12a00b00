add_library(sph_service_test_support STATIC rpc_client.cpp service_fixtures.cpp)
target_link_libraries(sph_service_test_support
  PUBLIC sph_server sph_protocol GTest::gtest spdlog::spdlog
  PRIVATE sph_warnings)
# The in-process servers of the tests run their jobs in the real sph-worker.
target_compile_definitions(sph_service_test_support PRIVATE SPH_WORKER_PATH="$<TARGET_FILE:sph-worker>")
add_dependencies(sph_service_test_support sph-worker)

sph_add_test(store_tests LABELS service
  SOURCES store_test.cpp
  LIBS sph_service_test_support
  TIMEOUT 120)

sph_add_test(server_tests LABELS service
  SOURCES server_test.cpp
  LIBS sph_service_test_support ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES}
  TIMEOUT 300)
target_include_directories(server_tests SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})

sph_add_test(sphd_tests LABELS service
  SOURCES sphd_test.cpp sphd_process.cpp
  LIBS sph_service_test_support
  TIMEOUT 300)
target_compile_definitions(sphd_tests PRIVATE SPHD_PATH="$<TARGET_FILE:sphd>")
add_dependencies(sphd_tests sphd)

sph_add_test(isolation_tests LABELS service
  SOURCES isolation_test.cpp
  LIBS sph_service_test_support
  TIMEOUT 300)

sph_add_test(admission_tests LABELS unit
  SOURCES admission_test.cpp
  LIBS sph_server
  TIMEOUT 120)
