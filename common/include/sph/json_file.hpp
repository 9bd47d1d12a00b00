// Reading a JSON file with errors a user can act on: "cases/x.json: cannot read it: No such file
// or directory", "cases/x.json: not JSON: line 3, column 5: syntax error ..." (the library's
// "[json.exception.parse_error.101]" prefix taken off).
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <string>

namespace sph {

// Throws std::invalid_argument with the messages above.
nlohmann::json read_json_file(const std::filesystem::path& file);

// nlohmann's message without its "[json.exception.KIND.N] " prefix and "parse error at ".
std::string json_error_text(const nlohmann::json::exception& e);

}  // namespace sph
