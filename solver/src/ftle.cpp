#include "sph/ftle.hpp"

#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <numbers>
#include <stdexcept>
#include <unordered_map>

#include "hdf5_io.hpp"
#include "sph/kernel.hpp"
#include "sph/particles.hpp"

namespace sph {
namespace {

constexpr double kPi = std::numbers::pi;

}  // namespace

Vec DoubleGyre::at(const Vec& x, double t) const {
  const double s = eps_ * std::sin(omega_ * t);
  const double f = s * x[0] * x[0] + (1.0 - 2.0 * s) * x[0];
  const double df = 2.0 * s * x[0] + 1.0 - 2.0 * s;
  return Vec(-kPi * a_ * std::sin(kPi * f) * std::cos(kPi * x[1]),
             kPi * a_ * std::cos(kPi * f) * std::sin(kPi * x[1]) * df);
}

// One snapshot's fluid particles, binned on cells of the support.
struct SnapshotVelocity::Frame {
  double t = 0.0;
  std::vector<Vec> x, u;
  std::vector<double> volume;
  double cell = 1.0;
  std::unordered_map<long long, std::vector<std::uint32_t>> cells;

  static long long key(long i, long j) {
    return (static_cast<long long>(i) << 32) ^ (j & 0xffffffffLL);
  }
  long index(double v) const { return static_cast<long>(std::floor(v / cell)); }
};

SnapshotVelocity::SnapshotVelocity(const std::vector<std::filesystem::path>& files, double support)
    : support_(support) {
  if (files.empty()) throw std::invalid_argument("ftle: no snapshots");
  for (const auto& path : files) {
    auto f = std::make_unique<Frame>();
    hdf5::Handle file = hdf5::open_file(path);
    hdf5::Handle g = hdf5::open_group(file.get(), "Step#0");
    f->t = hdf5::read_double_attribute(g.get(), "Time");
    const auto x = hdf5::read_dataset<double>(g.get(), "x");
    const auto y = hdf5::read_dataset<double>(g.get(), "y");
    const auto vx = hdf5::read_dataset<double>(g.get(), "vx");
    const auto vy = hdf5::read_dataset<double>(g.get(), "vy");
    const auto rho = hdf5::read_dataset<double>(g.get(), "rho");
    const auto m = hdf5::read_dataset<double>(g.get(), "m");
    const auto kind = hdf5::read_dataset<std::uint8_t>(g.get(), "kind");
    f->cell = support;
    for (std::size_t i = 0; i < x.size(); ++i) {
      if (kind[i] != static_cast<std::uint8_t>(Kind::kFluid)) continue;
      const auto k = static_cast<std::uint32_t>(f->x.size());
      f->x.emplace_back(x[i], y[i]);
      f->u.emplace_back(vx[i], vy[i]);
      f->volume.push_back(m[i] / rho[i]);
      f->cells[Frame::key(f->index(x[i]), f->index(y[i]))].push_back(k);
    }
    frames_.push_back(std::move(f));
  }
  std::sort(frames_.begin(), frames_.end(),
            [](const auto& a, const auto& b) { return a->t < b->t; });
}

SnapshotVelocity::~SnapshotVelocity() = default;

double SnapshotVelocity::first_time() const {
  return frames_.front()->t;
}
double SnapshotVelocity::last_time() const {
  return frames_.back()->t;
}

Vec SnapshotVelocity::sample(const Frame& f, const Vec& x, double& shepard) const {
  const WendlandC2 kernel(0.5 * support_);
  const long ci = f.index(x[0]), cj = f.index(x[1]);
  double w = 0.0;
  Vec u = Vec::Zero();
  for (long j = cj - 1; j <= cj + 1; ++j) {
    for (long i = ci - 1; i <= ci + 1; ++i) {
      auto it = f.cells.find(Frame::key(i, j));
      if (it == f.cells.end()) continue;
      for (std::uint32_t k : it->second) {
        const double r = (f.x[k] - x).norm();
        if (r >= support_) continue;
        const double wk = kernel.w(r) * f.volume[k];
        w += wk;
        u += wk * f.u[k];
      }
    }
  }
  shepard = w;
  // Shepard's mean; nothing where no fluid is near (inside a body, outside the domain).
  return w > 1e-12 ? Vec(u / w) : Vec(Vec::Zero());
}

const SnapshotVelocity::Frame& SnapshotVelocity::nearest(double t) const {
  const auto it = std::min_element(
      frames_.begin(), frames_.end(),
      [&](const auto& a, const auto& b) { return std::abs(a->t - t) < std::abs(b->t - t); });
  return **it;
}

bool SnapshotVelocity::covers(const Vec& x, double t) const {
  double shepard = 0.0;
  sample(nearest(t), x, shepard);
  return shepard >= 0.5;
}

Vec SnapshotVelocity::at(const Vec& x, double t) const {
  double shepard = 0.0;
  const auto after = std::lower_bound(frames_.begin(), frames_.end(), t,
                                      [](const auto& f, double v) { return f->t < v; });
  if (after == frames_.begin()) return sample(*frames_.front(), x, shepard);
  if (after == frames_.end()) return sample(*frames_.back(), x, shepard);
  const Frame& b = **after;
  const Frame& a = **(after - 1);
  const double s = (t - a.t) / (b.t - a.t);
  return (1.0 - s) * sample(a, x, shepard) + s * sample(b, x, shepard);
}

FtleField compute_ftle(const VelocityField& field, const FtleGrid& grid, double t0, double window,
                       int steps) {
  if (grid.nx < 3 || grid.ny < 3) throw std::invalid_argument("ftle: the grid needs 3 x 3 points");
  if (steps < 1 || window == 0.0) throw std::invalid_argument("ftle: no time window");
  const std::size_t n = static_cast<std::size_t>(grid.nx) * static_cast<std::size_t>(grid.ny);
  std::vector<Vec> end(n);
  const double dt = window / steps;
#pragma omp parallel for schedule(dynamic, 16)
  for (std::size_t k = 0; k < n; ++k) {
    const int i = static_cast<int>(k % static_cast<std::size_t>(grid.nx));
    const int j = static_cast<int>(k / static_cast<std::size_t>(grid.nx));
    Vec x(grid.x(i), grid.y(j));
    double t = t0;
    for (int s = 0; s < steps; ++s) {
      const Vec k1 = field.at(x, t);
      const Vec k2 = field.at(x + 0.5 * dt * k1, t + 0.5 * dt);
      const Vec k3 = field.at(x + 0.5 * dt * k2, t + 0.5 * dt);
      const Vec k4 = field.at(x + dt * k3, t + dt);
      x += dt / 6.0 * (k1 + 2.0 * k2 + 2.0 * k3 + k4);
      t += dt;
    }
    end[k] = x;
  }
  std::vector<std::uint8_t> seeded(n);
  for (std::size_t k = 0; k < n; ++k) {
    const int i = static_cast<int>(k % static_cast<std::size_t>(grid.nx));
    const int j = static_cast<int>(k / static_cast<std::size_t>(grid.nx));
    seeded[k] = field.covers(Vec(grid.x(i), grid.y(j)), t0) ? 1 : 0;
  }
  FtleField out;
  out.grid = grid;
  out.t0 = t0;
  out.window = window;
  out.sigma.resize(n);
  const auto idx = [&](int i, int j) { return static_cast<std::size_t>(j * grid.nx + i); };
  for (int j = 0; j < grid.ny; ++j) {
    for (int i = 0; i < grid.nx; ++i) {
      const int i0 = std::max(i - 1, 0), i1 = std::min(i + 1, grid.nx - 1);
      const int j0 = std::max(j - 1, 0), j1 = std::min(j + 1, grid.ny - 1);
      if (!seeded[idx(i, j)] || !seeded[idx(i0, j)] || !seeded[idx(i1, j)] || !seeded[idx(i, j0)] ||
          !seeded[idx(i, j1)]) {
        out.sigma[idx(i, j)] = std::numeric_limits<double>::quiet_NaN();
        continue;
      }
      Mat f;
      f.col(0) = (end[idx(i1, j)] - end[idx(i0, j)]) / (grid.x(i1) - grid.x(i0));
      f.col(1) = (end[idx(i, j1)] - end[idx(i, j0)]) / (grid.y(j1) - grid.y(j0));
      const Mat c = f.transpose() * f;
      // The larger eigenvalue of the symmetric 2 x 2 Cauchy–Green tensor.
      const double tr = c.trace(), det = c.determinant();
      const double lmax = 0.5 * tr + std::sqrt(std::max(0.0, 0.25 * tr * tr - det));
      out.sigma[idx(i, j)] = std::log(std::sqrt(std::max(lmax, 1e-300))) / std::abs(window);
    }
  }
  return out;
}

void write_ftle(const FtleField& f, const std::filesystem::path& h5) {
  std::vector<double> xs(static_cast<std::size_t>(f.grid.nx)),
      ys(static_cast<std::size_t>(f.grid.ny));
  for (int i = 0; i < f.grid.nx; ++i) xs[static_cast<std::size_t>(i)] = f.grid.x(i);
  for (int j = 0; j < f.grid.ny; ++j) ys[static_cast<std::size_t>(j)] = f.grid.y(j);
  hdf5::write_atomically(h5, [&](hid_t file) {
    hdf5::write_rows<double>(file, "ftle", f.sigma, static_cast<std::size_t>(f.grid.nx));
    hdf5::write_dataset<double>(file, "x", xs);
    hdf5::write_dataset<double>(file, "y", ys);
    hdf5::write_attribute(file, "t0", f.t0);
    hdf5::write_attribute(file, "window", f.window);
  });
  // A 3-D CoRectMesh one point thick (ParaView puts a 2-D one in the y-z plane); dimensions,
  // origin and spacing are listed slowest axis first: z, y, x.
  const double dx = (f.grid.max[0] - f.grid.min[0]) / (f.grid.nx - 1);
  const double dy = (f.grid.max[1] - f.grid.min[1]) / (f.grid.ny - 1);
  auto xdmf = h5;
  xdmf.replace_extension(".xdmf");
  std::ofstream out(xdmf);
  out << fmt::format(
      "<?xml version=\"1.0\" ?>\n<Xdmf Version=\"3.0\">\n <Domain>\n"
      "  <Grid Name=\"ftle\" GridType=\"Uniform\">\n"
      "   <Time Value=\"{}\"/>\n"
      "   <Topology TopologyType=\"3DCoRectMesh\" Dimensions=\"1 {} {}\"/>\n"
      "   <Geometry GeometryType=\"ORIGIN_DXDYDZ\">\n"
      "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"XML\">0 {} {}</DataItem>\n"
      "    <DataItem Dimensions=\"3\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"XML\">1 {} {}</DataItem>\n"
      "   </Geometry>\n"
      "   <Attribute Name=\"ftle\" AttributeType=\"Scalar\" Center=\"Node\">\n"
      "    <DataItem Dimensions=\"1 {} {}\" NumberType=\"Float\" Precision=\"8\" "
      "Format=\"HDF\">{}:/ftle</DataItem>\n"
      "   </Attribute>\n  </Grid>\n </Domain>\n</Xdmf>\n",
      f.t0, f.grid.ny, f.grid.nx, f.grid.min[1], f.grid.min[0], dy, dx, f.grid.ny, f.grid.nx,
      h5.filename().string());
  if (!out) throw std::runtime_error(xdmf.string() + ": cannot be written");
}

}  // namespace sph
