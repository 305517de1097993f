#include "rope/charts/chart.h"

#include "plplot_page.h"

#include <plplot.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <mutex>
#include <numbers>
#include <sstream>

namespace rope::charts {

using detail::drawPage;
using detail::fail;
using detail::num;
using detail::onScratchPage;
using detail::pageMetrics;
using detail::plplotMutex;
using detail::setTextPx;
using detail::stringMm;
using detail::wrapMm;

Rgb paletteColor(std::size_t i) {
  // Okabe-Ito: blue, vermillion, bluish green, orange, reddish purple, sky blue, yellow, black.
  static constexpr std::array<Rgb, 8> kColors = {{{0, 114, 178},
                                                  {213, 94, 0},
                                                  {0, 158, 115},
                                                  {230, 159, 0},
                                                  {204, 121, 167},
                                                  {86, 180, 233},
                                                  {240, 228, 66},
                                                  {0, 0, 0}}};
  return kColors[i % kColors.size()];
}

bool overlaps(const PlotRect& b, const PlotShape& s) {
  const std::size_t n = std::min(s.x.size(), s.y.size());
  const auto inside = [&](double x, double y) {
    return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1;
  };
  for (std::size_t i = 0; i < n; ++i) {
    if (inside(s.x[i], s.y[i])) return true;
  }
  if (s.kind == PlotShape::Kind::kPoints || n < 2) return false;
  // A segment crossing the box with neither end inside (Liang-Barsky clipping).
  const auto crosses = [&](double ax, double ay, double bx, double by) {
    double t0 = 0.0, t1 = 1.0;
    const double dx = bx - ax, dy = by - ay;
    const std::array<double, 4> p{-dx, dx, -dy, dy};
    const std::array<double, 4> q{ax - b.x0, b.x1 - ax, ay - b.y0, b.y1 - ay};
    for (std::size_t k = 0; k < 4; ++k) {
      if (p[k] == 0.0) {
        if (q[k] < 0.0) return false;
        continue;
      }
      const double t = q[k] / p[k];
      if (p[k] < 0.0) {
        t0 = std::max(t0, t);
      } else {
        t1 = std::min(t1, t);
      }
      if (t0 > t1) return false;
    }
    return true;
  };
  const bool closed = s.kind == PlotShape::Kind::kPolygon;
  for (std::size_t i = 0; i + 1 < n + (closed ? 1 : 0); ++i) {
    const std::size_t j = (i + 1) % n;
    if (crosses(s.x[i], s.y[i], s.x[j], s.y[j])) return true;
  }
  if (!closed) return false;
  // The box inside the polygon: its centre inside (even-odd rule).
  const double cx = 0.5 * (b.x0 + b.x1), cy = 0.5 * (b.y0 + b.y1);
  bool in = false;
  for (std::size_t i = 0, j = n - 1; i < n; j = i++) {
    if ((s.y[i] > cy) != (s.y[j] > cy) &&
        cx < (s.x[j] - s.x[i]) * (cy - s.y[i]) / (s.y[j] - s.y[i]) + s.x[i]) {
      in = !in;
    }
  }
  return in;
}

PlotRect legendBox(LegendPosition corner, double w, double h, double inset_x, double inset_y) {
  switch (corner) {
    case LegendPosition::kTopRight:
      return {1.0 - inset_x - w, 1.0 - inset_y - h, 1.0 - inset_x, 1.0 - inset_y};
    case LegendPosition::kTopLeft:
      return {inset_x, 1.0 - inset_y - h, inset_x + w, 1.0 - inset_y};
    case LegendPosition::kBottomRight:
      return {1.0 - inset_x - w, inset_y, 1.0 - inset_x, inset_y + h};
    case LegendPosition::kBottomLeft:
      return {inset_x, inset_y, inset_x + w, inset_y + h};
    default:
      break;
  }
  throw ChartError("chart: legendBox: not a corner");
}

LegendPosition chooseLegendCorner(const std::vector<PlotShape>& shapes, double w, double h,
                                  double inset_x, double inset_y, double pad) {
  for (const auto corner : {LegendPosition::kTopRight, LegendPosition::kTopLeft,
                            LegendPosition::kBottomRight, LegendPosition::kBottomLeft}) {
    PlotRect b = legendBox(corner, w, h, inset_x, inset_y);
    // A legend wider or taller than the plot area cannot sit inside it.
    if (b.x0 < 0.0 || b.y0 < 0.0 || b.x1 > 1.0 || b.y1 > 1.0) continue;
    b = {b.x0 - pad, b.y0 - pad, b.x1 + pad, b.y1 + pad};
    const bool clear = std::none_of(shapes.begin(), shapes.end(),
                                    [&](const PlotShape& s) { return overlaps(b, s); });
    if (clear) return corner;
  }
  return LegendPosition::kBelow;
}

std::vector<std::string> wrapWords(const std::string& text, double max_width,
                                   const std::function<double(const std::string&)>& width_of) {
  std::vector<std::string> lines;
  std::istringstream words(text);
  std::string word, line;
  while (words >> word) {
    const std::string longer = line.empty() ? word : line + " " + word;
    if (line.empty() || width_of(longer) <= max_width) {
      line = longer;
    } else {
      lines.push_back(line);
      line = word;
    }
  }
  if (!line.empty()) lines.push_back(line);
  return lines;
}

void ChartOptions::validate() const {
  if (width_px < 100 || width_px > 8000)
    fail("width_px", std::to_string(width_px), "must be in [100, 8000]");
  if (height_px < 100 || height_px > 8000)
    fail("height_px", std::to_string(height_px), "must be in [100, 8000]");
  if (!(font_scale > 0.0 && font_scale <= 10.0))
    fail("font_scale", num(font_scale), "must be in (0, 10]");
  for (const auto* axis : {&x, &y}) {
    const std::string name = axis == &x ? "x" : "y";
    for (const auto& v : {axis->min, axis->max}) {
      if (v && !std::isfinite(*v)) fail(name + " range", num(*v), "must be finite");
      if (v && axis->log && *v <= 0.0)
        fail(name + " range", num(*v), "a log axis needs values > 0");
    }
    if (axis->min && axis->max && !(*axis->min < *axis->max)) {
      fail(name + " range", num(*axis->min) + ", " + num(*axis->max), "min must be below max");
    }
  }
}

Chart::Chart(ChartOptions options) : options_(std::move(options)) { options_.validate(); }

void Chart::requirePlot(const std::string& what) const {
  if (options_.text_panel) fail(what, options_.title, "a text panel takes paragraphs only");
}

void Chart::addParagraph(std::string text, Rgb color, double space_before) {
  if (!options_.text_panel) fail("paragraph", text, "only a text panel takes paragraphs");
  if (!(space_before >= 0.0 && space_before <= 10.0)) {
    fail("paragraph space_before", num(space_before), "must be in [0, 10]");
  }
  items_.push_back(
      {Item::Kind::kParagraph, "", {}, {}, {}, color, space_before, 1.0, std::move(text)});
}

void Chart::check(const std::string& what, const std::vector<double>& x,
                  const std::vector<double>& y, std::size_t min_size) const {
  if (x.size() != y.size()) {
    fail(what, std::to_string(x.size()) + " x and " + std::to_string(y.size()) + " y",
         "x and y must have the same size");
  }
  if (x.size() < min_size) fail(what, std::to_string(x.size()) + " points", "too few points");
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (!std::isfinite(x[i]) || !std::isfinite(y[i])) {
      fail(what, num(x[i]) + ", " + num(y[i]), "point " + std::to_string(i) + " is not finite");
    }
    if ((options_.x.log && x[i] <= 0.0) || (options_.y.log && y[i] <= 0.0)) {
      fail(what, num(x[i]) + ", " + num(y[i]), "a log axis needs values > 0");
    }
  }
}

