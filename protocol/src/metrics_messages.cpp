#include "sph/protocol/metrics_messages.hpp"

#include "fields.hpp"

namespace sph::protocol {

using detail::result_fields;
using nlohmann::json;

ServerMetrics ServerMetrics::from_json(const json& j) {
  auto f = result_fields(j);
  ServerMetrics m;
  m.uptime_s = f.number("uptime_s");
  m.queue_length = f.integer("queue_length", 0);
  m.running_jobs = f.integer("running_jobs", 0);
  auto a = result_fields(f.object("attempts"), f.path_of("attempts"));
  m.attempts.total = a.integer("total", 0);
  m.attempts.resumed = a.integer("resumed", 0);
  auto c = result_fields(f.object("connections"), f.path_of("connections"));
  m.connections.unauthenticated = c.integer("unauthenticated", 0);
  m.connections.authenticated = c.integer("authenticated", 0);
  m.connections.subscribed = c.integer("subscribed", 0);
  m.connections.accepted = c.integer("accepted", 0);
  m.connections.refused = c.integer("refused", 0);
  m.connections.evicted = c.integer("evicted", 0);
  m.connections.hello_timeouts = c.integer("hello_timeouts", 0);
  auto e = result_fields(f.object("events"), f.path_of("events"));
  m.events.published = e.integer("published", 0);
  m.events.sent = e.integer("sent", 0);
  m.events.per_second = e.number("per_second");
  m.bytes_sent = f.integer("bytes_sent", 0);
  return m;
}

json to_json(const ServerMetrics& m) {
  const auto& c = m.connections;
  return {{"uptime_s", m.uptime_s},
          {"queue_length", m.queue_length},
          {"running_jobs", m.running_jobs},
          {"attempts", {{"total", m.attempts.total}, {"resumed", m.attempts.resumed}}},
          {"connections",
           {{"unauthenticated", c.unauthenticated},
            {"authenticated", c.authenticated},
            {"subscribed", c.subscribed},
            {"accepted", c.accepted},
            {"refused", c.refused},
            {"evicted", c.evicted},
            {"hello_timeouts", c.hello_timeouts}}},
          {"events",
           {{"published", m.events.published},
            {"sent", m.events.sent},
            {"per_second", m.events.per_second}}},
          {"bytes_sent", m.bytes_sent}};
}

}  // namespace sph::protocol
