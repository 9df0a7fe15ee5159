#include "seactl/hal/canopen/sdo.h"

#include <algorithm>

namespace seactl::hal::canopen {

using Kind = SdoMessage::Kind;

// ---------------- client ----------------

Frame SdoClientTransfer::start_upload() {
  phase_ = Phase::kInitUpload;
  data_.clear();
  SdoMessage m;
  m.kind = Kind::kInitiateUpload;
  m.index = index_;
  m.subindex = subindex_;
  return encode_sdo(kSdoRxBase + node_, m);
}

Frame SdoClientTransfer::start_download(std::span<const std::uint8_t> value) {
  data_.assign(value.begin(), value.end());
  offset_ = 0;
  toggle_ = false;
  phase_ = Phase::kInitDownload;
  SdoMessage m;
  m.kind = Kind::kInitiateDownload;
  m.index = index_;
  m.subindex = subindex_;
  m.size_indicated = true;
  m.size = static_cast<std::uint32_t>(data_.size());
  if (data_.size() <= 4 && !data_.empty()) {
    m.expedited = true;
    std::copy(data_.begin(), data_.end(), m.data.begin());
  }
  return encode_sdo(kSdoRxBase + node_, m);
}

Frame SdoClientTransfer::download_segment() {
  SdoMessage m;
  m.kind = Kind::kDownloadSegment;
  m.toggle = toggle_;
  const std::size_t n = std::min<std::size_t>(7, data_.size() - offset_);
  std::copy_n(data_.begin() + static_cast<std::ptrdiff_t>(offset_), n, m.data.begin());
  m.data_len = static_cast<std::uint8_t>(n);
  offset_ += n;
  m.last = offset_ == data_.size();
  return encode_sdo(kSdoRxBase + node_, m);
}

SdoClientTransfer::Result SdoClientTransfer::abort_with(std::uint32_t code, Frame& next,
                                                        bool& send_next) {
  SdoMessage m;
  m.kind = Kind::kAbort;
  m.index = index_;
  m.subindex = subindex_;
  m.abort_code = code;
  next = encode_sdo(kSdoRxBase + node_, m);
  send_next = true;
  abort_ = code;
  client_aborted_ = true;
  phase_ = Phase::kFinished;
  return Result::kAborted;
}

SdoClientTransfer::Result SdoClientTransfer::on_frame(const Frame& f, Frame& next,
                                                      bool& send_next) {
  send_next = false;
  if (phase_ == Phase::kIdle || phase_ == Phase::kFinished) return Result::kIgnored;
  const CobId c = classify(f);
  if (c.function != Function::kSdoTx || c.node != node_) return Result::kIgnored;
  const std::optional<SdoMessage> m = decode_sdo(f, false);
  if (!m) return abort_with(sdo_abort::kCommandSpecifier, next, send_next);
  const bool multiplexed = m->kind == Kind::kAbort || m->kind == Kind::kInitiateUploadResp ||
                           m->kind == Kind::kInitiateDownloadAck;
  if (multiplexed && (m->index != index_ || m->subindex != subindex_)) {
    // An answer to another transfer (a retry's late response): not ours.
    if (m->kind == Kind::kAbort) return Result::kIgnored;
    return abort_with(sdo_abort::kGeneral, next, send_next);
  }
  if (m->kind == Kind::kAbort) {
    abort_ = m->abort_code;
    phase_ = Phase::kFinished;
    return Result::kAborted;
  }
  switch (phase_) {
    case Phase::kInitUpload: {
      if (m->kind != Kind::kInitiateUploadResp) {
        return abort_with(sdo_abort::kCommandSpecifier, next, send_next);
      }
      if (m->expedited) {
        data_.assign(m->data.begin(), m->data.begin() + m->data_len);
        phase_ = Phase::kFinished;
        return Result::kDone;
      }
      size_known_ = m->size_indicated;
      expected_size_ = m->size;
      if (size_known_ && expected_size_ > kMaxSdoValue) {
        return abort_with(0x05040005, next, send_next);
      }
      toggle_ = false;
      phase_ = Phase::kUploadSegments;
      SdoMessage r;
      r.kind = Kind::kUploadSegmentReq;
      r.toggle = toggle_;
      next = encode_sdo(kSdoRxBase + node_, r);
      send_next = true;
      return Result::kInProgress;
    }
    case Phase::kUploadSegments: {
      if (m->kind != Kind::kUploadSegmentResp) {
        return abort_with(sdo_abort::kCommandSpecifier, next, send_next);
      }
      if (m->toggle != toggle_) return abort_with(sdo_abort::kToggle, next, send_next);
      if (data_.size() + m->data_len > kMaxSdoValue) return abort_with(0x05040005, next, send_next);
      data_.insert(data_.end(), m->data.begin(), m->data.begin() + m->data_len);
      if (m->last) {
        phase_ = Phase::kFinished;
        if (size_known_ && data_.size() != expected_size_) {
          return abort_with(
              data_.size() > expected_size_ ? sdo_abort::kTooLong : sdo_abort::kTooShort, next,
              send_next);
        }
        return Result::kDone;
      }
      toggle_ = !toggle_;
      SdoMessage r;
      r.kind = Kind::kUploadSegmentReq;
      r.toggle = toggle_;
      next = encode_sdo(kSdoRxBase + node_, r);
      send_next = true;
      return Result::kInProgress;
    }
    case Phase::kInitDownload: {
      if (m->kind != Kind::kInitiateDownloadAck) {
        return abort_with(sdo_abort::kCommandSpecifier, next, send_next);
      }
      if (data_.size() <= 4 && !data_.empty()) {
        phase_ = Phase::kFinished;
        return Result::kDone;
      }
      phase_ = Phase::kDownloadSegments;
      toggle_ = false;
      next = download_segment();
      send_next = true;
      return Result::kInProgress;
    }
    case Phase::kDownloadSegments: {
      if (m->kind != Kind::kDownloadSegmentAck) {
        return abort_with(sdo_abort::kCommandSpecifier, next, send_next);
      }
      if (m->toggle != toggle_) return abort_with(sdo_abort::kToggle, next, send_next);
      if (offset_ == data_.size()) {
        phase_ = Phase::kFinished;
        return Result::kDone;
      }
      toggle_ = !toggle_;
      next = download_segment();
      send_next = true;
      return Result::kInProgress;
    }
    default:
      return Result::kIgnored;
  }
}

// ---------------- object dictionary ----------------

namespace {
constexpr std::uint32_t key(std::uint16_t index, std::uint8_t sub) {
  return (static_cast<std::uint32_t>(index) << 8) | sub;
}
}  // namespace

ObjectDictionary::Entry& ObjectDictionary::add(std::uint16_t index, std::uint8_t sub,
                                               std::size_t size, Access access, std::uint64_t value,
                                               bool mappable) {
  Entry& e = entries_[key(index, sub)];
  e.value.assign(size, 0);
  for (std::size_t i = 0; i < size && i < 8; ++i) {
    e.value[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
  e.access = access;
  e.mappable = mappable;
  return e;
}

ObjectDictionary::Entry& ObjectDictionary::add_string(std::uint16_t index, std::uint8_t sub,
                                                      const std::string& text) {
  Entry& e = entries_[key(index, sub)];
  e.value.assign(text.begin(), text.end());
  e.access = Access::kConst;
  e.variable_size = true;
  return e;
}

ObjectDictionary::Entry* ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) {
  const auto it = entries_.find(key(index, sub));
  return it == entries_.end() ? nullptr : &it->second;
}

const ObjectDictionary::Entry* ObjectDictionary::find(std::uint16_t index, std::uint8_t sub) const {
  const auto it = entries_.find(key(index, sub));
  return it == entries_.end() ? nullptr : &it->second;
}

bool ObjectDictionary::has_index(std::uint16_t index) const {
  const auto it = entries_.lower_bound(key(index, 0));
  return it != entries_.end() && (it->first >> 8) == index;
}

std::uint32_t ObjectDictionary::get(std::uint16_t index, std::uint8_t sub) const {
  const Entry* e = find(index, sub);
  if (!e) return 0;
  std::uint32_t v = 0;
  for (std::size_t i = 0; i < e->value.size() && i < 4; ++i) {
    v |= static_cast<std::uint32_t>(e->value[i]) << (8 * i);
  }
  return v;
}

std::int32_t ObjectDictionary::get_signed(std::uint16_t index, std::uint8_t sub) const {
  const Entry* e = find(index, sub);
  const std::uint32_t v = get(index, sub);
  if (!e) return 0;
  switch (e->value.size()) {
    case 1:
      return static_cast<std::int8_t>(v);
    case 2:
      return static_cast<std::int16_t>(v);
    default:
      return static_cast<std::int32_t>(v);
  }
}

void ObjectDictionary::set(std::uint16_t index, std::uint8_t sub, std::uint32_t value) {
  Entry* e = find(index, sub);
  if (!e) return;
  for (std::size_t i = 0; i < e->value.size() && i < 4; ++i) {
    e->value[i] = static_cast<std::uint8_t>(value >> (8 * i));
  }
}

std::size_t ObjectDictionary::force_abort(std::uint16_t index, std::uint32_t code) {
  std::size_t n = 0;
  for (auto it = entries_.lower_bound(key(index, 0));
       it != entries_.end() && (it->first >> 8) == index; ++it) {
    it->second.forced_abort = code;
    ++n;
  }
  return n;
}

std::pair<std::size_t, std::size_t> ObjectDictionary::conform_to(
    std::shared_ptr<const DeviceDescription> d) {
  std::size_t removed = 0, added = 0;
  for (auto it = entries_.begin(); it != entries_.end();) {
    if (!d->find(static_cast<std::uint16_t>(it->first >> 8),
                 static_cast<std::uint8_t>(it->first & 0xFF))) {
      it = entries_.erase(it);
      ++removed;
    } else {
      ++it;
    }
  }
  for (const auto& [k, o] : d->objects) {
    Entry* e = find(o.index, o.sub);
    if (!e) {
      const std::size_t size = size_of(o.type);
      if (size == 0) {
        e = &add_string(o.index, o.sub, "");
      } else {
        e = &add(o.index, o.sub, size, o.access,
                 static_cast<std::uint64_t>(o.default_value.value_or(0)), o.pdo_mappable);
      }
      ++added;
    }
    e->access = o.access;
    e->mappable = o.pdo_mappable;
  }
  description_ = std::move(d);
  return {removed, added};
}

std::uint32_t ObjectDictionary::write(std::uint16_t index, std::uint8_t sub,
                                      std::span<const std::uint8_t> v) {
  if (description_) {
    if (const std::uint32_t code = check_download(*description_, index, sub, v)) return code;
  }
  Entry* e = find(index, sub);
  if (!e) return has_index(index) ? sdo_abort::kNoSubindex : sdo_abort::kNoObject;
  if (e->forced_abort != 0) return e->forced_abort;
  if (e->access == Access::kRo || e->access == Access::kConst) return sdo_abort::kReadOnly;
  if (!e->variable_size) {
    if (v.size() > e->value.size()) return sdo_abort::kTooLong;
    if (v.size() < e->value.size()) return sdo_abort::kTooShort;
  } else if (v.size() > kMaxSdoValue) {
    return sdo_abort::kTooLong;
  }
  if (e->check) {
    const std::uint32_t code = e->check(v);
    if (code != 0) return code;
  }
  e->value.assign(v.begin(), v.end());
  return 0;
}

std::uint32_t ObjectDictionary::read(std::uint16_t index, std::uint8_t sub,
                                     std::vector<std::uint8_t>& out) const {
  if (description_) {
    if (const std::uint32_t code = check_upload(*description_, index, sub)) return code;
  }
  const Entry* e = find(index, sub);
  if (!e) return has_index(index) ? sdo_abort::kNoSubindex : sdo_abort::kNoObject;
  if (e->forced_abort != 0) return e->forced_abort;
  if (e->access == Access::kWo) return sdo_abort::kWriteOnly;
  out = e->value;
  return 0;
}

// ---------------- server ----------------

Frame SdoServer::abort(std::uint16_t index, std::uint8_t sub, std::uint32_t code) {
  phase_ = Phase::kIdle;
  SdoMessage m;
  m.kind = Kind::kAbort;
  m.index = index;
  m.subindex = sub;
  m.abort_code = code;
  return encode_sdo(kSdoTxBase + node_, m);
}

std::optional<Frame> SdoServer::handle(const Frame& request) {
  const CobId c = classify(request);
  if (c.function != Function::kSdoRx || c.node != node_) return {};
  const std::optional<SdoMessage> m = decode_sdo(request, true);
  const canid_t tx = kSdoTxBase + node_;
  if (!m) {
    // Only answer a full-length frame (a short one is not an SDO at all).
    if (request.len != 8) return {};
    return abort(index_, sub_, sdo_abort::kCommandSpecifier);
  }
  switch (m->kind) {
    case Kind::kAbort:
      phase_ = Phase::kIdle;
      return {};
    case Kind::kInitiateDownload: {
      index_ = m->index;
      sub_ = m->subindex;
      if (m->expedited) {
        const std::uint32_t code =
            od_.write(m->index, m->subindex, std::span(m->data.data(), m->data_len));
        if (code != 0) return abort(m->index, m->subindex, code);
        phase_ = Phase::kIdle;
      } else {
        // Check the object before taking segments (CiA 301 allows either; EPOS checks first).
        const ObjectDictionary::Entry* e = od_.find(m->index, m->subindex);
        if (!e) {
          return abort(m->index, m->subindex,
                       od_.has_index(m->index) ? sdo_abort::kNoSubindex : sdo_abort::kNoObject);
        }
        if (m->size_indicated && m->size > kMaxSdoValue) {
          return abort(m->index, m->subindex, sdo_abort::kTooLong);
        }
        phase_ = Phase::kDownload;
        expected_ = m->size_indicated ? m->size : 0;
        buffer_.clear();
        toggle_ = false;
      }
      SdoMessage r;
      r.kind = Kind::kInitiateDownloadAck;
      r.index = m->index;
      r.subindex = m->subindex;
      return encode_sdo(tx, r);
    }
    case Kind::kDownloadSegment: {
      if (phase_ != Phase::kDownload) return abort(index_, sub_, sdo_abort::kCommandSpecifier);
      if (m->toggle != toggle_) return abort(index_, sub_, sdo_abort::kToggle);
      if (buffer_.size() + m->data_len > kMaxSdoValue) {
        return abort(index_, sub_, sdo_abort::kTooLong);
      }
      buffer_.insert(buffer_.end(), m->data.begin(), m->data.begin() + m->data_len);
      SdoMessage r;
      r.kind = Kind::kDownloadSegmentAck;
      r.toggle = toggle_;
      toggle_ = !toggle_;
      if (m->last) {
        if (expected_ != 0 && buffer_.size() != expected_) {
          return abort(index_, sub_,
                       buffer_.size() > expected_ ? sdo_abort::kTooLong : sdo_abort::kTooShort);
        }
        const std::uint32_t code = od_.write(index_, sub_, buffer_);
        if (code != 0) return abort(index_, sub_, code);
        phase_ = Phase::kIdle;
      }
      return encode_sdo(tx, r);
    }
    case Kind::kInitiateUpload: {
      index_ = m->index;
      sub_ = m->subindex;
      const std::uint32_t code = od_.read(m->index, m->subindex, buffer_);
      if (code != 0) return abort(m->index, m->subindex, code);
      SdoMessage r;
      r.kind = Kind::kInitiateUploadResp;
      r.index = m->index;
      r.subindex = m->subindex;
      r.size_indicated = true;
      r.size = static_cast<std::uint32_t>(buffer_.size());
      if (!buffer_.empty() && buffer_.size() <= 4) {
        r.expedited = true;
        std::copy(buffer_.begin(), buffer_.end(), r.data.begin());
        phase_ = Phase::kIdle;
      } else {
        phase_ = Phase::kUpload;
        offset_ = 0;
        toggle_ = false;
      }
      return encode_sdo(tx, r);
    }
    case Kind::kUploadSegmentReq: {
      if (phase_ != Phase::kUpload) return abort(index_, sub_, sdo_abort::kCommandSpecifier);
      if (m->toggle != toggle_) return abort(index_, sub_, sdo_abort::kToggle);
      SdoMessage r;
      r.kind = Kind::kUploadSegmentResp;
      r.toggle = toggle_;
      const std::size_t n = std::min<std::size_t>(7, buffer_.size() - offset_);
      std::copy_n(buffer_.begin() + static_cast<std::ptrdiff_t>(offset_), n, r.data.begin());
      r.data_len = static_cast<std::uint8_t>(n);
      offset_ += n;
      r.last = offset_ == buffer_.size();
      if (r.last) phase_ = Phase::kIdle;
      toggle_ = !toggle_;
      return encode_sdo(tx, r);
    }
    default:
      return abort(m->index, m->subindex, sdo_abort::kCommandSpecifier);
  }
}

}  // namespace seactl::hal::canopen
