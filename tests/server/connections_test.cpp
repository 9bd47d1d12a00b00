// The daemon's network edges, in process over real loopback TCP: connections that never say
// hello cannot lock a client out, and garbage does not keep them open; an overflowing number
// literal is a parse error; a deleted job ends its subscribers' streams; a reused idempotency
// key answers with its job even when the case is now invalid; server.metrics.
#include <gtest/gtest.h>

#include <thread>
#include <vector>

#include "service_fixtures.hpp"

namespace sph::test {
namespace {

using Clock = std::chrono::steady_clock;
using nlohmann::json;

int error_code(const protocol::Response& r) {
  return r.error ? r.error->code : 0;
}

double seconds_since(Clock::time_point t) {
  return std::chrono::duration<double>(Clock::now() - t).count();
}

TEST(Connections, ThreeHundredSilentSocketsLockNoClientOut) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto bystander = server.client();  // authenticated before the flood: never evicted
  std::vector<std::unique_ptr<RpcClient>> silent;
  for (int i = 0; i < 300; ++i) {
    silent.push_back(std::make_unique<RpcClient>("127.0.0.1", server.port()));
  }
  const auto t0 = Clock::now();
  auto c = server.client();
  EXPECT_EQ(c->result("server.status")["server"], "sphd");
  EXPECT_LT(seconds_since(t0), 1.0) << "a real client waited beside 300 silent sockets";
  EXPECT_EQ(bystander->result("server.status")["server"], "sphd");

  const json m = c->result("server.metrics");
  const auto& conns = m["connections"];
  EXPECT_LE(conns["unauthenticated"].get<int>(), 16) << "the per-address cap holds";
  EXPECT_EQ(conns["authenticated"].get<int>(), 2);
  EXPECT_GE(conns["evicted"].get<int>(), 300 - 16);
  EXPECT_EQ(conns["refused"].get<int>(), 0);
  EXPECT_GE(conns["accepted"].get<int>(), 302);
}

TEST(Connections, TheTotalCapOfUnauthenticatedConnectionsHoldsAcrossAddresses) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.max_unauthenticated = 4;
  config.max_unauthenticated_per_address = 100;
  config.max_connections = 8;
  LiveServer server(config);
  std::vector<std::unique_ptr<RpcClient>> silent;
  for (int i = 0; i < 20; ++i) {
    silent.push_back(std::make_unique<RpcClient>("127.0.0.1", server.port()));
  }
  // The oldest were told why before they were closed.
  auto first = silent.front()->read(Seconds(10));
  ASSERT_TRUE(first);
  EXPECT_EQ(error_code(std::get<protocol::Response>(*first)), 1008);
  EXPECT_TRUE(silent.front()->closed_within(Seconds(10)));
  auto c = server.client();
  const json conns = c->result("server.metrics")["connections"];
  EXPECT_LE(conns["unauthenticated"].get<int>(), 4);
  EXPECT_EQ(conns["authenticated"].get<int>(), 1);
}

TEST(Connections, GarbageDoesNotExtendTheHelloDeadline) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.hello_timeout_s = 1.0;
  LiveServer server(config);
  const auto t0 = Clock::now();
  RpcClient garbage("127.0.0.1", server.port());
  RpcClient authenticated("127.0.0.1", server.port());
  authenticated.hello(server.token());
  // Lines every 0.25 s: each would have reset the old idle timer, so the connection stayed.
  bool closed = false;
  for (int i = 0; i < 12 && !closed; ++i) {
    try {
      garbage.send_raw("not json\n");
      garbage.send_raw(R"({"jsonrpc":"2.0","id":1,"method":"job.list"})"
                       "\n");
    } catch (const std::runtime_error&) {
      closed = true;  // the server closed it already
      break;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(250));
    for (;;) {
      std::optional<std::variant<protocol::Response, protocol::Notification>> m;
      try {
        m = garbage.read(Seconds(0.01));
      } catch (const std::runtime_error&) {
        break;  // nothing more for now
      }
      if (!m) {
        closed = true;
        break;
      }
      const auto& r = std::get<protocol::Response>(*m);
      if (r.id.is_null() && error_code(r) == 1008) {
        EXPECT_NE(r.error->message.find("hello"), std::string::npos) << r.error->message;
      }
    }
  }
  EXPECT_TRUE(closed || garbage.closed_within(Seconds(1)));
  EXPECT_LT(seconds_since(t0), 2.5) << "the deadline of 1 s was extended by garbage";
  // Past hello the deadline is gone: the idle timeout (300 s) applies.
  EXPECT_EQ(authenticated.result("server.status")["server"], "sphd");
}

TEST(Connections, ATlsListenerClosesAStalledHandshakeAndAnswersNoPlaintext) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.tls = true;
  config.hello_timeout_s = 0.5;
  LiveServer server(config);
  EXPECT_TRUE(std::filesystem::exists(dir.path() / "tls-fingerprint"));
  RpcClient stalled("127.0.0.1", server.port());  // never starts the handshake
  RpcClient plaintext("127.0.0.1", server.port());
  plaintext.send_raw(R"({"jsonrpc":"2.0","id":1,"method":"hello","params":{"token":")" +
                     server.token() + R"(","protocol":1}})" + "\n");
  bool answered = false;
  try {
    answered = plaintext.read(Seconds(5)).has_value();
  } catch (const std::exception&) {
    // not a line of JSON-RPC (a TLS alert), or nothing at all
  }
  EXPECT_FALSE(answered);
  const auto t0 = Clock::now();
  EXPECT_TRUE(stalled.closed_within(Seconds(5)));
  EXPECT_LT(seconds_since(t0), 3.0);
}

