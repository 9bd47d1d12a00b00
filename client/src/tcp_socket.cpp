#include "sph/client/tcp_socket.hpp"

// <utility> first: Boost 1.74's Asio uses std::exchange without including it.
#include <utility>

#include <openssl/evp.h>
#include <openssl/x509.h>
#include <boost/asio/connect.hpp>
#include <boost/asio/io_context.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/asio/read.hpp>
#include <boost/asio/ssl.hpp>
#include <boost/asio/write.hpp>

#include <cstdio>
#include <stdexcept>

#include "sph/client/errors.hpp"

namespace sph::client {
namespace {

namespace asio = boost::asio;
namespace ssl = asio::ssl;
using tcp = asio::ip::tcp;
using boost::system::error_code;

std::string hex_of(const unsigned char* bytes, unsigned n) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string hex;
  for (unsigned i = 0; i < n; ++i) {
    hex += kHex[bytes[i] >> 4];
    hex += kHex[bytes[i] & 15];
  }
  return hex;
}

std::string fingerprint_of(X509* cert) {
  unsigned char md[EVP_MAX_MD_SIZE];
  unsigned n = 0;
  if (cert == nullptr || X509_digest(cert, EVP_sha256(), md, &n) != 1) return "";
  return hex_of(md, n);
}

bool is_ip_address(const std::string& host) {
  error_code ec;
  asio::ip::make_address(host, ec);
  return !ec;
}

}  // namespace

std::string seconds_text(Seconds s) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.3g s", s.count());
  return buf;
}

std::string normalize_fingerprint(std::string_view text) {
  std::string hex;
  for (const char c : text) {
    if (c == ':') continue;
    if (c >= '0' && c <= '9') {
      hex += c;
    } else if ((c >= 'a' && c <= 'f') || (c >= 'A' && c <= 'F')) {
      hex += static_cast<char>(c | 0x20);
    } else {
      throw std::invalid_argument("a TLS fingerprint is 64 hex digits (SHA-256), not \"" +
                                  std::string(text) + "\"");
    }
  }
  if (hex.size() != 64) {
    throw std::invalid_argument("a TLS fingerprint is 64 hex digits (SHA-256); \"" +
                                std::string(text) + "\" has " + std::to_string(hex.size()));
  }
  return hex;
}

struct TcpSocket::Impl {
  asio::io_context io{1};
  tcp::socket socket{io};
  std::optional<ssl::context> context;
  std::unique_ptr<ssl::stream<tcp::socket&>> tls;
  std::string seen_fingerprint;  // of the server's certificate, for messages

  // Runs the io_context until `done` is set or `deadline` passes; then cancels what is still
  // pending and runs its handlers, which see operation_aborted (unless they completed first).
  // False when the deadline passed first.
  bool run_until(const bool& done, Clock::time_point deadline) {
    io.restart();
    io.poll();
    while (!done && Clock::now() < deadline) {
      if (io.run_one_until(deadline) == 0 && io.stopped()) break;
    }
    if (done) return true;
    error_code ec;
    socket.cancel(ec);
    io.restart();
    io.run();
    return false;
  }

  template <typename F>
  void with_stream(F&& f) {
    if (tls) {
      f(*tls);
    } else {
      f(socket);
    }
  }
};

TcpSocket::TcpSocket(std::unique_ptr<Impl> impl) : impl_(std::move(impl)) {}
TcpSocket::TcpSocket(TcpSocket&& other) noexcept = default;
TcpSocket& TcpSocket::operator=(TcpSocket&& other) noexcept = default;
TcpSocket::~TcpSocket() = default;

