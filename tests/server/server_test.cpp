// The daemon in process on an ephemeral loopback port, driven over real TCP: a job streamed to
// its end and its snapshot fetched and verified; cancel; priorities; idempotent submit;
// reconnecting with after_seq; delete; limits; and bad input of every kind answered without
// harm to the server or its other clients.
#include <gtest/gtest.h>
#include <hdf5.h>

#include <algorithm>
#include <atomic>
#include <fstream>
#include <iterator>
#include <map>
#include <set>
#include <thread>

#include "service_fixtures.hpp"
#include "sph/protocol/base64.hpp"
#include "sph/sha256.hpp"

namespace sph::test {
namespace {

using nlohmann::json;

std::string read_file(const std::filesystem::path& p) {
  std::ifstream in(p, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), {}};
}

std::string submit(RpcClient& c, const json& case_json, json extra = json::object()) {
  extra["case"] = case_json;
  return c.result("job.submit", extra)["job_id"].get<std::string>();
}

int error_code(const protocol::Response& r) {
  return r.error ? r.error->code : 0;
}

bool is_sample_after_zero(const json& e) {
  return e["kind"] == "sample" && e["t"].get<double>() > 0;
}

TEST(Server, StreamsAJobToItsEndAndServesItsSnapshots) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const std::string id = submit(*c, small_case());
  const json sub = c->result("job.subscribe", {{"job_id", id}, {"after_seq", 0}});
  EXPECT_GE(sub["latest_seq"].get<int>(), 1);
  const auto events = events_until(*c, is_final_state);
  expect_contiguous(events);
  ASSERT_FALSE(events.empty());
  EXPECT_EQ(events.front()["kind"], "state");
  EXPECT_EQ(events.front()["state"], "queued");
  EXPECT_EQ(events[1]["state"], "running");
  EXPECT_EQ(events.back()["state"], "succeeded");
  std::set<std::int64_t> announced;
  int samples = 0, progress = 0;
  for (const auto& e : events) {
    EXPECT_EQ(e["job_id"], id);
    if (e["kind"] == "sample") {
      ++samples;
      EXPECT_TRUE(e["diagnostics"].contains("kinetic_energy"));
      EXPECT_TRUE(e["errors"].contains("velocity_l2")) << "Taylor-Green has an exact solution";
    }
    if (e["kind"] == "progress") {
      ++progress;
      EXPECT_EQ(e["end_time"], 0.3);
    }
    if (e["kind"] == "snapshot") announced.insert(e["index"].get<std::int64_t>());
  }
  EXPECT_GE(samples, 3);
  EXPECT_GE(progress, 1);

  const json job = c->result("job.get", {{"job_id", id}});
  EXPECT_EQ(job["state"], "succeeded");
  EXPECT_EQ(job["latest_seq"], static_cast<std::int64_t>(events.size()));
  EXPECT_DOUBLE_EQ(job["progress"]["t"].get<double>(), 0.3);
  EXPECT_GT(job["summary"]["steps"].get<int>(), 0);
  EXPECT_FALSE(job["started_at"].is_null());
  EXPECT_FALSE(job["finished_at"].is_null());
  const auto folder = dir.path() / "jobs" / id;
  EXPECT_TRUE(std::filesystem::exists(folder / "case.json"));
  EXPECT_TRUE(std::filesystem::exists(folder / "summary.json"));
  EXPECT_TRUE(std::filesystem::exists(folder / "diagnostics.csv"));

  const json list = c->result("snapshot.list", {{"job_id", id}});
  ASSERT_FALSE(list["snapshots"].empty());
  std::set<std::int64_t> listed;
  for (const auto& s : list["snapshots"]) listed.insert(s["index"].get<std::int64_t>());
  EXPECT_EQ(listed, announced);

