// Drawing in a terminal: a progress bar, and a small plot of a series' recent history made of
// block characters (U+2581..U+2588), scaled to the series' own range.
#pragma once

#include <string>
#include <vector>

#include "sph/progress.hpp"

namespace sph::client {

// The progress bar and durations of common/ (sph-run draws the same).
using sph::format_duration;
using sph::progress_bar;

// The last `width` values (fewer when there are fewer) as `height` rows of text, top row
// first; each column a bar from the bottom, in eighths of a row. A flat series sits at the
// bottom. Non-finite values leave their column blank.
std::vector<std::string> text_plot(const std::vector<double>& values, int width, int height);

// One row: text_plot(values, width, 1).
std::string sparkline(const std::vector<double>& values, int width);

// "38.9 kB", "1.2 MB".
std::string format_bytes(double bytes);
// A number in at most `digits` significant digits ("1.482", "-0.0213", "4.21e+07").
std::string format_number(double v, int digits = 4);

}  // namespace sph::client
