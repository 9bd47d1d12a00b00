#include "sph/integration.hpp"

namespace sph {

void RungeKutta4::begin(const Particles& p, std::size_t rows) {
  rows_ = rows;
  list_.clear();
  for (int d = 0; d < kDim; ++d) {
    const auto k = static_cast<std::size_t>(d);
    r0_[k].assign(p.r[k].begin(), p.r[k].begin() + static_cast<std::ptrdiff_t>(rows));
    u0_[k].assign(p.u[k].begin(), p.u[k].begin() + static_cast<std::ptrdiff_t>(rows));
    dr_[k].assign(rows, 0.0);
    du_[k].assign(rows, 0.0);
  }
  rho0_.assign(p.rho.begin(), p.rho.begin() + static_cast<std::ptrdiff_t>(rows));
  drho_.assign(rows, 0.0);
}

void RungeKutta4::begin(const Particles& p, std::span<const std::uint32_t> rows) {
  list_.assign(rows.begin(), rows.end());
  rows_ = list_.size();
  const std::size_t n = rows_;
  for (int d = 0; d < kDim; ++d) {
    const auto k = static_cast<std::size_t>(d);
    r0_[k].resize(n);
    u0_[k].resize(n);
    dr_[k].assign(n, 0.0);
    du_[k].assign(n, 0.0);
    for (std::size_t a = 0; a < n; ++a) {
      r0_[k][a] = p.r[k][list_[a]];
      u0_[k][a] = p.u[k][list_[a]];
    }
  }
  rho0_.resize(n);
  drho_.assign(n, 0.0);
  for (std::size_t a = 0; a < n; ++a) rho0_[a] = p.rho[list_[a]];
}

void RungeKutta4::permute(std::span<const std::uint32_t> order) {
  std::vector<double> tmp(rows_);
  const auto apply = [&](std::vector<double>& v) {
    for (std::size_t k = 0; k < rows_; ++k) tmp[k] = v[order[k]];
    v.swap(tmp);
  };
  for (auto* a : {&r0_, &u0_, &dr_, &du_}) {
    for (auto& v : *a) apply(v);
  }
  apply(rho0_);
  apply(drho_);
}

namespace {
constexpr double kWeight[RungeKutta4::kStages] = {1.0 / 6.0, 2.0 / 6.0, 2.0 / 6.0, 1.0 / 6.0};
}

void RungeKutta4::advance_listed(int stage, double dt, Particles& p, const StageFields& fields) {
  const double w = kWeight[stage];
  const bool last = stage == kStages - 1;
  const double c = last ? dt : stage_offset(stage + 1) * dt;
  const std::size_t n = rows_;
  const std::uint32_t* rows = list_.data();
  for (int d = 0; d < kDim; ++d) {
    const auto k = static_cast<std::size_t>(d);
    double* __restrict r = p.r[k].data();
    double* __restrict u = p.u[k].data();
    const double* __restrict a = fields.du[k].data();
#pragma omp parallel for schedule(static)
    for (std::size_t s = 0; s < n; ++s) {
      const std::size_t i = rows[s];
      dr_[k][s] += w * u[i];
      du_[k][s] += w * a[i];
      r[i] = r0_[k][s] + c * (last ? dr_[k][s] : u[i]);
      u[i] = u0_[k][s] + c * (last ? du_[k][s] : a[i]);
    }
  }
  double* __restrict rho = p.rho.data();
  const double* __restrict b = fields.drho.data();
#pragma omp parallel for schedule(static)
  for (std::size_t s = 0; s < n; ++s) {
    const std::size_t i = rows[s];
    drho_[s] += w * b[i];
    rho[i] = rho0_[s] + c * (last ? drho_[s] : b[i]);
  }
}

void RungeKutta4::advance(int stage, double dt, Particles& p, const StageFields& fields) {
  if (!list_.empty()) {
    advance_listed(stage, dt, p, fields);
    return;
  }
  const double w = kWeight[stage];
  const bool last = stage == kStages - 1;
  const double c = last ? dt : stage_offset(stage + 1) * dt;
  const std::size_t n = rows_;
  for (int d = 0; d < kDim; ++d) {
    const auto k = static_cast<std::size_t>(d);
    double* __restrict r = p.r[k].data();
    double* __restrict u = p.u[k].data();
    double* __restrict dr = dr_[k].data();
    double* __restrict du = du_[k].data();
    const double* __restrict r0 = r0_[k].data();
    const double* __restrict u0 = u0_[k].data();
    const double* __restrict a = fields.du[k].data();
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < n; ++i) {
      dr[i] += w * u[i];  // dr/dt = u at this stage
      du[i] += w * a[i];
      if (last) {
        r[i] = r0[i] + c * dr[i];
        u[i] = u0[i] + c * du[i];
      } else {
        r[i] = r0[i] + c * u[i];
        u[i] = u0[i] + c * a[i];
      }
    }
  }
  double* __restrict rho = p.rho.data();
  double* __restrict drho = drho_.data();
  const double* __restrict rho0 = rho0_.data();
  const double* __restrict b = fields.drho.data();
#pragma omp parallel for schedule(static)
  for (std::size_t i = 0; i < n; ++i) {
    drho[i] += w * b[i];
    rho[i] = rho0[i] + c * (last ? drho[i] : b[i]);
  }
}

}  // namespace sph
