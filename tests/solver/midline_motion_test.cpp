// Deforming bodies (midline_motion.hpp): the midline law, the analytic velocity and
// acceleration of the surface against finite differences of its positions, the case's checks,
// the enclosed area, a rigid translation through the deforming path against the rigid path, and
// the fluid mass and volume in a closed box around a swimming profile.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <nlohmann/json.hpp>
#include <numbers>
#include <string>
#include <vector>

#include "sph/bodies.hpp"
#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/midline_motion.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace sph {
namespace {

using nlohmann::json;
constexpr double kPi = std::numbers::pi;

MotionSpec saithe(double ramp_time = 0.5) {
  MotionSpec m;
  m.type = MotionType::kMidlineWave;
  m.ramp_time = ramp_time;
  return m;  // the defaults are the saithe's
}

TEST(MidlineWave, FollowsTheLawOnceTheAmplitudeIsRampedIn) {
  const MotionSpec m = saithe(0.5);
  const double L = 2.0, U = 1.5;
  const MidlineWave w(m, L, Vec(0.3, -0.2), 0.0, U);
  EXPECT_DOUBLE_EQ(w.period(), L / (2.0 * U));
  for (double t : {0.6, 0.77, 1.3}) {
    for (double xm : {0.0, 0.25, 0.5, 0.8, 1.0}) {
      const double a = 0.02 - 0.0825 * xm + 0.1625 * xm * xm;
      const double expected = L * a * std::cos(2.0 * kPi * (xm - 2.0 * U * t / L));
      EXPECT_NEAR(w.midline((xm - 0.5) * L, t).y, expected, 1e-14) << t << " " << xm;
      // One period later the midline is where it was.
      EXPECT_NEAR(w.midline((xm - 0.5) * L, t + w.period()).y, expected, 1e-13);
    }
  }
  // The head and the tail: C0 and C0 + C1 + C2.
  EXPECT_DOUBLE_EQ(w.amplitude(0.0), 0.02);
  EXPECT_DOUBLE_EQ(w.amplitude(1.0), 0.02 - 0.0825 + 0.1625);
  // Before the ramp the profile is undeformed; halfway up the ramp, the envelope's half.
  EXPECT_EQ(w.midline(0.4, 0.0).y, 0.0);
  EXPECT_NEAR(w.midline(0.4, 0.25).y, 0.5 * w.midline(0.4, 0.25 + w.period() * 100).y, 1e-12);
}

TEST(MidlineWave, APhaseShiftsTheWave) {
  MotionSpec m = saithe(0.1);
  m.phase = 0.5 * kPi;
  const MidlineWave shifted(m, 1.0, Vec::Zero(), 0.0, 1.0);
  const MidlineWave plain(saithe(0.1), 1.0, Vec::Zero(), 0.0, 1.0);
  // φ = π/2 is a quarter period earlier: cos(θ + π/2) at t is cos θ at t - T/4.
  EXPECT_NEAR(shifted.midline(0.2, 1.0).y, plain.midline(0.2, 1.0 - 0.25 * plain.period()).y,
              1e-14);
}

// The analytic derivatives against central differences of the positions, during the ramp
// (the envelope's terms) and after it, with a turned and translating frame.
TEST(MidlineWave, SurfaceVelocityAndAccelerationMatchFiniteDifferencesOfThePositions) {
  MotionSpec m = saithe(0.4);
  m.velocity = Vec(-0.7, 0.2);
  const MidlineWave w(m, 1.0, Vec(0.5, 0.1), 0.3, 1.0);
  const NacaProfile foil("0012", 1.0, Vec(0.5, 0.1), -0.3 * 180.0 / kPi);
  const auto& verts = foil.local_vertices();
  const double eps = 1e-5;
  for (double t : {0.13, 0.29, 0.61, 1.07}) {
    for (std::size_t k = 0; k < verts.size(); k += 37) {
      const Vec x0 = foil.position() + Eigen::Rotation2D<double>(foil.angle()) * verts[k];
      const PointMotion p = w.point(x0, t);
      const PointMotion a = w.point(x0, t - eps), b = w.point(x0, t + eps);
      const Vec velocity = (b.position - a.position) / (2 * eps);
      const Vec acceleration = (b.position - 2.0 * p.position + a.position) / (eps * eps);
      EXPECT_NEAR((p.velocity - velocity).norm(), 0.0, 1e-8) << t << " " << k;
      EXPECT_NEAR((p.acceleration - acceleration).norm(), 0.0, 2e-4 * (1 + acceleration.norm()))
          << t << " " << k;
      // Also against the difference of the velocities (a tighter check of the acceleration).
      const double e2 = 1e-6;
      const Vec dv = (w.point(x0, t + e2).velocity - w.point(x0, t - e2).velocity) / (2 * e2);
      EXPECT_NEAR((p.acceleration - dv).norm(), 0.0, 1e-8 * (1 + dv.norm())) << t << " " << k;
      // The Jacobian against differences in the reference point.
      for (int d = 0; d < 2; ++d) {
        const Vec e = Vec::Unit(d) * eps;
        const Vec column = (w.point(x0 + e, t).position - w.point(x0 - e, t).position) / (2 * eps);
        EXPECT_NEAR((p.jacobian.col(d) - column).norm(), 0.0, 1e-8) << t << " " << k << " " << d;
      }
    }
  }
}

TEST(MidlineWave, EachSurfacePointKeepsItsThicknessOffsetAlongTheMidlineNormal) {
  const MidlineWave w(saithe(0.2), 1.0, Vec::Zero(), 0.0, 1.0);
  const NacaProfile foil("0012", 1.0, Vec::Zero(), 0.0);
  const double t = 0.83;
  for (const Vec& v : foil.local_vertices()) {
    const Vec p = w.point(v, t).position;
    const MidlinePoint m = w.midline(v[0], t);
    const Vec normal = Vec(-m.slope, 1.0).normalized();
    const Vec offset = p - Vec(v[0], m.y);
    EXPECT_NEAR(offset.dot(normal), v[1], 1e-14);
    EXPECT_NEAR(std::abs(offset[0] * normal[1] - offset[1] * normal[0]), 0.0, 1e-14);
  }
}

TEST(DeformingBody, FollowsTheWaveAndReportsItsAreaDrift) {
  const NacaProfile foil("0012", 1.0, Vec::Zero(), 0.0);
  auto wave = std::make_shared<MidlineWave>(saithe(0.5), 1.0, Vec::Zero(), 0.0, 1.0);
  DeformingBody body(foil, wave);
  EXPECT_DOUBLE_EQ(body.area(), body.initial_area());
  // NACA0012: area 0.0822 c² (Abbott & von Doenhoff: 0.685 t c²).
  EXPECT_NEAR(body.initial_area(), 0.685 * 0.12, 5e-4);
  // The map's Jacobian is √(1 + y_m'²) - y ∂²y_m/∂x² / (1 + y_m'²): across a symmetric
  // profile the area is ∫ 2 y_t √(1 + y_m'²) dx (midline_motion.hpp).
  const auto exact_area = [&](double t) {
    const int n = 20000;
    double a = 0.0;
    for (int k = 0; k < n; ++k) {
      const double xm = (k + 0.5) / n;
      const double s = wave->midline(xm - 0.5, t).slope;
      a += 2.0 * NacaProfile::half_thickness(0.12, xm) * std::sqrt(1.0 + s * s) / n;
    }
    return a;
  };
  const double exact0 = exact_area(0.0);
  double drift = 0.0;
  for (int k = 0; k <= 40; ++k) {
    const double t = 0.5 + k * wave->period() / 40;
    body.deform(t);
    const double ratio = body.area() / body.initial_area();
    drift = std::max(drift, std::abs(ratio - 1.0));
    EXPECT_NEAR(ratio, exact_area(t) / exact0, 1e-4) << t;
    // The tail's mid point is where the wave has it: inside the body just ahead of the tail.
    const MidlinePoint m = wave->midline(0.45, t);
    EXPECT_TRUE(body.inside(Vec(0.45, m.y))) << t;
    EXPECT_FALSE(body.inside(Vec(0.45, m.y + 0.03))) << t;
    EXPECT_NEAR(body.signed_distance(Vec(-0.5 - 0.1, wave->midline(-0.5, t).y)), 0.1, 2e-3);
  }
  // Midline abscissae kept: the area grows by ∫ 2 y_t (√(1 + y_m'²) - 1) dx.
  std::printf("saithe: largest area drift over a period %.4f\n", drift);
  EXPECT_GT(drift, 1e-3);
}

TEST(MovedGhost, AZeroAmplitudeTranslationMovesAGhostRigidly) {
  MotionSpec m = saithe(0.3);
  m.amplitude = {0.0, 0.0, 0.0};
  m.velocity = Vec(0.4, -0.1);
  const MidlineWave w(m, 1.0, Vec::Zero(), 0.2, 1.0);
  GhostPoint g0;
  g0.position = Vec(0.1, 0.02);
  g0.normal = Vec(0.3, 1.0).normalized();
  g0.distance = 0.015;
  g0.mirror = Mat::Identity() - 2.0 * g0.normal * g0.normal.transpose();
  g0.interpolation = g0.position + 2.0 * g0.distance * g0.normal;
  const double t = 0.7;
  const Envelope e{0.0, 0.3, 0.0};
  const GhostPoint g = moved_ghost(w, g0, t);
  const Vec shift = e.integral(t) * m.velocity;
  EXPECT_NEAR((g.position - (g0.position + shift)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g.interpolation - (g0.interpolation + shift)).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g.normal - g0.normal).norm(), 0.0, 1e-15);
  EXPECT_NEAR(g.distance, g0.distance, 1e-15);
  EXPECT_NEAR((g.velocity - e.value(t) * m.velocity).norm(), 0.0, 1e-15);
  EXPECT_NEAR((g.acceleration - e.rate(t) * m.velocity).norm(), 0.0, 1e-15);
}

