// rope_mesh inspect FILE: what a mesh is made of before rope flies in it (triangles, bounds,
// components, holes, non-manifold edges, orientation, up axis) and the scenario options that fix
// what is wrong; --json for scripts, --point to check points (winding number, free, clearance).
#include "mesh_flags.h"
#include "rope/sim/core/cli.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/mesh/mesh.h"
#include "rope/sim/mesh/mesh_inspection.h"
#include "rope/sim/mesh/mesh_options.h"
#include "rope/sim/mesh/mesh_world.h"

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <iostream>
#include <string>
#include <vector>

namespace {

using namespace rope::sim;

nlohmann::json vec(const Eigen::Vector3d& v) {
  return nlohmann::json::array({v.x(), v.y(), v.z()});
}

std::string text(const Eigen::Vector3d& v) {
  char buf[128];
  std::snprintf(buf, sizeof buf, "[%.2f, %.2f, %.2f]", v.x(), v.y(), v.z());
  return buf;
}

// The file's own tags: its format, whether it can be tagged, its up axis and unit.
nlohmann::json fileTagJson(const MeshInspection& r) {
  return {
      {"format", r.file_tag.format},
      {"can_tag", r.file_tag.can_tag},
      {"up_axis",
       r.file_tag.up_axis.empty() ? nlohmann::json(nullptr) : nlohmann::json(r.file_tag.up_axis)},
      {"unit_m", r.file_tag.unit_m ? nlohmann::json(*r.file_tag.unit_m) : nlohmann::json(nullptr)},
      {"unit_name", r.file_tag.unit_name}};
}

// The up-axis hint: its choice, and the evidence of each signed axis and each axis pair.
nlohmann::json upAxisHintJson(const UpAxisHint& h) {
  nlohmann::json axes = nlohmann::json::array();
  for (const UpAxisEvidence& e : h.axes) {
    axes.push_back({{"axis", toString(e.axis)},
                    {"up_facing_m2", e.up_facing_m2},
                    {"up_facing_height", e.up_facing_height},
                    {"level_m2", e.level_m2},
                    {"largest_patch_m2", e.largest_patch_m2},
                    {"largest_patch_height", e.largest_patch_height},
                    {"floor_over_roof", e.floor_over_roof},
                    {"patch_floor_over_roof", e.patch_floor_over_roof},
                    {"level_floor_over_roof", e.level_floor_over_roof},
                    {"sign", e.sign},
                    {"floor_low", e.floor_low},
                    {"score", e.score}});
  }
  nlohmann::json pairs = nlohmann::json::array();
  for (int i = 0; i < 3; ++i) {
    pairs.push_back({{"axis", std::string(1, static_cast<char>('x' + i))},
                     {"horizontal_share", h.horizontal_share[i]},
                     {"normal_moment", h.normal_moment[i]},
                     {"level_share", h.level_share[i]},
                     {"thinnest", h.thinnest[i]},
                     {"openings_across", h.openings_across[i]},
                     {"score", h.pair_score[i]}});
  }
  return {
      {"axis", h.axis ? nlohmann::json(toString(*h.axis)) : nlohmann::json(nullptr)},
      {"vertical", h.vertical ? nlohmann::json(std::string(1, static_cast<char>('x' + *h.vertical)))
                              : nlohmann::json(nullptr)},
      {"confidence", h.confidence},
      {"inside_out", h.inside_out},
      {"inside_out_inferred", h.inside_out_inferred},
      {"opening_loops", h.opening_loops},
      {"reason", h.reason},
      {"axes", axes},
      {"pairs", pairs}};
}

// Each connected component's size, bounds, volume and openness.
nlohmann::json componentsJson(const MeshInspection& r) {
  nlohmann::json comps = nlohmann::json::array();
  for (const MeshComponent& c : r.components) {
    comps.push_back({{"triangles", c.triangles},
                     {"area_m2", c.area_m2},
                     {"bounds_m", {{"min", vec(c.bounds.min())}, {"max", vec(c.bounds.max())}}},
                     {"signed_volume_m3", c.signed_volume_m3},
                     {"boundary_edges", c.boundary_edges},
                     {"closed", c.closed}});
  }
  return comps;
}

// The scenario options that fix what the inspection found: mesh_options and a region.
nlohmann::json suggestedJson(const MeshInspection& r) {
  nlohmann::json s;
  const MeshOptions& o = r.suggested;
  if (o.up_axis != UpAxis::kZ) s["mesh_options"]["up_axis"] = toString(o.up_axis);
  if (o.scale != 1.0) s["mesh_options"]["scale"] = o.scale;
  if (o.flip_winding != FlipWinding::kFalse) {
    s["mesh_options"]["flip_winding"] = toString(o.flip_winding);
  }
  if (o.min_component_triangles > 0) {
    s["mesh_options"]["min_component_triangles"] = o.min_component_triangles;
  }
  if (o.min_component_size_m > 0.0) {
    s["mesh_options"]["min_component_size_m"] = o.min_component_size_m;
  }
  if (o.encloses != MeshEncloses::kFreeSpace) s["mesh_options"]["encloses"] = toString(o.encloses);
  if (r.suggest_region) {
    // Unbounded sides are null.
    const auto side = [](double v) {
      return std::isfinite(v) ? nlohmann::json(v) : nlohmann::json(nullptr);
    };
    const Eigen::AlignedBox3d& b = r.suggested_region;
    s["region"] = {{"min", {side(b.min().x()), side(b.min().y()), side(b.min().z())}},
                   {"max", {side(b.max().x()), side(b.max().y()), side(b.max().z())}}};
    if (r.region_floor_z) s["region"]["floor_z"] = b.min().z();
    if (r.region_ceiling_z) s["region"]["ceiling_z"] = b.max().z();
  }
  return s.is_null() ? nlohmann::json::object() : s;
}

// What applying the scenario's mesh options did.
nlohmann::json optionsAppliedJson(const MeshOptionsReport& applied) {
  return {{"dropped_components", applied.dropped_components},
          {"dropped_triangles", applied.dropped_triangles},
          {"repaired", applied.repaired},
          {"removed_triangles", applied.removed_triangles},
          {"reoriented_triangles", applied.reoriented_triangles},
          {"flipped", applied.flipped},
          {"orientation_basis", applied.orientation_basis},
          {"warnings", applied.warnings}};
}

nlohmann::json toJson(const MeshInspection& r, const MeshOptionsReport* applied) {
  nlohmann::json j;
  j["file"] = r.file;
  j["triangles"] = r.triangles;
  j["vertices"] = r.vertices;
  j["welded_vertices"] = r.welded_vertices;
  j["bounds_m"] = {{"min", vec(r.bounds.min())}, {"max", vec(r.bounds.max())}};
  j["extents_m"] = vec(r.extents_m);
  j["area_m2"] = r.area_m2;
  j["edges"] = r.topology.edges;
  j["boundary_edges"] = r.topology.boundary_edges;
  j["nonmanifold_edges"] = r.topology.nonmanifold_edges;
  j["inconsistent_edges"] = r.topology.inconsistent_edges;
  j["degenerate_triangles"] = r.topology.degenerate_triangles;
  j["closed"] = r.closed;
  j["signed_volume_m3"] = r.signed_volume_m3;
  j["signed_volume_corner_m3"] = r.signed_volume_corner_m3;
  // null when no ray from a wall met another
  j["passage_width"] = r.passage_width ? nlohmann::json(*r.passage_width) : nlohmann::json(nullptr);
  j["orientation"] = toString(r.orientation);
  j["inside_out"] = r.orientation == MeshOrientation::kFacesRock;
  j["thinnest_axis"] =
      r.thinnest_axis ? nlohmann::json(std::string(1, *r.thinnest_axis)) : nlohmann::json(nullptr);
  j["up_axis_disagrees"] = r.up_axis_disagrees;
  j["file_tag"] = fileTagJson(r);
  j["up_axis_hint"] = upAxisHintJson(r.up_axis_hint);
  j["stray_components"] = r.stray_components;
  j["stray_triangles"] = r.stray_triangles;
  j["component_count"] = r.components.size();
  j["components"] = componentsJson(r);
  j["findings"] = r.findings;
  j["suggested_yaml"] = suggestedYaml(r);
  j["suggested_flags"] = suggestedFlags(r);
  j["suggested"] = suggestedJson(r);
  if (applied != nullptr) j["options_applied"] = optionsAppliedJson(*applied);
  return j;
}

void printText(const MeshInspection& r, const MeshOptionsReport* applied) {
  std::printf("file: %s\n", r.file.c_str());
  std::printf("triangles: %zu\nvertices: %zu (%zu once identical ones are welded)\n", r.triangles,
              r.vertices, r.welded_vertices);
  std::printf("bounds_m: %s - %s\n", text(r.bounds.min()).c_str(), text(r.bounds.max()).c_str());
  std::printf("extents_m: %s\n", text(r.extents_m).c_str());
  std::printf("area_m2: %.1f\n", r.area_m2);
  std::printf(
      "edges: %zu (boundary %zu, non-manifold %zu, inconsistently wound %zu), degenerate "
      "triangles %zu\n",
      r.topology.edges, r.topology.boundary_edges, r.topology.nonmanifold_edges,
      r.topology.inconsistent_edges, r.topology.degenerate_triangles);
  std::printf("closed: %s\n", r.closed ? "yes" : "no");
  std::printf("signed_volume_m3: %.1f (about the bounds centre), %.1f (about the lowest corner)\n",
              r.signed_volume_m3, r.signed_volume_corner_m3);
  if (r.passage_width) {
    std::printf("passage_width: %.2f (median distance across, in the mesh's units)\n",
                *r.passage_width);
  }
  std::printf("orientation: %s\n", toString(r.orientation));
  const MeshFileTag& tag = r.file_tag;
  if (!tag.can_tag) {
    std::printf("file_tag: none (%s has no up-axis tag)\n",
                tag.format.empty() ? "a mesh in memory" : tag.format.c_str());
  } else {
    std::string unit = tag.unit_m ? ", unit " + std::to_string(*tag.unit_m) + " m" : "";
    if (!tag.unit_name.empty()) unit += " (" + tag.unit_name + ")";
    std::printf("file_tag: %s up axis %s%s\n", tag.format.c_str(),
                tag.up_axis.empty() ? "not given" : tag.up_axis.c_str(), unit.c_str());
  }
  const UpAxisHint& h = r.up_axis_hint;
  std::printf("up_axis_hint: %s (confidence %.2f%s): %s\n",
              h.axis ? toString(*h.axis).c_str() : "cannot tell", h.confidence,
              h.inside_out ? (h.inside_out_inferred ? ", taken inside out from where its floor lies"
                                                    : ", inside out")
                           : "",
              h.reason.c_str());
  std::printf("  pair  horizontal  level   normal moment  thinnest  openings across  score\n");
  for (int i = 0; i < 3; ++i) {
    std::printf("  %c     %5.1f%%      %5.1f%%  %5.3f          %-3s       %5.1f%%          %5.2f\n",
                'x' + i, 100.0 * h.horizontal_share[i], 100.0 * h.level_share[i],
                h.normal_moment[i], h.thinnest[i] ? "yes" : "no", 100.0 * h.openings_across[i],
                h.pair_score[i]);
  }
  std::printf(
      "  axis  up-facing m2 (height)  level m2  largest patch m2 (height)  floor/roof: "
      "area patch level  floor low  sign   score\n");
  for (const UpAxisEvidence& e : h.axes) {
    std::printf(
        "  %-3s   %10.1f (%.2f)  %9.1f   %10.1f (%.2f)             %+5.2f %+5.2f %+5.2f  "
        "%+5.2f      %+5.2f  %5.2f\n",
        toString(e.axis).c_str(), e.up_facing_m2, e.up_facing_height, e.level_m2,
        e.largest_patch_m2, e.largest_patch_height, e.floor_over_roof, e.patch_floor_over_roof,
        e.level_floor_over_roof, e.floor_low, e.sign, e.score);
  }
  std::printf("  openings: %zu boundary loops\n", h.opening_loops);
  std::printf("components: %zu\n", r.components.size());
  const std::size_t shown = std::min<std::size_t>(r.components.size(), 10);
  for (std::size_t k = 0; k < shown; ++k) {
    const MeshComponent& c = r.components[k];
    std::printf("  #%zu: %zu triangles, %.1f m2, bounds %s - %s, %s\n", k, c.triangles, c.area_m2,
                text(c.bounds.min()).c_str(), text(c.bounds.max()).c_str(),
                c.closed
                    ? "closed"
                    : ("open, " + std::to_string(c.boundary_edges) + " boundary edges").c_str());
  }
  if (r.components.size() > shown) {
    std::size_t rest = 0;
    for (std::size_t k = shown; k < r.components.size(); ++k) rest += r.components[k].triangles;
    std::printf("  ... and %zu more (%zu triangles)\n", r.components.size() - shown, rest);
  }
  if (applied != nullptr) {
    std::printf(
        "options applied: dropped %zu components (%zu triangles), %s%s, orientation by %s\n",
        applied->dropped_components, applied->dropped_triangles,
        applied->repaired
            ? ("repaired and oriented (" + std::to_string(applied->reoriented_triangles) +
               " triangles turned round), ")
                  .c_str()
            : "",
        applied->flipped ? "flipped" : "not flipped", applied->orientation_basis.c_str());
    for (const auto& w : applied->warnings) std::printf("  warning: %s\n", w.c_str());
  }
  if (r.findings.empty()) {
    std::printf("findings: none\n");
  } else {
    std::printf("findings:\n");
    for (const auto& f : r.findings) std::printf("  - %s\n", f.c_str());
  }
  const std::string yaml = suggestedYaml(r);
  if (!yaml.empty()) {
    std::printf("suggested scenario options:\n%s", yaml.c_str());
    std::printf("as flags: %s\n", suggestedFlags(r).c_str());
  }
}

// The flags of `slice`.
struct SliceFlags {
  double z = 0.0;
  double step = 1.0;
  double clearance = 0.6;
  bool winding = false;
};

// `rope_mesh slice`: one row of text per cell row of a horizontal slice of the free space.
int sliceCommand(const std::string& file, const std::function<MeshOptions()>& options_of,
                 const SliceFlags& f) {
  if (!(f.step > 0.0) || !std::isfinite(f.step)) {
    throw InputError("", "--step", std::to_string(f.step), "must be positive");
  }
  const MeshOptions options = options_of();
  TriangleMesh mesh = applyMeshOptions(loadMesh(file), options, {}, nullptr, file);
  const MeshWorld world(std::move(mesh), std::nullopt, options.encloses);
  const Eigen::AlignedBox3d b = world.bounds();
  const int nx = static_cast<int>(std::ceil(b.sizes().x() / f.step));
  const int ny = static_cast<int>(std::ceil(b.sizes().y() / f.step));
  if (static_cast<double>(nx) * ny > 4e6) {
    throw InputError("", "--step", std::to_string(f.step), "more than 4e6 cells: coarser");
  }
  std::printf(
      "slice z = %.2f m, x from %.2f (column 0) to %.2f, y from %.2f (last row) to "
      "%.2f, %.2f m per cell\n",
      f.z, b.min().x(), b.max().x(), b.min().y(), b.max().y(), f.step);
  for (int j = ny - 1; j >= 0; --j) {
    std::string row;
    for (int i = 0; i < nx; ++i) {
      const Eigen::Vector3d p(b.min().x() + (i + 0.5) * f.step, b.min().y() + (j + 0.5) * f.step,
                              f.z);
      if (f.winding) {
        const int digit = static_cast<int>(std::floor(10.0 * std::abs(world.windingNumber(p))));
        row += static_cast<char>('0' + std::clamp(digit, 0, 9));
      } else if (!world.inFreeSpace(p)) {
        row += '#';
      } else {
        row += world.clearance_m(p, f.clearance) >= f.clearance ? 'o' : '.';
      }
    }
    std::printf("%6.1f %s\n", b.min().y() + (j + 0.5) * f.step, row.c_str());
  }
  return static_cast<int>(kExitOk);
}

// `rope_mesh inspect`: the inspection (after the mesh options, when any), and the --point checks.
int inspectCommand(const std::string& file, const std::function<Scenario()>& scenario_of,
                   const MeshFlags& flags, const std::vector<std::string>& points, bool json) {
  std::vector<std::string> import_warnings;  // what the import renamed or ignored
  TriangleMesh mesh = loadMesh(file, &import_warnings);
  const Scenario given = scenario_of();
  const MeshOptions& options = given.mesh_options;
  InspectionGiven what;
  what.options = options;
  if (!flags.region_min.empty()) what.region_min = parseVec3(flags.region_min, "--region-min");
  if (!flags.region_max.empty()) what.region_max = parseVec3(flags.region_max, "--region-max");
  what.floor_z = flags.floor_z;
  what.ceiling_z = flags.ceiling_z;
  std::vector<Eigen::Vector3d> where;
  for (const auto& p : points) where.push_back(parseVec3(p, "--point"));
  MeshOptionsReport report;
  const bool apply = !options.identity();
  if (apply) mesh = applyMeshOptions(std::move(mesh), options, where, &report, file);
  MeshInspection r = inspectMesh(mesh, file, what);
  nlohmann::json checked = nlohmann::json::array();
  if (!where.empty()) {
    const MeshWorld world(mesh, given.region, options.encloses);
    for (const auto& p : where) {
      checked.push_back({{"point", vec(p)},
                         {"winding_number", world.windingNumber(p)},
                         {"free", world.inFreeSpace(p)},
                         {"clearance_m", world.clearance_m(p)}});
    }
  }
  bool any_free = false;
  for (const auto& c : checked) any_free = any_free || c["free"].get<bool>();
  if (!where.empty() && !any_free && options.encloses == MeshEncloses::kFreeSpace) {
    r.findings.push_back(file +
                         ": none of the --point points is enclosed by the mesh: if it "
                         "models solid rock bodies standing in open space (pillars, walls, a "
                         "floor slab), set mesh_options.encloses: rock and a region");
  }
  if (json) {
    nlohmann::json j = toJson(r, apply ? &report : nullptr);
    j["points"] = checked;
    j["import_warnings"] = import_warnings;
    std::cout << j.dump(2) << '\n';
  } else {
    for (const auto& w : import_warnings) std::printf("warning: %s\n", w.c_str());
    printText(r, apply ? &report : nullptr);
    for (const auto& c : checked) {
      std::printf("point %s: winding number %.3f, %s, clearance %.2f m\n",
                  c["point"].dump().c_str(), c["winding_number"].get<double>(),
                  c["free"].get<bool>() ? "free" : "rock", c["clearance_m"].get<double>());
    }
  }
  return static_cast<int>(kExitOk);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Mesh tools for rope worlds."};
  app.require_subcommand(1);
  CLI::App* inspect = app.add_subcommand(
      "inspect",
      "Prints a mesh's triangles, vertices, bounds and extents, connected components (triangles, "
      "bounding box, area), boundary and non-manifold edges, closedness, signed volume and "
      "orientation (rope wants triangles to face the free space), an up-axis hint (a flat mine's "
      "thinnest extent is vertical), and the scenario options (mesh_options:, region:) that fix "
      "what it found. With mesh option flags, inspects the mesh after them.");
  std::string file;
  bool json = false;
  std::vector<std::string> points;
  inspect->add_option("FILE", file, "mesh file (any format assimp reads)")->required();
  inspect->add_flag("--json", json, "print JSON on stdout instead of text");
  inspect->add_option("--point", points,
                      "x,y,z: also print the winding number, free space and clearance there "
                      "(repeatable; after the mesh options)");
  CLI::App* slice = app.add_subcommand(
      "slice",
      "Prints a horizontal slice of a mesh's free space as text, one character per cell, north "
      "(+y) up: '#' rock, '.' free closer than --clearance to the mesh, 'o' free with at least "
      "--clearance, to pick home, mission_end and a route by eye. Takes the mesh option flags.");
  double slice_z = 0.0, slice_step = 1.0, slice_clearance = 0.6;
  slice->add_option("FILE", file, "mesh file (any format assimp reads)")->required();
  slice->add_option("--z", slice_z, "height of the slice, metres (after the mesh options)")
      ->required();
  slice->add_option("--step", slice_step, "cell size, metres")->capture_default_str();
  slice->add_option("--clearance", slice_clearance, "clearance marked 'o', metres")
      ->capture_default_str();
  bool slice_winding = false;
  slice->add_flag("--winding", slice_winding,
                  "print the winding number's magnitude instead, one digit per cell (floor of "
                  "10 |w|, 9 at most; free space is |w| > 0.5)");
  MeshFlags flags;
  std::string encloses;
  for (CLI::App* sub : {slice}) {
    sub->add_option("--encloses", encloses,
                    "free_space (a cavity, the default) or rock (solid bodies in open space): "
                    "which side is free (mesh_options.encloses)");
  }
  for (CLI::App* sub : {slice}) {
    sub->add_option("--up-axis", flags.up_axis, "apply mesh_options.up_axis first");
    sub->add_option("--flip-winding", flags.flip_winding, "apply mesh_options.flip_winding first");
    sub->add_option("--mesh-scale", flags.scale, "apply mesh_options.scale first");
  }
  // inspect takes every mesh-option and region flag of the scenario binaries, and repeats them in
  // its suggestion.
  flags.add(*inspect);
  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    // --help is a success; any other command-line error is a usage error (cli.h).
    const int code = app.exit(e);
    return code == 0 ? static_cast<int>(kExitOk) : static_cast<int>(kExitUsage);
  }

  return runMain("rope_mesh", [&] {
    const auto encloses_flag = [&](Scenario& sc) {
      if (!encloses.empty())
        sc.mesh_options.encloses = parseMeshEncloses(encloses, "", "--encloses");
    };
    // The mesh options of the flags (a scenario holds them).
    const auto options = [&] {
      Scenario s;
      flags.apply(s);
      encloses_flag(s);
      return s.mesh_options;
    };
    if (slice->parsed()) {
      return sliceCommand(file, options,
                          SliceFlags{slice_z, slice_step, slice_clearance, slice_winding});
    }
    const auto scenario = [&] {
      Scenario s;
      flags.apply(s);
      return s;
    };
    return inspectCommand(file, scenario, flags, points, json);
  });
}
