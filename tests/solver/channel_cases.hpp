// Small open-channel cases for the tests of bodies, open boundaries and forces, built in code so
// each test states what it runs.
#pragma once

#include <nlohmann/json.hpp>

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

}  // namespace sph::test
