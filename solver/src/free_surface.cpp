#include "sph/free_surface.hpp"

#include <cmath>

#include "sph/pair_view.hpp"

namespace sph {
namespace {

constexpr std::uint8_t kBothFlags = flag::kFreeSurface | flag::kSurfaceRegion;

// The scan-region test of Marrone et al. (2010) for one pair: true when r_j (relative to r_i:
// dx, dy) lies in the umbrella-shaped region above r_i along n, i.e. covers i's surface.
inline bool covers(double dx, double dy, double nx, double ny, double h) {
  const double r2 = dx * dx + dy * dy;
  const double tx = dx - h * nx, ty = dy - h * ny;  // r_j - T
  if (r2 >= 2.0 * h * h) return tx * tx + ty * ty < h * h;
  return std::abs(nx * tx + ny * ty) + std::abs(-ny * tx + nx * ty) < h;
}

}  // namespace

std::size_t detect_free_surface(Particles& particles, const NeighbourSearch& neighbours,
                                const Physics& physics, std::size_t rows, StageFields& fields,
                                std::vector<std::uint8_t>& surface,
                                const FreeSurfaceParams& params) {
  static_assert(kDim == 2, "the pass is written out for 2D");
  const Kind* __restrict kind = particles.kind.data();
  std::uint8_t* __restrict flags = particles.flags.data();
  surface.assign(particles.size(), 0);
  std::uint8_t* __restrict surf = surface.data();
  double* __restrict nxo = fields.normal[0].data();
  double* __restrict nyo = fields.normal[1].data();
  const auto fluid = [kind](std::uint32_t j) { return kind[j] == Kind::kFluid; };

  std::size_t count = 0;
  with_pair_view(particles, neighbours, physics, [&](const auto& pairs) {
#pragma omp parallel for schedule(static) reduction(+ : count)
    for (std::size_t i = 0; i < rows; ++i) {
      if (kind[i] != Kind::kFluid) continue;
      const double h = pairs.kernel(i).h;
      // |ν| below this is no direction (a lone particle or a symmetric filament): h |ν| ~ 1 at
      // a flat surface, 0 inside.
      const double tiny = 1e-6 / h;
      const double lambda = fields.lambda[i];
      // ν_i = -L_i Σ_j ∇_i W_ij V_j (Marrone et al. 2010); L_i is the identity where B_i is
      // singular (continuity.hpp), which leaves the direction of the plain sum.
      const double sx = fields.grad_sum[0][i], sy = fields.grad_sum[1][i];
      const double vx = -(fields.lxx[i] * sx + fields.lxy[i] * sy);
      const double vy = -(fields.lxy[i] * sx + fields.lyy[i] * sy);
      const double len = std::sqrt(vx * vx + vy * vy);
      const double nx = len > tiny ? vx / len : 0.0;
      const double ny = len > tiny ? vy / len : 0.0;
      nxo[i] = nx;
      nyo[i] = ny;
      bool on_surface = lambda <= params.lambda_surface;
      if (!on_surface && lambda <= params.lambda_interior) {
        on_surface = true;  // unless some fluid neighbour covers the scan region
        if (len > tiny) {
          pairs.for_each_if(i, fluid, [&](const Pair& q) {
            if (covers(q.dx, q.dy, nx, ny, h)) on_surface = false;
            return on_surface;
          });
        }
      }
      surf[i] = on_surface ? 1 : 0;
      count += on_surface ? 1 : 0;
    }

    // S_F: the surface particles and their neighbours.
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < rows; ++i) {
      if (kind[i] != Kind::kFluid) continue;
      bool region = surf[i] != 0;
      if (!region) {
        pairs.for_each_if(
            i, [surf](std::uint32_t j) { return surf[j] != 0; },
            [&](const Pair&) {
              region = true;
              return false;
            });
      }
      const std::uint8_t bits =
          (surf[i] ? flag::kFreeSurface : 0) | (region ? flag::kSurfaceRegion : 0);
      flags[i] = static_cast<std::uint8_t>((flags[i] & ~kBothFlags) | bits);
      if (!region) {
        nxo[i] = 0.0;
        nyo[i] = 0.0;
      }
    }
  });
  return count;
}

void FreeSurface::after_renormalisation(StageContext& ctx) {
  count_ = detect_free_surface(ctx.particles, ctx.neighbours, ctx.physics, ctx.rows, ctx.fields,
                               surface_, params_);
}

void FreeSurface::add_diagnostics(const StageContext& ctx,
                                  std::vector<std::pair<std::string, double>>& out) {
  std::size_t n = 0;
  const auto& flags = ctx.particles.flags;
#pragma omp parallel for schedule(static) reduction(+ : n)
  for (std::size_t i = 0; i < ctx.rows; ++i) n += (flags[i] & flag::kFreeSurface) ? 1 : 0;
  count_ = n;
  out.emplace_back("free_surface_particles", static_cast<double>(n));
}

void FreeSurface::add_to_summary(nlohmann::json& summary) const {
  summary["diagnostics"]["free_surface_particles"] = count_;
}

std::vector<SnapshotField> FreeSurface::snapshot_fields(const StageContext& ctx) {
  const std::size_t n = ctx.particles.size();
  std::vector<SnapshotField> out = {{"normal_x", std::vector<double>(n, 0.0)},
                                    {"normal_y", std::vector<double>(n, 0.0)}};
  for (int d = 0; d < kDim; ++d) {
    const auto& src = ctx.fields.normal[static_cast<std::size_t>(d)];
    if (src.size() != n) continue;  // before the first stage
    for (std::size_t i = 0; i < ctx.rows; ++i) out[static_cast<std::size_t>(d)].values[i] = src[i];
  }
  return out;
}

}  // namespace sph
