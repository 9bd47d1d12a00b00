// The accuracy of the level interface (issue 12, refinement.hpp): a Taylor–Green vortex with a
// refined patch has an error between those of the uniform coarse and fine runs. At Re = 50 to
// t = 1 the uniform L/Δx = 25 and 50 runs are well apart (4.7 % and 1.5 %; at Re = 100 this
// scheme's vortex error stagnates between them, so the comparison would say nothing).
#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include "sph/case.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

double velocity_l2(nlohmann::json c) {
  c["output"]["every"] = 0.1;
  return test::errors_at_end(c, 1).at("velocity_l2");
}

TEST(RefinementVortex, ARefinedPatchLiesBetweenTheUniformCoarseAndFineRuns) {
  const double nu = 0.02;  // Re = 50
  const double coarse = velocity_l2(test::taylor_green_case(0.04, 1.0, nu));
  const double fine = velocity_l2(test::taylor_green_case(0.02, 1.0, nu));
  ASSERT_GT(coarse, 2.0 * fine);  // the comparison means something
  // A box over the middle whose edges lie on the cells' separatrices (few particles cross),
  // and a circle off the symmetry lines that the flow crosses (splits and merges).
  const nlohmann::json patches[] = {
      {{{"level", 1}, {"box", {{"min", {0.25, 0.25}}, {"max", {0.75, 0.75}}}}}},
      {{{"level", 1}, {"circle", {{"centre", {0.4, 0.35}}, {"radius", 0.2}}}}},
  };
  for (const nlohmann::json& patch : patches) {
    nlohmann::json c = test::taylor_green_case(0.04, 1.0, nu);
    c["refinement"] = patch;
    // The interface at one Δt for all levels. Multi-rate, the coarse level steps at its own CFL
    // limit, not the finest's, and the circle's error is 4.70 % against the coarse run's 4.69 %
    // (4.56 % at half the CFL number; multirate_test.cpp compares the two steppings).
    c["scheme"]["multirate"] = false;
    const double refined = velocity_l2(c);
    EXPECT_LT(refined, coarse) << patch.dump();
    EXPECT_GT(refined, fine) << patch.dump();
  }
}

}  // namespace
}  // namespace sph
