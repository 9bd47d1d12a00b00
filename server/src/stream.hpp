// A connection's byte stream: plain TCP, or TLS over it (Asio's SSL stream on OpenSSL), behind
// one interface so the session does not care which. Io thread only.
#pragma once

#include <memory>
#include <vector>

#include <boost/asio/ssl.hpp>

#include "asio.hpp"

namespace sph::server {

namespace ssl = asio::ssl;

class Stream {
 public:
  explicit Stream(tcp::socket socket) : plain_(std::move(socket)) {}
  Stream(tcp::socket socket, ssl::context& tls)
      : plain_(socket.get_executor()),
        tls_(std::make_unique<ssl::stream<tcp::socket>>(std::move(socket), tls)) {}

  tcp::socket& socket() { return tls_ ? tls_->next_layer() : plain_; }
  auto get_executor() { return plain_.get_executor(); }
  bool is_tls() const { return tls_ != nullptr; }

  // The TLS server handshake; nothing for plain TCP. Throws on failure (a plaintext peer).
  asio::awaitable<void> handshake() {
    if (tls_) co_await tls_->async_handshake(ssl::stream_base::server, asio::use_awaitable);
  }
  asio::awaitable<std::size_t> read_some(asio::mutable_buffer buffer) {
    if (tls_) co_return co_await tls_->async_read_some(buffer, asio::use_awaitable);
    co_return co_await plain_.async_read_some(buffer, asio::use_awaitable);
  }
  asio::awaitable<void> write(const std::vector<asio::const_buffer>& buffers) {
    if (tls_) {
      co_await asio::async_write(*tls_, buffers, asio::use_awaitable);
    } else {
      co_await asio::async_write(plain_, buffers, asio::use_awaitable);
    }
  }
  // Ends our direction with a TCP FIN. Over TLS no close_notify is sent (waiting for the
  // peer's would let it hold the connection open); every reply is a whole line, so a client
  // loses nothing by treating the truncated TLS stream as the end.
  void shutdown_send() {
    boost::system::error_code ec;
    socket().shutdown(tcp::socket::shutdown_send, ec);
  }
  void close() {
    boost::system::error_code ec;
    socket().shutdown(tcp::socket::shutdown_both, ec);
    socket().close(ec);
  }

 private:
  tcp::socket plain_;
  std::unique_ptr<ssl::stream<tcp::socket>> tls_;
};

}  // namespace sph::server
