#include "sph/simulation.hpp"

#include <omp.h>

#include <fmt/format.h>
#include <spdlog/spdlog.h>
#include <algorithm>
#include <array>
#include <cmath>
#include <fstream>
#include <limits>

#include "sph/atomic_file.hpp"
#include "sph/continuity.hpp"
#include "sph/initial_particles.hpp"
#include "sph/momentum.hpp"

namespace sph {
namespace {

using Clock = std::chrono::steady_clock;

Physics physics_of(const Scene& s) {
  Physics p;
  p.rho0 = s.input.fluid.rho0;
  p.c0 = s.c0;
  p.mu = s.input.fluid.rho0 * s.input.fluid.nu;
  p.delta = s.input.scheme.delta;
  p.tic = s.input.scheme.tic;
  p.morris = s.input.scheme.viscous != ViscousOperator::kMonaghanGingold;
  p.body_force = s.body_force;
  p.dx = s.dx;
  p.kernel = WendlandC2(s.h);
  if (s.input.scheme.viscous == ViscousOperator::kMorrisCorrected) {
    p.laplacian_smoothing = p.kernel.second_moment() / 8.0;
  }
  p.levels = LevelKernels(s.h, s.finest_level);
  return p;
}

// The skin is neighbour_skin times dx for every level, or, multi-rate with refinement, times each
// level's own spacing (the finest's, doubled per coarser level), or with neighbour_skin_by_level
// false times the finest spacing for every level. The checkpoint records which.
NeighbourSearch neighbours_of(const Scene& s, const Physics& p) {
  const bool multirate = multirate_of(s);
  const double spacing = multirate ? s.dx / static_cast<double>(1 << s.finest_level) : s.dx;
  return NeighbourSearch(s.grid.min, s.grid.max,
                         Periodicity(s.domain.min, s.domain.max, s.periodic), p.kernel.support,
                         s.input.scheme.neighbour_skin * spacing, s.finest_level,
                         multirate && s.input.scheme.neighbour_skin_by_level);
}

// Times sit on a grid k * interval; k is kept as an integer so no drift accumulates.
double on_grid(std::int64_t k, double interval) {
  return static_cast<double>(k) * interval;
}

// Output times closer than this (relative to the time) are one event (next_event_time).
constexpr double kSameEventTolerance = 1e-12;

}  // namespace

Simulation::Simulation(Scene scene, RunOptions options)
    : scene_(std::move(scene)),
      options_(std::move(options)),
      physics_(physics_of(scene_)),
      neighbours_(neighbours_of(scene_, physics_)) {
  if (scene_.input.scheme.shifting) {
    ShiftingParams sp;
    sp.u_max = scene_.u_max;
    sp.cap = scene_.input.scheme.shifting_cap;
    sp.scale = scene_.input.scheme.shifting_scale;
    sp.weight =
        scene_.input.scheme.shifting_volume ? ShiftingWeight::kVolume : ShiftingWeight::kPaper;
    sp.correct = scene_.input.scheme.shifting_correction;
    sp.by_peak_speed = scene_.input.scheme.shifting_peak_speed;
    shifting_.emplace(sp);
  }
  multirate_ = multirate_of(scene_);
  builds_called_by_level_.assign(static_cast<std::size_t>(scene_.finest_level) + 1, 0);
  add_fluid_lattice(scene_, physics_, particles_);
  if (!options_.out_dir.empty()) {
    snapshots_ = std::make_unique<SnapshotWriter>(options_.out_dir / "snapshots");
  }
}

Simulation::Simulation(Simulation&&) noexcept = default;
Simulation& Simulation::operator=(Simulation&&) noexcept = default;
Simulation::~Simulation() = default;

void Simulation::add_module(std::unique_ptr<Module> module) {
  module->initialise(particles_, scene_, physics_);
  modules_.push_back(std::move(module));
  if (keep_ghosts_last()) force_rebuild_ = true;
}

std::size_t Simulation::rows() const {
  const auto first_ghost = std::partition_point(particles_.kind.begin(), particles_.kind.end(),
                                                [](Kind k) { return k != Kind::kGhost; });
  return static_cast<std::size_t>(first_ghost - particles_.kind.begin());
}

bool Simulation::keep_ghosts_last() {
  const auto& kind = particles_.kind;
  if (std::is_partitioned(kind.begin(), kind.end(), [](Kind k) { return k != Kind::kGhost; })) {
    return false;
  }
  std::vector<std::uint32_t> order;
  order.reserve(kind.size());
  for (std::size_t i = 0; i < kind.size(); ++i) {
    if (kind[i] != Kind::kGhost) order.push_back(static_cast<std::uint32_t>(i));
  }
  for (std::size_t i = 0; i < kind.size(); ++i) {
    if (kind[i] == Kind::kGhost) order.push_back(static_cast<std::uint32_t>(i));
  }
  particles_.permute(order);
  return true;
}

void Simulation::follow_particle_set(const std::vector<std::int64_t>& ids_before,
                                     std::int64_t next_id_before) {
  keep_ghosts_last();
  if (force_rebuild_ || neighbours_.builds() == 0 ||
      neighbours_.built_positions()[0].size() != ids_before.size()) {
    force_rebuild_ = true;
    return;
  }
  // Removing particles (compact) and moving the ghosts last keep the others' order, and added
  // particles have ids from next_id_before on: one merge of the two id sequences finds where each
  // particle was.
  const std::size_t n = particles_.size();
  std::vector<std::uint32_t> old_index(n);
  std::size_t k = 0;
  for (std::size_t i = 0; i < n; ++i) {
    const std::int64_t id = particles_.id[i];
    if (id >= next_id_before) {
      old_index[i] = NeighbourSearch::kAdded;
      continue;
    }
    while (k < ids_before.size() && ids_before[k] != id) ++k;
    if (k == ids_before.size()) {  // an order this merge does not follow: search anew
      force_rebuild_ = true;
      return;
    }
    old_index[i] = static_cast<std::uint32_t>(k++);
  }
  // Where the next step would rebuild anyway, the update is skipped (in the APR cylinder both
  // came at almost every step, the update costing as much as the build).
  if (neighbours_.needs_rebuild(particles_, old_index)) {
    force_rebuild_ = true;
    return;
  }
  neighbours_.update(particles_, old_index, rows());
}

std::vector<std::string> Simulation::module_names() const {
  std::vector<std::string> names = {"neighbours", "continuity", "momentum"};
  if (shifting_) names.emplace_back("shifting");
  names.emplace_back("integration");
  for (const auto& m : modules_) names.emplace_back(m->name());
  return names;
}

const Module* Simulation::find_module(std::string_view name) const {
  for (const auto& m : modules_) {
    if (m->name() == name) return m.get();
  }
  return nullptr;
}

StageContext Simulation::context(double t, int stage) {
  return StageContext{particles_, fields_, neighbours_, physics_, scene_, t, stage, rows()};
}

void Simulation::ensure_neighbours(bool keep_order) {
  ScopedTimer timer(times_, "neighbours");
  if (!force_rebuild_) {
    const unsigned moved = neighbours_.levels_past_half_skin(particles_);
    if (moved == 0) return;
    for (std::size_t k = 0; k < builds_called_by_level_.size(); ++k) {
      if (moved >> k & 1u) ++builds_called_by_level_[k];
    }
  }
  const std::size_t n_rows = rows();
  if (!keep_order) {
    // Ghosts keep their block and order; the moving particles are sorted by cell.
    const auto order = neighbours_.cell_order(particles_, 0, n_rows);
    particles_.permute(order);
    if (in_step_) rk4_.permute(order);
  }
  neighbours_.build(particles_, n_rows);
  force_rebuild_ = false;
}

void Simulation::evaluate_rates(double t, int stage, RowSet renormalised, RowSet computed,
                                int level) {
  const std::size_t n = particles_.size();
  fields_.resize(n);
  fields_.separate_viscous_velocity = false;
  StageContext ctx = context(t, stage);
  ctx.computed = computed;
  ctx.level = level;
  {
    ScopedTimer timer(times_, "continuity");
    const double* rho = particles_.rho.data();
    const double* m = particles_.m.data();
    double* p = fields_.p.data();
    double* vol = fields_.vol.data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      p[i] = physics_.pressure(rho[i]);
      vol[i] = m[i] / rho[i];
    }
  }
  for (auto& m : modules_) {
    ScopedTimer timer(times_, m->name());
    m->before_rates(ctx);
  }
  {
    ScopedTimer timer(times_, "continuity");
    compute_renormalisation(particles_, neighbours_, physics_, renormalised, fields_);
  }
  for (auto& m : modules_) {
    ScopedTimer timer(times_, m->name());
    m->after_renormalisation(ctx);
  }
  {
    ScopedTimer timer(times_, "momentum");
    pairs_ += compute_rates(particles_, neighbours_, physics_, computed, fields_);
  }
  for (auto& m : modules_) {
    ScopedTimer timer(times_, m->name());
    m->after_rates(ctx);
  }
}

