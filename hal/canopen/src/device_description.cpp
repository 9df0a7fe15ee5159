// CiA 306 device descriptions (EDS/DCF): parsing and the SDO checks a device with that
// dictionary makes.
#include "seactl/hal/canopen/device_description.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <vector>

#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo.h"

namespace seactl::hal::canopen {

namespace {

std::uint32_t key(std::uint16_t index, std::uint8_t sub) {
  return (std::uint32_t{index} << 8) | sub;
}

std::string lower(std::string_view s) {
  std::string r(s);
  std::transform(r.begin(), r.end(), r.begin(),
                 [](unsigned char c) { return static_cast<char>(std::tolower(c)); });
  return r;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.front()))) s.remove_prefix(1);
  while (!s.empty() && std::isspace(static_cast<unsigned char>(s.back()))) s.remove_suffix(1);
  return s;
}

/// One [section] of the file: its keys (lower case) with their values and line numbers.
struct Section {
  std::string name;
  int line = 0;
  std::map<std::string, std::pair<std::string, int>> keys;
  const std::string* get(const std::string& k) const {
    const auto it = keys.find(k);
    return it == keys.end() ? nullptr : &it->second.first;
  }
  int line_of(const std::string& k) const {
    const auto it = keys.find(k);
    return it == keys.end() ? line : it->second.second;
  }
};

class Parser {
 public:
  Parser(const std::string& source, std::uint8_t node) : source_(source), node_(node) {}

  [[noreturn]] void fail(int line, const std::string& what) const {
    throw std::runtime_error(source_ + ":" + std::to_string(line) + ": " + what);
  }

