// Where the client must agree with the solver it may not link: the shipped validation suites name
// cases that the solver accepts, with their overrides applied.
#include <gtest/gtest.h>

#include "sph/case.hpp"
#include "sph/client/suite.hpp"
#include "sph/scene.hpp"

namespace sph::client {
namespace {

TEST(ShippedSuites, NameCasesTheSolverAccepts) {
  for (const char* file : {"cases/suites/quick.json", "cases/suites/reference.json"}) {
    const Suite suite = load_suite(file);
    EXPECT_FALSE(suite.cases.empty()) << file;
    for (const auto& c : suite.cases) {
      EXPECT_FALSE(c.expect.empty()) << file << ": " << c.name << " checks nothing";
      try {
        sph::make_scene(sph::Case::from_json(c.case_json));
      } catch (const std::exception& e) {
        ADD_FAILURE() << file << ": " << c.name << ": " << e.what();
      }
    }
  }
}

}  // namespace
}  // namespace sph::client
