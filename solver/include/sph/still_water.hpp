// The errors of a still-water run against its exact state (Scene::still_water;
// reference/hydrostatic.md), reported as module `still_water`, each output interval,
// in Sample::errors (diagnostics.csv columns error_*, summary.json "errors"):
//   bottom_pressure: |p_b - p(0)| / p(0), p_b the pressure interpolated on the floor at the
//     middle of the tank (probes.hpp: the MLS fit of the fluid, exact for a linear field), p(y)
//     the exact state of the weakly compressible fluid (scene.hpp), p(0) the weight of the water
//     per unit width of floor;
//   pressure_profile: the root mean square over the fluid particles of (p_i - p(y_i)) / p(0),
//     which is small only if the profile is the hydrostatic one;
//   bottom_pressure_max: the largest bottom_pressure of the samples so far (the whole run: it
//     starts from the exact state, so there is no transient to leave out).
#pragma once

#include "sph/module.hpp"

namespace sph {

class StillWaterErrors final : public Module {
 public:
  explicit StillWaterErrors(const StillWater& exact) : exact_(exact) {}
  std::string_view name() const override { return "still_water"; }
  void add_to_sample(const StageContext& ctx, Sample& sample) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

 private:
  StillWater exact_;
  double bottom_pressure_max_ = 0.0;
};

}  // namespace sph
