#pragma once

// A CANopen device's object dictionary as its device description says it is (CiA 306: the
// INI-format EDS and DCF files a vendor publishes, or EPOS Studio exports): which objects exist,
// their data type (hence size), access and value range. The master checks what it will write
// against it before it sends anything; the virtual drive aborts where such a device would.
// Pure: parsing a file is the only I/O, and nothing here runs in the loop.

#include <cstdint>
#include <map>
#include <optional>
#include <span>
#include <string>
#include <string_view>

namespace seactl::hal::canopen {

/// Access rights of an object dictionary entry (an EDS's rwr and rww are rw).
enum class Access : std::uint8_t { kRo, kWo, kRw, kConst };

/// CiA 301 Table 44 data type codes (the DataType= of an EDS entry).
enum class DataType : std::uint16_t {
  kBoolean = 0x0001,
  kInteger8 = 0x0002,
  kInteger16 = 0x0003,
  kInteger32 = 0x0004,
  kUnsigned8 = 0x0005,
  kUnsigned16 = 0x0006,
  kUnsigned32 = 0x0007,
  kReal32 = 0x0008,
  kVisibleString = 0x0009,
  kOctetString = 0x000A,
  kUnicodeString = 0x000B,
  kDomain = 0x000F,
  kReal64 = 0x0011,
  kInteger64 = 0x0015,
  kUnsigned64 = 0x001B,
};
/// Bytes of a value of type `t` on the wire; 0 for the variable-size types (strings, domain).
std::size_t size_of(DataType t);
bool is_signed(DataType t);
std::string_view to_string(DataType t);

/// One entry (index, sub-index) of a device description.
struct ObjectDescription {
  std::uint16_t index = 0;
  std::uint8_t sub = 0;
  std::string name;
  DataType type = DataType::kUnsigned8;
  Access access = Access::kRw;
  bool pdo_mappable = false;
  /// LowLimit / HighLimit as the file gives them (in the type's own interpretation: a signed
  /// type's limits are signed); unset: the type's whole range.
  std::optional<std::int64_t> low, high;
  std::optional<std::int64_t> default_value;
};

/// What a device description holds: its identity and its entries.
struct DeviceDescription {
  std::string source;   ///< the file it was read from, or "built-in: ..." for a table in code
  std::string product;  ///< [DeviceInfo] ProductName, e.g. "EPOS4 Module 50/15"
  std::uint32_t vendor_number = 0;
  std::uint32_t product_number = 0;
  std::uint32_t revision_number = 0;
  std::string software_version;  ///< [Comments] "Software Version: 0x0170", when given
  std::map<std::uint32_t, ObjectDescription> objects;  ///< key (index << 8) | sub

  const ObjectDescription* find(std::uint16_t index, std::uint8_t sub) const;
  bool has_index(std::uint16_t index) const;
  void add(ObjectDescription o);
  /// "EPOS4 Module 50/15, firmware 0x0170 (FILE)".
  std::string title() const;
};

/// Parses an EDS or DCF (CiA 306 INI). `node_id` resolves "$NODEID+..." defaults. Throws
/// std::runtime_error naming the file, the line or section and what was expected.
DeviceDescription parse_device_description(const std::string& path, std::uint8_t node_id = 1);
DeviceDescription parse_device_description_text(std::string_view text, const std::string& source,
                                                std::uint8_t node_id = 1);

/// What a device with description `d` answers an SDO download of `value` (little-endian, its
/// size on the wire) to (index, sub): 0 to accept, else the abort code it sends (0x06020000 no
/// object, 0x06090011 no sub-index, 0x06010002 read only, 0x06070010 wrong size, 0x06090031 /
/// 0x06090032 above / below the range).
std::uint32_t check_download(const DeviceDescription& d, std::uint16_t index, std::uint8_t sub,
                             std::span<const std::uint8_t> value);
/// The same for an upload: 0, or 0x06020000 / 0x06090011 / 0x06010001 (write only).
std::uint32_t check_upload(const DeviceDescription& d, std::uint16_t index, std::uint8_t sub);
/// The value of a download of `size` bytes as the entry's type reads it (sign-extended for a
/// signed type), for messages and range checks.
std::int64_t interpret(DataType t, std::span<const std::uint8_t> value);

}  // namespace seactl::hal::canopen
