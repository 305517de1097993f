#pragma once
/// @file
/// Charts for the paper's figures, drawn by PLplot (Debian libplplot-dev) through its cairo PNG
/// device (`pngcairo`, Debian plplot-driver-cairo): axes with their units, a legend, lines,
/// points, shaded bands (a moving average's mean +/- one standard deviation), error ellipses with
/// labels. The same chart gives the same PNG bytes (same PLplot, cairo and fonts).
///
/// A Chart is a plain description; writePng() draws it. PLplot's state is global: the drawing
/// holds a process-wide lock, so charts may be written from several threads, one at a time.

#include <cstdint>
#include <functional>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

namespace rope::charts {

/// A colour, 8 bits per channel.
struct Rgb {
  std::uint8_t r = 0, g = 0, b = 0;
};

/// Colour `i` of a palette that stays distinguishable for colour-blind readers (Okabe and Ito,
/// "Color Universal Design", 2008), cycling after 8.
[[nodiscard]] Rgb paletteColor(std::size_t i);

/// A failed chart: bad data or options (names the field and the value), or PLplot or its
/// `pngcairo` device missing or failing.
class ChartError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

/// One axis. Without min/max the range covers every item drawn, with a 4% margin.
struct Axis {
  std::string label;  ///< with its unit, e.g. "delta (m)"
  std::optional<double> min;
  std::optional<double> max;
  bool log = false;  ///< logarithmic (base 10): every value on it must be > 0
};

/// Where the legend goes. kAuto (the default): the first corner, in the order top right, top
/// left, bottom right, bottom left, whose legend box touches no item drawn (chooseLegendCorner);
/// when every corner holds data, outside the plot area, below it (in as many columns as the
/// panel's width holds) or, when that leaves the plot too little height, right of it. A corner
/// named explicitly is used whatever lies under it.
enum class LegendPosition {
  kAuto,
  kTopRight,
  kTopLeft,
  kBottomRight,
  kBottomLeft,
  kBelow,  ///< outside, under the x axis's label
  kRight,  ///< outside, right of the plot area
  kNone
};

/// @throws ChartError from validate() when a size is outside [100, 8000] px, a font scale outside
///         (0, 10], or an axis range is empty or not finite.
struct ChartOptions {
  int width_px = 1200;
  int height_px = 800;
  std::string title;
  Axis x;
  Axis y;
  LegendPosition legend = LegendPosition::kAuto;
  double font_scale = 1.0;  ///< text size relative to the default (readable at the given size)
  /// A text panel: no axes, ticks or grid, only the title and the paragraphs (addParagraph).
  bool text_panel = false;
  void validate() const;
};

struct FigureOptions;

/// A rectangle in fractions of the plot area: x from 0 (left) to 1 (right), y from 0 (bottom)
/// to 1 (top).
struct PlotRect {
  double x0 = 0, y0 = 0, x1 = 0, y1 = 0;
};

/// Something drawn in the plot area, in fractions of it: points (each vertex), a polyline (its
/// segments) or a filled polygon (its outline and inside).
struct PlotShape {
  enum class Kind { kPoints, kPolyline, kPolygon } kind = Kind::kPoints;
  std::vector<double> x, y;
};

/// Whether `shape` has a vertex inside `box`, a segment crossing it or (a polygon) holds it.
[[nodiscard]] bool overlaps(const PlotRect& box, const PlotShape& shape);

/// The box of a legend `w` x `h` (fractions of the plot area) in `corner` (kTopRight, kTopLeft,
/// kBottomRight or kBottomLeft), `inset_x` and `inset_y` in from the plot area's edges.
/// @throws ChartError for another position.
[[nodiscard]] PlotRect legendBox(LegendPosition corner, double w, double h, double inset_x,
                                 double inset_y);

/// The legend placement of LegendPosition::kAuto: the first of top right, top left, bottom right
/// and bottom left whose legendBox, grown by `pad` on each side, overlaps none of `shapes`;
/// kBelow when there is none (the legend then goes outside the plot area).
[[nodiscard]] LegendPosition chooseLegendCorner(const std::vector<PlotShape>& shapes, double w,
                                                double h, double inset_x, double inset_y,
                                                double pad = 0.0);

/// The words of `text` (split at spaces) in lines no wider than `max_width` as `width_of`
/// measures them, greedily; every word is kept whole and in order (a word wider than max_width
/// alone on its line).
[[nodiscard]] std::vector<std::string> wrapWords(
    const std::string& text, double max_width,
    const std::function<double(const std::string&)>& width_of);

/// The width in pixels of `text` drawn `text_px` high by PLplot's pngcairo device, as charts
/// draw it. @throws ChartError when the device is missing.
[[nodiscard]] double textWidthPx(const std::string& text, double text_px);

/// `text` wrapped (wrapWords) to `width_px` as PLplot's pngcairo device measures text `text_px`
/// high: how a text panel lays out a paragraph. @throws ChartError when the device is missing.
[[nodiscard]] std::vector<std::string> wrapTextPx(const std::string& text, double width_px,
                                                  double text_px);

/// What a chart's drawing decided about its legend (Chart::legendLayout).
struct LegendLayout {
  LegendPosition position = LegendPosition::kNone;  ///< never kAuto
  PlotRect box;  ///< in fractions of the plot area (outside [0, 1] when outside it)
  std::vector<PlotShape> shapes;  ///< the items drawn, as the placement tested them
  int columns = 1;
};

/// A chart under construction. Items are drawn in this order whatever the order of the add
/// calls: bands, grid and axes, ellipses, points, lines, texts, legend. Items with an empty
/// label are left out of the legend.
class Chart {
 public:
  /// @throws ChartError when `options` is invalid.
  explicit Chart(ChartOptions options);

