// Multi-rate stepping of a refined run (simulation.hpp): level k steps at Δt_0 / 2^k.
#include <fmt/format.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>

#include "sph/simulation.hpp"

namespace sph {

namespace {

using Rows = std::vector<std::uint32_t>;

RowSet listed(const Rows& rows) {
  return RowSet(rows.data(), rows.size());
}

// Copies the rows' r, u and ρ out of the particles, or back.
void save_state(const Particles& p, const Rows& rows, std::array<std::vector<double>, kDim>& r,
                std::array<std::vector<double>, kDim>& u, std::vector<double>& rho) {
  const std::size_t n = rows.size();
  for (std::size_t d = 0; d < kDim; ++d) {
    r[d].resize(n);
    u[d].resize(n);
    for (std::size_t a = 0; a < n; ++a) {
      r[d][a] = p.r[d][rows[a]];
      u[d][a] = p.u[d][rows[a]];
    }
  }
  rho.resize(n);
  for (std::size_t a = 0; a < n; ++a) rho[a] = p.rho[rows[a]];
}

void restore_state(Particles& p, const Rows& rows, const std::array<std::vector<double>, kDim>& r,
                   const std::array<std::vector<double>, kDim>& u, const std::vector<double>& rho) {
  const std::size_t n = rows.size();
  for (std::size_t d = 0; d < kDim; ++d) {
    for (std::size_t a = 0; a < n; ++a) {
      p.r[d][rows[a]] = r[d][a];
      p.u[d][rows[a]] = u[d][a];
    }
  }
  for (std::size_t a = 0; a < n; ++a) p.rho[rows[a]] = rho[a];
}

}  // namespace

void Simulation::sort_rows_by_level(std::size_t n_rows) {
  levels_.resize(static_cast<std::size_t>(physics_.levels.count()));
  for (auto& l : levels_) {
    l.rows.clear();
    l.around_generation = ~std::uint64_t{0};  // the rows changed: find what surrounds them anew
  }
  const std::uint8_t* level = particles_.level.data();
  for (std::size_t i = 0; i < n_rows; ++i) {
    levels_[level[i]].rows.push_back(static_cast<std::uint32_t>(i));
  }
}

void Simulation::find_rows_around(int k, std::size_t n_rows) {
  LevelStep& l = levels_[static_cast<std::size_t>(k)];
  if (l.around_generation == neighbours_.generation()) return;
  ScopedTimer timer(times_, "neighbours");
  const std::uint32_t* off = neighbours_.offsets().data();
  const std::uint32_t* idx = neighbours_.indices().data();
  around_mark_.assign(n_rows, 0);
  std::uint8_t* mark = around_mark_.data();
  for (std::uint32_t i : l.rows) {
    mark[i] = 1;
    for (std::uint32_t q = off[i]; q < off[i + 1]; ++q) {
      if (idx[q] < n_rows) mark[idx[q]] = 1;
    }
  }
  l.around.clear();
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (mark[i]) l.around.push_back(static_cast<std::uint32_t>(i));
  }
  l.around_generation = neighbours_.generation();
}

