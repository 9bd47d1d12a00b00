#include "sph/server/handlers.hpp"

#include <openssl/crypto.h>

#include <map>

#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/protocol/event_messages.hpp"
#include "sph/protocol/job_messages.hpp"
#include "sph/protocol/methods.hpp"
#include "sph/protocol/result_messages.hpp"
#include "sph/protocol/session_messages.hpp"
#include "sph/protocol/snapshot_messages.hpp"
#include "sph/protocol/version.hpp"
#include "sph/scene.hpp"
#include "sph/server/data_dir.hpp"
#include "sph/server/job_id.hpp"
#include "sph/server/job_runner.hpp"
#include "sph/server/results.hpp"
#include "sph/server/version.hpp"

namespace sph::server {
namespace {

using nlohmann::json;
using protocol::ErrorCode;
using protocol::JobState;
using protocol::RpcError;

bool same_token(const std::string& a, const std::string& b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

// The row id of an existing job; kJobNotFound or kGone otherwise.
std::int64_t existing_job(Service& s, const std::string& job_id) {
  const auto id = parse_job_id(job_id);
  if (id && s.store.job(*id)) return *id;
  if (id && s.store.was_issued(*id)) {
    throw RpcError(ErrorCode::kGone, "job " + job_id + " was deleted", {{"job_id", job_id}});
  }
  throw RpcError(ErrorCode::kJobNotFound, "no job " + job_id, {{"job_id", job_id}});
}

json hello(Service& s, SessionState& session, const json& params, Handled& out) {
  const auto p = protocol::HelloParams::from_json(params);
  if (p.protocol != protocol::kProtocolVersion) {
    throw RpcError(ErrorCode::kUnsupportedProtocol,
                   "protocol " + std::to_string(p.protocol) + " is not supported",
                   {{"supported", {protocol::kProtocolVersion}}});
  }
  if (!same_token(p.token, s.token)) {
    session.authenticated = false;
    if (++session.failed_hellos >= kMaxFailedHellos) out.close = true;
    throw RpcError(ErrorCode::kUnauthorized, "wrong token");
  }
  session.authenticated = true;
  return to_json(protocol::HelloResult{"sphd", kServerVersion, protocol::kProtocolVersion});
}

json server_status(Service& s) {
  protocol::ServerStatus st;
  st.server = "sphd";
  st.version = kServerVersion;
  st.protocol = protocol::kProtocolVersion;
  st.uptime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s.started).count();
  st.workers = s.scheduler.options().workers;
  st.threads_per_job = s.scheduler.options().threads_per_job;
  st.queue_length = s.store.count(JobState::kQueued);
  for (const auto id : s.scheduler.running_jobs()) st.running_jobs.push_back(format_job_id(id));
  st.connections = static_cast<std::int64_t>(s.connections());
  return to_json(st);
}

json server_metrics(Service& s) {
  protocol::ServerMetrics m;
  m.uptime_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - s.started).count();
  m.queue_length = s.store.count(JobState::kQueued);
  m.running_jobs = static_cast<std::int64_t>(s.scheduler.running_jobs().size());
  for (const auto& job : s.store.jobs()) {
    if (!job.started_ms) continue;
    m.attempts.total += 1 + job.resumes;
    m.attempts.resumed += job.resumes;
  }
  m.connections = s.connection_states();
  const Metrics& c = s.metrics;
  m.connections.accepted = static_cast<std::int64_t>(c.accepted.load());
  m.connections.refused = static_cast<std::int64_t>(c.refused.load());
  m.connections.evicted = static_cast<std::int64_t>(c.evicted.load());
  m.connections.hello_timeouts = static_cast<std::int64_t>(c.hello_timeouts.load());
  m.events.published = static_cast<std::int64_t>(s.hub.published());
  m.events.sent = static_cast<std::int64_t>(c.events_sent.load());
  m.events.per_second = c.events_per_second();
  m.bytes_sent = static_cast<std::int64_t>(c.bytes_sent.load());
  return to_json(m);
}

// The job first submitted with `key`, if any (for a retried submit whose case is now refused).
std::optional<JobRecord> job_of_key(Service& s, const std::string& key) {
  for (auto& job : s.store.jobs()) {
    if (job.idempotency_key == key) return std::move(job);
  }
  return std::nullopt;
}

json submit(Service& s, const json& params) {
  const auto p = protocol::SubmitParams::from_json(params);
  if (s.stopping.load()) throw RpcError(ErrorCode::kBusy, "the server is stopping");
  std::string name;
  check_case_size(p.case_json, s.limits);
  try {
    const sph::Case c = sph::Case::from_json(p.case_json);
    sph::make_scene(c);
    name = c.name;
    check_estimate(estimate_job(c), s.limits, s.jobs_dir);
  } catch (const std::exception& e) {
    // The key decides before the case does: a key already used names its job, whatever
    // case comes with it (a retry must not fail because the case file changed meanwhile).
    if (p.idempotency_key) {
      if (const auto job = job_of_key(s, *p.idempotency_key)) {
        return to_json(protocol::SubmitResult{format_job_id(job->id), false});
      }
    }
    if (dynamic_cast<const RpcError*>(&e)) throw;  // over a limit (admission.hpp)
    if (const auto* c = dynamic_cast<const sph::CaseError*>(&e)) {
      throw RpcError(ErrorCode::kInvalidCase, c->what(), {{"path", c->path()}});
    }
    throw RpcError(ErrorCode::kInvalidCase, std::string("/: ") + e.what(), {{"path", "/"}});
  }
  auto r = s.store.submit(p.case_json, name, p.priority, p.idempotency_key,
                          s.config.max_queued_jobs, now_ms());
  const std::string job_id = format_job_id(r.job.id);
  if (r.created) {
    s.hub.publish(*r.event);
    // The job is committed; its folder holds the case for whoever looks there.
    try {
      const auto dir = job_dir(s.jobs_dir, r.job.id);
      std::filesystem::create_directories(dir);
      write_file_atomically(dir / "case.json", p.case_json.dump(2) + "\n");
    } catch (const std::exception& e) {
      s.log.warn("{}: cannot write its case.json yet ({}); its worker will", job_id, e.what());
    }
    s.log.info("{}: queued ({}, priority {})", job_id, name, p.priority);
    s.scheduler.wake();
  }
  return to_json(protocol::SubmitResult{job_id, r.created});
}

json job_get(Service& s, const json& params) {
  const auto p = protocol::JobIdParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  const auto job = s.store.job(id);
  if (!job) throw RpcError(ErrorCode::kGone, "job " + p.job_id + " was deleted");
  return to_json(to_job_info(*job, true));
}

json job_list(Service& s, const json& params) {
  const auto p = protocol::ListParams::from_json(params);
  protocol::ListResult r;
  for (const auto& job : s.store.jobs(p.state)) r.jobs.push_back(to_job_info(job, false));
  return to_json(r);
}

json job_cancel(Service& s, const json& params) {
  const auto p = protocol::JobIdParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  const auto r = s.scheduler.cancel(id);
  if (!r) throw RpcError(ErrorCode::kGone, "job " + p.job_id + " was deleted");
  return to_json(*r);
}

json job_delete(Service& s, const json& params) {
  const auto p = protocol::JobIdParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  const auto job = s.store.job(id);
  if (job && !protocol::is_final(job->state)) {
    throw RpcError(
        ErrorCode::kInvalidState,
        "job " + p.job_id + " is " + std::string(protocol::to_string(job->state)) +
            "; only a succeeded, failed or cancelled job can be deleted (cancel it first)",
        {{"state", protocol::to_string(job->state)}});
  }
  if (!job || !s.store.remove(id))
    throw RpcError(ErrorCode::kGone, "job " + p.job_id + " was deleted");
  // Its subscribers get a last, unstored event and their subscriptions end.
  protocol::JobEvent last{p.job_id, job->latest_seq + 1, job->progress ? job->progress->t : 0.0,
                          protocol::StateEvent{protocol::JobState::kDeleted, std::nullopt}};
  s.hub.publish(StoredEvent{
      id, last.seq, std::make_shared<const std::string>(event_line(to_json(last).dump())), true});
  std::error_code ec;
  std::filesystem::remove_all(job_dir(s.jobs_dir, id), ec);
  if (ec) s.log.warn("{}: deleted, but its folder stays: {}", p.job_id, ec.message());
  s.log.info("{}: deleted", p.job_id);
  return to_json(protocol::JobStateResult{p.job_id, job->state, job->cancel_requested, true});
}

json job_subscribe(Service& s, SessionState& session, const json& params, Handled& out) {
  const auto p = protocol::SubscribeParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  if (session.subscriptions >= s.config.max_subscriptions) {
    throw RpcError(
        ErrorCode::kTooLarge,
        "this connection already has " + std::to_string(session.subscriptions) + " subscriptions",
        {{"limit", s.config.max_subscriptions}, {"what", "subscriptions"}});
  }
  const auto job = s.store.job(id);
  if (!job) throw RpcError(ErrorCode::kGone, "job " + p.job_id + " was deleted");
  out.subscribe = Handled::Subscribe{id, p.after_seq};
  return to_json(protocol::SubscribeResult{job->latest_seq});
}

json job_unsubscribe(const json& params, Handled& out) {
  const auto p = protocol::JobIdParams::from_json(params);
  const auto id = parse_job_id(p.job_id);
  if (id) out.unsubscribe = *id;
  return {{"job_id", p.job_id}, {"subscribed", false}};
}

json snapshot_list(Service& s, const json& params) {
  const auto p = protocol::JobIdParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  const auto dir = job_dir(s.jobs_dir, id);
  protocol::SnapshotListResult r;
  for (const auto& row : s.store.snapshots(id)) {
    std::error_code ec;
    if (std::filesystem::is_regular_file(dir / row.file, ec)) r.snapshots.push_back(row.entry);
  }
  return to_json(r);
}

json snapshot_read(Service& s, const json& params) {
  const auto p = protocol::SnapshotReadParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  const auto row = s.store.snapshot(id, p.index);
  if (!row) {
    throw protocol::invalid_at(ErrorCode::kInvalidParams, "/index",
                               "job " + p.job_id + " has no snapshot " + std::to_string(p.index));
  }
  return to_json(read_chunk(job_dir(s.jobs_dir, id) / row->file, p.offset, p.length,
                            "snapshot " + std::to_string(p.index) + " of " + p.job_id));
}

json result_list(Service& s, const json& params) {
  const auto p = protocol::JobIdParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  return to_json(
      protocol::ResultListResult{list_results(job_dir(s.jobs_dir, id), s.store.snapshots(id))});
}

json result_read(Service& s, const json& params) {
  const auto p = protocol::ResultReadParams::from_json(params);
  const std::int64_t id = existing_job(s, p.job_id);
  const auto file = job_dir(s.jobs_dir, id) / p.path;
  std::error_code ec;
  if (!is_result_path(p.path) || !std::filesystem::is_regular_file(file, ec)) {
    throw protocol::invalid_at(
        ErrorCode::kInvalidParams, "/path",
        "job " + p.job_id + " has no result file \"" + p.path + "\" (result.list names them)");
  }
  return to_json(read_chunk(file, p.offset, p.length, p.path + " of " + p.job_id));
}

json dispatch(Service& s, SessionState& session, const protocol::Request& r, Handled& out) {
  namespace m = protocol::method;
  if (r.method == m::kHello) return hello(s, session, r.params, out);
  // Methods are looked up before authentication is checked, so an unknown method is reported
  // as such; its params are never read.
  using Handler = json (*)(Service&, SessionState&, const json&, Handled&);
  static const std::map<std::string_view, Handler> kMethods = {
      {m::kServerStatus,
       [](Service& sv, SessionState&, const json&, Handled&) { return server_status(sv); }},
      {m::kServerMetrics,
       [](Service& sv, SessionState&, const json&, Handled&) { return server_metrics(sv); }},
      {m::kJobSubmit,
       [](Service& sv, SessionState&, const json& p, Handled&) { return submit(sv, p); }},
      {m::kJobGet,
       [](Service& sv, SessionState&, const json& p, Handled&) { return job_get(sv, p); }},
      {m::kJobList,
       [](Service& sv, SessionState&, const json& p, Handled&) { return job_list(sv, p); }},
      {m::kJobCancel,
       [](Service& sv, SessionState&, const json& p, Handled&) { return job_cancel(sv, p); }},
      {m::kJobDelete,
       [](Service& sv, SessionState&, const json& p, Handled&) { return job_delete(sv, p); }},
      {m::kJobSubscribe, &job_subscribe},
      {m::kJobUnsubscribe,
       [](Service&, SessionState&, const json& p, Handled& o) { return job_unsubscribe(p, o); }},
      {m::kSnapshotList,
       [](Service& sv, SessionState&, const json& p, Handled&) { return snapshot_list(sv, p); }},
      {m::kSnapshotRead,
       [](Service& sv, SessionState&, const json& p, Handled&) { return snapshot_read(sv, p); }},
      {m::kResultList,
       [](Service& sv, SessionState&, const json& p, Handled&) { return result_list(sv, p); }},
      {m::kResultRead,
       [](Service& sv, SessionState&, const json& p, Handled&) { return result_read(sv, p); }},
  };
  const auto it = kMethods.find(r.method);
  if (it == kMethods.end()) {
    throw RpcError(ErrorCode::kMethodNotFound, "no method \"" + r.method + "\"",
                   {{"method", r.method}});
  }
  if (!session.authenticated) {
    throw RpcError(ErrorCode::kUnauthorized, "call hello with the server's token first");
  }
  return it->second(s, session, r.params, out);
}

}  // namespace

