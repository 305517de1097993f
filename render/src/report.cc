#include "rope/render/report.h"

#include "rope/render/errors.h"
#include "rope/render/scene.h"

#include <cairo.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <memory>
#include <string>
#include <vector>

namespace rope::render {
namespace {

constexpr Color kSheet{0.05F, 0.06F, 0.08F};
constexpr Color kPanel{0.12F, 0.13F, 0.17F};
constexpr Color kLabel{0.65F, 0.68F, 0.75F};

struct CairoDeleter {
  void operator()(cairo_t* cr) const { cairo_destroy(cr); }
  void operator()(cairo_surface_t* s) const { cairo_surface_destroy(s); }
  void operator()(cairo_font_options_t* f) const { cairo_font_options_destroy(f); }
};
using Context = std::unique_ptr<cairo_t, CairoDeleter>;
using Surface = std::unique_ptr<cairo_surface_t, CairoDeleter>;
using FontOptions = std::unique_ptr<cairo_font_options_t, CairoDeleter>;

void setColor(cairo_t* cr, const Color& c) { cairo_set_source_rgb(cr, c.r, c.g, c.b); }

void checkPositive(const char* field, double v) {
  if (!std::isfinite(v) || v <= 0.0) {
    throw InputError("", field, std::to_string(v), "must be positive");
  }
}

double lineHeight(const ReportOptions& o) { return std::ceil(1.6 * o.text_size_px); }

// An Image as a cairo ARGB32 surface (opaque). `storage` keeps the pixels alive.
Surface toSurface(const Image& image, std::vector<std::uint32_t>& storage) {
  const int w = image.width();
  const int h = image.height();
  storage.assign(static_cast<std::size_t>(w) * h, 0);
  for (int y = 0; y < h; ++y) {
    for (int x = 0; x < w; ++x) {
      const std::uint8_t* p = image.at(x, y);
      storage[static_cast<std::size_t>(y) * w + x] =
          0xFF000000U | (std::uint32_t{p[0]} << 16) | (std::uint32_t{p[1]} << 8) | p[2];
    }
  }
  auto* bytes = reinterpret_cast<unsigned char*>(storage.data());
  return Surface(cairo_image_surface_create_for_data(bytes, CAIRO_FORMAT_ARGB32, w, h,
                                                     w * static_cast<int>(sizeof(std::uint32_t))));
}

}  // namespace

void ReportOptions::validate() const {
  if (columns <= 0) throw InputError("", "columns", std::to_string(columns), "must be positive");
  checkPositive("cell_width_px", cell_width_px);
  checkPositive("cell_height_px", cell_height_px);
  checkPositive("panel_width_px", panel_width_px);
  checkPositive("title_height_px", title_height_px);
  if (margin_px < 0) {
    throw InputError("", "margin_px", std::to_string(margin_px), "must not be negative");
  }
  checkPositive("title_size_px", title_size_px);
  checkPositive("caption_size_px", caption_size_px);
  checkPositive("text_size_px", text_size_px);
}

ReportLine lidarMapWallLine(double lidar_s, double mapping_s) {
  const auto seconds = [](double s) {
    char buf[32];
    std::snprintf(buf, sizeof(buf), "%.1f s", s);
    return std::string(buf);
  };
  return {"wall", "lidar " + seconds(lidar_s) + ", map " + seconds(mapping_s) + ", overlapped"};
}

std::vector<LegendEntry> fig4Legend() {
  return {{"tree A", colors::kTreeA},           {"tree A rope shortcuts", colors::kTreeAShortcut},
          {"tree B", colors::kTreeB},           {"first path", colors::kRawPath},
          {"RRT-Rope path", colors::kRopePath}, {"home", colors::kHome},
          {"mission end", colors::kMissionEnd}};
}

ReportLayout reportLayout(const Report& report, const ReportOptions& o) {
  o.validate();
  const int view_count = static_cast<int>(report.views.size());
  const int line_count = static_cast<int>(report.lines.size());
  const int legend_count = static_cast<int>(report.legend.size());
  if (view_count == 0 && line_count == 0 && legend_count == 0) {
    throw InputError("", "report", "", "need at least one view, text line or legend entry");
  }
  ReportLayout l;
  const int cols = std::min(o.columns, view_count);
  const int rows = cols == 0 ? 0 : (view_count + cols - 1) / cols;
  const int m = o.margin_px;
  const int grid_w = cols * (o.cell_width_px + m);
  const int grid_h = rows * (o.cell_height_px + m) - (rows > 0 ? m : 0);
  const double lh = lineHeight(o);
  for (int i = 0; i < line_count; ++i) l.row_baselines.push_back(static_cast<int>(lh * (i + 1)));
  const int legend_start = line_count + (line_count > 0 && legend_count > 0 ? 1 : 0);
  for (int i = 0; i < legend_count; ++i) {
    l.row_baselines.push_back(static_cast<int>(lh * (legend_start + i + 1)));
  }
  const int text_h = static_cast<int>(lh * (legend_start + legend_count + 1));
  l.width_px = m + grid_w + o.panel_width_px + m;
  l.title = {m, 0, l.width_px - 2 * m, o.title_height_px};
  for (int i = 0; i < view_count; ++i) {
    l.cells.push_back({m + (i % cols) * (o.cell_width_px + m),
                       o.title_height_px + (i / cols) * (o.cell_height_px + m), o.cell_width_px,
                       o.cell_height_px});
  }
  l.panel = {m + grid_w, o.title_height_px, o.panel_width_px, std::max(grid_h, text_h)};
  for (int& b : l.row_baselines) b += l.panel.y;
  l.height_px = o.title_height_px + l.panel.height + m;
  return l;
}

namespace {

// The parts of composeReport, drawn in this order on the sheet.

void drawTitle(cairo_t* cr, const Report& report, const ReportLayout& l, const ReportOptions& o) {
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
  cairo_set_font_size(cr, o.title_size_px);
  setColor(cr, colors::kText);
  cairo_move_to(cr, l.title.x, l.title.y + 0.5 * l.title.height + 0.35 * o.title_size_px);
  cairo_show_text(cr, report.title.c_str());
}

// Views, scaled to fit their cell, centred, each with a caption in its top-left corner.
void drawViews(cairo_t* cr, const Report& report, const ReportLayout& l, const ReportOptions& o) {
  const std::vector<ReportView>& views = report.views;
  for (std::size_t i = 0; i < views.size(); ++i) {
    const ReportLayout::Rect& c = l.cells[i];
    const Image& img = views[i].image;
    std::vector<std::uint32_t> storage;
    Surface src = toSurface(img, storage);
    const double scale = std::min(static_cast<double>(c.width) / img.width(),
                                  static_cast<double>(c.height) / img.height());
    const double w = img.width() * scale;
    const double h = img.height() * scale;
    cairo_save(cr);
    cairo_rectangle(cr, c.x, c.y, c.width, c.height);
    cairo_clip(cr);
    cairo_translate(cr, c.x + 0.5 * (c.width - w), c.y + 0.5 * (c.height - h));
    cairo_scale(cr, scale, scale);
    cairo_set_source_surface(cr, src.get(), 0.0, 0.0);
    cairo_pattern_set_filter(cairo_get_source(cr), CAIRO_FILTER_GOOD);
    cairo_paint(cr);
    cairo_restore(cr);
    if (!views[i].caption.empty()) {
      cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
      cairo_set_font_size(cr, o.caption_size_px);
      cairo_text_extents_t ext;
      cairo_text_extents(cr, views[i].caption.c_str(), &ext);
      const double pad = 0.4 * o.caption_size_px;
      cairo_set_source_rgba(cr, 0.0, 0.0, 0.0, 0.6);
      cairo_rectangle(cr, c.x, c.y, ext.x_advance + 2 * pad, o.caption_size_px + 2 * pad);
      cairo_fill(cr);
      setColor(cr, colors::kText);
      cairo_move_to(cr, c.x + pad, c.y + pad + 0.85 * o.caption_size_px);
      cairo_show_text(cr, views[i].caption.c_str());
    }
  }
}

// Text panel: labels on the left, values right-aligned; then the legend, a swatch (a thick
// stroke, like the lines it stands for) and the label.
void drawPanel(cairo_t* cr, const Report& report, const ReportLayout& l, const ReportOptions& o) {
  const std::vector<ReportLine>& lines = report.lines;
  const ReportLayout::Rect& p = l.panel;
  setColor(cr, kPanel);
  cairo_rectangle(cr, p.x, p.y, p.width, p.height);
  cairo_fill(cr);
  const double pad = o.text_size_px;
  cairo_set_font_size(cr, o.text_size_px);
  for (std::size_t i = 0; i < lines.size(); ++i) {
    const double baseline = l.row_baselines[i];
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
    setColor(cr, kLabel);
    cairo_move_to(cr, p.x + pad, baseline);
    cairo_show_text(cr, lines[i].label.c_str());
    cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_BOLD);
    cairo_text_extents_t ext;
    cairo_text_extents(cr, lines[i].value.c_str(), &ext);
    setColor(cr, colors::kText);
    cairo_move_to(cr, p.x + p.width - pad - ext.x_advance, baseline);
    cairo_show_text(cr, lines[i].value.c_str());
  }
  // Legend.
  cairo_select_font_face(cr, "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL, CAIRO_FONT_WEIGHT_NORMAL);
  for (std::size_t i = 0; i < report.legend.size(); ++i) {
    const double baseline = l.row_baselines[lines.size() + i];
    const double mid = baseline - 0.35 * o.text_size_px;
    setColor(cr, report.legend[i].color);
    cairo_rectangle(cr, p.x + pad, mid - 0.25 * o.text_size_px, 2.0 * o.text_size_px,
                    0.5 * o.text_size_px);
    cairo_fill(cr);
    setColor(cr, colors::kText);
    cairo_move_to(cr, p.x + pad + 2.6 * o.text_size_px, baseline);
    cairo_show_text(cr, report.legend[i].label.c_str());
  }
}

// The sheet's pixels (cairo's ARGB32, native endian) as an RGB image.
Image sheetImage(cairo_surface_t* sheet, const ReportLayout& l) {
  Image out(l.width_px, l.height_px, 3);
  const unsigned char* data = cairo_image_surface_get_data(sheet);
  const int stride = cairo_image_surface_get_stride(sheet);
  for (int y = 0; y < l.height_px; ++y) {
    for (int x = 0; x < l.width_px; ++x) {
      std::uint32_t px;
      std::memcpy(&px, data + static_cast<std::size_t>(y) * stride + 4 * x, sizeof(px));
      std::uint8_t* dst = out.at(x, y);
      dst[0] = static_cast<std::uint8_t>((px >> 16) & 0xFF);
      dst[1] = static_cast<std::uint8_t>((px >> 8) & 0xFF);
      dst[2] = static_cast<std::uint8_t>(px & 0xFF);
    }
  }
  return out;
}

}  // namespace

Image composeReport(const Report& report, const ReportOptions& o) {
  const std::vector<ReportView>& views = report.views;
  for (std::size_t i = 0; i < views.size(); ++i) {
    if (views[i].image.empty()) {
      throw InputError("", "views[" + std::to_string(i) + "]", views[i].caption,
                       "view image is empty");
    }
  }
  const ReportLayout l = reportLayout(report, o);

  Surface sheet(cairo_image_surface_create(CAIRO_FORMAT_ARGB32, l.width_px, l.height_px));
  if (cairo_surface_status(sheet.get()) != CAIRO_STATUS_SUCCESS) {
    throw RenderError("cairo cannot create a " + std::to_string(l.width_px) + "x" +
                      std::to_string(l.height_px) + " surface");
  }
  Context cr(cairo_create(sheet.get()));
  // Grey anti-aliasing without hinting: glyph pixels depend on the font and cairo only.
  FontOptions fo(cairo_font_options_create());
  cairo_font_options_set_antialias(fo.get(), CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo.get(), CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo.get(), CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr.get(), fo.get());
  setColor(cr.get(), kSheet);
  cairo_paint(cr.get());
  drawTitle(cr.get(), report, l, o);
  drawViews(cr.get(), report, l, o);
  drawPanel(cr.get(), report, l, o);
  cairo_surface_flush(sheet.get());
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
    throw RenderError(std::string("cairo failed: ") +
                      cairo_status_to_string(cairo_status(cr.get())));
  }
  return sheetImage(sheet.get(), l);
}