double Simulation::choose_dt() {
  const std::size_t n_rows = rows();
  const Kind* kind = particles_.kind.data();
  double umax = 0.0, amax = 0.0;
#pragma omp parallel for schedule(static) reduction(max : umax, amax)
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (kind[i] != Kind::kFluid) continue;
    const double u2 =
        particles_.u[0][i] * particles_.u[0][i] + particles_.u[1][i] * particles_.u[1][i];
    const double a2 = fields_.du[0][i] * fields_.du[0][i] + fields_.du[1][i] * fields_.du[1][i];
    umax = std::max(umax, u2);
    amax = std::max(amax, a2);
  }
  peak_speed_ = std::max(peak_speed_, std::sqrt(umax));
  // One Δt for all levels: the finest h sets it.
  last_limits_ = time_step_limits(
      scene_.input.scheme.cfl, physics_.levels.of_level(physics_.levels.finest()).h, physics_.c0,
      std::sqrt(umax), scene_.input.fluid.nu * physics_.viscous_stiffness(), std::sqrt(amax));
  double dt = last_limits_.value();
  if (!modules_.empty()) {
    const StageContext ctx = context(t_, 0);
    for (const auto& m : modules_) dt = std::min(dt, m->max_time_step(ctx));
  }
  if (!std::isfinite(dt) || dt <= 0) {
    throw SimulationError(
        fmt::format("blow-up at t = {}, step {}: the time step is {} (max |a| = {})", t_, step_, dt,
                    std::sqrt(amax)));
  }
  const double gap = next_event_time() - t_;
  return std::min(dt, gap);
}

