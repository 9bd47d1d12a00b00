// The pair view (pair_view.hpp): it visits exactly the pairs within the support with the
// kernel's own values; the level path with every particle on level 0 gives the uniform path's
// rates bit for bit; and between levels the pair rule h_ij = (h_i + h_j)/2 keeps the pressure
// and viscous forces antisymmetric, so momentum is conserved across a level interface.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <random>

#include "sph/continuity.hpp"
#include "sph/momentum.hpp"
#include "sph/pair_view.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

struct Stage {
  explicit Stage(double dx) : scene(make_scene(Case::from_json(test::taylor_green_case(dx, 0.1)))) {
    Simulation sim = assemble(scene);
    physics = sim.physics();
    particles = sim.particles();
    rows = sim.rows();
    std::mt19937 gen(7);
    std::uniform_real_distribution<double> jitter(-0.2 * dx, 0.2 * dx);
    std::uniform_real_distribution<double> drho(-0.01, 0.01);
    for (std::size_t i = 0; i < particles.size(); ++i) {
      particles.r[0][i] += jitter(gen);
      particles.r[1][i] += jitter(gen);
      particles.rho[i] *= 1.0 + drho(gen);
    }
  }

  NeighbourSearch neighbours() const {
    return NeighbourSearch(scene.grid.min, scene.grid.max,
                           Periodicity(scene.domain.min, scene.domain.max, scene.periodic),
                           physics.kernel.support, 0.25 * scene.dx);
  }

  // Both passes of a stage on the particles as they are.
  StageFields rates(const NeighbourSearch& nb) const {
    StageFields f;
    f.resize(particles.size());
    for (std::size_t i = 0; i < particles.size(); ++i) {
      f.p[i] = physics.pressure(particles.rho[i]);
      f.vol[i] = particles.m[i] / particles.rho[i];
    }
    compute_renormalisation(particles, nb, physics, rows, f);
    compute_rates(particles, nb, physics, rows, f);
    return f;
  }

  Scene scene;
  Physics physics;
  Particles particles;
  std::size_t rows = 0;
};

TEST(PairView, VisitsThePairsWithinTheSupportWithTheKernelsValues) {
  Stage s(0.05);
  NeighbourSearch nb = s.neighbours();
  nb.build(s.particles, s.rows);
  const Periodicity per = nb.periodicity();
  const WendlandC2& k = s.physics.kernel;
  PairView view(s.particles, nb, UniformSmoothing(k));
  for (std::size_t i = 0; i < s.rows; i += 37) {
    std::size_t expected = 0;
    for (std::size_t j = 0; j < s.rows; ++j) {
      const double dx = per.delta(0, s.particles.r[0][j] - s.particles.r[0][i]);
      const double dy = per.delta(1, s.particles.r[1][j] - s.particles.r[1][i]);
      if (j != i && dx * dx + dy * dy < k.support2) ++expected;
    }
    std::size_t seen = 0;
    view.for_each(i, [&](const Pair& q) {
      ++seen;
      EXPECT_NEAR(q.r, std::hypot(q.dx, q.dy), 1e-15);
      EXPECT_LT(q.r, k.support);
      EXPECT_EQ(q.h(), k.h);
      EXPECT_NEAR(q.f, k.f(q.r), 1e-12 * std::abs(k.f(0.0)));
      EXPECT_NEAR(q.w(), k.w(q.r), 1e-12 * k.w(0.0));
    });
    EXPECT_EQ(seen, expected) << "particle " << i;
  }
}

TEST(PairView, AScanStopsWhenTheVisitSaysSo) {
  Stage s(0.05);
  NeighbourSearch nb = s.neighbours();
  nb.build(s.particles, s.rows);
  PairView view(s.particles, nb, UniformSmoothing(s.physics.kernel));
  int visits = 0;
  view.for_each(0, [&](const Pair&) { return ++visits < 3; });
  EXPECT_EQ(visits, 3);
}

