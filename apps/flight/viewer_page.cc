#include "viewer_page.h"

#include "viewer_assets.h"

#include <sstream>
#include <stdexcept>

namespace rope::sim {
namespace fly {
namespace {

// The base64 of `bytes` (padded), written in chunks: the whole text never exists at once.
void writeBase64(std::ostream& out, const std::vector<std::uint8_t>& bytes) {
  static constexpr char kAlphabet[] =
      "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::array<char, 16384> buf;  // a multiple of 4
  std::size_t n = 0;
  const auto flush = [&] {
    out.write(buf.data(), static_cast<std::streamsize>(n));
    n = 0;
  };
  std::size_t i = 0;
  for (; i + 2 < bytes.size(); i += 3) {
    if (n == buf.size()) flush();
    const std::uint32_t v = static_cast<std::uint32_t>(bytes[i]) << 16 |
                            static_cast<std::uint32_t>(bytes[i + 1]) << 8 | bytes[i + 2];
    buf[n++] = kAlphabet[(v >> 18) & 63U];
    buf[n++] = kAlphabet[(v >> 12) & 63U];
    buf[n++] = kAlphabet[(v >> 6) & 63U];
    buf[n++] = kAlphabet[v & 63U];
  }
  if (i < bytes.size()) {
    if (n == buf.size()) flush();
    std::uint32_t v = static_cast<std::uint32_t>(bytes[i]) << 16;
    if (i + 1 < bytes.size()) v |= static_cast<std::uint32_t>(bytes[i + 1]) << 8;
    buf[n++] = kAlphabet[(v >> 18) & 63U];
    buf[n++] = kAlphabet[(v >> 12) & 63U];
    buf[n++] = i + 1 < bytes.size() ? kAlphabet[(v >> 6) & 63U] : '=';
    buf[n++] = '=';
  }
  flush();
}

// Text that may sit inside a <script> element: "</" cannot close it ("<\/" means the same in JSON
// strings and JavaScript string literals). Written as it goes, not copied.
void writeScriptSafe(std::ostream& out, std::string_view text) {
  for (auto at = text.find("</"); at != std::string_view::npos; at = text.find("</")) {
    out.write(text.data(), static_cast<std::streamsize>(at));
    out.write("<\\/", 3);
    text.remove_prefix(at + 2);
  }
  out.write(text.data(), static_cast<std::streamsize>(text.size()));
}

// The viewer template's markers, in page order.
constexpr std::array<std::string_view, 5> kViewerMarkers = {
    "@@ROPE_THREE_JS@@", "@@ROPE_GLTF_LOADER_JS@@", "@@ROPE_ORBIT_CONTROLS_JS@@",
    "@@ROPE_SCENE_GLB_BASE64@@", "@@ROPE_METRICS_JSON@@"};

static_assert(std::tuple_size_v<ViewerPieces> == kViewerMarkers.size() + 1);

}  // namespace

// The template's pieces; each marker is the first one after the marker before it.
// @throws std::logic_error when the template lacks a marker.
ViewerPieces viewerTemplate() {
  const std::string_view page = viewer_assets::pageTemplate();
  ViewerPieces text;
  std::size_t from = 0;
  for (std::size_t i = 0; i < kViewerMarkers.size(); ++i) {
    const auto at = page.find(kViewerMarkers[i], from);
    if (at == std::string_view::npos) {
      throw std::logic_error("viewer.html template lacks " + std::string(kViewerMarkers[i]));
    }
    text[i] = page.substr(from, at - from);
    from = at + kViewerMarkers[i].size();
  }
  text.back() = page.substr(from);
  return text;
}

// viewer.html streamed into `out`: the template's pieces and what goes at each marker, so that
// neither the page nor the base64 of the glb is held whole in memory.
void writeViewerHtml(std::ostream& out, const ViewerPieces& text,
                     const std::vector<std::uint8_t>& glb, const nlohmann::json& metrics) {
  const auto piece = [&](std::size_t i) {
    out.write(text[i].data(), static_cast<std::streamsize>(text[i].size()));
  };
  piece(0);
  writeScriptSafe(out, viewer_assets::threeJs());
  piece(1);
  writeScriptSafe(out, viewer_assets::gltfLoaderJs());
  piece(2);
  writeScriptSafe(out, viewer_assets::orbitControlsJs());
  piece(3);
  writeBase64(out, glb);
  piece(4);
  writeScriptSafe(out, metrics.dump());
  piece(5);
}

}  // namespace fly

std::string viewerHtml(const std::vector<std::uint8_t>& glb, const nlohmann::json& metrics) {
  if (!viewer_assets::available()) return {};
  const auto text = fly::viewerTemplate();
  std::ostringstream page;
  fly::writeViewerHtml(page, text, glb, metrics);
  return std::move(page).str();
}

}  // namespace rope::sim
