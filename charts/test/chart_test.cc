// rope::charts::Chart through PLplot's pngcairo device: a chart with every kind of item is written
// as a valid PNG of the requested size (decoded whole by libpng), shows its items' colours, and
// the same data gives the same bytes; bad data is refused with the field named.
#include "rope/charts/chart.h"
#include "rope/charts/series_statistics.h"

#include <gtest/gtest.h>
#include <png.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <functional>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

namespace {

namespace fs = std::filesystem;
using namespace rope::charts;

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

struct Decoded {
  bool ok = false;
  unsigned width = 0, height = 0;
  std::vector<png_byte> rgb;  // 3 bytes a pixel
};

Decoded decode(const fs::path& p) {
  png_image image{};
  image.version = PNG_IMAGE_VERSION;
  Decoded d;
  if (png_image_begin_read_from_file(&image, p.c_str()) == 0) return d;
  image.format = PNG_FORMAT_RGB;
  d.rgb.resize(PNG_IMAGE_SIZE(image));
  png_color white{255, 255, 255};
  (void)white;
  if (png_image_finish_read(&image, nullptr, d.rgb.data(), 0, nullptr) == 0) return d;
  d.ok = true;
  d.width = image.width;
  d.height = image.height;
  return d;
}

// Pixels within `tol` of colour c in every channel.
std::size_t countColour(const Decoded& d, Rgb c, int tol = 12) {
  std::size_t n = 0;
  for (std::size_t i = 0; i + 2 < d.rgb.size(); i += 3) {
    if (std::abs(d.rgb[i] - c.r) <= tol && std::abs(d.rgb[i + 1] - c.g) <= tol &&
        std::abs(d.rgb[i + 2] - c.b) <= tol) {
      ++n;
    }
  }
  return n;
}

Chart everyItem(int w, int h) {
  ChartOptions o;
  o.width_px = w;
  o.height_px = h;
  o.title = "every item";
  o.x.label = "delta (m)";
  o.y.label = "path cost (m)";
  Chart c(o);
  std::vector<double> x, y;
  for (int i = 0; i < 40; ++i) {
    x.push_back(0.05 * i);
    y.push_back(10.0 + std::sin(0.3 * i) + 0.1 * (i % 3));
  }
  const auto ma = movingAverage(x, y, 7);
  std::vector<double> lo, hi;
  for (std::size_t i = 0; i < ma.x.size(); ++i) {
    lo.push_back(ma.mean[i] - ma.sd[i]);
    hi.push_back(ma.mean[i] + ma.sd[i]);
  }
  c.addBand("mean +/- 1 s.d.", ma.x, lo, hi, paletteColor(0));
  c.addPoints("runs", x, y, paletteColor(1));
  c.addLine("moving average (7 runs)", ma.x, ma.mean, paletteColor(0), 3.0);
  const auto e = standardErrorEllipse(x, y, 1.0);
  c.addEllipse("standard error", e.cx, e.cy, std::max(e.a, 0.2), std::max(e.b, 0.2), e.angle_rad,
               paletteColor(2), "100 it.");
  return c;
}

class ChartPng : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = fs::current_path() / ::testing::UnitTest::GetInstance()->current_test_info()->name();
    fs::remove_all(dir_);
    fs::create_directories(dir_);
  }
  fs::path dir_;
};

TEST_F(ChartPng, WritesAValidPngOfTheRequestedSize) {
  for (const auto& [w, h] : {std::pair{1200, 800}, std::pair{640, 480}, std::pair{333, 777}}) {
    const fs::path p = dir_ / ("chart_" + std::to_string(w) + "x" + std::to_string(h) + ".png");
    everyItem(w, h).writePng(p.string());
    ASSERT_TRUE(fs::exists(p));
    EXPECT_EQ(slurp(p).substr(0, 8), std::string("\x89PNG\r\n\x1a\n", 8));
    const Decoded d = decode(p);
    ASSERT_TRUE(d.ok) << p;
    EXPECT_EQ(d.width, static_cast<unsigned>(w));
    EXPECT_EQ(d.height, static_cast<unsigned>(h));
  }
}

