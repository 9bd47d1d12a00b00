#include "sph/wall_repulsion.hpp"

#include <omp.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/archive.hpp"
#include "sph/bodies.hpp"
#include "sph/body_geometry.hpp"
#include "sph/kernel.hpp"
#include "sph/scene.hpp"
#include "sph/stage_fields.hpp"

namespace sph {

BodySpringPlace::BodySpringPlace(const Scene& scene)
    : thin_only(scene.input.scheme.body_repulsion_thin_only),
      support(WendlandC2(scene.h).support),
      dx(scene.dx) {}

bool BodySpringPlace::acts_at(const BodyGeometry& body, const SurfacePoint& w, int level) const {
  if (!thin_only) return true;
  const double scale = 1.0 / static_cast<double>(1 << level);
  return body.thinner_than(w, 2.0 * support * scale, 0.5 * dx * scale);
}

WallRepulsion::WallRepulsion(const Scene& scene, const Bodies* bodies)
    : r0_(kRepulsionReach * scene.dx),
      bodies_(bodies),
      place_(scene),
      force_scale_(0.5 * scene.input.fluid.rho0 * scene.input.reference.velocity *
                   scene.input.reference.velocity * scene.input.reference.length) {
  const double h_finest = scene.h / static_cast<double>(1 << scene.finest_level);
  const double omega = scene.c0 / (scene.input.scheme.cfl * h_finest);
  stiffness_ = omega * omega;
  // Multi-rate, level k steps 2^(finest - k) times the finest Δt: its spring is as much softer
  // in ω, so that ω Δt_k stays 1 (a level-0 particle of the NACA's far walls had ω Δt_0 = 8).
  const bool multirate = multirate_of(scene);
  for (int k = 0; k <= scene.finest_level; ++k) {
    const double slower = multirate ? static_cast<double>(1 << (scene.finest_level - k)) : 1.0;
    level_stiffness_[static_cast<std::size_t>(k)] = stiffness_ / (slower * slower);
  }
  for (auto& sides : wall_) sides.fill(std::numeric_limits<double>::quiet_NaN());
  has_walls_ = !scene.input.walls.empty() && scene.input.scheme.wall_repulsion;
  if (!has_walls_) return;  // the bodies' spring alone (scheme.body_repulsion)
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
    const double stiffness = level_stiffness_[p.level[i]];
    for (std::size_t d = 0; d < kDim; ++d) {
      const double x = p.r[d][i];
      // Low side: the normal into the fluid is +e_d; high side: -e_d.
      // k (r0 - d), with d >= 0: a particle already through the wall is put back at the step's
      // end (ghost_boundary.hpp).
      const double low = x - wall_[d][0], high = wall_[d][1] - x;
      if (low < r0) f.du[d][i] += stiffness * (r0 - std::max(low, 0.0));
      if (high < r0) f.du[d][i] -= stiffness * (r0 - std::max(high, 0.0));
    }
    if (!bodies_) continue;
    const Vec x = p.position(i);
    for (std::size_t b = 0; b < bodies_->count(); ++b) {
      const Vec a = body_acceleration(bodies_->geometry(b), x, p.level[i]);
      for (std::size_t d = 0; d < kDim; ++d) f.du[d][i] += a[static_cast<int>(d)];
    }
  }
}

Vec WallRepulsion::body_acceleration(const BodyGeometry& body, const Vec& x, int level) const {
  if (!body.near_box(x, r0_ / static_cast<double>(1 << level))) return Vec::Zero();
  return body_spring(body, x, body.signed_distance(x), level);
}

Vec WallRepulsion::body_spring(const BodyGeometry& body, const Vec& x, double gap,
                               int level) const {
  const double r0 = r0_ / static_cast<double>(1 << level);
  if (gap >= r0) return Vec::Zero();
  const SurfacePoint w = body.nearest(x);
  if (!place_.acts_at(body, w, level)) return Vec::Zero();
  return level_stiffness_[static_cast<std::size_t>(level)] * (r0 - std::max(gap, 0.0)) * w.normal;
}

void WallRepulsion::add_diagnostics(const StageContext& ctx,
                                    std::vector<std::pair<std::string, double>>& out) {
  const Particles& p = ctx.particles;
  if (has_walls_) add_wall_diagnostics(p, ctx.rows, out);
  if (bodies_ && bodies_->count() > 0) add_body_diagnostics(p, ctx.rows, out);
}

