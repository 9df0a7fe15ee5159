#pragma once

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <random>
#include <sstream>
#include <string>

namespace seactl::test {

/// A private copy of the repository's config/ tree that a test may break on purpose.
class ConfigSandbox {
 public:
  ConfigSandbox() {
    std::random_device rd;
    root_ = std::filesystem::temp_directory_path() /
            ("seactl_cfg_" + std::to_string(rd()) + std::to_string(rd()));
    std::filesystem::create_directories(root_);
    std::filesystem::copy(SEACTL_CONFIG_DIR, root_ / "config",
                          std::filesystem::copy_options::recursive);
  }
  ~ConfigSandbox() {
    std::error_code ec;
    std::filesystem::remove_all(root_, ec);
  }
  ConfigSandbox(const ConfigSandbox&) = delete;
  ConfigSandbox& operator=(const ConfigSandbox&) = delete;

  std::filesystem::path path(const std::string& rel) const { return root_ / "config" / rel; }

  std::string read(const std::string& rel) const {
    std::ifstream in(path(rel));
    std::stringstream ss;
    ss << in.rdbuf();
    return ss.str();
  }
  void write(const std::string& rel, const std::string& text) const {
    std::ofstream out(path(rel));
    out << text;
  }
  /// Replaces the one occurrence of `from` in `rel`; fails the test if it is not there once.
  void replace(const std::string& rel, const std::string& from, const std::string& to) const {
    std::string text = read(rel);
    const auto pos = text.find(from);
    ASSERT_NE(pos, std::string::npos) << "'" << from << "' not in " << rel;
    ASSERT_EQ(text.find(from, pos + 1), std::string::npos) << "'" << from << "' twice in " << rel;
    text.replace(pos, from.size(), to);
    write(rel, text);
  }

 private:
  std::filesystem::path root_;
};

}  // namespace seactl::test
