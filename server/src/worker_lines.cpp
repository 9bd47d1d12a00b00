#include "sph/server/worker_lines.hpp"

#include <algorithm>
#include <variant>

#include "sph/protocol/methods.hpp"
#include "sph/server/worker_protocol.hpp"

namespace sph::server {

using nlohmann::json;

void WorkerLines::new_attempt() {
  finished.reset();
  failed.reset();
}

std::optional<Attempt> WorkerLines::reported_end() const {
  if (!finished && !failed) return std::nullopt;
  Attempt a;
  a.t = t;
  a.progress = progress;
  if (finished) {
    const std::string outcome = finished->value("outcome", "");
    a.t = finished->value("t", a.t);
    if (outcome == "succeeded") {
      a.end = Attempt::End::kSucceeded;
      if (finished->contains("summary")) a.summary = finished->at("summary");
      if (finished->contains("progress")) {
        a.progress = protocol::ProgressInfo::from_json(finished->at("progress"));
      }
    } else if (outcome == "cancelled") {
      a.end = Attempt::End::kCancelled;
    } else {
      a.end = Attempt::End::kSuspended;
    }
  } else {
    a.end = Attempt::End::kFailed;
    a.t = failed->value("t", a.t);
    a.error = failed->value("error", std::string("the run failed"));
  }
  return a;
}

std::optional<protocol::Notification> WorkerLines::line(std::string_view text, bool record) {
  if (text.empty() || store_error) return std::nullopt;
  try {
    const auto msg = protocol::decode_incoming(text, 512);
    const auto* n = std::get_if<protocol::Notification>(&msg);
    if (n == nullptr) return std::nullopt;
    const json& p = n->params;
    if (n->method == protocol::method::kJobEvent) {
      const auto e = protocol::JobEvent::from_json(p);
      if (const auto* s = std::get_if<protocol::SampleEvent>(&e.body)) {
        t = std::max(t, e.t);
        if (record) events_.on_sample(e.t, *s);
      } else if (const auto* pr = std::get_if<protocol::ProgressInfo>(&e.body)) {
        t = std::max(t, pr->t);
        progress = *pr;
        if (record) events_.on_progress(*pr);
      }
    } else if (n->method == worker::kStarted) {
      if (record) {
        ++starts;
        events_.on_started(p.at("particles").get<std::int64_t>(), p.at("resumed").get<bool>(),
                           p.at("t").get<double>());
      }
    } else if (n->method == worker::kSnapshot) {
      if (record) {
        events_.on_snapshot(p.at("index").get<std::int64_t>(), p.at("t").get<double>(),
                            p.at("file").get<std::string>());
      }
    } else if (n->method == worker::kCheckpoint) {
      if (record)
        events_.on_checkpoint({p.at("t").get<double>(), p.at("step").get<std::int64_t>()});
    } else if (n->method == worker::kFinished) {
      finished = p;
    } else if (n->method == worker::kFailed) {
      failed = p;
    } else {
      return *n;
    }
  } catch (const protocol::RpcError& e) {
    log_.warn("{}: unreadable line from its worker: {}", job_, e.what());
  } catch (const json::exception& e) {
    log_.warn("{}: unreadable line from its worker: {}", job_, e.what());
  } catch (const std::exception& e) {
    // The store cannot take what the run produces: stop rather than lose it.
    store_error = e.what();
  }
  return std::nullopt;
}

}  // namespace sph::server
