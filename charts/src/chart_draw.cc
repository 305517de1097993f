#include "chart_draw.h"

#include "plplot_page.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace rope::charts {

using detail::fail;
using detail::num;
using detail::pageMetrics;
using detail::setTextPx;
using detail::stringMm;
using detail::textScale;
using detail::wrapMm;

PlotDrawing::PlotDrawing(const Chart& chart, double bx0, double bx1, double by0, double by1,
                         int page_w_px, int page_h_px)
    : items_(chart.items_),
      options_(chart.options_),
      bx0_(bx0),
      bx1_(bx1),
      by0_(by0),
      by1_(by1),
      page_h_px_(page_h_px),
      lx_(options_.x.log),
      ly_(options_.y.log),
      // Text in proportion to the panel: 2% of the geometric mean of its sides (16 px on
      // 1200 x 800).
      text_px_(0.026 * options_.font_scale *
               std::sqrt((bx1 - bx0) * page_w_px * (by1 - by0) * page_h_px)) {
  findRange();
  setColors(items_);
  setViewport();
  collectLegend();
}

double PlotDrawing::tx(double v) const { return lx_ ? std::log10(v) : v; }
double PlotDrawing::ty(double v) const { return ly_ ? std::log10(v) : v; }

std::vector<PLFLT> PlotDrawing::pts(const std::vector<double>& v, bool is_x) const {
  std::vector<PLFLT> out(v.size());
  for (std::size_t i = 0; i < v.size(); ++i) out[i] = is_x ? tx(v[i]) : ty(v[i]);
  return out;
}

void PlotDrawing::text(double k) const { setTextPx(k * text_px_, page_h_px_); }

// The items' range with a 4% margin, or the axes' limits where given.
void PlotDrawing::findRange() {
  double x0 = std::numeric_limits<double>::infinity(), x1 = -x0, y0 = x0, y1 = -x0;
  for (const auto& it : items_) {
    for (std::size_t i = 0; i < it.x.size(); ++i) {
      x0 = std::min(x0, tx(it.x[i]));
      x1 = std::max(x1, tx(it.x[i]));
      y0 = std::min(y0, ty(it.y[i]));
      y1 = std::max(y1, ty(it.y[i]));
      if (!it.y2.empty()) {
        y0 = std::min(y0, ty(it.y2[i]));
        y1 = std::max(y1, ty(it.y2[i]));
      }
    }
  }
  if (!std::isfinite(x0)) {  // nothing to draw: [0, 1]
    x0 = y0 = 0.0;
    x1 = y1 = 1.0;
  }
  const auto pad = [](double& lo, double& hi) {
    const double span = hi - lo;
    const double m = span > 0.0 ? 0.04 * span : std::max(0.5, 0.04 * std::abs(lo));
    lo -= m;
    hi += m;
  };
  pad(x0, x1);
  pad(y0, y1);
  if (options_.x.min) x0 = tx(*options_.x.min);
  if (options_.x.max) x1 = tx(*options_.x.max);
  if (options_.y.min) y0 = ty(*options_.y.min);
  if (options_.y.max) y1 = ty(*options_.y.max);
  if (!(x0 < x1) || !(y0 < y1)) {
    fail("range", num(x0) + ".." + num(x1) + ", " + num(y0) + ".." + num(y1),
         "the axis limits leave no range to draw");
  }
  x0_ = x0;
  x1_ = x1;
  y0_ = y0;
  y1_ = y1;
}

void PlotDrawing::setColors(const std::vector<Item>& items) {
  plscmap0n(static_cast<PLINT>(3 + items.size()));
  plscol0a(0, 255, 255, 255, 1.0);
  plscol0a(1, 0, 0, 0, 1.0);
  plscol0a(2, 215, 215, 215, 1.0);
  for (std::size_t i = 0; i < items.size(); ++i) {
    const auto& c = items[i].color;
    const double a = items[i].kind == Item::Kind::kBand ? items[i].alpha : 1.0;
    plscol0a(static_cast<PLINT>(3 + i), c.r, c.g, c.b, a);
  }
}

