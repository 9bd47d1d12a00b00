// Where a job's attempts run. The scheduler hands an executor one attempt of a job (its record,
// its folder, whether to resume from its checkpoint) and gets back what the run produces,
// through ExecutionEvents as it happens, and how the attempt ended. The local executor
// (local_executor.hpp) runs each attempt in a child process; a batch-system executor can run
// it elsewhere behind the same interface.
#pragma once

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "sph/observer.hpp"
#include "sph/protocol/event_messages.hpp"
#include "sph/protocol/job_messages.hpp"
#include "sph/server/store.hpp"

namespace sph::server {

// Called on the thread that runs the attempt, in the order the run produces them.
class ExecutionEvents {
 public:
  virtual ~ExecutionEvents() = default;
  virtual void on_started(std::int64_t particles, bool resumed, double t) = 0;
  virtual void on_sample(double t, const protocol::SampleEvent& s) = 0;
  virtual void on_progress(const protocol::ProgressInfo& p) = 0;
  // `file` is relative to the job's folder and closed.
  virtual void on_snapshot(std::int64_t index, double t, const std::string& file) = 0;
  virtual void on_checkpoint(const protocol::CheckpointMark& mark) = 0;
};

struct Attempt {
  enum class End {
    kSucceeded,
    kCancelled,  // control.cancel: stopped at once
    kSuspended,  // control.suspend: checkpointed (or stopped), to be resumed at the next start
    kFailed,     // a failure that another attempt would meet again (blow-up, a limit, disk)
    kCrashed,    // the run died (signal, exit status): another attempt may resume it
  };
  End end = End::kFailed;
  double t = 0.0;  // the simulated time reached, as far as known
  std::optional<std::string> error;
  std::optional<nlohmann::json> summary;
  std::optional<protocol::ProgressInfo> progress;
};

class Executor {
 public:
  virtual ~Executor() = default;
  // Runs one attempt of `job` (running in the store) with its outputs in `dir`, until it ends
  // or `control` stops it (cancel: at once; suspend: after a checkpoint). Blocks; never throws.
  virtual Attempt run(const JobRecord& job, const std::filesystem::path& dir, bool resume,
                      ExecutionEvents& events, sph::RunControl& control) = 0;
  // `job` was left running by an earlier daemon and ends (cancelled) before run() picks it up
  // again: stops whatever may still run it elsewhere (a batch job). Never throws.
  virtual void abandon(const JobRecord& /*job*/, const std::filesystem::path& /*dir*/) {}
};

}  // namespace sph::server