double Simulation::sample_time(std::int64_t k) const {
  return on_grid(k, scene_.input.output.every);
}
double Simulation::snapshot_time(std::int64_t k) const {
  return on_grid(k, scene_.input.output.snapshot_every);
}

double Simulation::next_event_time() const {
  // The first sample and snapshot times after now (a step taken outside run() may have passed
  // the ones the counters point at).
  const auto after_now = [&](std::int64_t k, double interval) {
    while (on_grid(k, interval) <= t_) ++k;
    return on_grid(k, interval);
  };
  const std::array<double, 4> events{after_now(next_sample_, scene_.input.output.every),
                                     after_now(next_snapshot_, scene_.input.output.snapshot_every),
                                     next_listed_snapshot(), scene_.input.end_time};
  // Times a few ulps apart are one event: where the grids meet (k·every = j·snapshot_every in
  // exact arithmetic) the two products round apart, 6 · 0.3 < 45 · 0.04, and a step landing on
  // the first would leave a step of 10⁻¹⁶ to the second. The step lands on the latest of them,
  // so every one is due at once.
  const double first = *std::min_element(events.begin(), events.end());
  const double close = kSameEventTolerance * std::max(1.0, std::abs(first));
  double last = first;
  for (double e : events) {
    if (e <= first + close) last = std::max(last, e);
  }
  return last;
}

double Simulation::next_listed_snapshot() const {
  // From the first not yet written, as after_now() above goes on from its counter.
  const auto& listed = scene_.input.output.snapshot_times;
  for (std::size_t k = next_listed_snapshot_; k < listed.size(); ++k) {
    if (listed[k] > t_) return listed[k];
  }
  return std::numeric_limits<double>::infinity();
}

bool Simulation::finished() const {
  return t_ >= scene_.input.end_time;
}

void Simulation::step() {
  if (multirate_) {
    step_multirate();
    return;
  }
  ensure_neighbours();
  const std::size_t n_rows = rows();
  {
    ScopedTimer timer(times_, "integration");
    rk4_.begin(particles_, n_rows);
  }
  in_step_ = true;
  double dt = 0.0;
  for (int s = 0; s < RungeKutta4::kStages; ++s) {
    if (s > 0) ensure_neighbours();
    evaluate_rates(t_ + RungeKutta4::stage_offset(s) * dt, s, n_rows, n_rows, -1);
    if (s == 0) dt = choose_dt();
    ScopedTimer timer(times_, "integration");
    rk4_.advance(s, dt, particles_, fields_);
  }
  in_step_ = false;
  advance_clock(dt);
  particle_steps_ += static_cast<double>(n_rows);

  if (shifting_) {
    ensure_neighbours(/*keep_order=*/true);  // the last stage's normals stay aligned
    ScopedTimer timer(times_, "shifting");
    shifting_->apply(particles_, neighbours_, physics_, n_rows, fields_, dt, peak_speed_);
  }
  wrap_periodic(n_rows);
  after_step_synchronised();
}

void Simulation::advance_clock(double dt) {
  // A step that ends on an output time ends on it exactly (choose_dt shortened it to the gap).
  const double event = next_event_time();
  const double close = kSameEventTolerance * std::max(1.0, std::abs(event));
  t_ = (t_ + dt >= event - close) ? event : t_ + dt;
  ++step_;
  last_dt_ = dt;
  dt_min_ = step_ == 1 ? dt : std::min(dt_min_, dt);
  dt_max_ = std::max(dt_max_, dt);
}