// Margins in character heights: y tick labels and label on the left, x ticks and label below.
void PlotDrawing::setViewport() {
  text(1.0);
  pageMetrics(ch_, pw_, ph_);
  vx0_ = bx0_ + 7.0 * ch_ / pw_;
  vx1_ = bx1_ - 1.5 * ch_ / pw_;
  vy0_ = by0_ + 4.2 * ch_ / ph_;
  vy1_ = by1_ - (options_.title.empty() ? 1.0 : 2.8) * ch_ / ph_;
  plvpor(vx0_, vx1_, vy0_, vy1_);
  plwind(x0_, x1_, y0_, y1_);
  inset_x_mm_ = 0.6 * ch_;
  inset_y_mm_ = 0.6 * ch_;
  below_mm_ = 3.9 * ch_;
  gap_mm_ = 0.8 * ch_;
}

void PlotDrawing::collectLegend() {
  LegendEntries& e = entries_;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const auto& it = items_[i];
    if (it.label.empty()) continue;
    const auto c = static_cast<PLINT>(3 + i);
    e.opt.push_back(it.kind == Item::Kind::kBand     ? PL_LEGEND_COLOR_BOX
                    : it.kind == Item::Kind::kPoints ? PL_LEGEND_SYMBOL
                                                     : PL_LEGEND_LINE);
    e.text_colors.push_back(1);
    e.texts.push_back(it.label.c_str());
    e.box_colors.push_back(c);
    e.box_patterns.push_back(0);
    e.box_scales.push_back(0.9);
    e.box_line_widths.push_back(1.0);
    e.line_colors.push_back(c);
    e.line_styles.push_back(1);
    e.line_widths.push_back(it.kind == Item::Kind::kLine ? it.width : 1.5);
    e.symbol_colors.push_back(c);
    e.symbol_scales.push_back(it.kind == Item::Kind::kPoints ? 2.0 * it.width : 1.0);
    e.symbol_numbers.push_back(1);
    e.symbols.push_back("•");
  }
  // pllegend sets its text height itself, as a scale of the default.
  legend_scale_ = textScale(0.9 * text_px_, page_h_px_);
  for (auto& v : e.symbol_scales) v *= legend_scale_;
  n_legend_ = static_cast<PLINT>(e.opt.size());
  sample_mm_ = 3.0 * ch_;
}

// The legend drawn at `position` (PLplot's bits) with `x`, `y` offsets in viewport fractions,
// in `columns` columns; `flags` 0 draws nothing but text, to measure it off the page.
void PlotDrawing::legend(PLINT flags, PLINT position, double x, double y, int columns, double& w,
                         double& h) const {
  const LegendEntries& e = entries_;
  const double vpw_mm = (vx1_ - vx0_) * pw_;
  const PLINT rows = (n_legend_ + columns - 1) / columns;
  pllegend(&w, &h, flags, position, x, y, sample_mm_ / vpw_mm, 0, 1, 1, rows, columns, n_legend_,
           e.opt.data(), 1.0, legend_scale_, 2.0, 0.0, e.text_colors.data(), e.texts.data(),
           e.box_colors.data(), e.box_patterns.data(), e.box_scales.data(),
           e.box_line_widths.data(), e.line_colors.data(), e.line_styles.data(),
           e.line_widths.data(), e.symbol_colors.data(), e.symbol_scales.data(),
           e.symbol_numbers.data(), e.symbols.data());
}

// The legend's size in mm, measured by drawing it far right of the page (nothing reaches the PNG).
void PlotDrawing::legendMm(int columns, double& w_mm, double& h_mm) const {
  double w = 0, h = 0;
  legend(0, PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 1000.0, 0.0, columns, w, h);
  w_mm = w * (vx1_ - vx0_) * pw_;
  h_mm = h * (vy1_ - vy0_) * ph_;
}