TEST(Protocol, AnOverflowingNumberIsAParseErrorAndTheConnectionSurvives) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  c->send_raw(R"({"jsonrpc":"2.0","id":99,"method":"server.status","params":{"x":1e999}})"
              "\n");
  auto reply = c->read();
  ASSERT_TRUE(reply);
  const auto& r = std::get<protocol::Response>(*reply);
  EXPECT_EQ(error_code(r), -32700);
  EXPECT_TRUE(r.id.is_null());
  EXPECT_EQ(c->result("server.status")["server"], "sphd") << "the connection still works";
}

TEST(Protocol, DeletingAJobEndsItsSubscribersStreamsWithAStateDeletedEvent) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto owner = server.client();
  auto watcher = server.client();
  const std::string id = owner->result("job.submit", {{"case", small_case()}})["job_id"];
  watcher->result("job.subscribe", {{"job_id", id}, {"after_seq", 0}});
  auto events = events_until(*watcher, is_final_state);
  const std::int64_t latest = events.back()["seq"].get<std::int64_t>();
  EXPECT_EQ(watcher->result("server.metrics")["connections"]["subscribed"], 1);

  owner->result("job.delete", {{"job_id", id}});
  const auto last = events_until(
      *watcher, [](const json& e) { return e["state"] == "deleted"; }, Seconds(10));
  ASSERT_EQ(last.size(), 1u);
  EXPECT_EQ(last[0]["kind"], "state");
  EXPECT_EQ(last[0]["job_id"], id);
  EXPECT_EQ(last[0]["seq"].get<std::int64_t>(), latest + 1);
  // The subscription is over: the connection counts as one without subscriptions again.
  const json conns = watcher->result("server.metrics")["connections"];
  EXPECT_EQ(conns["subscribed"], 0);
  EXPECT_EQ(conns["authenticated"], 2);
}

TEST(Protocol, AReusedIdempotencyKeyAnswersWithItsJobWhateverTheCase) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const json first =
      c->result("job.submit", {{"case", small_case()}, {"idempotency_key", "run-7"}});
  json invalid = small_case();
  invalid["dx"] = -1;
  const json again =
      c->result("job.submit", {{"case", invalid}, {"idempotency_key", "run-7"}, {"priority", 5}});
  EXPECT_EQ(again["job_id"], first["job_id"]);
  EXPECT_FALSE(again["created"].get<bool>());
  EXPECT_EQ(c->result("job.get", {{"job_id", first["job_id"]}})["priority"], 0)
      << "a reused key changes nothing";
  // A new key with an invalid case is refused as before, and queues nothing.
  const auto refused = c->call("job.submit", {{"case", invalid}, {"idempotency_key", "run-8"}});
  EXPECT_EQ(error_code(refused), 1004);
  EXPECT_EQ(refused.error->data["path"], "/dx");
  EXPECT_EQ(c->result("job.list")["jobs"].size(), 1u);

  // Deleting the job frees its key.
  const std::string id = first["job_id"];
  wait_for_job(*c, id, [](const json& j) { return j["state"] == "succeeded"; });
  c->result("job.delete", {{"job_id", id}});
  const json fresh =
      c->result("job.submit", {{"case", small_case()}, {"idempotency_key", "run-7"}});
  EXPECT_TRUE(fresh["created"].get<bool>());
  EXPECT_NE(fresh["job_id"], id);
}

TEST(Metrics, CountsJobsAttemptsEventsBytesAndConnections) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  RpcClient silent("127.0.0.1", server.port());
  json m = c->result("server.metrics");
  EXPECT_EQ(m["queue_length"], 0);
  EXPECT_EQ(m["running_jobs"], 0);
  EXPECT_EQ(m["attempts"]["total"], 0);
  EXPECT_EQ(m["connections"]["unauthenticated"], 1);
  EXPECT_EQ(m["connections"]["authenticated"], 1);
  EXPECT_EQ(m["connections"]["subscribed"], 0);

  const std::string running = c->result("job.submit", {{"case", endless_case()}})["job_id"];
  wait_for_job(*c, running, [](const json& j) { return j["state"] == "running"; });
  c->result("job.submit", {{"case", small_case()}});
  m = c->result("server.metrics");
  EXPECT_EQ(m["queue_length"], 1);
  EXPECT_EQ(m["running_jobs"], 1);
  EXPECT_EQ(m["attempts"]["total"], 1);
  EXPECT_EQ(m["attempts"]["resumed"], 0);

  c->result("job.subscribe", {{"job_id", running}, {"after_seq", 0}});
  events_until(*c, [](const json& e) { return e["kind"] == "sample" && e["t"] > 0.0; });
  // The rate is sampled once a second over a 10 s window.
  std::this_thread::sleep_for(std::chrono::milliseconds(2200));
  m = c->result("server.metrics");
  EXPECT_EQ(m["connections"]["subscribed"], 1);
  EXPECT_GT(m["events"]["published"].get<std::int64_t>(), 3);
  EXPECT_GT(m["events"]["sent"].get<std::int64_t>(), 3);
  EXPECT_GT(m["events"]["per_second"].get<double>(), 0.0);
  const std::int64_t bytes = m["bytes_sent"].get<std::int64_t>();
  EXPECT_GT(bytes, 1000);
  EXPECT_GT(c->result("server.metrics")["bytes_sent"].get<std::int64_t>(), bytes);
  EXPECT_GT(m["uptime_s"].get<double>(), 0.0);
  c->result("job.cancel", {{"job_id", running}});
}

}  // namespace
}  // namespace sph::test
