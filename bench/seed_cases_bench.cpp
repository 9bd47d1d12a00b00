// The seed's fixed-body cases on the seed's domain (Sun et al. 2017, §III-A and §III-B, issue 13):
//   --case naca      cases/naca0010_re10000.json, NACA0010 at α = 30°, Re = 10 000
//   --case cylinder  cases/cylinder_re9500.json, the impulsively started cylinder, Re = 9500
// Runs the case (to its end, or --end-time) into OUT/<name>, or, with --run DIR, reads a run that
// sph-run wrote there (a long run, restarted as often as it took). It writes into OUT:
//   <name>_coefficients.csv/.png   C_D and C_L against time (the paper's figs. 2 and 5)
//   <name>_cost.csv                particles per level, the uniform equivalent and the saving,
//                                  wall time, steps, particle-steps/s, the mean coefficients and
//                                  St over the developed wake (after t U/L = 2.5 for the NACA, 5
//                                  for the cylinder; "-" until 3 periods have been shed), the
//                                  run's worst disorder, smallest spacing, largest void fraction
//                                  and lost particles
//   <name>_vorticity_t<T>.png      vorticity at the paper's times that the run reached (figs. 1,
//                                  3, 6, 7): NACA t U/c = 7.488, 15.64, 24.46; cylinder t U/D =
//                                  1.969, 9.938, 18.0 (the runs write snapshots at those times)
//   naca0010_re10000_pressure_t7.488.png   the pressure around the profile (fig. 4)
//   cylinder_re9500_early_drag.csv/.png    C_D for t U/R <= 6 against Koumoutsakos & Leonard
//                                  (1995) (reference/cylinder_re9500_kl95.csv), with the RMS and
//                                  largest differences and both curves' peaks
// --tic-compare (NACA): the case twice, TIC on and off (or --run DIR --run-tic-off DIR2), the void
// fraction of both against time (naca_tic_void_fraction.csv/.png) and both vorticity pictures, one
// above the other, at each paper time reached (naca_tic_vorticity_t<T>.png).
// The shipped resolution takes hours on 2 cores (the README gives the measured cost): run the case
// with sph-run in the background and point --run at it.
//   bench-seed-cases --case naca|cylinder [--run DIR] [--tic-compare] [--run-tic-off DIR]
//     [--out DIR] [--threads N] [--end-time T] [--set KEY=VALUE ...]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <fstream>
#include <limits>
#include <map>
#include <optional>
#include <sstream>

#include "bench_case.hpp"
#include "bench_table.hpp"
#include "particle_picture.hpp"
#include "sph/case.hpp"
#include "sph/coefficients.hpp"
#include "sph/plot.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"
#include "sph/snapshot_writer.hpp"

namespace {

namespace fs = std::filesystem;
using nlohmann::json;
using sph::bench::Table;

struct SeedCase {
  std::string key, file;
  std::vector<double> picture_times;  // the paper's vorticity figures
  std::optional<double> pressure_time;
  double vorticity_range = 20.0;  // in U/L
  double x0, x1, y0, y1;          // the pictures' window, in L
  double developed_from;          // the start-up's end, in L/U: the wake's means start after it
};

const SeedCase kNaca{
    "naca", "cases/naca0010_re10000.json", {7.488, 15.64, 24.46}, 7.488, 20.0, -1.5, 8.0, -3.0, 2.0,
    2.5};
const SeedCase kCylinder{"cylinder",
                         "cases/cylinder_re9500.json",
                         {1.969, 9.938, 18.0},
                         std::nullopt,
                         20.0,
                         -1.5,
                         8.0,
                         -2.5,
                         2.5,
                         5.0};

// A CSV file with a header row, as columns of numbers; a cell that is not a number (a body's
// name) reads as NaN.
std::map<std::string, std::vector<double>> read_columns(const fs::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::string line;
  std::getline(in, line);
  std::vector<std::string> names;
  for (std::stringstream ss(line); std::getline(ss, line, ',');) names.push_back(line);
  std::map<std::string, std::vector<double>> cols;
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string cell;
    for (std::size_t k = 0; k < names.size() && std::getline(ss, cell, ','); ++k) {
      char* end = nullptr;
      const double v = std::strtod(cell.c_str(), &end);
      cols[names[k]].push_back(end != cell.c_str() ? v : std::nan(""));
    }
  }
  return cols;
}

