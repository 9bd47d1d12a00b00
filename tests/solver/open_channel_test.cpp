// Open channel (open_boundary.hpp), bodies and forces (forces.hpp) on short, coarse runs:
//   - an empty channel keeps its particle count and a uniform flow, mass flux in = out;
//   - a body at rest in fluid at rest feels no force;
//   - a cylinder at Re = 20 feels a drag of the right order and no lift (a symmetric body at
//     zero angle: the forces of its two halves cancel), with a surface pressure that has its
//     stagnation point at the front and is the same on both halves;
//   - the outlet lets the sound of an abrupt start leave the channel (non-reflecting).
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <sstream>

#include "channel_cases.hpp"
#include "sph/case.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

using nlohmann::json;

using test::Collector;
using test::run_case;

// The rows t,body,s,x,y,cp of surface_pressure.csv at time t: the points and their C_p.
struct SurfacePressure {
  std::vector<Vec> points;
  std::vector<double> cp;
  // C_p at the point nearest x.
  double at(const Vec& x) const {
    std::size_t best = 0;
    for (std::size_t k = 1; k < points.size(); ++k) {
      if ((points[k] - x).norm() < (points[best] - x).norm()) best = k;
    }
    return cp.at(best);
  }
};

// A cylinder's front is a stagnation point and its rear sucks, on both halves alike.
void expect_stagnation_front_and_suction_rear(const SurfacePressure& surface) {
  const double front = surface.at(Vec(-0.5, 0.0)), rear = surface.at(Vec(0.5, 0.0));
  EXPECT_GT(front, 0.9) << "C_p at the front stagnation point";
  EXPECT_LT(front, 1.6);
  EXPECT_LT(rear, 0.0) << "C_p at the rear";
  for (std::size_t k = 0; k < surface.points.size(); ++k) {
    const Vec& x = surface.points[k];
    EXPECT_NEAR(surface.cp[k], surface.at(Vec(x[0], -x[1])), 0.05) << "at " << x.transpose();
  }
}

SurfacePressure read_surface_pressure(const std::filesystem::path& path, double t) {
  SurfacePressure out;
  std::ifstream csv(path);
  std::string line;
  std::getline(csv, line);
  while (std::getline(csv, line)) {
    std::vector<double> v;
    std::stringstream row(line);
    for (std::string cell; std::getline(row, cell, ',');) {
      v.push_back(cell == "cylinder" ? 0.0 : std::stod(cell));
    }
    EXPECT_EQ(v.size(), 6u) << line;
    if (v.size() != 6u || v[0] != t) continue;
    out.points.emplace_back(v[3], v[4]);
    out.cp.push_back(v[5]);
  }
  return out;
}

