// The analysis of a force-coefficient history (coefficients.hpp) on made-up signals whose
// answers are known: a shedding cylinder's and a steady one's.
#include <gtest/gtest.h>

#include <cmath>
#include <numbers>

#include "sph/coefficients.hpp"

namespace sph {
namespace {

struct History {
  std::vector<double> t, cd, cl;
};

// Samples every 0.05 to t = 60 of C_D = cd(t) and C_L = cl(t).
template <class Cd, class Cl>
History sampled(Cd cd, Cl cl) {
  History h;
  for (int k = 0; k <= 1200; ++k) {
    const double t = 0.05 * k;
    h.t.push_back(t);
    h.cd.push_back(cd(t));
    h.cl.push_back(cl(t));
  }
  return h;
}

TEST(Coefficients, ShedsAtTheLiftFrequencyWithItsAmplitudeAndMeanDrag) {
  // Shedding that grows in until t = 20, then C_L = 0.3 sin(2π t / 6) and C_D = 1.35 with a
  // ripple at twice the frequency: St = 1/6.
  const double two_pi = 2.0 * std::numbers::pi;
  const History h =
      sampled([&](double t) { return 1.35 + 0.01 * std::sin(2.0 * two_pi * t / 6.0); },
              [&](double t) { return 0.3 * std::min(1.0, t / 20.0) * std::sin(two_pi * t / 6.0); });
  CoefficientAnalysisParams prm;
  prm.smoothing = 0.25;
  const CoefficientAnalysis a = analyse_coefficients(h.t, h.cd, h.cl, prm);
  ASSERT_TRUE(a.periodic);
  EXPECT_NEAR(a.strouhal, 1.0 / 6.0, 0.002);
  EXPECT_NEAR(a.cl_amplitude, 0.3, 0.003);  // the smoothing takes 0.3 % off
  EXPECT_NEAR(a.cl_rms, 0.3 / std::sqrt(2.0), 0.003);
  EXPECT_NEAR(a.cd_mean, 1.35, 1e-3);
  // The growth is left out: the periods from t = 18 on peak within 10 % of the last one's.
  EXPECT_NEAR(a.window_start, 18.0, 0.01);
  EXPECT_GE(a.periods, 5);
}

TEST(Coefficients, TheLiftAmplitudeIsThePeriodsNotTheirNoisiestPeak) {
  // C_L = 0.3 sin(2π t / 6) with one burst of noise (+0.045 over a tenth of a period) on one
  // peak: the amplitude is the periods' mean, which the burst moves by its height over the
  // number of periods, while the half-range over the window takes half of it, however many.
  const double two_pi = 2.0 * std::numbers::pi;
  const History h = sampled([](double) { return 1.35; },
                            [&](double t) {
                              const double burst = std::abs(t - 43.5) < 0.3 ? 0.045 : 0.0;
                              return 0.3 * std::sin(two_pi * t / 6.0) + burst;
                            });
  CoefficientAnalysisParams prm;
  prm.smoothing = 0.25;
  const CoefficientAnalysis a = analyse_coefficients(h.t, h.cd, h.cl, prm);
  ASSERT_TRUE(a.periodic);
  ASSERT_GE(a.periods, 5);
  EXPECT_LE(a.window_start, 42.0);
  EXPECT_NEAR(a.cl_peak_amplitude, 0.3 + 0.0225, 0.004);
  EXPECT_NEAR(a.cl_amplitude, 0.3 + 0.0225 / a.periods, 0.003);
}

TEST(Coefficients, AWakeWhoseLiftOnlyFlickersIsSteady) {
  // A steady wake (C_D settling to 1.52) whose lift flickers with 0.05 at t ≈ 32 and keeps a
  // ±0.015 ripple (noise above the hysteresis band, below min_amplitude): no shedding, and
  // cd_final is the mean of the last tenth.
  const double two_pi = 2.0 * std::numbers::pi;
  const History h = sampled([](double t) { return 1.52 + 0.5 * std::exp(-t / 5.0); },
                            [&](double t) {
                              const double burst = 0.05 * std::exp(-std::pow(t - 32.0, 2.0));
                              return burst + 0.015 * std::sin(two_pi * t / 3.0);
                            });
  CoefficientAnalysisParams prm;
  prm.smoothing = 0.25;
  const CoefficientAnalysis a = analyse_coefficients(h.t, h.cd, h.cl, prm);
  EXPECT_FALSE(a.periodic);
  EXPECT_NEAR(a.cd_final, 1.52, 2e-3);
  EXPECT_NEAR(a.final_start, 54.0, 1e-9);
}

}  // namespace
}  // namespace sph
