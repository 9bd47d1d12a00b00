// The Verlet list against brute force on random points, with periodic wrap, and its validity
// after the points moved less than half the skin.
#include <gtest/gtest.h>

#include <algorithm>
#include <random>
#include <set>

#include "sph/neighbour_search.hpp"

namespace sph {
namespace {

Particles random_points(std::size_t n, const Vec& lo, const Vec& hi, unsigned seed) {
  std::mt19937 gen(seed);
  std::uniform_real_distribution<double> ux(lo[0], hi[0]), uy(lo[1], hi[1]);
  Particles p;
  for (std::size_t i = 0; i < n; ++i)
    p.add(Vec(ux(gen), uy(gen)), Vec::Zero(), 1.0, 1.0, Kind::kFluid);
  return p;
}

std::set<std::pair<std::uint32_t, std::uint32_t>> brute_force(const Particles& p,
                                                              const Periodicity& per, double r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    for (std::uint32_t j = 0; j < p.size(); ++j) {
      if (i == j) continue;
      const double dx = per.delta(0, p.r[0][j] - p.r[0][i]);
      const double dy = per.delta(1, p.r[1][j] - p.r[1][i]);
      if (dx * dx + dy * dy < r * r) pairs.emplace(i, j);
    }
  }
  return pairs;
}

// The pairs of the list that are within r (the list may hold more, up to r + skin).
std::set<std::pair<std::uint32_t, std::uint32_t>> listed(const Particles& p,
                                                         const NeighbourSearch& ns, double r) {
  std::set<std::pair<std::uint32_t, std::uint32_t>> pairs;
  const Periodicity& per = ns.periodicity();
  for (std::uint32_t i = 0; i < ns.rows(); ++i) {
    for (std::uint32_t j : ns.neighbours(i)) {
      const double dx = per.delta(0, p.r[0][j] - p.r[0][i]);
      const double dy = per.delta(1, p.r[1][j] - p.r[1][i]);
      if (dx * dx + dy * dy < r * r) pairs.emplace(i, j);
    }
  }
  return pairs;
}

struct Layout {
  std::array<bool, kDim> periodic;
  const char* name;
};

class NeighbourSearchTest : public ::testing::TestWithParam<Layout> {};

TEST_P(NeighbourSearchTest, MatchesBruteForce) {
  const Vec lo(0.0, -0.5), hi(1.0, 0.7);
  const double support = 0.11, skin = 0.02;
  const Periodicity per(lo, hi, GetParam().periodic);
  Particles p = random_points(900, lo, hi, 7);
  NeighbourSearch ns(lo, hi, per, support, skin);
  ns.build(p, p.size());
  const auto expected = brute_force(p, per, support);
  EXPECT_GT(expected.size(), 5000u);
  EXPECT_EQ(listed(p, ns, support), expected);
  // Every listed pair is within support + skin, and no pair is listed twice.
  for (std::uint32_t i = 0; i < p.size(); ++i) {
    const auto row = ns.neighbours(i);
    EXPECT_EQ(std::set<std::uint32_t>(row.begin(), row.end()).size(), row.size());
  }
  EXPECT_EQ(listed(p, ns, support + skin).size(), ns.indices().size());
}

TEST_P(NeighbourSearchTest, StaysValidUntilHalfTheSkin) {
  const Vec lo(0.0, 0.0), hi(1.0, 1.0);
  const double support = 0.1, skin = 0.04;
  const Periodicity per(lo, hi, GetParam().periodic);
  Particles p = random_points(700, lo, hi, 11);
  NeighbourSearch ns(lo, hi, per, support, skin);
  ns.build(p, p.size());
  std::mt19937 gen(3);
  std::uniform_real_distribution<double> angle(0.0, 6.283185307179586);
  for (std::size_t i = 0; i < p.size(); ++i) {  // every point moves 0.45 skin
    const double a = angle(gen);
    p.r[0][i] += 0.45 * skin * std::cos(a);
    p.r[1][i] += 0.45 * skin * std::sin(a);
  }
  EXPECT_FALSE(ns.needs_rebuild(p));
  EXPECT_EQ(listed(p, ns, support), brute_force(p, per, support));
  p.r[0][5] += 0.1 * skin;  // one point past half the skin
  EXPECT_TRUE(ns.needs_rebuild(p));
}

// Many rounds of removals and insertions (an open channel's, a refinement's), with the rows
// followed by update(): after each round the list holds exactly the pairs a full build from the
// same reference positions holds, and every pair within the support of the present positions.
TEST_P(NeighbourSearchTest, UpdatesHoldTheSamePairsAsARebuild) {
  const Vec lo(0.0, 0.0), hi(1.0, 1.0);
  const double support = 0.1, skin = 0.04;
  const Periodicity per(lo, hi, GetParam().periodic);
  Particles p = random_points(800, lo, hi, 13);
  const std::size_t ghosts = 100;  // the last particles are no rows, as ghosts are
  for (std::size_t i = p.size() - ghosts; i < p.size(); ++i) p.kind[i] = Kind::kGhost;
  NeighbourSearch ns(lo, hi, per, support, skin);
  ns.build(p, p.size() - ghosts);
  std::mt19937 gen(17);
  std::uniform_real_distribution<double> ux(lo[0], hi[0]), uy(lo[1], hi[1]);
  std::uniform_real_distribution<double> jiggle(-0.2 * skin, 0.2 * skin);
  for (int round = 0; round < 40; ++round) {
    const std::size_t rows = p.size() - ghosts;
    // Remove about 3 % of the rows, append as many new particles before the ghosts.
    std::vector<std::uint8_t> keep(p.size(), 1);
    std::uniform_int_distribution<std::size_t> pick(0, rows - 1);
    for (int k = 0; k < 25; ++k) keep[pick(gen)] = 0;
    std::vector<std::uint32_t> old_index;
    for (std::uint32_t i = 0; i < p.size(); ++i) {
      if (keep[i]) old_index.push_back(i);
    }
    p.compact(keep);
    const std::size_t kept_rows = p.size() - ghosts;
    Particles q;  // the new particles go between the kept rows and the ghosts
    for (int k = 0; k < 20 + round % 7; ++k)
      q.add(Vec(ux(gen), uy(gen)), Vec::Zero(), 1.0, 1.0, Kind::kFluid);
    std::vector<std::uint32_t> order;
    Particles merged = p;
    merged.resize(p.size() + q.size());
    for (std::size_t i = 0; i < kept_rows; ++i) order.push_back(static_cast<std::uint32_t>(i));
    for (std::size_t k = 0; k < q.size(); ++k) {
      const std::size_t at = p.size() + k;
      merged.r[0][at] = q.r[0][k];
      merged.r[1][at] = q.r[1][k];
      merged.kind[at] = Kind::kFluid;
      order.push_back(static_cast<std::uint32_t>(at));
    }
    for (std::size_t i = kept_rows; i < p.size(); ++i)
      order.push_back(static_cast<std::uint32_t>(i));
    merged.permute(order);
    std::vector<std::uint32_t> old_of_merged(merged.size(), NeighbourSearch::kAdded);
    for (std::size_t i = 0; i < merged.size(); ++i) {
      if (order[i] < p.size()) old_of_merged[i] = old_index[order[i]];
    }
    p = merged;
    ns.update(p, old_of_merged, p.size() - ghosts);
    ASSERT_FALSE(ns.needs_rebuild(p)) << "round " << round;
    // A little motion, well inside half the skin from the references.
    if (round % 10 == 9) {
      for (std::size_t i = 0; i < p.size(); ++i) {
        p.r[0][i] = ns.built_positions()[0][i] + jiggle(gen);
        p.r[1][i] = ns.built_positions()[1][i] + jiggle(gen);
      }
      ASSERT_FALSE(ns.needs_rebuild(p));
    }
    Particles ref = p;
    ref.r = ns.built_positions();
    NeighbourSearch fresh(lo, hi, per, support, skin);
    fresh.build(ref, p.size() - ghosts);
    ASSERT_EQ(listed(ref, ns, support + skin), listed(ref, fresh, support + skin)) << round;
    ASSERT_EQ(ns.indices().size(), fresh.indices().size()) << round;
    // The rows of particles, within the support now (ghost rows are not listed).
    const auto now = listed(p, ns, support);
    const auto all = brute_force(p, per, support);
    std::set<std::pair<std::uint32_t, std::uint32_t>> row_pairs;
    for (const auto& e : all) {
      if (e.first < p.size() - ghosts) row_pairs.insert(e);
    }
    ASSERT_EQ(now, row_pairs) << round;
  }
  EXPECT_EQ(ns.builds(), 1u);
  EXPECT_EQ(ns.updates(), 40u);
}

TEST(NeighbourSearch, AChangedSetNeedsARebuildOnlyWhereAKeptParticleMovedHalfTheSkin) {
  const Vec lo(0.0, 0.0), hi(1.0, 1.0);
  const double skin = 0.04;
  Particles p = random_points(300, lo, hi, 3);
  NeighbourSearch ns(lo, hi, Periodicity(lo, hi, {false, false}), 0.1, skin);
  ns.build(p, p.size());
  // Particle 0 removed, one added far from where any was: the kept ones are particles 1...
  Particles q = p;
  std::vector<std::uint8_t> keep(q.size(), 1);
  keep[0] = 0;
  q.compact(keep);
  q.add(Vec(0.5, 0.5), Vec::Zero(), 1.0, 1.0, Kind::kFluid);
  std::vector<std::uint32_t> old_index;
  for (std::uint32_t i = 1; i < p.size(); ++i) old_index.push_back(i);
  old_index.push_back(NeighbourSearch::kAdded);
  EXPECT_FALSE(ns.needs_rebuild(q, old_index));
  q.r[0][7] += 0.4 * skin;
  EXPECT_FALSE(ns.needs_rebuild(q, old_index));
  q.r[0][7] += 0.2 * skin;  // 0.6 of the skin from where it was built
  EXPECT_TRUE(ns.needs_rebuild(q, old_index));
}

INSTANTIATE_TEST_SUITE_P(Periodicity, NeighbourSearchTest,
                         ::testing::Values(Layout{{false, false}, "none"},
                                           Layout{{true, false}, "x"},
                                           Layout{{true, true}, "both"}),
                         [](const auto& param_info) { return std::string(param_info.param.name); });

TEST(NeighbourSearch, CellOrderSortsOnlyTheGivenRange) {
  const Vec lo(0.0, 0.0), hi(1.0, 1.0);
  Particles p = random_points(200, lo, hi, 5);
  NeighbourSearch ns(lo, hi, Periodicity(lo, hi, {true, true}), 0.1, 0.0);
  const auto order = ns.cell_order(p, 0, 150);
  for (std::size_t i = 150; i < 200; ++i) EXPECT_EQ(order[i], i);
  std::vector<std::uint32_t> first(order.begin(), order.begin() + 150);
  std::sort(first.begin(), first.end());
  for (std::uint32_t i = 0; i < 150; ++i) EXPECT_EQ(first[i], i);
}

// One level: cells of half the radius, 5 x 5 of them around a particle, so a periodic box needs
// 5 cells (2.5 radii) along each axis.
TEST(NeighbourSearch, RejectsAPeriodicBoxShorterThanItsCells) {
  const Vec lo(0.0, 0.0), hi(0.24, 1.0), fits(0.25, 1.0);
  EXPECT_THROW(NeighbourSearch(lo, hi, Periodicity(lo, hi, {true, true}), 0.1, 0.0),
               std::invalid_argument);
  EXPECT_NO_THROW(NeighbourSearch(lo, fits, Periodicity(lo, fits, {true, true}), 0.1, 0.0));
}

}  // namespace
}  // namespace sph
