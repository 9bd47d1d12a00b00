#include "sph/neighbour_search.hpp"

#include <fmt/format.h>
#include <omp.h>

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace sph {

NeighbourSearch::NeighbourSearch(const Vec& lo, const Vec& hi, const Periodicity& periodicity,
                                 double support, double skin, int finest_level)
    : lo_(lo),
      periodicity_(periodicity),
      support_(support),
      skin_(skin),
      radius_(support + skin),
      finest_(finest_level) {
  if (finest_ < 0 || finest_ >= kLevels) {
    throw std::invalid_argument(fmt::format("refinement level {} is out of [0, 8]", finest_));
  }
  const auto support_of = [&](int k) { return support / static_cast<double>(1 << k); };
  // Cells as large as the finest pair's radius; each level scans the rings its coarsest pair
  // (with level 0) needs. With one level, cells of half the radius: the 5 x 5 cells around a
  // particle cover 6.25 r² where 3 x 3 cover 9 r², a third fewer candidates to test (a
  // refined run's coarse particles would scan four times as many, mostly empty, cells).
  const double cells_per_radius = finest_ == 0 ? 2.0 : 1.0;
  const double cell = (0.5 * (support_of(finest_) + support_of(finest_)) + skin) / cells_per_radius;
  for (int k = 0; k <= finest_; ++k) {
    for (int l = 0; l <= finest_; ++l) {
      const double radius = 0.5 * (support_of(k) + support_of(l)) + skin;
      pair_radius2_[static_cast<std::size_t>(k * kLevels + l)] = radius * radius;
    }
    rings_[static_cast<std::size_t>(k)] =
        static_cast<int>(std::ceil((0.5 * (support_of(k) + support) + skin) / cell - 1e-12));
  }
  point_rings_ = static_cast<int>(std::ceil(radius_ / cell - 1e-12));
  for (int d = 0; d < kDim; ++d) {
    const auto k = static_cast<std::size_t>(d);
    const double extent = hi[d] - lo[d];
    const int n = std::max(1, static_cast<int>(std::floor(extent / cell)));
    if (periodicity_.periodic(d) && n < 2 * point_rings_ + 1) {
      throw std::invalid_argument(fmt::format(
          "the periodic box is {} long along axis {}, less than the {} cells of the search ({}): "
          "use a smaller dx or a larger domain",
          extent, d, 2 * point_rings_ + 1, (2 * point_rings_ + 1) * cell));
    }
    cells_[k] = n;
    inv_cell_[k] = n / extent;
  }
}

int NeighbourSearch::cell_coordinate(int d, double x) const {
  const auto k = static_cast<std::size_t>(d);
  double s = (x - lo_[d]) * inv_cell_[k];
  if (periodicity_.periodic(d)) {
    s -= cells_[k] * std::floor(s / cells_[k]);
  }
  const int c = static_cast<int>(std::floor(s));
  return std::clamp(c, 0, cells_[k] - 1);
}

std::size_t NeighbourSearch::cell_of(const std::array<std::vector<double>, kDim>& r,
                                     std::size_t i) const {
  static_assert(kDim == 2);
  return static_cast<std::size_t>(cell_coordinate(1, r[1][i])) * cells_[0] +
         cell_coordinate(0, r[0][i]);
}

std::vector<std::uint32_t> NeighbourSearch::cell_order(const Particles& p, std::size_t begin,
                                                       std::size_t end) const {
  const std::size_t ncells = static_cast<std::size_t>(cells_[0]) * cells_[1];
  std::vector<std::uint32_t> count(ncells + 1, 0);
  std::vector<std::uint32_t> cell(end - begin);
  for (std::size_t i = begin; i < end; ++i) {
    cell[i - begin] = static_cast<std::uint32_t>(cell_of(p.r, i));
    ++count[cell[i - begin] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) count[c + 1] += count[c];
  std::vector<std::uint32_t> order(p.size());
  for (std::size_t i = 0; i < begin; ++i) order[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = end; i < p.size(); ++i) order[i] = static_cast<std::uint32_t>(i);
  for (std::size_t i = begin; i < end; ++i) {
    order[begin + count[cell[i - begin]]++] = static_cast<std::uint32_t>(i);
  }
  return order;
}

void NeighbourSearch::build(const Particles& p, std::size_t rows) {
  level_ = p.level.data();
  build_lists(p.r, rows);
  ++builds_;
}

void NeighbourSearch::sort_into_cells(const std::array<std::vector<double>, kDim>& r) {
  // Counting sort of all particles by cell (stable: increasing index within a cell).
  const std::size_t n = r[0].size();
  const std::size_t ncells = static_cast<std::size_t>(cells_[0]) * cells_[1];
  cell_.resize(n);
  cell_start_.assign(ncells + 1, 0);
  for (std::size_t i = 0; i < n; ++i) {
    cell_[i] = static_cast<std::uint32_t>(cell_of(r, i));
    ++cell_start_[cell_[i] + 1];
  }
  for (std::size_t c = 0; c < ncells; ++c) cell_start_[c + 1] += cell_start_[c];
  sorted_.resize(n);
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < n; ++i) sorted_[fill[cell_[i]]++] = static_cast<std::uint32_t>(i);
}

template <class Within, class Visit>
void NeighbourSearch::scan_cells(const std::array<std::vector<double>, kDim>& r, std::size_t i,
                                 int rings, Within&& within, Visit&& visit) const {
  static_assert(kDim == 2);
  const double* x = r[0].data();
  const double* y = r[1].data();
  const int cx0 = static_cast<int>(cell_[i] % cells_[0]);
  const int cy0 = static_cast<int>(cell_[i] / cells_[0]);
  for (int oy = -rings; oy <= rings; ++oy) {
    const int cy = neighbour_cell(1, cy0 + oy);
    if (cy < 0) continue;
    for (int ox = -rings; ox <= rings; ++ox) {
      const int cx = neighbour_cell(0, cx0 + ox);
      if (cx < 0) continue;
      const std::size_t c = static_cast<std::size_t>(cy) * cells_[0] + cx;
      for (std::uint32_t k = cell_start_[c]; k < cell_start_[c + 1]; ++k) {
        const std::uint32_t j = sorted_[k];
        if (j == i) continue;
        const double dx = periodicity_.delta(0, x[j] - x[i]);
        const double dy = periodicity_.delta(1, y[j] - y[i]);
        if (within(j, dx * dx + dy * dy)) visit(j);
      }
    }
  }
}

template <class Visit>
void NeighbourSearch::scan(const std::array<std::vector<double>, kDim>& r, std::size_t i,
                           Visit&& visit) const {
  if (finest_ == 0) {
    const double r2max = radius_ * radius_;
    scan_cells(
        r, i, rings_[0], [r2max](std::uint32_t, double d2) { return d2 < r2max; }, visit);
    return;
  }
  const std::size_t li = level_[i];
  const double* r2max = pair_radius2_.data() + li * kLevels;
  scan_cells(
      r, i, rings_[li], [&](std::uint32_t j, double d2) { return d2 < r2max[level_[j]]; }, visit);
}

namespace {

// The list in compressed-row form from row(i, push), which pushes row i's neighbours: each thread
// fills its own buffer for a contiguous range of rows (per-row counts go to offsets), then the
// buffers are copied into place. The list is the same whatever the number of threads.
template <class Row>
void fill_rows(std::size_t rows, std::vector<std::vector<std::uint32_t>>& buffers,
               std::vector<std::uint32_t>& offsets, std::vector<std::uint32_t>& indices,
               Row&& row) {
  offsets.assign(rows + 1, 0);
  buffers.resize(static_cast<std::size_t>(omp_get_max_threads()));
#pragma omp parallel
  {
    const auto nt = static_cast<std::size_t>(omp_get_num_threads());
    const auto t = static_cast<std::size_t>(omp_get_thread_num());
    const std::size_t lo = rows * t / nt, hi = rows * (t + 1) / nt;
    auto& buf = buffers[t];
    buf.clear();
    const auto push = [&buf](std::uint32_t j) { buf.push_back(j); };
    for (std::size_t i = lo; i < hi; ++i) {
      const std::size_t before = buf.size();
      row(i, push);
      offsets[i + 1] = static_cast<std::uint32_t>(buf.size() - before);
    }
#pragma omp barrier
#pragma omp single
    {
      for (std::size_t i = 0; i < rows; ++i) offsets[i + 1] += offsets[i];
      indices.resize(offsets[rows]);
    }
    if (lo < hi) std::copy(buf.begin(), buf.end(), indices.begin() + offsets[lo]);
  }
}

}  // namespace

void NeighbourSearch::build_lists(const std::array<std::vector<double>, kDim>& r,
                                  std::size_t rows) {
  sort_into_cells(r);

  fill_rows(rows, thread_buffers_, offsets_, indices_,
            [&](std::size_t i, const auto& push) { scan(r, i, push); });

  if (&r != &built_at_) built_at_ = r;
  rows_ = rows;
  built_size_ = r[0].size();
}

void NeighbourSearch::update(const Particles& p, std::span<const std::uint32_t> old_index,
                             std::size_t rows) {
  const std::size_t n = p.size();
  const std::size_t old_rows = rows_;
  level_ = p.level.data();
  // The new index of each old particle (kAdded for a removed one), and the reference positions.
  std::vector<std::uint32_t> new_of_old(built_size_, kAdded);
  std::array<std::vector<double>, kDim> ref;
  for (auto& v : ref) v.resize(n);
  std::vector<std::uint32_t> added;
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t o = old_index[i];
    if (o == kAdded)
      added.push_back(static_cast<std::uint32_t>(i));
    else
      new_of_old[o] = static_cast<std::uint32_t>(i);
    for (int d = 0; d < kDim; ++d) {
      const auto k = static_cast<std::size_t>(d);
      ref[k][i] = o == kAdded ? p.r[k][i] : built_at_[k][o];
    }
  }
  sort_into_cells(ref);

  // The added particles' pairs with the rows that were kept: (row, added particle), by row.
  std::vector<std::uint32_t> extra_count(rows + 1, 0);
  std::vector<std::pair<std::uint32_t, std::uint32_t>> extra;
  for (std::uint32_t a : added) {
    scan(ref, a, [&](std::uint32_t j) {
      if (j < rows && old_index[j] != kAdded && old_index[j] < old_rows) extra.emplace_back(j, a);
    });
  }
  std::sort(extra.begin(), extra.end());
  for (const auto& e : extra) ++extra_count[e.first + 1];
  for (std::size_t i = 0; i < rows; ++i) extra_count[i + 1] += extra_count[i];

  // Each row: the old row renumbered (removed particles dropped) and its added pairs; a row with
  // no old row is searched. Built as build_lists() does, thread by thread.
  std::vector<std::uint32_t> offsets, indices;
  fill_rows(rows, thread_buffers_, offsets, indices, [&](std::size_t i, const auto& push) {
    const std::uint32_t o = old_index[i];
    if (o == kAdded || o >= old_rows) {
      scan(ref, i, push);
      return;
    }
    for (std::uint32_t k = offsets_[o]; k < offsets_[o + 1]; ++k) {
      const std::uint32_t j = new_of_old[indices_[k]];
      if (j != kAdded) push(j);
    }
    for (std::uint32_t k = extra_count[i]; k < extra_count[i + 1]; ++k) push(extra[k].second);
  });
  offsets_ = std::move(offsets);
  indices_ = std::move(indices);
  built_at_ = std::move(ref);
  rows_ = rows;
  built_size_ = n;
  ++updates_;
}