  // Download the last one in small chunks, as a resumable client would.
  const json last = list["snapshots"].back();
  std::string bytes;
  bool eof = false;
  int reads = 0;
  while (!eof) {
    const json r = c->result(
        "snapshot.read",
        {{"job_id", id}, {"index", last["index"]}, {"offset", bytes.size()}, {"length", 10000}});
    ASSERT_EQ(r["offset"].get<std::size_t>(), bytes.size());
    const std::string chunk = protocol::base64_decode(r["data"].get<std::string>());
    ASSERT_FALSE(chunk.empty() && !r["eof"].get<bool>());
    bytes += chunk;
    eof = r["eof"].get<bool>();
    ++reads;
  }
  EXPECT_GT(reads, 1);
  EXPECT_EQ(static_cast<std::int64_t>(bytes.size()), last["bytes"].get<std::int64_t>());
  EXPECT_EQ(sha256_hex(bytes), last["sha256"]);

  const auto fetched = dir.path() / "fetched.h5";
  std::ofstream(fetched, std::ios::binary) << bytes;
  const hid_t file = H5Fopen(fetched.c_str(), H5F_ACC_RDONLY, H5P_DEFAULT);
  ASSERT_GE(file, 0) << "the fetched snapshot is not HDF5";
  const std::string group = "Step#0";  // every snapshot file is a one-step H5Part file
  const hid_t x = H5Dopen2(file, (group + "/x").c_str(), H5P_DEFAULT);
  ASSERT_GE(x, 0);
  const hid_t space = H5Dget_space(x);
  EXPECT_EQ(H5Sget_simple_extent_npoints(space), job["summary"]["particles"].get<hssize_t>());
  H5Sclose(space);
  H5Dclose(x);
  H5Fclose(file);

  const auto past_end = c->call(
      "snapshot.read", {{"job_id", id}, {"index", last["index"]}, {"offset", bytes.size() + 1}});
  EXPECT_EQ(error_code(past_end), -32602);
  EXPECT_EQ(past_end.error->data["path"], "/offset");
  const auto no_such = c->call("snapshot.read", {{"job_id", id}, {"index", 999}});
  EXPECT_EQ(no_such.error->data["path"], "/index");
}

TEST(Server, ListsAndServesEveryResultFileButNothingElse) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const std::string id = submit(*c, small_case());
  c->result("job.subscribe", {{"job_id", id}, {"after_seq", 0}});
  events_until(*c, is_final_state);
  const auto folder = dir.path() / "jobs" / id;
  std::ofstream(folder / "checkpoint.h5") << "resume state, not a result";
  std::ofstream(folder / "half.csv.tmp") << "being written";
  std::filesystem::create_directories(folder / "plots");
  std::ofstream(folder / "plots" / "cd.svg") << "<svg/>";

  const json list = c->result("result.list", {{"job_id", id}});
  std::map<std::string, json> files;
  for (const auto& f : list["files"]) files[f["path"].get<std::string>()] = f;
  for (const char* want : {"case.json", "summary.json", "diagnostics.csv", "snapshots/000000.h5",
                           "snapshots/snapshots.xmf", "plots/cd.svg"}) {
    ASSERT_TRUE(files.contains(want)) << want << " in " << list.dump();
    const std::string bytes = read_file(folder / want);
    EXPECT_EQ(files[want]["bytes"], bytes.size()) << want;
    EXPECT_EQ(files[want]["sha256"], sha256_hex(bytes)) << want;
  }
  EXPECT_FALSE(files.contains("checkpoint.h5"));
  EXPECT_FALSE(files.contains("half.csv.tmp"));
  for (const auto& [path, f] : files) EXPECT_NE(path.find(".tmp"), path.size() - 4) << path;

  // The XDMF index, read back in small chunks and checked against the listed digest.
  std::string xmf;
  for (bool eof = false; !eof;) {
    const json r = c->result("result.read", {{"job_id", id},
                                             {"path", "snapshots/snapshots.xmf"},
                                             {"offset", xmf.size()},
                                             {"length", 700}});
    ASSERT_EQ(r["offset"].get<std::size_t>(), xmf.size());
    xmf += protocol::base64_decode(r["data"].get<std::string>());
    eof = r["eof"].get<bool>();
  }
  EXPECT_EQ(sha256_hex(xmf), files["snapshots/snapshots.xmf"]["sha256"]);

  // Only listed files: no way out of the job's folder, nor into its checkpoint.
  for (const char* bad : {"checkpoint.h5", "../../sphd.db", "/etc/passwd", "snapshots/../case.json",
                          "snapshots", "half.csv.tmp", "nothing.csv", "./case.json"}) {
    const auto r = c->call("result.read", {{"job_id", id}, {"path", bad}});
    EXPECT_EQ(error_code(r), -32602) << bad;
    if (r.error) {
      EXPECT_EQ(r.error->data["path"], "/path") << bad;
    }
  }
  EXPECT_EQ(error_code(c->call("result.list", {{"job_id", "job-999"}})), 1002);
}

