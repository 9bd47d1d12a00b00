// assemble(): which modules a scene gets. A module is added only when the scene has what it
// models, so a periodic box runs no boundary, free-surface or force code at all.
#include "sph/bodies.hpp"
#include "sph/damping.hpp"
#include "sph/forces.hpp"
#include "sph/free_surface.hpp"
#include "sph/ghost_boundary.hpp"
#include "sph/gravity.hpp"
#include "sph/open_boundary.hpp"
#include "sph/packing.hpp"
#include "sph/probes.hpp"
#include "sph/refinement.hpp"
#include "sph/simulation.hpp"
#include "sph/sponge.hpp"
#include "sph/still_water.hpp"
#include "sph/wall_repulsion.hpp"

namespace sph {

Simulation assemble(const Scene& scene, RunOptions options) {
  const std::filesystem::path out_dir = options.out_dir;
  Simulation sim(scene, std::move(options));
  // Gravity first: it sets the fluid's hydrostatic initial state, which the ghosts then mirror.
  // (A body force along a periodic axis only drives the flow: the momentum pass has it.)
  if (scene.hydrostatic) sim.add_module(std::make_unique<Gravity>(scene));
  // Bodies before their ghosts: they take the fluid out of the bodies, and at every stage place
  // the moving ones before the ghosts take their values.
  std::unique_ptr<Bodies> made_bodies;
  if (!scene.input.bodies.empty()) made_bodies = std::make_unique<Bodies>(scene);
  Bodies* bodies = made_bodies.get();
  // Refinement before the bodies: the lattice is split first, so that a body takes the fluid
  // out of itself at the finest spacing; and its after_step runs before any module changes the
  // particle set (an open boundary), while the neighbour cells still index the particles.
  if (!scene.input.refinement.empty()) {
    sim.add_module(std::make_unique<Refinement>(scene, bodies));
  }
  if (made_bodies) sim.add_module(std::move(made_bodies));
  if (bodies || scene.open_channel) {
    // One ghost boundary for the walls (along the open buffers too) and the bodies.
    if (bodies || !scene.input.walls.empty()) sim.add_module(make_ghost_boundary(scene, bodies));
  } else if (!scene.input.walls.empty()) {
    sim.add_module(make_wall_boundary(scene));
  }
  // The spring's reaction is part of the bodies' forces where it acts on them.
  const WallRepulsion* spring = nullptr;
  const bool repel_bodies = bodies && scene.input.scheme.body_repulsion;
  if ((!scene.input.walls.empty() && scene.input.scheme.wall_repulsion) || repel_bodies) {
    auto made = std::make_unique<WallRepulsion>(scene, repel_bodies ? bodies : nullptr);
    if (repel_bodies) spring = made.get();
    sim.add_module(std::move(made));
  }
  if (scene.open_channel) sim.add_module(std::make_unique<OpenBoundary>(scene));
  if (scene.input.damping) sim.add_module(std::make_unique<Damping>(scene));
  if (scene.input.sponge) sim.add_module(std::make_unique<Sponge>(scene));
  if (scene.free_surface) sim.add_module(std::make_unique<FreeSurface>());
  if (scene.still_water) sim.add_module(std::make_unique<StillWaterErrors>(*scene.still_water));
  if (!scene.input.probes.empty()) sim.add_module(std::make_unique<Probes>(scene, out_dir));
  if (bodies) sim.add_module(std::make_unique<Forces>(scene, *bodies, out_dir, spring));
  // Last: the packing needs every particle, ghosts and buffers included.
  if (bodies && scene.input.initial.packing) {
    sim.add_module(std::make_unique<Packing>(scene, *bodies));
  }
  return sim;
}

}  // namespace sph
