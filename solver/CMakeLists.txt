# libsph: the δ⁺-SPH solver. No networking, no protocol: Case -> Scene -> Simulation.
add_library(sph_solver
  src/assemble.cpp
  src/atomic_file.cpp
  src/bodies.cpp
  src/body_geometry.cpp
  src/case.cpp
  src/checkpoint.cpp
  src/coefficients.cpp
  src/continuity.cpp
  src/csv_file.cpp
  src/damping.cpp
  src/sponge.cpp
  src/diagnostics.cpp
  src/forces.cpp
  src/free_surface.cpp
  src/ftle.cpp
  src/ghost_boundary.cpp
  src/gravity.cpp
  src/hdf5_io.cpp
  src/initial_particles.cpp
  src/integration.cpp
  src/json_reader.cpp
  src/midline_motion.cpp
  src/momentum.cpp
  src/neighbour_search.cpp
  src/open_boundary.cpp
  src/packing.cpp
  src/particles.cpp
  src/probes.cpp
  src/refinement.cpp
  src/refinement_region.cpp
  src/scene.cpp
  src/shifting.cpp
  src/multirate_step.cpp
  src/simulation.cpp
  src/snapshot_writer.cpp
  src/still_water.cpp
  src/wall_repulsion.cpp
  src/walls.cpp
)
add_library(sph::solver ALIAS sph_solver)
target_include_directories(sph_solver PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_include_directories(sph_solver SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(sph_solver PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
target_link_libraries(sph_solver
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json OpenMP::OpenMP_CXX fmt::fmt sph_json_paths
  PRIVATE sph_text sph_warnings spdlog::spdlog ${HDF5_C_LIBRARIES} ${HDF5_LIBRARIES})

add_executable(sph-run apps/sph_run.cpp apps/progress_printer.cpp)
target_link_libraries(sph-run PRIVATE sph_solver sph_text sph_version sph_warnings CLI11::CLI11
  spdlog::spdlog)

# sph-ftle: the FTLE field (Lagrangian coherent structures) of a run's snapshots (ftle.hpp).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_executable(sph-ftle apps/sph_ftle.cpp)
target_link_libraries(sph-ftle PRIVATE sph_solver sph_json_paths sph_version sph_warnings CLI11::CLI11
  spdlog::spdlog PkgConfig::CAIRO)
