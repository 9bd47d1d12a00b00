// Named servers, like kubectl's contexts: a small file that gives each sphd a name, so that
// `sphctl --context lab list` (or SPH_CONTEXT=lab) needs neither address nor token. The file is
// $XDG_CONFIG_HOME/sph/servers.json, else ~/.config/sph/servers.json:
//   {"default": "lab",
//    "servers": {"lab": {"server": "10.0.0.5:7878", "token_file": "/home/me/.lab-token"},
//                "laptop": {"server": "127.0.0.1:7878", "token": "8cdf6aa0..."}}}
// `default` (optional) is used when neither --server nor SPH_SERVER is given.
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "sph/client/server_target.hpp"

namespace sph::client {

struct NamedServer {
  std::string name;
  std::string server;  // HOST:PORT
  std::optional<std::string> token;
  std::optional<std::filesystem::path> token_file;  // read when token is absent
  bool operator==(const NamedServer&) const = default;
};

struct NamedServers {
  std::optional<std::string> default_name;
  std::vector<NamedServer> servers;  // by name
  // The server of that name; std::invalid_argument naming the nearest one for a typo.
  const NamedServer& at(const std::string& name) const;
  bool operator==(const NamedServers&) const = default;
};

std::filesystem::path named_servers_file(const Environment& env);
// Reads the file; none at all is an empty set. Throws std::invalid_argument naming the file and
// the JSON Pointer of a bad member (unknown members included).
NamedServers load_named_servers(const std::filesystem::path& file);

}  // namespace sph::client
