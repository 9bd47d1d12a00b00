// The dashboard's door (issue 18), beside the JSON-RPC/TCP one: HTTP (Boost.Beast) for the
// compiled-in pages and the JSON API (HttpApi), and a WebSocket at /ws speaking JSON-RPC
// (WsSession). Both go through handle_request() and the same EventHub, on the daemon's io
// thread. The API and the WebSocket want the daemon's token (401 otherwise): in
// `Authorization: Bearer TOKEN`, or for a browser's WebSocket, which cannot set headers, as
// the subprotocol `bearer.TOKEN` offered beside `sph.jsonrpc`. Never in a URL.
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>

#include "beast.hpp"
#include "http_api.hpp"
#include "sph/server/config.hpp"
#include "sph/server/handlers.hpp"

namespace sph::server {

class WsSession;

class HttpServer {
 public:
  HttpServer(asio::io_context& io, Service& service, ListenAddress address);
  HttpServer(const HttpServer&) = delete;
  HttpServer& operator=(const HttpServer&) = delete;

  // Binds and listens; throws std::runtime_error (address in use, ...).
  void start();
  // On the io thread: stops accepting and closes every connection.
  void stop();
  std::uint16_t port() const { return port_; }

 private:
  using Request = http::request<http::string_body>;
  using Response = http::response<http::string_body>;

  asio::awaitable<void> accept_loop();
  asio::awaitable<void> serve(std::shared_ptr<beast::tcp_stream> stream, std::uint64_t id);
  Response respond(const Request& req);
  bool authorized(const Request& req) const;
  // Completes a WebSocket upgrade (or refuses it with a status) and hands the stream on.
  asio::awaitable<void> upgrade(beast::tcp_stream stream, Request req);

  asio::io_context& io_;
  Service& service_;
  ListenAddress address_;
  HttpApi api_;
  tcp::acceptor acceptor_;
  std::uint16_t port_ = 0;
  bool stopped_ = false;
  std::uint64_t next_id_ = 1;
  std::map<std::uint64_t, std::weak_ptr<beast::tcp_stream>> http_;  // io thread only
  std::map<std::uint64_t, std::weak_ptr<WsSession>> ws_;
};

}  // namespace sph::server
