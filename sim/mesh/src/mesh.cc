#include "rope/sim/mesh/mesh.h"

#include "rope/sim/core/atomic_file.h"
#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include "assimp_import.h"
#include "isolated_call.h"

#include <csignal>

#include <algorithm>
#include <array>
#include <bit>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <new>
#include <sstream>
#include <string>
#include <unordered_map>
#include <unordered_set>
#include <utility>
#include <vector>

namespace rope::sim {

Eigen::AlignedBox3d TriangleMesh::bounds() const {
  Eigen::AlignedBox3d box;
  for (const auto& v : vertices) box.extend(v.cast<double>());
  return box;
}

MeshTopology analyseTopology(const TriangleMesh& mesh) {
  MeshTopology topo;
  // Key: (min, max) vertex pair; value: uses in the min->max direction, uses in the other.
  std::vector<std::pair<std::uint64_t, int>> directed;
  directed.reserve(mesh.triangles.size() * 3);
  for (const auto& t : mesh.triangles) {
    if (t[0] == t[1] || t[1] == t[2] || t[2] == t[0]) {
      ++topo.degenerate_triangles;
      continue;
    }
    for (int k = 0; k < 3; ++k) {
      const auto a = static_cast<std::uint32_t>(t[k]);
      const auto b = static_cast<std::uint32_t>(t[(k + 1) % 3]);
      const std::uint64_t key = (static_cast<std::uint64_t>(std::min(a, b)) << 32) | std::max(a, b);
      directed.emplace_back(key, a < b ? 1 : -1);
    }
  }
  std::sort(directed.begin(), directed.end());
  for (std::size_t i = 0; i < directed.size();) {
    std::size_t j = i;
    int forward = 0;
    int backward = 0;
    while (j < directed.size() && directed[j].first == directed[i].first) {
      (directed[j].second > 0 ? forward : backward) += 1;
      ++j;
    }
    ++topo.edges;
    const int uses = forward + backward;
    if (uses == 1) ++topo.boundary_edges;
    if (uses > 2) ++topo.nonmanifold_edges;
    if (uses == 2 && forward != 1) ++topo.inconsistent_edges;
    i = j;
  }
  return topo;
}

double enclosedVolume_m3(const TriangleMesh& mesh) {
  double six_v = 0.0;
  for (const auto& t : mesh.triangles) {
    const Eigen::Vector3d a = mesh.vertices[t[0]].cast<double>();
    const Eigen::Vector3d b = mesh.vertices[t[1]].cast<double>();
    const Eigen::Vector3d c = mesh.vertices[t[2]].cast<double>();
    six_v += a.dot(b.cross(c));
  }
  return -six_v / 6.0;  // outward-facing triangles give a positive sum
}

namespace {

// Byte size of a PLY scalar type, 0 for an unknown one.
std::size_t plyTypeBytes(const std::string& t) {
  if (t == "char" || t == "uchar" || t == "int8" || t == "uint8") return 1;
  if (t == "short" || t == "ushort" || t == "int16" || t == "uint16") return 2;
  if (t == "int" || t == "uint" || t == "float" || t == "int32" || t == "uint32" ||
      t == "float32") {
    return 4;
  }
  if (t == "double" || t == "float64") return 8;
  return 0;
}

// assimp sizes its arrays from a PLY header's element counts before reading a byte of them: a
// header that promises 10^8 faces in a 1.5 MB file costs 30 s and 1.5 GB. Checks the counts
// against the caps and against what the rest of the file can hold (each element takes at least
// its fixed-size properties and list counts in binary, two characters a property in ASCII).
void checkPlyHeader(const std::string& path, std::uintmax_t file_bytes) {
  std::ifstream in(path, std::ios::binary);
  std::string line;
  if (!std::getline(in, line) || line.rfind("ply", 0) != 0) return;  // not PLY
  // assimp takes any file starting "ply" as PLY, and its ASCII reader spins on some malformed
  // headers (fuzz_mesh_ply): only a well-formed first line goes on.
  if (line != "ply" && line != "ply\r") {
    throw InputError(path, "header", "", "the first line of a PLY file must be 'ply' alone");
  }
  bool ascii = false;
  struct Element {
    std::string name;
    std::uint64_t count = 0;
    std::size_t min_bytes = 0;
    std::size_t properties = 0;
  };
  std::vector<Element> elements;
  std::size_t header_bytes = line.size() + 1;
  for (int lines = 0; std::getline(in, line); ++lines) {
    header_bytes += line.size() + 1;
    if (lines > 10'000 || header_bytes > (1U << 20)) {
      throw InputError(path, "header", "", "PLY header without end_header in its first 1 MB");
    }
    if (!line.empty() && line.back() == '\r') line.pop_back();
    std::istringstream words(line);
    std::string key;
    words >> key;
    if (key == "end_header") {
      const std::uintmax_t left = file_bytes > header_bytes ? file_bytes - header_bytes : 0;
      std::uintmax_t need = 0;
      for (const Element& e : elements) {
        const std::size_t per = ascii ? 2 * std::max<std::size_t>(e.properties, 1) : e.min_bytes;
        if (per > 0 && e.count > (left + per) / per) {
          throw InputError(path, "element " + e.name, std::to_string(e.count),
                           "the PLY header declares more elements than the file's " +
                               std::to_string(left) + " bytes of data can hold");
        }
        need += e.count * per;
      }
      if (need > left) {
        throw InputError(path, "header", "",
                         "the PLY header declares more data than the file's " +
                             std::to_string(left) + " bytes hold");
      }
      return;
    }
    if (key == "format") {
      std::string f;
      words >> f;
      ascii = f == "ascii";
    } else if (key == "element") {
      Element e;
      std::string count;
      words >> e.name >> count;
      if (count.empty() || count.find_first_not_of("0123456789") != std::string::npos ||
          count.size() > 12) {
        throw InputError(path, "element " + e.name, count, "expected an element count");
      }
      e.count = std::stoull(count);
      const bool face = e.name == "face" || e.name == "tristrips";
      const std::uint64_t cap = face ? limits::kMaxMeshTriangles : limits::kMaxMeshVertices;
      if (e.count > cap) {
        throw InputError(path, "element " + e.name, count,
                         "more than the limit of " + std::to_string(cap));
      }
      elements.push_back(e);
    } else if (key == "property" && !elements.empty()) {
      std::string type;
      words >> type;
      Element& e = elements.back();
      ++e.properties;
      if (type == "list") {
        std::string count_type;
        words >> count_type;
        e.min_bytes += plyTypeBytes(count_type);
      } else {
        e.min_bytes += plyTypeBytes(type);
      }
    }
  }
  // No `end_header` line at all (assimp's ASCII reader spins on such a file: fuzz_mesh_ply).
  throw InputError(path, "header", "", "PLY header without an end_header line");
}

using detail::importWithAssimp;

// The child's answer: 'M', the mesh and the import's warnings, or 'E' and the four parts of an
// InputError.
// At most this many warning lines cross from the child (the last says how many more there were).
constexpr std::size_t kMaxImportWarnings = 1000;

void putString(std::string& out, const std::string& s) {
  const std::uint64_t n = s.size();
  out.append(reinterpret_cast<const char*>(&n), sizeof n);
  out += s;
}

bool getString(const std::string& in, std::size_t& at, std::string& s) {
  std::uint64_t n = 0;
  if (in.size() - at < sizeof n) return false;
  std::memcpy(&n, in.data() + at, sizeof n);
  at += sizeof n;
  if (in.size() - at < n) return false;
  s.assign(in, at, n);
  at += n;
  return true;
}

std::string encodeImport(const std::string& path) {
  std::string out;
  try {
    std::vector<std::string> warnings;
    const TriangleMesh mesh = importWithAssimp(path, warnings);
    const std::uint64_t nv = mesh.vertices.size();
    const std::uint64_t nt = mesh.triangles.size();
    out.reserve(1 + 16 + nv * 12 + nt * 12);
    out += 'M';
    out.append(reinterpret_cast<const char*>(&nv), sizeof nv);
    out.append(reinterpret_cast<const char*>(&nt), sizeof nt);
    for (const auto& v : mesh.vertices) out.append(reinterpret_cast<const char*>(v.data()), 12);
    for (const auto& t : mesh.triangles) out.append(reinterpret_cast<const char*>(t.data()), 12);
    if (warnings.size() > kMaxImportWarnings) {
      const std::size_t more = warnings.size() - kMaxImportWarnings + 1;
      warnings.resize(kMaxImportWarnings - 1);
      warnings.push_back("and " + std::to_string(more) + " more warnings");
    }
    const std::uint64_t nw = warnings.size();
    out.append(reinterpret_cast<const char*>(&nw), sizeof nw);
    for (const std::string& w : warnings) putString(out, w);
  } catch (const InputError& e) {
    out = "E";
    for (const std::string* s : {&e.file(), &e.field(), &e.value(), &e.problem()})
      putString(out, *s);
  } catch (const std::bad_alloc&) {
    out = "E";
    for (const char* s : {path.c_str(), "", "", "out of memory while loading the mesh"})
      putString(out, s);
  } catch (const std::exception& e) {
    out = "E";
    putString(out, path);
    putString(out, "");
    putString(out, "");
    putString(out, std::string("mesh file cannot be read: ") + e.what());
  }
  return out;
}

TriangleMesh decodeImport(const std::string& path, const std::string& in,
                          std::vector<std::string>& warnings) {
  const auto broken = [&] {
    return InputError(path, "", "", "the mesh importer process returned a malformed answer");
  };
  if (in.empty()) throw broken();
  std::size_t at = 1;
  if (in[0] == 'E') {
    std::string file;
    std::string field;
    std::string value;
    std::string problem;
    if (!getString(in, at, file) || !getString(in, at, field) || !getString(in, at, value) ||
        !getString(in, at, problem)) {
      throw broken();
    }
    throw InputError(file, field, value, problem);
  }
  std::uint64_t nv = 0;
  std::uint64_t nt = 0;
  if (in[0] != 'M' || in.size() < 17) throw broken();
  std::memcpy(&nv, in.data() + 1, 8);
  std::memcpy(&nt, in.data() + 9, 8);
  if (nv > limits::kMaxMeshVertices || nt > limits::kMaxMeshTriangles ||
      in.size() < 17 + (nv + nt) * 12 + 8) {
    throw broken();
  }
  TriangleMesh mesh;
  mesh.vertices.resize(nv);
  mesh.triangles.resize(nt);
  at = 17;
  for (auto& v : mesh.vertices) {
    std::memcpy(v.data(), in.data() + at, 12);
    at += 12;
  }
  for (auto& t : mesh.triangles) {
    std::memcpy(t.data(), in.data() + at, 12);
    at += 12;
  }
  std::uint64_t nw = 0;
  std::memcpy(&nw, in.data() + at, 8);
  at += 8;
  if (nw > kMaxImportWarnings) throw broken();
  warnings.assign(nw, std::string());
  for (std::string& w : warnings) {
    if (!getString(in, at, w)) throw broken();
  }
  if (at != in.size()) throw broken();
  // The parent checks again what the child checked: the mesh crossed a process boundary.
  for (const auto& t : mesh.triangles) {
    for (int c = 0; c < 3; ++c) {
      if (t[c] < 0 || static_cast<std::uint64_t>(t[c]) >= nv) throw broken();
    }
  }
  for (const auto& v : mesh.vertices) {
    if (!v.allFinite()) throw broken();
  }
  return mesh;
}

std::string signalName(int sig) {
  switch (sig) {
    case SIGSEGV:
      return "SIGSEGV";
    case SIGABRT:
      return "SIGABRT";
    case SIGBUS:
      return "SIGBUS";
    case SIGFPE:
      return "SIGFPE";
    case SIGILL:
      return "SIGILL";
    case SIGKILL:
      return "SIGKILL";
    default:
      return "signal " + std::to_string(sig);
  }
}

TriangleMesh readMesh(const std::string& path, std::vector<std::string>& warnings) {
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) throw InputError(path, "", "", "mesh file not found");
  if (std::filesystem::is_directory(path, ec)) {
    throw InputError(path, "", "", "mesh path is a directory");
  }
  {
    std::ifstream probe(path, std::ios::binary);
    if (!probe) throw InputError(path, "", "", "mesh file cannot be opened for reading");
  }
  const auto bytes = std::filesystem::file_size(path, ec);
  if (!ec && bytes > limits::kMaxMeshFileBytes) {
    throw InputError(path, "", std::to_string(bytes) + " bytes",
                     "mesh file larger than the limit of " +
                         std::to_string(limits::kMaxMeshFileBytes) + " bytes");
  }
  if (!ec) checkPlyHeader(path, bytes);
  // assimp runs in a child process: on a malformed file it can abort (ai_assert), crash or spin,
  // and none of that may end rope (fuzz/open, fuzz/regressions). The limit grows with the file.
  const double mb = ec ? 0.0 : static_cast<double>(bytes) / 1e6;
  const double timeout_s = limits::kMeshImportBase_s + limits::kMeshImportPerMb_s * mb;
  const detail::IsolatedResult r =
      detail::runIsolated([&path] { return encodeImport(path); }, timeout_s);
  using Status = detail::IsolatedResult::Status;
  const std::string said = r.stderr_tail.empty() ? "" : " (it said: " + r.stderr_tail + ")";
  switch (r.status) {
    case Status::kDone:
      return decodeImport(path, r.output, warnings);
    case Status::kNoProcess:  // no process to spare: read here
      return importWithAssimp(path, warnings);
    case Status::kSignal:
      throw InputError(path, "", "",
                       "the mesh importer (assimp) crashed on this file with " +
                           signalName(r.signal) + said + "; the file is malformed or of a kind " +
                           "assimp cannot read");
    case Status::kTimeout: {
      std::ostringstream limit;
      limit << timeout_s;
      throw InputError(path, "", "",
                       "the mesh importer (assimp) ran longer than " + limit.str() +
                           " s on this file and was stopped; the file is malformed" + said);
    }
    case Status::kExit:
      break;
  }
  throw InputError(
      path, "", "",
      "the mesh importer (assimp) stopped with exit code " + std::to_string(r.exit_code) + said);
}

}  // namespace

