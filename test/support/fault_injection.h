#pragma once

#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "seactl/hal/hardware_backend.h"

namespace seactl::test {

/// Wraps a rig's backend and breaks it on purpose, the way hardware breaks: a sensor that stops
/// updating, a read that fails, a NaN from a broken wire. Records every command that reached
/// the drive.
class FaultInjectingBackend final : public hal::HardwareBackend {
 public:
  enum class Fault { kNone, kFreeze, kReadError, kNaN, kInf, kRail };

  explicit FaultInjectingBackend(hal::HardwareBackend& inner)
      : inner_(inner), drive_(*this), encoder_(*this), pot_(*this), link_(*this) {
    components_[n_++] = &drive_;
    components_[n_++] = &encoder_;
    if (inner_.spring_potentiometer()) components_[n_++] = &pot_;
    if (inner_.link_encoder()) components_[n_++] = &link_;
    // The emergency-stop switch is passed through as it is (its faults are the sim's own:
    // sim.emergency_stop.press_at, lost_at).
    if (inner_.emergency_stop_input()) components_[n_++] = inner_.emergency_stop_input();
  }

  Fault encoder_fault = Fault::kNone;
  Fault pot_fault = Fault::kNone;
  Fault link_fault = Fault::kNone;
  Fault drive_fault = Fault::kNone;
  /// The faults break things only from this many sync() calls on (a fault in mid-run).
  std::uint64_t active_from = 0;
  std::vector<double> written;  ///< every command written to the real drive
  int quick_stops = 0;          ///< quick_stop() calls that reached the real drive
  int disables = 0;             ///< disable() calls that reached the real drive

  hal::Drive& drive() override { return drive_; }
  hal::EncoderReader& motor_encoder() override { return encoder_; }
  hal::PotentiometerReader* spring_potentiometer() override {
    return inner_.spring_potentiometer() ? &pot_ : nullptr;
  }
  hal::EncoderReader* link_encoder() override { return inner_.link_encoder() ? &link_ : nullptr; }
  hal::EmergencyStopInput* emergency_stop_input() override { return inner_.emergency_stop_input(); }
  std::span<hal::HardwareComponent* const> components() override {
    return std::span(components_.data(), n_);
  }
  hal::HalStatus sync() override {
    ++syncs_;
    if (stall && syncs_ >= active_from) stall();  // a HAL that blocks: the loop overruns
    return inner_.sync();
  }
  /// Called in sync() once the faults are active (e.g. advancing a simulated clock).
  std::function<void()> stall;
  const hal::GroundTruth* ground_truth() const override { return inner_.ground_truth(); }
  std::string error_detail() const override { return inner_.error_detail(); }
  std::string report() const override { return inner_.report(); }

 private:
  bool on(Fault f) const { return f != Fault::kNone && syncs_ >= active_from; }
  bool is(Fault f, Fault what) const { return f == what && on(f); }

  struct Drive final : hal::Drive {
    explicit Drive(FaultInjectingBackend& o) : hal::Drive("faulty_drive"), b(o) {}
    FaultInjectingBackend& b;
    hal::DriveStatus frozen;
    bool have = false;
    hal::DriveMode mode() const override { return b.inner_.drive().mode(); }
    double command_limit() const override { return b.inner_.drive().command_limit(); }
    hal::HalStatus read(hal::DriveStatus& s) override {
      if (b.is(b.drive_fault, Fault::kReadError)) return hal::HalStatus::kCommunicationError;
      if (b.is(b.drive_fault, Fault::kFreeze) && have) {
        s = frozen;
        return hal::HalStatus::kOk;
      }
      const hal::HalStatus st = b.inner_.drive().read(s);
      frozen = s;
      have = true;
      return st;
    }
    hal::HalStatus write(const hal::DriveCommand& c) override {
      b.written.push_back(c.value);
      return b.inner_.drive().write(c);
    }
    hal::HalStatus enable() override { return b.inner_.drive().enable(); }
    hal::HalStatus disable() override {
      ++b.disables;
      return b.inner_.drive().disable();
    }
    hal::HalStatus quick_stop() override {
      ++b.quick_stops;
      return b.inner_.drive().quick_stop();
    }
    hal::HalStatus reset_fault() override { return b.inner_.drive().reset_fault(); }

