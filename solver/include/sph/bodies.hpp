// Solid bodies in the fluid (the case's `bodies`; seed paper §III), reported as module `bodies`.
// Each body is a BodyGeometry (body_geometry.hpp) modelled by fixed ghost particles
// (ghost_boundary.hpp; Marrone et al. 2011, 2013), no slip by default: the viscous term sees the
// tangential velocity antisymmetric about the body's, u_g = u_w - M (u_I - u_w) (a variant of
// the ASM of Macià et al. 2011; why, in ghost_boundary.hpp), the continuity equation the
// free-slip mirror u_w + M (u_I - u_w).
//
// Ghosts on body-fitted layers: at depths (k + 1/2) Δx below the surface, k = 0, 1, ... to the
// kernel support 2h, each layer the inward offset of the outline, sampled Δx apart along itself
// (on a circle, rings of round(2π r_k/Δx) points); points of the offset that are not at their
// layer's depth (where the offset folds over itself: a corner, the thin trailing edge of a
// profile) are dropped, points closer than 0.6 Δx to one kept already are dropped, and what is
// left uncovered (a reflex corner) is filled from a lattice. Layers that follow the surface give
// it a smooth discrete image with one ghost per Δx², so the fluid packed against it
// (packing.hpp) is as regular as in the interior. Δx and h are those of the refinement level
// whose regions hold the body's whole surface (surface_level(), refinement_region.hpp; level 0
// without refinement): a body in a refined band has ghosts of the band's resolution.
//
// Rigid prescribed motion (case `motion`), the same path for every body: the pose of the
// reference point p(t) and the angle θ(t) follow a translation velocity V s(t) or a rotation
// ω s(t) about an axis a, s(t) the smooth envelope of ramp.hpp; at every stage the module moves
// the ghost particles and their interpolation points with the body, and gives each ghost the
// velocity and acceleration of the body at its surface point r_w,
//   u_w = V_p + Ω × (r_w - p),   a_w = A_p + Ω' × (r_w - p) - Ω² (r_w - p),
// which the ghost boundary uses in its velocity mirror and pressure condition
// p_g = p_I + ρ0 (f - a_w)·(r_g - r_I). The start-up body force of an open channel
// (open_boundary.hpp) enters that condition as f: the module sets it in the surfaces'
// acceleration (a_w - f is what the condition needs). A deforming body (a midline wave,
// midline_motion.hpp) follows the same path with a map per ghost: its geometry is a
// DeformingBody, re-placed at every stage, and its ghosts move with the wave's map.
//
// At assembly the module removes the fluid particles inside the bodies (d(x) < 0).
#pragma once

#include <memory>
#include <vector>

#include "sph/body_geometry.hpp"
#include "sph/ghost_boundary.hpp"
#include "sph/midline_motion.hpp"
#include "sph/module.hpp"

namespace sph {

// The union of disjoint solids (the tank's walls and the bodies) for one ghost boundary; the
// surfaces of each part are numbered after those of the parts added before it.
class SolidSet final : public Solid {
 public:
  void add(std::shared_ptr<const Solid> solid, int surfaces);

  std::optional<SurfaceMirror> mirror(const Vec& x) const override;
  bool inside(const Vec& x) const override;
  Box layer_bounds(double depth) const override;
  void find_inside(const Particles& particles, std::size_t rows,
                   std::vector<std::uint32_t>& out) const override;

 private:
  std::vector<std::shared_ptr<const Solid>> parts_;
  std::vector<int> first_surface_;
  int surfaces_ = 0;
};

// The body-fitted ghost positions of a body (see above), to `depth` below its surface.
std::vector<Vec> body_ghost_positions(const BodyGeometry& body, double dx, double depth);

// Ghost points at the given positions inside `solid`, of surface `surface`, with their mirror
// data (GhostPoint) and the Shepard sum of a full support (from a lattice of spacing dx).
std::vector<GhostPoint> ghost_points(const Solid& solid, const std::vector<Vec>& positions,
                                     const WendlandC2& kernel, double dx, int surface);

// The state of a rigid motion at time t: the pose of the reference point, its velocity and
// acceleration, and the angular velocity and acceleration.
struct RigidState {
  Vec position = Vec::Zero();
  double angle = 0.0;
  Vec velocity = Vec::Zero();
  double omega = 0.0;
  Vec acceleration = Vec::Zero();
  double alpha = 0.0;