std::vector<double> column(const std::map<std::string, std::vector<double>>& cols,
                           const std::string& name, const fs::path& path) {
  const auto it = cols.find(name);
  if (it == cols.end()) throw std::runtime_error(path.string() + " has no column " + name);
  return it->second;
}

// The snapshots of a run folder (its snapshots/*.h5), by time, each time from its own file.
std::vector<std::pair<double, fs::path>> snapshots_of(const fs::path& run) {
  std::vector<std::pair<double, fs::path>> out;
  const fs::path dir = run / "snapshots";
  if (!fs::is_directory(dir)) return out;
  for (const auto& entry : fs::directory_iterator(dir)) {
    if (entry.path().extension() != ".h5") continue;
    out.emplace_back(sph::read_snapshot_time(entry.path()), entry.path());
  }
  std::sort(out.begin(), out.end());
  return out;
}

// The snapshot written at time t (a listed snapshot time), if the run reached it.
std::optional<fs::path> snapshot_at(const fs::path& run, double t) {
  for (const auto& [ts, path] : snapshots_of(run)) {
    if (std::abs(ts - t) < 1e-9 * std::max(1.0, t)) return path;
  }
  return std::nullopt;
}

// A picture of one field of a snapshot's fluid particles, each dot its level's Δx / 2 wide.
sph::bench::ParticlePicture picture(const fs::path& snapshot, const json& doc, const SeedCase& sc,
                                    const std::string& field, double range, double scale,
                                    const std::string& title) {
  const sph::SnapshotData s = sph::read_snapshot(snapshot);
  const double dx = doc["dx"].get<double>();
  sph::bench::ParticlePicture p;
  p.title = fmt::format("{}, t = {:.4g}", title, s.t);
  sph::bench::add_fluid(p, s, field, scale, dx);  // the body shows as a hole
  p.value_range = range;
  p.x0 = sc.x0;
  p.x1 = sc.x1;
  p.y0 = sc.y0;
  p.y1 = sc.y1;
  return p;
}

class Progress final : public sph::Observer {
 public:
  explicit Progress(std::string name) : name_(std::move(name)) {}
  void on_progress(const sph::Progress& p) override {
    if (p.wall_s - last_ < 60 && p.t < p.end_time) return;
    last_ = p.wall_s;
    fmt::print(stderr, "{}: t = {:.4g} / {:.4g}, step {}, wall {:.0f} s, ETA {:.0f} s\n", name_,
               p.t, p.end_time, p.step, p.wall_s, p.eta_s);
  }

 private:
  std::string name_;
  double last_ = -1e9;
};

// Runs the case into `dir`, with snapshots at the paper's times it reaches and a checkpoint every
// 10 minutes of wall time (restart it with sph-run --restart DIR/checkpoint.h5).
void run_case(json doc, const SeedCase& sc, const fs::path& dir, int threads) {
  std::vector<double> times;
  for (double t : sc.picture_times) {
    if (t <= doc["end_time"].get<double>()) times.push_back(t);
  }
  doc["output"]["snapshot_times"] = times;
  fs::remove_all(dir);
  sph::RunOptions o;
  o.out_dir = dir;
  o.threads = threads;
  o.checkpoint_every_wall_s = 600;
  sph::Simulation sim = sph::assemble(sph::make_scene(sph::Case::from_json(doc)), o);
  Progress progress(dir.filename().string());
  sph::RunControl control;
  sim.run(progress, control);
}

struct History {
  std::vector<double> t, cd, cl;
};

History coefficients_of(const fs::path& run) {
  const fs::path path = run / "coefficients.csv";
  const auto cols = read_columns(path);
  return {column(cols, "t", path), column(cols, "cd", path), column(cols, "cl", path)};
}

// Fewer periods than this after the start-up give no developed-wake figures: two up-crossings of
// the start-up's lift are no shedding frequency.
constexpr int kMinPeriods = 3;

