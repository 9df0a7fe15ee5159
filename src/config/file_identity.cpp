#include "seactl/config/file_identity.h"

#include <sys/stat.h>

namespace seactl::config {

std::optional<FileIdentity> file_identity(const std::filesystem::path& path) {
  struct stat st {};
  if (path.empty() || ::stat(path.c_str(), &st) != 0) return std::nullopt;
  return FileIdentity{static_cast<std::uint64_t>(st.st_dev), static_cast<std::uint64_t>(st.st_ino)};
}

const std::filesystem::path* same_file_among(const std::filesystem::path& path,
                                             const std::vector<std::filesystem::path>& files) {
  const std::optional<FileIdentity> id = file_identity(path);
  if (!id) return nullptr;
  for (const std::filesystem::path& f : files) {
    if (file_identity(f) == id) return &f;
  }
  return nullptr;
}

}  // namespace seactl::config
