#include "sph/server/job_runner.hpp"

#include <fmt/format.h>

#include <chrono>
#include <optional>
#include <thread>

#include "sph/protocol/jsonrpc.hpp"
#include "sph/server/data_dir.hpp"
#include "sph/server/job_id.hpp"
#include "sph/sha256.hpp"
#include "sph/simulation.hpp"

namespace sph::server {
namespace {

using protocol::JobState;

// Records what an attempt produces; called on the worker thread that runs it.
class JobRecorder : public ExecutionEvents {
 public:
  JobRecorder(const JobEnvironment& env, std::int64_t id, std::filesystem::path dir)
      : env_(env), id_(id), dir_(std::move(dir)) {}

  void on_started(std::int64_t particles, bool resumed, double t) override {
    const std::string name = format_job_id(id_);
    if (resumed) {
      env_.store.add_resume(id_);
      env_.log.info("{}: running, resumed from its checkpoint at t = {} ({} particles)", name, t,
                    particles);
    } else {
      env_.log.info("{}: running, {} particles", name, particles);
    }
  }

  void on_sample(double t, const protocol::SampleEvent& s) override {
    const auto e = env_.store.add_sample(id_, t, s);
    if (!e) env_.log.debug("{}: sample at t = {} was recorded before", format_job_id(id_), t);
    publish(e);
  }

  void on_progress(const protocol::ProgressInfo& p) override {
    publish(env_.store.add_progress(id_, p));
  }

  void on_snapshot(std::int64_t index, double t, const std::string& file) override {
    // The worker has closed and renamed the file: hash it here, off the network thread.
    const auto path = dir_ / file;
    const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(path));
    publish(env_.store.add_snapshot(id_, SnapshotRow{{index, t, bytes, sha256_file(path)}, file}));
  }

  void on_checkpoint(const protocol::CheckpointMark& mark) override {
    env_.store.set_checkpoint(id_, mark);
    env_.log.debug("{}: checkpoint at t = {}, step {}", format_job_id(id_), mark.t, mark.step);
  }

 private:
  void publish(const std::optional<StoredEvent>& e) {
    if (e) env_.hub.publish(*e);
  }

  const JobEnvironment& env_;
  std::int64_t id_;
  std::filesystem::path dir_;
};

// Stores the job's final state. When the store cannot take it (a full disk), tries again each
// second rather than leave a running job with no worker, until the daemon stops (then the job
// is resumed at the next start).
void finish(const JobEnvironment& env, std::int64_t id, const Store::Transition& to,
            const sph::RunControl& control) {
  const std::string job = format_job_id(id);
  for (bool logged = false;; logged = true) {
    try {
      const auto e = env.store.transition(id, {JobState::kRunning}, to, now_ms());
      if (!e) {
        env.log.warn("{}: was no longer running when it ended as {}", job,
                     protocol::to_string(to.to));
        return;
      }
      env.hub.publish(*e);
      break;
    } catch (const std::exception& ex) {
      if (!logged) {
        env.log.error("{}: cannot record its end ({}): {}; trying again each second", job,
                      protocol::to_string(to.to), ex.what());
      }
      if (control.suspend.load()) return;
      std::this_thread::sleep_for(std::chrono::seconds(1));
    }
  }
  if (to.error) {
    env.log.info("{}: {}: {}", job, protocol::to_string(to.to), *to.error);
  } else {
    env.log.info("{}: {} at t = {}", job, protocol::to_string(to.to), to.t);
  }
}

// What a killed or failed worker left half written.
void remove_temp_files(const std::filesystem::path& dir) {
  std::error_code ec;
  for (const auto& entry : std::filesystem::directory_iterator(dir, ec)) {
    if (entry.path().extension() == ".tmp") std::filesystem::remove(entry.path(), ec);
  }
}

}  // namespace

std::filesystem::path job_dir(const std::filesystem::path& jobs_dir, std::int64_t id) {
  return jobs_dir / format_job_id(id);
}

void run_job(const JobEnvironment& env, const JobRecord& job, sph::RunControl& control,
             bool resume) {
  const std::string name = format_job_id(job.id);
  const auto dir = job_dir(env.jobs_dir, job.id);
  try {
    std::filesystem::create_directories(dir);
    if (!std::filesystem::exists(dir / "case.json")) {
      write_file_atomically(dir / "case.json", job.case_json.dump(2) + "\n");
    }
  } catch (const std::exception& e) {
    remove_temp_files(dir);
    finish(env, job.id, {JobState::kFailed, 0.0, std::string("cannot start: ") + e.what(), {}, {}},
           control);
    return;
  }

  JobRecorder recorder(env, job.id, dir);
  JobRecord current = job;
  const int attempts = std::max(1, env.max_attempts);
  for (int attempt = 1;; ++attempt) {
    const Attempt a = env.executor.run(current, dir, resume, recorder, control);
    remove_temp_files(dir);
    switch (a.end) {
      case Attempt::End::kSucceeded:
        finish(env, job.id, {JobState::kSucceeded, a.t, std::nullopt, a.summary, a.progress},
               control);
        return;
      case Attempt::End::kCancelled:  // an error says who cancelled it, when not job.cancel
        finish(env, job.id, {JobState::kCancelled, a.t, a.error, std::nullopt, std::nullopt},
               control);
        return;
      case Attempt::End::kSuspended:
        env.log.info("{}: suspended at t = {} (resumes from its checkpoint at the next start)",
                     name, a.t);
        return;
      case Attempt::End::kFailed:
        finish(env, job.id, {JobState::kFailed, a.t, a.error, std::nullopt, std::nullopt}, control);
        return;
      case Attempt::End::kCrashed:
        break;
    }
    if (control.cancel.load()) {
      finish(env, job.id, {JobState::kCancelled, a.t, std::nullopt, std::nullopt, std::nullopt},
             control);
      return;
    }
    if (control.suspend.load()) return;  // resumed at the next start
    if (attempt >= attempts) {
      finish(env, job.id,
             {JobState::kFailed, a.t,
              fmt::format("{} attempt(s) crashed; the last: {}", attempt, a.error.value_or("")),
              std::nullopt, std::nullopt},
             control);
      return;
    }
    env.log.warn("{}: attempt {} of {} crashed: {}; resuming it from its checkpoint", name, attempt,
                 attempts, a.error.value_or(""));
    resume = true;
    try {
      if (auto r = env.store.job(job.id)) current = std::move(*r);
    } catch (const std::exception&) {
      // The record only seeds the next attempt's last known time.
    }
  }
}

}  // namespace sph::server
