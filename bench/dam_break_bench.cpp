// Dam-break benchmarks for the free-surface and wall models (issue 3). Not tests: they print
// tables, write CSV and PNG plots into --out, and take minutes.
//   convergence  cases/dam_break.json at a/Δx = 25, 50, 100 to T = t √(2g/a) = 3.5: the surge
//                front Z = x/a against Martin & Moyce (1952) and between resolutions;
//   timing       the same case at Δx = 0.01 m (20 000 fluid particles) to t = 0.5 s on
//                --threads threads (2 by default): wall time and the front at t = 0.1 ... 0.5 s;
//   buchner      cases/dam_break_buchner.json: the pressure on the right wall at sensor P1
//                (y = 0.1555 m) against Buchner's experiment (reference/buchner_2002_p1.csv)
//                and at y = 0.2 H, p/(ρ g H) against t √(g/H): arrival, impact peak, plateau.
// Run from the project root: bench-dam-break [convergence|timing|buchner|all] [--out DIR].
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>
#include <fstream>
#include <iostream>
#include <map>
#include <numeric>
#include <sstream>

#include "bench_case.hpp"
#include "bench_table.hpp"
#include "sph/case.hpp"
#include "sph/csv_file.hpp"
#include "sph/plot.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace {

using nlohmann::json;

struct Options {
  std::string what = "all";
  std::filesystem::path out = "runs/bench";  // ignored by git
  std::filesystem::path reference = "reference/martin_moyce_1952.csv";
  int threads = 2;
  std::vector<int> resolutions = {25, 50, 100};
};

// The samples of one run: the probes by name over time, and the summary.
struct Run {
  std::vector<double> t;
  std::map<std::string, std::vector<double>> probes;
  json summary;
};

class Recorder final : public sph::Observer {
 public:
  explicit Recorder(Run& run) : run_(run) {}
  void on_sample(const sph::Sample& s) override {
    run_.t.push_back(s.t);
    for (const auto& [name, v] : s.probes) run_.probes[name].push_back(v);
  }

 private:
  Run& run_;
};

using sph::bench::read_case;

Run run(const json& j, int threads) {
  sph::RunOptions options;
  options.threads = threads;
  sph::Simulation sim = sph::assemble(sph::make_scene(sph::Case::from_json(j)), options);
  fmt::print(stderr, "  {}: {} fluid particles, {} ghosts, dx = {}, end time {} s ...\n",
             j["name"].get<std::string>(), sim.rows(), sim.particles().size() - sim.rows(),
             sim.scene().dx, sim.scene().input.end_time);
  Run r;
  Recorder recorder(r);
  sph::RunControl control;
  sim.run(recorder, control);
  r.summary = sim.summary();
  const json& d = r.summary["diagnostics"];
  fmt::print(stderr,
             "  ... {:.1f} s wall, {} steps; lost particles {}, sent back out of a wall {}\n",
             r.summary["wall_s"].get<double>(), r.summary["steps"].get<long>(),
             d.value("lost_particles", 0L), d.value("wall_reflections", 0L));
  return r;
}

// Linear interpolation of y(x) at x (x increasing); NaN outside.
double at(const std::vector<double>& x, const std::vector<double>& y, double v) {
  for (std::size_t k = 1; k < x.size(); ++k) {
    if (x[k] >= v) return y[k - 1] + (y[k] - y[k - 1]) * (v - x[k - 1]) / (x[k] - x[k - 1]);
  }
  return std::nan("");
}

std::vector<std::pair<double, double>> read_reference(const std::filesystem::path& path) {
  std::ifstream in(path);
  if (!in) throw std::runtime_error("cannot open " + path.string());
  std::vector<std::pair<double, double>> out;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'T') continue;
    std::istringstream s(line);
    double T, Z;
    char comma;
    if (s >> T >> comma >> Z) out.emplace_back(T, Z);
  }
  return out;
}

std::string module_times(const json& summary) {
  std::vector<std::pair<double, std::string>> m;
  for (const auto& [name, v] : summary["modules"].items()) m.emplace_back(v.get<double>(), name);
  std::sort(m.rbegin(), m.rend());
  std::string s;
  for (const auto& [v, name] : m) s += fmt::format("{} {:.1f} s, ", name, v);
  return s.substr(0, s.size() - 2);
}