void WallRepulsion::add_wall_diagnostics(const Particles& p, std::size_t rows,
                                         std::vector<std::pair<std::string, double>>& out) {
  std::int64_t close = 0;
  double nearest = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < rows; ++i) {
    if (p.kind[i] != Kind::kFluid) continue;
    const double dx_i = r0_ / (kRepulsionReach * static_cast<double>(1 << p.level[i]));
    for (std::size_t d = 0; d < kDim; ++d) {
      for (int side = 0; side < 2; ++side) {
        const double gap = side == 0 ? p.r[d][i] - wall_[d][0] : wall_[d][1] - p.r[d][i];
        if (!(gap < std::numeric_limits<double>::infinity())) continue;  // NaN: no wall there
        nearest = std::min(nearest, gap / dx_i);
        close += gap < kRepulsionReach * dx_i ? 1 : 0;
      }
    }
  }
  closest_ = close;
  min_distance_ = std::min(min_distance_, nearest);
  out.emplace_back("wall_repelled", static_cast<double>(close));
  out.emplace_back("wall_min_distance", nearest);
}

// As for the walls, and the springs' total force on the bodies.
void WallRepulsion::add_body_diagnostics(const Particles& p, std::size_t rows,
                                         std::vector<std::pair<std::string, double>>& out) {
  std::int64_t body_close = 0;
  double body_nearest = std::numeric_limits<double>::infinity();
  Vec force = Vec::Zero();
  for (std::size_t i = 0; i < rows; ++i) {
    if (p.kind[i] != Kind::kFluid) continue;
    const double dx_i = r0_ / (kRepulsionReach * static_cast<double>(1 << p.level[i]));
    const Vec x = p.position(i);
    for (std::size_t b = 0; b < bodies_->count(); ++b) {
      const BodyGeometry& body = bodies_->geometry(b);
      if (!body.near_box(x, dx_i)) continue;
      const double gap = body.signed_distance(x);
      body_nearest = std::min(body_nearest, gap / dx_i);
      if (gap >= kRepulsionReach * dx_i) continue;
      ++body_close;
      force += p.m[i] * body_spring(body, x, gap, p.level[i]);
    }
  }
  body_closest_ = body_close;
  body_min_distance_ = std::min(body_min_distance_, body_nearest);
  const double cf = force.norm() / force_scale_;
  body_cf_max_ = std::max(body_cf_max_, cf);
  out.emplace_back("body_repelled", static_cast<double>(body_close));
  out.emplace_back("body_min_distance", body_nearest);
  out.emplace_back("body_repulsion_cf", cf);
}

void WallRepulsion::add_to_summary(nlohmann::json& summary) const {
  summary["wall_repulsion"] = {{"stiffness", stiffness_}, {"r0_over_dx", kRepulsionReach}};
  if (has_walls_) summary["wall_repulsion"]["repelled_at_last_sample"] = closest_;
  // The smallest distance of a fluid particle from a wall at any sample, in its Δx.
  if (std::isfinite(min_distance_)) {
    summary["wall_repulsion"]["min_distance_over_dx"] = min_distance_;
  }
  if (bodies_ && bodies_->count() > 0) {
    // Likewise for the bodies' surfaces (within one Δx of them; infinite: none came so near),
    // and the largest force of the springs on the bodies in coefficient units.
    auto& b = summary["wall_repulsion"]["bodies"];
    b["repelled_at_last_sample"] = body_closest_;
    if (std::isfinite(body_min_distance_)) b["min_distance_over_dx"] = body_min_distance_;
    b["force_cf_max"] = body_cf_max_;
  }
}

void WallRepulsion::save(Archive& a) const {
  a.put("min_distance", min_distance_);
  a.put("body_min_distance", body_min_distance_);
  a.put("body_cf_max", body_cf_max_);
}

void WallRepulsion::load(const Archive& a) {
  // Checkpoints written before this module saved anything lack these.
  if (a.has("min_distance")) min_distance_ = a.scalar("min_distance");
  if (a.has("body_min_distance")) body_min_distance_ = a.scalar("body_min_distance");
  if (a.has("body_cf_max")) body_cf_max_ = a.scalar("body_cf_max");
}

}  // namespace sph
