#include "sph/probes.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/mls.hpp"
#include "sph/pair_view.hpp"

namespace sph {
namespace {

// As for the ghosts (ghost_boundary.hpp): MLS where det(A / A_00) is at least this.
constexpr double kMlsMinDet = 0.005;
constexpr double kDryShepard = 1e-9;

double front(const Particles& p, std::size_t rows, double floor, double layer, double dx) {
  const double top = floor + layer;
  double xmax = -std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(max : xmax)
  for (std::size_t i = 0; i < rows; ++i) {
    if (p.kind[i] != Kind::kFluid || p.r[1][i] >= top) continue;
    xmax = std::max(xmax, p.r[0][i]);
  }
  return std::isfinite(xmax) ? xmax + 0.5 * dx : std::numeric_limits<double>::quiet_NaN();
}

double height(const Particles& p, std::size_t rows, double floor, double x, double dx) {
  double ymax = -std::numeric_limits<double>::infinity();
#pragma omp parallel for schedule(static) reduction(max : ymax)
  for (std::size_t i = 0; i < rows; ++i) {
    if (p.kind[i] != Kind::kFluid || std::abs(p.r[0][i] - x) >= dx) continue;
    ymax = std::max(ymax, p.r[1][i]);
  }
  return std::isfinite(ymax) ? ymax + 0.5 * dx - floor : 0.0;
}

}  // namespace

double interpolate_pressure(const Particles& particles, const NeighbourSearch& neighbours,
                            const Physics& physics, const Vec& x) {
  return interpolate_pressure(particles, neighbours, physics, physics.kernel, x);
}

double interpolate_pressure(const Particles& particles, const NeighbourSearch& neighbours,
                            const Physics& physics, const WendlandC2& kernel, const Vec& x) {
  MlsMoments mom;
  MlsField fp;
  const auto fluid = [&](std::uint32_t j) { return particles.kind[j] == Kind::kFluid; };
  for_each_point_pair(particles, neighbours, kernel, x, fluid, [&](const PointPair& q) {
    const double rho = particles.rho[q.j];
    const double w = q.w * particles.m[q.j] / rho;
    mom.add(w, q.xs, q.ys);
    fp.add(w, q.xs, q.ys, physics.pressure(rho));
  });
  if (mom.a00 <= kDryShepard) return 0.0;
  const MlsSystem sys(mom);
  return sys.well_posed(kMlsMinDet) ? sys.solve(fp).value : sys.shepard(fp);
}

Probes::Probes(const Scene& scene, std::filesystem::path out_dir)
    : probes_(scene.input.probes),
      floor_(scene.domain.min[1]),
      dx_(scene.dx),
      out_dir_(std::move(out_dir)) {}

Probes::~Probes() = default;

std::vector<double> Probes::values(const StageContext& ctx) const {
  std::vector<double> out;
  out.reserve(probes_.size());
  for (const auto& pr : probes_) {
    switch (pr.type) {
      case ProbeType::kPressure:
        out.push_back(interpolate_pressure(ctx.particles, ctx.neighbours, ctx.physics, pr.point));
        break;
      case ProbeType::kFront:
        out.push_back(front(ctx.particles, ctx.rows, floor_, pr.layer.value_or(2.0 * dx_), dx_));
        break;
      case ProbeType::kHeight:
        out.push_back(height(ctx.particles, ctx.rows, floor_, pr.x, dx_));
        break;
    }
  }
  return out;
}

void Probes::add_to_sample(const StageContext& ctx, Sample& sample) {
  const std::vector<double> v = values(ctx);
  for (std::size_t k = 0; k < probes_.size(); ++k) sample.probes[probes_[k].name] = v[k];
  if (out_dir_.empty() || (wrote_ && sample.t <= last_t_)) return;
  if (!csv_) {
    std::vector<std::string> header = {"t"};
    for (const auto& pr : probes_) header.push_back(pr.name);
    csv_ = std::make_unique<CsvFile>(out_dir_ / "probes.csv", header, resume_time_);
  }
  std::vector<double> row = {sample.t};
  row.insert(row.end(), v.begin(), v.end());
  csv_->write_row(row);
  last_t_ = sample.t;
  wrote_ = true;
}

void Probes::save(Archive& a) const {
  a.put("last_t", last_t_);
}

void Probes::load(const Archive& a) {
  // The rows up to the last one written before the checkpoint are kept; the resumed run
  // writes the next ones.
  last_t_ = a.scalar("last_t");
  wrote_ = last_t_ >= 0;
  resume_time_ = last_t_;
}

}  // namespace sph