void convergence(const Options& o) {
  const json base = read_case("cases/dam_break.json", {});
  const double a = base["column"]["width"].get<double>();
  const double g = std::abs(base["gravity"][1].get<double>());
  const double tscale = std::sqrt(2.0 * g / a);  // T = t * tscale
  const auto ref = read_reference(o.reference);
  const double t_end = 3.5 / tscale;
  fmt::print("\nDam break: surge front Z = x/a against T = t sqrt(2g/a), a = {} m, to T = 3.5\n",
             a);
  std::vector<Run> runs;
  for (int n : o.resolutions) {
    runs.push_back(run(read_case("cases/dam_break.json",
                                 {fmt::format("dx={}", a / n), fmt::format("end_time={}", t_end),
                                  "output.every=0.005"}),
                       o.threads));
  }
  std::vector<std::string> header = {"T", "Z_martin_moyce"};
  fmt::print("{:>7} {:>8}", "T", "M&M");
  for (int n : o.resolutions) {
    fmt::print(" {:>11}", fmt::format("a/dx={}", n));
    header.push_back(fmt::format("Z_a_over_dx_{}", n));
  }
  fmt::print("\n");
  std::filesystem::create_directories(o.out);
  sph::CsvFile csv(o.out / "dam_break_convergence.csv", header);
  std::vector<double> err(runs.size(), 0.0);
  double change_sum = 0.0, change_max = 0.0;
  int m = 0;
  for (const auto& [T, Z] : ref) {
    if (T > 3.5) continue;
    std::vector<double> row = {T, Z};
    fmt::print("{:7.3f} {:8.3f}", T, Z);
    for (std::size_t k = 0; k < runs.size(); ++k) {
      std::vector<double> TT;
      for (double t : runs[k].t) TT.push_back(t * tscale);
      std::vector<double> ZZ;
      for (double x : runs[k].probes.at("front")) ZZ.push_back(x / a);
      const double z = at(TT, ZZ, T);
      row.push_back(z);
      err[k] += std::abs(z - Z) / Z;
      fmt::print(" {:11.3f}", z);
    }
    const std::size_t f = runs.size() - 1;
    const double change = std::abs(row[2 + f] - row[1 + f]) / row[2 + f];
    change_sum += change;
    change_max = std::max(change_max, change);
    ++m;
    fmt::print("\n");
    csv.write_row(row);
  }
  fmt::print("{:>16}", "mean |dZ|/Z_MM");
  for (double e : err) fmt::print(" {:10.1f}%", 100.0 * e / m);
  fmt::print("\n{:>16}", "wall time");
  for (const auto& r : runs) fmt::print(" {:10.1f}s", r.summary["wall_s"].get<double>());
  fmt::print("\n{:>16}", "particles");
  for (const auto& r : runs) fmt::print(" {:11}", r.summary["particles"].get<long>());
  fmt::print(
      "\nfront change between the two finest (a/dx = {} and {}): mean {:.2f}%, max {:.2f}%\n",
      o.resolutions[o.resolutions.size() - 2], o.resolutions.back(), 100.0 * change_sum / m,
      100.0 * change_max);

  sph::Figure plot{
      "Dam break: surge front (Martin & Moyce 1952, n^2 = 2)", "T = t sqrt(2g/a)", "Z = x / a", {}};
  const std::array<std::array<double, 3>, 4> colours = {
      {{0.85, 0.4, 0.1}, {0.1, 0.5, 0.2}, {0.1, 0.3, 0.8}, {0.5, 0.1, 0.6}}};
  for (std::size_t k = 0; k < runs.size(); ++k) {
    sph::PlotSeries s{fmt::format("SPH, a/dx = {}", o.resolutions[k]),
                      {},
                      {},
                      false,
                      colours[k % colours.size()]};
    for (std::size_t q = 0; q < runs[k].t.size(); ++q) {
      s.x.push_back(runs[k].t[q] * tscale);
      s.y.push_back(runs[k].probes.at("front")[q] / a);
    }
    plot.series.push_back(std::move(s));
  }
  sph::PlotSeries mm{"Martin & Moyce 1952", {}, {}, true, std::array{0.0, 0.0, 0.0}};
  for (const auto& [T, Z] : ref) {
    if (T > 3.6) continue;
    mm.x.push_back(T);
    mm.y.push_back(Z);
  }
  plot.series.push_back(std::move(mm));
  sph::write_plot(plot, o.out / "dam_break_front.png", 900, 560);
  fmt::print("wrote {} and {}\n", (o.out / "dam_break_convergence.csv").string(),
             (o.out / "dam_break_front.png").string());
}

