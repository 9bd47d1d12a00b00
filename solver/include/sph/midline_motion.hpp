// Deforming bodies (seed paper §III-C; the case's `motion.type: "midline_wave"`): a NACA
// profile whose midline carries a travelling wave, the travelling wavy foil of Dong & Lu (2007)
// (the seed's [23]). In the body's frame (x along the chord from the mid-chord point, x_m =
// x/L + 1/2 in [0, 1] from the head, L the chord, U the reference velocity)
//   y_m(x, t) = L s(t) A(x_m) cos θ,   θ = 2π (x_m - c U t / L) + φ,   A = C0 + C1 x_m + C2 x_m²,
// s(t) the envelope of ramp.hpp (start, ramp_time) that ramps the amplitude in; the period is
// T = L / (c U). Each point of the profile keeps its thickness offset y along the midline's
// normal: the point at (x, y) of the undeformed frame goes to
//   P = (x - y sin β, y_m + y cos β),   tan β = ∂y_m/∂x,
// so the midline keeps its abscissae (the law of the seed, which does not stretch it along
// itself) and the map is a near isometry across it: the enclosed area grows by ∫ 2 y_t
// (√(1 + y_m'²) - 1) dx, up to 1.2 % for the saithe (reported in the summary,
// `bodies.N.area_drift_max`). The body's frame may also translate at velocity V s(t) (the
// motion's optional `velocity`: a swimmer crossing fluid at rest), then is placed by the body's
// initial pose (mid-chord point, angle of attack).
// The velocity and acceleration of every point are the analytic time derivatives of P:
//   P_t = (-y (sin β)_t, ∂y_m/∂t + y (cos β)_t),   (sin β)_t = cos³β β', (cos β)_t = -tan β cos³β
//   β',
// with β' the rate of the slope ∂y_m/∂x; the second derivatives likewise (midline_motion.cpp).
// Ghosts (ghost_boundary.hpp) keep their initial body-fitted layout (bodies.hpp) and move with
// the material points of the map: each ghost r_g and its wall point r_w go where the map sends
// them, the normal at r_w turns with the map (n ∝ J⁻ᵀ n0, J = ∂P/∂x0), and the interpolation
// point is the mirror of the ghost across the tangent at r_w, r_I = r_w + M (r_g - r_w), M = I -
// 2 n nᵀ; the ghost takes the velocity and acceleration of r_w. For a rigid map this is the
// rigid path of bodies.cpp to round-off (tested).
#pragma once

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "sph/body_geometry.hpp"
#include "sph/case.hpp"
#include "sph/ghost_boundary.hpp"
#include "sph/ramp.hpp"

namespace sph {

// Where a material point of a body is at time t, its velocity and acceleration, and the
// Jacobian J = ∂x/∂x0 of the map from its place x0 at t = 0.
struct PointMotion {
  Vec position = Vec::Zero();
  Vec velocity = Vec::Zero();
  Vec acceleration = Vec::Zero();
  Mat jacobian = Mat::Identity();
};

// The midline and its derivatives at one abscissa (body frame): y_m, ∂y_m/∂t, ∂²y_m/∂t²,
// the slope ∂y_m/∂x, its ∂/∂x, ∂/∂t and ∂²/∂t².
struct MidlinePoint {
  double y = 0.0, y_t = 0.0, y_tt = 0.0;
  double slope = 0.0, slope_x = 0.0, slope_t = 0.0, slope_tt = 0.0;
};

class MidlineWave {
 public:
  // The wave of `motion` (kMidlineWave) on a profile of chord `chord` placed with its mid-chord
  // point at `centre`, turned by `angle` [rad, counter-clockwise], U = `velocity_scale`.
  MidlineWave(const MotionSpec& motion, double chord, const Vec& centre, double angle,
              double velocity_scale);

  // x: along the chord from the mid-chord point, in the body's frame.
  MidlinePoint midline(double x, double t) const;
  // The point that was at x0 (world, t = 0) at time t.
  PointMotion point(const Vec& x0, double t) const;
  // The amplitude law A(x_m), in chords.
  double amplitude(double xm) const;
  double period() const { return chord_ / (phase_speed_ * velocity_scale_); }

 private:
  std::array<double, 3> c_;
  double phase_speed_, phase_, chord_, velocity_scale_;
  Vec centre_, velocity_;
  Mat rotation_;
  Envelope envelope_;
};

// A polygon (a NACA profile) carried by a midline wave: its vertices go where the wave's map
// sends them, and the Solid answers for the deformed polygon. The reference point is the
// mid-chord point where the wave has it; the angle stays 0 (the turn is in the vertices).
class DeformingBody final : public BodyGeometry {
 public:
  DeformingBody(const Polygon& shape, std::shared_ptr<const MidlineWave> wave);
  // Places the polygon as the wave has it at time t.
  void deform(double t);
  const MidlineWave& wave() const { return *wave_; }
  double time() const { return t_; }
  // The enclosed area now and at t = 0 (the polygon's, shoelace formula).
  double area() const { return area_; }
  double initial_area() const { return area0_; }

 protected:
  double local_signed_distance(const Vec& x) const override { return current_->signed_distance(x); }
  SurfacePoint local_nearest(const Vec& x) const override { return current_->nearest(x); }
  std::vector<SurfacePoint> local_outline(double spacing) const override {
    return current_->outline(spacing);
  }
  double local_radius() const override { return current_->radius(); }

 private:
  std::vector<Vec> vertices0_;  // world, at t = 0
  Vec centre0_;
  std::shared_ptr<const MidlineWave> wave_;
  std::unique_ptr<Polygon> current_;  // in this body's frame (about the current mid-chord)
  double t_ = 0.0, area_ = 0.0, area0_ = 0.0;
};

// The ghost g0 (laid out at t = 0) moved with the wave to time t (header).
GhostPoint moved_ghost(const MidlineWave& wave, const GhostPoint& g0, double t);

// The enclosed area of a closed polygon (positive counter-clockwise).
double polygon_area(const std::vector<Vec>& vertices);

// The checks of a case's midline wave (case.cpp) that need its body: a NACA shape, a ramp, and
// a wave that does not fold the profile (the radius of curvature of the midline stays above
// the half thickness everywhere). Throws CaseError with the JSON Pointer.
void check_midline_wave(const BodySpec& body, const std::string& motion_path);
// The largest |A(x_m)| over [0, 1], in chords: how far the midline sweeps either way.
double midline_reach(const MotionSpec& m);
// The largest speed of the midline, s = 1: 2π c U max|A| plus the translation.
double midline_peak_speed(const MotionSpec& m, double velocity_scale);

}  // namespace sph
