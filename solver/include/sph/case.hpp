// A case: the validated value type of one scene description (JSON). Case::from_json checks
// every key, rejects unknown ones, and names the JSON Pointer path of each problem
// ("/dx: must be > 0"). Later parts of the scene (walls, bodies, open boundaries) add sections.
#pragma once

#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "sph/vec.hpp"

namespace sph {

struct FluidSpec {
  double rho0 = 1.0;         // reference density [kg/m^3]
  double nu = 0.0;           // kinematic viscosity [m^2/s]
  std::optional<double> c0;  // artificial sound speed; from paper eq. (1) when absent
  bool operator==(const FluidSpec&) const = default;
};

// U and L: the scales of the Reynolds number and of the force coefficients.
struct ReferenceSpec {
  double velocity = 1.0;
  double length = 1.0;
  bool operator==(const ReferenceSpec&) const = default;
};

struct DomainSpec {
  Vec min = Vec::Zero();
  Vec max = Vec::Ones();
  std::array<bool, kDim> periodic{};
  bool operator==(const DomainSpec&) const = default;
};

enum class InitialFlow { kRest, kUniform, kTaylorGreen };

// Particle packing (Colagrossi et al. 2012; packing.hpp): the fluid particles within `band` of
// a body's surface relax under a constant background pressure, with damping, the ghosts fixed.
struct PackingSpec {
  std::int64_t iterations = 400;
  std::optional<double> band;  // default: one reference length
  bool operator==(const PackingSpec&) const = default;
};

// The arrangement of the particles at t = 0. A square lattice lines up with walls; a
// hexagonal one has no preferred axes, so a strong strain (the hyperbolic points of a
// vortex array) does not make it collapse abruptly as it does a square one.
enum class Lattice { kSquare, kHexagonal };

struct InitialSpec {
  InitialFlow flow = InitialFlow::kRest;
  Vec velocity = Vec::Zero();  // for kUniform
  Lattice lattice = Lattice::kSquare;
  // A uniform pressure added to the initial field (through the equation of state); a negative
  // value puts the whole fluid under tension, the regime of the tensile instability.
  double background_pressure = 0.0;
  // Each lattice particle moved by a pseudo-random offset of up to `jitter` Δx in each
  // direction (initial_particles.cpp), so that no lattice planes are left for a strain to
  // collapse; 0: the plain lattice.
  double jitter = 0.0;
  // Particle packing around the bodies before the run (packing.hpp); `true` in the case takes
  // the defaults.
  std::optional<PackingSpec> packing;
  bool operator==(const InitialSpec&) const = default;
};

// The viscous operator of the momentum equation: Monaghan & Gingold (1983), the paper's, or
// Morris et al. (1997), a Laplacian of u alone, or Morris's with its kernel-smoothing error taken
// out, L - (⟨r²⟩/8) L² (physics.hpp; fully periodic flows only).
enum class ViscousOperator { kMonaghanGingold, kMorris, kMorrisCorrected };

struct SchemeSpec {
  double delta = 0.1;                // density diffusion coefficient (Antuono et al. 2010)
  bool tic = true;                   // tensile instability control, paper eq. (4)
  bool shifting = true;              // particle shifting technique, once per step
  double cfl = 1.5;                  // acoustic CFL number of the RK4 time step
  double h_over_dx = 2.0;            // smoothing length in units of the particle spacing
  double shifting_cap = 0.2;         // largest shift per step, in units of dx
  double shifting_scale = 1.0;       // factor on the PST's strength (studies)
  bool shifting_volume = false;      // PST weight V_j/2 instead of the paper's m_j/(ρ_i + ρ_j)
  bool shifting_correction = false;  // Taylor-correct u and ρ of a shifted particle
  bool shifting_peak_speed =
      true;                      // the PST's U_max: the peak fluid speed so far, or the reference
  bool empty_dry_ghosts = true;  // ghosts that mirror air have no volume (ghost_boundary.hpp)
  ViscousOperator viscous = ViscousOperator::kMonaghanGingold;
  double neighbour_skin = 0.25;  // Verlet skin, in dx (multi-rate: in each level's own dx)
  // Multi-rate: the skin in each level's own spacing (true) or in the finest spacing for every
  // level (false: shorter coarse lists, for runs whose builds the finest level calls for).
  bool neighbour_skin_by_level = true;
  bool wall_repulsion = true;  // the walls' short-range repulsion (wall_repulsion.hpp)
  // The same spring on the bodies' surfaces: off by default, as it lowers the surface pressure
  // where the fluid presses on a body (wall_repulsion.hpp).
  bool body_repulsion = false;
  // Only where a body is thinner than two kernel supports (`body_repulsion_where: "thin"`), and
  // not where the fluid presses on a thick surface (wall_repulsion.hpp).
  bool body_repulsion_thin_only = false;
  bool multirate = true;  // refined runs: level k steps at Δt_0 / 2^k (simulation.hpp)
  bool operator==(const SchemeSpec&) const = default;
};

struct OutputSpec {
  double every = 0.1;           // diagnostics and samples, in simulated time
  double snapshot_every = 1.0;  // HDF5 snapshots, in simulated time
  // Further snapshots at these times (ascending), the steps shortened to land on them: a paper's
  // figure times, off any grid.
  std::vector<double> snapshot_times;
  bool operator==(const OutputSpec&) const = default;
};

// A wall on one side of the domain (a tank's walls), modelled by fixed ghost particles
// (ghost_boundary.hpp). `velocity` is that of the wall surface, tangential to it (a moving lid).
enum class WallCondition { kFreeSlip, kNoSlip };
struct WallSpec {
  int axis = 0;       // 0: left (min) or right (max) side; 1: bottom (min) or top (max)
  bool high = false;  // the max side of the axis
  WallCondition condition = WallCondition::kFreeSlip;
  Vec velocity = Vec::Zero();
  bool operator==(const WallSpec&) const = default;
};

// A block of fluid at rest with its lower corner at `origin` (the domain's by default): the
// water column of a dam break, the still water of a tank. Without one the fluid fills the domain.
struct ColumnSpec {
  Vec origin = Vec::Zero();
  double width = 0.0;
  double height = 0.0;
  bool operator==(const ColumnSpec&) const = default;
};

// A named value written each output interval to probes.csv (probes.hpp).
enum class ProbeType { kPressure, kFront, kHeight };
struct ProbeSpec {
  std::string name;
  ProbeType type = ProbeType::kPressure;
  Vec point = Vec::Zero();      // kPressure: where
  double x = 0.0;               // kHeight: the abscissa
  std::optional<double> layer;  // kFront: thickness of the layer above the floor (default 2 dx)
  bool operator==(const ProbeSpec&) const = default;
};

// A rigid prescribed motion of a body (bodies.hpp): a translation velocity and a rotation rate
// about `centre`, both times an envelope s(t) that rises smoothly from 0 to 1 over `ramp_time`
// from `start` and, when `duration` is set, falls back to 0 over `ramp_time` from start +
// duration (a pulse: the rotation that triggers the shedding of a cylinder's wake).
// A NACA body can instead deform (midline_motion.hpp): a wave travels along its midline,
// y_m = A(x_m) cos(2π(x_m - c t) + φ), A = C0 + C1 x_m + C2 x_m², in units of its chord and of
// the reference velocity, its amplitude ramped in by the same envelope (without a duration).
enum class MotionType { kFixed, kTranslating, kRotating, kMidlineWave };
struct MotionSpec {
  MotionType type = MotionType::kFixed;
  Vec velocity = Vec::Zero();  // kTranslating
  double omega = 0.0;          // kRotating: angular velocity, counter-clockwise [rad per time]
  std::optional<Vec> centre;   // kRotating: the axis; default: the body's reference point
  // kMidlineWave: C0, C1, C2 [chord] (the saithe of Videler 1993), c [reference
  // velocity], φ [rad].
  std::array<double, 3> amplitude{0.02, -0.0825, 0.1625};
  double phase_speed = 2.0;
  double phase = 0.0;
  double start = 0.0;
  double ramp_time = 0.0;
  std::optional<double> duration;
  bool operator==(const MotionSpec&) const = default;
};

// A solid body in the fluid (body_geometry.hpp), modelled by fixed ghost particles: a circle, a
// NACA 4-digit profile (chord, angle of attack, closed trailing edge), or a closed polygon.
enum class BodyShape { kCircle, kNaca, kPolygon };
struct BodySpec {
  std::string name;
  BodyShape shape = BodyShape::kCircle;
  Vec centre = Vec::Zero();      // circle: the centre; NACA: the mid-chord point
  double radius = 0.0;           // circle
  std::string naca;              // NACA: the four digits, e.g. "0012"
  double chord = 0.0;            // NACA
  double angle_of_attack = 0.0;  // NACA, degrees, positive nose up against a flow along +x
  std::vector<Vec> points;       // polygon: the vertices, in order
  WallCondition condition = WallCondition::kNoSlip;
  MotionSpec motion;
  bool operator==(const BodySpec&) const = default;
};

// The open channel of the seed paper (§III): inflow on the left side, outflow on the right
// (open_boundary.hpp, Federico et al. 2012), an optional damping zone before the outflow
// (damping.hpp).
struct InflowSpec {
  Vec velocity = Vec::Zero();  // the imposed velocity; default: the reference velocity along +x
  double ramp_time = 0.0;      // rises smoothly from 0 over this time
  bool operator==(const InflowSpec&) const = default;
};
struct OutflowSpec {
  double pressure = 0.0;       // imposed on the outflow buffer
  bool non_reflecting = true;  // plus ρ0 c0 (ū - U_in): lets sound waves out (open_boundary.hpp)
  bool operator==(const OutflowSpec&) const = default;
};
struct DampingSpec {
  double width = 0.0;      // of the zone before the outflow; default 5 reference lengths
  double reynolds = 10.0;  // U L / ν reached at the outflow
  bool operator==(const DampingSpec&) const = default;
};
// Sponge layers along sides of the domain that absorb sound (sponge.hpp): each side a wall's or
// the inflow's; `strength` the largest relaxation rate σ_max, 0: the default 9 c0 / width.
struct SpongeSpec {
  double width = 0.0;  // default 2 reference lengths
  double strength = 0.0;
  std::vector<WallSpec> sides;  // axis and side only
  bool operator==(const SpongeSpec&) const = default;
};

// A refinement region (refinement.hpp): inside it the fluid is resolved at level `level`,
// Δx_k = dx / 2^k. A box, a circle, or the band within `distance` of a body's surface with a wake
// `wake` long downstream (along +x), which moves with its body. Level k lies inside level k - 1.
enum class RegionShape { kBox, kCircle, kBody };
struct RefinementSpec {
  int level = 1;
  RegionShape shape = RegionShape::kBox;
  Vec min = Vec::Zero(), max = Vec::Zero();  // box
  Vec centre = Vec::Zero();                  // circle
  double radius = 0.0;                       // circle
  std::string body;                          // band: the body's name
  double distance = 0.0;                     // band: its width from the surface
  double wake = 0.0;                         // band: the wake's length beyond the body
  bool operator==(const RefinementSpec&) const = default;
};

struct Case {
  std::string name;
  // Free text for the reader of the case (what it models, its domain and blockage); not used.
  std::string description;
  double dx = 0.0;
  double end_time = 0.0;
  FluidSpec fluid;
  ReferenceSpec reference;
  DomainSpec domain;
  InitialSpec initial;
  SchemeSpec scheme;
  OutputSpec output;
  Vec gravity = Vec::Zero();  // the body force per unit mass f [m/s^2]
  std::optional<ColumnSpec> column;
  std::vector<WallSpec> walls;
  std::vector<ProbeSpec> probes;
  std::vector<BodySpec> bodies;
  std::optional<InflowSpec> inflow;
  std::optional<OutflowSpec> outflow;
  std::optional<DampingSpec> damping;
  std::optional<SpongeSpec> sponge;
  std::vector<RefinementSpec> refinement;
  // The JSON the case was read from (overrides applied), kept for records and restarts.
  nlohmann::json source;

  // Validates everything; throws CaseError naming the JSON Pointer of the first problem.
  static Case from_json(const nlohmann::json& j);

  bool operator==(const Case&) const = default;
};

}  // namespace sph
