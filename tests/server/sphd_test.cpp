// The sphd executable: its data folder (token mode 0600, endpoint, --token-file), kill -9 in
// the middle of a run (every accepted job survives, the running one resumes from its
// checkpoint, the stream stays contiguous), and SIGTERM (checkpoint, exit 0 within seconds,
// resume at the next start).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/stat.h>

#include <fstream>
#include <set>

#include "service_fixtures.hpp"
#include "sphd_process.hpp"

namespace sph::test {
namespace {

using nlohmann::json;

std::string read_token(const std::filesystem::path& data) {
  std::ifstream in(data / "token");
  std::string token;
  std::getline(in, token);
  return token;
}

std::unique_ptr<RpcClient> connect(const SphdProcess& p, const std::string& token) {
  auto c = std::make_unique<RpcClient>("127.0.0.1", p.port());
  c->hello(token);
  return c;
}

TEST(Sphd, CreatesAPrivateTokenOnceAndHonoursTokenFile) {
  TempDir dir;
  const auto data = dir.path() / "data";
  std::string token;
  {
    SphdProcess sphd(data);
    struct stat st {};
    ASSERT_EQ(::stat((data / "token").c_str(), &st), 0);
    EXPECT_EQ(st.st_mode & 0777, 0600u);
    token = read_token(data);
    EXPECT_GE(token.size(), 32u);
    EXPECT_NO_THROW(connect(sphd, token));
    sphd.signal(SIGTERM);
    EXPECT_EQ(sphd.wait(Seconds(30)), 0);
    EXPECT_FALSE(std::filesystem::exists(data / "endpoint"))
        << "a stopped daemon leaves no endpoint";
  }
  {
    SphdProcess again(data);
    EXPECT_EQ(read_token(data), token) << "the token is created once";
    std::ifstream endpoint(data / "endpoint");
    std::string text;
    std::getline(endpoint, text);
    EXPECT_EQ(text, "127.0.0.1:" + std::to_string(again.port()));
  }
  const auto file = dir.path() / "my-token";
  std::ofstream(file) << "from-a-file\n";
  SphdProcess custom(dir.path() / "other", {"--token-file", file.string()});
  EXPECT_NO_THROW(connect(custom, "from-a-file"));
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "other" / "token"))
      << "with --token-file no token is generated";
  RpcClient wrong("127.0.0.1", custom.port());
  EXPECT_EQ(wrong.call("hello", {{"token", token}, {"protocol", 1}}).error->code, 1001)
      << "another daemon's token is refused";
}

TEST(Sphd, ReadsItsOptionsFromAConfigFileAndTheCommandLineWins) {
  TempDir dir;
  const auto token = dir.path() / "token-from-config";
  std::ofstream(token) << "configured\n";
  const auto conf = dir.path() / "sphd.conf";
  // The shipped file (every option at its default; listen 127.0.0.1:7878), then what a user adds.
  std::ifstream shipped("deploy/sphd.conf");
  ASSERT_TRUE(shipped) << "run from the project root";
  std::ofstream(conf) << shipped.rdbuf() << "token-file = \"" << token.string()
                      << "\"\nworkers = 3\n";
  SphdProcess sphd(dir.path() / "data", {"--config", conf.string(), "--workers", "2"});
  EXPECT_NE(sphd.port(), 7878) << "--listen on the command line beats the file's";
  RpcClient c("127.0.0.1", sphd.port());
  c.hello("configured");  // token-file came from the file
  EXPECT_EQ(c.result("server.status")["workers"], 2) << "--workers beats the file's";

  std::ofstream(dir.path() / "bad.conf") << "wrokers = 2\n";
  const auto bad = dir.path() / "bad.conf";
  EXPECT_THROW(SphdProcess(dir.path() / "data2", {"--config", bad.string()}), std::exception)
      << "an unknown key in the file is an error";
}

