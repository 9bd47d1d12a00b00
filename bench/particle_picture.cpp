#include "particle_picture.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>

#include "sph/snapshot_writer.hpp"

namespace sph::bench {

void add_fluid(ParticlePicture& picture, const SnapshotData& snapshot, const std::string& field,
               double scale, double dx) {
  const auto& kind = snapshot.fields.at("kind");
  const auto& x = snapshot.fields.at("x");
  const auto& y = snapshot.fields.at("y");
  const auto& v = snapshot.fields.at(field);
  const auto level = snapshot.fields.find("level");
  const auto active = snapshot.fields.find("active");
  for (std::size_t k = 0; k < x.size(); ++k) {
    if (kind[k] != 0) continue;
    if (active != snapshot.fields.end() && active->second[k] == 0) continue;
    picture.x.push_back(x[k]);
    picture.y.push_back(y[k]);
    picture.value.push_back(v[k] * scale);
    const double lev = level != snapshot.fields.end() ? level->second[k] : 0.0;
    picture.radius.push_back(0.5 * dx / std::exp2(lev));
  }
}

namespace {

constexpr double kTitleBand = 30;

double scale_of(const ParticlePicture& p, int width) {
  return width / (p.x1 - p.x0);
}

int height_of(const ParticlePicture& p, int width) {
  return static_cast<int>(std::ceil((p.y1 - p.y0) * scale_of(p, width) + kTitleBand));
}

// Draws the picture with its top edge at `top` pixels.
void draw(cairo_t* cr, const ParticlePicture& p, int width, double top) {
  const double scale = scale_of(p, width);
  cairo_set_source_rgb(cr, 0.15, 0.15, 0.15);  // voids show dark
  cairo_rectangle(cr, 0, top, width, height_of(p, width));
  cairo_fill(cr);
  for (std::size_t k = 0; k < p.x.size(); ++k) {
    if (p.x[k] < p.x0 || p.x[k] > p.x1 || p.y[k] < p.y0 || p.y[k] > p.y1) continue;
    // Blue (negative) through white to red (positive).
    const double s = std::clamp(p.value[k] / p.value_range, -1.0, 1.0);
    if (s >= 0)
      cairo_set_source_rgb(cr, 1.0, 1.0 - s, 1.0 - s);
    else
      cairo_set_source_rgb(cr, 1.0 + s, 1.0 + s, 1.0);
    const double radius = p.radius.empty() ? p.dot_radius : p.radius[k];
    const double px = (p.x[k] - p.x0) * scale;
    const double py = top + kTitleBand + (p.y1 - p.y[k]) * scale;
    cairo_arc(cr, px, py, std::max(0.75, radius * scale), 0, 2 * M_PI);
    cairo_fill(cr);
  }
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 16);
  cairo_move_to(cr, 10, top + 21);
  cairo_show_text(cr, p.title.c_str());
}

}  // namespace

void write_png(const ParticlePicture& p, const std::filesystem::path& path, int width) {
  write_png(std::vector<ParticlePicture>{p}, path, width);
}

void write_png(const std::vector<ParticlePicture>& pictures, const std::filesystem::path& path,
               int width) {
  int height = 0;
  for (const auto& p : pictures) height += height_of(p, width);
  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, std::max(1, height)),
      cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> owner(cairo_create(surface.get()),
                                                           cairo_destroy);
  double top = 0;
  for (const auto& p : pictures) {
    draw(owner.get(), p, width, top);
    top += height_of(p, width);
  }
  if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS)
    throw std::runtime_error("cannot write " + path.string());
}

}  // namespace sph::bench
