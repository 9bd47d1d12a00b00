// sph-worker: runs one job of sphd in its own process, so that a crash, a blow-up of memory or
// a kill leaves the daemon serving. It reads DIR/case.json (or, with --resume, continues from
// DIR/checkpoint.h5), writes the solver's outputs into DIR, and reports on stdout as NDJSON
// JSON-RPC notifications (sph/server/worker_protocol.hpp); its log goes to stderr.
//   sph-worker --dir DIR [--threads N] [--checkpoint-interval SECONDS] [--resume]
// SIGTERM: write a checkpoint at the next time step and stop (outcome "suspended").
// Exit status: 0 finished or suspended, 1 the run failed (worker.failed sent), 2 bad command
// line or case, 3 out of memory.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cerrno>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <memory>
#include <new>
#include <optional>
#include <vector>

#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/protocol/event_messages.hpp"
#include "sph/protocol/jsonrpc.hpp"
#include "sph/protocol/methods.hpp"
#include "sph/scene.hpp"
#include "sph/server/worker_protocol.hpp"
#include "sph/simulation.hpp"

namespace {

namespace worker = sph::server::worker;
using nlohmann::json;

// The one thing the SIGTERM handler touches (a lock-free atomic).
sph::RunControl g_control;

extern "C" void on_sigterm(int) {
  g_control.suspend.store(true);
}

// One notification per line on stdout, flushed at once: the daemon reads them as they come.
void emit(std::string_view method, json params) {
  const std::string line =
      sph::protocol::encode(sph::protocol::Notification{std::string(method), std::move(params)}) +
      "\n";
  if (std::fwrite(line.data(), 1, line.size(), stdout) != line.size() || std::fflush(stdout) != 0) {
    // The daemon is gone: nobody would record what this run does.
    std::fprintf(stderr, "sph-worker: cannot write to the daemon: %s\n", std::strerror(errno));
    std::_Exit(worker::kExitFailed);
  }
}

// seq counts this process's events; the daemon numbers them again in the job's stream.
void emit_event(std::int64_t& seq, double t, sph::protocol::EventBody body) {
  emit(sph::protocol::method::kJobEvent,
       to_json(sph::protocol::JobEvent{"", ++seq, t, std::move(body)}));
}

sph::protocol::SampleEvent to_sample_event(const sph::Sample& s) {
  sph::protocol::SampleEvent e;
  e.step = s.step;
  e.diagnostics = sph::to_json(s.diagnostics);
  for (const auto& b : s.bodies) {
    e.bodies.push_back(sph::protocol::BodyForces{b.body, b.cd, b.cl, b.cd_pressure, b.cd_viscous});
  }
  e.errors = s.errors;
  e.probes = s.probes;
  return e;
}

class PipeObserver : public sph::Observer {
 public:
  explicit PipeObserver(std::filesystem::path dir) : dir_(std::move(dir)) {}

  void on_sample(const sph::Sample& s) override { emit_event(seq_, s.t, to_sample_event(s)); }
  void on_progress(const sph::Progress& p) override {
    last_ = sph::protocol::ProgressInfo{p.t, p.end_time, p.step, p.dt, p.wall_s, p.eta_s};
    emit_event(seq_, p.t, *last_);
  }
  void on_snapshot(const sph::SnapshotInfo& s) override {
    emit(worker::kSnapshot, {{"index", s.index},
                             {"t", s.t},
                             {"file", std::filesystem::relative(s.path, dir_).string()}});
  }
  void on_checkpoint(const sph::CheckpointInfo& c) override {
    emit(worker::kCheckpoint, {{"t", c.t}, {"step", c.step}});
  }
  void on_finished(const json& summary) override { summary_ = summary; }

  const std::optional<json>& summary() const { return summary_; }
  const std::optional<sph::protocol::ProgressInfo>& progress() const { return last_; }

