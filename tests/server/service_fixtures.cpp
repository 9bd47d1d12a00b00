#include "service_fixtures.hpp"

#include <gtest/gtest.h>
#include <spdlog/sinks/null_sink.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <stdlib.h>

#include <cstdlib>
#include <fstream>
#include <stdexcept>

namespace sph::test {

using nlohmann::json;
using Clock = std::chrono::steady_clock;

TempDir::TempDir() {
  const char* tmp = std::getenv("TMPDIR");
  std::string pattern =
      std::string(tmp != nullptr && *tmp != '\0' ? tmp : "/tmp") + "/sph-service-test.XXXXXX";
  if (::mkdtemp(pattern.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  path_ = pattern;
}

TempDir::~TempDir() {
  std::error_code ec;
  std::filesystem::remove_all(path_, ec);
}

json taylor_green(double dx, double end_time) {
  std::ifstream in("cases/taylor_green.json");
  if (!in) throw std::runtime_error("cases/taylor_green.json not found: run from the project root");
  json c = json::parse(in);
  c["dx"] = dx;
  c["end_time"] = end_time;
  return c;
}

sph::server::ServerConfig test_config(const std::filesystem::path& data_dir) {
  sph::server::ServerConfig c;
  c.host = "127.0.0.1";
  c.port = 0;
  c.data_dir = data_dir;
  c.workers = 1;
  c.threads = 1;
  c.checkpoint_interval_s = 0.5;
  c.worker = SPH_WORKER_PATH;
  return c;
}

namespace {

std::shared_ptr<spdlog::logger> test_logger() {
  // SPH_TEST_LOG=debug shows the server's log on stderr.
  if (const char* level = std::getenv("SPH_TEST_LOG")) {
    auto log = std::make_shared<spdlog::logger>(
        "sphd-test", std::make_shared<spdlog::sinks::stderr_color_sink_mt>());
    log->set_level(spdlog::level::from_str(level));
    return log;
  }
  return std::make_shared<spdlog::logger>("sphd-test",
                                          std::make_shared<spdlog::sinks::null_sink_mt>());
}

}  // namespace

LiveServer::LiveServer(sph::server::ServerConfig config)
    : server_(std::make_unique<sph::server::Server>(std::move(config), test_logger())) {
  server_->start();
  thread_ = std::thread([this] { server_->run(); });
}

LiveServer::~LiveServer() {
  stop();
}

void LiveServer::stop() {
  if (!thread_.joinable()) return;
  server_->stop();
  thread_.join();
}

std::unique_ptr<RpcClient> LiveServer::client() const {
  auto c = std::make_unique<RpcClient>("127.0.0.1", port());
  c->hello(token());
  return c;
}

std::vector<json> events_until(RpcClient& c, const std::function<bool(const json&)>& done,
                               Seconds timeout) {
  std::vector<json> events;
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (Clock::now() < deadline) {
    auto n = c.next_notification(std::chrono::duration_cast<Seconds>(deadline - Clock::now()));
    if (!n) {
      ADD_FAILURE() << "the connection closed after " << events.size() << " events";
      return events;
    }
    if (n->method != "job.event") continue;
    events.push_back(n->params);
    if (done(n->params)) return events;
  }
  ADD_FAILURE() << "the awaited event did not come; " << events.size() << " events";
  return events;
}

json wait_for_job(RpcClient& c, const std::string& job_id,
                  const std::function<bool(const json&)>& ok, Seconds timeout) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  json job;
  while (Clock::now() < deadline) {
    job = c.result("job.get", {{"job_id", job_id}});
    if (ok(job)) return job;
    std::this_thread::sleep_for(
        std::chrono::milliseconds(20));  // polling interval, not a wait for an outcome
  }
  ADD_FAILURE() << "job " << job_id << " never reached the awaited condition; last: " << job.dump();
  return job;
}

void expect_contiguous(const std::vector<json>& events) {
  double last_t = -1.0;
  for (std::size_t i = 0; i < events.size(); ++i) {
    ASSERT_EQ(events[i]["seq"].get<std::int64_t>(), static_cast<std::int64_t>(i + 1))
        << events[i].dump();
    if (events[i]["kind"] == "sample") {
      const double t = events[i]["t"].get<double>();
      EXPECT_GT(t, last_t) << "sample times must strictly increase";
      last_t = t;
    }
  }
}

}  // namespace sph::test