TEST(Server, CancelsRunningAndQueuedJobs) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const std::string running = submit(*c, endless_case());
  const std::string queued = submit(*c, endless_case());
  c->result("job.subscribe", {{"job_id", running}, {"after_seq", 0}});
  events_until(*c, is_sample_after_zero);

  const json q = c->result("job.cancel", {{"job_id", queued}});
  EXPECT_EQ(q["state"], "cancelled") << "a queued job is cancelled at once";
  const json r = c->result("job.cancel", {{"job_id", running}});
  EXPECT_TRUE(r["cancel_requested"].get<bool>());
  const auto events = events_until(*c, is_final_state);
  EXPECT_EQ(events.back()["state"], "cancelled");
  EXPECT_EQ(c->result("job.get", {{"job_id", running}})["state"], "cancelled");
  EXPECT_EQ(c->result("job.get", {{"job_id", queued}})["state"], "cancelled");
  EXPECT_EQ(c->result("job.cancel", {{"job_id", running}})["state"], "cancelled")
      << "cancelling again changes nothing";
  const json started = c->result("job.get", {{"job_id", queued}});
  EXPECT_TRUE(started["started_at"].is_null()) << "the cancelled queued job never ran";
}

TEST(Server, RunsJobsByPriorityThenSubmission) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const std::string blocker = submit(*c, endless_case());
  wait_for_job(*c, blocker, [](const json& j) { return j["state"] == "running"; });
  const std::string low = submit(*c, small_case(), {{"priority", -1}});
  const std::string first_mid = submit(*c, small_case(), {{"priority", 5}});
  const std::string high = submit(*c, small_case(), {{"priority", 10}});
  const std::string second_mid = submit(*c, small_case(), {{"priority", 5}});
  c->result("job.cancel", {{"job_id", blocker}});
  std::vector<std::pair<std::string, std::string>> started;  // (started_at, id)
  for (const auto& id : {low, first_mid, high, second_mid}) {
    const json j = wait_for_job(*c, id, [](const json& x) { return x["state"] == "succeeded"; });
    started.emplace_back(j["started_at"].get<std::string>(), id);
  }
  std::sort(started.begin(), started.end());
  std::vector<std::string> order;
  for (const auto& [at, id] : started) order.push_back(id);
  EXPECT_EQ(order, (std::vector<std::string>{high, first_mid, second_mid, low}));
}

TEST(Server, SubmitWithTheSameIdempotencyKeyReturnsTheSameJob) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const json a = c->result("job.submit", {{"case", small_case()}, {"idempotency_key", "run-42"}});
  const json b = c->result("job.submit", {{"case", small_case()}, {"idempotency_key", "run-42"}});
  const json other =
      c->result("job.submit", {{"case", small_case()}, {"idempotency_key", "run-43"}});
  EXPECT_EQ(a["job_id"], b["job_id"]);
  EXPECT_TRUE(a["created"].get<bool>());
  EXPECT_FALSE(b["created"].get<bool>());
  EXPECT_NE(other["job_id"], a["job_id"]);
  EXPECT_EQ(c->result("job.list")["jobs"].size(), 2u);
}

