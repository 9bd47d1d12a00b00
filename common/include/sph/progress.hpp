// How progress is shown, the same in sph-run and sphctl: a text progress bar and a duration.
#pragma once

#include <string>

namespace sph {

// "[##########----------]" for `fraction` (clamped to [0, 1]); `width` counts the brackets.
std::string progress_bar(double fraction, int width);

// "3.2 s", "42 s", "3 min 05 s", "2 h 10 min"; "?" for a negative (unknown) time.
std::string format_duration(double seconds);

}  // namespace sph
