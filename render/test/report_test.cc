#include "rope/render/report.h"

#include "rope/render/errors.h"
#include "golden.h"
#include "test_scenes.h"

#include <gtest/gtest.h>

#include <algorithm>

namespace rope::render {
namespace {

using test::expectInputError;

Image solid(int w, int h, std::uint8_t r, std::uint8_t g, std::uint8_t b) {
  Image im(w, h, 3);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      im.at(x, y)[0] = r;
      im.at(x, y)[1] = g;
      im.at(x, y)[2] = b;
    }
  }
  return im;
}

ReportOptions smallLayout() {
  ReportOptions o;
  o.cell_width_px = 200;
  o.cell_height_px = 150;
  o.panel_width_px = 260;
  o.title_height_px = 40;
  o.margin_px = 10;
  o.title_size_px = 20;
  o.caption_size_px = 12;
  o.text_size_px = 13;
  return o;
}

std::vector<ReportView> threeViews() {
  return {{"red", solid(400, 300, 255, 0, 0)},
          {"green", solid(160, 120, 0, 255, 0)},
          {"blue", solid(300, 300, 0, 0, 255)}};
}

const std::vector<ReportLine> kLines = {{"world", "stope_a"},
                                        {"seed", "42"},
                                        {"delta", "0.60 m"},
                                        {"path cost", "41.23 m"},
                                        {"success", "yes"}};

// Pixels in the rectangle much brighter than the panel background: text.
int brightPixels(const Image& im, const ReportLayout::Rect& r) {
  int n = 0;
  for (int y = r.y; y < r.y + r.height; ++y) {
    for (int x = r.x; x < r.x + r.width; ++x) {
      const std::uint8_t* p = im.at(x, y);
      n += (p[0] + p[1] + p[2]) > 3 * 120 ? 1 : 0;
    }
  }
  return n;
}

Report sampleReport(bool legend = false) {
  Report r;
  r.title = "RRT-Rope report";
  r.views = threeViews();
  r.lines = kLines;
  if (legend) r.legend = fig4Legend();
  return r;
}

TEST(RenderReport, LayoutPlacesCellsInAGridAndThePanelOnTheRight) {
  const ReportOptions o = smallLayout();
  const ReportLayout l = reportLayout(sampleReport(), o);
  ASSERT_EQ(l.cells.size(), 3U);
  EXPECT_EQ(l.cells[0].x, 10);
  EXPECT_EQ(l.cells[0].y, 40);
  EXPECT_EQ(l.cells[1].x, 220);
  EXPECT_EQ(l.cells[1].y, 40);
  EXPECT_EQ(l.cells[2].x, 10);
  EXPECT_EQ(l.cells[2].y, 200);
  EXPECT_EQ(l.panel.x, 430);
  EXPECT_EQ(l.width_px, 430 + 260 + 10);
  EXPECT_GE(l.height_px, 200 + 150 + 10);
}

TEST(RenderReport, ViewsArePlacedInTheirCells) {
  const ReportOptions o = smallLayout();
  const Image sheet = composeReport(sampleReport(), o);
  const ReportLayout l = reportLayout(sampleReport(), o);
  ASSERT_EQ(sheet.width(), l.width_px);
  ASSERT_EQ(sheet.height(), l.height_px);
  const std::uint8_t expected[3][3] = {{255, 0, 0}, {0, 255, 0}, {0, 0, 255}};
  for (int i = 0; i < 3; ++i) {
    const ReportLayout::Rect& c = l.cells[i];
    // Below the caption band, at the cell centre and a bit off it.
    for (const auto& [dx, dy] : {std::pair{0, 0}, std::pair{40, 30}, std::pair{-40, 30}}) {
      const std::uint8_t* p = sheet.at(c.x + c.width / 2 + dx, c.y + c.height / 2 + dy);
      for (int k = 0; k < 3; ++k) EXPECT_EQ(p[k], expected[i][k]) << "cell " << i;
    }
  }
  // The 4:3 red view fills its 4:3 cell; the square blue one is letterboxed (sheet colour at the
  // cell's left edge).
  const std::uint8_t* left_blue = sheet.at(l.cells[2].x + 5, l.cells[2].y + l.cells[2].height / 2);
  EXPECT_LT(left_blue[2], 100);
  const std::uint8_t* left_red = sheet.at(l.cells[0].x + 5, l.cells[0].y + l.cells[0].height / 2);
  EXPECT_EQ(left_red[0], 255);
}

