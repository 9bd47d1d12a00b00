# Benchmarks: speed and error on the reference cases, as tables, CSV and plots. Not tests; run
# them from the project root (they read cases/ and reference/).
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)

# Tables (stdout + CSV), particle pictures (Cairo) and case reading, shared by the benchmarks;
# line plots come from common/ (sph_plot), as sphctl's do.
add_library(sph_bench STATIC particle_picture.cpp bench_table.cpp bench_case.cpp)
target_link_libraries(sph_bench
  PUBLIC PkgConfig::CAIRO fmt::fmt sph_json_paths sph_plot sph_solver PRIVATE sph_warnings)

# Taylor–Green vortex: speed against error at four resolutions, one against two threads.
add_executable(bench-taylor-green taylor_green_bench.cpp)
target_link_libraries(bench-taylor-green PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)

# Dam break (Martin & Moyce 1952): convergence table, the timed run at dx = 0.01 m, and the
# Buchner wall-pressure history.
add_executable(bench-dam-break dam_break_bench.cpp)
target_link_libraries(bench-dam-break PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)

# Cylinder at Re = 100: C_D, C_L amplitude and St against resolution (speed against error),
# and C_D, C_L against time with the references' band.
add_executable(bench-cylinder cylinder_bench.cpp)
target_link_libraries(bench-cylinder PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)

# The seed's hard case: NACA0010 at Re = 10 000, alpha = 30 deg, with and without TIC: the void
# measure over time and pictures coloured by vorticity.
add_executable(bench-naca-tic naca_tic_bench.cpp)
target_link_libraries(bench-naca-tic PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)

# Adaptive particle refinement: the free stream through a two-level circle, and the Taylor–Green
# vortex with a refined patch against the uniform coarse and fine runs.
add_executable(bench-refinement refinement_bench.cpp)
target_link_libraries(bench-refinement PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)

# The seed's swimming NACA0012 at Re = 5000 (deforming body): C_D and C_L over the periods, the
# pressure's share of the thrust along both sides, pressure and vorticity pictures.
add_executable(bench-swimming-foil swimming_foil_bench.cpp)
target_link_libraries(bench-swimming-foil PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)

# The seed's NACA0010 (Re = 10 000) and impulsively started cylinder (Re = 9500) on the seed's
# domain: force histories, vorticity and pressure pictures at the paper's times, the cost, the
# early drag against Koumoutsakos & Leonard 1995, TIC on against off.
add_executable(bench-seed-cases seed_cases_bench.cpp)
target_link_libraries(bench-seed-cases PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)

# The bodies' ghost-pair force on prescribed pressure fields around a cylinder: where the sum
# reads the pressure, and its error at the wall, against resolution.
add_executable(bench-force-operator force_operator_bench.cpp)
target_link_libraries(bench-force-operator PRIVATE sph_solver sph_bench sph_warnings CLI11::CLI11)
