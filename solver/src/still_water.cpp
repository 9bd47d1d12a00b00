#include "sph/still_water.hpp"

#include <algorithm>
#include <cmath>

#include "sph/archive.hpp"
#include "sph/probes.hpp"

namespace sph {

void StillWaterErrors::add_to_sample(const StageContext& ctx, Sample& sample) {
  const double scale = exact_.pressure(exact_.floor);  // ρ0 g H (1 + g H / (2 c0²)) (scene.hpp)
  const Vec bottom(0.5 * (exact_.x_min + exact_.x_max), exact_.floor);
  const double pb = interpolate_pressure(ctx.particles, ctx.neighbours, ctx.physics, bottom);
  const double error = std::abs(pb - scale) / scale;
  bottom_pressure_max_ = std::max(bottom_pressure_max_, error);
  sample.errors["bottom_pressure"] = error;
  sample.errors["bottom_pressure_max"] = bottom_pressure_max_;

  const Particles& p = ctx.particles;
  double sum = 0.0;
  std::size_t n = 0;
#pragma omp parallel for schedule(static) reduction(+ : sum, n)
  for (std::size_t i = 0; i < ctx.rows; ++i) {
    if (p.kind[i] != Kind::kFluid) continue;
    const double e = (ctx.physics.pressure(p.rho[i]) - exact_.pressure(p.r[1][i])) / scale;
    sum += e * e;
    ++n;
  }
  sample.errors["pressure_profile"] = n > 0 ? std::sqrt(sum / static_cast<double>(n)) : 0.0;
}

void StillWaterErrors::save(Archive& a) const {
  a.put("bottom_pressure_max", bottom_pressure_max_);
}

void StillWaterErrors::load(const Archive& a) {
  // Checkpoints written before the module saved anything lack it.
  if (a.has("bottom_pressure_max")) bottom_pressure_max_ = a.scalar("bottom_pressure_max");
}

}  // namespace sph
