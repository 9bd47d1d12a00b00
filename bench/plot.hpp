// Line plots written as PNG with Cairo, for the benchmarks: a few series (lines or markers),
// axes with round-numbered ticks, labels and a legend.
#pragma once

#include <array>
#include <filesystem>
#include <string>
#include <vector>

namespace sph::bench {

struct Series {
  std::string label;  // empty: no legend entry
  std::vector<double> x, y;
  bool markers = false;  // points instead of a line
  std::array<double, 3> rgb{0.0, 0.0, 0.0};
};

struct Plot {
  std::string title, x_label, y_label;
  std::vector<Series> series;
};

// Writes the plot; the axes span the data. Throws std::runtime_error when Cairo cannot write.
void write_png(const Plot& plot, const std::filesystem::path& path, int width = 900,
               int height = 560);

}  // namespace sph::bench
