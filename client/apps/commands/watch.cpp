// sphctl watch: a job's events to its end. On a terminal the live view is redrawn in place (at
// most ten times a second); to a pipe or file each state change, sample and snapshot is one
// line; with --json every event is one JSON line, as the server sent it.
#include <algorithm>
#include <iostream>
#include <memory>
#include <optional>

#include "commands/commands.hpp"
#include "commands/exit_codes.hpp"
#include "sph/client/errors.hpp"
#include "sph/client/live_view.hpp"
#include "sph/client/subscription.hpp"

namespace sph::ctl {
namespace {

using client::Clock;

// Shortens a line to `width` terminal columns (UTF-8 aware: a code point is one column here).
std::string fit(const std::string& line, int width) {
  int cols = 0;
  for (std::size_t i = 0; i < line.size(); ++i) {
    const auto c = static_cast<unsigned char>(line[i]);
    if ((c & 0xC0) != 0x80) {
      if (cols == width) return line.substr(0, i);
      ++cols;
    }
  }
  return line;
}

// Redraws the view over its previous frame.
class Screen {
 public:
  explicit Screen(int width) : width_(std::max(width - 1, 20)) {}
  void draw(const std::vector<std::string>& lines) {
    std::string out;
    if (drawn_ > 0) out += "\x1b[" + std::to_string(drawn_) + "F";  // to the frame's first line
    for (const auto& l : lines) out += "\x1b[2K" + fit(l, width_) + "\n";
    for (std::size_t k = lines.size(); k < drawn_; ++k) out += "\x1b[2K\n";
    drawn_ = std::max(drawn_, lines.size());
    std::cout << out << std::flush;
  }
  int width() const { return width_; }

 private:
  int width_;
  std::size_t drawn_ = 0;
};

}  // namespace

int watch_job(const Context& ctx, const std::string& job_id, bool quiet) {
  client::ReconnectPolicy policy;
  policy.on_connection_change = [&ctx](const std::string& why) {
    if (why.empty()) {
      ctx.warn("reconnected; the stream goes on where it stopped");
    } else {
      ctx.warn(why + "; reconnecting");
    }
  };
  client::Subscription events(ctx.client_options(), job_id, 0, policy);
  const bool live = !quiet && !ctx.json() && ctx.stdout_is_terminal();
  client::LiveView view(job_id);
  if (live) {
    try {
      view.set_name(ctx.client().job(job_id).name);
    } catch (const client::ClientError&) {
      // The header goes without the name; the stream decides the rest.
    }
  }
  std::optional<Screen> screen;
  if (live) screen.emplace(ctx.terminal_width());
  auto last_draw = Clock::now() - std::chrono::seconds(1);
  bool dirty = false;
  while (!view.finished()) {
    auto e = events.next(client::Seconds(0.25));
    if (e) {
      view.add(e->event);
      if (ctx.json() && !quiet) {
        ctx.emit(e->params);
      } else if (!live && !quiet) {
        if (auto line = view.log_line(e->event)) ctx.say(*line);
      }
      dirty = true;
    }
    if (screen && dirty &&
        (view.finished() || Clock::now() - last_draw > std::chrono::milliseconds(100))) {
      screen->draw(view.render(screen->width()));
      last_draw = Clock::now();
      dirty = false;
    }
  }
  if (view.state() == protocol::JobState::kSucceeded) return kExitOk;
  if (view.state() == protocol::JobState::kDeleted) {
    ctx.warn(job_id + " was deleted");
    return kExitNotFound;
  }
  if (!ctx.json() && !live && view.error()) ctx.note(job_id + " failed: " + *view.error());
  return kExitFailed;
}

Command add_watch(CLI::App& app, Context& ctx) {
  auto job_id = std::make_shared<std::string>();
  auto* sub = app.add_subcommand(
      "watch",
      "Follow a job live until it ends: progress, C_D/C_L per body (else the diagnostics); "
      "NDJSON events with --json; rides out a server restart (up to 5 min); exit 1 if it fails");
  sub->add_option("job", *job_id, "The job id")->required();
  return {sub, [job_id, &ctx] { return watch_job(ctx, *job_id); }};
}

}  // namespace sph::ctl
