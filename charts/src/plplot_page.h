#pragma once
// The PLplot side of rope::charts: the lock on PLplot's global state, PNG pages opened and closed
// on a stream of their own, text sizes in pixels, and text measured as the device draws it.
// Internal to the library (charts/src).

#include "rope/charts/chart.h"

#include <mutex>
#include <sstream>
#include <string>
#include <vector>

namespace rope::charts::detail {

/// Held by every caller of PLplot: its state is global.
std::mutex& plplotMutex();

/// @throws ChartError "chart: <field>: <why> (got '<value>')".
[[noreturn]] void fail(const std::string& field, const std::string& value, const std::string& why);

/// `v` as an ostream writes it (for error texts).
std::string num(double v);

/// A file name of its own for a page drawn only to measure or to place things.
std::string scratchPath();

/// Opens a PNG page of w x h pixels on a new PLplot stream. The caller holds plplotMutex().
void beginPage(const std::string& path, int w, int h);

/// Closes the page's stream. @throws ChartError when PLplot wrote nothing to `path`.
void endPage(const std::string& path);

/// Closes the page's stream and removes the partial file at `path`.
void abandonPage(const std::string& path);

/// Removes `path`, a missing file or a failure being no error.
void removeQuietly(const std::string& path);

/// The viewport over the whole page, with world coordinates [0, 1] x [0, 1].
void unitViewport();

/// One PNG page at `path`: beginPage, `draw`, endPage. A throw from `draw` closes the stream and
/// removes the partial file before it goes on.
template <typename Draw>
void drawPage(const std::string& path, int w, int h, const Draw& draw);

/// The character height and the page size, in mm.
void pageMetrics(double& char_mm, double& page_w_mm, double& page_h_mm);

/// The scale of PLplot's default character height that makes text `px` pixels high on a page
/// `page_h_px` tall.
double textScale(double px, int page_h_px);

/// Sets the character height to `px` pixels on a page `page_h_px` tall.
void setTextPx(double px, int page_h_px);

/// The width of `text` at the current character height, in mm, as PLplot's device measures it.
/// Needs a viewport set.
double stringMm(const std::string& text);

/// The paragraphs' lines at the current character height, wrapped to `width_mm`.
std::vector<std::string> wrapMm(const std::string& text, double width_mm);

/// Calls `measure` (widths in mm at text `text_px` high) with the page's pixels per mm across, on
/// a scratch pngcairo page that is removed after; the caller holds plplotMutex().
template <typename Measure>
void onScratchPage(double text_px, const Measure& measure);

// ---- the templates ----

template <typename Draw>
void drawPage(const std::string& path, int w, int h, const Draw& draw) {
  beginPage(path, w, h);
  try {
    draw();
  } catch (...) {
    abandonPage(path);
    throw;
  }
  endPage(path);
}

template <typename Measure>
void onScratchPage(double text_px, const Measure& measure) {
  const std::string path = scratchPath();
  constexpr int kW = 1000, kH = 1000;
  drawPage(path, kW, kH, [&] {
    unitViewport();
    setTextPx(text_px, kH);
    double ch = 0, pw = 0, ph = 0;
    pageMetrics(ch, pw, ph);
    measure(kW / pw);
  });
  removeQuietly(path);
}

}  // namespace rope::charts::detail
