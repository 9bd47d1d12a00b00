#include "sph/body_geometry.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numbers>
#include <stdexcept>

namespace sph {
namespace {

double cross(const Vec& a, const Vec& b) {
  return a[0] * b[1] - a[1] * b[0];
}

// The outward normal of a counter-clockwise edge a -> b.
Vec edge_normal(const Vec& a, const Vec& b) {
  const Vec e = b - a;
  return Vec(e[1], -e[0]).normalized();
}

}  // namespace

void BodyGeometry::set_pose(const Vec& position, double angle) {
  position_ = position;
  angle_ = angle;
  const double c = std::cos(angle), s = std::sin(angle);
  rotation_ << c, -s, s, c;
}

SurfacePoint BodyGeometry::nearest(const Vec& x) const {
  const SurfacePoint l = local_nearest(to_local(x));
  return {position_ + rotation_ * l.point, rotation_ * l.normal};
}

bool BodyGeometry::thinner_than(const SurfacePoint& w, double depth, double step) const {
  for (double s = step; s < depth; s += step) {
    if (signed_distance(w.point - s * w.normal) > 0.0) return true;
  }
  return false;
}

std::vector<SurfacePoint> BodyGeometry::outline(double spacing) const {
  std::vector<SurfacePoint> out = local_outline(spacing);
  for (auto& s : out) {
    s.point = position_ + rotation_ * s.point;
    s.normal = rotation_ * s.normal;
  }
  return out;
}

Box BodyGeometry::bounds() const {
  // The box of the own frame's box, turned and placed.
  Box b{Vec::Constant(std::numeric_limits<double>::infinity()),
        Vec::Constant(-std::numeric_limits<double>::infinity())};
  for (int c = 0; c < 4; ++c) {
    const Vec corner((c & 1) ? local_hi_[0] : local_lo_[0], (c & 2) ? local_hi_[1] : local_lo_[1]);
    const Vec w = position_ + rotation_ * corner;
    b.min = b.min.cwiseMin(w);
    b.max = b.max.cwiseMax(w);
  }
  return b;
}

std::optional<SurfaceMirror> BodyGeometry::mirror(const Vec& x) const {
  const Vec xl = to_local(x);
  if ((xl.squaredNorm() > local_radius() * local_radius()) || local_signed_distance(xl) >= 0) {
    return std::nullopt;
  }
  const SurfacePoint s = local_nearest(xl);
  SurfaceMirror m;
  const Vec to_wall = s.point - xl;
  m.distance = to_wall.norm();
  // Towards the nearest surface point; on the surface itself, the surface's normal.
  const Vec n = m.distance > 1e-12 * local_radius() ? Vec(to_wall / m.distance) : s.normal;
  m.wall_point = position_ + rotation_ * s.point;
  m.normal = rotation_ * n;
  m.map = Mat::Identity() - 2.0 * m.normal * m.normal.transpose();
  m.surface = 0;
  return m;
}

bool BodyGeometry::inside(const Vec& x) const {
  const Vec xl = to_local(x);
  return xl.squaredNorm() < local_radius() * local_radius() && local_signed_distance(xl) < 0;
}

Box BodyGeometry::layer_bounds(double) const {
  return bounds();  // the layers lie inside the body
}

void BodyGeometry::find_inside(const Particles& particles, std::size_t rows,
                               std::vector<std::uint32_t>& out) const {
  const double r2 = local_radius() * local_radius();
  const double* x = particles.r[0].data();
  const double* y = particles.r[1].data();
  for (std::size_t i = 0; i < rows; ++i) {
    const double dx = x[i] - position_[0], dy = y[i] - position_[1];
    if (dx * dx + dy * dy >= r2 || particles.kind[i] != Kind::kFluid) continue;
    if (local_signed_distance(to_local(Vec(x[i], y[i]))) < 0) {
      out.push_back(static_cast<std::uint32_t>(i));
    }
  }
}

Circle::Circle(const Vec& centre, double radius) : radius_(radius) {
  if (!(radius > 0)) throw std::invalid_argument("circle: the radius must be > 0");
  set_local_box(Vec::Constant(-radius), Vec::Constant(radius));
  set_pose(centre, 0.0);
}

SurfacePoint Circle::local_nearest(const Vec& x) const {
  const double r = x.norm();
  const Vec n = r > 1e-12 * radius_ ? Vec(x / r) : Vec(1.0, 0.0);
  return {radius_ * n, n};
}

std::vector<SurfacePoint> Circle::local_outline(double spacing) const {
  const int n =
      std::max(8, static_cast<int>(std::lround(2.0 * std::numbers::pi * radius_ / spacing)));
  std::vector<SurfacePoint> out;
  out.reserve(static_cast<std::size_t>(n));
  for (int k = 0; k < n; ++k) {
    const double a = 2.0 * std::numbers::pi * k / n;
    const Vec nrm(std::cos(a), std::sin(a));
    out.push_back({radius_ * nrm, nrm});
  }
  return out;
}

Polygon::Polygon(const std::vector<Vec>& vertices, const Vec& reference) {
  if (vertices.size() < 3) throw std::invalid_argument("polygon: needs at least 3 vertices");
  for (const Vec& v : vertices) vertices_.push_back(v - reference);
  double area2 = 0.0;
  for (std::size_t k = 0; k < vertices_.size(); ++k) {
    area2 += cross(vertices_[k], vertices_[(k + 1) % vertices_.size()]);
  }
  if (area2 == 0.0) throw std::invalid_argument("polygon: encloses no area");
  if (area2 < 0) std::reverse(vertices_.begin(), vertices_.end());
  const std::size_t n = vertices_.size();
  lo_ = hi_ = vertices_[0];
  for (std::size_t k = 0; k < n; ++k) {
    edge_normals_.push_back(edge_normal(vertices_[k], vertices_[(k + 1) % n]));
    lo_ = lo_.cwiseMin(vertices_[k]);
    hi_ = hi_.cwiseMax(vertices_[k]);
    radius_ = std::max(radius_, vertices_[k].norm());
  }
  for (std::size_t k = 0; k < n; ++k) {
    vertex_normals_.push_back((edge_normals_[(k + n - 1) % n] + edge_normals_[k]).normalized());
  }
  radius_ *= 1.0 + 1e-12;
  set_local_box(lo_, hi_);
  set_pose(reference, 0.0);
}

bool Polygon::local_inside(const Vec& x) const {
  if ((x.array() < lo_.array()).any() || (x.array() > hi_.array()).any()) return false;
  bool in = false;
  const std::size_t n = vertices_.size();
  for (std::size_t k = 0, j = n - 1; k < n; j = k++) {
    const Vec& a = vertices_[k];
    const Vec& b = vertices_[j];
    if ((a[1] > x[1]) != (b[1] > x[1]) &&
        x[0] < (b[0] - a[0]) * (x[1] - a[1]) / (b[1] - a[1]) + a[0]) {
      in = !in;
    }
  }
  return in;
}

SurfacePoint Polygon::closest(const Vec& x, double& distance) const {
  const std::size_t n = vertices_.size();
  double best = std::numeric_limits<double>::infinity();
  SurfacePoint s;
  for (std::size_t k = 0; k < n; ++k) {
    const Vec& a = vertices_[k];
    const Vec e = vertices_[(k + 1) % n] - a;
    const double t = std::clamp((x - a).dot(e) / e.squaredNorm(), 0.0, 1.0);
    const Vec q = a + t * e;
    const double d2 = (x - q).squaredNorm();
    if (d2 < best) {
      best = d2;
      s.point = q;
      // At a vertex the normal of the surface is that of neither edge: their mean.
      s.normal = t <= 0.0   ? vertex_normals_[k]
                 : t >= 1.0 ? vertex_normals_[(k + 1) % n]
                            : edge_normals_[k];
    }
  }
  distance = std::sqrt(best);
  return s;
}

double Polygon::local_signed_distance(const Vec& x) const {
  double d;
  closest(x, d);
  return local_inside(x) ? -d : d;
}

SurfacePoint Polygon::local_nearest(const Vec& x) const {
  double d;
  return closest(x, d);
}

std::vector<SurfacePoint> Polygon::local_outline(double spacing) const {
  // Points equally spaced in arc length along the perimeter, from vertex 0, with the normal of
  // the edge each lies on.
  const std::size_t n = vertices_.size();
  double perimeter = 0.0;
  for (std::size_t k = 0; k < n; ++k) perimeter += (vertices_[(k + 1) % n] - vertices_[k]).norm();
  const long count = std::max(8L, std::lround(perimeter / spacing));
  const double step = perimeter / static_cast<double>(count);
  std::vector<SurfacePoint> out;
  out.reserve(static_cast<std::size_t>(count));
  std::size_t k = 0;
  double edge_start = 0.0;  // arc length at vertex k
  for (long q = 0; q < count; ++q) {
    const double s = static_cast<double>(q) * step;
    double len = (vertices_[(k + 1) % n] - vertices_[k]).norm();
    while (s >= edge_start + len && k + 1 < n) {
      edge_start += len;
      ++k;
      len = (vertices_[(k + 1) % n] - vertices_[k]).norm();
    }
    const Vec& a = vertices_[k];
    const Vec e = vertices_[(k + 1) % n] - a;
    const double f = std::clamp((s - edge_start) / len, 0.0, 1.0);
    out.push_back({a + f * e, f == 0.0 ? vertex_normals_[k] : edge_normals_[k]});
  }
  return out;
}

double NacaProfile::half_thickness(double t, double xi) {
  xi = std::clamp(xi, 0.0, 1.0);
  return 5.0 * t *
         (0.2969 * std::sqrt(xi) - 0.1260 * xi - 0.3516 * xi * xi + 0.2843 * xi * xi * xi -
          0.1036 * xi * xi * xi * xi);
}

double NacaProfile::camber_line(double m, double p, double xi) {
  if (m == 0.0) return 0.0;
  return xi < p ? m / (p * p) * (2.0 * p * xi - xi * xi)
                : m / ((1.0 - p) * (1.0 - p)) * (1.0 - 2.0 * p + 2.0 * p * xi - xi * xi);
}

namespace {

std::vector<Vec> naca_vertices(const std::string& d, double chord, int per_side) {
  if (d.size() != 4) throw std::invalid_argument("naca: four digits expected");
  const double m = (d[0] - '0') / 100.0, p = (d[1] - '0') / 10.0;
  const double t = ((d[2] - '0') * 10 + (d[3] - '0')) / 100.0;
  const auto surface = [&](double xi, double side) {
    const double yt = NacaProfile::half_thickness(t, xi);
    const double yc = NacaProfile::camber_line(m, p, xi);
    double slope = 0.0;
    if (m > 0) {
      slope = xi < p ? 2.0 * m / (p * p) * (p - xi) : 2.0 * m / ((1 - p) * (1 - p)) * (p - xi);
    }
    const double th = std::atan(slope);
    // The mid-chord point is the origin.
    return Vec(chord * (xi - side * yt * std::sin(th) - 0.5),
               chord * (yc + side * yt * std::cos(th)));
  };
  std::vector<Vec> v;
  // Upper surface from the trailing edge to the leading edge, then the lower one back: the
  // closed trailing edge is one vertex.
  for (int k = per_side; k >= 0; --k) {
    const double xi = 0.5 * (1.0 - std::cos(std::numbers::pi * k / per_side));
    v.push_back(surface(xi, 1.0));
  }
  for (int k = 1; k < per_side; ++k) {
    const double xi = 0.5 * (1.0 - std::cos(std::numbers::pi * k / per_side));
    v.push_back(surface(xi, -1.0));
  }
  return v;
}

}  // namespace

NacaProfile::NacaProfile(const std::string& digits, double chord, const Vec& centre,
                         double alpha_degrees, int points_per_side)
    : Polygon(naca_vertices(digits, chord, points_per_side), Vec::Zero()),
      t_(((digits[2] - '0') * 10 + (digits[3] - '0')) / 100.0) {
  set_pose(centre, -alpha_degrees * std::numbers::pi / 180.0);
}

std::shared_ptr<BodyGeometry> make_body_geometry(const BodySpec& spec) {
  switch (spec.shape) {
    case BodyShape::kCircle:
      return std::make_shared<Circle>(spec.centre, spec.radius);
    case BodyShape::kNaca:
      return std::make_shared<NacaProfile>(spec.naca, spec.chord, spec.centre,
                                           spec.angle_of_attack);
    case BodyShape::kPolygon:
      return std::make_shared<Polygon>(spec.points, spec.centre);
  }
  throw std::logic_error("unknown body shape");
}

}  // namespace sph
