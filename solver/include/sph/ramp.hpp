// The smooth start-up ramp of prescribed motions (bodies.hpp) and of the inflow
// (open_boundary.hpp): for ξ = (t - t0)/T in [0, 1],
//   r(ξ) = ξ - sin(2πξ)/(2π),   r'(ξ) = 1 - cos(2πξ),   r''(ξ) = 2π sin(2πξ),
// 0 before, 1 after. Velocity and acceleration both start and end at zero, so a start does not
// send a pressure jump through a weakly compressible fluid; the largest rate is r' = 2 at ξ = 1/2.
#pragma once

#include <cmath>
#include <numbers>

namespace sph {

// A value that rises from 0 to 1 over [start, start + T] and, when `duration` >= T is set
// (> 0), falls back to 0 over [start + duration, start + duration + T]: the envelope s(t), its
// rate s'(t) and its integral ∫_0^t s.
struct Envelope {
  double start = 0.0;
  double ramp_time = 0.0;  // T; 0: a step
  double duration = 0.0;   // 0: stays at 1

  static double rise(double xi) {
    if (xi <= 0) return 0.0;
    if (xi >= 1) return 1.0;
    return xi - std::sin(2.0 * std::numbers::pi * xi) / (2.0 * std::numbers::pi);
  }
  static double rise_rate(double xi) {  // dr/dξ
    if (xi <= 0 || xi >= 1) return 0.0;
    return 1.0 - std::cos(2.0 * std::numbers::pi * xi);
  }
  static double rise_integral(double xi) {  // ∫_0^ξ r
    if (xi <= 0) return 0.0;
    if (xi >= 1) return xi - 0.5;
    const double c = 2.0 * std::numbers::pi;
    return 0.5 * xi * xi + (std::cos(c * xi) - 1.0) / (c * c);
  }

  double value(double t) const { return edge(t, start) - (duration > 0 ? edge(t, stop()) : 0.0); }
  double rate(double t) const {
    return edge_rate(t, start) - (duration > 0 ? edge_rate(t, stop()) : 0.0);
  }
  double integral(double t) const {
    return edge_integral(t, start) - (duration > 0 ? edge_integral(t, stop()) : 0.0);
  }

 private:
  double stop() const { return start + duration; }
  double edge(double t, double t0) const {
    if (ramp_time <= 0) return t >= t0 ? 1.0 : 0.0;
    return rise((t - t0) / ramp_time);
  }
  double edge_rate(double t, double t0) const {
    return ramp_time <= 0 ? 0.0 : rise_rate((t - t0) / ramp_time) / ramp_time;
  }
  double edge_integral(double t, double t0) const {
    if (ramp_time <= 0) return t > t0 ? t - t0 : 0.0;
    return ramp_time * rise_integral((t - t0) / ramp_time);
  }
};

}  // namespace sph