namespace {

Handled handle_now(Service& service, SessionState& session, const protocol::Request& request) {
  Handled out;
  const json id = request.id.value_or(json());
  try {
    json result = dispatch(service, session, request, out);
    if (!request.is_notification()) out.reply = protocol::Response::success(id, std::move(result));
  } catch (const RpcError& e) {
    out.subscribe.reset();
    if (!request.is_notification()) out.reply = protocol::Response::failure(id, e.error());
  } catch (const std::exception& e) {
    out.subscribe.reset();
    service.log.error("{} failed: {}", request.method, e.what());
    if (!request.is_notification()) {
      out.reply =
          protocol::Response::failure(id, {protocol::to_int(ErrorCode::kInternalError),
                                           std::string("internal error: ") + e.what(), nullptr});
    }
  }
  return out;
}

}  // namespace

Handled handle_request(Service& service, SessionState& session, const protocol::Request& request) {
  // A case may take a while to validate (a polygon of many vertices): not on the network thread.
  if (request.method == protocol::method::kJobSubmit && session.authenticated && service.offload) {
    Handled out;
    out.deferred = [&service, request] {
      SessionState authenticated;
      authenticated.authenticated = true;
      return handle_now(service, authenticated, request).reply;
    };
    return out;
  }
  return handle_now(service, session, request);
}

}  // namespace sph::server
