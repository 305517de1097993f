#pragma once
/// @file
/// Reading binary OctoMap files (.bt) without trusting them.
///
/// OctoMap's own OcTree::readBinary prints its complaints on stderr, reads past the end of a
/// truncated file (its node reader does not check the stream) and builds whatever tree the bits
/// describe, however large or deep. readOcTreeFile parses the header itself, walks the encoded
/// tree in memory first (depth, node count, the header's node count, the end of the file), and
/// only then lets OctoMap build the tree from a stream it controls.

#include <octomap/OcTree.h>

#include <memory>
#include <string>

namespace rope::sim {

/// Reads a binary OcTree file ("# Octomap OcTree binary file", id OcTree, size, res, data).
/// The resolution must be in limits::kMapResolution_m, the tree at most limits::kMaxOctreeNodes
/// nodes and 16 levels deep, and the node count must match the header's `size`.
/// @throws InputError naming the file, the header field and the value for anything else: missing,
///         unreadable, not an OcTree file, truncated, over a limit.
[[nodiscard]] std::unique_ptr<octomap::OcTree> readOcTreeFile(const std::string& bt_path);

}  // namespace rope::sim
