// Finite-time Lyapunov exponents (Haller 2001; Shadden, Lekien & Marsden 2005), the Lagrangian
// coherent structures of a wake (seed paper §III-C, fig. 9): tracers seeded on a regular grid at
// t0 are advected through a velocity field to t0 + T (RK4, fixed step); the flow map's gradient
// F = ∂x(t0 + T)/∂x(t0) by central differences on the grid (one-sided at its edges), and
//   σ(x0) = ln √λ_max(Fᵀ F) / |T|.
// T > 0 gives the repelling structures (ridges of forward FTLE), T < 0 the attracting ones.
// Why tracers on a grid and not the SPH particles themselves: the particles are not on a grid
// (F would need a least-squares fit over scattered, shifted neighbours, and the shifting (PST)
// moves them off the material trajectories), they leave through the outflow and new ones enter,
// and the grid can be finer than the particles where the ridges are; the tracers' velocity
// comes from the stored snapshots (Shepard-weighted Wendland mean of the fluid particles
// around the tracer, linear in time between the two bracketing snapshots). A tracer where no
// fluid is (inside a body) stands still; a tracer seeded there has no σ (NaN), nor have its
// grid neighbours, whose differences would reach it.
// Output: HDF5 (`/ftle` ny x nx, `/x`, `/y`, attributes t0, T) with an XDMF sidecar (a 2-D
// CoRectMesh) that ParaView opens.
#pragma once

#include <filesystem>
#include <memory>
#include <string>
#include <vector>

#include "sph/vec.hpp"

namespace sph {

class VelocityField {
 public:
  virtual ~VelocityField() = default;
  virtual Vec at(const Vec& x, double t) const = 0;
  // Whether x is in the flow at time t (not inside a body): tracers seeded elsewhere get no σ.
  virtual bool covers(const Vec& /*x*/, double /*t*/) const { return true; }
};

// The double gyre of Shadden et al. (2005) on [0, 2] x [0, 1]:
//   ψ = A sin(π f) sin(π y), f = ε sin(ω t) x² + (1 - 2 ε sin(ω t)) x, u = -∂ψ/∂y, v = ∂ψ/∂x.
class DoubleGyre final : public VelocityField {
 public:
  DoubleGyre(double a, double epsilon, double omega) : a_(a), eps_(epsilon), omega_(omega) {}
  Vec at(const Vec& x, double t) const override;

 private:
  double a_, eps_, omega_;
};

// The fluid velocity of a run's HDF5 snapshots (DIR/snapshots/*.h5), between the first and the
// last snapshot's times.
class SnapshotVelocity final : public VelocityField {
 public:
  // `support`: the interpolation kernel's radius (2h of the run).
  SnapshotVelocity(const std::vector<std::filesystem::path>& files, double support);
  ~SnapshotVelocity() override;
  Vec at(const Vec& x, double t) const override;
  // Where the fluid's Shepard sum Σ W V reaches half a full support's.
  bool covers(const Vec& x, double t) const override;
  double first_time() const;
  double last_time() const;

 private:
  struct Frame;
  // The Shepard mean of the fluid velocity at x in frame f, and the Shepard sum.
  Vec sample(const Frame& f, const Vec& x, double& shepard) const;
  const Frame& nearest(double t) const;
  std::vector<std::unique_ptr<Frame>> frames_;
  double support_;
};

struct FtleGrid {
  Vec min = Vec::Zero(), max = Vec::Ones();
  int nx = 100, ny = 50;
  double x(int i) const { return min[0] + (max[0] - min[0]) * i / (nx - 1); }
  double y(int j) const { return min[1] + (max[1] - min[1]) * j / (ny - 1); }
};

struct FtleField {
  FtleGrid grid;
  double t0 = 0.0, window = 0.0;
  std::vector<double> sigma;  // ny rows of nx values; NaN where the tracers were not in the flow
  double at(int i, int j) const { return sigma[static_cast<std::size_t>(j * grid.nx + i)]; }
};

// The FTLE field over `grid` from t0 over the window T (steps RK4 steps; T may be < 0).
FtleField compute_ftle(const VelocityField& field, const FtleGrid& grid, double t0, double window,
                       int steps);

// DIR/NAME.h5 and DIR/NAME.xdmf.
void write_ftle(const FtleField& f, const std::filesystem::path& h5);

}  // namespace sph
