// Cylinder benchmark (issues 4 and 12): flow past a circular cylinder at Re = 100.
//   Uniform (default): cases/cylinder_re100.json at three resolutions (D/Δx = 10, 12.5, 16 by
//   default; --resolutions). About 40 min on two idle cores (measured: 6, 12 and about 24 min at
//   D/dx = 10, 12.5 and 16; the README's table).
//   --apr: cases/cylinder_re100_apr.json (the large domain, blockage 2 %) with D/Δx at the body
//   20, 40 and 80 (--resolutions): the far field and the coarse levels stay, the finest body
//   band is dropped (20) or a band of half the width is added one level finer (80). The saving
//   against the uniform lattice at the finest Δx is in the table. About 80 min at 40 with one
//   Δt for all levels, 45 min multi-rate (the case's default).
//   --compare-stepping (with --apr): each resolution twice, one Δt for all levels and multi-rate
//   (scheme.multirate), with the multi-rate run's speed-up and its differences from the other.
// Speed against error: particles, wall time, mean C_D, C_L amplitude and St of each run and their
// errors against the mean of the references (reference/cylinder.md: C_D 1.356, C_L
// amplitude 0.297, St 0.167, the means of Braza, Liu, Calhoun, Russell & Wang). Not a test: it
// prints a table, writes DIR/cylinder_re100.csv (DIR/cylinder_re100_apr.csv) and a plot of C_D
// and C_L against time with the references' band (.png beside it).
// Run from the project root: bench-cylinder [--out DIR] [--threads N] [--apr]
//   [--compare-stepping] [--resolutions a b c] [--end-time T].
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <optional>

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
  std::vector<double> resolutions;  // D/dx (at the body with --apr)
  double end_time = 0.0;            // 0: the case's
  bool apr = false;
  bool compare_stepping = false;
};

// The references' means (cylinder.md, Re = 100) and their band, widened by about 5 % (the
// acceptance band of issue 4).
constexpr double kCdRef = 1.356, kClRef = 0.297, kStRef = 0.167;
constexpr double kCdLo = 1.28, kCdHi = 1.45, kClLo = 0.22, kClHi = 0.40;
constexpr double kAprCdLo = 1.31, kAprCdHi = 1.39, kAprClLo = 0.30, kAprClHi = 0.36;

