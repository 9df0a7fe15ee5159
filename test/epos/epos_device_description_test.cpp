// The EPOS master against the drive as maxon describes it: the built-in object tables against
// maxon's own files, the whole start-up plan (CSV, CST, PVM, homing) against each, the faults
// the plan used to have refused by name, and the virtual EPOS conformed to maxon's DCF
// aborting where that drive would.
#include <gtest/gtest.h>

#include <cstdio>
#include <string>

#include "../support/vendor_descriptions.h"
#include "../support/virtual_rig.h"
#include "seactl/hal/backends.h"
#include "seactl/hal/can/can_bus.h"
#include "seactl/hal/canopen/device_description.h"
#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo_client.h"
#include "seactl/hal/epos/epos_backend.h"
#include "seactl/hal/epos/epos_device_tables.h"
#include "seactl/hal/epos/epos_homing.h"
#include "seactl/hal/epos/epos_objects.h"
#include "seactl/hal/epos/epos_startup.h"

namespace seactl {
namespace {

using hal::canopen::DeviceDescription;
using hal::canopen::parse_device_description;
using test::vendor_description;

constexpr const char* kEpos4Dcf = "epos4_50_15_fw0170.dcf";
constexpr const char* kEpos4Eds = "epos4_50_5_fw0150.eds";
constexpr const char* kEpos2Eds = "epos2_70_10_fw2122.eds";

#define SKIP_WITHOUT(path, name)                                                       \
  if ((path).empty())                                                                  \
  GTEST_SKIP() << name                                                                 \
               << " not found: tools/device_descriptions.sh names where it looks for " \
                  "maxon's files (SEACTL_DEVICE_DESCRIPTIONS)"

/// Every entry of `builtin` is in `vendor` with the same type, access, PDO mapping and range.
void expect_same_entries(const DeviceDescription& builtin, const DeviceDescription& vendor) {
  int checked = 0;
  for (const auto& [key, b] : builtin.objects) {
    const hal::canopen::ObjectDescription* v = vendor.find(b.index, b.sub);
    const std::string what = hal::canopen::object_name(b.index, b.sub) + " (" + b.name + ")";
    ASSERT_NE(v, nullptr) << what << " is in the built-in table but not in " << vendor.source;
    EXPECT_EQ(v->type, b.type) << what;
    EXPECT_EQ(v->access, b.access) << what;
    EXPECT_EQ(v->pdo_mappable, b.pdo_mappable) << what;
    EXPECT_EQ(v->low, b.low) << what;
    EXPECT_EQ(v->high, b.high) << what;
    ++checked;
  }
  EXPECT_EQ(vendor.vendor_number, 0xFBu);
  EXPECT_EQ(vendor.product_number, builtin.product_number);
  EXPECT_EQ(vendor.revision_number, builtin.revision_number);
  EXPECT_EQ(vendor.software_version, builtin.software_version);
  std::printf("[ measured ] %d built-in entries equal to %s\n", checked, vendor.source.c_str());
}

TEST(EposDeviceTables, TheBuiltInEpos4TableIsMaxonsDcf) {
  const std::string dcf = vendor_description(kEpos4Dcf);
  SKIP_WITHOUT(dcf, kEpos4Dcf);
  expect_same_entries(hal::epos::builtin_description(config::EposDevice::kEpos4),
                      parse_device_description(dcf));
}

TEST(EposDeviceTables, TheBuiltInEpos2TableIsMaxonsEds) {
  const std::string eds = vendor_description(kEpos2Eds);
  SKIP_WITHOUT(eds, kEpos2Eds);
  expect_same_entries(hal::epos::builtin_description(config::EposDevice::kEpos2),
                      parse_device_description(eds));
}

TEST(EposDeviceTables, MaxonsFilesHaveWhatTheMasterWasFoundWriting) {
  // What an earlier master wrote and maxon's EPOS4 does not have, or has otherwise.
  const DeviceDescription& e4 = hal::epos::builtin_description(config::EposDevice::kEpos4);
  const DeviceDescription& e2 = hal::epos::builtin_description(config::EposDevice::kEpos2);
  EXPECT_FALSE(e4.has_index(0x1006));  // a SYNC consumer: no communication cycle period
  EXPECT_FALSE(e4.has_index(0x1007));  // nor synchronous window length
  EXPECT_FALSE(e4.has_index(0x607C));  // its home offset move distance is 0x30B1
  ASSERT_NE(e4.find(0x30B2, 0), nullptr);
  EXPECT_EQ(e4.find(0x30B2, 0)->type, hal::canopen::DataType::kUnsigned16);
  EXPECT_EQ(e4.find(0x6099, 1)->high, 50000);
  EXPECT_EQ(e4.find(0x60FF, 0)->high, 100000);
  EXPECT_FALSE(e2.has_index(0x605A));  // the EPOS2 has no quick stop option code
  EXPECT_FALSE(e2.has_index(0x603F));  // nor error code: its error history 0x1003 it has
  EXPECT_NE(e2.find(0x1003, 1), nullptr);
  EXPECT_NE(e2.find(0x607C, 0), nullptr);
}

config::RunConfig epos_run(const std::string& file) {
  return config::load_run_config(std::string(SEACTL_CONFIG_DIR) + "/" + file);
}

/// check-config's verdict on `rc` (empty: accepted), and what it checked.
std::string checked(const config::RunConfig& rc) {
  std::string what;
  const std::string why = hal::check_backend(rc, &what);
  EXPECT_FALSE(what.empty());
  return why;
}

TEST(EposStartupPlan, PassesEveryShippedRunOnEachDescription) {
  // The built-in tables, then each of maxon's files the machine has.
  const std::string dcf = vendor_description(kEpos4Dcf), eds4 = vendor_description(kEpos4Eds),
                    eds2 = vendor_description(kEpos2Eds);
  for (const char* file : {"srpar/run_epos_virtual.yaml", "srpar/run_epos_rig.yaml",
                           "fourbythree/run_epos_virtual.yaml", "fourbythree/run_epos_rig.yaml"}) {
    config::RunConfig rc = epos_run(file);
    EXPECT_EQ(checked(rc), "") << file << " on the built-in table";
    for (const std::string& d : {dcf, eds4}) {
      if (d.empty()) continue;
      rc.epos.device_description = d;
      EXPECT_EQ(checked(rc), "") << file << " on " << d;
    }
  }
  // The SRPAR on an EPOS2 (PVM, rpm), each homing method.
  config::RunConfig rc = epos_run("srpar/run_epos_virtual.yaml");
  rc.epos.device = config::EposDevice::kEpos2;
  rc.epos.velocity_notation = 0;
  for (const auto method : {config::EposHomingMethod::kActualPosition,
                            config::EposHomingMethod::kCurrentThresholdNegative,
                            config::EposHomingMethod::kCurrentThresholdPositive}) {
    rc.epos.homing.method = method;
    rc.epos.device_description.clear();
    EXPECT_EQ(checked(rc), "") << "EPOS2, homing " << config::to_string(method);
    if (!eds2.empty()) {
      rc.epos.device_description = eds2;
      EXPECT_EQ(checked(rc), "") << "EPOS2 " << eds2 << ", homing " << config::to_string(method);
    }
  }
  rc = epos_run("srpar/run_epos_virtual.yaml");
  rc.epos.homing.method = config::EposHomingMethod::kCurrentThresholdNegative;
  EXPECT_EQ(checked(rc), "") << "EPOS4, hard-stop homing";
}

TEST(EposStartupPlan, RefusesWhatTheDriveWouldAbortNamingIt) {
  config::RunConfig rc = epos_run("srpar/run_epos_virtual.yaml");
  // 10^-3 rpm: the SRPAR's 523.6 rad/s is 5,000,000 units, beyond 0x60FF's +-100,000.
  rc.epos.velocity_notation = -3;
  std::string why = checked(rc);
  EXPECT_NE(why.find("0x60FF:00 (Target velocity, INTEGER32, rw, -100000..100000)"),
            std::string::npos)
      << why;
  EXPECT_NE(why.find("epos.velocity_notation -3"), std::string::npos) << why;
  // 10^-2 rpm: the velocities fit, a hard-stop homing's zero speed (0.1 rad/s of ankle, 14,400)
  // too, but a search speed of 0.35 rad/s is 50,400 > 50,000.
  rc.epos.velocity_notation = -1;
  rc.epos.homing.method = config::EposHomingMethod::kCurrentThresholdNegative;
  rc.epos.homing.search_speed = 1.0;  // 1,440 rpm = 14,400 units of 0.1 rpm: fits
  EXPECT_EQ(checked(rc), "");
  rc.epos.velocity_notation = -2;
  rc.epos.homing.search_speed = 0.35;
  why = checked(rc);
  EXPECT_NE(why.find("0x6099:01 = 50400"), std::string::npos) << why;
  EXPECT_NE(why.find("0x06090031"), std::string::npos) << why;
  // The plan has none of the objects maxon's EPOS4 lacks, and writes 0x30B2 as 2 bytes.
  rc = epos_run("srpar/run_epos_virtual.yaml");
  rc.epos.homing.method = config::EposHomingMethod::kCurrentThresholdNegative;
  hal::epos::StartupInputs in;
  in.pdos = hal::epos::velocity_axis_pdos(rc.epos);
  in.quick_stop_deceleration = 5236.0;
  for (const auto& w : hal::epos::startup_writes(rc.epos, in)) {
    EXPECT_NE(w.index, 0x1006) << w.why;
    EXPECT_NE(w.index, 0x1007) << w.why;
  }
  const hal::epos::HomingPlan plan =
      hal::epos::plan_homing(rc.srpar->platform, rc.srpar->ankle, rc.epos, rc.epos.homing.method);
  bool threshold = false;
  for (const auto& w : hal::epos::homing_writes(plan, config::EposDevice::kEpos4)) {
    EXPECT_NE(w.index, 0x607C) << w.why;
    if (w.index == 0x30B2) {
      threshold = true;
      EXPECT_EQ(w.size, 2);
    }
  }
  EXPECT_TRUE(threshold);
  // The quick-stop deceleration and the TPDO inhibit times are written, not left at defaults.
  bool qsd = false, inhibit1 = false, inhibit2 = false;
  for (const auto& w : hal::epos::startup_writes(rc.epos, in)) {
    if (w.index == 0x6085) qsd = w.value == 50000;  // 5,236 rad/s^2 = 50,000 rpm/s
    if (w.index == 0x1800 && w.sub == 3) inhibit1 = w.value == 0;
    if (w.index == 0x1801 && w.sub == 3) inhibit2 = w.value == 0;
  }
  EXPECT_TRUE(qsd && inhibit1 && inhibit2);
}

TEST(EposStartupPlan, AnUnreadableDescriptionIsNamed) {
  config::RunConfig rc = epos_run("srpar/run_epos_virtual.yaml");
  rc.epos.device_description = std::string(SEACTL_CONFIG_DIR) + "/srpar/platform.yaml";
  const std::string why = hal::check_backend(rc);
  EXPECT_NE(why.find("platform.yaml:6: expected 'Key=Value'"), std::string::npos) << why;
}

std::uint32_t abort_of(hal::canopen::SdoClient& sdo, std::uint16_t index, std::uint8_t sub,
                       std::size_t size, std::uint32_t value) {
  try {
    if (size == 1) sdo.download_u8(index, sub, static_cast<std::uint8_t>(value));
    if (size == 2) sdo.download_u16(index, sub, static_cast<std::uint16_t>(value));
    if (size == 4) sdo.download_u32(index, sub, value);
  } catch (const hal::canopen::SdoError& e) {
    return e.code();
  }
  return 0;
}

TEST(VirtualEposDictionary, ConformedToMaxonsDcfItAbortsWhereTheDriveWould) {
  const std::string dcf = vendor_description(kEpos4Dcf);
  SKIP_WITHOUT(dcf, kEpos4Dcf);
  config::RunConfig rc = test::lockstep_run_config("srpar/run_default.yaml", 1.0);
  rc.epos.device_description = dcf;
  test::VirtualRig rig(rc);
  const auto bus = hal::can::open_bus(rig.spec());
  hal::canopen::SdoClient sdo(*bus, 1, {50, 2});
  namespace a = hal::canopen::sdo_abort;
  EXPECT_EQ(abort_of(sdo, 0x1006, 0, 4, 1000), a::kNoObject);  // what the master wrote
  EXPECT_EQ(abort_of(sdo, 0x1007, 0, 4, 800), a::kNoObject);
  EXPECT_EQ(abort_of(sdo, 0x607C, 0, 4, 16800), a::kNoObject);
  EXPECT_EQ(abort_of(sdo, 0x30B2, 0, 4, 1200), a::kTypeLength);     // UNSIGNED16
  EXPECT_EQ(abort_of(sdo, 0x6099, 1, 4, 72000), a::kValueTooHigh);  // 1..50000
  EXPECT_EQ(abort_of(sdo, 0x6099, 1, 4, 0), a::kValueTooLow);
  EXPECT_EQ(abort_of(sdo, 0x6041, 0, 2, 0), a::kReadOnly);
  EXPECT_EQ(abort_of(sdo, 0x60C2, 3, 1, 0), a::kNoSubindex);
  EXPECT_EQ(abort_of(sdo, 0x30B2, 0, 2, 1200), 0u);
  EXPECT_EQ(abort_of(sdo, 0x6085, 0, 4, 50000), 0u);
  // Its identity is the DCF's.
  EXPECT_EQ(sdo.upload_u32(0x1018, 2), 0x65520000u);
  EXPECT_EQ(sdo.upload_u32(0x1018, 3), 0x01700000u);
  EXPECT_NE(sdo.upload_string(0x1008, 0).find("EPOS4 Module 50/15"), std::string::npos);
}

}  // namespace
}  // namespace seactl