void stampCredit(Image& image, const std::string& text, double size_px) {
  if (text.empty()) return;
  if (image.empty()) throw InputError("", "image", "0x0", "cannot stamp an empty image");
  checkPositive("size_px", size_px);
  std::vector<std::uint32_t> storage;
  Surface surface = toSurface(image, storage);
  Context cr(cairo_create(surface.get()));
  FontOptions fo(cairo_font_options_create());
  cairo_font_options_set_antialias(fo.get(), CAIRO_ANTIALIAS_GRAY);
  cairo_font_options_set_hint_style(fo.get(), CAIRO_HINT_STYLE_NONE);
  cairo_font_options_set_hint_metrics(fo.get(), CAIRO_HINT_METRICS_OFF);
  cairo_set_font_options(cr.get(), fo.get());
  cairo_select_font_face(cr.get(), "DejaVu Sans", CAIRO_FONT_SLANT_NORMAL,
                         CAIRO_FONT_WEIGHT_NORMAL);
  const double w = image.width();
  const double h = image.height();
  double size = std::min(size_px, 0.5 * h);
  cairo_set_font_size(cr.get(), size);
  cairo_text_extents_t ext;
  cairo_text_extents(cr.get(), text.c_str(), &ext);
  const double room = w - size;  // half a size of margin each side
  if (ext.x_advance > room && ext.x_advance > 0.0) {
    size *= std::max(room, 1.0) / ext.x_advance;
    cairo_set_font_size(cr.get(), size);
  }
  const double strip = std::ceil(1.6 * size);
  cairo_set_source_rgba(cr.get(), kSheet.r, kSheet.g, kSheet.b, 0.8);
  cairo_rectangle(cr.get(), 0.0, h - strip, w, strip);
  cairo_fill(cr.get());
  setColor(cr.get(), kLabel);
  cairo_move_to(cr.get(), 0.5 * size, h - 0.45 * strip + 0.35 * size);
  cairo_show_text(cr.get(), text.c_str());
  cairo_surface_flush(surface.get());
  if (cairo_status(cr.get()) != CAIRO_STATUS_SUCCESS) {
    throw RenderError(std::string("cairo failed: ") +
                      cairo_status_to_string(cairo_status(cr.get())));
  }
  const int width = image.width();
  for (int y = 0; y < image.height(); ++y) {
    for (int x = 0; x < width; ++x) {
      const std::uint32_t px = storage[static_cast<std::size_t>(y) * width + x];
      std::uint8_t* dst = image.at(x, y);
      dst[0] = static_cast<std::uint8_t>((px >> 16) & 0xFF);
      dst[1] = static_cast<std::uint8_t>((px >> 8) & 0xFF);
      dst[2] = static_cast<std::uint8_t>(px & 0xFF);
    }
  }
}

}  // namespace rope::render
