#include "plot.hpp"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <memory>
#include <stdexcept>

namespace sph::bench {
namespace {

// A round tick spacing (1, 2 or 5 times a power of ten) giving about `n` ticks over [lo, hi].
double tick_step(double lo, double hi, int n) {
  const double raw = (hi - lo) / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0, 10.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  const int digits = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.*f", digits, std::abs(v) < 1e-12 * step ? 0.0 : v);
  return buf;
}

}  // namespace

void write_png(const Plot& plot, const std::filesystem::path& path, int width, int height) {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& s : plot.series) {
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      x0 = std::min(x0, s.x[k]);
      x1 = std::max(x1, s.x[k]);
      y0 = std::min(y0, s.y[k]);
      y1 = std::max(y1, s.y[k]);
    }
  }
  if (!(x1 > x0)) x1 = x0 + 1;
  if (!(y1 > y0)) y1 = y0 + 1;
  const double sx = tick_step(x0, x1, 8), sy = tick_step(y0, y1, 6);
  x0 = std::floor(x0 / sx) * sx;
  x1 = std::ceil(x1 / sx) * sx;
  y0 = std::floor(y0 / sy) * sy;
  y1 = std::ceil(y1 / sy) * sy;

  std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)> surface(
      cairo_image_surface_create(CAIRO_FORMAT_ARGB32, width, height), cairo_surface_destroy);
  std::unique_ptr<cairo_t, decltype(&cairo_destroy)> owner(cairo_create(surface.get()),
                                                           cairo_destroy);
  cairo_t* cr = owner.get();
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double left = 80, right = width - 20.0, top = 40, bottom = height - 60.0;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  const auto py = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_font_size(cr, 13);
  cairo_set_line_width(cr, 1.0);
  cairo_text_extents_t ext;
  // Grid and ticks.
  for (double x = x0; x <= x1 + 0.5 * sx; x += sx) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, px(x), top);
    cairo_line_to(cr, px(x), bottom);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    const std::string t = tick_label(x, sx);
    cairo_text_extents(cr, t.c_str(), &ext);
    cairo_move_to(cr, px(x) - ext.width / 2, bottom + 18);
    cairo_show_text(cr, t.c_str());
  }
  for (double y = y0; y <= y1 + 0.5 * sy; y += sy) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, py(y));
    cairo_line_to(cr, right, py(y));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0, 0, 0);
    const std::string t = tick_label(y, sy);
    cairo_text_extents(cr, t.c_str(), &ext);
    cairo_move_to(cr, left - ext.width - 8, py(y) + 4);
    cairo_show_text(cr, t.c_str());
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);
  cairo_text_extents(cr, plot.x_label.c_str(), &ext);
  cairo_move_to(cr, (left + right - ext.width) / 2, height - 20.0);
  cairo_show_text(cr, plot.x_label.c_str());
  cairo_save(cr);
  cairo_text_extents(cr, plot.y_label.c_str(), &ext);
  cairo_move_to(cr, 22, (top + bottom + ext.width) / 2);
  cairo_rotate(cr, -M_PI / 2);
  cairo_show_text(cr, plot.y_label.c_str());
  cairo_restore(cr);
  cairo_set_font_size(cr, 15);
  cairo_text_extents(cr, plot.title.c_str(), &ext);
  cairo_move_to(cr, (left + right - ext.width) / 2, 25);
  cairo_show_text(cr, plot.title.c_str());

  // Series, clipped to the frame, and the legend.
  cairo_set_font_size(cr, 13);
  double legend_y = top + 20;
  for (const auto& s : plot.series) {
    cairo_save(cr);
    cairo_rectangle(cr, left, top, right - left, bottom - top);
    cairo_clip(cr);
    cairo_set_source_rgb(cr, s.rgb[0], s.rgb[1], s.rgb[2]);
    cairo_set_line_width(cr, 1.6);
    bool pen = false;
    for (std::size_t k = 0; k < s.x.size(); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        pen = false;
        continue;
      }
      if (s.markers) {
        cairo_arc(cr, px(s.x[k]), py(s.y[k]), 3.5, 0, 2 * M_PI);
        cairo_fill(cr);
      } else if (pen) {
        cairo_line_to(cr, px(s.x[k]), py(s.y[k]));
      } else {
        cairo_move_to(cr, px(s.x[k]), py(s.y[k]));
        pen = true;
      }
    }
    if (!s.markers) cairo_stroke(cr);
    cairo_restore(cr);
    if (s.label.empty()) continue;  // a series without a legend entry
    cairo_set_source_rgb(cr, s.rgb[0], s.rgb[1], s.rgb[2]);
    if (s.markers) {
      cairo_arc(cr, left + 25, legend_y - 4, 3.5, 0, 2 * M_PI);
      cairo_fill(cr);
    } else {
      cairo_set_line_width(cr, 1.6);
      cairo_move_to(cr, left + 15, legend_y - 4);
      cairo_line_to(cr, left + 35, legend_y - 4);
      cairo_stroke(cr);
    }
    cairo_set_source_rgb(cr, 0, 0, 0);
    cairo_move_to(cr, left + 42, legend_y);
    cairo_show_text(cr, s.label.c_str());
    legend_y += 18;
  }
  if (cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

}  // namespace sph::bench
