// Particles in structure-of-arrays form. Every persistent per-particle field is listed once in
// for_each_field(), so permute(), resize() and the checkpoint cannot forget one.
#pragma once

#include <array>
#include <cstdint>
#include <span>
#include <vector>

#include "sph/vec.hpp"

namespace sph {

enum class Kind : std::uint8_t {
  kFluid = 0,    // integrated by the equations of motion
  kGhost = 1,    // fixed ghost of a wall or body: values interpolated from the fluid
  kInflow = 2,   // inflow buffer: moves at the imposed velocity
  kOutflow = 3,  // outflow buffer: extrapolated values
};

// Bits of Particles::flags, recomputed each stage by the modules that own them.
namespace flag {
inline constexpr std::uint8_t kFreeSurface = 1;    // on the free surface (Marrone et al. 2010)
inline constexpr std::uint8_t kSurfaceRegion = 2;  // in S_F: a surface particle or its neighbour
}  // namespace flag

struct Particles {
  std::array<std::vector<double>, kDim> r;  // position
  std::array<std::vector<double>, kDim> u;  // velocity
  std::vector<double> rho;                  // density
  std::vector<double> m;                    // mass (constant in time)
  std::vector<std::int64_t> id;             // unique over the whole run
  std::vector<Kind> kind;
  std::vector<std::uint8_t> flags;
  std::vector<std::uint8_t> level;  // refinement level, 0 the coarsest (smoothing.hpp)
  std::int64_t next_id = 0;         // the id the next created particle gets

  std::size_t size() const { return rho.size(); }

  // Calls f(name, vector) for every per-particle field.
  template <class F>
  void for_each_field(F&& f) {
    static constexpr const char* kR[] = {"x", "y", "z"};
    static constexpr const char* kU[] = {"vx", "vy", "vz"};
    for (int d = 0; d < kDim; ++d) f(kR[d], r[static_cast<std::size_t>(d)]);
    for (int d = 0; d < kDim; ++d) f(kU[d], u[static_cast<std::size_t>(d)]);
    f("rho", rho);
    f("m", m);
    f("id", id);
    f("kind", kind);
    f("flags", flags);
    f("level", level);
  }
  template <class F>
  void for_each_field(F&& f) const {
    const_cast<Particles*>(this)->for_each_field(
        [&](const char* name, auto& v) { f(name, static_cast<const decltype(v)&>(v)); });
  }

  void resize(std::size_t n) {
    for_each_field([n](const char*, auto& v) { v.resize(n); });
  }

  // Appends one particle with a fresh id; returns its index.
  std::size_t add(const Vec& position, const Vec& velocity, double density, double mass, Kind k) {
    const std::size_t i = size();
    resize(i + 1);
    for (int d = 0; d < kDim; ++d) {
      r[static_cast<std::size_t>(d)][i] = position[d];
      u[static_cast<std::size_t>(d)][i] = velocity[d];
    }
    rho[i] = density;
    m[i] = mass;
    id[i] = next_id++;
    kind[i] = k;
    flags[i] = 0;
    level[i] = 0;
    return i;
  }

  Vec position(std::size_t i) const {
    Vec p;
    for (int d = 0; d < kDim; ++d) p[d] = r[static_cast<std::size_t>(d)][i];
    return p;
  }
  Vec velocity(std::size_t i) const {
    Vec v;
    for (int d = 0; d < kDim; ++d) v[d] = u[static_cast<std::size_t>(d)][i];
    return v;
  }

  // Reorders every field: after the call, particle k is the one that was at order[k].
  void permute(std::span<const std::uint32_t> order);
  // Keeps the particles whose keep[i] is true, in order; the others are removed.
  void compact(std::span<const std::uint8_t> keep);
};

}  // namespace sph
