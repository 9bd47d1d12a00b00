// sphctl against a real sphd on an ephemeral port: every command with its --json output
// parsed, the exit codes (failed job, missing job, closed port, wrong token, invalid case,
// usage), watch across a daemon restart, fetch resuming an interrupted transfer, and validate
// on a passing and on a failing suite.
#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <fstream>
#include <regex>

#include "processes.hpp"
#include "service_fixtures.hpp"
#include "sph/client/client.hpp"
#include "sph/client/download.hpp"
#include "sph/sha256.hpp"

namespace sph::test {
namespace {

using nlohmann::json;

json json_of(const Result& r) {
  const json j = json::parse(r.out, nullptr, /*allow_exceptions=*/false);
  EXPECT_FALSE(j.is_discarded()) << "stdout is not one JSON document: " << r.out << r.err;
  return j;
}

// Listens on a loopback port for as long as it lives.
class PortHolder {
 public:
  explicit PortHolder(std::uint16_t port) : fd_(::socket(AF_INET, SOCK_STREAM | SOCK_CLOEXEC, 0)) {
    int one = 1;
    ::setsockopt(fd_, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_port = htons(port);
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    EXPECT_EQ(::bind(fd_, reinterpret_cast<const sockaddr*>(&a), sizeof a), 0) << port;
    ::listen(fd_, 1);
  }
  PortHolder(const PortHolder&) = delete;
  PortHolder& operator=(const PortHolder&) = delete;
  ~PortHolder() { ::close(fd_); }

 private:
  int fd_;
};

std::string submit(const Sphd& sphd, const std::filesystem::path& dir, const json& c) {
  const Result r = sphctl({"submit", write_json(dir, "case.json", c), "--json"}, env_of(sphd));
  EXPECT_EQ(r.rc, 0) << r.err;
  return json_of(r).value("job_id", "");
}

// Polls `sphctl status` until the job's state is `state`.
bool reaches(const Sphd& sphd, const std::string& job, const std::string& state) {
  return eventually(
      [&] {
        const Result r = sphctl({"status", job, "--json"}, env_of(sphd));
        return r.rc == 0 && json_of(r).value("state", "") == state;
      },
      Seconds(120));
}

TEST(Sphctl, EveryCommandWithItsJsonOutput) {
  TempDir dir;
  Sphd sphd(dir.path() / "data");
  const auto env = env_of(sphd);
  const std::string file = write_json(dir.path(), "tg.json", taylor_green(0.02, 2.0));

  // submit: --set overrides, global options before or after the subcommand.
  Result r = sphctl({"submit", file, "--set", "dx=0.05", "--set", "end_time=0.3", "--json"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string a = json_of(r)["job_id"];
  r = sphctl({"--json", "submit", "--set", "dx=0.05", "--set", "end_time=0.3", file}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  const std::string b = json_of(r)["job_id"];
  EXPECT_NE(a, b);
  r = sphctl({"submit", file, "--set", "dx=0.05", "--set", "end_time=0.3", "--wait"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(std::regex_match(r.out, std::regex("job-[0-9]+\n"))) << r.out;
  r = sphctl({"submit", file, "--set", "dx=0.05", "--set", "end_time=0.3", "--wait", "--json",
              "--priority", "5", "--idempotency-key", "k-1"},
             env);
  ASSERT_EQ(r.rc, 0) << r.err;
  const json waited = json_of(r);
  EXPECT_EQ(waited["state"], "succeeded");
  r = sphctl({"submit", file, "--idempotency-key", "k-1", "--json"}, env);
  EXPECT_EQ(json_of(r)["job_id"], waited["job_id"]) << "the same key, the same job";
  EXPECT_EQ(json_of(r)["created"], false);

  // status, until both are done; the summary is in it.
  ASSERT_TRUE(reaches(sphd, a, "succeeded"));
  ASSERT_TRUE(reaches(sphd, b, "succeeded"));
  r = sphctl({"status", a, "--json"}, env);
  const json st = json_of(r);
  EXPECT_EQ(st["job_id"], a);
  EXPECT_EQ(st["summary"]["dx"], 0.05) << "the override reached the run";
  EXPECT_GT(st["summary"]["errors"]["decay"].get<double>(), 0.0);
  r = sphctl({"status", a}, env);
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find(a + "  taylor_green  succeeded"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("errors: decay"), std::string::npos) << r.out;

  // list, all and by state.
  r = sphctl({"list", "--json"}, env);
  ASSERT_EQ(r.rc, 0);
  EXPECT_EQ(json_of(r)["jobs"].size(), 4u);
  r = sphctl({"list", "--state", "queued", "--json"}, env);
  EXPECT_TRUE(json_of(r)["jobs"].empty());
  r = sphctl({"list"}, env);
  EXPECT_EQ(r.out.find("JOB"), 0u) << r.out;
  EXPECT_NE(r.out.find(b + "  succeeded  taylor_green"), std::string::npos) << r.out;

  // server.
  r = sphctl({"server", "--json"}, env);
  ASSERT_EQ(r.rc, 0);
  EXPECT_EQ(json_of(r)["server"], "sphd");
  EXPECT_EQ(json_of(r)["queue_length"], 0);
  r = sphctl({"--server", sphd.endpoint(), "--token", sphd.token(), "server"}, {});
  EXPECT_EQ(r.rc, 0) << "--server and --token instead of the environment: " << r.err;
  EXPECT_NE(r.out.find("sphd 0.1.0"), std::string::npos) << r.out;
  r = sphctl({"server", "--metrics", "--json"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json_of(r)["connections"]["authenticated"], 1) << "sphctl's own connection";
  EXPECT_GT(json_of(r)["events"]["published"].get<int>(), 0);
  r = sphctl({"server", "--metrics"}, env);
  EXPECT_NE(r.out.find("connections: 1 authenticated"), std::string::npos) << r.out;

  // watch a finished job: its whole stream, then exit 0.
  r = sphctl({"watch", a, "--json"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto events = ndjson(r.out);
  expect_contiguous(events);
  ASSERT_GE(events.size(), 5u);
  EXPECT_EQ(events.front()["state"], "queued");
  EXPECT_EQ(events.back()["state"], "succeeded");
  EXPECT_EQ(std::count_if(events.begin(), events.end(),
                          [](const json& e) { return e["kind"] == "sample"; }),
            7)
      << "a sample every 0.05 from 0 to 0.3";
  r = sphctl({"watch", a}, env);
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("max_speed"), std::string::npos) << "without bodies, the diagnostics";
  EXPECT_NE(r.out.find(a + "  t 0.3  succeeded"), std::string::npos) << r.out;

  // fetch the latest snapshot: the server's file, verified.
  const auto out = dir.path() / "latest.h5";
  r = sphctl({"fetch", a, "--latest", "-o", out.string(), "--json"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  const json fetched = json_of(r);
  ASSERT_EQ(fetched["files"].size(), 1u);
  const auto server_file = sphd.data() / "jobs" / a / "snapshots" / "000001.h5";
  ASSERT_TRUE(std::filesystem::exists(server_file));
  EXPECT_EQ(read_file(out), read_file(server_file));
  EXPECT_EQ(fetched["files"][0]["index"], 1);
  EXPECT_EQ(fetched["files"][0]["resumed_from"], 0);
  // fetch --all: every result file in the job folder's layout, into a folder it creates.
  const auto all = dir.path() / "fetched" / "new";
  r = sphctl({"fetch", a, "--all", "-o", all.string() + "/", "--json"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  const auto job_dir = sphd.data() / "jobs" / a;
  for (const char* f : {"case.json", "summary.json", "diagnostics.csv", "snapshots/000000.h5",
                        "snapshots/000001.h5", "snapshots/snapshots.xmf"}) {
    ASSERT_TRUE(std::filesystem::exists(all / f)) << f;
    EXPECT_EQ(read_file(all / f), read_file(job_dir / f)) << f;
  }
  EXPECT_FALSE(std::filesystem::exists(all / "checkpoint.h5")) << "not a result";
  std::size_t files = 0;
  for (const auto& e : std::filesystem::recursive_directory_iterator(job_dir)) {
    const std::string name = e.path().filename().string();
    files += e.is_regular_file() && name != "checkpoint.h5" ? 1 : 0;
  }
  EXPECT_EQ(json_of(r)["files"].size(), files) << "every result file of the job";
  r = sphctl({"fetch", a, "--all", "-o", all.string()}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_NE(r.out.find("snapshots/snapshots.xmf"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("(already complete)"), std::string::npos) << "fetched again: kept";

  // cancel a running job, delete it; a running one cannot be deleted.
  const std::string e = submit(sphd, dir.path(), endless_case());
  ASSERT_TRUE(reaches(sphd, e, "running"));
  r = sphctl({"delete", e}, env);
  EXPECT_EQ(r.rc, 1) << "a running job cannot be deleted";
  EXPECT_NE(r.err.find("cancel it first"), std::string::npos) << r.err;
  r = sphctl({"cancel", e, "--json"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_TRUE(json_of(r)["cancel_requested"].get<bool>() || json_of(r)["state"] == "cancelled");
  ASSERT_TRUE(reaches(sphd, e, "cancelled"));
  r = sphctl({"delete", e, "--json"}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json_of(r)["deleted"], true);
  r = sphctl({"status", e}, env);
  EXPECT_EQ(r.rc, 4) << "a deleted job is gone";
  r = sphctl({"cancel", a}, env);
  EXPECT_EQ(r.rc, 0) << "cancelling a finished job leaves it as it is";
  EXPECT_NE(r.out.find(a + ": succeeded"), std::string::npos) << r.out;
}

TEST(Sphctl, ExitCodes) {
  TempDir dir;
  Sphd sphd(dir.path() / "data");
  const auto env = env_of(sphd);

  // 1: the job failed.
  const std::string bad = write_json(dir.path(), "bad.json", failing_case());
  Result r = sphctl({"submit", bad, "--wait", "--json"}, env);
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  const json failed = json_of(r);
  EXPECT_EQ(failed["state"], "failed");
  EXPECT_NE(failed["error"].get<std::string>().find("blow-up"), std::string::npos);
  r = sphctl({"watch", failed["job_id"]}, env);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("failed: blow-up"), std::string::npos) << r.out;
  r = sphctl({"submit", bad, "--watch", "--json"}, env);
  EXPECT_EQ(r.rc, 1);
  const auto events = ndjson(r.out);
  ASSERT_GE(events.size(), 2u);
  EXPECT_TRUE(events.front().contains("job_id") && !events.front().contains("seq"));
  EXPECT_EQ(events.back()["state"], "failed");

  // 4: no such job, for every command that names one.
  for (const std::vector<std::string>& args :
       {std::vector<std::string>{"status", "job-999"},
        {"watch", "job-999"},
        {"cancel", "no-such"},
        {"delete", "job-999"},
        {"fetch", "job-999", "-o", (dir.path() / "x.h5").string()}}) {
    r = sphctl(args, env);
    EXPECT_EQ(r.rc, 4) << args[0] << ": " << r.err;
  }
  r = sphctl({"status", "job-999", "--json"}, env);
  EXPECT_EQ(r.rc, 4);
  EXPECT_TRUE(r.out.empty()) << "errors go to stderr";
  EXPECT_EQ(json::parse(r.err)["error"]["code"], 1002) << r.err;
  r = sphctl({"fetch", failed["job_id"], "--index", "7", "-o", (dir.path() / "x.h5").string()},
             env);
  EXPECT_EQ(r.rc, 4) << "no such snapshot: " << r.err;

  // 3: nothing listening, a wrong token, no token anywhere.
  r = sphctl({"list"}, {{"SPH_SERVER", "127.0.0.1:1"}, {"SPH_TOKEN", "x"}});
  EXPECT_EQ(r.rc, 3) << r.err;
  EXPECT_NE(r.err.find("cannot connect to 127.0.0.1:1"), std::string::npos) << r.err;
  r = sphctl({"list"}, {{"SPH_SERVER", sphd.endpoint()}, {"SPH_TOKEN", "wrong"}});
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("wrong token"), std::string::npos) << r.err;
  r = sphctl({"--token", "wrong", "watch", "job-1"}, env);
  EXPECT_EQ(r.rc, 3) << "--token beats SPH_TOKEN";
  r = sphctl({"list"}, {{"XDG_DATA_HOME", (dir.path() / "nowhere").string()}});
  EXPECT_EQ(r.rc, 3);
  EXPECT_NE(r.err.find("no local sphd"), std::string::npos) << r.err;

  // 2: an invalid case, an unreadable one, a bad override, a bad command line.
  const std::string good = write_json(dir.path(), "good.json", small_case());
  r = sphctl({"submit", good, "--set", "dx=-1"}, env);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("/dx: must be > 0"), std::string::npos) << r.err;
  r = sphctl({"submit", (dir.path() / "missing.json").string()}, env);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("missing.json: cannot read it: No such file or directory"),
            std::string::npos)
      << r.err;
  std::ofstream(dir.path() / "not.json") << "{ nope";
  r = sphctl({"submit", (dir.path() / "not.json").string()}, env);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("not.json: not JSON: line 1, column 4: syntax error"), std::string::npos)
      << r.err;
  EXPECT_EQ(r.err.find("json.exception"), std::string::npos) << "no library prefix: " << r.err;
  r = sphctl({"sumbit", good}, env);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("\"sumbit\" is not a command (did you mean \"submit\"?)"), std::string::npos)
      << r.err;
  r = sphctl({"submit", good, "--set", "dx"}, env);
  EXPECT_EQ(r.rc, 2);
  for (const std::vector<std::string>& args : {std::vector<std::string>{},
                                               {"frobnicate"},
                                               {"status"},
                                               {"fetch", "job-1"},
                                               {"fetch", "job-1", "--latest", "--all", "-o", "x"},
                                               {"list", "--state", "sleeping"},
                                               {"--server", "nonsense", "list"}}) {
    r = sphctl(args, env);
    EXPECT_EQ(r.rc, 2) << (args.empty() ? "(nothing)" : args[0]) << ": " << r.err;
  }
  r = sphctl({"list", "--json"}, env);
  EXPECT_EQ(json_of(r)["jobs"].size(), 2u) << "nothing invalid was submitted";

  // 0 for --version and --help, which documents the exit codes.
  r = sphctl({"--version"}, {});
  EXPECT_EQ(r.rc, 0);
  EXPECT_EQ(r.out, "sphctl 0.1.0\n");
  r = sphctl({"--help"}, {});
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("3  cannot reach or authenticate to the server"), std::string::npos);
  EXPECT_NE(r.out.find("SPH_SERVER"), std::string::npos);
}

TEST(Sphctl, WatchSurvivesADaemonRestart) {
  // The daemon is found through its endpoint file ($XDG_DATA_HOME/sph/endpoint), so when it
  // comes back on another port, watch finds it again.
  TempDir dir;
  const auto xdg = dir.path() / "xdg";
  const std::map<std::string, std::string> env = {{"XDG_DATA_HOME", xdg.string()}};
  auto sphd =
      std::make_unique<Sphd>(xdg / "sph", std::vector<std::string>{"--checkpoint-interval", "0.5"});
  const std::string job = submit(*sphd, dir.path(), endless_case());
  auto watch = start_sphctl({"watch", job, "--json"}, env, dir.path(), "watch");
  const auto samples = [&] {
    const auto ev = ndjson(watch->out());
    return std::count_if(ev.begin(), ev.end(), [](const json& e) { return e["kind"] == "sample"; });
  };
  ASSERT_TRUE(eventually([&] { return samples() >= 3; }, Seconds(60))) << watch->err();
  const std::int64_t before = ndjson(watch->out()).back()["seq"];
  const auto first_port = sphd->port();
  ASSERT_EQ(sphd->stop(), 0);
  sphd.reset();
  {
    // The old port stays taken while the daemon starts again: it must come back on another.
    const PortHolder old(first_port);
    sphd = std::make_unique<Sphd>(xdg / "sph",
                                  std::vector<std::string>{"--checkpoint-interval", "0.5"});
  }
  ASSERT_NE(sphd->port(), first_port) << "a new port: only the endpoint file can tell";
  // After the restart the job resumes from its checkpoint and its stream goes on.
  ASSERT_TRUE(eventually(
      [&] {
        const auto ev = ndjson(watch->out());
        return !ev.empty() && ev.back()["seq"].get<std::int64_t>() > before + 3;
      },
      Seconds(60)))
      << watch->err();
  Result r = sphctl({"cancel", job}, env);
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(watch->wait(Seconds(60)), 1) << "a cancelled job: " << watch->err();
  const auto events = ndjson(watch->out());
  expect_contiguous(events);
  EXPECT_EQ(events.back()["state"], "cancelled");
  EXPECT_NE(watch->err().find("reconnecting"), std::string::npos) << watch->err();
  EXPECT_NE(watch->err().find("reconnected"), std::string::npos) << watch->err();
  r = sphctl({"status", job, "--json"}, env);
  EXPECT_EQ(json_of(r)["resumes"], 1);
}

TEST(Sphctl, FetchResumesAnInterruptedTransfer) {
  TempDir dir;
  Sphd sphd(dir.path() / "data");
  const std::string job = submit(sphd, dir.path(), small_case());
  ASSERT_TRUE(reaches(sphd, job, "succeeded"));

  client::ClientOptions options;
  options.target.address = client::Endpoint{"127.0.0.1", sphd.port()};
  options.target.token = sphd.token();
  client::Client c(options);
  const auto list = c.snapshots(job);
  ASSERT_EQ(list.size(), 2u);
  const auto& entry = list[0];
  const std::string original = read_file(sphd.data() / "jobs" / job / "snapshots" / "000000.h5");
  ASSERT_EQ(static_cast<std::int64_t>(original.size()), entry.bytes);

  // Broken off after two chunks of 4 KiB: the file holds exactly what came.
  const auto out = dir.path() / "snap.h5";
  client::DownloadOptions small;
  small.chunk_bytes = 4096;
  small.on_progress = [](const client::DownloadProgress& p) {
    if (p.done >= 8192) throw std::runtime_error("connection lost (simulated)");
  };
  EXPECT_THROW(client::download_snapshot(c, job, entry, out, small), std::runtime_error);
  ASSERT_EQ(std::filesystem::file_size(out), 8192u);
  EXPECT_EQ(read_file(out), original.substr(0, 8192));

  // sphctl goes on from there and verifies the whole file.
  Result r = sphctl({"fetch", job, "--index", "0", "-o", out.string(), "--json"}, env_of(sphd));
  ASSERT_EQ(r.rc, 0) << r.err;
  json f = json_of(r)["files"][0];
  EXPECT_EQ(f["resumed_from"], 8192);
  EXPECT_EQ(f["sha256"], entry.sha256);
  EXPECT_EQ(read_file(out), original);
  r = sphctl({"fetch", job, "--index", "0", "-o", out.string()}, env_of(sphd));
  EXPECT_EQ(r.rc, 0);
  EXPECT_NE(r.out.find("already complete"), std::string::npos) << r.out;

  // A partial file that is not a prefix of the snapshot fails the check and is fetched anew.
  std::ofstream(out, std::ios::trunc) << std::string(5000, 'x');
  r = sphctl({"fetch", job, "--index", "0", "-o", out.string(), "--json"}, env_of(sphd));
  ASSERT_EQ(r.rc, 0) << r.err;
  EXPECT_EQ(json_of(r)["files"][0]["resumed_from"], 0);
  EXPECT_EQ(read_file(out), original);
}

json tg_suite(const std::string& name, double max_decay) {
  const std::string tg = std::filesystem::absolute("cases/taylor_green.json").string();
  return {{"name", name},
          {"cases",
           {{{"case", tg},
             {"set", {{"dx", 0.05}, {"end_time", 0.3}}},
             {"expect",
              {{"errors.decay", {{"max", max_decay}}}, {"interactions_per_s", {{"min", 1.0}}}}}}}}};
}

TEST(Sphctl, ValidatePassingAndFailingSuites) {
  TempDir dir;
  Sphd sphd(dir.path() / "data");
  const auto env = env_of(sphd);

  const auto pass = write_json(dir.path(), "pass.json", tg_suite("tgv-pass", 0.5));
  Result r = sphctl({"validate", pass, "--report", (dir.path() / "rp").string(), "--junit",
                     (dir.path() / "pass.xml").string()},
                    env);
  EXPECT_EQ(r.rc, 0) << r.out << r.err;
  EXPECT_NE(r.out.find("PASSED: 1 of 1 cases of tgv-pass passed"), std::string::npos) << r.out;
  EXPECT_NE(r.out.find("errors.decay"), std::string::npos) << r.out;
  const std::string md = read_file(dir.path() / "rp" / "report.md");
  EXPECT_NE(md.find("**PASSED**"), std::string::npos) << md;
  EXPECT_NE(md.find("errors-decay.svg"), std::string::npos) << md;
  EXPECT_NE(read_file(dir.path() / "rp" / "taylor_green-errors-decay.svg").find("<svg"),
            std::string::npos);
  EXPECT_NE(read_file(dir.path() / "pass.xml").find("tests=\"3\" failures=\"0\""),
            std::string::npos);

  const auto fail = write_json(dir.path(), "fail.json", tg_suite("tgv-fail", 1e-12));
  r = sphctl({"validate", fail, "--report", (dir.path() / "rf").string(), "--junit",
              (dir.path() / "fail.xml").string()},
             env);
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("FAIL ("), std::string::npos) << r.out;
  EXPECT_NE(read_file(dir.path() / "rf" / "report.md").find("**FAILED**"), std::string::npos);
  EXPECT_NE(read_file(dir.path() / "fail.xml").find("tests=\"3\" failures=\"1\""),
            std::string::npos)
      << read_file(dir.path() / "fail.xml");

  r = sphctl({"validate", fail, "--json"}, env);
  EXPECT_EQ(r.rc, 1);
  const json results = json_of(r);
  EXPECT_EQ(results["passed"], false);
  EXPECT_EQ(results["cases"][0]["checks"][0]["path"], "errors.decay");
  EXPECT_EQ(results["cases"][0]["checks"][0]["passed"], false);
  EXPECT_EQ(results["cases"][0]["checks"][1]["passed"], true);

  // A failed job fails its case; a case the server refuses is an error of that case while the
  // others still run; a suite that cannot be read is a usage error.
  json with_failure = tg_suite("with-failure", 0.5);
  with_failure["cases"].push_back({{"case", write_json(dir.path(), "bad.json", failing_case())}});
  r = sphctl({"validate", write_json(dir.path(), "wf.json", with_failure)}, env);
  EXPECT_EQ(r.rc, 1);
  EXPECT_NE(r.out.find("FAIL (blow-up"), std::string::npos) << r.out;
  json invalid = tg_suite("invalid", 0.5);
  invalid["cases"][0]["set"]["dx"] = -1;
  invalid["cases"].insert(invalid["cases"].begin(), tg_suite("x", 1)["cases"][0]);
  r = sphctl({"validate", write_json(dir.path(), "inv.json", invalid), "--junit",
              (dir.path() / "inv.xml").string(), "--report", (dir.path() / "ri").string()},
             env);
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  EXPECT_NE(r.out.find("ERROR (the server refused the case: /dx: must be > 0)"), std::string::npos)
      << r.out;
  EXPECT_NE(r.out.find("FAILED: 1 of 2 cases of invalid passed (1 not run)"), std::string::npos)
      << r.out;
  const std::string inv = read_file(dir.path() / "inv.xml");
  EXPECT_NE(inv.find("errors=\"1\""), std::string::npos) << inv;
  EXPECT_NE(inv.find("<error message=\"the server refused the case: /dx: must be &gt; 0\""),
            std::string::npos)
      << inv;
  EXPECT_NE(read_file(dir.path() / "ri" / "report.md").find("**not run**"), std::string::npos);
  r = sphctl({"list", "--state", "succeeded", "--json"}, env);
  EXPECT_EQ(json_of(r)["jobs"].size(), 5u) << "the suite's valid case ran";

  // An unreachable server: every case is an error, the JUnit and the report are still written.
  r = sphctl(
      {"validate", pass, "--server", "127.0.0.1:1", "--junit", (dir.path() / "down.xml").string()},
      env);
  EXPECT_EQ(r.rc, 1) << r.out << r.err;
  const std::string down = read_file(dir.path() / "down.xml");
  EXPECT_NE(down.find("<error message=\"cannot reach the server"), std::string::npos) << down;
  r = sphctl({"validate", write_json(dir.path(), "typo.json", {{"name", "t"}, {"casse", {}}})},
             env);
  EXPECT_EQ(r.rc, 2);
  EXPECT_NE(r.err.find("/casse: unknown member"), std::string::npos) << r.err;
}

}  // namespace
}  // namespace sph::test