void Simulation::wrap_periodic(RowSet rows) {
  ScopedTimer timer(times_, "integration");
  for (int d = 0; d < kDim; ++d) {
    if (!neighbours_.periodicity().periodic(d)) continue;
    auto& x = particles_.r[static_cast<std::size_t>(d)];
    const Periodicity& per = neighbours_.periodicity();
#pragma omp parallel for schedule(static)
    for (std::size_t k = 0; k < rows.count; ++k) {
      const std::size_t i = rows[k];
      x[i] = per.wrap(d, x[i]);
    }
  }
}

void Simulation::after_step_synchronised() {
  if (!modules_.empty()) {
    const std::size_t before = particles_.size();
    const std::int64_t next_id = particles_.next_id;
    ids_before_.assign(particles_.id.begin(), particles_.id.end());
    StageContext ctx = context(t_, RungeKutta4::kStages - 1);
    for (auto& m : modules_) {
      ScopedTimer timer(times_, m->name());
      m->after_step(ctx);
    }
    // A module that adds particles appends them after the ghosts, even when it removes as many
    // (an open channel): the ghosts go back last, and the neighbour list follows.
    if (particles_.size() != before || particles_.next_id != next_id) {
      ScopedTimer timer(times_, "neighbours");
      follow_particle_set(ids_before_, next_id);
    }
  }
  check_blowup();
  if (scene_.free_stream) track_free_stream();
}

void Simulation::check_blowup() const {
  const std::size_t n_rows = rows();
  const Kind* kind = particles_.kind.data();
  const double rho0 = physics_.rho0;
  const Box& grid = scene_.grid;
  std::size_t worst = std::numeric_limits<std::size_t>::max();
#pragma omp parallel for schedule(static) reduction(min : worst)
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (kind[i] != Kind::kFluid) continue;
    bool bad = !(particles_.rho[i] >= 0.5 * rho0 && particles_.rho[i] <= 2.0 * rho0);
    for (int d = 0; d < kDim; ++d) {
      const auto k = static_cast<std::size_t>(d);
      const double x = particles_.r[k][i];
      bad = bad || !std::isfinite(x) || !std::isfinite(particles_.u[k][i]);
      if (!scene_.periodic[k]) bad = bad || x < grid.min[d] || x > grid.max[d];
    }
    if (bad) worst = std::min(worst, i);
  }
  if (worst == std::numeric_limits<std::size_t>::max()) return;
  const std::size_t i = worst;
  const Vec r = particles_.position(i);
  const Vec u = particles_.velocity(i);
  const double rho = particles_.rho[i];
  std::string why;
  if (!r.allFinite() || !u.allFinite() || !std::isfinite(rho)) {
    why = "its state is not finite (NaN or infinity)";
  } else if (!(rho >= 0.5 * rho0 && rho <= 2.0 * rho0)) {
    why = fmt::format("its density {:.4g} rho0 is outside [0.5, 2] rho0", rho / rho0);
  } else {
    why = fmt::format("it left the domain [{:.4g}, {:.4g}] x [{:.4g}, {:.4g}]", grid.min[0],
                      grid.max[0], grid.min[1], grid.max[1]);
  }
  throw SimulationError(fmt::format(
      "blow-up at t = {:.6g}, step {}: particle {} at ({:.6g}, {:.6g}) with velocity ({:.4g}, "
      "{:.4g}): {}; try a smaller dx or scheme.cfl, or check the case",
      t_, step_, particles_.id[i], r[0], r[1], u[0], u[1], why));
}

void Simulation::track_free_stream() {
  const Vec U = *scene_.free_stream;
  const double dynamic = 0.5 * physics_.rho0 * U.squaredNorm();
  const double p_ref = scene_.input.initial.background_pressure;
  const std::size_t n_rows = rows();
  double du = 0.0, dp = 0.0;
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (particles_.kind[i] != Kind::kFluid) continue;
    du = std::max(du, (particles_.velocity(i) - U).norm());
    dp = std::max(dp, std::abs(physics_.pressure(particles_.rho[i]) - p_ref));
  }
  free_stream_max_[0] = std::max(free_stream_max_[0], du / U.norm());
  free_stream_max_[1] = std::max(free_stream_max_[1], dp / dynamic);
}

double Simulation::fluid_mass() const {
  const std::size_t n_rows = rows();
  double m = 0.0;
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (particles_.kind[i] == Kind::kFluid) m += particles_.m[i];
  }
  return m;
}

