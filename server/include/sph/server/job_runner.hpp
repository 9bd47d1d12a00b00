// Runs one job through its executor on the calling (worker) thread, attempt after attempt, and
// records what the run produces (samples, progress, snapshots, checkpoints, the final state) in
// the store, publishing each event once it is stored. An attempt that crashes is resumed from
// the job's checkpoint, up to max_attempts in all; samples already recorded are not recorded
// again, so the job's event stream stays contiguous across attempts. No particle is built in
// the daemon: the executor's worker process does that.
#pragma once

#include <spdlog/logger.h>
#include <filesystem>
#include <memory>

#include "sph/observer.hpp"
#include "sph/server/event_hub.hpp"
#include "sph/server/executor.hpp"
#include "sph/server/store.hpp"

namespace sph::server {

struct JobEnvironment {
  Store& store;
  EventHub& hub;
  spdlog::logger& log;
  Executor& executor;
  std::filesystem::path jobs_dir;
  int max_attempts = 3;  // attempts of one job in this daemon's life, crashes included
};

std::filesystem::path job_dir(const std::filesystem::path& jobs_dir, std::int64_t id);

// Runs `job` (running in the store) until it ends or `control` stops it. With `resume`, the run
// continues from the job's checkpoint.h5 when it has one (else it starts over). A finished,
// failed or cancelled run is moved to its final state; a suspended one stays running, to be
// resumed at the next start. Never throws.
void run_job(const JobEnvironment& env, const JobRecord& job, sph::RunControl& control,
             bool resume);

}  // namespace sph::server
