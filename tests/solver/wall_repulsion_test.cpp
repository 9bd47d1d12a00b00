// The walls' short-range repulsion (wall_repulsion.hpp) on the shipped dam break
// (cases/dam_break.json, to t = 1.0, the surge front at x ≈ 7): with it no fluid particle
// crosses the floor, and the put-back safeguard never fires; without it the tip of the surge
// front sinks through the floor and is put back, so the test can fail.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <fstream>

#include "sph/case.hpp"
#include "sph/json_paths.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace sph {
namespace {

nlohmann::json wall_reflections(bool repulsion) {
  std::ifstream in("cases/dam_break.json");
  EXPECT_TRUE(in) << "run from the project root";
  nlohmann::json j = nlohmann::json::parse(in);
  apply_override(j, "end_time=1.0");
  apply_override(j, fmt::format("scheme.wall_repulsion={}", repulsion));
  j.erase("probes");
  RunOptions o;
  o.threads = 2;
  Simulation sim = assemble(make_scene(Case::from_json(j)), o);
  Observer none;
  RunControl control;
  EXPECT_EQ(sim.run(none, control), RunOutcome::kFinished);
  return sim.summary();
}

TEST(WallRepulsion, NoParticleCrossesTheFloorOfTheDamBreak) {
  const nlohmann::json with = wall_reflections(true);
  EXPECT_EQ(with["diagnostics"]["wall_reflections"].get<std::int64_t>(), 0);
  EXPECT_EQ(with["diagnostics"]["lost_particles"].get<std::int64_t>(), 0);
  // The tip rests above the floor, inside the spring's reach r0 = Δx/4 but not on the floor.
  const double nearest = with["wall_repulsion"]["min_distance_over_dx"].get<double>();
  EXPECT_GT(nearest, 0.1);
  EXPECT_LT(nearest, with["wall_repulsion"]["r0_over_dx"].get<double>());

  const nlohmann::json without = wall_reflections(false);
  EXPECT_FALSE(without.contains("wall_repulsion"));
  EXPECT_GT(without["diagnostics"]["wall_reflections"].get<std::int64_t>(), 20);
}

}  // namespace
}  // namespace sph
