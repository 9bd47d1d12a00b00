// Forces on the bodies (Marrone et al. 2013, §4; Bouscasse et al. 2013; NUMERICS.md "Forces and
// coefficients"), reported as module `forces`. The force per unit span on body b is the sum,
// over the fluid particles i, of their pressure and viscous interactions with b's ghost
// particles j, with the sign reversed: minus m_i times what those pairs add to du_i/dt in the
// momentum equation (paper eq. 2),
//   F_b = Σ_i Σ_{j ∈ G_b} V_i V_j [ (p_i + p_j) - K μ π_ij ] ∇_i W_ij,
//   V = m/ρ, π_ij = u_ji·r_ji / |r_ji|² with the ghosts' viscous (ASM) velocity, K = 2(n + 2).
// Where the run has the bodies' short-range spring (wall_repulsion.hpp), its reaction
// -Σ_i m_i a_i is added to the pressure part: it is a normal contact force of the fluid.
// The pressure pairs take p_i + p_j even where the TIC switch (paper eq. 4) gives the fluid
// p_j - p_i: that form is the smoothed gradient, whose ghost part does not integrate to the
// surface force (a uniform pressure would push the fluid off the body and the body not at
// all); p_i + p_j integrates to -∮ p n dS, since Σ_i Σ_{j∈G} V_i V_j ∇_i W_ij is -n/2 per unit
// area of wall, n its normal into the fluid. The two agree wherever p_i >= 0.
// Coefficients (paper eq. 5), the flow along +x: C_D = 2 F_x / (ρ0 U² L), C_L = 2 F_y / (ρ0 U² L),
// C_D,p and C_D,v the pressure and viscous parts of C_D (U, L: the case's reference scales).
// Each stage's force enters with its Runge–Kutta weight (1/6, 1/3, 1/3, 1/6), so that the sum over
// a step times Δt is the momentum the fluid gave the body during that step; every output
// interval DIR/coefficients.csv (`t,body,cd,cl,cd_p,cd_v`) and Sample::bodies get the mean over
// the interval ending at t: the impulse over it divided by its length (a box filter of one
// output interval, nothing else). summary.json `coefficients`: the analysis of coefficients.hpp
// for the first body (`coefficients_by_body` for all), with, for a steady wake, the
// recirculation length.
// At each snapshot: C_p = 2 (p - p_∞)/(ρ0 U²) at points Δx apart along each body's outline
// (MLS from the fluid, probes.hpp, exact for a linear field, so it extrapolates to the wall),
// p_∞ the mean pressure of the inflow buffer (0 without one), into DIR/surface_pressure.csv
// (`t,body,s,x,y,cp`, s the arc length from the outline's first point, counter-clockwise); and
// the vorticity of every particle as a snapshot field (vorticity()).
// Recirculation length L_w, each output interval: behind the body along the line y = y_b
// through its reference point, from its rear point x_r (where the line leaves the body), to
// the first point where the interpolated u_x turns positive again after a run of negative
// values that starts within one L of x_r; 0 where there is no reverse flow. summary.json gives
// its mean over the window of cd_final.
#pragma once

#include <filesystem>
#include <memory>
#include <vector>

#include "sph/bodies.hpp"
#include "sph/coefficients.hpp"
#include "sph/csv_file.hpp"
#include "sph/module.hpp"
#include "sph/wall_repulsion.hpp"

namespace sph {

// ω_i = Σ_j [(v_j - v_i) g_x - (u_j - u_i) g_y], g = L_i ∇_i W_ij V_j (L_i from the last
// renormalisation pass, the identity where there is none); ghosts contribute their viscous
// (ASM) velocity where the fields have one. One value per particle, zero but for [0, rows).
std::vector<double> vorticity(const Particles& particles, const NeighbourSearch& neighbours,
                              const Physics& physics, const StageFields& fields, std::size_t rows);

// The velocity at x interpolated from the fluid particles (first-order MLS, Shepard where that
// is ill-posed); nullopt where no fluid is near.
std::optional<Vec> interpolate_velocity(const Particles& particles,
                                        const NeighbourSearch& neighbours, const Physics& physics,
                                        const Vec& x);

struct BodyForce {
  Vec pressure = Vec::Zero();
  Vec viscous = Vec::Zero();
  Vec total() const { return pressure + viscous; }
};

class Forces final : public Module {
 public:
  // out_dir: where the CSV files go; empty: nowhere. `spring`: the bodies' short-range
  // repulsion where the run has it (its reaction is part of the force), else null.
  Forces(const Scene& scene, const Bodies& bodies, std::filesystem::path out_dir,
         const WallRepulsion* spring = nullptr);
  ~Forces() override;

  std::string_view name() const override { return "forces"; }
  void after_rates(StageContext& ctx) override;
  void after_step(StageContext& ctx) override;
  void after_level_step(StageContext& ctx) override;
  void add_to_sample(const StageContext& ctx, Sample& sample) override;
  void add_diagnostics(const StageContext& ctx,
                       std::vector<std::pair<std::string, double>>& out) override;
  void add_to_summary(nlohmann::json& summary) const override;
  std::vector<SnapshotField> snapshot_fields(const StageContext& ctx) override;
  void save(Archive& a) const override;
  void load(const Archive& a) override;

  // The force on body b from the pairs of the current fields (one stage).
  BodyForce stage_force(const StageContext& ctx, std::size_t b) const;
  double recirculation_length(const StageContext& ctx, std::size_t b) const;
  // The analysis of body b's history so far.
  CoefficientAnalysis analysis(std::size_t b) const;

 private:
  void write_surface_pressure(const StageContext& ctx);
  // Adds the step's RK4-weighted force, from step_start_ to t, to the interval's impulse.
  void integrate_to(double t);

  const Bodies& bodies_;
  const WallRepulsion* spring_;
  double rho0_, u_ref_, l_ref_;
  double dx_;
  std::vector<int> surface_level_;  // per body: the refinement level its surface lies in
  // Multi-rate: the level whose steps the forces are integrated over (the finest surface level;
  // a body on a coarser level sees its neighbours between their own steps).
  int step_level_ = 0;
  std::filesystem::path out_dir_;
  std::unique_ptr<CsvFile> csv_, surface_csv_;
  std::optional<double> resume_time_, surface_resume_time_;

  std::vector<BodyForce> step_, impulse_;  // per body: this step's weighted sum, the interval's
  double interval_ = 0.0;                  // time covered by impulse_
  double step_start_ = 0.0;
  double last_row_t_ = -1.0, last_surface_t_ = -1.0;
  std::vector<double> recirculation_;
  // History, per body: t, C_D, C_L, C_D,p, C_D,v.
  std::vector<double> t_;
  std::vector<std::vector<double>> cd_, cl_, cdp_, cdv_;
  std::vector<std::vector<double>> lw_;  // L_w at each sample, per body
};

}  // namespace sph
