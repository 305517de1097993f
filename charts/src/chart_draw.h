#pragma once
// How a plot panel is drawn (Chart::draw): its data range and viewport, the legend placed against
// what is drawn, then bands, grid and axes, the items and the legend, in that order. Internal to
// the library (charts/src).

#include "rope/charts/chart.h"

#include <plplot.h>

#include <string>
#include <vector>

namespace rope::charts {

/// One plot panel of a chart, drawn into the box [bx0, bx1] x [by0, by1] of the open PLplot page
/// (fractions of it). The constructor sets the colours, the text size and the viewport.
class PlotDrawing {
 public:
  PlotDrawing(const Chart& chart, double bx0, double bx1, double by0, double by1, int page_w_px,
              int page_h_px);

  /// Places the legend and draws everything; the legend's placement into `legend_out` when given.
  void draw(LegendLayout* legend_out);

  /// cmap0: 0 background, 1 text and axes, 2 grid, 3.. the items (bands with their opacity).
  static void setColors(const std::vector<Chart::Item>& items);

 private:
  using Item = Chart::Item;

  // The legend's entries: one per labelled item, in the order they were added.
  struct LegendEntries {
    std::vector<PLINT> opt, text_colors, box_colors, box_patterns, line_colors, line_styles,
        symbol_colors, symbol_numbers;
    std::vector<PLFLT> box_scales, box_line_widths, line_widths, symbol_scales;
    std::vector<const char*> texts, symbols;
  };

  [[nodiscard]] double tx(double v) const;
  [[nodiscard]] double ty(double v) const;
  [[nodiscard]] std::vector<PLFLT> pts(const std::vector<double>& v, bool is_x) const;
  void text(double k) const;

  void findRange();
  void setViewport();
  void collectLegend();
  void legend(PLINT flags, PLINT position, double x, double y, int columns, double& w,
              double& h) const;
  void legendMm(int columns, double& w_mm, double& h_mm) const;
  [[nodiscard]] std::vector<PlotShape> drawnShapes() const;
  void placeLegend(LegendLayout& placed);
  void fitBelow(LegendLayout& placed, double& w_mm, double& h_mm);
  void drawBands() const;
  void drawAxes() const;
  void drawItems() const;
  void drawEllipse(const Item& it, PLINT c, std::vector<PLFLT>& px, std::vector<PLFLT>& py) const;
  void drawLegend(const LegendLayout& placed) const;

  const std::vector<Item>& items_;
  const ChartOptions& options_;
  double bx0_, bx1_, by0_, by1_;
  int page_h_px_;
  bool lx_, ly_;
  // The data range, in plotted (log10 where asked) coordinates.
  double x0_ = 0, x1_ = 0, y0_ = 0, y1_ = 0;
  double text_px_;
  // The character height and the page's size, in mm.
  double ch_ = 0, pw_ = 0, ph_ = 0;
  // The viewport, in fractions of the page.
  double vx0_ = 0, vx1_ = 0, vy0_ = 0, vy1_ = 0;
  LegendEntries entries_;
  PLINT n_legend_ = 0;
  double sample_mm_ = 0;     // the legend's line, box or symbol
  double legend_scale_ = 1;  // pllegend's text height, a scale of the default
  // Inside the plot area, off its sides; below the x axis (under its tick labels and its label);
  // the gap to a legend right of the plot.
  double inset_x_mm_ = 0, inset_y_mm_ = 0, below_mm_ = 0, gap_mm_ = 0;
};

}  // namespace rope::charts
