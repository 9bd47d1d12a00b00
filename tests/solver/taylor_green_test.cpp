// Whole Taylor–Green runs (reference/taylor_green.md): accuracy at the shipped
// resolution, convergence under refinement, and the accuracy TIC buys under tension.
#include <gtest/gtest.h>

#include <fmt/format.h>

#include <fstream>
#include <utility>
#include <vector>

#include "sph/case.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

using test::errors_at_end;

// The shipped case at L/Δx = 50, Re = 100, to t = 1: what ../shared/checks/solver-core asks.
TEST(TaylorGreen, ShippedCaseAtFiftyParticlesPerLength) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream("cases/taylor_green.json"));
  j["dx"] = 0.02;
  j["end_time"] = 1.0;
  const auto e = errors_at_end(j);
  RecordProperty("decay", std::to_string(e.at("decay")));
  RecordProperty("velocity_l2", std::to_string(e.at("velocity_l2")));
  EXPECT_LT(e.at("decay"), 0.02);
  EXPECT_LT(e.at("velocity_l2"), 0.05);
  EXPECT_LT(e.at("kinetic_energy"), 0.05);
}

// The decay error at L/Δx = 50, Re = 100, is under 0.5 % whatever the output interval: with
// Morris's operator uncorrected it was 0.78-0.93 %, its kernel's smoothing error (kernel_test.cpp,
// viscous_operator_test.cpp). The max over particles that `decay` takes moves with the particle
// that happens to sit nearest the peak (0.31 % with output every 0.01, 0.13 % every 0.2); the
// vortex's amplitude projected on its mode (`decay_mode`) is the same for both to 10⁻⁴.
TEST(TaylorGreen, DecayErrorAtFiftyParticlesPerLengthIsUnderHalfAPercentForAnyOutputInterval) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream("cases/taylor_green.json"));
  j["dx"] = 0.02;
  j["end_time"] = 1.0;
  std::vector<double> modes;
  for (const double every : {0.01, 0.2}) {
    j["output"]["every"] = every;
    const auto e = errors_at_end(j);
    const double decay = e.at("decay"), mode = e.at("decay_mode");
    RecordProperty(fmt::format("decay_every_{}", every), std::to_string(decay));
    RecordProperty(fmt::format("decay_mode_every_{}", every), std::to_string(mode));
    EXPECT_LT(decay, 0.005) << "output every " << every;
    EXPECT_LT(mode, 0.005) << "output every " << every;
    modes.push_back(mode);
  }
  EXPECT_NEAR(modes[0], modes[1], 1e-4);
}

// The shipped case (a jittered start, Taylor-corrected shifting at twice the paper's strength,
// Morris's viscous operator with its smoothing error corrected, c0 = 20 U) converges from L/Δx = 25
// at Re = 100 and 1000, where the paper's plain scheme on a lattice stagnated (2.4 % -> 2.6 %, 7.5
// % -> 7.8 %): the lattice collapsed under the strain of the hyperbolic points around t = 0.2
// (bench-taylor-green --study).
TEST(TaylorGreen, ShippedCaseConvergesFromTwentyFiveParticlesPerLength) {
  nlohmann::json j = nlohmann::json::parse(std::ifstream("cases/taylor_green.json"));
  j["end_time"] = 1.0;
  for (const auto& [re, limit] : {std::pair{100.0, 0.01}, std::pair{1000.0, 0.03}}) {
    j["fluid"]["nu"] = 1.0 / re;
    j["dx"] = 0.04;
    const double coarse = errors_at_end(j).at("velocity_l2");
    j["dx"] = 0.02;
    const double fine = errors_at_end(j).at("velocity_l2");
    RecordProperty(fmt::format("velocity_l2_re{}", re), fmt::format("{} -> {}", coarse, fine));
    EXPECT_LT(fine, coarse) << "Re " << re;
    EXPECT_LT(fine, limit) << "Re " << re;
  }
}

// At Re = 10 the viscous decay dominates and the error is the discretisation's: halving Δx
// must cut every error by more than half (the scheme is close to second order here).
TEST(TaylorGreen, ConvergesUnderRefinementAtRe10) {
  const auto coarse = errors_at_end(test::taylor_green_case(0.05, 0.5, 0.1));
  const auto fine = errors_at_end(test::taylor_green_case(0.025, 0.5, 0.1));
  for (const char* k : {"decay", "velocity_l2", "kinetic_energy"}) {
    RecordProperty(std::string(k) + "_coarse", std::to_string(coarse.at(k)));
    RecordProperty(std::string(k) + "_fine", std::to_string(fine.at(k)));
    EXPECT_LT(fine.at(k), 0.5 * coarse.at(k)) << k;
  }
  EXPECT_LT(fine.at("decay"), 0.035);
  EXPECT_LT(fine.at("velocity_l2"), 0.035);
  EXPECT_LT(fine.at("kinetic_energy"), 0.07);
}

// Re = 1000 with the whole fluid under tension (a uniform -5 added to the pressure): the
// conservative pressure term drives the tensile instability, which the shifting holds back
// only at the cost of accuracy; TIC (paper eq. 4) keeps the velocity field accurate.
TEST(TaylorGreen, TicKeepsAccuracyUnderTension) {
  nlohmann::json j = test::taylor_green_case(0.02, 3.0, 0.001);
  j["fluid"]["c0"] = 10.0;
  j["initial"]["background_pressure"] = -5.0;
  const auto with_tic = errors_at_end(j);
  j["scheme"]["tic"] = false;
  const auto without_tic = errors_at_end(j);
  RecordProperty("velocity_l2_with_tic", std::to_string(with_tic.at("velocity_l2")));
  RecordProperty("velocity_l2_without_tic", std::to_string(without_tic.at("velocity_l2")));
  EXPECT_LT(with_tic.at("velocity_l2"), 0.06);
  EXPECT_GT(without_tic.at("velocity_l2"), 2.0 * with_tic.at("velocity_l2"));
}

}  // namespace
}  // namespace sph
