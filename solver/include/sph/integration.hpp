// Classic fourth-order Runge–Kutta on (r, u, ρ) of the fluid particles:
//   k1 = f(y_n), k2 = f(y_n + Δt/2 k1), k3 = f(y_n + Δt/2 k2), k4 = f(y_n + Δt k3),
//   y_{n+1} = y_n + Δt/6 (k1 + 2 k2 + 2 k3 + k4).
// The particles always hold the state at which the next rates are evaluated; this class keeps
// y_n and the weighted sum of the rates. Reported as module `integration`.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/particles.hpp"
#include "sph/stage_fields.hpp"

namespace sph {

class RungeKutta4 {
 public:
  static constexpr int kStages = 4;
  // The time of stage s (0-based) as a fraction of Δt.
  static constexpr double stage_offset(int s) { return s == 0 ? 0.0 : (s == 3 ? 1.0 : 0.5); }

  // Saves y_n of the fluid particles among [0, rows).
  void begin(const Particles& p, std::size_t rows);
  // Saves y_n of the listed rows only (one level of a multi-rate step): advance() then moves
  // those rows alone.
  void begin(const Particles& p, std::span<const std::uint32_t> rows);
  // After the rates of stage s (0-based) are in `fields`: adds them to the sum and moves the
  // particles to the state of stage s + 1, or, after the last stage, to y_{n+1}.
  void advance(int stage, double dt, Particles& p, const StageFields& fields);
  // Follows a reordering of the particles (Particles::permute with the same order) made between
  // two stages (of a step begun on a range).
  void permute(std::span<const std::uint32_t> order);

 private:
  void advance_listed(int stage, double dt, Particles& p, const StageFields& fields);

  std::size_t rows_ = 0;
  std::vector<std::uint32_t> list_;  // begun on a list: its rows, in the order of the arrays
  std::array<std::vector<double>, kDim> r0_, u0_, dr_, du_;
  std::vector<double> rho0_, drho_;
};

}  // namespace sph