// A closed box [-1, 1.5] x [-0.75, 0.75] of fluid at rest around a NACA0012 of chord 1 (L/dx =
// 25), walls on all sides.
json box_case(const json& motion, double end_time) {
  return {
      {"name", "midline_box"},
      {"dx", 0.04},
      {"end_time", end_time},
      {"fluid", {{"rho0", 1.0}, {"nu", 0.002}}},
      {"reference", {{"velocity", 1.0}, {"length", 1.0}}},
      {"domain", {{"min", {-1.0, -0.75}}, {"max", {1.5, 0.75}}}},
      {"initial", {{"flow", "rest"}}},
      {"walls",
       {{{"side", "left"}, {"condition", "free_slip"}},
        {{"side", "right"}, {"condition", "free_slip"}},
        {{"side", "bottom"}, {"condition", "free_slip"}},
        {{"side", "top"}, {"condition", "free_slip"}}}},
      {"bodies",
       {{{"name", "fish"},
         {"shape", "naca"},
         {"naca", "0012"},
         {"chord", 1.0},
         {"centre", {0.0, 0.0}},
         {"motion", motion}}}},
      {"output", {{"every", end_time / 4}, {"snapshot_every", end_time}}},
  };
}

class Recorder : public Observer {
 public:
  void on_sample(const Sample& s) override { samples.push_back(s); }
  std::vector<Sample> samples;
};