std::map<std::string, double> Simulation::exact_errors() const {
  std::map<std::string, double> e;
  if (scene_.free_stream) {
    // reference/free_stream.md: maxima over every step of the run, active fluid only.
    e["velocity_max"] = free_stream_max_[0];
    e["pressure_max"] = free_stream_max_[1];
    if (initial_fluid_mass_ > 0) e["mass"] = fluid_mass() / initial_fluid_mass_ - 1.0;
    return e;
  }
  if (!scene_.taylor_green) return e;
  const TaylorGreen& tg = *scene_.taylor_green;
  const std::size_t n_rows = rows();
  double num = 0, den = 0, vmax = 0, ke = 0, mode = 0, mode_norm = 0;
  for (std::size_t i = 0; i < n_rows; ++i) {
    if (particles_.kind[i] != Kind::kFluid) continue;
    const double m = particles_.m[i];
    const Vec u = particles_.velocity(i);
    const Vec ue = tg.velocity(particles_.position(i), t_);
    num += (u - ue).squaredNorm();
    den += ue.squaredNorm();
    vmax = std::max(vmax, u.norm());
    ke += 0.5 * m * u.squaredNorm();
    mode += m * u.dot(ue);
    mode_norm += m * ue.squaredNorm();
  }
  // Definitions of reference/taylor_green.md, at the particle positions.
  e["velocity_l2"] = den > 0 ? std::sqrt(num / den) : 0.0;
  e["decay"] = std::abs(vmax / tg.max_speed(t_) - 1.0);
  // The vortex's amplitude as the projection of the velocity on its mode, relative to U e^{bt}.
  if (mode_norm > 0) e["decay_mode"] = std::abs(mode / mode_norm - 1.0);
  if (initial_kinetic_energy_ > 0) {
    e["kinetic_energy"] =
        std::abs(ke / (initial_kinetic_energy_ * std::exp(2.0 * tg.decay_rate() * t_)) - 1.0);
  }
  return e;
}

Sample Simulation::sample() {
  ensure_neighbours(/*keep_order=*/true);
  Sample s;
  s.t = t_;
  s.step = step_;
  s.diagnostics = compute_diagnostics(particles_, neighbours_, physics_, rows());
  s.diagnostics.t = t_;
  s.diagnostics.step = step_;
  s.diagnostics.dt = last_dt_;
  if (initial_kinetic_energy_ < 0 && step_ == 0)
    initial_kinetic_energy_ = s.diagnostics.kinetic_energy;
  if (scene_.free_stream && step_ == 0) {
    initial_fluid_mass_ = fluid_mass();
    track_free_stream();
  }
  s.errors = exact_errors();
  StageContext ctx = context(t_, 0);
  for (auto& m : modules_) {
    ScopedTimer timer(times_, m->name());
    m->add_to_sample(ctx, s);
  }
  last_diagnostics_ = s.diagnostics;
  last_errors_ = s.errors;
  return s;
}

void Simulation::record_sample(Observer& observer) {
  const Sample s = sample();
  std::vector<std::pair<std::string, double>> extra;
  {
    StageContext ctx = context(t_, 0);
    for (auto& m : modules_) {
      ScopedTimer timer(times_, m->name());
      m->add_diagnostics(ctx, extra);
    }
  }
  if (!options_.out_dir.empty()) {
    if (!diagnostics_csv_) {
      auto columns = diagnostics_columns();
      for (const auto& [name, v] : s.errors) columns.push_back("error_" + name);
      for (const auto& [name, v] : extra) columns.push_back(name);
      diagnostics_csv_ =
          std::make_unique<CsvFile>(options_.out_dir / "diagnostics.csv", columns, resume_time_);
    }
    auto row = to_csv_row(s.diagnostics);
    for (const auto& [name, v] : s.errors) row.push_back(v);
    for (const auto& [name, v] : extra) row.push_back(v);
    diagnostics_csv_->write_row(row);
    diagnostics_csv_->sync();
  }
  while (sample_time(next_sample_) <= t_) ++next_sample_;
  observer.on_sample(s);
}