TEST(RenderReport, TitleCaptionsAndEveryTextLineHaveTextPixels) {
  const ReportOptions o = smallLayout();
  const Image sheet = composeReport(sampleReport(), o);
  const ReportLayout l = reportLayout(sampleReport(), o);
  EXPECT_GT(brightPixels(sheet, l.title), 100);
  const int lh = static_cast<int>(std::ceil(1.6 * o.text_size_px));
  ASSERT_EQ(l.row_baselines.size(), kLines.size());
  for (std::size_t i = 0; i < kLines.size(); ++i) {
    const int top = l.row_baselines[i] - static_cast<int>(o.text_size_px);
    const ReportLayout::Rect label{l.panel.x, top, l.panel.width / 2, lh};
    const ReportLayout::Rect value{l.panel.x + l.panel.width / 2, top, l.panel.width / 2, lh};
    EXPECT_GT(brightPixels(sheet, label), 10) << "label " << i;
    EXPECT_GT(brightPixels(sheet, value), 10) << "value " << i;
  }
  // Below the last line the panel is empty.
  const int below = l.row_baselines.back() + lh;
  const ReportLayout::Rect rest{l.panel.x, below, l.panel.width,
                                l.panel.y + l.panel.height - below};
  EXPECT_EQ(brightPixels(sheet, rest), 0);
  // The green view's caption writes light text on a dark band over the green image.
  const ReportLayout::Rect caption{l.cells[1].x, l.cells[1].y, 60, 20};
  int text = 0;
  for (int y = caption.y; y < caption.y + caption.height; ++y) {
    for (int x = caption.x; x < caption.x + caption.width; ++x) {
      const std::uint8_t* p = sheet.at(x, y);
      text += (p[0] > 150 && p[2] > 150) ? 1 : 0;  // not green: text
    }
  }
  EXPECT_GT(text, 10);
}

TEST(RenderReport, LegendShowsASwatchOfEachColour) {
  const ReportOptions o = smallLayout();
  const Report report = sampleReport(true);
  const Image sheet = composeReport(report, o);
  const ReportLayout l = reportLayout(report, o);
  ASSERT_EQ(l.row_baselines.size(), kLines.size() + report.legend.size());
  for (std::size_t i = 0; i < report.legend.size(); ++i) {
    const int y = l.row_baselines[kLines.size() + i] - static_cast<int>(0.35 * o.text_size_px);
    const int x = l.panel.x + static_cast<int>(2.0 * o.text_size_px);  // middle of the swatch
    EXPECT_LE(test::colorDistance(test::pixel(sheet, x, y), report.legend[i].color), 1.0F / 255.0F)
        << report.legend[i].label;
    const ReportLayout::Rect label{x + static_cast<int>(1.6 * o.text_size_px),
                                   y - static_cast<int>(0.6 * o.text_size_px), 100,
                                   static_cast<int>(o.text_size_px)};
    EXPECT_GT(brightPixels(sheet, label), 10) << report.legend[i].label;
  }
}

TEST(RenderReport, IsDeterministicAndMatchesItsGolden) {
  const Image a = composeReport(sampleReport(true), smallLayout());
  const Image b = composeReport(sampleReport(true), smallLayout());
  EXPECT_EQ(a, b);
  EXPECT_TRUE(test::compareToGolden(a, "report_small"));
}

TEST(RenderReport, TextOnlyAndViewsOnlyWork) {
  Report text_only = sampleReport();
  text_only.views.clear();
  EXPECT_EQ(composeReport(text_only, smallLayout()).width(), 10 + 260 + 10);
  Report views_only = sampleReport();
  views_only.lines.clear();
  EXPECT_EQ(composeReport(views_only, smallLayout()).width(),
            reportLayout(views_only, smallLayout()).width_px);
}

