#include "seactl/config/input_file.h"

#include <cstdio>
#include <fstream>
#include <sstream>
#include <system_error>

#include "seactl/config/config_error.h"

namespace seactl::config {
namespace {

/// The length of the UTF-8 sequence at text[i] (RFC 3629: no overlong forms, no surrogates,
/// nothing above U+10FFFF), or 0 if it is not one.
std::size_t utf8_length(const std::string& text, std::size_t i) {
  const auto at = [&text](std::size_t k) {
    return k < text.size() ? static_cast<unsigned char>(text[k]) : 0u;
  };
  const unsigned b0 = at(i);
  if (b0 < 0x80) return 1;
  std::size_t n = 0;
  unsigned lo = 0x80, hi = 0xBF;  // the second byte's range
  if (b0 >= 0xC2 && b0 <= 0xDF) {
    n = 2;
  } else if (b0 >= 0xE0 && b0 <= 0xEF) {
    n = 3;
    if (b0 == 0xE0) lo = 0xA0;  // overlong
    if (b0 == 0xED) hi = 0x9F;  // UTF-16 surrogates
  } else if (b0 >= 0xF0 && b0 <= 0xF4) {
    n = 4;
    if (b0 == 0xF0) lo = 0x90;  // overlong
    if (b0 == 0xF4) hi = 0x8F;  // above U+10FFFF
  } else {
    return 0;
  }
  if (at(i + 1) < lo || at(i + 1) > hi) return 0;
  for (std::size_t k = 2; k < n; ++k) {
    if (at(i + k) < 0x80 || at(i + k) > 0xBF) return 0;
  }
  return n;
}

}  // namespace

void check_input_text(const std::string& text, const std::string& label) {
  std::size_t line = 1, column = 1;
  for (std::size_t i = 0; i < text.size();) {
    const std::size_t n = utf8_length(text, i);
    if (n == 0 || text[i] == '\0') {
      char byte[8];
      std::snprintf(byte, sizeof byte, "0x%02X", static_cast<unsigned char>(text[i]));
      throw ConfigError(label, "",
                        "line " + std::to_string(line) + ", column " + std::to_string(column) +
                            " (byte offset " + std::to_string(i) + "): expected UTF-8 text, got " +
                            (n == 0 ? "a byte " + std::string(byte) + " that is not valid UTF-8"
                                    : std::string("a NUL byte")));
    }
    if (text[i] == '\n') {
      ++line;
      column = 1;
    } else {
      ++column;
    }
    i += n;
  }
}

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
  std::string out = text.str();
  check_input_text(out, label);
  return out;
}

}  // namespace seactl::config
