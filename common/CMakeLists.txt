# What the solver and the client share without linking each other: dotted paths into JSON
# documents (--set KEY=VALUE on a case, the values a validation suite checks in a summary) and
# reading a JSON file with plain errors.
add_library(sph_json_paths src/json_paths.cpp src/json_file.cpp)
add_library(sph::json_paths ALIAS sph_json_paths)
target_include_directories(sph_json_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_json_paths PUBLIC nlohmann_json::nlohmann_json PRIVATE sph_warnings)

# The version the programs report (--version, hello), generated from project(VERSION).
configure_file(version.hpp.in ${CMAKE_CURRENT_BINARY_DIR}/include/sph/version.hpp @ONLY)
add_library(sph_version INTERFACE)
target_include_directories(sph_version INTERFACE ${CMAKE_CURRENT_BINARY_DIR}/include)

# "Did you mean ...?" for mistyped subcommands and case keys (edit distance), and the one
# progress bar and duration format of sph-run and sphctl.
add_library(sph_text src/suggest.cpp src/progress.cpp)
target_include_directories(sph_text PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_text PRIVATE sph_warnings)

# SHA-256 and base64 through OpenSSL (libcrypto), once for the protocol, the server and the client.
find_package(OpenSSL REQUIRED)
add_library(sph_crypto src/sha256.cpp src/base64.cpp)
target_include_directories(sph_crypto PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_crypto PRIVATE OpenSSL::Crypto sph_warnings)

# The one plot module (Cairo: SVG and PNG) of validation reports and benchmarks.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CAIRO REQUIRED IMPORTED_TARGET cairo)
add_library(sph_plot src/plot.cpp)
target_include_directories(sph_plot PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_plot PRIVATE PkgConfig::CAIRO sph_warnings)
