#pragma once
// viewer.html: the page template cut at its markers, and the page streamed with three.js, the
// scene.glb bytes (base64) and metrics.json put in at them.

#include <nlohmann/json.hpp>

#include <array>
#include <cstdint>
#include <ostream>
#include <string>
#include <string_view>
#include <vector>

namespace rope::sim {

/// viewer.html: one self-contained page (three.js r111 from libjs-three, the scene.glb bytes and
/// `metrics` inlined) that opens from file:// with no network; apps/flight/viewer.html. Empty when
/// the build had no libjs-three.
[[nodiscard]] std::string viewerHtml(const std::vector<std::uint8_t>& glb,
                                     const nlohmann::json& metrics);

namespace fly {

/// The viewer template cut at its five markers: [i] comes before marker i, back() after the last.
using ViewerPieces = std::array<std::string_view, 6>;

/// The template's pieces; each marker is the first one after the marker before it.
/// @throws std::logic_error when the template lacks a marker.
[[nodiscard]] ViewerPieces viewerTemplate();

/// viewer.html streamed into `out`: the template's pieces and what goes at each marker, so that
/// neither the page nor the base64 of the glb is held whole in memory.
void writeViewerHtml(std::ostream& out, const ViewerPieces& text,
                     const std::vector<std::uint8_t>& glb, const nlohmann::json& metrics);

}  // namespace fly
}  // namespace rope::sim
