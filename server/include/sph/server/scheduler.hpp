// The workers: N threads that hand jobs to the executor in priority, then submission, order.
// Jobs found running at start (the daemon died under them) are resumed first, from their
// checkpoints. stop() suspends the running jobs (each writes a checkpoint and stays running in
// the store) and joins the workers.
#pragma once

#include <spdlog/logger.h>
#include <condition_variable>
#include <cstdint>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <thread>
#include <vector>

#include "sph/observer.hpp"
#include "sph/protocol/job_messages.hpp"
#include "sph/server/event_hub.hpp"
#include "sph/server/executor.hpp"
#include "sph/server/store.hpp"

namespace sph::server {

struct SchedulerOptions {
  int workers = 1;
  int threads_per_job = 1;
  double checkpoint_interval_s = 60.0;
  int max_attempts = 3;
  std::filesystem::path jobs_dir;
};

class Scheduler {
 public:
  Scheduler(Store& store, EventHub& hub, Executor& executor, SchedulerOptions options,
            std::shared_ptr<spdlog::logger> log);
  Scheduler(const Scheduler&) = delete;
  Scheduler& operator=(const Scheduler&) = delete;
  ~Scheduler();

  // Adopts the jobs left running and starts the workers.
  void start();
  // A job was queued.
  void wake();
  // Cancels a queued job at once, a running one as soon as its executor stops it (it reports
  // running with cancel_requested until then). A job in a final state is left as it is. nullopt: no
  // such job.
  std::optional<protocol::JobStateResult> cancel(std::int64_t id);
  // No job is claimed from now on; running jobs are told to suspend. Returns at once.
  void request_stop();
  // request_stop(), then waits for the workers (each running job writes its checkpoint).
  // Idempotent.
  void stop();

  std::vector<std::int64_t> running_jobs() const;
  const SchedulerOptions& options() const { return options_; }

 private:
  struct Claim {
    JobRecord job;
    bool resume = false;
  };
  void work();
  std::optional<Claim> claim_locked();

  Store& store_;
  EventHub& hub_;
  Executor& executor_;
  SchedulerOptions options_;
  std::shared_ptr<spdlog::logger> log_;

  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  std::vector<std::int64_t> orphans_;  // running in the store, not yet picked up again
  std::map<std::int64_t, sph::RunControl*> active_;
  std::vector<std::thread> threads_;
};

}  // namespace sph::server
