// The dashboard's door (--http) over real sockets, with a Beast client: the token is required
// (401), the API answers with the JSON-RPC handlers' results and errors, and the WebSocket
// streams a job's events in seq order like job.subscribe on TCP. tests/server/dashboard_test.py
// drives the same door from a browser.
#include <gtest/gtest.h>

#include <utility>

#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/http.hpp>
#include <boost/beast/websocket.hpp>

#include "service_fixtures.hpp"

namespace sph::test {
namespace {

namespace asio = boost::asio;
namespace beast = boost::beast;
namespace http = beast::http;
namespace websocket = beast::websocket;
using tcp = asio::ip::tcp;
using nlohmann::json;

std::uint16_t free_port() {
  asio::io_context io;
  tcp::acceptor a(io, tcp::endpoint(asio::ip::make_address("127.0.0.1"), 0));
  return a.local_endpoint().port();
}

struct Reply {
  unsigned status = 0;
  std::string content_type;
  std::string body;
};

Reply request(std::uint16_t port, http::verb verb, const std::string& target,
              const std::string& token, const std::string& body = "") {
  asio::io_context io;
  beast::tcp_stream stream(io);
  stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port));
  http::request<http::string_body> req{verb, target, 11};
  req.set(http::field::host, "127.0.0.1");
  if (!token.empty()) req.set(http::field::authorization, "Bearer " + token);
  if (!body.empty()) {
    req.set(http::field::content_type, "application/json");
    req.body() = body;
  }
  req.prepare_payload();
  http::write(stream, req);
  beast::flat_buffer buffer;
  http::response<http::string_body> res;
  http::read(stream, buffer, res);
  return {res.result_int(), std::string(res[http::field::content_type]), res.body()};
}

class HttpDoor : public ::testing::Test {
 protected:
  HttpDoor() : port_(free_port()) {
    auto config = test_config(dir_.path());
    config.http = sph::server::ListenAddress{"127.0.0.1", port_};
    server_.emplace(config);
  }
  TempDir dir_;
  std::uint16_t port_;
  std::optional<LiveServer> server_;
};

TEST_F(HttpDoor, RefusesRequestsWithoutTheToken) {
  const Reply page = request(port_, http::verb::get, "/", "");
  EXPECT_EQ(page.status, 200u);
  EXPECT_EQ(page.content_type, "text/html; charset=utf-8");
  EXPECT_NE(page.body.find("/app.js"), std::string::npos);
  EXPECT_EQ(request(port_, http::verb::get, "/app.js", "").status, 200u);
  for (const char* target : {"/api/jobs", "/api/jobs/job-1", "/api/server"}) {
    for (const std::string& token : {std::string(), std::string(64, '0')}) {
      const Reply r = request(port_, http::verb::get, target, token);
      EXPECT_EQ(r.status, 401u) << target;
      EXPECT_EQ(json::parse(r.body)["error"]["code"], 1001);
    }
  }
  EXPECT_EQ(request(port_, http::verb::get, "/api/jobs?token=" + server_->token(), "").status,
            401u);

  // A WebSocket upgrade without the token, or with a wrong one, is answered 401.
  for (const std::string& protocols :
       {std::string(), std::string("sph.jsonrpc"), "sph.jsonrpc, bearer." + std::string(64, '0')}) {
    asio::io_context io;
    beast::tcp_stream stream(io);
    stream.connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port_));
    http::request<http::empty_body> req{http::verb::get, "/ws", 11};
    req.set(http::field::host, "127.0.0.1");
    req.set(http::field::connection, "Upgrade");
    req.set(http::field::upgrade, "websocket");
    req.set(http::field::sec_websocket_key, "dGhlIHNhbXBsZSBub25jZQ==");
    req.set(http::field::sec_websocket_version, "13");
    if (!protocols.empty()) req.set(http::field::sec_websocket_protocol, protocols);
    http::write(stream, req);
    beast::flat_buffer buffer;
    http::response<http::string_body> res;
    http::read(stream, buffer, res);
    EXPECT_EQ(res.result_int(), 401u) << protocols;
  }
}