void timing(const Options& o) {
  const json base = read_case("cases/dam_break.json", {});
  const double a = base["column"]["width"].get<double>();
  fmt::print("\nDam break timed: dx = 0.01 m, to t = 0.5 s, {} threads\n", o.threads);
  const Run r =
      run(read_case("cases/dam_break.json",
                    {"dx=0.01", "end_time=0.5", "output.every=0.1", "output.snapshot_every=0.5"}),
          o.threads);
  fmt::print(
      "fluid particles {}, ghosts {}, steps {}, wall time {:.1f} s ({:.3g} particle-steps/s)\n",
      r.summary["particles"].get<long>(), r.summary["ghost_particles"].get<long>(),
      r.summary["steps"].get<long>(), r.summary["wall_s"].get<double>(),
      r.summary["particle_steps_per_s"].get<double>());
  fmt::print("module times: {}\n", module_times(r.summary));
  fmt::print("{:>6} {:>10} {:>8}\n", "t [s]", "front [m]", "Z = x/a");
  std::filesystem::create_directories(o.out);
  sph::CsvFile csv(o.out / "dam_break_timing.csv", {"t", "front", "wall_s"});
  for (std::size_t k = 0; k < r.t.size(); ++k) {
    if (r.t[k] <= 0) continue;
    const double x = r.probes.at("front")[k];
    fmt::print("{:6.2f} {:10.4f} {:8.3f}\n", r.t[k], x, x / a);
    csv.write_row({r.t[k], x, r.summary["wall_s"].get<double>()});
  }
}

// A wall-pressure history's figures (t √(g/H), p/(ρ g H)): when it first exceeds 0.05, its
// largest value of the first impact (before the plunging wave falls back, T < 4.5), and its
// mean over the quasi-static stretch T = 3.2 ... 5 (the time-weighted mean of the samples).
struct ImpactFigures {
  double arrival = std::nan(""), peak = std::nan(""), peak_time = std::nan(""), plateau = 0.0;
};

ImpactFigures impact_figures(const std::vector<double>& T, const std::vector<double>& P) {
  ImpactFigures f;
  double weight = 0.0;
  for (std::size_t k = 0; k < T.size(); ++k) {
    if (std::isnan(f.arrival) && P[k] > 0.05) f.arrival = T[k];
    if (T[k] < 4.5 && (std::isnan(f.peak) || P[k] > f.peak)) {
      f.peak = P[k];
      f.peak_time = T[k];
    }
    if (k > 0 && T[k] > 3.2 && T[k - 1] < 5.0) {
      const double dt = std::min(T[k], 5.0) - std::max(T[k - 1], 3.2);
      f.plateau += 0.5 * (P[k] + P[k - 1]) * dt;
      weight += dt;
    }
  }
  f.plateau /= weight;
  return f;
}

// The weakly-compressible impact rings at the acoustic period (the first particles to reach
// the wall swing between ±ρ c0 U); a running mean over Δ(t √(g/H)) = 0.1 shows the
// hydrodynamic pressure.
std::vector<double> running_mean(const std::vector<double>& T, const std::vector<double>& P) {
  // T increases: the window [T_k - 0.05, T_k + 0.05] is the samples [lo, hi), whose ends only
  // move forward, so the means cost O(N).
  std::vector<double> F(P.size(), 0.0);
  std::size_t lo = 0, hi = 0;
  double sum = 0.0;
  for (std::size_t k = 0; k < T.size(); ++k) {
    while (hi < T.size() && T[hi] - T[k] <= 0.05) sum += P[hi++];
    while (T[k] - T[lo] > 0.05) sum -= P[lo++];
    F[k] = sum / static_cast<double>(hi - lo);
  }
  return F;
}

