// Reading a benchmark's case: the JSON file (the benchmarks run from the project root) with
// `--set KEY=VALUE` overrides applied, as sph-run does.
#pragma once

#include <nlohmann/json.hpp>
#include <string>
#include <vector>

namespace sph::bench {

// Throws std::runtime_error naming the file when it cannot be opened or parsed.
nlohmann::json read_case(const std::string& path, const std::vector<std::string>& sets = {});

// Runs a case to its end on `threads` OpenMP threads, writing nothing; returns its summary.
nlohmann::json run_summary(const nlohmann::json& doc, int threads);

}  // namespace sph::bench
