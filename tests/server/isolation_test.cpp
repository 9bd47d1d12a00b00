// Jobs in their own processes, against the daemon in process and its real sph-worker children:
// workers killed with SIGKILL at seeded random moments resume with a contiguous stream and every
// sample once; a memory hog is stopped at its limit while another job finishes; cancel kills a
// worker still building its particles; a full disk fails the job cleanly; oversized cases are
// refused with kOverLimit and the JSON Pointer of the cause.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/mount.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <fstream>
#include <random>
#include <regex>
#include <thread>

#include "service_fixtures.hpp"

namespace sph::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;

std::string submit(RpcClient& c, const json& case_json) {
  return c.result("job.submit", {{"case", case_json}})["job_id"].get<std::string>();
}

// The pid of this process's sph-worker child running `job_id`, if any.
std::optional<pid_t> worker_of(const std::string& job_id) {
  for (const auto& entry : std::filesystem::directory_iterator("/proc")) {
    const std::string name = entry.path().filename().string();
    if (name.find_first_not_of("0123456789") != std::string::npos) continue;
    std::ifstream stat(entry.path() / "stat");
    std::string line;
    if (!std::getline(stat, line)) continue;
    const auto close = line.rfind(')');
    if (close == std::string::npos || line.find("(sph-worker)") == std::string::npos) continue;
    std::istringstream rest(line.substr(close + 2));
    char state = 0;
    pid_t ppid = 0;
    rest >> state >> ppid;
    if (ppid != ::getpid() || state == 'Z') continue;
    std::ifstream cmd(entry.path() / "cmdline");
    std::string args((std::istreambuf_iterator<char>(cmd)), std::istreambuf_iterator<char>());
    if (args.find("/" + job_id + std::string(1, '\0')) != std::string::npos) {
      return static_cast<pid_t>(std::stol(name));
    }
  }
  return std::nullopt;
}

std::optional<pid_t> wait_for_worker(const std::string& job_id, Seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto pid = worker_of(job_id)) return pid;
    std::this_thread::sleep_for(5ms);  // polling interval
  }
  return std::nullopt;
}

// A worker of `job_id` other than `last` (the one just killed may not be reaped yet).
std::optional<pid_t> next_worker(const std::string& job_id, pid_t last, Seconds timeout) {
  const auto deadline = std::chrono::steady_clock::now() + timeout;
  while (std::chrono::steady_clock::now() < deadline) {
    if (auto pid = worker_of(job_id); pid && *pid != last) return pid;
    std::this_thread::sleep_for(5ms);  // polling interval
  }
  return std::nullopt;
}

bool is_final(const json& job) {
  return job["state"] == "succeeded" || job["state"] == "failed" || job["state"] == "cancelled";
}

// The whole stream of a job, from seq 1 to its final state.
std::vector<json> all_events(const LiveServer& server, const std::string& job_id) {
  auto c = server.client();
  c->result("job.subscribe", {{"job_id", job_id}, {"after_seq", 0}});
  return events_until(*c, is_final_state, Seconds(60));
}

std::vector<double> sample_times(const std::vector<json>& events) {
  std::vector<double> t;
  for (const auto& e : events) {
    if (e["kind"] == "sample") t.push_back(e["t"].get<double>());
  }
  return t;
}

