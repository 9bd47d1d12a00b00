// The FTLE field (ftle.hpp) on the analytic double gyre of Shadden, Lekien & Marsden (2005):
// its repelling LCS rises near the separatrix x = 1 between the two gyres, the backward field
// is the forward one's image under the gyre's symmetry, and the field is written as HDF5 with
// an XDMF sidecar.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <numbers>
#include <string>

#include "sph/ftle.hpp"
#include "sph/particles.hpp"
#include "sph/physics.hpp"
#include "sph/snapshot_writer.hpp"
#include "test_cases.hpp"

namespace sph {
namespace {

constexpr double kOmega = 2.0 * std::numbers::pi / 10.0;

FtleGrid gyre_grid(int nx, int ny) {
  FtleGrid g;
  g.min = Vec(0.0, 0.0);
  g.max = Vec(2.0, 1.0);
  g.nx = nx;
  g.ny = ny;
  return g;
}

// Whether row j has a ridge (a local maximum of σ along x, above twice the row's median)
// with x in [x0, x1].
bool ridge_within(const FtleField& f, int j, double x0, double x1) {
  std::vector<double> row(f.sigma.begin() + j * f.grid.nx, f.sigma.begin() + (j + 1) * f.grid.nx);
  std::nth_element(row.begin(), row.begin() + row.size() / 2, row.end());
  const double median = row[row.size() / 2];
  for (int i = 1; i + 1 < f.grid.nx; ++i) {
    const double x = f.grid.x(i), v = f.at(i, j);
    if (x >= x0 && x <= x1 && v > f.at(i - 1, j) && v >= f.at(i + 1, j) && v > 2.0 * median) {
      return true;
    }
  }
  return false;
}

TEST(Ftle, TheDoubleGyreVelocityIsItsStreamFunctions) {
  const DoubleGyre g(0.1, 0.25, kOmega);
  // u = -∂ψ/∂y, v = ∂ψ/∂x by central differences of ψ.
  const auto psi = [](double x, double y, double t) {
    const double s = 0.25 * std::sin(kOmega * t);
    const double f = s * x * x + (1 - 2 * s) * x;
    return 0.1 * std::sin(std::numbers::pi * f) * std::sin(std::numbers::pi * y);
  };
  const double e = 1e-6;
  for (const Vec& x : {Vec(0.3, 0.2), Vec(1.1, 0.7), Vec(1.8, 0.5)}) {
    const double t = 2.3;
    const Vec u = g.at(x, t);
    EXPECT_NEAR(u[0], -(psi(x[0], x[1] + e, t) - psi(x[0], x[1] - e, t)) / (2 * e), 1e-8);
    EXPECT_NEAR(u[1], (psi(x[0] + e, x[1], t) - psi(x[0] - e, x[1], t)) / (2 * e), 1e-8);
  }
}

TEST(Ftle, TheDoubleGyresRepellingLcsRisesFromTheHyperbolicPointAtXEqualsOne) {
  // Shadden et al. (2005), §5 and fig. 5: ε = 0.1, t0 = 0, T = 15. At t0 = 0 the hyperbolic
  // point on the lower wall is at x = 1, and the repelling LCS (the ridge of the forward FTLE)
  // rises from it towards the upper wall close to the separatrix x = 1 of the steady gyre.
  const DoubleGyre g(0.1, 0.1, kOmega);
  const FtleGrid grid = gyre_grid(201, 101);  // spacing 0.01
  const FtleField f = compute_ftle(g, grid, 0.0, 15.0, 300);
  for (int j = 20; j <= 60; j += 5) {
    EXPECT_TRUE(ridge_within(f, j, 0.95, 1.1)) << "no ridge near x = 1 at y = " << grid.y(j);
    // Away from it, in the core of the left gyre, none.
    EXPECT_FALSE(ridge_within(f, j, 0.45, 0.55)) << "y " << grid.y(j);
  }
}

TEST(Ftle, TheBackwardFieldIsTheForwardOneTurnedAboutTheCentre) {
  // The double gyre is unchanged by (x, y, t) -> (2 - x, 1 - y, -t): a trajectory turned by
  // 180 degrees about (1, 1/2) and run backwards is one. So the backward FTLE at t0 = 0 is the
  // forward one turned: the attracting LCS is the repelling one's image.
  const DoubleGyre g(0.1, 0.1, kOmega);
  const FtleGrid grid = gyre_grid(101, 51);
  const FtleField fwd = compute_ftle(g, grid, 0.0, 10.0, 200);
  const FtleField bwd = compute_ftle(g, grid, 0.0, -10.0, 200);
  double worst = 0.0;
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      worst = std::max(worst, std::abs(bwd.at(i, j) - fwd.at(grid.nx - 1 - i, grid.ny - 1 - j)));
    }
  }
  EXPECT_LT(worst, 1e-8);
}

