// CiA 306 device descriptions: the parser (on EDS text written here in the INI form CiA 306
// gives, with the quirks of vendors' files: mixed case, CRLF, $NODEID, hex limits of signed
// types, CompactSubObj) and the SDO checks a device with that dictionary makes.
#include "seactl/hal/canopen/device_description.h"

#include <gtest/gtest.h>

#include <memory>
#include <stdexcept>
#include <string>
#include <vector>

#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo.h"
#include "seactl/hal/canopen/sdo_plan.h"

namespace seactl::hal::canopen {
namespace {

// An EDS of a made-up drive, with what vendors' files carry: CRLF line ends, keys in any case,
// a VAR, a RECORD with sub-sections, an ARRAY by CompactSubObj, a signed range written in hex.
const char* const kEds =
    "; comment\r\n"
    "[FileInfo]\r\nFileName=test.eds\r\n"
    "[DeviceInfo]\r\nVendorName=acme\r\nVendorNumber=0x000000FB\r\nProductName=Test Drive 1/2\r\n"
    "ProductNumber=0x12340000\r\nRevisionNumber=0x00010000\r\n"
    "[Comments]\r\nLines=1\r\nLine1=Software Version:    0x0170\r\n"
    "[1000]\r\nParameterName=Device type\r\nObjectType=0x7\r\nDataType=0x0007\r\nAccessType=ro\r\n"
    "PDOMapping=0\r\n"
    "[1400]\r\nSubNumber=3\r\nParameterName=RPDO 1\r\nObjectType=0x9\r\n"
    "[1400sub0]\r\nParameterName=count\r\nDataType=0x5\r\nAccessType=ro\r\nDefaultValue=2\r\n"
    "[1400sub1]\r\nParameterName=COB-ID\r\nDataType=0x7\r\nAccessType=rw\r\n"
    "DefaultValue=$NODEID+0x200\r\n"
    "[1400SUB2]\r\nParameterName=type\r\nDataType=5\r\nAccessType=rw\r\nDefaultValue=0xFF\r\n"
    "[6071]\r\nParameterName=Target torque\r\nDataType=0x3\r\nAccessType=rww\r\n"
    "LowLimit=0xF830\r\nHighLimit=2000\r\nPDOMapping=1\r\n"
    "[6099]\r\nParameterName=Homing speeds\r\nObjectType=0x8\r\nSubNumber=3\r\n"
    "[6099sub0]\r\nDataType=0x5\r\nAccessType=const\r\nDefaultValue=2\r\n"
    "[6099sub1]\r\nDataType=0x7\r\nAccessType=rww\r\nLowLimit=1\r\nHighLimit=50000\r\n"
    "[6099sub2]\r\nDataType=0x7\r\nAccessType=rww\r\nLowLimit=1\r\nHighLimit=50000\r\n"
    "[2000]\r\nParameterName=Compact\r\nObjectType=0x8\r\nDataType=0x6\r\nAccessType=rw\r\n"
    "CompactSubObj=3\r\n"
    "[1008]\r\nParameterName=Name\r\nDataType=0x9\r\nAccessType=const\r\n";

/// `n` little-endian bytes of `v`.
std::vector<std::uint8_t> le(std::uint32_t v, std::size_t n = 4) {
  std::vector<std::uint8_t> b(n);
  for (std::size_t i = 0; i < n; ++i) b[i] = static_cast<std::uint8_t>(v >> (8 * i));
  return b;
}

TEST(DeviceDescription, ParsesTheIdentityTheEntriesAndTheirRanges) {
  const DeviceDescription d = parse_device_description_text(kEds, "test.eds", 5);
  EXPECT_EQ(d.product, "Test Drive 1/2");
  EXPECT_EQ(d.vendor_number, 0xFBu);
  EXPECT_EQ(d.product_number, 0x12340000u);
  EXPECT_EQ(d.software_version, "0x0170");
  ASSERT_NE(d.find(0x1000, 0), nullptr);
  EXPECT_EQ(d.find(0x1000, 0)->type, DataType::kUnsigned32);
  EXPECT_EQ(d.find(0x1000, 0)->access, Access::kRo);
  // $NODEID+0x200 with node 5.
  ASSERT_NE(d.find(0x1400, 1), nullptr);
  EXPECT_EQ(d.find(0x1400, 1)->default_value, 0x205);
  EXPECT_NE(d.find(0x1400, 2), nullptr);  // "SUB" in capitals
  // A signed type's hex limit is its two's complement: 0xF830 = -2000 for an INTEGER16.
  const ObjectDescription* t = d.find(0x6071, 0);
  ASSERT_NE(t, nullptr);
  EXPECT_EQ(t->low, -2000);
  EXPECT_EQ(t->high, 2000);
  EXPECT_TRUE(t->pdo_mappable);
  EXPECT_EQ(t->access, Access::kRw);  // rww is rw
  // CompactSubObj=3: sub 0 (the count) and 1..3 of the object's own type.
  ASSERT_NE(d.find(0x2000, 0), nullptr);
  EXPECT_EQ(d.find(0x2000, 0)->default_value, 3);
  ASSERT_NE(d.find(0x2000, 3), nullptr);
  EXPECT_EQ(d.find(0x2000, 3)->type, DataType::kUnsigned16);
  EXPECT_EQ(d.find(0x2000, 4), nullptr);
  EXPECT_EQ(d.find(0x6099, 3), nullptr);
  EXPECT_NE(d.title().find("Test Drive 1/2, firmware 0x0170 (test.eds)"), std::string::npos);
}

TEST(DeviceDescription, ChecksAnSdoDownloadAsSuchADeviceWould) {
  const DeviceDescription d = parse_device_description_text(kEds, "test.eds", 1);
  const auto u32 = le(72000), ok = le(720);
  // No object, no sub-index, read only.
  EXPECT_EQ(check_download(d, 0x1006, 0, u32), sdo_abort::kNoObject);
  EXPECT_EQ(check_download(d, 0x6099, 3, u32), sdo_abort::kNoSubindex);
  EXPECT_EQ(check_download(d, 0x1000, 0, u32), sdo_abort::kReadOnly);
  EXPECT_EQ(check_download(d, 0x6099, 0, le(72000, 1)), sdo_abort::kReadOnly);
  // A 4-byte value to a 2-byte object and the reverse: the length does not match.
  EXPECT_EQ(check_download(d, 0x6071, 0, u32), sdo_abort::kTypeLength);
  EXPECT_EQ(check_download(d, 0x6099, 1, le(1200, 2)), sdo_abort::kTypeLength);
  // Above and below the range, both signs of a signed object.
  EXPECT_EQ(check_download(d, 0x6099, 1, u32), sdo_abort::kValueTooHigh);
  EXPECT_EQ(check_download(d, 0x6099, 1, le(0)), sdo_abort::kValueTooLow);
  EXPECT_EQ(check_download(d, 0x6099, 1, ok), 0u);
  EXPECT_EQ(check_download(d, 0x6071, 0, le(2000, 2)), 0u);
  EXPECT_EQ(check_download(d, 0x6071, 0, le(2001, 2)), sdo_abort::kValueTooHigh);
  EXPECT_EQ(check_download(d, 0x6071, 0, le(static_cast<std::uint32_t>(-2000), 2)), 0u);
  EXPECT_EQ(check_download(d, 0x6071, 0, le(static_cast<std::uint32_t>(-2001), 2)),
            sdo_abort::kValueTooLow);
  // A string of any length.
  EXPECT_EQ(check_download(d, 0x1008, 0, u32), sdo_abort::kReadOnly);
  EXPECT_EQ(check_upload(d, 0x1008, 0), 0u);
  EXPECT_EQ(check_upload(d, 0x1007, 0), sdo_abort::kNoObject);
}

TEST(DeviceDescription, APlanIsCheckedAndTheFirstRefusalNamed) {
  const DeviceDescription d = parse_device_description_text(kEds, "test.eds", 1);
  const std::vector<SdoWrite> good{{0x1400, 2, 1, 1, "every SYNC"}, {0x6099, 1, 4, 720, "search"}};
  EXPECT_EQ(check_plan(d, good, {}), "");
  const std::vector<SdoWrite> bad{{0x1400, 2, 1, 1, "every SYNC"},
                                  {0x6099, 1, 4, 72000, "homing search speed"},
                                  {0x1006, 0, 4, 1000, "cycle period"}};
  const std::string why = check_plan(d, bad, {});
  // The first refusal, whole: the object, the value, its purpose, the entry, the device, the abort.
  EXPECT_NE(why.find("0x6099:01 = 72000 (4 bytes; homing search speed)"), std::string::npos) << why;
  EXPECT_NE(why.find("1..50000"), std::string::npos) << why;
  EXPECT_NE(why.find("Test Drive 1/2"), std::string::npos) << why;
  EXPECT_NE(why.find("0x06090031"), std::string::npos) << why;
  const std::vector<SdoRead> reads{{0x1018, 1, "vendor"}};
  EXPECT_NE(check_plan(d, {}, reads).find("0x1018:01 (vendor)"), std::string::npos);
  EXPECT_EQ(check_plan(d, {}, std::vector<SdoRead>{{0x1018, 1, "vendor", true}}), "");
}

TEST(DeviceDescription, ADictionaryConformedToADescriptionAbortsWhereTheDeviceWould) {
  auto d =
      std::make_shared<const DeviceDescription>(parse_device_description_text(kEds, "test.eds", 1));
  ObjectDictionary od;
  od.add(0x1006, 0, 4, Access::kRw, 0);        // modelled, but the device lacks it
  od.add(0x6071, 0, 2, Access::kRw, 0, true);  // modelled and described
  od.add(0x6099, 1, 4, Access::kRw, 100);
  const auto [removed, added] = od.conform_to(d);
  EXPECT_EQ(removed, 1u);
  EXPECT_GT(added, 5u);  // 0x1000, 0x1400:00-02, 0x2000:00-03, 0x6099:00/02, 0x1008
  std::vector<std::uint8_t> out;
  EXPECT_EQ(od.read(0x1006, 0, out), sdo_abort::kNoObject);
  EXPECT_EQ(od.read(0x1400, 1, out), 0u);
  EXPECT_EQ(od.get(0x1400, 1), 0x201u);  // the description's default
  const auto big = le(72000);
  EXPECT_EQ(od.write(0x6099, 1, big), sdo_abort::kValueTooHigh);
  EXPECT_EQ(od.get(0x6099, 1), 100u);  // unchanged
  EXPECT_EQ(od.write(0x6071, 0, big), sdo_abort::kTypeLength);
  EXPECT_EQ(od.write(0x1000, 0, big), sdo_abort::kReadOnly);
  EXPECT_EQ(od.write(0x6099, 1, le(720)), 0u);
  EXPECT_EQ(od.get(0x6099, 1), 720u);
}

TEST(DeviceDescription, ABadFileIsNamedWithItsLine) {
  const auto message = [](const std::string& text) {
    try {
      (void)parse_device_description_text(text, "bad.eds", 1);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  const std::string head = "[DeviceInfo]\nProductName=x\n";
  EXPECT_EQ(message("[1000]\nDataType=0x7\nAccessType=ro\n").rfind("bad.eds:", 0), 0u);
  EXPECT_NE(message("[1000]\nDataType=0x7\nAccessType=ro\n").find("no [DeviceInfo]"),
            std::string::npos);
  EXPECT_NE(message(head + "[1000]\nDataType=0x7\nAccessType=maybe\n").find("bad.eds:5"),
            std::string::npos);
  EXPECT_NE(message(head + "[1000]\nDataType=0x7\nAccessType=maybe\n").find("expected ro, wo"),
            std::string::npos);
  EXPECT_NE(message(head + "[1000]\nDataType=banana\nAccessType=ro\n").find("DataType"),
            std::string::npos);
  EXPECT_NE(message(head + "[1000]\nAccessType=ro\n").find("no DataType"), std::string::npos);
  EXPECT_NE(message(head + "[1000]\nDataType=0x7\nAccessType=ro\n[1000]\n").find("twice"),
            std::string::npos);
  EXPECT_NE(message(head + "[6099sub1]\nDataType=0x7\nAccessType=ro\n").find("without its object"),
            std::string::npos);
  EXPECT_NE(message(head + "[1000]\nDataType=0x7\nAccessType=rw\nLowLimit=9\nHighLimit=1\n")
                .find("LowLimit above HighLimit"),
            std::string::npos);
  EXPECT_NE(message(head + "no equals sign\n").find("expected 'Key=Value'"), std::string::npos);
  EXPECT_NE(message(head).find("no object sections"), std::string::npos);
  EXPECT_NE(message(std::string("[DeviceInfo]\nA=\0b\n", 18)).find("NUL"), std::string::npos);
}

}  // namespace
}  // namespace seactl::hal::canopen