TriangleMesh loadMesh(const std::string& path, std::vector<std::string>* warnings) {
  if (warnings != nullptr) warnings->clear();
  try {
    std::vector<std::string> said;
    TriangleMesh mesh = readMesh(path, said);
    if (warnings != nullptr) *warnings = std::move(said);
    return mesh;
  } catch (const InputError&) {
    throw;
  } catch (const std::bad_alloc&) {
    throw InputError(path, "", "", "out of memory while loading the mesh");
  } catch (const std::exception& e) {
    throw InputError(path, "", "", std::string("mesh file cannot be read: ") + e.what());
  }
}

void savePly(const TriangleMesh& mesh, const std::string& path) {
  static_assert(std::endian::native == std::endian::little, "savePly assumes a little-endian host");
  const auto nv = mesh.vertices.size();
  for (const auto& t : mesh.triangles) {
    for (int k = 0; k < 3; ++k) {
      if (t[k] < 0 || static_cast<std::size_t>(t[k]) >= nv) {
        throw InputError(path, "triangles", std::to_string(t[k]), "vertex index out of range");
      }
    }
  }
  writeFileAtomically(path, [&](std::ostream& out) {
    out << "ply\nformat binary_little_endian 1.0\ncomment rope stope mesh, metres, Z up\n"
        << "element vertex " << nv << "\nproperty float x\nproperty float y\nproperty float z\n"
        << "element face " << mesh.triangles.size() << "\nproperty list uchar int vertex_indices\n"
        << "end_header\n";
    std::string buf;
    buf.resize(nv * 12);
    for (std::size_t i = 0; i < nv; ++i) std::memcpy(&buf[i * 12], mesh.vertices[i].data(), 12);
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
    buf.resize(mesh.triangles.size() * 13);
    for (std::size_t i = 0; i < mesh.triangles.size(); ++i) {
      buf[i * 13] = 3;
      std::memcpy(&buf[i * 13 + 1], mesh.triangles[i].data(), 12);
    }
    out.write(buf.data(), static_cast<std::streamsize>(buf.size()));
  });
}

}  // namespace rope::sim
