// Multi-rate stepping of refined runs (scheme.multirate, simulation.hpp): every level meets at the
// end of a step, each having taken 2^k steps of its own; a uniform flow stays uniform; a Taylor–
// Green vortex with a refined patch keeps the single-Δt run's accuracy for fewer pair
// interactions; a restart continues bit-identically; the neighbour list's skins by level.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <map>

#include "sph/case.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

namespace fs = std::filesystem;

Simulation make(const nlohmann::json& j, int threads = 2) {
  RunOptions o;
  o.threads = threads;
  return assemble(make_scene(Case::from_json(j)), o);
}

// Uniform flow U = (1, 0) through a periodic 4 x 2 box with two nested circles about (2, 1)
// (cases/refinement_uniform_flow.json at a coarser dx).
nlohmann::json free_stream_case(double dx, double end_time, bool multirate) {
  nlohmann::json c = test::taylor_green_case(dx, end_time);
  c["name"] = "multirate_free_stream_test";
  c["domain"] = {{"min", {0.0, 0.0}}, {"max", {4.0, 2.0}}, {"periodic", {true, true}}};
  c["initial"] = {{"flow", "uniform"}, {"velocity", {1.0, 0.0}}};
  c["refinement"] = {
      {{"level", 1}, {"circle", {{"centre", {2.0, 1.0}}, {"radius", 0.6}}}},
      {{"level", 2}, {"circle", {{"centre", {2.0, 1.0}}, {"radius", 0.3}}}},
  };
  c["scheme"]["multirate"] = multirate;
  return c;
}

// A Taylor–Green vortex at Re = 50 with a level-1 circle off the cells' symmetry lines.
nlohmann::json vortex_patch_case(double dx, double end_time, bool multirate) {
  nlohmann::json c = test::taylor_green_case(dx, end_time, 0.02);
  c["name"] = "multirate_vortex_patch_test";
  c["refinement"] = {{{"level", 1}, {"circle", {{"centre", {0.4, 0.35}}, {"radius", 0.2}}}}};
  c["output"]["every"] = 0.1;
  c["scheme"]["multirate"] = multirate;
  return c;
}

TEST(MultiRate, EveryLevelEndsTheStepAtTheSameTimeWithItsOwnStep) {
  Simulation single = make(free_stream_case(0.05, 1.0, false));
  Simulation multi = make(free_stream_case(0.05, 1.0, true));
  single.step();
  multi.step();
  // The finest level sets the single Δt; multi-rate, level 0 takes a step 2^finest times as long
  // (the acoustic limits scale with h, and the flow is uniform).
  const int finest = static_cast<int>(single.summary()["particles_by_level"].size()) - 1;
  ASSERT_EQ(finest, 2);
  EXPECT_NEAR(multi.last_dt() / single.last_dt(), std::exp2(finest), 1e-9);
  EXPECT_DOUBLE_EQ(multi.time(), multi.last_dt());
  // A uniform flow carries every particle, whatever its level, by U Δt: a level that took more or
  // fewer steps than 2^k, or ended them elsewhere, would be off by a multiple of its step.
  // (Without shifting, which moves the particles at a level interface, where lattices meet.)
  nlohmann::json unshifted = free_stream_case(0.05, 1.0, true);
  unshifted["scheme"]["shifting"] = false;
  Simulation again = make(unshifted);
  const Particles before = again.particles();
  again.step();
  // The particles active before and after (the step's end may split or merge some).
  const Particles& after = again.particles();
  std::map<std::int64_t, std::size_t> row_of;
  for (std::size_t i = 0; i < after.size(); ++i) row_of[after.id[i]] = i;
  std::map<int, int> per_level;
  double worst = 0.0;
  for (std::size_t i = 0; i < before.size(); ++i) {
    if (before.kind[i] != Kind::kFluid) continue;
    const auto found = row_of.find(before.id[i]);
    if (found == row_of.end()) continue;
    const std::size_t j = found->second;
    double dx = after.r[0][j] - before.r[0][i];
    const double width = 4.0;  // the periodic domain's
    dx -= width * std::round(dx / width);
    worst =
        std::max({worst, std::abs(dx - again.time()), std::abs(after.r[1][j] - before.r[1][i])});
    ++per_level[before.level[i]];
  }
  EXPECT_EQ(per_level.size(), 3u);
  EXPECT_LT(worst, 1e-12);
}

TEST(MultiRate, AUniformFlowThroughTwoLevelsStaysUniform) {
  // Over a whole period the flow crosses both levels (splits and merges at each interface).
  nlohmann::json c = free_stream_case(0.05, 4.0, true);
  c["output"]["every"] = 0.5;
  const auto e = test::errors_at_end(c);
  EXPECT_LT(e.at("velocity_max"), 1e-10);
  EXPECT_LT(e.at("pressure_max"), 1e-9);
  EXPECT_LT(std::abs(e.at("mass")), 1e-12);
}

