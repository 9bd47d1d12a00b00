// sphd --executor slurm against the one-node Slurm of scripts/slurm-local.sh (started and
// stopped around these tests by the CTest fixture in CMakeLists.txt): two jobs with streams equal
// to the local executor's, job.cancel reaching scancel, scancel from outside recorded as
// cancelled, a batch job that sbatch refuses (the job fails with Slurm's reason), scontrol
// requeue and slurmd killed mid-job (Slurm requeues the batch job, which resumes from its
// checkpoint), sphd killed with -9 mid-job (it re-attaches; no second batch job), and a job
// cancelled before its re-attach (its batch job is cancelled too).
#include <gtest/gtest.h>
#include <signal.h>

#include <chrono>
#include <fstream>
#include <functional>
#include <sstream>
#include <thread>

#include "service_fixtures.hpp"
#include "sph/server/command.hpp"
#include "sphd_process.hpp"

namespace sph::test {
namespace {

using nlohmann::json;
using namespace std::chrono_literals;
using Clock = std::chrono::steady_clock;
using sph::server::run_command;

const std::filesystem::path kSlurmDir = [] {
  const char* d = std::getenv("SPH_SLURM_DIR");
  return std::filesystem::path(d != nullptr ? d : "/var/tmp/sph-slurm-local");
}();

std::string read_line(const std::filesystem::path& file) {
  std::ifstream in(file);
  std::string s;
  std::getline(in, s);
  return s;
}

std::unique_ptr<RpcClient> connect(const SphdProcess& p, const std::filesystem::path& data) {
  auto c = std::make_unique<RpcClient>("127.0.0.1", p.port());
  c->hello(read_line(data / "token"));
  return c;
}

std::vector<std::string> slurm_args(std::vector<std::string> more = {}) {
  std::vector<std::string> a = {"--executor", "slurm", "--checkpoint-interval", "0.5"};
  a.insert(a.end(), more.begin(), more.end());
  return a;
}

// Batch jobs named `name` in squeue: "ID STATE" each.
std::vector<std::string> squeue(const std::string& name) {
  const auto r = run_command({"squeue", "-h", "-n", name, "-o", "%i %T"});
  EXPECT_TRUE(r.ok()) << r.message();
  std::vector<std::string> jobs;
  std::istringstream in(r.out);
  for (std::string l; std::getline(in, l);) jobs.push_back(l);
  return jobs;
}

// Polls `ok` every 100 ms until it holds; fails the test after `timeout`.
bool eventually(const std::function<bool()>& ok, Seconds timeout, const std::string& what) {
  const auto deadline = Clock::now() + std::chrono::duration_cast<Clock::duration>(timeout);
  while (Clock::now() < deadline) {
    if (ok()) return true;
    std::this_thread::sleep_for(100ms);
  }
  ADD_FAILURE() << "not within " << timeout.count() << " s: " << what;
  return false;
}

std::string submit(RpcClient& c, const json& case_json) {
  return c.result("job.submit", {{"case", case_json}})["job_id"].get<std::string>();
}

// The whole stream of a job that has ended.
std::vector<json> stream(RpcClient& c, const std::string& job) {
  c.result("job.subscribe", {{"job_id", job}, {"after_seq", 0}});
  return events_until(c, is_final_state, Seconds(60));
}

// What a stream says of the run itself: every event but progress (whose count follows the wall
// clock), without its job id and number.
std::vector<json> run_content(const std::vector<json>& events) {
  std::vector<json> out;
  for (json e : events) {
    if (e["kind"] == "progress") continue;
    e.erase("job_id");
    e.erase("seq");
    out.push_back(std::move(e));
  }
  return out;
}

// The paths that result.list gives.
std::vector<std::string> result_paths(RpcClient& c, const std::string& job) {
  std::vector<std::string> paths;
  for (const auto& f : c.result("result.list", {{"job_id", job}})["files"]) {
    paths.push_back(f["path"].get<std::string>());
  }
  return paths;
}

// The job's Slurm batch job, from squeue once it is listed running.
std::string running_batch_job(const std::string& job) {
  std::string id;
  eventually(
      [&] {
        for (const auto& l : squeue(job)) {
          if (l.ends_with(" RUNNING")) id = l.substr(0, l.find(' '));
        }
        return !id.empty();
      },
      Seconds(90), job + " running in squeue");
  return id;
}

TEST(Slurm, TwoJobsStreamContiguouslyAndAsTheLocalExecutors) {
  const json c0 = taylor_green(0.05, 0.4);
  TempDir dir;
  std::vector<json> local;
  std::vector<std::string> local_files;
  {
    SphdProcess sphd(dir.path() / "local");
    auto c = connect(sphd, dir.path() / "local");
    const auto job = submit(*c, c0);
    local = stream(*c, job);
    local_files = result_paths(*c, job);
  }
  ASSERT_FALSE(local.empty());
  ASSERT_EQ(local.back()["state"], "succeeded");

  const auto data = dir.path() / "slurm";
  SphdProcess sphd(data, slurm_args());
  auto c = connect(sphd, data);
  const std::vector<std::string> jobs = {submit(*c, c0), submit(*c, c0)};
  bool listed = false;
  eventually(
      [&] {
        listed = listed || !squeue(jobs[0]).empty() || !squeue(jobs[1]).empty();
        for (const auto& j : jobs) {
          const auto s = c->result("job.get", {{"job_id", j}})["state"];
          if (s == "queued" || s == "running") return false;
        }
        return true;
      },
      Seconds(180), "both jobs end");
  EXPECT_TRUE(listed) << "the jobs went through Slurm";
  for (const auto& j : jobs) {
    SCOPED_TRACE(j);
    const auto events = stream(*c, j);
    expect_contiguous(events);
    EXPECT_EQ(events.back()["state"], "succeeded");
    EXPECT_EQ(run_content(events), run_content(local))
        << "the same samples, snapshots and states as from the local executor";
    EXPECT_EQ(result_paths(*c, j), local_files) << "the same result files";
    const json record = json::parse(std::ifstream(data / "jobs" / j / ".slurm" / "slurm.json"));
    EXPECT_FALSE(record["slurm_job"].get<std::string>().empty());
  }
}

TEST(Slurm, JobCancelLeavesSqueueAndEndsCancelled) {
  TempDir dir;
  SphdProcess sphd(dir.path(), slurm_args());
  auto c = connect(sphd, dir.path());
  const auto job = submit(*c, endless_case());
  running_batch_job(job);
  c->result("job.cancel", {{"job_id", job}});
  eventually(
      [&] {
        return c->result("job.get", {{"job_id", job}})["state"] == "cancelled" &&
               squeue(job).empty();
      },
      Seconds(60), "cancelled and out of squeue");
  EXPECT_TRUE(c->result("job.get", {{"job_id", job}})["error"].is_null())
      << "cancelled through the protocol: no other reason";
}

TEST(Slurm, ScancelFromOutsideIsRecordedAsCancelledWithTheReason) {
  TempDir dir;
  SphdProcess sphd(dir.path(), slurm_args());
  auto c = connect(sphd, dir.path());
  const auto job = submit(*c, endless_case());
  const auto batch = running_batch_job(job);
  const auto cancelled = run_command({"scancel", batch});
  ASSERT_TRUE(cancelled.ok()) << cancelled.message();
  const json j = wait_for_job(
      *c, job, [](const json& r) { return r["state"] != "running"; }, Seconds(60));
  EXPECT_EQ(j["state"], "cancelled");
  EXPECT_NE(j.value("error", std::string()).find("cancelled in Slurm"), std::string::npos)
      << j.dump();
  EXPECT_NE(j.value("error", std::string()).find(batch), std::string::npos) << j.dump();
}

TEST(Slurm, ABatchJobThatSlurmRefusesFailsTheJobWithSbatchsReason) {
  TempDir dir;
  SphdProcess sphd(dir.path(), slurm_args({"--slurm-partition", "no-such-partition"}));
  auto c = connect(sphd, dir.path());
  const auto job = submit(*c, small_case());
  const json j = wait_for_job(
      *c, job, [](const json& r) { return r["state"] != "queued" && r["state"] != "running"; },
      Seconds(60));
  EXPECT_EQ(j["state"], "failed");
  const auto error = j.value("error", std::string());
  EXPECT_NE(error.find("sbatch refused the job"), std::string::npos) << error;
  EXPECT_NE(error.find("partition"), std::string::npos) << "Slurm's own reason: " << error;
}

// An administrator's requeue: the batch job stops (SIGTERM: the worker checkpoints), waits in
// the queue, runs again and resumes; sphd notes the requeue with Slurm's reason and the stream
// goes on without a gap.
TEST(Slurm, ScontrolRequeueResumesTheJobFromItsCheckpoint) {
  TempDir dir;
  SphdProcess sphd(dir.path(), slurm_args());
  auto c = connect(sphd, dir.path());
  const auto job = submit(*c, endless_case());
  const auto batch = running_batch_job(job);
  wait_for_job(
      *c, job, [](const json& j) { return !j["checkpoint"].is_null(); }, Seconds(60));
  const auto requeue = run_command({"scontrol", "requeue", batch});
  ASSERT_TRUE(requeue.ok()) << requeue.message();
  const json resumed = wait_for_job(
      *c, job, [](const json& j) { return j["resumes"].get<int>() >= 1; }, Seconds(120));
  EXPECT_EQ(resumed["state"], "running");
  c->result("job.cancel", {{"job_id", job}});
  const auto events = stream(*c, job);
  expect_contiguous(events);
  EXPECT_EQ(events.back()["state"], "cancelled");
  const json record =
      json::parse(std::ifstream(dir.path() / "jobs" / job / ".slurm" / "slurm.json"));
  EXPECT_EQ(record["slurm_job"], batch);
  EXPECT_FALSE(record["requeues"].empty()) << record.dump();
}

// Without its slurmd the node stops answering; after SlurmdTimeout slurmctld marks it down and
// requeues the batch job (sphd submits with --requeue, since a requeued run resumes from its
// checkpoint), and slurmd, once back, ends the old run. The batch job runs again and resumes
// from its checkpoint; the stream stays contiguous. (The job runs until cancelled, so that the
// node's ~25 s of silence always falls in the middle of it, however fast the machine.)
TEST(Slurm, SlurmdKilledMidJobRequeuesTheJobWhichResumesFromItsCheckpoint) {
  TempDir dir;
  SphdProcess sphd(dir.path(), slurm_args());
  auto c = connect(sphd, dir.path());
  const auto job = submit(*c, endless_case());
  const auto batch = running_batch_job(job);
  wait_for_job(
      *c, job, [](const json& j) { return !j["checkpoint"].is_null(); }, Seconds(60));
  const auto slurmd = std::stoi(read_line(kSlurmDir / "run" / "slurmd.pid"));
  ASSERT_EQ(::kill(slurmd, SIGKILL), 0);
  eventually(
      [&] {
        const auto q = squeue(job);
        return q.size() == 1 && q[0] == batch + " PENDING";
      },
      Seconds(120), "the batch job requeued once the node is down");
  const auto restart = run_command({"scripts/slurm-local.sh", "start"}, 120.0);
  ASSERT_TRUE(restart.ok()) << restart.message();
  const json resumed = wait_for_job(
      *c, job, [](const json& j) { return j["resumes"].get<int>() >= 1; }, Seconds(120));
  EXPECT_EQ(resumed["state"], "running");
  EXPECT_EQ(squeue(job), std::vector<std::string>{batch + " RUNNING"})
      << "the same batch job runs again";
  // A sample or two after the resume, then the end.
  const auto seq = resumed["latest_seq"].get<std::int64_t>();
  wait_for_job(
      *c, job, [&](const json& j) { return j["latest_seq"].get<std::int64_t>() > seq + 2; },
      Seconds(60));
  c->result("job.cancel", {{"job_id", job}});
  const auto events = stream(*c, job);
  expect_contiguous(events);
  EXPECT_EQ(events.back()["state"], "cancelled");
  const json record =
      json::parse(std::ifstream(dir.path() / "jobs" / job / ".slurm" / "slurm.json"));
  EXPECT_EQ(record["slurm_job"], batch) << "the same batch job, requeued";
  EXPECT_FALSE(record["requeues"].empty()) << "sphd saw the requeue: " << record.dump();
  EXPECT_NE(sphd.output().find("Slurm requeued batch job " + batch), std::string::npos);
}

TEST(Slurm, SphdKilledMidJobReattachesWithoutASecondBatchJob) {
  TempDir dir;
  const auto data = dir.path() / "data";
  std::string job, batch;
  std::vector<json> events;
  {
    SphdProcess sphd(data, slurm_args());
    auto c = connect(sphd, data);
    job = submit(*c, taylor_green(0.05, 15.0));
    c->result("job.subscribe", {{"job_id", job}, {"after_seq", 0}});
    batch = running_batch_job(job);
    events = events_until(*c, [](const json& e) { return e["kind"] == "sample" && e["t"] > 0.5; });
    sphd.signal(SIGKILL);
    EXPECT_EQ(sphd.wait(Seconds(30)), -SIGKILL);
  }
  EXPECT_EQ(squeue(job), std::vector<std::string>{batch + " RUNNING"})
      << "the batch job runs on without sphd";
  SphdProcess sphd(data, slurm_args());
  auto c = connect(sphd, data);
  c->result("job.subscribe", {{"job_id", job}, {"after_seq", events.back()["seq"]}});
  std::size_t most = 0;
  const auto rest = events_until(
      *c,
      [&](const json& e) {
        most = std::max(most, squeue(job).size());
        return is_final_state(e);
      },
      Seconds(120));
  events.insert(events.end(), rest.begin(), rest.end());
  expect_contiguous(events);
  EXPECT_EQ(events.back()["state"], "succeeded");
  EXPECT_LE(most, 1u) << "never a second batch job for the job";
  const json j = c->result("job.get", {{"job_id", job}});
  EXPECT_EQ(j["resumes"], 0) << "followed to its end, never restarted";
  const json record = json::parse(std::ifstream(data / "jobs" / job / ".slurm" / "slurm.json"));
  EXPECT_EQ(record["slurm_job"], batch);
  EXPECT_NE(sphd.output().find("re-attached to Slurm batch job " + batch), std::string::npos);
}

}  // namespace
}  // namespace sph::test

