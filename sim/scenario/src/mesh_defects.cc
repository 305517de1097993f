#include "rope/sim/scenario/mesh_defects.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"
#include "defect_tools.h"

#include <string>
#include <utility>
#include <vector>

namespace rope::sim {

using namespace defects;  // NOLINT(google-build-using-namespace): the zoo's own helpers

const std::vector<DefectKind>& allDefectKinds() {
  static const std::vector<DefectKind> kinds = {
      DefectKind::kRoofless,       DefectKind::kOpenEnds,   DefectKind::kFloorHole,
      DefectKind::kInsideOut,      DefectKind::kYUp,        DefectKind::kCentimetres,
      DefectKind::kCentimetresDae, DefectKind::kStrayParts, DefectKind::kDupNames,
      DefectKind::kQuads};
  return kinds;
}

std::string toString(DefectKind kind) {
  switch (kind) {
    case DefectKind::kRoofless:
      return "roofless";
    case DefectKind::kOpenEnds:
      return "open-ends";
    case DefectKind::kFloorHole:
      return "floor-hole";
    case DefectKind::kInsideOut:
      return "inside-out";
    case DefectKind::kYUp:
      return "y-up";
    case DefectKind::kCentimetres:
      return "centimetres";
    case DefectKind::kCentimetresDae:
      return "centimetres-dae";
    case DefectKind::kStrayParts:
      return "stray-parts";
    case DefectKind::kDupNames:
      return "dup-names";
    case DefectKind::kQuads:
      return "quads";
  }
  return "unknown";
}

std::string describe(DefectKind kind) {
  switch (kind) {
    case DefectKind::kRoofless:
      return "the roof removed: floor and walls, open at the top (PLY)";
    case DefectKind::kOpenEnds:
      return "the drift ends cut open (PLY)";
    case DefectKind::kFloorHole:
      return "a hole in the floor, the only opening (PLY)";
    case DefectKind::kInsideOut:
      return "every triangle reversed (PLY)";
    case DefectKind::kYUp:
      return "+y up, untagged (OBJ)";
    case DefectKind::kCentimetres:
      return "centimetres, untagged (PLY)";
    case DefectKind::kCentimetresDae:
      return "centimetres, tagged <unit meter=\"0.01\"> (COLLADA)";
    case DefectKind::kStrayParts:
      return "small disconnected parts in, under and past the stope (PLY)";
    case DefectKind::kDupNames:
      return "cameras, lights and materials sharing names (COLLADA)";
    case DefectKind::kQuads:
      return "quads and pentagons, a missing .mtl (OBJ)";
  }
  return "unknown";
}

DefectKind parseDefectKind(const std::string& text, const std::string& field) {
  std::string names;
  for (const DefectKind k : allDefectKinds()) {
    if (toString(k) == text) return k;
    names += (names.empty() ? "" : ", ") + toString(k);
  }
  throw InputError("", field, text, "unknown defect (known: " + names + ")");
}

std::string defectExtension(DefectKind kind) {
  switch (kind) {
    case DefectKind::kYUp:
    case DefectKind::kQuads:
      return ".obj";
    case DefectKind::kCentimetresDae:
    case DefectKind::kDupNames:
      return ".dae";
    default:
      return ".ply";
  }
}

MeshDefect makeDefect(const TriangleMesh& source, DefectKind kind, std::uint64_t seed) {
  if (source.triangles.empty())
    throw InputError("", "--env", "", "the source mesh has no triangles");
  MeshDefect d;
  d.kind = kind;
  d.seed = seed;
  switch (kind) {
    case DefectKind::kRoofless:
      return roofless(source, std::move(d));
    case DefectKind::kOpenEnds:
      return openEnds(source, std::move(d));
    case DefectKind::kFloorHole:
      return floorHole(source, std::move(d));
    case DefectKind::kInsideOut:
      return insideOut(source, std::move(d));
    case DefectKind::kYUp:
      return yUp(source, std::move(d));
    case DefectKind::kCentimetres:
      return centimetres(source, std::move(d), false);
    case DefectKind::kCentimetresDae:
      return centimetres(source, std::move(d), true);
    case DefectKind::kStrayParts:
      return strayParts(source, std::move(d));
    case DefectKind::kDupNames:
      return dupNames(source, std::move(d));
    case DefectKind::kQuads:
      return quads(source, std::move(d));
  }
  cannot(kind, "unknown defect");
}

}  // namespace rope::sim