TEST(MultiRate, AUniformFlowUnderPressureStaysUniformAcrossTheInterfaces) {
  // Under a uniform pressure the pressure term at a particle sums p_i + p_j against a kernel
  // gradient that only a consistent set of positions cancels: a fine particle held at the start of
  // a coarse step lags its coarse neighbours by U Δt and is pushed. Predicted, it is where it
  // will be. (One Δt for all levels as the yardstick: the interface's own defect.)
  const auto velocity_max = [](bool multirate) {
    nlohmann::json c = free_stream_case(0.05, 0.5, multirate);
    c["initial"]["background_pressure"] = 1.0;
    c["scheme"]["shifting"] = false;
    c["output"]["every"] = 0.25;
    return test::errors_at_end(c).at("velocity_max");
  };
  const double single = velocity_max(false), multi = velocity_max(true);
  std::printf("max |u - U| / U to t = 0.5: %.3g with one dt, %.3g multi-rate\n", single, multi);
  // Measured: 0.068 with one Δt, 0.063 multi-rate, 0.13 with the finer levels held.
  EXPECT_LT(multi, 1.3 * single) << "single " << single << ", multi-rate " << multi;
}

TEST(MultiRate, TheMomentumDriftAcrossAnInterfaceIsSmall) {
  // Without TIC every pair force is antisymmetric, and with one Δt a refined vortex keeps its
  // momentum to 1e-14 of Σ m|u| (refinement_test.cpp). Multi-rate, a pair across an interface is
  // evaluated at two times, one per side: the drift that leaves, over 120 steps.
  nlohmann::json c = vortex_patch_case(0.04, 1.0, true);
  c["scheme"]["tic"] = false;
  Simulation sim = make(c);
  const auto momentum = [](const Particles& p) {
    Vec m = Vec::Zero();
    for (std::size_t i = 0; i < p.size(); ++i) {
      if (p.kind[i] == Kind::kFluid) m += p.m[i] * p.velocity(i);
    }
    return m;
  };
  const Vec p0 = momentum(sim.particles());
  double scale = 0;
  for (std::size_t i = 0; i < sim.particles().size(); ++i) {
    scale += sim.particles().m[i] * sim.particles().velocity(i).norm();
  }
  for (int s = 0; s < 60; ++s) sim.step();
  const double drift = (momentum(sim.particles()) - p0).norm() / scale;
  RecordProperty("momentum_drift", std::to_string(drift));
  std::printf("momentum drift over t = %g: %.3g of sum m|u|\n", sim.time(), drift);
  EXPECT_GT(drift, 1e-13);  // not conservative: this measures something
  EXPECT_LT(drift, 1e-3);
}

TEST(MultiRate, ARefinedVortexKeepsTheSingleStepAccuracyForFewerPairs) {
  Simulation single = make(vortex_patch_case(0.04, 1.0, false));
  Simulation multi = make(vortex_patch_case(0.04, 1.0, true));
  RunControl control;
  Observer quiet;
  single.run(quiet, control);
  multi.run(quiet, control);
  const double e1 = single.summary()["errors"]["velocity_l2"].get<double>();
  const double em = multi.summary()["errors"]["velocity_l2"].get<double>();
  // Both about 6 %: the coarse levels' larger steps change the error by a few per cent of it.
  EXPECT_NEAR(em, e1, 0.1 * e1) << "single " << e1 << ", multi-rate " << em;
  // The coarse level (most of the box) computes half as often.
  EXPECT_LT(static_cast<double>(multi.pair_interactions()),
            0.75 * static_cast<double>(single.pair_interactions()));
}

TEST(MultiRate, TheNeighbourSkinsDoublePerCoarserLevelOrAreTheFinestsEverywhere) {
  nlohmann::json j = free_stream_case(0.05, 0.1, true);
  j["scheme"]["neighbour_skin"] = 2.0;
  const double finest = 2.0 * 0.05 / 4.0;  // 2 spacings of level 2
  {
    Simulation sim = make(j);
    EXPECT_DOUBLE_EQ(sim.neighbours().skin_of_level(2), finest);
    EXPECT_DOUBLE_EQ(sim.neighbours().skin_of_level(0), 4.0 * finest);
    EXPECT_TRUE(sim.skins_by_level());
  }
  j["scheme"]["neighbour_skin_by_level"] = false;
  Simulation sim = make(j);
  for (int k = 0; k <= 2; ++k) EXPECT_DOUBLE_EQ(sim.neighbours().skin_of_level(k), finest) << k;
  EXPECT_FALSE(sim.skins_by_level());
  // The list still covers every pair within the support as the particles move: the run's
  // summary counts the builds each level called for, level 0 (the fastest to reach its small
  // skin here) among them.
  RunControl control;
  struct Quiet : Observer {
  } quiet;
  ASSERT_EQ(sim.run(quiet, control), RunOutcome::kFinished);
  const auto called = sim.summary().at("neighbour_builds_called_by_level");
  ASSERT_EQ(called.size(), 3u);
  EXPECT_GT(called.at(0).get<int>(), 0);
}

TEST(MultiRate, ARestartContinuesBitIdentically) {
  const fs::path out = test::fresh_dir("restart_multirate");
  fs::create_directories(out);
  const nlohmann::json j = vortex_patch_case(0.05, 1.0, true);
  Simulation uninterrupted = make(j, 1);
  for (int s = 0; s < 20; ++s) uninterrupted.step();
  uninterrupted.write_checkpoint(out / "checkpoint.h5");
  for (int s = 0; s < 20; ++s) uninterrupted.step();

  RunOptions o;
  o.threads = 2;
  Simulation resumed = restart(out / "checkpoint.h5", o);
  for (int s = 0; s < 20; ++s) resumed.step();
  EXPECT_EQ(resumed.time(), uninterrupted.time());
  test::expect_identical(resumed.particles(), uninterrupted.particles());
  fs::remove_all(out);
}

}  // namespace
}  // namespace sph
