#pragma once

#include "seactl/telemetry/telemetry_types.h"

namespace seactl::telemetry {

/// Where the real-time thread puts telemetry: must be lock-free, allocation-free and never block
/// (a bounded ring that refuses when full). Returns false when the element was dropped.
class TelemetrySink {
 public:
  virtual ~TelemetrySink() = default;
  virtual bool push(const CycleSample& s) noexcept = 0;
  virtual bool push(const StatusSample& s) noexcept = 0;
  virtual bool push(const EventSample& e) noexcept = 0;
  virtual std::uint64_t sample_drops() const noexcept = 0;
  virtual std::uint64_t event_drops() const noexcept = 0;
};

}  // namespace seactl::telemetry