TEST(Isolation, WorkersKilledAtRandomMomentsResumeWithEverySampleOnce) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.workers = 2;
  config.max_attempts = 100;
  config.checkpoint_interval_s = 0.1;
  LiveServer server(config);
  auto c = server.client();
  // Long enough that 20 kills land before the end on an idle machine too (about 0.2 s each).
  const json case_json = taylor_green(0.05, 40.0);
  const std::string reference = submit(*c, case_json);
  const std::string victim = submit(*c, case_json);

  std::mt19937 rng(15);
  std::uniform_real_distribution<double> pause(0.02, 0.3);
  int kills = 0;
  pid_t last = -1;
  while (kills < 20) {
    const auto pid = next_worker(victim, last, Seconds(10));
    if (!pid) break;
    std::this_thread::sleep_for(Seconds(pause(rng)));
    if (::kill(*pid, SIGKILL) == 0) ++kills;
    last = *pid;
  }
  ASSERT_EQ(kills, 20) << "the job ended (or its worker never came) before 20 kills";

  const json done = wait_for_job(*c, victim, is_final, Seconds(120));
  ASSERT_EQ(done["state"], "succeeded") << done.dump();
  EXPECT_GE(done["resumes"].get<int>(), 1);
  const json ref = wait_for_job(*c, reference, is_final, Seconds(120));
  ASSERT_EQ(ref["state"], "succeeded") << ref.dump();

  const auto events = all_events(server, victim);
  expect_contiguous(events);
  const auto t = sample_times(events);
  const auto t_ref = sample_times(all_events(server, reference));
  // Every sample of the uninterrupted run, once, at the same time: a restart from a
  // checkpoint continues bit for bit (solver test Run.RestartFromACheckpoint...).
  EXPECT_EQ(t, t_ref);
  // The solver's own table agrees: one row per sample.
  std::ifstream csv(dir.path() / "jobs" / victim / "diagnostics.csv");
  std::size_t rows = 0;
  for (std::string line; std::getline(csv, line);) ++rows;
  EXPECT_EQ(rows, t.size() + 1);
}

TEST(Isolation, AJobWhoseWorkerKeepsDyingFailsAfterItsAttemptsWithTheReason) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.max_attempts = 2;
  LiveServer server(config);
  auto c = server.client();
  const std::string id = submit(*c, endless_case());
  pid_t last = -1;
  for (int k = 0; k < 2; ++k) {
    const auto pid = next_worker(id, last, Seconds(30));
    ASSERT_TRUE(pid) << "no new worker after kill " << k;
    std::this_thread::sleep_for(300ms);
    ASSERT_EQ(::kill(*pid, SIGKILL), 0);
    last = *pid;
  }
  const json job = wait_for_job(*c, id, is_final, Seconds(30));
  EXPECT_EQ(job["state"], "failed");
  EXPECT_NE(job.value("error", "").find("2 attempt(s) crashed"), std::string::npos) << job.dump();
  EXPECT_NE(job.value("error", "").find("signal 9"), std::string::npos) << job.dump();
  EXPECT_EQ(c->result("server.status")["server"], "sphd");
  expect_contiguous(all_events(server, id));
}

TEST(Isolation, MemoryHogIsStoppedAtItsLimitWhileAnotherJobFinishes) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.workers = 2;
  config.max_job_memory = std::uint64_t{768} << 20;
  ::setenv("SPH_WORKER_TEST_HOG", "hog", 1);
  LiveServer server(config);
  auto c = server.client();
  json hog_case = small_case();
  hog_case["name"] = "hog";
  const std::string hog = submit(*c, hog_case);
  const std::string fine = submit(*c, small_case());
  const json h = wait_for_job(*c, hog, is_final, Seconds(60));
  const json f = wait_for_job(*c, fine, is_final, Seconds(60));
  ::unsetenv("SPH_WORKER_TEST_HOG");
  EXPECT_EQ(h["state"], "failed");
  EXPECT_NE(h.value("error", "").find("memory limit"), std::string::npos) << h.dump();
  EXPECT_EQ(f["state"], "succeeded") << f.dump();
  EXPECT_EQ(c->result("server.status")["server"], "sphd");
}

TEST(Isolation, CancelStopsAJobWhileItBuildsItsParticles) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  // About a million particles: seconds of lattice and neighbour building before step 0.
  const std::string id = submit(*c, taylor_green(0.001, 1.0));
  const auto pid = wait_for_worker(id, Seconds(30));
  ASSERT_TRUE(pid);
  std::this_thread::sleep_for(200ms);
  const auto asked = std::chrono::steady_clock::now();
  c->result("job.cancel", {{"job_id", id}});
  const json job = wait_for_job(*c, id, is_final, Seconds(10));
  const double took =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - asked).count();
  EXPECT_EQ(job["state"], "cancelled");
  EXPECT_LT(took, 2.0);
  EXPECT_FALSE(worker_of(id)) << "the worker still runs";
  for (const auto& e : all_events(server, id)) {
    EXPECT_EQ(e["kind"], "state") << "the run had started: " << e.dump();
  }
}

