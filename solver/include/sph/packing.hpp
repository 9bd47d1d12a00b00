// Particle packing (Colagrossi et al. 2012; NUMERICS.md "Initial particles"), reported as module
// `packing`: a pre-processing step, run once when the simulation is assembled
// (initial.packing), that relaxes the lattice cut by the bodies into a regular arrangement
// around them. The fluid particles within `band` of a body's surface (one reference length by
// default) move in a pseudo time τ under the regularising part of the pressure term of paper
// eq. (3), 2 p_b Σ_j ∇_i W_ij V_j with a constant background pressure p_b = ρ0 c_b², which
// pushes particles towards a uniform arrangement, and a damping:
//   u_i ← (1 - β) (u_i - Δτ 2 c_b² Σ_j ∇_i W_ij V_j),   r_i ← r_i + Δτ u_i,
// Δτ = h / (4 c_b) (the scale c_b drops out of the positions), β = 0.2 per iteration, each move
// capped at 0.1 Δx. The sum runs over every neighbour: the moving particles, the bodies' and
// walls' ghosts and the fluid beyond the band, all three held fixed, so the packed particles
// settle against the body-fitted ghost layers (bodies.hpp) and blend into the lattice outside.
// The disorder figure (diagnostics.hpp: h |Σ_j ∇_i W_ij V_j|, mean over the moving particles)
// is reported before and after, in summary.json `packing`. The fluid keeps its initial velocity
// and density. (On a restart the packing runs again and its result is replaced by the
// checkpoint's particles.)
#pragma once

#include <cstdint>

#include "sph/bodies.hpp"
#include "sph/module.hpp"

namespace sph {

struct PackingReport {
  std::int64_t iterations = 0;
  std::size_t particles = 0;  // moved
  double band = 0.0;
  double disorder_before = 0.0;
  double disorder_after = 0.0;
  double wall_s = 0.0;
};

// Packs the fluid particles of `particles` (ghosts included, as assembled) around `bodies`.
PackingReport pack_particles(Particles& particles, const Scene& scene, const Physics& physics,
                             const Bodies& bodies, const PackingSpec& spec);

class Packing final : public Module {
 public:
  Packing(const Scene& scene, const Bodies& bodies);
  std::string_view name() const override { return "packing"; }
  void initialise(Particles& particles, const Scene& scene, const Physics& physics) override;
  void add_to_summary(nlohmann::json& summary) const override;
  const PackingReport& report() const { return report_; }

 private:
  const Bodies& bodies_;
  PackingSpec spec_;
  PackingReport report_;
};

}  // namespace sph
