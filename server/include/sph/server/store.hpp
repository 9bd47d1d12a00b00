// The durable state of the service: jobs, their events and their snapshots, in one SQLite
// database (WAL, synchronous=FULL). Every change is one transaction, committed (fsynced) before
// the method returns, so whatever a client has been told survives a kill -9. A job's events are
// numbered 1, 2, 3, ... inside the transaction that stores them. Thread-safe: calls are
// serialised on one connection.
#pragma once

#include <cstdint>
#include <filesystem>
#include <initializer_list>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sph/protocol/event_messages.hpp"
#include "sph/protocol/job_messages.hpp"
#include "sph/protocol/snapshot_messages.hpp"
#include "sph/server/sqlite.hpp"

namespace sph::server {

struct JobRecord {
  std::int64_t id = 0;
  protocol::JobState state = protocol::JobState::kQueued;
  std::int64_t priority = 0;
  std::string name;
  nlohmann::json case_json;
  std::optional<std::string> idempotency_key;
  std::int64_t created_ms = 0;  // Unix time in milliseconds
  std::optional<std::int64_t> started_ms;
  std::optional<std::int64_t> finished_ms;
  std::optional<protocol::ProgressInfo> progress;
  std::optional<std::string> error;
  std::optional<nlohmann::json> summary;
  std::int64_t latest_seq = 0;
  std::optional<double> last_sample_t;  // samples at or before it are not recorded again
  std::int64_t resumes = 0;
  std::optional<protocol::CheckpointMark> checkpoint;
  bool cancel_requested = false;
  bool operator==(const JobRecord&) const = default;
};

// A stored event, ready to send: the whole `job.event` notification line (no "\n").
struct StoredEvent {
  std::int64_t job_id = 0;
  std::int64_t seq = 0;
  std::shared_ptr<const std::string> line;
  // The last event of its stream, never stored (`state: deleted`): subscriptions end with it.
  bool ends_stream = false;
};

struct SnapshotRow {
  protocol::SnapshotEntry entry;
  std::string file;  // relative to the job's folder
  bool operator==(const SnapshotRow&) const = default;
};

class Store {
 public:
  explicit Store(const std::filesystem::path& db_file);

  struct Submitted {
    JobRecord job;
    bool created = false;              // false: the idempotency key named an existing job
    std::optional<StoredEvent> event;  // its first event (state queued), when created
  };
  // Adds a queued job, or returns the job of the same idempotency key. Throws RpcError
  // kQueueFull when `max_queued` jobs are already queued.
  Submitted submit(const nlohmann::json& case_json, const std::string& name, std::int64_t priority,
                   const std::optional<std::string>& idempotency_key, std::int64_t max_queued,
                   std::int64_t now_ms);

  std::optional<JobRecord> job(std::int64_t id);
  // True when `id` was ever issued (so a missing job was deleted, not never there).
  bool was_issued(std::int64_t id);
  // Jobs in submission order, optionally of one state, without case and summary.
  std::vector<JobRecord> jobs(std::optional<protocol::JobState> state = std::nullopt);
  std::int64_t count(protocol::JobState state);

  // The queued job to run next (highest priority, then earliest), moved to running.
  struct Claimed {
    JobRecord job;
    StoredEvent event;
  };
  std::optional<Claimed> claim_next(std::int64_t now_ms);

  // Moves a job from one of `from` to `to`, storing the state event; nullopt (and no change)
  // when the job is not in one of `from`. Entering a final state sets finished_ms, `error`,
  // `summary` and, when given, the final progress.
  struct Transition {
    protocol::JobState to;
    double t = 0.0;
    std::optional<std::string> error;
    std::optional<nlohmann::json> summary;
    std::optional<protocol::ProgressInfo> progress;
  };
  std::optional<StoredEvent> transition(std::int64_t id,
                                        std::initializer_list<protocol::JobState> from,
                                        const Transition& to, std::int64_t now_ms);

  // A sample; nullopt (nothing stored) when its t is not after the job's last sample.
  std::optional<StoredEvent> add_sample(std::int64_t id, double t, const protocol::SampleEvent& s);
  // Progress; the event only when its t is after the last recorded progress.
  std::optional<StoredEvent> add_progress(std::int64_t id, const protocol::ProgressInfo& p);
  // Records (or, written again by a resumed run, updates) a snapshot; the event only for an
  // index not recorded before.
  std::optional<StoredEvent> add_snapshot(std::int64_t id, const SnapshotRow& row);
  void set_checkpoint(std::int64_t id, const protocol::CheckpointMark& mark);
  void add_resume(std::int64_t id);
  void request_cancel(std::int64_t id);
  // Deletes a job in a final state with its events and snapshots; false otherwise.
  bool remove(std::int64_t id);

  // Events with seq > after_seq, at most `limit`, in order.
  std::vector<StoredEvent> events_after(std::int64_t id, std::int64_t after_seq,
                                        std::int64_t limit);
  std::vector<SnapshotRow> snapshots(std::int64_t id);
  std::optional<SnapshotRow> snapshot(std::int64_t id, std::int64_t index);

 private:
  StoredEvent append_locked(std::int64_t id, double t, const protocol::EventBody& body);
  std::optional<JobRecord> job_locked(std::int64_t id, bool full);

  std::mutex mutex_;
  Database db_;
};

// The job.event notification line of stored params.
std::string event_line(const std::string& params_json);
// The JobInfo of a record, as job.get (with summary) or job.list (without) shows it.
protocol::JobInfo to_job_info(const JobRecord& r, bool with_summary);
// RFC 3339, UTC, milliseconds.
std::string format_time_ms(std::int64_t unix_ms);
std::int64_t now_ms();

}  // namespace sph::server
