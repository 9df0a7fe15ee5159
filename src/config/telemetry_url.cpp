#include "seactl/config/telemetry_url.h"

#include <charconv>
#include <system_error>

#include "seactl/config/file_identity.h"

namespace seactl::config {
namespace {

/// A whole decimal number in [lo, hi], or -1.
long long whole(std::string_view s, long long lo, long long hi) {
  long long v = -1;
  const auto [p, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  if (s.empty() || ec != std::errc() || p != s.data() + s.size() || v < lo || v > hi) return -1;
  return v;
}

void check_udpm(const Node& node, std::string_view rest) {
  const std::string expected =
      "udpm://A.B.C.D:PORT[?ttl=N] with a multicast group in 224.0.0.0-239.255.255.255, a port in "
      "1-65535 and a TTL in 0-255";
  const std::size_t q = rest.find('?');
  const std::string_view hostport = rest.substr(0, q);
  const std::size_t colon = hostport.rfind(':');
  if (colon == std::string_view::npos) node.fail_expected(expected);
  const std::string_view host = hostport.substr(0, colon);
  if (whole(hostport.substr(colon + 1), 1, 65535) < 0) node.fail_expected(expected);
  long long octets[4];
  std::size_t start = 0;
  for (int i = 0; i < 4; ++i) {
    const std::size_t dot = i < 3 ? host.find('.', start) : host.size();
    if (dot == std::string_view::npos) node.fail_expected(expected);
    octets[i] = whole(host.substr(start, dot - start), 0, 255);
    if (octets[i] < 0) node.fail_expected(expected);
    start = dot + 1;
  }
  if (start != host.size() + 1 || octets[0] < 224 || octets[0] > 239) {
    node.fail_expected(expected);
  }
  if (q != std::string_view::npos) {
    const std::string_view opts = rest.substr(q + 1);
    if (!opts.starts_with("ttl=") || whole(opts.substr(4), 0, 255) < 0) {
      node.fail_expected(expected);
    }
  }
}

std::string check_file(const Node& node, std::string_view url, std::string_view rest,
                       const std::vector<std::filesystem::path>& inputs,
                       const std::filesystem::path& base_dir) {
  const std::size_t q = rest.find('?');
  std::string path(rest.substr(0, q));
  if (path.empty() || q == std::string_view::npos || rest.substr(q + 1) != "mode=w") {
    node.fail_expected("file://PATH?mode=w (a telemetry log is written, never read)");
  }
  // Relative to the file that names it, as every path of a run file (issue 23: it was the
  // working directory's, so a run from config/srpar logged into the configuration).
  if (std::filesystem::path(path).is_relative()) {
    path = std::filesystem::absolute(base_dir / path).lexically_normal().string();
  }
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  if (std::filesystem::exists(st) && !std::filesystem::is_regular_file(st)) {
    node.fail_expected("a log file path, not a directory, device or FIFO ('" + path + "')");
  }
  // By device and inode, not by path: a hard link or a symbolic link to an input, or another
  // spelling of its path, is the input (issue 22: `ln platform.yaml p.lcmlog` was accepted and
  // the run overwrote the platform).
  if (const std::filesystem::path* in = same_file_among(path, inputs)) {
    node.fail("'" + std::string(url) + "' would overwrite " + in->lexically_normal().string() +
              ": expected a log file that is not one of the run's input files (compared by "
              "device and inode: a hard or symbolic link to one is that file)");
  }
  return "file://" + path + "?mode=w";
}

}  // namespace

std::string validate_telemetry_url(const Node& url,
                                   const std::vector<std::filesystem::path>& inputs,
                                   const std::filesystem::path& base_dir) {
  const std::string u = url.as_string();
  const std::string_view v(u);
  if (v.starts_with("udpm://")) {
    check_udpm(url, v.substr(7));
  } else if (v.starts_with("file://")) {
    return check_file(url, v, v.substr(7), inputs, base_dir);
  } else if (v != "memq://") {
    url.fail_expected("an LCM URL (udpm://..., file://...?mode=w, memq://)");
  }
  return u;
}

void validate_channel_prefix(const Node& prefix) {
  const std::string p = prefix.as_string();
  bool ok = p.size() <= kMaxChannelPrefix;
  for (char c : p) {
    ok = ok &&
         ((c >= 'A' && c <= 'Z') || (c >= 'a' && c <= 'z') || (c >= '0' && c <= '9') || c == '_');
  }
  if (!ok) {
    prefix.fail_expected("a channel prefix of letters, digits and '_', at most " +
                         std::to_string(kMaxChannelPrefix) +
                         " characters (LCM's channel names end at 63)");
  }
}

}  // namespace seactl::config
