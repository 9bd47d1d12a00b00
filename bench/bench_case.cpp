#include "bench_case.hpp"

#include <fstream>
#include <stdexcept>

#include "sph/json_paths.hpp"

namespace sph::bench {

nlohmann::json read_case(const std::string& path, const std::vector<std::string>& sets) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (run from the project root)");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw std::runtime_error(path + " is not valid JSON");
  for (const auto& s : sets) sph::apply_override(j, s);
  return j;
}

}  // namespace sph::bench
