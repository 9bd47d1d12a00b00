// The damping zone before the outflow (seed paper §III; NUMERICS.md "Boundaries"), reported as
// module `damping`. Over the layer x_d <= x <= x_out of width w (damping.width, 5 L by default)
// the kinematic viscosity grows smoothly from the fluid's ν to ν_d = U L / Re_d
// (damping.reynolds, 10 by default, so that the local Reynolds number falls into [1, 10]):
//   ν(x) = ν + (ν_d - ν) r((x - x_d)/w),
// r the smooth ramp of ramp.hpp, so that the vortices shed by a body are diffused before they
// reach the outflow, whose extrapolated velocity could not carry them out cleanly. The extra
// viscosity μ_e(x) = ρ0 (ν(x) - ν) enters the Monaghan–Gingold term of the momentum equation
// (paper eq. 2) as an extra acceleration with the pair value (μ_e,i + μ_e,j)/2, which keeps the
// pair forces equal and opposite:
//   du_i/dt += (K / ρ_i) Σ_j ½ (μ_e,i + μ_e,j) π_ij ∇_i W_ij V_j,   π_ij = u_ji·r_ji / |r_ji|²,
// a gather over the fluid particles within a kernel support of the zone, after the rates.
// Explicit viscosity needs Δt <= 0.125 h² / ν_d (time_step.hpp): the module passes that limit to
// the step (Module::max_time_step).
#pragma once

#include "sph/module.hpp"

namespace sph {

class Damping final : public Module {
 public:
  explicit Damping(const Scene& scene);

  std::string_view name() const override { return "damping"; }
  void after_rates(StageContext& ctx) override;
  double max_time_step(const StageContext& ctx) const override;
  void add_to_summary(nlohmann::json& summary) const override;

  // The extra kinematic viscosity ν(x) - ν at abscissa x.
  double extra_viscosity(double x) const;

 private:
  double x_start_, width_;
  std::vector<double> nu_extra_;  // scratch of one stage: ν(x) - ν of each particle
  double nu_, nu_zone_;
  double reynolds_;
  double h_;
};

}  // namespace sph
