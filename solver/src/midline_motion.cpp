#include "sph/midline_motion.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <numbers>
#include <stdexcept>

#include "sph/case_error.hpp"

namespace sph {
namespace {

constexpr double kTwoPi = 2.0 * std::numbers::pi;

Mat rotation(double a) {
  Mat r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

// s''(t) of the envelope (ramp.hpp: r''(ξ) = 2π sin(2πξ)), for the acceleration.
double envelope_acceleration(const Envelope& e, double t) {
  if (e.ramp_time <= 0) return 0.0;
  const double xi = (t - e.start) / e.ramp_time;
  if (xi <= 0 || xi >= 1) return 0.0;
  return kTwoPi * std::sin(kTwoPi * xi) / (e.ramp_time * e.ramp_time);
}

}  // namespace

MidlineWave::MidlineWave(const MotionSpec& m, double chord, const Vec& centre, double angle,
                         double velocity_scale)
    : c_(m.amplitude),
      phase_speed_(m.phase_speed),
      phase_(m.phase),
      chord_(chord),
      velocity_scale_(velocity_scale),
      centre_(centre),
      velocity_(m.velocity),
      rotation_(rotation(angle)),
      envelope_{m.start, m.ramp_time, 0.0} {
  if (!(chord > 0) || !(velocity_scale > 0)) {
    throw std::invalid_argument("midline wave: the chord and the velocity scale must be > 0");
  }
}

double MidlineWave::amplitude(double xm) const {
  return c_[0] + c_[1] * xm + c_[2] * xm * xm;
}

MidlinePoint MidlineWave::midline(double x, double t) const {
  const double L = chord_;
  const double xm = x / L + 0.5;
  const double k = kTwoPi / L;                                   // ∂θ/∂x
  const double w = kTwoPi * phase_speed_ * velocity_scale_ / L;  // -∂θ/∂t
  const double th = kTwoPi * (xm - phase_speed_ * velocity_scale_ * t / L) + phase_;
  const double c = std::cos(th), s = std::sin(th);
  // A and its x-derivatives, in lengths: L A(x_m), A'(x_m), A''(x_m) / L.
  const double a = L * amplitude(xm);
  const double ax = c_[1] + 2.0 * c_[2] * xm;
  const double axx = 2.0 * c_[2] / L;
  const double e = envelope_.value(t), et = envelope_.rate(t);
  const double ett = envelope_acceleration(envelope_, t);
  // f = A cos θ and its derivatives: ∂θ/∂t = -w, so ∂(cos θ)/∂t = w sin θ, ∂(sin θ)/∂t = -w cos θ.
  const double f = a * c, f_t = a * w * s, f_tt = -a * w * w * c;
  const double g = ax * c - a * k * s;  // ∂f/∂x
  const double g_x = axx * c - 2.0 * ax * k * s - a * k * k * c;
  const double g_t = ax * w * s + a * k * w * c;
  const double g_tt = -w * w * g;
  MidlinePoint p;
  p.y = e * f;
  p.y_t = et * f + e * f_t;
  p.y_tt = ett * f + 2.0 * et * f_t + e * f_tt;
  p.slope = e * g;
  p.slope_x = e * g_x;
  p.slope_t = et * g + e * g_t;
  p.slope_tt = ett * g + 2.0 * et * g_t + e * g_tt;
  return p;
}

PointMotion MidlineWave::point(const Vec& x0, double t) const {
  // The undeformed frame: x along the chord, y the offset from it.
  const Vec q = rotation_.transpose() * (x0 - centre_);
  const double x = q[0], y = q[1];
  const MidlinePoint m = midline(x, t);
  // sin β = σ c, cos β = c with σ = tan β = the slope, c = (1 + σ²)^(-1/2).
  const double sg = m.slope, c = 1.0 / std::sqrt(1.0 + sg * sg);
  const double c3 = c * c * c, c5 = c3 * c * c;
  const double sb = sg * c, cb = c;
  const double sb_t = c3 * m.slope_t, cb_t = -sg * c3 * m.slope_t;
  const double sb_tt = c3 * m.slope_tt - 3.0 * sg * c5 * m.slope_t * m.slope_t;
  const double cb_tt =
      -c3 * (m.slope_t * m.slope_t + sg * m.slope_tt) + 3.0 * sg * sg * c5 * m.slope_t * m.slope_t;
  const double sb_x = c3 * m.slope_x, cb_x = -sg * c3 * m.slope_x;
  const Vec local(x - y * sb, m.y + y * cb);
  const Vec local_t(-y * sb_t, m.y_t + y * cb_t);
  const Vec local_tt(-y * sb_tt, m.y_tt + y * cb_tt);
  Mat j;
  j << 1.0 - y * sb_x, -sb, m.slope + y * cb_x, cb;
  PointMotion p;
  p.position = centre_ + envelope_.integral(t) * velocity_ + rotation_ * local;
  p.velocity = envelope_.value(t) * velocity_ + rotation_ * local_t;
  p.acceleration = envelope_.rate(t) * velocity_ + rotation_ * local_tt;
  p.jacobian = rotation_ * j * rotation_.transpose();
  return p;
}

double polygon_area(const std::vector<Vec>& v) {
  double a2 = 0.0;
  for (std::size_t k = 0; k < v.size(); ++k) {
    const Vec& p = v[k];
    const Vec& q = v[(k + 1) % v.size()];
    a2 += p[0] * q[1] - q[0] * p[1];
  }
  return 0.5 * a2;
}

DeformingBody::DeformingBody(const Polygon& shape, std::shared_ptr<const MidlineWave> wave)
    : centre0_(shape.position()), wave_(std::move(wave)) {
  const Mat r = rotation(shape.angle());
  for (const Vec& v : shape.local_vertices()) vertices0_.push_back(shape.position() + r * v);
  area0_ = std::abs(polygon_area(vertices0_));
  deform(0.0);
}

void DeformingBody::deform(double t) {
  const Vec centre = wave_->point(centre0_, t).position;
  std::vector<Vec> local;
  local.reserve(vertices0_.size());
  for (const Vec& v : vertices0_) local.push_back(wave_->point(v, t).position - centre);
  current_ = std::make_unique<Polygon>(local, Vec::Zero());
  const Box b = current_->bounds();
  set_local_box(b.min, b.max);
  set_pose(centre, 0.0);
  area_ = std::abs(polygon_area(local));
  t_ = t;
}

GhostPoint moved_ghost(const MidlineWave& wave, const GhostPoint& g0, double t) {
  const Vec wall0 = g0.position + g0.distance * g0.normal;
  const PointMotion w = wave.point(wall0, t);
  const PointMotion p = wave.point(g0.position, t);
  GhostPoint g = g0;
  g.position = p.position;
  g.normal = (w.jacobian.inverse().transpose() * g0.normal).normalized();
  g.mirror = Mat::Identity() - 2.0 * g.normal * g.normal.transpose();
  g.distance = (w.position - p.position).norm();
  g.interpolation = w.position + g.mirror * (p.position - w.position);
  g.velocity = w.velocity;
  g.acceleration = w.acceleration;
  return g;
}

double midline_reach(const MotionSpec& m) {
  // A is a parabola: its extremes over [0, 1] are at the ends or at its vertex.
  const auto a = [&](double x) {
    return m.amplitude[0] + m.amplitude[1] * x + m.amplitude[2] * x * x;
  };
  double reach = std::max(std::abs(a(0.0)), std::abs(a(1.0)));
  if (m.amplitude[2] != 0) {
    const double v = -m.amplitude[1] / (2.0 * m.amplitude[2]);
    if (v > 0 && v < 1) reach = std::max(reach, std::abs(a(v)));
  }
  return reach;
}

double midline_peak_speed(const MotionSpec& m, double velocity_scale) {
  return kTwoPi * m.phase_speed * velocity_scale * midline_reach(m) + m.velocity.norm();
}

void check_midline_wave(const BodySpec& b, const std::string& motion_path) {
  if (b.shape != BodyShape::kNaca) {
    throw CaseError(motion_path + "/type",
                    "a midline wave needs a \"naca\" body (its midline is "
                    "the chord, from the head)");
  }
  if (!(b.motion.ramp_time > 0)) {
    throw CaseError(motion_path + "/ramp_time",
                    "must be > 0 for a midline wave: the profile starts undeformed and the wave's "
                    "amplitude ramps in over this time");
  }
  // Folding: the profile's normal offsets cross where the midline's curvature κ reaches 1/y_t.
  // |κ| <= |∂²y_m/∂x²| <= (|A''| + 4π |A'| + 4π² |A|) / L over every phase.
  const double t = ((b.naca[2] - '0') * 10 + (b.naca[3] - '0')) / 100.0;
  const auto& c = b.motion.amplitude;
  for (int k = 0; k <= 200; ++k) {
    const double xm = k / 200.0;
    const double a = c[0] + c[1] * xm + c[2] * xm * xm, ax = c[1] + 2.0 * c[2] * xm;
    const double kappa =
        std::abs(2.0 * c[2]) + 2.0 * kTwoPi * std::abs(ax) + kTwoPi * kTwoPi * std::abs(a);
    if (kappa * NacaProfile::half_thickness(t, xm) >= 1.0) {
      throw CaseError(motion_path + "/amplitude",
                      fmt::format("the wave can bend the profile tighter than its half thickness "
                                  "at x_m = {:.3f} (the profile would fold over itself)",
                                  xm));
    }
  }
}

}  // namespace sph
