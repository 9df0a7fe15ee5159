#pragma once

#include <filesystem>
#include <string>
#include <vector>

#include "seactl/config/config_node.h"

namespace seactl::config {

/// The longest channel prefix: LCM refuses channel names above 63 characters, and the longest
/// channel is the prefix + "STATUS".
inline constexpr std::size_t kMaxChannelPrefix = 63 - 6;

/// Checks a telemetry URL before anything moves, so that what `run` would refuse, `check-config`
/// refuses first:
///   udpm://A.B.C.D:PORT[?ttl=N]  an IPv4 multicast group (224.0.0.0/4), a port in 1-65535,
///                                a TTL in 0-255;
///   file://PATH?mode=w           a log to write (a relative PATH from `base_dir`, the
///                                directory of the file naming it, as every path of a run file),
///                                not an input file of the run (by device and inode: not
///                                a hard or symbolic link to one either), not a device or a
///                                directory;
///   memq://                      in-process (tests).
/// `inputs`: every file the run reads (RunConfig::input_files). Returns the URL with a file://
/// path made absolute (the others as they are). Raises a ConfigError at `url` naming the URL and
/// the input it would overwrite.
std::string validate_telemetry_url(const Node& url,
                                   const std::vector<std::filesystem::path>& inputs,
                                   const std::filesystem::path& base_dir);

/// The channel prefix: letters, digits and '_', at most kMaxChannelPrefix characters.
void validate_channel_prefix(const Node& prefix);

}  // namespace seactl::config