void Chart::addLine(std::string label, std::vector<double> x, std::vector<double> y, Rgb color,
                    double width) {
  requirePlot("line '" + label + "'");
  check("line '" + label + "'", x, y, 2);
  if (!(width > 0.0 && width <= 20.0))
    fail("line '" + label + "' width", num(width), "must be in (0, 20]");
  items_.push_back(
      {Item::Kind::kLine, std::move(label), std::move(x), std::move(y), {}, color, width, 1.0, ""});
}

void Chart::addPoints(std::string label, std::vector<double> x, std::vector<double> y, Rgb color,
                      double size) {
  requirePlot("points '" + label + "'");
  check("points '" + label + "'", x, y, 1);
  if (!(size > 0.0 && size <= 10.0))
    fail("points '" + label + "' size", num(size), "must be in (0, 10]");
  items_.push_back({Item::Kind::kPoints,
                    std::move(label),
                    std::move(x),
                    std::move(y),
                    {},
                    color,
                    size,
                    1.0,
                    ""});
}

void Chart::addBand(std::string label, std::vector<double> x, std::vector<double> lo,
                    std::vector<double> hi, Rgb color, double alpha) {
  requirePlot("band '" + label + "'");
  check("band '" + label + "'", x, lo, 2);
  check("band '" + label + "'", x, hi, 2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (lo[i] > hi[i])
      fail("band '" + label + "'", num(lo[i]) + " > " + num(hi[i]),
           "lo above hi at point " + std::to_string(i));
  }
  if (!(alpha > 0.0 && alpha <= 1.0))
    fail("band '" + label + "' alpha", num(alpha), "must be in (0, 1]");
  items_.push_back({Item::Kind::kBand, std::move(label), std::move(x), std::move(lo), std::move(hi),
                    color, 1.0, alpha, ""});
}

