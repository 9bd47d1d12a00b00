// sphctl fetch: one snapshot of a job, or with --all every file of its results (the folder
// layout of the job: snapshots/ with snapshots.xmf, the CSVs, summary.json, plots), in chunks,
// continuing a partial output file, each checked against the server's sha256; a progress bar on
// a terminal for large files.
#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <iostream>
#include <memory>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"
#include "sph/client/download.hpp"
#include "sph/client/text_plot.hpp"

namespace sph::ctl {
namespace {

using nlohmann::json;

constexpr std::int64_t kBarFrom = 1 << 20;  // bytes: smaller files come too fast for a bar

}  // namespace

Command add_fetch(CLI::App& app, Context& ctx) {
  struct Options {
    std::string job_id, out;
    std::int64_t index = -1;
    bool latest = false, all = false;
  };
  auto o = std::make_shared<Options>();
  auto* sub = app.add_subcommand(
      "fetch",
      "Download a snapshot (HDF5) of a job, or all its results: resumes a partial file, "
      "verifies its sha256");
  sub->add_option("job", o->job_id, "The job id")->required();
  auto* index = sub->add_option("--index", o->index, "The snapshot of this index")
                    ->check(CLI::NonNegativeNumber);
  auto* latest = sub->add_flag("--latest", o->latest, "The latest snapshot (the default)");
  auto* all = sub->add_flag(
      "--all", o->all,
      "Every result file (snapshots, snapshots.xmf, CSVs, summary.json, plots) into the "
      "folder -o names, which is created");
  index->excludes(latest)->excludes(all);
  latest->excludes(all);
  sub->add_option("-o,--output", o->out, "The file to write (a folder with --all)")->required();
  return {sub, [o, &ctx] {
            auto client = ctx.client();
            // A progress bar on a terminal for files large enough to watch.
            const auto options_for = [&ctx](std::int64_t bytes) {
              client::DownloadOptions options;
              if (ctx.json() || !ctx.stderr_is_terminal() || bytes < kBarFrom) return options;
              const int width = std::max(std::min(50, ctx.terminal_width(true) - 40), 10);
              options.on_progress = [width](const client::DownloadProgress& p) {
                const double f = p.total > 0 ? static_cast<double>(p.done) / p.total : 1.0;
                std::cerr << "\r\x1b[2K" << client::progress_bar(f, width) << " "
                          << client::format_bytes(static_cast<double>(p.done)) << " / "
                          << client::format_bytes(static_cast<double>(p.total)) << std::flush;
              };
              return options;
            };
            const auto how = [](const client::DownloadResult& r) -> std::string {
              if (r.resumed_from == 0) return "";
              if (r.resumed_from == r.bytes) return " (already complete)";
              return " (resumed at " + client::format_bytes(static_cast<double>(r.resumed_from)) +
                     ")";
            };
            const auto described = [](const client::DownloadResult& r) {
              return json{{"path", r.path.string()},
                          {"bytes", r.bytes},
                          {"sha256", r.sha256},
                          {"resumed_from", r.resumed_from}};
            };
            json files = json::array();
            if (o->all) {
              // Every result file, in the job folder's own layout: DIR/snapshots/snapshots.xmf
              // then opens in ParaView as the whole time series.
              const auto list = client.results(o->job_id);
              if (list.empty()) throw CliError(kExitNotFound, o->job_id + " has no results (yet)");
              const std::filesystem::path dir(o->out);
              std::filesystem::create_directories(dir);
              std::int64_t total = 0;
              for (const auto& f : list) {
                const auto options = options_for(f.bytes);
                const auto r = client::download_result(client, o->job_id, f, dir / f.path, options);
                if (options.on_progress) std::cerr << "\r\x1b[2K" << std::flush;
                total += r.bytes;
                json d = described(r);
                d["file"] = f.path;
                files.push_back(std::move(d));
                if (!ctx.json()) {
                  ctx.say(o->job_id + " " + f.path + ": " +
                          client::format_bytes(static_cast<double>(r.bytes)) + how(r));
                }
              }
              ctx.say(o->job_id + ": " + std::to_string(list.size()) + " files, " +
                      client::format_bytes(static_cast<double>(total)) + " -> " + dir.string() +
                      ", sha256 verified");
              if (ctx.json()) ctx.emit({{"job_id", o->job_id}, {"files", files}});
              return kExitOk;
            }
            const auto list = client.snapshots(o->job_id);
            if (list.empty()) {
              throw CliError(kExitNotFound, o->job_id + " has no snapshots (yet)");
            }
            auto entry = list.back();
            if (o->index >= 0) {
              const auto it = std::find_if(list.begin(), list.end(),
                                           [&](const auto& e) { return e.index == o->index; });
              if (it == list.end()) {
                throw CliError(kExitNotFound, o->job_id + " has no snapshot " +
                                                  std::to_string(o->index) + " (it has " +
                                                  std::to_string(list.size()) + ")");
              }
              entry = *it;
            }
            const std::filesystem::path path(o->out);
            if (path.has_parent_path()) std::filesystem::create_directories(path.parent_path());
            const auto options = options_for(entry.bytes);
            const auto r = client::download_snapshot(client, o->job_id, entry, path, options);
            if (options.on_progress) std::cerr << "\r\x1b[2K" << std::flush;
            json d = described(r);
            d["index"] = entry.index;
            d["t"] = entry.t;
            files.push_back(std::move(d));
            ctx.say(o->job_id + " snapshot " + std::to_string(entry.index) + " (t " +
                    client::format_number(entry.t) +
                    "): " + client::format_bytes(static_cast<double>(r.bytes)) + " -> " +
                    r.path.string() + how(r) + ", sha256 verified");
            if (ctx.json()) ctx.emit({{"job_id", o->job_id}, {"files", files}});
            return kExitOk;
          }};
}

}  // namespace sph::ctl