std::vector<Sample> run(const json& j) {
  Simulation sim = assemble(make_scene(Case::from_json(j)));
  Recorder rec;
  RunControl control;
  sim.run(rec, control);
  return rec.samples;
}

TEST(MidlineWave, ARigidTranslationThroughTheDeformingPathGivesTheRigidPathsForces) {
  const json rigid =
      box_case({{"type", "translating"}, {"velocity", {0.5, 0.1}}, {"ramp_time", 0.1}}, 0.2);
  const json deforming = box_case({{"type", "midline_wave"},
                                   {"amplitude", {0.0, 0.0, 0.0}},
                                   {"velocity", {0.5, 0.1}},
                                   {"ramp_time", 0.1}},
                                  0.2);
  const auto a = run(rigid), b = run(deforming);
  ASSERT_EQ(a.size(), b.size());
  ASSERT_GE(a.size(), 4u);
  double largest = 0.0;
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].t, b[k].t);
    ASSERT_EQ(a[k].bodies.size(), b[k].bodies.size());
    if (a[k].t == 0.0) continue;  // no interval behind the first sample
    ASSERT_EQ(a[k].bodies.size(), 1u) << a[k].t;
    const auto& ra = a[k].bodies[0];
    const auto& rb = b[k].bodies[0];
    largest = std::max(largest, std::abs(ra.cd));
    const double scale = 1e-9 * (std::abs(ra.cd) + std::abs(ra.cl));
    EXPECT_NEAR(ra.cd, rb.cd, scale) << a[k].t;
    EXPECT_NEAR(ra.cl, rb.cl, scale) << a[k].t;
    EXPECT_NEAR(ra.cd_pressure, rb.cd_pressure, scale) << a[k].t;
    EXPECT_NEAR(ra.cd_viscous, rb.cd_viscous, scale) << a[k].t;
  }
  EXPECT_GT(largest, 0.1);  // the body accelerates through the fluid: the drag is far from zero
}

