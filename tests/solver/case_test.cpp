// Case validation: every bad case is rejected with the JSON Pointer of the problem; overrides
// by dotted path.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <functional>

#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/json_paths.hpp"
#include "sph/scene.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

using nlohmann::json;

TEST(Case, AcceptsTheTaylorGreenCaseAndKeepsItsSource) {
  const json j = test::taylor_green_case(0.02, 1.0);
  const Case c = Case::from_json(j);
  EXPECT_EQ(c.name, "taylor_green_test");
  EXPECT_DOUBLE_EQ(c.dx, 0.02);
  EXPECT_DOUBLE_EQ(c.fluid.nu, 0.01);
  EXPECT_FALSE(c.fluid.c0.has_value());
  EXPECT_EQ(c.initial.flow, InitialFlow::kTaylorGreen);
  EXPECT_EQ(c.initial.lattice, Lattice::kHexagonal);
  EXPECT_TRUE(c.scheme.tic);
  EXPECT_EQ(c.source, j);
  EXPECT_EQ(Case::from_json(j), c);
}

TEST(Case, ShippedTaylorGreenCaseIsValid) {
  std::ifstream in("cases/taylor_green.json");
  ASSERT_TRUE(in) << "run from the project root";
  const Case c = Case::from_json(json::parse(in));
  const Scene s = make_scene(c);
  EXPECT_TRUE(s.taylor_green.has_value());
  EXPECT_FALSE(s.free_surface);
  // The case sets c0 = 20 U, twice paper eq. (1)'s bound 10 max(U, sqrt(p_max / rho0)) = 10 with
  // U = 1 (the compressibility error of the decay is O(Ma²); README, Results).
  EXPECT_DOUBLE_EQ(s.c0, 20.0);
  EXPECT_GE(s.c0, 10.0 * std::max(1.0, std::sqrt(s.p_max / c.fluid.rho0)));
}

struct BadCase {
  const char* what;
  std::function<void(json&)> edit;
  const char* path;
};

class BadCaseTest : public ::testing::TestWithParam<BadCase> {};

TEST_P(BadCaseTest, IsRejectedWithItsPath) {
  json j = test::taylor_green_case(0.02, 1.0);
  GetParam().edit(j);
  try {
    make_scene(Case::from_json(j));
    FAIL() << GetParam().what << ": accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), GetParam().path) << e.what();
    EXPECT_EQ(std::string(e.what()).rfind(std::string(GetParam().path) + ": ", 0), 0u) << e.what();
  }
}

const BadCase kBadCases[] = {
    {"negative dx", [](json& j) { j["dx"] = -1; }, "/dx"},
    {"zero dx", [](json& j) { j["dx"] = 0; }, "/dx"},
    {"dx a string", [](json& j) { j["dx"] = "0.1"; }, "/dx"},
    {"dx larger than the domain", [](json& j) { j["dx"] = 0.5; }, "/dx"},
    {"missing dx", [](json& j) { j.erase("dx"); }, "/dx"},
    {"missing name", [](json& j) { j.erase("name"); }, "/name"},
    {"empty name", [](json& j) { j["name"] = ""; }, "/name"},
    {"unknown top-level key", [](json& j) { j["viscosity"] = 1; }, "/viscosity"},
    {"unknown nested key", [](json& j) { j["fluid"]["mu"] = 1; }, "/fluid/mu"},
    {"negative end time", [](json& j) { j["end_time"] = -2; }, "/end_time"},
    {"fluid not an object", [](json& j) { j["fluid"] = 3; }, "/fluid"},
    {"negative density", [](json& j) { j["fluid"]["rho0"] = -1; }, "/fluid/rho0"},
    {"negative viscosity", [](json& j) { j["fluid"]["nu"] = -0.1; }, "/fluid/nu"},
    {"zero sound speed", [](json& j) { j["fluid"]["c0"] = 0; }, "/fluid/c0"},
    {"zero reference velocity", [](json& j) { j["reference"]["velocity"] = 0; },
     "/reference/velocity"},
    {"domain max below min", [](json& j) { j["domain"]["max"][1] = -1; }, "/domain/max/1"},
    {"domain min with three numbers",
     [](json& j) {
       j["domain"]["min"] = {0, 0, 0};
     },
     "/domain/min"},
    {"periodic not booleans",
     [](json& j) {
       j["domain"]["periodic"] = {1, 1};
     },
     "/domain/periodic/0"},
    {"unknown initial flow", [](json& j) { j["initial"]["flow"] = "vortex"; }, "/initial/flow"},
    {"unknown lattice", [](json& j) { j["initial"]["lattice"] = "random"; }, "/initial/lattice"},
    {"uniform flow without velocity",
     [](json& j) {
       j["initial"] = {{"flow", "uniform"}};
     },
     "/initial/velocity"},
    {"delta above one", [](json& j) { j["scheme"]["delta"] = 2; }, "/scheme/delta"},
    {"cfl zero", [](json& j) { j["scheme"]["cfl"] = 0; }, "/scheme/cfl"},
    {"tic not a boolean", [](json& j) { j["scheme"]["tic"] = "yes"; }, "/scheme/tic"},
    {"shifting speed that is no choice", [](json& j) { j["scheme"]["shifting_speed"] = "present"; },
     "/scheme/shifting_speed"},
    {"dry ghosts that are no choice", [](json& j) { j["scheme"]["dry_ghosts"] = "half"; },
     "/scheme/dry_ghosts"},
    {"viscous operator that is no choice", [](json& j) { j["scheme"]["viscous"] = "stokes"; },
     "/scheme/viscous"},
    {"body spring's place that is no choice",
     [](json& j) {
       j["scheme"]["body_repulsion"] = true;
       j["scheme"]["body_repulsion_where"] = "edges";
     },
     "/scheme/body_repulsion_where"},
    {"body spring's place without the spring",
     [](json& j) { j["scheme"]["body_repulsion_where"] = "thin"; }, "/scheme/body_repulsion_where"},
    {"corrected viscous operator beside a wall",
     [](json& j) {
       j["scheme"]["viscous"] = "morris_corrected";
       j["domain"]["periodic"] = {true, false};
       j["initial"] = {{"flow", "rest"}};
       j["walls"] = {{{"side", "bottom"}}, {{"side", "top"}}};
     },
     "/scheme/viscous"},
    {"h over dx too small", [](json& j) { j["scheme"]["h_over_dx"] = 0.5; }, "/scheme/h_over_dx"},
    {"output every zero", [](json& j) { j["output"]["every"] = 0; }, "/output/every"},
    {"missing output", [](json& j) { j.erase("output"); }, "/output"},
    {"Taylor-Green on a rectangle", [](json& j) { j["domain"]["max"][0] = 2.0; }, "/domain/max"},
    {"sponge with nothing to line", [](json& j) { j["sponge"] = json::object(); }, "/sponge"},
    {"sponge on a side without a wall",
     [](json& j) {
       j["sponge"] = {{"sides", {"top"}}};
     },
     "/sponge/sides/0"},
    {"sponge on a side that is no side",
     [](json& j) {
       j["sponge"] = {{"sides", {"west"}}};
     },
     "/sponge/sides/0"},
    {"sponge of negative width",
     [](json& j) {
       j["sponge"] = {{"width", -1}};
     },
     "/sponge/width"},
    {"a key needing escapes", [](json& j) { j["scheme"]["a/b~c"] = 1; }, "/scheme/a~1b~0c"},
};

