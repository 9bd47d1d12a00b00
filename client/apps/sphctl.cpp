// sphctl: the command line of the δ⁺-SPH service. Submits cases to sphd, lists and inspects
// jobs, watches C_D/C_L (or a scene's diagnostics) live, fetches snapshots and runs validation
// suites. Global options go before or after the subcommand. Exit status: see kFooter.
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <optional>
#include <string>
#include <vector>

#include "commands/commands.hpp"
#include "commands/context.hpp"
#include "commands/exit_codes.hpp"
#include "sph/client/errors.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "sph/suggest.hpp"
#include "sph/version.hpp"

namespace {

constexpr const char* kFooter = R"(
Global options (--server, --token, --context, --json, --timeout) go before or after the subcommand.

Server and token, in this order: --server / --token, a named server (--context NAME, else
SPH_CONTEXT), the environment (SPH_SERVER=HOST:PORT, SPH_TOKEN), the default named server, the
local daemon's files DIR/endpoint and DIR/token, where DIR is sphd's default data folder
($XDG_DATA_HOME/sph, else ~/.local/share/sph). Named servers live in
$XDG_CONFIG_HOME/sph/servers.json (else ~/.config/sph/servers.json):
  {"default": "lab", "servers": {"lab": {"server": "10.0.0.5:7878", "token_file": "/path"}}}

TLS: always to a remote address, to a loopback one with --tls, and to the local daemon when it
speaks TLS. The server is verified by --tls-fingerprint (SPH_TLS_FINGERPRINT), else --tls-ca
(SPH_TLS_CA), else the local daemon's DIR/tls-fingerprint, else the system's CAs.

Output: results on stdout, notes and errors on stderr; with --json, stdout holds JSON only
(one document, or one event per line for watch).

Exit status:
  0  success (the job succeeded, the validation passed)
  1  the job failed or was cancelled, a validation expectation failed, or the server refused
  2  usage error: bad command line, unreadable or invalid case or suite
  3  cannot reach or authenticate to the server
  4  not found: no such job (or snapshot))";

// The command word of a command line that CLI11 refused, when it names no subcommand: the first
// argument that is neither an option nor the value of a global option.
std::optional<std::string> unknown_command(int argc, char** argv, const CLI::App& app) {
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    if (a == "--server" || a == "--token" || a == "--timeout" || a == "--context") {
      ++i;
      continue;
    }
    if (a.rfind("-", 0) == 0) continue;
    for (const auto* s : app.get_subcommands({})) {
      if (s->get_name() == a) return std::nullopt;
    }
    return a;
  }
  return std::nullopt;
}

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  using namespace sph::ctl;
  Context ctx;
  CLI::App app{"sphctl: submit, watch, fetch and validate δ⁺-SPH runs on an sphd server."};
  app.footer(kFooter);
  app.set_version_flag("--version", std::string("sphctl ") + sph::kVersion);
  app.require_subcommand(1);
  app.fallthrough();  // global options after the subcommand too
  app.add_option("--server", ctx.options.server, "HOST:PORT of sphd (else SPH_SERVER, else local)");
  app.add_option("--token", ctx.options.token, "The server's token (else SPH_TOKEN, else local)");
  app.add_option(
      "--context", ctx.options.context,
      "A named server of ~/.config/sph/servers.json (else SPH_CONTEXT, else its default)");
  app.add_flag("--tls", ctx.options.tls, "TLS also to a loopback address (remote ones always)");
  app.add_option("--tls-fingerprint", ctx.options.tls_fingerprint,
                 "Pin the server's certificate: its SHA-256 (else SPH_TLS_FINGERPRINT, else the "
                 "local DIR/tls-fingerprint)");
  app.add_option("--tls-ca", ctx.options.tls_ca,
                 "PEM CA bundle to verify the server with (else SPH_TLS_CA, else the system's)");
  app.add_flag("--json", ctx.options.json, "Machine output on stdout: JSON (NDJSON for watch)");
  app.add_option("--timeout", ctx.options.timeout_s, "Seconds to wait for each reply")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();

  std::vector<Command> commands = {
      add_submit(app, ctx), add_list(app, ctx),   add_status(app, ctx),
      add_cancel(app, ctx), add_delete(app, ctx), add_server(app, ctx),
      add_watch(app, ctx),  add_fetch(app, ctx),  add_validate(app, ctx)};
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    if (const auto word = unknown_command(argc, argv, app)) {
      std::vector<std::string> names;
      for (const auto* s : app.get_subcommands({})) names.push_back(s->get_name());
      std::cerr << "sphctl: \"" << *word << "\" is not a command" << sph::did_you_mean(*word, names)
                << "; sphctl --help lists them\n";
      return kExitUsage;
    }
    app.exit(e);
    return kExitUsage;
  }

  try {
    for (const auto& c : commands) {
      if (c.app->parsed()) return c.run();
    }
    return kExitUsage;
  } catch (const std::exception& e) {
    const int code = exit_code_of(e);
    if (ctx.json()) {
      nlohmann::json err = {{"message", e.what()}, {"exit_code", code}};
      if (const auto* r = dynamic_cast<const sph::client::RemoteError*>(&e)) {
        err["code"] = r->code();
        if (!r->error().data.is_null()) err["data"] = r->error().data;
      }
      std::cerr << sph::protocol::dump_compact({{"error", err}}) << '\n';
    } else {
      std::cerr << "sphctl: " << e.what() << '\n';
    }
    return code;
  }
}
