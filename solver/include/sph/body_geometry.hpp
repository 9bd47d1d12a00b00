// Body geometry: the shapes of the solid bodies in the fluid (the case's `bodies`), as Solids
// (solid.hpp), so that their ghost particles (bodies.hpp), the packing (packing.hpp) and the
// forces (forces.hpp) work for any of them. A shape is defined in its own frame, about its
// reference point, and placed by a rigid pose (where the reference point is, and the angle the
// shape is turned by), which a prescribed motion changes in time. Each answers: the signed
// distance d(x) (negative inside), the nearest surface point with its outward normal, and its
// outline sampled along the surface.
//   circle, centre c, radius R: d(x) = |x - c| - R;
//   polygon, closed, vertices in order: d = ± the distance to the nearest edge, negative inside
//     (crossing rule); the nearest point is on an edge or at a vertex;
//   NACA 4-digit "MPTT" (Abbott & von Doenhoff 1959, §6.4), chord c, ξ = x/c in [0, 1]:
//     thickness y_t = 5 t c (0.2969 √ξ - 0.1260 ξ - 0.3516 ξ² + 0.2843 ξ³ - 0.1036 ξ⁴),
//     t = TT/100 (-0.1036 instead of the original -0.1015 closes the trailing edge);
//     mean line y_c = m/p² (2pξ - ξ²) c for ξ < p, m/(1-p)² (1 - 2p + 2pξ - ξ²) c beyond,
//     m = M/100, p = P/10; surfaces x ∓ y_t sin θ, y_c ± y_t cos θ, θ = atan(dy_c/dx);
//     sampled at ξ_k = (1 - cos(πk/N))/2 (fine at both edges) into a polygon. The reference point
//     is the mid-chord point; the angle of attack α turns the nose up (clockwise) against a
//     flow along +x.
// A point inside mirrors to the fluid across the nearest surface point r_w (solid.hpp):
// n = (r_w - x)/|r_w - x|, M = I - 2 n nᵀ.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "sph/case.hpp"
#include "sph/solid.hpp"

namespace sph {

struct SurfacePoint {
  Vec point = Vec::Zero();   // on the surface
  Vec normal = Vec::Zero();  // unit, outward (into the fluid)
};

class BodyGeometry : public Solid {
 public:
  // The reference point at `position`, the shape turned counter-clockwise by `angle` [rad].
  void set_pose(const Vec& position, double angle);
  const Vec& position() const { return position_; }
  double angle() const { return angle_; }

  double signed_distance(const Vec& x) const { return local_signed_distance(to_local(x)); }
  SurfacePoint nearest(const Vec& x) const;
  // Whether the body is thinner than `depth` at the surface point w: a ray from w into the body
  // along -n leaves it again within `depth` (probed every `step`). Where it is thinner than two
  // kernel supports, the ghost layers of its two sides overlap, and a support next to it reaches
  // through it to the other side's fluid (a trailing edge).
  bool thinner_than(const SurfacePoint& w, double depth, double step) const;
  // Points about `spacing` apart along the surface, counter-clockwise, with their normals.
  std::vector<SurfacePoint> outline(double spacing) const;
  // The largest distance of a surface point from the reference point.
  double radius() const { return local_radius(); }
  // The bounding box of the body as placed now.
  Box bounds() const;
  // Whether x lies within `margin` of the shape's own-frame box (a cheap test before a distance:
  // a thin profile at an angle fills a small part of its world box).
  bool near_box(const Vec& x, double margin) const {
    const Vec l = to_local(x);
    return (l.array() >= local_lo_.array() - margin).all() &&
           (l.array() <= local_hi_.array() + margin).all();
  }

  std::optional<SurfaceMirror> mirror(const Vec& x) const override;
  bool inside(const Vec& x) const override;
  Box layer_bounds(double depth) const override;
  void find_inside(const Particles& particles, std::size_t rows,
                   std::vector<std::uint32_t>& out) const override;

 protected:
  virtual double local_signed_distance(const Vec& x) const = 0;
  virtual SurfacePoint local_nearest(const Vec& x) const = 0;
  virtual std::vector<SurfacePoint> local_outline(double spacing) const = 0;
  virtual double local_radius() const = 0;
  // The shape's bounding box in its own frame, set by each shape's constructor.
  void set_local_box(const Vec& lo, const Vec& hi) {
    local_lo_ = lo;
    local_hi_ = hi;
  }

 private:
  Vec to_local(const Vec& x) const { return rotation_.transpose() * (x - position_); }

  Vec position_ = Vec::Zero();
  Vec local_lo_ = Vec::Zero(), local_hi_ = Vec::Zero();
  double angle_ = 0.0;
  Mat rotation_ = Mat::Identity();
};

class Circle final : public BodyGeometry {
 public:
  Circle(const Vec& centre, double radius);

 protected:
  double local_signed_distance(const Vec& x) const override { return x.norm() - radius_; }
  SurfacePoint local_nearest(const Vec& x) const override;
  std::vector<SurfacePoint> local_outline(double spacing) const override;
  double local_radius() const override { return radius_; }

 private:
  double radius_;
};

class Polygon : public BodyGeometry {
 public:
  // The vertices in order (either orientation), placed with `reference` as reference point.
  Polygon(const std::vector<Vec>& vertices, const Vec& reference);
  // The vertices in the shape's own frame, counter-clockwise.
  const std::vector<Vec>& local_vertices() const { return vertices_; }

 protected:
  double local_signed_distance(const Vec& x) const override;
  SurfacePoint local_nearest(const Vec& x) const override;
  std::vector<SurfacePoint> local_outline(double spacing) const override;
  double local_radius() const override { return radius_; }

 private:
  bool local_inside(const Vec& x) const;
  // The nearest point on the edges, its distance and the edge (or vertex) normal there.
  SurfacePoint closest(const Vec& x, double& distance) const;

  std::vector<Vec> vertices_;        // counter-clockwise
  std::vector<Vec> edge_normals_;    // outward, of edge k (vertex k to k + 1)
  std::vector<Vec> vertex_normals_;  // the mean of the two edges' normals
  Vec lo_, hi_;                      // bounding box, own frame
  double radius_ = 0.0;
};

// The NACA 4-digit profile `digits` ("0012", "2412") with the given chord, its mid-chord point
// at `centre`, at angle of attack `alpha_degrees`, sampled with `points_per_side` points per side.
class NacaProfile final : public Polygon {
 public:
  NacaProfile(const std::string& digits, double chord, const Vec& centre, double alpha_degrees,
              int points_per_side = 300);
  // The half thickness y_t and the mean line y_c at ξ = x/c, in units of the chord.
  static double half_thickness(double t, double xi);
  static double camber_line(double m, double p, double xi);
  double thickness_ratio() const { return t_; }

 private:
  double t_;
};

// The geometry of a case's body, placed at its initial pose.
std::shared_ptr<BodyGeometry> make_body_geometry(const BodySpec& spec);

}  // namespace sph
