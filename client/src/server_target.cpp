#include "sph/client/server_target.hpp"

#include <cerrno>
#include <cstdlib>
#include <cstring>
#include <fstream>

#include "sph/client/errors.hpp"
#include "sph/client/named_servers.hpp"

namespace sph::client {
namespace {

std::optional<std::string> getenv_nonempty(const char* name) {
  const char* v = std::getenv(name);
  if (v == nullptr || *v == '\0') return std::nullopt;
  return std::string(v);
}

std::string trim(std::string s) {
  const auto blank = [](char c) { return c == ' ' || c == '\t' || c == '\r' || c == '\n'; };
  while (!s.empty() && blank(s.back())) s.pop_back();
  std::size_t i = 0;
  while (i < s.size() && blank(s[i])) ++i;
  return s.substr(i);
}

}  // namespace

Environment Environment::current() {
  return Environment{getenv_nonempty("SPH_SERVER"),          getenv_nonempty("SPH_TOKEN"),
                     getenv_nonempty("XDG_DATA_HOME"),       getenv_nonempty("HOME"),
                     getenv_nonempty("SPH_TLS_FINGERPRINT"), getenv_nonempty("SPH_TLS_CA"),
                     getenv_nonempty("SPH_CONTEXT"),         getenv_nonempty("XDG_CONFIG_HOME")};
}

std::filesystem::path default_data_dir(const Environment& env) {
  if (env.xdg_data_home) return std::filesystem::path(*env.xdg_data_home) / "sph";
  return std::filesystem::path(env.home.value_or(".")) / ".local" / "share" / "sph";
}

std::string read_first_line(const std::filesystem::path& file) {
  errno = 0;
  std::ifstream in(file);
  if (!in) {
    throw ConnectionError("cannot read " + file.string() +
                          (errno != 0 ? std::string(": ") + std::strerror(errno) : ""));
  }
  std::string line;
  std::getline(in, line);
  line = trim(line);
  if (line.empty()) throw ConnectionError(file.string() + " is empty");
  return line;
}

Endpoint ServerTarget::endpoint() const {
  if (const auto* e = std::get_if<Endpoint>(&address)) return *e;
  const auto& file = std::get<std::filesystem::path>(address);
  std::error_code ec;
  if (!std::filesystem::exists(file, ec)) {
    throw ConnectionError("no local sphd is running (no " + file.string() +
                          "); start one, or pass --server HOST:PORT or set SPH_SERVER");
  }
  try {
    return parse_endpoint(read_first_line(file));
  } catch (const std::invalid_argument& e) {
    throw ConnectionError(file.string() + ": " + e.what());
  }
}

std::string ServerTarget::describe() const {
  if (const auto* e = std::get_if<Endpoint>(&address)) return to_string(*e);
  return "the local sphd of " + std::get<std::filesystem::path>(address).parent_path().string();
}

TlsOptions ServerTarget::tls_options(const Endpoint& e) const {
  TlsOptions o;
  o.fingerprint = fingerprint;
  o.ca_file = ca_file;
  const auto local_pin = [](const std::filesystem::path& file) -> std::string {
    std::error_code ec;
    if (file.empty() || !std::filesystem::exists(file, ec)) return "";
    return read_first_line(file);
  };
  if (const auto* file = std::get_if<std::filesystem::path>(&address)) {
    const std::string pin = local_pin(file->parent_path() / "tls-fingerprint");
    o.enabled = tls || !pin.empty();
    if (o.fingerprint.empty() && o.ca_file.empty()) o.fingerprint = pin;
    return o;
  }
  const bool loopback = e.host == "localhost" || e.host == "::1" || e.host.starts_with("127.");
  o.enabled = tls || !loopback;
  if (o.enabled && o.fingerprint.empty() && o.ca_file.empty() && !local_dir.empty()) {
    o.fingerprint = local_pin(local_dir / "tls-fingerprint");
  }
  return o;
}

ServerTarget resolve_target(const std::optional<std::string>& server,
                            const std::optional<std::string>& token, const Environment& env,
                            const std::optional<std::string>& context, const TlsFlags& tls) {
  ServerTarget t;
  const auto dir = default_data_dir(env);
  t.local_dir = dir;
  const auto pin = tls.fingerprint ? tls.fingerprint : env.sph_tls_fingerprint;
  if (pin && !pin->empty()) t.fingerprint = normalize_fingerprint(*pin);
  const auto ca = tls.ca_file ? tls.ca_file : env.sph_tls_ca;
  if (ca && !ca->empty()) t.ca_file = *ca;
  t.tls = tls.force || !t.fingerprint.empty() || !t.ca_file.empty();
  const bool flag_server = server && !server->empty();
  // A named server: asked for by name, else the file's default unless SPH_SERVER says otherwise.
  std::optional<NamedServer> named;
  const auto name = context && !context->empty() ? context : env.sph_context;
  if (name || (!flag_server && !env.sph_server)) {
    const NamedServers all = load_named_servers(named_servers_file(env));
    if (name) {
      named = all.at(*name);
    } else if (all.default_name) {
      named = all.at(*all.default_name);
    }
  }
  if (flag_server) {
    t.address = parse_endpoint(*server);
  } else if (named) {
    t.address = parse_endpoint(named->server);
  } else if (env.sph_server) {
    t.address = parse_endpoint(*env.sph_server);
  } else {
    t.address = dir / "endpoint";
  }
  if (token && !token->empty()) {
    t.token = *token;
  } else if (named && named->token) {
    t.token = *named->token;
  } else if (named && named->token_file) {
    t.token = read_first_line(*named->token_file);
  } else if (env.sph_token) {
    t.token = *env.sph_token;
  } else {
    const auto file = dir / "token";
    std::error_code ec;
    if (std::holds_alternative<std::filesystem::path>(t.address) &&
        !std::filesystem::exists(dir / "endpoint", ec) && !std::filesystem::exists(file, ec)) {
      throw ConnectionError("no local sphd (nothing in " + dir.string() +
                            "): start sphd, or pass --server HOST:PORT and --token (or set "
                            "SPH_SERVER and SPH_TOKEN)");
    }
    if (!std::filesystem::exists(file, ec)) {
      throw ConnectionError(
          "no token: pass --token, set SPH_TOKEN, or run as the user of the "
          "local sphd (no " +
          file.string() + ")");
    }
    t.token = read_first_line(file);
  }
  return t;
}

}  // namespace sph::client
