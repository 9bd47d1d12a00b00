// Small open-channel cases for the tests of bodies, open boundaries and forces, built in code so
// each test states what it runs.
#pragma once

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <vector>

#include "sph/case.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace sph::test {

// A channel [x0, x1] x [-w/2, w/2] with free-slip walls at the bottom and the top, an inflow on
// the left and an outflow on the right, and a circle of diameter 1 at the origin unless
// `body` is false. U = 1, D = 1, ν = 1/Re.
inline nlohmann::json channel_case(double dx, double end_time, double re, double x0, double x1,
                                   double width, bool body = true) {
  nlohmann::json c = {
      {"name", "channel_test"},
      {"dx", dx},
      {"end_time", end_time},
      {"fluid", {{"rho0", 1.0}, {"nu", 1.0 / re}}},
      {"reference", {{"velocity", 1.0}, {"length", 1.0}}},
      {"domain", {{"min", {x0, -0.5 * width}}, {"max", {x1, 0.5 * width}}}},
      {"initial", {{"flow", "rest"}}},
      {"walls",
       {{{"side", "bottom"}, {"condition", "free_slip"}},
        {{"side", "top"}, {"condition", "free_slip"}}}},
      {"inflow", {{"ramp_time", 1.0}}},
      {"outflow", nlohmann::json::object()},
      {"output", {{"every", 0.25}, {"snapshot_every", end_time}}},
  };
  if (body) {
    c["bodies"] = {
        {{"name", "cylinder"}, {"shape", "circle"}, {"centre", {0.0, 0.0}}, {"radius", 0.5}}};
  }
  return c;
}

// The empty channel [0, 4] x [-1/2, 1/2] started abruptly (the inflow ramped over 0.1), to t = 6,
// with a pressure probe at its middle: the start's sound and what the ends send back of it.
inline nlohmann::json echo_channel_case(bool non_reflecting_outlet) {
  nlohmann::json j = channel_case(0.05, 6.0, 100.0, 0.0, 4.0, 1.0, false);
  j["inflow"] = {{"ramp_time", 0.1}};
  j["outflow"] = {{"non_reflecting", non_reflecting_outlet}};
  j["probes"] = {{{"name", "p_mid"}, {"type", "pressure"}, {"point", {2.0, 0.0}}}};
  j["output"]["every"] = 0.02;
  return j;
}

// Keeps every sample of a run.
class Collector : public Observer {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

// Runs j to its end (writing into out_dir where it is given) and returns its summary.
inline nlohmann::json run_case(const nlohmann::json& j, Collector& rec,
                               const std::filesystem::path& out_dir = {}) {
  RunOptions options;
  options.out_dir = out_dir;
  Simulation sim = assemble(make_scene(Case::from_json(j)), options);
  RunControl control;
  EXPECT_EQ(sim.run(rec, control), RunOutcome::kFinished);
  return sim.summary();
}

// The RMS of probe `name` about its mean over the samples at t >= from: the sound left.
inline double probe_rms_after(const std::vector<Sample>& samples, const char* name, double from) {
  double sum = 0.0, sum2 = 0.0;
  int n = 0;
  for (const Sample& s : samples) {
    if (s.t < from) continue;
    const double p = s.probes.at(name);
    sum += p;
    sum2 += p * p;
    ++n;
  }
  EXPECT_GT(n, 50);
  const double mean = sum / n;
  return std::sqrt(std::max(0.0, sum2 / n - mean * mean));
}

}  // namespace sph::test
