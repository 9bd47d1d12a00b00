#include "sph/forces.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sph/mls.hpp"
#include "sph/pair_view.hpp"
#include "sph/probes.hpp"
#include "sph/refinement.hpp"
#include "sph/refinement_region.hpp"

namespace sph {
namespace {

// As for the ghosts and probes: MLS where det(A / A_00) is at least this.
constexpr double kMlsMinDet = 0.005;
constexpr double kDryShepard = 1e-9;
// The Runge–Kutta weights of the stages.
constexpr double kStageWeight[4] = {1.0 / 6.0, 1.0 / 3.0, 1.0 / 3.0, 1.0 / 6.0};
// The smoothing of C_L before its crossings and peaks are read (coefficients.hpp), in units of
// L/U: a box of this width passes the shedding of a cylinder (period ≈ 6 L/U) with 0.3 % loss.
constexpr double kClSmoothing = 0.25;

}  // namespace

std::vector<double> vorticity(const Particles& particles, const NeighbourSearch& neighbours,
                              const Physics& physics, const StageFields& fields, std::size_t rows) {
  static_assert(kDim == 2, "the pass is written out for 2D");
  const std::size_t n = particles.size();
  std::vector<double> w(n, 0.0);
  if (neighbours.rows() < rows) return w;
  const bool renormalised = fields.lxx.size() >= rows;
  const bool separate = fields.separate_viscous_velocity && fields.u_viscous[0].size() == n;
  const double* __restrict u = particles.u[0].data();
  const double* __restrict v = particles.u[1].data();
  const double* __restrict uv = separate ? fields.u_viscous[0].data() : u;
  const double* __restrict vv = separate ? fields.u_viscous[1].data() : v;
  const double* __restrict rho = particles.rho.data();
  const double* __restrict m = particles.m.data();
  const Kind* __restrict kind = particles.kind.data();
  with_pair_view(particles, neighbours, physics, [&](const auto& pairs) {
#pragma omp parallel for schedule(static)
    for (std::size_t i = 0; i < rows; ++i) {
      if (kind[i] != Kind::kFluid) continue;
      const double ui = u[i], vi = v[i];
      double dudx = 0, dudy = 0, dvdx = 0, dvdy = 0;
      pairs.for_each(i, [&](const Pair& q) {
        const std::uint32_t j = q.j;
        const double f = q.f * m[j] / rho[j];
        const double wx = -f * q.dx, wy = -f * q.dy;  // ∇_i W_ij V_j
        const bool ghost = kind[j] == Kind::kGhost;
        const double du = (ghost ? uv[j] : u[j]) - ui, dv = (ghost ? vv[j] : v[j]) - vi;
        dudx += du * wx;
        dudy += du * wy;
        dvdx += dv * wx;
        dvdy += dv * wy;
      });
      if (renormalised) {
        // ∇u L_i: the gradient of each component through the renormalisation matrix.
        const double lxx = fields.lxx[i], lxy = fields.lxy[i], lyy = fields.lyy[i];
        const double dv_dx = lxx * dvdx + lxy * dvdy, du_dy = lxy * dudx + lyy * dudy;
        w[i] = dv_dx - du_dy;
      } else {
        w[i] = dvdx - dudy;
      }
    }
  });
  return w;
}

std::optional<Vec> interpolate_velocity(const Particles& particles,
                                        const NeighbourSearch& neighbours, const Physics& physics,
                                        const Vec& x) {
  MlsMoments mom;
  MlsField fu, fv;
  const auto fluid = [&](std::uint32_t j) { return particles.kind[j] == Kind::kFluid; };
  for_each_point_pair(particles, neighbours, physics.kernel, x, fluid, [&](const PointPair& q) {
    const double w = q.w * particles.m[q.j] / particles.rho[q.j];
    mom.add(w, q.xs, q.ys);
    fu.add(w, q.xs, q.ys, particles.u[0][q.j]);
    fv.add(w, q.xs, q.ys, particles.u[1][q.j]);
  });
  if (mom.a00 <= kDryShepard) return std::nullopt;
  const MlsSystem sys(mom);
  if (sys.well_posed(kMlsMinDet)) return Vec(sys.solve(fu).value, sys.solve(fv).value);
  return Vec(sys.shepard(fu), sys.shepard(fv));
}

Forces::Forces(const Scene& scene, const Bodies& bodies, std::filesystem::path out_dir,
               const WallRepulsion* spring)
    : bodies_(bodies),
      spring_(spring),
      rho0_(scene.input.fluid.rho0),
      u_ref_(scene.input.reference.velocity),
      l_ref_(scene.input.reference.length),
      dx_(scene.dx),
      out_dir_(std::move(out_dir)) {
  const std::size_t nb = bodies.count();
  const RefinementRegions regions = refinement_regions(scene, &bodies);
  for (std::size_t b = 0; b < nb; ++b) {
    surface_level_.push_back(surface_level(regions, bodies.geometry(b), scene.dx));
    step_level_ = std::max(step_level_, surface_level_.back());
  }
  step_.assign(nb, {});
  impulse_.assign(nb, {});
  recirculation_.assign(nb, 0.0);
  cd_.assign(nb, {});
  cl_.assign(nb, {});
  cdp_.assign(nb, {});
  cdv_.assign(nb, {});
  lw_.assign(nb, {});
}

Forces::~Forces() = default;

BodyForce Forces::stage_force(const StageContext& ctx, std::size_t b) const {
  static_assert(kDim == 2, "the pass is written out for 2D");
  BodyForce out;
  const GhostBoundary* ghosts = bodies_.ghosts();
  if (!ghosts || bodies_.ghost_end(b) == bodies_.ghost_begin(b)) return out;
  const Particles& p = ctx.particles;
  const StageFields& f = ctx.fields;
  const std::size_t rows = ctx.rows;
  const std::uint32_t g0 =
      static_cast<std::uint32_t>(ghosts->particle_index(rows, bodies_.ghost_begin(b)));
  const std::uint32_t g1 =
      static_cast<std::uint32_t>(ghosts->particle_index(rows, bodies_.ghost_end(b)));
  const bool separate = f.separate_viscous_velocity;
  const double* __restrict x = p.r[0].data();
  const double* __restrict y = p.r[1].data();
  const double* __restrict u = separate ? f.u_viscous[0].data() : p.u[0].data();
  const double* __restrict v = separate ? f.u_viscous[1].data() : p.u[1].data();
  const double* __restrict pr = f.p.data();
  const double* __restrict vol = f.vol.data();
  const Kind* __restrict kind = p.kind.data();
  const double kmu = Physics::kViscousK * ctx.physics.mu;
  const bool morris = ctx.physics.morris;  // the momentum pass's viscous operator
  // The fluid particles that can have ghosts of b in their list lie in its box, widened by the
  // list's radius.
  const BodyGeometry& body = bodies_.geometry(b);
  Box box = body.bounds();
  box.min.array() -= ctx.neighbours.radius();
  box.max.array() += ctx.neighbours.radius();
  const auto ghost_of_b = [g0, g1](std::uint32_t j) { return j >= g0 && j < g1; };
  double fpx = 0, fpy = 0, fvx = 0, fvy = 0;
  with_pair_view(p, ctx.neighbours, ctx.physics, [&](const auto& pairs) {
#pragma omp parallel for schedule(static) reduction(+ : fpx, fpy, fvx, fvy)
    for (std::size_t i = 0; i < rows; ++i) {
      if (kind[i] != Kind::kFluid || x[i] < box.min[0] || x[i] > box.max[0] || y[i] < box.min[1] ||
          y[i] > box.max[1]) {
        continue;
      }
      const double ui = u[i], vi = v[i], pi = pr[i], vi_vol = vol[i];
      double sx = 0, sy = 0, tx = 0, ty = 0;
      pairs.for_each_if(i, ghost_of_b, [&](const Pair& q) {
        const std::uint32_t j = q.j;
        const double fv = q.f * vol[j];
        const double wx = -fv * q.dx;  // ∇_i W_ij V_j
        const double wy = -fv * q.dy;
        const double fp = pi + pr[j];
        sx += fp * wx;
        sy += fp * wy;
        add_viscous_pair(morris, u[j] - ui, v[j] - vi, q.dx, q.dy, q.r2, wx, wy, fv, tx, ty);
      });
      fpx += vi_vol * sx;
      fpy += vi_vol * sy;
      if (spring_) {
        const Vec a = spring_->body_acceleration(body, Vec(x[i], y[i]), p.level[i]);
        fpx -= p.m[i] * a[0];
        fpy -= p.m[i] * a[1];
      }
      fvx -= vi_vol * kmu * tx;
      fvy -= vi_vol * kmu * ty;
    }
  });
  out.pressure = Vec(fpx, fpy);
  out.viscous = Vec(fvx, fvy);
  return out;
}

void Forces::after_rates(StageContext& ctx) {
  if (ctx.level >= 0 && ctx.level != step_level_) return;
  if (ctx.stage == 0) {
    step_start_ = ctx.t;
    for (auto& s : step_) s = {};
  }
  const double w = kStageWeight[ctx.stage];
  for (std::size_t b = 0; b < bodies_.count(); ++b) {
    const BodyForce f = stage_force(ctx, b);
    step_[b].pressure += w * f.pressure;
    step_[b].viscous += w * f.viscous;
  }
}

void Forces::after_level_step(StageContext& ctx) {
  if (ctx.level == step_level_) integrate_to(ctx.t);
}

void Forces::after_step(StageContext& ctx) {
  // Multi-rate, the surface level's last step has already ended at ctx.t: nothing is left.
  integrate_to(ctx.t);
}

void Forces::integrate_to(double t) {
  const double dt = t - step_start_;
  if (dt <= 0) return;
  for (std::size_t b = 0; b < bodies_.count(); ++b) {
    impulse_[b].pressure += dt * step_[b].pressure;
    impulse_[b].viscous += dt * step_[b].viscous;
    step_[b] = {};
  }
  interval_ += dt;
  step_start_ = t;
}

double Forces::recirculation_length(const StageContext& ctx, std::size_t b) const {
  const BodyGeometry& g = bodies_.geometry(b);
  const double y0 = g.position()[1];
  const double x_end = ctx.scene.domain.max[0];
  // The rear point: where the line y = y0 leaves the body.
  double xr = g.position()[0];
  const double step = 0.25 * dx_;
  while (xr < x_end && g.signed_distance(Vec(xr, y0)) < 0) xr += step;
  bool reversed = false;
  double prev_x = xr, prev_u = 0.0;
  for (double x = xr + 0.5 * dx_; x < std::min(x_end, xr + 20.0 * l_ref_); x += 0.5 * dx_) {
    const auto vel = interpolate_velocity(ctx.particles, ctx.neighbours, ctx.physics, Vec(x, y0));
    if (!vel) continue;
    const double ux = (*vel)[0];
    if (!reversed) {
      if (ux < 0) {
        reversed = true;
      } else if (x - xr > l_ref_) {
        return 0.0;
      }
    } else if (ux >= 0) {
      // The zero between the last negative sample and this one.
      return prev_x + (x - prev_x) * (-prev_u) / (ux - prev_u) - xr;
    }
    prev_x = x;
    prev_u = ux;
  }
  return reversed ? prev_x - xr : 0.0;
}

void Forces::add_to_sample(const StageContext& ctx, Sample& sample) {
  const std::size_t nb = bodies_.count();
  for (std::size_t b = 0; b < nb; ++b) recirculation_[b] = recirculation_length(ctx, b);
  if (interval_ <= 0) return;  // no step since the last sample (t = 0)
  for (std::size_t b = 0; b < nb; ++b) lw_[b].push_back(recirculation_[b]);
  const double scale = 2.0 / (rho0_ * u_ref_ * u_ref_ * l_ref_) / interval_;
  if (!out_dir_.empty() && !csv_) {
    csv_ = std::make_unique<CsvFile>(
        out_dir_ / "coefficients.csv",
        std::vector<std::string>{"t", "body", "cd", "cl", "cd_p", "cd_v"}, resume_time_);
  }
  const bool write = csv_ && sample.t > last_row_t_;
  t_.push_back(sample.t);
  for (std::size_t b = 0; b < nb; ++b) {
    const Vec total = impulse_[b].total() * scale;
    BodyCoefficients c;
    c.body = bodies_.spec(b).name;
    c.cd = total[0];
    c.cl = total[1];
    c.cd_pressure = impulse_[b].pressure[0] * scale;
    c.cd_viscous = impulse_[b].viscous[0] * scale;
    cd_[b].push_back(c.cd);
    cl_[b].push_back(c.cl);
    cdp_[b].push_back(c.cd_pressure);
    cdv_[b].push_back(c.cd_viscous);
    if (write) csv_->write_row(sample.t, c.body, {c.cd, c.cl, c.cd_pressure, c.cd_viscous});
    sample.bodies.push_back(std::move(c));
    impulse_[b] = {};
  }
  if (write) last_row_t_ = sample.t;
  interval_ = 0.0;
}

void Forces::add_diagnostics(const StageContext&,
                             std::vector<std::pair<std::string, double>>& out) {
  for (std::size_t b = 0; b < bodies_.count(); ++b) {
    out.emplace_back("recirculation_" + bodies_.spec(b).name, recirculation_[b]);
  }
}

CoefficientAnalysis Forces::analysis(std::size_t b) const {
  CoefficientAnalysisParams prm;
  prm.length = l_ref_;
  prm.velocity = u_ref_;
  prm.smoothing = kClSmoothing * l_ref_ / u_ref_;
  return analyse_coefficients(t_, cd_[b], cl_[b], prm);
}

void Forces::add_to_summary(nlohmann::json& summary) const {
  nlohmann::json by_body = nlohmann::json::object();
  for (std::size_t b = 0; b < bodies_.count(); ++b) {
    const CoefficientAnalysis a = analysis(b);
    nlohmann::json j = to_json(a);
    j["body"] = bodies_.spec(b).name;
    j["samples"] = t_.size();
    j["cl_smoothing"] = kClSmoothing * l_ref_ / u_ref_;
    // The instantaneous L_w flickers by a few Δx with the particles next to the axis: the
    // mean over the window of cd_final.
    double lw = 0.0;
    std::size_t n = 0;
    for (std::size_t k = 0; k < t_.size() && k < lw_[b].size(); ++k) {
      if (t_[k] < a.final_start) continue;
      lw += lw_[b][k];
      ++n;
    }
    lw = n > 0 ? lw / static_cast<double>(n) : recirculation_[b];
    j["recirculation_length"] = a.periodic ? nlohmann::json() : nlohmann::json(lw / l_ref_);
    j["reference"] = {{"velocity", u_ref_}, {"length", l_ref_}, {"rho0", rho0_}};
    if (b == 0) summary["coefficients"] = j;
    by_body[bodies_.spec(b).name] = j;
  }
  if (bodies_.count() > 1) summary["coefficients_by_body"] = by_body;
}

void Forces::write_surface_pressure(const StageContext& ctx) {
  if (out_dir_.empty() || ctx.t <= last_surface_t_) return;
  if (!surface_csv_) {
    surface_csv_ = std::make_unique<CsvFile>(
        out_dir_ / "surface_pressure.csv",
        std::vector<std::string>{"t", "body", "s", "x", "y", "cp"}, surface_resume_time_);
  }
  // p_∞: the mean pressure of the fluid within one reference length downstream of the inflow
  // buffer. (Not the buffer's own: it holds ρ0, so p = 0, whatever the level of the channel's
  // pressure; in the APR cylinder the fluid there sat 0.02 ρU² above it.)
  const Particles& p = ctx.particles;
  double x_in = -std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < ctx.rows; ++i) {
    if (p.kind[i] == Kind::kInflow) x_in = std::max(x_in, p.r[0][i]);
  }
  double p_inf = 0.0;
  std::size_t n_in = 0;
  for (std::size_t i = 0; i < ctx.rows; ++i) {
    if (p.kind[i] != Kind::kFluid || p.r[0][i] < x_in || p.r[0][i] > x_in + l_ref_) continue;
    p_inf += ctx.physics.pressure(p.rho[i]);
    ++n_in;
  }
  if (n_in > 0) p_inf /= static_cast<double>(n_in);
  const double scale = 2.0 / (rho0_ * u_ref_ * u_ref_);
  for (std::size_t b = 0; b < bodies_.count(); ++b) {
    // At the spacing and with the kernel of the level the surface lies in: the coarsest
    // kernel's support spans the whole body in a refined run.
    const int level = surface_level_[b];
    const auto outline = bodies_.geometry(b).outline(dx_ / static_cast<double>(1 << level));
    const WendlandC2& kernel = ctx.physics.levels.of_level(level);
    double s = 0.0;
    for (std::size_t k = 0; k < outline.size(); ++k) {
      if (k > 0) s += (outline[k].point - outline[k - 1].point).norm();
      const Vec& r = outline[k].point;
      const double pw = interpolate_pressure(p, ctx.neighbours, ctx.physics, kernel, r);
      surface_csv_->write_row(ctx.t, bodies_.spec(b).name, {s, r[0], r[1], scale * (pw - p_inf)});
    }
  }
  last_surface_t_ = ctx.t;
}

