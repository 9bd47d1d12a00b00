#include "sph/case.hpp"

#include "sph/body_geometry.hpp"
#include "sph/json_reader.hpp"
#include "sph/midline_motion.hpp"
#include "sph/refinement_region.hpp"

#include <fmt/format.h>

#include <algorithm>
#include <cmath>
#include <limits>

namespace sph {
namespace {

FluidSpec read_fluid(JsonReader r) {
  FluidSpec f;
  f.rho0 = r.number("rho0");
  r.require(f.rho0 > 0, "rho0", "must be > 0");
  f.nu = r.number("nu");
  r.require(f.nu >= 0, "nu", "must be >= 0");
  f.c0 = r.optional_number("c0");
  if (f.c0) r.require(*f.c0 > 0, "c0", "must be > 0");
  r.finish();
  return f;
}

ReferenceSpec read_reference(JsonReader r) {
  ReferenceSpec s;
  s.velocity = r.number("velocity");
  r.require(s.velocity > 0, "velocity", "must be > 0");
  s.length = r.number("length");
  r.require(s.length > 0, "length", "must be > 0");
  r.finish();
  return s;
}

DomainSpec read_domain(JsonReader r) {
  DomainSpec d;
  d.min = r.vector("min");
  d.max = r.vector("max");
  for (int k = 0; k < kDim; ++k) {
    if (!(d.max[k] > d.min[k])) {
      throw CaseError(r.path_of("max") + "/" + std::to_string(k), "must be > min");
    }
  }
  d.periodic = r.has("periodic") ? r.booleans("periodic") : std::array<bool, kDim>{};
  r.finish();
  return d;
}

InitialSpec read_initial(JsonReader r) {
  InitialSpec s;
  const std::string flow = r.choice("flow", {"rest", "uniform", "taylor_green"}, "rest");
  if (flow == "uniform") {
    s.flow = InitialFlow::kUniform;
    s.velocity = r.vector("velocity");
  } else if (flow == "taylor_green") {
    s.flow = InitialFlow::kTaylorGreen;
  }
  const std::string lattice = r.choice("lattice", {"square", "hexagonal"}, "square");
  s.lattice = lattice == "hexagonal" ? Lattice::kHexagonal : Lattice::kSquare;
  s.background_pressure = r.number("background_pressure", 0.0);
  s.jitter = r.number("jitter", s.jitter);
  r.require(s.jitter >= 0 && s.jitter <= 0.5, "jitter", "must be in [0, 0.5]");
  if (r.has("packing")) {
    const nlohmann::json& v = r.value("packing");
    if (v.is_boolean()) {
      if (v.get<bool>()) s.packing = PackingSpec{};
    } else {
      JsonReader pr(v, r.path_of("packing"));
      PackingSpec p;
      p.iterations = pr.integer("iterations", p.iterations);
      pr.require(p.iterations >= 0 && p.iterations <= 100000, "iterations",
                 "must be in [0, 100000]");
      p.band = pr.optional_number("band");
      if (p.band) pr.require(*p.band > 0, "band", "must be > 0");
      pr.finish();
      s.packing = p;
    }
  }
  r.finish();
  return s;
}

SchemeSpec read_scheme(JsonReader r) {
  SchemeSpec s;
  s.delta = r.number("delta", s.delta);
  r.require(s.delta >= 0 && s.delta <= 1, "delta", "must be in [0, 1]");
  s.tic = r.boolean("tic", s.tic);
  s.shifting = r.boolean("shifting", s.shifting);
  s.cfl = r.number("cfl", s.cfl);
  r.require(s.cfl > 0 && s.cfl <= 2.5, "cfl", "must be in (0, 2.5]");
  s.h_over_dx = r.number("h_over_dx", s.h_over_dx);
  r.require(s.h_over_dx >= 1 && s.h_over_dx <= 4, "h_over_dx", "must be in [1, 4]");
  s.shifting_cap = r.number("shifting_cap", s.shifting_cap);
  r.require(s.shifting_cap > 0 && s.shifting_cap <= 1, "shifting_cap", "must be in (0, 1]");
  s.multirate = r.boolean("multirate", s.multirate);
  s.neighbour_skin = r.number("neighbour_skin", s.neighbour_skin);
  r.require(s.neighbour_skin >= 0 && s.neighbour_skin <= 4, "neighbour_skin", "must be in [0, 4]");
  s.neighbour_skin_by_level = r.boolean("neighbour_skin_by_level", s.neighbour_skin_by_level);
  s.shifting_scale = r.number("shifting_scale", s.shifting_scale);
  r.require(s.shifting_scale >= 0 && s.shifting_scale <= 10, "shifting_scale",
            "must be in [0, 10]");
  const std::string weight = r.choice("shifting_weight", {"paper", "volume"}, "paper");
  s.shifting_volume = weight == "volume";
  s.shifting_correction = r.boolean("shifting_correction", s.shifting_correction);
  s.shifting_peak_speed = r.choice("shifting_speed", {"peak", "reference"}, "peak") == "peak";
  s.empty_dry_ghosts = r.choice("dry_ghosts", {"empty", "full"}, "empty") == "empty";
  s.wall_repulsion = r.boolean("wall_repulsion", s.wall_repulsion);
  s.body_repulsion = r.boolean("body_repulsion", s.body_repulsion);
  s.body_repulsion_thin_only =
      r.choice("body_repulsion_where", {"surface", "thin"}, "surface") == "thin";
  r.require(s.body_repulsion || !s.body_repulsion_thin_only, "body_repulsion_where",
            "\"thin\" needs body_repulsion = true");
  const std::string viscous =
      r.choice("viscous", {"monaghan_gingold", "morris", "morris_corrected"}, "monaghan_gingold");
  s.viscous = viscous == "morris"             ? ViscousOperator::kMorris
              : viscous == "morris_corrected" ? ViscousOperator::kMorrisCorrected
                                              : ViscousOperator::kMonaghanGingold;
  r.finish();
  return s;
}

OutputSpec read_output(JsonReader r, double end_time) {
  OutputSpec o;
  o.every = r.number("every");
  r.require(o.every > 0, "every", "must be > 0");
  o.snapshot_every = r.number("snapshot_every", end_time);
  r.require(o.snapshot_every > 0, "snapshot_every", "must be > 0");
  if (r.has("snapshot_times")) {
    const std::string path = r.path_of("snapshot_times");
    const nlohmann::json& v = r.value("snapshot_times");
    if (!v.is_array()) throw CaseError(path, "must be an array of times");
    for (std::size_t k = 0; k < v.size(); ++k) {
      const std::string at = path + "/" + std::to_string(k);
      if (!v[k].is_number()) throw CaseError(at, "must be a number");
      const double t = v[k].get<double>();
      if (t <= 0) throw CaseError(at, "must be > 0 (t = 0 is always written)");
      if (!o.snapshot_times.empty() && t <= o.snapshot_times.back()) {
        throw CaseError(at, "must be later than the time before it (the list is ascending)");
      }
      o.snapshot_times.push_back(t);
    }
  }
  r.finish();
  return o;
}

// A small tolerance for geometry that should lie on the domain's boundary.
double slack(const DomainSpec& d) {
  return 1e-9 * (d.max - d.min).maxCoeff();
}

ColumnSpec read_column(JsonReader r, const DomainSpec& domain) {
  ColumnSpec c;
  c.origin = r.vector("origin", domain.min);
  c.width = r.number("width");
  r.require(c.width > 0, "width", "must be > 0");
  c.height = r.number("height");
  r.require(c.height > 0, "height", "must be > 0");
  r.finish();
  const double e = slack(domain);
  for (int d = 0; d < kDim; ++d) {
    if (c.origin[d] < domain.min[d] - e) {
      throw CaseError(r.path_of("origin") + "/" + std::to_string(d), "must lie in the domain");
    }
  }
  r.require(c.origin[0] + c.width <= domain.max[0] + e, "width", "must fit in the domain");
  r.require(c.origin[1] + c.height <= domain.max[1] + e, "height", "must fit in the domain");
  return c;
}

// The sides of the rectangular domain, by name, as walls and sponges name them.
const std::vector<std::string> kSideNames = {"left", "right", "bottom", "top"};
WallSpec side_named(const std::string& name) {
  WallSpec side;
  side.axis = name == "left" || name == "right" ? 0 : 1;
  side.high = name == "right" || name == "top";
  return side;
}

std::vector<WallSpec> read_walls(const nlohmann::json& v, const std::string& path,
                                 const DomainSpec& domain) {
  if (!v.is_array()) throw CaseError(path, "must be an array of walls");
  static_assert(kDim == 2, "the sides below are those of a rectangle");
  std::vector<WallSpec> walls;
  for (std::size_t k = 0; k < v.size(); ++k) {
    JsonReader r(v[k], path + "/" + std::to_string(k));
    WallSpec w = side_named(r.choice("side", kSideNames));
    w.condition = r.choice("condition", {"free_slip", "no_slip"}, "free_slip") == "no_slip"
                      ? WallCondition::kNoSlip
                      : WallCondition::kFreeSlip;
    w.velocity = r.vector("velocity", Vec::Zero());
    r.require(w.velocity[w.axis] == 0.0, "velocity", "must be tangential to the wall");
    r.finish();
    r.require(!domain.periodic[static_cast<std::size_t>(w.axis)], "side",
              "is on a periodic axis, which has no walls");
    for (const auto& o : walls) {
      r.require(o.axis != w.axis || o.high != w.high, "side", "has a wall already");
    }
    walls.push_back(w);
  }
  return walls;
}

std::vector<ProbeSpec> read_probes(const nlohmann::json& v, const std::string& path,
                                   const DomainSpec& domain) {
  if (!v.is_array()) throw CaseError(path, "must be an array of probes");
  std::vector<ProbeSpec> probes;
  for (std::size_t k = 0; k < v.size(); ++k) {
    JsonReader r(v[k], path + "/" + std::to_string(k));
    ProbeSpec p;
    p.name = r.string("name");
    r.require(
        !p.name.empty() && p.name != "t" && p.name.find_first_of(",\n\"") == std::string::npos,
        "name", "must be a non-empty name other than t, without commas or quotes");
    for (const auto& o : probes) r.require(o.name != p.name, "name", "is taken by another probe");
    const std::string type = r.choice("type", {"pressure", "front", "height"});
    if (type == "pressure") {
      p.type = ProbeType::kPressure;
      p.point = r.vector("point");
      const double e = slack(domain);
      for (int d = 0; d < kDim; ++d) {
        if (p.point[d] < domain.min[d] - e || p.point[d] > domain.max[d] + e) {
          throw CaseError(r.path_of("point") + "/" + std::to_string(d), "must lie in the domain");
        }
      }
    } else if (type == "front") {
      p.type = ProbeType::kFront;
      p.layer = r.optional_number("layer");
      if (p.layer) r.require(*p.layer > 0, "layer", "must be > 0");
    } else {
      p.type = ProbeType::kHeight;
      p.x = r.number("x");
      r.require(p.x >= domain.min[0] && p.x <= domain.max[0], "x", "must lie in the domain");
    }
    r.finish();
    probes.push_back(std::move(p));
  }
  return probes;
}

// The keys of a midline wave (midline_motion.hpp); its checks that need the body come later.
void read_midline_wave(JsonReader& r, MotionSpec& m) {
  m.type = MotionType::kMidlineWave;
  if (r.has("amplitude")) {
    const auto& a = r.value("amplitude");
    const std::string path = r.path_of("amplitude");
    if (!a.is_array() || a.size() != 3) {
      throw CaseError(path, "must be the three coefficients [C0, C1, C2] of A(x_m)");
    }
    for (std::size_t k = 0; k < 3; ++k) {
      if (!a[k].is_number() || !std::isfinite(a[k].get<double>())) {
        throw CaseError(path + "/" + std::to_string(k), "must be a finite number");
      }
      m.amplitude[k] = a[k].get<double>();
    }
  }
  m.phase_speed = r.number("phase_speed", m.phase_speed);
  r.require(m.phase_speed > 0, "phase_speed", "must be > 0 (the wave runs from head to tail)");
  m.phase = r.number("phase", 0.0);
  m.velocity = r.vector("velocity", Vec::Zero());
  if (r.has("duration")) {
    throw CaseError(r.path_of("duration"),
                    "a midline wave does not stop; a duration is for the rigid motions");
  }
}

MotionSpec read_motion(JsonReader r) {
  MotionSpec m;
  const std::string type =
      r.choice("type", {"fixed", "translating", "rotating", "midline_wave"}, "fixed");
  if (type == "midline_wave") {
    read_midline_wave(r, m);
  } else if (type == "translating") {
    m.type = MotionType::kTranslating;
    m.velocity = r.vector("velocity");
  } else if (type == "rotating") {
    m.type = MotionType::kRotating;
    m.omega = r.number("omega");
    if (r.has("centre")) m.centre = r.vector("centre");
  }
  if (m.type != MotionType::kFixed) {
    m.start = r.number("start", 0.0);
    r.require(m.start >= 0, "start", "must be >= 0");
    m.ramp_time = r.number("ramp_time", 0.0);
    r.require(m.ramp_time >= 0, "ramp_time", "must be >= 0");
    if (m.type != MotionType::kMidlineWave) m.duration = r.optional_number("duration");
    if (m.duration) {
      r.require(*m.duration >= m.ramp_time, "duration", "must be at least the ramp time");
    }
  }
  r.finish();
  return m;
}

// Whether the digits name a NACA 4-digit profile: max camber m (per cent), its position p
// (tenths), thickness tt (per cent), with p > 0 when m > 0.
bool valid_naca(const std::string& d) {
  if (d.size() != 4) return false;
  for (char c : d) {
    if (c < '0' || c > '9') return false;
  }
  const int m = d[0] - '0', p = d[1] - '0', t = (d[2] - '0') * 10 + (d[3] - '0');
  return t > 0 && (m == 0 || p > 0);
}

// Twice the signed area of a polygon (positive counter-clockwise), and whether two of its
// edges cross.
double twice_area(const std::vector<Vec>& p) {
  double a = 0;
  for (std::size_t k = 0; k < p.size(); ++k) {
    const Vec& u = p[k];
    const Vec& v = p[(k + 1) % p.size()];
    a += u[0] * v[1] - v[0] * u[1];
  }
  return a;
}
bool self_intersecting(const std::vector<Vec>& p) {
  const auto cross = [](const Vec& a, const Vec& b) { return a[0] * b[1] - a[1] * b[0]; };
  const std::size_t n = p.size();
  for (std::size_t i = 0; i < n; ++i) {
    const Vec a = p[i], b = p[(i + 1) % n];
    for (std::size_t j = i + 2; j < n; ++j) {
      if (i == 0 && j == n - 1) continue;  // adjacent through the closing edge
      const Vec c = p[j], d = p[(j + 1) % n];
      const double d1 = cross(b - a, c - a), d2 = cross(b - a, d - a);
      const double d3 = cross(d - c, a - c), d4 = cross(d - c, b - c);
      if (d1 * d2 < 0 && d3 * d4 < 0) return true;
    }
  }
  return false;
}

std::vector<BodySpec> read_bodies(const nlohmann::json& v, const std::string& path,
                                  const DomainSpec& domain) {
  if (!v.is_array()) throw CaseError(path, "must be an array of bodies");
  std::vector<BodySpec> bodies;
  for (std::size_t k = 0; k < v.size(); ++k) {
    JsonReader r(v[k], path + "/" + std::to_string(k));
    BodySpec b;
    b.name = r.string("name");
    r.require(!b.name.empty() && b.name.find_first_of(",\n\"") == std::string::npos, "name",
              "must be a non-empty name without commas or quotes");
    for (const auto& o : bodies) r.require(o.name != b.name, "name", "is taken by another body");
    const std::string shape = r.choice("shape", {"circle", "naca", "polygon"});
    // A box that holds the body, to check that it lies in the domain.
    Vec lo, hi;
    if (shape == "circle") {
      b.shape = BodyShape::kCircle;
      b.centre = r.vector("centre");
      b.radius = r.number("radius");
      r.require(b.radius > 0, "radius", "must be > 0");
      lo = b.centre - Vec::Constant(b.radius);
      hi = b.centre + Vec::Constant(b.radius);
    } else if (shape == "naca") {
      b.shape = BodyShape::kNaca;
      b.naca = r.string("naca");
      r.require(valid_naca(b.naca), "naca",
                "must be the four digits of a NACA 4-digit profile, e.g. \"0012\"");
      b.chord = r.number("chord");
      r.require(b.chord > 0, "chord", "must be > 0");
      b.centre = r.vector("centre", Vec::Zero());
      b.angle_of_attack = r.number("angle_of_attack", 0.0);
      r.require(std::abs(b.angle_of_attack) <= 90, "angle_of_attack", "must be in [-90, 90]");
      // The profile lies within half a chord, plus half its thickness and its camber, of the
      // mid-chord point, whatever its angle.
      const double thickness = ((b.naca[2] - '0') * 10 + (b.naca[3] - '0')) / 100.0;
      const double camber = (b.naca[0] - '0') / 100.0;
      const double reach = b.chord * (0.5 + 0.5 * thickness + camber);
      lo = b.centre - Vec::Constant(reach);
      hi = b.centre + Vec::Constant(reach);
    } else {
      b.shape = BodyShape::kPolygon;
      const auto& pts = r.value("points");
      const std::string pp = r.path_of("points");
      if (!pts.is_array() || pts.size() < 3) {
        throw CaseError(pp, "must be an array of at least 3 points");
      }
      lo = Vec::Constant(std::numeric_limits<double>::infinity());
      hi = -lo;
      for (std::size_t q = 0; q < pts.size(); ++q) {
        const std::string qp = pp + "/" + std::to_string(q);
        if (!pts[q].is_array() || pts[q].size() != static_cast<std::size_t>(kDim)) {
          throw CaseError(qp, "must be an array of 2 numbers");
        }
        Vec x;
        for (int d = 0; d < kDim; ++d) {
          const auto& c = pts[q][static_cast<std::size_t>(d)];
          if (!c.is_number() || !std::isfinite(c.get<double>())) {
            throw CaseError(qp + "/" + std::to_string(d), "must be a finite number");
          }
          x[d] = c.get<double>();
        }
        b.points.push_back(x);
        lo = lo.cwiseMin(x);
        hi = hi.cwiseMax(x);
      }
      if (std::abs(twice_area(b.points)) <= 1e-12 * (hi - lo).squaredNorm()) {
        throw CaseError(pp, "must enclose an area");
      }
      if (self_intersecting(b.points)) throw CaseError(pp, "must not cross itself");
      b.centre = 0.5 * (lo + hi);
    }
    b.condition = r.choice("condition", {"free_slip", "no_slip"}, "no_slip") == "free_slip"
                      ? WallCondition::kFreeSlip
                      : WallCondition::kNoSlip;
    if (auto m = r.optional_object("motion")) b.motion = read_motion(*m);
    if (b.motion.type == MotionType::kMidlineWave) {
      check_midline_wave(b, r.path_of("motion"));
      hi[1] += b.chord * midline_reach(b.motion);  // the widest sweep of the midline
      lo[1] -= b.chord * midline_reach(b.motion);
    }
    r.finish();
    for (int d = 0; d < kDim; ++d) {
      if (lo[d] <= domain.min[d] || hi[d] >= domain.max[d]) {
        throw CaseError(r.path(), "must lie inside the domain");
      }
    }
    bodies.push_back(std::move(b));
  }
  return bodies;
}

std::vector<RefinementSpec> read_refinement(const nlohmann::json& v, const std::string& path,
                                            const Case& c) {
  if (!v.is_array()) throw CaseError(path, "must be an array of refinement regions");
  std::vector<RefinementSpec> regions;
  std::vector<std::shared_ptr<const BodyGeometry>> bodies;
  for (std::size_t k = 0; k < v.size(); ++k) {
    JsonReader r(v[k], path + "/" + std::to_string(k));
    RefinementSpec s;
    const std::int64_t level = r.integer("level");
    r.require(level >= 1 && level <= 8, "level", "must be in [1, 8] (level 0 is the coarsest, dx)");
    s.level = static_cast<int>(level);
    const int shapes = int(r.has("box")) + int(r.has("circle")) + int(r.has("body"));
    if (shapes != 1)
      throw CaseError(r.path(), "needs exactly one of \"box\", \"circle\", \"body\"");
    std::shared_ptr<const BodyGeometry> body;
    if (r.has("box")) {
      s.shape = RegionShape::kBox;
      JsonReader b = r.object("box");
      s.min = b.vector("min");
      s.max = b.vector("max");
      b.finish();
      r.require((s.max.array() > s.min.array()).all(), "box", "is empty: min must lie below max");
    } else if (r.has("circle")) {
      s.shape = RegionShape::kCircle;
      JsonReader b = r.object("circle");
      s.centre = b.vector("centre");
      s.radius = b.number("radius");
      b.require(s.radius > 0, "radius", "must be > 0 (the region is empty)");
      b.finish();
    } else {
      s.shape = RegionShape::kBody;
      s.body = r.string("body");
      const auto it = std::find_if(c.bodies.begin(), c.bodies.end(),
                                   [&](const BodySpec& b) { return b.name == s.body; });
      r.require(it != c.bodies.end(), "body", "names no body of the case's \"bodies\"");
      body = make_body_geometry(*it);
      s.distance = r.number("distance");
      r.require(s.distance > 0, "distance", "must be > 0 (the band is empty)");
      s.wake = r.number("wake", 0.0);
      r.require(s.wake >= 0, "wake", "must be >= 0");
    }
    r.finish();
    regions.push_back(s);
    bodies.push_back(std::move(body));
  }
  // Nesting: every point of a level k region's outline inside the domain lies inside the level
  // k - 1 regions (level 1 inside the domain, which is level 0).
  const RefinementRegions all(regions, bodies);
  const double spacing = 0.25 * c.dx;
  const double tol = 1e-9 * (c.domain.max - c.domain.min).norm();
  for (std::size_t k = 0; k < regions.size(); ++k) {
    const int level = regions[k].level;
    if (level == 1) continue;
    for (const Vec& x : all.regions()[k].outline(spacing)) {
      const bool in_domain =
          (x.array() > c.domain.min.array()).all() && (x.array() < c.domain.max.array()).all();
      if (in_domain && all.distance(level - 1, x) > tol) {
        throw CaseError(path + "/" + std::to_string(k),
                        fmt::format("is not nested: its point ({:.4g}, {:.4g}) lies outside every "
                                    "level {} region (level k must lie inside level k - 1)",
                                    x[0], x[1], level - 1));
      }
    }
  }
  return regions;
}

// The sponge's sides: each a wall's or the open channel's inflow side; by default all of them.
SpongeSpec read_sponge(JsonReader& r, const Case& c) {
  SpongeSpec s;
  s.width = r.number("width", 2.0 * c.reference.length);
  r.require(s.width > 0, "width", "must be > 0");
  s.strength = r.number("strength", 0.0);
  r.require(s.strength >= 0, "strength", "must be >= 0 (0: the default 9 c0 / width)");
  const auto has_wall = [&](const WallSpec& side) {
    for (const auto& w : c.walls) {
      if (w.axis == side.axis && w.high == side.high) return true;
    }
    return false;
  };
  const auto inflow_side = [&](const WallSpec& side) {
    return c.inflow && side.axis == 0 && !side.high;
  };
  if (r.has("sides")) {
    const nlohmann::json& v = r.value("sides");
    const std::string path = r.path_of("sides");
    if (!v.is_array() || v.empty()) throw CaseError(path, "must be a non-empty array of sides");
    for (std::size_t k = 0; k < v.size(); ++k) {
      const std::string at = path + "/" + std::to_string(k);
      const WallSpec side = side_named(choice_of(v[k], at, kSideNames));
      if (!has_wall(side) && !inflow_side(side)) {
        throw CaseError(at, c.outflow && side.axis == 0
                                ? "is the outflow's side, which has the non-reflecting outlet "
                                  "and the damping zone instead"
                                : "has neither a wall nor the inflow: a sponge lines a closed or "
                                  "an inflow side");
      }
      for (const auto& o : s.sides) {
        if (o.axis == side.axis && o.high == side.high) throw CaseError(at, "is listed twice");
      }
      s.sides.push_back(side);
    }
  } else {
    for (const auto& w : c.walls) s.sides.push_back(WallSpec{w.axis, w.high});
    if (c.inflow) s.sides.push_back(WallSpec{0, false});
    if (s.sides.empty()) {
      throw CaseError(r.path(), "needs walls or an inflow to line (the domain has neither)");
    }
  }
  for (const auto& side : s.sides) {
    const auto a = static_cast<std::size_t>(side.axis);
    r.require(2.0 * s.width < c.domain.max[a] - c.domain.min[a], "width",
              "must be less than half the domain's extent across each lined side");
  }
  r.finish();
  if (c.gravity.norm() > 0) {
    throw CaseError(r.path(), "relaxes to a uniform state, which gravity's hydrostatic one is not");
  }
  return s;
}

}  // namespace

Case Case::from_json(const nlohmann::json& j) {
  JsonReader r(j, "");
  Case c;
  c.name = r.string("name");
  r.require(!c.name.empty(), "name", "must not be empty");
  c.description = r.string("description", "");
  c.dx = r.number("dx");
  r.require(c.dx > 0, "dx", "must be > 0");
  c.end_time = r.number("end_time");
  r.require(c.end_time > 0, "end_time", "must be > 0");
  c.fluid = read_fluid(r.object("fluid"));
  c.reference = read_reference(r.object("reference"));
  c.domain = read_domain(r.object("domain"));
  c.initial = read_initial(r.object("initial"));
  c.scheme = r.has("scheme") ? read_scheme(r.object("scheme")) : SchemeSpec{};
  c.output = read_output(r.object("output"), c.end_time);
  c.gravity = r.vector("gravity", Vec::Zero());
  if (auto col = r.optional_object("column")) c.column = read_column(*col, c.domain);
  if (r.has("walls")) c.walls = read_walls(r.value("walls"), r.path_of("walls"), c.domain);
  if (r.has("probes")) c.probes = read_probes(r.value("probes"), r.path_of("probes"), c.domain);
  if (r.has("bodies")) c.bodies = read_bodies(r.value("bodies"), r.path_of("bodies"), c.domain);
  if (auto in = r.optional_object("inflow")) {
    InflowSpec s;
    s.velocity = in->vector("velocity", Vec(c.reference.velocity, 0.0));
    in->require(s.velocity[0] > 0, "velocity", "must point into the domain (x > 0)");
    s.ramp_time = in->number("ramp_time", 0.0);
    in->require(s.ramp_time >= 0, "ramp_time", "must be >= 0");
    in->finish();
    c.inflow = s;
  }
  if (auto out = r.optional_object("outflow")) {
    OutflowSpec s;
    s.pressure = out->number("pressure", 0.0);
    s.non_reflecting = out->boolean("non_reflecting", true);
    out->finish();
    c.outflow = s;
  }
  if (auto dz = r.optional_object("damping")) {
    DampingSpec s;
    s.width = dz->number("width", 5.0 * c.reference.length);
    dz->require(s.width > 0, "width", "must be > 0");
    s.reynolds = dz->number("reynolds", s.reynolds);
    dz->require(s.reynolds > 0, "reynolds", "must be > 0");
    dz->finish();
    c.damping = s;
  }
  if (auto sp = r.optional_object("sponge")) c.sponge = read_sponge(*sp, c);
  if (r.has("refinement")) {
    c.refinement = read_refinement(r.value("refinement"), r.path_of("refinement"), c);
  }
  r.finish();
  if (c.inflow.has_value() != c.outflow.has_value()) {
    throw CaseError(c.inflow ? "/outflow" : "/inflow",
                    "is required: an open channel has an inflow (left) and an outflow (right)");
  }
  if (c.inflow) {
    if (c.domain.periodic[0]) throw CaseError("/inflow", "needs a domain not periodic along x");
    for (const auto& w : c.walls) {
      if (w.axis == 0)
        throw CaseError("/walls", "the left and right sides are open (inflow, outflow)");
    }
  }
  if (c.damping) {
    if (!c.outflow) throw CaseError("/damping", "needs an outflow");
    if (c.damping->width >= c.domain.max[0] - c.domain.min[0]) {
      throw CaseError("/damping/width", "must be less than the domain's length");
    }
  }
  if (c.initial.packing && c.bodies.empty()) {
    throw CaseError("/initial/packing", "needs bodies to pack around");
  }

  for (int k = 0; k < kDim; ++k) {
    const double extent = c.domain.max[k] - c.domain.min[k];
    if (c.dx * 4 > extent) {
      throw CaseError("/dx", "must be at most a quarter of the domain's extent");
    }
  }
  c.source = j;
  return c;
}

}  // namespace sph
