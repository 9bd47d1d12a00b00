// The seed's hard case (Sun et al. 2017, §III-A, fig. 1): NACA0010 at α = 30°, Re = 10 000, run
// with and without the Tensile Instability Control. Prints the void measure (the share of fluid
// particles with under half a lattice's neighbours, diagnostics.hpp) over time for both runs,
// writes it as CSV and a plot, and pictures (PNG) of the last snapshot of each run coloured by
// vorticity.
//   naca_tic_bench [--case FILE] [--out DIR] [--set KEY=VALUE ...] [--threads N]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <algorithm>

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

struct Trace : sph::Observer {
  std::vector<double> t, voids;
  void on_sample(const sph::Sample& s) override {
    t.push_back(s.t);
    voids.push_back(s.diagnostics.void_fraction);
  }
};

struct Outcome {
  Trace trace;
  nlohmann::json summary;
};

Outcome run(const nlohmann::json& doc, const fs::path& dir, int threads) {
  sph::RunOptions o;
  o.out_dir = dir;
  o.threads = threads;
  sph::Simulation sim = sph::assemble(sph::make_scene(sph::Case::from_json(doc)), o);
  Outcome out;
  sph::RunControl control;
  sim.run(out.trace, control);
  out.summary = sim.summary();
  return out;
}

// The picture of a run's last snapshot, coloured by vorticity (in U/L), dark where there is no
// particle: voids show as dark holes.
void picture(const fs::path& dir, const nlohmann::json& doc, const std::string& title,
             const fs::path& png) {
  fs::path last;
  for (const auto& e : fs::directory_iterator(dir / "snapshots"))
    if (e.path().extension() == ".h5" && e.path() > last) last = e.path();
  const sph::SnapshotData s = sph::read_snapshot(last);
  sph::bench::ParticlePicture p;
  p.title = fmt::format("{}, t U/c = {:.1f}, vorticity in [-10, 10] U/c", title, s.t);
  sph::bench::add_fluid(p, s, "vorticity", 1.0, doc["dx"].get<double>());  // the body: a hole
  p.value_range = 10.0;
  p.x0 = doc["domain"]["min"][0];
  p.y0 = doc["domain"]["min"][1];
  p.x1 = doc["domain"]["max"][0];
  p.y1 = doc["domain"]["max"][1];
  sph::bench::write_png(p, png);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"NACA0010, Re = 10 000, alpha = 30 deg: voids with and without TIC"};
  std::string out = "bench/results";
  std::string case_path = "cases/naca0010_re10000_cut.json";
  std::vector<std::string> sets;
  int threads = 2;
  app.add_option("--out", out, "Folder for the CSV files and pictures");
  app.add_option("--case", case_path, "The NACA case");
  app.add_option("--set", sets, "KEY=VALUE overrides of the case, applied to both runs");
  app.add_option("--threads", threads, "OpenMP threads");
  CLI11_PARSE(app, argc, argv);

  nlohmann::json base;
  try {
    base = sph::bench::read_case(case_path, sets);
  } catch (const std::exception& e) {
    fmt::print(stderr, "error: {}\n", e.what());
    return 2;
  }
  fs::create_directories(out);

  sph::bench::Table table({"tic", "particles", "steps", "wall_s", "max_void_fraction",
                           "final_void_fraction", "final_min_spacing", "final_disorder"});
  std::vector<Outcome> outcomes;
  for (bool tic : {true, false}) {
    nlohmann::json c = base;
    c["scheme"]["tic"] = tic;
    const std::string name = tic ? "tic_on" : "tic_off";
    const fs::path dir = fs::path(out) / ("naca_" + name);
    fs::remove_all(dir);
    Outcome o = run(c, dir, threads);
    const auto& d = o.summary["diagnostics"];
    table.add_row(
        {tic ? "on" : "off", std::to_string(o.summary["particles"].get<long>()),
         std::to_string(o.summary["steps"].get<long>()),
         sph::bench::Table::number(o.summary["wall_s"]),
         sph::bench::Table::number(*std::max_element(o.trace.voids.begin(), o.trace.voids.end())),
         sph::bench::Table::number(d["void_fraction"]), sph::bench::Table::number(d["min_spacing"]),
         sph::bench::Table::number(d["disorder"])});
    picture(dir, c, fmt::format("NACA0010, Re 10 000, alpha 30 deg, TIC {}", tic ? "on" : "off"),
            fs::path(out) / fmt::format("naca_{}_vorticity.png", name));
    fmt::print(stderr, "TIC {}: {:.1f} s\n", tic ? "on" : "off", o.summary["wall_s"].get<double>());
    outcomes.push_back(std::move(o));
  }
  table.print(fmt::format(
      "NACA0010, Re = 10 000, alpha = 30 deg, c/dx = {:g}, to t U/c = {:g}: void fraction (fluid "
      "particles with under half a lattice's neighbours)",
      1.0 / base["dx"].get<double>(), base["end_time"].get<double>()));
  table.write_csv(fs::path(out) / "naca_tic.csv");

  sph::bench::Table history({"t", "void_fraction_tic_on", "void_fraction_tic_off"});
  const auto& on = outcomes[0].trace;
  const auto& off = outcomes[1].trace;
  for (std::size_t k = 0; k < std::min(on.t.size(), off.t.size()); ++k)
    history.add_row({sph::bench::Table::number(on.t[k]), sph::bench::Table::number(on.voids[k]),
                     sph::bench::Table::number(off.voids[k])});
  history.write_csv(fs::path(out) / "naca_void_fraction.csv");
  sph::Figure plot{"NACA0010, Re = 10 000, alpha = 30 deg: voids", "t U/c", "void fraction", {}};
  plot.series.push_back({"TIC on", on.t, on.voids, false, std::array{0.1, 0.3, 0.8}});
  plot.series.push_back({"TIC off", off.t, off.voids, false, std::array{0.8, 0.1, 0.1}});
  sph::write_plot(plot, fs::path(out) / "naca_void_fraction.png", 900, 560);
  fmt::print(
      "wrote {0}/naca_tic.csv, {0}/naca_void_fraction.csv and .png, "
      "{0}/naca_tic_on_vorticity.png, {0}/naca_tic_off_vorticity.png\n",
      out);
}
