#include "commands/context.hpp"

#include <sys/ioctl.h>
#include <unistd.h>

#include <cstdio>
#include <iostream>

#include "commands/exit_codes.hpp"
#include "sph/client/errors.hpp"
#include "sph/client/suite.hpp"
#include "sph/protocol/jsonrpc.hpp"

namespace sph::ctl {

using sph::protocol::ErrorCode;

int exit_code_of(const std::exception& e) {
  if (const auto* c = dynamic_cast<const CliError*>(&e)) return c->exit_code();
  if (dynamic_cast<const client::SuiteError*>(&e)) return kExitUsage;
  if (const auto* r = dynamic_cast<const client::RemoteError*>(&e)) {
    if (r->is(ErrorCode::kInvalidCase) || r->is(ErrorCode::kOverLimit) ||
        r->is(ErrorCode::kInvalidParams)) {
      return kExitUsage;
    }
    if (r->is(ErrorCode::kUnauthorized) || r->is(ErrorCode::kUnsupportedProtocol)) {
      return kExitUnreachable;
    }
    if (r->is(ErrorCode::kJobNotFound) || r->is(ErrorCode::kGone)) return kExitNotFound;
    return kExitFailed;
  }
  if (dynamic_cast<const client::ConnectionError*>(&e)) return kExitUnreachable;
  if (dynamic_cast<const client::ProtocolError*>(&e)) return kExitUnreachable;
  return kExitFailed;
}

Context::Context()
    : env_(client::Environment::current()),
      stdout_tty_(::isatty(STDOUT_FILENO) == 1),
      stderr_tty_(::isatty(STDERR_FILENO) == 1) {}

client::ClientOptions Context::client_options() const {
  client::ClientOptions o;
  try {
    o.target = client::resolve_target(
        options.server.empty() ? std::nullopt : std::optional<std::string>(options.server),
        options.token.empty() ? std::nullopt : std::optional<std::string>(options.token), env_,
        options.context.empty() ? std::nullopt : std::optional<std::string>(options.context),
        client::TlsFlags{
            options.tls,
            options.tls_fingerprint.empty() ? std::nullopt
                                            : std::optional<std::string>(options.tls_fingerprint),
            options.tls_ca.empty() ? std::nullopt : std::optional<std::string>(options.tls_ca)});
  } catch (const std::invalid_argument& e) {
    throw CliError(kExitUsage, e.what());
  }
  o.timeouts.call = client::Seconds(options.timeout_s);
  o.timeouts.connect = client::Seconds(options.connect_timeout_s);
  return o;
}

void Context::emit(const nlohmann::json& j) const {
  std::cout << protocol::dump_compact(j) << '\n' << std::flush;
}

void Context::say(const std::string& line) const {
  if (!options.json) std::cout << line << '\n' << std::flush;
}

void Context::note(const std::string& line) const {
  if (!options.json) std::cerr << line << '\n' << std::flush;
}

void Context::warn(const std::string& line) const {
  std::cerr << "sphctl: " << line << '\n' << std::flush;
}

int Context::terminal_width(bool of_stderr) const {
  winsize ws{};
  if (::ioctl(of_stderr ? STDERR_FILENO : STDOUT_FILENO, TIOCGWINSZ, &ws) == 0 && ws.ws_col > 0) {
    return ws.ws_col;
  }
  return 100;
}

}  // namespace sph::ctl
