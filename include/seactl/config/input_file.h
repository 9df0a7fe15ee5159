#pragma once

#include <cstddef>
#include <filesystem>
#include <string>

namespace seactl::config {

/// The largest input file seactl reads (a run file, a platform, a patient, a gain table, a
/// filter, a URDF): far above any real one, small enough that a wrong path (a device, a log)
/// cannot exhaust memory.
inline constexpr std::uintmax_t kMaxInputFileBytes = 1 << 20;

/// The text of an input file. It must exist and be a regular file (a FIFO would block, a
/// device such as /dev/zero would never end, a directory is not a file) of at most
/// kMaxInputFileBytes; anything else is a ConfigError naming the file and what was expected.
/// `what` names the kind of file in the message ("run file", "URDF"). The text must be UTF-8
/// without NUL bytes (check_input_text).
std::string read_input_file(const std::filesystem::path& path, const std::string& what);

/// Refuses a NUL byte or invalid UTF-8 (RFC 3629) anywhere in `text`, comments included: a
/// ConfigError naming `label`, the line, the column (in characters) and the byte offset. A NUL
/// would cut the text short for a C-string parser; invalid UTF-8 would reach names and messages
/// (and TinyXML's multi-byte reads could skip the quote or '<' after a bad lead byte).
void check_input_text(const std::string& text, const std::string& label);

}  // namespace seactl::config
