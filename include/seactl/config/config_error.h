#pragma once

#include <stdexcept>
#include <string>

namespace seactl::config {

/// A configuration mistake: names the file, the key path inside it and what was expected.
/// Thrown only while loading (before anything moves), never in the real-time path.
class ConfigError : public std::runtime_error {
 public:
  ConfigError(std::string file, std::string key_path, std::string problem)
      : std::runtime_error(format(file, key_path, problem)),
        file_(std::move(file)),
        key_path_(std::move(key_path)),
        problem_(std::move(problem)) {}

  const std::string& file() const { return file_; }
  const std::string& key_path() const { return key_path_; }
  const std::string& problem() const { return problem_; }

 private:
  static std::string format(const std::string& file, const std::string& key_path,
                            const std::string& problem) {
    std::string out = file;
    if (!key_path.empty()) out += ": key '" + key_path + "'";
    return out + ": " + problem;
  }

  std::string file_;
  std::string key_path_;
  std::string problem_;
};

}  // namespace seactl::config
