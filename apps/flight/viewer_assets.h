#pragma once
// The files viewer.html is made of, compiled into rope_fly_outputs (viewer_assets.cc): the page
// template (apps/flight/viewer.html) and three.js r111 with its GLTFLoader and OrbitControls
// from Debian's libjs-three (MIT licence), read at build time so that neither the build nor the
// page needs the network.

#include <string_view>

namespace rope::sim::viewer_assets {

/// False when the build found no libjs-three: then there is no viewer.html.
[[nodiscard]] bool available();
[[nodiscard]] std::string_view pageTemplate();
[[nodiscard]] std::string_view threeJs();
[[nodiscard]] std::string_view gltfLoaderJs();
[[nodiscard]] std::string_view orbitControlsJs();

}  // namespace rope::sim::viewer_assets
