// What the network shell counts for server.metrics: totals kept in atomics (sessions add to
// them on the io thread, handlers read them), and a once-a-second sample of the number of
// events the jobs published, from which the rate over the last 10 s is taken.
#pragma once

#include <atomic>
#include <chrono>
#include <cstdint>
#include <deque>
#include <mutex>
#include <utility>

namespace sph::server {

class Metrics {
 public:
  using Clock = std::chrono::steady_clock;

  std::atomic<std::uint64_t> bytes_sent{0};
  std::atomic<std::uint64_t> events_sent{0};  // job.event notifications written to sockets
  std::atomic<std::uint64_t> accepted{0};     // connections
  std::atomic<std::uint64_t> refused{0};      // at the connection cap, or while stopping
  std::atomic<std::uint64_t> evicted{0};      // unauthenticated, closed for a newer one
  std::atomic<std::uint64_t> hello_timeouts{0};

  // Records the jobs' published event count at `now` (the server calls it every second).
  void sample_events(std::uint64_t published, Clock::time_point now);
  // Events published per second over the last 10 s (or since the first sample).
  double events_per_second() const;

 private:
  mutable std::mutex mutex_;
  std::deque<std::pair<Clock::time_point, std::uint64_t>> samples_;
};

}  // namespace sph::server