TEST(PairView, LevelPathOnOneLevelGivesTheUniformRates) {
  Stage s(0.04);
  NeighbourSearch nb = s.neighbours();
  nb.build(s.particles, s.rows);
  const StageFields uniform = s.rates(nb);
  s.physics.levels = LevelKernels(s.physics.kernel.h, 1);  // two levels: the level path runs
  const StageFields levels = s.rates(nb);
  // To round-off: the level path scales the diffusion sum by h_ij/h_0 = 1, and the uniform path
  // may run the x86-64-v3 build of the loop (hot_loop.hpp): both change where multiply and add
  // are fused, not the value beyond the last bits.
  const auto near = [](double a, double b, double scale) {
    return std::abs(a - b) <= 1e-12 * scale;
  };
  double drho = 0, du = 0, grad = 0;
  for (std::size_t i = 0; i < s.rows; ++i) {
    drho = std::max(drho, std::abs(uniform.drho[i]));
    du = std::max(du, std::hypot(uniform.du[0][i], uniform.du[1][i]));
    grad = std::max(grad, std::hypot(uniform.grad_rho[0][i], uniform.grad_rho[1][i]));
  }
  for (std::size_t i = 0; i < s.rows; ++i) {
    ASSERT_TRUE(near(uniform.drho[i], levels.drho[i], drho)) << i;
    ASSERT_TRUE(near(uniform.du[0][i], levels.du[0][i], du)) << i;
    ASSERT_TRUE(near(uniform.du[1][i], levels.du[1][i], du)) << i;
    ASSERT_TRUE(near(uniform.grad_rho[0][i], levels.grad_rho[0][i], grad)) << i;
    ASSERT_TRUE(near(uniform.grad_rho[1][i], levels.grad_rho[1][i], grad)) << i;
    ASSERT_TRUE(near(uniform.lambda[i], levels.lambda[i], 1.0)) << i;
  }
}

TEST(PairView, PairRuleIsSymmetricBetweenLevels) {
  const LevelKernels k(0.1, 2);
  EXPECT_DOUBLE_EQ(k.of_pair(0, 1).h, 0.075);
  EXPECT_DOUBLE_EQ(k.of_pair(1, 0).h, 0.075);
  EXPECT_DOUBLE_EQ(k.of_pair(2, 2).h, 0.025);
  EXPECT_DOUBLE_EQ(k.relative(0, 2), 0.625);
  EXPECT_EQ(k.count(), 3);
}

TEST(PairView, MomentumIsConservedAcrossALevelInterface) {
  // Half the box on level 1 (h halved; the masses kept, so the pairs are as unequal as they get):
  // with TIC off every pair's pressure and viscous forces cancel, so Σ m du = 0 to round-off.
  Stage s(0.04);
  s.physics.tic = false;
  s.physics.levels = LevelKernels(s.physics.kernel.h, 1);
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> du(-0.1, 0.1);
  for (std::size_t i = 0; i < s.particles.size(); ++i) {
    s.particles.level[i] = s.particles.r[0][i] > 0.5 ? 1 : 0;
    s.particles.u[0][i] += du(gen);
    s.particles.u[1][i] += du(gen);
  }
  NeighbourSearch nb = s.neighbours();
  nb.build(s.particles, s.rows);
  const StageFields f = s.rates(nb);
  double fx = 0, fy = 0, scale = 0;
  for (std::size_t i = 0; i < s.rows; ++i) {
    fx += s.particles.m[i] * f.du[0][i];
    fy += s.particles.m[i] * f.du[1][i];
    scale += s.particles.m[i] * std::hypot(f.du[0][i], f.du[1][i]);
  }
  EXPECT_LT(std::hypot(fx, fy) / scale, 1e-13);

  // The rule matters: each particle taking its own h (h_ij = h_i) breaks the balance.
  // (LevelKernels tabulates the mean; a table of h_i is what a one-sided rule would give.)
  double one_sided = 0;
  {
    const WendlandC2 coarse(s.physics.kernel.h), fine(0.5 * s.physics.kernel.h);
    const Periodicity per = nb.periodicity();
    double gx = 0, gy = 0;
    for (std::size_t i = 0; i < s.rows; ++i) {
      const WendlandC2& ki = s.particles.level[i] ? fine : coarse;
      for (std::uint32_t j : nb.neighbours(i)) {
        const double dx = per.delta(0, s.particles.r[0][j] - s.particles.r[0][i]);
        const double dy = per.delta(1, s.particles.r[1][j] - s.particles.r[1][i]);
        const double r = std::hypot(dx, dy);
        const double fij = ki.f(r) * f.vol[i] * f.vol[j] * (f.p[i] + f.p[j]);
        gx += fij * dx;
        gy += fij * dy;
      }
    }
    one_sided = std::hypot(gx, gy);
  }
  EXPECT_GT(one_sided / scale, 1e-6);
}

}  // namespace
}  // namespace sph
