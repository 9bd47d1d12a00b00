#include "sph/sponge.hpp"

#include <algorithm>
#include <cmath>

#include "sph/open_boundary.hpp"

namespace sph {

Sponge::Sponge(const Scene& scene)
    : width_(scene.input.sponge.value().width),
      sigma_max_(scene.input.sponge->strength > 0 ? scene.input.sponge->strength
                                                  : 9.0 * scene.c0 / width_),
      c0_(scene.c0),
      rho_far_(scene.input.fluid.rho0 +
               scene.input.initial.background_pressure / (scene.c0 * scene.c0)),
      inflow_(scene.input.inflow.has_value()) {
  if (inflow_) inflow_spec_ = *scene.input.inflow;
  for (const WallSpec& s : scene.input.sponge->sides) {
    const auto a = static_cast<std::size_t>(s.axis);
    sides_.push_back(s.high ? Side{s.axis, scene.domain.max[a] - width_, 1.0}
                            : Side{s.axis, scene.domain.min[a] + width_, -1.0});
  }
}

double Sponge::strength(double x, double y) const {
  double xi = 0.0;
  for (const Side& s : sides_) {
    const double d = s.sign * ((s.axis == 0 ? x : y) - s.inner);
    xi = std::max(xi, d / width_);
  }
  xi = std::min(xi, 1.0);
  return sigma_max_ * xi * xi;
}

void Sponge::after_rates(StageContext& ctx) {
  static_assert(kDim == 2, "the pass is written out for 2D");
  const Particles& p = ctx.particles;
  StageFields& f = ctx.fields;
  const Vec u_far = inflow_ ? inflow_velocity(inflow_spec_, ctx.t) : Vec::Zero();
  const double* __restrict x = p.r[0].data();
  const double* __restrict y = p.r[1].data();
  const double* __restrict u = p.u[0].data();
  const double* __restrict v = p.u[1].data();
  const double* __restrict rho = p.rho.data();
  const Kind* __restrict kind = p.kind.data();
  double* __restrict drho = f.drho.data();
  double* __restrict ax = f.du[0].data();
  double* __restrict ay = f.du[1].data();
  const RowSet rows = ctx.computed;
#pragma omp parallel for schedule(static)
  for (std::size_t r = 0; r < rows.count; ++r) {
    const std::size_t i = rows[r];
    if (kind[i] != Kind::kFluid) continue;
    const double s = strength(x[i], y[i]);
    if (s == 0.0) continue;
    drho[i] -= s * (rho[i] - rho_far_);
    ax[i] -= s * (u[i] - u_far[0]);
    ay[i] -= s * (v[i] - u_far[1]);
  }
}

double Sponge::max_time_step(const StageContext&) const {
  return 1.0 / sigma_max_;
}

void Sponge::add_to_summary(nlohmann::json& summary) const {
  nlohmann::json sides = nlohmann::json::array();
  for (const Side& s : sides_) {
    sides.push_back(s.axis == 0 ? (s.sign > 0 ? "right" : "left")
                                : (s.sign > 0 ? "top" : "bottom"));
  }
  summary["sponge"] = {{"sides", sides},
                       {"width", width_},
                       {"strength", sigma_max_},
                       // a plane wave's amplitude after crossing the layer there and back
                       {"round_trip_factor", std::exp(-2.0 * sigma_max_ * width_ / (3.0 * c0_))},
                       {"rho_far", rho_far_},
                       {"max_time_step", 1.0 / sigma_max_}};
}

}  // namespace sph
