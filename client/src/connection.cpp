#include "sph/client/connection.hpp"

#include "sph/client/errors.hpp"
#include "sph/protocol/methods.hpp"
#include "sph/protocol/version.hpp"

namespace sph::client {
namespace {

Clock::time_point after(Seconds s) {
  return Clock::now() + std::chrono::duration_cast<Clock::duration>(s);
}

}  // namespace

Connection::Connection(TcpSocket socket, Endpoint endpoint, Timeouts timeouts)
    : socket_(std::move(socket)), endpoint_(std::move(endpoint)), timeouts_(timeouts) {}

Connection Connection::open(const Endpoint& endpoint, const std::string& token,
                            const Timeouts& timeouts, const TlsOptions& tls) {
  Connection c(TcpSocket::connect(endpoint, timeouts.connect, tls), endpoint, timeouts);
  const auto result =
      c.call(protocol::method::kHello,
             to_json(protocol::HelloParams{token, protocol::kProtocolVersion}), timeouts.connect);
  try {
    c.hello_ = protocol::HelloResult::from_json(result);
  } catch (const std::exception& e) {
    throw ProtocolError(std::string("hello: unexpected reply: ") + e.what());
  }
  return c;
}

Connection open_connection(const ServerTarget& target, const Timeouts& timeouts) {
  const Endpoint e = target.endpoint();
  return Connection::open(e, target.token, timeouts, target.tls_options(e));
}

std::optional<std::variant<protocol::Response, protocol::Notification>> Connection::read(
    Clock::time_point deadline) {
  for (;;) {
    if (auto line = framer_.next_line()) {
      try {
        return protocol::decode_incoming(*line, 1000);
      } catch (const std::exception& e) {
        socket_.close();
        throw ProtocolError(std::string("the server sent a line that is not JSON-RPC: ") +
                            e.what());
      }
    }
    if (framer_.overflowed()) {
      socket_.close();
      throw ProtocolError("the server sent a line over " +
                          std::to_string(framer_.max_line_bytes()) + " bytes");
    }
    if (!socket_.is_open()) throw ConnectionError("the connection to the server is closed");
    auto bytes = socket_.receive_some(deadline);
    if (!bytes) return std::nullopt;
    if (bytes->empty()) {
      socket_.close();
      throw ConnectionError("the server closed the connection");
    }
    framer_.feed(*bytes);
  }
}

nlohmann::json Connection::call(std::string_view method, nlohmann::json params, Seconds timeout) {
  const auto deadline = after(timeout);
  const std::int64_t id = next_id_++;
  socket_.send_all(
      protocol::encode(protocol::Request{id, std::string(method), std::move(params)}) + "\n",
      deadline);
  for (;;) {
    auto message = read(deadline);
    if (!message) {
      throw TimeoutError(std::string(method) + ": no reply within " + seconds_text(timeout));
    }
    if (auto* n = std::get_if<protocol::Notification>(&*message)) {
      kept_.push_back(std::move(*n));
      continue;
    }
    auto& r = std::get<protocol::Response>(*message);
    if (r.id.is_null() && r.error) {
      // Not a reply: the server says why it is about to close the connection (busy, idle).
      socket_.close();
      throw ConnectionError("the server closed the connection: " + r.error->message);
    }
    if (r.id != id) continue;  // a late reply to a request that timed out
    if (r.error) throw RemoteError(std::string(method), *r.error);
    return r.result.value_or(nlohmann::json());
  }
}

std::optional<protocol::Notification> Connection::next_notification(Seconds timeout) {
  if (!kept_.empty()) {
    auto n = std::move(kept_.front());
    kept_.pop_front();
    return n;
  }
  const auto deadline = after(timeout);
  for (;;) {
    auto message = read(deadline);
    if (!message) return std::nullopt;
    if (auto* n = std::get_if<protocol::Notification>(&*message)) return std::move(*n);
    auto& r = std::get<protocol::Response>(*message);
    if (r.id.is_null() && r.error) {
      socket_.close();
      throw ConnectionError("the server closed the connection: " + r.error->message);
    }
  }
}

}  // namespace sph::client
