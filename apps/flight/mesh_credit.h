#pragma once
// How a render credits a public mesh: the row of meshes/README.md's credits table that names it.

#include <string>
#include <string_view>

namespace rope::sim {

/// How a render credits the public mesh at `mesh_path`: "mesh (file), author, licence" from the
/// row of meshes/README.md's credits table (header `| file | mesh | author | licence |`, compiled
/// in) whose file `mesh_path` ends with, whole path components; empty when no row names it.
[[nodiscard]] std::string meshCredit(const std::string& mesh_path);
/// The same, from the Markdown text `readme` instead of the compiled-in meshes/README.md.
[[nodiscard]] std::string meshCredit(const std::string& mesh_path, std::string_view readme);

}  // namespace rope::sim
