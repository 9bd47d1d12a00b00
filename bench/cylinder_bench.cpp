// Cylinder benchmark (issue 4): flow past a circular cylinder at Re = 100 from
// cases/cylinder_re100.json at three resolutions (D/Δx = 10, 12.5, 16 by default; --resolutions),
// speed against error: particles, wall time, mean C_D, C_L amplitude and St of each run and their
// errors against the mean of the references (reference/cylinder.md: C_D 1.356, C_L
// amplitude 0.297, St 0.167, the means of Braza, Liu, Calhoun, Russell & Wang). Not a test: it
// prints a table, writes DIR/cylinder_re100.csv and a plot of C_D and C_L against time with the
// references' band (DIR/cylinder_re100.png). About 40 min on two idle cores at the default
// resolutions (measured: 6, 12 and about 24 min at D/dx = 10, 12.5 and 16; the README's table).
// Run from the project root: bench-cylinder [--out DIR] [--threads N] [--resolutions a b c]
//   [--end-time T].
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <cmath>

#include "bench_case.hpp"
#include "bench_table.hpp"
#include "sph/case.hpp"
#include "sph/json_paths.hpp"
#include "sph/plot.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace {

using nlohmann::json;

struct Options {
  std::filesystem::path out = "runs/bench";  // ignored by git
  int threads = 2;
  std::vector<double> resolutions = {10.0, 12.5, 16.0};
  double end_time = 0.0;  // 0: the case's
};

// The references' means (cylinder.md, Re = 100) and their band, widened by about 5 % (the
// acceptance band of issue 4).
constexpr double kCdRef = 1.356, kClRef = 0.297, kStRef = 0.167;
constexpr double kCdLo = 1.28, kCdHi = 1.45, kClLo = 0.22, kClHi = 0.40;

struct Run {
  double resolution = 0.0;
  std::vector<double> t, cd, cl;
  json summary;
};

class Recorder final : public sph::Observer {
 public:
  explicit Recorder(Run& run) : run_(run) {}
  void on_sample(const sph::Sample& s) override {
    if (s.bodies.empty()) return;
    run_.t.push_back(s.t);
    run_.cd.push_back(s.bodies[0].cd);
    run_.cl.push_back(s.bodies[0].cl);
  }

 private:
  Run& run_;
};

Run run(json j, double resolution, const Options& o) {
  const double d = 2.0 * j["bodies"][0]["radius"].get<double>();
  sph::apply_override(j, fmt::format("dx={}", d / resolution));
  if (o.end_time > 0) sph::apply_override(j, fmt::format("end_time={}", o.end_time));
  sph::RunOptions options;
  options.threads = o.threads;
  sph::Simulation sim = sph::assemble(sph::make_scene(sph::Case::from_json(j)), options);
  fmt::print(stderr, "  D/dx = {}: {} particles ({} ghosts), end time {} ...\n", resolution,
             sim.rows(), sim.particles().size() - sim.rows(), sim.scene().input.end_time);
  Run r;
  r.resolution = resolution;
  Recorder recorder(r);
  sph::RunControl control;
  sim.run(recorder, control);
  r.summary = sim.summary();
  fmt::print(stderr, "  ... {:.0f} s wall, {} steps\n", r.summary["wall_s"].get<double>(),
             r.summary["steps"].get<long>());
  return r;
}

double number_or_nan(const json& j, const char* key) {
  return j.contains(key) && j[key].is_number() ? j[key].get<double>() : std::nan("");
}

std::string percent(double v, double ref) {
  return std::isfinite(v) ? fmt::format("{:+.1f}%", 100.0 * (v - ref) / ref) : "-";
}

}  // namespace

int main(int argc, char** argv) {
  Options o;
  CLI::App app{"Cylinder at Re = 100: C_D, C_L amplitude and St against resolution and time"};
  app.add_option("--out", o.out, "Folder for the CSV file and the plot");
  app.add_option("--threads", o.threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_option("--resolutions", o.resolutions, "D/dx of the runs")->expected(1, 6);
  app.add_option("--end-time", o.end_time, "End time of each run (default: the case's)");
  CLI11_PARSE(app, argc, argv);
  try {
    const json base = sph::bench::read_case("cases/cylinder_re100.json");
    std::vector<Run> runs;
    for (double n : o.resolutions) runs.push_back(run(base, n, o));

    sph::bench::Table table({"D/dx", "particles", "steps", "wall_s", "particle_steps_per_s",
                             "cd_mean", "cd_err", "cl_amplitude", "cl_err", "strouhal", "st_err",
                             "periods"});
    using sph::bench::Table;
    for (const Run& r : runs) {
      const json& c = r.summary["coefficients"];
      const double cd = number_or_nan(c, "cd_mean"), cl = number_or_nan(c, "cl_amplitude"),
                   st = number_or_nan(c, "strouhal");
      table.add_row(
          {Table::number(r.resolution), Table::number(r.summary["particles"].get<double>()),
           Table::number(r.summary["steps"].get<double>()),
           Table::number(r.summary["wall_s"].get<double>()),
           Table::number(r.summary["particle_steps_per_s"].get<double>()), Table::number(cd),
           percent(cd, kCdRef), Table::number(cl), percent(cl, kClRef), Table::number(st),
           percent(st, kStRef), Table::number(c["window"].value("periods", 0))});
    }
    table.print(fmt::format(
        "Cylinder, Re = 100, {} threads: errors against the references' means (C_D {}, C_L "
        "amplitude {}, St {}); the case's domain and blockage: see its description",
        o.threads, kCdRef, kClRef, kStRef));
    std::filesystem::create_directories(o.out);
    table.write_csv(o.out / "cylinder_re100.csv");

    sph::Figure plot{"Cylinder, Re = 100: C_D (upper) and C_L (lower), references' band",
                     "t U / D",
                     "C_D, C_L",
                     {}};
    const std::array<std::array<double, 3>, 4> colours = {
        {{0.85, 0.4, 0.1}, {0.1, 0.5, 0.2}, {0.1, 0.3, 0.8}, {0.5, 0.1, 0.6}}};
    double t_end = 0.0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto& c = colours[k % colours.size()];
      sph::PlotSeries cd{fmt::format("C_D, D/dx = {}", runs[k].resolution), runs[k].t, runs[k].cd,
                         false, c};
      sph::PlotSeries cl{fmt::format("C_L, D/dx = {}", runs[k].resolution), runs[k].t, runs[k].cl,
                         false, c};
      plot.series.push_back(std::move(cd));
      plot.series.push_back(std::move(cl));
      if (!runs[k].t.empty()) t_end = std::max(t_end, runs[k].t.back());
    }
    // The band as horizontal lines: C_D in [1.28, 1.45], C_L peaks at ±[0.22, 0.40].
    for (double v : {kCdLo, kCdHi, kClLo, kClHi, -kClLo, -kClHi}) {
      plot.series.push_back({v == kCdLo ? "reference band (widened 5 %)" : "",
                             {0.0, t_end},
                             {v, v},
                             false,
                             std::array{0.3, 0.3, 0.3}});
    }
    sph::write_plot(plot, o.out / "cylinder_re100.png", 900, 560);
    fmt::print("wrote {} and {}\n", (o.out / "cylinder_re100.csv").string(),
               (o.out / "cylinder_re100.png").string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench-cylinder: {}\n", e.what());
    return 1;
  }
  return 0;
}
