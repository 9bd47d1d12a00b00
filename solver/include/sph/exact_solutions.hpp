// Exact solutions that runs are compared against (reference/).
#pragma once

#include <cmath>
#include <numbers>

#include "sph/vec.hpp"

namespace sph {

// The 2D Taylor–Green vortex on the periodic square [x0, x0 + L]², ρ0, U, ν.
struct TaylorGreen {
  double u0 = 1.0;
  double length = 1.0;
  double nu = 0.01;
  double rho0 = 1.0;
  Vec origin = Vec::Zero();

  double k() const { return 2.0 * std::numbers::pi / length; }
  // b = -8π²ν/L²: velocities decay as e^{bt}, the kinetic energy as e^{2bt}.
  double decay_rate() const { return -2.0 * k() * k() * nu; }

  Vec velocity(const Vec& r, double t) const {
    const double x = r[0] - origin[0], y = r[1] - origin[1];
    const double a = u0 * std::exp(decay_rate() * t);
    return Vec(-a * std::cos(k() * x) * std::sin(k() * y),
               a * std::sin(k() * x) * std::cos(k() * y));
  }
  double pressure(const Vec& r, double t) const {
    const double x = r[0] - origin[0], y = r[1] - origin[1];
    return -0.25 * rho0 * u0 * u0 * std::exp(2.0 * decay_rate() * t) *
           (std::cos(2.0 * k() * x) + std::cos(2.0 * k() * y));
  }
  double max_speed(double t) const { return u0 * std::exp(decay_rate() * t); }
};

}  // namespace sph
