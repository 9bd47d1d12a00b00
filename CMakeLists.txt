cmake_minimum_required(VERSION 3.25)
project(sph VERSION 0.1.0 LANGUAGES C CXX)

# A δ⁺-SPH simulation service: solver library (solver/), wire protocol (protocol/),
# daemon (server/), client (client/). Dependencies point one way: client -> protocol <- server -> solver;
# the solver and the client share only common/ (dotted JSON paths for --set).

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()

set(CMAKE_CXX_STANDARD 20)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

option(SPH_WARNINGS_AS_ERRORS "Treat compiler warnings as errors (on in CI)" OFF)
option(SPH_NATIVE "-march=native: fastest here, but the binaries run only on CPUs like this one" OFF)
option(SPH_SANITIZE "Build with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(SPH_BUILD_TESTS "Build the tests" ON)
option(SPH_BUILD_BENCH "Build the benchmarks" ON)

if(DEFINED ENV{CI} AND "$ENV{CI}" STREQUAL "true")
  set(SPH_WARNINGS_AS_ERRORS ON CACHE BOOL "" FORCE)
endif()

add_library(sph_warnings INTERFACE)
target_compile_options(sph_warnings INTERFACE -Wall -Wextra -Wpedantic -Wshadow -Wnon-virtual-dtor)
if(SPH_WARNINGS_AS_ERRORS)
  target_compile_options(sph_warnings INTERFACE -Werror)
endif()
if(SPH_NATIVE)
  target_compile_options(sph_warnings INTERFACE -march=native)
  target_compile_definitions(sph_warnings INTERFACE SPH_NATIVE_BUILD)  # no multi-versioning
endif()
if(SPH_SANITIZE)
  target_compile_options(sph_warnings INTERFACE -fsanitize=address,undefined -fno-omit-frame-pointer)
  target_link_options(sph_warnings INTERFACE -fsanitize=address,undefined)
endif()

find_package(OpenMP REQUIRED)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(HDF5 REQUIRED COMPONENTS C)
find_package(fmt REQUIRED)
find_package(spdlog REQUIRED)
find_package(CLI11 REQUIRED)
find_package(Threads REQUIRED)

add_subdirectory(common)
add_subdirectory(solver)
add_subdirectory(protocol)
add_subdirectory(server)
add_subdirectory(client)

include(cmake/Packaging.cmake)

if(SPH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()
if(SPH_BUILD_BENCH)
  add_subdirectory(bench)
endif()