// The shedding after the start-up (t U/L >= developed_from), analysed as sph-run's summary
// analyses the whole run, with the C_L smoothing its summary states; nullopt while fewer than
// kMinPeriods periods have come.
std::optional<sph::CoefficientAnalysis> developed_wake(const History& h, const SeedCase& sc,
                                                       double length, double velocity,
                                                       double cl_smoothing) {
  History d;
  for (std::size_t k = 0; k < h.t.size(); ++k) {
    if (h.t[k] * velocity / length < sc.developed_from) continue;
    d.t.push_back(h.t[k]);
    d.cd.push_back(h.cd[k]);
    d.cl.push_back(h.cl[k]);
  }
  sph::CoefficientAnalysisParams prm;
  prm.length = length;
  prm.velocity = velocity;
  prm.smoothing = cl_smoothing;
  const sph::CoefficientAnalysis a = sph::analyse_coefficients(d.t, d.cd, d.cl, prm);
  if (!a.periodic || a.periods < kMinPeriods) return std::nullopt;
  return a;
}

// Linear interpolation of (x, y) at x0, or NaN outside the data.
double interpolate(const std::vector<double>& x, const std::vector<double>& y, double x0) {
  const auto it = std::lower_bound(x.begin(), x.end(), x0);
  if (it == x.end() || (it == x.begin() && *it > x0)) return std::nan("");
  const auto k = static_cast<std::size_t>(it - x.begin());
  if (k == 0 || x[k] == x0) return y[k];
  const double s = (x0 - x[k - 1]) / (x[k] - x[k - 1]);
  return y[k - 1] + s * (y[k] - y[k - 1]);
}

// The largest value of y for x in [a, b], and where.
std::pair<double, double> peak(const std::vector<double>& x, const std::vector<double>& y, double a,
                               double b) {
  std::pair<double, double> best{std::nan(""), -1e300};
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (x[k] >= a && x[k] <= b && y[k] > best.second) best = {x[k], y[k]};
  }
  return best;
}

// The time the start-up's sound, sent out by the impulsive start at the body, takes to come back
// from the nearest reflecting side (a lateral wall or the inlet without a sponge layer; the
// outlet lets it out), in R/U; infinity when every such side is lined.
double echo_time(const json& doc, double c0) {
  const auto& b = doc["bodies"][0];
  const double r = b["radius"].get<double>();
  const double x = b["centre"][0].get<double>(), y = b["centre"][1].get<double>();
  // The sides a sponge lines, as the solver reads them (its default included).
  const sph::Case c = sph::Case::from_json(doc);
  const auto distance = [&](int axis, bool high, double d) {
    if (!c.sponge) return d;
    for (const sph::WallSpec& s : c.sponge->sides) {
      if (s.axis == axis && s.high == high) return std::numeric_limits<double>::infinity();
    }
    return d;
  };
  const double nearest =
      std::min({distance(1, true, c.domain.max[1] - y), distance(1, false, y - c.domain.min[1]),
                distance(0, false, x - c.domain.min[0])}) -
      r;
  const double u = doc["reference"]["velocity"].get<double>();
  return 2.0 * nearest / c0 * u / r;
}

