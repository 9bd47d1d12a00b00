#include "sph/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <stdexcept>

namespace sph {
namespace {

// Line colours (the Tableau 10 palette), cycled.
constexpr std::array<std::array<double, 3>, 6> kColours = {{{0.12, 0.47, 0.71},
                                                            {0.84, 0.15, 0.16},
                                                            {0.17, 0.63, 0.17},
                                                            {1.00, 0.50, 0.05},
                                                            {0.58, 0.40, 0.74},
                                                            {0.55, 0.34, 0.29}}};

// A round tick spacing (1, 2 or 5 times a power of ten) giving about `n` ticks over [lo, hi].
double tick_step(double lo, double hi, int n) {
  const double raw = (hi - lo) / n;
  const double p = std::pow(10.0, std::floor(std::log10(raw)));
  for (double m : {1.0, 2.0, 5.0}) {
    if (m * p >= raw) return m * p;
  }
  return 10.0 * p;
}

std::string tick_label(double v, double step) {
  char buf[32];
  if (std::abs(v) < 1e-12 * step) v = 0.0;
  const double mag = std::max(std::abs(v), step);
  if (mag >= 1e5 || mag < 1e-3) {
    std::snprintf(buf, sizeof buf, "%.3g", v);
  } else {
    const int digits = std::max(0, -static_cast<int>(std::floor(std::log10(step) + 1e-9)));
    std::snprintf(buf, sizeof buf, "%.*f", digits, v);
  }
  return buf;
}

struct Range {
  double lo = std::numeric_limits<double>::infinity();
  double hi = -std::numeric_limits<double>::infinity();
  void add(double v) {
    if (!std::isfinite(v)) return;
    lo = std::min(lo, v);
    hi = std::max(hi, v);
  }
  void settle() {
    if (!std::isfinite(lo)) lo = 0.0, hi = 1.0;
    if (!(hi > lo)) {
      const double pad = lo == 0.0 ? 1.0 : 0.05 * std::abs(lo);
      lo -= pad;
      hi += pad;
    }
  }
};

void text(cairo_t* cr, double x, double y, const std::string& s, double align_x = 0.0) {
  cairo_text_extents_t ext;
  cairo_text_extents(cr, s.c_str(), &ext);
  cairo_move_to(cr, x - align_x * ext.width, y);
  cairo_show_text(cr, s.c_str());
}

void draw(cairo_t* cr, const Figure& figure, int width, int height) {
  Range xr, yr;
  for (const auto& s : figure.series) {
    for (std::size_t k = 0; k < std::min(s.x.size(), s.y.size()); ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
      xr.add(s.x[k]);
      yr.add(s.y[k]);
    }
  }
  for (const auto& b : figure.bands) {
    if (b.min) yr.add(*b.min);
    if (b.max) yr.add(*b.max);
  }
  xr.settle();
  yr.settle();
  // Headroom, so that a limit on the range's edge still shows as a line inside the frame.
  const double pad = 0.03 * (yr.hi - yr.lo);
  yr.lo -= pad;
  yr.hi += pad;
  const double sx = tick_step(xr.lo, xr.hi, 8), sy = tick_step(yr.lo, yr.hi, 6);
  const double x0 = std::floor(xr.lo / sx) * sx, x1 = std::ceil(xr.hi / sx) * sx;
  const double y0 = std::floor(yr.lo / sy) * sy, y1 = std::ceil(yr.hi / sy) * sy;

  cairo_select_font_face(cr, "sans-serif", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo_set_source_rgb(cr, 1, 1, 1);
  cairo_paint(cr);
  const double left = 80, right = width - 20.0, top = 36, bottom = height - 56.0;
  const auto px = [&](double x) { return left + (x - x0) / (x1 - x0) * (right - left); };
  const auto py = [&](double y) { return bottom - (y - y0) / (y1 - y0) * (bottom - top); };

  // Bands first, under everything.
  for (const auto& b : figure.bands) {
    const double lo = py(b.min.value_or(y0)), hi = py(b.max.value_or(y1));
    cairo_set_source_rgba(cr, 0.2, 0.7, 0.3, 0.15);
    cairo_rectangle(cr, left, hi, right - left, lo - hi);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.2, 0.55, 0.3);
    cairo_set_line_width(cr, 1.0);
    const std::array<double, 2> dash = {5.0, 4.0};
    cairo_set_dash(cr, dash.data(), 2, 0);
    for (const auto& limit : {b.min, b.max}) {
      if (!limit) continue;
      cairo_move_to(cr, left, py(*limit));
      cairo_line_to(cr, right, py(*limit));
      cairo_stroke(cr);
    }
    cairo_set_dash(cr, nullptr, 0, 0);
  }

  // Axes, ticks and grid.
  cairo_set_font_size(cr, 12);
  cairo_set_line_width(cr, 1.0);
  for (double x = x0; x <= x1 + 0.5 * sx; x += sx) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, px(x), top);
    cairo_line_to(cr, px(x), bottom);
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, px(x), bottom + 16, tick_label(x, sx), 0.5);
  }
  for (double y = y0; y <= y1 + 0.5 * sy; y += sy) {
    cairo_set_source_rgb(cr, 0.9, 0.9, 0.9);
    cairo_move_to(cr, left, py(y));
    cairo_line_to(cr, right, py(y));
    cairo_stroke(cr);
    cairo_set_source_rgb(cr, 0.2, 0.2, 0.2);
    text(cr, left - 6, py(y) + 4, tick_label(y, sy), 1.0);
  }
  cairo_set_source_rgb(cr, 0, 0, 0);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_stroke(cr);
  text(cr, 0.5 * (left + right), height - 16.0, figure.x_label, 0.5);
  cairo_save(cr);
  cairo_translate(cr, 20, 0.5 * (top + bottom));
  cairo_rotate(cr, -M_PI / 2);
  text(cr, 0, 0, figure.y_label, 0.5);
  cairo_restore(cr);
  cairo_set_font_size(cr, 14);
  text(cr, 0.5 * (left + right), 22, figure.title, 0.5);

  // Series, clipped to the frame.
  cairo_save(cr);
  cairo_rectangle(cr, left, top, right - left, bottom - top);
  cairo_clip(cr);
  cairo_set_line_width(cr, 1.8);
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const auto& s = figure.series[i];
    const auto c = s.rgb.value_or(kColours[i % kColours.size()]);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    const std::size_t n = std::min(s.x.size(), s.y.size());
    if (s.markers) {
      for (std::size_t k = 0; k < n; ++k) {
        if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) continue;
        cairo_arc(cr, px(s.x[k]), py(s.y[k]), 3.0, 0, 2 * M_PI);
        cairo_fill(cr);
      }
      continue;
    }
    bool pen = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(s.x[k]) || !std::isfinite(s.y[k])) {
        pen = false;
        continue;
      }
      if (pen) {
        cairo_line_to(cr, px(s.x[k]), py(s.y[k]));
      } else {
        cairo_move_to(cr, px(s.x[k]), py(s.y[k]));
      }
      pen = true;
    }
    cairo_stroke(cr);
    if (n == 1) {  // a single sample shows as a dot
      cairo_arc(cr, px(s.x[0]), py(s.y[0]), 3.0, 0, 2 * M_PI);
      cairo_fill(cr);
    }
  }
  cairo_restore(cr);

  // Legend, top right on a white box: series, then bands.
  cairo_set_font_size(cr, 12);
  double label_width = 0.0;
  std::size_t entries = 0;
  const auto measure = [&](const std::string& label) {
    cairo_text_extents_t ext;
    cairo_text_extents(cr, label.c_str(), &ext);
    label_width = std::max(label_width, ext.x_advance);
    ++entries;
  };
  for (const auto& series : figure.series) {
    if (!series.label.empty()) measure(series.label);
  }
  for (const auto& b : figure.bands) {
    if (!b.label.empty()) measure(b.label);
  }
  if (entries == 0) return;
  const double lx = std::max(left + 8, right - label_width - 44), box_h = 16.0 * entries + 8;
  cairo_set_source_rgba(cr, 1, 1, 1, 0.85);
  cairo_rectangle(cr, lx, top + 6, right - lx - 6, box_h);
  cairo_fill(cr);
  double ly = top + 20;
  for (std::size_t i = 0; i < figure.series.size(); ++i) {
    const auto& s = figure.series[i];
    if (s.label.empty()) continue;
    const auto c = s.rgb.value_or(kColours[i % kColours.size()]);
    cairo_set_source_rgb(cr, c[0], c[1], c[2]);
    if (s.markers) {
      cairo_arc(cr, lx + 15, ly - 4, 3.0, 0, 2 * M_PI);
    } else {
      cairo_rectangle(cr, lx + 6, ly - 5, 18, 3);
    }
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, lx + 30, ly, s.label);
    ly += 16;
  }
  for (const auto& b : figure.bands) {
    if (b.label.empty()) continue;  // the mirror of a band listed already
    cairo_set_source_rgba(cr, 0.2, 0.7, 0.3, 0.35);
    cairo_rectangle(cr, lx + 6, ly - 9, 18, 10);
    cairo_fill(cr);
    cairo_set_source_rgb(cr, 0.1, 0.1, 0.1);
    text(cr, lx + 30, ly, b.label);
    ly += 16;
  }
}

}  // namespace

void write_plot(const Figure& figure, const std::filesystem::path& path, int width, int height) {
  const bool png = path.extension() == ".png";
  using Surface = std::unique_ptr<cairo_surface_t, decltype(&cairo_surface_destroy)>;
  Surface surface(png ? cairo_image_surface_create(CAIRO_FORMAT_RGB24, width, height)
                      : cairo_svg_surface_create(path.c_str(), width, height),
                  cairo_surface_destroy);
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + path.string());
  }
  {
    std::unique_ptr<cairo_t, decltype(&cairo_destroy)> cr(cairo_create(surface.get()),
                                                          cairo_destroy);
    draw(cr.get(), figure, width, height);
  }
  if (png && cairo_surface_write_to_png(surface.get(), path.c_str()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + path.string());
  }
  cairo_surface_finish(surface.get());
  if (cairo_surface_status(surface.get()) != CAIRO_STATUS_SUCCESS) {
    throw std::runtime_error("cannot write " + path.string());
  }
}

}  // namespace sph
