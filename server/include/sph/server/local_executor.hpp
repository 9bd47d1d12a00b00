// Runs each attempt in a child process, sph-worker (worker_protocol.hpp), on this machine. The
// child gets its own process group, dies with the thread that started it (PR_SET_PDEATHSIG),
// and runs under an address-space limit (RLIMIT_AS); its stdout is read line by line as events,
// the last lines of its stderr are kept for the error of a crash. Cancel kills it at once
// (even while it builds its particles), suspend asks for a checkpoint (SIGTERM), and a run past
// its wall-time limit is killed and failed.
#pragma once

#include <spdlog/logger.h>
#include <cstdint>
#include <filesystem>

#include "sph/server/executor.hpp"

namespace sph::server {

struct LocalExecutorOptions {
  std::filesystem::path worker;  // the sph-worker executable
  int threads = 1;               // OpenMP threads of a run
  double checkpoint_interval_s = 60.0;
  std::uint64_t memory_limit_bytes = 0;  // RLIMIT_AS of the child; 0: none
  double time_limit_s = 0.0;             // wall time of one attempt; 0: none
  double suspend_grace_s = 30.0;         // after SIGTERM, SIGKILL after this long
};

class LocalExecutor : public Executor {
 public:
  LocalExecutor(LocalExecutorOptions options, spdlog::logger& log);
  Attempt run(const JobRecord& job, const std::filesystem::path& dir, bool resume,
              ExecutionEvents& events, sph::RunControl& control) override;

 private:
  LocalExecutorOptions options_;
  spdlog::logger& log_;
};

// sph-worker beside the running executable (/proc/self/exe), where CMake puts both.
std::filesystem::path default_worker_path();

}  // namespace sph::server
