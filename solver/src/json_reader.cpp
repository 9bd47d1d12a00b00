#include "sph/json_reader.hpp"

#include <fmt/format.h>
#include <cmath>

#include "sph/suggest.hpp"

namespace sph {

JsonReader::JsonReader(const nlohmann::json& value, std::string path)
    : value_(&value), path_(std::move(path)) {
  if (!value.is_object()) throw CaseError(path_, "must be an object");
}

std::string JsonReader::path_of(std::string_view key) const {
  return path_ + "/" + json_pointer_token(key);
}

bool JsonReader::has(std::string_view key) const {
  known_.emplace(key);
  return value_->contains(key);
}

const nlohmann::json& JsonReader::get(std::string_view key) {
  known_.emplace(key);
  auto it = value_->find(key);
  if (it == value_->end()) {
    // A present key that is a typo of this one is named: "nuu" for a missing "nu".
    std::vector<std::string> present;
    for (const auto& [k, v] : value_->items()) present.push_back(k);
    std::string hint;
    for (const auto& k : present) {
      if (!read_.contains(k) && nearest(k, {std::string(key)})) hint = k;
    }
    throw CaseError(path_of(key), hint.empty() ? "is required"
                                               : "is required (is \"" + hint + "\" a typo of it?)");
  }
  read_.emplace(key);
  return *it;
}

const nlohmann::json& JsonReader::value(std::string_view key) {
  return get(key);
}

double JsonReader::number(std::string_view key) {
  const auto& v = get(key);
  if (!v.is_number()) throw CaseError(path_of(key), "must be a number");
  const double x = v.get<double>();
  if (!std::isfinite(x)) throw CaseError(path_of(key), "must be finite");
  return x;
}

std::int64_t JsonReader::integer(std::string_view key) {
  const auto& v = get(key);
  if (v.is_number_integer()) return v.get<std::int64_t>();
  if (v.is_number_float()) {
    const double x = v.get<double>();
    if (std::isfinite(x) && std::floor(x) == x && std::abs(x) < 9.0e15) {
      return static_cast<std::int64_t>(x);
    }
  }
  throw CaseError(path_of(key), "must be an integer");
}

bool JsonReader::boolean(std::string_view key) {
  const auto& v = get(key);
  if (!v.is_boolean()) throw CaseError(path_of(key), "must be true or false");
  return v.get<bool>();
}

std::string JsonReader::string(std::string_view key) {
  const auto& v = get(key);
  if (!v.is_string()) throw CaseError(path_of(key), "must be a string");
  return v.get<std::string>();
}

Vec JsonReader::vector(std::string_view key) {
  const auto& v = get(key);
  if (!v.is_array() || v.size() != static_cast<std::size_t>(kDim)) {
    throw CaseError(path_of(key), fmt::format("must be an array of {} numbers", kDim));
  }
  Vec out;
  for (int d = 0; d < kDim; ++d) {
    const auto& c = v[static_cast<std::size_t>(d)];
    const std::string p = fmt::format("{}/{}", path_of(key), d);
    if (!c.is_number()) throw CaseError(p, "must be a number");
    out[d] = c.get<double>();
    if (!std::isfinite(out[d])) throw CaseError(p, "must be finite");
  }
  return out;
}

std::array<bool, kDim> JsonReader::booleans(std::string_view key) {
  const auto& v = get(key);
  if (!v.is_array() || v.size() != static_cast<std::size_t>(kDim)) {
    throw CaseError(path_of(key), fmt::format("must be an array of {} booleans", kDim));
  }
  std::array<bool, kDim> out{};
  for (int d = 0; d < kDim; ++d) {
    const auto& c = v[static_cast<std::size_t>(d)];
    if (!c.is_boolean()) {
      throw CaseError(fmt::format("{}/{}", path_of(key), d), "must be true or false");
    }
    out[static_cast<std::size_t>(d)] = c.get<bool>();
  }
  return out;
}

JsonReader JsonReader::object(std::string_view key) {
  return JsonReader(get(key), path_of(key));
}

double JsonReader::number(std::string_view key, double fallback) {
  return has(key) ? number(key) : fallback;
}

std::int64_t JsonReader::integer(std::string_view key, std::int64_t fallback) {
  return has(key) ? integer(key) : fallback;
}

bool JsonReader::boolean(std::string_view key, bool fallback) {
  return has(key) ? boolean(key) : fallback;
}

std::string JsonReader::string(std::string_view key, std::string fallback) {
  return has(key) ? string(key) : std::move(fallback);
}

Vec JsonReader::vector(std::string_view key, const Vec& fallback) {
  return has(key) ? vector(key) : fallback;
}

std::optional<double> JsonReader::optional_number(std::string_view key) {
  if (!has(key) || value_->at(std::string(key)).is_null()) {
    if (has(key)) read_.emplace(key);
    return std::nullopt;
  }
  return number(key);
}

std::optional<JsonReader> JsonReader::optional_object(std::string_view key) {
  if (!has(key)) return std::nullopt;
  return object(key);
}

void JsonReader::require(bool ok, std::string_view key, std::string_view rule) const {
  if (!ok) throw CaseError(path_of(key), std::string(rule));
}

std::string JsonReader::choice(std::string_view key, const std::vector<std::string>& allowed) {
  string(key);  // a missing key or one of the wrong type is reported as such
  return choice_of(get(key), path_of(key), allowed);
}

std::string JsonReader::choice(std::string_view key, const std::vector<std::string>& allowed,
                               std::string fallback) {
  return has(key) ? choice(key, allowed) : std::move(fallback);
}

void JsonReader::finish() const {
  for (const auto& [key, v] : value_->items()) {
    if (!read_.contains(key)) {
      throw CaseError(path_of(key),
                      "unknown key" + did_you_mean(key, {known_.begin(), known_.end()}));
    }
  }
}

std::string choice_of(const nlohmann::json& value, const std::string& path,
                      const std::vector<std::string>& allowed) {
  if (value.is_string()) {
    for (const auto& a : allowed) {
      if (a == value.get_ref<const std::string&>()) return a;
    }
  }
  throw CaseError(path, fmt::format("must be one of: {}", fmt::join(allowed, ", ")));
}

}  // namespace sph
