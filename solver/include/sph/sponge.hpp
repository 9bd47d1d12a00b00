// Sponge layers that absorb sound at the walls and the inlet (Israeli & Orszag 1981, J. Comput.
// Phys. 41:115; the review of Colonius 2004, Annu. Rev. Fluid Mech. 36:315), reported as module
// `sponge`. A weakly compressible start sends sound out from every body (c0 = 10 U); a wall or
// an inflow with its velocity imposed sends it back, and it returns to the body after
// 2 d / c0 (7.5 D away: 1.5 D/U, which swamps an impulsive start's drag from t U/R = 3). In a
// layer of width w along each lined side, at depth ξ w into it (ξ in [0, 1]), the density and
// the velocity of the fluid relax towards the far field at the rate σ(ξ) = σ_max ξ²:
//   dρ/dt += -σ (ρ - ρ_far),   du/dt += -σ (u - u_far),
// ρ_far = ρ(initial.background_pressure), u_far the inflow's U(t) in an open channel and rest
// in a closed tank. Both characteristics p' ± ρ0 c0 u' of a plane wave then decay at the same
// rate and stay uncoupled, so that the layer does not reflect a wave running into it along its
// normal (a wave at an angle is only partly absorbed), and crossing it there and back scales a
// wave by exp(-2 ∫σ dx / c0) = exp(-2 σ_max w / (3 c0)): e^-6 with the default
// σ_max = 9 c0 / w. The layer is the far field of an unbounded flow: it holds the flow near
// (ρ_far, u_far) there, so keep it away from the body (several L) and out of the wake.
// An explicit relaxation needs σ_max Δt below about 2.8 for RK4; the module asks Δt <= 1/σ_max.
#pragma once

#include <vector>

#include "sph/module.hpp"

namespace sph {

class Sponge final : public Module {
 public:
  explicit Sponge(const Scene& scene);

  std::string_view name() const override { return "sponge"; }
  void after_rates(StageContext& ctx) override;
  double max_time_step(const StageContext& ctx) const override;
  void add_to_summary(nlohmann::json& summary) const override;

  // σ at point x: the largest over the lined sides (a corner takes the deeper layer's).
  double strength(double x, double y) const;

 private:
  struct Side {
    int axis;
    double inner;  // the coordinate where the layer starts
    double sign;   // +1: the layer lies above `inner` (a max side), -1: below
  };
  std::vector<Side> sides_;
  double width_, sigma_max_, c0_;
  double rho_far_;
  bool inflow_ = false;
  InflowSpec inflow_spec_;
};

}  // namespace sph
