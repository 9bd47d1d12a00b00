// sphctl: the command line of the δ⁺-SPH service. Submits cases to sphd, lists and inspects
// jobs, watches C_D/C_L (or a scene's diagnostics) live, fetches snapshots and runs validation
// suites. Global options go before or after the subcommand. Exit status: see kFooter.
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>
#include <vector>

#include "commands/commands.hpp"
#include "commands/context.hpp"
#include "commands/exit_codes.hpp"
#include "sph/client/errors.hpp"
#include "sph/protocol/jsonrpc.hpp"

namespace {

constexpr const char* kFooter = R"(
Global options (--server, --token, --json, --timeout) go before or after the subcommand.

Server and token, in this order: --server / --token, the environment (SPH_SERVER=HOST:PORT,
SPH_TOKEN), the local daemon's files DIR/endpoint and DIR/token, where DIR is sphd's default data
folder ($XDG_DATA_HOME/sph, else ~/.local/share/sph).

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

}  // namespace

int main(int argc, char** argv) {
  std::signal(SIGPIPE, SIG_IGN);
  using namespace sph::ctl;
  Context ctx;
  CLI::App app{"sphctl: submit, watch, fetch and validate δ⁺-SPH runs on an sphd server."};
  app.footer(kFooter);
  app.require_subcommand(1);
  app.fallthrough();  // global options after the subcommand too
  app.add_option("--server", ctx.options.server, "HOST:PORT of sphd (else SPH_SERVER, else local)");
  app.add_option("--token", ctx.options.token, "The server's token (else SPH_TOKEN, else local)");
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
  } catch (const CLI::ParseError& e) {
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