// C_D for t U/R <= 6 against Koumoutsakos & Leonard (1995), Re = 9500: the differences at their
// points over windows, and both curves' highest drag.
void early_drag(const History& h, double radius, double t_echo, const fs::path& out) {
  const fs::path ref_path = "reference/cylinder_re9500_kl95.csv";
  const auto ref = read_columns(ref_path);
  const auto tr = column(ref, "t_U_over_R", ref_path), cd_ref = column(ref, "cd", ref_path);
  std::vector<double> t_r, cd;
  for (std::size_t k = 0; k < h.t.size(); ++k) {
    if (h.t[k] / radius > 6.0) break;
    t_r.push_back(h.t[k] / radius);
    cd.push_back(h.cd[k]);
  }
  Table table({"t_U_over_R", "cd_kl95", "cd_sph", "difference"});
  std::vector<double> at(tr.size());
  for (std::size_t k = 0; k < tr.size(); ++k) {
    at[k] = interpolate(t_r, cd, tr[k]);
    table.add_row({Table::number(tr[k]), Table::number(cd_ref[k]), Table::number(at[k]),
                   Table::number(at[k] - cd_ref[k])});
  }
  table.write_csv(out / "cylinder_re9500_early_drag.csv");
  // Windows: all of it after the impulsive start (before t U/R = 0.5 the weakly compressible
  // fluid's start-up pulse, not the boundary layer, sets the force); from t U/R = 1 until the
  // start-up's sound comes back from the nearest wall or the inlet; and the rest.
  Table summary({"window_t_U_R", "points", "rms_difference", "largest_difference"});
  const auto window = [&](double a, double b) {
    double sum2 = 0, worst = 0;
    int n = 0;
    for (std::size_t k = 0; k < tr.size(); ++k) {
      if (!std::isfinite(at[k]) || tr[k] < a || tr[k] > b) continue;
      sum2 += (at[k] - cd_ref[k]) * (at[k] - cd_ref[k]);
      worst = std::max(worst, std::abs(at[k] - cd_ref[k]));
      ++n;
    }
    summary.add_row({fmt::format("[{:.3g}, {:.3g}]", a, b), std::to_string(n),
                     Table::number(n ? std::sqrt(sum2 / n) : std::nan("")),
                     Table::number(n ? worst : std::nan(""))});
  };
  window(0.5, 4.9);
  window(1.0, std::min(t_echo, 4.9));
  if (t_echo < 4.9) window(t_echo, 4.9);
  summary.print(std::isfinite(t_echo)
                    ? fmt::format("Impulsively started cylinder, Re = 9500: C_D against "
                                  "Koumoutsakos & Leonard 1995 at their points (the start-up "
                                  "sound is back from the nearest wall or the inlet at t U/R = "
                                  "{:.3g})",
                                  t_echo)
                    : std::string("Impulsively started cylinder, Re = 9500: C_D against "
                                  "Koumoutsakos & Leonard 1995 at their points (sponge layers "
                                  "line the walls and the inlet)"));
  summary.write_csv(out / "cylinder_re9500_early_drag_summary.csv");
  const auto [t_ref_peak, ref_peak] = peak(tr, cd_ref, 2.5, 4.9);
  const auto [t_sph_peak, sph_peak] = peak(t_r, cd, 2.5, 4.9);
  fmt::print("highest C_D for 2.5 <= t U/R <= 4.9: K&L {:.3g} at {:.3g}, SPH {:.3g} at {:.3g}\n",
             ref_peak, t_ref_peak, sph_peak, t_sph_peak);
  // Drawn from t U/R = 0.5: before, the start-up's pressure pulse (C_D in the tens) would set
  // the scale (it is in the CSV).
  std::vector<double> t_late, cd_late;
  for (std::size_t k = 0; k < t_r.size(); ++k) {
    if (t_r[k] < 0.5) continue;
    t_late.push_back(t_r[k]);
    cd_late.push_back(cd[k]);
  }
  sph::Figure fig{"Impulsively started cylinder, Re = 9500: early drag (SPH from t U/R = 0.5)",
                  "t U/R",
                  "C_D",
                  {}};
  fig.series.push_back({"delta+-SPH", t_late, cd_late, false, std::array{0.1, 0.3, 0.8}});
  fig.series.push_back(
      {"Koumoutsakos & Leonard 1995", tr, cd_ref, true, std::array{0.0, 0.0, 0.0}});
  sph::write_plot(fig, out / "cylinder_re9500_early_drag.png", 900, 560);
}

// The worst of the diagnostics over the whole run.
struct RunExtremes {
  double max_disorder = 0, min_spacing = 1e300, max_void = 0, lost = 0;
};

RunExtremes extremes_of(const fs::path& run) {
  const fs::path path = run / "diagnostics.csv";
  const auto cols = read_columns(path);
  RunExtremes e;
  for (double v : column(cols, "disorder", path)) e.max_disorder = std::max(e.max_disorder, v);
  for (double v : column(cols, "min_spacing", path)) e.min_spacing = std::min(e.min_spacing, v);
  for (double v : column(cols, "void_fraction", path)) e.max_void = std::max(e.max_void, v);
  for (double v : column(cols, "lost_particles", path)) e.lost = std::max(e.lost, v);
  return e;
}