TEST(Isolation, OversizedCasesAreRefusedNamingTheLimitAndThePath) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  const auto r = c->call("job.submit", {{"case", taylor_green(1e-6, 1.0)}});
  ASSERT_TRUE(r.error);
  EXPECT_EQ(r.error->code, 1010);
  EXPECT_EQ(r.error->data["path"], "/dx");
  EXPECT_EQ(r.error->data["what"], "particles");
  EXPECT_NE(r.error->message.find("particles"), std::string::npos) << r.error->message;
  EXPECT_GT(r.error->data["estimate"].get<double>(), 1e11);

  json many = small_case();
  many["output"]["every"] = 1e-9;
  const auto s = c->call("job.submit", {{"case", many}});
  ASSERT_TRUE(s.error);
  EXPECT_EQ(s.error->code, 1010);
  EXPECT_EQ(s.error->data["path"], "/output/every");
  EXPECT_TRUE(c->result("job.list")["jobs"].empty());
}

TEST(Isolation, AJobPastItsWallTimeLimitFails) {
  TempDir dir;
  auto config = test_config(dir.path());
  config.max_job_seconds = 1.0;
  LiveServer server(config);
  auto c = server.client();
  const std::string id = submit(*c, endless_case());
  const json job = wait_for_job(*c, id, is_final, Seconds(30));
  EXPECT_EQ(job["state"], "failed");
  EXPECT_EQ(job.value("error", "").rfind("time limit", 0), 0u) << job.dump();
  EXPECT_FALSE(worker_of(id));
}

TEST(Isolation, ALongValidationDoesNotDelayOtherClients) {
  TempDir dir;
  LiveServer server(test_config(dir.path()));
  // A polygon of 36 000 vertices: its self-intersection check takes a while.
  json polygon_case = small_case();
  json points = json::array();
  constexpr int kVertices = 36000;
  for (int i = 0; i < kVertices; ++i) {
    const double a = 2.0 * M_PI * i / kVertices;
    // Six decimals keep the request under the 1 MiB line limit.
    const auto round6 = [](double x) { return std::round(x * 1e6) / 1e6; };
    points.push_back({round6(0.5 + 0.1 * std::cos(a)), round6(0.5 + 0.1 * std::sin(a))});
  }
  polygon_case["bodies"] = {{{"name", "disc"}, {"shape", "polygon"}, {"points", points}}};
  auto a = server.client();
  auto b = server.client();
  const auto sent = std::chrono::steady_clock::now();
  a->send_raw(json({{"jsonrpc", "2.0"},
                    {"id", 1},
                    {"method", "job.submit"},
                    {"params", {{"case", polygon_case}}}})
                  .dump() +
              "\n");
  double worst = 0;
  for (int i = 0; i < 10; ++i) {
    const auto t0 = std::chrono::steady_clock::now();
    b->result("server.status");
    worst = std::max(worst,
                     std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count());
  }
  const auto reply = a->read(Seconds(60));
  const double validation =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - sent).count();
  ASSERT_TRUE(reply);
  const auto* response = std::get_if<protocol::Response>(&*reply);
  ASSERT_TRUE(response);
  if (response->error) {
    EXPECT_NE(response->error->code, 1006) << response->error->message;
  }
  EXPECT_LT(worst, 0.05) << "server.status waited for another client's validation";
  // The check means something only when the validation is slower than the bound.
  EXPECT_GT(validation, 0.05);
}

// A tmpfs of its own, unmounted with the object.
class SmallDisk {
 public:
  explicit SmallDisk(const std::filesystem::path& at) : at_(at) {
    std::filesystem::create_directories(at_);
    mounted_ = ::mount("tmpfs", at_.c_str(), "tmpfs", 0, "size=16m") == 0;
  }
  SmallDisk(const SmallDisk&) = delete;
  SmallDisk& operator=(const SmallDisk&) = delete;
  ~SmallDisk() {
    if (mounted_) ::umount2(at_.c_str(), MNT_DETACH);
  }
  bool mounted() const { return mounted_; }

