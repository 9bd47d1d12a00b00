// Runs each attempt as a Slurm batch job (sphd --executor slurm). The job's folder, on a file
// system that the compute nodes share with sphd, is the transport both ways; the executor's own
// files are in its hidden .slurm/ (not results, so result.list is the local executor's):
//   job.sh          the batch script (sph-worker with the job's folder), submitted with
//                   `sbatch --parsable --requeue`, named after the job id, with its CPUs, memory
//                   (the admission estimate) and time limit;
//   events.ndjson   the worker's stdout, appended to by every attempt (a requeued batch job
//                   too), each attempt's lines after a slurm.attempt mark and followed by a
//                   slurm.exit mark; sphd follows it as the local executor reads the pipe
//                   (the worker's stderr goes to worker.log, Slurm's output to slurm-ID.out);
//   slurm.json      the Slurm job sphd follows, where its lines begin in events.ndjson and how
//                   far they are recorded in the store: after a restart sphd re-attaches to that
//                   batch job (or to one named after the job in the same folder, if sphd died
//                   between sbatch and writing the file) instead of submitting a second one.
// States come from squeue (one call per poll for every job of this user), then scontrol show job,
// then sacct. job.cancel is scancel. A batch job that Slurm cancels, fails, times out, preempts or
// requeues is logged with Slurm's reason; its end becomes the job's (a preempted or node-failed job
// resumes from its checkpoint in a new batch job, as a crash does locally). Stopping sphd leaves
// the batch jobs running.
#pragma once

#include <spdlog/logger.h>
#include <chrono>
#include <cstdint>
#include <filesystem>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <vector>

#include "sph/server/executor.hpp"

namespace sph::server {

struct SlurmExecutorOptions {
  std::filesystem::path worker;  // sph-worker, at the same path on the compute nodes
  int cpus = 1;                  // --cpus-per-task, the run's OpenMP threads
  double checkpoint_interval_s = 60.0;
  double time_limit_s = 0.0;  // --time (rounded up to minutes); 0: the partition's
  std::string partition, account;
  std::vector<std::string> extra;  // more sbatch arguments
  double poll_interval_s = 1.0;    // squeue at most this often
};

// What Slurm says of one batch job.
struct SlurmJob {
  std::string id;
  std::string state;   // PENDING, RUNNING, COMPLETING, COMPLETED, CANCELLED, FAILED, ...
  std::string reason;  // Slurm's reason, "None" when it gives none
  std::string name;
  std::string work_dir;
  std::string exit_code;  // "0:0" (status:signal), when known
};

class SlurmExecutor : public Executor {
 public:
  SlurmExecutor(SlurmExecutorOptions options, spdlog::logger& log);
  Attempt run(const JobRecord& job, const std::filesystem::path& dir, bool resume,
              ExecutionEvents& events, sph::RunControl& control) override;
  // scancel of the batch job that slurm.json names.
  void abandon(const JobRecord& job, const std::filesystem::path& dir) override;

 private:
  // The batch jobs in squeue (of this user), at most poll_interval_s old and listed after
  // `not_before`; nullopt: squeue failed.
  std::optional<std::vector<SlurmJob>> queue(std::chrono::steady_clock::time_point not_before = {});
  // A batch job that left squeue: scontrol show job, else sacct; nullopt when neither knows it.
  std::optional<SlurmJob> finished_job(const std::string& id);
  // Submits an attempt; the batch job's id. Throws std::runtime_error.
  std::string submit(const JobRecord& job, const std::filesystem::path& dir, bool resume);

  SlurmExecutorOptions options_;
  spdlog::logger& log_;
  std::mutex mutex_;
  std::chrono::steady_clock::time_point polled_;
  std::optional<std::vector<SlurmJob>> queue_;
  std::set<std::string> ended_;  // batch jobs whose end this daemon has taken
};

// Parses `squeue -h -o '%i|%T|%r|%j|%Z'` lines.
std::vector<SlurmJob> parse_squeue(const std::string& out);
// Parses one `scontrol show job -o` record; nullopt without a JobId.
std::optional<SlurmJob> parse_scontrol(const std::string& out);

}  // namespace sph::server
