// A short still-water run (reference/hydrostatic.md): the shipped case
// cases/hydrostatic.json (H/Δx = 40) over t √(g/H) = 6 instead of 50 stays still: the bottom
// pressure within 1 % of ρ0 g H, max |u| / √(gH) below 5·10⁻³ and not growing after the first
// acoustic transient, no particle lost or in a wall, mass exact, and free-surface flags on the
// top layer only.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "sph/case.hpp"
#include "sph/json_paths.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace sph {
namespace {

class Samples final : public Observer {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

TEST(StillWater, ShortCoarseRunStaysStill) {
  std::ifstream in("cases/hydrostatic.json");
  ASSERT_TRUE(in) << "run from the project root";
  nlohmann::json j = nlohmann::json::parse(in);
  const double H = 1.0, g = 9.81, dx = 0.025;
  apply_override(j, "end_time=2.0");  // t √(g/H) = 6.3
  apply_override(j, "output.every=0.25");
  j.erase("probes");
  const Scene scene = make_scene(Case::from_json(j));
  ASSERT_TRUE(scene.still_water);
  Simulation sim = assemble(scene);
  double m0 = 0;
  for (std::size_t i = 0; i < sim.rows(); ++i) m0 += sim.particles().m[i];

  Samples samples;
  RunControl control;
  ASSERT_EQ(sim.run(samples, control), RunOutcome::kFinished);
  const nlohmann::json s = sim.summary();
  EXPECT_LT(s["errors"]["bottom_pressure"].get<double>(), 0.01);
  EXPECT_LT(s["diagnostics"]["max_speed_rel"].get<double>(), 5e-3);
  EXPECT_EQ(s["diagnostics"]["lost_particles"].get<int>(), 0);
  EXPECT_NEAR(s["diagnostics"]["mass"].get<double>(), m0, 1e-12 * m0);  // summed in another order

  // Not growing: the speeds of the second half stay below the largest of the first.
  const double scale = std::sqrt(g * H);
  double first_half = 0.0, second_half = 0.0;
  for (const auto& x : samples.samples) {
    double& m = x.t <= 1.0 ? first_half : second_half;
    m = std::max(m, x.diagnostics.max_speed / scale);
  }
  EXPECT_LT(second_half, 5e-3);
  EXPECT_LE(second_half, first_half);

  // Free-surface flags on the top layer only, and on most of it.
  const Particles& p = sim.particles();
  std::size_t flagged = 0;
  for (std::size_t i = 0; i < sim.rows(); ++i) {
    if (!(p.flags[i] & flag::kFreeSurface)) continue;
    ++flagged;
    EXPECT_GT(p.r[1][i], H - 1.5 * dx) << "flagged at " << p.position(i).transpose();
  }
  const double columns = 2.0 / dx;
  EXPECT_GE(static_cast<double>(flagged), 0.9 * columns);
  EXPECT_LE(static_cast<double>(flagged), columns + 2);
}

}  // namespace
}  // namespace sph