 private:
  std::filesystem::path at_;
  bool mounted_ = false;
};

TEST(Isolation, AFullDiskFailsTheJobAndTheServiceRecovers) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  TempDir dir;
  SmallDisk disk(dir.path() / "disk");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  const auto data = dir.path() / "disk" / "data";
  std::string kept;
  {
    LiveServer server(test_config(data));
    auto c = server.client();
    // About 100 snapshots, well within the disk when the job is admitted.
    json filling = taylor_green(0.05, 5.0);
    filling["output"]["snapshot_every"] = 0.05;
    const std::string id = submit(*c, filling);
    ASSERT_TRUE(wait_for_worker(id, Seconds(30)));
    wait_for_job(*c, id, [](const json& j) { return j["latest_seq"].get<int>() > 5; });
    // Something else fills the disk while the job runs.
    const auto filler = dir.path() / "disk" / "filler";
    {
      std::ofstream out(filler, std::ios::binary);
      const std::string block(1 << 16, 'x');
      while (out.write(block.data(), block.size())) {
      }
    }
    std::this_thread::sleep_for(1500ms);  // the job meets the full disk meanwhile
    std::filesystem::remove(filler);
    const json job = wait_for_job(*c, id, is_final, Seconds(30));
    EXPECT_EQ(job["state"], "failed");
    EXPECT_TRUE(std::regex_search(job.value("error", ""), std::regex("space|full"))) << job.dump();
    for (const auto& f : std::filesystem::directory_iterator(data / "jobs" / id)) {
      EXPECT_NE(f.path().extension(), ".tmp") << f.path();
    }
    EXPECT_TRUE(c->result("job.delete", {{"job_id", id}})["deleted"].get<bool>());
    kept = submit(*c, small_case());
    EXPECT_EQ(wait_for_job(*c, kept, is_final)["state"], "succeeded");
  }
  LiveServer again(test_config(data));
  auto c = again.client();
  const auto jobs = c->result("job.list")["jobs"];
  ASSERT_EQ(jobs.size(), 1u);
  EXPECT_EQ(jobs[0]["job_id"], kept);
  EXPECT_EQ(jobs[0]["state"], "succeeded");
}

// Only the job folders on the small disk: the worker's own writes fail (the store still works).
TEST(Isolation, AFullJobsFolderFailsTheJobWithTheWriteError) {
  if (::geteuid() != 0) GTEST_SKIP() << "mounting a small tmpfs needs root";
  TempDir dir;
  SmallDisk disk(dir.path() / "jobs");
  if (!disk.mounted()) GTEST_SKIP() << "cannot mount a tmpfs here: " << std::strerror(errno);
  LiveServer server(test_config(dir.path()));
  auto c = server.client();
  json filling = taylor_green(0.05, 5.0);
  filling["output"]["snapshot_every"] = 0.05;
  const std::string id = submit(*c, filling);
  ASSERT_TRUE(wait_for_worker(id, Seconds(30)));
  {
    std::ofstream out(dir.path() / "jobs" / "filler", std::ios::binary);
    const std::string block(1 << 16, 'x');
    while (out.write(block.data(), block.size())) {
    }
  }
  const json job = wait_for_job(*c, id, is_final, Seconds(30));
  EXPECT_EQ(job["state"], "failed");
  EXPECT_NE(job.value("error", "").find("No space left on device"), std::string::npos)
      << job.dump();
  for (const auto& f : std::filesystem::directory_iterator(dir.path() / "jobs" / id)) {
    EXPECT_NE(f.path().extension(), ".tmp") << f.path();
  }
  EXPECT_TRUE(c->result("job.delete", {{"job_id", id}})["deleted"].get<bool>());
  EXPECT_FALSE(std::filesystem::exists(dir.path() / "jobs" / id));
}

}  // namespace
}  // namespace sph::test
