#include "plplot_page.h"

#include <plplot.h>

#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <filesystem>

namespace rope::charts::detail {
namespace {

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

}  // namespace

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

std::string scratchPath() {
  static std::atomic<unsigned> counter{0};
  std::error_code ec;
  auto dir = std::filesystem::temp_directory_path(ec);
  if (ec) dir = ".";
  return (dir / ("rope_charts_scratch_" + std::to_string(::getpid()) + "_" +
                 std::to_string(counter++) + ".png"))
      .string();
}

void beginPage(const std::string& path, int w, int h) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
  PLINT stream = 0;
  plmkstrm(&stream);
  if (stream < 0) throw ChartError("chart: PLplot: no free stream for " + path);
  if (!hasPngCairo()) {
    plend1();
    throw ChartError(
        "chart: PLplot has no 'pngcairo' device (install Debian plplot-driver-cairo): " + path);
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

void abandonPage(const std::string& path) {
  plend1();
  removeQuietly(path);
}

void removeQuietly(const std::string& path) {
  std::error_code ec;
  std::filesystem::remove(path, ec);
}

void unitViewport() {
  plvpor(0.0, 1.0, 0.0, 1.0);
  plwind(0.0, 1.0, 0.0, 1.0);
}

void pageMetrics(double& char_mm, double& page_w_mm, double& page_h_mm) {
  PLFLT def = 0, ht = 0;
  plgchr(&def, &ht);
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgspa(&x0, &x1, &y0, &y1);
  char_mm = ht;
  page_w_mm = x1 - x0;
  page_h_mm = y1 - y0;
}

double textScale(double px, int page_h_px) {
  PLFLT def = 0, ht = 0;
  plgchr(&def, &ht);
  PLFLT x0 = 0, x1 = 0, y0 = 0, y1 = 0;
  plgspa(&x0, &x1, &y0, &y1);
  const double px_per_mm = page_h_px / (y1 - y0);
  return px / (def * px_per_mm);
}

void setTextPx(double px, int page_h_px) { plschr(0.0, textScale(px, page_h_px)); }

// PLplot's own string length is not exported: this is the width pllegend gives a one-entry
// legend of `text` (no sample, no offset, drawn far right of the page: nothing reaches the PNG)
// less its border, 0.4 character heights each side (taken, as pllegend does, in the subpage's
// normalised y units and used across).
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
  pllegend(&w, &h, 0, PL_POSITION_OUTSIDE | PL_POSITION_RIGHT, 1000.0, 0.0, 0.0, 0, 1, 1, 1, 1, 1,
           &none, 0.0, ht / def, 2.0, 0.0, &black, &t, nullptr, nullptr, nullptr, nullptr, nullptr,
           nullptr, nullptr, nullptr, nullptr, nullptr, nullptr);
  const double border = 0.8 * ht / (sy1 - sy0);  // normalised subpage units
  return std::max(0.0, (w * (vx1 - vx0) - border) * (sx1 - sx0));
}

std::vector<std::string> wrapMm(const std::string& text, double width_mm) {
  return wrapWords(text, width_mm, stringMm);
}

}  // namespace rope::charts::detail
