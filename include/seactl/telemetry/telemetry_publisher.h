#pragma once

#include "seactl/telemetry/telemetry_types.h"

namespace seactl::telemetry {

/// Where telemetry goes, behind a pure-virtual interface (as Drake's DrakeLcmInterface): the
/// LCM implementation for rigs and CI, an in-memory one for tests. Called only from the telemetry
/// thread, never from the real-time thread; may block and allocate.
class TelemetryPublisher {
 public:
  virtual ~TelemetryPublisher() = default;
  virtual void publish(const CycleSample& s) = 0;
  virtual void publish(const StatusSample& s) = 0;
  virtual void publish(const EventSample& e) = 0;
  /// Let the transport do pending work (e.g. LCM handle with timeout 0). Default: nothing.
  virtual void flush() {}
};

}  // namespace seactl::telemetry
