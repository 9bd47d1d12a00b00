#include "sph/server/scheduler.hpp"

#include <algorithm>
#include <chrono>

#include "sph/server/job_id.hpp"
#include "sph/server/job_runner.hpp"

namespace sph::server {

using protocol::JobState;

Scheduler::Scheduler(Store& store, EventHub& hub, Executor& executor, SchedulerOptions options,
                     std::shared_ptr<spdlog::logger> log)
    : store_(store),
      hub_(hub),
      executor_(executor),
      options_(std::move(options)),
      log_(std::move(log)) {}

Scheduler::~Scheduler() {
  stop();
}

void Scheduler::start() {
  std::lock_guard lock(mutex_);
  if (!threads_.empty() || stopping_) return;
  auto left = store_.jobs(JobState::kRunning);
  std::stable_sort(left.begin(), left.end(),
                   [](const JobRecord& a, const JobRecord& b) { return a.priority > b.priority; });
  for (const auto& j : left) orphans_.push_back(j.id);
  if (!orphans_.empty())
    log_->info("{} job(s) were running when sphd stopped; resuming them", orphans_.size());
  for (int i = 0; i < std::max(1, options_.workers); ++i) threads_.emplace_back([this] { work(); });
}

void Scheduler::wake() {
  std::lock_guard lock(mutex_);
  wake_.notify_one();
}

std::optional<Scheduler::Claim> Scheduler::claim_locked() {
  while (!orphans_.empty()) {
    const std::int64_t id = orphans_.front();
    orphans_.erase(orphans_.begin());
    auto job = store_.job(id);
    if (!job || job->state != JobState::kRunning) continue;
    if (job->cancel_requested) {
      executor_.abandon(*job, job_dir(options_.jobs_dir, id));
      if (auto e = store_.transition(
              id, {JobState::kRunning},
              {JobState::kCancelled, job->progress ? job->progress->t : 0.0, {}, {}, {}},
              now_ms())) {
        hub_.publish(*e);
        log_->info("{}: cancelled (asked before sphd stopped)", format_job_id(id));
      }
      continue;
    }
    return Claim{std::move(*job), true};
  }
  auto claimed = store_.claim_next(now_ms());
  if (!claimed) return std::nullopt;
  hub_.publish(claimed->event);
  return Claim{std::move(claimed->job), false};
}

void Scheduler::work() {
  std::unique_lock lock(mutex_);
  while (!stopping_) {
    std::optional<Claim> claim;
    bool store_failed = false;
    try {
      claim = claim_locked();
    } catch (const std::exception& e) {
      log_->error("cannot claim a job: {}", e.what());
      store_failed = true;
    }
    if (!claim) {
      // After a store error nobody will wake this worker for the jobs already queued: retry.
      if (store_failed)
        wake_.wait_for(lock, std::chrono::seconds(1));
      else
        wake_.wait(lock);
      continue;
    }
    sph::RunControl control;
    active_[claim->job.id] = &control;
    lock.unlock();
    const JobEnvironment env{
        store_, hub_, *log_, executor_, options_.jobs_dir, options_.max_attempts};
    try {
      run_job(env, claim->job, control, claim->resume);
    } catch (const std::exception& e) {
      // run_job() records its own failures; this is the last line before std::terminate.
      log_->error("{}: {}", format_job_id(claim->job.id), e.what());
    }
    lock.lock();
    active_.erase(claim->job.id);
  }
}

std::optional<protocol::JobStateResult> Scheduler::cancel(std::int64_t id) {
  std::lock_guard lock(mutex_);
  const std::string name = format_job_id(id);
  auto job = store_.job(id);
  if (!job) return std::nullopt;
  // A job whose final state is stored may still be in active_ while its worker winds down.
  if (protocol::is_final(job->state))
    return protocol::JobStateResult{name, job->state, job->cancel_requested, false};
  if (const auto it = active_.find(id); it != active_.end()) {
    it->second->cancel = true;
    store_.request_cancel(id);
    log_->info("{}: cancel requested", name);
    return protocol::JobStateResult{name, JobState::kRunning, true, false};
  }
  const bool orphan = std::find(orphans_.begin(), orphans_.end(), id) != orphans_.end();
  if (job->state == JobState::kQueued || (job->state == JobState::kRunning && orphan)) {
    std::erase(orphans_, id);
    if (orphan) executor_.abandon(*job, job_dir(options_.jobs_dir, id));
    const double t = job->progress ? job->progress->t : 0.0;
    if (auto e =
            store_.transition(id, {job->state}, {JobState::kCancelled, t, {}, {}, {}}, now_ms())) {
      hub_.publish(*e);
      log_->info("{}: cancelled", name);
      return protocol::JobStateResult{name, JobState::kCancelled, true, false};
    }
    job = store_.job(id);
  }
  return protocol::JobStateResult{name, job->state, job->cancel_requested, false};
}

void Scheduler::request_stop() {
  std::lock_guard lock(mutex_);
  stopping_ = true;
  for (auto& [id, control] : active_) control->suspend = true;
  wake_.notify_all();
}

void Scheduler::stop() {
  request_stop();
  std::vector<std::thread> threads;
  {
    std::lock_guard lock(mutex_);
    threads.swap(threads_);
  }
  for (auto& t : threads) t.join();
}

std::vector<std::int64_t> Scheduler::running_jobs() const {
  std::lock_guard lock(mutex_);
  std::vector<std::int64_t> ids;
  for (const auto& [id, control] : active_) ids.push_back(id);
  return ids;
}

}  // namespace sph::server
