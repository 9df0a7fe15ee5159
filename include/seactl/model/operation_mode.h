#pragma once

#include <array>
#include <cstdint>
#include <optional>
#include <string_view>

namespace seactl {

/// SRPAR operation modes, numbered as in Table 1 of Jutinico et al. 2017 (1 fixed, 2 resistive,
/// 3 passive). Eq. 37 of the paper names them in a contradictory order; Table 1, Table 3 and the
/// conclusions agree with this numbering (see the README's errata).
enum class OperationMode : std::uint8_t { kFixed = 1, kResistive = 2, kPassive = 3 };

inline constexpr std::size_t kNumOperationModes = 3;
inline constexpr std::array<OperationMode, kNumOperationModes> kAllOperationModes = {
    OperationMode::kFixed, OperationMode::kResistive, OperationMode::kPassive};

/// 0-based index into per-mode tables (row theta-1 of the paper).
constexpr std::size_t mode_index(OperationMode m) { return static_cast<std::size_t>(m) - 1; }
constexpr OperationMode mode_from_index(std::size_t i) {
  return static_cast<OperationMode>(static_cast<std::uint8_t>(i + 1));
}

constexpr std::string_view mode_name(OperationMode m) {
  switch (m) {
    case OperationMode::kFixed:
      return "fixed";
    case OperationMode::kResistive:
      return "resistive";
    case OperationMode::kPassive:
      return "passive";
  }
  return "invalid";
}

inline std::optional<OperationMode> mode_from_name(std::string_view name) {
  for (OperationMode m : kAllOperationModes) {
    if (mode_name(m) == name) return m;
  }
  return std::nullopt;
}

}  // namespace seactl
