// SPDX-License-Identifier: Apache-2.0
// The plotting layer (report/): lays a Figure out in pt and draws it through cairo onto an SVG
// or PNG surface. Text is cairo's toy API in DejaVu Sans; the drawing order inside a panel is
// grid, bands, bars, heat map, lines, markers, reference lines, frame, so that data stays on top.
// cairo is opened at the first figure (report/shared_library.hpp) and called through cairo().
#include "report/plot.hpp"

#include <cairo-svg.h>
#include <cairo.h>
#include <fmt/format.h>
#include <algorithm>
#include <cmath>
#include <map>

#include "report/shared_library.hpp"
#include "util/files.hpp"

namespace mpg::report {

namespace {

// The cairo functions plot.cpp calls, without their cairo_ prefix.
// clang-format off
#define MPG_CAIRO_FUNCTIONS(X)                                                              \
  X(arc) X(clip) X(close_path) X(create) X(destroy) X(fill) X(fill_preserve)                \
  X(image_surface_create) X(line_to) X(move_to) X(new_path) X(new_sub_path) X(paint)        \
  X(rectangle) X(restore) X(rotate) X(save) X(scale) X(select_font_face) X(set_dash)        \
  X(set_font_size) X(set_line_width) X(set_source_rgb) X(set_source_rgba) X(show_text)      \
  X(stroke) X(surface_destroy) X(surface_finish) X(surface_write_to_png_stream)             \
  X(svg_surface_create_for_stream) X(text_extents) X(translate)
// clang-format on

/// cairo's functions, as pointers of the types cairo.h declares: cairo().stroke is
/// cairo_stroke.
struct Cairo {
// The argument is a name, which parentheses would not leave one.
#define MPG_CAIRO_MEMBER(name) \
  decltype(&::cairo_##name) name = nullptr;  // NOLINT(bugprone-macro-parentheses)
  MPG_CAIRO_FUNCTIONS(MPG_CAIRO_MEMBER)
#undef MPG_CAIRO_MEMBER
};

/// cairo, opened at the first call (MPG_CAIRO_SONAME, found by CMake); throws MissingLibrary
/// if it cannot be, and a later call tries again.
const Cairo& cairo() {
  static const Cairo kApi = [] {
    void* library = open_shared_library(MPG_CAIRO_SONAME, "drawing a figure");
    Cairo c;
#define MPG_CAIRO_LOAD(name) \
  c.name = shared_library_function<decltype(c.name)>(library, MPG_CAIRO_SONAME, "cairo_" #name);
    MPG_CAIRO_FUNCTIONS(MPG_CAIRO_LOAD)
#undef MPG_CAIRO_LOAD
    return c;
  }();
  return kApi;
}
#undef MPG_CAIRO_FUNCTIONS

constexpr double kTitle = 30, kPanelTitle = 20, kTick = 4, kFont = kFontSize, kLegendRow = 16;

struct LegendEntry {
  std::string label;
  int colour;
  SeriesKind kind;
  bool dashed;
};

// The pt layout shared by measuring and drawing.
struct Layout {
  double left = 64, right = 16, bottom = 40;
  double cell_w = 0, cell_h = 0, legend_w = 0, width = 0, height = 0;
  int rows = 1, columns = 1;
  std::vector<LegendEntry> legend;
};

void set_colour(cairo_t* cr, Rgb c, double alpha = 1.0) {
  cairo().set_source_rgba(cr, c.r, c.g, c.b, alpha);
}

double text_width(cairo_t* cr, const std::string& s) {
  cairo_text_extents_t e;
  cairo().text_extents(cr, s.c_str(), &e);
  return e.x_advance;
}

// Text at (x, y) with horizontal anchor 0 (left), 0.5 (centre) or 1 (right), vertically centred.
void text(cairo_t* cr, double x, double y, const std::string& s, double anchor,
          double angle = 0.0) {
  cairo().save(cr);
  cairo().translate(cr, x, y);
  cairo().rotate(cr, angle);
  cairo().move_to(cr, -anchor * text_width(cr, s), kFont * 0.35);
  cairo().show_text(cr, s.c_str());
  cairo().restore(cr);
}

// A tick step of 1, 2 or 5 times a power of ten giving about `target` intervals over `span`.
double nice_step(double span, int target) {
  if (!(span > 0.0) || !std::isfinite(span)) return 1.0;
  const double raw = span / target, mag = std::pow(10.0, std::floor(std::log10(raw)));
  const double f = raw / mag;
  return (f < 1.5 ? 1.0 : f < 3.0 ? 2.0 : f < 7.0 ? 5.0 : 10.0) * mag;
}

std::string tick_label(double v, double step) {
  const double r = std::round(v / step) * step;
  return fmt::format("{:g}", std::abs(r) < step * 1e-9 ? 0.0 : r);
}

Layout make_layout(cairo_t* cr, const Figure& fig) {
  Layout l;
  l.columns = std::max(1, std::min<int>(fig.columns, static_cast<int>(fig.axes.size())));
  l.rows = (static_cast<int>(fig.axes.size()) + l.columns - 1) / l.columns;
  std::map<std::pair<std::string, int>, bool> seen;
  for (const Axes& a : fig.axes) {
    if (a.heatmap) {
      l.right = std::max(l.right, 120.0);
      double lw = 0, cw = 0;
      for (const auto& s : a.heatmap->row_labels) lw = std::max(lw, text_width(cr, s));
      for (const auto& s : a.heatmap->col_labels) cw = std::max(cw, text_width(cr, s));
      l.left = std::max(l.left, lw + 36);
      l.bottom = std::max(l.bottom, cw * 0.72 + 34);
    }
    for (const auto& s : a.x_categories)
      l.bottom = std::max(l.bottom, text_width(cr, s) * 0.72 + 34);
    for (const Series& s : a.series) {
      if (s.label.empty() || seen[{s.label, s.colour}]) continue;
      seen[{s.label, s.colour}] = true;
      l.legend.push_back({s.label, s.colour, s.kind, s.dashed});
      l.legend_w = std::max(l.legend_w, text_width(cr, s.label) + 44);
    }
  }
  l.cell_w = l.left + fig.panel_width + l.right;
  l.cell_h = kPanelTitle + fig.panel_height + l.bottom;
  cairo().set_font_size(cr, 13);
  l.width = std::ceil(
      std::max(l.columns * l.cell_w + l.legend_w + 8, text_width(cr, fig.title) * 1.1 + 20));
  cairo().set_font_size(cr, kFont);
  l.height = std::ceil(std::max(kTitle + l.rows * l.cell_h,
                                kTitle + kPanelTitle + l.legend.size() * kLegendRow + 8));
  return l;
}

// Maps data to pt inside one panel's plotting area.
struct Frame {
  double x0, y0, w, h;
  std::pair<double, double> xr, yr;
  [[nodiscard]] double px(double x) const {
    return x0 + w * (x - xr.first) / (xr.second - xr.first);
  }
  [[nodiscard]] double py(double y) const {
    return y0 + h * (1.0 - (y - yr.first) / (yr.second - yr.first));
  }
};

void draw_ticks(cairo_t* cr, const Frame& f, const Axes& a) {
  cairo().set_line_width(cr, 0.5);
  const bool heat = a.heatmap.has_value();
  auto grid = [&](double x0, double y0, double x1, double y1) {
    if (heat) return;
    set_colour(cr, {0.88, 0.88, 0.88});
    cairo().move_to(cr, x0, y0);
    cairo().line_to(cr, x1, y1);
    cairo().stroke(cr);
  };
  set_colour(cr, {0, 0, 0});
  const std::vector<std::string>* xcat = heat ? &a.heatmap->col_labels : &a.x_categories;
  if (!xcat->empty()) {
    for (size_t i = 0; i < xcat->size(); ++i)
      text(cr, f.px(static_cast<double>(i)) + 3, f.y0 + f.h + 10, (*xcat)[i], 1.0, -0.7);
  } else {
    // Ticks by an integer count: a sum of steps would drift (and a float loop counter with it).
    const double step = nice_step(f.xr.second - f.xr.first, 6);
    const double first = std::ceil(f.xr.first / step) * step;
    for (int k = 0; first + k * step <= f.xr.second + step * 1e-9; ++k) {
      const double v = first + k * step;
      grid(f.px(v), f.y0, f.px(v), f.y0 + f.h);
      set_colour(cr, {0, 0, 0});
      text(cr, f.px(v), f.y0 + f.h + kTick + 8, tick_label(v, step), 0.5);
    }
  }
  if (heat) {
    for (size_t i = 0; i < a.heatmap->row_labels.size(); ++i)
      text(cr, f.x0 - 6, f.py(static_cast<double>(i)), a.heatmap->row_labels[i], 1.0);
  } else {
    const double step = nice_step(f.yr.second - f.yr.first, 5);
    const double first = std::ceil(f.yr.first / step) * step;
    for (int k = 0; first + k * step <= f.yr.second + step * 1e-9; ++k) {
      const double v = first + k * step;
      grid(f.x0, f.py(v), f.x0 + f.w, f.py(v));
      set_colour(cr, {0, 0, 0});
      text(cr, f.x0 - kTick - 2, f.py(v), tick_label(v, step), 1.0);
    }
  }
}

Rgb heat_colour(double t) {
  const Rgb hi = palette(4);  // Okabe-Ito blue
  t = std::clamp(t, 0.0, 1.0);
  return {1.0 + t * (hi.r - 1.0), 1.0 + t * (hi.g - 1.0), 1.0 + t * (hi.b - 1.0)};
}

void draw_heatmap(cairo_t* cr, const Frame& f, const Heatmap& m) {
  const double span = m.v_max > m.v_min ? m.v_max - m.v_min : 1.0;
  for (int r = 0; r < m.rows; ++r) {
    for (int c = 0; c < m.cols; ++c) {
      const double v =
          m.values[static_cast<size_t>(r) * static_cast<size_t>(m.cols) + static_cast<size_t>(c)];
      const double x = f.px(c - 0.5), y = f.py(r - 0.5), w = f.px(c + 0.5) - x,
                   h = f.py(r + 0.5) - y;
      const double t = (v - m.v_min) / span;
      set_colour(cr, std::isnan(v) ? Rgb{0.85, 0.85, 0.85} : heat_colour(t));
      cairo().rectangle(cr, x, y, w, h);
      cairo().fill(cr);
      if (m.annotate) {
        set_colour(cr, !std::isnan(v) && t > 0.6 ? Rgb{1, 1, 1} : Rgb{0, 0, 0});
        text(cr, x + w / 2, y + h / 2, std::isnan(v) ? "-" : fmt::format("{:.2f}", v), 0.5);
      }
    }
  }
  set_colour(cr, {0, 0, 0});
  cairo().set_line_width(cr, 2.5);
  for (int r = 0; r < m.rows; ++r)
    for (int c = 0; c < m.cols; ++c)
      if (!m.outlined.empty() && m.outlined[static_cast<size_t>(r) * static_cast<size_t>(m.cols) +
                                            static_cast<size_t>(c)]) {
        const double x = f.px(c - 0.5), y = f.py(r - 0.5);
        cairo().rectangle(cr, x + 2, y + 2, f.px(c + 0.5) - x - 4, f.py(r + 0.5) - y - 4);
      }
  cairo().stroke(cr);
  // The colour bar, with the marked value as a line across it.
  const double bx = f.x0 + f.w + 14, bw = 12;
  for (int i = 0; i < 64; ++i) {
    set_colour(cr, heat_colour((i + 0.5) / 64.0));
    cairo().rectangle(cr, bx, f.y0 + f.h * (1.0 - (i + 1) / 64.0), bw, f.h / 64.0 + 0.3);
  }
  cairo().fill(cr);
  set_colour(cr, {0, 0, 0});
  cairo().set_line_width(cr, 0.8);
  cairo().rectangle(cr, bx, f.y0, bw, f.h);
  cairo().stroke(cr);
  text(cr, bx + bw + 3, f.y0, tick_label(m.v_max, 0.01), 0.0);
  text(cr, bx + bw + 3, f.y0 + f.h, tick_label(m.v_min, 0.01), 0.0);
  text(cr, bx + bw + 80, f.y0 + f.h / 2, m.value_label, 0.5, -M_PI / 2);
  if (m.mark) {
    const double y = f.y0 + f.h * (1.0 - (*m.mark - m.v_min) / span);
    set_colour(cr, palette(5));
    cairo().set_line_width(cr, 2.0);
    cairo().move_to(cr, bx - 3, y);
    cairo().line_to(cr, bx + bw + 3, y);
    cairo().stroke(cr);
    text(cr, bx + bw + 3, y, m.mark_label, 0.0);
  }
}

void draw_series(cairo_t* cr, const Frame& f, const Series& s) {
  const Rgb c = palette(s.colour);
  const size_t n = std::min(s.x.size(), s.y.size());
  cairo().new_path(cr);
  if (s.dashed) {
    const double dash[] = {5.0, 3.0};
    cairo().set_dash(cr, dash, 2, 0.0);
  }
  cairo().set_line_width(
      cr, s.kind == SeriesKind::markers || s.kind == SeriesKind::bars ? 1.0 : s.width);
  switch (s.kind) {
    case SeriesKind::line:
      for (size_t i = 0; i < n; ++i) cairo().line_to(cr, f.px(s.x[i]), f.py(s.y[i]));
      set_colour(cr, c);
      cairo().stroke(cr);
      break;
    case SeriesKind::band:
      for (size_t i = 0; i < n; ++i) cairo().line_to(cr, f.px(s.x[i]), f.py(s.y[i]));
      for (size_t i = std::min(n, s.y_low.size()); i-- > 0;)
        cairo().line_to(cr, f.px(s.x[i]), f.py(s.y_low[i]));
      cairo().close_path(cr);
      set_colour(cr, c, 0.22);
      cairo().fill(cr);
      break;
    case SeriesKind::markers:
      for (size_t i = 0; i < n; ++i) {
        cairo().new_sub_path(cr);
        cairo().arc(cr, f.px(s.x[i]), f.py(s.y[i]), s.width, 0.0, 2 * M_PI);
      }
      set_colour(cr, c);
      cairo().fill_preserve(cr);
      set_colour(cr, {0, 0, 0});
      cairo().stroke(cr);
      break;
    case SeriesKind::bars:
      for (size_t i = 0; i < n; ++i) {
        const double x0 = f.px(s.x[i] - s.width / 2), x1 = f.px(s.x[i] + s.width / 2);
        cairo().rectangle(cr, x0, f.py(s.y[i]), x1 - x0, f.py(0.0) - f.py(s.y[i]));
      }
      set_colour(cr, c);
      cairo().fill(cr);
      break;
    case SeriesKind::hline:
    case SeriesKind::vline:
      for (double v : s.kind == SeriesKind::hline ? s.y : s.x) {
        if (s.kind == SeriesKind::hline) {
          cairo().move_to(cr, f.x0, f.py(v));
          cairo().line_to(cr, f.x0 + f.w, f.py(v));
        } else {
          cairo().move_to(cr, f.px(v), f.y0);
          cairo().line_to(cr, f.px(v), f.y0 + f.h);
        }
      }
      set_colour(cr, c);
      cairo().stroke(cr);
      break;
  }
  cairo().set_dash(cr, nullptr, 0, 0.0);
}

int draw_rank(SeriesKind k) {
  switch (k) {
    case SeriesKind::band:
      return 0;
    case SeriesKind::bars:
      return 1;
    case SeriesKind::line:
      return 2;
    case SeriesKind::markers:
      return 3;
    default:
      return 4;
  }
}

void draw_panel(cairo_t* cr, const Frame& f, const Axes& a, const Layout& l) {
  draw_ticks(cr, f, a);
  if (a.heatmap) draw_heatmap(cr, f, *a.heatmap);
  cairo().save(cr);
  cairo().rectangle(cr, f.x0, f.y0, f.w, f.h);
  cairo().clip(cr);
  for (int rank = 0; rank <= 4; ++rank)
    for (const Series& s : a.series)
      if (draw_rank(s.kind) == rank) draw_series(cr, f, s);
  cairo().restore(cr);
  set_colour(cr, {0, 0, 0});
  cairo().set_line_width(cr, 0.8);
  cairo().rectangle(cr, f.x0, f.y0, f.w, f.h);
  cairo().stroke(cr);
  cairo().select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  text(cr, f.x0 + f.w / 2, f.y0 - kPanelTitle / 2, a.title, 0.5);
  cairo().select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  const bool categorical = a.heatmap || !a.x_categories.empty();
  text(cr, f.x0 + f.w / 2, f.y0 + f.h + (categorical ? l.bottom - 10 : 28.0), a.x_label, 0.5);
  text(cr, f.x0 - l.left + 12, f.y0 + f.h / 2, a.y_label, 0.5, -M_PI / 2);
}

void draw_legend(cairo_t* cr, const Layout& l, double x0) {
  for (size_t i = 0; i < l.legend.size(); ++i) {
    const LegendEntry& e = l.legend[i];
    const double y = kTitle + kPanelTitle + i * kLegendRow + 4;
    Series s{e.kind, "", e.colour, {}, {}, {}, e.dashed, 2.0};
    Frame f{x0, y - 5, 24, 10, {0, 1}, {0, 1}};
    if (e.kind == SeriesKind::markers) {
      s.x = {0.5};
      s.y = {0.5};
      s.width = 3.5;
    } else if (e.kind == SeriesKind::bars) {
      s.x = {0.5};
      s.y = {1};
      s.width = 0.6;
    } else if (e.kind == SeriesKind::band) {
      s.x = {0, 1};
      s.y = {1, 1};
      s.y_low = {0, 0};
    } else {
      s.kind = SeriesKind::line;
      s.x = {0, 1};
      s.y = {0.5, 0.5};
    }
    draw_series(cr, f, s);
    set_colour(cr, {0, 0, 0});
    text(cr, x0 + 30, y, e.label, 0.0);
  }
}

void draw_figure(cairo_t* cr, const Figure& fig, const Layout& l) {
  cairo().set_source_rgb(cr, 1, 1, 1);
  cairo().paint(cr);
  cairo().select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo().set_font_size(cr, 13);
  set_colour(cr, {0, 0, 0});
  text(cr, l.width / 2, kTitle / 2, fig.title, 0.5);
  cairo().set_font_size(cr, kFont);
  cairo().select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (size_t i = 0; i < fig.axes.size(); ++i) {
    const int col = static_cast<int>(i) % l.columns, row = static_cast<int>(i) / l.columns;
    const Axes& a = fig.axes[i];
    Frame f{col * l.cell_w + l.left, kTitle + row * l.cell_h + kPanelTitle,
            fig.panel_width,         fig.panel_height,
            axis_range(a, true),     axis_range(a, false)};
    draw_panel(cr, f, a, l);
  }
  draw_legend(cr, l, l.columns * l.cell_w + 4);
}

cairo_status_t append(void* closure, const unsigned char* data, unsigned int length) {
  static_cast<std::string*>(closure)->append(reinterpret_cast<const char*>(data), length);
  return CAIRO_STATUS_SUCCESS;
}

}  // namespace

Rgb palette(int index) {
  static const Rgb kOkabeIto[] = {{0.902, 0.624, 0.0},   {0.337, 0.706, 0.914}, {0.0, 0.620, 0.451},
                                  {0.941, 0.894, 0.259}, {0.0, 0.447, 0.698},   {0.835, 0.369, 0.0},
                                  {0.800, 0.475, 0.655}};
  if (index < 0) return {0.55, 0.55, 0.55};
  return kOkabeIto[index % 7];
}

std::optional<ImageFormat> format_for_path(const std::string& path) {
  if (is_standard_output(path)) return ImageFormat::svg;  // text down a pipe
  auto ends = [&](const char* ext) {
    const std::string e(ext);
    return path.size() > e.size() && path.compare(path.size() - e.size(), e.size(), e) == 0;
  };
  if (ends(".svg")) return ImageFormat::svg;
  if (ends(".png")) return ImageFormat::png;
  return std::nullopt;
}

std::pair<double, double> axis_range(const Axes& a, bool x_axis) {
  if (a.heatmap)
    return x_axis ? std::pair{-0.5, a.heatmap->cols - 0.5} : std::pair{a.heatmap->rows - 0.5, -0.5};
  if (x_axis && a.x_range) return *a.x_range;
  if (!x_axis && a.y_range) return *a.y_range;
  if (x_axis && !a.x_categories.empty())
    return {-0.5, static_cast<double>(a.x_categories.size()) - 0.5};
  double lo = INFINITY, hi = -INFINITY;
  auto take = [&](const std::vector<double>& v) {
    for (double d : v)
      if (std::isfinite(d)) lo = std::min(lo, d), hi = std::max(hi, d);
  };
  for (const Series& s : a.series) {
    if (x_axis && s.kind != SeriesKind::hline) take(s.x);
    if (!x_axis && s.kind != SeriesKind::vline) take(s.y), take(s.y_low);
    if (!x_axis && s.kind == SeriesKind::bars) lo = std::min(lo, 0.0), hi = std::max(hi, 0.0);
  }
  if (!(lo <= hi)) return {0.0, 1.0};
  if (hi - lo < 1e-12) return {lo - 0.5, hi + 0.5};
  const double pad = 0.04 * (hi - lo);
  return {lo - pad, hi + pad};
}

std::string render(const Figure& figure, ImageFormat format) {
  cairo_surface_t* probe = cairo().image_surface_create(CAIRO_FORMAT_ARGB32, 1, 1);
  cairo_t* pcr = cairo().create(probe);
  cairo().select_font_face(pcr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  cairo().set_font_size(pcr, kFont);
  const Layout l = make_layout(pcr, figure);
  cairo().destroy(pcr);
  cairo().surface_destroy(probe);
  std::string out;
  if (format == ImageFormat::svg) {
    cairo_surface_t* s = cairo().svg_surface_create_for_stream(append, &out, l.width, l.height);
    cairo_t* cr = cairo().create(s);
    cairo().set_font_size(cr, kFont);
    draw_figure(cr, figure, l);
    cairo().destroy(cr);
    cairo().surface_finish(s);
    cairo().surface_destroy(s);
  } else {
    cairo_surface_t* s = cairo().image_surface_create(
        CAIRO_FORMAT_RGB24, static_cast<int>(2 * l.width), static_cast<int>(2 * l.height));
    cairo_t* cr = cairo().create(s);
    cairo().scale(cr, 2.0, 2.0);
    cairo().set_font_size(cr, kFont);
    draw_figure(cr, figure, l);
    cairo().destroy(cr);
    cairo().surface_write_to_png_stream(s, append, &out);
    cairo().surface_destroy(s);
  }
  return out;
}

bool write_figure(const Figure& figure, const std::string& path, std::string& error) {
  const auto format = format_for_path(path);
  if (!format) {
    error = path + ": unknown figure format, use .svg or .png";
    return false;
  }
  std::string bytes;
  try {
    bytes = render(figure, *format);
  } catch (const MissingLibrary& e) {
    error = path + ": " + e.what();
    return false;
  }
  return write_file_atomic(path, bytes, error);
}

}  // namespace mpg::report
