// A δ⁺-SPH run: the particles, the core passes of the scheme and the modules the scene needs,
// stepped with RK4 and shifted once per step (seed paper eq. 2 and 4; NUMERICS.md).
//
// One time step:
//   neighbours   rebuild the Verlet list when some particle moved more than skin/2
//                (at the start of a step the particles are also reordered by cell)
//   4 stages     modules.before_rates, continuity (L_i, ⟨∇ρ⟩ᴸ), modules.after_renormalisation,
//                momentum (dρ/dt, du/dt), modules.after_rates, integration (RK4 update);
//                Δt is chosen after the first stage's rates
//   shifting     PST on the new positions
//   modules.after_step, then the blow-up check
//
// A multi-rate step (scheme.multirate, refined runs; multirate_step.cpp) is one step Δt_0 of the
// coarsest level, in which level k takes 2^k RK4 steps of Δt_0 / 2^k, coarse first (Berger and
// Oliger 1984): a level steps with the finer levels predicted from the start of its step by
// their last rates (held, they would lag by u Δt: a quarter of the spacing at the APR cylinder's
// interfaces) and the coarser ones interpolated in time between the ends of theirs; its stages
// compute the rates of
// its own rows, the renormalisation of the rows around them, and shift its rows at the end.
// Every level's first stage is the one pass over all rows at the step's start; the particle set
// changes only when all levels meet again.
#pragma once

#include <array>
#include <chrono>
#include <filesystem>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include "sph/checkpoint.hpp"
#include "sph/csv_file.hpp"
#include "sph/integration.hpp"
#include "sph/module.hpp"
#include "sph/module_times.hpp"
#include "sph/neighbour_search.hpp"
#include "sph/observer.hpp"
#include "sph/particles.hpp"
#include "sph/physics.hpp"
#include "sph/scene.hpp"
#include "sph/shifting.hpp"
#include "sph/snapshot_writer.hpp"
#include "sph/stage_fields.hpp"
#include "sph/time_step.hpp"

namespace sph {

// A run that cannot go on: a blow-up (NaN, density out of [0.5, 2] ρ0, a particle out of the
// domain). The message names the time, the step and the particle.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct RunOptions {
  std::filesystem::path out_dir;       // results folder; empty: write nothing
  int threads = 0;                     // OpenMP threads of this run; 0: the default
  double checkpoint_every_wall_s = 0;  // 0: only on request (RunControl) or at suspend
  double progress_every_wall_s = 0.5;
};

class Simulation {
 public:
  // The core scheme only; assemble() adds the modules the scene needs.
  Simulation(Scene scene, RunOptions options);
  Simulation(Simulation&&) noexcept;
  Simulation& operator=(Simulation&&) noexcept;
  ~Simulation();

  // Adds a module; before the first step, its initialise() has already run (assemble()).
  void add_module(std::unique_ptr<Module> module);

  // Runs to the end time, or until control says stop. Writes samples, snapshots and
  // checkpoints into options.out_dir and tells the observer. Throws SimulationError on a
  // blow-up (after observer.on_failed).
  RunOutcome run(Observer& observer, RunControl& control);
  // Advances one time step.
  void step();

  // The results of the current state (needs a neighbour rebuild if the particles moved).
  Sample sample();
  nlohmann::json summary() const;
  CheckpointData checkpoint() const;
  void write_checkpoint(const std::filesystem::path& path);
  // Restores the state saved by checkpoint() into this freshly assembled simulation.
  void restore(const CheckpointData& data);

  double time() const { return t_; }
  std::int64_t steps() const { return step_; }
  double last_dt() const { return last_dt_; }
  bool finished() const;
  const Particles& particles() const { return particles_; }
  Particles& particles() { return particles_; }
  const Scene& scene() const { return scene_; }
  const Physics& physics() const { return physics_; }
  const ModuleTimes& module_times() const { return times_; }
  std::uint64_t pair_interactions() const { return pairs_; }
  const NeighbourSearch& neighbours() const { return neighbours_; }
  const StageFields& fields() const { return fields_; }
  // Names of every module in this run, core passes included.
  std::vector<std::string> module_names() const;
  const Module* find_module(std::string_view name) const;
  // The particles the passes compute, [0, rows()); ghosts follow them.
  std::size_t rows() const;
  // Whether the neighbour skins double per coarser level (neighbours_of()).
  bool skins_by_level() const { return multirate_ && scene_.input.scheme.neighbour_skin_by_level; }

 private:
  // One stage: the renormalisation of `renormalised`, the rates of `computed` (of one level, or
  // -1: all), with the modules' stage hooks.
  void evaluate_rates(double t, int stage, RowSet renormalised, RowSet computed, int level);
  // Wraps the listed rows' positions into a periodic domain.
  void wrap_periodic(RowSet rows);
  // The modules' after_step with every level at t_ (may change the particle set), the neighbour
  // list following, and the blow-up check.
  void after_step_synchronised();

