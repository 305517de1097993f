#pragma once
// The commit the binaries were built from (generated at every build by
// cmake/RopeGitDescribe.cmake into <build>/generated/build_info.cc; library rope_build_info).

namespace rope {

/// `git describe --always --dirty --abbrev=12` of the source tree when this binary was built,
/// "unknown" outside a git checkout.
const char* buildCommit();

}  // namespace rope
