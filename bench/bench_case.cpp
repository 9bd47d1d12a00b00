#include "bench_case.hpp"

#include <fstream>
#include <stdexcept>

#include "sph/case.hpp"
#include "sph/json_paths.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::bench {

nlohmann::json read_case(const std::string& path, const std::vector<std::string>& sets) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path + " (run from the project root)");
  nlohmann::json j = nlohmann::json::parse(in, nullptr, /*allow_exceptions=*/false);
  if (j.is_discarded()) throw std::runtime_error(path + " is not valid JSON");
  for (const auto& s : sets) sph::apply_override(j, s);
  return j;
}

nlohmann::json run_summary(const nlohmann::json& doc, int threads) {
  sph::RunOptions o;
  o.threads = threads;
  sph::Simulation sim = sph::assemble(sph::make_scene(sph::Case::from_json(doc)), o);
  sph::Observer quiet;
  sph::RunControl control;
  sim.run(quiet, control);
  return sim.summary();
}

}  // namespace sph::bench
