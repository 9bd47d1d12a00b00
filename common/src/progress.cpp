#include "sph/progress.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>

namespace sph {

std::string progress_bar(double fraction, int width) {
  const int inner = std::max(width - 2, 1);
  const double f = std::isfinite(fraction) ? std::clamp(fraction, 0.0, 1.0) : 0.0;
  const int filled = static_cast<int>(std::lround(f * inner));
  std::string bar = "[";  // appended: g++ 12 warns falsely on "literal" + std::string&&
  bar.append(static_cast<std::size_t>(filled), '#');
  bar.append(static_cast<std::size_t>(inner - filled), '-');
  bar += ']';
  return bar;
}

std::string format_duration(double seconds) {
  if (!std::isfinite(seconds) || seconds < 0) return "?";
  char buf[64];
  const auto s = static_cast<long long>(std::lround(seconds));
  if (seconds < 9.95) {
    std::snprintf(buf, sizeof buf, "%.1f s", seconds);
  } else if (s < 60) {
    std::snprintf(buf, sizeof buf, "%lld s", s);
  } else if (s < 3600) {
    std::snprintf(buf, sizeof buf, "%lld min %02lld s", s / 60, s % 60);
  } else {
    std::snprintf(buf, sizeof buf, "%lld h %02lld min", s / 3600, (s % 3600) / 60);
  }
  return buf;
}

}  // namespace sph
