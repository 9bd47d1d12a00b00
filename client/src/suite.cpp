#include "sph/client/suite.hpp"

#include <cerrno>
#include <cmath>
#include <cstring>
#include <fstream>
#include <set>

#include "sph/client/text_plot.hpp"
#include "sph/json_file.hpp"
#include "sph/json_paths.hpp"

namespace sph::client {
namespace {

using nlohmann::json;

class Reader {
 public:
  explicit Reader(std::string origin) : origin_(std::move(origin)) {}
  [[noreturn]] void fail(const std::string& pointer, const std::string& rule) const {
    throw SuiteError(origin_ + ": " + (pointer.empty() ? "/" : pointer) + ": " + rule);
  }
  const json& object(const json& j, const std::string& pointer) const {
    if (!j.is_object()) fail(pointer, "must be an object");
    return j;
  }
  void only(const json& j, const std::string& pointer, const std::set<std::string>& known) const {
    for (const auto& [k, v] : j.items()) {
      if (!known.contains(k)) fail(pointer + "/" + k, "unknown member");
    }
  }
  std::string string(const json& j, const std::string& key, const std::string& pointer) const {
    const auto it = j.find(key);
    if (it == j.end()) fail(pointer + "/" + key, "is required");
    if (!it->is_string() || it->get<std::string>().empty()) {
      fail(pointer + "/" + key, "must be a non-empty string");
    }
    return it->get<std::string>();
  }

 private:
  std::string origin_;
};

}  // namespace

std::string Expectation::band() const {
  if (min && max) return "[" + format_number(*min) + ", " + format_number(*max) + "]";
  if (min) return ">= " + format_number(*min);
  if (max) return "<= " + format_number(*max);
  return "any";
}

Suite parse_suite(const json& doc, const std::filesystem::path& folder, const std::string& origin) {
  const Reader r(origin);
  r.object(doc, "");
  r.only(doc, "", {"name", "cases", "description"});
  Suite suite;
  suite.name = r.string(doc, "name", "");
  const auto cases = doc.find("cases");
  if (cases == doc.end() || !cases->is_array() || cases->empty()) {
    r.fail("/cases", "must be a non-empty array");
  }
  std::set<std::string> names;
  for (std::size_t i = 0; i < cases->size(); ++i) {
    const std::string at = "/cases/" + std::to_string(i);
    const json& entry = r.object((*cases)[i], at);
    r.only(entry, at, {"case", "name", "set", "expect", "description"});
    SuiteCase c;
    const std::filesystem::path rel = r.string(entry, "case", at);
    c.case_file = (rel.is_absolute() ? rel : folder / rel).lexically_normal();
    errno = 0;
    std::ifstream in(c.case_file);
    if (!in) {
      r.fail(at + "/case", "cannot read " + c.case_file.string() +
                               (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
    }
    c.case_json = json::parse(in, nullptr, /*allow_exceptions=*/false);
    if (c.case_json.is_discarded() || !c.case_json.is_object()) {
      r.fail(at + "/case", c.case_file.string() + " is not a JSON object");
    }
    if (const auto set = entry.find("set"); set != entry.end()) {
      r.object(*set, at + "/set");
      c.set = *set;
      for (const auto& [key, value] : set->items()) {
        try {
          set_path(c.case_json, key, value);
        } catch (const std::invalid_argument& e) {
          r.fail(at + "/set/" + json_pointer_token(key), e.what());
        }
      }
    }
    if (const auto expect = entry.find("expect"); expect != entry.end()) {
      r.object(*expect, at + "/expect");
      for (const auto& [key, band] : expect->items()) {
        const std::string bp = at + "/expect/" + json_pointer_token(key);
        r.object(band, bp);
        r.only(band, bp, {"min", "max"});
        Expectation e;
        e.path = key;
        for (const char* side : {"min", "max"}) {
          const auto it = band.find(side);
          if (it == band.end()) continue;
          if (!it->is_number()) r.fail(bp + "/" + side, "must be a number");
          (std::string(side) == "min" ? e.min : e.max) = it->get<double>();
        }
        if (!e.min && !e.max) r.fail(bp, "needs a min, a max or both");
        if (e.min && e.max && *e.min > *e.max) r.fail(bp, "min is above max");
        c.expect.push_back(std::move(e));
      }
    }
    std::string base;
    if (entry.contains("name")) {
      base = r.string(entry, "name", at);
    } else if (c.case_json.contains("name") && c.case_json["name"].is_string()) {
      base = c.case_json["name"].get<std::string>();
    } else {
      base = c.case_file.stem().string();
    }
    c.name = base;
    for (int k = 2; names.contains(c.name); ++k) c.name = base + "-" + std::to_string(k);
    names.insert(c.name);
    suite.cases.push_back(std::move(c));
  }
  return suite;
}

Suite load_suite(const std::filesystem::path& file) {
  json doc;
  try {
    doc = read_json_file(file);
  } catch (const std::invalid_argument& e) {
    throw SuiteError(e.what());
  }
  const auto folder = std::filesystem::absolute(file).parent_path();
  Suite s = parse_suite(doc, folder, file.string());
  s.file = file;
  return s;
}

std::vector<Check> evaluate(const std::vector<Expectation>& expect, const json& summary) {
  std::vector<Check> checks;
  for (const auto& e : expect) {
    Check c{e, std::nullopt, false, ""};
    const json* v = find_path(summary, e.path);
    if (v == nullptr) {
      c.note = "not in the summary";
    } else if (!v->is_number()) {
      c.note = "not a number: " + v->dump();
    } else {
      const double x = v->get<double>();
      c.value = x;
      if (!std::isfinite(x)) {
        c.note = "not finite";
      } else if (e.min && x < *e.min) {
        c.note = format_number(x) + " < " + format_number(*e.min);
      } else if (e.max && x > *e.max) {
        c.note = format_number(x) + " > " + format_number(*e.max);
      } else {
        c.passed = true;
      }
    }
    checks.push_back(std::move(c));
  }
  return checks;
}

}  // namespace sph::client
