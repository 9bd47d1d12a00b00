// The particles at t = 0: a square lattice over the scene's fluid blocks, with the initial
// velocity and, where known, the pressure (through the equation of state).
#pragma once

#include "sph/particles.hpp"
#include "sph/physics.hpp"
#include "sph/scene.hpp"

namespace sph {

// Appends the fluid particles of the scene to `particles` (mass m = ρ Δx^n).
void add_fluid_lattice(const Scene& scene, const Physics& physics, Particles& particles);

// The case's initial flow at a point (rest, uniform, Taylor–Green), before any module (gravity)
// changes it.
struct InitialState {
  Vec u = Vec::Zero();
  double rho = 0.0;
};
InitialState initial_state(const Scene& scene, const Physics& physics, const Vec& r);

}  // namespace sph