void Chart::addEllipse(std::string label, double cx, double cy, double a, double b,
                       double angle_rad, Rgb color, std::string text, double alpha) {
  requirePlot("ellipse '" + label + "'");
  for (const double v : {cx, cy, a, b, angle_rad}) {
    if (!std::isfinite(v)) fail("ellipse '" + label + "'", num(v), "must be finite");
  }
  if (a < 0.0 || b < 0.0)
    fail("ellipse '" + label + "'", num(a) + ", " + num(b), "semi-axes must be >= 0");
  if (!(alpha >= 0.0 && alpha <= 1.0))
    fail("ellipse '" + label + "' alpha", num(alpha), "must be in [0, 1]");
  Item e{Item::Kind::kEllipse, std::move(label), {}, {}, {}, color, 1.5, alpha, std::move(text)};
  constexpr int kSteps = 96;
  for (int k = 0; k <= kSteps; ++k) {
    const double t = 2.0 * std::numbers::pi * k / kSteps;
    const double u = a * std::cos(t), v = b * std::sin(t);
    e.x.push_back(cx + u * std::cos(angle_rad) - v * std::sin(angle_rad));
    e.y.push_back(cy + u * std::sin(angle_rad) + v * std::cos(angle_rad));
  }
  check("ellipse '" + e.label + "'", e.x, e.y, 2);
  items_.push_back(std::move(e));
}

void Chart::addText(double x, double y, std::string text, Rgb color) {
  requirePlot("text '" + text + "'");
  check("text '" + text + "'", {x}, {y}, 1);
  items_.push_back({Item::Kind::kText, "", {x}, {y}, {}, color, 1.0, 1.0, std::move(text)});
}

void Chart::writePng(const std::string& path) const {
  const std::lock_guard<std::mutex> lock(plplotMutex());
  drawPage(path, options_.width_px, options_.height_px,
           [&] { draw(0.0, 1.0, 0.0, 1.0, options_.width_px, options_.height_px); });
}