void report(const fs::path& run, const json& doc, const SeedCase& sc, const fs::path& out) {
  const std::string name = doc["name"].get<std::string>();
  const json summary = json::parse(std::ifstream(run / "summary.json"));
  const History h = coefficients_of(run);
  {
    Table table({"t", "cd", "cl"});
    for (std::size_t k = 0; k < h.t.size(); ++k)
      table.add_row({Table::number(h.t[k]), Table::number(h.cd[k]), Table::number(h.cl[k])});
    table.write_csv(out / (name + "_coefficients.csv"));
    sph::Figure fig{fmt::format("{}: force coefficients", name), "t U/L", "C_D, C_L", {}};
    fig.series.push_back({"C_D", h.t, h.cd, false, std::array{0.8, 0.1, 0.1}});
    fig.series.push_back({"C_L", h.t, h.cl, false, std::array{0.1, 0.3, 0.8}});
    sph::write_plot(fig, out / (name + "_coefficients.png"), 1000, 520);
  }
  const RunExtremes e = extremes_of(run);
  const double length = doc["reference"]["length"].get<double>();
  const double u = doc["reference"]["velocity"].get<double>();
  const auto wake =
      developed_wake(h, sc, length, u, summary.at("coefficients").at("cl_smoothing").get<double>());
  std::string by_level;
  for (const auto& n : summary["particles_by_level"]) {
    by_level += (by_level.empty() ? "" : "/") + std::to_string(n.get<long>());
  }
  const double dx = doc["dx"].get<double>();
  const int finest = static_cast<int>(summary["particles_by_level"].size()) - 1;
  Table table({"case", "t_end", "L_over_dx_body", "particles_by_level", "particles",
               "uniform_equivalent", "saving", "steps", "wall_s", "particle_steps_per_s", "cd_mean",
               "cl_mean", "strouhal", "periods", "window_start", "max_disorder", "min_spacing_dx",
               "max_void_fraction", "lost_particles"});
  const auto num = [&](const json& v) { return v.is_number() ? Table::number(v) : "-"; };
  // "-" until the wake has shed kMinPeriods periods after the start-up.
  const auto of_wake = [&](double sph::CoefficientAnalysis::*field) {
    return wake ? Table::number((*wake).*field) : std::string("-");
  };
  table.add_row(
      {name, num(summary["t"]), Table::number(length / (dx / std::exp2(finest))), by_level,
       num(summary["particles"]), num(summary["uniform_equivalent_particles"]),
       num(summary["refinement"]["saving"]), num(summary["steps"]), num(summary["wall_s"]),
       num(summary["particle_steps_per_s"]), of_wake(&sph::CoefficientAnalysis::cd_mean),
       of_wake(&sph::CoefficientAnalysis::cl_mean), of_wake(&sph::CoefficientAnalysis::strouhal),
       wake ? std::to_string(wake->periods) : std::string("-"),
       of_wake(&sph::CoefficientAnalysis::window_start), Table::number(e.max_disorder),
       Table::number(e.min_spacing), Table::number(e.max_void), Table::number(e.lost)});
  table.print(fmt::format("{}: cost, coefficients over the developed wake, stability", name));
  table.write_csv(out / (name + "_cost.csv"));
  for (double t : sc.picture_times) {
    const auto snap = snapshot_at(run, t);
    if (!snap) continue;
    sph::bench::write_png(picture(*snap, doc, sc, "vorticity", sc.vorticity_range, length / u,
                                  fmt::format("{}, vorticity in [-{:g}, {:g}] U/L", name,
                                              sc.vorticity_range, sc.vorticity_range)),
                          out / fmt::format("{}_vorticity_t{:g}.png", name, t), 1400);
  }
  if (sc.pressure_time) {
    if (const auto snap = snapshot_at(run, *sc.pressure_time)) {
      const double rho0 = doc["fluid"]["rho0"].get<double>();
      sph::bench::write_png(picture(*snap, doc, sc, "p", 2.0, 2.0 / (rho0 * u * u),
                                    fmt::format("{}, pressure coefficient in [-2, 2]", name)),
                            out / fmt::format("{}_pressure_t{:g}.png", name, *sc.pressure_time),
                            1400);
    }
  }
  if (sc.key == "cylinder") {
    early_drag(h, 0.5 * length, echo_time(doc, summary["c0"].get<double>()), out);
  }
}

