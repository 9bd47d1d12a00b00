#include "sph/wall_repulsion.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/scene.hpp"
#include "sph/stage_fields.hpp"

namespace sph {
namespace {

// The spring's reach r0 in units of the particle's Δx.
constexpr double kReach = 0.25;

}  // namespace

WallRepulsion::WallRepulsion(const Scene& scene) : r0_(kReach * scene.dx) {
  const double h_finest = scene.h / static_cast<double>(1 << scene.finest_level);
  const double omega = scene.c0 / (scene.input.scheme.cfl * h_finest);
  stiffness_ = omega * omega;
  for (auto& sides : wall_) sides.fill(std::numeric_limits<double>::quiet_NaN());
  for (const WallSpec& w : scene.input.walls) {
    wall_[static_cast<std::size_t>(w.axis)][w.high ? 1 : 0] =
        w.high ? scene.domain.max[w.axis] : scene.domain.min[w.axis];
  }
}

void WallRepulsion::after_rates(StageContext& ctx) {
  const Particles& p = ctx.particles;
  StageFields& f = ctx.fields;
  const RowSet rows = ctx.computed;
#pragma omp parallel for schedule(static)
  for (std::size_t k = 0; k < rows.count; ++k) {
    const std::size_t i = rows[k];
    if (p.kind[i] != Kind::kFluid) continue;
    const double r0 = r0_ / static_cast<double>(1 << p.level[i]);
    for (std::size_t d = 0; d < kDim; ++d) {
      const double x = p.r[d][i];
      // Low side: the normal into the fluid is +e_d; high side: -e_d.
      // k (r0 - d), with d >= 0: a particle already through the wall is put back at the step's
      // end (ghost_boundary.hpp).
      const double low = x - wall_[d][0], high = wall_[d][1] - x;
      if (low < r0) f.du[d][i] += stiffness_ * (r0 - std::max(low, 0.0));
      if (high < r0) f.du[d][i] -= stiffness_ * (r0 - std::max(high, 0.0));
    }
  }
}

void WallRepulsion::add_diagnostics(const StageContext& ctx,
                                    std::vector<std::pair<std::string, double>>& out) {
  const Particles& p = ctx.particles;
  std::int64_t close = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ctx.rows; ++i) {
    if (p.kind[i] != Kind::kFluid) continue;
    const double dx_i = r0_ / (kReach * static_cast<double>(1 << p.level[i]));
    for (std::size_t d = 0; d < kDim; ++d) {
      for (int side = 0; side < 2; ++side) {
        const double gap = side == 0 ? p.r[d][i] - wall_[d][0] : wall_[d][1] - p.r[d][i];
        if (!(gap < std::numeric_limits<double>::infinity())) continue;  // NaN: no wall there
        nearest = std::min(nearest, gap / dx_i);
        close += gap < kReach * dx_i ? 1 : 0;
      }
    }
  }
  closest_ = close;
  min_distance_ = std::min(min_distance_, nearest);
  out.emplace_back("wall_repelled", static_cast<double>(close));
  out.emplace_back("wall_min_distance", nearest);
}

void WallRepulsion::add_to_summary(nlohmann::json& summary) const {
  summary["wall_repulsion"] = {
      {"stiffness", stiffness_}, {"r0_over_dx", kReach}, {"repelled_at_last_sample", closest_}};
  // The smallest distance of a fluid particle from a wall at any sample, in its Δx.
  if (std::isfinite(min_distance_)) {
    summary["wall_repulsion"]["min_distance_over_dx"] = min_distance_;
  }
}

}  // namespace sph