// What is drawn, in fractions of the plot area, as the legend is placed against it.
std::vector<PlotShape> PlotDrawing::drawnShapes() const {
  const auto fx = [&](double v) { return (tx(v) - x0_) / (x1_ - x0_); };
  const auto fy = [&](double v) { return (ty(v) - y0_) / (y1_ - y0_); };
  std::vector<PlotShape> shapes;
  for (const auto& it : items_) {
    PlotShape s;
    if (it.kind == Item::Kind::kText) {
      text(0.8);
      const double w = stringMm(it.text) / ((vx1_ - vx0_) * pw_);
      const double h = 0.5 * ch_ / ((vy1_ - vy0_) * ph_);
      text(1.0);
      const double x = fx(it.x[0]), y = fy(it.y[0]);
      shapes.push_back(
          {PlotShape::Kind::kPolygon, {x, x + w, x + w, x}, {y - h, y - h, y + h, y + h}});
      continue;
    }
    s.kind = it.kind == Item::Kind::kPoints ? PlotShape::Kind::kPoints
             : it.kind == Item::Kind::kLine ? PlotShape::Kind::kPolyline
                                            : PlotShape::Kind::kPolygon;
    for (std::size_t i = 0; i < it.x.size(); ++i) {
      s.x.push_back(fx(it.x[i]));
      s.y.push_back(fy(it.y[i]));
    }
    if (it.kind == Item::Kind::kBand) {  // back along the upper edge
      for (std::size_t i = it.x.size(); i-- > 0;) {
        s.x.push_back(fx(it.x[i]));
        s.y.push_back(fy(it.y2[i]));
      }
    }
    shapes.push_back(std::move(s));
  }
  return shapes;
}

// Below the plot: as many columns as the panel's width holds; right of the plot instead when
// below leaves it less than 45% of the panel's height. pllegend centres it under the plot area,
// which sits right of the panel's centre.
void PlotDrawing::fitBelow(LegendLayout& placed, double& w_mm, double& h_mm) {
  const double centre = 0.5 * (vx0_ + vx1_);
  const double panel_w_mm = 2.0 * std::min(centre - bx0_, bx1_ - centre) * pw_ - 1.0 * ch_;
  int columns = n_legend_;
  for (; columns > 1; --columns) {
    legendMm(columns, w_mm, h_mm);
    if (w_mm <= panel_w_mm) break;
  }
  if (columns == 1) legendMm(1, w_mm, h_mm);
  const double new_vy0 = vy0_ + (h_mm + 0.5 * ch_) / ph_;
  if ((vy1_ - new_vy0) >= 0.45 * (by1_ - by0_) && w_mm <= panel_w_mm) {
    vy0_ = new_vy0;
    placed.columns = columns;
  } else {
    placed.position = LegendPosition::kRight;
  }
}

// Where the legend goes (a corner clear of the items, below or right of the plot), the viewport
// shrunk to make room outside the plot area.
void PlotDrawing::placeLegend(LegendLayout& placed) {
  if (n_legend_ <= 0 || options_.legend == LegendPosition::kNone) return;
  double w_mm = 0, h_mm = 0;
  legendMm(1, w_mm, h_mm);
  const double vpw = (vx1_ - vx0_) * pw_, vph = (vy1_ - vy0_) * ph_;
  placed.position = options_.legend;
  if (placed.position == LegendPosition::kAuto) {
    placed.position = chooseLegendCorner(placed.shapes, w_mm / vpw, h_mm / vph, inset_x_mm_ / vpw,
                                         inset_y_mm_ / vph, 0.3 * ch_ / vph);
  }
  if (placed.position == LegendPosition::kBelow) fitBelow(placed, w_mm, h_mm);
  if (placed.position == LegendPosition::kRight) {
    legendMm(1, w_mm, h_mm);
    placed.columns = 1;
    vx1_ = std::max(vx0_ + 0.3 * (bx1_ - bx0_), vx1_ - (w_mm + gap_mm_) / pw_);
  }
  const double new_vpw = (vx1_ - vx0_) * pw_, new_vph = (vy1_ - vy0_) * ph_;
  const double w = w_mm / new_vpw, h = h_mm / new_vph;
  switch (placed.position) {
    case LegendPosition::kBelow: {
      const double top = -below_mm_ / new_vph;
      placed.box = {0.5 - 0.5 * w, top - h, 0.5 + 0.5 * w, top};
      break;
    }
    case LegendPosition::kRight: {
      const double left = 1.0 + gap_mm_ / new_vpw;
      placed.box = {left, 0.5 - 0.5 * h, left + w, 0.5 + 0.5 * h};
      break;
    }
    default:
      placed.box = legendBox(placed.position, w, h, inset_x_mm_ / new_vpw, inset_y_mm_ / new_vph);
  }
  plvpor(vx0_, vx1_, vy0_, vy1_);
  plwind(x0_, x1_, y0_, y1_);
}

