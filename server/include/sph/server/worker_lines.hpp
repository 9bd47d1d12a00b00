// Reads what a worker process says (worker_protocol.hpp), one line at a time, into a job's
// ExecutionEvents, and keeps what the attempt's end needs: the time reached, the last progress,
// the worker.finished or worker.failed line. Shared by the executors: the local one reads the
// lines from the child's stdout, the Slurm one from the event log in the job's folder.
#pragma once

#include <spdlog/logger.h>
#include <unistd.h>

#include <cerrno>
#include <cstddef>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "sph/protocol/jsonrpc.hpp"
#include "sph/server/executor.hpp"

namespace sph::server {

class WorkerLines {
 public:
  WorkerLines(std::string job, ExecutionEvents& events, spdlog::logger& log, double t0)
      : t(t0), job_(std::move(job)), events_(events), log_(log) {}

  // One line (without its newline). With `record` false the line only updates the state below
  // (its events were recorded before). A notification that is not the worker's own (another
  // transport's, such as the Slurm executor's attempt marks) is returned to the caller. After
  // a store error the lines are ignored: store_error says why.
  std::optional<protocol::Notification> line(std::string_view text, bool record = true);
  // A new attempt starts in the same stream: forget the last one's end.
  void new_attempt();
  // The attempt's end as its last line tells it (worker.finished, else worker.failed), with the
  // time reached and the last progress; nullopt before either line.
  std::optional<Attempt> reported_end() const;

  double t;
  std::optional<protocol::ProgressInfo> progress;
  std::optional<nlohmann::json> finished, failed;
  std::optional<std::string> store_error;  // the store cannot take what the run produces
  int starts = 0;                          // worker.started lines recorded

 private:
  std::string job_;
  ExecutionEvents& events_;
  spdlog::logger& log_;
};

// Lines as they come from a file descriptor (a pipe or a growing file); a partial last line
// waits for the rest.
class LineReader {
 public:
  // False at end of file (or a read error). At end of file a partial line is passed on only
  // when `flush_partial` (a pipe that closed; a file being appended to may grow yet).
  template <typename F>
  bool read(int fd, F&& on_line, bool flush_partial = true) {
    char buf[64 * 1024];
    const ssize_t n = ::read(fd, buf, sizeof buf);
    if (n < 0 && (errno == EINTR || errno == EAGAIN)) return true;
    if (n <= 0) {
      if (flush_partial) {
        if (!pending_.empty()) on_line(std::string_view(pending_));
        pending_.clear();
      }
      return false;
    }
    pending_.append(buf, static_cast<std::size_t>(n));
    std::size_t start = 0;
    for (std::size_t nl; (nl = pending_.find('\n', start)) != std::string::npos; start = nl + 1) {
      on_line(std::string_view(pending_).substr(start, nl - start));
    }
    pending_.erase(0, start);
    if (pending_.size() > kMaxLineBytes) pending_.clear();
    return true;
  }
  std::size_t pending_bytes() const { return pending_.size(); }

 private:
  static constexpr std::size_t kMaxLineBytes = std::size_t{64} << 20;
  std::string pending_;
};

}  // namespace sph::server
