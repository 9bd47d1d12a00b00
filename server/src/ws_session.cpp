#include "ws_session.hpp"

#include "sph/protocol/jsonrpc.hpp"
#include "sph/server/job_id.hpp"

namespace sph::server {
namespace {

// As in Session: subscriptions are fed while less than this waits to be sent.
constexpr std::size_t kPumpHighWater = std::size_t{1} << 20;
constexpr std::size_t kPumpLowWater = std::size_t{256} << 10;
constexpr std::int64_t kPageEvents = 256;

}  // namespace

WsSession::WsSession(Stream ws, std::uint64_t id, Service& service,
                     std::function<void(std::uint64_t)> on_closed)
    : ws_(std::move(ws)), id_(id), service_(service), on_closed_(std::move(on_closed)) {
  state_.authenticated = true;
  ws_.read_message_max(service_.config.max_line_bytes);
  ws_.text(true);
}

WsSession::~WsSession() {
  for (const auto& [job, sub] : subscriptions_) service_.hub.unsubscribe(sub.handle);
}

void WsSession::start() {
  service_.log.debug("ws {}: opened", id_);
  auto self = shared_from_this();
  asio::co_spawn(
      ws_.get_executor(), [self] { return self->read_loop(); }, asio::detached);
}

void WsSession::close() {
  if (closed_) return;
  closed_ = true;
  beast::error_code ec;
  beast::get_lowest_layer(ws_).socket().shutdown(tcp::socket::shutdown_both, ec);
  beast::get_lowest_layer(ws_).close();
  for (const auto& [job, sub] : subscriptions_) service_.hub.unsubscribe(sub.handle);
  subscriptions_.clear();
  if (!writing_) {
    outbox_.clear();
    outbox_bytes_ = 0;
  }
  service_.log.debug("ws {}: closed", id_);
  if (on_closed_) on_closed_(id_);
}

asio::awaitable<void> WsSession::read_loop() {
  auto self = shared_from_this();
  try {
    beast::flat_buffer buffer;
    while (!closed_) {
      co_await ws_.async_read(buffer, asio::use_awaitable);
      const std::string text = beast::buffers_to_string(buffer.data());
      buffer.consume(buffer.size());
      handle_message(text);
      // A peer that sends without reading: wait for the replies to drain first.
      while (!closed_ && outbox_bytes_ > service_.config.max_outgoing_bytes / 16) {
        asio::steady_timer pause(ws_.get_executor(), std::chrono::milliseconds(20));
        co_await pause.async_wait(asio::use_awaitable);
      }
    }
  } catch (const std::exception&) {
    // The peer went away, sent a frame over the limit, or close() cancelled the read.
  }
  close();
}

asio::awaitable<void> WsSession::write_loop() {
  auto self = shared_from_this();
  try {
    while (!outbox_.empty() && !closed_) {
      const auto message = outbox_.front();
      co_await ws_.async_write(asio::buffer(*message), asio::use_awaitable);
      outbox_bytes_ -= message->size();
      outbox_.pop_front();
      if (outbox_bytes_ < kPumpLowWater) {
        for (auto& [job, sub] : subscriptions_) {
          if (sub.behind) pump(job);
        }
      }
    }
  } catch (const std::exception&) {
    writing_ = false;
    close();
    co_return;
  }
  writing_ = false;
}

void WsSession::send(std::shared_ptr<const std::string> message) {
  if (closed_) return;
  outbox_bytes_ += message->size();
  outbox_.push_back(std::move(message));
  if (outbox_bytes_ > service_.config.max_outgoing_bytes) {
    service_.log.warn("ws {}: {} bytes unread; closing", id_, outbox_bytes_);
    close();
    return;
  }
  if (!writing_) {
    writing_ = true;
    auto self = shared_from_this();
    asio::co_spawn(
        ws_.get_executor(), [self] { return self->write_loop(); }, asio::detached);
  }
}

void WsSession::handle_message(const std::string& text) {
  protocol::Request request;
  try {
    request = protocol::decode_request(text, service_.config.max_depth);
  } catch (const protocol::DecodeError& e) {
    send(std::make_shared<const std::string>(
        protocol::encode(protocol::Response::failure(e.id(), e.error()))));
    return;
  }
  Handled h = handle_request(service_, state_, request);
  if (h.reply) send(std::make_shared<const std::string>(protocol::encode(*h.reply)));
  if (h.deferred) {
    // Validation off the network thread, as in Session: the reply comes back here when done.
    auto run = [self = shared_from_this(), work = std::move(h.deferred)]() mutable {
      auto reply = work();
      auto executor = self->ws_.get_executor();
      asio::post(executor, [self = std::move(self), reply = std::move(reply)] {
        if (reply) self->send(std::make_shared<const std::string>(protocol::encode(*reply)));
      });
    };
    if (service_.offload) {
      service_.offload(std::move(run));
    } else {
      run();
    }
  }
  service_.log.debug("ws {}: {}", id_, request.method);
  if (h.subscribe) subscribe(h.subscribe->job_id, h.subscribe->after_seq);
  if (h.unsubscribe) unsubscribe(*h.unsubscribe);
  if (h.close) close();
}

void WsSession::subscribe(std::int64_t job_id, std::int64_t after_seq) {
  unsubscribe(job_id);
  // Registered before the store is read, as in Session: seqs sort out the overlap.
  std::weak_ptr<WsSession> weak = weak_from_this();
  auto executor = ws_.get_executor();
  const std::uint64_t handle =
      service_.hub.subscribe(job_id, [weak, executor](const StoredEvent& e) {
        asio::post(executor, [weak, e] {
          if (auto s = weak.lock()) s->on_event(e);
        });
      });
  subscriptions_[job_id] = Subscription{handle, after_seq, true};
  state_.subscriptions = subscriptions_.size();
  pump(job_id);
}

void WsSession::unsubscribe(std::int64_t job_id) {
  const auto it = subscriptions_.find(job_id);
  if (it == subscriptions_.end()) return;
  service_.hub.unsubscribe(it->second.handle);
  subscriptions_.erase(it);
  state_.subscriptions = subscriptions_.size();
}

void WsSession::on_event(const StoredEvent& e) {
  if (closed_) return;
  const auto it = subscriptions_.find(e.job_id);
  if (it == subscriptions_.end()) return;
  Subscription& sub = it->second;
  if (e.ends_stream) {
    // The job was deleted: the final event says so and the subscription ends (as in Session).
    send(e.line);
    unsubscribe(e.job_id);
    return;
  }
  if (e.seq <= sub.last_sent) return;
  if (!sub.behind && e.seq == sub.last_sent + 1 && outbox_bytes_ < kPumpHighWater) {
    send(e.line);
    sub.last_sent = e.seq;
    return;
  }
  sub.behind = true;
  pump(e.job_id);
}

void WsSession::pump(std::int64_t job_id) {
  try {
    while (!closed_) {
      const auto it = subscriptions_.find(job_id);
      if (it == subscriptions_.end() || !it->second.behind || outbox_bytes_ >= kPumpHighWater)
        return;
      Subscription& sub = it->second;
      const auto events = service_.store.events_after(job_id, sub.last_sent, kPageEvents);
      for (const auto& e : events) {
        send(e.line);
        sub.last_sent = e.seq;
      }
      if (static_cast<std::int64_t>(events.size()) < kPageEvents) sub.behind = false;
    }
  } catch (const std::exception& e) {
    service_.log.error("ws {}: cannot read the events of {}: {}", id_, format_job_id(job_id),
                       e.what());
    close();
  }
}

}  // namespace sph::server
