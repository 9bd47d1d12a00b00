// Adaptive particle refinement (Chiron et al. 2018, J. Comput. Phys. 354:552; Barcarolo et al.
// 2014): nested regions (refinement_region.hpp) where the fluid is resolved at level k,
// Δx_k = Δx / 2^k, h_k = h_0 / 2^k.
//
// Splitting: an active level k - 1 particle whose position enters a level k region becomes
// passive and spawns 4 children of mass m/4 at ±Δx_{k-1}/4 about it, with values fitted by
// first-order MLS (mls.hpp) on the active fluid around the parent at h_{k-1}; the fitted
// velocities are shifted by a common vector so that the children carry the parent's momentum
// exactly. Merging: a passive parent whose position has left its level k region by more than one
// level-k kernel support (the buffer) becomes active again once none of its children is itself
// split: its children are removed, and it takes their total mass, their momentum (mass-weighted
// mean velocity) and their volume (ρ = Σ m / Σ m/ρ), at their centre of mass. So the active
// mass, momentum and centre of mass are conserved by both operations to round-off.
//
// Where this departs from Chiron et al.: passive particles take no part in any sum. The active
// particles of all levels form one partition of the fluid and interact through the pair rule
// h_ij = (h_i + h_j)/2 (smoothing.hpp), which keeps every pair force antisymmetric; Chiron et
// al. instead let each level's active particles see their own level's passive particles in a
// buffer, whose values are interpolated from the other level, which is not conservative. A
// passive parent sits at its children's centre of mass (a passive child counting with its
// own children), not where the Shepard-interpolated velocity around it carries it (Chiron et
// al.): next to a no-slip wall that velocity differs from its children's, and in the Re = 100
// cylinder at t = 40, 135 of 1 431 Shepard-advected level-3 parents had drifted into the body
// while their children left with the flow, never to merge (level-3 and -4 particles reached
// the outlet, 20 D beyond their regions, and close pairs there cut Δt tenfold).
//
// Strays: a family whose children parted on either side of a body (split at its front
// stagnation point) keeps its centre of mass in or at the body and never merges, while its
// children flow on. An active level-k particle farther than two buffers from region k that its
// family has not merged therefore coalesces with the 3 nearest such particles of its level
// within 1.5 Δx_{k-1} into one level k - 1 particle (Σ m, Σ m u / Σ m, ρ = Σ m / Σ m/ρ, at their
// centre of mass), as Vacondio et al. (2013) merge particles whatever their origin; beyond three
// buffers, one that finds no such partners joins its nearest active level k - 1 neighbour. It
// leaves its family. Mass, momentum and centre of mass stay conserved to round-off.
//
// A family that has lost a child (a stray, one that left the domain, or one that a body took at
// the start) does not merge: its parent would come back lighter than its level's particles (a
// quarter, a half or three quarters of the mass, its volume as small), and in the APR
// cylinder's wake such light particles were in 319 of the 324 pairs closer than Δx/2 at t = 40
// (1 937 of them, 3.6 % of the fluid; split again, they made children of a sixteenth). It
// dissolves instead: the parent is dropped and its children go on as particles of their level
// with no family, strays once two buffers out, so that they leave the level in fours, at full
// mass.
//
// The passive parents live in this module, outside the particles the passes compute; snapshots
// hold them with active = 0 (inactive_particles()).
#pragma once

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <unordered_map>
#include <unordered_set>

#include "sph/module.hpp"
#include "sph/refinement_region.hpp"

namespace sph {

class Bodies;

// u and ρ at a point, by first-order MLS over the fluid around it at `kernel`'s h (mls.hpp),
// Shepard's where the support is too thin for it; found = false where no fluid is in reach.
struct ActiveFit {
  Vec u = Vec::Zero();
  double rho = 0.0;
  bool found = false;
};
ActiveFit interpolate_active(const Particles& particles, const NeighbourSearch& neighbours,
                             const WendlandC2& kernel, const Vec& at);

// The case's refinement regions, their bands on the bodies of `bodies` (may be null).
RefinementRegions refinement_regions(const Scene& scene, const Bodies* bodies);

class Refinement final : public Module {
 public:
  // `bodies`: where the regions' bands find their bodies (nullptr when the case has none).
  Refinement(const Scene& scene, const Bodies* bodies);

