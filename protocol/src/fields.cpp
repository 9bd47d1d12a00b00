#include "fields.hpp"

namespace sph::protocol::detail {

using nlohmann::json;

Fields::Fields(const json& j, std::string path, ErrorCode code, Strictness strictness)
    : j_(j), path_(std::move(path)), code_(code), strictness_(strictness) {
  if (!j_.is_object()) throw invalid_at(code_, path_, "must be an object");
}

std::string Fields::path_of(std::string_view key) const {
  return path_ + "/" + json_pointer_token(key);
}

void Fields::fail(std::string_view key, const std::string& rule) const {
  throw invalid_at(code_, path_of(key), rule);
}

const json* Fields::find(std::string_view key) {
  read_.emplace(key);
  const auto it = j_.find(std::string(key));
  if (it == j_.end() || it->is_null()) return nullptr;
  return &*it;
}

std::optional<std::string> Fields::opt_string(std::string_view key) {
  const json* v = find(key);
  if (v == nullptr) return std::nullopt;
  if (!v->is_string()) fail(key, "must be a string");
  return v->get<std::string>();
}

std::string Fields::string(std::string_view key) {
  auto v = opt_string(key);
  if (!v) fail(key, "is required (a string)");
  return *v;
}

std::optional<std::int64_t> Fields::opt_integer(std::string_view key, std::int64_t min,
                                                std::int64_t max) {
  const json* v = find(key);
  if (v == nullptr) return std::nullopt;
  const auto range = [&] {
    std::string r = "must be an integer";
    if (min != kMinInt && max != kMaxInt) {
      r += " in [" + std::to_string(min) + ", " + std::to_string(max) + "]";
    } else if (min != kMinInt) {
      r += " >= " + std::to_string(min);
    } else if (max != kMaxInt) {
      r += " <= " + std::to_string(max);
    }
    return r;
  };
  std::int64_t i = 0;
  if (v->is_number_unsigned()) {
    const auto u = v->get<std::uint64_t>();
    if (u > static_cast<std::uint64_t>(kMaxInt)) fail(key, range());
    i = static_cast<std::int64_t>(u);
  } else if (v->is_number_integer()) {
    i = v->get<std::int64_t>();
  } else {
    fail(key, range());
  }
  if (i < min || i > max) fail(key, range());
  return i;
}

std::int64_t Fields::integer(std::string_view key, std::int64_t min, std::int64_t max) {
  auto v = opt_integer(key, min, max);
  if (!v) fail(key, "is required (an integer)");
  return *v;
}

std::optional<double> Fields::opt_number(std::string_view key) {
  const json* v = find(key);
  if (v == nullptr) return std::nullopt;
  if (!v->is_number()) fail(key, "must be a number");
  return v->get<double>();
}

double Fields::number(std::string_view key) {
  auto v = opt_number(key);
  if (!v) fail(key, "is required (a number)");
  return *v;
}

std::optional<bool> Fields::opt_boolean(std::string_view key) {
  const json* v = find(key);
  if (v == nullptr) return std::nullopt;
  if (!v->is_boolean()) fail(key, "must be true or false");
  return v->get<bool>();
}

bool Fields::boolean(std::string_view key) {
  auto v = opt_boolean(key);
  if (!v) fail(key, "is required (true or false)");
  return *v;
}

std::optional<json> Fields::opt_value(std::string_view key) {
  const json* v = find(key);
  if (v == nullptr) return std::nullopt;
  return *v;
}

const json& Fields::value(std::string_view key) {
  const json* v = find(key);
  if (v == nullptr) fail(key, "is required");
  return *v;
}

const json& Fields::object(std::string_view key) {
  const json& v = value(key);
  if (!v.is_object()) fail(key, "must be an object");
  return v;
}

const json& Fields::array(std::string_view key) {
  const json& v = value(key);
  if (!v.is_array()) fail(key, "must be an array");
  return v;
}

void Fields::done() const {
  if (strictness_ == Strictness::kLenient) return;
  for (const auto& [key, value] : j_.items()) {
    if (!read_.contains(key)) fail(key, "is not a known member");
  }
}

}  // namespace sph::protocol::detail
