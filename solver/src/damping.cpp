#include "sph/damping.hpp"

#include <algorithm>
#include <cmath>

#include "sph/pair_view.hpp"
#include "sph/ramp.hpp"

namespace sph {

Damping::Damping(const Scene& scene)
    : x_start_(scene.domain.max[0] - scene.input.damping.value().width),
      width_(scene.input.damping->width),
      nu_(scene.input.fluid.nu),
      reynolds_(scene.input.damping->reynolds),
      h_(scene.h) {
  nu_zone_ =
      std::max(nu_, scene.input.reference.velocity * scene.input.reference.length / reynolds_);
}

double Damping::extra_viscosity(double x) const {
  return (nu_zone_ - nu_) * Envelope::rise((x - x_start_) / width_);
}

void Damping::after_rates(StageContext& ctx) {
  static_assert(kDim == 2, "the pass is written out for 2D");
  const Particles& p = ctx.particles;
  StageFields& f = ctx.fields;
  const bool separate = f.separate_viscous_velocity;
  const double* __restrict x = p.r[0].data();
  const double* __restrict u = separate ? f.u_viscous[0].data() : p.u[0].data();
  const double* __restrict v = separate ? f.u_viscous[1].data() : p.u[1].data();
  const double* __restrict rho = p.rho.data();
  const double* __restrict vol = f.vol.data();
  const Kind* __restrict kind = p.kind.data();
  // K ρ0 / 2: the pair's extra μ is ρ0 (ν_e,i + ν_e,j)/2.
  const double k = 0.5 * Physics::kViscousK * ctx.physics.rho0;
  const double reach = x_start_ - ctx.physics.kernel.support;
  // ν(x) - ν of every particle (ghosts included), once per stage.
  const std::size_t n = p.size();
  nu_extra_.resize(n);
  double* __restrict nue = nu_extra_.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) nue[i] = x[i] > x_start_ ? extra_viscosity(x[i]) : 0.0;
  double* __restrict ax = f.du[0].data();
  double* __restrict ay = f.du[1].data();
  const RowSet rows = ctx.computed;
  with_pair_view(p, ctx.neighbours, ctx.physics, [&](const auto& pairs) {
#pragma omp parallel for schedule(static)
    for (std::size_t r = 0; r < rows.count; ++r) {
      const std::size_t i = rows[r];
      if (kind[i] != Kind::kFluid || x[i] < reach) continue;
      const double ui = u[i], vi = v[i];
      const double nui = nue[i];
      double avx = 0, avy = 0;
      pairs.for_each(i, [&](const Pair& q) {
        const std::uint32_t j = q.j;
        const double nu_pair = nui + nue[j];
        if (nu_pair <= 0.0) return;
        const double fv = q.f * vol[j];
        const double wx = -fv * q.dx;  // ∇_i W_ij V_j
        const double wy = -fv * q.dy;
        const double pij = nu_pair * viscous_pair(u[j] - ui, v[j] - vi, q.dx, q.dy, q.r2);
        avx += pij * wx;
        avy += pij * wy;
      });
      ax[i] += k * avx / rho[i];
      ay[i] += k * avy / rho[i];
    }
  });
}

double Damping::max_time_step(const StageContext&) const {
  return 0.125 * h_ * h_ / nu_zone_;
}

void Damping::add_to_summary(nlohmann::json& summary) const {
  summary["damping"] = {{"x_start", x_start_},
                        {"max_time_step", 0.125 * h_ * h_ / nu_zone_},
                        {"width", width_},
                        {"nu", nu_zone_},
                        {"reynolds", reynolds_}};
}

}  // namespace sph
