#include "seactl/config/input_file.h"

#include <fstream>
#include <sstream>
#include <system_error>

#include "seactl/config/config_error.h"

namespace seactl::config {

std::string read_input_file(const std::filesystem::path& path, const std::string& what) {
  const std::string label = path.lexically_normal().string();
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);  // follows links
  if (ec || !std::filesystem::exists(st)) {
    throw ConfigError(label, "", "cannot open the " + what + " (does it exist?)");
  }
  if (!std::filesystem::is_regular_file(st)) {
    throw ConfigError(
        label, "",
        "expected the " + what + " to be a regular file, not a directory, FIFO, socket or device");
  }
  const std::uintmax_t size = std::filesystem::file_size(path, ec);
  if (ec || size > kMaxInputFileBytes) {
    throw ConfigError(
        label, "",
        "expected a " + what + " of at most " + std::to_string(kMaxInputFileBytes) +
            " bytes, got " +
            (ec ? std::string("an unreadable size") : std::to_string(size) + " bytes"));
  }
  std::ifstream in(path, std::ios::binary);
  if (!in) throw ConfigError(label, "", "cannot open the " + what + " (permissions?)");
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

}  // namespace seactl::config
