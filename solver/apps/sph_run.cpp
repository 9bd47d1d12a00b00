// sph-run: runs one case to its end time and writes the results folder.
//   sph-run CASE.json --out DIR [--set KEY=VALUE ...] [--threads N] [--restart FILE]
// Exit status: 0 success, 1 the run failed (blow-up), 2 invalid case or command line, 3 stopped
// by SIGINT or SIGTERM: the step ends, then the checkpoint and a partial summary.json are
// written, and --restart DIR/checkpoint.h5 goes on from there.
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <csignal>
#include <iostream>

#include "progress_printer.hpp"
#include "sph/atomic_file.hpp"
#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/json_file.hpp"
#include "sph/json_paths.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/version.hpp"

namespace {

constexpr int kExitFailed = 1;
constexpr int kExitUsage = 2;
constexpr int kExitStopped = 3;

// The run's control, for the signal handler (a lock-free atomic store is async-signal-safe).
sph::RunControl* g_control = nullptr;
extern "C" void request_stop(int) {
  if (g_control != nullptr) g_control->suspend.store(true);
}

// On a restart only the end time, the output intervals, the multi-rate stepping (which starts
// from any step's end) and the neighbour list's skin may change.
void check_restart_overrides(const std::vector<std::string>& sets) {
  for (const auto& s : sets) {
    const std::string key = s.substr(0, s.find('='));
    if (key != "end_time" && key.rfind("output.", 0) != 0 && key != "scheme.multirate" &&
        key != "scheme.neighbour_skin" && key != "scheme.neighbour_skin_by_level") {
      throw std::invalid_argument("--set " + key +
                                  ": a restart may change only end_time, output.*, "
                                  "scheme.multirate and scheme.neighbour_skin(_by_level)");
    }
  }
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("sph-run"));
  spdlog::set_pattern("%^%l%$: %v");

  CLI::App app{
      "Runs one δ⁺-SPH case and writes summary.json, diagnostics.csv and HDF5 snapshots "
      "into the output folder.\nExit status: 0 success, 1 failed run, 2 invalid case or "
      "command line."};
  std::string case_path, out_dir, restart_path;
  std::vector<std::string> sets;
  int threads = 0;
  double checkpoint_every = 0;
  app.set_version_flag("--version", std::string("sph-run ") + sph::kVersion);
  app.add_option("case", case_path, "The case (JSON); optional with --restart");
  app.add_option("--out,-o", out_dir, "Results folder")->required();
  app.add_option("--set", sets,
                 "Override a case value before validation: KEY=VALUE, KEY a dotted "
                 "path such as fluid.nu or domain.max.0");
  app.add_option("--threads", threads, "OpenMP threads (default: all cores)")
      ->check(CLI::NonNegativeNumber);
  app.add_option("--restart", restart_path, "Continue the run saved in this checkpoint");
  app.add_option("--checkpoint-every", checkpoint_every,
                 "Write DIR/checkpoint.h5 every this many seconds of wall time")
      ->check(CLI::NonNegativeNumber);
  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return kExitUsage;
  }

  sph::RunOptions options;
  options.out_dir = out_dir;
  options.threads = threads;
  options.checkpoint_every_wall_s = checkpoint_every;

  std::optional<sph::Simulation> sim;
  try {
    if (!restart_path.empty()) {
      check_restart_overrides(sets);
      sph::CheckpointData data = sph::read_checkpoint(restart_path);
      for (const auto& s : sets) sph::apply_override(data.case_json, s);
      sim.emplace(sph::assemble(sph::make_scene(sph::Case::from_json(data.case_json)), options));
      sim->restore(data);
      spdlog::info("restarted from {} at t = {}, step {}", restart_path, sim->time(), sim->steps());
    } else {
      if (case_path.empty()) throw std::invalid_argument("a case file is required (or --restart)");
      nlohmann::json doc = sph::read_json_file(case_path);
      for (const auto& s : sets) sph::apply_override(doc, s);
      sim.emplace(sph::assemble(sph::make_scene(sph::Case::from_json(doc)), options));
    }
  } catch (const sph::CaseError& e) {
    fmt::print(stderr, "invalid case: {}\n", e.what());
    return kExitUsage;
  } catch (const std::invalid_argument& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitUsage;
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return kExitFailed;
  }

  spdlog::info("{}: {} particles, dx = {}, h = {}, c0 = {}, modules: {}", sim->scene().input.name,
               sim->rows(), sim->scene().dx, sim->physics().kernel.h, sim->physics().c0,
               fmt::join(sim->module_names(), ", "));
  sph::ProgressPrinter printer(stderr);
  sph::RunControl control;
  g_control = &control;
  std::signal(SIGINT, request_stop);
  std::signal(SIGTERM, request_stop);
  sph::RunOutcome outcome = sph::RunOutcome::kFinished;
  try {
    outcome = sim->run(printer, control);
  } catch (const std::exception& e) {
    fmt::print(stderr, "run failed: {}\n", e.what());
    return kExitFailed;
  }
  const nlohmann::json s = sim->summary();
  if (outcome == sph::RunOutcome::kSuspended) {
    try {
      sph::write_file_atomically(std::filesystem::path(out_dir) / "summary.json", s.dump(2) + "\n");
    } catch (const std::exception& e) {
      fmt::print(stderr, "error: {}\n", e.what());
    }
    fmt::print(stderr,
               "stopped at t = {:.6g} (step {}): the partial summary and checkpoint.h5 are in {}; "
               "go on with --restart {}/checkpoint.h5 --out {}\n",
               sim->time(), sim->steps(), out_dir, out_dir, out_dir);
    return kExitStopped;
  }
  fmt::print(stderr, "done: {} steps in {:.3g} s, {:.3g} pair interactions/s; results in {}\n",
             s["steps"].get<long>(), s["wall_s"].get<double>(),
             s["interactions_per_s"].get<double>(), out_dir);
  return 0;
}
