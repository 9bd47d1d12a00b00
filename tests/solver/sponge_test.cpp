// Sponge layers (sponge.hpp) absorb sound at the sides they line, where a wall or an imposed
// inflow velocity would send it back: each test measures the sound left in the domain after
// many crossings, with the layer and without it (the same run, so the test fails when the
// layer stops absorbing).
#include <gtest/gtest.h>

#include <cmath>

#include "channel_cases.hpp"
#include "sph/case_error.hpp"

namespace sph {
namespace {

using nlohmann::json;

using test::Collector;
using test::probe_rms_after;
using test::run_case;

// A closed tank 1 x 3 (c0 = 10, a crossing in 0.3) whose fluid starts at 0.1 upwards: the
// start sends a plane wave of amplitude ρ0 c0 v = 1 up and down between the bottom and the top,
// where the walls reflect it. With the layers, 0.75 wide, lining both (ν = 0.001: the sound
// decays mostly by the δ-term).
double tank_sound(bool sponge) {
  json j = {
      {"name", "sponge_tank"},
      {"dx", 0.05},
      {"end_time", 3.0},
      {"fluid", {{"rho0", 1.0}, {"nu", 0.001}}},
      {"reference", {{"velocity", 1.0}, {"length", 1.0}}},
      {"domain", {{"min", {0.0, 0.0}}, {"max", {1.0, 3.0}}}},
      {"initial", {{"flow", "uniform"}, {"velocity", {0.0, 0.1}}}},
      {"walls",
       {{{"side", "left"}},
        {{"side", "right"}},
        {{"side", "bottom"}, {"condition", "free_slip"}},
        {{"side", "top"}, {"condition", "free_slip"}}}},
      {"probes", {{{"name", "p_mid"}, {"type", "pressure"}, {"point", {0.5, 1.5}}}}},
      {"output", {{"every", 0.01}, {"snapshot_every", 3.0}}},
  };
  if (sponge) j["sponge"] = {{"width", 0.75}, {"sides", {"bottom", "top"}}};
  Collector rec;
  const json summary = run_case(j, rec);
  if (sponge) {
    EXPECT_EQ(summary.at("sponge").at("sides").size(), 2u);
    EXPECT_NEAR(summary.at("sponge").at("strength").get<double>(), 9.0 * 10.0 / 0.75, 1e-9);
  }
  return probe_rms_after(rec.samples, "p_mid", 1.5);  // after five crossings
}

TEST(Sponge, LayersAtTheWallsAbsorbTheSoundOfAnImpulsiveStart) {
  const double walls = tank_sound(false);
  const double lined = tank_sound(true);
  // Measured: 0.082 (of 1 at the start: the δ-term and viscosity take the rest) and 7e-5.
  EXPECT_GT(walls, 0.05) << "the walls alone should keep the start's sound ringing";
  EXPECT_LT(lined, 0.05 * walls) << "with the walls alone " << walls;
}

// The open channel of open_channel_test's echo test with a fixed outlet pressure, so that the
// start's sound comes back from the outlet; the inflow, imposing its velocity, reflects it
// again, unless a layer lines the inflow's side.
double channel_echo(bool sponge) {
  json j = test::echo_channel_case(/*non_reflecting_outlet=*/false);
  if (sponge) j["sponge"] = {{"width", 1.0}, {"sides", {"left"}}};
  Collector rec;
  run_case(j, rec);
  return probe_rms_after(rec.samples, "p_mid", 3.0);
}

TEST(Sponge, ALayerAtTheInflowAbsorbsTheEchoOfAFixedPressureOutlet) {
  const double bare = channel_echo(false);
  const double lined = channel_echo(true);
  // Measured: 0.18 and 8e-7.
  EXPECT_GT(bare, 0.05);
  EXPECT_LT(lined, 0.05 * bare) << "without the layer " << bare;
}

TEST(Sponge, TheOutflowSideIsRefusedWithItsPath) {
  json j = test::channel_case(0.1, 1.0, 100.0, 0.0, 8.0, 6.0, false);
  j["sponge"] = {{"sides", {"left", "right"}}};
  try {
    Case::from_json(j);
    FAIL() << "accepted a sponge on the outflow's side";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), "/sponge/sides/1") << e.what();
  }
  j["sponge"] = json::object();  // the default: the walls and the inflow
  const Case c = Case::from_json(j);
  ASSERT_TRUE(c.sponge.has_value());
  EXPECT_EQ(c.sponge->sides.size(), 3u);
  EXPECT_DOUBLE_EQ(c.sponge->width, 2.0);
}

}  // namespace
}  // namespace sph
