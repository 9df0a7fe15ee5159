#pragma once

#include <string>
#include <vector>

namespace seactl::config {

/// One value a loader took: from a file (`defaulted` false) or the loader's own default for a
/// key the file does not give (`defaulted` true).
struct ConfigRead {
  std::string file;   ///< the file that gives the key (or whose key it would be)
  std::string key;    ///< 'a.b[2].c'
  std::string value;  ///< as read: a number, a word, a list "[1, 2]", "[40 numbers]"
  std::string unit;   ///< the unit the loader expects ("" for words and counts)
  bool defaulted = false;
};

/// While a ConfigTrace is alive, every value the configuration loaders read in this thread is
/// recorded, in the order read (`seactl check-config --print`). Nothing is recorded otherwise.
/// Configuration is loaded at start-up only, never in the real-time loop.
class ConfigTrace {
 public:
  ConfigTrace();
  ~ConfigTrace();
  ConfigTrace(const ConfigTrace&) = delete;
  ConfigTrace& operator=(const ConfigTrace&) = delete;

  /// What was read, each (file, key) once (the first read), in the order read.
  std::vector<ConfigRead> reads() const;

  /// Records a read into the active trace, if any (the loaders' Node does this).
  static void record(ConfigRead r);
  /// A value read that the run does not use, because another file's replaces it (an
  /// identification's K_s the platform file's): every read of (`file`, `key`) so far is marked
  /// with `note`, what replaces it.
  static void supersede(const std::string& file, const std::string& key, const std::string& note);
  /// What replaces the value of (`file`, `key`), or "" where the run uses it.
  std::string superseded(const std::string& file, const std::string& key) const;
  /// While a Quiet is alive the elements of a list being read are not recorded one by one (the
  /// list is recorded whole).
  struct Quiet {
    Quiet();
    ~Quiet();
    Quiet(const Quiet&) = delete;
    Quiet& operator=(const Quiet&) = delete;
  };

 private:
  std::vector<ConfigRead> reads_;
  struct Supersession {
    std::string file, key, note;
  };
  std::vector<Supersession> superseded_;
  ConfigTrace* previous_;
};

/// A value the loader accepted (it is inside the admissible range) that is implausible for its
/// unit: most likely given in another unit (a stiffness in N m/deg where N m/rad is expected,
/// an angle in degrees). Loading goes on; `seactl run` and `check-config` print the warning.
struct ConfigWarning {
  std::string file;
  std::string key;
  std::string message;  ///< "file: key 'k': 0.21 N m/rad is ..., expected ... (N m/deg?)"
};

/// Adds a warning of the current thread's loads (Node does this).
void warn(ConfigWarning w);
/// The warnings of this thread's loads since the last call, and clears them.
std::vector<ConfigWarning> take_warnings();

}  // namespace seactl::config