void Simulation::write_snapshot(Observer& observer) {
  const auto& listed = scene_.input.output.snapshot_times;
  while (snapshot_time(next_snapshot_) <= t_) ++next_snapshot_;
  while (next_listed_snapshot_ < listed.size() && listed[next_listed_snapshot_] <= t_) {
    ++next_listed_snapshot_;
  }
  if (!snapshots_) return;
  const int index = snapshots_->next_index();
  std::vector<SnapshotField> extra;
  StageContext ctx = context(t_, 0);
  const Particles* inactive = nullptr;
  for (auto& m : modules_) {
    for (auto& f : m->snapshot_fields(ctx)) extra.push_back(std::move(f));
    if (const Particles* q = m->inactive_particles()) inactive = q;
  }
  if (!inactive) {
    const auto path = snapshots_->write(index, t_, step_, particles_, physics_, extra);
    observer.on_snapshot(SnapshotInfo{index, t_, path});
    return;
  }
  // The inactive particles after the others, with active = 0 (and NaN in the modules' fields).
  Particles all = particles_;
  const std::size_t n = all.size();
  all.resize(n + inactive->size());
  all.for_each_field([&](const char* name, auto& v) {
    inactive->for_each_field([&](const char* other, const auto& w) {
      if constexpr (std::is_same_v<std::decay_t<decltype(v)>, std::decay_t<decltype(w)>>) {
        if (std::string_view(name) == other) std::copy(w.begin(), w.end(), v.begin() + n);
      }
    });
  });
  for (auto& f : extra) f.values.resize(all.size(), std::numeric_limits<double>::quiet_NaN());
  SnapshotField active{"active", std::vector<double>(all.size(), 0.0)};
  std::fill(active.values.begin(), active.values.begin() + static_cast<std::ptrdiff_t>(n), 1.0);
  extra.push_back(std::move(active));
  const auto path = snapshots_->write(index, t_, step_, all, physics_, extra);
  observer.on_snapshot(SnapshotInfo{index, t_, path});
}

void Simulation::checkpoint_now(Observer& observer) {
  if (options_.out_dir.empty()) return;
  const auto path = options_.out_dir / "checkpoint.h5";
  write_checkpoint(path);
  observer.on_checkpoint(CheckpointInfo{t_, step_, path});
}

RunOutcome Simulation::run(Observer& observer, RunControl& control) {
  if (options_.threads > 0) omp_set_num_threads(options_.threads);
  if (!options_.out_dir.empty()) std::filesystem::create_directories(options_.out_dir);
  const auto start = Clock::now();
  const auto wall = [&] { return std::chrono::duration<double>(Clock::now() - start).count(); };
  const double t_start = t_;
  double last_progress = -1e9;
  double last_checkpoint = 0.0;
  const auto progress = [&](bool force) {
    const double w = wall();
    if (!force && w - last_progress < options_.progress_every_wall_s) return;
    last_progress = w;
    const double done = t_ - t_start;
    const double eta = done > 0 ? w / done * (scene_.input.end_time - t_) : -1.0;
    observer.on_progress(Progress{t_, scene_.input.end_time, step_, last_dt_, w, eta});
  };

  try {
    if (step_ == 0 && next_sample_ == 0) {
      record_sample(observer);
      write_snapshot(observer);
    }
    while (!finished()) {
      if (control.cancel.load()) {
        wall_this_ = wall();
        return RunOutcome::kCancelled;
      }
      if (control.suspend.load()) {
        wall_this_ = wall();
        checkpoint_now(observer);
        return RunOutcome::kSuspended;
      }
      step();
      wall_this_ = wall();
      if (t_ >= sample_time(next_sample_)) record_sample(observer);
      const auto& listed = scene_.input.output.snapshot_times;
      const bool listed_due =
          next_listed_snapshot_ < listed.size() && t_ >= listed[next_listed_snapshot_];
      if (t_ >= snapshot_time(next_snapshot_) || listed_due || finished()) {
        write_snapshot(observer);
      }
      const bool due = options_.checkpoint_every_wall_s > 0 &&
                       wall_this_ - last_checkpoint >= options_.checkpoint_every_wall_s;
      if (control.checkpoint.exchange(false) || due) {
        checkpoint_now(observer);
        last_checkpoint = wall();
      }
      progress(false);
    }
    if (!last_diagnostics_ || last_diagnostics_->step != step_) record_sample(observer);
    wall_this_ = wall();
    progress(true);
  } catch (const std::exception& e) {
    wall_this_ = wall();
    observer.on_failed(e.what());
    throw;
  }
  const nlohmann::json s = summary();
  if (!options_.out_dir.empty()) {
    write_file_atomically(options_.out_dir / "summary.json", s.dump(2) + "\n");
  }
  observer.on_finished(s);
  return RunOutcome::kFinished;
}