 private:
  std::filesystem::path dir_;
  std::int64_t seq_ = 0;
  std::optional<json> summary_;
  std::optional<sph::protocol::ProgressInfo> last_;
};

json read_case(const std::filesystem::path& file) {
  std::ifstream in(file);
  if (!in) throw std::invalid_argument("cannot open " + file.string());
  return json::parse(in);
}

// Test hook (service tests only): a job whose case is named $SPH_WORKER_TEST_HOG allocates and
// touches memory until its address-space limit stops it, as a leaking run would.
void hog_if_asked(const std::string& case_name) {
  const char* hog = std::getenv("SPH_WORKER_TEST_HOG");
  if (hog == nullptr || case_name != hog) return;
  std::vector<std::unique_ptr<char[]>> blocks;
  for (;;) {
    constexpr std::size_t kBlock = std::size_t{16} << 20;
    blocks.emplace_back(new char[kBlock]);
    std::memset(blocks.back().get(), 1, kBlock);
  }
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("sph-worker"));
  spdlog::set_pattern("%l: %v");

  CLI::App app{"sph-worker: runs one sphd job in its own process (started by sphd)."};
  std::string dir_text;
  int threads = 1;
  double checkpoint_every = 60.0;
  bool resume = false;
  app.add_option("--dir", dir_text, "The job's folder (case.json, outputs)")->required();
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::NonNegativeNumber);
  app.add_option("--checkpoint-interval", checkpoint_every,
                 "Seconds of wall time between checkpoints (0: only when stopped)")
      ->check(CLI::NonNegativeNumber);
  app.add_flag("--resume", resume, "Continue from DIR/checkpoint.h5 when there is one");
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return worker::kExitUsage;
  }
  std::signal(SIGTERM, on_sigterm);
  std::signal(SIGINT, SIG_IGN);  // the daemon decides; a terminal's Ctrl-C is for it

  const std::filesystem::path dir(dir_text);
  sph::RunOptions options;
  options.out_dir = dir;
  options.threads = threads;
  options.checkpoint_every_wall_s = checkpoint_every;

  double t = 0.0;
  try {
    std::optional<sph::Simulation> sim;
    bool resumed = false;
    const auto checkpoint = dir / "checkpoint.h5";
    if (resume && std::filesystem::exists(checkpoint)) {
      try {
        sim.emplace(sph::restart(checkpoint, options));
        resumed = true;
      } catch (const std::bad_alloc&) {
        throw;
      } catch (const std::exception& e) {
        spdlog::warn("cannot resume from {} ({}); starting over", checkpoint.string(), e.what());
      }
    }
    const json case_json = read_case(dir / "case.json");
    const sph::Case c = sph::Case::from_json(case_json);
    hog_if_asked(c.name);
    if (!sim) sim.emplace(sph::assemble(sph::make_scene(c), options));
    t = sim->time();
    emit(worker::kStarted,
         {{"particles", sim->rows()}, {"resumed", resumed}, {"t", t}, {"step", sim->steps()}});

    PipeObserver observer(dir);
    const sph::RunOutcome outcome = sim->run(observer, g_control);
    t = sim->time();
    json done = {{"t", t}, {"step", sim->steps()}};
    if (outcome == sph::RunOutcome::kSuspended) {
      done["outcome"] = "suspended";
    } else if (outcome == sph::RunOutcome::kCancelled) {
      done["outcome"] = "cancelled";
    } else {
      done["outcome"] = "succeeded";
      if (observer.summary()) done["summary"] = *observer.summary();
      if (auto p = observer.progress()) {
        p->t = sim->time();
        p->step = sim->steps();
        p->eta_s = 0.0;
        done["progress"] = to_json(*p);
      }
    }
    emit(worker::kFinished, std::move(done));
    return worker::kExitOk;
  } catch (const std::bad_alloc&) {
    std::fprintf(stderr, "sph-worker: out of memory\n");
    return worker::kExitMemory;
  } catch (const sph::CaseError& e) {
    emit(worker::kFailed, {{"error", std::string("invalid case: ") + e.what()}, {"t", t}});
    return worker::kExitUsage;
  } catch (const std::exception& e) {
    emit(worker::kFailed, {{"error", e.what()}, {"t", t}});
    return worker::kExitFailed;
  }
}