TEST(OpenChannel, EmptyChannelKeepsAUniformFlowAndItsParticleCount) {
  // Fluid moving at U from the start, the inflow imposing U: the flow must stay uniform, the
  // particles that leave be replaced, and the mass fluxes through both ends be ρ0 U H.
  const double dx = 0.05, width = 1.0;
  json j = test::channel_case(dx, 2.0, 100.0, 0.0, 3.0, width, false);
  j["initial"] = {{"flow", "uniform"}, {"velocity", {1.0, 0.0}}};
  j["inflow"] = {{"ramp_time", 0.0}};
  Simulation sim = assemble(make_scene(Case::from_json(j)));
  auto fluid_count = [&] {
    std::size_t n = 0;
    for (std::size_t i = 0; i < sim.rows(); ++i) n += sim.particles().kind[i] == Kind::kFluid;
    return n;
  };
  const std::size_t n0 = fluid_count();
  Collector rec;
  RunControl control;
  ASSERT_EQ(sim.run(rec, control), RunOutcome::kFinished);
  const json s = sim.summary();
  const std::size_t n1 = fluid_count();
  const double per_column = width / dx;
  // Within one column of the lattice.
  EXPECT_NEAR(static_cast<double>(n1), static_cast<double>(n0), per_column + 0.5);
  const double nominal = s["open_boundary"]["mass_flux_nominal"].get<double>();
  EXPECT_NEAR(nominal, 1.0, 1e-12);
  EXPECT_NEAR(s["open_boundary"]["mass_flux_in_mean"].get<double>(), nominal, 0.02 * nominal);
  EXPECT_NEAR(s["open_boundary"]["mass_flux_out_mean"].get<double>(), nominal, 0.02 * nominal);
  // U t H / Δx² particles came in (two thirds of the channel), as many went out.
  const double created = s["open_boundary"]["created"].get<double>();
  const double removed = s["open_boundary"]["removed"].get<double>();
  const double through = 1.0 * 2.0 * width / (dx * dx);
  EXPECT_NEAR(created, through, per_column + 0.5);
  EXPECT_NEAR(removed, through, 2.0 * per_column);
  const Particles& p = sim.particles();
  double worst_u = 0.0, worst_v = 0.0;
  for (std::size_t i = 0; i < sim.rows(); ++i) {
    if (p.kind[i] != Kind::kFluid) continue;
    worst_u = std::max(worst_u, std::abs(p.u[0][i] - 1.0));
    worst_v = std::max(worst_v, std::abs(p.u[1][i]));
  }
  EXPECT_LT(worst_u, 0.03);
  EXPECT_LT(worst_v, 0.03);
  EXPECT_EQ(s["diagnostics"]["lost_particles"].get<double>(), 0.0);
  // No gap opens at the inlet, where the new particles join the fluid.
  EXPECT_EQ(s["diagnostics"]["void_fraction"].get<double>(), 0.0);
}

// The rms of the pressure at the channel's middle over the second half of a run whose inflow is
// switched on abruptly: the start-up's sound, ρ0 c0 U = 10 ρ0 U² strong, and its echoes.
double echo_rms(bool non_reflecting) {
  Collector rec;
  run_case(test::echo_channel_case(non_reflecting), rec);
  return test::probe_rms_after(rec.samples, "p_mid", 3.0);
}

TEST(OpenChannel, NonReflectingOutletLetsTheStartUpSoundOut) {
  // Fifteen crossings of the channel (c0 = 10, length 4) after the start: with a fixed outlet
  // pressure the sound is still there (ρ0 c0 U = 10 at first, damped only by the δ-term and
  // viscosity); the characteristic outlet lets each wave out the first time it gets there.
  const double reflecting = echo_rms(false);
  const double absorbing = echo_rms(true);
  EXPECT_GT(reflecting, 0.05);
  EXPECT_LT(absorbing, 0.2 * reflecting);
}

json expect_no_force_at_rest(bool body_repulsion) {
  // A closed box (walls all round), no inflow: nothing moves, so no force.
  json j = test::channel_case(0.1, 1.0, 20.0, -2.0, 3.0, 4.0);
  j.erase("inflow");
  j.erase("outflow");
  j["walls"] = {{{"side", "bottom"}}, {{"side", "top"}}, {{"side", "left"}}, {{"side", "right"}}};
  j["scheme"]["body_repulsion"] = body_repulsion;
  Collector rec;
  const json s = run_case(j, rec);
  EXPECT_GT(rec.samples.size(), 1u);
  for (const Sample& sample : rec.samples) {
    if (sample.t == 0.0) continue;  // no interval yet, no coefficients
    EXPECT_EQ(sample.bodies.size(), 1u) << "t = " << sample.t;
    if (sample.bodies.size() != 1) break;
    EXPECT_LT(std::abs(sample.bodies[0].cd), 1e-6) << "t = " << sample.t;
    EXPECT_LT(std::abs(sample.bodies[0].cl), 1e-6) << "t = " << sample.t;
  }
  EXPECT_LT(s["diagnostics"]["max_speed"].get<double>(), 1e-6);
  return s;
}

TEST(Forces, BodyAtRestInFluidAtRestFeelsNoForce) {
  expect_no_force_at_rest(false);
}

