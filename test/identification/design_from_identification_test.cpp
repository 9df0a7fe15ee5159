// A design from an identification (issue 21, item 2): what `design rrdmjls --identified` takes
// from the identification file in place of the design's own files, and the file's checks. The
// identifications are measured here on simulated plants the run's files do not describe
// (sim.platform, sim.command_delay). The whole path through the command line, with the
// runtime's refusals, is test/identification/design_from_identification.sh.
#include <gtest/gtest.h>

#include <algorithm>
#include <cctype>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <iterator>
#include <string>

#include "seactl/config/config_error.h"
#include "seactl/config/identification_file.h"
#include "seactl/config/rrdmjls_design_config.h"
#include "seactl/config/srpar_platform.h"
#include "seactl/experiments/drive_identification.h"

namespace seactl::experiments {
namespace {

const std::string kConfig = SEACTL_CONFIG_DIR;
const std::string kDesign = kConfig + "/srpar/design_rrdmjls_rig.yaml";

config::RunConfig base_run() {
  config::RunConfig rc = config::load_run_config(kConfig + "/srpar/run_default.yaml");
  rc.loop.clock = config::ClockKind::kSimulated;
  rc.telemetry.enabled = false;
  return rc;
}

/// A directory of its own for the test's files, removed after it.
class Scratch {
 public:
  Scratch()
      : dir_(std::filesystem::temp_directory_path() /
             ("seactl_design_from_id_" + std::to_string(::getpid()) + "_" +
              ::testing::UnitTest::GetInstance()->current_test_info()->name())) {
    std::filesystem::create_directories(dir_);
  }
  ~Scratch() { std::filesystem::remove_all(dir_); }
  std::filesystem::path write(const std::string& name, const std::string& text) const {
    const std::filesystem::path p = dir_ / name;
    std::ofstream(p) << text;
    return p;
  }

