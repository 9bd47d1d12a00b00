// What a case contains, in the solver's terms: the fluid region, its boundaries, whether it has
// a free surface, the derived scales (h, c0). assemble() (simulation.hpp) builds a Simulation
// with only the modules the scene needs.
#pragma once

#include <cmath>
#include <limits>
#include <optional>
#include <vector>

#include "sph/case.hpp"
#include "sph/exact_solutions.hpp"
#include "sph/vec.hpp"

namespace sph {

struct Box {
  Vec min = Vec::Zero();
  Vec max = Vec::Zero();
  bool contains(const Vec& x) const {
    return (x.array() >= min.array()).all() && (x.array() < max.array()).all();
  }
  bool operator==(const Box&) const = default;
};

// Still water of depth H on the floor of a tank, under gravity g along -y
// (reference/hydrostatic.md): u = 0 and the hydrostatic state of the weakly compressible fluid,
// dp/dy = -ρ g with ρ = ρ0 + p/c0², p(y) = ρ0 c0² (e^{g (floor + H - y)/c0²} - 1), the state
// the run starts from (gravity.hpp). Its floor carries the weight of the water in the tank: the
// fluid there is compressed, so a column of height H holds ρ0 H (1 + g H / (2 c0²)) per unit width,
// and the floor's pressure is ρ0 g H (1 + g H / (2 c0²)), 0.25 % above the incompressible ρ0 g H
// with the shipped case's c0 = 44 m/s (H = 1 m). Measured against ρ0 g H instead, the exact state
// itself would show that 0.25 % as an error.
struct StillWater {
  double depth = 0.0;  // H
  double floor = 0.0;  // y of the floor
  double x_min = 0.0;  // the tank's width
  double x_max = 0.0;
  double g = 0.0;
  double rho0 = 0.0;
  double c0 = std::numeric_limits<double>::infinity();  // ∞: the incompressible ρ0 g (H - y)
  double pressure(double y) const {
    const double depth_here = floor + depth - y;
    if (!std::isfinite(c0)) return rho0 * g * depth_here;
    return rho0 * c0 * c0 * std::expm1(g * depth_here / (c0 * c0));
  }
};

struct Scene {
  Case input;  // the validated case

  double dx = 0.0;     // particle spacing (adjusted so a periodic axis holds whole particles)
  double h = 0.0;      // smoothing length
  double c0 = 0.0;     // sound speed: the case's, else paper eq. (1)
  double u_max = 0.0;  // maximum expected velocity
  double p_max = 0.0;  // maximum expected pressure
  Vec body_force = Vec::Zero();

  Box domain;  // the fluid domain
  std::array<bool, kDim> periodic{};
  Box grid;                       // what the neighbour cells cover (domain + solid margins)
  std::vector<Box> fluid_blocks;  // filled with a square lattice at t = 0
  bool free_surface = false;      // the fluid does not fill a closed or periodic domain
  // An open channel (open_boundary.hpp): the inflow buffer lies left of the domain, the outflow
  // buffer right of it, each `buffer_width` wide (whole spacings, at least the kernel support).
  bool open_channel = false;
  double buffer_width = 0.0;
  // What the walls' ghosts line: the domain, extended over the buffers of an open channel.
  Box wall_extent;

  std::optional<TaylorGreen> taylor_green;  // exact solution, where the case is one
  // Gravity with no component along a periodic axis: the fluid starts hydrostatic, and H, its
  // extent along gravity at t = 0, sets U_max = sqrt(2 g H) and p_max = rho0 g H of eq. (1).
  bool hydrostatic = false;
  double fluid_height = 0.0;
  std::optional<StillWater> still_water;  // exact hydrostatic state, where the case is one
  // A uniform flow U through a fully periodic box with nothing in it: the exact solution is the
  // flow itself (errors velocity_max, pressure_max, mass; refinement.hpp).
  std::optional<Vec> free_stream;
  int finest_level = 0;  // of the refinement regions; 0: one resolution
};

// Derives the scene from a validated case. Throws CaseError when the case asks for something
// the solver cannot build.
Scene make_scene(const Case& c);

// Multi-rate steps (scheme.multirate) need levels that step at different rates.
inline bool multirate_of(const Scene& s) {
  return s.input.scheme.multirate && s.finest_level > 0;
}

}  // namespace sph