TcpSocket TcpSocket::connect(const Endpoint& endpoint, Seconds timeout, const TlsOptions& tls) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  const std::string where = to_string(endpoint);
  auto impl = std::make_unique<Impl>();
  error_code ec;
  tcp::resolver resolver(impl->io);
  const auto addresses = resolver.resolve(endpoint.host, std::to_string(endpoint.port), ec);
  if (ec) throw ConnectionError("cannot resolve " + endpoint.host + ": " + ec.message());

  bool done = false;
  asio::async_connect(impl->socket, addresses, [&](const error_code& e, const tcp::endpoint&) {
    ec = e;
    done = true;
  });
  impl->run_until(done, deadline);
  if (ec == asio::error::operation_aborted) {
    throw TimeoutError("cannot connect to " + where + ": timed out after " + seconds_text(timeout));
  }
  if (ec) throw ConnectionError("cannot connect to " + where + ": " + ec.message());
  impl->socket.set_option(tcp::no_delay(true), ec);
  if (!tls.enabled) return TcpSocket(std::move(impl));

  auto& context = impl->context.emplace(ssl::context::tls_client);
  context.set_options(ssl::context::default_workarounds | ssl::context::no_sslv2 |
                      ssl::context::no_sslv3 | ssl::context::no_tlsv1 | ssl::context::no_tlsv1_1);
  context.set_verify_mode(ssl::verify_peer);
  std::string pinned;
  if (!tls.fingerprint.empty()) {
    try {
      pinned = normalize_fingerprint(tls.fingerprint);
    } catch (const std::invalid_argument& e) {
      throw ConnectionError(e.what());
    }
    // The pin replaces the CA check: the server's own certificate must be this one.
    context.set_verify_callback(
        [&seen = impl->seen_fingerprint, pinned](bool, ssl::verify_context& vc) {
          X509_STORE_CTX* store = vc.native_handle();
          if (X509_STORE_CTX_get_error_depth(store) > 0) return true;
          seen = fingerprint_of(X509_STORE_CTX_get_current_cert(store));
          return seen == pinned;
        });
  } else {
    try {
      if (tls.ca_file.empty()) {
        context.set_default_verify_paths();
      } else {
        context.load_verify_file(tls.ca_file.string());
      }
    } catch (const std::exception& e) {
      throw ConnectionError("TLS: cannot load the CA bundle " + tls.ca_file.string() + ": " +
                            e.what());
    }
    context.set_verify_callback(ssl::host_name_verification(endpoint.host));
  }
  impl->tls = std::make_unique<ssl::stream<tcp::socket&>>(impl->socket, context);
  if (!is_ip_address(endpoint.host)) {
    SSL_set_tlsext_host_name(impl->tls->native_handle(), endpoint.host.c_str());
  }
  done = false;
  impl->tls->async_handshake(ssl::stream_base::client, [&](const error_code& e) {
    ec = e;
    done = true;
  });
  impl->run_until(done, deadline);
  if (ec == asio::error::operation_aborted) {
    throw TimeoutError("TLS handshake with " + where + ": timed out after " +
                       seconds_text(timeout));
  }
  if (ec) {
    if (!pinned.empty() && !impl->seen_fingerprint.empty() && impl->seen_fingerprint != pinned) {
      throw ConnectionError("TLS: the certificate of " + where + " has SHA-256 fingerprint " +
                            impl->seen_fingerprint + ", not the pinned " + pinned +
                            "; refusing it");
    }
    throw ConnectionError(
        "TLS handshake with " + where + " failed: " + ec.message() +
        (pinned.empty() ? " (pass the server's fingerprint with --tls-fingerprint, or its CA "
                          "with --tls-ca)"
                        : ""));
  }
  return TcpSocket(std::move(impl));
}

bool TcpSocket::is_open() const {
  return impl_ && impl_->socket.is_open();
}

bool TcpSocket::is_tls() const {
  return impl_ && impl_->tls;
}

void TcpSocket::close() {
  if (!impl_) return;
  error_code ec;
  impl_->socket.close(ec);
}

void TcpSocket::send_all(std::string_view bytes, Clock::time_point deadline) {
  if (!is_open()) throw ConnectionError("not connected");
  bool done = false;
  error_code ec;
  impl_->with_stream([&](auto& stream) {
    asio::async_write(stream, asio::buffer(bytes.data(), bytes.size()),
                      [&](const error_code& e, std::size_t) {
                        ec = e;
                        done = true;
                      });
  });
  impl_->run_until(done, deadline);
  if (ec == asio::error::operation_aborted) throw TimeoutError("timed out sending to the server");
  if (ec) throw ConnectionError("connection lost: " + ec.message());
}

std::optional<std::string> TcpSocket::receive_some(Clock::time_point deadline, std::size_t max) {
  if (!is_open()) throw ConnectionError("not connected");
  std::string buffer(max, '\0');
  bool done = false;
  error_code ec;
  std::size_t n = 0;
  impl_->with_stream([&](auto& stream) {
    stream.async_read_some(asio::buffer(buffer), [&](const error_code& e, std::size_t got) {
      ec = e;
      n = got;
      done = true;
    });
  });
  impl_->run_until(done, deadline);
  if (ec == asio::error::operation_aborted) return std::nullopt;
  // sphd ends a TLS stream with a TCP FIN and no close_notify: every message is a whole line,
  // so a truncated stream is just the end.
  if (ec == asio::error::eof || ec == ssl::error::stream_truncated) return std::string();
  if (ec) throw ConnectionError("connection lost: " + ec.message());
  buffer.resize(n);
  return buffer;
}

}  // namespace sph::client