LegendLayout Chart::legendLayout() const {
  const std::lock_guard<std::mutex> lock(plplotMutex());
  const std::string path = detail::scratchPath();
  LegendLayout out;
  drawPage(path, options_.width_px, options_.height_px,
           [&] { draw(0.0, 1.0, 0.0, 1.0, options_.width_px, options_.height_px, &out); });
  detail::removeQuietly(path);
  return out;
}

double textWidthPx(const std::string& text, double text_px) {
  if (!(text_px > 0.0 && text_px <= 1000.0)) fail("text_px", num(text_px), "must be in (0, 1000]");
  const std::lock_guard<std::mutex> lock(plplotMutex());
  double out = 0.0;
  onScratchPage(text_px, [&](double px_per_mm) { out = stringMm(text) * px_per_mm; });
  return out;
}

std::vector<std::string> wrapTextPx(const std::string& text, double width_px, double text_px) {
  if (!(text_px > 0.0 && text_px <= 1000.0)) fail("text_px", num(text_px), "must be in (0, 1000]");
  if (!(width_px > 0.0)) fail("width_px", num(width_px), "must be > 0");
  const std::lock_guard<std::mutex> lock(plplotMutex());
  std::vector<std::string> out;
  onScratchPage(text_px, [&](double px_per_mm) { out = wrapMm(text, width_px / px_per_mm); });
  return out;
}

void FigureOptions::validate() const {
  if (width_px < 100 || width_px > 12000)
    fail("figure width_px", std::to_string(width_px), "must be in [100, 12000]");
  if (height_px < 100 || height_px > 12000)
    fail("figure height_px", std::to_string(height_px), "must be in [100, 12000]");
  if (columns < 1 || columns > 16)
    fail("figure columns", std::to_string(columns), "must be in [1, 16]");
  if (!(font_scale > 0.0 && font_scale <= 10.0))
    fail("figure font_scale", num(font_scale), "must be in (0, 10]");
}

void writeFigurePng(const std::string& path, const std::vector<Chart>& panels,
                    const FigureOptions& options) {
  options.validate();
  if (panels.empty()) fail("figure", "0 panels", "needs at least one panel");
  const int cols = std::min<int>(options.columns, static_cast<int>(panels.size()));
  const int rows = (static_cast<int>(panels.size()) + cols - 1) / cols;
  const std::lock_guard<std::mutex> lock(plplotMutex());
  drawPage(path, options.width_px, options.height_px, [&] {
    plscmap0n(3);
    plscol0a(0, 255, 255, 255, 1.0);
    plscol0a(1, 0, 0, 0, 1.0);
    const double text_px =
        0.026 * options.font_scale *
        std::sqrt(static_cast<double>(options.width_px) * options.height_px / cols);
    setTextPx(text_px, options.height_px);
    double ch = 0, pw = 0, ph = 0;
    pageMetrics(ch, pw, ph);
    const double top = options.title.empty() ? 1.0 : 1.0 - 2.6 * ch / ph;
    const double bottom = options.footer.empty() ? 0.0 : 1.9 * ch / ph;
    // The page's title and footer, in page coordinates.
    detail::unitViewport();
    plcol0(1);
    if (!options.title.empty()) {
      setTextPx(1.3 * text_px, options.height_px);
      plptex(0.5, 1.0 - 1.5 * ch / ph, 1.0, 0.0, 0.5, options.title.c_str());
    }
    if (!options.footer.empty()) {
      setTextPx(0.7 * text_px, options.height_px);
      plptex(0.005, 0.6 * ch / ph, 1.0, 0.0, 0.0, options.footer.c_str());
    }
    for (std::size_t k = 0; k < panels.size(); ++k) {
      const int r = static_cast<int>(k) / cols, c = static_cast<int>(k) % cols;
      const double w = 1.0 / cols, h = (top - bottom) / rows;
      panels[k].draw(c * w, (c + 1) * w, top - (r + 1) * h, top - r * h, options.width_px,
                     options.height_px);
    }
  });
}

}  // namespace rope::charts
