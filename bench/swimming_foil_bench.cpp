// The seed's deforming body (Sun et al., §III-C, figs. 8, 10, 11): the swimming NACA0012 at
// Re = 5000. Runs the case, then writes
//   fish_coefficients.csv/.png   C_D and C_L over the periods (fig. 10), and prints the mean C_D
//                                over the whole periods after the ramps (negative: thrust), and
//                                with --baseline the same for the profile held fixed (at a
//                                uniform L/dx = 50 a fixed NACA0012 showed C_D < 0 too, from
//                                a nose below dx; refined at the body its drag is positive:
//                                docs/validation.md, the swimming foil);
//   fish_fxp.csv/.png            the pressure's share of the thrust along the upper and the
//                                lower side at t/T = 0 of the last period, f_xp = C_p n_x against
//                                x (fig. 11; n the outward normal, f_xp in units of ½ ρ U²);
//   fish_{pressure,vorticity}_{0,25,50,75}.png  the fluid coloured by C_p and by ω L/U at t/T =
//                                0, 0.25, 0.5, 0.75 of the last period (fig. 8).
// The case's snapshots must fall on quarter periods (output.snapshot_every = T/4).
//   bench-swimming-foil [--case FILE] [--out DIR] [--set KEY=VALUE ...] [--threads N] [--baseline]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <map>
#include <sstream>

#include "bench_case.hpp"
#include "bench_table.hpp"
#include "particle_picture.hpp"
#include "sph/case.hpp"
#include "sph/plot.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/snapshot_writer.hpp"

namespace {

namespace fs = std::filesystem;

struct Coefficients : sph::Observer {
  std::vector<double> t, cd, cl;
  void on_sample(const sph::Sample& s) override {
    if (s.bodies.empty()) return;
    t.push_back(s.t);
    cd.push_back(s.bodies[0].cd);
    cl.push_back(s.bodies[0].cl);
  }
};

// Rows of surface_pressure.csv at time t (to within eps): x, y, cp, in outline order.
struct Outline {
  std::vector<double> x, y, cp;
};
Outline surface_at(const fs::path& csv, double t, double eps) {
  std::ifstream in(csv);
  if (!in) throw std::runtime_error(csv.string() + ": cannot be read");
  std::string line;
  std::getline(in, line);  // t,body,s,x,y,cp
  Outline o;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[6];
    for (auto& c : f) std::getline(ss, c, ',');
    if (std::abs(std::stod(f[0]) - t) > eps) continue;
    o.x.push_back(std::stod(f[3]));
    o.y.push_back(std::stod(f[4]));
    o.cp.push_back(std::stod(f[5]));
  }
  return o;
}

