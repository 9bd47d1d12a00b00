#include "progress_printer.hpp"

#include "sph/progress.hpp"

#include <unistd.h>

#include <fmt/format.h>
#include <algorithm>

namespace sph {
ProgressPrinter::ProgressPrinter(std::FILE* out) : out_(out), terminal_(isatty(fileno(out)) != 0) {}

void ProgressPrinter::end_line() {
  if (line_open_) std::fputc('\n', out_);
  line_open_ = false;
}

void ProgressPrinter::on_progress(const Progress& p) {
  const double fraction = p.end_time > 0 ? std::clamp(p.t / p.end_time, 0.0, 1.0) : 0.0;
  if (terminal_) {
    const std::string bar = progress_bar(fraction, 32);
    fmt::print(out_, "\r{} {:5.1f}%  t = {:.4g} / {:.4g}  step {}  dt {:.3g}  ETA {}   ", bar,
               100 * fraction, p.t, p.end_time, p.step, p.dt, format_duration(p.eta_s));
    std::fflush(out_);
    line_open_ = true;
  } else if (p.wall_s - last_plain_ >= 5.0 || fraction >= 1.0) {
    last_plain_ = p.wall_s;
    fmt::print(out_, "t = {:.6g} / {:.6g} ({:.1f}%), step {}, dt {:.3g}, wall {}, ETA {}\n", p.t,
               p.end_time, 100 * fraction, p.step, p.dt, format_duration(p.wall_s),
               format_duration(p.eta_s));
    std::fflush(out_);
  }
}

void ProgressPrinter::on_snapshot(const SnapshotInfo&) {}

void ProgressPrinter::on_failed(const std::string&) {
  end_line();
}

void ProgressPrinter::on_finished(const nlohmann::json&) {
  end_line();
}

}  // namespace sph
