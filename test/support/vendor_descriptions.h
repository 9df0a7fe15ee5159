#pragma once

// maxon's own device descriptions for the tests that hold seactl against them (never part of
// the repository: tools/device_descriptions.sh puts them into a folder at test time, from
// SEACTL_DEVICE_DESCRIPTIONS, ../shared/device_descriptions or the workplace's snapshots).

#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <string>

namespace seactl::test {

/// The path of vendor file `name` (epos4_50_15_fw0170.dcf, epos4_50_5_fw0150.eds,
/// epos2_70_10_fw2122.eds), or empty if tools/device_descriptions.sh could not find it. The
/// script runs once per process.
inline std::string vendor_description(const std::string& name) {
  // The folder lives as long as the process (removed at exit: maxon's files are not left about).
  struct Folder {
    std::filesystem::path path;
    Folder()
        : path(std::filesystem::temp_directory_path() /
               ("seactl_vendor_descriptions_" + std::to_string(::getpid()))) {
      const std::string cmd = std::string(SEACTL_CONFIG_DIR) +
                              "/../tools/device_descriptions.sh '" + path.string() + "' >/dev/null";
      (void)std::system(cmd.c_str());
    }
    ~Folder() {
      std::error_code ec;
      std::filesystem::remove_all(path, ec);
    }
  };
  static const Folder folder;
  const std::filesystem::path p = folder.path / name;
  return std::filesystem::is_regular_file(p) ? p.string() : std::string();
}

}  // namespace seactl::test
