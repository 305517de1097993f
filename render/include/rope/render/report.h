#pragma once
/// @file
/// The report sheet: a title, rendered views in a grid, and a text panel of key figures, laid out
/// with cairo (DejaVu Sans through fontconfig, grey anti-aliasing, no hinting, so the text pixels
/// are deterministic on one machine).

#include "rope/render/image.h"
#include "rope/render/scene.h"

#include <string>
#include <vector>

namespace rope::render {

/// One line of the text panel, e.g. {"path cost", "41.23 m"}.
struct ReportLine {
  std::string label;
  std::string value;
};

/// The panel's line of the wall-clock times of ray casting and of map insertion. The map
/// insertion runs beside the ray casting, so the two overlap (their sum may exceed the flight's
/// wall time) and the line says so: {"wall", "lidar 12.4 s, map 7.5 s, overlapped"}, one decimal.
[[nodiscard]] ReportLine lidarMapWallLine(double lidar_s, double mapping_s);

/// One view of the grid with its caption, e.g. {"oblique", renderer.render(...)}.
struct ReportView {
  std::string caption;
  Image image;
};

/// Layout of the sheet. Views are scaled, keeping their aspect ratio, into cells of
/// cell_width_px x cell_height_px arranged in `columns` columns; the text panel sits to the right
/// of the grid; the title runs across the top.
struct ReportOptions {
  int columns = 2;
  int cell_width_px = 800;
  int cell_height_px = 600;
  int panel_width_px = 720;
  int title_height_px = 90;
  int margin_px = 20;
  double title_size_px = 40.0;
  double caption_size_px = 22.0;
  double text_size_px = 24.0;

  /// @throws InputError naming the field when a size is not positive (margin_px may be 0).
  void validate() const;
};

/// One legend entry of the text panel: a colour swatch and its label.
struct LegendEntry {
  std::string label;
  Color color;
};

/// The legend of the paper's Fig. 4 with our colours: tree A, its rope shortcuts, tree B, the
/// raw and the rope-shortened paths, home and mission end.
[[nodiscard]] std::vector<LegendEntry> fig4Legend();

/// What goes on the sheet.
struct Report {
  std::string title;
  std::vector<ReportView> views;    ///< in the grid, row-major
  std::vector<ReportLine> lines;    ///< key figures, in the panel
  std::vector<LegendEntry> legend;  ///< below the figures; may be empty
};

/// Composes the sheet as an RGB image (write it with savePng). At least one view, line or legend
/// entry is needed.
/// @throws InputError naming "views[i]" for an empty view image, "report" when there is nothing
///         to show, or a field of `options`; RenderError when cairo fails.
[[nodiscard]] Image composeReport(const Report& report, const ReportOptions& options = {});

/// Writes `text` in one line on a dark strip along the bottom edge of `image` (light DejaVu Sans,
/// `size_px` high, smaller when the line would be wider than the image): how a render credits the
/// mesh it shows (name, author, licence). An empty text leaves the image as it is.
/// @throws InputError for an empty image or a size that is not positive; RenderError when cairo
///         fails.
void stampCredit(Image& image, const std::string& text, double size_px = 20.0);

/// Where composeReport puts things, for callers and tests: pixel rectangles in the sheet.
struct ReportLayout {
  struct Rect {
    int x = 0;
    int y = 0;
    int width = 0;
    int height = 0;
  };
  int width_px = 0;
  int height_px = 0;
  Rect title;
  std::vector<Rect> cells;  ///< one per view, row-major
  Rect panel;
  /// Baseline y of text row i of the panel (lines first, then a blank row and the legend).
  std::vector<int> row_baselines;
};

/// The layout composeReport uses for `report` (only the counts of views, lines and legend
/// entries matter). @throws InputError as composeReport.
[[nodiscard]] ReportLayout reportLayout(const Report& report, const ReportOptions& options = {});

}  // namespace rope::render
