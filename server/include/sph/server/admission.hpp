// Admission limits of job.submit: what a case will cost (particles, memory, samples, snapshot
// bytes), estimated from the case alone before anything is built, and the limits it must stay
// under. A case over a limit is refused with kOverLimit, naming the limit, the estimate and the
// JSON Pointer of the member that sets it (data.path: "/dx", "/output/every", ...). The memory
// limit is also the address-space limit of the job's worker process at run time.
#pragma once

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>

#include "sph/case.hpp"

namespace sph::server {

struct JobLimits {
  double max_particles = 0;            // 0: what max_memory_bytes holds
  std::uint64_t max_memory_bytes = 0;  // 0: half the machine's memory (or its cgroup's)
  double max_samples = 1e6;            // samples (rows of the store) of one job
  std::size_t max_polygon_vertices = 100000;
  std::size_t max_case_bytes = std::size_t{4} << 20;  // the case as compact JSON
};

struct JobEstimate {
  double particles = 0;       // fluid, ghosts and buffers
  double memory_bytes = 0;    // peak of the worker process
  double samples = 0;         // output intervals to the end time
  double snapshots = 0;       // snapshot files
  double snapshot_bytes = 0;  // all snapshot files together
};

// Bytes the worker takes before its first particle, and per particle (measured on
// Taylor–Green and cylinder runs, with a margin).
inline constexpr double kBaseMemoryBytes = 256.0 * 1024 * 1024;
inline constexpr double kBytesPerParticle = 2048.0;
inline constexpr double kSnapshotBytesPerParticle = 128.0;

JobEstimate estimate_job(const sph::Case& c);

// The limits with every 0 replaced by its default from this machine.
JobLimits resolve_limits(JobLimits limits);

// The checks that need only the JSON (case size, polygon vertices): run before the case is
// validated, so that a huge case costs no validation. Throws RpcError kOverLimit.
void check_case_size(const nlohmann::json& case_json, const JobLimits& limits);
// Throws RpcError kOverLimit when the estimate passes a limit, or when the snapshots would not
// fit in the free space of `jobs_dir`'s file system.
void check_estimate(const JobEstimate& e, const JobLimits& limits,
                    const std::filesystem::path& jobs_dir);

// The machine's memory, or its cgroup's memory.max when lower.
std::uint64_t machine_memory_bytes();

}  // namespace sph::server
