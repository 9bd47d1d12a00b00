// sph-ftle: the finite-time Lyapunov exponent field (ftle.hpp) of a run's stored snapshots, or of
// the analytic double gyre, as DIR/ftle.h5 (+ ftle.xdmf for ParaView) and DIR/ftle.png.
//   sph-ftle RUN_DIR --t0 T0 --window T --box XMIN YMIN XMAX YMAX [--grid NX NY] --out DIR
//   sph-ftle --double-gyre [--epsilon E] --t0 T0 --window T --out DIR
// Exit status: 0 success, 1 failure, 2 bad command line.
#include <cairo.h>
#include <fmt/format.h>
#include <spdlog/sinks/stdout_color_sinks.h>
#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <memory>
#include <numbers>

#include "sph/ftle.hpp"
#include "sph/json_file.hpp"
#include "sph/version.hpp"

namespace {

namespace fs = std::filesystem;

// A blue–white–red ramp over [0, 1].
void colour(double s, double& r, double& g, double& b) {
  s = std::clamp(s, 0.0, 1.0);
  r = s < 0.5 ? 2 * s : 1.0;
  g = s < 0.5 ? 2 * s : 2 * (1 - s);
  b = s < 0.5 ? 1.0 : 2 * (1 - s);
}

// The field as an image, one pixel block per grid point, y upwards, coloured from 0 to the 99th
// percentile of σ, grey where there is none.
void write_png(const sph::FtleField& f, const fs::path& path) {
  std::vector<double> sorted;
  for (double v : f.sigma) {
    if (std::isfinite(v)) sorted.push_back(v);
  }
  if (sorted.empty()) throw std::runtime_error("no tracer was seeded in the flow");
  std::sort(sorted.begin(), sorted.end());
  const double hi = std::max(1e-12, sorted[static_cast<std::size_t>(0.99 * (sorted.size() - 1))]);
  const int scale = std::max(1, 800 / f.grid.nx);
  const int w = f.grid.nx * scale, h = f.grid.ny * scale;
  cairo_surface_t* surface = cairo_image_surface_create(CAIRO_FORMAT_RGB24, w, h);
  cairo_t* cr = cairo_create(surface);
  for (int j = 0; j < f.grid.ny; ++j) {
    for (int i = 0; i < f.grid.nx; ++i) {
      double r = 0.3, g = 0.3, b = 0.3;  // grey: no tracer in the flow (a body)
      if (std::isfinite(f.at(i, j))) colour(f.at(i, j) / hi, r, g, b);
      cairo_set_source_rgb(cr, r, g, b);
      cairo_rectangle(cr, i * scale, (f.grid.ny - 1 - j) * scale, scale, scale);
      cairo_fill(cr);
    }
  }
  cairo_destroy(cr);
  const auto status = cairo_surface_write_to_png(surface, path.c_str());
  cairo_surface_destroy(surface);
  if (status != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error(path.string() + ": cannot be written");
}

}  // namespace

int main(int argc, char** argv) {
  spdlog::set_default_logger(spdlog::stderr_color_mt("sph-ftle"));
  spdlog::set_pattern("%^%l%$: %v");
  CLI::App app{
      "The FTLE field (Lagrangian coherent structures) of a run's snapshots or of the "
      "double gyre, as DIR/ftle.h5 (+ .xdmf) and DIR/ftle.png."};
  app.set_version_flag("--version", std::string("sph-ftle ") + sph::kVersion);
  std::string run_dir, out;
  bool gyre = false;
  double epsilon = 0.1, t0 = 0.0, window = 0.0;
  std::vector<double> box;
  std::vector<int> grid{200, 100};
  int steps = 0;
  app.add_option("run", run_dir, "A results folder with snapshots/ and summary.json");
  app.add_flag("--double-gyre", gyre, "The analytic double gyre of Shadden et al. (2005)");
  app.add_option("--epsilon", epsilon, "The double gyre's ε (A = 0.1, ω = 2π/10)");
  app.add_option("--t0", t0, "The tracers' start time")->required();
  app.add_option("--window", window, "The integration time T (< 0: backward)")->required();
  app.add_option("--box", box, "XMIN YMIN XMAX YMAX of the tracer grid")->expected(4);
  app.add_option("--grid", grid, "NX NY tracers")->expected(2);
  app.add_option("--steps", steps, "RK4 steps (default: 20 per unit of |T|, at least 100)");
  app.add_option("-o,--out", out, "Output folder")->required();
  CLI11_PARSE(app, argc, argv);
  try {
    if (gyre == !run_dir.empty()) throw CLI::ValidationError("give a run folder or --double-gyre");
    sph::FtleGrid g;
    g.nx = grid[0];
    g.ny = grid[1];
    std::unique_ptr<sph::VelocityField> field;
    if (gyre) {
      g.min = sph::Vec(0, 0);
      g.max = sph::Vec(2, 1);
      field = std::make_unique<sph::DoubleGyre>(0.1, epsilon, 2 * std::numbers::pi / 10);
    } else {
      if (box.size() != 4) throw CLI::ValidationError("--box is needed with a run folder");
      g.min = sph::Vec(box[0], box[1]);
      g.max = sph::Vec(box[2], box[3]);
      const auto summary = sph::read_json_file(fs::path(run_dir) / "summary.json");
      std::vector<fs::path> files;
      for (const auto& e : fs::directory_iterator(fs::path(run_dir) / "snapshots")) {
        if (e.path().extension() == ".h5") files.push_back(e.path());
      }
      auto s = std::make_unique<sph::SnapshotVelocity>(files, 2.0 * summary.at("h").get<double>());
      const double t1 = t0 + window;
      if (std::min(t0, t1) < s->first_time() - 1e-9 || std::max(t0, t1) > s->last_time() + 1e-9) {
        throw std::runtime_error(
            fmt::format("the window [{}, {}] is not within the snapshots' "
                        "times [{}, {}]",
                        std::min(t0, t1), std::max(t0, t1), s->first_time(), s->last_time()));
      }
      field = std::move(s);
    }
    if (steps <= 0) steps = std::max(100, static_cast<int>(std::ceil(20 * std::abs(window))));
    const sph::FtleField f = sph::compute_ftle(*field, g, t0, window, steps);
    fs::create_directories(out);
    sph::write_ftle(f, fs::path(out) / "ftle.h5");
    write_png(f, fs::path(out) / "ftle.png");
    spdlog::info("FTLE over {} x {} tracers, t0 = {}, T = {}: {}/ftle.h5, ftle.xdmf, ftle.png",
                 g.nx, g.ny, t0, window, out);
  } catch (const CLI::Error& e) {
    app.exit(e);
    return 2;
  } catch (const std::exception& e) {
    spdlog::error("{}", e.what());
    return 1;
  }
  return 0;
}
