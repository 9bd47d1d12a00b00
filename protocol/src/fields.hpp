// Reading the members of a JSON object with checked types: every error names the JSON Pointer
// of the member ("/after_seq: must be an integer >= 0"). Internal to the protocol library.
#pragma once

#include <cstdint>
#include <limits>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <string_view>

#include "sph/json_paths.hpp"  // json_pointer_token
#include "sph/protocol/rpc_error.hpp"

namespace sph::protocol::detail {

// How a reader treats what it is given: params from a client are checked strictly (unknown
// members are errors); results and events from a server are read leniently (members a newer
// server added are ignored).
enum class Strictness { kStrict, kLenient };

class Fields {
 public:
  static constexpr std::int64_t kMinInt = std::numeric_limits<std::int64_t>::min();
  static constexpr std::int64_t kMaxInt = std::numeric_limits<std::int64_t>::max();

  // Throws when `j` is not an object.
  Fields(const nlohmann::json& j, std::string path, ErrorCode code, Strictness strictness);

  std::string string(std::string_view key);
  std::optional<std::string> opt_string(std::string_view key);
  std::int64_t integer(std::string_view key, std::int64_t min = kMinInt,
                       std::int64_t max = kMaxInt);
  std::optional<std::int64_t> opt_integer(std::string_view key, std::int64_t min = kMinInt,
                                          std::int64_t max = kMaxInt);
  double number(std::string_view key);
  std::optional<double> opt_number(std::string_view key);
  bool boolean(std::string_view key);
  std::optional<bool> opt_boolean(std::string_view key);
  // Any JSON value (required), or absent/null as nullopt.
  const nlohmann::json& value(std::string_view key);
  std::optional<nlohmann::json> opt_value(std::string_view key);
  // A member that must be an object, or an array.
  const nlohmann::json& object(std::string_view key);
  const nlohmann::json& array(std::string_view key);

  // The JSON Pointer of a member of this object.
  std::string path_of(std::string_view key) const;
  const std::string& path() const { return path_; }
  ErrorCode code() const { return code_; }
  Strictness strictness() const { return strictness_; }
  // Throws, in strict mode, naming the first member that was never read.
  void done() const;

  [[noreturn]] void fail(std::string_view key, const std::string& rule) const;

 private:
  const nlohmann::json* find(std::string_view key);

  const nlohmann::json& j_;
  std::string path_;
  ErrorCode code_;
  Strictness strictness_;
  std::set<std::string, std::less<>> read_;
};

}  // namespace sph::protocol::detail

namespace sph::protocol::detail {

// A client's params: strict, errors are kInvalidParams.
inline Fields params_fields(const nlohmann::json& j, std::string path = "") {
  return Fields(j, std::move(path), ErrorCode::kInvalidParams, Strictness::kStrict);
}
// A server's result or event: lenient, errors are kInternalError (the server misbehaved).
inline Fields result_fields(const nlohmann::json& j, std::string path = "") {
  return Fields(j, std::move(path), ErrorCode::kInternalError, Strictness::kLenient);
}

}  // namespace sph::protocol::detail
