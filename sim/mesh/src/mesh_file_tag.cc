#include "rope/sim/mesh/mesh_inspection.h"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <optional>
#include <string>

// What a mesh file says of its own up axis and unit (COLLADA's <asset>, FBX's global settings).

namespace rope::sim {
namespace {

std::string lower(std::string text) {
  std::transform(text.begin(), text.end(), text.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return text;
}

std::string trimmed(const std::string& text) {
  const auto b = text.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return {};
  const auto e = text.find_last_not_of(" \t\r\n");
  return text.substr(b, e - b + 1);
}

// An XML attribute's value inside one tag's text (`name="value"` or `name='value'`).
std::optional<std::string> xmlAttribute(const std::string& tag, const std::string& name) {
  for (std::size_t at = tag.find(name); at != std::string::npos; at = tag.find(name, at + 1)) {
    if (at > 0 && !std::isspace(static_cast<unsigned char>(tag[at - 1]))) continue;
    std::size_t k = at + name.size();
    while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    if (k >= tag.size() || tag[k] != '=') continue;
    ++k;
    while (k < tag.size() && std::isspace(static_cast<unsigned char>(tag[k]))) ++k;
    if (k >= tag.size() || (tag[k] != '"' && tag[k] != '\'')) continue;
    const auto end = tag.find(tag[k], k + 1);
    if (end == std::string::npos) return std::nullopt;
    return tag.substr(k + 1, end - k - 1);
  }
  return std::nullopt;
}

std::optional<double> number(const std::string& text) {
  try {
    std::size_t used = 0;
    const double v = std::stod(trimmed(text), &used);
    if (used == 0 || !std::isfinite(v)) return std::nullopt;
    return v;
  } catch (const std::exception&) {
    return std::nullopt;
  }
}

// COLLADA: the <asset> element's <up_axis> and <unit>, read from the text.
void readColladaTag(const std::string& head, MeshFileTag& tag) {
  const auto asset = head.find("<asset");
  if (asset == std::string::npos) return;
  auto asset_end = head.find("</asset>", asset);
  if (asset_end == std::string::npos) asset_end = head.size();
  const std::string a = head.substr(asset, asset_end - asset);
  const auto up = a.find("<up_axis>");
  if (up != std::string::npos) {
    const auto end = a.find('<', up + 9);
    if (end != std::string::npos) tag.up_axis = trimmed(a.substr(up + 9, end - up - 9));
  }
  const auto unit = a.find("<unit");
  if (unit != std::string::npos) {
    const auto end = a.find('>', unit);
    const std::string u = a.substr(unit, end == std::string::npos ? std::string::npos : end - unit);
    if (const auto meter = xmlAttribute(u, "meter")) {
      if (const auto v = number(*meter); v && *v > 0.0) tag.unit_m = *v;
    }
    if (const auto name = xmlAttribute(u, "name")) tag.unit_name = *name;
  }
}

// FBX, ASCII: `P: "UpAxis", "int", "Integer", "",1`; binary: the same property record, its
// strings each 'S' + uint32 length + bytes and the value 'I' int32, 'L' int64 or 'D' double.
std::optional<double> fbxProperty(const std::string& head, const std::string& name, bool binary) {
  if (!binary) {
    const std::string key = "\"" + name + "\"";
    const auto at = head.find(key);
    if (at == std::string::npos) return std::nullopt;
    const auto eol = head.find('\n', at);
    const std::string line =
        head.substr(at, eol == std::string::npos ? std::string::npos : eol - at);
    const auto comma = line.rfind(',');
    if (comma == std::string::npos) return std::nullopt;
    return number(line.substr(comma + 1));
  }
  std::string key(1, 'S');
  const auto len = static_cast<std::uint32_t>(name.size());
  key.append(reinterpret_cast<const char*>(&len), 4);
  key += name;
  const auto at = head.find(key);
  if (at == std::string::npos) return std::nullopt;
  std::size_t k = at + key.size();
  for (int field = 0; field < 8 && k < head.size(); ++field) {
    const char type = head[k++];
    if (type == 'S') {
      if (head.size() - k < 4) return std::nullopt;
      std::uint32_t n = 0;
      std::memcpy(&n, head.data() + k, 4);
      k += 4 + n;
    } else if (type == 'I' && head.size() - k >= 4) {
      std::int32_t v = 0;
      std::memcpy(&v, head.data() + k, 4);
      return v;
    } else if (type == 'L' && head.size() - k >= 8) {
      std::int64_t v = 0;
      std::memcpy(&v, head.data() + k, 8);
      return static_cast<double>(v);
    } else if (type == 'D' && head.size() - k >= 8) {
      double v = 0.0;
      std::memcpy(&v, head.data() + k, 8);
      return std::isfinite(v) ? std::optional<double>(v) : std::nullopt;
    } else {
      return std::nullopt;
    }
  }
  return std::nullopt;
}

void readFbxTag(const std::string& head, MeshFileTag& tag) {
  const bool binary = head.rfind("Kaydara FBX Binary", 0) == 0;
  const auto axis = fbxProperty(head, "UpAxis", binary);
  if (axis && (*axis == 0.0 || *axis == 1.0 || *axis == 2.0)) {
    const auto sign = fbxProperty(head, "UpAxisSign", binary);
    tag.up_axis = std::string(sign && *sign < 0.0 ? "-" : "+") +
                  static_cast<char>('X' + static_cast<int>(*axis));
  }
  if (const auto unit = fbxProperty(head, "UnitScaleFactor", binary); unit && *unit > 0.0) {
    tag.unit_m = *unit / 100.0;  // centimetres per file unit
  }
}

}  // namespace

MeshFileTag readMeshFileTag(const std::string& file) {
  MeshFileTag tag;
  const std::string ext = lower(std::filesystem::path(file).extension().string());
  if (ext == ".dae") {
    tag.format = "COLLADA";
  } else if (ext == ".fbx") {
    tag.format = "FBX";
  } else if (ext.size() > 1) {
    tag.format = ext.substr(1);
    std::transform(tag.format.begin(), tag.format.end(), tag.format.begin(),
                   [](unsigned char c) { return static_cast<char>(std::toupper(c)); });
  }
  tag.can_tag = tag.format == "COLLADA" || tag.format == "FBX";
  if (!tag.can_tag) return tag;
  std::ifstream in(file, std::ios::binary);
  std::string head(std::size_t{1} << 20, '\0');
  in.read(head.data(), static_cast<std::streamsize>(head.size()));
  head.resize(static_cast<std::size_t>(std::max<std::streamsize>(in.gcount(), 0)));
  if (tag.format == "COLLADA") {
    readColladaTag(head, tag);
  } else {
    readFbxTag(head, tag);
  }
  return tag;
}

}  // namespace rope::sim
