// Which server a client talks to, and with what token. The address is given (--server,
// SPH_SERVER) or read from a local daemon's DIR/endpoint file at every connection, so a daemon
// restarted on another port is found again; the token likewise (--token, SPH_TOKEN, DIR/token).
#pragma once

#include <filesystem>
#include <optional>
#include <string>
#include <variant>

#include "sph/client/endpoint.hpp"
#include "sph/client/tcp_socket.hpp"

namespace sph::client {

// The environment variables the client reads, as values (tests pass their own).
struct Environment {
  std::optional<std::string> sph_server;           // SPH_SERVER
  std::optional<std::string> sph_token;            // SPH_TOKEN
  std::optional<std::string> xdg_data_home;        // XDG_DATA_HOME
  std::optional<std::string> home;                 // HOME
  std::optional<std::string> sph_tls_fingerprint;  // SPH_TLS_FINGERPRINT
  std::optional<std::string> sph_tls_ca;           // SPH_TLS_CA
  std::optional<std::string> sph_context;          // SPH_CONTEXT: a named server
  std::optional<std::string> xdg_config_home;      // XDG_CONFIG_HOME: where servers.json is
  static Environment current();
  bool operator==(const Environment&) const = default;
};

// Where sphd keeps its data when started without --data: $XDG_DATA_HOME/sph, else
// ~/.local/share/sph (the same rule as sphd's).
std::filesystem::path default_data_dir(const Environment& env);

struct ServerTarget {
  std::variant<Endpoint, std::filesystem::path> address;  // an address, or an endpoint file
  std::string token;
  // TLS, as asked for: on (`tls`, or implied by a pin or a CA bundle), else decided per
  // connection by tls_options().
  bool tls = false;
  std::string fingerprint;
  std::filesystem::path ca_file;
  std::filesystem::path local_dir;  // the local daemon's data folder (its tls-fingerprint)

  // The address to connect to now. Throws ConnectionError when the endpoint file is missing
  // (no local daemon is running) or unreadable.
  Endpoint endpoint() const;
  // For messages: "127.0.0.1:7878" or "the daemon of /home/u/.local/share/sph".
  std::string describe() const;
  // How to connect to `e` now. The local daemon (an endpoint file) speaks TLS when its folder
  // holds tls-fingerprint, which is then the pin. A given address speaks TLS when asked for,
  // or when it is not loopback; it is verified by the given pin, else the given CA bundle,
  // else the local daemon's tls-fingerprint when there is one, else the system's CAs.
  TlsOptions tls_options(const Endpoint& e) const;
  bool operator==(const ServerTarget&) const = default;
};

// What the command line says about TLS: --tls, --tls-fingerprint, --tls-ca.
struct TlsFlags {
  bool force = false;
  std::optional<std::string> fingerprint;
  std::optional<std::string> ca_file;
};

// The target from the command line's --server and --token (when given), else the named server
// `context` (--context) or SPH_CONTEXT, else SPH_SERVER and SPH_TOKEN, else the named servers'
// default (named_servers.hpp), else the local daemon's files. Throws std::invalid_argument for a
// malformed address, an unknown name or a bad servers file, and ConnectionError when no token can
// be found. TLS flags beat SPH_TLS_FINGERPRINT and SPH_TLS_CA; a malformed fingerprint is
// std::invalid_argument.
ServerTarget resolve_target(const std::optional<std::string>& server,
                            const std::optional<std::string>& token, const Environment& env,
                            const std::optional<std::string>& context = std::nullopt,
                            const TlsFlags& tls = TlsFlags{});

// The first line of a file, without surrounding blanks. Throws ConnectionError.
std::string read_first_line(const std::filesystem::path& file);

}  // namespace sph::client
