// Reads one JSON object of a case, tracking its JSON Pointer path and which keys were read, so
// that every error names the path of the problem and unknown keys are rejected.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <vector>

#include "sph/case_error.hpp"
#include "sph/json_paths.hpp"  // json_pointer_token
#include "sph/vec.hpp"

namespace sph {

class JsonReader {
 public:
  // Throws CaseError(path, "must be an object") when value is not an object.
  JsonReader(const nlohmann::json& value, std::string path);

  const std::string& path() const { return path_; }
  std::string path_of(std::string_view key) const;
  bool has(std::string_view key) const;

  // Required values: a missing key or a wrong type is a CaseError naming the key's path.
  double number(std::string_view key);
  std::int64_t integer(std::string_view key);
  bool boolean(std::string_view key);
  std::string string(std::string_view key);
  Vec vector(std::string_view key);
  std::array<bool, kDim> booleans(std::string_view key);
  JsonReader object(std::string_view key);
  // The raw value, marked as read, for lists the caller walks itself.
  const nlohmann::json& value(std::string_view key);

  // Optional values with a default.
  double number(std::string_view key, double fallback);
  std::int64_t integer(std::string_view key, std::int64_t fallback);
  bool boolean(std::string_view key, bool fallback);
  std::string string(std::string_view key, std::string fallback);
  Vec vector(std::string_view key, const Vec& fallback);
  std::optional<double> optional_number(std::string_view key);
  std::optional<JsonReader> optional_object(std::string_view key);

  // A rule on a value already read: throws CaseError(path_of(key), rule) when !ok.
  void require(bool ok, std::string_view key, std::string_view rule) const;
  // One of the given strings.
  std::string choice(std::string_view key, const std::vector<std::string>& allowed);
  std::string choice(std::string_view key, const std::vector<std::string>& allowed,
                     std::string fallback);

  // Rejects every key that was not read: "<path>/<key>: unknown key", with the nearest key the
  // reader asked for: "/fluid/nuu: unknown key (did you mean \"nu\"?)".
  void finish() const;

 private:
  const nlohmann::json& get(std::string_view key);

  const nlohmann::json* value_;
  std::string path_;
  std::set<std::string, std::less<>> read_;
  // Every key looked up, present or not: what a mistyped key is compared with.
  mutable std::set<std::string, std::less<>> known_;
};

// One of the given strings, for a value outside an object (an array's element) at `path`.
std::string choice_of(const nlohmann::json& value, const std::string& path,
                      const std::vector<std::string>& allowed);

}  // namespace sph
