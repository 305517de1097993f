// Writes the small binary OctoMaps (.bt) of fuzz/corpus/fuzz_octomap/ with OctoMap itself:
//   rope_fuzz_make_bt_seeds <seed dir> [<regression dir>]
// Each seed is a valid map PlanningMap::load accepts, a few hundred bytes at most, so that the
// fuzzer starts from OctoMap's real format (header lines, then the node bits). In the regression
// dir it writes huge_extent.bt: two voxels 1200 cells apart on every axis, a few hundred bytes that
// make the planning map rasterise 1.7e9 cells (a small .bt must not make rope allocate
// gigabytes).

#include <octomap/OcTree.h>

#include <cstdio>
#include <cstdlib>
#include <string>

namespace {

void write(octomap::OcTree& tree, const std::string& path) {
  tree.prune();
  if (!tree.writeBinary(path)) {
    std::fprintf(stderr, "cannot write %s\n", path.c_str());
    std::exit(1);
  }
  std::printf("%s: %zu nodes\n", path.c_str(), tree.size());
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 2 && argc != 3) {
    std::fprintf(stderr, "usage: %s <seed dir> [<regression dir>]\n", argv[0]);
    return 2;
  }
  const std::string dir = argv[1];
  {  // A closed 2 m box of occupied walls around free space, at 0.5 m.
    octomap::OcTree tree(0.5);
    for (double x = -1.0; x <= 1.0; x += 0.5) {
      for (double y = -1.0; y <= 1.0; y += 0.5) {
        for (double z = -1.0; z <= 1.0; z += 0.5) {
          const bool wall = x == -1.0 || x == 1.0 || y == -1.0 || y == 1.0 || z == -1.0 || z == 1.0;
          tree.updateNode(octomap::point3d(x, y, z), wall);
        }
      }
    }
    write(tree, dir + "/box.bt");
  }
  {  // One occupied voxel at 0.2 m.
    octomap::OcTree tree(0.2);
    tree.updateNode(octomap::point3d(0.1f, 0.1f, 0.1f), true);
    write(tree, dir + "/voxel.bt");
  }
  {  // A free corridor with one occupied cell and unknown around it, at 1 m.
    octomap::OcTree tree(1.0);
    for (int i = 0; i < 6; ++i) tree.updateNode(octomap::point3d(i + 0.5f, 0.5f, 0.5f), i == 3);
    write(tree, dir + "/corridor.bt");
  }
  if (argc == 3) {
    octomap::OcTree tree(0.1);
    tree.updateNode(octomap::point3d(0.05f, 0.05f, 0.05f), true);
    tree.updateNode(octomap::point3d(120.05f, 120.05f, 120.05f), true);
    write(tree, std::string(argv[2]) + "/huge_extent.bt");
  }
  return 0;
}
