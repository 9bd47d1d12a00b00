#include "sph/server/job_runner.hpp"

#include <fmt/format.h>

#include <optional>

#include "sph/case.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "sph/scene.hpp"
#include "sph/server/data_dir.hpp"
#include "sph/server/job_id.hpp"
#include "sph/sha256.hpp"
#include "sph/simulation.hpp"

namespace sph::server {
namespace {

using protocol::JobState;

protocol::SampleEvent to_sample_event(const sph::Sample& s) {
  protocol::SampleEvent e;
  e.step = s.step;
  e.diagnostics = sph::to_json(s.diagnostics);
  for (const auto& b : s.bodies) {
    e.bodies.push_back(protocol::BodyForces{b.body, b.cd, b.cl, b.cd_pressure, b.cd_viscous});
  }
  e.errors = s.errors;
  e.probes = s.probes;
  return e;
}

// Records what the run produces; called on the worker thread that runs the simulation.
class JobObserver : public sph::Observer {
 public:
  JobObserver(const JobEnvironment& env, std::int64_t id, std::filesystem::path dir)
      : env_(env), id_(id), dir_(std::move(dir)) {}

  void on_sample(const sph::Sample& s) override {
    last_t_ = s.t;
    const auto e = env_.store.add_sample(id_, s.t, to_sample_event(s));
    if (!e)
      env_.log.debug("{}: sample at t = {} was recorded before the restart", format_job_id(id_),
                     s.t);
    publish(e);
  }

  void on_progress(const sph::Progress& p) override {
    last_t_ = p.t;
    progress_ = protocol::ProgressInfo{p.t, p.end_time, p.step, p.dt, p.wall_s, p.eta_s};
    publish(env_.store.add_progress(id_, *progress_));
  }

  void on_snapshot(const sph::SnapshotInfo& s) override {
    // The solver has closed and renamed the file: hash it here, off the network thread.
    const auto bytes = static_cast<std::int64_t>(std::filesystem::file_size(s.path));
    SnapshotRow row{{s.index, s.t, bytes, sha256_file(s.path)},
                    std::filesystem::relative(s.path, dir_).string()};
    publish(env_.store.add_snapshot(id_, row));
  }

  void on_checkpoint(const sph::CheckpointInfo& c) override {
    env_.store.set_checkpoint(id_, protocol::CheckpointMark{c.t, c.step});
    env_.log.debug("{}: checkpoint at t = {}, step {}", format_job_id(id_), c.t, c.step);
  }

  void on_finished(const nlohmann::json& summary) override { summary_ = summary; }

  double last_t() const { return last_t_; }
  const std::optional<nlohmann::json>& summary() const { return summary_; }
  const std::optional<protocol::ProgressInfo>& progress() const { return progress_; }

 private:
  void publish(const std::optional<StoredEvent>& e) {
    if (e) env_.hub.publish(*e);
  }

  const JobEnvironment& env_;
  std::int64_t id_;
  std::filesystem::path dir_;
  double last_t_ = 0.0;
  std::optional<nlohmann::json> summary_;
  std::optional<protocol::ProgressInfo> progress_;
};

void finish(const JobEnvironment& env, std::int64_t id, Store::Transition to) {
  const std::string job = format_job_id(id);
  try {
    const auto e = env.store.transition(id, {JobState::kRunning}, to, now_ms());
    if (!e) {
      env.log.warn("{}: was no longer running when it ended as {}", job,
                   protocol::to_string(to.to));
      return;
    }
    env.hub.publish(*e);
  } catch (const std::exception& ex) {
    // The store cannot record it: the job stays running and is resumed at the next start.
    env.log.error("{}: cannot record its end ({}): {}", job, protocol::to_string(to.to), ex.what());
    return;
  }
  if (to.error) {
    env.log.info("{}: {}: {}", job, protocol::to_string(to.to), *to.error);
  } else {
    env.log.info("{}: {} at t = {}", job, protocol::to_string(to.to), to.t);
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
  sph::RunOptions options;
  options.out_dir = dir;
  options.threads = env.threads;
  options.checkpoint_every_wall_s = env.checkpoint_interval_s;

  std::optional<sph::Simulation> sim;
  try {
    std::filesystem::create_directories(dir);
    if (!std::filesystem::exists(dir / "case.json")) {
      write_file_atomically(dir / "case.json", job.case_json.dump(2) + "\n");
    }
    const auto checkpoint = dir / "checkpoint.h5";
    if (resume && std::filesystem::exists(checkpoint)) {
      try {
        sim.emplace(sph::restart(checkpoint, options));
        env.store.add_resume(job.id);
        env.log.info("{}: running, resumed from its checkpoint at t = {}, step {}", name,
                     sim->time(), sim->steps());
      } catch (const std::exception& e) {
        env.log.warn("{}: cannot resume from {} ({}); starting it over", name, checkpoint.string(),
                     e.what());
      }
    }
    if (!sim) {
      sim.emplace(sph::assemble(sph::make_scene(sph::Case::from_json(job.case_json)), options));
      env.log.info("{}: running{}, {} particles, {} threads", name, resume ? " (started over)" : "",
                   sim->rows(), env.threads);
    }
  } catch (const std::exception& e) {
    finish(env, job.id, {JobState::kFailed, 0.0, std::string("cannot start: ") + e.what(), {}, {}});
    return;
  }

  JobObserver observer(env, job.id, dir);
  sph::RunOutcome outcome{};
  try {
    outcome = sim->run(observer, control);
  } catch (const std::exception& e) {
    finish(env, job.id, {JobState::kFailed, observer.last_t(), e.what(), {}, {}});
    return;
  }
  std::optional<protocol::ProgressInfo> last = observer.progress();
  if (last) {
    last->t = sim->time();
    last->step = sim->steps();
    last->eta_s = 0.0;
  }
  switch (outcome) {
    case sph::RunOutcome::kFinished:
      finish(env, job.id,
             {JobState::kSucceeded, sim->time(), std::nullopt, observer.summary(), last});
      break;
    case sph::RunOutcome::kCancelled:
      finish(env, job.id,
             {JobState::kCancelled, sim->time(), std::nullopt, std::nullopt, std::nullopt});
      break;
    case sph::RunOutcome::kSuspended:
      env.log.info("{}: suspended at t = {}, step {} (checkpointed; resumes at the next start)",
                   name, sim->time(), sim->steps());
      break;
  }
}

}  // namespace sph::server
