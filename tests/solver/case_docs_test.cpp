// docs/cases.md in step with the case reader: every key the reader reads (solver/src/case.cpp)
// is documented, every documented key is one the reader reads, every key of every shipped case
// is documented at its path, and each documented example is JSON of the documented kind.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <sstream>
#include <string>

namespace sph {
namespace {

using nlohmann::json;

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p);
  EXPECT_TRUE(in) << p << " (run from the project root)";
  std::stringstream ss;
  ss << in.rdbuf();
  return ss.str();
}

struct DocRow {
  std::string type, example;
};

// The rows of docs/cases.md's tables: | `path` | type | default | unit | example | meaning |
std::map<std::string, DocRow> documented() {
  std::map<std::string, DocRow> rows;
  std::istringstream in(read_file("docs/cases.md"));
  const std::regex row(R"(^\| `([a-z0-9_.]+)` \|([^|]*)\|([^|]*)\|([^|]*)\|([^|]*)\|)");
  const auto trim = [](std::string c) {
    c.erase(0, c.find_first_not_of(' '));
    c.erase(c.find_last_not_of(' ') + 1);
    return c;
  };
  for (std::string line; std::getline(in, line);) {
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    std::string example = trim(m[5].str());
    if (example.size() >= 2 && example.front() == '`')
      example = example.substr(1, example.size() - 2);
    EXPECT_FALSE(rows.contains(m[1].str())) << m[1] << " is documented twice";
    rows[m[1].str()] = {trim(m[2].str()), example};
  }
  return rows;
}

std::string last_key(const std::string& path) {
  return path.substr(path.rfind('.') + 1);
}

// The keys the reader asks for, from its source: r.number("dx"), in->vector("velocity"), ...
std::set<std::string> keys_read() {
  const std::string src = read_file("solver/src/case.cpp");
  const std::regex call(
      R"re((?:\b[a-z]+\.|->)(?:number|integer|boolean|string|vector|booleans|object|)re"
      R"re(optional_number|optional_object|choice|value|has)\("([a-z_0-9]+)")re");
  std::set<std::string> keys;
  for (std::sregex_iterator it(src.begin(), src.end(), call), end; it != end; ++it) {
    keys.insert((*it)[1].str());
  }
  // Arrays of objects the reader walks itself.
  for (const char* k : {"walls", "probes", "bodies"}) keys.insert(k);
  return keys;
}

// Every key path of a case, array elements as ".0": "bodies.0.motion.omega".
void collect(const json& j, const std::string& prefix, std::set<std::string>& out) {
  if (j.is_object()) {
    for (const auto& [k, v] : j.items()) {
      const std::string p = prefix.empty() ? k : prefix + "." + k;
      out.insert(p);
      collect(v, p, out);
    }
  } else if (j.is_array() && !j.empty() && j[0].is_object()) {
    for (const auto& e : j) collect(e, prefix + ".0", out);
  }
}

TEST(CaseDocs, EveryKeyTheReaderReadsIsDocumentedAndNoOther) {
  const auto docs = documented();
  ASSERT_GT(docs.size(), 50u);
  std::set<std::string> documented_keys;
  for (const auto& [path, row] : docs) documented_keys.insert(last_key(path));
  const auto read = keys_read();
  ASSERT_GT(read.size(), 40u) << "the reader's calls were not found";
  for (const auto& k : read) EXPECT_TRUE(documented_keys.contains(k)) << k << " is not documented";
  for (const auto& k : documented_keys) {
    EXPECT_TRUE(read.contains(k)) << k << " is documented but the reader never reads it";
  }
}

TEST(CaseDocs, EveryKeyOfEveryShippedCaseIsDocumentedAtItsPath) {
  const auto docs = documented();
  int cases = 0;
  for (const auto& e : std::filesystem::directory_iterator("cases")) {
    if (e.path().extension() != ".json") continue;
    ++cases;
    std::set<std::string> paths;
    collect(json::parse(read_file(e.path())), "", paths);
    for (const auto& p : paths) {
      EXPECT_TRUE(docs.contains(p)) << e.path().filename() << ": " << p << " is not documented";
    }
  }
  EXPECT_GE(cases, 5);
}

TEST(CaseDocs, EachExampleIsJsonOfTheDocumentedKind) {
  for (const auto& [path, row] : documented()) {
    if (row.example.empty()) {
      EXPECT_NE(row.type.find("object"), std::string::npos) << path << ": no example";
      continue;
    }
    const json v = json::parse(row.example, nullptr, false);
    ASSERT_FALSE(v.is_discarded()) << path << ": the example " << row.example << " is not JSON";
    const std::string& t = row.type;
    if (t.rfind("number", 0) == 0 || t.rfind("integer", 0) == 0) {
      EXPECT_TRUE(v.is_number()) << path;
    } else if (t.rfind("boolean", 0) == 0) {
      EXPECT_TRUE(v.is_boolean()) << path;
    } else if (t.rfind("vector", 0) == 0) {
      EXPECT_TRUE(v.is_array() && v.size() == 2) << path;
    } else if (t.rfind("array", 0) == 0) {
      EXPECT_TRUE(v.is_array()) << path;
    } else if (t.rfind("string", 0) == 0) {
      EXPECT_TRUE(v.is_string()) << path;
    } else {  // a choice: "a", "b"
      ASSERT_TRUE(v.is_string()) << path;
      std::string quoted = "\"";  // appended: g++ 12 warns falsely on "literal" + std::string&&
      quoted.append(v.get<std::string>()).append("\"");
      EXPECT_NE(t.find(quoted), std::string::npos) << path << ": " << v << " is not one of " << t;
    }
  }
}

}  // namespace
}  // namespace sph
