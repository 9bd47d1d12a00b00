// A short-range repulsion from the tank's walls, reported as module `wall_repulsion`: a fluid
// particle closer to a walled side than r0 = Δx_i / 4 is pushed back along the side's normal n
// into the fluid by a linear spring,
//   a = k (r0 - d) n,   k = ω²,   ω Δt_ac = 1,   Δt_ac = CFL h_finest / c0,
// a boundary force in the sense of Monaghan (1994, J. Comput. Phys. 110:399, §4), whose
// Lennard-Jones law D [(r0/d)^12 - (r0/d)^4] / d this replaces: its stiffness grows without
// bound as d falls, and with D = U_max², as Monaghan advises, a particle of the dam break went
// in within one step of 8.5·10⁻⁴ s and came out at 90 m/s (blow-up at t = 1.39). The spring's
// ω Δt stays at 1, inside RK4's stability limit (2.8), and its largest acceleration k r0 is what
// the time step's force limit then allows (0.25 √(h/a) = 0.7/ω).
// Why it is needed: the fixed ghosts hold a fluid that presses on the wall, but nothing holds
// a film whose pressure is zero. At a surge front on a dry floor the ghosts mirror air, and the
// tip's particles sank to the floor under gravity and went through it: 1 282 put-backs on
// dam_break.json, all of them particles sliding along the floor at |u_n| ~ 0.01 m/s, less than
// 0.2 Δx deep. The first layer of a fluid at rest sits at Δx/2 and never feels the spring;
// under gravity a tip rests g/k below r0 (10⁻⁵ m on the dam break); the spring stops a particle
// that reaches r0 at up to ω r0 (5 m/s there); faster ones are the pressure's to stop, as
// before. The force is conservative (potential ½ k (r0 - d)²). Measured (put-backs, dam break /
// Buchner): none 1 282 / 4 482; ω Δt = 1/2: 0 / 252; 1 (kept): 0 / 16; 3/2: – / 4. What is left
// on Buchner are splash particles glued to a wall by their negative pressure (ρ = 0.991 ρ0),
// whose mirrored ghosts attract them harder than the spring pushes within its stability limit.
// Multi-rate (simulation.hpp), level k steps 2^(finest - k) finest steps at once, and its ω is
// as much lower, so that ω Δt_k stays 1 at every level.
// Bodies have the same spring within r0 of their surface, along the nearest surface point's
// outward normal (body_geometry.hpp), d the signed distance, taken as 0 inside; the body's
// frame moves with it, so the spring holds a particle off a moving or deforming surface too.
// The spring's reaction, -Σ_i m_i a_i, is part of the body's force (forces.hpp, with the ghost
// pairs' pressure part); `body_repulsion_cf`, sampled, is its size: |Σ_i m_i a_i| / (½ ρ0 U² L).
// On by default where a case has walls (`scheme.wall_repulsion`); on the bodies only with
// `scheme.body_repulsion`, off by default. Measured, with it: the shipped NACA's put-backs to
// t U/c = 0.4 fall from 83 to 13 (none after the impulsive start), but where the fluid presses
// on a body the spring takes part of the load, and the surface pressure falls: C_p at the front
// stagnation point of the coarse Re = 20 cylinder (open_channel_test.cpp) drops to 0.885, below
// the test's 0.9, and the volume balance of the swimming profile in a closed box goes from
// 0.2 % to 0.45 % (midline_motion_test.cpp). With it, the lattice particles within r0 of a
// surface are removed at the start (bodies.hpp), or the spring would set a fluid at rest moving.
// With `scheme.body_repulsion_where: "thin"` the spring acts only where the body is thinner than
// two kernel supports along the inward normal (BodyGeometry::thinner_than): there the ghost
// layers of its two sides overlap, no ghost can mirror both, and a support next to it reaches
// through it to the other side's fluid. Every put-back of the shipped NACA to t U/c = 0.5 lay at
// x/c 0.89-1, where the profile is 2.3 finest Δx thick or less (94 of them; 18 with the spring
// there), and a thick surface, where the fluid presses on the body, keeps its pressure whole.
// The put-back of a particle that still crosses a wall or a body (ghost_boundary.hpp) stays as
// an alarm, `wall_reflections`.
#pragma once

#include <array>
#include <cstdint>
#include <limits>

#include "sph/module.hpp"
#include "sph/smoothing.hpp"

namespace sph {

class Bodies;
class BodyGeometry;
struct Scene;
struct SurfacePoint;

// The spring's reach r0 in units of the particle's Δx.
inline constexpr double kRepulsionReach = 0.25;

// Where the bodies' spring acts: everywhere, or with `body_repulsion_where: "thin"` only where
// the body is thinner than two kernel supports of the particle's level (probed every half Δx_k).
// The spring and the start-up's removal of the lattice within its reach (bodies.hpp) both ask.
struct BodySpringPlace {
  explicit BodySpringPlace(const Scene& scene);
  bool acts_at(const BodyGeometry& body, const SurfacePoint& w, int level) const;

  bool thin_only = false;
  double support = 0.0;  // the kernel support of level 0
  double dx = 0.0;       // Δx of level 0
};

class WallRepulsion final : public Module {
 public:
  // `bodies`: those the spring holds off (null: none); it must outlive the module.
  WallRepulsion(const Scene& scene, const Bodies* bodies);
  std::string_view name() const override { return "wall_repulsion"; }
  void after_rates(StageContext& ctx) override;
  void add_diagnostics(const StageContext& ctx,
                       std::vector<std::pair<std::string, double>>& out) override;
  void add_to_summary(nlohmann::json& summary) const override;
  // The smallest distances and the largest force sampled so far, so that a restarted run's
  // summary covers the whole run.
  void save(Archive& a) const override;
  void load(const Archive& a) override;

  // The spring's acceleration of a fluid particle of `level` at x from `body`, zero beyond its
  // reach: what after_rates adds, and what the body's force (forces.hpp) takes back.
  Vec body_acceleration(const BodyGeometry& body, const Vec& x, int level) const;

 private:
  void add_wall_diagnostics(const Particles& p, std::size_t rows,
                            std::vector<std::pair<std::string, double>>& out);
  void add_body_diagnostics(const Particles& p, std::size_t rows,
                            std::vector<std::pair<std::string, double>>& out);
  // body_acceleration() for a particle whose signed distance `gap` from the body is known.
  Vec body_spring(const BodyGeometry& body, const Vec& x, double gap, int level) const;

  // Per axis and side (low, high): the wall's coordinate, or NaN where that side has no wall.
  std::array<std::array<double, 2>, kDim> wall_{};
  bool has_walls_ = false;
  double stiffness_ = 0.0;                                             // k of the finest level
  std::array<double, LevelKernels::kMaxLevel + 1> level_stiffness_{};  // by level (.cpp)
  double r0_ = 0.0;                                                    // of level 0: Δx / 4
  std::int64_t closest_ = 0;  // particles within r0 at the last sample
  double min_distance_ = std::numeric_limits<double>::infinity();  // smallest d / Δx_i sampled
  const Bodies* bodies_ = nullptr;
  BodySpringPlace place_;
  double force_scale_ = 1.0;  // ½ ρ0 U² L, for body_repulsion_cf
  std::int64_t body_closest_ = 0;
  double body_min_distance_ = std::numeric_limits<double>::infinity();
  double body_cf_max_ = 0.0;  // the largest body_repulsion_cf sampled
};

}  // namespace sph
