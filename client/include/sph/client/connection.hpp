// One connection to sphd, past `hello`: requests matched to their replies by id, and the
// `job.event` notifications that arrive in between kept in order for whoever reads the stream.
// Blocking, with a deadline on every wait; not thread-safe (one thread uses a connection).
#pragma once

#include <cstdint>
#include <deque>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <string_view>

#include "sph/client/endpoint.hpp"
#include "sph/client/server_target.hpp"
#include "sph/client/tcp_socket.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "sph/protocol/line_framer.hpp"
#include "sph/protocol/session_messages.hpp"

namespace sph::client {

struct Timeouts {
  Seconds connect{5.0};  // TCP connect, TLS handshake and hello
  Seconds call{30.0};    // one request's reply
  bool operator==(const Timeouts&) const = default;
};

class Connection {
 public:
  // Connects and says hello with `token`. Throws ConnectionError when the server cannot be
  // reached, RemoteError when it refuses (1001 wrong token, 1009 protocol version).
  static Connection open(const Endpoint& endpoint, const std::string& token,
                         const Timeouts& timeouts, const TlsOptions& tls = TlsOptions{});

  // Sends a request and waits for its reply: the result, or RemoteError with the server's error.
  // ConnectionError when the connection breaks, TimeoutError after `timeout`.
  nlohmann::json call(std::string_view method, nlohmann::json params, Seconds timeout);
  nlohmann::json call(std::string_view method, nlohmann::json params = nlohmann::json::object()) {
    return call(method, std::move(params), timeouts_.call);
  }
  // The next notification (kept ones first), or nullopt when none came within `timeout`.
  // Throws ConnectionError when the server closed the connection.
  std::optional<protocol::Notification> next_notification(Seconds timeout);

  const protocol::HelloResult& server() const { return hello_; }
  const Endpoint& endpoint() const { return endpoint_; }

 private:
  Connection(TcpSocket socket, Endpoint endpoint, Timeouts timeouts);
  // Reads until one message is decoded; nullopt at the deadline.
  std::optional<std::variant<protocol::Response, protocol::Notification>> read(
      Clock::time_point deadline);

  TcpSocket socket_;
  Endpoint endpoint_;
  Timeouts timeouts_;
  // Replies carry base64 snapshot chunks of up to 512 KiB: room for those and more.
  protocol::LineFramer framer_{std::size_t{8} << 20};
  std::deque<protocol::Notification> kept_;
  std::int64_t next_id_ = 1;
  protocol::HelloResult hello_;
};

// Connection::open to the target's endpoint now, with its token and its TLS settings.
Connection open_connection(const ServerTarget& target, const Timeouts& timeouts);

}  // namespace sph::client