// The fluid mass in a closed box around the swimming profile: no particle is lost into the
// body or created, so Σ m stays what it was. Without particle shifting the fluid's volume Σ m/ρ
// also makes room for the body as its area drifts (V_fluid + A_body is the box, to within the
// compression of the sound waves, Ma² ~ 1 %, here 0.2 %). With shifting it is not so: the
// fluid's volume falls steadily (by 1.3 % over two periods; 0.2 % for a rigid translation at
// 0.3 U): the PST next to a moving body compresses the fluid, a problem left open.
struct BoxTotals {
  std::size_t count = 0, inside = 0;
  double mass = 0.0, volume = 0.0;
};

BoxTotals box_totals(const Simulation& sim, const BodyGeometry& body) {
  BoxTotals s;
  const Particles& p = sim.particles();
  for (std::size_t i = 0; i < sim.rows(); ++i) {
    if (p.kind[i] != Kind::kFluid) continue;
    ++s.count;
    s.mass += p.m[i];
    s.volume += p.m[i] / p.rho[i];
    s.inside += body.inside(p.position(i)) ? 1 : 0;
  }
  return s;
}

void swim_in_a_closed_box(bool shifting, double volume_tolerance) {
  json j = box_case({{"type", "midline_wave"}, {"ramp_time", 0.25}}, 1.0);
  j["scheme"] = {{"shifting", shifting}};
  Simulation sim = assemble(make_scene(Case::from_json(j)));
  const auto* bodies = dynamic_cast<const Bodies*>(sim.find_module("bodies"));
  ASSERT_NE(bodies, nullptr);
  const auto* body = dynamic_cast<const DeformingBody*>(&bodies->geometry(0));
  ASSERT_NE(body, nullptr);
  const BoxTotals start = box_totals(sim, *body);
  const double a0 = body->area();
  double worst_balance = 0.0, largest_area_change = 0.0;
  while (!sim.finished()) {
    sim.step();
    const BoxTotals now = box_totals(sim, *body);
    ASSERT_EQ(now.count, start.count) << sim.time();
    ASSERT_EQ(now.inside, 0u) << "a fluid particle inside the body at t = " << sim.time();
    ASSERT_NEAR(now.mass, start.mass, 1e-12 * start.mass) << sim.time();
    largest_area_change = std::max(largest_area_change, std::abs(body->area() - a0));
    worst_balance = std::max(
        worst_balance, std::abs((now.volume - start.volume) + (body->area() - a0)) / start.volume);
  }
  EXPECT_GT(body->time(), 0.99);
  EXPECT_GT(largest_area_change, 5e-3 * a0);  // the profile did deform
  // The summary reports the drift, its largest over every stage (so at least the steps').
  const double reported = sim.summary()["bodies"][0]["area_drift_max"].get<double>();
  EXPECT_GE(reported, largest_area_change / a0 - 1e-12);
  EXPECT_LT(reported, 1.05 * largest_area_change / a0);
  std::printf("shifting %d: area change up to %.3g, volume balance within %.3g of the volume\n",
              shifting, largest_area_change, worst_balance);
  if (volume_tolerance > 0) {
    EXPECT_LT(worst_balance, volume_tolerance);
  }
}

