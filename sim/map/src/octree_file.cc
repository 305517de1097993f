#include "rope/sim/map/octree_file.h"

#include "rope/sim/core/errors.h"
#include "rope/sim/core/limits.h"

#include <charconv>
#include <cmath>
#include <cstdint>
#include <filesystem>
#include <fstream>
#include <iterator>
#include <new>
#include <sstream>
#include <streambuf>
#include <vector>

namespace rope::sim {
namespace {

// Binary .bt files are small (two bytes per inner node); this is far above any real map.
constexpr std::uintmax_t kMaxFileBytes = std::uintmax_t{1} << 30;
constexpr int kTreeDepth = 16;  // OcTree's fixed depth: leaves at depth 16 have no children

// A read-only stream buffer over bytes in memory.
class MemoryBuffer : public std::streambuf {
 public:
  MemoryBuffer(const char* begin, const char* end) {
    char* b = const_cast<char*>(begin);  // get area only: never written through
    setg(b, b, const_cast<char*>(end));
  }
};

// Walks the encoding of OccupancyOcTreeBase::writeBinaryNode: per inner node two bytes, two bits
// per child (01 occupied leaf, 10 free leaf, 11 inner node, 00 none), then the inner children in
// order. Returns the node count, or throws.
std::uint64_t walkTree(const std::string& path, const std::string& data, std::size_t& pos) {
  struct Frame {
    int depth;
    unsigned inner_left;  // inner children whose encoding follows
  };
  std::uint64_t nodes = 1;  // the root
  std::vector<Frame> stack;
  auto readNode = [&](int depth) {
    if (pos + 2 > data.size()) {
      throw InputError(path, "data", "", "truncated OctoMap file (the tree ends early)");
    }
    const auto a = static_cast<unsigned char>(data[pos]);
    const auto b = static_cast<unsigned char>(data[pos + 1]);
    pos += 2;
    unsigned inner = 0;
    for (const unsigned byte : {static_cast<unsigned>(a), static_cast<unsigned>(b)}) {
      for (int i = 0; i < 4; ++i) {
        const unsigned code = (byte >> (2 * i)) & 3U;
        if (code != 0) ++nodes;
        if (code == 3) ++inner;
      }
    }
    if (inner > 0 && depth + 1 >= kTreeDepth) {
      throw InputError(path, "data", "",
                       "corrupt OctoMap file (the tree is deeper than 16 levels)");
    }
    if (nodes > limits::kMaxOctreeNodes) {
      throw InputError(path, "data", "",
                       "OctoMap tree larger than the limit of " +
                           std::to_string(limits::kMaxOctreeNodes) + " nodes");
    }
    stack.push_back({depth, inner});
  };
  readNode(0);
  while (!stack.empty()) {
    Frame& f = stack.back();
    if (f.inner_left == 0) {
      stack.pop_back();
      continue;
    }
    --f.inner_left;
    readNode(f.depth + 1);
  }
  return nodes;
}

// The whole file, after checking that it is a regular file within the size limit.
std::string readWholeFile(const std::string& path) {
  namespace fs = std::filesystem;
  std::error_code ec;
  if (!fs::is_regular_file(path, ec)) throw InputError(path, "map", path, "no such OctoMap file");
  const std::uintmax_t bytes = fs::file_size(path, ec);
  if (ec) throw InputError(path, "map", path, "cannot read the OctoMap file: " + ec.message());
  if (bytes > kMaxFileBytes) {
    throw InputError(
        path, "map", std::to_string(bytes) + " bytes",
        "OctoMap file larger than the limit of " + std::to_string(kMaxFileBytes) + " bytes");
  }
  std::string data;
  {
    std::ifstream in(path, std::ios::binary);
    if (!in) throw InputError(path, "map", path, "cannot open the OctoMap file");
    data.assign(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
    if (in.bad()) throw InputError(path, "map", path, "cannot read the OctoMap file");
  }
  return data;
}

// The header's fields: the magic first line, then "id", "size", "res" lines (and # comments) up
// to "data". `pos` ends at the first byte after the "data" line.
struct OcTreeHeader {
  std::string id;
  std::string size_text;
  std::string res_text;
  std::uint64_t size = 0;
  double res = 0.0;
};

OcTreeHeader readHeaderLines(const std::string& path, const std::string& data, std::size_t& pos) {
  const std::string magic = "# Octomap OcTree binary file";
  auto nextLine = [&](std::string& line) {
    if (pos >= data.size()) return false;
    const std::size_t nl = data.find('\n', pos);
    const std::size_t end = nl == std::string::npos ? data.size() : nl;
    line = data.substr(pos, std::min<std::size_t>(end - pos, 200));
    if (!line.empty() && line.back() == '\r') line.pop_back();
    pos = nl == std::string::npos ? data.size() : nl + 1;
    return true;
  };
  std::string line;
  if (!nextLine(line) || line.compare(0, magic.size(), magic) != 0) {
    throw InputError(path, "map", "",
                     "not a binary OctoMap OcTree (.bt): the first line is not '" + magic + "'");
  }
  OcTreeHeader h;
  std::string& id = h.id;
  std::string& size_text = h.size_text;
  std::string& res_text = h.res_text;
  bool data_seen = false;
  while (!data_seen && nextLine(line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string key;
    fields >> key;
    std::string value;
    fields >> value;
    if (key == "id") {
      id = value;
    } else if (key == "size") {
      size_text = value;
    } else if (key == "res") {
      res_text = value;
    } else if (key == "data") {
      data_seen = true;
    } else {
      throw InputError(path, "header", line, "unknown OctoMap header line");
    }
  }
  if (!data_seen) throw InputError(path, "data", "", "OctoMap header without a 'data' line");
  return h;
}

// Reads and checks the header: an OcTree, its node count and resolution within the limits.
OcTreeHeader readHeader(const std::string& path, const std::string& data, std::size_t& pos) {
  OcTreeHeader h = readHeaderLines(path, data, pos);
  const std::string& id = h.id;
  const std::string& size_text = h.size_text;
  const std::string& res_text = h.res_text;
  if (id != "OcTree") {
    throw InputError(path, "id", id, "not an OcTree (a binary .bt file of octomap::OcTree)");
  }
  std::uint64_t& size = h.size;
  {
    const char* end = size_text.data() + size_text.size();
    const auto [ptr, err] = std::from_chars(size_text.data(), end, size);
    if (size_text.empty() || err != std::errc() || ptr != end) {
      throw InputError(path, "size", size_text, "expected the node count (a non-negative integer)");
    }
  }
  if (size > limits::kMaxOctreeNodes) {
    throw InputError(
        path, "size", size_text,
        "more than the limit of " + std::to_string(limits::kMaxOctreeNodes) + " nodes");
  }
  double& res = h.res;
  {
    const char* end = res_text.data() + res_text.size();
    const auto [ptr, err] = std::from_chars(res_text.data(), end, res);
    if (res_text.empty() || err != std::errc() || ptr != end || !std::isfinite(res)) {
      throw InputError(path, "res", res_text, "expected the resolution in metres");
    }
  }
  checkRange(limits::kMapResolution_m, res, res_text, path, "res");
  if (size == 0) throw InputError(path, "size", size_text, "the OctoMap is empty");
  return h;
}

}  // namespace

std::unique_ptr<octomap::OcTree> readOcTreeFile(const std::string& path) {
  const std::string data = readWholeFile(path);
  std::size_t pos = 0;
  const OcTreeHeader h = readHeader(path, data, pos);
  const std::uint64_t size = h.size;
  const std::string& size_text = h.size_text;
  const std::size_t data_begin = pos;
  const std::uint64_t nodes = walkTree(path, data, pos);
  if (nodes != size) {
    throw InputError(path, "size", size_text,
                     "the tree holds " + std::to_string(nodes) + " nodes, not the header's count");
  }
  try {
    auto tree = std::make_unique<octomap::OcTree>(h.res);
    MemoryBuffer buffer(data.data() + data_begin, data.data() + pos);
    std::istream in(&buffer);
    tree->readBinaryData(in);
    if (!in || tree->size() != size) {
      throw InputError(path, "data", "", "corrupt OctoMap data");
    }
    return tree;
  } catch (const std::bad_alloc&) {
    throw InputError(path, "size", size_text, "out of memory while building the OctoMap");
  }
}

}  // namespace rope::sim