TEST(Server, ReconnectingWithAfterSeqContinuesWithoutGapOrDuplicate) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  std::string id;
  std::vector<json> events;
  {
    auto first = server.client();
    id = submit(*first, endless_case());
    first->result("job.subscribe", {{"job_id", id}, {"after_seq", 0}});
    int samples = 0;
    events = events_until(*first,
                          [&](const json& e) { return e["kind"] == "sample" && ++samples == 3; });
  }  // disconnected mid-run
  const std::int64_t seen = events.back()["seq"].get<std::int64_t>();
  auto second = server.client();
  wait_for_job(*second, id,
               [&](const json& j) { return j["latest_seq"].get<std::int64_t>() > seen + 3; });
  const json sub = second->result("job.subscribe", {{"job_id", id}, {"after_seq", seen}});
  EXPECT_GT(sub["latest_seq"].get<std::int64_t>(), seen + 3);
  auto more = events_until(*second, is_sample_after_zero);
  EXPECT_EQ(more.front()["seq"].get<std::int64_t>(), seen + 1);
  second->result("job.cancel", {{"job_id", id}});
  for (auto& e : events_until(*second, is_final_state)) more.push_back(std::move(e));
  events.insert(events.end(), more.begin(), more.end());
  expect_contiguous(events);
  EXPECT_EQ(events.back()["state"], "cancelled");

  // Unsubscribing and subscribing again from 0 replays the whole stored stream.
  EXPECT_FALSE(second->result("job.unsubscribe", {{"job_id", id}})["subscribed"].get<bool>());
  second->result("job.subscribe", {{"job_id", id}, {"after_seq", 0}});
  const auto replay = events_until(*second, is_final_state);
  EXPECT_EQ(replay, events);
}

TEST(Server, DeletesFinishedJobsOnly) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const std::string done = submit(*c, small_case());
  wait_for_job(*c, done, [](const json& j) { return j["state"] == "succeeded"; });
  const std::string running = submit(*c, endless_case());
  wait_for_job(*c, running, [](const json& j) { return j["state"] == "running"; });

  EXPECT_EQ(error_code(c->call("job.delete", {{"job_id", running}})), 1007);
  EXPECT_TRUE(c->result("job.delete", {{"job_id", done}})["deleted"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "jobs" / done));
  EXPECT_EQ(error_code(c->call("job.get", {{"job_id", done}})), 1005);
  EXPECT_EQ(error_code(c->call("snapshot.list", {{"job_id", done}})), 1005);
  EXPECT_EQ(error_code(c->call("job.get", {{"job_id", "job-999"}})), 1002);
  EXPECT_EQ(error_code(c->call("job.get", {{"job_id", "nonsense"}})), 1002);
  const json list = c->result("job.list", {{"state", "running"}});
  ASSERT_EQ(list["jobs"].size(), 1u);
  EXPECT_EQ(list["jobs"][0]["job_id"], running);
  c->result("job.cancel", {{"job_id", running}});
}

