// Dotted paths into JSON documents ("errors.decay", "domain.max.0"): `--set KEY=VALUE` on a case,
// in sph-run and in sphctl alike, and the values a validation suite expects in a job's summary.
// One small library that the solver and the client both link, so the two --set cannot drift.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

namespace sph {

// Sets `path` to `value`; missing objects along the path are created, array elements are named
// by decimal index and must exist. Throws std::invalid_argument naming the path.
void set_path(nlohmann::json& doc, std::string_view path, nlohmann::json value);

// `--set KEY=VALUE`: the value is read as JSON when it parses (numbers, true/false, arrays,
// objects), else as a string. Throws std::invalid_argument naming the assignment.
void apply_override(nlohmann::json& doc, std::string_view assignment);

// One reference token of a JSON Pointer (RFC 6901: '~' -> "~0", '/' -> "~1"): how every error
// names a member, in a case, a suite or a protocol message.
std::string json_pointer_token(std::string_view key);

// The value at `path`, or nullptr when there is none.
const nlohmann::json* find_path(const nlohmann::json& doc, std::string_view path);

}  // namespace sph