namespace sph::test {
namespace {

// A job left running in Slurm by a killed sphd and cancelled before the new sphd follows it
// again (here: it restarts with room for one batch job, so the second waits): its batch job is
// cancelled too, not left running unwatched.
TEST(Slurm, AJobCancelledBeforeItsReattachLeavesSqueue) {
  TempDir dir;
  const auto data = dir.path() / "data";
  std::vector<std::string> jobs;
  {
    SphdProcess sphd(data, slurm_args({"--slurm-jobs", "2"}));
    auto c = connect(sphd, data);
    jobs = {submit(*c, endless_case()), submit(*c, endless_case())};
    for (const auto& j : jobs) running_batch_job(j);
    sphd.signal(SIGKILL);
    EXPECT_EQ(sphd.wait(Seconds(30)), -SIGKILL);
  }
  SphdProcess sphd(data, slurm_args({"--slurm-jobs", "1"}));
  auto c = connect(sphd, data);
  std::string followed, waiting;
  eventually(
      [&] {
        const auto out = sphd.output();
        for (const auto& j : jobs) {
          if (out.find(j + ": re-attached") != std::string::npos) followed = j;
        }
        return !followed.empty();
      },
      Seconds(30), "one job re-attached");
  waiting = followed == jobs[0] ? jobs[1] : jobs[0];
  EXPECT_EQ(squeue(waiting).size(), 1u) << "its batch job still runs";
  EXPECT_EQ(c->result("job.cancel", {{"job_id", waiting}})["state"], "cancelled");
  eventually([&] { return squeue(waiting).empty(); }, Seconds(60), waiting + " out of squeue");
  c->result("job.cancel", {{"job_id", followed}});
  wait_for_job(
      *c, followed, [](const json& j) { return j["state"] == "cancelled"; }, Seconds(60));
  eventually([&] { return squeue(followed).empty(); }, Seconds(60), followed + " out of squeue");
}

}  // namespace
}  // namespace sph::test
