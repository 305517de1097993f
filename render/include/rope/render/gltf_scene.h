#pragma once
/// @file
/// A Scene written as one glTF 2.0 binary (.glb): every layer a named node with a named material,
/// for viewers such as three.js, Blender, Foxglove or assimp. Plain geometry only, like the rest
/// of rope::render.
///
/// What each layer becomes (one node per layer name; layers that share a name, e.g. one VoxelSet
/// per OctoMap leaf size, are merged into that node):
/// - TriangleMesh: triangles (mode 4) with POSITION, NORMAL (when the mesh has normals) and
///   uint32 indices; single-sided, wound as the scene requires (normals into the free space), so
///   that a viewer's back-face culling cuts the near walls away as the renderer does. `crop` is
///   not applied: the whole mesh is written.
/// - VoxelSet: the surface of the union of its cubes: faces shared by two cubes of one set are
///   dropped and the coplanar faces left are merged into rectangles (voxelSurface below), so a
///   wall of cells costs a few quads, not six faces per cell; the rectangles share their corners
///   and no NORMAL is written (viewers shade it flat, as the glTF specification asks). Per-voxel
///   colours are not written.
/// - LineSet: LINES (mode 1), two vertices per segment; Polyline: LINE_STRIP (mode 3). Both carry
///   the KHR_materials_unlit extension (a line has no normal to shade).
/// - MarkerSet: an icosphere of radius_m around each point (triangles; min_radius_px is a
///   property of an image and is not written).
/// Materials are metallic 0, roughness 1, baseColorFactor = the layer's colour converted from
/// sRGB (the values rope's palette gives the renderer's pixels) to linear, as glTF requires;
/// a glTF viewer that writes sRGB shows the renderer's colours. Each material's extras hold the
/// palette value as given (`"srgb": [r, g, b]`), and each node's extras its layer kind and
/// whether the layer is visible in the scene (`"kind"`, `"visible"`).
///
/// Positions are float32 relative to an origin (the centre of the scene's bounds rounded to
/// whole metres, each node's translation), so that mine coordinates far from zero keep their
/// precision. The bytes depend on the scene and options alone: the same input gives the same file.

#include "rope/render/scene.h"

#include <cstdint>
#include <string>
#include <vector>

namespace rope::render {

/// Per-vertex values of one Polyline layer written as an application-specific attribute
/// (glTF: a semantic that starts with '_'), e.g. "_TIME" for the time of each trajectory sample.
struct GltfAttribute {
  std::string layer;          ///< the Polyline's name
  std::string semantic;       ///< "_NAME": '_' then upper-case letters, digits or '_'
  std::vector<float> values;  ///< one per point of the polyline
};

struct GltfOptions {
  std::vector<GltfAttribute> attributes;
  /// Icosphere refinement of the markers: 0 is an icosahedron (20 triangles), each step x4.
  int marker_subdivisions = 2;
  /// A JSON object (its text) written as the glTF scene's extras; empty: none.
  std::string scene_extras_json;
  /// The asset's generator string.
  std::string generator = "rope::render glTF writer";
};

/// The scene as GLB bytes (header, JSON chunk, BIN chunk).
/// @throws InputError as Scene::validate(), for an attribute naming no Polyline, a semantic that
///         does not start with '_', a value count that is not the polyline's point count, a
///         non-finite value, or marker_subdivisions outside [0, 5].
[[nodiscard]] std::vector<std::uint8_t> encodeGlb(const Scene& scene,
                                                  const GltfOptions& options = {});

/// The outer surface of a set of cubes as a triangle mesh: a face between two cubes of the set is
/// dropped, the remaining faces of each plane are merged greedily into rectangles (two
/// triangles each, wound counter-clockwise seen from outside the cubes, flat normals, four
/// vertices each). Cubes are snapped to the grid of the first centre with edge size_m.
/// @throws InputError as VoxelSet::validate().
[[nodiscard]] TriangleMesh voxelSurface(const VoxelSet& voxels);

}  // namespace rope::render