double Simulation::choose_multirate_dt(std::size_t n_rows) {
  const int count = physics_.levels.count();
  // Each level's own limits (its h, its fastest particle); level k's step is Δt_0 / 2^k.
  std::array<double, LevelKernels::kMaxLevel + 1> u2{}, a2{};
  const Kind* kind = particles_.kind.data();
  const std::uint8_t* level = particles_.level.data();
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (kind[i] != Kind::kFluid) continue;
    const double uu =
        particles_.u[0][i] * particles_.u[0][i] + particles_.u[1][i] * particles_.u[1][i];
    const double aa = fields_.du[0][i] * fields_.du[0][i] + fields_.du[1][i] * fields_.du[1][i];
    u2[level[i]] = std::max(u2[level[i]], uu);
    a2[level[i]] = std::max(a2[level[i]], aa);
  }
  peak_speed_ = std::max(peak_speed_, std::sqrt(*std::max_element(u2.begin(), u2.end())));
  double dt = std::numeric_limits<double>::infinity();
  double amax = 0.0;
  for (int k = 0; k < count; ++k) {
    const auto kk = static_cast<std::size_t>(k);
    if (levels_[kk].rows.empty()) continue;
    const TimeStepLimits limits =
        time_step_limits(scene_.input.scheme.cfl, physics_.levels.of_level(k).h, physics_.c0,
                         std::sqrt(u2[kk]), scene_.input.fluid.nu, std::sqrt(a2[kk]));
    const double scale = static_cast<double>(1 << k);
    if (scale * limits.value() < dt) {
      dt = scale * limits.value();
      last_limits_ = {scale * limits.acoustic, scale * limits.viscous, scale * limits.acceleration};
    }
    amax = std::max(amax, std::sqrt(a2[kk]));
  }
  // A module's limit holds for every level: the coarsest step keeps it.
  if (!modules_.empty()) {
    const StageContext ctx = context(t_, 0);
    for (const auto& m : modules_) dt = std::min(dt, m->max_time_step(ctx));
  }
  if (!std::isfinite(dt) || dt <= 0) {
    throw SimulationError(fmt::format(
        "blow-up at t = {}, step {}: the time step is {} (max |a| = {})", t_, step_, dt, amax));
  }
  return std::min(dt, next_event_time() - t_);
}

void Simulation::interpolate_coarser(int k, double t) {
  ScopedTimer timer(times_, "integration");
  const Periodicity& per = neighbours_.periodicity();
  for (int c = 0; c < k; ++c) {
    const LevelStep& l = levels_[static_cast<std::size_t>(c)];
    // (A step past the end time has dt = 0: the level is at its end.)
    const double s = l.dt > 0 ? std::clamp((t - l.t0) / l.dt, 0.0, 1.0) : 1.0;
    const std::size_t n = l.rows.size();
    const std::uint32_t* rows = l.rows.data();
    for (int d = 0; d < kDim; ++d) {
      const auto dd = static_cast<std::size_t>(d);
      double* __restrict r = particles_.r[dd].data();
      double* __restrict u = particles_.u[dd].data();
      const bool periodic = per.periodic(d);
#pragma omp parallel for schedule(static)
      for (std::size_t a = 0; a < n; ++a) {
        // Across a periodic edge the two ends are one minimum image apart.
        const double x = l.r0[dd][a] + s * per.delta(d, l.r1[dd][a] - l.r0[dd][a]);
        r[rows[a]] = periodic ? per.wrap(d, x) : x;
        u[rows[a]] = l.u0[dd][a] + s * (l.u1[dd][a] - l.u0[dd][a]);
      }
    }
    double* __restrict rho = particles_.rho.data();
#pragma omp parallel for schedule(static)
    for (std::size_t a = 0; a < n; ++a) rho[rows[a]] = l.rho0[a] + s * (l.rho1[a] - l.rho0[a]);
  }
}

void Simulation::predict_finer(int k, double t) {
  ScopedTimer timer(times_, "integration");
  const LevelStep& l = levels_[static_cast<std::size_t>(k)];
  const double s = t - l.t0;
  const std::size_t n = l.finer.size();
  const std::uint32_t* rows = l.finer.data();
  const Periodicity& per = neighbours_.periodicity();
  for (int d = 0; d < kDim; ++d) {
    const auto dd = static_cast<std::size_t>(d);
    double* __restrict r = particles_.r[dd].data();
    double* __restrict u = particles_.u[dd].data();
    const double* __restrict a = fields_.du[dd].data();  // of each row's last stage
    const bool periodic = per.periodic(d);
#pragma omp parallel for schedule(static)
    for (std::size_t m = 0; m < n; ++m) {
      const std::size_t i = rows[m];
      const double x = l.r_finer[dd][m] + s * l.u_finer[dd][m];
      r[i] = periodic ? per.wrap(d, x) : x;
      u[i] = l.u_finer[dd][m] + s * a[i];
    }
  }
  double* __restrict rho = particles_.rho.data();
  const double* __restrict b = fields_.drho.data();
#pragma omp parallel for schedule(static)
  for (std::size_t m = 0; m < n; ++m) rho[rows[m]] = l.rho_finer[m] + s * b[rows[m]];
}