TEST(Server, AnswersBadInputAndKeepsServing) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto bystander = server.client();

  RpcClient c("127.0.0.1", server.port());
  EXPECT_EQ(error_code(c.call("server.status")), 1001) << "nothing before hello";
  EXPECT_EQ(error_code(c.call("job.list")), 1001);
  EXPECT_EQ(error_code(c.call("hello", {{"token", "wrong"}, {"protocol", 1}})), 1001);
  EXPECT_EQ(error_code(c.call("job.list")), 1001) << "a wrong token authenticates nothing";
  EXPECT_EQ(error_code(c.call("hello", {{"token", server.token()}, {"protocol", 2}})), 1009);
  EXPECT_EQ(error_code(c.call("hello", {{"token", server.token()}})), -32602);

  c.send_raw("this is not json\n");
  auto garbage = c.read();
  ASSERT_TRUE(garbage);
  const auto& g = std::get<protocol::Response>(*garbage);
  EXPECT_EQ(error_code(g), -32700);
  EXPECT_TRUE(g.id.is_null());

  c.hello(server.token());
  EXPECT_EQ(error_code(c.call("no.such.method")), -32601);
  const auto bad_params = c.call("job.subscribe", {{"job_id", "job-1"}, {"after_seq", "x"}});
  EXPECT_EQ(error_code(bad_params), -32602);
  EXPECT_EQ(bad_params.error->data["path"], "/after_seq");
  EXPECT_EQ(c.call("job.get").error->data["path"], "/job_id");

  json bad = small_case();
  bad["dx"] = -1;
  const auto invalid = c.call("job.submit", {{"case", bad}});
  EXPECT_EQ(error_code(invalid), 1004);
  EXPECT_EQ(invalid.error->data["path"], "/dx");
  EXPECT_NE(invalid.error->message.find("/dx"), std::string::npos);
  bad = small_case();
  bad["fluid"]["nu"] = "thick";
  EXPECT_EQ(c.call("job.submit", {{"case", bad}}).error->data["path"], "/fluid/nu");
  EXPECT_EQ(c.result("job.list")["jobs"].size(), 0u) << "no invalid case was queued";

  c.send_raw(R"({"jsonrpc":"2.0","id":99,"method":"hello","params":)" + std::string(100000, '[') +
             std::string(100000, ']') + "}\n");
  auto deep = c.read();
  ASSERT_TRUE(deep);
  EXPECT_EQ(error_code(std::get<protocol::Response>(*deep)), 1006);

  // A notification gets no reply: the next message is the answer to the request after it.
  c.send_raw(R"({"jsonrpc":"2.0","method":"server.status"})"
             "\n");
  EXPECT_EQ(c.result("server.status")["server"], "sphd") << "the connection still works";

  RpcClient flood("127.0.0.1", server.port());
  flood.send_raw(std::string((1 << 20) + 100, 'a'));  // no newline, over 1 MiB
  auto too_long = flood.read();
  ASSERT_TRUE(too_long);
  EXPECT_EQ(error_code(std::get<protocol::Response>(*too_long)), 1006);
  EXPECT_TRUE(flood.closed_within(Seconds(10)));

  EXPECT_EQ(bystander->result("server.status")["server"], "sphd");
  EXPECT_EQ(server.client()->result("server.status")["server"], "sphd");
}

TEST(Server, ServesSixtyFourClientsAtOnce) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  std::atomic<int> ok{0};
  std::vector<std::string> failures(64);
  std::vector<std::thread> threads;
  for (int i = 0; i < 64; ++i) {
    threads.emplace_back([&, i] {
      try {
        auto c = server.client();
        const json s = c->result("server.status");
        if (s["connections"].get<int>() >= 1 && c->result("job.list")["jobs"].is_array()) ++ok;
      } catch (const std::exception& e) {
        failures[static_cast<std::size_t>(i)] = e.what();
      }
    });
  }
  for (auto& t : threads) t.join();
  EXPECT_EQ(ok.load(), 64) << *std::max_element(failures.begin(), failures.end());
}

TEST(Server, ClosesIdleConnectionsAndCapsConnectionsAndTheQueue) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.idle_timeout_s = 0.3;
  config.max_connections = 2;
  config.max_queued_jobs = 1;
  LiveServer server(config);
  {
    RpcClient idle("127.0.0.1", server.port());
    EXPECT_TRUE(idle.closed_within(Seconds(10))) << "an idle connection is closed";
  }
  auto a = server.client();
  auto b = server.client();
  RpcClient refused("127.0.0.1", server.port());
  auto busy = refused.read();
  ASSERT_TRUE(busy);
  EXPECT_EQ(error_code(std::get<protocol::Response>(*busy)), 1008);
  EXPECT_TRUE(refused.closed_within(Seconds(10)));

  const std::string running = submit(*a, endless_case());
  b->result("job.subscribe", {{"job_id", running}, {"after_seq", 0}});  // keeps b open
  wait_for_job(*a, running, [](const json& j) { return j["state"] == "running"; });
  submit(*a, small_case());
  EXPECT_EQ(error_code(a->call("job.submit", {{"case", small_case()}})), 1003)
      << "the queue is full";
  a->result("job.cancel", {{"job_id", running}});
}

}  // namespace
}  // namespace sph::test