// With the bodies' spring the lattice particles within its reach of the surface are removed at
// the start; left there, the spring pushed them off and the fluid moved (max |u| 7·10⁻⁴, C_D
// up to 5·10⁻³). They are counted apart from those inside the body.
TEST(Forces, BodyAtRestWithTheBodysSpringFeelsNoForce) {
  const json with = expect_no_force_at_rest(true);
  const json without = expect_no_force_at_rest(false);
  EXPECT_GT(without["diagnostics"]["removed_inside_bodies"].get<int>(), 0);
  EXPECT_EQ(with["diagnostics"]["removed_inside_bodies"],
            without["diagnostics"]["removed_inside_bodies"]);
  EXPECT_GT(with["diagnostics"].value("removed_within_spring_reach", 0), 0);
  EXPECT_FALSE(without["diagnostics"].contains("removed_within_spring_reach"));
}

TEST(Forces, ARefinedRunSamplesTheSurfacePressureAtItsSurfaceLevel) {
  // The cylinder of the test below in a band one level finer (D/Δx 20 at the body), to t = 2:
  // the surface pressure is sampled at the band's spacing with the band's kernel (the coarse
  // kernel's support is 0.8 D wide there), so the front is a stagnation point and the rear
  // sucks, on both halves alike.
  json j = test::channel_case(0.1, 2.0, 20.0, -4.0, 10.0, 8.0);
  j["damping"] = {{"width", 3.0}};
  j["refinement"] = {{{"level", 1}, {"body", "cylinder"}, {"distance", 0.4}}};
  const std::filesystem::path out = test::fresh_dir("cylinder_re20_refined");
  Collector rec;
  run_case(j, rec, out);
  const SurfacePressure surface = read_surface_pressure(out / "surface_pressure.csv", 2.0);
  std::filesystem::remove_all(out);
  const double band_dx = 0.5 * j["dx"].get<double>();  // level 1
  const double circumference = std::numbers::pi;       // D = 1
  EXPECT_NEAR(static_cast<double>(surface.points.size()), circumference / band_dx, 2.0);
  expect_stagnation_front_and_suction_rear(surface);
}

TEST(Forces, CylinderAtRe20HasDragOfTheRightOrderAndNoLift) {
  // D/Δx = 10, a short channel (blockage 1/8), to t = 8 D/U: the wake is still growing and the
  // drag is above its steady value (2.05 unconfined; more with this blockage), but it must be
  // positive, of that order, split into a pressure and a viscous part both pushing downstream,
  // and the lift of the symmetric flow must vanish. The surface pressure of the last snapshot:
  // stagnation at the front, suction at the rear, the same on both halves.
  json j = test::channel_case(0.1, 8.0, 20.0, -4.0, 10.0, 8.0);
  j["damping"] = {{"width", 3.0}};
  const std::filesystem::path out = test::fresh_dir("cylinder_re20");
  Collector rec;
  const json s = run_case(j, rec, out);
  // The last snapshot's (t = 8).
  const SurfacePressure surface = read_surface_pressure(out / "surface_pressure.csv", 8.0);
  ASSERT_GT(surface.points.size(), 20u);
  expect_stagnation_front_and_suction_rear(surface);
  std::filesystem::remove_all(out);
  const json& c = s["coefficients"];
  const double cd = c["cd_final"].get<double>();
  EXPECT_GT(cd, 1.6);
  EXPECT_LT(cd, 3.5);
  ASSERT_FALSE(rec.samples.empty());
  const auto& last = rec.samples.back().bodies.at(0);
  EXPECT_GT(last.cd_pressure, 0.3);
  EXPECT_GT(last.cd_viscous, 0.3);
  for (const Sample& sample : rec.samples) {
    for (const auto& b : sample.bodies) EXPECT_LT(std::abs(b.cl), 0.01) << "t = " << sample.t;
  }
  // A steady wake forms behind it.
  EXPECT_GT(c["recirculation_length"].get<double>(), 0.3);
}

}  // namespace
}  // namespace sph