TEST_F(ChartPng, DrawsItsItemsInTheirColours) {
  const fs::path p = dir_ / "chart.png";
  everyItem(1200, 800).writePng(p.string());
  const Decoded d = decode(p);
  ASSERT_TRUE(d.ok);
  const std::size_t all = static_cast<std::size_t>(d.width) * d.height;
  // Mostly white background; the line (blue, 3 px wide over most of the width), the points
  // (vermillion) and the ellipse outline (green) each leave pixels of their colour.
  EXPECT_GT(countColour(d, {255, 255, 255}, 2), all / 2);
  EXPECT_GT(countColour(d, paletteColor(0)), 1500u);
  EXPECT_GT(countColour(d, paletteColor(1)), 200u);
  EXPECT_GT(countColour(d, paletteColor(2)), 200u);
  // The band: blue at 25% over white.
  const Rgb c = paletteColor(0);
  const auto mix = [](int v) {
    return static_cast<std::uint8_t>(std::lround(0.25 * v + 0.75 * 255));
  };
  EXPECT_GT(countColour(d, {mix(c.r), mix(c.g), mix(c.b)}, 6), 5000u);
}

TEST_F(ChartPng, SameDataSameBytes) {
  everyItem(900, 600).writePng((dir_ / "a.png").string());
  everyItem(900, 600).writePng((dir_ / "b.png").string());
  const std::string a = slurp(dir_ / "a.png");
  ASSERT_FALSE(a.empty());
  EXPECT_EQ(a, slurp(dir_ / "b.png"));
  // And other data, other bytes.
  Chart other = everyItem(900, 600);
  other.addLine("another", {0.0, 2.0}, {9.0, 11.0}, paletteColor(3));
  other.writePng((dir_ / "c.png").string());
  EXPECT_NE(a, slurp(dir_ / "c.png"));
}

TEST_F(ChartPng, LogAxesAndAnEmptyChart) {
  ChartOptions o;
  o.x.label = "time (s)";
  o.x.log = true;
  o.y.label = "cost (m)";
  Chart c(o);
  c.addLine("cost", {0.001, 0.01, 0.1, 1.0}, {20.0, 15.0, 12.0, 11.0}, paletteColor(4));
  c.writePng((dir_ / "log.png").string());
  EXPECT_TRUE(decode(dir_ / "log.png").ok);
  Chart empty(ChartOptions{});
  empty.writePng((dir_ / "empty.png").string());
  EXPECT_TRUE(decode(dir_ / "empty.png").ok);
}

TEST_F(ChartPng, FigureOfPanelsWithTitleAndFooter) {
  FigureOptions f;
  f.width_px = 2400;
  f.height_px = 800;
  f.title = "three panels";
  f.footer = "rope abc123, host, 2026-12-15T14:00:00Z";
  Chart text = everyItem(100, 100);
  text.addText(1.0, 10.0, "delta = 1.0 m");
  const std::vector<Chart> panels = {everyItem(100, 100), everyItem(100, 100), text};
  writeFigurePng((dir_ / "a.png").string(), panels, f);
  writeFigurePng((dir_ / "b.png").string(), panels, f);
  const Decoded d = decode(dir_ / "a.png");
  ASSERT_TRUE(d.ok);
  EXPECT_EQ(d.width, 2400u);
  EXPECT_EQ(d.height, 800u);
  EXPECT_EQ(slurp(dir_ / "a.png"), slurp(dir_ / "b.png"));
  // Three panels: three times the line's pixels of one panel, roughly (each is a third as wide).
  EXPECT_GT(countColour(d, paletteColor(0)), 1000u);
  f.columns = 0;
  EXPECT_THROW(writeFigurePng((dir_ / "c.png").string(), panels, f), ChartError);
  EXPECT_THROW(writeFigurePng((dir_ / "c.png").string(), {}, FigureOptions{}), ChartError);
  EXPECT_FALSE(fs::exists(dir_ / "c.png"));
}

void expectError(const std::function<void()>& f, const std::string& field) {
  try {
    f();
    ADD_FAILURE() << "accepted a bad " << field;
  } catch (const ChartError& e) {
    EXPECT_NE(std::string(e.what()).find(field), std::string::npos) << e.what();
  }
}