void NeighbourSearch::restore(const std::array<std::vector<double>, kDim>& positions,
                              std::vector<std::uint32_t> offsets,
                              std::vector<std::uint32_t> indices, std::size_t builds,
                              std::size_t updates) {
  if (offsets.empty() || offsets.back() != indices.size()) {
    throw std::invalid_argument("the checkpoint's neighbour list is inconsistent");
  }
  sort_into_cells(positions);
  built_at_ = positions;
  offsets_ = std::move(offsets);
  indices_ = std::move(indices);
  rows_ = offsets_.size() - 1;
  built_size_ = positions[0].size();
  builds_ = builds;
  updates_ = updates;
}

bool NeighbourSearch::needs_rebuild(const Particles& p) const {
  static_assert(kDim == 2);
  if (builds_ == 0 || p.size() != built_size_) return true;
  const double limit2 = 0.25 * skin_ * skin_;
  const double* x = p.r[0].data();
  const double* y = p.r[1].data();
  const double* x0 = built_at_[0].data();
  const double* y0 = built_at_[1].data();
  const std::size_t n = p.size();
  double worst = 0.0;
#pragma omp parallel for schedule(static) reduction(max : worst)
  for (std::size_t i = 0; i < n; ++i) {
    const double dx = periodicity_.delta(0, x[i] - x0[i]);
    const double dy = periodicity_.delta(1, y[i] - y0[i]);
    worst = std::max(worst, dx * dx + dy * dy);
  }
  return worst >= limit2;
}

}  // namespace sph
