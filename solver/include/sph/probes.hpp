// Probes (the case's `probes`), reported as module `probes`: named values computed each output
// interval, written to DIR/probes.csv (header `t,<names>`, in the case's order; restart-aware)
// and given to the observer in Sample::probes.
//   pressure: p at a point, from a first-order MLS fit of the fluid particles around it (exact
//     for a linear field, so it extrapolates to a wall from the fluid side), Shepard's
//     zeroth-order fit where the MLS one is ill-posed, 0 where no fluid is near (dry);
//   front: the largest x reached by the fluid within `layer` above the floor (domain.min.y):
//     the largest particle abscissa plus Δx/2, the half-cell each particle stands for, so a
//     column of width a at rest reads a;
//   height: the free-surface height above the floor at an abscissa: the highest particle
//     within Δx of that x, plus Δx/2; 0 where the floor is dry.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "sph/csv_file.hpp"
#include "sph/module.hpp"

namespace sph {

// The pressure interpolated at x from the fluid particles (needs a valid neighbour list), with
// the coarsest level's kernel, or with `kernel` (that of the level x lies in, in a refined run).
double interpolate_pressure(const Particles& particles, const NeighbourSearch& neighbours,
                            const Physics& physics, const Vec& x);
double interpolate_pressure(const Particles& particles, const NeighbourSearch& neighbours,
                            const Physics& physics, const WendlandC2& kernel, const Vec& x);

class Probes final : public Module {
 public:
  // out_dir: where probes.csv goes; empty: nowhere.
  Probes(const Scene& scene, std::filesystem::path out_dir);
  ~Probes() override;
  std::string_view name() const override { return "probes"; }
  void add_to_sample(const StageContext& ctx, Sample& sample) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

  // The values of the probes now, in the case's order.
  std::vector<double> values(const StageContext& ctx) const;

 private:
  std::vector<ProbeSpec> probes_;
  double floor_;
  double dx_;
  std::filesystem::path out_dir_;
  std::unique_ptr<CsvFile> csv_;
  std::optional<double> resume_time_;
  double last_t_ = -1.0;
  bool wrote_ = false;
};

}  // namespace sph