// TIC on against off: the void fraction over time and the vorticity pictures one above the other.
void tic_report(const fs::path& on, const fs::path& off, const json& doc, const SeedCase& sc,
                const fs::path& out) {
  const fs::path pon = on / "diagnostics.csv", poff = off / "diagnostics.csv";
  const auto a = read_columns(pon), b = read_columns(poff);
  const auto ta = column(a, "t", pon), va = column(a, "void_fraction", pon);
  const auto tb = column(b, "t", poff), vb = column(b, "void_fraction", poff);
  Table history({"t", "void_fraction_tic_on", "void_fraction_tic_off"});
  for (std::size_t k = 0; k < std::min(ta.size(), tb.size()); ++k)
    history.add_row({Table::number(ta[k]), Table::number(va[k]), Table::number(vb[k])});
  history.write_csv(out / "naca_tic_void_fraction.csv");
  sph::Figure fig{"NACA0010, Re = 10 000, alpha = 30 deg: voids", "t U/c", "void fraction", {}};
  fig.series.push_back({"TIC on", ta, va, false, std::array{0.1, 0.3, 0.8}});
  fig.series.push_back({"TIC off", tb, vb, false, std::array{0.8, 0.1, 0.1}});
  sph::write_plot(fig, out / "naca_tic_void_fraction.png", 900, 560);
  Table table({"tic", "max_void_fraction", "final_void_fraction"});
  for (const auto& [label, v] : {std::pair{"on", va}, std::pair{"off", vb}}) {
    table.add_row(
        {label, Table::number(*std::max_element(v.begin(), v.end())), Table::number(v.back())});
  }
  table.print("NACA0010 at the shipped resolution: void fraction with TIC on and off");
  table.write_csv(out / "naca_tic.csv");
  const double u = doc["reference"]["velocity"].get<double>();
  const double length = doc["reference"]["length"].get<double>();
  for (double t : sc.picture_times) {
    const auto sa = snapshot_at(on, t), sb = snapshot_at(off, t);
    if (!sa || !sb) continue;
    const auto title = [&](const char* tic) {
      return fmt::format("TIC {}, vorticity in [-{:g}, {:g}] U/c", tic, sc.vorticity_range,
                         sc.vorticity_range);
    };
    sph::bench::write_png(
        std::vector{
            picture(*sa, doc, sc, "vorticity", sc.vorticity_range, length / u, title("on")),
            picture(*sb, doc, sc, "vorticity", sc.vorticity_range, length / u, title("off"))},
        out / fmt::format("naca_tic_vorticity_t{:g}.png", t), 1400);
  }
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"The seed's NACA0010 (Re = 10 000) and cylinder (Re = 9500) on the seed's domain"};
  std::string which, out = "runs/bench_seed", run_dir, run_off_dir;
  std::vector<std::string> sets;
  int threads = 2;
  double end_time = 0.0;
  bool tic_compare = false;
  app.add_option("--case", which, "naca or cylinder")
      ->required()
      ->check(CLI::IsMember({"naca", "cylinder"}));
  app.add_option("--run", run_dir, "Read this run folder (written by sph-run) instead of running");
  app.add_flag("--tic-compare", tic_compare, "NACA: TIC on against off");
  app.add_option("--run-tic-off", run_off_dir, "With --run --tic-compare: the TIC-off run folder");
  app.add_option("--out", out, "Folder for the tables, plots and pictures (and the runs)");
  app.add_option("--threads", threads, "OpenMP threads");
  app.add_option("--end-time", end_time, "Run to this time instead of the case's");
  app.add_option("--set", sets, "KEY=VALUE overrides of the case");
  CLI11_PARSE(app, argc, argv);
  const SeedCase& sc = which == "naca" ? kNaca : kCylinder;
  try {
    if (tic_compare && sc.key != "naca")
      throw std::runtime_error("--tic-compare is for --case naca");
    if (!run_dir.empty() && tic_compare && run_off_dir.empty()) {
      throw std::runtime_error("--run with --tic-compare needs --run-tic-off too");
    }
    json doc = sph::bench::read_case(sc.file, sets);
    if (end_time > 0) doc["end_time"] = end_time;
    fs::create_directories(out);
    const std::string name = doc["name"].get<std::string>();
    fs::path on = run_dir, off = run_off_dir;
    if (run_dir.empty()) {
      on = fs::path(out) / name;
      run_case(doc, sc, on, threads);
      if (tic_compare) {
        json no_tic = doc;
        no_tic["scheme"]["tic"] = false;
        off = fs::path(out) / (name + "_tic_off");
        run_case(no_tic, sc, off, threads);
      }
    } else {
      // The run's own case (what it ran, with its --set values), from its summary.
      std::ifstream in(on / "summary.json");
      if (!in) throw std::runtime_error("no summary.json in " + on.string());
      doc = json::parse(in).at("case");
    }
    report(on, doc, sc, out);
    if (tic_compare) tic_report(on, off, doc, sc, out);
    fmt::print("wrote the tables, plots and pictures into {}\n", out);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 1;
  }
}
