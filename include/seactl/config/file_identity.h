#pragma once

#include <cstdint>
#include <filesystem>
#include <optional>
#include <vector>

namespace seactl::config {

/// A file as the kernel knows it: its device and inode (stat(2), symbolic links followed). Two
/// paths name the same file exactly when their identities are equal: a hard link, a symbolic
/// link, another spelling ("a/../b", an absolute path) all compare equal; two copies do not.
struct FileIdentity {
  std::uint64_t device = 0;
  std::uint64_t inode = 0;
  bool operator==(const FileIdentity&) const = default;
};

/// The identity of the file at `path`, or nullopt if there is none (no such file, a dangling
/// link, no permission to look).
std::optional<FileIdentity> file_identity(const std::filesystem::path& path);

/// The first of `files` that is the same file as `path` (by device and inode), or nullptr: the
/// check that an output (a telemetry log, a design's --out) is none of the inputs it was made
/// from. A `path` that does not exist yet is none of them.
const std::filesystem::path* same_file_among(const std::filesystem::path& path,
                                             const std::vector<std::filesystem::path>& files);

}  // namespace seactl::config
