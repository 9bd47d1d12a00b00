// Body geometry (body_geometry.hpp): inside/outside and signed distance of circles, NACA 4-digit
// profiles and polygons; case validation of the bodies and the open channel; packing.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <functional>
#include <numbers>

#include "channel_cases.hpp"
#include "sph/body_geometry.hpp"
#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace sph {
namespace {

using nlohmann::json;

TEST(BodyGeometry, CircleSignedDistanceAndNearestPoint) {
  Circle c(Vec(1.0, 2.0), 0.5);
  EXPECT_NEAR(c.signed_distance(Vec(1.0, 2.0)), -0.5, 1e-14);
  EXPECT_NEAR(c.signed_distance(Vec(2.0, 2.0)), 0.5, 1e-14);
  EXPECT_NEAR(c.signed_distance(Vec(1.3, 2.4)), 0.0, 1e-14);
  EXPECT_TRUE(c.inside(Vec(1.2, 2.1)));
  EXPECT_FALSE(c.inside(Vec(1.5, 2.5)));
  const SurfacePoint s = c.nearest(Vec(1.0, 3.0));
  EXPECT_NEAR(s.point[0], 1.0, 1e-14);
  EXPECT_NEAR(s.point[1], 2.5, 1e-14);
  EXPECT_NEAR(s.normal[1], 1.0, 1e-14);
  // The outline: points on the surface, about `spacing` apart, normals outward.
  const auto outline = c.outline(0.05);
  EXPECT_NEAR(static_cast<double>(outline.size()), std::numbers::pi / 0.05, 2.0);
  for (const auto& p : outline) {
    EXPECT_NEAR(c.signed_distance(p.point), 0.0, 1e-12);
    EXPECT_NEAR(p.normal.dot((p.point - Vec(1.0, 2.0)) / 0.5), 1.0, 1e-12);
  }
}

TEST(BodyGeometry, NacaThicknessMatchesTheAnalyticFormulaWithAClosedTrailingEdge) {
  // y_t = 5 t (0.2969 √ξ - 0.1260 ξ - 0.3516 ξ² + 0.2843 ξ³ - 0.1036 ξ⁴): 0.0600 at ξ = 0.3 for
  // NACA0012 (its maximum thickness), 0 at the trailing edge.
  EXPECT_NEAR(NacaProfile::half_thickness(0.12, 0.3), 0.0600, 2e-4);
  EXPECT_NEAR(NacaProfile::half_thickness(0.12, 1.0), 0.0, 1e-12);
  EXPECT_NEAR(NacaProfile::half_thickness(0.12, 0.0), 0.0, 1e-12);
  const double chord = 2.0;
  NacaProfile p("0012", chord, Vec::Zero(), 0.0);
  EXPECT_DOUBLE_EQ(p.thickness_ratio(), 0.12);
  // Along the chord the surface is at ±y_t: a point there is on the surface.
  for (double xi : {0.05, 0.3, 0.6, 0.9}) {
    const double yt = chord * NacaProfile::half_thickness(0.12, xi);
    const double x = -0.5 * chord + xi * chord;
    EXPECT_NEAR(p.signed_distance(Vec(x, yt)), 0.0, 1e-3 * chord) << "xi " << xi;
    EXPECT_NEAR(p.signed_distance(Vec(x, -yt)), 0.0, 1e-3 * chord) << "xi " << xi;
    EXPECT_TRUE(p.inside(Vec(x, 0.5 * yt)));
    EXPECT_FALSE(p.inside(Vec(x, 1.5 * yt)));
  }
  // Far above the thickest point the distance is the height above the surface.
  const double x3 = -0.5 * chord + 0.3 * chord, yt3 = chord * 0.06;
  EXPECT_NEAR(p.signed_distance(Vec(x3, yt3 + 0.1)), 0.1, 2e-3);
  EXPECT_NEAR(p.signed_distance(Vec(x3, 0.0)), -yt3, 2e-3);
  // Outside beyond both edges.
  EXPECT_NEAR(p.signed_distance(Vec(-0.5 * chord - 0.2, 0.0)), 0.2, 2e-3);
  EXPECT_NEAR(p.signed_distance(Vec(0.5 * chord + 0.2, 0.0)), 0.2, 2e-3);
}

TEST(BodyGeometry, NacaAngleOfAttackTurnsTheNoseUp) {
  const double chord = 1.0, a = 30.0 * std::numbers::pi / 180.0;
  NacaProfile p("0010", chord, Vec(0.5, 0.0), 30.0);
  // The leading edge, half a chord ahead of the mid-chord point, turned nose up.
  const Vec le = Vec(0.5, 0.0) + 0.5 * chord * Vec(-std::cos(a), std::sin(a));
  const Vec te = Vec(0.5, 0.0) + 0.5 * chord * Vec(std::cos(a), -std::sin(a));
  EXPECT_NEAR(p.signed_distance(le), 0.0, 2e-3);
  EXPECT_NEAR(p.signed_distance(te), 0.0, 2e-3);
  EXPECT_TRUE(p.inside(Vec(0.5, 0.0)));
  EXPECT_FALSE(p.inside(Vec(0.5, 0.1)));
  const Box b = p.bounds();
  // The box holds the turned profile (it may be the turned box of the profile's own frame).
  EXPECT_GE(b.max[1], le[1]);
  EXPECT_LE(b.min[1], te[1]);
  EXPECT_LE(b.max[0] - b.min[0], chord + 0.1);
}

TEST(BodyGeometry, CamberedNacaMeanLine) {
  // NACA2412: m = 0.02, p = 0.4; y_c(p) = m, and y_c(0) = y_c(1) = 0.
  EXPECT_NEAR(NacaProfile::camber_line(0.02, 0.4, 0.4), 0.02, 1e-14);
  EXPECT_NEAR(NacaProfile::camber_line(0.02, 0.4, 0.0), 0.0, 1e-14);
  EXPECT_NEAR(NacaProfile::camber_line(0.02, 0.4, 1.0), 0.0, 1e-14);
  NacaProfile p("2412", 1.0, Vec::Zero(), 0.0);
  EXPECT_TRUE(p.inside(Vec(-0.1, 0.02)));  // on the mean line at ξ = 0.4
}

TEST(BodyGeometry, PolygonInsideAndDistanceForEitherOrientation) {
  // A unit square given clockwise, and an L shape (a reflex corner) counter-clockwise.
  Polygon sq({Vec(0, 0), Vec(0, 1), Vec(1, 1), Vec(1, 0)}, Vec(0.5, 0.5));
  EXPECT_NEAR(sq.signed_distance(Vec(0.5, 0.5)), -0.5, 1e-14);
  EXPECT_NEAR(sq.signed_distance(Vec(0.5, 1.25)), 0.25, 1e-14);
  EXPECT_NEAR(sq.signed_distance(Vec(2.0, 2.0)), std::sqrt(2.0), 1e-14);
  EXPECT_NEAR(sq.signed_distance(Vec(0.9, 0.5)), -0.1, 1e-14);
  const SurfacePoint s = sq.nearest(Vec(1.5, 0.5));
  EXPECT_NEAR(s.point[0], 1.0, 1e-14);
  EXPECT_NEAR(s.normal[0], 1.0, 1e-14);
  Polygon l({Vec(0, 0), Vec(2, 0), Vec(2, 1), Vec(1, 1), Vec(1, 2), Vec(0, 2)}, Vec(1, 1));
  EXPECT_TRUE(l.inside(Vec(0.5, 1.5)));
  EXPECT_TRUE(l.inside(Vec(1.5, 0.5)));
  EXPECT_FALSE(l.inside(Vec(1.5, 1.5)));
  EXPECT_NEAR(l.signed_distance(Vec(1.5, 1.5)), 0.5, 1e-14);
  EXPECT_NEAR(l.signed_distance(Vec(0.5, 0.5)), -0.5, 1e-14);
}

TEST(BodyGeometry, PoseMovesAndTurnsTheShape) {
  Polygon sq({Vec(-1, -0.5), Vec(1, -0.5), Vec(1, 0.5), Vec(-1, 0.5)}, Vec(0, 0));
  sq.set_pose(Vec(3.0, 1.0), 0.5 * std::numbers::pi);
  // Turned a quarter turn: now 1 wide and 2 tall about (3, 1).
  EXPECT_TRUE(sq.inside(Vec(3.0, 1.9)));
  EXPECT_FALSE(sq.inside(Vec(3.9, 1.0)));
  EXPECT_NEAR(sq.signed_distance(Vec(3.0, 1.0)), -0.5, 1e-12);
}

struct BadBody {
  const char* what;
  std::function<void(json&)> edit;
  const char* path;
};

class BadBodyTest : public ::testing::TestWithParam<BadBody> {};

TEST_P(BadBodyTest, IsRejectedWithItsPath) {
  json j = test::channel_case(0.1, 1.0, 20.0, -3.0, 6.0, 6.0);
  GetParam().edit(j);
  try {
    make_scene(Case::from_json(j));
    FAIL() << GetParam().what << ": accepted";
  } catch (const CaseError& e) {
    EXPECT_EQ(e.path(), GetParam().path) << e.what();
  }
}

const BadBody kBadBodies[] = {
    {"bodies not a list", [](json& j) { j["bodies"] = 3; }, "/bodies"},
    {"negative radius", [](json& j) { j["bodies"][0]["radius"] = -1; }, "/bodies/0/radius"},
    {"unknown shape", [](json& j) { j["bodies"][0]["shape"] = "ellipse"; }, "/bodies/0/shape"},
    {"missing name", [](json& j) { j["bodies"][0].erase("name"); }, "/bodies/0/name"},
    {"unknown key", [](json& j) { j["bodies"][0]["colour"] = "red"; }, "/bodies/0/colour"},
    {"circle outside the domain",
     [](json& j) {
       j["bodies"][0]["centre"] = {5.8, 0.0};
     },
     "/bodies/0"},
    {"two bodies, one name",
     [](json& j) {
       j["bodies"].push_back(j["bodies"][0]);
       j["bodies"][1]["centre"] = {3.0, 0.0};
     },
     "/bodies/1/name"},
    {"NACA with three digits",
     [](json& j) {
       j["bodies"][0] = {{"name", "wing"}, {"shape", "naca"}, {"naca", "012"}, {"chord", 1.0}};
     },
     "/bodies/0/naca"},
    {"NACA with zero chord",
     [](json& j) {
       j["bodies"][0] = {{"name", "wing"}, {"shape", "naca"}, {"naca", "0012"}, {"chord", 0.0}};
     },
     "/bodies/0/chord"},
    {"NACA angle beyond 90",
     [](json& j) {
       j["bodies"][0] = {{"name", "wing"},
                         {"shape", "naca"},
                         {"naca", "0012"},
                         {"chord", 1.0},
                         {"angle_of_attack", 120.0}};
     },
     "/bodies/0/angle_of_attack"},
    {"polygon with two points",
     [](json& j) {
       j["bodies"][0] = {{"name", "p"}, {"shape", "polygon"}, {"points", {{0, 0}, {1, 0}}}};
     },
     "/bodies/0/points"},
    {"polygon point not a number",
     [](json& j) {
       j["bodies"][0] = {
           {"name", "p"}, {"shape", "polygon"}, {"points", {{0, 0}, {1, "a"}, {1, 1}}}};
     },
     "/bodies/0/points/1/1"},
    {"polygon crossing itself",
     [](json& j) {
       j["bodies"][0] = {
           {"name", "p"}, {"shape", "polygon"}, {"points", {{0, 0}, {1, 1}, {1, 0}, {0, 1}}}};
     },
     "/bodies/0/points"},
    {"unknown motion",
     [](json& j) {
       j["bodies"][0]["motion"] = {{"type", "wobbling"}};
     },
     "/bodies/0/motion/type"},
    {"inflow without outflow", [](json& j) { j.erase("outflow"); }, "/outflow"},
    {"inflow against the channel",
     [](json& j) {
       j["inflow"]["velocity"] = {-1.0, 0.0};
     },
     "/inflow/velocity"},
    {"a wall across the inflow",
     [](json& j) {
       j["walls"].push_back({{"side", "left"}});
     },
     "/walls"},
    {"damping as long as the domain",
     [](json& j) {
       j["damping"] = {{"width", 9.0}};
     },
     "/damping/width"},
    {"packing without bodies",
     [](json& j) {
       j.erase("bodies");
       j["initial"]["packing"] = true;
     },
     "/initial/packing"},
    {"packing with negative iterations",
     [](json& j) {
       j["initial"]["packing"] = {{"iterations", -1}};
     },
     "/initial/packing/iterations"},
};

INSTANTIATE_TEST_SUITE_P(Table, BadBodyTest, ::testing::ValuesIn(kBadBodies));

TEST(Case, ShippedCylinderCasesAreValid) {
  for (const char* name :
       {"cases/cylinder_re20.json", "cases/cylinder_re40.json", "cases/cylinder_re100.json"}) {
    std::ifstream in(name);
    ASSERT_TRUE(in) << name << " (run from the project root)";
    const Case c = Case::from_json(json::parse(in));
    EXPECT_EQ(c.bodies.size(), 1u) << name;
    EXPECT_TRUE(c.inflow && c.outflow && c.damping) << name;
    EXPECT_FALSE(c.description.empty()) << name;
    EXPECT_FALSE(make_scene(c).free_surface) << name;
  }
}

TEST(Packing, LowersTheDisorderAroundACylinder) {
  json j = test::channel_case(0.1, 0.1, 20.0, -3.0, 4.0, 5.0);
  j["initial"]["packing"] = {{"iterations", 200}};
  Simulation sim = assemble(make_scene(Case::from_json(j)));
  const json s = sim.summary();
  ASSERT_TRUE(s.contains("packing")) << s.dump();
  const double before = s["packing"]["disorder_before"].get<double>();
  const double after = s["packing"]["disorder_after"].get<double>();
  EXPECT_GT(s["packing"]["particles"].get<int>(), 100);
  EXPECT_GT(before, 0.0);
  EXPECT_LT(after, 0.3 * before) << "before " << before << ", after " << after;
  // No fluid particle is left inside the body.
  for (std::size_t i = 0; i < sim.rows(); ++i) {
    if (sim.particles().kind[i] != Kind::kFluid) continue;
    EXPECT_GT(sim.particles().position(i).norm(), 0.5) << i;
  }
}

}  // namespace
}  // namespace sph
