#include "sph/client/text_plot.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>

namespace sph::client {
namespace {

// U+2581 LOWER ONE EIGHTH BLOCK .. U+2588 FULL BLOCK, in UTF-8.
constexpr std::array<const char*, 9> kBlocks = {" ", "▁", "▂", "▃", "▄", "▅", "▆", "▇", "█"};

}  // namespace

std::vector<std::string> text_plot(const std::vector<double>& values, int width, int height) {
  height = std::max(height, 1);
  const std::size_t n =
      std::min<std::size_t>(values.size(), static_cast<std::size_t>(std::max(width, 0)));
  const auto first = values.end() - static_cast<std::ptrdiff_t>(n);
  double lo = std::numeric_limits<double>::infinity(), hi = -lo;
  for (auto it = first; it != values.end(); ++it) {
    if (!std::isfinite(*it)) continue;
    lo = std::min(lo, *it);
    hi = std::max(hi, *it);
  }
  std::vector<std::string> rows(static_cast<std::size_t>(height));
  const int levels = 8 * height;
  for (auto it = first; it != values.end(); ++it) {
    int eighths = 0;  // of the column's bar
    if (std::isfinite(*it)) {
      // The lowest value still shows one eighth, so that every sample is visible.
      eighths =
          hi > lo ? 1 + static_cast<int>(std::lround((*it - lo) / (hi - lo) * (levels - 1))) : 1;
    }
    for (int r = 0; r < height; ++r) {
      const int below = (height - 1 - r) * 8;  // eighths under this row
      const int in_row = std::clamp(eighths - below, 0, 8);
      rows[static_cast<std::size_t>(r)] += kBlocks[static_cast<std::size_t>(in_row)];
    }
  }
  return rows;
}

std::string sparkline(const std::vector<double>& values, int width) {
  return text_plot(values, width, 1).front();
}

std::string format_bytes(double bytes) {
  static constexpr std::array<const char*, 5> kUnits = {"B", "kB", "MB", "GB", "TB"};
  std::size_t u = 0;
  while (bytes >= 1000.0 && u + 1 < kUnits.size()) {
    bytes /= 1000.0;
    ++u;
  }
  char buf[64];
  std::snprintf(buf, sizeof buf, u == 0 ? "%.0f %s" : "%.1f %s", bytes, kUnits[u]);
  return buf;
}

std::string format_number(double v, int digits) {
  char buf[64];
  std::snprintf(buf, sizeof buf, "%.*g", digits, v);
  return buf;
}

}  // namespace sph::client