TEST(MidlineWave, FluidMassInAClosedBoxAroundASwimmingProfileStaysConstant) {
  swim_in_a_closed_box(true, 0.0);
}

TEST(MidlineWave, FluidVolumeInAClosedBoxMakesRoomForTheSwimmingProfileWithoutShifting) {
  swim_in_a_closed_box(false, 3e-3);
}

struct BadWave {
  const char* what;
  json motion;
  std::string shape;  // "naca" unless set
  const char* path;
};

TEST(MidlineWave, BadParametersAreRejectedWithTheirPath) {
  const std::vector<BadWave> bad = {
      {"on a circle",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}},
       "circle",
       "/bodies/0/motion/type"},
      {"no ramp", {{"type", "midline_wave"}}, "", "/bodies/0/motion/ramp_time"},
      {"two coefficients",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}, {"amplitude", {0.1, 0.2}}},
       "",
       "/bodies/0/motion/amplitude"},
      {"a coefficient that is not a number",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}, {"amplitude", {0.1, "x", 0.2}}},
       "",
       "/bodies/0/motion/amplitude/1"},
      {"a phase speed of zero",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}, {"phase_speed", 0.0}},
       "",
       "/bodies/0/motion/phase_speed"},
      {"a duration",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}, {"duration", 2.0}},
       "",
       "/bodies/0/motion/duration"},
      {"a wave that folds the profile",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}, {"amplitude", {0.5, 0.0, 0.0}}},
       "",
       "/bodies/0/motion/amplitude"},
      {"a sweep out of the domain",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}, {"amplitude", {0.1, 0.0, 0.2}}},
       "",
       "/bodies/0"},
      {"an unknown key",
       {{"type", "midline_wave"}, {"ramp_time", 0.5}, {"omegaa", 1.0}},
       "",
       "/bodies/0/motion/omegaa"},
  };
  for (const auto& b : bad) {
    json j = box_case(b.motion, 1.0);
    if (b.shape == "circle") {
      j["bodies"][0] = {{"name", "c"},
                        {"shape", "circle"},
                        {"centre", {0.0, 0.0}},
                        {"radius", 0.2},
                        {"motion", b.motion}};
    }
    try {
      Case::from_json(j);
      ADD_FAILURE() << b.what << ": accepted";
    } catch (const CaseError& e) {
      EXPECT_EQ(e.path(), b.path) << b.what << ": " << e.what();
    }
  }
}

TEST(MidlineWave, TheShippedSwimmingFoilCaseIsValid) {
  std::ifstream in("cases/fish_naca0012_re5000.json");
  ASSERT_TRUE(in) << "run from the project root";
  const Case c = Case::from_json(json::parse(in));
  ASSERT_EQ(c.bodies.size(), 1u);
  EXPECT_EQ(c.bodies[0].motion.type, MotionType::kMidlineWave);
  EXPECT_NEAR(c.reference.velocity * c.bodies[0].chord / c.fluid.nu, 5000.0, 1e-6);
  // c0 covers the tail's lateral speed, 2π c U max|A| = 1.26 U.
  EXPECT_NEAR(make_scene(c).c0, 10.0 * 2.0 * kPi * 2.0 * 0.1, 1e-9);
}

}  // namespace
}  // namespace sph
