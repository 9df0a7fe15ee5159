#pragma once

#include <fcntl.h>
#include <sys/stat.h>
#include <unistd.h>

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <string_view>
#include <system_error>
#include <vector>

#include "commands.h"
#include "seactl/config/file_identity.h"

namespace seactl::apps {

/// An --out path that exists and is not a regular file: opening a FIFO for writing blocks
/// until a reader comes (the CLI fuzzer's `--out fifo.yaml` hung), and a device or a directory
/// is no design file. True if the path may be written (a regular file, or none yet).
inline bool output_path_is_writable_file(const std::string& path) {
  std::error_code ec;
  const std::filesystem::file_status st = std::filesystem::status(path, ec);
  return ec || !std::filesystem::exists(st) || std::filesystem::is_regular_file(st);
}

/// What a command writes with --out, and what it may replace.
struct OutputKind {
  /// A line an existing output of this kind holds (e.g. "kind: discrete_filter"), at the start
  /// of a line; for JSON, a text it holds anywhere.
  std::string_view marker;
  bool marker_anywhere = false;
  std::string_view what;  ///< for messages: "an RR-DMJLS gain table written by `seactl design ...`"
};

/// The file --out names: through a symbolic link, the file it points to (the link stays and
/// the file it names gets the output, as a plain open for writing would).
inline std::filesystem::path output_target(const std::string& path) {
  std::error_code ec;
  std::filesystem::path t = std::filesystem::weakly_canonical(path, ec);
  return ec || t.empty() ? std::filesystem::path(path) : t;
}

/// Why --out `path` may not be written, or "": not a regular file; one of the files the command
/// read (by device and inode: a hard link, a symbolic link, another spelling of the path are
/// that file: issue 22, `design rrdmjls --out platform.yaml` destroyed its own platform); an
/// existing non-empty file that is not an earlier output of the same kind (a run file, a URDF,
/// a platform, a filter where a gain table goes).
inline std::string output_file_problem(const std::string& path,
                                       const std::vector<std::filesystem::path>& inputs,
                                       const OutputKind& kind) {
  if (!output_path_is_writable_file(path)) {
    return "not a regular file (a FIFO, a device or a directory)";
  }
  if (const std::filesystem::path* in = config::same_file_among(path, inputs)) {
    return "it is " + in->lexically_normal().string() +
           ", an input of this command (the same file, by device and inode)";
  }
  std::error_code ec;
  if (!std::filesystem::exists(path, ec)) return "";
  std::ifstream f(path, std::ios::binary);
  if (!f) return "cannot read the existing file to see what it is";
  std::string text(1 << 20, '\0');
  f.read(text.data(), static_cast<std::streamsize>(text.size()));
  text.resize(static_cast<std::size_t>(f.gcount()));
  if (text.empty()) return "";  // an empty file (mktemp's) holds nothing to lose
  for (std::size_t at = text.find(kind.marker); at != std::string::npos;
       at = text.find(kind.marker, at + 1)) {
    if (kind.marker_anywhere || at == 0 || text[at - 1] == '\n') return "";
  }
  return "it exists and is not " + std::string(kind.what) + " (it holds no '" +
         std::string(kind.marker) + "'): remove it first or choose another file";
}

/// The check of --out before the work: prints "seactl: cannot write PATH (--out): WHY; nothing
/// written" and returns 2, or returns 0 (also when no --out was given).
inline int check_output_file(const std::string& path,
                             const std::vector<std::filesystem::path>& inputs,
                             const OutputKind& kind) {
  if (path.empty()) return kExitOk;
  const std::string why = output_file_problem(path, inputs, kind);
  if (why.empty()) return kExitOk;
  std::fprintf(stderr, "seactl: cannot write %s (--out): %s; nothing written\n", path.c_str(),
               why.c_str());
  return kExitBadInput;
}

/// Writes `text` to `target` whole or not at all: a temporary file in the same directory,
/// written, synced and renamed over `target`. "" or the error (strerror).
inline std::string write_file_atomically(const std::filesystem::path& target,
                                         const std::string& text) {
  const std::filesystem::path dir = target.has_parent_path() ? target.parent_path() : ".";
  std::string name = ".";  // (appended, not "." + ...: GCC 12 sees a false -Wrestrict there)
  name += target.filename().string();
  name += ".seactl-XXXXXX";
  std::string tmp = (dir / name).string();
  const int fd = ::mkstemp(tmp.data());
  if (fd < 0) return std::strerror(errno);
  const auto fail = [&](int err) {
    ::close(fd);
    ::unlink(tmp.c_str());
    return std::string(std::strerror(err));
  };
  // The mode an open for writing would give: the existing file's, or 0666 less the umask.
  struct stat st {};
  mode_t mode = 0;
  if (::stat(target.c_str(), &st) == 0) {
    mode = st.st_mode & 07777;
  } else {
    const mode_t mask = ::umask(0);
    ::umask(mask);
    mode = 0666 & ~mask;
  }
  if (::fchmod(fd, mode) != 0) return fail(errno);
  for (std::size_t done = 0; done < text.size();) {
    const ssize_t n = ::write(fd, text.data() + done, text.size() - done);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return fail(n < 0 ? errno : EIO);
    done += static_cast<std::size_t>(n);
  }
  if (::fsync(fd) != 0) return fail(errno);
  if (::close(fd) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return std::strerror(err);
  }
  if (::rename(tmp.c_str(), target.c_str()) != 0) {
    const int err = errno;
    ::unlink(tmp.c_str());
    return std::strerror(err);
  }
  return "";
}

/// Writes a command's output file if one was asked for; returns an exit code. The checks of
/// check_output_file again (the file may have changed while the command worked), then the
/// atomic write: a failing command never leaves a half-written file.
inline int write_output_file(const std::string& path, const std::string& text, bool quiet,
                             const std::vector<std::filesystem::path>& inputs,
                             const OutputKind& kind) {
  if (path.empty()) return kExitOk;
  if (const int e = check_output_file(path, inputs, kind)) return e;
  const std::string error = write_file_atomically(output_target(path), text);
  if (!error.empty()) {
    std::fprintf(stderr, "seactl: cannot write %s: %s; nothing written\n", path.c_str(),
                 error.c_str());
    return kExitBadInput;
  }
  if (!quiet) std::printf("  wrote %s\n", path.c_str());
  return kExitOk;
}

}  // namespace seactl::apps
