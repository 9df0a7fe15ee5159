#pragma once

// SDO transfers (CiA 301 7.2.4.3) as pure state machines: the client side of one transfer and
// a server over an object dictionary. No I/O, no clock: a caller feeds frames in and sends the
// frames they return (SdoClient does that over a bus with a timeout and retries).

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <span>
#include <string>
#include <vector>

#include "seactl/hal/canopen/device_description.h"
#include "seactl/hal/canopen/frames.h"

namespace seactl::hal::canopen {

/// The largest value an upload accepts (identity strings, parameter records; a larger one is
/// aborted with 0x05040005 "out of memory").
constexpr std::size_t kMaxSdoValue = 1024;

/// One SDO transfer, client side: expedited for up to 4 bytes, segmented beyond.
class SdoClientTransfer {
 public:
  enum class Result : std::uint8_t {
    kInProgress,  ///< send `next` and wait for the next response
    kDone,        ///< finished; data() holds an upload's value
    kAborted,     ///< the server aborted (abort_code()), or we did: then send `next`
    kIgnored,     ///< not a response to this transfer (another node, stale, undecodable)
  };

  SdoClientTransfer(std::uint8_t node, std::uint16_t index, std::uint8_t subindex)
      : node_(node), index_(index), subindex_(subindex) {}

  Frame start_upload();
  Frame start_download(std::span<const std::uint8_t> value);
  /// Feeds one received frame. `send_next` says whether `next` must be sent.
  Result on_frame(const Frame& f, Frame& next, bool& send_next);

  const std::vector<std::uint8_t>& data() const { return data_; }
  std::uint32_t abort_code() const { return abort_; }
  bool client_aborted() const { return client_aborted_; }
  std::uint16_t index() const { return index_; }
  std::uint8_t subindex() const { return subindex_; }

 private:
  Result abort_with(std::uint32_t code, Frame& next, bool& send_next);
  Frame download_segment();

  enum class Phase : std::uint8_t {
    kIdle,
    kInitUpload,
    kUploadSegments,
    kInitDownload,
    kDownloadSegments,
    kFinished
  };
  std::uint8_t node_;
  std::uint16_t index_;
  std::uint8_t subindex_;
  Phase phase_ = Phase::kIdle;
  bool toggle_ = false;
  std::uint32_t expected_size_ = 0;
  bool size_known_ = false;
  std::vector<std::uint8_t> data_;
  std::size_t offset_ = 0;  // download: bytes already sent
  std::uint32_t abort_ = 0;
  bool client_aborted_ = false;
};

/// A node's object dictionary: (index, subindex) -> a value of fixed size (or a string/domain
/// of any size up to kMaxSdoValue), with access rights and an optional write check.
class ObjectDictionary {
 public:
  /// Returns 0 to accept a write (the value is then stored) or an SDO abort code.
  using WriteCheck = std::function<std::uint32_t(std::span<const std::uint8_t>)>;
  struct Entry {
    std::vector<std::uint8_t> value;
    Access access = Access::kRw;
    bool variable_size = false;  ///< visible strings / domains
    bool mappable = false;
    WriteCheck check;
    std::uint32_t forced_abort = 0;  ///< fault injection: every access aborts with this
  };

  /// Adds an entry holding `size` bytes (1, 2 or 4), initialised to `value`.
  Entry& add(std::uint16_t index, std::uint8_t sub, std::size_t size, Access access,
             std::uint64_t value = 0, bool mappable = false);
  Entry& add_string(std::uint16_t index, std::uint8_t sub, const std::string& text);

  Entry* find(std::uint16_t index, std::uint8_t sub);
  const Entry* find(std::uint16_t index, std::uint8_t sub) const;
  bool has_index(std::uint16_t index) const;

  /// Typed access of the server's own side (unsigned read of up to 4 bytes, little-endian).
  std::uint32_t get(std::uint16_t index, std::uint8_t sub) const;
  std::int32_t get_signed(std::uint16_t index, std::uint8_t sub) const;
  void set(std::uint16_t index, std::uint8_t sub, std::uint32_t value);

  /// Makes this dictionary the one `d` describes: entries `d` lacks are removed, entries it has
  /// and this one lacks are added (its default, else 0), every entry takes `d`'s access; from
  /// then on every SDO access is first checked as such a device checks it (check_download /
  /// check_upload: 0x06020000, 0x06090011, 0x06010002, 0x06070010, 0x06090031/32) and only then
  /// by the entry's own check. Returns the entries removed and added, for the drive's log.
  std::pair<std::size_t, std::size_t> conform_to(std::shared_ptr<const DeviceDescription> d);
  const DeviceDescription* description() const { return description_.get(); }

  /// Fault injection: every access to every subindex of `index` aborts with `code`; returns the
  /// number of entries affected.
  std::size_t force_abort(std::uint16_t index, std::uint32_t code);

  /// An SDO write as the server performs it: the abort code, or 0.
  std::uint32_t write(std::uint16_t index, std::uint8_t sub, std::span<const std::uint8_t> v);
  /// An SDO read: the abort code, or 0 with the value in `out`.
  std::uint32_t read(std::uint16_t index, std::uint8_t sub, std::vector<std::uint8_t>& out) const;

 private:
  std::map<std::uint32_t, Entry> entries_;
  std::shared_ptr<const DeviceDescription> description_;
};

/// The SDO server of node `node` over `od`: one request frame in, at most one response out.
class SdoServer {
 public:
  SdoServer(ObjectDictionary& od, std::uint8_t node) : od_(od), node_(node) {}
  /// nullopt: the frame is not an SDO request to this node.
  std::optional<Frame> handle(const Frame& request);

 private:
  Frame abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code);

  ObjectDictionary& od_;
  std::uint8_t node_;
  enum class Phase : std::uint8_t { kIdle, kDownload, kUpload } phase_ = Phase::kIdle;
  std::uint16_t index_ = 0;
  std::uint8_t sub_ = 0;
  bool toggle_ = false;
  std::uint32_t expected_ = 0;
  std::vector<std::uint8_t> buffer_;
  std::size_t offset_ = 0;
};

}  // namespace seactl::hal::canopen