nlohmann::json Simulation::summary() const {
  const double wall_s = wall_before_ + wall_this_;
  nlohmann::json modules = nlohmann::json::object();
  for (const auto& [name, seconds] : times_.entries()) modules[name] = seconds;
  nlohmann::json j = {
      {"case", scene_.input.source},
      {"name", scene_.input.name},
      {"particles", rows()},
      {"ghost_particles", particles_.size() - rows()},
      {"steps", step_},
      {"end_time", scene_.input.end_time},
      {"t", t_},
      {"finished", finished()},
      {"wall_s", wall_s},
      {"threads", options_.threads > 0 ? options_.threads : omp_get_max_threads()},
      {"pair_interactions", pairs_},
      {"interactions_per_s", wall_s > 0 ? static_cast<double>(pairs_) / wall_s : 0.0},
      {"particle_steps_per_s", wall_s > 0 ? particle_steps_ / wall_s : 0.0},
      {"modules", modules},
      {"neighbour_builds", neighbours_.builds()},
      {"neighbour_updates", neighbours_.updates()},
      // Of the builds since this process started, how many each level's motion called for
      // (several levels may call for one); the others followed a change of the particle set.
      {"neighbour_builds_called_by_level", builds_called_by_level_},
      {"dx", scene_.dx},
      {"h", physics_.kernel.h},
      {"c0", physics_.c0},
      {"dt",
       {{"min", dt_min_},
        {"max", dt_max_},
        {"last", last_dt_},
        {"limits",
         {{"acoustic", last_limits_.acoustic},
          {"viscous", std::isfinite(last_limits_.viscous) ? nlohmann::json(last_limits_.viscous)
                                                          : nlohmann::json()},
          {"acceleration", std::isfinite(last_limits_.acceleration)
                               ? nlohmann::json(last_limits_.acceleration)
                               : nlohmann::json()}}}}},
  };
  // Multi-rate: dt is the coarsest level's step (its limits those of the level that set it,
  // scaled to it); level k steps at dt / 2^k.
  j["dt"]["multirate"] = multirate_;
  if (multirate_)
    j["dt"]["finest_last"] = last_dt_ / static_cast<double>(1 << physics_.levels.finest());
  if (last_diagnostics_) j["diagnostics"] = to_json(*last_diagnostics_);
  if (!last_errors_.empty()) j["errors"] = last_errors_;
  for (const auto& m : modules_) m->add_to_summary(j);
  return j;
}

CheckpointData Simulation::checkpoint() const {
  CheckpointData data;
  data.case_json = scene_.input.source;
  data.particles = particles_;
  Archive& a = data.state;
  a.put("time", t_);
  a.put("step", step_);
  a.put("last_dt", last_dt_);
  a.put("dt_min", dt_min_);
  a.put("peak_speed", peak_speed_);
  a.put("dt_max", dt_max_);
  a.put("next_sample", next_sample_);
  a.put("next_snapshot", next_snapshot_);
  a.put("pair_interactions", static_cast<std::int64_t>(pairs_));
  a.put("particle_steps", particle_steps_);
  a.put("wall_s", wall_before_ + wall_this_);
  a.put("initial_kinetic_energy", initial_kinetic_energy_);
  a.put("initial_fluid_mass", initial_fluid_mass_);
  a.put("free_stream_max", std::vector<double>(free_stream_max_.begin(), free_stream_max_.end()));
  // The neighbour list as built (its reference positions), so that a restart rebuilds exactly
  // this list and every later rebuild happens at the same step: bit-identical continuation.
  if (!force_rebuild_ && neighbours_.builds() > 0) {
    a.put("neighbours_x", neighbours_.built_positions()[0]);
    a.put("neighbours_y", neighbours_.built_positions()[1]);
    a.put("neighbour_offsets",
          std::vector<std::int64_t>(neighbours_.offsets().begin(), neighbours_.offsets().end()));
    a.put("neighbour_indices",
          std::vector<std::int64_t>(neighbours_.indices().begin(), neighbours_.indices().end()));
  }
  a.put("neighbour_builds", static_cast<std::int64_t>(neighbours_.builds()));
  a.put("neighbour_skin_by_level", static_cast<std::int64_t>(skins_by_level() ? 1 : 0));
  a.put("neighbour_skin", neighbours_.skin());
  a.put("neighbour_updates", static_cast<std::int64_t>(neighbours_.updates()));
  std::vector<double> seconds;
  std::string names;
  for (const auto& [name, s] : times_.entries()) {
    names += (names.empty() ? "" : ",") + name;
    seconds.push_back(s);
  }
  a.put("module_names", names);
  a.put("module_seconds", seconds);
  if (snapshots_) {
    std::vector<std::int64_t> index, count;
    std::vector<double> t;
    std::string extra;
    for (const auto& r : snapshots_->records()) {
      index.push_back(r.index);
      count.push_back(r.particles);
      t.push_back(r.t);
      extra += fmt::format("{}\n", fmt::join(r.extra_fields, ","));
    }
    a.put("snapshot_index", index);
    a.put("snapshot_particles", count);
    a.put("snapshot_t", t);
    a.put("snapshot_fields", extra);
  }
  for (const auto& m : modules_) m->save(data.modules[std::string(m->name())]);
  return data;
}

void Simulation::write_checkpoint(const std::filesystem::path& path) {
  sph::write_checkpoint(path, checkpoint());
}

