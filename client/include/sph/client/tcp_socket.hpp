// A TCP connection with deadlines, plain or TLS, owned RAII-style: Boost.Asio underneath (its
// SSL stream on OpenSSL for TLS), driven synchronously: each call runs the connection's own
// io_context until its operation completes or its deadline passes, then cancels it.
//
// A client holds one connection at a time and does one thing at a time (a request and its
// reply, or reading one event stream), so there is no event loop to share and no thread; Asio
// gives the two streams one interface and the TLS handshake and verification.
#pragma once

#include <chrono>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <string_view>

#include "sph/client/endpoint.hpp"

namespace sph::client {

using Clock = std::chrono::steady_clock;
using Seconds = std::chrono::duration<double>;

// "5 s", "0.5 s": a duration for messages.
std::string seconds_text(Seconds s);

// How to speak to a server over TLS and how to trust it: a pinned SHA-256 fingerprint of its
// certificate (sphd writes it to DIR/tls-fingerprint), else a CA bundle, else the system's CAs
// (then the certificate must also name the host).
struct TlsOptions {
  bool enabled = false;
  std::string fingerprint;        // 64 hex digits, colons and case ignored; empty: CA check
  std::filesystem::path ca_file;  // PEM bundle; empty: the system's store
  bool operator==(const TlsOptions&) const = default;
};

// "AB:cd:..." or "abcd...": 64 lower-case hex digits. Throws std::invalid_argument.
std::string normalize_fingerprint(std::string_view text);

class TcpSocket {
 public:
  // Resolves the host, connects to the first address that accepts before `timeout`, and does
  // the TLS handshake when `tls.enabled`. Throws ConnectionError (TimeoutError when the
  // deadline passed; a refused certificate says why).
  static TcpSocket connect(const Endpoint& endpoint, Seconds timeout,
                           const TlsOptions& tls = TlsOptions{});

  TcpSocket(TcpSocket&& other) noexcept;
  TcpSocket& operator=(TcpSocket&& other) noexcept;
  TcpSocket(const TcpSocket&) = delete;
  TcpSocket& operator=(const TcpSocket&) = delete;
  ~TcpSocket();

  // Writes all of `bytes` before `deadline`; throws ConnectionError / TimeoutError.
  void send_all(std::string_view bytes, Clock::time_point deadline);
  // Some bytes (at most `max`), or an empty string when the peer closed the connection.
  // nullopt when nothing came before `deadline`. Throws ConnectionError on a reset.
  std::optional<std::string> receive_some(Clock::time_point deadline, std::size_t max = 1 << 16);
  void close();
  bool is_open() const;
  bool is_tls() const;

 private:
  struct Impl;
  explicit TcpSocket(std::unique_ptr<Impl> impl);
  std::unique_ptr<Impl> impl_;
};

}  // namespace sph::client