 private:
  std::filesystem::path dir_;
};

/// The identification file `seactl identify --out` writes for the run.
std::string identification_text(const config::RunConfig& rc) {
  const DriveIdentificationOptions o;
  const SrparIdentification id = identify_srpar(rc, o);
  EXPECT_FALSE(id.record.limits_bound) << id.record.limits;
  return identification_yaml(id, rc, o);
}

config::RunConfig with_plant(double spring, double velocity_loop) {
  config::RunConfig rc = base_run();
  SrparPlatform plant = rc.srpar->platform;
  plant.spring_stiffness *= spring;
  plant.rig_drive.velocity_kp *= velocity_loop;
  plant.rig_drive.velocity_ki *= velocity_loop;
  rc.sim.platform = plant;
  return rc;
}

const SrparPlatform& shipped_platform() {
  static const SrparPlatform p = config::load_srpar_platform(kConfig + "/srpar/platform.yaml");
  return p;
}

TEST(DesignFromIdentification, TakesTheMeasuredRigInPlaceOfTheFiles) {
  // The plant's spring is 1.4 times the platform file's. The design takes the measured K_s
  // (its velocity-source gain a = K_s / (rho N_p) with it), the measured delay split and the
  // ranges from the intervals; the design file's hand-typed 10 % on K_s and on the drive's gain
  // go. Its inputs hash is not the shipped design's: the shipped gain table cannot pass for it.
  Scratch s;
  const auto file = s.write("id.yaml", identification_text(with_plant(1.4, 1.0)));
  const config::SrparIdentificationFile id =
      config::load_srpar_identification(file, shipped_platform());
  const config::RrDmjlsDesign shipped = config::load_rrdmjls_design(kDesign);
  const config::RrDmjlsDesign d = config::load_rrdmjls_design(kDesign, nullptr, nullptr, &id);
  ASSERT_TRUE(d.identified.has_value());
  const double rn = shipped_platform().motor_to_nut();
  std::printf(
      "[ measured ] K_s %.0f +- %.0f N/m; ranges: K_s +-%.4f, drive gain +-%.4f (model error "
      "%.4f); delay %d + %d\n",
      id.spring_stiffness.value, id.spring_stiffness.ci95, d.rig.ranges.spring_stiffness,
      d.rig.ranges.drive_gain, d.identified->drive_model_error, d.rig.transport_delay,
      d.rig.drive_delay);
  EXPECT_NEAR(id.spring_stiffness.value, 448000.0, 0.05 * 448000.0);
  EXPECT_DOUBLE_EQ(d.rig.velocity_source_gain, id.spring_stiffness.value / rn);
  EXPECT_DOUBLE_EQ(shipped.rig.velocity_source_gain, 320000.0 / rn);
  // The drive as measured: its lag (f_n 112 Hz, zeta 0.70) after the transport's sample (the
  // fitted tau, 1.10 ms, held: round(1.10 - 0.5) = 1 sample).
  EXPECT_EQ(d.rig.transport_delay, 1);
  EXPECT_EQ(d.rig.drive_delay, 0);
  ASSERT_TRUE(d.rig.drive.has_value());
  EXPECT_EQ(d.rig.drive->natural_frequency, id.drive.natural_frequency);
  EXPECT_EQ(d.rig.drive->damping, id.drive.damping);
  // Its lag is the modelled drive's within 0.1 sample (2 zeta / w_n): designed for as measured,
  // not compensated.
  EXPECT_FALSE(d.rig.compensation.has_value());
  EXPECT_DOUBLE_EQ(d.rig.ranges.spring_stiffness,
                   id.spring_stiffness.ci95 / id.spring_stiffness.value);
  EXPECT_DOUBLE_EQ(d.rig.ranges.drive_gain,
                   config::identified_drive_gain_range(id, d.rig.delay(), d.rig.drive));
  // The measured lines against that model, to 10 Hz: its gain 0.986 and the phase of a delay
  // rounded to a whole sample (0.3 ms less than the fit's): about 0.04 in all, less than half
  // the hand-typed range.
  EXPECT_GT(d.rig.ranges.drive_gain, 0.01);
  EXPECT_LT(d.rig.ranges.drive_gain, 0.06);
  // The patient's ranges are not the identification's business: they stay the design file's.
  EXPECT_EQ(d.rig.ranges.load_inertia, shipped.rig.ranges.load_inertia);
  EXPECT_EQ(d.rig.ranges.load_damping, shipped.rig.ranges.load_damping);
  EXPECT_NE(d.inputs_hash, shipped.inputs_hash);
  EXPECT_NE(std::find(d.input_files.begin(), d.input_files.end(), file), d.input_files.end())
      << "--out must not overwrite the identification";
}

TEST(DesignFromIdentification, TheDelayAndTheDrivesRangeFollowTheMeasuredDrive) {
  // Two more samples of transport: the design's delay is 3 before the lag, not the file's 1. A
  // velocity loop at 0.3 times the gains (a lag of f_n 69 Hz, zeta 1.8: -3 dB at 21 Hz): the
  // transport, then the lag, whose model holds the measured lines within 0.06 to 10 Hz (as a
  // pure delay it took 0.14: the lag is not a delay). That lag delays a slow command by 6.3
  // samples more than the design file's drive_compensation target: it is compensated to the
  // target, and the design is for the target.
  Scratch s;
  config::RunConfig later = base_run();
  later.sim.command_delay = 3;
  const auto f_later = s.write("later.yaml", identification_text(later));
  const auto f_slow = s.write("slow.yaml", identification_text(with_plant(1.0, 0.3)));
  const config::SrparIdentificationFile id_later =
      config::load_srpar_identification(f_later, shipped_platform());
  const config::SrparIdentificationFile id_slow =
      config::load_srpar_identification(f_slow, shipped_platform());
  const config::RrDmjlsDesign d_later =
      config::load_rrdmjls_design(kDesign, nullptr, nullptr, &id_later);
  const config::RrDmjlsDesign d_slow =
      config::load_rrdmjls_design(kDesign, nullptr, nullptr, &id_slow);
  std::printf(
      "[ measured ] +2 samples: delay %d + %d, drive range %.4f; x0.3: %d + %d, %.4f (9 "
      "samples of pure delay: %.4f)\n",
      d_later.rig.transport_delay, d_later.rig.drive_delay, d_later.rig.ranges.drive_gain,
      d_slow.rig.transport_delay, d_slow.rig.drive_delay, d_slow.rig.ranges.drive_gain,
      config::identified_drive_gain_range(id_slow, 9, std::nullopt));
  EXPECT_EQ(d_later.rig.transport_delay, 3);
  EXPECT_EQ(d_later.rig.drive_delay, 0);
  EXPECT_EQ(d_slow.rig.transport_delay, 1);
  EXPECT_EQ(d_slow.rig.drive_delay, 0);
  EXPECT_FALSE(d_later.rig.compensation.has_value());
  ASSERT_TRUE(d_slow.rig.compensation.has_value());
  const DriveCompensation& c = *d_slow.rig.compensation;
  EXPECT_EQ(c.measured.gain, id_slow.drive.gain);
  EXPECT_EQ(c.measured.natural_frequency, id_slow.drive.natural_frequency);
  EXPECT_EQ(c.measured.damping, id_slow.drive.damping);
  EXPECT_NEAR(c.measured.natural_frequency, 69.0, 0.1 * 69.0);
  // The design file's target (the shipped drive as identified) with unit gain.
  EXPECT_EQ(c.target.gain, 1.0);
  EXPECT_EQ(c.target.natural_frequency, 115.5);
  EXPECT_EQ(c.target.damping, 0.70);
  ASSERT_TRUE(d_slow.rig.drive.has_value());
  EXPECT_EQ(d_slow.rig.drive->natural_frequency, 115.5);
  EXPECT_EQ(d_slow.rig.drive->damping, 0.70);
  // The drive's range: its measured lines through the compensator against the target's lag,
  // tighter than the same lines against the fitted lag itself (its gain 0.96 is compensated).
  const double own_lag = config::identified_drive_gain_range(
      id_slow, 1, SrparDriveLag{id_slow.drive.natural_frequency, id_slow.drive.damping});
  std::printf("[ measured ] x0.3 compensated: drive range %.4f; against its own lag %.4f\n",
              d_slow.rig.ranges.drive_gain, own_lag);
  EXPECT_DOUBLE_EQ(d_slow.rig.ranges.drive_gain,
                   config::identified_drive_gain_range(id_slow, 1, d_slow.rig.drive, c));
  EXPECT_GT(d_slow.rig.ranges.drive_gain, 0.01);
  EXPECT_LT(d_slow.rig.ranges.drive_gain, own_lag);
  EXPECT_GT(own_lag, 0.02);
  EXPECT_LT(own_lag, 0.08);
  // As a pure delay (the design's model before), the same drive needed 0.14.
  EXPECT_GT(config::identified_drive_gain_range(id_slow, 9, std::nullopt), 0.1);
  EXPECT_NE(d_later.inputs_hash, d_slow.inputs_hash);
}

/// Loads `text` as an identification and returns the ConfigError's message ("" if none).
std::string refusal(const Scratch& s, const std::string& text) {
  try {
    config::load_srpar_identification(s.write("bad.yaml", text), shipped_platform());
  } catch (const config::ConfigError& e) {
    return e.what();
  }
  return "";
}

/// `text` with its first `what` replaced by `with` (no std::regex: GCC 12's -O2 with the
/// sanitizers warns inside it).
std::string replaced(const std::string& text, const std::string& what, const std::string& with) {
  const std::size_t at = text.find(what);
  EXPECT_NE(at, std::string::npos) << what;
  if (at == std::string::npos) return text;
  return text.substr(0, at) + with + text.substr(at + what.size());
}

/// `text` with the number after the first `before` (up to ',', '}' or a blank) set to `value`.
std::string with_number(const std::string& text, const std::string& before,
                        const std::string& value) {
  const std::size_t at = text.find(before);
  EXPECT_NE(at, std::string::npos) << before;
  if (at == std::string::npos) return text;
  const std::size_t from = at + before.size();
  const std::size_t end = text.find_first_of(",} \n", from);
  return text.substr(0, from) + value + text.substr(end);
}

TEST(IdentificationFile, AFileThatDoesNotHoldTogetherIsRefusedNamingTheField) {
  Scratch s;
  const std::string good = identification_text(base_run());
  EXPECT_EQ(refusal(s, good), "");
  struct Case {
    std::string text;
    const char* expected;  ///< in the message
  };
  const std::string ks = "spring_stiffness: {value: ";
  for (const Case& c : {
           Case{replaced(good, "kind: seactl_identification", "kind: rrdmjls_gain_table"),
                "key 'kind'"},
           Case{replaced(good, "rig: srpar", "rig: fourbythree_joint"), "key 'rig'"},
           Case{replaced(good, "sample_time: 0.001", "sample_time: 0.002"),
                "the platform's sample time"},
           // A hand-edited delay: the model's tau + 2 zeta / w_n no longer gives it.
           Case{with_number(good, "equivalent_delay: {value: ", "0.005"),
                "key 'drive.equivalent_delay.value'"},
           Case{replaced(good, "drive_delay_samples: 2", "drive_delay_samples: 3"),
                "key 'drive.drive_delay_samples'"},
           Case{with_number(good,
                            good.substr(good.find(ks),
                                        good.find(", ci95: ", good.find(ks)) - good.find(ks) + 8),
                            "1e7"),
                "key 'motor_load.spring_stiffness.ci95'"},
           Case{with_number(good, ks, "50"), "key 'motor_load.spring_stiffness.value'"},
           Case{with_number(good, "  spring_force: ", "-1"), "key 'noise.spring_force'"},
           Case{replaced(good, "backend: sim", "backend: sim\nextra: 1"), "extra"},
       }) {
    const std::string message = refusal(s, c.text);
    std::printf("[ refused  ] %s\n", message.c_str());
    EXPECT_NE(message.find(c.expected), std::string::npos) << message;
  }
}

TEST(IdentificationFile, TheDigestIsOfEveryByte) {
  // The first link of the chain to the gain table: the same file gives the same digest, any
  // edit (a digit of a line) another.
  Scratch s;
  const std::string text = identification_text(base_run());
  const auto a = config::load_srpar_identification(s.write("a.yaml", text), shipped_platform());
  const auto b = config::load_srpar_identification(s.write("b.yaml", text), shipped_platform());
  EXPECT_EQ(a.content_hash, b.content_hash);
  std::string edited = text;
  const std::string lines = "velocity_response:\n  - [";
  const std::size_t at = edited.find(lines) + lines.size();
  ASSERT_LT(at, edited.size());
  const std::size_t end = edited.find(']', at) - 1;  // the first line's last digit
  ASSERT_TRUE(std::isdigit(static_cast<unsigned char>(edited[end])));
  edited[end] = edited[end] == '1' ? '2' : '1';
  const auto c = config::load_srpar_identification(s.write("c.yaml", edited), shipped_platform());
  EXPECT_NE(a.content_hash, c.content_hash);
}

TEST(DesignFromIdentification, RefusesWhatItsModelCannotHold) {
  Scratch s;
  const std::string good = identification_text(base_run());
  const auto file = s.write("id.yaml", good);
  const config::SrparIdentificationFile id =
      config::load_srpar_identification(file, shipped_platform());
  // The paper's design (plant: srpar) has no delay or drive to take.
  try {
    config::load_rrdmjls_design(kConfig + "/srpar/design_rrdmjls.yaml", nullptr, nullptr, &id);
    ADD_FAILURE() << "plant: srpar took an identification";
  } catch (const config::ConfigError& e) {
    std::printf("[ refused  ] %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("key 'plant'"), std::string::npos) << e.what();
  }
  // A drive whose lines read a gain of 2: no gain range of the design's (at most 0.9) holds it.
  config::SrparIdentificationFile hot = id;
  for (config::SrparIdentificationFile::Line& l : hot.velocity_lines) l.response *= 2.0;
  try {
    config::load_rrdmjls_design(kDesign, nullptr, nullptr, &hot);
    ADD_FAILURE() << "a drive of gain 2 was designed for";
  } catch (const config::ConfigError& e) {
    std::printf("[ refused  ] %s\n", e.what());
    EXPECT_NE(std::string(e.what()).find("parameter_ranges.drive_gain"), std::string::npos)
        << e.what();
  }
}

/// The shipped rig design file as text, its files named by absolute path, `edit` applied.
std::string design_text(const std::function<std::string(std::string)>& edit) {
  std::ifstream in(kDesign);
  std::string t((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const auto swap = [&](const std::string& what, const std::string& with) {
    const std::size_t at = t.find(what);
    EXPECT_NE(at, std::string::npos) << what;
    if (at != std::string::npos) t.replace(at, what.size(), with);
  };
  swap("platform: platform.yaml", "platform: " + kConfig + "/srpar/platform.yaml");
  swap("patient: patients/", "patient: " + kConfig + "/srpar/patients/");
  return edit(t);
}

TEST(DesignFromIdentification, ASlowDriveIsDesignedForAsMeasuredWhereNoTargetIsGiven) {
  // The design file without its drive_compensation: the x 0.3 loop's lag is designed for
  // itself (the robust design that backs its feedback off: 2.09 N in the default run).
  Scratch s;
  const auto f_slow = s.write("slow.yaml", identification_text(with_plant(1.0, 0.3)));
  const config::SrparIdentificationFile id =
      config::load_srpar_identification(f_slow, shipped_platform());
  const auto plain = s.write("design.yaml", design_text([](std::string t) {
                               const std::size_t a = t.find("drive_compensation:");
                               const std::size_t b = t.find("parameter_ranges:");
                               EXPECT_LT(a, b);
                               return t.erase(a, b - a);
                             }));
  const config::RrDmjlsDesign d = config::load_rrdmjls_design(plain, nullptr, nullptr, &id);
  EXPECT_FALSE(d.rig.compensation.has_value());
  ASSERT_TRUE(d.rig.drive.has_value());
  EXPECT_EQ(d.rig.drive->natural_frequency, id.drive.natural_frequency);
  EXPECT_EQ(d.rig.drive->damping, id.drive.damping);
  // With the target the inputs differ: the two gain tables cannot pass for each other.
  const config::RrDmjlsDesign c = config::load_rrdmjls_design(kDesign, nullptr, nullptr, &id);
  ASSERT_TRUE(c.rig.compensation.has_value());
  EXPECT_NE(c.inputs_hash, d.inputs_hash);
}

TEST(DesignFromIdentification, ADriveTheCompensationCannotInvertOrABadTargetIsRefused) {
  Scratch s;
  const auto file = s.write("id.yaml", identification_text(base_run()));
  config::SrparIdentificationFile id = config::load_srpar_identification(file, shipped_platform());
  const auto message = [](const std::filesystem::path& design,
                          const config::SrparIdentificationFile& i) {
    try {
      config::load_rrdmjls_design(design, nullptr, nullptr, &i);
    } catch (const config::ConfigError& e) {
      std::printf("[ refused  ] %s\n", e.what());
      return std::string(e.what());
    }
    return std::string();
  };
  // A 5 Hz drive at 1 kHz: its sampling zero is at -0.97, inverted it would ring.
  config::SrparIdentificationFile slow = id;
  slow.drive.natural_frequency = 5.0;
  slow.drive.damping = 0.7;
  const std::string m = message(kDesign, slow);
  EXPECT_NE(m.find("drive_compensation.target"), std::string::npos) << m;
  EXPECT_NE(m.find("sampling zero"), std::string::npos) << m;
  // A target that is no drive.
  const auto bad = s.write("bad.yaml", design_text([](std::string t) {
                             const std::string what = "damping: 0.70}";
                             return t.replace(t.find(what), what.size(), "damping: 0.0}");
                           }));
  const std::string b = message(bad, id);
  EXPECT_NE(b.find("drive_compensation.target.damping"), std::string::npos) << b;
}

}  // namespace
}  // namespace seactl::experiments