TEST(RenderReport, BadInputNamesTheField) {
  EXPECT_EQ(expectInputError([] { (void)composeReport(Report{}); }).field(), "report");
  Report r = sampleReport();
  r.views[1].image = Image();
  const InputError e = expectInputError([&] { (void)composeReport(r); });
  EXPECT_EQ(e.field(), "views[1]");
  EXPECT_EQ(e.value(), "green");
  ReportOptions o = smallLayout();
  o.columns = 0;
  EXPECT_EQ(expectInputError([&] { (void)composeReport(sampleReport(), o); }).field(), "columns");
  o = smallLayout();
  o.cell_width_px = -1;
  EXPECT_EQ(expectInputError([&] { (void)reportLayout(sampleReport(), o); }).field(),
            "cell_width_px");
  o = smallLayout();
  o.text_size_px = 0.0;
  EXPECT_EQ(expectInputError([&] { (void)reportLayout(sampleReport(), o); }).field(),
            "text_size_px");
}

// A render's credit line: text pixels in a strip along the bottom edge, the rest untouched; long
// text shrinks to the width; no text, no change.
TEST(RenderReport, StampCreditWritesOneLineAlongTheBottom) {
  const Image plain = solid(400, 300, 200, 30, 30);
  Image stamped = plain;
  stampCredit(stamped, "GM-KUM magnesite mine (GM-KUM.stl), LTU-RAI/PERSEPHONE-WORLDS, CC BY 4.0");
  int changed_below = 0;
  int changed_above = 0;
  for (int y = 0; y < stamped.height(); ++y) {
    for (int x = 0; x < stamped.width(); ++x) {
      const bool same = std::equal(stamped.at(x, y), stamped.at(x, y) + 3, plain.at(x, y));
      if (!same) (y >= stamped.height() - 32 ? changed_below : changed_above) += 1;
    }
  }
  EXPECT_EQ(changed_above, 0);
  EXPECT_GT(changed_below, 400);
  // Text pixels (light) near both ends of the line: it was shrunk to fit, not cut off.
  const auto light_in = [&](int x0, int x1) {
    for (int y = stamped.height() - 32; y < stamped.height(); ++y) {
      for (int x = x0; x < x1; ++x) {
        if (stamped.at(x, y)[1] > 100) return true;
      }
    }
    return false;
  };
  EXPECT_TRUE(light_in(0, 40));
  EXPECT_TRUE(light_in(340, 400));
  Image untouched = plain;
  stampCredit(untouched, "");
  EXPECT_EQ(untouched, plain);
  Image empty;
  EXPECT_EQ(expectInputError([&] { stampCredit(empty, "x"); }).field(), "image");
  EXPECT_EQ(expectInputError([&] { stampCredit(untouched, "x", 0.0); }).field(), "size_px");
}

TEST(RenderReport, WallLineSaysLidarAndMapOverlappedAndFitsThePanel) {
  const ReportLine line = lidarMapWallLine(12.44, 7.5);
  EXPECT_NE(line.value.find("overlapped"), std::string::npos) << line.value;
  EXPECT_NE(line.value.find("lidar 12.4 s"), std::string::npos) << line.value;
  EXPECT_NE(line.value.find("map 7.5 s"), std::string::npos) << line.value;
  // On the default panel the label and the right-aligned value stay apart: along the line's row
  // the widest run of columns without text is wider than a text height (a word space is not).
  Report r;
  r.lines = {lidarMapWallLine(1234.5, 987.6)};
  const ReportOptions o;
  const Image sheet = composeReport(r, o);
  const ReportLayout l = reportLayout(r, o);
  const int top = l.row_baselines[0] - static_cast<int>(o.text_size_px);
  const int h = static_cast<int>(1.4 * o.text_size_px);
  int gap = 0, widest = 0;
  bool seen = false;
  for (int x = l.panel.x; x < l.panel.x + l.panel.width; ++x) {
    const bool text = brightPixels(sheet, {x, top, 1, h}) > 0;
    if (text) {
      if (seen) widest = std::max(widest, gap);
      seen = true;
      gap = 0;
    } else {
      ++gap;
    }
  }
  EXPECT_GT(widest, static_cast<int>(o.text_size_px));
}

}  // namespace
}  // namespace rope::render