// Bands first, under everything.
void PlotDrawing::drawBands() const {
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const auto& it = items_[i];
    if (it.kind != Item::Kind::kBand) continue;
    std::vector<PLFLT> px = pts(it.x, true), py = pts(it.y2, false);
    const auto back_x = pts(it.x, true);
    const auto lo = pts(it.y, false);
    for (std::size_t k = back_x.size(); k-- > 0;) {
      px.push_back(back_x[k]);
      py.push_back(lo[k]);
    }
    plcol0(static_cast<PLINT>(3 + i));
    plfill(static_cast<PLINT>(px.size()), px.data(), py.data());
  }
}

// Grid, then the axes with their labels, and the title.
void PlotDrawing::drawAxes() const {
  const std::string xopt = std::string("bcnst") + (lx_ ? "l" : "");
  const std::string yopt = std::string("bcnstv") + (ly_ ? "l" : "");
  plwidth(1.0);
  plcol0(2);
  plbox(lx_ ? "gl" : "g", 0.0, 0, ly_ ? "gl" : "g", 0.0, 0);
  plcol0(1);
  plwidth(1.5);
  plbox(xopt.c_str(), 0.0, 0, yopt.c_str(), 0.0, 0);
  plmtex("b", 2.7, 0.5, 0.5, options_.x.label.c_str());
  plmtex("l", 5.2, 0.5, 0.5, options_.y.label.c_str());
  if (!options_.title.empty()) {
    text(1.15);
    plmtex("t", 1.0, 0.5, 0.5, options_.title.c_str());
    text(1.0);
  }
}

// Filled (when alpha > 0) and outlined, its text right of its rightmost point.
void PlotDrawing::drawEllipse(const Item& it, PLINT c, std::vector<PLFLT>& px,
                              std::vector<PLFLT>& py) const {
  if (it.alpha > 0.0) {
    plscol0a(c, it.color.r, it.color.g, it.color.b, it.alpha);
    plcol0(c);
    plfill(static_cast<PLINT>(px.size()), px.data(), py.data());
    plscol0a(c, it.color.r, it.color.g, it.color.b, 1.0);
    plcol0(c);
  }
  plwidth(it.width);
  plline(static_cast<PLINT>(px.size()), px.data(), py.data());
  if (!it.text.empty()) {
    const auto k = static_cast<std::size_t>(std::max_element(px.begin(), px.end()) - px.begin());
    text(0.8);
    plptex(px[k] + 0.008 * (x1_ - x0_), py[k], 1.0, 0.0, 0.0, it.text.c_str());
    text(1.0);
  }
}

// Ellipses, points, lines, then texts.
void PlotDrawing::drawItems() const {
  for (const auto kind :
       {Item::Kind::kEllipse, Item::Kind::kPoints, Item::Kind::kLine, Item::Kind::kText}) {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      const auto& it = items_[i];
      if (it.kind != kind) continue;
      auto px = pts(it.x, true);
      auto py = pts(it.y, false);
      const auto c = static_cast<PLINT>(3 + i);
      plcol0(c);
      if (kind == Item::Kind::kEllipse) {
        drawEllipse(it, c, px, py);
      } else if (kind == Item::Kind::kLine) {
        plwidth(it.width);
        plline(static_cast<PLINT>(px.size()), px.data(), py.data());
      } else if (kind == Item::Kind::kPoints) {
        text(2.0 * it.width);
        plstring(static_cast<PLINT>(px.size()), px.data(), py.data(), "•");
        text(1.0);
      } else {
        text(0.8);
        plptex(px[0], py[0], 1.0, 0.0, 0.0, it.text.c_str());
        text(1.0);
      }
    }
  }
}