   protected:
    hal::HalStatus on_configure() override { return b.inner_.drive().configure(); }
    hal::HalStatus on_activate() override { return b.inner_.drive().activate(); }
    hal::HalStatus on_deactivate() override { return b.inner_.drive().deactivate(); }
  };
  struct Encoder final : hal::EncoderReader {
    explicit Encoder(FaultInjectingBackend& o)
        : hal::EncoderReader("faulty_encoder", o.inner_.motor_encoder().counts_per_rev()), b(o) {}
    FaultInjectingBackend& b;
    hal::EncoderSample frozen;
    bool have = false;
    hal::HalStatus read(hal::EncoderSample& s) override {
      if (b.is(b.encoder_fault, Fault::kReadError)) return hal::HalStatus::kCommunicationError;
      if (b.is(b.encoder_fault, Fault::kFreeze) && have) {
        s = frozen;
        return hal::HalStatus::kOk;
      }
      const hal::HalStatus st = b.inner_.motor_encoder().read(s);
      frozen = s;
      have = true;
      return st;
    }

   protected:
    hal::HalStatus on_configure() override { return b.inner_.motor_encoder().configure(); }
    hal::HalStatus on_activate() override { return b.inner_.motor_encoder().activate(); }
    hal::HalStatus on_deactivate() override { return b.inner_.motor_encoder().deactivate(); }
  };
  struct Pot final : hal::PotentiometerReader {
    explicit Pot(FaultInjectingBackend& o)
        : hal::PotentiometerReader("faulty_pot",
                                   o.inner_.spring_potentiometer()
                                       ? o.inner_.spring_potentiometer()->calibration()
                                       : hal::LogTaperCalibration(1.0, 1.0, 2.0)),
          b(o) {}
    FaultInjectingBackend& b;
    hal::PotentiometerSample frozen;
    bool have = false;
    hal::HalStatus read(hal::PotentiometerSample& s) override {
      if (b.is(b.pot_fault, Fault::kReadError)) return hal::HalStatus::kCommunicationError;
      if (b.is(b.pot_fault, Fault::kFreeze) && have) {
        s = frozen;
        return hal::HalStatus::kOk;
      }
      if (b.is(b.pot_fault, Fault::kRail)) return hal::HalStatus::kOutOfRange;
      const hal::HalStatus st = b.inner_.spring_potentiometer()->read(s);
      if (b.is(b.pot_fault, Fault::kNaN)) s.deflection = std::numeric_limits<double>::quiet_NaN();
      if (b.is(b.pot_fault, Fault::kInf)) s.deflection = std::numeric_limits<double>::infinity();
      frozen = s;
      have = true;
      return st;
    }

   protected:
    hal::HalStatus on_configure() override { return b.inner_.spring_potentiometer()->configure(); }
    hal::HalStatus on_activate() override { return b.inner_.spring_potentiometer()->activate(); }
    hal::HalStatus on_deactivate() override {
      return b.inner_.spring_potentiometer()->deactivate();
    }
  };

  struct Link final : hal::EncoderReader {
    explicit Link(FaultInjectingBackend& o)
        : hal::EncoderReader("faulty_link_encoder", o.inner_.link_encoder()
                                                        ? o.inner_.link_encoder()->counts_per_rev()
                                                        : 1),
          b(o) {}
    FaultInjectingBackend& b;
    hal::EncoderSample frozen;
    bool have = false;
    hal::HalStatus read(hal::EncoderSample& s) override {
      if (b.is(b.link_fault, Fault::kReadError)) return hal::HalStatus::kCommunicationError;
      if (b.is(b.link_fault, Fault::kFreeze) && have) {
        s = frozen;
        return hal::HalStatus::kOk;
      }
      const hal::HalStatus st = b.inner_.link_encoder()->read(s);
      if (b.is(b.link_fault, Fault::kNaN)) s.angle = std::numeric_limits<double>::quiet_NaN();
      if (b.is(b.link_fault, Fault::kInf)) s.angle = -std::numeric_limits<double>::infinity();
      frozen = s;
      have = true;
      return st;
    }

   protected:
    hal::HalStatus on_configure() override { return b.inner_.link_encoder()->configure(); }
    hal::HalStatus on_activate() override { return b.inner_.link_encoder()->activate(); }
    hal::HalStatus on_deactivate() override { return b.inner_.link_encoder()->deactivate(); }
  };

  hal::HardwareBackend& inner_;
  Drive drive_;
  Encoder encoder_;
  Pot pot_;
  Link link_;
  std::array<hal::HardwareComponent*, 5> components_{};
  std::size_t n_ = 0;
  std::uint64_t syncs_ = 0;
};

}  // namespace seactl::test
