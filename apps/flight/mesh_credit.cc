#include "mesh_credit.h"

#include "meshes_readme.h"

#include <algorithm>
#include <filesystem>
#include <vector>

namespace rope::sim {
namespace {

// The cells of a Markdown table row, trimmed ("| a | `b` |" -> {"a", "`b`"}).
std::vector<std::string> tableCells(std::string_view row) {
  std::vector<std::string> cells;
  const auto trim = [](std::string_view c) {
    const auto b = c.find_first_not_of(' ');
    if (b == std::string_view::npos) return std::string();
    return std::string(c.substr(b, c.find_last_not_of(' ') - b + 1));
  };
  row.remove_prefix(1);
  while (!row.empty()) {
    const auto bar = row.find('|');
    if (bar == std::string_view::npos) break;
    cells.push_back(trim(row.substr(0, bar)));
    row.remove_prefix(bar + 1);
  }
  return cells;
}

// Whether `path`'s last components are `tail`'s ("a/b/c.stl" ends with "b/c.stl", not "/c.stl").
bool pathEndsWith(const std::filesystem::path& path, const std::filesystem::path& tail) {
  std::vector<std::filesystem::path> p(path.begin(), path.end());
  std::vector<std::filesystem::path> t(tail.begin(), tail.end());
  if (t.empty() || t.size() > p.size()) return false;
  return std::equal(t.rbegin(), t.rend(), p.rbegin());
}

}  // namespace

std::string meshCredit(const std::string& mesh_path, std::string_view readme) {
  const std::filesystem::path mesh = std::filesystem::path(mesh_path).lexically_normal();
  bool in_table = false;
  std::string_view text = readme;
  while (!text.empty()) {
    const auto eol = text.find('\n');
    const std::string_view line = text.substr(0, eol);
    text.remove_prefix(eol == std::string_view::npos ? text.size() : eol + 1);
    if (line.empty() || line.front() != '|') {
      in_table = false;
      continue;
    }
    const std::vector<std::string> cells = tableCells(line);
    if (!in_table) {
      in_table = cells == std::vector<std::string>{"file", "mesh", "author", "licence"};
      continue;
    }
    if (cells.size() != 4 || cells[0].rfind("---", 0) == 0) continue;
    std::string file = cells[0];
    if (file.size() >= 2 && file.front() == '`' && file.back() == '`') {
      file = file.substr(1, file.size() - 2);
    }
    if (pathEndsWith(mesh, std::filesystem::path(file).lexically_normal())) {
      return cells[1] + " (" + file + "), " + cells[2] + ", " + cells[3];
    }
  }
  return "";
}

std::string meshCredit(const std::string& mesh_path) {
  return meshCredit(mesh_path, generated::kMeshesReadme);
}

}  // namespace rope::sim