  // Multi-rate stepping (multirate_step.cpp).
  struct LevelStep {
    std::vector<std::uint32_t> rows;    // this level's rows
    std::vector<std::uint32_t> around;  // them and their neighbours among the rows (ascending)
    std::uint64_t around_generation = ~std::uint64_t{0};  // the list `around` was found in
    double t0 = 0.0, dt = 0.0;                            // this level's current step
    // The rows' state at t0 and t0 + dt, which finer levels interpolate between.
    std::array<std::vector<double>, kDim> r0, u0, r1, u1;
    std::vector<double> rho0, rho1;
    RungeKutta4 rk4;
    // The rows of the finer levels and their state at t0, from which they are predicted while
    // this level steps.
    std::vector<std::uint32_t> finer;
    std::array<std::vector<double>, kDim> r_finer, u_finer;
    std::vector<double> rho_finer;
  };
  void step_multirate();
  // Level k's step [t, t + dt], then, recursively, the two steps of level k + 1 within it.
  void advance_level(int k, double t, double dt, bool first_rates_ready);
  // Places the rows of the levels coarser than k at time t, between the ends of their steps.
  void interpolate_coarser(int k, double t);
  // Places the rows of the levels finer than k at time t, ahead of the start of level k's step
  // by their last rates.
  void predict_finer(int k, double t);
  void sort_rows_by_level(std::size_t n_rows);
  // Level k's `around`, unless found in the present neighbour list already.
  void find_rows_around(int k, std::size_t n_rows);
  double choose_multirate_dt(std::size_t n_rows);
  // Rebuilds the neighbour list if some particle moved more than half the skin. Unless
  // `keep_order`, the particles (and the Runge–Kutta state, mid-step) are first reordered by
  // cell so that neighbours sit close in memory.
  void ensure_neighbours(bool keep_order = false);
  // Moves the ghosts behind every other particle (stable); true when it had to.
  bool keep_ghosts_last();
  // After the modules changed the particle set (open boundaries): the neighbour list follows by
  // an update (neighbour_search.hpp) where it can, rather than a rebuild.
  void follow_particle_set(const std::vector<std::int64_t>& ids_before,
                           std::int64_t next_id_before);
  double choose_dt();
  // The step of dt taken: time, step count and the step's statistics.
  void advance_clock(double dt);
  void check_blowup() const;
  std::map<std::string, double> exact_errors() const;
  // A free stream's running maxima of |u - U|/U and |p|/(ρ U²/2), after each step.
  void track_free_stream();
  double fluid_mass() const;
  double next_event_time() const;
  double sample_time(std::int64_t k) const;
  double snapshot_time(std::int64_t k) const;
  // output.snapshot_times: the first listed time after now, or infinity.
  double next_listed_snapshot() const;
  void record_sample(Observer& observer);
  void write_snapshot(Observer& observer);
  void checkpoint_now(Observer& observer);
  StageContext context(double t, int stage);

  Scene scene_;
  RunOptions options_;
  Physics physics_;
  Particles particles_;
  StageFields fields_;
  NeighbourSearch neighbours_;
  RungeKutta4 rk4_;
  std::optional<Shifting> shifting_;
  bool multirate_ = false;
  std::vector<LevelStep> levels_;
  std::vector<std::uint8_t> around_mark_;
  std::vector<std::unique_ptr<Module>> modules_;
  ModuleTimes times_;

  double t_ = 0.0;
  std::int64_t step_ = 0;
  double last_dt_ = 0.0;
  double peak_speed_ = 0.0;  // the largest fluid speed of the run so far, at a step's start
  double dt_min_ = 0.0;
  double dt_max_ = 0.0;
  TimeStepLimits last_limits_{};
  std::int64_t next_sample_ = 0;
  std::int64_t next_snapshot_ = 0;
  std::size_t next_listed_snapshot_ = 0;  // into output.snapshot_times
  std::uint64_t pairs_ = 0;
  double particle_steps_ = 0.0;
  // Since this process began: the builds each level's motion called for (several levels may
  // call for one).
  std::vector<std::int64_t> builds_called_by_level_;
  double wall_before_ = 0.0;  // wall time of earlier runs of this state (before a restart)
  double wall_this_ = 0.0;
  double initial_kinetic_energy_ = -1.0;
  double initial_fluid_mass_ = -1.0;
  std::array<double, 2> free_stream_max_{};
  bool force_rebuild_ = true;
  std::vector<std::int64_t> ids_before_;  // scratch of step(): the ids before the modules ran
  bool in_step_ = false;                  // between the Runge–Kutta stages of a step
  std::optional<double> resume_time_;     // set by restore(): the checkpoint's time
  std::optional<Diagnostics> last_diagnostics_;
  std::map<std::string, double> last_errors_;

  std::unique_ptr<CsvFile> diagnostics_csv_;
  std::unique_ptr<SnapshotWriter> snapshots_;
};

// Builds the simulation of a scene with only the modules the scene needs, and its particles.
Simulation assemble(const Scene& scene, RunOptions options = {});
// Re-assembles the run saved in a checkpoint and restores its state.
Simulation restart(const std::filesystem::path& checkpoint, RunOptions options = {});

}  // namespace sph
