// Line plots as SVG (or PNG), drawn with Cairo: a few series (lines, or markers), the bands an
// expectation allows (shaded, with dashed limits), axes with round-numbered ticks and a legend.
// The one plot module of the project: validation reports (sphctl) and the benchmarks draw with it.
#pragma once

#include <array>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace sph {

struct PlotSeries {
  std::string label;  // empty: no legend entry
  std::vector<double> x, y;
  bool markers = false;                                     // points instead of a line
  std::optional<std::array<double, 3>> rgb = std::nullopt;  // default: the palette, by position
  bool operator==(const PlotSeries&) const = default;
};

// A horizontal band of allowed values; an open side reaches the edge of the plot.
struct PlotBand {
  std::string label;  // empty: not listed in the legend (the mirror of another band)
  std::optional<double> min, max;
  bool operator==(const PlotBand&) const = default;
};

struct Figure {
  std::string title, x_label, y_label;
  std::vector<PlotSeries> series;
  std::vector<PlotBand> bands{};
  bool operator==(const Figure&) const = default;
};

// Writes the figure as SVG, or as PNG when `path` ends in .png; its y range spans the data
// and the bands' finite limits. Throws std::runtime_error when the file cannot be written.
void write_plot(const Figure& figure, const std::filesystem::path& path, int width = 760,
                int height = 420);

}  // namespace sph
