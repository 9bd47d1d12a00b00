#include "sph/scene.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/case_error.hpp"
#include "sph/midline_motion.hpp"

namespace sph {
namespace {

// On a periodic axis the lattice must tile the period: the spacing becomes extent / round(extent
// / dx). All periodic axes must agree on one spacing.
double lattice_spacing(const Case& c) {
  std::optional<double> spacing;
  for (int d = 0; d < kDim; ++d) {
    if (!c.domain.periodic[static_cast<std::size_t>(d)]) continue;
    const double extent = c.domain.max[d] - c.domain.min[d];
    const double s = extent / std::max(1.0, std::round(extent / c.dx));
    if (spacing && std::abs(*spacing - s) > 1e-9 * s) {
      throw CaseError("/domain", fmt::format("periodic extents must be whole multiples of one "
                                             "spacing (axis {} gives {}, another {})",
                                             d, s, *spacing));
    }
    spacing = s;
  }
  return spacing.value_or(c.dx);
}

}  // namespace

Scene make_scene(const Case& c) {
  Scene s;
  s.input = c;
  s.dx = lattice_spacing(c);
  s.h = c.scheme.h_over_dx * s.dx;
  s.domain = Box{c.domain.min, c.domain.max};
  s.periodic = c.domain.periodic;
  s.grid = s.domain;
  // Along an axis that is not periodic the cells also cover the ghost layer of a wall (the
  // kernel support) and one spacing more, where a splash may go.
  for (int d = 0; d < kDim; ++d) {
    if (s.periodic[static_cast<std::size_t>(d)]) continue;
    s.grid.min[d] -= 2.0 * s.h + s.dx;
    s.grid.max[d] += 2.0 * s.h + s.dx;
  }
  s.wall_extent = s.domain;
  s.open_channel = c.inflow.has_value();
  if (s.open_channel) {
    s.buffer_width = std::ceil(2.0 * s.h / s.dx - 1e-9) * s.dx;
    s.wall_extent.min[0] -= s.buffer_width;
    s.wall_extent.max[0] += s.buffer_width;
  }
  s.fluid_blocks = {s.domain};
  if (c.column) {
    s.fluid_blocks = {
        Box{c.column->origin, c.column->origin + Vec(c.column->width, c.column->height)}};
  }
  s.body_force = c.gravity;
  // A free surface: the fluid leaves part of the domain empty, or a side of the domain is
  // neither periodic nor a wall.
  const auto has_wall = [&](int axis, bool high) {
    return std::any_of(c.walls.begin(), c.walls.end(),
                       [&](const WallSpec& w) { return w.axis == axis && w.high == high; });
  };
  const double tol = 1e-9 * (s.domain.max - s.domain.min).maxCoeff();
  const Box& fluid = s.fluid_blocks.front();
  const bool fills = ((fluid.min - s.domain.min).cwiseAbs().array() <= tol).all() &&
                     ((fluid.max - s.domain.max).cwiseAbs().array() <= tol).all();
  s.free_surface = !fills;
  for (int d = 0; d < kDim; ++d) {
    if (s.periodic[static_cast<std::size_t>(d)]) continue;
    if (d == 0 && s.open_channel) continue;  // closed by the inflow and the outflow
    if (!has_wall(d, false) || !has_wall(d, true)) s.free_surface = true;
  }

  s.u_max = c.reference.velocity;
  s.p_max = 0.5 * c.fluid.rho0 * c.reference.velocity * c.reference.velocity +
            std::abs(c.initial.background_pressure);
  if (c.initial.flow == InitialFlow::kTaylorGreen) {
    const Vec extent = c.domain.max - c.domain.min;
    if (std::abs(extent[0] - extent[1]) > 1e-12 * extent[0]) {
      throw CaseError("/domain/max", "the Taylor–Green vortex needs a square domain");
    }
    if (!c.domain.periodic[0] || !c.domain.periodic[1]) {
      throw CaseError("/domain/periodic", "the Taylor–Green vortex needs a periodic domain");
    }
    s.taylor_green =
        TaylorGreen{c.reference.velocity, extent[0], c.fluid.nu, c.fluid.rho0, c.domain.min};
    s.u_max = std::max(s.u_max, c.reference.velocity);
  }
  if (c.initial.flow == InitialFlow::kUniform)
    s.u_max = std::max(s.u_max, c.initial.velocity.norm());
  if (c.inflow) s.u_max = std::max(s.u_max, c.inflow->velocity.norm());
  for (const BodySpec& b : c.bodies) {
    // The fastest point of a moving body: its translation, or its rotation at the farthest point
    // (within a chord, a radius or the polygon's extent of the axis).
    const MotionSpec& m = b.motion;
    double reach = b.radius + b.chord;
    for (const Vec& q : b.points) reach = std::max(reach, (q - b.centre).norm());
    const Vec axis = m.centre.value_or(b.centre);
    s.u_max = std::max(s.u_max,
                       m.velocity.norm() + std::abs(m.omega) * ((axis - b.centre).norm() + reach));
    if (m.type == MotionType::kMidlineWave) {
      s.u_max = std::max(s.u_max, midline_peak_speed(m, c.reference.velocity));
    }
  }
  const double g = s.body_force.norm();
  // Gravity along a periodic axis drives a flow (a channel) and has no hydrostatic state.
  bool along_periodic = false;
  for (int d = 0; d < kDim; ++d) {
    along_periodic =
        along_periodic || (s.periodic[static_cast<std::size_t>(d)] && s.body_force[d] != 0);
  }
  s.hydrostatic = g > 0 && !along_periodic;
  if (s.hydrostatic) {
    // The fluid's height along gravity: U_max = sqrt(2 g H) (the fall from the top),
    // p_max = rho0 g H (the hydrostatic pressure at the bottom).
    const Vec up = -s.body_force / g;
    double top = -std::numeric_limits<double>::infinity();
    double bottom = std::numeric_limits<double>::infinity();
    for (const Box& b : s.fluid_blocks) {
      for (int k = 0; k < (1 << kDim); ++k) {
        Vec corner;
        for (int d = 0; d < kDim; ++d) corner[d] = (k >> d) & 1 ? b.max[d] : b.min[d];
        top = std::max(top, up.dot(corner));
        bottom = std::min(bottom, up.dot(corner));
      }
    }
    s.fluid_height = top - bottom;
    s.u_max = std::max(s.u_max, std::sqrt(2.0 * g * s.fluid_height));
    s.p_max = std::max(s.p_max, c.fluid.rho0 * g * s.fluid_height);
    // Still water: a column at rest on the floor, across the whole tank, gravity along -y,
    // fixed walls.
    const bool across = c.column && std::abs(fluid.min[0] - s.domain.min[0]) <= tol &&
                        std::abs(fluid.max[0] - s.domain.max[0]) <= tol &&
                        (s.periodic[0] || (has_wall(0, false) && has_wall(0, true)));
    const bool still_walls = std::all_of(c.walls.begin(), c.walls.end(),
                                         [](const WallSpec& w) { return w.velocity.isZero(); });
    if (across && still_walls && c.initial.flow == InitialFlow::kRest && c.gravity[0] == 0 &&
        c.gravity[1] < 0 && std::abs(fluid.min[1] - s.domain.min[1]) <= tol && has_wall(1, false)) {
      s.still_water = StillWater{fluid.max[1] - fluid.min[1],
                                 s.domain.min[1],
                                 s.domain.min[0],
                                 s.domain.max[0],
                                 g,
                                 c.fluid.rho0};
    }
  }
  for (const auto& r : c.refinement) s.finest_level = std::max(s.finest_level, r.level);
  if (c.initial.flow == InitialFlow::kUniform && s.periodic[0] && s.periodic[1] &&
      s.body_force.isZero() && c.bodies.empty() && c.walls.empty() && !c.inflow &&
      c.initial.velocity.norm() > 0) {
    s.free_stream = c.initial.velocity;
  }
  // The corrected operator needs ∇²u at every neighbour (physics.hpp): no ghosts, no buffers, no
  // free surface, one resolution (both axes periodic: no walls, which a periodic axis rejects).
  if (c.scheme.viscous == ViscousOperator::kMorrisCorrected &&
      (!s.periodic[0] || !s.periodic[1] || s.free_surface || !c.bodies.empty() || c.inflow ||
       s.finest_level > 0)) {
    throw CaseError("/scheme/viscous",
                    "\"morris_corrected\" needs a fully periodic fluid with no walls, bodies, "
                    "open boundaries or refinement (its correction takes ∇²u at every neighbour); "
                    "use \"morris\" there");
  }
  // Paper eq. (1): c0 >= 10 max(U_max, sqrt(p_max / rho0)).
  s.c0 = c.fluid.c0.value_or(10.0 * std::max(s.u_max, std::sqrt(s.p_max / c.fluid.rho0)));
  if (s.still_water) s.still_water->c0 = s.c0;
  return s;
}

}  // namespace sph