  std::string_view name() const override { return "refinement"; }
  void initialise(Particles& particles, const Scene& scene, const Physics& physics) override;
  void after_step(StageContext& ctx) override;
  void add_diagnostics(const StageContext& ctx,
                       std::vector<std::pair<std::string, double>>& values) override;
  void add_to_summary(nlohmann::json& summary) const override;
  const Particles* inactive_particles() const override;
  void save(Archive& archive) const override;
  void load(const Archive& archive) override;

  const RefinementRegions& regions() const { return regions_; }
  std::size_t passive_count() const { return families_.size(); }
  std::int64_t splits() const { return splits_; }
  std::int64_t merges() const { return merges_; }
  // Strays coalesced in fours, and strays that joined a coarser neighbour.
  std::int64_t coalesced() const { return coalesced_; }
  std::int64_t absorbed() const { return absorbed_; }
  // Families that had lost a child when they left their region: dropped, not merged.
  std::int64_t dissolved() const { return dissolved_; }
  // Active fluid particles per level, coarsest first (as of t = 0 or the last sample; the run's
  // last step is always sampled).
  const std::vector<std::int64_t>& particles_by_level() const { return by_level_; }

 private:
  // A split particle: the passive parent and its children's ids (-1 where a child is gone, as
  // when a body took it at t = 0).
  struct Family {
    Vec r = Vec::Zero();
    Vec u = Vec::Zero();
    double rho = 0.0;
    double m = 0.0;
    std::uint8_t level = 0;  // the parent's; its children are level + 1
    std::array<std::int64_t, 4> children{-1, -1, -1, -1};
    int present = 0;  // its children in the fluid, as follow_children() last counted them
  };

  // Strays that leave the fine level (indices into the particles): `members` become one particle
  // of the next coarser level, or join particle `into` where that is >= 0.
  struct Coalescence {
    std::vector<std::uint32_t> members;
    std::int64_t into = -1;
  };

  // Each of the particles [0, rows)'s distance to the regions of its own level and of the next
  // finer one (+infinity where it has none, or is not fluid): the strays and the splits ask for
  // them at every step, so they are found once, in parallel.
  struct RegionDistances {
    std::vector<double> own, finer;
  };
  RegionDistances region_distances(const Particles& p, std::size_t rows) const;
  // Whether particle i (active, fluid) should split into the next level.
  bool wants_split(const Particles& p, std::size_t i) const;
  // The strays among the active particles [0, rows), none of them a child of the families
  // `merging`, grouped as the header says; deterministic (by index).
  std::vector<Coalescence> gather_strays(const Particles& p, const NeighbourSearch& nb,
                                         std::size_t rows, const RegionDistances& distances,
                                         const std::unordered_set<std::int64_t>& merging) const;
  // Splits the particles `parents` into children with the values `child_u`, `child_rho` (4 per
  // parent, in order), merges the families `merging` and coalesces the strays `strays`: the
  // parents, the merged children and the strays are removed, the children, the merged parents
  // and the coalesced strays appended.
  void change(Particles& p, const std::vector<std::uint32_t>& parents,
              const std::vector<Vec>& child_u, const std::vector<double>& child_rho,
              const std::unordered_set<std::int64_t>& merging,
              const std::vector<Coalescence>& strays = {});
  // Takes particle i out of its family (if any): its place there is emptied.
  void leave_family(const Particles& p, std::size_t i);
  // Drops family `id`: its children have no family any more, and its place in its own parent's
  // family (if any) is emptied.
  void dissolve(std::int64_t id);
  void count_levels(const Particles& p);
  // Moves each passive parent to its fluid's centre of mass with its mean velocity, and drops
  // the families whose children have all left the domain.
  void follow_children(const Particles& p);

  RefinementRegions regions_;
  int finest_ = 0;
  double dx_ = 0.0;  // of level 0
  double support0_ = 0.0;
  Periodicity periodicity_;
  std::map<std::int64_t, Family> families_;                   // by the parent's id
  std::unordered_map<std::int64_t, std::int64_t> parent_of_;  // a child's id -> its parent's
  std::int64_t splits_ = 0;
  std::int64_t merges_ = 0;
  std::int64_t coalesced_ = 0;
  std::int64_t absorbed_ = 0;
  std::int64_t dissolved_ = 0;
  double uniform_equivalent_ = 0.0;  // the fluid's volume / Δx_finest²
  std::vector<std::int64_t> by_level_;
  mutable Particles inactive_;  // the passive parents, for snapshots
};

}  // namespace sph