  /// An integer as CiA 306 writes it: decimal, 0x hex, 0 octal, optionally "$NODEID+" first.
  std::optional<std::int64_t> integer(std::string_view text, int line, const std::string& field,
                                      bool allow_node_id) const {
    std::string_view s = trim(text);
    if (s.empty()) return std::nullopt;
    std::int64_t offset = 0;
    const std::string l = lower(s);
    if (l.rfind("$nodeid", 0) == 0) {
      if (!allow_node_id) fail(line, field + ": $NODEID is not allowed here");
      offset = node_;
      s = trim(s.substr(7));
      if (s.empty()) return offset;
      if (s.front() != '+') fail(line, field + ": expected '$NODEID+value', got '" + l + "'");
      s = trim(s.substr(1));
    }
    bool negative = false;
    if (!s.empty() && (s.front() == '-' || s.front() == '+')) {
      negative = s.front() == '-';
      s.remove_prefix(1);
    }
    int base = 10;
    if (s.size() > 2 && s[0] == '0' && (s[1] == 'x' || s[1] == 'X')) {
      base = 16;
      s.remove_prefix(2);
    } else if (s.size() > 1 && s[0] == '0') {
      base = 8;
      s.remove_prefix(1);
    }
    std::uint64_t v = 0;
    const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v, base);
    if (ec != std::errc() || end != s.data() + s.size() || s.empty()) {
      fail(line, field + ": expected an integer (decimal, 0x hex or $NODEID+...), got '" +
                     std::string(trim(text)) + "'");
    }
    const auto sv = static_cast<std::int64_t>(v);
    return offset + (negative ? -sv : sv);
  }

  DeviceDescription parse(std::string_view text) {
    std::vector<Section> sections;
    std::map<std::string, std::size_t> by_name;
    int line_no = 0;
    std::size_t pos = 0;
    Section* current = nullptr;
    while (pos <= text.size()) {
      const std::size_t nl = text.find('\n', pos);
      std::string_view line = text.substr(pos, nl == std::string_view::npos ? text.npos : nl - pos);
      pos = nl == std::string_view::npos ? text.size() + 1 : nl + 1;
      ++line_no;
      if (line.find('\0') != std::string_view::npos) fail(line_no, "NUL byte in the file");
      line = trim(line);
      if (line.empty() || line.front() == ';' || line.front() == '#') continue;
      if (line.front() == '[') {
        if (line.back() != ']')
          fail(line_no, "expected '[SECTION]', got '" + std::string(line) + "'");
        const std::string name = lower(trim(line.substr(1, line.size() - 2)));
        if (by_name.count(name)) fail(line_no, "section [" + name + "] appears twice");
        by_name[name] = sections.size();
        sections.push_back({name, line_no, {}});
        current = &sections.back();
        continue;
      }
      const std::size_t eq = line.find('=');
      if (eq == std::string_view::npos) {
        fail(line_no, "expected 'Key=Value', got '" + std::string(line) + "'");
      }
      if (!current) fail(line_no, "a key before the first [section]");
      const std::string k = lower(trim(line.substr(0, eq)));
      if (current->keys.count(k)) {
        fail(line_no, "key '" + k + "' appears twice in [" + current->name + "]");
      }
      current->keys[k] = {std::string(trim(line.substr(eq + 1))), line_no};
    }
    DeviceDescription d;
    d.source = source_;
    if (const auto it = by_name.find("deviceinfo"); it != by_name.end()) {
      const Section& s = sections[it->second];
      if (const auto* v = s.get("productname")) d.product = *v;
      const auto u32 = [&](const char* k) -> std::uint32_t {
        const auto* v = s.get(k);
        if (!v) return 0;
        return static_cast<std::uint32_t>(integer(*v, s.line_of(k), k, false).value_or(0));
      };
      d.vendor_number = u32("vendornumber");
      d.product_number = u32("productnumber");
      d.revision_number = u32("revisionnumber");
    } else {
      fail(1, "no [DeviceInfo] section: not an EDS/DCF (CiA 306)");
    }
    if (const auto it = by_name.find("comments"); it != by_name.end()) {
      for (const auto& [k, v] : sections[it->second].keys) {
        const std::string l = lower(v.first);
        const std::size_t at = l.find("software version:");
        if (k.rfind("line", 0) == 0 && at != std::string::npos) {
          d.software_version = std::string(trim(std::string_view(v.first).substr(at + 17)));
        }
      }
    }
    for (const Section& s : sections) {
      // Object sections: "XXXX" and "XXXXsubY" (hex); everything else is file metadata.
      const std::string& n = s.name;
      if (n.size() < 4 || !std::all_of(n.begin(), n.begin() + 4, [](char c) {
            return std::isxdigit(static_cast<unsigned char>(c));
          })) {
        continue;
      }
      const auto index = static_cast<std::uint16_t>(std::stoul(n.substr(0, 4), nullptr, 16));
      if (n.size() == 4) {
        object(d, s, index, by_name);
      } else if (n.compare(4, 3, "sub") == 0 && n.size() > 7 && n.size() <= 9 &&
                 std::all_of(n.begin() + 7, n.end(),
                             [](char c) { return std::isxdigit(static_cast<unsigned char>(c)); })) {
        const auto sub = static_cast<std::uint8_t>(std::stoul(n.substr(7), nullptr, 16));
        if (!by_name.count(n.substr(0, 4))) {
          fail(s.line, "[" + n + "] without its object [" + n.substr(0, 4) + "]");
        }
        d.add(variable(s, index, sub));
      }
      // "XXXXName", "XXXXValue" (compact sub-object names and values) carry nothing checked.
    }
    if (d.objects.empty()) fail(1, "no object sections ([1000], ...): not an EDS/DCF");
    return d;
  }

 private:
  ObjectDescription variable(const Section& s, std::uint16_t index, std::uint8_t sub) const {
    ObjectDescription o;
    o.index = index;
    o.sub = sub;
    if (const auto* v = s.get("parametername")) o.name = *v;
    const auto* type = s.get("datatype");
    if (!type) fail(s.line, "[" + s.name + "]: no DataType");
    const auto t = integer(*type, s.line_of("datatype"), "DataType", false);
    o.type = static_cast<DataType>(t.value_or(0));
    if (to_string(o.type) == "unknown") {
      fail(s.line_of("datatype"), "[" + s.name + "] DataType " + *type +
                                      ": expected a CiA 301 basic data type (0x0001-0x001B)");
    }
    const auto* access = s.get("accesstype");
    if (!access) fail(s.line, "[" + s.name + "]: no AccessType");
    const std::string a = lower(*access);
    if (a == "ro") {
      o.access = Access::kRo;
    } else if (a == "wo") {
      o.access = Access::kWo;
    } else if (a == "rw" || a == "rwr" || a == "rww") {
      o.access = Access::kRw;
    } else if (a == "const") {
      o.access = Access::kConst;
    } else {
      fail(s.line_of("accesstype"),
           "[" + s.name + "] AccessType '" + *access + "': expected ro, wo, rw, rwr, rww or const");
    }
    if (const auto* m = s.get("pdomapping")) {
      o.pdo_mappable = integer(*m, s.line_of("pdomapping"), "PDOMapping", false).value_or(0) != 0;
    }
    const bool numeric = size_of(o.type) != 0;
    const auto limit = [&](const char* k) -> std::optional<std::int64_t> {
      const auto* v = s.get(k);
      if (!v || !numeric) return std::nullopt;
      auto x = integer(*v, s.line_of(k), k, true);
      // A signed type's limit written in hex is its two's complement (0x80000000 = INT32_MIN).
      if (x && is_signed(o.type) && trim(*v).size() > 2 && lower(trim(*v)).rfind("0x", 0) == 0) {
        const std::size_t bits = 8 * size_of(o.type);
        const auto u = static_cast<std::uint64_t>(*x);
        if (bits < 64 && ((u >> (bits - 1)) & 1u) != 0) {
          *x = static_cast<std::int64_t>(u | (~std::uint64_t{0} << bits));  // sign-extended
        }
      }
      return x;
    };
    o.low = limit("lowlimit");
    o.high = limit("highlimit");
    if (o.low && o.high && *o.low > *o.high) {
      fail(s.line_of("lowlimit"), "[" + s.name + "] LowLimit above HighLimit");
    }
    // A DCF's ParameterValue is what the device holds; an EDS has only the default.
    for (const char* k : {"parametervalue", "defaultvalue"}) {
      if (!numeric) break;
      if (const auto* v = s.get(k); v && !trim(*v).empty()) {
        o.default_value = limit(k);
        break;
      }
    }
    return o;
  }

  void object(DeviceDescription& d, const Section& s, std::uint16_t index,
              const std::map<std::string, std::size_t>& by_name) const {
    std::int64_t type = 7;
    if (const auto* v = s.get("objecttype")) {
      type = integer(*v, s.line_of("objecttype"), "ObjectType", false).value_or(7);
    }
    if (type == 7 || type == 2) {  // VAR (DOMAIN objects are VARs of type DOMAIN)
      d.add(variable(s, index, 0));
      return;
    }
    if (type != 8 && type != 9) return;  // DEFTYPE / DEFSTRUCT: data type definitions
    // ARRAY / RECORD: the sub-sections carry the entries, or CompactSubObj=N generates
    // sub-index 0 (UNSIGNED8, ro, N) and 1..N of the object's own type and access.
    if (const auto* c = s.get("compactsubobj")) {
      const auto n = integer(*c, s.line_of("compactsubobj"), "CompactSubObj", false).value_or(0);
      if (n < 1 || n > 254) fail(s.line_of("compactsubobj"), "CompactSubObj: expected 1..254");
      ObjectDescription count;
      count.index = index;
      count.name = "number of entries";
      count.type = DataType::kUnsigned8;
      count.access = Access::kRo;
      count.default_value = n;
      d.add(count);
      for (std::int64_t i = 1; i <= n; ++i) {
        ObjectDescription e = variable(s, index, static_cast<std::uint8_t>(i));
        d.add(e);
      }
      return;
    }
    const std::string prefix = s.name + "sub";
    bool any = false;
    for (auto it = by_name.lower_bound(prefix);
         it != by_name.end() && it->first.rfind(prefix, 0) == 0; ++it) {
      any = true;
    }
    if (!any) fail(s.line, "[" + s.name + "] is an ARRAY/RECORD without sub-index sections");
  }

  std::string source_;
  std::uint8_t node_;
};

}  // namespace