TEST_F(HttpDoor, TheApiAnswersLikeTheJsonRpcMethods) {
  const std::string token = server_->token();
  EXPECT_EQ(json::parse(request(port_, http::verb::get, "/api/jobs", token).body),
            json({{"jobs", json::array()}}));
  json bad = small_case();
  bad["fluid"]["nu"] = -1;
  const Reply rejected =
      request(port_, http::verb::post, "/api/jobs", token, json({{"case", bad}}).dump());
  EXPECT_EQ(rejected.status, 400u);
  const json err = json::parse(rejected.body)["error"];
  EXPECT_EQ(err["code"], 1004);
  EXPECT_EQ(err["data"]["path"], "/fluid/nu");
  EXPECT_EQ(err["message"].get<std::string>().rfind("/fluid/nu: ", 0), 0u);
  EXPECT_EQ(request(port_, http::verb::get, "/api/jobs/job-7", token).status, 404u);
  EXPECT_EQ(request(port_, http::verb::get, "/api/nothing", token).status, 404u);

  const Reply created = request(port_, http::verb::post, "/api/jobs", token,
                                json({{"case", small_case()}, {"priority", 4}}).dump());
  ASSERT_EQ(created.status, 200u) << created.body;
  const std::string id = json::parse(created.body)["job_id"];
  auto c = server_->client();
  const json done = wait_for_job(*c, id, [](const json& j) { return j["state"] == "succeeded"; });
  const json got = json::parse(request(port_, http::verb::get, "/api/jobs/" + id, token).body);
  EXPECT_EQ(got, done);  // the same handler's same object
  const json list = json::parse(request(port_, http::verb::get, "/api/jobs", token).body);
  ASSERT_EQ(list["jobs"].size(), 1u);
  EXPECT_EQ(list["jobs"][0]["priority"], 4);
  EXPECT_GT(list["jobs"][0]["particles"].get<int>(), 0);

  const json snaps =
      json::parse(request(port_, http::verb::get, "/api/jobs/" + id + "/snapshots", token).body);
  ASSERT_FALSE(snaps["snapshots"].empty());
  const Reply file = request(port_, http::verb::get, "/api/jobs/" + id + "/snapshots/0", token);
  EXPECT_EQ(file.status, 200u);
  EXPECT_EQ(file.content_type, "application/x-hdf5");
  EXPECT_EQ(static_cast<std::int64_t>(file.body.size()), snaps["snapshots"][0]["bytes"]);
  EXPECT_EQ(file.body.substr(1, 3), "HDF");

  EXPECT_EQ(request(port_, http::verb::delete_, "/api/jobs/" + id, token).status, 200u);
  EXPECT_EQ(request(port_, http::verb::get, "/api/jobs/" + id, token).status, 410u);
}

TEST_F(HttpDoor, TheWebSocketStreamsEventsInSeqOrderAndStopsWithTheServer) {
  asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port_));
  ws.set_option(websocket::stream_base::decorator([&](websocket::request_type& req) {
    req.set(http::field::sec_websocket_protocol, "sph.jsonrpc, bearer." + server_->token());
  }));
  websocket::response_type res;
  ws.handshake(res, "127.0.0.1", "/ws");
  EXPECT_EQ(res[http::field::sec_websocket_protocol], "sph.jsonrpc");
  const auto send = [&](const json& j) { ws.write(asio::buffer(j.dump())); };
  const auto receive = [&] {
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  };
  send({{"jsonrpc", "2.0"},
        {"id", 1},
        {"method", "job.submit"},
        {"params", {{"case", small_case()}}}});
  const std::string id = receive()["result"]["job_id"];
  send({{"jsonrpc", "2.0"},
        {"id", 2},
        {"method", "job.subscribe"},
        {"params", {{"job_id", id}, {"after_seq", 0}}}});
  std::vector<json> events;
  for (;;) {
    const json m = receive();
    if (m.contains("id")) {
      EXPECT_EQ(m["id"], 2);
      continue;
    }
    ASSERT_EQ(m["method"], "job.event");
    events.push_back(m["params"]);
    if (is_final_state(m["params"])) break;
  }
  for (std::size_t i = 0; i < events.size(); ++i) EXPECT_EQ(events[i]["seq"], i + 1);
  EXPECT_EQ(events.back()["state"], "succeeded");

  // An open WebSocket does not keep the daemon from stopping.
  server_->stop();
  beast::flat_buffer b;
  beast::error_code ec;
  ws.read(b, ec);
  EXPECT_TRUE(ec);
}

TEST_F(HttpDoor, ADeletedJobEndsItsWebSocketStream) {
  auto c = server_->client();
  const std::string id = c->result("job.submit", {{"case", small_case()}})["job_id"];
  wait_for_job(*c, id, [](const json& j) { return j["state"] == "succeeded"; });
  asio::io_context io;
  websocket::stream<beast::tcp_stream> ws(io);
  beast::get_lowest_layer(ws).connect(tcp::endpoint(asio::ip::make_address("127.0.0.1"), port_));
  ws.set_option(websocket::stream_base::decorator([&](websocket::request_type& req) {
    req.set(http::field::sec_websocket_protocol, "sph.jsonrpc, bearer." + server_->token());
  }));
  ws.handshake("127.0.0.1", "/ws");
  const auto receive = [&] {
    beast::flat_buffer b;
    ws.read(b);
    return json::parse(beast::buffers_to_string(b.data()));
  };
  ws.write(asio::buffer(json({{"jsonrpc", "2.0"},
                              {"id", 1},
                              {"method", "job.subscribe"},
                              {"params", {{"job_id", id}, {"after_seq", 0}}}})
                            .dump()));
  for (;;) {  // the stored stream, up to its final state
    const json m = receive();
    if (m.contains("params") && is_final_state(m["params"])) break;
  }
  EXPECT_TRUE(c->result("job.delete", {{"job_id", id}})["deleted"].get<bool>());
  json last;
  do {
    last = receive();
  } while (!last.contains("params"));
  EXPECT_EQ(last["params"]["state"], "deleted");
  // The subscription ended: nothing follows the deleted event.
  ws.write(asio::buffer(
      json({{"jsonrpc", "2.0"}, {"id", 2}, {"method", "server.status"}, {"params", json::object()}})
          .dump()));
  const json status = receive();
  EXPECT_EQ(status["id"], 2);
  EXPECT_FALSE(status.contains("method")) << "an event came after the deleted one: " << status;
}

}  // namespace
}  // namespace sph::test