TEST(Chart, RefusesBadDataAndOptions) {
  ChartOptions o;
  o.width_px = 50;
  expectError([&] { Chart c(o); }, "width_px");
  o = ChartOptions{};
  o.x.min = 2.0;
  o.x.max = 1.0;
  expectError([&] { Chart c(o); }, "x range");
  o = ChartOptions{};
  o.y.log = true;
  o.y.min = 0.0;
  expectError([&] { Chart c(o); }, "y range");
  Chart c{ChartOptions{}};
  expectError([&] { c.addLine("l", {0, 1}, {0}, paletteColor(0)); }, "line 'l'");
  expectError([&] { c.addLine("l", {0}, {0}, paletteColor(0)); }, "too few points");
  expectError([&] { c.addLine("l", {0, NAN}, {0, 1}, paletteColor(0)); }, "not finite");
  expectError([&] { c.addBand("b", {0, 1}, {1, 1}, {0, 2}, paletteColor(0)); }, "lo above hi");
  expectError([&] { c.addEllipse("e", 0, 0, -1, 1, 0, paletteColor(0)); }, "semi-axes");
  ChartOptions lg;
  lg.x.log = true;
  Chart l(lg);
  expectError([&] { l.addPoints("p", {0.0}, {1.0}, paletteColor(0)); }, "log axis");
}

// ---- the legend's placement -------------------------------------------------------------------

// A cloud of points filling the square [x0, x1] x [y0, y1] (fractions of a [0, 1] axis).
void addCloud(std::vector<double>& x, std::vector<double>& y, double x0, double x1, double y0,
              double y1) {
  for (int i = 0; i <= 10; ++i) {
    for (int j = 0; j <= 10; ++j) {
      x.push_back(x0 + (x1 - x0) * i / 10.0);
      y.push_back(y0 + (y1 - y0) * j / 10.0);
    }
  }
}

bool insideBox(const PlotRect& b, double x, double y) {
  return x >= b.x0 && x <= b.x1 && y >= b.y0 && y <= b.y1;
}

TEST(LegendPlacement, OverlapsSeesVerticesSegmentsAndInsides) {
  const PlotRect b{0.4, 0.4, 0.6, 0.6};
  EXPECT_TRUE(overlaps(b, {PlotShape::Kind::kPoints, {0.5}, {0.5}}));
  EXPECT_FALSE(overlaps(b, {PlotShape::Kind::kPoints, {0.1, 0.9}, {0.5, 0.5}}));
  // A segment across the box with both ends outside it.
  EXPECT_TRUE(overlaps(b, {PlotShape::Kind::kPolyline, {0.1, 0.9}, {0.5, 0.5}}));
  EXPECT_FALSE(overlaps(b, {PlotShape::Kind::kPolyline, {0.1, 0.9}, {0.1, 0.1}}));
  // A polygon around the box.
  EXPECT_TRUE(overlaps(b, {PlotShape::Kind::kPolygon, {0.0, 1.0, 1.0, 0.0}, {0.0, 0.0, 1.0, 1.0}}));
  EXPECT_FALSE(
      overlaps(b, {PlotShape::Kind::kPolygon, {0.0, 0.2, 0.2, 0.0}, {0.0, 0.0, 0.2, 0.2}}));
}

TEST(LegendPlacement, ChoosesTheFirstCornerClearOfDataElseBelow) {
  const double w = 0.3, h = 0.2, inset = 0.02;
  std::vector<PlotShape> shapes;
  // A line through the top right corner (no vertex in it), points in the top left.
  shapes.push_back({PlotShape::Kind::kPolyline, {0.5, 1.0}, {0.7, 1.0}});
  shapes.push_back({PlotShape::Kind::kPoints, {0.1, 0.2}, {0.9, 0.85}});
  EXPECT_EQ(chooseLegendCorner(shapes, w, h, inset, inset), LegendPosition::kBottomRight);
  shapes.push_back({PlotShape::Kind::kPolygon, {0.6, 1.0, 1.0, 0.6}, {0.0, 0.0, 0.3, 0.3}});
  EXPECT_EQ(chooseLegendCorner(shapes, w, h, inset, inset), LegendPosition::kBottomLeft);
  shapes.push_back({PlotShape::Kind::kPoints, {0.1}, {0.1}});
  EXPECT_EQ(chooseLegendCorner(shapes, w, h, inset, inset), LegendPosition::kBelow);
  // A legend larger than the plot area never goes inside it.
  EXPECT_EQ(chooseLegendCorner({}, 1.2, h, inset, inset), LegendPosition::kBelow);
}

