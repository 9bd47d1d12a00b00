// The request handlers: plain functions from one decoded request (and the session's state) to
// its reply, with no sockets. Errors are RpcErrors thrown below and turned into JSON-RPC error
// replies here; anything else becomes kInternalError. What a reply asks of the session beyond
// being sent (start or end a subscription, close) comes back beside it.
#pragma once

#include <spdlog/logger.h>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>

#include "sph/protocol/jsonrpc.hpp"
#include "sph/protocol/metrics_messages.hpp"
#include "sph/server/admission.hpp"
#include "sph/server/config.hpp"
#include "sph/server/event_hub.hpp"
#include "sph/server/metrics.hpp"
#include "sph/server/scheduler.hpp"
#include "sph/server/store.hpp"

namespace sph::server {

inline constexpr int kMaxFailedHellos = 5;

// What the handlers may use; owned by the Server.
struct Service {
  const ServerConfig& config;
  Store& store;
  EventHub& hub;
  Scheduler& scheduler;
  std::string token;
  std::filesystem::path jobs_dir;
  std::chrono::steady_clock::time_point started;
  std::function<std::size_t()> connections;
  const std::atomic<bool>& stopping;
  spdlog::logger& log;
  const Metrics& metrics;
  // Open connections by state; the counters of `metrics` are filled in by server.metrics.
  std::function<protocol::ServerMetrics::Connections()> connection_states;
  JobLimits limits;  // resolved (no zeros)
  // Runs work off the network thread (job.submit's validation); empty: run it in place.
  std::function<void(std::function<void()>)> offload;
};

// Per connection, kept by its session.
struct SessionState {
  bool authenticated = false;
  int failed_hellos = 0;
  std::size_t subscriptions = 0;
};

struct Handled {
  std::optional<protocol::Response> reply;  // none for a notification
  struct Subscribe {
    std::int64_t job_id;
    std::int64_t after_seq;
  };
  std::optional<Subscribe> subscribe;
  std::optional<std::int64_t> unsubscribe;
  bool close = false;  // after the reply is sent
  // Work to run off the network thread (Service::offload) instead of `reply`: it returns the
  // reply, which the session sends when it is done.
  std::function<std::optional<protocol::Response>()> deferred;
};

Handled handle_request(Service& service, SessionState& session, const protocol::Request& request);

}  // namespace sph::server
