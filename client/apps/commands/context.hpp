// What every sphctl command shares: the global options (--server, --token, --json, --timeout),
// the client options they resolve to, and where output goes: results on stdout (one JSON
// document or NDJSON with --json, text for a person otherwise), notes and errors on stderr.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sph/client/client.hpp"
#include "sph/client/server_target.hpp"

namespace sph::ctl {

struct GlobalOptions {
  std::string server;           // empty: SPH_SERVER, else the local daemon's endpoint file
  std::string token;            // empty: SPH_TOKEN, else the local daemon's token file
  std::string context;          // a named server (servers.json); empty: SPH_CONTEXT, else the default
  bool tls = false;             // TLS also to a loopback address
  std::string tls_fingerprint;  // empty: SPH_TLS_FINGERPRINT, else the local tls-fingerprint
  std::string tls_ca;           // empty: SPH_TLS_CA, else the system's CAs
  bool json = false;
  double timeout_s = 30.0;  // per request
  double connect_timeout_s = 5.0;
};

class Context {
 public:
  Context();

  GlobalOptions options;

  // Resolved from the options and the environment; throws ConnectionError without a token.
  client::ClientOptions client_options() const;
  client::Client client() const { return client::Client(client_options()); }

  bool json() const { return options.json; }
  // One JSON document on one line of stdout, flushed (NDJSON when called repeatedly).
  void emit(const nlohmann::json& j) const;
  // A line of text for a person on stdout; nothing with --json.
  void say(const std::string& line) const;
  // A note for a person on stderr; nothing with --json.
  void note(const std::string& line) const;
  // A warning on stderr, also with --json (stdout stays machine-readable).
  void warn(const std::string& line) const;

  bool stdout_is_terminal() const { return stdout_tty_; }
  bool stderr_is_terminal() const { return stderr_tty_; }
  // Columns of the terminal on stdout (or stderr), 100 when unknown.
  int terminal_width(bool of_stderr = false) const;

 private:
  client::Environment env_;
  bool stdout_tty_ = false;
  bool stderr_tty_ = false;
};

}  // namespace sph::ctl
