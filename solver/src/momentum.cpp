#include "sph/momentum.hpp"

#include <cmath>
#include <type_traits>

#include "sph/continuity.hpp"
#include "sph/hot_loop.hpp"
#include "sph/pair_view.hpp"

namespace sph {
namespace {

// kSeparateViscous: the viscous term reads fields.u_viscous instead of the particle velocity
// (no-slip ghosts). A template parameter so that scenes without it pay no extra loads.
template <bool kSeparateViscous, class Pairs>
[[gnu::always_inline]] inline std::uint64_t rates_rows(const Particles& particles,
                                                       const Pairs& pairs, const Physics& physics,
                                                       const RowSet& rows, std::size_t lo,
                                                       std::size_t hi, StageFields& fields) {
  static_assert(kDim == 2, "the pass is written out for 2D");
  const double* __restrict u = particles.u[0].data();
  const double* __restrict v = particles.u[1].data();
  const double* __restrict uv = kSeparateViscous ? fields.u_viscous[0].data() : u;
  const double* __restrict vv = kSeparateViscous ? fields.u_viscous[1].data() : v;
  const double* __restrict rho = particles.rho.data();
  const Kind* __restrict kind = particles.kind.data();
  const std::uint8_t* __restrict flags = particles.flags.data();
  const double* __restrict p = fields.p.data();
  const double* __restrict vol = fields.vol.data();
  const double* __restrict gxr = fields.grad_rho[0].data();
  const double* __restrict gyr = fields.grad_rho[1].data();
  // δ h c0 D_i with the factor 2 of D_i, for h_0; a pair of finer levels scales it by h_ij/h_0.
  const double diffusion = 2.0 * physics.delta * physics.kernel.h * physics.c0;
  const double kmu = Physics::kViscousK * physics.mu;
  const bool morris = physics.morris;
  const double fx = physics.body_force[0], fy = physics.body_force[1];

  std::uint64_t total = 0;
  for (std::size_t k = lo; k < hi; ++k) {
    const std::size_t i = rows[k];
    if (kind[i] != Kind::kFluid) {
      fields.drho[i] = 0.0;
      fields.du[0][i] = 0.0;
      fields.du[1][i] = 0.0;
      fields.pairs[i] = 0;
      continue;
    }
    const double ui = u[i], vi = v[i], rhoi = rho[i], pi = p[i];
    const double gxi = gxr[i], gyi = gyr[i];
    const double uvi = kSeparateViscous ? uv[i] : ui;
    const double vvi = kSeparateViscous ? vv[i] : vi;
    const double s = tic_sign(physics.tic, pi, flags[i]);
    double div = 0, dif = 0, apx = 0, apy = 0, avx = 0, avy = 0;
    std::uint32_t count = 0;
    pairs.for_each(i, [&](const Pair& q) {
      const std::uint32_t j = q.j;
      ++count;
      const double vj = vol[j];
      const double wx = -q.f * vj * q.dx;  // ∇_i W_ij V_j
      const double wy = -q.f * vj * q.dy;
      // Continuity: velocity divergence and density diffusion.
      div += (u[j] - ui) * wx + (v[j] - vi) * wy;
      dif += diffusion_pair(rhoi, rho[j], gxi, gyi, gxr[j], gyr[j], q.dx, q.dy, q.f) * vj * q.h_rel;
      // Pressure with the TIC switch, paper eq. (4).
      const double fp = p[j] + s * pi;
      apx += fp * wx;
      apy += fp * wy;
      // The viscous term (Monaghan–Gingold unless the scheme says Morris).
      add_viscous_pair(morris, uv[j] - uvi, vv[j] - vvi, q.dx, q.dy, q.r2, wx, wy, q.f * vj, avx,
                       avy);
    });
    if constexpr (!Pairs::kUniform) {
      if (fields.mixed[i]) div = fields.div_renormalised[i];  // at a level interface
    }
    const double inv_rho = 1.0 / rhoi;
    fields.drho[i] = -rhoi * div + diffusion * dif;
    fields.du[0][i] = fx + inv_rho * (kmu * avx - apx);
    fields.du[1][i] = fy + inv_rho * (kmu * avy - apy);
    fields.pairs[i] = count;
    total += count;
  }
  return total;
}

// The loops, multi-versioned (hot_loop.hpp), for each smoothing.
using UniformPairs = PairView<UniformSmoothing>;
SPH_HOT_LOOP std::uint64_t uniform_rates(const Particles& particles, const UniformPairs& pairs,
                                         const Physics& physics, const RowSet& rows, std::size_t lo,
                                         std::size_t hi, StageFields& fields) {
  return rates_rows<false>(particles, pairs, physics, rows, lo, hi, fields);
}
SPH_HOT_LOOP std::uint64_t uniform_rates_separate(const Particles& particles,
                                                  const UniformPairs& pairs, const Physics& physics,
                                                  const RowSet& rows, std::size_t lo,
                                                  std::size_t hi, StageFields& fields) {
  return rates_rows<true>(particles, pairs, physics, rows, lo, hi, fields);
}
using LevelPairs = PairView<LevelSmoothing>;
SPH_HOT_LOOP std::uint64_t level_rates(const Particles& particles, const LevelPairs& pairs,
                                       const Physics& physics, const RowSet& rows, std::size_t lo,
                                       std::size_t hi, StageFields& fields) {
  return rates_rows<false>(particles, pairs, physics, rows, lo, hi, fields);
}
SPH_HOT_LOOP std::uint64_t level_rates_separate(const Particles& particles, const LevelPairs& pairs,
                                                const Physics& physics, const RowSet& rows,
                                                std::size_t lo, std::size_t hi,
                                                StageFields& fields) {
  return rates_rows<true>(particles, pairs, physics, rows, lo, hi, fields);
}

template <class Pairs>
std::uint64_t rows_of(const Particles& particles, const Pairs& pairs, const Physics& physics,
                      const RowSet& rows, std::size_t lo, std::size_t hi, StageFields& fields) {
  const bool separate = fields.separate_viscous_velocity;
  if constexpr (std::is_same_v<Pairs, UniformPairs>) {
    return separate ? uniform_rates_separate(particles, pairs, physics, rows, lo, hi, fields)
                    : uniform_rates(particles, pairs, physics, rows, lo, hi, fields);
  } else {
    return separate ? level_rates_separate(particles, pairs, physics, rows, lo, hi, fields)
                    : level_rates(particles, pairs, physics, rows, lo, hi, fields);
  }
}

}  // namespace

std::uint64_t compute_rates(const Particles& particles, const NeighbourSearch& neighbours,
                            const Physics& physics, RowSet rows, StageFields& fields) {
  return with_pair_view(particles, neighbours, physics, [&](const auto& pairs) {
    return parallel_rows(rows.count, [&](std::size_t lo, std::size_t hi) {
      return rows_of(particles, pairs, physics, rows, lo, hi, fields);
    });
  });
}

}  // namespace sph
