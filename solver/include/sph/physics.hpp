// The constants of the equations of motion, gathered once from the scene so the passes take a
// small value instead of many arguments.
#pragma once

#include "sph/kernel.hpp"
#include "sph/smoothing.hpp"
#include "sph/vec.hpp"

namespace sph {

struct Physics {
  double rho0 = 1.0;
  double c0 = 10.0;
  double mu = 0.0;     // dynamic viscosity rho0 * nu
  double delta = 0.1;  // density diffusion coefficient
  bool tic = true;     // tensile instability control
  Vec body_force = Vec::Zero();
  double dx = 0.0;         // initial particle spacing
  WendlandC2 kernel{1.0};  // of the coarsest level, h_0
  LevelKernels levels;     // one level unless the scene is refined

  // Linear equation of state, paper eq. (2): p = c0^2 (rho - rho0), and its inverse.
  double pressure(double rho) const { return c0 * c0 * (rho - rho0); }
  double density(double p) const { return rho0 + p / (c0 * c0); }
  // Monaghan & Gingold (1983) viscous constant K = 2 (n + 2).
  static constexpr double kViscousK = 2.0 * (kDim + 2);
};

// The Monaghan–Gingold viscous term of one pair, π_ij = (u_ji · r_ji)/|r_ji|²: the momentum
// equation's viscous acceleration is K μ/ρ_i Σ_j π_ij ∇_i W_ij V_j (paper eq. 3). The momentum
// pass, the damping zone and the body forces all take it from here.
inline double viscous_pair(double du, double dv, double dx, double dy, double r2) {
  return (du * dx + dv * dy) / r2;
}

}  // namespace sph
