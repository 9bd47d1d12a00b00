#include "sph/client/subscription.hpp"

#include <algorithm>
#include <thread>

#include "sph/client/errors.hpp"
#include "sph/protocol/methods.hpp"

namespace sph::client {
namespace {

namespace m = protocol::method;

Clock::duration to_duration(Seconds s) {
  return std::chrono::duration_cast<Clock::duration>(s);
}

}  // namespace

Subscription::Subscription(ClientOptions options, std::string job_id, std::int64_t after_seq,
                           ReconnectPolicy policy)
    : options_(std::move(options)),
      job_id_(std::move(job_id)),
      policy_(std::move(policy)),
      last_seq_(after_seq) {
  connection_.emplace(open_connection(options_.target, options_.timeouts));
  subscribe();
}

void Subscription::subscribe() {
  const auto result =
      connection_->call(m::kJobSubscribe, to_json(protocol::SubscribeParams{job_id_, last_seq_}));
  latest_seq_ = protocol::SubscribeResult::from_json(result).latest_seq;
  last_heard_ = Clock::now();
}

bool Subscription::reconnect(Clock::time_point deadline) {
  while (Clock::now() < deadline) {
    if (Clock::now() >= *lost_since_ + to_duration(policy_.give_up_after)) {
      throw ConnectionError("lost the connection to " + options_.target.describe() +
                            " and could not reconnect within " +
                            seconds_text(policy_.give_up_after));
    }
    try {
      connection_.emplace(open_connection(options_.target, options_.timeouts));
      subscribe();
      ++reconnections_;
      lost_since_.reset();
      retry_wait_ = policy_.first_retry;
      if (policy_.on_connection_change) policy_.on_connection_change("");
      return true;
    } catch (const RemoteError& e) {
      // A stopping server answers busy; anything else (a wrong token, the job gone) is final.
      connection_.reset();
      if (!e.is(protocol::ErrorCode::kBusy)) throw;
    } catch (const ConnectionError&) {
      connection_.reset();
    }
    // Backing off between tries to reach a server that is down, not waiting for an outcome.
    const auto wait = std::min(to_duration(retry_wait_), deadline - Clock::now());
    if (wait > Clock::duration::zero()) std::this_thread::sleep_for(wait);
    retry_wait_ = std::min(retry_wait_ * 2, policy_.max_retry);
  }
  return false;
}

std::optional<StreamEvent> Subscription::next(Seconds timeout) {
  const auto deadline = Clock::now() + to_duration(timeout);
  for (;;) {
    if (!connection_ && !reconnect(deadline)) return std::nullopt;
    try {
      const auto probe_at = last_heard_ + to_duration(policy_.probe_after);
      const auto wait = std::max(std::min(deadline, probe_at) - Clock::now(), Clock::duration{});
      auto n = connection_->next_notification(std::chrono::duration_cast<Seconds>(wait));
      if (!n) {
        if (Clock::now() >= probe_at) {
          // Silence: make sure the server is still there (a broken link shows no EOF) and the
          // job too (a deleted job's stream just stops: 1005 gone).
          connection_->call(m::kJobGet, to_json(protocol::JobIdParams{job_id_}),
                            options_.timeouts.call);
          last_heard_ = Clock::now();
        }
        if (Clock::now() >= deadline) return std::nullopt;
        continue;
      }
      last_heard_ = Clock::now();
      if (n->method != m::kJobEvent) continue;
      protocol::JobEvent event;
      try {
        event = protocol::JobEvent::from_json(n->params);
      } catch (const std::exception& e) {
        throw ProtocolError(std::string("an event the client cannot read: ") + e.what());
      }
      if (event.job_id != job_id_) continue;
      if (event.seq <= last_seq_) continue;  // already handed out
      // A deleted job's last event follows whatever was sent: the rest is gone with the job.
      const auto* state = std::get_if<protocol::StateEvent>(&event.body);
      const bool deleted = state && state->state == protocol::JobState::kDeleted;
      if (event.seq != last_seq_ + 1 && !deleted) {
        subscribe();  // a gap: ask again from the last seq handed out
        continue;
      }
      last_seq_ = event.seq;
      return StreamEvent{std::move(event), std::move(n->params)};
    } catch (const ConnectionError& e) {
      connection_.reset();
      lost_since_ = Clock::now();
      retry_wait_ = policy_.first_retry;
      if (policy_.on_connection_change) policy_.on_connection_change(e.what());
    }
  }
}

}  // namespace sph::client
