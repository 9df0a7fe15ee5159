#include "seactl/hal/canopen/sdo_plan.h"

#include <cstdio>

#include "seactl/hal/canopen/frames.h"
#include "seactl/hal/canopen/sdo_client.h"

namespace seactl::hal::canopen {

namespace {

std::string hex(std::uint32_t v, int digits) {
  char b[16];
  std::snprintf(b, sizeof(b), "0x%0*X", digits, static_cast<unsigned>(v));
  return b;
}

std::string access_name(Access a) {
  switch (a) {
    case Access::kRo:
      return "ro";
    case Access::kWo:
      return "wo";
    case Access::kRw:
      return "rw";
    case Access::kConst:
      return "const";
  }
  return "?";
}

}  // namespace

void execute(SdoClient& sdo, std::span<const SdoWrite> writes) {
  for (const SdoWrite& w : writes) {
    switch (w.size) {
      case 1:
        sdo.download_u8(w.index, w.sub, static_cast<std::uint8_t>(w.value));
        break;
      case 2:
        sdo.download_u16(w.index, w.sub, static_cast<std::uint16_t>(w.value));
        break;
      default:
        sdo.download_u32(w.index, w.sub, w.value);
        break;
    }
  }
}

std::string describe_entry(const DeviceDescription& d, std::uint16_t index, std::uint8_t sub) {
  const ObjectDescription* o = d.find(index, sub);
  std::string s = object_name(index, sub);
  if (!o) return s;
  s += " (" + (o->name.empty() ? std::string() : o->name + ", ") + std::string(to_string(o->type)) +
       ", " + access_name(o->access);
  if (o->low || o->high) {
    s += ", " + (o->low ? std::to_string(*o->low) : std::string("min")) + ".." +
         (o->high ? std::to_string(*o->high) : std::string("max"));
  }
  return s + ")";
}

std::string check_plan(const DeviceDescription& d, std::span<const SdoWrite> writes,
                       std::span<const SdoRead> reads) {
  for (const SdoWrite& w : writes) {
    std::uint8_t bytes[4];
    for (int i = 0; i < 4; ++i) bytes[i] = static_cast<std::uint8_t>(w.value >> (8 * i));
    const std::span<const std::uint8_t> value(bytes, w.size);
    const std::uint32_t code = check_download(d, w.index, w.sub, value);
    if (code == 0) continue;
    const ObjectDescription* o = d.find(w.index, w.sub);
    const std::int64_t shown = o ? interpret(o->type, value) : static_cast<std::int64_t>(w.value);
    std::string what = "the master writes " + object_name(w.index, w.sub) + " = " +
                       std::to_string(shown) + " (" + std::to_string(w.size) + " byte" +
                       (w.size == 1 ? "" : "s") + "; " + w.why + ")";
    std::string said;
    switch (code) {
      case sdo_abort::kNoObject:
        said = "has no object " + hex(w.index, 4);
        break;
      case sdo_abort::kNoSubindex:
        said = "has object " + hex(w.index, 4) + " but no sub-index " + hex(w.sub, 2);
        break;
      case sdo_abort::kReadOnly:
        said = "holds " + describe_entry(d, w.index, w.sub) + ": read only";
        break;
      case sdo_abort::kTypeLength:
        said = "holds " + describe_entry(d, w.index, w.sub) + ": " +
               std::to_string(size_of(o->type)) + " bytes, not " + std::to_string(w.size);
        break;
      default:
        said = "holds " + describe_entry(d, w.index, w.sub) + ": the value is out of its range";
        break;
    }
    return what + ", but " + d.title() + " " + said + " (the drive would abort " + hex(code, 8) +
           ", " + std::string(sdo_abort_name(code)) + ")";
  }
  for (const SdoRead& r : reads) {
    if (r.optional) continue;
    const std::uint32_t code = check_upload(d, r.index, r.sub);
    if (code == 0) continue;
    return "the master reads " + object_name(r.index, r.sub) + " (" + r.why + "), but " +
           d.title() + " would abort " + hex(code, 8) + " (" + std::string(sdo_abort_name(code)) +
           ")";
  }
  return {};
}

}  // namespace seactl::hal::canopen