std::size_t size_of(DataType t) {
  switch (t) {
    case DataType::kBoolean:
    case DataType::kInteger8:
    case DataType::kUnsigned8:
      return 1;
    case DataType::kInteger16:
    case DataType::kUnsigned16:
      return 2;
    case DataType::kInteger32:
    case DataType::kUnsigned32:
    case DataType::kReal32:
      return 4;
    case DataType::kReal64:
    case DataType::kInteger64:
    case DataType::kUnsigned64:
      return 8;
    case DataType::kVisibleString:
    case DataType::kOctetString:
    case DataType::kUnicodeString:
    case DataType::kDomain:
      return 0;
  }
  return 0;
}

bool is_signed(DataType t) {
  return t == DataType::kInteger8 || t == DataType::kInteger16 || t == DataType::kInteger32 ||
         t == DataType::kInteger64;
}

std::string_view to_string(DataType t) {
  switch (t) {
    case DataType::kBoolean:
      return "BOOLEAN";
    case DataType::kInteger8:
      return "INTEGER8";
    case DataType::kInteger16:
      return "INTEGER16";
    case DataType::kInteger32:
      return "INTEGER32";
    case DataType::kUnsigned8:
      return "UNSIGNED8";
    case DataType::kUnsigned16:
      return "UNSIGNED16";
    case DataType::kUnsigned32:
      return "UNSIGNED32";
    case DataType::kReal32:
      return "REAL32";
    case DataType::kVisibleString:
      return "VISIBLE_STRING";
    case DataType::kOctetString:
      return "OCTET_STRING";
    case DataType::kUnicodeString:
      return "UNICODE_STRING";
    case DataType::kDomain:
      return "DOMAIN";
    case DataType::kReal64:
      return "REAL64";
    case DataType::kInteger64:
      return "INTEGER64";
    case DataType::kUnsigned64:
      return "UNSIGNED64";
  }
  return "unknown";
}