// A chart built for the purpose: data in three corners, the bottom left empty.
TEST(LegendPlacement, ChartPutsItsLegendWhereNoDataIs) {
  ChartOptions o;
  o.width_px = 900;
  o.height_px = 600;
  o.title = "three corners full";
  o.x = {"x (m)", 0.0, 1.0, false};
  o.y = {"y (m)", 0.0, 1.0, false};
  Chart c(o);
  std::vector<double> ax, ay, bx, by, cx, cy;
  addCloud(ax, ay, 0.55, 1.0, 0.55, 1.0);  // top right
  addCloud(bx, by, 0.0, 0.45, 0.55, 1.0);  // top left
  addCloud(cx, cy, 0.55, 1.0, 0.0, 0.45);  // bottom right
  c.addPoints("top right cloud", ax, ay, paletteColor(0));
  c.addPoints("top left cloud", bx, by, paletteColor(1));
  c.addLine("bottom right zig-zag", cx, cy, paletteColor(2));
  const LegendLayout l = c.legendLayout();
  EXPECT_EQ(l.position, LegendPosition::kBottomLeft);
  EXPECT_GT(l.box.x1 - l.box.x0, 0.05);
  EXPECT_GT(l.box.y1 - l.box.y0, 0.05);
  // No data point in the legend's box (the axes run over [0, 1]: data units are fractions).
  for (const auto* xy : {&ax, &bx, &cx}) {
    const auto& xs = *xy;
    const auto& ys = xy == &ax ? ay : xy == &bx ? by : cy;
    for (std::size_t i = 0; i < xs.size(); ++i) {
      EXPECT_FALSE(insideBox(l.box, xs[i], ys[i])) << xs[i] << ", " << ys[i];
    }
  }
  for (const auto& s : l.shapes) EXPECT_FALSE(overlaps(l.box, s));
}

TEST(LegendPlacement, ChartFullEverywherePutsItsLegendOutside) {
  ChartOptions o;
  o.width_px = 900;
  o.height_px = 600;
  o.x = {"x (m)", 0.0, 1.0, false};
  o.y = {"y (m)", 0.0, 1.0, false};
  Chart c(o);
  std::vector<double> x, y;
  addCloud(x, y, 0.0, 1.0, 0.0, 1.0);
  c.addPoints("everywhere", x, y, paletteColor(0));
  c.addLine("diagonal", {0.0, 1.0}, {0.0, 1.0}, paletteColor(1));
  const LegendLayout l = c.legendLayout();
  ASSERT_TRUE(l.position == LegendPosition::kBelow || l.position == LegendPosition::kRight);
  // Outside the plot area: below it or right of it.
  EXPECT_TRUE(l.box.y1 < 0.0 || l.box.x0 > 1.0)
      << l.box.x0 << " " << l.box.y0 << " " << l.box.x1 << " " << l.box.y1;
  for (std::size_t i = 0; i < x.size(); ++i) EXPECT_FALSE(insideBox(l.box, x[i], y[i]));
}

TEST_F(ChartPng, LegendOutsideStillDrawsEveryItem) {
  ChartOptions o;
  o.width_px = 900;
  o.height_px = 600;
  o.x = {"x (m)", 0.0, 1.0, false};
  o.y = {"y (m)", 0.0, 1.0, false};
  Chart c(o);
  std::vector<double> x, y;
  addCloud(x, y, 0.0, 1.0, 0.0, 1.0);
  c.addPoints("everywhere", x, y, paletteColor(1), 1.0);
  const auto p = dir_ / "outside.png";
  c.writePng(p.string());
  const Decoded d = decode(p);
  ASSERT_TRUE(d.ok);
  EXPECT_GT(countColour(d, paletteColor(1)), 500U);
}

// ---- text panels and wrapping -------------------------------------------------------------------

const std::string kLongClaim =
    "RRT-Rope's final cost hardly depends on the initial path (rope on Informed RRT*'s path taken "
    "from its first solution to the last budget), and is shorter than RRT, RRT*, RRT-Connect, "
    "Informed RRT* with and without epsilon and A* at the same processing time";