struct Run {
  double resolution = 0.0;
  std::optional<bool> multirate;  // set by --compare-stepping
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

// The APR case with D/Δx = `resolution` at the body: its levels above the one that gives it are
// dropped, or body bands of half the finest band's width are added, one level each.
void set_body_resolution(json& j, double resolution) {
  const double d = 2.0 * j["bodies"][0]["radius"].get<double>();
  const double levels = std::log2(resolution * j["dx"].get<double>() / d);
  const int finest = static_cast<int>(std::lround(levels));
  if (finest < 1 || std::abs(levels - finest) > 1e-9) {
    throw std::runtime_error(
        fmt::format("--apr: D/dx = {} at the body is not D/dx_0 = {} times a power of two",
                    resolution, d / j["dx"].get<double>()));
  }
  json regions = json::array();
  int top = 0;
  double band = 0.0;
  for (const json& r : j["refinement"]) {
    if (r["level"].get<int>() > finest) continue;
    top = std::max(top, r["level"].get<int>());
    if (r.contains("body") && r["level"].get<int>() == top) band = r["distance"].get<double>();
    regions.push_back(r);
  }
  for (int k = top + 1; k <= finest; ++k) {
    if (band <= 0.0) throw std::runtime_error("--apr: the case's finest region is not a body band");
    band *= 0.5;
    regions.push_back({{"level", k}, {"body", j["bodies"][0]["name"]}, {"distance", band}});
  }
  j["refinement"] = regions;
}

Run run(json j, double resolution, const Options& o, std::optional<bool> multirate) {
  if (o.apr) {
    set_body_resolution(j, resolution);
  } else {
    const double d = 2.0 * j["bodies"][0]["radius"].get<double>();
    sph::apply_override(j, fmt::format("dx={}", d / resolution));
  }
  if (o.end_time > 0) sph::apply_override(j, fmt::format("end_time={}", o.end_time));
  if (multirate) {
    j["scheme"]["multirate"] = *multirate;
    // One Δt for all levels: one skin for all, one finest spacing (the value tuned for it; the
    // case's is in each level's own spacing, for multi-rate steps).
    int finest = 0;
    for (const json& r : j["refinement"]) finest = std::max(finest, r["level"].get<int>());
    if (!*multirate) j["scheme"]["neighbour_skin"] = 1.0 / static_cast<double>(1 << finest);
  }
  sph::RunOptions options;
  options.threads = o.threads;
  sph::Simulation sim = sph::assemble(sph::make_scene(sph::Case::from_json(j)), options);
  fmt::print(stderr, "  D/dx = {}: {} particles ({} ghosts), end time {} ...\n", resolution,
             sim.rows(), sim.particles().size() - sim.rows(), sim.scene().input.end_time);
  Run r;
  r.resolution = resolution;
  r.multirate = multirate;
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
  app.add_option("--resolutions", o.resolutions,
                 "D/dx of the runs (at the body with --apr; default 10 12.5 16, or 20 40 80)")
      ->expected(1, 6);
  app.add_flag("--apr", o.apr, "The refined case on the large domain");
  app.add_option("--end-time", o.end_time, "End time of each run (default: the case's)");
  app.add_flag("--compare-stepping", o.compare_stepping,
               "With --apr: each resolution with one Δt for all levels and multi-rate");
  CLI11_PARSE(app, argc, argv);
  if (o.compare_stepping && !o.apr) {
    fmt::print(stderr, "--compare-stepping needs --apr (the uniform case has one level)\n");
    return 2;
  }
  if (o.resolutions.empty()) {
    o.resolutions =
        o.apr ? std::vector<double>{20.0, 40.0, 80.0} : std::vector<double>{10.0, 12.5, 16.0};
  }
  const std::string name = o.apr ? "cylinder_re100_apr" : "cylinder_re100";
  try {
    const json base = sph::bench::read_case("cases/" + name + ".json");
    std::vector<Run> runs;
    for (double n : o.resolutions) {
      if (o.compare_stepping) {
        runs.push_back(run(base, n, o, false));
        runs.push_back(run(base, n, o, true));
      } else {
        runs.push_back(run(base, n, o, std::nullopt));
      }
    }

    sph::bench::Table table({"D/dx", "stepping", "particles", "uniform_equivalent", "saving",
                             "steps", "wall_s", "speed_up", "particle_steps_per_s",
                             "neighbours_share", "cd_mean", "cd_err", "cl_amplitude", "cl_err",
                             "strouhal", "st_err", "periods"});
    using sph::bench::Table;
    const auto coefficient = [](const Run& r, const char* key) {
      return number_or_nan(r.summary["coefficients"], key);
    };
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const Run& r = runs[k];
      // A multi-rate run against the single-Δt run of its resolution, just before it.
      const Run* single = r.multirate.value_or(false) ? &runs[k - 1] : nullptr;
      const json& c = r.summary["coefficients"];
      const double cd = number_or_nan(c, "cd_mean"), cl = number_or_nan(c, "cl_amplitude"),
                   st = number_or_nan(c, "strouhal");
      const double particles = r.summary["particles"].get<double>();
      const double uniform = r.summary.value("uniform_equivalent_particles", particles);
      const double wall = r.summary["wall_s"].get<double>();
      const bool multi = r.summary["dt"].value("multirate", false);
      // Against the single-Δt run: its speed-up, and the differences in place of the errors.
      const auto error = [&](double v, const char* key, double ref) {
        return single ? percent(v, coefficient(*single, key)) + " vs 1 dt" : percent(v, ref);
      };
      table.add_row(
          {Table::number(r.resolution), multi ? "multi-rate" : "one dt", Table::number(particles),
           Table::number(uniform), Table::number(uniform / particles),
           Table::number(r.summary["steps"].get<double>()), Table::number(wall),
           single ? Table::number(single->summary["wall_s"].get<double>() / wall) : "-",
           Table::number(r.summary["particle_steps_per_s"].get<double>()),
           Table::number(r.summary["modules"].value("neighbours", 0.0) / wall), Table::number(cd),
           error(cd, "cd_mean", kCdRef), Table::number(cl), error(cl, "cl_amplitude", kClRef),
           Table::number(st), error(st, "strouhal", kStRef),
           Table::number(c["window"].value("periods", 0))});
    }
    table.print(fmt::format(
        "Cylinder, Re = 100, {} threads: errors against the references' means (C_D {}, C_L "
        "amplitude {}, St {}); the case's domain and blockage: see its description",
        o.threads, kCdRef, kClRef, kStRef));
    std::filesystem::create_directories(o.out);
    table.write_csv(o.out / (name + ".csv"));

    sph::Figure plot{"Cylinder, Re = 100: C_D (upper) and C_L (lower), references' band",
                     "t U / D",
                     "C_D, C_L",
                     {}};
    const std::array<std::array<double, 3>, 4> colours = {
        {{0.85, 0.4, 0.1}, {0.1, 0.5, 0.2}, {0.1, 0.3, 0.8}, {0.5, 0.1, 0.6}}};
    double t_end = 0.0;
    for (std::size_t k = 0; k < runs.size(); ++k) {
      const auto& c = colours[k % colours.size()];
      const std::string stepping =
          runs[k].multirate ? (*runs[k].multirate ? ", multi-rate" : ", one dt") : "";
      sph::PlotSeries cd{fmt::format("C_D, D/dx = {}{}", runs[k].resolution, stepping), runs[k].t,
                         runs[k].cd, false, c};
      sph::PlotSeries cl{fmt::format("C_L, D/dx = {}{}", runs[k].resolution, stepping), runs[k].t,
                         runs[k].cl, false, c};
      plot.series.push_back(std::move(cd));
      plot.series.push_back(std::move(cl));
      if (!runs[k].t.empty()) t_end = std::max(t_end, runs[k].t.back());
    }
    // The band as horizontal lines: C_D in [1.28, 1.45], C_L peaks at ±[0.22, 0.40]; with --apr
    // the refinement issue's band of the large-domain references (Park, Liu, Qu): C_D in
    // [1.31, 1.39], C_L peaks at ±[0.30, 0.36].
    const std::array<double, 4> band = o.apr ? std::array{kAprCdLo, kAprCdHi, kAprClLo, kAprClHi}
                                             : std::array{kCdLo, kCdHi, kClLo, kClHi};
    for (double v : {band[0], band[1], band[2], band[3], -band[2], -band[3]}) {
      plot.series.push_back(
          {v == band[0] ? (o.apr ? "acceptance band" : "reference band (widened 5 %)") : "",
           {0.0, t_end},
           {v, v},
           false,
           std::array{0.3, 0.3, 0.3}});
    }
    sph::write_plot(plot, o.out / (name + ".png"), 900, 560);
    fmt::print("wrote {} and {}\n", (o.out / (name + ".csv")).string(),
               (o.out / (name + ".png")).string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench-cylinder: {}\n", e.what());
    return 1;
  }
  return 0;
}
