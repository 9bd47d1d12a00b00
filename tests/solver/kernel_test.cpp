// Wendland C2: normalisation, support, the gradient against a finite difference, the
// first-order consistency Σ_j r_ji ⊗ ∇_i W_ij V_j = I on a lattice, and the smoothing error of
// Morris's viscous operator on the Taylor–Green vortex's mode.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sph/kernel.hpp"
#include "sph/physics.hpp"

namespace sph {
namespace {

constexpr double kDx = 0.01;
constexpr int kReach = 6;  // lattice points beyond 2h = 4 dx

TEST(WendlandC2, IntegratesToOneOnALattice) {
  const WendlandC2 w(2.0 * kDx);
  double sum = 0.0;
  for (int i = -kReach; i <= kReach; ++i) {
    for (int j = -kReach; j <= kReach; ++j) sum += w.w(std::hypot(i * kDx, j * kDx)) * kDx * kDx;
  }
  EXPECT_NEAR(sum, 1.0, 2e-3);
}

TEST(WendlandC2, VanishesAtAndBeyondTheSupport) {
  const WendlandC2 w(0.5);
  EXPECT_GT(w.w(0.999), 0.0);
  EXPECT_EQ(w.w(1.0), 0.0);
  EXPECT_EQ(w.w(1.5), 0.0);
  EXPECT_EQ(w.f(1.0), 0.0);
  EXPECT_EQ(w.dw(1.2), 0.0);
  EXPECT_DOUBLE_EQ(w.support, 1.0);
}

TEST(WendlandC2, GradientMatchesFiniteDifference) {
  const WendlandC2 w(0.3);
  for (double r : {0.01, 0.1, 0.25, 0.4, 0.55}) {
    const double e = 1e-6;
    const double fd = (w.w(r + e) - w.w(r - e)) / (2 * e);
    EXPECT_NEAR(w.dw(r), fd, 1e-6 * std::abs(fd) + 1e-9) << "r = " << r;
    EXPECT_NEAR(w.f(r) * r, w.dw(r), 1e-12 * std::abs(fd) + 1e-12) << "r = " << r;
  }
}

TEST(WendlandC2, RenormalisationMatrixIsIdentityOnALattice) {
  const WendlandC2 w(2.0 * kDx);
  double bxx = 0, bxy = 0, byy = 0, gx = 0, gy = 0;
  for (int i = -kReach; i <= kReach; ++i) {
    for (int j = -kReach; j <= kReach; ++j) {
      if (i == 0 && j == 0) continue;
      const double dx = i * kDx, dy = j * kDx;  // r_ji
      const double f = w.f(std::hypot(dx, dy)) * kDx * kDx;
      // ∇_i W_ij V_j = F r_ij V_j = -F r_ji V_j
      bxx += dx * (-f * dx);
      bxy += dx * (-f * dy);
      byy += dy * (-f * dy);
      gx += -f * dx;
      gy += -f * dy;
    }
  }
  EXPECT_NEAR(bxx, 1.0, 2e-3);
  EXPECT_NEAR(byy, 1.0, 2e-3);
  EXPECT_NEAR(bxy, 0.0, 1e-12);
  EXPECT_NEAR(gx, 0.0, 1e-12);
  EXPECT_NEAR(gy, 0.0, 1e-12);
}

TEST(WendlandC2, SecondMomentMatchesALatticeSum) {
  const WendlandC2 w(2.0 * kDx);
  double sum = 0.0;
  for (int i = -kReach; i <= kReach; ++i) {
    for (int j = -kReach; j <= kReach; ++j) {
      const double r2 = (i * i + j * j) * kDx * kDx;
      sum += r2 * w.w(std::sqrt(r2)) * kDx * kDx;
    }
  }
  EXPECT_NEAR(sum, w.second_moment(), 2e-3 * w.second_moment());
}

// Morris's operator (physics.hpp, the momentum pass's own pair term) applied to the
// Taylor–Green mode u = sin 2πx cos 2πy on a periodic lattice: L u = -λ u, and λ falls short of
// |k|² = 8π² by the kernel's smoothing error, k²⟨r²⟩/8 with ⟨r²⟩ = ∫ r² W dA
// (WendlandC2::second_moment) (Taylor expansion of 2∫ (1 - cos k·r) F(r) dA to k⁴; README, Known
// limitations). At h = 2Δx it is 0.88 % at L/Δx = 50 and 3.5 % at 25, second order in h: the vortex
// decays that much too slowly whatever the rest of the scheme does.
double morris_eigenvalue_deficit(int per_length) {
  const double dx = 1.0 / per_length, k = 2.0 * std::numbers::pi;
  const WendlandC2 w(2.0 * dx);
  const double xi = 0.13, yi = 0.41;  // any point where u ≠ 0
  const double ui = std::sin(k * xi) * std::cos(k * yi);
  double ax = 0.0, ay = 0.0;
  for (int a = -kReach; a <= kReach; ++a) {
    for (int b = -kReach; b <= kReach; ++b) {
      if (a == 0 && b == 0) continue;
      const double rx = a * dx, ry = b * dx, r2 = rx * rx + ry * ry;
      const double uj = std::sin(k * (xi + rx)) * std::cos(k * (yi + ry));
      const double fv = w.f(std::sqrt(r2)) * dx * dx;
      add_viscous_pair(true, uj - ui, 0.0, rx, ry, r2, -fv * rx, -fv * ry, fv, ax, ay);
    }
  }
  const double laplacian = Physics::kViscousK * ax;  // μ L u = K μ Σ (pair term)
  const double lambda = -laplacian / ui;
  return 1.0 - lambda / (2.0 * k * k);
}

TEST(WendlandC2, MorrisOperatorFallsShortOnTheTaylorGreenModeByTheKernelsSecondMoment) {
  const double k2 = 8.0 * std::numbers::pi * std::numbers::pi;
  const auto predicted = [&](int n) { return k2 * WendlandC2(2.0 / n).second_moment() / 8.0; };
  const double d25 = morris_eigenvalue_deficit(25), d50 = morris_eigenvalue_deficit(50);
  RecordProperty("deficit_25", std::to_string(d25));
  RecordProperty("deficit_50", std::to_string(d50));
  // The lattice sum adds a little of its own (0.08 % at h = 2Δx, whatever the resolution).
  EXPECT_NEAR(d25, predicted(25), 0.12 * predicted(25));
  EXPECT_NEAR(d50, predicted(50), 0.12 * predicted(50));
  EXPECT_GT(d25 / d50, 3.5);  // second order
  EXPECT_LT(d25 / d50, 4.2);
}

}  // namespace
}  // namespace sph