  /// A polyline through (x[i], y[i]). @throws ChartError unless x and y have the same size >= 2
  /// and hold finite values; `width` in (0, 20].
  void addLine(std::string label, std::vector<double> x, std::vector<double> y, Rgb color,
               double width = 2.0);
  /// Dots at (x[i], y[i]), `size` relative to the text height (0, 10]. @throws ChartError as
  /// addLine (one point is enough).
  void addPoints(std::string label, std::vector<double> x, std::vector<double> y, Rgb color,
                 double size = 0.6);
  /// The area between lo(x) and hi(x), drawn with opacity `alpha` in (0, 1].
  /// @throws ChartError unless x, lo, hi have the same size >= 2, finite, lo <= hi.
  void addBand(std::string label, std::vector<double> x, std::vector<double> lo,
               std::vector<double> hi, Rgb color, double alpha = 0.25);
  /// An ellipse centred at (cx, cy) with semi-axes a (along angle_rad from the x axis, in data
  /// units) and b, outlined and filled with opacity `alpha` in [0, 1]; `text` is written next
  /// to it (e.g. an iteration count). @throws ChartError on non-finite values or a, b < 0.
  void addEllipse(std::string label, double cx, double cy, double a, double b, double angle_rad,
                  Rgb color, std::string text = "", double alpha = 0.15);

  /// `text` written at (x, y) (data units), left-aligned, in `color`. @throws ChartError on a
  /// non-finite point.
  void addText(double x, double y, std::string text, Rgb color = {0, 0, 0});

  /// A paragraph of a text panel (ChartOptions::text_panel), below the ones added before it with
  /// `space_before` line heights between: wrapped at spaces to the panel's width, every word
  /// kept. When the paragraphs do not fit the panel's height their text is made smaller until
  /// they do. @throws ChartError on a chart that is not a text panel.
  void addParagraph(std::string text, Rgb color = {0, 0, 0}, double space_before = 0.0);

  /// Draws the chart into the PNG file `path` (width_px x height_px, 8-bit RGB or RGBA).
  /// The file is written by PLplot under that name: to write an output whole or not at all, pass
  /// a temporary (rope::sim::writeFileAtomicallyByName).
  /// @throws ChartError when the pngcairo device is missing or nothing was written.
  void writePng(const std::string& path) const;

  /// Where writePng puts the legend (drawn on a scratch page of the chart's size) and the items
  /// it was placed against. @throws ChartError as writePng.
  [[nodiscard]] LegendLayout legendLayout() const;

  [[nodiscard]] const ChartOptions& options() const { return options_; }

 private:
  friend class PlotDrawing;  // draws a plot panel's items (charts/src/chart_draw.h)
  friend void writeFigurePng(const std::string& path, const std::vector<Chart>& panels,
                             const FigureOptions& options);
  // Draws into the box [bx0, bx1] x [by0, by1] of the open PLplot page (fractions of it); the
  // legend's placement into `legend` when given.
  void draw(double bx0, double bx1, double by0, double by1, int page_w_px, int page_h_px,
            LegendLayout* legend = nullptr) const;
  void drawTextPanel(double bx0, double bx1, double by0, double by1, int page_w_px,
                     int page_h_px) const;
  void requirePlot(const std::string& what) const;
  struct Item {
    enum class Kind { kLine, kPoints, kBand, kEllipse, kText, kParagraph } kind;
    std::string label;
    std::vector<double> x, y, y2;  // band: y = lo, y2 = hi; ellipse: its outline in x, y
    Rgb color;
    double width = 2.0;  // line width, point size; a paragraph's space before (line heights)
    double alpha = 1.0;
    std::string text;  // ellipse label, text, paragraph
  };
  void check(const std::string& what, const std::vector<double>& x, const std::vector<double>& y,
             std::size_t min_size) const;
  ChartOptions options_;
  std::vector<Item> items_;
};

/// A page of several charts side by side (row-major), with a title above and a footer below
/// (e.g. the stamp: commit, host, date). Each chart's own width_px and height_px are ignored.
/// @throws ChartError from validate() when a size is outside [100, 12000] px, columns outside
///         [1, 16] or the font scale outside (0, 10].
struct FigureOptions {
  int width_px = 2400;
  int height_px = 800;
  int columns = 3;
  std::string title;
  std::string footer;
  double font_scale = 1.0;
  void validate() const;
};

/// Draws `panels` on one PNG page of options.width_px x options.height_px, written to `path`
/// by PLplot (see Chart::writePng for writing it whole).
/// @throws ChartError on invalid options, no panel, or as Chart::writePng.
void writeFigurePng(const std::string& path, const std::vector<Chart>& panels,
                    const FigureOptions& options);

}  // namespace rope::charts
