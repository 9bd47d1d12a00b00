#include "http_server.hpp"

#include <fmt/format.h>
#include <openssl/crypto.h>

#include <chrono>
#include <vector>

#include "sph/protocol/error_codes.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "web_assets.hpp"
#include "ws_session.hpp"

namespace sph::server {
namespace {

constexpr auto kKeepAlive = std::chrono::seconds(60);   // an idle HTTP connection is closed after
constexpr auto kWriteTime = std::chrono::seconds(300);  // to send one reply (a snapshot)
constexpr std::string_view kSubprotocol = "sph.jsonrpc";
constexpr std::string_view kBearerProtocol = "bearer.";
constexpr std::string_view kCsp =
    "default-src 'self'; connect-src 'self' ws: wss:; img-src 'self' data: blob:; "
    "style-src 'self'; script-src 'self'; frame-ancestors 'none'; base-uri 'none'; "
    "form-action 'none'";

// Beast 1.74 has its own string_view.
std::string_view sv(beast::string_view s) {
  return {s.data(), s.size()};
}

bool same_token(std::string_view a, std::string_view b) {
  return a.size() == b.size() && CRYPTO_memcmp(a.data(), b.data(), a.size()) == 0;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

// The comma-separated items of a header value ("sph.jsonrpc, bearer.abc").
std::vector<std::string_view> items(std::string_view value) {
  std::vector<std::string_view> out;
  while (!value.empty()) {
    const auto comma = value.find(',');
    out.push_back(trim(value.substr(0, comma)));
    if (comma == std::string_view::npos) break;
    value.remove_prefix(comma + 1);
  }
  return out;
}

std::string_view path_of(std::string_view target) {
  return target.substr(0, target.find('?'));
}

std::string error_body(protocol::ErrorCode code, const std::string& message) {
  return protocol::dump_compact(
      {{"error", {{"code", protocol::to_int(code)}, {"message", message}, {"data", nullptr}}}});
}

}  // namespace

HttpServer::HttpServer(asio::io_context& io, Service& service, ListenAddress address)
    : io_(io), service_(service), address_(std::move(address)), api_(service), acceptor_(io) {}

void HttpServer::start() {
  try {
    const tcp::endpoint endpoint(asio::ip::make_address(address_.host), address_.port);
    acceptor_.open(endpoint.protocol());
    acceptor_.set_option(tcp::acceptor::reuse_address(true));
    acceptor_.bind(endpoint);
    acceptor_.listen(asio::socket_base::max_listen_connections);
  } catch (const std::exception& e) {
    throw std::runtime_error(
        fmt::format("--http {}:{}: cannot listen: {}", address_.host, address_.port, e.what()));
  }
  port_ = acceptor_.local_endpoint().port();
  asio::co_spawn(io_, accept_loop(), asio::detached);
  service_.log.info("dashboard on http://{}:{}/ (log in with DIR/token)", address_.host, port_);
}

void HttpServer::stop() {
  if (stopped_) return;
  stopped_ = true;
  beast::error_code ec;
  acceptor_.close(ec);
  // close() takes each one out of the maps: walk copies.
  const auto http = http_;
  for (const auto& [id, weak] : http) {
    if (auto s = weak.lock()) s->close();
  }
  const auto ws = ws_;
  for (const auto& [id, weak] : ws) {
    if (auto s = weak.lock()) s->close();
  }
}

asio::awaitable<void> HttpServer::accept_loop() {
  while (acceptor_.is_open()) {
    beast::error_code ec;
    tcp::socket socket =
        co_await acceptor_.async_accept(asio::redirect_error(asio::use_awaitable, ec));
    if (ec) {
      if (!acceptor_.is_open() || ec == asio::error::operation_aborted) break;
      service_.log.warn("http: accept failed: {}", ec.message());
      asio::steady_timer pause(io_, std::chrono::milliseconds(100));
      co_await pause.async_wait(asio::redirect_error(asio::use_awaitable, ec));
      continue;
    }
    if (http_.size() >= service_.config.max_connections) {
      // Browsers keep a few connections per server; this many is a client gone wrong.
      service_.log.warn("http: refused a connection: {} open already", http_.size());
      socket.close(ec);
      continue;
    }
    socket.set_option(tcp::no_delay(true), ec);
    const std::uint64_t id = next_id_++;
    auto stream = std::make_shared<beast::tcp_stream>(std::move(socket));
    http_.emplace(id, stream);
    asio::co_spawn(io_, serve(std::move(stream), id), asio::detached);
  }
}

asio::awaitable<void> HttpServer::serve(std::shared_ptr<beast::tcp_stream> stream,
                                        std::uint64_t id) {
  beast::flat_buffer buffer;
  try {
    for (;;) {
      http::request_parser<http::string_body> parser;
      parser.body_limit(service_.config.max_line_bytes);
      stream->expires_after(kKeepAlive);
      co_await http::async_read(*stream, buffer, parser, asio::use_awaitable);
      Request req = parser.release();
      if (websocket::is_upgrade(req)) {
        http_.erase(id);
        stream->expires_never();
        co_await upgrade(std::move(*stream), std::move(req));
        co_return;
      }
      Response res = respond(req);
      const bool keep = res.keep_alive() && !stopped_;
      stream->expires_after(kWriteTime);
      co_await http::async_write(*stream, res, asio::use_awaitable);
      if (!keep) break;
    }
  } catch (const std::exception&) {
    // The peer closed, timed out or sent something that is not HTTP; or stop() closed it.
  }
  beast::error_code ec;
  stream->socket().shutdown(tcp::socket::shutdown_send, ec);
  stream->close();
  http_.erase(id);
}

bool HttpServer::authorized(const Request& req) const {
  const std::string_view auth = sv(req[http::field::authorization]);
  constexpr std::string_view kBearer = "Bearer ";
  if (auth.size() > kBearer.size() && auth.substr(0, kBearer.size()) == kBearer &&
      same_token(trim(auth.substr(kBearer.size())), service_.token)) {
    return true;
  }
  for (const auto item : items(sv(req[http::field::sec_websocket_protocol]))) {
    if (item.substr(0, kBearerProtocol.size()) == kBearerProtocol &&
        same_token(item.substr(kBearerProtocol.size()), service_.token)) {
      return true;
    }
  }
  return false;
}

HttpServer::Response HttpServer::respond(const Request& req) {
  Response res;
  res.version(req.version());
  res.keep_alive(req.keep_alive());
  res.set(http::field::server, "sphd");
  res.set(http::field::cache_control, "no-store");
  res.set("X-Content-Type-Options", "nosniff");
  res.set("Referrer-Policy", "no-referrer");
  const std::string_view target = sv(req.target());
  const std::string_view path = path_of(target);
  try {
    if (path.substr(0, 5) == "/api/") {
      if (!authorized(req)) {
        res.result(http::status::unauthorized);
        res.set(http::field::www_authenticate, "Bearer realm=\"sphd\"");
        res.set(http::field::content_type, "application/json");
        res.body() = error_body(protocol::ErrorCode::kUnauthorized,
                                "this API needs the daemon's token (Authorization: Bearer TOKEN)");
      } else {
        ApiReply r = api_.handle(sv(req.method_string()), target, req.body());
        res.result(r.status);
        res.set(http::field::content_type, r.content_type);
        if (!r.filename.empty()) {
          res.set(http::field::content_disposition, "attachment; filename=\"" + r.filename + "\"");
        }
        res.body() = std::move(r.body);
      }
    } else if (req.method() == http::verb::get || req.method() == http::verb::head) {
      // The pages are one application: it reads the job id from the path itself.
      const bool page = path == "/" || path == "/submit" || path.substr(0, 6) == "/jobs/";
      const WebAsset* asset = find_web_asset(page ? "/index.html" : path);
      if (asset) {
        res.result(http::status::ok);
        res.set(http::field::content_type, std::string(asset->content_type));
        res.set("Content-Security-Policy", std::string(kCsp));
        res.set("X-Frame-Options", "DENY");
        res.body().assign(asset->body);
      } else {
        res.result(http::status::not_found);
        res.set(http::field::content_type, "text/plain; charset=utf-8");
        res.body() = "no page " + std::string(path) + "\n";
      }
    } else {
      res.result(http::status::method_not_allowed);
      res.set(http::field::allow, "GET, HEAD");
      res.set(http::field::content_type, "text/plain; charset=utf-8");
      res.body() = "only GET outside /api/\n";
    }
  } catch (const std::exception& e) {
    service_.log.error("http: {} {} failed: {}", std::string(req.method_string()),
                       std::string(path), e.what());
    res.result(http::status::internal_server_error);
    res.set(http::field::content_type, "application/json");
    res.body() =
        error_body(protocol::ErrorCode::kInternalError, std::string("internal error: ") + e.what());
  }
  service_.log.debug("http: {} {} -> {}", std::string(req.method_string()), std::string(path),
                     res.result_int());
  res.prepare_payload();
  if (req.method() == http::verb::head) res.body().clear();
  return res;
}

asio::awaitable<void> HttpServer::upgrade(beast::tcp_stream stream, Request req) {
  http::status refusal = http::status::ok;
  std::string why;
  if (path_of(sv(req.target())) != "/ws") {
    refusal = http::status::not_found;
    why = "the WebSocket is at /ws";
  } else if (!authorized(req)) {
    refusal = http::status::unauthorized;
    why = "offer the subprotocol bearer.TOKEN (or send Authorization: Bearer TOKEN)";
  } else if (stopped_ || service_.stopping.load()) {
    refusal = http::status::service_unavailable;
    why = "the server is stopping";
  } else if (ws_.size() >= service_.config.max_connections) {
    refusal = http::status::service_unavailable;
    why = fmt::format("the dashboard has its maximum of {} WebSockets",
                      service_.config.max_connections);
  }
  beast::error_code ec;
  if (refusal != http::status::ok) {
    Response res{refusal, req.version()};
    res.set(http::field::server, "sphd");
    res.set(http::field::content_type, "text/plain; charset=utf-8");
    res.keep_alive(false);
    res.body() = why + "\n";
    res.prepare_payload();
    co_await http::async_write(stream, res, asio::redirect_error(asio::use_awaitable, ec));
    stream.socket().shutdown(tcp::socket::shutdown_send, ec);
    stream.close();
    co_return;
  }
  bool offered = false;
  for (const auto item : items(sv(req[http::field::sec_websocket_protocol]))) {
    offered = offered || item == kSubprotocol;
  }
  WsSession::Stream ws(std::move(stream));
  ws.set_option(websocket::stream_base::timeout::suggested(beast::role_type::server));
  ws.set_option(websocket::stream_base::decorator([offered](websocket::response_type& res) {
    res.set(http::field::server, "sphd");
    if (offered) res.set(http::field::sec_websocket_protocol, std::string(kSubprotocol));
  }));
  co_await ws.async_accept(req, asio::redirect_error(asio::use_awaitable, ec));
  if (ec) co_return;
  const std::uint64_t id = next_id_++;
  auto session = std::make_shared<WsSession>(std::move(ws), id, service_,
                                             [this](std::uint64_t closed) { ws_.erase(closed); });
  ws_.emplace(id, session);
  session->start();
}

}  // namespace sph::server