  Vec point_velocity(const Vec& x) const {
    const Vec r = x - position;
    return velocity + omega * Vec(-r[1], r[0]);
  }
  Vec point_acceleration(const Vec& x) const {
    const Vec r = x - position;
    return acceleration + alpha * Vec(-r[1], r[0]) - omega * omega * r;
  }
};

// The motion of a body whose reference point starts at `position0` with angle `angle0`.
RigidState rigid_state(const MotionSpec& motion, const Vec& position0, double angle0, double t);

class Bodies final : public Module {
 public:
  explicit Bodies(const Scene& scene);

  std::string_view name() const override { return "bodies"; }
  // Removes the fluid particles inside the bodies, and those within the spring's reach of their
  // surfaces where the run has it (scheme.body_repulsion).
  void initialise(Particles& particles, const Scene& scene, const Physics& physics) override;
  // Places the moving bodies and their ghosts at the stage's time; sets the surfaces' motion.
  void before_rates(StageContext& ctx) override;
  void add_to_summary(nlohmann::json& summary) const override;

  // The ghost boundary that holds the bodies' ghosts: body b has its ghosts
  // first_ghost[b] .. first_ghost[b + 1] - 1 (in the boundary's numbering) and surface
  // first_surface + b.
  void attach(GhostBoundary& ghosts, std::vector<std::size_t> first_ghost,
              std::size_t first_surface);

  std::size_t count() const { return specs_.size(); }
  const BodySpec& spec(std::size_t b) const { return specs_[b]; }
  const BodyGeometry& geometry(std::size_t b) const { return *geometry_[b]; }
  std::shared_ptr<BodyGeometry> shared_geometry(std::size_t b) const { return geometry_[b]; }
  const GhostBoundary* ghosts() const { return ghosts_; }
  std::size_t ghost_begin(std::size_t b) const { return first_ghost_[b]; }
  std::size_t ghost_end(std::size_t b) const { return first_ghost_[b + 1]; }
  // The smallest signed distance of x to any body's surface.
  double distance(const Vec& x) const;

 private:
  void place(std::size_t b, const RigidState& s, StageContext& ctx);
  void deform(std::size_t b, DeformingBody& body, StageContext& ctx);

  std::vector<BodySpec> specs_;
  std::vector<std::shared_ptr<BodyGeometry>> geometry_;
  std::vector<std::shared_ptr<DeformingBody>> deforming_;  // null for a rigid body
  std::vector<double> area_drift_max_;                     // |A(t)/A(0) - 1|, deforming bodies
  std::vector<Vec> position0_;
  std::vector<double> angle0_;
  std::optional<InflowSpec> inflow_;
  GhostBoundary* ghosts_ = nullptr;
  std::vector<std::size_t> first_ghost_;
  std::size_t first_surface_ = 0;
  std::vector<GhostPoint> ghosts0_;  // the bodies' ghosts at their initial poses
  std::size_t removed_inside_ = 0;   // lattice particles removed from inside the bodies
  std::size_t removed_near_ = 0;     // and from within the bodies' spring's reach (the start-up)
};

// The one ghost boundary of a scene with bodies or an open channel: the walls' ghosts on the
// lattice of the fluid, along the whole wall extent (scene.hpp), then each body's. Attaches the
// bodies (may be null) to it.
std::unique_ptr<GhostBoundary> make_ghost_boundary(const Scene& scene, Bodies* bodies);

}  // namespace sph
