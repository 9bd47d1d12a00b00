// Momentum equation, paper eq. (2), with the Tensile Instability Control of paper eq. (4):
//   du_i/dt = f_i - (1/ρ_i) Σ_j F_ji ∇_i W_ij V_j + (K μ/ρ_i) Σ_j π_ij ∇_i W_ij V_j,
//   F_ji = p_j + p_i if p_i >= 0 or i ∈ S_F, p_j - p_i otherwise;
//   π_ij = u_ji · r_ji / |r_ji|², K = 2 (n + 2) (Monaghan & Gingold 1983).
// The rates pass evaluates this and the continuity rate (continuity.hpp) in one neighbour
// loop; it is reported as module `momentum`. At a level interface the continuity rate takes the
// renormalised divergence of the first pass (continuity.hpp); the pair forces stay the same
// (antisymmetric, so momentum is conserved across the interface).
#pragma once

#include <cstdint>

#include "sph/hot_loop.hpp"
#include "sph/neighbour_search.hpp"
#include "sph/particles.hpp"
#include "sph/physics.hpp"
#include "sph/stage_fields.hpp"

namespace sph {

// The sign s_i of F_ji = p_j + s_i p_i (paper eq. 4).
inline double tic_sign(bool tic, double p_i, std::uint8_t flags_i) {
  return (!tic || p_i >= 0.0 || (flags_i & flag::kSurfaceRegion)) ? 1.0 : -1.0;
}

// Second pass over the fluid particles among rows [0, rows) (or the listed rows): fills drho, du
// and pairs. Needs p, vol, grad_rho and u_viscous. Returns the number of pairs within the support.
std::uint64_t compute_rates(const Particles& particles, const NeighbourSearch& neighbours,
                            const Physics& physics, RowSet rows, StageFields& fields);

}  // namespace sph