TEST(Ftle, WritesAnHdf5FieldWithAnXdmfSidecar) {
  const auto dir = test::fresh_dir("ftle");
  std::filesystem::create_directories(dir);
  const FtleField f = compute_ftle(DoubleGyre(0.1, 0.0, kOmega), gyre_grid(21, 11), 0.0, 5.0, 50);
  write_ftle(f, dir / "ftle.h5");
  ASSERT_TRUE(std::filesystem::exists(dir / "ftle.h5"));
  std::ifstream x(dir / "ftle.xdmf");
  const std::string xml((std::istreambuf_iterator<char>(x)), std::istreambuf_iterator<char>());
  EXPECT_NE(xml.find("3DCoRectMesh\" Dimensions=\"1 11 21\""), std::string::npos) << xml;
  EXPECT_NE(xml.find("ftle.h5:/ftle"), std::string::npos);
  std::filesystem::remove_all(dir);
}

// A lattice of fluid particles of spacing dx on [0, 1]² moving with u = a + Ω × r, with a hole
// (no particles) of radius 0.15 about (0.5, 0.5), written as a run's snapshot at time t.
std::filesystem::path write_lattice(const std::filesystem::path& dir, int index, double t,
                                    const Vec& a, double omega) {
  const double dx = 0.02;
  Particles p;
  for (double y = 0.5 * dx; y < 1.0; y += dx) {
    for (double x = 0.5 * dx; x < 1.0; x += dx) {
      const Vec r(x, y);
      if ((r - Vec(0.5, 0.5)).norm() < 0.15) continue;
      p.add(r, a + omega * Vec(-r[1], r[0]), 1.0, dx * dx, Kind::kFluid);
    }
  }
  Physics physics;
  SnapshotWriter w(dir);
  return w.write(index, t, index, p, physics, {});
}

TEST(Ftle, TheSnapshotVelocityIsTheFluidsInSpaceAndLinearInTime) {
  const auto dir = test::fresh_dir("ftle_snapshots");
  const auto f0 = write_lattice(dir, 0, 1.0, Vec(0.2, -0.1), 0.5);
  const auto f1 = write_lattice(dir, 1, 2.0, Vec(0.6, 0.3), 0.5);
  const SnapshotVelocity field({f1, f0}, 0.08);  // any order
  EXPECT_EQ(field.first_time(), 1.0);
  EXPECT_EQ(field.last_time(), 2.0);
  for (const Vec& x : {Vec(0.2, 0.3), Vec(0.81, 0.66), Vec(0.5, 0.13)}) {
    // A linear field on a full, regular support, at a node or a midpoint of the lattice along
    // each axis: by symmetry the Shepard mean is exact.
    const Vec rot = 0.5 * Vec(-x[1], x[0]);
    EXPECT_NEAR((field.at(x, 1.0) - (Vec(0.2, -0.1) + rot)).norm(), 0.0, 1e-9) << x.transpose();
    EXPECT_NEAR((field.at(x, 1.25) - (Vec(0.3, 0.0) + rot)).norm(), 0.0, 1e-9) << x.transpose();
    EXPECT_TRUE(field.covers(x, 1.5));
  }
  {
    const Vec x(0.2137, 0.3311);  // anywhere: within the lattice's small first moment
    const Vec exact = Vec(0.2, -0.1) + 0.5 * Vec(-x[1], x[0]);
    EXPECT_LT((field.at(x, 1.0) - exact).norm(), 1e-5);
  }
  // In the hole (a body) no fluid: the tracer stands, and is not seeded there.
  EXPECT_EQ(field.at(Vec(0.5, 0.5), 1.5), Vec::Zero());
  EXPECT_FALSE(field.covers(Vec(0.5, 0.5), 1.5));
  EXPECT_FALSE(field.covers(Vec(1.5, 0.5), 1.5));
  // A grid over the hole: no σ inside it nor next to it, finite elsewhere.
  FtleGrid grid;
  grid.min = Vec(0.1, 0.1);
  grid.max = Vec(0.9, 0.9);
  grid.nx = grid.ny = 17;
  const FtleField f = compute_ftle(field, grid, 1.0, 0.2, 10);
  EXPECT_TRUE(std::isnan(f.at(8, 8)));
  EXPECT_TRUE(std::isfinite(f.at(1, 1)));
  // A rigid rotation and translation does not stretch: σ = 0 away from the hole, to within
  // what the Shepard error (< 1e-5 U) does to the flow map's differences over 2 x 0.05 in T.
  EXPECT_NEAR(f.at(1, 1), 0.0, 1e-4);
  std::filesystem::remove_all(dir);
}

}  // namespace
}  // namespace sph
