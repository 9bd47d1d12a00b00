// The walls' short-range repulsion (wall_repulsion.hpp) on the shipped dam break
// (cases/dam_break.json, to t = 1.0, the surge front at x ≈ 7): with it no fluid particle
// crosses the floor, and the put-back safeguard never fires; without it the tip of the surge
// front sinks through the floor and is put back, so the test can fail. And the bodies' spring,
// by hand on particles placed about a cylinder: its size, its direction, its reach, and its
// stiffness per level under multi-rate steps; where it acts with "thin", and the start-up's
// removal of the lattice within its reach.
#include <fmt/format.h>
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>

#include "channel_cases.hpp"
#include "sph/bodies.hpp"
#include "sph/case.hpp"
#include "sph/case_error.hpp"
#include "sph/json_paths.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/wall_repulsion.hpp"

namespace sph {
namespace {

nlohmann::json wall_reflections(bool repulsion) {
  std::ifstream in("cases/dam_break.json");
  EXPECT_TRUE(in) << "run from the project root";
  nlohmann::json j = nlohmann::json::parse(in);
  apply_override(j, "end_time=1.0");
  apply_override(j, fmt::format("scheme.wall_repulsion={}", repulsion));
  j.erase("probes");
  RunOptions o;
  o.threads = 2;
  Simulation sim = assemble(make_scene(Case::from_json(j)), o);
  Observer none;
  RunControl control;
  EXPECT_EQ(sim.run(none, control), RunOutcome::kFinished);
  return sim.summary();
}

TEST(WallRepulsion, NoParticleCrossesTheFloorOfTheDamBreak) {
  const nlohmann::json with = wall_reflections(true);
  EXPECT_EQ(with["diagnostics"]["wall_reflections"].get<std::int64_t>(), 0);
  EXPECT_EQ(with["diagnostics"]["lost_particles"].get<std::int64_t>(), 0);
  // The tip rests above the floor, inside the spring's reach r0 = Δx/4 but not on the floor.
  const double nearest = with["wall_repulsion"]["min_distance_over_dx"].get<double>();
  EXPECT_GT(nearest, 0.1);
  EXPECT_LT(nearest, with["wall_repulsion"]["r0_over_dx"].get<double>());

  const nlohmann::json without = wall_reflections(false);
  EXPECT_FALSE(without.contains("wall_repulsion"));
  EXPECT_GT(without["diagnostics"]["wall_reflections"].get<std::int64_t>(), 20);
}

// The accelerations the spring gives fluid particles at `at` (with their levels) near the
// channel's cylinder (radius 1/2 at the origin), and the summary's finest-level stiffness.
struct Repelled {
  std::vector<Vec> du;
  double stiffness = 0.0;
};

// Fluid particles at `at`, with their levels.
Particles fluid_at(const std::vector<Vec>& at, const std::vector<int>& levels) {
  Particles p;
  p.resize(at.size());
  for (std::size_t i = 0; i < at.size(); ++i) {
    p.kind[i] = Kind::kFluid;
    p.level[i] = static_cast<std::uint8_t>(levels[i]);
    p.m[i] = 1.0;
    p.rho[i] = 1.0;
    for (int d = 0; d < kDim; ++d) p.r[static_cast<std::size_t>(d)][i] = at[i][d];
  }
  return p;
}

Repelled repelled(const nlohmann::json& j, const std::vector<Vec>& at,
                  const std::vector<int>& levels) {
  const Scene scene = make_scene(Case::from_json(j));
  const Physics physics = assemble(scene).physics();
  Bodies bodies(scene);
  WallRepulsion spring(scene, &bodies);
  Particles p = fluid_at(at, levels);
  StageFields f;
  f.resize(p.size());
  const NeighbourSearch neighbours(scene.grid.min, scene.grid.max,
                                   Periodicity(scene.domain.min, scene.domain.max, scene.periodic),
                                   physics.kernel.support, 0.0);
  StageContext ctx{p, f, neighbours, physics, scene, 0.0, 0, p.size()};
  spring.after_rates(ctx);
  Repelled out;
  for (std::size_t i = 0; i < at.size(); ++i) out.du.emplace_back(f.du[0][i], f.du[1][i]);
  nlohmann::json summary;
  spring.add_to_summary(summary);
  out.stiffness = summary["wall_repulsion"]["stiffness"].get<double>();
  return out;
}

TEST(WallRepulsion, PushesAParticleOffABodyAlongItsNormalWithinAQuarterSpacing) {
  const double dx = 0.1, r0 = dx / 4;
  nlohmann::json j = test::channel_case(dx, 1.0, 100.0, -2.0, 4.0, 4.0);
  j["scheme"]["body_repulsion"] = true;
  const Vec diagonal = Vec(1.0, 1.0).normalized();
  const Repelled r = repelled(j,
                              {Vec(0.5 + 0.5 * r0, 0.0), diagonal * (0.5 + 0.3 * r0),
                               Vec(0.5 + 1.1 * r0, 0.0), Vec(0.0, -0.5 + 0.2 * r0)},
                              {0, 0, 0, 0});
  const double k = r.stiffness;
  ASSERT_GT(k, 0.0);
  EXPECT_NEAR(r.du[0][0], k * 0.5 * r0, 1e-9 * k * r0);
  EXPECT_NEAR(r.du[0][1], 0.0, 1e-9 * k * r0);
  EXPECT_NEAR((r.du[1] - k * 0.7 * r0 * diagonal).norm(), 0.0, 1e-6 * k * r0);
  EXPECT_EQ(r.du[2], Vec::Zero());  // beyond the reach
  // Inside the body (put back at the step's end): the full k r0, out through the nearest side.
  EXPECT_NEAR(r.du[3][1], -k * r0, 1e-9 * k * r0);
  EXPECT_NEAR(r.du[3][0], 0.0, 1e-9 * k * r0);
}

// With `body_repulsion_where: "thin"` the spring holds the fluid off a body only where it is
// thinner than two kernel supports: by a NACA0010's trailing edge (chord 2, 0.023 thick at
// x/c = 0.95, the supports 0.16), and not at x/c = 0.3 (0.2 thick), where the ghosts of the
// two sides do not overlap.
TEST(WallRepulsion, WhereThinHoldsTheFluidOffATrailingEdgeAndNotAThickSurface) {
  const double dx = 0.02, r0 = dx / 4;
  nlohmann::json j = test::channel_case(dx, 1.0, 100.0, -1.5, 1.5, 2.4);
  j["bodies"] = {{{"name", "foil"},
                  {"shape", "naca"},
                  {"naca", "0010"},
                  {"chord", 2.0},
                  {"centre", {0.0, 0.0}},
                  {"angle_of_attack", 0.0}}};
  j["scheme"]["body_repulsion"] = true;
  const Scene scene = make_scene(Case::from_json(j));
  const Bodies bodies(scene);
  const BodyGeometry& foil = bodies.geometry(0);
  // Half the reach off the upper surface, above x/c = 0.95 and 0.3 (the chord spans [-1, 1]).
  std::vector<Vec> at;
  std::vector<Vec> normals;
  for (const double x : {0.9, -0.4}) {
    const SurfacePoint w = foil.nearest(Vec(x, 0.3));
    at.push_back(w.point + 0.5 * r0 * w.normal);
    normals.push_back(w.normal);
  }
  for (const bool thin : {false, true}) {
    j["scheme"]["body_repulsion_where"] = thin ? "thin" : "surface";
    const Repelled r = repelled(j, at, {0, 0});
    const double k = r.stiffness;
    EXPECT_NEAR((r.du[0] - k * 0.5 * r0 * normals[0]).norm(), 0.0, 1e-6 * k * r0) << thin;
    if (thin) {
      EXPECT_EQ(r.du[1], Vec::Zero());
    } else {
      EXPECT_NEAR((r.du[1] - k * 0.5 * r0 * normals[1]).norm(), 0.0, 1e-6 * k * r0);
    }
    // The start-up's removal of the lattice within the spring's reach asks the same rule: by
    // the trailing edge the particle goes, at mid-chord only without "thin".
    const Scene run_scene = make_scene(Case::from_json(j));
    Bodies bodies_of_run(run_scene);
    Particles lattice = fluid_at(at, {0, 0});
    bodies_of_run.initialise(lattice, run_scene, assemble(run_scene).physics());
    ASSERT_EQ(lattice.size(), thin ? 1u : 0u) << thin;
    if (thin) {
      EXPECT_EQ(lattice.position(0), at[1]);
    }
  }
  j["scheme"]["body_repulsion"] = false;
  j["scheme"]["body_repulsion_where"] = "thin";
  EXPECT_THROW(make_scene(Case::from_json(j)), CaseError);
}

TEST(WallRepulsion, IsSofterOnTheCoarserLevelsOfAMultiRateRun) {
  // Level 1 around the body: it steps at the finest Δt, level 0 at twice it, so level 0's
  // spring has half the ω, a quarter of the stiffness (ω Δt_k = 1 at each level).
  const double dx = 0.1;
  nlohmann::json j = test::channel_case(dx, 1.0, 100.0, -2.0, 4.0, 4.0);
  j["scheme"]["body_repulsion"] = true;
  j["refinement"] = {{{"level", 1}, {"circle", {{"centre", {0.0, 0.0}}, {"radius", 1.5}}}}};
  const std::vector<Vec> at = {Vec(0.5 + dx / 16, 0.0), Vec(-0.5 - dx / 8, 0.0)};
  for (const bool multirate : {true, false}) {
    j["scheme"]["multirate"] = multirate;
    const Repelled r = repelled(j, at, {1, 0});
    const double k = r.stiffness;
    EXPECT_NEAR(r.du[0][0], k * dx / 16, 1e-9 * k * dx) << "multirate " << multirate;
    EXPECT_NEAR(r.du[1][0], -(multirate ? 0.25 : 1.0) * k * dx / 8, 1e-9 * k * dx)
        << "multirate " << multirate;
  }
}

}  // namespace
}  // namespace sph
