// Continuity equation with the density diffusion of Antuono et al. (2010, 2012), paper eq. (2):
//   dρ_i/dt = -ρ_i Σ_j u_ji · ∇_i W_ij V_j + δ h c0 D_i,
//   D_i = 2 Σ_j ψ_ji (r_ji · ∇_i W_ij)/|r_ji|² V_j,
//   ψ_ji = (ρ_j - ρ_i) - ½ (⟨∇ρ⟩ᴸ_i + ⟨∇ρ⟩ᴸ_j) · r_ji,
//   ⟨∇ρ⟩ᴸ_i = Σ_j (ρ_j - ρ_i) L_i ∇_i W_ij V_j, L_i = [Σ_j r_ji ⊗ ∇_i W_ij V_j]⁻¹.
// At a particle whose support holds another level (refined runs, smoothing.hpp) the velocity
// divergence is renormalised, Σ_j u_ji · L_i ∇_i W_ij V_j: with h changing across the interface
// the kernel sums of its two sides do not cancel, and the plain sum is off by O(1) even for a
// linear field. The first pass finds these particles and their divergence (mixed,
// div_renormalised); mass stays conserved (it is carried by m), and a single-resolution run
// does neither.
// This file holds the first neighbour pass (B_i, L_i, ⟨∇ρ⟩ᴸ_i, Σ ∇W V), reported as module
// `continuity`; the continuity rate is evaluated inside the momentum pass's loop, per pair,
// with continuity_pair() below, so that a stage visits each pair twice rather than three times.
#pragma once

#include "sph/hot_loop.hpp"
#include "sph/neighbour_search.hpp"
#include "sph/particles.hpp"
#include "sph/physics.hpp"
#include "sph/stage_fields.hpp"

namespace sph {

// Below this smallest eigenvalue of B_i the renormalisation is ill-conditioned (too few
// neighbours, e.g. at a free surface) and L_i falls back to the identity.
inline constexpr double kRenormalisationMinEigenvalue = 0.05;

// ψ_ji (r_ji · ∇_i W_ij)/|r_ji|² with ∇_i W_ij = F r_ij = -F r_ji, i.e. -ψ_ji F.
inline double diffusion_pair(double rho_i, double rho_j, double gxi, double gyi, double gxj,
                             double gyj, double dx, double dy, double f) {
  const double psi = (rho_j - rho_i) - 0.5 * ((gxi + gxj) * dx + (gyi + gyj) * dy);
  return -psi * f;
}

// First pass over rows [0, rows) (or the listed rows, hot_loop.hpp): fills bxx.., lxx.., lambda,
// grad_rho and grad_sum (and in a refined run mixed and div_renormalised). Needs fields.vol. Rows
// whose kind is not fluid are computed too (buffers need them).
void compute_renormalisation(const Particles& particles, const NeighbourSearch& neighbours,
                             const Physics& physics, RowSet rows, StageFields& fields);

}  // namespace sph
