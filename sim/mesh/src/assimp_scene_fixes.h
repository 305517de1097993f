// The leniency of the mesh import about what is not geometry: assimp's data-structure validation
// refuses files that every viewer shows (two cameras named "Camera", a camera whose node name is
// shared); rope needs the validation for the geometry only. These make such files pass it.
#pragma once

#include <string>
#include <vector>

struct aiScene;

namespace rope::sim::assimp_fixes {

// What rope does not use and assimp's validation may still refuse a file for (a camera's clip
// planes, an animation without channels, an embedded texture's format hint, a material's texture
// list): when the validation names one of these, the file is read again without them.
enum Extra : unsigned {
  kCameras = 1U << 0,
  kLights = 1U << 1,
  kAnimations = 1U << 2,
  kBones = 1U << 3,
  kTextures = 1U << 4,
  kMaterials = 1U << 5,
};

struct ExtraKind {
  Extra bit;
  const char* what;
  std::vector<const char*> marks;  // what the validation's messages about it contain
};

// The kind of what is not geometry that a validation error names, or null.
const ExtraKind* extraNamedIn(const std::string& error);

// Deletes the kinds whose bits are set in `drop` from the scene (materials: one default stays).
void dropExtras(aiScene& scene, unsigned drop);

// Renames cameras, lights, their nodes and bones that share names, one warning a group.
void makeNamesUnique(aiScene& scene, std::vector<std::string>& warnings);

// assimp reads an OBJ whose material library (`mtllib`) is missing without its materials and says
// so only in its log: the warning says it here. assimp looks for the library beside the OBJ, then
// for the OBJ's own name with `.mtl`. Lines are read 4 KiB at most (a file without line ends
// costs no memory).
void objMaterialWarnings(const std::string& path, std::vector<std::string>& warnings);

}  // namespace rope::sim::assimp_fixes