// dx: the coarsest spacing (the case's).
void picture(const sph::SnapshotData& s, const std::string& field, double range, double dx,
             const std::string& title, const fs::path& png) {
  sph::bench::ParticlePicture p;
  p.title = title;
  // C_p = 2 p / (ρ0 U²), ρ0 = U = 1
  sph::bench::add_fluid(p, s, field, field == "p" ? 2.0 : 1.0, dx);
  p.value_range = range;
  p.x0 = -0.75;
  p.x1 = 2.25;
  p.y0 = -0.75;
  p.y1 = 0.75;
  sph::bench::write_png(p, png);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The swimming NACA0012 at Re = 5000 (seed §III-C): forces, f_xp, pictures"};
  std::string out = "bench/results";
  std::string case_path = "cases/fish_naca0012_re5000.json";
  std::vector<std::string> sets;
  int threads = 2;
  bool baseline = false;
  app.add_option("--out", out, "Folder for the CSV files and pictures");
  app.add_flag("--baseline", baseline, "Also run the profile held fixed, for its mean C_D");
  app.add_option("--case", case_path, "The swimming-foil case");
  app.add_option("--set", sets, "KEY=VALUE overrides of the case");
  app.add_option("--threads", threads, "OpenMP threads");
  CLI11_PARSE(app, argc, argv);
  try {
    const nlohmann::json doc = sph::bench::read_case(case_path, sets);
    const sph::Case c = sph::Case::from_json(doc);
    const sph::BodySpec& body = c.bodies.at(0);
    if (body.motion.type != sph::MotionType::kMidlineWave) {
      throw std::runtime_error("the first body has no midline_wave motion");
    }
    const double period = body.chord / (body.motion.phase_speed * c.reference.velocity);
    const sph::Scene scene = sph::make_scene(c);
    // The spacing at the body: the finest level's (the case's dx without refinement).
    const double body_dx = c.dx / std::exp2(scene.finest_level);
    fs::create_directories(out);
    const fs::path dir = fs::path(out) / "fish_run";
    fs::remove_all(dir);
    sph::RunOptions o;
    o.out_dir = dir;
    o.threads = threads;
    sph::Simulation sim = sph::assemble(scene, o);
    Coefficients coef;
    sph::RunControl control;
    sim.run(coef, control);
    const nlohmann::json summary = sim.summary();

    // The mean over whole periods after both ramps.
    const double ramps =
        std::max(body.motion.start + body.motion.ramp_time, c.inflow ? c.inflow->ramp_time : 0.0);
    const double from = std::ceil(ramps / period - 1e-9) * period;
    const double periods = std::floor((c.end_time - from) / period + 1e-9);
    const double to = from + periods * period;
    double cd_sum = 0.0, cl_sum = 0.0;
    int n = 0;
    sph::bench::Table history({"t", "t_over_T", "cd", "cl"});
    for (std::size_t k = 0; k < coef.t.size(); ++k) {
      history.add_row(
          {sph::bench::Table::number(coef.t[k]), sph::bench::Table::number(coef.t[k] / period),
           sph::bench::Table::number(coef.cd[k]), sph::bench::Table::number(coef.cl[k])});
      if (coef.t[k] > from + 1e-9 && coef.t[k] <= to + 1e-9) {
        cd_sum += coef.cd[k];
        cl_sum += coef.cl[k];
        ++n;
      }
    }
    history.write_csv(fs::path(out) / "fish_coefficients.csv");
    sph::Figure plot{
        fmt::format("Swimming NACA0012, Re = 5000, L/dx = {:g} at the body", body.chord / body_dx),
        "t / T",
        "coefficient",
        {}};
    std::vector<double> tt;
    for (double t : coef.t) tt.push_back(t / period);
    plot.series.push_back({"C_D", tt, coef.cd, false, std::array{0.1, 0.3, 0.8}});
    plot.series.push_back({"C_L", tt, coef.cl, false, std::array{0.8, 0.1, 0.1}});
    sph::write_plot(plot, fs::path(out) / "fish_coefficients.png", 900, 560);

    // f_xp at t/T = 0 of the last whole period with a snapshot.
    const double t0 = std::floor(c.end_time / period + 1e-9) * period;
    const Outline s = surface_at(dir / "surface_pressure.csv", t0, 1e-6 * period);
    if (s.x.size() < 8) throw std::runtime_error(fmt::format("no surface pressure at t = {}", t0));
    const std::size_t m = s.x.size();
    const std::size_t head =
        static_cast<std::size_t>(std::min_element(s.x.begin(), s.x.end()) - s.x.begin());
    sph::bench::Table fxp({"side", "x", "y", "cp", "nx", "fxp"});
    std::vector<double> ux, uf, lx, lf;
    for (std::size_t k = 0; k < m; ++k) {
      // Outward normal of a counter-clockwise outline: the tangent turned clockwise.
      const std::size_t a = (k + m - 1) % m, b = (k + 1) % m;
      const double tx = s.x[b] - s.x[a], ty = s.y[b] - s.y[a];
      const double nx = ty / std::hypot(tx, ty);
      const double f = s.cp[k] * nx;
      const bool upper = k <= head;  // the outline runs from the tail over the top to the head
      fxp.add_row({upper ? "upper" : "lower", sph::bench::Table::number(s.x[k]),
                   sph::bench::Table::number(s.y[k]), sph::bench::Table::number(s.cp[k]),
                   sph::bench::Table::number(nx), sph::bench::Table::number(f)});
      (upper ? ux : lx).push_back(s.x[k] - s.x[head]);
      (upper ? uf : lf).push_back(f);
    }
    fxp.write_csv(fs::path(out) / "fish_fxp.csv");
    sph::Figure fp{
        fmt::format("f_xp = C_p n_x at t/T = 0 (t = {:g})", t0), "x from the head / L", "f_xp", {}};
    fp.series.push_back({"upper side", ux, uf, true, std::array{0.8, 0.1, 0.1}});
    fp.series.push_back({"lower side", lx, lf, true, std::array{0.1, 0.3, 0.8}});
    sph::write_plot(fp, fs::path(out) / "fish_fxp.png", 900, 560);

    // Pictures over the last period.
    std::map<int, fs::path> by_quarter;
    for (const auto& e : fs::directory_iterator(dir / "snapshots")) {
      if (e.path().extension() != ".h5") continue;
      const sph::SnapshotData d = sph::read_snapshot(e.path());
      const double q = (d.t - (t0 - period)) / period * 4.0;
      const long qi = std::lround(q);
      if (qi >= 1 && qi <= 4 && std::abs(q - qi) < 1e-3)
        by_quarter[static_cast<int>(qi % 4)] = e.path();
    }
    for (const auto& [q, path] : by_quarter) {
      const sph::SnapshotData d = sph::read_snapshot(path);
      picture(d, "p", 1.0, c.dx,
              fmt::format("C_p in [-1, 1], t/T = {:.2f} (t = {:g})", q / 4.0, d.t),
              fs::path(out) / fmt::format("fish_pressure_{}.png", q * 25));
      picture(d, "vorticity", 20.0, c.dx,
              fmt::format("vorticity in [-20, 20] U/L, t/T = {:.2f} (t = {:g})", q / 4.0, d.t),
              fs::path(out) / fmt::format("fish_vorticity_{}.png", q * 25));
    }

    // The same flow past the profile held fixed: its mean C_D over the same window.
    std::string fixed_cd = "-";
    if (baseline) {
      nlohmann::json fixed = doc;
      fixed["bodies"][0].erase("motion");
      sph::RunOptions fo;
      fo.out_dir = fs::path(out) / "fish_fixed_run";
      fo.threads = threads;
      fs::remove_all(fo.out_dir);
      sph::Simulation fsim = sph::assemble(sph::make_scene(sph::Case::from_json(fixed)), fo);
      Coefficients fc;
      sph::RunControl fcontrol;
      fsim.run(fc, fcontrol);
      double sum = 0.0;
      int count = 0;
      for (std::size_t k = 0; k < fc.t.size(); ++k) {
        if (fc.t[k] > from + 1e-9 && fc.t[k] <= to + 1e-9) {
          sum += fc.cd[k];
          ++count;
        }
      }
      if (count) fixed_cd = sph::bench::Table::number(sum / count);
    }
    sph::bench::Table table({"L/dx", "L/dx_far", "particles", "periods_averaged", "mean_cd",
                             "mean_cl", "mean_cd_fixed", "area_drift_max", "wall_reflections",
                             "wall_s"});
    table.add_row({sph::bench::Table::number(body.chord / body_dx),
                   sph::bench::Table::number(body.chord / c.dx),
                   std::to_string(summary["particles"].get<long>()),
                   sph::bench::Table::number(periods),
                   n ? sph::bench::Table::number(cd_sum / n) : "-",
                   n ? sph::bench::Table::number(cl_sum / n) : "-", fixed_cd,
                   sph::bench::Table::number(summary["bodies"][0].value("area_drift_max", 0.0)),
                   sph::bench::Table::number(summary["diagnostics"]["wall_reflections"]),
                   sph::bench::Table::number(summary["wall_s"])});
    table.print(fmt::format("Swimming NACA0012, Re = 5000, T = {:g}: mean over t in ({:g}, {:g}]",
                            period, from, to));
    table.write_csv(fs::path(out) / "fish_summary.csv");
    fmt::print(
        "wrote {0}/fish_coefficients.csv/.png, fish_fxp.csv/.png, fish_*_{{0,25,50,75}}.png\n",
        out);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
  return 0;
}
