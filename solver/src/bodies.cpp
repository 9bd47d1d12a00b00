#include "sph/bodies.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>
#include <unordered_map>

#include "sph/open_boundary.hpp"
#include "sph/ramp.hpp"
#include "sph/refinement.hpp"
#include "sph/wall_repulsion.hpp"
#include "sph/walls.hpp"

namespace sph {
namespace {

// A hash of points on cells of a given size, for the nearest-point tests of the ghost layout.
class PointGrid {
 public:
  explicit PointGrid(double cell) : inv_(1.0 / cell) {}
  void add(const Vec& x) { cells_[key(cell(x[0]), cell(x[1]))].push_back(x); }
  // True when some point lies closer than r (<= the cell size) to x.
  bool near(const Vec& x, double r) const {
    const long cx = cell(x[0]), cy = cell(x[1]);
    for (long oy = -1; oy <= 1; ++oy) {
      for (long ox = -1; ox <= 1; ++ox) {
        auto it = cells_.find(key(cx + ox, cy + oy));
        if (it == cells_.end()) continue;
        for (const Vec& q : it->second) {
          if ((q - x).squaredNorm() < r * r) return true;
        }
      }
    }
    return false;
  }

 private:
  long cell(double v) const { return static_cast<long>(std::floor(v * inv_)); }
  static long long key(long x, long y) {
    return (static_cast<long long>(x) << 32) ^ (y & 0xffffffffLL);
  }
  double inv_;
  std::unordered_map<long long, std::vector<Vec>> cells_;
};

Mat rotation(double a) {
  Mat r;
  r << std::cos(a), -std::sin(a), std::sin(a), std::cos(a);
  return r;
}

Envelope envelope_of(const MotionSpec& m) {
  return Envelope{m.start, m.ramp_time, m.duration.value_or(0.0)};
}

}  // namespace

void SolidSet::add(std::shared_ptr<const Solid> solid, int surfaces) {
  parts_.push_back(std::move(solid));
  first_surface_.push_back(surfaces_);
  surfaces_ += surfaces;
}

std::optional<SurfaceMirror> SolidSet::mirror(const Vec& x) const {
  for (std::size_t k = 0; k < parts_.size(); ++k) {
    if (auto m = parts_[k]->mirror(x)) {
      m->surface += first_surface_[k];
      return m;
    }
  }
  return std::nullopt;
}

bool SolidSet::inside(const Vec& x) const {
  return std::any_of(parts_.begin(), parts_.end(), [&](const auto& s) { return s->inside(x); });
}

Box SolidSet::layer_bounds(double depth) const {
  Box b{Vec::Constant(std::numeric_limits<double>::infinity()),
        Vec::Constant(-std::numeric_limits<double>::infinity())};
  for (const auto& s : parts_) {
    const Box p = s->layer_bounds(depth);
    b.min = b.min.cwiseMin(p.min);
    b.max = b.max.cwiseMax(p.max);
  }
  return b;
}

void SolidSet::find_inside(const Particles& particles, std::size_t rows,
                           std::vector<std::uint32_t>& out) const {
  for (const auto& s : parts_) s->find_inside(particles, rows, out);
}

std::vector<Vec> body_ghost_positions(const BodyGeometry& body, double dx, double depth) {
  // The outline, fine enough that its offsets are smooth curves.
  const std::vector<SurfacePoint> fine = body.outline(dx / 8.0);
  const std::size_t n = fine.size();
  const double tol = 0.1 * dx;
  std::vector<Vec> candidates;
  for (long k = 0;; ++k) {
    const double d = (static_cast<double>(k) + 0.5) * dx;
    if (d > depth + 1e-9 * dx) break;
    std::vector<Vec> q(n);
    std::vector<std::uint8_t> ok(n);
    for (std::size_t i = 0; i < n; ++i) {
      q[i] = fine[i].point - d * fine[i].normal;
      ok[i] = std::abs(body.signed_distance(q[i]) + d) < tol ? 1 : 0;
    }
    // Runs of valid points, cyclically; a closed curve when all are valid.
    const auto first_bad = std::find(ok.begin(), ok.end(), 0);
    if (first_bad == ok.end()) {
      double length = 0.0;
      for (std::size_t i = 0; i < n; ++i) length += (q[(i + 1) % n] - q[i]).norm();
      const long count = std::max(1L, std::lround(length / dx));
      const double step = length / static_cast<double>(count);
      double s = 0.0, next = 0.0;
      for (std::size_t i = 0; i < n; ++i) {
        const Vec& a = q[i];
        const Vec& b = q[(i + 1) % n];
        const double seg = (b - a).norm();
        while (next < s + seg && next < length - 0.5 * step) {
          candidates.push_back(a + (next - s) / seg * (b - a));
          next += step;
        }
        s += seg;
      }
      continue;
    }
    const std::size_t start = static_cast<std::size_t>(first_bad - ok.begin());
    std::vector<Vec> run;
    const auto flush = [&] {
      if (run.empty()) return;
      double length = 0.0;
      for (std::size_t i = 0; i + 1 < run.size(); ++i) length += (run[i + 1] - run[i]).norm();
      const long count = std::lround(length / dx) + 1;
      if (count <= 1) {
        candidates.push_back(run[run.size() / 2]);
      } else {
        const double step = length / static_cast<double>(count - 1);
        double s = 0.0, next = 0.0;
        for (std::size_t i = 0; i + 1 < run.size(); ++i) {
          const double seg = (run[i + 1] - run[i]).norm();
          while (next <= s + seg + 1e-12 && seg > 0) {
            candidates.push_back(run[i] + (next - s) / seg * (run[i + 1] - run[i]));
            next += step;
          }
          s += seg;
        }
      }
      run.clear();
    };
    for (std::size_t j = 0; j < n; ++j) {
      const std::size_t i = (start + j) % n;
      if (ok[i]) {
        run.push_back(q[i]);
      } else {
        flush();
      }
    }
    flush();
  }
  // No two ghosts closer than 0.6 dx; the outer layers first.
  PointGrid grid(dx);
  std::vector<Vec> kept;
  for (const Vec& c : candidates) {
    if (grid.near(c, 0.6 * dx)) continue;
    grid.add(c);
    kept.push_back(c);
  }
  // What the layers leave uncovered (a reflex corner), from a lattice: its nodes inside the
  // body within `depth` of the surface and 0.85 dx from every ghost.
  const Box b = body.bounds();
  for (double y = b.min[1] + 0.5 * dx; y < b.max[1]; y += dx) {
    for (double x = b.min[0] + 0.5 * dx; x < b.max[0]; x += dx) {
      const Vec p(x, y);
      const double d = body.signed_distance(p);
      if (d >= 0 || -d > depth || grid.near(p, 0.85 * dx)) continue;
      grid.add(p);
      kept.push_back(p);
    }
  }
  return kept;
}

std::vector<GhostPoint> ghost_points(const Solid& solid, const std::vector<Vec>& positions,
                                     const WendlandC2& kernel, double dx, int surface) {
  std::vector<GhostPoint> out;
  out.reserve(positions.size());
  const int reach = static_cast<int>(std::ceil(kernel.support / dx));
  for (const Vec& x : positions) {
    const auto m = solid.mirror(x);
    if (!m) throw std::logic_error("ghost_points: a ghost position is not inside its solid");
    GhostPoint g;
    g.position = x;
    g.interpolation = m->wall_point + m->map * (x - m->wall_point);
    g.normal = m->normal;
    g.distance = m->distance;
    g.mirror = m->map;
    g.surface = surface;
    double full = 0.0;
    for (int j = -reach; j <= reach; ++j) {
      for (int i = -reach; i <= reach; ++i) {
        const Vec node = g.interpolation + dx * Vec(i, j);
        const double r = (node - g.interpolation).norm();
        if (r < kernel.support && !solid.inside(node)) full += kernel.w(r) * dx * dx;
      }
    }
    g.full_shepard = full;
    out.push_back(g);
  }
  return out;
}

RigidState rigid_state(const MotionSpec& m, const Vec& position0, double angle0, double t) {
  RigidState s;
  s.position = position0;
  s.angle = angle0;
  if (m.type == MotionType::kFixed) return s;
  const Envelope e = envelope_of(m);
  const double value = e.value(t), rate = e.rate(t), integral = e.integral(t);
  if (m.type == MotionType::kTranslating) {
    s.position = position0 + integral * m.velocity;
    s.velocity = value * m.velocity;
    s.acceleration = rate * m.velocity;
  } else {
    const Vec axis = m.centre.value_or(position0);
    const double theta = m.omega * integral;
    s.angle = angle0 + theta;
    s.position = axis + rotation(theta) * (position0 - axis);
    s.omega = m.omega * value;
    s.alpha = m.omega * rate;
    const Vec r = s.position - axis;
    s.velocity = s.omega * Vec(-r[1], r[0]);
    s.acceleration = s.alpha * Vec(-r[1], r[0]) - s.omega * s.omega * r;
  }
  return s;
}

Bodies::Bodies(const Scene& scene) : specs_(scene.input.bodies), inflow_(scene.input.inflow) {
  for (const BodySpec& b : specs_) {
    geometry_.push_back(make_body_geometry(b));
    deforming_.emplace_back();
    if (b.motion.type == MotionType::kMidlineWave) {
      const auto& shape = dynamic_cast<const Polygon&>(*geometry_.back());
      auto wave = std::make_shared<MidlineWave>(b.motion, b.chord, shape.position(), shape.angle(),
                                                scene.input.reference.velocity);
      deforming_.back() = std::make_shared<DeformingBody>(shape, std::move(wave));
      geometry_.back() = deforming_.back();
    }
    position0_.push_back(geometry_.back()->position());
    angle0_.push_back(geometry_.back()->angle());
  }
  first_ghost_.assign(specs_.size() + 1, 0);
  area_drift_max_.assign(specs_.size(), 0.0);
}

void Bodies::initialise(Particles& particles, const Scene& scene, const Physics&) {
  // With the bodies' spring (wall_repulsion.hpp), a lattice particle within its reach of a
  // surface goes too: left there, the spring would push it off at t = 0 and set a fluid at rest
  // moving (a lattice cut by a curved surface has particles at any distance from it).
  const double reach = scene.input.scheme.body_repulsion ? kRepulsionReach * scene.dx : 0.0;
  const BodySpringPlace place(scene);
  std::vector<std::uint8_t> keep(particles.size(), 1);
  std::size_t inside = 0, near = 0;
  for (std::size_t i = 0; i < particles.size(); ++i) {
    if (particles.kind[i] != Kind::kFluid) continue;
    const Vec x = particles.position(i);
    const double margin = reach / static_cast<double>(1 << particles.level[i]);
    for (const auto& g : geometry_) {
      if (g->inside(x)) {
        ++inside;
      } else if (margin > 0 && g->near_box(x, margin) && g->signed_distance(x) < margin &&
                 place.acts_at(*g, g->nearest(x), particles.level[i])) {
        ++near;
      } else {
        continue;
      }
      keep[i] = 0;
      break;
    }
  }
  if (inside + near > 0) particles.compact(keep);
  removed_inside_ += inside;
  removed_near_ += near;
}

void Bodies::attach(GhostBoundary& ghosts, std::vector<std::size_t> first_ghost,
                    std::size_t first_surface) {
  if (first_ghost.size() != specs_.size() + 1) {
    throw std::invalid_argument("bodies: one ghost range per body expected");
  }
  ghosts_ = &ghosts;
  first_ghost_ = std::move(first_ghost);
  first_surface_ = first_surface;
  ghosts0_.assign(ghosts.ghosts().begin() + static_cast<std::ptrdiff_t>(first_ghost_.front()),
                  ghosts.ghosts().begin() + static_cast<std::ptrdiff_t>(first_ghost_.back()));
}

double Bodies::distance(const Vec& x) const {
  double d = std::numeric_limits<double>::infinity();
  for (const auto& g : geometry_) d = std::min(d, g->signed_distance(x));
  return d;
}

void Bodies::place(std::size_t b, const RigidState& s, StageContext& ctx) {
  geometry_[b]->set_pose(s.position, s.angle);
  const Mat q = rotation(s.angle - angle0_[b]);
  const Vec& p0 = position0_[b];
  auto& ghosts = ghosts_->ghosts();
  Particles& p = ctx.particles;
  const std::size_t k0 = first_ghost_[b], k1 = first_ghost_[b + 1];
  const std::size_t base = first_ghost_.front();
#pragma omp parallel for schedule(static)
  for (std::size_t k = k0; k < k1; ++k) {
    const GhostPoint& g0 = ghosts0_[k - base];
    GhostPoint& g = ghosts[k];
    g.position = s.position + q * (g0.position - p0);
    g.interpolation = s.position + q * (g0.interpolation - p0);
    g.normal = q * g0.normal;
    g.mirror = q * g0.mirror * q.transpose();
    const Vec wall = g.position + g.distance * g.normal;  // r_w
    g.velocity = s.point_velocity(wall);
    g.acceleration = s.point_acceleration(wall);
    const std::size_t i = ghosts_->particle_index(ctx.rows, k);
    p.r[0][i] = g.position[0];
    p.r[1][i] = g.position[1];
  }
}

void Bodies::deform(std::size_t b, DeformingBody& body, StageContext& ctx) {
  body.deform(ctx.t);
  area_drift_max_[b] =
      std::max(area_drift_max_[b], std::abs(body.area() / body.initial_area() - 1.0));
  auto& ghosts = ghosts_->ghosts();
  Particles& p = ctx.particles;
  const std::size_t k0 = first_ghost_[b], k1 = first_ghost_[b + 1];
  const std::size_t base = first_ghost_.front();
#pragma omp parallel for schedule(static)
  for (std::size_t k = k0; k < k1; ++k) {
    ghosts[k] = moved_ghost(body.wave(), ghosts0_[k - base], ctx.t);
    const std::size_t i = ghosts_->particle_index(ctx.rows, k);
    p.r[0][i] = ghosts[k].position[0];
    p.r[1][i] = ghosts[k].position[1];
  }
}

void Bodies::before_rates(StageContext& ctx) {
  if (!ghosts_) return;
  // The start-up force of an open channel, in the pressure condition of every body.
  const Vec frame = inflow_ ? inflow_acceleration(*inflow_, ctx.t) : Vec::Zero();
  for (std::size_t b = 0; b < specs_.size(); ++b) {
    BoundarySurface& surface = ghosts_->surfaces()[first_surface_ + b];
    surface.velocity = Vec::Zero();  // the body's velocity is per ghost (GhostPoint::velocity)
    surface.acceleration = -frame;
    if (specs_[b].motion.type == MotionType::kFixed) continue;
    if (deforming_[b]) {
      deform(b, *deforming_[b], ctx);
      continue;
    }
    place(b, rigid_state(specs_[b].motion, position0_[b], angle0_[b], ctx.t), ctx);
  }
}

void Bodies::add_to_summary(nlohmann::json& summary) const {
  auto& list = summary["bodies"] = nlohmann::json::array();
  for (std::size_t b = 0; b < specs_.size(); ++b) {
    const Box box = geometry_[b]->bounds();
    list.push_back({{"name", specs_[b].name},
                    {"ghosts", first_ghost_[b + 1] - first_ghost_[b]},
                    {"position", {geometry_[b]->position()[0], geometry_[b]->position()[1]}},
                    {"angle", geometry_[b]->angle()},
                    {"bounds", {box.min[0], box.min[1], box.max[0], box.max[1]}}});
    if (deforming_[b]) {
      // The enclosed area and its largest relative drift so far (midline_motion.hpp).
      list.back()["area"] = deforming_[b]->area();
      list.back()["area_initial"] = deforming_[b]->initial_area();
      list.back()["area_drift_max"] = area_drift_max_[b];
    }
  }
  summary["diagnostics"]["removed_inside_bodies"] = removed_inside_;
  if (removed_near_ > 0) summary["diagnostics"]["removed_within_spring_reach"] = removed_near_;
}

std::unique_ptr<GhostBoundary> make_ghost_boundary(const Scene& scene, Bodies* bodies) {
  const WendlandC2 kernel(scene.h);
  auto solids = std::make_shared<SolidSet>();
  std::vector<GhostPoint> ghosts;
  std::vector<BoundarySurface> surfaces;
  const auto& walls = scene.input.walls;
  if (!walls.empty()) {
    auto tank = std::make_shared<TankWalls>(scene.wall_extent, walls);
    ghosts =
        ghost_lattice(*tank, tank->lattice_coordinates(scene.dx, kernel.support), kernel, scene.dx);
    for (const auto& w : walls) surfaces.push_back({w.condition, w.velocity, Vec::Zero()});
    solids->add(tank, static_cast<int>(walls.size()));
  }
  std::vector<std::size_t> first_ghost;
  const std::size_t first_surface = surfaces.size();
  if (bodies) {
    const RefinementRegions regions = refinement_regions(scene, bodies);
    for (std::size_t b = 0; b < bodies->count(); ++b) {
      first_ghost.push_back(ghosts.size());
      const BodyGeometry& g = bodies->geometry(b);
      // At the spacing and h of the level its surface lies in.
      const int level = surface_level(regions, g, scene.dx);
      const double scale = 1.0 / static_cast<double>(1 << level);
      const WendlandC2 fine(scene.h * scale);
      const double dx = scene.dx * scale;
      auto points = ghost_points(g, body_ghost_positions(g, dx, fine.support), fine, dx,
                                 static_cast<int>(surfaces.size()));
      for (GhostPoint& p : points) p.level = static_cast<std::uint8_t>(level);
      ghosts.insert(ghosts.end(), points.begin(), points.end());
      surfaces.push_back({bodies->spec(b).condition, Vec::Zero(), Vec::Zero()});
      solids->add(bodies->shared_geometry(b), 1);
    }
    first_ghost.push_back(ghosts.size());
  }
  auto boundary = std::make_unique<GhostBoundary>(std::move(ghosts), std::move(surfaces), solids,
                                                  ghost_boundary_params(scene));
  if (bodies) bodies->attach(*boundary, std::move(first_ghost), first_surface);
  return boundary;
}

}  // namespace sph
