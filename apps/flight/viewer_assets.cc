#include "viewer_assets.h"

// Each file is put in .rodata by the assembler's .incbin (the paths are compile definitions set
// by apps/flight/CMakeLists.txt), between a begin and an end symbol: no generated source, no
// string-literal limits, and the bytes exactly as installed.
#define ROPE_INCBIN(name, file)                                                             \
  __asm__(                                                                                  \
      ".pushsection .rodata\n"                                                              \
      ".balign 16\n"                                                                        \
      ".local rope_asset_" #name                                                            \
      "_begin\n"                                                                            \
      "rope_asset_" #name                                                                   \
      "_begin:\n"                                                                           \
      ".incbin \"" file                                                                     \
      "\"\n"                                                                                \
      ".local rope_asset_" #name                                                            \
      "_end\n"                                                                              \
      "rope_asset_" #name                                                                   \
      "_end:\n"                                                                             \
      ".byte 0\n"                                                                           \
      ".popsection\n");                                                                     \
  extern "C" __attribute__((visibility("hidden"))) const char rope_asset_##name##_begin[];  \
  extern "C" __attribute__((visibility("hidden"))) const char rope_asset_##name##_end[];    \
  std::string_view name##View() {                                                           \
    return {rope_asset_##name##_begin,                                                      \
            static_cast<std::size_t>(rope_asset_##name##_end - rope_asset_##name##_begin)}; \
  }

namespace rope::sim::viewer_assets {
namespace {
ROPE_INCBIN(page, ROPE_VIEWER_TEMPLATE)
#if ROPE_HAVE_THREE_JS
ROPE_INCBIN(three, ROPE_THREE_JS)
ROPE_INCBIN(gltf, ROPE_THREE_GLTF_LOADER)
ROPE_INCBIN(orbit, ROPE_THREE_ORBIT_CONTROLS)
#endif
}  // namespace

bool available() { return ROPE_HAVE_THREE_JS != 0; }
std::string_view pageTemplate() { return pageView(); }
#if ROPE_HAVE_THREE_JS
std::string_view threeJs() { return threeView(); }
std::string_view gltfLoaderJs() { return gltfView(); }
std::string_view orbitControlsJs() { return orbitView(); }
#else
std::string_view threeJs() { return {}; }
std::string_view gltfLoaderJs() { return {}; }
std::string_view orbitControlsJs() { return {}; }
#endif

}  // namespace rope::sim::viewer_assets
