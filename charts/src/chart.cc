#include "rope/charts/chart.h"

#include <plplot.h>

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <array>
#include <cmath>
#include <filesystem>
#include <limits>
#include <mutex>
#include <numbers>
#include <sstream>

namespace rope::charts {
namespace {

std::mutex& plplotMutex() {
  static std::mutex m;
  return m;
}

[[noreturn]] void fail(const std::string& field, const std::string& value, const std::string& why) {
  throw ChartError("chart: " + field + ": " + why + " (got '" + value + "')");
}

std::string num(double v) {
  std::ostringstream s;
  s << v;
  return s.str();
}

bool hasPngCairo() {
  std::array<const char*, 256> menu{};
  std::array<const char*, 256> names{};
  int n = static_cast<int>(names.size());
  const char** menu_p = menu.data();
  const char** names_p = names.data();
  plgDevs(&menu_p, &names_p, &n);
  for (int i = 0; i < n; ++i) {
    if (names[static_cast<std::size_t>(i)] != nullptr &&
        std::string(names[static_cast<std::size_t>(i)]) == "pngcairo") {
      return true;
    }
  }
  return false;
}

// A file name of its own for a page drawn only to measure or to place things.
std::string scratchPath() {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  auto dir = std::filesystem::temp_directory_path(ec);
  if (ec) dir = ".";
  return (dir / ("rope_charts_scratch_" + std::to_string(::getpid()) + "_" +
                 std::to_string(counter++) + ".png"))
      .string();
}

}  // namespace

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
    case LegendPosition::kTopRight: return {1.0 - inset_x - w, 1.0 - inset_y - h, 1.0 - inset_x, 1.0 - inset_y};
    case LegendPosition::kTopLeft: return {inset_x, 1.0 - inset_y - h, inset_x + w, 1.0 - inset_y};
    case LegendPosition::kBottomRight: return {1.0 - inset_x - w, inset_y, 1.0 - inset_x, inset_y + h};
    case LegendPosition::kBottomLeft: return {inset_x, inset_y, inset_x + w, inset_y + h};
    default: break;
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
  if (width_px < 100 || width_px > 8000) fail("width_px", std::to_string(width_px), "must be in [100, 8000]");
  if (height_px < 100 || height_px > 8000) fail("height_px", std::to_string(height_px), "must be in [100, 8000]");
  if (!(font_scale > 0.0 && font_scale <= 10.0)) fail("font_scale", num(font_scale), "must be in (0, 10]");
  for (const auto* axis : {&x, &y}) {
    const std::string name = axis == &x ? "x" : "y";
    for (const auto& v : {axis->min, axis->max}) {
      if (v && !std::isfinite(*v)) fail(name + " range", num(*v), "must be finite");
      if (v && axis->log && *v <= 0.0) fail(name + " range", num(*v), "a log axis needs values > 0");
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
  items_.push_back({Item::Kind::kParagraph, "", {}, {}, {}, color, space_before, 1.0, std::move(text)});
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
  if (!(width > 0.0 && width <= 20.0)) fail("line '" + label + "' width", num(width), "must be in (0, 20]");
  items_.push_back({Item::Kind::kLine, std::move(label), std::move(x), std::move(y), {}, color, width, 1.0, ""});
}

void Chart::addPoints(std::string label, std::vector<double> x, std::vector<double> y, Rgb color,
                      double size) {
  requirePlot("points '" + label + "'");
  check("points '" + label + "'", x, y, 1);
  if (!(size > 0.0 && size <= 10.0)) fail("points '" + label + "' size", num(size), "must be in (0, 10]");
  items_.push_back({Item::Kind::kPoints, std::move(label), std::move(x), std::move(y), {}, color, size, 1.0, ""});
}

void Chart::addBand(std::string label, std::vector<double> x, std::vector<double> lo,
                    std::vector<double> hi, Rgb color, double alpha) {
  requirePlot("band '" + label + "'");
  check("band '" + label + "'", x, lo, 2);
  check("band '" + label + "'", x, hi, 2);
  for (std::size_t i = 0; i < x.size(); ++i) {
    if (lo[i] > hi[i]) fail("band '" + label + "'", num(lo[i]) + " > " + num(hi[i]), "lo above hi at point " + std::to_string(i));
  }
  if (!(alpha > 0.0 && alpha <= 1.0)) fail("band '" + label + "' alpha", num(alpha), "must be in (0, 1]");
  items_.push_back({Item::Kind::kBand, std::move(label), std::move(x), std::move(lo), std::move(hi), color, 1.0, alpha, ""});
}

void Chart::addEllipse(std::string label, double cx, double cy, double a, double b,
                       double angle_rad, Rgb color, std::string text, double alpha) {
  requirePlot("ellipse '" + label + "'");
  for (const double v : {cx, cy, a, b, angle_rad}) {
    if (!std::isfinite(v)) fail("ellipse '" + label + "'", num(v), "must be finite");
  }
  if (a < 0.0 || b < 0.0) fail("ellipse '" + label + "'", num(a) + ", " + num(b), "semi-axes must be >= 0");
  if (!(alpha >= 0.0 && alpha <= 1.0)) fail("ellipse '" + label + "' alpha", num(alpha), "must be in [0, 1]");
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

namespace {

// Opens a PNG page of w x h pixels on a new PLplot stream. The caller holds plplotMutex().
void beginPage(const std::string& path, int w, int h) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  PLINT stream = 0;
  plmkstrm(&stream);
  if (stream < 0) throw ChartError("chart: PLplot: no free stream for " + path);
  if (!hasPngCairo()) {
    plend1();
    throw ChartError("chart: PLplot has no 'pngcairo' device (install Debian plplot-driver-cairo): " + path);
  }
  plsdev("pngcairo");
  plsfnam(path.c_str());
  plspage(0.0, 0.0, w, h, 0, 0);
  plscolbg(255, 255, 255);
  plinit();
  pladv(0);
}

void endPage(const std::string& path) {
  plend1();
  std::error_code ec;
  if (!std::filesystem::exists(path, ec) || std::filesystem::file_size(path, ec) == 0 || ec) {
    throw ChartError("chart: PLplot wrote nothing to " + path);
  }
}

// One PNG page at `path`: beginPage, `draw`, endPage. A throw from `draw` closes the stream and
// removes the partial file before it goes on.
template <typename Draw>
void drawPage(const std::string& path, int w, int h, const Draw& draw) {
  beginPage(path, w, h);
  try {
    draw();
  } catch (...) {
    plend1();
    std::error_code ec;
    std::filesystem::remove(path, ec);
    throw;
  }
  endPage(path);
}

// The character height and the page size, in mm.
void pageMetrics(double& char_mm, double& page_w_mm, double& page_h_mm) {
  PLFLT def = 0, ht = 0;
  plgchr(&def, &ht);
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgspa(&x0, &x1, &y0, &y1);
  char_mm = ht;
  page_w_mm = x1 - x0;
  page_h_mm = y1 - y0;
}

// The scale of PLplot's default character height that makes text `px` pixels high on a page
// `page_h_px` tall.
double textScale(double px, int page_h_px) {
  PLFLT def = 0, ht = 0;
  plgchr(&def, &ht);
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgspa(&x0, &x1, &y0, &y1);
  const double px_per_mm = page_h_px / (y1 - y0);
  return px / (def * px_per_mm);
}

void setTextPx(double px, int page_h_px) { plschr(0.0, textScale(px, page_h_px)); }

}  // namespace

namespace {

// The width of `text` at the current character height, in mm, as PLplot's device measures it.
// PLplot's own string length is not exported: this is the width pllegend gives a one-entry
// legend of `text` (no sample, no offset, drawn far right of the page: nothing reaches the PNG)
// less its border, 0.4 character heights each side (taken, as pllegend does, in the subpage's
// normalised y units and used across). Needs a viewport set.
double stringMm(const std::string& text) {
  if (text.empty()) return 0.0;  // the device measures nothing and PLplot keeps the last length
  PLFLT def = 0, ht = 0;
  plgchr(&def, &ht);
  PLFLT vx0 = 0, vx1 = 0, vy0 = 0, vy1 = 0;
  plgvpd(&vx0, &vx1, &vy0, &vy1);
  PLFLT sx0 = 0, sx1 = 0, sy0 = 0, sy1 = 0;
  plgspa(&sx0, &sx1, &sy0, &sy1);
  const PLINT none = PL_LEGEND_NONE, black = 1;
  const char* t = text.c_str();
  PLFLT w = 0, h = 0;
  pllegend(&w, &h, 0, PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 1000.0, 0.0, 0.0, 0, 1, 1, 1, 1,
           1, &none, 0.0, ht / def, 2.0, 0.0, &black, &t, nullptr, nullptr, nullptr, nullptr,
           nullptr, nullptr, nullptr, nullptr, nullptr, nullptr, nullptr);
  const double border = 0.8 * ht / (sy1 - sy0);  // normalised subpage units
  return std::max(0.0, (w * (vx1 - vx0) - border) * (sx1 - sx0));
}

// The paragraphs' lines at the current character height, wrapped to `width_mm`.
std::vector<std::string> wrapMm(const std::string& text, double width_mm) {
  return wrapWords(text, width_mm, stringMm);
}

}  // namespace

void Chart::drawTextPanel(double bx0, double bx1, double by0, double by1, int page_w_px,
                          int page_h_px) const {
  plscmap0n(static_cast<PLINT>(3 + items_.size()));
  plscol0a(0, 255, 255, 255, 1.0);
  plscol0a(1, 0, 0, 0, 1.0);
  plscol0a(2, 215, 215, 215, 1.0);
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const auto& c = items_[i].color;
    plscol0a(static_cast<PLINT>(3 + i), c.r, c.g, c.b, 1.0);
  }
  const double text_px = 0.026 * options_.font_scale *
                         std::sqrt((bx1 - bx0) * page_w_px * (by1 - by0) * page_h_px);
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

void Chart::draw(double bx0, double bx1, double by0, double by1, int page_w_px,
                 int page_h_px, LegendLayout* legend_out) const {
  if (options_.text_panel) {
    drawTextPanel(bx0, bx1, by0, by1, page_w_px, page_h_px);
    if (legend_out != nullptr) *legend_out = {};
    return;
  }
  const bool lx = options_.x.log, ly = options_.y.log;
  const auto tx = [lx](double v) { return lx ? std::log10(v) : v; };
  const auto ty = [ly](double v) { return ly ? std::log10(v) : v; };
  // The data range, in plotted (log10 where asked) coordinates.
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

  // cmap0: 0 background, 1 text and axes, 2 grid, 3.. the items.
  plscmap0n(static_cast<PLINT>(3 + items_.size()));
  plscol0a(0, 255, 255, 255, 1.0);
  plscol0a(1, 0, 0, 0, 1.0);
  plscol0a(2, 215, 215, 215, 1.0);
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const auto& c = items_[i].color;
    const double a = items_[i].kind == Item::Kind::kBand ? items_[i].alpha : 1.0;
    plscol0a(static_cast<PLINT>(3 + i), c.r, c.g, c.b, a);
  }
  // Text in proportion to the panel: 2% of the geometric mean of its sides (16 px on 1200 x 800).
  const double text_px = 0.026 * options_.font_scale *
                         std::sqrt((bx1 - bx0) * page_w_px * (by1 - by0) * page_h_px);
  const auto text = [&](double k) { setTextPx(k * text_px, page_h_px); };
  text(1.0);
  double ch = 0, pw = 0, ph = 0;
  pageMetrics(ch, pw, ph);
  // Margins in character heights: y tick labels and label on the left, x ticks and label below.
  double vx0 = bx0 + 7.0 * ch / pw, vx1 = bx1 - 1.5 * ch / pw, vy0 = by0 + 4.2 * ch / ph;
  const double vy1 = by1 - (options_.title.empty() ? 1.0 : 2.8) * ch / ph;
  plvpor(vx0, vx1, vy0, vy1);
  plwind(x0, x1, y0, y1);

  const auto pts = [&](const std::vector<double>& v, bool is_x) {
    std::vector<PLFLT> out(v.size());
    for (std::size_t i = 0; i < v.size(); ++i) out[i] = is_x ? tx(v[i]) : ty(v[i]);
    return out;
  };

  // The legend: one entry per labelled item, in the order they were added.
  std::vector<PLINT> opt, text_colors, box_colors, box_patterns, line_colors, line_styles,
      symbol_colors, symbol_numbers;
  std::vector<PLFLT> box_scales, box_line_widths, line_widths, symbol_scales;
  std::vector<const char*> texts, symbols;
  for (std::size_t i = 0; i < items_.size(); ++i) {
    const auto& it = items_[i];
    if (it.label.empty()) continue;
    const auto c = static_cast<PLINT>(3 + i);
    opt.push_back(it.kind == Item::Kind::kBand     ? PL_LEGEND_COLOR_BOX
                  : it.kind == Item::Kind::kPoints ? PL_LEGEND_SYMBOL
                                                   : PL_LEGEND_LINE);
    text_colors.push_back(1);
    texts.push_back(it.label.c_str());
    box_colors.push_back(c);
    box_patterns.push_back(0);
    box_scales.push_back(0.9);
    box_line_widths.push_back(1.0);
    line_colors.push_back(c);
    line_styles.push_back(1);
    line_widths.push_back(it.kind == Item::Kind::kLine ? it.width : 1.5);
    symbol_colors.push_back(c);
    symbol_scales.push_back(it.kind == Item::Kind::kPoints ? 2.0 * it.width : 1.0);
    symbol_numbers.push_back(1);
    symbols.push_back("•");
  }
  // pllegend sets its text height itself, as a scale of the default.
  const double legend_scale = textScale(0.9 * text_px, page_h_px);
  for (auto& v : symbol_scales) v *= legend_scale;
  const auto n_legend = static_cast<PLINT>(opt.size());
  const double sample_mm = 3.0 * ch;  // the legend's line, box or symbol
  // The legend drawn at `position` (PLplot's bits) with `x`, `y` offsets in viewport fractions,
  // in `columns` columns; `background` false draws nothing but text, to measure it off the page.
  const auto legend = [&](PLINT flags, PLINT position, double x, double y, int columns,
                          double& w, double& h) {
    const double vpw_mm = (vx1 - vx0) * pw;
    const PLINT rows = (n_legend + columns - 1) / columns;
    pllegend(&w, &h, flags, position, x, y, sample_mm / vpw_mm, 0, 1, 1, rows, columns,
             n_legend, opt.data(), 1.0, legend_scale, 2.0, 0.0, text_colors.data(), texts.data(),
             box_colors.data(), box_patterns.data(), box_scales.data(), box_line_widths.data(),
             line_colors.data(), line_styles.data(), line_widths.data(), symbol_colors.data(),
             symbol_scales.data(), symbol_numbers.data(), symbols.data());
  };
  // Its size in mm, measured by drawing it far right of the page (nothing reaches the PNG).
  const auto legendMm = [&](int columns, double& w_mm, double& h_mm) {
    double w = 0, h = 0;
    legend(0, PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 1000.0, 0.0, columns, w, h);
    w_mm = w * (vx1 - vx0) * pw;
    h_mm = h * (vy1 - vy0) * ph;
  };
  LegendLayout placed;
  // What is drawn, in fractions of the plot area, as the legend is placed against it.
  const auto fx = [&](double v) { return (tx(v) - x0) / (x1 - x0); };
  const auto fy = [&](double v) { return (ty(v) - y0) / (y1 - y0); };
  for (const auto& it : items_) {
    PlotShape s;
    if (it.kind == Item::Kind::kText) {
      text(0.8);
      const double w = stringMm(it.text) / ((vx1 - vx0) * pw);
      const double h = 0.5 * ch / ((vy1 - vy0) * ph);
      text(1.0);
      const double x = fx(it.x[0]), y = fy(it.y[0]);
      placed.shapes.push_back({PlotShape::Kind::kPolygon, {x, x + w, x + w, x}, {y - h, y - h, y + h, y + h}});
      continue;
    }
    s.kind = it.kind == Item::Kind::kPoints   ? PlotShape::Kind::kPoints
             : it.kind == Item::Kind::kLine   ? PlotShape::Kind::kPolyline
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
    placed.shapes.push_back(std::move(s));
  }
  const double inset_x_mm = 0.6 * ch, inset_y_mm = 0.6 * ch;
  // Below the x axis: under its tick labels and its label.
  const double below_mm = 3.9 * ch;
  const double gap_mm = 0.8 * ch;
  if (n_legend > 0 && options_.legend != LegendPosition::kNone) {
    double w_mm = 0, h_mm = 0;
    legendMm(1, w_mm, h_mm);
    const double vpw = (vx1 - vx0) * pw, vph = (vy1 - vy0) * ph;
    placed.position = options_.legend;
    if (placed.position == LegendPosition::kAuto) {
      placed.position = chooseLegendCorner(placed.shapes, w_mm / vpw, h_mm / vph,
                                           inset_x_mm / vpw, inset_y_mm / vph, 0.3 * ch / vph);
    }
    if (placed.position == LegendPosition::kBelow) {
      // As many columns as the panel's width holds; right of the plot instead when below
      // leaves it less than 45% of the panel's height.
      // pllegend centres it under the plot area, which sits right of the panel's centre.
      const double centre = 0.5 * (vx0 + vx1);
      const double panel_w_mm = 2.0 * std::min(centre - bx0, bx1 - centre) * pw - 1.0 * ch;
      int columns = n_legend;
      for (; columns > 1; --columns) {
        legendMm(columns, w_mm, h_mm);
        if (w_mm <= panel_w_mm) break;
      }
      if (columns == 1) legendMm(1, w_mm, h_mm);
      const double new_vy0 = vy0 + (h_mm + 0.5 * ch) / ph;
      if ((vy1 - new_vy0) >= 0.45 * (by1 - by0) && w_mm <= panel_w_mm) {
        vy0 = new_vy0;
        placed.columns = columns;
      } else {
        placed.position = LegendPosition::kRight;
      }
    }
    if (placed.position == LegendPosition::kRight) {
      legendMm(1, w_mm, h_mm);
      placed.columns = 1;
      vx1 = std::max(vx0 + 0.3 * (bx1 - bx0), vx1 - (w_mm + gap_mm) / pw);
    }
    const double new_vpw = (vx1 - vx0) * pw, new_vph = (vy1 - vy0) * ph;
    const double w = w_mm / new_vpw, h = h_mm / new_vph;
    switch (placed.position) {
      case LegendPosition::kBelow: {
        const double top = -below_mm / new_vph;
        placed.box = {0.5 - 0.5 * w, top - h, 0.5 + 0.5 * w, top};
        break;
      }
      case LegendPosition::kRight: {
        const double left = 1.0 + gap_mm / new_vpw;
        placed.box = {left, 0.5 - 0.5 * h, left + w, 0.5 + 0.5 * h};
        break;
      }
      default:
        placed.box = legendBox(placed.position, w, h, inset_x_mm / new_vpw, inset_y_mm / new_vph);
    }
    plvpor(vx0, vx1, vy0, vy1);
    plwind(x0, x1, y0, y1);
  }
  // Bands first, under everything.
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
  // Grid, then the axes with their labels.
  const std::string xopt = std::string("bcnst") + (lx ? "l" : "");
  const std::string yopt = std::string("bcnstv") + (ly ? "l" : "");
  plwidth(1.0);
  plcol0(2);
  plbox(lx ? "gl" : "g", 0.0, 0, ly ? "gl" : "g", 0.0, 0);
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
  for (const auto kind : {Item::Kind::kEllipse, Item::Kind::kPoints, Item::Kind::kLine,
                          Item::Kind::kText}) {
    for (std::size_t i = 0; i < items_.size(); ++i) {
      const auto& it = items_[i];
      if (it.kind != kind) continue;
      auto px = pts(it.x, true);
      auto py = pts(it.y, false);
      const auto c = static_cast<PLINT>(3 + i);
      plcol0(c);
      if (kind == Item::Kind::kEllipse) {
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
          // Right of the ellipse's rightmost point.
          const auto k = static_cast<std::size_t>(std::max_element(px.begin(), px.end()) - px.begin());
          text(0.8);
          plptex(px[k] + 0.008 * (x1 - x0), py[k], 1.0, 0.0, 0.0, it.text.c_str());
          text(1.0);
        }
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
  if (placed.position != LegendPosition::kNone) {
    PLINT position = PL_POSITION_INSIDE;
    double x = inset_x_mm / ((vx1 - vx0) * pw), y = inset_y_mm / ((vy1 - vy0) * ph);
    switch (placed.position) {
      case LegendPosition::kTopRight: position |= PL_POSITION_TOP | PL_POSITION_RIGHT; break;
      case LegendPosition::kTopLeft: position |= PL_POSITION_TOP | PL_POSITION_LEFT; break;
      case LegendPosition::kBottomRight: position |= PL_POSITION_BOTTOM | PL_POSITION_RIGHT; break;
      case LegendPosition::kBottomLeft: position |= PL_POSITION_BOTTOM | PL_POSITION_LEFT; break;
      case LegendPosition::kBelow:
        position = PL_POSITION_OUTSIDE | PL_POSITION_BOTTOM;
        x = 0.0;
        y = below_mm / ((vy1 - vy0) * ph);
        break;
      case LegendPosition::kRight:
        position = PL_POSITION_OUTSIDE | PL_POSITION_RIGHT;
        x = gap_mm / ((vx1 - vx0) * pw);
        y = 0.0;
        break;
      default: break;
    }
    double w = 0, h = 0;
    legend(PL_LEGEND_BACKGROUND | PL_LEGEND_BOUNDING_BOX, position, x, y, placed.columns, w, h);
  }
  if (legend_out != nullptr) *legend_out = std::move(placed);
}

void Chart::writePng(const std::string& path) const {
  const std::lock_guard<std::mutex> lock(plplotMutex());
  drawPage(path, options_.width_px, options_.height_px,
           [&] { draw(0.0, 1.0, 0.0, 1.0, options_.width_px, options_.height_px); });
}

LegendLayout Chart::legendLayout() const {
  const std::lock_guard<std::mutex> lock(plplotMutex());
  const std::string path = scratchPath();
  LegendLayout out;
  drawPage(path, options_.width_px, options_.height_px,
           [&] { draw(0.0, 1.0, 0.0, 1.0, options_.width_px, options_.height_px, &out); });
  std::error_code ec;
  std::filesystem::remove(path, ec);
  return out;
}

namespace {

// Calls `measure` (widths in mm at text `text_px` high) on a scratch pngcairo page; the
// caller holds plplotMutex(). Returns the page's pixels per mm across.
template <typename Measure>
void onScratchPage(double text_px, const Measure& measure) {
  const std::string path = scratchPath();
  constexpr int kW = 1000, kH = 1000;
  drawPage(path, kW, kH, [&] {
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
    setTextPx(text_px, kH);
    double ch = 0, pw = 0, ph = 0;
    pageMetrics(ch, pw, ph);
    measure(kW / pw);
  });
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

}  // namespace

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
  if (width_px < 100 || width_px > 12000) fail("figure width_px", std::to_string(width_px), "must be in [100, 12000]");
  if (height_px < 100 || height_px > 12000) fail("figure height_px", std::to_string(height_px), "must be in [100, 12000]");
  if (columns < 1 || columns > 16) fail("figure columns", std::to_string(columns), "must be in [1, 16]");
  if (!(font_scale > 0.0 && font_scale <= 10.0)) fail("figure font_scale", num(font_scale), "must be in (0, 10]");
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
    const double text_px = 0.026 * options.font_scale *
                           std::sqrt(static_cast<double>(options.width_px) * options.height_px / cols);
    setTextPx(text_px, options.height_px);
    double ch = 0, pw = 0, ph = 0;
    pageMetrics(ch, pw, ph);
    const double top = options.title.empty() ? 1.0 : 1.0 - 2.6 * ch / ph;
    const double bottom = options.footer.empty() ? 0.0 : 1.9 * ch / ph;
    // The page's title and footer, in page coordinates.
    plvpor(0.0, 1.0, 0.0, 1.0);
    plwind(0.0, 1.0, 0.0, 1.0);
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
