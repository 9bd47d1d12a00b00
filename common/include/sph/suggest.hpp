// "Did you mean ...?" for a mistyped name (a subcommand, a case key): the known name nearest by
// edit distance, when it is near enough to be a typo.
#pragma once

#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace sph {

// Levenshtein distance (insertions, deletions, substitutions; a swap of neighbours counts one).
std::size_t edit_distance(std::string_view a, std::string_view b);

// The known name nearest to `name`, when at most a third of its length (and at least 1, at
// most 3) edits away; nothing otherwise or when `name` is itself known.
std::optional<std::string> nearest(std::string_view name, const std::vector<std::string>& known);

// " (did you mean \"X\"?)" for nearest(), or "".
std::string did_you_mean(std::string_view name, const std::vector<std::string>& known);

}  // namespace sph
