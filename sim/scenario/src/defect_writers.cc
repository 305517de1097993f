#include "defect_tools.h"

#include "rope/sim/core/atomic_file.h"

#include <bit>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <sstream>
#include <string>
#include <utility>
#include <vector>

// The defect zoo's writers: the mesh as PLY, OBJ or COLLADA bytes, and the JSON sidecar.

namespace rope::sim {
namespace {

using namespace defects;  // NOLINT(google-build-using-namespace): the zoo's own helpers

std::string plyBytes(const TriangleMesh& m) {
  static_assert(std::endian::native == std::endian::little, "the PLY writer assumes little endian");
  std::ostringstream out;
  out << "ply\nformat binary_little_endian 1.0\ncomment rope mesh defect zoo\n"
      << "element vertex " << m.vertices.size()
      << "\nproperty float x\nproperty float y\nproperty float z\n"
      << "element face " << m.triangles.size() << "\nproperty list uchar int vertex_indices\n"
      << "end_header\n";
  std::string s = out.str();
  const std::size_t head = s.size();
  s.resize(head + m.vertices.size() * 12 + m.triangles.size() * 13);
  char* p = s.data() + head;
  for (const auto& v : m.vertices) {
    std::memcpy(p, v.data(), 12);
    p += 12;
  }
  for (const auto& t : m.triangles) {
    *p++ = 3;
    std::memcpy(p, t.data(), 12);
    p += 12;
  }
  return s;
}

std::string objBytes(const TriangleMesh& m, const std::vector<Polygon>& polys,
                     const std::string& name, bool with_mtl) {
  std::string s = "# rope mesh defect zoo\n";
  if (with_mtl) s += "mtllib " + name + ".mtl\n";
  s += "o " + name + "\n";
  for (const auto& v : m.vertices) {
    s.append("v ").append(fmt(v.x())).append(" ").append(fmt(v.y())).append(" ").append(fmt(v.z()));
    s.push_back('\n');
  }
  if (with_mtl) s += "usemtl Rock\n";
  auto face = [&](const auto& idx, std::size_t count) {
    s += "f";
    for (std::size_t k = 0; k < count; ++k) {
      s.push_back(' ');
      s.append(std::to_string(idx[k] + 1));
    }
    s += "\n";
  };
  if (polys.empty()) {
    for (const auto& t : m.triangles) face(t, 3);
  } else {
    for (const auto& p : polys) face(p, p.size());
  }
  return s;
}

// COLLADA's libraries of cameras and lights (dup-names only), effects and materials, one of each
// a suffix.
void daeLibraries(std::string& s, bool dup, const std::vector<std::string>& suffixes) {
  if (dup) {
    s += "  <library_cameras>\n";
    for (const auto& x : suffixes) {
      s += "    <camera id=\"Camera" + x +
           "-camera\" name=\"Camera\">\n"
           "      <optics><technique_common><perspective><xfov sid=\"xfov\">39.6</xfov>"
           "<aspect_ratio>1.778</aspect_ratio><znear sid=\"znear\">0.1</znear>"
           "<zfar sid=\"zfar\">100</zfar></perspective></technique_common></optics>\n"
           "    </camera>\n";
    }
    s += "  </library_cameras>\n  <library_lights>\n";
    for (const auto& x : suffixes) {
      s +=
          "    <light id=\"Light" + x +
          "-light\" name=\"Light\">\n"
          "      <technique_common><point><color sid=\"color\">1 1 1</color>"
          "<constant_attenuation>1</constant_attenuation><linear_attenuation>0</linear_attenuation>"
          "<quadratic_attenuation>0</quadratic_attenuation></point></technique_common>\n"
          "    </light>\n";
    }
    s += "  </library_lights>\n";
  }
  s += "  <library_effects>\n";
  for (const auto& x : suffixes) {
    s += "    <effect id=\"Rock" + x +
         "-effect\"><profile_COMMON><technique sid=\"common\"><lambert>"
         "<diffuse><color sid=\"diffuse\">0.5 0.45 0.4 1</color></diffuse></lambert></technique>"
         "</profile_COMMON></effect>\n";
  }
  s += "  </library_effects>\n  <library_materials>\n";
  for (const auto& x : suffixes) {
    s += "    <material id=\"Rock" + x + "-material\" name=\"Rock\"><instance_effect url=\"#Rock" +
         x + "-effect\"/></material>\n";
  }
  s += "  </library_materials>\n";
}

// COLLADA's one geometry: the positions, then one <triangles> a material (dup-names: the first
// part's triangles, then the rest).
void daeGeometry(std::string& s, const MeshDefect& d, const std::string& name, bool dup,
                 const std::vector<std::string>& suffixes) {
  s += "  <library_geometries>\n";
  const std::string g = name + "-mesh";
  s += "    <geometry id=\"" + g + "\" name=\"" + name + "\">\n      <mesh>\n";
  s += "        <source id=\"" + g + "-positions\">\n          <float_array id=\"" + g +
       "-positions-array\" count=\"" + std::to_string(d.mesh.vertices.size() * 3) + "\">";
  for (std::size_t i = 0; i < d.mesh.vertices.size(); ++i) {
    const auto& v = d.mesh.vertices[i];
    if (i > 0) s.push_back(' ');
    s.append(fmt(v.x())).append(" ").append(fmt(v.y())).append(" ").append(fmt(v.z()));
  }
  s += "</float_array>\n          <technique_common><accessor source=\"#" + g +
       "-positions-array\" count=\"" + std::to_string(d.mesh.vertices.size()) +
       "\" stride=\"3\"><param name=\"X\" type=\"float\"/><param name=\"Y\" type=\"float\"/>"
       "<param name=\"Z\" type=\"float\"/></accessor></technique_common>\n        </source>\n";
  s += "        <vertices id=\"" + g + "-vertices\"><input semantic=\"POSITION\" source=\"#" + g +
       "-positions\"/></vertices>\n";
  const std::size_t split = dup ? d.first_part_triangles : d.mesh.triangles.size();
  for (std::size_t part = 0; part < suffixes.size(); ++part) {
    const std::size_t from = part == 0 ? 0 : split;
    const std::size_t to = part == 0 ? split : d.mesh.triangles.size();
    s += "        <triangles material=\"Rock" + suffixes[part] + "-material\" count=\"" +
         std::to_string(to - from) + "\"><input semantic=\"VERTEX\" source=\"#" + g +
         "-vertices\" offset=\"0\"/><p>";
    for (std::size_t i = from; i < to; ++i) {
      const auto& t = d.mesh.triangles[i];
      if (i > from) s.push_back(' ');
      s.append(std::to_string(t[0])).append(" ").append(std::to_string(t[1])).append(" ");
      s.append(std::to_string(t[2]));
    }
    s += "</p></triangles>\n";
  }
  s += "      </mesh>\n    </geometry>\n  </library_geometries>\n";
}

// COLLADA's scene: the mesh's node, and (dup-names) a camera and a light at each end.
void daeScene(std::string& s, const MeshDefect& d, const std::string& name, bool dup,
              const std::vector<std::string>& suffixes) {
  const std::string g = name + "-mesh";
  s += "  <library_visual_scenes>\n    <visual_scene id=\"Scene\" name=\"Scene\">\n";
  s += "      <node id=\"" + name + "\" name=\"" + name +
       "\" type=\"NODE\">\n"
       "        <matrix sid=\"transform\">1 0 0 0 0 1 0 0 0 0 1 0 0 0 0 1</matrix>\n"
       "        <instance_geometry url=\"#" +
       g + "\" name=\"" + name + "\"><bind_material><technique_common>";
  for (const auto& x : suffixes) {
    s +=
        "<instance_material symbol=\"Rock" + x + "-material\" target=\"#Rock" + x + "-material\"/>";
  }
  s += "</technique_common></bind_material></instance_geometry>\n      </node>\n";
  if (dup) {
    const Eigen::AlignedBox3d b = d.mesh.bounds();
    const V3 c = b.center();
    for (std::size_t k = 0; k < suffixes.size(); ++k) {
      const double x = k == 0 ? b.min().x() : b.max().x();
      const std::string m =
          "1 0 0 " + fmt(x) + " 0 1 0 " + fmt(c.y()) + " 0 0 1 " + fmt(c.z()) + " 0 0 0 1";
      s += "      <node id=\"Camera" + suffixes[k] +
           "\" name=\"Camera\" type=\"NODE\">"
           "<matrix sid=\"transform\">" +
           m + "</matrix><instance_camera url=\"#Camera" + suffixes[k] + "-camera\"/></node>\n";
      s += "      <node id=\"Light" + suffixes[k] +
           "\" name=\"Light\" type=\"NODE\">"
           "<matrix sid=\"transform\">" +
           m + "</matrix><instance_light url=\"#Light" + suffixes[k] + "-light\"/></node>\n";
    }
  }
  s += "    </visual_scene>\n  </library_visual_scenes>\n"
       "  <scene><instance_visual_scene url=\"#Scene\"/></scene>\n</COLLADA>\n";
}

std::string daeBytes(const MeshDefect& d, const std::string& name) {
  const bool dup = d.kind == DefectKind::kDupNames;
  const double unit = d.kind == DefectKind::kCentimetresDae ? 0.01 : 1.0;
  std::string s =
      "<?xml version=\"1.0\" encoding=\"utf-8\"?>\n"
      "<COLLADA xmlns=\"http://www.collada.org/2005/11/COLLADASchema\" version=\"1.4.1\">\n"
      "  <asset>\n    <contributor><authoring_tool>rope mesh defect "
      "zoo</authoring_tool></contributor>\n";
  s += unit == 1.0 ? "    <unit name=\"meter\" meter=\"1\"/>\n"
                   : "    <unit name=\"centimeter\" meter=\"0.01\"/>\n";
  s += "    <up_axis>Z_UP</up_axis>\n  </asset>\n";
  const std::vector<std::string> suffixes =
      dup ? std::vector<std::string>{"", "_001"} : std::vector<std::string>{""};
  daeLibraries(s, dup, suffixes);
  daeGeometry(s, d, name, dup, suffixes);
  daeScene(s, d, name, dup, suffixes);
  return s;
}

std::string jsonString(const std::string& text) {
  std::string s = "\"";
  for (const char ch : text) {
    if (ch == '"' || ch == '\\') {
      s += '\\';
      s += ch;
    } else if (static_cast<unsigned char>(ch) < 0x20) {
      char buf[8];
      std::snprintf(buf, sizeof buf, "\\u%04x", static_cast<unsigned>(ch));
      s += buf;
    } else {
      s += ch;
    }
  }
  return s + "\"";
}

// Built by append: g++ 12 flags "[" + std::string here with a false -Wrestrict.
std::string jsonVec(const V3& v) {
  std::string s(1, '[');
  s.append(fmt(v.x())).append(", ").append(fmt(v.y())).append(", ").append(fmt(v.z()));
  s.push_back(']');
  return s;
}
std::string csv(const V3& v) { return fmt(v.x()) + "," + fmt(v.y()) + "," + fmt(v.z()); }

}  // namespace

std::string defectSidecarJson(const MeshDefect& d, const DefectSource& source,
                              const std::string& mesh_file_name) {
  std::vector<std::pair<std::string, std::string>> opts;  // key, JSON value
  std::vector<std::string> flags;
  const MeshOptions& o = d.options;
  if (o.up_axis != UpAxis::kZ) {
    opts.emplace_back("up_axis", jsonString(toString(o.up_axis)));
    flags.insert(flags.end(), {"--up-axis", toString(o.up_axis)});
  }
  if (o.flip_winding != FlipWinding::kFalse) {
    opts.emplace_back("flip_winding", jsonString(toString(o.flip_winding)));
    flags.insert(flags.end(), {"--flip-winding", toString(o.flip_winding)});
  }
  if (o.scale != 1.0) {
    opts.emplace_back("scale", fmt(o.scale));
    flags.insert(flags.end(), {"--mesh-scale", fmt(o.scale)});
  }
  if (o.min_component_triangles > 0) {
    opts.emplace_back("min_component_triangles", std::to_string(o.min_component_triangles));
    flags.insert(flags.end(),
                 {"--min-component-triangles", std::to_string(o.min_component_triangles)});
  }
  std::string s = "{\n";
  s += "  \"kind\": " + jsonString(toString(d.kind)) + ",\n";
  s += "  \"seed\": " + std::to_string(d.seed) + ",\n";
  s += "  \"source\": {\"world\": " + jsonString(source.world) +
       ", \"world_seed\": " + std::to_string(source.world_seed) +
       ", \"resolution_m\": " + fmt(source.resolution_m) + "},\n";
  s += "  \"mesh\": " + jsonString(mesh_file_name) + ",\n";
  s += "  \"format\": " + jsonString(defectExtension(d.kind).substr(1)) + ",\n";
  s += "  \"description\": " + jsonString(describe(d.kind)) + ",\n";
  s += "  \"summary\": " + jsonString(d.summary) + ",\n";
  s += "  \"triangles\": " + std::to_string(d.mesh.triangles.size()) + ",\n";
  s += "  \"removed_triangles\": " + std::to_string(d.removed_triangles) + ",\n";
  s += "  \"added_components\": " + std::to_string(d.added_components) + ",\n";
  s += "  \"mesh_options\": {";
  for (std::size_t i = 0; i < opts.size(); ++i) {
    s += (i == 0 ? "" : ", ") + jsonString(opts[i].first) + ": " + opts[i].second;
  }
  s += "},\n  \"region\": ";
  if (d.region) {
    std::vector<std::string> parts;
    if (d.region->min) {
      parts.push_back("\"min\": " + jsonVec(*d.region->min));
      flags.insert(flags.end(), {"--region-min", csv(*d.region->min)});
    }
    if (d.region->max) {
      parts.push_back("\"max\": " + jsonVec(*d.region->max));
      flags.insert(flags.end(), {"--region-max", csv(*d.region->max)});
    }
    if (d.region->floor_z) {
      parts.push_back("\"floor_z\": " + fmt(*d.region->floor_z));
      flags.insert(flags.end(), {"--floor-z", fmt(*d.region->floor_z)});
    }
    if (d.region->ceiling_z) {
      parts.push_back("\"ceiling_z\": " + fmt(*d.region->ceiling_z));
      flags.insert(flags.end(), {"--ceiling-z", fmt(*d.region->ceiling_z)});
    }
    s += "{";
    for (std::size_t i = 0; i < parts.size(); ++i) s += (i == 0 ? "" : ", ") + parts[i];
    s += "}";
  } else {
    s += "null";
  }
  s += ",\n  \"propose_flags\": [";
  for (std::size_t i = 0; i < flags.size(); ++i) s += (i == 0 ? "" : ", ") + jsonString(flags[i]);
  s += "]\n}\n";
  return s;
}

std::string defectMeshBytes(const MeshDefect& d, const std::string& name) {
  switch (d.kind) {
    case DefectKind::kYUp:
      return objBytes(d.mesh, {}, name, false);
    case DefectKind::kQuads:
      return objBytes(d.mesh, d.polygons, name, true);
    case DefectKind::kCentimetresDae:
    case DefectKind::kDupNames:
      return daeBytes(d, name);
    default:
      return plyBytes(d.mesh);
  }
}

DefectFiles writeDefect(const MeshDefect& d, const DefectSource& source, const std::string& dir,
                        const std::string& name) {
  const std::filesystem::path folder(dir);
  const std::string mesh_name = name + defectExtension(d.kind);
  const std::string sidecar_name = name + ".defect.json";
  removeStaleOutputs(folder, {mesh_name.c_str(), sidecar_name.c_str()});
  DefectFiles files{(folder / mesh_name).string(), (folder / sidecar_name).string()};
  const std::string bytes = defectMeshBytes(d, name);
  writeFileAtomically(files.mesh, [&](std::ostream& out) {
    out.write(bytes.data(), static_cast<std::streamsize>(bytes.size()));
  });
  const std::string json = defectSidecarJson(d, source, mesh_name);
  writeFileAtomically(files.sidecar, [&](std::ostream& out) {
    out.write(json.data(), static_cast<std::streamsize>(json.size()));
  });
  return files;
}

}  // namespace rope::sim
