// What sphd is told on its command line, with the defaults of issue 5 and protocol/README.md.
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <string_view>

#include "sph/protocol/json_parse.hpp"
#include "sph/protocol/line_framer.hpp"

namespace sph::server {

inline constexpr std::uint16_t kDefaultPort = 7878;

struct ListenAddress {
  std::string host;
  std::uint16_t port = 0;
  bool operator==(const ListenAddress&) const = default;
};

struct ServerConfig {
  std::string host = "127.0.0.1";
  std::uint16_t port = kDefaultPort;  // 0: any free port (see DIR/endpoint)
  std::filesystem::path data_dir;     // empty: default_data_dir()
  int workers = 1;
  int threads = 0;  // OpenMP threads shared out between the workers; 0: every core
  double checkpoint_interval_s = 60.0;
  std::optional<std::filesystem::path> token_file;
  std::size_t max_line_bytes = protocol::kDefaultMaxLineBytes;
  std::size_t max_depth = protocol::kDefaultMaxDepth;
  double idle_timeout_s = 300.0;  // a connection without requests or subscriptions is closed
  std::size_t max_connections = 256;
  // Before a successful hello a connection has this long, whatever it sends; at most this many
  // such connections at once, and this many from one address: past either cap the oldest
  // unauthenticated one is closed to make room, so silent sockets never lock a client out.
  double hello_timeout_s = 10.0;
  std::size_t max_unauthenticated = 64;
  std::size_t max_unauthenticated_per_address = 16;
  // TLS: any listener off loopback speaks it unless `insecure_listen`; `tls` forces it on
  // loopback too. Without `tls_cert`/`tls_key`, DIR/tls-cert.pem and DIR/tls-key.pem are
  // made (self-signed) at first start.
  bool tls = false;
  bool insecure_listen = false;
  std::filesystem::path tls_cert;
  std::filesystem::path tls_key;
  std::int64_t max_queued_jobs = 1000;
  std::size_t max_subscriptions = 256;  // per connection
  // A connection whose unsent replies pass this is closed (it sends without reading).
  std::size_t max_outgoing_bytes = std::size_t{64} << 20;
  // The dashboard (HTTP and WebSocket, issue 18) listens here too; none when unset.
  std::optional<ListenAddress> http;
  bool handle_signals = false;  // SIGTERM and SIGINT stop the server (sphd sets it)
  // Jobs run in child processes (local_executor.hpp); empty: sph-worker beside the executable.
  std::filesystem::path worker;
  int max_attempts = 3;  // attempts of a job whose worker crashes, before it is failed
  // Admission limits (admission.hpp), enforced again at run time: 0 takes the default.
  std::uint64_t max_job_memory = 0;  // bytes of address space per job; default half the RAM
  std::int64_t max_particles = 0;    // default: what max_job_memory holds
  double max_job_seconds = 0.0;      // wall time of one attempt; 0: no limit
  // Where jobs run: "local" (child processes, local_executor.hpp) or "slurm" (batch jobs,
  // slurm_executor.hpp; then `threads` are each job's CPUs and slurm_jobs are in Slurm at once).
  std::string executor = "local";
  std::string slurm_partition, slurm_account;
  std::string slurm_extra;  // more sbatch arguments, split at spaces
  int slurm_jobs = 32;
  bool operator==(const ServerConfig&) const = default;
};

// "HOST:PORT", "[IPv6]:PORT" or ":PORT" (127.0.0.1). Throws std::invalid_argument.
ListenAddress parse_listen_address(std::string_view text);

}  // namespace sph::server