INSTANTIATE_TEST_SUITE_P(Table, BadCaseTest, ::testing::ValuesIn(kBadCases));

TEST(Case, AMistypedKeyIsAnsweredWithTheNearestKnownOne) {
  json j = test::taylor_green_case(0.02, 1.0);
  j["fluid"]["nuu"] = 0.01;
  j["fluid"].erase("nu");
  try {
    Case::from_json(j);
    FAIL() << "accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(std::string(e.what()), "/fluid/nu: is required (is \"nuu\" a typo of it?)");
  }
  j = test::taylor_green_case(0.02, 1.0);
  j["output"]["evrey"] = 0.1;  // an optional key: a swap of neighbours is one edit
  try {
    Case::from_json(j);
    FAIL() << "accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(std::string(e.what()), "/output/evrey: unknown key (did you mean \"every\"?)");
  }
  j = test::taylor_green_case(0.02, 1.0);
  j["viscosity"] = 1;  // nothing near: no guess
  try {
    Case::from_json(j);
    FAIL() << "accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(std::string(e.what()), "/viscosity: unknown key");
  }
}

TEST(Overrides, SetByDottedPathBeforeValidation) {
  json j = test::taylor_green_case(0.02, 1.0);
  apply_override(j, "dx=0.05");
  apply_override(j, "fluid.nu=0.001");
  apply_override(j, "scheme.tic=false");
  apply_override(j, "domain.max.1=1.0");
  apply_override(j, "name=other");
  apply_override(j, "fluid.c0=20");
  const Case c = Case::from_json(j);
  EXPECT_DOUBLE_EQ(c.dx, 0.05);
  EXPECT_DOUBLE_EQ(c.fluid.nu, 0.001);
  EXPECT_FALSE(c.scheme.tic);
  EXPECT_EQ(c.name, "other");
  EXPECT_DOUBLE_EQ(*c.fluid.c0, 20.0);
}

TEST(Overrides, RejectsMalformedAssignments) {
  json j = test::taylor_green_case(0.02, 1.0);
  EXPECT_THROW(apply_override(j, "dx"), std::invalid_argument);
  EXPECT_THROW(apply_override(j, "=3"), std::invalid_argument);
  EXPECT_THROW(apply_override(j, "dx.x=3"), std::invalid_argument);
  EXPECT_THROW(apply_override(j, "domain.max.7=3"), std::invalid_argument);
  EXPECT_THROW(apply_override(j, "fluid..nu=3"), std::invalid_argument);
}

}  // namespace
}  // namespace sph
