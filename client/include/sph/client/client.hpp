// The client of sphd: its methods as typed calls (protocol/README.md) over one connection,
// opened at the first call and opened again when the server closed it (idle timeout, restart):
// a call that finds its kept connection broken reconnects once and is sent again. Submissions
// carry an idempotency key, so sending one again never makes a second job.
#pragma once

#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "sph/client/connection.hpp"
#include "sph/client/server_target.hpp"
#include "sph/protocol/event_messages.hpp"
#include "sph/protocol/job_messages.hpp"
#include "sph/protocol/metrics_messages.hpp"
#include "sph/protocol/result_messages.hpp"
#include "sph/protocol/session_messages.hpp"
#include "sph/protocol/snapshot_messages.hpp"

namespace sph::client {

struct ClientOptions {
  ServerTarget target;
  Timeouts timeouts;
  bool operator==(const ClientOptions&) const = default;
};

class Client {
 public:
  explicit Client(ClientOptions options) : options_(std::move(options)) {}

  // Connects now (the first call would otherwise); what the server said to hello.
  const protocol::HelloResult& connect();
  // Any method: its result, or RemoteError. ConnectionError when the server cannot be reached.
  nlohmann::json call(std::string_view method, nlohmann::json params = nlohmann::json::object());

  protocol::ServerStatus server_status();
  protocol::ServerMetrics server_metrics();
  // Adds a random idempotency key when `params` has none.
  protocol::SubmitResult submit(protocol::SubmitParams params);
  protocol::JobInfo job(const std::string& job_id);
  std::vector<protocol::JobInfo> jobs(std::optional<protocol::JobState> state = std::nullopt);
  protocol::JobStateResult cancel(const std::string& job_id);
  protocol::JobStateResult remove(const std::string& job_id);  // job.delete
  std::vector<protocol::SnapshotEntry> snapshots(const std::string& job_id);
  protocol::SnapshotReadResult read_snapshot(const protocol::SnapshotReadParams& params);
  // Every file of a job's results (result.list), and a chunk of one (result.read).
  std::vector<protocol::ResultFile> results(const std::string& job_id);
  protocol::SnapshotReadResult read_result_file(const protocol::ResultReadParams& params);

  const ClientOptions& options() const { return options_; }

 private:
  ClientOptions options_;
  std::optional<Connection> connection_;
};

// 32 random hex digits, for idempotency keys.
std::string random_key();

}  // namespace sph::client
