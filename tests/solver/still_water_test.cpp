// A short still-water run (reference/hydrostatic.md): the shipped case
// cases/hydrostatic.json (H/Δx = 40, the scheme's defaults, shifting on) over t √(g/H) = 6
// instead of 50 stays still: the bottom pressure within 0.5 % of the exact state's at every sample
// (and the exact state's own error near 0), max |u| / √(gH) below
// 2·10⁻³ and not growing after the start-up's acoustic transient, no particle lost or in a wall,
// mass exact, and free-surface flags on the top layer only. With the shift sized by the reference
// speed instead of the flow's (scheme.shifting_speed), the water does not settle.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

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

constexpr double kDepth = 1.0, kGravity = 9.81, kDx = 0.025;
constexpr double kStill = 2e-3;           // the largest max |u| / √(gH) of water that stays still
constexpr double kStartUp = 5e-3;         // the same in the start-up's acoustic transient
constexpr double kBottomPressure = 5e-3;  // the largest bottom pressure error

// The shipped case to t = 2 (t √(g/H) = 6.3), with `overrides`.
Simulation short_run(const std::vector<std::string>& overrides = {}) {
  std::ifstream in("cases/hydrostatic.json");
  EXPECT_TRUE(in) << "run from the project root";
  nlohmann::json j = nlohmann::json::parse(in);
  apply_override(j, "end_time=2.0");
  apply_override(j, "output.every=0.25");
  for (const auto& o : overrides) apply_override(j, o);
  j.erase("probes");
  const Scene scene = make_scene(Case::from_json(j));
  EXPECT_TRUE(scene.still_water);
  return assemble(scene);
}

// The largest max |u| / √(gH) of the samples in (t0, t1].
double largest_speed(const Samples& samples, double t0, double t1) {
  double m = 0.0;
  for (const auto& x : samples.samples) {
    if (x.t > t0 && x.t <= t1) m = std::max(m, x.diagnostics.max_speed);
  }
  return m / std::sqrt(kGravity * kDepth);
}

// The largest error `name` of the samples in (t0, t1].
double largest_error(const Samples& samples, const std::string& name, double t0, double t1) {
  double m = 0.0;
  for (const auto& x : samples.samples) {
    if (x.t > t0 && x.t <= t1) m = std::max(m, x.errors.at(name));
  }
  return m;
}

TEST(StillWater, ShortCoarseRunStaysStill) {
  const double H = kDepth, dx = kDx;
  Simulation sim = short_run();
  double m0 = 0;
  for (std::size_t i = 0; i < sim.rows(); ++i) m0 += sim.particles().m[i];

  Samples samples;
  RunControl control;
  ASSERT_EQ(sim.run(samples, control), RunOutcome::kFinished);
  const nlohmann::json s = sim.summary();
  // The run starts from the exact state, which the errors measure against (scene.hpp): its
  // bottom pressure error is the probe's alone, where against ρ0 g H it would be g H/(2 c0²)
  // = 0.25 %. From then on, the largest is the bound.
  ASSERT_FALSE(samples.samples.empty());
  EXPECT_EQ(samples.samples.front().t, 0.0);
  EXPECT_LT(samples.samples.front().errors.at("bottom_pressure"), 2e-4);
  EXPECT_LT(largest_error(samples, "bottom_pressure", -1.0, 2.0), kBottomPressure);
  EXPECT_EQ(s["errors"]["bottom_pressure_max"].get<double>(),
            largest_error(samples, "bottom_pressure", -1.0, 2.0));
  EXPECT_LT(s["diagnostics"]["max_speed_rel"].get<double>(), kStill);
  EXPECT_EQ(s["diagnostics"]["lost_particles"].get<int>(), 0);
  EXPECT_NEAR(s["diagnostics"]["mass"].get<double>(), m0, 1e-12 * m0);  // summed in another order

  // Not growing: the speeds of the second half stay below the largest of the first.
  const double first_half = largest_speed(samples, -1.0, 1.0);
  const double second_half = largest_speed(samples, 1.0, 2.0);
  EXPECT_LT(second_half, kStill);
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

// The shift sized by the reference speed (√(gH) here) keeps rearranging the particles of water
// that has never moved, and the pressure's regularising part turns that into motion: the second
// half's speeds break the bound that the shipped scheme, which sizes the shift by the largest
// speed the flow has had (the start-up's, under 3·10⁻³ √(gH)), stays under.
TEST(StillWater, ShiftingSizedByTheReferenceSpeedKeepsTheWaterStirred) {
  Samples samples;
  RunControl control;
  Simulation sim = short_run({"scheme.shifting_speed=reference"});
  ASSERT_EQ(sim.run(samples, control), RunOutcome::kFinished);
  const double stirred = largest_speed(samples, 1.0, 2.0);
  RecordProperty("second_half_speed", std::to_string(stirred));
  EXPECT_GT(stirred, kStill);
}

// The wall ghosts above the waterline mirror air. Kept whole (scheme.dry_ghosts = "full"), they
// push the water at each top corner away from the wall and down, and the corner particles throw
// waves across the tank in the first tenth of a second; emptied (the default), they do not.
TEST(StillWater, GhostsThatMirrorAirDoNotPushTheWaterAtTheWalls) {
  const auto start_up = [](const std::vector<std::string>& overrides) {
    Samples samples;
    RunControl control;
    std::vector<std::string> o = {"end_time=0.3", "output.every=0.025"};
    o.insert(o.end(), overrides.begin(), overrides.end());
    Simulation sim = short_run(o);
    EXPECT_EQ(sim.run(samples, control), RunOutcome::kFinished);
    return largest_speed(samples, 0.0, 0.3);
  };
  const double emptied = start_up({});
  const double kept = start_up({"scheme.dry_ghosts=full"});
  RecordProperty("start_up_speed", std::to_string(emptied));
  RecordProperty("start_up_speed_full_ghosts", std::to_string(kept));
  EXPECT_LT(emptied, kStartUp);
  EXPECT_GT(kept, 4.0 * kStartUp);
}

}  // namespace
}  // namespace sph