const ObjectDescription* DeviceDescription::find(std::uint16_t index, std::uint8_t sub) const {
  const auto it = objects.find(key(index, sub));
  return it == objects.end() ? nullptr : &it->second;
}

bool DeviceDescription::has_index(std::uint16_t index) const {
  const auto it = objects.lower_bound(key(index, 0));
  return it != objects.end() && (it->first >> 8) == index;
}

void DeviceDescription::add(ObjectDescription o) {
  const std::uint32_t k = key(o.index, o.sub);
  objects[k] = std::move(o);
}

std::string DeviceDescription::title() const {
  std::string t = product.empty() ? std::string("a device") : product;
  if (!software_version.empty()) t += ", firmware " + software_version;
  return t + " (" + source + ")";
}

DeviceDescription parse_device_description_text(std::string_view text, const std::string& source,
                                                std::uint8_t node_id) {
  return Parser(source, node_id).parse(text);
}

DeviceDescription parse_device_description(const std::string& path, std::uint8_t node_id) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error(path + ": cannot open the device description (EDS/DCF)");
  std::ostringstream ss;
  ss << in.rdbuf();
  const std::string text = ss.str();
  if (text.size() > (std::size_t{16} << 20)) {
    throw std::runtime_error(path + ": larger than 16 MiB: not a device description");
  }
  return parse_device_description_text(text, path, node_id);
}

std::int64_t interpret(DataType t, std::span<const std::uint8_t> value) {
  std::uint64_t u = 0;
  const std::size_t n = std::min<std::size_t>(value.size(), 8);
  for (std::size_t i = 0; i < n; ++i) u |= std::uint64_t{value[i]} << (8 * i);
  if (is_signed(t) && n > 0 && n < 8 && (u >> (8 * n - 1)) & 1) {
    u |= ~std::uint64_t{0} << (8 * n);
  }
  return static_cast<std::int64_t>(u);
}

std::uint32_t check_download(const DeviceDescription& d, std::uint16_t index, std::uint8_t sub,
                             std::span<const std::uint8_t> value) {
  const ObjectDescription* o = d.find(index, sub);
  if (!o) return d.has_index(index) ? sdo_abort::kNoSubindex : sdo_abort::kNoObject;
  if (o->access == Access::kRo || o->access == Access::kConst) return sdo_abort::kReadOnly;
  const std::size_t size = size_of(o->type);
  if (size != 0 && value.size() != size) return sdo_abort::kTypeLength;
  if (size == 0) return value.size() > kMaxSdoValue ? sdo_abort::kTooLong : 0;
  if (size == 8 && !is_signed(o->type)) {
    // UNSIGNED64: compare as unsigned.
    std::uint64_t u = 0;
    for (std::size_t i = 0; i < 8; ++i) u |= std::uint64_t{value[i]} << (8 * i);
    if (o->high && *o->high >= 0 && u > static_cast<std::uint64_t>(*o->high)) {
      return sdo_abort::kValueTooHigh;
    }
    if (o->low && *o->low > 0 && u < static_cast<std::uint64_t>(*o->low)) {
      return sdo_abort::kValueTooLow;
    }
    return 0;
  }
  const std::int64_t v = interpret(o->type, value);
  if (o->high && v > *o->high) return sdo_abort::kValueTooHigh;
  if (o->low && v < *o->low) return sdo_abort::kValueTooLow;
  return 0;
}

std::uint32_t check_upload(const DeviceDescription& d, std::uint16_t index, std::uint8_t sub) {
  const ObjectDescription* o = d.find(index, sub);
  if (!o) return d.has_index(index) ? sdo_abort::kNoSubindex : sdo_abort::kNoObject;
  return o->access == Access::kWo ? sdo_abort::kWriteOnly : 0;
}

}  // namespace seactl::hal::canopen
