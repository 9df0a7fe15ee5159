#pragma once

#include <complex>
#include <filesystem>
#include <string>
#include <vector>

#include "seactl/identification/drive_response_fit.h"
#include "seactl/model/srpar_platform.h"

namespace seactl::config {

/// What a design and a run take from an SRPAR identification (`seactl identify --out ID.yaml`,
/// `kind: seactl_identification`): the rig as it was measured. Issue 21, item 2.
struct SrparIdentificationFile {
  std::filesystem::path file;
  /// FNV-1a 64 of the file's bytes: the first link of the digest chain ID.yaml -> design
  /// inputs -> gain table. Any edit of the file (a number, the lines) changes it.
  std::string content_hash;
  std::string backend;  ///< where it was measured: sim | epos
  double sample_time = 0.0;
  /// The drive's fitted velocity response, w_m / u = K e^{-s tau} w_n^2 / (s^2 + 2 zeta w_n s
  /// + w_n^2), and its 95 % intervals.
  identification::DriveResponseModel drive;
  identification::Estimate drive_gain;
  identification::Estimate equivalent_delay;  ///< [s]
  int transport_samples = 0;                  ///< the command path's (known, not fitted)
  int drive_delay_samples = 0;                ///< the equivalent delay less the transport
  identification::Estimate spring_stiffness;  ///< K_s [N/m], from i / theta_m
  double force_noise = 0.0;                   ///< the potentiometer's force at rest [N rms]
  /// The measured lines of w_m / u: frequency [Hz] and response.
  struct Line {
    double frequency = 0.0;
    std::complex<double> response;
  };
  std::vector<Line> velocity_lines;
};

/// The design's delay split of a measured equivalent delay (samples): the force design's model
/// holds its command D samples and over the next one (ZOH), an equivalent delay of D + 1/2 as
/// the identification measures it (jw Theta / U of a held command), so D = round(equivalent -
/// 1/2), at least the transport; the drive's share is D less the transport.
int drive_delay_split(double equivalent_delay_samples, int transport_samples);

/// Loads and checks an identification of an SRPAR rig for `platform` (its sample time must be
/// the platform's). Every number it takes is range-checked; a file of another kind, of the
/// rotary joint, or whose fit does not hold its numbers together (the delay split, the
/// equivalent delay of the model) is a ConfigError naming the file and the field.
SrparIdentificationFile load_srpar_identification(const std::filesystem::path& file,
                                                  const SrparPlatform& platform);

/// The platform as the identification measured it: the spring's stiffness K_s is the measured
/// one (the potentiometer's force, the velocity-source gain and the design all scale with it).
/// The data sheet's other values stay. `platform_file` (if given) is the file the platform was
/// read from: check-config --print then marks its spring.stiffness as replaced.
SrparPlatform identified_platform(const SrparPlatform& platform, const SrparIdentificationFile& id,
                                  const std::string& platform_file = "");

}  // namespace seactl::config
