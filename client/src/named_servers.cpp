#include "sph/client/named_servers.hpp"

#include <algorithm>
#include <stdexcept>

#include "sph/json_file.hpp"
#include "sph/json_paths.hpp"
#include "sph/suggest.hpp"

namespace sph::client {
namespace {

using nlohmann::json;

[[noreturn]] void fail(const std::filesystem::path& file, const std::string& pointer,
                       const std::string& rule) {
  throw std::invalid_argument(file.string() + ": " + (pointer.empty() ? "/" : pointer) + ": " +
                              rule);
}

std::string text(const std::filesystem::path& file, const json& j, const std::string& pointer) {
  if (!j.is_string() || j.get<std::string>().empty()) {
    fail(file, pointer, "must be a non-empty string");
  }
  return j.get<std::string>();
}

void only(const std::filesystem::path& file, const json& j, const std::string& pointer,
          const std::vector<std::string>& known) {
  for (const auto& [k, v] : j.items()) {
    if (std::find(known.begin(), known.end(), k) == known.end()) {
      fail(file, pointer + "/" + json_pointer_token(k), "unknown member" + did_you_mean(k, known));
    }
  }
}

}  // namespace

const NamedServer& NamedServers::at(const std::string& name) const {
  std::vector<std::string> names;
  for (const auto& s : servers) {
    if (s.name == name) return s;
    names.push_back(s.name);
  }
  throw std::invalid_argument("no server named \"" + name + "\"" + did_you_mean(name, names) +
                              (names.empty() ? " (no named servers are configured)" : ""));
}

std::filesystem::path named_servers_file(const Environment& env) {
  if (env.xdg_config_home)
    return std::filesystem::path(*env.xdg_config_home) / "sph" / "servers.json";
  return std::filesystem::path(env.home.value_or(".")) / ".config" / "sph" / "servers.json";
}

NamedServers load_named_servers(const std::filesystem::path& file) {
  NamedServers out;
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) return out;
  const json doc = read_json_file(file);
  if (!doc.is_object()) fail(file, "", "must be an object");
  only(file, doc, "", {"default", "servers"});
  if (const auto it = doc.find("servers"); it != doc.end()) {
    if (!it->is_object()) fail(file, "/servers", "must be an object");
    for (const auto& [name, entry] : it->items()) {
      const std::string at = "/servers/" + json_pointer_token(name);
      if (!entry.is_object()) fail(file, at, "must be an object");
      only(file, entry, at, {"server", "token", "token_file"});
      NamedServer s;
      s.name = name;
      if (!entry.contains("server")) fail(file, at + "/server", "is required");
      s.server = text(file, entry["server"], at + "/server");
      try {
        parse_endpoint(s.server);
      } catch (const std::invalid_argument& e) {
        fail(file, at + "/server", e.what());
      }
      if (entry.contains("token")) s.token = text(file, entry["token"], at + "/token");
      if (entry.contains("token_file")) {
        s.token_file = text(file, entry["token_file"], at + "/token_file");
      }
      if (!s.token && !s.token_file) fail(file, at, "needs a token or a token_file");
      out.servers.push_back(std::move(s));
    }
  }
  if (const auto it = doc.find("default"); it != doc.end()) {
    out.default_name = text(file, *it, "/default");
    try {
      out.at(*out.default_name);
    } catch (const std::invalid_argument& e) {
      fail(file, "/default", e.what());
    }
  }
  return out;
}

}  // namespace sph::client