std::vector<SnapshotField> Forces::snapshot_fields(const StageContext& ctx) {
  write_surface_pressure(ctx);
  return {
      {"vorticity", vorticity(ctx.particles, ctx.neighbours, ctx.physics, ctx.fields, ctx.rows)}};
}

void Forces::save(Archive& a) const {
  a.put("t", t_);
  for (std::size_t b = 0; b < bodies_.count(); ++b) {
    const std::string k = std::to_string(b);
    a.put("cd_" + k, cd_[b]);
    a.put("cl_" + k, cl_[b]);
    a.put("cdp_" + k, cdp_[b]);
    a.put("cdv_" + k, cdv_[b]);
    a.put("lw_" + k, lw_[b]);
    a.put("impulse_" + k, std::vector<double>{impulse_[b].pressure[0], impulse_[b].pressure[1],
                                              impulse_[b].viscous[0], impulse_[b].viscous[1]});
  }
  a.put("interval", interval_);
  a.put("step_start", step_start_);
  a.put("last_row_t", last_row_t_);
  a.put("last_surface_t", last_surface_t_);
}

void Forces::load(const Archive& a) {
  t_ = a.doubles("t");
  for (std::size_t b = 0; b < bodies_.count(); ++b) {
    const std::string k = std::to_string(b);
    cd_[b] = a.doubles("cd_" + k);
    cl_[b] = a.doubles("cl_" + k);
    cdp_[b] = a.doubles("cdp_" + k);
    cdv_[b] = a.doubles("cdv_" + k);
    lw_[b] = a.doubles("lw_" + k);
    const auto& imp = a.doubles("impulse_" + k);
    impulse_[b].pressure = Vec(imp.at(0), imp.at(1));
    impulse_[b].viscous = Vec(imp.at(2), imp.at(3));
  }
  interval_ = a.scalar("interval");
  step_start_ = a.scalar("step_start");
  last_row_t_ = a.scalar("last_row_t");
  last_surface_t_ = a.scalar("last_surface_t");
  resume_time_ = last_row_t_;
  surface_resume_time_ = last_surface_t_;
}

}  // namespace sph
