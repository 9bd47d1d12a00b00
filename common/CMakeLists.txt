# What the solver and the client share without linking each other: dotted paths into JSON
# documents (--set KEY=VALUE on a case, the values a validation suite checks in a summary).
add_library(sph_json_paths src/json_paths.cpp)
add_library(sph::json_paths ALIAS sph_json_paths)
target_include_directories(sph_json_paths PUBLIC ${CMAKE_CURRENT_SOURCE_DIR}/include)
target_link_libraries(sph_json_paths PUBLIC nlohmann_json::nlohmann_json PRIVATE sph_warnings)