std::vector<std::string> words(const std::string& s) {
  std::istringstream in(s);
  std::vector<std::string> out;
  for (std::string w; in >> w;) out.push_back(w);
  return out;
}

TEST(WrapWords, KeepsEveryWordAndNoLineIsWiderThanTheWidth) {
  const auto chars = [](const std::string& s) { return static_cast<double>(s.size()); };
  const auto lines = wrapWords(kLongClaim, 40.0, chars);
  ASSERT_GT(lines.size(), 4U);
  std::vector<std::string> kept;
  for (const auto& l : lines) {
    EXPECT_LE(l.size(), 40U) << l;
    for (const auto& w : words(l)) kept.push_back(w);
  }
  EXPECT_EQ(kept, words(kLongClaim));
  // Greedy: the next line's first word would not have fitted on the line before.
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    EXPECT_GT(lines[i].size() + 1 + words(lines[i + 1]).front().size(), 40U);
  }
  // A word longer than the width stands alone, whole.
  EXPECT_EQ(wrapWords("a bbbbbbbbbb c", 4.0, chars),
            (std::vector<std::string>{"a", "bbbbbbbbbb", "c"}));
  EXPECT_TRUE(wrapWords("   ", 4.0, chars).empty());
}

TEST(WrapWords, PlplotMeasuredLinesFitTheWidth) {
  const double text_px = 12.0, width_px = 420.0;
  ASSERT_GT(textWidthPx(kLongClaim, text_px), 2.0 * width_px);
  EXPECT_GT(textWidthPx("WWWW", text_px), textWidthPx("iiii", text_px));
  const auto lines = wrapTextPx(kLongClaim, width_px, text_px);
  ASSERT_GE(lines.size(), 3U);
  std::vector<std::string> kept;
  for (const auto& l : lines) {
    EXPECT_LE(textWidthPx(l, text_px), width_px) << l;
    for (const auto& w : words(l)) kept.push_back(w);
  }
  EXPECT_EQ(kept, words(kLongClaim));
  for (std::size_t i = 0; i + 1 < lines.size(); ++i) {
    EXPECT_GT(textWidthPx(lines[i] + " " + words(lines[i + 1]).front(), text_px), width_px);
  }
}

TEST_F(ChartPng, TextPanelHasNoAxesAndShowsItsParagraphs) {
  ChartOptions o;
  o.width_px = 800;
  o.height_px = 500;
  o.title = "claims";
  o.text_panel = true;
  Chart c(o);
  const Rgb green{0, 158, 115}, red{213, 94, 0};
  c.addParagraph("(a) holds", green);
  c.addParagraph(kLongClaim);
  c.addParagraph("(b) does not hold", red, 0.6);
  c.addParagraph(kLongClaim);
  const auto p = dir_ / "panel.png";
  c.writePng(p.string());
  const Decoded d = decode(p);
  ASSERT_TRUE(d.ok);
  EXPECT_GT(countColour(d, green, 40), 20U);
  EXPECT_GT(countColour(d, red, 40), 20U);
  // No frame, axis or grid: no run of dark pixels along a row or a column longer than a glyph.
  const auto dark = [&](unsigned x, unsigned y) {
    const png_byte* px = &d.rgb[3 * (static_cast<std::size_t>(y) * d.width + x)];
    return px[0] < 220 && px[1] < 220 && px[2] < 220;
  };
  std::size_t longest = 0;
  for (unsigned x = 0; x < d.width; ++x) {
    for (std::size_t y = 0, run = 0; y < d.height; ++y) {
      run = dark(x, static_cast<unsigned>(y)) ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  for (unsigned y = 0; y < d.height; ++y) {
    for (std::size_t x = 0, run = 0; x < d.width; ++x) {
      run = dark(static_cast<unsigned>(x), y) ? run + 1 : 0;
      longest = std::max(longest, run);
    }
  }
  EXPECT_LT(longest, 40U);
  expectError([&] { c.addLine("l", {0, 1}, {0, 1}, paletteColor(0)); }, "text panel");
  Chart plot{ChartOptions{}};
  expectError([&] { plot.addParagraph("words"); }, "text panel");
}

}  // namespace
