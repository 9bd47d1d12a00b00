#include "sph/json_paths.hpp"

#include <charconv>
#include <stdexcept>
#include <string>
#include <vector>

namespace sph {
namespace {

std::vector<std::string> split_path(std::string_view path) {
  std::vector<std::string> parts;
  std::size_t start = 0;
  for (;;) {
    const std::size_t dot = path.find('.', start);
    parts.emplace_back(path.substr(start, dot == std::string_view::npos ? dot : dot - start));
    if (dot == std::string_view::npos) break;
    start = dot + 1;
  }
  return parts;
}

std::optional<std::size_t> as_index(const std::string& s) {
  std::size_t v = 0;
  const auto* end = s.data() + s.size();
  const auto [p, ec] = std::from_chars(s.data(), end, v);
  if (s.empty() || ec != std::errc() || p != end) return std::nullopt;
  return v;
}

}  // namespace

std::string json_pointer_token(std::string_view key) {
  std::string out;
  out.reserve(key.size());
  for (const char c : key) {
    if (c == '~') {
      out += "~0";
    } else if (c == '/') {
      out += "~1";
    } else {
      out += c;
    }
  }
  return out;
}

void set_path(nlohmann::json& doc, std::string_view path, nlohmann::json value) {
  const auto fail = [&](const std::string& why) {
    return std::invalid_argument(std::string(path) + ": " + why);
  };
  nlohmann::json* node = &doc;
  for (const auto& part : split_path(path)) {
    if (part.empty()) throw fail("empty key in path");
    if (node->is_array()) {
      const auto index = as_index(part);
      if (!index || *index >= node->size()) {
        throw fail("'" + part + "' is not an index of the array at that path");
      }
      node = &(*node)[*index];
    } else {
      if (!node->is_object() && !node->is_null()) {
        throw fail("'" + part + "' goes inside a value that is not an object");
      }
      node = &(*node)[part];
    }
  }
  *node = std::move(value);
}

void apply_override(nlohmann::json& doc, std::string_view assignment) {
  const std::size_t eq = assignment.find('=');
  if (eq == std::string_view::npos || eq == 0) {
    throw std::invalid_argument("--set " + std::string(assignment) + ": expected KEY=VALUE");
  }
  const std::string text(assignment.substr(eq + 1));
  nlohmann::json value = nlohmann::json::parse(text, nullptr, /*allow_exceptions=*/false);
  if (value.is_discarded()) value = text;
  try {
    set_path(doc, assignment.substr(0, eq), std::move(value));
  } catch (const std::invalid_argument& e) {
    throw std::invalid_argument("--set " + std::string(assignment) + ": " + e.what());
  }
}

const nlohmann::json* find_path(const nlohmann::json& doc, std::string_view path) {
  const nlohmann::json* node = &doc;
  for (const auto& part : split_path(path)) {
    if (node->is_object()) {
      const auto it = node->find(part);
      if (it == node->end()) return nullptr;
      node = &*it;
    } else if (node->is_array()) {
      const auto index = as_index(part);
      if (!index || *index >= node->size()) return nullptr;
      node = &(*node)[*index];
    } else {
      return nullptr;
    }
  }
  return node;
}

}  // namespace sph
