// What a job's worker process (sph-worker) tells the daemon: one JSON-RPC 2.0 notification per
// line on its stdout. The job's samples and progress come in the protocol's own job.event form
// (an empty job_id and the worker's own seq: the daemon names and numbers them again when it
// stores them); what is not an event comes as worker.* notifications. Its log goes to stderr; its
// exit status says how it ended. The daemon stops it with SIGTERM (checkpoint and stop) or SIGKILL
// (cancel).
#pragma once

#include <string_view>

namespace sph::server::worker {

// {"particles", "resumed", "t", "step"}: the run is assembled (or restarted) and starts.
inline constexpr std::string_view kStarted = "worker.started";
// {"index", "t", "file"}: a snapshot was written and closed; file is relative to the job folder.
inline constexpr std::string_view kSnapshot = "worker.snapshot";
// {"t", "step"}: checkpoint.h5 now holds this state.
inline constexpr std::string_view kCheckpoint = "worker.checkpoint";
// {"outcome": "succeeded" | "suspended", "t", "step", "summary"?, "progress"?}: last line.
inline constexpr std::string_view kFinished = "worker.finished";
// {"error", "t"}: the run failed for a reason that a new attempt would meet again; last line.
inline constexpr std::string_view kFailed = "worker.failed";

inline constexpr int kExitOk = 0;
inline constexpr int kExitFailed = 1;  // worker.failed was sent: not retried
inline constexpr int kExitUsage = 2;   // a bad command line or case: not retried
inline constexpr int kExitMemory = 3;  // out of memory under its address-space limit

}  // namespace sph::server::worker
