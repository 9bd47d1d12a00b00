// Particle pictures written as PNG with Cairo, for the benchmarks: each particle a dot coloured
// by a field on a diverging blue–white–red scale, symmetric about zero (vorticity, pressure).
#pragma once

#include <filesystem>
#include <string>
#include <vector>

namespace sph {
struct SnapshotData;
}

namespace sph::bench {

struct ParticlePicture {
  std::string title;
  std::vector<double> x, y, value;
  double value_range = 1.0;               // |value| at which the colour saturates
  double dot_radius = 0.5;                // in the units of x and y (say Δx / 2)
  std::vector<double> radius;             // per particle, if set (a refined run's Δx_k / 2)
  double x0 = 0, x1 = 1, y0 = 0, y1 = 1;  // the window drawn
};

// Adds a snapshot's active fluid particles to the picture, each a dot its level's Δx / 2 wide
// (dx: the coarsest spacing, the case's) coloured by field × scale. Bodies show as holes; a
// passive parent, under its children, is left out (it has no vorticity of its own: NaN).
void add_fluid(ParticlePicture& picture, const SnapshotData& snapshot, const std::string& field,
               double scale, double dx);

// Writes the picture, width pixels wide, the height following the window's aspect ratio.
// Throws std::runtime_error when Cairo cannot write.
void write_png(const ParticlePicture& picture, const std::filesystem::path& path, int width = 1200);

// Writes the pictures one above the other in one PNG (each as write_png draws it alone): runs to
// compare, side by side.
void write_png(const std::vector<ParticlePicture>& pictures, const std::filesystem::path& path,
               int width = 1200);

}  // namespace sph::bench
