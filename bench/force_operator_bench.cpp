// The bodies' force operator on prescribed pressure fields (issue 12: where the APR cylinder's
// drag comes from). The fluid around a cylinder of radius R at rest in a closed box is given a
// pressure field p(x, y) through its density; one short step later the pressure force that the
// ghost-pair sum of forces.hpp reports is set against the exact -∮ p n ds. Three fields with the
// same wall pressure G R cos θ, hence the same exact force -π R² G x̂, and different normal
// gradients at the wall:
//   linear    p = G x            ∂p/∂r = +G cos θ
//   dipole    p = G R² x / r²    ∂p/∂r = -G cos θ (harmonic)
//   angular   p = G R x / r      ∂p/∂r = 0
// The linear and dipole fields bracket where the sum reads the pressure (a sum that read it at
// R + δ would give 1 + δ/R and 1 - δ/R); the angular one is the sum's own error at the wall.
// Each at D/Δx = 10, 20, 40, 80 (--resolutions), on the initial lattice and with the fluid
// around the body packed (initial.packing of cases/cylinder_re100_apr.json).
// Prints the table and writes DIR/force_operator.csv. About 10 s on two cores.
// Run from the project root: bench-force-operator [--out DIR] [--threads N] [--resolutions ...]
#include <fmt/format.h>
#include <CLI/CLI.hpp>

#include <array>
#include <cmath>
#include <nlohmann/json.hpp>

#include "bench_case.hpp"
#include "bench_table.hpp"
#include "sph/case.hpp"
#include "sph/scene.hpp"
#include "sph/simulation.hpp"

namespace {

using nlohmann::json;

constexpr double kRadius = 0.5;
constexpr double kGradient = 1.0;  // G
constexpr double kStep = 1e-4;     // the one short step (Δt from the sound speed is longer)

enum class Field { kLinear, kDipole, kAngular };

double pressure(Field field, double x, double y) {
  const double r2 = x * x + y * y;
  switch (field) {
    case Field::kLinear:
      return kGradient * x;
    case Field::kDipole:
      return kGradient * kRadius * kRadius * x / r2;
    case Field::kAngular:
      return kGradient * kRadius * x / std::sqrt(r2);
  }
  return 0.0;
}

constexpr std::array<const char*, 3> kFieldNames{"linear", "dipole", "angular"};

// A closed free-slip box 2.5 beyond the cylinder (no-slip) on every side, the fluid at rest;
// `packing`: the shipped APR cylinder's initial.packing, or null for the lattice.
json box_case(double resolution, const json& packing) {
  const double half = kRadius + 2.5;
  json c = {
      {"name", "force_operator"},
      {"dx", 2.0 * kRadius / resolution},
      {"end_time", kStep},
      {"fluid", {{"rho0", 1.0}, {"nu", 0.01}}},
      {"reference", {{"velocity", 1.0}, {"length", 2.0 * kRadius}}},
      {"domain", {{"min", {-half, -half}}, {"max", {half, half}}}},
      {"initial", {{"flow", "rest"}}},
      {"walls", json::array()},
      {"bodies",
       {{{"name", "cylinder"}, {"shape", "circle"}, {"centre", {0.0, 0.0}}, {"radius", kRadius}}}},
      {"output", {{"every", kStep}, {"snapshot_every", 1.0}}},
  };
  for (const char* side : {"bottom", "top", "left", "right"}) {
    c["walls"].push_back({{"side", side}, {"condition", "free_slip"}});
  }
  if (!packing.is_null()) c["initial"]["packing"] = packing;
  return c;
}

class LastForce final : public sph::Observer {
 public:
  void on_sample(const sph::Sample& s) override {
    if (!s.bodies.empty()) cd_pressure = s.bodies[0].cd_pressure;
  }
  double cd_pressure = 0.0;
};

// The pressure force F_x the sum reports over the step, over the exact -π R² G.
double force_ratio(const sph::Scene& scene, Field field, int threads) {
  sph::RunOptions options;
  options.threads = threads;
  sph::Simulation sim = sph::assemble(scene, options);
  sph::Particles& p = sim.particles();
  for (std::size_t i = 0; i < sim.rows(); ++i) {
    p.rho[i] = sim.physics().density(pressure(field, p.r[0][i], p.r[1][i]));
  }
  LastForce force;
  sph::RunControl control;
  sim.run(force, control);
  // C_D = 2 F_x / (ρ0 U² D) with ρ0 = U = 1.
  const double fx = 0.5 * force.cd_pressure * 2.0 * kRadius;
  return fx / (-M_PI * kRadius * kRadius * kGradient);
}

}  // namespace

int main(int argc, char** argv) {
  std::filesystem::path out = "runs/bench";  // ignored by git
  int threads = 2;
  std::vector<double> resolutions{10.0, 20.0, 40.0, 80.0};
  CLI::App app{"The bodies' ghost-pair force on prescribed pressure fields around a cylinder"};
  app.add_option("--out", out, "Folder for the CSV file");
  app.add_option("--threads", threads, "OpenMP threads")->check(CLI::PositiveNumber);
  app.add_option("--resolutions", resolutions, "D/dx of the runs")->expected(1, 6);
  CLI11_PARSE(app, argc, argv);
  try {
    using sph::bench::Table;
    const json packing =
        sph::bench::read_case("cases/cylinder_re100_apr.json").at("/initial/packing"_json_pointer);
    Table table({"D/dx", "fluid", "linear", "dipole", "angular", "offset_dx"});
    for (double n : resolutions) {
      for (bool packed : {false, true}) {
        const sph::Scene scene =
            sph::make_scene(sph::Case::from_json(box_case(n, packed ? packing : json())));
        std::vector<std::string> row{Table::number(n), packed ? "packed" : "lattice"};
        double linear = 0.0, dipole = 0.0;
        for (Field field : {Field::kLinear, Field::kDipole, Field::kAngular}) {
          const double ratio = force_ratio(scene, field, threads);
          if (field == Field::kLinear) linear = ratio;
          if (field == Field::kDipole) dipole = ratio;
          row.push_back(Table::number(ratio));
          fmt::print(stderr, "D/dx {} {} {}: {:.4f}\n", n, row[1],
                     kFieldNames[static_cast<std::size_t>(field)], ratio);
        }
        // Where the sum reads p: (linear - dipole) / (linear + dipole) = δ / R, times R / Δx.
        row.push_back(Table::number((linear - dipole) / (linear + dipole) * kRadius / scene.dx));
        table.add_row(std::move(row));
      }
    }
    table.print(
        "Ghost-pair pressure force over the exact -∮ p n ds, cylinder D = 1 at rest in a closed "
        "box; the fields share the wall pressure G R cos θ (offset_dx: the distance from the "
        "wall, in Δx, at which the sum reads the pressure)");
    std::filesystem::create_directories(out);
    table.write_csv(out / "force_operator.csv");
    fmt::print("wrote {}\n", (out / "force_operator.csv").string());
  } catch (const std::exception& e) {
    fmt::print(stderr, "bench-force-operator: {}\n", e.what());
    return 1;
  }
  return 0;
}