void PlotDrawing::drawLegend(const LegendLayout& placed) const {
  if (placed.position == LegendPosition::kNone) return;
  PLINT position = PL_POSITION_INSIDE;
  double x = inset_x_mm_ / ((vx1_ - vx0_) * pw_), y = inset_y_mm_ / ((vy1_ - vy0_) * ph_);
  switch (placed.position) {
    case LegendPosition::kTopRight:
      position |= PL_POSITION_TOP | PL_POSITION_RIGHT;
      break;
    case LegendPosition::kTopLeft:
      position |= PL_POSITION_TOP | PL_POSITION_LEFT;
      break;
    case LegendPosition::kBottomRight:
      position |= PL_POSITION_BOTTOM | PL_POSITION_RIGHT;
      break;
    case LegendPosition::kBottomLeft:
      position |= PL_POSITION_BOTTOM | PL_POSITION_LEFT;
      break;
    case LegendPosition::kBelow:
      position = PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM;
      x = 0.0;
      y = below_mm_ / ((vy1_ - vy0_) * ph_);
      break;
    case LegendPosition::kRight:
      position = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT;
      x = gap_mm_ / ((vx1_ - vx0_) * pw_);
      y = 0.0;
      break;
    default:
      break;
  }
  double w = 0, h = 0;
  legend(PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, x, y, placed.columns, w, h);
}

void PlotDrawing::draw(LegendLayout* legend_out) {
  LegendLayout placed;
  placed.shapes = drawnShapes();
  placeLegend(placed);
  drawBands();
  drawAxes();
  drawItems();
  drawLegend(placed);
  if (legend_out != nullptr) *legend_out = std::move(placed);
}

void Chart::draw(double bx0, double bx1, double by0, double by1, int page_w_px, int page_h_px,
                 LegendLayout* legend_out) const {
  if (options_.text_panel) {
    drawTextPanel(bx0, bx1, by0, by1, page_w_px, page_h_px);
    if (legend_out != nullptr) *legend_out = {};
    return;
  }
  PlotDrawing(*this, bx0, bx1, by0, by1, page_w_px, page_h_px).draw(legend_out);
}

// A text panel: the title, then the paragraphs at the largest text, down to a third, that fits.
void Chart::drawTextPanel(double bx0, double bx1, double by0, double by1, int page_w_px,
                          int page_h_px) const {
  PlotDrawing::setColors(items_);  // paragraphs are opaque
  const double text_px =
      0.026 * options_.font_scale * std::sqrt((bx1 - bx0) * page_w_px * (by1 - by0) * page_h_px);
  const auto text = [&](double k) { setTextPx(k * text_px, page_h_px); };
  text(1.0);
  double ch = 0, pw = 0, ph = 0;
  pageMetrics(ch, pw, ph);
  const double vx0 = bx0 + 1.2 * ch / pw, vx1 = bx1 - 1.2 * ch / pw;
  const double vy0 = by0 + 0.8 * ch / ph;
  const double vy1 = by1 - (options_.title.empty() ? 0.8 : 2.8) * ch / ph;
  plvpor(vx0, vx1, vy0, vy1);
  plwind(0.0, 1.0, 0.0, 1.0);
  plcol0(1);
  if (!options_.title.empty()) {
    text(1.15);
    plmtex("t", 1.0, 0.5, 0.5, options_.title.c_str());
  }
  const double width_mm = (vx1 - vx0) * pw, height_mm = (vy1 - vy0) * ph;
  // The largest text, down to a third of the panel's size, at which every paragraph fits.
  double k = 1.0;
  std::vector<std::vector<std::string>> lines;
  double line_mm = 0.0;
  for (;; k *= 0.94) {
    text(k);
    double c = 0, w = 0, h = 0;
    pageMetrics(c, w, h);
    line_mm = 1.45 * c;
    lines.clear();
    double total = 0.0;
    for (const auto& it : items_) {
      lines.push_back(wrapMm(it.text, width_mm));
      total += (it.width + static_cast<double>(lines.back().size())) * line_mm;
    }
    if (total <= height_mm || k < 0.34) break;
  }
  double y_mm = 0.0;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    y_mm += items_[i].width * line_mm;
    plcol0(static_cast<PLINT>(3 + i));
    for (const auto& line : lines[i]) {
      // plptex's reference point is the middle of the text's height.
      plptex(0.0, 1.0 - (y_mm + 0.5 * line_mm) / height_mm, 1.0, 0.0, 0.0, line.c_str());
      y_mm += line_mm;
    }
  }
}

}  // namespace rope::charts