void buchner(const Options& o) {
  const json base = read_case("cases/dam_break_buchner.json", {});
  const double H = base["column"]["height"].get<double>();
  const double g = std::abs(base["gravity"][1].get<double>());
  const double rho = base["fluid"]["rho0"].get<double>();
  fmt::print("\nBuchner dam break (H = {} m): pressure on the right wall\n", H);
  const Run r = run(base, o.threads);
  std::vector<double> T;
  for (double t : r.t) T.push_back(t * std::sqrt(g / H));
  const auto scaled = [&](const char* probe) {
    std::vector<double> P;
    for (double p : r.probes.at(probe)) P.push_back(p / (rho * g * H));
    return P;
  };
  const std::vector<double> P = scaled("p_wall"), P1 = scaled("p_p1");
  const std::vector<double> F = running_mean(T, P), F1 = running_mean(T, P1);
  // The experiment at sensor P1 (reference/buchner_2002_p1.csv).
  std::vector<double> Te, Pe;
  for (const auto& [t, p] : read_reference("reference/buchner_2002_p1.csv")) {
    Te.push_back(t);
    Pe.push_back(p);
  }
  std::filesystem::create_directories(o.out);
  sph::CsvFile csv(
      o.out / "buchner_wall_pressure.csv",
      {"t_sqrt_g_over_H", "p_over_rho_g_H", "running_mean", "p1_over_rho_g_H", "p1_running_mean"});
  for (std::size_t k = 0; k < T.size(); ++k) csv.write_row({T[k], P[k], F[k], P1[k], F1[k]});
  double y_p1 = std::nan("");
  for (const auto& probe : base["probes"]) {
    if (probe["name"] == "p_p1") y_p1 = probe["point"][1].get<double>();
  }
  sph::Figure plot{fmt::format("Dam break (Buchner 2002): pressure on the right wall at sensor P1 "
                               "(y = {:.2f} H)",
                               y_p1 / H),
                   "t sqrt(g/H)",
                   "p / (rho g H)",
                   {}};
  plot.series.push_back({"SPH, H/dx = " + fmt::format("{:.0f}", H / base["dx"].get<double>()), T,
                         P1, false, std::array{0.6, 0.7, 0.95}});
  plot.series.push_back({"running mean over 0.1", T, F1, false, std::array{0.8, 0.1, 0.1}});
  plot.series.push_back({"experiment (Buchner 2002)", Te, Pe, true, std::array{0.0, 0.0, 0.0}});
  sph::write_plot(plot, o.out / "buchner_wall_pressure.png", 900, 560);

  const ImpactFigures exp = impact_figures(Te, Pe);
  sph::bench::Table table(
      {"history", "arrival T", "peak p/(rho g H)", "at T", "mean over T 3.2-5"});
  const auto row = [&](const std::string& name, const ImpactFigures& f) {
    table.add_row({name, fmt::format("{:.3f}", f.arrival), fmt::format("{:.3f}", f.peak),
                   fmt::format("{:.3f}", f.peak_time), fmt::format("{:.3f}", f.plateau)});
  };
  row("experiment, P1 (Buchner 2002)", exp);
  row("SPH at P1, sampled", impact_figures(T, P1));
  row("SPH at P1, running mean 0.1", impact_figures(T, F1));
  row("SPH at y = 0.2 H, sampled", impact_figures(T, P));
  row("SPH at y = 0.2 H, running mean 0.1", impact_figures(T, F));
  table.print("Wall pressure at the impact, T = t sqrt(g/H)");
  const ImpactFigures sph1 = impact_figures(T, F1);
  fmt::print(
      "at P1: arrival {:+.3f}, peak {:+.1f} % at {:+.3f}, plateau {:+.1f} % against the "
      "experiment\n",
      sph1.arrival - exp.arrival, 100 * (sph1.peak / exp.peak - 1), sph1.peak_time - exp.peak_time,
      100 * (sph1.plateau / exp.plateau - 1));
  fmt::print("wall time {:.1f} s; sent back out of a wall {}; module times: {}\n",
             r.summary["wall_s"].get<double>(),
             r.summary["diagnostics"]["wall_reflections"].get<double>(), module_times(r.summary));
  fmt::print("wrote {} and {}\n", (o.out / "buchner_wall_pressure.csv").string(),
             (o.out / "buchner_wall_pressure.png").string());
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{
      "Dam-break benchmarks: convergence against Martin & Moyce, the timed run, the "
      "Buchner wall pressure. Run from the project root."};
  app.add_option("what", o.what, "convergence, timing, buchner or all")
      ->check(CLI::IsMember({"convergence", "timing", "buchner", "all"}));
  app.add_option("--out", o.out, "Folder for the CSV files and plots");
  app.add_option("--reference", o.reference, "Martin & Moyce's data (CSV)");
  app.add_option("--threads", o.threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_option("--resolutions", o.resolutions, "a/dx of the convergence runs")->expected(3, 6);
  CLI11_PARSE(app, argc, argv);
  try {
    if (o.what == "convergence" || o.what == "all") convergence(o);
    if (o.what == "timing" || o.what == "all") timing(o);
    if (o.what == "buchner" || o.what == "all") buchner(o);
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench-dam-break: {}\n", e.what());
    return 1;
  }
  return 0;
}
