// SPDX-License-Identifier: Apache-2.0
// The one plotting layer of mpg (report/): a figure of panels (axes with ticks, units and a
// title), a shared legend, the Okabe-Ito colour-blind-safe palette, and the primitives line,
// band, markers, bars, horizontal and vertical lines and a heat map; drawn through cairo to SVG
// or PNG. Every figure the driver writes (report/figures.hpp) is a Figure rendered here.
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

namespace mpg::report {

/// A colour, each channel in [0, 1].
struct Rgb {
  double r = 0, g = 0, b = 0;
};

/// The Okabe-Ito palette (Okabe & Ito 2008) without black: 7 colours told apart under every
/// common colour-vision deficiency; index taken modulo 7. A negative index is grey.
Rgb palette(int index);

enum class SeriesKind {
  line,     ///< polyline through (x, y)
  band,     ///< filled area between y_low and y over x (translucent)
  markers,  ///< a circle at every (x, y)
  bars,     ///< a bar from 0 to y centred at every x, `width` data units wide
  hline,    ///< a horizontal line across the panel at every y
  vline,    ///< a vertical line across the panel at every x
};

/// One data series of a panel. Coordinates are in data units (the panel's axis units).
struct Series {
  SeriesKind kind = SeriesKind::line;
  std::string label;  ///< legend entry; empty: not in the legend
  int colour = 0;     ///< palette index (palette())
  std::vector<double> x, y, y_low;
  bool dashed = false;
  double width = 1.5;  ///< line width (pt), marker radius (pt) or bar width (data units)
};

/// A matrix drawn as coloured cells (row 0 at the top), white (0) to blue (1) over
/// [v_min, v_max]; NaN cells are hatched grey. Panel x is the column, y the row.
struct Heatmap {
  int rows = 0, cols = 0;
  std::vector<double> values;  ///< row-major, rows * cols
  std::vector<bool> outlined;  ///< row-major; true: a thick black frame around the cell
  std::vector<std::string> row_labels, col_labels;
  double v_min = 0.0, v_max = 1.0;
  std::string value_label;     ///< colour bar caption, with units
  std::optional<double> mark;  ///< a value marked on the colour bar (e.g. epsilon)
  std::string mark_label;
  bool annotate = true;  ///< print each value in its cell
};

/// One panel: labelled axes with ticks around its series (or one heat map).
struct Axes {
  std::string title;
  std::string x_label, y_label;  ///< with units, e.g. "phase z (1)"
  std::vector<Series> series;
  std::optional<Heatmap> heatmap;
  std::optional<std::pair<double, double>> x_range, y_range;  ///< default: the data, padded
  std::vector<std::string> x_categories;  ///< if set: category ticks at x = 0, 1, ...
};

/// Panels in a grid of `columns`, a title on top and one legend (every labelled series of
/// every panel, once per label and colour) on the right.
struct Figure {
  std::string title;
  int columns = 1;
  double panel_width = 320, panel_height = 200;  ///< of each panel's plotting area, in pt
  std::vector<Axes> axes;
};

/// The size of a Figure's smallest text (tick and axis labels, legend, heat map values), pt;
/// titles are larger. An SVG figure's user unit is 1 pt.
inline constexpr double kFontSize = 10;

enum class ImageFormat { svg, png };

/// The format named by the file's extension (.svg, .png), SVG for the standard output (`-`,
/// /dev/stdout); nullopt for any other.
std::optional<ImageFormat> format_for_path(const std::string& path);

/// The axis range a panel is drawn with: the given one, or the data (and 0 for bars) padded by
/// 4 % on each side. `x_axis` false: the y axis. For a heat map: [-0.5, n - 0.5].
std::pair<double, double> axis_range(const Axes& axes, bool x_axis);

/// The figure's bytes as an SVG document or a PNG image (twice the pt size in pixels). Opens
/// cairo at the first figure; throws MissingLibrary (report/shared_library.hpp) if it cannot.
std::string render(const Figure& figure, ImageFormat format);

/// Renders in the format of the path's extension and writes it atomically. Returns false and
/// sets `error` for an unknown extension ("PATH: unknown figure format, use .svg or .png"), a
/// cairo that cannot be loaded ("PATH: drawing a figure needs libcairo.so.2, …") or a failed
/// write.
bool write_figure(const Figure& figure, const std::string& path, std::string& error);

}  // namespace mpg::report