void Simulation::advance_level(int k, double t, double dt, bool first_rates_ready) {
  LevelStep& l = levels_[static_cast<std::size_t>(k)];
  const bool finest = k + 1 == static_cast<int>(levels_.size());
  const std::size_t n_rows = rows();
  find_rows_around(k, n_rows);
  {
    ScopedTimer timer(times_, "integration");
    l.rk4.begin(particles_, l.rows);
    l.t0 = t;
    l.dt = dt;
    if (!finest) {
      save_state(particles_, l.rows, l.r0, l.u0, l.rho0);
      // Only the finer rows this level's rows see: the others' positions do not enter its
      // stages, and moved ahead and back they would only call for builds.
      l.finer.clear();
      const std::uint8_t* level = particles_.level.data();
      for (std::uint32_t i : l.around) {
        if (level[i] > k) l.finer.push_back(i);
      }
      save_state(particles_, l.finer, l.r_finer, l.u_finer, l.rho_finer);
    }
  }
  for (int s = 0; s < RungeKutta4::kStages; ++s) {
    const double ts = t + RungeKutta4::stage_offset(s) * dt;
    if (s > 0 || !first_rates_ready) {
      interpolate_coarser(k, ts);
      if (!finest) predict_finer(k, ts);
      ensure_neighbours(/*keep_order=*/true);
      find_rows_around(k, n_rows);
      evaluate_rates(ts, s, listed(l.around), listed(l.rows), k);
    }
    ScopedTimer timer(times_, "integration");
    l.rk4.advance(s, dt, particles_, fields_);
  }
  particle_steps_ += static_cast<double>(l.rows.size());
  if (shifting_) {
    interpolate_coarser(k, t + dt);
    if (!finest) predict_finer(k, t + dt);
    ensure_neighbours(/*keep_order=*/true);
    ScopedTimer timer(times_, "shifting");
    shifting_->apply(particles_, neighbours_, physics_, listed(l.rows), fields_, dt, peak_speed_);
  }
  if (!finest) {  // the finer levels step from where they were
    ScopedTimer timer(times_, "integration");
    restore_state(particles_, l.finer, l.r_finer, l.u_finer, l.rho_finer);
  }
  wrap_periodic(listed(l.rows));
  if (!modules_.empty()) {  // a level's step ends (the forces integrate over the body's)
    StageContext ctx = context(t + dt, RungeKutta4::kStages - 1);
    ctx.computed = listed(l.rows);
    ctx.level = k;
    for (auto& m : modules_) {
      ScopedTimer timer(times_, m->name());
      m->after_level_step(ctx);
    }
  }
  if (finest) return;
  {
    ScopedTimer timer(times_, "integration");
    save_state(particles_, l.rows, l.r1, l.u1, l.rho1);
  }
  advance_level(k + 1, t, 0.5 * dt, first_rates_ready);
  advance_level(k + 1, t + 0.5 * dt, 0.5 * dt, false);
  ScopedTimer timer(times_, "integration");
  restore_state(particles_, l.rows, l.r1, l.u1, l.rho1);
}

void Simulation::step_multirate() {
  ensure_neighbours();  // all levels at t_: the particles may be reordered
  const std::size_t n_rows = rows();
  sort_rows_by_level(n_rows);
  // Every level's first stage: all particles at t_.
  evaluate_rates(t_, 0, n_rows, n_rows, -1);
  const double dt = choose_multirate_dt(n_rows);
  advance_level(0, t_, dt, /*first_rates_ready=*/true);
  advance_clock(dt);
  after_step_synchronised();
}

}  // namespace sph
