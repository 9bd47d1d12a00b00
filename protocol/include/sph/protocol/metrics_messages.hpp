// server.metrics: the service's load in numbers (protocol/README.md), for monitoring.
#pragma once

#include <cstdint>
#include <nlohmann/json.hpp>

namespace sph::protocol {

struct ServerMetrics {
  double uptime_s = 0.0;
  std::int64_t queue_length = 0;  // jobs queued
  std::int64_t running_jobs = 0;
  struct Attempts {
    std::int64_t total = 0;    // runs started: one per job that started, one more per resume
    std::int64_t resumed = 0;  // of which resumes from a checkpoint
    bool operator==(const Attempts&) const = default;
  } attempts;
  struct Connections {
    std::int64_t unauthenticated = 0;  // open, no successful hello yet
    std::int64_t authenticated = 0;    // past hello, without a subscription
    std::int64_t subscribed = 0;       // past hello, with one subscription or more
    std::int64_t accepted = 0;         // since start
    std::int64_t refused = 0;          // at --max-connections or while stopping
    std::int64_t evicted = 0;          // unauthenticated, closed to make room for a newer one
    std::int64_t hello_timeouts = 0;   // closed for no hello within --hello-timeout
    bool operator==(const Connections&) const = default;
  } connections;
  struct Events {
    std::int64_t published = 0;  // stored by the jobs since start
    std::int64_t sent = 0;       // job.event notifications sent to subscribers
    double per_second = 0.0;     // published, over the last 10 s
    bool operator==(const Events&) const = default;
  } events;
  std::int64_t bytes_sent = 0;  // to every client since start
  static ServerMetrics from_json(const nlohmann::json& j);
  bool operator==(const ServerMetrics&) const = default;
};
nlohmann::json to_json(const ServerMetrics& m);

}  // namespace sph::protocol