void Simulation::restore(const CheckpointData& data) {
  particles_ = data.particles;
  const Archive& a = data.state;
  t_ = a.scalar("time");
  step_ = a.integer("step");
  last_dt_ = a.scalar("last_dt");
  dt_min_ = a.scalar("dt_min");
  // (A checkpoint from before the peak was kept: the reference speed, as the shift then had.)
  peak_speed_ = a.has("peak_speed") ? a.scalar("peak_speed") : scene_.u_max;
  dt_max_ = a.scalar("dt_max");
  next_sample_ = a.integer("next_sample");
  next_snapshot_ = a.integer("next_snapshot");
  // The listed times up to now were written before the checkpoint (the list may have changed).
  next_listed_snapshot_ = 0;
  while (next_listed_snapshot_ < scene_.input.output.snapshot_times.size() &&
         scene_.input.output.snapshot_times[next_listed_snapshot_] <= t_) {
    ++next_listed_snapshot_;
  }
  pairs_ = static_cast<std::uint64_t>(a.integer("pair_interactions"));
  particle_steps_ = a.scalar("particle_steps");
  wall_before_ = a.scalar("wall_s");
  wall_this_ = 0.0;
  initial_kinetic_energy_ = a.scalar("initial_kinetic_energy");
  initial_fluid_mass_ = a.scalar("initial_fluid_mass");
  std::copy_n(a.doubles("free_stream_max").begin(), 2, free_stream_max_.begin());
  times_ = ModuleTimes{};
  {
    const auto& secs = a.doubles("module_seconds");
    std::string names = a.string("module_names");
    std::size_t k = 0, start = 0;
    while (start < names.size() && k < secs.size()) {
      const auto comma = names.find(',', start);
      times_.add(names.substr(start, comma == std::string::npos ? comma : comma - start),
                 secs[k++]);
      if (comma == std::string::npos) break;
      start = comma + 1;
    }
  }
  if (snapshots_ && a.has("snapshot_index")) {
    const auto& index = a.integers("snapshot_index");
    const auto& count = a.integers("snapshot_particles");
    const auto& t = a.doubles("snapshot_t");
    std::vector<std::string> extra_lines;
    {
      const std::string& s = a.string("snapshot_fields");
      std::size_t start = 0;
      while (start < s.size()) {
        const auto nl = s.find('\n', start);
        extra_lines.push_back(s.substr(start, nl - start));
        start = nl + 1;
      }
    }
    std::vector<SnapshotRecord> records;
    for (std::size_t k = 0; k < index.size(); ++k) {
      SnapshotRecord r{static_cast<int>(index[k]), t[k], count[k], {}};
      if (k < extra_lines.size()) {
        std::size_t start = 0;
        const std::string& line = extra_lines[k];
        while (start < line.size()) {
          const auto comma = line.find(',', start);
          r.extra_fields.push_back(
              line.substr(start, comma == std::string::npos ? comma : comma - start));
          if (comma == std::string::npos) break;
          start = comma + 1;
        }
      }
      records.push_back(std::move(r));
    }
    snapshots_->set_records(std::move(records));
  }
  for (auto& m : modules_) {
    auto it = data.modules.find(std::string(m->name()));
    if (it != data.modules.end()) m->load(it->second);
  }
  force_rebuild_ = true;
  // A restart may switch the multi-rate stepping or change the skin (sph-run): the list is then
  // built anew.
  const bool same_skins =
      (a.has("neighbour_skin_by_level") && a.integer("neighbour_skin_by_level") != 0) ==
          skins_by_level() &&
      (!a.has("neighbour_skin") || a.scalar("neighbour_skin") == neighbours_.skin());
  if (a.has("neighbours_x") && same_skins) {
    // The list itself, not a build from its reference positions: after updates the rows' order
    // is not a build's, and the sums in the pair loops follow it.
    const auto as_u32 = [](const std::vector<std::int64_t>& v) {
      return std::vector<std::uint32_t>(v.begin(), v.end());
    };
    neighbours_.restore(particles_, {a.doubles("neighbours_x"), a.doubles("neighbours_y")},
                        as_u32(a.integers("neighbour_offsets")),
                        as_u32(a.integers("neighbour_indices")),
                        static_cast<std::size_t>(a.integer("neighbour_builds")),
                        static_cast<std::size_t>(a.integer("neighbour_updates")));
    force_rebuild_ = false;
  }
  resume_time_ = t_;  // rows after the checkpoint are written again by the resumed run
  last_diagnostics_.reset();
}

Simulation restart(const std::filesystem::path& checkpoint, RunOptions options) {
  CheckpointData data = read_checkpoint(checkpoint);
  Simulation sim = assemble(make_scene(Case::from_json(data.case_json)), std::move(options));
  sim.restore(data);
  return sim;
}

}  // namespace sph
