// sphd: the δ⁺-SPH simulation daemon, a durable job queue served as JSON-RPC 2.0 over NDJSON/TCP
// (protocol/README.md).
//   sphd --listen HOST:PORT --data DIR [--workers N] [--checkpoint-interval SECONDS]
//        [--log-level L] [--token-file FILE] [--threads N] [--http HOST:PORT] [--tls]
//        [--tls-cert F --tls-key F] [--insecure-listen] [--config FILE] [--version]
//        [--executor local|slurm [--slurm-partition P] [--slurm-account A] [--slurm-extra ARGS]]
//        [...]
// Exit status: 0 after a clean stop (SIGTERM, SIGINT), 1 on a runtime error, 2 on a bad command
// line.
#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>

#include "sph/server/config.hpp"
#include "sph/server/data_dir.hpp"
#include "sph/server/server.hpp"
#include "sph/version.hpp"

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{
      "sphd: a durable queue of δ⁺-SPH runs, served as JSON-RPC 2.0 over NDJSON on TCP.\n"
      "Exit status: 0 after SIGTERM/SIGINT, 1 runtime error, 2 bad command line."};
  sph::server::ServerConfig config;
  std::string listen = fmt::format("127.0.0.1:{}", sph::server::kDefaultPort);
  std::string data_dir, token_file, worker;
  std::string log_level = "info";
  std::string http;
  bool http_remote = false;
  app.set_version_flag("--version", std::string("sphd ") + sph::kVersion);
  // Every option below may also be given in a file (TOML: `listen = "0.0.0.0:7878"`, one per
  // line, the option's long name without its dashes); the command line wins over the file.
  app.set_config("--config", "", "Read options from this file (TOML, key = value)");
  app.allow_config_extras(CLI::config_extras_mode::error);  // a mistyped key is no silent default
  app.add_option("--listen", listen,
                 "HOST:PORT to listen on; port 0 picks a free one (see DIR/endpoint)")
      ->capture_default_str();
  app.add_option("--data", data_dir,
                 "Data folder (default: $XDG_DATA_HOME/sph or ~/.local/share/sph)");
  app.add_option("--workers", config.workers, "Jobs run at once")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--threads", config.threads,
                 "OpenMP threads shared out between the workers (0: every core)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--checkpoint-interval", config.checkpoint_interval_s,
                 "Seconds of wall time between checkpoints of a running job")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--log-level", log_level, "trace, debug, info, warn, error, critical or off")
      ->check(CLI::IsMember({"trace", "debug", "info", "warn", "error", "critical", "off"}))
      ->capture_default_str();
  app.add_option("--token-file", token_file,
                 "Read the client token from this file instead of DIR/token")
      ->check(CLI::ExistingFile);
  app.add_option("--max-connections", config.max_connections, "Connections at once")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-queue", config.max_queued_jobs,
                 "Queued jobs at most; job.submit fails beyond")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--idle-timeout", config.idle_timeout_s,
                 "Seconds after which a connection with no request and no subscription is closed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--hello-timeout", config.hello_timeout_s,
                 "Seconds a new connection has to say hello, whatever it sends meanwhile")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-unauthenticated", config.max_unauthenticated,
                 "Connections without hello at once; beyond, the oldest is closed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-unauthenticated-per-address", config.max_unauthenticated_per_address,
                 "Connections without hello from one address; beyond, its oldest is closed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  std::string tls_cert, tls_key;
  app.add_flag("--tls", config.tls, "Speak TLS on a loopback listener too (off loopback it is on)");
  app.add_flag("--insecure-listen", config.insecure_listen,
               "Allow plaintext on a listener off loopback (the token then crosses the network "
               "in clear)");
  app.add_option("--tls-cert", tls_cert,
                 "PEM certificate chain for TLS, which it turns on (default: DIR/tls-cert.pem, "
                 "self-signed at first start)")
      ->check(CLI::ExistingFile);
  app.add_option("--tls-key", tls_key, "PEM private key of --tls-cert")->check(CLI::ExistingFile);
  app.add_option("--max-line-bytes", config.max_line_bytes, "Longest request line")
      ->check(CLI::Range(std::size_t{1024}, std::size_t{1} << 30))
      ->capture_default_str();
  app.add_option("--max-depth", config.max_depth, "Deepest JSON nesting of a request")
      ->check(CLI::Range(std::size_t{8}, std::size_t{10000}))
      ->capture_default_str();
  app.add_option("--http", http,
                 "Also serve the browser dashboard (HTTP and WebSocket) on HOST:PORT; "
                 "loopback only unless --http-allow-remote");
  app.add_flag("--http-allow-remote", http_remote,
               "Let --http listen on an address other than loopback (the token and the pages "
               "then cross the network unencrypted: only on a trusted network)");
  app.add_option("--max-attempts", config.max_attempts,
                 "Attempts of a job whose worker process crashes, before it is failed")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  app.add_option("--max-job-memory", config.max_job_memory,
                 "Bytes of memory (address space) per job; 0: half the machine's memory")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-particles", config.max_particles,
                 "Particles per job; 0: as many as --max-job-memory holds")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--max-job-seconds", config.max_job_seconds,
                 "Wall time of one run of a job, after which it fails; 0: no limit")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  app.add_option("--worker", worker, "The sph-worker program (default: beside sphd)")
      ->check(CLI::ExistingFile);
  app.add_option("--executor", config.executor,
                 "Where jobs run: local (child processes) or slurm (batch jobs; the job folders "
                 "must be on a file system the compute nodes share)")
      ->check(CLI::IsMember({"local", "slurm"}))
      ->capture_default_str();
  app.add_option("--slurm-partition", config.slurm_partition, "sbatch --partition (slurm)");
  app.add_option("--slurm-account", config.slurm_account, "sbatch --account (slurm)");
  app.add_option("--slurm-extra", config.slurm_extra,
                 "More sbatch arguments, separated by spaces (slurm), e.g. \"--qos=long\"");
  app.add_option("--slurm-jobs", config.slurm_jobs, "Batch jobs in Slurm at once (slurm)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }

  try {
    const auto address = sph::server::parse_listen_address(listen);
    config.host = address.host;
    config.port = address.port;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitUsage;
  }
  if (!http.empty()) {
    try {
      config.http = sph::server::parse_listen_address(http);
    } catch (const std::invalid_argument&) {
      fmt::print(stderr, "error: --http {}: expected HOST:PORT\n", http);
      return kExitUsage;
    }
    const std::string& h = config.http->host;
    if (!http_remote && h.rfind("127.", 0) != 0 && h != "::1") {
      fmt::print(stderr,
                 "error: --http {}: not a loopback address; the dashboard is plain HTTP, so "
                 "pass --http-allow-remote to serve it on a network you trust\n",
                 http);
      return kExitUsage;
    }
  }
  if (!token_file.empty()) config.token_file = token_file;
  if (tls_cert.empty() != tls_key.empty()) {
    fmt::print(stderr, "error: --tls-cert and --tls-key go together\n");
    return kExitUsage;
  }
  config.tls_cert = tls_cert;
  config.tls_key = tls_key;
  if (!worker.empty()) config.worker = worker;
  config.handle_signals = true;
  std::signal(SIGPIPE, SIG_IGN);

  std::shared_ptr<spdlog::logger> log;
  try {
    config.data_dir =
        data_dir.empty() ? sph::server::default_data_dir() : std::filesystem::path(data_dir);
    std::filesystem::create_directories(config.data_dir);
    log = sph::server::make_logger(config.data_dir / "sphd.log", log_level);
    // The solver logs through spdlog's default logger: into the same sinks.
    spdlog::set_default_logger(log);
    sph::server::Server server(config, log);
    server.start();
    server.run();
  } catch (const std::exception& e) {
    if (log) {
      log->critical("{}", e.what());
    } else {
      fmt::print(stderr, "error: {}\n", e.what());
    }
    return kExitFailed;
  }
  return 0;
}