TEST(Sphd, ResumesAfterKill9WithTheStreamContiguous) {
  TempDir dir;
  const auto data = dir.path() / "data";
  std::string token, job;
  std::vector<std::string> queued;
  std::vector<json> events;
  {
    SphdProcess sphd(data, {"--checkpoint-interval", "0.5"});
    token = read_token(data);
    auto c = connect(sphd, token);
    job = c->result("job.submit", {{"case", taylor_green(0.05, 5.0)}})["job_id"];
    for (int i = 0; i < 2; ++i) {
      queued.push_back(c->result("job.submit", {{"case", small_case()}})["job_id"]);
    }
    c->result("job.subscribe", {{"job_id", job}, {"after_seq", 0}});
    const json before =
        wait_for_job(*c, job, [](const json& j) { return !j["checkpoint"].is_null(); });
    ASSERT_EQ(before["state"], "running") << "the job must still run when it is killed";
    // Kill once a sample after the checkpoint is stored (and seen): the resumed run computes it
    // again, and it must not be sent twice.
    const double checkpoint_t = before["checkpoint"]["t"].get<double>();
    events = events_until(*c, [&](const json& e) {
      return e["kind"] == "sample" && e["t"].get<double>() > checkpoint_t;
    });
    sphd.signal(SIGKILL);
    EXPECT_EQ(sphd.wait(Seconds(30)), -SIGKILL);
  }
  SphdProcess sphd(data, {"--checkpoint-interval", "0.5"});
  auto c = connect(sphd, token);
  const json list = c->result("job.list");
  std::set<std::string> ids;
  for (const auto& j : list["jobs"]) ids.insert(j["job_id"].get<std::string>());
  EXPECT_TRUE(ids.contains(job));
  for (const auto& q : queued)
    EXPECT_TRUE(ids.contains(q)) << q << " was accepted before the crash";

  c->result("job.subscribe", {{"job_id", job}, {"after_seq", events.back()["seq"]}});
  for (auto& e : events_until(*c, is_final_state)) events.push_back(std::move(e));
  expect_contiguous(events);
  EXPECT_EQ(events.back()["state"], "succeeded");
  const json after = c->result("job.get", {{"job_id", job}});
  EXPECT_EQ(after["resumes"], 1) << "resumed from its checkpoint, not started over";
  EXPECT_DOUBLE_EQ(after["progress"]["t"].get<double>(), 5.0);
  for (const auto& q : queued) {
    wait_for_job(*c, q, [](const json& j) { return j["state"] == "succeeded"; });
  }
}

TEST(Sphd, SigtermCheckpointsExitsZeroAndTheJobResumesAtTheNextStart) {
  TempDir dir;
  const auto data = dir.path() / "data";
  std::string token, job;
  {
    SphdProcess sphd(data, {"--checkpoint-interval", "600"});
    token = read_token(data);
    auto c = connect(sphd, token);
    job = c->result("job.submit", {{"case", endless_case()}})["job_id"];
    c->result("job.subscribe", {{"job_id", job}, {"after_seq", 0}});
    events_until(*c, [](const json& e) { return e["kind"] == "sample" && e["t"] > 0.1; });
    EXPECT_TRUE(c->result("job.get", {{"job_id", job}})["checkpoint"].is_null());
    const auto start = std::chrono::steady_clock::now();
    sphd.signal(SIGTERM);
    EXPECT_TRUE(c->closed_within(Seconds(20))) << "connections are closed";
    EXPECT_EQ(sphd.wait(Seconds(20)), 0) << sphd.output();
    EXPECT_LT(std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count(),
              10.0);
  }
  SphdProcess sphd(data);
  auto c = connect(sphd, token);
  const json resumed = wait_for_job(*c, job, [](const json& j) { return j["resumes"] == 1; });
  EXPECT_EQ(resumed["state"], "running");
  ASSERT_FALSE(resumed["checkpoint"].is_null()) << "SIGTERM wrote a checkpoint";
  EXPECT_GT(resumed["checkpoint"]["t"].get<double>(), 0.1);
  c->result("job.cancel", {{"job_id", job}});
  wait_for_job(*c, job, [](const json& j) { return j["state"] == "cancelled"; });
}

}  // namespace
}  // namespace sph::test
