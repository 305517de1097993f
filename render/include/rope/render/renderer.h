#pragma once
/// @file
/// Off-screen OpenGL rendering of a Scene with OSMesa (Mesa's software rasteriser: llvmpipe or
/// softpipe; no display, no GPU).

#include "rope/render/camera.h"
#include "rope/render/image.h"
#include "rope/render/scene.h"

#include <memory>

namespace rope::render {

/// How the stope is opened up so that what lies inside it (trees, paths, markers) is visible
/// from a camera outside it. A scene's own Scene::cut_plane, when set, replaces it.
enum class CutAway {
  /// No cut: walls hide what is behind them.
  kNone,
  /// Default. Mesh triangles whose normal points away from the camera are culled. Since mesh
  /// normals point into the free space, the walls between the camera and the cavity face away
  /// from it and vanish, while the far walls show their inner face (a "dollhouse" view). Voxel
  /// cubes have no inside, so voxels are cut by the near-half clip plane of kNearHalf.
  kBackFaces,
  /// Meshes and voxels are clipped by a plane perpendicular to the view direction, through the
  /// scene's bounding box at `clip_depth_fraction` of its depth: everything nearer is removed,
  /// whatever the winding. Lines, paths and markers are never clipped.
  kNearHalf,
};

/// Renderer settings. Sizes are those of the output image.
struct RenderOptions {
  int width_px = 1600;
  int height_px = 1200;
  /// Supersampling factor per axis (1 to 4): the scene is drawn at width_px * supersample and
  /// box-filtered down, which anti-aliases edges and lines.
  int supersample = 2;
  Color background = colors::kBackground;
  CutAway cut_away = CutAway::kBackFaces;
  /// kNearHalf (and voxels under kBackFaces): clip plane depth as a fraction of the scene box's
  /// extent along the view direction, 0 = nearest corner, 1 = farthest.
  double clip_depth_fraction = 0.5;
  float ambient = 0.30F;    ///< ambient light intensity
  float headlight = 0.75F;  ///< diffuse intensity of the light at the eye
  /// Depth cue on meshes and voxels: linear fog towards the background colour, none at the
  /// nearest corner of the visible box and this fraction at its farthest; 0 turns it off. Lines,
  /// paths and markers keep their exact colour.
  float depth_cue = 0.3F;

  /// @throws InputError naming the field for sizes <= 0, supersample outside [1, 4],
  ///         clip_depth_fraction outside [0, 1], depth_cue outside [0, 1) or negative or
  ///         non-finite light intensities.
  void validate() const;
};

/// Draws scenes into images with its own OSMesa context. Lighting: ambient plus a directional
/// headlight coming from the camera, tilted about 28 deg up and to the left of the view axis;
/// two-sided on meshes. Lines and paths are unlit (drawn in their exact colour). Drawing is
/// deterministic: the same scene, camera and options give the same bytes on one machine,
/// whatever llvmpipe's thread count.
///
/// GL entry points are taken from OSMesaGetProcAddress, so the renderer works even when another
/// libGL (glvnd, e.g. pulled in by VTK's rendering modules) is linked into the process.
///
/// Threads: an OSMesa context is current on one thread at a time. A Renderer must be used from a
/// single thread (one Renderer per thread is fine). Not copyable.
class Renderer {
 public:
  /// Creates the OSMesa context (compat profile, RGBA, 24-bit depth).
  /// @throws InputError for invalid options or a size above OSMesa's maximum,
  ///         RenderError when OSMesa cannot create the context.
  explicit Renderer(const RenderOptions& options = {});
  ~Renderer();
  Renderer(const Renderer&) = delete;
  Renderer& operator=(const Renderer&) = delete;

  [[nodiscard]] const RenderOptions& options() const;

  /// Renders `scene` seen by `camera` into an RGB image of width_px x height_px.
  /// @throws InputError for an invalid scene or camera (see their validate()).
  [[nodiscard]] Image render(const Scene& scene, const Camera& camera);
  /// Renders with fitCamera(preset, scene.bounds(), width / height).
  /// @throws InputError also when nothing is visible (empty bounds).
  [[nodiscard]] Image render(const Scene& scene, CameraPreset preset);

  /// The GL_RENDERER string of the context (e.g. "llvmpipe (LLVM 15.0.6, 256 bits)").
  [[nodiscard]] std::string glRenderer();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace rope::render
